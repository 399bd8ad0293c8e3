//! # Errors, and MuJoCo's error and warning hooks
//!
//! MuJoCo's default error handler prints and calls `exit(1)`; its warning handler prints. Both are global
//! function pointers (`mju_user_error`, `mju_user_warning`). We install our own once, before the first model
//! is loaded:
//! - the error hook turns the message into a Rust unwind (with `resume_unwind`, so no panic message is
//!   printed), which crosses MuJoCo's C frames (the bindings are declared `C-unwind`) back to the
//!   `catch_unwind` in `guard`, where it becomes [`Error::Mujoco`]. The process never exits from C.
//! - the warning hook routes the text to `tracing` (target `mujoco`) and counts it. The per-`Data` counters
//!   (`mjData.warning`, e.g. bad qacc, contact buffer full) are read with [`crate::mujoco::Data::warnings`].

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

use super::sys;

/// The MuJoCo version this crate is written and tested against.
pub(crate) const REQUIRED_VERSION: &str = "2.2.2";

/// Everything that can go wrong between pi2grasp and MuJoCo.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The model file does not exist or cannot be read.
    #[error("cannot read model file {path}: {reason}")]
    Io {
        /// The path as given.
        path: String,
        /// The operating system's reason (shown in the message, so deliberately not the error's `source()`:
        /// a `{:#}` chain would print it twice).
        reason: std::io::Error,
    },
    /// MuJoCo's compiler rejected the model; `message` is MuJoCo's own text.
    #[error("MuJoCo could not load model {path}: {message}")]
    Load {
        /// The file (or `<string>` for an in-memory model).
        path: String,
        /// MuJoCo's error text.
        message: String,
    },
    /// MuJoCo raised an error at run time (trapped by our hook instead of exiting).
    #[error("MuJoCo error: {0}")]
    Mujoco(String),
    /// A name looked up in the model does not exist.
    #[error("no {kind} named '{name}' in model {model}")]
    UnknownName {
        /// The kind of object (joint, site, body, ...).
        kind: &'static str,
        /// The name that was not found.
        name: String,
        /// The model's source file.
        model: String,
    },
    /// The linked library is not the version this crate binds.
    #[error("linked MuJoCo library is version {found}, pi2grasp needs {REQUIRED_VERSION} (Debian's libmujoco-dev)")]
    Version {
        /// The version string the library reports.
        found: String,
    },
    /// A buffer handed to the wrapper has the wrong length.
    #[error("size mismatch for {what}: got {got}, expected {expected}")]
    SizeMismatch {
        /// What was being written.
        what: &'static str,
        /// The length given.
        got: usize,
        /// The length the model requires.
        expected: usize,
    },
    /// The offscreen renderer (OSMesa or MuJoCo's `mjr_*`) could not be set up or could not draw.
    #[error("rendering: {0}")]
    Render(String),
    /// An argument is invalid (a name with a NUL byte, an id out of range, ...).
    #[error("invalid argument: {0}")]
    Invalid(String),
}

/// Result with this module's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// The unwind payload our error hook raises.
struct MujocoUnwind(String);

static WARNINGS_SEEN: AtomicU64 = AtomicU64::new(0);
/// The linked library's version, read once the hooks are installed.
static INIT: OnceLock<String> = OnceLock::new();

unsafe extern "C-unwind" fn on_error(msg: *const c_char) {
    let text = if msg.is_null() {
        String::from("(no message)")
    } else {
        // SAFETY: MuJoCo passes a NUL-terminated string that lives for the duration of the call.
        unsafe { CStr::from_ptr(msg) }
            .to_string_lossy()
            .into_owned()
    };
    resume_unwind(Box::new(MujocoUnwind(text)));
}

unsafe extern "C-unwind" fn on_warning(msg: *const c_char) {
    WARNINGS_SEEN.fetch_add(1, Ordering::Relaxed);
    if !msg.is_null() {
        // SAFETY: as above.
        let text = unsafe { CStr::from_ptr(msg) }.to_string_lossy();
        tracing::debug!(target: "mujoco", "{}", text.trim());
    }
}

/// Installs the hooks and checks the library version, once per process.
///
/// Called by every loader; safe to call any number of times from any thread.
pub fn init() -> Result<()> {
    let found = INIT.get_or_init(|| {
        // SAFETY: the hooks are plain global function pointers; we set them once, before any model exists.
        unsafe {
            sys::mju_user_error = Some(on_error);
            sys::mju_user_warning = Some(on_warning);
        }
        version_string()
    });
    if found == REQUIRED_VERSION {
        Ok(())
    } else {
        Err(Error::Version {
            found: found.clone(),
        })
    }
}

/// The version string reported by the linked library (e.g. `"2.2.2"`).
pub fn version_string() -> String {
    // SAFETY: mj_versionString returns a static NUL-terminated string.
    unsafe { CStr::from_ptr(sys::mj_versionString()) }
        .to_string_lossy()
        .into_owned()
}

/// The number of warning messages MuJoCo has printed through the hook in this process (all threads).
pub fn warnings_seen() -> u64 {
    WARNINGS_SEEN.load(Ordering::Relaxed)
}

/// Runs `f`, turning a MuJoCo error raised inside it into [`Error::Mujoco`].
///
/// Any other panic is propagated unchanged.
pub(crate) fn guard<R>(f: impl FnOnce() -> R) -> Result<R> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => Ok(r),
        Err(payload) => match payload.downcast::<MujocoUnwind>() {
            Ok(e) => Err(Error::Mujoco(e.0)),
            Err(other) => resume_unwind(other),
        },
    }
}
