//! `pi2grasp eval`: a saved policy on object positions drawn from a distribution.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use pi2grasp::grasp::{GraspPolicy, GraspTask, PositionDistribution, RotatedGaussian};
use pi2grasp::report::write_atomic;

/// Options of `pi2grasp eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// A policy file (policy_initial.json or policy_final.json of a session).
    #[arg(long)]
    pub policy: PathBuf,
    /// Scene MJCF file (default: the scene of the policy's own object, as `learn` built it); it must hold
    /// the policy's object.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Orientation α of the major axis, degrees.
    #[arg(long, default_value_t = 45.0, allow_negative_numbers = true)]
    pub alpha_deg: f64,
    /// σ along the major axis, cm.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    pub sigma_major_cm: f64,
    /// σ along the minor axis, cm.
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub sigma_minor_cm: f64,
    /// Number of trials.
    #[arg(long, default_value_t = 100)]
    pub trials: usize,
    /// Seed of the trial positions.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder for eval.csv.
    #[arg(long, default_value = "results/eval")]
    pub out: PathBuf,
}

#[derive(Serialize)]
struct Row {
    trial: usize,
    object_x: f64,
    object_y: f64,
    success: bool,
    relative_error_mm: f64,
    lift: bool,
    fault: String,
}

/// Runs it.
pub fn run(a: EvalArgs) -> Result<()> {
    if !(1..=1_000_000).contains(&a.trials) {
        bail!(
            "--trials = {}: expected an integer in 1..=1000000",
            a.trials
        );
    }
    for (name, v) in [
        ("--sigma-major-cm", a.sigma_major_cm),
        ("--sigma-minor-cm", a.sigma_minor_cm),
    ] {
        if !(v.is_finite() && (0.0..=50.0).contains(&v)) {
            bail!("{name} = {v}: expected a finite standard deviation in [0, 50] cm");
        }
    }
    if !(a.alpha_deg.is_finite() && a.alpha_deg.abs() <= 360.0) {
        bail!(
            "--alpha-deg = {}: expected a finite angle in [-360, 360]",
            a.alpha_deg
        );
    }
    let text = std::fs::read_to_string(&a.policy)
        .with_context(|| format!("reading policy {}", a.policy.display()))?;
    let policy = GraspPolicy::from_json(&text)
        .map_err(|e| anyhow::anyhow!("policy {}: {e}", a.policy.display()))?;
    let scene = pi2grasp::planner::policy_scene(&policy.grasp, a.model.as_deref())
        .with_context(|| format!("the scene of policy {}", a.policy.display()))?;
    let dist = RotatedGaussian::new(
        a.sigma_major_cm / 100.0,
        a.sigma_minor_cm / 100.0,
        a.alpha_deg.to_radians(),
    )?;
    let mut rng = ChaCha8Rng::seed_from_u64(a.seed);
    let offsets: Vec<_> = (0..a.trials).map(|_| dist.sample(&mut rng)).collect();
    let nominal = scene.object_nominal.translation.vector;
    let task =
        GraspTask::with_eval_offsets(scene, policy.clone(), Box::new(dist), offsets.clone())?;
    let theta = policy.params();
    let outcomes: Vec<_> = offsets.par_iter().map(|o| task.run(&theta, o)).collect();
    let mut w = csv::Writer::from_writer(Vec::new());
    for (i, o) in outcomes.iter().enumerate() {
        w.serialize(Row {
            trial: i,
            object_x: nominal.x + o.object_dx,
            object_y: nominal.y + o.object_dy,
            success: o.success,
            relative_error_mm: o.relative_error_mm,
            lift: o.lift,
            fault: o.fault.clone().unwrap_or_default(),
        })?;
    }
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let path = a.out.join("eval.csv");
    write_atomic(&path, &w.into_inner()?).with_context(|| format!("writing {}", path.display()))?;
    let n = outcomes.len() as f64;
    let s = outcomes.iter().filter(|o| o.success).count() as f64 / n;
    let l = outcomes.iter().filter(|o| o.lift).count() as f64 / n;
    println!(
        "success rate {s:.3} (3 mm criterion), lift success rate {l:.3}, {} trials -> {}",
        outcomes.len(),
        path.display()
    );
    Ok(())
}
