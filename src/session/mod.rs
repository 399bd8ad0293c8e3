//! A learning session on disk (the paper's protocol, Sec. IV–V): configuration, initial policy, one PI²
//! update after another with a noise-free evaluation on E fixed positions, the learning curve, a checkpoint
//! after every update (or every N-th: [`CheckpointEvery`]), and the final policy. A session folder holds:
//!
//! | file | what |
//! |---|---|
//! | `config.resolved.toml` | every setting, defaults filled in |
//! | `policy_initial.json`, `policy_final.json` | the DMP before and after learning (loadable by `eval`) |
//! | `learning_curve.csv` | one row per update: a pure function of the configuration and seed |
//! | `learning_curve.png` | the same, drawn |
//! | `evaluation.csv` | every evaluation roll-out of every update: which of the E positions succeed |
//! | `checkpoint.json` | the whole optimiser state and the curve up to its update; `--resume` continues from it |
//! | `rollouts/update_<u>.csv` | every exploration roll-out of update u: θ, outcome, cost, weight ([`rollouts`]; `pi2grasp rescore` replays them) |
//!
//! Every file is written atomically; the checkpoint carries a format tag and a checksum of its payload, so a
//! truncated or edited one is refused rather than half-loaded. It is bound to its session: it holds the
//! digest of the resolved configuration (FNV-1a 64 of its TOML text, so every setting, including ones added
//! later, is covered; all but `updates`, which may be raised to extend a session) and of
//! `policy_initial.json`, and `--resume` refuses it, naming both sides, when the folder's files disagree. On loading it is also checked for internal consistency
//! (update numbers, roll-out counts, rows per update, parameter dimension), since a hand-edited checkpoint
//! can carry a recomputed checksum. Non-finite numbers (the NaN error of a faulted roll-out) are written as
//! the JSON strings `"NaN"`, `"inf"`, `"-inf"` ([`crate::report::json`]) and read back exactly; the CSV files
//! write them as `NaN`, `inf`, `-inf`. Input files are read with a size limit
//! ([`crate::report::TEXT_LIMIT`]).
//!
//! ```text
//! config.rs      LearnConfig (every setting, its checks, its digest), ValidLearnConfig, Preshape
//! setup.rs       the scene, the grasp, the initial policy and optimiser a session starts from
//! rows.rs        CurveRow, EvaluationRow (learning_curve.csv, evaluation.csv), SessionRows (the rows so far)
//! recorder.rs    SessionRecorder, the observer that writes the folder after every update
//! checkpoint.rs  checkpoint.json: format, checksum, binding to the folder, consistency checks;
//!                SessionCheckpoint, the Checkpointer the runner saves through
//! output.rs      SESSION_FILES, which folders may be written, --force's removal
//! selection.rs   policy_selected.json: the better end of the session on held-out draws
//! rollouts.rs    rollouts/update_<u>.csv;  rescore.rs: replaying them under another criterion
//! error.rs       SessionError: why a session could not run, by kind
//! fresh.rs       the initial and final policy on fresh positions (learn's backwards check)
//! folder.rs      SessionFolder: the folder's lock and its preparation (new, forced, resumed, an experiment's)
//! runner.rs      Session: a checked configuration with its threads and stop flag, run in a SessionFolder
//! run.rs         run_session (the loop), draw_curve, SessionSummary
//! mod.rs         the module's face: what it offers, re-exported
//! ```

mod checkpoint;
mod config;
mod error;
mod folder;
mod fresh;
mod output;
mod recorder;
pub mod rescore;
pub mod rollouts;
mod rows;
mod run;
mod runner;
pub mod selection;
mod setup;

pub use checkpoint::CHECKPOINT_FORMAT;
pub(crate) use config::check_scale;
pub use config::{ConfigFileError, LearnConfig, LearnConfigFile, Preshape, ValidLearnConfig};
pub use error::SessionError;
pub use folder::SessionFolder;
pub use fresh::{fresh_check, FreshCheck, FRESH_STREAM};
pub use output::{check_output_dir, is_session_entry, remove_session_files, SESSION_FILES};
pub use rows::{CurveRow, EvaluationRow};
pub use runner::Session;
pub use setup::{
    grasp_from_file, initial_optimizer, initial_policy, load_scene, policy_structure,
    session_planner, SessionStart, SetupError,
};

pub use crate::optim::CheckpointEvery;
pub use run::{draw_curve, run_session, SessionSummary};
