//! # Fig. 3: learning curves for four orientations of the uncertainty
//!
//! Stulp et al. 2011, Sec. V-A/B, Fig. 3: one PI² session per α ∈ {0, 45, 90, 135}° with σ 5 × 0.5 cm,
//! K = 20, E = 20, 30 updates; the noise-free evaluation success rate after every update, and its average
//! over α (the thick dashed line). Paper: initially 0.75–0.85, 1.0 for every α within 25 updates. With
//! several seeds each curve is the mean over seeds with a 95 % t-interval band.
//!
//! Writes `learning_curves.csv` (`alpha_deg,seed,update,rollouts,success_rate,…`) and
//! `learning_curves.png`; the sessions live in `sessions/alpha_<α>_seed_<seed>/`. Each session's success is
//! measured on its E evaluation positions, drawn once (the paper's protocol), so it also depends on how hard
//! those 20 draws happen to be; `fresh.csv` (`alpha_deg,seed,policy,trials,success_rate,lift_success_rate`)
//! therefore also evaluates the initial and the learned policy on `fresh_positions` new draws from the same
//! distribution, an estimate of the success rate over the distribution itself, and `fresh_trials.csv`
//! (`alpha_deg,seed,policy,index,dx_cm,dy_cm,success,lift,fault`) holds each of those roll-outs, so that the
//! two policies are compared pair by pair on the same draws. `summary.md` also lists, per
//! session, where the learned policy misses on its evaluation positions (from the session's `evaluation.csv`),
//! in σ along and across the major axis.

use super::experiment::{About, Claims, Experiment};
use super::sessions::SessionList;
use crate::report::validate::CsvSpec;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::common::{read_csv, write_csv, Ctx, ExperimentError, Result};
use super::curves::{curve_lines, learning_curve_chart};
use super::record::Resolved;
use super::sessions::{evaluate, positions, session_scene, task_for};
use crate::session::{EvaluationRow, LearnConfig};

/// The files Fig. 3 writes.
pub(crate) const FILES: &[&str] = &[
    "learning_curves.csv",
    "learning_curves.png",
    "fresh.csv",
    "fresh_trials.csv",
    super::panels::FILE,
];

use super::sessions::FRESH_STREAM;

pub use super::protocol::{key, Config};
use super::protocol::{protocol_sessions, sessions, AlphaSession};

csv_row! {
    /// One row of `learning_curves.csv`.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct CurveCsvRow {
        /// α, degrees.
        pub alpha_deg: f64 => Real,
        /// Seed.
        pub seed: u64 => Count,
        /// Updates applied.
        pub update: usize => Count,
        /// Cumulative exploration roll-outs.
        pub rollouts: usize => Count,
        /// Noise-free evaluation success rate.
        pub success_rate: f64 => Rate,
        /// Evaluation: object held through the lift.
        pub lift_success_rate: f64 => Rate,
        /// Exploration success rate of the update.
        pub exploration_success_rate: Option<f64> => OptRate,
        /// Faulted roll-outs of the update.
        pub faulted_rollouts: usize => Count,
    }
}

csv_row! {
    /// One row of `fresh.csv`.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct FreshRow {
        /// α, degrees.
        pub alpha_deg: f64 => Real,
        /// Seed.
        pub seed: u64 => Count,
        /// `initial` or `learned`.
        pub policy: String => Text,
        /// Positions.
        pub trials: usize => Count,
        /// Success rate (3 mm criterion).
        pub success_rate: f64 => Rate,
        /// Lift success rate.
        pub lift_success_rate: f64 => Rate,
    }
}

csv_row! {
    /// One row of `fresh_trials.csv`: one roll-out of a session's initial or learned policy on a fresh draw.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct FreshTrialRow {
        /// α, degrees.
        pub alpha_deg: f64 => Real,
        /// Seed.
        pub seed: u64 => Count,
        /// `initial` or `learned`.
        pub policy: String => Text,
        /// Index of the fresh draw (the same draws for both policies of a session).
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

/// The initial and learned policy of every session on `n` fresh positions: a row per session and policy,
/// and a row per roll-out.
fn fresh(
    ctx: &Ctx,
    sessions: &[AlphaSession],
    n: usize,
) -> Result<(Vec<FreshRow>, Vec<FreshTrialRow>)> {
    let mut rows = Vec::new();
    let mut trials = Vec::new();
    for s in sessions {
        let c = &s.session.config;
        let dist = c.distribution()?;
        let offsets = positions(&dist, n, s.seed, FRESH_STREAM);
        let scene = session_scene(c)?;
        for (name, policy) in [
            ("initial", &s.session.initial),
            ("learned", &s.session.learned),
        ] {
            ctx.progress.note(&format!(
                "fresh positions, α {} seed {} {name}",
                s.alpha_deg, s.seed
            ));
            let out = evaluate(ctx, &task_for(&scene, policy, dist, offsets.clone())?)?;
            trials.extend(offsets.iter().zip(&out).enumerate().map(|(index, (o, t))| {
                FreshTrialRow {
                    alpha_deg: s.alpha_deg,
                    seed: s.seed,
                    policy: name.into(),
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
                alpha_deg: s.alpha_deg,
                seed: s.seed,
                policy: name.into(),
                trials: out.len(),
                success_rate,
                lift_success_rate,
            });
        }
    }
    Ok((rows, trials))
}

pub(crate) fn run(ctx: &Ctx, config: &Config) -> Result<Vec<String>> {
    let n_sessions = config.alphas_deg.len() * ctx.opts.seeds.len();
    ctx.progress.set_total(
        config.cost(ctx.opts.seeds.len()) + (2 * config.fresh_positions * n_sessions) as u64,
    );
    let sessions = sessions(ctx, config, None)?;
    let (fresh_rows, fresh_trials) = fresh(ctx, &sessions, config.fresh_positions)?;
    write_csv(&ctx.dir.join("fresh.csv"), &fresh_rows)?;
    write_csv(&ctx.dir.join("fresh_trials.csv"), &fresh_trials)?;
    let rows: Vec<CurveCsvRow> = sessions
        .iter()
        .flat_map(|s| {
            s.session.rows.iter().map(move |r| CurveCsvRow {
                alpha_deg: s.alpha_deg,
                seed: s.seed,
                update: r.update,
                rollouts: r.rollouts,
                success_rate: r.success_rate,
                lift_success_rate: r.lift_success_rate,
                exploration_success_rate: r.exploration_success_rate,
                faulted_rollouts: r.faulted_rollouts,
            })
        })
        .collect();
    write_csv(&ctx.dir.join("learning_curves.csv"), &rows)?;
    let mut notes = Vec::new();
    if let Some(s) = sessions
        .iter()
        .find(|s| s.alpha_deg == 45.0)
        .or(sessions.first())
    {
        let shown = super::panels::Shown {
            label: format!("α = {}°, seed {}", s.alpha_deg, s.seed),
            session: &s.session,
            at_sigma: vec![1.0, -1.0],
        };
        let title = format!("Fig. 3, α = {}°: initial vs learned policy", s.alpha_deg);
        notes.push(super::panels::draw(&ctx.dir, &title, &[shown]));
    }
    Ok(notes)
}

/// The summary of a Fig. 3 folder (`fig3` or `fig3_literal`), from `learning_curves.csv`, `fresh.csv` and
/// the sessions' `evaluation.csv`.
pub(crate) fn summary(dir: &Path) -> Result<Vec<String>> {
    let resolved: Resolved<Config> = Resolved::read(dir)?;
    let config = &resolved.config;
    let rows: Vec<CurveCsvRow> = read_csv(&dir.join("learning_curves.csv"))?;
    let fresh_rows: Vec<FreshRow> = read_csv(&dir.join("fresh.csv"))?;
    let mut keys: Vec<(f64, u64)> = Vec::new();
    for r in &rows {
        if !keys.contains(&(r.alpha_deg, r.seed)) {
            keys.push((r.alpha_deg, r.seed));
        }
    }
    let curve_of = |alpha: f64, seed: u64| -> Vec<&CurveCsvRow> {
        rows.iter()
            .filter(|r| r.alpha_deg == alpha && r.seed == seed)
            .collect()
    };
    let mut lines = vec![
        "# Fig. 3: learning curves, σ 5 × 0.5 cm".to_string(),
        String::new(),
        format!(
            "| α (°) | initial success | final success | first update at 1.0 | per seed, initial → final | \
             on {} fresh positions, initial → learned |",
            config.fresh_positions
        ),
        "|---|---|---|---|---|---|".into(),
    ];
    let fresh_mean = |alpha: f64, policy: &str| {
        let v: Vec<f64> = fresh_rows
            .iter()
            .filter(|r| r.alpha_deg == alpha && r.policy == policy)
            .map(|r| r.success_rate)
            .collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    };
    for &alpha in &config.alphas_deg {
        let curve = mean_curve(&rows, |r| r.alpha_deg == alpha);
        let first = curve
            .iter()
            .find(|c| c.1 >= 1.0)
            .map_or("never".to_string(), |c| format!("{}", c.0));
        let per_seed: Vec<String> = keys
            .iter()
            .filter(|k| k.0 == alpha)
            .map(|&(a, seed)| {
                let r = curve_of(a, seed);
                format!(
                    "{:.2} → {:.2}",
                    r.first().map_or(f64::NAN, |x| x.success_rate),
                    r.last().map_or(f64::NAN, |x| x.success_rate)
                )
            })
            .collect();
        lines.push(format!(
            "| {alpha} | {:.2} | {:.2} | {first} | {} | {:.2} → {:.2} |",
            curve.first().map_or(f64::NAN, |c| c.1),
            curve.last().map_or(f64::NAN, |c| c.1),
            per_seed.join(", "),
            fresh_mean(alpha, "initial"),
            fresh_mean(alpha, "learned"),
        ));
    }
    let avg = mean_curve(&rows, |_| true);
    lines.push(format!(
        "| average | {:.2} | {:.2} | {} | | |",
        avg.first().map_or(f64::NAN, |c| c.1),
        avg.last().map_or(f64::NAN, |c| c.1),
        avg.iter()
            .find(|c| c.1 >= 1.0)
            .map_or("never".to_string(), |c| format!("{}", c.0))
    ));
    lines.push(String::new());
    lines.push(
        "Paper: initial success 0.75–0.85; 1.0 for all four α within 25 updates (500 roll-outs)."
            .into(),
    );
    lines.extend(goal_shifts(dir, &keys)?);
    lines.extend(misses(dir, &keys)?);
    Ok(lines)
}

/// The palm goal's x (forward, along the approach) of a policy file, m.
fn goal_x(path: &Path) -> Result<f64> {
    let text = crate::report::read_text_limited(path, crate::report::TEXT_LIMIT)
        .map_err(ExperimentError::Read)?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| ExperimentError::BadResult {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
    v.pointer("/dmp/goal/0")
        .and_then(serde_json::Value::as_f64)
        .ok_or_else(|| ExperimentError::BadResult {
            path: path.to_path_buf(),
            message: "no dmp.goal[0]".into(),
        })
}

/// How far learning moved the palm goal forward (x), per α over seeds, from the sessions' policies.
fn goal_shifts(dir: &Path, keys: &[(f64, u64)]) -> Result<Vec<String>> {
    let mut alphas: Vec<f64> = Vec::new();
    let mut shifts: Vec<(f64, f64)> = Vec::new();
    for &(alpha, seed) in keys {
        let s = dir.join("sessions").join(key(alpha, seed));
        let (i, f) = (s.join("policy_initial.json"), s.join("policy_final.json"));
        if !(i.exists() && f.exists()) {
            continue;
        }
        if !alphas.contains(&alpha) {
            alphas.push(alpha);
        }
        shifts.push((alpha, (goal_x(&f)? - goal_x(&i)?) * 100.0));
    }
    if shifts.is_empty() {
        return Ok(Vec::new());
    }
    let per: Vec<String> = alphas
        .iter()
        .map(|&a| {
            let v: Vec<f64> = shifts.iter().filter(|s| s.0 == a).map(|s| s.1).collect();
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                    (l.min(x), h.max(x))
                });
            format!("{a}°: {lo:+.1} … {hi:+.1} cm")
        })
        .collect();
    Ok(vec![
        String::new(),
        format!(
            "The palm goal's forward shift (x, learned − initial policy, over seeds): {}.",
            per.join(", ")
        ),
    ])
}

/// Where each learned policy misses on its session's evaluation positions (from the session's
/// `evaluation.csv`), in standard deviations along (u) and across (v) the distribution's major axis, beside
/// the second-largest |u| of the 20 positions: the half-length a capture window along the major axis needs
/// for 19 of 20.
fn misses(dir: &Path, keys: &[(f64, u64)]) -> Result<Vec<String>> {
    let mut lines = vec![
        String::new(),
        "Misses of the learned policy on the session's evaluation positions (u, v: offset along / across \
         the major axis in σ; 19 of 20 needs a capture window reaching the second-largest |u|):"
            .to_string(),
        String::new(),
        "| α (°) | seed | final success | misses at (u, v) | second-largest \\|u\\| |".into(),
        "|---|---|---|---|---|".into(),
    ];
    for &(alpha_deg, seed) in keys {
        let session = dir.join("sessions").join(key(alpha_deg, seed));
        let path = session.join("evaluation.csv");
        if !path.exists() {
            continue;
        }
        let rows: Vec<EvaluationRow> = read_csv(&path)?;
        let last = rows.iter().map(|r| r.update).max().unwrap_or(0);
        let config_path = session.join("config.resolved.toml");
        let c =
            &LearnConfig::from_toml_file(&config_path).map_err(|e| ExperimentError::BadResult {
                path: config_path.clone(),
                message: e.to_string(),
            })?;
        let nominal = session_scene(c)?.object_nominal.translation.vector;
        let g = c.distribution().map_err(|e| ExperimentError::BadResult {
            path: config_path.clone(),
            message: e.to_string(),
        })?;
        let (sin, cos) = g.alpha.sin_cos();
        let uv = |r: &EvaluationRow| {
            let (dx, dy) = (r.object_x - nominal.x, r.object_y - nominal.y);
            (
                (dx * cos + dy * sin) / g.sigma_major,
                (-dx * sin + dy * cos) / g.sigma_minor,
            )
        };
        // (u, v, success) of the final evaluation, each position once.
        let finals: Vec<(f64, f64, bool)> = rows
            .iter()
            .filter(|r| r.update == last)
            .map(|r| {
                let (u, v) = uv(r);
                (u, v, r.success)
            })
            .collect();
        let missed: Vec<String> = finals
            .iter()
            .filter(|f| !f.2)
            .map(|(u, v, _)| format!("({u:+.2}, {v:+.2})"))
            .collect();
        let mut abs_u: Vec<f64> = finals.iter().map(|f| f.0.abs()).collect();
        abs_u.sort_by(f64::total_cmp);
        let second = abs_u.iter().rev().nth(1).copied().unwrap_or(f64::NAN);
        let success = finals.iter().filter(|f| f.2).count() as f64 / finals.len().max(1) as f64;
        lines.push(format!(
            "| {alpha_deg} | {seed} | {success:.2} | {} | {second:.2} |",
            if missed.is_empty() {
                "none".to_string()
            } else {
                missed.join(" ")
            }
        ));
    }
    Ok(lines)
}

/// (update, mean over selected rows at that update).
fn mean_curve(rows: &[CurveCsvRow], pick: impl Fn(&CurveCsvRow) -> bool) -> Vec<(usize, f64)> {
    let max = rows.iter().map(|r| r.update).max().unwrap_or(0);
    (0..=max)
        .filter_map(|u| {
            let v: Vec<f64> = rows
                .iter()
                .filter(|r| r.update == u && pick(r))
                .map(|r| r.success_rate)
                .collect();
            (!v.is_empty()).then(|| (u, v.iter().sum::<f64>() / v.len() as f64))
        })
        .collect()
}

/// Redraws `learning_curves.png` from `learning_curves.csv`.
pub fn plot(dir: &Path) -> Result<()> {
    let rows: Vec<CurveCsvRow> = read_csv(&dir.join("learning_curves.csv"))?;
    let data: Vec<(String, u64, usize, f64)> = rows
        .iter()
        .map(|r| {
            (
                format!("alpha = {} deg", r.alpha_deg),
                r.seed,
                r.update,
                r.success_rate,
            )
        })
        .collect();
    let path = dir.join("learning_curves.png");
    let n_seeds = {
        let mut s: Vec<u64> = rows.iter().map(|r| r.seed).collect();
        s.sort_unstable();
        s.dedup();
        s.len()
    };
    learning_curve_chart(
        &path,
        format!(
            "Fig. 3: learning curves, sigma 5 x 0.5 cm ({n_seeds} seed{})",
            if n_seeds == 1 {
                ""
            } else {
                "s, mean and 95% CI"
            }
        ),
        "success rate (noise-free evaluation)",
        curve_lines(&data, true),
    )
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
];

/// Fig. 3 and its paper-literal ablation `fig3_literal`: one module, two experiment files.
pub(crate) struct Fig3 {
    /// The registry's view of it, under its name (`fig3` or `fig3_literal`).
    pub about: About,
}

impl Fig3 {
    /// The experiment under `name`, its claims' rows for Fig. 3 (`literal` false) or for its
    /// paper-literal ablation.
    pub const fn named(name: &'static str, literal: bool) -> Fig3 {
        Fig3 {
            about: About {
                name,
                paper: "Fig. 3",
                what: if literal {
                    "Fig. 3's protocol with the paper's literal parameterisation (`fig3_literal.toml`'s `[learn]` preset)"
                } else {
                    "learning curves for α ∈ {0, 45, 90, 135}°, σ 5 × 0.5 cm; the protocol Fig. 4–6 and the finger swap analyse"
                },
                files: FILES,
                csv_specs: CSVS,
                plot,
                summary,
                claims: Some(Claims {
                    ran: "learning_curves.csv",
                    rows: if literal {
                        |d| claim::fig3_rows(d, true)
                    } else {
                        |d| claim::fig3_rows(d, false)
                    },
                }),
            },
        }
    }
}

impl Experiment for Fig3 {
    type Config = Config;

    fn about(&self) -> &About {
        &self.about
    }

    fn sessions(
        &self,
        config: &Config,
        _: Option<&Config>,
        dir: &Path,
        out: &Path,
        seeds: &[u64],
    ) -> SessionList {
        protocol_sessions(config, None, dir, out, seeds)
    }

    fn run(&self, ctx: &Ctx, config: &Config, _: Option<&Config>) -> Result<Vec<String>> {
        run(ctx, config)
    }
}

/// This experiment's rows of the README's summary table: each a claim of the paper (or of an experiment
/// beyond it) with our measurement, its test and the verdict ([`crate::experiments::claims::verdict`]).
pub(crate) mod claim {
    use crate::experiments::claims::*;
    use crate::experiments::common::{read_csv, Result};
    use crate::stats::holm;
    use std::path::Path;

    pub(crate) fn fig3_rows(dir: &Path, literal: bool) -> Result<Vec<[String; 5]>> {
        use crate::experiments::fig3::{Config, FreshRow};
        let config = crate::experiments::record::Resolved::<Config>::read(dir)?.config;
        let fresh: Vec<FreshRow> = read_csv(&dir.join("fresh.csv"))?;
        let mut pooled = Vec::new();
        let mut per_alpha = Vec::new();
        let mut per_session = Vec::new();
        for &alpha in &config.alphas_deg {
            let mut pairs = Vec::new();
            for session in sessions_named(dir, &format!("alpha_{alpha}_seed_"))? {
                let own = first_last(&session)?;
                pairs.extend(own.iter().copied());
                per_session.push(own);
            }
            pooled.extend(pairs.iter().copied());
            per_alpha.push((alpha, Paired::of(&pairs)));
        }
        let fresh_mean = |alpha: f64, policy: &str| {
            let v: Vec<f64> = fresh
                .iter()
                .filter(|r| r.alpha_deg == alpha && r.policy == policy)
                .map(|r| r.success_rate)
                .collect();
            v.iter().sum::<f64>() / v.len().max(1) as f64
        };
        let slash = |f: &dyn Fn(&(f64, Paired)) -> f64| {
            per_alpha
                .iter()
                .map(|x| format!("{:.2}", f(x)))
                .collect::<Vec<_>>()
                .join(" / ")
        };
        let alphas = config
            .alphas_deg
            .iter()
            .map(|a| format!("{a}"))
            .collect::<Vec<_>>()
            .join(", ");
        let all = Paired::of(&pooled);
        // The claim is about learning: the verdict is the sessions' (each has its own policy), McNemar pooled
        // over their positions beside it.
        let sessions = Clustered::of(&per_session);
        let holm_p = holm(&per_alpha.iter().map(|x| x.1.p).collect::<Vec<_>>());
        let gains = per_alpha
            .iter()
            .zip(&holm_p)
            .filter(|(x, &p)| p < LEVEL && x.1.h() >= MIN_EFFECT)
            .count();
        let (k0, n0) = rate_of(&pooled, false);
        let (k1, n1) = rate_of(&pooled, true);
        let e = config.scale.eval_positions;
        let fresh_text = format!(
            "{} → {}",
            config
                .alphas_deg
                .iter()
                .map(|&a| format!("{:.2}", fresh_mean(a, "initial")))
                .collect::<Vec<_>>()
                .join(" / "),
            config
                .alphas_deg
                .iter()
                .map(|&a| format!("{:.2}", fresh_mean(a, "learned")))
                .collect::<Vec<_>>()
                .join(" / ")
        );
        let fresh_low: Vec<String> = config
            .alphas_deg
            .iter()
            .filter(|&&a| fresh_mean(a, "learned") < FRESH_TARGET)
            .map(|a| format!("{a}°"))
            .collect();
        // On the fresh draws, pair by pair (the same draws for both policies of a session), when the run kept
        // its roll-outs (`fresh_trials.csv`).
        let fresh_paired = fresh_pairs(dir)?.map(|groups| {
            let pooled: Vec<(bool, bool)> = groups.iter().flatten().copied().collect();
            format!(
                "paired on the same draws: pooled {}; {}",
                Paired::of(&pooled).text("initial", "learned"),
                Clustered::of(&groups).text("session")
            )
        });
        let learn_test = format!(
            "initial → learned on the same {} positions per α, pooled: {}; per α (Holm over the {} α): {} of {} \
             learn; {}",
            all.n / config.alphas_deg.len().max(1),
            all.text("initial", "learned"),
            config.alphas_deg.len(),
            gains,
            config.alphas_deg.len(),
            sessions.text("session"),
        );
        if literal {
            return Ok(vec![[
                "Fig. 3, the paper's literal parameterisation (θ only, decaying exploration)".into(),
                "as Fig. 3".into(),
                format!(
                    "α = {alphas}°: {} → {} on the evaluation positions; 100 fresh positions: {fresh_text}",
                    slash(&|x| x.1.before),
                    slash(&|x| x.1.after)
                ),
                match &fresh_paired {
                    Some(f) => format!("{learn_test}; fresh, {f}"),
                    None => learn_test,
                },
                format!(
                    "learning {}; {}",
                    verdict(sessions.p, all.h()),
                    level_word(k1, n1, 1.0, PAPER_EVAL_N * config.alphas_deg.len() as u64)
                ),
            ]]);
        }
        Ok(vec![
            [
                format!("Fig. 3: initial success over α ∈ {{{alphas}}}°"),
                format!("0.75–0.85 ({} positions per α)", PAPER_EVAL_N),
                format!(
                    "{} ({} seeds × {e} positions per α)",
                    slash(&|x| x.1.before),
                    config_seeds(dir)?
                ),
                "level against the paper's middle, 0.80".into(),
                level_word(k0, n0, 0.80, PAPER_EVAL_N * config.alphas_deg.len() as u64),
            ],
            [
                "Fig. 3: success after learning".into(),
                "1.0 for all α within 25 updates".into(),
                format!(
                    "{} after {} updates",
                    slash(&|x| x.1.after),
                    config.scale.updates
                ),
                learn_test,
                format!(
                    "learning {}; {}",
                    verdict(sessions.p, all.h()),
                    level_word(k1, n1, 1.0, PAPER_EVAL_N * config.alphas_deg.len() as u64)
                ),
            ],
            [
                "Fig. 3, the same policies on 100 fresh positions per session".into(),
                "—".into(),
                fresh_text,
                match &fresh_paired {
                    Some(f) => format!("target: learned ≥ {FRESH_TARGET} at every α; {f}"),
                    None => format!("target: learned ≥ {FRESH_TARGET} at every α"),
                },
                if fresh_low.is_empty() {
                    "target met".into()
                } else {
                    format!("below the target at {}", fresh_low.join(", "))
                },
            ],
        ])
    }

    /// One session's (initial, learned) outcomes, a pair per draw.
    type Pairs = Vec<(bool, bool)>;

    /// The (initial, learned) outcome of every fresh draw, grouped by session (α, seed), from a Fig. 3 folder's
    /// `fresh_trials.csv`; `None` for a run from before the file was written.
    pub(crate) fn fresh_pairs(dir: &Path) -> Result<Option<Vec<Pairs>>> {
        use crate::experiments::fig3::FreshTrialRow;
        let path = dir.join("fresh_trials.csv");
        if !path.is_file() {
            return Ok(None);
        }
        let rows: Vec<FreshTrialRow> = read_csv(&path)?;
        Ok(Some(pairs_by_cluster(
            &rows,
            |r| r.policy == "initial",
            |r| r.policy == "learned",
            |r| (r.alpha_deg.to_bits(), r.seed),
            |r| r.index,
            |r| r.success,
        )))
    }

    /// The fresh-position target of the learned Fig. 3 policies (issue 26: ≥ 0.95 at 0/45/135°).
    const FRESH_TARGET: f64 = 0.95;

    #[cfg(test)]
    mod fresh_tests {
        use super::fresh_pairs;

        #[test]
        fn fresh_trials_pair_each_draw_within_its_session() {
            let tmp = tempfile::tempdir().unwrap();
            assert!(fresh_pairs(tmp.path()).unwrap().is_none(), "an older run");
            let mut text =
                String::from("alpha_deg,seed,policy,index,dx_cm,dy_cm,success,lift,fault\n");
            // Two sessions of three draws; the learned rows first, to show pairing is by index, not order.
            for (alpha, seed, initial, learned) in [
                (0.0, 1, [true, false, false], [true, true, false]),
                (45.0, 1, [false, false, true], [true, true, true]),
            ] {
                for (policy, out) in [("learned", learned), ("initial", initial)] {
                    for (i, s) in out.iter().enumerate().rev() {
                        text.push_str(&format!("{alpha},{seed},{policy},{i},0.1,0.2,{s},true,\n"));
                    }
                }
            }
            std::fs::write(tmp.path().join("fresh_trials.csv"), text).unwrap();
            let groups = fresh_pairs(tmp.path()).unwrap().unwrap();
            assert_eq!(groups.len(), 2);
            let mut g0 = groups[0].clone();
            g0.sort();
            assert_eq!(g0, vec![(false, false), (false, true), (true, true)]);
            assert_eq!(groups[1].iter().filter(|p| !p.0 && p.1).count(), 2);
        }
    }
}
