//! What a session starts from: its scene, its grasp, the initial policy (the two-phase minimum-jerk DMP of
//! the paper's Sec. IV) and the optimiser with its calibrated exploration (Sec. V-A).

use std::path::Path;

use super::config::{uses_scene_file, LearnConfig, Preshape};
use crate::grasp::definition::GraspDefinition;
use crate::grasp::exploration::calibrate;
use crate::grasp::policy::GraspPolicy;
use crate::grasp::task::with_measured_reference;
use crate::optim::{Covariance, Optimizer};
use crate::scene::Scene;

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
    let g = match serde_json::from_str::<GraspDefinition>(&text) {
        Ok(g) => g,
        Err(_) => {
            let list = crate::planner::search::load_grasps(path).map_err(|e| e.to_string())?;
            crate::planner::search::select_rank(&list, rank)
                .map_err(|e| e.to_string())
                .cloned()?
        }
    };
    // A carried object is the one its digest names (a hand-edited grasp file is refused, naming it).
    if let Some(o) = &g.object_file {
        o.check()
            .map_err(|e| format!("grasp file {}: {e}", path.display()))?;
    }
    // A grasp's object is the one it carries or a shipped one, never a file of its name in the working
    // folder (as `eval` rules: crate::scene::objects::grasp_scene).
    if g.object_file.is_none() && crate::scene::objects::shipped_object(&g.object).is_none() {
        let e = crate::scene::objects::ObjectError::NotCarried {
            object: g.object.clone(),
            known: crate::scene::objects::known_objects(),
        };
        return Err(format!("grasp file {}: {e}", path.display()));
    }
    Ok(g)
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
            let list = crate::planner::search::plan_grasps(&object, &session_planner(config))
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
