//! The integration-test suite: one crate, one module per area.
mod planner_gws;
