//! `pi2grasp.LearnConfig`: a learning session's settings, checked when made. Keywords are the keys of a
//! configuration file (`config.resolved.toml`), read by the same code, so an unknown key or a value out of
//! range is refused with the message a file gets.

use std::path::PathBuf;

use pyo3::exceptions::PyAttributeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::Value;

use pi2grasp::session::{LearnConfig, ValidLearnConfig};

use crate::convert;
use crate::errors;

/// A learning session's settings (a `pi2grasp learn` configuration), checked.
#[pyclass(name = "LearnConfig", module = "pi2grasp", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyLearnConfig {
    pub inner: ValidLearnConfig,
}

/// Keyword settings as a TOML table (None leaves a key at its default).
fn table_of(settings: Option<&Bound<'_, PyDict>>) -> PyResult<toml::Table> {
    let Some(settings) = settings else {
        return Ok(toml::Table::new());
    };
    let Value::Object(map) = convert::to_json(settings.as_any(), "LearnConfig")? else {
        unreachable!("a dict converts to an object")
    };
    let mut table = toml::Table::new();
    for (key, value) in map {
        if value.is_null() {
            continue;
        }
        let v = toml::Value::try_from(&value)
            .map_err(|e| errors::config(format!("{key} = {value}: {e}")))?;
        table.insert(key, v);
    }
    Ok(table)
}

/// A configuration from a TOML table, read as a configuration file is.
fn from_table(table: &toml::Table) -> PyResult<LearnConfig> {
    LearnConfig::from_toml_table(table.clone())
        .map_err(|e| errors::config(format!("LearnConfig: {e}")))
}

fn checked(c: LearnConfig) -> PyResult<PyLearnConfig> {
    Ok(PyLearnConfig {
        inner: c.check().map_err(errors::config)?,
    })
}

#[pymethods]
impl PyLearnConfig {
    /// Settings as keywords (the keys of a configuration file; nested tables as dicts). A session described
    /// by keywords gets `pi2grasp learn`'s defaults for its object (on an object other than the paper's
    /// cylinder: `success = "pickup"`, `select_draws = 100`, the success rule), as the command line does; an
    /// object file is recorded (embedded) as `learn --object` records it, and `grasp` without `object`
    /// learns on the grasp's own object.
    #[new]
    #[pyo3(signature = (**settings))]
    fn new(settings: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let table = table_of(settings)?;
        let mut c = from_table(&table)?;
        if table.contains_key("object") {
            let (object, object_file) =
                pi2grasp::scene::objects::record_object(&c.object).map_err(errors::config)?;
            c.object = object;
            c.object_file = object_file;
        } else if let Some(path) = &c.grasp {
            let g = pi2grasp::session::grasp_from_file(path, c.grasp_rank.unwrap_or(1))
                .map_err(errors::config)?;
            c.object = g.object.clone();
            c.object_file = g.object_file.clone();
        }
        checked(c.with_session_defaults(|key| table.contains_key(key)))
    }

    /// A configuration file (TOML; e.g. a session's `config.resolved.toml`), as `learn --config` reads it:
    /// its own settings, no object defaults.
    #[staticmethod]
    fn from_toml(path: PathBuf) -> PyResult<Self> {
        checked(LearnConfig::from_toml_file(&path).map_err(errors::config)?)
    }

    /// [`from_toml`] of a text.
    #[staticmethod]
    fn from_toml_string(text: &str) -> PyResult<Self> {
        checked(LearnConfig::from_toml_str(text).map_err(errors::config)?)
    }

    /// The configuration with some keys changed (None: back to the default), checked again; no defaults
    /// are re-applied.
    #[pyo3(signature = (**settings))]
    fn replace(&self, settings: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut table: toml::Table = toml::from_str(&self.to_toml()?).map_err(errors::config)?;
        if let Some(settings) = settings {
            for (k, v) in settings.iter() {
                let key: String = k.extract()?;
                if v.is_none() {
                    table.remove(&key);
                }
            }
        }
        table.extend(table_of(settings)?);
        checked(from_table(&table)?)
    }

    /// The configuration as `config.resolved.toml` holds it.
    fn to_toml(&self) -> PyResult<String> {
        self.inner.to_toml().map_err(errors::text)
    }

    /// Every setting as a dict (the keys of the configuration file).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::record(py, &*self.inner)
    }

    /// A setting by its key (`config.updates`, `config.timing["t_reach"]`).
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        let json = serde_json::to_value(&*self.inner).map_err(errors::to_py)?;
        match json.get(name) {
            Some(v) => convert::to_py(py, v),
            // Keys the file form writes only when not their default.
            None => match name {
                "success" => convert::record(py, &self.inner.success),
                "failure_grade" => convert::record(py, &self.inner.failure_grade),
                "select_draws" => convert::record(py, &self.inner.select_draws),
                "preshape" => convert::record(py, &self.inner.preshape),
                "uncertainty" => convert::record(py, &self.inner.uncertainty),
                _ => Err(PyAttributeError::new_err(format!(
                    "LearnConfig has no setting '{name}'"
                ))),
            },
        }
    }

    pub fn __repr__(&self) -> PyResult<String> {
        let c = &self.inner;
        Ok(format!(
            "LearnConfig(object={:?}, success={}, updates={}, rollouts={}, eval_positions={}, seed={}, uncertainty={})",
            c.object,
            serde_json::to_string(&c.success).map_err(errors::to_py)?,
            c.updates,
            c.rollouts,
            c.eval_positions,
            c.seed,
            c.uncertainty.summary()
        ))
    }
}
