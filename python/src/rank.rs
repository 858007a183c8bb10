//! `modik.rank`, `modik.merge`: ranking the configurations of a pool, whole
//! or split into shards.

use std::collections::HashMap;

use modik_modular::configuration_count as count;
use modik_search::{
    CostWeights, MAX_CONFIGURATIONS, PartDocument, RankingInputs, SearchSettings, Shard, Verify,
    check_threads, default_top, merge_parts, search, search_shard, with_threads,
};
use pyo3::prelude::*;

use crate::catalog::Catalog;
use crate::path::PathArg;
use crate::values::{detach, parse_choice, value_error};

/// How many configurations the tracker verifies: a number, `"all"` or
/// `"none"`.
#[derive(FromPyObject)]
pub enum VerifyArg {
    /// The best K.
    Best(usize),
    /// `"all"` or `"none"`.
    Named(String),
}

impl VerifyArg {
    fn verify(&self) -> PyResult<Verify> {
        match self {
            VerifyArg::Best(k) => Ok(Verify::Best(*k)),
            VerifyArg::Named(name) if name == "all" => Ok(Verify::All),
            VerifyArg::Named(name) if name == "none" => Ok(Verify::None),
            VerifyArg::Named(name) => Err(value_error(format!(
                "verify='{name}': expected a number of configurations, 'all' or 'none'"
            ))),
        }
    }
}

/// The options of a ranking, as `rank`'s keywords give them.
pub(crate) struct Options<'a> {
    pub(crate) top: Option<usize>,
    pub(crate) sort_by: &'a str,
    pub(crate) weights: Option<HashMap<String, f64>>,
    pub(crate) method: &'a str,
    pub(crate) placement: &'a str,
    pub(crate) start: &'a str,
    pub(crate) verify: VerifyArg,
    pub(crate) dedup: bool,
    pub(crate) tolerance: f64,
}

impl Options<'_> {
    /// The search settings for `catalog`, whose pool has `total`
    /// configurations; names as on the command line.
    pub(crate) fn settings(
        self,
        catalog: &modik_modular::Catalog,
        total: u64,
    ) -> PyResult<SearchSettings> {
        let mut settings = SearchSettings::for_catalog(catalog);
        let evaluation = &mut settings.evaluation;
        evaluation.method = parse_choice("method", self.method)?;
        evaluation.placement = parse_choice("placement", self.placement)?;
        evaluation.start = parse_choice("start", self.start)?;
        evaluation.reach_tol_m = self.tolerance;
        let mut weights = CostWeights::paper();
        for (name, value) in self.weights.unwrap_or_default() {
            match name.as_str() {
                "actuation" => weights.actuation = value,
                "inertia" => weights.inertia = value,
                "error" => weights.error = value,
                other => return Err(unknown("weights", other, "actuation, inertia or error")),
            }
        }
        evaluation.weights = weights;
        settings.sort_by = parse_choice("sort_by", self.sort_by)?;
        settings.verify = self.verify.verify()?;
        settings.top = checked_top(self.top)?.unwrap_or_else(|| default_top(total));
        settings.deduplicate = self.dedup;
        Ok(settings)
    }
}

/// `top` as `rank` and `merge` take it: at least one.
fn checked_top(top: Option<usize>) -> PyResult<Option<usize>> {
    match top {
        Some(0) => Err(value_error("top=0: keep at least one configuration")),
        top => Ok(top),
    }
}

fn unknown(what: &str, value: &str, expected: &str) -> PyErr {
    value_error(format!("{what}: unknown '{value}' (expected {expected})"))
}

/// Ranks every configuration of `catalog` on `path` (a `Path` or an
/// `(n, 3)` array), as `modik rank` does, and returns the results: a list
/// of dicts with the fields of docs/search-json.md, best first. The
/// defaults are the command line's: feasibility first (`sort_by`), a free
/// start, every configuration verified by the exact tracker, a point
/// followed within `tolerance` (1e-6 m).
///
/// With `shard=(i, n)`, ranks only part i of n of the configurations and
/// returns the part as a JSON string (the `modik-rank-part/2` document
/// `modik rank --shard i/n --json` writes) for `merge`.
///
/// Refuses pools of more than `max_configurations` (default 1e8)
/// configurations. `threads` caps the worker threads (default: one per
/// core). The GIL is released while ranking.
#[pyfunction]
#[pyo3(signature = (
    catalog, path, *, top = None, sort_by = "feasible", weights = None, method = "auto",
    placement = "absolute", start = "free", verify = VerifyArg::Named("all".to_owned()),
    dedup = true, tolerance = modik_search::FOLLOW_TOL_M, shard = None, threads = None,
    max_configurations = None
))]
#[allow(clippy::too_many_arguments)]
pub fn rank(
    py: Python<'_>,
    catalog: PyRef<'_, Catalog>,
    path: PathArg<'_>,
    top: Option<usize>,
    sort_by: &str,
    weights: Option<HashMap<String, f64>>,
    method: &str,
    placement: &str,
    start: &str,
    verify: VerifyArg,
    dedup: bool,
    tolerance: f64,
    shard: Option<(u64, u64)>,
    threads: Option<usize>,
    max_configurations: Option<u64>,
) -> PyResult<Py<PyAny>> {
    let pool = &catalog.pool;
    check_threads(threads).map_err(|e| value_error(format!("threads: {e}")))?;
    let (path, path_source) = path.resolve()?;
    let dof = pool.modules().iter().map(|m| m.dof()).sum();
    let workers = modik_search::thread_count(threads);
    modik_path::check_points_fit(path.point_count(), workers, dof)
        .map_err(|e| value_error(format!("path: {e}")))?;
    let total = check_pool_size(&catalog, max_configurations)?;
    let options = Options {
        top,
        sort_by,
        weights,
        method,
        placement,
        start,
        verify,
        dedup,
        tolerance,
    };
    let settings = options.settings(pool, total)?;
    let inputs = RankingInputs {
        catalog: pool,
        catalog_source: &catalog.source,
        path: &path,
        path_source: &path_source,
        settings: &settings,
    };
    let context = |error: modik_search::Error| {
        value_error(format!("{} on {path_source}: {error}", catalog.source))
    };
    match shard {
        Some((index, count)) => {
            let shard = Shard::new(index, count).map_err(value_error)?;
            let part = detach(py, || {
                with_threads(threads, || {
                    search_shard(pool, &path, &settings, shard, &mut |_| {})
                })
            })?
            .map_err(value_error)?
            .map_err(context)?;
            let text = PartDocument::new(&inputs, part)
                .to_json()
                .map_err(value_error)?;
            Ok(text.into_pyobject(py)?.into_any().unbind())
        }
        None => {
            let ranking = detach(py, || {
                with_threads(threads, || search(pool, &path, &settings))
            })?
            .map_err(value_error)?
            .map_err(context)?;
            results(py, &ranking.results)
        }
    }
}

/// Joins the parts of a split ranking (the JSON strings `rank(...,
/// shard=(i, n))` returns, or the files `modik rank --shard` writes, read as
/// text) into the results one `rank` gives, keeping the best `top` (default:
/// the parts' own), and verifies the best by the exact tracker. The parts
/// are checked as `modik merge` checks them (the same library code,
/// docs/search-json.md): a forged or inconsistent part raises `ValueError`
/// naming it (`part I`, its place in `parts`), the result's position and
/// index, the field and its value.
#[pyfunction]
#[pyo3(signature = (parts, top = None, *, threads = None))]
pub fn merge(
    py: Python<'_>,
    parts: Vec<String>,
    top: Option<usize>,
    threads: Option<usize>,
) -> PyResult<Py<PyAny>> {
    let top = checked_top(top)?;
    check_threads(threads).map_err(|e| value_error(format!("threads: {e}")))?;
    let documents = parts
        .iter()
        .enumerate()
        .map(|(i, text)| {
            PartDocument::from_json(text)
                .map(|part| (format!("part {i}"), part))
                .map_err(|e| value_error(format!("part {i}: {e}")))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let merged = detach(py, || with_threads(threads, || merge_parts(documents, top)))?
        .map_err(value_error)?
        .map_err(value_error)?;
    results(py, &merged.ranking.results)
}

/// The number of configurations of `catalog`, if at most `max_configurations`
/// (default [`MAX_CONFIGURATIONS`]).
///
/// # Errors
/// `ValueError` naming the catalog, its count and the limit.
pub fn check_pool_size(catalog: &Catalog, max_configurations: Option<u64>) -> PyResult<u64> {
    let n = catalog.pool.len();
    let total = count(n).ok_or_else(|| {
        value_error(format!(
            "{}: a pool of {n} modules has more than 2^64 configurations",
            catalog.source
        ))
    })?;
    let limit = max_configurations.unwrap_or(MAX_CONFIGURATIONS);
    if total > limit {
        return Err(value_error(format!(
            "{}: {total} configurations, more than the {limit} allowed: raise max_configurations, split the run with shard=(i, n), or use fewer modules",
            catalog.source
        )));
    }
    Ok(total)
}

/// The number of configurations of `catalog`: every ordered selection of
/// one or more of its modules, Σ_k n!/(n−k)!.
#[pyfunction]
pub fn configuration_count(catalog: PyRef<'_, Catalog>) -> PyResult<u64> {
    let n = catalog.pool.len();
    count(n).ok_or_else(|| {
        value_error(format!(
            "a pool of {n} modules has more than 2^64 configurations"
        ))
    })
}

/// `results` as Python objects: the JSON of the documents, read by Python's
/// `json` (so the fields and numbers are those of `modik rank --json`).
fn results(py: Python<'_>, results: &[modik_search::Ranked]) -> PyResult<Py<PyAny>> {
    let text = serde_json::to_string(results).map_err(value_error)?;
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}
