//! `pi2grasp render`: executes a saved policy in its own object's scene (the learning task's roll-out) and
//! draws a filmstrip of keyframes, one row per object position: DIR/filmstrip.png and DIR/filmstrip.csv.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use pi2grasp::grasp::{
    GraspPolicy, GraspTask, ObjectOffset, PositionDistribution, RotatedGaussian,
};
use pi2grasp::mujoco::render::{Camera, Renderer, MAX_SIDE, MIN_SIDE};
use pi2grasp::render::{
    draw_filmstrip, keyframe_times, picture_size, record, FilmRow, FilmStyle, MAX_CAPTION_LINES,
};
use pi2grasp::report::lock::OutputLock;
use pi2grasp::report::{read_text_limited, write_atomic, TEXT_LIMIT};

/// Most rows (`--trials`) one filmstrip holds.
const MAX_TRIALS: usize = 20;

/// The files `render` writes into its folder.
const OURS: [&str; 2] = ["filmstrip.png", "filmstrip.csv"];

/// Options of `pi2grasp render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// A policy file (policy_initial.json or policy_final.json of a session).
    #[arg(long)]
    pub policy: PathBuf,
    /// Scene MJCF file (default: the scene of the policy's own object); it must hold the policy's object.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Object offset from its nominal position along x, cm (one row).
    #[arg(long, allow_negative_numbers = true, conflicts_with_all = ["trials", "seed"])]
    pub dx_cm: Option<f64>,
    /// Object offset along y, cm (one row).
    #[arg(long, allow_negative_numbers = true, conflicts_with_all = ["trials", "seed"])]
    pub dy_cm: Option<f64>,
    /// Rows: this many object positions drawn from the distribution as `eval` draws them (the same seed
    /// gives eval's first N trials).
    #[arg(long)]
    pub trials: Option<usize>,
    /// Seed of the trial positions (with --trials; default 1, as eval).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Orientation α of the distribution's major axis, degrees (only with --trials or --seed; default 45).
    #[arg(long, allow_negative_numbers = true)]
    pub alpha_deg: Option<f64>,
    /// σ along the major axis, cm (only with --trials or --seed; default 5).
    #[arg(long, allow_negative_numbers = true)]
    pub sigma_major_cm: Option<f64>,
    /// σ along the minor axis, cm (only with --trials or --seed; default 0.5).
    #[arg(long, allow_negative_numbers = true)]
    pub sigma_minor_cm: Option<f64>,
    /// Keyframes per row (1..=12): 4 gives approach, contact, closed, lifted.
    #[arg(long, default_value_t = 4, conflicts_with = "animate")]
    pub frames: usize,
    /// Instead of the filmstrip, write the whole roll-out as an animation to FILE (.gif, or .mp4 where
    /// ffmpeg is installed): a frame every 1/fps s, labelled with t, the last with the verdict.
    #[arg(long, value_name = "FILE")]
    pub animate: Option<PathBuf>,
    /// Frames per second of --animate (1..=60).
    #[arg(long, default_value_t = 10, requires = "animate")]
    pub fps: u32,
    /// With --animate: a second policy (same object and timing) drawn beside the first, e.g. the learned
    /// beside the initial.
    #[arg(long, value_name = "FILE", requires = "animate")]
    pub beside: Option<PathBuf>,
    /// Width of one frame, px.
    #[arg(long, default_value_t = 480)]
    pub width: usize,
    /// Height of one frame, px.
    #[arg(long, default_value_t = 360)]
    pub height: usize,
    /// A camera of the scene: overview, side, grasp_closeup or top.
    #[arg(long, default_value = "grasp_closeup")]
    pub camera: String,
    /// Output folder for filmstrip.png and filmstrip.csv.
    #[arg(long, default_value = "results/render")]
    pub out: PathBuf,
    /// Replace an existing filmstrip, or write into a folder that holds other files.
    #[arg(long)]
    pub force: bool,
}

#[derive(Serialize)]
struct Row {
    trial: usize,
    object_x: f64,
    object_y: f64,
    success: bool,
    relative_error_mm: f64,
    lift: bool,
    fault: String,
    frame_times: String,
}

pub(super) fn offsets(a: &RenderArgs) -> Result<Vec<ObjectOffset>> {
    for (name, v) in [("--dx-cm", a.dx_cm), ("--dy-cm", a.dy_cm)] {
        if let Some(v) = v {
            if !(v.is_finite() && v.abs() <= 50.0) {
                bail!("{name} = {v}: expected a finite offset in [-50, 50] cm");
            }
        }
    }
    let given = [
        ("--alpha-deg", a.alpha_deg),
        ("--sigma-major-cm", a.sigma_major_cm),
        ("--sigma-minor-cm", a.sigma_minor_cm),
    ];
    if a.trials.is_none() && a.seed.is_none() {
        if let Some((name, _)) = given.iter().find(|(_, v)| v.is_some()) {
            bail!(
                "{name} shapes the distribution of --trials: without --trials (or --seed) render draws one \
                 row at --dx-cm/--dy-cm and would not use it"
            );
        }
        return Ok(vec![ObjectOffset {
            dx: a.dx_cm.unwrap_or(0.0) / 100.0,
            dy: a.dy_cm.unwrap_or(0.0) / 100.0,
            yaw: 0.0,
        }]);
    }
    let n = a.trials.unwrap_or(1);
    if !(1..=MAX_TRIALS).contains(&n) {
        bail!("--trials = {n}: expected 1..={MAX_TRIALS} rows");
    }
    let dist = super::gaussian_from_args(
        a.alpha_deg.unwrap_or(45.0),
        a.sigma_major_cm.unwrap_or(5.0),
        a.sigma_minor_cm.unwrap_or(0.5),
    )?;
    // As eval draws its trials.
    let mut rng = ChaCha8Rng::seed_from_u64(a.seed.unwrap_or(1));
    Ok((0..n).map(|_| dist.sample(&mut rng)).collect())
}

/// The scene's camera named `name` (`--camera`), or an error listing the cameras it has.
pub(super) fn scene_camera(scene: &pi2grasp::scene::Scene, name: &str) -> Result<Camera> {
    pi2grasp::render::scene_camera(scene, name).map_err(|e| anyhow::anyhow!("--{e}"))
}

/// Runs it: the filmstrip (`--animate` is `super::animate::run`, dispatched in `cli/mod.rs`).
pub fn run(a: RenderArgs) -> Result<()> {
    let offsets = offsets(&a)?;
    if a.out.exists() && !a.out.is_dir() {
        bail!("--out {}: exists and is not a folder", a.out.display());
    }
    let text = read_text_limited(&a.policy, TEXT_LIMIT).context("reading the policy")?;
    let policy = GraspPolicy::from_json(&text)
        .map_err(|e| anyhow::anyhow!("policy {}: {e}", a.policy.display()))?;
    let times = keyframe_times(&policy.timing, a.frames).map_err(|e| anyhow::anyhow!("--{e}"))?;
    // Every size limit is checked before anything is simulated or drawn.
    for (name, v) in [("--width", a.width), ("--height", a.height)] {
        if !(MIN_SIDE..=MAX_SIDE).contains(&v) {
            bail!("{name} = {v}: expected {MIN_SIDE}..={MAX_SIDE} px");
        }
    }
    picture_size(a.width, a.height, times.len(), offsets.len(), MAX_CAPTION_LINES).map_err(|e| {
        anyhow::anyhow!(
            "--width {} --height {} --frames {} with {} row(s): {e}; use fewer --frames or --trials, or smaller frames",
            a.width,
            a.height,
            a.frames,
            offsets.len()
        )
    })?;
    let scene = policy
        .grasp
        .scene(a.model.as_deref())
        .with_context(|| format!("the scene of policy {}", a.policy.display()))?;
    let camera = scene_camera(&scene, &a.camera)?;
    let mut renderer = Renderer::new(scene.model.clone(), a.width, a.height)
        .map_err(|e| anyhow::anyhow!("--width {} --height {}: {e}", a.width, a.height))?;
    let lock = OutputLock::acquire(&a.out, 0)?;
    super::note_swept(&lock);
    super::check_out_folder(&a.out, "render", &OURS, a.force)?;

    let nominal = scene.object_nominal.translation.vector;
    let dist = RotatedGaussian::new(0.0, 0.0, 0.0)?;
    let task = GraspTask::with_eval_offsets(
        scene.clone(),
        policy.clone(),
        Box::new(dist),
        offsets.clone(),
    )?;
    let theta = policy.params();
    let mut rows = Vec::with_capacity(offsets.len());
    let mut csv_rows = Vec::with_capacity(offsets.len());
    let bar = super::conventions::progress_bar(
        offsets.len() as u64,
        "{bar:30} roll-out {pos}/{len} [{elapsed} < {eta}]",
    );
    for (i, o) in offsets.iter().enumerate() {
        let take = record(&task, &theta, o, &times);
        bar.inc(1);
        let label = if offsets.len() == 1 && a.trials.is_none() {
            format!(
                "object at dx = {:+.1} cm, dy = {:+.1} cm from nominal",
                o.dx * 100.0,
                o.dy * 100.0
            )
        } else {
            format!(
                "trial {i}: object at dx = {:+.1} cm, dy = {:+.1} cm from nominal",
                o.dx * 100.0,
                o.dy * 100.0
            )
        };
        let out = &take.outcome;
        csv_rows.push(Row {
            trial: i,
            object_x: nominal.x + o.dx,
            object_y: nominal.y + o.dy,
            success: out.success,
            relative_error_mm: out.relative_error_mm,
            lift: out.lift,
            fault: pi2grasp::grasp::Fault::text_of(&out.fault),
            frame_times: take
                .frames
                .iter()
                .map(|f| format!("{:.3}", f.time))
                .collect::<Vec<_>>()
                .join(" "),
        });
        rows.push(FilmRow { label, take });
    }
    let name = a
        .policy
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let title = format!(
        "{} ({}, object {}), camera {}",
        name,
        a.policy
            .parent()
            .and_then(|p| p.file_name())
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        policy.grasp.object,
        a.camera
    );
    bar.finish_and_clear();
    let png = a.out.join("filmstrip.png");
    draw_filmstrip(
        &png,
        &title,
        &scene,
        &mut renderer,
        &FilmStyle { camera },
        &rows,
    )?;
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in &csv_rows {
        w.serialize(r)?;
    }
    let csv_path = a.out.join("filmstrip.csv");
    let bytes = w
        .into_inner()
        .with_context(|| format!("writing {}", csv_path.display()))?;
    write_atomic(&csv_path, &bytes)?;
    drop(lock);
    let ok = csv_rows.iter().filter(|r| r.success).count();
    println!(
        "{} of {} roll-outs succeed (3 mm) -> {}",
        ok,
        csv_rows.len(),
        png.display()
    );
    Ok(())
}
