//! The verdict check of the performance work (issue 17): a speed-up may change how a roll-out is simulated,
//! never what it decides. Two policies — the paper-default initial policy and the policy learned by the
//! α = 45°, seed 1 session of results/fig3 (both copied to tests/baselines/ so that a re-run of the figure
//! cannot move them) — are rolled out on the same 200 object positions (the paper's distribution, α = 45°,
//! σ 5 × 0.5 cm, drawn with a fixed seed). The committed reference (tests/baselines/verdicts.csv) was written
//! by the code before any speed-up (`PI2GRASP_BLESS=1` rewrites it; only do so for a change that is meant to
//! change verdicts). Each policy must keep ≥ 99 % of its per-position success decisions (3 mm) and lift
//! decisions, and its success and lift rates within one position. Exploration roll-outs stop at the verdict
//! (`RolloutExtent::Verdict`); on every 4th position they must decide exactly as the full roll-out does.

use std::path::{Path, PathBuf};

use pi2grasp::grasp::task::RolloutExtent;
use pi2grasp::grasp::{GraspOutcome, GraspPolicy, GraspTask, ObjectOffset};
use pi2grasp::grasp::{PositionDistribution, RotatedGaussian};
use pi2grasp::scene::{models_dir, Scene};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Positions per policy.
const N_POSITIONS: usize = 200;
/// Seed of the positions.
const SEED: u64 = 17;
/// The policies: a name (the CSV's `policy` column) and their file under tests/baselines/.
const POLICIES: [(&str, &str); 2] = [
    ("initial", "verdicts_policy_initial.json"),
    ("learned", "verdicts_policy_learned.json"),
];
const HEADER: &str = "policy,position,dx,dy,success,relative_error_mm,lift,fault";

fn baselines() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/baselines")
}

/// The 200 object positions.
pub fn positions() -> Vec<ObjectOffset> {
    let d = RotatedGaussian::new(0.05, 0.005, 45f64.to_radians()).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    (0..N_POSITIONS).map(|_| d.sample(&mut rng)).collect()
}

/// The task of a committed policy (no evaluation positions of its own).
pub fn task_of(file: &str) -> GraspTask {
    let text = std::fs::read_to_string(baselines().join(file)).unwrap();
    let policy = GraspPolicy::from_json(&text).unwrap();
    let scene = Scene::load(models_dir().join("scene_cylinder.xml")).unwrap();
    let d = RotatedGaussian::new(0.05, 0.005, 45f64.to_radians()).unwrap();
    GraspTask::with_eval_offsets(scene, policy, Box::new(d), vec![]).unwrap()
}

/// One reference row.
struct Row {
    policy: String,
    position: usize,
    dx: f64,
    dy: f64,
    success: bool,
    error_mm: f64,
    lift: bool,
}

fn csv_row(policy: &str, i: usize, o: &GraspOutcome) -> String {
    format!(
        "{policy},{i},{},{},{},{},{},{}",
        o.object_dx,
        o.object_dy,
        o.success,
        o.relative_error_mm,
        o.lift,
        pi2grasp::grasp::Fault::text_of(&o.fault).replace(',', ";")
    )
}

fn parse(text: &str) -> Vec<Row> {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(HEADER), "verdicts.csv header");
    lines
        .map(|l| {
            let f: Vec<&str> = l.splitn(8, ',').collect();
            Row {
                policy: f[0].into(),
                position: f[1].parse().unwrap(),
                dx: f[2].parse().unwrap(),
                dy: f[3].parse().unwrap(),
                success: f[4].parse().unwrap(),
                error_mm: f[5].parse().unwrap(),
                lift: f[6].parse().unwrap(),
            }
        })
        .collect()
}

/// Full roll-outs (reach, close, settle, lift, hold: what an evaluation runs) of both policies; checks on
/// every 4th position that the roll-out that stops at the verdict (exploration) decides the same.
fn full_rollouts() -> Vec<(&'static str, Vec<GraspOutcome>)> {
    let pos = positions();
    POLICIES
        .iter()
        .map(|&(name, file)| {
            let task = task_of(file);
            let theta = task.policy().params();
            let out: Vec<GraspOutcome> = pos.par_iter().map(|p| task.run(&theta, p)).collect();
            let short: Vec<(usize, GraspOutcome)> = (0..pos.len())
                .into_par_iter()
                .filter(|i| i % 4 == 0)
                .map(|i| (i, task.run_with(&theta, &pos[i], RolloutExtent::Verdict)))
                .collect();
            // A fault in the lift, which the short roll-out never reaches, fails only the full one's lift.
            for (i, s) in &short {
                let o = &out[*i];
                let before_lift =
                    |f: &Option<pi2grasp::grasp::Fault>| f.clone().filter(|f| !f.in_lift());
                assert_eq!(
                    (s.success, s.relative_error_mm.to_bits(), &s.fault),
                    (
                        o.success,
                        o.relative_error_mm.to_bits(),
                        &before_lift(&o.fault)
                    ),
                    "{name} position {i}: the roll-out stopped at the verdict decides otherwise"
                );
                assert!(!s.lift_simulated && !s.lift, "{name} position {i}: no lift");
                assert!(o.lift_simulated || o.fault.is_some());
            }
            (name, out)
        })
        .collect()
}

#[test]
#[ignore = "slow: 400 full roll-outs (~45 s); full suite: scripts/test.sh"]
fn verdicts_match_the_reference() {
    let got = full_rollouts();
    let path = baselines().join("verdicts.csv");
    if std::env::var_os("PI2GRASP_BLESS").is_some() {
        let mut text = String::from(HEADER) + "\n";
        for (name, outs) in &got {
            for (i, o) in outs.iter().enumerate() {
                text += &csv_row(name, i, o);
                text.push('\n');
            }
        }
        std::fs::write(&path, text).unwrap();
    }
    let want = parse(&std::fs::read_to_string(&path).expect("verdicts.csv exists"));
    assert_eq!(want.len(), POLICIES.len() * N_POSITIONS, "reference rows");
    for (name, outs) in &got {
        let refs: Vec<&Row> = want.iter().filter(|r| r.policy == *name).collect();
        assert_eq!(refs.len(), outs.len(), "{name}: rows");
        let (mut same_success, mut same_lift, mut max_err_change) = (0, 0, 0.0f64);
        for (r, o) in refs.iter().zip(outs) {
            assert_eq!(
                (r.dx, r.dy),
                (o.object_dx, o.object_dy),
                "{name} position {}: the positions changed",
                r.position
            );
            same_success += usize::from(r.success == o.success);
            same_lift += usize::from(r.lift == o.lift);
            if r.error_mm.is_finite() && o.relative_error_mm.is_finite() {
                max_err_change = max_err_change.max((r.error_mm - o.relative_error_mm).abs());
            }
        }
        let count = |f: &dyn Fn(usize) -> bool| (0..outs.len()).filter(|&i| f(i)).count() as i64;
        let (s_ref, s_got) = (count(&|i| refs[i].success), count(&|i| outs[i].success));
        let (l_ref, l_got) = (count(&|i| refs[i].lift), count(&|i| outs[i].lift));
        let faults = outs.iter().filter(|o| o.fault.is_some()).count();
        eprintln!(
            "verdicts {name}: success {s_got}/{n} (reference {s_ref}), same decisions {same_success}/{n}; \
             lift {l_got}/{n} (reference {l_ref}), same {same_lift}/{n}; largest change of the error \
             {max_err_change:.1e} mm; {faults} faulted",
            n = outs.len()
        );
        let n = outs.len();
        assert!(
            same_success * 100 >= 99 * n,
            "{name}: only {same_success}/{n} success decisions unchanged"
        );
        assert!(
            same_lift * 100 >= 99 * n,
            "{name}: only {same_lift}/{n} lift decisions unchanged"
        );
        assert!(
            (s_got - s_ref).abs() <= 1,
            "{name}: success on {s_got} positions, reference {s_ref}"
        );
        assert!(
            (l_got - l_ref).abs() <= 1,
            "{name}: lift on {l_got} positions, reference {l_ref}"
        );
    }
}

/// The lift decides only the lift: with a lift of 2 m, which the arm cannot reach, the full roll-out's lift
/// fails with a `lift: ik at sample …` fault, and its verdict and error are bit for bit those of the
/// roll-out that stops at the verdict (and of the full roll-out with the reachable 10 cm lift).
#[test]
fn a_lift_that_cannot_be_planned_fails_only_the_lift() {
    let text = std::fs::read_to_string(baselines().join("verdicts_policy_learned.json")).unwrap();
    let mut policy = GraspPolicy::from_json(&text).unwrap();
    let theta = policy.params();
    let at = ObjectOffset {
        dx: 0.01,
        dy: 0.005,
        yaw: 0.0,
    };
    let reachable = task_of("verdicts_policy_learned.json").run(&theta, &at);
    assert!(reachable.fault.is_none() && reachable.lift, "{reachable:?}");
    policy.timing.lift_height = 2.0;
    let scene = Scene::load(models_dir().join("scene_cylinder.xml")).unwrap();
    let d = RotatedGaussian::new(0.05, 0.005, 45f64.to_radians()).unwrap();
    let task = GraspTask::with_eval_offsets(scene, policy, Box::new(d), vec![]).unwrap();
    let full = task.run(&theta, &at);
    let short = task.run_with(&theta, &at, RolloutExtent::Verdict);
    assert!(
        matches!(&full.fault, Some(pi2grasp::grasp::Fault::Lift(why)) if why.starts_with("ik at sample ")),
        "{full:?}"
    );
    assert!(!full.lift && !full.lift_simulated, "{full:?}");
    for o in [&short, &reachable] {
        assert_eq!(
            (full.success, full.relative_error_mm.to_bits()),
            (o.success, o.relative_error_mm.to_bits()),
            "{full:?} vs {o:?}"
        );
    }
    assert!(full.success, "the learned grasp succeeds here: {full:?}");
}

/// The lift rises as far as the arm reaches: with a lift a little higher than the arm can follow in full but
/// whose reachable part is above the pick-up's share (`LIFT_RISE_SHARE`, 0.8), the lift holds where the reach
/// ends and the object's rise decides (a pick-up, short of the full height); a little higher still, the
/// reachable part falls below that share and the lift faults.
#[test]
fn a_lift_rises_as_far_as_the_arm_reaches() {
    let text = std::fs::read_to_string(baselines().join("verdicts_policy_learned.json")).unwrap();
    let policy = GraspPolicy::from_json(&text).unwrap();
    let theta = policy.params();
    let at = ObjectOffset {
        dx: 0.01,
        dy: 0.005,
        yaw: 0.0,
    };
    let run = |height: f64| {
        // As fast as the 10 cm lift in 0.4 s, so that a higher lift does not shake the object loose.
        let mut p = policy.clone();
        p.timing.lift_time *= height / p.timing.lift_height;
        p.timing.lift_height = height;
        let scene = Scene::load(models_dir().join("scene_cylinder.xml")).unwrap();
        let d = RotatedGaussian::new(0.05, 0.005, 45f64.to_radians()).unwrap();
        GraspTask::with_eval_offsets(scene, p, Box::new(d), vec![])
            .unwrap()
            .run(&theta, &at)
    };
    let faulted = |o: &GraspOutcome| o.fault.as_ref().is_some_and(|f| f.in_lift());
    // The highest lift that does not fault, to 1 mm.
    let (mut lo, mut hi) = (0.1, 2.0);
    assert!(!faulted(&run(lo)), "a 10 cm lift is reachable");
    assert!(faulted(&run(hi)), "a 2 m lift is not");
    while hi - lo > 1e-3 {
        let mid = 0.5 * (lo + hi);
        if faulted(&run(mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    // Just below the highest: the arm stops short of the top (about 0.8 / 0.95 of the height) and holds.
    let capped = run(0.95 * lo);
    eprintln!("highest lift without a fault {lo:.3} m; at 95 % of it: {capped:?}");
    assert!(
        capped.fault.is_none() && capped.lift_simulated,
        "{capped:?}"
    );
    assert!(capped.lift, "held and risen above the share: {capped:?}");
    assert!(
        capped.lift_progress < 0.9,
        "the object rose only as far as the arm reached: {capped:?}"
    );
    // Above it: the reachable part is below the share, the lift faults with the IK's message.
    let short = run(1.05 * hi);
    assert!(
        matches!(&short.fault, Some(pi2grasp::grasp::Fault::Lift(why)) if why.starts_with("ik at sample ")),
        "{short:?}"
    );
    assert!(!short.lift && !short.lift_simulated, "{short:?}");
}
