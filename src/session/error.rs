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
    #[error("{0}")]
    Checkpoint(String),
    /// A file of the session could not be read or written (the message names it).
    #[error("{0}")]
    File(String),
    /// The scene, the grasp, the initial policy or the optimiser could not be set up.
    #[error(transparent)]
    Setup(#[from] super::setup::SetupError),
    /// The optimisation failed: a roll-out's cost, or an update.
    #[error("{0}")]
    Run(String),
}

/// Where a session's error meets code whose errors are still text (the experiments' messages).
impl From<SessionError> for String {
    fn from(e: SessionError) -> String {
        e.to_string()
    }
}
