//! Joint-space PD control of the WAM with bias compensation.

use serde::{Deserialize, Serialize};

use super::wam::{Wam, WAM_DOF};
use crate::mujoco::Data;

/// PD gains per joint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmGains {
    /// Stiffness, N·m/rad.
    pub kp: [f64; WAM_DOF],
    /// Damping, N·m·s/rad.
    pub kd: [f64; WAM_DOF],
}

impl Default for ArmGains {
    /// libbarrett's gains for the real WAM 7-DOF (`wam7w.conf`): kp (900, 2500, 600, 500, 50, 50, 8),
    /// kd (10, 20, 5, 2, 0.5, 0.5, 0.05). Damping is raised on the wrist (×4) because the simulated wrist has
    /// no motor friction, which on the real robot adds most of its damping.
    fn default() -> Self {
        ArmGains {
            kp: [900.0, 2500.0, 600.0, 500.0, 50.0, 50.0, 8.0],
            kd: [10.0, 20.0, 5.0, 2.0, 2.0, 2.0, 0.2],
        }
    }
}

/// τ = kp (q* − q) + kd (q̇* − q̇) + qfrc_bias, clamped to the motors' torque limits.
///
/// `qfrc_bias` (gravity, Coriolis, centrifugal) is current between `mj_step1` and `mj_step2`, which is where
/// the simulation loop calls [`ArmController::apply`].
#[derive(Debug, Clone)]
pub struct ArmController {
    /// The gains.
    pub gains: ArmGains,
}

impl ArmController {
    /// A controller with the given gains.
    pub fn new(gains: ArmGains) -> Self {
        ArmController { gains }
    }

    /// Writes the motor torques that track `q_des`, `qd_des`.
    #[inline]
    pub fn apply(
        &self,
        wam: &Wam,
        data: &mut Data,
        q_des: &[f64; WAM_DOF],
        qd_des: &[f64; WAM_DOF],
    ) {
        let mut tau = [0.0; WAM_DOF];
        {
            let (qpos, qvel, bias) = (data.qpos(), data.qvel(), data.qfrc_bias());
            for i in 0..WAM_DOF {
                let j = &wam.joints[i];
                let e = q_des[i] - qpos[j.qpos_adr];
                let ed = qd_des[i] - qvel[j.dof_adr];
                let t = self.gains.kp[i] * e + self.gains.kd[i] * ed + bias[j.dof_adr];
                tau[i] = t.clamp(-wam.torque_limits[i], wam.torque_limits[i]);
            }
        }
        let ctrl = data.ctrl_mut();
        for i in 0..WAM_DOF {
            ctrl[wam.motors[i]] = tau[i];
        }
    }
}
