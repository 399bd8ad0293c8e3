//! The pick-up criterion (issue 36): a roll-out succeeds by `pickup` when the object is lifted with the hand
//! and held, never when the lift faults; a `pickup` session's cost is that verdict, its exploration
//! roll-outs lift; `learn` says so at start-up, and warns when the final policy's lift faults.

use pi2grasp::grasp::task::RolloutExtent;
use pi2grasp::grasp::{GraspTask, ObjectOffset, SuccessCriterion};
use pi2grasp::optim::Task;
use pi2grasp::session::LearnConfig;

use super::common::{pi2grasp, run_session_in_pool};
use super::verdicts::task_of;

fn at(dx: f64, dy: f64) -> ObjectOffset {
    ObjectOffset { dx, dy, yaw: 0.0 }
}

/// The paper-default initial policy of the cylinder, rewarding `success`.
fn cylinder(success: SuccessCriterion) -> GraspTask {
    task_of("verdicts_policy_initial.json").with_success(success)
}

#[test]
fn a_lifted_and_held_grasp_is_a_pickup_and_a_missed_or_unlifted_one_is_not() {
    let task = cylinder(SuccessCriterion::Pickup);
    let theta = task.policy().params();
    // At its nominal place the cylinder is grasped, lifted 10 cm and held: both verdicts, cost 0.
    let held = task.run(&theta, &at(0.0, 0.0));
    assert!(held.success && held.lift && held.lift_simulated, "{held:?}");
    assert!(held.succeeded(SuccessCriterion::Pickup));
    assert_eq!(task.cost(&held).total(), 0.0);
    // 20 cm off to the side the hand closes beside it: no pick-up, cost 1.
    let missed = task.run(&theta, &at(0.0, 0.2));
    assert!(
        !missed.lift && !missed.succeeded(SuccessCriterion::Pickup),
        "{missed:?}"
    );
    assert_eq!(task.cost(&missed).total(), 1.0);
    // A roll-out that stopped at the 3 mm verdict has not lifted: it is a planned success, never a pick-up.
    let verdict = task.run_with(&theta, &at(0.0, 0.0), RolloutExtent::Verdict);
    assert!(verdict.success && !verdict.lift_simulated, "{verdict:?}");
    assert!(verdict.succeeded(SuccessCriterion::Planned));
    assert!(!verdict.succeeded(SuccessCriterion::Pickup));
    // The paper's criterion is unchanged: the same held grasp costs 0 there too.
    assert_eq!(cylinder(SuccessCriterion::Planned).cost(&held).total(), 0.0);
}

#[test]
fn a_lift_that_faults_is_never_a_pickup() {
    // A 50 cm lift leaves the arm's reach: the lift faults, the grasp's 3 mm verdict stands.
    let mut c = LearnConfig::default();
    c.timing.lift_height = 0.5;
    let scene = pi2grasp::session::load_scene(&c).unwrap();
    let policy = pi2grasp::session::initial_policy(&c, &scene).unwrap();
    let task = GraspTask::with_eval_offsets(
        scene,
        policy.clone(),
        c.position_distribution().unwrap(),
        vec![],
    )
    .unwrap()
    .with_success(SuccessCriterion::Pickup);
    let out = task.run(&policy.params(), &at(0.0, 0.0));
    assert!(out.lift_faulted() && out.success && !out.lift, "{out:?}");
    assert_eq!(task.cost(&out).total(), 1.0);
}

#[test]
fn a_pickup_session_costs_its_exploration_by_the_lift() {
    let tmp = tempfile::tempdir().unwrap();
    let c = LearnConfig {
        updates: 1,
        rollouts: 4,
        eval_positions: 2,
        success: SuccessCriterion::Pickup,
        ..LearnConfig::default()
    };
    run_session_in_pool(&c, tmp.path(), false, 2);
    let config = std::fs::read_to_string(tmp.path().join("config.resolved.toml")).unwrap();
    assert!(config.contains("success = \"pickup\""), "{config}");
    // Every exploration roll-out's cost is 0 exactly when it was a pick-up; the evaluation's lift rate is the
    // curve's.
    let rows = pi2grasp::session::rollouts::read(tmp.path(), 1).unwrap();
    let explored: Vec<_> = rows
        .iter()
        .filter(|r| r.kind == pi2grasp::optim::RolloutKind::Exploration)
        .collect();
    assert_eq!(explored.len(), 4);
    let evaluation = std::fs::read_to_string(tmp.path().join("evaluation.csv")).unwrap();
    assert!(evaluation.lines().count() == 5, "{evaluation}");
    // Re-running the roll-outs' positions with the policy's θ is not needed: the cost column must be
    // boolean and, under pick-up, agree with a full roll-out at the same θ and position.
    let scene = pi2grasp::session::load_scene(&c).unwrap();
    let policy = pi2grasp::session::initial_policy(&c, &scene).unwrap();
    let task =
        GraspTask::with_eval_offsets(scene, policy, c.position_distribution().unwrap(), vec![])
            .unwrap();
    for r in explored {
        let o = task.run(&r.theta().unwrap(), &at(r.object_dx, r.object_dy));
        assert_eq!(r.cost, if o.lift { 0.0 } else { 1.0 }, "{r:?} {o:?}");
    }
}

#[test]
fn learn_says_which_criterion_and_warns_when_the_final_lift_faults() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("lift.toml");
    std::fs::write(&cfg, "[timing]\nlift_height = 0.5\n").unwrap();
    let out = tmp.path().join("s");
    let (code, text) = pi2grasp(&[
        "learn",
        "--config",
        cfg.to_str().unwrap(),
        "--updates",
        "1",
        "--rollouts",
        "2",
        "--eval-positions",
        "3",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
    // The cylinder keeps the paper's criterion unless told.
    assert!(
        text.contains("success planned (3 mm of the planned pose)"),
        "{text}"
    );
    assert!(
        text.contains("warning: the final policy's lift faults on 3 of its 3"),
        "{text}"
    );
    let curve = std::fs::read_to_string(out.join("learning_curve.csv")).unwrap();
    let header = curve.lines().next().unwrap();
    assert!(header.ends_with(",lift_faults"), "{curve}");
    assert!(curve.lines().skip(1).all(|l| l.ends_with(",3")), "{curve}");
    // A session without lift faults keeps the columns it always had.
    let plain = tmp.path().join("plain");
    // A one-update pickup session of the cylinder into `out`, with `extra` options.
    let short_pickup = |out: &std::path::Path, extra: &[&str]| {
        let mut args = vec![
            "learn",
            "--updates",
            "1",
            "--rollouts",
            "2",
            "--eval-positions",
            "2",
            "--success",
            "pickup",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        pi2grasp(&args)
    };
    let (code, text) = short_pickup(&plain, &[]);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("success pickup (lifted and held)"), "{text}");
    // Under pickup without --config, exploration follows the success rule, recorded in the session.
    assert!(
        text.contains("exploration shrinks while fewer than 50 % of its roll-outs succeed"),
        "{text}"
    );
    let resolved = std::fs::read_to_string(plain.join("config.resolved.toml")).unwrap();
    assert!(
        resolved.contains("[optimizer.success_rule]\ntarget = 0.5\n"),
        "{resolved}"
    );
    let curve = std::fs::read_to_string(plain.join("learning_curve.csv")).unwrap();
    assert!(!curve.contains("lift_faults"), "{curve}");
    // --no-success-rule turns it off.
    let off = tmp.path().join("off");
    let (code, text) = short_pickup(&off, &["--no-success-rule"]);
    assert_eq!(code, 0, "{text}");
    assert!(!text.contains("success rule"), "{text}");
    let resolved = std::fs::read_to_string(off.join("config.resolved.toml")).unwrap();
    assert!(!resolved.contains("success_rule"), "{resolved}");
    let (code, text) = pi2grasp(&[
        "learn",
        "--success",
        "held",
        "--out",
        plain.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{text}");
    assert!(text.contains("unknown success criterion 'held'"), "{text}");
}

#[test]
#[ignore = "slow: plans the box twice with the capture check; full suite: scripts/test.sh"]
fn plan_ranks_by_capture_and_reports_it_per_grasp() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = |out: &str, threads: &str| {
        let dir = tmp.path().join(out);
        let mut c = std::process::Command::new(super::common::BIN);
        c.args([
            "plan",
            "--object",
            "box",
            "--top",
            "2",
            "--rank-by",
            "capture",
            "--capture-trials",
            "6",
            "--azimuth-deg",
            "20,40",
            "--elevation-deg",
            "0,0",
            "--out",
            dir.to_str().unwrap(),
        ])
        .env("RAYON_NUM_THREADS", threads);
        let o = c.output().unwrap();
        let text =
            String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{text}");
        (
            std::fs::read_to_string(dir.join("grasps.csv")).unwrap(),
            text,
        )
    };
    let (csv, text) = plan("a", "2");
    assert!(text.contains("capture "), "{text}");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rate = header.iter().position(|h| *h == "capture_rate").unwrap();
    let trials = header.iter().position(|h| *h == "capture_trials").unwrap();
    let rates: Vec<f64> = lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f[trials], "6", "{l}");
            f[rate].parse().unwrap()
        })
        .collect();
    assert!(
        !rates.is_empty() && rates.iter().all(|r| (0.0..=1.0).contains(r)),
        "{csv}"
    );
    // Ranked by capture first.
    assert!(rates.windows(2).all(|w| w[0] >= w[1]), "{csv}");
    // Its own deterministic stream: the same file whatever the thread count.
    assert_eq!(plan("b", "1").0, csv);
}

#[test]
fn a_plan_that_accepts_nothing_still_writes_its_rejections() {
    // A 1 cm plate: every candidate puts the hand below the table or finds no force closure.
    let tmp = tempfile::tempdir().unwrap();
    let object = tmp.path().join("plate.xml");
    std::fs::write(
        &object,
        r#"<mujoco>
  <geom name="object_geom" type="box" size="0.08 0.08 0.005" mass="0.3" condim="3"
        friction="0.4 0.005 0.0001" contype="8" conaffinity="16"/>
  <site name="object_centre" pos="0 0 0" size="0.005"/>
</mujoco>"#,
    )
    .unwrap();
    let out = tmp.path().join("plan");
    let (code, text) = pi2grasp(&[
        "plan",
        "--object",
        object.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("no graspable pose found for object 'plate'"),
        "{text}"
    );
    assert!(text.contains("rejections.csv"), "{text}");
    // The hint follows from where most candidates died.
    assert!(text.contains("below the table"), "{text}");
    let rejections = std::fs::read_to_string(out.join("rejections.csv")).unwrap();
    let candidates: usize = text
        .split(" candidates; rejected")
        .next()
        .and_then(|head| head.rsplit('(').next())
        .and_then(|n| n.trim().parse().ok())
        .unwrap();
    assert_eq!(rejections.lines().count(), candidates + 1, "{text}");
    assert!(!out.join("grasps.csv").exists());
}
