//! `modik rank --shard I/N` parts as files, and `modik merge`, which joins
//! them into the ranking one `rank` gives.

use std::path::Path as FsPath;

use anyhow::{Context as _, Result};
use modik_search::{PartDocument, RankingInputs, ShardRanking, merge_parts};

use crate::atomic::{check_outputs, write_atomically};
use crate::cli::MergeArgs;
use crate::rank::{report, with_threads};

/// Writes one part of a split ranking to `file` (a
/// [`PartDocument`]), with a line on stdout saying what it holds (on
/// stderr when `file` is standard output, so that it holds the JSON alone).
///
/// # Errors
/// When the file cannot be written.
pub fn write_part(inputs: &RankingInputs<'_>, part: ShardRanking, file: &FsPath) -> Result<()> {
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
    let text = PartDocument::new(inputs, part).to_json()?;
    write_atomically(file, text.as_bytes())?;
    if crate::atomic::is_stdout(file) {
        eprintln!("{said}");
        Ok(())
    } else {
        crate::output::write_stdout(format!("{said}\n").as_bytes())
    }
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
    let mut parts = Vec::with_capacity(args.parts.len());
    for file in &args.parts {
        let text = std::fs::read_to_string(file)
            .with_context(|| format!("cannot read {}", file.display()))?;
        let part = PartDocument::from_json(&text).with_context(|| file.display().to_string())?;
        parts.push((file.display().to_string(), part));
    }
    let top = args.top.map(|k| usize::try_from(k).unwrap_or(usize::MAX));
    let merged = with_threads(args.threads, || merge_parts(parts, top))??;
    report(
        &merged.ranking,
        &merged.inputs(),
        args.json.as_deref(),
        args.csv.as_deref(),
        Vec::new(),
    )
}
