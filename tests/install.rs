//! The installable binary: a copy of it in an empty folder, with the source tree out of reach, runs
//! `learn`, `plan` and `reproduce all --quick` from the models and experiment files embedded in it.
//!
//! "Out of reach" is made literal where the machine allows it: the copied binary runs in a private mount
//! namespace (`unshare --mount`, or as a mapped root user where only user namespaces are allowed) in which
//! an empty tmpfs is mounted over the source tree (`CARGO_MANIFEST_DIR`, the path compiled into the
//! binary), so a read of any file there fails. Where no namespace can be made the test still runs the copy
//! from an empty folder, and says on stderr that the source tree was not hidden.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_pi2grasp");
const SOURCE: &str = env!("CARGO_MANIFEST_DIR");

/// How the copied binary is started.
enum Launcher {
    /// `unshare` with these options; the source tree is covered by an empty tmpfs.
    Hidden(Vec<&'static str>),
    /// Directly (no mount namespace available).
    Plain,
}

/// The script run inside the namespace: cover the source tree, check that it is empty, go to the work
/// folder, run the binary.
const HIDE: &str = r#"src="$1"; work="$2"; shift 2
mount -t tmpfs pi2grasp-hidden "$src" || exit 97
[ -z "$(ls -A "$src")" ] || { echo "source tree still visible" >&2; exit 98; }
cd "$work" && exec "$@""#;

fn launcher() -> Launcher {
    for opts in [
        vec!["--mount"],
        vec!["--user", "--map-root-user", "--mount"],
    ] {
        let ok = Command::new("unshare")
            .args(&opts)
            .args(["sh", "-c", "mount -t tmpfs pi2grasp-probe /mnt"])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .map(|s| s.success())
            .unwrap_or(false);
        if ok {
            return Launcher::Hidden(opts);
        }
    }
    eprintln!(
        "install test: no mount namespace available (unshare --mount failed): the source tree {SOURCE} \
         is NOT hidden; the copy still runs from an empty folder"
    );
    Launcher::Plain
}

struct Installed {
    launcher: Launcher,
    bin: PathBuf,
    work: PathBuf,
}

impl Installed {
    fn run(&self, args: &[&str]) -> Output {
        let mut cmd = match &self.launcher {
            Launcher::Hidden(opts) => {
                let mut c = Command::new("unshare");
                c.args(opts).args(["sh", "-c", HIDE, "sh", SOURCE]);
                c.arg(&self.work).arg(&self.bin);
                c
            }
            Launcher::Plain => {
                let mut c = Command::new(&self.bin);
                c.current_dir(&self.work);
                c
            }
        };
        let out = cmd
            .args(args)
            .env_remove("CARGO_MANIFEST_DIR")
            .stdin(Stdio::null())
            .output()
            .expect("the copied binary starts");
        assert!(
            out.status.success(),
            "pi2grasp {args:?} from the copy failed ({:?}):\n{}\n{}",
            out.status.code(),
            String::from_utf8_lossy(&out.stderr),
            String::from_utf8_lossy(&out.stdout)
        );
        out
    }
}

fn install(tmp: &Path) -> Installed {
    let source = Path::new(SOURCE);
    assert!(
        !tmp.starts_with(source),
        "the temporary folder {} lies inside the source tree; set TMPDIR elsewhere",
        tmp.display()
    );
    let bin_dir = tmp.join("bin");
    let work = tmp.join("work");
    std::fs::create_dir_all(&bin_dir).unwrap();
    std::fs::create_dir_all(&work).unwrap();
    let bin = bin_dir.join("pi2grasp");
    std::fs::copy(BIN, &bin).unwrap();
    Installed {
        launcher: launcher(),
        bin,
        work,
    }
}

#[test]
fn the_copied_binary_runs_without_the_source_tree() {
    let tmp = tempfile::tempdir().unwrap();
    let inst = install(tmp.path());
    if let Launcher::Hidden(_) = inst.launcher {
        // The namespace really hides the tree: a file every checkout has is unreadable inside it.
        let probe = Command::new("unshare")
            .args(match &inst.launcher {
                Launcher::Hidden(o) => o.clone(),
                Launcher::Plain => unreachable!(),
            })
            .args(["sh", "-c", HIDE, "sh", SOURCE])
            .arg(&inst.work)
            .args(["cat", &format!("{SOURCE}/models/scene_cylinder.xml")])
            .stdin(Stdio::null())
            .output()
            .unwrap();
        assert!(
            !probe.status.success(),
            "the source tree was readable inside the namespace"
        );
    }

    inst.run(&[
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
    ]);
    let w = &inst.work;
    let curve = std::fs::read_to_string(w.join("learn/learning_curve.csv")).unwrap();
    assert_eq!(curve.lines().count(), 3, "{curve}");
    let resolved = std::fs::read_to_string(w.join("learn/config.resolved.toml")).unwrap();
    assert!(
        resolved.contains("model = \"pi2grasp:models/scene_cylinder.xml\""),
        "{resolved}"
    );
    assert!(!resolved.contains(SOURCE), "{resolved}");

    inst.run(&["plan", "--object", "cylinder", "--out", "plan"]);
    let grasps = std::fs::read_to_string(w.join("plan/grasps.csv")).unwrap();
    assert!(grasps.lines().count() >= 2, "{grasps}");
    assert!(w.join("plan/grasps.png").is_file());

    inst.run(&["reproduce", "all", "--quick", "--threads", "2"]);
    for name in pi2grasp::experiments::NAMES {
        let summary = w.join("results").join(name).join("summary.md");
        assert!(summary.is_file(), "{} is missing", summary.display());
    }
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
