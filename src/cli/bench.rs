//! `pi2grasp bench`: how fast the scene simulates, bare and inside the harness.
//!
//! - `raw_steps_per_s`: bare `mj_step` on the scene, replaying the controls recorded from a scripted grasp;
//! - `harness_steps_per_s`: the project's loop (`mj_step1` → PD + bias and hand servos → `mj_step2`) on the
//!   same grasp; `harness_efficiency` is their ratio, measured in alternating rounds so that machine load
//!   hits both alike;
//! - `rollout_ms`: one roll-out of the learning task end to end (DMP, IK of the whole path, reach + grasp +
//!   lift simulated); `scripted_rollout_ms`: the scripted grasp with its 2 s hold;
//! - `session_s_1thread`, `session_s_2threads`: a paper-default learning session (30 updates of 20 + 20
//!   roll-outs) with 1 and 2 worker threads, and their ratio `session_speedup`.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;

use pi2grasp::grasp::scripted::{
    execute_script, plan_script, scripted_grasp, setup_script, ScriptParams,
};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use pi2grasp::grasp::{GraspDefinition, GraspTask, ObjectOffset};
use pi2grasp::mujoco::Data;
use pi2grasp::scene::{models_dir, Scene};
use pi2grasp::session::{initial_policy, run_session, LearnConfig};

/// Options of `pi2grasp bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Output directory; bench.csv is written there.
    #[arg(long, default_value = "results/bench")]
    pub out: PathBuf,
    /// Scene MJCF file.
    #[arg(long, default_value_os_t = models_dir().join("scene_cylinder.xml"))]
    pub model: PathBuf,
    /// Updates of the timed learning sessions (paper scale: 30; 0 skips the session rows).
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u32).range(0..=1000))]
    pub session_updates: u32,
    /// Alternating measurement rounds.
    #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub rounds: u32,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Runs the benchmark.
pub fn run(a: BenchArgs) -> Result<()> {
    let scene =
        Scene::load(&a.model).with_context(|| format!("loading scene {}", a.model.display()))?;
    let mut data = scene.new_data()?;
    let mut ik = scene.palm_ik()?;
    let grasp = GraspDefinition::cylinder_power_grasp();
    let params = ScriptParams::default();
    let sp = plan_script(&scene, &mut ik, &grasp, &params)?;

    // Record the controls of one harness run.
    let nu = scene.model.nu();
    let mut controls: Vec<f64> = Vec::new();
    setup_script(&scene, &mut data, &grasp, &sp, [0.0, 0.0])?;
    let start = Data::new(scene.model.clone())?;
    let mut start = start;
    start.copy_from(&data)?;
    let steps = execute_script(&scene, &mut data, &grasp, &params, &sp, |d| {
        controls.extend_from_slice(d.ctrl())
    })?
    .steps;

    // The learning task's roll-out: reach + grasp + lift of the paper-default initial policy.
    let config = LearnConfig::default();
    let policy = initial_policy(&config, &scene).map_err(anyhow::Error::msg)?;
    let theta = policy.params();
    let task = GraspTask::with_eval_offsets(
        Scene::load(&a.model)?,
        policy,
        config.position_distribution().map_err(anyhow::Error::msg)?,
        vec![],
    )?;

    let (mut raw, mut harness, mut rollout, mut scripted) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..a.rounds {
        data.copy_from(&start)?;
        let t = Instant::now();
        for u in controls.chunks_exact(nu) {
            data.ctrl_mut().copy_from_slice(u);
            data.step()?;
        }
        raw.push(steps as f64 / t.elapsed().as_secs_f64());

        data.copy_from(&start)?;
        let t = Instant::now();
        let n = execute_script(&scene, &mut data, &grasp, &params, &sp, |_| {})?.steps;
        harness.push(n as f64 / t.elapsed().as_secs_f64());

        let t = Instant::now();
        scripted_grasp(
            &scene,
            &mut ik,
            &mut data,
            &grasp,
            &params,
            [0.0, 0.0],
            |_| {},
        )?;
        scripted.push(t.elapsed().as_secs_f64() * 1e3);

        let t = Instant::now();
        let out = task.run(
            &theta,
            &ObjectOffset {
                dx: 0.0,
                dy: 0.0,
                yaw: 0.0,
            },
        );
        rollout.push(t.elapsed().as_secs_f64() * 1e3);
        anyhow::ensure!(
            out.fault.is_none(),
            "benchmark roll-out faulted: {:?}",
            out.fault
        );
    }
    let raw = median(raw);
    let harness = median(harness);
    let mut rows = vec![
        ("raw_steps_per_s", raw),
        ("harness_steps_per_s", harness),
        ("harness_efficiency", harness / raw),
        ("rollout_ms", median(rollout)),
        ("scripted_rollout_ms", median(scripted)),
        ("scripted_rollout_steps", steps as f64),
        ("timestep_s", scene.model.timestep()),
    ];
    if a.session_updates > 0 {
        let tmp = std::env::temp_dir().join(format!("pi2grasp-bench-{}", std::process::id()));
        let mut times = Vec::new();
        for threads in [1, 2] {
            let dir = tmp.join(format!("t{threads}"));
            let c = LearnConfig {
                updates: a.session_updates as usize,
                ..LearnConfig::default()
            };
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()?;
            let t = Instant::now();
            pool.install(|| run_session(&c, &dir, false, Arc::new(AtomicBool::new(false)), |_| {}))
                .map_err(anyhow::Error::msg)?;
            times.push(t.elapsed().as_secs_f64());
        }
        let _ = std::fs::remove_dir_all(&tmp);
        rows.push(("session_updates", a.session_updates as f64));
        rows.push(("session_s_1thread", times[0]));
        rows.push(("session_s_2threads", times[1]));
        rows.push(("session_speedup", times[0] / times[1]));
    }
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let path = a.out.join("bench.csv");
    let tmp = a.out.join(".bench.csv.tmp");
    {
        let mut f =
            std::fs::File::create(&tmp).with_context(|| format!("writing {}", tmp.display()))?;
        writeln!(f, "metric,value")?;
        for &(k, v) in &rows {
            writeln!(f, "{k},{v}")?;
        }
        f.sync_all()?;
    }
    std::fs::rename(&tmp, &path).with_context(|| format!("writing {}", path.display()))?;
    for &(k, v) in &rows {
        println!("{k:<22} {v:.4}");
    }
    println!("wrote {}", path.display());
    Ok(())
}
