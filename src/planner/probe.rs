//! Phase 1 of the grasp search ([`super::search`]): every candidate approach line brought into contact
//! with the fixed object by the kinematic probe, backed off to each standoff, checked against the table,
//! closed finger by finger and scored by the grasp wrench space (ε, volume); the force-closure grasps come
//! out in rank order, every other candidate with the reason it was dropped.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Translation3, Vector3};
use rayon::prelude::*;

use super::candidates::{candidates, palm_rotation, Approach};
use super::config::{PlannerConfig, RankBy};
use super::contacts::{HandLink, HandProbe, ProbeContact, ProbeModel};
use super::gws::{self, WrenchFrame};
use super::report::Rejections;
use super::PlanError;
use crate::robot::HandPosture;
use crate::scene::objects::ObjectScene;

/// A candidate after the probe: quality known, not yet checked against the robot.
#[derive(Debug, Clone)]
pub(super) struct Scored {
    pub(super) index: usize,
    pub(super) approach: Approach,
    pub(super) palm_in_object: Isometry3<f64>,
    pub(super) closed: HandPosture,
    pub(super) contacts: Vec<ProbeContact>,
    pub(super) segments: Vec<(HandLink, [f64; 3], [f64; 3])>,
    pub(super) epsilon: f64,
    pub(super) volume: f64,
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

/// The probe's model of `object`'s scene: its geoms sense the hand within the configured range.
pub(super) fn probe_model(
    object: &ObjectScene,
    config: &PlannerConfig,
) -> Result<Arc<ProbeModel>, PlanError> {
    let object_geoms: Vec<usize> = object.shape.geoms.iter().map(|g| g.id).collect();
    Ok(Arc::new(ProbeModel::new(
        object.compile_model()?,
        &object.scene,
        &object_geoms,
        config.probe,
    )?))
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
        let closed = probe.close_until(&palm, &open, config.fingers_stop_at_table)?;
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

/// Phase 1, in parallel: every candidate approach closed kinematically on the object and scored (ε,
/// volume); the force-closure grasps in rank order, and why the others were rejected.
pub(super) fn probe_all(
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

/// The ordering of scored candidates, a total order: the ranking quality to 1e-3 (ε is ~0.1 for good grasps,
/// so this is ~1 %: differences below it are numerical noise of symmetric poses), the other quality to 1e-4,
/// then the most direct approach (smallest |azimuth| + elevation, the reach straight ahead of the robot),
/// then the smallest roll, then the candidate order.
fn rank_key(s: &Scored, rank_by: RankBy) -> (i64, i64, i64, i64, usize) {
    let q = |x: f64, res: f64| -> i64 { -((x / res).round() as i64) };
    let (first, second) = match rank_by {
        RankBy::Epsilon | RankBy::Robustness | RankBy::Capture => {
            (q(s.epsilon, 1e-3), q(s.volume, 1e-4))
        }
        RankBy::Volume => (q(s.volume, 1e-4), q(s.epsilon, 1e-3)),
    };
    let a = &s.approach;
    let directness = ((a.azimuth_deg.abs() + a.elevation_deg.abs()) * 10.0).round() as i64;
    let roll = (a.roll_deg.rem_euclid(360.0) * 10.0).round() as i64;
    (first, second, directness, roll, s.index)
}
