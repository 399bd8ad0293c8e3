//! `pi2grasp.Policy`: a saved policy (a session's `policy_*.json`), evaluated at object positions drawn
//! from an uncertainty as `pi2grasp eval` does (the same draws and outcomes for a seed), and
//! `pi2grasp.Evaluation`, its trials as numpy arrays.

use std::path::{Path, PathBuf};

use pyo3::prelude::*;

use pi2grasp::grasp::{evaluate, Fault, GraspPolicy, PositionDistribution, UncertaintySpec};
use pi2grasp::report::{read_text_limited, TEXT_LIMIT};

use crate::config::PyLearnConfig;
use crate::{convert, detached, errors};

/// A grasping policy: the DMP and its grasp, as a session saved it.
#[pyclass(name = "Policy", module = "pi2grasp", frozen)]
pub struct PyPolicy {
    pub inner: GraspPolicy,
    /// The file it was read from.
    #[pyo3(get)]
    path: Option<PathBuf>,
}

/// The trials of an evaluation, in draw order: numpy arrays of one entry per trial.
#[pyclass(name = "Evaluation", module = "pi2grasp", frozen)]
pub struct PyEvaluation {
    /// Object positions on the table, m (world x, y): `eval.csv`'s `object_x`, `object_y`. Shape (n, 2).
    #[pyo3(get)]
    positions: Py<PyAny>,
    /// The drawn offsets from the object's nominal position, m (dx, dy). Shape (n, 2).
    #[pyo3(get)]
    offsets: Py<PyAny>,
    /// The drawn yaw, degrees (0 unless the uncertainty has yaw).
    #[pyo3(get)]
    yaw_deg: Py<PyAny>,
    /// The paper's criterion: within 3 mm of the planned place in the palm after closing (bool).
    #[pyo3(get)]
    success: Py<PyAny>,
    /// Picked up: lifted and held (bool; eval.csv's `lift`).
    #[pyo3(get)]
    pickup: Py<PyAny>,
    /// Distance from the planned place in the palm after closing, mm (NaN where the roll-out faulted).
    #[pyo3(get)]
    error_mm: Py<PyAny>,
    /// Why a roll-out could not be completed ("" where it was), as eval.csv's `fault`.
    #[pyo3(get)]
    faults: Vec<String>,
}

#[pymethods]
impl PyEvaluation {
    /// The share of trials that succeed by the 3 mm criterion.
    #[getter]
    fn success_rate(&self, py: Python<'_>) -> PyResult<f64> {
        self.success.bind(py).call_method0("mean")?.extract()
    }

    /// The share of trials that picked the object up.
    #[getter]
    fn pickup_rate(&self, py: Python<'_>) -> PyResult<f64> {
        self.pickup.bind(py).call_method0("mean")?.extract()
    }

    fn __len__(&self) -> usize {
        self.faults.len()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Evaluation({} trials, success_rate={:.3}, pickup_rate={:.3})",
            self.faults.len(),
            self.success_rate(py)?,
            self.pickup_rate(py)?
        ))
    }
}

/// The distribution an evaluation draws from: `uncertainty` (a dict as a configuration's `[uncertainty]`
/// table, or a LearnConfig's), else the paper's Gaussian of the given (or `eval`'s default) α and σ.
fn distribution_of(
    uncertainty: Option<&Bound<'_, PyAny>>,
    alpha_deg: Option<f64>,
    sigma_major_cm: Option<f64>,
    sigma_minor_cm: Option<f64>,
) -> PyResult<Box<dyn PositionDistribution>> {
    let spec = match uncertainty {
        None => UncertaintySpec::gaussian(
            alpha_deg.unwrap_or(45.0),
            sigma_major_cm.unwrap_or(5.0),
            sigma_minor_cm.unwrap_or(0.5),
        ),
        Some(u) => {
            if alpha_deg.is_some() || sigma_major_cm.is_some() || sigma_minor_cm.is_some() {
                return Err(errors::ConfigError::new_err(
                    "uncertainty gives the distribution: alpha_deg, sigma_major_cm and sigma_minor_cm \
                     would not be used (set them in it, or leave uncertainty out)",
                ));
            }
            match u.cast::<PyLearnConfig>() {
                Ok(c) => c.get().inner.uncertainty.clone(),
                Err(_) => {
                    let json = convert::to_json(u, "uncertainty")?;
                    serde_json::from_value(json)
                        .map_err(|e| errors::config(format!("uncertainty: {e}")))?
                }
            }
        }
    };
    let built = spec
        .build()
        .map_err(|e| errors::config(format!("uncertainty: {e}")))?;
    Ok(built.distribution)
}

impl PyPolicy {
    /// A policy file, with `eval`'s messages.
    pub fn read(path: &Path) -> PyResult<PyPolicy> {
        let text = read_text_limited(path, TEXT_LIMIT)
            .map_err(|e| errors::Error::new_err(format!("reading the policy: {e}")))?;
        let inner = GraspPolicy::from_json(&text)
            .map_err(|e| errors::Error::new_err(format!("policy {}: {e}", path.display())))?;
        Ok(PyPolicy {
            inner,
            path: Some(path.to_path_buf()),
        })
    }
}

#[pymethods]
impl PyPolicy {
    /// A policy file (`policy_initial.json`, `policy_final.json` or `policy_selected.json` of a session).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<PyPolicy> {
        PyPolicy::read(&path)
    }

    /// The object the policy grasps (its name).
    #[getter]
    fn object(&self) -> String {
        self.inner.grasp.object.clone()
    }

    /// The grasp it executes, as a dict (the grasp definition's JSON).
    #[getter]
    fn grasp<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::record(py, &self.inner.grasp)
    }

    /// The policy as its file holds it (JSON).
    fn to_json(&self) -> PyResult<String> {
        self.inner.to_json().map_err(errors::to_py)
    }

    /// Rolls the policy out at `trials` object positions drawn with `seed` from `uncertainty` (a dict as a
    /// configuration's `[uncertainty]` table, or a LearnConfig, whose uncertainty is used), or from the
    /// paper's Gaussian of `alpha_deg`, `sigma_major_cm`, `sigma_minor_cm` (default 45°, 5 × 0.5 cm, as
    /// `pi2grasp eval`), in the policy's own scene (or `model`, a scene MJCF file holding its object), on
    /// `threads` worker threads. The same seed gives `pi2grasp eval`'s trials, one for one.
    #[pyo3(signature = (trials = 100, seed = 1, *, uncertainty = None, alpha_deg = None, sigma_major_cm = None, sigma_minor_cm = None, model = None, threads = None))]
    #[allow(clippy::too_many_arguments)]
    fn evaluate(
        &self,
        py: Python<'_>,
        trials: usize,
        seed: u64,
        uncertainty: Option<&Bound<'_, PyAny>>,
        alpha_deg: Option<f64>,
        sigma_major_cm: Option<f64>,
        sigma_minor_cm: Option<f64>,
        model: Option<PathBuf>,
        threads: Option<usize>,
    ) -> PyResult<PyEvaluation> {
        if !(1..=1_000_000).contains(&trials) {
            return Err(errors::ConfigError::new_err(format!(
                "trials = {trials}: expected an integer in 1..=1000000"
            )));
        }
        let distribution = distribution_of(uncertainty, alpha_deg, sigma_major_cm, sigma_minor_cm)?;
        let scene = self.inner.grasp.scene(model.as_deref()).map_err(|e| {
            errors::Error::new_err(format!("the scene of the policy: {}", errors::message(&e)))
        })?;
        let nominal = scene.object_nominal.translation.vector;
        let policy = &self.inner;
        let done = detached(py, threads, move || {
            evaluate(policy, scene, distribution, trials, seed, || {})
        })?
        .map_err(errors::to_py)?;
        let np = py.import("numpy")?;
        let array = |values: Bound<'_, PyAny>| -> PyResult<Py<PyAny>> {
            Ok(np.call_method1("asarray", (values,))?.unbind())
        };
        let positions: Vec<[f64; 2]> = done
            .iter()
            .map(|t| {
                [
                    nominal.x + t.outcome.object_dx,
                    nominal.y + t.outcome.object_dy,
                ]
            })
            .collect();
        let offsets: Vec<[f64; 2]> = done.iter().map(|t| [t.offset.dx, t.offset.dy]).collect();
        let yaw: Vec<f64> = done.iter().map(|t| t.offset.yaw.to_degrees()).collect();
        let success: Vec<bool> = done.iter().map(|t| t.outcome.success).collect();
        let pickup: Vec<bool> = done.iter().map(|t| t.outcome.lift).collect();
        let error: Vec<f64> = done.iter().map(|t| t.outcome.relative_error_mm).collect();
        Ok(PyEvaluation {
            positions: array(positions.into_pyobject(py)?)?,
            offsets: array(offsets.into_pyobject(py)?)?,
            yaw_deg: array(yaw.into_pyobject(py)?)?,
            success: array(success.into_pyobject(py)?)?,
            pickup: array(pickup.into_pyobject(py)?)?,
            error_mm: array(error.into_pyobject(py)?)?,
            faults: done
                .iter()
                .map(|t| Fault::text_of(&t.outcome.fault))
                .collect(),
        })
    }

    /// Draws a filmstrip of the policy's roll-outs into `png`: one row per object position (`offsets`, a
    /// list of (dx, dy) in m from the nominal position; default one row at the nominal position, or `trials`
    /// positions drawn as `evaluate` draws them with `seed` and `uncertainty`), `frames` keyframes per row
    /// (4: approach, contact, closed, lifted) of `width` × `height` px seen from the scene's `camera`, as
    /// `pi2grasp render` draws them. Returns one dict per row: the offset and the outcome.
    #[pyo3(signature = (png, *, offsets = None, trials = None, seed = 1, uncertainty = None, camera = "grasp_closeup", frames = 4, width = 480, height = 360, title = None))]
    #[allow(clippy::too_many_arguments)]
    fn render<'py>(
        &self,
        py: Python<'py>,
        png: PathBuf,
        offsets: Option<Vec<(f64, f64)>>,
        trials: Option<usize>,
        seed: u64,
        uncertainty: Option<&Bound<'_, PyAny>>,
        camera: &str,
        frames: usize,
        width: usize,
        height: usize,
        title: Option<String>,
    ) -> PyResult<Vec<Bound<'py, PyAny>>> {
        use pi2grasp::grasp::{GraspTask, ObjectOffset, RotatedGaussian};
        use pi2grasp::mujoco::render::{Renderer, MAX_SIDE, MIN_SIDE};
        use pi2grasp::render::{
            draw_filmstrip, keyframe_times, picture_size, record, scene_camera, FilmRow, FilmStyle,
            MAX_CAPTION_LINES,
        };
        let offsets: Vec<ObjectOffset> = match (offsets, trials) {
            (Some(_), Some(_)) => {
                return Err(errors::ConfigError::new_err(
                    "offsets and trials both give the rows: give one",
                ))
            }
            (Some(list), None) => list
                .into_iter()
                .map(|(dx, dy)| ObjectOffset { dx, dy, yaw: 0.0 })
                .collect(),
            (None, Some(n)) => {
                let distribution = distribution_of(uncertainty, None, None, None)?;
                let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(seed);
                (0..n).map(|_| distribution.sample(&mut rng)).collect()
            }
            (None, None) => vec![ObjectOffset {
                dx: 0.0,
                dy: 0.0,
                yaw: 0.0,
            }],
        };
        if offsets.is_empty() || offsets.len() > 20 {
            return Err(errors::ConfigError::new_err(format!(
                "{} rows: expected 1..=20",
                offsets.len()
            )));
        }
        if let Some(o) = offsets.iter().find(|o| {
            !(o.dx.is_finite() && o.dy.is_finite() && o.dx.abs() <= 0.5 && o.dy.abs() <= 0.5)
        }) {
            return Err(errors::ConfigError::new_err(format!(
                "offset ({}, {}): expected finite offsets within 0.5 m",
                o.dx, o.dy
            )));
        }
        let times = keyframe_times(&self.inner.timing, frames).map_err(errors::config)?;
        for (name, v) in [("width", width), ("height", height)] {
            if !(MIN_SIDE..=MAX_SIDE).contains(&v) {
                return Err(errors::ConfigError::new_err(format!(
                    "{name} = {v}: expected {MIN_SIDE}..={MAX_SIDE} px"
                )));
            }
        }
        picture_size(width, height, times.len(), offsets.len(), MAX_CAPTION_LINES)
            .map_err(errors::config)?;
        let scene = self.inner.grasp.scene(None).map_err(errors::to_py)?;
        let camera_id = scene_camera(&scene, camera).map_err(errors::config)?;
        let mut renderer =
            Renderer::new(scene.model.clone(), width, height).map_err(errors::to_py)?;
        let zero = RotatedGaussian::new(0.0, 0.0, 0.0).map_err(errors::to_py)?;
        let task = GraspTask::with_eval_offsets(
            scene.clone(),
            self.inner.clone(),
            Box::new(zero),
            offsets.clone(),
        )
        .map_err(errors::to_py)?;
        let theta = self.inner.params();
        let takes = py.detach(|| {
            offsets
                .iter()
                .map(|o| record(&task, &theta, o, &times))
                .collect::<Vec<_>>()
        });
        let rows: Vec<FilmRow> = takes
            .into_iter()
            .enumerate()
            .map(|(i, take)| FilmRow {
                label: format!(
                    "row {i}: object at dx = {:+.1} cm, dy = {:+.1} cm from nominal",
                    take.offset.dx * 100.0,
                    take.offset.dy * 100.0
                ),
                take,
            })
            .collect();
        let title = title.unwrap_or_else(|| {
            format!(
                "policy of object {}, camera {camera}",
                self.inner.grasp.object
            )
        });
        draw_filmstrip(
            &png,
            &title,
            &scene,
            &mut renderer,
            &FilmStyle { camera: camera_id },
            &rows,
        )
        .map_err(errors::to_py)?;
        rows.iter()
            .map(|r| {
                let o = &r.take.outcome;
                let dict = pyo3::types::PyDict::new(py);
                dict.set_item("dx", r.take.offset.dx)?;
                dict.set_item("dy", r.take.offset.dy)?;
                dict.set_item("success", o.success)?;
                dict.set_item("pickup", o.lift)?;
                dict.set_item("error_mm", o.relative_error_mm)?;
                dict.set_item("fault", Fault::text_of(&o.fault))?;
                Ok(dict.into_any())
            })
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Policy(object={:?}, path={:?})",
            self.inner.grasp.object,
            self.path.as_ref().map(|p| p.display().to_string())
        )
    }
}
