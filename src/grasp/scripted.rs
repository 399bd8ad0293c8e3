//! A scripted grasp without learning: reach the grasp pose in a straight line, close the hand, lift, hold.
//! It exercises the whole robot stack (IK, PD + bias control, hand servos, contacts) and is what
//! `pi2grasp bench` times and the foundation's tests check.

use nalgebra::{Isometry3, Translation3, Vector3};

use super::definition::GraspDefinition;
use super::policy::Timing;
use crate::mujoco::Data;
use crate::robot::{ArmController, ArmGains, HandPosture, Ik, IkError, WAM_DOF};
use crate::scene::sim::{run_plan, JointPlan, SimFault};
use crate::scene::Scene;

/// Timing and geometry of the script.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScriptParams {
    /// How far behind the grasp pose (along the palm's approach axis) the reach starts, m.
    pub approach_distance: f64,
    /// Reach duration, s.
    pub reach_time: f64,
    /// Closing duration, s.
    pub close_time: f64,
    /// Lift height, m.
    pub lift_height: f64,
    /// Lift duration, s.
    pub lift_time: f64,
    /// Hold after the lift, s.
    pub hold_time: f64,
    /// Sample period of the joint plan, s.
    pub plan_dt: f64,
}

impl ScriptParams {
    /// The learning task's timing (`timing`): reach in T/2 from the same approach distance, close in T/2,
    /// the same lift; then a 2 s hold, which measures slip in the held grasp.
    pub fn from_timing(timing: &Timing) -> Self {
        ScriptParams {
            approach_distance: timing.approach_distance,
            reach_time: timing.duration / 2.0,
            close_time: timing.duration / 2.0,
            lift_height: timing.lift_height,
            lift_time: timing.lift_time,
            hold_time: 2.0,
            plan_dt: timing.plan_dt,
        }
    }
}

impl Default for ScriptParams {
    /// [`ScriptParams::from_timing`] of the task's default [`Timing`].
    fn default() -> Self {
        ScriptParams::from_timing(&Timing::default())
    }
}

/// What happened.
#[derive(Debug, Clone, PartialEq)]
pub struct ScriptedOutcome {
    /// Object position in the palm frame after closing, m.
    pub object_in_palm_closed: Vector3<f64>,
    /// Distance of that from the grasp's planned relative position, m (the paper's criterion: < 3 mm).
    pub relative_error: f64,
    /// How far the object rose during lift and hold, m.
    pub object_rise: f64,
    /// How far the object moved relative to the palm over the hold, m.
    pub slip_during_hold: f64,
    /// Physics steps simulated.
    pub steps: usize,
}

/// Errors of the script.
#[derive(Debug, thiserror::Error)]
pub enum ScriptError {
    /// A pose of the script is out of the arm's reach.
    #[error("IK failed at plan sample {index}: {source}")]
    Ik {
        /// Sample index.
        index: usize,
        /// The IK error.
        source: IkError,
    },
    /// The simulation faulted.
    #[error(transparent)]
    Sim(#[from] SimFault),
    /// MuJoCo failed outside the loop.
    #[error(transparent)]
    Mujoco(#[from] crate::mujoco::Error),
}

fn minjerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

fn cartesian_segment(
    from: &Isometry3<f64>,
    to: &Isometry3<f64>,
    duration: f64,
    dt: f64,
) -> Vec<Isometry3<f64>> {
    let n = (duration / dt).round().max(1.0) as usize;
    (1..=n)
        .map(|i| {
            let s = minjerk(i as f64 / n as f64);
            from.lerp_slerp(to, s)
        })
        .collect()
}

/// The script turned into joint space: where the arm starts, and the plan it tracks.
#[derive(Debug, Clone)]
pub struct ScriptedPlan {
    /// Arm joint positions at the start of the reach.
    pub start_q: [f64; WAM_DOF],
    /// Reach, close, lift (held after its end).
    pub plan: JointPlan,
    /// Plan samples up to the end of closing.
    pub n_closed: usize,
}

/// Solves the script's end-effector path into a joint plan.
pub fn plan_script(
    scene: &Scene,
    ik: &mut Ik,
    grasp: &GraspDefinition,
    params: &ScriptParams,
) -> Result<ScriptedPlan, ScriptError> {
    let p = params;
    let palm_goal = scene.object_nominal * grasp.palm_in_object.to_isometry();
    let approach = palm_goal.rotation * Vector3::z();
    let palm_start = Translation3::from(-approach * p.approach_distance) * palm_goal;
    let lifted = Translation3::new(0.0, 0.0, p.lift_height) * palm_goal;

    let seed: [f64; WAM_DOF] = ik.posture;
    let start_q = ik
        .solve(&palm_start, &seed)
        .map_err(|source| ScriptError::Ik { index: 0, source })?
        .q;

    let mut poses = vec![palm_start];
    poses.extend(cartesian_segment(
        &palm_start,
        &palm_goal,
        p.reach_time,
        p.plan_dt,
    ));
    let n_reach = poses.len();
    let n_close = (p.close_time / p.plan_dt).round() as usize;
    poses.extend(std::iter::repeat_n(palm_goal, n_close));
    poses.extend(cartesian_segment(
        &palm_goal,
        &lifted,
        p.lift_time,
        p.plan_dt,
    ));
    let arm = ik
        .solve_trajectory(&poses, &start_q)
        .map_err(|(index, source)| ScriptError::Ik { index, source })?;

    let mut hand: Vec<HandPosture> = vec![grasp.preshape; n_reach];
    hand.extend((1..=n_close).map(|i| {
        let s = minjerk(i as f64 / n_close as f64);
        std::array::from_fn(|k| grasp.preshape[k] + s * (grasp.grasp[k] - grasp.preshape[k]))
    }));
    hand.resize(arm.len(), grasp.grasp);
    Ok(ScriptedPlan {
        start_q,
        plan: JointPlan {
            dt: p.plan_dt,
            arm,
            hand,
        },
        n_closed: n_reach + n_close,
    })
}

/// Puts `data` at the script's start: arm at `start_q`, hand in preshape, object at nominal + `offset`.
pub fn setup_script(
    scene: &Scene,
    data: &mut Data,
    grasp: &GraspDefinition,
    plan: &ScriptedPlan,
    offset: [f64; 2],
) -> Result<(), ScriptError> {
    scene.reset(data)?;
    scene.wam.set_q(data, &plan.start_q);
    scene
        .hand
        .set_posture(&scene.model, data, &grasp.preshape)?;
    scene.place_object(data, offset[0], offset[1], 0.0);
    data.forward()?;
    Ok(())
}

/// Runs the script on `data` (reset here) with the object at its nominal pose shifted by `offset` (x, y).
pub fn scripted_grasp(
    scene: &Scene,
    ik: &mut Ik,
    data: &mut Data,
    grasp: &GraspDefinition,
    params: &ScriptParams,
    offset: [f64; 2],
    each_step: impl FnMut(&Data),
) -> Result<ScriptedOutcome, ScriptError> {
    let sp = plan_script(scene, ik, grasp, params)?;
    setup_script(scene, data, grasp, &sp, offset)?;
    execute_script(scene, data, grasp, params, &sp, each_step)
}

/// Simulates a planned script from the state [`setup_script`] left.
pub fn execute_script(
    scene: &Scene,
    data: &mut Data,
    grasp: &GraspDefinition,
    params: &ScriptParams,
    sp: &ScriptedPlan,
    mut each_step: impl FnMut(&Data),
) -> Result<ScriptedOutcome, ScriptError> {
    let p = params;
    let plan = &sp.plan;
    let controller = ArmController::new(ArmGains::default());
    let t_closed = sp.n_closed as f64 * p.plan_dt;
    let mut steps = run_plan(scene, &controller, data, plan, t_closed, &mut each_step)?;
    let object_in_palm_closed = scene.object_in_palm(data);
    let reference = Vector3::from(grasp.object_in_palm);
    let z0 = scene.object_pose(data).translation.z;
    // Continue the same plan (its clock restarts, so shift it) through lift and hold.
    let rest = JointPlan {
        dt: plan.dt,
        arm: plan.arm[sp.n_closed - 1..].to_vec(),
        hand: plan.hand[sp.n_closed - 1..].to_vec(),
    };
    steps += run_plan(scene, &controller, data, &rest, p.lift_time, &mut each_step)?;
    let rel_before_hold = scene.object_in_palm(data);
    let mut hold = rest.clone();
    hold.arm.drain(..hold.arm.len() - 1);
    hold.hand.drain(..hold.hand.len() - 1);
    steps += run_plan(scene, &controller, data, &hold, p.hold_time, &mut each_step)?;
    let rel_after_hold = scene.object_in_palm(data);
    Ok(ScriptedOutcome {
        object_in_palm_closed,
        relative_error: (object_in_palm_closed - reference).norm(),
        object_rise: scene.object_pose(data).translation.z - z0,
        slip_during_hold: (rel_after_hold - rel_before_hold).norm(),
        steps,
    })
}
