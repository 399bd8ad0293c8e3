//! # Statistics for the figures
//!
//! The few tests and intervals the paper reports (Stulp et al. 2011, Sec. V-B): Welch's t-test between the
//! two spread fingers' joint angles per time step (Fig. 5), Pearson's R with its p-value for the adaptation
//! of the end-effector to α (Fig. 4B/C), mean ± 95 % t-intervals for learning curves over seeds, and
//! Spearman's rank correlation for the grasp qualities against success (Fig. 7), with an exact permutation
//! p-value for the few grasps of a figure.
//!
//! The Student t CDF goes through the regularised incomplete beta function
//! `I_x(a, b)`, evaluated with Lentz's continued fraction, and `ln Γ` with a Lanczos approximation (g = 7,
//! 9 coefficients); quantiles invert the CDF by bisection.
//!
//! ## References
//! - B. L. Welch. *The generalization of "Student's" problem when several different population variances are
//!   involved.* Biometrika 34(1/2), 1947. doi:10.2307/2332510
//! - W. H. Press et al. *Numerical Recipes*, 3rd ed., Sec. 6.1 (gamma), 6.4 (incomplete beta), 5.2 (Lentz),
//!   14.6 (Spearman's rank-order correlation; ties get their mean rank).
//! - C. Spearman. *The proof and measurement of association between two things.* American Journal of
//!   Psychology 15(1):72–101, 1904. doi:10.2307/1412159

/// Natural log of the gamma function, x > 0 (Lanczos, relative error ≈ 1e-15).
pub fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x) Γ(1 − x) = π / sin(πx).
        return (std::f64::consts::PI / (std::f64::consts::PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Continued fraction of the incomplete beta function (modified Lentz).
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    const EPS: f64 = 1e-15;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..=500 {
        let m = m as f64;
        let m2 = 2.0 * m;
        // One Lentz step for the even, then the odd coefficient: returns the factor on h.
        let mut step = |aa: f64| {
            d = 1.0 + aa * d;
            if d.abs() < TINY {
                d = TINY;
            }
            c = 1.0 + aa / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            d * c
        };
        h *= step(m * (b - m) * x / ((qam + m2) * (a + m2)));
        let del = step(-(a + m) * (qab + m) * x / ((a + m2) * (qap + m2)));
        h *= del;
        if (del - 1.0).abs() < EPS {
            break;
        }
    }
    h
}

/// The regularised incomplete beta function `I_x(a, b)`, a, b > 0, x in [0, 1] (NaN outside).
pub fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if !(a > 0.0 && b > 0.0 && (0.0..=1.0).contains(&x)) {
        return f64::NAN;
    }
    if x == 0.0 || x == 1.0 {
        return x;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    let front = ln_front.exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_cf(a, b, x) / a
    } else {
        1.0 - front * beta_cf(b, a, 1.0 - x) / b
    }
}

/// The CDF of Student's t distribution with `df` > 0 degrees of freedom (NaN for bad input).
pub fn student_t_cdf(t: f64, df: f64) -> f64 {
    if df.is_nan() || df <= 0.0 || t.is_nan() {
        return f64::NAN;
    }
    if t.is_infinite() {
        return if t > 0.0 { 1.0 } else { 0.0 };
    }
    let tail = 0.5 * two_sided_p(t, df);
    if t > 0.0 {
        1.0 - tail
    } else {
        tail
    }
}

/// The two-sided p-value of a t statistic: P(|T| ≥ |t|).
pub fn two_sided_p(t: f64, df: f64) -> f64 {
    if df.is_nan() || df <= 0.0 || t.is_nan() {
        return f64::NAN;
    }
    let t2 = t * t;
    // P(|T| ≥ |t|) = I_{df/(df+t²)}(df/2, 1/2) = 1 − I_{t²/(df+t²)}(1/2, df/2); the second form keeps its
    // precision for small |t|, where df/(df+t²) rounds to 1.
    let p = if t2 < df {
        1.0 - incomplete_beta(0.5, df / 2.0, t2 / (df + t2))
    } else {
        incomplete_beta(df / 2.0, 0.5, df / (df + t2))
    };
    p.clamp(0.0, 1.0)
}

/// The `q`-quantile of Student's t with `df` degrees of freedom, q in (0, 1) (bisection to 1e-12).
pub fn student_t_quantile(q: f64, df: f64) -> f64 {
    if !(q > 0.0 && q < 1.0 && df > 0.0) {
        return f64::NAN;
    }
    let (mut lo, mut hi) = (-1.0, 1.0);
    while student_t_cdf(lo, df) > q {
        lo *= 2.0;
    }
    while student_t_cdf(hi, df) < q {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if student_t_cdf(mid, df) < q {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-12 * hi.abs().max(1.0) {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// Arithmetic mean (NaN for no values).
pub fn mean(xs: &[f64]) -> f64 {
    if xs.is_empty() {
        return f64::NAN;
    }
    xs.iter().sum::<f64>() / xs.len() as f64
}

/// Unbiased sample variance (NaN for fewer than two values).
pub fn variance(xs: &[f64]) -> f64 {
    if xs.len() < 2 {
        return f64::NAN;
    }
    let m = mean(xs);
    xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (xs.len() - 1) as f64
}

/// A mean with its two-sided t confidence interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanInterval {
    /// The mean.
    pub mean: f64,
    /// Lower bound (equal to the mean for one value).
    pub low: f64,
    /// Upper bound (equal to the mean for one value).
    pub high: f64,
    /// Number of values.
    pub n: usize,
}

/// Mean and 95 % t-interval (`mean ± t_{0.975, n−1} · s / √n`); one value gives a zero-width interval.
pub fn mean_ci95(xs: &[f64]) -> MeanInterval {
    mean_ci(xs, 0.95)
}

/// Mean and two-sided `level` t-interval, level in (0, 1).
pub fn mean_ci(xs: &[f64], level: f64) -> MeanInterval {
    let m = mean(xs);
    let n = xs.len();
    if n < 2 {
        return MeanInterval {
            mean: m,
            low: m,
            high: m,
            n,
        };
    }
    let half =
        student_t_quantile(0.5 + level / 2.0, (n - 1) as f64) * (variance(xs) / n as f64).sqrt();
    MeanInterval {
        mean: m,
        low: m - half,
        high: m + half,
        n,
    }
}

/// The result of a two-sample test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TTest {
    /// The t statistic (a − b).
    pub t: f64,
    /// Degrees of freedom (Welch–Satterthwaite).
    pub df: f64,
    /// Two-sided p-value (NaN when both samples have zero variance, or fewer than two values each).
    pub p: f64,
}

/// Welch's unequal-variance t-test between samples `a` and `b` (each at least two values).
pub fn welch_t_test(a: &[f64], b: &[f64]) -> TTest {
    let nan = TTest {
        t: f64::NAN,
        df: f64::NAN,
        p: f64::NAN,
    };
    if a.len() < 2 || b.len() < 2 {
        return nan;
    }
    let (va, vb) = (variance(a) / a.len() as f64, variance(b) / b.len() as f64);
    let se2 = va + vb;
    if se2.is_nan() || se2 <= 0.0 {
        return nan;
    }
    let t = (mean(a) - mean(b)) / se2.sqrt();
    let df = se2 * se2 / (va * va / (a.len() - 1) as f64 + vb * vb / (b.len() - 1) as f64);
    TTest {
        t,
        df,
        p: two_sided_p(t, df),
    }
}

/// The paired t-test of `a` against `b` (same length, one pair per seed): `t = mean(d) / (sd(d)/√n)` on the
/// differences `d = a − b`, `n − 1` degrees of freedom. With fewer than two pairs everything is NaN; when
/// every difference is the same, `t` is 0 (`p` = 1) if they are all 0, else ±∞ (`p` = 0).
pub fn paired_t_test(a: &[f64], b: &[f64]) -> TTest {
    let nan = TTest {
        t: f64::NAN,
        df: f64::NAN,
        p: f64::NAN,
    };
    if a.len() != b.len() || a.len() < 2 {
        return nan;
    }
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let n = d.len() as f64;
    let (m, v) = (mean(&d), variance(&d));
    if !(m.is_finite() && v.is_finite()) {
        return nan;
    }
    let df = n - 1.0;
    if v <= 0.0 {
        let t = if m == 0.0 {
            0.0
        } else {
            m.signum() * f64::INFINITY
        };
        return TTest {
            t,
            df,
            p: if m == 0.0 { 1.0 } else { 0.0 },
        };
    }
    let t = m / (v / n).sqrt();
    TTest {
        t,
        df,
        p: two_sided_p(t, df),
    }
}

/// Pearson's correlation with its two-sided p-value (t = R √((n−2)/(1−R²)), n − 2 degrees of freedom).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correlation {
    /// Pearson's R.
    pub r: f64,
    /// Two-sided p-value of R ≠ 0 (NaN for n < 3).
    pub p: f64,
    /// Number of pairs.
    pub n: usize,
}

/// Pearson's R between `x` and `y` (same length; NaN when either is constant).
pub fn pearson(x: &[f64], y: &[f64]) -> Correlation {
    let n = x.len().min(y.len());
    let (x, y) = (&x[..n], &y[..n]);
    let (mx, my) = (mean(x), mean(y));
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    let r = if sxx > 0.0 && syy > 0.0 {
        (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0)
    } else {
        f64::NAN
    };
    let p = if n < 3 || r.is_nan() {
        f64::NAN
    } else if r.abs() >= 1.0 {
        0.0
    } else {
        let df = (n - 2) as f64;
        two_sided_p(r * (df / (1.0 - r * r)).sqrt(), df)
    };
    Correlation { r, p, n }
}

/// Ranks 1..=n of `x`, ties sharing their mean rank.
pub fn ranks(x: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut out = vec![0.0; x.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && x[order[j + 1]] == x[order[i]] {
            j += 1;
        }
        let rank = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            out[k] = rank;
        }
        i = j + 1;
    }
    out
}

/// Up to this many pairs, [`spearman`]'s p-value is exact (all n! orderings); above, the t approximation.
pub const SPEARMAN_EXACT_MAX: usize = 8;

/// Spearman's ρ between `x` and `y` (Pearson's R of their ranks, ties at their mean rank) with a two-sided
/// p-value: for n ≤ [`SPEARMAN_EXACT_MAX`] the exact permutation p (the share of the n! orderings of `y`'s
/// ranks whose |ρ| is at least the observed one), above it the t approximation of [`pearson`]. NaN values
/// drop their pair; ρ is NaN when either side is constant, p is NaN for n < 3.
pub fn spearman(x: &[f64], y: &[f64]) -> Correlation {
    let (x, y): (Vec<f64>, Vec<f64>) = x
        .iter()
        .zip(y)
        .filter(|(a, b)| !a.is_nan() && !b.is_nan())
        .map(|(a, b)| (*a, *b))
        .unzip();
    let (rx, ry) = (ranks(&x), ranks(&y));
    let c = pearson(&rx, &ry);
    let n = c.n;
    if n < 3 || c.r.is_nan() || n > SPEARMAN_EXACT_MAX {
        return c;
    }
    let observed = c.r.abs() - 1e-12;
    let mut perm = ry.clone();
    let (mut total, mut extreme) = (0usize, 0usize);
    // Heap's algorithm: every ordering of y's ranks once.
    let mut count = vec![0usize; n];
    let mut visit = |p: &[f64]| {
        total += 1;
        if pearson(&rx, p).r.abs() >= observed {
            extreme += 1;
        }
    };
    visit(&perm);
    let mut i = 0;
    while i < n {
        if count[i] < i {
            if i % 2 == 0 {
                perm.swap(0, i);
            } else {
                perm.swap(count[i], i);
            }
            visit(&perm);
            count[i] += 1;
            i = 0;
        } else {
            count[i] = 0;
            i += 1;
        }
    }
    Correlation {
        p: extreme as f64 / total as f64,
        ..c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) {
        assert!((a - b).abs() <= tol, "{a} vs {b} (tolerance {tol})");
    }

    #[test]
    fn ln_gamma_of_integers_and_half() {
        // Γ(5) = 24, Γ(1/2) = √π, Γ(10) = 362880.
        close(ln_gamma(5.0), 24f64.ln(), 1e-13);
        close(ln_gamma(0.5), std::f64::consts::PI.sqrt().ln(), 1e-13);
        close(ln_gamma(10.0), 362_880f64.ln(), 1e-12);
    }

    #[test]
    fn t_cdf_matches_closed_forms_for_1_and_2_dof() {
        // df = 1 is the Cauchy distribution: F(t) = 1/2 + atan(t)/π; df = 2: F(t) = 1/2 + t / (2√(2 + t²)).
        for t in [-7.0, -1.3, -0.2, 0.0, 0.4, 1.0, 3.5, 40.0] {
            close(
                student_t_cdf(t, 1.0),
                0.5 + f64::atan(t) / std::f64::consts::PI,
                1e-12,
            );
            close(
                student_t_cdf(t, 2.0),
                0.5 + t / (2.0 * (2.0 + t * t).sqrt()),
                1e-12,
            );
        }
    }

    #[test]
    fn t_quantiles_match_tables() {
        // Two-sided 95 % critical values from any t table (scipy.stats.t.ppf(0.975, df)):
        // df 1: 12.7062047, df 4: 2.7764451, df 9: 2.2621572, df 29: 2.0452296; and the normal limit 1.959964.
        close(student_t_quantile(0.975, 1.0), 12.706_204_7, 1e-6);
        close(student_t_quantile(0.975, 4.0), 2.776_445_1, 1e-6);
        close(student_t_quantile(0.975, 9.0), 2.262_157_2, 1e-6);
        close(student_t_quantile(0.975, 29.0), 2.045_229_6, 1e-6);
        close(student_t_quantile(0.975, 1e7), 1.959_964, 1e-5);
        close(student_t_quantile(0.5, 3.0), 0.0, 1e-10);
    }

    #[test]
    fn t_cdf_matches_numerical_integration_for_fractional_dof() {
        // Simpson integration of the t density for a Welch-like df = 5.8824.
        let df: f64 = 5.882_352_941;
        let c = (ln_gamma((df + 1.0) / 2.0) - ln_gamma(df / 2.0)).exp()
            / (df * std::f64::consts::PI).sqrt();
        let pdf = |x: f64| c * (1.0 + x * x / df).powf(-(df + 1.0) / 2.0);
        let (a, b, n) = (0.0, 1.897_366_596, 20_000);
        let h = (b - a) / n as f64;
        let mut s = pdf(a) + pdf(b);
        for i in 1..n {
            s += pdf(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        let integral = s * h / 3.0;
        close(student_t_cdf(b, df), 0.5 + integral, 1e-10);
    }

    #[test]
    fn welch_on_a_worked_example() {
        // a = 1..5 (mean 3, var 2.5), b = 2, 4, .., 10 (mean 6, var 10): se = √(0.5 + 2) = √2.5,
        // t = −3/√2.5 = −1.8973666, df = 2.5² / (0.5²/4 + 2²/4) = 5.8823529 (scipy ttest_ind equal_var=False).
        let r = welch_t_test(&[1.0, 2.0, 3.0, 4.0, 5.0], &[2.0, 4.0, 6.0, 8.0, 10.0]);
        close(r.t, -3.0 / 2.5f64.sqrt(), 1e-12);
        close(r.df, 6.25 / 1.0625, 1e-12);
        close(r.p, 2.0 * student_t_cdf(r.t, r.df), 1e-14);
        assert!(r.p > 0.1 && r.p < 0.12, "p = {}", r.p);
        assert!(welch_t_test(&[1.0, 1.0], &[1.0, 1.0]).p.is_nan());
    }

    #[test]
    fn pearson_reproduces_the_papers_p_values() {
        // Fig. 4B/C: four distributions, R = 0.998 gives p = 0.002 and R = 0.992 gives p = 0.008 (df = 2, where
        // the two-sided p is exactly 1 − t/√(2 + t²)).
        for (r, paper_p) in [(0.998f64, 0.002), (0.992, 0.008)] {
            let t = r * (2.0 / (1.0 - r * r)).sqrt();
            let p = two_sided_p(t, 2.0);
            close(p, 1.0 - t / (2.0 + t * t).sqrt(), 1e-12);
            close(p, paper_p, 5e-4);
        }
        let c = pearson(&[0.0, 1.0, 2.0, 3.0], &[1.0, 3.0, 5.0, 7.0]);
        close(c.r, 1.0, 1e-15);
        assert_eq!(c.p, 0.0);
        // x = 1..5, y = 2, 4, 5, 4, 5: R = 6 / √(10 · 6) = 0.7745967, t = 2.1213203, df 3, p = 0.1240
        let c = pearson(&[1.0, 2.0, 3.0, 4.0, 5.0], &[2.0, 4.0, 5.0, 4.0, 5.0]);
        close(c.r, 6.0 / 60f64.sqrt(), 1e-12);
        close(c.p, two_sided_p(1.5f64.sqrt() * 3f64.sqrt(), 3.0), 1e-9);
        assert!(pearson(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]).r.is_nan());
    }

    #[test]
    fn mean_interval() {
        // 1..5: mean 3, s = √2.5, half width t_{0.975,4} · s/√5 = 2.7764451 · 0.7071068 = 1.9632432.
        let m = mean_ci95(&[1.0, 2.0, 3.0, 4.0, 5.0]);
        close(m.mean, 3.0, 1e-15);
        close(m.high - m.mean, 1.963_243_2, 1e-6);
        let one = mean_ci95(&[0.4]);
        assert_eq!((one.low, one.high), (0.4, 0.4));
    }

    #[test]
    fn spearman_of_monotone_and_tied_data() {
        // A monotone but non-linear relation has ρ = 1 (Pearson's R would be below 1).
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        let y = [1.0, 4.0, 9.0, 16.0, 100.0];
        let c = spearman(&x, &y);
        close(c.r, 1.0, 1e-12);
        // Exact p for n = 5 and |ρ| = 1: 2 of the 120 orderings (ascending, descending) = 1/60.
        close(c.p, 2.0 / 120.0, 1e-12);
        close(spearman(&x, &[5.0, 4.0, 3.0, 2.0, 1.0]).r, -1.0, 1e-12);
        // Ties take their mean rank: ranks of (10, 20, 20, 30) are (1, 2.5, 2.5, 4).
        assert_eq!(ranks(&[10.0, 20.0, 20.0, 30.0]), vec![1.0, 2.5, 2.5, 4.0]);
        // Textbook value without ties: x = (1..=5), y = (2, 1, 4, 3, 5): ρ = 1 − 6·Σd²/(n(n²−1)) = 1 − 24/120
        // = 0.8; the exact p is checked against an independent count with the same Σd² formula over a
        // recursive enumeration of the 120 orderings.
        let c = spearman(&x, &[2.0, 1.0, 4.0, 3.0, 5.0]);
        close(c.r, 0.8, 1e-12);
        let mut brute = 0;
        let idx = [0usize, 1, 2, 3, 4];
        let mut all = Vec::new();
        permutations(&idx, &mut Vec::new(), &mut all);
        for p in &all {
            let d2: f64 = p
                .iter()
                .enumerate()
                .map(|(i, &r)| ((i as f64) - r as f64).powi(2))
                .sum();
            if (1.0 - 6.0 * d2 / 120.0).abs() >= 0.8 - 1e-12 {
                brute += 1;
            }
        }
        assert_eq!(all.len(), 120);
        close(c.p, brute as f64 / 120.0, 1e-12);
        // NaNs drop their pair; a constant side gives NaN.
        assert_eq!(
            spearman(&[1.0, f64::NAN, 2.0, 3.0], &[1.0, 5.0, 2.0, 3.0]).n,
            3
        );
        assert!(spearman(&x, &[1.0; 5]).r.is_nan());
    }

    fn permutations(rest: &[usize], head: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if rest.is_empty() {
            out.push(head.clone());
        }
        for i in 0..rest.len() {
            let mut r = rest.to_vec();
            let v = r.remove(i);
            head.push(v);
            permutations(&r, head, out);
            head.pop();
        }
    }
}
