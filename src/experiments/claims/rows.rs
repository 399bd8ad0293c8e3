//! The summary table's rows: one function per experiment, each row a claim of the paper (or of an
//! experiment beyond it) with our measurement, its test and the verdict ([`super::verdict`]).

use std::path::Path;

use super::*;
use crate::experiments::fig4::p_text;
use crate::experiments::{read_csv, Result};
use crate::stats::{cohen_h, fisher_exact, holm};

pub(super) fn fig3_rows(dir: &Path, literal: bool) -> Result<Vec<[String; 5]>> {
    use crate::experiments::fig3::{Config, FreshRow};
    let config = crate::experiments::analyse::Resolved::<Config>::read(dir)?.config;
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
pub(super) fn fresh_pairs(dir: &Path) -> Result<Option<Vec<Pairs>>> {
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

/// The paper's evaluation positions per learning session (Sec. IV: 20, sampled once per session).
const PAPER_EVAL_N: u64 = 20;

/// The fresh-position target of the learned Fig. 3 policies (issue 26: ≥ 0.95 at 0/45/135°).
const FRESH_TARGET: f64 = 0.95;

/// The number of seeds of the run in `dir`.
fn config_seeds(dir: &Path) -> Result<usize> {
    Ok(
        crate::experiments::analyse::Resolved::<toml::Value>::read(dir)?
            .seeds
            .len(),
    )
}

/// Fig. 4B and 4C in one row: the verdicts of the table below.
pub(super) fn fig4_row(dir: &Path) -> Result<[String; 5]> {
    use crate::experiments::fig4::{
        fig4_points, fig4_tests, yaw_trend_within_seeds, AdaptationRow,
    };
    let adapt: Vec<AdaptationRow> = read_csv(&dir.join("adaptation.csv"))?;
    let (all, _) = fig4_points(&adapt);
    let t = fig4_tests(&all);
    let c = t.along_alpha.statistic / (2.0 * t.n as f64).sqrt();
    // 4B's verdict is the trend within seeds: a seed's sessions share their exploration noise, so the
    // seed is a block (the pooled Pearson beside it).
    let (r_within, p_within) = yaw_trend_within_seeds(&adapt);
    Ok([
        "Fig. 4B (yaw follows α) and 4C (displacement along α)".into(),
        "R = 0.998 and 0.992 (n = 4)".into(),
        format!(
            "4B: R (yaw, α) within seeds = {r_within:.2}, pooled {:.2}; 4C: mean resultant along α {:.2} (n = {})",
            t.yaw_pearson.r, c, t.n
        ),
        format!(
            "4B: linear trend of the yaw on α within seeds, permutation {} (pooled Pearson {}); 4C: V-test {} \
             (the table below)",
            p_text(p_within),
            p_text(t.yaw_pearson.p),
            p_text(t.along_alpha.p)
        ),
        format!(
            "4B {}, 4C {}",
            verdict_sized(p_within, r_within, r_within, PAPER_YAW_R),
            verdict(t.along_alpha.p, c)
        ),
    ])
}

/// Fig. 5: the span's growth (a one-sample t-test over sessions, its size against the paper's) and the
/// F1/F2 difference on the same policies (paired).
pub(super) fn fig5_rows(dir: &Path) -> Result<Vec<[String; 5]>> {
    use crate::experiments::fig5::{FlexRow, SpanSummaryRow};
    use crate::stats::{mean, two_sided_p, variance};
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
            verdict_sized(p0, d, m, PAPER_SPAN_PCT).to_string(),
        ],
        fingers_row(dir, &flex)?,
    ])
}

/// One policy's F1 and F2 flexion at every time step, rad.
type Fingers = (Vec<f64>, Vec<f64>);

/// Fig. 5's F1 and F2 flexion of every learned policy (the Fig. 3 sessions that Fig. 5 analyses, from
/// their `policy_final.json`: the DMP's hand targets, no simulation), per time step.
fn finger_flex(dir: &Path) -> Result<Option<Vec<Fingers>>> {
    let sessions = dir.join("..").join("fig3");
    if !sessions.join("sessions").is_dir() {
        return Ok(None);
    }
    let mut out = Vec::new();
    for s in sessions_named(&sessions, "alpha_")? {
        let path = s.join("policy_final.json");
        let text = std::fs::read_to_string(&path).map_err(|e| crate::experiments::io(&path, e))?;
        let bad = |message: String| crate::experiments::ExperimentError::BadResult {
            path: path.clone(),
            message,
        };
        let policy = crate::grasp::GraspPolicy::from_json(&text).map_err(|e| bad(e.to_string()))?;
        let hand = policy
            .movement(&policy.params())
            .map_err(|e| bad(e.to_string()))?
            .hand;
        out.push((
            hand.iter().map(|h| h[1]).collect(),
            hand.iter().map(|h| h[2]).collect(),
        ));
    }
    Ok(Some(out))
}

/// Fig. 5: F1 and F2 differ. The same 12 policies give both fingers, so the test is paired: F2 − F1 (positive:
/// F1, the upper finger, more open, the paper's direction) at the paper's t = 2.0 s, where the paper saw
/// them differ, and per time step with Holm over the steps.
fn fingers_row(dir: &Path, flex: &[crate::experiments::fig5::FlexRow]) -> Result<[String; 5]> {
    let claim = "Fig. 5: the spread fingers F1, F2 differ".to_string();
    let paper = "p < 0.05 around t = 2.0 s (F1, the upper finger, more open)".to_string();
    let Some(fingers) = finger_flex(dir)? else {
        let raw = flex.iter().filter(|r| r.p < LEVEL).count();
        return Ok([
            claim,
            paper,
            format!("{raw} of {} steps with Welch p < {LEVEL}", flex.len()),
            "Welch per step (no Fig. 3 sessions to pair)".into(),
            "not judged".into(),
        ]);
    };
    let steps = fingers.iter().map(|f| f.0.len()).min().unwrap_or(0);
    let dt = if flex.len() > 1 {
        flex[1].t - flex[0].t
    } else {
        0.01
    };
    let at = |k: usize| -> (Vec<f64>, Vec<f64>) {
        (
            fingers.iter().map(|f| f.1[k]).collect(),
            fingers.iter().map(|f| f.0[k]).collect(),
        )
    };
    let tests: Vec<(f64, f64)> = (0..steps)
        .map(|k| {
            let (f2, f1) = at(k);
            paired_difference(&f2, &f1)
        })
        .collect();
    let holm_p = holm(
        &tests
            .iter()
            .map(|t| if t.0.is_nan() { 1.0 } else { t.0 })
            .collect::<Vec<_>>(),
    );
    let significant = (0..steps)
        .filter(|&k| holm_p[k] < LEVEL && tests[k].1 > 0.0)
        .count();
    let k2 = ((2.0 / dt).round() as usize).min(steps.saturating_sub(1));
    let (f2, f1) = at(k2);
    let (p2, d2) = tests[k2];
    let positive = f2.iter().zip(&f1).filter(|(a, b)| a > b).count();
    let mean_diff = crate::stats::mean(&f2.iter().zip(&f1).map(|(a, b)| a - b).collect::<Vec<_>>());
    Ok([
        claim,
        paper,
        format!(
            "at t = 2.0 s F2 − F1 = {mean_diff:+.3} rad, F1 more open in {positive} of {} policies",
            f1.len()
        ),
        format!(
            "paired t at t = 2.0 s: {}, d = {d2:+.2}; per step (paired, Holm over the {steps} steps): \
             {significant} with F1 significantly more open",
            p_text(p2)
        ),
        verdict(p2, d2).to_string(),
    ])
}

/// The paper's growth of the maximum finger span, % (Fig. 5).
const PAPER_SPAN_PCT: f64 = 31.0;

/// The finger swap: each swapped policy against the learned one on the same positions.
pub(super) fn finger_swap_row(dir: &Path) -> Result<[String; 5]> {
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

/// Fig. 6: the good cells per seed and the failures inside them.
/// The paper's good area in Fig. 6: positions with success ≥ 0.95.
const PAPER_FIG6_GOOD: usize = 13;

pub(super) fn fig6_row(dir: &Path) -> Result<[String; 5]> {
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
    let gain = (learned.iter().sum::<usize>() as f64 - initial.iter().sum::<usize>() as f64) / n;
    format!(
        "{word}: {m:.1} vs {PAPER_FIG6_GOOD} good cells per seed (t-test over {} seeds, {}); learning adds \
         {gain:.1} per seed",
        good.len(),
        p_text(p)
    )
}

#[cfg(test)]
pub(super) fn fig6_verdict_for_test(learned: &[usize], initial: &[usize]) -> String {
    fig6_verdict(learned, initial)
}

/// The paper's Fig. 6: positions where the initial policy succeeds at ≥ 0.9.
const PAPER_FIG6_INITIAL: usize = 1;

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
        Self::read(dir, positions)?.ok_or_else(|| crate::experiments::ExperimentError::BadResult {
            message: format!("no trials on {positions} positions at the widest test σ"),
            path,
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
pub(super) fn table1_column(dir: &Path) -> Result<(String, String)> {
    let t = Table1::read_required(dir, "evaluation")?;
    Ok((ordering_text(&t.rates), p_text(t.by_seed.p)))
}

/// Table I: the ordering at the widest test σ (trained wide against trained narrow) on the paper's
/// evaluation positions and on fresh ones, and the level of the widest diagonal cell.
pub(super) fn table1_rows(dir: &Path) -> Result<Vec<[String; 5]>> {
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

/// Fig. 7: per grasp, initial → learned on the same fresh positions of every session (`fresh.csv`; McNemar,
/// Holm over the grasps), and the learned levels against the paper's.
pub(super) fn fig7_row(dir: &Path) -> Result<[String; 5]> {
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

/// Beyond the paper: the optimisers' final success on fresh positions, paired by seed against the
/// reference (Holm over every comparison, as `comparison.csv` gives).
pub(super) fn optimizers_row(dir: &Path) -> Result<[String; 5]> {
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
    let h_of = |r: &ComparisonRow| cohen_h(r.final_success, r.final_success - r.diff_vs_reference);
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

/// Beyond the paper: learning for the true uncertainty against learning for one Gaussian, on the same
/// fresh draws (McNemar, Holm over the cases).
pub(super) fn uncertainty_row(dir: &Path) -> Result<[String; 5]> {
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
        "Beyond: learning for the true uncertainty vs for one Gaussian (true / Gaussian)".into(),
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

/// Beyond the paper: the object benchmark in one row (the generated table has the objects).
pub(super) fn objects_row(dir: &Path) -> Result<[String; 5]> {
    use crate::experiments::objects::{compare, ResultRow, TrialRow, GOOD_END};
    let results: Vec<ResultRow> = read_csv(&dir.join("objects.csv"))?;
    let trials: Vec<TrialRow> = read_csv(&dir.join("fresh.csv"))?;
    let criterion =
        crate::experiments::analyse::Resolved::<crate::experiments::objects::Config>::read(dir)?
            .config
            .criterion();
    let compared = compare(&results, &trials, criterion);
    let what = match criterion {
        crate::grasp::SuccessCriterion::Pickup => "pick-up",
        crate::grasp::SuccessCriterion::Planned => "3 mm",
    };
    let enough = compared
        .iter()
        .filter(|r| r.learned >= GOOD_END - 1e-12)
        .count();
    let mean = crate::stats::mean(&compared.iter().map(|r| r.learned).collect::<Vec<_>>());
    let learns = compared
        .iter()
        .filter(|r| r.p_holm < LEVEL && cohen_h(r.learned, r.initial) >= MIN_EFFECT)
        .count();
    let backwards = compared
        .iter()
        .filter(|r| r.p_holm < LEVEL && r.learned < r.initial)
        .count();
    Ok([
        "Beyond: objects of one's own, each from the planner's first grasp".into(),
        "—".into(),
        format!(
            "{what}: {}",
            compared
                .iter()
                .map(|r| format!("{} {:.2} → {:.2}", r.object, r.initial, r.learned))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        format!(
            "McNemar on the same fresh positions, Holm over {}: {learns} learn (h ≥ {MIN_EFFECT}), {backwards} \
             significantly backwards",
            compared.len()
        ),
        format!(
            "{enough} of {} end ≥ {GOOD_END} {what}, mean {mean:.2} (the objects table below)",
            compared.len()
        ),
    ])
}

#[cfg(test)]
mod fresh_tests {
    use super::fresh_pairs;

    #[test]
    fn fresh_trials_pair_each_draw_within_its_session() {
        let tmp = tempfile::tempdir().unwrap();
        assert!(fresh_pairs(tmp.path()).unwrap().is_none(), "an older run");
        let mut text = String::from("alpha_deg,seed,policy,index,dx_cm,dy_cm,success,lift,fault\n");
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
