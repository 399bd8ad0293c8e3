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
//! The object's shape is read back from the compiled model ([`ObjectShape`]: its geoms as boxes,
//! cylinders, capsules, spheres or ellipsoids in the object frame) for the planner's torque length, target
//! points and drawings.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011, Sec. V-E
//!   (the non-convex objects made of boxes). doi:10.1109/ICRA.2011.5979644

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};

use super::{models_dir, Scene};
use crate::mujoco::{GeomKind, Model, ObjType};

/// Why an object or its scene could not be loaded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ObjectError {
    /// Neither an existing file nor a known object name.
    #[error("unknown object '{object}': not a file, and not one of the shipped objects ({known})")]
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
        reason: String,
    },
    /// The template scene is not as this module expects.
    #[error("scene template: {0}")]
    Template(String),
    /// A scene does not hold the object a policy was learned on.
    #[error("{model} does not hold the policy's object '{object}': {reason}")]
    WrongScene {
        /// The scene file.
        model: String,
        /// The policy's object.
        object: String,
        /// What differs.
        reason: String,
    },
}

/// Height of the table's support plane (`table_support`) in the template scene, m.
pub const TABLE_HEIGHT: f64 = 0.70;

/// The template scene, in `models/`.
pub const TEMPLATE_SCENE: &str = "scene_cylinder.xml";

/// The include of the template's object.
const TEMPLATE_INCLUDE: &str = "objects/cylinder.xml";
/// The template's nominal object pose as written in its body, site and keyframes.
const TEMPLATE_POSE: &str = "0.70 0 0.78";
/// How many times [`TEMPLATE_POSE`] appears (body, site `object_nominal`, keyframes `home` and `pregrasp`).
const TEMPLATE_POSE_COUNT: usize = 4;
/// Name of the object file inside the virtual file system.
const VFS_OBJECT: &str = "pi2grasp_object.xml";
/// The fragments the template includes (directly or nested), all in `models/`.
const ROBOT_FILES: [&str; 3] = ["wam7.xml", "bhand_body.xml", "bhand.xml"];
/// Objects shipped in `models/objects/`.
pub const KNOWN_OBJECTS: [&str; 3] = ["cylinder", "h-shape", "t-shape"];

/// One collision geom of the object, in the object's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectGeom {
    /// Geom id in the scene model.
    pub id: usize,
    /// Its shape kind (box, cylinder, capsule, sphere or ellipsoid).
    pub kind: GeomKind,
    /// MuJoCo's size parameters.
    pub size: [f64; 3],
    /// Pose in the object (body) frame.
    pub pose: Isometry3<f64>,
}

impl ObjectGeom {
    /// Points on the geom's surface (object frame): box corners, cylinder rims, capsule rims and poles, or
    /// the extreme points of spheres and ellipsoids along their axes and diagonals. Their convex hull is the
    /// geom up to ~2 % (16 points per circle), good for radii, outlines and bounds.
    pub fn surface_points(&self) -> Vec<Point3<f64>> {
        const N: usize = 16;
        let [a, b, c] = self.size;
        let mut local: Vec<Vector3<f64>> = Vec::new();
        let circle = |r: f64, z: f64, out: &mut Vec<Vector3<f64>>| {
            for k in 0..N {
                let t = std::f64::consts::TAU * k as f64 / N as f64;
                out.push(Vector3::new(r * t.cos(), r * t.sin(), z));
            }
        };
        match self.kind {
            GeomKind::Box => {
                for i in 0..8 {
                    let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
                    local.push(Vector3::new(s(1) * a, s(2) * b, s(4) * c));
                }
            }
            GeomKind::Cylinder => {
                circle(a, -b, &mut local);
                circle(a, b, &mut local);
            }
            GeomKind::Capsule => {
                circle(a, -b, &mut local);
                circle(a, b, &mut local);
                local.push(Vector3::new(0.0, 0.0, -b - a));
                local.push(Vector3::new(0.0, 0.0, b + a));
            }
            GeomKind::Sphere | GeomKind::Ellipsoid => {
                let (rx, ry, rz) = if self.kind == GeomKind::Sphere {
                    (a, a, a)
                } else {
                    (a, b, c)
                };
                for k in 0..N {
                    let t = std::f64::consts::TAU * k as f64 / N as f64;
                    local.push(Vector3::new(rx * t.cos(), ry * t.sin(), 0.0));
                    local.push(Vector3::new(rx * t.cos(), 0.0, rz * t.sin()));
                    local.push(Vector3::new(0.0, ry * t.cos(), rz * t.sin()));
                }
            }
            _ => {}
        }
        local
            .into_iter()
            .map(|v| self.pose * Point3::from(v))
            .collect()
    }

    /// The lowest z of the geom in a frame where the object has orientation `rotation` (exact for every
    /// supported kind).
    pub fn lowest_z(&self, rotation: &UnitQuaternion<f64>) -> f64 {
        let r = (rotation * self.pose.rotation).to_rotation_matrix();
        let m = r.matrix();
        let cz = (rotation * self.pose.translation.vector).z;
        let [a, b, c] = self.size;
        let (r0, r1, r2) = (m[(2, 0)], m[(2, 1)], m[(2, 2)]);
        let half = match self.kind {
            GeomKind::Box => r0.abs() * a + r1.abs() * b + r2.abs() * c,
            GeomKind::Cylinder => r2.abs() * b + a * (1.0 - r2 * r2).max(0.0).sqrt(),
            GeomKind::Capsule => r2.abs() * b + a,
            GeomKind::Sphere => a,
            GeomKind::Ellipsoid => ((r0 * a).powi(2) + (r1 * b).powi(2) + (r2 * c).powi(2)).sqrt(),
            _ => 0.0,
        };
        cz - half
    }
}

/// The object's geometry, read from a compiled scene.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectShape {
    /// Its collision geoms.
    pub geoms: Vec<ObjectGeom>,
    /// The centre of mass (site `object_centre`), object frame.
    pub centre: Point3<f64>,
}

impl ObjectShape {
    /// Reads the object's geoms and centre from a scene; every geom must be a supported primitive that the
    /// hand can touch.
    pub fn from_scene(scene: &Scene) -> Result<ObjectShape, String> {
        let model = &scene.model;
        let site = model.id(ObjType::Site, "object_centre").map_err(|_| {
            "the object defines no site `object_centre` (its centre of mass)".to_string()
        })?;
        let mut data = scene.new_data().map_err(|e| e.to_string())?;
        scene.place_object(&mut data, 0.0, 0.0, 0.0);
        data.kinematics().map_err(|e| e.to_string())?;
        let pose = scene.object_pose(&data);
        let centre = pose.inverse_transform_point(&Point3::from(data.site_xpos(site)));
        let hand_geom = model
            .body_geoms(scene.hand.palm_body)
            .first()
            .copied()
            .ok_or("the hand has no geoms")?;
        let (hand_type, hand_aff) = contype_affinity(model, hand_geom);
        let mut geoms = Vec::new();
        for id in model.body_geoms(scene.object_body) {
            let kind = model.geom_kind(id).ok_or("bad geom id")?;
            let name = model
                .name(ObjType::Geom, id)
                .map(str::to_owned)
                .unwrap_or_else(|| format!("#{id}"));
            let (ct, ca) = contype_affinity(model, id);
            if ct & hand_aff == 0 && hand_type & ca == 0 {
                // Visual-only geoms (contype = conaffinity = 0) are skipped; so are geoms the hand cannot touch.
                continue;
            }
            if !matches!(
                kind,
                GeomKind::Box
                    | GeomKind::Cylinder
                    | GeomKind::Capsule
                    | GeomKind::Sphere
                    | GeomKind::Ellipsoid
            ) {
                return Err(format!(
                    "object geom {name} is a {kind:?}: the planner supports boxes, cylinders, capsules, spheres and ellipsoids"
                ));
            }
            let (p, q) = model.geom_local_pose(id).ok_or("bad geom id")?;
            let pose = Isometry3::from_parts(
                Translation3::new(p[0], p[1], p[2]),
                UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])),
            );
            geoms.push(ObjectGeom {
                id,
                kind,
                size: model.geom_size(id).ok_or("bad geom id")?,
                pose,
            });
        }
        if geoms.is_empty() {
            return Err("the object has no geom the hand can touch".into());
        }
        Ok(ObjectShape { geoms, centre })
    }

    /// All surface points of all geoms (object frame).
    pub fn surface_points(&self) -> Vec<Point3<f64>> {
        self.geoms.iter().flat_map(|g| g.surface_points()).collect()
    }

    /// The largest distance from `p` to the object's surface points.
    pub fn radius_about(&self, p: &Point3<f64>) -> f64 {
        self.surface_points()
            .iter()
            .map(|q| (q - p).norm())
            .fold(0.0, f64::max)
    }
}

fn contype_affinity(model: &Model, geom: usize) -> (i32, i32) {
    model.geom_contype_conaffinity(geom).unwrap_or((0, 0))
}

/// A scene built around one object.
pub struct ObjectScene {
    /// The object's name (the file stem, e.g. `h-shape`).
    pub name: String,
    /// The object file.
    pub path: PathBuf,
    /// The loaded scene (object at its nominal pose, resting on the table).
    pub scene: Scene,
    /// The object's geometry.
    pub shape: ObjectShape,
    /// The generated scene MJCF (compiled from memory together with the robot fragments).
    pub xml: String,
    files: Vec<(String, Vec<u8>)>,
}

impl ObjectScene {
    /// Compiles the scene again: a second, independent model (e.g. to modify it).
    pub fn compile_model(&self) -> Result<Model, ObjectError> {
        compile(&self.xml, &self.files, &self.path)
    }
}

/// The object file of a name (`cylinder`, `h-shape`, `t-shape`: `models/objects/<name>.xml`) or a path.
///
/// A string that names an existing file is that file; otherwise it must be a known object's name.
pub fn resolve_object(object: &str) -> Result<PathBuf, ObjectError> {
    let as_path = Path::new(object);
    if crate::scene::shipped::is_file(as_path) {
        return Ok(as_path.to_path_buf());
    }
    let shipped = models_dir().join("objects").join(format!("{object}.xml"));
    if !object.contains(['/', '\\'])
        && !object.ends_with(".xml")
        && crate::scene::shipped::is_file(&shipped)
    {
        return Ok(shipped);
    }
    Err(ObjectError::UnknownObject {
        object: object.to_owned(),
        known: KNOWN_OBJECTS.join(", "),
    })
}

/// The object's name: the file stem of its path.
pub fn object_name(path: &Path) -> String {
    path.file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("object")
        .to_owned()
}

fn read(path: &Path) -> Result<String, ObjectError> {
    crate::scene::shipped::read_to_string(path).map_err(|e| ObjectError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// The scene MJCF for an object: the template with the object include replaced by [`VFS_OBJECT`] and the
/// object's nominal centre at height `z`.
fn scene_text(template: &str, name: &str, z: f64) -> Result<String, ObjectError> {
    let template_error = |what: &str| ObjectError::Template(format!("{TEMPLATE_SCENE}: {what}"));
    let include = format!("<include file=\"{TEMPLATE_INCLUDE}\"/>");
    if template.matches(&include).count() != 1 {
        return Err(template_error(&format!("expected one `{include}`")));
    }
    if template.matches(TEMPLATE_POSE).count() != TEMPLATE_POSE_COUNT {
        return Err(template_error(&format!(
            "expected the nominal pose `{TEMPLATE_POSE}` {TEMPLATE_POSE_COUNT} times"
        )));
    }
    let safe_name: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    Ok(template
        .replace(&include, &format!("<include file=\"{VFS_OBJECT}\"/>"))
        .replace(TEMPLATE_POSE, &format!("0.70 0 {z:.6}"))
        .replace(
            "model=\"pi2grasp_scene_cylinder\"",
            &format!("model=\"pi2grasp_scene_{safe_name}\""),
        ))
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
    let name = object_name(path);
    let models = models_dir();
    let template = read(&models.join(TEMPLATE_SCENE))?;
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    for f in ROBOT_FILES {
        files.push((f.to_owned(), read(&models.join(f))?.into_bytes()));
    }
    let object_text = read(path)?;
    files.push((VFS_OBJECT.to_owned(), object_text.into_bytes()));
    let invalid = |reason: String| ObjectError::InvalidObject {
        path: path.display().to_string(),
        reason,
    };
    // First pass at the template's height, to measure the object; second pass resting on the table.
    let first = compile_scene(&scene_text(&template, &name, 0.78)?, &files, path)?;
    let shape = ObjectShape::from_scene(&first).map_err(invalid)?;
    let rot = first.object_nominal.rotation;
    let lowest = shape
        .geoms
        .iter()
        .map(|g| g.lowest_z(&rot))
        .fold(f64::INFINITY, f64::min);
    let z = TABLE_HEIGHT - lowest;
    if !z.is_finite() {
        return Err(invalid("the object's extent is not finite".into()));
    }
    let xml = scene_text(&template, &name, z)?;
    let scene = compile_scene(&xml, &files, path)?;
    let shape = ObjectShape::from_scene(&scene).map_err(invalid)?;
    Ok(ObjectScene {
        name,
        path: path.to_path_buf(),
        scene,
        shape,
        xml,
        files,
    })
}

/// Whether two object shapes are the same object: the same geoms (kind, size, pose in the object frame, in
/// order) and centre, to 0.1 mm. `None` if they are, else what differs.
fn shape_difference(expected: &ObjectShape, found: &ObjectShape) -> Option<String> {
    const TOL: f64 = 1e-4;
    if expected.geoms.len() != found.geoms.len() {
        return Some(format!(
            "its object has {} collision geoms, the policy's has {}",
            found.geoms.len(),
            expected.geoms.len()
        ));
    }
    for (i, (e, f)) in expected.geoms.iter().zip(&found.geoms).enumerate() {
        if e.kind != f.kind {
            return Some(format!(
                "object geom {i} is a {:?}, the policy's is a {:?}",
                f.kind, e.kind
            ));
        }
        let size = e.size.iter().zip(&f.size).any(|(a, b)| (a - b).abs() > TOL);
        let place = (e.pose.translation.vector - f.pose.translation.vector).norm() > TOL
            || e.pose.rotation.angle_to(&f.pose.rotation) > 1e-3;
        if size || place {
            return Some(format!(
                "object geom {i} ({:?}) has size {:?} at {:?}, the policy's {:?} at {:?}",
                f.kind,
                f.size,
                f.pose.translation.vector.as_slice(),
                e.size,
                e.pose.translation.vector.as_slice()
            ));
        }
    }
    if (expected.centre - found.centre).norm() > TOL {
        return Some("its object's centre (site object_centre) differs".into());
    }
    None
}

/// The scene a policy learned on a grasp of `object` runs in, as `pi2grasp learn` built it:
/// `models/scene_cylinder.xml` for the hand-made cylinder grasp, else the scene generated around the object
/// (`models/objects/<object>.xml`; see [`crate::grasp::GraspDefinition::scene`]). With `model`, that scene file is loaded instead, and it must hold the
/// same object (the same collision geoms and centre, to 0.1 mm) at the same nominal pose (to 1 mm);
/// otherwise [`ObjectError::WrongScene`].
pub fn grasp_scene(
    object: &str,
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
    let expected = if hand_made_cylinder {
        load_file(&template)?
    } else {
        // Only a shipped object can be found from its name alone (a policy stores the name, not the path).
        if object.contains(['/', '\\']) || object.ends_with(".xml") {
            return Err(ObjectError::UnknownObject {
                object: object.to_string(),
                known: KNOWN_OBJECTS.join(", "),
            });
        }
        load_object_scene(object)?.scene
    };
    let Some(path) = model else {
        return Ok(expected);
    };
    let scene = load_file(path)?;
    let wrong = |reason: String| ObjectError::WrongScene {
        model: path.display().to_string(),
        object: object.to_string(),
        reason,
    };
    let want = ObjectShape::from_scene(&expected).map_err(ObjectError::Template)?;
    let found = ObjectShape::from_scene(&scene).map_err(&wrong)?;
    if let Some(why) = shape_difference(&want, &found) {
        return Err(wrong(why));
    }
    let (a, b) = (
        expected.object_nominal.translation.vector,
        scene.object_nominal.translation.vector,
    );
    if (a - b).norm() > 1e-3 {
        return Err(wrong(format!(
            "its object stands at {:?}, the policy's at {:?}",
            b.as_slice(),
            a.as_slice()
        )));
    }
    Ok(scene)
}
