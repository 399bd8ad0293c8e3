//! The learning task end to end on the real simulation: determinism across thread counts and resume, a
//! regression against a committed baseline curve, and the command line's handling of bad input.

use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use crate::common::{edit_checkpoint, fnv1a_hex, pi2grasp, run_session_in_pool};
use pi2grasp::grasp::{GraspPolicy, UncertaintySpec};
use pi2grasp::session::{run_session, CheckpointEvery, LearnConfig};

fn small(seed: u64, updates: usize) -> LearnConfig {
    LearnConfig {
        updates,
        rollouts: 6,
        eval_positions: 6,
        seed,
        ..LearnConfig::default()
    }
}

fn run_in_pool(c: &LearnConfig, dir: &Path, resume: bool, threads: usize) -> String {
    run_session_in_pool(c, dir, resume, threads);
    std::fs::read_to_string(dir.join("learning_curve.csv")).unwrap()
}

fn evaluation_csv(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("evaluation.csv")).unwrap()
}

#[test]
fn same_seed_same_curve_with_1_or_2_threads_and_after_resume() {
    let tmp = tempfile::tempdir().unwrap();
    let c = small(3, 3);
    let one = run_in_pool(&c, &tmp.path().join("t1"), false, 1);
    let two = run_in_pool(&c, &tmp.path().join("t2"), false, 2);
    assert_eq!(one, two, "thread count changed the learning curve");
    // Interrupted after 1 update (as a kill after that checkpoint leaves it), then resumed to 3.
    let dir = tmp.path().join("resumed");
    run_in_pool(&small(3, 1), &dir, false, 2);
    // The resumed run reads its configuration from the folder; give it the full number of updates.
    let text = std::fs::read_to_string(dir.join("config.resolved.toml"))
        .unwrap()
        .replace("updates = 1", "updates = 3");
    std::fs::write(dir.join("config.resolved.toml"), text).unwrap();
    let resumed = run_in_pool(&c, &dir, true, 2);
    assert_eq!(one, resumed, "resume changed the learning curve");
    assert_eq!(one.lines().count(), 1 + 4, "header + updates 0..=3");
    // evaluation.csv: the same bytes too, one row per update and position, agreeing with the curve.
    let evals = evaluation_csv(&tmp.path().join("t1"));
    assert_eq!(evals, evaluation_csv(&tmp.path().join("t2")));
    assert_eq!(evals, evaluation_csv(&dir), "resume changed evaluation.csv");
    let mut lines = evals.lines();
    assert_eq!(
        lines.next().unwrap(),
        "update,position,object_x,object_y,success,relative_error_mm,lift,fault"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4 * 6, "4 evaluations of 6 positions");
    for (update, curve_row) in one.lines().skip(1).enumerate() {
        let these: Vec<&Vec<&str>> = rows.iter().filter(|r| r[0] == update.to_string()).collect();
        assert_eq!(these.len(), 6);
        let rate = these.iter().filter(|r| r[4] == "true").count() as f64 / 6.0;
        let curve: f64 = curve_row.split(',').nth(2).unwrap().parse().unwrap();
        assert!(
            (rate - curve).abs() < 1e-9,
            "update {update}: {rate} vs {curve}"
        );
        // The same E positions in every update.
        for (a, b) in these.iter().zip(rows.iter().filter(|r| r[0] == "0")) {
            assert_eq!(a[1..4], b[1..4]);
        }
    }
}

/// The files of every update a session writes, by name: the curve, the evaluations, the checkpoint and
/// the exploration roll-outs.
fn session_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files = Vec::new();
    for name in ["learning_curve.csv", "evaluation.csv", "checkpoint.json"] {
        files.push((name.to_string(), std::fs::read(dir.join(name)).unwrap()));
    }
    let mut rollouts: Vec<_> = std::fs::read_dir(dir.join("rollouts"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    rollouts.sort();
    for p in rollouts {
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        files.push((name, std::fs::read(&p).unwrap()));
    }
    files
}

/// `checkpoint.json` every N updates: a session that dies after writing update 3's files but before its
/// checkpoint (N = 2: the last save was update 2) resumes from update 2, computes update 3 again and leaves
/// the folder byte-identical to a session checkpointed after every update that never stopped.
#[test]
fn a_session_checkpointed_every_2_updates_resumes_byte_identical_after_a_crash() {
    let tmp = tempfile::tempdir().unwrap();
    let c = small(3, 3);
    let straight = tmp.path().join("straight");
    run_in_pool(&c, &straight, false, 2);
    let dir = tmp.path().join("crashed");
    let every = CheckpointEvery(std::num::NonZeroUsize::new(2).unwrap());
    let valid = c.clone().check().unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    // The progress callback runs once an update's files are written, before its checkpoint: dying there is a
    // kill between the two.
    let crash = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        run_session(&valid, &dir, false, stop.clone(), every, None, |row| {
            if row.update == 3 {
                panic!("simulated kill after update 3's files");
            }
        })
    }));
    assert!(crash.is_err());
    let curve = std::fs::read_to_string(dir.join("learning_curve.csv")).unwrap();
    assert_eq!(curve.lines().count(), 1 + 4, "the files hold updates 0..=3");
    let checkpoint: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("checkpoint.json")).unwrap()).unwrap();
    let payload: serde_json::Value =
        serde_json::from_str(checkpoint["payload"].as_str().unwrap()).unwrap();
    assert_eq!(
        payload["rows"].as_array().unwrap().len(),
        3,
        "the checkpoint holds updates 0..=2"
    );
    run_session(&valid, &dir, true, stop, every, None, |_| {}).unwrap();
    let (resumed, uninterrupted) = (session_files(&dir), session_files(&straight));
    let names = |f: &[(String, Vec<u8>)]| f.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&resumed), names(&uninterrupted));
    for ((name, a), (_, b)) in resumed.iter().zip(&uninterrupted) {
        assert!(a == b, "{name} differs from the uninterrupted session's");
    }
}

/// `dir`'s checkpoint with its recorded configuration text replaced by `edit` of it, its digest and checksum
/// recomputed: the checkpoint an earlier version, which spelled the configuration so, would have written.
fn respell_checkpoint(dir: &Path, edit: impl Fn(&str) -> String) {
    edit_checkpoint(dir, |payload| {
        let config = edit(payload["config"].as_str().unwrap());
        payload["config_digest"] = fnv1a_hex(config.as_bytes()).into();
        payload["config"] = config.into();
    });
}

/// A checkpoint whose configuration text spells the same settings as an earlier version did (the Gaussian
/// as an `[uncertainty]` table of kind "gaussian", `optimizer.n_rollouts = 20`) resumes, and the session ends
/// as one that never stopped; the same spelling of another setting is refused, naming it.
#[test]
fn a_checkpoint_spelled_by_an_earlier_version_resumes_and_another_setting_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let straight = tmp.path().join("straight");
    let one = run_in_pool(&small(4, 2), &straight, false, 2);
    let as_table = |alpha: f64| {
        move |text: &str| {
            let flat = [
                "alpha_deg = 45.0\n",
                "sigma_major_cm = 5.0\n",
                "sigma_minor_cm = 0.5\n",
            ];
            assert!(flat.iter().all(|k| text.contains(k)), "{text}");
            let mut t = flat.iter().fold(text.to_string(), |t, k| t.replace(k, ""));
            t = t.replace("[optimizer]\n", "[optimizer]\nn_rollouts = 20\n");
            t + &format!(
                "\n[uncertainty]\nkind = \"gaussian\"\nalpha_deg = {alpha:?}\nsigma_major_cm = 5.0\nsigma_minor_cm = 0.5\n"
            )
        }
    };
    for (alpha, resumes) in [(45.0, true), (46.0, false)] {
        let dir = tmp.path().join(format!("alpha{alpha}"));
        run_in_pool(&small(4, 1), &dir, false, 2);
        respell_checkpoint(&dir, as_table(alpha));
        let resolved = std::fs::read_to_string(dir.join("config.resolved.toml"))
            .unwrap()
            .replace("updates = 1", "updates = 2");
        std::fs::write(dir.join("config.resolved.toml"), resolved).unwrap();
        let (code, text) = pi2grasp(&["learn", "--resume", dir.to_str().unwrap()]);
        if resumes {
            assert_eq!(code, 0, "{text}");
            let curve = std::fs::read_to_string(dir.join("learning_curve.csv")).unwrap();
            assert_eq!(curve, one, "the resumed curve");
        } else {
            assert_eq!(code, 1, "{text}");
            assert!(
                text.contains("another configuration")
                    && text.contains("alpha_deg = 46.0 in the checkpoint, 45.0 in the folder"),
                "{text}"
            );
        }
    }
}

/// The committed baseline (tests/baselines/learn_alpha0_seed3/: learning_curve.csv and evaluation.csv) was
/// produced by this configuration with this code: the first 6 updates of the paper-scale α = 0° session of
/// seed 3 (results/fig3), in which the success rate climbs. It is compared with `pi2grasp check`'s code: no
/// cell (success and lift per update, paired by evaluation position: McNemar, Holm α = 0.05) may drop
/// significantly, and none may differ by more than one evaluation position (1/20) either way, which absorbs
/// a floating-point difference that flips one borderline grasp on another CPU, not a regression; and the
/// baseline itself must show learning, so re-blessing a broken learner fails too.
/// `PI2GRASP_BLESS=1` rewrites the baseline folder from this run.
#[test]
#[ignore = "slow: 6 paper-scale updates (~45 s); full suite: scripts/test.sh"]
fn short_session_matches_committed_baseline() {
    let tmp = tempfile::tempdir().unwrap();
    let c = LearnConfig {
        uncertainty: UncertaintySpec::gaussian(0.0, 5.0, 0.5),
        updates: 6,
        rollouts: 20,
        eval_positions: 20,
        seed: 3,
        ..LearnConfig::default()
    };
    let got = run_in_pool(&c, tmp.path(), false, 2);
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/baselines/learn_alpha0_seed3");
    if std::env::var_os("PI2GRASP_BLESS").is_some() {
        std::fs::create_dir_all(&base).unwrap();
        for f in ["learning_curve.csv", "evaluation.csv"] {
            std::fs::copy(tmp.path().join(f), base.join(f)).unwrap();
        }
    }
    assert!(
        base.join("evaluation.csv").is_file(),
        "baseline exists (PI2GRASP_BLESS=1 writes it)"
    );
    let check =
        pi2grasp::check::check_folders(&base, tmp.path(), pi2grasp::check::CheckOptions::default())
            .unwrap();
    assert!(check.passed, "a significant drop:\n{}", check.table());
    assert_eq!(
        check.cells.len(),
        2 * 7,
        "success and lift of updates 0..=6"
    );
    assert!(check.only_in_baseline.is_empty() && check.only_in_candidate.is_empty());
    for cell in &check.cells {
        assert_eq!(cell.test, "mcnemar", "{}: the same positions", cell.cell);
        assert!(
            (cell.baseline.rate - cell.candidate.rate).abs() <= 0.05 + 1e-9,
            "{}: {} vs baseline {}",
            cell.cell,
            cell.candidate.rate,
            cell.baseline.rate
        );
    }
    let rates = |s: &str| -> Vec<f64> {
        s.lines()
            .skip(1)
            .map(|l| l.split(',').nth(2).unwrap().parse::<f64>().unwrap())
            .collect()
    };
    let g = rates(&got);
    assert!(
        g[g.len() - 1] >= g[0] + 0.2,
        "the session should learn: success {} -> {}",
        g[0],
        g[g.len() - 1]
    );
    // Only the palm goal's x, y are learned: its height, orientation and the hand's goal stay as planned.
    let load = |f: &str| {
        GraspPolicy::from_json(&std::fs::read_to_string(tmp.path().join(f)).unwrap()).unwrap()
    };
    let (initial, last) = (load("policy_initial.json"), load("policy_final.json"));
    let (g0, g1) = (initial.dmp.goal(), last.dmp.goal());
    assert!(
        (g1[0] - g0[0]).abs() > 1e-3,
        "goal x moved {}",
        g1[0] - g0[0]
    );
    assert_eq!(&g1[2..], &g0[2..], "only goal x, y are learned");
    assert_ne!(initial.dmp.theta(), last.dmp.theta());
}

#[test]
fn bad_learn_options_are_named_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    let o = out.to_str().unwrap();
    for (args, needle) in [
        (vec!["--rollouts", "1"], "rollouts"),
        (vec!["--updates", "0"], "updates"),
        (vec!["--eval-positions", "0"], "eval-positions"),
        (vec!["--sigma-major-cm", "NaN"], "sigma-major-cm"),
        (vec!["--sigma-minor-cm", "-1"], "sigma-minor-cm"),
        (vec!["--alpha-deg", "inf"], "alpha-deg"),
        (vec!["--threads", "0"], "threads"),
        (vec!["--object", "teapot"], "teapot"),
        (vec!["--model", "/no/such/scene.xml"], "/no/such/scene.xml"),
    ] {
        let mut all = vec!["learn", "--out", o];
        all.extend(args.iter());
        let (code, text) = pi2grasp(&all);
        assert_eq!(code, 1, "{args:?}: {text}");
        assert!(
            text.contains(needle),
            "{args:?} should name {needle}: {text}"
        );
        assert!(!text.contains("panicked"), "{text}");
    }
    let (code, _) = pi2grasp(&["learn", "--rollouts", "many"]);
    assert_eq!(code, 2, "clap usage errors exit 2");
    let cfg = tmp.path().join("bad.toml");
    std::fs::write(&cfg, "updates = 3\nno_such_key = 1\n").unwrap();
    let (code, text) = pi2grasp(&["learn", "--config", cfg.to_str().unwrap(), "--out", o]);
    assert_eq!(code, 1);
    assert!(text.contains("no_such_key"), "{text}");
    let junk = tmp.path().join("junk.json");
    std::fs::write(&junk, [0u8, 159, 146, 150, 1, 2]).unwrap();
    let (code, text) = pi2grasp(&["eval", "--policy", junk.to_str().unwrap(), "--out", o]);
    assert_eq!(code, 1);
    assert!(text.contains("junk.json"), "{text}");
    // A folder with someone else's files is refused without --force.
    let foreign = tmp.path().join("foreign");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("thesis.tex"), "mine").unwrap();
    let (code, text) = pi2grasp(&[
        "learn",
        "--updates",
        "1",
        "--out",
        foreign.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(text.contains("--force"), "{text}");
}

#[test]
fn corrupted_checkpoint_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("s");
    run_in_pool(&small(5, 1), &dir, false, 2);
    let ck = dir.join("checkpoint.json");
    let text = std::fs::read_to_string(&ck).unwrap();
    std::fs::write(&ck, &text[..text.len() / 2]).unwrap();
    let (code, msg) = pi2grasp(&["learn", "--resume", dir.to_str().unwrap()]);
    assert_eq!(code, 1, "{msg}");
    assert!(msg.contains("checkpoint"), "{msg}");
    // Tampered payload: the checksum catches it.
    std::fs::write(
        &ck,
        text.replacen("\\\"update\\\":1", "\\\"update\\\":0", 1),
    )
    .unwrap();
    let (code, msg) = pi2grasp(&["learn", "--resume", dir.to_str().unwrap()]);
    assert_eq!(code, 1, "{msg}");
}

#[test]
fn calibrated_exploration_meets_the_papers_deviations_and_the_goal_target() {
    use pi2grasp::grasp::exploration::{calibrate, unit_deviation};
    let config = LearnConfig::default();
    let scene = pi2grasp::scene::Scene::load(&config.model).unwrap();
    let policy = pi2grasp::session::initial_policy(&config, &scene).unwrap();
    let (sigma, per_param) = calibrate(&policy, &config.noise, 200, 7).unwrap();
    // Fresh samples (another seed): the calibrated σ gives the paper's mean maximum deviations.
    let unit = unit_deviation(&policy, 200, 1234).unwrap();
    let targets = [
        config.noise.position,
        config.noise.orientation,
        config.noise.hand,
    ];
    for g in 0..3 {
        let got = unit[g] * sigma[g];
        assert!(
            (got / targets[g] - 1.0).abs() < 0.1,
            "group {g}: mean maximum deviation {got}, target {}",
            targets[g]
        );
    }
    // The palm goal x, y follow the goal target: E|ε| = σ √(2/π).
    let n_theta = policy.dmp.n_theta();
    assert_eq!(per_param.len(), n_theta + 2);
    for s in &per_param[n_theta..] {
        let mean_abs = s * (2.0 / std::f64::consts::PI).sqrt();
        assert!((mean_abs - config.noise.goal).abs() < 1e-12);
    }
    assert!(config.noise.goal > config.noise.position);
}

#[test]
fn the_planners_close_preshape_replaces_the_grasps_own() {
    // `preshape = "planner"` (issue 26): the cylinder's power grasp keeps its pose and grasp posture, and its
    // reach holds the planner's preshape instead of flex 0.3: more flexed, short of the grasp posture.
    use pi2grasp::session::Preshape;
    let own = LearnConfig::default();
    let close = LearnConfig {
        preshape: Preshape::Planner,
        ..LearnConfig::default()
    };
    let scene = pi2grasp::scene::Scene::load(&own.model).unwrap();
    let a = pi2grasp::session::initial_policy(&own, &scene).unwrap();
    let b = pi2grasp::session::initial_policy(&close, &scene).unwrap();
    assert_eq!(a.grasp.palm_in_object, b.grasp.palm_in_object);
    assert_eq!(a.grasp.grasp, b.grasp.grasp);
    assert_eq!(a.grasp.preshape, [0.0, 0.3, 0.3, 0.3]);
    for k in 1..4 {
        let flex = b.grasp.preshape[k];
        assert!(flex > 0.6 && flex < a.grasp.grasp[k], "finger {k}: {flex}");
    }
    // The DMP starts and ends the reach in the preshape.
    let m = b.movement(&b.params()).unwrap();
    let half = m.hand.len() / 2;
    for k in 1..4 {
        assert!((m.hand[0][k] - b.grasp.preshape[k]).abs() < 1e-3);
        assert!((m.hand[half][k] - b.grasp.preshape[k]).abs() < 0.02);
    }
    // The setting is written only when it is not the default (old configurations keep their digests).
    assert!(!own.to_toml().unwrap().contains("preshape"));
    assert!(close.to_toml().unwrap().contains("preshape = \"planner\""));
}
