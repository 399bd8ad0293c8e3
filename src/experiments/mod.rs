//! # Reproducing the paper's figures and tables
//!
//! One module per figure or table of Stulp et al. 2011 (Sec. V), each driven by its `experiments/<name>.toml`
//! (unknown keys are errors) and writing one folder `<out>/<name>/`: the resolved configuration
//! (`config.resolved.toml`), CSV rows, PNG figures drawn from those rows, and `summary.md` with the key numbers
//! beside the paper's, written last (a folder without it is an unfinished run). These modules only compose
//! the rest of the crate: learning sessions ([`crate::grasp::session`]), roll-outs ([`crate::grasp::GraspTask`]),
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
//!
//! Fig. 4, Fig. 5, the finger swap and Fig. 6 analyse the policies of Fig. 3's sessions: they read them from
//! `<out>/fig3/sessions/` (or from another of these four's `sessions/`) when a session there was run with the
//! same configuration, and otherwise run it in their own `sessions/` folder. A session folder that is complete is reused; one with a checkpoint resumes.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644

pub mod fig3;
pub mod fig4;
pub mod fig5;
pub mod fig6;
pub mod fig7;
pub mod finger_swap;
pub mod inputs;
pub mod jobs;
pub mod panels;
pub mod table1;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::grasp::session::{run_session, CurveRow, LearnConfig, SESSION_FILES};
use crate::grasp::GraspPolicy;
use crate::optim::StopReason;
use crate::report::write_atomic;

/// The experiments, in the order `all` runs them (later ones reuse Fig. 3's sessions).
pub const NAMES: [&str; 8] = [
    "fig3",
    "fig4",
    "fig5",
    "finger_swap",
    "fig6",
    "table1",
    "fig3_literal",
    "fig7",
];

/// The shipped experiment files, `pi2grasp:experiments` (embedded in the binary like the models; see
/// [`crate::scene::shipped`]); `--experiments DIR` reads a folder on disk instead.
pub fn experiments_dir() -> PathBuf {
    crate::scene::shipped::experiments_dir()
}

/// Why an experiment could not be run or drawn.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// A name that is not an experiment.
    #[error("unknown experiment '{name}': expected `all` or any of {}", NAMES.join(", "))]
    UnknownName {
        /// The name given.
        name: String,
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
    plan: Plan,
}

enum Plan {
    Fig3(fig3::Config),
    Fig4(fig4::Config, fig3::Config),
    Fig5(fig5::Config, fig3::Config),
    FingerSwap(finger_swap::Config, fig3::Config),
    Fig6(fig6::Config, fig3::Config),
    Table1(table1::Config),
    Fig7(fig7::Config),
}

/// Checks names, reads and checks every experiment file and every output folder, before anything runs.
pub fn prepare(names: &[String], opts: &RunOptions) -> Result<Vec<Prepared>> {
    let mut chosen: Vec<&'static str> = Vec::new();
    for n in names {
        if n == "all" {
            chosen.extend(NAMES);
        } else if let Some(k) = NAMES.iter().find(|k| **k == n.as_str()) {
            chosen.push(k);
        } else {
            return Err(ExperimentError::UnknownName { name: n.clone() });
        }
    }
    // Keep the canonical order (later experiments reuse fig3's sessions) and drop repeats.
    let chosen: Vec<&'static str> = NAMES.into_iter().filter(|n| chosen.contains(n)).collect();
    if opts.seeds.is_empty() {
        return Err(ExperimentError::Setup("at least one seed is needed".into()));
    }
    let dir = |n: &str| opts.out.join(n);
    let learning = || -> Result<fig3::Config> { load_config(opts, "fig3") };
    let mut out = Vec::new();
    for name in chosen {
        let plan = match name {
            "fig3" | "fig3_literal" => Plan::Fig3(load_config(opts, name)?),
            "fig4" => Plan::Fig4(load_config(opts, name)?, learning()?),
            "fig5" => Plan::Fig5(load_config(opts, name)?, learning()?),
            "finger_swap" => Plan::FingerSwap(load_config(opts, name)?, learning()?),
            "fig6" => Plan::Fig6(load_config(opts, name)?, learning()?),
            "fig7" => Plan::Fig7(load_config(opts, name)?),
            _ => Plan::Table1(load_config(opts, name)?),
        };
        let against_protocol = match &plan {
            Plan::FingerSwap(c, l) => c.check_against(l),
            Plan::Fig6(c, l) => c.check_against(l),
            _ => Ok(()),
        };
        against_protocol.map_err(|message| ExperimentError::Config {
            path: opts.experiments_dir.join(format!("{name}.toml")),
            message,
        })?;
        check_ours(&dir(name), files_of(name), opts.force)?;
        out.push(Prepared {
            name,
            dir: dir(name),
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
        let mut lines = match &self.plan {
            Plan::Fig3(c) => {
                write_resolved(&ctx, self.name, c, None)?;
                fig3::run(&ctx, c)?
            }
            Plan::Fig4(c, l) => {
                write_resolved(&ctx, "fig4", c, Some(l))?;
                fig4::run(&ctx, c, l)?
            }
            Plan::Fig5(c, l) => {
                write_resolved(&ctx, "fig5", c, Some(l))?;
                fig5::run(&ctx, c, l)?
            }
            Plan::FingerSwap(c, l) => {
                write_resolved(&ctx, "finger_swap", c, Some(l))?;
                finger_swap::run(&ctx, c, l)?
            }
            Plan::Fig6(c, l) => {
                write_resolved(&ctx, "fig6", c, Some(l))?;
                fig6::run(&ctx, c, l)?
            }
            Plan::Table1(c) => {
                write_resolved(&ctx, "table1", c, None)?;
                table1::run(&ctx, c)?
            }
            Plan::Fig7(c) => {
                write_resolved(&ctx, "fig7", c, None)?;
                fig7::run(&ctx, c)?
            }
        };
        plot(self.name, &self.dir)?;
        lines.push(String::new());
        lines.push(format!(
            "Scale: {}; seeds {:?}; wall time of this run {:.1} s{}.",
            if opts.quick {
                "`--quick` (smoke test, not the paper's scale)"
            } else {
                "the paper's"
            },
            opts.seeds,
            start.elapsed().as_secs_f64(),
            match ctx.reused_sessions.load(Ordering::Relaxed) {
                0 => String::new(),
                n => format!(" ({n} learning sessions were already complete and reused)"),
            }
        ));
        let text = lines.join("\n") + "\n";
        write_file(&summary, text.as_bytes())
    }
}

/// Redraws the figures of experiment `name` from the CSVs in its folder `dir`.
pub fn plot(name: &str, dir: &Path) -> Result<()> {
    match name {
        "fig3" | "fig3_literal" => fig3::plot(dir),
        "fig4" => fig4::plot(dir),
        "fig5" => fig5::plot(dir),
        "finger_swap" => finger_swap::plot(dir),
        "fig6" => fig6::plot(dir),
        "table1" => table1::plot(dir),
        "fig7" => fig7::plot(dir),
        other => Err(ExperimentError::UnknownName {
            name: other.to_string(),
        }),
    }
}

/// The files experiment `name` writes in its folder (besides `config.resolved.toml`, `summary.md` and
/// `sessions/`).
pub fn files_of(name: &str) -> &'static [&'static str] {
    match name {
        "fig3" | "fig3_literal" => fig3::FILES,
        "fig4" => fig4::FILES,
        "fig5" => fig5::FILES,
        "finger_swap" => finger_swap::FILES,
        "fig6" => fig6::FILES,
        "table1" => table1::FILES,
        "fig7" => fig7::FILES,
        _ => &[],
    }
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
    fn check(&self) -> std::result::Result<(), String>;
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
    /// The paper-default session at this scale with `seed` (callers set the rest).
    pub fn learn_config(&self, seed: u64) -> LearnConfig {
        self.learn_config_from(LearnConfig::default(), seed)
    }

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

/// Checks standard deviations given in cm (finite, in [0, 50]), naming the key of the first bad one.
pub(crate) fn check_sigmas_cm(keys: &[(&str, f64)]) -> std::result::Result<(), String> {
    match keys
        .iter()
        .find(|(_, v)| !(v.is_finite() && (0.0..=50.0).contains(v)))
    {
        Some((k, v)) => Err(format!(
            "{k} = {v}: expected a standard deviation in [0, 50] cm"
        )),
        None => Ok(()),
    }
}

/// Checks an experiment's `scale` and `[quick]` tables.
pub(crate) fn check_scales(scale: &Scale, quick: &Scale) -> std::result::Result<(), String> {
    scale.check().map_err(|e| format!("scale.{e}"))?;
    quick.check().map_err(|e| format!("quick.{e}"))
}

impl Scale {
    fn check(&self) -> std::result::Result<(), String> {
        if !(1..=10_000).contains(&self.updates) {
            return Err(format!("updates = {}: expected 1..=10000", self.updates));
        }
        if !(2..=10_000).contains(&self.rollouts) {
            return Err(format!("rollouts = {}: expected 2..=10000", self.rollouts));
        }
        if !(1..=100_000).contains(&self.eval_positions) {
            return Err(format!(
                "eval_positions = {}: expected 1..=100000",
                self.eval_positions
            ));
        }
        Ok(())
    }

    /// Roll-outs of one session at this scale (for progress).
    pub fn rollouts_per_session(&self) -> u64 {
        ((self.updates + 1) * self.eval_positions + self.updates * self.rollouts) as u64
    }
}

fn load_config<T: ExperimentConfig>(opts: &RunOptions, name: &str) -> Result<T> {
    let path = opts.experiments_dir.join(format!("{name}.toml"));
    // A shipped file comes from the binary; one on disk is read up to the text size limit.
    let text = if crate::scene::shipped::is_shipped(&path) {
        crate::scene::shipped::read_to_string(&path).map_err(|e| e.to_string())
    } else {
        crate::report::read_text_limited(&path, crate::report::TEXT_LIMIT)
            .map_err(|e| e.to_string())
    }
    .map_err(|message| ExperimentError::Config {
        path: path.clone(),
        message,
    })?;
    let c: T = toml::from_str(&text).map_err(|e| ExperimentError::Config {
        path: path.clone(),
        message: e.to_string(),
    })?;
    check_lists(&text, &c).map_err(|message| ExperimentError::Config {
        path: path.clone(),
        message,
    })?;
    c.check().map_err(|message| ExperimentError::Config {
        path: path.clone(),
        message,
    })?;
    let c = if opts.quick { c.quick() } else { c };
    c.check().map_err(|message| ExperimentError::Config {
        path: path.clone(),
        message: format!("[quick]: {message}"),
    })?;
    Ok(c)
}

/// Refuses lists in an experiment file that would otherwise be silently truncated or repeated: a list
/// with more entries than its setting takes (a range `[low, high]` with a third value: the typed value,
/// written back, is shorter than what the file says), a list of values holding one twice, and a list of
/// tables (`[[grasps]]`) holding the same table, or the same `object` or `name`, twice.
fn check_lists<T: Serialize>(text: &str, typed: &T) -> std::result::Result<(), String> {
    use toml::Value;
    let original: toml::Table = text.parse().map_err(|e| format!("{e}"))?;
    let round = Value::try_from(typed).map_err(|e| format!("{e}"))?;
    fn show(v: &Value) -> String {
        let t = v.to_string();
        if t.chars().count() > 40 {
            t.chars().take(40).collect::<String>() + "…"
        } else {
            t
        }
    }
    fn walk(key: &str, v: &Value, round: Option<&Value>) -> std::result::Result<(), String> {
        match v {
            Value::Table(t) => {
                for (k, x) in t {
                    let path = if key.is_empty() {
                        k.clone()
                    } else {
                        format!("{key}.{k}")
                    };
                    walk(&path, x, round.and_then(|r| r.get(k)))?;
                }
                Ok(())
            }
            Value::Array(items) => {
                if let Some(Value::Array(r)) = round {
                    if r.len() < items.len() {
                        return Err(format!(
                            "{key} has {} entries, but the setting takes {}",
                            items.len(),
                            r.len()
                        ));
                    }
                }
                for (i, a) in items.iter().enumerate() {
                    if items[..i].contains(a) {
                        return Err(format!("{key}: {} is listed twice", show(a)));
                    }
                    if let Value::Table(t) = a {
                        for id in ["object", "name"] {
                            if let Some(x) = t.get(id) {
                                let twice = items[..i].iter().any(|b| b.get(id) == Some(x));
                                if twice {
                                    return Err(format!(
                                        "{key}: two entries with {id} = {}",
                                        show(x)
                                    ));
                                }
                            }
                        }
                    }
                    let r = match round {
                        Some(Value::Array(r)) => r.get(i),
                        _ => None,
                    };
                    walk(&format!("{key}[{i}]"), a, r)?;
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
    walk("", &Value::Table(original), Some(&round))
}

#[derive(Serialize)]
struct Resolved<'a, T: Serialize> {
    experiment: &'a str,
    quick: bool,
    seeds: &'a [u64],
    config: &'a T,
    #[serde(skip_serializing_if = "Option::is_none")]
    learning: Option<&'a fig3::Config>,
}

fn write_resolved<T: Serialize>(
    ctx: &Ctx,
    name: &str,
    config: &T,
    learning: Option<&fig3::Config>,
) -> Result<()> {
    let r = Resolved {
        experiment: name,
        quick: ctx.opts.quick,
        seeds: &ctx.opts.seeds,
        config,
        learning,
    };
    let text = toml::to_string_pretty(&r).map_err(|e| ExperimentError::Setup(e.to_string()))?;
    write_file(&ctx.dir.join("config.resolved.toml"), text.as_bytes())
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
        let known = ["config.resolved.toml", "summary.md"].contains(&name.as_str())
            || files.contains(&name.as_str());
        if known && !is_dir {
            continue;
        }
        if name == "sessions" && is_dir {
            for (s, s_dir) in list(&dir.join("sessions"))? {
                if !s_dir {
                    foreign.push(format!("sessions/{s}"));
                    continue;
                }
                for (f, f_dir) in list(&dir.join("sessions").join(&s))? {
                    if f_dir || !(SESSION_FILES.contains(&f.as_str()) || is_temporary(&f)) {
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
pub(crate) fn write_csv<T: Serialize>(path: &Path, rows: &[T]) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| io(path, e))?;
    }
    let bytes = w.into_inner().map_err(|e| io(path, e))?;
    write_file(path, &bytes)
}

/// Reads CSV rows.
pub(crate) fn read_csv<T: DeserializeOwned>(path: &Path) -> Result<Vec<T>> {
    let mut r = csv::Reader::from_path(path).map_err(|e| io(path, format!("cannot read: {e}")))?;
    r.deserialize()
        .collect::<std::result::Result<Vec<T>, _>>()
        .map_err(|e| ExperimentError::BadResult {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
}

pub(crate) fn plot_err(path: &Path) -> impl Fn(String) -> ExperimentError + '_ {
    move |message| ExperimentError::BadResult {
        path: path.to_path_buf(),
        message: format!("drawing: {message}"),
    }
}

/// A finished learning session: its curve and its policies.
pub struct SessionResult {
    /// Its folder.
    pub dir: PathBuf,
    /// Its configuration.
    pub config: LearnConfig,
    /// The learning curve.
    pub rows: Vec<CurveRow>,
    /// The policy before learning.
    pub initial: GraspPolicy,
    /// The policy after learning.
    pub learned: GraspPolicy,
}

fn read_policy(path: &Path) -> Result<GraspPolicy> {
    let text = crate::report::read_text_limited(path, crate::report::TEXT_LIMIT)
        .map_err(|e| ExperimentError::Setup(e.to_string()))?;
    GraspPolicy::from_json(&text).map_err(|message| ExperimentError::BadResult {
        path: path.to_path_buf(),
        message,
    })
}

/// The session in `dir` if it is complete and was run with `config`.
fn complete_session(dir: &Path, config: &LearnConfig) -> Option<SessionResult> {
    let c = LearnConfig::from_toml_file(&dir.join("config.resolved.toml")).ok()?;
    if &c != config {
        return None;
    }
    let rows: Vec<CurveRow> = read_csv(&dir.join("learning_curve.csv")).ok()?;
    if rows.len() != config.updates + 1 {
        return None;
    }
    Some(SessionResult {
        dir: dir.to_path_buf(),
        config: c,
        initial: read_policy(&dir.join("policy_initial.json")).ok()?,
        learned: read_policy(&dir.join("policy_final.json")).ok()?,
        rows,
    })
}

/// A session with `config`: taken from the first of `shared/<key>…` and `<own>/sessions/<key>` where it is
/// complete, else run (or resumed) in `<own>/sessions/<key>`.
pub fn obtain_session(
    ctx: &Ctx,
    key: &str,
    config: &LearnConfig,
    shared: &[PathBuf],
) -> Result<SessionResult> {
    ctx.check_stop()?;
    let own = ctx.dir.join("sessions").join(key);
    let cost = (config.updates + 1) * config.eval_positions + config.updates * config.rollouts;
    let candidates: Vec<PathBuf> = shared.iter().map(|s| s.join(key)).collect();
    for dir in candidates.iter().chain([&own]) {
        if let Some(s) = complete_session(dir, config) {
            ctx.reused_sessions.fetch_add(1, Ordering::Relaxed);
            ctx.progress.advance(cost as u64);
            return Ok(s);
        }
    }
    // The session folder is locked while it is run, so a `learn --resume` on it meanwhile is refused.
    let _lock = crate::report::lock::OutputLock::acquire(&own, 0).map_err(|e| {
        ExperimentError::Session {
            dir: own.clone(),
            message: e.to_string(),
        }
    })?;
    let resumable = LearnConfig::from_toml_file(&own.join("config.resolved.toml"))
        .map(|c| &c == config)
        .unwrap_or(false)
        && own.join("checkpoint.json").exists();
    if !resumable && own.exists() {
        for f in ["policy_final.json", "checkpoint.json", "learning_curve.csv"] {
            let p = own.join(f);
            if p.exists() {
                std::fs::remove_file(&p).map_err(|e| io(&p, e))?;
            }
        }
    }
    ctx.progress.note(&format!("learning {key}"));
    let session_err = |message: String| ExperimentError::Session {
        dir: own.clone(),
        message,
    };
    let summary = run_session(config, &own, resumable, ctx.opts.stop.clone(), |row| {
        let n = if row.update == 0 {
            config.eval_positions
        } else {
            config.eval_positions + config.rollouts
        };
        ctx.progress.advance(n as u64);
    })
    .map_err(session_err)?;
    if summary.stop == StopReason::Stopped {
        return Err(ExperimentError::Interrupted);
    }
    complete_session(&own, config).ok_or_else(|| ExperimentError::Session {
        dir: own.clone(),
        message: "the session finished but its files are incomplete".into(),
    })
}

/// `(mean, low, high)` of the values, 95 % t-interval.
pub(crate) fn ci(xs: &[f64]) -> (f64, f64, f64) {
    let m = crate::report::stats::mean_ci95(xs);
    (m.mean, m.low, m.high)
}

/// The scene a session learned in (loaded once per session, shared by its evaluation tasks).
pub(crate) fn session_scene(config: &LearnConfig) -> Result<crate::scene::Scene> {
    crate::grasp::session::load_scene(config)
        .map_err(|e| ExperimentError::Setup(format!("loading the scene: {e}")))
}

/// A roll-out task for `policy` in `scene` (shared: the model is reference-counted) whose evaluation
/// positions are `offsets`.
pub(crate) fn task_for(
    scene: &crate::scene::Scene,
    policy: &GraspPolicy,
    distribution: crate::grasp::RotatedGaussian,
    offsets: Vec<crate::grasp::ObjectOffset>,
) -> Result<crate::grasp::GraspTask> {
    crate::grasp::GraspTask::with_eval_offsets(
        scene.clone(),
        policy.clone(),
        Box::new(distribution),
        offsets,
    )
    .map_err(|e| ExperimentError::Setup(e.to_string()))
}

/// Rolls out the task's policy (its own θ) on every evaluation position, in parallel, in order.
pub(crate) fn evaluate(
    ctx: &Ctx,
    task: &crate::grasp::GraspTask,
) -> Result<Vec<crate::grasp::GraspOutcome>> {
    use rayon::prelude::*;
    ctx.check_stop()?;
    let theta = task.policy().params();
    let out = task
        .eval_offsets()
        .par_iter()
        .map(|o| {
            let r = task.run(&theta, o);
            ctx.progress.advance(1);
            r
        })
        .collect();
    ctx.check_stop()?;
    Ok(out)
}

/// `n` positions drawn from `distribution` with `seed` on a stream of their own (`stream`).
pub(crate) fn positions(
    distribution: &crate::grasp::RotatedGaussian,
    n: usize,
    seed: u64,
    stream: u64,
) -> Vec<crate::grasp::ObjectOffset> {
    use crate::grasp::PositionDistribution;
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    (0..n).map(|_| distribution.sample(&mut rng)).collect()
}
