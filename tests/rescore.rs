//! A session's persisted roll-outs (`rollouts/update_<u>.csv`): the same bytes whatever the thread count and
//! after a resume, and `pi2grasp rescore` replays them without simulating, exactly, refusing files that are
//! not the session's.

use std::path::Path;

use crate::common::pi2grasp;
use crate::common::run_session_in_pool as run;
use pi2grasp::session::rescore::replay;
use pi2grasp::session::{rollouts, LearnConfig};

fn small(seed: u64, updates: usize) -> LearnConfig {
    LearnConfig {
        updates,
        rollouts: 6,
        eval_positions: 4,
        seed,
        ..LearnConfig::default()
    }
}

fn rollout_files(dir: &Path) -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = std::fs::read_dir(dir.join(rollouts::ROLLOUTS_DIR))
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn rollouts_are_written_per_update_and_replay_exactly() {
    let tmp = tempfile::tempdir().unwrap();
    let c = small(7, 3);
    let (one, two, resumed) = (
        tmp.path().join("t1"),
        tmp.path().join("t2"),
        tmp.path().join("resumed"),
    );
    run(&c, &one, false, 1);
    run(&c, &two, false, 2);
    run(&small(7, 1), &resumed, false, 2);
    let text = std::fs::read_to_string(resumed.join("config.resolved.toml"))
        .unwrap()
        .replace("updates = 1", "updates = 3");
    std::fs::write(resumed.join("config.resolved.toml"), text).unwrap();
    run(&c, &resumed, true, 2);
    let files = rollout_files(&one);
    let names: Vec<&str> = files.iter().map(|f| f.0.as_str()).collect();
    assert_eq!(
        names,
        ["update_001.csv", "update_002.csv", "update_003.csv"]
    );
    assert_eq!(
        files,
        rollout_files(&two),
        "thread count changed the roll-outs"
    );
    assert_eq!(
        files,
        rollout_files(&resumed),
        "resume changed the roll-outs"
    );
    let rows = rollouts::read(&one, 2).unwrap();
    assert_eq!(rows.len(), 6, "K = 6 roll-outs per update");
    assert_eq!(
        rows[0].theta().unwrap().len(),
        rows[5].theta().unwrap().len()
    );

    // The replay at the paper's criterion reproduces the session; re-scored at 3 mm nothing changes.
    let r = replay(&one, 3.0).unwrap();
    assert_eq!(r.final_mean_agrees, Some(true));
    assert_eq!(r.rows.len(), 3);
    for row in &r.rows {
        assert_eq!(row.successes, row.successes_rescored, "{row:?}");
        if !row.skipped {
            assert!((row.step_cosine - 1.0).abs() < 1e-12, "{row:?}");
        }
    }
    // A generous criterion counts at least as many successes (the error of every finished roll-out is below
    // a metre), and the command line says so.
    let loose = replay(&one, 1000.0).unwrap();
    for (a, b) in r.rows.iter().zip(&loose.rows) {
        assert!(b.successes_rescored >= a.successes, "{a:?} {b:?}");
    }
    let csv = tmp.path().join("rescore.csv");
    let (code, out) = pi2grasp(&[
        "rescore",
        one.to_str().unwrap(),
        "--criterion-mm",
        "10",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}");
    assert!(
        out.contains("samples and weights agree exactly, and so does the final policy"),
        "{out}"
    );
    let table = std::fs::read_to_string(&csv).unwrap();
    assert!(table.starts_with(
        "update,rollouts,successes,successes_rescored,skipped,skipped_rescored,step_norm,\
         step_norm_rescored,step_cosine\n"
    ));
    assert_eq!(table.lines().count(), 1 + 3);

    // A changed cost is found: its update's weights no longer agree.
    let path = rollouts::update_file(&one, 2);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    let cost_col = header.iter().position(|h| *h == "cost").unwrap();
    let mut fields: Vec<String> = lines[1].split(',').map(str::to_string).collect();
    fields[cost_col] = if fields[cost_col] == "0.0" {
        "1.0"
    } else {
        "0.0"
    }
    .into();
    lines[1] = fields.join(",");
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    let (code, out) = pi2grasp(&["rescore", one.to_str().unwrap()]);
    assert_ne!(code, 0, "{out}");
    assert!(out.contains("update 2"), "{out}");
    assert!(!out.contains("panicked"), "{out}");
}

#[test]
fn rescore_refuses_bad_input_by_name() {
    let tmp = tempfile::tempdir().unwrap();
    let (code, out) = pi2grasp(&["rescore", tmp.path().join("none").to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(out.contains("is not a folder"), "{out}");
    // A session folder without roll-out files (as the committed results' sessions are: `rollouts/` is not
    // committed), copied without them in case a local run wrote some.
    let committed =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("results/fig3/sessions/alpha_0_seed_1");
    let session = tmp.path().join("alpha_0_seed_1");
    std::fs::create_dir(&session).unwrap();
    for entry in std::fs::read_dir(&committed).unwrap() {
        let entry = entry.unwrap();
        if entry.file_type().unwrap().is_file() && entry.file_name() != "checkpoint.json" {
            std::fs::copy(entry.path(), session.join(entry.file_name())).unwrap();
        }
    }
    let (code, out) = pi2grasp(&["rescore", session.to_str().unwrap()]);
    assert_ne!(code, 0, "{out}");
    assert!(out.contains("rollouts/"), "{out}");
    let (code, out) = pi2grasp(&["rescore", session.to_str().unwrap(), "--criterion-mm=-2"]);
    assert_ne!(code, 0, "{out}");
    assert!(out.contains("criterion -2 mm"), "{out}");
    assert!(!out.contains("panicked"), "{out}");
}
