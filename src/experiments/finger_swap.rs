//! # The finger swap: is the difference between the spread fingers adaptive?
//!
//! Stulp et al. 2011, Sec. V-B (after Fig. 5): 100 object positions drawn from the α = 45° distribution,
//! grasped with the learned policy (paper: 3 failures), with both spread fingers following the left finger's
//! learned trajectory (10 failures) and with both following the right finger's (7 failures). Here a finger's
//! trajectory is its DMP dimension (F1 = dimension 7, the upper finger; F2 = dimension 8, the lower one):
//! weights, goal and start are copied from one onto the other.
//!
//! Writes `failures.csv` (`seed,variant,trials,failures,faults`), `trials.csv` and `finger_swap.png`.

use super::experiment::{About, Claims};
use crate::report::validate::CsvSpec;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::config::{require, ConfigError};

use super::common::{read_csv, write_csv, Ctx, ExperimentConfig, ExperimentError, Result};
use super::protocol;
use super::record::Resolved;
use super::sessions::{evaluate, positions, session_scene, task_for};
use crate::charts::table_chart;
use crate::grasp::GraspPolicy;

/// The files the finger swap writes.
pub(crate) const FILES: &[&str] = &["failures.csv", "trials.csv", "finger_swap.png"];

/// DMP dimension of F1's flex (the upper spread finger).
pub(crate) const F1_DIM: usize = 7;
/// DMP dimension of F2's flex (the lower spread finger).
pub(crate) const F2_DIM: usize = 8;

/// The stream of the test positions (the sessions' streams never reach it).
const POSITION_STREAM: u64 = 1 << 40;

/// `experiments/finger_swap.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// The distribution (one of Fig. 3's α), degrees.
    pub alpha_deg: f64,
    /// Test positions at the paper's scale.
    pub positions: usize,
}

impl ExperimentConfig for Config {
    fn check(&self) -> std::result::Result<(), ConfigError> {
        require(
            "positions",
            self.positions,
            (1..=100_000).contains(&self.positions),
            "1..=100000",
        )
    }
}

/// `policy` with DMP dimension `from`'s weights, goal and start copied onto dimension `to`.
pub(crate) fn copy_dimension(policy: &GraspPolicy, from: usize, to: usize) -> Result<GraspPolicy> {
    let mut p = policy.clone();
    let d = &mut p.dmp;
    let (n, nb) = (d.n_dims(), d.n_basis());
    if from >= n || to >= n {
        return Err(ExperimentError::SwapDimensions { from, to, n });
    }
    if d.scaling()[from] != d.scaling()[to] {
        return Err(ExperimentError::SwapScaling { from, to });
    }
    let mut theta = d.theta().to_vec();
    theta.copy_within(from * nb..(from + 1) * nb, to * nb);
    let mut goal = d.goal().to_vec();
    goal[to] = goal[from];
    let mut y0 = d.y0().to_vec();
    y0[to] = y0[from];
    let e = ExperimentError::Dmp;
    d.set_theta(&theta).map_err(e)?;
    d.set_goal(&goal).map_err(e)?;
    d.set_y0(&y0).map_err(e)?;
    Ok(p)
}

csv_row! {
    /// One row of `failures.csv`.
    #[derive(Debug, Clone, Serialize, Deserialize)]
    pub struct FailureRow {
        /// Seed of the session (and of the test positions).
        pub seed: u64 => Count,
        /// `learned`, `both_f1` or `both_f2`.
        pub variant: String => Text,
        /// Test positions.
        pub trials: usize => Count,
        /// Failed grasps (3 mm criterion), faults included.
        pub failures: usize => Count,
        /// Roll-outs that faulted (IK, simulation).
        pub faults: usize => Count,
    }
}

csv_row! {
    /// One row of `trials.csv`.
    #[derive(Debug, Clone, Serialize, Deserialize)]
    pub struct TrialRow {
        /// Seed.
        pub seed: u64 => Count,
        /// Variant.
        pub variant: String => Text,
        /// Trial index.
        pub trial: usize => Count,
        /// Object offset x, m.
        pub dx_m: f64 => Real,
        /// Object offset y, m.
        pub dy_m: f64 => Real,
        /// Success (3 mm).
        pub success: bool => Bool,
        /// Distance from the planned place in the palm, mm.
        pub relative_error_mm: f64 => NonNegOrNaN,
        /// Fault, if any.
        pub fault: String => Text,
    }
}

/// The variants and the paper's failure counts out of 100.
pub(crate) const VARIANTS: [(&str, &str, usize); 3] = [
    ("learned", "learned policy", 3),
    ("both_f1", "both spread fingers follow F1 (upper)", 10),
    ("both_f2", "both spread fingers follow F2 (lower)", 7),
];

pub(crate) fn run(ctx: &Ctx, config: &Config, learning: &protocol::Config) -> Result<Vec<String>> {
    let n_seeds = ctx.opts.seeds.len();
    ctx.progress.set_total(
        learning.scale.rollouts_per_session() * n_seeds as u64
            + (3 * config.positions * n_seeds) as u64,
    );
    let sessions = protocol::sessions(ctx, learning, Some(config.alpha_deg))?;
    let mut failures = Vec::new();
    let mut trials = Vec::new();
    for s in &sessions {
        let c = &s.session.config;
        let dist = c.distribution()?;
        let offsets = positions(&dist, config.positions, s.seed, POSITION_STREAM);
        let scene = session_scene(c)?;
        for (variant, _, _) in VARIANTS {
            let policy = match variant {
                "learned" => s.session.learned.clone(),
                "both_f1" => copy_dimension(&s.session.learned, F1_DIM, F2_DIM)?,
                _ => copy_dimension(&s.session.learned, F2_DIM, F1_DIM)?,
            };
            ctx.progress.note(&format!("{variant}, seed {}", s.seed));
            let task = task_for(&scene, &policy, dist, offsets.clone())?;
            let out = evaluate(ctx, &task)?;
            failures.push(FailureRow {
                seed: s.seed,
                variant: variant.into(),
                trials: out.len(),
                failures: out.iter().filter(|o| !o.success).count(),
                faults: out.iter().filter(|o| o.fault.is_some()).count(),
            });
            trials.extend(out.iter().enumerate().map(|(i, o)| TrialRow {
                seed: s.seed,
                variant: variant.into(),
                trial: i,
                dx_m: o.object_dx,
                dy_m: o.object_dy,
                success: o.success,
                relative_error_mm: o.relative_error_mm,
                fault: crate::grasp::Fault::text_of(&o.fault),
            }));
        }
    }
    write_csv(&ctx.dir.join("failures.csv"), &failures)?;
    write_csv(&ctx.dir.join("trials.csv"), &trials)?;
    Ok(Vec::new())
}

/// The summary of a finger-swap folder, from `failures.csv` and `trials.csv`.
pub(crate) fn summary(dir: &Path) -> Result<Vec<String>> {
    let config = Resolved::<Config>::read(dir)?.config;
    let failures: Vec<FailureRow> = read_csv(&dir.join("failures.csv"))?;
    let trials: Vec<TrialRow> = read_csv(&dir.join("trials.csv"))?;
    let mut lines = vec![
        format!(
            "# Finger swap: {} positions from α = {}°",
            config.positions, config.alpha_deg
        ),
        String::new(),
        "| variant | failures (ours, per seed) | paper (of 100) |".into(),
        "|---|---|---|".into(),
    ];
    for (variant, label, paper) in VARIANTS {
        let per: Vec<String> = failures
            .iter()
            .filter(|f| f.variant == variant)
            .map(|f| format!("{}/{}", f.failures, f.trials))
            .collect();
        lines.push(format!("| {label} | {} | {paper} |", per.join(", ")));
    }
    // Every variant runs on the same positions (seed, trial) as the learned policy: McNemar on those pairs,
    // pooled over seeds, Holm-corrected over the two swaps.
    let outcome = |variant: &str, seed: u64, trial: usize| {
        trials
            .iter()
            .find(|t| t.variant == variant && t.seed == seed && t.trial == trial)
            .map(|t| t.success)
    };
    let tests: Vec<(&str, (u64, u64, f64))> = VARIANTS[1..]
        .iter()
        .map(|(variant, label, _)| {
            let pairs = trials
                .iter()
                .filter(|t| t.variant == VARIANTS[0].0)
                .filter_map(|t| outcome(variant, t.seed, t.trial).map(|v| (t.success, v)));
            (*label, crate::stats::mcnemar(pairs))
        })
        .collect();
    let holm = crate::stats::holm(&tests.iter().map(|t| t.1 .2).collect::<Vec<_>>());
    lines.push(String::new());
    lines.push(format!(
        "Against the learned policy on the same positions (McNemar, exact, pooled over seeds; Holm over the {} \
         swaps): {}.",
        tests.len(),
        tests
            .iter()
            .zip(&holm)
            .map(|((label, (b, c, p)), h)| format!(
                "{label}: {b} positions only the learned policy grasps, {c} only the swap, p = {p:.2} (Holm {h:.2})"
            ))
            .collect::<Vec<_>>()
            .join("; ")
    ));
    Ok(lines)
}

/// Redraws `finger_swap.png` (a table) from `failures.csv`.
pub fn plot(dir: &Path) -> Result<()> {
    let rows: Vec<FailureRow> = read_csv(&dir.join("failures.csv"))?;
    let mut seeds: Vec<u64> = rows.iter().map(|r| r.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    let mut columns: Vec<String> = seeds.iter().map(|s| format!("seed {s}")).collect();
    columns.push("paper (of 100)".into());
    let names: Vec<String> = VARIANTS.iter().map(|v| v.0.to_string()).collect();
    let cells: Vec<Vec<String>> = VARIANTS
        .iter()
        .map(|(v, _, paper)| {
            let mut row: Vec<String> = seeds
                .iter()
                .map(|s| {
                    rows.iter()
                        .find(|r| r.seed == *s && r.variant == *v)
                        .map_or("-".into(), |r| format!("{} / {}", r.failures, r.trials))
                })
                .collect();
            row.push(paper.to_string());
            row
        })
        .collect();
    let path = dir.join("finger_swap.png");
    table_chart(
        &path,
        "Finger swap: failed grasps",
        "variant",
        &columns,
        &names,
        &cells,
        false,
    )
    .map_err(ExperimentError::Chart)
}

/// The CSV files it writes, with their columns (what `pi2grasp plot` checks before it draws).
pub(crate) const CSVS: &[CsvSpec] = &[
    CsvSpec {
        file: "failures.csv",
        columns: FailureRow::COLUMNS,
    },
    CsvSpec {
        file: "trials.csv",
        columns: TrialRow::COLUMNS,
    },
];

/// This experiment in the registry's terms ([`super::registry`]).
pub(crate) const ABOUT: About = About {
    name: "finger_swap",
    paper: "Sec. V-B",
    what: "failures when both spread fingers follow one finger's trajectory",
    files: FILES,
    csv_specs: CSVS,
    plot,
    summary,
    claims: Some(Claims {
        ran: "trials.csv",
        rows: |d| Ok(vec![claim::finger_swap_row(d)?]),
    }),
};

/// This experiment's rows of the README's summary table: each a claim of the paper (or of an experiment
/// beyond it) with our measurement, its test and the verdict ([`crate::experiments::claims::verdict`]).
pub(crate) mod claim {
    use crate::experiments::claims::*;
    use crate::experiments::common::{read_csv, Result};
    use crate::stats::{fisher_exact, holm};
    use std::path::Path;

    /// The finger swap: each swapped policy against the learned one on the same positions.
    pub(crate) fn finger_swap_row(dir: &Path) -> Result<[String; 5]> {
        use crate::experiments::finger_swap::TrialRow;
        let trials: Vec<TrialRow> = read_csv(&dir.join("trials.csv"))?;
        let mut variants: Vec<&str> = Vec::new();
        for t in &trials {
            if !variants.contains(&t.variant.as_str()) {
                variants.push(&t.variant);
            }
        }
        let reference = variants.first().copied().unwrap_or("learned");
        let failures = |v: &str| {
            trials
                .iter()
                .filter(|t| t.variant == v && !t.success)
                .count()
        };
        let n_of = |v: &str| trials.iter().filter(|t| t.variant == v).count();
        let mut tests = Vec::new();
        for &v in variants.iter().skip(1) {
            let by_seed = pairs_by_cluster(
                &trials,
                |t| t.variant == v,
                |t| t.variant == reference,
                |t| t.seed,
                |t| t.trial,
                |t| t.success,
            );
            let pairs: Vec<(bool, bool)> = by_seed.concat();
            tests.push((v, Paired::of(&pairs), Clustered::of(&by_seed)));
        }
        let holm_p = holm(&tests.iter().map(|x| x.1.p).collect::<Vec<_>>());
        // The paper's own comparison: 3 failures of 100 (learned) against 10 and 7 (both as F1, both as F2).
        let paper_p: Vec<f64> = [10u64, 7]
            .iter()
            .map(|&f| fisher_exact(97, 100, 100 - f, 100))
            .collect();
        let worst = tests
            .iter()
            .zip(&holm_p)
            .map(|(x, &p)| verdict(p, x.1.h()))
            .collect::<Vec<_>>();
        Ok([
            "Finger swap: failures (learned / both as F1 / both as F2)".into(),
            format!(
                "3 / 10 / 7 of 100 (the paper's own difference: Fisher {} and {})",
                p_text(paper_p[0]),
                p_text(paper_p[1])
            ),
            variants
                .iter()
                .map(|v| format!("{}/{}", failures(v), n_of(v)))
                .collect::<Vec<_>>()
                .join(" / "),
            tests
                .iter()
                .zip(&holm_p)
                .map(|((v, t, c), p)| {
                    format!(
                        "{v}: {} (Holm {}); {}",
                        t.text("the swap", reference),
                        p_text(*p),
                        c.text("seed")
                    )
                })
                .collect::<Vec<_>>()
                .join("; "),
            if worst.iter().all(|w| *w == worst[0]) {
                format!(
                    "the swap hurts: {} (every swap)",
                    worst.first().copied().unwrap_or("—")
                )
            } else {
                format!("the swap hurts: {}", worst.join(", "))
            },
        ])
    }
}
