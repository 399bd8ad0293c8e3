//! The installable binary: a copy of it in an empty folder, with the source tree out of reach, runs
//! `learn`, `plan` and `reproduce all --quick` from the models and experiment files embedded in it.
//!
//! "Out of reach" is made literal where the machine allows it: the copied binary runs in a private mount
//! namespace (`unshare --mount`, or as a mapped root user where only user namespaces are allowed) in which
//! an empty tmpfs is mounted over the source tree (`CARGO_MANIFEST_DIR`, the path compiled into the
//! binary), so a read of any file there fails. Where no namespace can be made the test still runs the copy
//! from an empty folder, and says on stderr that the source tree was not hidden. The copy's
//! `reproduce all --quick` is the suite's one shared run (`common::reproduce_all_quick`), which `jobs` and
//! `reproduce` read too.

use std::path::Path;
use std::process::{Command, Stdio};

use crate::common::{reproduce_all_quick, Installed, Launcher, BIN, SOURCE};

#[test]
fn the_copied_binary_runs_learn_without_the_source_tree() {
    let tmp = tempfile::tempdir().unwrap();
    let inst = Installed::new(tmp.path());
    let w = tmp.path().join("work");
    std::fs::create_dir_all(&w).unwrap();
    if let Launcher::Hidden(_) = inst.launcher {
        // The namespace really hides the tree: a file every checkout has is unreadable inside it.
        let probe = inst
            .command(&w, Path::new("cat"))
            .arg(format!("{SOURCE}/models/scene_cylinder.xml"))
            .stdin(Stdio::null())
            .output()
            .unwrap();
        assert!(
            !probe.status.success(),
            "the source tree was readable inside the namespace"
        );
    }

    inst.run(
        &w,
        &[
            "learn",
            "--updates",
            "1",
            "--rollouts",
            "2",
            "--eval-positions",
            "2",
            "--threads",
            "2",
            "--out",
            "learn",
        ],
    );
    let curve = std::fs::read_to_string(w.join("learn/learning_curve.csv")).unwrap();
    assert_eq!(curve.lines().count(), 3, "{curve}");
    let resolved = std::fs::read_to_string(w.join("learn/config.resolved.toml")).unwrap();
    assert!(
        resolved.contains("model = \"pi2grasp:models/scene_cylinder.xml\""),
        "{resolved}"
    );
    assert!(!resolved.contains(SOURCE), "{resolved}");
}

#[test]
#[ignore = "slow: the shared reproduce all --quick (~2 min on 2 cores) and a plan; full suite: scripts/test.sh"]
fn the_copied_binary_runs_reproduce_all_quick_and_plan_without_the_source_tree() {
    // The shared run is the copy's own, in an empty folder with the source tree hidden.
    let q = reproduce_all_quick();
    assert!(q.installed.bin.is_file() && !q.installed.bin.starts_with(SOURCE));
    for name in pi2grasp::experiments::names() {
        let summary = q.results.join(name).join("summary.md");
        assert!(summary.is_file(), "{} is missing", summary.display());
    }
    // `plan` of a shipped object, by the same copy, in a folder of its own.
    let tmp = tempfile::tempdir().unwrap();
    let w = tmp.path();
    q.installed
        .run(w, &["plan", "--object", "cylinder", "--out", "plan"]);
    let grasps = std::fs::read_to_string(w.join("plan/grasps.csv")).unwrap();
    assert!(grasps.lines().count() >= 2, "{grasps}");
    assert!(w.join("plan/grasps.png").is_file());
}

#[test]
fn a_shipped_name_that_does_not_exist_is_a_clear_error() {
    let o = Command::new(BIN)
        .args(["grasp", "--model", "pi2grasp:models/no_such_scene.xml"])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("pi2grasp:models/no_such_scene.xml")
            && err.contains("pi2grasp:models/scene_cylinder.xml"),
        "{err}"
    );
}

#[test]
fn shipped_files_are_those_of_the_source_tree() {
    // build.rs embeds the listing of models/ and experiments/: every file there is served, byte for byte.
    for folder in ["models", "experiments"] {
        let listed = pi2grasp::scene::shipped::list(folder);
        let mut on_disk = Vec::new();
        let root = Path::new(SOURCE).join(folder);
        let mut todo = vec![root.clone()];
        while let Some(d) = todo.pop() {
            for e in std::fs::read_dir(&d).unwrap() {
                let p = e.unwrap().path();
                let name = p.file_name().unwrap().to_string_lossy().into_owned();
                if name.starts_with('.') || name.ends_with('~') || name.ends_with(".swp") {
                    continue;
                }
                if p.is_dir() {
                    todo.push(p);
                } else {
                    on_disk.push(
                        p.strip_prefix(&root)
                            .unwrap()
                            .to_string_lossy()
                            .into_owned(),
                    );
                }
            }
        }
        on_disk.sort();
        assert_eq!(listed, on_disk, "{folder}");
        for f in listed {
            let shipped =
                pi2grasp::scene::shipped::read(Path::new(&format!("pi2grasp:{folder}/{f}")))
                    .unwrap();
            assert_eq!(
                &*shipped,
                std::fs::read(root.join(f)).unwrap().as_slice(),
                "{f}"
            );
        }
    }
}
