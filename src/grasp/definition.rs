//! What a grasp is, for this crate: the hand's pose relative to the object, the preshape and grasp postures,
//! and the object's position in the palm frame that the grasp is meant to achieve (the reference of the
//! paper's 3 mm criterion). The planner (`crate::planner`) produces these; a hand-made power grasp of the
//! cylinder stands in where no plan is given.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::robot::HandPosture;

/// A rigid pose as stored in files: position (m) and unit quaternion `[w, x, y, z]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    /// Position, m.
    pub position: [f64; 3],
    /// Orientation quaternion, scalar first.
    pub quaternion: [f64; 4],
}

impl Pose {
    /// From an isometry.
    pub fn from_isometry(iso: &Isometry3<f64>) -> Pose {
        let q = iso.rotation.coords;
        let t = iso.translation.vector;
        Pose {
            position: [t.x, t.y, t.z],
            quaternion: [q.w, q.x, q.y, q.z],
        }
    }

    /// To an isometry (the quaternion is normalised).
    pub fn to_isometry(&self) -> Isometry3<f64> {
        let [w, x, y, z] = self.quaternion;
        Isometry3::from_parts(
            Translation3::new(self.position[0], self.position[1], self.position[2]),
            UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z)),
        )
    }

    /// Whether every number is finite and the quaternion is not zero.
    pub fn is_valid(&self) -> bool {
        self.position
            .iter()
            .chain(&self.quaternion)
            .all(|v| v.is_finite())
            && self.quaternion.iter().map(|v| v * v).sum::<f64>() > 1e-12
    }
}

/// One grasp of one object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspDefinition {
    /// The object's name (e.g. `cylinder`).
    pub object: String,
    /// Rank among the planner's grasps (1 = best); 0 for a hand-made grasp.
    pub rank: usize,
    /// The palm frame (site `bh_palm`) in the object's frame at the grasp.
    pub palm_in_object: Pose,
    /// Hand posture while reaching.
    pub preshape: HandPosture,
    /// Hand posture commanded to close the grasp.
    pub grasp: HandPosture,
    /// The object's position in the palm frame once the grasp is closed (m): the 3 mm criterion's reference.
    pub object_in_palm: [f64; 3],
    /// Ferrari–Canny ε quality (0 for a hand-made grasp that was not evaluated).
    pub epsilon: f64,
    /// Grasp wrench space volume.
    pub volume: f64,
    /// Number of hand–object contacts at the closed grasp.
    pub contacts: usize,
    /// The planner's robustness check: the fraction of small object offsets (along and across the approach)
    /// at which the initial policy still succeeds by the 3 mm criterion (`crate::planner::search`); absent
    /// for a hand-made grasp or a grasp planned without execution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robustness: Option<f64>,
    /// The object itself (its MJCF text, meshes and digest: [`crate::scene::embedded`]) when it is not a
    /// shipped object, so that the grasp and the policies learned from it run on their own object from any
    /// folder; absent for shipped objects (named by `object`) and in files written before it existed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub object_file: Option<crate::scene::embedded::EmbeddedObject>,
}

impl GraspDefinition {
    /// The scene a policy learned on this grasp runs in (the hand-made cylinder grasp's scene file, else the
    /// scene generated around the grasp's object); with `model`, that file, checked to hold the same object
    /// at the same pose ([`crate::scene::objects::grasp_scene`]).
    pub fn scene(
        &self,
        model: Option<&std::path::Path>,
    ) -> Result<crate::scene::Scene, crate::scene::objects::ObjectError> {
        crate::scene::objects::grasp_scene(
            &self.object,
            self.object_file.as_ref(),
            self.object == "cylinder" && self.rank == 0,
            model,
        )
    }

    /// The identity of the grasp's object (name and digest).
    pub fn object_id(&self) -> crate::scene::objects::ObjectId {
        crate::scene::objects::ObjectId::of(&self.object, self.object_file.as_ref())
    }

    /// A hand-made power grasp at the centre of the upright cylinder (radius 3.5 cm), approached
    /// horizontally along the world x axis, the palm x axis pointing down, so that F1 closes above the centre
    /// and F2 below it while F3 opposes them — the grasp GraspIt! gave the paper (Sec. V-A).
    ///
    /// The palm stops 5 mm short of the surface; closing pulls the cylinder onto the palm. The preshape holds
    /// the fingers 0.3 rad (17°) closed, as a GraspIt! preshape is partly closed: off the joint limit, so
    /// that learning can open the hand as well as close it (the paper's Fig. 5 opens it 31 % wider). Measured
    /// at T = 3 s, initial policy, 100 positions per α ∈ {0, 45, 90, 135}°: flex 0 / 0.3 / 0.5 / 0.7 rad
    /// succeed 0.64/0.70/0.91/0.83, 0.64/0.72/0.93/0.82, 0.64/0.72/0.88/0.83, 0.64/0.70/0.81/0.79; the
    /// planner's own preshape for this grasp (each finger 1 cm clear of the cylinder, flex 1.07 rad)
    /// 0.65/0.51/0.35/0.46, since fingers that close that early catch little across the approach.
    pub fn cylinder_power_grasp() -> GraspDefinition {
        const RADIUS: f64 = 0.035;
        const GAP: f64 = 0.005;
        // Columns: palm x = down (so F1, at palm −x, is the upper finger), palm y = +y, palm z = approach (+x).
        let rot = Rotation3::from_matrix_unchecked(Matrix3::new(
            0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0,
        ));
        let palm = Isometry3::from_parts(
            Translation3::from(Vector3::new(-(RADIUS + GAP), 0.0, 0.0)),
            UnitQuaternion::from_rotation_matrix(&rot),
        );
        GraspDefinition {
            object: "cylinder".into(),
            rank: 0,
            palm_in_object: Pose::from_isometry(&palm),
            preshape: [0.0, 0.3, 0.3, 0.3],
            grasp: [0.0, 2.4, 2.4, 2.4],
            object_in_palm: [0.0, 0.0, RADIUS + 0.001],
            epsilon: 0.0,
            volume: 0.0,
            contacts: 0,
            robustness: None,
            object_file: None,
        }
    }
}
