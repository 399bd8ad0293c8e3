//! DMPs: training on minimum-jerk demonstrations, generalisation, integration, serialisation, orientations.

use approx::assert_relative_eq;
use nalgebra::{DVector, UnitQuaternion, Vector3};
use pi2grasp::dmp::{
    min_jerk_1d, unwrap_rotation_vectors, DimSet, Dmp, DmpError, DmpParams, ForcingScaling, Gating,
    Integrator, ParamSelection, PiecewiseMinJerk, RelativeOrientation, Trajectory,
};

fn v(x: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(x)
}

/// The grasp task's initial trajectory, 10-D: 3 position, 3 rotation vector, 4 hand joints (spread + 3 flex).
/// Phase 1 (0..T/2) moves the end-effector with the hand in pre-shape; phase 2 closes the hand.
fn two_phase(dt: f64) -> Trajectory {
    let start = v(&[0.4, -0.2, 0.3, 0.0, 0.0, 0.0, 0.0, 0.3, 0.3, 0.3]);
    let pre = v(&[0.6, 0.1, 0.15, 0.1, -0.2, 0.3, 0.0, 0.3, 0.3, 0.3]);
    let grasp = v(&[0.6, 0.1, 0.15, 0.1, -0.2, 0.3, 0.0, 1.4, 1.3, 1.5]);
    PiecewiseMinJerk::new(vec![start, pre, grasp], vec![0.75, 0.75])
        .unwrap()
        .sample(dt)
        .unwrap()
}

#[test]
fn min_jerk_endpoints_are_at_rest() {
    // Flash & Hogan 1985: zero velocity and acceleration at both ends, half-way at T/2, peak speed 1.875 Δ/T.
    let (y, yd, ydd) = min_jerk_1d(1.0, 3.0, 2.0, 0.0);
    assert_eq!((y, yd, ydd), (1.0, 0.0, 0.0));
    let (y, yd, ydd) = min_jerk_1d(1.0, 3.0, 2.0, 2.0);
    assert_relative_eq!(y, 3.0);
    assert_relative_eq!(yd, 0.0, epsilon = 1e-12);
    assert_relative_eq!(ydd, 0.0, epsilon = 1e-12);
    let (y, yd, _) = min_jerk_1d(1.0, 3.0, 2.0, 1.0);
    assert_relative_eq!(y, 2.0);
    assert_relative_eq!(yd, 1.875 * 2.0 / 2.0);
}

#[test]
fn piecewise_min_jerk_holds_dimensions_between_equal_via_points() {
    let t = two_phase(0.01);
    assert_eq!(t.n_steps(), 151);
    assert_eq!(t.n_dims(), 10);
    for k in 0..t.n_steps() {
        // Hand joints hold still in phase 1, the end-effector in phase 2.
        if t.ts[k] <= 0.75 {
            assert_eq!(t.ys[(k, 8)], 0.3);
        } else {
            assert_relative_eq!(t.ys[(k, 0)], 0.6, epsilon = 1e-12);
            assert_relative_eq!(t.yds[(k, 0)], 0.0, epsilon = 1e-12);
        }
    }
    assert!(PiecewiseMinJerk::new(vec![v(&[0.0])], vec![]).is_err());
    assert!(PiecewiseMinJerk::new(vec![v(&[0.0]), v(&[1.0])], vec![-1.0]).is_err());
    assert!(PiecewiseMinJerk::new(vec![v(&[0.0]), v(&[1.0, 2.0])], vec![1.0]).is_err());
}

#[test]
fn trained_dmp_reproduces_min_jerk_and_ends_at_goal() {
    // Requirement of issue 3: RMS error < 1 % of the range, and the end point at the goal.
    let demo = PiecewiseMinJerk::single(v(&[0.0, 1.0, -0.5]), v(&[1.0, 3.0, -0.6]), 1.0)
        .unwrap()
        .sample(0.001)
        .unwrap();
    let (dmp, report) = Dmp::train(DmpParams::default(), &demo).unwrap();
    println!(
        "single min-jerk: relative RMS {:?}, end error {:?}",
        report.position_rms_relative, report.end_error
    );
    let range = demo.range();
    for d in 0..3 {
        assert!(
            report.position_rms_relative[d] < 0.01,
            "dim {d}: {}",
            report.position_rms_relative[d]
        );
        assert!(
            report.end_error[d] < 0.01 * range[d],
            "dim {d}: {}",
            report.end_error[d]
        );
    }
    // Integrated well past τ, the DMP converges to the goal.
    let long = dmp.integrate_for(0.001, 3.0, Integrator::Rk4).unwrap();
    for d in 0..3 {
        assert_relative_eq!(long.last()[d], dmp.goal()[d], epsilon = 1e-4 * range[d]);
    }
}

#[test]
fn trained_dmp_reproduces_the_two_phase_grasp_trajectory() {
    let demo = two_phase(0.002);
    let (dmp, report) = Dmp::train(DmpParams::default(), &demo).unwrap();
    println!(
        "two-phase 10-D: relative RMS {:?}",
        report.position_rms_relative
    );
    println!("two-phase 10-D: end error {:?}", report.end_error);
    // Dimension 6 (spread) never moves: unit scaling, zero weights, exactly still.
    assert_eq!(dmp.scaling()[6], ForcingScaling::Unit);
    assert!(report.position_rms[6] < 1e-12);
    for d in 0..10 {
        assert!(
            report.position_rms_relative[d] < 0.01,
            "dim {d}: {}",
            report.position_rms_relative[d]
        );
    }
}

#[test]
fn dimension_with_equal_start_and_goal_is_still_shaped() {
    // A joint that moves out and back (g = y0): with (g − y0) scaling it could never be fitted.
    let demo = PiecewiseMinJerk::new(vec![v(&[0.0]), v(&[0.5]), v(&[0.0])], vec![0.5, 0.5])
        .unwrap()
        .sample(0.001)
        .unwrap();
    let (dmp, report) = Dmp::train(DmpParams::default(), &demo).unwrap();
    assert_eq!(dmp.scaling()[0], ForcingScaling::Unit);
    println!(
        "out-and-back: relative RMS {:?}",
        report.position_rms_relative
    );
    assert!(report.position_rms_relative[0] < 0.02);
}

#[test]
fn new_goal_moves_the_end_point_and_keeps_the_shape() {
    let demo = PiecewiseMinJerk::single(v(&[0.0, 1.0]), v(&[1.0, 3.0]), 1.0)
        .unwrap()
        .sample(0.005)
        .unwrap();
    let (mut dmp, _) = Dmp::train(DmpParams::default(), &demo).unwrap();
    let before = dmp.integrate_for(0.005, 1.5, Integrator::Rk4).unwrap();
    let new_goal = [2.5, 0.0];
    dmp.set_goal(&new_goal).unwrap();
    let after = dmp.integrate_for(0.005, 1.5, Integrator::Rk4).unwrap();
    for (d, &g) in new_goal.iter().enumerate() {
        let y0 = dmp.y0()[d];
        // With (g − y0) scaling the system is linear in (g − y0): the shape scales exactly.
        let ratio = (g - y0) / (demo.last()[d] - y0);
        for k in 0..before.n_steps() {
            assert_relative_eq!(
                after.ys[(k, d)] - y0,
                ratio * (before.ys[(k, d)] - y0),
                epsilon = 1e-9
            );
        }
        assert!((after.last()[d] - g).abs() < 0.01 * (g - y0).abs());
    }
}

#[test]
fn tau_scales_the_duration() {
    let demo = PiecewiseMinJerk::single(v(&[0.0]), v(&[1.0]), 1.0)
        .unwrap()
        .sample(0.002)
        .unwrap();
    let (mut dmp, _) = Dmp::train(DmpParams::default(), &demo).unwrap();
    let fast = dmp.integrate(0.002, 501, Integrator::Rk4).unwrap();
    dmp.set_tau(2.0).unwrap();
    let slow = dmp.integrate(0.002, 1001, Integrator::Rk4).unwrap();
    for k in 0..fast.n_steps() {
        // y_slow(2t) = y_fast(t), ẏ_slow(2t) = ẏ_fast(t) / 2 (RK4 error only).
        assert_relative_eq!(slow.ys[(2 * k, 0)], fast.ys[(k, 0)], epsilon = 1e-6);
        assert_relative_eq!(slow.yds[(2 * k, 0)], 0.5 * fast.yds[(k, 0)], epsilon = 1e-5);
    }
    assert!(dmp.set_tau(0.0).is_err());
    assert!(dmp.set_tau(f64::NAN).is_err());
}

#[test]
fn euler_converges_to_rk4() {
    let demo = PiecewiseMinJerk::single(v(&[0.0]), v(&[1.0]), 1.0)
        .unwrap()
        .sample(0.01)
        .unwrap();
    let (dmp, _) = Dmp::train(DmpParams::default(), &demo).unwrap();
    let rk = dmp.integrate(0.0001, 10_001, Integrator::Rk4).unwrap();
    let err = |dt: f64| {
        let n = (1.0 / dt).round() as usize + 1;
        let e = dmp.integrate(dt, n, Integrator::Euler).unwrap();
        (e.last()[0] - rk.last()[0])
            .abs()
            .max((e.ys[(n / 2, 0)] - rk.ys[(5000, 0)]).abs())
    };
    let (e1, e2) = (err(0.01), err(0.001));
    // First order: ten times smaller step, about ten times smaller error.
    assert!(e2 < e1 / 5.0, "{e1} {e2}");
}

#[test]
fn theta_access_and_policy_structure() {
    let demo = two_phase(0.01);
    let (dmp, _) = Dmp::train(DmpParams::default(), &demo).unwrap();
    assert_eq!(dmp.n_theta(), 100);
    assert_eq!(dmp.n_params(ParamSelection::ShapeAndGoal), 110);
    let mut theta = dmp.theta().to_vec();
    theta[15] += 1.0;
    let d2 = dmp.with_params(ParamSelection::Shape, &theta).unwrap();
    assert_eq!(d2.theta()[15], dmp.theta()[15] + 1.0);
    let p = dmp.params_vector(ParamSelection::ShapeAndGoal);
    assert_eq!(&p[100..], dmp.goal());
    assert!(matches!(
        dmp.with_params(ParamSelection::Shape, &theta[..99]),
        Err(DmpError::SizeMismatch { .. })
    ));
    let mut bad = theta.clone();
    bad[0] = f64::NAN;
    assert!(dmp.with_params(ParamSelection::Shape, &bad).is_err());

    let s = dmp
        .policy_structure(ParamSelection::Shape, 0.01, 151)
        .unwrap();
    assert_eq!(
        (s.n_params(), s.n_steps(), s.blocks().len()),
        (100, 151, 10)
    );
    // [g_t]_j = ψ_j x (g − y0) / Σψ: sums to x (g − y0) over j.
    let b = &s.blocks()[0];
    let x = dmp.canonical().phase(0.5, dmp.tau());
    let sum: f64 = b.basis_vectors.row(50).iter().sum();
    assert_relative_eq!(sum, x * (dmp.goal()[0] - dmp.y0()[0]), epsilon = 1e-12);
    let sg = dmp
        .policy_structure(ParamSelection::ShapeAndGoal, 0.01, 151)
        .unwrap();
    assert_eq!(sg.uncovered(), (100..110).collect::<Vec<_>>());
}

#[test]
fn a_goal_subset_is_laid_out_after_theta_in_dimension_order() {
    let (dmp, _) = Dmp::train(DmpParams::default(), &two_phase(0.01)).unwrap();
    let sel = ParamSelection::ShapeAndGoals(DimSet::new(&[4, 0, 1]).unwrap());
    assert_eq!(sel.goal_dims(10), vec![0, 1, 4]);
    assert_eq!(dmp.n_params(sel), 103);
    let mut p = dmp.params_vector(sel);
    assert_eq!(&p[100..], &[dmp.goal()[0], dmp.goal()[1], dmp.goal()[4]]);
    p[101] += 0.05;
    let moved = dmp.with_params(sel, &p).unwrap();
    let mut want = dmp.goal().to_vec();
    want[1] += 0.05;
    assert_eq!(moved.goal(), want.as_slice());
    assert_eq!(moved.theta(), dmp.theta());
    // The goal entries are not covered by any time-step block: PI² updates them from the total cost.
    let s = dmp.policy_structure(sel, 0.01, 151).unwrap();
    assert_eq!(s.uncovered(), vec![100, 101, 102]);
    // Serialised as a list of indices; bad lists are errors that say why.
    let json = serde_json::to_string(&sel).unwrap();
    assert_eq!(json, r#"{"shape_and_goals":[0,1,4]}"#);
    assert_eq!(serde_json::from_str::<ParamSelection>(&json).unwrap(), sel);
    let twice = serde_json::from_str::<ParamSelection>(r#"{"shape_and_goals":[1,1]}"#);
    assert!(twice.unwrap_err().to_string().contains("listed twice"));
    let big = ParamSelection::ShapeAndGoals(DimSet::new(&[12]).unwrap());
    assert!(big
        .check(10)
        .unwrap_err()
        .to_string()
        .contains("dimension 12"));
    assert!(DimSet::new(&[64]).is_err());
}

#[test]
fn sigmoid_gating_keeps_the_forcing_terms_authority_late_in_the_movement() {
    let demo = two_phase(0.01);
    let sigmoid = DmpParams {
        gating: Gating::Sigmoid {
            centre: 1.0,
            steepness: 20.0,
        },
        ..DmpParams::default()
    };
    let (phase_dmp, _) = Dmp::train(DmpParams::default(), &demo).unwrap();
    let (sig_dmp, report) = Dmp::train(sigmoid, &demo).unwrap();
    // Still reproduces the demonstration.
    for r in &report.position_rms_relative {
        assert!(*r < 0.01, "{r}");
    }
    // The same unit change of the last basis function's weight moves the end of the movement far more under
    // the sigmoid gate than under the phase gate (x(τ) = 0.01).
    let end_shift = |dmp: &Dmp| {
        let base = dmp.integrate(0.01, 151, Integrator::Rk4).unwrap();
        let mut theta = dmp.theta().to_vec();
        theta[9] += 1.0;
        let moved = dmp
            .with_params(ParamSelection::Shape, &theta)
            .unwrap()
            .integrate(0.01, 151, Integrator::Rk4)
            .unwrap();
        (moved.ys[(150, 0)] - base.ys[(150, 0)]).abs()
    };
    let (a, b) = (end_shift(&phase_dmp), end_shift(&sig_dmp));
    assert!(b > 20.0 * a, "phase gate {a}, sigmoid gate {b}");
    assert_relative_eq!(
        Gating::Sigmoid {
            centre: 1.0,
            steepness: 20.0
        }
        .value(1.5, 1.5, 0.0),
        0.5
    );
    let bad = DmpParams {
        gating: Gating::Sigmoid {
            centre: 1.0,
            steepness: f64::NAN,
        },
        ..DmpParams::default()
    };
    assert!(Dmp::train(bad, &demo).is_err());
}

#[test]
fn a_gate_on_some_dimensions_leaves_the_others_phase_gated() {
    // The hand joints (6–9) under the sigmoid gate, the rest under the phase: each dimension trains and
    // integrates exactly as in the DMP whose gate it shares, and its θ acts through that gate (issue 26).
    let demo = two_phase(0.01);
    let sigmoid = Gating::Sigmoid {
        centre: 0.9,
        steepness: 40.0,
    };
    let all = DmpParams {
        gating: sigmoid,
        ..DmpParams::default()
    };
    let hand = DmpParams {
        gated_dims: Some(DimSet::new(&[6, 7, 8, 9]).unwrap()),
        ..all
    };
    let (phase_dmp, _) = Dmp::train(DmpParams::default(), &demo).unwrap();
    let (all_dmp, _) = Dmp::train(all, &demo).unwrap();
    let (hand_dmp, _) = Dmp::train(hand, &demo).unwrap();
    let run = |dmp: &Dmp| dmp.integrate(0.01, 151, Integrator::Rk4).unwrap();
    let (p, a, h) = (run(&phase_dmp), run(&all_dmp), run(&hand_dmp));
    for d in 0..10 {
        let like = if d >= 6 { &a } else { &p };
        for k in 0..151 {
            assert_relative_eq!(h.ys[(k, d)], like.ys[(k, d)], epsilon = 1e-12);
        }
    }
    assert_eq!(&hand_dmp.theta()[..60], &phase_dmp.theta()[..60]);
    assert_eq!(&hand_dmp.theta()[60..], &all_dmp.theta()[60..]);
    // The policy structure PI² projects with uses each dimension's own gate.
    let s_hand = hand_dmp
        .policy_structure(ParamSelection::Shape, 0.01, 151)
        .unwrap();
    let s_phase = phase_dmp
        .policy_structure(ParamSelection::Shape, 0.01, 151)
        .unwrap();
    let s_all = all_dmp
        .policy_structure(ParamSelection::Shape, 0.01, 151)
        .unwrap();
    assert_eq!(
        s_hand.blocks()[0].basis_vectors,
        s_phase.blocks()[0].basis_vectors
    );
    assert_eq!(
        s_hand.blocks()[7].basis_vectors,
        s_all.blocks()[7].basis_vectors
    );
    assert_ne!(
        s_hand.blocks()[7].basis_vectors,
        s_phase.blocks()[7].basis_vectors
    );
    // Round trip, and a dimension beyond the DMP is an error that names the field.
    let back = Dmp::from_json(&hand_dmp.to_json().unwrap()).unwrap();
    assert_eq!(back, hand_dmp);
    let bad = DmpParams {
        gated_dims: Some(DimSet::new(&[10]).unwrap()),
        ..all
    };
    match Dmp::train(bad, &demo) {
        Err(DmpError::InvalidParameter(e)) => assert_eq!(e.key(), Some("gated_dims")),
        other => panic!("expected an invalid gated_dims, got {other:?}"),
    }
}

#[test]
fn json_round_trip_is_exact_and_validated() {
    let (dmp, _) = Dmp::train(DmpParams::default(), &two_phase(0.01)).unwrap();
    let json = dmp.to_json().unwrap();
    let back = Dmp::from_json(&json).unwrap();
    assert_eq!(back, dmp);
    let a = dmp.integrate(0.01, 151, Integrator::Rk4).unwrap();
    let b = back.integrate(0.01, 151, Integrator::Rk4).unwrap();
    assert_eq!(a, b);
    // Invalid files are errors, not panics.
    assert!(Dmp::from_json(&json.replace("\"n_basis\": 10", "\"n_basis\": 0")).is_err());
    assert!(Dmp::from_json(&json.replacen("\"tau\"", "\"bogus\": 1, \"tau\"", 1)).is_err());
    assert!(Dmp::from_json("{}").is_err());
}

#[test]
fn invalid_parameters_are_errors() {
    let p = DmpParams {
        alpha_z: -1.0,
        ..DmpParams::default()
    };
    match Dmp::new(p, &[0.0], &[1.0], 1.0) {
        Err(DmpError::InvalidParameter(e)) => assert_eq!(e.key(), Some("alpha_z")),
        other => panic!("{other:?}"),
    }
    assert!(Dmp::new(
        DmpParams {
            n_basis: 0,
            ..DmpParams::default()
        },
        &[0.0],
        &[1.0],
        1.0
    )
    .is_err());
    assert!(Dmp::new(DmpParams::default(), &[0.0], &[1.0, 2.0], 1.0).is_err());
    assert!(Dmp::new(DmpParams::default(), &[], &[], 1.0).is_err());
    let d = Dmp::new(DmpParams::default(), &[0.0], &[1.0], 1.0).unwrap();
    assert!(d.integrate(0.0, 10, Integrator::Rk4).is_err());
    assert!(d.integrate(0.01, 0, Integrator::Rk4).is_err());
}

#[test]
fn rotation_vectors_round_trip_relative_to_a_reference() {
    let reference = UnitQuaternion::from_euler_angles(0.3, -1.0, 2.0);
    let frame = RelativeOrientation::new(reference);
    assert_relative_eq!(
        frame.to_rotation_vector(&reference),
        Vector3::zeros(),
        epsilon = 1e-12
    );
    let r = Vector3::new(0.2, -0.4, 0.1);
    let q = frame.to_quaternion(&r);
    assert_relative_eq!(frame.to_rotation_vector(&q), r, epsilon = 1e-12);
    // q and −q are the same rotation.
    let neg = UnitQuaternion::new_unchecked(-q.into_inner());
    assert_relative_eq!(frame.to_rotation_vector(&neg), r, epsilon = 1e-12);
    let m = frame.to_rotation(&r);
    assert_relative_eq!(frame.rotation_to_vector(&m), r, epsilon = 1e-12);
    // A sequence through the π flip is made continuous.
    let axis = Vector3::z();
    let mut seq: Vec<Vector3<f64>> = (0..10)
        .map(|k| frame.to_rotation_vector(&frame.to_quaternion(&(axis * (2.8 + 0.1 * k as f64)))))
        .collect();
    unwrap_rotation_vectors(&mut seq);
    for (k, r) in seq.iter().enumerate() {
        assert_relative_eq!(r.z, 2.8 + 0.1 * k as f64, epsilon = 1e-9);
    }
}

#[test]
fn changing_the_scaling_keeps_the_trajectory() {
    let (mut dmp, _) = Dmp::train(DmpParams::default(), &two_phase(0.01)).unwrap();
    let before = dmp.integrate(0.01, 151, Integrator::Rk4).unwrap();
    dmp.set_scaling(&[ForcingScaling::Unit; 10]).unwrap();
    let after = dmp.integrate(0.01, 151, Integrator::Rk4).unwrap();
    assert!((before.ys.clone() - after.ys).amax() < 1e-12);
    // Back to goal-offset scaling is refused for the dimension that does not move (6), and nothing changes.
    let theta = dmp.theta().to_vec();
    assert!(dmp.set_scaling(&[ForcingScaling::GoalOffset; 10]).is_err());
    assert_eq!(dmp.theta(), &theta[..]);
}

#[test]
fn trajectories_and_min_jerk_specs_are_validated_on_load() {
    let t = two_phase(0.05);
    let json = serde_json::to_string(&t).unwrap();
    assert_eq!(serde_json::from_str::<Trajectory>(&json).unwrap(), t);
    let mut bad = t.clone();
    bad.ts[3] = bad.ts[2]; // non-increasing times
    assert!(serde_json::from_str::<Trajectory>(&serde_json::to_string(&bad).unwrap()).is_err());
    let spec = PiecewiseMinJerk::single(v(&[0.0]), v(&[1.0]), 1.0).unwrap();
    let json = serde_json::to_string(&spec).unwrap();
    assert_eq!(
        serde_json::from_str::<PiecewiseMinJerk>(&json).unwrap(),
        spec
    );
    assert!(serde_json::from_str::<PiecewiseMinJerk>(&json.replace("[1.0]", "[-1.0]")).is_err());
}
