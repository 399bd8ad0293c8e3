//! planner (work in progress)
