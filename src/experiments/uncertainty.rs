//! # Beyond the paper: uncertainty that is not one Gaussian
//!
//! The paper models state-estimation uncertainty as one 2-D Gaussian and notes that "in principle, any
//! (multi-modal) distribution can be used" (Stulp et al. 2011, Sec. IV). This experiment takes it at its
//! word. Each case of `experiments/uncertainty.toml` names an object and a distribution of its pose (an
//! `[uncertainty]` table: [`crate::grasp::UncertaintySpec`]), for instance two pose hypotheses 8 cm apart,
//! position plus yaw for the T-shape, or a uniform rectangle. For every case and seed, two sessions learn:
//! - `true`: on the case's distribution;
//! - `gaussian`: on the single rotated Gaussian with the same position covariance (and no yaw), the model a
//!   learner that assumes the paper's distribution would use.
//!
//! Then the initial policy and both learned policies are evaluated on the same `fresh_positions` new draws
//! from the case's true distribution. This answers "does learning for the true shape of the uncertainty
//! pay?".
//!
//! Writes:
//! - `learning_curves.csv` (`case,trained_on,seed,update,rollouts,success_rate,lift_success_rate`);
//! - `results.csv` (`case,kind,seed,policy,trials,success_rate,lift_success_rate`, policy ∈ `initial`,
//!   `gaussian`, `true`);
//! - `positions.csv` (`case,seed,policy,index,dx_cm,dy_cm,yaw_deg,success`): every fresh draw and its
//!   verdict;
//! - `scatter.png`: per case (rows) and policy (columns), the fresh draws, green where the grasp succeeds and
//!   red where it fails;
//! - `learning_curves.png`: one panel per case, learning on the true distribution vs on the Gaussian.

use super::experiment::{About, Claims};
use crate::report::validate::CsvSpec;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::planner::search::PlannerConfig;

use crate::config::ConfigError;

use super::common::{read_csv, write_csv, Ctx, ExperimentConfig, ExperimentError, Result, Scale};
use super::curves::{curve_lines, success_panel};
use super::record::Resolved;
use super::sessions::Declared;
use super::sessions::{evaluate, positions, session_scene, task_for, SessionResult};
use crate::charts::{scatter_grid, stacked_line_charts, LinePanel, ScatterPanel};
use crate::grasp::UncertaintySpec;
use crate::session::LearnConfig;
use crate::stats::{mean, paired_t_test};

/// The files this experiment writes.
pub(crate) const FILES: &[&str] = &[
    "learning_curves.csv",
    "learning_curves.png",
    "results.csv",
    "positions.csv",
    "scatter.png",
];

use super::sessions::FRESH_STREAM;

/// The policies compared on each case.
const POLICIES: [&str; 3] = ["initial", "gaussian", "true"];

/// One distribution to learn for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Its label (a session folder name part: letters, digits, `-`, `_`).
    pub name: String,
    /// The object (`cylinder`, `h-shape`, `t-shape` or an MJCF path), as `learn --object` takes it.
    pub object: String,
    /// The distribution of the object's pose.
    pub uncertainty: UncertaintySpec,
}

/// `experiments/uncertainty.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// The cases.
    pub cases: Vec<Case>,
    /// New draws from each true distribution on which the three policies are evaluated.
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
        if self.cases.is_empty() || self.cases.len() > 16 {
            return Err(ConfigError::range(
                "cases",
                format!("{} entries", self.cases.len()),
                "1 to 16 cases",
            ));
        }
        for c in &self.cases {
            super::common::check_label("cases.name", &c.name)?;
            let case = format!("cases ({})", c.name);
            c.uncertainty.check().map_err(|e| e.under(&case))?;
            c.uncertainty
                .matched_gaussian()
                .map_err(|e| ConfigError::rule(format!("{case}: its matched Gaussian: {e}")))?;
            crate::scene::objects::resolve_object(&c.object)
                .map_err(|e| ConfigError::rule(e.to_string()).within(format!("{case}.object")))?;
        }
        super::common::check_counts(&[("fresh_positions", self.fresh_positions)], 1..=100_000)?;
        super::common::check_scale(&self.scale)
    }
}

impl Config {
    /// The session for `case` with `seed`, learning on the true distribution (`gaussian = false`) or on its
    /// moment-matched Gaussian.
    /// An object other than the cylinder learns from the first grasp of its plan in experiment folder `dir`
    /// ([`super::plans`]); the cylinder from its hand-made grasp, as Fig. 3.
    pub fn learn_config(
        &self,
        dir: &Path,
        case: &Case,
        gaussian: bool,
        seed: u64,
    ) -> Result<LearnConfig> {
        let mut c = LearnConfig {
            object: case.object.clone(),
            ..self
                .scale
                .learn_config_from(self.learn.clone().unwrap_or_default(), seed)
        };
        if plans_object(&case.object) {
            c.grasp = Some(super::plans::grasp_file(dir, &case.object));
            c.grasp_rank = Some(1);
        }
        if gaussian {
            let g = case.uncertainty.matched_gaussian()?;
            c.uncertainty = UncertaintySpec::gaussian(
                g.alpha.to_degrees(),
                g.sigma_major * 100.0,
                g.sigma_minor * 100.0,
            );
        } else {
            c.uncertainty = case.uncertainty.clone();
        }
        Ok(c)
    }

    /// Roll-outs of the whole experiment with `n_seeds` seeds (for progress).
    pub fn cost(&self, n_seeds: usize) -> u64 {
        (self.cases.len() * n_seeds) as u64
            * (2 * self.scale.rollouts_per_session() + 3 * self.fresh_positions as u64)
    }
}

/// Whether a case's object learns from a planned grasp (every object but the cylinder, whose sessions use
/// the hand-made grasp of the paper's scene).
pub(crate) fn plans_object(object: &str) -> bool {
    object != "cylinder"
}

/// A session's folder name.
pub fn key(case: &str, trained_on: &str, seed: u64) -> String {
    format!("{case}_{trained_on}_seed_{seed}")
}

csv_row! {
    /// One row of `learning_curves.csv`.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct CurveCsvRow {
        /// The case.
        pub case: String => Text,
        /// `true` or `gaussian`.
        pub trained_on: String => Text,
        /// Seed.
        pub seed: u64 => Count,
        /// Updates applied.
        pub update: usize => Count,
        /// Cumulative exploration roll-outs.
        pub rollouts: usize => Count,
        /// Noise-free evaluation success rate on the session's E positions (drawn from what it trains on).
        pub success_rate: f64 => Rate,
        /// Evaluation: object held through the lift.
        pub lift_success_rate: f64 => Rate,
    }
}

csv_row! {
    /// One row of `results.csv`.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct ResultRow {
        /// The case.
        pub case: String => Text,
        /// Its distribution's kind.
        pub kind: String => Text,
        /// Seed.
        pub seed: u64 => Count,
        /// `initial`, `gaussian` (learned on the matched Gaussian) or `true` (learned on the case's distribution).
        pub policy: String => Text,
        /// Fresh draws from the true distribution.
        pub trials: usize => Count,
        /// Success rate (3 mm criterion).
        pub success_rate: f64 => Rate,
        /// Lift success rate.
        pub lift_success_rate: f64 => Rate,
    }
}

csv_row! {
    /// One row of `positions.csv`.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct PositionRow {
        /// The case.
        pub case: String => Text,
        /// Seed.
        pub seed: u64 => Count,
        /// The policy (as in `results.csv`).
        pub policy: String => Text,
        /// Index of the draw.
        pub index: usize => Count,
        /// Offset along world x, cm.
        pub dx_cm: f64 => Real,
        /// Offset along world y, cm.
        pub dy_cm: f64 => Real,
        /// Yaw offset, degrees.
        pub yaw_deg: f64 => Real,
        /// The 3 mm verdict.
        pub success: bool => Bool,
    }
}

pub(crate) fn run(ctx: &Ctx, config: &Config) -> Result<Vec<String>> {
    let seeds = &ctx.opts.seeds;
    ctx.progress.set_total(config.cost(seeds.len()));
    let mut curves = Vec::new();
    let mut results = Vec::new();
    let mut draws = Vec::new();
    let declared = Declared::of(sessions_of(config, &ctx.dir, seeds));
    for case in &config.cases {
        if plans_object(&case.object) {
            ctx.progress.note(&format!("planning {}", case.object));
            super::plans::ensure_plan(&ctx.dir, &case.object, &PlannerConfig::default())?;
        }
        let built = case.uncertainty.build()?;
        for &seed in seeds {
            let mut learned: Vec<(&str, SessionResult)> = Vec::new();
            for trained_on in ["gaussian", "true"] {
                let s = declared.obtain(ctx, &key(&case.name, trained_on, seed), &[])?;
                curves.extend(s.rows.iter().map(|r| CurveCsvRow {
                    case: case.name.clone(),
                    trained_on: trained_on.into(),
                    seed,
                    update: r.update,
                    rollouts: r.rollouts,
                    success_rate: r.success_rate,
                    lift_success_rate: r.lift_success_rate,
                }));
                learned.push((trained_on, s));
            }
            let offsets = positions(
                built.distribution.as_ref(),
                config.fresh_positions,
                seed,
                FRESH_STREAM,
            );
            let scene = session_scene(&learned[1].1.config)?;
            let policies = [
                ("initial", &learned[1].1.initial),
                ("gaussian", &learned[0].1.learned),
                ("true", &learned[1].1.learned),
            ];
            for (name, policy) in policies {
                ctx.progress.note(&format!(
                    "{} on fresh draws, policy {name}, seed {seed}",
                    case.name
                ));
                let dist = case.uncertainty.build()?.distribution;
                let out = evaluate(ctx, &task_for(&scene, policy, dist, offsets.clone())?)?;
                let (success_rate, lift_success_rate) = super::sessions::rates(&out);
                results.push(ResultRow {
                    case: case.name.clone(),
                    kind: case.uncertainty.kind().into(),
                    seed,
                    policy: name.into(),
                    trials: out.len(),
                    success_rate,
                    lift_success_rate,
                });
                draws.extend(
                    offsets
                        .iter()
                        .zip(&out)
                        .enumerate()
                        .map(|(i, (o, r))| PositionRow {
                            case: case.name.clone(),
                            seed,
                            policy: name.into(),
                            index: i,
                            dx_cm: o.dx * 100.0,
                            dy_cm: o.dy * 100.0,
                            yaw_deg: o.yaw.to_degrees(),
                            success: r.success,
                        }),
                );
            }
        }
    }
    write_csv(&ctx.dir.join("learning_curves.csv"), &curves)?;
    write_csv(&ctx.dir.join("results.csv"), &results)?;
    write_csv(&ctx.dir.join("positions.csv"), &draws)?;
    Ok(Vec::new())
}

/// The summary of an uncertainty folder, from `results.csv` and `positions.csv`.
pub(crate) fn summary_from(dir: &Path) -> Result<Vec<String>> {
    let resolved = Resolved::<Config>::read(dir)?;
    let results: Vec<ResultRow> = read_csv(&dir.join("results.csv"))?;
    let draws: Vec<PositionRow> = read_csv(&dir.join("positions.csv"))?;
    let mut lines = summary(&resolved.config, &resolved.seeds, &results);
    // Both learned policies meet the same draws (seed, index): McNemar on those pairs, pooled over seeds,
    // Holm-corrected over the cases.
    let tests: Vec<(&str, (u64, u64, f64))> = resolved
        .config
        .cases
        .iter()
        .map(|case| {
            let of = |policy: &str| -> Vec<&PositionRow> {
                draws
                    .iter()
                    .filter(|d| d.case == case.name && d.policy == policy)
                    .collect()
            };
            let gaussian = of("gaussian");
            let pairs = of("true").into_iter().filter_map(|t| {
                gaussian
                    .iter()
                    .find(|g| g.seed == t.seed && g.index == t.index)
                    .map(|g| (t.success, g.success))
            });
            (case.name.as_str(), crate::stats::mcnemar(pairs))
        })
        .collect();
    let holm = crate::stats::holm(&tests.iter().map(|t| t.1 .2).collect::<Vec<_>>());
    lines.push(String::new());
    lines.push(
        "Paired on the draws (the same fresh positions for both learned policies, pooled over seeds): McNemar, exact, \
         Holm-corrected over the cases."
            .into(),
    );
    lines.push(String::new());
    lines.push("| case | only learned on true succeeds | only learned on Gaussian succeeds | McNemar p | Holm p |".into());
    lines.push("|---|---|---|---|---|".into());
    for ((name, (b, c, p)), h) in tests.iter().zip(&holm) {
        lines.push(format!(
            "| {name} | {b} | {c} | {} | {} |",
            p_short(*p),
            p_short(*h)
        ));
    }
    Ok(lines)
}

/// `0.012`, or `< 0.001`.
pub(crate) fn p_short(p: f64) -> String {
    if p < 0.001 {
        "< 0.001".into()
    } else {
        format!("{p:.3}")
    }
}

fn summary(config: &Config, seeds: &[u64], rows: &[ResultRow]) -> Vec<String> {
    let mut lines = vec![
        "# Uncertainty that is not one Gaussian".to_string(),
        String::new(),
        format!(
            "Each policy on the same {} fresh draws per seed from the case's true distribution; seeds {:?}; \
             K = {}, {} updates, E = {}. `gaussian`: learned on the single Gaussian with the same position \
             covariance (no yaw); `true`: learned on the case's distribution. Paired t-test of true − \
             gaussian over seeds.",
            config.fresh_positions,
            seeds,
            config.scale.rollouts,
            config.scale.updates,
            config.scale.eval_positions
        ),
        String::new(),
        "| case | object | kind | matched Gaussian | initial | learned on Gaussian | learned on true | \
         true − Gaussian | paired p |"
            .into(),
        "|---|---|---|---|---|---|---|---|---|".into(),
    ];
    for case in &config.cases {
        let per = |policy: &str| -> Vec<f64> {
            let mut v: Vec<(u64, f64)> = rows
                .iter()
                .filter(|r| r.case == case.name && r.policy == policy)
                .map(|r| (r.seed, r.success_rate))
                .collect();
            v.sort_by_key(|x| x.0);
            v.into_iter().map(|x| x.1).collect()
        };
        let (init, gauss, truth) = (per("initial"), per("gaussian"), per("true"));
        let test = paired_t_test(&truth, &gauss);
        let matched = case.uncertainty.matched_gaussian().map_or_else(
            |e| e.to_string(),
            |g| {
                format!(
                    "α {:.1}°, σ {:.2} × {:.2} cm",
                    g.alpha.to_degrees(),
                    g.sigma_major * 100.0,
                    g.sigma_minor * 100.0
                )
            },
        );
        let show = |v: &[f64]| {
            format!(
                "{:.2} ({})",
                mean(v),
                v.iter()
                    .map(|x| format!("{x:.2}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        lines.push(format!(
            "| {} | {} | {} | {matched} | {} | {} | {} | {:+.3} | {} |",
            case.name,
            case.object,
            case.uncertainty.kind(),
            show(&init),
            show(&gauss),
            show(&truth),
            mean(&truth) - mean(&gauss),
            if test.p.is_nan() {
                "—".to_string()
            } else {
                format!("{:.3}", test.p)
            }
        ));
    }
    lines
}

/// Redraws `scatter.png` and `learning_curves.png` from the CSVs.
pub fn plot(dir: &Path) -> Result<()> {
    let draws: Vec<PositionRow> = read_csv(&dir.join("positions.csv"))?;
    let mut cases: Vec<String> = Vec::new();
    for d in &draws {
        if !cases.contains(&d.case) {
            cases.push(d.case.clone());
        }
    }
    let mut panels = Vec::new();
    for case in &cases {
        for policy in POLICIES {
            let pts: Vec<&PositionRow> = draws
                .iter()
                .filter(|d| &d.case == case && d.policy == policy)
                .collect();
            let ok = pts.iter().filter(|d| d.success).count();
            panels.push(ScatterPanel {
                title: format!("{case}: {policy}"),
                x_label: "object offset x (cm)".into(),
                y_label: "object offset y (cm)".into(),
                points: pts
                    .iter()
                    .map(|d| (d.dx_cm, d.dy_cm, if d.success { 2 } else { 0 }))
                    .collect(),
                note: format!("success {ok}/{} (green), failure red", pts.len()),
            });
        }
    }
    let path = dir.join("scatter.png");
    scatter_grid(&path, &panels, POLICIES.len()).map_err(ExperimentError::Chart)?;

    let rows: Vec<CurveCsvRow> = read_csv(&dir.join("learning_curves.csv"))?;
    let panels: Vec<LinePanel> = cases
        .iter()
        .map(|case| {
            let data: Vec<(String, u64, usize, f64)> = rows
                .iter()
                .filter(|r| &r.case == case)
                .map(|r| {
                    (
                        format!("trained on {}", r.trained_on),
                        r.seed,
                        r.update,
                        r.success_rate,
                    )
                })
                .collect();
            success_panel(
                format!("{case}: success on the session's own evaluation draws"),
                "PI2 update",
                "success rate",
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
        file: "results.csv",
        columns: ResultRow::COLUMNS,
    },
    CsvSpec {
        file: "positions.csv",
        columns: PositionRow::COLUMNS,
    },
];

/// This experiment in the registry's terms ([`super::registry`]).
pub(crate) const ABOUT: About = About {
    name: "uncertainty",
    paper: "beyond",
    what:
        "learning for a Gaussian mixture, position + yaw, a uniform rectangle vs for one Gaussian",
    files: FILES,
    csv_specs: CSVS,
    plot,
    summary: summary_from,
    claims: Some(Claims {
        ran: "positions.csv",
        rows: |d| Ok(vec![claim::uncertainty_row(d)?]),
    }),
};

/// The sessions a run with `seeds` into the experiment folder `dir` learns (`--emit-jobs`).
pub(crate) fn sessions_of(c: &Config, dir: &Path, seeds: &[u64]) -> Vec<(String, LearnConfig)> {
    let mut sessions = Vec::new();
    for case in &c.cases {
        for &seed in seeds {
            for (trained_on, gaussian) in [("gaussian", true), ("true", false)] {
                // The matched Gaussian was checked when the file was read.
                if let Ok(config) = c.learn_config(dir, case, gaussian, seed) {
                    sessions.push((key(&case.name, trained_on, seed), config));
                }
            }
        }
    }
    sessions
}

/// The objects whose grasps are planned before the sessions learn.
pub(crate) fn planned_objects(config: &Config) -> Vec<(String, PlannerConfig)> {
    config
        .cases
        .iter()
        .filter(|case| plans_object(&case.object))
        .map(|case| (case.object.clone(), PlannerConfig::default()))
        .collect()
}

/// This experiment's rows of the README's summary table: each a claim of the paper (or of an experiment
/// beyond it) with our measurement, its test and the verdict ([`crate::experiments::claims::verdict`]).
pub(crate) mod claim {
    use crate::experiments::claims::*;
    use crate::experiments::common::{read_csv, Result};
    use crate::stats::holm;
    use std::path::Path;

    /// Beyond the paper: learning for the true uncertainty against learning for one Gaussian, on the same
    /// fresh draws (McNemar, Holm over the cases).
    pub(crate) fn uncertainty_row(dir: &Path) -> Result<[String; 5]> {
        use crate::experiments::uncertainty::PositionRow;
        let rows: Vec<PositionRow> = read_csv(&dir.join("positions.csv"))?;
        let mut cases: Vec<&str> = Vec::new();
        for r in &rows {
            if !cases.contains(&r.case.as_str()) {
                cases.push(&r.case);
            }
        }
        let tests: Vec<(&str, Paired, Clustered)> = cases
            .iter()
            .map(|&c| {
                let of = |policy: &'static str| {
                    rows.iter()
                        .filter(move |r| r.case == c && r.policy == policy)
                };
                let pairs: Vec<(bool, bool)> = of("gaussian")
                    .filter_map(|g| {
                        of("true")
                            .find(|t| t.seed == g.seed && t.index == g.index)
                            .map(|t| (g.success, t.success))
                    })
                    .collect();
                let mut seeds: Vec<u64> = rows.iter().map(|r| r.seed).collect();
                seeds.sort_unstable();
                seeds.dedup();
                let by_seed: Vec<Vec<(bool, bool)>> = seeds
                    .iter()
                    .map(|&s| {
                        of("gaussian")
                            .filter(|g| g.seed == s)
                            .filter_map(|g| {
                                of("true")
                                    .find(|t| t.seed == s && t.index == g.index)
                                    .map(|t| (g.success, t.success))
                            })
                            .collect()
                    })
                    .collect();
                (c, Paired::of(&pairs), Clustered::of(&by_seed))
            })
            .collect();
        let holm_p = holm(&tests.iter().map(|x| x.1.p).collect::<Vec<_>>());
        Ok([
            "Beyond: learning for the true uncertainty vs for one Gaussian (true / Gaussian)"
                .into(),
            "—".into(),
            tests
                .iter()
                .map(|(c, t, _)| format!("{c} {:.2} / {:.2}", t.after, t.before))
                .collect::<Vec<_>>()
                .join(", "),
            format!(
                "McNemar on the same draws, Holm over {}: {}",
                tests.len(),
                tests
                    .iter()
                    .zip(&holm_p)
                    .map(|((c, t, k), p)| {
                        format!(
                            "{c} h = {:+.2}, Holm {}, {}",
                            t.h(),
                            p_text(*p),
                            k.text("seed")
                        )
                    })
                    .collect::<Vec<_>>()
                    .join("; ")
            ),
            tests
                .iter()
                .zip(&holm_p)
                .map(|((c, t, k), &p)| {
                    // Pooled over seeds the draws share three policies per side: the seeds' test must agree.
                    let word = if p >= LEVEL {
                        "no significant difference"
                    } else if k.p >= LEVEL {
                        "no significant difference by seed (pooled draws differ)"
                    } else if t.after > t.before {
                        "true better"
                    } else {
                        "Gaussian better"
                    };
                    format!("{c}: {word}")
                })
                .collect::<Vec<_>>()
                .join("; "),
        ])
    }
}
