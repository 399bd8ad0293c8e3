//! `pi2grasp.Session`: a learning session of a `LearnConfig`, run into a folder (the files `pi2grasp learn`
//! writes: `learning_curve.csv`, the policies, `checkpoint.json`, ...), with an observer called after every
//! update, and `pi2grasp.resume` to continue one from its last checkpoint.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use pyo3::prelude::*;

use pi2grasp::optim::StopReason;
use pi2grasp::session::{CurveRow, Session, SessionFolder, SessionSummary};

use crate::config::PyLearnConfig;
use crate::policy::PyPolicy;
use crate::{convert, errors};

/// A learning session of a configuration, on a number of worker threads.
#[pyclass(name = "Session", module = "pi2grasp", frozen)]
pub struct PySession {
    config: PyLearnConfig,
    threads: Option<usize>,
    /// The session, its thread pool started once.
    session: Session,
}

/// What a finished (or stopped) session left: its folder, its learning curve, why it stopped.
#[pyclass(name = "SessionSummary", module = "pi2grasp", frozen)]
pub struct PySummary {
    /// The session folder.
    #[pyo3(get)]
    dir: PathBuf,
    /// The learning curve, one dict per row of `learning_curve.csv` (update 0 = before learning).
    #[pyo3(get)]
    curve: Py<PyAny>,
    /// `"max_updates"`, `"target"` or `"stopped"` (by the observer, or Ctrl-C).
    #[pyo3(get)]
    stop: String,
    /// Which end `policy_selected.json` holds (`"final"`, `"initial"`), or None without a selection.
    #[pyo3(get)]
    selected: Option<String>,
}

#[pymethods]
impl PySummary {
    /// A policy of the session: `"final"` (default), `"initial"` or `"selected"`.
    #[pyo3(signature = (which = "final"))]
    fn policy(&self, which: &str) -> PyResult<PyPolicy> {
        if !["final", "initial", "selected"].contains(&which) {
            return Err(errors::ConfigError::new_err(format!(
                "policy({which:?}): expected \"final\", \"initial\" or \"selected\""
            )));
        }
        PyPolicy::read(&self.dir.join(format!("policy_{which}.json")))
    }

    fn __repr__(&self) -> String {
        format!(
            "SessionSummary(dir={:?}, stop={:?}, selected={:?})",
            self.dir.display().to_string(),
            self.stop,
            self.selected
        )
    }
}

fn stop_name(stop: StopReason) -> &'static str {
    match stop {
        StopReason::MaxUpdates => "max_updates",
        StopReason::Stopped => "stopped",
        StopReason::Target => "target",
    }
}

/// Runs `session` in `folder` with the interpreter released; after every update, with the interpreter
/// held, `observer(row)` is called and pending signals (Ctrl-C) are handled. An exception of either stops
/// the session after that update (its checkpoint is on disk) and is raised when it has stopped.
fn run_observed(
    py: Python<'_>,
    session: Session,
    folder: SessionFolder,
    observer: Option<Py<PyAny>>,
) -> PyResult<PySummary> {
    let stop = Arc::new(AtomicBool::new(false));
    let session = session.stop_flag(stop.clone());
    let raised: Mutex<Option<PyErr>> = Mutex::new(None);
    let result = py.detach(|| {
        session.run(&folder, |row: &CurveRow| {
            Python::attach(|py| {
                let outcome = py.check_signals().and_then(|()| match &observer {
                    Some(f) => f.call1(py, (convert::record(py, row)?,)).map(drop),
                    None => Ok(()),
                });
                if let Err(e) = outcome {
                    stop.store(true, Ordering::SeqCst);
                    raised
                        .lock()
                        .unwrap_or_else(|p| p.into_inner())
                        .get_or_insert(e);
                }
            })
        })
    });
    drop(folder);
    if let Some(e) = raised.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    let summary: SessionSummary = result.map_err(errors::to_py)?;
    Ok(PySummary {
        curve: convert::record(py, &summary.rows)?.unbind(),
        stop: stop_name(summary.stop).to_owned(),
        selected: summary.selected.map(|c| c.name().to_owned()),
        dir: summary.dir,
    })
}

fn session_of(config: &PyLearnConfig, threads: Option<usize>) -> PyResult<Session> {
    let session = Session::of(config.inner.clone());
    match crate::check_threads(threads)? {
        None => Ok(session),
        Some(n) => session.threads(n).map_err(errors::to_py),
    }
}

#[pymethods]
impl PySession {
    /// A session of `config` on `threads` worker threads (default: one per core). The results are the
    /// same for any thread count.
    #[new]
    #[pyo3(signature = (config, *, threads = None))]
    fn new(config: &Bound<'_, PyLearnConfig>, threads: Option<usize>) -> PyResult<Self> {
        let config = config.get().clone();
        let session = session_of(&config, threads)?;
        Ok(PySession {
            config,
            threads,
            session,
        })
    }

    /// The configuration.
    #[getter]
    fn config(&self) -> PyLearnConfig {
        self.config.clone()
    }

    /// Runs the session into the folder `out` (created; with `force`, an old session's files there are
    /// replaced), calling `observer(row)` after every update with the learning curve's row as a dict. An
    /// exception raised by the observer (or Ctrl-C) stops the session after that update and is re-raised;
    /// `pi2grasp.resume(out)` continues it.
    #[pyo3(signature = (out, *, observer = None, force = false))]
    fn run(
        &self,
        py: Python<'_>,
        out: PathBuf,
        observer: Option<Py<PyAny>>,
        force: bool,
    ) -> PyResult<PySummary> {
        if out.exists() && !out.is_dir() {
            return Err(errors::Error::new_err(format!(
                "out {}: exists and is not a folder",
                out.display()
            )));
        }
        let folder = SessionFolder::create(&out, force).map_err(errors::to_py)?;
        run_observed(py, self.session.clone(), folder, observer)
    }

    fn __repr__(&self) -> PyResult<String> {
        Ok(format!(
            "Session({}, threads={:?})",
            self.config.__repr__()?,
            self.threads
        ))
    }
}

/// Continues the session in the folder `out` from its last checkpoint, with the configuration it was
/// started with (its `config.resolved.toml`); the updates after the checkpoint are computed again, to the
/// bit, as `pi2grasp learn --resume` does.
#[pyfunction]
#[pyo3(signature = (out, *, observer = None, threads = None))]
pub fn resume(
    py: Python<'_>,
    out: PathBuf,
    observer: Option<Py<PyAny>>,
    threads: Option<usize>,
) -> PyResult<PySummary> {
    if !out.is_dir() {
        return Err(errors::Error::new_err(format!(
            "resume {}: no such session folder",
            out.display()
        )));
    }
    let (folder, config) = SessionFolder::resume(&out).map_err(errors::to_py)?;
    let session = session_of(&PyLearnConfig { inner: config }, threads)?;
    run_observed(py, session, folder, observer)
}
