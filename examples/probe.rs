use pi2grasp::grasp::policy::Timing;
use pi2grasp::grasp::*;
use pi2grasp::scene::{models_dir, Scene};
use rand::SeedableRng;
fn envf(k: &str) -> Option<f64> {
    std::env::var(k).ok().map(|v| v.parse().unwrap())
}
fn env4(k: &str) -> Option<[f64; 4]> {
    std::env::var(k).ok().map(|v| {
        let x: Vec<f64> = v.split(',').map(|s| s.parse().unwrap()).collect();
        [x[0], x[1], x[2], x[3]]
    })
}
fn main() {
    let dir = std::env::var("MODELS")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|_| models_dir());
    let scene_path = dir.join("scene_cylinder.xml");
    let scene = Scene::load(&scene_path).unwrap();
    let mut g = GraspDefinition::cylinder_power_grasp();
    let radius = envf("RADIUS").unwrap_or(0.035);
    if let Some(p) = env4("PRE") {
        g.preshape = p;
    }
    if let Some(p) = env4("GRASP") {
        g.grasp = p;
    }
    if let Some(gap) = envf("GAP") {
        g.palm_in_object.position[0] = -(radius + gap);
    }
    let mut timing = Timing::default();
    if let Some(v) = envf("DUR") {
        timing.duration = v;
    }
    if let Some(v) = envf("AD") {
        timing.approach_distance = v;
    }
    if let Some(v) = envf("AH") {
        timing.approach_height = v;
    }
    println!(
        "preshape {:?} grasp {:?} palm_in_object {:?} timing {:?}",
        g.preshape, g.grasp, g.palm_in_object.position, timing
    );
    let (r, c) = closed_grasp_reference(&scene, &g, 0.8).unwrap();
    println!("reference {:?} contacts {c}", r);
    g.object_in_palm = [r.x, r.y, r.z];
    let policy = GraspPolicy::initial(&g, &scene.object_nominal, timing).unwrap();
    let theta = policy.dmp.theta().to_vec();

    if std::env::var("GRID").is_ok() {
        use pi2grasp::robot::{ArmController, ArmGains, Ik};
        use pi2grasp::scene::sim::run_plan;
        let sc = Scene::load(&scene_path).unwrap();
        let task = GraspTask::new(
            Scene::load(&scene_path).unwrap(),
            policy.clone(),
            Box::new(RotatedGaussian::new(0.05, 0.005, 0.0).unwrap()),
            0,
            1,
        )
        .unwrap();
        let mut ik = Ik::new(
            sc.model.clone(),
            sc.wam.clone(),
            sc.hand.palm_site,
            sc.reach_posture(),
        )
        .unwrap();
        let (plan, _n_move) = task.plan(&mut ik, &theta).unwrap();
        let ctl = ArmController::new(ArmGains::default());
        let refv = nalgebra::Vector3::from(g.object_in_palm);
        let mut pts = vec![];
        for d in [-40.0, -20.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0, 30.0] {
            pts.push((d, 0.0));
        }
        for d in [-40.0, -20.0, -10.0, -5.0, 5.0, 10.0, 20.0, 40.0] {
            pts.push((0.0, d));
        }
        for (dx, dy) in pts {
            let mut data = sc.new_data().unwrap();
            sc.reset(&mut data).unwrap();
            sc.wam.set_q(&mut data, &plan.arm[0]);
            sc.hand
                .set_posture(&sc.model, &mut data, &plan.hand[0])
                .unwrap();
            sc.place_object(&mut data, dx * 1e-3, dy * 1e-3, 0.0);
            data.forward().unwrap();
            run_plan(&sc, &ctl, &mut data, &plan, timing.duration, |_| {}).unwrap();
            let e1 = (sc.object_in_palm(&data) - refv) * 1e3;
            let last = plan.tail(plan.arm.len() - 1);
            let _ = last;
            println!(
                "grid dx {dx:5.0} dy {dy:5.0}: err palm-frame [{:6.1} {:6.1} {:6.1}] |{:.1}|",
                e1.x,
                e1.y,
                e1.z,
                e1.norm()
            );
        }
        return;
    }
    let seed = envf("SEED").unwrap_or(5.0) as u64;
    let n = envf("N").unwrap_or(40.0) as usize;
    let alphas: Vec<f64> = std::env::var("ALPHAS")
        .map(|v| v.split(',').map(|s| s.parse().unwrap()).collect())
        .unwrap_or(vec![0.0, 45.0, 90.0, 135.0]);
    let mut summary = vec![];
    for alpha in alphas {
        let dist = RotatedGaussian::new(0.05, 0.005, alpha.to_radians()).unwrap();
        let task = GraspTask::new(
            Scene::load(&scene_path).unwrap(),
            policy.clone(),
            Box::new(dist),
            0,
            1,
        )
        .unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let (mut s, mut l, mut f) = (0, 0, 0);
        let t = std::time::Instant::now();
        let mut fails = vec![];
        for _ in 0..n {
            let o = dist.sample(&mut rng);
            let out = task.run(&theta, &o);
            if out.success {
                s += 1
            } else {
                fails.push(format!(
                    "({:.0},{:.0}|{:.1})",
                    o.dx * 1e3,
                    o.dy * 1e3,
                    out.relative_error_mm
                ));
            }
            if out.lift {
                l += 1
            }
            if out.fault.is_some() {
                f += 1;
                println!("{:?}", out.fault)
            }
        }
        println!(
            "alpha {alpha}: success {:.2} lift {:.2} faults {f}  {:.1} ms/rollout fails {}",
            s as f64 / n as f64,
            l as f64 / n as f64,
            t.elapsed().as_secs_f64() * 1e3 / n as f64,
            fails.join(" ")
        );
        summary.push(format!(
            "{alpha}:{:.2}/{:.2}",
            s as f64 / n as f64,
            l as f64 / n as f64
        ));
    }
    println!("SUMMARY {}", summary.join("  "));
}
