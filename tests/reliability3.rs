//! Issue 24, "Reliability, round three": one test per class of finding (1–9). The refusals that must come
//! before any work run no simulation; the sessions are one update with K = E = 4; the policies are the
//! committed results' (`results/fig3/sessions/alpha_0_seed_1/`), so the checks see a real learned policy.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::pi2grasp as run;

const BIN: &str = env!("CARGO_BIN_EXE_pi2grasp");

/// A learned policy of the committed results (T = 3 s, the hand-made cylinder grasp).
fn policy() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("results/fig3/sessions/alpha_0_seed_1/policy_final.json")
}

fn policy_json() -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(policy()).unwrap()).unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs the binary, killing it after `limit`: returns the exit code (None when it had to be killed).
fn run_with_timeout(args: &[&str], limit: Duration) -> (Option<i32>, String) {
    let mut child = Command::new(BIN)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let out = child.wait_with_output().unwrap();
            let text = String::from_utf8_lossy(&out.stderr).into_owned()
                + &String::from_utf8_lossy(&out.stdout);
            return (status.code(), text);
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return (None, String::new());
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// A session configuration of one update with K = E = 4 and `extra` appended.
fn small_config(dir: &Path, extra: &str) -> PathBuf {
    let path = dir.join("config.toml");
    std::fs::write(
        &path,
        format!("updates = 1\nrollouts = 4\neval_positions = 4\n{extra}"),
    )
    .unwrap();
    path
}

const HUGE_MIXTURE: &str = "[uncertainty]\nkind = \"mixture\"\n\
    [[uncertainty.components]]\nweight = 1.7e308\nmean_cm = [-5.0, 0.0]\nalpha_deg = 0.0\nsigma_major_cm = 1.0\nsigma_minor_cm = 1.0\n\
    [[uncertainty.components]]\nweight = 1e308\nmean_cm = [40.0, 0.0]\nalpha_deg = 0.0\nsigma_major_cm = 1.0\nsigma_minor_cm = 1.0\n";

/// Class 1: weights near the largest float are normalised without overflowing their sum, so the weighted
/// mean check sees the real mean (−5 · 1.7 + 40 · 1, over 2.7: +11.7 cm) and refuses the mixture; equal huge
/// weights give equal probabilities.
#[test]
fn mixture_weights_near_the_largest_float_do_not_overflow() {
    use pi2grasp::grasp::uncertainty::{GaussianMixture, MixtureComponent, RotatedGaussian};
    let tmp = tempfile::tempdir().unwrap();
    let config = small_config(tmp.path(), HUGE_MIXTURE);
    let out = tmp.path().join("out");
    let (code, text) = run(&["learn", "--config", s(&config), "--out", s(&out)]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("weighted mean of (11.667, 0.000) cm"),
        "{text}"
    );
    assert!(!out.exists(), "nothing may be written");
    let (code, text) = run(&[
        "eval",
        "--policy",
        s(&policy()),
        "--uncertainty",
        s(&config),
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("weighted mean"), "{text}");

    let spread = RotatedGaussian::new(0.01, 0.01, 0.0).unwrap();
    let part = |weight: f64, x: f64| MixtureComponent {
        weight,
        mean: [x, 0.0],
        spread,
    };
    let m = GaussianMixture::new(vec![part(1e308, -0.05), part(1e308, 0.05)]).unwrap();
    assert_eq!(m.weights(), vec![0.5, 0.5]);
    assert!(m.mean()[0].abs() < 1e-12, "{:?}", m.mean());
    let m = GaussianMixture::new(vec![part(f64::MAX, -0.05), part(f64::MAX / 4.0, 0.2)]).unwrap();
    assert_eq!(m.weights(), vec![0.8, 0.2]);
    // Subnormal weights too.
    let m = GaussianMixture::new(vec![part(5e-324, -0.05), part(1.5e-323, 0.05)]).unwrap();
    assert_eq!(m.weights(), vec![0.25, 0.75]);
    // Ordinary weights normalise to exactly the plain quotient (committed sessions stay as they were).
    let m = GaussianMixture::new(vec![part(0.3, 0.0), part(0.7, 0.0), part(0.1, 0.0)]).unwrap();
    let total = 0.3 + 0.7 + 0.1;
    assert_eq!(m.weights(), vec![0.3 / total, 0.7 / total, 0.1 / total]);
}

/// Class 2 (render's part): the picture size is refused before anything else is done: here before the
/// (missing) scene file is even looked at, so before any roll-out is simulated or drawn.
#[test]
fn render_refuses_a_too_large_picture_before_any_work() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let missing = tmp.path().join("no_such_scene.xml");
    for (w, h, frames, trials) in [("4096", "16", "5", "1"), ("4096", "4096", "12", "20")] {
        let (code, text) = run(&[
            "render",
            "--policy",
            s(&policy()),
            "--model",
            s(&missing),
            "--width",
            w,
            "--height",
            h,
            "--frames",
            frames,
            "--trials",
            trials,
            "--out",
            s(&out),
        ]);
        assert_eq!(code, 1, "{text}");
        assert!(
            text.contains("too large a picture") && text.contains("--frames"),
            "the size must be refused first: {text}"
        );
        assert!(!out.exists(), "no folder may be left");
    }
}

/// Class 3: `export` reads its policy with the 16 MiB limit, refuses FIFOs (as `eval` does) before
/// reading, locks its folder, refuses foreign files and old exports without `--force`, and leaves no
/// folder after a failure.
#[test]
fn export_follows_the_folder_rules_and_input_limits() {
    let tmp = tempfile::tempdir().unwrap();
    let p = policy();
    let fast = ["--rate", "10", "--time-scale", "10"];
    let export = |out: &Path, extra: &[&str]| {
        let mut args = vec!["export", "--policy", s(&p), "--out", s(out)];
        args.extend_from_slice(&fast);
        args.extend_from_slice(extra);
        run(&args)
    };
    // A FIFO: refused at once (it used to wait forever for a writer), by export and by eval.
    let fifo = tmp.path().join("policy.fifo");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    for cmd in ["export", "eval"] {
        let out = tmp.path().join(format!("fifo_{cmd}"));
        let (code, text) = run_with_timeout(
            &[cmd, "--policy", s(&fifo), "--out", s(&out)],
            Duration::from_secs(20),
        );
        assert_eq!(
            code,
            Some(1),
            "{cmd} must refuse the FIFO, not wait on it: {text}"
        );
        assert!(text.contains("FIFO"), "{text}");
        assert!(!out.exists());
    }
    // A valid policy padded beyond 16 MiB: refused by size, not read.
    let big = tmp.path().join("big.json");
    let mut text = std::fs::read_to_string(&p).unwrap();
    text.push_str(&" ".repeat(17 << 20));
    std::fs::write(&big, text).unwrap();
    let out = tmp.path().join("big");
    let (code, text) = run(&["export", "--policy", s(&big), "--out", s(&out)]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("16 MiB limit"), "{text}");
    assert!(!out.exists(), "a failed export leaves no folder");

    // A folder holding someone else's files is refused without --force, and nothing is written there.
    let foreign = tmp.path().join("foreign");
    std::fs::create_dir(&foreign).unwrap();
    std::fs::write(foreign.join("config.resolved.toml"), "x").unwrap();
    let (code, text) = export(&foreign, &[]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("not export's") && text.contains("--force"),
        "{text}"
    );
    assert!(!foreign.join("wam_joints.csv").exists());
    // A first export, then a second one: refused without --force, replaced with it.
    let out = tmp.path().join("a").join("b");
    let (code, text) = export(&out, &[]);
    assert_eq!(code, 0, "{text}");
    let first = std::fs::read(out.join("bhand.csv")).unwrap();
    let (code, text) = export(&out, &[]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("exists") && text.contains("--force"),
        "{text}"
    );
    let (code, text) = export(&out, &["--force"]);
    assert_eq!(code, 0, "{text}");
    assert_eq!(std::fs::read(out.join("bhand.csv")).unwrap(), first);
    // A folder another run holds is refused at once.
    let lock = pi2grasp::report::lock::OutputLock::acquire(&out, 0).unwrap();
    let (code, text) = export(&out, &["--force"]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("in use by another pi2grasp run"), "{text}");
    drop(lock);
    // A refused export into a new folder leaves no folder behind.
    let out = tmp.path().join("refused").join("deeper");
    let (code, text) = run(&[
        "export",
        "--policy",
        s(&p),
        "--rate",
        "10",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("refused:"), "{text}");
    assert!(
        !tmp.path().join("refused").exists(),
        "the folders it created are removed"
    );
}

/// Class 3, full disk: the two files are a set; when the second cannot be written, the first is not left
/// (a small tmpfs in a private mount namespace: `unshare --mount`, or as a mapped root user).
#[test]
fn an_export_on_a_full_disk_leaves_neither_file() {
    let tmp = tempfile::tempdir().unwrap();
    let mnt = tmp.path().join("small");
    std::fs::create_dir(&mnt).unwrap();
    // 40 KiB: wam_joints.csv (33 kB at 10 Hz, ×10) fits, bhand.csv (20 kB) then does not.
    let script = r#"mnt="$1"; shift
mount -t tmpfs -o size=40k pi2grasp-full "$mnt" || exit 97
mkdir "$mnt/out"
"$@" --out "$mnt/out"; echo "rc=$?"
echo "files:$(ls -A "$mnt/out" | tr '\n' ' ')""#;
    let mut output = None;
    for opts in [
        vec!["--mount"],
        vec!["--user", "--map-root-user", "--mount"],
    ] {
        let o = Command::new("unshare")
            .args(&opts)
            .args([
                "sh",
                "-c",
                script,
                "sh",
                s(&mnt),
                BIN,
                "export",
                "--policy",
                s(&policy()),
            ])
            .args(["--rate", "10", "--time-scale", "10"])
            .stdin(Stdio::null())
            .output()
            .unwrap();
        if o.status.code() != Some(97) && o.status.success() {
            output = Some(o);
            break;
        }
    }
    let o =
        output.expect("this test needs a mount namespace (unshare --mount) to mount a small tmpfs");
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(
        stdout.contains("rc=1"),
        "the export must fail on the full disk: {stdout}{stderr}"
    );
    assert!(
        stderr.contains("bhand.csv"),
        "the error names the file: {stderr}"
    );
    let files = stdout
        .lines()
        .find_map(|l| l.strip_prefix("files:"))
        .unwrap_or_default();
    assert_eq!(
        files.trim(),
        "",
        "neither file (nor a temporary) may be left: {files}"
    );
}

/// Class 4: the hand's columns stay within the BarrettHand's range and speed (a hand goal of 3 rad is
/// beyond its 2.4435 rad), the time-scale bound is the policy's real one, and a suggested time scale
/// passes.
#[test]
fn export_checks_the_hand_and_suggests_a_time_scale_that_passes() {
    let tmp = tempfile::tempdir().unwrap();
    let mut json = policy_json();
    for d in 7..10 {
        json["dmp"]["goal"][d] = 3.0.into();
    }
    let far = tmp.path().join("far_hand.json");
    std::fs::write(&far, serde_json::to_string(&json).unwrap()).unwrap();
    let out = tmp.path().join("hand");
    let (code, text) = run(&[
        "export",
        "--policy",
        s(&far),
        "--rate",
        "10",
        "--time-scale",
        "10",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 0, "{text}");
    let mut r = csv::Reader::from_path(out.join("bhand.csv")).unwrap();
    let rows: Vec<Vec<f64>> = r
        .records()
        .map(|rec| rec.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    let high = [std::f64::consts::PI, 2.4435, 2.4435, 2.4435];
    let speed = [std::f64::consts::PI / 0.5, 2.4435, 2.4435, 2.4435];
    for row in &rows {
        for j in 0..4 {
            assert!(
                (0.0..=high[j]).contains(&row[j + 1]),
                "t = {}: {row:?}",
                row[0]
            );
        }
    }
    for w in rows.windows(2) {
        for j in 0..4 {
            let v = (w[1][j + 1] - w[0][j + 1]) / (w[1][0] - w[0][0]);
            assert!(
                v.abs() <= speed[j] * (1.0 + 1e-6),
                "t = {}: {v} rad/s",
                w[0][0]
            );
        }
    }
    assert!(
        rows.iter().any(|r| (r[2] - 2.4435).abs() < 1e-6),
        "the flexion is clamped at the range's end"
    );
    assert!(text.contains("clamped"), "{text}");

    // T = 3 s may be slowed to 60 s: at most 20 (and the lift's 0.4 s to 10 s: 25).
    let out = tmp.path().join("slow");
    let (code, text) = run(&[
        "export",
        "--policy",
        s(&policy()),
        "--time-scale",
        "20.5",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("[1, 20]"), "{text}");
    assert!(!out.exists());

    // At its own timing the policy is too fast; the suggested factor (rounded up) passes.
    let (code, text) = run(&[
        "export",
        "--policy",
        s(&policy()),
        "--rate",
        "100",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 1, "{text}");
    let suggested = text
        .split("--time-scale ")
        .skip(1)
        .find_map(|rest| rest.split_whitespace().next()?.parse::<f64>().ok())
        .unwrap_or_else(|| panic!("no suggestion: {text}"));
    let scale = format!("{suggested}");
    let (code, text) = run(&[
        "export",
        "--policy",
        s(&policy()),
        "--rate",
        "100",
        "--time-scale",
        &scale,
        "--out",
        s(&out),
    ]);
    assert_eq!(
        code, 0,
        "the suggested --time-scale {scale} must pass: {text}"
    );
}

/// Class 5: a policy file is range-checked when it is loaded, each error naming the field.
#[test]
fn policy_files_are_range_checked_on_load() {
    let tmp = tempfile::tempdir().unwrap();
    type Edit = fn(&mut serde_json::Value);
    let cases: [(&str, Edit); 7] = [
        ("orientation_reference.reference", |j| {
            j["orientation_reference"]["reference"] = serde_json::json!([0.0, 0.0, 0.0, 0.0])
        }),
        ("grasp.palm_in_object.quaternion", |j| {
            j["grasp"]["palm_in_object"]["quaternion"] = serde_json::json!([0.0, 0.0, 0.0, 0.0])
        }),
        ("dmp.tau", |j| j["dmp"]["tau"] = 1e300.into()),
        ("dmp.tau", |j| j["dmp"]["tau"] = 3.5.into()),
        ("grasp.grasp[1]", |j| j["grasp"]["grasp"][1] = "NaN".into()),
        ("grasp.object_in_palm[2]", |j| {
            j["grasp"]["object_in_palm"][2] = 1e300.into()
        }),
        ("dmp.goal[7]", |j| j["dmp"]["goal"][7] = 1000.0.into()),
    ];
    for (i, (field, edit)) in cases.iter().enumerate() {
        let mut json = policy_json();
        edit(&mut json);
        let path = tmp.path().join(format!("p{i}.json"));
        std::fs::write(&path, serde_json::to_string_pretty(&json).unwrap()).unwrap();
        let out = tmp.path().join(format!("out{i}"));
        let (code, text) = run(&[
            "eval",
            "--policy",
            s(&path),
            "--trials",
            "1",
            "--out",
            s(&out),
        ]);
        assert_eq!(code, 1, "{field}: {text}");
        assert!(text.contains(&format!("{field} = ")), "{field}: {text}");
        assert!(!out.exists());
    }
}

/// Class 6: a changed mixture component's setting is named by its nested key when `--resume` refuses the checkpoint.
#[test]
fn resume_names_a_changed_nested_setting() {
    let tmp = tempfile::tempdir().unwrap();
    let config = small_config(
        tmp.path(),
        "[uncertainty]\nkind = \"mixture\"\n\
         [[uncertainty.components]]\nweight = 1.0\nmean_cm = [-2.0, 0.0]\nalpha_deg = 0.0\nsigma_major_cm = 1.0\nsigma_minor_cm = 0.5\n\
         [[uncertainty.components]]\nweight = 1.0\nmean_cm = [2.0, 0.0]\nalpha_deg = 0.0\nsigma_major_cm = 1.0\nsigma_minor_cm = 0.5\n",
    );
    let out = tmp.path().join("session");
    let (code, text) = run(&[
        "learn",
        "--config",
        s(&config),
        "--threads",
        "2",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 0, "{text}");
    let resolved = out.join("config.resolved.toml");
    let t = std::fs::read_to_string(&resolved).unwrap();
    let edited = t.replacen("sigma_major_cm = 1.0", "sigma_major_cm = 1.5", 1);
    assert_ne!(t, edited);
    std::fs::write(&resolved, edited).unwrap();
    let (code, text) = run(&["learn", "--resume", s(&out)]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains(
            "uncertainty.components[0].sigma_major_cm = 1.0 in the checkpoint, 1.5 in the folder"
        ),
        "{text}"
    );
}

/// Class 7: options that would be ignored are refused, the start-up line shows an `[uncertainty]`
/// session's real distribution, and K is recorded once (`rollouts`).
#[test]
fn options_that_would_be_ignored_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let pose = "[uncertainty]\nkind = \"pose\"\nalpha_deg = 90.0\nsigma_major_cm = 3.0\nsigma_minor_cm = 1.0\nyaw_sigma_deg = 5.0\n";
    let config = small_config(tmp.path(), pose);
    let out = tmp.path().join("ignored");
    for opt in ["--alpha-deg", "--sigma-major-cm"] {
        let (code, text) = run(&["learn", "--config", s(&config), opt, "7", "--out", s(&out)]);
        assert_eq!(code, 1, "{opt}: {text}");
        assert!(
            text.contains(opt) && text.contains("[uncertainty]") && text.contains("\"pose\""),
            "{text}"
        );
        assert!(!out.exists());
    }
    // Beside a table of kind "gaussian", the paper's Gaussian itself, the options are used: a bad value is
    // refused by its range, not as ignored.
    let gaussian_dir = tmp.path().join("gaussian");
    std::fs::create_dir(&gaussian_dir).unwrap();
    let gaussian = small_config(
        &gaussian_dir,
        "[uncertainty]\nkind = \"gaussian\"\nalpha_deg = 90.0\nsigma_major_cm = 3.0\nsigma_minor_cm = 1.0\n",
    );
    let (code, text) = run(&[
        "learn",
        "--config",
        s(&gaussian),
        "--sigma-major-cm",
        "99",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("sigma-major-cm = 99") && !text.contains("would not be used"),
        "{text}"
    );
    assert!(!out.exists());
    // optimizer.n_rollouts is not K: a value other than `rollouts` (here one CMA-ES would refuse) is an error.
    let cma = tmp.path().join("cma");
    std::fs::create_dir(&cma).unwrap();
    let config_cma = small_config(&cma, "[optimizer]\nrule = \"cmaes\"\nn_rollouts = 2\n");
    let (code, text) = run(&["learn", "--config", s(&config_cma), "--out", s(&out)]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("optimizer.n_rollouts = 2") && text.contains("rollouts"),
        "{text}"
    );
    assert!(!out.exists());
    // render's distribution options without --trials.
    let (code, text) = run(&[
        "render",
        "--policy",
        s(&policy()),
        "--alpha-deg",
        "1e9",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("--alpha-deg") && text.contains("--trials"),
        "{text}"
    );
    assert!(!out.exists());
    // An [uncertainty] session shows its own distribution and records K once.
    let (code, text) = run(&[
        "learn",
        "--config",
        s(&config),
        "--threads",
        "2",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 0, "{text}");
    let first = text
        .lines()
        .find(|l| l.starts_with("pi2grasp learn:"))
        .unwrap_or_default();
    assert!(
        first.contains("uncertainty pose: alpha 90 deg, sigma 3 x 1 cm, yaw sigma 5 deg")
            && !first.contains("alpha 45"),
        "{first}"
    );
    let resolved = std::fs::read_to_string(out.join("config.resolved.toml")).unwrap();
    assert!(!resolved.contains("n_rollouts"), "{resolved}");
    assert!(resolved.contains("rollouts = 4"), "{resolved}");
}

/// Class 8: `--emit-jobs` refuses an existing file without `--force`, a missing folder and a line break in
/// `--out`, each before any session's configuration is written.
#[test]
fn emit_jobs_checks_its_file_and_paths_first() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("results");
    let jobs = tmp.path().join("jobs.txt");
    std::fs::write(&jobs, "keep me\n").unwrap();
    let emit = |file: &Path, out: &Path, extra: &[&str]| {
        let mut args = vec![
            "reproduce",
            "fig3",
            "--quick",
            "--emit-jobs",
            s(file),
            "--out",
            s(out),
        ];
        args.extend_from_slice(extra);
        run(&args)
    };
    let (code, text) = emit(&jobs, &out, &[]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("exists") && text.contains("--force"),
        "{text}"
    );
    assert_eq!(std::fs::read_to_string(&jobs).unwrap(), "keep me\n");
    assert!(!out.exists(), "no session configuration may be written");
    let missing = tmp.path().join("no_such_folder").join("jobs.txt");
    let (code, text) = emit(&missing, &out, &[]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("does not exist"), "{text}");
    assert!(!out.exists(), "no session configuration may be written");
    let broken = tmp.path().join("a\nb");
    let fresh = tmp.path().join("fresh.txt");
    let (code, text) = emit(&fresh, &broken, &[]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("line break"), "{text}");
    assert!(!fresh.exists() && !broken.exists());
    // With --force the file is replaced: one line per session.
    let (code, text) = emit(&jobs, &out, &["--force"]);
    assert_eq!(code, 0, "{text}");
    let lines = std::fs::read_to_string(&jobs).unwrap();
    assert!(
        lines.lines().count() >= 1 && lines.lines().all(|l| l.contains(" learn --config ")),
        "{lines}"
    );
}

/// Class 9: a picture is synced before it is renamed into place, as every other file is (traced with
/// strace: `fsync` of the temporary file, then the `rename`).
#[test]
fn pictures_are_synced_before_they_are_renamed() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("film");
    let log = tmp.path().join("trace.log");
    let o = Command::new("strace")
        .args([
            "-f",
            "-y",
            "-e",
            "trace=fsync,fdatasync,rename,renameat,renameat2",
            "-o",
            s(&log),
        ])
        .args([
            BIN,
            "render",
            "--policy",
            s(&policy()),
            "--frames",
            "1",
            "--width",
            "64",
            "--height",
            "48",
        ])
        .args(["--out", s(&out)])
        .stdin(Stdio::null())
        .output()
        .expect("this test needs strace (scripts/setup.sh installs it)");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let trace = std::fs::read_to_string(&log).unwrap();
    let at = |needle: &dyn Fn(&str) -> bool| trace.lines().position(needle);
    let synced = at(&|l: &str| l.contains("sync(") && l.contains(".filmstrip.png.tmp.png"))
        .unwrap_or_else(|| panic!("the picture's temporary file is never synced:\n{trace}"));
    let renamed = at(&|l: &str| l.contains("rename") && l.contains(".filmstrip.png.tmp.png"))
        .unwrap_or_else(|| panic!("no rename of the picture:\n{trace}"));
    assert!(synced < renamed, "synced after the rename:\n{trace}");
}

#[test]
fn a_paper_default_sessions_config_works_as_an_uncertainty_file() {
    // Class 10: "a session's config.resolved.toml works as it is", also without an [uncertainty] table.
    let tmp = tempfile::tempdir().unwrap();
    let config = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("results/fig3/sessions/alpha_0_seed_1/config.resolved.toml");
    let out = tmp.path().join("e");
    let (code, text) = run(&[
        "eval",
        "--policy",
        s(&policy()),
        "--uncertainty",
        s(&config),
        "--trials",
        "2",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 0, "{text}");
    assert!(out.join("eval.csv").is_file());
    let bad = tmp.path().join("bad.toml");
    std::fs::write(&bad, "updates = 3\n").unwrap();
    let (code, text) = run(&[
        "eval",
        "--policy",
        s(&policy()),
        "--uncertainty",
        s(&bad),
        "--trials",
        "2",
        "--out",
        s(&out),
        "--force",
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("no [uncertainty] table"), "{text}");
}
