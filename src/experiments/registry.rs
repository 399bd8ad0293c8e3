//! # The shipped experiments, in one registry
//!
//! [`REGISTRY`] lists every experiment of `pi2grasp reproduce` in the order `reproduce all` runs them;
//! `prepare`, `run`, `plot`, `--emit-jobs`, the input checks of `plot` and `analyse`, the README's
//! claims and the module table of the docs all go through it. Adding an experiment is its module, its TOML,
//! and one entry here (what an experiment is: [`super::experiment`]).

use std::path::Path;

use super::common::ExperimentError;
use super::experiment::{every_alpha, no_objects, Entry, OnFig3, Own};
use super::{fig3, fig4, fig5, fig6, fig7, finger_swap, objects, optimizers, table1, uncertainty};
use crate::report::validate::CsvSpec;

/// Every experiment, in the order `all` runs them (those that reuse Fig. 3's sessions after it).
pub static REGISTRY: &[&(dyn Entry + 'static)] = &[
    &fig3::Fig3::named("fig3", false),
    &fig3::Fig3::named("fig3_literal", true),
    &OnFig3::<fig4::Config> {
        about: fig4::ABOUT,
        alpha: every_alpha,
        run: fig4::run,
    },
    &OnFig3::<fig5::Config> {
        about: fig5::ABOUT,
        alpha: every_alpha,
        run: fig5::run,
    },
    &OnFig3::<finger_swap::Config> {
        about: finger_swap::ABOUT,
        alpha: |c| Some(c.alpha_deg),
        run: finger_swap::run,
    },
    &OnFig3::<fig6::Config> {
        about: fig6::ABOUT,
        alpha: |c| Some(c.alpha_deg),
        run: fig6::run,
    },
    &Own::<table1::Config> {
        about: table1::ABOUT,
        sessions: table1::sessions_of,
        planned_objects: no_objects,
        run: table1::run,
        protocol: true,
    },
    &Own::<fig7::Config> {
        about: fig7::ABOUT,
        sessions: fig7::sessions_of,
        planned_objects: fig7::planned_objects,
        run: fig7::run,
        protocol: true,
    },
    &Own::<optimizers::Config> {
        about: optimizers::ABOUT,
        sessions: optimizers::sessions_of,
        planned_objects: no_objects,
        run: optimizers::run,
        protocol: true,
    },
    &Own::<uncertainty::Config> {
        about: uncertainty::ABOUT,
        sessions: uncertainty::sessions_of,
        planned_objects: uncertainty::planned_objects,
        run: uncertainty::run,
        protocol: true,
    },
    &Own::<objects::Config> {
        about: objects::ABOUT,
        sessions: objects::sessions_of,
        planned_objects: objects::planned_objects,
        run: objects::run,
        // The benchmark asks what a user who brings an object gets from `pi2grasp learn`: the task's
        // defaults (measured under the protocol: results/README.md, "Beyond the paper: objects").
        protocol: false,
    },
];

/// The experiment called `name`.
pub fn find(name: &str) -> Option<&'static (dyn Entry + 'static)> {
    REGISTRY.iter().copied().find(|e| e.name() == name)
}

/// The experiments' names, in the registry's order.
pub fn names() -> Vec<&'static str> {
    REGISTRY.iter().map(|e| e.name()).collect()
}

/// The files experiment `name` writes in its folder (besides `config.resolved.toml`, `run.toml`,
/// `summary.md` and `sessions/`); none for a name that is not an experiment.
pub fn files_of(name: &str) -> &'static [&'static str] {
    find(name).map(|e| e.files()).unwrap_or(&[])
}

/// The CSV files of experiment `name`, with their columns; none for a name that is not an experiment.
pub fn csv_specs(name: &str) -> &'static [CsvSpec] {
    find(name).map(|e| e.csv_specs()).unwrap_or(&[])
}

/// The error for `name`, which is not an experiment.
pub(crate) fn unknown(name: &str) -> ExperimentError {
    ExperimentError::UnknownName {
        name: name.to_string(),
        expected: names().join(", "),
    }
}

/// The experiment folders under `root` (those of the [registry](REGISTRY) that hold a
/// `config.resolved.toml`).
pub fn experiment_folders(root: &Path) -> Vec<(&'static str, std::path::PathBuf)> {
    names()
        .into_iter()
        .map(|n| (n, root.join(n)))
        .filter(|(_, d)| d.join("config.resolved.toml").is_file())
        .collect()
}
