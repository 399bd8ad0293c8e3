//! # A session you can hold
//!
//! [`Session`]: a learning session as a value. Its configuration is checked once, when it is made; it owns
//! its worker threads (a count, or the threads of whoever runs it) and its stop flag; and it runs in a
//! [`SessionFolder`] that holds the folder's lock and says whether the run continues an earlier one. The
//! shape is argmin's executor (a problem and a solver configured, then `run`) over dm_control's split of
//! physics, task and environment (Tassa et al. 2018): the task is the grasp under uncertainty
//! ([`crate::grasp::task::GraspTask`]), the session the environment that runs it and keeps its files.
//!
//! ```no_run
//! use pi2grasp::prelude::*;
//!
//! let session = Session::new(LearnConfig { updates: 2, ..LearnConfig::default() })?.threads(2)?;
//! let folder = SessionFolder::create(std::path::Path::new("/tmp/session"), true)?;
//! let summary = session.run(&folder, |row| println!("update {}: {:.2}", row.update, row.success_rate))?;
//! # Ok::<(), SessionError>(())
//! ```
//!
//! ## References
//! - Y. Tassa et al. *DeepMind Control Suite.* arXiv:1801.00690, 2018.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use super::config::{LearnConfig, ValidLearnConfig};
use super::error::SessionError;
use super::folder::SessionFolder;
use super::rows::CurveRow;
use super::run::{run_session, SessionSummary};
use super::setup::{SessionStart, SetupError};
use crate::optim::CheckpointEvery;

/// A learning session: its checked configuration, its threads, how often it saves a checkpoint and the flag
/// that stops it after the current update.
#[derive(Debug, Clone)]
pub struct Session {
    config: ValidLearnConfig,
    pool: Option<Arc<rayon::ThreadPool>>,
    every: CheckpointEvery,
    stop: Arc<AtomicBool>,
    start: Option<SessionStart>,
}

impl Session {
    /// A session of `config`, checked here ([`LearnConfig::check`]); it runs on the threads of its caller
    /// (rayon's global pool unless the caller installed another) and saves a checkpoint after every update.
    pub fn new(config: LearnConfig) -> Result<Session, SessionError> {
        Ok(Session::of(config.check()?))
    }

    /// A session of a configuration already checked.
    pub fn of(config: ValidLearnConfig) -> Session {
        Session {
            config,
            pool: None,
            every: CheckpointEvery::UPDATE,
            stop: Arc::new(AtomicBool::new(false)),
            start: None,
        }
    }

    /// Runs the roll-outs on a pool of `n` threads of its own (`n` ≥ 1), started here and kept for every
    /// run and [`Self::install`] of the session. Results do not depend on it.
    pub fn threads(mut self, n: usize) -> Result<Session, SessionError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()?;
        self.pool = Some(Arc::new(pool));
        Ok(self)
    }

    /// How often `checkpoint.json` is saved (and in any case when the run stops).
    pub fn checkpoint_every(mut self, every: CheckpointEvery) -> Session {
        self.every = every;
        self
    }

    /// The flag that stops the run after the current update (set it from a signal handler).
    pub fn stop_flag(mut self, stop: Arc<AtomicBool>) -> Session {
        self.stop = stop;
        self
    }

    /// A new session run starts from `start` (its scene and initial policy, made by the caller with
    /// [`SessionStart::of`], e.g. once for many runs, or after planning) instead of making it itself;
    /// refused when `start` is not one of this configuration ([`SessionStart::check_for`]).
    pub fn starting_from(mut self, start: SessionStart) -> Result<Session, SetupError> {
        start.check_for(&self.config)?;
        self.start = Some(start);
        Ok(self)
    }

    /// The session with its start made in `folder` ([`SessionFolder::start`]: the scene, then
    /// `config.resolved.toml`, then the grasp, planned on the session's threads for an object without one)
    /// where the folder starts its session anew ([`SessionFolder::starts_anew`]); unchanged where it
    /// resumes from a checkpoint.
    pub fn started_in(self, folder: &SessionFolder) -> Result<Session, SessionError> {
        if !folder.starts_anew() {
            return Ok(self);
        }
        let start = self.install(|| folder.start(&self.config))?;
        Ok(self.starting_from(start)?)
    }

    /// The checked configuration.
    pub fn config(&self) -> &ValidLearnConfig {
        &self.config
    }

    /// Runs `f` on the session's threads: its own pool, or the caller's.
    pub fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        match &self.pool {
            Some(pool) => pool.install(f),
            None => f(),
        }
    }

    /// Runs the session in `folder` (or continues it, where the folder says so), calling `progress` after
    /// every update; see [`run_session`] for the files it writes.
    pub fn run(
        &self,
        folder: &SessionFolder,
        progress: impl FnMut(&CurveRow) + Send,
    ) -> Result<SessionSummary, SessionError> {
        self.install(|| {
            run_session(
                &self.config,
                folder.dir(),
                folder.resumes(),
                self.stop.clone(),
                self.every,
                self.start.clone(),
                progress,
            )
        })
    }
}
