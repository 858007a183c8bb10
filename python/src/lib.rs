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

use std::collections::BTreeMap;

use modik_geometry::JointKind;
use modik_mapping::{LimitPolicy, NamedCurve, StepSolver, TrackingMode};
use modik_modular::{JointStart, Placement};
use modik_search::{FollowMethod, SortKey};
use pyo3::prelude::*;

pyo3::create_exception!(
    modik,
    TrackingError,
    pyo3::exceptions::PyRuntimeError,
    "A tracking run failed at a sample; `sample` is its index and `completed` the `Track` of the samples before it."
);

/// The names each choice of the bindings accepts, by the stub's alias of
/// it (`"Placement"` → `["absolute", "path-at-tool", "tool-at-path"]`),
/// read from the library's enums: what `python/tests/test_names.py`
/// checks the stub's `Literal` types against. Private (`_names`): a test
/// hook, not part of the API.
#[pyfunction]
fn _names() -> BTreeMap<&'static str, Vec<&'static str>> {
    BTreeMap::from([
        ("SortKey", SortKey::ALL.map(SortKey::name).to_vec()),
        (
            "Method",
            FollowMethod::ALL.iter().map(FollowMethod::name).collect(),
        ),
        ("Placement", Placement::ALL.map(Placement::name).to_vec()),
        (
            "Start",
            JointStart::ALL
                .iter()
                .filter_map(JointStart::name)
                .collect(),
        ),
        ("Mode", TrackingMode::ALL.map(TrackingMode::name).to_vec()),
        ("Limits", LimitPolicy::ALL.map(LimitPolicy::name).to_vec()),
        ("Solver", StepSolver::ALL.map(StepSolver::name).to_vec()),
        ("CurveName", NamedCurve::ALL.map(NamedCurve::name).to_vec()),
        ("JointKind", JointKind::ALL.map(JointKind::name).to_vec()),
    ])
}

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
    m.add_function(wrap_pyfunction!(_names, m)?)?;
    m.add("TrackingError", m.py().get_type::<TrackingError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
