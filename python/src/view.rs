//! `modik.view`: a configuration following a path, as the page `modik view`
//! writes.

use std::path::PathBuf;

use modik_search::Evaluator;
use modik_view::{Sources, configuration_page};
use pyo3::prelude::*;

use crate::catalog::Catalog;
use crate::path::PathArg;
use crate::rank::{Options, VerifyArg};
use crate::values::{detach, value_error};

/// The self-contained HTML page of configuration `label` of `catalog`
/// following `path`, as `modik view CATALOG --configuration LABEL` writes
/// it (the same bytes for the same inputs): evaluated as `rank` evaluates
/// it (`method`, `placement`, `start` as there), drawn along the exact
/// tracker's run. Written to `file` when given; returned as a string. The
/// GIL is released while it is computed.
#[pyfunction]
#[pyo3(signature = (
    catalog, label, path, file = None, *, method = "auto", placement = "absolute",
    start = "free"
))]
#[allow(clippy::too_many_arguments)]
pub fn view(
    py: Python<'_>,
    catalog: PyRef<'_, Catalog>,
    label: &str,
    path: PathArg<'_>,
    file: Option<PathBuf>,
    method: &str,
    placement: &str,
    start: &str,
) -> PyResult<String> {
    let pool = &catalog.pool;
    let configuration = catalog.configuration(label)?;
    let (path, path_source) = path.resolve()?;
    let options = Options {
        top: None,
        sort_by: "cost",
        weights: None,
        method,
        placement,
        start,
        verify: VerifyArg::Best(1),
        dedup: true,
        tolerance: modik_search::FOLLOW_TOL_M,
    };
    let settings = options.settings(pool, 1)?.evaluation;
    let sources = Sources {
        catalog: &catalog.source,
        path: &path_source,
    };
    let html = detach(py, || -> Result<String, modik_view::Error> {
        let evaluator = Evaluator::new(pool, &path, &settings)?;
        configuration_page(&evaluator, &configuration, sources)
    })?
    .map_err(|e| {
        value_error(format!(
            "{label} of {} on {path_source}: {e}",
            catalog.source
        ))
    })?;
    if let Some(file) = file {
        std::fs::write(&file, &html)
            .map_err(|e| value_error(format!("cannot write {}: {e}", file.display())))?;
    }
    Ok(html)
}
