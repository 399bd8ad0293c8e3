//! `pi2grasp grasp`: the scripted grasp of the cylinder.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;

use pi2grasp::grasp::scripted::{scripted_grasp, ScriptParams};
use pi2grasp::grasp::GraspDefinition;
use pi2grasp::scene::{models_dir, Scene};

/// Options of `pi2grasp grasp`.
#[derive(Debug, Args)]
pub struct GraspArgs {
    /// Scene MJCF file.
    #[arg(long, default_value_os_t = models_dir().join("scene_cylinder.xml"))]
    pub model: PathBuf,
    /// Object offset from its nominal position along x, cm.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub dx_cm: f64,
    /// Object offset from its nominal position along y, cm.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub dy_cm: f64,
}

/// Runs it and prints the outcome.
pub fn run(a: GraspArgs) -> Result<()> {
    for (name, v) in [("--dx-cm", a.dx_cm), ("--dy-cm", a.dy_cm)] {
        anyhow::ensure!(
            v.is_finite() && v.abs() <= 20.0,
            "{name} must be a finite number within ±20 cm, got {v}"
        );
    }
    let scene =
        Scene::load(&a.model).with_context(|| format!("loading scene {}", a.model.display()))?;
    let mut data = scene.new_data()?;
    let mut ik = scene.palm_ik()?;
    // The learning task's timing; the 3 mm reference: the hand closed at the planned pose on the object at
    // its nominal pose, in the same closing time.
    let params = ScriptParams::default();
    let grasp = pi2grasp::grasp::with_measured_reference(
        &scene,
        &GraspDefinition::cylinder_power_grasp(),
        params.close_time,
    )
    .map_err(anyhow::Error::msg)?;
    let out = scripted_grasp(
        &scene,
        &mut ik,
        &mut data,
        &grasp,
        &params,
        [a.dx_cm / 100.0, a.dy_cm / 100.0],
        |_| {},
    )?;
    let ok = out.relative_error < 0.003;
    let lifted = out.object_rise >= 0.09 && out.slip_during_hold < 0.003;
    println!(
        "scripted grasp of the cylinder (object offset {:+.1} cm, {:+.1} cm)",
        a.dx_cm, a.dy_cm
    );
    println!(
        "  object in palm after closing: ({:+.1}, {:+.1}, {:+.1}) mm; error vs plan {:.2} mm -> {}",
        out.object_in_palm_closed.x * 1e3,
        out.object_in_palm_closed.y * 1e3,
        out.object_in_palm_closed.z * 1e3,
        out.relative_error * 1e3,
        if ok {
            "success (< 3 mm)"
        } else {
            "failure (>= 3 mm)"
        }
    );
    println!(
        "  lift: object rose {:.1} mm, slipped {:.2} mm in the palm over the hold -> {}",
        out.object_rise * 1e3,
        out.slip_during_hold * 1e3,
        if lifted { "held" } else { "dropped" }
    );
    println!("  {} physics steps", out.steps);
    Ok(())
}
