//! optim (work in progress)
