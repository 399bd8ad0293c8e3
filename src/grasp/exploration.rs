//! Calibrating the exploration noise as the paper did (Sec. V-A): per dimension group, the standard deviation
//! of the shape-parameter noise such that the average (over roll-outs and the group's dimensions) of the
//! maximum absolute deviation from the noise-free trajectory is a given size: 1.4 cm for the end-effector
//! position, 0.5° for its orientation, 6.4° for the hand joints.
//!
//! A DMP's trajectory is linear in θ, so the deviation scales exactly with σ: one batch of unit-σ samples
//! per group gives the factor.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use super::policy::{GraspPolicy, GROUPS};

/// Target mean maximum deviation per group: position (m), orientation (rad), hand (rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseTargets {
    /// End-effector position, m.
    pub position: f64,
    /// End-effector orientation, rad.
    pub orientation: f64,
    /// Hand joints, rad.
    pub hand: f64,
    /// Learned end-effector position goal entries (when `parameters` selects any): the mean absolute shift, m.
    /// Goal entries of the other groups use that group's target. Not a paper setting (the paper explores θ
    /// only), so it is ours: 2.8 cm, see [`NoiseTargets::default`].
    #[serde(default = "default_goal")]
    pub goal: f64,
}

fn default_goal() -> f64 {
    NoiseTargets::default().goal
}

impl Default for NoiseTargets {
    /// The paper's 1.4 cm, 0.5°, 6.4° for θ, and 2.8 cm for a learned palm goal.
    ///
    /// Why twice the position target for the goal: with a boolean cost a PI² update is the mean goal noise of
    /// the successful roll-outs. Each roll-out also draws the object (σ_o = 5 cm along the major axis), and
    /// success depends on the object's place relative to the explored goal, so the mean shift per update is
    /// the object-driven selection scaled by σ_g² / (σ_g² + σ_o²): 0.11 at σ_g = 1.75 cm (target 1.4 cm),
    /// 0.33 at 3.5 cm (target 2.8 cm). Measured over α = 0/45/90/135° × seeds 1–3 (mean success after 30
    /// updates; results/README.md): with the earlier table friction 0.5, target 1.4 cm moved the palm 1–2 mm
    /// per update and ended at 0.87/0.93/0.78/0.75, 2.8 cm at 0.95/0.90/0.82/0.77. With the scene's 0.4,
    /// 2.8 cm ended at 0.95/0.92/0.82/0.92; 4.2 cm wandered more (0.90/0.90/0.83/0.85), and 4.2 cm with σ
    /// decaying × 0.93 per update froze short (0.95/0.93/0.80/0.88; on 100 fresh positions 0.89/0.92/0.81/0.91
    /// against 2.8 cm's 0.92/0.93/0.84/0.92).
    fn default() -> Self {
        NoiseTargets {
            position: 0.014,
            orientation: 0.5_f64.to_radians(),
            hand: 6.4_f64.to_radians(),
            goal: 0.028,
        }
    }
}

/// Why the exploration could not be calibrated.
#[derive(Debug, thiserror::Error)]
pub enum CalibrationError {
    /// A trajectory of the policy could not be generated.
    #[error(transparent)]
    Policy(#[from] super::policy::PolicyError),
    /// A group's parameters do not move its dimensions (its σ would be infinite).
    #[error("exploration calibration: group {group} does not respond to its parameters")]
    NoResponse {
        /// The group (0 position, 1 orientation, 2 hand).
        group: usize,
    },
}

/// The mean maximum absolute deviation per group for unit-σ noise on that group's parameters.
pub fn unit_deviation(
    policy: &GraspPolicy,
    n_samples: usize,
    seed: u64,
) -> Result<[f64; 3], CalibrationError> {
    let theta0 = policy.params();
    let base = policy.trajectory(&theta0)?;
    let nb = policy.dmp.n_basis();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = [0.0; 3];
    for (g, dims) in GROUPS.iter().enumerate() {
        let mut total = 0.0;
        for _ in 0..n_samples {
            let mut theta = theta0.clone();
            for d in dims.clone() {
                for j in 0..nb {
                    let e: f64 = StandardNormal.sample(&mut rng);
                    theta[d * nb + j] += e;
                }
            }
            let traj = policy.trajectory(&theta)?;
            for d in dims.clone() {
                let dev = (0..traj.ys.nrows())
                    .map(|k| (traj.ys[(k, d)] - base.ys[(k, d)]).abs())
                    .fold(0.0, f64::max);
                total += dev;
            }
        }
        out[g] = total / (n_samples * dims.len()) as f64;
    }
    Ok(out)
}

/// The per-group σ of the parameter noise that meets `targets`, and the per-parameter standard deviations.
pub fn calibrate(
    policy: &GraspPolicy,
    targets: &NoiseTargets,
    n_samples: usize,
    seed: u64,
) -> Result<([f64; 3], Vec<f64>), CalibrationError> {
    let unit = unit_deviation(policy, n_samples, seed)?;
    let want = [targets.position, targets.orientation, targets.hand];
    let mut sigma = [0.0; 3];
    for g in 0..3 {
        if !(unit[g].is_finite() && unit[g] > 0.0) {
            return Err(CalibrationError::NoResponse { group: g });
        }
        sigma[g] = want[g] / unit[g];
    }
    let nb = policy.dmp.n_basis();
    let mut per_param = vec![0.0; policy.params().len()];
    let n_theta = policy.dmp.n_theta();
    let group_of = |d: usize| GROUPS.iter().position(|r| r.contains(&d)).unwrap_or(0);
    for d in 0..policy.dmp.n_dims() {
        per_param[d * nb..(d + 1) * nb].fill(sigma[group_of(d)]);
    }
    // A goal parameter moves the end point one for one, so its maximum deviation is |ε|, whose mean is
    // σ √(2/π) for ε ~ N(0, σ²): σ = target · √(π/2) meets the target.
    let goals = policy.parameters.goal_dims(policy.dmp.n_dims());
    for (i, d) in goals.into_iter().enumerate() {
        let target = match group_of(d) {
            0 => targets.goal,
            g => want[g],
        };
        per_param[n_theta + i] = target * std::f64::consts::FRAC_PI_2.sqrt();
    }
    Ok((sigma, per_param))
}
