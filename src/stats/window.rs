//! The capture window of a grasp: the interval of one coordinate of the object's offset (here the
//! uncertainty's major axis) inside which a policy picks the object up, fitted to paired trials, and the
//! most that a window of its width can catch of a Gaussian.
//!
//! The fit is the interval `[lo, hi]` that classifies the trials best (hit inside, miss outside): with each
//! trial scored +1 for a hit and −1 for a miss in the order of the coordinate, the best interval is the
//! maximum-sum run of those scores (J. Bentley, *Programming Pearls*, 2nd ed., 2000, Column 8, the linear
//! scan), cut only between distinct coordinates. `agreement` is the share of trials it classifies right, so
//! it says how well "success is an interval along this axis" describes the data: near 1 the interval is the
//! policy's capture region; near the larger of the hit and miss shares, it is not (the test shuffles hits
//! over positions to show that the statistic can fail).
//!
//! The ceiling: a window of width `W` placed anywhere on a line along which the object falls `N(μ, σ²)`
//! catches at most `2 Φ(W / 2σ) − 1` of the draws (centred on `μ`). It bounds what learning can reach by
//! moving a window without widening it.

use super::normal_cdf;

/// The best interval of one coordinate for a set of hits and misses (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaptureWindow {
    /// Lower end: midway between the last miss below and the first trial inside (the smallest coordinate
    /// when the window starts at the data's edge).
    pub lo: f64,
    /// Upper end, likewise.
    pub hi: f64,
    /// Whether the window reaches the smallest / the largest coordinate observed (open on that side).
    pub open: (bool, bool),
    /// Share of the trials the interval classifies right.
    pub agreement: f64,
    /// Number of trials.
    pub n: usize,
}

impl CaptureWindow {
    /// `hi − lo`.
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }
}

/// Fits the capture window of `hit` over coordinate `x` (same length). `None` when there is no trial or no
/// hit, or a coordinate is not finite.
pub fn capture_window(x: &[f64], hit: &[bool]) -> Option<CaptureWindow> {
    if x.len() != hit.len() || x.is_empty() || x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    // Groups of equal coordinates: a cut can only fall between groups.
    let mut groups: Vec<(f64, i64)> = Vec::new();
    for &i in &order {
        let score = if hit[i] { 1 } else { -1 };
        match groups.last_mut() {
            Some((v, s)) if *v == x[i] => *s += score,
            _ => groups.push((x[i], score)),
        }
    }
    let (mut best, mut best_range) = (i64::MIN, (0, 0));
    let (mut run, mut start) = (0_i64, 0);
    for (g, &(_, s)) in groups.iter().enumerate() {
        if run <= 0 {
            run = 0;
            start = g;
        }
        run += s;
        if run > best {
            best = run;
            best_range = (start, g);
        }
    }
    if !hit.iter().any(|&h| h) {
        return None;
    }
    let (a, b) = best_range;
    let misses = hit.iter().filter(|&&h| !h).count() as i64;
    // Inside: hits − misses = best; right = hits inside + misses outside = best + misses.
    let right = best + misses;
    let lo = if a == 0 {
        groups[0].0
    } else {
        0.5 * (groups[a - 1].0 + groups[a].0)
    };
    let last = groups.len() - 1;
    let hi = if b == last {
        groups[last].0
    } else {
        0.5 * (groups[b].0 + groups[b + 1].0)
    };
    Some(CaptureWindow {
        lo,
        hi,
        open: (a == 0, b == last),
        agreement: right as f64 / x.len() as f64,
        n: x.len(),
    })
}

/// The most a window of `width` can catch of `N(μ, sigma²)` on its line: `2 Φ(width / 2σ) − 1`.
pub fn window_ceiling(width: f64, sigma: f64) -> f64 {
    2.0 * normal_cdf(width.max(0.0) / (2.0 * sigma)) - 1.0
}

/// The width a window needs to catch `share` of `N(μ, sigma²)` (the inverse of [`window_ceiling`], by
/// bisection), `share` in `[0, 1)`.
pub(crate) fn window_needed(share: f64, sigma: f64) -> f64 {
    super::invert_increasing(|w| window_ceiling(w, sigma), share, 0.0, 40.0 * sigma)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::seq::SliceRandom;
    use rand::SeedableRng;

    #[test]
    fn a_clean_window_is_found_with_its_midpoint_ends() {
        let x: Vec<f64> = (0..20).map(|i| i as f64).collect();
        let hit: Vec<bool> = x.iter().map(|&v| (5.0..=12.0).contains(&v)).collect();
        let w = capture_window(&x, &hit).unwrap();
        assert_eq!((w.lo, w.hi), (4.5, 12.5));
        assert_eq!(w.agreement, 1.0);
        assert_eq!(w.open, (false, false));
        // One stray miss inside costs one trial of agreement, not the window.
        let mut noisy = hit.clone();
        noisy[8] = false;
        let w = capture_window(&x, &noisy).unwrap();
        assert_eq!((w.lo, w.hi), (4.5, 12.5));
        assert_eq!(w.agreement, 19.0 / 20.0);
        // A window at the data's edge is open there.
        let edge: Vec<bool> = x.iter().map(|&v| v < 6.0).collect();
        let w = capture_window(&x, &edge).unwrap();
        assert_eq!((w.lo, w.hi, w.open), (0.0, 5.5, (true, false)));
        assert!(capture_window(&x, &[false; 20]).is_none());
        assert!(capture_window(&[], &[]).is_none());
    }

    #[test]
    fn shuffled_hits_lose_the_window() {
        // 300 draws of N(0, 5²) with hits exactly inside [-4, 3]: agreement 1; hits shuffled over the
        // positions (same share): the best interval describes them far worse.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let x: Vec<f64> = (0..300)
            .map(|_| {
                5.0 * rand_distr::Distribution::<f64>::sample(&rand_distr::StandardNormal, &mut rng)
            })
            .collect();
        let hit: Vec<bool> = x.iter().map(|&v| (-4.0..=3.0).contains(&v)).collect();
        let w = capture_window(&x, &hit).unwrap();
        assert_eq!(w.agreement, 1.0);
        assert!(
            (w.lo + 4.0).abs() < 0.3 && (w.hi - 3.0).abs() < 0.3,
            "{w:?}"
        );
        let mut shuffled = hit.clone();
        shuffled.shuffle(&mut rng);
        let s = capture_window(&x, &shuffled).unwrap();
        let share = hit.iter().filter(|&&h| h).count() as f64 / 300.0;
        assert!(s.agreement < 0.7, "{s:?}");
        assert!(s.agreement >= share.max(1.0 - share) - 1e-12);
    }

    #[test]
    fn the_ceiling_inverts() {
        // ±1.96 σ catches 95 %; 0.85 needs ±1.44 σ.
        assert!((window_ceiling(2.0 * 1.959964, 1.0) - 0.95).abs() < 1e-6);
        assert!((window_needed(0.85, 5.0) - 2.0 * 5.0 * 1.439531).abs() < 1e-4);
        assert!(window_ceiling(0.0, 5.0).abs() < 1e-6);
    }
}
