//! # An owned MuJoCo model
//!
//! [`Model`] owns an `mjModel` (freed on drop), is loaded from an MJCF file or string, and exposes the sizes,
//! name → id look-ups and per-object arrays the rest of the crate needs as length-checked slices.

use std::ffi::{c_char, c_int, CStr, CString};
use std::path::Path;
use std::ptr::NonNull;

use super::error::{guard, init, Error, Result};
use super::sys;
use super::vfs::Vfs;

/// The kinds of named model objects the crate looks up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObjType {
    /// A body.
    Body,
    /// A joint.
    Joint,
    /// A geom.
    Geom,
    /// A site.
    Site,
    /// An actuator.
    Actuator,
    /// A keyframe.
    Key,
    /// An equality constraint.
    Equality,
    /// A camera.
    Camera,
}

impl ObjType {
    fn raw(self) -> c_int {
        (match self {
            ObjType::Body => sys::mjtObj__mjOBJ_BODY,
            ObjType::Joint => sys::mjtObj__mjOBJ_JOINT,
            ObjType::Geom => sys::mjtObj__mjOBJ_GEOM,
            ObjType::Site => sys::mjtObj__mjOBJ_SITE,
            ObjType::Actuator => sys::mjtObj__mjOBJ_ACTUATOR,
            ObjType::Key => sys::mjtObj__mjOBJ_KEY,
            ObjType::Equality => sys::mjtObj__mjOBJ_EQUALITY,
            ObjType::Camera => sys::mjtObj__mjOBJ_CAMERA,
        }) as c_int
    }

    /// The lower-case name used in messages.
    pub fn label(self) -> &'static str {
        match self {
            ObjType::Body => "body",
            ObjType::Joint => "joint",
            ObjType::Geom => "geom",
            ObjType::Site => "site",
            ObjType::Actuator => "actuator",
            ObjType::Key => "keyframe",
            ObjType::Equality => "equality",
            ObjType::Camera => "camera",
        }
    }
}

/// The kind of a joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// 7 qpos (position + quaternion), 6 dofs.
    Free,
    /// 4 qpos (quaternion), 3 dofs.
    Ball,
    /// 1 qpos, 1 dof: translation.
    Slide,
    /// 1 qpos, 1 dof: rotation.
    Hinge,
}

/// A joint's id and where its coordinates live, resolved once by name.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointInfo {
    /// Joint id.
    pub id: usize,
    /// Index of its first coordinate in `qpos`.
    pub qpos_adr: usize,
    /// Index of its first degree of freedom in `qvel`.
    pub dof_adr: usize,
    /// Its kind.
    pub kind: JointKind,
    /// Its range, when limited.
    pub range: Option<[f64; 2]>,
}

/// The shape of a geom (MuJoCo's `mjtGeom`), with the meaning of its `size` entries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GeomKind {
    /// Infinite plane (size: half-extents of the rendered rectangle, grid spacing).
    Plane,
    /// Height field.
    HeightField,
    /// Sphere (size\[0\] radius).
    Sphere,
    /// Capsule along local z (size\[0\] radius, size\[1\] half-length of the cylinder part).
    Capsule,
    /// Ellipsoid (size: semi-axes).
    Ellipsoid,
    /// Cylinder along local z (size\[0\] radius, size\[1\] half-height).
    Cylinder,
    /// Box (size: half-extents).
    Box,
    /// Mesh.
    Mesh,
    /// Anything else (decor types).
    Other,
}

/// An owned, compiled MuJoCo model.
pub struct Model {
    ptr: NonNull<sys::mjModel>,
    source: String,
}

// SAFETY: MuJoCo's simulation functions take the model as `const mjModel*` and never write it, so one model
// may be shared by many threads, each stepping its own mjData (MuJoCo's documented threading pattern).
// The only mutating methods here take `&mut self`.
unsafe impl Send for Model {}
unsafe impl Sync for Model {}

const ERR_LEN: usize = 1000;

fn error_text(buf: &[c_char]) -> String {
    // SAFETY: MuJoCo writes a NUL-terminated string into the buffer (which we zeroed).
    let text = unsafe { CStr::from_ptr(buf.as_ptr()) }
        .to_string_lossy()
        .trim()
        .to_owned();
    if text.is_empty() {
        "unknown error".to_owned()
    } else {
        text
    }
}

impl Model {
    /// Loads and compiles an MJCF file. Includes are resolved relative to the file's directory.
    pub fn from_xml_file(path: impl AsRef<Path>) -> Result<Model> {
        init()?;
        let path = path.as_ref();
        let shown = path.display().to_string();
        std::fs::File::open(path).map_err(|reason| Error::Io {
            path: shown.clone(),
            reason,
        })?;
        if path.is_dir() {
            return Err(Error::Io {
                path: shown,
                reason: std::io::Error::other("is a directory, not an MJCF file"),
            });
        }
        let cpath = CString::new(shown.as_bytes())
            .map_err(|_| Error::Invalid(format!("model path {shown:?} contains NUL")))?;
        let mut err = [0 as c_char; ERR_LEN];
        // SAFETY: cpath is NUL-terminated; err is a writable buffer of the size we pass.
        let raw = guard(|| unsafe {
            sys::mj_loadXML(
                cpath.as_ptr(),
                std::ptr::null(),
                err.as_mut_ptr(),
                ERR_LEN as c_int,
            )
        })
        .map_err(|e| Error::Load {
            path: shown.clone(),
            message: e.to_string(),
        })?;
        NonNull::new(raw)
            .map(|ptr| Model {
                ptr,
                source: shown.clone(),
            })
            .ok_or_else(|| Error::Load {
                path: shown,
                message: error_text(&err),
            })
    }

    /// Compiles an MJCF document held in memory (MuJoCo 2.2.2 reads it through its virtual file system).
    ///
    /// `extra_files` are further in-memory files (name, contents) the document may `<include>`.
    pub fn from_xml_str(xml: &str, extra_files: &[(&str, &[u8])]) -> Result<Model> {
        const NAME: &str = "pi2grasp_model.xml";
        let mut files: Vec<(&str, &[u8])> = vec![(NAME, xml.as_bytes())];
        files.extend_from_slice(extra_files);
        Self::from_vfs(NAME, &files, "<string>")
    }

    /// Compiles the MJCF file `main` of a set of in-memory files (name, contents), all put into one MuJoCo
    /// virtual file system; `source` names the model in messages and in [`Model::source`].
    ///
    /// MuJoCo 2.2.2 looks files up in the VFS by their bare names (it strips directories, from the names
    /// given here and from `<include file=…>` alike), so two files must not share a bare name.
    pub fn from_vfs(main: &str, files: &[(&str, &[u8])], source: &str) -> Result<Model> {
        init()?;
        let mut vfs = Vfs::new();
        for (name, contents) in files {
            vfs.add(name, contents)?;
        }
        let cname = CString::new(main)
            .map_err(|_| Error::Invalid(format!("VFS file name {main:?} contains NUL")))?;
        let mut err = [0 as c_char; ERR_LEN];
        let vptr = vfs.as_ptr();
        // SAFETY: as in from_xml_file; vfs outlives the call.
        let raw = guard(|| unsafe {
            sys::mj_loadXML(cname.as_ptr(), vptr, err.as_mut_ptr(), ERR_LEN as c_int)
        })
        .map_err(|e| Error::Load {
            path: source.into(),
            message: e.to_string(),
        })?;
        NonNull::new(raw)
            .map(|ptr| Model {
                ptr,
                source: source.into(),
            })
            .ok_or_else(|| Error::Load {
                path: source.into(),
                message: error_text(&err),
            })
    }

    /// Switches off every constraint (contacts, equalities, joint limits): the free-space dynamics of the
    /// mechanism, e.g. for the inverse dynamics of a planned motion.
    pub fn disable_constraints(&mut self) {
        self.ffi_mut().opt.disableflags |= sys::mjtDisableBit__mjDSBL_CONSTRAINT as c_int;
    }

    /// Where the model came from (a path, or `<string>`).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The raw model, for what this wrapper does not cover.
    pub fn ffi(&self) -> &sys::mjModel {
        // SAFETY: ptr is valid for the lifetime of self.
        unsafe { self.ptr.as_ref() }
    }

    /// The raw model, mutably (e.g. to change `opt`).
    pub fn ffi_mut(&mut self) -> &mut sys::mjModel {
        // SAFETY: as above, and we hold the only reference.
        unsafe { self.ptr.as_mut() }
    }

    pub(crate) fn as_ptr(&self) -> *const sys::mjModel {
        self.ptr.as_ptr()
    }

    /// Number of position coordinates.
    pub fn nq(&self) -> usize {
        self.ffi().nq as usize
    }
    /// Number of degrees of freedom.
    pub fn nv(&self) -> usize {
        self.ffi().nv as usize
    }
    /// Number of actuators.
    pub fn nu(&self) -> usize {
        self.ffi().nu as usize
    }
    /// Number of bodies (including the world).
    pub fn nbody(&self) -> usize {
        self.ffi().nbody as usize
    }
    /// Number of joints.
    pub fn njnt(&self) -> usize {
        self.ffi().njnt as usize
    }
    /// Number of geoms.
    pub fn ngeom(&self) -> usize {
        self.ffi().ngeom as usize
    }
    /// Number of sites.
    pub fn nsite(&self) -> usize {
        self.ffi().nsite as usize
    }
    /// Number of keyframes.
    pub fn nkey(&self) -> usize {
        self.ffi().nkey as usize
    }
    /// The simulation time step in seconds.
    pub fn timestep(&self) -> f64 {
        self.ffi().opt.timestep
    }
    /// Sets the simulation time step in seconds.
    pub fn set_timestep(&mut self, dt: f64) {
        self.ffi_mut().opt.timestep = dt;
    }

    /// The id of the named object, or [`Error::UnknownName`].
    pub fn id(&self, kind: ObjType, name: &str) -> Result<usize> {
        let unknown = || Error::UnknownName {
            kind: kind.label(),
            name: name.to_owned(),
            model: self.source.clone(),
        };
        let cname = CString::new(name).map_err(|_| unknown())?;
        // SAFETY: valid model and NUL-terminated name.
        let id = unsafe { sys::mj_name2id(self.as_ptr(), kind.raw(), cname.as_ptr()) };
        usize::try_from(id).map_err(|_| unknown())
    }

    /// The name of object `id` of the given kind, if it has one.
    pub fn name(&self, kind: ObjType, id: usize) -> Option<&str> {
        let id = c_int::try_from(id).ok()?;
        // SAFETY: mj_id2name returns NULL for a bad id, else a pointer into the model's name buffer.
        let p = unsafe { sys::mj_id2name(self.as_ptr(), kind.raw(), id) };
        if p.is_null() {
            None
        } else {
            // SAFETY: the name buffer lives as long as the model.
            unsafe { CStr::from_ptr(p) }.to_str().ok()
        }
    }

    /// A joint's addresses, kind and range, by name.
    pub fn joint(&self, name: &str) -> Result<JointInfo> {
        let id = self.id(ObjType::Joint, name)?;
        let m = self.ffi();
        // SAFETY: id < njnt, and the arrays have njnt (×2 for range) entries.
        unsafe {
            let kind = match *m.jnt_type.add(id) as u32 {
                x if x == sys::mjtJoint__mjJNT_FREE => JointKind::Free,
                x if x == sys::mjtJoint__mjJNT_BALL => JointKind::Ball,
                x if x == sys::mjtJoint__mjJNT_SLIDE => JointKind::Slide,
                _ => JointKind::Hinge,
            };
            let limited = *m.jnt_limited.add(id) != 0;
            let range = [*m.jnt_range.add(2 * id), *m.jnt_range.add(2 * id + 1)];
            Ok(JointInfo {
                id,
                qpos_adr: *m.jnt_qposadr.add(id) as usize,
                dof_adr: *m.jnt_dofadr.add(id) as usize,
                kind,
                range: limited.then_some(range),
            })
        }
    }

    /// The control range of an actuator, when limited.
    pub fn actuator_ctrlrange(&self, id: usize) -> Option<[f64; 2]> {
        if id >= self.nu() {
            return None;
        }
        let m = self.ffi();
        // SAFETY: id < nu.
        unsafe {
            (*m.actuator_ctrllimited.add(id) != 0).then(|| {
                [
                    *m.actuator_ctrlrange.add(2 * id),
                    *m.actuator_ctrlrange.add(2 * id + 1),
                ]
            })
        }
    }

    /// The body a geom belongs to.
    pub fn geom_body(&self, geom: usize) -> Option<usize> {
        (geom < self.ngeom()).then(|| {
            // SAFETY: geom < ngeom.
            unsafe { *self.ffi().geom_bodyid.add(geom) as usize }
        })
    }

    /// The parent of a body (the world, 0, is its own parent).
    pub fn body_parent(&self, body: usize) -> Option<usize> {
        (body < self.nbody()).then(|| {
            // SAFETY: body < nbody.
            unsafe { *self.ffi().body_parentid.add(body) as usize }
        })
    }

    /// A body's mass in kg.
    pub fn body_mass(&self, body: usize) -> Option<f64> {
        (body < self.nbody()).then(|| {
            // SAFETY: body < nbody.
            unsafe { *self.ffi().body_mass.add(body) }
        })
    }

    /// A body's centre of mass in its own frame (`body_ipos`), as MuJoCo compiled it from its geoms (or its
    /// `<inertial>`).
    pub fn body_ipos(&self, body: usize) -> Option<[f64; 3]> {
        (body < self.nbody()).then(|| {
            // SAFETY: body < nbody, 3 entries per body.
            unsafe {
                let p = self.ffi().body_ipos.add(3 * body);
                [*p, *p.add(1), *p.add(2)]
            }
        })
    }

    /// A geom's sliding/torsional/rolling friction coefficients.
    pub fn geom_friction(&self, geom: usize) -> Option<[f64; 3]> {
        (geom < self.ngeom()).then(|| {
            // SAFETY: geom < ngeom, 3 entries per geom.
            unsafe {
                let p = self.ffi().geom_friction.add(3 * geom);
                [*p, *p.add(1), *p.add(2)]
            }
        })
    }

    /// A geom's shape kind.
    pub fn geom_kind(&self, geom: usize) -> Option<GeomKind> {
        (geom < self.ngeom()).then(|| {
            // SAFETY: geom < ngeom.
            let t = unsafe { *self.ffi().geom_type.add(geom) } as u32;
            match t {
                x if x == sys::mjtGeom__mjGEOM_PLANE => GeomKind::Plane,
                x if x == sys::mjtGeom__mjGEOM_HFIELD => GeomKind::HeightField,
                x if x == sys::mjtGeom__mjGEOM_SPHERE => GeomKind::Sphere,
                x if x == sys::mjtGeom__mjGEOM_CAPSULE => GeomKind::Capsule,
                x if x == sys::mjtGeom__mjGEOM_ELLIPSOID => GeomKind::Ellipsoid,
                x if x == sys::mjtGeom__mjGEOM_CYLINDER => GeomKind::Cylinder,
                x if x == sys::mjtGeom__mjGEOM_BOX => GeomKind::Box,
                x if x == sys::mjtGeom__mjGEOM_MESH => GeomKind::Mesh,
                _ => GeomKind::Other,
            }
        })
    }

    /// A geom's `size` (meaning per [`GeomKind`]).
    pub fn geom_size(&self, geom: usize) -> Option<[f64; 3]> {
        (geom < self.ngeom()).then(|| {
            // SAFETY: geom < ngeom, 3 entries per geom.
            unsafe {
                let p = self.ffi().geom_size.add(3 * geom);
                [*p, *p.add(1), *p.add(2)]
            }
        })
    }

    /// The vertices of a mesh geom's mesh in the mesh's frame (which the geom's pose places), as MuJoCo
    /// compiled them (`mesh_vert[mesh_vertadr[m] ..][.. mesh_vertnum[m]]`, m = `geom_dataid`); `None` for a
    /// geom that is not a mesh.
    pub fn geom_mesh_vertices(&self, geom: usize) -> Option<Vec<[f64; 3]>> {
        if self.geom_kind(geom)? != GeomKind::Mesh {
            return None;
        }
        let m = self.ffi();
        // SAFETY: geom < ngeom (geom_kind checked it); dataid is checked against nmesh, and a mesh's
        // vertices lie within mesh_vert's 3 × nmeshvert floats, as mjModel guarantees.
        unsafe {
            let id = *m.geom_dataid.add(geom);
            if id < 0 || id >= m.nmesh {
                return None;
            }
            let adr = *m.mesh_vertadr.add(id as usize);
            let num = *m.mesh_vertnum.add(id as usize);
            if adr < 0 || num < 0 || adr + num > m.nmeshvert {
                return None;
            }
            let v = std::slice::from_raw_parts(m.mesh_vert.add(3 * adr as usize), 3 * num as usize);
            Some(
                v.chunks_exact(3)
                    .map(|p| [p[0] as f64, p[1] as f64, p[2] as f64])
                    .collect(),
            )
        }
    }

    /// A geom's pose in its body's frame: position and quaternion `[w, x, y, z]`.
    pub fn geom_local_pose(&self, geom: usize) -> Option<([f64; 3], [f64; 4])> {
        (geom < self.ngeom()).then(|| {
            // SAFETY: geom < ngeom; 3 position and 4 quaternion entries per geom.
            unsafe {
                let p = self.ffi().geom_pos.add(3 * geom);
                let q = self.ffi().geom_quat.add(4 * geom);
                (
                    [*p, *p.add(1), *p.add(2)],
                    [*q, *q.add(1), *q.add(2), *q.add(3)],
                )
            }
        })
    }

    /// A geom's collision bits `(contype, conaffinity)`: two geoms collide when either's contype shares a bit
    /// with the other's conaffinity.
    pub fn geom_contype_conaffinity(&self, geom: usize) -> Option<(i32, i32)> {
        (geom < self.ngeom()).then(|| {
            // SAFETY: geom < ngeom.
            unsafe {
                (
                    *self.ffi().geom_contype.add(geom),
                    *self.ffi().geom_conaffinity.add(geom),
                )
            }
        })
    }

    /// A geom's collision margin (contacts are reported while the surfaces are closer than the larger margin
    /// of the pair).
    pub fn geom_margin(&self, geom: usize) -> Option<f64> {
        (geom < self.ngeom()).then(|| {
            // SAFETY: geom < ngeom.
            unsafe { *self.ffi().geom_margin.add(geom) }
        })
    }

    /// Sets a geom's collision margin (m, finite and ≥ 0).
    pub fn set_geom_margin(&mut self, geom: usize, margin: f64) -> Result<()> {
        if geom >= self.ngeom() {
            return Err(Error::Invalid(format!(
                "geom {geom} out of range (model has {})",
                self.ngeom()
            )));
        }
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(Error::Invalid(format!(
                "geom margin must be finite and >= 0, got {margin}"
            )));
        }
        // SAFETY: geom < ngeom; we hold the only reference (&mut self).
        unsafe { *self.ffi_mut().geom_margin.add(geom) = margin };
        Ok(())
    }

    /// The geoms of a body, in id order.
    pub fn body_geoms(&self, body: usize) -> Vec<usize> {
        (0..self.ngeom())
            .filter(|&g| self.geom_body(g) == Some(body))
            .collect()
    }

    /// The reference configuration `qpos0` (the pose the model was written in).
    pub fn qpos0(&self) -> &[f64] {
        // SAFETY: qpos0 has nq entries.
        unsafe { std::slice::from_raw_parts(self.ffi().qpos0, self.nq()) }
    }

    /// The `qpos` stored in keyframe `key`.
    pub fn key_qpos(&self, key: usize) -> Option<&[f64]> {
        (key < self.nkey()).then(|| {
            // SAFETY: key < nkey, nq entries per key.
            unsafe {
                std::slice::from_raw_parts(self.ffi().key_qpos.add(key * self.nq()), self.nq())
            }
        })
    }
}

impl Drop for Model {
    fn drop(&mut self) {
        // SAFETY: we own the model; no Data can outlive it (Data holds an Arc<Model>).
        unsafe { sys::mj_deleteModel(self.ptr.as_ptr()) };
    }
}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Model")
            .field("source", &self.source)
            .field("nq", &self.nq())
            .field("nv", &self.nv())
            .field("nu", &self.nu())
            .finish()
    }
}
