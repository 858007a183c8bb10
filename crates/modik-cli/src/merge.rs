//! `modik rank --shard I/N` parts as files, and `modik merge`, which joins
//! them into the ranking one `rank` gives.

use std::path::Path as FsPath;

use anyhow::{Context as _, Result};
use modik_modular::{Catalog, CatalogDescription};
use modik_path::Path;
use modik_path::nalgebra::Point3;
use modik_search::{SearchSettings, ShardRanking, merge};
use serde::{Deserialize, Serialize};

use crate::atomic::{check_outputs, write_atomically};
use crate::cli::MergeArgs;
use crate::rank::{Inputs, report, with_threads};

/// The `schema` value of a part (docs/search-json.md).
pub const PART_SCHEMA: &str = "modik-rank-part/1";

/// One part of a split ranking, as `rank --shard I/N --json FILE` writes it:
/// everything `merge` needs to join the parts and verify the best, without
/// the original files.
#[derive(Debug, Serialize, Deserialize)]
struct PartDocument {
    schema: String,
    catalog_source: String,
    catalog: CatalogDescription,
    path_source: String,
    /// The path's points, m.
    points: Vec<[f64; 3]>,
    /// The path's times, when it has them.
    times: Option<Vec<f64>>,
    settings: SearchSettings,
    part: ShardRanking,
}

/// Writes one part of a split ranking to `file`, with a line on stdout
/// saying what it holds.
///
/// # Errors
/// When the file cannot be written.
pub fn write_part(inputs: &Inputs<'_>, part: ShardRanking, file: &FsPath) -> Result<()> {
    let said = format!(
        "shard {}/{}: configurations {}..{} of {}, {} evaluated, best {} kept in {}",
        part.shard.index,
        part.shard.count,
        part.range.start,
        part.range.end,
        part.configurations,
        part.evaluated,
        part.results.len(),
        file.display()
    );
    let document = PartDocument {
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
    };
    let mut text = serde_json::to_string(&document).context("cannot serialise the part")?;
    text.push('\n');
    write_atomically(file, text.as_bytes())?;
    crate::output::write_stdout(format!("{said}\n").as_bytes())
}

/// Runs `modik merge`.
///
/// # Errors
/// Unreadable or malformed parts, parts of different rankings, a missing or
/// repeated shard, and verification failures, each as one line naming the
/// file.
pub fn run(args: &MergeArgs) -> Result<()> {
    let inputs: Vec<(&str, &FsPath)> = args.parts.iter().map(|p| ("part", p.as_path())).collect();
    let outputs: Vec<(&str, &FsPath)> = [("--json", &args.json), ("--csv", &args.csv)]
        .into_iter()
        .filter_map(|(what, file)| file.as_deref().map(|file| (what, file)))
        .collect();
    check_outputs(&inputs, &outputs)?;
    let mut documents = Vec::with_capacity(args.parts.len());
    for file in &args.parts {
        let text = std::fs::read_to_string(file)
            .with_context(|| format!("cannot read {}", file.display()))?;
        let document: PartDocument = serde_json::from_str(&text)
            .with_context(|| format!("{}: not a part of a split ranking", file.display()))?;
        if document.schema != PART_SCHEMA {
            anyhow::bail!(
                "{}: schema '{}', expected '{PART_SCHEMA}' (written by `modik rank --shard I/N --json FILE`)",
                file.display(),
                document.schema
            );
        }
        documents.push((file, document));
    }
    let Some((first_file, first)) = documents.first() else {
        anyhow::bail!("no parts to merge");
    };
    for (file, document) in &documents[1..] {
        let same = document.catalog == first.catalog
            && document.points == first.points
            && document.times == first.times
            && document.settings == first.settings;
        if !same {
            anyhow::bail!(
                "{} and {} are parts of different rankings (catalog, path or settings differ)",
                first_file.display(),
                file.display()
            );
        }
    }
    let (first_file, first) = &documents[0];
    let named = |error: anyhow::Error| error.context(first_file.display().to_string());
    let catalog = Catalog::from_description(first.catalog.clone()).map_err(|e| named(e.into()))?;
    let points: Vec<Point3<f64>> = first.points.iter().map(|&p| Point3::from(p)).collect();
    let path = match &first.times {
        Some(times) => Path::with_times(points, times.clone()),
        None => Path::new(points),
    }
    .map_err(|e| named(e.into()))?;
    let mut settings = first.settings.clone();
    if let Some(k) = args.top {
        let k = usize::try_from(k).unwrap_or(usize::MAX);
        if k > settings.top {
            anyhow::bail!(
                "--top {k}: the parts keep only their best {}, so the best {k} cannot be known (run the shards with --top {k})",
                settings.top
            );
        }
        settings.top = k;
    }
    let (catalog_source, path_source) = (first.catalog_source.clone(), first.path_source.clone());
    let parts: Vec<ShardRanking> = documents.into_iter().map(|(_, d)| d.part).collect();
    let ranking = with_threads(args.threads, || merge(&catalog, &path, &settings, parts))?
        .with_context(|| format!("{catalog_source} on {path_source}"))?;
    let inputs = Inputs {
        catalog: &catalog,
        catalog_source: &catalog_source,
        path: &path,
        path_source: &path_source,
        settings: &settings,
    };
    report(&ranking, &inputs, args.json.as_deref(), args.csv.as_deref())
}
