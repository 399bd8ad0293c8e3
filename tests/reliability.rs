//! Reliability, from outside: the binary under hostile input, SIGKILL and Ctrl-C. Whatever happens, a run
//! finishes or says why not, exits non-zero, never panics, and what it finished is not lost.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use pi2grasp::grasp::{GraspPolicy, GraspTask, ObjectOffset, RotatedGaussian};
use pi2grasp::scene::{models_dir, Scene};

const BIN: &str = env!("CARGO_BIN_EXE_pi2grasp");

use crate::common::pi2grasp as run;

#[test]
fn hostile_values_give_named_errors_never_panics() {
    let tmp = tempfile::tempdir().unwrap();
    let o = tmp.path().join("o");
    let o = o.to_str().unwrap();
    let junk = tmp.path().join("junk.xml");
    std::fs::write(&junk, b"\x00\x01\xff<mujoco><worldbody>").unwrap();
    let empty = tmp.path().join("empty.json");
    std::fs::write(&empty, b"").unwrap();
    let cases: Vec<(Vec<&str>, i32, &str)> = vec![
        (
            vec!["learn", "--out", o, "--sigma-major-cm", "1e308"],
            1,
            "sigma-major-cm",
        ),
        (
            vec!["learn", "--out", o, "--alpha-deg=-inf"],
            1,
            "alpha-deg",
        ),
        (
            vec!["learn", "--out", o, "--updates", "99999999999"],
            1,
            "updates",
        ),
        (vec!["learn", "--out", o, "--rollouts", "0"], 1, "rollouts"),
        (
            vec!["learn", "--out", o, "--threads", "100000"],
            1,
            "threads",
        ),
        (vec!["learn", "--out", o, "--seed", "-3"], 2, "-3"),
        (vec!["learn", "--out", o, "--model", ""], 2, "--model"),
        (
            vec!["learn", "--out", o, "--model", junk.to_str().unwrap()],
            1,
            "junk.xml",
        ),
        (
            vec!["learn", "--out", o, "--config", "/no/such.toml"],
            1,
            "/no/such.toml",
        ),
        (
            vec!["learn", "--resume", "/no/such/session"],
            1,
            "/no/such/session",
        ),
        (
            vec!["eval", "--policy", empty.to_str().unwrap(), "--out", o],
            1,
            "empty.json",
        ),
        (
            vec!["eval", "--policy", "/no/policy.json", "--out", o],
            1,
            "/no/policy.json",
        ),
        (
            vec!["eval", "--policy", "x", "--trials", "0", "--out", o],
            1,
            "trials",
        ),
        (
            vec!["grasp", "--model", junk.to_str().unwrap()],
            1,
            "junk.xml",
        ),
        (vec!["grasp", "--dx-cm", "NaN"], 1, "dx-cm"),
        (vec!["bench", "--rounds", "0"], 2, "rounds"),
        (vec!["no-such-subcommand"], 2, "no-such-subcommand"),
    ];
    for (args, code, needle) in cases {
        let (got, text) = run(&args);
        assert_eq!(got, code, "{args:?}: {text}");
        assert!(
            text.contains(needle),
            "{args:?} should mention {needle}: {text}"
        );
        assert!(!text.contains("panicked"), "{args:?}: {text}");
    }
    // Wrong types and unknown keys in a config file.
    for (body, needle) in [
        ("updates = \"thirty\"\n", "updates"),
        ("[optimizer]\nrule = \"sgd\"\n", "rule"),
        ("seed = 1.5\n", "seed"),
        ("alpha_deg = nan\n", "alpha-deg"),
        ("[timing]\nduration = -1.0\n", "duration"),
        ("\u{0}\u{1}garbage", "config"),
    ] {
        let cfg = tmp.path().join("c.toml");
        std::fs::write(&cfg, body).unwrap();
        let (code, text) = run(&["learn", "--config", cfg.to_str().unwrap(), "--out", o]);
        assert_eq!(code, 1, "{body:?}: {text}");
        assert!(
            text.contains(needle),
            "{body:?} should mention {needle}: {text}"
        );
        assert!(!text.contains("panicked"), "{text}");
    }
    assert!(
        !Path::new(o).join("learning_curve.csv").exists(),
        "no result was presented"
    );
}

#[test]
fn an_unstable_rollout_is_a_marked_failure_not_a_crash() {
    let scene = Scene::load(models_dir().join("scene_cylinder.xml")).unwrap();
    let config = pi2grasp::grasp::session::LearnConfig::default();
    let policy: GraspPolicy = pi2grasp::grasp::session::initial_policy(&config, &scene).unwrap();
    let dist = RotatedGaussian::new(0.0, 0.0, 0.0).unwrap();
    let task = GraspTask::with_eval_offsets(scene, policy.clone(), Box::new(dist), vec![]).unwrap();
    let at = ObjectOffset {
        dx: 0.0,
        dy: 0.0,
        yaw: 0.0,
    };
    for wild in [1e9, f64::NAN, -1e12] {
        let theta = vec![wild; policy.params().len()];
        let out = task.run(&theta, &at);
        assert!(!out.success);
        assert!(out.fault.is_some(), "θ = {wild}: {out:?}");
    }
    // The task is not poisoned: a sane roll-out afterwards still works.
    let out = task.run(&policy.params(), &at);
    assert!(out.fault.is_none() && out.success, "{out:?}");
}

fn small_config(dir: &Path, updates: usize) -> std::path::PathBuf {
    let cfg = dir.join("small.toml");
    std::fs::write(
        &cfg,
        format!("updates = {updates}\nrollouts = 6\neval_positions = 6\nseed = 11\n"),
    )
    .unwrap();
    cfg
}

fn wait_for(path: &Path, timeout: Duration) {
    let t = Instant::now();
    while !path.exists() {
        assert!(t.elapsed() < timeout, "{} did not appear", path.display());
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn sigkill_and_ctrl_c_then_resume_give_the_uninterrupted_curve() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = small_config(tmp.path(), 4);
    let cfg = cfg.to_str().unwrap();
    let straight = tmp.path().join("straight");
    let (code, text) = run(&[
        "learn",
        "--config",
        cfg,
        "--out",
        straight.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
    let want = std::fs::read(straight.join("learning_curve.csv")).unwrap();
    let want_evals = std::fs::read(straight.join("evaluation.csv")).unwrap();

    for (signal, name) in [("-KILL", "killed"), ("-INT", "interrupted")] {
        let dir = tmp.path().join(name);
        let child = Command::new(BIN)
            .args(["learn", "--config", cfg, "--out", dir.to_str().unwrap()])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        wait_for(&dir.join("checkpoint.json"), Duration::from_secs(120));
        let ok = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(ok.success());
        let out = child.wait_with_output().unwrap();
        if signal == "-INT" {
            let err = String::from_utf8_lossy(&out.stderr);
            // Either it stopped cleanly after an update, or it had already finished.
            assert!(
                out.status.code() == Some(1) && err.contains("--resume") || out.status.success(),
                "{err}"
            );
        }
        let (code, text) = run(&["learn", "--resume", dir.to_str().unwrap()]);
        assert_eq!(code, 0, "{name}: {text}");
        let got = std::fs::read(dir.join("learning_curve.csv")).unwrap();
        assert_eq!(got, want, "{name} + resume changed the learning curve");
        let got = std::fs::read(dir.join("evaluation.csv")).unwrap();
        assert_eq!(got, want_evals, "{name} + resume changed evaluation.csv");
        assert!(dir.join("policy_final.json").exists());
    }
}
