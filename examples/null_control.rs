//! A null control for a learning session (issue 40): the same session — the same initial policy, the same
//! calibrated exploration, the same optimiser and its noise draws — but with a cost that does not depend on
//! the explored parameters. Each exploration roll-out "succeeds" with the probability at which the real
//! session's exploration succeeded in that update (read from its `learning_curve.csv`), drawn from the
//! roll-out's own stream; nothing is simulated until the end. The mean then takes the random walk a boolean
//! cost gives PI² when success carries no information about ε (each update the mean of the "successful"
//! perturbations, a step of about σ/√n_s). Its final policy and the initial one are then rolled out at the
//! session's 100 fresh positions (`session::fresh_check`, the positions every `learn --fresh` uses), with the
//! session's own learned policy (`policy_final.json`) at the same positions, so the change a real session
//! made can be set beside the change a pure random walk of the same size makes.
//!
//! ```text
//! cargo run --release --example null_control -- SESSION_DIR [--fresh N]
//! session,updates,initial_fresh,learned_fresh,null_fresh,null_only_initial,null_only_null,null_mcnemar_p
//! ```
//!
//! SESSION_DIR holds a session's `config.resolved.toml`, `learning_curve.csv` and `policy_final.json` (e.g.
//! `results/fig3_literal/sessions/alpha_45_seed_1`). Rates are by the session's criterion.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context, Result};
use pi2grasp::grasp::task::{GraspOutcome, GraspTask};
use pi2grasp::grasp::uncertainty::ObjectOffset;
use pi2grasp::grasp::GraspPolicy;
use pi2grasp::optim::{Cost, RolloutCtx, RolloutKind, Runner, Task};
use pi2grasp::session::{
    fresh_check, initial_optimizer, initial_policy, load_scene, policy_structure, LearnConfig,
};
use rand::Rng;

/// The session's task with a cost independent of θ: exploration roll-outs succeed with probability
/// `rates[update − 1]`; evaluations are not simulated (they do not move the mean).
struct NullTask {
    inner: GraspTask,
    rates: Vec<f64>,
}

fn outcome(success: bool) -> GraspOutcome {
    GraspOutcome {
        object_dx: 0.0,
        object_dy: 0.0,
        success,
        relative_error_mm: if success { 0.0 } else { f64::NAN },
        lift: success,
        lift_simulated: true,
        lift_progress: if success { 1.0 } else { 0.0 },
        fault: None,
    }
}

impl Task for NullTask {
    type Outcome = GraspOutcome;

    fn rollout(&self, _theta: &[f64], ctx: &RolloutCtx) -> GraspOutcome {
        match ctx.kind {
            RolloutKind::Evaluation => outcome(false),
            RolloutKind::Exploration | RolloutKind::Reused => {
                let p = self.rates[(ctx.update.max(1) - 1).min(self.rates.len() - 1)];
                outcome(ctx.rng().random::<f64>() < p)
            }
        }
    }

    fn cost(&self, outcome: &GraspOutcome) -> Cost {
        self.inner.cost(outcome)
    }

    fn n_evaluations(&self) -> usize {
        self.inner.n_evaluations()
    }
}

/// The session's exploration success rate per update (by its criterion), from `learning_curve.csv`.
fn exploration_rates(dir: &Path, column: &str) -> Result<Vec<f64>> {
    let path = dir.join("learning_curve.csv");
    let mut reader = csv::Reader::from_path(&path).with_context(|| path.display().to_string())?;
    let headers = reader.headers()?.clone();
    let at = headers
        .iter()
        .position(|h| h == column)
        .ok_or_else(|| anyhow!("{}: no column {column}", path.display()))?;
    let mut rates = Vec::new();
    for row in reader.records() {
        let row = row?;
        if let Ok(r) = row[at].parse::<f64>() {
            rates.push(r);
        }
    }
    if rates.is_empty() {
        bail!("{}: no exploration rates", path.display());
    }
    Ok(rates)
}

fn main() -> Result<()> {
    let mut dir: Option<PathBuf> = None;
    let mut fresh = 100usize;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--fresh" => {
                fresh = args
                    .next()
                    .ok_or_else(|| anyhow!("--fresh needs a number"))?
                    .parse()?
            }
            s if s.starts_with("--") => bail!("unknown option {s}"),
            path => dir = Some(PathBuf::from(path)),
        }
    }
    let dir = dir.ok_or_else(|| anyhow!("usage: null_control SESSION_DIR [--fresh N]"))?;
    let config = LearnConfig::from_toml_file(&dir.join("config.resolved.toml"))
        .map_err(|e| anyhow!(e))?
        .check()
        .map_err(|e| anyhow!(e))?;
    let column = if config.success.is_planned() {
        "exploration_success_rate"
    } else {
        "exploration_lift_success_rate"
    };
    let rates = exploration_rates(&dir, column)?;
    let scene = load_scene(&config).map_err(|e| anyhow!(e))?;
    let policy = initial_policy(&config, &scene).map_err(|e| anyhow!(e))?;
    let inner = GraspTask::with_eval_offsets(
        scene,
        policy.clone(),
        config.position_distribution().map_err(|e| anyhow!(e))?,
        vec![
            ObjectOffset {
                dx: 0.0,
                dy: 0.0,
                yaw: 0.0
            };
            config.eval_positions
        ],
    )?
    .with_success(config.success);
    let task = NullTask { inner, rates };
    let optimizer = initial_optimizer(&config, &policy).map_err(|e| anyhow!(e))?;
    let structure = policy_structure(&policy).map_err(|e| anyhow!(e))?;
    let mut runner = Runner::new(&task, optimizer)
        .policy_structure(structure)
        .max_updates(config.updates);
    runner.run()?;
    let mut last = policy.clone();
    last.set_params(runner.optimizer().mean())?;
    let learned_path = dir.join("policy_final.json");
    let learned = std::fs::read_to_string(&learned_path)
        .with_context(|| learned_path.display().to_string())?;
    let learned = GraspPolicy::from_json(&learned)?;
    let check = fresh_check(&config, &policy, &last, fresh).map_err(|e| anyhow!(e))?;
    let real = fresh_check(&config, &policy, &learned, fresh).map_err(|e| anyhow!(e))?;
    let (i, f) = check.rates(config.success);
    let (_, l) = real.rates(config.success);
    let (b, c) = check.discordant();
    println!(
        "session,updates,initial_fresh,learned_fresh,null_fresh,null_only_initial,null_only_null,null_mcnemar_p"
    );
    println!(
        "{},{},{i:.2},{l:.2},{f:.2},{b},{c},{:.4}",
        dir.file_name()
            .map(|n| n.to_string_lossy())
            .unwrap_or_default(),
        config.updates,
        check.p_value()
    );
    Ok(())
}
