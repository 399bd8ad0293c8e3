//! `pi2grasp check BASELINE CANDIDATE`: a statistical regression check of every success rate two result
//! folders share (`pi2grasp::check`). Prints a table, writes `check.json` (and a JUnit XML file with
//! `--junit`), and exits 1 when a cell dropped significantly.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;

use pi2grasp::check::{check_folders, CheckOptions};
use pi2grasp::report::{json, write_atomic};

/// Options of `pi2grasp check`.
#[derive(Debug, Args)]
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
    /// Also write a JUnit XML report here (one test case per cell, a failure for a drop).
    #[arg(long)]
    pub junit: Option<PathBuf>,
    /// Folder for check.json (default: the current folder).
    #[arg(long, conflicts_with = "json")]
    pub out: Option<PathBuf>,
    /// Write the JSON report to this file instead of DIR/check.json.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Runs it. A significant drop prints its cells, writes the reports and ends the process with exit code 1;
/// an unreadable folder is an error (also exit 1) that writes no report.
pub fn run(a: CheckArgs) -> Result<()> {
    let opts = CheckOptions {
        alpha: a.alpha,
        margin: a.margin,
    };
    let check = check_folders(&a.baseline, &a.candidate, opts)?;
    let json_path = match (&a.json, &a.out) {
        (Some(f), _) => f.clone(),
        (None, Some(d)) => {
            std::fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
            d.join("check.json")
        }
        (None, None) => PathBuf::from("check.json"),
    };
    let text = json::to_string_pretty(&check).context("encoding check.json")?;
    write_atomic(&json_path, format!("{text}\n").as_bytes())
        .with_context(|| format!("writing {}", json_path.display()))?;
    if let Some(j) = &a.junit {
        write_atomic(j, check.junit().as_bytes())
            .with_context(|| format!("writing {}", j.display()))?;
    }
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
    if check.passed {
        writeln!(
            out,
            "check passed: no significant drop in {} cells (one-sided exact tests, Holm α = {}{margin}) -> {}",
            check.cells.len(),
            a.alpha,
            json_path.display()
        )?;
        Ok(())
    } else {
        writeln!(
            out,
            "check FAILED: {} of {} cells dropped significantly (one-sided exact tests, Holm α = {}{margin}) -> {}",
            check.drops,
            check.cells.len(),
            a.alpha,
            json_path.display()
        )?;
        out.flush()?;
        std::process::exit(1);
    }
}
