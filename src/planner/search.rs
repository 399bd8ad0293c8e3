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
//! 1. *Approach to contact* ([`HandProbe::approach`]): the open hand (spread set, flexions 0) moves along
//!    `a` from outside the object's bounding sphere until it touches; the standoff is that pose backed off
//!    by each of [`PlannerConfig::backoffs`].
//! 2. *Table*: a hand that would reach below the table top (open or closed) is rejected.
//! 3. *Auto-grasp* ([`HandProbe::close`]): each finger closes until it touches the object.
//! 4. *Quality* ([`gws::grasp_quality`]): contacts closer than the touch tolerance, with the model's
//!    friction, 8-edge cones, torques about the centre of mass divided by the object's largest radius
//!    (GraspIt!'s convention). Grasps without force closure (ε = 0) are dropped (the paper's grasps "must
//!    have form-closure").
//! 5. In rank order, until [`PlannerConfig::top`] grasps are accepted: near-duplicates of an accepted
//!    grasp are skipped; the WAM must reach the pose by IK from the scene's reach posture within its joint
//!    limits; neither arm nor hand may penetrate the table or the object at the preshape, nor the table
//!    (or, for the arm, the object) at the closed posture; the preshape is computed (below); the object's
//!    place in the palm is measured by closing the hand in simulation
//!    ([`closed_grasp_reference`]); and, if [`PlannerConfig::validate`], the learning task's initial policy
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

use std::collections::BTreeMap;
use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Translation3, Vector3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::candidates::candidates;
pub use super::candidates::{palm_rotation, Approach};
pub use super::config::{PlannerConfig, RankBy, DEFAULT_MIN_ROBUSTNESS, ROBUSTNESS_POOL};
use super::contacts::{HandLink, HandProbe, ProbeContact, ProbeModel, MAX_FLEX};
pub use super::grasp_file::{load_grasps, save_grasps, select_rank};
use super::gws::{self, WrenchFrame};
use super::stability::{offsets_failure, stability, stability_at, symmetric_about_z, Stability};
use super::PlanError;
use crate::config::ConfigError;
use crate::grasp::policy::Timing;
use crate::grasp::ObjectOffset;
use crate::grasp::{closed_grasp_reference, GraspDefinition, Pose};
use crate::mujoco::{Data, ObjType};
use crate::robot::{HandPosture, Ik, WAM_DOF};
use crate::scene::objects::{load_object_scene, ObjectError, ObjectScene};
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
}

/// The offsets of `trials` that failed, as `along+1.0cm;across-0.5cm` (empty: none).
pub fn failed_offsets(trials: &[RobustnessTrial]) -> String {
    trials
        .iter()
        .filter(|t| !t.success)
        .map(|t| {
            if t.across == 0.0 {
                format!("along{:+.1}cm", t.along * 100.0)
            } else {
                format!("across{:+.1}cm", t.across * 100.0)
            }
        })
        .collect::<Vec<_>>()
        .join(";")
}

/// One roll-out of the robustness check: the initial policy with the object off its nominal place.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobustnessTrial {
    /// Offset along the approach direction (projected on the table), m.
    pub along: f64,
    /// Offset across it (on the table, to the approach's left), m.
    pub across: f64,
    /// The paper's 3 mm criterion.
    pub success: bool,
    /// Distance from the planned place in the palm after closing, mm (NaN for a faulted roll-out).
    pub relative_error_mm: f64,
    /// How far the object turned in the palm while the hand closed and settled, degrees (the stability
    /// check's measure, [`super::stability`]; NaN for a faulted roll-out).
    #[serde(default = "nan")]
    pub close_turn_deg: f64,
}

fn nan() -> f64 {
    f64::NAN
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

/// A candidate after the probe: quality known, not yet checked against the robot.
#[derive(Debug, Clone)]
struct Scored {
    index: usize,
    approach: Approach,
    palm_in_object: Isometry3<f64>,
    closed: HandPosture,
    contacts: Vec<ProbeContact>,
    segments: Vec<(HandLink, [f64; 3], [f64; 3])>,
    epsilon: f64,
    volume: f64,
}

/// One standoff of an approach line after the probe.
struct Probed {
    candidate: usize,
    approach: Approach,
    palm: Isometry3<f64>,
    closed: HandPosture,
    contacts: Vec<ProbeContact>,
    quality: gws::GraspQuality,
}

/// One candidate (an approach line at one standoff) that the planner did not keep, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rejection {
    /// The candidate's index: approach line × standoffs + standoff, in the order the grid is generated.
    pub candidate: usize,
    /// The candidate's pose parameters.
    pub approach: Approach,
    /// The filter that rejected it (a fixed phrase, the key of the summary).
    pub reason: &'static str,
    /// What the filter measured, where it measured something (e.g. how far the object turned).
    pub detail: String,
}

/// Why candidates were dropped: one row per candidate, for `rejections.csv`, the error message and the
/// summary that `plan` prints.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Rejections(pub Vec<Rejection>);

impl Rejections {
    fn add(&mut self, candidate: usize, approach: &Approach, reason: &'static str) {
        self.add_detail(candidate, approach, reason, String::new());
    }
    fn add_detail(
        &mut self,
        candidate: usize,
        approach: &Approach,
        reason: &'static str,
        detail: String,
    ) {
        self.0.push(Rejection {
            candidate,
            approach: *approach,
            reason,
            detail,
        });
    }
    /// How many candidates each reason rejected, by reason.
    pub fn counts(&self) -> BTreeMap<&'static str, usize> {
        let mut m = BTreeMap::new();
        for r in &self.0 {
            *m.entry(r.reason).or_insert(0) += 1;
        }
        m
    }
    /// "N candidates; rejected: reason: n, …".
    pub fn summary(&self, total: usize) -> String {
        let parts: Vec<String> = self
            .counts()
            .iter()
            .map(|(k, v)| format!("{k}: {v}"))
            .collect();
        format!("{total} candidates; rejected: {}", parts.join(", "))
    }
}

/// What a planner run produced: the accepted grasps and an account of every other candidate.
#[derive(Debug, Clone)]
pub struct PlanReport {
    /// The accepted grasps, ranked (rank 1 first).
    pub grasps: Vec<PlannedGrasp>,
    /// Every candidate that was not accepted, with its reason (`not examined` for the ones after the
    /// search had its `top` grasps); `grasps.len() + rejections.0.len()` is [`PlanReport::candidates`].
    pub rejections: Rejections,
    /// How many candidates the grid made (approach lines × standoffs).
    pub candidates: usize,
}

impl PlanReport {
    /// One line: candidates, accepted, and the count of each rejection reason.
    pub fn summary(&self) -> String {
        let parts: Vec<String> = self
            .rejections
            .counts()
            .iter()
            .map(|(k, v)| format!("{k} {v}"))
            .collect();
        format!(
            "{} candidates: {} accepted; {}",
            self.candidates,
            self.grasps.len(),
            parts.join(", ")
        )
    }
}

/// Phase 1 of one approach line: approach, back off, close, score. One entry per backoff that survives.
fn probe_candidate(
    probe: &mut HandProbe,
    object: &ObjectScene,
    frame: &WrenchFrame,
    config: &PlannerConfig,
    (line, approach): (usize, &Approach),
    rejections: &mut Rejections,
) -> Result<Vec<Probed>, PlanError> {
    let n_standoffs = config.backoffs.len();
    let at = |b: usize| Approach {
        backoff: config.backoffs[b],
        ..*approach
    };
    let target = Point3::from(approach.target);
    let rot_world = palm_rotation(
        approach.azimuth_deg,
        approach.elevation_deg,
        approach.roll_deg,
    );
    let rot = object.scene.object_nominal.rotation.inverse() * rot_world;
    let a = rot * Vector3::z();
    let radius = object.shape.radius_about(&target) + 0.02;
    let far = Isometry3::from_parts(Translation3::from(target.coords - a * radius), rot);
    let open: HandPosture = [approach.spread, 0.0, 0.0, 0.0];
    let Some(travel) = probe.approach(&far, &open, 2.0 * radius)? else {
        for b in 0..n_standoffs {
            rejections.add(line * n_standoffs + b, &at(b), "approach misses the object");
        }
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for (b, &backoff) in config.backoffs.iter().enumerate() {
        let candidate = line * n_standoffs + b;
        let reject = |rejections: &mut Rejections, why| rejections.add(candidate, &at(b), why);
        let palm = Translation3::from(a * (travel - backoff)) * far;
        probe.set(&palm, &open)?;
        if !probe.clears_table() {
            reject(rejections, "open hand below the table");
            continue;
        }
        let closed = probe.close(&palm, &open)?;
        if !probe.clears_table() {
            reject(rejections, "closed hand below the table");
            continue;
        }
        let contacts = probe.touching();
        if contacts.len() < config.min_contacts {
            reject(rejections, "too few contacts");
            continue;
        }
        let gws_contacts: Result<Vec<_>, _> = contacts.iter().map(|c| c.to_gws()).collect();
        let quality = match gws_contacts.and_then(|c| gws::grasp_quality(&c, frame, &config.gws)) {
            Ok(q) => q,
            Err(_) => {
                reject(rejections, "wrench space failed");
                continue;
            }
        };
        if !quality.force_closure {
            reject(rejections, "no force closure");
            continue;
        }
        out.push(Probed {
            candidate,
            approach: Approach {
                backoff,
                ..*approach
            },
            palm,
            closed,
            contacts,
            quality,
        });
    }
    Ok(out)
}

/// Whether the robot (arm + hand) penetrates the table or the object in `data`'s current collision state;
/// `hand_object` says whether hand–object penetration counts.
fn robot_collides(
    data: &Data,
    robot_geom: &[bool],
    hand_geom: &[bool],
    obstacle: &[bool],
    object_geom: &[bool],
    hand_object: bool,
) -> bool {
    data.contacts().any(|c| {
        let [g0, g1] = c.geom;
        let pair = |r: usize, o: usize| {
            robot_geom[r] && obstacle[o] && (hand_object || !(hand_geom[r] && object_geom[o]))
        };
        c.dist < -1e-4 && (pair(g0, g1) || pair(g1, g0))
    })
}

struct RobotCheck {
    data: Data,
    robot_geom: Vec<bool>,
    hand_geom: Vec<bool>,
    obstacle: Vec<bool>,
    object_geom: Vec<bool>,
}

impl RobotCheck {
    fn new(model: Arc<crate::mujoco::Model>, scene: &Scene) -> Result<RobotCheck, PlanError> {
        let n = model.ngeom();
        let base = model.id(ObjType::Body, "wam_base")?;
        let below = |mut b: usize, root: usize| loop {
            if b == root {
                return true;
            }
            match model.body_parent(b) {
                Some(p) if p != b => b = p,
                _ => return false,
            }
        };
        let mut robot_geom = vec![false; n];
        let mut hand_geom = vec![false; n];
        let mut obstacle = vec![false; n];
        let mut object_geom = vec![false; n];
        let table = model.id(ObjType::Geom, "table_top").ok();
        for g in 0..n {
            let b = model.geom_body(g).unwrap_or(0);
            if b == scene.object_body {
                object_geom[g] = true;
                obstacle[g] = true;
            } else if Some(g) == table {
                obstacle[g] = true;
            } else if b != base && below(b, base) {
                robot_geom[g] = true;
                hand_geom[g] = below(b, scene.hand.palm_body);
            }
        }
        Ok(RobotCheck {
            data: Data::new(model)?,
            robot_geom,
            hand_geom,
            obstacle,
            object_geom,
        })
    }

    fn collides(
        &mut self,
        scene: &Scene,
        q: &[f64; WAM_DOF],
        posture: &HandPosture,
        hand_object: bool,
    ) -> Result<bool, PlanError> {
        scene.wam.set_q(&mut self.data, q);
        scene
            .hand
            .set_posture(&scene.model, &mut self.data, posture)?;
        scene.place_object(&mut self.data, 0.0, 0.0, 0.0);
        self.data.collision()?;
        Ok(robot_collides(
            &self.data,
            &self.robot_geom,
            &self.hand_geom,
            &self.obstacle,
            &self.object_geom,
            hand_object,
        ))
    }
}

/// The preshape: each finger opened from `closed` until it clears the object by `margin` at the grasp pose
/// and along the reach; `None` if the palm hits the object on the way.
fn preshape(
    probe: &mut HandProbe,
    object: &ObjectScene,
    config: &PlannerConfig,
    palm: &Isometry3<f64>,
    closed: &HandPosture,
) -> Result<Option<(HandPosture, [bool; 3])>, PlanError> {
    let t = &config.timing;
    let a_world = object.scene.object_nominal.rotation * (palm.rotation * Vector3::z());
    let y_world = object.scene.object_nominal.rotation * (palm.rotation * Vector3::y());
    let offset_world = t.start_offset(&a_world, &y_world);
    let offset = object.scene.object_nominal.rotation.inverse() * offset_world;
    let n = (offset.norm() / 0.01).ceil().max(1.0) as usize;
    let path: Vec<Isometry3<f64>> = (0..=n)
        .map(|k| Translation3::from(offset * (k as f64 / n as f64)) * palm)
        .collect();
    let margin = config.preshape_margin;
    let tol = config.probe.touch_tolerance;
    // The palm (with the fingers fully open) must not hit the object on the way in.
    let open = [closed[0], 0.0, 0.0, 0.0];
    for p in &path[1..] {
        probe.set(p, &open)?;
        if probe.min_distance(|l| l == HandLink::Palm) < 0.0 {
            return Ok(None);
        }
    }
    let mut pre = open;
    let mut clear = [false; 3];
    for k in 1..=3usize {
        let finger = HandLink::Finger(k as u8);
        let mut flex = closed[k];
        loop {
            let mut posture = open;
            posture[k] = flex;
            let mut ok = true;
            for p in &path {
                probe.set(p, &posture)?;
                if probe.min_distance(|l| l == finger) < margin {
                    ok = false;
                    break;
                }
            }
            if ok {
                pre[k] = flex;
                clear[k - 1] = true;
                break;
            }
            if flex <= 0.0 {
                // Not even the open finger clears by the margin: keep it open if it does not touch.
                for p in &path[1..] {
                    probe.set(p, &open)?;
                    if probe.min_distance(|l| l == finger) < tol.min(0.0) {
                        return Ok(None);
                    }
                }
                pre[k] = 0.0;
                break;
            }
            flex = (flex - 0.1).max(0.0);
        }
    }
    Ok(Some((pre, clear)))
}

fn rotation_angle_deg(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    a.rotation.angle_to(&b.rotation).to_degrees()
}

/// The ordering of scored candidates, a total order: the ranking quality to 1e-3 (ε is ~0.1 for good grasps,
/// so this is ~1 %: differences below it are numerical noise of symmetric poses), the other quality to 1e-4,
/// then the most direct approach (smallest |azimuth| + elevation, the reach straight ahead of the robot),
/// then the smallest roll, then the candidate order.
fn rank_key(s: &Scored, rank_by: RankBy) -> (i64, i64, i64, i64, usize) {
    let q = |x: f64, res: f64| -> i64 { -((x / res).round() as i64) };
    let (first, second) = match rank_by {
        RankBy::Epsilon | RankBy::Robustness => (q(s.epsilon, 1e-3), q(s.volume, 1e-4)),
        RankBy::Volume => (q(s.volume, 1e-4), q(s.epsilon, 1e-3)),
    };
    let a = &s.approach;
    let directness = ((a.azimuth_deg.abs() + a.elevation_deg.abs()) * 10.0).round() as i64;
    let roll = (a.roll_deg.rem_euclid(360.0) * 10.0).round() as i64;
    (first, second, directness, roll, s.index)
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

/// The probe's model of `object`'s scene: its geoms sense the hand within the configured range.
fn probe_model(object: &ObjectScene, config: &PlannerConfig) -> Result<Arc<ProbeModel>, PlanError> {
    let object_geoms: Vec<usize> = object.shape.geoms.iter().map(|g| g.id).collect();
    Ok(Arc::new(ProbeModel::new(
        object.compile_model()?,
        &object.scene,
        &object_geoms,
        config.probe,
    )?))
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
            .map_err(|e| ObjectError::InvalidObject {
                path: object.path.display().to_string(),
                reason: format!("no torque length: {e}"),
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
    let accepted = accept_in_rank_order(object, config, &probe_model, &scored, &mut rejections)?;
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
        });
    }
    Ok(report)
}

/// What to try when no candidate passed, from the object's size and the filter that rejected the most.
fn failure_hint(object: &ObjectScene, config: &PlannerConfig, rejections: &Rejections) -> String {
    // The BarrettHand closes on objects up to about 20 cm across (F3 opposite F1/F2 at 10 cm apart on
    // 14 cm fingers, barrett.md); the narrowest horizontal width is what a side grasp must span.
    let points = object.shape.surface_points();
    let width = |dir: Vector3<f64>| {
        let (lo, hi) = points.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            let v = p.coords.dot(&dir);
            (lo.min(v), hi.max(v))
        });
        hi - lo
    };
    let narrowest = (0..36)
        .map(|k| {
            let t = (k as f64 * 5.0).to_radians();
            width(Vector3::new(t.cos(), t.sin(), 0.0))
        })
        .fold(f64::MAX, f64::min);
    let height = width(Vector3::z());
    let mut tips = Vec::new();
    if narrowest > 0.20 {
        tips.push(format!(
            "the object is {:.0} cm wide at its narrowest, wider than the hand's span of about 20 cm: grasp a \
             narrower part or scale the object",
            narrowest * 100.0
        ));
    } else if narrowest < 0.015 && height < 0.015 {
        tips.push(
            "the object is thinner than 1.5 cm: the fingers cannot find force closure on it".into(),
        );
    }
    // The hint follows the furthest stage any candidate reached: execution in simulation, then the grasp
    // wrench space, then the geometry of the approach.
    let counts = rejections.counts();
    let count = |reasons: &[&str]| -> usize {
        reasons
            .iter()
            .map(|r| counts.get(r).copied().unwrap_or(0))
            .sum()
    };
    let executed = count(&[
        "nominal roll-out fails",
        "knife-edge: fails at small object offsets",
        "unstable in the hand",
    ]);
    let gws = count(&[
        "no force closure",
        "too few contacts",
        "approach misses the object",
    ]);
    let reach = count(&["out of the arm's reach"]);
    let table = count(&["open hand below the table", "closed hand below the table"]);
    if executed > 0 {
        tips.push(format!(
            "{executed} candidates reached the simulation and failed there: try --fine, --min-robustness below \
             {}, or wider stability limits (--max-close-turn-deg, --max-lift-turn-deg, --max-lift-shift-mm; \
             --no-stability-check shows the grasps with their turns)",
            config.min_robustness
        ));
    } else if gws > 0 {
        tips.push(format!(
            "{gws} candidates touched the object without force closure: try --fine (a denser grid of approaches)"
        ));
    } else if reach >= table && reach > 0 {
        tips.push(format!(
            "{reach} candidates are out of the WAM's reach: move the object's nominal place (docs/objects.md)"
        ));
    } else if table > 0 {
        tips.push(format!(
            "{table} candidates put the hand below the table: raise the object or allow approaches from above \
             (--elevation-deg)"
        ));
    }
    if config.azimuth_range_deg.is_some() || config.elevation_range_deg.is_some() {
        tips.push("the approach filters (--azimuth-deg, --elevation-deg) leave few directions: widen them".into());
    }
    if tips.is_empty() {
        "try --fine".into()
    } else {
        format!("try: {}", tips.join("; "))
    }
}

/// The reason recorded for candidates after the search had its grasps.
pub const NOT_EXAMINED: &str = "not examined (enough grasps accepted before it)";

/// Phase 1, in parallel: every candidate approach closed kinematically on the object and scored (ε,
/// volume); the force-closure grasps in rank order, and why the others were rejected.
fn probe_all(
    object: &ObjectScene,
    config: &PlannerConfig,
    probe_model: &Arc<ProbeModel>,
    frame: &WrenchFrame,
) -> Result<(Vec<Scored>, Rejections), PlanError> {
    let cands = candidates(object, config);
    // Collected in candidate order, whatever the thread count.
    let results: Vec<Result<(Vec<Scored>, Rejections), PlanError>> = cands
        .par_iter()
        .enumerate()
        .map_init(
            || HandProbe::new(probe_model.clone()),
            |probe, (i, cand)| {
                let probe = probe
                    .as_mut()
                    .map_err(|e| PlanError::Mujoco(e.to_string()))?;
                let mut rej = Rejections::default();
                let found = probe_candidate(probe, object, frame, config, (i, cand), &mut rej)?;
                let mut scored = Vec::new();
                for p in found {
                    let Probed {
                        candidate,
                        approach,
                        palm,
                        closed,
                        contacts,
                        quality: q,
                    } = p;
                    probe.set(&palm, &closed)?;
                    scored.push(Scored {
                        index: candidate,
                        approach,
                        palm_in_object: palm,
                        closed,
                        contacts,
                        segments: probe.finger_segments(),
                        epsilon: q.epsilon,
                        volume: q.volume,
                    });
                }
                Ok((scored, rej))
            },
        )
        .collect();
    let mut rejections = Rejections::default();
    let mut scored = Vec::new();
    for r in results {
        let (s, rej) = r?;
        scored.extend(s);
        rejections.0.extend(rej.0);
    }
    scored.sort_by_key(|s| rank_key(s, config.rank_by));
    Ok((scored, rejections))
}

/// What phase 2 checks a candidate with: the arm's IK, the robot's collision check and a hand probe.
struct Vetting {
    symmetric: bool,
    posture: [f64; 7],
    ik: Ik,
    check: RobotCheck,
    probe: HandProbe,
}

/// Phase 2, sequential in rank order: candidates that are not near-duplicates of an accepted one are vetted
/// ([`vet`]) until [`PlannerConfig::top`] are accepted ([`ROBUSTNESS_POOL`] × top with
/// [`RankBy::Robustness`]); the accepted ones are then ordered with every grasp that passes its lift check
/// before every grasp that fails it (and, with [`RankBy::Robustness`], by robustness first), keeping the
/// quality order otherwise, and ranked 1, 2, … in that order.
fn accept_in_rank_order(
    object: &ObjectScene,
    config: &PlannerConfig,
    probe_model: &Arc<ProbeModel>,
    scored: &[Scored],
    rejections: &mut Rejections,
) -> Result<Vec<PlannedGrasp>, PlanError> {
    let scene = &object.scene;
    let posture = scene.reach_posture();
    let mut tools = Vetting {
        posture,
        ik: Ik::new(
            scene.model.clone(),
            scene.wam.clone(),
            scene.hand.palm_site,
            posture,
        )?,
        check: RobotCheck::new(probe_model.model(), scene)?,
        probe: HandProbe::new(probe_model.clone())?,
        symmetric: symmetric_about_z(&object.shape),
    };
    let wanted = match config.rank_by {
        RankBy::Robustness => config.top.saturating_mul(ROBUSTNESS_POOL),
        _ => config.top,
    };
    let mut accepted: Vec<(usize, PlannedGrasp)> = Vec::new();
    let mut accepted_poses: Vec<(Isometry3<f64>, f64)> = Vec::new();
    for s in scored {
        if accepted.len() >= wanted {
            rejections.add(s.index, &s.approach, NOT_EXAMINED);
            continue;
        }
        let duplicate = accepted_poses.iter().any(|(p, spread)| {
            (spread - s.approach.spread).abs() < 0.1
                && (p.translation.vector - s.palm_in_object.translation.vector).norm()
                    < config.min_separation
                && rotation_angle_deg(p, &s.palm_in_object) < config.min_separation_deg
        });
        if duplicate {
            rejections.add(s.index, &s.approach, "duplicate");
            continue;
        }
        match vet(&mut tools, object, config, s)? {
            Ok(g) => {
                accepted_poses.push((s.palm_in_object, s.approach.spread));
                accepted.push((s.index, g));
            }
            Err((why, detail)) => rejections.add_detail(s.index, &s.approach, why, detail),
        }
    }
    // Quality order is the order of acceptance; sort_by_key is stable.
    let fails_lift = |g: &PlannedGrasp| g.validation_lift == Some(false);
    match config.rank_by {
        RankBy::Robustness => accepted.sort_by_key(|(_, g)| {
            let r = g.definition.robustness.unwrap_or(0.0);
            (fails_lift(g), -((r * 1e6).round() as i64))
        }),
        _ => accepted.sort_by_key(|(_, g)| fails_lift(g)),
    }
    for (index, g) in accepted.drain(config.top.min(accepted.len())..) {
        rejections.add_detail(
            index,
            &g.approach,
            "less robust than the kept grasps",
            format!("robustness {:.3}", g.definition.robustness.unwrap_or(0.0)),
        );
    }
    Ok(accepted
        .into_iter()
        .enumerate()
        .map(|(i, (_, mut g))| {
            g.definition.rank = i + 1;
            g
        })
        .collect())
}

/// One scored candidate through IK, the reach path, the robot's collisions, closing in simulation and (with
/// [`PlannerConfig::validate`]) the initial policy's roll-outs: the planned grasp of `rank`, or why it is
/// rejected.
fn vet(
    tools: &mut Vetting,
    object: &ObjectScene,
    config: &PlannerConfig,
    s: &Scored,
) -> Result<Result<PlannedGrasp, (&'static str, String)>, PlanError> {
    let no = |why: &'static str| Ok(Err((why, String::new())));
    let scene = &object.scene;
    let goal = scene.object_nominal * s.palm_in_object;
    let Ok(sol) = tools.ik.solve(&goal, &tools.posture) else {
        return no("out of the arm's reach");
    };
    let Some((pre, clear)) = preshape(
        &mut tools.probe,
        object,
        config,
        &s.palm_in_object,
        &s.closed,
    )?
    else {
        return no("reach path hits the object");
    };
    if tools.check.collides(scene, &sol.q, &pre, true)? {
        return no("robot collides at the preshape");
    }
    if tools.check.collides(scene, &sol.q, &s.closed, false)? {
        return no("robot collides at the closed grasp");
    }
    let grasp: HandPosture = [
        s.closed[0],
        (s.closed[1] + config.squeeze).min(MAX_FLEX),
        (s.closed[2] + config.squeeze).min(MAX_FLEX),
        (s.closed[3] + config.squeeze).min(MAX_FLEX),
    ];
    let mut definition = GraspDefinition {
        object: object.name.clone(),
        rank: 0,
        palm_in_object: Pose::from_isometry(&s.palm_in_object),
        preshape: pre,
        grasp,
        object_in_palm: [0.0; 3],
        epsilon: s.epsilon,
        volume: s.volume,
        contacts: s.contacts.len(),
        robustness: None,
        object_file: object.embedded.clone(),
    };
    let Ok((reference, simulated)) =
        closed_grasp_reference(scene, &definition, config.timing.duration / 2.0)
    else {
        return no("closing in simulation failed");
    };
    definition.object_in_palm = [reference.x, reference.y, reference.z];
    let (mut err_mm, mut lift, mut trials, mut held) = (None, None, Vec::new(), None);
    if config.validate {
        let st = stability(scene, &definition, config.timing, tools.symmetric)?;
        let outcome = &st.outcome;
        if !outcome.success {
            return Ok(Err((
                "nominal roll-out fails",
                format!("{:.2} mm", outcome.relative_error_mm),
            )));
        }
        if config.require_lift && !outcome.lift {
            return no("nominal roll-out drops the object in the lift");
        }
        if config.check_stability {
            if let Some(why) = st.failure(&config.stability) {
                return Ok(Err(("unstable in the hand", why)));
            }
        }
        err_mm = Some(outcome.relative_error_mm);
        lift = Some(outcome.lift);
        trials = robustness_trials_observed(
            scene,
            &definition,
            config.timing,
            &config.robustness_offsets,
            tools.symmetric,
        )?;
        if config.check_stability {
            if let Some(why) = offsets_failure(&trials, &config.stability) {
                return Ok(Err(("unstable in the hand", why)));
            }
        }
        let fraction = robustness_fraction(&trials);
        if fraction.unwrap_or(1.0) < config.min_robustness {
            return Ok(Err((
                "knife-edge: fails at small object offsets",
                format!(
                    "robustness {:.3}; fails at {}",
                    fraction.unwrap_or(0.0),
                    failed_offsets(&trials)
                ),
            )));
        }
        definition.robustness = fraction;
        held = Some(st);
    }
    Ok(Ok(PlannedGrasp {
        definition,
        approach: s.approach,
        contact_posture: s.closed,
        contacts: s.contacts.clone(),
        finger_segments: s.segments.clone(),
        preshape_clear: clear,
        simulated_contacts: simulated,
        arm_q: sol.q,
        validation_error_mm: err_mm,
        validation_lift: lift,
        robustness_trials: trials,
        stability: held,
    }))
}

/// The robustness check of a grasp: its initial policy (as [`PlannerConfig::validate`] runs it) rolled out
/// with the object moved by each of `offsets` (m) along, and then across, the approach direction projected
/// on the table (world x for an approach from above), in parallel; one trial per roll-out, offsets along
/// first.
pub fn robustness_trials(
    scene: &Scene,
    grasp: &GraspDefinition,
    timing: Timing,
    offsets: &[f64],
) -> Result<Vec<RobustnessTrial>, PlanError> {
    robustness_trials_observed(scene, grasp, timing, offsets, false)
}

/// [`robustness_trials`], each roll-out observed for the stability check (`symmetric` as
/// [`symmetric_about_z`]): the trials also record how far the object turned in the closing hand.
pub fn robustness_trials_observed(
    scene: &Scene,
    grasp: &GraspDefinition,
    timing: Timing,
    offsets: &[f64],
    symmetric: bool,
) -> Result<Vec<RobustnessTrial>, PlanError> {
    if offsets.is_empty() {
        return Ok(Vec::new());
    }
    let approach = scene.object_nominal.rotation
        * (grasp.palm_in_object.to_isometry().rotation * Vector3::z());
    let flat = Vector3::new(approach.x, approach.y, 0.0);
    let along = if flat.norm() > 0.1 {
        flat.normalize()
    } else {
        Vector3::x()
    };
    let across = Vector3::z().cross(&along);
    let shifts: Vec<(f64, f64)> = offsets
        .iter()
        .map(|&d| (d, 0.0))
        .chain(offsets.iter().map(|&d| (0.0, d)))
        .collect();
    let world: Vec<ObjectOffset> = shifts
        .iter()
        .map(|&(u, v)| {
            let d = along * u + across * v;
            ObjectOffset {
                dx: d.x,
                dy: d.y,
                yaw: 0.0,
            }
        })
        .collect();
    let observed = stability_at(scene, grasp, timing, symmetric, &world)?;
    Ok(shifts
        .iter()
        .zip(observed)
        .map(|(&(along, across), st)| RobustnessTrial {
            along,
            across,
            success: st.outcome.success,
            relative_error_mm: st.outcome.relative_error_mm,
            close_turn_deg: st.close_turn_deg,
        })
        .collect())
}

/// The fraction of trials that succeed (`None` without trials).
pub fn robustness_fraction(trials: &[RobustnessTrial]) -> Option<f64> {
    (!trials.is_empty())
        .then(|| trials.iter().filter(|t| t.success).count() as f64 / trials.len() as f64)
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
