//! # The grasp scene
//!
//! A loaded scene ([`Scene`]): the WAM + BarrettHand on its pedestal, a table, and one object with a free
//! joint named `object_free` whose body is `object`. It places the object at a sampled position on the table
//! and reads the object's position relative to the palm frame, which is what the paper's success criterion
//! compares (Stulp et al. 2011, Sec. IV: "within 3 mm of the relative position determined by GraspIt!").
//! [`sim`] holds the controlled simulation loop; [`objects`] loads objects and generates the scene around
//! any of them; [`shipped`] the models and experiment files embedded in the binary.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644

pub mod embedded;
pub mod objects;
pub mod shipped;
pub mod sim;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::mujoco::{Data, JointInfo, JointKind, Model, ObjType, Result};
use crate::robot::{Hand, Wam};

/// The shipped `models/` folder, `pi2grasp:models` (embedded in the binary, so it finds its models from any
/// working directory and without the source tree; see [`shipped`]).
pub fn models_dir() -> PathBuf {
    shipped::models_dir()
}

/// A loaded scene with its handles resolved.
#[derive(Clone)]
pub struct Scene {
    /// The compiled model, shared by every `Data` of this scene.
    pub model: Arc<Model>,
    /// The arm.
    pub wam: Wam,
    /// The hand.
    pub hand: Hand,
    /// The object's body.
    pub object_body: usize,
    /// The object's free joint.
    pub object_joint: JointInfo,
    /// The object's resting pose as written in the model (its nominal pose).
    pub object_nominal: Isometry3<f64>,
    /// Keyframe `home`, when the model has one.
    pub home_key: Option<usize>,
}

impl Scene {
    /// Loads a scene MJCF file: a shipped one (`pi2grasp:models/…`, compiled from memory) or one on disk.
    pub fn load(path: impl AsRef<Path>) -> Result<Scene> {
        let path = path.as_ref();
        if shipped::is_shipped(path) {
            Self::from_model(shipped::compile_model(path)?)
        } else {
            // MuJoCo would read a device or a huge file without end: refuse past the model size limit.
            crate::report::check_file_size(path, crate::report::MODEL_LIMIT)
                .map_err(|e| crate::mujoco::Error::Invalid(format!("model: {e}")))?;
            Self::from_model(Model::from_xml_file(path)?)
        }
    }

    /// Resolves the handles of a compiled scene.
    pub fn from_model(model: Model) -> Result<Scene> {
        let wam = Wam::new(&model)?;
        let hand = Hand::new(&model)?;
        let object_body = model.id(ObjType::Body, "object")?;
        let object_joint = model.joint("object_free")?;
        if object_joint.kind != JointKind::Free {
            return Err(crate::mujoco::Error::Invalid(format!(
                "joint object_free in {} must be a free joint",
                model.source()
            )));
        }
        let a = object_joint.qpos_adr;
        let qpos0 = model.qpos0();
        let object_nominal = Isometry3::from_parts(
            Translation3::new(qpos0[a], qpos0[a + 1], qpos0[a + 2]),
            UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                qpos0[a + 3],
                qpos0[a + 4],
                qpos0[a + 5],
                qpos0[a + 6],
            )),
        );
        let home_key = model.id(ObjType::Key, "home").ok();
        Ok(Scene {
            model: Arc::new(model),
            wam,
            hand,
            object_body,
            object_joint,
            object_nominal,
            home_key,
        })
    }

    /// A natural arm posture for reaching the table: the arm joints of keyframe `pregrasp` if the model has
    /// one, else those of the start state. IK seeds from it and its null-space term pulls towards it.
    pub fn reach_posture(&self) -> [f64; crate::robot::WAM_DOF] {
        let key = self.model.id(ObjType::Key, "pregrasp").ok();
        match key.and_then(|k| self.model.key_qpos(k)) {
            Some(q) => std::array::from_fn(|i| q[self.wam.joints[i].qpos_adr]),
            None => std::array::from_fn(|i| self.model.qpos0()[self.wam.joints[i].qpos_adr]),
        }
    }

    /// An IK solver for the palm frame (site `bh_palm`) on its own `Data`, seeded from and pulled towards
    /// [`Scene::reach_posture`].
    pub fn palm_ik(&self) -> Result<crate::robot::Ik> {
        crate::robot::Ik::new(
            self.model.clone(),
            self.wam.clone(),
            self.hand.palm_site,
            self.reach_posture(),
        )
    }

    /// A fresh state: keyframe `home` if there is one, else the model's reference configuration.
    pub fn new_data(&self) -> Result<Data> {
        let mut d = Data::new(self.model.clone())?;
        self.reset(&mut d)?;
        Ok(d)
    }

    /// Resets a state of this scene to its start.
    pub fn reset(&self, data: &mut Data) -> Result<()> {
        match self.home_key {
            Some(k) => data.reset_keyframe(k),
            None => {
                data.reset();
                Ok(())
            }
        }
    }

    /// Moves the object (at rest) to its nominal pose shifted by `dx, dy` on the table and turned by `yaw`.
    pub fn place_object(&self, data: &mut Data, dx: f64, dy: f64, yaw: f64) {
        let a = self.object_joint.qpos_adr;
        let n = &self.object_nominal;
        let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * n.rotation;
        let qpos = data.qpos_mut();
        qpos[a] = n.translation.x + dx;
        qpos[a + 1] = n.translation.y + dy;
        qpos[a + 2] = n.translation.z;
        let c = rot.coords; // (i, j, k, w)
        qpos[a + 3] = c.w;
        qpos[a + 4] = c.x;
        qpos[a + 5] = c.y;
        qpos[a + 6] = c.z;
        let d = self.object_joint.dof_adr;
        data.qvel_mut()[d..d + 6].fill(0.0);
    }

    /// The object body's pose, world frame (valid after kinematics).
    pub fn object_pose(&self, data: &Data) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(data.xpos(self.object_body)),
            data.xquat(self.object_body),
        )
    }

    /// The palm frame (site `bh_palm`), world frame.
    pub fn palm_pose(&self, data: &Data) -> Isometry3<f64> {
        let r = Rotation3::from_matrix_unchecked(data.site_xmat(self.hand.palm_site));
        Isometry3::from_parts(
            Translation3::from(data.site_xpos(self.hand.palm_site)),
            UnitQuaternion::from_rotation_matrix(&r),
        )
    }

    /// The object's position expressed in the palm frame: the quantity of the paper's 3 mm criterion.
    pub fn object_in_palm(&self, data: &Data) -> Vector3<f64> {
        self.palm_pose(data)
            .inverse_transform_point(&self.object_pose(data).translation.vector.into())
            .coords
    }
}
