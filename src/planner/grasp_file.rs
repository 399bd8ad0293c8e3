//! # Grasp files
//!
//! The JSON files of ranked grasp definitions that `pi2grasp plan` writes and `learn --grasp` reads: a
//! JSON array of [`GraspDefinition`]s (or a single one), and the choice of one rank.

use std::path::Path;

use super::PlanError;
use crate::grasp::GraspDefinition;

/// Writes ranked grasp definitions as a JSON array (atomically).
pub fn save_grasps(path: &Path, grasps: &[GraspDefinition]) -> Result<(), PlanError> {
    let text = serde_json::to_string_pretty(grasps).map_err(|e| PlanError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    crate::report::write_atomic(path, text.as_bytes()).map_err(|e| PlanError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// Reads grasp definitions: a JSON array as written by [`save_grasps`], or a single definition.
pub fn load_grasps(path: &Path) -> Result<Vec<GraspDefinition>, PlanError> {
    let text = std::fs::read_to_string(path).map_err(|e| PlanError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let bad = |e: serde_json::Error| PlanError::BadGraspFile {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let grasps: Vec<GraspDefinition> = match serde_json::from_str::<Vec<GraspDefinition>>(&text) {
        Ok(v) => v,
        Err(e) => match serde_json::from_str::<GraspDefinition>(&text) {
            Ok(g) => vec![g],
            Err(_) => return Err(bad(e)),
        },
    };
    if let Some(g) = grasps.iter().find(|g| !g.palm_in_object.is_valid()) {
        return Err(PlanError::BadGraspFile {
            path: path.display().to_string(),
            message: format!("grasp of rank {} has a non-finite pose", g.rank),
        });
    }
    Ok(grasps)
}

/// The grasp of rank `rank` (1 = best) from a ranked list.
pub fn select_rank(grasps: &[GraspDefinition], rank: usize) -> Result<&GraspDefinition, PlanError> {
    grasps
        .iter()
        .find(|g| g.rank == rank)
        .or_else(|| (rank >= 1).then(|| grasps.get(rank - 1)).flatten())
        .filter(|_| rank >= 1)
        .ok_or(PlanError::NoSuchRank {
            rank,
            available: grasps.len(),
        })
}
