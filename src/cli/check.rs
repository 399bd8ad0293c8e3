//! `pi2grasp check BASELINE CANDIDATE`: a statistical regression check of every success rate two result
//! folders share (`pi2grasp::check`). Prints a table, writes `check.json` (and a JUnit XML file with
//! `--junit`), and exits 1 when a cell dropped significantly; with `--expect gain` it exits 1 unless a
//! cell gained significantly, with `--expect any` on a significant change either way.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};

use pi2grasp::check::{check_folders, input_files, CheckOptions, Expect};
use pi2grasp::report::lock::OutputLock;
use pi2grasp::report::{json, write_set_atomic_unique};

/// What the check expects of the candidate (`--expect`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ExpectArg {
    /// A regression test: fail (exit 1) on a significant drop in any cell (one-sided tests).
    Drop,
    /// Assert an improvement: pass only when at least one cell gained significantly, fail (exit 1)
    /// otherwise, also when nothing changed (one-sided tests of a gain).
    Gain,
    /// Fail (exit 1) on a significant change in any cell, a drop or a gain (two-sided tests).
    Any,
}

/// Options of `pi2grasp check`.
#[derive(Debug, Args)]
#[command(
    after_help = "Exit codes: 0 the check passed; 1 it failed (--expect drop: a significant drop; \
gain: no significant gain; any: a significant change), or a folder could not be read; 2 usage errors. \
`check EVAL_INITIAL EVAL_FINAL --expect gain` tells whether learning helped: both evals of one seed \
(the same positions, paired McNemar tests)."
)]
pub struct CheckArgs {
    /// The reference result folder (a learn session, an eval folder, or reproduce's output or one of its
    /// experiment folders).
    pub baseline: PathBuf,
    /// The folder to check against it (of the same kind).
    pub candidate: PathBuf,
    /// Practical margin: only a drop in success rate larger than this can alarm (it credits the candidate
    /// with ⌈margin·n⌉ successes before each test).
    #[arg(long, default_value_t = 0.0)]
    pub margin: f64,
    /// Family-wise false-alarm rate over all cells (Holm's correction).
    #[arg(long, default_value_t = 0.05)]
    pub alpha: f64,
    /// Which change the check tests for: `drop` (the default, a regression test), `gain` (passes only on a
    /// significant gain: did learning help?) or `any` (two-sided: fails on a significant change either
    /// way). The margin applies in the direction tested.
    #[arg(long, value_enum, default_value_t = ExpectArg::Drop)]
    pub expect: ExpectArg,
    /// Also write a JUnit XML report here (one test case per cell, a failure for a drop). An existing file
    /// is replaced only with --force.
    #[arg(long)]
    pub junit: Option<PathBuf>,
    /// Folder for check.json (default: the current folder; locked while check writes; its check.json is
    /// replaced).
    #[arg(long, conflicts_with = "json")]
    pub out: Option<PathBuf>,
    /// Write the JSON report to this file instead of DIR/check.json. An existing file is replaced only
    /// with --force.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Replace an existing --json or --junit file (never one the check reads).
    #[arg(long)]
    pub force: bool,
}

/// `path` with its folder resolved (symbolic links, `..`), and the file itself if it exists: what two
/// names of one file have in common.
pub(crate) fn real_path(path: &Path) -> PathBuf {
    if let Ok(p) = std::fs::canonicalize(path) {
        return p;
    }
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    match (std::fs::canonicalize(parent), path.file_name()) {
        (Ok(dir), Some(name)) => dir.join(name),
        _ => std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf()),
    }
}

/// The folder a report file goes into (`.` for a bare name).
fn folder_of(path: &Path) -> PathBuf {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// Refuses the reports' paths before anything is read: the same file twice, an existing file named by
/// --json or --junit without `--force`, a folder, and (even with `--force`) a file the check reads.
fn check_outputs(a: &CheckArgs, json_path: &Path) -> Result<()> {
    let mut named: Vec<(&str, &Path)> = Vec::new();
    if let Some(j) = &a.json {
        named.push(("--json", j));
    }
    if let Some(j) = &a.junit {
        named.push(("--junit", j));
    }
    if let Some(j) = &a.junit {
        if real_path(j) == real_path(json_path) {
            bail!(
                "--junit {} is also the JSON report's file ({}): give the two reports different files",
                j.display(),
                json_path.display()
            );
        }
    }
    let mut inputs: Vec<PathBuf> = Vec::new();
    for folder in [&a.baseline, &a.candidate] {
        // An unreadable folder is reported by the check itself, with its reason.
        if let Ok(files) = input_files(folder) {
            inputs.extend(files);
        }
    }
    let outputs = std::iter::once(("the JSON report", json_path))
        .chain(a.junit.as_deref().map(|j| ("--junit", j)));
    for (what, path) in outputs {
        let real = real_path(path);
        if let Some(input) = inputs.iter().find(|i| **i == real) {
            bail!(
                "refusing to write {what} to {}: it is a file the check reads ({}); choose another file",
                path.display(),
                input.display()
            );
        }
        if path.is_dir() {
            bail!("{what} {}: is a folder, not a file", path.display());
        }
    }
    for (flag, path) in named {
        if path.symlink_metadata().is_ok() && !a.force {
            bail!(
                "{flag} {}: the file exists; choose another file or pass --force to replace it",
                path.display()
            );
        }
    }
    Ok(())
}

/// Removes the temporary files a killed check left for `file` (`.NAME.<pid>-<n>.tmp`, see
/// [`pi2grasp::report::unique_temp_path`]); only while its folder is locked.
fn sweep_own_temporaries(file: &Path) {
    let Some(name) = file.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return;
    };
    let prefix = format!(".{name}.");
    let Ok(entries) = std::fs::read_dir(folder_of(file)) else {
        return;
    };
    for e in entries.filter_map(|e| e.ok()) {
        let n = e.file_name().to_string_lossy().into_owned();
        let ours = n
            .strip_prefix(&prefix)
            .and_then(|r| r.strip_suffix(".tmp"))
            .is_some_and(|id| {
                id.split_once('-').is_some_and(|(p, k)| {
                    !p.is_empty()
                        && !k.is_empty()
                        && p.bytes().chain(k.bytes()).all(|b| b.is_ascii_digit())
                })
            });
        if ours && e.path().is_file() {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Runs it. A significant drop prints its cells, writes the reports and ends the process with exit code 1;
/// an unreadable folder is an error (also exit 1) that writes no report.
pub fn run(a: CheckArgs) -> Result<()> {
    let expect = match a.expect {
        ExpectArg::Drop => Expect::Drop,
        ExpectArg::Gain => Expect::Gain,
        ExpectArg::Any => Expect::Any,
    };
    let opts = CheckOptions {
        alpha: a.alpha,
        margin: a.margin,
        expect,
    };
    let json_path = match (&a.json, &a.out) {
        (Some(f), _) => f.clone(),
        (None, Some(d)) => {
            if d.exists() && !d.is_dir() {
                bail!("--out {}: exists and is not a folder", d.display());
            }
            d.join("check.json")
        }
        (None, None) => PathBuf::from("check.json"),
    };
    check_outputs(&a, &json_path)?;
    // The reports' folders locked for the whole run (a second check into one is refused, naming the
    // holder), each once; nothing is swept but check's own leftovers.
    let mut folders = vec![folder_of(&json_path)];
    if let Some(j) = &a.junit {
        let f = folder_of(j);
        if folders.iter().all(|g| real_path(g) != real_path(&f)) {
            folders.push(f);
        }
    }
    let locks = folders
        .iter()
        .map(|f| OutputLock::acquire_without_sweep(f))
        .collect::<Result<Vec<_>, _>>()?;
    sweep_own_temporaries(&json_path);
    if let Some(j) = &a.junit {
        sweep_own_temporaries(j);
    }
    let check = check_folders(&a.baseline, &a.candidate, opts)?;
    let text = json::to_string_pretty(&check).context("encoding check.json")?;
    // Both reports or neither: a JUnit file that cannot be written leaves no check.json behind.
    let mut reports = vec![(json_path.clone(), format!("{text}\n").into_bytes())];
    if let Some(j) = &a.junit {
        reports.push((j.clone(), check.junit().into_bytes()));
    }
    write_set_atomic_unique(&reports).context("writing the check's reports (none was written)")?;
    let mut out = std::io::stdout().lock();
    write!(out, "{}", check.table())?;
    if !check.only_in_baseline.is_empty() {
        writeln!(
            out,
            "{} cells of the baseline are not in the candidate (not compared): {}",
            check.only_in_baseline.len(),
            check
                .only_in_baseline
                .iter()
                .take(5)
                .cloned()
                .collect::<Vec<_>>()
                .join(", ")
        )?;
    }
    if !check.only_in_candidate.is_empty() {
        writeln!(
            out,
            "{} cells of the candidate are not in the baseline (not compared)",
            check.only_in_candidate.len()
        )?;
    }
    let margin = if a.margin > 0.0 {
        format!(", margin {}", a.margin)
    } else {
        String::new()
    };
    let n = check.cells.len();
    let alpha = a.alpha;
    let to = json_path.display();
    let gains = check.gains.unwrap_or(0);
    let line = match (expect, check.passed) {
        (Expect::Drop, true) => format!(
            "check passed: no significant drop in {n} cells (one-sided exact tests, Holm α = {alpha}{margin}) -> {to}"
        ),
        (Expect::Drop, false) => format!(
            "check FAILED: {} of {n} cells dropped significantly (one-sided exact tests, Holm α = {alpha}{margin}) -> {to}",
            check.drops
        ),
        (Expect::Gain, true) => format!(
            "check passed: {gains} of {n} cells gained significantly (one-sided exact tests, Holm α = {alpha}{margin}) -> {to}"
        ),
        (Expect::Gain, false) => format!(
            "check FAILED: no significant gain in {n} cells (one-sided exact tests, Holm α = {alpha}{margin}) -> {to}"
        ),
        (Expect::Any, true) => format!(
            "check passed: no significant change in {n} cells (two-sided exact tests, Holm α = {alpha}{margin}) -> {to}"
        ),
        (Expect::Any, false) => format!(
            "check FAILED: {} of {n} cells changed significantly ({} drops, {gains} gains; two-sided exact tests, Holm α = {alpha}{margin}) -> {to}",
            check.drops + gains,
            check.drops
        ),
    };
    writeln!(out, "{line}")?;
    // Released (and the lock files removed) before the process ends, also on exit code 1.
    drop(locks);
    if check.passed {
        Ok(())
    } else {
        out.flush()?;
        std::process::exit(1);
    }
}
