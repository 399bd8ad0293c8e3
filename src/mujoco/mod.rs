//! MuJoCo 2.2.2 bindings (work in progress)
pub mod sys;
