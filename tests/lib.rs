//! The integration-test suite: one crate, one module per area.
mod learn;
mod mujoco;
mod planner_gws;
mod robot;
