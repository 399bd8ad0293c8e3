//! # A policy's joint trajectory for a real WAM, checked against its limits
//!
//! What `pi2grasp export` writes, as a library: the policy's DMP (its own timing, optionally slowed down by
//! a time scale) is integrated at `1/rate`, followed by the same 0.3 s settle and lift the simulation runs;
//! every palm pose is solved by the same damped-least-squares IK, seeded from the previous sample, to a
//! tolerance far below the simulation's (1e-9 m, 1e-8 rad), so that finite differences at 2 ms measure the
//! motion and not the solver's convergence. Velocities and accelerations are central differences (the
//! trajectory starts and ends at rest). The hand's set-points are formed as the simulated servo forms them
//! ([`servo_setpoints`]). [`JointTrajectory::first_violation`] checks every sample against the WAM's
//! limits, whose values and sources are [`crate::robot::WAM_LIMITS`]:
//! - position: the joint ranges of barrett.md ("Joint limits", \[JHU\]);
//! - velocity: the `velocity` of the joint `<limit>` elements of jhu-lcsr/barrett_model
//!   (`models/components.urdf.xacro`, which barrett.md cites as \[JHU\]): 0.5 rad/s for J1–J3, 0.2 rad/s for
//!   J4–J7; barrett.md itself lists no velocity limit;
//! - acceleration: barrett.md lists no acceleration limit either; what bounds a joint's acceleration is the
//!   torque its motor can give, so the check is the inverse dynamics of the planned motion (MuJoCo's
//!   `mj_inverse` on our model of arm and hand, constraints off, object not carried): the torque
//!   `M(q) q̈ + c(q, q̇) + g(q)` of each joint within its effort limit (barrett.md: "Efforts in \[JHU\]:
//!   60/60/45/20/5/5/5 N·m", the motors' `ctrlrange` in `models/scene_cylinder.xml`);
//! - the BarrettHand: its set-points within its range (spread 0…π, flex 0…2.4435 rad) and speeds
//!   ([`crate::robot::SPEED_LIMITS`]).

use std::path::Path;
use std::sync::Arc;

use super::policy::HAND_RANGE_HIGH;
use super::{GraspPolicy, GraspTask, RotatedGaussian};
use crate::robot::{HandPosture, SPEED_LIMITS, WAM_DOF, WAM_LIMITS};
use crate::scene::Scene;

/// Why a trajectory could not be planned.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The policy's timing at this rate and time scale is refused.
    #[error("at {rate} Hz, time scale {time_scale}: {source}")]
    Timing {
        /// Samples per second.
        rate: f64,
        /// The time scale.
        time_scale: f64,
        /// The timing setting refused.
        source: crate::config::ConfigError,
    },
    /// The policy's scene (or the given model) could not be loaded.
    #[error("the scene: {0}")]
    Scene(String),
    /// The movement could not be planned (IK, the DMP).
    #[error("{0}")]
    Plan(String),
    /// The inverse dynamics failed.
    #[error("the inverse dynamics: {0}")]
    Dynamics(String),
}

/// Which kind of limit a sample breaks: a position limit does not depend on the timing, a velocity limit
/// scales with 1/time-scale, a torque limit only roughly so.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitKind {
    /// A joint's or a hand servo's range.
    Position,
    /// A joint's or a hand servo's speed.
    Velocity,
    /// A joint's effort limit (the torque its acceleration needs).
    Torque,
}

/// How often the servo rule changed the DMP's hand targets.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ServoNotes {
    /// Samples at which a target lay outside the servo's range (clamped onto it).
    pub clamped: usize,
    /// The farthest a target lay outside the range, rad.
    pub farthest: f64,
    /// Samples at which the speed limit held a set-point back.
    pub rate_limited: usize,
}

/// A policy's movement at one rate and time scale: samples, arm and hand trajectories, their derivatives
/// and the arm's torques.
#[derive(Debug, Clone)]
pub struct JointTrajectory {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// Joint positions, rad.
    pub q: Vec<[f64; WAM_DOF]>,
    /// Joint velocities, rad/s.
    pub qd: Vec<[f64; WAM_DOF]>,
    /// Joint accelerations, rad/s².
    pub qdd: Vec<[f64; WAM_DOF]>,
    /// The torques the motion needs, N·m.
    pub torque: Vec<[f64; WAM_DOF]>,
    /// The arm's effort limits, N·m (the model's motor ranges).
    pub torque_limits: [f64; WAM_DOF],
    /// The hand's servo set-points `[spread, f1, f2, f3]`, rad.
    pub hand: Vec<HandPosture>,
    /// Their rates, rad/s.
    pub hand_d: Vec<HandPosture>,
    /// How the servo rule changed the DMP's hand targets.
    pub servo: ServoNotes,
}

/// How far (rad) a hand set-point may lie outside barrett.md's range (a model's `ctrlrange` rounded).
const HAND_RANGE_SLACK: f64 = 0.01;

/// The hand's columns, as `bhand.csv` names them.
pub const HAND_COLUMNS: [&str; 4] = ["spread", "f1", "f2", "f3"];

/// The largest time scale a policy's timing allows: its movement may be slowed to at most 60 s and its
/// lift to at most 10 s ([`crate::grasp::policy::Timing::check`]), and no factor beyond 100 (two decimals,
/// rounded down).
pub fn max_time_scale(policy: &GraspPolicy) -> f64 {
    floor2(
        (60.0 / policy.timing.duration)
            .min(10.0 / policy.timing.lift_time)
            .min(100.0),
    )
}

impl JointTrajectory {
    /// Plans `policy` (already shifted by the object offset) slowed down by `time_scale` and samples it at
    /// `rate` Hz, in the scene of its own object or of `model`.
    pub fn plan(
        policy: &GraspPolicy,
        rate: f64,
        time_scale: f64,
        model: Option<&Path>,
    ) -> Result<JointTrajectory, ExportError> {
        let mut policy = policy.clone();
        let dt = 1.0 / rate;
        let timing_error = |source| ExportError::Timing {
            rate,
            time_scale,
            source,
        };
        policy
            .dmp
            .set_tau(policy.dmp.tau() * time_scale)
            .map_err(|e| ExportError::Plan(format!("time scale {time_scale}: {e}")))?;
        policy.timing.duration *= time_scale;
        policy.timing.lift_time *= time_scale;
        policy.timing.plan_dt = dt;
        policy.timing.check().map_err(timing_error)?;
        let scene = policy
            .grasp
            .scene(model)
            .map_err(|e| ExportError::Scene(e.to_string()))?;
        let theta = policy.params();
        let hold =
            RotatedGaussian::new(0.0, 0.0, 0.0).map_err(|e| ExportError::Plan(e.to_string()))?;
        let task = GraspTask::with_eval_offsets(scene, policy.clone(), Box::new(hold), Vec::new())
            .map_err(|e| ExportError::Plan(e.to_string()))?;
        let mut ik = task
            .scene()
            .palm_ik()
            .map_err(|e| ExportError::Plan(e.to_string()))?;
        ik.options.pos_tol = 1e-9;
        ik.options.rot_tol = 1e-8;
        ik.options.max_iters = 2000;
        let (plan, _) = task
            .plan(&mut ik, &theta)
            .map_err(|e| ExportError::Plan(e.to_string()))?;
        let n = plan.arm.len().min(plan.hand.len());
        let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
        let q = plan.arm[..n].to_vec();
        let (qd, qdd) = derivatives(&q, dt);
        let (hand, servo) = servo_setpoints(&plan.hand[..n], &task.scene().hand.ranges, dt);
        let torque = arm_torques(&policy, model, task.scene(), &q, &qd, &qdd, &hand)?;
        let hand_d = {
            let at = |k: isize| hand[k.clamp(0, n as isize - 1) as usize];
            (0..n as isize)
                .map(|k| {
                    let (p, c) = (at(k - 1), at(k + 1));
                    std::array::from_fn(|j| (c[j] - p[j]) / (2.0 * dt))
                })
                .collect()
        };
        Ok(JointTrajectory {
            t,
            q,
            qd,
            qdd,
            torque,
            torque_limits: task.scene().wam.torque_limits,
            hand,
            hand_d,
            servo,
        })
    }

    /// The largest `|x|` of joint `j` over the samples of `xs` (one of `q`, `qd`, `qdd`, `torque`).
    pub fn peak(xs: &[[f64; WAM_DOF]], j: usize) -> f64 {
        xs.iter().map(|x| x[j].abs()).fold(0.0, f64::max)
    }

    /// The largest ratio of a peak speed (arm joints and hand servos) to its limit: the factor by which the
    /// motion must be slowed for its velocities to fit.
    pub fn speed_ratio(&self) -> f64 {
        let arm = (0..WAM_DOF).map(|j| Self::peak(&self.qd, j) / WAM_LIMITS[j].velocity);
        let hand = (0..4)
            .map(|j| self.hand_d.iter().map(|x| x[j].abs()).fold(0.0, f64::max) / SPEED_LIMITS[j]);
        arm.chain(hand).fold(0.0, f64::max)
    }

    /// The first sample (in time) that breaks a limit, described with its joint, quantity and time.
    pub fn first_violation(&self) -> Option<(LimitKind, String)> {
        for k in 0..self.t.len() {
            let time = self.t[k];
            for (j, lim) in WAM_LIMITS.iter().enumerate() {
                let name = format!("j{}", j + 1);
                let q = self.q[k][j];
                if !(lim.lower..=lim.upper).contains(&q) {
                    return Some((LimitKind::Position, format!(
                        "joint {name} position {q:.4} rad at t = {time:.3} s is outside the WAM's range [{}, {}] rad",
                        lim.lower, lim.upper
                    )));
                }
                if self.qd[k][j].abs() > lim.velocity {
                    return Some((LimitKind::Velocity, format!(
                        "joint {name} velocity {:.4} rad/s at t = {time:.3} s exceeds the WAM's limit {} rad/s",
                        self.qd[k][j], lim.velocity
                    )));
                }
                if self.torque[k][j].abs() > self.torque_limits[j] {
                    return Some((LimitKind::Torque, format!(
                        "joint {name} acceleration needs {:.2} N·m at t = {time:.3} s, beyond the WAM's effort limit {} N·m",
                        self.torque[k][j], self.torque_limits[j]
                    )));
                }
            }
            for (j, col) in HAND_COLUMNS.iter().enumerate() {
                let h = self.hand[k][j];
                if !(h.is_finite()
                    && (-HAND_RANGE_SLACK..=HAND_RANGE_HIGH[j] + HAND_RANGE_SLACK).contains(&h))
                {
                    return Some((LimitKind::Position, format!(
                        "hand column {col} target {h:.4} rad at t = {time:.3} s is outside the BarrettHand's range [0, {}] rad",
                        HAND_RANGE_HIGH[j]
                    )));
                }
                let v = self.hand_d[k][j];
                let limit = SPEED_LIMITS[j];
                if v.abs() > limit * (1.0 + 1e-9) {
                    return Some((LimitKind::Velocity, format!(
                        "hand column {col} moves at {v:.4} rad/s at t = {time:.3} s, beyond the BarrettHand's {limit:.4} rad/s"
                    )));
                }
            }
        }
        None
    }
}

/// What to say about the time scale when the trajectory `planned` (at `time_scale`) breaks a limit of kind
/// `kind`: for velocities, the smallest factor (two decimals, rounded up) that was planned again and passes
/// every limit, or why none was found (up to `max_scale`, [`max_time_scale`]).
pub fn suggest_time_scale(
    policy: &GraspPolicy,
    rate: f64,
    model: Option<&Path>,
    planned: &JointTrajectory,
    time_scale: f64,
    kind: LimitKind,
    max_scale: f64,
) -> Result<String, ExportError> {
    if kind == LimitKind::Position {
        return Ok("a slower --time-scale does not change the positions".into());
    }
    let mut scale = time_scale;
    let mut ratio = planned.speed_ratio();
    for _ in 0..6 {
        let next = ceil2(scale * ratio.max(1.0)).max(ceil2(scale + 0.01));
        if next > max_scale {
            return Ok(format!(
                "no --time-scale up to this policy's largest, {max_scale}, fits the limits"
            ));
        }
        scale = next;
        let p = JointTrajectory::plan(policy, rate, scale, model)?;
        match p.first_violation() {
            None => {
                return Ok(format!(
                    "--time-scale {scale:.2} passes every limit (checked)"
                ))
            }
            Some((LimitKind::Velocity, _)) => ratio = p.speed_ratio(),
            Some((_, why)) => {
                return Ok(format!(
                    "at --time-scale {scale:.2} the velocities fit but {why}"
                ))
            }
        }
    }
    Ok(format!(
        "even --time-scale {scale:.2} does not fit the velocity limits"
    ))
}

/// `x` rounded up to two decimals (a suggested time scale must pass, not fall just short).
fn ceil2(x: f64) -> f64 {
    (x * 100.0 - 1e-9).ceil() / 100.0
}

/// `x` rounded down to two decimals (a stated upper bound must be accepted).
fn floor2(x: f64) -> f64 {
    (x * 100.0 + 1e-9).floor() / 100.0
}

/// The joint torques of the arm that give `q`, `qd`, `qdd` (inverse dynamics, constraints off, the hand
/// held at its planned posture, at rest relative to the flange).
fn arm_torques(
    policy: &GraspPolicy,
    model_path: Option<&Path>,
    scene: &Scene,
    q: &[[f64; WAM_DOF]],
    qd: &[[f64; WAM_DOF]],
    qdd: &[[f64; WAM_DOF]],
    hand: &[HandPosture],
) -> Result<Vec<[f64; WAM_DOF]>, ExportError> {
    let dynamics = |e: &dyn std::fmt::Display| ExportError::Dynamics(e.to_string());
    let mut model = match policy.grasp.scene(model_path) {
        Ok(s) => Arc::try_unwrap(s.model).map_err(|_| dynamics(&"the model is shared"))?,
        Err(e) => return Err(dynamics(&format!("loading the model again: {e}"))),
    };
    model.disable_constraints();
    let model = Arc::new(model);
    let mut data = crate::mujoco::Data::new(model.clone()).map_err(|e| dynamics(&e))?;
    scene.reset(&mut data).map_err(|e| dynamics(&e))?;
    scene.place_object(&mut data, 0.0, 0.0, 0.0);
    let wam = &scene.wam;
    let mut out = Vec::with_capacity(q.len());
    for k in 0..q.len() {
        wam.set_q(&mut data, &q[k]);
        scene
            .hand
            .set_posture(&model, &mut data, &hand[k])
            .map_err(|e| dynamics(&e))?;
        data.qvel_mut().fill(0.0);
        data.qacc_mut().fill(0.0);
        for (j, joint) in wam.joints.iter().enumerate() {
            data.qvel_mut()[joint.dof_adr] = qd[k][j];
            data.qacc_mut()[joint.dof_adr] = qdd[k][j];
        }
        data.inverse().map_err(|e| dynamics(&e))?;
        out.push(std::array::from_fn(|j| {
            data.qfrc_inverse()[wam.joints[j].dof_adr]
        }));
    }
    Ok(out)
}

/// Central differences (one-sided at the ends; the trajectory starts and ends at rest, so the end
/// accelerations use the rest assumption: the sample before the first and after the last equal them).
pub fn derivatives(q: &[[f64; WAM_DOF]], dt: f64) -> (Vec<[f64; WAM_DOF]>, Vec<[f64; WAM_DOF]>) {
    let n = q.len();
    let at = |k: isize| q[k.clamp(0, n as isize - 1) as usize];
    let mut qd = Vec::with_capacity(n);
    let mut qdd = Vec::with_capacity(n);
    for k in 0..n as isize {
        let (a, b, c) = (at(k - 1), at(k), at(k + 1));
        qd.push(std::array::from_fn(|j| (c[j] - a[j]) / (2.0 * dt)));
        qdd.push(std::array::from_fn(|j| {
            (c[j] - 2.0 * b[j] + a[j]) / (dt * dt)
        }));
    }
    (qd, qdd)
}

/// The hand's set-points as the simulated servo forms them from the DMP's targets
/// ([`crate::robot::Hand::command`]): each target clamped to the servo's range, each step limited to the
/// BarrettHand's speed ([`SPEED_LIMITS`] × `dt`), starting at the first target.
pub fn servo_setpoints(
    targets: &[HandPosture],
    ranges: &[[f64; 2]; 4],
    dt: f64,
) -> (Vec<HandPosture>, ServoNotes) {
    let mut notes = ServoNotes::default();
    let mut out: Vec<HandPosture> = Vec::with_capacity(targets.len());
    for (k, target) in targets.iter().enumerate() {
        let mut clamped = false;
        let mut limited = false;
        let next = std::array::from_fn(|i| {
            let [lo, hi] = ranges[i];
            let wanted = target[i].clamp(lo, hi);
            if wanted != target[i] {
                clamped = true;
                notes.farthest = notes.farthest.max((wanted - target[i]).abs());
            }
            match out.last() {
                None => wanted,
                Some(prev) => {
                    let step = SPEED_LIMITS[i] * dt;
                    let moved = (wanted - prev[i]).clamp(-step, step);
                    if moved != wanted - prev[i] {
                        limited = true;
                    }
                    prev[i] + moved
                }
            }
        });
        notes.clamped += clamped as usize;
        notes.rate_limited += (limited && k > 0) as usize;
        out.push(next);
    }
    (out, notes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn central_differences_of_a_parabola_are_exact_inside() {
        let dt = 0.01;
        let q: Vec<[f64; WAM_DOF]> = (0..11)
            .map(|k| {
                let t = k as f64 * dt;
                [t * t; WAM_DOF]
            })
            .collect();
        let (qd, qdd) = derivatives(&q, dt);
        for k in 1..10 {
            let t = k as f64 * dt;
            assert!((qd[k][0] - 2.0 * t).abs() < 1e-9, "{k}: {}", qd[k][0]);
            assert!((qdd[k][3] - 2.0).abs() < 1e-6, "{k}: {}", qdd[k][3]);
        }
    }

    #[test]
    fn the_servo_rule_clamps_and_rate_limits_the_targets() {
        let ranges = [[0.0, 3.0], [0.0, 2.44], [0.0, 2.44], [0.0, 2.44]];
        let dt = 0.002;
        // A jump of the first finger's target: held back to the hand's speed per step; a target beyond
        // the range: clamped.
        let targets = [[0.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 3.0]];
        let (out, notes) = servo_setpoints(&targets, &ranges, dt);
        assert_eq!(out[0], [0.0; 4]);
        assert!(
            (out[1][1] - SPEED_LIMITS[1] * dt).abs() < 1e-15,
            "{:?}",
            out[1]
        );
        assert_eq!(notes.clamped, 1);
        assert!((notes.farthest - (3.0 - 2.44)).abs() < 1e-12);
        assert_eq!(notes.rate_limited, 1);
    }
}
