//! `pi2grasp learn`: a PI² learning session (the paper's Sec. IV–V), or `--resume DIR` to continue one.

use std::num::NonZeroUsize;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

use anyhow::{bail, Result};
use clap::Args;

use pi2grasp::grasp::{SuccessCriterion, UncertaintySpec};
use pi2grasp::optim::StopReason;
use pi2grasp::session::{
    CheckpointEvery, LearnConfig, Session, SessionError, SessionFolder, ValidLearnConfig,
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
    /// What the boolean cost rewards: `planned` (the paper's: within 3 mm of the planned pose after closing)
    /// or `pickup` (lifted 10 cm and held, < 1 cm of slip in the palm; every roll-out then lifts). Default:
    /// a --config file's (`planned` when it has no `success` key); without --config, `planned` for the
    /// paper's cylinder and `pickup` for any other object.
    #[arg(long, value_name = "planned|pickup")]
    pub success: Option<pi2grasp::grasp::SuccessCriterion>,
    /// A graded tie-break among failed roll-outs: a failure costs 1 − W·q, q how close it came (the lift's
    /// progress under pickup, 3 mm over the error under planned). Default: the configuration's, else 0 (the
    /// paper's boolean cost).
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    pub failure_grade: Option<f64>,
    /// Hand over the better end of the session: roll its initial and final policy out at N held-out
    /// positions (a stream of their own; validation.csv) and write policy_selected.json, the final policy
    /// unless it succeeds at fewer of them; 0: no selection. Default: the configuration's, else 100 for an
    /// object other than the paper's cylinder (with its default `--success pickup`) and 0 for the cylinder.
    #[arg(long, value_name = "N")]
    pub select: Option<usize>,
    /// Turn off the success rule on exploration ([optimizer.success_rule]: exploration shrinks while few
    /// roll-outs succeed), which is on by default under `--success pickup` without --config.
    #[arg(long)]
    pub no_success_rule: bool,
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
    #[arg(long, conflicts_with_all = ["config", "model", "object", "grasp", "grasp_rank", "alpha_deg", "sigma_major_cm", "sigma_minor_cm", "updates", "rollouts", "eval_positions", "success", "failure_grade", "select", "seed", "out"])]
    pub resume: Option<PathBuf>,
    /// Save checkpoint.json every N updates (default 1: after every update) and always when the run stops.
    /// A killed run loses at most N − 1 updates, which --resume computes again to the bit; results do not
    /// depend on it.
    #[arg(long, value_name = "N", default_value_t = NonZeroUsize::MIN)]
    pub checkpoint_every: NonZeroUsize,
    /// After the session, roll out its initial and its final policy at N fresh positions drawn from its
    /// uncertainty (a stream of their own, paired by position) and warn when learning went backwards there
    /// (McNemar, 5 %); 0 skips it. Printed only, no file. Default: 100 for a session of at least
    /// 5 updates, else 0 (a smoke test).
    #[arg(long, value_name = "N")]
    pub fresh: Option<usize>,
    /// Start over in an output folder that already holds a session or other files: the old session's files
    /// are removed before the new run writes anything (other files are left alone).
    #[arg(long)]
    pub force: bool,
}

/// `--fresh`'s default: positions of the closing check on fresh positions ...
const FRESH_TRIALS: usize = 100;
/// ... for a session of at least this many updates (shorter ones are smoke tests).
const FRESH_MIN_UPDATES: usize = 5;

/// How the session's success criterion was chosen, for the start-up line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum SuccessSource {
    /// `--success`, or a `--config` file (its `success`, `planned` when absent).
    Given,
    /// Not given: the object's default (`pickup` for objects other than the paper's cylinder).
    ObjectDefault,
}

/// Whether the configuration file at `path` sets `key` itself (not by default).
fn config_sets(path: &std::path::Path, key: &str) -> Result<bool> {
    let text = pi2grasp::report::read_text_limited(path, pi2grasp::report::TEXT_LIMIT)
        .map_err(|e| anyhow::anyhow!("config: {e}"))?;
    let table: toml::Table =
        toml::from_str(&text).map_err(|e| anyhow::anyhow!("config {}: {e}", path.display()))?;
    Ok(table.contains_key(key))
}

fn resolve(a: &LearnArgs) -> Result<(ValidLearnConfig, SuccessSource)> {
    let mut c = match &a.config {
        Some(p) => LearnConfig::from_toml_file(p).map_err(anyhow::Error::msg)?,
        None => LearnConfig::default(),
    };
    // A configuration file gives its own criterion (`planned` when it has no `success` key, as every
    // recorded configuration of a `planned` session is written): the object's default applies only to a
    // session the command line alone describes.
    let success_given = a.success.is_some() || a.config.is_some();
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
            // A configuration that names its object keeps it: a grasp of another object is refused, as
            // with --object, never silently put in its place.
            if let Some(p) = &a.config {
                if c.object_file.is_some() || config_sets(p, "object")? {
                    g.object_id().require_same(
                        &format!("--grasp {}", v.display()),
                        &c.object_id(),
                        &format!("--config {}", p.display()),
                        "a grasp is only executed on its own object (leave `object` out of the \
                         configuration to learn on the grasp's own object)",
                    )?;
                }
            }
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
    if let Some(v) = a.success {
        c.success = v;
    }
    if let Some(v) = a.failure_grade {
        c.failure_grade = v;
    }
    if let Some(v) = a.select {
        c.select_draws = v;
    }
    // A configuration file gives its own settings; a session the command line alone describes gets the
    // defaults of a session on its object (on a user's object: pick-up, the better end, the success rule).
    if a.config.is_none() {
        c = c.with_session_defaults(|key| match key {
            "success" => a.success.is_some(),
            "select_draws" => a.select.is_some(),
            _ => false,
        });
    }
    let source = if success_given {
        SuccessSource::Given
    } else {
        SuccessSource::ObjectDefault
    };
    if a.no_success_rule {
        c.optimizer.success_rule = None;
    }
    Ok((c.check()?, source))
}

/// Runs it.
pub fn run(a: LearnArgs) -> Result<()> {
    let threads = super::worker_threads(a.threads)?;
    // The folder is locked for the whole run (a second writer is refused at once), before its contents are
    // checked, so that two runs cannot both pass the checks (`SessionFolder`).
    let (config, folder, success_source) = match &a.resume {
        Some(dir) => {
            if !dir.is_dir() {
                bail!("--resume {}: no such session folder", dir.display());
            }
            let (folder, c) = match SessionFolder::resume(dir) {
                Err(SessionError::NoSession(_)) => bail!(
                    "--resume {}: the folder holds no session (no config.resolved.toml: not a session \
                     folder, or a run killed before it wrote its first file, when nothing was computed); \
                     start the session again with its options",
                    dir.display()
                ),
                other => other?,
            };
            (c, folder, SuccessSource::Given)
        }
        None => {
            let (c, source) = resolve(&a)?;
            let dir = a
                .out
                .clone()
                .unwrap_or_else(|| PathBuf::from("results/learn"));
            if dir.exists() && !dir.is_dir() {
                bail!("--out {}: exists and is not a folder", dir.display());
            }
            let folder = SessionFolder::create(&dir, a.force)?;
            for p in folder.removed() {
                eprintln!("--force: removed the old session's {}", p.display());
            }
            (c, folder, source)
        }
    };
    for p in folder.swept() {
        super::note_swept_path(p);
    }
    let dir = folder.dir().to_path_buf();
    let distribution = match &config.uncertainty {
        UncertaintySpec::Gaussian {
            alpha_deg,
            sigma_major_cm,
            sigma_minor_cm,
        } => format!("alpha {alpha_deg} deg, sigma {sigma_major_cm} x {sigma_minor_cm} cm"),
        u => format!("uncertainty {}", u.summary()),
    };
    let success = match (config.success, success_source) {
        (SuccessCriterion::Pickup, SuccessSource::ObjectDefault) => {
            "success pickup (lifted and held: the default for objects other than the paper's cylinder; \
             --success planned for the paper's 3 mm)"
        }
        (SuccessCriterion::Pickup, _) => "success pickup (lifted and held)",
        (SuccessCriterion::Planned, _) => "success planned (3 mm of the planned pose)",
    };
    let success = match &config.optimizer.success_rule {
        Some(r) => format!(
            "{success}, exploration shrinks while fewer than {:.0} % of its roll-outs succeed (success rule; \
             --no-success-rule turns it off)",
            100.0 * r.target
        ),
        None => success.to_string(),
    };
    eprintln!(
        "pi2grasp learn: {distribution}, {success}, K = {}, E = {}, {} updates, seed {}, {} threads -> {}",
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
    // The session's start (its scene, its grasp: read, or planned for an object without --grasp, and its
    // initial policy) is made here, on the session's threads, and given to the session's loop.
    let plans = folder.starts_anew() && config.plans_its_grasp();
    if plans {
        eprintln!("planning the grasp of {} ...", config.object);
    }
    let started = Instant::now();
    let session = Session::of(config.clone())
        .threads(threads)?
        .stop_flag(stop.clone())
        .checkpoint_every(CheckpointEvery(a.checkpoint_every))
        .started_in(&folder)?;
    if plans {
        eprintln!(
            "planned the grasp of {} in {:.1} s (rank {})",
            config.object,
            started.elapsed().as_secs_f64(),
            config.grasp_rank.unwrap_or(1)
        );
    }
    let summary = session.run(&folder, |row| {
        bar.set_position(row.update as u64 + 1);
        bar.set_message(format!("success {:.2}", row.success_rate));
    })?;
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
        let lift_faults = match r.lift_fault_count() {
            0 => String::new(),
            n => format!(" ({n} lift fault(s))"),
        };
        println!(
            "update {:>3}  roll-outs {:>4}  success {:.2}  lift {:.2}{}{}{}",
            r.update,
            r.rollouts,
            r.success_rate,
            r.lift_success_rate,
            faulted,
            lift_faults,
            skipped
        );
    }
    let faulted: usize = summary.rows.iter().map(|r| r.faulted_rollouts).sum();
    println!(
        "{faulted} roll-out(s) faulted (IK failure, MuJoCo error or unstable simulation; counted as failed grasps, or as failed lifts when only the lift faulted)"
    );
    let fresh = a.fresh.unwrap_or(if config.updates >= FRESH_MIN_UPDATES {
        FRESH_TRIALS
    } else {
        0
    });
    let fresh = (summary.stop != StopReason::Stopped && fresh > 0).then_some(fresh);
    if let Some(line) = verdict_line(
        &summary.rows,
        config.eval_positions,
        config.success,
        fresh.is_some(),
    ) {
        println!("{line}");
    }
    if let Some(line) = lift_fault_warning(&summary.rows, config.eval_positions) {
        println!("{line}");
    }
    if let Some(line) = exploration_warning(&summary.rows, config.rollouts, config.success) {
        println!("{line}");
    }
    if let Some(trials) = fresh {
        let load = |name: &str| -> Result<pi2grasp::grasp::GraspPolicy> {
            let path = dir.join(name);
            let text = pi2grasp::report::read_text_limited(&path, pi2grasp::report::TEXT_LIMIT)?;
            pi2grasp::grasp::GraspPolicy::from_json(&text)
                .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
        };
        let (initial, last) = (load("policy_initial.json")?, load("policy_final.json")?);
        let check = session
            .install(|| pi2grasp::session::fresh_check(&config, &initial, &last, trials))
            .map_err(anyhow::Error::msg)?;
        println!("{}", check.line());
    }
    if let Some(choice) = summary.selected {
        println!("{}", selection_line(&dir, &config, choice)?);
    }
    if summary.stop == StopReason::Stopped {
        bail!("interrupted; the last checkpoint is in {0}: continue with `pi2grasp learn --resume {0}`", dir.display());
    }
    let selected = if summary.selected.is_some() {
        ",validation.csv,policy_selected.json"
    } else {
        ""
    };
    println!("wrote {}/{{learning_curve.csv,learning_curve.png,evaluation.csv,policy_initial.json,policy_final.json{selected},config.resolved.toml,checkpoint.json,rollouts/}}", dir.display());
    Ok(())
}

/// What the selection handed over, from the `validation.csv` it wrote.
fn selection_line(
    dir: &std::path::Path,
    config: &pi2grasp::session::LearnConfig,
    choice: pi2grasp::session::selection::Choice,
) -> Result<String> {
    use pi2grasp::session::selection::{read_validation, successes};
    let rows = read_validation(dir).map_err(anyhow::Error::msg)?;
    let (i, f) = successes(&rows, config.success);
    Ok(format!(
        "selected: the {} policy (policy_selected.json): on {} held-out positions ({}, their own stream) \
         the initial succeeds at {i}, the final at {f}",
        choice.name(),
        config.select_draws,
        config.success,
    ))
}

/// The session's closing line: its skipped updates, and a warning when its final policy evaluates below its
/// initial one on the session's own evaluation positions, by the session's criterion (`success`: the 3 mm
/// `success_rate`, or the pick-up `lift_success_rate`) — unless the check on fresh positions follows
/// (`fresh`), which judges on positions learning did not watch.
fn verdict_line(
    rows: &[pi2grasp::session::CurveRow],
    eval_positions: usize,
    success: SuccessCriterion,
    fresh: bool,
) -> Option<String> {
    let (first, last) = (rows.first()?, rows.last()?);
    let updates = rows.len() - 1;
    let rate = |r: &pi2grasp::session::CurveRow| match success {
        SuccessCriterion::Planned => r.success_rate,
        SuccessCriterion::Pickup => r.lift_success_rate,
    };
    let mut line = format!(
        "{} of {updates} update(s) skipped (every exploration roll-out of the update had the same cost, so PI² \
         had nothing to weigh; learning_curve.csv counts them in skipped_updates)",
        last.skipped_updates
    );
    if rate(last) < rate(first) && !fresh {
        line.push_str(&format!(
            "\nwarning: the final policy evaluates below the initial one ({:.2} < {:.2} {} on the session's {} \
             evaluation positions): learning went backwards; evaluate both on fresh positions \
             (`pi2grasp eval --trials 100`) before using it",
            rate(last),
            rate(first),
            match success {
                SuccessCriterion::Planned => "success",
                SuccessCriterion::Pickup => "pick-up",
            },
            eval_positions
        ));
    }
    Some(line)
}

/// A warning when the final policy's lift faults on some evaluation positions (the arm cannot follow the
/// lift from where the learned grasp ends): such a policy cannot pick the object up there, whatever its 3 mm
/// verdict; learning_curve.csv counts them in `lift_faults`.
fn lift_fault_warning(
    rows: &[pi2grasp::session::CurveRow],
    eval_positions: usize,
) -> Option<String> {
    let last = rows.last()?;
    let n = last.lift_fault_count();
    (n > 0).then(|| {
        format!(
            "warning: the final policy's lift faults on {n} of its {eval_positions} evaluation positions (the \
             lift's path cannot be planned or simulated: evaluation.csv's fault column says why): it cannot \
             pick the object up there; learn with --success pickup, whose cost sees the lift"
        )
    })
}

/// A warning when, on average, fewer than one exploration roll-out per update succeeded by the session's
/// criterion (`success`): PI² then has little to weigh, and an update follows one lucky draw or is skipped
/// (issue 36: the benchmark's grasps from above, whose learned policies can end below their start).
fn exploration_warning(
    rows: &[pi2grasp::session::CurveRow],
    rollouts: usize,
    success: SuccessCriterion,
) -> Option<String> {
    let rates: Vec<f64> = rows
        .iter()
        .filter_map(|r| match success {
            SuccessCriterion::Planned => r.exploration_success_rate,
            SuccessCriterion::Pickup => r.exploration_lift_rate(),
        })
        .filter(|x| x.is_finite())
        .collect();
    if rates.is_empty() {
        return None;
    }
    let mean = rates.iter().sum::<f64>() / rates.len() as f64;
    (mean * (rollouts as f64) < 1.0).then(|| {
        format!(
            "warning: {:.1} % of the exploration roll-outs succeeded by the session's criterion ({}; {:.2} of \
             {rollouts} per update on average): most updates had little to weigh or followed one lucky draw; \
             try more roll-outs per update (--rollouts), or a grasp that tolerates the exploration \
             (docs/objects.md, \"Lying, low, conical and curved objects\")",
            100.0 * mean,
            success.name(),
            mean * rollouts as f64
        )
    })
}

#[cfg(test)]
mod tests {
    use super::{exploration_warning, lift_fault_warning, verdict_line, SuccessCriterion};
    use pi2grasp::session::CurveRow;

    fn row(update: usize, success_rate: f64, skipped_updates: usize) -> CurveRow {
        CurveRow {
            update,
            rollouts: update * 20,
            success_rate,
            exploration_success_rate: None,
            exploration_lift_success_rate: None,
            lift_success_rate: success_rate,
            mean_error_mm: 1.0,
            faulted_rollouts: 0,
            skipped_updates,
            lift_faults: None,
        }
    }

    #[test]
    fn few_successful_exploration_rollouts_are_warned_of() {
        let planned = SuccessCriterion::Planned;
        let with = |rate: f64| CurveRow {
            exploration_success_rate: Some(rate),
            ..row(1, 0.5, 0)
        };
        // 0.02 of K = 20: 0.4 successes per update.
        let line =
            exploration_warning(&[row(0, 0.5, 0), with(0.0), with(0.04)], 20, planned).unwrap();
        assert!(line.contains("(planned; 0.40 of 20 per update"), "{line}");
        // One per update or more, or no exploration recorded: no warning.
        assert!(exploration_warning(&[row(0, 0.5, 0), with(0.05)], 20, planned).is_none());
        assert!(exploration_warning(&[row(0, 0.5, 0)], 20, planned).is_none());
        // Under pickup the exploration's pick-up rate judges, not its 3 mm rate.
        let pickup = SuccessCriterion::Pickup;
        let lifted = |rate: f64, lift: f64| CurveRow {
            exploration_lift_success_rate: Some(Some(lift)),
            ..with(rate)
        };
        let rows = [row(0, 0.5, 0), lifted(0.0, 0.2), lifted(0.01, 0.25)];
        assert!(exploration_warning(&rows, 20, pickup).is_none());
        assert!(exploration_warning(&rows, 20, planned).is_some());
        let few = [row(0, 0.5, 0), lifted(0.5, 0.0), lifted(0.5, 0.02)];
        let line = exploration_warning(&few, 20, pickup).unwrap();
        assert!(line.contains("(pickup; 0.20 of 20 per update"), "{line}");
    }

    #[test]
    fn the_closing_line_warns_when_learning_went_backwards() {
        let planned = SuccessCriterion::Planned;
        let worse = verdict_line(
            &[row(0, 0.35, 0), row(1, 0.30, 1), row(2, 0.10, 1)],
            20,
            planned,
            false,
        )
        .unwrap();
        assert!(worse.starts_with("1 of 2 update(s) skipped"), "{worse}");
        assert!(worse.contains("warning: the final policy evaluates below the initial one (0.10 < 0.35 success on the session's 20"), "{worse}");
        let better = verdict_line(&[row(0, 0.35, 0), row(1, 0.50, 0)], 20, planned, false).unwrap();
        assert!(!better.contains("warning"), "{better}");
        assert!(verdict_line(&[], 20, planned, false).is_none());
        // With the check on fresh positions to follow, the E positions do not judge.
        let judged = verdict_line(&[row(0, 0.35, 0), row(1, 0.10, 0)], 20, planned, true).unwrap();
        assert!(!judged.contains("warning"), "{judged}");
        // Under pick-up the lift rate decides.
        let mut up = row(1, 0.10, 0);
        up.lift_success_rate = 0.9;
        let pickup =
            verdict_line(&[row(0, 0.35, 0), up], 20, SuccessCriterion::Pickup, false).unwrap();
        assert!(!pickup.contains("warning"), "{pickup}");
    }

    #[test]
    fn the_closing_line_warns_when_the_final_lift_faults() {
        let mut faulted = row(1, 0.5, 0);
        faulted.lift_faults = Some(3);
        let line = lift_fault_warning(&[row(0, 0.4, 0), faulted], 20).unwrap();
        assert!(line.contains("lift faults on 3 of its 20"), "{line}");
        assert!(lift_fault_warning(&[row(0, 0.4, 0), row(1, 0.5, 0)], 20).is_none());
    }
}
