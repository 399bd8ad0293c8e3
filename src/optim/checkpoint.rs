//! # Checkpoints
//!
//! A run saved so that it can resume. The [`super::Runner`] hands every report to a [`Checkpointer`] (which
//! keeps what it must save beside the optimiser, such as the learning curve so far) and asks it to save
//! every [`CheckpointEvery`] updates and whenever the run stops; update 0 (the initial evaluation) is always
//! saved. A run killed between two saves loses at most `every − 1` updates, and a resume from the last save
//! computes them again to the bit: the optimiser's state holds its random stream, and every roll-out draws
//! from the stream of its own (update, kind, index) ([`super::rng`]).
//!
//! The saved state is the [`Optimizer`] itself (its serde form is the whole state: mean, covariance, stream,
//! counters, reuse set), plus whatever the checkpointer adds. Where it goes (a file, memory, a database) is
//! the checkpointer's concern.
//!
//! ## References
//! - argmin's checkpointing (`Checkpoint` trait with `save`/`load` and a `CheckpointingFrequency`), which
//!   this follows: the executor decides when, the checkpoint how and where.

use std::num::NonZeroUsize;

use super::observer::ObserverError;
use super::optimizer::Optimizer;
use super::runner::UpdateReport;

/// Saves a run's state and gives it back.
pub trait Checkpointer<O> {
    /// Sees the report of every update, saved or not (to keep what the checkpoint holds beside the
    /// optimiser). Called before [`Checkpointer::save`] for the same update.
    fn record(&mut self, report: &UpdateReport<O>) -> Result<(), ObserverError> {
        let _ = report;
        Ok(())
    }

    /// Saves the state after the last recorded update: `optimizer` as it is now.
    fn save(&mut self, optimizer: &Optimizer) -> Result<(), ObserverError>;

    /// The state saved last, to resume from; `None` when nothing has been saved.
    fn load(&mut self) -> Result<Option<Optimizer>, ObserverError>;
}

/// A checkpointer lent to a runner, so that its owner reads it afterwards.
impl<O, C: Checkpointer<O> + ?Sized> Checkpointer<O> for &mut C {
    fn record(&mut self, report: &UpdateReport<O>) -> Result<(), ObserverError> {
        (**self).record(report)
    }

    fn save(&mut self, optimizer: &Optimizer) -> Result<(), ObserverError> {
        (**self).save(optimizer)
    }

    fn load(&mut self) -> Result<Option<Optimizer>, ObserverError> {
        (**self).load()
    }
}

/// How often a run is saved: every `n`-th update (counted from update 0), and always when it stops.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CheckpointEvery(pub NonZeroUsize);

impl CheckpointEvery {
    /// After every update (what a session does by default).
    pub const UPDATE: CheckpointEvery = CheckpointEvery(NonZeroUsize::MIN);

    /// Whether the state after `update` is saved even if the run goes on.
    pub fn is_due(&self, update: usize) -> bool {
        update.is_multiple_of(self.0.get())
    }
}

impl Default for CheckpointEvery {
    fn default() -> Self {
        CheckpointEvery::UPDATE
    }
}

/// A checkpointer that keeps the last saved state as JSON in memory ([`Optimizer::to_json`]): for tests,
/// and for a caller that stores the text itself.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MemoryCheckpoint {
    /// The last state saved.
    pub json: Option<String>,
    /// The updates saved, in order.
    pub saved_updates: Vec<usize>,
}

impl<O> Checkpointer<O> for MemoryCheckpoint {
    fn save(&mut self, optimizer: &Optimizer) -> Result<(), ObserverError> {
        self.json = Some(optimizer.to_json()?);
        self.saved_updates.push(optimizer.update_index());
        Ok(())
    }

    fn load(&mut self) -> Result<Option<Optimizer>, ObserverError> {
        Ok(match &self.json {
            Some(text) => Some(Optimizer::from_json(text)?),
            None => None,
        })
    }
}
