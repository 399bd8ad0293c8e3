//! `pi2grasp eval`: a saved policy on object positions drawn from a distribution.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;
use serde::Serialize;

use pi2grasp::grasp::{GraspPolicy, PositionDistribution, UncertaintySpec};
use pi2grasp::report::lock::OutputLock;
use pi2grasp::report::{read_text_limited, write_atomic, TEXT_LIMIT};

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
    /// A TOML file whose `[uncertainty]` table (as in a `learn` configuration, e.g. a session's
    /// config.resolved.toml) gives the distribution instead of α and σ: a Gaussian, a mixture, position +
    /// yaw, or a uniform rectangle.
    #[arg(long, conflicts_with_all = ["alpha_deg", "sigma_major_cm", "sigma_minor_cm"])]
    pub uncertainty: Option<PathBuf>,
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
    /// Replace an existing eval.csv, or write into a folder that holds other files.
    #[arg(long)]
    pub force: bool,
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
    object_yaw_deg: f64,
}

/// The distribution of `--uncertainty FILE`: its `[uncertainty]` table.
fn uncertainty_from(path: &std::path::Path) -> Result<Box<dyn PositionDistribution>> {
    let text = read_text_limited(path, TEXT_LIMIT)
        .with_context(|| format!("reading --uncertainty {}", path.display()))?;
    let doc: toml::Table = toml::from_str(&text)
        .map_err(|e| anyhow::anyhow!("--uncertainty {}: not TOML: {e}", path.display()))?;
    let learn_keys = ["alpha_deg", "sigma_major_cm", "sigma_minor_cm"];
    let table = match doc.get("uncertainty") {
        Some(t) => t,
        // A learn configuration without the table (a paper-default session's config.resolved.toml): its
        // Gaussian, as the session learned on it.
        None if learn_keys.iter().any(|k| doc.contains_key(*k)) => {
            use pi2grasp::grasp::uncertainty::{
                PAPER_ALPHA_DEG, PAPER_SIGMA_MAJOR_CM, PAPER_SIGMA_MINOR_CM,
            };
            let get = |key: &str, default: f64| -> Result<f64> {
                match doc.get(key) {
                    None => Ok(default),
                    Some(v) => v.as_float().or(v.as_integer().map(|i| i as f64)).ok_or_else(|| {
                        anyhow::anyhow!("--uncertainty {}: {key} = {v}: expected a number", path.display())
                    }),
                }
            };
            return Ok(Box::new(super::gaussian_from_args(
                get("alpha_deg", PAPER_ALPHA_DEG)?,
                get("sigma_major_cm", PAPER_SIGMA_MAJOR_CM)?,
                get("sigma_minor_cm", PAPER_SIGMA_MINOR_CM)?,
            )?));
        }
        None => bail!(
            "--uncertainty {}: no [uncertainty] table (kind = \"gaussian\" | \"mixture\" | \"pose\" | \"uniform\") \
             and no alpha_deg / sigma_major_cm / sigma_minor_cm of a learn configuration",
            path.display()
        ),
    };
    let spec: UncertaintySpec = table
        .clone()
        .try_into()
        .map_err(|e| anyhow::anyhow!("--uncertainty {}: [uncertainty]: {e}", path.display()))?;
    let built = spec
        .build()
        .map_err(|e| anyhow::anyhow!("--uncertainty {}: {e}", path.display()))?;
    Ok(built.distribution)
}

/// Runs it.
pub fn run(a: EvalArgs) -> Result<()> {
    if !(1..=1_000_000).contains(&a.trials) {
        bail!(
            "--trials = {}: expected an integer in 1..=1000000",
            a.trials
        );
    }
    let dist: Box<dyn PositionDistribution> = match &a.uncertainty {
        Some(path) => uncertainty_from(path)?,
        None => Box::new(super::gaussian_from_args(
            a.alpha_deg,
            a.sigma_major_cm,
            a.sigma_minor_cm,
        )?),
    };
    if a.out.exists() && !a.out.is_dir() {
        bail!("--out {}: exists and is not a folder", a.out.display());
    }
    let text = read_text_limited(&a.policy, TEXT_LIMIT).context("reading the policy")?;
    let policy = GraspPolicy::from_json(&text)
        .map_err(|e| anyhow::anyhow!("policy {}: {e}", a.policy.display()))?;
    let scene = policy
        .grasp
        .scene(a.model.as_deref())
        .with_context(|| format!("the scene of policy {}", a.policy.display()))?;
    // Locked for the whole run, checked before any trial runs.
    let lock = OutputLock::acquire(&a.out, 0)?;
    super::note_swept(&lock);
    super::check_out_folder(&a.out, "eval", &["eval.csv"], a.force)?;
    let nominal = scene.object_nominal.translation.vector;
    let bar = super::conventions::progress_bar(
        a.trials as u64,
        "{bar:30} trial {pos}/{len} [{elapsed} < {eta}]",
    );
    let trials = pi2grasp::grasp::evaluate(&policy, scene, dist, a.trials, a.seed, || bar.inc(1))?;
    bar.finish_and_clear();
    let mut w = csv::Writer::from_writer(Vec::new());
    for (i, t) in trials.iter().enumerate() {
        let o = &t.outcome;
        w.serialize(Row {
            trial: i,
            object_x: nominal.x + o.object_dx,
            object_y: nominal.y + o.object_dy,
            success: o.success,
            relative_error_mm: o.relative_error_mm,
            lift: o.lift,
            fault: pi2grasp::grasp::Fault::text_of(&o.fault),
            object_yaw_deg: t.offset.yaw.to_degrees(),
        })?;
    }
    let path = a.out.join("eval.csv");
    let bytes = w
        .into_inner()
        .with_context(|| format!("writing {}", path.display()))?;
    write_atomic(&path, &bytes)?;
    drop(lock);
    let n = trials.len() as f64;
    let s = trials.iter().filter(|t| t.outcome.success).count() as f64 / n;
    let l = trials.iter().filter(|t| t.outcome.lift).count() as f64 / n;
    println!(
        "success rate {s:.3} (3 mm criterion), lift success rate {l:.3} (pick-up: lifted and held), {} trials -> {}",
        trials.len(),
        path.display()
    );
    Ok(())
}
