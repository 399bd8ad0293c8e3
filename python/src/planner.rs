//! `pi2grasp.plan`: the grasp planner (grasp-wrench-space quality, validated by the initial policy's
//! roll-outs) as `pi2grasp plan` runs it, returning `pi2grasp.Grasp`s; `pi2grasp.save_grasps` writes them
//! as the planner's ranked list, which `LearnConfig(grasp=..., grasp_rank=...)` reads.

use std::path::PathBuf;

use pyo3::prelude::*;

use pi2grasp::grasp::{GraspDefinition, UncertaintySpec};
use pi2grasp::planner::capture::CaptureConfig;
use pi2grasp::planner::{
    plan_grasps, save_grasps as save_definitions, PlannedGrasp, PlannerConfig, RankBy,
};
use pi2grasp::scene::objects::load_object_scene;

use crate::{convert, detached, errors};

/// A planned grasp: its definition (what a session learns from) and how the planner judged it.
#[pyclass(name = "Grasp", module = "pi2grasp", frozen)]
pub struct PyGrasp {
    inner: PlannedGrasp,
}

#[pymethods]
impl PyGrasp {
    /// Rank among the planned grasps (1 = best).
    #[getter]
    fn rank(&self) -> usize {
        self.inner.definition.rank
    }

    /// The object's name.
    #[getter]
    fn object(&self) -> String {
        self.inner.definition.object.clone()
    }

    /// Ferrari–Canny ε quality of the grasp wrench space.
    #[getter]
    fn epsilon(&self) -> f64 {
        self.inner.definition.epsilon
    }

    /// Grasp wrench space volume.
    #[getter]
    fn volume(&self) -> f64 {
        self.inner.definition.volume
    }

    /// Hand–object contacts at the closed grasp.
    #[getter]
    fn contacts(&self) -> usize {
        self.inner.definition.contacts
    }

    /// The robustness check's share of small offsets at which the initial policy still succeeds (None
    /// without the validation).
    #[getter]
    fn robustness(&self) -> Option<f64> {
        self.inner.definition.robustness
    }

    /// With `rank_by="capture"`: the share of draws from the uncertainty at which the initial policy picks
    /// the object up (grasps.csv's `capture_rate`).
    #[getter]
    fn capture_rate(&self) -> Option<f64> {
        self.inner.capture.map(|c| c.rate)
    }

    /// With `rank_by="capture"`: its draws (grasps.csv's `capture_trials`).
    #[getter]
    fn capture_trials(&self) -> Option<usize> {
        self.inner.capture.map(|c| c.trials)
    }

    /// Whether the initial policy's nominal roll-out lifted the object (None without the validation).
    #[getter]
    fn validation_lift(&self) -> Option<bool> {
        self.inner.validation_lift
    }

    /// The approach it was generated from: azimuth, elevation and roll (degrees), spread (rad), standoff (m)
    /// and target (object frame, m).
    #[getter]
    fn approach<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::record(py, &self.inner.approach)
    }

    /// The grasp definition as a dict (the JSON a session reads).
    #[getter]
    fn definition<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::record(py, &self.inner.definition)
    }

    /// Writes the grasp definition to `path` (JSON), for `LearnConfig(grasp=path)`.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        save_definitions(&path, std::slice::from_ref(&self.inner.definition)).map_err(errors::to_py)
    }

    fn __repr__(&self) -> String {
        let d = &self.inner.definition;
        let a = &self.inner.approach;
        format!(
            "Grasp(rank={}, object={:?}, epsilon={:.4}, approach az/el/roll {:.0}/{:.0}/{:.0}°, spread {:.2} rad, standoff {:.1} cm)",
            d.rank,
            d.object,
            d.epsilon,
            a.azimuth_deg,
            a.elevation_deg,
            a.roll_deg,
            a.spread,
            a.backoff * 100.0
        )
    }
}

fn rank_of(name: &str) -> PyResult<RankBy> {
    Ok(match name {
        "epsilon" => RankBy::Epsilon,
        "volume" => RankBy::Volume,
        "robustness" => RankBy::Robustness,
        "capture" => RankBy::Capture,
        other => {
            return Err(errors::ConfigError::new_err(format!(
            "rank_by = {other:?}: expected \"epsilon\", \"volume\", \"robustness\" or \"capture\""
        )))
        }
    })
}

/// Plans grasps for `object` (a shipped object's name or an object MJCF file) as `pi2grasp plan` does with
/// the same options: the `top` grasps ranked by `rank_by` (`"epsilon"`, `"volume"`, `"robustness"`,
/// `"capture"`), each validated by the initial policy's roll-outs unless `validate=False`; `fine` is the
/// denser candidate set; `capture_trials` and `uncertainty` (a dict as a configuration's `[uncertainty]`
/// table) shape the capture check. Raises `pi2grasp.Error` naming where the candidates died when none is
/// accepted.
#[pyfunction]
#[pyo3(signature = (object, *, top = 5, rank_by = "epsilon", validate = true, require_lift = false, min_robustness = None, fine = false, capture_trials = None, uncertainty = None, threads = None))]
#[allow(clippy::too_many_arguments)]
pub fn plan(
    py: Python<'_>,
    object: &str,
    top: usize,
    rank_by: &str,
    validate: bool,
    require_lift: bool,
    min_robustness: Option<f64>,
    fine: bool,
    capture_trials: Option<usize>,
    uncertainty: Option<&Bound<'_, PyAny>>,
    threads: Option<usize>,
) -> PyResult<Vec<PyGrasp>> {
    let base = if fine {
        PlannerConfig::fine()
    } else {
        PlannerConfig::default()
    };
    let mut capture = CaptureConfig::default();
    if let Some(u) = uncertainty {
        let json = convert::to_json(u, "uncertainty")?;
        capture.uncertainty = serde_json::from_value::<UncertaintySpec>(json)
            .map_err(|e| errors::config(format!("uncertainty: {e}")))?;
    }
    if let Some(n) = capture_trials {
        capture.trials = n;
    }
    let rank_by = rank_of(rank_by)?;
    if matches!(rank_by, RankBy::Robustness | RankBy::Capture) && !validate {
        return Err(errors::ConfigError::new_err(
            "rank_by robustness or capture needs the validation roll-outs (validate=True)",
        ));
    }
    let config = PlannerConfig {
        top,
        rank_by,
        validate,
        require_lift,
        min_robustness: min_robustness.unwrap_or(base.min_robustness),
        capture,
        ..base
    };
    config.check().map_err(errors::config)?;
    let path = std::path::Path::new(object);
    if pi2grasp::scene::objects::is_object_path(object) && path.is_file() {
        pi2grasp::report::check_file_size(path, pi2grasp::report::MODEL_LIMIT)
            .map_err(|e| errors::Error::new_err(format!("object: {e}")))?;
    }
    let loaded = load_object_scene(object).map_err(errors::to_py)?;
    let planned =
        detached(py, threads, || plan_grasps(&loaded, &config))?.map_err(errors::to_py)?;
    Ok(planned.into_iter().map(|inner| PyGrasp { inner }).collect())
}

/// Writes `grasps` to `path` as the planner's ranked list (JSON), for `LearnConfig(grasp=path,
/// grasp_rank=k)`.
#[pyfunction]
pub fn save_grasps(path: PathBuf, grasps: Vec<PyRef<'_, PyGrasp>>) -> PyResult<()> {
    let definitions: Vec<GraspDefinition> =
        grasps.iter().map(|g| g.inner.definition.clone()).collect();
    save_definitions(&path, &definitions).map_err(errors::to_py)
}
