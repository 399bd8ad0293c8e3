//! Benchmarks of the learning pipeline's hot paths: integrating the grasp task's 10-D DMP, and one PI² update of
//! its size (K = 20 roll-outs, 100 parameters, 1500 time steps).

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion};
use nalgebra::DVector;
use pi2grasp::dmp::{Dmp, DmpParams, Integrator, ParamSelection, PiecewiseMinJerk};
use pi2grasp::optim::{Cost, Covariance, Optimizer, OptimizerConfig, UpdateRule};

const N_STEPS: usize = 1500;
const DT: f64 = 0.001;

/// A 10-D, 10-basis DMP trained on a two-phase minimum-jerk trajectory of 1.5 s.
fn grasp_like_dmp() -> Dmp {
    let start = DVector::from_column_slice(&[0.4, -0.2, 0.3, 0.0, 0.0, 0.0, 0.0, 0.3, 0.3, 0.3]);
    let pre = DVector::from_column_slice(&[0.6, 0.1, 0.15, 0.1, -0.2, 0.3, 0.0, 0.3, 0.3, 0.3]);
    let grasp = DVector::from_column_slice(&[0.6, 0.1, 0.15, 0.1, -0.2, 0.3, 0.5, 1.4, 1.3, 1.5]);
    let demo = PiecewiseMinJerk::new(vec![start, pre, grasp], vec![0.75, 0.75])
        .and_then(|m| m.sample(DT))
        .expect("valid demonstration");
    Dmp::train(DmpParams::default(), &demo)
        .expect("trainable")
        .0
}

fn integration(c: &mut Criterion) {
    let dmp = grasp_like_dmp();
    for (name, integrator) in [("rk4", Integrator::Rk4), ("euler", Integrator::Euler)] {
        c.bench_function(
            &format!("dmp_integrate_10d_10basis_1500steps_{name}"),
            |b| b.iter(|| black_box(dmp.integrate(DT, N_STEPS, integrator).expect("integrates"))),
        );
    }
}

fn pi2_update(c: &mut Criterion) {
    let dmp = grasp_like_dmp();
    let structure = dmp
        .policy_structure(ParamSelection::Shape, DT, N_STEPS)
        .expect("structure");
    let config = OptimizerConfig {
        rule: UpdateRule::Pi2,
        n_rollouts: 20,
        ..OptimizerConfig::default()
    };
    let cov = Covariance::isotropic(dmp.n_theta(), 5.0).expect("covariance");
    let mut opt = Optimizer::new(config, dmp.theta().to_vec(), cov, 1).expect("optimizer");
    let thetas: Vec<Vec<f64>> = opt.sample().unwrap().into_iter().map(|s| s.theta).collect();
    // Per-time-step costs: squared parameter deviation spread over time, plus a terminal cost.
    let costs: Vec<Cost> = thetas
        .iter()
        .enumerate()
        .map(|(k, t)| {
            let dev: f64 = t
                .iter()
                .zip(dmp.theta())
                .map(|(a, b)| (a - b).powi(2))
                .sum();
            let per_step = (0..N_STEPS)
                .map(|i| dev * (i as f64 / N_STEPS as f64))
                .collect();
            Cost::with_steps(k as f64 * 0.01, per_step)
        })
        .collect();
    c.bench_function("pi2_update_k20_100params_1500steps", |b| {
        b.iter_batched(
            || opt.clone(),
            |mut o| {
                black_box(
                    o.update(&thetas, &costs, Some(&structure))
                        .expect("updates"),
                )
            },
            BatchSize::SmallInput,
        )
    });
    let pibb = OptimizerConfig {
        rule: UpdateRule::PiBB,
        ..config
    };
    let cov = Covariance::isotropic(dmp.n_theta(), 5.0).expect("covariance");
    let opt_bb = Optimizer::new(pibb, dmp.theta().to_vec(), cov, 1).expect("optimizer");
    c.bench_function("pibb_update_k20_100params", |b| {
        b.iter_batched(
            || opt_bb.clone(),
            |mut o| black_box(o.update(&thetas, &costs, None).expect("updates")),
            BatchSize::SmallInput,
        )
    });
}

criterion_group!(benches, integration, pi2_update);
criterion_main!(benches);
