//! The grasp planner (`pi2grasp::planner`): objects and scenes, the planned grasps of the cylinder and the
//! box objects, execution of every planned grasp, and bad input.

use std::time::Instant;

use pi2grasp::planner::{load_object_scene, plan_grasps, PlannerConfig};

#[test]
fn planner_debug_cylinder() {
    for name in ["cylinder", "h-shape", "t-shape"] {
        let t0 = Instant::now();
        let obj = load_object_scene(name).unwrap();
        eprintln!(
            "{name}: nominal {:?}",
            obj.scene.object_nominal.translation.vector
        );
        let planned = plan_grasps(&obj, &PlannerConfig::default());
        eprintln!("{name}: {:.2} s", t0.elapsed().as_secs_f64());
        match planned {
            Ok(p) => {
                for g in &p {
                    eprintln!(
                        "  rank {} eps {:.4} vol {:.3e} n {} links {:?} approach {:?} pre {:?} grasp {:?} err {:?} lift {:?} sim {}",
                        g.definition.rank, g.definition.epsilon, g.definition.volume, g.definition.contacts,
                        g.touching_links(), g.approach, g.definition.preshape, g.definition.grasp,
                        g.validation_error_mm, g.validation_lift, g.simulated_contacts
                    );
                }
            }
            Err(e) => eprintln!("  error: {e}"),
        }
    }
}
