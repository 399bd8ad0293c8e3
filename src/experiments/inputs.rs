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
use crate::report::validate::{check_csv, Col::*, CsvSpec};

pub(crate) const FIG3: &[CsvSpec] = &[
    CsvSpec {
        file: "learning_curves.csv",
        columns: &[
            ("alpha_deg", Real),
            ("seed", Count),
            ("update", Count),
            ("rollouts", Count),
            ("success_rate", Rate),
            ("lift_success_rate", Rate),
            ("exploration_success_rate", OptRate),
            ("faulted_rollouts", Count),
        ],
    },
    CsvSpec {
        file: "fresh.csv",
        columns: &[
            ("alpha_deg", Real),
            ("seed", Count),
            ("policy", Text),
            ("trials", Count),
            ("success_rate", Rate),
            ("lift_success_rate", Rate),
        ],
    },
];

pub(crate) const FIG4: &[CsvSpec] = &[
    CsvSpec {
        file: "paths.csv",
        columns: &[
            ("alpha_deg", Real),
            ("seed", Count),
            ("policy", Text),
            ("t", NonNeg),
            ("x", Real),
            ("y", Real),
        ],
    },
    CsvSpec {
        file: "adaptation.csv",
        columns: &[
            ("alpha_deg", Real),
            ("seed", Count),
            ("yaw_initial_rad", Real),
            ("yaw_rad", Real),
            ("initial_x", Real),
            ("initial_y", Real),
            ("preshape_x", Real),
            ("preshape_y", Real),
            ("displacement_mm", NonNeg),
            ("direction_deg", Real),
        ],
    },
    CsvSpec {
        file: "distributions.csv",
        columns: &[
            ("alpha_deg", Real),
            ("sigma_major_m", NonNeg),
            ("sigma_minor_m", NonNeg),
            ("center_x", Real),
            ("center_y", Real),
            ("object_radius_m", NonNeg),
        ],
    },
];

pub(crate) const FIG5: &[CsvSpec] = &[
    CsvSpec {
        file: "span.csv",
        columns: &[
            ("alpha_deg", Real),
            ("seed", Count),
            ("policy", Text),
            ("t", NonNeg),
            ("span_mm", NonNeg),
        ],
    },
    CsvSpec {
        file: "span_summary.csv",
        columns: &[
            ("alpha_deg", Real),
            ("seed", Count),
            ("max_span_initial_mm", NonNeg),
            ("max_span_learned_mm", NonNeg),
            ("increase_pct", Real),
            ("span_half_initial_mm", NonNeg),
            ("span_half_learned_mm", NonNeg),
            ("increase_half_pct", Real),
        ],
    },
    CsvSpec {
        file: "flex.csv",
        columns: &[
            ("t", NonNeg),
            ("f1_initial", Real),
            ("f2_initial", Real),
            ("f3_initial", Real),
            ("f1_mean", Real),
            ("f2_mean", Real),
            ("f3_mean", Real),
            ("welch_t", RealOrNaN),
            ("welch_df", RealOrNaN),
            ("p", RateOrNaN),
            ("significant", Bool),
        ],
    },
];

pub(crate) const FINGER_SWAP: &[CsvSpec] = &[
    CsvSpec {
        file: "failures.csv",
        columns: &[
            ("seed", Count),
            ("variant", Text),
            ("trials", Count),
            ("failures", Count),
            ("faults", Count),
        ],
    },
    CsvSpec {
        file: "trials.csv",
        columns: &[
            ("seed", Count),
            ("variant", Text),
            ("trial", Count),
            ("dx_m", Real),
            ("dy_m", Real),
            ("success", Bool),
            ("relative_error_mm", NonNegOrNaN),
            ("fault", Text),
        ],
    },
];

pub(crate) const FIG6: &[CsvSpec] = &[CsvSpec {
    file: "cells.csv",
    columns: &[
        ("seed", Count),
        ("policy", Text),
        ("cell_dx_m", Real),
        ("cell_dy_m", Real),
        ("object_x", Real),
        ("object_y", Real),
        ("trials", Count),
        ("failures", Count),
        ("faults", Count),
        ("success_rate", Rate),
        ("good_rate", Rate),
    ],
}];

pub(crate) const TABLE1: &[CsvSpec] = &[
    CsvSpec {
        file: "table1.csv",
        columns: &[
            ("sigma_train_cm", NonNeg),
            ("sigma_test_cm", NonNeg),
            ("success_rate", Rate),
            ("n_seeds", Count),
            ("ci95_low", RealOrNaN),
            ("ci95_high", RealOrNaN),
            ("paper", RateOrNaN),
        ],
    },
    CsvSpec {
        file: "table1_per_seed.csv",
        columns: &[
            ("sigma_train_cm", NonNeg),
            ("sigma_test_cm", NonNeg),
            ("seed", Count),
            ("trials", Count),
            ("success_rate", Rate),
            ("faults", Count),
        ],
    },
    CsvSpec {
        file: "learning_curves.csv",
        columns: &[
            ("sigma_cm", NonNeg),
            ("seed", Count),
            ("update", Count),
            ("success_rate", Rate),
        ],
    },
];

pub(crate) const FIG7: &[CsvSpec] = &[
    CsvSpec {
        file: "grasps.csv",
        columns: &[
            ("object", Text),
            ("grasp", Text),
            ("rank", Count),
            ("volume", NonNeg),
            ("epsilon", Real),
            ("robustness", Rate),
            ("initial_success", Rate),
            ("final_success", Rate),
            ("fresh_initial_success", Rate),
            ("fresh_final_success", Rate),
        ],
    },
    CsvSpec {
        file: "fresh.csv",
        columns: &[
            ("object", Text),
            ("grasp", Text),
            ("rank", Count),
            ("seed", Count),
            ("policy", Text),
            ("index", Count),
            ("dx_cm", Real),
            ("dy_cm", Real),
            ("success", Bool),
            ("lift", Bool),
            ("fault", Text),
        ],
    },
    CsvSpec {
        file: "correlations.csv",
        columns: &[
            ("quality", Text),
            ("success", Text),
            // NaN when either side is constant over the grasps.
            ("spearman_rho", RealOrNaN),
            ("p", RateOrNaN),
            ("n", Count),
        ],
    },
    CsvSpec {
        file: "learning_curves.csv",
        columns: &[
            ("object", Text),
            ("grasp", Text),
            ("rank", Count),
            ("volume", NonNeg),
            ("epsilon", Real),
            ("seed", Count),
            ("update", Count),
            ("success_rate", Rate),
        ],
    },
];

pub(crate) const OPTIMIZERS: &[CsvSpec] = &[
    CsvSpec {
        file: "learning_curves.csv",
        columns: &[
            ("optimizer", Text),
            ("alpha_deg", Real),
            ("seed", Count),
            ("update", Count),
            ("rollouts", Count),
            ("success_rate", Rate),
            ("lift_success_rate", Rate),
            ("exploration_success_rate", OptRate),
        ],
    },
    CsvSpec {
        file: "fresh.csv",
        columns: &[
            ("optimizer", Text),
            ("alpha_deg", Real),
            ("seed", Count),
            ("trials", Count),
            ("success_rate", Rate),
            ("lift_success_rate", Rate),
        ],
    },
    CsvSpec {
        file: "comparison.csv",
        columns: &[
            ("optimizer", Text),
            ("alpha_deg", Real),
            ("seeds", Count),
            ("initial_success", Rate),
            ("final_success", Rate),
            // A single seed has no interval; the reference has no test against itself.
            ("final_low", RealOrNaN),
            ("final_high", RealOrNaN),
            ("rollouts_to_90", OptCount),
            ("rollouts_to_95", OptCount),
            ("best_curve", Rate),
            ("diff_vs_reference", Real),
            ("paired_t", RealOrNaN),
            ("paired_p", RateOrNaN),
            ("better", Count),
            ("equal", Count),
            ("worse", Count),
        ],
    },
];

pub(crate) const UNCERTAINTY: &[CsvSpec] = &[
    CsvSpec {
        file: "learning_curves.csv",
        columns: &[
            ("case", Text),
            ("trained_on", Text),
            ("seed", Count),
            ("update", Count),
            ("rollouts", Count),
            ("success_rate", Rate),
            ("lift_success_rate", Rate),
        ],
    },
    CsvSpec {
        file: "results.csv",
        columns: &[
            ("case", Text),
            ("kind", Text),
            ("seed", Count),
            ("policy", Text),
            ("trials", Count),
            ("success_rate", Rate),
            ("lift_success_rate", Rate),
        ],
    },
    CsvSpec {
        file: "positions.csv",
        columns: &[
            ("case", Text),
            ("seed", Count),
            ("policy", Text),
            ("index", Count),
            ("dx_cm", Real),
            ("dy_cm", Real),
            ("yaw_deg", Real),
            ("success", Bool),
        ],
    },
];

pub(crate) const OBJECTS: &[CsvSpec] = &[
    CsvSpec {
        file: "learning_curves.csv",
        columns: &[
            ("object", Text),
            ("seed", Count),
            ("update", Count),
            ("rollouts", Count),
            ("success_rate", Rate),
            ("lift_success_rate", Rate),
            ("skipped_updates", Count),
        ],
    },
    CsvSpec {
        file: "objects.csv",
        columns: &[
            ("object", Text),
            ("seed", Count),
            ("policy", Text),
            ("trials", Count),
            ("success_rate", Rate),
            ("lift_success_rate", Rate),
        ],
    },
    CsvSpec {
        file: "fresh.csv",
        columns: &[
            ("object", Text),
            ("seed", Count),
            ("policy", Text),
            ("index", Count),
            ("dx_cm", Real),
            ("dy_cm", Real),
            ("success", Bool),
            ("lift", Bool),
            ("fault", Text),
        ],
    },
    CsvSpec {
        file: "grasps.csv",
        columns: &[
            ("object", Text),
            ("azimuth_deg", Real),
            ("elevation_deg", Real),
            ("roll_deg", Real),
            ("epsilon", NonNeg),
            ("robustness", RateOrNaN),
            ("robustness_failed", Text),
            ("validation_lift", Bool),
            ("close_turn_deg", NonNegOrNaN),
            ("lift_turn_deg", NonNegOrNaN),
            ("lift_shift_mm", NonNegOrNaN),
        ],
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
