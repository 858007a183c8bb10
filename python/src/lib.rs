//! The `modik._modik` extension: modik's catalogs, arms, paths, ranking and
//! tracking and the 3-D view for Python, on plain data and numpy arrays. The pure-Python
//! package `modik` (python/modik) re-exports it and adds
//! `modik.distributed`.
//!
//! Long calls release the GIL; bad input raises `ValueError` with the Rust
//! message; a tracking run that fails at a sample raises `TrackingError`
//! carrying the samples before it.

mod arm;
mod catalog;
mod path;
mod rank;
mod track;
mod values;
mod view;

use pyo3::prelude::*;

pyo3::create_exception!(
    modik,
    TrackingError,
    pyo3::exceptions::PyRuntimeError,
    "A tracking run failed at a sample; `sample` is its index and `completed` the `Track` of the samples before it."
);

/// The extension module.
#[pymodule]
fn _modik(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<catalog::Catalog>()?;
    m.add_class::<arm::Arm>()?;
    m.add_class::<path::Path>()?;
    m.add_class::<track::Track>()?;
    m.add_function(wrap_pyfunction!(rank::rank, m)?)?;
    m.add_function(wrap_pyfunction!(rank::merge, m)?)?;
    m.add_function(wrap_pyfunction!(rank::configuration_count, m)?)?;
    m.add_function(wrap_pyfunction!(track::track, m)?)?;
    m.add_function(wrap_pyfunction!(view::view, m)?)?;
    m.add("TrackingError", m.py().get_type::<TrackingError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
