//! `pi2grasp export`: a policy's planned joint trajectory at the WAM's control rate, for a real robot.
//!
//! The policy's DMP (its own timing, read from the file, optionally slowed down by `--time-scale`) is
//! integrated at `1/rate`, followed by the same 0.3 s settle and lift the simulation runs; every palm pose is
//! solved by the same damped-least-squares IK, seeded from the previous sample, to a tolerance far below the
//! simulation's (1e-9 m, 1e-8 rad), so that finite differences at 2 ms measure the motion and not the
//! solver's convergence. Velocities and accelerations are central differences (the trajectory starts and
//! ends at rest). Every sample is checked against the WAM's joint limits; a trajectory that exceeds one is
//! refused, naming the joint, the quantity and the time, and no file is written:
//! - position: the joint ranges of barrett.md (`/work/shared/reference/barrett.md`, "Joint limits", [JHU]);
//! - velocity: the `velocity` of the same source's joint `<limit>` elements (jhu-lcsr/barrett_model,
//!   `models/components.urdf.xacro`, which barrett.md cites as [JHU]): 0.5 rad/s for J1–J3, 0.2 rad/s for
//!   J4–J7; barrett.md itself lists no velocity limit;
//! - acceleration: barrett.md lists no acceleration limit either; what bounds a joint's acceleration is the
//!   torque its motor can give, so the check is the inverse dynamics of the planned motion (MuJoCo's
//!   `mj_inverse` on our model of arm and hand, constraints off, object not carried): the torque
//!   `M(q) q̈ + c(q, q̇) + g(q)` of each joint within its effort limit (barrett.md: "Efforts in [JHU]:
//!   60/60/45/20/5/5/5 N·m", the motors' `ctrlrange` in `models/scene_cylinder.xml`).

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;

use pi2grasp::grasp::{GraspPolicy, GraspTask, RotatedGaussian};
use pi2grasp::report::write_atomic;
use pi2grasp::robot::WAM_DOF;
use pi2grasp::scene::Scene;

/// Options of `pi2grasp export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// A policy file (policy_initial.json or policy_final.json of a session).
    #[arg(long)]
    pub policy: PathBuf,
    /// Object offset from its nominal position along x, cm: the DMP goal's x moves with it (as in Fig. 6).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub dx_cm: f64,
    /// Object offset along y, cm: the DMP goal's y moves with it.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub dy_cm: f64,
    /// Samples per second (the WAM's control loop runs at 500 Hz).
    #[arg(long, default_value_t = 500.0)]
    pub rate: f64,
    /// Slow the motion down by this factor (the DMP's τ and T, and the lift time, are multiplied by it).
    #[arg(long, default_value_t = 1.0)]
    pub time_scale: f64,
    /// Scene MJCF file whose arm and hand the IK uses (default: the scene of the policy's own object, as
    /// `learn` built it); it must hold the policy's object.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

/// The arm trajectory file (`t,j1,…,j7`: s, rad).
pub const ARM_FILE: &str = "wam_joints.csv";
/// The hand trajectory file (`t,spread,f1,f2,f3`: s, rad).
pub const HAND_FILE: &str = "bhand.csv";

/// The position and velocity limits of one WAM joint.
#[derive(Debug, Clone, Copy)]
pub struct JointLimit {
    /// Lowest position, rad.
    pub lower: f64,
    /// Highest position, rad.
    pub upper: f64,
    /// Largest |velocity|, rad/s.
    pub velocity: f64,
}

const fn limit(lower: f64, upper: f64, velocity: f64) -> JointLimit {
    JointLimit {
        lower,
        upper,
        velocity,
    }
}

/// The WAM's joint position limits (barrett.md: "J1 ±2.6, J2 ±1.985, J3 ±2.8, J4 −0.9…π, J5 −4.8…1.3,
/// J6 ±1.5707, J7 ±2.95 [JHU]") and velocity limits ([JHU] `<limit velocity>`), J1 … J7.
#[allow(clippy::approx_constant)] // J6's ±1.5707 is the source's number, not π/2
pub const WAM_LIMITS: [JointLimit; WAM_DOF] = [
    limit(-2.6, 2.6, 0.5),
    limit(-1.985, 1.985, 0.5),
    limit(-2.8, 2.8, 0.5),
    limit(-0.9, std::f64::consts::PI, 0.2),
    limit(-4.8, 1.3, 0.2),
    limit(-1.5707, 1.5707, 0.2),
    limit(-2.95, 2.95, 0.2),
];

/// The first sample (in time) that breaks a limit, described with its joint, quantity and time.
fn first_violation(
    t: &[f64],
    q: &[[f64; WAM_DOF]],
    qd: &[[f64; WAM_DOF]],
    torque: &[[f64; WAM_DOF]],
    torque_limits: &[f64; WAM_DOF],
) -> Option<String> {
    for k in 0..t.len() {
        for (j, lim) in WAM_LIMITS.iter().enumerate() {
            let name = format!("j{}", j + 1);
            let time = t[k];
            if !(lim.lower..=lim.upper).contains(&q[k][j]) {
                return Some(format!(
                    "joint {name} position {:.4} rad at t = {time:.3} s is outside the WAM's range [{}, {}] rad",
                    q[k][j], lim.lower, lim.upper
                ));
            }
            if qd[k][j].abs() > lim.velocity {
                return Some(format!(
                    "joint {name} velocity {:.4} rad/s at t = {time:.3} s exceeds the WAM's limit {} rad/s",
                    qd[k][j], lim.velocity
                ));
            }
            if torque[k][j].abs() > torque_limits[j] {
                return Some(format!(
                    "joint {name} acceleration needs {:.2} N·m at t = {time:.3} s, beyond the WAM's effort limit {} N·m",
                    torque[k][j], torque_limits[j]
                ));
            }
        }
    }
    None
}

/// The joint torques of the arm that give `q`, `qd`, `qdd` (inverse dynamics, constraints off, the hand
/// held at its planned posture, at rest relative to the flange).
fn arm_torques(
    policy: &GraspPolicy,
    model_path: Option<&std::path::Path>,
    scene: &Scene,
    q: &[[f64; WAM_DOF]],
    qd: &[[f64; WAM_DOF]],
    qdd: &[[f64; WAM_DOF]],
    hand: &[pi2grasp::robot::HandPosture],
) -> Result<Vec<[f64; WAM_DOF]>> {
    let mut model = match policy.grasp.scene(model_path) {
        Ok(s) => std::sync::Arc::try_unwrap(s.model)
            .map_err(|_| anyhow::anyhow!("the dynamics model is shared"))?,
        Err(e) => bail!("loading the model again for the inverse dynamics: {e}"),
    };
    model.disable_constraints();
    let model = std::sync::Arc::new(model);
    let mut data = pi2grasp::mujoco::Data::new(model.clone())?;
    scene.reset(&mut data)?;
    scene.place_object(&mut data, 0.0, 0.0, 0.0);
    let wam = &scene.wam;
    let mut out = Vec::with_capacity(q.len());
    for k in 0..q.len() {
        wam.set_q(&mut data, &q[k]);
        scene.hand.set_posture(&model, &mut data, &hand[k])?;
        data.qvel_mut().fill(0.0);
        data.qacc_mut().fill(0.0);
        for (j, joint) in wam.joints.iter().enumerate() {
            data.qvel_mut()[joint.dof_adr] = qd[k][j];
            data.qacc_mut()[joint.dof_adr] = qdd[k][j];
        }
        data.inverse()?;
        out.push(std::array::from_fn(|j| {
            data.qfrc_inverse()[wam.joints[j].dof_adr]
        }));
    }
    Ok(out)
}

/// Central differences (one-sided at the ends; the trajectory starts and ends at rest, so the end
/// accelerations use the rest assumption: the sample before the first and after the last equal them).
fn derivatives(q: &[[f64; WAM_DOF]], dt: f64) -> (Vec<[f64; WAM_DOF]>, Vec<[f64; WAM_DOF]>) {
    let n = q.len();
    let at = |k: isize| q[k.clamp(0, n as isize - 1) as usize];
    let mut qd = Vec::with_capacity(n);
    let mut qdd = Vec::with_capacity(n);
    for k in 0..n as isize {
        let (a, b, c) = (at(k - 1), at(k), at(k + 1));
        qd.push(std::array::from_fn(|j| (c[j] - a[j]) / (2.0 * dt)));
        qdd.push(std::array::from_fn(|j| {
            (c[j] - 2.0 * b[j] + a[j]) / (dt * dt)
        }));
    }
    (qd, qdd)
}

/// Runs it.
pub fn run(a: ExportArgs) -> Result<()> {
    if !(a.rate.is_finite() && (10.0..=5000.0).contains(&a.rate)) {
        bail!(
            "--rate = {}: expected a sample rate in [10, 5000] Hz (the WAM runs at 500)",
            a.rate
        );
    }
    for (name, v) in [("--dx-cm", a.dx_cm), ("--dy-cm", a.dy_cm)] {
        if !(v.is_finite() && v.abs() <= 50.0) {
            bail!("{name} = {v}: expected an offset in [-50, 50] cm");
        }
    }
    if !(a.time_scale.is_finite() && (1.0..=100.0).contains(&a.time_scale)) {
        bail!(
            "--time-scale = {}: expected a factor in [1, 100] (1 = the policy's own timing)",
            a.time_scale
        );
    }
    let text = std::fs::read_to_string(&a.policy)
        .with_context(|| format!("reading policy {}", a.policy.display()))?;
    let policy = GraspPolicy::from_json(&text)
        .map_err(|e| anyhow::anyhow!("policy {}: {e}", a.policy.display()))?;
    let mut policy =
        pi2grasp::experiments::fig6::shifted(&policy, a.dx_cm / 100.0, a.dy_cm / 100.0)
            .with_context(|| format!("policy {}", a.policy.display()))?;
    let dt = 1.0 / a.rate;
    let tau = policy.dmp.tau() * a.time_scale;
    policy
        .dmp
        .set_tau(tau)
        .map_err(|e| anyhow::anyhow!("--time-scale {}: {e}", a.time_scale))?;
    policy.timing.duration *= a.time_scale;
    policy.timing.lift_time *= a.time_scale;
    policy.timing.plan_dt = dt;
    policy.timing.check().map_err(|e| {
        anyhow::anyhow!(
            "policy {} at --rate {} --time-scale {}: {e}",
            a.policy.display(),
            a.rate,
            a.time_scale
        )
    })?;
    let scene = policy
        .grasp
        .scene(a.model.as_deref())
        .with_context(|| format!("the scene of policy {}", a.policy.display()))?;
    let theta = policy.params();
    let hold = RotatedGaussian::new(0.0, 0.0, 0.0)?;
    let task = GraspTask::with_eval_offsets(scene, policy.clone(), Box::new(hold), Vec::new())?;
    let mut ik = task.scene().palm_ik()?;
    ik.options.pos_tol = 1e-9;
    ik.options.rot_tol = 1e-8;
    ik.options.max_iters = 2000;
    let (plan, _) = task
        .plan(&mut ik, &theta)
        .map_err(|e| anyhow::anyhow!("policy {}: {e}", a.policy.display()))?;
    let n = plan.arm.len().min(plan.hand.len());
    let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    let q = &plan.arm[..n];
    let (qd, qdd) = derivatives(q, dt);
    let torque = arm_torques(
        &policy,
        a.model.as_deref(),
        task.scene(),
        q,
        &qd,
        &qdd,
        &plan.hand[..n],
    )?;
    let limits = task.scene().wam.torque_limits;
    let peak = |xs: &[[f64; WAM_DOF]], j: usize| xs.iter().map(|x| x[j].abs()).fold(0.0, f64::max);
    println!(
        "policy {} (T = {:.3} s, x{} time scale), {n} samples at {} Hz",
        a.policy.display(),
        policy.timing.duration,
        a.time_scale,
        a.rate
    );
    println!("joint  peak |velocity| rad/s (limit)  peak |acceleration| rad/s²  peak |torque| N·m (limit)");
    for j in 0..WAM_DOF {
        println!(
            "  j{}   {:>8.4} ({:>3})                {:>8.3}                 {:>7.2} ({:>2})",
            j + 1,
            peak(&qd, j),
            WAM_LIMITS[j].velocity,
            peak(&qdd, j),
            peak(&torque, j),
            limits[j]
        );
    }
    if let Some(why) = first_violation(&t, q, &qd, &torque, &limits) {
        // Velocities scale with 1/time-scale: the factor that brings the fastest joint to its limit.
        let slower = (0..WAM_DOF)
            .map(|j| peak(&qd, j) / WAM_LIMITS[j].velocity)
            .fold(0.0, f64::max)
            * a.time_scale;
        bail!(
            "refused: {why}; nothing written (the limits: README, `pi2grasp export`; the velocities fit from \
             --time-scale {:.2} on, the torques must then be checked again)",
            slower.max(a.time_scale)
        );
    }
    let mut arm = csv::Writer::from_writer(Vec::new());
    arm.write_record(["t", "j1", "j2", "j3", "j4", "j5", "j6", "j7"])?;
    let mut hand = csv::Writer::from_writer(Vec::new());
    hand.write_record(["t", "spread", "f1", "f2", "f3"])?;
    for ((time, qk), hk) in t.iter().zip(q).zip(&plan.hand[..n]) {
        let mut row = vec![format!("{time:.6}")];
        row.extend(qk.iter().map(|v| format!("{v:.9}")));
        arm.write_record(&row)?;
        let mut row = vec![format!("{time:.6}")];
        row.extend(hk.iter().map(|v| format!("{v:.9}")));
        hand.write_record(&row)?;
    }
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    for (name, w) in [(ARM_FILE, arm), (HAND_FILE, hand)] {
        let path = a.out.join(name);
        write_atomic(&path, &w.into_inner()?)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    println!(
        "{n} samples at {} Hz ({:.3} s) within the WAM's joint limits -> {}/{{{ARM_FILE},{HAND_FILE}}}",
        a.rate,
        t.last().copied().unwrap_or(0.0),
        a.out.display()
    );
    Ok(())
}
