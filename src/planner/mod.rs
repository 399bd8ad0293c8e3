//! # The grasp planner
//!
//! Chooses a grasp for the object before learning starts, as GraspIt! does in Stulp et al.
//! (ICRA 2011): candidate hand poses are scored by the quality of the contacts they make.
//!
//! - [`gws`]: the grasp wrench space of a set of frictional point contacts and its
//!   Ferrari–Canny ε and volume qualities (the mathematics, no physics).
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644
//! - A. T. Miller, P. K. Allen. *GraspIt! A versatile simulator for robotic grasping.* IEEE Robotics
//!   & Automation Magazine 11(4):110–122, 2004. doi:10.1109/MRA.2004.1371616

pub mod gws;
