//! Reliability, from outside: the binary under hostile input, SIGKILL and Ctrl-C. Whatever happens, a run
//! finishes or says why not, exits non-zero, never panics, and what it finished is not lost.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use pi2grasp::grasp::{GraspPolicy, GraspTask, ObjectOffset, RotatedGaussian};
use pi2grasp::scene::{models_dir, Scene};

const BIN: &str = env!("CARGO_BIN_EXE_pi2grasp");

use crate::common::edit_checkpoint;
use crate::common::pi2grasp as run;

/// A reader that goes away (`pi2grasp … | head`) ends the run quietly (SIGPIPE's default action, as any
/// Unix filter), never with a panic on the failed write.
#[test]
fn a_closed_stdout_pipe_ends_the_run_without_a_panic() {
    use std::os::unix::process::ExitStatusExt;
    for args in [&["--help"][..], &["learn", "--help"][..], &["grasp"][..]] {
        let mut child = Command::new(BIN)
            .args(args)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Close the read end before the child writes (it is still starting up).
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(
            out.status.success() || out.status.signal() == Some(13),
            "{args:?}: {:?} {stderr}",
            out.status
        );
    }
}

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
    let config = pi2grasp::session::LearnConfig::default();
    let policy: GraspPolicy = pi2grasp::session::initial_policy(&config, &scene).unwrap();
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

// ------------------------------------------------------------------------------------------------------
// Issue 14, one test per class. Each runs the binary only (no library API), so that the same file can be
// run against an older build.

/// A session with tiny settings (real simulation; a few seconds).
fn tiny(dir: &Path, name: &str, extra: &str) -> std::path::PathBuf {
    let cfg = dir.join(format!("{name}.toml"));
    std::fs::write(&cfg, format!("updates = 1\neval_positions = 2\n{extra}")).unwrap();
    cfg
}

fn learn_ok(cfg: &Path, out: &Path) {
    let (code, text) = run(&[
        "learn",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
}

/// Every file of a folder (recursively) with its bytes.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let name = p.strip_prefix(dir).unwrap().display().to_string();
                out.push((name, std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

const FAR: &str = "[timing]\napproach_distance = 1.0\napproach_height = 0.5\n";

/// Class 1: a NaN (the error of a faulted roll-out) in the checkpoint; resume gives the same bytes.
#[test]
fn a_session_with_faulted_rollouts_resumes_byte_identical() {
    let tmp = tempfile::tempdir().unwrap();
    // The issue's case: the reach starts 1 m behind and 0.5 m above the grasp, out of the arm's reach, so
    // every roll-out faults and every evaluation error is NaN.
    let cfg = tmp.path().join("far.toml");
    std::fs::write(
        &cfg,
        format!("updates = 120\nrollouts = 2\neval_positions = 2\nseed = 4\n{FAR}"),
    )
    .unwrap();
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
    let evals = std::fs::read_to_string(straight.join("evaluation.csv")).unwrap();
    assert!(
        evals.contains("NaN"),
        "the evaluation errors are NaN: {evals:.300}"
    );
    // A finished session resumes (it reads the checkpoint) and changes nothing.
    let before = snapshot(&straight);
    let (code, text) = run(&["learn", "--resume", straight.to_str().unwrap()]);
    assert_eq!(
        code, 0,
        "resuming a finished session with NaN in its checkpoint: {text}"
    );
    assert_eq!(snapshot(&straight), before);

    for signal in ["-INT", "-KILL"] {
        let dir = tmp.path().join(format!("cut{signal}"));
        let child = Command::new(BIN)
            .args(["learn", "--config", cfg, "--out", dir.to_str().unwrap()])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        wait_for(&dir.join("checkpoint.json"), Duration::from_secs(120));
        let ok = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(ok.success());
        child.wait_with_output().unwrap();
        let (code, text) = run(&["learn", "--resume", dir.to_str().unwrap()]);
        assert_eq!(code, 0, "{signal} + resume: {text}");
        for f in [
            "learning_curve.csv",
            "evaluation.csv",
            "policy_final.json",
            "checkpoint.json",
            "config.resolved.toml",
            "policy_initial.json",
        ] {
            assert_eq!(
                std::fs::read(dir.join(f)).unwrap(),
                std::fs::read(straight.join(f)).unwrap(),
                "{signal} + resume changed {f}"
            );
        }
    }
}

/// Class 2: a checkpoint of another session (other seed, other K) is refused, naming both sides.
#[test]
fn a_checkpoint_of_another_session_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let a = tmp.path().join("a");
    let b = tmp.path().join("b");
    learn_ok(&tiny(tmp.path(), "a", "seed = 11\nrollouts = 2\n"), &a);
    learn_ok(
        &tiny(tmp.path(), "b", "seed = 12\nrollouts = 3\n").clone(),
        &b,
    );
    let before = snapshot(&a);
    std::fs::copy(b.join("checkpoint.json"), a.join("checkpoint.json")).unwrap();
    let (code, text) = run(&["learn", "--resume", a.to_str().unwrap()]);
    assert_eq!(code, 1, "a foreign checkpoint was accepted: {text}");
    for needle in [
        "checkpoint.json",
        "config.resolved.toml",
        "seed",
        "rollouts",
    ] {
        assert!(text.contains(needle), "should name {needle}: {text}");
    }
    // Nothing but the checkpoint (which we replaced) changed.
    let after: Vec<_> = snapshot(&a)
        .into_iter()
        .filter(|(n, _)| n != "checkpoint.json")
        .collect();
    let unchanged: Vec<_> = before
        .iter()
        .filter(|(n, _)| n != "checkpoint.json")
        .cloned()
        .collect();
    assert_eq!(after, unchanged);
    // A's own checkpoint beside an initial policy that is not the one it learned from.
    let own = before
        .iter()
        .find(|(n, _)| n == "checkpoint.json")
        .map(|(_, b)| b.clone())
        .unwrap();
    std::fs::write(a.join("checkpoint.json"), own).unwrap();
    let policy = std::fs::read_to_string(a.join("policy_initial.json")).unwrap();
    assert!(policy.contains("\"tau\": 3.0,"));
    std::fs::write(
        a.join("policy_initial.json"),
        policy.replace("\"tau\": 3.0,", "\"tau\": 3.1,"),
    )
    .unwrap();
    let (code, text) = run(&["learn", "--resume", a.to_str().unwrap()]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("policy_initial.json"), "{text}");
}

/// Class 3: while one run writes a folder, every other writer is refused at once, naming its pid.
#[test]
fn a_second_writer_on_a_locked_folder_is_refused_at_once() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("r");
    // The first writer: a session that runs for a while, in a folder `reproduce` would use too.
    let d = root.join("fig3");
    let cfg = tmp.path().join("long.toml");
    std::fs::write(&cfg, "updates = 400\nrollouts = 4\neval_positions = 4\n").unwrap();
    let mut child = Command::new(BIN)
        .args([
            "learn",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            d.to_str().unwrap(),
        ])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    wait_for(&d.join("checkpoint.json"), Duration::from_secs(120));
    let pid = child.id().to_string();
    let ds = d.to_str().unwrap();
    let rs = root.to_str().unwrap();
    let second: Vec<Vec<&str>> = vec![
        vec!["learn", "--updates", "1", "--out", ds, "--force"],
        vec!["learn", "--resume", ds],
        vec![
            "eval", "--policy", "POLICY", "--trials", "1", "--out", ds, "--force",
        ],
        vec!["plan", "--object", "cylinder", "--no-validate", "--out", ds],
        vec!["reproduce", "fig3", "--quick", "--out", rs, "--force"],
    ];
    let policy = d.join("policy_initial.json");
    for args in second {
        let args: Vec<&str> = args
            .iter()
            .map(|a| {
                if *a == "POLICY" {
                    policy.to_str().unwrap()
                } else {
                    a
                }
            })
            .collect();
        let t = Instant::now();
        let mut c = Command::new(BIN)
            .args(&args)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // "At once": well before it could have done any work.
        while c.try_wait().unwrap().is_none() {
            if t.elapsed() > Duration::from_secs(20) {
                let _ = c.kill();
                let _ = child.kill();
                panic!("{args:?} was not refused while {ds} is being written");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let out = c.wait_with_output().unwrap();
        let text = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {text}");
        assert!(
            text.contains("in use") && text.contains(&pid),
            "{args:?} should name the holder's pid {pid}: {text}"
        );
    }
    assert!(
        child.try_wait().unwrap().is_none(),
        "the first writer still runs"
    );
    child.kill().unwrap();
    child.wait().unwrap();
    // Its lock died with it: the folder can be written again.
    let (code, text) = run(&[
        "eval",
        "--policy",
        policy.to_str().unwrap(),
        "--trials",
        "1",
        "--out",
        ds,
        "--force",
    ]);
    assert_eq!(code, 0, "{text}");
}

fn copy_experiment(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let p = e.unwrap().path();
        if p.is_file() {
            std::fs::copy(&p, to.join(p.file_name().unwrap())).unwrap();
        }
    }
}

/// Class 4: `plot` checks every CSV a figure depends on first, and leaves every PNG as it was if anything
/// is wrong.
#[test]
fn plot_refuses_bad_csvs_and_keeps_every_figure() {
    let tmp = tempfile::tempdir().unwrap();
    let results = Path::new(env!("CARGO_MANIFEST_DIR")).join("results");
    let root = tmp.path().join("root");
    for n in ["fig3", "table1", "finger_swap", "fig5"] {
        copy_experiment(&results.join(n), &root.join(n));
    }
    let (code, text) = run(&["plot", root.to_str().unwrap()]);
    assert_eq!(code, 0, "the committed results redraw: {text}");
    let good = snapshot(&root);
    let header = |f: &str| {
        std::fs::read_to_string(root.join(f))
            .unwrap()
            .lines()
            .next()
            .unwrap()
            .to_string()
    };
    let fig3_header = header("fig3/learning_curves.csv");
    let cases: Vec<(&str, String, &str)> = vec![
        ("fig3/learning_curves.csv", String::new(), "empty"),
        (
            "fig3/learning_curves.csv",
            format!("{fig3_header}\n"),
            "no rows",
        ),
        (
            "fig3/learning_curves.csv",
            format!("{fig3_header}\n0.0,1,0,0,NaN,1.0,,0\n"),
            "line 2, column success_rate",
        ),
        (
            "fig3/learning_curves.csv",
            format!("{fig3_header}\n0.0,1,0,0,0.5,inf,,0\n"),
            "column lift_success_rate",
        ),
        (
            "fig3/learning_curves.csv",
            format!("{fig3_header}\n0.0,1,0,0,0.5,1.0,,0\n0.0,1,1,20,-0.5,1.0,0.5,0\n"),
            "line 3, column success_rate",
        ),
        (
            "fig3/learning_curves.csv",
            format!("{fig3_header}\n0.0,1,0,0,0.5\n"),
            "line 2",
        ),
        // A CSV no figure draws today still has to be right.
        (
            "fig3/fresh.csv",
            format!("{}\n0.0,1,initial,100,1.5,0.9\n", header("fig3/fresh.csv")),
            "fresh.csv, line 2, column success_rate",
        ),
        (
            "table1/table1_per_seed.csv",
            format!("{}\n", header("table1/table1_per_seed.csv")),
            "table1_per_seed.csv",
        ),
        (
            "finger_swap/trials.csv",
            "seed,variant\n1,learned\n".into(),
            "header",
        ),
    ];
    for (file, body, needle) in cases {
        let path = root.join(file);
        let original = std::fs::read(&path).unwrap();
        std::fs::write(&path, &body).unwrap();
        let (code, text) = run(&["plot", root.to_str().unwrap()]);
        assert_eq!(code, 1, "{file} = {body:?}: {text}");
        assert!(
            text.contains(file.split('/').nth(1).unwrap()) && text.contains(needle),
            "{file} = {body:?} should be named with {needle:?}: {text}"
        );
        std::fs::write(&path, &body).unwrap();
        let now: Vec<_> = snapshot(&root)
            .into_iter()
            .filter(|(n, _)| !n.ends_with(file))
            .collect();
        let was: Vec<_> = good
            .iter()
            .filter(|(n, _)| !n.ends_with(file))
            .cloned()
            .collect();
        assert_eq!(now, was, "{file} = {body:?}: a figure changed");
        std::fs::write(&path, original).unwrap();
    }
}

/// Class 5: temporary files are hidden, removed on error paths, and swept (with a note) on the next run.
#[test]
fn temporary_files_never_stay_among_the_results() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tiny(tmp.path(), "t", "rollouts = 2\n");
    // A write that fails at the end (the figure's place is taken by a folder) leaves no temporary file.
    let d = tmp.path().join("d");
    std::fs::create_dir_all(d.join("learning_curve.png")).unwrap();
    let (code, text) = run(&[
        "learn",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        d.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{text}");
    let left: Vec<String> = names(&d)
        .into_iter()
        .filter(|n| n.contains("tmp"))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
    // Leftovers of a killed run (as the issue found them) are swept by the next run on the folder.
    std::fs::remove_dir(d.join("learning_curve.png")).unwrap();
    std::fs::write(d.join(".policy_final.json.tmp"), b"").unwrap();
    std::fs::write(d.join("learning_curve.tmp.png"), vec![7u8; 28_000]).unwrap();
    std::fs::write(d.join(".checkpoint.json.tmp"), b"{\"half").unwrap();
    let (code, text) = run(&["learn", "--resume", d.to_str().unwrap()]);
    assert_eq!(code, 0, "{text}");
    let left: Vec<String> = names(&d)
        .into_iter()
        .filter(|n| n.contains("tmp"))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
    assert!(
        text.contains("learning_curve.tmp.png") && text.contains("temporary"),
        "the sweep is noted on stderr: {text}"
    );
}

/// Class 6: a `--force` run killed early leaves no mix of the old run's results and the new run's files.
#[test]
fn a_killed_force_run_leaves_no_mixed_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path().join("d");
    learn_ok(&tiny(tmp.path(), "old", "seed = 21\nrollouts = 2\n"), &d);
    assert!(d.join("policy_final.json").exists());
    let cfg = tmp.path().join("new.toml");
    std::fs::write(
        &cfg,
        "updates = 300\nrollouts = 4\neval_positions = 4\nseed = 22\n",
    )
    .unwrap();
    let mut child = Command::new(BIN)
        .args([
            "learn",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            d.to_str().unwrap(),
            "--force",
        ])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill it as soon as the new run has written its configuration.
    let t = Instant::now();
    loop {
        let c = std::fs::read_to_string(d.join("config.resolved.toml")).unwrap_or_default();
        if c.contains("seed = 22") {
            break;
        }
        assert!(
            t.elapsed() < Duration::from_secs(120),
            "the new run did not start"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    for old in ["policy_final.json", "learning_curve.png"] {
        assert!(
            !d.join(old).exists(),
            "the old run's {old} stayed beside the new run's config: {:?}",
            names(&d)
        );
    }
    if d.join("learning_curve.csv").exists() {
        let curve = std::fs::read_to_string(d.join("learning_curve.csv")).unwrap();
        assert!(curve.lines().count() <= 301);
    }
}

/// Class 7: a write error names the file being written.
#[test]
fn write_errors_name_the_file() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tiny(tmp.path(), "w", "rollouts = 2\n");
    for file in [
        "evaluation.csv",
        "learning_curve.csv",
        "policy_initial.json",
    ] {
        let d = tmp.path().join(format!("d-{file}"));
        // A folder where the file goes: the write fails (as root, read-only permissions would not).
        std::fs::create_dir_all(d.join(file)).unwrap();
        let (code, text) = run(&[
            "learn",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            d.to_str().unwrap(),
        ]);
        assert_eq!(code, 1, "{text}");
        let named = d.join(file);
        assert!(
            text.contains(named.to_str().unwrap()),
            "the error should name {}: {text}",
            named.display()
        );
    }
    // plan and eval: the folder is a file.
    let file = tmp.path().join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let policy = tmp
        .path()
        .join("d-evaluation.csv")
        .join("policy_initial.json");
    for args in [
        vec![
            "plan",
            "--object",
            "cylinder",
            "--no-validate",
            "--out",
            file.to_str().unwrap(),
        ],
        vec![
            "eval",
            "--policy",
            policy.to_str().unwrap(),
            "--trials",
            "2",
            "--out",
            file.to_str().unwrap(),
        ],
    ] {
        let (code, text) = run(&args);
        assert_eq!(code, 1, "{args:?}: {text}");
        assert!(text.contains(file.to_str().unwrap()), "{args:?}: {text}");
    }
}

/// Runs the binary under a 4 GB address-space limit (so that an unbounded read fails instead of filling
/// the machine's memory), for at most 60 s.
fn run_limited(args: &[&str]) -> (i32, String, Duration) {
    let t = Instant::now();
    let mut c = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 4000000; exec \"$0\" \"$@\"")
        .arg(BIN)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    while c.try_wait().unwrap().is_none() && t.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = c.kill();
    let out = c.wait_with_output().unwrap();
    let text =
        String::from_utf8_lossy(&out.stderr).into_owned() + &String::from_utf8_lossy(&out.stdout);
    (out.status.code().unwrap_or(-1), text, t.elapsed())
}

/// Class 8: the smaller classes (overflowing options, experiment lists, unbounded inputs, inconsistent
/// checkpoints, eval's folder rule, empty folders after a failure, echoed input).
#[test]
fn options_lists_limits_checkpoints_and_folders_are_checked() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let gone = |p: &Path| assert!(!p.exists(), "{} was left behind", p.display());

    // Numeric options the parser accepts but that overflow inside name the option and leave nothing.
    let o = t.join("o1");
    let (code, text) = run(&[
        "learn",
        "--seed",
        "18446744073709551615",
        "--out",
        o.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("seed"), "{text}");
    gone(&o);
    let o = t.join("o2");
    let (code, text) = run(&[
        "reproduce",
        "fig3",
        "--quick",
        "--seeds",
        "18446744073709551615",
        "--out",
        o.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("--seeds"), "{text}");
    gone(&o);

    // Experiment lists that would be truncated or repeated.
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    for (file, from, to, needle) in [
        (
            "fig6.toml",
            "x_range_m = [-0.3, 0.1]",
            "x_range_m = [-0.3, 0.1, 0.4]",
            "x_range_m",
        ),
        (
            "fig6.toml",
            "skip_near_start_m = 0.15",
            "skip_near_start_m = -0.15",
            "skip_near_start_m",
        ),
        (
            "fig3.toml",
            "alphas_deg = [0.0, 45.0, 90.0, 135.0]",
            "alphas_deg = [0.0, 45.0, 45.0]",
            "alphas_deg",
        ),
        (
            "table1.toml",
            "sigmas_cm = [0.5, 1.0, 5.0]",
            "sigmas_cm = [0.5, 0.5]",
            "sigmas_cm",
        ),
        ("fig7.toml", "ranks = [1, 2]", "ranks = [2, 2]", "ranks"),
    ] {
        let ex = t.join(format!("ex-{file}"));
        copy_experiment(&src, &ex);
        let text = std::fs::read_to_string(ex.join(file)).unwrap();
        assert!(text.contains(from), "{file} changed: update this test");
        std::fs::write(ex.join(file), text.replace(from, to)).unwrap();
        let o = t.join(format!("out-{file}"));
        let name = file.trim_end_matches(".toml");
        let (code, text) = run(&[
            "reproduce",
            name,
            "--quick",
            "--experiments",
            ex.to_str().unwrap(),
            "--out",
            o.to_str().unwrap(),
        ]);
        assert_eq!(code, 1, "{file}: {to}: {text}");
        assert!(
            text.contains(needle) && text.contains(file),
            "{file}: {text}"
        );
        gone(&o);
    }

    // Inputs past the size limit: a config that never ends, a 17 MB one, policies, models.
    let big = t.join("big.toml");
    {
        let mut body = String::from("# ");
        body.push_str(&"x".repeat(17 << 20));
        body.push('\n');
        std::fs::write(&big, body).unwrap();
    }
    let big_xml = t.join("big.xml");
    std::fs::write(&big_xml, vec![b' '; 65 << 20]).unwrap();
    let o = t.join("o3");
    let os = o.to_str().unwrap();
    for (args, needle) in [
        (
            vec!["learn", "--config", "/dev/zero", "--out", os],
            "/dev/zero",
        ),
        (
            vec!["learn", "--config", big.to_str().unwrap(), "--out", os],
            "big.toml",
        ),
        (
            vec!["eval", "--policy", "/dev/zero", "--out", os],
            "/dev/zero",
        ),
        (
            vec!["eval", "--policy", big.to_str().unwrap(), "--out", os],
            "big.toml",
        ),
        (
            vec!["learn", "--model", "/dev/zero", "--out", os],
            "/dev/zero",
        ),
        (
            vec!["learn", "--model", big_xml.to_str().unwrap(), "--out", os],
            "big.xml",
        ),
    ] {
        let (code, text, took) = run_limited(&args);
        assert_eq!(code, 1, "{args:?}: {text}");
        assert!(text.contains(needle), "{args:?}: {text}");
        assert!(took < Duration::from_secs(30), "{args:?} took {took:?}");
        gone(&o);
    }

    // Hand-edited checkpoints with a recomputed checksum that disagree with themselves.
    let s = t.join("s");
    let cfg = t.join("s.toml");
    std::fs::write(&cfg, "updates = 2\nrollouts = 2\neval_positions = 2\n").unwrap();
    learn_ok(&cfg, &s);
    let good = std::fs::read(s.join("checkpoint.json")).unwrap();
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    let edits: Vec<(&str, Edit)> = vec![
        (
            "one row fewer",
            Box::new(|p| {
                p["rows"].as_array_mut().unwrap().pop();
            }),
        ),
        (
            "an evaluation row fewer",
            Box::new(|p| {
                p["evaluations"].as_array_mut().unwrap().pop();
            }),
        ),
        (
            "a renumbered update",
            Box::new(|p| {
                p["rows"][1]["update"] = serde_json::json!(5);
            }),
        ),
        (
            "a rate above 1",
            Box::new(|p| {
                p["rows"][0]["success_rate"] = serde_json::json!(3.0);
            }),
        ),
    ];
    for (what, edit) in edits {
        std::fs::write(s.join("checkpoint.json"), &good).unwrap();
        edit_checkpoint(&s, edit);
        let (code, text) = run(&["learn", "--resume", s.to_str().unwrap()]);
        assert_eq!(code, 1, "{what}: {text}");
        assert!(text.contains("checkpoint"), "{what}: {text}");
    }
    std::fs::write(s.join("checkpoint.json"), &good).unwrap();

    // eval: an --out that is a file fails before any trial; an existing eval.csv needs --force.
    let policy = s.join("policy_final.json");
    let ps = policy.to_str().unwrap();
    let file = t.join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let started = Instant::now();
    let (code, text) = run(&[
        "eval",
        "--policy",
        ps,
        "--trials",
        "3000",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(
        started.elapsed() < Duration::from_secs(15),
        "it ran the trials first"
    );
    let e = t.join("e");
    let es = e.to_str().unwrap();
    let (code, text) = run(&["eval", "--policy", ps, "--trials", "2", "--out", es]);
    assert_eq!(code, 0, "{text}");
    let first = std::fs::read(e.join("eval.csv")).unwrap();
    let (code, text) = run(&[
        "eval", "--policy", ps, "--trials", "3", "--seed", "2", "--out", es,
    ]);
    assert_eq!(code, 1, "eval.csv was overwritten: {text}");
    assert!(
        text.contains("--force") && text.contains("eval.csv"),
        "{text}"
    );
    assert_eq!(std::fs::read(e.join("eval.csv")).unwrap(), first);
    let (code, text) = run(&[
        "eval", "--policy", ps, "--trials", "3", "--seed", "2", "--out", es, "--force",
    ]);
    assert_eq!(code, 0, "{text}");
    assert_ne!(std::fs::read(e.join("eval.csv")).unwrap(), first);

    // A run that fails leaves no empty output folder (nor parents it created).
    let o = t.join("new").join("deeper");
    let (code, text) = run(&[
        "learn",
        "--grasp",
        "/no/such/grasp.json",
        "--out",
        o.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{text}");
    gone(&t.join("new"));

    // Error messages do not echo 100 kB of input.
    let huge = "h".repeat(100_000);
    let cfg = t.join("huge.toml");
    std::fs::write(&cfg, format!("{huge} = 1\n")).unwrap();
    for args in [
        vec!["learn", "--object", huge.as_str(), "--out", os],
        vec!["learn", "--seed", huge.as_str(), "--out", os],
        vec!["learn", "--config", cfg.to_str().unwrap(), "--out", os],
        vec!["no-such-command", huge.as_str()],
    ] {
        let (code, text) = run(&args);
        assert_ne!(code, 0, "{text:.200}");
        assert!(
            text.len() < 5_000,
            "{} bytes of message: {:.300}",
            text.len(),
            text
        );
        gone(&o);
    }
}
