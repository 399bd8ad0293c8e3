//! Python's side of pi2grasp's errors: `pi2grasp.Error` for anything the library refuses or that fails,
//! `pi2grasp.ConfigError` (a subclass) for a refused setting; the message is the Rust error's text with the
//! causes it does not already name, as the CLI prints it.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::PyErr;

create_exception!(
    pi2grasp,
    Error,
    PyException,
    "Anything pi2grasp refuses or that fails (the message is the library's)."
);
create_exception!(
    pi2grasp,
    ConfigError,
    Error,
    "A setting refused: an unknown key, a value out of range, a file that is not a configuration."
);

/// The text of `e` and of each cause that its text does not already hold.
pub fn message(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        let part = s.to_string();
        if !text.contains(&part) {
            text = format!("{text}: {part}");
        }
        source = s.source();
    }
    text
}

/// `pi2grasp.Error` with the message of `e`.
pub fn to_py(e: impl std::error::Error + 'static) -> PyErr {
    Error::new_err(message(&e))
}

/// `pi2grasp.ConfigError` with the message of `e`.
pub fn config(e: impl std::fmt::Display) -> PyErr {
    ConfigError::new_err(e.to_string())
}

/// `pi2grasp.Error` with a text (for the library's errors that are still text).
pub fn text(e: impl std::fmt::Display) -> PyErr {
    Error::new_err(e.to_string())
}
