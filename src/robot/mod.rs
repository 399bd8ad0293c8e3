//! robot (work in progress)
