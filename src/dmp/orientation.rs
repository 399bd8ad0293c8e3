//! # Orientations as DMP dimensions
//!
//! A DMP integrates each dimension independently, so an orientation is given to it as three numbers: the
//! **rotation vector relative to a reference orientation**. With `q_ref` the reference (typically the
//! end-effector's start orientation), an orientation `q` is represented by
//!
//! ```text
//! r = log(q_ref⁻¹ · q) ∈ ℝ³      (axis · angle, expressed in the reference frame, angle ∈ [0, π])
//! q = q_ref · exp(r)
//! ```
//!
//! so `r = 0` is the reference itself and small rotations about the reference are nearly linear in `r`. The map
//! is smooth away from 180° relative rotations (where the axis flips), which a grasp approach never reaches
//! when the reference is the start or the pre-shape orientation. Quaternion sign ambiguity is resolved by taking
//! the shortest rotation. [`unwrap_rotation_vectors`] removes axis flips from a sampled sequence before it is
//! used as a demonstration.
//!
//! ## References
//! - A. Ude, B. Nemec, T. Petrič, J. Morimoto. *Orientation in Cartesian space dynamic movement primitives.*
//!   ICRA 2014, pp. 2997–3004 (the quaternion alternative, and why a plain Euler-angle DMP is a poor choice).
//!   doi:10.1109/ICRA.2014.6907291
//! - F. S. Grassia. *Practical parameterization of rotations using the exponential map.* Journal of Graphics
//!   Tools 3(3), 1998. doi:10.1080/10867651.1998.10487493

use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Converts orientations to and from rotation vectors relative to a fixed reference orientation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RelativeOrientation {
    reference: UnitQuaternion<f64>,
}

impl RelativeOrientation {
    /// Rotation vectors will be relative to `reference`.
    pub fn new(reference: UnitQuaternion<f64>) -> Self {
        Self { reference }
    }

    /// Same, from a rotation matrix.
    pub fn from_rotation(reference: &Rotation3<f64>) -> Self {
        Self::new(UnitQuaternion::from_rotation_matrix(reference))
    }

    /// The reference orientation.
    pub fn reference(&self) -> &UnitQuaternion<f64> {
        &self.reference
    }

    /// `r = log(q_ref⁻¹ q)`, the shortest rotation from the reference to `q`, in the reference frame.
    pub fn to_rotation_vector(&self, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        (self.reference.inverse() * q).scaled_axis()
    }

    /// `q = q_ref exp(r)`.
    pub fn to_quaternion(&self, r: &Vector3<f64>) -> UnitQuaternion<f64> {
        self.reference * UnitQuaternion::from_scaled_axis(*r)
    }

    /// [`to_rotation_vector`](Self::to_rotation_vector) for a rotation matrix.
    pub fn rotation_to_vector(&self, m: &Rotation3<f64>) -> Vector3<f64> {
        self.to_rotation_vector(&UnitQuaternion::from_rotation_matrix(m))
    }

    /// [`to_quaternion`](Self::to_quaternion) as a rotation matrix.
    pub fn to_rotation(&self, r: &Vector3<f64>) -> Rotation3<f64> {
        self.to_quaternion(r).to_rotation_matrix()
    }
}

/// Makes a sequence of rotation vectors continuous: where consecutive vectors jump (the axis flipping at an
/// angle of π), the vector is replaced by its equivalent `r (1 − 2π / |r|)` (the same rotation, angle − 2π)
/// when that is closer to its predecessor. Vectors are changed in place.
pub fn unwrap_rotation_vectors(rs: &mut [Vector3<f64>]) {
    for i in 1..rs.len() {
        let prev = rs[i - 1];
        let r = rs[i];
        let angle = r.norm();
        if angle < 1e-12 {
            continue;
        }
        let mut best = r;
        for k in [-1.0f64, 1.0] {
            let cand = r * ((angle + k * 2.0 * std::f64::consts::PI) / angle);
            if (cand - prev).norm() < (best - prev).norm() {
                best = cand;
            }
        }
        rs[i] = best;
    }
}
