//! # The learning loop
//!
//! A [`Runner`] owns the loop around an [`Optimizer`]: evaluate the mean (update 0 = before learning), then
//! per update sample `K` (+ reused) parameter vectors, roll them out, update, and evaluate the new mean on the
//! task's `E` fixed conditions. Every roll-out goes through one parallel choke point (a rayon `par_iter`), each
//! with its own random stream, so results do not depend on the number of threads; the evaluation of a mean and
//! the exploration of the next update share one batch. After every evaluation the
//! observers see an [`UpdateReport`] and the optimiser state; then the [`Checkpointer`], if any, records the
//! report and saves the state when it is due ([`CheckpointEvery`]) or the run is about to stop; the loop
//! stops on the maximum number of updates, a stop flag (e.g. set by Ctrl-C) or a target predicate on the report.
//!
//! ## References
//! - argmin's `Executor` (a runner owns the loop, a solver does one step, observers watch).
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011 (noise-free
//!   evaluation on a fixed set after each update). doi:10.1109/ICRA.2011.5979644

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::checkpoint::{CheckpointEvery, Checkpointer};
use super::config::UpdateRule;
use super::error::{same_size, ConfigError, OptimError};
use super::observer::Observer;
use super::optimizer::{Optimizer, Sample, UpdateInfo};
use super::structure::PolicyStructure;
use super::task::{Cost, RolloutCtx, RolloutKind, Task};

/// One roll-out as reported to observers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RolloutRecord<O> {
    /// Exploration, reuse or evaluation.
    pub kind: RolloutKind,
    /// Index within its kind.
    pub index: usize,
    /// The parameters rolled out (empty for evaluation roll-outs: they used the report's `mean`).
    pub theta: Vec<f64>,
    /// What the task returned.
    pub outcome: O,
    /// Its cost.
    pub cost: Cost,
}

/// What observers see after every evaluation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UpdateReport<O> {
    /// Updates applied to the mean (0 = before learning: only the evaluation has run).
    pub update: usize,
    /// Cumulative exploration roll-outs.
    pub n_rollouts: usize,
    /// The mean θ that was evaluated.
    pub mean: Vec<f64>,
    /// Diagonal of the exploration covariance for the next update.
    pub covariance_diagonal: Vec<f64>,
    /// The exploration (and re-executed) roll-outs of this update (empty for update 0).
    pub exploration: Vec<RolloutRecord<O>>,
    /// What the update that produced this mean did (its weights, `None` when it was skipped on a tie);
    /// `None` for update 0 and for the first report after a resume (the update ran before the checkpoint).
    pub update_info: Option<UpdateInfo>,
    /// The `E` noise-free evaluation roll-outs of `mean`.
    pub evaluation: Vec<RolloutRecord<O>>,
}

impl<O> UpdateReport<O> {
    /// Mean total cost of the evaluation roll-outs (NaN if there are none).
    pub fn mean_evaluation_cost(&self) -> f64 {
        mean_cost(&self.evaluation)
    }

    /// Mean total cost of the exploration roll-outs (NaN if there are none).
    pub fn mean_exploration_cost(&self) -> f64 {
        mean_cost(&self.exploration)
    }
}

fn mean_cost<O>(r: &[RolloutRecord<O>]) -> f64 {
    r.iter().map(|r| r.cost.total()).sum::<f64>() / r.len() as f64
}

/// Why [`Runner::run`] returned.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The maximum number of updates is reached.
    MaxUpdates,
    /// The stop flag was set.
    Stopped,
    /// The target predicate held.
    Target,
}

type TargetFn<'a, O> = Box<dyn FnMut(&UpdateReport<O>) -> bool + 'a>;

/// A runner's checkpointer and how often it saves.
type Saving<'a, O> = (Box<dyn Checkpointer<O> + 'a>, CheckpointEvery);

/// The loop around an [`Optimizer`] (see the module documentation).
pub struct Runner<'a, T: Task> {
    task: &'a T,
    optimizer: Optimizer,
    structure: Option<PolicyStructure>,
    max_updates: usize,
    stop: Option<Arc<AtomicBool>>,
    target: Option<TargetFn<'a, T::Outcome>>,
    observers: Vec<Box<dyn Observer<T::Outcome> + 'a>>,
    checkpoint: Option<Saving<'a, T::Outcome>>,
}

impl<'a, T: Task> Runner<'a, T> {
    /// A runner for `task` starting from (or resuming) `optimizer`, by default for 100 updates.
    pub fn new(task: &'a T, optimizer: Optimizer) -> Self {
        Self {
            task,
            optimizer,
            structure: None,
            max_updates: 100,
            stop: None,
            target: None,
            observers: Vec::new(),
            checkpoint: None,
        }
    }

    /// The policy structure PI² projects onto (required for [`UpdateRule::Pi2`]).
    pub fn policy_structure(mut self, s: PolicyStructure) -> Self {
        self.structure = Some(s);
        self
    }

    /// Stop when the optimiser has applied `n` updates in total (counting those before a resume).
    pub fn max_updates(mut self, n: usize) -> Self {
        self.max_updates = n;
        self
    }

    /// A flag checked between updates; setting it (e.g. from a Ctrl-C handler) ends the run cleanly.
    pub fn stop_flag(mut self, flag: Arc<AtomicBool>) -> Self {
        self.stop = Some(flag);
        self
    }

    /// Stop as soon as `f` holds for a report (e.g. evaluation success rate 1).
    pub fn target(mut self, f: impl FnMut(&UpdateReport<T::Outcome>) -> bool + 'a) -> Self {
        self.target = Some(Box::new(f));
        self
    }

    /// Adds an observer, called after every evaluation in the order added.
    pub fn observer(mut self, o: impl Observer<T::Outcome> + 'a) -> Self {
        self.observers.push(Box::new(o));
        self
    }

    /// Saves the run through `c` every `every` updates and whenever it stops (after the observers).
    pub fn checkpoint(
        mut self,
        c: impl Checkpointer<T::Outcome> + 'a,
        every: CheckpointEvery,
    ) -> Self {
        self.checkpoint = Some((Box::new(c), every));
        self
    }

    /// The optimiser (its state after the last completed update).
    pub fn optimizer(&self) -> &Optimizer {
        &self.optimizer
    }

    /// Gives the optimiser back.
    pub fn into_optimizer(self) -> Optimizer {
        self.optimizer
    }

    /// Runs until a stop condition; returns why it stopped. The optimiser state stays consistent after an
    /// error (the failed update is not applied).
    pub fn run(&mut self) -> Result<StopReason, OptimError> {
        let n_eval = self.task.n_evaluations();
        if n_eval >= 1 << 24 {
            return Err(ConfigError::range("n_evaluations", n_eval, "fewer than 2^24").into());
        }
        if self.optimizer.config().rule == UpdateRule::Pi2 && self.structure.is_none() {
            return Err(OptimError::MissingPolicyStructure);
        }
        if let Some(s) = &self.structure {
            same_size(
                "policy structure parameters",
                self.optimizer.n_params(),
                s.n_params(),
            )?;
        }
        let mut exploration = Vec::new();
        let mut update_info = None;
        let mut pending = None;
        // Whether the state after the last evaluated update is still to be saved.
        let mut unsaved = false;
        loop {
            if !self.optimizer.is_evaluated() {
                // The mean's evaluation and the next update's exploration both start from this mean, so they
                // run as one batch: one parallel tail per update instead of two (the streams are those of
                // separate batches, so the results are the same).
                let explore_next = self.optimizer.update_index() < self.max_updates
                    && !self.stop.as_ref().is_some_and(|f| f.load(Ordering::SeqCst));
                let (report, next) = self.evaluate_and_explore(
                    std::mem::take(&mut exploration),
                    update_info.take(),
                    explore_next,
                )?;
                pending = next;
                self.optimizer.set_evaluated();
                for o in &mut self.observers {
                    o.observe(&report, &self.optimizer)
                        .map_err(OptimError::Observer)?;
                }
                if let Some((c, every)) = &mut self.checkpoint {
                    c.record(&report).map_err(OptimError::Checkpoint)?;
                    unsaved = true;
                    if every.is_due(report.update) {
                        c.save(&self.optimizer).map_err(OptimError::Checkpoint)?;
                        unsaved = false;
                    }
                }
                if let Some(t) = &mut self.target {
                    if t(&report) {
                        self.save_if(unsaved)?;
                        return Ok(StopReason::Target);
                    }
                }
            }
            if self.optimizer.update_index() >= self.max_updates {
                self.save_if(unsaved)?;
                return Ok(StopReason::MaxUpdates);
            }
            if self.stop.as_ref().is_some_and(|f| f.load(Ordering::SeqCst)) {
                self.save_if(unsaved)?;
                return Ok(StopReason::Stopped);
            }
            let explored = match pending.take() {
                Some(p) => p,
                None => self.explore()?,
            };
            let (records, info) = self.update(explored)?;
            exploration = records;
            update_info = Some(info);
        }
    }

    /// Saves the state through the checkpointer if `unsaved` (the run stops: its last update is kept).
    fn save_if(&mut self, unsaved: bool) -> Result<(), OptimError> {
        match &mut self.checkpoint {
            Some((c, _)) if unsaved => c.save(&self.optimizer).map_err(OptimError::Checkpoint),
            _ => Ok(()),
        }
    }

    /// The next update's samples and their roll-outs (without the evaluation batch).
    fn explore(&self) -> Result<Explored<T::Outcome>, OptimError> {
        let (next, samples) = self.draw()?;
        let jobs = exploration_jobs(&samples, next.update_index() + 1);
        let results = rollout_all(self.task, next.seed(), &jobs)?;
        Ok(Explored {
            next,
            samples,
            results,
        })
    }

    /// The optimiser state after drawing the next update's samples, and the samples.
    fn draw(&self) -> Result<(Optimizer, Vec<Sample>), OptimError> {
        let mut next = self.optimizer.clone();
        let samples = next.sample()?;
        Ok((next, samples))
    }

    /// Applies the update from explored roll-outs; returns their records for the next report.
    fn update(
        &mut self,
        explored: Explored<T::Outcome>,
    ) -> Result<Applied<T::Outcome>, OptimError> {
        let Explored {
            mut next,
            samples,
            results,
        } = explored;
        let thetas: Vec<Vec<f64>> = samples.iter().map(|s| s.theta.clone()).collect();
        let costs: Vec<Cost> = results.iter().map(|(_, c)| c.clone()).collect();
        let info = next.update(&thetas, &costs, self.structure.as_ref())?;
        self.optimizer = next;
        let records = samples
            .into_iter()
            .zip(results)
            .map(|(s, (outcome, cost))| RolloutRecord {
                kind: s.kind,
                index: s.index,
                theta: s.theta,
                outcome,
                cost,
            })
            .collect();
        Ok((records, info))
    }

    /// Evaluates the mean on the task's fixed conditions and, with `explore_next`, rolls out the next update's
    /// samples in the same parallel batch.
    #[allow(clippy::type_complexity)]
    fn evaluate_and_explore(
        &self,
        exploration: Vec<RolloutRecord<T::Outcome>>,
        update_info: Option<UpdateInfo>,
        explore_next: bool,
    ) -> Result<(UpdateReport<T::Outcome>, Option<Explored<T::Outcome>>), OptimError> {
        let o = &self.optimizer;
        let n_eval = self.task.n_evaluations();
        let mut jobs: Vec<Job<'_>> = (0..n_eval)
            .map(|e| Job {
                theta: o.mean(),
                update: o.update_index(),
                kind: RolloutKind::Evaluation,
                index: e,
            })
            .collect();
        let (next, samples) = if explore_next {
            let (next, samples) = self.draw()?;
            (Some(next), samples)
        } else {
            (None, Vec::new())
        };
        jobs.extend(exploration_jobs(&samples, o.update_index() + 1));
        let mut results = rollout_all(self.task, o.seed(), &jobs)?;
        let explored_results = results.split_off(n_eval);
        let report = UpdateReport {
            update: o.update_index(),
            n_rollouts: o.n_rollouts(),
            mean: o.mean().to_vec(),
            covariance_diagonal: o.covariance().diagonal_entries(),
            exploration,
            update_info,
            evaluation: results
                .into_iter()
                .enumerate()
                .map(|(e, (outcome, cost))| RolloutRecord {
                    kind: RolloutKind::Evaluation,
                    index: e,
                    theta: Vec::new(),
                    outcome,
                    cost,
                })
                .collect(),
        };
        let explored = next.map(|next| Explored {
            next,
            samples,
            results: explored_results,
        });
        Ok((report, explored))
    }
}

/// An update's samples, rolled out but not yet applied, with the optimiser state that drew them.
struct Explored<O> {
    next: Optimizer,
    samples: Vec<Sample>,
    results: Vec<(O, Cost)>,
}

/// The roll-out jobs of update `update`'s samples.
fn exploration_jobs(samples: &[Sample], update: usize) -> Vec<Job<'_>> {
    samples
        .iter()
        .map(|s| Job {
            theta: &s.theta,
            update,
            kind: s.kind,
            index: s.index,
        })
        .collect()
}

struct Job<'a> {
    theta: &'a [f64],
    update: usize,
    kind: RolloutKind,
    index: usize,
}

/// The one parallel choke point: every roll-out of a session runs here, each with its own stream.
fn rollout_all<T: Task>(
    task: &T,
    seed: u64,
    jobs: &[Job<'_>],
) -> Result<Vec<(T::Outcome, Cost)>, OptimError> {
    // One job per task (`with_max_len(1)`): roll-outs differ in length (contacts), and a batch ends with its
    // slowest thread, so let idle threads steal single roll-outs rather than halves of what is left.
    let results: Vec<(T::Outcome, Cost)> = jobs
        .par_iter()
        .with_max_len(1)
        .map(|j| {
            let ctx = RolloutCtx::new(seed, j.update, j.kind, j.index);
            let outcome = task.rollout(j.theta, &ctx);
            let cost = task.cost(&outcome);
            (outcome, cost)
        })
        .collect();
    for (j, (_, c)) in jobs.iter().zip(&results) {
        if !c.is_finite() {
            return Err(OptimError::NonFiniteCost {
                update: j.update,
                kind: j.kind.as_str(),
                index: j.index,
            });
        }
    }
    Ok(results)
}

/// The records of an update's explored roll-outs and what the update did.
type Applied<O> = (Vec<RolloutRecord<O>>, UpdateInfo);
