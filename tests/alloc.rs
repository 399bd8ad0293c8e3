//! The simulation's hot loop allocates nothing: a counting global allocator (this test crate's, counting
//! only on the thread that asks) around `run_plan` over the reach, the closing and the lift of a learning
//! roll-out, and around the whole physics part of a roll-out stopped at the verdict. (MuJoCo's own memory is
//! allocated by `mj_makeData`, in C, before the loop; `mj_step` works in its preallocated stack.)

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use pi2grasp::grasp::task::RolloutExtent;
use pi2grasp::grasp::GraspPolicy;
use pi2grasp::grasp::{GraspTask, RotatedGaussian};
use pi2grasp::robot::{ArmController, ArmGains};
use pi2grasp::scene::sim::{run_plan, run_plan_until};
use pi2grasp::scene::{models_dir, Scene};

struct Counting;

thread_local! {
    static ON: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; the counters are const-initialised thread-locals without
// destructors, so touching them never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if ON.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if ON.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Allocations (and reallocations) made by `f` on this thread.
fn allocations<R>(f: impl FnOnce() -> R) -> (R, u64) {
    COUNT.with(|c| c.set(0));
    ON.with(|o| o.set(true));
    let r = f();
    ON.with(|o| o.set(false));
    (r, COUNT.with(Cell::get))
}

#[test]
fn counting_allocator_counts() {
    let (v, n) = allocations(|| vec![1u8; 100]);
    assert_eq!((v.len(), n), (100, 1));
}

#[test]
fn the_physics_loop_allocates_nothing() {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/baselines/verdicts_policy_learned.json"),
    )
    .unwrap();
    let policy = GraspPolicy::from_json(&text).unwrap();
    let scene = Scene::load(models_dir().join("scene_cylinder.xml")).unwrap();
    let d = RotatedGaussian::new(0.05, 0.005, 0.7).unwrap();
    let task =
        GraspTask::with_eval_offsets(scene.clone(), policy.clone(), Box::new(d), vec![]).unwrap();
    let mut ik = scene.palm_ik().unwrap();
    let (plan, n_move) = task
        .plan_with(&mut ik, &policy.params(), RolloutExtent::Full)
        .unwrap();
    let lift = plan.tail(n_move - 1);
    let mut data = scene.new_data().unwrap();
    scene.wam.set_q(&mut data, &plan.arm[0]);
    scene
        .hand
        .set_posture(&scene.model, &mut data, &plan.hand[0])
        .unwrap();
    scene.place_object(&mut data, 0.01, 0.01, 0.0);
    data.forward().unwrap();
    let arm = ArmController::new(ArmGains::default());
    let t = policy.timing;
    let (steps, n) =
        allocations(|| run_plan(&scene, &arm, &mut data, &plan, t.duration + 0.3, |_| {}).unwrap());
    assert!(steps > 1000);
    assert_eq!(
        n, 0,
        "reach, close and settle: {n} allocations in {steps} steps"
    );
    assert!(
        data.ncon() >= 4,
        "the hand holds the object: {} contacts",
        data.ncon()
    );
    let closed = scene.object_in_palm(&data);
    let (ran, n) = allocations(|| {
        run_plan_until(
            &scene,
            &arm,
            &mut data,
            &lift,
            t.lift_time + t.hold_time,
            |d| (scene.object_in_palm(d) - closed).norm() > 0.03,
        )
        .unwrap()
    });
    assert!(ran.completed && ran.steps > 150);
    assert_eq!(
        n, 0,
        "lift and hold: {n} allocations in {} steps",
        ran.steps
    );
    // A whole roll-out allocates only for its plan (vectors sized by the movement), not per step.
    let offset = pi2grasp::grasp::ObjectOffset {
        dx: 0.01,
        dy: 0.01,
        yaw: 0.0,
    };
    let theta = policy.params();
    task.run_with(&theta, &offset, RolloutExtent::Verdict);
    let (_, short) = allocations(|| task.run_with(&theta, &offset, RolloutExtent::Verdict));
    let (_, full) = allocations(|| task.run_with(&theta, &offset, RolloutExtent::Full));
    eprintln!("allocations per roll-out: {short} (to the verdict), {full} (full)");
    assert!(short < 100 && full < 100, "{short}, {full}");
}
