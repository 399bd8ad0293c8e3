//! `pi2grasp render --animate FILE`: a whole roll-out (or one per `--trials` position, and a second policy
//! `--beside` the first) as a GIF or MP4 (`pi2grasp::render::animate`). Sizes are checked before anything
//! is simulated; an existing FILE is refused without `--force`.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

use pi2grasp::grasp::{GraspPolicy, GraspTask, ObjectOffset, RotatedGaussian};
use pi2grasp::mujoco::render::Renderer;
use pi2grasp::render::animate::{
    animation_times, encode_gif, encode_mp4, ffmpeg_available, AnimationSize,
};
use pi2grasp::render::{
    compose_rgb, record, render_qpos, verdict_lines, GridLayout, KeyTime, Take, Tile, Tone,
    MAX_CAPTION_LINES,
};
use pi2grasp::report::{read_text_limited, write_atomic, TEXT_LIMIT};
use pi2grasp::scene::Scene;

use super::render::RenderArgs;

/// The animation's format, from FILE's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Gif,
    Mp4,
}

fn read_policy(path: &Path) -> Result<GraspPolicy> {
    let text = read_text_limited(path, TEXT_LIMIT).context("reading the policy")?;
    GraspPolicy::from_json(&text).map_err(|e| anyhow::anyhow!("policy {}: {e}", path.display()))
}

/// A column's caption: the policy file's stem without `policy_` (`initial`, `final`).
fn label_of(path: &Path) -> String {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    stem.strip_prefix("policy_").unwrap_or(&stem).to_string()
}

/// Runs `render --animate file`.
pub fn run(a: &RenderArgs, file: &Path) -> Result<()> {
    let format = target_format(file, a.force)?;
    let offsets = super::render::offsets(a)?;
    let (paths, policies) = read_policies(a)?;
    let times =
        animation_times(&policies[0].timing, a.fps).map_err(|e| anyhow::anyhow!("--{e}"))?;
    let layout = GridLayout::new(
        file,
        (a.width, a.height),
        policies.len(),
        offsets.len(),
        MAX_CAPTION_LINES,
    )?;
    let size = AnimationSize::check(&layout, times.len())
        .map_err(|e| anyhow::anyhow!("--animate {}: {e}", file.display()))?;

    let scene = policies[0]
        .grasp
        .scene(a.model.as_deref())
        .with_context(|| format!("the scene of policy {}", a.policy.display()))?;
    let camera = super::render::scene_camera(&scene, &a.camera)?;
    let mut renderer = Renderer::new(scene.model.clone(), a.width, a.height)
        .map_err(|e| anyhow::anyhow!("--width {} --height {}: {e}", a.width, a.height))?;
    if let Some(parent) = file.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .with_context(|| format!("creating {}", parent.display()))?;
    }

    let labels: Vec<String> = paths.iter().map(|p| label_of(p)).collect();
    let takes = record_takes(&scene, &policies, &offsets, &times)?;
    let title = format!(
        "{}, {}, {} fps",
        labels.join(" beside "),
        a.policy
            .parent()
            .and_then(|p| p.file_name())
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        a.fps
    );
    let mut data = scene.new_data()?;
    let mut frames = Vec::with_capacity(times.len());
    for k in 0..times.len() {
        let mut grid = Vec::with_capacity(takes.len());
        for (o, row) in offsets.iter().zip(&takes) {
            let mut tiles = Vec::with_capacity(row.len());
            for (take, label) in row.iter().zip(&labels) {
                let image = render_qpos(&mut renderer, &mut data, &take.frames[k].qpos, &camera)?;
                let lines = caption(take, k, label, k + 1 == times.len());
                tiles.push(Tile { image, lines });
            }
            let header = format!(
                "object at dx = {:+.1} cm, dy = {:+.1} cm from nominal",
                o.dx * 100.0,
                o.dy * 100.0
            );
            grid.push((header, tiles));
        }
        frames.push(compose_rgb(&layout, &title, &grid)?);
    }
    match format {
        Format::Gif => {
            let bytes = encode_gif(&frames, layout.width, layout.height, a.fps)?;
            write_atomic(file, &bytes).with_context(|| format!("writing {}", file.display()))?;
        }
        Format::Mp4 => encode_mp4(file, &frames, layout.width, layout.height, a.fps)?,
    }
    let bytes = std::fs::metadata(file).map(|m| m.len()).unwrap_or(0);
    print_outcomes(&offsets, &takes, &labels);
    println!(
        "{} frames at {} fps, {} × {} px, {} bytes (estimated at most {}) -> {}",
        size.frames,
        a.fps,
        size.width,
        size.height,
        bytes,
        size.estimated_bytes,
        file.display()
    );
    Ok(())
}

/// The animation's format from `file`'s extension, checked before any work: MP4 needs ffmpeg, a folder is
/// refused, and an existing file without `--force`.
fn target_format(file: &Path, force: bool) -> Result<Format> {
    let format = match file.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("gif") => Format::Gif,
        Some(e) if e.eq_ignore_ascii_case("mp4") => Format::Mp4,
        _ => bail!(
            "--animate {}: expected a .gif or .mp4 file name",
            file.display()
        ),
    };
    if format == Format::Mp4 && !ffmpeg_available() {
        bail!(
            "--animate {}: an MP4 needs ffmpeg, which is not installed (Debian: apt-get install ffmpeg); write a .gif instead",
            file.display()
        );
    }
    if file.is_dir() {
        bail!("--animate {}: is a folder", file.display());
    }
    if file.exists() && !force {
        bail!(
            "{} exists; choose another file or pass --force to replace it",
            file.display()
        );
    }
    Ok(format)
}

/// `--policy` and the `--beside` policy, with their paths; the two must share object and timing, since
/// they are drawn in one scene, frame by frame.
fn read_policies(a: &RenderArgs) -> Result<(Vec<PathBuf>, Vec<GraspPolicy>)> {
    let mut paths = vec![a.policy.clone()];
    paths.extend(a.beside.clone());
    let policies: Vec<GraspPolicy> = paths
        .iter()
        .map(|p| read_policy(p))
        .collect::<Result<_>>()?;
    if let Some(p) = policies.get(1) {
        if p.timing != policies[0].timing || p.grasp.object != policies[0].grasp.object {
            bail!(
                "--beside {}: its object or timing differs from --policy {}; the two are drawn in one scene, frame by frame",
                paths[1].display(),
                paths[0].display()
            );
        }
    }
    Ok((paths, policies))
}

/// Every policy rolled out at every offset, recorded at `times`: `takes[row][column]`, one row per offset.
fn record_takes(
    scene: &Scene,
    policies: &[GraspPolicy],
    offsets: &[ObjectOffset],
    times: &[KeyTime],
) -> Result<Vec<Vec<Take>>> {
    let dist = RotatedGaussian::new(0.0, 0.0, 0.0)?;
    let bar = super::conventions::progress_bar(
        (offsets.len() * policies.len()) as u64,
        "{bar:30} roll-out {pos}/{len} [{elapsed} < {eta}]",
    );
    let mut takes = Vec::with_capacity(offsets.len());
    for o in offsets {
        let mut row = Vec::with_capacity(policies.len());
        for p in policies {
            let task =
                GraspTask::with_eval_offsets(scene.clone(), p.clone(), Box::new(dist), vec![*o])?;
            row.push(record(&task, &p.params(), o, times));
            bar.inc(1);
        }
        takes.push(row);
    }
    bar.finish_and_clear();
    Ok(takes)
}

/// The caption of frame `k` of a take: label and time, and on the last frame the verdict.
fn caption(take: &Take, k: usize, label: &str, last: bool) -> Vec<(String, Tone)> {
    let s = &take.frames[k];
    let stopped = if s.reached { "" } else { " (stopped)" };
    let mut lines = vec![(
        format!("{label}, t = {:.2} s{stopped}", s.time),
        Tone::Plain,
    )];
    if last {
        lines.extend(verdict_lines(take));
    }
    lines
}

/// One line per roll-out: where the object was, and how the grasp went.
fn print_outcomes(offsets: &[ObjectOffset], takes: &[Vec<Take>], labels: &[String]) {
    for (o, row) in offsets.iter().zip(takes) {
        for (take, label) in row.iter().zip(labels) {
            let v = &take.outcome;
            println!(
                "{label} at dx = {:+.1} cm, dy = {:+.1} cm: {} ({:.1} mm), lift {}",
                o.dx * 100.0,
                o.dy * 100.0,
                if v.success { "success" } else { "miss" },
                v.relative_error_mm,
                if v.lift { "held" } else { "failed" }
            );
        }
    }
}
