//! Exact and resampling tests on counts and labels: the permutation test, McNemar's and Fisher's exact
//! tests, Cohen's h, and Holm's step-down correction (references in [`super`]).

use super::*;

/// Two-sided permutation p-value of `statistic(x, y)` against shuffles of the labels `x` (y fixed):
/// the fraction of permutations whose |statistic| reaches the observed one. Exact over all n!
/// orderings for n ≤ 8; else `samples` random orderings drawn from a ChaCha8 stream of `seed`, with
/// p = (1 + hits) / (1 + samples). NaN when the observed statistic is NaN.
pub fn permutation_p(
    x: &[f64],
    y: &[f64],
    statistic: impl Fn(&[f64], &[f64]) -> f64,
    samples: usize,
    seed: u64,
) -> f64 {
    use rand::seq::SliceRandom;
    use rand::SeedableRng;
    let n = x.len().min(y.len());
    let (x, y) = (&x[..n], &y[..n]);
    let observed = statistic(x, y).abs();
    if observed.is_nan() {
        return f64::NAN;
    }
    // Ties of the statistic with the observed value (to rounding) count as reaching it.
    let reaches = |v: f64| v.abs() >= observed - 1e-12 * observed.max(1.0);
    if n <= 8 {
        let mut order: Vec<usize> = (0..n).collect();
        let (mut hits, mut total) = (0u64, 0u64);
        let mut buf = vec![0.0; n];
        // Heap's algorithm over all orderings.
        let mut c = vec![0usize; n];
        let mut visit = |order: &[usize], hits: &mut u64, total: &mut u64| {
            for (b, &i) in buf.iter_mut().zip(order) {
                *b = x[i];
            }
            *total += 1;
            if reaches(statistic(&buf, y)) {
                *hits += 1;
            }
        };
        visit(&order, &mut hits, &mut total);
        let mut i = 0;
        while i < n {
            if c[i] < i {
                if i % 2 == 0 {
                    order.swap(0, i);
                } else {
                    order.swap(c[i], i);
                }
                visit(&order, &mut hits, &mut total);
                c[i] += 1;
                i = 0;
            } else {
                c[i] = 0;
                i += 1;
            }
        }
        return hits as f64 / total as f64;
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut shuffled = x.to_vec();
    let mut hits = 0u64;
    for _ in 0..samples {
        shuffled.shuffle(&mut rng);
        if reaches(statistic(&shuffled, y)) {
            hits += 1;
        }
    }
    (1 + hits) as f64 / (1 + samples) as f64
}

/// Pearson's R of `x` and `y` within strata: both centred on their stratum's mean (a blocked design, e.g.
/// sessions of one seed that share their noise streams), then correlated. NaN when nothing varies.
pub fn within_strata_r(x: &[f64], y: &[f64], strata: &[u64]) -> f64 {
    let n = x.len().min(y.len()).min(strata.len());
    let centred = |v: &[f64]| -> Vec<f64> {
        (0..n)
            .map(|i| {
                let same: Vec<f64> = (0..n)
                    .filter(|&j| strata[j] == strata[i])
                    .map(|j| v[j])
                    .collect();
                v[i] - mean(&same)
            })
            .collect()
    };
    let (cx, cy) = (centred(&x[..n]), centred(&y[..n]));
    let sxy: f64 = cx.iter().zip(&cy).map(|(a, b)| a * b).sum();
    let sxx: f64 = cx.iter().map(|a| a * a).sum();
    let syy: f64 = cy.iter().map(|b| b * b).sum();
    if sxx > 0.0 && syy > 0.0 {
        (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0)
    } else {
        f64::NAN
    }
}

/// Two-sided permutation p of [`within_strata_r`]: the labels `x` shuffled within each stratum only (the
/// null of no trend inside a block), `samples` orderings from a ChaCha8 stream of `seed`,
/// p = (1 + hits) / (1 + samples). NaN when the observed R is NaN.
pub(crate) fn within_strata_permutation_p(
    x: &[f64],
    y: &[f64],
    strata: &[u64],
    samples: usize,
    seed: u64,
) -> f64 {
    use rand::seq::SliceRandom;
    use rand::SeedableRng;
    let n = x.len().min(y.len()).min(strata.len());
    let observed = within_strata_r(x, y, strata).abs();
    if observed.is_nan() {
        return f64::NAN;
    }
    let mut blocks: Vec<u64> = strata[..n].to_vec();
    blocks.sort_unstable();
    blocks.dedup();
    let members: Vec<Vec<usize>> = blocks
        .iter()
        .map(|b| (0..n).filter(|&i| strata[i] == *b).collect())
        .collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut shuffled = x[..n].to_vec();
    let mut hits = 0u64;
    for _ in 0..samples {
        for m in &members {
            let mut labels: Vec<f64> = m.iter().map(|&i| x[i]).collect();
            labels.shuffle(&mut rng);
            for (&i, v) in m.iter().zip(labels) {
                shuffled[i] = v;
            }
        }
        if within_strata_r(&shuffled, y, strata).abs() >= observed - 1e-12 * observed.max(1.0) {
            hits += 1;
        }
    }
    (1 + hits) as f64 / (1 + samples) as f64
}

/// McNemar's test on paired binary outcomes, from the discordant counts `b` (first succeeds, second
/// fails) and `c` (the reverse): the exact two-sided binomial p, `min(1, 2 P(X ≤ min(b, c)))` with
/// X ~ Bin(b + c, ½) (exact at every count; 1 when there is no discordant pair).
pub(crate) fn mcnemar_exact(b: u64, c: u64) -> f64 {
    let n = b + c;
    if n == 0 {
        return 1.0;
    }
    let k = b.min(c);
    // Σ_{i ≤ k} C(n, i) / 2ⁿ in logs (n may be in the thousands).
    let tail: f64 = (0..=k)
        .map(|i| (ln_choose(n, i) - n as f64 * std::f64::consts::LN_2).exp())
        .sum();
    (2.0 * tail).min(1.0)
}

/// ln C(n, k), the log of the binomial coefficient (−∞ when k > n).
pub(crate) fn ln_choose(n: u64, k: u64) -> f64 {
    if k > n {
        return f64::NEG_INFINITY;
    }
    ln_gamma(n as f64 + 1.0) - ln_gamma(k as f64 + 1.0) - ln_gamma((n - k) as f64 + 1.0)
}

/// Fisher's exact test of two binomial proportions, `k1` of `n1` against `k2` of `n2`: the two-sided p, the
/// sum of the hypergeometric probabilities (margins fixed) of every table no more probable than the one
/// observed (relative tolerance 1e-7, as R's `fisher.test`). Fisher (1935); Agresti, *Categorical Data
/// Analysis* (2002), §3.5.1. 1 when either sample is empty.
pub(crate) fn fisher_exact(k1: u64, n1: u64, k2: u64, n2: u64) -> f64 {
    assert!(k1 <= n1 && k2 <= n2, "successes exceed trials");
    if n1 == 0 || n2 == 0 {
        return 1.0;
    }
    let (n, k) = (n1 + n2, k1 + k2);
    // P(X = x) for X, the successes in the first sample, hypergeometric with the margins fixed.
    let ln_p = |x: u64| ln_choose(n1, x) + ln_choose(n2, k - x) - ln_choose(n, k);
    let (lo, hi) = (k.saturating_sub(n2), k.min(n1));
    let observed = ln_p(k1);
    let p: f64 = (lo..=hi)
        .map(ln_p)
        .filter(|&l| l <= observed + 1e-7_f64.ln_1p())
        .map(f64::exp)
        .sum();
    p.min(1.0)
}

/// Cohen's h, the effect size of a difference of two proportions: 2 asin √p1 − 2 asin √p2 (Cohen,
/// *Statistical Power Analysis for the Behavioral Sciences*, 1988, §6.2: 0.2 small, 0.5 medium, 0.8 large).
pub(crate) fn cohen_h(p1: f64, p2: f64) -> f64 {
    2.0 * p1.clamp(0.0, 1.0).sqrt().asin() - 2.0 * p2.clamp(0.0, 1.0).sqrt().asin()
}

/// Holm's step-down adjusted p-values for `p` (same order as given): sorted ascending, the j-th
/// (0-based) of m becomes max over i ≤ j of min(1, (m − i) p₍ᵢ₎). A NaN stays NaN and does not count
/// in m.
pub fn holm(p: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..p.len()).filter(|&i| !p[i].is_nan()).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let m = order.len();
    let mut out = vec![f64::NAN; p.len()];
    let mut running: f64 = 0.0;
    for (j, &i) in order.iter().enumerate() {
        running = running.max(((m - j) as f64 * p[i]).min(1.0));
        out[i] = running;
    }
    out
}

/// McNemar's test on paired binary outcomes `(first, second)` (same position, same seed): the discordant
/// counts (first succeeds and second fails, the reverse) and the exact p.
pub fn mcnemar(pairs: impl IntoIterator<Item = (bool, bool)>) -> (u64, u64, f64) {
    let (mut b, mut c) = (0, 0);
    for (x, y) in pairs {
        match (x, y) {
            (true, false) => b += 1,
            (false, true) => c += 1,
            _ => {}
        }
    }
    (b, c, mcnemar_exact(b, c))
}
