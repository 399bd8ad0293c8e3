//! # Reproducing the paper's figures and tables
//!
//! One module per figure or table of Stulp et al. 2011 (Sec. V) and per experiment beyond it, each driven by its `experiments/<name>.toml`
//! (unknown keys are errors) and writing one folder `<out>/<name>/`: the resolved configuration
//! (`config.resolved.toml`), CSV rows, PNG figures drawn from those rows, `run.toml` (its wall time), and
//! `summary.md` with the key numbers beside the paper's, written last (a folder without it is an unfinished
//! run) by [`analyse`] from those files alone. These modules only compose
//! the rest of the crate: learning sessions ([`crate::session`]), roll-outs ([`crate::grasp::GraspTask`]),
//! statistics and charts ([`crate::report`]).
//!
//! The experiments, what of the paper each reproduces and the files it writes are listed by
//! [`registry::REGISTRY`] (one entry each; [`experiment::About`]), and in the table that `pi2grasp analyse`
//! generates from it into docs/layout.md. A program adds one of its own without touching this crate: an
//! [`Own`] or [`OnFig3`] given to [`run::prepare_entries`] (`tests/new_experiment.rs` shows one).
//!
//! Fig. 4, Fig. 5, the finger swap and Fig. 6 analyse the policies of Fig. 3's sessions: they read them from
//! `<out>/fig3/sessions/` (or from another of these four's `sessions/`) when a session there was run with the
//! same configuration, and otherwise run it in their own `sessions/` folder. A session folder that is complete is reused; one with a checkpoint resumes.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644

/// Defines the row type of an experiment's CSV file and its columns in one place: the struct (one field
/// per column, in order, as serde writes them) and its `COLUMNS`, each field's name with the kind of value
/// `pi2grasp plot` accepts in it ([`crate::report::validate::Col`]), which each experiment lists per file ([`About::csv_specs`]).
/// A field is written `name: Type => Kind`.
macro_rules! csv_row {
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident {
            $( $(#[$field_meta:meta])* $field_vis:vis $field:ident : $ty:ty => $kind:ident ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        $vis struct $name {
            $( $(#[$field_meta])* $field_vis $field: $ty ),*
        }

        impl $name {
            /// The file's columns, in order, and what each may hold.
            pub(crate) const COLUMNS: &'static [(&'static str, crate::report::validate::Col)] =
                &[$((stringify!($field), crate::report::validate::Col::$kind)),*];
        }
    };
}

pub mod analyse;
mod claims;
pub mod common;
mod curves;
pub mod experiment;
pub(crate) mod fig3;
pub(crate) mod fig4;
pub(crate) mod fig5;
pub(crate) mod fig6;
pub mod fig7;
mod files;
pub(crate) mod finger_swap;
pub mod inputs;
pub mod jobs;
pub mod objects;
pub(crate) mod optimizers;
pub(crate) mod panels;
pub mod plans;
pub mod protocol;
mod readme;
pub mod record;
pub mod registry;
pub mod run;
mod sessions;
pub(crate) mod table1;
pub mod uncertainty;

use std::path::PathBuf;

pub use common::{
    read_csv, write_csv, Ctx, ExperimentConfig, ExperimentError, NoProgress, Progress, Result,
    RunOptions, Scale,
};
pub use experiment::{About, Claims, Entry, Experiment, OnFig3, Own};
pub use registry::{files_of, names, REGISTRY};
pub use run::{check_ours, plot, prepare, prepare_entries, Prepared};
pub use sessions::{obtain_session, SessionList, SessionResult, Sessions};

/// The shipped experiment files, `pi2grasp:experiments` (embedded in the binary like the models; see
/// [`crate::scene::shipped`]); `--experiments DIR` reads a folder on disk instead.
pub fn experiments_dir() -> PathBuf {
    crate::scene::shipped::experiments_dir()
}
