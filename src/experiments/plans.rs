//! # Grasps planned once per object and experiment
//!
//! An experiment whose sessions learn from the planner's grasps plans each object once, into
//! `<experiment>/plans/<object>/` (the files of `pi2grasp plan`: [`crate::planner::output`]), and hands
//! every session of that object the planned `grasps.json` with a rank, rather than letting each session plan
//! again. The folder holds `plan.toml` last: the object's digest and a fingerprint of the planner's settings.
//! A plan whose record matches is reused; any other is planned again.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011,
//!   Sec. IV (the grasp planned once, learning starts from it). doi:10.1109/ICRA.2011.5979644

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::common::{io, ExperimentError, Result};
use crate::planner::output::{is_plan_file, write_plan_files};
use crate::planner::search::{plan_grasps_report, PlannerConfig};
use crate::scene::objects::{load_object_scene, object_name, ObjectScene};

/// The folder of an experiment that holds its plans.
pub(crate) const PLANS_DIR: &str = "plans";

/// The record a plan folder holds last.
pub(crate) const PLAN_RECORD: &str = "plan.toml";

/// `plan.toml`: what the plan was made from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PlanRecord {
    /// The object as the experiment names it.
    pub object: String,
    /// The object's digest (its MJCF text and meshes).
    pub object_digest: String,
    /// SHA-256 of the planner's settings as Rust prints them (`{:?}` of [`PlannerConfig`]).
    pub planner: String,
    /// The number of grasps planned.
    pub grasps: usize,
}

/// The plan folder of `object` in experiment folder `dir`.
pub(crate) fn plan_dir(dir: &Path, object: &str) -> PathBuf {
    dir.join(PLANS_DIR).join(object_name(Path::new(object)))
}

/// The grasp file the sessions of `object` in experiment folder `dir` learn from.
pub fn grasp_file(dir: &Path, object: &str) -> PathBuf {
    plan_dir(dir, object).join("grasps.json")
}

/// The fingerprint of a planner configuration: SHA-256 of its `{:?}`, where the capture check's settings
/// (the last field) count only when the grasps are ranked by capture, so that plans recorded before the
/// setting existed still match.
fn fingerprint(config: &PlannerConfig) -> String {
    let mut text = format!("{config:?}");
    if config.rank_by != crate::planner::RankBy::Capture {
        if let Some(at) = text.rfind(", capture: CaptureConfig {") {
            text.truncate(at);
            text.push_str(" }");
        }
    }
    let hash = crate::scene::embedded::sha256(text.as_bytes());
    hash.iter().map(|b| format!("{b:02x}")).collect()
}

fn record_of(object: &str, scene: &ObjectScene, config: &PlannerConfig, n: usize) -> PlanRecord {
    PlanRecord {
        object: object.to_owned(),
        object_digest: scene.digest.clone(),
        planner: fingerprint(config),
        grasps: n,
    }
}

/// Plans `object` with the planner's settings `config` into its folder under `dir`, unless a plan made from
/// the same object and settings is there; returns the grasp file. Returns whether it planned.
pub(crate) fn ensure_plan(
    dir: &Path,
    object: &str,
    config: &PlannerConfig,
) -> Result<(PathBuf, bool)> {
    let folder = plan_dir(dir, object);
    let scene = load_object_scene(object).map_err(|e| ExperimentError::Object {
        object: object.to_string(),
        source: Box::new(e),
    })?;
    let record_path = folder.join(PLAN_RECORD);
    let grasps = folder.join("grasps.json");
    if let Ok(text) = std::fs::read_to_string(&record_path) {
        if let Ok(old) = toml::from_str::<PlanRecord>(&text) {
            if old == record_of(object, &scene, config, old.grasps) && grasps.is_file() {
                return Ok((grasps, false));
            }
        }
    }
    // A plan from other inputs is planned again; its record goes first, so a cut-off run leaves no record.
    if record_path.exists() {
        std::fs::remove_file(&record_path).map_err(|e| io(&record_path, e))?;
    }
    let report = plan_grasps_report(&scene, config).map_err(|e| ExperimentError::Plan {
        object: object.to_string(),
        source: Box::new(e),
    })?;
    if folder.exists() {
        for e in std::fs::read_dir(&folder).map_err(|e| io(&folder, e))? {
            let e = e.map_err(|e| io(&folder, e))?;
            if plan_file(&e.file_name().to_string_lossy()) {
                std::fs::remove_file(e.path()).map_err(|err| io(&e.path(), err))?;
            }
        }
    }
    write_plan_files(&folder, &scene, config, &report).map_err(|e| ExperimentError::WritePlan {
        object: object.to_string(),
        source: Box::new(e),
    })?;
    let record = record_of(object, &scene, config, report.grasps.len());
    let text = toml::to_string(&record).map_err(|e| io(&record_path, e))?;
    super::common::write_file(&record_path, text.as_bytes())?;
    Ok((grasps, true))
}

/// Whether `name` is a file a plan folder holds: a plan's file, or the record.
pub(crate) fn plan_file(name: &str) -> bool {
    is_plan_file(name) || name == PLAN_RECORD
}

#[cfg(test)]
mod tests {
    use super::plan_file;

    #[test]
    fn plan_files_are_named() {
        for ok in [
            "grasps.csv",
            "grasp_1.json",
            "grasp_12.json",
            "plan.toml",
            "rejections.csv",
        ] {
            assert!(plan_file(ok), "{ok}");
        }
        for bad in [
            "grasp_.json",
            "grasp_x.json",
            "notes.txt",
            "grasp_1.json.bak",
        ] {
            assert!(!plan_file(bad), "{bad}");
        }
    }
}
