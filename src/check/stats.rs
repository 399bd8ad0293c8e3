//! Exact one-sided tests of a drop in a success rate, and Holm's step-down correction.
//!
//! - Paired (the same positions in both runs): McNemar's exact test. Of the n paired trials, `b` succeed
//!   in the baseline only and `c` in the candidate only; under "no drop" each discordant pair is a fair
//!   coin, so `b ~ Binomial(b + c, 1/2)` and the p value of a drop is `P(X ≥ b)`.
//! - Unpaired (different positions, or only counts known): Fisher's exact test on the 2 × 2 table of
//!   counts. Given both totals, the candidate's successes are hypergeometric under "the same rate", and the
//!   p value of a drop is `P(X ≤ k_candidate)`.
//! - A practical margin m (a drop of at most m is no regression) enters both tests as a credit to the
//!   candidate: ⌈m·n⌉ successes are added to its count (paired: to `c`, the pairs it alone succeeds in;
//!   unpaired: to `k_candidate`, at most `n_candidate`) before the test. An observed drop of at most m then
//!   leaves the credited candidate at or above the baseline, whose p value is ≥ 1/2, so it cannot alarm.
//!   The credited test is a shifted null (H0: drop ≤ m, tested at its boundary by the shifted counts), not
//!   an exact test of it (Farrington–Manning's score test would be asymptotic); with m = 0 it is the exact
//!   test above.
//! - Holm: with m p values sorted ascending, `p_(i)` is adjusted to `max_{j ≤ i} min(1, (m − j + 1) p_(j))`;
//!   a cell is a drop when its adjusted p ≤ α. This holds the family-wise false-alarm rate at α for any
//!   dependence between the cells.
//!
//! ## References
//! - Q. McNemar. *Note on the sampling error of the difference between correlated proportions or
//!   percentages.* Psychometrika 12(2), 1947 (exact form: the conditional binomial on discordant pairs).
//! - R. A. Fisher. *Statistical Methods for Research Workers*, 1934, §21.02 (the exact test of a 2 × 2 table).
//! - S. Holm. *A simple sequentially rejective multiple test procedure.* Scand. J. Statistics 6(2), 1979.

use crate::stats::ln_choose;

/// `Σ exp(terms)` computed around its largest term, so that many tiny terms do not underflow to 0.
fn sum_exp(terms: impl Iterator<Item = f64>) -> f64 {
    let t: Vec<f64> = terms.filter(|x| x.is_finite()).collect();
    let Some(top) = t.iter().cloned().reduce(f64::max) else {
        return 0.0;
    };
    top.exp() * t.iter().map(|x| (x - top).exp()).sum::<f64>()
}

/// `P(X ≥ b)` for `X ~ Binomial(n, 1/2)`: the exact binomial (sign) test, upper tail.
pub(crate) fn binomial_half_upper(b: u64, n: u64) -> f64 {
    if b == 0 {
        return 1.0;
    }
    if b > n {
        return 0.0;
    }
    let ln2n = n as f64 * std::f64::consts::LN_2;
    sum_exp((b..=n).map(|i| ln_choose(n, i) - ln2n)).min(1.0)
}

/// McNemar's exact one-sided p value of a drop: `b` pairs succeed in the baseline only, `c` in the
/// candidate only.
pub(crate) fn mcnemar_drop(b: u64, c: u64) -> f64 {
    binomial_half_upper(b, b + c)
}

/// Fisher's exact one-sided p value of a drop from `k1` of `n1` (baseline) to `k2` of `n2` (candidate):
/// `P(X ≤ k2)` with X the candidate's successes, hypergeometric given both totals.
pub(crate) fn fisher_drop(k1: u64, n1: u64, k2: u64, n2: u64) -> f64 {
    let (n, k) = (n1 + n2, k1 + k2);
    if n1 == 0 || n2 == 0 {
        return 1.0;
    }
    let lo = k.saturating_sub(n1);
    if k2 < lo {
        return 0.0;
    }
    let denom = ln_choose(n, n2);
    sum_exp((lo..=k2.min(k)).map(|x| ln_choose(k, x) + ln_choose(n - k, n2 - x) - denom)).min(1.0)
}

/// The successes a margin `m` credits a count over `n` trials: ⌈m·n⌉ (a tiny tolerance keeps 0.05 × 20
/// at 1, not 2 from rounding).
pub(crate) fn margin_credit(margin: f64, n: u64) -> u64 {
    if margin <= 0.0 {
        return 0;
    }
    (margin * n as f64 - 1e-9).ceil().max(0.0) as u64
}

/// Holm's step-down adjusted p values, in the input's order.
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]).then(a.cmp(&b)));
    let mut adjusted = vec![1.0; m];
    let mut running: f64 = 0.0;
    for (i, &idx) in order.iter().enumerate() {
        running = running.max(((m - i) as f64 * p[idx]).min(1.0));
        adjusted[idx] = running;
    }
    adjusted
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }

    #[test]
    fn mcnemar_is_the_binomial_tail_of_discordant_pairs() {
        close(mcnemar_drop(5, 0), 1.0 / 32.0);
        // b = 4, c = 1: P(X ≥ 4 | 5) = (5 + 1) / 32.
        close(mcnemar_drop(4, 1), 6.0 / 32.0);
        close(mcnemar_drop(0, 0), 1.0);
        close(mcnemar_drop(0, 7), 1.0);
        // Symmetric: b = c gives P(X ≥ n/2) > 1/2.
        assert!(mcnemar_drop(3, 3) > 0.5);
        // Large n: 60 of 100 discordant pairs against the candidate, normal approximation ≈ 0.028.
        let p = mcnemar_drop(60, 40);
        assert!((0.025..0.031).contains(&p), "{p}");
    }

    #[test]
    fn fisher_matches_the_tea_tasting_table() {
        // 3 of 4 vs 1 of 4: P(X ≤ 1) = (1 + 16) / 70.
        close(fisher_drop(3, 4, 1, 4), 17.0 / 70.0);
        // All vs none of 5: 1 / C(10, 5).
        close(fisher_drop(5, 5, 0, 5), 1.0 / 252.0);
        close(fisher_drop(4, 4, 4, 4), 1.0);
        // No drop: the candidate higher.
        assert!(fisher_drop(1, 10, 9, 10) > 0.99);
        // Equal rates: at least 1/2.
        assert!(fisher_drop(17, 20, 17, 20) >= 0.5);
        // Unequal n, sums to 1 over the support.
        let total: f64 = (0..=7)
            .map(|x| {
                fisher_drop(5, 9, x, 7)
                    - if x == 0 {
                        0.0
                    } else {
                        fisher_drop(5, 9, x - 1, 7)
                    }
            })
            .sum();
        close(total, 1.0);
    }

    #[test]
    fn holm_steps_down_and_stays_monotone() {
        let a = holm(&[0.01, 0.04, 0.03]);
        close(a[0], 0.03);
        close(a[1], 0.06);
        close(a[2], 0.06);
        let b = holm(&[0.5, 0.001]);
        close(b[1], 0.002);
        close(b[0], 0.5);
        assert!(holm(&[]).is_empty());
        close(holm(&[0.9, 0.9, 0.9])[0], 1.0);
    }

    #[test]
    fn margin_credit_rounds_up() {
        assert_eq!(margin_credit(0.0, 20), 0);
        assert_eq!(margin_credit(0.05, 20), 1);
        assert_eq!(margin_credit(0.05, 100), 5);
        assert_eq!(margin_credit(0.05, 30), 2);
    }
}
