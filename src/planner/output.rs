//! # The files of a plan
//!
//! What `pi2grasp plan` writes, and what the experiments write when they plan an object once for all of
//! their sessions: `grasps.json` (the ranked definitions), `grasp_<rank>.json` (one each, for
//! `learn --grasp`), `grasps.csv` (one row per grasp: qualities, pose, postures, the validation, the
//! robustness offsets that failed, the stability check's measurements), `rejections.csv` (one row per
//! candidate that was not accepted, with its reason: the rows and the grasps add up to the candidates),
//! `grasps.png` (side and top views) and `grasps_3d.png` (each grasp closed on the object, rendered).
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011,
//!   Sec. IV and V-E. doi:10.1109/ICRA.2011.5979644

use std::path::Path;

use super::figure::draw_grasps;
use super::search::{
    failed_offsets, save_grasps, PlanReport, PlannedGrasp, PlannerConfig, RankBy, Rejections,
};
use super::PlanError;
use crate::report::{write_atomic, DrawnFileError};
use crate::scene::objects::ObjectScene;

/// The files of one plan with fixed names (besides `grasp_<rank>.json`).
pub const PLAN_FILES: [&str; 5] = [
    "grasps.csv",
    "grasps.json",
    "grasps.png",
    "grasps_3d.png",
    "rejections.csv",
];

/// Whether `name` is a file a plan writes: one of [`PLAN_FILES`] or `grasp_<rank>.json`.
pub fn is_plan_file(name: &str) -> bool {
    PLAN_FILES.contains(&name)
        || name
            .strip_prefix("grasp_")
            .and_then(|r| r.strip_suffix(".json"))
            .is_some_and(|r| !r.is_empty() && r.bytes().all(|b| b.is_ascii_digit()))
}

fn io(path: &Path, e: impl std::fmt::Display) -> PlanError {
    PlanError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Writes every file of a plan into `dir` (created).
pub fn write_plan_files(
    dir: &std::path::Path,
    object: &ObjectScene,
    config: &PlannerConfig,
    report: &PlanReport,
) -> Result<(), PlanError> {
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let planned = &report.grasps;
    let defs: Vec<_> = planned.iter().map(|p| p.definition.clone()).collect();
    save_grasps(&dir.join("grasps.json"), &defs)?;
    for d in &defs {
        let path = dir.join(format!("grasp_{}.json", d.rank));
        let text = serde_json::to_string_pretty(d).map_err(|e| io(&path, e))?;
        write_atomic(&path, text.as_bytes()).map_err(|e| io(&path, e))?;
    }
    write_grasps_csv(&dir.join("grasps.csv"), planned)?;
    write_rejections_csv(&dir.join("rejections.csv"), &report.rejections)?;

    let title = format!(
        "{}: top {} grasps by {}",
        object.name,
        planned.len(),
        match config.rank_by {
            RankBy::Epsilon => "epsilon",
            RankBy::Volume => "volume",
            RankBy::Robustness => "robustness",
            RankBy::Capture => "capture",
        }
    );
    let png = dir.join("grasps.png");
    if planned.is_empty() {
        return Err(io(&png, "drawing: no grasps to draw"));
    }
    draw_grasps(&png, &title, &object.shape, planned).map_err(|e| match e {
        DrawnFileError::Draw { cause, .. } => io(&png, format!("drawing: {cause}")),
        DrawnFileError::Write { source, .. } => io(&png, source),
    })?;
    let png_3d = dir.join("grasps_3d.png");
    crate::render::draw_grasps_3d(
        &png_3d,
        &title,
        &object.scene,
        &defs,
        config.timing.duration / 2.0,
    )
    .map_err(|e| io(&png_3d, format!("drawing: {e}")))?;
    Ok(())
}

/// `grasps.csv`: one row per planned grasp; with the capture check ([`RankBy::Capture`]) also its
/// `capture_rate` and `capture_trials` (the columns are written only then).
fn write_grasps_csv(path: &std::path::Path, planned: &[PlannedGrasp]) -> Result<(), PlanError> {
    let captured = planned.iter().any(|p| p.capture.is_some());
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec![
        "rank",
        "epsilon",
        "volume",
        "robustness",
        "contacts",
        "links",
        "simulated_contacts",
        "px",
        "py",
        "pz",
        "qw",
        "qx",
        "qy",
        "qz",
        "spread",
        "pre_f1",
        "pre_f2",
        "pre_f3",
        "grasp_f1",
        "grasp_f2",
        "grasp_f3",
        "object_in_palm_x",
        "object_in_palm_y",
        "object_in_palm_z",
        "azimuth_deg",
        "elevation_deg",
        "roll_deg",
        "backoff",
        "validation_error_mm",
        "validation_lift",
        "robustness_failed",
        "close_turn_deg",
        "close_shift_mm",
        "lift_turn_deg",
        "lift_shift_mm",
        "max_offset_turn_deg",
    ];
    if captured {
        header.extend(["capture_rate", "capture_trials"]);
    }
    w.write_record(&header).map_err(|e| io(path, e))?;
    for p in planned {
        let d = &p.definition;
        let links: Vec<String> = p.touching_links().iter().map(|l| l.label()).collect();
        let opt = |v: Option<String>| v.unwrap_or_default();
        let mut row: Vec<String> = vec![
            d.rank.to_string(),
            format!("{:.6}", d.epsilon),
            format!("{:.6}", d.volume),
            opt(d.robustness.map(|r| format!("{r:.3}"))),
            d.contacts.to_string(),
            links.join("+"),
            p.simulated_contacts.to_string(),
        ];
        row.extend(d.palm_in_object.position.iter().map(|v| format!("{v:.6}")));
        row.extend(
            d.palm_in_object
                .quaternion
                .iter()
                .map(|v| format!("{v:.6}")),
        );
        row.push(format!("{:.6}", d.grasp[0]));
        row.extend(d.preshape[1..].iter().map(|v| format!("{v:.6}")));
        row.extend(d.grasp[1..].iter().map(|v| format!("{v:.6}")));
        row.extend(d.object_in_palm.iter().map(|v| format!("{v:.6}")));
        row.push(format!("{:.1}", p.approach.azimuth_deg));
        row.push(format!("{:.1}", p.approach.elevation_deg));
        row.push(format!("{:.1}", p.approach.roll_deg));
        row.push(format!("{:.4}", p.approach.backoff));
        row.push(opt(p.validation_error_mm.map(|e| format!("{e:.3}"))));
        row.push(opt(p.validation_lift.map(|l| l.to_string())));
        row.push(failed_offsets(&p.robustness_trials));
        let st = p.stability.as_ref();
        for v in [
            st.map(|s| s.close_turn_deg),
            st.map(|s| s.close_shift_mm),
            st.map(|s| s.lift_turn_deg),
            st.map(|s| s.lift_shift_mm),
        ] {
            row.push(opt(v.map(|v| format!("{v:.3}"))));
        }
        let max_turn = p
            .robustness_trials
            .iter()
            .map(|t| t.close_turn_deg)
            .fold(None, |m: Option<f64>, t| Some(m.map_or(t, |m| m.max(t))));
        row.push(opt(max_turn.map(|v| format!("{v:.3}"))));
        if captured {
            row.push(opt(p.capture.map(|c| format!("{:.3}", c.rate))));
            row.push(opt(p.capture.map(|c| c.trials.to_string())));
        }
        w.write_record(&row).map_err(|e| io(path, e))?;
    }
    let bytes = w.into_inner().map_err(|e| io(path, e))?;
    write_atomic(path, &bytes).map_err(|e| io(path, e))
}

/// `rejections.csv`: one row per candidate that was not accepted.
pub fn write_rejections_csv(
    path: &std::path::Path,
    rejections: &Rejections,
) -> Result<(), PlanError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "candidate",
        "target_x",
        "target_y",
        "target_z",
        "azimuth_deg",
        "elevation_deg",
        "roll_deg",
        "spread",
        "backoff",
        "reason",
        "detail",
    ])
    .map_err(|e| io(path, e))?;
    for r in &rejections.0 {
        let a = &r.approach;
        let mut row = vec![r.candidate.to_string()];
        row.extend(a.target.iter().map(|v| format!("{v:.4}")));
        row.push(format!("{:.1}", a.azimuth_deg));
        row.push(format!("{:.1}", a.elevation_deg));
        row.push(format!("{:.1}", a.roll_deg));
        row.push(format!("{:.4}", a.spread));
        row.push(format!("{:.4}", a.backoff));
        row.push(r.reason.to_string());
        row.push(r.detail.clone());
        w.write_record(&row).map_err(|e| io(path, e))?;
    }
    let bytes = w.into_inner().map_err(|e| io(path, e))?;
    write_atomic(path, &bytes).map_err(|e| io(path, e))
}
