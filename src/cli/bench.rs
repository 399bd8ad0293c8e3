//! `pi2grasp bench`: how fast the scene simulates, bare and inside the harness.
//!
//! - `raw_steps_per_s`: bare `mj_step` on the scene, replaying the controls recorded from a scripted grasp;
//! - `harness_steps_per_s`: the project's loop (`mj_step1` → PD + bias and hand servos → `mj_step2`) on the
//!   same grasp; `harness_efficiency` is their ratio, measured in alternating rounds so that machine load
//!   hits both alike;
//! - `rollout_ms`: one roll-out of the learning task end to end as an evaluation runs it (DMP, IK of the whole
//!   path, reach + grasp + lift simulated); `exploration_rollout_ms`: the same roll-out stopped at the 3 mm
//!   verdict, as exploration runs it, in the same rounds, and `exploration_speedup`, their ratio;
//!   `scripted_rollout_ms`: the scripted grasp with its 2 s hold;
//! - `share_*`: where the time of a roll-out goes, from a profiling pass over [`PROFILE_POSITIONS`] object
//!   positions (MuJoCo's stage timers on, see [`pi2grasp::mujoco::timers`]): planning (DMP + IK), the
//!   simulated phases (reach, close, settle, lift + hold), and across them the physics stages (collision,
//!   constraint making, solver, the rest of the step), the harness's own loop (plan sampling, PD, servos,
//!   checks) and reading the verdict; with `solver_iterations_per_step` and `contacts_per_step`;
//! - `session_s_1thread`, `session_s_2threads`: a paper-default learning session (30 updates of 20 + 20
//!   roll-outs) with 1 and 2 worker threads, the median of `--session-repeats` runs each (alternating), and
//!   their ratio `session_speedup`; and in the same alternating rounds the session under the pick-up
//!   criterion (`success = "pickup"`: every roll-out lifts) with 2 threads, `session_s_pickup_2threads`, and
//!   its ratio to the paper's criterion's, `pickup_session_ratio`;
//! - `peak_rss_mb`: the process's peak resident memory (Linux `VmHWM`) at the end.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;

use pi2grasp::grasp::scripted::{
    execute_script, plan_script, scripted_grasp, setup_script, ScriptParams,
};

use pi2grasp::grasp::task::{RolloutExtent, SETTLE_TIME};
use pi2grasp::grasp::{GraspDefinition, GraspTask, ObjectOffset, PositionDistribution};
use pi2grasp::mujoco::{Data, Timer};
use pi2grasp::report::write_atomic;
use pi2grasp::robot::{ArmController, ArmGains};
use pi2grasp::scene::sim::run_plan;
use pi2grasp::scene::{models_dir, Scene};
use pi2grasp::session::{initial_policy, LearnConfig, Session, SessionFolder};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// MuJoCo's stage timers read before and after each profiled roll-out (indices as used below).
const STAGES: [Timer; 5] = [
    Timer::Step,
    Timer::Collision,
    Timer::MakeConstraints,
    Timer::ProjectConstraints,
    Timer::Solver,
];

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
    /// Runs of each timed session (the median is reported).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100))]
    pub session_repeats: u32,
}

/// Object positions of the profiling pass (drawn from the paper-default distribution with seed 17).
pub const PROFILE_POSITIONS: usize = 8;

/// Time (s) of the parts of the profiled roll-outs.
#[derive(Debug, Default)]
struct Profile {
    planning: f64,
    reach: f64,
    close: f64,
    settle: f64,
    lift: f64,
    verdict: f64,
    step: f64,
    collision: f64,
    make: f64,
    solver: f64,
    steps: f64,
    solver_iterations: f64,
    contacts: f64,
}

/// Runs full roll-outs of `theta` on `offsets` with MuJoCo's timers on, timing each part.
fn profile(task: &GraspTask, theta: &[f64], offsets: &[ObjectOffset]) -> Result<Profile> {
    let scene = task.scene();
    let timing = task.policy().timing;
    let mut ik = scene.palm_ik()?;
    let mut data = scene.new_data()?;
    let controller = ArmController::new(ArmGains::default());
    let mut p = Profile::default();
    pi2grasp::mujoco::set_timers(true);
    let result = (|| -> Result<()> {
        for o in offsets {
            let t = Instant::now();
            let (plan, n_move) = task
                .plan_with(&mut ik, theta, RolloutExtent::Full)
                .map_err(anyhow::Error::msg)?;
            p.planning += t.elapsed().as_secs_f64();
            scene.reset(&mut data)?;
            scene.wam.set_q(&mut data, &plan.arm[0]);
            scene
                .hand
                .set_posture(&scene.model, &mut data, &plan.hand[0])?;
            scene.place_object(&mut data, o.dx, o.dy, o.yaw);
            data.forward()?;
            let before = STAGES.map(|s| data.timer(s));
            let mut last = Instant::now();
            let mut phases = [0.0; 3];
            let (mut steps, mut iters, mut contacts) = (0.0, 0.0, 0.0);
            let mut count = |d: &Data| {
                steps += 1.0;
                iters += d.ffi().solver_iter as f64;
                contacts += d.ncon() as f64;
            };
            run_plan(
                scene,
                &controller,
                &mut data,
                &plan,
                timing.duration + SETTLE_TIME,
                |d| {
                    let now = Instant::now();
                    let t = d.time();
                    let k = if t <= timing.duration / 2.0 {
                        0
                    } else if t <= timing.duration {
                        1
                    } else {
                        2
                    };
                    phases[k] += (now - last).as_secs_f64();
                    last = now;
                    count(d);
                },
            )?;
            let t = Instant::now();
            let closed = scene.object_in_palm(&data);
            std::hint::black_box(closed);
            p.verdict += t.elapsed().as_secs_f64();
            let t = Instant::now();
            run_plan(
                scene,
                &controller,
                &mut data,
                &plan.tail(n_move - 1),
                timing.lift_time + timing.hold_time,
                &mut count,
            )?;
            p.lift += t.elapsed().as_secs_f64();
            p.reach += phases[0];
            p.close += phases[1];
            p.settle += phases[2];
            let after = STAGES.map(|s| data.timer(s));
            p.step += after[0] - before[0];
            p.collision += after[1] - before[1];
            p.make += after[2] - before[2] + after[3] - before[3];
            p.solver += after[4] - before[4];
            p.steps += steps;
            p.solver_iterations += iters;
            p.contacts += contacts;
        }
        Ok(())
    })();
    pi2grasp::mujoco::set_timers(false);
    result.map(|_| p)
}

/// The process's peak resident set size (MB), from /proc/self/status (Linux); NaN elsewhere.
fn peak_rss_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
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

    let (mut raw, mut harness, mut rollout, mut scripted, mut short) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let origin = ObjectOffset {
        dx: 0.0,
        dy: 0.0,
        yaw: 0.0,
    };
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
        let out = task.run(&theta, &origin);
        rollout.push(t.elapsed().as_secs_f64() * 1e3);
        anyhow::ensure!(
            out.fault.is_none(),
            "benchmark roll-out faulted: {:?}",
            out.fault
        );
        let t = Instant::now();
        let out = task.run_with(&theta, &origin, RolloutExtent::Verdict);
        short.push(t.elapsed().as_secs_f64() * 1e3);
        anyhow::ensure!(
            out.fault.is_none(),
            "benchmark roll-out faulted: {:?}",
            out.fault
        );
    }
    let raw = median(raw);
    let harness = median(harness);
    let (rollout, short) = (median(rollout), median(short));
    let mut rows = vec![
        ("raw_steps_per_s", raw),
        ("harness_steps_per_s", harness),
        ("harness_efficiency", harness / raw),
        ("rollout_ms", rollout),
        ("exploration_rollout_ms", short),
        ("exploration_speedup", rollout / short),
        ("scripted_rollout_ms", median(scripted)),
        ("scripted_rollout_steps", steps as f64),
        ("timestep_s", scene.model.timestep()),
    ];
    let offsets: Vec<ObjectOffset> = {
        let d = config.distribution().map_err(anyhow::Error::msg)?;
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        (0..PROFILE_POSITIONS).map(|_| d.sample(&mut rng)).collect()
    };
    rows.extend(profile(&task, &theta, &offsets)?.shares());
    if a.session_updates > 0 {
        rows.extend(session_rows(&a)?);
    }
    rows.push(("peak_rss_mb", peak_rss_mb()));
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let path = a.out.join("bench.csv");
    let mut text = String::from("metric,value\n");
    for &(k, v) in &rows {
        text.push_str(&format!("{k},{v}\n"));
    }
    write_atomic(&path, text.as_bytes()).with_context(|| format!("writing {}", path.display()))?;
    for &(k, v) in &rows {
        println!("{k:<32} {v:.4}");
    }
    println!("wrote {}", path.display());
    Ok(())
}

impl Profile {
    /// The rows of `bench.csv` the profile gives: each stage's and each physics stage's share of a full
    /// roll-out's time, the solver's iterations and the contacts per step.
    fn shares(&self) -> Vec<(&'static str, f64)> {
        let p = self;
        let total = p.planning + p.reach + p.close + p.settle + p.lift + p.verdict;
        let sim = p.reach + p.close + p.settle + p.lift;
        vec![
            ("share_planning", p.planning / total),
            ("share_reach", p.reach / total),
            ("share_close", p.close / total),
            ("share_settle", p.settle / total),
            ("share_lift", p.lift / total),
            ("share_verdict", p.verdict / total),
            ("share_physics_collision", p.collision / total),
            ("share_physics_constraint_setup", p.make / total),
            ("share_physics_solver", p.solver / total),
            (
                "share_physics_other",
                (p.step - p.collision - p.make - p.solver) / total,
            ),
            ("share_harness_loop", (sim - p.step) / total),
            ("solver_iterations_per_step", p.solver_iterations / p.steps),
            ("contacts_per_step", p.contacts / p.steps),
        ]
    }
}

/// The rows of `bench.csv` of the session timing: a paper-default session of `--session-updates` updates
/// with 1 and 2 threads, `--session-repeats` runs each (medians), in a temporary folder.
fn session_rows(a: &BenchArgs) -> Result<Vec<(&'static str, f64)>> {
    let tmp = std::env::temp_dir().join(format!("pi2grasp-bench-{}", std::process::id()));
    let mut times = [Vec::new(), Vec::new(), Vec::new()];
    let c = LearnConfig {
        updates: a.session_updates as usize,
        ..LearnConfig::default()
    };
    let pickup = LearnConfig {
        success: pi2grasp::grasp::SuccessCriterion::Pickup,
        ..c.clone()
    }
    .check()?;
    let c = c.check()?;
    for r in 0..a.session_repeats {
        for (i, (threads, c)) in [(1, &c), (2, &c), (2, &pickup)].into_iter().enumerate() {
            let dir = tmp.join(format!("r{r}c{i}"));
            let session = Session::of(c.clone()).threads(threads)?;
            let folder = SessionFolder::create(&dir, false)?;
            let t = Instant::now();
            session.run(&folder, |_| {})?;
            drop(folder);
            times[i].push(t.elapsed().as_secs_f64());
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    let [one, two, picked] = times.map(median);
    Ok(vec![
        ("session_updates", a.session_updates as f64),
        ("session_repeats", a.session_repeats as f64),
        ("session_s_1thread", one),
        ("session_s_2threads", two),
        ("session_speedup", one / two),
        ("session_s_pickup_2threads", picked),
        ("pickup_session_ratio", picked / two),
    ])
}
