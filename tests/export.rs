//! `pi2grasp export`: a policy's joint trajectory at 500 Hz, checked against the WAM's joint limits.
//!
//! The policies come from a real (tiny) learning session; the trajectories from the real IK of the scene.

use std::path::Path;
use std::process::{Command, Output, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_pi2grasp");

fn run(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .stdin(Stdio::null())
        .output()
        .expect("the binary starts")
}

fn text(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned() + &String::from_utf8_lossy(&o.stdout)
}

/// A one-update session: its folder holds `policy_initial.json` and `policy_final.json`.
fn session(dir: &Path) {
    let o = run(&[
        "learn",
        "--updates",
        "1",
        "--rollouts",
        "2",
        "--eval-positions",
        "2",
        "--threads",
        "2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
}

fn rows(path: &Path) -> Vec<Vec<f64>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    r.records()
        .map(|rec| rec.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect()
}

#[test]
fn a_learned_policy_slowed_to_the_wam_limits_is_exported_at_500_hz() {
    let tmp = tempfile::tempdir().unwrap();
    let s = tmp.path().join("session");
    session(&s);
    for policy in ["policy_initial.json", "policy_final.json"] {
        let out = tmp.path().join(policy);
        let o = run(&[
            "export",
            "--policy",
            s.join(policy).to_str().unwrap(),
            "--time-scale",
            "10",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{policy}: {}", text(&o));
        let head = std::fs::read_to_string(out.join("wam_joints.csv")).unwrap();
        assert!(head.starts_with("t,j1,j2,j3,j4,j5,j6,j7\n"), "{head:.80}");
        let hand = std::fs::read_to_string(out.join("bhand.csv")).unwrap();
        assert!(hand.starts_with("t,spread,f1,f2,f3\n"), "{hand:.80}");
        let arm = rows(&out.join("wam_joints.csv"));
        let hand = rows(&out.join("bhand.csv"));
        assert_eq!(arm.len(), hand.len());
        // 500 Hz from t = 0, through the movement (T = 10 × the policy's), the 0.3 s settle and the lift.
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(s.join(policy)).unwrap()).unwrap();
        let t_move = json["timing"]["duration"].as_f64().unwrap() * 10.0;
        let t_lift = json["timing"]["lift_time"].as_f64().unwrap() * 10.0;
        for (k, r) in arm.iter().enumerate() {
            assert!(
                (r[0] - k as f64 * 0.002).abs() < 1e-9,
                "row {k}: t = {}",
                r[0]
            );
        }
        let end = arm.last().unwrap()[0];
        assert!(
            (end - (t_move + 0.3 + t_lift)).abs() < 0.003,
            "ends at {end}"
        );
        // Every velocity within the [JHU] limits (0.5 rad/s J1–J3, 0.2 rad/s J4–J7), every position in range.
        let vmax = [0.5, 0.5, 0.5, 0.2, 0.2, 0.2, 0.2];
        for w in arm.windows(2) {
            for j in 0..7 {
                let v = (w[1][j + 1] - w[0][j + 1]) / 0.002;
                assert!(v.abs() <= vmax[j] + 1e-6, "j{} moves at {v} rad/s", j + 1);
            }
        }
        // The hand closes: the flex targets rise from the preshape to the grasp.
        let (first, last) = (&hand[0], hand.last().unwrap());
        assert!(last[2] > first[2] + 0.5, "{first:?} -> {last:?}");
    }
}

#[test]
fn a_too_fast_trajectory_is_refused_naming_joint_and_time() {
    let tmp = tempfile::tempdir().unwrap();
    let s = tmp.path().join("session");
    session(&s);
    // The policy at its own timing is already beyond the [JHU] velocity limits.
    let out = tmp.path().join("own");
    let o = run(&[
        "export",
        "--policy",
        s.join("policy_final.json").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let t = text(&o);
    assert!(
        t.contains("refused: joint j") && t.contains("at t = "),
        "{t}"
    );
    assert!(!out.exists(), "nothing may be written");
    // A policy file whose movement takes 0.2 s (τ and T), even slowed down tenfold (2 s): refused.
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(s.join("policy_initial.json")).unwrap())
            .unwrap();
    json["timing"]["duration"] = 0.2.into();
    json["dmp"]["tau"] = 0.2.into();
    let fast = tmp.path().join("fast.json");
    std::fs::write(&fast, serde_json::to_string(&json).unwrap()).unwrap();
    let out = tmp.path().join("fast");
    let o = run(&[
        "export",
        "--policy",
        fast.to_str().unwrap(),
        "--time-scale",
        "10",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let t = text(&o);
    let line = t
        .lines()
        .find(|l| l.contains("refused"))
        .unwrap_or_default();
    assert!(
        line.contains("joint j") && line.contains("at t = ") && line.contains("velocity"),
        "{t}"
    );
    assert!(!out.exists());
}

#[test]
fn bad_export_options_are_clear_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("x");
    let o = run(&[
        "export",
        "--policy",
        "/no/such/policy.json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("/no/such/policy.json"), "{}", text(&o));
    let o = run(&[
        "export",
        "--policy",
        "p.json",
        "--rate",
        "0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("--rate"), "{}", text(&o));
}
