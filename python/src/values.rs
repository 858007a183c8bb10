//! Converting arguments and errors between Python and Rust.

use std::fmt::Display;
use std::str::FromStr;

use modik_geometry::UnknownName;

use numpy::{AllowTypeChange, PyArrayLike1, PyArrayLike2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

/// Runs `work` with the GIL released. A panic in it (a bug in modik: no
/// input is meant to cause one) is raised as `RuntimeError` with the
/// panic's message, so that it never reaches Python as pyo3's
/// `PanicException`, which `except Exception` does not catch.
pub fn detach<T: Send>(py: Python<'_>, work: impl FnOnce() -> T + Send) -> PyResult<T> {
    py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)))
        .map_err(|payload| {
            let message = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "no message".to_owned());
            PyRuntimeError::new_err(format!(
                "internal error in modik (please report it with the call that caused it): {message}"
            ))
        })
}

/// A `ValueError` carrying `error`'s message.
pub fn value_error(error: impl Display) -> PyErr {
    PyValueError::new_err(error.to_string())
}

/// The library's choice named `text` for the keyword `argument`
/// (`placement="tool-at-path"`), else `ValueError` with the library's
/// message, after the keyword: `placement: unknown placement 'tool'
/// (expected absolute, path-at-tool or tool-at-path)`.
pub fn parse_choice<T: FromStr<Err = UnknownName>>(argument: &str, text: &str) -> PyResult<T> {
    text.parse()
        .map_err(|error| value_error(format!("{argument}: {error}")))
}

/// A vector argument: a 1-d array or sequence of floats.
pub type Vector<'py> = PyArrayLike1<'py, f64, AllowTypeChange>;

/// A matrix argument: a 2-d array or nested sequence of floats.
pub type Matrix<'py> = PyArrayLike2<'py, f64, AllowTypeChange>;

/// The values of `vector` (named `what` in errors), each finite.
pub fn values(vector: &Vector<'_>, what: &str) -> PyResult<Vec<f64>> {
    let values = match vector.as_slice() {
        Ok(slice) => slice.to_vec(),
        // Not contiguous (a strided view): copied element by element.
        Err(_) => vector.as_array().to_vec(),
    };
    finite(values, what)
}

/// `values`, or a `ValueError` naming the first non-finite one.
fn finite(values: Vec<f64>, what: &str) -> PyResult<Vec<f64>> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(value_error(format!(
            "{what}[{i}] is {}, not a finite number",
            values[i]
        ))),
        None => Ok(values),
    }
}

/// The rows of an `(n, 3)` matrix of points.
pub fn points(matrix: &Matrix<'_>, what: &str) -> PyResult<Vec<[f64; 3]>> {
    let array = matrix.as_array();
    let shape = array.shape();
    if shape[1] != 3 {
        return Err(value_error(format!(
            "{what} has shape ({}, {}); expected (n, 3): one x, y, z row per point, m",
            shape[0], shape[1]
        )));
    }
    Ok(array
        .rows()
        .into_iter()
        .map(|r| [r[0], r[1], r[2]])
        .collect())
}
