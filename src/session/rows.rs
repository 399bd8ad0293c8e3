//! The rows of a session's `learning_curve.csv` and `evaluation.csv`, made from the runner's reports.

use serde::{Deserialize, Serialize};

use crate::grasp::task::GraspOutcome;
use crate::optim::UpdateReport;

/// One row of `learning_curve.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveRow {
    /// Updates applied (0 = before learning).
    pub update: usize,
    /// Cumulative exploration roll-outs.
    pub rollouts: usize,
    /// Noise-free evaluation success rate (the paper's learning curve).
    pub success_rate: f64,
    /// Success rate of this update's exploration roll-outs (empty for update 0).
    pub exploration_success_rate: Option<f64>,
    /// Noise-free evaluation: the object stayed in the hand through the lift.
    pub lift_success_rate: f64,
    /// Pick-up rate (lifted and held) of this update's exploration roll-outs, when they lift (under
    /// `success = "pickup"`; under `planned` they stop at the 3 mm verdict and the column is not written).
    /// Every row holds the column when any does, empty for update 0 (no exploration); absent, it reads as
    /// not measured.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exploration_lift_success_rate: Option<Option<f64>>,
    /// Mean distance from the planned place in the palm over the evaluation, mm (finite roll-outs only).
    pub mean_error_mm: f64,
    /// Roll-outs of this update (exploration and evaluation) that faulted (IK, MuJoCo error, instability).
    pub faulted_rollouts: usize,
    /// Updates so far (this one included) that changed nothing because every exploration roll-out had the
    /// same cost (all failed or all succeeded: with the boolean cost there is then nothing to learn from,
    /// and the optimiser skips the update, `TiePolicy::Skip`). Absent in sessions written before this
    /// column existed (read as 0).
    #[serde(default)]
    pub skipped_updates: usize,
    /// Evaluation roll-outs of this update whose lift faulted (its path could not be planned, typically
    /// the arm's reach, or simulated): the evaluated policy cannot pick the object up from there, whatever
    /// the 3 mm verdict says. The column is written only when some update has a lift fault (every row then
    /// holds its count); absent, it reads as none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lift_faults: Option<usize>,
}

impl CurveRow {
    pub(super) fn from_report(r: &UpdateReport<GraspOutcome>, skipped_before: usize) -> CurveRow {
        let rate = |xs: &[&GraspOutcome], f: fn(&GraspOutcome) -> bool| {
            xs.iter().filter(|o| f(o)).count() as f64 / xs.len().max(1) as f64
        };
        let eval: Vec<&GraspOutcome> = r.evaluation.iter().map(|x| &x.outcome).collect();
        let expl: Vec<&GraspOutcome> = r.exploration.iter().map(|x| &x.outcome).collect();
        let errs: Vec<f64> = eval
            .iter()
            .map(|o| o.relative_error_mm)
            .filter(|e| e.is_finite())
            .collect();
        CurveRow {
            update: r.update,
            rollouts: r.n_rollouts,
            success_rate: rate(&eval, |o| o.success),
            exploration_success_rate: (!expl.is_empty()).then(|| rate(&expl, |o| o.success)),
            exploration_lift_success_rate: expl
                .iter()
                .any(|o| o.lift_simulated || o.lift_faulted())
                .then(|| Some(rate(&expl, |o| o.lift))),
            lift_success_rate: rate(&eval, |o| o.lift),
            mean_error_mm: if errs.is_empty() {
                f64::NAN
            } else {
                errs.iter().sum::<f64>() / errs.len() as f64
            },
            faulted_rollouts: eval
                .iter()
                .chain(&expl)
                .filter(|o| o.fault.is_some())
                .count(),
            skipped_updates: skipped_before
                + usize::from(r.update_info.as_ref().is_some_and(|i| i.weights.is_none())),
            lift_faults: Some(eval.iter().filter(|o| o.lift_faulted()).count()).filter(|&n| n > 0),
        }
    }

    /// The pick-up rate of this update's exploration roll-outs, if they lifted.
    pub fn exploration_lift_rate(&self) -> Option<f64> {
        self.exploration_lift_success_rate.flatten()
    }

    /// The evaluation roll-outs whose lift faulted (0 when the column is absent).
    pub fn lift_fault_count(&self) -> usize {
        self.lift_faults.unwrap_or(0)
    }
}

/// `rows` as `learning_curve.csv` holds them: with a `lift_faults` count in every row when any row has
/// one, else without the column (the files of sessions without lift faults keep the columns they had); the
/// same for `exploration_lift_success_rate` (empty where an update has none, as update 0).
pub(super) fn curve_for_csv(rows: &[CurveRow]) -> Vec<CurveRow> {
    let any = rows.iter().any(|r| r.lift_faults.is_some());
    let any_lift = rows.iter().any(|r| r.exploration_lift_rate().is_some());
    rows.iter()
        .map(|r| CurveRow {
            lift_faults: any.then(|| r.lift_fault_count()),
            exploration_lift_success_rate: any_lift.then(|| r.exploration_lift_rate()),
            ..r.clone()
        })
        .collect()
}

/// One row of `evaluation.csv`: one noise-free evaluation roll-out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvaluationRow {
    /// Updates applied to the evaluated mean (0 = before learning).
    pub update: usize,
    /// Index of the evaluation position (the same E positions in every update).
    pub position: usize,
    /// Object position on the table (world x), m.
    pub object_x: f64,
    /// Object position on the table (world y), m.
    pub object_y: f64,
    /// The paper's 3 mm criterion.
    pub success: bool,
    /// Distance from the planned place in the palm after closing, mm (NaN if the roll-out faulted).
    pub relative_error_mm: f64,
    /// The object stayed in the hand through the lift.
    pub lift: bool,
    /// Why the roll-out faulted (empty if it did not).
    pub fault: String,
}

impl EvaluationRow {
    pub(super) fn from_report(
        r: &UpdateReport<GraspOutcome>,
        nominal: [f64; 2],
    ) -> Vec<EvaluationRow> {
        r.evaluation
            .iter()
            .map(|e| EvaluationRow {
                update: r.update,
                position: e.index,
                object_x: nominal[0] + e.outcome.object_dx,
                object_y: nominal[1] + e.outcome.object_dy,
                success: e.outcome.success,
                relative_error_mm: e.outcome.relative_error_mm,
                lift: e.outcome.lift,
                fault: crate::grasp::Fault::text_of(&e.outcome.fault),
            })
            .collect()
    }
}

/// A session's rows so far, as its files and its checkpoint hold them: the learning curve and every
/// evaluation roll-out.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SessionRows {
    /// The object's nominal position (x, y), from which `evaluation.csv` measures the offsets.
    nominal: [f64; 2],
    /// One row per update.
    pub(super) curve: Vec<CurveRow>,
    /// E rows per update.
    pub(super) evaluations: Vec<EvaluationRow>,
}

impl SessionRows {
    /// The rows of a new session (empty), or of a resumed checkpoint.
    pub(super) fn new(
        nominal: [f64; 2],
        curve: Vec<CurveRow>,
        evaluations: Vec<EvaluationRow>,
    ) -> Self {
        SessionRows {
            nominal,
            curve,
            evaluations,
        }
    }

    /// Adds the rows of the update `r` reports and gives its curve row. Rows of that update or later ones are
    /// replaced, not repeated: a session resumed from an earlier checkpoint reports them again.
    pub(super) fn push(&mut self, r: &UpdateReport<GraspOutcome>) -> CurveRow {
        let skipped_before = self
            .curve
            .iter()
            .filter(|x| x.update < r.update)
            .map(|x| x.skipped_updates)
            .max()
            .unwrap_or(0);
        let row = CurveRow::from_report(r, skipped_before);
        self.curve.retain(|x| x.update < row.update);
        self.curve.push(row.clone());
        self.evaluations.retain(|x| x.update < row.update);
        self.evaluations
            .extend(EvaluationRow::from_report(r, self.nominal));
        row
    }
}
