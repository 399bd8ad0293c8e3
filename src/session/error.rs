//! Why a session could not run, by kind: a setting refused, the folder's checkpoint refused, a file that
//! could not be read or written, the scene or initial policy that could not be set up, or the optimisation
//! itself. The message of each is the one `learn` prints (it names the file or setting).

use crate::config::ConfigError;

/// Why [`super::run_session`] failed.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    /// A setting refused ([`super::LearnConfig::check`], an object file that no longer matches).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The folder's checkpoint is refused: of another configuration or policy, of another version,
    /// corrupted or inconsistent (`--force` starts over).
    #[error("{0}")]
    Checkpoint(String),
    /// A file of the session could not be read or written (the message names it).
    #[error("{0}")]
    File(String),
    /// The scene, the grasp, the initial policy or the optimiser could not be set up.
    #[error("{0}")]
    Setup(String),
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
