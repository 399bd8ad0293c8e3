//! Helpers shared by the test modules: running the binary, running an installed copy of it with the source
//! tree out of reach, and the one shared `reproduce all --quick` run that the end-to-end tests read.

use std::fs::File;
use std::os::fd::AsRawFd;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;

/// The binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_pi2grasp");
/// The source tree (the path compiled into the binary).
pub const SOURCE: &str = env!("CARGO_MANIFEST_DIR");

/// Runs the `pi2grasp` binary with `args` (no standard input); returns its exit code and stderr + stdout.
pub fn pi2grasp(args: &[&str]) -> (i32, String) {
    let out = Command::new(BIN)
        .args(args)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stderr).into_owned() + &String::from_utf8_lossy(&out.stdout);
    (out.status.code().unwrap_or(-1), text)
}

/// How an installed copy of the binary is started.
pub enum Launcher {
    /// `unshare` with these options; the source tree is covered by an empty tmpfs.
    Hidden(Vec<&'static str>),
    /// Directly (no mount namespace available).
    Plain,
}

/// The script run inside the namespace: cover the source tree, check that it is empty, go to the work
/// folder, run the binary.
pub const HIDE: &str = r#"src="$1"; work="$2"; shift 2
mount -t tmpfs pi2grasp-hidden "$src" || exit 97
[ -z "$(ls -A "$src")" ] || { echo "source tree still visible" >&2; exit 98; }
cd "$work" && exec "$@""#;

/// The first way of making a private mount namespace that works here (`unshare --mount`, or as a mapped
/// root user where only user namespaces are allowed), else [`Launcher::Plain`], said on stderr.
pub fn launcher() -> Launcher {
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

/// A copy of the binary outside the source tree, as `cargo install` leaves one.
pub struct Installed {
    /// How it is started.
    pub launcher: Launcher,
    /// The copy.
    pub bin: PathBuf,
}

impl Installed {
    /// Copies the binary to `tmp/bin/pi2grasp`; `tmp` must lie outside the source tree.
    pub fn new(tmp: &Path) -> Installed {
        assert!(
            !tmp.starts_with(SOURCE),
            "the temporary folder {} lies inside the source tree; set TMPDIR elsewhere",
            tmp.display()
        );
        let bin_dir = tmp.join("bin");
        std::fs::create_dir_all(&bin_dir).unwrap();
        let bin = bin_dir.join("pi2grasp");
        std::fs::copy(BIN, &bin).unwrap();
        Installed {
            launcher: launcher(),
            bin,
        }
    }

    /// Runs `program args` in the folder `work` as the copy runs: in the namespace that hides the source
    /// tree, if there is one.
    pub fn command(&self, work: &Path, program: &Path) -> Command {
        match &self.launcher {
            Launcher::Hidden(opts) => {
                let mut c = Command::new("unshare");
                c.args(opts).args(["sh", "-c", HIDE, "sh", SOURCE]);
                c.arg(work).arg(program);
                c
            }
            Launcher::Plain => {
                let mut c = Command::new(program);
                c.current_dir(work);
                c
            }
        }
    }

    /// Runs the copy with `args` in `work`; panics unless it succeeds.
    pub fn run(&self, work: &Path, args: &[&str]) -> Output {
        let out = self
            .command(work, &self.bin)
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

/// One `reproduce all --quick --threads 2` (default `--out results`), run once per test run by the
/// installed copy from an empty folder with the source tree hidden, and read by `install`, `jobs` and
/// `reproduce`. Tests only read it; a test that changes files works on a copy ([`copy_tree`]).
pub struct QuickReproduce {
    /// The installed copy that ran it.
    pub installed: Installed,
    /// The folder it ran in (relative paths in its files, such as a plan's `grasp = "results/…"`, start here).
    pub work: PathBuf,
    /// `work/results`: one folder per experiment.
    pub results: PathBuf,
    /// Held (shared) for the life of the process, so that no other test run removes the folder meanwhile.
    _lock: File,
}

static QUICK: OnceLock<Result<QuickReproduce, String>> = OnceLock::new();

/// The shared `reproduce all --quick` run, made by the first test that asks for it.
///
/// Within one process (`cargo test`) a `OnceLock` shares it; across processes (nextest runs each test in
/// its own) a folder under the temporary directory named after the binary's path and the test run
/// (`NEXTEST_RUN_ID`, else the process id) and an `flock` on its `.lock` share it: the first process makes
/// it under an exclusive lock, the others wait for a shared one. A failed run is recorded in `failed.txt`
/// and reported by every test that needs it. Folders of earlier runs of the same binary path that no
/// process holds are removed when a new one is made; a `cargo test` process removes its own at exit.
pub fn reproduce_all_quick() -> &'static QuickReproduce {
    match QUICK.get_or_init(make_quick) {
        Ok(q) => q,
        Err(e) => panic!("the shared `reproduce all --quick` failed: {e}"),
    }
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    })
}

/// FNV-1a 64 of `bytes`, hex: the checkpoint's checksum and digests (`session::config::fnv1a`), written
/// again here.
pub fn fnv1a_hex(bytes: &[u8]) -> String {
    format!("{:016x}", fnv1a(bytes))
}

/// Rewrites the payload of `dir`'s checkpoint with `edit` and recomputes its checksum (a careful hand edit,
/// or what another version would have written).
pub fn edit_checkpoint(dir: &Path, edit: impl Fn(&mut serde_json::Value)) {
    let path = dir.join("checkpoint.json");
    let mut ck: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let mut payload: serde_json::Value =
        serde_json::from_str(ck["payload"].as_str().unwrap()).unwrap();
    edit(&mut payload);
    let text = serde_json::to_string(&payload).unwrap();
    ck["checksum"] = serde_json::Value::String(fnv1a_hex(text.as_bytes()));
    ck["payload"] = serde_json::Value::String(text);
    std::fs::write(&path, serde_json::to_string(&ck).unwrap()).unwrap();
}

/// Runs the session of `c` in `dir` (a new one, or with `resume` its continuation) on `threads` worker
/// threads, checkpointed after every update.
pub fn run_session_in_pool(
    c: &pi2grasp::session::LearnConfig,
    dir: &Path,
    resume: bool,
    threads: usize,
) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let c = c.clone().check().unwrap();
    pool.install(|| {
        pi2grasp::session::run_session(
            &c,
            dir,
            resume,
            std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false)),
            pi2grasp::session::CheckpointEvery::UPDATE,
            None,
            |_| {},
        )
    })
    .unwrap();
}

fn flock(file: &File, op: libc::c_int) -> bool {
    // SAFETY: flock on a file descriptor this process owns.
    unsafe { libc::flock(file.as_raw_fd(), op) == 0 }
}

extern "C" fn remove_quick_at_exit() {
    if let Some(Ok(q)) = QUICK.get() {
        if let Some(dir) = q.work.parent() {
            let _ = std::fs::remove_dir_all(dir);
        }
    }
}

fn make_quick() -> Result<QuickReproduce, String> {
    let base = std::env::temp_dir();
    let prefix = format!("pi2grasp-quick-{:016x}-", fnv1a(BIN.as_bytes()));
    let run =
        std::env::var("NEXTEST_RUN_ID").unwrap_or_else(|_| format!("pid{}", std::process::id()));
    let dir = base.join(format!("{prefix}{run}"));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let lock = File::options()
        .create(true)
        .truncate(false)
        .write(true)
        .open(dir.join(".lock"))
        .map_err(|e| format!("{}/.lock: {e}", dir.display()))?;
    let work = dir.join("work");
    let done = dir.join("done");
    let failed = dir.join("failed.txt");
    let nextest = std::env::var_os("NEXTEST_RUN_ID").is_some();
    let creator = flock(&lock, libc::LOCK_EX | libc::LOCK_NB);
    if creator && !nextest {
        // Named after this process: anything in it is left by an earlier process of the same id.
        for stale in [&done, &failed, &work, &dir.join("bin")] {
            let _ = std::fs::remove_dir_all(stale).or_else(|_| std::fs::remove_file(stale));
        }
    }
    if creator && !done.exists() && !failed.exists() {
        remove_stale(&base, &prefix, &dir);
        let outcome = std::panic::catch_unwind(|| {
            let installed = Installed::new(&dir);
            std::fs::create_dir_all(&work).unwrap();
            installed.run(&work, &["reproduce", "all", "--quick", "--threads", "2"]);
            installed
        });
        match outcome {
            Ok(_) => std::fs::write(&done, "").map_err(|e| e.to_string())?,
            Err(p) => {
                let msg = p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "panicked".into());
                let _ = std::fs::write(&failed, &msg);
            }
        }
    }
    // Downgrade (creator) or wait for the creator to finish (the others).
    if !flock(&lock, libc::LOCK_SH) {
        return Err(format!("flock {}/.lock failed", dir.display()));
    }
    if let Ok(msg) = std::fs::read_to_string(&failed) {
        return Err(msg);
    }
    if !done.exists() {
        return Err(format!("{} holds no finished run", dir.display()));
    }
    if !nextest {
        // SAFETY: registers a plain function without arguments.
        unsafe { libc::atexit(remove_quick_at_exit) };
    }
    Ok(QuickReproduce {
        installed: Installed {
            launcher: launcher(),
            bin: dir.join("bin/pi2grasp"),
        },
        results: work.join("results"),
        work,
        _lock: lock,
    })
}

/// Removes the folders `base/prefix*` other than `keep` that no process holds a lock on.
fn remove_stale(base: &Path, prefix: &str, keep: &Path) {
    let Ok(entries) = std::fs::read_dir(base) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        let stale = p != keep
            && e.file_name().to_string_lossy().starts_with(prefix)
            && File::open(p.join(".lock"))
                .map(|f| flock(&f, libc::LOCK_EX | libc::LOCK_NB))
                .unwrap_or(true);
        if stale {
            let _ = std::fs::remove_dir_all(&p);
        }
    }
}

/// Copies the folder `from` (files and folders, recursively) to `to`, which must not exist.
pub fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_tree(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), &target).unwrap();
        }
    }
}
