//! # Fig. 4: how the end-effector adapts to the orientation of the uncertainty
//!
//! Stulp et al. 2011, Sec. V-B, Fig. 4, on the policies of Fig. 3's sessions:
//! - (A) palm paths in the x–y plane up to t = T/2 (when the reach ends and the hand closes), initial (black)
//!   and learned per α, with the distributions' 1-σ ellipses around the object;
//! - (B) the end-effector yaw at T/2 against α, with Pearson's R and p (paper: 1.64–1.68 rad, R = 0.998,
//!   p = 0.002). Yaw = the direction of the palm's approach axis (its z) projected on the table plane;
//! - (C) the direction of the line from the initial policy's preshape position (the palm at T/2) to the
//!   learned one's, against α (paper: R = 0.992, p = 0.008). A line has no sense, so its direction is taken
//!   modulo 180° and expressed within ±90° of α (the deviation of the line from the distribution's axis).
//!
//! Writes `paths.csv`, `adaptation.csv`, `distributions.csv` and `fig4.png`.

use std::path::Path;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::{fig3, plot_err, read_csv, write_csv, Ctx, ExperimentConfig, Result};
use crate::grasp::GraspPolicy;
use crate::report::charts::{paths_and_scatters, Ellipse, Line, PathPanel, ScatterPanel};
use crate::report::stats::pearson;
use crate::scene::Scene;

/// The files Fig. 4 writes.
pub const FILES: &[&str] = &[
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
    fn check(&self) -> std::result::Result<(), String> {
        if !(self.path_until > 0.0 && self.path_until <= 1.0) {
            return Err(format!(
                "path_until = {}: expected a fraction of T in (0, 1]",
                self.path_until
            ));
        }
        if !(self.object_radius_m.is_finite() && (0.0..=1.0).contains(&self.object_radius_m)) {
            return Err(format!(
                "object_radius_m = {}: expected [0, 1] m",
                self.object_radius_m
            ));
        }
        Ok(())
    }

    fn quick(self) -> Self {
        self
    }
}

/// One row of `paths.csv`: the palm position at one time.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PathRow {
    /// α, degrees.
    pub alpha_deg: f64,
    /// Seed.
    pub seed: u64,
    /// `initial` or `learned`.
    pub policy: String,
    /// Time, s.
    pub t: f64,
    /// Palm x, m.
    pub x: f64,
    /// Palm y, m.
    pub y: f64,
}

/// One row of `adaptation.csv`: the end of the reach (t = T/2), initial and learned.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AdaptationRow {
    /// α, degrees.
    pub alpha_deg: f64,
    /// Seed.
    pub seed: u64,
    /// Initial policy's end-effector yaw at T/2, rad.
    pub yaw_initial_rad: f64,
    /// Learned policy's end-effector yaw at T/2, rad.
    pub yaw_rad: f64,
    /// Initial preshape position x, m.
    pub initial_x: f64,
    /// Initial preshape position y, m.
    pub initial_y: f64,
    /// Learned preshape position x, m.
    pub preshape_x: f64,
    /// Learned preshape position y, m.
    pub preshape_y: f64,
    /// Distance between them in the x–y plane, mm.
    pub displacement_mm: f64,
    /// Direction of the displacement line, degrees, within ±90° of α.
    pub direction_deg: f64,
}

/// One row of `distributions.csv`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DistributionRow {
    /// α, degrees.
    pub alpha_deg: f64,
    /// σ along the major axis, m.
    pub sigma_major_m: f64,
    /// σ along the minor axis, m.
    pub sigma_minor_m: f64,
    /// The object's nominal x, m.
    pub center_x: f64,
    /// The object's nominal y, m.
    pub center_y: f64,
    /// The object's radius, m.
    pub object_radius_m: f64,
}

/// The direction of a line (degrees, modulo 180°) expressed within ±90° of `reference`.
pub fn axial_near(direction_deg: f64, reference_deg: f64) -> f64 {
    let d = (direction_deg - reference_deg).rem_euclid(180.0);
    reference_deg + if d > 90.0 { d - 180.0 } else { d }
}

struct AtHalf {
    path: Vec<(f64, f64, f64)>,
    yaw: f64,
    end: (f64, f64),
}

fn at_half(policy: &GraspPolicy, until: f64) -> Result<AtHalf> {
    let mv = policy
        .movement(&policy.params())
        .map_err(super::ExperimentError::Setup)?;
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

pub(crate) fn run(ctx: &Ctx, config: &Config, learning: &fig3::Config) -> Result<Vec<String>> {
    ctx.progress.set_total(learning.cost(ctx.opts.seeds.len()));
    let sessions = fig3::sessions(ctx, learning, None)?;
    let scene = Scene::load(learning.learn_config(0.0, 1).model)
        .map_err(|e| super::ExperimentError::Setup(format!("loading the scene: {e}")))?;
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

/// The summary of a Fig. 4 folder, from `adaptation.csv`.
pub(crate) fn summary(dir: &Path) -> Result<Vec<String>> {
    let adapt: Vec<AdaptationRow> = read_csv(&dir.join("adaptation.csv"))?;
    let alphas: Vec<f64> = adapt.iter().map(|r| r.alpha_deg).collect();
    let yaw: Vec<f64> = adapt.iter().map(|r| r.yaw_rad).collect();
    let dirs: Vec<f64> = adapt.iter().map(|r| r.direction_deg).collect();
    let (cy, cd) = (pearson(&alphas, &yaw), pearson(&alphas, &dirs));
    let range = |v: &[f64]| {
        v.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            })
    };
    let (y0, y1) = range(&yaw);
    let disp: Vec<f64> = adapt.iter().map(|r| r.displacement_mm).collect();
    let (d0, d1) = range(&disp);
    Ok(vec![
        "# Fig. 4: adaptation of the end-effector to α".into(),
        String::new(),
        format!(
            "{} sessions (α × seed); correlations pool all of them.",
            adapt.len()
        ),
        String::new(),
        "| quantity | ours | paper |".into(),
        "|---|---|---|".into(),
        format!(
            "| (B) yaw at T/2 | {y0:.3}–{y1:.3} rad (initial {:.3}) | 1.64–1.68 rad |",
            adapt.first().map_or(f64::NAN, |r| r.yaw_initial_rad)
        ),
        format!(
            "| (B) R, p (yaw vs α) | R = {:.3}, {} | R = 0.998, p = 0.002 |",
            cy.r,
            p_text(cy.p)
        ),
        format!("| (C) preshape displacement | {d0:.1}–{d1:.1} mm | — |"),
        format!(
            "| (C) R, p (direction vs α) | R = {:.3}, {} | R = 0.992, p = 0.008 |",
            cd.r,
            p_text(cd.p)
        ),
        String::new(),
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
    let a: Vec<f64> = adapt.iter().map(|r| r.alpha_deg).collect();
    let yaw: Vec<f64> = adapt.iter().map(|r| r.yaw_rad).collect();
    let dirs: Vec<f64> = adapt.iter().map(|r| r.direction_deg).collect();
    let (cy, cd) = (pearson(&a, &yaw), pearson(&a, &dirs));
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
                note: format!("R = {:.3}, {}", cy.r, p_text(cy.p)),
            },
            ScatterPanel {
                title: "C: direction of preshape displacement".into(),
                x_label: "alpha (deg)".into(),
                y_label: "direction (deg)".into(),
                points: adapt
                    .iter()
                    .map(|r| (r.alpha_deg, r.direction_deg, color_of(r.alpha_deg)))
                    .collect(),
                note: format!("R = {:.3}, {}", cd.r, p_text(cd.p)),
            },
        ],
    )
    .map_err(plot_err(&path))
}

/// `p = 0.012`, or `p < 0.001` below what three decimals show.
fn p_text(p: f64) -> String {
    if p < 0.001 {
        "p < 0.001".into()
    } else {
        format!("p = {p:.3}")
    }
}

#[cfg(test)]
mod tests {
    use super::axial_near;

    #[test]
    fn axial_directions() {
        assert_eq!(axial_near(10.0, 0.0), 10.0);
        assert_eq!(axial_near(190.0, 0.0), 10.0);
        assert_eq!(axial_near(-170.0, 135.0), 190.0);
        assert_eq!(axial_near(100.0, 0.0), -80.0);
    }
}
