//! `modik.track`: an arm's joint trajectory along a path.

use modik_mapping::{
    MappingSettings, StepDiagnostics, StepSolver, Task, TrackingMode, Trajectory, track_free,
};
use modik_modular::JointStart;
use modik_search::{ArmMapping, FOLLOW_TOL_M, map_configuration};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::TrackingError;
use crate::arm::Arm;
use crate::catalog::Catalog;
use crate::path::PathArg;
use crate::values::{Vector, detach, parse_choice, value_error};

/// A tracked path: the joint trajectory and its per-sample diagnostics as
/// numpy arrays, one row per sample.
#[pyclass(module = "modik._modik", frozen)]
pub struct Track {
    /// Joint values, `(n, dof)` (rad or m).
    #[pyo3(get)]
    q: Py<PyArray2<f64>>,
    /// The tool positions reached, `(n, 3)` (m).
    #[pyo3(get)]
    achieved: Py<PyArray2<f64>>,
    /// The targets, `(n, 3)` (m).
    #[pyo3(get)]
    targets: Py<PyArray2<f64>>,
    /// `|p(q_k) − x_k|` per sample, `(n,)` (m).
    #[pyo3(get)]
    error: Py<PyArray1<f64>>,
    /// Every per-sample diagnostic of `modik track`'s CSV as an `(n,)`
    /// array: counts as int64, flags as bool, numbers as float64 (NaN where
    /// the CSV has an empty cell: no step taken, or none by SVD).
    #[pyo3(get)]
    diagnostics: Py<PyDict>,
    /// With `increments_from`: the configuration's own error against the
    /// path per sample, `(n,)` (m); else `None`.
    #[pyo3(get)]
    configuration_error: Option<Py<PyArray1<f64>>>,
    /// Number of samples.
    samples: usize,
    /// Number of joints.
    dof: usize,
}

#[pymethods]
impl Track {
    fn __len__(&self) -> usize {
        self.samples
    }

    fn __repr__(&self) -> String {
        format!("Track({} samples, {} joints)", self.samples, self.dof)
    }
}

fn rows<'py>(py: Python<'py>, flat: Vec<f64>, columns: usize) -> PyResult<Py<PyArray2<f64>>> {
    let n = flat.len() / columns.max(1);
    Ok(PyArray1::from_vec(py, flat).reshape([n, columns])?.unbind())
}

fn column<'py, T: numpy::Element>(
    py: Python<'py>,
    steps: &[StepDiagnostics],
    value: impl Fn(&StepDiagnostics) -> T,
) -> Bound<'py, PyArray1<T>> {
    PyArray1::from_vec(py, steps.iter().map(value).collect())
}

impl Track {
    /// The Python view of `trajectory`, which tracked `task`; with the
    /// errors of the configuration its motion was mapped from.
    fn new(
        py: Python<'_>,
        trajectory: &Trajectory,
        task: &Task,
        configuration_error_m: Option<Vec<f64>>,
    ) -> PyResult<Self> {
        let steps = trajectory.steps();
        let n = steps.len();
        let point = |p: &modik_path::nalgebra::Point3<f64>| [p.x, p.y, p.z];
        let achieved = trajectory.achieved_m().iter().flat_map(point).collect();
        let targets = task.targets()[..n]
            .iter()
            .flat_map(|t| point(&t.position_m))
            .collect();
        let joints = trajectory.joint_rows().flatten().copied().collect();
        let d = PyDict::new(py);
        let count = |x: usize| i64::try_from(x).unwrap_or(i64::MAX);
        let optional = |x: Option<f64>| x.unwrap_or(f64::NAN);
        d.set_item("sample", column(py, steps, |s| count(s.sample)))?;
        d.set_item("iterations", column(py, steps, |s| count(s.iterations)))?;
        d.set_item(
            "position_error_m",
            column(py, steps, |s| s.position_error_m),
        )?;
        d.set_item(
            "angle_sum_error_rad",
            column(py, steps, |s| s.angle_sum_error_rad),
        )?;
        d.set_item("rows", column(py, steps, |s| count(s.rows)))?;
        d.set_item(
            "rank",
            column(py, steps, |s| optional(s.rank.map(|r| r as f64))),
        )?;
        d.set_item("sigma_max", column(py, steps, |s| optional(s.sigma_max)))?;
        d.set_item("sigma_min", column(py, steps, |s| optional(s.sigma_min)))?;
        d.set_item(
            "condition_number",
            column(py, steps, |s| optional(s.condition_number)),
        )?;
        d.set_item("rank_deficient", column(py, steps, |s| s.rank_deficient))?;
        d.set_item("damping_m", column(py, steps, |s| s.damping_m))?;
        d.set_item(
            "linear_residual",
            column(py, steps, |s| optional(s.linear_residual)),
        )?;
        d.set_item("max_joint_jump", column(py, steps, |s| s.max_joint_jump))?;
        d.set_item(
            "max_jump_joint",
            column(py, steps, |s| count(s.max_jump_joint)),
        )?;
        d.set_item(
            "limit_violations",
            column(py, steps, |s| count(s.limit_violations)),
        )?;
        d.set_item(
            "max_limit_violation",
            column(py, steps, |s| s.max_limit_violation),
        )?;
        d.set_item("joints_held", column(py, steps, |s| count(s.joints_held)))?;
        d.set_item("flagged", column(py, steps, StepDiagnostics::is_flagged))?;
        Ok(Self {
            q: rows(py, joints, trajectory.dof())?,
            achieved: rows(py, achieved, 3)?,
            targets: rows(py, targets, 3)?,
            error: column(py, steps, |s| s.position_error_m).unbind(),
            diagnostics: d.unbind(),
            configuration_error: configuration_error_m
                .map(|e| PyArray1::from_vec(py, e.into_iter().take(n).collect()).unbind()),
            samples: n,
            dof: trajectory.dof(),
        })
    }
}

/// `start` of `track`: a name (`"free"`) or joint values.
#[derive(FromPyObject)]
pub enum StartArg<'py> {
    /// `"free"`.
    Named(String),
    /// Joint values (rad or m).
    Values(Vector<'py>),
}

/// Tracks `path` (a `Path` or an `(n, 3)` array) with `arm`, as
/// `modik track` does: `mode` `newton` (the default: to 1e-9 m at every
/// sample, the reference), `closed-loop` or `open-loop` (one damped step
/// per sample); from `start` (default: the arm's `q_start`), or from a free
/// start (`start="free"`: the first sample solved from seeds over the joint
/// box, the path tracked from each distinct solution until a run follows it
/// within 1e-6 m, `--start free`, SPEC §6.1); joint limits
/// `enforce`d, `report`ed or `reject`ed; each step solved by the `svd`
/// (the default and the reference, with singular values in the
/// diagnostics) or the `normal-equations` (about ten times faster, the
/// same step; NaN singular values). With `increments_from=(catalog,
/// label)`, the paper's pipeline instead (`--increments-from`): the
/// configuration follows the path by the simple-IK step and its motion is
/// mapped onto the arm (one damped closed-loop step per sample; `mode` and
/// `solver` do not apply); the track's `error` is then against the
/// configuration's tool path moved to the arm's start, and
/// `configuration_error` is the configuration's own error against `path`.
/// The GIL is released while tracking.
///
/// Raises `ValueError` for bad input and `TrackingError` (with the samples
/// before it as `completed`; `None` with `increments_from`) when a sample
/// fails.
#[pyfunction]
#[pyo3(signature = (
    arm, path, *, mode = None, start = None, limits = "enforce", solver = None,
    increments_from = None
))]
#[allow(clippy::too_many_arguments)]
pub fn track(
    py: Python<'_>,
    arm: PyRef<'_, Arm>,
    path: PathArg<'_>,
    mode: Option<&str>,
    start: Option<StartArg<'_>>,
    limits: &str,
    solver: Option<&str>,
    increments_from: Option<(PyRef<'_, Catalog>, String)>,
) -> PyResult<Track> {
    let (path, _) = path.resolve()?;
    // The whole run is kept (and copied into arrays): one run in memory.
    modik_path::check_points_fit(path.point_count(), 1, arm.chain.dof())
        .map_err(|e| value_error(format!("path: {e}")))?;
    // `None`: a free start.
    let start = match start {
        None => Some(arm.q_start.clone()),
        Some(StartArg::Named(name)) if JointStart::Free.name() == Some(name.as_str()) => None,
        Some(StartArg::Named(other)) => {
            return Err(value_error(format!(
                "start: unknown '{other}' (expected 'free' or joint values)"
            )));
        }
        Some(StartArg::Values(q)) => Some(arm.joint_values(&q, "start")?),
    };
    let limits = parse_choice("limits", limits)?;
    let chain = &arm.chain;
    if let Some((catalog, label)) = increments_from {
        for (name, given) in [("mode", mode), ("solver", solver)] {
            if let Some(given) = given {
                return Err(value_error(format!(
                    "{name}='{given}' does not apply with increments_from (the mapping takes one damped closed-loop step per sample): leave {name} out"
                )));
            }
        }
        let Some(start) = start else {
            return Err(value_error(
                "start='free' does not apply with increments_from (the configuration's tool path is moved to the arm's start): give joint values",
            ));
        };
        let mapping = ArmMapping {
            limits,
            ..ArmMapping::paper(start)
        };
        let pool = &catalog.pool;
        let mapped = detach(py, || {
            map_configuration(pool, &label, &path, chain, &mapping)
        })?;
        return match mapped {
            Ok(run) => Track::new(
                py,
                &run.trajectory,
                &run.task,
                Some(run.configuration_error_m),
            ),
            // The arm's task is not in the error, so `completed` is None.
            Err(modik_search::Error::Mapping(error)) => Err(tracking_error(py, *error, None)?),
            Err(error) => Err(value_error(format!(
                "mapping {label} of {} onto the arm: {error}",
                catalog.source
            ))),
        };
    }
    let mode = mode.map_or(Ok(TrackingMode::Newton), |mode| parse_choice("mode", mode))?;
    let solver = solver.map_or(Ok(StepSolver::Svd), |solver| parse_choice("solver", solver))?;
    let settings = MappingSettings::reference_for(mode)
        .with_limits(limits)
        .with_solver(solver);
    let task = Task::from_path(&path);
    let tracked = detach(py, || match &start {
        Some(q) => modik_mapping::track(chain, &task, q, &settings),
        None => track_free(chain, &task, &settings, FOLLOW_TOL_M).map(|run| run.trajectory),
    })?;
    match tracked {
        Ok(trajectory) => Track::new(py, &trajectory, &task, None),
        Err(error) => Err(tracking_error(
            py,
            error,
            Some(&|t| Track::new(py, t, &task, None)),
        )?),
    }
}

/// The Python view of a completed part of a run.
type TrackView<'a> = &'a dyn Fn(&Trajectory) -> PyResult<Track>;

/// The Python exception of a tracking failure: `TrackingError` (with the
/// `sample` and the samples before it as `completed`, made by `view`;
/// without `view`, `None`) for a failed sample, else `ValueError`.
fn tracking_error(
    py: Python<'_>,
    error: modik_mapping::Error,
    view: Option<TrackView<'_>>,
) -> PyResult<PyErr> {
    let modik_mapping::Error::SampleFailed {
        sample,
        error,
        completed,
    } = error
    else {
        return Ok(value_error(error));
    };
    let message = modik_mapping::Error::SampleFailed {
        sample,
        error,
        completed: None,
    }
    .to_string();
    let exception = TrackingError::new_err(message);
    let value = exception.value(py);
    value.setattr("sample", sample)?;
    let completed = match (completed, view) {
        (Some(trajectory), Some(view)) => Some(view(&trajectory)?),
        _ => None,
    };
    value.setattr("completed", completed)?;
    Ok(exception)
}
