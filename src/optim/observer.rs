//! # Observers
//!
//! An [`Observer`] is called by the [`super::Runner`] after every evaluation with the [`UpdateReport`] and the
//! optimiser state. It writes learning curves, drives progress bars, logs, or saves the state as a checkpoint
//! (`optimizer.to_json()`); update rules never print. Any `FnMut(&UpdateReport<O>, &Optimizer) -> Result<…>`
//! closure is an observer. [`CsvObserver`] writes a learning curve and [`LogObserver`] logs through `tracing`.

use std::io::Write;

use super::optimizer::Optimizer;
use super::runner::UpdateReport;

/// What an observer may fail with; the runner stops with [`super::OptimError::Observer`].
pub type ObserverError = Box<dyn std::error::Error + Send + Sync>;

/// Watches a run.
pub trait Observer<O> {
    /// Called after the evaluation of every update (and of update 0).
    fn observe(
        &mut self,
        report: &UpdateReport<O>,
        optimizer: &Optimizer,
    ) -> Result<(), ObserverError>;
}

impl<O, F> Observer<O> for F
where
    F: FnMut(&UpdateReport<O>, &Optimizer) -> Result<(), ObserverError>,
{
    fn observe(
        &mut self,
        report: &UpdateReport<O>,
        optimizer: &Optimizer,
    ) -> Result<(), ObserverError> {
        self(report, optimizer)
    }
}

/// Writes one CSV row per update:
/// `update,n_rollouts,eval_cost_mean,eval_cost_min,eval_cost_max,exploration_cost_mean,sigma_mean`
/// (`sigma_mean` = mean of the standard deviations; the exploration mean is empty for update 0). The header is
/// written before the first row unless the observer was built with [`CsvObserver::without_header`] (to append
/// after a resume). Numbers are printed in Rust's shortest round-trip form, so rows are reproducible byte for
/// byte.
pub struct CsvObserver<W: Write> {
    out: W,
    header: bool,
}

impl<W: Write> CsvObserver<W> {
    /// Writes to `out`, header first.
    pub fn new(out: W) -> Self {
        Self { out, header: true }
    }

    /// Writes to `out` without a header (appending to an existing curve).
    pub fn without_header(out: W) -> Self {
        Self { out, header: false }
    }

    /// The CSV header line (without newline).
    pub const HEADER: &'static str =
        "update,n_rollouts,eval_cost_mean,eval_cost_min,eval_cost_max,exploration_cost_mean,sigma_mean";

    /// Gives the writer back.
    pub fn into_inner(self) -> W {
        self.out
    }
}

impl<O, W: Write> Observer<O> for CsvObserver<W> {
    fn observe(&mut self, r: &UpdateReport<O>, _: &Optimizer) -> Result<(), ObserverError> {
        if self.header {
            writeln!(self.out, "{}", Self::HEADER)?;
            self.header = false;
        }
        let costs: Vec<f64> = r.evaluation.iter().map(|e| e.cost.total()).collect();
        let min = costs.iter().copied().fold(f64::INFINITY, f64::min);
        let max = costs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let explore = if r.exploration.is_empty() {
            String::new()
        } else {
            r.mean_exploration_cost().to_string()
        };
        let d = &r.covariance_diagonal;
        let sigma = d.iter().map(|v| v.sqrt()).sum::<f64>() / d.len().max(1) as f64;
        writeln!(
            self.out,
            "{},{},{},{},{},{},{}",
            r.update,
            r.n_rollouts,
            r.mean_evaluation_cost(),
            min,
            max,
            explore,
            sigma
        )?;
        self.out.flush()?;
        Ok(())
    }
}

/// Logs each update's evaluation cost at `info` level through `tracing`.
#[derive(Clone, Copy, Debug, Default)]
pub struct LogObserver;

impl<O> Observer<O> for LogObserver {
    fn observe(&mut self, r: &UpdateReport<O>, _: &Optimizer) -> Result<(), ObserverError> {
        tracing::info!(
            update = r.update,
            rollouts = r.n_rollouts,
            eval_cost = r.mean_evaluation_cost(),
            "update evaluated"
        );
        Ok(())
    }
}
