//! Optimisers: PI² on the via-point task, PI² and PI^BB on a boolean-cost toy, covariance adaptation,
//! determinism across thread counts, checkpoint/resume, validation.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use nalgebra::{DMatrix, DVector};
use pi2grasp::dmp::{Dmp, DmpParams, Integrator, ParamSelection, PiecewiseMinJerk};
use pi2grasp::optim::{
    CheckpointEvery, Checkpointer, Cost, Covariance, CovarianceUpdate, CsvObserver,
    MemoryCheckpoint, OptimError, Optimizer, OptimizerConfig, PolicyStructure, RolloutCtx,
    RolloutKind, Runner, StopReason, Task, TiePolicy, UpdateReport, UpdateRule,
};
use rand::Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

// ---------------------------------------------------------------------------------------------------------
// The via-point task of Theodorou, Buchli & Schaal (JMLR 2010, Section 5.1): a 1-D DMP from 0 to 1 in 0.5 s
// must pass through 0.25 at t = 0.3 s. Cost per time step: |y − 0.25| at t = 0.3 s, plus a small acceleration
// cost w · ÿ² · dt at every step.

const DT: f64 = 0.01;
const N_STEPS: usize = 51; // t = 0 … 0.5 s
const VIA_STEP: usize = 30; // t = 0.3 s
const VIA: f64 = 0.25;
const ACC_WEIGHT: f64 = 2e-6;

#[derive(Clone, Debug, Serialize, Deserialize)]
struct Path {
    y: Vec<f64>,
    ydd: Vec<f64>,
}

struct ViaPoint {
    dmp: Dmp,
}

impl ViaPoint {
    fn new() -> Self {
        let demo = PiecewiseMinJerk::single(
            DVector::from_element(1, 0.0),
            DVector::from_element(1, 1.0),
            0.5,
        )
        .unwrap()
        .sample(DT)
        .unwrap();
        let (dmp, _) = Dmp::train(DmpParams::default(), &demo).unwrap();
        Self { dmp }
    }
    fn structure(&self) -> PolicyStructure {
        self.dmp
            .policy_structure(ParamSelection::Shape, DT, N_STEPS)
            .unwrap()
    }
}

impl Task for ViaPoint {
    type Outcome = Path;
    fn rollout(&self, theta: &[f64], _: &RolloutCtx) -> Path {
        let t = self
            .dmp
            .with_params(ParamSelection::Shape, theta)
            .unwrap()
            .integrate(DT, N_STEPS, Integrator::Rk4)
            .unwrap();
        Path {
            y: t.ys.column(0).iter().copied().collect(),
            ydd: t.ydds.column(0).iter().copied().collect(),
        }
    }
    fn cost(&self, p: &Path) -> Cost {
        let mut q: Vec<f64> = p.ydd.iter().map(|a| ACC_WEIGHT * a * a * DT).collect();
        q[VIA_STEP] += (p.y[VIA_STEP] - VIA).abs();
        Cost::with_steps(0.0, q)
    }
    fn n_evaluations(&self) -> usize {
        1
    }
}

/// Learns the via-point task; returns the initial and final evaluation costs and the first update at which the
/// cost is at most 10 % of the initial one.
fn learn_via_point(
    config: OptimizerConfig,
    sigma: f64,
    seed: u64,
    updates: usize,
) -> (f64, f64, Option<usize>) {
    let task = ViaPoint::new();
    let cov = Covariance::isotropic(task.dmp.n_theta(), sigma).unwrap();
    let opt = Optimizer::new(config, task.dmp.theta().to_vec(), cov, seed).unwrap();
    let curve = Arc::new(Mutex::new(Vec::new()));
    let c2 = curve.clone();
    let mut runner = Runner::new(&task, opt)
        .policy_structure(task.structure())
        .max_updates(updates)
        .observer(move |r: &UpdateReport<Path>, _: &Optimizer| {
            c2.lock().unwrap().push(r.mean_evaluation_cost());
            Ok(())
        });
    assert_eq!(runner.run().unwrap(), StopReason::MaxUpdates);
    let c = curve.lock().unwrap();
    assert_eq!(c.len(), updates + 1);
    (c[0], c[updates], c.iter().position(|&x| x <= 0.1 * c[0]))
}

#[test]
fn pi2_via_point_cuts_cost_by_90_percent() {
    let config = OptimizerConfig {
        rule: UpdateRule::Pi2,
        n_rollouts: 10,
        covariance: CovarianceUpdate::Decay { factor: 0.98 },
        ..OptimizerConfig::default()
    };
    let mut reductions = Vec::new();
    for seed in 0..10 {
        let (c0, c1, at) = learn_via_point(config, 30.0, seed, 100);
        reductions.push(1.0 - c1 / c0);
        println!("PI² via-point seed {seed}: cost {c0:.4} -> {c1:.5}; -90 % at update {at:?}");
    }
    println!("PI² via-point reductions: {reductions:?}");
    assert!(reductions.iter().all(|&r| r >= 0.9), "{reductions:?}");
}

// ---------------------------------------------------------------------------------------------------------
// A boolean-cost toy in the spirit of the grasp task: the via-point task's DMP (min-jerk from 0 to 1 in 0.5 s) is
// stopped at T = 0.3 s; the "object" is displaced by N(0, 0.03²) in every roll-out; success (cost 0) iff the end
// state lands within ±0.1 of 0.56 + displacement, else cost 1. The initial end state is 0.683, so the initial
// success probability is Φ((0.1 − 0.123)/0.03) ≈ 0.22; the best reachable is Φ(0.1/0.03) − Φ(−0.1/0.03) ≈ 0.999.

const TOY_STEPS: usize = 31; // t = 0 … 0.3 s
const TOY_CENTRE: f64 = 0.56;
const TOY_HALF_WIDTH: f64 = 0.1;
const TOY_NOISE: f64 = 0.03;

#[derive(Clone, Debug, Serialize, Deserialize)]
struct Landing {
    end: f64,
    displacement: f64,
    success: bool,
}

struct BooleanToy {
    dmp: Dmp,
    evaluation_displacements: Vec<f64>,
}

impl BooleanToy {
    fn new(n_eval: usize) -> Self {
        let dmp = ViaPoint::new().dmp;
        // The evaluation conditions are fixed once per session (as in the paper), from their own seed.
        let mut rng = pi2grasp::optim::rng::rollout_rng(999, 0, RolloutKind::Evaluation, 0);
        let normal = Normal::new(0.0, TOY_NOISE).unwrap();
        let evaluation_displacements = (0..n_eval).map(|_| normal.sample(&mut rng)).collect();
        Self {
            dmp,
            evaluation_displacements,
        }
    }
    fn end_state(&self, theta: &[f64]) -> f64 {
        let t = self
            .dmp
            .with_params(ParamSelection::Shape, theta)
            .unwrap()
            .integrate(DT, TOY_STEPS, Integrator::Rk4)
            .unwrap();
        t.last()[0]
    }
    /// Success probability of `theta`, by Monte Carlo over 20 000 displacements.
    fn success_probability(&self, theta: &[f64]) -> f64 {
        let end = self.end_state(theta);
        let mut rng = pi2grasp::optim::rng::rollout_rng(12345, 0, RolloutKind::Evaluation, 0);
        let normal = Normal::new(0.0, TOY_NOISE).unwrap();
        let n = 20_000;
        let hits = (0..n)
            .filter(|_| (end - (TOY_CENTRE + normal.sample(&mut rng))).abs() <= TOY_HALF_WIDTH)
            .count();
        hits as f64 / n as f64
    }
}

impl Task for BooleanToy {
    type Outcome = Landing;
    fn rollout(&self, theta: &[f64], ctx: &RolloutCtx) -> Landing {
        let displacement = match ctx.kind {
            RolloutKind::Evaluation => self.evaluation_displacements[ctx.index],
            _ => Normal::new(0.0, TOY_NOISE).unwrap().sample(&mut ctx.rng()),
        };
        let end = self.end_state(theta);
        Landing {
            end,
            displacement,
            success: (end - (TOY_CENTRE + displacement)).abs() <= TOY_HALF_WIDTH,
        }
    }
    fn cost(&self, o: &Landing) -> Cost {
        Cost::terminal(if o.success { 0.0 } else { 1.0 })
    }
    fn n_evaluations(&self) -> usize {
        self.evaluation_displacements.len()
    }
}

fn boolean_config(rule: UpdateRule) -> OptimizerConfig {
    OptimizerConfig {
        rule,
        n_rollouts: 20,
        covariance: CovarianceUpdate::Decay { factor: 0.95 },
        ..OptimizerConfig::default()
    }
}

fn learn_boolean(config: OptimizerConfig, seed: u64, updates: usize) -> (f64, f64, Optimizer) {
    let task = BooleanToy::new(20);
    let cov = Covariance::isotropic(task.dmp.n_theta(), 100.0).unwrap();
    let theta0 = task.dmp.theta().to_vec();
    let p0 = task.success_probability(&theta0);
    let opt = Optimizer::new(config, theta0, cov, seed).unwrap();
    let structure = task
        .dmp
        .policy_structure(ParamSelection::Shape, DT, TOY_STEPS)
        .unwrap();
    let mut runner = Runner::new(&task, opt)
        .policy_structure(structure)
        .max_updates(updates);
    runner.run().unwrap();
    let opt = runner.into_optimizer();
    (p0, task.success_probability(opt.mean()), opt)
}

#[test]
fn boolean_cost_success_rises_above_90_percent() {
    for rule in [UpdateRule::Pi2, UpdateRule::PiBB] {
        let mut finals = Vec::new();
        let mut p_initial = 0.0;
        for seed in 0..10 {
            let (p0, p1, _) = learn_boolean(boolean_config(rule), seed, 40);
            assert!(p0 < 0.5, "{p0}");
            p_initial = p0;
            finals.push(p1);
        }
        println!("{rule:?} boolean toy: success probability {p_initial:.3} -> {finals:.3?} after 40 updates");
        let failures = finals.iter().filter(|&&p| p <= 0.9).count();
        assert!(failures == 0, "{rule:?}: {finals:?}");
    }
}

#[test]
fn pibb_and_covariance_adaptation_also_solve_the_via_point_task() {
    // The successors of PI² (Stulp & Sigaud 2012) on the same task, for comparison.
    let pibb = OptimizerConfig {
        rule: UpdateRule::PiBB,
        n_rollouts: 10,
        covariance: CovarianceUpdate::Decay { factor: 0.98 },
        ..OptimizerConfig::default()
    };
    let cma = |rule| OptimizerConfig {
        rule,
        n_rollouts: 10,
        covariance: CovarianceUpdate::Adaptation {
            learning_rate: 0.5,
            lower_bound: 0.01,
            diagonal_only: false,
        },
        ..OptimizerConfig::default()
    };
    for (name, config) in [
        ("PI^BB", pibb),
        ("PI²-CMA", cma(UpdateRule::Pi2)),
        ("PI^BB-CMA", cma(UpdateRule::PiBB)),
    ] {
        let mut reductions = Vec::new();
        for seed in 0..10 {
            let (c0, c1, _) = learn_via_point(config, 30.0, seed, 100);
            reductions.push(1.0 - c1 / c0);
        }
        let worst = reductions.iter().copied().fold(f64::INFINITY, f64::min);
        println!("{name} via-point: worst reduction over 10 seeds {worst:.4}");
        assert!(worst >= 0.9, "{name}: {reductions:?}");
    }
}

/// Runs the boolean toy with PI², reuse and covariance adaptation for `updates` updates; returns the final state
/// and the CSV learning curve.
fn run_toy(opt: Optimizer, updates: usize, header: bool) -> (Optimizer, String) {
    let task = BooleanToy::new(20);
    let structure = task
        .dmp
        .policy_structure(ParamSelection::Shape, DT, TOY_STEPS)
        .unwrap();
    let mut csv = Vec::new();
    let obs = if header {
        CsvObserver::new(&mut csv)
    } else {
        CsvObserver::without_header(&mut csv)
    };
    let mut runner = Runner::new(&task, opt)
        .policy_structure(structure)
        .max_updates(updates)
        .observer(obs);
    runner.run().unwrap();
    let opt = runner.into_optimizer();
    (opt, String::from_utf8(csv).unwrap())
}

fn toy_optimizer(seed: u64) -> Optimizer {
    let config = OptimizerConfig {
        rule: UpdateRule::Pi2,
        n_rollouts: 10,
        n_reuse: 3,
        control_cost: 1e-9,
        covariance: CovarianceUpdate::Adaptation {
            learning_rate: 0.3,
            lower_bound: 0.05,
            diagonal_only: true,
        },
        ..OptimizerConfig::default()
    };
    let theta = BooleanToy::new(1).dmp.theta().to_vec();
    Optimizer::new(
        config,
        theta.clone(),
        Covariance::isotropic(theta.len(), 100.0).unwrap(),
        seed,
    )
    .unwrap()
}

#[test]
fn same_result_with_one_or_two_threads() {
    let run_in = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| run_toy(toy_optimizer(7), 10, true))
    };
    let (a, csv_a) = run_in(1);
    let (b, csv_b) = run_in(2);
    assert_eq!(a.mean(), b.mean());
    assert_eq!(a.covariance(), b.covariance());
    assert_eq!(csv_a, csv_b);
    assert_eq!(a, b);
    // A different seed gives a different run.
    let (c, _) = run_toy(toy_optimizer(8), 10, true);
    assert_ne!(a.mean(), c.mean());
}

#[test]
fn checkpoint_resume_is_bit_identical() {
    let (straight, csv_straight) = run_toy(toy_optimizer(3), 10, true);
    let (half, csv_first) = run_toy(toy_optimizer(3), 5, true);
    assert_eq!(half.update_index(), 5);
    let json = half.to_json().unwrap();
    let restored = Optimizer::from_json(&json).unwrap();
    assert_eq!(restored, half);
    let (resumed, csv_second) = run_toy(restored, 10, false);
    assert_eq!(resumed.update_index(), 10);
    assert_eq!(straight.mean(), resumed.mean()); // bit-identical θ
    assert_eq!(straight, resumed); // and the whole state (covariance, RNG, reuse set, counters)
    assert_eq!(csv_straight, format!("{csv_first}{csv_second}")); // the learning curve, byte for byte
    assert_eq!(csv_straight.lines().count(), 12); // header + updates 0..=10
}

/// The runner saves through its checkpointer every N-th update and when it stops. A run that dies after
/// update 5 with N = 3 has its state of update 3 saved; resumed from it, it computes updates 4 and 5 again
/// and ends bit-identical to a run that never stopped, with the same curve from update 4 on.
#[test]
fn a_run_checkpointed_every_3_updates_resumes_bit_identical_after_a_crash() {
    let task = BooleanToy::new(20);
    let structure = || {
        task.dmp
            .policy_structure(ParamSelection::Shape, DT, TOY_STEPS)
            .unwrap()
    };
    let every = CheckpointEvery(std::num::NonZeroUsize::new(3).unwrap());
    let means = |log: &Mutex<Vec<(usize, Vec<f64>)>>| log.lock().unwrap().clone();
    // Uninterrupted: saved at 0, 3, 6 and at the end (8).
    let straight_log = Mutex::new(Vec::new());
    let mut straight_ck = MemoryCheckpoint::default();
    let mut straight = Runner::new(&task, toy_optimizer(5))
        .policy_structure(structure())
        .max_updates(8)
        .observer(|r: &UpdateReport<Landing>, _: &Optimizer| {
            straight_log
                .lock()
                .unwrap()
                .push((r.update, r.mean.clone()));
            Ok(())
        })
        .checkpoint(&mut straight_ck, every);
    assert_eq!(straight.run().unwrap(), StopReason::MaxUpdates);
    let straight_end = straight.into_optimizer();
    assert_eq!(straight_ck.saved_updates, [0, 3, 6, 8]);
    // A crash in update 5 (an observer fails, as a killed process would stop): the last save is update 3.
    let mut crashed_ck = MemoryCheckpoint::default();
    let mut crashed = Runner::new(&task, toy_optimizer(5))
        .policy_structure(structure())
        .max_updates(8)
        .observer(|r: &UpdateReport<Landing>, _: &Optimizer| {
            if r.update == 5 {
                return Err("simulated crash".into());
            }
            Ok(())
        })
        .checkpoint(&mut crashed_ck, every);
    let err = crashed.run().unwrap_err();
    assert!(err.to_string().contains("simulated crash"), "{err}");
    drop(crashed);
    assert_eq!(crashed_ck.saved_updates, [0, 3]);
    let restored = Checkpointer::<Landing>::load(&mut crashed_ck)
        .unwrap()
        .unwrap();
    assert_eq!(restored.update_index(), 3);
    let resumed_log = Mutex::new(Vec::new());
    let mut resumed = Runner::new(&task, restored)
        .policy_structure(structure())
        .max_updates(8)
        .observer(|r: &UpdateReport<Landing>, _: &Optimizer| {
            resumed_log.lock().unwrap().push((r.update, r.mean.clone()));
            Ok(())
        })
        .checkpoint(&mut crashed_ck, every);
    assert_eq!(resumed.run().unwrap(), StopReason::MaxUpdates);
    assert_eq!(resumed.into_optimizer(), straight_end);
    assert_eq!(crashed_ck.saved_updates, [0, 3, 6, 8]);
    let straight_means = means(&straight_log);
    assert_eq!(means(&resumed_log), straight_means[4..]);
    // The saved state is the whole state: loading the last save gives the end of the uninterrupted run.
    let last = Checkpointer::<Landing>::load(&mut crashed_ck)
        .unwrap()
        .unwrap();
    assert_eq!(last, straight_end);
}

#[test]
fn stop_flag_ends_the_run_between_updates_and_the_run_resumes() {
    let task = ViaPoint::new();
    let opt = |seed| {
        let config = OptimizerConfig {
            n_rollouts: 5,
            ..OptimizerConfig::default()
        };
        Optimizer::new(
            config,
            task.dmp.theta().to_vec(),
            Covariance::isotropic(10, 30.0).unwrap(),
            seed,
        )
        .unwrap()
    };
    let flag = Arc::new(AtomicBool::new(false));
    let f2 = flag.clone();
    let saved = Arc::new(Mutex::new(String::new()));
    let s2 = saved.clone();
    let mut runner = Runner::new(&task, opt(1))
        .policy_structure(task.structure())
        .max_updates(8)
        .stop_flag(flag)
        .observer(move |r: &UpdateReport<Path>, o: &Optimizer| {
            *s2.lock().unwrap() = o.to_json()?; // the checkpoint after every update
            if r.update == 3 {
                f2.store(true, Ordering::SeqCst); // "Ctrl-C"
            }
            Ok(())
        });
    assert_eq!(runner.run().unwrap(), StopReason::Stopped);
    assert_eq!(runner.optimizer().update_index(), 3);
    assert_eq!(runner.optimizer().n_rollouts(), 15);
    let restored = Optimizer::from_json(&saved.lock().unwrap()).unwrap();
    let mut resumed = Runner::new(&task, restored)
        .policy_structure(task.structure())
        .max_updates(8);
    assert_eq!(resumed.run().unwrap(), StopReason::MaxUpdates);
    let mut straight = Runner::new(&task, opt(1))
        .policy_structure(task.structure())
        .max_updates(8);
    straight.run().unwrap();
    assert_eq!(straight.optimizer().mean(), resumed.optimizer().mean());
}

#[test]
fn target_stops_the_run() {
    let task = BooleanToy::new(20);
    let structure = task
        .dmp
        .policy_structure(ParamSelection::Shape, DT, TOY_STEPS)
        .unwrap();
    let opt = Optimizer::new(
        boolean_config(UpdateRule::PiBB),
        task.dmp.theta().to_vec(),
        Covariance::isotropic(10, 100.0).unwrap(),
        0,
    )
    .unwrap();
    let mut runner = Runner::new(&task, opt)
        .policy_structure(structure)
        .max_updates(100)
        .target(|r: &UpdateReport<Landing>| r.evaluation.iter().all(|e| e.outcome.success));
    assert_eq!(runner.run().unwrap(), StopReason::Target);
    assert!(runner.optimizer().update_index() < 100);
}

#[test]
fn report_contents() {
    let task = ViaPoint::new();
    let config = OptimizerConfig {
        n_rollouts: 4,
        n_reuse: 2,
        ..OptimizerConfig::default()
    };
    let opt = Optimizer::new(
        config,
        task.dmp.theta().to_vec(),
        Covariance::isotropic(10, 5.0).unwrap(),
        0,
    )
    .unwrap();
    let reports = Arc::new(Mutex::new(Vec::new()));
    let r2 = reports.clone();
    Runner::new(&task, opt)
        .policy_structure(task.structure())
        .max_updates(2)
        .observer(move |r: &UpdateReport<Path>, _: &Optimizer| {
            r2.lock().unwrap().push(r.clone());
            Ok(())
        })
        .run()
        .unwrap();
    let reports = reports.lock().unwrap();
    assert_eq!(reports.len(), 3);
    assert_eq!(
        (
            reports[0].update,
            reports[0].n_rollouts,
            reports[0].exploration.len()
        ),
        (0, 0, 0)
    );
    assert_eq!(reports[0].mean, task.dmp.theta());
    assert_eq!(reports[0].covariance_diagonal, vec![25.0; 10]);
    // Update 1: 4 new roll-outs; update 2: 4 new + 2 re-executed best of update 1.
    assert_eq!(
        (
            reports[1].update,
            reports[1].n_rollouts,
            reports[1].exploration.len()
        ),
        (1, 4, 4)
    );
    assert_eq!(
        (
            reports[2].update,
            reports[2].n_rollouts,
            reports[2].exploration.len()
        ),
        (2, 10, 6)
    );
    let reused: Vec<_> = reports[2]
        .exploration
        .iter()
        .filter(|e| e.kind == RolloutKind::Reused)
        .collect();
    assert_eq!(reused.len(), 2);
    let mut best: Vec<_> = reports[1].exploration.iter().collect();
    best.sort_by(|a, b| a.cost.total().total_cmp(&b.cost.total()));
    assert_eq!(reused[0].theta, best[0].theta);
    assert_eq!(reused[1].theta, best[1].theta);
    assert_eq!(reports[2].evaluation.len(), 1);
    assert!(reports[2].evaluation[0].theta.is_empty());
}

/// A task whose cost does not depend on θ: every update is a tie.
struct Constant;
impl Task for Constant {
    type Outcome = ();
    fn rollout(&self, _: &[f64], _: &RolloutCtx) {}
    fn cost(&self, _: &()) -> Cost {
        Cost::terminal(1.0)
    }
    fn n_evaluations(&self) -> usize {
        0
    }
}

#[test]
fn ties_follow_the_configured_policy() {
    for rule in [UpdateRule::PiBB, UpdateRule::Pi2] {
        let structure = Dmp::new(DmpParams::default(), &[0.0], &[1.0], 1.0)
            .unwrap()
            .policy_structure(ParamSelection::Shape, 0.01, 101)
            .unwrap();
        let make = |ties| {
            let c = OptimizerConfig {
                rule,
                ties,
                ..OptimizerConfig::default()
            };
            Optimizer::new(c, vec![0.0; 10], Covariance::isotropic(10, 1.0).unwrap(), 5).unwrap()
        };
        // Skip: the mean stays.
        let mut skip = Runner::new(&Constant, make(TiePolicy::Skip))
            .policy_structure(structure.clone())
            .max_updates(3);
        skip.run().unwrap();
        assert_eq!(skip.optimizer().mean(), &[0.0; 10]);
        // Uniform: for PI^BB the mean moves to the mean of the K samples.
        let mut o = make(TiePolicy::Uniform);
        let samples = o.sample().unwrap();
        let thetas: Vec<Vec<f64>> = samples.into_iter().map(|s| s.theta).collect();
        let info = o
            .update(&thetas, &vec![Cost::terminal(1.0); 20], Some(&structure))
            .unwrap();
        assert_eq!(info.weights.unwrap(), vec![0.05; 20]);
        if rule == UpdateRule::PiBB {
            for p in 0..10 {
                let m: f64 = thetas.iter().map(|t| t[p]).sum::<f64>() / 20.0;
                assert!((o.mean()[p] - m).abs() < 1e-12);
            }
        }
        assert!(o.mean().iter().any(|&m| m != 0.0));
    }
}

#[test]
fn pi2_with_terminal_cost_and_constant_basis_is_reward_weighted_averaging() {
    // With one block whose basis vector is the same vector (all entries 0.5) at every step and a
    // terminal cost only, M ε is the projection on that direction, identical at all steps: PI² must move θ
    // along it by exactly the projection of PI^BB's step (Theodorou et al. 2010, Table 1, steps 2–5).
    let n = 20;
    let b = 4;
    let g = DMatrix::from_element(n, b, 0.5);
    let psi = DMatrix::from_element(n, b, 1.0);
    let s = PolicyStructure::new(
        b,
        n,
        vec![pi2grasp::optim::ParamBlock {
            offset: 0,
            basis_vectors: g,
            activations: psi,
        }],
    )
    .unwrap();
    let cfg = |rule| OptimizerConfig {
        rule,
        n_rollouts: 8,
        ..OptimizerConfig::default()
    };
    let cov = Covariance::isotropic(b, 1.0).unwrap();
    let mut pi2 = Optimizer::new(cfg(UpdateRule::Pi2), vec![0.0; b], cov.clone(), 9).unwrap();
    let mut pibb = Optimizer::new(cfg(UpdateRule::PiBB), vec![0.0; b], cov, 9).unwrap();
    let thetas: Vec<Vec<f64>> = pi2.sample().unwrap().into_iter().map(|s| s.theta).collect();
    let costs: Vec<Cost> = thetas
        .iter()
        .map(|t| Cost::terminal(t.iter().map(|x| x * x).sum()))
        .collect();
    pi2.update(&thetas, &costs, Some(&s)).unwrap();
    pibb.update(&thetas, &costs, None).unwrap();
    let step: f64 = pibb.mean().iter().sum::<f64>() / b as f64;
    for p in 0..b {
        assert!(
            (pi2.mean()[p] - step).abs() < 1e-12,
            "{} vs {step}",
            pi2.mean()[p]
        );
    }
}

#[test]
fn exploration_noise_has_the_requested_covariance() {
    // Per-parameter σ (diagonal) and a full matrix: the sample covariance of 40 000 draws within 3 %.
    let full = DMatrix::from_row_slice(2, 2, &[4.0, 1.2, 1.2, 1.0]);
    for cov in [
        Covariance::from_std_devs(&[2.0, 0.5]).unwrap(),
        Covariance::full(full).unwrap(),
    ] {
        let target = cov.to_matrix();
        let config = OptimizerConfig {
            n_rollouts: 40_000,
            rule: UpdateRule::PiBB,
            ..OptimizerConfig::default()
        };
        let mut o = Optimizer::new(config, vec![1.0, -1.0], cov, 11).unwrap();
        let s = o.sample().unwrap();
        let mut c = DMatrix::zeros(2, 2);
        for x in &s {
            let e = DVector::from_vec(vec![x.theta[0] - 1.0, x.theta[1] + 1.0]);
            c += &e * e.transpose();
        }
        c /= s.len() as f64;
        for (a, b) in c.iter().zip(target.iter()) {
            assert!((a - b).abs() < 0.03 * target.amax(), "{c} vs {target}");
        }
    }
}

#[test]
fn mirrored_sampling_pairs_opposite_noise_and_keeps_the_covariance() {
    // Roll-out 2j + 1 explores θ − ε of roll-out 2j's θ + ε, so an even K has a noise sample mean of exactly
    // zero; the sample covariance of 40 000 draws still matches Σ within 3 %, and an odd K leaves the last draw
    // unpaired.
    let cov = Covariance::from_std_devs(&[2.0, 0.5]).unwrap();
    let target = cov.to_matrix();
    let config = OptimizerConfig {
        n_rollouts: 40_000,
        rule: UpdateRule::PiBB,
        mirrored: true,
        ..OptimizerConfig::default()
    };
    let mean = [1.0, -1.0];
    let mut o = Optimizer::new(config, mean.to_vec(), cov.clone(), 11).unwrap();
    let s = o.sample().unwrap();
    let eps: Vec<DVector<f64>> = s
        .iter()
        .map(|x| DVector::from_iterator(2, x.theta.iter().zip(&mean).map(|(t, m)| t - m)))
        .collect();
    for pair in eps.chunks(2) {
        assert!(
            (&pair[0] + &pair[1]).amax() < 1e-12,
            "{} vs {}",
            pair[0],
            pair[1]
        );
        assert!(pair[0].amax() > 0.0);
    }
    let sum: DVector<f64> = eps.iter().sum();
    assert!(sum.amax() < 1e-9, "{sum}");
    let c = eps.iter().map(|e| e * e.transpose()).sum::<DMatrix<f64>>() / eps.len() as f64;
    for (a, b) in c.iter().zip(target.iter()) {
        assert!((a - b).abs() < 0.03 * target.amax(), "{c} vs {target}");
    }
    let odd = OptimizerConfig {
        n_rollouts: 3,
        ..config
    };
    let s = Optimizer::new(odd, mean.to_vec(), cov, 11)
        .unwrap()
        .sample()
        .unwrap();
    assert_eq!(s.len(), 3);
    assert!((s[0].theta[0] - 1.0 + s[1].theta[0] - 1.0).abs() < 1e-12);
    assert!((s[2].theta[0] - 1.0 + s[1].theta[0] - 1.0).abs() > 1e-9);
}

#[test]
fn mirrored_sampling_does_not_move_the_mean_when_all_roll_outs_tie() {
    // With independent draws and uniform weights on a tie, PI^BB steps to the sample mean (a random step);
    // mirrored pairs cancel, so the mean stays where it is.
    for mirrored in [false, true] {
        let config = OptimizerConfig {
            n_rollouts: 10,
            rule: UpdateRule::PiBB,
            ties: TiePolicy::Uniform,
            mirrored,
            ..OptimizerConfig::default()
        };
        let cov = Covariance::from_std_devs(&[1.0, 1.0, 1.0]).unwrap();
        let mut o = Optimizer::new(config, vec![0.5; 3], cov, 5).unwrap();
        let s = o.sample().unwrap();
        let thetas: Vec<Vec<f64>> = s.into_iter().map(|x| x.theta).collect();
        let costs = vec![Cost::terminal(0.0); thetas.len()];
        let info = o.update(&thetas, &costs, None).unwrap();
        if mirrored {
            assert!(info.step_norm < 1e-12, "{}", info.step_norm);
            assert!(o.mean().iter().all(|m| (m - 0.5).abs() < 1e-12));
        } else {
            assert!(info.step_norm > 1e-3, "{}", info.step_norm);
        }
    }
}

#[test]
fn covariance_adaptation_respects_its_lower_bound() {
    // A task where every sample succeeds except the one closest to θ: adaptation would shrink Σ; the bound holds.
    let task = ViaPoint::new();
    let config = OptimizerConfig {
        n_rollouts: 10,
        covariance: CovarianceUpdate::Adaptation {
            learning_rate: 1.0,
            lower_bound: 0.2,
            diagonal_only: false,
        },
        ..OptimizerConfig::default()
    };
    let opt = Optimizer::new(
        config,
        task.dmp.theta().to_vec(),
        Covariance::isotropic(10, 30.0).unwrap(),
        4,
    )
    .unwrap();
    let mut r = Runner::new(&task, opt)
        .policy_structure(task.structure())
        .max_updates(30);
    r.run().unwrap();
    let m = r.optimizer().covariance().to_matrix();
    let eig = nalgebra::SymmetricEigen::new(m);
    assert!(
        eig.eigenvalues.min() >= 0.2 * 900.0 * (1.0 - 1e-9),
        "{}",
        eig.eigenvalues
    );
}

#[test]
fn invalid_configurations_are_errors_naming_the_field() {
    let field = |c: OptimizerConfig| c.check().unwrap_err().key().unwrap().to_string();
    let d = OptimizerConfig::default();
    assert_eq!(field(OptimizerConfig { n_rollouts: 1, ..d }), "n_rollouts");
    assert_eq!(
        field(OptimizerConfig {
            eliteness: 0.0,
            ..d
        }),
        "eliteness"
    );
    assert_eq!(
        field(OptimizerConfig {
            eliteness: f64::NAN,
            ..d
        }),
        "eliteness"
    );
    assert_eq!(field(OptimizerConfig { n_reuse: 21, ..d }), "n_reuse");
    assert_eq!(
        field(OptimizerConfig {
            control_cost: -1.0,
            ..d
        }),
        "control_cost"
    );
    let decay = |f| OptimizerConfig {
        covariance: CovarianceUpdate::Decay { factor: f },
        ..d
    };
    assert_eq!(field(decay(1.5)), "covariance.factor");
    assert_eq!(field(decay(0.0)), "covariance.factor");
    let adapt = |lr, lb| OptimizerConfig {
        covariance: CovarianceUpdate::Adaptation {
            learning_rate: lr,
            lower_bound: lb,
            diagonal_only: false,
        },
        ..d
    };
    assert_eq!(field(adapt(0.0, 0.1)), "covariance.learning_rate");
    assert_eq!(field(adapt(0.5, f64::INFINITY)), "covariance.lower_bound");
    // Construction validates too, and the message says what is accepted.
    let e = Optimizer::new(
        OptimizerConfig { n_rollouts: 1, ..d },
        vec![0.0],
        Covariance::isotropic(1, 1.0).unwrap(),
        0,
    );
    let msg = e.unwrap_err().to_string();
    assert!(msg.contains("n_rollouts") && msg.contains("2..="), "{msg}");
    // Bad exploration noise and sizes.
    assert!(Covariance::from_std_devs(&[1.0, -1.0]).is_err());
    assert!(Covariance::diagonal(vec![f64::NAN]).is_err());
    assert!(Covariance::full(DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 0.0, 1.0])).is_err()); // not symmetric
    assert!(Covariance::full(DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0])).is_err()); // indefinite
    assert!(matches!(
        Optimizer::new(d, vec![0.0; 3], Covariance::isotropic(2, 1.0).unwrap(), 0),
        Err(OptimError::SizeMismatch { .. })
    ));
    assert!(Optimizer::new(d, vec![f64::NAN], Covariance::isotropic(1, 1.0).unwrap(), 0).is_err());
    // PI² without a policy structure, or with per-step costs of the wrong length.
    let task = ViaPoint::new();
    let opt = Optimizer::new(
        d,
        task.dmp.theta().to_vec(),
        Covariance::isotropic(10, 1.0).unwrap(),
        0,
    )
    .unwrap();
    assert!(matches!(
        Runner::new(&task, opt.clone()).run(),
        Err(OptimError::MissingPolicyStructure)
    ));
    let short = task
        .dmp
        .policy_structure(ParamSelection::Shape, DT, 40)
        .unwrap();
    assert!(matches!(
        Runner::new(&task, opt).policy_structure(short).run(),
        Err(OptimError::CostLength {
            expected: 40,
            found: 51,
            ..
        })
    ));
}

#[test]
fn config_files_are_strict() {
    let ok: OptimizerConfig = serde_json::from_str(
        r#"{"rule":"pi2","n_rollouts":20,"eliteness":10,"ties":"skip","n_reuse":5,
            "covariance":{"kind":"adaptation","learning_rate":0.5,"lower_bound":0.1}}"#,
    )
    .unwrap();
    assert_eq!(ok.ties, TiePolicy::Skip);
    assert!(ok.check().is_ok());
    assert!(serde_json::from_str::<OptimizerConfig>(r#"{"rule":"pi2","sigma":1}"#).is_err());
    assert!(serde_json::from_str::<OptimizerConfig>(r#"{"rule":"nelder_mead"}"#).is_err());
    assert!(serde_json::from_str::<OptimizerConfig>(
        r#"{"covariance":{"kind":"decay","factor":0.9,"x":1}}"#
    )
    .is_err());
    // A checkpoint with an invalid field is rejected on load.
    let o = Optimizer::new(
        OptimizerConfig::default(),
        vec![0.0; 2],
        Covariance::isotropic(2, 1.0).unwrap(),
        0,
    )
    .unwrap();
    let json = o
        .to_json()
        .unwrap()
        .replace("\"n_rollouts\":20", "\"n_rollouts\":0");
    assert!(Optimizer::from_json(&json).is_err());
}

#[test]
fn rollout_streams_are_distinct_and_reproducible() {
    let ctx = |u, k, i| RolloutCtx::new(42, u, k, i);
    let draw = |c: RolloutCtx| c.rng().random::<u64>();
    assert_eq!(
        draw(ctx(3, RolloutKind::Exploration, 4)),
        draw(ctx(3, RolloutKind::Exploration, 4))
    );
    let mut seen = std::collections::HashSet::new();
    for u in 0..5 {
        for k in [
            RolloutKind::Exploration,
            RolloutKind::Reused,
            RolloutKind::Evaluation,
        ] {
            for i in 0..30 {
                assert!(seen.insert(draw(ctx(u, k, i))));
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------------------
// The success rule (issue 36): exploration scaled by the share of an update's roll-outs that succeed.

/// Costs for `k` samples of which the first `successes` succeed (boolean cost).
fn boolean_costs(k: usize, successes: usize) -> Vec<Cost> {
    (0..k)
        .map(|i| Cost::terminal(if i < successes { 0.0 } else { 1.0 }))
        .collect()
}

fn noise(samples: &[pi2grasp::optim::Sample], mean: &[f64]) -> Vec<Vec<f64>> {
    samples
        .iter()
        .map(|s| s.theta.iter().zip(mean).map(|(t, m)| t - m).collect())
        .collect()
}

#[test]
fn the_success_rule_shrinks_exploration_only_while_few_succeed() {
    use pi2grasp::optim::SuccessRule;
    let plain = OptimizerConfig {
        rule: UpdateRule::PiBB,
        n_rollouts: 10,
        covariance: CovarianceUpdate::Adaptation {
            learning_rate: 0.5,
            lower_bound: 0.5,
            diagonal_only: true,
        },
        ..OptimizerConfig::default()
    };
    let rule = SuccessRule::default();
    let ruled = OptimizerConfig {
        success_rule: Some(rule),
        ..plain
    };
    let cov = Covariance::isotropic(4, 0.3).unwrap();
    let mut a = Optimizer::new(plain, vec![0.0; 4], cov.clone(), 5).unwrap();
    let mut b = Optimizer::new(ruled, vec![0.0; 4], cov, 5).unwrap();
    // At or above the target share, the rule leaves everything bit-identical.
    for successes in [5, 6, 9] {
        let (sa, sb) = (a.sample().unwrap(), b.sample().unwrap());
        assert_eq!(sa, sb);
        let thetas: Vec<Vec<f64>> = sa.iter().map(|s| s.theta.clone()).collect();
        a.update(&thetas, &boolean_costs(10, successes), None)
            .unwrap();
        b.update(&thetas, &boolean_costs(10, successes), None)
            .unwrap();
        assert_eq!(b.exploration_scale(), 1.0);
        assert_eq!((a.mean(), a.covariance()), (b.mean(), b.covariance()));
    }
    // One success in ten: the scale falls by exp((0.1 − 0.5) / 0.5); the next noise is the plain noise times
    // the scale, and the covariance estimate, made from the noise divided by the scale, is the plain one.
    let sa = a.sample().unwrap();
    assert_eq!(sa, b.sample().unwrap());
    let thetas: Vec<Vec<f64>> = sa.iter().map(|s| s.theta.clone()).collect();
    a.update(&thetas, &boolean_costs(10, 1), None).unwrap();
    b.update(&thetas, &boolean_costs(10, 1), None).unwrap();
    let s = b.exploration_scale();
    assert!((s - (-0.8_f64).exp()).abs() < 1e-15, "{s}");
    assert_eq!(s, rule.next_scale(1.0, 0.1));
    let (sa, sb) = (a.sample().unwrap(), b.sample().unwrap());
    let (ea, eb) = (noise(&sa, a.mean()), noise(&sb, b.mean()));
    for (ea, eb) in ea.iter().zip(&eb) {
        for (x, y) in ea.iter().zip(eb) {
            assert!((x * s - y).abs() < 1e-12, "{x} × {s} vs {y}");
        }
    }
    let costs = boolean_costs(10, 3);
    a.update(
        &sa.iter().map(|s| s.theta.clone()).collect::<Vec<_>>(),
        &costs,
        None,
    )
    .unwrap();
    b.update(
        &sb.iter().map(|s| s.theta.clone()).collect::<Vec<_>>(),
        &costs,
        None,
    )
    .unwrap();
    for (x, y) in a
        .covariance()
        .diagonal_entries()
        .iter()
        .zip(b.covariance().diagonal_entries())
    {
        assert!((x - y).abs() < 1e-12, "{x} vs {y}");
    }
    // Nothing succeeds: down to the lower bound and no further; everything succeeds: back up to 1, no higher.
    for _ in 0..5 {
        let t: Vec<Vec<f64>> = b.sample().unwrap().into_iter().map(|s| s.theta).collect();
        b.update(&t, &boolean_costs(10, 0), None).unwrap();
    }
    assert_eq!(b.exploration_scale(), rule.lower_bound);
    // The scale survives a checkpoint, and a checkpoint whose scale is out of bounds is refused.
    let json = b.to_json().unwrap();
    assert_eq!(Optimizer::from_json(&json).unwrap(), b);
    let bad = json.replace("\"scale\":0.25", "\"scale\":0.1");
    assert!(bad != json);
    let err = Optimizer::from_json(&bad).unwrap_err().to_string();
    assert!(err.contains("scale"), "{err}");
    for _ in 0..3 {
        let t: Vec<Vec<f64>> = b.sample().unwrap().into_iter().map(|s| s.theta).collect();
        b.update(&t, &boolean_costs(10, 10), None).unwrap();
    }
    assert_eq!(b.exploration_scale(), 1.0);
    assert!(!b.to_json().unwrap().contains("\"scale\""));
}

#[test]
fn the_success_rule_names_its_bad_fields() {
    use pi2grasp::optim::SuccessRule;
    let with = |rule: SuccessRule| OptimizerConfig {
        success_rule: Some(rule),
        ..OptimizerConfig::default()
    };
    let d = SuccessRule::default();
    for (rule, field) in [
        (SuccessRule { target: 1.0, ..d }, "success_rule.target"),
        (SuccessRule { damping: 0.0, ..d }, "success_rule.damping"),
        (
            SuccessRule {
                lower_bound: 0.0,
                ..d
            },
            "success_rule.lower_bound",
        ),
        (
            SuccessRule {
                success_cost: f64::NAN,
                ..d
            },
            "success_rule.success_cost",
        ),
    ] {
        let err = with(rule).check().unwrap_err().to_string();
        assert!(err.contains(field), "{err}");
    }
    let cma = OptimizerConfig {
        rule: UpdateRule::CmaEs,
        ..with(d)
    };
    assert!(cma
        .check()
        .unwrap_err()
        .to_string()
        .contains("success_rule"));
}
