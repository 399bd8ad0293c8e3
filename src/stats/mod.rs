//! # Statistics for the figures
//!
//! The few tests and intervals the paper reports (Stulp et al. 2011, Sec. V-B): Welch's t-test between the
//! two spread fingers' joint angles per time step (Fig. 5), Pearson's R with its p-value for the adaptation
//! of the end-effector to α (Fig. 4B/C), mean ± 95 % t-intervals for learning curves over seeds, and
//! Spearman's rank correlation for the grasp qualities against success (Fig. 7), with an exact permutation
//! p-value for the few grasps of a figure.
//!
//! Beyond the paper's tests, those its data call for (issue 23): circular statistics for directions and
//! axial data (lines without sense, analysed on doubled angles): the mean direction, the Rayleigh test of
//! uniformity, the V-test against a given direction, and the circular–circular correlations of
//! Jammalamadaka–SenGupta and of Fisher–Lee; a permutation test of any statistic over the labels of one variable (exact for n ≤ 8, else
//! Monte Carlo on a ChaCha8 stream); McNemar's test on paired binary outcomes (exact binomial); and Holm's
//! step-down correction for several comparisons. The normal CDF goes through `erfc` (Numerical Recipes'
//! Chebyshev fit, fractional error < 1.2e-7).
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
//! - J. H. Zar. *Biostatistical Analysis*, 5th ed., 2010, Ch. 26–27: mean angle, Rayleigh's z with the
//!   p-value approximation of Eq. 27.4 (Greenwood & Durand 1955), the V-test (Eq. 27.5–27.6), axial data
//!   by doubling angles (Sec. 26.8); Example 27.1 is a unit test here.
//! - S. R. Jammalamadaka, A. SenGupta. *Topics in Circular Statistics*, World Scientific 2001, Sec. 8.2: the
//!   circular–circular correlation r_c and its asymptotic normal test.
//! - N. I. Fisher, A. J. Lee. *A correlation coefficient for circular data.* Biometrika 70(2):327–332,
//!   1983. doi:10.1093/biomet/70.2.327
//! - Q. McNemar. *Note on the sampling error of the difference between correlated proportions or
//!   percentages.* Psychometrika 12(2):153–157, 1947. doi:10.1007/BF02295996
//! - S. Holm. *A simple sequentially rejective multiple test procedure.* Scandinavian Journal of Statistics
//!   6(2):65–70, 1979.
//! - W. H. Press et al. *Numerical Recipes in C*, 2nd ed., Sec. 6.2 (`erfcc`).
//!
//! Beyond tests: the capture window of a grasp along one axis and the share of a Gaussian a window of its
//! width can catch ([`capture_window`], [`window_ceiling`]; issue 36).

mod circular;
mod exact;
mod window;

pub use circular::*;
pub use exact::*;
pub use window::*;

/// Natural log of the gamma function, x > 0 (Lanczos, relative error ≈ 1e-15).
pub(crate) fn ln_gamma(x: f64) -> f64 {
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
pub(crate) fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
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
pub(crate) fn student_t_cdf(t: f64, df: f64) -> f64 {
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
pub(crate) fn two_sided_p(t: f64, df: f64) -> f64 {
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
pub(crate) fn student_t_quantile(q: f64, df: f64) -> f64 {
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
    invert_increasing(|x| student_t_cdf(x, df), q, lo, hi)
}

/// The `x` in `[lo, hi]` at which the increasing `f` reaches `target`, by bisection (200 halvings at most,
/// stopping at a relative width of 1e-12); the bracket must hold it.
pub(crate) fn invert_increasing(f: impl Fn(f64) -> f64, target: f64, lo: f64, hi: f64) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < target {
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
pub(crate) struct MeanInterval {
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
pub(crate) fn mean_ci95(xs: &[f64]) -> MeanInterval {
    mean_ci(xs, 0.95)
}

/// Mean and two-sided `level` t-interval, level in (0, 1).
pub(crate) fn mean_ci(xs: &[f64], level: f64) -> MeanInterval {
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
pub(crate) struct TTest {
    /// The t statistic (a − b).
    pub t: f64,
    /// Degrees of freedom (Welch–Satterthwaite).
    pub df: f64,
    /// Two-sided p-value (NaN when both samples have zero variance, or fewer than two values each).
    pub p: f64,
}

/// Welch's unequal-variance t-test between samples `a` and `b` (each at least two values).
pub(crate) fn welch_t_test(a: &[f64], b: &[f64]) -> TTest {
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
pub(crate) fn paired_t_test(a: &[f64], b: &[f64]) -> TTest {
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

/// The complementary error function (Numerical Recipes' `erfcc`, fractional error < 1.2e-7).
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// The standard normal CDF Φ(x).
pub(crate) fn normal_cdf(x: f64) -> f64 {
    0.5 * erfc(-x / std::f64::consts::SQRT_2)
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

    #[test]
    fn normal_cdf_matches_tables() {
        close(normal_cdf(0.0), 0.5, 1e-7);
        close(normal_cdf(1.959_964), 0.975, 1e-7);
        close(normal_cdf(-1.644_854), 0.05, 1e-7);
        close(normal_cdf(3.0), 0.998_650_1, 1e-7);
    }

    const DEG: f64 = std::f64::consts::PI / 180.0;

    #[test]
    fn rayleigh_reproduces_zars_example_27_1() {
        // Zar (2010), Example 27.1: eight directions; r = 0.8252, z = 5.448; p from Eq. 27.4 (hand-computed).
        let a: Vec<f64> = [45.0, 55.0, 81.0, 96.0, 110.0, 117.0, 132.0, 154.0]
            .iter()
            .map(|d| d * DEG)
            .collect();
        let t = rayleigh(&a);
        close(t.sample.rbar, 0.825_218, 1e-6);
        close(t.statistic, 5.447_875, 1e-5);
        close(t.sample.mean / DEG, 98.987_752, 1e-5);
        close(t.p, 0.001_851_64, 1e-7);
        // Directions spread evenly: r̄ = 0, p = 1.
        let even: Vec<f64> = (0..6).map(|k| k as f64 * 60.0 * DEG).collect();
        let t = rayleigh(&even);
        assert!(t.sample.rbar < 1e-12 && t.p > 0.999, "{t:?}");
    }

    #[test]
    fn v_test_on_zars_data_against_90_degrees() {
        // Hand-computed: V = Σ cos(θᵢ − 90°) = 6.520684, u = V √(2/8) = 3.260342, p = 1 − Φ(u).
        let a: Vec<f64> = [45.0, 55.0, 81.0, 96.0, 110.0, 117.0, 132.0, 154.0]
            .iter()
            .map(|d| d * DEG)
            .collect();
        let t = v_test(&a, 90.0 * DEG);
        close(t.statistic, 3.260_342, 1e-6);
        close(t.p, 0.000_556_39, 1e-6);
        // Against the opposite direction the same data give no evidence.
        assert!(v_test(&a, -90.0 * DEG).p > 0.99);
    }

    #[test]
    fn axial_mean_treats_opposite_directions_as_one_line() {
        let lines = [10.0 * DEG, 190.0 * DEG, -170.0 * DEG, 10.0 * DEG];
        let m = axial_mean(&lines);
        close(m.mean / DEG, 10.0, 1e-9);
        close(m.rbar, 1.0, 1e-12);
        // As directions they nearly cancel.
        assert!(circular_mean(&lines).rbar < 1e-12);
    }

    /// The two samples of angles (radians) of the hand-computed circular correlations below.
    fn hand_computed_pair() -> (Vec<f64>, Vec<f64>) {
        let rad = |v: [f64; 8]| v.iter().map(|d| d * DEG).collect::<Vec<f64>>();
        (
            rad([10.0, 40.0, 70.0, 100.0, 150.0, 200.0, 260.0, 330.0]),
            rad([20.0, 30.0, 95.0, 90.0, 170.0, 230.0, 250.0, 300.0]),
        )
    }

    #[test]
    fn circular_correlation_on_a_hand_computed_example() {
        // Computed independently from the definition (plain Python, math module).
        let (x, y) = hand_computed_pair();
        let c = circular_correlation(&x, &y);
        close(c.r, 0.932_186_416, 1e-8);
        close(c.p, 0.031_826_67, 1e-6);
        // Rotating either sample leaves it unchanged; reversing one flips its sign.
        let shifted: Vec<f64> = y.iter().map(|v| v + 1.0).collect();
        close(circular_correlation_r(&x, &shifted), c.r, 1e-12);
        let reversed: Vec<f64> = y.iter().map(|v| -v).collect();
        close(circular_correlation_r(&x, &reversed), -c.r, 1e-12);
    }

    #[test]
    fn fisher_lee_on_a_hand_computed_example() {
        // From the definition, in plain Python (math module): 0.892476.
        let (x, y) = hand_computed_pair();
        close(fisher_lee(&x, &y), 0.892_475_830, 1e-8);
        // Doubled axes spread evenly round the circle (no mean direction): rotated copies correlate 1,
        // reflected ones −1.
        let a: Vec<f64> = [0.0, 45.0, 90.0, 135.0]
            .iter()
            .map(|d| 2.0 * d * DEG)
            .collect();
        let b: Vec<f64> = a.iter().map(|v| v + 10.0 * DEG).collect();
        close(fisher_lee(&a, &b), 1.0, 1e-12);
        let c: Vec<f64> = a.iter().map(|v| -v).collect();
        close(fisher_lee(&a, &c), -1.0, 1e-12);
        assert!(circular_correlation_r(&a, &b).is_nan());
        assert!(fisher_lee(&a, &[0.3; 4]).is_nan());
    }

    #[test]
    fn permutation_p_exact_and_sampled() {
        // Exact over the 120 orderings of 5 pairs: 4 reach |r| = 0.9525 (hand-enumerated in Python).
        let x: Vec<f64> = [10.0, 40.0, 70.0, 100.0, 150.0]
            .iter()
            .map(|d| d * DEG)
            .collect();
        let y: Vec<f64> = [20.0, 30.0, 95.0, 90.0, 170.0]
            .iter()
            .map(|d| d * DEG)
            .collect();
        let p = permutation_p(&x, &y, circular_correlation_r, 0, 0);
        close(p, 4.0 / 120.0, 1e-12);
        // Pearson on 3 increasing pairs: the identity and the reversal reach |R| = 1, 2 of 6.
        let p = permutation_p(
            &[1.0, 2.0, 3.0],
            &[1.0, 2.0, 3.0],
            |a, b| pearson(a, b).r,
            0,
            0,
        );
        close(p, 2.0 / 6.0, 1e-12);
        // Sampled (n = 12): a perfect linear relation is reached by almost no shuffle; pure noise often.
        let a: Vec<f64> = (0..12).map(|i| i as f64).collect();
        let p = permutation_p(&a, &a, |u, v| pearson(u, v).r, 20_000, 7);
        assert!(p < 0.001, "{p}");
        let noise = [
            3.0, -1.0, 4.0, 1.0, -5.0, 9.0, 2.0, -6.0, 5.0, 3.0, -5.0, 8.0,
        ];
        let p = permutation_p(&a, &noise, |u, v| pearson(u, v).r, 20_000, 7);
        let exact_t = pearson(&a, &noise).p;
        assert!((p - exact_t).abs() < 0.05, "{p} vs t-test {exact_t}");
    }

    #[test]
    fn mcnemar_exact_binomial() {
        // 17 vs 3 discordant pairs: 2 (1 + 20 + 190 + 1140) / 2²⁰ = 0.002577 (hand-computed).
        close(mcnemar_exact(17, 3), 2.0 * 1351.0 / 1_048_576.0, 1e-12);
        close(mcnemar_exact(3, 17), 2.0 * 1351.0 / 1_048_576.0, 1e-12);
        close(mcnemar_exact(0, 4), 0.125, 1e-12);
        close(mcnemar_exact(5, 5), 1.0, 1e-12);
        close(mcnemar_exact(0, 0), 1.0, 0.0);
        // Large counts stay finite: 20 vs 101 (Python's exact integer sum: 3.2919e-14).
        close(mcnemar_exact(20, 101) / 3.291_899_2e-14, 1.0, 1e-6);
    }

    #[test]
    fn holm_adjusts_step_down() {
        // m = 4: sorted 0.005, 0.01, 0.03, 0.04 → 0.02, 0.03, max(0.06, 0.03) = 0.06, max(0.04, 0.06).
        let adj = holm(&[0.01, 0.04, 0.03, 0.005]);
        for (a, b) in adj.iter().zip([0.03, 0.06, 0.06, 0.02]) {
            close(*a, b, 1e-12);
        }
        let adj = holm(&[0.5, f64::NAN, 0.9]);
        close(adj[0], 1.0, 0.0);
        assert!(adj[1].is_nan());
        close(adj[2], 1.0, 0.0);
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

    #[test]
    fn fisher_exact_matches_published_tables() {
        // Fisher's tea-tasting table [[3, 1], [1, 3]]: two-sided p = 34/70 = 0.4857 (Agresti 2002, Table 3.8).
        close(fisher_exact(3, 4, 1, 4), 34.0 / 70.0, 1e-12);
        // [[1, 9], [11, 3]] (R: fisher.test(matrix(c(1, 11, 9, 3), 2)) gives p = 0.002759).
        close(fisher_exact(1, 10, 11, 14), 0.002_759, 5e-6);
        // Symmetric in the samples, 1 for equal proportions, and 1 for an empty sample.
        close(
            fisher_exact(11, 14, 1, 10),
            fisher_exact(1, 10, 11, 14),
            1e-15,
        );
        close(fisher_exact(5, 10, 5, 10), 1.0, 1e-12);
        close(fisher_exact(0, 0, 3, 9), 1.0, 0.0);
        // All 20 of 20 against 0 of 20: 2 / C(40, 20).
        close(fisher_exact(20, 20, 0, 20), 2.0 / 137_846_528_820.0, 1e-20);
    }

    #[test]
    fn cohen_h_by_hand() {
        // 2 asin √0.5 = π / 2, 2 asin √1 = π, 2 asin 0 = 0.
        close(cohen_h(1.0, 0.5), std::f64::consts::FRAC_PI_2, 1e-12);
        close(cohen_h(0.5, 0.0), std::f64::consts::FRAC_PI_2, 1e-12);
        close(cohen_h(0.3, 0.3), 0.0, 0.0);
        assert!(cohen_h(0.82, 0.95) < 0.0);
    }
}
