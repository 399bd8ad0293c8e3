//! # The files shipped inside the binary
//!
//! The models (`models/`) and the experiment files (`experiments/`) are compiled into the binary: `build.rs`
//! lists both folders at build time and embeds every file, so a `cargo install`ed or moved binary needs no
//! source tree. A shipped file is named by a path with the prefix [`PREFIX`]:
//! `pi2grasp:models/scene_cylinder.xml`, `pi2grasp:models/objects/h-shape.xml`,
//! `pi2grasp:experiments/fig3.toml`. Every loader of models and experiment files in the crate goes through
//! [`read`], which serves those names from memory and any other path from disk (the user's `--model PATH`,
//! `--experiments DIR`, object files).
//!
//! A shipped scene is compiled from memory ([`compile_model`]): the scene and every file it includes,
//! directly or nested (found by following `<include file="…"/>` through the embedded models, relative to
//! the scene's folder as MuJoCo 2.2.2 resolves them), go into one MuJoCo virtual file system.
//!
//! ## References
//! - MuJoCo 2.2.2 documentation, *XML Reference: include* and *API: Virtual file system*
//!   (`mj_defaultVFS`, `mj_makeEmptyFileVFS`, `mj_loadXML`).

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use crate::mujoco::{Error, Model, Result};

mod embedded {
    include!(concat!(env!("OUT_DIR"), "/shipped.rs"));
}

/// The prefix of the names of shipped files.
pub const PREFIX: &str = "pi2grasp:";

/// The shipped `models/` folder: `pi2grasp:models`.
pub fn models_dir() -> PathBuf {
    PathBuf::from(format!("{PREFIX}models"))
}

/// The shipped `experiments/` folder: `pi2grasp:experiments`.
pub fn experiments_dir() -> PathBuf {
    PathBuf::from(format!("{PREFIX}experiments"))
}

/// The embedded files of a shipped folder (`models` or `experiments`): paths relative to it, with `/`.
pub fn list(folder: &str) -> Vec<&'static str> {
    table(folder)
        .map(|t| t.iter().map(|(name, _)| *name).collect())
        .unwrap_or_default()
}

fn table(folder: &str) -> Option<&'static [(&'static str, &'static [u8])]> {
    match folder {
        "models" => Some(embedded::MODELS),
        "experiments" => Some(embedded::EXPERIMENTS),
        _ => None,
    }
}

/// Whether `path` names a shipped file or folder (starts with [`PREFIX`]).
pub(crate) fn is_shipped(path: &Path) -> bool {
    path.to_str().is_some_and(|s| s.starts_with(PREFIX))
}

/// The folder and the normalised relative path of a shipped name (`.` and empty components dropped, `..`
/// applied).
fn split(path: &Path) -> Option<(&'static str, String)> {
    let rest = path.to_str()?.strip_prefix(PREFIX)?;
    let mut parts: Vec<&str> = Vec::new();
    for c in rest.split('/') {
        match c {
            "" | "." => {}
            ".." => {
                parts.pop()?;
            }
            c => parts.push(c),
        }
    }
    if parts.is_empty() {
        return None;
    }
    let folder = match parts.remove(0) {
        "models" => "models",
        "experiments" => "experiments",
        _ => return None,
    };
    Some((folder, parts.join("/")))
}

/// The contents of a shipped file, if `path` names one.
pub fn get(path: &Path) -> Option<&'static [u8]> {
    let (folder, rel) = split(path)?;
    table(folder)?
        .iter()
        .find(|(name, _)| *name == rel)
        .map(|(_, bytes)| *bytes)
}

/// Whether `path` is a shipped file or a file on disk.
pub fn is_file(path: &Path) -> bool {
    if is_shipped(path) {
        get(path).is_some()
    } else {
        path.is_file()
    }
}

/// Reads a shipped file (from memory) or any other file (from disk).
pub fn read(path: &Path) -> std::io::Result<Cow<'static, [u8]>> {
    if !is_shipped(path) {
        return std::fs::read(path).map(Cow::Owned);
    }
    get(path).map(Cow::Borrowed).ok_or_else(|| {
        let known = match split(path) {
            Some((folder, _)) => {
                // The folder's own files by name; its subfolders (the objects) by folder, so the list stays
                // short enough to read in an error message.
                let files = list(folder);
                let mut shown: Vec<String> = files
                    .iter()
                    .filter(|f| !f.contains('/'))
                    .map(|f| format!("{PREFIX}{folder}/{f}"))
                    .collect();
                let mut subs: Vec<&str> = files
                    .iter()
                    .filter_map(|f| f.split_once('/'))
                    .map(|s| s.0)
                    .collect();
                subs.dedup();
                shown.extend(subs.iter().map(|d| format!("{PREFIX}{folder}/{d}/…")));
                format!("; the shipped {folder} are {}", shown.join(", "))
            }
            None => format!("; shipped files are named {PREFIX}models/… or {PREFIX}experiments/…"),
        };
        std::io::Error::new(
            std::io::ErrorKind::NotFound,
            format!("no such file shipped with pi2grasp{known}"),
        )
    })
}

/// [`read`] as UTF-8 text.
pub fn read_to_string(path: &Path) -> std::io::Result<String> {
    let bytes = read(path)?;
    String::from_utf8(bytes.into_owned())
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e.to_string()))
}

/// The `file` attributes of the `<include>` elements of an MJCF text, outside comments.
fn includes(xml: &str) -> Vec<String> {
    let mut text = String::with_capacity(xml.len());
    let mut rest = xml;
    while let Some(start) = rest.find("<!--") {
        text.push_str(&rest[..start]);
        rest = match rest[start..].find("-->") {
            Some(end) => &rest[start + end + 3..],
            None => "",
        };
    }
    text.push_str(rest);
    let mut out = Vec::new();
    let mut rest = text.as_str();
    while let Some(start) = rest.find("<include") {
        rest = &rest[start + "<include".len()..];
        let element = &rest[..rest.find('>').unwrap_or(rest.len())];
        for quote in ['"', '\''] {
            let key = format!("file={quote}");
            if let Some(k) = element.find(&key) {
                let value = &element[k + key.len()..];
                if let Some(end) = value.find(quote) {
                    out.push(value[..end].to_owned());
                }
            }
        }
    }
    out
}

/// Compiles a shipped scene (`pi2grasp:models/…`) from memory, with every shipped file it includes.
pub fn compile_model(path: &Path) -> Result<Model> {
    let shown = path.display().to_string();
    let not_found = |what: &str, e: std::io::Error| Error::Io {
        path: what.to_owned(),
        reason: e,
    };
    let (folder, rel) = split(path).ok_or_else(|| {
        not_found(
            &shown,
            std::io::Error::new(
                std::io::ErrorKind::NotFound,
                format!("not a shipped model; shipped models are named {PREFIX}models/…"),
            ),
        )
    })?;
    if folder != "models" {
        return Err(Error::Invalid(format!(
            "{shown} is not a model: shipped models are named {PREFIX}models/…"
        )));
    }
    let main = read(path).map_err(|e| not_found(&shown, e))?;
    // MuJoCo 2.2.2 resolves every include, nested ones too, against the main file's folder.
    let base = match rel.rfind('/') {
        Some(i) => format!("{PREFIX}models/{}/", &rel[..i]),
        None => format!("{PREFIX}models/"),
    };
    let bare = |name: &str| name.rsplit('/').next().unwrap_or(name).to_owned();
    let mut files: Vec<(String, String, &'static [u8])> = Vec::new(); // (full name, bare name, bytes)
    let mut todo = vec![String::from_utf8_lossy(&main).into_owned()];
    while let Some(text) = todo.pop() {
        for inc in includes(&text) {
            let full = format!("{base}{inc}");
            let Some(bytes) = get(Path::new(&full)) else {
                // Not shipped: MuJoCo reports the missing include itself.
                continue;
            };
            let name = bare(&inc);
            match files.iter().find(|(_, b, _)| *b == name) {
                Some((f, _, _)) if *f == full => continue,
                Some((f, _, _)) => {
                    return Err(Error::Invalid(format!(
                        "{shown}: includes {f} and {full}, which MuJoCo's virtual file system cannot tell apart (same file name)"
                    )))
                }
                None => {}
            }
            files.push((full, name, bytes));
            todo.push(String::from_utf8_lossy(bytes).into_owned());
        }
    }
    let main_name = bare(&rel);
    if files.iter().any(|(_, b, _)| *b == main_name) {
        return Err(Error::Invalid(format!(
            "{shown} includes a file of its own name"
        )));
    }
    let mut vfs: Vec<(&str, &[u8])> = vec![(main_name.as_str(), &main)];
    vfs.extend(files.iter().map(|(_, b, bytes)| (b.as_str(), *bytes)));
    Model::from_vfs(&main_name, &vfs, &shown)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_normalised() {
        assert_eq!(
            split(Path::new("pi2grasp:models/./objects/../scene_cylinder.xml")),
            Some(("models", "scene_cylinder.xml".to_owned()))
        );
        assert_eq!(split(Path::new("pi2grasp:elsewhere/x")), None);
        assert_eq!(split(Path::new("models/x")), None);
    }

    #[test]
    fn includes_skip_comments() {
        let xml = r#"<!-- <include file="no.xml"/> --><mujoco><include file="a.xml"/>
            <body><include  file='objects/b.xml' /></body></mujoco>"#;
        assert_eq!(includes(xml), vec!["a.xml", "objects/b.xml"]);
    }
}
