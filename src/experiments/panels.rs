//! # Rendered panels of `reproduce`: the initial vs the learned policy at the same off-centre positions
//!
//! Where the paper shows pictures (Fig. 4/5's story: the learned motion pushes the object into the hand;
//! Fig. 7's grasps), `reproduce` draws `panels.png` in the experiment's folder: for each session shown,
//! a row of keyframes (approach, contact, closed, lifted; [`crate::render`]) of its initial policy and one
//! of its learned policy, with the object at the same off-centre positions, on the distribution's major
//! axis at ±1 σ (the far side first: the positions a policy learned under this uncertainty must survive).
//!
//! - Fig. 3: the α = 45° session of the first seed (the first α when 45° is not among them), at +1 σ and
//!   −1 σ: four rows.
//! - Fig. 7: each grasp's session of the first seed at +1 σ: two rows per grasp.
//!
//! A picture that cannot be drawn (no OpenGL context, say) does not discard the experiment's numbers:
//! the failure is logged as a warning and returned as a line for `summary.md`.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644 (Fig. 4, Fig. 7).

use std::path::Path;

use super::sessions::SessionResult;
use crate::grasp::{GraspTask, ObjectOffset, UncertaintySpec};
use crate::mujoco::render::{Camera, Renderer};
use crate::mujoco::ObjType;
use crate::render::{compose, keyframe_times, record, take_tiles, RenderError, Tile};
use crate::scene::Scene;

/// The file the panels are drawn into, in the experiment's folder.
pub const FILE: &str = "panels.png";

/// Size of one frame, px.
pub(crate) const FRAME: (usize, usize) = (320, 240);

/// The camera of the panels: the scene's `grasp_closeup` when it has one, else MuJoCo's free camera
/// looking at the object from the front right.
pub(crate) fn panel_camera(scene: &Scene) -> Camera {
    match scene.model.id(ObjType::Camera, "grasp_closeup") {
        Ok(id) => Camera::Model(id),
        Err(_) => object_camera(scene),
    }
}

/// MuJoCo's free camera looking at the object's nominal centre from 0.8 m, front right and above.
pub(crate) fn object_camera(scene: &Scene) -> Camera {
    let c = scene.object_nominal.translation.vector;
    Camera::Free {
        lookat: [c.x, c.y, c.z],
        distance: 0.8,
        azimuth_deg: 120.0,
        elevation_deg: -25.0,
    }
}

/// The point at `k` σ along the major axis of a session's distribution.
fn on_major_axis(session: &SessionResult, k: f64) -> Result<ObjectOffset, RenderError> {
    let UncertaintySpec::Gaussian {
        alpha_deg,
        sigma_major_cm,
        ..
    } = session.config.uncertainty
    else {
        return Err(RenderError::Draw(format!(
            "the panels show positions along the paper's Gaussian's major axis, but the session's uncertainty \
             is of kind {}",
            session.config.uncertainty.kind()
        )));
    };
    let (s, a) = (k * sigma_major_cm / 100.0, alpha_deg.to_radians());
    Ok(ObjectOffset {
        dx: s * a.cos(),
        dy: s * a.sin(),
        yaw: 0.0,
    })
}

/// One session to show: its label and the multiples of σ along the major axis to show it at.
pub struct Shown<'a> {
    /// Row label prefix (e.g. `α = 45°, seed 1` or `H1`).
    pub label: String,
    /// The session.
    pub session: &'a SessionResult,
    /// Positions, in σ along the major axis.
    pub at_sigma: Vec<f64>,
}

fn rows_of(shown: &Shown) -> Result<Vec<(String, Vec<Tile>)>, RenderError> {
    let s = shown.session;
    let scene = super::sessions::session_scene(&s.config)
        .map_err(|e| RenderError::Draw(format!("the scene of {}: {e}", shown.label)))?;
    let camera = panel_camera(&scene);
    let mut renderer = Renderer::new(scene.model.clone(), FRAME.0, FRAME.1)?;
    let times = keyframe_times(&s.initial.timing, 4).map_err(RenderError::Draw)?;
    let mut rows = Vec::new();
    for &k in &shown.at_sigma {
        let offset = on_major_axis(s, k)?;
        for (name, policy) in [("initial", &s.initial), ("learned", &s.learned)] {
            let dist = crate::grasp::RotatedGaussian::new(0.0, 0.0, 0.0)
                .map_err(|e| RenderError::Draw(e.to_string()))?;
            let task = GraspTask::with_eval_offsets(
                scene.clone(),
                policy.clone(),
                Box::new(dist),
                vec![offset],
            )?;
            let take = record(&task, &policy.params(), &offset, &times);
            let label = format!(
                "{}, {name} policy: object {k:+} σ along the major axis (dx = {:+.1} cm, dy = {:+.1} cm)",
                shown.label,
                offset.dx * 100.0,
                offset.dy * 100.0
            );
            rows.push((label, take_tiles(&scene, &mut renderer, &camera, &take)?));
        }
    }
    Ok(rows)
}

/// Draws `dir/panels.png` of `shown` under `title`; returns the line `summary.md` gets (what was drawn,
/// or why it could not be).
pub fn draw(dir: &Path, title: &str, shown: &[Shown]) -> String {
    let path = dir.join(FILE);
    let drawn = (|| {
        let mut rows = Vec::new();
        for s in shown {
            rows.extend(rows_of(s)?);
        }
        compose(&path, title, &rows)
    })();
    match drawn {
        Ok(()) => format!(
            "`{FILE}`: the initial and the learned policy at the same off-centre positions, rendered \
             (approach, contact, closed, lifted)."
        ),
        Err(e) => {
            tracing::warn!("{FILE} not drawn: {e}");
            format!("`{FILE}` could not be drawn: {e}")
        }
    }
}
