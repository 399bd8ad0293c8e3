//! # The discrete, multi-dimensional DMP
//!
//! Per dimension `d`, a critically damped spring towards the goal `g_d`, pushed by a learned forcing term:
//!
//! ```text
//! τ ż_d = α_z (β_z (g_d − y_d) − z_d) + f_d(t),     τ ẏ_d = z_d,     τ ẋ = −α_x x   (x(0) = 1, shared)
//! f_d(t) = (Σ_j ψ_j(x) θ_dj / Σ_j ψ_j(x)) · v(t) · s_d,  s_d = g_d − y0_d   (ForcingScaling::GoalOffset)
//!                                                         s_d = 1            (ForcingScaling::Unit)
//! ```
//!
//! The gate `v` is the phase `x` itself (the classic DMP) or a sigmoid in time ([`Gating`]), for every
//! dimension or only for some ([`DmpParams::gated_dims`]; the others keep the phase).
//!
//! The `(g − y0)` factor is what makes a DMP generalise to a new goal, but it vanishes when a dimension does not
//! move (a hand joint that holds still, an orientation component that is zero): such a dimension could never
//! be shaped. So the scaling is chosen per dimension when the DMP is built or trained: `GoalOffset` where
//! `|g − y0| ≥ min_amplitude`, `Unit` (no scaling) otherwise. A `Unit` dimension keeps its forcing term when its
//! goal changes. The choice is stored with the DMP and does not change when the goal is later moved;
//! [`Dmp::set_scaling`] changes it explicitly while keeping the trajectory (e.g. all `Unit`, so that θ is in
//! acceleration units in every dimension and one exploration σ means the same across a dimension group).
//!
//! The parameter vector θ handed to optimisers is the weights, dimension-major (`θ = [θ_0,0 … θ_0,B−1, θ_1,0 …]`),
//! optionally followed by the goal ([`ParamSelection`]).
//!
//! ## References
//! - A. J. Ijspeert, J. Nakanishi, H. Hoffmann, P. Pastor, S. Schaal. *Dynamical movement primitives: learning
//!   attractor models for motor behaviors.* Neural Computation 25(2):328–373, 2013. doi:10.1162/NECO_a_00393
//! - E. Theodorou, J. Buchli, S. Schaal. *A generalized path integral control approach to reinforcement
//!   learning.* JMLR 11:3137–3181, 2010 (the basis vectors `g_t` used by PI²).

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::basis::GaussianBasis;
use super::canonical::{CanonicalSystem, Gating};
use super::error::{all_finite, positive, same_size, DmpError};
use super::trajectory::Trajectory;
use crate::config::ConfigError;
use crate::optim::{ParamBlock, PolicyStructure};

/// The tunables of a DMP, shared by all its dimensions. Defaults follow DFKI's `movement_primitives`
/// (α_z = 25, β_z = α_z / 4, α_x = −ln 0.01 so that `x(τ) = 0.01`, 10 basis functions).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DmpParams {
    /// Spring damping `α_z` (> 0).
    pub alpha_z: f64,
    /// Spring stiffness ratio `β_z` (> 0; `α_z / 4` is critical damping).
    pub beta_z: f64,
    /// Phase decay `α_x` (> 0).
    pub alpha_x: f64,
    /// Basis functions per dimension (≥ 1).
    pub n_basis: usize,
    /// Below this `|g − y0|`, a dimension's forcing term is not scaled by `g − y0` (≥ 0).
    pub min_amplitude: f64,
    /// Ridge regularisation of the training regression, relative to the mean diagonal of the normal
    /// equations (≥ 0).
    pub regularisation: f64,
    /// What gates the forcing term: the phase (default) or a sigmoid in time.
    pub gating: Gating,
    /// The dimensions `gating` applies to; the others are gated by the phase (default: every dimension).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gated_dims: Option<DimSet>,
}

impl Default for DmpParams {
    fn default() -> Self {
        Self {
            alpha_z: 25.0,
            beta_z: 6.25,
            alpha_x: -(0.01f64.ln()),
            n_basis: 10,
            min_amplitude: 1e-6,
            regularisation: 1e-9,
            gating: Gating::Phase,
            gated_dims: None,
        }
    }
}

impl DmpParams {
    /// Checks every field, naming the first bad one and its accepted range.
    pub fn check(&self) -> Result<(), DmpError> {
        positive("alpha_z", self.alpha_z)?;
        positive("beta_z", self.beta_z)?;
        positive("alpha_x", self.alpha_x)?;
        self.gating.check()?;
        if self.n_basis == 0 || self.n_basis > 10_000 {
            return Err(DmpError::InvalidParameter(ConfigError::range(
                "n_basis",
                self.n_basis.to_string(),
                "an integer in 1..=10000",
            )));
        }
        for (field, v) in [
            ("min_amplitude", self.min_amplitude),
            ("regularisation", self.regularisation),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(DmpError::InvalidParameter(ConfigError::range(
                    field,
                    v.to_string(),
                    "a finite number >= 0",
                )));
            }
        }
        Ok(())
    }

    fn canonical(&self) -> CanonicalSystem {
        CanonicalSystem {
            alpha_x: self.alpha_x,
        }
    }
}

/// How a dimension's forcing term is scaled (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForcingScaling {
    /// Scaled by `g − y0`: the movement's shape stretches with a new goal.
    GoalOffset,
    /// Not scaled: for dimensions that do not move between start and goal.
    Unit,
}

/// Numerical integration scheme for the transformation systems.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Explicit Euler (first order).
    Euler,
    /// Classical fourth-order Runge–Kutta (the phase is evaluated exactly at the stages).
    #[default]
    Rk4,
}

/// Which parameters an optimiser sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ParamSelection {
    /// The shape parameters θ only (`n_dims · n_basis`).
    Shape,
    /// θ followed by the goal (`n_dims · (n_basis + 1)`).
    ShapeAndGoal,
    /// θ followed by the goal entries of the listed dimensions, in increasing order (e.g. every goal but a
    /// palm DMP's height, for an object on a table of known height).
    ShapeAndGoals(DimSet),
}

/// Why a list of dimensions is not a [`DimSet`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DimSetError {
    /// An index of 64 or more.
    #[error("dimension {0}: expected an index below 64")]
    TooLarge(usize),
    /// An index listed twice.
    #[error("dimension {0} is listed twice")]
    Twice(usize),
}

/// A set of DMP dimensions (indices below 64), serialised as a sorted list of indices.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct DimSet(u64);

impl DimSet {
    /// The set of `dims` (each < 64).
    pub fn new(dims: &[usize]) -> Result<DimSet, DimSetError> {
        let mut bits = 0u64;
        for &d in dims {
            if d >= 64 {
                return Err(DimSetError::TooLarge(d));
            }
            if bits & (1 << d) != 0 {
                return Err(DimSetError::Twice(d));
            }
            bits |= 1 << d;
        }
        Ok(DimSet(bits))
    }

    /// The set whose bit `d` of `mask` is set for every member `d`.
    pub const fn from_mask(mask: u64) -> DimSet {
        DimSet(mask)
    }

    /// Whether `d` is in the set.
    pub fn contains(&self, d: usize) -> bool {
        d < 64 && self.0 & (1 << d) != 0
    }

    /// The indices, increasing.
    pub fn indices(&self) -> impl Iterator<Item = usize> + '_ {
        (0..64).filter(|&d| self.contains(d))
    }

    /// Number of dimensions in the set.
    pub fn len(&self) -> usize {
        self.0.count_ones() as usize
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.0 == 0
    }
}

impl Serialize for DimSet {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.indices())
    }
}

impl<'de> Deserialize<'de> for DimSet {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Vec::<usize>::deserialize(d)?;
        DimSet::new(&v).map_err(serde::de::Error::custom)
    }
}

impl ParamSelection {
    /// The dimensions whose goal entry the selection includes, for a DMP of `n_dims` dimensions.
    pub fn goal_dims(&self, n_dims: usize) -> Vec<usize> {
        match *self {
            ParamSelection::Shape => Vec::new(),
            ParamSelection::ShapeAndGoal => (0..n_dims).collect(),
            ParamSelection::ShapeAndGoals(set) => set.indices().filter(|&d| d < n_dims).collect(),
        }
    }

    /// Checks the selection against a DMP of `n_dims` dimensions.
    pub fn check(&self, n_dims: usize) -> Result<(), ConfigError> {
        if let ParamSelection::ShapeAndGoals(set) = *self {
            if let Some(d) = set.indices().find(|&d| d >= n_dims) {
                return Err(ConfigError::rule(format!(
                    "shape_and_goals lists dimension {d}, but the DMP has {n_dims} dimensions (0..{n_dims})"
                )));
            }
        }
        Ok(())
    }
}

/// A discrete DMP with `n_dims` transformation systems sharing one phase.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "DmpData", into = "DmpData")]
pub struct Dmp {
    params: DmpParams,
    tau: f64,
    y0: Vec<f64>,
    goal: Vec<f64>,
    scaling: Vec<ForcingScaling>,
    /// Dimension-major weights, `n_dims · n_basis`.
    weights: Vec<f64>,
    basis: GaussianBasis,
}

/// The serialised form of a [`Dmp`]: validated on the way in.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct DmpData {
    params: DmpParams,
    tau: f64,
    y0: Vec<f64>,
    goal: Vec<f64>,
    scaling: Vec<ForcingScaling>,
    weights: Vec<Vec<f64>>,
}

impl From<Dmp> for DmpData {
    fn from(d: Dmp) -> Self {
        let b = d.params.n_basis;
        Self {
            weights: d.weights.chunks(b).map(<[f64]>::to_vec).collect(),
            params: d.params,
            tau: d.tau,
            y0: d.y0,
            goal: d.goal,
            scaling: d.scaling,
        }
    }
}

impl TryFrom<DmpData> for Dmp {
    type Error = DmpError;
    fn try_from(d: DmpData) -> Result<Self, DmpError> {
        let mut dmp = Dmp::new(d.params, &d.y0, &d.goal, d.tau)?;
        same_size("scaling (one per dimension)", dmp.n_dims(), d.scaling.len())?;
        same_size(
            "weights (one row per dimension)",
            dmp.n_dims(),
            d.weights.len(),
        )?;
        dmp.scaling = d.scaling;
        let flat: Vec<f64> = d.weights.concat();
        dmp.set_theta(&flat)?;
        Ok(dmp)
    }
}

/// The residuals of [`Dmp::train`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainReport {
    /// Per dimension, RMS of the forcing-term regression residual.
    pub forcing_rms: Vec<f64>,
    /// Per dimension, RMS position error of the trained DMP (RK4 at the demonstration's mean step) against the
    /// demonstration.
    pub position_rms: Vec<f64>,
    /// `position_rms` divided by the dimension's range (`position_rms` itself where the range is zero).
    pub position_rms_relative: Vec<f64>,
    /// Per dimension, `|y(T) − g|` of the reproduction.
    pub end_error: Vec<f64>,
}

impl Dmp {
    /// A DMP from `y0` to `goal` with time constant `tau` (s) and zero weights (a pure spring). The forcing
    /// scaling is chosen per dimension from `|goal − y0|` and `params.min_amplitude`.
    pub fn new(params: DmpParams, y0: &[f64], goal: &[f64], tau: f64) -> Result<Self, DmpError> {
        params.check()?;
        positive("tau", tau)?;
        if y0.is_empty() {
            return Err(DmpError::InvalidParameter(ConfigError::range(
                "y0",
                "[]",
                "at least one dimension",
            )));
        }
        same_size("goal", y0.len(), goal.len())?;
        if let Some(dims) = params.gated_dims {
            if let Some(d) = dims.indices().find(|&d| d >= y0.len()) {
                return Err(DmpError::InvalidParameter(ConfigError::range(
                    "gated_dims",
                    d.to_string(),
                    "dimension indices below the DMP's number of dimensions",
                )));
            }
        }
        all_finite("y0", y0)?;
        all_finite("goal", goal)?;
        let scaling = y0
            .iter()
            .zip(goal)
            .map(|(a, b)| {
                if (b - a).abs() >= params.min_amplitude && (b - a).abs() > 0.0 {
                    ForcingScaling::GoalOffset
                } else {
                    ForcingScaling::Unit
                }
            })
            .collect();
        Ok(Self {
            basis: GaussianBasis::new(params.n_basis, &params.canonical()),
            weights: vec![0.0; y0.len() * params.n_basis],
            params,
            tau,
            y0: y0.to_vec(),
            goal: goal.to_vec(),
            scaling,
        })
    }

    /// Trains a DMP on a demonstration (at least 2 samples): `τ` = its duration, `y0` / `g` = its first / last
    /// positions, and per dimension a ridge regression of
    /// `f_target = τ² ÿ − α_z (β_z (g − y) − τ ẏ)` on the scaled basis activations. Returns the DMP and its
    /// training residuals.
    pub fn train(params: DmpParams, demo: &Trajectory) -> Result<(Self, TrainReport), DmpError> {
        let n = demo.n_steps();
        if n < 2 {
            return Err(DmpError::TooFewSamples {
                required: 2,
                found: n,
            });
        }
        let mut dmp = Self::new(
            params,
            demo.first().as_slice(),
            demo.last().as_slice(),
            demo.duration(),
        )?;
        let (nd, nb, tau) = (dmp.n_dims(), params.n_basis, dmp.tau);
        let (az, bz) = (params.alpha_z, params.beta_z);
        // Design matrices of the unscaled regressors ψ̄_j(x_t) v_t: with the configured gate, and (for the
        // dimensions it does not apply to) with the phase.
        let mut a_gated = DMatrix::zeros(n, nb);
        let mut a_phase = DMatrix::zeros(n, nb);
        let mut row = vec![0.0; nb];
        for t in 0..n {
            let (x, v) = dmp.phase_and_gate(demo.ts[t] - demo.ts[0]);
            dmp.basis.normalised(x, &mut row);
            for j in 0..nb {
                a_gated[(t, j)] = row[j] * v;
                a_phase[(t, j)] = row[j] * x;
            }
        }
        let gram_gated = a_gated.transpose() * &a_gated;
        let gram_phase = a_phase.transpose() * &a_phase;
        let mut forcing_rms = Vec::with_capacity(nd);
        for d in 0..nd {
            let (a, gram) = if dmp.gated(d) {
                (&a_gated, &gram_gated)
            } else {
                (&a_phase, &gram_phase)
            };
            let g = dmp.goal[d];
            let f = DVector::from_fn(n, |t, _| {
                tau * tau * demo.ydds[(t, d)]
                    - az * (bz * (g - demo.ys[(t, d)]) - tau * demo.yds[(t, d)])
            });
            let s = dmp.scale(d);
            let mut lhs = gram * (s * s);
            let lambda = params.regularisation * lhs.trace() / nb as f64;
            for j in 0..nb {
                lhs[(j, j)] += lambda.max(f64::MIN_POSITIVE);
            }
            let rhs = a.transpose() * &f * s;
            let theta = lhs
                .cholesky()
                .ok_or(DmpError::SingularRegression { dim: d })?
                .solve(&rhs);
            all_finite("trained weights", theta.as_slice())
                .map_err(|_| DmpError::SingularRegression { dim: d })?;
            let resid = a * &theta * s - &f;
            forcing_rms.push((resid.norm_squared() / n as f64).sqrt());
            dmp.weights[d * nb..(d + 1) * nb].copy_from_slice(theta.as_slice());
        }
        let dt = demo.duration() / (n - 1) as f64;
        let repro = dmp.integrate(dt, n, Integrator::Rk4)?;
        let position_rms: Vec<f64> = repro.rms_error(demo)?.iter().copied().collect();
        let range = demo.range();
        let position_rms_relative = position_rms
            .iter()
            .zip(range.iter())
            .map(|(&e, &r)| if r > 0.0 { e / r } else { e })
            .collect();
        let end = repro.last();
        let end_error = (0..nd).map(|d| (end[d] - dmp.goal[d]).abs()).collect();
        let report = TrainReport {
            forcing_rms,
            position_rms,
            position_rms_relative,
            end_error,
        };
        Ok((dmp, report))
    }

    /// Number of dimensions.
    pub fn n_dims(&self) -> usize {
        self.y0.len()
    }

    /// Basis functions per dimension.
    pub fn n_basis(&self) -> usize {
        self.params.n_basis
    }

    /// Number of shape parameters, `n_dims · n_basis`.
    pub fn n_theta(&self) -> usize {
        self.weights.len()
    }

    /// The tunables.
    pub fn params(&self) -> &DmpParams {
        &self.params
    }

    /// The basis functions.
    pub fn basis(&self) -> &GaussianBasis {
        &self.basis
    }

    /// The phase system.
    pub fn canonical(&self) -> CanonicalSystem {
        self.params.canonical()
    }

    /// Time constant `τ` (s): the movement's nominal duration.
    pub fn tau(&self) -> f64 {
        self.tau
    }

    /// Sets `τ` (finite, > 0): `τ' = c τ` plays the same movement `c` times slower.
    pub fn set_tau(&mut self, tau: f64) -> Result<(), DmpError> {
        self.tau = positive("tau", tau)?;
        Ok(())
    }

    /// Start position.
    pub fn y0(&self) -> &[f64] {
        &self.y0
    }

    /// Sets the start position (finite, one value per dimension).
    pub fn set_y0(&mut self, y0: &[f64]) -> Result<(), DmpError> {
        same_size("y0", self.n_dims(), y0.len())?;
        all_finite("y0", y0)?;
        self.y0.copy_from_slice(y0);
        Ok(())
    }

    /// Goal position.
    pub fn goal(&self) -> &[f64] {
        &self.goal
    }

    /// Sets the goal (finite, one value per dimension). `GoalOffset` dimensions stretch their forcing term by
    /// the new `g − y0`; `Unit` dimensions keep theirs.
    pub fn set_goal(&mut self, goal: &[f64]) -> Result<(), DmpError> {
        same_size("goal", self.n_dims(), goal.len())?;
        all_finite("goal", goal)?;
        self.goal.copy_from_slice(goal);
        Ok(())
    }

    /// The per-dimension forcing scaling.
    pub fn scaling(&self) -> &[ForcingScaling] {
        &self.scaling
    }

    /// Changes the per-dimension forcing scaling (one entry per dimension), rescaling each changed dimension's
    /// weights so that the trajectory stays the same (`θ' = θ s / s'`). Use it, for instance, to switch every
    /// dimension to [`ForcingScaling::Unit`] so that θ is in acceleration units everywhere and one exploration σ
    /// means the same in every dimension of a group. Switching a dimension with `g = y0` to `GoalOffset` is an
    /// error (its forcing term would vanish); nothing is changed then.
    pub fn set_scaling(&mut self, scaling: &[ForcingScaling]) -> Result<(), DmpError> {
        same_size("scaling", self.n_dims(), scaling.len())?;
        for (d, &new) in scaling.iter().enumerate() {
            if new == ForcingScaling::GoalOffset
                && (self.goal[d] - self.y0[d]).abs() <= f64::MIN_POSITIVE
            {
                return Err(DmpError::InvalidParameter(ConfigError::range(
                    "scaling",
                    format!("goal_offset for dimension {d} with g = y0"),
                    "unit scaling for dimensions whose goal equals their start",
                )));
            }
        }
        let nb = self.params.n_basis;
        for (d, &new) in scaling.iter().enumerate() {
            let old_scale = self.scale(d);
            self.scaling[d] = new;
            let ratio = old_scale / self.scale(d);
            self.weights[d * nb..(d + 1) * nb]
                .iter_mut()
                .for_each(|w| *w *= ratio);
        }
        Ok(())
    }

    /// The shape parameters θ, dimension-major.
    pub fn theta(&self) -> &[f64] {
        &self.weights
    }

    /// Sets θ (finite, `n_theta` values, dimension-major).
    pub fn set_theta(&mut self, theta: &[f64]) -> Result<(), DmpError> {
        same_size("theta", self.n_theta(), theta.len())?;
        all_finite("theta", theta)?;
        self.weights.copy_from_slice(theta);
        Ok(())
    }

    /// The parameters an optimiser sees under `sel`.
    pub fn params_vector(&self, sel: ParamSelection) -> Vec<f64> {
        let mut v = self.weights.clone();
        v.extend(
            sel.goal_dims(self.n_dims())
                .into_iter()
                .map(|d| self.goal[d]),
        );
        v
    }

    /// Number of parameters under `sel`.
    pub fn n_params(&self, sel: ParamSelection) -> usize {
        self.n_theta() + sel.goal_dims(self.n_dims()).len()
    }

    /// Sets the parameters selected by `sel` from `v` (as laid out by [`params_vector`](Self::params_vector)).
    pub fn set_params_vector(&mut self, sel: ParamSelection, v: &[f64]) -> Result<(), DmpError> {
        same_size("parameter vector", self.n_params(sel), v.len())?;
        let nt = self.n_theta();
        self.set_theta(&v[..nt])?;
        all_finite("goal", &v[nt..])?;
        for (d, &g) in sel.goal_dims(self.n_dims()).into_iter().zip(&v[nt..]) {
            self.goal[d] = g;
        }
        Ok(())
    }

    /// A copy with the parameters selected by `sel` replaced: what a roll-out integrates.
    pub fn with_params(&self, sel: ParamSelection, v: &[f64]) -> Result<Self, DmpError> {
        let mut d = self.clone();
        d.set_params_vector(sel, v)?;
        Ok(d)
    }

    #[inline]
    fn scale(&self, d: usize) -> f64 {
        match self.scaling[d] {
            ForcingScaling::GoalOffset => self.goal[d] - self.y0[d],
            ForcingScaling::Unit => 1.0,
        }
    }

    /// The phase `x` and the gate `v` at time `t`.
    #[inline]
    fn phase_and_gate(&self, t: f64) -> (f64, f64) {
        let x = self.params.canonical().phase(t, self.tau);
        (x, self.params.gating.value(t, self.tau, x))
    }

    /// Whether dimension `d` is gated by [`DmpParams::gating`] (else by the phase).
    #[inline]
    fn gated(&self, d: usize) -> bool {
        self.params.gated_dims.is_none_or(|s| s.contains(d))
    }

    /// Forcing terms `f_d(t)` of all dimensions at time `t`, into `out`; `psi` is scratch of length `n_basis`.
    fn forcing_into(&self, t: f64, psi: &mut [f64], out: &mut [f64]) {
        let (x, v) = self.phase_and_gate(t);
        self.basis.normalised(x, psi);
        let nb = self.params.n_basis;
        for (d, o) in out.iter_mut().enumerate() {
            let w = &self.weights[d * nb..(d + 1) * nb];
            let dot: f64 = w.iter().zip(psi.iter()).map(|(a, b)| a * b).sum();
            let gate = if self.gated(d) { v } else { x };
            *o = dot * gate * self.scale(d);
        }
    }

    /// Integrates `n_steps ≥ 1` samples at step `dt` (finite, > 0) from rest at `y0`: sample `k` is at time
    /// `k·dt`. Returns times, positions, velocities and accelerations (rows = time steps).
    pub fn integrate(
        &self,
        dt: f64,
        n_steps: usize,
        integrator: Integrator,
    ) -> Result<Trajectory, DmpError> {
        positive("dt", dt)?;
        if n_steps == 0 {
            return Err(DmpError::TooFewSamples {
                required: 1,
                found: 0,
            });
        }
        let nd = self.n_dims();
        let (az, bz, tau) = (self.params.alpha_z, self.params.beta_z, self.tau);
        let mut psi = vec![0.0; self.params.n_basis];
        let (mut f0, mut fh, mut f1) = (vec![0.0; nd], vec![0.0; nd], vec![0.0; nd]);
        let mut y = self.y0.clone();
        let mut z = vec![0.0; nd];
        let mut ys = DMatrix::zeros(n_steps, nd);
        let mut yds = DMatrix::zeros(n_steps, nd);
        let mut ydds = DMatrix::zeros(n_steps, nd);
        let g = &self.goal;
        let zdot = |d: usize, y: f64, z: f64, f: f64| (az * (bz * (g[d] - y) - z) + f) / tau;
        self.forcing_into(0.0, &mut psi, &mut f0);
        for k in 0..n_steps {
            let t = k as f64 * dt;
            for d in 0..nd {
                ys[(k, d)] = y[d];
                yds[(k, d)] = z[d] / tau;
                ydds[(k, d)] = zdot(d, y[d], z[d], f0[d]) / tau;
            }
            if k + 1 == n_steps {
                break;
            }
            self.forcing_into((k + 1) as f64 * dt, &mut psi, &mut f1);
            match integrator {
                Integrator::Euler => {
                    for d in 0..nd {
                        let zd = zdot(d, y[d], z[d], f0[d]);
                        y[d] += dt * z[d] / tau;
                        z[d] += dt * zd;
                    }
                }
                Integrator::Rk4 => {
                    self.forcing_into(t + 0.5 * dt, &mut psi, &mut fh);
                    for d in 0..nd {
                        let (y0, z0) = (y[d], z[d]);
                        let (k1y, k1z) = (z0 / tau, zdot(d, y0, z0, f0[d]));
                        let (y1, z1) = (y0 + 0.5 * dt * k1y, z0 + 0.5 * dt * k1z);
                        let (k2y, k2z) = (z1 / tau, zdot(d, y1, z1, fh[d]));
                        let (y2, z2) = (y0 + 0.5 * dt * k2y, z0 + 0.5 * dt * k2z);
                        let (k3y, k3z) = (z2 / tau, zdot(d, y2, z2, fh[d]));
                        let (y3, z3) = (y0 + dt * k3y, z0 + dt * k3z);
                        let (k4y, k4z) = (z3 / tau, zdot(d, y3, z3, f1[d]));
                        y[d] = y0 + dt / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y);
                        z[d] = z0 + dt / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z);
                    }
                }
            }
            std::mem::swap(&mut f0, &mut f1);
        }
        let ts = DVector::from_fn(n_steps, |k, _| k as f64 * dt);
        Ok(Trajectory { ts, ys, yds, ydds })
    }

    /// Integrates over `[0, duration]` at step `dt`: `round(duration / dt) + 1` samples.
    pub fn integrate_for(
        &self,
        dt: f64,
        duration: f64,
        integrator: Integrator,
    ) -> Result<Trajectory, DmpError> {
        positive("dt", dt)?;
        if !(duration.is_finite() && duration >= 0.0 && duration / dt < 1e8) {
            return Err(DmpError::InvalidParameter(ConfigError::range(
                "duration",
                duration.to_string(),
                "a finite duration >= 0 giving at most 1e8 samples",
            )));
        }
        self.integrate(dt, (duration / dt).round() as usize + 1, integrator)
    }

    /// What PI² needs to know about this policy, for roll-outs sampled at `k·dt`, `k < n_steps`: one parameter
    /// block per dimension whose time-step rows are the basis vectors
    /// `[g_t]_j = ψ_j(x_t) v_t s_d / Σ_k ψ_k(x_t)` and the raw activations `ψ_j(x_t)`. Under
    /// [`ParamSelection::ShapeAndGoal`] (or `ShapeAndGoals`) the goal parameters belong to no block (PI² then updates them from the
    /// whole-trajectory costs).
    pub fn policy_structure(
        &self,
        sel: ParamSelection,
        dt: f64,
        n_steps: usize,
    ) -> Result<PolicyStructure, DmpError> {
        positive("dt", dt)?;
        if n_steps == 0 {
            return Err(DmpError::TooFewSamples {
                required: 1,
                found: 0,
            });
        }
        let nb = self.params.n_basis;
        let mut raw = DMatrix::zeros(n_steps, nb);
        let mut normalised = DMatrix::zeros(n_steps, nb);
        let mut normalised_phase = DMatrix::zeros(n_steps, nb);
        let mut psi = vec![0.0; nb];
        for t in 0..n_steps {
            let (x, v) = self.phase_and_gate(t as f64 * dt);
            self.basis.activations(x, &mut psi);
            for j in 0..nb {
                raw[(t, j)] = psi[j];
            }
            self.basis.normalised(x, &mut psi);
            for j in 0..nb {
                normalised[(t, j)] = psi[j] * v;
                normalised_phase[(t, j)] = psi[j] * x;
            }
        }
        let blocks = (0..self.n_dims())
            .map(|d| ParamBlock {
                offset: d * nb,
                basis_vectors: if self.gated(d) {
                    &normalised * self.scale(d)
                } else {
                    &normalised_phase * self.scale(d)
                },
                activations: raw.clone(),
            })
            .collect();
        PolicyStructure::new(self.n_params(sel), n_steps, blocks).map_err(|e| {
            DmpError::InvalidParameter(ConfigError::range(
                "policy structure",
                e.to_string(),
                "consistent parameter blocks",
            ))
        })
    }

    /// Serialises to JSON (weights as one array per dimension).
    pub fn to_json(&self) -> Result<String, DmpError> {
        Ok(serde_json::to_string_pretty(self)?)
    }

    /// Deserialises from JSON, validating every field.
    pub fn from_json(s: &str) -> Result<Self, DmpError> {
        Ok(serde_json::from_str(s)?)
    }
}
