//! The roll-out of the grasp-under-uncertainty task (Stulp et al. 2011, Sec. IV–V): shape parameters θ →
//! DMP → palm poses and hand targets → IK → joint plan → MuJoCo, with the object placed at a position drawn
//! from the uncertainty distribution while the robot plans for the mean → outcome → boolean cost.
//!
//! What counts as success is [`SuccessCriterion`]: the paper's 3 mm of the planned pose (`planned`), or
//! the object picked up and held (`pickup`). How much is simulated depends on what the roll-out is for
//! ([`RolloutExtent`]): under `planned` the boolean cost needs only the 3 mm verdict, which is read when the
//! hand has closed and settled, so exploration roll-outs stop there (no lift planned or simulated: their `lift` is not measured, and a fault the lift would have hit
//! is not counted); evaluation roll-outs also lift and hold, for the lift success rate, and end that phase
//! early once the object is clearly out of the hand ([`LIFT_LOST_DISTANCE`]). So the lift success rate of a
//! session (`lift_success_rate` of learning_curve.csv) comes from its evaluation roll-outs only. Under
//! `pickup` every roll-out lifts and holds: the cost sees the lift.
//!
//! The lift rises straight up along a minimum-jerk path, as far as the arm reaches: where the arm's reach
//! ends before the lift's top but above [`LIFT_RISE_SHARE`] of its height, the lift is planned again, in the
//! same time, to the highest height reached (the object's rise then decides the pick-up, as for any lift);
//! where it ends below that share, the lift faults.
//!
//! The lift only decides the lift: when its path cannot be planned (IK) or simulated, the roll-out's
//! `lift` fails and its `fault` says why ([`Fault::Lift`], `lift: …` in files), but the grasp's verdict, read before, stands. So an
//! exploration roll-out and an evaluation roll-out of the same θ and position always agree on the verdict
//! (tests/verdicts.rs), and a grasp near the edge of the arm's workspace is judged as a grasp.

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
use crate::scene::sim::{run_plan, run_plan_until, JointPlan, SimFault};
use crate::scene::Scene;

/// The paper's success threshold: the object within 3 mm of its planned place in the palm.
pub const SUCCESS_TOLERANCE: f64 = 0.003;

/// After the hand has closed, both the roll-out and the reference hold still this long (s) before the
/// object's place in the palm is read, so that both are read in the same settled state.
pub const SETTLE_TIME: f64 = 0.3;

/// During the lift and hold of a [`RolloutExtent::Full`] roll-out, the simulation ends as soon as the
/// object has moved this far (m) from where it was in the palm when the hand had closed: the lift then
/// fails (it needs < 1 cm at the end of the hold), and a grasp that has let go this far does not catch the
/// object again. Three times the 1 cm of the lift criterion; tests/verdicts.rs checks the lift decisions.
pub const LIFT_LOST_DISTANCE: f64 = 0.03;

/// A pick-up rises at least this share of the lift's height (`lift_height`). A lift whose path leaves the
/// arm's reach above this share rises to where the reach ends; below it, the lift faults.
pub const LIFT_RISE_SHARE: f64 = 0.8;

/// The lift's height at sample `i` of `n` as a share of `lift_height` (a minimum-jerk rise; `i = 0` is the
/// pose in which the hand closed).
fn lift_share(i: usize, n: usize) -> f64 {
    let s = i as f64 / n as f64;
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// How often (physics steps) the lift phase checks whether the object is lost.
const LIFT_CHECK_EVERY: usize = 10;

/// What counts as a successful roll-out: what the boolean cost rewards (`success` in a configuration,
/// `learn --success`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SuccessCriterion {
    /// The paper's (Sec. IV): after closing, the object within [`SUCCESS_TOLERANCE`] of its planned place
    /// in the palm. Exploration roll-outs stop at that verdict.
    #[default]
    Planned,
    /// Picked up: the object lifted with the hand (it rises at least 80 % of the lift, `lift_height`, 10 cm
    /// by default) and held, moving less than 1 cm in the palm from where it was when the hand had closed
    /// through the lift and the hold — the criterion of the human grasping experiments the paper cites
    /// (Christopoulos & Schrater 2009). Every roll-out, exploration included, then lifts; a roll-out whose
    /// lift faults (its path cannot be planned or simulated) is never a pick-up. The `lift` columns of the
    /// files hold this verdict whatever the criterion.
    Pickup,
}

impl SuccessCriterion {
    /// Whether this is the paper's criterion (the configuration files leave it out then).
    pub fn is_planned(&self) -> bool {
        *self == SuccessCriterion::Planned
    }

    /// The name a configuration and the command line give it.
    pub fn name(&self) -> &'static str {
        match self {
            SuccessCriterion::Planned => "planned",
            SuccessCriterion::Pickup => "pickup",
        }
    }
}

impl std::fmt::Display for SuccessCriterion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is no [`SuccessCriterion`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown success criterion '{0}': expected planned (the paper's 3 mm of the planned pose) or pickup \
     (lifted 10 cm and held)"
)]
pub struct UnknownCriterion(pub String);

impl std::str::FromStr for SuccessCriterion {
    type Err = UnknownCriterion;

    fn from_str(s: &str) -> Result<Self, UnknownCriterion> {
        match s {
            "planned" => Ok(SuccessCriterion::Planned),
            "pickup" => Ok(SuccessCriterion::Pickup),
            other => Err(UnknownCriterion(other.to_owned())),
        }
    }
}

/// How much of a roll-out is simulated (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RolloutExtent {
    /// Reach, close and settle: up to the 3 mm verdict, all the boolean cost uses (exploration).
    Verdict,
    /// ... then lift and hold, for the lift success (evaluation, `eval`, the planner's check).
    Full,
}

/// Switches for the early ends of a roll-out; [`RolloutOptions::default`] turns them on, and
/// [`RolloutOptions::complete`] turns them off (every roll-out simulated to the end of the hold, as before
/// issue 17), so that a benchmark can time both in one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RolloutOptions {
    /// Exploration roll-outs stop at the verdict ([`RolloutExtent::Verdict`]).
    pub exploration_until_verdict: bool,
    /// The lift phase ends once the object is this far out of its place in the palm (m); `None`: never.
    pub lift_lost_distance: Option<f64>,
}

impl Default for RolloutOptions {
    fn default() -> Self {
        RolloutOptions {
            exploration_until_verdict: true,
            lift_lost_distance: Some(LIFT_LOST_DISTANCE),
        }
    }
}

impl RolloutOptions {
    /// No early end: every roll-out runs reach, close, settle, lift and hold.
    pub fn complete() -> Self {
        RolloutOptions {
            exploration_until_verdict: false,
            lift_lost_distance: None,
        }
    }
}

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
    /// The object stayed in the hand through the lift (rose ≥ 80 % of the lift, moved < 1 cm in the palm);
    /// `false` if the lift was not simulated (see `lift_simulated`).
    pub lift: bool,
    /// Whether the lift was simulated: `false` for roll-outs that stopped at the verdict
    /// ([`RolloutExtent::Verdict`]) or faulted before the lift.
    #[serde(default = "yes")]
    pub lift_simulated: bool,
    /// How far towards a pick-up the lift got, in [0, 1]: the object's rise as a share of the lift (capped
    /// at 1) times how well it stayed in the palm (1 − its move / [`LIFT_LOST_DISTANCE`], floored at 0); 0
    /// when the lift was not simulated or faulted. The graded part of a failure's cost
    /// ([`GraspTask::with_failure_grade`]); not written to files.
    #[serde(skip)]
    pub lift_progress: f64,
    /// Why the roll-out could not be completed (IK failure, MuJoCo error or instability), if it could not.
    /// A [`Fault::Grasp`] fails the grasp (`success` false, error NaN); a [`Fault::Lift`] fails only the
    /// lift and leaves the verdict as it was read.
    pub fault: Option<Fault>,
}

/// Why a roll-out's movement could not be planned or simulated. Its text is what a [`Fault`] records (the
/// CSV `fault` columns): `ik at sample 355: pose unreachable`, `empty movement`, MuJoCo's and the
/// simulation's own messages.
#[derive(Debug, thiserror::Error)]
pub enum RolloutError {
    /// The movement could not be generated from θ (the DMP).
    #[error(transparent)]
    Policy(#[from] super::policy::PolicyError),
    /// The DMP produced no samples.
    #[error("empty movement")]
    EmptyMovement,
    /// The movement's first pose is out of the arm's reach from the reach posture.
    #[error("ik at start: {0}")]
    IkStart(#[source] crate::robot::IkError),
    /// The grasp pose itself is out of the arm's reach (closing the hand at the planned pose).
    #[error("grasp pose: {0}")]
    GraspPose(#[source] crate::robot::IkError),
    /// A pose of the path (the movement, the settle or the lift) is out of reach.
    #[error("ik at sample {sample}: {source}")]
    Ik {
        /// Its sample, counted from the movement's start.
        sample: usize,
        /// Why the solver failed there.
        source: crate::robot::IkError,
    },
    /// MuJoCo refused a call (reset, a posture, forward kinematics).
    #[error(transparent)]
    Mujoco(#[from] crate::mujoco::Error),
    /// The simulation of the plan failed (unstable, a MuJoCo warning).
    #[error(transparent)]
    Sim(#[from] SimFault),
}

/// Why a roll-out could not be completed, and which part of it that fails. In files (the CSV `fault`
/// columns, JSON) it is its text: the reason, prefixed by `lift: ` for a fault in the lift.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "String", from = "String")]
pub enum Fault {
    /// Before the verdict (the reach and close could not be planned or simulated): the grasp fails.
    Grasp(String),
    /// In the lift (its path could not be planned, or its simulation failed): only the lift fails.
    Lift(String),
}

impl Fault {
    const LIFT: &'static str = "lift: ";

    /// Whether the fault is in the lift (the grasp's verdict stands).
    pub fn in_lift(&self) -> bool {
        matches!(self, Fault::Lift(_))
    }

    /// The fault a file's `fault` text names, or `None` for an empty text (no fault).
    pub fn from_text(text: &str) -> Option<Fault> {
        if text.is_empty() {
            None
        } else {
            Some(Fault::from(text.to_owned()))
        }
    }

    /// The text of an outcome's fault as the CSV files hold it (empty: none).
    pub fn text_of(fault: &Option<Fault>) -> String {
        fault.as_ref().map(Fault::to_string).unwrap_or_default()
    }
}

impl std::fmt::Display for Fault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Fault::Grasp(why) => f.write_str(why),
            Fault::Lift(why) => write!(f, "{}{why}", Fault::LIFT),
        }
    }
}

impl From<String> for Fault {
    fn from(text: String) -> Fault {
        match text.strip_prefix(Fault::LIFT) {
            Some(why) => Fault::Lift(why.to_owned()),
            None => Fault::Grasp(text),
        }
    }
}

impl From<Fault> for String {
    fn from(f: Fault) -> String {
        f.to_string()
    }
}

impl GraspOutcome {
    /// Whether the roll-out succeeded by `criterion`.
    pub fn succeeded(&self, criterion: SuccessCriterion) -> bool {
        match criterion {
            SuccessCriterion::Planned => self.success,
            // A lift that faulted is `lift == false` (see `fault`).
            SuccessCriterion::Pickup => self.lift,
        }
    }

    /// How close a failed roll-out came to success by `criterion`, in [0, 1]: under `planned` the 3 mm
    /// threshold over the error (1 at the threshold, ½ at twice it), under `pickup` the lift's progress
    /// ([`GraspOutcome::lift_progress`]); 0 for a faulted grasp.
    pub fn closeness(&self, criterion: SuccessCriterion) -> f64 {
        match criterion {
            SuccessCriterion::Planned if self.relative_error_mm.is_finite() => {
                (SUCCESS_TOLERANCE * 1e3 / self.relative_error_mm.max(1e-9)).min(1.0)
            }
            SuccessCriterion::Planned => 0.0,
            SuccessCriterion::Pickup => self.lift_progress,
        }
    }

    /// Whether the lift faulted (its path could not be planned or simulated): the policy cannot pick the
    /// object up from here.
    pub fn lift_faulted(&self) -> bool {
        self.fault.as_ref().is_some_and(Fault::in_lift)
    }

    fn faulted(offset: &ObjectOffset, why: String) -> Self {
        GraspOutcome {
            object_dx: offset.dx,
            object_dy: offset.dy,
            success: false,
            relative_error_mm: f64::NAN,
            lift: false,
            lift_simulated: false,
            lift_progress: 0.0,
            fault: Some(Fault::Grasp(why)),
        }
    }
}

fn yes() -> bool {
    true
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
    options: RolloutOptions,
    success: SuccessCriterion,
    failure_grade: f64,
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
            options: RolloutOptions::default(),
            success: SuccessCriterion::Planned,
            failure_grade: 0.0,
            pool: Mutex::new(Vec::new()),
        })
    }

    /// The same task with other early-end switches.
    pub fn with_options(mut self, options: RolloutOptions) -> Self {
        self.options = options;
        self
    }

    /// The early-end switches.
    pub fn options(&self) -> RolloutOptions {
        self.options
    }

    /// The same task rewarding `success` (default: the paper's [`SuccessCriterion::Planned`]).
    pub fn with_success(mut self, success: SuccessCriterion) -> Self {
        self.success = success;
        self
    }

    /// What the cost rewards.
    pub fn success(&self) -> SuccessCriterion {
        self.success
    }

    /// The same task with a graded tie-break among failures: a failed roll-out costs `1 − w·q` instead of 1,
    /// with `q` ∈ [0, 1] how close it came ([`GraspOutcome::closeness`]); `w` = 0 is the paper's boolean cost.
    /// With PI²'s normalised costs a small `w` changes little while some roll-outs succeed (their cost 0
    /// still dominates the weights) but orders the roll-outs of an update in which all fail, which the
    /// boolean cost cannot weigh (algorithms.md, "the traps of a boolean cost").
    pub fn with_failure_grade(mut self, w: f64) -> Self {
        self.failure_grade = w;
        self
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

    /// Rolls out the policy with shape parameters `theta` with the object at `offset`: reach, close, settle,
    /// lift and hold ([`RolloutExtent::Full`]).
    pub fn run(&self, theta: &[f64], offset: &ObjectOffset) -> GraspOutcome {
        self.run_with(theta, offset, RolloutExtent::Full)
    }

    /// [`GraspTask::run`], simulated as far as `extent`.
    pub fn run_with(
        &self,
        theta: &[f64],
        offset: &ObjectOffset,
        extent: RolloutExtent,
    ) -> GraspOutcome {
        let mut ws = match self.workspace() {
            Ok(w) => w,
            Err(e) => return GraspOutcome::faulted(offset, format!("mujoco: {e}")),
        };
        let out = self
            .run_in(
                &mut ws,
                theta,
                offset,
                extent,
                self.options.lift_lost_distance,
                |_| {},
            )
            .unwrap_or_else(|why| GraspOutcome::faulted(offset, why.to_string()));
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
        // A picture shows the whole roll-out: the lift is not cut short when the object is lost.
        self.run_in(&mut ws, theta, offset, RolloutExtent::Full, None, observe)
            .unwrap_or_else(|why| GraspOutcome::faulted(offset, why.to_string()))
    }

    /// The joint plan for `theta`: the DMP's movement, a settle of [`SETTLE_TIME`], then a lift, solved by IK
    /// from the arm's posture. Also returns the number of samples before the lift.
    pub fn plan(&self, ik: &mut Ik, theta: &[f64]) -> Result<(JointPlan, usize), RolloutError> {
        self.plan_with(ik, theta, RolloutExtent::Full)
    }

    /// [`GraspTask::plan`]; for [`RolloutExtent::Verdict`] without the lift (the samples before it are the
    /// same: IK runs along the path from the start, and the settle's last sample is the last one the
    /// verdict's simulation reaches). An IK failure anywhere, the lift included, is an error.
    pub fn plan_with(
        &self,
        ik: &mut Ik,
        theta: &[f64],
        extent: RolloutExtent,
    ) -> Result<(JointPlan, usize), RolloutError> {
        match self.plan_parts(ik, theta, extent)? {
            (plan, n_move, None) => Ok((plan, n_move)),
            (_, _, Some(lift_error)) => Err(lift_error),
        }
    }

    /// The plan up to the verdict, and the lift when `extent` asks for it. Fails only when the movement up
    /// to the verdict cannot be planned; an IK failure on the lift's path comes back as its message (third
    /// field), with the plan ending at the verdict, so that a roll-out can still judge the grasp.
    fn plan_parts(
        &self,
        ik: &mut Ik,
        theta: &[f64],
        extent: RolloutExtent,
    ) -> Result<(JointPlan, usize, Option<RolloutError>), RolloutError> {
        let t = &self.policy.timing;
        let mv = self.policy.movement(theta)?;
        let last_palm = *mv.palm.last().ok_or(RolloutError::EmptyMovement)?;
        let last_hand: HandPosture = *mv.hand.last().ok_or(RolloutError::EmptyMovement)?;
        let n_lift = match extent {
            RolloutExtent::Full => (t.lift_time / t.plan_dt).round().max(1.0) as usize,
            RolloutExtent::Verdict => 0,
        };
        let n_settle = (SETTLE_TIME / t.plan_dt).round() as usize;
        let mut palm: Vec<Isometry3<f64>> = mv.palm;
        palm.extend(std::iter::repeat_n(last_palm, n_settle));
        let n_move = palm.len();
        let lift_to = |top: f64| -> Vec<Isometry3<f64>> {
            (1..=n_lift)
                .map(|i| Translation3::new(0.0, 0.0, lift_share(i, n_lift) * top) * last_palm)
                .collect()
        };
        let mut hand = mv.hand;
        hand.resize(n_move + n_lift, last_hand);
        let start = ik
            .solve(&palm[0], &self.posture)
            .map_err(RolloutError::IkStart)?
            .q;
        // Each sample is seeded with the previous solution, so solving the lift after the movement gives
        // the samples one call over the whole path would.
        let mut arm = ik
            .solve_trajectory(&palm, &start)
            .map_err(|(sample, source)| RolloutError::Ik { sample, source })?;
        let last_q = *arm.last().ok_or(RolloutError::EmptyMovement)?;
        // The lift rises as far as the arm reaches: when its path leaves the arm's reach above the pick-up's
        // share of its height, it is planned again, in the same time, to the highest sample reached (a
        // smooth stop there, not a halt mid-rise); below that share the lift faults.
        let lift_error = match ik.solve_reachable_prefix(&lift_to(t.lift_height), &last_q) {
            (lift, None) => {
                arm.extend(lift);
                None
            }
            (_, Some((i, e))) => {
                let reached = lift_share(i, n_lift);
                let lower = (reached >= LIFT_RISE_SHARE)
                    .then(|| {
                        ik.solve_trajectory(&lift_to(reached * t.lift_height), &last_q)
                            .ok()
                    })
                    .flatten();
                match lower {
                    Some(lift) => {
                        arm.extend(lift);
                        None
                    }
                    None => {
                        hand.truncate(n_move);
                        Some(RolloutError::Ik {
                            sample: n_move + i,
                            source: e,
                        })
                    }
                }
            }
        };
        Ok((
            JointPlan {
                dt: t.plan_dt,
                arm,
                hand,
            },
            n_move,
            lift_error,
        ))
    }

    fn run_in(
        &self,
        ws: &mut Workspace,
        theta: &[f64],
        offset: &ObjectOffset,
        extent: RolloutExtent,
        lift_lost: Option<f64>,
        mut observe: impl FnMut(&Data),
    ) -> Result<GraspOutcome, RolloutError> {
        let t = self.policy.timing;
        let (plan, n_move, lift_error) = self.plan_parts(&mut ws.ik, theta, extent)?;
        let scene = &self.scene;
        let data = &mut ws.data;
        scene.reset(data)?;
        scene.wam.set_q(data, &plan.arm[0]);
        scene.hand.set_posture(&scene.model, data, &plan.hand[0])?;
        scene.place_object(data, offset.dx, offset.dy, offset.yaw);
        data.forward()?;
        run_plan(
            scene,
            &self.controller,
            data,
            &plan,
            t.duration + SETTLE_TIME,
            &mut observe,
        )?;
        let closed = scene.object_in_palm(data);
        let error = (closed - self.reference).norm();
        let mut outcome = GraspOutcome {
            object_dx: offset.dx,
            object_dy: offset.dy,
            success: error < SUCCESS_TOLERANCE,
            relative_error_mm: error * 1e3,
            lift: false,
            lift_simulated: false,
            lift_progress: 0.0,
            fault: None,
        };
        if extent == RolloutExtent::Verdict {
            return Ok(outcome);
        }
        // From here on only the lift is decided: a lift that cannot be planned or simulated fails the lift
        // and is reported as the roll-out's fault, but leaves the grasp's verdict as it was read.
        if let Some(why) = lift_error {
            outcome.fault = Some(Fault::Lift(why.to_string()));
            return Ok(outcome);
        }
        let z0 = scene.object_pose(data).translation.z;
        let rest = plan.tail(n_move - 1);
        let lost = lift_lost;
        let mut k = 0usize;
        let ran = run_plan_until(
            scene,
            &self.controller,
            data,
            &rest,
            t.lift_time + t.hold_time,
            |d| {
                observe(d);
                k += 1;
                lost.is_some_and(|far| {
                    k.is_multiple_of(LIFT_CHECK_EVERY)
                        && (scene.object_in_palm(d) - closed).norm() > far
                })
            },
        );
        outcome.lift_simulated = true;
        let ran = match ran {
            Ok(r) => r,
            Err(e) => {
                outcome.fault = Some(Fault::Lift(e.to_string()));
                return Ok(outcome);
            }
        };
        let rise = scene.object_pose(data).translation.z - z0;
        let moved = (scene.object_in_palm(data) - closed).norm();
        outcome.lift = ran.completed && rise >= LIFT_RISE_SHARE * t.lift_height && moved < 0.01;
        outcome.lift_progress = (rise / t.lift_height).clamp(0.0, 1.0)
            * (1.0 - moved / LIFT_LOST_DISTANCE).clamp(0.0, 1.0);
        Ok(outcome)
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
        // Under the pick-up criterion the verdict is read after the hold, so every roll-out lifts.
        let extent = if ctx.is_exploration()
            && self.options.exploration_until_verdict
            && self.success == SuccessCriterion::Planned
        {
            RolloutExtent::Verdict
        } else {
            RolloutExtent::Full
        };
        self.run_with(theta, &offset, extent)
    }

    /// The paper's boolean cost: 0 for a roll-out that succeeds by the task's criterion, 1 otherwise
    /// (faulted roll-outs included).
    fn cost(&self, outcome: &GraspOutcome) -> Cost {
        Cost::terminal(if outcome.succeeded(self.success) {
            0.0
        } else if self.failure_grade > 0.0 {
            1.0 - self.failure_grade * outcome.closeness(self.success)
        } else {
            1.0
        })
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
) -> Result<super::GraspDefinition, RolloutError> {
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
) -> Result<(Vector3<f64>, usize), RolloutError> {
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
) -> Result<Data, RolloutError> {
    let mut data = scene.new_data()?;
    let posture = scene.reach_posture();
    let mut ik = scene.palm_ik()?;
    let goal = scene.object_nominal * grasp.palm_in_object.to_isometry();
    let q = ik
        .solve(&goal, &posture)
        .map_err(RolloutError::GraspPose)?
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
        .set_posture(&scene.model, &mut data, &grasp.preshape)?;
    scene.place_object(&mut data, 0.0, 0.0, 0.0);
    data.forward()?;
    let controller = ArmController::new(ArmGains::default());
    run_plan(
        scene,
        &controller,
        &mut data,
        &plan,
        close_time + SETTLE_TIME,
        |_| {},
    )?;
    Ok(data)
}

#[cfg(test)]
mod tests {
    use super::Fault;

    #[test]
    fn a_fault_is_its_text_in_files_and_the_lift_prefix_names_its_part() {
        for (fault, text) in [
            (Fault::Grasp("ik: no solution".into()), "ik: no solution"),
            (
                Fault::Lift("mujoco: unstable".into()),
                "lift: mujoco: unstable",
            ),
        ] {
            assert_eq!(fault.to_string(), text);
            assert_eq!(Fault::from_text(text), Some(fault.clone()));
            assert_eq!(serde_json::to_string(&fault).unwrap(), format!("{text:?}"));
            assert_eq!(Fault::text_of(&Some(fault)), text);
        }
        assert!(Fault::from_text("lift: x").unwrap().in_lift());
        assert!(!Fault::from_text("lifted: x").unwrap().in_lift());
        assert_eq!(Fault::from_text(""), None);
        assert_eq!(Fault::text_of(&None), "");
    }
}
