//! # Fig. 7: grasping non-convex objects
//!
//! Stulp et al. 2011, Sec. V-E, Fig. 7: for the H- and T-shaped objects (made of boxes), several grasps from
//! the grasp planner (here `crate::planner`, in the paper GraspIt!), each learned with PI² at α = 45°, σ 5 ×
//! 0.5 cm; the grasps' wrench-space volume is shown beside their learning curves. Paper: initial success
//! 0.40–0.75; after learning three grasps ≈ 0.95 and two ≈ 0.6, the volume quality predicting both.
//!
//! Writes `learning_curves.csv` (`object,grasp,rank,volume,epsilon,seed,update,success_rate`), `grasps.csv`
//! (one row per grasp: volume, ε, the planner's robustness fraction, initial and final success, mean over
//! seeds), `correlations.csv` (`quality,success,spearman_rho,p,n`: Spearman's rank correlation of each
//! quality with initial and with final success over the grasps, as the paper claims that the volume
//! predicts both), `fresh.csv` (`object,grasp,rank,seed,policy,index,dx_cm,dy_cm,success,lift,fault`: the
//! initial and the learned policy of every session on the same `fresh_positions` new draws, the paired
//! design in which the ends are judged; 20 evaluation positions per session are too few to tell 0.82 from
//! 0.85) and `learning_curves.png`; the sessions live in `sessions/<object>_rank<r>_seed<s>/`.

use super::experiment::{About, Claims};
use crate::report::validate::CsvSpec;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::planner::search::PlannerConfig;

use crate::config::ConfigError;
use crate::grasp::UncertaintySpec;

use super::common::{read_csv, write_csv, Ctx, ExperimentConfig, Result, Scale};
use super::record::Resolved;
use super::sessions::fresh_trials;
use super::sessions::Declared;
use crate::experiments::curves::{curve_lines, learning_curve_chart};
use crate::session::LearnConfig;
use crate::stats::spearman;

/// The files Fig. 7 writes.
pub(crate) const FILES: &[&str] = &[
    "learning_curves.csv",
    "grasps.csv",
    "correlations.csv",
    "fresh.csv",
    "learning_curves.png",
    super::panels::FILE,
];

/// The planner grasps of one object to learn from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectGrasps {
    /// Object name (`h-shape`, `t-shape`) or MJCF path.
    pub object: String,
    /// Planner ranks (1 = best).
    pub ranks: Vec<usize>,
}

/// `experiments/fig7.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Orientation of the major axis, degrees.
    pub alpha_deg: f64,
    /// σ along the major axis, cm.
    pub sigma_major_cm: f64,
    /// σ along the minor axis, cm.
    pub sigma_minor_cm: f64,
    /// Objects and their grasps.
    pub grasps: Vec<ObjectGrasps>,
    /// New draws on which the initial and the learned policy of each session are evaluated.
    pub fresh_positions: usize,
    /// The paper's scale.
    pub scale: Scale,
    /// Session settings that differ from the task's defaults (a partial `pi2grasp learn --config` table):
    /// `protocol.toml`'s, merged with this file's own `[learn]` (see `files::PROTOCOL_FILE`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub learn: Option<LearnConfig>,
}

impl ExperimentConfig for Config {
    fn check(&self) -> std::result::Result<(), ConfigError> {
        super::common::check_learn(&self.learn)?;
        super::common::check_gaussian(self.alpha_deg, self.sigma_major_cm, self.sigma_minor_cm)?;
        if self.grasps.is_empty() || self.grasps.len() > 16 {
            return Err(ConfigError::range(
                "grasps",
                format!("{} entries", self.grasps.len()),
                "1 to 16 objects",
            ));
        }
        for g in &self.grasps {
            crate::scene::objects::resolve_object(&g.object)
                .map_err(|e| ConfigError::rule(e.to_string()).within("grasps.object"))?;
            if g.ranks.is_empty() || g.ranks.iter().any(|&r| !(1..=100).contains(&r)) {
                return Err(ConfigError::rule(format!(
                    "grasps.ranks of {}: expected 1 to 100 ranks in 1..=100",
                    g.object
                )));
            }
        }
        super::common::check_counts(&[("fresh_positions", self.fresh_positions)], 1..=100_000)?;
        super::common::check_scale(&self.scale)
    }
}

impl Config {
    /// The session of grasp `rank` of `object` with `seed`, learning from the object's plan in experiment
    /// folder `dir` ([`super::plans`]).
    pub(crate) fn learn_config(
        &self,
        dir: &Path,
        object: &str,
        rank: usize,
        seed: u64,
    ) -> LearnConfig {
        LearnConfig {
            object: object.to_owned(),
            grasp: Some(super::plans::grasp_file(dir, object)),
            grasp_rank: Some(rank),
            uncertainty: UncertaintySpec::gaussian(
                self.alpha_deg,
                self.sigma_major_cm,
                self.sigma_minor_cm,
            ),
            ..self
                .scale
                .learn_config_from(self.learn.clone().unwrap_or_default(), seed)
        }
    }
}

/// The paper's label of a grasp: the object's initial letter and the rank (`H1`, `T2`, ...).
pub fn label(object: &str, rank: usize) -> String {
    let name = crate::scene::objects::object_name(Path::new(object));
    let letter = name
        .chars()
        .next()
        .map(|c| c.to_ascii_uppercase())
        .unwrap_or('?');
    format!("{letter}{rank}")
}

csv_row! {
    /// One row of `learning_curves.csv`.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct CurveRow {
        /// Object.
        pub object: String => Text,
        /// Grasp label (`H1`, ...).
        pub grasp: String => Text,
        /// Planner rank.
        pub rank: usize => Count,
        /// Grasp wrench space volume.
        pub volume: f64 => NonNeg,
        /// Ferrari–Canny ε.
        pub epsilon: f64 => Real,
        /// Seed.
        pub seed: u64 => Count,
        /// Updates applied.
        pub update: usize => Count,
        /// Noise-free evaluation success rate.
        pub success_rate: f64 => Rate,
    }
}

csv_row! {
    /// One row of `grasps.csv`.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct GraspRow {
        /// Object.
        pub object: String => Text,
        /// Grasp label.
        pub grasp: String => Text,
        /// Planner rank.
        pub rank: usize => Count,
        /// Grasp wrench space volume.
        pub volume: f64 => NonNeg,
        /// Ferrari–Canny ε.
        pub epsilon: f64 => Real,
        /// The planner's robustness: the fraction of small object offsets at which the grasp's initial policy
        /// succeeds (NaN if the grasp has none).
        pub robustness: f64 => Rate,
        /// Success before learning, mean over seeds.
        pub initial_success: f64 => Rate,
        /// Success after the last update, mean over seeds.
        pub final_success: f64 => Rate,
        /// Success of the initial policy on the fresh positions, over seeds.
        pub fresh_initial_success: f64 => Rate,
        /// Success of the learned policy on the same fresh positions, over seeds.
        pub fresh_final_success: f64 => Rate,
    }
}

csv_row! {
    /// One row of `fresh.csv`: one fresh trial of a session's initial or learned policy.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct FreshRow {
        /// Object.
        pub object: String => Text,
        /// Grasp label.
        pub grasp: String => Text,
        /// Planner rank.
        pub rank: usize => Count,
        /// Seed of the session.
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

csv_row! {
    /// One row of `correlations.csv`.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct CorrelationRow {
        /// The grasp quality: `volume`, `epsilon` or `robustness`.
        pub quality: String => Text,
        /// Which success: `initial` or `final`.
        pub success: String => Text,
        /// Spearman's ρ over the grasps (NaN when either side is constant).
        pub spearman_rho: f64 => RealOrNaN,
        /// Its two-sided p-value (exact permutation p for up to 8 grasps).
        pub p: f64 => RateOrNaN,
        /// Number of grasps.
        pub n: usize => Count,
    }
}

/// Spearman's ρ of volume, ε and robustness against initial and final success over `grasps`.
pub fn correlations(grasps: &[GraspRow]) -> Vec<CorrelationRow> {
    let column = |f: fn(&GraspRow) -> f64| grasps.iter().map(f).collect::<Vec<f64>>();
    let qualities: [(&str, Vec<f64>); 3] = [
        ("volume", column(|g| g.volume)),
        ("epsilon", column(|g| g.epsilon)),
        ("robustness", column(|g| g.robustness)),
    ];
    let outcomes: [(&str, Vec<f64>); 2] = [
        ("initial", column(|g| g.initial_success)),
        ("final", column(|g| g.final_success)),
    ];
    let mut out = Vec::new();
    for (q, qv) in &qualities {
        for (o, ov) in &outcomes {
            let c = spearman(qv, ov);
            out.push(CorrelationRow {
                quality: (*q).to_owned(),
                success: (*o).to_owned(),
                spearman_rho: c.r,
                p: c.p,
                n: c.n,
            });
        }
    }
    out
}

pub(crate) fn run(ctx: &Ctx, config: &Config) -> Result<Vec<String>> {
    let n_sessions: usize =
        config.grasps.iter().map(|g| g.ranks.len()).sum::<usize>() * ctx.opts.seeds.len();
    ctx.progress.set_total(
        (config.scale.rollouts_per_session() + 2 * config.fresh_positions as u64)
            * n_sessions as u64,
    );
    let dist = crate::grasp::RotatedGaussian::new(
        config.sigma_major_cm / 100.0,
        config.sigma_minor_cm / 100.0,
        config.alpha_deg.to_radians(),
    )?;
    let mut fresh = Vec::new();
    let mut rows = Vec::new();
    let mut grasps = Vec::new();
    let mut pictured = Vec::new();
    let declared = Declared::of(sessions_of(config, &ctx.dir, &ctx.opts.seeds));
    for g in &config.grasps {
        ctx.progress.note(&format!("planning {}", g.object));
        super::plans::ensure_plan(&ctx.dir, &g.object, &PlannerConfig::default())?;
        for &rank in &g.ranks {
            let name = label(&g.object, rank);
            let (mut first, mut last, mut quality) =
                (Vec::new(), Vec::new(), (f64::NAN, f64::NAN, f64::NAN));
            let (mut fresh_first, mut fresh_last) = (Vec::new(), Vec::new());
            for &seed in &ctx.opts.seeds {
                let s = declared.obtain(ctx, &key(&g.object, rank, seed), &[])?;
                let g = &s.initial.grasp;
                quality = (g.volume, g.epsilon, g.robustness.unwrap_or(f64::NAN));
                first.push(s.rows.first().map_or(f64::NAN, |r| r.success_rate));
                last.push(s.rows.last().map_or(f64::NAN, |r| r.success_rate));
                rows.extend(s.rows.iter().map(|r| CurveRow {
                    object: g.object.clone(),
                    grasp: name.clone(),
                    rank,
                    volume: quality.0,
                    epsilon: quality.1,
                    seed,
                    update: r.update,
                    success_rate: r.success_rate,
                }));
                let trials = fresh_trials(ctx, &s, dist, config.fresh_positions, seed, &name)?;
                for t in &trials {
                    let side = if t.policy == "initial" {
                        &mut fresh_first
                    } else {
                        &mut fresh_last
                    };
                    side.push(if t.outcome.success { 1.0 } else { 0.0 });
                }
                fresh.extend(trials.into_iter().map(|t| FreshRow {
                    object: g.object.clone(),
                    grasp: name.clone(),
                    rank,
                    seed,
                    policy: t.policy.into(),
                    index: t.index,
                    dx_cm: t.offset.dx * 100.0,
                    dy_cm: t.offset.dy * 100.0,
                    success: t.outcome.success,
                    lift: t.outcome.lift,
                    fault: crate::grasp::Fault::text_of(&t.outcome.fault),
                }));
                if Some(&seed) == ctx.opts.seeds.first() {
                    pictured.push((format!("{name}, seed {seed}"), s));
                }
            }
            let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
            grasps.push(GraspRow {
                object: g.object.clone(),
                grasp: name,
                rank,
                volume: quality.0,
                epsilon: quality.1,
                robustness: quality.2,
                initial_success: mean(&first),
                final_success: mean(&last),
                fresh_initial_success: mean(&fresh_first),
                fresh_final_success: mean(&fresh_last),
            });
        }
    }
    write_csv(&ctx.dir.join("learning_curves.csv"), &rows)?;
    write_csv(&ctx.dir.join("grasps.csv"), &grasps)?;
    write_csv(&ctx.dir.join("fresh.csv"), &fresh)?;
    let corr = correlations(&grasps);
    write_csv(&ctx.dir.join("correlations.csv"), &corr)?;
    let shown: Vec<super::panels::Shown> = pictured
        .iter()
        .map(|(label, session)| super::panels::Shown {
            label: label.clone(),
            session,
            at_sigma: vec![1.0],
        })
        .collect();
    Ok(vec![super::panels::draw(
        &ctx.dir,
        "Fig. 7: each grasp, initial vs learned policy",
        &shown,
    )])
}

/// The summary of a Fig. 7 folder, from `grasps.csv` and `correlations.csv`.
pub(crate) fn summary(dir: &Path) -> Result<Vec<String>> {
    let config = Resolved::<Config>::read(dir)?.config;
    let grasps: Vec<GraspRow> = read_csv(&dir.join("grasps.csv"))?;
    let corr: Vec<CorrelationRow> = read_csv(&dir.join("correlations.csv"))?;
    let mut lines = vec![
        format!(
            "# Fig. 7: non-convex objects, α = {}°, σ {} × {} cm",
            config.alpha_deg, config.sigma_major_cm, config.sigma_minor_cm
        ),
        String::new(),
        format!(
            "| grasp | volume | ε | robustness | initial success | final success | on {} fresh positions \
             per session: initial → learned |",
            config.fresh_positions
        ),
        "|---|---|---|---|---|---|---|".to_string(),
    ];
    for g in &grasps {
        lines.push(format!(
            "| {} | {:.3} | {:.3} | {:.2} | {:.2} | {:.2} | {:.2} → {:.2} |",
            g.grasp,
            g.volume,
            g.epsilon,
            g.robustness,
            g.initial_success,
            g.final_success,
            g.fresh_initial_success,
            g.fresh_final_success
        ));
    }
    lines.push(String::new());
    lines.push(format!(
        "Spearman's rank correlation over the {} grasps (robustness: the fraction of the planner's ±0.5 and \
         ±1 cm object offsets along and across the approach at which the initial policy succeeds; p: exact \
         permutation p, two-sided):",
        grasps.len()
    ));
    lines.push(String::new());
    lines.push("| quality | ρ with initial success (p) | ρ with final success (p) |".to_string());
    lines.push("|---|---|---|".to_string());
    for q in ["volume", "epsilon", "robustness"] {
        let cell = |o: &str| {
            corr.iter()
                .find(|c| c.quality == q && c.success == o)
                .map_or("–".to_string(), |c| {
                    format!("{:.2} ({:.2})", c.spearman_rho, c.p)
                })
        };
        let name = if q == "epsilon" { "ε" } else { q };
        lines.push(format!(
            "| {name} | {} | {} |",
            cell("initial"),
            cell("final")
        ));
    }
    lines.push(String::new());
    lines.push(
        "Paper: initial success 0.40–0.75; after learning three grasps ≈ 0.95 and two ≈ 0.6 (not improving in \
         100 updates); the volume quality predicts initial and final success."
            .into(),
    );
    let (low, high) = PAPER_INITIAL;
    let inside: Vec<&str> = grasps
        .iter()
        .filter(|g| (low..=high).contains(&g.initial_success))
        .map(|g| g.grasp.as_str())
        .collect();
    lines.push(format!(
        "Initial success in the paper's {low:.2}–{high:.2}: {} of {} grasps ({}); final success ≥ 0.85: {} of {} \
         on the evaluation positions, {} of {} on the fresh positions.",
        inside.len(),
        grasps.len(),
        if inside.is_empty() {
            "none".to_string()
        } else {
            inside.join(", ")
        },
        grasps.iter().filter(|g| g.final_success >= 0.85).count(),
        grasps.len(),
        grasps
            .iter()
            .filter(|g| g.fresh_final_success >= 0.85)
            .count(),
        grasps.len()
    ));
    Ok(lines)
}

/// The paper's range of initial success rates of its planner grasps (Fig. 7).
const PAPER_INITIAL: (f64, f64) = (0.40, 0.75);

/// Redraws `learning_curves.png` from `learning_curves.csv`.
pub fn plot(dir: &Path) -> Result<()> {
    let rows: Vec<CurveRow> = read_csv(&dir.join("learning_curves.csv"))?;
    let data: Vec<(String, u64, usize, f64)> = rows
        .iter()
        .map(|r| {
            (
                format!("{} (volume {:.3})", r.grasp, r.volume),
                r.seed,
                r.update,
                r.success_rate,
            )
        })
        .collect();
    let path = dir.join("learning_curves.png");
    learning_curve_chart(
        &path,
        "Fig. 7: learning curves of planner grasps on the H- and T-shapes, alpha = 45 deg".into(),
        "success rate (noise-free evaluation)",
        curve_lines(&data, false),
    )
}

/// The CSV files it writes, with their columns (what `pi2grasp plot` checks before it draws).
pub(crate) const CSVS: &[CsvSpec] = &[
    CsvSpec {
        file: "grasps.csv",
        columns: GraspRow::COLUMNS,
    },
    CsvSpec {
        file: "fresh.csv",
        columns: FreshRow::COLUMNS,
    },
    CsvSpec {
        file: "correlations.csv",
        columns: CorrelationRow::COLUMNS,
    },
    CsvSpec {
        file: "learning_curves.csv",
        columns: CurveRow::COLUMNS,
    },
];

/// This experiment in the registry's terms ([`super::registry`]).
pub(crate) const ABOUT: About = About {
    name: "fig7",
    paper: "Fig. 7",
    what: "planner grasps of the H- and T-shapes, learned at α = 45°",
    files: FILES,
    csv_specs: CSVS,
    plot,
    summary,
    claims: Some(Claims {
        ran: "grasps.csv",
        rows: |d| Ok(vec![claim::fig7_row(d)?]),
    }),
};

/// The sessions a run with `seeds` into the experiment folder `dir` learns (`--emit-jobs`).
/// A session's folder name: the object's name, the grasp's rank and the seed.
pub fn key(object: &str, rank: usize, seed: u64) -> String {
    format!(
        "{}_rank{rank}_seed{seed}",
        crate::scene::objects::object_name(Path::new(object))
    )
}

/// The sessions, one per planned grasp and seed: what `run` learns and `--emit-jobs` lists.
pub(crate) fn sessions_of(c: &Config, dir: &Path, seeds: &[u64]) -> Vec<(String, LearnConfig)> {
    let mut sessions = Vec::new();
    for g in &c.grasps {
        for &rank in &g.ranks {
            for &seed in seeds {
                sessions.push((
                    key(&g.object, rank, seed),
                    c.learn_config(dir, &g.object, rank, seed),
                ));
            }
        }
    }
    sessions
}

/// The objects whose grasps are planned before the sessions learn.
pub(crate) fn planned_objects(config: &Config) -> Vec<(String, PlannerConfig)> {
    config
        .grasps
        .iter()
        .map(|g| (g.object.clone(), PlannerConfig::default()))
        .collect()
}

/// This experiment's rows of the README's summary table: each a claim of the paper (or of an experiment
/// beyond it) with our measurement, its test and the verdict ([`crate::experiments::claims::verdict`]).
pub(crate) mod claim {
    use crate::experiments::claims::*;
    use crate::experiments::common::{read_csv, Result};
    use crate::stats::{fisher_exact, holm};
    use std::path::Path;

    /// Fig. 7: per grasp, initial → learned on the same fresh positions of every session (`fresh.csv`; McNemar,
    /// Holm over the grasps), and the learned levels against the paper's.
    pub(crate) fn fig7_row(dir: &Path) -> Result<[String; 5]> {
        use crate::experiments::fig7::{FreshRow, GraspRow};
        let grasps: Vec<GraspRow> = read_csv(&dir.join("grasps.csv"))?;
        let fresh: Vec<FreshRow> = read_csv(&dir.join("fresh.csv"))?;
        // Trials per session: the initial policy's, over the (grasp, seed) pairs.
        let sessions: std::collections::BTreeSet<(&str, u64)> =
            fresh.iter().map(|t| (t.grasp.as_str(), t.seed)).collect();
        let per_session =
            fresh.iter().filter(|t| t.policy == "initial").count() / sessions.len().max(1);
        let mut tests = Vec::new();
        for g in &grasps {
            // By seed: each seed's session has its own policy (the cluster-level test).
            let by_seed = pairs_by_cluster(
                &fresh,
                |t| t.grasp == g.grasp && t.policy == "initial",
                |t| t.grasp == g.grasp && t.policy == "learned",
                |t| t.seed,
                |t| t.index,
                |t| t.success,
            );
            let pairs: Vec<(bool, bool)> = by_seed.concat();
            tests.push((g.grasp.clone(), Paired::of(&pairs), Clustered::of(&by_seed)));
        }
        let holm_p = holm(&tests.iter().map(|x| x.1.p).collect::<Vec<_>>());
        let pooled_learns = tests
            .iter()
            .zip(&holm_p)
            .filter(|(x, &p)| verdict(p, x.1.h()) == "**reproduced**")
            .count();
        // The claim is about learning, so its verdict is the seeds' (Holm over the grasps), the pooled
        // McNemar beside it.
        let holm_seeds = holm(&tests.iter().map(|x| x.2.p).collect::<Vec<_>>());
        let learns = tests
            .iter()
            .zip(&holm_seeds)
            .filter(|(x, &p)| verdict(p, x.1.h()) == "**reproduced**")
            .count();
        let seeds_n = tests.first().map_or(0, |x| x.2.n);
        let backwards = tests.iter().filter(|x| x.1.after < x.1.before).count();
        // The paper's ends, sorted: three ≈ 0.95, two ≈ 0.6 (20 evaluation positions each); ours sorted, each
        // against the paper's of the same rank.
        let paper = [0.95, 0.95, 0.95, 0.6, 0.6];
        let mut ends: Vec<(u64, u64)> = tests.iter().map(|x| rate_of_paired(&x.1)).collect();
        ends.sort_by(|a, b| (b.0 * a.1).cmp(&(a.0 * b.1)));
        let lower = ends
            .iter()
            .zip(paper)
            .filter(|((k, n), r)| {
                let pk = (r * PAPER_EVAL_N as f64).round() as u64;
                fisher_exact(*k, *n, pk, PAPER_EVAL_N) < LEVEL && (*k as f64 / *n as f64) < *r
            })
            .count();
        let high = tests.iter().filter(|x| x.1.after >= 0.85 - 1e-12).count();
        let in_range = grasps
            .iter()
            .filter(|g| (0.40..=0.75).contains(&g.initial_success))
            .count();
        Ok([
            "Fig. 7: planner grasps of the H and T, initial → learned".into(),
            "0.40–0.75 → three ≈ 0.95, two ≈ 0.6".into(),
            format!(
                "{} ({per_session} fresh positions per session)",
                tests
                    .iter()
                    .map(|(g, t, _)| format!("{g} {:.2} → {:.2}", t.before, t.after))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            format!(
                "per grasp, Holm over {}: paired t over the {seeds_n} seeds, {learns} learn; McNemar pooled over \
                 the seeds' positions, {pooled_learns} learn; {backwards} end below their start; ends against \
                 the paper's sorted levels (Fisher at n = {PAPER_EVAL_N}): {lower} lower; {high} of {} end ≥ 0.85",
                tests.len(),
                tests.len()
            ),
            format!(
                "learning **reproduced** in {learns} of {}; {in_range} of {} start in the paper's range; ends {}",
                tests.len(),
                grasps.len(),
                if lower == 0 {
                    "consistent with the paper's levels".to_string()
                } else {
                    format!("lower than the paper's for {lower}")
                }
            ),
        ])
    }

    /// `(k, n)` of a paired comparison's second rate.
    fn rate_of_paired(t: &Paired) -> (u64, u64) {
        ((t.after * t.n as f64).round() as u64, t.n as u64)
    }
}
