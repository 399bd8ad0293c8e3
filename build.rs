//! Links Debian's system MuJoCo 2.2.2 (`libmujoco-dev`).
//!
//! The raw bindings are generated once by `scripts/gen-bindings.sh` and committed as `src/mujoco/sys.rs`,
//! so an ordinary build needs no libclang. This script only finds and links the shared library.
//! `MUJOCO_DIR` may point at a directory holding `libmujoco.so` (or its `lib/` subdirectory).

use std::path::{Path, PathBuf};

fn has_lib(dir: &Path) -> bool {
    dir.join("libmujoco.so").exists() || dir.join("libmujoco.so.2.2.2").exists()
}

fn main() {
    println!("cargo:rerun-if-env-changed=MUJOCO_DIR");
    println!("cargo:rerun-if-changed=build.rs");

    let mut candidates: Vec<PathBuf> = Vec::new();
    if let Ok(dir) = std::env::var("MUJOCO_DIR") {
        let dir = PathBuf::from(dir);
        candidates.push(dir.join("lib"));
        candidates.push(dir);
    }
    candidates.extend(
        [
            "/usr/lib/x86_64-linux-gnu",
            "/usr/lib/aarch64-linux-gnu",
            "/usr/lib",
            "/usr/local/lib",
        ]
        .iter()
        .map(PathBuf::from),
    );

    match candidates.iter().find(|d| has_lib(d)) {
        Some(dir) => {
            println!("cargo:rustc-link-search=native={}", dir.display());
            println!("cargo:rustc-link-lib=dylib=mujoco");
        }
        None => {
            println!(
                "cargo:warning=libmujoco not found: install Debian's MuJoCo 2.2.2 with `apt-get install libmujoco-dev` (or set MUJOCO_DIR)"
            );
            panic!("libmujoco not found: install Debian's MuJoCo 2.2.2 with `apt-get install libmujoco-dev` (or set MUJOCO_DIR)");
        }
    }
}
