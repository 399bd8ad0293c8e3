//! # Drawing planned grasps
//!
//! One PNG with a row per grasp: the object's outline seen from the side (world x–z) and from above
//! (world x–y), the palm, the finger links at the contact posture and the contacts with their normals.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011, Fig. 7.
//!   doi:10.1109/ICRA.2011.5979644

use crate::charts::{ChartError, DrawError};
use plotters::drawing::DrawingAreaErrorKind;
use std::path::Path;

use nalgebra::{Point2, Point3, Vector3};
use plotters::prelude::*;

use super::contacts::HandLink;
use super::search::PlannedGrasp;
use crate::scene::objects::ObjectShape;

/// Pixels per panel side.
const PANEL: u32 = 380;

/// The 2-D convex hull (counter-clockwise) of points, by Andrew's monotone chain.
pub(crate) fn convex_hull_2d(points: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let mut p: Vec<Point2<f64>> = points.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup_by(|a, b| (a.x - b.x).abs() < 1e-12 && (a.y - b.y).abs() < 1e-12);
    if p.len() < 3 {
        return p;
    }
    let cross = |o: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>| {
        (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
    };
    let mut hull: Vec<Point2<f64>> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Point2<f64>>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for q in iter {
            while hull.len() >= start + 2
                && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(*q);
        }
        hull.pop();
    }
    hull
}

/// A projection of the object frame onto a drawing plane: which axes (0 = x, 1 = y, 2 = z) go right and up.
#[derive(Clone, Copy)]
struct View {
    right: usize,
    up: usize,
    name: &'static str,
}

const SIDE: View = View {
    right: 0,
    up: 2,
    name: "side (x-z)",
};
const TOP: View = View {
    right: 0,
    up: 1,
    name: "top (x-y)",
};

impl View {
    fn project(&self, p: &[f64; 3]) -> (f64, f64) {
        (p[self.right] * 100.0, p[self.up] * 100.0)
    }
}

fn finger_color(link: HandLink) -> RGBColor {
    match link {
        HandLink::Palm => RGBColor(30, 140, 60),
        HandLink::Finger(1) => RGBColor(200, 60, 40),
        HandLink::Finger(2) => RGBColor(220, 140, 20),
        _ => RGBColor(120, 60, 170),
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    shape: &ObjectShape,
    grasp: &PlannedGrasp,
    view: View,
    half_span: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let d = &grasp.definition;
    let c = shape.centre;
    let (cx, cy) = view.project(&[c.x, c.y, c.z]);
    let caption = format!(
        "#{} {}: eps {:.3}, vol {:.3}, {} contacts",
        d.rank, view.name, d.epsilon, d.volume, d.contacts
    );
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 15))
        .margin(6)
        .x_label_area_size(24)
        .y_label_area_size(32)
        .build_cartesian_2d(
            (cx - half_span)..(cx + half_span),
            (cy - half_span)..(cy + half_span),
        )?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("cm")
        .label_style(("sans-serif", 11))
        .draw()?;
    // The object: each geom's outline (convex hull of its projected surface points).
    for g in &shape.geoms {
        let pts: Vec<Point2<f64>> = g
            .surface_points()
            .iter()
            .map(|p| {
                let (x, y) = view.project(&[p.x, p.y, p.z]);
                Point2::new(x, y)
            })
            .collect();
        let hull: Vec<(f64, f64)> = convex_hull_2d(&pts).iter().map(|p| (p.x, p.y)).collect();
        chart.draw_series(std::iter::once(Polygon::new(
            hull.clone(),
            RGBColor(150, 170, 200).mix(0.6).filled(),
        )))?;
        let mut closed = hull.clone();
        if let Some(f) = hull.first() {
            closed.push(*f);
        }
        chart.draw_series(std::iter::once(PathElement::new(
            closed,
            BLACK.stroke_width(1),
        )))?;
    }
    // The palm plate (0.076 x 0.046 m at the palm frame) and the approach axis.
    let palm = d.palm_in_object.to_isometry();
    let corners: Vec<Point2<f64>> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .flat_map(|&(sx, sy)| {
            [0.0, -0.012].map(|z| {
                let p = palm * Point3::new(sx * 0.038, sy * 0.023, z);
                let (x, y) = view.project(&[p.x, p.y, p.z]);
                Point2::new(x, y)
            })
        })
        .collect();
    let plate: Vec<(f64, f64)> = convex_hull_2d(&corners)
        .iter()
        .map(|p| (p.x, p.y))
        .collect();
    chart.draw_series(std::iter::once(Polygon::new(
        plate,
        finger_color(HandLink::Palm).mix(0.5).filled(),
    )))?;
    let a0 = palm * Point3::new(0.0, 0.0, -0.10);
    let a1 = palm * Point3::origin();
    chart.draw_series(std::iter::once(PathElement::new(
        vec![view.project(&a0.into()), view.project(&a1.into())],
        finger_color(HandLink::Palm).stroke_width(2),
    )))?;
    // Finger links at the contact posture.
    for (link, a, b) in &grasp.finger_segments {
        chart.draw_series(std::iter::once(PathElement::new(
            vec![view.project(a), view.project(b)],
            finger_color(*link).stroke_width(5),
        )))?;
    }
    // Contacts and their inward normals (1.5 cm).
    for contact in &grasp.contacts {
        let p = contact.position;
        let n = Vector3::from(contact.normal) * 0.015;
        let q = [p[0] + n.x, p[1] + n.y, p[2] + n.z];
        chart.draw_series(std::iter::once(PathElement::new(
            vec![view.project(&p), view.project(&q)],
            RED.stroke_width(2),
        )))?;
        chart.draw_series(std::iter::once(Circle::new(
            view.project(&p),
            3,
            RED.filled(),
        )))?;
    }
    Ok(())
}

/// Draws the grasps (one row each: side and top view, object frame, cm) into a PNG at `path`, written
/// atomically.
pub(crate) fn draw_grasps(
    path: &Path,
    title: &str,
    shape: &ObjectShape,
    grasps: &[PlannedGrasp],
) -> Result<(), ChartError> {
    crate::charts::plot::register_font();
    let span = shape.radius_about(&shape.centre) + 0.10;
    let tmp = crate::report::temp_path(path);
    let drawn = (|| -> Result<(), DrawError> {
        let rows = grasps.len().max(1) as u32;
        let root = BitMapBackend::new(&tmp, (2 * PANEL, rows * PANEL + 40)).into_drawing_area();
        root.fill(&WHITE)?;
        let (head, body) = root.split_vertically(40);
        head.draw_text(title, &("sans-serif", 22).into_text_style(&head), (12, 8))?;
        let cells = body.split_evenly((grasps.len().max(1), 2));
        for (i, g) in grasps.iter().enumerate() {
            draw_panel(&cells[2 * i], shape, g, SIDE, span * 100.0)?;
            draw_panel(&cells[2 * i + 1], shape, g, TOP, span * 100.0)?;
        }
        root.present()
    })();
    crate::report::finish_temporary(&tmp, path, drawn)
}
