//! # The planner's candidates
//!
//! The hand poses the grasp search ([`super::search`]) tries, GraspIt!-style (Miller & Allen 2004): target
//! points on the object, approach directions (azimuth about world z, downward elevation), rolls of the palm
//! about the approach, finger spreads; see the search's module docs for the conventions.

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

/// Target points: the centre of mass, every geom's centre, and points every `spacing` along each geom's
/// longest axis while they stay 2 cm inside its ends; without near-duplicates (1 cm).
pub(super) fn targets(object: &ObjectScene, spacing: f64) -> Vec<Point3<f64>> {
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
    out
}

/// Every candidate of `config` for `object`, in the search's order (targets, then directions, rolls,
/// spreads), with no standoff yet.
pub(super) fn candidates(object: &ObjectScene, config: &PlannerConfig) -> Vec<Approach> {
    let mut out = Vec::new();
    let directions = config.approach_directions();
    for t in targets(object, config.target_spacing) {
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
