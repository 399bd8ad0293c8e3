//! # The CSV files each experiment's figures are drawn from
//!
//! For every CSV an experiment writes, the exact columns and what each may hold
//! ([`crate::report::validate`]), so that `pi2grasp plot` can check every file a figure depends on before
//! it draws anything, and refuse (naming the file, line and column) instead of drawing an empty or wrong
//! figure over a good one. NaN is allowed only where the experiment writes it on purpose: Welch statistics
//! of identical samples (Fig. 5), intervals of a single seed and cells without a paper value (Table I), and
//! the error of a faulted roll-out (finger swap).

use std::path::Path;

use super::{files_of, ExperimentError, Result};
use crate::report::validate::{check_csv, CsvSpec};

pub(crate) const FIG3: &[CsvSpec] = &[
    CsvSpec {
        file: "learning_curves.csv",
        columns: super::fig3::CurveCsvRow::COLUMNS,
    },
    CsvSpec {
        file: "fresh.csv",
        columns: super::fig3::FreshRow::COLUMNS,
    },
    CsvSpec {
        file: "fresh_trials.csv",
        columns: super::fig3::FreshTrialRow::COLUMNS,
    },
];

pub(crate) const FIG4: &[CsvSpec] = &[
    CsvSpec {
        file: "paths.csv",
        columns: super::fig4::PathRow::COLUMNS,
    },
    CsvSpec {
        file: "adaptation.csv",
        columns: super::fig4::AdaptationRow::COLUMNS,
    },
    CsvSpec {
        file: "distributions.csv",
        columns: super::fig4::DistributionRow::COLUMNS,
    },
];

pub(crate) const FIG5: &[CsvSpec] = &[
    CsvSpec {
        file: "span.csv",
        columns: super::fig5::SpanRow::COLUMNS,
    },
    CsvSpec {
        file: "span_summary.csv",
        columns: super::fig5::SpanSummaryRow::COLUMNS,
    },
    CsvSpec {
        file: "flex.csv",
        columns: super::fig5::FlexRow::COLUMNS,
    },
];

pub(crate) const FINGER_SWAP: &[CsvSpec] = &[
    CsvSpec {
        file: "failures.csv",
        columns: super::finger_swap::FailureRow::COLUMNS,
    },
    CsvSpec {
        file: "trials.csv",
        columns: super::finger_swap::TrialRow::COLUMNS,
    },
];

pub(crate) const FIG6: &[CsvSpec] = &[CsvSpec {
    file: "cells.csv",
    columns: super::fig6::CellRow::COLUMNS,
}];

pub(crate) const TABLE1: &[CsvSpec] = &[
    CsvSpec {
        file: "table1.csv",
        columns: super::table1::TableRow::COLUMNS,
    },
    CsvSpec {
        file: "table1_per_seed.csv",
        columns: super::table1::SeedRow::COLUMNS,
    },
    CsvSpec {
        file: "learning_curves.csv",
        columns: super::table1::CurveRow::COLUMNS,
    },
    CsvSpec {
        file: "table1_trials.csv",
        columns: super::table1::TrialRow::COLUMNS,
    },
];

pub(crate) const FIG7: &[CsvSpec] = &[
    CsvSpec {
        file: "grasps.csv",
        columns: super::fig7::GraspRow::COLUMNS,
    },
    CsvSpec {
        file: "fresh.csv",
        columns: super::fig7::FreshRow::COLUMNS,
    },
    CsvSpec {
        file: "correlations.csv",
        columns: super::fig7::CorrelationRow::COLUMNS,
    },
    CsvSpec {
        file: "learning_curves.csv",
        columns: super::fig7::CurveRow::COLUMNS,
    },
];

pub(crate) const OPTIMIZERS: &[CsvSpec] = &[
    CsvSpec {
        file: "learning_curves.csv",
        columns: super::optimizers::CurveCsvRow::COLUMNS,
    },
    CsvSpec {
        file: "fresh.csv",
        columns: super::optimizers::FreshRow::COLUMNS,
    },
    CsvSpec {
        file: "fresh_trials.csv",
        columns: super::optimizers::FreshTrialRow::COLUMNS,
    },
    CsvSpec {
        file: "comparison.csv",
        columns: super::optimizers::ComparisonRow::COLUMNS,
    },
];

pub(crate) const UNCERTAINTY: &[CsvSpec] = &[
    CsvSpec {
        file: "learning_curves.csv",
        columns: super::uncertainty::CurveCsvRow::COLUMNS,
    },
    CsvSpec {
        file: "results.csv",
        columns: super::uncertainty::ResultRow::COLUMNS,
    },
    CsvSpec {
        file: "positions.csv",
        columns: super::uncertainty::PositionRow::COLUMNS,
    },
];

pub(crate) const OBJECTS: &[CsvSpec] = &[
    CsvSpec {
        file: "learning_curves.csv",
        columns: super::objects::CurveCsvRow::COLUMNS,
    },
    CsvSpec {
        file: "objects.csv",
        columns: super::objects::ResultRow::COLUMNS,
    },
    CsvSpec {
        file: "fresh.csv",
        columns: super::objects::TrialRow::COLUMNS,
    },
    CsvSpec {
        file: "grasps.csv",
        columns: super::objects::GraspRow::COLUMNS,
    },
];

/// The CSV files of experiment `name`, with their columns.
pub fn csv_specs(name: &str) -> &'static [CsvSpec] {
    super::registry::find(name)
        .map(|e| e.csv_specs())
        .unwrap_or(&[])
}

/// Checks every CSV file of experiment `name` in `dir` (every `.csv` among its files, whether its figures
/// read it or not), stopping at the first problem.
pub fn check_inputs(name: &str, dir: &Path) -> Result<()> {
    let specs = csv_specs(name);
    for file in files_of(name).iter().filter(|f| f.ends_with(".csv")) {
        let spec = specs
            .iter()
            .find(|s| s.file == *file)
            .ok_or_else(|| ExperimentError::Setup(format!("{name}: no column list for {file}")))?;
        check_csv(dir, spec).map_err(ExperimentError::Input)?;
    }
    Ok(())
}
