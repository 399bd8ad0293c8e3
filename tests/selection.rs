//! The session's result chosen on held-out draws (issue 36): with `select_draws` a session rolls its
//! initial and final policy out at its own held-out positions (`validation.csv`) and hands over the final
//! one unless it succeeds less often there (`policy_selected.json`); the files are the same whatever the
//! thread count, and `--force` removes them with the rest of the session.

use super::common::pi2grasp;

fn learn(out: &std::path::Path, extra: &[&str]) -> String {
    let mut args = vec![
        "learn",
        "--updates",
        "1",
        "--rollouts",
        "2",
        "--eval-positions",
        "2",
        "--success",
        "pickup",
        "--fresh",
        "0",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let (code, text) = pi2grasp(&args);
    assert_eq!(code, 0, "{text}");
    text
}

#[test]
fn a_session_hands_over_the_better_end_on_its_held_out_draws() {
    let tmp = tempfile::tempdir().unwrap();
    let a = tmp.path().join("a");
    let text = learn(&a, &["--select", "3", "--threads", "2"]);
    assert!(text.contains("selected: the "), "{text}");
    let validation = std::fs::read_to_string(a.join("validation.csv")).unwrap();
    let mut lines = validation.lines();
    assert_eq!(
        lines.next(),
        Some("policy,index,dx_cm,dy_cm,success,lift,fault")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 6, "{validation}");
    // The same three positions for both policies.
    for i in 0..3 {
        assert_eq!(rows[i][0], "initial");
        assert_eq!(rows[i + 3][0], "final");
        assert_eq!(rows[i][1..4], rows[i + 3][1..4], "{validation}");
    }
    // The rule, counted here from the file: the final policy unless it picks up less often.
    let lifts = |p: &str| rows.iter().filter(|r| r[0] == p && r[5] == "true").count();
    let expected = if lifts("final") < lifts("initial") {
        "policy_initial.json"
    } else {
        "policy_final.json"
    };
    assert_eq!(
        std::fs::read(a.join("policy_selected.json")).unwrap(),
        std::fs::read(a.join(expected)).unwrap()
    );
    assert!(text.contains(&format!(
        "the initial succeeds at {}, the final at {}",
        lifts("initial"),
        lifts("final")
    )));
    // A pickup session records its exploration's pick-up rate.
    let curve = std::fs::read_to_string(a.join("learning_curve.csv")).unwrap();
    assert!(
        curve
            .lines()
            .next()
            .unwrap()
            .contains(",exploration_lift_success_rate,"),
        "{curve}"
    );
    // One thread: the same files.
    let b = tmp.path().join("b");
    learn(&b, &["--select", "3", "--threads", "1"]);
    for f in ["validation.csv", "policy_selected.json"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f}"
        );
    }
    // The cylinder does not select unless told; --force removes the old selection with the session.
    let text = learn(&a, &["--force"]);
    assert!(!text.contains("selected:"), "{text}");
    assert!(!a.join("validation.csv").exists() && !a.join("policy_selected.json").exists());
    // The key is checked like every other.
    let cfg = tmp.path().join("bad.toml");
    std::fs::write(&cfg, "select_draws = 1000000\n").unwrap();
    let (code, text) = pi2grasp(&["learn", "--config", cfg.to_str().unwrap()]);
    assert_ne!(code, 0, "{text}");
    assert!(text.contains("select_draws"), "{text}");
}
