//! # The grasp-under-uncertainty task
//!
//! Where physics meets learning (Stulp et al. 2011, Sec. IV): grasp definitions, the scripted grasp of
//! the foundation, and (with the learning issue) the roll-out that turns a DMP into an outcome.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644

pub mod definition;
pub mod scripted;

pub use definition::{GraspDefinition, Pose};
