//! `modik rank`: evaluate and rank every configuration of a catalog.

use std::fmt::Write as _;
use std::path::Path as FsPath;

use std::time::{Duration, Instant};

use anyhow::{Context as _, Result};
use indicatif::HumanDuration;
use modik_modular::{Catalog, Configurations, configuration_count};
use modik_search::{
    CostWeights, Evaluator, MAX_CONFIGURATIONS, Metrics, Ranked, Ranking, RankingDocument,
    RankingInputs, SearchSettings, Shard, ShardRanking, SortKey, default_top, merge, search_shard,
};
use serde::Serialize;
use unicode_width::UnicodeWidthStr;

use crate::atomic::{check_outputs, present, write_all_atomically};
use crate::cli::RankArgs;
use crate::input::{CatalogInput, PathInput, PointLimit, load_catalog, load_path};
use crate::output::{printable, write_stdout};
use crate::progress::Progress;
use modik_mapping::NamedCurve;

/// One row of `--csv`: the screen's numbers, then the verified ones (empty
/// cells where not verified). Flat, as CSV needs.
#[derive(Debug, Serialize)]
struct CsvRow<'a> {
    rank: usize,
    label: &'a str,
    method: &'static str,
    cost: f64,
    cost_actuation: f64,
    cost_inertia: f64,
    cost_error: f64,
    mean_error_m: f64,
    max_error_m: f64,
    rms_error_m: f64,
    one_norm_error_m: f64,
    reachable: bool,
    fraction_followed: f64,
    first_off_path_sample: Option<usize>,
    max_joint_jump: f64,
    limit_steps: usize,
    operations_per_step: Option<u64>,
    modules: usize,
    dof: usize,
    index: u64,
    evaluated_as: &'a str,
    verified_cost: Option<f64>,
    verified_mean_error_m: Option<f64>,
    verified_max_error_m: Option<f64>,
    verified_rms_error_m: Option<f64>,
    verified_reachable: Option<bool>,
    verified_fraction_followed: Option<f64>,
    verified_first_off_path_sample: Option<usize>,
    verified_max_joint_jump: Option<f64>,
    verified_limit_steps: Option<usize>,
    verified_min_sigma: Option<f64>,
}

impl<'a> CsvRow<'a> {
    fn new(entry: &'a Ranked) -> Self {
        let e = &entry.evaluation;
        let s = &e.screen;
        let v = e.verified.as_ref();
        Self {
            rank: entry.rank,
            label: &e.label,
            method: e.method.name(),
            cost: s.cost,
            cost_actuation: s.cost_terms.actuation,
            cost_inertia: s.cost_terms.inertia,
            cost_error: s.cost_terms.error,
            mean_error_m: s.mean_error_m,
            max_error_m: s.max_error_m,
            rms_error_m: s.rms_error_m,
            one_norm_error_m: s.one_norm_error_m,
            reachable: s.reachable,
            fraction_followed: s.fraction_followed,
            first_off_path_sample: s.first_off_path_sample,
            max_joint_jump: s.max_joint_jump,
            limit_steps: s.limit_steps,
            operations_per_step: e.operations_per_step,
            modules: e.modules,
            dof: e.dof,
            index: e.index,
            evaluated_as: &e.evaluated_as,
            verified_cost: v.map(|m| m.cost),
            verified_mean_error_m: v.map(|m| m.mean_error_m),
            verified_max_error_m: v.map(|m| m.max_error_m),
            verified_rms_error_m: v.map(|m| m.rms_error_m),
            verified_reachable: v.map(|m| m.reachable),
            verified_fraction_followed: v.map(|m| m.fraction_followed),
            verified_first_off_path_sample: v.and_then(|m| m.first_off_path_sample),
            verified_max_joint_jump: v.map(|m| m.max_joint_jump),
            verified_limit_steps: v.map(|m| m.limit_steps),
            verified_min_sigma: v.and_then(|m| m.min_sigma),
        }
    }
}

/// Runs `modik rank`.
///
/// # Errors
/// Bad input files or options, and search failures, each as one line
/// naming the file or option.
pub fn run(args: &RankArgs) -> Result<()> {
    let inputs = [("catalog", &args.catalog), ("--path", &args.path.path)];
    let outputs = [
        ("--json", &args.json),
        ("--csv", &args.csv),
        ("--plot", &args.plot),
        ("--view", &args.view),
    ];
    check_outputs(&present(&inputs), &present(&outputs))?;
    modik_search::check_threads(args.threads).context("--threads")?;
    let CatalogInput {
        catalog,
        source: catalog_source,
    } = load_catalog(args.catalog.as_deref())?;
    let threads = args.threads.unwrap_or_else(rayon::current_num_threads);
    let dof = catalog.modules().iter().map(|m| m.dof()).sum();
    let limit = PointLimit {
        workers: threads,
        dof,
    };
    let PathInput {
        path,
        source: path_source,
    } = load_path(&args.path, NamedCurve::CurvedSinusoid, limit)?;
    let total = configuration_count(catalog.len()).with_context(|| {
        format!(
            "{catalog_source}: a pool of {} modules has more than 2^64 configurations",
            catalog.len()
        )
    })?;
    let settings = settings(args, &catalog, total);
    let shard = args.shard.unwrap_or(Shard::WHOLE);
    let range = shard.range(total);
    let context = || format!("{catalog_source} on {path_source}");
    let part = with_threads(args.threads, || -> Result<ShardRanking> {
        let evaluator = Evaluator::new(&catalog, &path, &settings.evaluation)?;
        say_before_doing(&evaluator, &range, threads, args)?;
        let mut progress = Progress::new(range.end - range.start, "ranking", args.quiet);
        let part = search_shard(&catalog, &path, &settings, shard, &mut |p| {
            progress.set(p.done);
        });
        progress.finish();
        Ok(part?)
    })?
    .with_context(context)?;
    let inputs = RankingInputs {
        catalog: &catalog,
        catalog_source: &catalog_source,
        path: &path,
        path_source: &path_source,
        settings: &settings,
    };
    if args.shard.is_some() {
        let file = args.json.as_deref().context("--shard needs --json")?;
        return crate::merge::write_part(&inputs, part, file);
    }
    let ranking = with_threads(args.threads, || {
        merge(&catalog, &path, &settings, vec![part])
    })?
    .with_context(context)?;
    let mut pictures: Vec<(&FsPath, Vec<u8>)> = Vec::new();
    if let Some(file) = &args.plot {
        let svg = with_threads(args.threads, || {
            crate::plots::ranking_svg(&ranking, &inputs)
        })??;
        pictures.push((file, svg.into_bytes()));
    }
    if let Some(file) = &args.view {
        pictures.push((
            file,
            crate::view::best_page(&ranking, &inputs)?.into_bytes(),
        ));
    }
    report(
        &ranking,
        &inputs,
        args.json.as_deref(),
        args.csv.as_deref(),
        pictures,
    )
}

/// Prints `ranking` as a table and writes the `--json` and `--csv` files
/// asked for, with the `more` files given, all together
/// ([`write_all_atomically`]: an interrupt or a failed write leaves every
/// output as it was).
///
/// # Errors
/// When an output cannot be written.
pub fn report(
    ranking: &Ranking,
    inputs: &RankingInputs<'_>,
    json: Option<&FsPath>,
    csv: Option<&FsPath>,
    more: Vec<(&FsPath, Vec<u8>)>,
) -> Result<()> {
    let RankingInputs {
        catalog,
        path,
        path_source,
        ..
    } = inputs;
    let tolerance_m = inputs.settings.evaluation.reach_tol_m;
    write_stdout(
        table(
            ranking,
            catalog.name(),
            path_source,
            path.point_count(),
            tolerance_m,
        )
        .as_bytes(),
    )?;
    let mut outputs: Vec<(&FsPath, Vec<u8>)> = Vec::new();
    if let Some(file) = json {
        outputs.push((
            file,
            RankingDocument::new(inputs, ranking)
                .to_json()?
                .into_bytes(),
        ));
    }
    if let Some(file) = csv {
        outputs.push((file, csv_bytes(ranking, file)?));
    }
    outputs.extend(more);
    let outputs: Vec<(&FsPath, &[u8])> = outputs
        .iter()
        .map(|(file, bytes)| (*file, bytes.as_slice()))
        .collect();
    write_all_atomically(&outputs)
}

/// The longest estimated run `rank` starts without `--max-configurations`.
const MAX_ESTIMATE: Duration = Duration::from_secs(3600);

/// Runs taking longer than this by the estimate are announced.
const ANNOUNCE_ESTIMATE: Duration = Duration::from_secs(10);

/// How many configurations, at most, are timed for the estimate.
const TIMED: u64 = 64;

/// How long the timing may take at most.
const TIMING: Duration = Duration::from_millis(300);

/// Before the bulk of the work: the number of configurations of `range`
/// and an estimate of the time, from the measured rate of up to [`TIMED`]
/// of them spread over the range. Refuses more than
/// [`MAX_CONFIGURATIONS`], or an estimate over [`MAX_ESTIMATE`], unless
/// `--max-configurations` says otherwise; announces long runs on stderr.
fn say_before_doing(
    evaluator: &Evaluator<'_>,
    range: &std::ops::Range<u64>,
    threads: usize,
    args: &RankArgs,
) -> Result<()> {
    let count = range.end - range.start;
    let n = evaluator.catalog().len();
    let started = Instant::now();
    let mut timed = 0u64;
    while timed < TIMED.min(count) && started.elapsed() < TIMING {
        // Spread over the range: sizes differ in cost.
        let index = range.start + timed * count / TIMED.min(count);
        if let Some(configuration) = Configurations::starting_at(n, index).next() {
            // Only the time counts here; a failure is reported by the run.
            let _ = evaluator.evaluate(&configuration);
        }
        timed += 1;
    }
    let per_second = timed as f64 / started.elapsed().as_secs_f64().max(1e-9) * threads as f64;
    // An empty part (`--shard 0/100` of a small pool) takes no time; its
    // rate, 0/0, is not a number.
    let estimate = if timed == 0 {
        Duration::ZERO
    } else {
        Duration::from_secs_f64((count as f64 / per_second).min(1e15))
    };
    let said = format!(
        "{count} configurations at about {per_second:.0} a second on {threads} threads (timed on {timed}): up to {} (identical ones are evaluated once, and bounds skip or stop many, so it may take far less)",
        HumanDuration(estimate)
    );
    let limit = args.max_configurations.unwrap_or(MAX_CONFIGURATIONS);
    if count > limit {
        anyhow::bail!(
            "{said}; that is more than the {limit} configurations allowed: raise the limit with --max-configurations {count}, split the run with --shard I/N, or use fewer modules"
        );
    }
    if args.max_configurations.is_none() && estimate > MAX_ESTIMATE {
        anyhow::bail!(
            "{said}; that is longer than the hour allowed: allow it with --max-configurations {count}, or split the run with --shard I/N"
        );
    }
    if estimate > ANNOUNCE_ESTIMATE && !args.quiet {
        eprintln!("ranking {said}");
    }
    Ok(())
}

fn settings(args: &RankArgs, catalog: &Catalog, total: u64) -> SearchSettings {
    let mut settings = SearchSettings::for_catalog(catalog);
    let evaluation = &mut settings.evaluation;
    evaluation.method = args.method;
    evaluation.placement = args.placement;
    settings.verify = args.verify;
    evaluation.start = args.start.clone();
    evaluation.reach_tol_m = args.tolerance;
    evaluation.weights = CostWeights {
        actuation: args.weight_actuation,
        inertia: args.weight_inertia,
        error: args.weight_error,
    };
    settings.sort_by = args.sort_by;
    settings.top = match args.top {
        Some(k) => usize::try_from(k).unwrap_or(usize::MAX),
        None => default_top(total),
    };
    settings.deduplicate = !args.no_dedup;
    settings
}

/// Runs `f` on a pool of `threads` threads, or on the global pool
/// ([`modik_search::with_threads`]), with errors naming `--threads`.
pub fn with_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T> {
    modik_search::with_threads(threads, f).context("--threads")
}

fn csv_bytes(ranking: &Ranking, file: &FsPath) -> Result<Vec<u8>> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    for entry in &ranking.results {
        writer
            .serialize(CsvRow::new(entry))
            .with_context(|| format!("cannot write {}", file.display()))?;
    }
    writer
        .into_inner()
        .map_err(|error| anyhow::anyhow!("cannot write {}: {}", file.display(), error.error()))
}

/// The ranking as a plain-text table for the terminal.
fn table(ranking: &Ranking, catalog: &str, path: &str, points: usize, tolerance_m: f64) -> String {
    let (catalog, path) = (printable(catalog), printable(path));
    let mut out = String::new();
    let evaluated = if ranking.evaluated == ranking.configurations {
        String::new()
    } else if ranking.pruned == 0 {
        format!(
            " ({} evaluated, the rest provably identical)",
            ranking.evaluated
        )
    } else {
        format!(
            " ({} evaluated, {} ruled out by a bound on their {}, the rest provably identical)",
            ranking.evaluated, ranking.pruned, ranking.sort_by
        )
    };
    // Writing to a String cannot fail.
    let _ = writeln!(
        out,
        "{catalog}: {} configurations{evaluated} on {path} ({points} points), by {}; {} verified by the tracker; a configuration follows the path when every point is within {tolerance_m:e} m",
        ranking.configurations, ranking.sort_by, ranking.verified
    );
    let nothing_follows = ranking
        .results
        .iter()
        .all(|r| !r.evaluation.metrics().reachable);
    if ranking.sort_by == SortKey::Feasible && nothing_follows && !ranking.results.is_empty() {
        let _ = writeln!(
            out,
            "no configuration follows the path within {tolerance_m:e} m; closest first"
        );
    }
    let header = [
        "rank",
        "config",
        "screen",
        "cost",
        "max err m",
        "verified cost",
        "max err m",
        "mean err m",
        "followed",
        "follows",
        "limits",
    ];
    let verified = |e: &modik_search::Evaluation, f: fn(&Metrics) -> String| {
        e.verified.as_ref().map_or_else(|| "-".to_owned(), f)
    };
    let rows: Vec<[String; 11]> = ranking
        .results
        .iter()
        .map(|entry| {
            let e = &entry.evaluation;
            let best = e.metrics();
            [
                entry.rank.to_string(),
                printable(&e.label),
                e.method.name().to_owned(),
                number(e.screen.cost),
                number(e.screen.max_error_m),
                verified(e, |m| number(m.cost)),
                verified(e, |m| number(m.max_error_m)),
                verified(e, |m| number(m.mean_error_m)),
                format!("{:.1} %", 100.0 * best.fraction_followed),
                if best.reachable { "yes" } else { "no" }.to_owned(),
                best.limit_steps.to_string(),
            ]
        })
        .collect();
    // Aligned by display width: a CJK character takes two columns, a
    // combining accent none.
    let mut widths = header.map(UnicodeWidthStr::width);
    for row in &rows {
        for (width, cell) in widths.iter_mut().zip(row) {
            *width = (*width).max(cell.width());
        }
    }
    let line = |cells: &[&str]| {
        let padded: Vec<String> = cells
            .iter()
            .zip(widths)
            .enumerate()
            .map(|(i, (cell, width))| {
                // Padded by hand: `format!`'s width is limited to u16::MAX.
                let pad = " ".repeat(width.saturating_sub(cell.width()));
                if i == 1 {
                    format!("{cell}{pad}")
                } else {
                    format!("{pad}{cell}")
                }
            })
            .collect();
        padded.join("  ").trim_end().to_owned()
    };
    let _ = writeln!(out, "{}", line(&header));
    for row in &rows {
        let cells: Vec<&str> = row.iter().map(String::as_str).collect();
        let _ = writeln!(out, "{}", line(&cells));
    }
    out
}

/// Four significant digits, in scientific notation away from 1.
fn number(value: f64) -> String {
    if value == 0.0 {
        "0".to_owned()
    } else if (1e-3..1e5).contains(&value.abs()) {
        format!("{value:.4}")
    } else {
        format!("{value:.3e}")
    }
}
