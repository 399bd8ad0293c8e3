//! # Simulation state
//!
//! [`Data`] owns an `mjData` (freed on drop) together with an `Arc` of the [`Model`] it was made for, so it can
//! live in any struct and be handed to another thread. Arrays are exposed as slices whose lengths come from
//! the model's sizes; per-object quantities are read by id (resolve names once with [`Model::id`]).

use std::sync::Arc;

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::error::{guard, Error, Result};
use super::model::Model;
use super::sys;

/// The warnings MuJoCo counts per `mjData` (`mjtWarning`), in its order.
pub const WARNING_NAMES: [&str; 8] = [
    "inertia",
    "contact_full",
    "constraint_full",
    "vgeom_full",
    "bad_qpos",
    "bad_qvel",
    "bad_qacc",
    "bad_ctrl",
];

/// How often each MuJoCo warning fired on one `Data` since the last reset.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Warnings {
    /// Counts indexed like [`WARNING_NAMES`].
    pub counts: [u32; 8],
}

impl Warnings {
    /// The sum of all counts.
    pub fn total(&self) -> u32 {
        self.counts.iter().sum()
    }

    /// Whether any warning fired.
    pub fn any(&self) -> bool {
        self.total() > 0
    }

    /// "name×count" for every warning that fired, comma-separated (empty when none did).
    pub fn describe(&self) -> String {
        WARNING_NAMES
            .iter()
            .zip(self.counts)
            .filter(|(_, c)| *c > 0)
            .map(|(n, c)| format!("{n}x{c}"))
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// One active contact, copied out of `mjData.contact`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// The two geoms in contact.
    pub geom: [usize; 2],
    /// Contact point (midpoint between the surfaces), world frame.
    pub pos: Vector3<f64>,
    /// Contact normal, world frame, pointing from geom\[0\] to geom\[1\].
    pub normal: Vector3<f64>,
    /// Signed distance (negative = penetration).
    pub dist: f64,
    /// Sliding friction coefficient of the contact.
    pub friction: f64,
}

/// An owned simulation state for one [`Model`].
pub struct Data {
    ptr: std::ptr::NonNull<sys::mjData>,
    model: Arc<Model>,
}

// SAFETY: an mjData is only ever touched through &mut self or &self of this owner; moving it between threads
// is MuJoCo's documented pattern (one mjData per thread). It is not Sync: no two threads share one.
unsafe impl Send for Data {}

macro_rules! slice_accessors {
    ($( $(#[$doc:meta])* $name:ident, $name_mut:ident, $field:ident, $len:expr; )*) => {
        $(
            $(#[$doc])*
            pub fn $name(&self) -> &[f64] {
                let len = $len(self.model.as_ref());
                // SAFETY: MuJoCo allocates `len` entries for this array in mj_makeData.
                unsafe { raw_slice(self.raw().$field, len) }
            }
            $(#[$doc])*
            pub fn $name_mut(&mut self) -> &mut [f64] {
                let len = $len(self.model.as_ref());
                // SAFETY: as above, and &mut self gives exclusive access.
                unsafe { raw_slice_mut(self.raw().$field, len) }
            }
        )*
    };
}

unsafe fn raw_slice<'a>(p: *const f64, len: usize) -> &'a [f64] {
    if len == 0 || p.is_null() {
        &[]
    } else {
        // SAFETY: the caller guarantees p points at len valid values.
        unsafe { std::slice::from_raw_parts(p, len) }
    }
}

unsafe fn raw_slice_mut<'a>(p: *mut f64, len: usize) -> &'a mut [f64] {
    if len == 0 || p.is_null() {
        &mut []
    } else {
        // SAFETY: as above, and the caller holds exclusive access.
        unsafe { std::slice::from_raw_parts_mut(p, len) }
    }
}

impl Data {
    /// Allocates a state for `model`, at the model's default configuration.
    pub fn new(model: Arc<Model>) -> Result<Data> {
        // SAFETY: valid model pointer; MuJoCo errors (e.g. out of memory) are trapped by guard.
        let raw = guard(|| unsafe { sys::mj_makeData(model.as_ptr()) })?;
        let ptr = std::ptr::NonNull::new(raw)
            .ok_or_else(|| Error::Mujoco("mj_makeData returned NULL".into()))?;
        Ok(Data { ptr, model })
    }

    /// The model this state belongs to.
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    fn raw(&self) -> &sys::mjData {
        // SAFETY: ptr is valid for the lifetime of self.
        unsafe { self.ptr.as_ref() }
    }

    /// The raw state, for what this wrapper does not cover.
    pub fn ffi(&self) -> &sys::mjData {
        self.raw()
    }

    /// The raw state, mutably.
    pub fn ffi_mut(&mut self) -> &mut sys::mjData {
        // SAFETY: exclusive access through &mut self.
        unsafe { self.ptr.as_mut() }
    }

    fn run(
        &mut self,
        f: unsafe extern "C-unwind" fn(*const sys::mjModel, *mut sys::mjData),
    ) -> Result<()> {
        let m = self.model.as_ptr();
        let d = self.ptr.as_ptr();
        // SAFETY: valid model and data, made for each other.
        let result = guard(|| unsafe { f(m, d) });
        if result.is_err() {
            // A trapped error may leave MuJoCo's stack pointer mid-frame: make the state usable again.
            // SAFETY: as above.
            let _ = guard(|| unsafe { sys::mj_resetData(m, d) });
        }
        result
    }

    /// Advances the simulation by one time step (`mj_step`).
    pub fn step(&mut self) -> Result<()> {
        self.run(sys::mj_step)
    }

    /// The first half of a step: positions and velocities are processed, forces not yet (`mj_step1`).
    ///
    /// Between `step1` and `step2`, `qfrc_bias` and the kinematics are current: the place for a controller.
    pub fn step1(&mut self) -> Result<()> {
        self.run(sys::mj_step1)
    }

    /// The second half of a step (`mj_step2`).
    pub fn step2(&mut self) -> Result<()> {
        self.run(sys::mj_step2)
    }

    /// Inverse dynamics (`mj_inverse`): from `qpos`, `qvel` and `qacc`, the joint forces `qfrc_inverse`
    /// that produce `qacc` (gravity, Coriolis, passive and constraint forces included).
    pub fn inverse(&mut self) -> Result<()> {
        self.run(sys::mj_inverse)
    }

    /// Full forward dynamics without integration (`mj_forward`).
    pub fn forward(&mut self) -> Result<()> {
        self.run(sys::mj_forward)
    }

    /// Forward kinematics plus the centre-of-mass quantities Jacobians need (`mj_kinematics`, `mj_comPos`).
    pub fn kinematics(&mut self) -> Result<()> {
        self.run(sys::mj_kinematics)?;
        self.run(sys::mj_comPos)
    }

    /// Forward kinematics and collision detection only (`mj_kinematics`, `mj_collision`): fills
    /// [`Data::contacts`] for the current positions without computing any force. The cheap query for
    /// "does this configuration touch or penetrate" (contacts are reported down to each pair's margin).
    pub fn collision(&mut self) -> Result<()> {
        self.run(sys::mj_kinematics)?;
        self.run(sys::mj_collision)
    }

    /// Resets to the model's default state (`mj_resetData`); clears the warning counters.
    pub fn reset(&mut self) {
        // SAFETY: valid pointers.
        let (m, d) = (self.model.as_ptr(), self.ptr.as_ptr());
        let _ = guard(|| unsafe { sys::mj_resetData(m, d) });
    }

    /// Resets to keyframe `key` (`mj_resetDataKeyframe`).
    pub fn reset_keyframe(&mut self, key: usize) -> Result<()> {
        if key >= self.model.nkey() {
            return Err(Error::Invalid(format!(
                "keyframe {key} out of range (model has {})",
                self.model.nkey()
            )));
        }
        let (m, d) = (self.model.as_ptr(), self.ptr.as_ptr());
        // SAFETY: valid pointers, key in range.
        guard(|| unsafe { sys::mj_resetDataKeyframe(m, d, key as i32) })
    }

    /// Simulation time in seconds.
    pub fn time(&self) -> f64 {
        self.raw().time
    }

    slice_accessors! {
        /// Joint positions (`nq`).
        qpos, qpos_mut, qpos, Model::nq;
        /// Joint velocities (`nv`).
        qvel, qvel_mut, qvel, Model::nv;
        /// Joint accelerations (`nv`), from the last step.
        qacc, qacc_mut, qacc, Model::nv;
        /// Actuator controls (`nu`).
        ctrl, ctrl_mut, ctrl, Model::nu;
        /// Forces applied in joint space (`nv`).
        qfrc_applied, qfrc_applied_mut, qfrc_applied, Model::nv;
        /// Coriolis, centrifugal and gravity forces (`nv`): the bias a controller compensates.
        qfrc_bias, qfrc_bias_mut, qfrc_bias, Model::nv;
        /// Warm-start accelerations of the constraint solver (`nv`).
        qacc_warmstart, qacc_warmstart_mut, qacc_warmstart, Model::nv;
        /// The joint forces that give `qacc` at the current `qpos`, `qvel` ([`Data::inverse`]) (`nv`).
        qfrc_inverse, qfrc_inverse_mut, qfrc_inverse, Model::nv;
    }

    /// Copies `src` into `qpos` (length-checked).
    pub fn set_qpos(&mut self, src: &[f64]) -> Result<()> {
        let dst = self.qpos_mut();
        if dst.len() != src.len() {
            return Err(Error::SizeMismatch {
                what: "qpos",
                got: src.len(),
                expected: dst.len(),
            });
        }
        dst.copy_from_slice(src);
        Ok(())
    }

    fn vec3(p: *const f64, i: usize) -> Vector3<f64> {
        // SAFETY: callers check i against the model size; arrays hold 3 values per object.
        unsafe { Vector3::new(*p.add(3 * i), *p.add(3 * i + 1), *p.add(3 * i + 2)) }
    }

    fn mat3(p: *const f64, i: usize) -> Matrix3<f64> {
        // SAFETY: callers check i; arrays hold 9 row-major values per object.
        let s = unsafe { std::slice::from_raw_parts(p.add(9 * i), 9) };
        Matrix3::from_row_slice(s)
    }

    fn check(&self, id: usize, n: usize, what: &str) -> usize {
        assert!(id < n, "{what} id {id} out of range ({n})");
        id
    }

    /// A body's position, world frame (valid after kinematics).
    ///
    /// # Panics
    /// If `body` is not a valid id (ids come from [`Model::id`], which checks names).
    pub fn xpos(&self, body: usize) -> Vector3<f64> {
        Self::vec3(
            self.raw().xpos,
            self.check(body, self.model.nbody(), "body"),
        )
    }

    /// A body's orientation, world frame.
    ///
    /// # Panics
    /// If `body` is not a valid id.
    pub fn xquat(&self, body: usize) -> UnitQuaternion<f64> {
        let i = self.check(body, self.model.nbody(), "body");
        // SAFETY: i < nbody, 4 values per body.
        let q = unsafe { std::slice::from_raw_parts(self.raw().xquat.add(4 * i), 4) };
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]))
    }

    /// A body's rotation matrix, world frame.
    ///
    /// # Panics
    /// If `body` is not a valid id.
    pub fn xmat(&self, body: usize) -> Matrix3<f64> {
        Self::mat3(
            self.raw().xmat,
            self.check(body, self.model.nbody(), "body"),
        )
    }

    /// A site's position, world frame.
    ///
    /// # Panics
    /// If `site` is not a valid id.
    pub fn site_xpos(&self, site: usize) -> Vector3<f64> {
        Self::vec3(
            self.raw().site_xpos,
            self.check(site, self.model.nsite(), "site"),
        )
    }

    /// A site's rotation matrix, world frame.
    ///
    /// # Panics
    /// If `site` is not a valid id.
    pub fn site_xmat(&self, site: usize) -> Matrix3<f64> {
        Self::mat3(
            self.raw().site_xmat,
            self.check(site, self.model.nsite(), "site"),
        )
    }

    /// A geom's position, world frame.
    ///
    /// # Panics
    /// If `geom` is not a valid id.
    pub fn geom_xpos(&self, geom: usize) -> Vector3<f64> {
        Self::vec3(
            self.raw().geom_xpos,
            self.check(geom, self.model.ngeom(), "geom"),
        )
    }

    /// A geom's rotation matrix, world frame.
    ///
    /// # Panics
    /// If `geom` is not a valid id.
    pub fn geom_xmat(&self, geom: usize) -> Matrix3<f64> {
        Self::mat3(
            self.raw().geom_xmat,
            self.check(geom, self.model.ngeom(), "geom"),
        )
    }

    /// The translational and rotational Jacobians of a site (each 3 × nv, row-major) into the given buffers.
    /// Needs current kinematics ([`Data::kinematics`]).
    pub fn jac_site(&self, site: usize, jacp: &mut [f64], jacr: &mut [f64]) -> Result<()> {
        let nv = self.model.nv();
        if site >= self.model.nsite() {
            return Err(Error::Invalid(format!("site id {site} out of range")));
        }
        for (buf, what) in [(&*jacp, "jacp"), (&*jacr, "jacr")] {
            if buf.len() != 3 * nv {
                return Err(Error::SizeMismatch {
                    what,
                    got: buf.len(),
                    expected: 3 * nv,
                });
            }
        }
        let (m, d) = (self.model.as_ptr(), self.ptr.as_ptr());
        // SAFETY: buffers have 3·nv entries, site is in range.
        guard(|| unsafe {
            sys::mj_jacSite(m, d, jacp.as_mut_ptr(), jacr.as_mut_ptr(), site as i32)
        })
    }

    /// Number of active contacts.
    pub fn ncon(&self) -> usize {
        self.raw().ncon.max(0) as usize
    }

    /// Active contact `i`.
    pub fn contact(&self, i: usize) -> Option<Contact> {
        if i >= self.ncon() {
            return None;
        }
        // SAFETY: i < ncon ≤ nconmax.
        let c = unsafe { &*self.raw().contact.add(i) };
        Some(Contact {
            geom: [c.geom1.max(0) as usize, c.geom2.max(0) as usize],
            pos: Vector3::new(c.pos[0], c.pos[1], c.pos[2]),
            normal: Vector3::new(c.frame[0], c.frame[1], c.frame[2]),
            dist: c.dist,
            friction: c.friction[0],
        })
    }

    /// All active contacts.
    pub fn contacts(&self) -> impl Iterator<Item = Contact> + '_ {
        (0..self.ncon()).filter_map(|i| self.contact(i))
    }

    /// The 6-D force (normal, tangential; torques) of contact `i` in its contact frame.
    pub fn contact_force(&self, i: usize) -> Option<[f64; 6]> {
        if i >= self.ncon() {
            return None;
        }
        let mut f = [0.0; 6];
        let (m, d) = (self.model.as_ptr(), self.ptr.as_ptr());
        // SAFETY: i < ncon, f holds 6 values.
        guard(|| unsafe { sys::mj_contactForce(m, d, i as i32, f.as_mut_ptr()) }).ok()?;
        Some(f)
    }

    /// The warning counters of this state since the last reset.
    pub fn warnings(&self) -> Warnings {
        let mut counts = [0u32; 8];
        for (c, w) in counts.iter_mut().zip(self.raw().warning.iter()) {
            *c = w.number.max(0) as u32;
        }
        Warnings { counts }
    }

    /// Whether positions and velocities are all finite.
    pub fn state_is_finite(&self) -> bool {
        self.qpos().iter().chain(self.qvel()).all(|v| v.is_finite())
    }

    /// Copies the whole state of `other` (same model) into `self` (`mj_copyData`).
    pub fn copy_from(&mut self, other: &Data) -> Result<()> {
        if !Arc::ptr_eq(&self.model, &other.model) {
            return Err(Error::Invalid(
                "copy_from: the two states belong to different models".into(),
            ));
        }
        let (m, d, s) = (self.model.as_ptr(), self.ptr.as_ptr(), other.ptr.as_ptr());
        // SAFETY: same model, both valid.
        guard(|| unsafe { sys::mj_copyData(d, m, s) }).map(|_| ())
    }
}

impl Drop for Data {
    fn drop(&mut self) {
        // SAFETY: we own the data.
        unsafe { sys::mj_deleteData(self.ptr.as_ptr()) };
    }
}

impl std::fmt::Debug for Data {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Data")
            .field("model", &self.model.source())
            .field("time", &self.time())
            .finish()
    }
}
