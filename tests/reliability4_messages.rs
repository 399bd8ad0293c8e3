//! Reliability, round four (issue 37), the messages of finding 14: each refusal names the file the user
//! gave, says what is wrong in one sentence (no cause printed twice, nothing clipped that matters), and no
//! failure leaves a report behind that looks like a result.

use std::path::Path;

use crate::common::{pi2grasp, run_session_in_pool, SOURCE};
use pi2grasp::session::{rollouts, LearnConfig};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

const EVAL_HEADER: &str =
    "trial,object_x,object_y,success,relative_error_mm,lift,fault,object_yaw_deg\n";

/// A user's copy of the shipped box, as a file of its own name in `dir`.
fn user_box(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> std::path::PathBuf {
    let text = std::fs::read_to_string(Path::new(SOURCE).join("models/objects/box.xml")).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, edit(text)).unwrap();
    path
}

#[test]
fn a_tampered_grasp_file_is_refused_once_naming_the_file_and_both_digests() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let object = user_box(t, "mybox.xml", |x| x);
    // A grasp of the user's box, carrying it (as `plan --object mybox.xml` writes it), then hand-edited.
    let committed = Path::new(SOURCE).join("results/objects/plans/box/grasp_1.json");
    let mut g: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(committed).unwrap()).unwrap();
    let (name, carried) = pi2grasp::scene::objects::record_object(s(&object)).unwrap();
    let mut carried = serde_json::to_value(carried.unwrap()).unwrap();
    let digest = carried["digest"].as_str().unwrap().to_string();
    let mjcf = carried["mjcf"].as_str().unwrap().replace("0.3", "0.9");
    carried["mjcf"] = mjcf.into();
    g["object"] = name.into();
    g["object_file"] = carried;
    let grasp = t.join("tampered.json");
    std::fs::write(&grasp, serde_json::to_string(&g).unwrap()).unwrap();
    let (code, text) = pi2grasp(&[
        "learn",
        "--grasp",
        s(&grasp),
        "--updates",
        "1",
        "--out",
        s(&t.join("session")),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains(&format!("grasp file {}", grasp.display())),
        "{text}"
    );
    assert_eq!(
        text.matches(&digest).count(),
        1,
        "the message is printed once: {text}"
    );
    assert_eq!(
        text.matches("sha256:").count(),
        2,
        "both digests, whole: {text}"
    );
    assert!(!text.contains("more characters"), "clipped: {text}");
    assert!(!t.join("session").join("checkpoint.json").exists());
}

#[test]
fn an_object_file_refused_by_learn_is_named_as_the_user_gave_it() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = user_box(tmp.path(), "offbox.xml", |x| {
        x.replace(
            r#"<site name="object_centre" pos="0 0 0""#,
            r#"<site name="object_centre" pos="0 0 0.2""#,
        )
    });
    let (code, text) = pi2grasp(&[
        "learn",
        "--object",
        s(&bad),
        "--updates",
        "1",
        "--out",
        s(&tmp.path().join("s")),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("offbox.xml"), "{text}");
    assert!(text.contains("object_centre"), "{text}");
    assert!(!text.contains("embedded:"), "the user gave a path: {text}");
}

#[test]
fn check_names_an_empty_table_and_a_rate_outside_zero_one() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let (a, e) = (t.join("a"), t.join("e"));
    std::fs::create_dir_all(&a).unwrap();
    std::fs::create_dir_all(&e).unwrap();
    std::fs::write(
        a.join("eval.csv"),
        format!("{EVAL_HEADER}0,0.6,0.0,true,1.0,true,,0.0\n"),
    )
    .unwrap();
    std::fs::write(e.join("eval.csv"), EVAL_HEADER).unwrap();
    let (code, text) = pi2grasp(&["check", s(&a), s(&e), "--out", s(t)]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains(&format!(
            "{} holds a header and no rows",
            e.join("eval.csv").display()
        )),
        "{text}"
    );
    assert!(!t.join("check.json").exists(), "{text}");

    let (c, d) = (t.join("c"), t.join("d"));
    for (dir, rate) in [(&c, "1.5"), (&d, "0.5")] {
        std::fs::create_dir_all(dir).unwrap();
        std::fs::write(
            dir.join("objects.csv"),
            format!("object,policy,trials,success_rate\nbox,learned,2,{rate}\n"),
        )
        .unwrap();
    }
    let (code, text) = pi2grasp(&["check", s(&c), s(&d), "--out", s(t)]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("1.5 is not a rate"), "{text}");
    assert!(!text.contains("whole number"), "{text}");
}

#[test]
fn a_junit_report_that_cannot_be_written_leaves_no_json_report() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let a = t.join("a");
    std::fs::create_dir_all(&a).unwrap();
    std::fs::write(
        a.join("eval.csv"),
        format!("{EVAL_HEADER}0,0.6,0.0,true,1.0,true,,0.0\n"),
    )
    .unwrap();
    // A name the folder takes, whose temporary file's name is too long for the file system.
    let junit = t.join(format!("{}.xml", "j".repeat(248)));
    let (code, text) = pi2grasp(&["check", s(&a), s(&a), "--out", s(t), "--junit", s(&junit)]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("none was written"), "{text}");
    assert!(
        !t.join("check.json").exists(),
        "a report without its pair: {text}"
    );
}

/// A short session in `dir` (2 updates of 4 roll-outs, 2 evaluation positions).
fn short_session(dir: &Path) {
    let c = LearnConfig {
        updates: 2,
        rollouts: 4,
        eval_positions: 2,
        seed: 3,
        ..LearnConfig::default()
    };
    run_session_in_pool(&c, dir, false, 2);
}

#[test]
fn rescore_names_a_missing_update_file_and_never_prints_a_mean_of_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("s");
    short_session(&dir);
    // At 0.001 mm no roll-out succeeds: every re-scored update is a tie, so no step has a cosine.
    let (code, text) = pi2grasp(&["rescore", s(&dir), "--criterion-mm", "0.001"]);
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("no update moved under both scorings"),
        "{text}"
    );
    assert!(
        !text.contains("over 0 updates") && !text.contains("-0.000"),
        "{text}"
    );

    // The last update's file gone from a finished session ...
    let last = rollouts::update_file(&dir, 2);
    let kept = std::fs::read(&last).unwrap();
    std::fs::remove_file(&last).unwrap();
    let (code, text) = pi2grasp(&["rescore", s(&dir)]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains(&format!("{} is missing", last.display())),
        "{text}"
    );
    assert!(text.contains("session finished"), "{text}");
    // ... and the first, with the second recorded: never "no rollouts/ files".
    std::fs::write(&last, kept).unwrap();
    let first = rollouts::update_file(&dir, 1);
    std::fs::remove_file(&first).unwrap();
    let (code, text) = pi2grasp(&["rescore", s(&dir)]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains(&format!("{} is missing", first.display())),
        "{text}"
    );
    assert!(!text.contains("has no rollouts/ files"), "{text}");
}

#[test]
fn resume_of_a_folder_without_a_session_says_so() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("killed");
    std::fs::create_dir_all(&dir).unwrap();
    let (code, text) = pi2grasp(&["learn", "--resume", s(&dir)]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("holds no session"), "{text}");
    assert!(text.contains("start the session again"), "{text}");
}

#[test]
fn a_session_killed_before_its_first_checkpoint_resumes_by_starting_again() {
    let tmp = tempfile::tempdir().unwrap();
    let (whole, killed) = (tmp.path().join("whole"), tmp.path().join("killed"));
    short_session(&whole);
    // What a kill while the initial policy is built leaves: the configuration only (written first).
    std::fs::create_dir_all(&killed).unwrap();
    std::fs::copy(
        whole.join("config.resolved.toml"),
        killed.join("config.resolved.toml"),
    )
    .unwrap();
    let (code, text) = pi2grasp(&["learn", "--resume", s(&killed)]);
    assert_eq!(code, 0, "{text}");
    for f in ["learning_curve.csv", "evaluation.csv", "policy_final.json"] {
        assert_eq!(
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(killed.join(f)).unwrap(),
            "{f}"
        );
    }
}

#[test]
fn analyse_names_the_claims_whose_experiment_has_not_run() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("results");
    std::fs::create_dir_all(&root).unwrap();
    let results = Path::new(SOURCE).join("results");
    crate::common::copy_tree(&results.join("fig6"), &root.join("fig6"));
    std::fs::copy(results.join("README.md"), root.join("README.md")).unwrap();
    let (code, text) = pi2grasp(&["analyse", s(&root)]);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("have not run"), "{text}");
    assert!(text.contains("fig5/span_summary.csv"), "{text}");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    assert!(
        readme.contains("not run: no fig5/span_summary.csv in this folder"),
        "the claim is in the summary, marked"
    );
}
