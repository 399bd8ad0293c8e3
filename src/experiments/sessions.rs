//! # Learning sessions and evaluations, as the experiments use them
//!
//! A session is identified by its configuration: [`obtain_session`] reuses a complete session run with the
//! same configuration (in the experiment's own `sessions/` or a shared one, e.g. Fig. 3's for Fig. 4–6),
//! resumes one with a checkpoint, or runs it. The evaluation helpers roll a policy out on given positions in
//! parallel, in order.

use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

use super::common::{read_csv, Ctx, ExperimentError, Result};
use crate::grasp::GraspPolicy;
use crate::optim::StopReason;
use crate::session::{CurveRow, LearnConfig, Session, SessionFolder};

/// A finished learning session: its curve and its policies.
pub struct SessionResult {
    /// Its folder.
    pub dir: PathBuf,
    /// Its configuration.
    pub config: LearnConfig,
    /// The learning curve.
    pub rows: Vec<CurveRow>,
    /// The policy before learning.
    pub initial: GraspPolicy,
    /// The policy after learning.
    pub learned: GraspPolicy,
    /// Which end the session handed over (`policy_selected.json`), when it selects
    /// ([`LearnConfig::select_draws`]): chosen by its `validation.csv`.
    pub selected: Option<crate::session::selection::Choice>,
}

fn read_policy(path: &Path) -> Result<GraspPolicy> {
    let text = crate::report::read_text_limited(path, crate::report::TEXT_LIMIT)
        .map_err(ExperimentError::Read)?;
    GraspPolicy::from_json(&text).map_err(|e| ExperimentError::BadResult {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// The session in `dir` if it is complete and was run with `config`.
pub(crate) fn complete_session(dir: &Path, config: &LearnConfig) -> Option<SessionResult> {
    let c = LearnConfig::from_toml_file(&dir.join("config.resolved.toml")).ok()?;
    if &c != config {
        return None;
    }
    let rows: Vec<CurveRow> = read_csv(&dir.join("learning_curve.csv")).ok()?;
    if rows.len() != config.updates + 1 {
        return None;
    }
    let selected = match config.select_draws {
        0 => None,
        _ => {
            use crate::session::selection::{read_choice, SELECTED_POLICY_FILE};
            dir.join(SELECTED_POLICY_FILE).is_file().then_some(())?;
            Some(read_choice(dir, config.success).ok()?)
        }
    };
    Some(SessionResult {
        dir: dir.to_path_buf(),
        config: c,
        initial: read_policy(&dir.join("policy_initial.json")).ok()?,
        learned: read_policy(&dir.join("policy_final.json")).ok()?,
        rows,
        selected,
    })
}

/// A session with `config`: taken from the first of `shared/<key>…` and `<own>/sessions/<key>` where it is
/// complete, else run (or resumed) in `<own>/sessions/<key>`.
pub fn obtain_session(
    ctx: &Ctx,
    key: &str,
    config: &LearnConfig,
    shared: &[PathBuf],
) -> Result<SessionResult> {
    ctx.check_stop()?;
    let own = ctx.dir.join("sessions").join(key);
    let cost = (config.updates + 1) * config.eval_positions + config.updates * config.rollouts;
    let candidates: Vec<PathBuf> = shared.iter().map(|s| s.join(key)).collect();
    for dir in candidates.iter().chain([&own]) {
        if let Some(s) = complete_session(dir, config) {
            ctx.reused_sessions.fetch_add(1, Ordering::Relaxed);
            ctx.progress.advance(cost as u64);
            return Ok(s);
        }
    }
    let session_err = |e: crate::session::SessionError| ExperimentError::Session {
        dir: own.clone(),
        source: Box::new(e),
    };
    // The session folder is locked while it is run, so a `learn --resume` on it meanwhile is refused; an
    // unfinished session of this configuration is continued, any other session's files removed first.
    let folder = SessionFolder::continue_or_restart(&own, config).map_err(session_err)?;
    ctx.progress.note(&format!("learning {key}"));
    // Checked here, once: the experiment's file was, and this session's settings derive from it.
    // Its start (the scene, the grasp planned where the configuration names none, the initial policy) is
    // made here, before the session's loop, which is given it.
    let session = Session::new(config.clone())
        .map_err(session_err)?
        .stop_flag(ctx.opts.stop.clone())
        .started_in(&folder)
        .map_err(session_err)?;
    let summary = session
        .run(&folder, |row| {
            let n = if row.update == 0 {
                config.eval_positions
            } else {
                config.eval_positions + config.rollouts
            };
            ctx.progress.advance(n as u64);
        })
        .map_err(session_err)?;
    if summary.stop == StopReason::Stopped {
        return Err(ExperimentError::Interrupted);
    }
    complete_session(&own, config).ok_or_else(|| ExperimentError::Incomplete { dir: own.clone() })
}

/// `(mean, low, high)` of the values, 95 % t-interval.
pub(crate) fn ci(xs: &[f64]) -> (f64, f64, f64) {
    let m = crate::stats::mean_ci95(xs);
    (m.mean, m.low, m.high)
}

/// The scene a session learned in (loaded once per session, shared by its evaluation tasks).
pub(crate) fn session_scene(config: &LearnConfig) -> Result<crate::scene::Scene> {
    crate::session::load_scene(config).map_err(ExperimentError::Scene)
}

/// The success rate (3 mm criterion) and the lift success rate of outcomes (0 for none).
pub(crate) fn rates(out: &[crate::grasp::GraspOutcome]) -> (f64, f64) {
    let n = out.len().max(1) as f64;
    (
        out.iter().filter(|o| o.success).count() as f64 / n,
        out.iter().filter(|o| o.lift).count() as f64 / n,
    )
}

/// A roll-out task for `policy` in `scene` (shared: the model is reference-counted) whose evaluation
/// positions are `offsets`.
pub(crate) fn task_for<D: crate::grasp::PositionDistribution + 'static>(
    scene: &crate::scene::Scene,
    policy: &GraspPolicy,
    distribution: D,
    offsets: Vec<crate::grasp::ObjectOffset>,
) -> Result<crate::grasp::GraspTask> {
    crate::grasp::GraspTask::with_eval_offsets(
        scene.clone(),
        policy.clone(),
        Box::new(distribution),
        offsets,
    )
    .map_err(ExperimentError::Mujoco)
}

/// Rolls out the task's policy (its own θ) on every evaluation position, in parallel, in order.
pub(crate) fn evaluate(
    ctx: &Ctx,
    task: &crate::grasp::GraspTask,
) -> Result<Vec<crate::grasp::GraspOutcome>> {
    use rayon::prelude::*;
    ctx.check_stop()?;
    let theta = task.policy().params();
    let out = task
        .eval_offsets()
        .par_iter()
        .map(|o| {
            let r = task.run(&theta, o);
            ctx.progress.advance(1);
            r
        })
        .collect();
    ctx.check_stop()?;
    Ok(out)
}

/// The stream of the fresh evaluation positions every experiment draws (session streams never reach it).
pub(crate) const FRESH_STREAM: u64 = 1 << 42;

/// One fresh trial of a session's policy.
#[derive(Clone)]
pub(crate) struct FreshTrial {
    /// `initial` or `learned` (or, in the object benchmark, `selected`: a copy of the end the session
    /// handed over).
    pub policy: &'static str,
    /// Index of the draw (the same draws for both policies).
    pub index: usize,
    /// The object's offset from its nominal position.
    pub offset: crate::grasp::ObjectOffset,
    /// The roll-out's outcome.
    pub outcome: crate::grasp::GraspOutcome,
}

/// The initial and then the learned policy of session `s`, learned with `seed`, on the same `n` fresh
/// draws from `dist` (a paired design); `what` names the session in progress notes.
pub(crate) fn fresh_trials(
    ctx: &Ctx,
    s: &SessionResult,
    dist: crate::grasp::RotatedGaussian,
    n: usize,
    seed: u64,
    what: &str,
) -> Result<Vec<FreshTrial>> {
    let offsets = positions(&dist, n, seed, FRESH_STREAM);
    let scene = session_scene(&s.config)?;
    let mut trials = Vec::with_capacity(2 * n);
    for (policy, p) in [("initial", &s.initial), ("learned", &s.learned)] {
        ctx.progress
            .note(&format!("{what} on fresh positions, {policy}, seed {seed}"));
        let out = evaluate(ctx, &task_for(&scene, p, dist, offsets.clone())?)?;
        trials.extend(
            offsets
                .iter()
                .zip(out)
                .enumerate()
                .map(|(index, (offset, outcome))| FreshTrial {
                    policy,
                    index,
                    offset: *offset,
                    outcome,
                }),
        );
    }
    Ok(trials)
}

/// `n` positions drawn from `distribution` with `seed` on a stream of their own (`stream`).
pub(crate) fn positions(
    distribution: &dyn crate::grasp::PositionDistribution,
    n: usize,
    seed: u64,
    stream: u64,
) -> Vec<crate::grasp::ObjectOffset> {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    (0..n).map(|_| distribution.sample(&mut rng)).collect()
}

/// The learning sessions an experiment needs: `(key, configuration)`, each run in
/// `<out>/<name>/sessions/<key>/` unless found complete in one of the `shared` session folders.
#[derive(Default)]
pub struct SessionList {
    /// The sessions, in the order the experiment learns them.
    pub sessions: Sessions,
    /// Session folders of other experiments where a complete session with the same key and configuration
    /// is reused (Fig. 3's family shares its sessions).
    pub shared: Vec<PathBuf>,
}

/// A list of learning sessions: `(key, configuration)`.
pub type Sessions = Vec<(String, LearnConfig)>;

/// The sessions an experiment declares (the one list that its run, `--emit-jobs` and the checks of its
/// folder read), from which its run obtains each by key: the key is the only thing the run names.
pub(crate) struct Declared(Sessions);

impl Declared {
    /// The list, as the experiment's `sessions` function gives it.
    pub(crate) fn of(sessions: Sessions) -> Declared {
        Declared(sessions)
    }

    /// The session `key`, run (or found complete here or in one of the `shared` folders) with the
    /// configuration the list declares for it.
    pub(crate) fn obtain(&self, ctx: &Ctx, key: &str, shared: &[PathBuf]) -> Result<SessionResult> {
        let (_, config) = self.0.iter().find(|(k, _)| k == key).ok_or_else(|| {
            ExperimentError::UndeclaredSession {
                key: key.to_string(),
            }
        })?;
        obtain_session(ctx, key, config, shared)
    }
}
