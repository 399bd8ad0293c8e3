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
        reason: String,
    },
    /// The grasp could not be planned, read from the planner's list or selected by rank.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// The grasp's pose is not finite.
    #[error("grasp pose is not finite")]
    NotFinite,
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
        o.check().map_err(|reason| SetupError::GraspFile {
            path: path.to_path_buf(),
            reason,
        })?;
    }
    // A grasp's object is the one it carries or a shipped one, never a file of its name in the working
    // folder (as `eval` rules: crate::scene::objects::grasp_scene).
    if g.object_file.is_none() && crate::scene::objects::shipped_object(&g.object).is_none() {
        let e = crate::scene::objects::ObjectError::NotCarried {
            object: g.object.clone(),
            known: crate::scene::objects::known_objects(),
        };
        return Err(SetupError::GraspFile {
            path: path.to_path_buf(),
            reason: e.to_string(),
        });
    }
    Ok(g)
}

/// Builds the initial policy of a configuration: the grasp (file or hand-made, its reference measured by
/// closing the hand at the planned pose), the two-phase minimum-jerk DMP. A grasp file's grasp must be of
/// the session's object (the same digest; [`crate::scene::objects::ObjectError::DifferentObject`]).
pub fn initial_policy(config: &LearnConfig, scene: &Scene) -> Result<GraspPolicy, SetupError> {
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
            let object = object_scene(config)?;
            let list = crate::planner::search::plan_grasps(&object, &session_planner(config))?;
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
        let object = object_scene(config)?;
        let planner = crate::planner::search::PlannerConfig {
            timing: config.timing,
            ..Default::default()
        };
        grasp.preshape = crate::planner::search::close_preshape(&object, &planner, &grasp)
            .map_err(SetupError::Preshape)?;
    }
    let grasp = with_measured_reference(scene, &grasp, config.timing.duration / 2.0)
        .map_err(SetupError::Reference)?;
    let mut policy =
        GraspPolicy::initial_with(&grasp, &scene.object_nominal, config.timing, config.dmp)?;
    policy.parameters = config.parameters;
    Ok(policy)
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
