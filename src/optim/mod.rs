//! # Policy improvement: PI², PI^BB, covariance adaptation, and the loop that runs them
//!
//! Black-box and path-integral policy improvement for parameterised policies, in the form used by Stulp et al.
//! (2011) to learn grasps under uncertainty: `K` noisy roll-outs per update, exponentiated normalised costs,
//! reward-weighted averaging, then a noise-free evaluation. Nothing here knows about physics or DMPs beyond the
//! [`PolicyStructure`] (per-time-step basis vectors) that PI² needs.
//!
//! ## Architecture
//!
//! ```text
//! config.rs      OptimizerConfig (serde, deny_unknown_fields, check() names the bad field):
//!                rule = Pi2 | PiBB | CmaEs, K, h, TiePolicy, reuse, control cost, CovarianceUpdate
//! optimizer.rs   Optimizer: the whole serialisable state (θ, Σ, RNG, counters, reuse) = a checkpoint;
//!                sample() ─▶ K (+ reused) θ+ε;  update(θs, costs, structure) ─▶ θ', Σ'   (one step)
//! pi2.rs         the PI² step (cost-to-go, projection M_t, per-step weights, (N − i)ψ temporal average)
//! pibb.rs        the PI^BB step (whole-vector reward-weighted averaging)
//! cmaes.rs       CMA-ES (the `cmaes` crate) as ask/tell, its state replayed from the recorded costs
//! weights.rs     exp(−h (S − min)/(max − min)) with the explicit tie policy
//! covariance.rs  Covariance (diagonal | full), decay, adaptation with a lower bound, sampling
//! structure.rs   PolicyStructure: parameter blocks with g_t and ψ_t per time step
//! task.rs        Task (rollout → Outcome, cost → Cost, E evaluations), RolloutCtx, Cost
//! rng.rs         master seed → one ChaCha8Rng stream per roll-out
//! runner.rs      Runner: the loop; one rayon choke point for all roll-outs; stop flag, target, max updates
//! observer.rs    Observer (closures too), CsvObserver, LogObserver
//! checkpoint.rs  Checkpointer (record, save, load), CheckpointEvery: what the runner saves, and how often
//! ```
//!
//! Determinism: exploration noise is drawn sequentially from the optimiser's own stream, and each roll-out
//! gets the stream of its (update, kind, index), so a seed gives the same learning curve with 1 or N threads
//! and after a checkpoint/resume.
//!
//! ```
//! use pi2grasp::optim::*;
//! use rand::Rng;
//!
//! /// Minimise |θ − 3|² observed with noise: a terminal cost only, so PI^BB needs no policy structure.
//! struct Quadratic;
//! impl Task for Quadratic {
//!     type Outcome = f64;
//!     fn rollout(&self, theta: &[f64], ctx: &RolloutCtx) -> f64 {
//!         let noise = if ctx.is_exploration() { ctx.rng().random_range(-0.01..0.01) } else { 0.0 };
//!         theta.iter().map(|t| (t - 3.0).powi(2)).sum::<f64>() + noise
//!     }
//!     fn cost(&self, o: &f64) -> Cost { Cost::terminal(*o) }
//!     fn n_evaluations(&self) -> usize { 1 }
//! }
//!
//! let config = OptimizerConfig { rule: UpdateRule::PiBB, n_rollouts: 10, ..OptimizerConfig::default() };
//! let opt = Optimizer::new(config, vec![0.0; 2], Covariance::from_std_devs(&[1.0, 1.0])?, 42)?;
//! let mut checkpoint = String::new();
//! let mut runner = Runner::new(&Quadratic, opt)
//!     .max_updates(30)
//!     .observer(|_r: &UpdateReport<f64>, o: &Optimizer| { checkpoint = o.to_json()?; Ok(()) });
//! assert_eq!(runner.run()?, StopReason::MaxUpdates);
//! assert!(runner.optimizer().mean().iter().all(|t| (t - 3.0).abs() < 0.1));
//! # Ok::<(), OptimError>(())
//! ```
//!
//! ## References
//! - E. Theodorou, J. Buchli, S. Schaal. *A generalized path integral control approach to reinforcement
//!   learning.* JMLR 11:3137–3181, 2010.
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644
//! - F. Stulp, O. Sigaud. *Path integral policy improvement with covariance matrix adaptation.* ICML 2012.
//! - F. Stulp, O. Sigaud. *Robot skill learning: from reinforcement learning to evolution strategies.* Paladyn,
//!   Journal of Behavioral Robotics 4(1):49–61, 2013. doi:10.2478/pjbr-2013-0003

mod checkpoint;
pub(crate) mod cmaes;
mod config;
mod covariance;
mod error;
mod observer;
mod optimizer;
mod pi2;
mod pibb;
pub mod rng;
mod runner;
mod structure;
mod task;
mod weights;

pub use checkpoint::{CheckpointEvery, Checkpointer, MemoryCheckpoint};
pub use config::{
    CovarianceUpdate, OptimizerConfig, SuccessRule, TiePolicy, UpdateRule, MAX_ROLLOUTS,
};
pub use covariance::Covariance;
pub use error::{ConfigError, OptimError};
pub use observer::{CsvObserver, LogObserver, Observer, ObserverError};
pub use optimizer::{Optimizer, Sample, UpdateInfo};
pub use runner::{RolloutRecord, Runner, StopReason, UpdateReport};
pub use structure::{ParamBlock, PolicyStructure};
pub use task::{Cost, RolloutCtx, RolloutKind, Task};
