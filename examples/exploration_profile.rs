//! How much authority exploration has over time (issue 26): the standard deviation, across roll-outs, of each
//! DMP dimension's deviation from the noise-free trajectory, for the initial policy of a `learn` configuration
//! and the exploration noise a session would start with (calibrated to the paper's 1.4 cm / 0.5° / 6.4°,
//! Sec. V-A; the goal entries left at their mean).
//!
//! With the classic phase gate the forcing term — and so the noise on its weights — fades with the phase, so
//! the fingers can hardly be explored while the hand closes (T/2 … T); a sigmoid gate (`[dmp.gating] kind =
//! "sigmoid"`) keeps it. This prints the profile as CSV on stdout:
//!
//! ```text
//! cargo run --release --example exploration_profile -- [CONFIG.toml] [--samples N]
//! t_s,sd_palm_x_m,sd_palm_y_m,sd_palm_z_m,sd_spread_rad,sd_f1_rad,sd_f2_rad,sd_f3_rad
//! ```
//!
//! CONFIG is a `pi2grasp learn --config` file (default: the default configuration).

use anyhow::{anyhow, bail, Result};
use pi2grasp::grasp::exploration::calibrate;
use pi2grasp::session::{initial_policy, load_scene, LearnConfig};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

fn main() -> Result<()> {
    let mut config = LearnConfig::default();
    let mut samples = 400usize;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--samples" => {
                samples = args
                    .next()
                    .ok_or_else(|| anyhow!("--samples needs a number"))?
                    .parse()?
            }
            s if s.starts_with("--") => bail!("unknown option {s}"),
            path => {
                config = LearnConfig::from_toml_file(std::path::Path::new(path))
                    .map_err(|e| anyhow!(e))?
            }
        }
    }
    let config = config.check().map_err(|e| anyhow!(e))?;
    let scene = load_scene(&config).map_err(|e| anyhow!(e))?;
    let policy = initial_policy(&config, &scene).map_err(|e| anyhow!(e))?;
    let (_, sigmas) =
        calibrate(&policy, &config.noise, 100, config.seed).map_err(|e| anyhow!(e))?;
    let theta0 = policy.params();
    let n_theta = policy.dmp.n_theta();
    let base = policy.trajectory(&theta0).map_err(|e| anyhow!(e))?;
    let dims = [0usize, 1, 2, 6, 7, 8, 9];
    let n = base.ys.nrows();
    let mut sum2 = vec![[0.0f64; 7]; n];
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    for _ in 0..samples {
        let mut theta = theta0.clone();
        for (v, s) in theta.iter_mut().zip(&sigmas).take(n_theta) {
            let e: f64 = StandardNormal.sample(&mut rng);
            *v += s * e;
        }
        let traj = policy.trajectory(&theta).map_err(|e| anyhow!(e))?;
        for (k, row) in sum2.iter_mut().enumerate() {
            for (j, &d) in dims.iter().enumerate() {
                let dev = traj.ys[(k, d)] - base.ys[(k, d)];
                row[j] += dev * dev;
            }
        }
    }
    println!("t_s,sd_palm_x_m,sd_palm_y_m,sd_palm_z_m,sd_spread_rad,sd_f1_rad,sd_f2_rad,sd_f3_rad");
    for (k, row) in sum2.iter().enumerate() {
        let t = base.ts[k];
        let sds: Vec<String> = row
            .iter()
            .map(|s| format!("{:.6}", (s / samples as f64).sqrt()))
            .collect();
        println!("{t:.3},{}", sds.join(","));
    }
    Ok(())
}
