//! dmp (work in progress)
