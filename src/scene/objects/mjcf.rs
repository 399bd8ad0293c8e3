//! The text surgery that puts an object into the template scene: an object file split into its fragment,
//! its `<mesh>` assets and the mesh files they name (comments ignored), and the scene MJCF with the
//! template's object include, nominal pose and model name replaced. MuJoCo 2.2.2 then compiles the result
//! from memory ([`super`]).

use super::{
    ObjectError, TEMPLATE_INCLUDE, TEMPLATE_POSE, TEMPLATE_POSE_COUNT, TEMPLATE_SCENE, VFS_OBJECT,
};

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
pub(super) fn split_object(xml: &str) -> Result<ObjectParts, String> {
    let text = blank_comments(xml);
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
                    .ok_or("its <asset> element is not closed")?;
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
                    return Err(format!(
                        "its <asset> holds a <{name}>: an object's <asset> may hold only the <mesh> elements \
                         of its mesh geoms (a primitive object has no <asset>: colour its geoms with rgba; \
                         docs/objects.md)"
                    ));
                }
                rest = &tag[name_end..];
            }
            let meshes = start_tags(blank_inner, "mesh");
            if meshes.is_empty() {
                return Err(
                    "it has an <asset> without <mesh> elements: a primitive object has no <asset> \
                     (colour its geoms with rgba; docs/objects.md)"
                        .into(),
                );
            }
            for m in &meshes {
                let file = attribute(m, "file").ok_or_else(|| {
                    format!("its {m} names no file: expected file=\"NAME.stl\", a binary STL beside the object file")
                })?;
                if file.contains(['/', '\\'])
                    || file.starts_with('.')
                    || !file.to_ascii_lowercase().ends_with(".stl")
                    || RESERVED_NAMES.contains(&file.as_str())
                {
                    return Err(format!(
                        "its mesh file '{file}': expected the bare name of a binary STL file beside the object \
                         file (NAME.stl, no folders)"
                    ));
                }
                if mesh_files.contains(&file) {
                    return Err(format!("its <asset> names the mesh file '{file}' twice"));
                }
                mesh_files.push(file);
            }
            assets = xml[inner].to_owned();
            fragment = format!("{}{}", &xml[..start], &xml[end..]);
        }
        n => {
            return Err(format!(
                "it has {n} <asset> elements: expected at most one, holding the <mesh> elements of its mesh geoms"
            ))
        }
    }
    let blank = blank_comments(&fragment);
    let has_mass = blank.contains("mass=")
        || blank.contains("density=")
        || !start_tags(&blank, "inertial").is_empty();
    Ok(ObjectParts {
        fragment,
        assets,
        mesh_files,
        has_mass,
    })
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
) -> Result<String, ObjectError> {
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
    if template.matches("<asset>").count() != 1 {
        return Err(template_error("expected one `<asset>`"));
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
