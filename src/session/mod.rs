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
//! | `rollouts/update_<u>.csv` | every exploration roll-out of update u: θ, outcome, cost, weight ([`rollouts`]; `pi2grasp rescore` replays them) |
//!
//! Every file is written atomically; the checkpoint carries a format tag and a checksum of its payload, so a
//! truncated or edited one is refused rather than half-loaded. It is bound to its session: it holds the
//! digest of the resolved configuration (FNV-1a 64 of its TOML text, so every setting, including ones added
//! later, is covered; all but `updates`, which may be raised to extend a session) and of
//! `policy_initial.json`, and `--resume` refuses it, naming both sides, when the folder's files disagree. On loading it is also checked for internal consistency
//! (update numbers, roll-out counts, rows per update, parameter dimension), since a hand-edited checkpoint
//! can carry a recomputed checksum. Non-finite numbers (the NaN error of a faulted roll-out) are written as
//! the JSON strings `"NaN"`, `"inf"`, `"-inf"` ([`crate::report::json`]) and read back exactly; the CSV files
//! write them as `NaN`, `inf`, `-inf`. Input files are read with a size limit
//! ([`crate::report::TEXT_LIMIT`]).

pub mod rescore;
pub mod rollouts;

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::dmp::{DmpParams, ParamSelection};
use crate::grasp::definition::GraspDefinition;
use crate::grasp::exploration::{calibrate, NoiseTargets};
use crate::grasp::policy::{GraspPolicy, Timing, PALM_GOAL_XY};
use crate::grasp::task::{with_measured_reference, GraspOutcome, GraspTask};
use crate::grasp::uncertainty::{PositionDistribution, RotatedGaussian, UncertaintySpec};
use crate::optim::{
    Covariance, CovarianceUpdate, Optimizer, OptimizerConfig, Runner, StopReason, TiePolicy,
    UpdateReport,
};
use crate::report::write_atomic;
use crate::scene::embedded::EmbeddedObject;
use crate::scene::objects::ObjectId;
use crate::scene::{models_dir, Scene};

/// Which preshape the reach holds (see [`LearnConfig::preshape`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Preshape {
    /// The grasp definition's own preshape.
    #[default]
    Grasp,
    /// The planner's close preshape for the grasp ([`crate::planner::search::close_preshape`]).
    Planner,
}

impl Preshape {
    fn is_grasp(&self) -> bool {
        *self == Preshape::Grasp
    }
}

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
    /// DMP constants (α_z, β_z, α_x, basis functions per dimension, the gate of the forcing term, ...).
    pub dmp: DmpParams,
    /// The hand's preshape during the reach: the grasp's own (`"grasp"`, default) or the planner's close
    /// preshape for that grasp (`"planner"`: each finger 1 cm clear of the object along the reach, as
    /// GraspIt!'s preshape "moves very closely past the object"; [`crate::planner::search::close_preshape`]).
    #[serde(skip_serializing_if = "Preshape::is_grasp")]
    pub preshape: Preshape,
    /// The parameters PI² varies: `shape` (θ only, as the paper states), `shape_and_goal`, or
    /// `{ shape_and_goals = [dims] }` (θ and the listed goal entries). Default: θ and the palm's goal x, y.
    pub parameters: ParamSelection,
    /// Exploration noise targets (mean maximum deviation per group).
    pub noise: NoiseTargets,
    /// The update rule and its settings (`n_rollouts` is taken from `rollouts`).
    pub optimizer: OptimizerConfig,
    /// Another distribution of the object's pose than the paper's Gaussian (`[uncertainty] kind = "mixture"`,
    /// `"pose"`, `"uniform"` or `"gaussian"`: see [`UncertaintySpec`]). When given, it replaces `alpha_deg`,
    /// `sigma_major_cm` and `sigma_minor_cm`, which are then not used.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<UncertaintySpec>,
    /// The object itself when it is an object file rather than a shipped object (`object` is then its name):
    /// its MJCF text, meshes and digest ([`crate::scene::embedded`]), recorded when the session starts, so
    /// that the session resumes and its configuration runs again from any folder, also after the file moved
    /// or was deleted. Absent for shipped objects.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub object_file: Option<EmbeddedObject>,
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
            preshape: Preshape::Grasp,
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
            uncertainty: None,
            object_file: None,
        }
    }
}

impl LearnConfig {
    /// Checks every setting, naming the option and its accepted range.
    pub fn check(&self) -> Result<(), String> {
        if !crate::grasp::uncertainty::is_alpha_deg(self.alpha_deg) {
            return Err(format!(
                "alpha-deg = {}: expected a finite angle in [-360, 360] degrees",
                self.alpha_deg
            ));
        }
        for (name, v) in [
            ("sigma-major-cm", self.sigma_major_cm),
            ("sigma-minor-cm", self.sigma_minor_cm),
        ] {
            if !crate::grasp::uncertainty::is_sigma_cm(v) {
                return Err(format!(
                    "{name} = {v}: expected a finite standard deviation in [0, 50] cm"
                ));
            }
        }
        self.parameters
            .check(crate::grasp::policy::N_DIMS)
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
        if self.seed > i64::MAX as u64 {
            return Err(format!(
                "seed = {}: expected an integer in 0..={} (TOML's integer range: config.resolved.toml must hold it)",
                self.seed,
                i64::MAX
            ));
        }
        if self.grasp_rank == Some(0) {
            return Err("grasp-rank = 0: expected a rank of 1 or more (1 = best)".into());
        }
        if let Some(u) = &self.uncertainty {
            u.check()?;
        }
        if let Some(o) = &self.object_file {
            if o.name != self.object {
                return Err(format!(
                    "object = \"{}\" but [object_file] holds the object '{}': expected its name",
                    self.object, o.name
                ));
            }
            o.check().map_err(|e| format!("object_file: {e}"))?;
        }
        self.timing.check()?;
        self.dmp.check().map_err(|e| match e {
            crate::dmp::DmpError::InvalidParameter {
                field,
                value,
                expected,
            } => format!("dmp.{field} = {value}: expected {expected}"),
            other => format!("dmp: {other}"),
        })?;
        if self.uncertainty.is_some() {
            let paper = LearnConfig::default();
            for (name, v, default) in [
                ("alpha_deg", self.alpha_deg, paper.alpha_deg),
                ("sigma_major_cm", self.sigma_major_cm, paper.sigma_major_cm),
                ("sigma_minor_cm", self.sigma_minor_cm, paper.sigma_minor_cm),
            ] {
                if v != default {
                    return Err(format!(
                        "{name} = {v} beside an [uncertainty] table: the table gives the distribution and \
                         {name} would not be used; set it in the table (or drop the table)"
                    ));
                }
            }
        }
        self.check_n_rollouts()?;
        let mut o = self.optimizer;
        o.n_rollouts = self.rollouts;
        o.check().map_err(|e| {
            let key = match e.field {
                "n_rollouts" => "rollouts".to_string(),
                f => format!("optimizer.{f}"),
            };
            format!("{key} = {}: expected {}", e.value, e.expected)
        })?;
        Ok(())
    }

    /// `optimizer.n_rollouts` is not a setting of a session (K is `rollouts`): it may only hold the value
    /// earlier versions recorded (20, the optimiser's default) or `rollouts`' own.
    fn check_n_rollouts(&self) -> Result<(), String> {
        let n = self.optimizer.n_rollouts;
        if n != OptimizerConfig::default().n_rollouts && n != self.rollouts {
            return Err(format!(
                "optimizer.n_rollouts = {n}: K is set by `rollouts` (here {}) alone; remove \
                 optimizer.n_rollouts (earlier versions recorded 20 there, which is still read)",
                self.rollouts
            ));
        }
        Ok(())
    }

    /// Reads a TOML configuration (unknown keys are errors). `optimizer.n_rollouts`, which earlier versions
    /// recorded (always 20, beside the `rollouts` that was used), is read and checked
    /// ([`LearnConfig::check`]) but not kept: K is `rollouts`.
    pub fn from_toml_file(path: &Path) -> Result<LearnConfig, String> {
        let text = crate::report::read_text_limited(path, crate::report::TEXT_LIMIT)
            .map_err(|e| format!("config: {e}"))?;
        let mut c: LearnConfig =
            toml::from_str(&text).map_err(|e| format!("config {}: {e}", path.display()))?;
        c.check_n_rollouts()
            .map_err(|e| format!("config {}: {e}", path.display()))?;
        c.optimizer.n_rollouts = OptimizerConfig::default().n_rollouts;
        Ok(c)
    }

    /// The resolved configuration as `config.resolved.toml` holds it: every setting once, so without
    /// `optimizer.n_rollouts` (K is `rollouts`).
    pub fn to_toml(&self) -> Result<String, String> {
        let text = toml::to_string_pretty(self)
            .map_err(|e| format!("serialising the configuration: {e}"))?;
        Ok(without_optimizer_rollouts(&text))
    }

    /// The configuration with its object recorded as a session records it: an object file (not a shipped
    /// object) by its name and its embedded copy ([`LearnConfig::object_file`]); anything else unchanged.
    pub fn with_object_recorded(&self) -> Result<LearnConfig, String> {
        if self.object_file.is_some() || uses_scene_file(self) {
            return Ok(self.clone());
        }
        let (object, object_file) = crate::scene::objects::record_object(&self.object)
            .map_err(|e| format!("object: {e}"))?;
        Ok(LearnConfig {
            object,
            object_file,
            ..self.clone()
        })
    }

    /// The identity (name, digest) of the session's object.
    pub fn object_id(&self) -> ObjectId {
        if uses_scene_file(self) {
            ObjectId::of("cylinder", None)
        } else {
            ObjectId::of(&self.object, self.object_file.as_ref())
        }
    }

    /// The configuration's identity as a checkpoint records it: [`LearnConfig::to_toml`] of every setting
    /// but `updates`, which only says when to stop (a session may be extended by raising it, and the first
    /// N updates do not depend on it).
    fn identity_toml(&self) -> Result<String, String> {
        LearnConfig {
            updates: 0,
            ..self.clone()
        }
        .to_toml()
    }

    /// The digest that binds a checkpoint to this configuration: FNV-1a 64 of the TOML text of every
    /// setting but `updates` (new settings are covered as soon as they are serialised).
    pub fn digest(&self) -> Result<String, String> {
        Ok(fnv1a(self.identity_toml()?.as_bytes()))
    }

    /// The paper's rotated Gaussian of `alpha_deg`, `sigma_major_cm`, `sigma_minor_cm` (the analyses of
    /// Fig. 3–6 and Table I are defined on it). Refused when an `[uncertainty]` table of another kind
    /// replaces it; [`LearnConfig::position_distribution`] gives the session's distribution of any kind.
    pub fn distribution(&self) -> Result<RotatedGaussian, String> {
        match &self.uncertainty {
            None => {}
            Some(UncertaintySpec::Gaussian {
                alpha_deg,
                sigma_major_cm,
                sigma_minor_cm,
            }) => {
                return RotatedGaussian::new(
                    sigma_major_cm / 100.0,
                    sigma_minor_cm / 100.0,
                    alpha_deg.to_radians(),
                )
                .map_err(|e| e.to_string())
            }
            Some(u) => {
                return Err(format!(
                    "this analysis needs the paper's Gaussian uncertainty, but the session's [uncertainty] is of kind {}",
                    u.kind()
                ))
            }
        }
        RotatedGaussian::new(
            self.sigma_major_cm / 100.0,
            self.sigma_minor_cm / 100.0,
            self.alpha_deg.to_radians(),
        )
        .map_err(|e| e.to_string())
    }

    /// The distribution the session draws the object's pose from: the `[uncertainty]` table's, or the
    /// paper's Gaussian.
    pub fn position_distribution(&self) -> Result<Box<dyn PositionDistribution>, String> {
        match &self.uncertainty {
            Some(u) => Ok(u.build()?.distribution),
            None => Ok(Box::new(self.distribution()?)),
        }
    }
}

/// `text` (a configuration as [`toml::to_string_pretty`] writes it) without the `n_rollouts` line of its
/// `[optimizer]` table: the number of roll-outs is `rollouts`, recorded once. Applied to a checkpoint's
/// configuration text of an earlier version, it gives the text this version records.
fn without_optimizer_rollouts(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut in_optimizer = false;
    for line in text.split_inclusive('\n') {
        let trimmed = line.trim();
        if trimmed.starts_with('[') {
            in_optimizer = trimmed == "[optimizer]";
        } else if in_optimizer && trimmed.starts_with("n_rollouts =") {
            continue;
        }
        out.push_str(line);
    }
    out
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
    /// Updates so far (this one included) that changed nothing because every exploration roll-out had the
    /// same cost (all failed or all succeeded: with the boolean cost there is then nothing to learn from,
    /// and the optimiser skips the update, `TiePolicy::Skip`). Absent in sessions written before this
    /// column existed (read as 0).
    #[serde(default)]
    pub skipped_updates: usize,
}

impl CurveRow {
    fn from_report(r: &UpdateReport<GraspOutcome>, skipped_before: usize) -> CurveRow {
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
            skipped_updates: skipped_before
                + usize::from(r.update_info.as_ref().is_some_and(|i| i.weights.is_none())),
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
                fault: crate::grasp::Fault::text_of(&e.outcome.fault),
            })
            .collect()
    }
}

/// The `format` tag of checkpoints.
pub const CHECKPOINT_FORMAT: &str = "pi2grasp-checkpoint-v3";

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
    /// [`LearnConfig::digest`] of the session's configuration.
    config_digest: String,
    /// The configuration's TOML text, `updates` left out (to name what differs when the digests disagree).
    config: String,
    /// FNV-1a 64 of `policy_initial.json` (as [`GraspPolicy::to_json`] writes it).
    policy_digest: String,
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

fn csv_bytes<R: Serialize>(rows: &[R]) -> Result<Vec<u8>, String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| e.to_string())?;
    }
    w.into_inner().map_err(|e| e.to_string())
}

/// What binds a checkpoint to its session folder.
struct Binding {
    config_digest: String,
    config: String,
    policy_digest: String,
}

impl Binding {
    fn new(config: &LearnConfig, policy_json: &str) -> Result<Binding, String> {
        let text = config.identity_toml()?;
        Ok(Binding {
            config_digest: fnv1a(text.as_bytes()),
            config: text,
            policy_digest: fnv1a(policy_json.as_bytes()),
        })
    }
}

fn save_checkpoint(
    dir: &Path,
    binding: &Binding,
    optimizer: &Optimizer,
    rows: &[CurveRow],
    evaluations: &[EvaluationRow],
) -> Result<(), String> {
    let payload = crate::report::json::to_string(&CheckpointPayload {
        config_digest: binding.config_digest.clone(),
        config: binding.config.clone(),
        policy_digest: binding.policy_digest.clone(),
        optimizer: optimizer.clone(),
        rows: rows.to_vec(),
        evaluations: evaluations.to_vec(),
    })
    .map_err(|e| format!("serialising the checkpoint: {e}"))?;
    let ck = Checkpoint {
        format: CHECKPOINT_FORMAT.into(),
        checksum: fnv1a(payload.as_bytes()),
        payload,
    };
    let text = serde_json::to_string(&ck).map_err(|e| e.to_string())?;
    write_atomic(&dir.join("checkpoint.json"), text.as_bytes())
        .map_err(|e| format!("checkpoint: {e}"))
}

/// The dotted keys whose values differ between two TOML texts (at most 6, for a message).
fn toml_differences(a: &str, b: &str) -> String {
    fn flat(prefix: &str, v: &toml::Value, out: &mut Vec<(String, String)>) {
        match v {
            toml::Value::Table(t) => {
                for (k, x) in t {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    flat(&key, x, out);
                }
            }
            // Arrays by element (`uncertainty.components[0].weight`), so a nested setting is named.
            toml::Value::Array(xs) if !xs.is_empty() => {
                for (i, x) in xs.iter().enumerate() {
                    flat(&format!("{prefix}[{i}]"), x, out);
                }
            }
            other => out.push((prefix.to_string(), other.to_string())),
        }
    }
    // Long values are clipped for the message only (they are compared whole).
    let clip = |text: String| {
        if text.chars().count() > 40 {
            text.chars().take(40).collect::<String>() + "…"
        } else {
            text
        }
    };
    let parse = |t: &str| {
        let mut out = Vec::new();
        if let Ok(v) = t.parse::<toml::Table>() {
            flat("", &toml::Value::Table(v), &mut out);
        }
        out
    };
    let (fa, fb) = (parse(a), parse(b));
    let get = |f: &[(String, String)], k: &str| {
        f.iter()
            .find(|(x, _)| x == k)
            .map(|(_, v)| v.clone())
            .unwrap_or_else(|| "(absent)".into())
    };
    let mut keys: Vec<&String> = fa.iter().chain(&fb).map(|(k, _)| k).collect();
    keys.sort();
    keys.dedup();
    let diffs: Vec<String> = keys
        .into_iter()
        .filter(|k| get(&fa, k) != get(&fb, k))
        .map(|k| {
            format!(
                "{k} = {} in the checkpoint, {} in the folder",
                clip(get(&fa, k)),
                clip(get(&fb, k))
            )
        })
        .collect();
    let n = diffs.len();
    let mut shown: Vec<String> = diffs.into_iter().take(6).collect();
    if n > 6 {
        shown.push(format!("and {} more", n - 6));
    }
    shown.join("; ")
}

/// Checks that a loaded checkpoint belongs to `config` and `policy` and is consistent in itself.
fn check_checkpoint(
    path: &Path,
    p: &CheckpointPayload,
    config: &LearnConfig,
    binding: &Binding,
    n_params: usize,
) -> Result<(), String> {
    let dir = path.parent().unwrap_or(Path::new("."));
    // A checkpoint of an earlier version recorded `optimizer.n_rollouts` in its configuration text.
    let legacy = fnv1a(without_optimizer_rollouts(&p.config).as_bytes()) == binding.config_digest;
    if p.config_digest != binding.config_digest && !legacy {
        return Err(format!(
            "{} belongs to another configuration (digest {}) than {} (digest {}): {}; refusing to mix \
             two sessions (start over with --force, or resume the session the checkpoint came from)",
            path.display(),
            p.config_digest,
            dir.join("config.resolved.toml").display(),
            binding.config_digest,
            toml_differences(&p.config, &binding.config)
        ));
    }
    if p.policy_digest != binding.policy_digest {
        return Err(format!(
            "{} belongs to another initial policy (digest {}) than {} (digest {}); refusing to mix two sessions",
            path.display(),
            p.policy_digest,
            dir.join("policy_initial.json").display(),
            binding.policy_digest
        ));
    }
    let bad = |what: String| {
        Err(format!(
            "{}: inconsistent checkpoint: {what}",
            path.display()
        ))
    };
    let (k, e) = (config.rollouts, config.eval_positions);
    let o = &p.optimizer;
    if o.config().n_rollouts != k {
        return bad(format!(
            "its optimiser draws {} roll-outs per update, the configuration {k}",
            o.config().n_rollouts
        ));
    }
    if o.seed() != config.seed {
        return bad(format!(
            "its optimiser's seed is {}, the configuration's {}",
            o.seed(),
            config.seed
        ));
    }
    if o.n_params() != n_params || o.mean().len() != n_params {
        return bad(format!(
            "{} parameters, the initial policy has {n_params}",
            o.mean().len()
        ));
    }
    if p.rows.is_empty() {
        return bad("no learning-curve rows".into());
    }
    if p.rows.len() > config.updates + 1 {
        return bad(format!(
            "{} learning-curve rows, more than the {} updates + 1 of the configuration",
            p.rows.len(),
            config.updates
        ));
    }
    let last = p.rows.len() - 1;
    if o.update_index() != last {
        return bad(format!(
            "its optimiser has applied {} updates, its learning curve has {} rows",
            o.update_index(),
            p.rows.len()
        ));
    }
    let rate_ok = |x: f64| (0.0..=1.0).contains(&x);
    for (i, r) in p.rows.iter().enumerate() {
        if r.update != i {
            return bad(format!(
                "learning-curve row {i} is numbered update {}",
                r.update
            ));
        }
        if r.rollouts != i * k {
            return bad(format!(
                "update {i} counts {} roll-outs, expected {i} × {k}",
                r.rollouts
            ));
        }
        let expl_ok = match r.exploration_success_rate {
            None => i == 0,
            Some(x) => i > 0 && rate_ok(x),
        };
        if !(rate_ok(r.success_rate) && rate_ok(r.lift_success_rate) && expl_ok) {
            return bad(format!(
                "update {i} has a success rate outside [0, 1] or misplaced"
            ));
        }
        if r.faulted_rollouts > e + k {
            return bad(format!(
                "update {i} has {} faulted roll-outs, more than E + K = {}",
                r.faulted_rollouts,
                e + k
            ));
        }
    }
    if o.n_rollouts() != p.rows[last].rollouts {
        return bad(format!(
            "its optimiser used {} roll-outs, its learning curve {}",
            o.n_rollouts(),
            p.rows[last].rollouts
        ));
    }
    if p.evaluations.len() != p.rows.len() * e {
        return bad(format!(
            "{} evaluation rows, expected {} updates × E = {e}",
            p.evaluations.len(),
            p.rows.len()
        ));
    }
    for (j, ev) in p.evaluations.iter().enumerate() {
        if ev.update != j / e || ev.position != j % e {
            return bad(format!(
                "evaluation row {j} is (update {}, position {}), expected ({}, {})",
                ev.update,
                ev.position,
                j / e,
                j % e
            ));
        }
    }
    Ok(())
}

type Restored = (Optimizer, Vec<CurveRow>, Vec<EvaluationRow>);

fn load_checkpoint(
    dir: &Path,
    config: &LearnConfig,
    binding: &Binding,
    n_params: usize,
) -> Result<Restored, String> {
    let path = dir.join("checkpoint.json");
    let text = crate::report::read_text_limited(&path, crate::report::TEXT_LIMIT)
        .map_err(|e| format!("checkpoint: {e}"))?;
    let ck: Checkpoint = serde_json::from_str(&text)
        .map_err(|e| format!("{} is not a valid checkpoint: {e}", path.display()))?;
    if ck.format != CHECKPOINT_FORMAT {
        let mut shown: String = ck.format.chars().take(40).collect();
        if shown.len() < ck.format.len() {
            shown.push('…');
        }
        return Err(format!(
            "{}: checkpoint format '{shown}', expected '{CHECKPOINT_FORMAT}' (a checkpoint of another \
             pi2grasp version cannot be resumed; start over with --force)",
            path.display(),
        ));
    }
    if fnv1a(ck.payload.as_bytes()) != ck.checksum {
        return Err(format!(
            "{}: checksum mismatch, the checkpoint is corrupted",
            path.display()
        ));
    }
    let p: CheckpointPayload = crate::report::json::from_str(&ck.payload)
        .map_err(|e| format!("{}: bad checkpoint payload: {e}", path.display()))?;
    check_checkpoint(&path, &p, config, binding, n_params)?;
    Ok((p.optimizer, p.rows, p.evaluations))
}

/// Removes the files of a session in `dir` (for `--force`), the finished results first, so that a run
/// killed while removing leaves either the old session (unfinished, resumable) or nothing of it, never a
/// mix with the new run's files. Returns the files removed.
pub fn remove_session_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let order = [
        "policy_final.json",
        "learning_curve.png",
        "checkpoint.json",
        "evaluation.csv",
        "learning_curve.csv",
        "policy_initial.json",
        "config.resolved.toml",
    ];
    debug_assert!(SESSION_FILES.iter().all(|f| order.contains(f)));
    let mut removed = Vec::new();
    // The roll-outs go with the curve they made (after the checkpoint, before the curve).
    let rollouts_at = order
        .iter()
        .position(|f| *f == "evaluation.csv")
        .unwrap_or(0);
    let mut paths: Vec<(PathBuf, bool)> = order.iter().map(|f| (dir.join(f), false)).collect();
    paths.insert(rollouts_at, (dir.join(rollouts::ROLLOUTS_DIR), true));
    for (p, folder) in paths {
        let result = if folder {
            std::fs::remove_dir_all(&p)
        } else {
            std::fs::remove_file(&p)
        };
        match result {
            Ok(()) => removed.push(p),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => {
                return Err(format!(
                    "removing the old session's {} (--force): {e}",
                    p.display()
                ))
            }
        }
    }
    Ok(removed)
}

/// Whether `name`, an entry of a session folder, is one of a session's files (or its `rollouts/` folder).
pub fn is_session_entry(name: &str) -> bool {
    SESSION_FILES.contains(&name) || name == rollouts::ROLLOUTS_DIR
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
        .filter(|n| !is_session_entry(n) && !n.starts_with('.'))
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
    config.object == "cylinder" && config.grasp_rank.is_none() && config.object_file.is_none()
}

/// The generated scene of a configuration's object (not the cylinder's scene file): its embedded copy, or
/// the shipped object or object file it names.
fn object_scene(config: &LearnConfig) -> Result<crate::scene::objects::ObjectScene, String> {
    match &config.object_file {
        Some(o) => crate::scene::objects::load_embedded(o),
        None => crate::scene::objects::load_object_scene(&config.object),
    }
    .map_err(|e| e.to_string())
}

/// The scene of a configuration: the `model` file for the cylinder, else a scene generated around the
/// object (its embedded copy, or the object file; see [`crate::scene::objects`]).
pub fn load_scene(config: &LearnConfig) -> Result<Scene, String> {
    if uses_scene_file(config) {
        Scene::load(&config.model).map_err(|e| e.to_string())
    } else {
        object_scene(config).map(|o| o.scene)
    }
}

/// The grasp of a grasp file: one definition, or the planner's ranked list and a rank (1 = best).
pub fn grasp_from_file(path: &Path, rank: usize) -> Result<GraspDefinition, String> {
    let text = crate::report::read_text_limited(path, crate::report::TEXT_LIMIT)
        .map_err(|e| format!("grasp: {e}"))?;
    match serde_json::from_str::<GraspDefinition>(&text) {
        Ok(g) => Ok(g),
        Err(_) => {
            let list = crate::planner::search::load_grasps(path).map_err(|e| e.to_string())?;
            crate::planner::search::select_rank(&list, rank)
                .map_err(|e| e.to_string())
                .cloned()
        }
    }
}

/// Builds the initial policy of a configuration: the grasp (file or hand-made, its reference measured by
/// closing the hand at the planned pose), the two-phase minimum-jerk DMP. A grasp file's grasp must be of
/// the session's object (the same digest; [`crate::scene::objects::ObjectError::DifferentObject`]).
pub fn initial_policy(config: &LearnConfig, scene: &Scene) -> Result<GraspPolicy, String> {
    let rank = config.grasp_rank.unwrap_or(1);
    let grasp = match &config.grasp {
        Some(path) => {
            let g = grasp_from_file(path, rank)?;
            g.object_id()
                .require_same(
                    &format!("grasp file {}", path.display()),
                    &config.object_id(),
                    "the session's object",
                    "a grasp is only executed on its own object (leave out --object to learn on the \
                     grasp's own object)",
                )
                .map_err(|e| e.to_string())?;
            g
        }
        None if uses_scene_file(config) => GraspDefinition::cylinder_power_grasp(),
        None => {
            let object = object_scene(config)?;
            let list = crate::planner::search::plan_grasps(
                &object,
                &crate::planner::search::PlannerConfig::default(),
            )
            .map_err(|e| e.to_string())?;
            crate::planner::search::select_rank(
                &list.into_iter().map(|p| p.definition).collect::<Vec<_>>(),
                rank,
            )
            .map_err(|e| e.to_string())?
            .clone()
        }
    };
    if !grasp.palm_in_object.is_valid() {
        return Err("grasp pose is not finite".into());
    }
    let mut grasp = grasp;
    if config.preshape == Preshape::Planner {
        let object = object_scene(config)?;
        let planner = crate::planner::search::PlannerConfig {
            timing: config.timing,
            ..Default::default()
        };
        grasp.preshape = crate::planner::search::close_preshape(&object, &planner, &grasp)
            .map_err(|e| format!("preshape = \"planner\": {e}"))?;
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
    // A session killed before its first checkpoint resumes by starting again (from the same folder's config).
    let resume = resume && dir.join("checkpoint.json").exists();
    let recorded;
    let config = if resume {
        config
    } else {
        recorded = config.with_object_recorded()?;
        &recorded
    };
    let scene = load_scene(config)?;
    let (policy, binding, optimizer, mut rows, mut evaluations) = if resume {
        let path = dir.join("policy_initial.json");
        let text = crate::report::read_text_limited(&path, crate::report::TEXT_LIMIT)
            .map_err(|e| format!("initial policy: {e}"))?;
        let policy =
            GraspPolicy::from_json(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        // The digest is of the policy as this version writes it, so a re-indented file still matches.
        let binding = Binding::new(config, &policy.to_json()?)?;
        let (optimizer, rows, evaluations) =
            load_checkpoint(dir, config, &binding, policy.params().len())?;
        (policy, binding, optimizer, rows, evaluations)
    } else {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let policy = initial_policy(config, &scene)?;
        let optimizer = initial_optimizer(config, &policy)?;
        let toml = config.to_toml()?;
        write_atomic(&dir.join("config.resolved.toml"), toml.as_bytes())
            .map_err(|e| e.to_string())?;
        let policy_json = policy.to_json()?;
        write_atomic(&dir.join("policy_initial.json"), policy_json.as_bytes())
            .map_err(|e| e.to_string())?;
        let binding = Binding::new(config, &policy_json)?;
        (policy, binding, optimizer, Vec::new(), Vec::new())
    };
    let nominal = scene.object_nominal.translation.vector;
    let nominal = [nominal.x, nominal.y];
    let structure = policy_structure(&policy)?;
    let task = GraspTask::new(
        scene,
        policy.clone(),
        config.position_distribution()?,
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
            let skipped_before = rows_ref
                .iter()
                .filter(|x| x.update < r.update)
                .map(|x| x.skipped_updates)
                .max()
                .unwrap_or(0);
            let row = CurveRow::from_report(r, skipped_before);
            rows_ref.retain(|x| x.update < row.update);
            rows_ref.push(row.clone());
            evals_ref.retain(|x| x.update < row.update);
            evals_ref.extend(EvaluationRow::from_report(r, nominal));
            let write = |name: &str, bytes: Vec<u8>| {
                write_atomic(&dir.join(name), &bytes).map_err(|e| e.to_string())
            };
            let csv_of = |name: &str, bytes: Result<Vec<u8>, String>| {
                bytes.map_err(|e| format!("writing {}: {e}", dir.join(name).display()))
            };
            let result = rollouts::write(dir, r)
                .and_then(|_| csv_of("learning_curve.csv", csv_bytes(rows_ref)))
                .and_then(|bytes| write("learning_curve.csv", bytes))
                .and_then(|_| csv_of("evaluation.csv", csv_bytes(evals_ref)))
                .and_then(|bytes| write("evaluation.csv", bytes))
                .and_then(|_| save_checkpoint(dir, &binding, o, rows_ref, evals_ref));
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

/// The optimiser a session starts from: `policy`'s parameters as the mean, the exploration calibrated to
/// the configuration's noise targets (Sec. V-A), the configured update rule with K = `rollouts`.
pub fn initial_optimizer(config: &LearnConfig, policy: &GraspPolicy) -> Result<Optimizer, String> {
    let (_, sigmas) = calibrate(policy, &config.noise, 100, config.seed)?;
    let mut oc = config.optimizer;
    oc.n_rollouts = config.rollouts;
    let cov = Covariance::from_std_devs(&sigmas).map_err(|e| e.to_string())?;
    Optimizer::new(oc, policy.params(), cov, config.seed).map_err(|e| e.to_string())
}

/// The layout of `policy`'s parameters over its DMP's dimensions and time steps, as PI² needs it.
pub fn policy_structure(policy: &GraspPolicy) -> Result<crate::optim::PolicyStructure, String> {
    let n_steps = policy.trajectory(&policy.params())?.ys.nrows();
    policy
        .dmp
        .policy_structure(policy.parameters, policy.timing.plan_dt, n_steps)
        .map_err(|e| e.to_string())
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
    let title = match &config.uncertainty {
        Some(u) => format!(
            "PI2 learning, uncertainty: {}, seed {}",
            u.kind(),
            config.seed
        ),
        None => format!(
            "PI2 learning, alpha = {} deg, sigma {} x {} cm, seed {}",
            config.alpha_deg, config.sigma_major_cm, config.sigma_minor_cm, config.seed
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
