//! # Minimum-jerk trajectories
//!
//! The minimum-jerk polynomial of Flash and Hogan moves from `y0` to `g` in time `T` with zero velocity and
//! acceleration at both ends: `y(t) = y0 + (g − y0)(10 s³ − 15 s⁴ + 6 s⁵)`, `s = t / T`.
//! [`PiecewiseMinJerk`] chains such segments through via-points, one duration per segment; since every segment
//! starts and ends at rest, a dimension whose two via-points are equal simply holds still during that segment.
//!
//! The paper's initial trajectory is two segments: the end-effector moves to the pre-shape pose while the hand
//! holds its pre-shape posture, then the hand closes to the grasp posture while the end-effector holds still:
//!
//! ```
//! use nalgebra::DVector;
//! use pi2grasp::dmp::PiecewiseMinJerk;
//! let start = DVector::from_vec(vec![0.0, 0.0, 0.2]); // [ee x, ee y, hand flex]
//! let preshape = DVector::from_vec(vec![0.5, 0.1, 0.2]);
//! let grasp = DVector::from_vec(vec![0.5, 0.1, 1.4]);
//! let traj = PiecewiseMinJerk::new(vec![start, preshape, grasp], vec![0.6, 0.6])
//!     .unwrap()
//!     .sample(0.01)
//!     .unwrap();
//! assert_eq!(traj.n_steps(), 121);
//! assert!((traj.ys[(60, 0)] - 0.5).abs() < 1e-12); // the end-effector has arrived at T/2
//! assert!((traj.ys[(60, 2)] - 0.2).abs() < 1e-12); // the hand has not moved yet
//! ```
//!
//! ## References
//! - T. Flash, N. Hogan. *The coordination of arm movements: an experimentally confirmed mathematical model.*
//!   Journal of Neuroscience 5(7):1688–1703, 1985. doi:10.1523/JNEUROSCI.05-07-01688.1985
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011,
//!   Section IV (the two-phase initial trajectory). doi:10.1109/ICRA.2011.5979644

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::error::{all_finite, positive, same_size, DmpError};
use super::trajectory::Trajectory;
use crate::config::ConfigError;

/// Position, velocity and acceleration of a 1-D minimum-jerk segment from `y0` to `g` of duration `t_end`, at
/// time `t` (clamped to `[0, t_end]`).
pub fn min_jerk_1d(y0: f64, g: f64, t_end: f64, t: f64) -> (f64, f64, f64) {
    let s = (t / t_end).clamp(0.0, 1.0);
    let d = g - y0;
    let (s2, s3) = (s * s, s * s * s);
    let y = y0 + d * (10.0 * s3 - 15.0 * s3 * s + 6.0 * s3 * s2);
    let yd = d / t_end * (30.0 * s2 - 60.0 * s3 + 30.0 * s2 * s2);
    let ydd = d / (t_end * t_end) * (60.0 * s - 180.0 * s2 + 120.0 * s3);
    (y, yd, ydd)
}

/// A multi-dimensional minimum-jerk trajectory through via-points, at rest at every via-point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "PiecewiseData")]
pub struct PiecewiseMinJerk {
    via_points: Vec<DVector<f64>>,
    durations: Vec<f64>,
}

/// The serialised form, validated on the way in.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PiecewiseData {
    via_points: Vec<DVector<f64>>,
    durations: Vec<f64>,
}

impl TryFrom<PiecewiseData> for PiecewiseMinJerk {
    type Error = DmpError;
    fn try_from(d: PiecewiseData) -> Result<Self, DmpError> {
        Self::new(d.via_points, d.durations)
    }
}

impl PiecewiseMinJerk {
    /// `via_points` (at least two, all of one dimension, finite) are joined by segments of the given
    /// `durations` (one per segment, each finite and > 0).
    pub fn new(via_points: Vec<DVector<f64>>, durations: Vec<f64>) -> Result<Self, DmpError> {
        if via_points.len() < 2 {
            return Err(DmpError::TooFewSamples {
                required: 2,
                found: via_points.len(),
            });
        }
        same_size("segment durations", via_points.len() - 1, durations.len())?;
        let n_dims = via_points[0].len();
        for v in &via_points {
            same_size("via-point dimension", n_dims, v.len())?;
            all_finite("via-point", v.as_slice())?;
        }
        for &d in &durations {
            positive("segment duration", d)?;
        }
        Ok(Self {
            via_points,
            durations,
        })
    }

    /// A single segment from `y0` to `g` in `duration` seconds.
    pub fn single(y0: DVector<f64>, g: DVector<f64>, duration: f64) -> Result<Self, DmpError> {
        Self::new(vec![y0, g], vec![duration])
    }

    /// Number of dimensions.
    pub fn n_dims(&self) -> usize {
        self.via_points[0].len()
    }

    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.durations.iter().sum()
    }

    /// The via-points.
    pub fn via_points(&self) -> &[DVector<f64>] {
        &self.via_points
    }

    /// Position, velocity and acceleration at time `t`; before 0 and after the end the trajectory rests at its
    /// first and last via-point.
    pub fn eval(&self, t: f64) -> (DVector<f64>, DVector<f64>, DVector<f64>) {
        let n = self.n_dims();
        let (mut y, mut yd, mut ydd) = (DVector::zeros(n), DVector::zeros(n), DVector::zeros(n));
        // Find the segment holding `t`; past the end, the last segment evaluated at its end (rest).
        let last = self.durations.len() - 1;
        let mut t0 = 0.0;
        let mut seg = last;
        for (i, &d) in self.durations.iter().enumerate() {
            if t < t0 + d || i == last {
                seg = i;
                break;
            }
            t0 += d;
        }
        let (a, b, dur) = (
            &self.via_points[seg],
            &self.via_points[seg + 1],
            self.durations[seg],
        );
        for k in 0..n {
            let (p, v, acc) = min_jerk_1d(a[k], b[k], dur, t - t0);
            y[k] = p;
            yd[k] = v;
            ydd[k] = acc;
        }
        (y, yd, ydd)
    }

    /// Samples at `t_k = k·dt`, `k = 0..=round(T / dt)` (`dt` finite and > 0). When `T` is not a multiple of
    /// `dt` the last sample is the nearest multiple, clamped to the resting end point.
    pub fn sample(&self, dt: f64) -> Result<Trajectory, DmpError> {
        positive("dt", dt)?;
        let steps = (self.duration() / dt).round();
        if !(steps.is_finite() && steps < 1e8) {
            return Err(DmpError::InvalidParameter(ConfigError::range(
                "dt",
                dt.to_string(),
                "a time step giving at most 1e8 samples",
            )));
        }
        let n = steps as usize + 1;
        let d = self.n_dims();
        let mut ys = DMatrix::zeros(n, d);
        let mut yds = DMatrix::zeros(n, d);
        let mut ydds = DMatrix::zeros(n, d);
        let ts = DVector::from_fn(n, |k, _| k as f64 * dt);
        for k in 0..n {
            let (y, yd, ydd) = self.eval(ts[k]);
            ys.row_mut(k).copy_from(&y.transpose());
            yds.row_mut(k).copy_from(&yd.transpose());
            ydds.row_mut(k).copy_from(&ydd.transpose());
        }
        Trajectory::new(ts, ys, yds, ydds)
    }
}
