//! # Beyond the paper: which optimiser learns robust grasps fastest
//!
//! The paper learns with PI² alone. Its authors' later work compares PI² with black-box relatives on other
//! tasks: PI^BB (reward-weighted averaging of whole parameter vectors) and PI²-CMA (PI² with covariance
//! matrix adaptation), against CMA-ES (F. Stulp, O. Sigaud, *Path integral policy improvement with
//! covariance matrix adaptation*, ICML 2012; *Robot skill learning: from reinforcement learning to evolution
//! strategies*, Paladyn 4(1), 2013). This experiment runs that comparison on the grasp task: every optimiser
//! in `experiments/optimizers.toml` learns the same task (the default task's parameters, shape and palm goal
//! x, y), from the same initial policy and the same calibrated initial exploration, with the same K, the same
//! number of updates, the same seeds and the same evaluation positions. Only the update rule differs.
//!
//! The run's `--seeds` are topped up with the next integers until there are `min_seeds` of them (10 at full
//! scale), so each optimiser × α gets enough sessions for a paired test.
//!
//! Writes:
//! - `learning_curves.csv` (`optimizer,alpha_deg,seed,update,rollouts,success_rate,lift_success_rate,
//!   exploration_success_rate`): every session's curve on its E evaluation positions. These positions are
//!   drawn once per seed from the distribution and never used for an update, so they are fresh positions for
//!   the learner; the mean over seeds is measured on `seeds × E` of them.
//! - `fresh.csv` (`optimizer,alpha_deg,seed,trials,success_rate,lift_success_rate`): the learned policy of
//!   every session, and the common initial policy (`optimizer = initial`), on `fresh_positions` new draws.
//! - `fresh_trials.csv` (`optimizer,alpha_deg,seed,index,dx_cm,dy_cm,success,lift,fault`): each of those
//!   roll-outs, the same draws for every policy of an α and seed (a paired design).
//! - `comparison.csv` (`optimizer,alpha_deg,seeds,initial_success,final_success,final_low,final_high,
//!   rollouts_to_90,rollouts_to_95,best_curve,diff_vs_reference,paired_t,paired_p,better,equal,worse`): per
//!   optimiser and α, the final success on the fresh positions (mean over seeds, 95 % t-interval), the
//!   exploration roll-outs after which the mean curve first reaches 0.9 and 0.95 (empty: never), and the
//!   paired t-test of the per-seed final success against the `reference` optimiser (same seeds).
//! - `learning_curves.png`: one panel per α, the mean curve of each optimiser with its 95 % band.

use super::experiment::{About, Claims};
use crate::report::validate::CsvSpec;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::config::ConfigError;
use crate::grasp::UncertaintySpec;

use super::common::{read_csv, write_csv, Ctx, ExperimentConfig, ExperimentError, Result, Scale};
use super::curves::{curve_lines, success_panel};
use super::record::Resolved;
use super::sessions::Declared;
use super::sessions::{ci, evaluate, positions, session_scene, task_for, SessionResult};
use crate::charts::{stacked_line_charts, LinePanel};
use crate::optim::OptimizerConfig;
use crate::session::LearnConfig;
use crate::stats::paired_t_test;

/// The files this experiment writes.
pub(crate) const FILES: &[&str] = &[
    "learning_curves.csv",
    "learning_curves.png",
    "fresh.csv",
    "fresh_trials.csv",
    "comparison.csv",
];

use super::sessions::FRESH_STREAM;

/// The success rates whose first crossing by the mean curve is reported.
pub(crate) const THRESHOLDS: [f64; 2] = [0.9, 0.95];

/// One optimiser of the comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Entry {
    /// Its label (a session folder name part: letters, digits, `-`, `_`).
    pub name: String,
    /// The update rule and its settings (`n_rollouts` is the scale's K).
    pub optimizer: OptimizerConfig,
}

/// `experiments/optimizers.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Orientations of the uncertainty's major axis, degrees.
    pub alphas_deg: Vec<f64>,
    /// σ along the major axis, cm.
    pub sigma_major_cm: f64,
    /// σ along the minor axis, cm.
    pub sigma_minor_cm: f64,
    /// The run's seeds are topped up to this many.
    pub min_seeds: usize,
    /// The optimiser the others are tested against (one of `optimizers`' names).
    pub reference: String,
    /// The optimisers.
    pub optimizers: Vec<Entry>,
    /// New positions on which every learned policy and the initial one are evaluated.
    pub fresh_positions: usize,
    /// The scale of every session.
    pub scale: Scale,
    /// Session settings that differ from the task's defaults (a partial `pi2grasp learn --config` table):
    /// `protocol.toml`'s, merged with this file's own `[learn]` (see `files::PROTOCOL_FILE`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub learn: Option<LearnConfig>,
}

impl ExperimentConfig for Config {
    fn check(&self) -> std::result::Result<(), ConfigError> {
        super::common::check_learn(&self.learn)?;
        super::common::check_alphas_deg(&self.alphas_deg, 16)?;
        super::common::check_sigmas_cm(&[
            ("sigma_major_cm", self.sigma_major_cm),
            ("sigma_minor_cm", self.sigma_minor_cm),
        ])?;
        super::common::check_counts(&[("min_seeds", self.min_seeds)], 1..=100)?;
        super::common::check_counts(&[("fresh_positions", self.fresh_positions)], 1..=100_000)?;
        if self.optimizers.is_empty() || self.optimizers.len() > 16 {
            return Err(ConfigError::range(
                "optimizers",
                format!("{} entries", self.optimizers.len()),
                "1 to 16 optimisers",
            ));
        }
        for e in &self.optimizers {
            super::common::check_label("optimizers.name", &e.name)?;
            if e.name == "initial" {
                return Err(ConfigError::range(
                    "optimizers.name",
                    "\"initial\"",
                    "another name than that of the initial policy's rows",
                ));
            }
            let mut o = e.optimizer;
            o.n_rollouts = self.scale.rollouts;
            o.check()
                .map_err(|err| err.under(&format!("optimizers ({}).optimizer", e.name)))?;
        }
        if !self.optimizers.iter().any(|e| e.name == self.reference) {
            return Err(ConfigError::range(
                "reference",
                format!("{:?}", self.reference),
                "one of the optimizers' names",
            ));
        }
        super::common::check_scale(&self.scale)
    }
}

impl Config {
    /// The run's seeds topped up with the next integers after the largest until there are `min_seeds`.
    pub fn seeds(&self, given: &[u64]) -> Vec<u64> {
        let mut seeds = given.to_vec();
        let mut next = given.iter().max().map_or(1, |m| m + 1);
        while seeds.len() < self.min_seeds {
            if !seeds.contains(&next) {
                seeds.push(next);
            }
            next += 1;
        }
        seeds
    }

    /// The session configuration of `entry` at `alpha_deg` with `seed`: the default task, this experiment's
    /// scale and uncertainty, and the entry's update rule.
    pub fn learn_config(&self, entry: &Entry, alpha_deg: f64, seed: u64) -> LearnConfig {
        let mut c = LearnConfig {
            uncertainty: UncertaintySpec::gaussian(
                alpha_deg,
                self.sigma_major_cm,
                self.sigma_minor_cm,
            ),
            ..self
                .scale
                .learn_config_from(self.learn.clone().unwrap_or_default(), seed)
        };
        c.optimizer = entry.optimizer;
        c
    }

    /// Roll-outs of the whole experiment with `n_seeds` seeds (for progress).
    pub fn cost(&self, n_seeds: usize) -> u64 {
        let per_alpha_seed = self.scale.rollouts_per_session() * self.optimizers.len() as u64
            + ((self.optimizers.len() + 1) * self.fresh_positions) as u64;
        per_alpha_seed * (self.alphas_deg.len() * n_seeds) as u64
    }
}

/// A session's folder name.
pub fn key(optimizer: &str, alpha_deg: f64, seed: u64) -> String {
    format!("{optimizer}_alpha_{alpha_deg}_seed_{seed}")
}

csv_row! {
    /// One row of `learning_curves.csv`.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct CurveCsvRow {
        /// The optimiser's name.
        pub optimizer: String => Text,
        /// α, degrees.
        pub alpha_deg: f64 => Real,
        /// Seed.
        pub seed: u64 => Count,
        /// Updates applied.
        pub update: usize => Count,
        /// Cumulative exploration roll-outs.
        pub rollouts: usize => Count,
        /// Noise-free evaluation success rate on the session's E positions.
        pub success_rate: f64 => Rate,
        /// Evaluation: object held through the lift.
        pub lift_success_rate: f64 => Rate,
        /// Exploration success rate of the update.
        pub exploration_success_rate: Option<f64> => OptRate,
    }
}

csv_row! {
    /// One row of `fresh.csv`.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct FreshRow {
        /// The optimiser whose learned policy this is, or `initial`.
        pub optimizer: String => Text,
        /// α, degrees.
        pub alpha_deg: f64 => Real,
        /// Seed.
        pub seed: u64 => Count,
        /// Positions.
        pub trials: usize => Count,
        /// Success rate (3 mm criterion).
        pub success_rate: f64 => Rate,
        /// Lift success rate.
        pub lift_success_rate: f64 => Rate,
    }
}

csv_row! {
    /// One row of `comparison.csv`.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct ComparisonRow {
        /// The optimiser.
        pub optimizer: String => Text,
        /// α, degrees.
        pub alpha_deg: f64 => Real,
        /// Seeds (sessions).
        pub seeds: usize => Count,
        /// The initial policy on the fresh positions, mean over seeds.
        pub initial_success: f64 => Rate,
        /// The learned policy on the fresh positions, mean over seeds.
        pub final_success: f64 => Rate,
        /// Its 95 % t-interval, low end.
        pub final_low: f64 => RealOrNaN,
        /// Its 95 % t-interval, high end.
        pub final_high: f64 => RealOrNaN,
        /// Exploration roll-outs after which the mean curve first reaches 0.9 (empty: never).
        pub rollouts_to_90: Option<usize> => OptCount,
        /// ... 0.95.
        pub rollouts_to_95: Option<usize> => OptCount,
        /// The highest value of the mean curve.
        pub best_curve: f64 => Rate,
        /// Mean over seeds of (this − reference) final success on the fresh positions.
        pub diff_vs_reference: f64 => Real,
        /// Paired t statistic against the reference (NaN for the reference itself).
        pub paired_t: f64 => RealOrNaN,
        /// Its two-sided p-value.
        pub paired_p: f64 => RateOrNaN,
        /// Seeds on which this optimiser's final success is higher than the reference's.
        pub better: usize => Count,
        /// ... equal.
        pub equal: usize => Count,
        /// ... lower.
        pub worse: usize => Count,
    }
}

/// One learned session.
struct Run {
    optimizer: String,
    alpha_deg: f64,
    seed: u64,
    session: SessionResult,
}

pub(crate) fn run(ctx: &Ctx, config: &Config) -> Result<Vec<String>> {
    let seeds = config.seeds(&ctx.opts.seeds);
    ctx.progress.set_total(config.cost(seeds.len()));
    // Sessions first, seed-major, so that an interrupted run has whole seeds done.
    let declared = Declared::of(sessions_of(config, &ctx.dir, &ctx.opts.seeds));
    let mut runs = Vec::new();
    for &seed in &seeds {
        for &alpha in &config.alphas_deg {
            for e in &config.optimizers {
                let session = declared.obtain(ctx, &key(&e.name, alpha, seed), &[])?;
                runs.push(Run {
                    optimizer: e.name.clone(),
                    alpha_deg: alpha,
                    seed,
                    session,
                });
            }
        }
    }
    let (fresh_rows, fresh_trials) = fresh(ctx, config, &runs)?;
    write_csv(&ctx.dir.join("fresh.csv"), &fresh_rows)?;
    write_csv(&ctx.dir.join("fresh_trials.csv"), &fresh_trials)?;
    let curves: Vec<CurveCsvRow> = runs
        .iter()
        .flat_map(|r| {
            r.session.rows.iter().map(move |x| CurveCsvRow {
                optimizer: r.optimizer.clone(),
                alpha_deg: r.alpha_deg,
                seed: r.seed,
                update: x.update,
                rollouts: x.rollouts,
                success_rate: x.success_rate,
                lift_success_rate: x.lift_success_rate,
                exploration_success_rate: x.exploration_success_rate,
            })
        })
        .collect();
    write_csv(&ctx.dir.join("learning_curves.csv"), &curves)?;
    let comparison = compare(config, &curves, &fresh_rows);
    write_csv(&ctx.dir.join("comparison.csv"), &comparison)?;
    Ok(Vec::new())
}

/// The summary of an optimisers folder, from `comparison.csv`.
pub(crate) fn summary_from(dir: &Path) -> Result<Vec<String>> {
    let resolved = Resolved::<Config>::read(dir)?;
    let config = &resolved.config;
    let comparison: Vec<ComparisonRow> = read_csv(&dir.join("comparison.csv"))?;
    Ok(summary(config, &config.seeds(&resolved.seeds), &comparison))
}

csv_row! {
    /// One row of `fresh_trials.csv`: one roll-out of a policy on a fresh draw.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct FreshTrialRow {
        /// Optimiser name, or `initial`.
        pub optimizer: String => Text,
        /// α, degrees.
        pub alpha_deg: f64 => Real,
        /// Seed.
        pub seed: u64 => Count,
        /// Index of the fresh draw (the same draws for every policy of an α and seed).
        pub index: usize => Count,
        /// Offset along world x, cm.
        pub dx_cm: f64 => Real,
        /// Offset along world y, cm.
        pub dy_cm: f64 => Real,
        /// The 3 mm verdict.
        pub success: bool => Bool,
        /// Held through the lift.
        pub lift: bool => Bool,
        /// Why the roll-out faulted, if it did.
        pub fault: String => Text,
    }
}

/// The learned policies and the initial one (once per α and seed) on fresh positions: a row per policy,
/// and a row per roll-out.
fn fresh(ctx: &Ctx, config: &Config, runs: &[Run]) -> Result<(Vec<FreshRow>, Vec<FreshTrialRow>)> {
    let mut rows = Vec::new();
    let mut trials = Vec::new();
    let mut done_initial: Vec<(f64, u64)> = Vec::new();
    for r in runs {
        let c = &r.session.config;
        let dist = c.distribution()?;
        let offsets = positions(&dist, config.fresh_positions, r.seed, FRESH_STREAM);
        let scene = session_scene(c)?;
        let mut todo = vec![(r.optimizer.as_str(), &r.session.learned)];
        if !done_initial.contains(&(r.alpha_deg, r.seed)) {
            done_initial.push((r.alpha_deg, r.seed));
            todo.insert(0, ("initial", &r.session.initial));
        }
        for (name, policy) in todo {
            ctx.progress.note(&format!(
                "fresh positions, {name}, α {} seed {}",
                r.alpha_deg, r.seed
            ));
            let out = evaluate(ctx, &task_for(&scene, policy, dist, offsets.clone())?)?;
            trials.extend(offsets.iter().zip(&out).enumerate().map(|(index, (o, t))| {
                FreshTrialRow {
                    optimizer: name.into(),
                    alpha_deg: r.alpha_deg,
                    seed: r.seed,
                    index,
                    dx_cm: o.dx * 100.0,
                    dy_cm: o.dy * 100.0,
                    success: t.success,
                    lift: t.lift,
                    fault: crate::grasp::Fault::text_of(&t.fault),
                }
            }));
            let (success_rate, lift_success_rate) = super::sessions::rates(&out);
            rows.push(FreshRow {
                optimizer: name.into(),
                alpha_deg: r.alpha_deg,
                seed: r.seed,
                trials: out.len(),
                success_rate,
                lift_success_rate,
            });
        }
    }
    Ok((rows, trials))
}

/// `(rollouts, mean success over seeds)` after every update, for one optimiser and α.
fn mean_curve(curves: &[CurveCsvRow], optimizer: &str, alpha: f64) -> Vec<(usize, f64)> {
    let max = curves.iter().map(|r| r.update).max().unwrap_or(0);
    (0..=max)
        .filter_map(|u| {
            let v: Vec<&CurveCsvRow> = curves
                .iter()
                .filter(|r| r.optimizer == optimizer && r.alpha_deg == alpha && r.update == u)
                .collect();
            (!v.is_empty()).then(|| {
                (
                    v[0].rollouts,
                    v.iter().map(|r| r.success_rate).sum::<f64>() / v.len() as f64,
                )
            })
        })
        .collect()
}

fn compare(config: &Config, curves: &[CurveCsvRow], fresh: &[FreshRow]) -> Vec<ComparisonRow> {
    let per_seed = |name: &str, alpha: f64| -> Vec<(u64, f64)> {
        let mut v: Vec<(u64, f64)> = fresh
            .iter()
            .filter(|r| r.optimizer == name && r.alpha_deg == alpha)
            .map(|r| (r.seed, r.success_rate))
            .collect();
        v.sort_by_key(|x| x.0);
        v
    };
    let mut rows = Vec::new();
    for &alpha in &config.alphas_deg {
        let initial: Vec<f64> = per_seed("initial", alpha).iter().map(|x| x.1).collect();
        let reference = per_seed(&config.reference, alpha);
        for e in &config.optimizers {
            let mine = per_seed(&e.name, alpha);
            let finals: Vec<f64> = mine.iter().map(|x| x.1).collect();
            let (m, lo, hi) = ci(&finals);
            let curve = mean_curve(curves, &e.name, alpha);
            let reach = |thr: f64| curve.iter().find(|c| c.1 >= thr - 1e-12).map(|c| c.0);
            // Pairs by seed (every seed has a session of every optimiser).
            let pairs: Vec<(f64, f64)> = mine
                .iter()
                .filter_map(|(s, a)| reference.iter().find(|r| r.0 == *s).map(|r| (*a, r.1)))
                .collect();
            let (a, b): (Vec<f64>, Vec<f64>) = pairs.iter().copied().unzip();
            let is_reference = e.name == config.reference;
            let test = paired_t_test(&a, &b);
            rows.push(ComparisonRow {
                optimizer: e.name.clone(),
                alpha_deg: alpha,
                seeds: finals.len(),
                initial_success: crate::stats::mean(&initial),
                final_success: m,
                final_low: lo,
                final_high: hi,
                rollouts_to_90: reach(THRESHOLDS[0]),
                rollouts_to_95: reach(THRESHOLDS[1]),
                best_curve: curve.iter().map(|c| c.1).fold(f64::NAN, f64::max),
                diff_vs_reference: crate::stats::mean(
                    &pairs.iter().map(|(a, b)| a - b).collect::<Vec<_>>(),
                ),
                // ±∞ (every pair differs by the same amount) is written as NaN; its p of 0 says it.
                paired_t: if is_reference || test.t.is_infinite() {
                    f64::NAN
                } else {
                    test.t
                },
                paired_p: if is_reference { f64::NAN } else { test.p },
                better: pairs.iter().filter(|(a, b)| a > b).count(),
                equal: pairs.iter().filter(|(a, b)| a == b).count(),
                worse: pairs.iter().filter(|(a, b)| a < b).count(),
            });
        }
    }
    rows
}

fn summary(config: &Config, seeds: &[u64], rows: &[ComparisonRow]) -> Vec<String> {
    let k = config.scale.rollouts;
    let budget = config.scale.updates * k;
    let mut lines = vec![
        "# Optimisers on the grasp task: PI², PI^BB, PI²-CMA, CMA-ES".to_string(),
        String::new(),
        format!(
            "σ {} × {} cm; K = {k}, {} updates ({budget} exploration roll-outs), E = {} evaluation positions \
             per session; {} seeds ({:?}); final success on {} fresh positions per session. Paired test \
             against {} over the same seeds; Holm's correction over all comparisons.",
            config.sigma_major_cm,
            config.sigma_minor_cm,
            config.scale.updates,
            config.scale.eval_positions,
            seeds.len(),
            seeds,
            config.fresh_positions,
            config.reference
        ),
        String::new(),
        "| α (°) | optimiser | initial | final (fresh), 95 % CI | roll-outs to 0.90 | roll-outs to 0.95 | \
         best mean curve | Δ vs reference | paired p | Holm p | better/equal/worse |"
            .into(),
        "|---|---|---|---|---|---|---|---|---|---|---|".into(),
    ];
    // Every comparison against the reference is one of several: Holm over all of them.
    let holm = crate::stats::holm(&rows.iter().map(|r| r.paired_p).collect::<Vec<_>>());
    let show = |r: Option<usize>| r.map_or(format!("> {budget}"), |r| r.to_string());
    for (r, h) in rows.iter().zip(&holm) {
        lines.push(format!(
            "| {} | {} | {:.3} | {:.3} [{:.3}, {:.3}] | {} | {} | {:.3} | {:+.3} | {} | {} | {}/{}/{} |",
            r.alpha_deg,
            r.optimizer,
            r.initial_success,
            r.final_success,
            r.final_low,
            r.final_high,
            show(r.rollouts_to_90),
            show(r.rollouts_to_95),
            r.best_curve,
            r.diff_vs_reference,
            if r.paired_p.is_nan() {
                "—".to_string()
            } else {
                format!("{:.3}", r.paired_p)
            },
            if h.is_nan() {
                "—".to_string()
            } else {
                format!("{h:.3}")
            },
            r.better,
            r.equal,
            r.worse
        ));
    }
    // Which optimiser gets closest to the paper's 500 roll-outs to 1.0: the highest final success averaged
    // over α, ties broken by the roll-outs to 0.95.
    let mut names: Vec<&str> = config.optimizers.iter().map(|e| e.name.as_str()).collect();
    let score = |n: &str| {
        let v: Vec<&ComparisonRow> = rows.iter().filter(|r| r.optimizer == n).collect();
        let f = v.iter().map(|r| r.final_success).sum::<f64>() / v.len().max(1) as f64;
        let reach = v
            .iter()
            .map(|r| r.rollouts_to_95.unwrap_or(usize::MAX / 4))
            .sum::<usize>();
        (f, reach)
    };
    names.sort_by(|a, b| {
        let (fa, ra) = score(a);
        let (fb, rb) = score(b);
        fb.total_cmp(&fa).then(ra.cmp(&rb))
    });
    if let Some(best) = names.first() {
        let (f, _) = score(best);
        lines.push(String::new());
        lines.push(format!(
            "Highest final success averaged over α: {best} ({f:.3}); order: {}. Paper (PI² only): 1.0 \
             within 500 roll-outs.",
            names.join(" > ")
        ));
    }
    lines
}

/// Redraws `learning_curves.png` from `learning_curves.csv`.
pub fn plot(dir: &Path) -> Result<()> {
    let rows: Vec<CurveCsvRow> = read_csv(&dir.join("learning_curves.csv"))?;
    let mut alphas: Vec<f64> = rows.iter().map(|r| r.alpha_deg).collect();
    alphas.sort_by(f64::total_cmp);
    alphas.dedup();
    let panels: Vec<LinePanel> = alphas
        .iter()
        .map(|&alpha| {
            let data: Vec<(String, u64, usize, f64)> = rows
                .iter()
                .filter(|r| r.alpha_deg == alpha)
                .map(|r| (r.optimizer.clone(), r.seed, r.update, r.success_rate))
                .collect();
            let n_seeds = {
                let mut s: Vec<u64> = rows.iter().map(|r| r.seed).collect();
                s.sort_unstable();
                s.dedup();
                s.len()
            };
            success_panel(
                format!(
                    "alpha = {alpha} deg: mean over {n_seeds} seed{} (95% CI)",
                    if n_seeds == 1 { "" } else { "s" }
                ),
                "update (K roll-outs each)",
                "success rate (noise-free evaluation)",
                curve_lines(&data, false),
            )
        })
        .collect();
    let path = dir.join("learning_curves.png");
    stacked_line_charts(&path, &panels).map_err(ExperimentError::Chart)
}

/// The CSV files it writes, with their columns (what `pi2grasp plot` checks before it draws).
pub(crate) const CSVS: &[CsvSpec] = &[
    CsvSpec {
        file: "learning_curves.csv",
        columns: CurveCsvRow::COLUMNS,
    },
    CsvSpec {
        file: "fresh.csv",
        columns: FreshRow::COLUMNS,
    },
    CsvSpec {
        file: "fresh_trials.csv",
        columns: FreshTrialRow::COLUMNS,
    },
    CsvSpec {
        file: "comparison.csv",
        columns: ComparisonRow::COLUMNS,
    },
];

/// This experiment in the registry's terms ([`super::registry`]).
pub(crate) const ABOUT: About = About {
    name: "optimizers",
    paper: "beyond",
    what:
        "PI², PI^BB, PI²-CMA (diagonal, full) and CMA-ES on the same task, paired tests over seeds",
    files: FILES,
    csv_specs: CSVS,
    plot,
    summary: summary_from,
    claims: Some(Claims {
        ran: "comparison.csv",
        rows: |d| Ok(vec![claim::optimizers_row(d)?]),
    }),
};

/// The sessions a run with `seeds` into the experiment folder `dir` learns (`--emit-jobs`).
pub(crate) fn sessions_of(c: &Config, _dir: &Path, seeds: &[u64]) -> Vec<(String, LearnConfig)> {
    let mut sessions = Vec::new();
    for seed in c.seeds(seeds) {
        for &alpha in &c.alphas_deg {
            for e in &c.optimizers {
                sessions.push((key(&e.name, alpha, seed), c.learn_config(e, alpha, seed)));
            }
        }
    }
    sessions
}

/// This experiment's rows of the README's summary table: each a claim of the paper (or of an experiment
/// beyond it) with our measurement, its test and the verdict ([`crate::experiments::claims::verdict`]).
pub(crate) mod claim {
    use crate::experiments::claims::*;
    use crate::experiments::common::{read_csv, Result};
    use crate::stats::{cohen_h, holm};
    use std::path::Path;

    /// Beyond the paper: the optimisers' final success on fresh positions, paired by seed against the
    /// reference (Holm over every comparison, as `comparison.csv` gives).
    pub(crate) fn optimizers_row(dir: &Path) -> Result<[String; 5]> {
        use crate::experiments::optimizers::ComparisonRow;
        let rows: Vec<ComparisonRow> = read_csv(&dir.join("comparison.csv"))?;
        let seeds = rows.first().map_or(0, |r| r.seeds);
        let tested: Vec<&ComparisonRow> = rows.iter().filter(|r| !r.paired_p.is_nan()).collect();
        let holm_p = holm(&tested.iter().map(|r| r.paired_p).collect::<Vec<_>>());
        let reference = rows
            .iter()
            .find(|r| r.paired_p.is_nan())
            .map_or("?".to_string(), |r| r.optimizer.clone());
        let mut optimizers: Vec<&str> = Vec::new();
        let mut alphas: Vec<f64> = Vec::new();
        for r in &rows {
            if !optimizers.contains(&r.optimizer.as_str()) {
                optimizers.push(&r.optimizer);
            }
            if !alphas.contains(&r.alpha_deg) {
                alphas.push(r.alpha_deg);
            }
        }
        let ours = optimizers
            .iter()
            .map(|o| {
                let v: Vec<String> = alphas
                    .iter()
                    .filter_map(|&a| {
                        rows.iter()
                            .find(|r| r.optimizer == *o && r.alpha_deg == a)
                            .map(|r| format!("{:.3}", r.final_success))
                    })
                    .collect();
                format!("{o} {}", v.join(" / "))
            })
            .collect::<Vec<_>>()
            .join(", ");
        // A difference counts when it is significant after Holm and at least a moderate effect (Cohen's h of the
        // two final rates ≥ MIN_EFFECT).
        let h_of =
            |r: &ComparisonRow| cohen_h(r.final_success, r.final_success - r.diff_vs_reference);
        let significant: Vec<String> = tested
            .iter()
            .zip(&holm_p)
            .filter(|(r, &p)| p < LEVEL && h_of(r).abs() >= MIN_EFFECT)
            .map(|(r, p)| {
                format!(
                    "{} at {}° {:+.3} (Holm {})",
                    r.optimizer,
                    r.alpha_deg,
                    r.diff_vs_reference,
                    p_text(*p)
                )
            })
            .collect();
        Ok([
            format!(
                "Beyond: optimisers, final success on 100 fresh positions, α = {} ({seeds} seeds)",
                alphas
                    .iter()
                    .map(|a| format!("{a}°"))
                    .collect::<Vec<_>>()
                    .join(" / ")
            ),
            "—".into(),
            ours,
            format!(
                "paired t by seed against {reference}, Holm over {} comparisons; a difference counts at Holm p < \
                 {LEVEL} with a Cohen's h of {MIN_EFFECT} or more either way",
                tested.len()
            ),
            if significant.is_empty() {
                format!("none differs from {reference}")
            } else {
                format!("differs from {reference}: {}", significant.join(", "))
            },
        ])
    }
}
