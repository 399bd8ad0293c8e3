//! What a session starts from: its scene, its grasp, the initial policy (the two-phase minimum-jerk DMP of
//! the paper's Sec. IV) and the optimiser with its calibrated exploration (Sec. V-A).

use std::path::{Path, PathBuf};

use super::config::{uses_scene_file, LearnConfig, Preshape};
use crate::grasp::definition::GraspDefinition;
use crate::grasp::exploration::calibrate;
use crate::grasp::policy::GraspPolicy;
use crate::grasp::policy::PolicyError;
use crate::grasp::task::with_measured_reference;
use crate::optim::{Covariance, OptimError, Optimizer};
use crate::planner::PlanError;
use crate::scene::objects::ObjectError;
use crate::scene::Scene;

/// Why a session could not be set up: its object or scene, its grasp (the file, the planner), the
/// initial policy, the optimiser. The messages are those of the causes (as the text errors had them).
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// The object (its file, its embedded copy, its generated scene) could not be loaded, or a grasp of
    /// another object was given.
    #[error(transparent)]
    Object(#[from] ObjectError),
    /// The scene file could not be loaded.
    #[error(transparent)]
    Scene(#[from] crate::mujoco::Error),
    /// The grasp file could not be read.
    #[error("grasp: {0}")]
    GraspRead(#[source] std::io::Error),
    /// The grasp file's object is refused (altered since it was recorded, or not carried).
    #[error("grasp file {}: {reason}", path.display())]
    GraspFile {
        /// The grasp file.
        path: PathBuf,
        /// What is wrong with its object.
        reason: Box<ObjectError>,
    },
    /// The grasp could not be planned, read from the planner's list or selected by rank.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// A start ([`SessionStart`]) given to a session of another configuration.
    #[error("the session's start was made for another configuration: its {what} differ")]
    OtherStart {
        /// The settings that differ.
        what: &'static str,
    },
    /// The grasp's pose is not finite.
    #[error("grasp pose is not finite")]
    NotFinite,
    /// The uncertainty the positions are drawn from is refused.
    #[error(transparent)]
    Uncertainty(#[from] crate::config::ConfigError),
    /// The planner's close preshape could not be made (`preshape = "planner"`).
    #[error("preshape = \"planner\": {0}")]
    Preshape(#[source] PlanError),
    /// The grasp's reference in the palm could not be measured (closing the hand at the grasp pose in
    /// simulation).
    #[error(transparent)]
    Reference(crate::grasp::RolloutError),
    /// The initial policy could not be built.
    #[error(transparent)]
    Policy(#[from] PolicyError),
    /// The exploration could not be calibrated to the noise targets.
    #[error(transparent)]
    Calibration(#[from] crate::grasp::exploration::CalibrationError),
    /// The optimiser or its covariance could not be made.
    #[error(transparent)]
    Optimizer(#[from] OptimError),
    /// The layout of the DMP's parameters could not be made.
    #[error(transparent)]
    Dmp(#[from] crate::dmp::DmpError),
}

/// The generated scene of a configuration's object (not the cylinder's scene file): its embedded copy, or
/// the shipped object or object file it names.
fn object_scene(config: &LearnConfig) -> Result<crate::scene::objects::ObjectScene, SetupError> {
    Ok(match &config.object_file {
        Some(o) => crate::scene::objects::load_embedded(o),
        None => crate::scene::objects::load_object_scene(&config.object),
    }?)
}

/// The scene of a configuration: the `model` file for the cylinder, else a scene generated around the
/// object (its embedded copy, or the object file; see [`crate::scene::objects`]).
pub fn load_scene(config: &LearnConfig) -> Result<Scene, SetupError> {
    if uses_scene_file(config) {
        Ok(Scene::load(&config.model)?)
    } else {
        object_scene(config).map(|o| o.scene)
    }
}

/// The grasp of a grasp file: one definition, or the planner's ranked list and a rank (1 = best).
pub fn grasp_from_file(path: &Path, rank: usize) -> Result<GraspDefinition, SetupError> {
    let text = crate::report::read_text_limited(path, crate::report::TEXT_LIMIT)
        .map_err(SetupError::GraspRead)?;
    let g = match serde_json::from_str::<GraspDefinition>(&text) {
        Ok(g) => g,
        Err(_) => {
            let list = crate::planner::search::load_grasps(path)?;
            crate::planner::search::select_rank(&list, rank)?.clone()
        }
    };
    // A carried object is the one its digest names (a hand-edited grasp file is refused, naming it).
    if let Some(o) = &g.object_file {
        o.check().map_err(|e| SetupError::GraspFile {
            path: path.to_path_buf(),
            reason: Box::new(e.into()),
        })?;
    }
    // A grasp's object is the one it carries or a shipped one, never a file of its name in the working
    // folder (as `eval` rules: crate::scene::objects::grasp_scene).
    if g.object_file.is_none() && crate::scene::objects::shipped_object(&g.object).is_none() {
        return Err(SetupError::GraspFile {
            path: path.to_path_buf(),
            reason: Box::new(ObjectError::NotCarried {
                object: g.object.clone(),
                known: crate::scene::objects::known_objects(),
            }),
        });
    }
    Ok(g)
}

/// What a session starts from: its scene and its initial policy (its grasp's two-phase minimum-jerk DMP).
/// Made before the session's loop, by [`SessionStart::of`]: the object's scene compiled once, the grasp read
/// from the configuration's grasp file, the cylinder's hand-made one, or planned (minutes for an object);
/// a caller that plans, or starts many sessions of one configuration, makes it once and gives it to
/// [`super::Session::starting_from`]. A resumed session reads its initial policy from its folder instead.
#[derive(Clone)]
pub struct SessionStart {
    /// The scene the session learns in.
    pub scene: Scene,
    /// The initial policy.
    pub policy: GraspPolicy,
}

impl std::fmt::Debug for SessionStart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SessionStart")
            .field("object", &self.policy.grasp.object)
            .field("grasp_rank", &self.policy.grasp.rank)
            .finish_non_exhaustive()
    }
}

impl SessionStart {
    /// The start of a session of `config`: its scene (the `model` file for the cylinder, else the scene
    /// generated around its object, compiled once for the scene and the planner) and its initial policy
    /// ([`initial_policy`]).
    pub fn of(config: &LearnConfig) -> Result<SessionStart, SetupError> {
        SessionStart::from_compiled(config, compile(config)?)
    }

    /// Checks that the start is one of `config`: its grasp of the configuration's object, its timing and
    /// parameter selection the configuration's.
    pub fn check_for(&self, config: &LearnConfig) -> Result<(), SetupError> {
        self.policy.grasp.object_id().require_same(
            "the session's start",
            &config.object_id(),
            "the session's object",
            "a start is made for one configuration (SessionStart::of)",
        )?;
        for (what, same) in [
            ("timing", self.policy.timing == config.timing),
            ("parameters", self.policy.parameters == config.parameters),
        ] {
            if !same {
                return Err(SetupError::OtherStart { what });
            }
        }
        Ok(())
    }

    /// The start of a session of `config` in its scene compiled by [`compile`].
    pub(super) fn from_compiled(
        config: &LearnConfig,
        compiled: Compiled,
    ) -> Result<SessionStart, SetupError> {
        match compiled {
            Compiled::File(scene) => {
                let policy = initial_policy_in(config, &scene, None)?;
                Ok(SessionStart {
                    scene: *scene,
                    policy,
                })
            }
            Compiled::Object(object) => {
                let policy = initial_policy_in(config, &object.scene, Some(&object))?;
                Ok(SessionStart {
                    scene: object.scene,
                    policy,
                })
            }
        }
    }
}

/// A configuration's scene, compiled: the cylinder's scene file, or the scene generated around its
/// object (kept whole, for the planner).
pub(super) enum Compiled {
    /// The `model` file.
    File(Box<Scene>),
    /// The object's generated scene.
    Object(Box<crate::scene::objects::ObjectScene>),
}

/// Compiles the scene of `config` ([`load_scene`], with the object kept for the planner).
pub(super) fn compile(config: &LearnConfig) -> Result<Compiled, SetupError> {
    Ok(if uses_scene_file(config) {
        Compiled::File(Box::new(Scene::load(&config.model)?))
    } else {
        Compiled::Object(Box::new(object_scene(config)?))
    })
}

/// Builds the initial policy of a configuration: the grasp (file or hand-made, its reference measured by
/// closing the hand at the planned pose), the two-phase minimum-jerk DMP. A grasp file's grasp must be of
/// the session's object (the same digest; [`crate::scene::objects::ObjectError::DifferentObject`]).
pub fn initial_policy(config: &LearnConfig, scene: &Scene) -> Result<GraspPolicy, SetupError> {
    initial_policy_in(config, scene, None)
}

/// [`initial_policy`] with the object's scene already compiled (`object`), or compiled here where the
/// planner needs it.
fn initial_policy_in(
    config: &LearnConfig,
    scene: &Scene,
    object: Option<&crate::scene::objects::ObjectScene>,
) -> Result<GraspPolicy, SetupError> {
    // Compiled here at most once, and only where the planner needs it.
    let compiled = std::cell::OnceCell::new();
    let object_of = |config: &LearnConfig| object_in(object, &compiled, config);
    let rank = config.grasp_rank.unwrap_or(1);
    let grasp = match &config.grasp {
        Some(path) => {
            let g = grasp_from_file(path, rank)?;
            g.object_id().require_same(
                &format!("grasp file {}", path.display()),
                &config.object_id(),
                "the session's object",
                "a grasp is only executed on its own object (leave out --object to learn on the \
                     grasp's own object)",
            )?;
            g
        }
        None if uses_scene_file(config) => GraspDefinition::cylinder_power_grasp(),
        None => {
            let object = object_of(config)?;
            let list = crate::planner::search::plan_grasps(object, &session_planner(config))?;
            crate::planner::search::select_rank(
                &list.into_iter().map(|p| p.definition).collect::<Vec<_>>(),
                rank,
            )?
            .clone()
        }
    };
    if !grasp.palm_in_object.is_valid() {
        return Err(SetupError::NotFinite);
    }
    let mut grasp = grasp;
    if config.preshape == Preshape::Planner {
        let object = object_of(config)?;
        let planner = crate::planner::search::PlannerConfig {
            timing: config.timing,
            ..Default::default()
        };
        grasp.preshape = crate::planner::search::close_preshape(object, &planner, &grasp)
            .map_err(SetupError::Preshape)?;
    }
    let grasp = with_measured_reference(scene, &grasp, config.timing.duration / 2.0)
        .map_err(SetupError::Reference)?;
    let mut policy =
        GraspPolicy::initial_with(&grasp, &scene.object_nominal, config.timing, config.dmp)?;
    policy.parameters = config.parameters;
    Ok(policy)
}

/// `object`, or the configuration's object scene compiled into `compiled` (once).
fn object_in<'a>(
    object: Option<&'a crate::scene::objects::ObjectScene>,
    compiled: &'a std::cell::OnceCell<crate::scene::objects::ObjectScene>,
    config: &LearnConfig,
) -> Result<&'a crate::scene::objects::ObjectScene, SetupError> {
    if let Some(o) = object {
        return Ok(o);
    }
    if compiled.get().is_none() {
        let _ = compiled.set(object_scene(config)?);
    }
    Ok(compiled.get().expect("compiled just above"))
}

/// The planner as a session asks for its grasp: vetted with the session's own timing (reach distance and
/// height, closing time, lift); under the pick-up criterion only grasps whose nominal roll-out also lifts
/// the object; ranked by capture ([`crate::planner::RankBy::Capture`]): how often the initial policy, with
/// the session's DMP, picks the object up under the session's own uncertainty.
pub fn session_planner(config: &LearnConfig) -> crate::planner::search::PlannerConfig {
    use crate::planner::capture::CaptureConfig;
    crate::planner::search::PlannerConfig {
        timing: config.timing,
        require_lift: config.success == crate::grasp::SuccessCriterion::Pickup,
        rank_by: crate::planner::RankBy::Capture,
        capture: CaptureConfig {
            uncertainty: config.uncertainty.clone(),
            dmp: config.dmp,
            ..CaptureConfig::default()
        },
        ..Default::default()
    }
}

/// The optimiser a session starts from: `policy`'s parameters as the mean, the exploration calibrated to
/// the configuration's noise targets (Sec. V-A), the configured update rule with K = `rollouts`.
pub fn initial_optimizer(
    config: &LearnConfig,
    policy: &GraspPolicy,
) -> Result<Optimizer, SetupError> {
    let (_, sigmas) = calibrate(policy, &config.noise, 100, config.seed)?;
    let mut oc = config.optimizer;
    oc.n_rollouts = config.rollouts;
    let cov = Covariance::from_std_devs(&sigmas)?;
    Ok(Optimizer::new(oc, policy.params(), cov, config.seed)?)
}

/// The layout of `policy`'s parameters over its DMP's dimensions and time steps, as PI² needs it.
pub fn policy_structure(policy: &GraspPolicy) -> Result<crate::optim::PolicyStructure, SetupError> {
    let n_steps = policy.trajectory(&policy.params())?.ys.nrows();
    Ok(policy
        .dmp
        .policy_structure(policy.parameters, policy.timing.plan_dt, n_steps)?)
}

/// Where a set-up error meets code whose errors are still text.
impl From<SetupError> for String {
    fn from(e: SetupError) -> String {
        e.to_string()
    }
}
