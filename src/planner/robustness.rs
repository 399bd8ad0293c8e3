//! The robustness check of a planned grasp: its initial policy rolled out with the object moved by small
//! offsets along and across the approach, and the fraction of those roll-outs that succeed by the paper's
//! 3 mm criterion. A grasp below [`super::PlannerConfig::min_robustness`] is knife-edge and rejected
//! ([`super::vet`]): it could not start learning under centimetre-scale uncertainty (issue 13).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::stability::stability_at;
use super::PlanError;
use crate::grasp::policy::Timing;
use crate::grasp::{GraspDefinition, ObjectOffset};
use crate::scene::Scene;

/// One roll-out of the robustness check: the initial policy with the object off its nominal place.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobustnessTrial {
    /// Offset along the approach direction (projected on the table), m.
    pub along: f64,
    /// Offset across it (on the table, to the approach's left), m.
    pub across: f64,
    /// The paper's 3 mm criterion.
    pub success: bool,
    /// Distance from the planned place in the palm after closing, mm (NaN for a faulted roll-out).
    pub relative_error_mm: f64,
    /// How far the object turned in the palm while the hand closed and settled, degrees (the stability
    /// check's measure, [`super::stability`]; NaN for a faulted roll-out).
    #[serde(default = "nan")]
    pub close_turn_deg: f64,
}

fn nan() -> f64 {
    f64::NAN
}

/// The offsets of `trials` that failed, as `along+1.0cm;across-0.5cm` (empty: none).
pub fn failed_offsets(trials: &[RobustnessTrial]) -> String {
    trials
        .iter()
        .filter(|t| !t.success)
        .map(|t| {
            if t.across == 0.0 {
                format!("along{:+.1}cm", t.along * 100.0)
            } else {
                format!("across{:+.1}cm", t.across * 100.0)
            }
        })
        .collect::<Vec<_>>()
        .join(";")
}

/// The robustness check of a grasp: its initial policy (as [`super::PlannerConfig::validate`] runs it) rolled out
/// with the object moved by each of `offsets` (m) along, and then across, the approach direction projected
/// on the table (world x for an approach from above), in parallel; one trial per roll-out, offsets along
/// first.
pub fn robustness_trials(
    scene: &Scene,
    grasp: &GraspDefinition,
    timing: Timing,
    offsets: &[f64],
) -> Result<Vec<RobustnessTrial>, PlanError> {
    robustness_trials_observed(scene, grasp, timing, offsets, false)
}

/// [`robustness_trials`], each roll-out observed for the stability check (`symmetric` as
/// [`super::stability::symmetric_about_z`]): the trials also record how far the object turned in the closing hand.
pub fn robustness_trials_observed(
    scene: &Scene,
    grasp: &GraspDefinition,
    timing: Timing,
    offsets: &[f64],
    symmetric: bool,
) -> Result<Vec<RobustnessTrial>, PlanError> {
    if offsets.is_empty() {
        return Ok(Vec::new());
    }
    let approach = scene.object_nominal.rotation
        * (grasp.palm_in_object.to_isometry().rotation * Vector3::z());
    let flat = Vector3::new(approach.x, approach.y, 0.0);
    let along = if flat.norm() > 0.1 {
        flat.normalize()
    } else {
        Vector3::x()
    };
    let across = Vector3::z().cross(&along);
    let shifts: Vec<(f64, f64)> = offsets
        .iter()
        .map(|&d| (d, 0.0))
        .chain(offsets.iter().map(|&d| (0.0, d)))
        .collect();
    let world: Vec<ObjectOffset> = shifts
        .iter()
        .map(|&(u, v)| {
            let d = along * u + across * v;
            ObjectOffset {
                dx: d.x,
                dy: d.y,
                yaw: 0.0,
            }
        })
        .collect();
    let observed = stability_at(scene, grasp, timing, symmetric, &world)?;
    Ok(shifts
        .iter()
        .zip(observed)
        .map(|(&(along, across), st)| RobustnessTrial {
            along,
            across,
            success: st.outcome.success,
            relative_error_mm: st.outcome.relative_error_mm,
            close_turn_deg: st.close_turn_deg,
        })
        .collect())
}

/// The fraction of trials that succeed (`None` without trials).
pub fn robustness_fraction(trials: &[RobustnessTrial]) -> Option<f64> {
    (!trials.is_empty())
        .then(|| trials.iter().filter(|t| t.success).count() as f64 / trials.len() as f64)
}
