//! Learning curves as the experiments draw them: success rate over PI² updates, one line per group (mean
//! over seeds with its 95 % band) and, where asked, their average.

use super::common::ExperimentError;
use std::path::Path;

use super::common::Result;
use super::sessions::ci;
use crate::charts::{line_chart, Line, LinePanel};

/// Learning-curve lines from `(group, seed, update, success)` rows: one line per group (mean over seeds,
/// 95 % band when there are several) and their average (per seed averaged over groups, then over seeds).
pub(crate) fn curve_lines(rows: &[(String, u64, usize, f64)], average: bool) -> Vec<Line> {
    let mut groups: Vec<String> = Vec::new();
    for r in rows {
        if !groups.contains(&r.0) {
            groups.push(r.0.clone());
        }
    }
    let mut seeds: Vec<u64> = rows.iter().map(|r| r.1).collect();
    seeds.sort_unstable();
    seeds.dedup();
    let max = rows.iter().map(|r| r.2).max().unwrap_or(0);
    let line_of = |values_at: &dyn Fn(usize) -> Vec<f64>| {
        let mut points = Vec::new();
        let mut band = Vec::new();
        for u in 0..=max {
            let v = values_at(u);
            if v.is_empty() {
                continue;
            }
            let (m, lo, hi) = ci(&v);
            points.push((u as f64, m));
            if v.len() > 1 {
                band.push((u as f64, lo.max(0.0), hi.min(1.0)));
            }
        }
        (points, band)
    };
    let mut lines = Vec::new();
    for (i, g) in groups.iter().enumerate() {
        let (points, band) = line_of(&|u| {
            rows.iter()
                .filter(|r| &r.0 == g && r.2 == u)
                .map(|r| r.3)
                .collect()
        });
        lines.push(Line {
            label: g.clone(),
            points,
            band,
            color: Some(i),
            width: 2,
            dashed: false,
        });
    }
    if average && groups.len() > 1 {
        let (points, band) = line_of(&|u| {
            seeds
                .iter()
                .filter_map(|s| {
                    let v: Vec<f64> = rows
                        .iter()
                        .filter(|r| r.1 == *s && r.2 == u)
                        .map(|r| r.3)
                        .collect();
                    (v.len() == groups.len()).then(|| v.iter().sum::<f64>() / v.len() as f64)
                })
                .collect()
        });
        lines.push(Line {
            label: "average".into(),
            points,
            band,
            color: None,
            width: 4,
            dashed: true,
        });
    }
    lines
}

/// A panel of success-rate curves: `x_label` across, the rate in [0, 1] up.
pub(crate) fn success_panel(
    title: String,
    x_label: &str,
    y_label: &str,
    lines: Vec<Line>,
) -> LinePanel {
    LinePanel {
        title,
        x_label: x_label.into(),
        y_label: y_label.into(),
        x_range: None,
        y_range: Some((0.0, 1.02)),
        lines,
    }
}

/// Draws success-rate learning curves over PI² updates (Fig. 3, Fig. 7, Table I's sessions).
pub(crate) fn learning_curve_chart(
    path: &Path,
    title: String,
    y_label: &str,
    lines: Vec<Line>,
) -> Result<()> {
    line_chart(path, &success_panel(title, "PI2 update", y_label, lines))
        .map_err(ExperimentError::Chart)
}
