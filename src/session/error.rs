//! Why a session could not run, by kind: a setting refused, its folder locked or holding no session, the
//! folder's checkpoint refused, a file that could not be read or written, the scene or initial policy that
//! could not be set up, or the optimisation itself. The message of each is the one `learn` prints (it names
//! the file or setting).

use std::path::PathBuf;

use crate::config::ConfigError;
use crate::report::lock::LockError;

/// Why a session ([`super::runner::Session`], [`super::run::run_session`]) or its folder
/// ([`super::folder::SessionFolder`]) failed.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    /// A setting refused ([`super::config::LearnConfig::check`], an object file that no longer matches).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A session folder's recorded configuration is refused.
    #[error("{}: {source}", path.display())]
    ConfigFile {
        /// Its `config.resolved.toml`.
        path: PathBuf,
        /// What is wrong with it.
        source: ConfigError,
    },
    /// A configuration could not be read, written or used (`config.resolved.toml`, the object it names).
    #[error(transparent)]
    Settings(#[from] super::config::ConfigFileError),
    /// The folder is held by another run, or cannot be locked.
    #[error(transparent)]
    Locked(#[from] LockError),
    /// A folder to resume holds no session (no `config.resolved.toml`).
    #[error("{}: the folder holds no session (no config.resolved.toml)", .0.display())]
    NoSession(PathBuf),
    /// The learning curve could not be drawn or written.
    #[error(transparent)]
    Chart(#[from] crate::charts::ChartError),
    /// The worker threads could not be started.
    #[error("starting worker threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
    /// The folder's checkpoint is refused: of another configuration or policy, of another version,
    /// corrupted or inconsistent (`--force` starts over).
    #[error(transparent)]
    Checkpoint(#[from] super::checkpoint::CheckpointError),
    /// A folder to resume holds no checkpoint.
    #[error("{}: no checkpoint", .0.display())]
    NoCheckpoint(PathBuf),
    /// A file of the session could not be read or written.
    #[error(transparent)]
    File(#[from] FileError),
    /// A policy of the session could not be read, changed or written.
    #[error(transparent)]
    Policy(#[from] crate::grasp::PolicyError),
    /// The held-out selection between the initial and the final policy could not run.
    #[error(transparent)]
    Selection(#[from] SelectionError),
    /// The scene, the grasp, the initial policy or the optimiser could not be set up.
    #[error(transparent)]
    Setup(#[from] super::setup::SetupError),
    /// The optimisation failed: a roll-out's cost, or an update.
    #[error(transparent)]
    Run(#[from] crate::optim::OptimError),
}

/// Why a file or folder of a session could not be created, read, written or removed, or why an output
/// folder is refused; each names its path.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// A folder could not be created.
    #[error("cannot create {}: {source}", path.display())]
    Create {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file that the session needs could not be read (the reader's error names the file).
    #[error("{what}: {source}")]
    Text {
        /// What the file is.
        what: &'static str,
        /// Why (naming the file).
        source: std::io::Error,
    },
    /// A file or folder could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("writing {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Rows could not be written as CSV.
    #[error("writing {}: {source}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// Why.
        source: csv::Error,
    },
    /// A policy file does not hold a policy.
    #[error("{}: {source}", path.display())]
    Policy {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        source: crate::grasp::PolicyError,
    },
    /// A file of an old session could not be removed (`--force`).
    #[error("removing the old session's {} (--force): {source}", path.display())]
    Remove {
        /// The file or folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The output path is not a folder.
    #[error("output path {} exists and is not a folder", .0.display())]
    NotAFolder(PathBuf),
    /// The output folder holds files that are not a session's.
    #[error("output folder {} holds files that are not a pi2grasp session's ({}); choose another --out or pass --force", dir.display(), files.join(", "))]
    Foreign {
        /// The folder.
        dir: PathBuf,
        /// The foreign entries.
        files: Vec<String>,
    },
    /// The output folder already holds a session.
    #[error("output folder {} already holds a session; continue it with --resume {} or pass --force to start over", .0.display(), .0.display())]
    HoldsSession(PathBuf),
}

/// Why the held-out comparison of two policies (the selection, or `learn`'s fresh check) could not run.
#[derive(Debug, thiserror::Error)]
pub enum SelectionError {
    /// Its scene, distribution or task could not be set up.
    #[error(transparent)]
    Setup(#[from] super::setup::SetupError),
    /// Its files could not be written.
    #[error(transparent)]
    File(#[from] FileError),
    /// The chosen policy could not be written.
    #[error(transparent)]
    Policy(#[from] crate::grasp::PolicyError),
}

/// Where a session's error meets code whose errors are still text (the experiments' messages).
impl From<SessionError> for String {
    fn from(e: SessionError) -> String {
        e.to_string()
    }
}
