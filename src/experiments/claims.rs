//! # The generated tables of results/README.md
//!
//! Each table is a pure function of the experiment folders under a results root (see [`super::analyse`]).
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644

use std::path::Path;

use super::Result;

/// The tables, by marker key.
pub(crate) fn tables(_root: &Path) -> Result<Vec<(String, String)>> {
    Ok(Vec::new())
}
