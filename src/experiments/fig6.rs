//! # Fig. 6: generalisation to new object positions
//!
//! Stulp et al. 2011, Sec. V-C, Fig. 6: the policy learned for α = 0 (and, for comparison, the initial one)
//! is run for objects at other places on the table by changing only the x and y of the DMP's goal g
//! (dimensions 0 and 1, shifted by the cell's offset; every other dimension, and the start, unchanged). The
//! object's nominal position is shifted by the same offset and each trial's position is drawn from the α = 0
//! distribution around it. Per cell: failures out of `trials`; cells with success ≥ 0.95 are shaded (paper:
//! 3 failures in 260 trials in a good area of about 0.4 × 0.3 m; the initial policy above 0.9 at one
//! position). Cells whose roll-outs fault (IK out of reach, simulation) count those as failures and are
//! outlined in red.
//!
//! The grid rule: cells 0.1 m apart (the paper's spacing) on the lattice through the trained position, which
//! is one of them, and every cell inside the arm's workspace for every policy evaluated — the initial and
//! each learned policy, shifted there, has an IK solution along its whole plan (reach, close, settle, lift).
//! The paper leaves out positions outside the workspace; here a grid with such a cell is refused before any
//! cell is evaluated (for the initial policy before anything is learned), naming the cells — unless
//! `skip_unreachable` is set, and then such cells are not tested, as the paper's were not. The paper also
//! leaves out the positions that "lead to an immediate collision with the end-effector" at its start:
//! `skip_near_start_m` leaves out every cell whose object lies within that horizontal distance of the palm's
//! start position (the same for every cell: only the goal moves). The summary counts the cells left out.
//!
//! Writes `cells.csv` and `fig6.png`.

use super::experiment::{About, Claims};
use crate::report::validate::CsvSpec;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::config::{require, ConfigError};

use super::common::{read_csv, write_csv, Ctx, ExperimentConfig, ExperimentError, Result};
use super::protocol;
use super::record::Resolved;
use super::sessions::{evaluate, positions, session_scene, task_for};
use crate::charts::{grid_charts, GridCell, GridPanel};
use crate::grasp::{GraspPolicy, ObjectOffset};

/// The files Fig. 6 writes.
pub(crate) const FILES: &[&str] = &["cells.csv", "fig6.png"];

/// Streams of the cells' trial positions start here (one stream per cell).
const CELL_STREAM: u64 = 1 << 41;

/// The size of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Trials per cell.
    pub trials: usize,
}

/// `experiments/fig6.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// The distribution (one of Fig. 3's α), degrees.
    pub alpha_deg: f64,
    /// Cell-centre offsets along x from the trained position span this range, m.
    pub x_range_m: [f64; 2],
    /// ... and along y, m.
    pub y_range_m: [f64; 2],
    /// A cell is good at this success rate or above.
    pub good_rate: f64,
    /// Cells whose object centre lies within this horizontal distance of the palm's start position are not
    /// tested (the paper's "immediate collision with the end-effector"), m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skip_near_start_m: Option<f64>,
    /// Cells outside the arm's workspace for any policy evaluated are not tested (instead of refusing the
    /// grid).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub skip_unreachable: bool,
    /// The paper's scale.
    pub grid: Grid,
}

impl ExperimentConfig for Config {
    fn check(&self) -> std::result::Result<(), ConfigError> {
        for (k, r) in [("x_range_m", self.x_range_m), ("y_range_m", self.y_range_m)] {
            if !(r.iter().all(|v| v.is_finite() && v.abs() <= 1.0) && r[0] <= r[1]) {
                return Err(ConfigError::range(
                    k,
                    format!("{r:?}"),
                    "[low, high] within ±1 m",
                ));
            }
        }
        if let Some(d) = self.skip_near_start_m {
            require(
                "skip_near_start_m",
                d,
                d.is_finite() && (0.0..=1.0).contains(&d),
                "a distance in [0, 1] m",
            )?;
        }
        require(
            "good_rate",
            self.good_rate,
            self.good_rate > 0.0 && self.good_rate <= 1.0,
            "(0, 1]",
        )?;
        let g = self.grid;
        for (n, v) in [("grid.nx", g.nx), ("grid.ny", g.ny)] {
            require(n, v, (1..=100).contains(&v), "1..=100")?;
        }
        require(
            "grid.trials",
            g.trials,
            (1..=10_000).contains(&g.trials),
            "1..=10000",
        )?;
        Ok(())
    }
}

impl Config {
    /// The cell-centre offsets, x-major.
    pub fn cells(&self) -> Vec<(f64, f64)> {
        let at = |r: [f64; 2], n: usize, i: usize| {
            if n == 1 {
                0.5 * (r[0] + r[1])
            } else {
                r[0] + (r[1] - r[0]) * i as f64 / (n - 1) as f64
            }
        };
        (0..self.grid.nx)
            .flat_map(|i| {
                (0..self.grid.ny).map(move |j| {
                    (
                        at(self.x_range_m, self.grid.nx, i),
                        at(self.y_range_m, self.grid.ny, j),
                    )
                })
            })
            .collect()
    }
}

/// `policy` with the x and y of its goal shifted by `(dx, dy)` ([`GraspPolicy::with_goal_shift`]).
fn shifted(policy: &GraspPolicy, dx: f64, dy: f64) -> Result<GraspPolicy> {
    Ok(policy.with_goal_shift(dx, dy)?)
}

csv_row! {
    /// One row of `cells.csv`.
    #[derive(Debug, Clone, Serialize, Deserialize)]
    pub struct CellRow {
        /// Seed of the session (and of the trial positions).
        pub seed: u64 => Count,
        /// `learned` or `initial`.
        pub policy: String => Text,
        /// Offset of the cell from the trained object position, x, m.
        pub cell_dx_m: f64 => Real,
        /// ... y, m.
        pub cell_dy_m: f64 => Real,
        /// The cell's object position, world x, m.
        pub object_x: f64 => Real,
        /// ... world y, m.
        pub object_y: f64 => Real,
        /// Trials.
        pub trials: usize => Count,
        /// Failed grasps, faults included.
        pub failures: usize => Count,
        /// Faulted roll-outs (IK out of reach, simulation).
        pub faults: usize => Count,
        /// Success rate.
        pub success_rate: f64 => Rate,
        /// The threshold of a good cell (shaded in the figure).
        pub good_rate: f64 => Rate,
    }
}

/// The cells (offsets) where `policy`, shifted there, has no IK solution along its plan.
pub(crate) fn unreachable_cells(
    scene: &crate::scene::Scene,
    policy: &GraspPolicy,
    cells: &[(f64, f64)],
) -> Result<Vec<(f64, f64)>> {
    let mut ik = scene.palm_ik()?;
    let dist = crate::grasp::RotatedGaussian::new(0.0, 0.0, 0.0)?;
    let mut out = Vec::new();
    for &(cx, cy) in cells {
        let task = task_for(scene, &shifted(policy, cx, cy)?, dist, Vec::new())?;
        if task.plan(&mut ik, &task.policy().params()).is_err() {
            out.push((cx, cy));
        }
    }
    Ok(out)
}

/// Refuses the grid if `policy` (named `what`) cannot reach every cell (the grid rule of the module docs).
fn check_reachable(
    ctx: &Ctx,
    scene: &crate::scene::Scene,
    policy: &GraspPolicy,
    what: &str,
    cells: &[(f64, f64)],
) -> Result<()> {
    let bad = unreachable_cells(scene, policy, cells)?;
    if bad.is_empty() {
        return Ok(());
    }
    let list: Vec<String> = bad
        .iter()
        .map(|(x, y)| format!("({x:+.2}, {y:+.2}) m"))
        .collect();
    Err(ExperimentError::Config {
        path: ctx.opts.experiments_dir.join("fig6.toml"),
        message: format!(
            "{} of {} cells lie outside the arm's workspace for the {what} (shifted there it has no IK solution): {}; place the grid inside it",
            bad.len(),
            cells.len(),
            list.join(", ")
        ),
    })
}

pub(crate) fn run(ctx: &Ctx, config: &Config, learning: &protocol::Config) -> Result<Vec<String>> {
    let n_seeds = ctx.opts.seeds.len();
    let mut cells = config.cells();
    ctx.progress.set_total(
        learning.scale.rollouts_per_session() * n_seeds as u64
            + (2 * cells.len() * config.grid.trials * n_seeds) as u64,
    );
    {
        // The grid rule (module docs), for the initial policy before anything is learned.
        let c = learning.learn_config(config.alpha_deg, 1);
        let scene = session_scene(&c)?;
        let initial =
            crate::session::initial_policy(&c, &scene).map_err(ExperimentError::InitialPolicy)?;
        if let Some(d) = config.skip_near_start_m {
            let start = initial.dmp.y0();
            let centre = scene.object_nominal.translation.vector;
            cells.retain(|&(cx, cy)| {
                (centre.x + cx - start[0]).hypot(centre.y + cy - start[1]) >= d
            });
        }
        if config.skip_unreachable {
            let bad = unreachable_cells(&scene, &initial, &cells)?;
            cells.retain(|c| !bad.contains(c));
        } else {
            check_reachable(ctx, &scene, &initial, "initial policy", &cells)?;
        }
    }
    let sessions = protocol::sessions(ctx, learning, Some(config.alpha_deg))?;
    for s in &sessions {
        // ... and for every learned policy, before any cell is evaluated.
        let scene = session_scene(&s.session.config)?;
        if config.skip_unreachable {
            let bad = unreachable_cells(&scene, &s.session.learned, &cells)?;
            cells.retain(|c| !bad.contains(c));
        } else {
            let what = format!("learned policy of seed {}", s.seed);
            check_reachable(ctx, &scene, &s.session.learned, &what, &cells)?;
        }
    }
    if cells.is_empty() {
        return Err(ExperimentError::Config {
            path: ctx.opts.experiments_dir.join("fig6.toml"),
            message: format!(
                "every one of the grid's {} cells is left out (skip_near_start_m, skip_unreachable): place the \
                 grid where a policy can reach",
                config.cells().len()
            ),
        });
    }
    let mut rows = Vec::new();
    for s in &sessions {
        let c = &s.session.config;
        let dist = c.distribution()?;
        let scene = session_scene(c)?;
        let center = scene.object_nominal.translation.vector;
        for (name, policy) in [
            ("learned", &s.session.learned),
            ("initial", &s.session.initial),
        ] {
            ctx.progress
                .note(&format!("{name} policy, seed {}", s.seed));
            for (i, &(cx, cy)) in cells.iter().enumerate() {
                let offsets: Vec<ObjectOffset> =
                    positions(&dist, config.grid.trials, s.seed, CELL_STREAM + i as u64)
                        .into_iter()
                        .map(|o| ObjectOffset {
                            dx: o.dx + cx,
                            dy: o.dy + cy,
                            yaw: o.yaw,
                        })
                        .collect();
                let task = task_for(&scene, &shifted(policy, cx, cy)?, dist, offsets)?;
                let out = evaluate(ctx, &task)?;
                let failures = out.iter().filter(|o| !o.success).count();
                rows.push(CellRow {
                    seed: s.seed,
                    policy: name.into(),
                    cell_dx_m: cx,
                    cell_dy_m: cy,
                    object_x: center.x + cx,
                    object_y: center.y + cy,
                    trials: out.len(),
                    failures,
                    faults: out.iter().filter(|o| o.fault.is_some()).count(),
                    success_rate: 1.0 - failures as f64 / out.len().max(1) as f64,
                    good_rate: config.good_rate,
                });
            }
        }
    }
    write_csv(&ctx.dir.join("cells.csv"), &rows)?;
    Ok(Vec::new())
}

/// The summary of a Fig. 6 folder, from `cells.csv`.
pub(crate) fn summary(dir: &Path) -> Result<Vec<String>> {
    let resolved = Resolved::<Config>::read(dir)?;
    let config = &resolved.config;
    let rows: Vec<CellRow> = read_csv(&dir.join("cells.csv"))?;
    let mut lines = vec![
        format!(
            "# Fig. 6: generalisation to new positions (α = {}°, {} × {} cells over {:.2} × {:.2} m, {} trials each)",
            config.alpha_deg,
            config.grid.nx,
            config.grid.ny,
            config.x_range_m[1] - config.x_range_m[0],
            config.y_range_m[1] - config.y_range_m[0],
            config.grid.trials
        ),
        String::new(),
        "| seed | policy | good cells (≥ 0.95) | failures in good cells | cells ≥ 0.9 | cells with faults |".into(),
        "|---|---|---|---|---|---|".into(),
    ];
    for s in &resolved.seeds {
        for name in ["learned", "initial"] {
            let of: Vec<&CellRow> = rows
                .iter()
                .filter(|r| r.seed == *s && r.policy == name)
                .collect();
            let good: Vec<&&CellRow> = of
                .iter()
                .filter(|r| r.success_rate >= config.good_rate)
                .collect();
            lines.push(format!(
                "| {s} | {name} | {} of {} | {} of {} | {} | {} |",
                good.len(),
                of.len(),
                good.iter().map(|r| r.failures).sum::<usize>(),
                good.iter().map(|r| r.trials).sum::<usize>(),
                of.iter().filter(|r| r.success_rate >= 0.9).count(),
                of.iter().filter(|r| r.faults > 0).count()
            ));
        }
    }
    let mean_of = |name: &str| {
        let v: Vec<f64> = rows
            .iter()
            .filter(|r| r.policy == name)
            .map(|r| r.success_rate)
            .collect();
        crate::stats::mean(&v)
    };
    let best_initial = rows
        .iter()
        .filter(|r| r.policy == "initial")
        .map(|r| r.success_rate)
        .fold(f64::NAN, f64::max);
    lines.push(String::new());
    lines.push(format!(
        "Mean success over every cell and seed: learned {:.2}, initial {:.2} (its best cell {best_initial:.2}).",
        mean_of("learned"),
        mean_of("initial")
    ));
    let tested = rows
        .iter()
        .filter(|r| r.seed == resolved.seeds.first().copied().unwrap_or(0) && r.policy == "initial")
        .count();
    let left_out = config.cells().len().saturating_sub(tested);
    if left_out > 0 {
        let mut why = Vec::new();
        if let Some(d) = config.skip_near_start_m {
            why.push(format!("the object within {d:.2} m of the palm's start"));
        }
        if config.skip_unreachable {
            why.push("outside the workspace of a policy".to_string());
        }
        lines.push(format!(
            "Not tested: {left_out} of the grid's {} cells ({}), as the paper left out its own.",
            config.cells().len(),
            why.join(", or ")
        ));
    }
    lines.push(String::new());
    lines.push("Paper: learned policy 3 failures in 260 trials (13 positions) inside a good area of ≈ 0.4 × 0.3 m; the initial policy above 0.9 at one position only.".into());
    Ok(lines)
}

/// Redraws `fig6.png` from `cells.csv` (cells summed over seeds).
pub fn plot(dir: &Path) -> Result<()> {
    let rows: Vec<CellRow> = read_csv(&dir.join("cells.csv"))?;
    let spacing = |v: Vec<f64>| {
        let mut v = v;
        v.sort_by(f64::total_cmp);
        v.dedup();
        v.windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min)
    };
    let sx = spacing(rows.iter().map(|r| r.object_x).collect());
    let sy = spacing(rows.iter().map(|r| r.object_y).collect());
    let cell = (
        if sx.is_finite() { sx } else { 0.1 },
        if sy.is_finite() { sy } else { 0.1 },
    );
    let panels: Vec<GridPanel> = ["learned", "initial"]
        .iter()
        .map(|name| {
            let mut cells: Vec<GridCell> = Vec::new();
            let mut seen: Vec<(f64, f64)> = Vec::new();
            for r in rows.iter().filter(|r| r.policy == *name) {
                if seen.contains(&(r.object_x, r.object_y)) {
                    continue;
                }
                seen.push((r.object_x, r.object_y));
                let same: Vec<&CellRow> = rows
                    .iter()
                    .filter(|q| {
                        q.policy == *name && q.object_x == r.object_x && q.object_y == r.object_y
                    })
                    .collect();
                let trials: usize = same.iter().map(|q| q.trials).sum();
                let failures: usize = same.iter().map(|q| q.failures).sum();
                let faults: usize = same.iter().map(|q| q.faults).sum();
                let rate = 1.0 - failures as f64 / trials.max(1) as f64;
                cells.push(GridCell {
                    x: r.object_x,
                    y: r.object_y,
                    label: if faults > 0 {
                        format!("{failures}/{trials} ({faults} IK/fault)")
                    } else {
                        format!("{failures}/{trials}")
                    },
                    fill: failures as f64 / trials.max(1) as f64,
                    shaded: rate >= r.good_rate,
                    marked: faults > 0,
                });
            }
            GridPanel {
                title: format!("Fig. 6: {name} policy, failures per position"),
                x_label: "object x (m)".into(),
                y_label: "object y (m)".into(),
                cell,
                cells,
            }
        })
        .collect();
    let path = dir.join("fig6.png");
    grid_charts(&path, &panels).map_err(ExperimentError::Chart)
}

/// The CSV files it writes, with their columns (what `pi2grasp plot` checks before it draws).
pub(crate) const CSVS: &[CsvSpec] = &[CsvSpec {
    file: "cells.csv",
    columns: CellRow::COLUMNS,
}];

/// This experiment in the registry's terms ([`super::registry`]).
pub(crate) const ABOUT: About = About {
    name: "fig6",
    paper: "Fig. 6",
    what: "generalisation to new object positions by changing the DMP goal",
    files: FILES,
    csv_specs: CSVS,
    plot,
    summary,
    claims: Some(Claims {
        ran: "cells.csv",
        rows: |d| Ok(vec![claim::fig6_row(d)?]),
    }),
};

/// This experiment's rows of the README's summary table: each a claim of the paper (or of an experiment
/// beyond it) with our measurement, its test and the verdict ([`crate::experiments::claims::verdict`]).
pub(crate) mod claim {
    use crate::experiments::claims::*;
    use crate::experiments::common::{read_csv, Result};
    use std::path::Path;

    /// Fig. 6: the good cells per seed and the failures inside them.
    /// The paper's good area in Fig. 6: positions with success ≥ 0.95.
    const PAPER_FIG6_GOOD: usize = 13;

    pub(crate) fn fig6_row(dir: &Path) -> Result<[String; 5]> {
        use crate::experiments::fig6::CellRow;
        let cells: Vec<CellRow> = read_csv(&dir.join("cells.csv"))?;
        let mut seeds: Vec<u64> = cells.iter().map(|c| c.seed).collect();
        seeds.sort_unstable();
        seeds.dedup();
        let good = |c: &&CellRow| c.success_rate >= 0.95 - 1e-12;
        let per_seed = |policy: &str| {
            seeds
                .iter()
                .map(|&s| {
                    cells
                        .iter()
                        .filter(|c| c.seed == s && c.policy == policy)
                        .filter(good)
                        .count()
                })
                .collect::<Vec<_>>()
        };
        let n_cells = cells
            .iter()
            .filter(|c| c.seed == seeds[0] && c.policy == "learned")
            .count();
        let inside: Vec<&CellRow> = cells
            .iter()
            .filter(|c| c.policy == "learned")
            .filter(good)
            .collect();
        let (fails, trials): (usize, usize) = inside
            .iter()
            .fold((0, 0), |(f, t), c| (f + c.failures, t + c.trials));
        let (learned, initial) = (per_seed("learned"), per_seed("initial"));
        let list = |v: &[usize]| {
            v.iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
                .join(" / ")
        };
        Ok([
            "Fig. 6: good cells (≥ 0.95) of the learned policy".into(),
            format!(
                "{PAPER_FIG6_GOOD} positions, 3 failures in 260 trials; initial: {PAPER_FIG6_INITIAL} position ≥ 0.9"
            ),
            format!(
                "learned {} of {n_cells} per seed, initial {} of {n_cells}",
                list(&learned),
                list(&initial)
            ),
            format!(
                "failures inside the good cells: {}",
                level_word((trials - fails) as u64, trials as u64, 257.0 / 260.0, 260)
            ),
            fig6_verdict(&learned, &initial),
        ])
    }

    /// Fig. 6's verdict on the good area: the good cells per seed against the paper's 13 by a one-sample
    /// t-test over the seeds; "fewer" only when that is significant, and far fewer below half the paper's.
    fn fig6_verdict(learned: &[usize], initial: &[usize]) -> String {
        use crate::stats::{mean, two_sided_p, variance};
        let good: Vec<f64> = learned.iter().map(|&x| x as f64).collect();
        let n = good.len() as f64;
        let (m, sd) = (mean(&good), variance(&good).sqrt());
        let paper = PAPER_FIG6_GOOD as f64;
        let p = if sd > 0.0 {
            two_sided_p((m - paper) / (sd / n.sqrt()), n - 1.0)
        } else if m == paper {
            1.0
        } else {
            0.0
        };
        let word = if p >= LEVEL {
            "not distinguishable from the paper's"
        } else if m >= paper {
            "more than the paper's"
        } else if m < paper / 2.0 {
            "far fewer than the paper's"
        } else {
            "fewer than the paper's"
        };
        let gain =
            (learned.iter().sum::<usize>() as f64 - initial.iter().sum::<usize>() as f64) / n;
        format!(
            "{word}: {m:.1} vs {PAPER_FIG6_GOOD} good cells per seed (t-test over {} seeds, {}); learning adds \
             {gain:.1} per seed",
            good.len(),
            p_text(p)
        )
    }

    /// The paper's Fig. 6: positions where the initial policy succeeds at ≥ 0.9.
    const PAPER_FIG6_INITIAL: usize = 1;

    #[cfg(test)]
    mod tests {
        use super::fig6_verdict;

        #[test]
        fn fewer_good_cells_needs_the_seeds_to_agree() {
            let v = fig6_verdict;
            assert!(v(&[11, 5, 11], &[0, 0, 0]).starts_with("not distinguishable"));
            assert!(v(&[9, 8, 9], &[0, 0, 0]).starts_with("fewer than"));
            assert!(v(&[3, 2, 3], &[0, 0, 0]).starts_with("far fewer"));
            assert!(v(&[13, 13, 13], &[0, 0, 0]).starts_with("not distinguishable"));
        }
    }
}
