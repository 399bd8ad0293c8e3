//! `pi2grasp learn`: a PI² learning session (the paper's Sec. IV–V), or `--resume DIR` to continue one.

use std::num::NonZeroUsize;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use anyhow::{bail, Context, Result};
use clap::Args;

use pi2grasp::grasp::UncertaintySpec;
use pi2grasp::optim::StopReason;
use pi2grasp::report::lock::OutputLock;
use pi2grasp::session::{
    check_output_dir, remove_session_files, run_session, CheckpointEvery, LearnConfig,
    ValidLearnConfig,
};

/// Options of `pi2grasp learn`; each overrides the config file, which overrides the paper's defaults.
#[derive(Debug, Args)]
pub struct LearnArgs {
    /// A TOML configuration (the keys of `LearnConfig`, see docs/commands.md; unknown keys are errors).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Scene MJCF file.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Object: a shipped name (`cylinder`, `h-shape`, `t-shape`, ...) or the path of an object MJCF file, whose
    /// text the session records (default cylinder, or the --grasp file's object).
    #[arg(long)]
    pub object: Option<String>,
    /// A grasp definition JSON, or a planner's grasps.json (then --grasp-rank picks one). The session learns
    /// on the grasp's own object; with --object, that must be the same object (same digest).
    #[arg(long)]
    pub grasp: Option<PathBuf>,
    /// Learn from the planner's grasp of this rank (1 = best; default for objects other than the cylinder).
    #[arg(long)]
    pub grasp_rank: Option<usize>,
    /// Orientation α of the uncertainty's major axis, degrees (default 45).
    #[arg(long, allow_negative_numbers = true)]
    pub alpha_deg: Option<f64>,
    /// σ along the major axis, cm (default 5).
    #[arg(long, allow_negative_numbers = true)]
    pub sigma_major_cm: Option<f64>,
    /// σ along the minor axis, cm (default 0.5).
    #[arg(long, allow_negative_numbers = true)]
    pub sigma_minor_cm: Option<f64>,
    /// PI² updates (default 30).
    #[arg(long)]
    pub updates: Option<usize>,
    /// Exploration roll-outs per update, K (default 20).
    #[arg(long)]
    pub rollouts: Option<usize>,
    /// Evaluation positions, E (default 20).
    #[arg(long)]
    pub eval_positions: Option<usize>,
    /// Master seed (default 1).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output folder (default results/learn).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue the session in this folder from its last checkpoint.
    #[arg(long, conflicts_with_all = ["config", "model", "object", "grasp", "grasp_rank", "alpha_deg", "sigma_major_cm", "sigma_minor_cm", "updates", "rollouts", "eval_positions", "seed", "out"])]
    pub resume: Option<PathBuf>,
    /// Save checkpoint.json every N updates (default 1: after every update) and always when the run stops.
    /// A killed run loses at most N − 1 updates, which --resume computes again to the bit; results do not
    /// depend on it.
    #[arg(long, value_name = "N", default_value_t = NonZeroUsize::MIN)]
    pub checkpoint_every: NonZeroUsize,
    /// Start over in an output folder that already holds a session or other files: the old session's files
    /// are removed before the new run writes anything (other files are left alone).
    #[arg(long)]
    pub force: bool,
}

fn resolve(a: &LearnArgs) -> Result<ValidLearnConfig> {
    let mut c = match &a.config {
        Some(p) => LearnConfig::from_toml_file(p).map_err(anyhow::Error::msg)?,
        None => LearnConfig::default(),
    };
    if let Some(v) = &a.model {
        c.model = v.clone();
    }
    if let Some(v) = &a.object {
        // An object file is recorded by its name and its embedded copy, a shipped object by its name.
        let (object, object_file) = pi2grasp::scene::objects::record_object(v)?;
        c.object = object;
        c.object_file = object_file;
    }
    if a.grasp_rank.is_some() {
        c.grasp_rank = a.grasp_rank;
    }
    if let Some(v) = &a.grasp {
        c.grasp = Some(v.clone());
        if a.object.is_none() {
            // A grasp is executed on its own object: without --object, the session learns on the object the
            // grasp file names (and carries, unless it is a shipped one).
            let g = pi2grasp::session::grasp_from_file(v, c.grasp_rank.unwrap_or(1))
                .map_err(anyhow::Error::msg)?;
            c.object = g.object.clone();
            c.object_file = g.object_file.clone();
        }
    }
    // The options set the paper's Gaussian, from a configuration's flat keys or its `[uncertainty]` table of
    // kind "gaussian" alike; beside another kind they would not be used.
    match &mut c.uncertainty {
        UncertaintySpec::Gaussian {
            alpha_deg,
            sigma_major_cm,
            sigma_minor_cm,
        } => {
            for (value, given) in [
                (alpha_deg, a.alpha_deg),
                (sigma_major_cm, a.sigma_major_cm),
                (sigma_minor_cm, a.sigma_minor_cm),
            ] {
                if let Some(v) = given {
                    *value = v;
                }
            }
        }
        other => {
            for (name, given) in [
                ("--alpha-deg", a.alpha_deg.is_some()),
                ("--sigma-major-cm", a.sigma_major_cm.is_some()),
                ("--sigma-minor-cm", a.sigma_minor_cm.is_some()),
            ] {
                if given {
                    bail!(
                        "{name}: the configuration's [uncertainty] table (kind \"{}\") gives the distribution, \
                         so {name} would not be used; set the value in the table (or drop the table)",
                        other.kind()
                    );
                }
            }
        }
    }
    macro_rules! set {
        ($($f:ident),*) => { $( if let Some(v) = a.$f { c.$f = v; } )* };
    }
    set!(updates, rollouts, eval_positions, seed);
    Ok(c.check()?)
}

/// Runs it.
pub fn run(a: LearnArgs) -> Result<()> {
    let threads = super::worker_threads(a.threads)?;
    // The folder is locked for the whole run (a second writer is refused at once), before its contents are
    // checked, so that two runs cannot both pass the checks.
    let (config, dir, resume, _lock) = match &a.resume {
        Some(dir) => {
            if !dir.is_dir() {
                bail!("--resume {}: no such session folder", dir.display());
            }
            let lock = OutputLock::acquire(dir, 0)?;
            super::note_swept(&lock);
            let path = dir.join("config.resolved.toml");
            let c = LearnConfig::from_toml_file(&path).map_err(anyhow::Error::msg)?;
            let c = c
                .check()
                .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
            (c, dir.clone(), true, lock)
        }
        None => {
            let c = resolve(&a)?;
            let dir = a
                .out
                .clone()
                .unwrap_or_else(|| PathBuf::from("results/learn"));
            if dir.exists() && !dir.is_dir() {
                bail!("--out {}: exists and is not a folder", dir.display());
            }
            let lock = OutputLock::acquire(&dir, 0)?;
            super::note_swept(&lock);
            check_output_dir(&dir, a.force).map_err(anyhow::Error::msg)?;
            if a.force {
                for p in remove_session_files(&dir).map_err(anyhow::Error::msg)? {
                    eprintln!("--force: removed the old session's {}", p.display());
                }
            }
            (c, dir, false, lock)
        }
    };
    let distribution = match &config.uncertainty {
        UncertaintySpec::Gaussian {
            alpha_deg,
            sigma_major_cm,
            sigma_minor_cm,
        } => format!("alpha {alpha_deg} deg, sigma {sigma_major_cm} x {sigma_minor_cm} cm"),
        u => format!("uncertainty {}", u.summary()),
    };
    eprintln!(
        "pi2grasp learn: {distribution}, K = {}, E = {}, {} updates, seed {}, {} threads -> {}",
        config.rollouts,
        config.eval_positions,
        config.updates,
        config.seed,
        threads,
        dir.display()
    );
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        // A second Ctrl-C while stopping falls back to the default (immediate exit): nothing is lost, the
        // last checkpoint is on disk.
        let _ = ctrlc::set_handler(move || {
            if stop.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
            eprintln!("\nstopping after the current update (Ctrl-C again to quit now)...");
        });
    }
    let bar = super::conventions::progress_bar(
        config.updates as u64 + 1,
        "{bar:30} update {pos}/{len} {msg} [{elapsed} < {eta}]",
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("starting worker threads")?;
    let every = CheckpointEvery(a.checkpoint_every);
    let summary = pool
        .install(|| {
            run_session(&config, &dir, resume, stop.clone(), every, |row| {
                bar.set_position(row.update as u64 + 1);
                bar.set_message(format!("success {:.2}", row.success_rate));
            })
        })
        .map_err(anyhow::Error::msg)?;
    bar.finish_and_clear();
    let mut skipped_before = 0;
    for r in &summary.rows {
        let faulted = if r.faulted_rollouts > 0 {
            format!(" ({} faulted roll-outs)", r.faulted_rollouts)
        } else {
            String::new()
        };
        let skipped = if r.skipped_updates > skipped_before {
            "  (update skipped: every exploration roll-out had the same cost)"
        } else {
            ""
        };
        skipped_before = r.skipped_updates;
        println!(
            "update {:>3}  roll-outs {:>4}  success {:.2}  lift {:.2}{}{}",
            r.update, r.rollouts, r.success_rate, r.lift_success_rate, faulted, skipped
        );
    }
    let faulted: usize = summary.rows.iter().map(|r| r.faulted_rollouts).sum();
    println!(
        "{faulted} roll-out(s) faulted (IK failure, MuJoCo error or unstable simulation; counted as failed grasps, or as failed lifts when only the lift faulted)"
    );
    if let Some(line) = verdict_line(&summary.rows, config.eval_positions) {
        println!("{line}");
    }
    if summary.stop == StopReason::Stopped {
        bail!("interrupted; the last checkpoint is in {0}: continue with `pi2grasp learn --resume {0}`", dir.display());
    }
    println!("wrote {}/{{learning_curve.csv,learning_curve.png,evaluation.csv,policy_initial.json,policy_final.json,config.resolved.toml,checkpoint.json,rollouts/}}", dir.display());
    Ok(())
}

/// The session's closing line: its skipped updates, and a warning when its final policy evaluates below its
/// initial one on the session's own evaluation positions.
fn verdict_line(rows: &[pi2grasp::session::CurveRow], eval_positions: usize) -> Option<String> {
    let (first, last) = (rows.first()?, rows.last()?);
    let updates = rows.len() - 1;
    let mut line = format!(
        "{} of {updates} update(s) skipped (every exploration roll-out of the update had the same cost, so PI² \
         had nothing to weigh; learning_curve.csv counts them in skipped_updates)",
        last.skipped_updates
    );
    if last.success_rate < first.success_rate {
        line.push_str(&format!(
            "\nwarning: the final policy evaluates below the initial one ({:.2} < {:.2} on the session's {} \
             evaluation positions): learning went backwards; evaluate both on fresh positions \
             (`pi2grasp eval --trials 100`) before using it",
            last.success_rate,
            first.success_rate,
            eval_positions
        ));
    }
    Some(line)
}

#[cfg(test)]
mod tests {
    use super::verdict_line;
    use pi2grasp::session::CurveRow;

    fn row(update: usize, success_rate: f64, skipped_updates: usize) -> CurveRow {
        CurveRow {
            update,
            rollouts: update * 20,
            success_rate,
            exploration_success_rate: None,
            lift_success_rate: success_rate,
            mean_error_mm: 1.0,
            faulted_rollouts: 0,
            skipped_updates,
        }
    }

    #[test]
    fn the_closing_line_warns_when_learning_went_backwards() {
        let worse = verdict_line(&[row(0, 0.35, 0), row(1, 0.30, 1), row(2, 0.10, 1)], 20).unwrap();
        assert!(worse.starts_with("1 of 2 update(s) skipped"), "{worse}");
        assert!(worse.contains("warning: the final policy evaluates below the initial one (0.10 < 0.35 on the session's 20"), "{worse}");
        let better = verdict_line(&[row(0, 0.35, 0), row(1, 0.50, 0)], 20).unwrap();
        assert!(!better.contains("warning"), "{better}");
        assert!(verdict_line(&[], 20).is_none());
    }
}
