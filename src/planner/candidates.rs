//! # The planner's candidates
//!
//! The hand poses the grasp search ([`super::search`]) tries, GraspIt!-style (Miller & Allen 2004): target
//! points on the object, approach directions (azimuth about world z, downward elevation), rolls of the palm
//! about the approach, finger spreads; see the search's module docs for the conventions. When that grid
//! accepts nothing, the [`SidePass`] tries again from above and oblique, aiming also at the object's upper
//! surface, with standoffs that keep the fingers above the table (issue 36: a can lying on its side, a cone,
//! a banana of capsules).

use nalgebra::{Matrix3, Point3, Rotation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::PlannerConfig;
use crate::mujoco::GeomKind;
use crate::scene::objects::ObjectScene;

/// How a candidate was generated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Approach {
    /// The target point on the approach line, object frame (m).
    pub target: [f64; 3],
    /// Azimuth of the approach direction, degrees.
    pub azimuth_deg: f64,
    /// Downward elevation of the approach direction, degrees.
    pub elevation_deg: f64,
    /// Roll of the palm about it, degrees.
    pub roll_deg: f64,
    /// Finger spread, rad.
    pub spread: f64,
    /// Standoff added to the touching pose, m.
    pub backoff: f64,
}

/// The palm orientation (world) of an approach: z = approach direction, x = rolled reference.
pub fn palm_rotation(azimuth_deg: f64, elevation_deg: f64, roll_deg: f64) -> UnitQuaternion<f64> {
    let (az, el) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
    let a = Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), -el.sin());
    let down = -Vector3::z();
    let proj = down - a * down.dot(&a);
    let x0 = if proj.norm() > 1e-6 {
        proj.normalize()
    } else {
        Vector3::new(-az.cos(), -az.sin(), 0.0)
    };
    let x =
        UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(a), roll_deg.to_radians())
            * x0;
    let y = a.cross(&x);
    let m = Matrix3::from_columns(&[x, y, a]);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m))
}

/// The second pass of the search, run only when the grid accepts nothing, so the grasps of every object the
/// grid can grasp stay as they were. Low, lying, conical and curved objects die in the grid with the hand
/// below the table: a horizontal approach at a target 2–4 cm above the table puts the wrist (r 4.5 cm) under
/// it, and a hand that touches such an object from above closes its fingers into the table. The pass aims at
/// the grid's targets and at the object's upper surface above each of them ([`targets`] with
/// [`PlannerConfig::surface_targets`]), from above and oblique, with finer rolls and spreads and standoffs up to 6 cm, so
/// the fingers close on the object's sides above the table, and each finger stops where it would enter the
/// table (it rests on it, [`PlannerConfig::fingers_stop_at_table`]). Its candidates are numbered after the grid's.
#[derive(Debug, Clone, PartialEq)]
pub struct SidePass {
    /// Downward elevations of the approach, degrees.
    pub elevations_deg: Vec<f64>,
    /// Rolls of the palm about the approach, degrees.
    pub rolls_deg: Vec<f64>,
    /// Standoffs added to the touching pose, m.
    pub backoffs: Vec<f64>,
    /// The pass's robustness floor, at most the grid's [`PlannerConfig::min_robustness`].
    pub min_robustness: f64,
}

impl Default for SidePass {
    /// Elevations 45°, 60°, 75° and from above; rolls every 45°; spreads 0, π/4, π/2; standoffs 0 to 6 cm
    /// every 1 cm; a robustness floor of 0.4 (the grid's is 0.6): a can lying on its side rolls
    /// under the fingers, and its best grasps from above pass 0.4–0.5 of the offsets (measured, issue 36).
    fn default() -> Self {
        SidePass {
            elevations_deg: vec![45.0, 60.0, 75.0, 90.0],
            rolls_deg: (0..8).map(|k| 45.0 * k as f64).collect(),
            backoffs: vec![0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06],
            min_robustness: 0.4,
        }
    }
}

impl SidePass {
    /// The configuration of the pass: `base` with this pass's elevations, rolls and standoffs, surface targets
    /// and fingers that stop at the table on, and no further pass.
    pub fn config(&self, base: &PlannerConfig) -> PlannerConfig {
        PlannerConfig {
            elevations_deg: self.elevations_deg.clone(),
            rolls_deg: self.rolls_deg.clone(),
            backoffs: self.backoffs.clone(),
            spreads: vec![
                0.0,
                std::f64::consts::FRAC_PI_4,
                std::f64::consts::FRAC_PI_2,
            ],
            min_robustness: self.min_robustness.min(base.min_robustness),
            surface_targets: true,
            fingers_stop_at_table: true,
            side_pass: None,
            ..base.clone()
        }
    }
}

/// Target points: the centre of mass, every geom's centre, and points every `spacing` along each geom's
/// longest axis while they stay 2 cm inside its ends; without near-duplicates (1 cm). With `surface`, each is
/// followed by the highest surface point within 1.5 cm of it horizontally (object frame, z up as it stands).
pub(super) fn targets(object: &ObjectScene, spacing: f64, surface: bool) -> Vec<Point3<f64>> {
    let mut out = vec![object.shape.centre];
    let mut push = |c: Point3<f64>| {
        if out.iter().all(|p| (p - c).norm() > 0.01) {
            out.push(c);
        }
    };
    for g in &object.shape.geoms {
        push(Point3::from(g.pose.translation.vector));
    }
    if spacing > 0.0 {
        for g in &object.shape.geoms {
            let [a, b, c] = g.size;
            let (axis, half) = match g.kind {
                GeomKind::Box => {
                    let (i, h) = [a, b, c]
                        .into_iter()
                        .enumerate()
                        .fold((0, 0.0), |m, (i, h)| if h > m.1 { (i, h) } else { m });
                    (Vector3::ith(i, 1.0), h)
                }
                GeomKind::Cylinder | GeomKind::Capsule => (Vector3::z(), b),
                _ => continue,
            };
            let dir = g.pose.rotation * axis;
            let centre = Point3::from(g.pose.translation.vector);
            let mut k = 1.0;
            while k * spacing <= half - 0.02 {
                push(centre + dir * (k * spacing));
                push(centre - dir * (k * spacing));
                k += 1.0;
            }
        }
    }
    if surface {
        let points = object.shape.surface_points();
        let mut with_upper = Vec::with_capacity(2 * out.len());
        for t in &out {
            with_upper.push(*t);
            let top = points
                .iter()
                .filter(|p| (p.x - t.x).hypot(p.y - t.y) < 0.015)
                .map(|p| p.z)
                .fold(f64::NEG_INFINITY, f64::max);
            let upper = Point3::new(t.x, t.y, top);
            if top.is_finite() && with_upper.iter().all(|p| (p - upper).norm() > 0.01) {
                with_upper.push(upper);
            }
        }
        out = with_upper;
    }
    out
}

/// Every candidate of `config` for `object`, in the search's order (targets, then directions, rolls,
/// spreads), with no standoff yet.
pub(super) fn candidates(object: &ObjectScene, config: &PlannerConfig) -> Vec<Approach> {
    let mut out = Vec::new();
    let directions = config.approach_directions();
    for t in targets(object, config.target_spacing, config.surface_targets) {
        for &(az, el) in &directions {
            for &roll in &config.rolls_deg {
                for &spread in &config.spreads {
                    out.push(Approach {
                        target: [t.x, t.y, t.z],
                        azimuth_deg: az,
                        elevation_deg: el,
                        roll_deg: roll,
                        spread,
                        backoff: 0.0,
                    });
                }
            }
        }
    }
    out
}
