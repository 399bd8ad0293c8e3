//! # The WAM's joint limits
//!
//! Position and velocity limits of the seven joints, as a trajectory for the real arm must respect them
//! (`pi2grasp export` checks every sample): the position ranges are barrett.md's "Joint limits"
//! (`/work/shared/reference/barrett.md`, citing [JHU]); the velocities are the `velocity` of the joint
//! `<limit>` elements in jhu-lcsr/barrett_model, `models/components.urdf.xacro` ([JHU]): 0.5 rad/s for J1–J3,
//! 0.2 rad/s for J4–J7 (barrett.md lists none). The efforts (60/60/45/20/5/5/5 N·m) are the motors'
//! `ctrlrange` in `models/scene_cylinder.xml`.

use super::WAM_DOF;

/// The position and velocity limits of one WAM joint.
#[derive(Debug, Clone, Copy)]
pub struct JointLimit {
    /// Lowest position, rad.
    pub lower: f64,
    /// Highest position, rad.
    pub upper: f64,
    /// Largest |velocity|, rad/s.
    pub velocity: f64,
}

const fn limit(lower: f64, upper: f64, velocity: f64) -> JointLimit {
    JointLimit {
        lower,
        upper,
        velocity,
    }
}

/// The WAM's joint position limits (checked by `pi2grasp export` on every sample of a trajectory) (barrett.md: "J1 ±2.6, J2 ±1.985, J3 ±2.8, J4 −0.9…π, J5 −4.8…1.3,
/// J6 ±1.5707, J7 ±2.95 \[JHU\]") and velocity limits (\[JHU\] `<limit velocity>`), J1 … J7.
#[allow(clippy::approx_constant)] // J6's ±1.5707 is the source's number, not π/2
pub const WAM_LIMITS: [JointLimit; WAM_DOF] = [
    limit(-2.6, 2.6, 0.5),
    limit(-1.985, 1.985, 0.5),
    limit(-2.8, 2.8, 0.5),
    limit(-0.9, std::f64::consts::PI, 0.2),
    limit(-4.8, 1.3, 0.2),
    limit(-1.5707, 1.5707, 0.2),
    limit(-2.95, 2.95, 0.2),
];
