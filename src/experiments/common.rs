//! # What every experiment shares
//!
//! The lowest room of `experiments/`: the error type, the run's options and progress, what an experiment's
//! code sees while it runs ([`Ctx`]), the trait of an experiment file's contents and the checks its values
//! go through, and the atomic file and CSV writes. It knows no experiment (see the [registry](super::registry)
//! for those).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::config::{require, ConfigError};
use crate::grasp::uncertainty::{check_alpha_deg, check_sigma_cm};
use crate::report::write_atomic;
use crate::session::LearnConfig;

/// Why an experiment could not be run or drawn.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// A name that is not an experiment.
    #[error("unknown experiment '{name}': expected `all` or any of {expected}")]
    UnknownName {
        /// The name given.
        name: String,
        /// The experiments' names, comma-separated.
        expected: String,
    },
    /// A setting of an experiment file that is refused.
    #[error("experiment file {}: {source}", path.display())]
    Setting {
        /// The file.
        path: PathBuf,
        /// The setting and what it must be.
        source: ConfigError,
    },
    /// An experiment file that cannot be read.
    #[error("experiment file {}: {source}", path.display())]
    ReadConfig {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// An experiment file that is malformed.
    #[error("experiment file {}: {message}", path.display())]
    Config {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An output folder holding files that an experiment does not write.
    #[error("output folder {} holds files that `pi2grasp reproduce` did not write ({files}); choose another --out or pass --force", dir.display())]
    Foreign {
        /// The folder.
        dir: PathBuf,
        /// The foreign entries.
        files: String,
    },
    /// A file could not be read or written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What happened.
        message: String,
    },
    /// A learning session failed.
    #[error("learning session {}: {source}", dir.display())]
    Session {
        /// Its folder.
        dir: PathBuf,
        /// What happened.
        source: Box<crate::session::SessionError>,
    },
    /// A learning session finished, but its folder lacks a file the experiment reads.
    #[error("learning session {}: the session finished but its files are incomplete", dir.display())]
    Incomplete {
        /// Its folder.
        dir: PathBuf,
    },
    /// A result file exists but does not hold what it should.
    #[error("{}: {message}", path.display())]
    BadResult {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A text's generated tables or values could not be rewritten.
    #[error("{}: {source}", path.display())]
    Marker {
        /// The text.
        path: PathBuf,
        /// Which marker, and what is wrong with it.
        source: MarkerError,
    },
    /// A session's scene could not be loaded.
    #[error("loading the scene: {0}")]
    Scene(#[source] crate::session::SetupError),
    /// A scene file could not be loaded.
    #[error("loading the scene: {0}")]
    SceneFile(#[source] crate::mujoco::Error),
    /// A session's initial policy could not be made.
    #[error("the initial policy: {0}")]
    InitialPolicy(#[source] crate::session::SetupError),
    /// An object of the experiment could not be loaded.
    #[error("object {object}: {source}")]
    Object {
        /// The object, as the experiment names it.
        object: String,
        /// Why.
        source: Box<crate::scene::objects::ObjectError>,
    },
    /// An object could not be planned.
    #[error("planning {object}: {source}")]
    Plan {
        /// The object.
        object: String,
        /// The planner's error.
        source: Box<crate::planner::PlanError>,
    },
    /// An object's plan could not be written.
    #[error("writing the plan of {object}: {source}")]
    WritePlan {
        /// The object.
        object: String,
        /// The planner's error.
        source: Box<crate::planner::PlanError>,
    },
    /// A file an experiment reads (a policy) could not be read; the error names it.
    #[error(transparent)]
    Read(std::io::Error),
    /// The simulation: a scene's state, a roll-out task, the kinematics, the arm's IK.
    #[error(transparent)]
    Mujoco(#[from] crate::mujoco::Error),
    /// A scene's state could not be made.
    #[error("scene state: {0}")]
    SceneState(#[source] crate::mujoco::Error),
    /// A distribution of the object's position could not be made.
    #[error(transparent)]
    Uncertainty(#[from] crate::grasp::uncertainty::UncertaintyError),
    /// An `[uncertainty]` table's distribution could not be built.
    #[error(transparent)]
    Distribution(#[from] ConfigError),
    /// The Gaussian matched to an `[uncertainty]` table could not be made.
    #[error(transparent)]
    Matched(#[from] crate::grasp::uncertainty::MatchedError),
    /// A run's record could not be written as TOML.
    #[error(transparent)]
    Record(#[from] toml::ser::Error),
    /// A DMP could not be changed as the experiment asks (the finger swap).
    #[error(transparent)]
    Dmp(#[from] crate::dmp::DmpError),
    /// Two dimensions of a DMP to swap that it does not have.
    #[error("dimensions {from}, {to}: the DMP has {n}")]
    SwapDimensions {
        /// The dimension swapped from.
        from: usize,
        /// The dimension swapped to.
        to: usize,
        /// The DMP's dimensions.
        n: usize,
    },
    /// Two dimensions of a DMP to swap whose forcing terms scale differently.
    #[error("dimensions {from} and {to} scale their forcing terms differently")]
    SwapScaling {
        /// The dimension swapped from.
        from: usize,
        /// The dimension swapped to.
        to: usize,
    },
    /// A session that the experiment does not declare.
    #[error("session {key} is not among the sessions this experiment declares")]
    UndeclaredSession {
        /// Its key.
        key: String,
    },
    /// An experiment's CSV file without a column list (`csv_specs`).
    #[error("{experiment}: no column list for {file}")]
    NoColumns {
        /// The experiment.
        experiment: String,
        /// The file.
        file: String,
    },
    /// A run without seeds.
    #[error("at least one seed is needed")]
    NoSeeds,
    /// An analysis of no sessions.
    #[error("no sessions")]
    NoSessions,
    /// An experiment that reads Fig. 3's protocol, run before it was loaded.
    #[error("fig3.toml's protocol was not loaded")]
    NoProtocol,
    /// A session's configuration could not be written or used as the experiment asks.
    #[error(transparent)]
    Settings(#[from] crate::session::ConfigFileError),
    /// A policy could not be built, moved or run.
    #[error(transparent)]
    Policy(#[from] crate::grasp::PolicyError),
    /// A figure could not be drawn or written (the message names its file).
    #[error(transparent)]
    Chart(#[from] crate::charts::ChartError),
    /// A CSV file a figure is drawn from does not hold what it should.
    #[error("{0}")]
    Input(crate::report::validate::CsvProblem),
    /// Stopped by Ctrl-C before the experiment finished.
    #[error("interrupted before the experiment finished (its summary.md is not written)")]
    Interrupted,
}

/// Why the generated parts of a text could not be rewritten: a marker that is malformed or repeated, or a
/// value that `analyse` does not know.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MarkerError {
    /// A table's key marked twice.
    #[error("analyse:{key} is marked twice")]
    MarkedTwice {
        /// The key.
        key: String,
    },
    /// A table's begin marker without its end marker.
    #[error("<!-- analyse:{key} begin --> has no <!-- analyse:{key} end -->")]
    Unclosed {
        /// The key.
        key: String,
    },
    /// `<!-- value:` without its `-->`.
    #[error("line {line}: an unclosed value marker")]
    UnclosedValue {
        /// The line, from 1.
        line: usize,
    },
    /// An inline value without its closing on the same line.
    #[error("line {line}: <!-- value:{name} --> has no <!-- /value --> on its line")]
    ValueNotClosed {
        /// The line, from 1.
        line: usize,
        /// The value's name.
        name: String,
    },
    /// An inline value of an experiment that ran, by a name that experiment does not give.
    #[error("line {line}: value:{name} is not a value analyse knows")]
    UnknownValue {
        /// The line, from 1.
        line: usize,
        /// The value's name.
        name: String,
    },
}

/// Short for the module's results.
pub type Result<T, E = ExperimentError> = std::result::Result<T, E>;

/// Receives an experiment's progress (in roll-outs).
pub trait Progress: Sync {
    /// The total amount of work, once known.
    fn set_total(&self, total: u64);
    /// Work done.
    fn advance(&self, n: u64);
    /// What is happening now.
    fn note(&self, message: &str);
}

/// A progress sink that ignores everything.
pub struct NoProgress;

impl Progress for NoProgress {
    fn set_total(&self, _: u64) {}
    fn advance(&self, _: u64) {}
    fn note(&self, _: &str) {}
}

/// Settings shared by every experiment of one `reproduce` run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The output root; each experiment writes `<out>/<name>/`.
    pub out: PathBuf,
    /// Where the experiment files are read from.
    pub experiments_dir: PathBuf,
    /// The smoke-test scale (each file's `[quick]` table).
    pub quick: bool,
    /// Master seeds; every session is run once per seed.
    pub seeds: Vec<u64>,
    /// Write into output folders that hold files of others.
    pub force: bool,
    /// Set by Ctrl-C: stop after the current update.
    pub stop: Arc<AtomicBool>,
}

/// What an experiment's code sees while it runs.
pub struct Ctx<'a> {
    /// The run's options.
    pub opts: &'a RunOptions,
    /// Progress sink.
    pub progress: &'a dyn Progress,
    /// The experiment's folder.
    pub dir: PathBuf,
    /// Learning sessions found complete (here or in a shared folder) and reused rather than run.
    pub reused_sessions: std::sync::atomic::AtomicUsize,
}

impl Ctx<'_> {
    /// Fails with [`ExperimentError::Interrupted`] once Ctrl-C was pressed.
    pub fn check_stop(&self) -> Result<()> {
        if self.opts.stop.load(Ordering::SeqCst) {
            Err(ExperimentError::Interrupted)
        } else {
            Ok(())
        }
    }
}

/// An experiment file's contents, checked. Its `[quick]` table is not a field: it holds keys of the file
/// itself, merged over the file before it is read for `--quick` (`files::load_config`).
pub trait ExperimentConfig: DeserializeOwned + Serialize {
    /// Checks every value, naming the key and its accepted range.
    fn check(&self) -> std::result::Result<(), ConfigError>;
}

/// The number of learning sessions' worth of settings every session-running experiment shares.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scale {
    /// PI² updates per session.
    pub updates: usize,
    /// Exploration roll-outs per update, K.
    pub rollouts: usize,
    /// Noise-free evaluation positions, E.
    pub eval_positions: usize,
}

impl Scale {
    /// `base` at this scale with `seed`.
    pub fn learn_config_from(&self, base: LearnConfig, seed: u64) -> LearnConfig {
        LearnConfig {
            updates: self.updates,
            rollouts: self.rollouts,
            eval_positions: self.eval_positions,
            seed,
            ..base
        }
    }
}

/// Checks an experiment's `[learn]` table of session settings, if it has one.
pub(crate) fn check_learn(learn: &Option<LearnConfig>) -> std::result::Result<(), ConfigError> {
    match learn {
        Some(l) => l.validate().map_err(|e| e.within("[learn]")),
        None => Ok(()),
    }
}

/// Checks the paper's Gaussian as an experiment file gives it (`alpha_deg`, `sigma_major_cm`,
/// `sigma_minor_cm`), naming the first bad key.
pub(crate) fn check_gaussian(
    alpha_deg: f64,
    sigma_major_cm: f64,
    sigma_minor_cm: f64,
) -> std::result::Result<(), ConfigError> {
    check_alpha_deg("alpha_deg", alpha_deg)?;
    check_sigmas_cm(&[
        ("sigma_major_cm", sigma_major_cm),
        ("sigma_minor_cm", sigma_minor_cm),
    ])
}

/// Checks standard deviations given in cm (finite, in [0, 50]), naming the key of the first bad one.
pub(crate) fn check_sigmas_cm(keys: &[(&str, f64)]) -> std::result::Result<(), ConfigError> {
    keys.iter().try_for_each(|(k, v)| check_sigma_cm(k, *v))
}

/// Checks a list of angles `alphas_deg` (1 to `max` finite angles in [-360, 360] degrees).
pub(crate) fn check_alphas_deg(alphas: &[f64], max: usize) -> std::result::Result<(), ConfigError> {
    if alphas.is_empty() || alphas.len() > max {
        return Err(ConfigError::range(
            "alphas_deg",
            format!("{} entries", alphas.len()),
            format!("1 to {max} angles"),
        ));
    }
    alphas
        .iter()
        .enumerate()
        .try_for_each(|(i, a)| check_alpha_deg(&format!("alphas_deg[{i}]"), *a))
}

/// Checks counts (`fresh_positions`, `min_seeds`, …) against `range`, naming the key of the first bad one.
pub(crate) fn check_counts(
    keys: &[(&str, usize)],
    range: std::ops::RangeInclusive<usize>,
) -> std::result::Result<(), ConfigError> {
    let expected = format!("an integer in {}..={}", range.start(), range.end());
    keys.iter()
        .try_for_each(|(k, n)| require(k, n, range.contains(n), &expected))
}

/// Checks a label that names folders and CSV rows (`optimizers.name`, `cases.name`): 1 to 32 ASCII
/// letters, digits, '-' or '_'.
pub(crate) fn check_label(key: &str, label: &str) -> std::result::Result<(), ConfigError> {
    let ok = !label.is_empty()
        && label.len() <= 32
        && label
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    require(
        key,
        format!("{label:?}"),
        ok,
        "1 to 32 letters, digits, '-' or '_'",
    )
}

/// Checks an experiment's `scale` table.
pub(crate) fn check_scale(scale: &Scale) -> std::result::Result<(), ConfigError> {
    scale.check().map_err(|e| e.under("scale"))
}

impl Scale {
    /// The session's own rule for these counts (`crate::session::check_scale`).
    fn check(&self) -> std::result::Result<(), ConfigError> {
        crate::session::check_scale(
            self.updates,
            self.rollouts,
            ("eval_positions", self.eval_positions),
        )
    }

    /// Roll-outs of one session at this scale (for progress).
    pub fn rollouts_per_session(&self) -> u64 {
        ((self.updates + 1) * self.eval_positions + self.updates * self.rollouts) as u64
    }
}

pub(crate) fn io(path: &Path, e: impl std::fmt::Display) -> ExperimentError {
    ExperimentError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

pub(crate) fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| io(dir, format!("cannot create: {e}")))
}

pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic(path, bytes).map_err(|e| io(path, format!("cannot write: {e}")))
}

/// Writes rows as CSV (header from the row type), atomically.
pub fn write_csv<T: Serialize>(path: &Path, rows: &[T]) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| io(path, e))?;
    }
    let bytes = w.into_inner().map_err(|e| io(path, e))?;
    write_file(path, &bytes)
}

/// Reads CSV rows.
pub fn read_csv<T: DeserializeOwned>(path: &Path) -> Result<Vec<T>> {
    let mut r = csv::Reader::from_path(path).map_err(|e| io(path, format!("cannot read: {e}")))?;
    r.deserialize()
        .collect::<std::result::Result<Vec<T>, _>>()
        .map_err(|e| ExperimentError::BadResult {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
}
