//! `pi2grasp bench`: how fast the scene simulates, bare and inside the harness.
//!
//! - `raw_steps_per_s`: bare `mj_step` on the scene, replaying the controls recorded from a scripted grasp;
//! - `harness_steps_per_s`: the project's loop (`mj_step1` → PD + bias and hand servos → `mj_step2`) on the
//!   same grasp; `harness_efficiency` is their ratio, measured in alternating rounds so that machine load
//!   hits both alike;
//! - `rollout_ms`: one scripted grasp end to end (IK of the whole path + simulation).

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;

use pi2grasp::grasp::scripted::{
    execute_script, plan_script, scripted_grasp, setup_script, ScriptParams,
};
use pi2grasp::grasp::GraspDefinition;
use pi2grasp::mujoco::Data;
use pi2grasp::robot::Ik;
use pi2grasp::scene::{models_dir, Scene};

/// Options of `pi2grasp bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Output directory; bench.csv is written there.
    #[arg(long, default_value = "results/bench")]
    pub out: PathBuf,
    /// Scene MJCF file.
    #[arg(long, default_value_os_t = models_dir().join("scene_cylinder.xml"))]
    pub model: PathBuf,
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
    let mut ik = Ik::new(
        scene.model.clone(),
        scene.wam.clone(),
        scene.hand.palm_site,
        scene.reach_posture(),
    )?;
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

    let (mut raw, mut harness, mut rollout) = (Vec::new(), Vec::new(), Vec::new());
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
        rollout.push(t.elapsed().as_secs_f64() * 1e3);
    }
    let raw = median(raw);
    let harness = median(harness);
    let rows = [
        ("raw_steps_per_s", raw),
        ("harness_steps_per_s", harness),
        ("harness_efficiency", harness / raw),
        ("rollout_ms", median(rollout)),
        ("rollout_steps", steps as f64),
        ("timestep_s", scene.model.timestep()),
    ];
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let path = a.out.join("bench.csv");
    let tmp = a.out.join(".bench.csv.tmp");
    {
        let mut f =
            std::fs::File::create(&tmp).with_context(|| format!("writing {}", tmp.display()))?;
        writeln!(f, "metric,value")?;
        for (k, v) in rows {
            writeln!(f, "{k},{v}")?;
        }
        f.sync_all()?;
    }
    std::fs::rename(&tmp, &path).with_context(|| format!("writing {}", path.display()))?;
    for (k, v) in rows {
        println!("{k:<22} {v:.4}");
    }
    println!("wrote {}", path.display());
    Ok(())
}
