//! # Table I: generalisation to other uncertainty distributions
//!
//! Stulp et al. 2011, Sec. V-D, Table I: circular Gaussians with σ ∈ {0.5, 1, 5} cm; one session of 30
//! updates per σ (the diagonal), each learned policy then evaluated on the other two distributions (the
//! off-diagonal). A policy is tested on the E evaluation positions that a session of the test distribution
//! with the same seed evaluates on, so the diagonal equals the final point of that session's learning curve.
//! Paper (rows σ_train, columns σ_test):
//!
//! | | 0.5 | 1.0 | 5.0 |
//! |---|---|---|---|
//! | 0.5 | 1.00 | 0.95 | 0.40 |
//! | 1.0 | 1.00 | 1.00 | 0.60 |
//! | 5.0 | 1.00 | 1.00 | 0.80 |
//!
//! Writes `table1.csv` (`sigma_train_cm,sigma_test_cm,success_rate,…`, means over seeds),
//! `table1_per_seed.csv`, `learning_curves.csv`, `table1.png` and `learning_curves.png`, and every roll-out
//! behind them in `table1_trials.csv`
//! (`policy,sigma_train_cm,sigma_test_cm,seed,positions,index,success,lift`): the learned policies and, as a
//! baseline, the initial one (the same for every σ_train: the planned grasp's DMP), on the E evaluation
//! positions (the paper's n) and on `fresh_positions` fresh draws per σ_test and seed (issue 40). A seed's
//! policies meet the same positions of a σ_test, so the ordering of the training σ is judged paired, by
//! position (McNemar pooled, the seeds' paired t as the verdict), in `results/README.md`'s Summary
//! (`claims::rows`); `summary.md` gives the rates.

use super::experiment::{About, Claims};
use crate::report::validate::CsvSpec;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::config::ConfigError;
use crate::grasp::uncertainty::{check_alpha_deg, check_sigma_cm, UncertaintySpec};

use super::common::{read_csv, write_csv, Ctx, ExperimentConfig, ExperimentError, Result, Scale};
use super::record::Resolved;
use super::sessions::Declared;
use super::sessions::{ci, evaluate};
use super::sessions::{positions, task_for, FRESH_STREAM};
use crate::charts::table_chart;
use crate::grasp::GraspTask;
use crate::scene::Scene;
use crate::session::LearnConfig;

/// The files Table I writes.
pub(crate) const FILES: &[&str] = &[
    "table1.csv",
    "table1_per_seed.csv",
    "learning_curves.csv",
    "table1.png",
    "learning_curves.png",
    "table1_trials.csv",
];

/// The paper's Table I: (σ_train, σ_test, success rate).
pub const PAPER: [(f64, f64, f64); 9] = [
    (0.5, 0.5, 1.00),
    (0.5, 1.0, 0.95),
    (0.5, 5.0, 0.40),
    (1.0, 0.5, 1.00),
    (1.0, 1.0, 1.00),
    (1.0, 5.0, 0.60),
    (5.0, 0.5, 1.00),
    (5.0, 1.0, 1.00),
    (5.0, 5.0, 0.80),
];

/// `experiments/table1.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Circular standard deviations, cm.
    pub sigmas_cm: Vec<f64>,
    /// The orientation of the (circular) distribution, degrees (irrelevant but recorded).
    pub alpha_deg: f64,
    /// The paper's scale.
    pub scale: Scale,
    /// Fresh positions per σ_test and seed on which the initial and every learned policy are also tested
    /// (0: none; files written before it have none).
    #[serde(default)]
    pub fresh_positions: usize,
    /// Session settings that differ from the task's defaults (a partial `pi2grasp learn --config` table):
    /// `protocol.toml`'s, merged with this file's own `[learn]` (see `files::PROTOCOL_FILE`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub learn: Option<LearnConfig>,
}

impl ExperimentConfig for Config {
    fn check(&self) -> std::result::Result<(), ConfigError> {
        super::common::check_learn(&self.learn)?;
        if self.sigmas_cm.is_empty() || self.sigmas_cm.len() > 16 {
            return Err(ConfigError::range(
                "sigmas_cm",
                format!("{} entries", self.sigmas_cm.len()),
                "1 to 16 values",
            ));
        }
        for (i, s) in self.sigmas_cm.iter().enumerate() {
            check_sigma_cm(&format!("sigmas_cm[{i}]"), *s)?;
        }
        check_alpha_deg("alpha_deg", self.alpha_deg)?;
        if self.fresh_positions > MAX_FRESH {
            return Err(ConfigError::range(
                "fresh_positions",
                self.fresh_positions,
                "an integer in 0..=100000",
            ));
        }
        super::common::check_scale(&self.scale)
    }
}

impl Config {
    pub(crate) fn learn_config(&self, sigma_cm: f64, seed: u64) -> LearnConfig {
        LearnConfig {
            uncertainty: UncertaintySpec::gaussian(self.alpha_deg, sigma_cm, sigma_cm),
            ..self
                .scale
                .learn_config_from(self.learn.clone().unwrap_or_default(), seed)
        }
    }
}

csv_row! {
    /// One row of `table1.csv`.
    #[derive(Debug, Clone, Serialize, Deserialize)]
    pub struct TableRow {
        /// σ the policy was trained with, cm.
        pub sigma_train_cm: f64 => NonNeg,
        /// σ it was tested on, cm.
        pub sigma_test_cm: f64 => NonNeg,
        /// Success rate, mean over seeds.
        pub success_rate: f64 => Rate,
        /// Seeds.
        pub n_seeds: usize => Count,
        /// 95 % t-interval, low.
        pub ci95_low: f64 => RealOrNaN,
        /// 95 % t-interval, high.
        pub ci95_high: f64 => RealOrNaN,
        /// The paper's value (NaN if the cell is not in the paper).
        pub paper: f64 => RateOrNaN,
    }
}

csv_row! {
    /// One row of `table1_per_seed.csv`.
    #[derive(Debug, Clone, Serialize, Deserialize)]
    pub struct SeedRow {
        /// σ_train, cm.
        pub sigma_train_cm: f64 => NonNeg,
        /// σ_test, cm.
        pub sigma_test_cm: f64 => NonNeg,
        /// Seed.
        pub seed: u64 => Count,
        /// Test positions.
        pub trials: usize => Count,
        /// Success rate.
        pub success_rate: f64 => Rate,
        /// Faulted roll-outs.
        pub faults: usize => Count,
    }
}

csv_row! {
    /// One row of `table1_trials.csv`: one roll-out of a policy on a test position.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct TrialRow {
        /// `initial` (before learning) or `learned`.
        pub policy: String => Text,
        /// σ the policy was trained with, cm (NaN for the initial policy).
        pub sigma_train_cm: f64 => RealOrNaN,
        /// σ of the test distribution, cm.
        pub sigma_test_cm: f64 => NonNeg,
        /// Seed.
        pub seed: u64 => Count,
        /// `evaluation` (the E positions a session of σ_test evaluates on) or `fresh` (their own stream).
        pub positions: String => Text,
        /// Index of the position (the same positions for every policy of a seed and σ_test).
        pub index: usize => Count,
        /// The 3 mm verdict.
        pub success: bool => Bool,
        /// Held through the lift.
        pub lift: bool => Bool,
    }
}

/// Upper bound on `fresh_positions`.
const MAX_FRESH: usize = 100_000;

csv_row! {
    /// One row of `learning_curves.csv`.
    #[derive(Debug, Clone, Serialize, Deserialize)]
    pub struct CurveRow {
        /// σ, cm.
        pub sigma_cm: f64 => NonNeg,
        /// Seed.
        pub seed: u64 => Count,
        /// Updates applied.
        pub update: usize => Count,
        /// Evaluation success rate.
        pub success_rate: f64 => Rate,
    }
}

fn paper_value(train: f64, test: f64) -> f64 {
    PAPER
        .iter()
        .find(|p| p.0 == train && p.1 == test)
        .map_or(f64::NAN, |p| p.2)
}

pub(crate) fn run(ctx: &Ctx, config: &Config) -> Result<Vec<String>> {
    let n = config.sigmas_cm.len();
    let seeds = &ctx.opts.seeds;
    let tests_per_policy = config.scale.eval_positions + config.fresh_positions;
    ctx.progress.set_total(
        (config.scale.rollouts_per_session() as usize * n * seeds.len()
            + (n + 1) * n * seeds.len() * tests_per_policy) as u64,
    );
    let mut curves = Vec::new();
    let mut per_seed = Vec::new();
    let mut trials = Vec::new();
    let declared = Declared::of(sessions_of(config, &ctx.dir, seeds));
    for (i, &train) in config.sigmas_cm.iter().enumerate() {
        for &seed in seeds {
            let s = declared.obtain(ctx, &key(train, seed), &[])?;
            curves.extend(s.rows.iter().map(|r| CurveRow {
                sigma_cm: train,
                seed,
                update: r.update,
                success_rate: r.success_rate,
            }));
            // The initial policy is every σ_train's (the planned grasp's DMP): tested once per seed.
            let mut policies = vec![("learned", train, &s.learned)];
            if i == 0 {
                policies.push(("initial", f64::NAN, &s.initial));
            }
            for &test in &config.sigmas_cm {
                let tc = config.learn_config(test, seed);
                let scene = Scene::load(&tc.model).map_err(ExperimentError::SceneFile)?;
                let dist = tc.distribution()?;
                let fresh = positions(&dist, config.fresh_positions, seed, FRESH_STREAM);
                for &(policy, sigma_train_cm, p) in &policies {
                    let at_eval = GraspTask::new(
                        scene.clone(),
                        p.clone(),
                        Box::new(dist),
                        tc.eval_positions,
                        seed,
                    )?;
                    let out = evaluate(ctx, &at_eval)?;
                    if policy == "learned" {
                        per_seed.push(SeedRow {
                            sigma_train_cm: train,
                            sigma_test_cm: test,
                            seed,
                            trials: out.len(),
                            success_rate: out.iter().filter(|o| o.success).count() as f64
                                / out.len().max(1) as f64,
                            faults: out.iter().filter(|o| o.fault.is_some()).count(),
                        });
                    }
                    let at_fresh = evaluate(ctx, &task_for(&scene, p, dist, fresh.clone())?)?;
                    for (positions, out) in [("evaluation", out), ("fresh", at_fresh)] {
                        trials.extend(out.iter().enumerate().map(|(index, o)| TrialRow {
                            policy: policy.into(),
                            sigma_train_cm,
                            sigma_test_cm: test,
                            seed,
                            positions: positions.into(),
                            index,
                            success: o.success,
                            lift: o.lift,
                        }));
                    }
                }
            }
        }
    }
    let mut table = Vec::new();
    for &train in &config.sigmas_cm {
        for &test in &config.sigmas_cm {
            let v: Vec<f64> = per_seed
                .iter()
                .filter(|r| r.sigma_train_cm == train && r.sigma_test_cm == test)
                .map(|r| r.success_rate)
                .collect();
            let (m, lo, hi) = ci(&v);
            table.push(TableRow {
                sigma_train_cm: train,
                sigma_test_cm: test,
                success_rate: m,
                n_seeds: v.len(),
                ci95_low: lo,
                ci95_high: hi,
                paper: paper_value(train, test),
            });
        }
    }
    write_csv(&ctx.dir.join("table1_per_seed.csv"), &per_seed)?;
    write_csv(&ctx.dir.join("learning_curves.csv"), &curves)?;
    write_csv(&ctx.dir.join("table1.csv"), &table)?;
    write_csv(&ctx.dir.join("table1_trials.csv"), &trials)?;
    Ok(Vec::new())
}

/// The summary of a Table I folder, from `table1.csv`.
pub(crate) fn summary(dir: &Path) -> Result<Vec<String>> {
    let config = Resolved::<Config>::read(dir)?.config;
    let table: Vec<TableRow> = read_csv(&dir.join("table1.csv"))?;
    let n = config.sigmas_cm.len();
    let mut lines = vec![
        "# Table I: success rates, trained with σ_train (rows), tested with σ_test (columns); ours (paper)"
            .to_string(),
        String::new(),
    ];
    let header: Vec<String> = config.sigmas_cm.iter().map(|s| format!("{s} cm")).collect();
    lines.push(format!("| σ_train \\ σ_test | {} |", header.join(" | ")));
    lines.push(format!("|---|{}", "---|".repeat(n)));
    for &train in &config.sigmas_cm {
        let cells: Vec<String> = table
            .iter()
            .filter(|r| r.sigma_train_cm == train)
            .map(|r| {
                let p = if r.paper.is_nan() {
                    "—".into()
                } else {
                    format!("{:.2}", r.paper)
                };
                format!("{:.2} ({p})", r.success_rate)
            })
            .collect();
        lines.push(format!("| {train} cm | {} |", cells.join(" | ")));
    }
    lines.push(String::new());
    lines.push("Paper: training with high variance generalises to low variance, not vice versa; σ = 5 cm does not exceed 0.8.".into());
    let trials_path = dir.join("table1_trials.csv");
    if trials_path.is_file() {
        let trials: Vec<TrialRow> = read_csv(&trials_path)?;
        lines.extend(trials_table(&config, &trials));
    }
    Ok(lines)
}

/// The initial and the learned policies on the evaluation positions and on the fresh ones, pooled over
/// seeds: "evaluation / fresh" per σ_test.
fn trials_table(config: &Config, trials: &[TrialRow]) -> Vec<String> {
    let rate = |pick: &dyn Fn(&TrialRow) -> bool| -> Option<f64> {
        let v: Vec<bool> = trials
            .iter()
            .filter(|t| pick(t))
            .map(|t| t.success)
            .collect();
        (!v.is_empty()).then(|| v.iter().filter(|&&x| x).count() as f64 / v.len() as f64)
    };
    let count = |positions: &str| {
        trials
            .iter()
            .filter(|t| t.positions == positions && t.policy == "initial")
            .count()
            / config.sigmas_cm.len().max(1)
    };
    let mut lines = vec![
        String::new(),
        format!(
            "The initial policy (before learning; the same for every σ_train) beside the learned ones, pooled \
             over seeds: on the evaluation positions ({} per σ_test over the seeds, the paper's) / on fresh \
             positions ({} per σ_test over the seeds, their own stream; `table1_trials.csv`):",
            count("evaluation"),
            count("fresh")
        ),
        String::new(),
    ];
    let header: Vec<String> = config.sigmas_cm.iter().map(|s| format!("{s} cm")).collect();
    lines.push(format!("| policy \\ σ_test | {} |", header.join(" | ")));
    lines.push(format!("|---|{}", "---|".repeat(config.sigmas_cm.len())));
    let mut policies: Vec<(String, Option<f64>)> = vec![("initial".into(), None)];
    policies.extend(
        config
            .sigmas_cm
            .iter()
            .map(|&sg| (format!("trained at {sg} cm"), Some(sg))),
    );
    for (name, train) in policies {
        let cells: Vec<String> = config
            .sigmas_cm
            .iter()
            .map(|&test| {
                let at = |positions: &'static str| {
                    move |t: &TrialRow| {
                        t.sigma_test_cm == test
                            && t.positions == positions
                            && match train {
                                None => t.policy == "initial",
                                Some(sg) => t.policy == "learned" && t.sigma_train_cm == sg,
                            }
                    }
                };
                let show = |r: Option<f64>| r.map_or("—".to_string(), |r| format!("{r:.2}"));
                format!(
                    "{} / {}",
                    show(rate(&at("evaluation"))),
                    show(rate(&at("fresh")))
                )
            })
            .collect();
        lines.push(format!("| {name} | {} |", cells.join(" | ")));
    }
    lines
}

/// Redraws `table1.png` and `learning_curves.png` from the CSVs.
pub fn plot(dir: &Path) -> Result<()> {
    let table: Vec<TableRow> = read_csv(&dir.join("table1.csv"))?;
    let mut sigmas: Vec<f64> = Vec::new();
    for r in &table {
        if !sigmas.contains(&r.sigma_train_cm) {
            sigmas.push(r.sigma_train_cm);
        }
    }
    let names: Vec<String> = sigmas.iter().map(|s| format!("{s} cm")).collect();
    let cells: Vec<Vec<String>> = sigmas
        .iter()
        .map(|&train| {
            sigmas
                .iter()
                .map(|&test| {
                    table
                        .iter()
                        .find(|r| r.sigma_train_cm == train && r.sigma_test_cm == test)
                        .map_or("-".into(), |r| {
                            if r.paper.is_nan() {
                                format!("{:.2}", r.success_rate)
                            } else {
                                format!("{:.2} ({:.2})", r.success_rate, r.paper)
                            }
                        })
                })
                .collect()
        })
        .collect();
    let path = dir.join("table1.png");
    table_chart(
        &path,
        "Table I: success rate, ours (paper); rows train, columns test",
        "train \\ test",
        &names,
        &names,
        &cells,
        true,
    )
    .map_err(ExperimentError::Chart)?;
    let curves: Vec<CurveRow> = read_csv(&dir.join("learning_curves.csv"))?;
    let data: Vec<(String, u64, usize, f64)> = curves
        .iter()
        .map(|r| {
            (
                format!("sigma = {} cm", r.sigma_cm),
                r.seed,
                r.update,
                r.success_rate,
            )
        })
        .collect();
    let path = dir.join("learning_curves.png");
    super::curves::learning_curve_chart(
        &path,
        "Table I sessions: learning curves, circular sigma".into(),
        "success rate",
        super::curves::curve_lines(&data, false),
    )
}

/// The CSV files it writes, with their columns (what `pi2grasp plot` checks before it draws).
pub(crate) const CSVS: &[CsvSpec] = &[
    CsvSpec {
        file: "table1.csv",
        columns: TableRow::COLUMNS,
    },
    CsvSpec {
        file: "table1_per_seed.csv",
        columns: SeedRow::COLUMNS,
    },
    CsvSpec {
        file: "learning_curves.csv",
        columns: CurveRow::COLUMNS,
    },
    CsvSpec {
        file: "table1_trials.csv",
        columns: TrialRow::COLUMNS,
    },
];

/// This experiment in the registry's terms ([`super::registry`]).
pub(crate) const ABOUT: About = About {
    name: "table1",
    paper: "Table I",
    what: "training and testing with circular σ ∈ {0.5, 1, 5} cm",
    files: FILES,
    csv_specs: CSVS,
    plot,
    summary,
    claims: Some(Claims {
        ran: "table1_trials.csv",
        rows: claim::table1_rows,
    }),
};

/// The sessions a run with `seeds` into the experiment folder `dir` learns (`--emit-jobs`).
/// A session's folder name.
pub fn key(sigma_cm: f64, seed: u64) -> String {
    format!("sigma_{sigma_cm}_seed_{seed}")
}

/// The sessions, one per training σ and seed: what `run` learns and `--emit-jobs` lists.
pub(crate) fn sessions_of(c: &Config, _dir: &Path, seeds: &[u64]) -> Vec<(String, LearnConfig)> {
    let mut sessions = Vec::new();
    for &sigma in &c.sigmas_cm {
        for &seed in seeds {
            sessions.push((key(sigma, seed), c.learn_config(sigma, seed)));
        }
    }
    sessions
}

/// This experiment's rows of the README's summary table: each a claim of the paper (or of an experiment
/// beyond it) with our measurement, its test and the verdict ([`crate::experiments::claims::verdict`]).
pub(crate) mod claim {
    use crate::experiments::claims::*;
    use crate::experiments::common::{read_csv, Result};
    use std::path::Path;

    /// Table I at the widest test σ, from `table1_trials.csv`: per training σ the success rate on one kind of
    /// position (`evaluation`, the paper's n, or `fresh`), the initial policy's beside them, and the widest
    /// training σ against the narrowest, paired by position (a seed's policies meet the same positions).
    struct Table1 {
        sigmas: Vec<f64>,
        /// Per training σ, the rate on the positions.
        rates: Vec<f64>,
        /// The initial policy's rate on the same positions.
        initial: f64,
        /// Narrowest (first) against widest (second) training σ: pooled over seeds, and per seed.
        pooled: Paired,
        by_seed: Clustered,
        /// Positions per seed.
        per_seed: usize,
    }

    impl Table1 {
        /// `None` when the folder has no trials on `positions` (e.g. `fresh_positions = 0`).
        fn read(dir: &Path, positions: &str) -> Result<Option<Table1>> {
            use crate::experiments::table1::TrialRow;
            let all: Vec<TrialRow> = read_csv(&dir.join("table1_trials.csv"))?;
            let Some(hi) = all.iter().map(|r| r.sigma_test_cm).max_by(f64::total_cmp) else {
                return Ok(None);
            };
            let rows: Vec<&TrialRow> = all
                .iter()
                .filter(|r| r.positions == positions && r.sigma_test_cm == hi)
                .collect();
            if rows.is_empty() {
                return Ok(None);
            }
            let mut sigmas: Vec<f64> = rows
                .iter()
                .filter(|r| r.policy == "learned")
                .map(|r| r.sigma_train_cm)
                .collect();
            sigmas.sort_by(f64::total_cmp);
            sigmas.dedup();
            let rate = |pick: &dyn Fn(&TrialRow) -> bool| {
                let v: Vec<bool> = rows.iter().filter(|r| pick(r)).map(|r| r.success).collect();
                v.iter().filter(|&&x| x).count() as f64 / v.len().max(1) as f64
            };
            let trained =
                |sigma: f64| move |r: &TrialRow| r.policy == "learned" && r.sigma_train_cm == sigma;
            let rates = sigmas.iter().map(|&sg| rate(&trained(sg))).collect();
            let initial = rate(&|r: &TrialRow| r.policy == "initial");
            let (lo, wide) = (sigmas[0], sigmas[sigmas.len() - 1]);
            let owned: Vec<TrialRow> = rows.into_iter().cloned().collect();
            let groups = pairs_by_cluster(
                &owned,
                trained(lo),
                trained(wide),
                |t| t.seed,
                |t| t.index,
                |t| t.success,
            );
            let per_seed = groups.first().map_or(0, Vec::len);
            Ok(Some(Table1 {
                sigmas,
                rates,
                initial,
                pooled: Paired::of(&groups.concat()),
                by_seed: Clustered::of(&groups),
                per_seed,
            }))
        }

        fn read_required(dir: &Path, positions: &str) -> Result<Table1> {
            let path = dir.join("table1_trials.csv");
            Self::read(dir, positions)?.ok_or_else(|| {
                crate::experiments::common::ExperimentError::BadResult {
                    message: format!("no trials on {positions} positions at the widest test σ"),
                    path,
                }
            })
        }

        /// The claim's row on these positions: the ordering, the test (the seeds' verdict, pooled beside it).
        fn row(&self, hi: f64, what: &str) -> [String; 5] {
            let (lo, wide) = (self.sigmas[0], self.sigmas[self.sigmas.len() - 1]);
            [
                format!("Table I: at test σ {hi} cm, training with more variance generalises better ({what})"),
                "0.40 < 0.60 < 0.80 (train σ 0.5 / 1 / 5 cm)".into(),
                format!(
                    "{} (before learning {:.2}; {} positions per seed)",
                    ordering_text(&self.rates),
                    self.initial,
                    self.per_seed
                ),
                format!(
                    "train {wide} against train {lo} cm at test {hi} cm, paired by position: {}; {}",
                    self.pooled.text(&format!("{lo} cm"), &format!("{wide} cm")),
                    self.by_seed.text("seed")
                ),
                verdict(self.by_seed.p, self.pooled.h()).into(),
            ]
        }
    }

    /// Table I's column at the widest test σ on the evaluation positions, ordered by training σ with its ties
    /// ("0.87 = 0.87 < 0.92"), and the p of its verdict (the seeds' paired t).
    pub(crate) fn table1_column(dir: &Path) -> Result<(String, String)> {
        let t = Table1::read_required(dir, "evaluation")?;
        Ok((ordering_text(&t.rates), p_text(t.by_seed.p)))
    }

    /// Table I: the ordering at the widest test σ (trained wide against trained narrow) on the paper's
    /// evaluation positions and on fresh ones, and the level of the widest diagonal cell.
    pub(crate) fn table1_rows(dir: &Path) -> Result<Vec<[String; 5]>> {
        use crate::experiments::table1::SeedRow;
        let t = Table1::read_required(dir, "evaluation")?;
        let hi = t.sigmas[t.sigmas.len() - 1];
        let mut rows = vec![t.row(hi, "the paper's evaluation positions")];
        if let Some(f) = Table1::read(dir, "fresh")? {
            rows.push(f.row(hi, "fresh positions"));
        }
        // The diagonal's widest cell at the paper's n, pooled over seeds.
        let cells: Vec<SeedRow> = read_csv(&dir.join("table1_per_seed.csv"))?;
        let (k, n) = cells
            .iter()
            .filter(|r| r.sigma_train_cm == hi && r.sigma_test_cm == hi)
            .fold((0, 0), |(k, n), r| {
                (
                    k + (r.success_rate * r.trials as f64).round() as u64,
                    n + r.trials as u64,
                )
            });
        rows.push([
            format!("Table I: trained and tested at σ {hi} cm"),
            "0.80 (\"does not go above 0.8\")".into(),
            format!("{:.2}", k as f64 / n.max(1) as f64),
            "level".into(),
            level_word(k, n, 0.80, PAPER_EVAL_N),
        ]);
        Ok(rows)
    }
}
