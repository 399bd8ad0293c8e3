//! Damped-least-squares inverse kinematics of the WAM's hand frame, on a `Data` of its own.

use std::sync::Arc;

use nalgebra::{
    Isometry3, Matrix6, Rotation3, SMatrix, SVector, Translation3, UnitQuaternion, Vector3, Vector6,
};

use super::wam::{Wam, WAM_DOF};
use crate::mujoco::{Data, Model};

type Jac = SMatrix<f64, 6, WAM_DOF>;
type Q = SVector<f64, WAM_DOF>;

/// Tunables of the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// Iteration limit per pose.
    pub max_iters: usize,
    /// Convergence: position error (m).
    pub pos_tol: f64,
    /// Convergence: orientation error (rad).
    pub rot_tol: f64,
    /// Acceptance: a pose whose final error exceeds this position error (m) is unreachable.
    pub accept_pos: f64,
    /// Acceptance: a pose whose final error exceeds this orientation error (rad) is unreachable.
    pub accept_rot: f64,
    /// Damping λ of the least-squares step.
    pub damping: f64,
    /// Largest joint change per iteration (rad).
    pub max_step: f64,
    /// Gain of the null-space pull towards the posture.
    pub posture_gain: f64,
}

impl Default for IkOptions {
    /// Converge to 0.05 mm / 0.01°, accept up to 1 mm / 0.5°.
    fn default() -> Self {
        IkOptions {
            max_iters: 200,
            pos_tol: 5e-5,
            rot_tol: 2e-4,
            accept_pos: 1e-3,
            accept_rot: 0.5_f64.to_radians(),
            damping: 0.02,
            max_step: 0.25,
            posture_gain: 0.05,
        }
    }
}

/// A solved pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// Joint positions.
    pub q: [f64; WAM_DOF],
    /// Remaining position error (m).
    pub pos_err: f64,
    /// Remaining orientation error (rad).
    pub rot_err: f64,
    /// Iterations used.
    pub iterations: usize,
}

/// Why a pose could not be solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// The solver stalled above the acceptance tolerance: the pose is out of reach (or within joint limits
    /// not reachable from the seed).
    #[error("pose unreachable: best position error {pos_err_mm:.2} mm, orientation error {rot_err_deg:.2} deg")]
    Unreachable {
        /// Best position error, mm.
        pos_err_mm: f64,
        /// Best orientation error, degrees.
        rot_err_deg: f64,
        /// The best joint positions found.
        best: [f64; WAM_DOF],
    },
    /// Kinematics failed inside MuJoCo.
    #[error("kinematics failed: {0}")]
    Mujoco(String),
    /// A target pose contains NaN or infinity.
    #[error("target pose is not finite")]
    NotFinite,
}

/// Inverse kinematics of the `hand_mount` site (or any site on the arm), on a private `Data`.
pub struct Ik {
    data: Data,
    wam: Wam,
    site: usize,
    lo: [f64; WAM_DOF],
    hi: [f64; WAM_DOF],
    /// The posture the null-space term pulls towards.
    pub posture: [f64; WAM_DOF],
    /// Solver tunables.
    pub options: IkOptions,
    jacp: Vec<f64>,
    jacr: Vec<f64>,
}

impl Ik {
    /// A solver for `site` (e.g. the hand's palm site) of the given arm.
    pub fn new(
        model: Arc<Model>,
        wam: Wam,
        site: usize,
        posture: [f64; WAM_DOF],
    ) -> crate::mujoco::Result<Ik> {
        let nv = model.nv();
        let data = Data::new(model)?;
        let (lo, hi) = wam.limits();
        Ok(Ik {
            data,
            wam,
            site,
            lo,
            hi,
            posture,
            options: IkOptions::default(),
            jacp: vec![0.0; 3 * nv],
            jacr: vec![0.0; 3 * nv],
        })
    }

    /// Forward kinematics: the site's pose at joint positions `q`.
    pub fn forward(&mut self, q: &[f64; WAM_DOF]) -> Result<Isometry3<f64>, IkError> {
        self.wam.set_q(&mut self.data, q);
        self.data
            .kinematics()
            .map_err(|e| IkError::Mujoco(e.to_string()))?;
        Ok(self.site_pose())
    }

    fn site_pose(&self) -> Isometry3<f64> {
        let p = self.data.site_xpos(self.site);
        let r = Rotation3::from_matrix_unchecked(self.data.site_xmat(self.site));
        Isometry3::from_parts(
            Translation3::from(p),
            UnitQuaternion::from_rotation_matrix(&r),
        )
    }

    fn clamp(&self, q: &mut Q) {
        // Stay a hair inside the limits so MuJoCo's limit constraints are not active at the start.
        const MARGIN: f64 = 1e-3;
        for i in 0..WAM_DOF {
            q[i] = q[i].clamp(self.lo[i] + MARGIN, self.hi[i] - MARGIN);
        }
    }

    /// Solves for `target`, starting from `seed`.
    pub fn solve(
        &mut self,
        target: &Isometry3<f64>,
        seed: &[f64; WAM_DOF],
    ) -> Result<IkSolution, IkError> {
        if !target
            .translation
            .vector
            .iter()
            .chain(target.rotation.coords.iter())
            .all(|v| v.is_finite())
        {
            return Err(IkError::NotFinite);
        }
        let o = self.options;
        let mut q = Q::from_column_slice(seed);
        self.clamp(&mut q);
        let posture = Q::from_column_slice(&self.posture);
        let nv = self.data.model().nv();
        let mut best = (f64::INFINITY, f64::INFINITY, q);
        for it in 0..o.max_iters {
            let qa: [f64; WAM_DOF] = q.into();
            let pose = self.forward(&qa)?;
            let ep: Vector3<f64> = target.translation.vector - pose.translation.vector;
            let er: Vector3<f64> = (target.rotation * pose.rotation.inverse()).scaled_axis();
            let (pe, re) = (ep.norm(), er.norm());
            if pe + re < best.0 + best.1 {
                best = (pe, re, q);
            }
            if pe < o.pos_tol && re < o.rot_tol {
                return Ok(IkSolution {
                    q: qa,
                    pos_err: pe,
                    rot_err: re,
                    iterations: it,
                });
            }
            self.data
                .jac_site(self.site, &mut self.jacp, &mut self.jacr)
                .map_err(|e| IkError::Mujoco(e.to_string()))?;
            let mut jac = Jac::zeros();
            for (c, j) in self.wam.joints.iter().enumerate() {
                for r in 0..3 {
                    jac[(r, c)] = self.jacp[r * nv + j.dof_adr];
                    jac[(r + 3, c)] = self.jacr[r * nv + j.dof_adr];
                }
            }
            let e = Vector6::new(ep.x, ep.y, ep.z, er.x, er.y, er.z);
            let jjt: Matrix6<f64> =
                jac * jac.transpose() + Matrix6::identity() * (o.damping * o.damping);
            let Some(inv) = jjt.try_inverse() else { break };
            let pinv = jac.transpose() * inv;
            // The damped inverse is not an exact null-space projector: its leak would leave a steady-state
            // task error. Project the posture term with the exact pseudo-inverse instead.
            let exact = jac.pseudo_inverse(1e-9).unwrap_or(pinv);
            let null = SMatrix::<f64, WAM_DOF, WAM_DOF>::identity() - exact * jac;
            let mut dq = pinv * e + null * ((posture - q) * o.posture_gain);
            let n = dq.amax();
            if n > o.max_step {
                dq *= o.max_step / n;
            }
            q += dq;
            self.clamp(&mut q);
        }
        let (pe, re, bq) = best;
        if pe <= o.accept_pos && re <= o.accept_rot {
            return Ok(IkSolution {
                q: bq.into(),
                pos_err: pe,
                rot_err: re,
                iterations: o.max_iters,
            });
        }
        Err(IkError::Unreachable {
            pos_err_mm: pe * 1e3,
            rot_err_deg: re.to_degrees(),
            best: bq.into(),
        })
    }

    /// Solves a whole trajectory of poses, each seeded with the previous solution (the first with `seed`).
    pub fn solve_trajectory(
        &mut self,
        targets: &[Isometry3<f64>],
        seed: &[f64; WAM_DOF],
    ) -> Result<Vec<[f64; WAM_DOF]>, (usize, IkError)> {
        match self.solve_reachable_prefix(targets, seed) {
            (out, None) => Ok(out),
            (_, Some(stop)) => Err(stop),
        }
    }

    /// Solves `targets` in order as [`Ik::solve_trajectory`] does, as far as they are reachable: the solutions
    /// of the reachable prefix, and the index of the first target that is not reachable with its error
    /// (`None` when all are).
    pub fn solve_reachable_prefix(
        &mut self,
        targets: &[Isometry3<f64>],
        seed: &[f64; WAM_DOF],
    ) -> (Vec<[f64; WAM_DOF]>, Option<(usize, IkError)>) {
        let mut out = Vec::with_capacity(targets.len());
        let mut prev = *seed;
        for (i, t) in targets.iter().enumerate() {
            match self.solve(t, &prev) {
                Ok(s) => {
                    prev = s.q;
                    out.push(s.q);
                }
                Err(e) => return (out, Some((i, e))),
            }
        }
        (out, None)
    }
}
