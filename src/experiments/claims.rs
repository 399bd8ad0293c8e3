//! # The generated tables of results/README.md
//!
//! Each table is a pure function of the experiment folders under a results root (see [`super::analyse`]):
//! `pi2grasp analyse DIR` writes it between the README's `<!-- analyse:KEY begin -->` and
//! `<!-- analyse:KEY end -->` lines, and a test checks that the committed README holds what the committed
//! files give. Verdicts follow one rule ([`verdict`]), written at the top of results/README.md.
//!
//! Tables: `fig4` (Fig. 4B and 4C with tests fit for axial data), `objects` (the object benchmark).
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644

use std::path::Path;

use super::fig4::p_text;
use super::{read_csv, Result};
use crate::report::stats::{cohen_h, fisher_exact, holm};

/// The significance level of every verdict.
pub const LEVEL: f64 = 0.05;

/// The smallest effect that counts as having the paper's direction: a correlation coefficient (or the mean
/// resultant's component along the expected direction) of 0.3, a moderate effect (Cohen 1988).
pub const MIN_EFFECT: f64 = 0.3;

/// A claim's verdict by the rule of results/README.md, from our test's p and its effect in the paper's
/// direction (a correlation, or the mean resultant length along the expected angle): **reproduced** when the
/// test of the same question (the same kind of test, or the one fit for the data where the paper's is not)
/// at a comparable n is significant at [`LEVEL`] with an effect of at least [`MIN_EFFECT`] in the paper's
/// direction; **direction only** when the effect reaches [`MIN_EFFECT`] but is not significant; **not
/// reproduced** otherwise.
pub fn verdict(p: f64, effect: f64) -> &'static str {
    let same_direction = effect >= MIN_EFFECT;
    if same_direction && p < LEVEL {
        "**reproduced**"
    } else if same_direction {
        "direction only"
    } else {
        "not reproduced"
    }
}

/// The tables, by marker key, for the experiment folders under `root` that exist.
pub(crate) fn tables(root: &Path) -> Result<Vec<(String, String)>> {
    let mut out = vec![("summary".to_string(), summary_table(root)?)];
    let fig4 = root.join("fig4");
    if fig4.join("adaptation.csv").is_file() {
        out.push(("fig4".to_string(), fig4_table(&fig4)?));
    }
    let objects = root.join("objects");
    if objects.join("objects.csv").is_file() {
        out.push(("objects".to_string(), objects_table(&objects)?));
    }
    // `table:NAME:K`: the K-th table of experiment NAME's summary, as `summary.md` has it.
    for (name, dir) in super::analyse::experiment_folders(root) {
        for (k, table) in summary_tables(&super::analyse::summary_text(name, &dir)?)
            .into_iter()
            .enumerate()
        {
            out.push((format!("table:{name}:{}", k + 1), table));
        }
    }
    Ok(out)
}

/// The markdown tables of a text (runs of lines that start with `|`), in order.
fn summary_tables(text: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut current = String::new();
    for line in text.lines() {
        if line.starts_with('|') {
            current.push_str(line);
            current.push('\n');
        } else if !current.is_empty() {
            out.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

/// Fig. 4B and 4C: the paper's Pearson R beside the axial tests, at n = 12 (sessions) and n = 4 (per α).
fn fig4_table(dir: &Path) -> Result<String> {
    use super::fig4::{fig4_points, fig4_tests, AdaptationRow};
    let adapt: Vec<AdaptationRow> = read_csv(&dir.join("adaptation.csv"))?;
    let (all, per_alpha) = fig4_points(&adapt);
    let (t12, t4) = (fig4_tests(&all), fig4_tests(&per_alpha));
    let mut s = String::new();
    s.push_str(
        "| claim (paper) | paper (n = 4) | ours, n = 12 sessions | ours, n = 4 (per α) | verdict |\n",
    );
    s.push_str("|---|---|---|---|---|\n");
    // 4B: the yaw at T/2 follows α; α is an axis, so the fit test is the circular correlation with 2α.
    s.push_str(&format!(
        "| Fig. 4B: EE yaw at T/2 correlates with α | R = 0.998, p = 0.002 | Pearson R = {:.3}, {}; \
         circular ρ (yaw, 2α) = {:.2}, permutation {} | Pearson R = {:.3}, {}; ρ = {:.2}, {} | {} |\n",
        t12.yaw_pearson.r,
        p_text(t12.yaw_pearson.p),
        t12.yaw_circular.0,
        p_text(t12.yaw_circular.1),
        t4.yaw_pearson.r,
        p_text(t4.yaw_pearson.p),
        t4.yaw_circular.0,
        p_text(t4.yaw_circular.1),
        verdict(t12.yaw_circular.1, t12.yaw_circular.0)
    ));
    // 4C: the displacement lies along α; a displacement is a line, so the V-test of the doubled
    // direction − α against 0 asks it, and the old Pearson on directions written near α cannot fail.
    s.push_str(&format!(
        "| Fig. 4C: preshape displacement direction follows α | R = 0.992, p = 0.008 | V-test along α u = \
         {:.2}, {}; circular ρ (2·direction, 2α) = {:.2}, permutation {} (the old Pearson R = {:.2} on \
         directions written near α: shuffled α give {:.2} on average) | u = {:.2}, {}; ρ = {:.2}, {} | {} |\n",
        t12.along_alpha.statistic,
        p_text(t12.along_alpha.p),
        t12.circular.0,
        p_text(t12.circular.1),
        t12.pearson_near.r,
        t12.pearson_near_permuted.1,
        t4.along_alpha.statistic,
        p_text(t4.along_alpha.p),
        t4.circular.0,
        p_text(t4.circular.1),
        // The V-test's u = r̄ cos(mean − 0) √(2n): the mean resultant's component along α.
        verdict(
            t12.along_alpha.p,
            t12.along_alpha.statistic / (2.0 * t12.n as f64).sqrt()
        )
    ));
    Ok(s)
}

/// The object benchmark: per object, the planner's first grasp, initial → learned on fresh positions, the
/// paired test; then the targets.
fn objects_table(dir: &Path) -> Result<String> {
    use super::objects::{compare, GraspRow, ResultRow, TrialRow, BACKWARDS, GAIN, GOOD_END};
    let results: Vec<ResultRow> = read_csv(&dir.join("objects.csv"))?;
    let trials: Vec<TrialRow> = read_csv(&dir.join("fresh.csv"))?;
    let grasps: Vec<GraspRow> = read_csv(&dir.join("grasps.csv"))?;
    let compared = compare(&results, &trials);
    let mut s = String::new();
    s.push_str(
        "| object | first grasp (azimuth / elevation / roll) | initial | learned | change | McNemar p (Holm) | \
         verdict |\n",
    );
    s.push_str("|---|---|---|---|---|---|---|\n");
    for r in &compared {
        let pose = grasps
            .iter()
            .find(|g| g.object == r.object)
            .map_or("?".into(), |g| {
                format!(
                    "{:.0}° / {:.0}° / {:.0}°",
                    g.azimuth_deg, g.elevation_deg, g.roll_deg
                )
            });
        let word = if r.backwards() {
            "went backwards"
        } else if r.p_holm < LEVEL && r.learned > r.initial {
            "learns"
        } else if r.learned_enough() {
            "good, not significant"
        } else {
            "no significant change"
        };
        s.push_str(&format!(
            "| {} | {pose} | {:.2} | {:.2} | {:+.2} | {} ({}) | {word} |\n",
            r.object,
            r.initial,
            r.learned,
            r.learned - r.initial,
            p_text(r.p),
            p_text(r.p_holm)
        ));
    }
    let enough = compared.iter().filter(|r| r.learned_enough()).count();
    let backwards = compared.iter().filter(|r| r.backwards()).count();
    let lift = grasps.iter().filter(|g| g.validation_lift).count();
    s.push_str(&format!(
        "\nTargets: {enough} of {} objects gain ≥ {GAIN} or end ≥ {GOOD_END} (goal: 5 of 8); {backwards} \
         learned below initial by more than {BACKWARDS} (goal: none); {lift} of {} first grasps pass the \
         planner's lift check (goal: all; every accepted grasp passed the stability check).\n",
        compared.len(),
        grasps.len()
    ));
    Ok(s)
}

/// The success of each evaluation position before learning (update 0) and after it (the last update) in
/// a session's `evaluation.csv`: pairs on the same positions.
fn first_last(session: &Path) -> Result<Vec<(bool, bool)>> {
    let rows: Vec<crate::session::EvaluationRow> = read_csv(&session.join("evaluation.csv"))?;
    let last = rows.iter().map(|r| r.update).max().unwrap_or(0);
    let at = |u: usize| -> Vec<(usize, bool)> {
        rows.iter()
            .filter(|r| r.update == u)
            .map(|r| (r.position, r.success))
            .collect()
    };
    let after = at(last);
    Ok(at(0)
        .into_iter()
        .filter_map(|(i, s)| after.iter().find(|a| a.0 == i).map(|a| (s, a.1)))
        .collect())
}

/// The sessions under `dir/sessions` whose folder name starts with `prefix`, sorted by name.
fn sessions_named(dir: &Path, prefix: &str) -> Result<Vec<std::path::PathBuf>> {
    let root = dir.join("sessions");
    let mut out: Vec<std::path::PathBuf> = std::fs::read_dir(&root)
        .map_err(|e| super::io(&root, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.join("evaluation.csv").is_file()
                && p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with(prefix))
        })
        .collect();
    out.sort();
    Ok(out)
}

/// Paired outcomes before → after: the two rates, McNemar's (b: only before succeeds, c: only after) and
/// Cohen's h of after against before.
struct Paired {
    n: usize,
    before: f64,
    after: f64,
    only_before: u64,
    only_after: u64,
    p: f64,
}

impl Paired {
    fn of(pairs: &[(bool, bool)]) -> Paired {
        let n = pairs.len();
        let rate = |f: fn(&(bool, bool)) -> bool| {
            pairs.iter().filter(|x| f(x)).count() as f64 / n.max(1) as f64
        };
        let (b, c, p) = super::analyse::mcnemar(pairs.iter().copied());
        Paired {
            n,
            before: rate(|x| x.0),
            after: rate(|x| x.1),
            only_before: b,
            only_after: c,
            p,
        }
    }

    /// Cohen's h of the second rate against the first (positive: the second is higher).
    fn h(&self) -> f64 {
        cohen_h(self.after, self.before)
    }

    /// "b only `first`, c only `second`, McNemar p, h".
    fn text(&self, first: &str, second: &str) -> String {
        format!(
            "{} only {first}, {} only {second}, McNemar {}, h = {:+.2}",
            self.only_before,
            self.only_after,
            p_text(self.p),
            self.h()
        )
    }
}

/// A level the paper reports (a rate of `paper_n` trials) against ours (`k` of `n`): Fisher's exact test at
/// the paper's n. **consistent** when the two do not differ at [`LEVEL`]; else higher or lower.
fn level_word(k: u64, n: u64, paper_rate: f64, paper_n: u64) -> String {
    let paper_k = (paper_rate * paper_n as f64).round() as u64;
    let p = fisher_exact(k, n, paper_k, paper_n);
    let ours = k as f64 / n.max(1) as f64;
    let word = if p >= LEVEL {
        "consistent with the paper's level"
    } else if ours > paper_rate {
        "higher than the paper's"
    } else {
        "lower than the paper's"
    };
    format!(
        "{word} ({k}/{n} vs {paper_k}/{paper_n}, Fisher {})",
        p_text(p)
    )
}

/// `k` of `n` as "0.97".
fn rate_of(pairs: &[(bool, bool)], after: bool) -> (u64, u64) {
    let k = pairs
        .iter()
        .filter(|x| if after { x.1 } else { x.0 })
        .count() as u64;
    (k, pairs.len() as u64)
}

/// The Summary table: one row per claim of the paper (and our own "beyond" rows) for which the experiment
/// folders exist, each number from the files, each verdict by the rules of results/README.md.
fn summary_table(root: &Path) -> Result<String> {
    let mut s =
        String::from("| claim (paper) | paper | ours | test | verdict |\n|---|---|---|---|---|\n");
    let mut push = |cells: [String; 5]| {
        s.push_str(&format!("| {} |\n", cells.join(" | ")));
    };
    type Rows = fn(&Path) -> Result<Vec<[String; 5]>>;
    fn one(row: fn(&Path) -> Result<[String; 5]>, dir: &Path) -> Result<Vec<[String; 5]>> {
        Ok(vec![row(dir)?])
    }
    // Each claim's folder, the file that says it ran, and its rows, in the order of the paper.
    let claims: [(&str, &str, Rows); 11] = [
        ("fig3", "learning_curves.csv", |d| fig3_rows(d, false)),
        ("fig3_literal", "learning_curves.csv", |d| {
            fig3_rows(d, true)
        }),
        ("fig4", "adaptation.csv", |d| one(fig4_row, d)),
        ("fig5", "span_summary.csv", fig5_rows),
        ("finger_swap", "trials.csv", |d| one(finger_swap_row, d)),
        ("fig6", "cells.csv", |d| one(fig6_row, d)),
        ("table1", "table1_per_seed.csv", table1_rows),
        ("fig7", "grasps.csv", |d| one(fig7_row, d)),
        ("optimizers", "comparison.csv", |d| one(optimizers_row, d)),
        ("uncertainty", "positions.csv", |d| one(uncertainty_row, d)),
        ("objects", "objects.csv", |d| one(objects_row, d)),
    ];
    for (name, file, rows) in claims {
        let dir = root.join(name);
        if dir.join(file).is_file() {
            for row in rows(&dir)? {
                push(row);
            }
        }
    }
    Ok(s)
}

/// Fig. 3 (or its literal ablation): initial level, learned level with the paired test, fresh positions.
fn fig3_rows(dir: &Path, literal: bool) -> Result<Vec<[String; 5]>> {
    use super::fig3::{Config, FreshRow};
    let config = super::analyse::Resolved::<Config>::read(dir)?.config;
    let fresh: Vec<FreshRow> = read_csv(&dir.join("fresh.csv"))?;
    let mut pooled = Vec::new();
    let mut per_alpha = Vec::new();
    for &alpha in &config.alphas_deg {
        let mut pairs = Vec::new();
        for session in sessions_named(dir, &format!("alpha_{alpha}_seed_"))? {
            pairs.extend(first_last(&session)?);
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
    let learn_test = format!(
        "initial → learned on the same {} positions per α, pooled: {}; per α (Holm over the {} α): {} of {} \
         learn",
        all.n / config.alphas_deg.len().max(1),
        all.text("initial", "learned"),
        config.alphas_deg.len(),
        gains,
        config.alphas_deg.len(),
    );
    if literal {
        return Ok(vec![[
            "Fig. 3, the paper's literal parameterisation (θ only, constant exploration)".into(),
            "as Fig. 3".into(),
            format!(
                "α = {alphas}°: {} → {} on the evaluation positions; 100 fresh positions: {fresh_text}",
                slash(&|x| x.1.before),
                slash(&|x| x.1.after)
            ),
            learn_test,
            format!(
                "learning {}; {}",
                verdict(all.p, all.h()),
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
                verdict(all.p, all.h()),
                level_word(k1, n1, 1.0, PAPER_EVAL_N * config.alphas_deg.len() as u64)
            ),
        ],
        [
            "Fig. 3, the same policies on 100 fresh positions per session".into(),
            "—".into(),
            fresh_text,
            format!("target: learned ≥ {FRESH_TARGET} at every α"),
            if fresh_low.is_empty() {
                "target met".into()
            } else {
                format!("below the target at {}", fresh_low.join(", "))
            },
        ],
    ])
}

/// The paper's evaluation positions per learning session (Sec. IV: 20, sampled once per session).
const PAPER_EVAL_N: u64 = 20;

/// The fresh-position target of the learned Fig. 3 policies (issue 26: ≥ 0.95 at 0/45/135°).
const FRESH_TARGET: f64 = 0.95;

/// The number of seeds of the run in `dir`.
fn config_seeds(dir: &Path) -> Result<usize> {
    Ok(super::analyse::Resolved::<toml::Value>::read(dir)?
        .seeds
        .len())
}

/// Fig. 4B and 4C in one row: the verdicts of the table below.
fn fig4_row(dir: &Path) -> Result<[String; 5]> {
    use super::fig4::{fig4_points, fig4_tests, AdaptationRow};
    let adapt: Vec<AdaptationRow> = read_csv(&dir.join("adaptation.csv"))?;
    let (all, _) = fig4_points(&adapt);
    let t = fig4_tests(&all);
    let c = t.along_alpha.statistic / (2.0 * t.n as f64).sqrt();
    Ok([
        "Fig. 4B (yaw follows α) and 4C (displacement along α)".into(),
        "R = 0.998 and 0.992 (n = 4)".into(),
        format!(
            "4B: ρ (yaw, 2α) = {:.2}; 4C: mean resultant along α {:.2} (n = {})",
            t.yaw_circular.0, c, t.n
        ),
        format!(
            "4B: permutation {}; 4C: V-test {} (the table below)",
            p_text(t.yaw_circular.1),
            p_text(t.along_alpha.p)
        ),
        format!(
            "4B {}, 4C {}",
            verdict(t.yaw_circular.1, t.yaw_circular.0),
            verdict(t.along_alpha.p, c)
        ),
    ])
}

/// Fig. 5: the span's growth (a one-sample t-test over sessions, and against the paper's size) and the
/// F1/F2 difference per time step (Welch, Holm over the steps).
fn fig5_rows(dir: &Path) -> Result<Vec<[String; 5]>> {
    use super::fig5::{FlexRow, SpanSummaryRow};
    use crate::report::stats::{mean, two_sided_p, variance};
    let summary: Vec<SpanSummaryRow> = read_csv(&dir.join("span_summary.csv"))?;
    let flex: Vec<FlexRow> = read_csv(&dir.join("flex.csv"))?;
    let inc: Vec<f64> = summary.iter().map(|r| r.increase_pct).collect();
    let n = inc.len() as f64;
    let (m, sd) = (mean(&inc), variance(&inc).sqrt());
    let t_of = |mu: f64| (m - mu) / (sd / n.sqrt());
    let p0 = two_sided_p(t_of(0.0), n - 1.0);
    let p31 = two_sided_p(t_of(PAPER_SPAN_PCT), n - 1.0);
    let d = m / sd;
    let wider = inc.iter().filter(|&&x| x > 0.0).count();
    let holm_p = holm(&flex.iter().map(|r| r.p).collect::<Vec<_>>());
    let raw = flex.iter().filter(|r| r.p < LEVEL).count();
    let near_two: Vec<f64> = flex
        .iter()
        .zip(&holm_p)
        .filter(|(r, _)| (r.t - 2.0).abs() <= 0.5)
        .map(|(_, &p)| p)
        .collect();
    let best_near = near_two.iter().cloned().fold(f64::NAN, f64::min);
    // The paper's direction: the upper finger F1 opens more (is less flexed) than F2 ("the one that grasps
    // the cylinder at a higher position opens more").
    let f1_more_open_near_two = flex
        .iter()
        .zip(&holm_p)
        .filter(|(r, &p)| (r.t - 2.0).abs() <= 0.5 && p < LEVEL)
        .all(|(r, _)| r.f2_mean > r.f1_mean);
    let corrected = holm_p.iter().filter(|&&p| p < LEVEL).count();
    Ok(vec![
        [
            "Fig. 5: the maximum finger span grows".into(),
            format!("+{PAPER_SPAN_PCT:.0} %"),
            format!(
                "{m:+.1} % (sd {sd:.1}; {wider} of {} sessions wider); at T/2 {:+.1} %",
                inc.len(),
                mean(&summary.iter().map(|r| r.increase_half_pct).collect::<Vec<_>>())
            ),
            format!(
                "t-test of the change against 0: t = {:.2}, {}, d = {d:.2}; against +{PAPER_SPAN_PCT:.0} %: {}",
                t_of(0.0),
                p_text(p0),
                p_text(p31)
            ),
            format!(
                "{} (direction); size {}",
                verdict(p0, d),
                if p31 < LEVEL && m < PAPER_SPAN_PCT {
                    "smaller than the paper's"
                } else {
                    "consistent with the paper's"
                }
            ),
        ],
        [
            "Fig. 5: the spread fingers F1, F2 differ".into(),
            "Welch p < 0.05 around t = 2.0 s".into(),
            format!(
                "{raw} of {} steps with p < {LEVEL} before correction",
                flex.len()
            ),
            format!(
                "Welch per step, Holm over the {} steps: {corrected} significant; smallest Holm p within 0.5 s of \
                 t = 2.0 s {}",
                flex.len(),
                p_text(best_near)
            ),
            if best_near < LEVEL && f1_more_open_near_two {
                "**reproduced** (F1, the upper finger, more open)".into()
            } else if best_near < LEVEL {
                "not reproduced (significant, but F2 more open)".into()
            } else {
                "not reproduced".into()
            },
        ],
    ])
}

/// The paper's growth of the maximum finger span, % (Fig. 5).
const PAPER_SPAN_PCT: f64 = 31.0;

/// The finger swap: each swapped policy against the learned one on the same positions.
fn finger_swap_row(dir: &Path) -> Result<[String; 5]> {
    use super::finger_swap::TrialRow;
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
        let pairs: Vec<(bool, bool)> = trials
            .iter()
            .filter(|t| t.variant == v)
            .filter_map(|t| {
                trials
                    .iter()
                    .find(|u| u.variant == reference && u.seed == t.seed && u.trial == t.trial)
                    .map(|u| (t.success, u.success))
            })
            .collect();
        tests.push((v, Paired::of(&pairs)));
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
            .map(|((v, t), p)| {
                format!(
                    "{v}: {} (Holm {})",
                    t.text("the swap", reference),
                    p_text(*p)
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

/// Fig. 6: the good cells per seed and the failures inside them.
/// The paper's good area in Fig. 6: positions with success ≥ 0.95.
const PAPER_FIG6_GOOD: usize = 13;

fn fig6_row(dir: &Path) -> Result<[String; 5]> {
    use super::fig6::CellRow;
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
        {
            let mean_good = learned.iter().sum::<usize>() as f64 / seeds.len() as f64;
            format!(
                "{}: {mean_good:.1} vs {PAPER_FIG6_GOOD} good cells per seed; learning adds {:.1} per seed",
                if mean_good >= PAPER_FIG6_GOOD as f64 {
                    "as many as the paper's"
                } else {
                    "fewer than the paper's"
                },
                (learned.iter().sum::<usize>() as f64 - initial.iter().sum::<usize>() as f64)
                    / seeds.len() as f64
            )
        },
    ])
}

/// The paper's Fig. 6: positions where the initial policy succeeds at ≥ 0.9.
const PAPER_FIG6_INITIAL: usize = 1;

/// Table I: the ordering at the widest test σ (trained wide against trained narrow, pooled over seeds) and
/// the level of the widest diagonal cell.
fn table1_rows(dir: &Path) -> Result<Vec<[String; 5]>> {
    use super::table1::SeedRow;
    let rows: Vec<SeedRow> = read_csv(&dir.join("table1_per_seed.csv"))?;
    let mut sigmas: Vec<f64> = rows.iter().map(|r| r.sigma_train_cm).collect();
    sigmas.sort_by(f64::total_cmp);
    sigmas.dedup();
    let (lo, hi) = (sigmas[0], sigmas[sigmas.len() - 1]);
    let count = |train: f64, test: f64| -> (u64, u64) {
        rows.iter()
            .filter(|r| r.sigma_train_cm == train && r.sigma_test_cm == test)
            .fold((0, 0), |(k, n), r| {
                (
                    k + (r.success_rate * r.trials as f64).round() as u64,
                    n + r.trials as u64,
                )
            })
    };
    let rate = |(k, n): (u64, u64)| k as f64 / n.max(1) as f64;
    let (wide, narrow) = (count(hi, hi), count(lo, hi));
    let p = fisher_exact(wide.0, wide.1, narrow.0, narrow.1);
    let h = cohen_h(rate(wide), rate(narrow));
    let column = sigmas
        .iter()
        .map(|&s| format!("{:.2}", rate(count(s, hi))))
        .collect::<Vec<_>>()
        .join(" < ");
    Ok(vec![
        [
            format!("Table I: at test σ {hi} cm, training with more variance generalises better"),
            "0.40 < 0.60 < 0.80 (train σ 0.5 / 1 / 5 cm)".into(),
            column,
            format!(
                "train {hi} against train {lo} cm at test {hi} cm: {}/{} vs {}/{}, Fisher {}, h = {h:+.2}",
                wide.0,
                wide.1,
                narrow.0,
                narrow.1,
                p_text(p)
            ),
            verdict(p, h).into(),
        ],
        [
            format!("Table I: trained and tested at σ {hi} cm"),
            "0.80 (\"does not go above 0.8\")".into(),
            format!("{:.2}", rate(wide)),
            "level".into(),
            level_word(wide.0, wide.1, 0.80, PAPER_EVAL_N),
        ],
    ])
}

/// Fig. 7: per grasp, initial → learned on the same fresh positions of every session (`fresh.csv`; McNemar,
/// Holm over the grasps), and the learned levels against the paper's.
fn fig7_row(dir: &Path) -> Result<[String; 5]> {
    use super::fig7::{FreshRow, GraspRow};
    let grasps: Vec<GraspRow> = read_csv(&dir.join("grasps.csv"))?;
    let fresh: Vec<FreshRow> = read_csv(&dir.join("fresh.csv"))?;
    // Trials per session: the initial policy's, over the (grasp, seed) pairs.
    let sessions: std::collections::BTreeSet<(&str, u64)> =
        fresh.iter().map(|t| (t.grasp.as_str(), t.seed)).collect();
    let per_session =
        fresh.iter().filter(|t| t.policy == "initial").count() / sessions.len().max(1);
    let mut tests = Vec::new();
    for g in &grasps {
        let trials: Vec<&FreshRow> = fresh.iter().filter(|t| t.grasp == g.grasp).collect();
        let pairs: Vec<(bool, bool)> = trials
            .iter()
            .filter(|t| t.policy == "initial")
            .filter_map(|i| {
                trials
                    .iter()
                    .find(|l| l.policy == "learned" && l.seed == i.seed && l.index == i.index)
                    .map(|l| (i.success, l.success))
            })
            .collect();
        tests.push((g.grasp.clone(), Paired::of(&pairs)));
    }
    let holm_p = holm(&tests.iter().map(|x| x.1.p).collect::<Vec<_>>());
    let learns = tests
        .iter()
        .zip(&holm_p)
        .filter(|(x, &p)| verdict(p, x.1.h()) == "**reproduced**")
        .count();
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
                .map(|(g, t)| format!("{g} {:.2} → {:.2}", t.before, t.after))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        format!(
            "McNemar per grasp, Holm over {}: {learns} learn, {backwards} end below their start; ends against \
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

/// Beyond the paper: the optimisers' final success on fresh positions, paired by seed against the
/// reference (Holm over every comparison, as `comparison.csv` gives).
fn optimizers_row(dir: &Path) -> Result<[String; 5]> {
    use super::optimizers::ComparisonRow;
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
    let significant: Vec<String> = tested
        .iter()
        .zip(&holm_p)
        .filter(|(_, &p)| p < LEVEL)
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
            "paired t by seed against {reference}, Holm over {} comparisons",
            tested.len()
        ),
        if significant.is_empty() {
            format!("none differs from {reference}")
        } else {
            format!("differs from {reference}: {}", significant.join(", "))
        },
    ])
}

/// Beyond the paper: learning for the true uncertainty against learning for one Gaussian, on the same
/// fresh draws (McNemar, Holm over the cases).
fn uncertainty_row(dir: &Path) -> Result<[String; 5]> {
    use super::uncertainty::PositionRow;
    let rows: Vec<PositionRow> = read_csv(&dir.join("positions.csv"))?;
    let mut cases: Vec<&str> = Vec::new();
    for r in &rows {
        if !cases.contains(&r.case.as_str()) {
            cases.push(&r.case);
        }
    }
    let tests: Vec<(&str, Paired)> = cases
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
            (c, Paired::of(&pairs))
        })
        .collect();
    let holm_p = holm(&tests.iter().map(|x| x.1.p).collect::<Vec<_>>());
    Ok([
        "Beyond: learning for the true uncertainty vs for one Gaussian (true / Gaussian)".into(),
        "—".into(),
        tests
            .iter()
            .map(|(c, t)| format!("{c} {:.2} / {:.2}", t.after, t.before))
            .collect::<Vec<_>>()
            .join(", "),
        format!(
            "McNemar on the same draws, Holm over {}: {}",
            tests.len(),
            tests
                .iter()
                .zip(&holm_p)
                .map(|((c, t), p)| format!("{c} h = {:+.2}, Holm {}", t.h(), p_text(*p)))
                .collect::<Vec<_>>()
                .join("; ")
        ),
        tests
            .iter()
            .zip(&holm_p)
            .map(|((c, t), &p)| {
                let word = if p >= LEVEL {
                    "no significant difference"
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

/// Beyond the paper: the object benchmark in one row (the generated table has the objects).
fn objects_row(dir: &Path) -> Result<[String; 5]> {
    use super::objects::{compare, ResultRow, TrialRow, GAIN, GOOD_END};
    let results: Vec<ResultRow> = read_csv(&dir.join("objects.csv"))?;
    let trials: Vec<TrialRow> = read_csv(&dir.join("fresh.csv"))?;
    let compared = compare(&results, &trials);
    let enough = compared.iter().filter(|r| r.learned_enough()).count();
    let learns = compared
        .iter()
        .filter(|r| r.p_holm < LEVEL && r.learned > r.initial)
        .count();
    let backwards = compared
        .iter()
        .filter(|r| r.p_holm < LEVEL && r.learned < r.initial)
        .count();
    Ok([
        "Beyond: objects of one's own, each from the planner's first grasp".into(),
        "—".into(),
        compared
            .iter()
            .map(|r| format!("{} {:.2} → {:.2}", r.object, r.initial, r.learned))
            .collect::<Vec<_>>()
            .join(", "),
        format!(
            "McNemar on the same fresh positions, Holm over {}: {learns} learn, {backwards} significantly \
             backwards",
            compared.len()
        ),
        format!(
            "{enough} of {} gain ≥ {GAIN} or end ≥ {GOOD_END} (the objects table below)",
            compared.len()
        ),
    ])
}

#[cfg(test)]
mod tests {
    use super::{level_word, verdict, Paired};

    #[test]
    fn the_verdict_rule() {
        assert_eq!(verdict(0.01, 0.9), "**reproduced**");
        assert_eq!(verdict(0.2, 0.5), "direction only");
        assert_eq!(verdict(0.01, -0.9), "not reproduced");
        assert_eq!(verdict(0.01, 0.1), "not reproduced", "too small an effect");
        assert_eq!(verdict(f64::NAN, 0.5), "direction only");
    }

    #[test]
    fn a_level_is_judged_at_the_papers_n() {
        // 233 of 240 against the paper's 20 of 20: not distinguishable; 120 of 240 is.
        assert!(level_word(233, 240, 1.0, 20).starts_with("consistent"));
        assert!(level_word(120, 240, 1.0, 20).starts_with("lower"));
        assert!(level_word(240, 240, 0.5, 20).starts_with("higher"));
    }

    #[test]
    fn the_paired_test_finds_learning_and_not_shuffled_labels() {
        // 60 positions: 40 grasped before, 58 after, the 18 gained ones among the 20 missed before.
        let pairs: Vec<(bool, bool)> = (0..60).map(|i| (i < 40, i < 58)).collect();
        let learned = Paired::of(&pairs);
        assert!(learned.p < 1e-4 && learned.h() > 0.3);
        assert_eq!(verdict(learned.p, learned.h()), "**reproduced**");
        // The same outcomes with before/after swapped at random for each position: no direction left.
        let mut state = 12345u64;
        let shuffled: Vec<(bool, bool)> = pairs
            .iter()
            .map(|&(a, b)| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                if state >> 63 == 1 {
                    (b, a)
                } else {
                    (a, b)
                }
            })
            .collect();
        let s = Paired::of(&shuffled);
        assert!(s.p > 0.05, "shuffled labels: p = {}", s.p);
        assert_ne!(verdict(s.p, s.h()), "**reproduced**");
    }
}
