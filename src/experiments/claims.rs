//! # How a claim is judged
//!
//! The rule every verdict of results/README.md follows ([`verdict`], written at the top of that README),
//! and the tests and texts the claims share: paired before/after outcomes (McNemar, Cohen's h), the same
//! clustered by session or seed, a level against the paper's at its n (Fisher), p values and orderings as
//! text. Each experiment's rows of the summary table are its own (`claim::rows` in its module, named by
//! its [`About`](super::experiment::About)); the README's tables are assembled in [`super::readme`].
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644

use std::path::Path;

use super::common::{io, read_csv, Result};
use crate::stats::{cohen_h, fisher_exact};

/// The paper's evaluation positions per learning session (Sec. IV: 20, sampled once per session).
pub(crate) const PAPER_EVAL_N: u64 = 20;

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

/// A claim's verdict when the paper gives its effect's size in the units of ours (`size` against
/// `paper_size`, both in the paper's direction): as [`verdict`], except that a significant effect smaller
/// than half the paper's is **direction only, far smaller** rather than reproduced.
pub(crate) fn verdict_sized(p: f64, effect: f64, size: f64, paper_size: f64) -> &'static str {
    match verdict(p, effect) {
        "**reproduced**" if size < paper_size / 2.0 => "direction only, far smaller",
        v => v,
    }
}

/// The paired comparison of two quantities measured on the same policies (Fig. 5's F1 and F2 at one time
/// step): the paired t-test of `a − b` against 0, and Cohen's d of the differences (positive: `a` larger).
pub(crate) fn paired_difference(a: &[f64], b: &[f64]) -> (f64, f64) {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let t = crate::stats::paired_t_test(a, b);
    let sd = crate::stats::variance(&d).sqrt();
    (t.p, crate::stats::mean(&d) / sd)
}

/// The success of each evaluation position before learning (update 0) and after it (the last update) in
/// a session's `evaluation.csv`: pairs on the same positions.
pub(crate) fn first_last(session: &Path) -> Result<Vec<(bool, bool)>> {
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
pub(crate) fn sessions_named(dir: &Path, prefix: &str) -> Result<Vec<std::path::PathBuf>> {
    let root = dir.join("sessions");
    let mut out: Vec<std::path::PathBuf> = std::fs::read_dir(&root)
        .map_err(|e| io(&root, e))?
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
pub(crate) struct Paired {
    pub(crate) n: usize,
    pub(crate) before: f64,
    pub(crate) after: f64,
    pub(crate) only_before: u64,
    pub(crate) only_after: u64,
    pub(crate) p: f64,
}

impl Paired {
    pub(crate) fn of(pairs: &[(bool, bool)]) -> Paired {
        let n = pairs.len();
        let rate = |f: fn(&(bool, bool)) -> bool| {
            pairs.iter().filter(|x| f(x)).count() as f64 / n.max(1) as f64
        };
        let (b, c, p) = crate::stats::mcnemar(pairs.iter().copied());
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
    pub(crate) fn h(&self) -> f64 {
        cohen_h(self.after, self.before)
    }

    /// "b only `first`, c only `second`, McNemar p, h".
    pub(crate) fn text(&self, first: &str, second: &str) -> String {
        format!(
            "{} only {first}, {} only {second}, McNemar {}, h = {:+.2}",
            self.only_before,
            self.only_after,
            p_text(self.p),
            self.h()
        )
    }
}

/// The (first, second) outcome of every trial the two sides share, grouped by cluster (a session or a seed,
/// in the order the first side's trials meet them): `first` and `second` pick each side's trials, `cluster`
/// and `id` pair a trial of the first side with the second side's. The pooled pairs are the groups'
/// concatenation.
pub(crate) fn pairs_by_cluster<T, C: PartialEq, I: PartialEq>(
    trials: &[T],
    first: impl Fn(&T) -> bool,
    second: impl Fn(&T) -> bool,
    cluster: impl Fn(&T) -> C,
    id: impl Fn(&T) -> I,
    success: impl Fn(&T) -> bool,
) -> Vec<Vec<(bool, bool)>> {
    let mut groups: Vec<(C, Vec<(bool, bool)>)> = Vec::new();
    for a in trials.iter().filter(|t| first(t)) {
        let (c, i) = (cluster(a), id(a));
        let Some(b) = trials
            .iter()
            .find(|t| second(t) && cluster(t) == c && id(t) == i)
        else {
            continue;
        };
        let pair = (success(a), success(b));
        match groups.iter_mut().find(|(k, _)| *k == c) {
            Some((_, g)) => g.push(pair),
            None => groups.push((c, vec![pair])),
        }
    }
    groups.into_iter().map(|(_, g)| g).collect()
}

/// The cluster-level test beside a pooled McNemar: the outcomes of one session (or seed) share a policy, so
/// pooling them over sessions treats them as independent. Here each cluster gives its two success rates, and
/// the paired t-test over the clusters asks whether the second is higher than the first.
pub(crate) struct Clustered {
    /// Clusters.
    pub(crate) n: usize,
    /// The paired t-test's two-sided p (NaN with fewer than two clusters).
    pub(crate) p: f64,
    /// Clusters whose second rate is higher, and lower.
    pub(crate) higher: usize,
    pub(crate) lower: usize,
}

impl Clustered {
    pub(crate) fn of(groups: &[Vec<(bool, bool)>]) -> Clustered {
        let rate = |g: &[(bool, bool)], second: bool| {
            g.iter().filter(|x| if second { x.1 } else { x.0 }).count() as f64
                / g.len().max(1) as f64
        };
        let a: Vec<f64> = groups.iter().map(|g| rate(g, false)).collect();
        let b: Vec<f64> = groups.iter().map(|g| rate(g, true)).collect();
        let t = crate::stats::paired_t_test(&b, &a);
        Clustered {
            n: groups.len(),
            p: if t.p.is_nan() { 1.0 } else { t.p },
            higher: a.iter().zip(&b).filter(|(x, y)| y > x).count(),
            lower: a.iter().zip(&b).filter(|(x, y)| y < x).count(),
        }
    }

    /// "per session (paired t over 12): p = 0.480, 5 higher, 6 lower".
    pub(crate) fn text(&self, cluster: &str) -> String {
        format!(
            "per {cluster} (paired t over {}): {}, {} higher, {} lower",
            self.n,
            p_text(self.p),
            self.higher,
            self.lower
        )
    }
}

/// A level the paper reports (a rate of `paper_n` trials) against ours (`k` of `n`): Fisher's exact test at
/// the paper's n. **consistent** when the two do not differ at [`LEVEL`]; else higher or lower.
pub(crate) fn level_word(k: u64, n: u64, paper_rate: f64, paper_n: u64) -> String {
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
pub(crate) fn rate_of(pairs: &[(bool, bool)], after: bool) -> (u64, u64) {
    let k = pairs
        .iter()
        .filter(|x| if after { x.1 } else { x.0 })
        .count() as u64;
    (k, pairs.len() as u64)
}

/// The Summary table: one row per claim of the paper (and our own "beyond" rows) for which the experiment
/// folders exist, each number from the files, each verdict by the rules of results/README.md.
/// `p = 0.012`, or `p < 0.001` below what three decimals show.
/// `p = 0.012`, or `p < 0.001`.
pub(crate) fn p_text(p: f64) -> String {
    if p < 0.001 {
        "p < 0.001".into()
    } else {
        format!("p = {p:.3}")
    }
}

/// The number of seeds of the run in `dir`.
pub(crate) fn config_seeds(dir: &Path) -> Result<usize> {
    Ok(
        crate::experiments::record::Resolved::<toml::Value>::read(dir)?
            .seeds
            .len(),
    )
}

/// "1 180": an integer with a space between thousands, as the prose writes them.
pub(crate) fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

/// Rates in order, joined by the relation each adjacent pair has: "0.87 = 0.87 < 0.92". The relation is
/// that of the values themselves (equal within 1e-9 is a tie); when two values that differ would print
/// alike at two decimals, all are printed with three, so that what is printed shows the relation.
pub(crate) fn ordering_text(values: &[f64]) -> String {
    let tie = |a: f64, b: f64| (a - b).abs() <= 1e-9;
    let hidden = values
        .windows(2)
        .any(|w| !tie(w[0], w[1]) && format!("{:.2}", w[0]) == format!("{:.2}", w[1]));
    let digits = if hidden { 3 } else { 2 };
    let mut s = String::new();
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            let u = values[i - 1];
            s.push_str(if tie(u, *v) {
                " = "
            } else if u < *v {
                " < "
            } else {
                " > "
            });
        }
        s.push_str(&format!("{v:.digits$}"));
    }
    s
}

/// A change printed with its sign, rounded only after it was compared with `threshold`: two decimals,
/// or three when two would put it on the other side of the threshold (+0.147 against 0.15 is "+0.147",
/// not "+0.15"). For the object benchmark's change column, whose table its own issue regenerates.
#[allow(dead_code)]
pub(crate) fn change_text(change: f64, threshold: f64) -> String {
    let two = format!("{change:+.2}");
    let rounded: f64 = two.parse().unwrap_or(change);
    if (rounded >= threshold) != (change >= threshold - 1e-12) {
        format!("{change:+.3}")
    } else {
        two
    }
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
    fn the_cluster_test_finds_learning_in_every_session_and_not_one_seeds() {
        use super::Clustered;
        // 12 sessions of 20 positions, each learning 4 positions and losing 1: every session gains.
        let session = |gain: usize, loss: usize| -> Vec<(bool, bool)> {
            (0..20)
                .map(|i| match i {
                    i if i < gain => (false, true),
                    i if i < gain + loss => (true, false),
                    i => (i % 2 == 0, i % 2 == 0),
                })
                .collect()
        };
        let learning: Vec<Vec<(bool, bool)>> = (0..12).map(|_| session(4, 1)).collect();
        let c = Clustered::of(&learning);
        assert!(c.p < 1e-6 && c.higher == 12, "p {}", c.p);
        // One session gains 18 and the others, shuffled, gain or lose alike: pooled McNemar sees the one
        // session's gain, the cluster test does not.
        let mut one: Vec<Vec<(bool, bool)>> = (0..11)
            .map(|i| {
                if i % 2 == 0 {
                    session(2, 0)
                } else {
                    session(0, 2)
                }
            })
            .collect();
        one.push(session(18, 0));
        let pooled = Paired::of(&one.concat());
        assert!(pooled.p < 0.05, "pooled p {}", pooled.p);
        let c = Clustered::of(&one);
        assert!(c.p > 0.05, "cluster p {}", c.p);
    }

    #[test]
    fn a_far_smaller_effect_is_direction_only() {
        use super::verdict_sized;
        // Fig. 5's span: significant, d 0.79, but +1.1 % against the paper's +31 %.
        assert_eq!(
            verdict_sized(0.019, 0.79, 1.1, 31.0),
            "direction only, far smaller"
        );
        assert_eq!(verdict_sized(0.019, 0.79, 16.0, 31.0), "**reproduced**");
        assert_eq!(verdict_sized(0.2, 0.79, 16.0, 31.0), "direction only");
        assert_eq!(verdict_sized(0.01, -0.9, 16.0, 31.0), "not reproduced");
    }

    /// A stream of uniform numbers in [0, 1) for the synthetic data (a fixed LCG).
    fn uniform(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn the_paired_finger_test_finds_a_lead_the_unpaired_one_misses() {
        use super::paired_difference;
        // 12 policies whose fingers differ a lot between policies (SD 0.1 rad) but F1 leads F2 by 0.03 rad
        // in each (± 0.01): paired, the lead is found; Welch, it drowns in the spread between policies.
        let mut s = 7u64;
        let base: Vec<f64> = (0..12)
            .map(|_| 1.0 + 0.35 * (uniform(&mut s) - 0.5))
            .collect();
        let f2: Vec<f64> = base
            .iter()
            .map(|b| b + 0.03 + 0.02 * (uniform(&mut s) - 0.5))
            .collect();
        let (p, d) = paired_difference(&f2, &base);
        assert!(p < 1e-4 && d > 1.0, "paired p {p}, d {d}");
        assert_eq!(verdict(p, d), "**reproduced**");
        assert!(crate::stats::welch_t_test(&f2, &base).p > 0.05);
        // The same fingers with F1 and F2 swapped at random in each policy: no lead left.
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for (i, (x, y)) in f2.iter().zip(&base).enumerate() {
            if [0, 2, 3, 6, 9, 11].contains(&i) {
                a.push(*y);
                b.push(*x);
            } else {
                a.push(*x);
                b.push(*y);
            }
        }
        let (p, d) = paired_difference(&a, &b);
        assert!(p > 0.05, "shuffled: p {p}, d {d}");
        assert_ne!(verdict(p, d), "**reproduced**");
    }

    #[test]
    fn the_yaw_trend_test_finds_yaw_proportional_to_alpha() {
        use crate::stats::pearson;
        // Fig. 4B's design: α ∈ {0, 45, 90, 135}°, 3 seeds; yaw = k α plus noise a tenth of the range.
        let mut s = 11u64;
        let alpha: Vec<f64> = (0..12).map(|i| [0.0, 45.0, 90.0, 135.0][i % 4]).collect();
        let yaw: Vec<f64> = alpha
            .iter()
            .map(|a| 0.004 * a + 0.05 * (uniform(&mut s) - 0.5))
            .collect();
        let c = pearson(&alpha, &yaw);
        assert!(c.p < 1e-4 && c.r > 0.9, "{c:?}");
        assert_eq!(super::verdict_sized(c.p, c.r, c.r, 0.998), "**reproduced**");
        // The doubled-angle correlation of the old test cannot see it: 2α of 0° and 180° are one axis.
        let rho = crate::stats::fisher_lee(
            &yaw,
            &alpha
                .iter()
                .map(|a| (2.0 * a).to_radians())
                .collect::<Vec<_>>(),
        );
        assert!(rho.abs() < 0.5 * c.r, "ρ {rho} against R {}", c.r);
        // The same yaws with α shuffled over the sessions: no trend.
        let order = [5, 2, 9, 0, 11, 7, 3, 10, 1, 8, 4, 6];
        let shuffled: Vec<f64> = order.iter().map(|&i| alpha[i]).collect();
        let c = pearson(&shuffled, &yaw);
        assert!(c.p > 0.05, "shuffled: {c:?}");
    }

    #[test]
    fn the_within_seed_trend_test_sees_a_trend_that_seed_offsets_hide() {
        use crate::stats::{pearson, within_strata_permutation_p, within_strata_r};
        // Fig. 4B's design with goal yaw learned (issue 40): each seed offsets all its yaws (it shares the
        // exploration noise of its sessions) by more than α moves them.
        let mut s = 7u64;
        let alpha: Vec<f64> = (0..12).map(|i| [0.0, 45.0, 90.0, 135.0][i % 4]).collect();
        let seeds: Vec<u64> = (0..12).map(|i| 1 + i as u64 / 4).collect();
        let offset = |seed: u64| [0.0, 0.012, -0.02][seed as usize - 1];
        let yaw: Vec<f64> = alpha
            .iter()
            .zip(&seeds)
            .map(|(a, &sd)| 0.0001 * a + offset(sd) + 0.004 * (uniform(&mut s) - 0.5))
            .collect();
        let pooled = pearson(&alpha, &yaw);
        assert!(
            pooled.p > 0.05,
            "the seeds' offsets hide it pooled: {pooled:?}"
        );
        let r = within_strata_r(&alpha, &yaw, &seeds);
        let p = within_strata_permutation_p(&alpha, &yaw, &seeds, 20_000, 23);
        assert!(r > 0.8 && p < 0.01, "within seeds: R {r}, p {p}");
        // α shuffled within each seed: the test finds nothing.
        let order = [2, 0, 3, 1, 5, 7, 4, 6, 9, 8, 11, 10];
        let shuffled: Vec<f64> = order.iter().map(|&i| alpha[i]).collect();
        let p = within_strata_permutation_p(&shuffled, &yaw, &seeds, 20_000, 23);
        assert!(p > 0.05, "shuffled within seeds: p {p}");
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
