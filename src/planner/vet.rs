//! Phase 2 of the grasp search ([`super::search`]): the scored candidates in rank order, each checked
//! against the robot until enough are accepted: not a near-duplicate of an accepted grasp, reachable by the
//! WAM's IK from the reach posture, a preshape that clears the object along the reach, no collision of arm
//! or hand with the table or the object, closing in simulation, and (when validating) the initial policy's
//! nominal roll-out, the stability check and the robustness trials ([`super::robustness`]).

use std::sync::{Arc, Mutex};

use rayon::prelude::*;

use nalgebra::{Isometry3, Translation3, Vector3};

use super::capture::capture;
use super::config::{PlannerConfig, RankBy, ROBUSTNESS_POOL};
use super::contacts::{HandLink, HandProbe, ProbeModel, MAX_FLEX};
use super::probe::Scored;
use super::report::Rejections;
use super::robustness::{failed_offsets, robustness_fraction, robustness_trials_observed};
use super::search::PlannedGrasp;
use super::stability::{offsets_failure, stability, symmetric_about_z};
use super::PlanError;
use crate::grasp::{closed_grasp_reference, GraspDefinition, Pose};
use crate::mujoco::{Data, ObjType};
use crate::robot::{HandPosture, Ik, WAM_DOF};
use crate::scene::objects::ObjectScene;
use crate::scene::Scene;

/// The reason recorded for candidates after the search had its grasps.
pub const NOT_EXAMINED: &str = "not examined (enough grasps accepted before it)";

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
pub(super) fn preshape(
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

/// What phase 2 checks a candidate with: the arm's IK, the robot's collision check and a hand probe.
struct Vetting {
    symmetric: bool,
    posture: [f64; 7],
    ik: Ik,
    check: RobotCheck,
    probe: HandProbe,
}

/// A candidate's verdict from [`vet`]: its planned grasp, or why it is rejected (and in what detail).
type Vetted = Result<PlannedGrasp, (&'static str, String)>;

/// At most how many candidates phase 2 vets side by side per thread of the pool (a window of them in rank
/// order, see [`accept_in_rank_order`]). Vetting takes from under a millisecond (out of reach) to seconds
/// (the roll-outs of a grasp that closes), so a window of several per thread keeps both cores busy; the
/// window is no larger than the acceptance rate so far says the grasps still wanted need, since what it
/// vets beyond the last grasp wanted is thrown away (logged at debug level: `vetted_ahead_unused`).
const VET_WINDOW_PER_THREAD: usize = 4;

/// Whether candidate `s` is a near-duplicate of a grasp accepted before it (`accepted`: palm poses and
/// spreads): the same spread within 0.1 rad, the palm within [`PlannerConfig::min_separation`] and
/// [`PlannerConfig::min_separation_deg`].
fn is_duplicate(accepted: &[(Isometry3<f64>, f64)], config: &PlannerConfig, s: &Scored) -> bool {
    accepted.iter().any(|(p, spread)| {
        (spread - s.approach.spread).abs() < 0.1
            && (p.translation.vector - s.palm_in_object.translation.vector).norm()
                < config.min_separation
            && rotation_angle_deg(p, &s.palm_in_object) < config.min_separation_deg
    })
}

/// Phase 2, in rank order: candidates that are not near-duplicates of an accepted one are vetted
/// ([`vet`]) until [`PlannerConfig::top`] are accepted ([`ROBUSTNESS_POOL`] × top with
/// [`RankBy::Robustness`]); the accepted ones are then ordered with every grasp that passes its lift check
/// before every grasp that fails it (and, with [`RankBy::Robustness`], by robustness first), keeping the
/// quality order otherwise, and ranked 1, 2, … in that order.
///
/// On more than one thread the candidates are vetted a window at a time (up to [`VET_WINDOW_PER_THREAD`]
/// per thread), side by side, and their verdicts then taken in rank order exactly as one after the other
/// would give them: [`vet`] depends on its candidate only (the tools it uses hold no state from one
/// candidate to the next), so the accepted grasps, their order and every rejection are those of one thread.
pub(super) fn accept_in_rank_order(
    object: &ObjectScene,
    config: &PlannerConfig,
    probe_model: &Arc<ProbeModel>,
    scored: &[Scored],
    rejections: &mut Rejections,
) -> Result<Vec<PlannedGrasp>, PlanError> {
    let scene = &object.scene;
    let tools = || -> Result<Vetting, PlanError> {
        let posture = scene.reach_posture();
        Ok(Vetting {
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
        })
    };
    // Tools for the threads that vet: taken from here, made when none is free, put back after use.
    let spare = Mutex::new(vec![tools()?]);
    let vet_one = |s: &Scored| -> Result<Vetted, PlanError> {
        let taken = spare.lock().unwrap_or_else(|e| e.into_inner()).pop();
        let mut t = match taken {
            Some(t) => t,
            None => tools()?,
        };
        let vetted = vet(&mut t, object, config, s);
        spare.lock().unwrap_or_else(|e| e.into_inner()).push(t);
        vetted
    };
    let wanted = match config.rank_by {
        RankBy::Robustness | RankBy::Capture => config.top.saturating_mul(ROBUSTNESS_POOL),
        _ => config.top,
    };
    let most = match rayon::current_num_threads() {
        1 => 1,
        n => VET_WINDOW_PER_THREAD * n,
    };
    let mut accepted: Vec<(usize, PlannedGrasp)> = Vec::new();
    let mut accepted_poses: Vec<(Isometry3<f64>, f64)> = Vec::new();
    // Vetted so far (verdicts taken), and the vets made ahead that were not used.
    let (mut taken, mut unused) = (0usize, 0usize);
    let mut next = 0;
    while next < scored.len() {
        if accepted.len() >= wanted {
            for s in &scored[next..] {
                rejections.add(s.index, &s.approach, NOT_EXAMINED);
            }
            break;
        }
        // As many ahead as the acceptance rate so far says are needed for the grasps still wanted (a
        // Laplace estimate, so the first window holds as many as are wanted), at least one, at most `most`.
        let rate = (accepted.len() + 1) as f64 / (taken + 1) as f64;
        let still = (wanted - accepted.len()) as f64;
        let window = ((still / rate).ceil() as usize).clamp(1, most);
        let chunk = &scored[next..(next + window).min(scored.len())];
        next += chunk.len();
        // Vetted ahead, side by side: every candidate of the window that is not already a near-duplicate
        // of an accepted grasp (one accepted earlier in this window may still make it one: its result is
        // then dropped below, as is that of a candidate after the last one wanted).
        let mut ahead: Vec<Option<Result<Vetted, PlanError>>> = chunk
            .par_iter()
            .map(|s| (!is_duplicate(&accepted_poses, config, s)).then(|| vet_one(s)))
            .collect();
        // In rank order, as if vetted one after the other.
        for (k, s) in chunk.iter().enumerate() {
            if accepted.len() >= wanted {
                unused += usize::from(ahead[k].is_some());
                rejections.add(s.index, &s.approach, NOT_EXAMINED);
                continue;
            }
            if is_duplicate(&accepted_poses, config, s) {
                unused += usize::from(ahead[k].is_some());
                rejections.add(s.index, &s.approach, "duplicate");
                continue;
            }
            let vetted = ahead[k]
                .take()
                .expect("a candidate that is not a duplicate now was not one before the window");
            taken += 1;
            match vetted? {
                Ok(g) => {
                    accepted_poses.push((s.palm_in_object, s.approach.spread));
                    accepted.push((s.index, g));
                }
                Err((why, detail)) => rejections.add_detail(s.index, &s.approach, why, detail),
            }
        }
    }
    tracing::debug!(
        object = %object.name,
        vetted = taken,
        vetted_ahead_unused = unused,
        accepted = accepted.len(),
        "planner: vetting done"
    );
    if config.rank_by == RankBy::Capture {
        // Each grasp's capture is its own deterministic stream: computed side by side.
        accepted.par_iter_mut().try_for_each(|(_, g)| {
            g.capture = Some(capture(
                scene,
                &g.definition,
                config.timing,
                &config.capture,
            )?);
            Ok::<(), PlanError>(())
        })?;
    }
    let capture_rate = |g: &PlannedGrasp| g.capture.map_or(0.0, |c| c.rate);
    // Quality order is the order of acceptance; sort_by_key is stable.
    let fails_lift = |g: &PlannedGrasp| g.validation_lift == Some(false);
    match config.rank_by {
        RankBy::Capture => accepted
            .sort_by_key(|(_, g)| (fails_lift(g), -((capture_rate(g) * 1e6).round() as i64))),
        RankBy::Robustness => accepted.sort_by_key(|(_, g)| {
            let r = g.definition.robustness.unwrap_or(0.0);
            (fails_lift(g), -((r * 1e6).round() as i64))
        }),
        _ => accepted.sort_by_key(|(_, g)| fails_lift(g)),
    }
    for (index, g) in accepted.drain(config.top.min(accepted.len())..) {
        match g.capture {
            Some(c) => rejections.add_detail(
                index,
                &g.approach,
                "captures less often than the kept grasps",
                format!("capture {:.3} of {}", c.rate, c.trials),
            ),
            None => rejections.add_detail(
                index,
                &g.approach,
                "less robust than the kept grasps",
                format!("robustness {:.3}", g.definition.robustness.unwrap_or(0.0)),
            ),
        }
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
            // A faulted roll-out has no error to report (NaN): its fault says what happened.
            let detail = match &outcome.fault {
                Some(f) => format!("faulted: {f}"),
                None => format!("{:.2} mm", outcome.relative_error_mm),
            };
            return Ok(Err(("nominal roll-out fails", detail)));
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
        capture: None,
    }))
}
