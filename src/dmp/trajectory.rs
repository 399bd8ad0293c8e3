//! # Sampled trajectories
//!
//! A [`Trajectory`] is a multi-dimensional motion sampled at a fixed time step: times, positions, velocities and
//! accelerations, one row per time step and one column per dimension. Minimum-jerk builders produce them, DMPs
//! are trained on them and integrate into them.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::error::{all_finite, same_size, DmpError};
use crate::config::ConfigError;

/// Positions, velocities and accelerations sampled at the times `ts` (rows = time steps, columns = dimensions).
/// The fields are public for reading and for building matrices in place; [`Trajectory::new`] and
/// deserialisation check the invariants (matching sizes, finite values, increasing times).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TrajectoryData")]
pub struct Trajectory {
    /// Sample times, strictly increasing (s).
    pub ts: DVector<f64>,
    /// Positions, `n_steps × n_dims`.
    pub ys: DMatrix<f64>,
    /// Velocities, `n_steps × n_dims`.
    pub yds: DMatrix<f64>,
    /// Accelerations, `n_steps × n_dims`.
    pub ydds: DMatrix<f64>,
}

/// The serialised form, validated on the way in.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TrajectoryData {
    ts: DVector<f64>,
    ys: DMatrix<f64>,
    yds: DMatrix<f64>,
    ydds: DMatrix<f64>,
}

impl TryFrom<TrajectoryData> for Trajectory {
    type Error = DmpError;
    fn try_from(d: TrajectoryData) -> Result<Self, DmpError> {
        Self::new(d.ts, d.ys, d.yds, d.ydds)
    }
}

impl Trajectory {
    /// Builds a trajectory, checking that the sizes agree, the values are finite and the times increase.
    pub fn new(
        ts: DVector<f64>,
        ys: DMatrix<f64>,
        yds: DMatrix<f64>,
        ydds: DMatrix<f64>,
    ) -> Result<Self, DmpError> {
        let n = ts.len();
        same_size("trajectory positions (rows)", n, ys.nrows())?;
        same_size("trajectory velocities (rows)", n, yds.nrows())?;
        same_size("trajectory accelerations (rows)", n, ydds.nrows())?;
        same_size("trajectory velocities (columns)", ys.ncols(), yds.ncols())?;
        same_size(
            "trajectory accelerations (columns)",
            ys.ncols(),
            ydds.ncols(),
        )?;
        all_finite("trajectory times", ts.as_slice())?;
        all_finite("trajectory positions", ys.as_slice())?;
        all_finite("trajectory velocities", yds.as_slice())?;
        all_finite("trajectory accelerations", ydds.as_slice())?;
        if ts.as_slice().windows(2).any(|w| w[1] <= w[0]) {
            return Err(DmpError::InvalidParameter(ConfigError::range(
                "ts",
                "non-increasing times",
                "strictly increasing sample times",
            )));
        }
        Ok(Self { ts, ys, yds, ydds })
    }

    /// Number of time steps (rows).
    pub fn n_steps(&self) -> usize {
        self.ts.len()
    }

    /// Number of dimensions (columns).
    pub fn n_dims(&self) -> usize {
        self.ys.ncols()
    }

    /// Time from the first to the last sample (s); 0 for fewer than two samples.
    pub fn duration(&self) -> f64 {
        match self.ts.len() {
            0 | 1 => 0.0,
            n => self.ts[n - 1] - self.ts[0],
        }
    }

    /// Positions at the first time step.
    pub fn first(&self) -> DVector<f64> {
        self.ys.row(0).transpose()
    }

    /// Positions at the last time step.
    pub fn last(&self) -> DVector<f64> {
        self.ys.row(self.ys.nrows().saturating_sub(1)).transpose()
    }

    /// Per dimension, the range `max − min` of the positions.
    pub fn range(&self) -> DVector<f64> {
        DVector::from_iterator(
            self.n_dims(),
            self.ys.column_iter().map(|c| c.max() - c.min()),
        )
    }

    /// Per dimension, the root-mean-square difference of the positions to `other`'s, which must have the same
    /// number of steps and dimensions.
    pub fn rms_error(&self, other: &Trajectory) -> Result<DVector<f64>, DmpError> {
        same_size(
            "compared trajectories (steps)",
            self.n_steps(),
            other.n_steps(),
        )?;
        same_size(
            "compared trajectories (dims)",
            self.n_dims(),
            other.n_dims(),
        )?;
        let n = self.n_steps().max(1) as f64;
        Ok(DVector::from_iterator(
            self.n_dims(),
            (0..self.n_dims()).map(|d| {
                let diff = self.ys.column(d) - other.ys.column(d);
                (diff.norm_squared() / n).sqrt()
            }),
        ))
    }
}
