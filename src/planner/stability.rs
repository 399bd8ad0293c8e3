//! # Does the planned grasp hold? A stability check in simulation
//!
//! The grasp-wrench-space qualities ([`super::gws`]) judge the contacts of the kinematic closing where they
//! are; they assume the object does not move while the hand closes. An object can still turn or slide in
//! the closing hand: a palm set against a vertical edge of a box is not an equilibrium, the box turns
//! about 45° until a face lies on the palm, and with the object a few millimetres off its nominal place it
//! turns by a different amount, so its place in the palm at the 3 mm verdict is a matter of chance. The
//! paper's premise is that "the actual grasp that GraspIt! computed is achieved" (Stulp et al. 2011,
//! Sec. V-A) when the object is where the robot believes it is; this module checks that premise for a
//! planned grasp.
//!
//! The check rolls out the learning task's initial policy for the grasp with the object at its nominal
//! pose (the roll-out that the planner's validation makes) and reads the object's pose in the palm frame
//! at three instants: when the hand begins to close (t = T/2, the palm at the grasp pose in the preshape),
//! at the 3 mm verdict (t = T + settle) and at the end of the lift's hold. It reports how far the object
//! turned and how far its centre moved in the palm while the hand closed and settled, and again during the
//! lift. For an object that is rotationally symmetric about its own z axis (every geom a sphere, or a
//! cylinder or capsule on that axis) a spin about that axis changes nothing and is not counted: only the
//! tilt of the axis is.
//!
//! A grasp passes when the closing turns the object by at most [`StabilityLimits::max_close_turn_deg`]
//! and the lift by at most [`StabilityLimits::max_lift_turn_deg`], and the lift moves it by at most
//! [`StabilityLimits::max_lift_shift_mm`]. How far the closing *moves* the object is reported but not
//! limited: a power grasp pulls the object into the palm by design.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011,
//!   Sec. V-A. doi:10.1109/ICRA.2011.5979644
//! - A. T. Miller, P. K. Allen. *GraspIt! A versatile simulator for robotic grasping.* IEEE Robotics
//!   & Automation Magazine 11(4):110–122, 2004 (the static quality this check complements).

use nalgebra::{Isometry3, Vector3};
use serde::{Deserialize, Serialize};

use super::PlanError;
use crate::config::{require, ConfigError};
use crate::grasp::policy::Timing;
use crate::grasp::task::SETTLE_TIME;
use crate::grasp::RotatedGaussian;
use crate::grasp::{GraspDefinition, GraspOutcome, GraspPolicy, GraspTask, ObjectOffset};
use crate::mujoco::GeomKind;
use crate::scene::objects::ObjectShape;
use crate::scene::Scene;

/// The thresholds of the stability check.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StabilityLimits {
    /// Largest turn of the object in the palm while the hand closes and settles, degrees.
    pub max_close_turn_deg: f64,
    /// Largest turn of the object in the palm during the lift and hold, degrees.
    pub max_lift_turn_deg: f64,
    /// Largest move of the object's centre in the palm during the lift and hold, mm.
    pub max_lift_shift_mm: f64,
}

impl Default for StabilityLimits {
    /// 10° while closing, 10° and 10 mm while lifting. Measured on the planner's top 8 grasps of the
    /// shipped objects and the five user objects of issue 22 (`plan --top 8 --min-robustness 0
    /// --no-stability-check`): at the nominal pose the closing turns the object by 0.1–4° (one box grasp
    /// 6.8°), and over the robustness offsets by at most 0.3–0.5° (cylinder, bottle), 1–3.5° (H, T, ball),
    /// 2–9.8° (box, mug) and 12–20° for five grasps of the box, the flat box and the H whose object rocks
    /// off the palm; 10 mm is the lift criterion's own limit (the object moves < 1 cm in the palm), and the
    /// H's and T's grasps that drop the object in the lift move it 13–25 mm first.
    fn default() -> Self {
        StabilityLimits {
            max_close_turn_deg: 10.0,
            max_lift_turn_deg: 10.0,
            max_lift_shift_mm: 10.0,
        }
    }
}

impl StabilityLimits {
    /// Checks every field.
    pub fn check(&self) -> Result<(), PlanError> {
        for (name, v, hi) in [
            ("max_close_turn_deg", self.max_close_turn_deg, 180.0),
            ("max_lift_turn_deg", self.max_lift_turn_deg, 180.0),
            ("max_lift_shift_mm", self.max_lift_shift_mm, 1000.0),
        ] {
            require(
                &format!("stability.{name}"),
                v,
                v.is_finite() && v > 0.0 && v <= hi,
                &format!("a number in (0, {hi}]"),
            )?;
        }
        Ok(())
    }
}

/// What the stability roll-out measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stability {
    /// How far the object turned in the palm from the start of closing to the verdict, degrees.
    pub close_turn_deg: f64,
    /// How far its centre moved in the palm over the same time, mm.
    pub close_shift_mm: f64,
    /// How far it turned in the palm from the verdict to the end of the hold, degrees (NaN: no lift).
    pub lift_turn_deg: f64,
    /// How far its centre moved in the palm over the same time, mm (NaN: no lift).
    pub lift_shift_mm: f64,
    /// The roll-out's outcome (the planner's nominal validation).
    pub outcome: GraspOutcome,
}

impl Stability {
    /// Why the grasp fails `limits` at the nominal pose, or `None` if it passes (the robustness offsets are
    /// checked by [`offsets_failure`]). A lift that was not simulated (its path out
    /// of the arm's reach) is not judged here: the lift check ranks such a grasp below every grasp whose
    /// lift holds.
    pub fn failure(&self, limits: &StabilityLimits) -> Option<String> {
        if self.close_turn_deg.is_nan() || self.close_turn_deg > limits.max_close_turn_deg {
            return Some(format!(
                "the object turns {:.1}° in the closing hand (limit {})",
                self.close_turn_deg, limits.max_close_turn_deg
            ));
        }
        if self.lift_turn_deg > limits.max_lift_turn_deg {
            return Some(format!(
                "the object turns {:.1}° in the hand during the lift (limit {})",
                self.lift_turn_deg, limits.max_lift_turn_deg
            ));
        }
        if self.lift_shift_mm > limits.max_lift_shift_mm {
            return Some(format!(
                "the object moves {:.1} mm in the hand during the lift (limit {})",
                self.lift_shift_mm, limits.max_lift_shift_mm
            ));
        }
        None
    }
}

/// Whether an object is rotationally symmetric about its own z axis (a spin about it is no turn): every
/// geom a sphere centred on the axis, or a cylinder or capsule whose axis is the object's z axis.
pub fn symmetric_about_z(shape: &ObjectShape) -> bool {
    !shape.geoms.is_empty()
        && shape.geoms.iter().all(|g| {
            let t = g.pose.translation.vector;
            let on_axis = t.x.abs() < 1e-6 && t.y.abs() < 1e-6;
            let axis = g.pose.rotation * Vector3::z();
            match g.kind {
                GeomKind::Sphere => on_axis,
                GeomKind::Cylinder | GeomKind::Capsule => on_axis && axis.z.abs() > 1.0 - 1e-9,
                GeomKind::Mesh => mesh_of_revolution(g),
                _ => false,
            }
        })
}

/// Whether a mesh geom is a body of revolution about the object's z axis, as a lathe makes it: its vertices
/// (object frame) lie on rings about the z axis, each ring at one height and one radius (to 0.5 mm) with at
/// least 12 vertices no more than 45° apart (a box's four corners at one radius are no ring), or on the
/// axis itself.
fn mesh_of_revolution(g: &crate::scene::objects::ObjectGeom) -> bool {
    if g.vertices.is_empty() {
        return false;
    }
    let mut rings: Vec<(f64, Vec<(f64, f64)>)> = Vec::new();
    for v in g.vertices.iter() {
        let p = g.pose * v;
        let (r, angle) = (p.x.hypot(p.y), p.y.atan2(p.x));
        if r < 5e-4 {
            continue;
        }
        match rings.iter_mut().find(|(z, _)| (z - p.z).abs() < 5e-4) {
            Some((_, ring)) => ring.push((r, angle)),
            None => rings.push((p.z, vec![(r, angle)])),
        }
    }
    !rings.is_empty()
        && rings.iter().all(|(_, ring)| {
            let r0 = ring[0].0;
            let mut angles: Vec<f64> = ring.iter().map(|q| q.1).collect();
            angles.sort_by(f64::total_cmp);
            let widest = angles
                .windows(2)
                .map(|w| w[1] - w[0])
                .chain([angles[0] + std::f64::consts::TAU - angles[angles.len() - 1]])
                .fold(0.0, f64::max);
            ring.len() >= 12
                && ring.iter().all(|q| (q.0 - r0).abs() < 5e-4)
                && widest <= std::f64::consts::FRAC_PI_4 + 1e-9
        })
}

/// The angle between two poses of the object in the palm, degrees; with `symmetric`, only the tilt of the
/// object's z axis.
fn turn_deg(a: &Isometry3<f64>, b: &Isometry3<f64>, symmetric: bool) -> f64 {
    if symmetric {
        let za = a.rotation * Vector3::z();
        let zb = b.rotation * Vector3::z();
        za.dot(&zb).clamp(-1.0, 1.0).acos().to_degrees()
    } else {
        a.rotation.angle_to(&b.rotation).to_degrees()
    }
}

/// Rolls out the initial policy of `grasp` with the object at its nominal pose (reach, close, settle, lift
/// and hold) and measures how the object moves in the palm; `symmetric` as [`symmetric_about_z`].
pub fn stability(
    scene: &Scene,
    grasp: &GraspDefinition,
    timing: Timing,
    symmetric: bool,
) -> Result<Stability, PlanError> {
    let nominal = ObjectOffset {
        dx: 0.0,
        dy: 0.0,
        yaw: 0.0,
    };
    let mut out = stability_at(scene, grasp, timing, symmetric, &[nominal])?;
    out.pop()
        .ok_or_else(|| PlanError::Mujoco("stability roll-out missing".into()))
}

/// [`stability`] with the object at each of `offsets` (world frame), in parallel; one result per offset,
/// in order.
pub(crate) fn stability_at(
    scene: &Scene,
    grasp: &GraspDefinition,
    timing: Timing,
    symmetric: bool,
    offsets: &[ObjectOffset],
) -> Result<Vec<Stability>, PlanError> {
    use rayon::prelude::*;
    let policy = GraspPolicy::initial(grasp, &scene.object_nominal, timing)
        .map_err(|e| PlanError::InvalidConfig(ConfigError::rule(e)))?;
    let theta = policy.dmp.theta().to_vec();
    let none = RotatedGaussian::new(0.0, 0.0, 0.0)
        .map_err(|e| PlanError::InvalidConfig(ConfigError::rule(e.to_string())))?;
    let task =
        GraspTask::with_eval_offsets(scene.clone(), policy, Box::new(none), offsets.to_vec())?;
    Ok(offsets
        .par_iter()
        .map(|o| observe(&task, scene, &theta, o, timing, symmetric))
        .collect())
}

/// One observed roll-out of `task` and what the object did in the palm.
fn observe(
    task: &GraspTask,
    scene: &Scene,
    theta: &[f64],
    offset: &ObjectOffset,
    timing: Timing,
    symmetric: bool,
) -> Stability {
    let (t_close, t_verdict) = (timing.duration / 2.0, timing.duration + SETTLE_TIME);
    // The object's pose in the palm at the first step at or after each instant, and at the last step.
    let (mut at_close, mut at_verdict, mut last) = (None, None, None);
    let outcome = task.run_observed(theta, offset, |data| {
        let p = scene.palm_pose(data).inverse() * scene.object_pose(data);
        let t = data.time();
        if at_close.is_none() && t >= t_close - 1e-9 {
            at_close = Some(p);
        }
        if at_verdict.is_none() && t >= t_verdict - 1e-9 {
            at_verdict = Some(p);
        }
        last = Some((t, p));
    });
    let (Some(c), Some(v)) = (at_close, at_verdict) else {
        // The roll-out faulted before the verdict: nothing held.
        return Stability {
            close_turn_deg: f64::NAN,
            close_shift_mm: f64::NAN,
            lift_turn_deg: f64::NAN,
            lift_shift_mm: f64::NAN,
            outcome,
        };
    };
    let lifted = outcome.lift_simulated && last.is_some_and(|(t, _)| t > t_verdict + 1e-9);
    let (lift_turn_deg, lift_shift_mm) = match last {
        Some((_, e)) if lifted => (
            turn_deg(&v, &e, symmetric),
            (e.translation.vector - v.translation.vector).norm() * 1e3,
        ),
        _ => (f64::NAN, f64::NAN),
    };
    Stability {
        close_turn_deg: turn_deg(&c, &v, symmetric),
        close_shift_mm: (v.translation.vector - c.translation.vector).norm() * 1e3,
        lift_turn_deg,
        lift_shift_mm,
        outcome,
    }
}

/// Why the robustness check's roll-outs fail the closing-turn limit (the largest turn and its offset), or
/// `None`.
pub fn offsets_failure(
    trials: &[super::search::RobustnessTrial],
    limits: &StabilityLimits,
) -> Option<String> {
    trials
        .iter()
        .filter(|t| t.close_turn_deg > limits.max_close_turn_deg)
        .max_by(|a, b| a.close_turn_deg.total_cmp(&b.close_turn_deg))
        .map(|t| {
            format!(
                "the object turns {:.1}° in the closing hand with the object {:+.1} cm along, {:+.1} cm \
                 across (limit {})",
                t.close_turn_deg,
                t.along * 100.0,
                t.across * 100.0,
                limits.max_close_turn_deg
            )
        })
}

#[cfg(test)]
mod tests {
    use super::mesh_of_revolution;
    use crate::mujoco::GeomKind;
    use crate::scene::objects::ObjectGeom;
    use nalgebra::{Isometry3, Point3};

    fn mesh(vertices: Vec<Point3<f64>>, pose: Isometry3<f64>) -> ObjectGeom {
        ObjectGeom {
            id: 0,
            kind: GeomKind::Mesh,
            size: [0.0; 3],
            pose,
            vertices: vertices.into(),
        }
    }

    /// Rings of `n` vertices at the given (z, r), and the two poles.
    fn lathe(n: usize, rings: &[(f64, f64)]) -> Vec<Point3<f64>> {
        let mut out = vec![Point3::new(0.0, 0.0, -0.1), Point3::new(0.0, 0.0, 0.1)];
        for &(z, r) in rings {
            for k in 0..n {
                let a = k as f64 * std::f64::consts::TAU / n as f64;
                out.push(Point3::new(r * a.cos(), r * a.sin(), z));
            }
        }
        out
    }

    #[test]
    fn a_lathe_mesh_is_round_and_a_box_or_an_off_axis_lathe_is_not() {
        let rings = [(-0.08, 0.035), (0.05, 0.035), (0.08, 0.015)];
        assert!(mesh_of_revolution(&mesh(
            lathe(32, &rings),
            Isometry3::identity()
        )));
        // Too few vertices per ring (a square prism's corners share one radius).
        assert!(!mesh_of_revolution(&mesh(
            lathe(4, &rings),
            Isometry3::identity()
        )));
        // Moved off the object's z axis, or lying on its side.
        let off = Isometry3::translation(0.01, 0.0, 0.0);
        assert!(!mesh_of_revolution(&mesh(lathe(32, &rings), off)));
        let side = Isometry3::rotation(nalgebra::Vector3::x() * std::f64::consts::FRAC_PI_2);
        assert!(!mesh_of_revolution(&mesh(lathe(32, &rings), side)));
        // An ellipse-like ring (radii differ) is no ring.
        let mut squashed = lathe(32, &rings);
        for p in squashed.iter_mut() {
            p.x *= 1.2;
        }
        assert!(!mesh_of_revolution(&mesh(squashed, Isometry3::identity())));
    }
}
