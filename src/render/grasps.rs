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

/// The most grasps one picture holds: 50 rows of [`VIEW`] stay under the compositor's 20 000 px limit
/// (tested below), which `plan --top` checks before it plans.
pub const MAX_ROWS: usize = 50;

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
    let rows: Vec<(String, &Scene, &GraspDefinition)> = grasps
        .iter()
        .map(|g| {
            let header = format!(
                "rank {}: ε {:.3}, volume {:.3}, robustness {}, {} contacts",
                g.rank,
                g.epsilon,
                g.volume,
                g.robustness.map_or("–".to_string(), |r| format!("{r:.2}")),
                g.contacts
            );
            (header, scene, g)
        })
        .collect();
    draw_grasp_rows(path, title, &rows, close_time)
}

/// Draws `path`: one row per `(header, scene, grasp)`, each grasp closed on its object in its own scene,
/// from two sides (e.g. one grasp of each of several objects).
pub fn draw_grasp_rows(
    path: &Path,
    title: &str,
    grasps: &[(String, &Scene, &GraspDefinition)],
    close_time: f64,
) -> Result<(), RenderError> {
    let mut rows = Vec::with_capacity(grasps.len());
    // One renderer per model: consecutive rows of the same scene share it.
    let mut current: Option<(&Scene, Renderer)> = None;
    for (header, scene, g) in grasps {
        let fresh = current
            .as_ref()
            .is_none_or(|(s, _)| !std::sync::Arc::ptr_eq(&s.model, &scene.model));
        if fresh {
            current = Some((scene, Renderer::new(scene.model.clone(), VIEW.0, VIEW.1)?));
        }
        let Some((_, renderer)) = current.as_mut() else {
            continue;
        };
        let c = scene.object_nominal.translation.vector;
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
        rows.push((header.clone(), tiles));
    }
    compose(path, title, &rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mujoco::render::Image;

    #[test]
    fn max_rows_of_views_fit_in_one_picture() {
        let tile = || Tile {
            image: Image {
                width: VIEW.0,
                height: VIEW.1,
                rgb: vec![255; VIEW.0 * VIEW.1 * 3],
            },
            lines: vec![("grasp".into(), Tone::Plain)],
        };
        let rows: Vec<(String, Vec<Tile>)> = (0..MAX_ROWS)
            .map(|i| (format!("rank {i}"), vec![tile(), tile()]))
            .collect();
        let dir = std::env::temp_dir().join(format!("pi2grasp-maxrows-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("rows.png");
        compose(&path, "max rows", &rows).unwrap();
        let too_many: Vec<(String, Vec<Tile>)> = (0..MAX_ROWS * 2)
            .map(|i| (format!("rank {i}"), vec![tile(), tile()]))
            .collect();
        assert!(compose(&path, "too many", &too_many).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
