//! CMA-ES (the `cmaes` crate behind our ask/tell optimiser): it solves a badly scaled quadratic through the
//! same runner as PI², starts with the calibrated exploration, resumes bit for bit from a checkpoint, gives
//! the same result with any thread count, and refuses settings that do not apply to it.

use pi2grasp::optim::{
    Cost, Covariance, CovarianceUpdate, Optimizer, OptimizerConfig, RolloutCtx, Runner, StopReason,
    Task, UpdateReport, UpdateRule,
};

/// `Σ_i ((θ_i − 1) / s_i)²` with scales from 1e-3 to 1: a terminal cost only.
struct Scaled {
    scales: Vec<f64>,
}

impl Task for Scaled {
    type Outcome = f64;
    fn rollout(&self, theta: &[f64], _ctx: &RolloutCtx) -> f64 {
        theta
            .iter()
            .zip(&self.scales)
            .map(|(t, s)| ((t - 1.0) / s).powi(2))
            .sum()
    }
    fn cost(&self, o: &f64) -> Cost {
        Cost::terminal(*o)
    }
    fn n_evaluations(&self) -> usize {
        1
    }
}

fn task() -> Scaled {
    Scaled {
        scales: vec![1.0, 0.1, 0.01, 0.001, 0.5, 0.05],
    }
}

fn cmaes_config(k: usize) -> OptimizerConfig {
    OptimizerConfig {
        rule: UpdateRule::CmaEs,
        n_rollouts: k,
        ..OptimizerConfig::default()
    }
}

/// Initial σ per parameter: the task's scales (as the grasp task calibrates them per group).
fn optimizer(seed: u64) -> Optimizer {
    let t = task();
    Optimizer::new(
        cmaes_config(12),
        vec![0.0; t.scales.len()],
        Covariance::from_std_devs(&t.scales).unwrap(),
        seed,
    )
    .unwrap()
}

fn run(opt: Optimizer, updates: usize) -> (Optimizer, Vec<f64>) {
    let t = task();
    let mut costs = Vec::new();
    let mut runner = Runner::new(&t, opt).max_updates(updates).observer(
        |r: &UpdateReport<f64>, _o: &Optimizer| {
            costs.push(r.mean_evaluation_cost());
            Ok(())
        },
    );
    assert_eq!(runner.run().unwrap(), StopReason::MaxUpdates);
    let opt = runner.into_optimizer();
    (opt, costs)
}

#[test]
fn cmaes_solves_a_badly_scaled_quadratic_through_the_runner() {
    let (opt, costs) = run(optimizer(7), 150);
    let (first, last) = (costs[0], *costs.last().unwrap());
    assert!(first > 5.0, "initial cost {first}");
    assert!(last < 1e-3 * first, "cost {first} -> {last}");
    assert_eq!(opt.update_index(), 150);
    assert_eq!(opt.n_rollouts(), 150 * 12);
    // The covariance the runner reports follows the search: it shrank on every parameter.
    let v = opt.covariance().diagonal_entries();
    for (v, s) in v.iter().zip(&task().scales) {
        assert!(*v < s * s, "variance {v} for scale {s}");
    }
}

#[test]
fn cmaes_starts_with_the_given_exploration() {
    let scales = [2.0, 0.01, 0.3];
    let mut o = Optimizer::new(
        cmaes_config(4000),
        vec![1.0, -1.0, 0.5],
        Covariance::from_std_devs(&scales).unwrap(),
        3,
    )
    .unwrap();
    let samples = o.sample().unwrap();
    assert_eq!(samples.len(), 4000);
    for (i, s) in scales.iter().enumerate() {
        let xs: Vec<f64> = samples.iter().map(|x| x.theta[i]).collect();
        let m = xs.iter().sum::<f64>() / xs.len() as f64;
        let sd = (xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (xs.len() - 1) as f64).sqrt();
        let centre = [1.0, -1.0, 0.5][i];
        assert!(
            (m - centre).abs() < 4.0 * s / (4000f64).sqrt(),
            "mean {m} for {centre}"
        );
        assert!((sd / s - 1.0).abs() < 0.06, "sd {sd} for {s}");
    }
    // Asking twice without telling gives the same generation.
    assert_eq!(o.sample().unwrap(), samples);
}

#[test]
fn cmaes_parameters_without_exploration_stay_put() {
    let mut o = Optimizer::new(
        cmaes_config(8),
        vec![0.25, 0.75],
        Covariance::from_std_devs(&[0.0, 1.0]).unwrap(),
        1,
    )
    .unwrap();
    for s in o.sample().unwrap() {
        assert_eq!(s.theta[0], 0.25);
    }
}

#[test]
fn cmaes_checkpoint_resume_is_bit_identical() {
    let (whole, whole_costs) = run(optimizer(11), 40);
    let (half, mut costs) = run(optimizer(11), 17);
    let restored = Optimizer::from_json(&half.to_json().unwrap()).unwrap();
    assert_eq!(restored, half);
    let (resumed, more) = run(restored, 40);
    // Update 17 was evaluated and reported before the checkpoint; the resumed run goes on from 18.
    costs.extend(more);
    assert_eq!(resumed.mean(), whole.mean());
    assert_eq!(costs, whole_costs);
    assert_eq!(resumed.to_json().unwrap(), whole.to_json().unwrap());
}

#[test]
fn cmaes_gives_the_same_result_with_one_or_two_threads() {
    let with = |n: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| run(optimizer(5), 25).0.mean().to_vec())
    };
    assert_eq!(with(1), with(2));
}

#[test]
fn cmaes_refuses_settings_that_do_not_apply_and_edited_checkpoints() {
    let cases: [(OptimizerConfig, &str); 5] = [
        (
            OptimizerConfig {
                n_reuse: 2,
                ..cmaes_config(10)
            },
            "n_reuse",
        ),
        (
            OptimizerConfig {
                control_cost: 0.1,
                ..cmaes_config(10)
            },
            "control_cost",
        ),
        (
            OptimizerConfig {
                mirrored: true,
                ..cmaes_config(10)
            },
            "mirrored",
        ),
        (
            OptimizerConfig {
                covariance: CovarianceUpdate::Decay { factor: 0.9 },
                ..cmaes_config(10)
            },
            "covariance",
        ),
        (cmaes_config(3), "n_rollouts"),
    ];
    for (c, field) in cases {
        let e = c.check().unwrap_err();
        assert_eq!(e.key(), Some(field), "{e}");
        assert!(e.to_string().contains("CMA-ES"), "{e}");
    }
    // A checkpoint whose CMA-ES history disagrees with its update counter is refused.
    let (o, _) = run(optimizer(2), 3);
    let json = o.to_json().unwrap();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let mut edited = v.clone();
    edited["cmaes"]["history"].as_array_mut().unwrap().pop();
    let e = Optimizer::from_json(&edited.to_string()).unwrap_err();
    assert!(e.to_string().contains("cmaes.history"), "{e}");
    let mut missing = v;
    missing.as_object_mut().unwrap().remove("cmaes");
    let e = Optimizer::from_json(&missing.to_string()).unwrap_err();
    assert!(e.to_string().contains("cmaes"), "{e}");
}
