//! Handles into the BarrettHand of a loaded model, and its servo: position targets whose rate is capped
//! at the real hand's joint speeds.
//!
//! ## References
//! - Barrett Technology, *BarrettHand BH8-Series User Manual* and BH8-280 specification sheet: each finger
//!   closes its full 140° (2.44 rad) in about 1.0 s, the spread turns its full 180° in about 0.5 s.

use crate::mujoco::{Data, JointInfo, Model, ObjType, Result};

/// Number of actuated hand degrees of freedom: spread, F1, F2, F3 flexion.
pub const HAND_DOF: usize = 4;

/// The real BH8-280's fastest flexion: 140° (the inner joint's range, 2.4435 rad) in 1.0 s, open to
/// closed (Barrett's BH8-280 specification; see the module doc). rad/s.
pub const FLEX_SPEED_LIMIT: f64 = 2.4435;

/// The real hand's fastest spread: 180° in 0.5 s (same source). rad/s.
pub const SPREAD_SPEED_LIMIT: f64 = std::f64::consts::PI / 0.5;

/// Speed limits per servo `[spread, f1, f2, f3]`, rad/s.
pub const SPEED_LIMITS: [f64; HAND_DOF] = [
    SPREAD_SPEED_LIMIT,
    FLEX_SPEED_LIMIT,
    FLEX_SPEED_LIMIT,
    FLEX_SPEED_LIMIT,
];

/// A hand posture in actuator space: `[spread, f1, f2, f3]` (radians; flex = inner joint angle).
pub type HandPosture = [f64; HAND_DOF];

/// The hand's servos, joints and sites, resolved by name.
#[derive(Debug, Clone)]
pub struct Hand {
    /// Actuators `bh_spread`, `bh_f1`, `bh_f2`, `bh_f3`.
    pub servos: [usize; HAND_DOF],
    /// Control ranges of the servos.
    pub ranges: [[f64; 2]; HAND_DOF],
    /// The actuated joints: `bh_spread_f1`, `bh_f1_inner`, `bh_f2_inner`, `bh_f3_inner`.
    pub joints: [JointInfo; HAND_DOF],
    /// The palm frame site `bh_palm` (+z out of the palm).
    pub palm_site: usize,
    /// Fingertip sites `bh_f1_tip`, `bh_f2_tip`, `bh_f3_tip`.
    pub tip_sites: [usize; 3],
    /// The palm body `bhand_palm`.
    pub palm_body: usize,
}

/// The names the hand's parts must have.
pub(crate) const SERVO_NAMES: [&str; HAND_DOF] = ["bh_spread", "bh_f1", "bh_f2", "bh_f3"];
const JOINT_NAMES: [&str; HAND_DOF] = ["bh_spread_f1", "bh_f1_inner", "bh_f2_inner", "bh_f3_inner"];

impl Hand {
    /// Resolves every name once; an unknown name is an error naming it.
    pub fn new(model: &Model) -> Result<Hand> {
        let mut servos = [0; HAND_DOF];
        let mut ranges = [[f64::NEG_INFINITY, f64::INFINITY]; HAND_DOF];
        let mut joints = Vec::with_capacity(HAND_DOF);
        for i in 0..HAND_DOF {
            servos[i] = model.id(ObjType::Actuator, SERVO_NAMES[i])?;
            if let Some(r) = model.actuator_ctrlrange(servos[i]) {
                ranges[i] = r;
            }
            joints.push(model.joint(JOINT_NAMES[i])?);
        }
        let tips = ["bh_f1_tip", "bh_f2_tip", "bh_f3_tip"];
        Ok(Hand {
            servos,
            ranges,
            joints: joints
                .try_into()
                .expect("exactly HAND_DOF joints were pushed"),
            palm_site: model.id(ObjType::Site, "bh_palm")?,
            tip_sites: [
                model.id(ObjType::Site, tips[0])?,
                model.id(ObjType::Site, tips[1])?,
                model.id(ObjType::Site, tips[2])?,
            ],
            palm_body: model.id(ObjType::Body, "bhand_palm")?,
        })
    }

    /// Commands the position servos one physics step of `dt` seconds: each servo's set-point moves towards
    /// `target` (clamped to its range) by at most [`SPEED_LIMITS`] × `dt`, as the real hand's motor
    /// controllers limit a move's velocity. So no plan, however fast, closes a finger faster than the
    /// BarrettHand can; the previous set-point is the actuator's current `ctrl`, which
    /// [`Hand::set_posture`] initialises.
    #[inline]
    pub fn command(&self, data: &mut Data, target: &HandPosture, dt: f64) {
        let ctrl = data.ctrl_mut();
        for i in 0..HAND_DOF {
            let [lo, hi] = self.ranges[i];
            let step = SPEED_LIMITS[i] * dt;
            let previous = ctrl[self.servos[i]];
            let wanted = target[i].clamp(lo, hi);
            ctrl[self.servos[i]] = previous + (wanted - previous).clamp(-step, step);
        }
    }

    /// Sets the servos' set-points at once (no rate limit), clamped to their ranges.
    pub fn set_command(&self, data: &mut Data, target: &HandPosture) {
        let ctrl = data.ctrl_mut();
        for i in 0..HAND_DOF {
            let [lo, hi] = self.ranges[i];
            ctrl[self.servos[i]] = target[i].clamp(lo, hi);
        }
    }

    /// The measured posture `[spread, f1, f2, f3]`.
    pub fn posture(&self, data: &Data) -> HandPosture {
        let qpos = data.qpos();
        std::array::from_fn(|i| qpos[self.joints[i].qpos_adr])
    }

    /// Sets the hand's joints (and the coupled ones) to a posture, velocities zero, and the servos'
    /// set-points to it. Distal joints follow inner/3, F2's spread mirrors F1's, as the model's equality
    /// constraints require.
    pub fn set_posture(&self, model: &Model, data: &mut Data, posture: &HandPosture) -> Result<()> {
        let set = |data: &mut Data, name: &str, v: f64| -> Result<()> {
            let j = model.joint(name)?;
            data.qpos_mut()[j.qpos_adr] = v;
            data.qvel_mut()[j.dof_adr] = 0.0;
            Ok(())
        };
        set(data, "bh_spread_f1", posture[0])?;
        set(data, "bh_spread_f2", posture[0])?;
        for (f, &flex) in posture[1..].iter().enumerate() {
            set(data, &format!("bh_f{}_inner", f + 1), flex)?;
            set(data, &format!("bh_f{}_distal", f + 1), flex / 3.0)?;
        }
        self.set_command(data, posture);
        Ok(())
    }
}
