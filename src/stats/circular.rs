//! Circular statistics for directions and axial data (lines without sense, on doubled angles): the mean
//! direction, the Rayleigh test, the V-test, and the circular–circular correlations of
//! Jammalamadaka–SenGupta and Fisher–Lee (references in [`super`]).

use super::*;

/// A sample of directions summarised: mean direction and mean resultant length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CircularMean {
    /// Mean direction, rad in (−π, π] (NaN when the resultant is 0 or there are no angles).
    pub mean: f64,
    /// Mean resultant length r̄ in [0, 1].
    pub rbar: f64,
    /// Number of angles.
    pub n: usize,
}

/// Mean direction and mean resultant length of `angles` (rad).
pub(crate) fn circular_mean(angles: &[f64]) -> CircularMean {
    let n = angles.len();
    let (s, c) = angles
        .iter()
        .fold((0.0, 0.0), |(s, c), a| (s + a.sin(), c + a.cos()));
    let r = (s * s + c * c).sqrt();
    CircularMean {
        mean: if n == 0 || r <= 1e-12 * n as f64 {
            f64::NAN
        } else {
            s.atan2(c)
        },
        rbar: if n == 0 { f64::NAN } else { r / n as f64 },
        n,
    }
}

/// The mean axis of axial data (lines without sense, rad): the circular mean of the doubled angles,
/// halved, in (−π/2, π/2]; `rbar` is that of the doubled angles.
pub(crate) fn axial_mean(angles: &[f64]) -> CircularMean {
    let doubled: Vec<f64> = angles.iter().map(|a| 2.0 * a).collect();
    let m = circular_mean(&doubled);
    CircularMean {
        mean: m.mean / 2.0,
        ..m
    }
}

/// A one-sample test on directions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CircularTest {
    /// The sample's mean direction and resultant length.
    pub sample: CircularMean,
    /// The test statistic: Rayleigh's z = n r̄², or the V-test's u.
    pub statistic: f64,
    /// The p-value (NaN for fewer than two angles).
    pub p: f64,
}

/// Rayleigh's test of uniformity against a unimodal alternative: z = n r̄², p by Zar's Eq. 27.4,
/// `p = exp(√(1 + 4n + 4(n² − R²)) − (1 + 2n))` with R = n r̄. For axial data pass doubled angles.
pub(crate) fn rayleigh(angles: &[f64]) -> CircularTest {
    let m = circular_mean(angles);
    let n = m.n as f64;
    if m.n < 2 {
        return CircularTest {
            sample: m,
            statistic: f64::NAN,
            p: f64::NAN,
        };
    }
    let r = n * m.rbar;
    let p = ((1.0 + 4.0 * n + 4.0 * (n * n - r * r)).sqrt() - (1.0 + 2.0 * n))
        .exp()
        .min(1.0);
    CircularTest {
        sample: m,
        statistic: r * r / n,
        p,
    }
}

/// The V-test of uniformity against a unimodal alternative with mean direction `mu0` (rad):
/// V = R cos(θ̄ − μ₀), u = V √(2/n), one-sided p = 1 − Φ(u) (Zar, Eq. 27.5–27.6, the normal
/// approximation). For axial data pass doubled angles and a doubled `mu0`.
pub(crate) fn v_test(angles: &[f64], mu0: f64) -> CircularTest {
    let m = circular_mean(angles);
    let n = m.n as f64;
    if m.n < 2 {
        return CircularTest {
            sample: m,
            statistic: f64::NAN,
            p: f64::NAN,
        };
    }
    // The projection of the resultant on μ₀, also defined when the resultant is 0.
    let v: f64 = angles.iter().map(|a| (a - mu0).cos()).sum();
    let u = v * (2.0 / n).sqrt();
    CircularTest {
        sample: m,
        statistic: u,
        p: 1.0 - normal_cdf(u),
    }
}

/// The Jammalamadaka–SenGupta circular–circular correlation of angles `a` and `b` (rad, pairs):
/// `r = Σ sin(aᵢ − ā) sin(bᵢ − b̄) / √(Σ sin²(aᵢ − ā) Σ sin²(bᵢ − b̄))`, with the two-sided p of its
/// asymptotic normal test, z = r √(n λ₂₀ λ₀₂ / λ₂₂), λᵢⱼ = mean of sinⁱ(a − ā) sinʲ(b − b̄) (large n; for
/// few pairs use [`permutation_p`] with [`circular_correlation_r`]). For axial data pass doubled angles.
pub fn circular_correlation(a: &[f64], b: &[f64]) -> Correlation {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let r = circular_correlation_r(a, b);
    let centred = |x: &[f64]| -> Vec<f64> {
        let m = circular_mean(x).mean;
        x.iter().map(|v| (v - m).sin()).collect()
    };
    let (sa, sb) = (centred(a), centred(b));
    let nf = n as f64;
    let l20 = sa.iter().map(|x| x * x).sum::<f64>() / nf;
    let l02 = sb.iter().map(|x| x * x).sum::<f64>() / nf;
    let l22 = sa.iter().zip(&sb).map(|(x, y)| x * x * y * y).sum::<f64>() / nf;
    let p = if n < 3 || r.is_nan() || l22 <= 0.0 {
        f64::NAN
    } else {
        let z = r * (nf * l20 * l02 / l22).sqrt();
        2.0 * (1.0 - normal_cdf(z.abs()))
    };
    Correlation { r, p, n }
}

/// The Jammalamadaka–SenGupta coefficient alone (see [`circular_correlation`]; NaN when either sample has
/// no mean direction or no spread about it).
pub fn circular_correlation_r(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (ma, mb) = (circular_mean(&a[..n]).mean, circular_mean(&b[..n]).mean);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a[..n].iter().zip(&b[..n]) {
        let (u, v) = ((x - ma).sin(), (y - mb).sin());
        sab += u * v;
        saa += u * u;
        sbb += v * v;
    }
    if saa > 0.0 && sbb > 0.0 {
        (sab / (saa * sbb).sqrt()).clamp(-1.0, 1.0)
    } else {
        f64::NAN
    }
}

/// The Fisher–Lee circular–circular correlation of angles `a` and `b` (rad, pairs):
/// `ρ = Σ_{i<j} sin(aᵢ − aⱼ) sin(bᵢ − bⱼ) / √(Σ_{i<j} sin²(aᵢ − aⱼ) Σ_{i<j} sin²(bᵢ − bⱼ))`, in [−1, 1],
/// invariant to rotating either sample and defined also when a sample has no mean direction (angles
/// spread evenly round the circle, as 2α for α ∈ {0, 45, 90, 135}°, where Jammalamadaka–SenGupta's is not).
/// NaN when either sample is concentrated on one point (or its antipode). Test it with [`permutation_p`].
/// For axial data pass doubled angles.
pub(crate) fn fisher_lee(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for i in 0..n {
        for j in i + 1..n {
            let (u, v) = ((a[i] - a[j]).sin(), (b[i] - b[j]).sin());
            sab += u * v;
            saa += u * u;
            sbb += v * v;
        }
    }
    if saa > 1e-24 && sbb > 1e-24 {
        (sab / (saa * sbb).sqrt()).clamp(-1.0, 1.0)
    } else {
        f64::NAN
    }
}
