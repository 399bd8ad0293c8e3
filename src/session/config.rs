//! The configuration of a learning session (`pi2grasp learn --config`): every setting with the paper's
//! defaults, its checks, and the digest that binds a checkpoint to it.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::config::{require, ConfigError};
use crate::dmp::{DmpParams, ParamSelection};
use crate::grasp::exploration::NoiseTargets;
use crate::grasp::policy::{Timing, PALM_GOAL_XY};
use crate::grasp::task::SuccessCriterion;
use crate::grasp::uncertainty::{
    check_alpha_deg, check_sigma_cm, PositionDistribution, RotatedGaussian, UncertaintySpec,
    PAPER_ALPHA_DEG, PAPER_SIGMA_MAJOR_CM, PAPER_SIGMA_MINOR_CM,
};
use crate::optim::{CovarianceUpdate, OptimizerConfig, TiePolicy};
use crate::scene::embedded::EmbeddedObject;
use crate::scene::models_dir;
use crate::scene::objects::ObjectId;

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
///
/// Read and written through [`LearnConfigFile`], the form of a configuration file: the uncertainty, one
/// setting here, is the flat keys `alpha_deg`, `sigma_major_cm`, `sigma_minor_cm` there when it is the paper's
/// Gaussian, and an `[uncertainty]` table otherwise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "LearnConfigFile", into = "LearnConfigFile")]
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
    /// The distribution the object's pose is drawn from in every roll-out, while the robot assumes its
    /// mean. Default: the paper's rotated Gaussian, α = 45°, σ 5 × 0.5 cm ([`UncertaintySpec::PAPER`]); beyond
    /// the paper, a mixture, a pose with yaw or a uniform rectangle ([`UncertaintySpec`]).
    pub uncertainty: UncertaintySpec,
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
    pub preshape: Preshape,
    /// What the boolean cost rewards: `"planned"` (default, the paper's: within 3 mm of the planned pose
    /// after closing) or `"pickup"` (lifted and held; [`SuccessCriterion`]). `pi2grasp learn` on an object
    /// other than the paper's cylinder defaults to `"pickup"` when neither `--success` nor the configuration
    /// says.
    pub success: SuccessCriterion,
    /// The graded tie-break among failed roll-outs, `w` in [0, 1]: a failure costs `1 − w·q`, `q` how close
    /// it came (the lift's progress under `pickup`, 3 mm over the error under `planned`;
    /// [`crate::grasp::GraspTask::with_failure_grade`]). 0 (default): the paper's boolean cost.
    pub failure_grade: f64,
    /// The session's result, chosen on held-out draws (`N`, 0 = off, the default): after the last update its
    /// initial and its final policy are rolled out at `N` positions drawn from the uncertainty on a stream of
    /// their own (`validation.csv`), and `policy_selected.json` is the final policy unless it succeeds (by
    /// `success`) at fewer of them than the initial one, then the initial ([`super::selection`]). `pi2grasp
    /// learn` on an object other than the paper's cylinder defaults to 100.
    pub select_draws: usize,
    /// The parameters PI² varies: `shape` (θ only, as the paper states), `shape_and_goal`, or
    /// `{ shape_and_goals = [dims] }` (θ and the listed goal entries). Default: θ and the palm's goal x, y.
    pub parameters: ParamSelection,
    /// Exploration noise targets (mean maximum deviation per group).
    pub noise: NoiseTargets,
    /// The update rule and its settings (`n_rollouts` is taken from `rollouts`).
    pub optimizer: OptimizerConfig,
    /// The object itself when it is an object file rather than a shipped object (`object` is then its name):
    /// its MJCF text, meshes and digest ([`crate::scene::embedded`]), recorded when the session starts, so
    /// that the session resumes and its configuration runs again from any folder, also after the file moved
    /// or was deleted. Absent for shipped objects.
    pub object_file: Option<EmbeddedObject>,
}

/// Why a configuration could not be read, written or used as asked: the file, its TOML, a refused setting,
/// the object it names. The messages are those the text errors had (`config: …`, `config PATH: …`,
/// `object: …`, `serialising the configuration: …`).
#[derive(Debug, thiserror::Error)]
pub enum ConfigFileError {
    /// The file could not be read (the message names it).
    #[error("config: {0}")]
    Read(#[source] std::io::Error),
    /// An error in the file at `path`.
    #[error("config {}: {source}", path.display())]
    In {
        /// The file.
        path: PathBuf,
        /// What is wrong in it.
        source: Box<ConfigFileError>,
    },
    /// Not TOML, or a key or value that the configuration does not have (the parser's message, with the
    /// line).
    #[error(transparent)]
    Toml(#[from] toml::de::Error),
    /// Settings given as a table (not a file): a key or value the configuration does not have.
    #[error("{}", .0.message())]
    Table(#[source] toml::de::Error),
    /// A setting refused.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The configuration could not be written as TOML.
    #[error("serialising the configuration: {0}")]
    Serialise(#[from] toml::ser::Error),
    /// The object it names could not be read or recorded.
    #[error("object: {0}")]
    Object(#[from] crate::scene::objects::ObjectError),
    /// The paper's Gaussian could not be made from the settings.
    #[error(transparent)]
    Gaussian(#[from] crate::grasp::uncertainty::UncertaintyError),
    /// An analysis defined on the paper's Gaussian asked of a session of another uncertainty.
    #[error(
        "this analysis needs the paper's Gaussian uncertainty, but the session's [uncertainty] is of kind {kind}"
    )]
    NotGaussian {
        /// The session's kind of uncertainty.
        kind: &'static str,
    },
}

/// Where a configuration file's error meets code whose errors are still text (the experiments' messages).
impl From<ConfigFileError> for String {
    fn from(e: ConfigFileError) -> String {
        e.to_string()
    }
}

/// Held-out draws of the session's choice of result on a user's object ([`LearnConfig::with_session_defaults`]).
pub const USER_SELECT_DRAWS: usize = 100;

/// A [`LearnConfig`] as a configuration file (and `config.resolved.toml`) spells it, key for key in the
/// order written. Unknown keys are errors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearnConfigFile {
    /// [`LearnConfig::model`].
    pub model: PathBuf,
    /// [`LearnConfig::object`].
    pub object: String,
    /// [`LearnConfig::grasp`].
    pub grasp: Option<PathBuf>,
    /// [`LearnConfig::grasp_rank`].
    pub grasp_rank: Option<usize>,
    /// Orientation of the paper's Gaussian's major axis about z, degrees.
    pub alpha_deg: f64,
    /// Its standard deviation along the major axis, cm.
    pub sigma_major_cm: f64,
    /// Its standard deviation across it, cm.
    pub sigma_minor_cm: f64,
    /// [`LearnConfig::updates`].
    pub updates: usize,
    /// [`LearnConfig::rollouts`].
    pub rollouts: usize,
    /// [`LearnConfig::eval_positions`].
    pub eval_positions: usize,
    /// [`LearnConfig::seed`].
    pub seed: u64,
    /// [`LearnConfig::timing`].
    pub timing: Timing,
    /// [`LearnConfig::dmp`].
    pub dmp: DmpParams,
    /// [`LearnConfig::preshape`] (written only when not the default).
    #[serde(skip_serializing_if = "Preshape::is_grasp")]
    pub preshape: Preshape,
    /// [`LearnConfig::success`] (written only when not the default, `"planned"`).
    #[serde(skip_serializing_if = "SuccessCriterion::is_planned")]
    pub success: SuccessCriterion,
    /// [`LearnConfig::failure_grade`] (written only when not 0).
    #[serde(skip_serializing_if = "is_zero")]
    pub failure_grade: f64,
    /// [`LearnConfig::select_draws`] (written only when not 0).
    #[serde(skip_serializing_if = "is_zero_count")]
    pub select_draws: usize,
    /// [`LearnConfig::parameters`].
    pub parameters: ParamSelection,
    /// [`LearnConfig::noise`].
    pub noise: NoiseTargets,
    /// [`LearnConfig::optimizer`].
    pub optimizer: OptimizerConfig,
    /// Another distribution than the paper's Gaussian (`[uncertainty] kind = "mixture"`, `"pose"`,
    /// `"uniform"` or `"gaussian"`). When given, `alpha_deg`, `sigma_major_cm` and `sigma_minor_cm` must be
    /// left at their defaults (they would not be used).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<UncertaintySpec>,
    /// [`LearnConfig::object_file`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub object_file: Option<EmbeddedObject>,
}

impl Default for LearnConfigFile {
    fn default() -> Self {
        LearnConfig::default().into()
    }
}

impl From<LearnConfig> for LearnConfigFile {
    fn from(c: LearnConfig) -> Self {
        let (gaussian, table) = match c.uncertainty {
            UncertaintySpec::Gaussian {
                alpha_deg,
                sigma_major_cm,
                sigma_minor_cm,
            } => ((alpha_deg, sigma_major_cm, sigma_minor_cm), None),
            other => (paper_gaussian(), Some(other)),
        };
        LearnConfigFile {
            model: c.model,
            object: c.object,
            grasp: c.grasp,
            grasp_rank: c.grasp_rank,
            alpha_deg: gaussian.0,
            sigma_major_cm: gaussian.1,
            sigma_minor_cm: gaussian.2,
            updates: c.updates,
            rollouts: c.rollouts,
            eval_positions: c.eval_positions,
            seed: c.seed,
            timing: c.timing,
            dmp: c.dmp,
            preshape: c.preshape,
            success: c.success,
            failure_grade: c.failure_grade,
            select_draws: c.select_draws,
            parameters: c.parameters,
            noise: c.noise,
            optimizer: c.optimizer,
            uncertainty: table,
            object_file: c.object_file,
        }
    }
}

impl TryFrom<LearnConfigFile> for LearnConfig {
    type Error = ConfigError;

    /// Refuses flat Gaussian keys beside an `[uncertainty]` table, which would not be used.
    fn try_from(f: LearnConfigFile) -> Result<Self, ConfigError> {
        let flat = (f.alpha_deg, f.sigma_major_cm, f.sigma_minor_cm);
        let uncertainty = match f.uncertainty {
            None => UncertaintySpec::gaussian(flat.0, flat.1, flat.2),
            Some(table) => {
                let paper = paper_gaussian();
                for (name, v, default) in [
                    ("alpha_deg", flat.0, paper.0),
                    ("sigma_major_cm", flat.1, paper.1),
                    ("sigma_minor_cm", flat.2, paper.2),
                ] {
                    if v != default {
                        return Err(ConfigError::rule(format!(
                            "{name} = {v} beside an [uncertainty] table: the table gives the distribution and \
                             {name} would not be used; set it in the table (or drop the table)"
                        )));
                    }
                }
                table
            }
        };
        Ok(LearnConfig {
            model: f.model,
            object: f.object,
            grasp: f.grasp,
            grasp_rank: f.grasp_rank,
            uncertainty,
            updates: f.updates,
            rollouts: f.rollouts,
            eval_positions: f.eval_positions,
            seed: f.seed,
            timing: f.timing,
            dmp: f.dmp,
            preshape: f.preshape,
            success: f.success,
            failure_grade: f.failure_grade,
            select_draws: f.select_draws,
            parameters: f.parameters,
            noise: f.noise,
            optimizer: f.optimizer,
            object_file: f.object_file,
        })
    }
}

fn is_zero_count(v: &usize) -> bool {
    *v == 0
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// The paper's Gaussian's (α°, σ_major cm, σ_minor cm).
fn paper_gaussian() -> (f64, f64, f64) {
    (PAPER_ALPHA_DEG, PAPER_SIGMA_MAJOR_CM, PAPER_SIGMA_MINOR_CM)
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
    /// calibrated variances). The paper's literal set-up (θ only, a decaying exploration, the spring of the
    /// PI² release the paper links) is the `[learn]` table of `experiments/fig3_literal.toml`.
    fn default() -> Self {
        LearnConfig {
            model: models_dir().join("scene_cylinder.xml"),
            object: "cylinder".into(),
            grasp: None,
            grasp_rank: None,
            uncertainty: UncertaintySpec::PAPER,
            updates: 30,
            rollouts: 20,
            eval_positions: 20,
            seed: 1,
            timing: Timing::default(),
            dmp: DmpParams::default(),
            preshape: Preshape::Grasp,
            success: SuccessCriterion::Planned,
            failure_grade: 0.0,
            select_draws: 0,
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
            object_file: None,
        }
    }
}

/// A [`LearnConfig`] every setting of which passed [`LearnConfig::check`]: the only kind a session runs
/// ([`crate::session::run_session`]). Made once, where a configuration enters (the command line, a
/// `--config` file, an experiment's sessions), and read through [`std::ops::Deref`].
#[derive(Debug, Clone, PartialEq)]
pub struct ValidLearnConfig(LearnConfig);

impl std::ops::Deref for ValidLearnConfig {
    type Target = LearnConfig;

    fn deref(&self) -> &LearnConfig {
        &self.0
    }
}

impl ValidLearnConfig {
    /// The configuration itself.
    pub fn into_inner(self) -> LearnConfig {
        self.0
    }

    /// [`LearnConfig::with_object_recorded`]; still valid: the object embedded is the one the
    /// configuration named, with the digest of the text and meshes just read.
    pub fn with_object_recorded(&self) -> Result<ValidLearnConfig, ConfigFileError> {
        Ok(ValidLearnConfig(self.0.with_object_recorded()?))
    }
}

/// A count `n` of the setting `key` in `range` (`note` after the range in the message).
fn count(
    key: &str,
    n: usize,
    range: std::ops::RangeInclusive<usize>,
    note: &str,
) -> Result<(), ConfigError> {
    require(
        key,
        n,
        range.contains(&n),
        &format!("an integer in {}..={}{note}", range.start(), range.end()),
    )
}

/// The ranges of a session's scale: its updates, its roll-outs per update (K ≥ 2) and its evaluation
/// positions; one rule for a configuration ([`LearnConfig::check`]) and an experiment's `[scale]`, which
/// names its evaluation positions `eval_positions` (`eval`: the key as the caller spells it).
pub(crate) fn check_scale(
    updates: usize,
    rollouts: usize,
    (eval, eval_positions): (&str, usize),
) -> Result<(), ConfigError> {
    count("updates", updates, 1..=10_000, "")?;
    count("rollouts", rollouts, 2..=10_000, " (K >= 2)")?;
    count(eval, eval_positions, 1..=100_000, "")
}

impl LearnConfig {
    /// Whether the session's start plans its grasp: no grasp file, and not the paper's cylinder in its
    /// scene file (which has its hand-made grasp).
    pub fn plans_its_grasp(&self) -> bool {
        self.grasp.is_none() && !uses_scene_file(self)
    }

    /// Checks every setting, naming it as the configuration file spells it and its accepted range, and
    /// gives the configuration as one a session runs.
    pub fn check(self) -> Result<ValidLearnConfig, ConfigError> {
        self.validate()?;
        Ok(ValidLearnConfig(self))
    }

    /// [`LearnConfig::check`] without taking the configuration (a `[learn]` table of an experiment, which
    /// is not run as it stands).
    pub fn validate(&self) -> Result<(), ConfigError> {
        match &self.uncertainty {
            // The paper's Gaussian is named as the command line spells its options.
            UncertaintySpec::Gaussian {
                alpha_deg,
                sigma_major_cm,
                sigma_minor_cm,
            } => {
                check_alpha_deg("alpha-deg", *alpha_deg)?;
                check_sigma_cm("sigma-major-cm", *sigma_major_cm)?;
                check_sigma_cm("sigma-minor-cm", *sigma_minor_cm)?;
            }
            other => other.check()?,
        }
        self.parameters
            .check(crate::grasp::policy::N_DIMS)
            .map_err(|e| e.within("parameters"))?;
        require(
            "failure_grade",
            self.failure_grade,
            self.failure_grade.is_finite() && (0.0..=1.0).contains(&self.failure_grade),
            "a number in [0, 1] (0: the paper's boolean cost)",
        )?;
        check_scale(
            self.updates,
            self.rollouts,
            ("eval-positions", self.eval_positions),
        )?;
        count(
            "select_draws",
            self.select_draws,
            0..=100_000,
            " (0: no selection)",
        )?;
        for (name, v) in [
            ("noise.position", self.noise.position),
            ("noise.orientation", self.noise.orientation),
            ("noise.hand", self.noise.hand),
            ("noise.goal", self.noise.goal),
        ] {
            require(
                name,
                v,
                v.is_finite() && (0.0..=1.0).contains(&v),
                "a finite number in [0, 1]",
            )?;
        }
        require(
            "seed",
            self.seed,
            self.seed <= i64::MAX as u64,
            &format!(
                "an integer in 0..={} (TOML's integer range: config.resolved.toml must hold it)",
                i64::MAX
            ),
        )?;
        if self.grasp_rank == Some(0) {
            return Err(ConfigError::range(
                "grasp-rank",
                0,
                "a rank of 1 or more (1 = best)",
            ));
        }
        if let Some(o) = &self.object_file {
            if o.name != self.object {
                return Err(ConfigError::rule(format!(
                    "object = \"{}\" but [object_file] holds the object '{}': expected its name",
                    self.object, o.name
                )));
            }
            o.check()
                .map_err(|e| ConfigError::rule(e.to_string()).within("object_file"))?;
        }
        self.timing.check()?;
        self.dmp.check().map_err(|e| match e {
            crate::dmp::DmpError::InvalidParameter(e) => e.under("dmp"),
            other => ConfigError::rule(other.to_string()).within("dmp"),
        })?;
        self.check_n_rollouts()?;
        let mut o = self.optimizer;
        o.n_rollouts = self.rollouts;
        o.check().map_err(|e| match e.key() {
            // K is the session's `rollouts`.
            Some("n_rollouts") => match e {
                ConfigError::Range {
                    value, expected, ..
                } => ConfigError::Range {
                    key: "rollouts".into(),
                    value,
                    expected,
                },
                other => other,
            },
            _ => e.under("optimizer"),
        })?;
        Ok(())
    }

    /// `optimizer.n_rollouts` is not a setting of a session (K is `rollouts`): it may only hold the value
    /// earlier versions recorded (20, the optimiser's default) or `rollouts`' own.
    fn check_n_rollouts(&self) -> Result<(), ConfigError> {
        let n = self.optimizer.n_rollouts;
        if n != OptimizerConfig::default().n_rollouts && n != self.rollouts {
            return Err(ConfigError::rule(format!(
                "optimizer.n_rollouts = {n}: K is set by `rollouts` (here {}) alone; remove \
                 optimizer.n_rollouts (earlier versions recorded 20 there, which is still read)",
                self.rollouts
            )));
        }
        Ok(())
    }

    /// Reads a TOML configuration (unknown keys are errors). `optimizer.n_rollouts`, which earlier versions
    /// recorded (always 20, beside the `rollouts` that was used), is read and checked
    /// ([`LearnConfig::check`]) but not kept: K is `rollouts`.
    pub fn from_toml_file(path: &Path) -> Result<LearnConfig, ConfigFileError> {
        let text = crate::report::read_text_limited(path, crate::report::TEXT_LIMIT)
            .map_err(ConfigFileError::Read)?;
        LearnConfig::from_toml_str(&text).map_err(|source| ConfigFileError::In {
            path: path.to_path_buf(),
            source: Box::new(source),
        })
    }

    /// [`LearnConfig::from_toml_file`] of a text.
    pub fn from_toml_str(text: &str) -> Result<LearnConfig, ConfigFileError> {
        let c: LearnConfig = toml::from_str(text)?;
        c.with_recorded_rollouts_dropped()
    }

    /// [`LearnConfig::from_toml_file`] of a table already parsed (settings given as data, e.g. Python's
    /// keywords): the same keys and checks, errors without a file's line excerpt.
    pub fn from_toml_table(table: toml::Table) -> Result<LearnConfig, ConfigFileError> {
        let c: LearnConfig = toml::Value::Table(table)
            .try_into()
            .map_err(ConfigFileError::Table)?;
        c.with_recorded_rollouts_dropped()
    }

    /// `optimizer.n_rollouts` of an earlier version's file checked against `rollouts`, then dropped.
    fn with_recorded_rollouts_dropped(mut self) -> Result<LearnConfig, ConfigFileError> {
        self.check_n_rollouts()?;
        self.optimizer.n_rollouts = OptimizerConfig::default().n_rollouts;
        Ok(self)
    }

    /// The resolved configuration as `config.resolved.toml` holds it: every setting once, so without
    /// `optimizer.n_rollouts` (K is `rollouts`).
    pub fn to_toml(&self) -> Result<String, ConfigFileError> {
        let text = toml::to_string_pretty(self)?;
        Ok(without_optimizer_rollouts(&text))
    }

    /// The configuration with its object recorded as a session records it: an object file (not a shipped
    /// object) by its name and its embedded copy ([`LearnConfig::object_file`]); anything else unchanged.
    pub fn with_object_recorded(&self) -> Result<LearnConfig, ConfigFileError> {
        if self.object_file.is_some() || uses_scene_file(self) {
            return Ok(self.clone());
        }
        let (object, object_file) = crate::scene::objects::record_object(&self.object)?;
        Ok(LearnConfig {
            object,
            object_file,
            ..self.clone()
        })
    }

    /// The defaults a session described by its settings alone gets (`pi2grasp learn` without `--config`,
    /// Python's `LearnConfig(...)`; a configuration file gives its own): on an object other than the paper's
    /// cylinder, success by pick-up (`success`) and the better end chosen on [`USER_SELECT_DRAWS`] held-out
    /// draws (`select_draws`), since a user who brings an object wants it picked up; under `pickup`, the
    /// exploration's success rule ([`crate::optim::SuccessRule`]; `optimizer`), without which the cone
    /// frustum's sessions walk backwards (issue 36, results/README.md). `given(key)` says which of those
    /// keys the user set: those keep their values.
    pub fn with_session_defaults(mut self, given: impl Fn(&str) -> bool) -> LearnConfig {
        if !self.is_paper_cylinder() {
            if !given("select_draws") {
                self.select_draws = USER_SELECT_DRAWS;
            }
            if !given("success") {
                self.success = SuccessCriterion::Pickup;
            }
        }
        if self.success == SuccessCriterion::Pickup && !given("optimizer") {
            self.optimizer.success_rule = Some(crate::optim::SuccessRule::default());
        }
        self
    }

    /// Whether the session learns on the paper's cylinder (the shipped `cylinder`, whatever its grasp).
    pub fn is_paper_cylinder(&self) -> bool {
        self.object == "cylinder" && self.object_file.is_none()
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
    pub(super) fn identity_toml(&self) -> Result<String, ConfigFileError> {
        LearnConfig {
            updates: 0,
            ..self.clone()
        }
        .to_toml()
    }

    /// The digest that binds a checkpoint to this configuration: FNV-1a 64 of the TOML text of every
    /// setting but `updates` (new settings are covered as soon as they are serialised).
    pub fn digest(&self) -> Result<String, ConfigFileError> {
        Ok(fnv1a(self.identity_toml()?.as_bytes()))
    }

    /// The paper's rotated Gaussian (the analyses of Fig. 3–6 and Table I are defined on it). Refused when
    /// the session's uncertainty is of another kind;
    /// [`LearnConfig::position_distribution`] gives the session's distribution of any kind.
    pub fn distribution(&self) -> Result<RotatedGaussian, ConfigFileError> {
        match &self.uncertainty {
            UncertaintySpec::Gaussian {
                alpha_deg,
                sigma_major_cm,
                sigma_minor_cm,
            } => RotatedGaussian::new(
                sigma_major_cm / 100.0,
                sigma_minor_cm / 100.0,
                alpha_deg.to_radians(),
            )
            .map_err(ConfigFileError::from),
            u => Err(ConfigFileError::NotGaussian { kind: u.kind() }),
        }
    }

    /// The distribution the session draws the object's pose from.
    pub fn position_distribution(&self) -> Result<Box<dyn PositionDistribution>, ConfigError> {
        Ok(self.uncertainty.build()?.distribution)
    }
}

/// `text` (a configuration as [`toml::to_string_pretty`] writes it) without the `n_rollouts` line of its
/// `[optimizer]` table: the number of roll-outs is `rollouts`, recorded once.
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

pub(super) fn uses_scene_file(config: &LearnConfig) -> bool {
    config.object == "cylinder" && config.grasp_rank.is_none() && config.object_file.is_none()
}

/// FNV-1a 64 of `bytes`, hex (the digests of a configuration and of an initial policy).
pub(super) fn fnv1a(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}
