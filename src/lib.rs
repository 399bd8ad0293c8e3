//! # pi2grasp
//!
//! A research harness that re-creates *Learning to Grasp under Uncertainty* (Stulp, Theodorou, Buchli,
//! Schaal, ICRA 2011): a simulated Barrett WAM with a BarrettHand learns, with PI², reach-and-grasp motions
//! that succeed although the object's position is only known up to a Gaussian.
//!
//! ## The pipeline, and where each piece lives
//!
//! ```text
//! object (MJCF) ──planner──▶ grasp definition ──minjerk──▶ initial trajectory ──train──▶ Dmp
//! optimizer: θ ──sample K──▶ θ+ε_k ──roll-out (parallel)──▶ outcome_k ──cost──▶ update ──▶ θ'
//! roll-out: Dmp ─integrate─▶ end-effector + hand trajectory ─IK─▶ joint trajectory ─MuJoCo─▶ outcome
//! ```
//!
//! | concern | module |
//! |---|---|
//! | one error type for every refused setting, shared by every layer's checks | [`config`] |
//! | MuJoCo 2.2.2 through FFI (the only `unsafe` code) | [`mujoco`] |
//! | WAM and BarrettHand handles, PD control, inverse kinematics | [`robot`] |
//! | the grasp scene: loading objects and generating scenes, placing the object, reading it relative to the palm | [`scene`] |
//! | Dynamic Movement Primitives and minimum-jerk trajectories (no physics) | [`dmp`] |
//! | PI², PI^BB, CMA-ES, covariance adaptation, the optimisation loop (no physics) | [`optim`] |
//! | the grasp-under-uncertainty task: roll-out, success criteria, uncertainty | [`grasp`] |
//! | pictures: keyframes of a roll-out rendered headless (OSMesa) into labelled filmstrips | [`render`] |
//! | the grasp planner with grasp-wrench-space quality (validates grasps with the task's initial policy) | [`planner`] |
//! | a learning session on disk: configuration, the grasp (planned if needed), checkpoints, curve | [`session`] |
//! | files: atomic writes, bounded reads, NaN-safe JSON, the output-folder lock, the CSV checks | [`report`] |
//! | the paper's statistics and those its data call for (t-tests, correlations, circular, exact tests, Holm) | [`stats`] |
//! | the figures: line plots and the paper's figure types, headless with an embedded font | `charts` |
//! | the paper's figures and tables, one module each (composes the rest) | [`experiments`] |
//!
//! Each module depends only on those above it in this table (the foundations `config`, `dmp`, `optim`,
//! `report`, `stats` and `charts` on none of the simulation modules): `scene` on `mujoco` and `robot`; `grasp` on `scene`; `render` on
//! `grasp`; `planner` on `grasp` and `render` (it draws the grasps it writes); `session` on `planner` (it asks for a grasp when none is given); `experiments` on `session`.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644
//! - E. Theodorou, J. Buchli, S. Schaal. *A generalized path integral control approach to reinforcement
//!   learning.* JMLR 11:3137–3181, 2010.
//! - A. J. Ijspeert, J. Nakanishi, H. Hoffmann, P. Pastor, S. Schaal. *Dynamical movement primitives:
//!   learning attractor models for motor behaviors.* Neural Computation 25(2), 2013. doi:10.1162/NECO_a_00393
#![warn(missing_docs)]

pub(crate) mod charts;
pub mod check;
pub mod config;
pub mod dmp;
pub mod experiments;
pub mod grasp;
pub mod mujoco;
pub mod optim;
pub mod planner;
pub mod render;
pub mod report;
pub mod robot;
pub mod scene;
pub mod session;
pub mod stats;

/// What a program that learns, evaluates and plans needs, in one import (`use pi2grasp::prelude::*`):
/// a [`Session`](session::Session) of a [`LearnConfig`](session::LearnConfig) run in a
/// [`SessionFolder`](session::SessionFolder), a [`GraspPolicy`](grasp::GraspPolicy) and
/// [`evaluate`](grasp::evaluate), the planner ([`plan_object`](planner::plan_object),
/// [`plan_grasps`](planner::plan_grasps) with its [`PlannerConfig`](planner::PlannerConfig)), the
/// uncertainty types and the outcomes. `examples/library.rs` uses it.
pub mod prelude {
    pub use crate::grasp::{
        evaluate, GraspDefinition, GraspOutcome, GraspPolicy, ObjectOffset, PositionDistribution,
        RotatedGaussian, SuccessCriterion, Trial, UncertaintySpec,
    };
    pub use crate::planner::{plan_grasps, plan_object, PlanError, PlannedGrasp, PlannerConfig};
    pub use crate::scene::objects::load_object_scene;
    pub use crate::scene::Scene;
    pub use crate::session::{
        CurveRow, LearnConfig, Session, SessionError, SessionFolder, SessionStart, SessionSummary,
        SetupError, ValidLearnConfig,
    };
}
