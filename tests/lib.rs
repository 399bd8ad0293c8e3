//! The integration-test suite: one crate, one module per area.
mod cmaes;
mod common;
mod dmp;
mod export;
mod install;
mod jobs;
mod learn;
mod mujoco;
mod optim;
mod planner;
mod planner_gws;
mod reliability;
mod reliability_io;
mod render;
mod reproduce;
mod robot;
mod uncertainty;
