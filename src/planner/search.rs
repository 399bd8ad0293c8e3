//! # The grasp search
//!
//! GraspIt!-style planning for the BarrettHand on the WAM (Miller & Allen 2004; Stulp et al. 2011, Sec. IV
//! and V-E): enumerate hand poses around the object, bring each into contact, close the fingers, score
//! the contacts with the grasp wrench space, and keep the best grasps that the robot can actually execute.
//!
//! ## The candidates
//!
//! A candidate is a target point on the object (its centre of mass and the centre of each geom), an
//! approach direction `a` (the palm's +z) given by an azimuth about world z (0 = world +x, away from the
//! robot) and a downward elevation (0 = horizontal, 90° = from above, where only azimuth 0 is used), a roll
//! of the palm about `a`, a finger spread, and a standoff. At roll 0 the palm's x axis is "down" projected
//! perpendicular to `a` (for a horizontal approach along +x this is the cylinder's hand-made power grasp:
//! palm x down, F3 on the +y side); for the vertical approach it is world −x.
//!
//! ## The pipeline, per candidate
//!
//! This module runs it ([`plan_grasps_report`]); its phases live beside it: `probe.rs` (steps 1–4, in
//! parallel over the candidates), `vet.rs` (step 5, in rank order), `robustness.rs` (step 6) and
//! `report.rs` (the account of every rejected candidate); the settings are in `config.rs`, the candidate
//! poses in `candidates.rs`, the grasp files in `grasp_file.rs`.
//!
//! 1. *Approach to contact* ([`HandProbe::approach`]): the open hand (spread set, flexions 0) moves along
//!    `a` from outside the object's bounding sphere until it touches; the standoff is that pose backed off
//!    by each of [`PlannerConfig::backoffs`].
//! 2. *Table*: a hand that would reach below the table top (open or closed) is rejected.
//! 3. *Auto-grasp* ([`HandProbe::close`]): each finger closes until it touches the object.
//! 4. *Quality* ([`super::gws::grasp_quality`]): contacts closer than the touch tolerance, with the model's
//!    friction, 8-edge cones, torques about the centre of mass divided by the object's largest radius
//!    (GraspIt!'s convention). Grasps without force closure (ε = 0) are dropped (the paper's grasps "must
//!    have form-closure").
//! 5. In rank order, until [`PlannerConfig::top`] grasps are accepted: near-duplicates of an accepted
//!    grasp are skipped; the WAM must reach the pose by IK from the scene's reach posture within its joint
//!    limits; neither arm nor hand may penetrate the table or the object at the preshape, nor the table
//!    (or, for the arm, the object) at the closed posture; the preshape is computed (below); the object's
//!    place in the palm is measured by closing the hand in simulation
//!    ([`crate::grasp::closed_grasp_reference`]); and, if [`PlannerConfig::validate`], the learning task's initial policy
//!    for this grasp is rolled out with the object at its nominal pose and must succeed by the paper's
//!    3 mm criterion.
//! 6. *Robustness* (with [`PlannerConfig::validate`], [`robustness_trials`]): the same initial policy is
//!    rolled out with the object moved by each of [`PlannerConfig::robustness_offsets`] (default ±0.5 and
//!    ±1 cm) along and across the approach; the fraction of these roll-outs that succeed by the 3 mm criterion
//!    is the grasp's `robustness`, and a grasp below [`PlannerConfig::min_robustness`] is rejected as
//!    knife-edge. A grasp whose closing only works with the object exactly where the planner put it cannot
//!    start learning under the paper's centimetre-scale uncertainty: on the first H- and T-shapes (3 cm bars)
//!    every planned grasp was of this kind, failing with the object 3–4 mm off (issue 13), and started at
//!    0.03–0.05 success where the paper's started at 0.40–0.75. Rejection keeps the ranking by quality
//!    among the grasps that pass, so the ranking remains the paper's (by ε or volume).
//!
//! The **preshape** is the grasp opened until each finger clears the object by
//! [`PlannerConfig::preshape_margin`] at the grasp pose and along the straight reach that the initial
//! policy makes (from `approach_distance` behind and `approach_height` above the grasp pose), or fully
//! open when that is not enough. The **grasp posture** commanded to close is the contact posture plus
//! [`PlannerConfig::squeeze`] (so the servos press), capped at the flexion limit.
//!
//! When the grid accepts nothing, the *side pass* ([`super::candidates::SidePass`]) runs steps 1–6 again
//! on candidates from above and oblique, aimed also at the object's upper surface, with larger standoffs;
//! an object the grid grasps is planned exactly as without it.
//!
//! Ranking is by ε (to 1e-3), ties broken by volume (to 1e-4), then by the most direct approach, the
//! smallest roll and the candidate order; [`RankBy::Volume`] swaps the two qualities. Everything is
//! deterministic: candidates are evaluated in parallel but collected in order.
//!
//! ## References
//! - A. T. Miller, P. K. Allen. *GraspIt! A versatile simulator for robotic grasping.* IEEE Robotics
//!   & Automation Magazine 11(4):110–122, 2004. doi:10.1109/MRA.2004.1371616
//! - C. Ferrari, J. Canny. *Planning optimal grasps.* ICRA 1992, pp. 2290–2295.
//!   doi:10.1109/ROBOT.1992.219918
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644

use serde::{Deserialize, Serialize};

use super::candidates::candidates;
pub use super::candidates::{palm_rotation, Approach};
pub use super::config::{PlannerConfig, RankBy, DEFAULT_MIN_ROBUSTNESS, ROBUSTNESS_POOL};
use super::contacts::{HandLink, HandProbe, ProbeContact};
pub use super::grasp_file::{load_grasps, save_grasps, select_rank};
use super::gws::WrenchFrame;
use super::probe::{probe_all, probe_model};
use super::report::failure_hint;
pub use super::report::{PlanReport, Rejection, Rejections};
pub use super::robustness::{
    failed_offsets, robustness_fraction, robustness_trials, robustness_trials_observed,
    RobustnessTrial,
};
use super::stability::Stability;
pub use super::vet::NOT_EXAMINED;
use super::vet::{accept_in_rank_order, preshape};
use super::PlanError;
use crate::config::ConfigError;
use crate::grasp::GraspDefinition;
use crate::robot::{HandPosture, WAM_DOF};
use crate::scene::objects::{load_object_scene, ObjectScene};
use crate::scene::Scene;

/// One planned grasp with everything the planner knows about it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannedGrasp {
    /// What `pi2grasp learn` consumes.
    pub definition: GraspDefinition,
    /// How the candidate was generated.
    pub approach: Approach,
    /// The posture where every finger touches (or is at its limit), from the kinematic probe.
    pub contact_posture: HandPosture,
    /// The contacts the quality was computed from, object frame.
    pub contacts: Vec<ProbeContact>,
    /// Finger capsule axes at the contact posture (link, end a, end b), object frame, for drawings.
    pub finger_segments: Vec<(HandLink, [f64; 3], [f64; 3])>,
    /// Whether each finger's preshape clears the object by the margin along the reach.
    pub preshape_clear: [bool; 3],
    /// Hand–object contacts once the hand has closed in simulation.
    pub simulated_contacts: usize,
    /// The arm's joint positions at the grasp pose.
    pub arm_q: [f64; WAM_DOF],
    /// Relative error (mm) of the nominal roll-out of the initial policy, when validated.
    pub validation_error_mm: Option<f64>,
    /// Whether that roll-out also lifted the object.
    pub validation_lift: Option<bool>,
    /// The robustness check's roll-outs, when validated (also summarised in the definition's `robustness`).
    pub robustness_trials: Vec<RobustnessTrial>,
    /// The stability check's measurements, when validated ([`super::stability`]).
    pub stability: Option<Stability>,
    /// The capture check ([`super::capture`]), with [`RankBy::Capture`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capture: Option<super::capture::Capture>,
}

impl PlannedGrasp {
    /// The hand links that touch the object.
    pub fn touching_links(&self) -> Vec<HandLink> {
        let mut l: Vec<HandLink> = self.contacts.iter().map(|c| c.link).collect();
        l.sort();
        l.dedup();
        l
    }
}

/// Plans grasps for a loaded object scene: the ranked, validated top [`PlannerConfig::top`] grasps (fewer if
/// fewer pass), or [`PlanError::NoGraspablePose`]. [`plan_grasps_report`] also accounts for every rejected
/// candidate.
pub fn plan_grasps(
    object: &ObjectScene,
    config: &PlannerConfig,
) -> Result<Vec<PlannedGrasp>, PlanError> {
    plan_grasps_report(object, config).map(|r| r.grasps)
}

/// [`plan_grasps`] with the account of every candidate ([`PlanReport`]).
pub fn plan_grasps_report(
    object: &ObjectScene,
    config: &PlannerConfig,
) -> Result<PlanReport, PlanError> {
    config.check()?;
    let probe_model = probe_model(object, config)?;
    let frame =
        WrenchFrame::from_surface_points(object.shape.centre, &object.shape.surface_points())
            .map_err(|source| PlanError::TorqueLength {
                path: object.path.display().to_string(),
                source,
            })?;
    let started = std::time::Instant::now();
    let total = candidates(object, config).len() * config.backoffs.len();
    let (scored, mut rejections) = probe_all(object, config, &probe_model, &frame)?;
    tracing::info!(
        object = %object.name,
        candidates = total,
        force_closure = scored.len(),
        seconds = started.elapsed().as_secs_f64(),
        "planner: probe phase done"
    );
    let mut accepted =
        accept_in_rank_order(object, config, &probe_model, &scored, &mut rejections)?;
    let mut total = total;
    if let (true, Some(side)) = (accepted.is_empty(), &config.side_pass) {
        // The side pass ([`super::candidates::SidePass`]), numbered after the grid's candidates.
        let side = side.config(config);
        let (mut scored, mut side_rejections) = probe_all(object, &side, &probe_model, &frame)?;
        for s in &mut scored {
            s.index += total;
        }
        for r in &mut side_rejections.0 {
            r.candidate += total;
        }
        accepted =
            accept_in_rank_order(object, &side, &probe_model, &scored, &mut side_rejections)?;
        tracing::info!(
            object = %object.name,
            candidates = candidates(object, &side).len() * side.backoffs.len(),
            accepted = accepted.len(),
            seconds = started.elapsed().as_secs_f64(),
            "planner: side pass done (the grid accepted nothing)"
        );
        total += candidates(object, &side).len() * side.backoffs.len();
        rejections.0.extend(side_rejections.0);
    }
    rejections.0.sort_by_key(|r| r.candidate);
    let report = PlanReport {
        grasps: accepted,
        rejections,
        candidates: total,
    };
    tracing::info!(
        object = %object.name,
        summary = %report.summary(),
        seconds = started.elapsed().as_secs_f64(),
        "planner done"
    );
    if report.grasps.is_empty() {
        return Err(PlanError::NoGraspablePose {
            object: object.name.clone(),
            summary: report.rejections.summary(total),
            hint: failure_hint(object, config, &report.rejections),
            rejections: Box::new(report.rejections),
        });
    }
    Ok(report)
}

/// Plans grasps for an object given by name (`cylinder`, `h-shape`, `t-shape`) or MJCF path: returns its
/// scene and the ranked grasp definitions (rank 1 = best) that `pi2grasp learn` consumes.
pub fn plan_object(
    object: &str,
    config: &PlannerConfig,
) -> Result<(Scene, Vec<GraspDefinition>), PlanError> {
    config.check()?;
    let loaded = load_object_scene(object)?;
    let planned = plan_grasps(&loaded, config)?;
    Ok((
        loaded.scene,
        planned.into_iter().map(|p| p.definition).collect(),
    ))
}

/// The planner's close preshape for a given grasp, the preshape a planned grasp gets
/// ([`PlannerConfig::preshape_margin`] clear along the reach of `config.timing`): each finger opened from
/// the grasp's closed posture until it clears the object by the margin at the grasp pose and along the reach. A
/// GraspIt!-like preshape, "moving very closely past the object" (Stulp et al. 2011, Sec. V-B), for grasps
/// made by hand, whose own preshape may be wider (the cylinder's power grasp holds its fingers at 0.3 rad).
pub fn close_preshape(
    object: &ObjectScene,
    config: &PlannerConfig,
    grasp: &GraspDefinition,
) -> Result<HandPosture, PlanError> {
    config.check()?;
    let probe_model = probe_model(object, config)?;
    let mut probe = HandProbe::new(probe_model)?;
    let palm = grasp.palm_in_object.to_isometry();
    match preshape(&mut probe, object, config, &palm, &grasp.grasp)? {
        Some((pre, _)) => Ok(pre),
        None => Err(PlanError::InvalidConfig(ConfigError::rule(format!(
            "no close preshape for the grasp of '{}': the palm hits the object on its reach",
            grasp.object
        )))),
    }
}
