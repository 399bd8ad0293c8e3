//! grasp (work in progress)
