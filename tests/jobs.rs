//! `reproduce --emit-jobs`: the learning sessions as independent `pi2grasp learn` commands, run here through
//! `xargs -P 2` (as a cluster would run them), then `reproduce` analyses: every CSV and TOML file is
//! byte-identical to a plain `reproduce` of the same experiments (the suite's shared run,
//! `common::reproduce_all_quick`).
//!
//! The jobs of every experiment are emitted and checked; those of four are run and analysed ([`RUN`]: Fig. 3's
//! sessions, which Fig. 4 reads, Table I's, and the objects benchmark's, which learn from their plans), since
//! the analysis of all eleven repeats the shared run's roll-outs and pictures (half a minute on 2 cores).
//! What is the plain run's already is not computed twice: its plans are copied in before the jobs are
//! emitted (a plan whose record matches is reused, as by any `reproduce`), and of the emitted sessions
//! whose `config.resolved.toml` is byte-identical to the plain run's, the first of each experiment runs
//! through xargs and the others are copied from the plain run. Every session whose configuration differs
//! (those that record their plan's path under `--out`) runs.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use crate::common::{copy_tree, reproduce_all_quick, BIN};

/// The experiments whose jobs run and whose analysis is compared, with their sessions (0: none of its own).
const RUN: [(&str, usize); 4] = [("fig3", 4), ("fig4", 0), ("table1", 3), ("objects", 2)];

fn run(cwd: &Path, args: &[&str]) -> Output {
    let o = Command::new(BIN)
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .output()
        .expect("the binary starts");
    assert!(
        o.status.success(),
        "pi2grasp {args:?}:\n{}{}",
        String::from_utf8_lossy(&o.stderr),
        String::from_utf8_lossy(&o.stdout)
    );
    o
}

/// The CSV and TOML files under `root`, relative to it, sorted.
fn data_files(root: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut todo = vec![root.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else if p.extension().is_some_and(|x| x == "csv" || x == "toml") {
                out.push(p.strip_prefix(root).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

#[test]
#[ignore = "slow: emits the jobs of reproduce all --quick, runs those of four experiments through xargs and analyses them (~30 s on 2 cores); full suite: scripts/test.sh"]
fn emitted_jobs_run_through_xargs_give_the_files_of_a_plain_reproduce() {
    let tmp = tempfile::tempdir().unwrap();
    let w = tmp.path();
    // The plain run: the shared one (`reproduce all --quick --threads 2`, `--out results` in its folder).
    let plain = &reproduce_all_quick().results;
    for e in std::fs::read_dir(plain).unwrap() {
        let plans = e.unwrap().path().join("plans");
        if plans.is_dir() {
            let to = w.join("jobs").join(plans.strip_prefix(plain).unwrap());
            std::fs::create_dir_all(to.parent().unwrap()).unwrap();
            copy_tree(&plans, &to);
        }
    }
    let o = run(
        w,
        &[
            "reproduce",
            "all",
            "--quick",
            "--out",
            "jobs",
            "--emit-jobs",
            "jobs.txt",
        ],
    );
    let lines: Vec<String> = std::fs::read_to_string(w.join("jobs.txt"))
        .unwrap()
        .lines()
        .map(str::to_owned)
        .collect();
    // --quick, one seed: Fig. 3's four α (shared by Fig. 4–6 and the swap), Table I's three σ, Fig. 3
    // literal's four α, Fig. 7's five grasps, five optimisers at two α, three uncertainty cases × 2, and the
    // objects benchmark's two quick objects.
    assert_eq!(lines.len(), 34, "{}", String::from_utf8_lossy(&o.stdout));
    assert!(
        lines.iter().all(|l| l.contains(" learn --config ")),
        "{lines:?}"
    );
    assert_eq!(
        lines
            .iter()
            .filter(|l| l.contains("/jobs/fig3/sessions/"))
            .count(),
        4
    );
    // Which jobs run: see the module docs.
    let jobs_root = w.join("jobs");
    let mut to_run = Vec::new();
    let mut ran_of = std::collections::BTreeSet::new();
    for l in &lines {
        let out = Path::new(
            l.split(" --out ")
                .nth(1)
                .unwrap()
                .split(' ')
                .next()
                .unwrap(),
        );
        let rel = out.strip_prefix(&jobs_root).unwrap();
        let experiment = rel.components().next().unwrap().as_os_str().to_owned();
        if !RUN.iter().any(|(name, _)| experiment == *name) {
            continue;
        }
        let config =
            |root: &Path| std::fs::read(root.join(rel).join("config.resolved.toml")).unwrap();
        if config(&jobs_root) != config(plain) || ran_of.insert(experiment) {
            to_run.push(l.as_str());
        } else {
            std::fs::remove_dir_all(out).unwrap();
            copy_tree(&plain.join(rel), out);
        }
    }
    // The first of Fig. 3's and of Table I's, both of the objects benchmark's (they record their plans).
    assert_eq!(to_run.len(), 4, "{to_run:?}");
    std::fs::write(w.join("run.txt"), to_run.join("\n") + "\n").unwrap();
    let status = Command::new("xargs")
        .args(["-d", "\n", "-P", "2", "-n", "1", "sh", "-c"])
        .current_dir(w)
        .stdin(std::fs::File::open(w.join("run.txt")).unwrap())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success(), "a job failed");
    // Everything of those experiments is done: nothing more to emit.
    let names: Vec<&str> = RUN.iter().map(|(name, _)| *name).collect();
    let args = |tail: &[&'static str]| -> Vec<&str> {
        let mut a = vec!["reproduce"];
        a.extend(&names);
        a.extend(["--quick", "--out", "jobs"]);
        a.extend(tail);
        a
    };
    run(w, &args(&["--emit-jobs", "again.txt"]));
    assert_eq!(std::fs::read_to_string(w.join("again.txt")).unwrap(), "");
    run(w, &args(&["--threads", "2"]));
    // Every session-running experiment found its sessions complete.
    for (name, n) in RUN.into_iter().filter(|(_, n)| *n > 0) {
        let s = std::fs::read_to_string(w.join("jobs").join(name).join("summary.md")).unwrap();
        assert!(
            s.contains(&format!(
                "({n} learning sessions were already complete and reused)"
            )),
            "{name}: {s}"
        );
    }
    let of_run = |root: &Path| -> Vec<PathBuf> {
        names
            .iter()
            .flat_map(|name| {
                data_files(&root.join(name))
                    .into_iter()
                    .map(|f| Path::new(name).join(f))
            })
            .collect()
    };
    let files = of_run(&w.join("jobs"));
    assert_eq!(files, of_run(plain));
    assert!(files.len() > 20, "{files:?}");
    for f in &files {
        // run.toml records the run's own wall time and reused sessions, which differ by design.
        if f.file_name().is_some_and(|n| n == "run.toml") {
            continue;
        }
        let mut ours = std::fs::read(w.join("jobs").join(f)).unwrap();
        // A session that learns from its experiment's plan records the plan's path, under its own --out.
        if f.file_name().is_some_and(|n| n == "config.resolved.toml") {
            ours = String::from_utf8(ours)
                .unwrap()
                .replace("grasp = \"jobs/", "grasp = \"results/")
                .into_bytes();
        }
        assert!(
            ours == std::fs::read(plain.join(f)).unwrap(),
            "{} differs",
            f.display()
        );
    }
}
