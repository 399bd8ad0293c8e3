//! # The experiments of `reproduce`, in one registry
//!
//! Each experiment implements [`Experiment`]: its configuration type (the experiment file
//! `experiments/<name>.toml`), its [`About`] (name, files, CSV column lists, figures, summary), the learning
//! sessions it needs, and how it runs. Most are an [`Own`] or an [`OnFig3`] made of their module's functions. [`REGISTRY`] lists them in the
//! order `reproduce all` runs them; `prepare`, `run`, `plot`, `--emit-jobs`, the input checks of `plot`
//! and `analyse` all go through it. Adding an experiment is its module, its TOML, and one entry here.

use std::path::{Path, PathBuf};

use super::files::{load_config, write_resolved};
use super::{
    fig3, fig4, fig5, fig6, fig7, finger_swap, objects, optimizers, table1, uncertainty, Ctx,
    ExperimentConfig, ExperimentError, Result, RunOptions,
};
use crate::report::validate::CsvSpec;
use crate::session::LearnConfig;

/// The learning sessions an experiment needs: `(key, configuration)`, each run in
/// `<out>/<name>/sessions/<key>/` unless found complete in one of the `shared` session folders.
#[derive(Default)]
pub struct SessionList {
    /// The sessions, in the order the experiment learns them.
    pub sessions: Sessions,
    /// Session folders of other experiments where a complete session with the same key and configuration
    /// is reused (Fig. 3's family shares its sessions).
    pub shared: Vec<PathBuf>,
}

/// A list of learning sessions: `(key, configuration)`.
pub type Sessions = Vec<(String, LearnConfig)>;

/// What the registry knows of an experiment without its configuration type: its name (the stem of its
/// experiment file and the name of its output folder), the files it writes in its folder (besides
/// `config.resolved.toml`, `run.toml`, `summary.md` and `sessions/`), the column lists of its CSVs (every
/// `.csv` among the files has one), and how its figures and summary lines are made from those files.
#[derive(Clone, Copy)]
pub struct About {
    /// Its name.
    pub name: &'static str,
    /// The files it writes.
    pub files: &'static [&'static str],
    /// The columns of its CSV files.
    pub csv_specs: &'static [CsvSpec],
    /// Draws its figures from the CSVs in its folder.
    pub plot: fn(&Path) -> Result<()>,
    /// The lines of its `summary.md` from the files in its folder (without the run's notes and scale line).
    pub summary: fn(&Path) -> Result<Vec<String>>,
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
        _learning: &fig3::Config,
    ) -> std::result::Result<(), String> {
        Ok(())
    }

    /// The learning sessions a run with `seeds` into `dir` (its folder under the output root `out`)
    /// learns, for `--emit-jobs`.
    fn sessions(
        &self,
        config: &Self::Config,
        learning: Option<&fig3::Config>,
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
        learning: Option<&fig3::Config>,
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
        _: Option<&fig3::Config>,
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

    fn run(&self, ctx: &Ctx, c: &C, _: Option<&fig3::Config>) -> Result<Vec<String>> {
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
    pub run: fn(&Ctx, &C, &fig3::Config) -> Result<Vec<String>>,
}

/// For an [`OnFig3`] that analyses every α.
pub fn every_alpha<C>(_: &C) -> Option<f64> {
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

    fn check_against(&self, c: &C, learning: &fig3::Config) -> std::result::Result<(), String> {
        (self.alpha)(c).map_or(Ok(()), |a| learning.check_alpha(a))
    }

    fn sessions(
        &self,
        c: &C,
        learning: Option<&fig3::Config>,
        dir: &Path,
        out: &Path,
        seeds: &[u64],
    ) -> SessionList {
        learning
            .map(|l| fig3::protocol_sessions(l, (self.alpha)(c), dir, out, seeds))
            .unwrap_or_default()
    }

    fn run(&self, ctx: &Ctx, c: &C, learning: Option<&fig3::Config>) -> Result<Vec<String>> {
        (self.run)(ctx, c, protocol_of(learning)?)
    }
}

/// Fig. 3's configuration, which an experiment that [reuses its sessions](Experiment::reuses_fig3) is
/// always given.
pub(crate) fn protocol_of(learning: Option<&fig3::Config>) -> Result<&fig3::Config> {
    learning.ok_or_else(|| ExperimentError::Setup("fig3.toml's protocol was not loaded".into()))
}

/// An [`Experiment`] without its configuration type, as the registry holds it.
pub trait Entry: Sync {
    /// See [`About::name`].
    fn name(&self) -> &'static str;
    /// See [`About::files`].
    fn files(&self) -> &'static [&'static str];
    /// See [`About::csv_specs`].
    fn csv_specs(&self) -> &'static [CsvSpec];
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
    learning: Option<fig3::Config>,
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

    fn load(&'static self, opts: &RunOptions) -> Result<Box<dyn Loaded>> {
        let name = self.about().name;
        let config: E::Config = load_config(opts, name, self.takes_protocol())?;
        let learning = if self.reuses_fig3() {
            let learning: fig3::Config = load_config(opts, "fig3", true)?;
            self.check_against(&config, &learning)
                .map_err(|message| ExperimentError::Config {
                    path: opts.experiments_dir.join(format!("{name}.toml")),
                    message,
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

/// Every experiment, in the order `all` runs them (those that reuse Fig. 3's sessions after it).
pub static REGISTRY: &[&(dyn Entry + 'static)] = &[
    &fig3::Fig3::named("fig3"),
    &OnFig3::<fig4::Config> {
        about: fig4::ABOUT,
        alpha: every_alpha,
        run: fig4::run,
    },
    &OnFig3::<fig5::Config> {
        about: fig5::ABOUT,
        alpha: every_alpha,
        run: fig5::run,
    },
    &OnFig3::<finger_swap::Config> {
        about: finger_swap::ABOUT,
        alpha: |c| Some(c.alpha_deg),
        run: finger_swap::run,
    },
    &OnFig3::<fig6::Config> {
        about: fig6::ABOUT,
        alpha: |c| Some(c.alpha_deg),
        run: fig6::run,
    },
    &Own::<table1::Config> {
        about: table1::ABOUT,
        sessions: table1::sessions_of,
        planned_objects: no_objects,
        run: table1::run,
        protocol: true,
    },
    &fig3::Fig3::named("fig3_literal"),
    &Own::<fig7::Config> {
        about: fig7::ABOUT,
        sessions: fig7::sessions_of,
        planned_objects: fig7::planned_objects,
        run: fig7::run,
        protocol: true,
    },
    &Own::<optimizers::Config> {
        about: optimizers::ABOUT,
        sessions: optimizers::sessions_of,
        planned_objects: no_objects,
        run: optimizers::run,
        protocol: true,
    },
    &Own::<uncertainty::Config> {
        about: uncertainty::ABOUT,
        sessions: uncertainty::sessions_of,
        planned_objects: uncertainty::planned_objects,
        run: uncertainty::run,
        protocol: true,
    },
    &Own::<objects::Config> {
        about: objects::ABOUT,
        sessions: objects::sessions_of,
        planned_objects: objects::planned_objects,
        run: objects::run,
        // The benchmark asks what a user who brings an object gets from `pi2grasp learn`: the task's
        // defaults (measured under the protocol: results/README.md, "Beyond the paper: objects").
        protocol: false,
    },
];

/// The experiment called `name`.
pub fn find(name: &str) -> Option<&'static (dyn Entry + 'static)> {
    REGISTRY.iter().copied().find(|e| e.name() == name)
}

/// The experiments' names, in the registry's order.
pub fn names() -> Vec<&'static str> {
    REGISTRY.iter().map(|e| e.name()).collect()
}
