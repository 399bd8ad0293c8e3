//! # Drawing planned grasps
//!
//! One PNG with a row per grasp: the object's outline seen from the side (world x–z) and from above
//! (world x–y), the palm, the finger links at the contact posture and the contacts with their normals.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011, Fig. 7.
//!   doi:10.1109/ICRA.2011.5979644
