//! # Pictures of roll-outs: keyframes and filmstrips
//!
//! What a learned policy does is easier seen than read. `keyframes` takes snapshots of the MuJoCo state
//! at chosen times of the real learning roll-out ([`crate::grasp::GraspTask::run_observed`]): approach,
//! contact (the palm at the grasp pose, the fingers starting to close, t = T/2), closed (t = T + the settle,
//! where the paper's 3 mm criterion is read) and lifted (the end of the hold). `filmstrip` draws them with
//! MuJoCo's renderer ([`crate::mujoco::render`], headless through Mesa's OSMesa) into one PNG: a row of
//! frames per roll-out, each labelled with its time, the last with the 3 mm verdict and the error in mm.
//! [`grasps`] draws each planned grasp closed on its object (`plan`'s `grasps_3d.png`). [`animate`] draws a
//! whole roll-out, frame by frame at a fixed rate, as a GIF or MP4 (`render --animate`).
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644 (Fig. 4: the learned motion pushes the object into the hand).

pub mod animate;
pub(crate) mod filmstrip;
pub mod grasps;
pub(crate) mod keyframes;

pub use filmstrip::{
    compose, compose_rgb, draw_filmstrip, picture_size, render_qpos, scene_camera, take_tiles,
    verdict_lines, FfmpegFailure, FilmRow, FilmStyle, GridError, GridLayout, PictureTooLarge,
    RenderError, Tile, Tone, MAX_CAPTION_LINES, MAX_PICTURE_PIXELS, MAX_PICTURE_SIDE,
};
pub use grasps::{draw_grasp_rows, draw_grasps_3d};
pub use keyframes::{keyframe_times, record, KeyTime, Snapshot, Take, MAX_FRAMES};
