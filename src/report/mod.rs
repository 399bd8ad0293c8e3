//! # Reports: files and figures
//!
//! Atomic file writes (temporary file + rename, so nothing half-written is ever presented as a result) and
//! PNG figures drawn with plotters and an embedded font (DejaVu Sans, vendored in `assets/`), so that figures
//! render on a headless machine without fontconfig; the paper's statistics ([`stats`]) and its figure types
//! ([`charts`]).

pub mod charts;
pub mod plot;
pub mod stats;

use std::io::Write;
use std::path::Path;

/// Writes `contents` to `path` atomically: a temporary file in the same directory, synced, then renamed.
pub fn write_atomic(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    let tmp = dir.join(format!(".{name}.tmp"));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)
}
