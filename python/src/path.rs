//! `modik.Path`: a path of points, from an array or a named curve.

use modik_mapping::NamedCurve;
use modik_path::nalgebra::Point3;
use modik_path::{Path as Points, Sampling};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

use crate::values::{Matrix, Vector, points, value_error, values};

/// A task path: points in the robot's base frame (m), optionally with
/// times, from an `(n, 3)` array or a named curve.
#[pyclass(module = "modik._modik", frozen)]
pub struct Path {
    /// The path.
    pub path: Points,
    /// Where it comes from, as documents name it.
    pub source: String,
}

/// A path argument: a `Path`, or an `(n, 3)` array of points.
#[derive(FromPyObject)]
pub enum PathArg<'py> {
    /// A `Path`.
    Path(PyRef<'py, Path>),
    /// Points, one x, y, z row per point.
    Points(Matrix<'py>),
}

impl PathArg<'_> {
    /// The path and its source.
    pub fn resolve(&self) -> PyResult<(Points, String)> {
        match self {
            PathArg::Path(path) => Ok((path.path.clone(), path.source.clone())),
            PathArg::Points(matrix) => {
                let Path { path, source } = Path::from_matrix(matrix, None, "path")?;
                Ok((path, source))
            }
        }
    }
}

impl Path {
    /// The path through the rows of `matrix` (named `what` in errors).
    fn from_matrix(matrix: &Matrix<'_>, times: Option<Vec<f64>>, what: &str) -> PyResult<Self> {
        let points: Vec<Point3<f64>> = points(matrix, what)?
            .into_iter()
            .map(Point3::from)
            .collect();
        let path = match times {
            Some(times) => Points::with_times(points, times),
            None => Points::new(points),
        }
        .map_err(value_error)?;
        let source = format!("array of {} points", path.point_count());
        Ok(Self { path, source })
    }
}

#[pymethods]
impl Path {
    /// A path through `points`, an `(n, 3)` array (m), with optional
    /// `times` (one per point, increasing) and a `source` to name it by in
    /// documents (default `array of n points`).
    #[new]
    #[pyo3(signature = (points, times = None, source = None))]
    fn new(
        points: Matrix<'_>,
        times: Option<Vector<'_>>,
        source: Option<String>,
    ) -> PyResult<Self> {
        let times = times.map(|t| values(&t, "times")).transpose()?;
        let path = Self::from_matrix(&points, times, "points")?;
        Ok(match source {
            Some(source) => Self { source, ..path },
            None => path,
        })
    }

    /// A named curve — `curved-sinusoid`, `circle`, `planar-sinusoid` or
    /// `arm-sinusoid` — sampled every `dt` (end excluded) or at `points`
    /// evenly spaced parameters (ends included), by default as
    /// `modik rank` and `modik track` sample it. Refuses more points than
    /// fit in memory (`ValueError`), by the rule every command follows.
    #[staticmethod]
    #[pyo3(signature = (name, dt = None, points = None))]
    fn curve(name: &str, dt: Option<f64>, points: Option<usize>) -> PyResult<Self> {
        let named: NamedCurve = name.parse().map_err(value_error)?;
        let sampling = match (dt, points) {
            (Some(_), Some(_)) => {
                return Err(value_error("give dt or points, not both"));
            }
            (Some(dt), None) => Sampling::Step { dt },
            (None, Some(n)) => Sampling::Count { n },
            (None, None) => named.default_sampling(),
        };
        let curve = named.curve();
        let count = sampling.count(curve.domain()).map_err(value_error)?;
        // A path alone: no run of a chain kept beside it.
        modik_path::check_points_fit(count, 0, 0).map_err(value_error)?;
        let path = Points::from_curve(curve.as_ref(), &sampling).map_err(value_error)?;
        Ok(Self {
            path,
            source: named.describe(&sampling),
        })
    }

    /// The points, an `(n, 3)` array (m).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let flat: Vec<f64> = self
            .path
            .points()
            .iter()
            .flat_map(|p| [p.x, p.y, p.z])
            .collect();
        PyArray1::from_vec(py, flat).reshape([self.path.point_count(), 3])
    }

    /// The times, an `(n,)` array, or `None`.
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.path.times().map(|t| PyArray1::from_slice(py, t))
    }

    /// Where the path comes from: the named curve and its sampling, or
    /// `array of n points`.
    #[getter]
    fn source(&self) -> &str {
        &self.source
    }

    fn __len__(&self) -> usize {
        self.path.point_count()
    }

    fn __repr__(&self) -> String {
        format!("Path({} points, {})", self.path.point_count(), self.source)
    }
}
