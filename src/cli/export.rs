//! `pi2grasp export`: a policy's planned joint trajectory at the WAM's control rate, for a real robot.
//!
//! The options, the output folder and the files; the trajectory itself, its derivatives, torques and the
//! check against the WAM's and the BarrettHand's limits (with their sources) are the library's
//! [`pi2grasp::grasp::export`]. A trajectory that exceeds a limit is refused, naming the joint, the quantity
//! and the time, with a time scale that passes where one exists, and no file is written.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;

use pi2grasp::grasp::export::{max_time_scale, suggest_time_scale, JointTrajectory, HAND_COLUMNS};
use pi2grasp::grasp::GraspPolicy;
use pi2grasp::report::lock::{install_set, staging_dir, OutputLock, COMMIT_FILE};
use pi2grasp::report::{read_text_limited, write_set_atomic, TEXT_LIMIT};
use pi2grasp::robot::{WAM_DOF, WAM_LIMITS};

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
    #[arg(long, default_value_t = 500.0, allow_negative_numbers = true)]
    pub rate: f64,
    /// Slow the motion down by this factor (the DMP's τ and T, and the lift time, are multiplied by it; at
    /// most to a 60 s movement and a 10 s lift).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub time_scale: f64,
    /// Scene MJCF file whose arm and hand the IK uses (default: the scene of the policy's own object, as
    /// `learn` built it); it must hold the policy's object.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Output folder (locked while export runs; other files there are refused without --force).
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing wam_joints.csv and bhand.csv, or write into a folder that holds other files.
    #[arg(long)]
    pub force: bool,
}

/// The arm trajectory file (`t,j1,…,j7`: s, rad).
pub const ARM_FILE: &str = "wam_joints.csv";
/// The hand trajectory file (`t,spread,f1,f2,f3`: s, rad).
pub const HAND_FILE: &str = "bhand.csv";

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
    if !(a.time_scale.is_finite() && a.time_scale >= 1.0) {
        bail!(
            "--time-scale = {}: expected a factor >= 1 (1 = the policy's own timing; the largest depends on the \
             policy: its movement may take at most 60 s, its lift at most 10 s)",
            a.time_scale
        );
    }
    if a.out.exists() && !a.out.is_dir() {
        bail!("--out {}: exists and is not a folder", a.out.display());
    }
    let text = read_text_limited(&a.policy, TEXT_LIMIT)
        .with_context(|| format!("reading policy {}", a.policy.display()))?;
    let policy = GraspPolicy::from_json(&text)
        .map_err(|e| anyhow::anyhow!("policy {}: {e}", a.policy.display()))?;
    let max_scale = max_time_scale(&policy);
    if a.time_scale > max_scale {
        bail!(
            "--time-scale = {}: expected a factor in [1, {max_scale}] for this policy (its movement of {} s may \
             be slowed to at most 60 s, its lift of {} s to at most 10 s)",
            a.time_scale,
            policy.timing.duration,
            policy.timing.lift_time
        );
    }
    let policy = policy
        .with_goal_shift(a.dx_cm / 100.0, a.dy_cm / 100.0)
        .map_err(anyhow::Error::msg)
        .with_context(|| format!("policy {}", a.policy.display()))?;
    // Locked for the whole run and checked (foreign files, old exports) before anything is planned.
    let lock = OutputLock::acquire(&a.out, 0)?;
    super::note_swept(&lock);
    // Without --force: other files and old exports refused. With it the old pair stays until the new one
    // replaces it as a set.
    if !a.force {
        super::check_out_folder(&a.out, "export", &[ARM_FILE, HAND_FILE], false)?;
    }
    let in_policy = |e: pi2grasp::grasp::export::ExportError| {
        anyhow::anyhow!("policy {}: {e}", a.policy.display())
    };
    let p = JointTrajectory::plan(&policy, a.rate, a.time_scale, a.model.as_deref())
        .map_err(in_policy)?;
    let n = p.t.len();
    println!(
        "policy {} (T = {:.3} s, x{} time scale), {n} samples at {} Hz",
        a.policy.display(),
        policy.timing.duration * a.time_scale,
        a.time_scale,
        a.rate
    );
    println!("joint  peak |velocity| rad/s (limit)  peak |acceleration| rad/s²  peak |torque| N·m (limit)");
    for (j, limit) in WAM_LIMITS.iter().enumerate().take(WAM_DOF) {
        println!(
            "  j{}   {:>8.4} ({:>3})                {:>8.3}                 {:>7.2} ({:>2})",
            j + 1,
            JointTrajectory::peak(&p.qd, j),
            limit.velocity,
            JointTrajectory::peak(&p.qdd, j),
            JointTrajectory::peak(&p.torque, j),
            p.torque_limits[j]
        );
    }
    if p.servo.clamped > 0 {
        println!(
            "note: the policy's hand targets lie outside the hand's range at {} of {n} samples (by up to {:.4} rad): \
             bhand.csv holds them clamped onto it, as the simulated servo clamps them",
            p.servo.clamped, p.servo.farthest
        );
    }
    if p.servo.rate_limited > 0 {
        println!(
            "note: the BarrettHand's speed holds the hand's set-points back at {} of {n} samples: bhand.csv holds \
             them rate-limited, as the simulated servo limits them",
            p.servo.rate_limited
        );
    }
    if let Some((kind, why)) = p.first_violation() {
        let hint = suggest_time_scale(
            &policy,
            a.rate,
            a.model.as_deref(),
            &p,
            a.time_scale,
            kind,
            max_scale,
        )
        .map_err(in_policy)?;
        bail!("refused: {why}; nothing written (the limits: docs/export.md; {hint})");
    }
    let mut arm = csv::Writer::from_writer(Vec::new());
    arm.write_record(["t", "j1", "j2", "j3", "j4", "j5", "j6", "j7"])?;
    let mut hand = csv::Writer::from_writer(Vec::new());
    hand.write_record(std::iter::once("t").chain(HAND_COLUMNS))?;
    for ((time, qk), hk) in p.t.iter().zip(&p.q).zip(&p.hand) {
        let mut row = vec![format!("{time:.6}")];
        row.extend(qk.iter().map(|v| format!("{v:.9}")));
        arm.write_record(&row)?;
        let mut row = vec![format!("{time:.6}")];
        row.extend(hk.iter().map(|v| format!("{v:.9}")));
        hand.write_record(&row)?;
    }
    // Both files or neither: written into a staging folder, which then takes the folder's place with its
    // other files (`pi2grasp::report::lock::install_set`): a reader or a kill sees the old pair or the new.
    let staging = staging_dir(&a.out, "export");
    let staged = std::fs::create_dir_all(&staging)
        .map_err(anyhow::Error::from)
        .and_then(|()| {
            write_set_atomic(&[
                (staging.join(ARM_FILE), arm.into_inner()?),
                (staging.join(HAND_FILE), hand.into_inner()?),
            ])?;
            Ok(())
        })
        .with_context(|| format!("writing the trajectory into {}", staging.display()));
    if let Err(e) = staged {
        let _ = std::fs::remove_dir_all(&staging);
        return Err(e);
    }
    let installed = install_set(&a.out, &staging, &|n| n == ARM_FILE || n == HAND_FILE)
        .with_context(|| format!("moving the trajectory into {}", a.out.display()));
    if installed.is_err() && !a.out.join(COMMIT_FILE).exists() {
        let _ = std::fs::remove_dir_all(&staging);
    }
    installed?;
    drop(lock);
    println!(
        "{n} samples at {} Hz ({:.3} s) within the WAM's joint limits and the BarrettHand's -> {}/{{{ARM_FILE},{HAND_FILE}}}",
        a.rate,
        p.t.last().copied().unwrap_or(0.0),
        a.out.display()
    );
    Ok(())
}
