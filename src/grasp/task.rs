//! The roll-out of the grasp-under-uncertainty task (Stulp et al. 2011, Sec. IV–V): shape parameters θ →
//! DMP → palm poses and hand targets → IK → joint plan → MuJoCo, with the object placed at a position drawn
//! from the uncertainty distribution while the robot plans for the mean → outcome → boolean cost.

use std::sync::Mutex;

use nalgebra::{Isometry3, Translation3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::policy::GraspPolicy;
use super::uncertainty::{ObjectOffset, PositionDistribution};
use crate::mujoco::Data;
use crate::optim::{Cost, RolloutCtx, RolloutKind, Task};
use crate::robot::{ArmController, ArmGains, HandPosture, Ik, WAM_DOF};
use crate::scene::sim::{run_plan, JointPlan, SimFault};
use crate::scene::Scene;

/// The paper's success threshold: the object within 3 mm of its planned place in the palm.
pub const SUCCESS_TOLERANCE: f64 = 0.003;

/// After the hand has closed, both the roll-out and the reference hold still this long (s) before the
/// object's place in the palm is read, so that both are read in the same settled state.
pub const SETTLE_TIME: f64 = 0.3;

/// What one roll-out produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspOutcome {
    /// Object offset from its nominal position along x, m.
    pub object_dx: f64,
    /// Object offset along y, m.
    pub object_dy: f64,
    /// The paper's criterion: after closing, the object within 3 mm of its planned place in the palm.
    pub success: bool,
    /// Distance from the planned place in the palm after closing, mm (NaN if the roll-out faulted).
    pub relative_error_mm: f64,
    /// The object stayed in the hand through the lift (rose ≥ 80 % of the lift, moved < 1 cm in the palm).
    pub lift: bool,
    /// Why the roll-out could not be completed (IK failure, MuJoCo error or instability), if it could not.
    pub fault: Option<String>,
}

impl GraspOutcome {
    fn faulted(offset: &ObjectOffset, why: String) -> Self {
        GraspOutcome {
            object_dx: offset.dx,
            object_dy: offset.dy,
            success: false,
            relative_error_mm: f64::NAN,
            lift: false,
            fault: Some(why),
        }
    }
}

struct Workspace {
    data: Data,
    ik: Ik,
}

/// The learning task: a scene, a policy template, an uncertainty model and the session's fixed evaluation
/// positions.
pub struct GraspTask {
    scene: Scene,
    policy: GraspPolicy,
    distribution: Box<dyn PositionDistribution>,
    eval_offsets: Vec<ObjectOffset>,
    reference: Vector3<f64>,
    posture: [f64; WAM_DOF],
    controller: ArmController,
    pool: Mutex<Vec<Workspace>>,
}

/// The stream of the session's evaluation positions (roll-out streams never reach it).
const EVAL_STREAM: u64 = u64::MAX;

impl GraspTask {
    /// A task; the `n_eval` evaluation positions are drawn once from `distribution` with `seed`.
    pub fn new(
        scene: Scene,
        policy: GraspPolicy,
        distribution: Box<dyn PositionDistribution>,
        n_eval: usize,
        seed: u64,
    ) -> crate::mujoco::Result<GraspTask> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(EVAL_STREAM);
        let eval_offsets = (0..n_eval).map(|_| distribution.sample(&mut rng)).collect();
        Self::with_eval_offsets(scene, policy, distribution, eval_offsets)
    }

    /// A task with given evaluation positions.
    pub fn with_eval_offsets(
        scene: Scene,
        policy: GraspPolicy,
        distribution: Box<dyn PositionDistribution>,
        eval_offsets: Vec<ObjectOffset>,
    ) -> crate::mujoco::Result<GraspTask> {
        let posture = scene.reach_posture();
        let reference = Vector3::from(policy.grasp.object_in_palm);
        Ok(GraspTask {
            scene,
            policy,
            distribution,
            eval_offsets,
            reference,
            posture,
            controller: ArmController::new(ArmGains::default()),
            pool: Mutex::new(Vec::new()),
        })
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The policy template (its θ is the initial one).
    pub fn policy(&self) -> &GraspPolicy {
        &self.policy
    }

    /// The session's evaluation positions.
    pub fn eval_offsets(&self) -> &[ObjectOffset] {
        &self.eval_offsets
    }

    fn workspace(&self) -> crate::mujoco::Result<Workspace> {
        if let Some(w) = self.pool.lock().ok().and_then(|mut p| p.pop()) {
            return Ok(w);
        }
        let data = self.scene.new_data()?;
        let ik = self.scene.palm_ik()?;
        Ok(Workspace { data, ik })
    }

    /// Rolls out the policy with shape parameters `theta` with the object at `offset`.
    pub fn run(&self, theta: &[f64], offset: &ObjectOffset) -> GraspOutcome {
        let mut ws = match self.workspace() {
            Ok(w) => w,
            Err(e) => return GraspOutcome::faulted(offset, format!("mujoco: {e}")),
        };
        let out = self
            .run_in(&mut ws, theta, offset, |_| {})
            .unwrap_or_else(|why| GraspOutcome::faulted(offset, why));
        if let Ok(mut p) = self.pool.lock() {
            p.push(ws);
        }
        out
    }

    /// [`GraspTask::run`], calling `observe` with the state after every physics step of the roll-out (its
    /// time runs from 0 at the start of the movement through the lift and hold), e.g. to take keyframes
    /// for a picture (`crate::render`). The learning path passes a closure that does nothing and is
    /// compiled without it.
    pub fn run_observed(
        &self,
        theta: &[f64],
        offset: &ObjectOffset,
        observe: impl FnMut(&Data),
    ) -> GraspOutcome {
        let mut ws = match self.workspace() {
            Ok(w) => w,
            Err(e) => return GraspOutcome::faulted(offset, format!("mujoco: {e}")),
        };
        self.run_in(&mut ws, theta, offset, observe)
            .unwrap_or_else(|why| GraspOutcome::faulted(offset, why))
    }

    /// The joint plan for `theta`: the DMP's movement, a settle of [`SETTLE_TIME`], then a lift, solved by IK
    /// from the arm's posture. Also returns the number of samples before the lift.
    pub fn plan(&self, ik: &mut Ik, theta: &[f64]) -> Result<(JointPlan, usize), String> {
        let t = &self.policy.timing;
        let mv = self.policy.movement(theta)?;
        let last_palm = *mv.palm.last().ok_or("empty movement")?;
        let last_hand: HandPosture = *mv.hand.last().ok_or("empty movement")?;
        let n_lift = (t.lift_time / t.plan_dt).round().max(1.0) as usize;
        let n_settle = (SETTLE_TIME / t.plan_dt).round() as usize;
        let mut palm: Vec<Isometry3<f64>> = mv.palm;
        palm.extend(std::iter::repeat_n(last_palm, n_settle));
        let n_move = palm.len();
        palm.extend((1..=n_lift).map(|i| {
            let s = i as f64 / n_lift as f64;
            let m = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
            Translation3::new(0.0, 0.0, m * t.lift_height) * last_palm
        }));
        let mut hand = mv.hand;
        hand.resize(palm.len(), last_hand);
        let start = ik
            .solve(&palm[0], &self.posture)
            .map_err(|e| format!("ik at start: {e}"))?
            .q;
        let arm = ik
            .solve_trajectory(&palm, &start)
            .map_err(|(i, e)| format!("ik at sample {i}: {e}"))?;
        Ok((
            JointPlan {
                dt: t.plan_dt,
                arm,
                hand,
            },
            n_move,
        ))
    }

    fn run_in(
        &self,
        ws: &mut Workspace,
        theta: &[f64],
        offset: &ObjectOffset,
        mut observe: impl FnMut(&Data),
    ) -> Result<GraspOutcome, String> {
        let t = self.policy.timing;
        let (plan, n_move) = self.plan(&mut ws.ik, theta)?;
        let scene = &self.scene;
        let data = &mut ws.data;
        let sim = |e: SimFault| format!("{e}");
        scene.reset(data).map_err(|e| e.to_string())?;
        scene.wam.set_q(data, &plan.arm[0]);
        scene
            .hand
            .set_posture(&scene.model, data, &plan.hand[0])
            .map_err(|e| e.to_string())?;
        scene.place_object(data, offset.dx, offset.dy, offset.yaw);
        data.forward().map_err(|e| e.to_string())?;
        run_plan(
            scene,
            &self.controller,
            data,
            &plan,
            t.duration + SETTLE_TIME,
            &mut observe,
        )
        .map_err(sim)?;
        let closed = scene.object_in_palm(data);
        let error = (closed - self.reference).norm();
        let z0 = scene.object_pose(data).translation.z;
        let rest = plan.tail(n_move - 1);
        run_plan(
            scene,
            &self.controller,
            data,
            &rest,
            t.lift_time + t.hold_time,
            &mut observe,
        )
        .map_err(sim)?;
        let rise = scene.object_pose(data).translation.z - z0;
        let moved = (scene.object_in_palm(data) - closed).norm();
        Ok(GraspOutcome {
            object_dx: offset.dx,
            object_dy: offset.dy,
            success: error < SUCCESS_TOLERANCE,
            relative_error_mm: error * 1e3,
            lift: rise >= 0.8 * t.lift_height && moved < 0.01,
            fault: None,
        })
    }
}

impl Task for GraspTask {
    type Outcome = GraspOutcome;

    fn rollout(&self, theta: &[f64], ctx: &RolloutCtx) -> GraspOutcome {
        let offset = match ctx.kind {
            RolloutKind::Evaluation => {
                self.eval_offsets[ctx.index % self.eval_offsets.len().max(1)]
            }
            RolloutKind::Exploration | RolloutKind::Reused => {
                self.distribution.sample(&mut ctx.rng())
            }
        };
        self.run(theta, &offset)
    }

    /// The paper's boolean cost: 0 for a successful grasp, 1 otherwise (faulted roll-outs included).
    fn cost(&self, outcome: &GraspOutcome) -> Cost {
        Cost::terminal(if outcome.success { 0.0 } else { 1.0 })
    }

    fn n_evaluations(&self) -> usize {
        self.eval_offsets.len()
    }
}

/// `grasp` with its 3 mm reference (`object_in_palm`) and contact count measured by
/// [`closed_grasp_reference`].
pub fn with_measured_reference(
    scene: &Scene,
    grasp: &super::GraspDefinition,
    close_time: f64,
) -> Result<super::GraspDefinition, String> {
    let (reference, contacts) = closed_grasp_reference(scene, grasp, close_time)?;
    let mut g = grasp.clone();
    g.object_in_palm = reference.into();
    g.contacts = contacts;
    Ok(g)
}

/// The object's place in the palm when the grasp is executed as planned: the arm holds the grasp pose, the
/// object stands at its nominal pose, the hand closes from preshape to grasp posture and settles. This is the
/// reference of the 3 mm criterion ("the actual grasp that GraspIt! computed is achieved", Sec. IV).
pub fn closed_grasp_reference(
    scene: &Scene,
    grasp: &super::GraspDefinition,
    close_time: f64,
) -> Result<(Vector3<f64>, usize), String> {
    let data = closed_grasp_state(scene, grasp, close_time)?;
    let contacts = data
        .contacts()
        .filter(|c| {
            c.geom
                .iter()
                .any(|&g| scene.model.geom_body(g) == Some(scene.object_body))
        })
        .filter(|c| {
            c.geom.iter().any(|&g| {
                let b = scene.model.geom_body(g).unwrap_or(0);
                b != scene.object_body && b != 0
            })
        })
        .count();
    Ok((scene.object_in_palm(&data), contacts))
}

/// The state in which [`closed_grasp_reference`] reads the reference: the arm at the grasp pose, the hand
/// closed on the object at its nominal pose and settled (e.g. to draw the grasp).
pub fn closed_grasp_state(
    scene: &Scene,
    grasp: &super::GraspDefinition,
    close_time: f64,
) -> Result<Data, String> {
    let mut data = scene.new_data().map_err(|e| e.to_string())?;
    let posture = scene.reach_posture();
    let mut ik = scene.palm_ik().map_err(|e| e.to_string())?;
    let goal = scene.object_nominal * grasp.palm_in_object.to_isometry();
    let q = ik
        .solve(&goal, &posture)
        .map_err(|e| format!("grasp pose: {e}"))?
        .q;
    let dt = 0.01;
    let n = (close_time / dt).round().max(1.0) as usize;
    let hand: Vec<HandPosture> = (0..=n)
        .map(|i| {
            let s = i as f64 / n as f64;
            let m = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
            std::array::from_fn(|k| grasp.preshape[k] + m * (grasp.grasp[k] - grasp.preshape[k]))
        })
        .collect();
    let plan = JointPlan {
        dt,
        arm: vec![q; hand.len()],
        hand,
    };
    scene.wam.set_q(&mut data, &q);
    scene
        .hand
        .set_posture(&scene.model, &mut data, &grasp.preshape)
        .map_err(|e| e.to_string())?;
    scene.place_object(&mut data, 0.0, 0.0, 0.0);
    data.forward().map_err(|e| e.to_string())?;
    let controller = ArmController::new(ArmGains::default());
    run_plan(
        scene,
        &controller,
        &mut data,
        &plan,
        close_time + SETTLE_TIME,
        |_| {},
    )
    .map_err(|e| e.to_string())?;
    Ok(data)
}
