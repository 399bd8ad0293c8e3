//! # The CSV files each experiment's figures are drawn from
//!
//! For every CSV an experiment writes, the exact columns (declared beside its row types, in its module) and what each may hold
//! ([`crate::report::validate`]), so that `pi2grasp plot` can check every file a figure depends on before
//! it draws anything, and refuse (naming the file, line and column) instead of drawing an empty or wrong
//! figure over a good one. NaN is allowed only where the experiment writes it on purpose: Welch statistics
//! of identical samples (Fig. 5), intervals of a single seed and cells without a paper value (Table I), and
//! the error of a faulted roll-out (finger swap).

use std::path::Path;

use super::common::{ExperimentError, Result};
use super::registry::files_of;
use crate::report::validate::check_csv;

/// The CSV files of experiment `name`, with their columns (each experiment's [`About::csv_specs`](super::experiment::About::csv_specs)).
pub use super::registry::csv_specs;

/// Checks every CSV file of experiment `name` in `dir` (every `.csv` among its files, whether its figures
/// read it or not), stopping at the first problem.
pub fn check_inputs(name: &str, dir: &Path) -> Result<()> {
    let specs = csv_specs(name);
    for file in files_of(name).iter().filter(|f| f.ends_with(".csv")) {
        let spec =
            specs
                .iter()
                .find(|s| s.file == *file)
                .ok_or_else(|| ExperimentError::NoColumns {
                    experiment: name.to_string(),
                    file: file.to_string(),
                })?;
        check_csv(dir, spec).map_err(ExperimentError::Input)?;
    }
    Ok(())
}
