//! # Objects and their scenes
//!
//! An object is an MJCF fragment (`models/objects/<name>.xml`, or any file with the same convention): the
//! geoms and the site `object_centre` (its centre of mass) that go inside the scene's free body `object`.
//! This module turns an object name or path into a loaded [`Scene`]: it takes the cylinder scene
//! (`models/scene_cylinder.xml`) as the template, swaps its object include, and places the object so that
//! its lowest point rests on the table's support plane (z = [`TABLE_HEIGHT`]) at the nominal (x, y) of the
//! template.
//!
//! MuJoCo 2.2.2 resolves every `<include>`, nested ones too, against the directory of the main file, so a
//! scene on disk must live in `models/`. The generated scene is therefore compiled from memory: the scene
//! text, `wam7.xml`, `bhand_body.xml`, `bhand.xml` and the object file all go into one virtual file system
//! (tested: 2.2.2 looks nested includes up in the VFS, by their bare names), which works for an object file
//! anywhere on disk and writes nothing.
//!
//! [`grasp_scene`] gives a saved policy the scene of its own object (what `pi2grasp eval` runs it in), and
//! checks that a scene file given instead holds that object.
//!
//! An object is named by a path (a value holding a `/` or ending in `.xml`, [`is_object_path`]) or by a
//! shipped object's name; nothing is ever found by name in the working folder. What only the compiled model
//! shows is checked after the first compilation: exact contact bits, a positive mass, `object_centre` at
//! MuJoCo's compiled centre of mass (to 5 mm), and an extent the hand can span ([`HAND_SPAN`]). An object
//! and the files that carry it share one size limit ([`OBJECT_LIMIT`]).
//!
//! The object's shape is read back from the compiled model ([`ObjectShape`], in `shape.rs`: its geoms as
//! boxes, cylinders, capsules, spheres or ellipsoids in the object frame) for the planner's torque length,
//! target points and drawings. The object file's text is split and put into the template in `mjcf.rs`.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011, Sec. V-E
//!   (the non-convex objects made of boxes). doi:10.1109/ICRA.2011.5979644

use std::path::{Path, PathBuf};

mod fault;
mod mjcf;
mod shape;

pub use fault::{ObjectFault, ShapeDifference, ShapeError, StlFault};
pub use mjcf::TemplateFault;
use mjcf::{check_stl, scene_text, split_object, TEMPLATE_SCENE, VFS_OBJECT};
use shape::{contype_affinity, shape_difference};
pub use shape::{ObjectGeom, ObjectShape};

use super::embedded::EmbeddedObject;
use super::{models_dir, Scene};
use crate::mujoco::{Model, ObjType};

/// Why an object or its scene could not be loaded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ObjectError {
    /// A name (not a path, see [`is_object_path`]) that no shipped object has.
    #[error(
        "unknown object '{object}': not one of the shipped objects ({known}); an object file is given by \
         its path, a value holding a '/' or ending in .xml (e.g. ./{object}.xml), never found by name in \
         the working folder"
    )]
    UnknownObject {
        /// What was asked for.
        object: String,
        /// The shipped objects.
        known: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The scene with this object does not compile.
    #[error("object file {path} does not load: {message}")]
    ObjectLoad {
        /// The object file.
        path: String,
        /// MuJoCo's message.
        message: String,
    },
    /// The object loads but breaks the object convention.
    #[error("object file {path} is not a pi2grasp object: {reason}")]
    InvalidObject {
        /// The object file.
        path: String,
        /// What is wrong.
        reason: Box<ObjectFault>,
    },
    /// The template scene is not as this module expects.
    #[error("scene template: {0}")]
    Template(#[from] TemplateFault),
    /// A policy or grasp file names an object that is not shipped and does not carry it.
    #[error(
        "the object '{object}' is not one of the shipped objects ({known}), and the file records only its \
         name, not the object (written by a pi2grasp before objects were embedded in policies and grasp \
         files): plan or learn it again with this version"
    )]
    NotCarried {
        /// The object's name.
        object: String,
        /// The shipped objects.
        known: String,
    },
    /// Two things that must hold the same object hold different ones: the message names both, their objects
    /// and their digests.
    #[error(transparent)]
    DifferentObject(Box<DifferentObjects>),
    /// An embedded copy of an object is damaged or was edited.
    #[error(transparent)]
    Embedded(#[from] super::embedded::EmbeddedError),
    /// A scene does not hold the object a policy was learned on.
    #[error("{model} does not hold the policy's object '{object}': {reason}")]
    WrongScene {
        /// The scene file.
        model: String,
        /// The policy's object.
        object: String,
        /// What differs.
        reason: Box<ShapeDifference>,
    },
}

/// Two things that must hold the same object, and the different objects they hold
/// ([`ObjectError::DifferentObject`], from [`ObjectId::require_same`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "{first} holds object '{}' ({}), but {second} holds object '{}' ({}): {consequence}",
    first_id.name,
    first_id.digest_text(),
    second_id.name,
    second_id.digest_text()
)]
pub struct DifferentObjects {
    /// What holds the first object (a file, a session).
    pub first: String,
    /// The first object.
    pub first_id: ObjectId,
    /// What holds the second.
    pub second: String,
    /// The second object.
    pub second_id: ObjectId,
    /// What follows from the difference.
    pub consequence: String,
}

/// The largest object, in bytes, as the files that carry it hold it: the JSON of its [`EmbeddedObject`]
/// (the file's text escaped, its meshes in base64: 4/3 of their size). One limit for an object and for the
/// files that carry it, checked at the door (reading an object file, and loading a carried copy): `plan`'s
/// `grasps.json` holds one copy per grasp (at most 50, `plan --top`), and `checkpoint.json` holds the
/// configuration's TOML text, the object escaped once more (at most twice its size), so 64 copies fit in the
/// [`crate::report::TEXT_LIMIT`] (16 MiB) that every grasp file, policy, configuration and checkpoint is read
/// up to: 256 KiB. An object accepted is one whose carrying files are read back.
pub const OBJECT_LIMIT: u64 = crate::report::TEXT_LIMIT / 64;

/// Height of the table's support plane (`table_support`) in the template scene, m.
pub const TABLE_HEIGHT: f64 = 0.70;

/// The fragments the template includes (directly or nested), all in `models/`.
const ROBOT_FILES: [&str; 3] = ["wam7.xml", "bhand_body.xml", "bhand.xml"];

/// A scene built around one object.
pub struct ObjectScene {
    /// The object's name (the file stem, e.g. `h-shape`).
    pub name: String,
    /// The object file (for an embedded object, `embedded:<name>`).
    pub path: PathBuf,
    /// The loaded scene (object at its nominal pose, resting on the table).
    pub scene: Scene,
    /// The object's geometry.
    pub shape: ObjectShape,
    /// The generated scene MJCF (compiled from memory together with the robot fragments).
    pub xml: String,
    /// The object's digest ([`crate::scene::embedded::object_digest`] of its file and meshes).
    pub digest: String,
    /// The object as grasp files, policies and sessions carry it: `None` for a shipped object, which the
    /// binary holds (and which files name as before), else the file's text and meshes.
    pub embedded: Option<EmbeddedObject>,
    files: Vec<(String, Vec<u8>)>,
}

impl ObjectScene {
    /// Compiles the scene again: a second, independent model (e.g. to modify it).
    pub fn compile_model(&self) -> Result<Model, ObjectError> {
        compile(&self.xml, &self.files, &self.path)
    }
}

/// The shipped objects' names (`models/objects/*.xml` in the binary), comma-separated.
pub fn known_objects() -> String {
    crate::scene::shipped::list("models")
        .iter()
        .filter_map(|f| f.strip_prefix("objects/")?.strip_suffix(".xml"))
        .filter(|n| !n.contains('/'))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The shipped object file of a name (`models/objects/<name>.xml` in the binary), if there is one.
pub(crate) fn shipped_object(name: &str) -> Option<PathBuf> {
    let path = models_dir().join("objects").join(format!("{name}.xml"));
    (!name.contains(['/', '\\'])
        && !name.ends_with(".xml")
        && !name.is_empty()
        && crate::scene::shipped::is_file(&path))
    .then_some(path)
}

/// Whether an object given on the command line or in a file is a path (it holds a `/` or `\`, or ends in
/// `.xml`); anything else is the name of a shipped object, never a file of that name in the working folder.
pub fn is_object_path(object: &str) -> bool {
    object.contains(['/', '\\']) || object.to_ascii_lowercase().ends_with(".xml")
}

/// The object file of a name (`cylinder`, `h-shape`, `t-shape`, …: `models/objects/<name>.xml`) or a path.
///
/// A path ([`is_object_path`]: `my_box.xml`, `./box`, `objects/mug.xml`) is that file; anything else is a
/// shipped object's name, whatever files the working folder holds.
pub fn resolve_object(object: &str) -> Result<PathBuf, ObjectError> {
    let as_path = Path::new(object);
    if is_object_path(object) {
        if crate::scene::shipped::is_file(as_path) {
            return Ok(as_path.to_path_buf());
        }
        return Err(ObjectError::Io {
            path: object.to_owned(),
            message: "no such object file".into(),
        });
    }
    shipped_object(object).ok_or_else(|| ObjectError::UnknownObject {
        object: object.to_owned(),
        known: known_objects(),
    })
}

/// The object's name: the file stem of its path (`object` where the stem is not a plain name, see
/// [`check_object_name`]; the loader refuses such a file).
pub(crate) fn object_name(path: &Path) -> String {
    path.file_stem()
        .and_then(|s| s.to_str())
        .filter(|s| check_object_name(s).is_ok())
        .unwrap_or("object")
        .to_owned()
}

/// An object's name is a plain name, since folders are named after it (`plan`'s default
/// `results/plan/<name>`, a benchmark's `plans/<name>/`): not empty, not only dots (`.`, `..`), no `/`, `\`
/// or control characters.
pub fn check_object_name(name: &str) -> Result<(), ObjectFault> {
    if name.is_empty()
        || name.chars().all(|c| c == '.')
        || name.contains(['/', '\\'])
        || name.chars().any(char::is_control)
    {
        return Err(ObjectFault::Name(name.to_owned()));
    }
    Ok(())
}

fn read(path: &Path) -> Result<String, ObjectError> {
    crate::scene::shipped::read_to_string(path).map_err(|e| ObjectError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// An object's files: its MJCF text and the mesh files it names, read from disk, from the binary, or from
/// an embedded copy.
#[derive(Debug, Clone)]
pub struct ObjectSource {
    /// The object's name.
    pub name: String,
    /// Where it came from (for messages; `embedded:<name>` for an embedded copy).
    pub path: PathBuf,
    /// The object file's text.
    pub mjcf: String,
    /// The mesh files its `<asset>` names (file name, bytes), in its order.
    pub meshes: Vec<(String, Vec<u8>)>,
    /// Whether it is a shipped object (`pi2grasp:models/objects/…`).
    pub shipped: bool,
}

impl ObjectSource {
    /// Reads an object file and the mesh files beside it that its `<asset>` names.
    pub fn read(path: &Path) -> Result<ObjectSource, ObjectError> {
        let shipped = crate::scene::shipped::is_shipped(path);
        let check_size = |p: &Path| {
            if shipped {
                return Ok(());
            }
            let io = |message: String| ObjectError::Io {
                path: p.display().to_string(),
                message,
            };
            // A regular file (a named pipe or a device is refused before it is opened), within the limit.
            crate::report::check_file_size(p, crate::report::MODEL_LIMIT)
                .map_err(|e| io(e.to_string()))?;
            let len = std::fs::metadata(p).map_err(|e| io(e.to_string()))?.len();
            if len > OBJECT_LIMIT {
                return Err(io(ObjectFault::TooLarge {
                    len,
                    limit: OBJECT_LIMIT,
                }
                .to_string()));
            }
            Ok(())
        };
        check_size(path)?;
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
        check_object_name(stem).map_err(|reason| ObjectError::InvalidObject {
            path: path.display().to_string(),
            reason: Box::new(reason),
        })?;
        let mjcf = read(path)?;
        let parts = split_object(&mjcf).map_err(|reason| ObjectError::InvalidObject {
            path: path.display().to_string(),
            reason: Box::new(reason),
        })?;
        let folder = path.parent().unwrap_or(Path::new(""));
        let mut meshes = Vec::new();
        for file in parts.mesh_files {
            let p = folder.join(&file);
            check_size(&p)?;
            let bytes = crate::scene::shipped::read(&p)
                .map_err(|e| ObjectError::Io {
                    path: p.display().to_string(),
                    message: format!("the mesh file the object names: {e}"),
                })?
                .into_owned();
            meshes.push((file, bytes));
        }
        let source = ObjectSource {
            name: object_name(path),
            path: path.to_path_buf(),
            mjcf,
            meshes,
            shipped,
        };
        if !shipped {
            source.check_carried_size()?;
        }
        Ok(source)
    }

    /// [`OBJECT_LIMIT`]: the object as the files that carry it hold it.
    fn check_carried_size(&self) -> Result<(), ObjectError> {
        let len = serde_json::to_string(&self.embed())
            .map(|t| t.len() as u64)
            .unwrap_or(u64::MAX);
        if len > OBJECT_LIMIT {
            return Err(ObjectError::InvalidObject {
                path: self.path.display().to_string(),
                reason: Box::new(ObjectFault::TooLarge {
                    len,
                    limit: OBJECT_LIMIT,
                }),
            });
        }
        Ok(())
    }

    /// The object an embedded copy holds (its digest checked).
    pub fn from_embedded(e: &EmbeddedObject) -> Result<ObjectSource, ObjectError> {
        let path = PathBuf::from(format!("embedded:{}", e.name));
        let invalid = |reason: ObjectFault| ObjectError::InvalidObject {
            path: path.display().to_string(),
            reason: Box::new(reason),
        };
        check_object_name(&e.name).map_err(invalid)?;
        e.check().map_err(|e| invalid(e.into()))?;
        let source = ObjectSource {
            name: e.name.clone(),
            mjcf: e.mjcf.clone(),
            meshes: e.mesh_bytes().map_err(|e| invalid(e.into()))?,
            path,
            shipped: false,
        };
        source.check_carried_size()?;
        Ok(source)
    }

    /// Its digest.
    pub fn digest(&self) -> String {
        crate::scene::embedded::object_digest(self.mjcf.as_bytes(), &self.meshes)
    }

    /// Its embedded copy.
    pub fn embed(&self) -> EmbeddedObject {
        EmbeddedObject::new(&self.name, &self.mjcf, &self.meshes)
    }
}

/// The digest of the shipped object of this name, if there is one.
pub fn shipped_digest(name: &str) -> Option<String> {
    let path = shipped_object(name)?;
    ObjectSource::read(&path).ok().map(|s| s.digest())
}

/// How a session, grasp file or policy records an object given by name or path: a shipped object by its
/// name (as typed, no embedded copy); an object file by its name and its embedded copy.
pub fn record_object(object: &str) -> Result<(String, Option<EmbeddedObject>), ObjectError> {
    let path = resolve_object(object)?;
    if crate::scene::shipped::is_shipped(&path) {
        return Ok((object.to_owned(), None));
    }
    let source = ObjectSource::read(&path)?;
    // Compiled and checked here, so that a refusal names the file the user gave (not its embedded copy).
    load_object_source(&source)?;
    Ok((source.name.clone(), Some(source.embed())))
}

fn compile(xml: &str, files: &[(String, Vec<u8>)], path: &Path) -> Result<Model, ObjectError> {
    let extra: Vec<(&str, &[u8])> = files
        .iter()
        .map(|(n, c)| (n.as_str(), c.as_slice()))
        .collect();
    Model::from_xml_str(xml, &extra).map_err(|e| ObjectError::ObjectLoad {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

fn compile_scene(
    xml: &str,
    files: &[(String, Vec<u8>)],
    path: &Path,
) -> Result<Scene, ObjectError> {
    let model = compile(xml, files, path)?;
    Scene::from_model(model).map_err(|e| ObjectError::ObjectLoad {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// Loads the scene of an object given by name or path (see [`resolve_object`]), with the object resting on
/// the table at its nominal position.
pub fn load_object_scene(object: &str) -> Result<ObjectScene, ObjectError> {
    let path = resolve_object(object)?;
    load_object_file(&path)
}

/// Loads the scene of the object file `path`.
pub fn load_object_file(path: &Path) -> Result<ObjectScene, ObjectError> {
    load_object_source(&ObjectSource::read(path)?)
}

/// Loads the scene of an embedded object (its digest checked first).
pub fn load_embedded(object: &EmbeddedObject) -> Result<ObjectScene, ObjectError> {
    load_object_source(&ObjectSource::from_embedded(object)?)
}

/// The object convention that only the compiled model shows: every geom of the object has contype 8 /
/// conaffinity 16 (touched by arm and hand, resting on the table's support plane only), or 0 / 0 (visual
/// only); no other bits.
fn check_contact_bits(scene: &Scene) -> Result<(), ObjectFault> {
    for id in scene.model.body_geoms(scene.object_body) {
        let (ct, ca) = contype_affinity(&scene.model, id);
        if (ct, ca) != (8, 16) && (ct, ca) != (0, 0) {
            let name = scene
                .model
                .name(ObjType::Geom, id)
                .map(str::to_owned)
                .unwrap_or_else(|| format!("#{id}"));
            return Err(ObjectFault::ContactBits {
                geom: name,
                contype: ct,
                conaffinity: ca,
            });
        }
    }
    Ok(())
}

/// How far the site `object_centre` may lie from MuJoCo's compiled centre of mass, m.
const CENTRE_TOLERANCE: f64 = 0.005;

/// The widest object the BarrettHand can close around, m: its fingers opened flat span twice (flex axis 0.05 m
/// from the palm centre + inner link 0.06994 m + distal link 0.05 m at its fixed 45° pre-bend, 0.0354 m) =
/// 0.31 m (../shared/reference/barrett.md, "BarrettHand BH8-280"). An object wider than that along each of
/// its axes cannot be grasped.
pub const HAND_SPAN: f64 = 0.31;

/// The checks of a compiled object that its text cannot show: a positive finite mass, the site
/// `object_centre` at the compiled centre of mass (to [`CENTRE_TOLERANCE`]; MuJoCo 2.2.2 computes a mesh's
/// inertia its own way, so for a concave mesh the compiled centre can lie centimetres from the triangles'),
/// and an extent the hand can span along at least one axis ([`HAND_SPAN`]).
fn check_compiled(scene: &Scene, shape: &ObjectShape) -> Result<(), ObjectFault> {
    let model = &scene.model;
    let mass = model.body_mass(scene.object_body).unwrap_or(f64::NAN);
    if !(mass.is_finite() && mass > 0.0) {
        return Err(ObjectFault::CompiledMass(mass));
    }
    let com = model
        .body_ipos(scene.object_body)
        .map(|p| nalgebra::Point3::new(p[0], p[1], p[2]))
        .ok_or(ObjectFault::NoObjectBody)?;
    let off = (com - shape.centre).norm();
    if off.is_nan() || off > CENTRE_TOLERANCE {
        return Err(ObjectFault::Centre {
            site: shape.centre.coords.into(),
            compiled: com.coords.into(),
            off,
            tolerance: CENTRE_TOLERANCE,
        });
    }
    let points = shape.surface_points();
    let extent: Vec<f64> = (0..3)
        .map(|k| {
            let (lo, hi) = points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p[k]), hi.max(p[k]))
                });
            hi - lo
        })
        .collect();
    if !extent.iter().all(|e| e.is_finite()) {
        return Err(ObjectFault::ExtentNotFinite);
    }
    if extent.iter().all(|e| *e > HAND_SPAN) {
        return Err(ObjectFault::TooWide {
            extent: [extent[0], extent[1], extent[2]],
            span: HAND_SPAN,
        });
    }
    Ok(())
}

/// Loads the scene of an object's files.
pub fn load_object_source(source: &ObjectSource) -> Result<ObjectScene, ObjectError> {
    let path = source.path.as_path();
    let name = source.name.clone();
    let invalid = |reason: ObjectFault| ObjectError::InvalidObject {
        path: path.display().to_string(),
        reason: Box::new(reason),
    };
    let parts = split_object(&source.mjcf).map_err(invalid)?;
    let carried: Vec<String> = source.meshes.iter().map(|(f, _)| f.clone()).collect();
    if carried != parts.mesh_files {
        return Err(invalid(ObjectFault::CarriedMeshes {
            carried,
            named: parts.mesh_files,
        }));
    }
    for (file, bytes) in &source.meshes {
        check_stl(file, bytes).map_err(invalid)?;
    }
    let models = models_dir();
    let template = read(&models.join(TEMPLATE_SCENE))?;
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    for f in ROBOT_FILES {
        files.push((f.to_owned(), read(&models.join(f))?.into_bytes()));
    }
    files.push((VFS_OBJECT.to_owned(), parts.fragment.into_bytes()));
    for (file, bytes) in &source.meshes {
        files.push((file.clone(), bytes.clone()));
    }
    // First pass at the template's height, to measure the object; second pass resting on the table.
    let first = compile_scene(
        &scene_text(&template, &name, &parts.assets, 0.78)?,
        &files,
        path,
    )?;
    check_contact_bits(&first).map_err(invalid)?;
    let shape = ObjectShape::from_scene(&first).map_err(|e| invalid(e.into()))?;
    if !parts.has_mass {
        return Err(invalid(ObjectFault::NoMass));
    }
    check_compiled(&first, &shape).map_err(invalid)?;
    let rot = first.object_nominal.rotation;
    let lowest = shape
        .geoms
        .iter()
        .map(|g| g.lowest_z(&rot))
        .fold(f64::INFINITY, f64::min);
    let z = TABLE_HEIGHT - lowest;
    if !z.is_finite() {
        return Err(invalid(ObjectFault::ExtentNotFinite));
    }
    let xml = scene_text(&template, &name, &parts.assets, z)?;
    let scene = compile_scene(&xml, &files, path)?;
    let shape = ObjectShape::from_scene(&scene).map_err(|e| invalid(e.into()))?;
    Ok(ObjectScene {
        name,
        path: path.to_path_buf(),
        scene,
        shape,
        xml,
        digest: source.digest(),
        embedded: (!source.shipped).then(|| source.embed()),
        files,
    })
}

/// An object's identity: its name and, where known, its digest.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ObjectId {
    /// The name (a file's stem).
    pub name: String,
    /// The digest; `None` only for an object recorded by the name of an object file that is not at hand.
    pub digest: Option<String>,
}

impl ObjectId {
    /// The identity of an object as a file records it: its embedded copy, else the shipped object of that
    /// name, else the object file at that path (a session configuration written before objects were
    /// embedded records the path), else the name alone.
    pub fn of(object: &str, embedded: Option<&EmbeddedObject>) -> ObjectId {
        if let Some(e) = embedded {
            return ObjectId {
                name: e.name.clone(),
                digest: Some(e.digest.clone()),
            };
        }
        if let Some(d) = shipped_digest(object) {
            return ObjectId {
                name: object.to_owned(),
                digest: Some(d),
            };
        }
        let path = Path::new(object);
        if is_object_path(object) && crate::scene::shipped::is_file(path) {
            if let Ok(source) = ObjectSource::read(path) {
                return ObjectId {
                    name: source.name.clone(),
                    digest: Some(source.digest()),
                };
            }
        }
        ObjectId {
            name: object_name(path),
            digest: None,
        }
    }

    /// Whether two identities are the same object: the same digest when both are known, else the same
    /// name.
    pub fn same_as(&self, other: &ObjectId) -> bool {
        match (&self.digest, &other.digest) {
            (Some(a), Some(b)) => a == b,
            _ => self.name == other.name,
        }
    }

    /// The digest, or `no digest recorded`.
    pub fn digest_text(&self) -> String {
        self.digest
            .clone()
            .unwrap_or_else(|| "no digest recorded".into())
    }

    /// [`ObjectError::DifferentObject`] unless `self` (held by `first`) and `other` (held by `second`) are
    /// the same object.
    pub fn require_same(
        &self,
        first: &str,
        other: &ObjectId,
        second: &str,
        consequence: &str,
    ) -> Result<(), ObjectError> {
        if self.same_as(other) {
            return Ok(());
        }
        Err(ObjectError::DifferentObject(Box::new(DifferentObjects {
            first: first.to_owned(),
            first_id: self.clone(),
            second: second.to_owned(),
            second_id: other.clone(),
            consequence: consequence.to_owned(),
        })))
    }
}

/// The scene a policy learned on a grasp of `object` runs in, as `pi2grasp learn` built it:
/// `models/scene_cylinder.xml` for the hand-made cylinder grasp; the scene generated around the object the
/// file carries (`embedded`); else around the shipped object of that name (never a file in the working
/// folder that happens to have the name: [`ObjectError::NotCarried`]). See
/// [`crate::grasp::GraspDefinition::scene`]. With `model`, that scene file is loaded instead, and it must
/// hold the same object (the same collision geoms and centre, to 0.1 mm) at the same nominal pose (to
/// 1 mm); otherwise [`ObjectError::WrongScene`].
pub fn grasp_scene(
    object: &str,
    embedded: Option<&EmbeddedObject>,
    hand_made_cylinder: bool,
    model: Option<&Path>,
) -> Result<Scene, ObjectError> {
    let template = models_dir().join(TEMPLATE_SCENE);
    let load_file = |path: &Path| {
        Scene::load(path).map_err(|e| ObjectError::ObjectLoad {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    };
    let expected = match (embedded, hand_made_cylinder) {
        (Some(e), _) => {
            if e.name != object {
                return Err(ObjectError::InvalidObject {
                    path: format!("embedded:{}", e.name),
                    reason: Box::new(ObjectFault::CarriesOther {
                        named: object.to_owned(),
                        carried: e.name.clone(),
                    }),
                });
            }
            load_embedded(e)?.scene
        }
        (None, true) => load_file(&template)?,
        (None, false) => match shipped_object(object) {
            Some(path) => load_object_file(&path)?.scene,
            None => {
                return Err(ObjectError::NotCarried {
                    object: object.to_string(),
                    known: known_objects(),
                })
            }
        },
    };
    let Some(path) = model else {
        return Ok(expected);
    };
    let scene = load_file(path)?;
    let wrong = |reason: ShapeDifference| ObjectError::WrongScene {
        model: path.display().to_string(),
        object: object.to_string(),
        reason: Box::new(reason),
    };
    let want = ObjectShape::from_scene(&expected).map_err(TemplateFault::Shape)?;
    let found =
        ObjectShape::from_scene(&scene).map_err(|e| wrong(ShapeDifference::Unreadable(e)))?;
    if let Some(why) = shape_difference(&want, &found) {
        return Err(wrong(why));
    }
    let (a, b) = (
        expected.object_nominal.translation.vector,
        scene.object_nominal.translation.vector,
    );
    if (a - b).norm() > 1e-3 {
        return Err(wrong(ShapeDifference::Place(b.into(), a.into())));
    }
    Ok(scene)
}
