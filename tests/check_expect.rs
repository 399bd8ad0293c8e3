//! `pi2grasp check --expect gain|any` on real runs: the α = 45° cylinder's committed policy against the
//! same policy with its palm goal moved 2 cm away (both evaluated on the same 30 positions) is a
//! significant gain, one folder against itself is none, and the two folders' outcomes shuffled between
//! them (each discordant pair's outcomes given to the folders in turn) show no gain and no change.

use std::path::{Path, PathBuf};

use pi2grasp::grasp::GraspPolicy;

use crate::common::pi2grasp;

/// The committed initial policy of fig3's α = 45°, seed 1 session.
fn committed_policy() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("results/fig3/sessions/alpha_45_seed_1/policy_initial.json")
}

fn eval(policy: &Path, out: &Path) {
    let (code, text) = pi2grasp(&[
        "eval",
        "--policy",
        policy.to_str().unwrap(),
        "--trials",
        "30",
        "--seed",
        "7",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
}

fn check(a: &Path, b: &Path, json: &Path, expect: &str) -> (i32, String, serde_json::Value) {
    let (code, text) = pi2grasp(&[
        "check",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
        "--force",
        "--expect",
        expect,
    ]);
    let report = std::fs::read_to_string(json)
        .map(|t| serde_json::from_str(&t).unwrap())
        .unwrap_or(serde_json::Value::Null);
    (code, text, report)
}

fn success_cell(report: &serde_json::Value) -> &serde_json::Value {
    report["cells"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["outcome"] == "success")
        .unwrap()
}

/// `eval.csv` of `from` with its `success` column replaced by `success`.
fn with_successes(from: &Path, to: &Path, success: &[bool]) {
    let text = std::fs::read_to_string(from.join("eval.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let col = header.split(',').position(|h| h == "success").unwrap();
    let mut out = format!("{header}\n");
    for (line, s) in lines.zip(success) {
        let mut f: Vec<String> = line.split(',').map(String::from).collect();
        f[col] = s.to_string();
        out.push_str(&f.join(","));
        out.push('\n');
    }
    std::fs::create_dir_all(to).unwrap();
    std::fs::write(to.join("eval.csv"), out).unwrap();
}

fn successes(dir: &Path) -> Vec<bool> {
    let text = std::fs::read_to_string(dir.join("eval.csv")).unwrap();
    let mut lines = text.lines();
    let col = lines
        .next()
        .unwrap()
        .split(',')
        .position(|h| h == "success")
        .unwrap();
    lines
        .map(|l| l.split(',').nth(col).unwrap() == "true")
        .collect()
}

#[test]
fn expect_gain_flags_a_real_gain_and_passes_no_change_or_shuffled_outcomes() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let mut moved =
        GraspPolicy::from_json(&std::fs::read_to_string(committed_policy()).unwrap()).unwrap();
    let mut goal = moved.dmp.goal().to_vec();
    goal[0] -= 0.02;
    moved.dmp.set_goal(&goal).unwrap();
    let moved_path = t.join("policy_moved.json");
    std::fs::write(&moved_path, moved.to_json().unwrap()).unwrap();
    let (worse, better) = (t.join("worse"), t.join("better"));
    eval(&moved_path, &worse);
    eval(&committed_policy(), &better);
    let json = t.join("check.json");

    // The real gain: significant under `gain`, a change under `any`, no drop under `drop`.
    let (code, text, r) = check(&worse, &better, &json, "gain");
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("check passed") && text.contains("gained significantly"),
        "{text}"
    );
    assert_eq!(r["expect"], "gain");
    let c = success_cell(&r);
    assert_eq!(c["test"], "mcnemar", "the same positions: paired");
    assert_eq!(c["verdict"], "gain");
    assert!(c["candidate_only"].as_u64().unwrap() > c["baseline_only"].as_u64().unwrap());
    assert!(r["gains"].as_u64().unwrap() >= 1);
    let (code, text, r) = check(&worse, &better, &json, "any");
    assert_eq!(code, 1, "{text}");
    assert_eq!(success_cell(&r)["verdict"], "gain");
    assert!(text.contains("changed significantly"), "{text}");
    let (code, text, _) = check(&worse, &better, &json, "drop");
    assert_eq!(code, 0, "{text}");
    // The other way round it is no gain (and the regression test fails).
    let (code, text, r) = check(&better, &worse, &json, "gain");
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("check FAILED: no significant gain"), "{text}");
    assert_eq!(r["passed"], false);

    // No change: the same folder twice.
    let (code, text, r) = check(&better, &better, &json, "gain");
    assert_eq!(code, 1, "{text}");
    assert_eq!(r["gains"], 0);
    let (code, text, _) = check(&better, &better, &json, "any");
    assert_eq!(code, 0, "{text}");

    // Shuffled: each discordant pair's two outcomes given to the folders in turn, so neither folder is
    // the better one; the positions (and so the pairing) stay.
    let (sa, sb) = (successes(&worse), successes(&better));
    let (mut xa, mut xb) = (sa.clone(), sb.clone());
    let mut turn = false;
    for i in 0..sa.len() {
        if sa[i] != sb[i] {
            if turn {
                (xa[i], xb[i]) = (sb[i], sa[i]);
            }
            turn = !turn;
        }
    }
    assert!(sa.iter().zip(&sb).filter(|(a, b)| a != b).count() >= 4);
    let (ua, ub) = (t.join("shuffled_a"), t.join("shuffled_b"));
    with_successes(&worse, &ua, &xa);
    with_successes(&better, &ub, &xb);
    let (code, text, r) = check(&ua, &ub, &json, "gain");
    assert_eq!(code, 1, "shuffled outcomes show no gain: {text}");
    assert_eq!(success_cell(&r)["test"], "mcnemar");
    let (code, text, _) = check(&ua, &ub, &json, "any");
    assert_eq!(code, 0, "{text}");
}

#[test]
fn expect_is_documented_and_a_bad_value_is_a_usage_error() {
    let (code, text) = pi2grasp(&["check", "--help"]);
    assert_eq!(code, 0);
    assert!(
        text.contains("--expect") && text.contains("learning helped"),
        "{text}"
    );
    let (code, text) = pi2grasp(&["check", "a", "b", "--expect", "up"]);
    assert_eq!(code, 2, "{text}");
}
