//! `pi2grasp check` on real runs: two `eval`s of one seed pass with p = 1 everywhere, the committed
//! α = 45° cylinder policy with its palm goal moved 2 cm away from the object fails, its JUnit file parses,
//! a shuffled copy falls back to Fisher's test and passes, and bad folders are errors, not drops.

use std::path::{Path, PathBuf};

use pi2grasp::grasp::GraspPolicy;

use crate::common::pi2grasp;

/// The committed initial policy of fig3's α = 45°, seed 1 session (it succeeds on most positions but
/// leans on its goal: moved 2 cm back along the approach it misses about a third more).
fn committed_policy() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("results/fig3/sessions/alpha_45_seed_1/policy_initial.json")
}

fn eval(policy: &Path, out: &Path, trials: usize) {
    let (code, text) = pi2grasp(&[
        "eval",
        "--policy",
        policy.to_str().unwrap(),
        "--trials",
        &trials.to_string(),
        "--seed",
        "7",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
}

fn check(args: &[&str]) -> (i32, String) {
    let mut all = vec!["check"];
    all.extend_from_slice(args);
    pi2grasp(&all)
}

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn check_passes_on_one_seed_twice_and_fails_on_a_moved_goal() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let trials = 30;
    eval(&committed_policy(), &t.join("a"), trials);
    eval(&committed_policy(), &t.join("b"), trials);
    // The goal moved 2 cm back along the approach (−x, away from the object).
    let mut moved =
        GraspPolicy::from_json(&std::fs::read_to_string(committed_policy()).unwrap()).unwrap();
    let mut goal = moved.dmp.goal().to_vec();
    goal[0] -= 0.02;
    moved.dmp.set_goal(&goal).unwrap();
    let moved_path = t.join("policy_moved.json");
    std::fs::write(&moved_path, moved.to_json().unwrap()).unwrap();
    eval(&moved_path, &t.join("moved"), trials);

    let s = |p: &Path| p.to_str().unwrap().to_string();
    let (code, text) = check(&[
        &s(&t.join("a")),
        &s(&t.join("b")),
        "--json",
        &s(&t.join("same.json")),
    ]);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("check passed"), "{text}");
    let same = read_json(&t.join("same.json"));
    let cells = same["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 2, "eval.csv: success and lift");
    for c in cells {
        assert_eq!(c["test"], "mcnemar", "same positions: paired");
        assert_eq!(c["p"].as_f64(), Some(1.0));
        assert_eq!(c["verdict"], "ok");
    }

    let junit = t.join("check.xml");
    let (code, text) = check(&[
        &s(&t.join("a")),
        &s(&t.join("moved")),
        "--junit",
        &s(&junit),
        "--out",
        &s(&t.join("report")),
    ]);
    assert_eq!(code, 1, "a drop exits 1: {text}");
    assert!(text.contains("check FAILED"), "{text}");
    assert!(!text.contains("error:"), "a drop is not an error: {text}");
    let report = read_json(&t.join("report/check.json"));
    let success = report["cells"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["outcome"] == "success")
        .unwrap()
        .clone();
    assert_eq!(success["verdict"], "drop", "{success}");
    assert!(success["p_holm"].as_f64().unwrap() <= 0.05);
    let (b, c) = (
        success["baseline"]["rate"].as_f64().unwrap(),
        success["candidate"]["rate"].as_f64().unwrap(),
    );
    assert!(b - c >= 0.15, "moved goal: {b} -> {c}");
    // The JUnit file parses: one test case per cell, a failure for the drop.
    let xml = std::fs::read_to_string(&junit).unwrap();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let cases: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("testcase"))
        .collect();
    assert_eq!(cases.len(), 2);
    let failed: Vec<_> = cases
        .iter()
        .filter(|n| n.children().any(|c| c.has_tag_name("failure")))
        .map(|n| n.attribute("name").unwrap().to_string())
        .collect();
    assert!(failed.contains(&"success".to_string()), "{failed:?}");
    let suite = doc
        .descendants()
        .find(|n| n.has_tag_name("testsuite"))
        .unwrap();
    assert_eq!(
        suite.attribute("failures"),
        Some(failed.len().to_string().as_str())
    );

    // A margin larger than the drop cannot alarm.
    let wide = format!("{:.2}", b - c + 0.05);
    let (code, text) = check(&[
        &s(&t.join("a")),
        &s(&t.join("moved")),
        "--margin",
        &wide,
        "--json",
        &s(&t.join("m.json")),
    ]);
    assert_eq!(code, 0, "--margin {wide}: {text}");

    // Shuffled control: the same outcomes under other trial ids (rows permuted, ids kept in order) are
    // not paired any more; Fisher's test on equal counts cannot alarm.
    let text = std::fs::read_to_string(t.join("a/eval.csv")).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    let header = lines.remove(0);
    lines.reverse();
    let mut shuffled = vec![header.to_string()];
    for (i, l) in lines.iter().enumerate() {
        let rest = l.split_once(',').unwrap().1;
        shuffled.push(format!("{i},{rest}"));
    }
    std::fs::create_dir_all(t.join("shuffled")).unwrap();
    std::fs::write(t.join("shuffled/eval.csv"), shuffled.join("\n") + "\n").unwrap();
    let (code, text) = check(&[
        &s(&t.join("a")),
        &s(&t.join("shuffled")),
        "--json",
        &s(&t.join("sh.json")),
    ]);
    assert_eq!(code, 0, "{text}");
    for c in read_json(&t.join("sh.json"))["cells"].as_array().unwrap() {
        assert_eq!(c["test"], "fisher");
        assert!(c["p"].as_f64().unwrap() >= 0.5);
    }
}

#[test]
fn check_of_committed_results_against_themselves_passes() {
    let tmp = tempfile::tempdir().unwrap();
    let fig3 = Path::new(env!("CARGO_MANIFEST_DIR")).join("results/fig3");
    let f = fig3.to_str().unwrap();
    let json = tmp.path().join("c.json");
    let (code, text) = check(&[f, f, "--json", json.to_str().unwrap()]);
    assert_eq!(code, 0, "{text}");
    let report = read_json(&json);
    let cells = report["cells"].as_array().unwrap();
    // fresh.csv (success and lift of 18 policies) and every session's evaluation.csv.
    assert!(cells
        .iter()
        .any(|c| c["file"] == "fresh.csv" && c["test"] == "fisher"));
    assert!(cells
        .iter()
        .any(|c| c["file"] == "sessions/alpha_45_seed_1/evaluation.csv" && c["test"] == "mcnemar"));
    assert!(cells.iter().all(|c| c["verdict"] == "ok"));
    assert_eq!(report["drops"], 0);
}

#[test]
fn bad_folders_are_errors_not_drops() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let good = Path::new(env!("CARGO_MANIFEST_DIR")).join("results/fig3/sessions/alpha_45_seed_1");
    let g = good.to_str().unwrap();
    let missing = t.join("nowhere");
    let json = t.join("c.json");
    let (code, text) = check(&[
        g,
        missing.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("error:") && text.contains("nowhere"),
        "{text}"
    );
    assert!(!json.exists(), "no report for an error");
    // A malformed CSV names file and line.
    std::fs::create_dir_all(t.join("bad")).unwrap();
    std::fs::write(
        t.join("bad/evaluation.csv"),
        "update,position,object_x,object_y,success\n0,0,0.5,0.1,maybe\n",
    )
    .unwrap();
    let (code, text) = check(&[
        g,
        t.join("bad").to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(
        text.contains("evaluation.csv, line 2") && text.contains("maybe"),
        "{text}"
    );
    // Nothing in common.
    std::fs::create_dir_all(t.join("empty")).unwrap();
    let (code, text) = check(&[
        g,
        t.join("empty").to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(text.contains("no success rate in common"), "{text}");
    // Bad options: run-time errors naming them; a missing argument is a usage error.
    let (code, text) = check(&[g, g, "--alpha", "1.5", "--json", json.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(text.contains("--alpha"), "{text}");
    let (code, _) = check(&[g]);
    assert_eq!(code, 2);
}
