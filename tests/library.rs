//! The library's entry (`pi2grasp::prelude`, issue 39): a [`Session`] run in a [`SessionFolder`] writes the
//! session `learn` writes, its folder refuses a second run and a folder without a session, and
//! [`evaluate`] gives `pi2grasp eval`'s trials, to the bit, for the same policy and seed.

use std::path::Path;

use pi2grasp::prelude::*;

use crate::common::pi2grasp;

fn short() -> LearnConfig {
    LearnConfig {
        updates: 1,
        rollouts: 4,
        eval_positions: 4,
        ..LearnConfig::default()
    }
}

/// Each of `files` is the same, byte for byte, in folders `a` and `b`.
fn same_files(a: &Path, b: &Path, files: &[&str]) {
    for file in files {
        let read = |d: &Path| std::fs::read(d.join(file)).unwrap();
        assert!(
            read(a) == read(b),
            "{file} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

#[test]
fn a_session_from_code_is_the_session_learn_writes() {
    let tmp = tempfile::tempdir().unwrap();
    let (lib, cli) = (tmp.path().join("lib"), tmp.path().join("cli"));
    let session = Session::new(short()).unwrap().threads(2).unwrap();
    let folder = SessionFolder::create(&lib, false).unwrap();
    let mut updates = Vec::new();
    let summary = session
        .run(&folder, |row| updates.push(row.update))
        .unwrap();
    assert_eq!(updates, [0, 1]);
    assert_eq!(summary.rows.len(), 2);
    // Held: a second writer is refused while the folder is; a new session refuses an old one.
    let err = SessionFolder::create(&lib, false).unwrap_err();
    assert!(matches!(err, SessionError::Locked(_)), "{err}");
    drop(folder);
    assert!(SessionFolder::create(&lib, false).is_err());
    let (code, text) = pi2grasp(&[
        "learn",
        "--updates",
        "1",
        "--rollouts",
        "4",
        "--eval-positions",
        "4",
        "--fresh",
        "0",
        "--out",
        cli.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
    same_files(
        &lib,
        &cli,
        &[
            "learning_curve.csv",
            "evaluation.csv",
            "policy_final.json",
            "config.resolved.toml",
        ],
    );
    // A folder without a session is no session to resume; one with a session resumes with its config.
    let empty = tmp.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let err = SessionFolder::resume(&empty).unwrap_err();
    assert!(err.to_string().contains("holds no session"), "{err}");
    let (folder, config) = SessionFolder::resume(&lib).unwrap();
    assert!(folder.resumes());
    assert_eq!(config.updates, 1);
}

#[test]
fn evaluate_equals_eval_trial_by_trial() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("session");
    let session = Session::new(short()).unwrap();
    session
        .run(&SessionFolder::create(&dir, false).unwrap(), |_| {})
        .unwrap();
    let policy_path = dir.join("policy_final.json");
    let out = tmp.path().join("eval");
    let (code, text) = pi2grasp(&[
        "eval",
        "--policy",
        policy_path.to_str().unwrap(),
        "--trials",
        "6",
        "--seed",
        "7",
        "--alpha-deg",
        "30",
        "--sigma-major-cm",
        "4",
        "--sigma-minor-cm",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
    let policy = GraspPolicy::from_json(&std::fs::read_to_string(&policy_path).unwrap()).unwrap();
    let scene = policy.grasp.scene(None).unwrap();
    let nominal = scene.object_nominal.translation.vector;
    let gaussian = RotatedGaussian::new(0.04, 0.01, 30f64.to_radians()).unwrap();
    let trials = evaluate(&policy, scene, Box::new(gaussian), 6, 7, || {}).unwrap();
    let mut rows = csv::Reader::from_path(out.join("eval.csv")).unwrap();
    let rows: Vec<csv::StringRecord> = rows.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), trials.len());
    for (row, t) in rows.iter().zip(&trials) {
        let num = |i: usize| row[i].parse::<f64>().unwrap();
        assert_eq!(
            num(1),
            nominal.x + t.outcome.object_dx,
            "object_x of trial {}",
            &row[0]
        );
        assert_eq!(
            num(2),
            nominal.y + t.outcome.object_dy,
            "object_y of trial {}",
            &row[0]
        );
        assert_eq!(
            &row[3],
            t.outcome.success.to_string(),
            "success of trial {}",
            &row[0]
        );
        assert_eq!(
            &row[5],
            t.outcome.lift.to_string(),
            "lift of trial {}",
            &row[0]
        );
        let e = num(4);
        assert!(
            e == t.outcome.relative_error_mm
                || (e.is_nan() && t.outcome.relative_error_mm.is_nan())
        );
    }
}

#[test]
fn a_session_given_its_start_is_the_session_that_makes_its_own() {
    use pi2grasp::session::{SessionStart, SetupError};
    let tmp = tempfile::tempdir().unwrap();
    let (own, given) = (tmp.path().join("own"), tmp.path().join("given"));
    Session::new(short())
        .unwrap()
        .run(&SessionFolder::create(&own, false).unwrap(), |_| {})
        .unwrap();
    // The start made first (where a program plans, or shares one start among runs), then given.
    let start = SessionStart::of(&short()).unwrap();
    Session::new(short())
        .unwrap()
        .starting_from(start.clone())
        .unwrap()
        .run(&SessionFolder::create(&given, false).unwrap(), |_| {})
        .unwrap();
    same_files(
        &own,
        &given,
        &[
            "policy_initial.json",
            "policy_final.json",
            "learning_curve.csv",
            "checkpoint.json",
        ],
    );
    // A start of another configuration's timing is refused, naming what differs.
    let mut slower = short();
    slower.timing.duration += 0.5;
    let err = Session::new(slower)
        .unwrap()
        .starting_from(start)
        .unwrap_err();
    assert!(
        matches!(err, SetupError::OtherStart { what: "timing" }),
        "{err}"
    );
}
