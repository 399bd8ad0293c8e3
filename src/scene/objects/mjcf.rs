//! The text surgery that puts an object into the template scene: an object file split into its fragment,
//! its `<mesh>` assets and the mesh files they name (comments ignored), and the scene MJCF with the
//! template's object include, nominal pose and model name replaced. MuJoCo 2.2.2 then compiles the result
//! from memory ([`super`]).
//!
//! The checks that the text shows are made here, before MuJoCo reads anything (`check_elements`): no file
//! but the `<asset>`'s meshes (an `<include>` would be followed on disk, outside the digest), no
//! `<compiler>`, one rigid body, angles in radians, masses that are positive finite numbers on every geom,
//! none of the robot's name prefixes, every mesh used; and the mesh files' own (`check_stl`): a non-empty
//! binary STL that faces outwards.

use super::fault::{ObjectFault, StlFault};

/// The template scene, in `models/`.
pub(crate) const TEMPLATE_SCENE: &str = "scene_cylinder.xml";

/// The include of the template's object.
const TEMPLATE_INCLUDE: &str = "objects/cylinder.xml";
/// The template's nominal object pose as written in its body, site and keyframes.
const TEMPLATE_POSE: &str = "0.70 0 0.78";
/// How many times [`TEMPLATE_POSE`] appears (body, site `object_nominal`, keyframes `home` and `pregrasp`).
const TEMPLATE_POSE_COUNT: usize = 4;
/// Name of the object file inside the virtual file system.
pub(super) const VFS_OBJECT: &str = "pi2grasp_object.xml";

/// An object file split for the scene: the fragment without its `<asset>`, the `<mesh>` elements of that
/// `<asset>` (for the scene's own `<asset>`), and the mesh files they name.
pub(super) struct ObjectParts {
    pub(super) fragment: String,
    pub(super) assets: String,
    pub(super) mesh_files: Vec<String>,
    /// Whether the text gives a mass (`mass`, `density` or `<inertial>`).
    pub(super) has_mass: bool,
}

/// The text with its comments blanked out (same length, so positions match the original).
pub(super) fn blank_comments(xml: &str) -> String {
    let mut out = xml.as_bytes().to_vec();
    let mut from = 0;
    while let Some(start) = xml[from..].find("<!--").map(|i| i + from) {
        let end = xml[start..]
            .find("-->")
            .map(|i| start + i + 3)
            .unwrap_or(xml.len());
        for b in &mut out[start..end] {
            if !b.is_ascii_whitespace() {
                *b = b' ';
            }
        }
        from = end;
    }
    // Only ASCII bytes were replaced by ASCII spaces: the text stays UTF-8.
    String::from_utf8(out).unwrap_or_default()
}

/// The value of attribute `key` in an element's text (`<mesh name="a" file='b.stl'/>`).
pub(super) fn attribute(element: &str, key: &str) -> Option<String> {
    let bytes = element.as_bytes();
    let mut from = 0;
    while let Some(i) = element[from..].find(key).map(|i| i + from) {
        let before_ok = i > 0 && bytes[i - 1].is_ascii_whitespace();
        let rest = element[i + key.len()..].trim_start();
        if before_ok {
            if let Some(rest) = rest.strip_prefix('=') {
                let rest = rest.trim_start();
                if let Some(q) = rest.chars().next().filter(|c| *c == '"' || *c == '\'') {
                    let value = &rest[1..];
                    return value.find(q).map(|e| value[..e].to_owned());
                }
            }
        }
        from = i + key.len();
    }
    None
}

/// The start tags `<name …>` of the elements called `name` in a (comment-blanked) text.
pub(super) fn start_tags<'a>(text: &'a str, name: &str) -> Vec<&'a str> {
    let open = format!("<{name}");
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(i) = text[from..].find(&open).map(|i| i + from) {
        let after = text[i + open.len()..].chars().next();
        let end = text[i..].find('>').map(|e| i + e + 1).unwrap_or(text.len());
        if matches!(after, Some(c) if c.is_ascii_whitespace() || c == '>' || c == '/') {
            out.push(&text[i..end]);
        }
        from = end.max(i + open.len());
    }
    out
}

/// Splits an object file (see [`ObjectParts`]) and checks what can be checked in its text: at most one
/// `<asset>`, holding only `<mesh>` elements, each naming a binary STL file beside the object file by a
/// bare name. Whether it gives a mass is checked once it compiles ([`load_object_source`]).
pub(super) fn split_object(xml: &str) -> Result<ObjectParts, ObjectFault> {
    let text = blank_comments(xml);
    if text.trim().is_empty() {
        return Err(ObjectFault::Empty);
    }
    let tags = start_tags(&text, "asset");
    let mut fragment = xml.to_owned();
    let mut assets = String::new();
    let mut mesh_files = Vec::new();
    match tags.len() {
        0 => {}
        1 => {
            let start = text.find(tags[0]).unwrap_or(0);
            let open_end = start + tags[0].len();
            let (inner, end) = if tags[0].ends_with("/>") {
                (open_end..open_end, open_end)
            } else {
                let close = text[open_end..]
                    .find("</asset>")
                    .map(|i| open_end + i)
                    .ok_or(ObjectFault::AssetNotClosed)?;
                (open_end..close, close + "</asset>".len())
            };
            let blank_inner = &text[inner.clone()];
            let mut rest = blank_inner;
            while let Some(i) = rest.find('<') {
                let tag = &rest[i + 1..];
                let name_end = tag
                    .find(|c: char| c.is_ascii_whitespace() || c == '/' || c == '>')
                    .unwrap_or(tag.len());
                let name = &tag[..name_end];
                if name != "mesh" && !name.is_empty() {
                    return Err(ObjectFault::AssetHolds(name.to_owned()));
                }
                rest = &tag[name_end..];
            }
            let meshes = start_tags(blank_inner, "mesh");
            if meshes.is_empty() {
                return Err(ObjectFault::AssetWithoutMesh);
            }
            for m in &meshes {
                let file = attribute(m, "file")
                    .ok_or_else(|| ObjectFault::MeshWithoutFile((*m).to_owned()))?;
                if file.contains(['/', '\\'])
                    || file.starts_with('.')
                    || !file.to_ascii_lowercase().ends_with(".stl")
                    || RESERVED_NAMES.contains(&file.as_str())
                {
                    return Err(ObjectFault::MeshFileName(file));
                }
                if let Some(scale) = attribute(m, "scale") {
                    // A negative factor mirrors the mesh, which turns it inside out as MuJoCo reads it.
                    let ok = scale
                        .split_ascii_whitespace()
                        .all(|v| v.parse::<f64>().is_ok_and(|v| v.is_finite() && v > 0.0));
                    if !ok {
                        return Err(ObjectFault::MeshScale { file, scale });
                    }
                }
                if mesh_files.contains(&file) {
                    return Err(ObjectFault::MeshTwice(file));
                }
                mesh_files.push(file);
            }
            assets = xml[inner].to_owned();
            fragment = format!("{}{}", &xml[..start], &xml[end..]);
        }
        n => return Err(ObjectFault::Assets(n)),
    }
    let blank = blank_comments(&fragment);
    let has_mass = check_elements(&blank, &mesh_names(&text))?;
    Ok(ObjectParts {
        fragment,
        assets,
        mesh_files,
        has_mass,
    })
}

/// One element's start tag in a comment-blanked text: its name and the tag's text.
struct Element<'a> {
    name: &'a str,
    tag: &'a str,
}

impl Element<'_> {
    /// How a message names it: `geom object_geom`, or `<geom>` when it has no name.
    fn shown(&self) -> String {
        match attribute(self.tag, "name") {
            Some(n) => format!("{} {n}", self.name),
            None => format!("<{}>", self.name),
        }
    }
}

/// Every element's start tag, in order (declarations `<!…>`, `<?…?>` and end tags skipped).
fn elements(text: &str) -> Vec<Element<'_>> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(i) = text[from..].find('<').map(|i| i + from) {
        let rest = &text[i + 1..];
        let name_len = rest
            .find(|c: char| c.is_ascii_whitespace() || c == '/' || c == '>')
            .unwrap_or(rest.len());
        let end = text[i..].find('>').map(|e| i + e + 1).unwrap_or(text.len());
        let name = &rest[..name_len];
        if !name.is_empty() && !name.starts_with(['!', '?']) {
            out.push(Element {
                name,
                tag: &text[i..end],
            });
        }
        from = end.max(i + 1);
    }
    out
}

/// The names of an element's attributes, in order.
fn attribute_names(tag: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let body = tag.trim_start_matches('<');
    let mut rest = body
        .find(|c: char| c.is_ascii_whitespace())
        .map(|i| &body[i..])
        .unwrap_or("");
    loop {
        rest = rest.trim_start();
        let Some(eq) = rest.find('=') else { break };
        out.push(rest[..eq].trim());
        let value = rest[eq + 1..].trim_start();
        let Some(q) = value.chars().next().filter(|c| *c == '"' || *c == '\'') else {
            break;
        };
        match value[1..].find(q) {
            Some(e) => rest = &value[e + 2..],
            None => break,
        }
    }
    out
}

/// The mesh names an object's `<asset>` defines (a `<mesh>` without `name` is named by its file's stem, as
/// MuJoCo 2.2.2 does), with the file each names.
fn mesh_names(text: &str) -> Vec<(String, String)> {
    start_tags(text, "mesh")
        .into_iter()
        .map(|m| {
            let file = attribute(m, "file").unwrap_or_default();
            let stem = file.rsplit_once('.').map(|(s, _)| s).unwrap_or(&file);
            (
                attribute(m, "name").unwrap_or_else(|| stem.to_owned()),
                file,
            )
        })
        .collect()
}

/// The largest plausible angle in radians: a turn, with 1 % to spare. MuJoCo 2.2.2 takes any value, so a
/// `euler="0 90 0"` meant in degrees would silently turn the geom by 90 rad.
const MAX_RADIANS: f64 = std::f64::consts::TAU * 1.01;

/// The checks of an object's elements that its text shows (the fragment without its `<asset>`, comments
/// blanked; `meshes` the mesh names and files its `<asset>` defines): no reference to any file (an
/// `<include>`, a `file…` attribute: only the `<asset>`'s meshes are read, and the digest covers only them),
/// no `<compiler>`, one rigid body (no child `<body>`, no joint), angles in radians, masses and densities
/// that are positive finite numbers, no name with the robot's prefixes `bh_`/`wam_`, and every mesh used by
/// a geom. Returns whether the object gives its mass: an `<inertial>`, or a `mass` or `density` on every geom
/// (`Ok(false)` if no geom does; an error naming the geom if only some do).
fn check_elements(text: &str, meshes: &[(String, String)]) -> Result<bool, ObjectFault> {
    let all = elements(text);
    let mut used_meshes = Vec::new();
    let mut has_inertial = false;
    let (mut with_mass, mut without_mass) = (0usize, None);
    for e in &all {
        match e.name {
            "include" => {
                let file = attribute(e.tag, "file").unwrap_or_default();
                return Err(ObjectFault::Include(file));
            }
            "compiler" => return Err(ObjectFault::Compiler),
            "body" | "joint" | "freejoint" => {
                return Err(ObjectFault::NotRigid {
                    element: e.name.to_owned(),
                    shown: e.shown(),
                })
            }
            "inertial" => has_inertial = true,
            _ => {}
        }
        for key in attribute_names(e.tag) {
            let value = attribute(e.tag, key).unwrap_or_default();
            if key.starts_with("file") {
                return Err(ObjectFault::FileAttribute {
                    shown: e.shown(),
                    key: key.to_owned(),
                    value,
                });
            }
            if key == "name" && (value.starts_with("bh_") || value.starts_with("wam_")) {
                return Err(ObjectFault::RobotName {
                    element: e.name.to_owned(),
                    name: value,
                });
            }
        }
        for key in ["euler", "axisangle"] {
            let Some(value) = attribute(e.tag, key) else {
                continue;
            };
            let numbers: Vec<f64> = value
                .split_ascii_whitespace()
                .map(|v| v.parse::<f64>().unwrap_or(f64::NAN))
                .collect();
            let angles = if key == "euler" {
                &numbers[..]
            } else {
                &numbers[numbers.len().min(3)..]
            };
            if let Some(bad) = angles.iter().find(|a| a.is_nan() || a.abs() > MAX_RADIANS) {
                return Err(ObjectFault::Angle {
                    shown: e.shown(),
                    key: key.to_owned(),
                    value,
                    bad: *bad,
                });
            }
        }
        if matches!(e.name, "geom" | "inertial") {
            let mut gives = false;
            for key in ["mass", "density"] {
                let Some(value) = attribute(e.tag, key) else {
                    continue;
                };
                let v: f64 = value.trim().parse().unwrap_or(f64::NAN);
                if !(v.is_finite() && v > 0.0) {
                    return Err(ObjectFault::MassValue {
                        shown: e.shown(),
                        key: key.to_owned(),
                        value,
                    });
                }
                gives = true;
            }
            if e.name == "geom" {
                if gives {
                    with_mass += 1;
                } else if without_mass.is_none() {
                    without_mass = Some(e.shown());
                }
                if let Some(m) = attribute(e.tag, "mesh") {
                    used_meshes.push(m);
                }
            }
        }
    }
    for (name, file) in meshes {
        if !used_meshes.contains(name) {
            return Err(ObjectFault::UnusedMesh {
                name: name.clone(),
                file: file.clone(),
            });
        }
    }
    if has_inertial {
        return Ok(true);
    }
    match without_mass {
        Some(geom) if with_mass > 0 => Err(ObjectFault::PartialMass(geom)),
        _ => Ok(with_mass > 0),
    }
}

/// File names the generated scene's virtual file system uses itself.
pub(super) const RESERVED_NAMES: [&str; 5] = [
    VFS_OBJECT,
    "wam7.xml",
    "bhand_body.xml",
    "bhand.xml",
    "pi2grasp_model.xml",
];

/// The scene MJCF for an object: the template with the object include replaced by [`VFS_OBJECT`], the
/// object's `<mesh>` elements added to the scene's `<asset>`, and the object's nominal centre at height `z`.
pub(super) fn scene_text(
    template: &str,
    name: &str,
    assets: &str,
    z: f64,
) -> Result<String, TemplateFault> {
    let include = format!("<include file=\"{TEMPLATE_INCLUDE}\"/>");
    if template.matches(&include).count() != 1 {
        return Err(TemplateFault::Include { include });
    }
    if template.matches(TEMPLATE_POSE).count() != TEMPLATE_POSE_COUNT {
        return Err(TemplateFault::Pose);
    }
    if template.matches("<asset>").count() != 1 {
        return Err(TemplateFault::Asset);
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
    let mut text = template
        .replace(&include, &format!("<include file=\"{VFS_OBJECT}\"/>"))
        .replace(TEMPLATE_POSE, &format!("0.70 0 {z:.6}"))
        .replace(
            "model=\"pi2grasp_scene_cylinder\"",
            &format!("model=\"pi2grasp_scene_{safe_name}\""),
        );
    if !assets.trim().is_empty() {
        text = text.replace("<asset>", &format!("<asset>{assets}"));
    }
    Ok(text)
}

/// Checks a mesh file as MuJoCo 2.2.2 will read it, a binary STL (80-byte header, a triangle count, 50 bytes
/// per triangle: normal, three vertices as little-endian `f32`, 2 attribute bytes): not empty, the size its
/// count gives, finite vertices, and facing outwards. MuJoCo 2.2.2 takes an inside-out mesh (every triangle's
/// vertices in clockwise order seen from outside) without a word and gives it the mass of its hull; its
/// signed volume, Σ v₀ · (v₁ × v₂) / 6 over the triangles, is then negative, and it is refused here.
pub(super) fn check_stl(file: &str, bytes: &[u8]) -> Result<(), ObjectFault> {
    let fault = |fault: StlFault| ObjectFault::Stl {
        file: file.to_owned(),
        fault,
    };
    if bytes.is_empty() {
        return Err(fault(StlFault::Empty));
    }
    if bytes.len() < 84 {
        return Err(fault(StlFault::Short(bytes.len())));
    }
    let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
    if 84 + 50 * count != bytes.len() as u64 || count < 4 {
        return Err(fault(StlFault::Count {
            len: bytes.len(),
            count,
        }));
    }
    let vertex = |t: &[u8], k: usize| -> [f64; 3] {
        std::array::from_fn(|j| {
            let o = 12 + 12 * k + 4 * j;
            f32::from_le_bytes([t[o], t[o + 1], t[o + 2], t[o + 3]]) as f64
        })
    };
    let mut volume = 0.0;
    for t in bytes[84..].chunks_exact(50) {
        let [a, b, c] = [vertex(t, 0), vertex(t, 1), vertex(t, 2)];
        let cross = [
            b[1] * c[2] - b[2] * c[1],
            b[2] * c[0] - b[0] * c[2],
            b[0] * c[1] - b[1] * c[0],
        ];
        volume += (a[0] * cross[0] + a[1] * cross[1] + a[2] * cross[2]) / 6.0;
    }
    if !volume.is_finite() {
        return Err(fault(StlFault::NotFinite));
    }
    if volume <= 0.0 {
        return Err(fault(StlFault::InsideOut(volume)));
    }
    Ok(())
}

/// Why the template scene (`models/scene_cylinder.xml`) is not as the object loader expects.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TemplateFault {
    /// Not exactly one include of the template's object (the include expected).
    #[error("{}: expected one `{include}`", TEMPLATE_SCENE)]
    Include {
        /// The include expected.
        include: String,
    },
    /// The nominal pose not the expected number of times.
    #[error(
        "{}: expected the nominal pose `{}` {} times",
        TEMPLATE_SCENE,
        TEMPLATE_POSE,
        TEMPLATE_POSE_COUNT
    )]
    Pose,
    /// Not exactly one `<asset>`.
    #[error("{}: expected one `<asset>`", TEMPLATE_SCENE)]
    Asset,
    /// Its object cannot be read as a shape.
    #[error(transparent)]
    Shape(#[from] super::fault::ShapeError),
}
