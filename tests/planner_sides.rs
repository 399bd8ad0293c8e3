//! A grasp from every side (issue 36, item 3): the benchmark's five objects beyond the nine (a thin bottle, a
//! can lying on its side, a cone frustum mesh, a banana of three capsules, a wine-glass mesh) are written as
//! docs/objects.md says, their `object_centre` sits at the centre of mass MuJoCo 2.2.2 compiles, and the
//! planner's defaults find a grasp for one that its geom-centre targets could not grasp.

use pi2grasp::mujoco::ObjType;
use pi2grasp::planner::{plan_grasps_report, PlannerConfig};
use pi2grasp::scene::objects::load_object_file;

const NEW_OBJECTS: [&str; 5] = [
    "thin-bottle",
    "lying-can",
    "cone-frustum",
    "banana",
    "wine-glass",
];

fn path(name: &str) -> String {
    format!("{}/models/objects/{name}.xml", env!("CARGO_MANIFEST_DIR"))
}

/// Each new object's `object_centre` lies within 0.5 mm of the body's compiled centre of mass (`body_ipos`):
/// for meshes MuJoCo computes the inertia itself (scripts/make_mesh_objects.py's COMPILED_CENTRE).
#[test]
fn new_objects_centre_is_the_compiled_centre_of_mass() {
    for name in NEW_OBJECTS {
        let scene = load_object_file(std::path::Path::new(&path(name))).expect("the object loads");
        let model = scene.compile_model().expect("the object compiles");
        let body = model.id(ObjType::Body, "object").expect("body object");
        // SAFETY: body_ipos holds 3 × nbody numbers of a compiled model and `body` < nbody.
        let ipos = unsafe { std::slice::from_raw_parts(model.ffi().body_ipos.add(3 * body), 3) };
        let site = scene.shape.centre;
        let off =
            ((ipos[0] - site.x).powi(2) + (ipos[1] - site.y).powi(2) + (ipos[2] - site.z).powi(2))
                .sqrt();
        eprintln!(
            "{name}: compiled centre {:.5} {:.5} {:.5}, site {:.5} {:.5} {:.5}",
            ipos[0], ipos[1], ipos[2], site.x, site.y, site.z
        );
        assert!(
            off < 5e-4,
            "{name}: object_centre {off} m from the compiled centre"
        );
    }
}

/// The can lying on its side, which the grid cannot grasp (its horizontal approaches put the wrist under the
/// table, its approaches from above close the fingers into it), gets grasps from the side pass: from above
/// or oblique, standoffs up to 6 cm, fingers resting on the table, the pass's robustness floor 0.4. Measured
/// (issue 36): the defaults accept 5 (robustness 0.5, elevation 45°, standoffs 3–6 cm), in about 10 s.
#[test]
fn lying_can_gets_a_grasp_from_the_side_pass() {
    let scene =
        load_object_file(std::path::Path::new(&path("lying-can"))).expect("the object loads");
    let config = PlannerConfig::default();
    let report = plan_grasps_report(&scene, &config).expect("a grasp of the lying can");
    assert!(!report.grasps.is_empty());
    assert!(report
        .grasps
        .iter()
        .all(|g| g.approach.elevation_deg >= 45.0 - 1e-9));
}
