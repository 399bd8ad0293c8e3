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
/// `pi2grasp plot` accepts in it ([`crate::report::validate::Col`]), which [`inputs`] lists per file.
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
mod curves;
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
pub mod registry;
mod sessions;
pub mod table1;
pub mod uncertainty;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::config::{require, ConfigError};
use crate::grasp::uncertainty::{check_alpha_deg, check_sigma_cm};
use crate::session::LearnConfig;

/// The experiments' names, in the order `all` runs them (later ones reuse Fig. 3's sessions).
pub fn names() -> Vec<&'static str> {
    registry::names()
}

/// The shipped experiment files, `pi2grasp:experiments` (embedded in the binary like the models; see
/// [`crate::scene::shipped`]); `--experiments DIR` reads a folder on disk instead.
pub fn experiments_dir() -> PathBuf {
    crate::scene::shipped::experiments_dir()
}

/// Why an experiment could not be run or drawn.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// A name that is not an experiment.
    #[error("unknown experiment '{name}': expected `all` or any of {}", names().join(", "))]
    UnknownName {
        /// The name given.
        name: String,
    },
    /// A setting of an experiment file that is refused.
    #[error("experiment file {}: {source}", path.display())]
    Setting {
        /// The file.
        path: PathBuf,
        /// The setting and what it must be.
        source: ConfigError,
    },
    /// An experiment file that cannot be read or is malformed.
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
    #[error("learning session {}: {message}", dir.display())]
    Session {
        /// Its folder.
        dir: PathBuf,
        /// What happened.
        message: String,
    },
    /// A result file exists but does not hold what it should.
    #[error("{}: {message}", path.display())]
    BadResult {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// Something else an experiment needs failed (scene, policy, roll-out set-up).
    #[error("{0}")]
    Setup(String),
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

/// One experiment, validated and ready to run.
pub struct Prepared {
    /// Its name.
    pub name: &'static str,
    /// Its folder.
    pub dir: PathBuf,
    plan: Box<dyn registry::Loaded>,
}

/// Checks names, reads and checks every experiment file and every output folder, before anything runs.
pub fn prepare(names: &[String], opts: &RunOptions) -> Result<Vec<Prepared>> {
    let mut chosen: Vec<&'static str> = Vec::new();
    for n in names {
        if n == "all" {
            chosen.extend(registry::names());
        } else if let Some(e) = registry::find(n) {
            chosen.push(e.name());
        } else {
            return Err(ExperimentError::UnknownName { name: n.clone() });
        }
    }
    if opts.seeds.is_empty() {
        return Err(ExperimentError::Setup("at least one seed is needed".into()));
    }
    // The registry's order (later experiments reuse fig3's sessions), without repeats.
    let mut out = Vec::new();
    for e in REGISTRY.iter().filter(|e| chosen.contains(&e.name())) {
        let plan = e.load(opts)?;
        let dir = opts.out.join(e.name());
        check_ours(&dir, e.files(), opts.force)?;
        out.push(Prepared {
            name: e.name(),
            dir,
            plan,
        });
    }
    Ok(out)
}

impl Prepared {
    /// Runs the experiment: sessions, evaluations, CSVs, figures, and `summary.md` last.
    pub fn run(&self, opts: &RunOptions, progress: &dyn Progress) -> Result<()> {
        create_dir(&self.dir)?;
        // A summary from an earlier run must not vouch for files this run is about to replace.
        let summary = self.dir.join("summary.md");
        if summary.exists() {
            std::fs::remove_file(&summary).map_err(|e| io(&summary, e))?;
        }
        let start = std::time::Instant::now();
        let ctx = Ctx {
            opts,
            progress,
            dir: self.dir.clone(),
            reused_sessions: Default::default(),
        };
        // The run's own notes (e.g. whether its pictures could be drawn); its numbers come from its files.
        let notes = self.plan.run(&ctx)?;
        analyse::RunRecord {
            wall_time_s: start.elapsed().as_secs_f64(),
            reused_sessions: ctx.reused_sessions.load(Ordering::Relaxed),
            notes,
        }
        .write(&self.dir)?;
        plot(self.name, &self.dir)?;
        analyse::write_summary(self.name, &self.dir)
    }
}

fn entry(name: &str) -> Result<&'static (dyn registry::Entry + 'static)> {
    registry::find(name).ok_or_else(|| ExperimentError::UnknownName {
        name: name.to_string(),
    })
}

/// Redraws the figures of experiment `name` from the CSVs in its folder `dir`.
pub fn plot(name: &str, dir: &Path) -> Result<()> {
    entry(name)?.plot(dir)
}

/// The files experiment `name` writes in its folder (besides `config.resolved.toml`, `run.toml`,
/// `summary.md` and `sessions/`); none for a name that is not an experiment.
pub fn files_of(name: &str) -> &'static [&'static str] {
    registry::find(name).map(|e| e.files()).unwrap_or(&[])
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

/// An experiment file's contents: checked, and scaled down by `--quick`.
pub trait ExperimentConfig: DeserializeOwned + Serialize {
    /// Checks every value, naming the key and its accepted range.
    fn check(&self) -> std::result::Result<(), ConfigError>;
    /// The configuration with its `[quick]` values applied.
    fn quick(self) -> Self;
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

/// Checks an experiment's `scale` and `[quick]` tables.
pub(crate) fn check_scales(scale: &Scale, quick: &Scale) -> std::result::Result<(), ConfigError> {
    scale.check().map_err(|e| e.under("scale"))?;
    quick.check().map_err(|e| e.under("quick"))
}

impl Scale {
    fn check(&self) -> std::result::Result<(), ConfigError> {
        require(
            "updates",
            self.updates,
            (1..=10_000).contains(&self.updates),
            "1..=10000",
        )?;
        require(
            "rollouts",
            self.rollouts,
            (2..=10_000).contains(&self.rollouts),
            "2..=10000",
        )?;
        require(
            "eval_positions",
            self.eval_positions,
            (1..=100_000).contains(&self.eval_positions),
            "1..=100000",
        )
    }

    /// Roll-outs of one session at this scale (for progress).
    pub fn rollouts_per_session(&self) -> u64 {
        ((self.updates + 1) * self.eval_positions + self.updates * self.rollouts) as u64
    }
}

pub use files::check_ours;
pub(crate) use files::{create_dir, io, read_csv, write_csv, write_file};
pub use registry::{About, Experiment, OnFig3, Own, SessionList, REGISTRY};
pub(crate) use sessions::{ci, complete_session, evaluate, positions, session_scene, task_for};
pub use sessions::{obtain_session, SessionResult};
