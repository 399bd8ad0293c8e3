//! Reliability, round four (issue 37), the outputs: `check` counts each real file once whatever links a
//! folder holds and never pairs NaN positions (finding 5); `check --json/--junit` and `rescore --out` never
//! replace a file without `--force`, nor an input even with it (10); `check` locks its output folder and
//! writes through temporary files of its own (11); `plan` and `export` replace their sets all or none, also
//! when killed while moving them in (7), and a killed run's staging folder is removed by the next (8).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use crate::common::{pi2grasp, run_session_in_pool, BIN, SOURCE};

/// An `eval.csv` of 30 trials at fixed places (`x` for every trial's `object_x`, or its own place), the
/// first `ok` of which succeed (and every one lifts).
fn eval_csv(dir: &Path, ok: usize, x: Option<&str>) {
    std::fs::create_dir_all(dir).unwrap();
    let mut t = String::from(
        "trial,object_x,object_y,success,relative_error_mm,lift,fault,object_yaw_deg\n",
    );
    for i in 0..30 {
        let ox = x.map_or(format!("{}", 0.6 + i as f64 * 1e-3), String::from);
        t.push_str(&format!("{i},{ox},0.01,{},1.0,true,,0.0\n", i < ok));
    }
    std::fs::write(dir.join("eval.csv"), t).unwrap();
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn check_counts_a_linked_file_once_and_never_pairs_nan_places() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let (a, b) = (t.join("a"), t.join("b"));
    eval_csv(&a, 30, None);
    eval_csv(&b, 24, None);
    // 30/30 → 24/30 on the same places: McNemar p = 2^-6, Holm over the two cells 0.031: a drop.
    for d in [&a, &b] {
        std::os::unix::fs::symlink(".", d.join("latest")).unwrap();
    }
    let report = t.join("links.json");
    let (code, text) = pi2grasp(&["check", s(&a), s(&b), "--json", s(&report)]);
    assert_eq!(
        code, 1,
        "a link back into the folder diluted Holm's correction: {text}"
    );
    let r = json(&report);
    assert_eq!(r["cells"].as_array().unwrap().len(), 2, "{text}");
    assert!(!text.contains("latest/"), "{text}");

    // NaN places are not "the same positions": the cell is tested unpaired.
    let (na, nb) = (t.join("nan_a"), t.join("nan_b"));
    eval_csv(&na, 30, Some("NaN"));
    eval_csv(&nb, 24, Some("NaN"));
    let report = t.join("nan.json");
    let (_, text) = pi2grasp(&["check", s(&na), s(&nb), "--json", s(&report)]);
    let r = json(&report);
    for c in r["cells"].as_array().unwrap() {
        assert_eq!(c["test"], "fisher", "NaN places paired: {text}");
    }
}

#[test]
fn check_reports_never_replace_a_file_without_force_nor_an_input() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let (a, b) = (t.join("a"), t.join("b"));
    eval_csv(&a, 30, None);
    eval_csv(&b, 30, None);
    let input = std::fs::read(a.join("eval.csv")).unwrap();
    // One report named by `flag`; check.json (for --junit) into the test's folder.
    let report = |flag: &str, file: &Path, force: bool| {
        let mut args = vec!["check", s(&a), s(&b), flag, s(file)];
        if flag == "--junit" {
            args.extend(["--out", s(t)]);
        }
        if force {
            args.push("--force");
        }
        pi2grasp(&args)
    };
    // An input, named directly or through a link, even with --force.
    let (code, text) = pi2grasp(&["check", s(&a), s(&b), "--json", s(&a.join("eval.csv"))]);
    assert_eq!(code, 1, "{text}");
    assert_eq!(
        std::fs::read(a.join("eval.csv")).unwrap(),
        input,
        "the baseline was overwritten"
    );
    std::os::unix::fs::symlink(a.join("eval.csv"), t.join("link.json")).unwrap();
    for target in [a.join("eval.csv"), t.join("link.json")] {
        for flag in ["--json", "--junit"] {
            let (code, text) = report(flag, &target, true);
            assert_eq!(code, 1, "{text}");
            assert!(text.contains("a file the check reads"), "{text}");
            assert!(!text.contains("panicked"), "{text}");
        }
    }
    assert_eq!(
        std::fs::read(a.join("eval.csv")).unwrap(),
        input,
        "the baseline was overwritten"
    );
    // One file for both reports.
    let x = t.join("x");
    let (code, text) = pi2grasp(&["check", s(&a), s(&b), "--json", s(&x), "--junit", s(&x)]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("different files"), "{text}");
    assert!(!x.exists(), "{text}");
    // An existing file: refused without --force (and left alone), replaced with it.
    for flag in ["--json", "--junit"] {
        let old = t.join(format!("old{flag}"));
        std::fs::write(&old, "keep").unwrap();
        let (code, text) = report(flag, &old, false);
        assert_eq!(code, 1, "{text}");
        assert!(text.contains(s(&old)) && text.contains("--force"), "{text}");
        assert_eq!(std::fs::read_to_string(&old).unwrap(), "keep");
        let (code, text) = report(flag, &old, true);
        assert_eq!(code, 0, "{text}");
        assert_ne!(std::fs::read_to_string(&old).unwrap(), "keep");
    }
}

#[test]
fn rescore_out_never_replaces_a_file_without_force_nor_a_session_file() {
    let tmp = tempfile::tempdir().unwrap();
    let session = tmp.path().join("s");
    let config = pi2grasp::session::LearnConfig {
        updates: 1,
        rollouts: 4,
        eval_positions: 2,
        seed: 3,
        ..pi2grasp::session::LearnConfig::default()
    };
    run_session_in_pool(&config, &session, false, 1);
    let inputs = [
        session.join("config.resolved.toml"),
        session.join("policy_initial.json"),
        session.join("rollouts/update_001.csv"),
    ];
    let before = std::fs::read(&inputs[0]).unwrap();
    let (code, text) = pi2grasp(&["rescore", s(&session), "--out", s(&inputs[0])]);
    assert_eq!(code, 1, "{text}");
    assert_eq!(
        std::fs::read(&inputs[0]).unwrap(),
        before,
        "the configuration was overwritten"
    );
    for input in &inputs {
        let before = std::fs::read(input).unwrap();
        let (code, text) = pi2grasp(&["rescore", s(&session), "--out", s(input), "--force"]);
        assert_eq!(code, 1, "{text}");
        assert!(text.contains("a file of the session"), "{text}");
        assert_eq!(
            std::fs::read(input).unwrap(),
            before,
            "{} overwritten",
            input.display()
        );
    }
    let old = tmp.path().join("rescore.csv");
    std::fs::write(&old, "keep").unwrap();
    let (code, text) = pi2grasp(&["rescore", s(&session), "--out", s(&old)]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("--force"), "{text}");
    assert_eq!(std::fs::read_to_string(&old).unwrap(), "keep");
    let (code, text) = pi2grasp(&["rescore", s(&session), "--out", s(&old), "--force"]);
    assert_eq!(code, 0, "{text}");
    assert!(std::fs::read_to_string(&old)
        .unwrap()
        .starts_with("update,"));
    // A new file in the session folder is no input.
    let (code, text) = pi2grasp(&[
        "rescore",
        s(&session),
        "--out",
        s(&session.join("rescore.csv")),
    ]);
    assert_eq!(code, 0, "{text}");
}

#[test]
fn check_locks_its_folder_and_never_uses_a_shared_temporary_name() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let (a, b, out) = (t.join("a"), t.join("b"), t.join("out"));
    eval_csv(&a, 30, None);
    eval_csv(&b, 30, None);
    // What another check writing DIR/check.json at this moment would hold: its temporary file of the
    // shared name (a folder here, so that using it fails at once).
    std::fs::create_dir_all(out.join(".check.json.tmp")).unwrap();
    let (code, text) = pi2grasp(&["check", s(&a), s(&b), "--out", s(&out)]);
    assert_eq!(code, 0, "{text}");
    assert!(out.join("check.json").is_file());
    assert!(
        out.join(".check.json.tmp").is_dir(),
        "another run's file was touched"
    );
    // A folder locked by another run is refused, naming the holder.
    let lock = pi2grasp::report::lock::OutputLock::acquire(&out, 0).unwrap();
    let (code, text) = pi2grasp(&["check", s(&a), s(&b), "--out", s(&out)]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains(&format!("pid {}", std::process::id())),
        "{text}"
    );
    drop(lock);
    // Nothing of check's is left behind in the folder.
    let left: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != ".check.json.tmp" && n != "check.json")
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

/// The files of `dir` (hidden ones aside) with their bytes.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .map(|n| (n.clone(), std::fs::read(dir.join(&n)).unwrap()))
        .collect();
    v.sort();
    v
}

/// Runs the binary under `strace`, killed (SIGKILL) at its `when`-th call of `syscall` (`rename`, or
/// `renameat2`, which the folder exchange uses; strace counts each system call on its own); whether it
/// was killed (else it ran to its end).
fn killed_at(syscall: &str, when: usize, args: &[&str]) -> bool {
    let status = Command::new("strace")
        .args(["-f", "-qq", "-o", "/dev/null", "-e"])
        .arg(format!("inject={syscall}:signal=KILL:when={when}"))
        .arg(BIN)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .unwrap();
    // strace ends as its tracee did: killed by the same signal (or 128 + 9).
    use std::os::unix::process::ExitStatusExt;
    let killed = status.signal() == Some(9) || status.code() == Some(137);
    assert!(
        killed || status.success(),
        "strace {syscall} {when}: {status}"
    );
    killed
}

fn strace_works() -> bool {
    Command::new("strace")
        .args(["-qq", "-o", "/dev/null", "true"])
        .status()
        .is_ok_and(|s| s.success())
}

fn policy() -> PathBuf {
    Path::new(SOURCE).join("results/fig3/sessions/alpha_45_seed_1/policy_final.json")
}

#[test]
fn export_force_killed_while_moving_its_pair_in_leaves_one_whole_pair() {
    if !strace_works() {
        eprintln!("skipped: strace cannot trace here");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let (p, out) = (policy(), tmp.path().join("e"));
    let export = |dx: &str, into: &Path, force: bool| {
        let mut args = vec![
            "export",
            "--policy",
            s(&p),
            "--time-scale",
            "11",
            "--dx-cm",
            dx,
            "--out",
            s(into),
        ];
        if force {
            args.push("--force");
        }
        args.into_iter().map(String::from).collect::<Vec<_>>()
    };
    let run = |args: Vec<String>| {
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        pi2grasp(&refs)
    };
    let (code, text) = run(export("0", &out, false));
    assert_eq!(code, 0, "{text}");
    let old = files(&out);
    let new_dir = tmp.path().join("new");
    let (code, text) = run(export("1", &new_dir, false));
    assert_eq!(code, 0, "{text}");
    let new = files(&new_dir);
    assert_ne!(old, new);
    for (syscall, when) in [
        ("rename", 1),
        ("rename", 2),
        ("rename", 3),
        ("renameat2", 1),
    ] {
        let args = export("1", &out, true);
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let killed = killed_at(syscall, when, &refs);
        assert!(
            killed || (syscall, when) != ("rename", 1),
            "the first rename is always reached"
        );
        let now = files(&out);
        assert!(
            now == old || now == new,
            "killed at {syscall} {when}: {:?}",
            now.iter().map(|f| &f.0).collect::<Vec<_>>()
        );
        // The next run on the folder (refused here: the pair exists) completes a committed set first.
        let _ = run(export("0", &out, false));
        let now = files(&out);
        assert!(
            now == old || now == new,
            "killed at {syscall} {when}, after the next run: {:?}",
            now.iter().map(|f| &f.0).collect::<Vec<_>>()
        );
        // Back to the old pair for the next kill.
        let (code, text) = run(export("0", &out, true));
        assert_eq!(code, 0, "{text}");
    }
}

/// `plan --no-validate` of the cylinder with `top` grasps into `out`.
fn plan(out: &Path, top: &str) -> (i32, String) {
    pi2grasp(&[
        "plan",
        "--object",
        "cylinder",
        "--top",
        top,
        "--no-validate",
        "--out",
        s(out),
    ])
}

#[test]
fn a_killed_plans_staging_folder_is_removed_by_the_next_plan() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("p");
    // A staging folder of a pid that no longer runs (pid_max is at most 2^22).
    let stale = out.join(".plan-staging-4194305");
    std::fs::create_dir_all(&stale).unwrap();
    std::fs::write(stale.join("grasps.csv"), "half").unwrap();
    let (code, text) = plan(&out, "1");
    assert_eq!(code, 0, "{text}");
    assert!(!stale.exists(), "{text}");
    assert!(out.join("grasps.csv").is_file());
}

#[test]
#[ignore = "slow: up to eight plans of the cylinder (~50 s); full suite: scripts/test.sh"]
fn plan_killed_while_replacing_its_set_leaves_the_old_set_or_the_new_one() {
    if !strace_works() {
        eprintln!("skipped: strace cannot trace here");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let (out, reference) = (tmp.path().join("p"), tmp.path().join("one"));
    let (code, text) = plan(&out, "2");
    assert_eq!(code, 0, "{text}");
    let old = files(&out);
    let (code, text) = plan(&reference, "1");
    assert_eq!(code, 0, "{text}");
    let new = files(&reference);
    let names = |v: &[(String, Vec<u8>)]| v.iter().map(|f| f.0.clone()).collect::<Vec<_>>();
    let csv = |v: &[(String, Vec<u8>)]| v.iter().find(|f| f.0 == "grasps.csv").map(|f| f.1.clone());
    let whole = |now: &[(String, Vec<u8>)]| {
        (names(now) == names(&old) && csv(now) == csv(&old))
            || (names(now) == names(&new) && csv(now) == csv(&new))
    };
    // Six files are written into the staging folder (six renames) before the set takes the old one's
    // place: the third rename is in the staging, the tenth would be inside a replace made of renames,
    // the first `renameat2` is the exchange.
    let (o, r) = (s(&out).to_string(), "1".to_string());
    for (syscall, when) in [("rename", 3), ("rename", 10), ("renameat2", 1)] {
        let killed = killed_at(
            syscall,
            when,
            &[
                "plan",
                "--object",
                "cylinder",
                "--top",
                &r,
                "--no-validate",
                "--out",
                &o,
            ],
        );
        assert!(killed || when != 3, "the third rename is always reached");
        let now = files(&out);
        assert!(whole(&now), "killed at {syscall} {when}: {:?}", names(&now));
        // The next run on the folder removes what the killed one left.
        drop(pi2grasp::report::lock::OutputLock::acquire(&out, 0).unwrap());
        let now = files(&out);
        assert!(
            whole(&now),
            "killed at {syscall} {when}, then locked: {:?}",
            names(&now)
        );
        let left: Vec<String> = std::fs::read_dir(tmp.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains("staging"))
            .collect();
        assert!(left.is_empty(), "{left:?}");
        if names(&now) != names(&old) {
            let (code, text) = plan(&out, "2");
            assert_eq!(code, 0, "{text}");
        }
    }
}
