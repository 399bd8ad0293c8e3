//! The integration-test suite: one crate, one module per area.
mod mujoco;
mod planner_gws;
mod robot;
