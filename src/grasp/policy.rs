//! The grasp policy: a 10-D DMP over the palm's pose and the hand's posture, and how the paper initialises
//! it (Stulp et al. 2011, Sec. IV): a two-phase minimum-jerk trajectory — reach the grasp pose with the hand
//! in its preshape until T/2, then close the hand to the grasp posture while the palm holds still.
//!
//! DMP dimensions: 0–2 palm position (world, m); 3–5 palm orientation as a rotation vector relative to the
//! grasp orientation (`crate::dmp::orientation`; the start orientation equals it, so these dimensions are
//! unscaled by g − y0); 6–9 hand `[spread, f1, f2, f3]` (rad).

use nalgebra::{DVector, Isometry3, Translation3, Vector3};
use serde::{Deserialize, Serialize};

use super::definition::GraspDefinition;
use crate::config::{require, ConfigError};
use crate::dmp::{
    DimSet, Dmp, DmpError, DmpParams, ForcingScaling, Integrator, ParamSelection, PiecewiseMinJerk,
    RelativeOrientation, Trajectory,
};
use crate::robot::HandPosture;

/// Number of DMP dimensions: 3 position + 3 orientation + 4 hand.
pub(crate) const N_DIMS: usize = 10;
/// The palm goal's x and y: the goal entries on the table plane.
pub(crate) const PALM_GOAL_XY: DimSet = DimSet::from_mask(0b11);
/// Dimension groups for exploration noise: position, orientation, hand.
pub const GROUPS: [std::ops::Range<usize>; 3] = [0..3, 3..6, 6..10];

/// Timing and geometry of a grasp movement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Timing {
    /// Movement duration T, s (reach until T/2, close until T).
    pub duration: f64,
    /// The reach starts this far behind the grasp pose along the approach axis, m.
    pub approach_distance: f64,
    /// ... and this far above it, m.
    pub approach_height: f64,
    /// ... and this far to the side of it, m: along `z × approach` (horizontal, to the left of the approach
    /// seen from behind; for a vertical approach, the palm's y axis). Default 0: the reach comes straight along
    /// the approach. The start stays where it is when the goal is shifted (Fig. 6), so this places the arm's
    /// start pose beside the positions tested, as the paper's was (its Sec. V-C).
    #[serde(skip_serializing_if = "is_zero")]
    pub approach_lateral: f64,
    /// DMP integration and IK sample period, s.
    pub plan_dt: f64,
    /// Lift after the grasp, m.
    pub lift_height: f64,
    /// Lift duration, s.
    pub lift_time: f64,
    /// Hold after the lift, s.
    pub hold_time: f64,
}

impl Default for Timing {
    /// T = 3 s, the paper's timing: its fingers differ "around t = 2.0 s" while closing (Fig. 5), and closing
    /// runs from T/2 to T, so 2 s < T < 4 s. With T = 3 s the minimum-jerk closing over 1.5 s peaks at
    /// 1.875 × Δ / 1.5 s, under the real hand's 2.44 rad/s for every posture change of the task (the servo
    /// caps it there anyway: [`crate::robot::FLEX_SPEED_LIMIT`]); the 15 cm reach in 1.5 s is well within
    /// the WAM's speed. The reach starts 15 cm behind and 3 cm above the grasp pose, so the hand arrives on a
    /// path that the object's position spread along and across it can interfere with (the paper's
    /// situation). The lift (10 cm in 0.4 s, then 0.2 s still) only decides the lift success reported beside
    /// the paper's criterion.
    fn default() -> Self {
        Timing {
            duration: 3.0,
            approach_distance: 0.15,
            approach_height: 0.03,
            approach_lateral: 0.0,
            plan_dt: 0.01,
            lift_height: 0.10,
            lift_time: 0.4,
            hold_time: 0.2,
        }
    }
}

impl Timing {
    /// Where the reach starts relative to the grasp pose, world frame, for a grasp whose approach axis (the
    /// palm's z) is `approach` (world frame) and whose palm y axis is `palm_y`.
    pub fn start_offset(&self, approach: &Vector3<f64>, palm_y: &Vector3<f64>) -> Vector3<f64> {
        let mut offset = -approach * self.approach_distance + Vector3::z() * self.approach_height;
        if self.approach_lateral != 0.0 {
            let side = Vector3::z().cross(approach);
            let side = if side.norm() > 1e-9 {
                side.normalize()
            } else {
                *palm_y
            };
            offset += side * self.approach_lateral;
        }
        offset
    }

    /// Checks every field, naming it as the configuration spells it (`timing.duration`).
    pub fn check(&self) -> Result<(), ConfigError> {
        let pos = |name: &str, v: f64, hi: f64| {
            require(
                &format!("timing.{name}"),
                v,
                v.is_finite() && v > 0.0 && v <= hi,
                &format!("a number in (0, {hi}]"),
            )
        };
        pos("duration", self.duration, 60.0)?;
        pos("plan_dt", self.plan_dt, self.duration / 10.0)?;
        pos("lift_time", self.lift_time, 10.0)?;
        for (name, v, lo, hi) in [
            ("approach_distance", self.approach_distance, 0.0, 1.0),
            ("approach_height", self.approach_height, -0.5, 0.5),
            ("approach_lateral", self.approach_lateral, -1.0, 1.0),
            ("lift_height", self.lift_height, 0.0, 0.5),
            ("hold_time", self.hold_time, 0.0, 10.0),
        ] {
            require(
                &format!("timing.{name}"),
                v,
                v.is_finite() && (lo..=hi).contains(&v),
                &format!("a number in [{lo}, {hi}]"),
            )?;
        }
        Ok(())
    }
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// A learned or initial grasp movement, as saved in `policy_*.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspPolicy {
    /// File format tag.
    pub format: String,
    /// The DMP (10 dimensions, see the module docs).
    pub dmp: Dmp,
    /// Orientation dimensions are relative to this (the grasp orientation, world frame).
    pub orientation_reference: RelativeOrientation,
    /// The grasp this policy was initialised from.
    pub grasp: GraspDefinition,
    /// Timing of the movement.
    pub timing: Timing,
    /// Which DMP parameters the optimiser varies: the shape θ (the paper) or θ and the goal.
    #[serde(default = "shape_only")]
    pub parameters: ParamSelection,
}

fn shape_only() -> ParamSelection {
    ParamSelection::Shape
}

/// The `format` tag of policy files.
pub(crate) const POLICY_FORMAT: &str = "pi2grasp-policy-v1";

/// Why a policy could not be built, changed, run or read.
#[derive(Debug, thiserror::Error)]
pub enum PolicyError {
    /// A setting or a number of the policy is out of range, named as a policy file spells it
    /// (`dmp.tau`, `grasp.object_in_palm[2]`, `timing.duration`, …).
    #[error(transparent)]
    Invalid(#[from] ConfigError),
    /// The DMP refused the parameters, the goal or the integration.
    #[error(transparent)]
    Dmp(#[from] DmpError),
    /// A step of building the initial policy failed.
    #[error("{step}: {source}")]
    Build {
        /// Which step (`initial trajectory`, `training the DMP`, `DMP scaling`).
        step: &'static str,
        /// The DMP's error.
        source: DmpError,
    },
    /// The text is not a policy file of this version (not JSON of a policy, another format tag, another
    /// number of dimensions).
    #[error("{0}")]
    Format(String),
}

impl From<PolicyError> for String {
    fn from(e: PolicyError) -> String {
        e.to_string()
    }
}

/// A sampled movement: palm poses and hand targets every `plan_dt`.
#[derive(Debug, Clone)]
pub struct Movement {
    /// Palm poses, world frame.
    pub palm: Vec<Isometry3<f64>>,
    /// Hand targets.
    pub hand: Vec<HandPosture>,
}

impl GraspPolicy {
    /// This policy with the x and y of its palm goal moved by `(dx, dy)` m: the DMP's goal generalises to a
    /// new object position (the paper's Sec. V-C, Fig. 6), every other dimension as learned.
    pub fn with_goal_shift(&self, dx: f64, dy: f64) -> Result<GraspPolicy, PolicyError> {
        let mut p = self.clone();
        let mut g = p.dmp.goal().to_vec();
        g[0] += dx;
        g[1] += dy;
        p.dmp.set_goal(&g)?;
        Ok(p)
    }

    /// The paper's initial policy for `grasp` on an object whose nominal pose is `object_pose`.
    pub fn initial(
        grasp: &GraspDefinition,
        object_pose: &Isometry3<f64>,
        timing: Timing,
    ) -> Result<GraspPolicy, PolicyError> {
        Self::initial_with(grasp, object_pose, timing, DmpParams::default())
    }

    /// [`GraspPolicy::initial`] with given DMP parameters.
    pub fn initial_with(
        grasp: &GraspDefinition,
        object_pose: &Isometry3<f64>,
        timing: Timing,
        dmp_params: DmpParams,
    ) -> Result<GraspPolicy, PolicyError> {
        timing.check()?;
        let goal = object_pose * grasp.palm_in_object.to_isometry();
        let approach = goal.rotation * Vector3::z();
        let start =
            Translation3::from(timing.start_offset(&approach, &(goal.rotation * Vector3::y())))
                * goal;
        let frame = RelativeOrientation::new(goal.rotation);
        let point = |pose: &Isometry3<f64>, hand: &HandPosture| -> DVector<f64> {
            let r = frame.to_rotation_vector(&pose.rotation);
            let t = pose.translation.vector;
            DVector::from_iterator(
                N_DIMS,
                [t.x, t.y, t.z, r.x, r.y, r.z]
                    .into_iter()
                    .chain(hand.iter().copied()),
            )
        };
        let half = timing.duration / 2.0;
        let via = vec![
            point(&start, &grasp.preshape),
            point(&goal, &grasp.preshape),
            point(&goal, &grasp.grasp),
        ];
        let demo = PiecewiseMinJerk::new(via, vec![half, half])
            .and_then(|m| m.sample(timing.plan_dt))
            .map_err(|source| PolicyError::Build {
                step: "initial trajectory",
                source,
            })?;
        let (mut dmp, _report) =
            Dmp::train(dmp_params, &demo).map_err(|source| PolicyError::Build {
                step: "training the DMP",
                source,
            })?;
        // Unscaled forcing terms everywhere: θ is then in the same units across a dimension group, so one
        // calibrated σ per group explores every dimension alike (with g − y0 scaling, the approach axis would
        // get 5× the noise of the vertical one, and the lateral axis, whose g = y0, is unscaled anyway).
        dmp.set_scaling(&[ForcingScaling::Unit; N_DIMS])
            .map_err(|source| PolicyError::Build {
                step: "DMP scaling",
                source,
            })?;
        Ok(GraspPolicy {
            format: POLICY_FORMAT.into(),
            dmp,
            orientation_reference: frame,
            grasp: grasp.clone(),
            timing,
            parameters: ParamSelection::Shape,
        })
    }

    /// The optimised parameters (see [`GraspPolicy::parameters`]).
    pub fn params(&self) -> Vec<f64> {
        self.dmp.params_vector(self.parameters)
    }

    /// Sets the optimised parameters.
    pub fn set_params(&mut self, v: &[f64]) -> Result<(), PolicyError> {
        Ok(self.dmp.set_params_vector(self.parameters, v)?)
    }

    /// Integrates the DMP with parameters `theta` (shape, or shape then goal) over [0, T].
    pub fn trajectory(&self, theta: &[f64]) -> Result<Trajectory, PolicyError> {
        let dmp = self.dmp.with_params(self.parameters, theta)?;
        Ok(dmp.integrate_for(self.timing.plan_dt, self.timing.duration, Integrator::Rk4)?)
    }

    /// The movement the DMP with `theta` produces.
    pub fn movement(&self, theta: &[f64]) -> Result<Movement, PolicyError> {
        let traj = self.trajectory(theta)?;
        Ok(self.movement_of(&traj))
    }

    /// Palm poses and hand targets of a sampled DMP trajectory.
    pub fn movement_of(&self, traj: &Trajectory) -> Movement {
        let ys = &traj.ys;
        let n = ys.nrows();
        let mut palm = Vec::with_capacity(n);
        let mut hand = Vec::with_capacity(n);
        for k in 0..n {
            let r = Vector3::new(ys[(k, 3)], ys[(k, 4)], ys[(k, 5)]);
            let rot = self.orientation_reference.to_quaternion(&r);
            palm.push(Isometry3::from_parts(
                Translation3::new(ys[(k, 0)], ys[(k, 1)], ys[(k, 2)]),
                rot,
            ));
            hand.push([ys[(k, 6)], ys[(k, 7)], ys[(k, 8)], ys[(k, 9)]]);
        }
        Movement { palm, hand }
    }

    /// Saves as pretty JSON.
    pub fn to_json(&self) -> Result<String, PolicyError> {
        crate::report::json::to_string_pretty(self).map_err(|e| PolicyError::Format(e.to_string()))
    }

    /// Loads from JSON, checking the format tag and the dimensions.
    pub fn from_json(text: &str) -> Result<GraspPolicy, PolicyError> {
        let p: GraspPolicy = crate::report::json::from_str(text)
            .map_err(|e| PolicyError::Format(format!("not a pi2grasp policy: {e}")))?;
        if p.format != POLICY_FORMAT {
            return Err(PolicyError::Format(format!(
                "unknown policy format '{}' (expected {POLICY_FORMAT})",
                p.format
            )));
        }
        if p.dmp.n_dims() != N_DIMS {
            return Err(PolicyError::Format(format!(
                "policy DMP has {} dimensions, expected {N_DIMS}",
                p.dmp.n_dims()
            )));
        }
        p.check()?;
        Ok(p)
    }

    /// Checks every number of a loaded policy, naming the first bad field as the file spells it
    /// (`dmp.tau`, `grasp.object_in_palm[2]`, …): the timing ([`Timing::check`]); `dmp.tau` equal to
    /// `timing.duration` (the DMP plays its movement in τ, the task runs it for T); the DMP's start and goal
    /// within reach (palm position within 3 m of the world origin, orientation offsets within 2π, hand
    /// entries within 2π rad), its weights within 10⁶; the orientation reference a unit quaternion; the grasp's
    /// palm pose finite with a nonzero quaternion and within 1 m of the object, its preshape and grasp
    /// postures within the BarrettHand's range (spread 0…π, flexion 0…2.4435 rad: barrett.md), the object
    /// within 0.5 m of the palm, ε and the volume finite and ≥ 0, the robustness in [0, 1]; the parameter
    /// selection valid for 10 dimensions.
    pub fn check(&self) -> Result<(), ConfigError> {
        fn bad(
            field: &str,
            value: impl std::fmt::Display,
            expected: &str,
        ) -> Result<(), ConfigError> {
            Err(ConfigError::range(field, value, expected))
        }
        let within = |field: &str, xs: &[f64], lo: f64, hi: f64, expected: &str| match xs
            .iter()
            .position(|v| !(v.is_finite() && (lo..=hi).contains(v)))
        {
            Some(i) => bad(&format!("{field}[{i}]"), xs[i], expected),
            None => Ok(()),
        };
        self.timing.check()?;
        let tau = self.dmp.tau();
        let t = self.timing.duration;
        if !(tau.is_finite() && (tau - t).abs() <= 1e-9 * t) {
            return bad(
                "dmp.tau",
                tau,
                &format!("the movement's duration, timing.duration = {t} s"),
            );
        }
        let two_pi = 2.0 * std::f64::consts::PI;
        for (name, v) in [("dmp.y0", self.dmp.y0()), ("dmp.goal", self.dmp.goal())] {
            for (range, lo, hi, expected) in [
                (
                    0..3,
                    -3.0,
                    3.0,
                    "a palm position within 3 m of the world origin",
                ),
                (3..6, -two_pi, two_pi, "an orientation offset within 2π rad"),
                (6..10, -two_pi, two_pi, "a hand angle within 2π rad"),
            ] {
                if let Some(i) = range
                    .clone()
                    .find(|&i| !(v[i].is_finite() && (lo..=hi).contains(&v[i])))
                {
                    return bad(&format!("{name}[{i}]"), v[i], expected);
                }
            }
        }
        if let Some((i, w)) = self
            .dmp
            .theta()
            .iter()
            .enumerate()
            .find(|(_, w)| !(w.is_finite() && w.abs() <= 1e6))
        {
            let nb = self.dmp.params().n_basis;
            return bad(
                &format!("dmp.weights[{}][{}]", i / nb, i % nb),
                w,
                "a finite weight within 1e6",
            );
        }
        let r = self.orientation_reference.reference().coords;
        let norm = r.norm();
        if !(r.iter().all(|v| v.is_finite()) && (norm - 1.0).abs() <= 1e-6) {
            return bad(
                "orientation_reference.reference",
                format!("[{}, {}, {}, {}] (norm {norm})", r.x, r.y, r.z, r.w),
                "a unit quaternion",
            );
        }
        let g = &self.grasp;
        within(
            "grasp.palm_in_object.position",
            &g.palm_in_object.position,
            -1.0,
            1.0,
            "a finite offset within 1 m of the object",
        )?;
        let q = &g.palm_in_object.quaternion;
        if !(q.iter().all(|v| v.is_finite()) && q.iter().map(|v| v * v).sum::<f64>() > 1e-12) {
            return bad(
                "grasp.palm_in_object.quaternion",
                format!("[{}, {}, {}, {}]", q[0], q[1], q[2], q[3]),
                "a finite, nonzero quaternion [w, x, y, z]",
            );
        }
        for (name, posture) in [("grasp.preshape", &g.preshape), ("grasp.grasp", &g.grasp)] {
            for (i, (v, hi)) in posture.iter().zip(HAND_RANGE_HIGH).enumerate() {
                if !(v.is_finite() && (-1e-9..=hi + 1e-9).contains(v)) {
                    return bad(
                        &format!("{name}[{i}]"),
                        v,
                        &format!("a finite angle in the BarrettHand's range [0, {hi}] rad"),
                    );
                }
            }
        }
        within(
            "grasp.object_in_palm",
            &g.object_in_palm,
            -0.5,
            0.5,
            "a finite position within 0.5 m of the palm",
        )?;
        for (name, v) in [("grasp.epsilon", g.epsilon), ("grasp.volume", g.volume)] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v, "a finite number >= 0");
            }
        }
        if let Some(r) = g.robustness {
            if !(0.0..=1.0).contains(&r) {
                return bad("grasp.robustness", r, "a fraction in [0, 1]");
            }
        }
        self.parameters
            .check(N_DIMS)
            .map_err(|e| e.within("parameters"))
    }
}

/// The upper ends of the BarrettHand's joint ranges `[spread, f1, f2, f3]`, rad (barrett.md: spread 0…π,
/// flex 0…140° = 2.4435 rad); every lower end is 0.
pub(crate) const HAND_RANGE_HIGH: [f64; 4] = [std::f64::consts::PI, 2.4435, 2.4435, 2.4435];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reach_starts_behind_above_and_beside_the_grasp_pose() {
        let straight = Timing::default();
        let a = Vector3::x();
        let y = Vector3::y();
        // Default: 15 cm behind, 3 cm above, nothing to the side.
        let o = straight.start_offset(&a, &y);
        assert!((o - Vector3::new(-0.15, 0.0, 0.03)).norm() < 1e-15);
        let beside = Timing {
            approach_lateral: 0.2,
            ..Timing::default()
        };
        // To the left of the approach (z × x = +y), whatever the palm's y.
        let o = beside.start_offset(&a, &-y);
        assert!((o - Vector3::new(-0.15, 0.2, 0.03)).norm() < 1e-15);
        // A vertical approach has no horizontal left: the palm's y is used.
        let down = -Vector3::z();
        let o = beside.start_offset(&down, &y);
        assert!((o - Vector3::new(0.0, 0.2, 0.15 + 0.03)).norm() < 1e-15);
        // Out of range is refused, naming the field; the default is not written.
        let far = Timing {
            approach_lateral: 2.0,
            ..Timing::default()
        };
        assert_eq!(
            far.check().unwrap_err().key(),
            Some("timing.approach_lateral")
        );
        let text = toml::to_string(&straight).unwrap();
        assert!(!text.contains("approach_lateral"), "{text}");
        assert!(toml::to_string(&beside)
            .unwrap()
            .contains("approach_lateral = 0.2"));
    }
}
