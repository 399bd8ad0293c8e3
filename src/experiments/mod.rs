//! # Reproducing the paper's figures and tables
//!
//! One module per figure or table of Stulp et al. 2011 (Sec. V), each driven by its `experiments/<name>.toml`
//! (unknown keys are errors) and writing one folder `<out>/<name>/`: the resolved configuration
//! (`config.resolved.toml`), CSV rows, PNG figures drawn from those rows, `run.toml` (its wall time), and
//! `summary.md` with the key numbers beside the paper's, written last (a folder without it is an unfinished
//! run) by [`analyse`] from those files alone. These modules only compose
//! the rest of the crate: learning sessions ([`crate::session`]), roll-outs ([`crate::grasp::GraspTask`]),
//! statistics and charts ([`crate::report`]).
//!
//! | experiment | paper | what |
//! |---|---|---|
//! | [`fig3`] | Fig. 3 | learning curves for α ∈ {0, 45, 90, 135}°, σ 5 × 0.5 cm |
//! | [`fig4`] | Fig. 4 | end-effector paths, yaw at T/2 and preshape displacement against α |
//! | [`fig5`] | Fig. 5 | finger span and flex joints over time; Welch t-test between the spread fingers |
//! | [`finger_swap`] | Sec. V-B | failures when both spread fingers follow one finger's trajectory |
//! | [`fig6`] | Fig. 6 | generalisation to new object positions by changing the DMP goal |
//! | [`table1`] | Table I | training and testing with circular σ ∈ {0.5, 1, 5} cm |
//! | [`fig7`] | Fig. 7 | planner grasps of the H- and T-shapes, learned at α = 45° |
//! | `fig3_literal` | Fig. 3 | Fig. 3's protocol with the paper's literal parameterisation (the [`fig3`] module, `fig3_literal.toml`'s `[learn]` preset) |
//! | [`optimizers`] | beyond | PI², PI^BB, PI²-CMA (diagonal, full) and CMA-ES on the same task, ≥ 10 seeds, paired tests |
//! | [`uncertainty`] | beyond | learning for a Gaussian mixture, position + yaw, a uniform rectangle vs for one Gaussian |
//! | [`objects`] | beyond | nine objects (the cylinder, H, T, five everyday shapes, a mesh), each from the planner's first grasp |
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
pub mod fig3;
pub mod fig4;
pub mod fig5;
pub mod fig6;
pub mod fig7;
mod files;
pub mod finger_swap;
pub mod inputs;
pub mod jobs;
pub mod objects;
pub mod optimizers;
pub mod panels;
pub mod plans;
pub mod protocol;
mod readme;
pub mod record;
pub mod registry;
pub mod run;
mod sessions;
pub mod table1;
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
