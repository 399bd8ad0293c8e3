//! Each planned grasp rendered in 3-D, as the paper's Fig. 7 top row shows its GraspIt! grasps: the arm at
//! the grasp pose, the hand closed on the object at its nominal pose and settled (the state whose object
//! position is the grasp's 3 mm reference, [`closed_grasp_state`]), from two sides.

use std::path::Path;

use super::filmstrip::{compose, RenderError, Tile, Tone};
use crate::grasp::task::closed_grasp_state;
use crate::grasp::GraspDefinition;
use crate::mujoco::render::{Camera, Renderer};
use crate::scene::Scene;

/// Size of one view, px.
pub const VIEW: (usize, usize) = (400, 300);

/// The two views: MuJoCo's free camera on the object's centre from the front right and from the back
/// left (azimuth, elevation in degrees; distance 0.7 m).
const VIEWS: [(f64, f64, &str); 2] = [(120.0, -25.0, "front right"), (-60.0, -25.0, "back left")];

/// Draws `path`: one row per grasp (its rank, ε, volume, robustness, contacts), the closed grasp from two
/// sides. `close_time` is the hand's closing time of the planner's reference (T/2).
pub fn draw_grasps_3d(
    path: &Path,
    title: &str,
    scene: &Scene,
    grasps: &[GraspDefinition],
    close_time: f64,
) -> Result<(), RenderError> {
    let mut renderer = Renderer::new(scene.model.clone(), VIEW.0, VIEW.1)?;
    let c = scene.object_nominal.translation.vector;
    let mut rows = Vec::with_capacity(grasps.len());
    for g in grasps {
        let header = format!(
            "rank {}: ε {:.3}, volume {:.3}, robustness {}, {} contacts",
            g.rank,
            g.epsilon,
            g.volume,
            g.robustness.map_or("–".to_string(), |r| format!("{r:.2}")),
            g.contacts
        );
        let mut data = closed_grasp_state(scene, g, close_time)
            .map_err(|e| RenderError::Draw(format!("closing grasp {}: {e}", g.rank)))?;
        let mut tiles = Vec::with_capacity(VIEWS.len());
        for (azimuth_deg, elevation_deg, side) in VIEWS {
            let camera = Camera::Free {
                lookat: [c.x, c.y, c.z],
                distance: 0.7,
                azimuth_deg,
                elevation_deg,
            };
            let image = renderer.render(&mut data, &camera)?;
            tiles.push(Tile {
                image,
                lines: vec![(format!("grasp {}, {side}", g.rank), Tone::Plain)],
            });
        }
        rows.push((header, tiles));
    }
    compose(path, title, &rows)
}
