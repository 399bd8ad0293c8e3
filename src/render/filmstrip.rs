//! Rendered frames composed into one labelled PNG: a filmstrip of keyframes per roll-out, or a grid of
//! panels (each grasp of a plan, initial vs learned policy).
//!
//! Frames come from [`Renderer`]; labels are drawn with plotters and the vendored DejaVu Sans
//! ([`crate::report::plot::register_font`]), so the same input gives the same bytes on the same machine.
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
    /// Composing or writing the PNG failed (the text names the file).
    #[error("{0}")]
    Draw(String),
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
        let short: String = f.chars().take(48).collect();
        lines.push((format!("fault: {short}"), Tone::Bad));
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
            "lift held".to_string()
        } else {
            "lift failed".to_string()
        },
        if o.lift { Tone::Good } else { Tone::Bad },
    ));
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
    /// The whole picture, px.
    pub width: usize,
    /// The whole picture, px.
    pub height: usize,
}

impl GridLayout {
    /// The layout of `rows` rows of at most `cols` tiles of `tw` × `th` px under a title; refused (naming
    /// `path`) beyond 20 000 px a side.
    pub fn new(
        path: &Path,
        (tw, th): (usize, usize),
        cols: usize,
        rows: usize,
    ) -> Result<GridLayout, RenderError> {
        let cols = cols.max(1);
        let font = (th / 22).clamp(12, 40) as u32;
        let title_h = 2 * font as usize + 8;
        let header_h = font as usize + 10;
        let width = 2 * MARGIN + cols * tw + (cols - 1) * GAP;
        let height = title_h + MARGIN + rows * (header_h + th + GAP);
        if width > 20_000 || height > 20_000 {
            return Err(RenderError::Draw(format!(
                "{}: {width} × {height} px is too large a picture; use fewer or smaller frames",
                path.display()
            )));
        }
        Ok(GridLayout {
            tile: (tw, th),
            cols,
            rows,
            font,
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
    GridLayout::new(path, (tw, th), cols, rows.len())
}

/// Lays out rows of captioned tiles (header, tiles) under a title and writes the PNG at `path` (e.g. each
/// grasp of a plan, or filmstrip rows). Every tile of a picture must have one size.
pub fn compose(path: &Path, title: &str, rows: &[(String, Vec<Tile>)]) -> Result<(), RenderError> {
    let layout = layout_of(path, rows)?;
    crate::report::plot::register_font();
    let tmp = crate::report::temp_path(path);
    let drawn = (|| {
        let root = BitMapBackend::new(&tmp, (layout.width as u32, layout.height as u32))
            .into_drawing_area();
        draw_grid(&root, &layout, title, rows)?;
        root.present().map_err(|e| e.to_string())
    })();
    crate::report::finish_temporary(&tmp, path, drawn).map_err(RenderError::Draw)
}

/// The grid of `rows` drawn into an RGB buffer of `layout`'s size (one frame of an animation).
pub fn compose_rgb(
    layout: &GridLayout,
    title: &str,
    rows: &[(String, Vec<Tile>)],
) -> Result<Vec<u8>, RenderError> {
    let path = Path::new("the animation frame");
    if layout_of(path, rows)? != *layout {
        return Err(RenderError::Draw(
            "an animation frame differs in layout from the first".into(),
        ));
    }
    crate::report::plot::register_font();
    let mut buf = vec![0u8; layout.width * layout.height * 3];
    {
        let root =
            BitMapBackend::with_buffer(&mut buf, (layout.width as u32, layout.height as u32))
                .into_drawing_area();
        draw_grid(&root, layout, title, rows).map_err(RenderError::Draw)?;
        root.present()
            .map_err(|e| RenderError::Draw(e.to_string()))?;
    }
    Ok(buf)
}

/// Draws the title, each row's header and its captioned tiles.
fn draw_grid(
    root: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    layout: &GridLayout,
    title: &str,
    rows: &[(String, Vec<Tile>)],
) -> Result<(), String> {
    let (tw, th) = layout.tile;
    let font = layout.font;
    let title_h = 2 * font as usize + 8;
    let header_h = font as usize + 10;
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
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
            .ok_or("a panel's pixels do not match its size")?;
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
        y += th + GAP;
    }
    Ok(())
}
