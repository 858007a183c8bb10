//! The JSON documents of a ranking (`docs/search-json.md`): a whole ranking
//! (`modik-rank/4`, what `modik rank --json` writes) and one part of a split
//! ranking (`modik-rank-part/2`, what `modik rank --shard I/N --json` writes
//! and the Python bindings' `rank(shard=…)` returns). The command line and
//! the bindings write and read them through this module, so a part made by
//! one can be merged by the other.

use modik_modular::{Catalog, CatalogDescription};
use modik_path::Path;
use modik_path::nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::search::{Ranking, SearchSettings, ShardRanking, merge_named};

/// The `schema` value of a whole ranking.
pub const RANKING_SCHEMA: &str = "modik-rank/4";

/// The `schema` value of a part of a split ranking.
pub const PART_SCHEMA: &str = "modik-rank-part/2";

/// What a ranking was computed from, as its documents name it.
#[derive(Debug, Clone, Copy)]
pub struct RankingInputs<'a> {
    /// The pool.
    pub catalog: &'a Catalog,
    /// Where it was read from (a file name, `built-in simple robot`, …).
    pub catalog_source: &'a str,
    /// The path.
    pub path: &'a Path,
    /// Where it was read from (a file name, a named curve and its sampling).
    pub path_source: &'a str,
    /// The search's settings.
    pub settings: &'a SearchSettings,
}

/// A whole ranking: where the numbers come from, then the library's
/// [`Ranking`] as it is.
#[derive(Debug, Serialize)]
pub struct RankingDocument<'a> {
    schema: &'static str,
    catalog: CatalogInfo<'a>,
    path: PathInfo<'a>,
    method: &'static str,
    placement: &'static str,
    tolerance_m: f64,
    #[serde(flatten)]
    ranking: &'a Ranking,
}

#[derive(Debug, Serialize)]
struct CatalogInfo<'a> {
    name: &'a str,
    source: &'a str,
    modules: usize,
}

#[derive(Debug, Serialize)]
struct PathInfo<'a> {
    source: &'a str,
    points: usize,
}

impl<'a> RankingDocument<'a> {
    /// The document of `ranking`, computed from `inputs`.
    pub fn new(inputs: &RankingInputs<'a>, ranking: &'a Ranking) -> Self {
        let evaluation = &inputs.settings.evaluation;
        Self {
            schema: RANKING_SCHEMA,
            catalog: CatalogInfo {
                name: inputs.catalog.name(),
                source: inputs.catalog_source,
                modules: inputs.catalog.len(),
            },
            path: PathInfo {
                source: inputs.path_source,
                points: inputs.path.point_count(),
            },
            method: evaluation.method.name(),
            placement: evaluation.placement.name(),
            tolerance_m: evaluation.reach_tol_m,
            ranking,
        }
    }

    /// The document as indented JSON with a final newline.
    ///
    /// # Errors
    /// [`Error::Document`] if serialisation fails (it does not for a
    /// ranking the search made: its numbers are finite).
    pub fn to_json(&self) -> Result<String> {
        let mut text = serde_json::to_string_pretty(self).map_err(Error::document)?;
        text.push('\n');
        Ok(text)
    }
}

/// One part of a split ranking: everything [`merge_parts`] needs to join
/// the parts and verify the best, without the original files.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PartDocument {
    /// [`PART_SCHEMA`].
    pub schema: String,
    /// Where the pool was read from.
    pub catalog_source: String,
    /// The pool.
    pub catalog: CatalogDescription,
    /// Where the path was read from.
    pub path_source: String,
    /// The path's points, m.
    pub points: Vec<[f64; 3]>,
    /// The path's times, when it has them.
    pub times: Option<Vec<f64>>,
    /// The search's settings.
    pub settings: SearchSettings,
    /// The part's results.
    pub part: ShardRanking,
}

impl PartDocument {
    /// The document of `part`, computed from `inputs`.
    pub fn new(inputs: &RankingInputs<'_>, part: ShardRanking) -> Self {
        Self {
            schema: PART_SCHEMA.to_owned(),
            catalog_source: inputs.catalog_source.to_owned(),
            catalog: inputs.catalog.description(),
            path_source: inputs.path_source.to_owned(),
            points: inputs
                .path
                .points()
                .iter()
                .map(|p| [p.x, p.y, p.z])
                .collect(),
            times: inputs.path.times().map(<[f64]>::to_vec),
            settings: inputs.settings.clone(),
            part,
        }
    }

    /// The document as compact JSON with a final newline.
    ///
    /// # Errors
    /// [`Error::Document`] if serialisation fails.
    pub fn to_json(&self) -> Result<String> {
        let mut text = serde_json::to_string(self).map_err(Error::document)?;
        text.push('\n');
        Ok(text)
    }

    /// Reads a part from JSON.
    ///
    /// # Errors
    /// [`Error::NotAPart`] if `text` is not such a document,
    /// [`Error::PartSchema`] if it is of another schema.
    pub fn from_json(text: &str) -> Result<Self> {
        #[derive(Deserialize)]
        struct Schema {
            schema: String,
        }
        let schema: Schema = serde_json::from_str(text).map_err(|error| Error::NotAPart {
            problem: error.to_string(),
        })?;
        if schema.schema != PART_SCHEMA {
            return Err(Error::PartSchema {
                found: schema.schema,
            });
        }
        serde_json::from_str(text).map_err(|error| Error::NotAPart {
            problem: error.to_string(),
        })
    }

    /// Whether `self` and `other` are parts of one ranking: the same pool,
    /// path and settings.
    fn same_ranking(&self, other: &Self) -> bool {
        self.catalog == other.catalog
            && self.points == other.points
            && self.times == other.times
            && self.settings == other.settings
    }
}

/// A ranking joined from its parts, with what it was computed from.
#[derive(Debug)]
pub struct MergedRanking {
    /// The pool.
    pub catalog: Catalog,
    /// Where it was read from.
    pub catalog_source: String,
    /// The path.
    pub path: Path,
    /// Where it was read from.
    pub path_source: String,
    /// The settings, with the `top` asked for.
    pub settings: SearchSettings,
    /// The ranking, as one [`crate::search`] gives.
    pub ranking: Ranking,
}

impl MergedRanking {
    /// What the ranking was computed from.
    pub fn inputs(&self) -> RankingInputs<'_> {
        RankingInputs {
            catalog: &self.catalog,
            catalog_source: &self.catalog_source,
            path: &self.path,
            path_source: &self.path_source,
            settings: &self.settings,
        }
    }
}

/// Joins named parts of a split ranking into the ranking one search gives
/// ([`merge`](crate::merge), which checks every part and result and
/// evaluates again what it calls verified; its errors name the parts by
/// the names given here), keeping the best `top` (default: the parts' own
/// `top`).
///
/// # Errors
/// [`Error::NoParts`]; [`Error::DifferentRankings`] naming two parts of
/// different pools, paths or settings; [`Error::TopAboveParts`] when `top`
/// is more than the parts kept; [`Error::InvalidPart`] when a part's pool
/// or path is invalid; those of [`merge`](crate::merge).
pub fn merge_parts(
    parts: Vec<(String, PartDocument)>,
    top: Option<usize>,
) -> Result<MergedRanking> {
    let Some((first_name, first)) = parts.first() else {
        return Err(Error::NoParts);
    };
    if let Some((other, _)) = parts.iter().find(|(_, part)| !part.same_ranking(first)) {
        return Err(Error::DifferentRankings {
            first: first_name.clone(),
            other: other.clone(),
        });
    }
    let invalid = |problem: String| Error::InvalidPart {
        part: first_name.clone(),
        problem,
    };
    let catalog =
        Catalog::from_description(first.catalog.clone()).map_err(|e| invalid(e.to_string()))?;
    let points: Vec<Point3<f64>> = first.points.iter().map(|&p| Point3::from(p)).collect();
    let path = match &first.times {
        Some(times) => Path::with_times(points, times.clone()),
        None => Path::new(points),
    }
    .map_err(|e| invalid(e.to_string()))?;
    let mut settings = first.settings.clone();
    let first_top = settings.top;
    if let Some(asked) = top {
        if asked > settings.top {
            return Err(Error::TopAboveParts {
                asked,
                kept: settings.top,
            });
        }
        settings.top = asked;
    }
    let (catalog_source, path_source) = (first.catalog_source.clone(), first.path_source.clone());
    let shards: Vec<(String, ShardRanking)> = parts
        .into_iter()
        .map(|(name, document)| (name, document.part))
        .collect();
    let ranking = merge_named(&catalog, &path, &settings, first_top, shards)?;
    Ok(MergedRanking {
        catalog,
        catalog_source,
        path,
        path_source,
        settings,
        ranking,
    })
}
