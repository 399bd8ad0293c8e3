//! Rendered frames composed into one labelled PNG: a filmstrip of keyframes per roll-out, or a grid of
//! panels (each grasp of a plan, initial vs learned policy).
//!
//! Frames come from [`Renderer`]; labels are drawn with plotters and the vendored DejaVu Sans
//! ([`crate::charts::plot::register_font`]), so the same input gives the same bytes on the same machine.
//! Files are written atomically (a hidden temporary file, renamed).

use std::path::Path;

use plotters::prelude::*;

use super::keyframes::{Snapshot, Take};
use crate::grasp::task::SUCCESS_TOLERANCE;
use crate::mujoco::render::{Camera, Image, Renderer};
use crate::mujoco::Data;
use crate::scene::Scene;

/// What can go wrong while drawing a picture.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// MuJoCo or the offscreen context failed.
    #[error(transparent)]
    Mujoco(#[from] crate::mujoco::Error),
    /// Composing the picture failed (the text names the file).
    #[error("{0}")]
    Draw(String),
    /// A picture's grid could not be drawn.
    #[error(transparent)]
    Grid(#[from] GridError),
    /// A picture would be larger than a picture may be.
    #[error("{}: {source}", path.display())]
    TooLarge {
        /// The picture.
        path: std::path::PathBuf,
        /// Its size and the limits.
        source: PictureTooLarge,
    },
    /// The drawn file could not be finished: its drawing failed, or it could not be put in place.
    #[error(transparent)]
    Written(#[from] crate::report::DrawnFileError<GridError>),
    /// An MP4 could not be encoded (ffmpeg failed) or put in place.
    #[error(transparent)]
    Video(#[from] crate::report::DrawnFileError<FfmpegFailure>),
    /// The scene has no camera of that name.
    #[error("camera {name}: the scene {scene} has no such camera (it has: {})", cameras.join(", "))]
    NoCamera {
        /// The name asked for.
        name: String,
        /// The scene's file.
        scene: String,
        /// The cameras it has.
        cameras: Vec<String>,
    },
}

/// Why a grid of captioned tiles could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum GridError {
    /// plotters could not draw a part of it.
    #[error(transparent)]
    Plot(#[from] crate::charts::DrawError),
    /// A tile's pixels are not its size.
    #[error("a panel's pixels do not match its size")]
    PanelSize,
}

/// ffmpeg did not encode an animation ([`crate::render::animate`]): its exit status, what it printed, and
/// the error of the pipe that fed it, if any.
#[derive(Debug, thiserror::Error)]
#[error(
    "ffmpeg failed ({status}): {stderr}{}",
    pipe.as_ref().map(|e| format!(" ({e})")).unwrap_or_default()
)]
pub struct FfmpegFailure {
    /// Its exit status.
    pub status: std::process::ExitStatus,
    /// What it wrote to its standard error, trimmed.
    pub stderr: String,
    /// Writing the frames into its pipe failed.
    pub pipe: Option<std::io::Error>,
}

/// A picture larger than [`MAX_PICTURE_SIDE`] px a side or [`MAX_PICTURE_PIXELS`] pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error(
    "{width} × {height} px is too large a picture (at most {MAX_PICTURE_SIDE} px a side and {} million pixels)",
    MAX_PICTURE_PIXELS / 1_000_000
)]
pub struct PictureTooLarge {
    /// Its width, px.
    pub width: usize,
    /// Its height, px.
    pub height: usize,
}

/// The scene's camera named `name`, or [`RenderError::NoCamera`] listing the cameras it has.
pub fn scene_camera(scene: &Scene, name: &str) -> Result<Camera, RenderError> {
    use crate::mujoco::ObjType;
    match scene.model.id(ObjType::Camera, name) {
        Ok(id) => Ok(Camera::Model(id)),
        Err(_) => {
            let ncam = scene.model.ffi().ncam as usize;
            Err(RenderError::NoCamera {
                name: name.to_owned(),
                scene: scene.model.source().to_string(),
                cameras: (0..ncam)
                    .filter_map(|i| scene.model.name(ObjType::Camera, i))
                    .map(str::to_owned)
                    .collect(),
            })
        }
    }
}

/// How a caption line is coloured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tone {
    /// Plain white.
    Plain,
    /// Green: a success.
    Good,
    /// Red: a miss or a fault.
    Bad,
}

/// One rendered image with the caption lines drawn over its top-left corner.
#[derive(Debug, Clone)]
pub struct Tile {
    /// The picture.
    pub image: Image,
    /// Caption lines, top to bottom.
    pub lines: Vec<(String, Tone)>,
}

/// One row of a filmstrip: a header and a recorded roll-out.
#[derive(Debug, Clone)]
pub struct FilmRow {
    /// Drawn above the row (e.g. the trial and the object's offset).
    pub label: String,
    /// The roll-out.
    pub take: Take,
}

/// Camera and tile size of a picture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmStyle {
    /// Where the frames are taken from.
    pub camera: Camera,
}

/// Draws the state with positions `qpos` of `scene` (kinematics recomputed in `data`).
pub fn render_qpos(
    renderer: &mut Renderer,
    data: &mut Data,
    qpos: &[f64],
    camera: &Camera,
) -> Result<Image, RenderError> {
    data.set_qpos(qpos)?;
    data.forward()?;
    Ok(renderer.render(data, camera)?)
}

/// The caption of a roll-out's verdict: the 3 mm criterion with the error in mm, and the lift.
pub fn verdict_lines(take: &Take) -> Vec<(String, Tone)> {
    let o = &take.outcome;
    let tol_mm = SUCCESS_TOLERANCE * 1e3;
    let mut lines = Vec::new();
    if let Some(f) = &o.fault {
        // The whole fault, wrapped (at most 6 lines of 40 characters; a longer one ends with "…").
        for line in wrap(&format!("fault: {f}"), 40, 6) {
            lines.push((line, Tone::Bad));
        }
        return lines;
    }
    if o.success {
        lines.push((
            format!("success: {:.1} mm < {tol_mm:.0} mm", o.relative_error_mm),
            Tone::Good,
        ));
    } else {
        lines.push((
            format!(
                "miss: {:.1} mm \u{2265} {tol_mm:.0} mm",
                o.relative_error_mm
            ),
            Tone::Bad,
        ));
    }
    lines.push((
        if o.lift {
            "picked up (lift held)".to_string()
        } else {
            "not picked up (lift failed)".to_string()
        },
        if o.lift { Tone::Good } else { Tone::Bad },
    ));
    lines
}

/// `text` broken at spaces into lines of at most `width` characters (a longer word is split), at most
/// `max_lines` of them, the last ending with "…" when text was left out.
fn wrap(text: &str, width: usize, max_lines: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut current = String::new();
    for word in text.split_whitespace() {
        let mut word: Vec<char> = word.chars().collect();
        loop {
            let used = current.chars().count();
            let sep = usize::from(used > 0);
            if used + sep + word.len() <= width {
                if sep == 1 {
                    current.push(' ');
                }
                current.extend(word.iter());
                break;
            }
            if used > 0 {
                lines.push(std::mem::take(&mut current));
                continue;
            }
            let rest = word.split_off(width.min(word.len()));
            lines.push(word.iter().collect());
            word = rest;
            if word.is_empty() {
                break;
            }
        }
    }
    if !current.is_empty() {
        lines.push(current);
    }
    if lines.len() > max_lines {
        lines.truncate(max_lines);
        if let Some(last) = lines.last_mut() {
            let keep: String = last.chars().take(width.saturating_sub(1)).collect();
            *last = keep + "…";
        }
    }
    lines
}

fn frame_caption(s: &Snapshot) -> String {
    let t = format!("t = {:.2} s", s.time);
    let mut text = match s.key.name {
        Some(n) => format!("{n}, {t}"),
        None => t,
    };
    if !s.reached {
        text.push_str(" (stopped)");
    }
    text
}

/// The tiles of one recorded roll-out: each keyframe labelled with its time, the last also with the
/// verdict ([`verdict_lines`]).
pub fn take_tiles(
    scene: &Scene,
    renderer: &mut Renderer,
    camera: &Camera,
    take: &Take,
) -> Result<Vec<Tile>, RenderError> {
    let mut data = scene.new_data()?;
    let mut tiles = Vec::with_capacity(take.frames.len());
    for (i, s) in take.frames.iter().enumerate() {
        let image = render_qpos(renderer, &mut data, &s.qpos, camera)?;
        let mut lines = vec![(frame_caption(s), Tone::Plain)];
        if i + 1 == take.frames.len() {
            lines.extend(verdict_lines(take));
        }
        tiles.push(Tile { image, lines });
    }
    Ok(tiles)
}

/// Draws a filmstrip PNG at `path`: one row per recorded roll-out (header: the row's label), its keyframes
/// side by side, rendered from `style.camera` at the renderer's size.
pub fn draw_filmstrip(
    path: &Path,
    title: &str,
    scene: &Scene,
    renderer: &mut Renderer,
    style: &FilmStyle,
    rows: &[FilmRow],
) -> Result<(), RenderError> {
    let mut grid = Vec::with_capacity(rows.len());
    for row in rows {
        grid.push((
            row.label.clone(),
            take_tiles(scene, renderer, &style.camera, &row.take)?,
        ));
    }
    compose(path, title, &grid)
}

const GAP: usize = 6;
const MARGIN: usize = 10;

/// The largest picture [`compose`] draws: 20 000 px a side and 100 million pixels (300 MB of RGB, the
/// tiles as much again).
pub const MAX_PICTURE_SIDE: usize = 20_000;
/// See [`MAX_PICTURE_SIDE`].
pub const MAX_PICTURE_PIXELS: usize = 100_000_000;
/// The most caption lines a filmstrip tile carries: its time, and a verdict of two lines or a fault of up
/// to six ([`verdict_lines`]).
pub const MAX_CAPTION_LINES: usize = 7;

/// The caption font size of tiles `th` px high.
fn font_size(th: usize) -> u32 {
    (th / 22).clamp(12, 40) as u32
}

/// Height of a caption block of `lines` lines at `font`, px.
fn caption_height(lines: usize, font: u32) -> usize {
    if lines == 0 {
        0
    } else {
        lines * (font as usize + 6) + 6
    }
}

/// The size of the picture [`compose`] draws for `rows` rows of at most `cols` tiles of `tw × th` px whose
/// captions have at most `caption_lines` lines, or why it is too large. Callers check it before they
/// render anything (`render` before any roll-out runs).
pub fn picture_size(
    tw: usize,
    th: usize,
    cols: usize,
    rows: usize,
    caption_lines: usize,
) -> Result<(usize, usize), PictureTooLarge> {
    let cols = cols.max(1);
    let font = font_size(th);
    let title_h = 2 * font as usize + 8;
    let header_h = font as usize + 10;
    // A caption taller than its tile continues in a band under the row instead of being cut.
    let below = caption_height(caption_lines, font).saturating_sub(th);
    let width = (2 * MARGIN).saturating_add(
        cols.saturating_mul(tw)
            .saturating_add((cols - 1).saturating_mul(GAP)),
    );
    let height =
        (title_h + MARGIN).saturating_add(rows.saturating_mul(header_h + th + below + GAP));
    if width > MAX_PICTURE_SIDE
        || height > MAX_PICTURE_SIDE
        || width.saturating_mul(height) > MAX_PICTURE_PIXELS
    {
        return Err(PictureTooLarge { width, height });
    }
    Ok((width, height))
}

/// Where a grid of captioned tiles goes: the picture's size and its font (from the tile size).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridLayout {
    /// One tile, px.
    pub tile: (usize, usize),
    /// Tiles per row (the longest row).
    pub cols: usize,
    /// Rows.
    pub rows: usize,
    /// Font size, px.
    pub font: u32,
    /// The band under each row where captions taller than their tiles continue, px.
    pub below: usize,
    /// The whole picture, px.
    pub width: usize,
    /// The whole picture, px.
    pub height: usize,
}

impl GridLayout {
    /// The layout of `rows` rows of at most `cols` tiles of `tw` × `th` px, whose captions have at most
    /// `caption_lines` lines, under a title; refused (naming `path`) beyond [`MAX_PICTURE_SIDE`] px a side
    /// or [`MAX_PICTURE_PIXELS`] pixels ([`picture_size`]).
    pub fn new(
        path: &Path,
        (tw, th): (usize, usize),
        cols: usize,
        rows: usize,
        caption_lines: usize,
    ) -> Result<GridLayout, RenderError> {
        let cols = cols.max(1);
        let (width, height) =
            picture_size(tw, th, cols, rows, caption_lines).map_err(|source| {
                RenderError::TooLarge {
                    path: path.to_path_buf(),
                    source,
                }
            })?;
        let font = font_size(th);
        Ok(GridLayout {
            tile: (tw, th),
            cols,
            rows,
            font,
            below: caption_height(caption_lines, font).saturating_sub(th),
            width,
            height,
        })
    }
}

/// The layout of `rows` (every tile of one size), or an error naming `path`.
fn layout_of(path: &Path, rows: &[(String, Vec<Tile>)]) -> Result<GridLayout, RenderError> {
    let first = rows
        .iter()
        .flat_map(|r| r.1.first())
        .next()
        .ok_or_else(|| RenderError::Draw(format!("{}: nothing to draw", path.display())))?;
    let (tw, th) = (first.image.width, first.image.height);
    if rows
        .iter()
        .flat_map(|r| &r.1)
        .any(|t| t.image.width != tw || t.image.height != th || t.image.rgb.len() != tw * th * 3)
    {
        return Err(RenderError::Draw(format!(
            "{}: the panels differ in size",
            path.display()
        )));
    }
    let cols = rows.iter().map(|r| r.1.len()).max().unwrap_or(1);
    let lines = rows
        .iter()
        .flat_map(|r| &r.1)
        .map(|t| t.lines.len())
        .max()
        .unwrap_or(0);
    GridLayout::new(path, (tw, th), cols, rows.len(), lines)
}

/// Lays out rows of captioned tiles (header, tiles) under a title and writes the PNG at `path` (e.g. each
/// grasp of a plan, or filmstrip rows). Every tile of a picture must have one size.
pub fn compose(path: &Path, title: &str, rows: &[(String, Vec<Tile>)]) -> Result<(), RenderError> {
    let layout = layout_of(path, rows)?;
    crate::charts::plot::register_font();
    let tmp = crate::report::temp_path(path);
    let drawn = (|| -> Result<(), GridError> {
        let root = BitMapBackend::new(&tmp, (layout.width as u32, layout.height as u32))
            .into_drawing_area();
        draw_grid(&root, &layout, title, rows)?;
        Ok(root.present()?)
    })();
    Ok(crate::report::finish_temporary(&tmp, path, drawn)?)
}

/// The grid of `rows` drawn into an RGB buffer of `layout`'s size (one frame of an animation).
pub fn compose_rgb(
    layout: &GridLayout,
    title: &str,
    rows: &[(String, Vec<Tile>)],
) -> Result<Vec<u8>, RenderError> {
    let path = Path::new("the animation frame");
    let needed = layout_of(path, rows)?;
    if needed.tile != layout.tile
        || needed.cols > layout.cols
        || needed.rows != layout.rows
        || needed.below > layout.below
    {
        return Err(RenderError::Draw(
            "an animation frame differs in layout from the first".into(),
        ));
    }
    crate::charts::plot::register_font();
    let mut buf = vec![0u8; layout.width * layout.height * 3];
    {
        let root =
            BitMapBackend::with_buffer(&mut buf, (layout.width as u32, layout.height as u32))
                .into_drawing_area();
        draw_grid(&root, layout, title, rows)?;
        root.present().map_err(GridError::Plot)?;
    }
    Ok(buf)
}

/// Draws the title, each row's header and its captioned tiles.
fn draw_grid(
    root: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    layout: &GridLayout,
    title: &str,
    rows: &[(String, Vec<Tile>)],
) -> Result<(), GridError> {
    let (tw, th) = layout.tile;
    let font = layout.font;
    let title_h = 2 * font as usize + 8;
    let header_h = font as usize + 10;
    let e = GridError::Plot;
    root.fill(&WHITE).map_err(e)?;
    let big = ("sans-serif", font as f64 * 1.3).into_font().color(&BLACK);
    root.draw(&Text::new(title.to_string(), (MARGIN as i32, 8), big))
        .map_err(e)?;
    let head = ("sans-serif", font as f64).into_font().color(&BLACK);
    let caption = ("sans-serif", font as f64).into_font();
    let mut y = title_h + MARGIN;
    for (label, tiles) in rows {
        root.draw(&Text::new(
            label.clone(),
            (MARGIN as i32, y as i32 + 2),
            head.clone(),
        ))
        .map_err(e)?;
        y += header_h;
        for (c, tile) in tiles.iter().enumerate() {
            let x = MARGIN + c * (tw + GAP);
            let image = BitMapElement::<(i32, i32)>::with_ref(
                (x as i32, y as i32),
                (tw as u32, th as u32),
                &tile.image.rgb,
            )
            .ok_or(GridError::PanelSize)?;
            root.draw(&image).map_err(e)?;
            let line_h = font as usize + 6;
            if !tile.lines.is_empty() {
                let mut longest = 0;
                for (text, _) in &tile.lines {
                    let style = caption.clone().color(&WHITE);
                    let (w, _) = root.estimate_text_size(text, &style).map_err(e)?;
                    longest = longest.max(w as usize);
                }
                let band_w = longest + 12;
                let band = [
                    (x as i32, y as i32),
                    (
                        (x + band_w.min(tw)) as i32,
                        (y + tile.lines.len() * line_h + 6) as i32,
                    ),
                ];
                root.draw(&Rectangle::new(band, BLACK.mix(0.55).filled()))
                    .map_err(e)?;
            }
            for (k, (text, tone)) in tile.lines.iter().enumerate() {
                let colour = match tone {
                    Tone::Plain => RGBColor(255, 255, 255),
                    Tone::Good => RGBColor(120, 235, 120),
                    Tone::Bad => RGBColor(255, 120, 110),
                };
                root.draw(&Text::new(
                    text.clone(),
                    ((x + 6) as i32, (y + 4 + k * line_h) as i32),
                    caption.clone().color(&colour),
                ))
                .map_err(e)?;
            }
        }
        y += th + layout.below + GAP;
    }
    Ok(())
}
