//! The robot on the real scene: forward kinematics against the DH product, IK, PD holding and tracking,
//! and the scripted grasp of the cylinder.

use nalgebra::{Isometry3, Matrix4, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use pi2grasp::grasp::scripted::{scripted_grasp, ScriptParams};
use pi2grasp::grasp::GraspDefinition;
use pi2grasp::mujoco::{Data, ObjType};
use pi2grasp::robot::{ArmController, ArmGains, Ik, IkError, WAM_DOF};
use pi2grasp::scene::sim::{run_plan, JointPlan};
use pi2grasp::scene::{models_dir, Scene};

fn scene() -> Scene {
    Scene::load(models_dir().join("scene_cylinder.xml")).expect("scene loads")
}

/// Standard (distal) DH: Rz(θ) Tz(d) Tx(a) Rx(α).
fn dh(theta: f64, d: f64, a: f64, alpha: f64) -> Matrix4<f64> {
    let (ct, st, ca, sa) = (theta.cos(), theta.sin(), alpha.cos(), alpha.sin());
    Matrix4::new(
        ct,
        -st * ca,
        st * sa,
        a * ct,
        st,
        ct * ca,
        -ct * sa,
        a * st,
        0.0,
        sa,
        ca,
        d,
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// libbarrett's WAM 7-DOF DH table (shared/reference/barrett.md, [LB]); row 7 with the tool plate's +π/2 folded
/// in (net α = 0) and the J7 frame at the wrist centre (d = 0), then the mount 0.06 m further ([JHU]).
fn dh_hand_mount(q: &[f64; WAM_DOF]) -> Matrix4<f64> {
    use std::f64::consts::FRAC_PI_2 as H;
    let rows = [
        (-H, 0.0, 0.0),
        (H, 0.0, 0.0),
        (-H, 0.045, 0.55),
        (H, -0.045, 0.0),
        (-H, 0.0, 0.3),
        (H, 0.0, 0.0),
        (0.0, 0.0, 0.0),
    ];
    let mut t = Matrix4::new_translation(&Vector3::new(0.0, 0.0, 0.346));
    for (i, (alpha, a, d)) in rows.iter().enumerate() {
        t *= dh(q[i], *d, *a, *alpha);
    }
    t * Matrix4::new_translation(&Vector3::new(0.0, 0.0, 0.06))
}

fn random_q(rng: &mut ChaCha8Rng, scene: &Scene, shrink: f64) -> [f64; WAM_DOF] {
    let (lo, hi) = scene.wam.limits();
    std::array::from_fn(|i| {
        let mid = 0.5 * (lo[i] + hi[i]);
        let half = 0.5 * (hi[i] - lo[i]) * shrink;
        rng.random_range(mid - half..mid + half)
    })
}

#[test]
fn forward_kinematics_matches_dh_product() {
    let scene = scene();
    let mut data = scene.new_data().unwrap();
    let mount = scene.model.id(ObjType::Site, "hand_mount").unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut worst_p, mut worst_r) = (0.0_f64, 0.0_f64);
    for _ in 0..100 {
        let q = random_q(&mut rng, &scene, 1.0);
        scene.wam.set_q(&mut data, &q);
        data.kinematics().unwrap();
        let t = dh_hand_mount(&q);
        let p = data.site_xpos(mount);
        let r = data.site_xmat(mount);
        worst_p = worst_p.max((p - t.fixed_view::<3, 1>(0, 3)).norm());
        worst_r = worst_r.max((r - t.fixed_view::<3, 3>(0, 0)).amax());
    }
    assert!(worst_p < 1e-6, "position error {worst_p:e} m");
    assert!(worst_r < 1e-6, "rotation error {worst_r:e}");
}

fn ik_for(scene: &Scene, _data: &Data) -> Ik {
    scene.palm_ik().unwrap()
}

#[test]
fn ik_reaches_reachable_poses_and_refuses_unreachable_ones() {
    let scene = scene();
    let data = scene.new_data().unwrap();
    let mut ik = ik_for(&scene, &data);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..30 {
        let q = random_q(&mut rng, &scene, 0.8);
        let target = ik.forward(&q).unwrap();
        // Seed near the answer, as along a trajectory: every joint off by up to ±0.3 rad.
        let seed: [f64; WAM_DOF] = std::array::from_fn(|i| q[i] + rng.random_range(-0.3..0.3));
        let sol = ik.solve(&target, &seed).expect("reachable pose");
        let reached = ik.forward(&sol.q).unwrap();
        let pe = (reached.translation.vector - target.translation.vector).norm();
        let re = reached.rotation.angle_to(&target.rotation);
        assert!(pe < 1e-3, "position error {pe} m");
        assert!(re < 0.5_f64.to_radians(), "orientation error {re} rad");
    }
    // 3 m from the shoulder: the WAM reaches about 1 m.
    let far = Isometry3::from_parts(Translation3::new(3.0, 0.0, 1.0), UnitQuaternion::identity());
    match ik.solve(&far, &scene.wam.q(&data)) {
        Err(IkError::Unreachable { pos_err_mm, .. }) => assert!(pos_err_mm > 1000.0),
        other => panic!("expected Unreachable, got {other:?}"),
    }
}

fn palm(scene: &Scene, data: &Data) -> Vector3<f64> {
    data.site_xpos(scene.hand.palm_site)
}

#[test]
fn arm_holds_posture_under_gravity() {
    let scene = scene();
    let mut data = scene.new_data().unwrap();
    let key = scene.model.id(ObjType::Key, "pregrasp").unwrap();
    data.reset_keyframe(key).unwrap();
    data.forward().unwrap();
    let q = scene.wam.q(&data);
    let start = palm(&scene, &data);
    let plan = JointPlan {
        dt: 0.01,
        arm: vec![q],
        hand: vec![scene.hand.posture(&data)],
    };
    let arm = ArmController::new(ArmGains::default());
    let mut worst = 0.0_f64;
    run_plan(&scene, &arm, &mut data, &plan, 2.0, |d| {
        worst = worst.max((palm(&scene, d) - start).norm())
    })
    .unwrap();
    assert!(worst < 1e-3, "palm drifted {worst} m");
}

#[test]
fn arm_tracks_a_minimum_jerk_joint_trajectory() {
    let scene = scene();
    let mut data = scene.new_data().unwrap();
    let key = scene.model.id(ObjType::Key, "pregrasp").unwrap();
    data.reset_keyframe(key).unwrap();
    data.forward().unwrap();
    let q0 = scene.wam.q(&data);
    // Towards the lift posture above the cylinder, turned 0.3 rad about the base (helper-measured, collision-free).
    let q1 = [0.3, 0.32418, 0.2, 1.30645, 0.2, -0.05983, 0.3];
    let n = 150;
    let arm_plan: Vec<[f64; WAM_DOF]> = (0..=n)
        .map(|i| {
            let s = i as f64 / n as f64;
            let m = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
            std::array::from_fn(|k| q0[k] + m * (q1[k] - q0[k]))
        })
        .collect();
    let hand = vec![scene.hand.posture(&data); arm_plan.len()];
    let plan = JointPlan {
        dt: 0.01,
        arm: arm_plan,
        hand,
    };
    let arm = ArmController::new(ArmGains::default());
    let mut worst = 0.0_f64;
    let t0 = data.time();
    run_plan(&scene, &arm, &mut data, &plan, 2.0, |d| {
        let (want, _, _) = plan.sample(d.time() - t0);
        let got = scene.wam.q(d);
        worst = worst.max(
            (0..WAM_DOF)
                .map(|k| (want[k] - got[k]).abs())
                .fold(0.0, f64::max),
        );
    })
    .unwrap();
    let end = scene.wam.q(&data);
    let final_err = (0..WAM_DOF)
        .map(|k| (end[k] - q1[k]).abs())
        .fold(0.0, f64::max);
    assert!(worst < 0.05, "tracking error up to {worst} rad");
    assert!(final_err < 0.005, "final error {final_err} rad");
}

#[test]
fn scripted_grasp_lifts_the_cylinder() {
    let scene = scene();
    let mut data = scene.new_data().unwrap();
    let mut ik = ik_for(&scene, &data);
    // The 3 mm reference: the hand closed at the planned pose on the object at its nominal pose, in the
    // script's (the learning task's) closing time.
    let params = ScriptParams::default();
    let grasp = pi2grasp::grasp::with_measured_reference(
        &scene,
        &GraspDefinition::cylinder_power_grasp(),
        params.close_time,
    )
    .unwrap();
    let out = scripted_grasp(
        &scene,
        &mut ik,
        &mut data,
        &grasp,
        &params,
        [0.0, 0.0],
        |_| {},
    )
    .expect("the script runs");
    assert!(
        out.object_rise >= 0.09,
        "object rose only {} m",
        out.object_rise
    );
    assert!(
        out.slip_during_hold < 0.003,
        "object slipped {} m in the palm",
        out.slip_during_hold
    );
    assert!(
        out.relative_error < 0.003,
        "object {} m from its planned place in the palm",
        out.relative_error
    );
    let _ = Rotation3::<f64>::identity();
}
