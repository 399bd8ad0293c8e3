//! The observer that keeps a session's folder current: after every update it appends the curve and
//! evaluation rows, writes the update's exploration roll-outs ([`super::rollouts`]), `learning_curve.csv` and
//! `evaluation.csv`, then reports progress. The checkpoint is the runner's concern
//! ([`super::checkpoint::SessionCheckpoint`]). Failures are the recorder's own error type, which the runner
//! hands back unchanged.

use std::path::Path;

use super::checkpoint::CheckpointError;
use super::error::{FileError, SessionError};
use super::output::write_rows;
use super::rollouts;
use super::rows::{curve_for_csv, CurveRow, SessionRows};
use crate::grasp::task::GraspOutcome;
use crate::optim::{Observer, ObserverError, OptimError, Optimizer, UpdateReport};

/// A runner's error as a session's: the recorder's own (a file) or the checkpoint's as they were raised,
/// anything else as the optimisation's.
pub(super) fn error_of(e: OptimError) -> SessionError {
    match e {
        OptimError::Observer(inner) | OptimError::Checkpoint(inner) => {
            match inner.downcast::<FileError>() {
                Ok(file) => SessionError::File(*file),
                Err(inner) => match inner.downcast::<CheckpointError>() {
                    Ok(checkpoint) => SessionError::Checkpoint(*checkpoint),
                    Err(inner) => SessionError::Run(OptimError::Observer(inner)),
                },
            }
        }
        other => SessionError::Run(other),
    }
}

/// A checkpoint's load error as a session's (the checkpoint's own, or a file's).
pub(super) fn error_of_checkpoint(e: crate::optim::ObserverError) -> SessionError {
    error_of(OptimError::Checkpoint(e))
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

    fn record(&mut self, r: &UpdateReport<GraspOutcome>) -> Result<(), FileError> {
        let row = self.rows.push(r);
        rollouts::write(self.dir, r)?;
        write_rows(
            &self.dir.join("learning_curve.csv"),
            &curve_for_csv(&self.rows.curve),
        )?;
        write_rows(&self.dir.join("evaluation.csv"), &self.rows.evaluations)?;
        (self.progress)(&row);
        Ok(())
    }
}

impl<P: FnMut(&CurveRow)> Observer<GraspOutcome> for &mut SessionRecorder<'_, P> {
    fn observe(
        &mut self,
        report: &UpdateReport<GraspOutcome>,
        _optimizer: &Optimizer,
    ) -> Result<(), ObserverError> {
        self.record(report)
            .map_err(|e| Box::new(e) as ObserverError)
    }
}
