//! Handles into the WAM arm of a loaded model.

use crate::mujoco::{Data, JointInfo, Model, ObjType, Result};

/// Number of arm joints.
pub const WAM_DOF: usize = 7;

/// The arm's joints, motors and hand-mount site, resolved by name (`wam_j1..7`, `wam_m1..7`, `hand_mount`).
#[derive(Debug, Clone)]
pub struct Wam {
    /// Joint handles, J1 first.
    pub joints: [JointInfo; WAM_DOF],
    /// Actuator ids of the torque motors.
    pub motors: [usize; WAM_DOF],
    /// Torque limits (N·m) from the motors' control ranges.
    pub torque_limits: [f64; WAM_DOF],
    /// The `hand_mount` site at the flange.
    pub mount_site: usize,
}

impl Wam {
    /// Resolves every name once; an unknown name is an error naming it.
    pub fn new(model: &Model) -> Result<Wam> {
        let mut joints = Vec::with_capacity(WAM_DOF);
        let mut motors = [0; WAM_DOF];
        let mut torque_limits = [f64::INFINITY; WAM_DOF];
        for i in 0..WAM_DOF {
            joints.push(model.joint(&format!("wam_j{}", i + 1))?);
            motors[i] = model.id(ObjType::Actuator, &format!("wam_m{}", i + 1))?;
            if let Some([lo, hi]) = model.actuator_ctrlrange(motors[i]) {
                torque_limits[i] = lo.abs().min(hi.abs());
            }
        }
        let joints: [JointInfo; WAM_DOF] = joints
            .try_into()
            .expect("exactly WAM_DOF joints were pushed");
        Ok(Wam {
            joints,
            motors,
            torque_limits,
            mount_site: model.id(ObjType::Site, "hand_mount")?,
        })
    }

    /// Lower and upper joint limits (±∞ where a joint is unlimited).
    pub fn limits(&self) -> ([f64; WAM_DOF], [f64; WAM_DOF]) {
        let mut lo = [f64::NEG_INFINITY; WAM_DOF];
        let mut hi = [f64::INFINITY; WAM_DOF];
        for (i, j) in self.joints.iter().enumerate() {
            if let Some([a, b]) = j.range {
                lo[i] = a;
                hi[i] = b;
            }
        }
        (lo, hi)
    }

    /// The arm's joint positions.
    pub fn q(&self, data: &Data) -> [f64; WAM_DOF] {
        let qpos = data.qpos();
        std::array::from_fn(|i| qpos[self.joints[i].qpos_adr])
    }

    /// The arm's joint velocities.
    pub fn qd(&self, data: &Data) -> [f64; WAM_DOF] {
        let qvel = data.qvel();
        std::array::from_fn(|i| qvel[self.joints[i].dof_adr])
    }

    /// Writes the arm's joint positions (and zeroes their velocities).
    pub fn set_q(&self, data: &mut Data, q: &[f64; WAM_DOF]) {
        for (j, &v) in self.joints.iter().zip(q) {
            data.qpos_mut()[j.qpos_adr] = v;
            data.qvel_mut()[j.dof_adr] = 0.0;
        }
    }
}
