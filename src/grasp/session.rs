//! A learning session on disk (the paper's protocol, Sec. IV–V): configuration, initial policy, one PI²
//! update after another with a noise-free evaluation on E fixed positions, the learning curve, a checkpoint
//! after every update, and the final policy. A session folder holds:
//!
//! | file | what |
//! |---|---|
//! | `config.resolved.toml` | every setting, defaults filled in |
//! | `policy_initial.json`, `policy_final.json` | the DMP before and after learning (loadable by `eval`) |
//! | `learning_curve.csv` | one row per update: a pure function of the configuration and seed |
//! | `learning_curve.png` | the same, drawn |
//! | `evaluation.csv` | every evaluation roll-out of every update: which of the E positions succeed |
//! | `checkpoint.json` | the whole optimiser state and the curve so far; `--resume` continues from it |
//!
//! Every file is written atomically; the checkpoint carries a format tag and a checksum of its payload, so a
//! truncated or edited one is refused rather than half-loaded.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::definition::GraspDefinition;
use super::exploration::{calibrate, NoiseTargets};
use super::policy::{GraspPolicy, Timing, PALM_GOAL_XY};
use super::task::{with_measured_reference, GraspOutcome, GraspTask};
use super::uncertainty::RotatedGaussian;
use crate::dmp::{DmpParams, ParamSelection};
use crate::optim::{
    Covariance, CovarianceUpdate, Optimizer, OptimizerConfig, Runner, StopReason, TiePolicy,
    UpdateReport,
};
use crate::report::write_atomic;
use crate::scene::{models_dir, Scene};

/// Everything a learning session depends on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearnConfig {
    /// Scene MJCF file.
    pub model: PathBuf,
    /// Object: `cylinder` (the scene `model`), or a name (`h-shape`, `t-shape`) or MJCF path of an object
    /// file, whose scene is generated around it (`model` is then not used).
    pub object: String,
    /// A grasp definition JSON file (one definition, or the planner's ranked list: see `grasp_rank`).
    pub grasp: Option<PathBuf>,
    /// Which of the planner's grasps to learn from (1 = best). Default: the planner's best for objects other
    /// than the cylinder; for the cylinder, the hand-made power grasp unless a rank is given.
    pub grasp_rank: Option<usize>,
    /// Orientation of the uncertainty's major axis about z, degrees.
    pub alpha_deg: f64,
    /// Standard deviation along the major axis, cm.
    pub sigma_major_cm: f64,
    /// Standard deviation along the minor axis, cm.
    pub sigma_minor_cm: f64,
    /// PI² updates.
    pub updates: usize,
    /// Exploration roll-outs per update (K).
    pub rollouts: usize,
    /// Noise-free evaluation positions (E), sampled once per session.
    pub eval_positions: usize,
    /// Master seed.
    pub seed: u64,
    /// Movement timing.
    pub timing: Timing,
    /// DMP constants (α_z, β_z, α_x, basis functions per dimension, ...).
    pub dmp: DmpParams,
    /// The parameters PI² varies: `shape` (θ only, as the paper states), `shape_and_goal`, or
    /// `{ shape_and_goals = [dims] }` (θ and the listed goal entries). Default: θ and the palm's goal x, y.
    pub parameters: ParamSelection,
    /// Exploration noise targets (mean maximum deviation per group).
    pub noise: NoiseTargets,
    /// The update rule and its settings (`n_rollouts` is taken from `rollouts`).
    pub optimizer: OptimizerConfig,
}

impl Default for LearnConfig {
    /// The paper's protocol: α = 45°, σ 5 × 0.5 cm, K = 20, E = 20, 30 updates, PI² with h = 10, noise
    /// calibrated to 1.4 cm / 0.5° / 6.4°. Ties (all K roll-outs succeed, or all fail) skip the update rather
    /// than take the reference implementation's uniform average, which with a boolean cost is a random step of
    /// size σ/√K (algorithms.md).
    ///
    /// Two choices go beyond the paper, because with θ alone learning does not move the success rate here
    /// (results/README.md): PI² also varies the palm's goal x, y — the table plane, since the object's height
    /// is known (Sec. IV; Fig. 6 moves the same two goal entries) — so that the pose in which the hand closes
    /// can move by centimetres (with the phase-gated forcing term, θ noise moves it 3–4 mm), explored at a
    /// mean shift of 2.8 cm (`noise.goal`, see [`NoiseTargets::default`]), as the authors' own follow-ups
    /// on this task learn goals beside shapes (Stulp, Theodorou, Kalakrishnan, Pastor, Righetti, Schaal,
    /// *Learning motion primitive goals for robust manipulation*, IROS 2011; Stulp, Theodorou, Schaal,
    /// *Reinforcement learning with sequences of motion primitives for robust manipulation*, IEEE T-RO
    /// 28(6), 2012); and the exploration covariance
    /// adapts (PI²-CMA, Stulp & Sigaud 2012: diagonal, rate 0.5, never below half the
    /// calibrated variances). The paper's literal set-up (θ only, constant covariance, the spring of the
    /// PI² release the paper links) is the `[learn]` table of `experiments/fig3_literal.toml`.
    fn default() -> Self {
        LearnConfig {
            model: models_dir().join("scene_cylinder.xml"),
            object: "cylinder".into(),
            grasp: None,
            grasp_rank: None,
            alpha_deg: 45.0,
            sigma_major_cm: 5.0,
            sigma_minor_cm: 0.5,
            updates: 30,
            rollouts: 20,
            eval_positions: 20,
            seed: 1,
            timing: Timing::default(),
            dmp: DmpParams::default(),
            parameters: ParamSelection::ShapeAndGoals(PALM_GOAL_XY),
            noise: NoiseTargets::default(),
            optimizer: OptimizerConfig {
                ties: TiePolicy::Skip,
                covariance: CovarianceUpdate::Adaptation {
                    learning_rate: 0.5,
                    lower_bound: 0.5,
                    diagonal_only: true,
                },
                ..OptimizerConfig::default()
            },
        }
    }
}

impl LearnConfig {
    /// Checks every setting, naming the option and its accepted range.
    pub fn check(&self) -> Result<(), String> {
        if !(self.alpha_deg.is_finite() && self.alpha_deg.abs() <= 360.0) {
            return Err(format!(
                "alpha-deg = {}: expected a finite angle in [-360, 360] degrees",
                self.alpha_deg
            ));
        }
        for (name, v) in [
            ("sigma-major-cm", self.sigma_major_cm),
            ("sigma-minor-cm", self.sigma_minor_cm),
        ] {
            if !(v.is_finite() && (0.0..=50.0).contains(&v)) {
                return Err(format!(
                    "{name} = {v}: expected a finite standard deviation in [0, 50] cm"
                ));
            }
        }
        self.parameters
            .check(super::policy::N_DIMS)
            .map_err(|e| format!("parameters: {e}"))?;
        if !(1..=10_000).contains(&self.updates) {
            return Err(format!(
                "updates = {}: expected an integer in 1..=10000",
                self.updates
            ));
        }
        if !(2..=10_000).contains(&self.rollouts) {
            return Err(format!(
                "rollouts = {}: expected an integer in 2..=10000 (K >= 2)",
                self.rollouts
            ));
        }
        if !(1..=100_000).contains(&self.eval_positions) {
            return Err(format!(
                "eval-positions = {}: expected an integer in 1..=100000",
                self.eval_positions
            ));
        }
        for (name, v) in [
            ("noise.position", self.noise.position),
            ("noise.orientation", self.noise.orientation),
            ("noise.hand", self.noise.hand),
            ("noise.goal", self.noise.goal),
        ] {
            if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                return Err(format!("{name} = {v}: expected a finite number in [0, 1]"));
            }
        }
        if self.grasp_rank == Some(0) {
            return Err("grasp-rank = 0: expected a rank of 1 or more (1 = best)".into());
        }
        self.timing.check()?;
        self.dmp.check().map_err(|e| format!("dmp.{e}"))?;
        let mut o = self.optimizer;
        o.n_rollouts = self.rollouts;
        o.check().map_err(|e| format!("optimizer.{e}"))?;
        Ok(())
    }

    /// Reads a TOML configuration (unknown keys are errors).
    pub fn from_toml_file(path: &Path) -> Result<LearnConfig, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read config {}: {e}", path.display()))?;
        toml::from_str(&text).map_err(|e| format!("config {}: {e}", path.display()))
    }

    /// The uncertainty distribution.
    pub fn distribution(&self) -> Result<RotatedGaussian, String> {
        RotatedGaussian::new(
            self.sigma_major_cm / 100.0,
            self.sigma_minor_cm / 100.0,
            self.alpha_deg.to_radians(),
        )
        .map_err(|e| e.to_string())
    }
}

/// One row of `learning_curve.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveRow {
    /// Updates applied (0 = before learning).
    pub update: usize,
    /// Cumulative exploration roll-outs.
    pub rollouts: usize,
    /// Noise-free evaluation success rate (the paper's learning curve).
    pub success_rate: f64,
    /// Success rate of this update's exploration roll-outs (empty for update 0).
    pub exploration_success_rate: Option<f64>,
    /// Noise-free evaluation: the object stayed in the hand through the lift.
    pub lift_success_rate: f64,
    /// Mean distance from the planned place in the palm over the evaluation, mm (finite roll-outs only).
    pub mean_error_mm: f64,
    /// Roll-outs of this update (exploration and evaluation) that faulted (IK, MuJoCo error, instability).
    pub faulted_rollouts: usize,
}

impl CurveRow {
    fn from_report(r: &UpdateReport<GraspOutcome>) -> CurveRow {
        let rate = |xs: &[&GraspOutcome], f: fn(&GraspOutcome) -> bool| {
            xs.iter().filter(|o| f(o)).count() as f64 / xs.len().max(1) as f64
        };
        let eval: Vec<&GraspOutcome> = r.evaluation.iter().map(|x| &x.outcome).collect();
        let expl: Vec<&GraspOutcome> = r.exploration.iter().map(|x| &x.outcome).collect();
        let errs: Vec<f64> = eval
            .iter()
            .map(|o| o.relative_error_mm)
            .filter(|e| e.is_finite())
            .collect();
        CurveRow {
            update: r.update,
            rollouts: r.n_rollouts,
            success_rate: rate(&eval, |o| o.success),
            exploration_success_rate: (!expl.is_empty()).then(|| rate(&expl, |o| o.success)),
            lift_success_rate: rate(&eval, |o| o.lift),
            mean_error_mm: if errs.is_empty() {
                f64::NAN
            } else {
                errs.iter().sum::<f64>() / errs.len() as f64
            },
            faulted_rollouts: eval
                .iter()
                .chain(&expl)
                .filter(|o| o.fault.is_some())
                .count(),
        }
    }
}

/// One row of `evaluation.csv`: one noise-free evaluation roll-out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvaluationRow {
    /// Updates applied to the evaluated mean (0 = before learning).
    pub update: usize,
    /// Index of the evaluation position (the same E positions in every update).
    pub position: usize,
    /// Object position on the table (world x), m.
    pub object_x: f64,
    /// Object position on the table (world y), m.
    pub object_y: f64,
    /// The paper's 3 mm criterion.
    pub success: bool,
    /// Distance from the planned place in the palm after closing, mm (NaN if the roll-out faulted).
    pub relative_error_mm: f64,
    /// The object stayed in the hand through the lift.
    pub lift: bool,
    /// Why the roll-out faulted (empty if it did not).
    pub fault: String,
}

impl EvaluationRow {
    fn from_report(r: &UpdateReport<GraspOutcome>, nominal: [f64; 2]) -> Vec<EvaluationRow> {
        r.evaluation
            .iter()
            .map(|e| EvaluationRow {
                update: r.update,
                position: e.index,
                object_x: nominal[0] + e.outcome.object_dx,
                object_y: nominal[1] + e.outcome.object_dy,
                success: e.outcome.success,
                relative_error_mm: e.outcome.relative_error_mm,
                lift: e.outcome.lift,
                fault: e.outcome.fault.clone().unwrap_or_default(),
            })
            .collect()
    }
}

/// The `format` tag of checkpoints.
pub const CHECKPOINT_FORMAT: &str = "pi2grasp-checkpoint-v2";

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Checkpoint {
    format: String,
    /// FNV-1a 64 of `payload`, hex.
    checksum: String,
    /// The serialised [`CheckpointPayload`] (a JSON string).
    payload: String,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckpointPayload {
    optimizer: Optimizer,
    rows: Vec<CurveRow>,
    evaluations: Vec<EvaluationRow>,
}

fn fnv1a(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The files a session writes (anything else in its folder is someone else's).
pub const SESSION_FILES: [&str; 7] = [
    "config.resolved.toml",
    "policy_initial.json",
    "policy_final.json",
    "learning_curve.csv",
    "learning_curve.png",
    "evaluation.csv",
    "checkpoint.json",
];

/// How a session ended.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionSummary {
    /// The learning curve.
    pub rows: Vec<CurveRow>,
    /// Why the loop stopped.
    pub stop: StopReason,
    /// The session folder.
    pub dir: PathBuf,
}

fn csv_of<R: Serialize>(rows: &[R]) -> Result<Vec<u8>, String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| e.to_string())?;
    }
    w.into_inner().map_err(|e| e.to_string())
}

fn save_checkpoint(
    dir: &Path,
    optimizer: &Optimizer,
    rows: &[CurveRow],
    evaluations: &[EvaluationRow],
) -> Result<(), String> {
    let payload = serde_json::to_string(&CheckpointPayload {
        optimizer: optimizer.clone(),
        rows: rows.to_vec(),
        evaluations: evaluations.to_vec(),
    })
    .map_err(|e| e.to_string())?;
    let ck = Checkpoint {
        format: CHECKPOINT_FORMAT.into(),
        checksum: fnv1a(payload.as_bytes()),
        payload,
    };
    let text = serde_json::to_string(&ck).map_err(|e| e.to_string())?;
    write_atomic(&dir.join("checkpoint.json"), text.as_bytes())
        .map_err(|e| format!("writing checkpoint: {e}"))
}

type Restored = (Optimizer, Vec<CurveRow>, Vec<EvaluationRow>);

fn load_checkpoint(dir: &Path) -> Result<Restored, String> {
    let path = dir.join("checkpoint.json");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let ck: Checkpoint = serde_json::from_str(&text)
        .map_err(|e| format!("{} is not a valid checkpoint: {e}", path.display()))?;
    if ck.format != CHECKPOINT_FORMAT {
        return Err(format!(
            "{}: unknown checkpoint format '{}'",
            path.display(),
            ck.format
        ));
    }
    if fnv1a(ck.payload.as_bytes()) != ck.checksum {
        return Err(format!(
            "{}: checksum mismatch, the checkpoint is corrupted",
            path.display()
        ));
    }
    let p: CheckpointPayload = serde_json::from_str(&ck.payload)
        .map_err(|e| format!("{}: bad checkpoint payload: {e}", path.display()))?;
    Ok((p.optimizer, p.rows, p.evaluations))
}

/// Refuses an output folder holding files that are not a session's, unless `force`.
pub fn check_output_dir(dir: &Path, force: bool) -> Result<(), String> {
    if !dir.exists() {
        return Ok(());
    }
    if !dir.is_dir() {
        return Err(format!(
            "output path {} exists and is not a folder",
            dir.display()
        ));
    }
    let entries =
        std::fs::read_dir(dir).map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
    let foreign: Vec<String> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !SESSION_FILES.contains(&n.as_str()) && !n.starts_with('.'))
        .collect();
    if !foreign.is_empty() && !force {
        return Err(format!(
            "output folder {} holds files that are not a pi2grasp session's ({}); choose another --out or pass --force",
            dir.display(),
            foreign.join(", ")
        ));
    }
    if dir.join("checkpoint.json").exists() && !force {
        return Err(format!(
            "output folder {} already holds a session; continue it with --resume {} or pass --force to start over",
            dir.display(),
            dir.display()
        ));
    }
    Ok(())
}

fn uses_scene_file(config: &LearnConfig) -> bool {
    config.object == "cylinder" && config.grasp_rank.is_none()
}

/// The scene of a configuration: the `model` file for the cylinder, else a scene generated around the
/// object file (see [`crate::planner::objects`]).
pub fn load_scene(config: &LearnConfig) -> Result<Scene, String> {
    if uses_scene_file(config) {
        Scene::load(&config.model).map_err(|e| e.to_string())
    } else {
        crate::planner::load_object_scene(&config.object)
            .map(|o| o.scene)
            .map_err(|e| e.to_string())
    }
}

/// Builds the initial policy of a configuration: the grasp (file or hand-made, its reference measured by
/// closing the hand at the planned pose), the two-phase minimum-jerk DMP.
pub fn initial_policy(config: &LearnConfig, scene: &Scene) -> Result<GraspPolicy, String> {
    let rank = config.grasp_rank.unwrap_or(1);
    let grasp = match &config.grasp {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| format!("cannot read grasp {}: {e}", path.display()))?;
            match serde_json::from_str::<GraspDefinition>(&text) {
                Ok(g) => g,
                Err(_) => {
                    let list =
                        crate::planner::search::load_grasps(path).map_err(|e| e.to_string())?;
                    crate::planner::search::select_rank(&list, rank)
                        .map_err(|e| e.to_string())?
                        .clone()
                }
            }
        }
        None if uses_scene_file(config) => GraspDefinition::cylinder_power_grasp(),
        None => {
            let (_, list) = crate::planner::search::plan_object(
                &config.object,
                &crate::planner::search::PlannerConfig::default(),
            )
            .map_err(|e| e.to_string())?;
            crate::planner::search::select_rank(&list, rank)
                .map_err(|e| e.to_string())?
                .clone()
        }
    };
    if !grasp.palm_in_object.is_valid() {
        return Err("grasp pose is not finite".into());
    }
    let grasp = with_measured_reference(scene, &grasp, config.timing.duration / 2.0)?;
    let mut policy =
        GraspPolicy::initial_with(&grasp, &scene.object_nominal, config.timing, config.dmp)?;
    policy.parameters = config.parameters;
    Ok(policy)
}

/// Runs (or, with `resume`, continues) a session in `dir`, calling `progress` after every update.
pub fn run_session(
    config: &LearnConfig,
    dir: &Path,
    resume: bool,
    stop: Arc<AtomicBool>,
    mut progress: impl FnMut(&CurveRow),
) -> Result<SessionSummary, String> {
    config.check()?;
    let scene = load_scene(config)?;
    // A session killed before its first checkpoint resumes by starting again (from the same folder's config).
    let resume = resume && dir.join("checkpoint.json").exists();
    let (policy, optimizer, mut rows, mut evaluations) = if resume {
        let text = std::fs::read_to_string(dir.join("policy_initial.json")).map_err(|e| {
            format!(
                "cannot read {}: {e}",
                dir.join("policy_initial.json").display()
            )
        })?;
        let policy = GraspPolicy::from_json(&text)?;
        let (optimizer, rows, evaluations) = load_checkpoint(dir)?;
        (policy, optimizer, rows, evaluations)
    } else {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let policy = initial_policy(config, &scene)?;
        let (_, sigmas) = calibrate(&policy, &config.noise, 100, config.seed)?;
        let mut oc = config.optimizer;
        oc.n_rollouts = config.rollouts;
        let cov = Covariance::from_std_devs(&sigmas).map_err(|e| e.to_string())?;
        let optimizer =
            Optimizer::new(oc, policy.params(), cov, config.seed).map_err(|e| e.to_string())?;
        let toml = toml::to_string_pretty(config).map_err(|e| e.to_string())?;
        write_atomic(&dir.join("config.resolved.toml"), toml.as_bytes())
            .map_err(|e| e.to_string())?;
        write_atomic(
            &dir.join("policy_initial.json"),
            policy.to_json()?.as_bytes(),
        )
        .map_err(|e| e.to_string())?;
        (policy, optimizer, Vec::new(), Vec::new())
    };
    let nominal = scene.object_nominal.translation.vector;
    let nominal = [nominal.x, nominal.y];
    let n_steps = policy.trajectory(&policy.params())?.ys.nrows();
    let structure = policy
        .dmp
        .policy_structure(policy.parameters, policy.timing.plan_dt, n_steps)
        .map_err(|e| e.to_string())?;
    let task = GraspTask::new(
        scene,
        policy.clone(),
        Box::new(config.distribution()?),
        config.eval_positions,
        config.seed,
    )
    .map_err(|e| e.to_string())?;

    let mut io_error: Option<String> = None;
    let stop_reason;
    let final_mean;
    {
        let rows_ref = &mut rows;
        let evals_ref = &mut evaluations;
        let io_ref = &mut io_error;
        let observer = |r: &UpdateReport<GraspOutcome>,
                        o: &Optimizer|
         -> Result<(), crate::optim::ObserverError> {
            let row = CurveRow::from_report(r);
            rows_ref.retain(|x| x.update < row.update);
            rows_ref.push(row.clone());
            evals_ref.retain(|x| x.update < row.update);
            evals_ref.extend(EvaluationRow::from_report(r, nominal));
            let write = |name: &str, bytes: Vec<u8>| {
                write_atomic(&dir.join(name), &bytes).map_err(|e| e.to_string())
            };
            let result = csv_of(rows_ref)
                .and_then(|bytes| write("learning_curve.csv", bytes))
                .and_then(|_| csv_of(evals_ref))
                .and_then(|bytes| write("evaluation.csv", bytes))
                .and_then(|_| save_checkpoint(dir, o, rows_ref, evals_ref));
            if let Err(e) = result {
                *io_ref = Some(e.clone());
                return Err(e.into());
            }
            progress(&row);
            Ok(())
        };
        let mut runner = Runner::new(&task, optimizer)
            .policy_structure(structure)
            .max_updates(config.updates)
            .stop_flag(stop)
            .observer(observer);
        let result = runner.run();
        final_mean = runner.optimizer().mean().to_vec();
        drop(runner);
        stop_reason = result.map_err(|e| io_error.clone().unwrap_or_else(|| e.to_string()))?;
    }
    if stop_reason != StopReason::Stopped {
        let mut final_policy = policy.clone();
        final_policy.set_params(&final_mean)?;
        write_atomic(
            &dir.join("policy_final.json"),
            final_policy.to_json()?.as_bytes(),
        )
        .map_err(|e| e.to_string())?;
        draw_curve(dir, &rows, config)?;
    }
    Ok(SessionSummary {
        rows,
        stop: stop_reason,
        dir: dir.to_path_buf(),
    })
}

/// Draws `learning_curve.png` from the curve rows.
pub fn draw_curve(dir: &Path, rows: &[CurveRow], config: &LearnConfig) -> Result<(), String> {
    use crate::report::plot::{line_plot, Series};
    let series = vec![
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
    let title = format!(
        "PI2 learning, alpha = {} deg, sigma {} x {} cm, seed {}",
        config.alpha_deg, config.sigma_major_cm, config.sigma_minor_cm, config.seed
    );
    line_plot(
        &dir.join("learning_curve.png"),
        &title,
        "update",
        "success rate",
        (0.0, 1.02),
        &series,
    )
}
