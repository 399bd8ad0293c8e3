//! # MuJoCo's built-in timers, for profiling
//!
//! MuJoCo 2.2.2 accumulates the time of each pipeline stage in `mjData.timer` (kinematics, collision,
//! constraint making, the constraint solver, the whole step, ...), but only while the global clock callback
//! `mjcb_time` is set; by default it is not, and the timers cost nothing. [`set_timers`] installs a monotonic
//! clock (seconds) or removes it again; [`Data::timer`] reads one stage's total since the last reset.

use std::sync::OnceLock;
use std::time::Instant;

use super::{sys, Data};

/// A stage of MuJoCo's pipeline with a timer of its own (`mjtTimer`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Timer {
    /// The whole of `mj_step` (or `mj_step1` + `mj_step2`).
    Step,
    /// Forward kinematics.
    Kinematics,
    /// Composite inertia, mass matrix and its factorisation.
    Inertia,
    /// Collision detection (broad and narrow phase).
    Collision,
    /// Making the constraints (Jacobians, impedances).
    MakeConstraints,
    /// Projecting the constraints (the inverse inertia in constraint space).
    ProjectConstraints,
    /// Velocity-dependent forces.
    Velocity,
    /// Actuation.
    Actuation,
    /// Unconstrained acceleration.
    Acceleration,
    /// The constraint solver.
    Solver,
}

impl Timer {
    fn index(self) -> usize {
        (match self {
            Timer::Step => sys::mjtTimer__mjTIMER_STEP,
            Timer::Kinematics => sys::mjtTimer__mjTIMER_POS_KINEMATICS,
            Timer::Inertia => sys::mjtTimer__mjTIMER_POS_INERTIA,
            Timer::Collision => sys::mjtTimer__mjTIMER_POS_COLLISION,
            Timer::MakeConstraints => sys::mjtTimer__mjTIMER_POS_MAKE,
            Timer::ProjectConstraints => sys::mjtTimer__mjTIMER_POS_PROJECT,
            Timer::Velocity => sys::mjtTimer__mjTIMER_VELOCITY,
            Timer::Actuation => sys::mjtTimer__mjTIMER_ACTUATION,
            Timer::Acceleration => sys::mjtTimer__mjTIMER_ACCELERATION,
            Timer::Solver => sys::mjtTimer__mjTIMER_CONSTRAINT,
        }) as usize
    }
}

fn epoch() -> &'static Instant {
    static EPOCH: OnceLock<Instant> = OnceLock::new();
    EPOCH.get_or_init(Instant::now)
}

extern "C-unwind" fn seconds() -> sys::mjtNum {
    epoch().elapsed().as_secs_f64()
}

/// Turns MuJoCo's stage timers on (a monotonic clock in seconds) or off. The callback is global: call this
/// only while no other thread is simulating (a benchmark's profiling pass), since the C global is written
/// without synchronisation.
pub fn set_timers(on: bool) {
    epoch();
    let f: sys::mjfTime = if on { Some(seconds) } else { None };
    // SAFETY: a plain function-pointer store into MuJoCo's callback global; the caller guarantees that no
    // other thread is inside MuJoCo (see above). `seconds` never unwinds.
    unsafe { *std::ptr::addr_of_mut!(sys::mjcb_time) = f };
}

impl Data {
    /// The total time (s) spent in `stage` since the last reset, if [`set_timers`] was on meanwhile.
    pub fn timer(&self, stage: Timer) -> f64 {
        self.ffi().timer[stage.index()].duration
    }
}
