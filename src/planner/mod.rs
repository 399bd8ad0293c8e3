//! # The grasp planner
//!
//! Chooses grasps for an object before learning starts, as GraspIt! does in Stulp et al. (ICRA 2011,
//! Sec. IV and V-E): candidate hand poses around the object are brought into contact, the fingers closed,
//! and the grasps ranked by the quality of the contacts they make.
//!
//! - [`objects`](crate::scene::objects): object files (`models/objects/*.xml` or any path) and the scenes built around them.
//! - [`contacts`]: the kinematic probe that approaches the fixed object and closes the fingers on it.
//! - [`gws`]: the grasp wrench space of a set of frictional point contacts and its
//!   Ferrari–Canny ε and volume qualities (the mathematics, no physics).
//! - [`search`]: the search over approach directions, rolls, spreads and standoffs, the filters (table,
//!   reach, collisions, execution, robustness to small object offsets) and the ranking; [`plan_object`] is
//!   the one-call entry point. Its parts, re-exported there: the settings (`config`), the candidate poses
//!   (`candidates`), the probe phase (`probe`), the vetting in rank order (`vet`), the robustness trials
//!   (`robustness`), the account of rejected candidates (`report`) and the grasp files (`grasp_file`).
//! - `figure`: the drawing of the ranked grasps.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644
//! - A. T. Miller, P. K. Allen. *GraspIt! A versatile simulator for robotic grasping.* IEEE Robotics
//!   & Automation Magazine 11(4):110–122, 2004. doi:10.1109/MRA.2004.1371616
//! - C. Ferrari, J. Canny. *Planning optimal grasps.* ICRA 1992, pp. 2290–2295.
//!   doi:10.1109/ROBOT.1992.219918

mod candidates;
pub mod capture;
mod config;
pub mod contacts;
pub(crate) mod figure;
mod grasp_file;
pub mod gws;
pub mod output;
mod probe;
mod report;
mod robustness;
pub mod search;
pub mod stability;
mod vet;

pub use search::{
    failed_offsets, load_grasps, plan_grasps, plan_grasps_report, plan_object, robustness_fraction,
    robustness_trials, save_grasps, select_rank, PlanReport, PlannedGrasp, PlannerConfig, RankBy,
    Rejection, Rejections, RobustnessTrial,
};

/// Why planning failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// A planner setting is out of range.
    #[error("invalid planner setting: {0}")]
    InvalidConfig(#[from] crate::config::ConfigError),
    /// No candidate passed every filter.
    #[error("no graspable pose found for object '{object}' ({summary});\n{hint}")]
    NoGraspablePose {
        /// The object.
        object: String,
        /// How many candidates each filter rejected.
        summary: String,
        /// What to try.
        hint: String,
        /// Every candidate and why it was rejected (`plan` writes them to `rejections.csv` all the same).
        rejections: Box<search::Rejections>,
    },
    /// A requested rank is not among the planned grasps.
    #[error("rank {rank} requested, but there are {available} planned grasps (ranks start at 1)")]
    NoSuchRank {
        /// The requested rank.
        rank: usize,
        /// How many grasps there are.
        available: usize,
    },
    /// A grasp file is not a list of grasp definitions.
    #[error("{path} is not a grasp list: {message}")]
    BadGraspFile {
        /// The file.
        path: String,
        /// The parser's message.
        message: String,
    },
    /// MuJoCo failed while probing.
    #[error("mujoco: {0}")]
    Mujoco(String),
    /// The object's surface gives the grasp wrench space no torque length.
    #[error("object file {path} is not a pi2grasp object: no torque length: {source}")]
    TorqueLength {
        /// The object file.
        path: String,
        /// Why its surface points give none.
        source: gws::GwsError,
    },
    /// An object or its scene could not be loaded.
    #[error(transparent)]
    Object(#[from] crate::scene::objects::ObjectError),
}

impl From<crate::mujoco::Error> for PlanError {
    fn from(e: crate::mujoco::Error) -> Self {
        PlanError::Mujoco(e.to_string())
    }
}
