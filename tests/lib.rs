//! The integration-test suite: one crate, one module per area.
mod dmp;
mod optim;
fn main() {}
