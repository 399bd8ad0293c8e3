//! `pi2grasp rescore SESSION`: replays a learning session from its persisted roll-outs (`rollouts/`), without
//! simulating, checks that the replay gives the recorded samples, weights and final policy exactly, and
//! re-scores every update with another success criterion (`--criterion-mm`, default the paper's 3 mm).
//! `--out FILE` writes the per-update table as CSV ([`pi2grasp::session::rescore::RescoreRow`]): an
//! existing FILE is replaced only with `--force`, and never when it is a file of the session (what the
//! replay reads).

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;

use pi2grasp::session::rescore::replay;

/// Options of `pi2grasp rescore`.
#[derive(Debug, Args)]
pub struct RescoreArgs {
    /// A session folder written by `learn` (or an experiment's `sessions/<key>/`) that has `rollouts/`.
    #[arg(value_name = "SESSION")]
    pub dir: PathBuf,
    /// The success criterion to re-score with: the object within this distance (mm) of its planned place in
    /// the palm after closing.
    #[arg(long, default_value_t = 3.0, value_name = "MM")]
    pub criterion_mm: f64,
    /// Write the per-update comparison here as CSV (an existing file only with --force; never a file of
    /// the session).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Replace an existing --out file (never one of the session's files).
    #[arg(long)]
    pub force: bool,
}

/// Refuses `--out` before anything is replayed: a folder, an existing file of the session (its inputs:
/// configuration, policies, roll-outs; even with `--force`), another existing file without `--force`.
fn check_out(a: &RescoreArgs, out: &std::path::Path) -> Result<()> {
    if out.is_dir() {
        bail!("--out {}: is a folder, not a file", out.display());
    }
    if out.symlink_metadata().is_err() {
        return Ok(());
    }
    let real = super::check::real_path(out);
    if let Ok(session) = std::fs::canonicalize(&a.dir) {
        if real.starts_with(&session) {
            bail!(
                "refusing to write --out {}: it is a file of the session {} (what rescore reads); choose another file",
                out.display(),
                a.dir.display()
            );
        }
    }
    if !a.force {
        bail!(
            "--out {}: the file exists; choose another file or pass --force to replace it",
            out.display()
        );
    }
    Ok(())
}

/// Runs it.
pub fn run(a: RescoreArgs) -> Result<()> {
    if !a.dir.is_dir() {
        bail!("{} is not a folder", a.dir.display());
    }
    if let Some(out) = &a.out {
        check_out(&a, out)?;
    }
    let r = replay(&a.dir, a.criterion_mm)?;
    let n = r.rows.len();
    let sum = |f: &dyn Fn(&pi2grasp::session::rescore::RescoreRow) -> usize| -> usize {
        r.rows.iter().map(f).sum()
    };
    let rollouts = sum(&|x| x.rollouts);
    println!(
        "replayed {n} updates of {} from the recorded roll-outs: samples and weights agree exactly{}",
        a.dir.display(),
        match r.final_mean_agrees {
            Some(true) => ", and so does the final policy",
            Some(false) => "",
            None => " (no final policy: the session is unfinished)",
        }
    );
    if r.final_mean_agrees == Some(false) {
        bail!(
            "the replayed mean differs from {}",
            a.dir.join("policy_final.json").display()
        );
    }
    let cosines: Vec<f64> = r
        .rows
        .iter()
        .map(|x| x.step_cosine)
        .filter(|c| c.is_finite())
        .collect();
    let cosine = if cosines.is_empty() {
        "no update moved under both scorings: no cosine between the re-scored and the recorded step"
            .to_string()
    } else {
        let mean = cosines.iter().sum::<f64>() / cosines.len() as f64;
        // Rounded before printing, so that a mean of -1e-5 is 0.000, not -0.000.
        let mean = (mean * 1000.0).round() / 1000.0 + 0.0;
        format!(
            "mean cosine between the re-scored and the recorded step {mean:.3} over {} of {n} updates",
            cosines.len()
        )
    };
    println!(
        "at {} mm: {} of {rollouts} roll-outs succeed (recorded: {}); updates skipped on a tie {} (recorded: {}); \
         {cosine}",
        a.criterion_mm,
        sum(&|x| x.successes_rescored),
        sum(&|x| x.successes),
        r.rows.iter().filter(|x| x.skipped_rescored).count(),
        r.rows.iter().filter(|x| x.skipped).count(),
    );
    if let Some(out) = &a.out {
        let mut w = csv::Writer::from_writer(Vec::new());
        for row in &r.rows {
            w.serialize(row)?;
        }
        let bytes = w.into_inner().context("writing the CSV")?;
        pi2grasp::report::write_atomic_unique(out, &bytes)
            .with_context(|| format!("writing {}", out.display()))?;
        println!("wrote {}", out.display());
    }
    Ok(())
}
