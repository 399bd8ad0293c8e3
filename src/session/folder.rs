//! # A session's folder
//!
//! What a session owns on disk before it runs: the folder's lock (held for the whole run, so a second writer
//! is refused at once), and the folder made ready for the kind of run asked for: a new session (a folder that
//! holds nothing but a session's files, emptied of an old session's files when forced), a resumed one (its
//! `config.resolved.toml` read and checked), or the run an experiment makes (resumed where the folder holds
//! an unfinished session of the same configuration with a checkpoint, else cleared of any old session's
//! files). `pi2grasp learn`, the experiments and `pi2grasp bench` all prepare their folders here.

use std::path::{Path, PathBuf};

use super::config::{LearnConfig, ValidLearnConfig};
use super::error::SessionError;
use super::output::{check_output_dir, remove_session_files};
use super::setup::SessionStart;
use crate::report::lock::OutputLock;

/// A session folder, locked and prepared for a run ([`super::runner::Session::run`]).
#[derive(Debug)]
pub struct SessionFolder {
    dir: PathBuf,
    resume: bool,
    removed: Vec<PathBuf>,
    lock: OutputLock,
}

impl SessionFolder {
    /// The folder of a new session: locked (before its contents are checked, so that two runs cannot both
    /// pass the checks), refused if it holds files that are not a session's ([`check_output_dir`]) or, unless
    /// `force`, an old session; with `force`, the old session's files are removed ([`Self::removed`]).
    pub fn create(dir: &Path, force: bool) -> Result<SessionFolder, SessionError> {
        let lock = OutputLock::acquire(dir, 0)?;
        check_output_dir(dir, force)?;
        let removed = if force {
            remove_session_files(dir)?
        } else {
            Vec::new()
        };
        Ok(SessionFolder {
            dir: dir.to_path_buf(),
            resume: false,
            removed,
            lock,
        })
    }

    /// The folder of a session to continue, locked, with the configuration it was run with (read from its
    /// `config.resolved.toml` and checked). A folder without one holds no session:
    /// [`SessionError::NoSession`].
    pub fn resume(dir: &Path) -> Result<(SessionFolder, ValidLearnConfig), SessionError> {
        let lock = OutputLock::acquire(dir, 0)?;
        let path = dir.join("config.resolved.toml");
        if !path.exists() {
            return Err(SessionError::NoSession(dir.to_path_buf()));
        }
        let config = LearnConfig::from_toml_file(&path)?
            .check()
            .map_err(|source| SessionError::ConfigFile {
                path: path.clone(),
                source,
            })?;
        let folder = SessionFolder {
            dir: dir.to_path_buf(),
            resume: true,
            removed: Vec::new(),
            lock,
        };
        Ok((folder, config))
    }

    /// The folder an experiment runs a session of `config` in: locked; resumed where it holds an unfinished
    /// session of the same configuration with a checkpoint, else cleared of any session's files (a session of
    /// another configuration, or an unfinished one without a checkpoint) before the new run writes its own.
    pub fn continue_or_restart(
        dir: &Path,
        config: &LearnConfig,
    ) -> Result<SessionFolder, SessionError> {
        let lock = OutputLock::acquire(dir, 0)?;
        let resume = LearnConfig::from_toml_file(&dir.join("config.resolved.toml"))
            .map(|c| &c == config)
            .unwrap_or(false)
            && dir.join("checkpoint.json").exists();
        let removed = if !resume && dir.exists() {
            remove_session_files(dir)?
        } else {
            Vec::new()
        };
        Ok(SessionFolder {
            dir: dir.to_path_buf(),
            resume,
            removed,
            lock,
        })
    }

    /// Whether a run in this folder starts its session anew (a new session, or a resumed one that was
    /// stopped before its first checkpoint), and so needs its start ([`Self::start`]).
    pub fn starts_anew(&self) -> bool {
        !self.resume || !self.dir.join("checkpoint.json").exists()
    }

    /// The start of a session of `config` in this folder (one that [`Self::starts_anew`]), made by the
    /// caller that asks for it, on the caller's threads (planning the grasp of an object without a grasp
    /// file takes minutes), and then given to [`Session::starting_from`]: the scene compiled first (a scene
    /// that does not compile leaves the folder as it was), then the configuration recorded in
    /// `config.resolved.toml`, so that a run killed while its grasp is planned resumes by starting again
    /// from it, then the grasp and the initial policy ([`SessionStart::of`]).
    ///
    /// [`Session::starting_from`]: super::Session::starting_from
    pub fn start(&self, config: &ValidLearnConfig) -> Result<SessionStart, SessionError> {
        super::run::start_in(&self.dir, &config.with_object_recorded()?)
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Whether the run continues the session in the folder (from its last checkpoint).
    pub fn resumes(&self) -> bool {
        self.resume
    }

    /// The old session's files removed while preparing the folder.
    pub fn removed(&self) -> &[PathBuf] {
        &self.removed
    }

    /// Temporary files of interrupted runs that taking the lock removed.
    pub fn swept(&self) -> &[PathBuf] {
        self.lock.swept()
    }
}
