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
//!
//! With `--achieved` it instead measures the exploration a roll-out actually achieves (issue 40): each sample
//! is simulated (the object at its mean position) beside the noise-free roll-out, and per dimension group it
//! prints the calibration target, the mean maximum absolute deviation of the DMP's trajectory and of the
//! simulated palm and hand over [0, T], and their standard deviations at T/2 (the hand starts closing) and
//! at T (the pose the 3 mm criterion reads):
//!
//! ```text
//! cargo run --release --example exploration_profile -- CONFIG.toml --achieved [--samples N]
//! group,target,dmp_mean_max,sim_mean_max,dmp_sd_half,sim_sd_half,dmp_sd_end,sim_sd_end
//! ```
//! (metres for position, radians otherwise.)

use anyhow::{anyhow, bail, Result};
use pi2grasp::grasp::exploration::calibrate;
use pi2grasp::grasp::policy::{GraspPolicy, GROUPS};
use pi2grasp::grasp::task::GraspTask;
use pi2grasp::grasp::uncertainty::ObjectOffset;
use pi2grasp::session::{initial_policy, load_scene, LearnConfig, ValidLearnConfig};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

fn main() -> Result<()> {
    let mut config = LearnConfig::default();
    let mut samples = 400usize;
    let mut achieved = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--samples" => {
                samples = args
                    .next()
                    .ok_or_else(|| anyhow!("--samples needs a number"))?
                    .parse()?
            }
            "--achieved" => achieved = true,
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
    if achieved {
        return print_achieved(&config, policy, &sigmas, samples);
    }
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

/// The ten DMP dimensions of a simulated state: palm position, palm orientation as the policy's rotation
/// vector, hand joints.
fn state_of(policy: &GraspPolicy, task: &GraspTask, data: &pi2grasp::mujoco::Data) -> [f64; 10] {
    let scene = task.scene();
    let palm = scene.palm_pose(data);
    let r = policy
        .orientation_reference
        .to_rotation_vector(&palm.rotation);
    let t = palm.translation.vector;
    let h = scene.hand.posture(data);
    [t.x, t.y, t.z, r.x, r.y, r.z, h[0], h[1], h[2], h[3]]
}

/// Simulated states over [0, T] of the roll-out with `theta`, the object at its mean.
fn simulate(policy: &GraspPolicy, task: &GraspTask, theta: &[f64]) -> Vec<[f64; 10]> {
    let duration = policy.timing.duration;
    let mut states = Vec::new();
    task.run_observed(
        theta,
        &ObjectOffset {
            dx: 0.0,
            dy: 0.0,
            yaw: 0.0,
        },
        |data| {
            if data.time() <= duration + 1e-9 {
                states.push(state_of(policy, task, data));
            }
        },
    );
    states
}

/// Per group: the target, and the mean maximum deviation and the SD at T/2 and T, planned and simulated.
fn print_achieved(
    config: &ValidLearnConfig,
    policy: GraspPolicy,
    sigmas: &[f64],
    samples: usize,
) -> Result<()> {
    let scene = load_scene(config).map_err(|e| anyhow!(e))?;
    let task = GraspTask::new(
        scene,
        policy.clone(),
        config.position_distribution().map_err(|e| anyhow!(e))?,
        0,
        config.seed,
    )?;
    let theta0 = policy.params();
    let n_theta = policy.dmp.n_theta();
    let planned0 = policy.trajectory(&theta0).map_err(|e| anyhow!(e))?;
    let sim0 = simulate(&policy, &task, &theta0);
    let (np, ns) = (planned0.ys.nrows(), sim0.len());
    // Per sample and dimension: max |dev|, dev at T/2, dev at T; planned (0) and simulated (1).
    let mut stats = vec![[[0.0f64; 3]; 2]; 10];
    let mut sq = vec![[[0.0f64; 3]; 2]; 10];
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    for _ in 0..samples {
        let mut theta = theta0.clone();
        for (v, s) in theta.iter_mut().zip(sigmas).take(n_theta) {
            let e: f64 = StandardNormal.sample(&mut rng);
            *v += s * e;
        }
        let planned = policy.trajectory(&theta).map_err(|e| anyhow!(e))?;
        let sim = simulate(&policy, &task, &theta);
        if sim.len() != ns {
            bail!(
                "a perturbed roll-out ended early ({} of {ns} steps)",
                sim.len()
            );
        }
        for d in 0..10 {
            let dev_p = |k: usize| planned.ys[(k, d)] - planned0.ys[(k, d)];
            let dev_s = |k: usize| sim[k][d] - sim0[k][d];
            let max_p = (0..np).map(|k| dev_p(k).abs()).fold(0.0, f64::max);
            let max_s = (0..ns).map(|k| dev_s(k).abs()).fold(0.0, f64::max);
            let rows = [
                [max_p, dev_p(np / 2), dev_p(np - 1)],
                [max_s, dev_s(ns / 2), dev_s(ns - 1)],
            ];
            for (src, row) in rows.iter().enumerate() {
                stats[d][src][0] += row[0];
                for m in 1..3 {
                    sq[d][src][m] += row[m] * row[m];
                }
            }
        }
    }
    let targets = [
        config.noise.position,
        config.noise.orientation,
        config.noise.hand,
    ];
    let names = ["position", "orientation", "hand"];
    println!(
        "group,target,dmp_mean_max,sim_mean_max,dmp_sd_half,sim_sd_half,dmp_sd_end,sim_sd_end"
    );
    for (g, dims) in GROUPS.iter().enumerate() {
        let n = (samples * dims.len()) as f64;
        let mean = |src: usize| dims.clone().map(|d| stats[d][src][0]).sum::<f64>() / n;
        let sd =
            |src: usize, m: usize| (dims.clone().map(|d| sq[d][src][m]).sum::<f64>() / n).sqrt();
        println!(
            "{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
            names[g],
            targets[g],
            mean(0),
            mean(1),
            sd(0, 1),
            sd(1, 1),
            sd(0, 2),
            sd(1, 2)
        );
    }
    Ok(())
}
