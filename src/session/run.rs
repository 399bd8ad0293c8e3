//! The session's loop ([`run_session`]): the folder's configuration and initial policy written (or, on a
//! resume, read back and bound to the checkpoint), PI² update after update through the optimiser's runner
//! with the recorder and the checkpointer as observers, then the final policy, the drawn curve and the
//! selection of the better end. [`draw_curve`] draws `learning_curve.png`.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use super::checkpoint::{Binding, SessionCheckpoint};
use super::config::{LearnConfig, ValidLearnConfig};
use super::error::{FileError, SessionError};
use super::output::write_file;
use super::recorder::{self, SessionRecorder};
use super::rows::{CurveRow, SessionRows};
use super::selection;
use super::setup::{
    compile, initial_optimizer, load_scene, policy_structure, SessionStart, SetupError,
};
use crate::grasp::policy::GraspPolicy;
use crate::grasp::task::GraspTask;
use crate::grasp::UncertaintySpec;
use crate::optim::{CheckpointEvery, Checkpointer, Runner, StopReason};

/// How a session ended.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionSummary {
    /// The learning curve.
    pub rows: Vec<CurveRow>,
    /// Why the loop stopped.
    pub stop: StopReason,
    /// The session folder.
    pub dir: PathBuf,
    /// Which end of the session `policy_selected.json` holds (`None`: no selection, `select_draws = 0`, or
    /// the run was stopped).
    pub selected: Option<selection::Choice>,
}

/// Runs (or, with `resume`, continues) a session in `dir`, calling `progress` after every update and saving
/// `checkpoint.json` as `every` says ([`CheckpointEvery::UPDATE`]: after every update; in any case when the run
/// stops). A resume continues from the last checkpoint: the updates after it are computed again, to the bit,
/// and their files rewritten. A new session starts from `start` (its scene and initial policy, made by the
/// caller: [`super::Session::starting_from`]), or, without one, from [`SessionStart::of`] its configuration,
/// planned after the configuration is written, so that a run killed while its grasp is planned starts again
/// from it; a resume ignores `start`.
pub fn run_session(
    config: &ValidLearnConfig,
    dir: &Path,
    resume: bool,
    stop: Arc<AtomicBool>,
    every: CheckpointEvery,
    start: Option<SessionStart>,
    progress: impl FnMut(&CurveRow),
) -> Result<SessionSummary, SessionError> {
    use SessionError::{NoCheckpoint, Setup};
    // A session killed before its first checkpoint resumes by starting again (from the same folder's config).
    let resume = resume && dir.join("checkpoint.json").exists();
    let recorded;
    let config = if resume {
        config
    } else {
        recorded = config.with_object_recorded()?;
        &recorded
    };
    let (scene, policy, binding, initial) = if resume {
        let scene = load_scene(config).map_err(Setup)?;
        let path = dir.join("policy_initial.json");
        let text = crate::report::read_text_limited(&path, crate::report::TEXT_LIMIT).map_err(
            |source| FileError::Text {
                what: "initial policy",
                source,
            },
        )?;
        let policy = GraspPolicy::from_json(&text).map_err(|source| FileError::Policy {
            path: path.clone(),
            source,
        })?;
        // The digest is of the policy as this version writes it, so a re-indented file still matches.
        let json = policy.to_json()?;
        let binding = Binding::new(config, &json)?;
        (scene, policy, binding, None)
    } else {
        let SessionStart { scene, policy } = match start {
            Some(start) => {
                record_config(dir, config)?;
                start
            }
            None => start_in(dir, config)?,
        };
        let optimizer = initial_optimizer(config, &policy).map_err(Setup)?;
        let policy_json = policy.to_json().map_err(|e| Setup(SetupError::Policy(e)))?;
        write_file(&dir.join("policy_initial.json"), policy_json.as_bytes())?;
        let binding = Binding::new(config, &policy_json)?;
        (scene, policy, binding, Some(optimizer))
    };
    let nominal = scene.object_nominal.translation.vector;
    let nominal = [nominal.x, nominal.y];
    let rows = SessionRows::new(nominal, Vec::new(), Vec::new());
    let mut checkpoint = SessionCheckpoint::new(dir, config, &binding, policy.params().len(), rows);
    let optimizer = match initial {
        Some(o) => o,
        None => checkpoint
            .load()
            .map_err(recorder::error_of_checkpoint)?
            .ok_or_else(|| NoCheckpoint(dir.to_path_buf()))?,
    };
    let structure = policy_structure(&policy).map_err(Setup)?;
    let task = GraspTask::new(
        scene,
        policy.clone(),
        config.position_distribution()?,
        config.eval_positions,
        config.seed,
    )
    .map_err(|e| Setup(SetupError::Scene(e)))?
    .with_success(config.success)
    .with_failure_grade(config.failure_grade);

    let mut recorder = SessionRecorder::new(dir, checkpoint.rows.clone(), progress);
    let mut runner = Runner::new(&task, optimizer)
        .policy_structure(structure)
        .max_updates(config.updates)
        .stop_flag(stop)
        .observer(&mut recorder)
        .checkpoint(&mut checkpoint, every);
    let result = runner.run();
    let final_mean = runner.optimizer().mean().to_vec();
    drop(runner);
    let stop_reason = result.map_err(recorder::error_of)?;
    let rows = recorder.rows.curve;
    let mut selected = None;
    if stop_reason != StopReason::Stopped {
        let mut final_policy = policy.clone();
        final_policy.set_params(&final_mean)?;
        write_file(
            &dir.join("policy_final.json"),
            final_policy.to_json()?.as_bytes(),
        )?;
        draw_curve(dir, &rows, config)?;
        selected = selection::select(config, dir, &policy, &final_policy)?;
    }
    Ok(SessionSummary {
        rows,
        stop: stop_reason,
        dir: dir.to_path_buf(),
        selected,
    })
}

/// The start of a new session of `config` (its object recorded) in `dir` ([`super::SessionFolder::start`]):
/// the scene compiled first (a scene that does not compile leaves the folder as it was), then the
/// configuration recorded ([`record_config`]: a run killed while its grasp is planned, minutes for an object
/// without a grasp file, resumes by starting again from it), then the grasp and the initial policy
/// ([`SessionStart::of`]).
pub(super) fn start_in(
    dir: &Path,
    config: &ValidLearnConfig,
) -> Result<SessionStart, SessionError> {
    let compiled = compile(config)?;
    record_config(dir, config)?;
    Ok(SessionStart::from_compiled(config, compiled)?)
}

/// Writes `config` (its object already recorded: [`ValidLearnConfig::with_object_recorded`]) as `dir`'s
/// `config.resolved.toml`, making `dir` where it does not exist.
fn record_config(dir: &Path, config: &ValidLearnConfig) -> Result<(), SessionError> {
    std::fs::create_dir_all(dir).map_err(|source| FileError::Create {
        path: dir.to_path_buf(),
        source,
    })?;
    let toml = config.to_toml()?;
    write_file(&dir.join("config.resolved.toml"), toml.as_bytes())?;
    Ok(())
}

/// Draws `learning_curve.png` from the curve rows.
pub fn draw_curve(
    dir: &Path,
    rows: &[CurveRow],
    config: &LearnConfig,
) -> Result<(), crate::charts::ChartError> {
    use crate::charts::plot::{line_plot, Series};
    let mut series = vec![
        Series {
            label: "evaluation success (3 mm)".into(),
            points: rows
                .iter()
                .map(|r| (r.update as f64, r.success_rate))
                .collect(),
            emphasis: true,
        },
        Series {
            label: "evaluation lift".into(),
            points: rows
                .iter()
                .map(|r| (r.update as f64, r.lift_success_rate))
                .collect(),
            emphasis: false,
        },
        Series {
            label: "exploration success".into(),
            points: rows
                .iter()
                .filter_map(|r| r.exploration_success_rate.map(|s| (r.update as f64, s)))
                .collect(),
            emphasis: false,
        },
    ];
    let exploration_lift: Vec<(f64, f64)> = rows
        .iter()
        .filter_map(|r| r.exploration_lift_rate().map(|s| (r.update as f64, s)))
        .collect();
    if !exploration_lift.is_empty() {
        series.push(Series {
            label: "exploration lift".into(),
            points: exploration_lift,
            emphasis: false,
        });
    }
    let title = match &config.uncertainty {
        UncertaintySpec::Gaussian {
            alpha_deg,
            sigma_major_cm,
            sigma_minor_cm,
        } => format!(
            "PI2 learning, alpha = {alpha_deg} deg, sigma {sigma_major_cm} x {sigma_minor_cm} cm, seed {}",
            config.seed
        ),
        u => format!(
            "PI2 learning, uncertainty: {}, seed {}",
            u.kind(),
            config.seed
        ),
    };
    line_plot(
        &dir.join("learning_curve.png"),
        &title,
        "update",
        "success rate",
        (0.0, 1.02),
        &series,
    )
}
