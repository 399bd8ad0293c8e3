//! # Charts for the paper's figures
//!
//! Figure types beyond [`line_plot`](plot::line_plot), drawn from plain data (the experiments turn
//! their CSV rows into these): lines with confidence bands (learning curves, Fig. 3 and 7), stacked line
//! panels (Fig. 5), x–y paths with covariance ellipses beside scatter plots with a fitted line (Fig. 4), grids
//! of labelled cells (Fig. 6) and a table (Table I). Every PNG is written to a hidden temporary file first and
//! renamed, so a figure is either complete or absent.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

pub mod plot;

use plot::register_font;

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// A line, optionally with a band around it.
#[derive(Debug, Clone, Default)]
pub struct Line {
    /// Legend label (empty: no legend entry).
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Band (x, low, high); empty for none.
    pub band: Vec<(f64, f64, f64)>,
    /// Colour: `None` = black, else an index into a fixed palette.
    pub color: Option<usize>,
    /// Stroke width in pixels.
    pub width: u32,
    /// Drawn as a dashed line.
    pub dashed: bool,
}

/// One chart of lines.
#[derive(Debug, Clone, Default)]
pub(crate) struct LinePanel {
    /// Caption.
    pub title: String,
    /// x axis label.
    pub x_label: String,
    /// y axis label.
    pub y_label: String,
    /// x range; `None` = from the data.
    pub x_range: Option<(f64, f64)>,
    /// y range; `None` = from the data.
    pub y_range: Option<(f64, f64)>,
    /// The lines.
    pub lines: Vec<Line>,
}

/// A scatter of points with a least-squares line and a note (for instance "R = 0.99, p = 0.01").
#[derive(Debug, Clone, Default)]
pub(crate) struct ScatterPanel {
    /// Caption.
    pub title: String,
    /// x axis label.
    pub x_label: String,
    /// y axis label.
    pub y_label: String,
    /// Points (x, y, colour index).
    pub points: Vec<(f64, f64, usize)>,
    /// Text in the upper left corner.
    pub note: String,
}

/// A 1-σ ellipse of a 2-D Gaussian.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Ellipse {
    /// Centre (x, y).
    pub center: (f64, f64),
    /// Semi-axes (major, minor).
    pub axes: (f64, f64),
    /// Orientation of the major axis, rad.
    pub angle: f64,
    /// Colour index.
    pub color: usize,
}

/// An x–y plot of paths (lines, with a big dot at their end) and ellipses, equal axis scales.
#[derive(Debug, Clone, Default)]
pub(crate) struct PathPanel {
    /// Caption.
    pub title: String,
    /// Paths.
    pub lines: Vec<Line>,
    /// Ellipses.
    pub ellipses: Vec<Ellipse>,
    /// A circle (centre, radius) for the object.
    pub object: Option<((f64, f64), f64)>,
}

/// One cell of a grid panel.
#[derive(Debug, Clone)]
pub(crate) struct GridCell {
    /// Centre x.
    pub x: f64,
    /// Centre y.
    pub y: f64,
    /// Text in the cell.
    pub label: String,
    /// Fraction of the cell's pie filled (failures / trials).
    pub fill: f64,
    /// Shaded background (a good cell).
    pub shaded: bool,
    /// Outlined in red (for instance: IK faults).
    pub marked: bool,
}

/// A grid of cells.
#[derive(Debug, Clone, Default)]
pub(crate) struct GridPanel {
    /// Caption.
    pub title: String,
    /// x axis label.
    pub x_label: String,
    /// y axis label.
    pub y_label: String,
    /// Cell size (width, height) in data units.
    pub cell: (f64, f64),
    /// The cells.
    pub cells: Vec<GridCell>,
}

fn color(c: Option<usize>) -> RGBAColor {
    const P: [(u8, u8, u8); 8] = [
        (228, 26, 28),
        (55, 126, 184),
        (77, 175, 74),
        (152, 78, 163),
        (255, 127, 0),
        (166, 86, 40),
        (247, 129, 191),
        (0, 160, 160),
    ];
    match c {
        None => BLACK.to_rgba(),
        Some(i) => {
            let (r, g, b) = P[i % P.len()];
            RGBColor(r, g, b).to_rgba()
        }
    }
}

/// What plotters reports when a part of a chart cannot be laid out or drawn on the bitmap.
pub(crate) type DrawError =
    DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>;

/// Why a chart was not written: its drawing failed (plotters' error), or the PNG could not be put in place.
/// The message names the file.
pub(crate) type ChartError = crate::report::DrawnFileError<DrawError>;

/// A panel's chart type: plain f64 axes on a bitmap area.
type Chart<'a, 'b> = ChartContext<
    'a,
    BitMapBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Font sizes and label-area width of a panel's frame.
#[derive(Clone, Copy)]
struct Frame {
    caption: u32,
    labels: u32,
    y_area: u32,
    grid: bool,
}

/// Frames of the panel kinds: line charts, scatter plots, x–y maps, cell grids (no mesh lines).
const LINE_FRAME: Frame = Frame {
    caption: 22,
    labels: 15,
    y_area: 65,
    grid: true,
};
const SCATTER_FRAME: Frame = Frame {
    caption: 20,
    labels: 13,
    y_area: 65,
    grid: true,
};
const MAP_FRAME: Frame = Frame {
    y_area: 60,
    ..SCATTER_FRAME
};
const GRID_FRAME: Frame = Frame {
    grid: false,
    ..MAP_FRAME
};

/// A panel's frame: caption, labelled axes over `x` × `y`, and the mesh (or only its labels).
fn framed<'a, 'b>(
    area: &'a Area<'b>,
    title: &str,
    (x, y): (std::ops::Range<f64>, std::ops::Range<f64>),
    (x_label, y_label): (&str, &str),
    f: Frame,
) -> Result<Chart<'a, 'b>, DrawError> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", f.caption))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(f.y_area)
        .build_cartesian_2d(x, y)?;
    let mut mesh = chart.configure_mesh();
    if !f.grid {
        mesh.disable_mesh();
    }
    mesh.x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", f.labels))
        .draw()?;
    Ok(chart)
}

/// Draws into a `size` PNG at `path` with `draw`, atomically.
fn render(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&Area) -> Result<(), DrawError>,
) -> Result<(), ChartError> {
    register_font();
    let tmp = crate::report::temp_path(path);
    let drawn = (|| {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()
    })();
    crate::report::finish_temporary(&tmp, path, drawn)
}

fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let span = (hi - lo).abs().max(1e-9);
    (lo - 0.05 * span, hi + 0.05 * span)
}

fn data_range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = vals
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    padded(lo, hi)
}

fn dashes(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    // Every other pair of consecutive segments: a dash pattern that survives any axis scale.
    points
        .windows(2)
        .enumerate()
        .filter(|(i, _)| (i / 2) % 2 == 0)
        .map(|(_, w)| w.to_vec())
        .collect()
}

fn draw_line_panel(area: &Area, p: &LinePanel) -> Result<(), DrawError> {
    let xs = || p.lines.iter().flat_map(|l| l.points.iter().map(|q| q.0));
    let ys = || {
        p.lines.iter().flat_map(|l| {
            l.points
                .iter()
                .map(|q| q.1)
                .chain(l.band.iter().flat_map(|b| [b.1, b.2]))
        })
    };
    let (x0, x1) = p.x_range.unwrap_or_else(|| data_range(xs()));
    let (y0, y1) = p.y_range.unwrap_or_else(|| data_range(ys()));
    let mut chart = framed(
        area,
        &p.title,
        (x0..x1, y0..y1),
        (&p.x_label, &p.y_label),
        LINE_FRAME,
    )?;
    for l in &p.lines {
        if l.band.len() >= 2 {
            let c = color(l.color).mix(0.10);
            let mut poly: Vec<(f64, f64)> = l.band.iter().map(|b| (b.0, b.2)).collect();
            poly.extend(l.band.iter().rev().map(|b| (b.0, b.1)));
            chart.draw_series(std::iter::once(Polygon::new(poly, c.filled())))?;
        }
    }
    let mut legend = false;
    for l in &p.lines {
        let c = color(l.color);
        let style = c.stroke_width(l.width.max(1));
        let anno = if l.dashed {
            let segs = dashes(&l.points);
            chart.draw_series(segs.into_iter().map(|s| PathElement::new(s, style)))?
        } else {
            chart.draw_series(LineSeries::new(l.points.iter().copied(), style))?
        };
        if !l.label.is_empty() {
            legend = true;
            anno.label(l.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
    }
    if legend {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::LowerRight)
            .draw()?;
    }
    Ok(())
}

/// One chart of lines (with optional bands), `path` a PNG.
pub(crate) fn line_chart(path: &Path, panel: &LinePanel) -> Result<(), ChartError> {
    render(path, (900, 600), |root| draw_line_panel(root, panel))
}

/// Line panels stacked vertically.
pub(crate) fn stacked_line_charts(path: &Path, panels: &[LinePanel]) -> Result<(), ChartError> {
    let n = panels.len().max(1);
    render(path, (900, 420 * n as u32), |root| {
        for (area, p) in root.split_evenly((n, 1)).iter().zip(panels) {
            draw_line_panel(area, p)?;
        }
        Ok(())
    })
}

fn draw_path_panel(area: &Area, p: &PathPanel) -> Result<(), DrawError> {
    let mut xs: Vec<f64> = p
        .lines
        .iter()
        .flat_map(|l| l.points.iter().map(|q| q.0))
        .collect();
    let mut ys: Vec<f64> = p
        .lines
        .iter()
        .flat_map(|l| l.points.iter().map(|q| q.1))
        .collect();
    for e in &p.ellipses {
        xs.extend([e.center.0 - e.axes.0, e.center.0 + e.axes.0]);
        ys.extend([e.center.1 - e.axes.0, e.center.1 + e.axes.0]);
    }
    let (x0, x1) = data_range(xs.into_iter());
    let (y0, y1) = data_range(ys.into_iter());
    // Equal scales: widen the narrower range (the area is square).
    let half = 0.5 * (x1 - x0).max(y1 - y0);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let mut chart = framed(
        area,
        &p.title,
        (cx - half..cx + half, cy - half..cy + half),
        ("x (m)", "y (m)"),
        MAP_FRAME,
    )?;
    if let Some(((ox, oy), r)) = p.object {
        let circle: Vec<(f64, f64)> = (0..=60)
            .map(|i| {
                let a = i as f64 / 60.0 * std::f64::consts::TAU;
                (ox + r * a.cos(), oy + r * a.sin())
            })
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(
            circle,
            RGBColor(190, 190, 190).filled(),
        )))?;
    }
    for e in &p.ellipses {
        let (c, s) = (e.angle.cos(), e.angle.sin());
        let pts: Vec<(f64, f64)> = (0..=90)
            .map(|i| {
                let a = i as f64 / 90.0 * std::f64::consts::TAU;
                let (u, v) = (e.axes.0 * a.cos(), e.axes.1 * a.sin());
                (e.center.0 + c * u - s * v, e.center.1 + s * u + c * v)
            })
            .collect();
        chart.draw_series(std::iter::once(PathElement::new(
            pts,
            color(Some(e.color)).stroke_width(2),
        )))?;
    }
    for l in &p.lines {
        let c = color(l.color);
        chart.draw_series(LineSeries::new(
            l.points.iter().copied(),
            c.stroke_width(l.width.max(1)),
        ))?;
        if let Some(&end) = l.points.last() {
            chart.draw_series(std::iter::once(Circle::new(end, 5, c.filled())))?;
        }
    }
    Ok(())
}

fn draw_scatter_panel(area: &Area, p: &ScatterPanel, fit: bool) -> Result<(), DrawError> {
    let (x0, x1) = data_range(p.points.iter().map(|q| q.0));
    let (y0, y1) = data_range(p.points.iter().map(|q| q.1));
    let mut chart = framed(
        area,
        &p.title,
        (x0..x1, y0..y1),
        (&p.x_label, &p.y_label),
        SCATTER_FRAME,
    )?;
    let n = p.points.len() as f64;
    if fit && p.points.len() >= 2 {
        let mx = p.points.iter().map(|q| q.0).sum::<f64>() / n;
        let my = p.points.iter().map(|q| q.1).sum::<f64>() / n;
        let sxx: f64 = p.points.iter().map(|q| (q.0 - mx).powi(2)).sum();
        let sxy: f64 = p.points.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
        if sxx > 0.0 && sxy.is_finite() {
            let b = sxy / sxx;
            let line = [(x0, my + b * (x0 - mx)), (x1, my + b * (x1 - mx))];
            chart.draw_series(std::iter::once(PathElement::new(
                line.to_vec(),
                BLACK.mix(0.6),
            )))?;
        }
    }
    chart.draw_series(
        p.points
            .iter()
            .map(|&(x, y, c)| Circle::new((x, y), 6, color(Some(c)).filled())),
    )?;
    let (w, _) = area.dim_in_pixel();
    area.draw(&Text::new(
        p.note.clone(),
        ((w as i32) / 2 - 110, 62),
        ("sans-serif", 16),
    ))?;
    Ok(())
}

/// Scatter panels without fitted lines, `columns` per row (e.g. where over a distribution a policy succeeds).
pub(crate) fn scatter_grid(
    path: &Path,
    panels: &[ScatterPanel],
    columns: usize,
) -> Result<(), ChartError> {
    let columns = columns.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(columns).max(1);
    render(path, (520 * columns as u32, 520 * rows as u32), |root| {
        for (a, s) in root.split_evenly((rows, columns)).iter().zip(panels) {
            draw_scatter_panel(a, s, false)?;
        }
        Ok(())
    })
}

/// A path panel beside scatter panels, side by side (Fig. 4).
pub(crate) fn paths_and_scatters(
    path: &Path,
    paths: &PathPanel,
    scatters: &[ScatterPanel],
) -> Result<(), ChartError> {
    let n = 1 + scatters.len();
    render(path, (560 * n as u32, 560), |root| {
        let areas = root.split_evenly((1, n));
        draw_path_panel(&areas[0], paths)?;
        for (a, s) in areas[1..].iter().zip(scatters) {
            draw_scatter_panel(a, s, true)?;
        }
        Ok(())
    })
}

fn draw_grid_panel(area: &Area, p: &GridPanel) -> Result<(), DrawError> {
    let (w, h) = (p.cell.0 / 2.0, p.cell.1 / 2.0);
    let (x0, x1) = data_range(p.cells.iter().flat_map(|c| [c.x - w, c.x + w]));
    let (y0, y1) = data_range(p.cells.iter().flat_map(|c| [c.y - h, c.y + h]));
    let mut chart = framed(
        area,
        &p.title,
        (x0..x1, y0..y1),
        (&p.x_label, &p.y_label),
        GRID_FRAME,
    )?;
    for c in &p.cells {
        let bg = if c.shaded {
            RGBColor(200, 200, 200).filled()
        } else {
            WHITE.filled()
        };
        chart.draw_series(std::iter::once(Rectangle::new(
            [(c.x - w, c.y - h), (c.x + w, c.y + h)],
            bg,
        )))?;
        chart.draw_series(std::iter::once(Rectangle::new(
            [(c.x - w, c.y - h), (c.x + w, c.y + h)],
            if c.marked {
                RED.stroke_width(3)
            } else {
                BLACK.mix(0.4).stroke_width(1)
            },
        )))?;
        // A pie: the failed fraction in dark, from 12 o'clock clockwise.
        let r = 0.3 * w.min(h);
        let outline: Vec<(f64, f64)> = (0..=48)
            .map(|i| {
                let a = i as f64 / 48.0 * std::f64::consts::TAU;
                (c.x + r * a.cos(), c.y + r * a.sin())
            })
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(
            outline.clone(),
            WHITE.filled(),
        )))?;
        let f = c.fill.clamp(0.0, 1.0);
        if f > 0.0 {
            let mut wedge = vec![(c.x, c.y)];
            let steps = (48.0 * f).ceil().max(2.0) as usize;
            wedge.extend((0..=steps).map(|i| {
                let a = std::f64::consts::FRAC_PI_2
                    - f * std::f64::consts::TAU * i as f64 / steps as f64;
                (c.x + r * a.cos(), c.y + r * a.sin())
            }));
            chart.draw_series(std::iter::once(Polygon::new(
                wedge,
                RGBColor(60, 60, 60).filled(),
            )))?;
        }
        chart.draw_series(std::iter::once(PathElement::new(
            outline,
            BLACK.stroke_width(1),
        )))?;
        chart.draw_series(std::iter::once(Text::new(
            c.label.clone(),
            (c.x - 0.8 * w, c.y + 0.85 * h),
            ("sans-serif", 15),
        )))?;
    }
    Ok(())
}

/// Grid panels side by side (Fig. 6).
pub(crate) fn grid_charts(path: &Path, panels: &[GridPanel]) -> Result<(), ChartError> {
    let n = panels.len().max(1);
    render(path, (640 * n as u32, 560), |root| {
        for (a, p) in root.split_evenly((1, n)).iter().zip(panels) {
            draw_grid_panel(a, p)?;
        }
        Ok(())
    })
}

/// A table: column headers, row headers and cells (Table I); with `diagonal`, cells on the diagonal are
/// drawn bold-framed.
pub(crate) fn table_chart(
    path: &Path,
    title: &str,
    corner: &str,
    columns: &[String],
    rows: &[String],
    cells: &[Vec<String>],
    diagonal: bool,
) -> Result<(), ChartError> {
    let (cw, ch) = (220i32, 56i32);
    let width = cw * (columns.len() as i32 + 1) + 40;
    let height = ch * (rows.len() as i32 + 1) + 110;
    render(path, (width as u32, height as u32), |root| {
        let font = ("sans-serif", 20);
        root.draw(&Text::new(title.to_string(), (20, 20), ("sans-serif", 22)))?;
        let (ox, oy) = (20, 70);
        let cell = |r: i32, c: i32| (ox + c * cw, oy + r * ch);
        for r in 0..=rows.len() as i32 {
            for c in 0..=columns.len() as i32 {
                let (x, y) = cell(r, c);
                let diag = diagonal && r > 0 && c > 0 && r == c;
                let style = if diag {
                    BLACK.stroke_width(3)
                } else {
                    BLACK.stroke_width(1)
                };
                root.draw(&Rectangle::new([(x, y), (x + cw, y + ch)], style))?;
                let text = match (r, c) {
                    (0, 0) => corner.to_string(),
                    (0, c) => columns[c as usize - 1].clone(),
                    (r, 0) => rows[r as usize - 1].clone(),
                    (r, c) => cells
                        .get(r as usize - 1)
                        .and_then(|row| row.get(c as usize - 1))
                        .cloned()
                        .unwrap_or_default(),
                };
                root.draw(&Text::new(text, (x + 10, y + 18), font))?;
            }
        }
        Ok(())
    })
}
