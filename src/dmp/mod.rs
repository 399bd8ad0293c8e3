//! # Dynamic Movement Primitives
//!
//! Discrete, multi-dimensional DMPs in the form of Ijspeert et al. (2013), trained on demonstrations, integrated
//! at a chosen time step, and exposed to optimisers as a flat parameter vector plus the per-time-step basis
//! vectors PI² projects its exploration onto. Nothing here knows about physics: a DMP maps parameters to a
//! sampled trajectory, and that is all.
//!
//! ## Architecture
//!
//! ```text
//! minjerk.rs      PiecewiseMinJerk: via-points + durations ─sample(dt)─▶ Trajectory   (the initial motion)
//! trajectory.rs   Trajectory: ts, ys, yds, ydds (rows = time steps, nalgebra matrices)
//! dmp.rs          Dmp::train(params, &Trajectory) ─▶ (Dmp, TrainReport)
//!                 Dmp::integrate(dt, n, Euler|Rk4) ─▶ Trajectory;  set_goal, set_tau (generalisation)
//!                 θ access (ParamSelection), policy_structure() ─▶ optim::PolicyStructure (g_t for PI²)
//!                 serde / JSON (validated on load)
//! canonical.rs    the shared phase x(t) = exp(−α_x t / τ), closed form, and the forcing gate
//! basis.rs        Gaussian kernels over the phase
//! orientation.rs  orientation ↔ rotation vector relative to a reference (3 DMP dimensions)
//! error.rs        DmpError
//! ```
//!
//! A typical grasp policy: build the two-phase minimum-jerk trajectory, convert its orientation to rotation
//! vectors with [`RelativeOrientation`], train a 10-D [`Dmp`], hand `dmp.theta()` and
//! `dmp.policy_structure(..)` to the optimiser, and in every roll-out integrate
//! `dmp.with_params(ParamSelection::Shape, θ)`.
//!
//! ```
//! use nalgebra::DVector;
//! use pi2grasp::dmp::{Dmp, DmpParams, Integrator, PiecewiseMinJerk};
//! let demo = PiecewiseMinJerk::single(DVector::from_vec(vec![0.0, 1.0]), DVector::from_vec(vec![1.0, 1.0]), 1.0)
//!     .unwrap()
//!     .sample(0.01)
//!     .unwrap();
//! let (dmp, report) = Dmp::train(DmpParams::default(), &demo).unwrap();
//! assert!(report.position_rms_relative[0] < 0.01);
//! let traj = dmp.integrate(0.01, 101, Integrator::Rk4).unwrap();
//! assert_eq!(traj.ys.nrows(), 101);
//! ```
//!
//! ## References
//! - A. J. Ijspeert, J. Nakanishi, H. Hoffmann, P. Pastor, S. Schaal. *Dynamical movement primitives: learning
//!   attractor models for motor behaviors.* Neural Computation 25(2):328–373, 2013. doi:10.1162/NECO_a_00393
//! - T. Flash, N. Hogan. *The coordination of arm movements.* Journal of Neuroscience 5(7), 1985.
//!   doi:10.1523/JNEUROSCI.05-07-01688.1985
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644

mod basis;
mod canonical;
#[allow(clippy::module_inception)]
mod dmp;
mod error;
mod minjerk;
mod orientation;
mod trajectory;

pub use basis::GaussianBasis;
pub use canonical::{CanonicalSystem, Gating};
pub use dmp::{DimSet, Dmp, DmpParams, ForcingScaling, Integrator, ParamSelection, TrainReport};
pub use error::DmpError;
pub use minjerk::{min_jerk_1d, PiecewiseMinJerk};
pub use orientation::{unwrap_rotation_vectors, RelativeOrientation};
pub use trajectory::Trajectory;
