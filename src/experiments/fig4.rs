//! # Fig. 4: how the end-effector adapts to the orientation of the uncertainty
//!
//! Stulp et al. 2011, Sec. V-B, Fig. 4, on the policies of Fig. 3's sessions:
//! - (A) palm paths in the x–y plane up to t = T/2 (when the reach ends and the hand closes), initial (black)
//!   and learned per α, with the distributions' 1-σ ellipses around the object;
//! - (B) the end-effector yaw at T/2 against α, with Pearson's R and p (paper: 1.64–1.68 rad, R = 0.998,
//!   p = 0.002). Yaw = the direction of the palm's approach axis (its z) projected on the table plane;
//! - (C) the direction of the line from the initial policy's preshape position (the palm at T/2) to the
//!   learned one's, against α (paper: R = 0.992, p = 0.008). A line has no sense, so its direction is taken
//!   modulo 180° and written in `adaptation.csv` within ±90° of α (the deviation of the line from the
//!   distribution's axis). That form correlates with α by construction, so the summary tests the lines as
//!   axial data (issue 23): Rayleigh's test and the V-test on doubled angles, and the Fisher–Lee circular
//!   correlation of the doubled direction with 2α (permutation p), each with n = 12 sessions and with the paper's n = 4 (one point per α).
//!
//! Writes `paths.csv`, `adaptation.csv`, `distributions.csv` and `fig4.png`.

use super::claims::p_text;
use super::experiment::{About, Claims};
use crate::report::validate::CsvSpec;
use std::path::Path;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::config::{require, ConfigError};

use super::common::{read_csv, write_csv, Ctx, ExperimentConfig, ExperimentError, Result};
use super::protocol;
use crate::charts::{paths_and_scatters, Ellipse, Line, PathPanel, ScatterPanel};
use crate::grasp::GraspPolicy;
use crate::scene::Scene;
use crate::stats::{
    axial_mean, circular_mean, fisher_lee, pearson, permutation_p, rayleigh, v_test, CircularTest,
    Correlation,
};

/// The files Fig. 4 writes.
pub(crate) const FILES: &[&str] = &[
    "paths.csv",
    "adaptation.csv",
    "distributions.csv",
    "fig4.png",
];

/// `experiments/fig4.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Draw paths up to this fraction of the movement duration T (the paper: 0.5, the end of the reach).
    pub path_until: f64,
    /// The object's radius, m (drawing only).
    pub object_radius_m: f64,
}

impl ExperimentConfig for Config {
    fn check(&self) -> std::result::Result<(), ConfigError> {
        require(
            "path_until",
            self.path_until,
            self.path_until > 0.0 && self.path_until <= 1.0,
            "a fraction of T in (0, 1]",
        )?;
        require(
            "object_radius_m",
            self.object_radius_m,
            self.object_radius_m.is_finite() && (0.0..=1.0).contains(&self.object_radius_m),
            "[0, 1] m",
        )
    }
}

csv_row! {
    /// One row of `paths.csv`: the palm position at one time.
    #[derive(Debug, Clone, Serialize, Deserialize)]
    pub struct PathRow {
        /// α, degrees.
        pub alpha_deg: f64 => Real,
        /// Seed.
        pub seed: u64 => Count,
        /// `initial` or `learned`.
        pub policy: String => Text,
        /// Time, s.
        pub t: f64 => NonNeg,
        /// Palm x, m.
        pub x: f64 => Real,
        /// Palm y, m.
        pub y: f64 => Real,
    }
}

csv_row! {
    /// One row of `adaptation.csv`: the end of the reach (t = T/2), initial and learned.
    #[derive(Debug, Clone, Serialize, Deserialize)]
    pub struct AdaptationRow {
        /// α, degrees.
        pub alpha_deg: f64 => Real,
        /// Seed.
        pub seed: u64 => Count,
        /// Initial policy's end-effector yaw at T/2, rad.
        pub yaw_initial_rad: f64 => Real,
        /// Learned policy's end-effector yaw at T/2, rad.
        pub yaw_rad: f64 => Real,
        /// Initial preshape position x, m.
        pub initial_x: f64 => Real,
        /// Initial preshape position y, m.
        pub initial_y: f64 => Real,
        /// Learned preshape position x, m.
        pub preshape_x: f64 => Real,
        /// Learned preshape position y, m.
        pub preshape_y: f64 => Real,
        /// Distance between them in the x–y plane, mm.
        pub displacement_mm: f64 => NonNeg,
        /// Direction of the displacement line, degrees, within ±90° of α.
        pub direction_deg: f64 => Real,
    }
}

csv_row! {
    /// One row of `distributions.csv`.
    #[derive(Debug, Clone, Serialize, Deserialize)]
    pub struct DistributionRow {
        /// α, degrees.
        pub alpha_deg: f64 => Real,
        /// σ along the major axis, m.
        pub sigma_major_m: f64 => NonNeg,
        /// σ along the minor axis, m.
        pub sigma_minor_m: f64 => NonNeg,
        /// The object's nominal x, m.
        pub center_x: f64 => Real,
        /// The object's nominal y, m.
        pub center_y: f64 => Real,
        /// The object's radius, m.
        pub object_radius_m: f64 => NonNeg,
    }
}

/// The direction of a line (degrees, modulo 180°) expressed within ±90° of `reference`.
pub(crate) fn axial_near(direction_deg: f64, reference_deg: f64) -> f64 {
    let d = (direction_deg - reference_deg).rem_euclid(180.0);
    reference_deg + if d > 90.0 { d - 180.0 } else { d }
}

struct AtHalf {
    path: Vec<(f64, f64, f64)>,
    yaw: f64,
    end: (f64, f64),
}

fn at_half(policy: &GraspPolicy, until: f64) -> Result<AtHalf> {
    let mv = policy.movement(&policy.params())?;
    let dt = policy.timing.plan_dt;
    let k_end = ((until * policy.timing.duration / dt).round() as usize).min(mv.palm.len() - 1);
    let path = mv.palm[..=k_end]
        .iter()
        .enumerate()
        .map(|(k, p)| (k as f64 * dt, p.translation.x, p.translation.y))
        .collect();
    let half = ((0.5 * policy.timing.duration / dt).round() as usize).min(mv.palm.len() - 1);
    let p = &mv.palm[half];
    let z = p.rotation * Vector3::z();
    Ok(AtHalf {
        path,
        yaw: z.y.atan2(z.x),
        end: (p.translation.x, p.translation.y),
    })
}

pub(crate) fn run(ctx: &Ctx, config: &Config, learning: &protocol::Config) -> Result<Vec<String>> {
    ctx.progress.set_total(learning.cost(ctx.opts.seeds.len()));
    let sessions = protocol::sessions(ctx, learning, None)?;
    let scene = Scene::load(learning.learn_config(0.0, 1).model)
        .map_err(super::common::ExperimentError::SceneFile)?;
    let center = scene.object_nominal.translation.vector;
    let mut paths = Vec::new();
    let mut adapt = Vec::new();
    let mut initial_done = false;
    for s in &sessions {
        let init = at_half(&s.session.initial, config.path_until)?;
        let learned = at_half(&s.session.learned, config.path_until)?;
        let mut push = |policy: &str, a: &AtHalf| {
            paths.extend(a.path.iter().map(|&(t, x, y)| PathRow {
                alpha_deg: s.alpha_deg,
                seed: s.seed,
                policy: policy.into(),
                t,
                x,
                y,
            }))
        };
        if !initial_done {
            push("initial", &init);
            initial_done = true;
        }
        push("learned", &learned);
        let (dx, dy) = (learned.end.0 - init.end.0, learned.end.1 - init.end.1);
        adapt.push(AdaptationRow {
            alpha_deg: s.alpha_deg,
            seed: s.seed,
            yaw_initial_rad: init.yaw,
            yaw_rad: learned.yaw,
            initial_x: init.end.0,
            initial_y: init.end.1,
            preshape_x: learned.end.0,
            preshape_y: learned.end.1,
            displacement_mm: (dx * dx + dy * dy).sqrt() * 1e3,
            direction_deg: axial_near(dy.atan2(dx).to_degrees(), s.alpha_deg),
        });
    }
    let dists: Vec<DistributionRow> = learning
        .alphas_deg
        .iter()
        .map(|&a| DistributionRow {
            alpha_deg: a,
            sigma_major_m: learning.sigma_major_cm / 100.0,
            sigma_minor_m: learning.sigma_minor_cm / 100.0,
            center_x: center.x,
            center_y: center.y,
            object_radius_m: config.object_radius_m,
        })
        .collect();
    write_csv(&ctx.dir.join("paths.csv"), &paths)?;
    write_csv(&ctx.dir.join("adaptation.csv"), &adapt)?;
    write_csv(&ctx.dir.join("distributions.csv"), &dists)?;
    Ok(Vec::new())
}

/// Random orderings of the permutation tests (n > 8; n ≤ 8 is enumerated), and their stream.
const PERMUTATIONS: usize = 100_000;
const PERMUTATION_SEED: u64 = 23;

/// The tests of Fig. 4B and 4C on `n` points: the paper's Pearson R, and the tests fit for the data.
pub(crate) struct Fig4Tests {
    /// Points: 12 sessions, or one per α.
    pub n: usize,
    /// (B) Pearson's R of yaw against α (the paper's test).
    pub yaw_pearson: Correlation,
    /// (B) Fisher–Lee ρ of the yaw and 2α (α is the axis of a distribution), permutation p.
    pub yaw_circular: (f64, f64),
    /// (C) Rayleigh test of the doubled displacement directions: is there a preferred axis in the world?
    pub rayleigh: CircularTest,
    /// (C) Rayleigh test of the doubled deviations (direction − α): do the lines keep one angle to α?
    pub rayleigh_deviation: CircularTest,
    /// (C) V-test of the doubled deviation (direction − α) against 0: do the displacements lie along α?
    pub along_alpha: CircularTest,
    /// (C) Fisher–Lee ρ of the doubled direction and 2α, permutation p over the α labels (2α has no mean
    /// direction for α ∈ {0, 45, 90, 135}°, so Jammalamadaka–SenGupta's coefficient is undefined here).
    pub circular: (f64, f64),
    /// (C) the old analysis: Pearson's R of α and the direction written within ±90° of α, its t-test p.
    pub pearson_near: Correlation,
    /// (C) ... its permutation p over α labels (each shuffle re-expresses the directions near the shuffled
    /// α, as the old analysis would), and the mean R over shuffles.
    pub pearson_near_permuted: (f64, f64),
}

/// The raw direction of a row's displacement line, degrees (sense arbitrary).
fn raw_direction(r: &AdaptationRow) -> f64 {
    (r.preshape_y - r.initial_y)
        .atan2(r.preshape_x - r.initial_x)
        .to_degrees()
}

/// Pearson's R of `alpha` and the directions `raw` written within ±90° of it.
fn pearson_near(alpha: &[f64], raw: &[f64]) -> f64 {
    let near: Vec<f64> = raw
        .iter()
        .zip(alpha)
        .map(|(d, a)| axial_near(*d, *a))
        .collect();
    pearson(alpha, &near).r
}

/// The tests on points (α deg, yaw rad, raw direction deg).
pub(crate) fn fig4_tests(points: &[(f64, f64, f64)]) -> Fig4Tests {
    let rad = |v: f64| v.to_radians();
    let alpha: Vec<f64> = points.iter().map(|p| p.0).collect();
    let yaw: Vec<f64> = points.iter().map(|p| p.1).collect();
    let raw: Vec<f64> = points.iter().map(|p| p.2).collect();
    let alpha2: Vec<f64> = alpha.iter().map(|a| 2.0 * rad(*a)).collect();
    let dir2: Vec<f64> = raw.iter().map(|d| 2.0 * rad(*d)).collect();
    let dev2: Vec<f64> = raw
        .iter()
        .zip(&alpha)
        .map(|(d, a)| 2.0 * rad(d - a))
        .collect();
    let perm = |x: &[f64], y: &[f64], f: &dyn Fn(&[f64], &[f64]) -> f64| {
        permutation_p(x, y, f, PERMUTATIONS, PERMUTATION_SEED)
    };
    let near: Vec<f64> = raw
        .iter()
        .zip(&alpha)
        .map(|(d, a)| axial_near(*d, *a))
        .collect();
    // The mean R over shuffled α labels (the same stream as the permutation p).
    let shuffled_mean = {
        use rand::seq::SliceRandom;
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(PERMUTATION_SEED);
        let mut a = alpha.clone();
        let k = 10_000;
        (0..k)
            .map(|_| {
                a.shuffle(&mut rng);
                pearson_near(&a, &raw)
            })
            .sum::<f64>()
            / k as f64
    };
    Fig4Tests {
        n: points.len(),
        yaw_pearson: pearson(&alpha, &yaw),
        yaw_circular: (fisher_lee(&alpha2, &yaw), perm(&alpha2, &yaw, &fisher_lee)),
        rayleigh: rayleigh(&dir2),
        rayleigh_deviation: rayleigh(&dev2),
        along_alpha: v_test(&dev2, 0.0),
        circular: (
            fisher_lee(&alpha2, &dir2),
            perm(&alpha2, &dir2, &fisher_lee),
        ),
        pearson_near: pearson(&alpha, &near),
        pearson_near_permuted: (perm(&alpha, &raw, &pearson_near), shuffled_mean),
    }
}

/// (B) the trend of the yaw on α within seeds: Pearson's R after centring α and the yaw per seed, and its
/// permutation p with α shuffled within each seed ([`PERMUTATIONS`] orderings, ChaCha8, seed
/// [`PERMUTATION_SEED`]). The sessions of one seed share their exploration noise (the optimiser's stream is
/// the seed's), so a seed can offset all its yaws alike; the pooled R counts that offset as scatter, this
/// test compares the α of a seed with each other only (issue 40).
pub(crate) fn yaw_trend_within_seeds(adapt: &[AdaptationRow]) -> (f64, f64) {
    let alpha: Vec<f64> = adapt.iter().map(|r| r.alpha_deg).collect();
    let yaw: Vec<f64> = adapt.iter().map(|r| r.yaw_rad).collect();
    let seeds: Vec<u64> = adapt.iter().map(|r| r.seed).collect();
    (
        crate::stats::within_strata_r(&alpha, &yaw, &seeds),
        crate::stats::within_strata_permutation_p(
            &alpha,
            &yaw,
            &seeds,
            PERMUTATIONS,
            PERMUTATION_SEED,
        ),
    )
}

/// A point of Fig. 4B/C: α (degrees), yaw (rad), direction (rad).
pub(crate) type Fig4Point = (f64, f64, f64);

/// The points of Fig. 4B/C: one per session (n = 12), and one per α (n = 4, the paper's: the circular mean
/// of the yaws, the axial mean of the directions over seeds).
pub(crate) fn fig4_points(adapt: &[AdaptationRow]) -> (Vec<Fig4Point>, Vec<Fig4Point>) {
    let all: Vec<(f64, f64, f64)> = adapt
        .iter()
        .map(|r| (r.alpha_deg, r.yaw_rad, raw_direction(r)))
        .collect();
    let mut alphas: Vec<f64> = Vec::new();
    for r in adapt {
        if !alphas.contains(&r.alpha_deg) {
            alphas.push(r.alpha_deg);
        }
    }
    let per_alpha = alphas
        .iter()
        .map(|&a| {
            let of: Vec<&(f64, f64, f64)> = all.iter().filter(|p| p.0 == a).collect();
            let yaw: Vec<f64> = of.iter().map(|p| p.1).collect();
            let dir: Vec<f64> = of.iter().map(|p| p.2.to_radians()).collect();
            (
                a,
                circular_mean(&yaw).mean,
                axial_mean(&dir).mean.to_degrees(),
            )
        })
        .collect();
    (all, per_alpha)
}

/// The summary of a Fig. 4 folder, from `adaptation.csv`.
pub(crate) fn summary(dir: &Path) -> Result<Vec<String>> {
    let adapt: Vec<AdaptationRow> = read_csv(&dir.join("adaptation.csv"))?;
    let (all, per_alpha) = fig4_points(&adapt);
    let (t12, t4) = (fig4_tests(&all), fig4_tests(&per_alpha));
    let range = |v: &[f64]| {
        v.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            })
    };
    let yaw: Vec<f64> = adapt.iter().map(|r| r.yaw_rad).collect();
    let (y0, y1) = range(&yaw);
    let yaw4: Vec<f64> = per_alpha.iter().map(|p| p.1).collect();
    let (y40, y41) = range(&yaw4);
    let disp: Vec<f64> = adapt.iter().map(|r| r.displacement_mm).collect();
    let (d0, d1) = range(&disp);
    let raw: Vec<f64> = all.iter().map(|p| p.2.rem_euclid(180.0)).collect();
    let spread = |v: &[f64]| {
        // The directions as lines within ±90° of 0 (the approach axis), for their range.
        let w: Vec<f64> = v.iter().map(|d| axial_near(*d, 0.0)).collect();
        range(&w)
    };
    let (r0, r1) = spread(&raw);
    let axes: Vec<String> = per_alpha
        .iter()
        .map(|p| format!("{}°: {:.1}°", p.0, axial_near(p.2, 0.0)))
        .collect();
    let pair = |r: (f64, f64)| format!("ρ = {:.2}, {}", r.0, p_text(r.1));
    let corr = |c: &Correlation| format!("R = {:.3}, {}", c.r, p_text(c.p));
    let test = |t: &CircularTest| p_text(t.p);
    Ok(vec![
        "# Fig. 4: adaptation of the end-effector to α".into(),
        String::new(),
        format!(
            "{} sessions (α × seed). The paper's R comes from one point per α (n = 4); ours are given with all \
             sessions (n = {}) and with one point per α (the circular mean of the yaws and the axial mean of the \
             directions over seeds). A displacement is a line without sense, so its direction is axial (analysed on \
             doubled angles), as is α, the axis of a distribution (0° and 180° are one). Permutation p: over the α \
             labels, exact for n ≤ 8, else {PERMUTATIONS} random orderings (ChaCha8, seed {PERMUTATION_SEED}).",
            adapt.len(),
            t12.n
        ),
        String::new(),
        "| quantity | ours, n = 12 | ours, n = 4 (per α) | paper (n = 4) |".into(),
        "|---|---|---|---|".into(),
        format!(
            "| (B) yaw at T/2 | {y0:.3} … {y1:.3} rad (initial {:.3}) | {y40:.3} … {y41:.3} rad | 1.64–1.68 rad |",
            adapt.first().map_or(f64::NAN, |r| r.yaw_initial_rad)
        ),
        format!(
            "| (B) Pearson R of yaw and α (the paper's test) | {} | {} | R = 0.998, p = 0.002 |",
            corr(&t12.yaw_pearson),
            corr(&t4.yaw_pearson)
        ),
        format!(
            "| (B) the trend of yaw on α within seeds (centred per seed; α shuffled within seeds) | {} | — | — |",
            {
                let (r, p) = yaw_trend_within_seeds(&adapt);
                format!("R = {r:.3}, {}", p_text(p))
            }
        ),
        format!(
            "| (B) circular correlation (Fisher–Lee) of yaw and 2α, permutation p | {} | {} | — |",
            pair(t12.yaw_circular),
            pair(t4.yaw_circular)
        ),
        format!("| (C) preshape displacement | {d0:.1}–{d1:.1} mm | — | — |"),
        format!(
            "| (C) its direction (as a line, within ±90° of the approach) | {r0:.1}° … {r1:.1}° | {} | along α |",
            axes.join(", ")
        ),
        format!(
            "| (C) Rayleigh test of the doubled directions (a preferred axis in the world) | z = {:.2}, {} | z = {:.2}, {} | — |",
            t12.rayleigh.statistic,
            test(&t12.rayleigh),
            t4.rayleigh.statistic,
            test(&t4.rayleigh)
        ),
        format!(
            "| (C) Rayleigh test of the doubled direction − α (one angle to α) | z = {:.2}, {} | z = {:.2}, {} | — |",
            t12.rayleigh_deviation.statistic,
            test(&t12.rayleigh_deviation),
            t4.rayleigh_deviation.statistic,
            test(&t4.rayleigh_deviation)
        ),
        format!(
            "| (C) V-test of the doubled direction − α against 0 (displacement along α) | u = {:.2}, {} | u = {:.2}, {} | — |",
            t12.along_alpha.statistic,
            test(&t12.along_alpha),
            t4.along_alpha.statistic,
            test(&t4.along_alpha)
        ),
        format!(
            "| (C) circular correlation (Fisher–Lee) of the doubled direction and 2α, permutation p | {} | {} | R = 0.992, p = 0.008 (Pearson) |",
            pair(t12.circular),
            pair(t4.circular)
        ),
        format!(
            "| (C) the old analysis: Pearson R of α and the direction written within ±90° of α | {} (permutation p {:.2}; mean R over shuffled α {:.2}) | {} (permutation p {:.2}) | R = 0.992, p = 0.008 |",
            corr(&t12.pearson_near),
            t12.pearson_near_permuted.0,
            t12.pearson_near_permuted.1,
            corr(&t4.pearson_near),
            t4.pearson_near_permuted.0
        ),
        String::new(),
        "Writing a line's direction within ±90° of α makes it follow α whatever the data (a direction at α + d, |d| < 90°, \
         correlates with α by construction): the old analysis's R is as high for shuffled α, so only the axial tests \
         say whether the displacement follows α.".into(),
        "Yaw is the palm's approach axis in this scene's world frame (the approach runs along +x, so the initial yaw is 0); the paper's 1.64 rad is in its own frame: compare the spread and the correlation, not the offset.".into(),
    ])
}

/// Redraws `fig4.png` from the CSVs.
pub fn plot(dir: &Path) -> Result<()> {
    let paths: Vec<PathRow> = read_csv(&dir.join("paths.csv"))?;
    let adapt: Vec<AdaptationRow> = read_csv(&dir.join("adaptation.csv"))?;
    let dists: Vec<DistributionRow> = read_csv(&dir.join("distributions.csv"))?;
    let alphas: Vec<f64> = dists.iter().map(|d| d.alpha_deg).collect();
    let color_of = |a: f64| alphas.iter().position(|x| *x == a).unwrap_or(0);
    let mut keys: Vec<(String, f64, u64)> = Vec::new();
    for p in &paths {
        let k = (p.policy.clone(), p.alpha_deg, p.seed);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    let lines = keys
        .iter()
        .map(|(pol, a, s)| Line {
            label: String::new(),
            points: paths
                .iter()
                .filter(|p| &p.policy == pol && p.alpha_deg == *a && p.seed == *s)
                .map(|p| (p.x, p.y))
                .collect(),
            band: vec![],
            color: (pol != "initial").then(|| color_of(*a)),
            width: 2,
            dashed: false,
        })
        .collect();
    let ellipses = dists
        .iter()
        .map(|d| Ellipse {
            center: (d.center_x, d.center_y),
            axes: (d.sigma_major_m, d.sigma_minor_m),
            angle: d.alpha_deg.to_radians(),
            color: color_of(d.alpha_deg),
        })
        .collect();
    let object = dists
        .first()
        .map(|d| ((d.center_x, d.center_y), d.object_radius_m));
    let t = fig4_tests(&fig4_points(&adapt).0);
    let path = dir.join("fig4.png");
    paths_and_scatters(
        &path,
        &PathPanel {
            title: "A: palm paths to T/2 (black: initial)".into(),
            lines,
            ellipses,
            object,
        },
        &[
            ScatterPanel {
                title: "B: end-effector yaw at T/2".into(),
                x_label: "alpha (deg)".into(),
                y_label: "yaw (rad)".into(),
                points: adapt
                    .iter()
                    .map(|r| (r.alpha_deg, r.yaw_rad, color_of(r.alpha_deg)))
                    .collect(),
                note: format!(
                    "Fisher-Lee rho (yaw, 2 alpha) = {:.2}, perm. {}",
                    t.yaw_circular.0,
                    p_text(t.yaw_circular.1)
                ),
            },
            ScatterPanel {
                title: "C: direction of preshape displacement".into(),
                x_label: "alpha (deg)".into(),
                y_label: "direction (deg)".into(),
                points: adapt
                    .iter()
                    .map(|r| (r.alpha_deg, r.direction_deg, color_of(r.alpha_deg)))
                    .collect(),
                note: format!(
                    "Fisher-Lee rho (2 dir, 2 alpha) = {:.2}, perm. {}",
                    t.circular.0,
                    p_text(t.circular.1)
                ),
            },
        ],
    )
    .map_err(ExperimentError::Chart)
}

/// The paper's Pearson R of the yaw at T/2 on α (Fig. 4B).
pub(crate) const PAPER_YAW_R: f64 = 0.998;

/// The CSV files it writes, with their columns (what `pi2grasp plot` checks before it draws).
pub(crate) const CSVS: &[CsvSpec] = &[
    CsvSpec {
        file: "paths.csv",
        columns: PathRow::COLUMNS,
    },
    CsvSpec {
        file: "adaptation.csv",
        columns: AdaptationRow::COLUMNS,
    },
    CsvSpec {
        file: "distributions.csv",
        columns: DistributionRow::COLUMNS,
    },
];

/// This experiment in the registry's terms ([`super::registry`]).
pub(crate) const ABOUT: About = About {
    name: "fig4",
    paper: "Fig. 4",
    what: "end-effector paths, yaw at T/2 and preshape displacement against α",
    files: FILES,
    csv_specs: CSVS,
    plot,
    summary,
    claims: Some(Claims {
        ran: "adaptation.csv",
        rows: |d| Ok(vec![claim::fig4_row(d)?]),
    }),
};

/// This experiment's rows of the README's summary table: each a claim of the paper (or of an experiment
/// beyond it) with our measurement, its test and the verdict ([`crate::experiments::claims::verdict`]).
pub(crate) mod claim {
    use super::*;
    use crate::experiments::claims::*;
    use crate::experiments::common::{read_csv, Result};
    use std::path::Path;

    /// Fig. 4B and 4C in one row: the verdicts of the table below.
    pub(crate) fn fig4_row(dir: &Path) -> Result<[String; 5]> {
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
}

#[cfg(test)]
mod tests {
    use super::{axial_near, fig4_tests};

    /// 12 sessions' points (α, yaw, direction) with the direction `along(α, i)`.
    fn points(along: impl Fn(f64, usize) -> f64) -> Vec<(f64, f64, f64)> {
        let wobble = [
            -4.0, 1.0, 3.0, -2.0, 5.0, -1.0, 2.0, -3.0, 0.5, 4.0, -5.0, 1.5,
        ];
        (0..12)
            .map(|i| {
                let a = [0.0, 45.0, 90.0, 135.0][i / 3];
                (a, 0.001 * wobble[i], along(a, i) + wobble[i])
            })
            .collect()
    }

    #[test]
    fn the_axial_tests_find_lines_along_alpha_and_only_those() {
        // Lines along α (sense flipped for some): every axial test finds it.
        let t = fig4_tests(&points(|a, i| if i % 2 == 0 { a } else { a + 180.0 }));
        assert!(t.along_alpha.p < 0.001, "{}", t.along_alpha.p);
        assert!(t.rayleigh_deviation.p < 0.001);
        assert!(
            t.circular.0 > 0.9 && t.circular.1 < 0.01,
            "{:?}",
            t.circular
        );
        // Lines along the approach whatever α (as ours): the axial tests find nothing that follows α, a
        // preferred axis in the world, and the old analysis a high R anyway (shuffled α too).
        let t = fig4_tests(&points(|_, _| 8.0));
        assert!(t.along_alpha.p > 0.1, "{}", t.along_alpha.p);
        assert!(t.rayleigh_deviation.p > 0.1);
        assert!(t.circular.1 > 0.1, "{:?}", t.circular);
        assert!(t.rayleigh.p < 0.001);
        assert!(t.pearson_near.r > 0.7 && t.pearson_near_permuted.1 > 0.7);
        assert!(t.pearson_near_permuted.0 > 0.05);
    }

    #[test]
    fn axial_directions() {
        assert_eq!(axial_near(10.0, 0.0), 10.0);
        assert_eq!(axial_near(190.0, 0.0), 10.0);
        assert_eq!(axial_near(-170.0, 135.0), 190.0);
        assert_eq!(axial_near(100.0, 0.0), -80.0);
    }
}
