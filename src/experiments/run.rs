//! # Running experiments: checking them all first, then each into its folder
//!
//! `pi2grasp reproduce` goes through here: [`prepare`] reads and checks every chosen experiment file and
//! every output folder before anything runs, and [`Prepared::run`] runs one (sessions, CSVs, `run.toml`,
//! figures, and `summary.md` last, by [`analyse`]).

use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

use super::analyse;
use super::common::{create_dir, io, Ctx, ExperimentError, Progress, Result, RunOptions};
use super::experiment::{Entry, Loaded};
use super::plans;
use super::record::{RunRecord, RUN_FILE};
use super::registry;
use super::sessions::SessionList;
use crate::session::SESSION_FILES;

/// One experiment, validated and ready to run.
pub struct Prepared {
    /// Its name.
    pub name: &'static str,
    /// Its folder.
    pub dir: PathBuf,
    entry: &'static dyn Entry,
    plan: Box<dyn Loaded>,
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
            return Err(registry::unknown(n));
        }
    }
    // The registry's order (later experiments reuse fig3's sessions), without repeats.
    let entries: Vec<&'static dyn Entry> = registry::REGISTRY
        .iter()
        .copied()
        .filter(|e| chosen.contains(&e.name()))
        .collect();
    prepare_entries(&entries, opts)
}

/// As [`prepare`], for experiments given as values: the registry's, or a program's own (an
/// [`Experiment`](super::experiment::Experiment) defined outside this crate, its file
/// `<experiments_dir>/<name>.toml`), in the order given.
pub fn prepare_entries(entries: &[&'static dyn Entry], opts: &RunOptions) -> Result<Vec<Prepared>> {
    if opts.seeds.is_empty() {
        return Err(ExperimentError::NoSeeds);
    }
    let mut out = Vec::new();
    for &e in entries {
        let plan = e.load(opts)?;
        let dir = opts.out.join(e.name());
        check_ours(&dir, e.files(), opts.force)?;
        out.push(Prepared {
            name: e.name(),
            dir,
            entry: e,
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
        RunRecord {
            wall_time_s: start.elapsed().as_secs_f64(),
            reused_sessions: ctx.reused_sessions.load(Ordering::Relaxed),
            notes,
        }
        .write(&self.dir)?;
        self.entry.plot(&self.dir)?;
        analyse::write_summary_of(self.entry, &self.dir)
    }

    /// The learning sessions this experiment learns with `seeds` into the output root `out`, and the
    /// objects it plans first (for `--emit-jobs`).
    pub fn sessions(&self, out: &Path, seeds: &[u64]) -> SessionList {
        self.plan.sessions(&self.dir, out, seeds)
    }

    /// The objects it plans grasps for before its sessions learn, with the planner's settings.
    pub fn planned_objects(&self) -> Vec<(String, crate::planner::search::PlannerConfig)> {
        self.plan.planned_objects()
    }
}

/// Redraws the figures of experiment `name` from the CSVs in its folder `dir`.
pub fn plot(name: &str, dir: &Path) -> Result<()> {
    registry::find(name)
        .ok_or_else(|| registry::unknown(name))?
        .plot(dir)
}

fn is_temporary(name: &str) -> bool {
    name.starts_with('.') || crate::report::is_temporary(name)
}

/// Refuses `dir` if it holds anything but `files`, the common files and session folders (unless `force`).
pub fn check_ours(dir: &Path, files: &[&str], force: bool) -> Result<()> {
    if !dir.exists() {
        return Ok(());
    }
    if !dir.is_dir() {
        return Err(ExperimentError::Io {
            path: dir.to_path_buf(),
            message: "exists and is not a folder".into(),
        });
    }
    let list = |d: &Path| -> Result<Vec<(String, bool)>> {
        let entries = std::fs::read_dir(d).map_err(|e| io(d, e))?;
        Ok(entries
            .filter_map(|e| e.ok())
            .map(|e| {
                (
                    e.file_name().to_string_lossy().into_owned(),
                    e.path().is_dir(),
                )
            })
            .collect())
    };
    let mut foreign = Vec::new();
    for (name, is_dir) in list(dir)? {
        if is_temporary(&name) {
            continue;
        }
        let known = ["config.resolved.toml", "summary.md", RUN_FILE].contains(&name.as_str())
            || files.contains(&name.as_str());
        if known && !is_dir {
            continue;
        }
        if name == plans::PLANS_DIR && is_dir {
            for (o, o_dir) in list(&dir.join(&name))? {
                if !o_dir {
                    foreign.push(format!("{name}/{o}"));
                    continue;
                }
                for (f, f_dir) in list(&dir.join(&name).join(&o))? {
                    if f_dir || !(plans::plan_file(&f) || is_temporary(&f)) {
                        foreign.push(format!("{name}/{o}/{f}"));
                    }
                }
            }
            continue;
        }
        if name == "sessions" && is_dir {
            for (s, s_dir) in list(&dir.join("sessions"))? {
                if !s_dir {
                    foreign.push(format!("sessions/{s}"));
                    continue;
                }
                for (f, f_dir) in list(&dir.join("sessions").join(&s))? {
                    let session_entry = if f_dir {
                        f == crate::session::rollouts::ROLLOUTS_DIR
                    } else {
                        SESSION_FILES.contains(&f.as_str()) || is_temporary(&f)
                    };
                    if !session_entry {
                        foreign.push(format!("sessions/{s}/{f}"));
                    }
                }
            }
            continue;
        }
        foreign.push(name);
    }
    if !foreign.is_empty() && !force {
        foreign.sort();
        return Err(ExperimentError::Foreign {
            dir: dir.to_path_buf(),
            files: foreign.join(", "),
        });
    }
    Ok(())
}
