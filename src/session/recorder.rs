//! The observer that keeps a session's folder current: after every update it appends the curve and
//! evaluation rows, writes the update's exploration roll-outs ([`super::rollouts`]), `learning_curve.csv` and
//! `evaluation.csv`, then reports progress. The checkpoint is the runner's concern
//! ([`super::checkpoint::SessionCheckpoint`]). Failures are the recorder's own error type, which the runner
//! hands back unchanged.

use std::path::Path;

use super::rollouts;
use super::rows::{csv_bytes, curve_for_csv, CurveRow, SessionRows};
use crate::grasp::task::GraspOutcome;
use crate::optim::{Observer, ObserverError, OptimError, Optimizer, UpdateReport};
use crate::report::write_atomic;

/// Why a session's files could not be written (the message names the file).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub(super) struct RecordError(pub(super) String);

/// A runner's error as a session's: the recorder's or the checkpoint's own (a file) as it was written,
/// anything else as the optimisation's.
pub(super) fn error_of(e: OptimError) -> super::error::SessionError {
    match e {
        OptimError::Observer(inner) | OptimError::Checkpoint(inner) => {
            super::error::SessionError::File(inner.to_string())
        }
        other => super::error::SessionError::Run(other.to_string()),
    }
}

/// Writes a session's files after every update (see the module docs).
pub(super) struct SessionRecorder<'a, P: FnMut(&CurveRow)> {
    dir: &'a Path,
    /// The rows so far.
    pub(super) rows: SessionRows,
    progress: P,
}

impl<'a, P: FnMut(&CurveRow)> SessionRecorder<'a, P> {
    /// A recorder for the session in `dir`, continuing `rows` (those of a resumed checkpoint, or none);
    /// `progress` is called with each new row once its files are written.
    pub(super) fn new(dir: &'a Path, rows: SessionRows, progress: P) -> Self {
        SessionRecorder {
            dir,
            rows,
            progress,
        }
    }

    fn record(&mut self, r: &UpdateReport<GraspOutcome>) -> Result<(), String> {
        let row = self.rows.push(r);
        rollouts::write(self.dir, r)?;
        self.write_csv(
            "learning_curve.csv",
            csv_bytes(&curve_for_csv(&self.rows.curve)),
        )?;
        self.write_csv("evaluation.csv", csv_bytes(&self.rows.evaluations))?;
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
        _optimizer: &Optimizer,
    ) -> Result<(), ObserverError> {
        self.record(report)
            .map_err(|e| Box::new(RecordError(e)) as ObserverError)
    }
}
