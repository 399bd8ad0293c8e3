//! # The grasp-under-uncertainty task
//!
//! Where physics meets learning (Stulp et al. 2011, Sec. IV–V): grasp definitions, the policy (a 10-D DMP
//! and its paper-style initialisation), the uncertainty in the object's position, the calibrated exploration
//! noise, and the roll-out that turns shape parameters into an outcome and a boolean cost. The scripted
//! grasp of the foundation lives here too.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644
//! - V. N. Christopoulos, P. R. Schrater. *Grasping objects with environmentally induced position
//!   uncertainty.* PLoS Computational Biology 5(10), 2009 (the rotated-Gaussian protocol the paper follows).

pub(crate) mod definition;
pub mod evaluate;
pub mod exploration;
pub mod export;
pub mod policy;
pub mod scripted;
pub mod task;
pub mod uncertainty;

pub use definition::{GraspDefinition, Pose};
pub use evaluate::{evaluate, Trial};
pub use policy::{GraspPolicy, PolicyError};
pub use task::{
    closed_grasp_reference, with_measured_reference, Fault, GraspOutcome, GraspTask, RolloutError,
    SuccessCriterion, SUCCESS_TOLERANCE,
};
pub use uncertainty::{
    GaussianMixture, ObjectOffset, PoseGaussian, PositionDistribution, RotatedGaussian,
    UncertaintySpec, UniformRectangle,
};
