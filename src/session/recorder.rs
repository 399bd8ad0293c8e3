//! The observer that keeps a session's folder current: after every update it appends the curve and
//! evaluation rows, writes the update's exploration roll-outs ([`super::rollouts`]), `learning_curve.csv`,
//! `evaluation.csv` and the checkpoint, then reports progress. Its failures are its own error type, which
//! the runner hands back unchanged.

use std::path::Path;

use super::checkpoint::{save_checkpoint, Binding};
use super::rollouts;
use super::rows::{csv_bytes, CurveRow, EvaluationRow};
use crate::grasp::task::GraspOutcome;
use crate::optim::{Observer, ObserverError, OptimError, Optimizer, UpdateReport};
use crate::report::write_atomic;

/// Why a session's files could not be written (the message names the file).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub(super) struct RecordError(String);

/// A runner's error as a session's: the recorder's own (a [`RecordError`]: a file) as it was written,
/// anything else as the optimisation's.
pub(super) fn error_of(e: OptimError) -> super::SessionError {
    match e {
        OptimError::Observer(inner) => super::SessionError::File(inner.to_string()),
        other => super::SessionError::Run(other.to_string()),
    }
}

/// Writes a session's files after every update (see the module docs).
pub(super) struct SessionRecorder<'a, P: FnMut(&CurveRow)> {
    dir: &'a Path,
    binding: &'a Binding,
    /// The object's nominal position (x, y), from which `evaluation.csv` measures the offsets.
    nominal: [f64; 2],
    /// The learning curve so far.
    pub(super) rows: Vec<CurveRow>,
    /// Every evaluation roll-out so far.
    pub(super) evaluations: Vec<EvaluationRow>,
    progress: P,
}

impl<'a, P: FnMut(&CurveRow)> SessionRecorder<'a, P> {
    /// A recorder for the session in `dir`, continuing the rows of a resumed checkpoint (empty for a new
    /// session); `progress` is called with each new row once its files are written.
    pub(super) fn new(
        dir: &'a Path,
        binding: &'a Binding,
        nominal: [f64; 2],
        rows: Vec<CurveRow>,
        evaluations: Vec<EvaluationRow>,
        progress: P,
    ) -> Self {
        SessionRecorder {
            dir,
            binding,
            nominal,
            rows,
            evaluations,
            progress,
        }
    }

    fn record(&mut self, r: &UpdateReport<GraspOutcome>, o: &Optimizer) -> Result<(), String> {
        let skipped_before = self
            .rows
            .iter()
            .filter(|x| x.update < r.update)
            .map(|x| x.skipped_updates)
            .max()
            .unwrap_or(0);
        let row = CurveRow::from_report(r, skipped_before);
        // A resumed session re-reports its last update: its rows are replaced, not repeated.
        self.rows.retain(|x| x.update < row.update);
        self.rows.push(row.clone());
        self.evaluations.retain(|x| x.update < row.update);
        self.evaluations
            .extend(EvaluationRow::from_report(r, self.nominal));
        rollouts::write(self.dir, r)?;
        self.write_csv("learning_curve.csv", csv_bytes(&self.rows))?;
        self.write_csv("evaluation.csv", csv_bytes(&self.evaluations))?;
        save_checkpoint(self.dir, self.binding, o, &self.rows, &self.evaluations)?;
        (self.progress)(&row);
        Ok(())
    }

    fn write_csv(&self, name: &str, bytes: Result<Vec<u8>, String>) -> Result<(), String> {
        let path = self.dir.join(name);
        let bytes = bytes.map_err(|e| format!("writing {}: {e}", path.display()))?;
        write_atomic(&path, &bytes).map_err(|e| e.to_string())
    }
}

impl<P: FnMut(&CurveRow)> Observer<GraspOutcome> for &mut SessionRecorder<'_, P> {
    fn observe(
        &mut self,
        report: &UpdateReport<GraspOutcome>,
        optimizer: &Optimizer,
    ) -> Result<(), ObserverError> {
        self.record(report, optimizer)
            .map_err(|e| Box::new(RecordError(e)) as ObserverError)
    }
}
