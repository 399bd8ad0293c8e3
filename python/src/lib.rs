//! # pi2grasp for Python
//!
//! The extension module `pi2grasp._pi2grasp` (PyO3), which the package `pi2grasp` re-exports: the library
//! entry of pi2grasp (a [`Session`](pi2grasp::session::Session) of a
//! [`LearnConfig`](pi2grasp::session::LearnConfig), [`evaluate`](pi2grasp::grasp::evaluate), the planner,
//! filmstrips) for a Python program, with the same files, seeds and numbers as the CLI. Simulation runs
//! with the interpreter released (`Python::detach`), on a rayon pool of the caller's size; results are the
//! same for a seed whatever the thread count. Settings cross as Python dicts read by the same serde code
//! that reads a configuration file, so a key is refused (or accepted) here exactly as there.
//!
//! Implements the paper's system as the Rust library does: F. Stulp, E. Theodorou, J. Buchli, S. Schaal,
//! *Learning to grasp under uncertainty*, ICRA 2011.

use pyo3::prelude::*;

mod config;
mod convert;
mod errors;
mod planner;
mod policy;
mod session;

/// `threads` checked: at least 1, at most 1024 (as `--threads`).
fn check_threads(threads: Option<usize>) -> PyResult<Option<usize>> {
    match threads {
        Some(0) => Err(errors::ConfigError::new_err(
            "threads = 0: expected at least 1",
        )),
        Some(n) if n > 1024 => Err(errors::ConfigError::new_err(format!(
            "threads = {n}: expected at most 1024"
        ))),
        other => Ok(other),
    }
}

/// Runs `f` on `threads` worker threads (a pool of its own), or on rayon's global pool when `None`, with
/// the interpreter released.
fn detached<R: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    f: impl FnOnce() -> R + Send,
) -> PyResult<R> {
    let pool = match check_threads(threads)? {
        None => None,
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(errors::to_py)?,
        ),
    };
    Ok(py.detach(|| match pool {
        Some(pool) => pool.install(f),
        None => f(),
    }))
}

/// The extension module.
#[pymodule]
fn _pi2grasp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("Error", py.get_type::<errors::Error>())?;
    m.add("ConfigError", py.get_type::<errors::ConfigError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<config::PyLearnConfig>()?;
    m.add_class::<session::PySession>()?;
    m.add_class::<session::PySummary>()?;
    m.add_class::<policy::PyPolicy>()?;
    m.add_class::<policy::PyEvaluation>()?;
    m.add_class::<planner::PyGrasp>()?;
    m.add_function(wrap_pyfunction!(session::resume, m)?)?;
    m.add_function(wrap_pyfunction!(planner::plan, m)?)?;
    m.add_function(wrap_pyfunction!(planner::save_grasps, m)?)?;
    Ok(())
}
