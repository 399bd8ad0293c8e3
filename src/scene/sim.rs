//! The controlled simulation loop: a joint-space plan tracked by the arm's PD controller and the hand's
//! servos, one `mj_step1` → control → `mj_step2` per physics step (the same work as one `mj_step`: the
//! controller reads `qfrc_bias` and the state that `mj_step1` has just computed).

use crate::mujoco::{Data, Warnings};
use crate::robot::{ArmController, HandPosture, HAND_DOF, WAM_DOF};

use super::Scene;

/// A joint-space plan: arm joint positions and hand servo targets sampled every `dt` seconds from t = 0.
/// Between samples the arm target is interpolated linearly (its velocity is the finite difference); after
/// the last sample both are held.
#[derive(Debug, Clone, PartialEq)]
pub struct JointPlan {
    /// Sample period, s.
    pub dt: f64,
    /// Arm joint positions per sample.
    pub arm: Vec<[f64; WAM_DOF]>,
    /// Hand targets per sample.
    pub hand: Vec<HandPosture>,
}

impl JointPlan {
    /// The plan's duration (time of its last sample).
    pub fn duration(&self) -> f64 {
        self.dt * (self.arm.len().saturating_sub(1)) as f64
    }

    /// Appends `seconds` of holding the last sample.
    pub fn hold(&mut self, seconds: f64) {
        let (Some(&a), Some(&h)) = (self.arm.last(), self.hand.last()) else {
            return;
        };
        let n = (seconds / self.dt).round() as usize;
        self.arm.extend(std::iter::repeat_n(a, n));
        self.hand.extend(std::iter::repeat_n(h, n));
    }

    /// The plan from sample `from` on (its clock restarting at 0 there).
    pub fn tail(&self, from: usize) -> JointPlan {
        let a = from.min(self.arm.len().saturating_sub(1));
        let h = from.min(self.hand.len().saturating_sub(1));
        JointPlan {
            dt: self.dt,
            arm: self.arm[a..].to_vec(),
            hand: self.hand[h..].to_vec(),
        }
    }

    /// The interpolated arm target, its velocity, and the hand target at time `t`.
    #[inline]
    pub fn sample(&self, t: f64) -> ([f64; WAM_DOF], [f64; WAM_DOF], HandPosture) {
        let n = self.arm.len().min(self.hand.len());
        if n == 0 {
            return ([0.0; WAM_DOF], [0.0; WAM_DOF], [0.0; HAND_DOF]);
        }
        let s = (t / self.dt).max(0.0);
        let i = (s.floor() as usize).min(n - 1);
        if i + 1 >= n {
            return (self.arm[n - 1], [0.0; WAM_DOF], self.hand[n - 1]);
        }
        let f = s - i as f64;
        let (a0, a1) = (&self.arm[i], &self.arm[i + 1]);
        let (h0, h1) = (&self.hand[i], &self.hand[i + 1]);
        let q = std::array::from_fn(|k| a0[k] + f * (a1[k] - a0[k]));
        let qd = std::array::from_fn(|k| (a1[k] - a0[k]) / self.dt);
        let h = std::array::from_fn(|k| h0[k] + f * (h1[k] - h0[k]));
        (q, qd, h)
    }
}

/// Why a simulation was stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimFault {
    /// MuJoCo raised an error.
    #[error("MuJoCo error at t = {time:.3} s: {message}")]
    Mujoco {
        /// Simulation time.
        time: f64,
        /// MuJoCo's text.
        message: String,
    },
    /// MuJoCo warned (bad qacc, contact buffer full, ...) or the state became non-finite.
    #[error("unstable simulation at t = {time:.3} s: {warnings}")]
    Unstable {
        /// Simulation time.
        time: f64,
        /// Which warnings fired ("non-finite state" when none did but the state is NaN).
        warnings: String,
    },
}

/// How often (in steps) the loop checks MuJoCo's warning counters.
const CHECK_EVERY: usize = 25;

fn check(data: &Data) -> Result<(), SimFault> {
    let w: Warnings = data.warnings();
    if w.any() {
        return Err(SimFault::Unstable {
            time: data.time(),
            warnings: w.describe(),
        });
    }
    Ok(())
}

/// Tracks `plan` from the current state of `data` for `seconds`, calling `each_step` after every physics
/// step (a closure that does nothing costs nothing). Stops at the first MuJoCo error, warning or NaN.
pub fn run_plan(
    scene: &Scene,
    arm: &ArmController,
    data: &mut Data,
    plan: &JointPlan,
    seconds: f64,
    mut each_step: impl FnMut(&Data),
) -> Result<usize, SimFault> {
    run_plan_until(scene, arm, data, plan, seconds, |d| {
        each_step(d);
        false
    })
    .map(|r| r.steps)
}

/// How far [`run_plan_until`] got.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ran {
    /// Physics steps simulated.
    pub steps: usize,
    /// Whether all `seconds` were simulated (`false`: `stop` ended it).
    pub completed: bool,
}

/// [`run_plan`], ending early after the first step at which `stop` (called after every physics step)
/// returns true. The state is checked for warnings and NaN at the end either way.
pub fn run_plan_until(
    scene: &Scene,
    arm: &ArmController,
    data: &mut Data,
    plan: &JointPlan,
    seconds: f64,
    mut stop: impl FnMut(&Data) -> bool,
) -> Result<Ran, SimFault> {
    let dt = scene.model.timestep();
    let steps = (seconds / dt).round() as usize;
    let t0 = data.time();
    let fault = |data: &Data, e: crate::mujoco::Error| SimFault::Mujoco {
        time: data.time(),
        message: e.to_string(),
    };
    let mut ran = Ran {
        steps,
        completed: true,
    };
    for k in 0..steps {
        data.step1().map_err(|e| fault(data, e))?;
        let (q, qd, h) = plan.sample(data.time() - t0);
        arm.apply(&scene.wam, data, &q, &qd);
        scene.hand.command(data, &h, dt);
        data.step2().map_err(|e| fault(data, e))?;
        let end = stop(data);
        if k % CHECK_EVERY == 0 {
            check(data)?;
        }
        if end {
            ran = Ran {
                steps: k + 1,
                completed: false,
            };
            break;
        }
    }
    check(data)?;
    if !data.state_is_finite() {
        return Err(SimFault::Unstable {
            time: data.time(),
            warnings: "non-finite state".into(),
        });
    }
    Ok(ran)
}
