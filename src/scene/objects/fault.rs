//! Why an object file breaks the object convention of docs/objects.md: each check's refusal as a variant
//! holding what it found ([`ObjectFault`]), and why a scene's object cannot be read as a shape
//! ([`ShapeError`]) or differs from another's ([`ShapeDifference`]). [`super::ObjectError::InvalidObject`]
//! carries a fault with the file it was found in; each message says what was found, what is expected and
//! where docs/objects.md explains it.

use std::fmt;

use crate::mujoco::GeomKind;
use crate::scene::embedded::EmbeddedError;

/// docs/objects.md, which each message names.
const DOCS: &str = "docs/objects.md";

/// What an object's text, meshes or compiled model break of the object convention.
#[derive(Debug, Clone, PartialEq)]
pub enum ObjectFault {
    /// The name the file gives the object (its stem) is no plain name.
    Name(String),
    /// The object takes `len` bytes as the files that carry it hold it, more than `limit`
    /// ([`super::OBJECT_LIMIT`]).
    TooLarge {
        /// Its size, bytes.
        len: u64,
        /// The limit, bytes.
        limit: u64,
    },
    /// The file is empty or only comments.
    Empty,
    /// More than one `<asset>`.
    Assets(usize),
    /// An `<asset>` without its end tag.
    AssetNotClosed,
    /// The `<asset>` holds an element other than `<mesh>` (its name).
    AssetHolds(String),
    /// An `<asset>` without `<mesh>` elements.
    AssetWithoutMesh,
    /// A `<mesh>` (its start tag) without a `file`.
    MeshWithoutFile(String),
    /// A mesh file named otherwise than by the bare name of a binary STL beside the object file.
    MeshFileName(String),
    /// A mesh whose `scale` is not positive finite factors.
    MeshScale {
        /// The mesh's file.
        file: String,
        /// Its `scale` as written.
        scale: String,
    },
    /// The `<asset>` names a mesh file twice.
    MeshTwice(String),
    /// A mesh the `<asset>` defines that no geom uses.
    UnusedMesh {
        /// The mesh's name.
        name: String,
        /// Its file.
        file: String,
    },
    /// An `<include>` (the file it names).
    Include(String),
    /// A `<compiler>`.
    Compiler,
    /// A child body or a joint: the element's name and how the message shows it.
    NotRigid {
        /// The element (`body`, `joint`, `freejoint`).
        element: String,
        /// How it is named (`body handle`, `<joint>`).
        shown: String,
    },
    /// An attribute naming a file (`file…`) outside the `<asset>`.
    FileAttribute {
        /// How the element is named.
        shown: String,
        /// The attribute.
        key: String,
        /// Its value.
        value: String,
    },
    /// A name with the robot's prefixes `bh_` or `wam_`.
    RobotName {
        /// The element.
        element: String,
        /// The name.
        name: String,
    },
    /// An `euler` or `axisangle` whose angle is no angle in radians.
    Angle {
        /// How the element is named.
        shown: String,
        /// `euler` or `axisangle`.
        key: String,
        /// The attribute's value.
        value: String,
        /// The first value that is not an angle in radians.
        bad: f64,
    },
    /// A `mass` or `density` that is not a positive finite number.
    MassValue {
        /// How the element is named.
        shown: String,
        /// `mass` or `density`.
        key: String,
        /// Its value as written.
        value: String,
    },
    /// Some geoms give a mass and this one does not.
    PartialMass(String),
    /// No geom gives a mass, and there is no `<inertial>`.
    NoMass,
    /// An object that carries other mesh files than its `<asset>` names.
    CarriedMeshes {
        /// The files it carries.
        carried: Vec<String>,
        /// The files its `<asset>` names.
        named: Vec<String>,
    },
    /// A mesh file that is not a binary STL facing outwards.
    Stl {
        /// The file.
        file: String,
        /// What is wrong.
        fault: StlFault,
    },
    /// A collision geom with other contact bits than the convention's.
    ContactBits {
        /// The geom's name (`#id` without one).
        geom: String,
        /// Its contype.
        contype: i32,
        /// Its conaffinity.
        conaffinity: i32,
    },
    /// The compiled mass is not positive finite.
    CompiledMass(f64),
    /// The compiled scene has no object body.
    NoObjectBody,
    /// The site `object_centre` is not at the compiled centre of mass.
    Centre {
        /// The site's position, object frame (m).
        site: [f64; 3],
        /// The compiled centre of mass, object frame (m).
        compiled: [f64; 3],
        /// How far apart, m.
        off: f64,
        /// The tolerance, m.
        tolerance: f64,
    },
    /// The object's extent is not finite.
    ExtentNotFinite,
    /// Wider than the hand spans along each axis (the extents, m; the span, m).
    TooWide {
        /// Its extent along x, y, z of the object frame, m.
        extent: [f64; 3],
        /// The hand's span, m.
        span: f64,
    },
    /// A file names its object otherwise than the embedded copy it carries.
    CarriesOther {
        /// The name the file gives.
        named: String,
        /// The name of the copy it carries.
        carried: String,
    },
    /// The embedded copy is damaged or was edited.
    Embedded(EmbeddedError),
    /// Its shape cannot be read from the compiled scene.
    Shape(ShapeError),
}

/// Why a mesh file is not the binary STL MuJoCo 2.2.2 reads, facing outwards.
#[derive(Debug, Clone, PartialEq)]
pub enum StlFault {
    /// No bytes.
    Empty,
    /// Fewer bytes than the header and count (the length).
    Short(usize),
    /// A length that does not match the triangle count (or fewer than 4 triangles).
    Count {
        /// Its length in bytes.
        len: usize,
        /// The count it gives.
        count: u64,
    },
    /// Vertices that are not finite.
    NotFinite,
    /// Turned inside out (its signed volume, m³).
    InsideOut(f64),
}

fn pos_text(p: &[f64; 3]) -> String {
    p.iter()
        .map(|v| {
            let t = format!("{v:.4}");
            let t = t.trim_end_matches('0').trim_end_matches('.');
            match t {
                "" | "-" | "-0" => "0".to_owned(),
                t => t.to_owned(),
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

impl fmt::Display for ObjectFault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ObjectFault::Name(name) => write!(
                f,
                "its name would be '{name}' (the file name without .xml): an object's name must be a plain \
                 name, not empty, '.' or '..', without folders or control characters (folders are named after \
                 it): rename the file, e.g. my_object.xml"
            ),
            ObjectFault::TooLarge { len, limit } => write!(
                f,
                "the object takes {} KiB as the files that carry it hold it (its text, its meshes in base64), \
                 more than the {} KiB an object may take, so that every grasp file, policy and checkpoint that \
                 carries it stays readable (docs/guarantees.md, \"Input limits\")",
                len.div_ceil(1024),
                limit >> 10
            ),
            ObjectFault::Empty => write!(
                f,
                "the file is empty (or only comments): an object file is a <mujoco> element holding the \
                 object's geoms and its site object_centre ({DOCS})"
            ),
            ObjectFault::Assets(n) => write!(
                f,
                "it has {n} <asset> elements: expected at most one, holding the <mesh> elements of its mesh \
                 geoms"
            ),
            ObjectFault::AssetNotClosed => write!(f, "its <asset> element is not closed"),
            ObjectFault::AssetHolds(name) => write!(
                f,
                "its <asset> holds a <{name}>: an object's <asset> may hold only the <mesh> elements of its \
                 mesh geoms (a primitive object has no <asset>: colour its geoms with rgba; {DOCS})"
            ),
            ObjectFault::AssetWithoutMesh => write!(
                f,
                "it has an <asset> without <mesh> elements: a primitive object has no <asset> (colour its \
                 geoms with rgba; {DOCS})"
            ),
            ObjectFault::MeshWithoutFile(tag) => write!(
                f,
                "its {tag} names no file: expected file=\"NAME.stl\", a binary STL beside the object file"
            ),
            ObjectFault::MeshFileName(file) => write!(
                f,
                "its mesh file '{file}': expected the bare name of a binary STL file beside the object file \
                 (NAME.stl, no folders)"
            ),
            ObjectFault::MeshScale { file, scale } => write!(
                f,
                "its mesh '{file}' has scale=\"{scale}\": expected positive finite factors (a negative one \
                 mirrors the mesh and turns it inside out; {DOCS})"
            ),
            ObjectFault::MeshTwice(file) => {
                write!(f, "its <asset> names the mesh file '{file}' twice")
            }
            ObjectFault::UnusedMesh { name, file } => write!(
                f,
                "its <mesh name=\"{name}\" file=\"{file}\"> is used by no geom: an object's <asset> holds only \
                 the meshes of its mesh geoms (drop it, or give a geom mesh=\"{name}\") ({DOCS})"
            ),
            ObjectFault::Include(file) => write!(
                f,
                "it has an <include file=\"{file}\">: an object file may name no other file but the binary STL \
                 files of its <mesh> elements (the object is what its file and meshes hold, and their digest \
                 covers nothing else): put the included elements into the object file ({DOCS})"
            ),
            ObjectFault::Compiler => write!(
                f,
                "it has a <compiler>: the object is compiled with the scene's compiler, which reads euler and \
                 axisangle in radians (angle=\"radian\"); write the angles in radians and drop the <compiler> \
                 ({DOCS})"
            ),
            ObjectFault::NotRigid { element, shown } => write!(
                f,
                "it has a <{element}> ({shown}): an object is one rigid body, the scene's body `object` with \
                 its free joint, so its file holds only geoms, sites and at most an <inertial> (a child body's \
                 geoms would escape the planner and the checks): put every geom directly into the file, moved \
                 with pos/quat/euler ({DOCS})"
            ),
            ObjectFault::FileAttribute { shown, key, value } => write!(
                f,
                "its {shown} has {key}=\"{value}\": an object file may name no other file but the binary STL \
                 files of the <mesh> elements in its <asset> ({DOCS})"
            ),
            ObjectFault::RobotName { element, name } => write!(
                f,
                "its {element} is named '{name}': the names bh_… and wam_… are the robot's (hand and arm); \
                 name it otherwise ({DOCS})"
            ),
            ObjectFault::Angle {
                shown,
                key,
                value,
                bad,
            } => write!(
                f,
                "its {shown} has {key}=\"{value}\": angles are read in radians (the scene's <compiler \
                 angle=\"radian\">), and {bad} is not an angle in radians (more than a turn, 2π); if it is in \
                 degrees, write it in radians (degrees × π / 180: 90° is 1.5708) ({DOCS})"
            ),
            ObjectFault::MassValue { shown, key, value } => write!(
                f,
                "its {shown} has {key}=\"{value}\": expected a positive finite number ({}; MuJoCo 2.2.2 would \
                 take a non-number for no {key} and weigh the geom at 1000 kg/m³) ({DOCS})",
                if key == "mass" { "kg" } else { "kg/m³" }
            ),
            ObjectFault::PartialMass(geom) => write!(
                f,
                "its {geom} gives no mass: set mass=\"…\" (kg) or density on every geom, or give the object an \
                 <inertial>; without one MuJoCo weighs that geom at 1000 kg/m³ (water) ({DOCS})"
            ),
            ObjectFault::NoMass => write!(
                f,
                "it gives no mass: set mass=\"…\" (kg) on its geoms (the shipped objects weigh 0.3 kg), or \
                 density, or an <inertial>; MuJoCo's default density of 1000 kg/m³ (water) is not a deliberate \
                 mass ({DOCS})"
            ),
            ObjectFault::CarriedMeshes { carried, named } => write!(
                f,
                "it holds the mesh files {carried:?}, but its <asset> names {named:?}: an object carries \
                 exactly the mesh files its <asset> names"
            ),
            ObjectFault::Stl { file, fault } => {
                const EXPECT: &str = "expected a binary STL file (docs/objects.md)";
                match fault {
                    StlFault::Empty => write!(f, "its mesh file {file} is empty: {EXPECT}"),
                    StlFault::Short(len) => write!(
                        f,
                        "its mesh file {file} has {len} bytes, fewer than a binary STL's 84-byte header and \
                         count: {EXPECT}"
                    ),
                    StlFault::Count { len, count } => write!(
                        f,
                        "its mesh file {file} has {len} bytes and says it holds {count} triangles (a closed \
                         binary STL has at least 4 triangles of 50 bytes after its 84-byte header): {EXPECT}"
                    ),
                    StlFault::NotFinite => write!(
                        f,
                        "its mesh file {file} has vertices that are not finite numbers: {EXPECT}"
                    ),
                    StlFault::InsideOut(volume) => write!(
                        f,
                        "its mesh file {file} is turned inside out (signed volume {:.3} cm³): its triangles \
                         must face outwards (their vertices counter-clockwise seen from outside); reverse each \
                         triangle's vertex order ({DOCS})",
                        volume * 1e6
                    ),
                }
            }
            ObjectFault::ContactBits {
                geom,
                contype,
                conaffinity,
            } => {
                let default = if (*contype, *conaffinity) == (1, 1) {
                    " (MuJoCo's default: the object would rest on the table box, a single rocking contact, \
                     and miss the support plane)"
                } else {
                    ""
                };
                write!(
                    f,
                    "geom {geom} has contype {contype} / conaffinity {conaffinity}{default}: expected \
                     contype=\"8\" conaffinity=\"16\" on every collision geom (arm and hand touch bit 8, the \
                     table's support plane is contype 16), or contype=\"0\" conaffinity=\"0\" for a \
                     visual-only geom ({DOCS})"
                )
            }
            ObjectFault::CompiledMass(mass) => write!(
                f,
                "MuJoCo compiles its mass to {mass} kg: expected a positive finite mass ({DOCS})"
            ),
            ObjectFault::NoObjectBody => write!(f, "the scene has no object body"),
            ObjectFault::Centre {
                site,
                compiled,
                off,
                tolerance,
            } => write!(
                f,
                "its site object_centre is at pos=\"{}\", {:.1} mm from the centre of mass MuJoCo 2.2.2 \
                 compiles from its geoms, pos=\"{}\": put the site there (<site name=\"object_centre\" \
                 pos=\"{}\" …/>; at most {:.0} mm off) ({DOCS})",
                pos_text(site),
                off * 1e3,
                pos_text(compiled),
                pos_text(compiled),
                tolerance * 1e3
            ),
            ObjectFault::ExtentNotFinite => write!(f, "the object's extent is not finite"),
            ObjectFault::TooWide { extent, span } => write!(
                f,
                "it measures {:.2} × {:.2} × {:.2} m: the BarrettHand spans at most {span} m with its fingers \
                 open, so it cannot close around the object along any of its axes ({DOCS})",
                extent[0], extent[1], extent[2]
            ),
            ObjectFault::CarriesOther { named, carried } => write!(
                f,
                "the file names its object '{named}' but carries '{carried}'"
            ),
            ObjectFault::Embedded(e) => write!(f, "{e}"),
            ObjectFault::Shape(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ObjectFault {}

impl From<EmbeddedError> for ObjectFault {
    fn from(e: EmbeddedError) -> Self {
        ObjectFault::Embedded(e)
    }
}

impl From<ShapeError> for ObjectFault {
    fn from(e: ShapeError) -> Self {
        ObjectFault::Shape(e)
    }
}

/// Why a scene's object cannot be read as an [`super::ObjectShape`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShapeError {
    /// No site `object_centre`.
    #[error("the object defines no site `object_centre` (its centre of mass)")]
    NoCentre,
    /// MuJoCo failed placing the object (its message).
    #[error("{0}")]
    Simulation(String),
    /// The hand has no geoms.
    #[error("the hand has no geoms")]
    HandWithoutGeoms,
    /// A geom id out of the model's range.
    #[error("bad geom id")]
    BadGeomId,
    /// A geom of a kind the planner does not support.
    #[error(
        "object geom {name} is a {kind:?}: the planner supports boxes, cylinders, capsules, spheres, \
         ellipsoids and meshes"
    )]
    Unsupported {
        /// The geom's name.
        name: String,
        /// Its kind.
        kind: GeomKind,
    },
    /// A mesh geom whose mesh has no vertices.
    #[error("object geom {0}: its mesh has no vertices")]
    MeshWithoutVertices(String),
    /// No geom the hand can touch.
    #[error("the object has no geom the hand can touch")]
    NoTouchableGeom,
}

impl From<crate::mujoco::Error> for ShapeError {
    fn from(e: crate::mujoco::Error) -> Self {
        ShapeError::Simulation(e.to_string())
    }
}

/// How a scene's object differs from the one expected (a policy's).
#[derive(Debug, Clone, PartialEq)]
pub enum ShapeDifference {
    /// Another number of collision geoms (found, expected).
    GeomCount(usize, usize),
    /// Geom `index` is of another kind (found, expected).
    Kind {
        /// The geom's index.
        index: usize,
        /// The kind found.
        found: GeomKind,
        /// The kind expected.
        expected: GeomKind,
    },
    /// Geom `index` has another size, place or mesh.
    Geom {
        /// The geom's index.
        index: usize,
        /// Its kind (found).
        kind: GeomKind,
        /// The size and position found.
        found: ([f64; 3], [f64; 3]),
        /// The size and position expected.
        expected: ([f64; 3], [f64; 3]),
    },
    /// Another centre (site `object_centre`).
    Centre,
    /// The scene cannot be read as an object shape.
    Unreadable(ShapeError),
    /// The object stands elsewhere (found, expected; m).
    Place([f64; 3], [f64; 3]),
}

impl fmt::Display for ShapeDifference {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShapeDifference::GeomCount(found, expected) => write!(
                f,
                "its object has {found} collision geoms, the policy's has {expected}"
            ),
            ShapeDifference::Kind {
                index,
                found,
                expected,
            } => write!(
                f,
                "object geom {index} is a {found:?}, the policy's is a {expected:?}"
            ),
            ShapeDifference::Geom {
                index,
                kind,
                found,
                expected,
            } => write!(
                f,
                "object geom {index} ({kind:?}) has size {:?} at {:?}, the policy's {:?} at {:?}",
                found.0,
                found.1.as_slice(),
                expected.0,
                expected.1.as_slice()
            ),
            ShapeDifference::Centre => {
                write!(f, "its object's centre (site object_centre) differs")
            }
            ShapeDifference::Unreadable(e) => write!(f, "{e}"),
            ShapeDifference::Place(found, expected) => write!(
                f,
                "its object stands at {:?}, the policy's at {:?}",
                found.as_slice(),
                expected.as_slice()
            ),
        }
    }
}

impl std::error::Error for ShapeDifference {}
