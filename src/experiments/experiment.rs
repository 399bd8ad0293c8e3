//! # What an experiment is
//!
//! Each experiment of `pi2grasp reproduce` implements [`Experiment`]: its configuration type (the
//! experiment file `experiments/<name>.toml`), its [`About`] (name, files, CSV column lists, figures,
//! summary, claims), the learning sessions it needs, and how it runs. Most are an [`Own`] (it learns its
//! own sessions) or an [`OnFig3`] (it analyses the sessions of Fig. 3's [protocol](super::protocol)), made of
//! their module's functions. The [registry](super::registry) lists the shipped ones; a program can run one
//! of its own through [`super::run::prepare_entries`] without touching any file here.

use std::path::Path;

use super::common::{Ctx, ExperimentConfig, ExperimentError, Result, RunOptions};
use super::files::load_config;
use super::protocol;
use super::record::write_resolved;
use super::sessions::{SessionList, Sessions};
use crate::config::ConfigError;
use crate::report::validate::CsvSpec;

/// What the registry knows of an experiment without its configuration type: its name (the stem of its
/// experiment file and the name of its output folder), the files it writes in its folder (besides
/// `config.resolved.toml`, `run.toml`, `summary.md` and `sessions/`), the column lists of its CSVs (every
/// `.csv` among the files has one), and how its figures and summary lines are made from those files.
#[derive(Clone, Copy)]
pub struct About {
    /// Its name.
    pub name: &'static str,
    /// What of the paper it reproduces (`Fig. 3`, `Table I`, …), or `beyond`.
    pub paper: &'static str,
    /// What it measures, in a line (the experiments table of docs/layout.md).
    pub what: &'static str,
    /// The files it writes.
    pub files: &'static [&'static str],
    /// The columns of its CSV files.
    pub csv_specs: &'static [CsvSpec],
    /// Draws its figures from the CSVs in its folder.
    pub plot: fn(&Path) -> Result<()>,
    /// The lines of its `summary.md` from the files in its folder (without the run's notes and scale line).
    pub summary: fn(&Path) -> Result<Vec<String>>,
    /// Its rows of the README's summary table, if it makes claims.
    pub claims: Option<Claims>,
}

/// An experiment's rows of the README's summary table (results/README.md), one claim each, judged by
/// [`super::claims::verdict`]; the table lists them in the registry's order.
#[derive(Clone, Copy)]
pub struct Claims {
    /// The file of its folder that says it ran: without it, its row says "not run".
    pub ran: &'static str,
    /// The rows `[claim, paper, ours, test, verdict]` from the files in its folder.
    pub rows: fn(&Path) -> Result<Vec<[String; 5]>>,
}

/// One experiment of `pi2grasp reproduce`. Most are an [`Own`] (it learns its own sessions) or an
/// [`OnFig3`] (it analyses Fig. 3's), given as functions of their modules.
pub trait Experiment: Sync {
    /// The experiment file's contents.
    type Config: ExperimentConfig + Send + Sync + 'static;

    /// Its name, files, figures and summary.
    fn about(&self) -> &About;

    /// Whether it analyses the sessions of Fig. 3's protocol (it is then given `fig3.toml`'s configuration,
    /// checked against its own by [`Experiment::check_against`]). One that does not runs sessions of its
    /// own.
    fn reuses_fig3(&self) -> bool {
        false
    }

    /// Whether its own sessions start from the experiment folder's
    /// `protocol.toml` (`files::PROTOCOL_FILE`) (merged under its file's `[learn]`), or from the
    /// task's defaults, as `pi2grasp learn` does.
    fn takes_protocol(&self) -> bool {
        !self.reuses_fig3()
    }

    /// Checks its configuration against Fig. 3's (only called when [`Experiment::reuses_fig3`]).
    fn check_against(
        &self,
        _config: &Self::Config,
        _learning: &protocol::Config,
    ) -> std::result::Result<(), ConfigError> {
        Ok(())
    }

    /// The learning sessions a run with `seeds` into `dir` (its folder under the output root `out`)
    /// learns, for `--emit-jobs`.
    fn sessions(
        &self,
        config: &Self::Config,
        learning: Option<&protocol::Config>,
        dir: &Path,
        out: &Path,
        seeds: &[u64],
    ) -> SessionList;

    /// The objects it plans grasps for before its sessions learn (they read the grasp files), each with the
    /// planner's settings it plans with.
    fn planned_objects(
        &self,
        _config: &Self::Config,
    ) -> Vec<(String, crate::planner::search::PlannerConfig)> {
        Vec::new()
    }

    /// Runs it: sessions, evaluations, CSVs. Returns the run's notes for `run.toml`.
    fn run(
        &self,
        ctx: &Ctx,
        config: &Self::Config,
        learning: Option<&protocol::Config>,
    ) -> Result<Vec<String>>;
}

/// An experiment that learns its own sessions, given as its module's functions.
pub struct Own<C> {
    /// Its name, files, figures and summary.
    pub about: About,
    /// Its sessions `(key, configuration)` for a run with these seeds into this folder.
    pub sessions: fn(&C, &Path, &[u64]) -> Sessions,
    /// The objects it plans grasps for.
    pub planned_objects: fn(&C) -> Vec<(String, crate::planner::search::PlannerConfig)>,
    /// Runs it.
    pub run: fn(&Ctx, &C) -> Result<Vec<String>>,
    /// Whether its sessions start from the paper's protocol ([`Experiment::takes_protocol`]).
    pub protocol: bool,
}

/// For an [`Own`] that plans no object.
pub fn no_objects<C>(_: &C) -> Vec<(String, crate::planner::search::PlannerConfig)> {
    Vec::new()
}

impl<C: ExperimentConfig + Send + Sync + 'static> Experiment for Own<C> {
    type Config = C;

    fn about(&self) -> &About {
        &self.about
    }

    fn sessions(
        &self,
        c: &C,
        _: Option<&protocol::Config>,
        dir: &Path,
        _: &Path,
        seeds: &[u64],
    ) -> SessionList {
        SessionList {
            sessions: (self.sessions)(c, dir, seeds),
            shared: Vec::new(),
        }
    }

    fn planned_objects(&self, c: &C) -> Vec<(String, crate::planner::search::PlannerConfig)> {
        (self.planned_objects)(c)
    }

    fn takes_protocol(&self) -> bool {
        self.protocol
    }

    fn run(&self, ctx: &Ctx, c: &C, _: Option<&protocol::Config>) -> Result<Vec<String>> {
        (self.run)(ctx, c)
    }
}

/// An experiment that analyses the sessions of Fig. 3's protocol, given as its module's functions.
pub struct OnFig3<C> {
    /// Its name, files, figures and summary.
    pub about: About,
    /// The one α of the protocol it analyses (checked to be one of `fig3.toml`'s), or `None` for all.
    pub alpha: fn(&C) -> Option<f64>,
    /// Runs it on the protocol's sessions.
    pub run: fn(&Ctx, &C, &protocol::Config) -> Result<Vec<String>>,
}

/// For an [`OnFig3`] that analyses every α.
pub(crate) fn every_alpha<C>(_: &C) -> Option<f64> {
    None
}

impl<C: ExperimentConfig + Send + Sync + 'static> Experiment for OnFig3<C> {
    type Config = C;

    fn about(&self) -> &About {
        &self.about
    }

    fn reuses_fig3(&self) -> bool {
        true
    }

    fn check_against(
        &self,
        c: &C,
        learning: &protocol::Config,
    ) -> std::result::Result<(), ConfigError> {
        (self.alpha)(c).map_or(Ok(()), |a| learning.check_alpha(a))
    }

    fn sessions(
        &self,
        c: &C,
        learning: Option<&protocol::Config>,
        dir: &Path,
        out: &Path,
        seeds: &[u64],
    ) -> SessionList {
        learning
            .map(|l| protocol::protocol_sessions(l, (self.alpha)(c), dir, out, seeds))
            .unwrap_or_default()
    }

    fn run(&self, ctx: &Ctx, c: &C, learning: Option<&protocol::Config>) -> Result<Vec<String>> {
        (self.run)(ctx, c, protocol_of(learning)?)
    }
}

/// Fig. 3's configuration, which an experiment that [reuses its sessions](Experiment::reuses_fig3) is
/// always given.
pub(crate) fn protocol_of(learning: Option<&protocol::Config>) -> Result<&protocol::Config> {
    learning.ok_or(ExperimentError::NoProtocol)
}

/// An [`Experiment`] without its configuration type, as the registry holds it.
pub trait Entry: Sync {
    /// See [`About::name`].
    fn name(&self) -> &'static str;
    /// See [`About::files`].
    fn files(&self) -> &'static [&'static str];
    /// See [`About::csv_specs`].
    fn csv_specs(&self) -> &'static [CsvSpec];
    /// See [`About::claims`].
    fn claims(&self) -> Option<Claims>;
    /// See [`About::paper`] and [`About::what`].
    fn describe(&self) -> (&'static str, &'static str);
    /// Reads and checks its file (and Fig. 3's, if it reuses those sessions).
    fn load(&'static self, opts: &RunOptions) -> Result<Box<dyn Loaded>>;
    /// See [`About::plot`].
    fn plot(&self, dir: &Path) -> Result<()>;
    /// See [`About::summary`].
    fn summary(&self, dir: &Path) -> Result<Vec<String>>;
}

/// An experiment with its checked configuration, ready to run.
pub trait Loaded: Send + Sync {
    /// Writes `config.resolved.toml` and runs it.
    fn run(&self, ctx: &Ctx) -> Result<Vec<String>>;
    /// See [`Experiment::sessions`].
    fn sessions(&self, dir: &Path, out: &Path, seeds: &[u64]) -> SessionList;
    /// See [`Experiment::planned_objects`].
    fn planned_objects(&self) -> Vec<(String, crate::planner::search::PlannerConfig)>;
}

struct LoadedOf<E: Experiment + 'static> {
    experiment: &'static E,
    config: E::Config,
    learning: Option<protocol::Config>,
}

impl<E: Experiment + 'static> Loaded for LoadedOf<E> {
    fn run(&self, ctx: &Ctx) -> Result<Vec<String>> {
        let name = self.experiment.about().name;
        write_resolved(ctx, name, &self.config, self.learning.as_ref())?;
        self.experiment
            .run(ctx, &self.config, self.learning.as_ref())
    }

    fn sessions(&self, dir: &Path, out: &Path, seeds: &[u64]) -> SessionList {
        self.experiment
            .sessions(&self.config, self.learning.as_ref(), dir, out, seeds)
    }

    fn planned_objects(&self) -> Vec<(String, crate::planner::search::PlannerConfig)> {
        self.experiment.planned_objects(&self.config)
    }
}

impl<E: Experiment + 'static> Entry for E {
    fn name(&self) -> &'static str {
        self.about().name
    }

    fn files(&self) -> &'static [&'static str] {
        self.about().files
    }

    fn csv_specs(&self) -> &'static [CsvSpec] {
        self.about().csv_specs
    }

    fn claims(&self) -> Option<Claims> {
        self.about().claims
    }

    fn describe(&self) -> (&'static str, &'static str) {
        (self.about().paper, self.about().what)
    }

    fn load(&'static self, opts: &RunOptions) -> Result<Box<dyn Loaded>> {
        let name = self.about().name;
        let config: E::Config = load_config(opts, name, self.takes_protocol())?;
        let learning = if self.reuses_fig3() {
            let learning: protocol::Config = load_config(opts, "fig3", true)?;
            self.check_against(&config, &learning)
                .map_err(|source| ExperimentError::Setting {
                    path: opts.experiments_dir.join(format!("{name}.toml")),
                    source,
                })?;
            Some(learning)
        } else {
            None
        };
        Ok(Box::new(LoadedOf {
            experiment: self,
            config,
            learning,
        }))
    }

    fn plot(&self, dir: &Path) -> Result<()> {
        (self.about().plot)(dir)
    }

    fn summary(&self, dir: &Path) -> Result<Vec<String>> {
        (self.about().summary)(dir)
    }
}
