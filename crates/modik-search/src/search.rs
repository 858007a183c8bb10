//! Ranking every configuration of a pool.

use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering as AtomicOrdering};

use modik_modular::{
    Catalog, Configuration, Configurations, JointStart, LabelStyle, configuration_count,
    enumeration_index,
};
use modik_path::Path;
use serde::{Deserialize, Serialize};

use crate::cost::CostWeights;
use crate::equivalence::Classifier;
use crate::error::{Error, Result};
use crate::evaluate::{Evaluation, EvaluationSettings, Evaluator};
use crate::sort::{Key, SortKey, compare_keys};
use crate::stream::evaluate_streamed;
use crate::topk::TopK;
use rayon::prelude::*;

/// Settings of [`search`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchSettings {
    /// How each configuration is evaluated.
    pub evaluation: EvaluationSettings,
    /// What the ranking sorts by (smallest first; ties by enumeration
    /// index).
    pub sort_by: SortKey,
    /// How many configurations the ranking keeps (`usize::MAX`: all). Only
    /// this many results are held in memory at any time.
    pub top: usize,
    /// Evaluate provably identical configurations once and report the
    /// result for each of them (see `docs/search-json.md`). Never applied
    /// with explicit start values, which are per position.
    pub deduplicate: bool,
    /// Which configurations the exact tracker verifies after the screen.
    pub verify: Verify,
    /// Skip configurations that a lower bound on their key shows cannot be
    /// among the results, before they are followed or part-way through a
    /// tracked run ([`Evaluator::evaluate_below`]); the results are the
    /// same either way (property tests check it), only fewer are
    /// evaluated.
    pub prune: bool,
}

/// Which configurations the exact tracker verifies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verify {
    /// None: the ranking is the screen's.
    None,
    /// The best K by the screen's numbers.
    Best(usize),
    /// Every configuration.
    All,
}

impl Verify {
    /// The default of `modik rank`: the best 10.
    pub const DEFAULT: Verify = Verify::Best(10);
}

impl SearchSettings {
    /// Every configuration of the paper's simple robot, by weighted cost.
    pub fn simple_robot() -> Self {
        Self::with_evaluation(EvaluationSettings::simple_robot())
    }

    /// Every configuration of the paper's three-stage robot, by weighted
    /// cost.
    pub fn three_stage_robot() -> Self {
        Self::with_evaluation(EvaluationSettings::three_stage_robot())
    }

    /// Every configuration of `catalog` with
    /// [`EvaluationSettings::for_catalog`], feasibility first
    /// ([`SortKey::Feasible`]), every configuration verified by the exact
    /// tracker ([`Verify::All`]).
    pub fn for_catalog(catalog: &Catalog) -> Self {
        Self {
            sort_by: SortKey::Feasible,
            verify: Verify::All,
            ..Self::with_evaluation(EvaluationSettings::for_catalog(catalog))
        }
    }

    fn with_evaluation(evaluation: EvaluationSettings) -> Self {
        Self {
            evaluation,
            sort_by: SortKey::Cost,
            top: usize::MAX,
            deduplicate: true,
            verify: Verify::DEFAULT,
            prune: true,
        }
    }
}

/// Results a ranking keeps by default when a pool has more configurations
/// than [`KEEP_ALL_UP_TO`].
pub const DEFAULT_TOP: usize = 100;

/// Pools of up to this many configurations keep every result by default.
pub const KEEP_ALL_UP_TO: u64 = 100_000;

/// Configurations a ranking takes on unless its caller raises the limit
/// (`modik rank --max-configurations`, `modik.rank(max_configurations=…)`):
/// at the tens of thousands a second a pool screens, 1e8 are hours.
pub const MAX_CONFIGURATIONS: u64 = 100_000_000;

/// How many results a ranking of a pool of `configurations` keeps by
/// default: all of a small pool, the best [`DEFAULT_TOP`] of a large one
/// (so memory does not grow with the pool).
pub fn default_top(configurations: u64) -> usize {
    if configurations > KEEP_ALL_UP_TO {
        DEFAULT_TOP
    } else {
        usize::MAX
    }
}

/// One entry of a [`Ranking`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ranked {
    /// 1-based rank.
    pub rank: usize,
    /// The configuration's evaluation.
    #[serde(flatten)]
    pub evaluation: Evaluation,
}

/// The ranked configurations of a pool on a path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ranking {
    /// Number of configurations of the pool, all of which were covered.
    pub configurations: u64,
    /// Number of evaluations actually run (fewer than `configurations` when
    /// identical configurations were evaluated once, or bounds pruned some),
    /// not counting the pilot each part of a split search screens to prune
    /// by. Depends on how a split search was split (each part prunes by its
    /// own best and that pilot), unlike the results.
    pub evaluated: u64,
    /// Configurations (representatives of classes) not evaluated, or whose
    /// tracked run was stopped part-way, because a lower bound on their key
    /// showed they could not be among the results
    /// ([`Evaluator::evaluate_below`]). Depends on the split, as
    /// `evaluated`.
    pub pruned: u64,
    /// Number of results verified by the exact tracker.
    pub verified: u64,
    /// What the ranking is sorted by.
    pub sort_by: SortKey,
    /// The weights of the cost.
    pub weights: CostWeights,
    /// The best `top` configurations, best first.
    pub results: Vec<Ranked>,
}

/// How far a search has got.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SearchProgress {
    /// Configurations of the enumeration walked so far.
    pub done: u64,
    /// Configurations to walk (the pool's, or the shard's).
    pub total: u64,
}

/// One of `count` contiguous parts of a pool's enumeration, to split one
/// search over processes or machines ([`search_shard`], then [`merge`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Shard {
    /// Which part, from 0.
    pub index: u64,
    /// Number of parts.
    pub count: u64,
}

impl Shard {
    /// The whole enumeration as one part.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Part `index` of `count`.
    ///
    /// # Errors
    /// [`Error::InvalidShard`] unless `index < count`.
    pub fn new(index: u64, count: u64) -> Result<Self> {
        if index >= count {
            return Err(Error::InvalidShard { index, count });
        }
        Ok(Self { index, count })
    }

    /// The enumeration indices of this part of `total` configurations:
    /// `[⌊i T / N⌋, ⌊(i + 1) T / N⌋)`, so that the parts tile `0..T` and
    /// differ in length by at most one.
    pub fn range(&self, total: u64) -> Range<u64> {
        let at = |i: u64| (u128::from(i) * u128::from(total) / u128::from(self.count)) as u64;
        at(self.index)..at(self.index + 1)
    }
}

/// What a search of one [`Shard`] found: the best results of its part by
/// the screen, to be merged with the other parts' ([`merge`]). The exact
/// tracker verifies after the merge (except under [`Verify::All`], where
/// every configuration is verified as it is screened).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardRanking {
    /// Which part.
    pub shard: Shard,
    /// Configurations of the whole pool.
    pub configurations: u64,
    /// The part's enumeration indices.
    pub range: Range<u64>,
    /// Configurations covered: those of the classes whose representative
    /// is in the part (members of a class may lie in other parts).
    pub covered: u64,
    /// Evaluations of the part's own classes run (the whole pool's pilot
    /// screened to prune by is not counted).
    pub evaluated: u64,
    /// Representatives not evaluated, or stopped part-way, because a lower
    /// bound on their key ([`Evaluator::evaluate_below`]) showed they could
    /// not be kept.
    pub pruned: u64,
    /// The best results by the screen, best first: as many as the ranking
    /// keeps and verifies.
    pub results: Vec<Evaluation>,
}

/// Evaluates every configuration of `catalog` on `path` and ranks them:
/// every configuration is screened by the settings' method, and the best K
/// by the screen (or all, per [`SearchSettings::verify`]) are verified by
/// the exact tracker. The verified ones come first, ordered by their
/// verified numbers; the rest follow in the screen's order.
///
/// Runs on the current rayon thread pool (wrap the call in
/// `ThreadPool::install` to choose the threads). The enumeration is
/// streamed: at most a chunk of configurations and the best
/// [`SearchSettings::top`] results are held at a time. The ranking does not
/// depend on the number of threads, nor on how the work is split into
/// shards: it is [`merge`] of the one [`Shard::WHOLE`].
///
/// # Errors
/// Those of [`Evaluator::new`], and the first [`Error::Configuration`] in
/// enumeration order.
pub fn search(catalog: &Catalog, path: &Path, settings: &SearchSettings) -> Result<Ranking> {
    search_with_progress(catalog, path, settings, &mut |_| {})
}

/// [`search`], calling `progress` as configurations are covered (from the
/// calling thread, in increasing order of `done`).
///
/// # Errors
/// As [`search`].
pub fn search_with_progress(
    catalog: &Catalog,
    path: &Path,
    settings: &SearchSettings,
    progress: &mut dyn FnMut(SearchProgress),
) -> Result<Ranking> {
    let part = search_shard(catalog, path, settings, Shard::WHOLE, progress)?;
    merge(catalog, path, settings, vec![part])
}

/// Screens the configurations of one part of `catalog`'s enumeration on
/// `path`: each [`Shard`] of a split search is run by this function (on
/// any machine), and [`merge`] joins the parts into the ranking [`search`]
/// gives.
///
/// # Errors
/// As [`search`].
pub fn search_shard(
    catalog: &Catalog,
    path: &Path,
    settings: &SearchSettings,
    shard: Shard,
    progress: &mut dyn FnMut(SearchProgress),
) -> Result<ShardRanking> {
    let evaluator = Evaluator::new(catalog, path, &settings.evaluation)?;
    let configurations = configuration_count(catalog.len()).ok_or(Error::PoolTooLarge {
        modules: catalog.len(),
    })?;
    let shard = Shard::new(shard.index, shard.count)?;
    let range = shard.range(configurations);
    let classifier = classifier(catalog, settings);
    let style = settings.evaluation.label_style;
    let sort_by = settings.sort_by;
    let verify_all = settings.verify == Verify::All;
    // Under `Verify::All` every configuration's key is its verified one, so
    // the threshold bounds the tracker's runs: the screen is pruned only by
    // the reach bound, which bounds every motion.
    let screen = |configuration: &Configuration, threshold: Key| match evaluator.evaluate_below(
        configuration,
        sort_by,
        threshold,
    )? {
        Some(screened) if verify_all => evaluator.verify_below(screened, sort_by, threshold),
        screened => Ok(screened),
    };
    let mut top = TopK::new(kept(settings));
    let (mut evaluated, mut covered, mut pruned) = (0u64, 0u64, 0u64);
    // Read by the progress callback between chunks, written by the sink.
    let walked = std::cell::Cell::new(0u64);
    // The failure of the configuration first in the enumeration.
    let mut failure: Option<(u64, Error)> = None;
    // A few configurations of every length first, then the rest longest
    // first: the best of every length fill the selection early (the short
    // ones move least, the long ones reach furthest), and the bounds of the
    // rest can then prune them. The selection does not depend on the order.
    let (pilots, rests) = screening_parts(catalog.len(), &range);
    let representatives = in_order(
        catalog.len(),
        pilots.into_iter().chain(rests.into_iter().rev()),
    )
    .inspect(|_| walked.set(walked.get() + 1))
    .filter(|(c, _)| classifier.is_representative(c));
    // A part of the enumeration prunes from the start by the pilot of the
    // whole pool ([`pilot_floor`]); the whole enumeration has it in range.
    // Its runs are not counted: `evaluated` and `pruned` count the part's
    // own classes.
    let floor = if settings.prune {
        pilot_floor(catalog.len(), &range, &classifier, kept(settings), |c| {
            screen(c, Key::UNBOUNDED)
                .ok()
                .flatten()
                .map(|e| sort_by.value(&e))
        })
    } else {
        Key::UNBOUNDED
    };
    // The key of the worst kept result once the selection is full (+∞
    // before), or the floor if lower: a configuration whose lower bound
    // exceeds it cannot be kept, and is not evaluated. Written by the sink
    // between chunks, read by the chunk's evaluations, so what is pruned
    // does not depend on the threads.
    let threshold = SharedKey::new(floor);
    evaluate_streamed(
        representatives,
        |(configuration, _)| {
            let threshold = if settings.prune {
                threshold.load()
            } else {
                Key::UNBOUNDED
            };
            screen(configuration, threshold)
        },
        |(configuration, index), result| {
            covered += classifier.class_size(&configuration).unwrap_or(u64::MAX);
            let evaluation = match result {
                Ok(Some(evaluation)) => evaluation,
                Ok(None) => {
                    pruned += 1;
                    return;
                }
                Err(error) => {
                    if failure.as_ref().is_none_or(|(first, _)| index < *first) {
                        failure = Some((index, error));
                    }
                    return;
                }
            };
            if failure.is_some() {
                return;
            }
            evaluated += 1;
            let key = sort_by.value(&evaluation);
            // Every member shares the key, and the representative has the
            // smallest index of its class: if it is not kept, none is.
            if !top.admits(key, evaluation.index) {
                return;
            }
            for indices in classifier.members(&configuration) {
                let index = enumeration_index(catalog.len(), &indices);
                top.push_with(key, index, || {
                    if indices == configuration.indices() {
                        evaluation.clone()
                    } else {
                        relabel(catalog, &evaluation, indices, style)
                    }
                });
            }
            if let Some(worst) = top.worst_key() {
                threshold.store(std::cmp::min_by(worst, floor, |a, b| compare_keys(*a, *b)));
            }
        },
        &mut |_| {
            progress(SearchProgress {
                done: walked.get(),
                total: range.end - range.start,
            })
        },
    );
    if let Some((_, error)) = failure {
        return Err(error);
    }
    progress(SearchProgress {
        done: range.end - range.start,
        total: range.end - range.start,
    });
    Ok(ShardRanking {
        shard,
        configurations,
        range,
        covered,
        evaluated,
        pruned,
        results: top.into_sorted_vec(),
    })
}

/// Configurations of up to this many modules are all screened first: the
/// least a configuration can move, and few (820 of a pool of 10).
const SHORT_PILOT_MODULES: usize = 3;

/// How many configurations of each longer length are screened first.
const PILOT_PER_LENGTH: u64 = 64;

/// The parts of `range` of a pool of `n` modules, each within one length:
/// the pilot (those of up to [`SHORT_PILOT_MODULES`] modules and the first
/// [`PILOT_PER_LENGTH`] of every longer length) and the rest, both shortest
/// first. The search screens the pilot, then the rest longest first.
fn screening_parts(n: usize, range: &Range<u64>) -> (Vec<Range<u64>>, Vec<Range<u64>>) {
    // The index range of each length: P(n, 1), P(n, 2), … configurations.
    let mut pilots = Vec::with_capacity(n);
    let mut rests = Vec::with_capacity(n);
    let (mut start, mut count) = (0u64, 1u64);
    for k in 1..=n {
        count = count.saturating_mul((n - k + 1) as u64);
        let end = start.saturating_add(count);
        let part = start.max(range.start)..end.min(range.end);
        let pilot = if k <= SHORT_PILOT_MODULES {
            u64::MAX
        } else {
            PILOT_PER_LENGTH
        };
        let split = part
            .start
            .saturating_add(pilot)
            .min(part.end)
            .max(part.start);
        pilots.push(part.start..split);
        rests.push(split..part.end);
        start = end;
    }
    (pilots, rests)
}

/// The configurations of the index ranges `parts` of a pool of `n`
/// modules, in that order, with their enumeration indices.
fn in_order(
    n: usize,
    parts: impl Iterator<Item = Range<u64>>,
) -> impl Iterator<Item = (Configuration, u64)> {
    parts
        .filter(|part| part.start < part.end)
        .flat_map(move |part| {
            let length = usize::try_from(part.end - part.start).unwrap_or(usize::MAX);
            Configurations::starting_at(n, part.start)
                .take(length)
                .zip(part)
        })
}

/// A key no configuration of the merged ranking exceeds, from the pilot of
/// the whole enumeration ([`screening_parts`]) outside `range`: the
/// `kept`-th best of their keys (`key` of each representative, counted for
/// every member of its class), or +∞ when they are fewer. At least `kept`
/// configurations have a key at most this, so one whose key exceeds it is
/// not among the `kept` best; a part of a split search prunes by it from
/// the start, where it would otherwise prune by the best of its own part
/// alone (a part of only the longest configurations, say). Configurations
/// whose `key` is `None` (an error, reported by the part that holds them)
/// are left out.
fn pilot_floor(
    n: usize,
    range: &Range<u64>,
    classifier: &Classifier,
    kept: usize,
    key: impl Fn(&Configuration) -> Option<Key> + Sync,
) -> Key {
    let total = configuration_count(n).unwrap_or(u64::MAX);
    let (pilots, _) = screening_parts(n, &(0..total));
    let outside = pilots.into_iter().flat_map(|part| {
        [
            part.start..part.end.min(range.start),
            part.start.max(range.end)..part.end,
        ]
    });
    let representatives: Vec<Configuration> = in_order(n, outside)
        .map(|(c, _)| c)
        .filter(|c| classifier.is_representative(c))
        .collect();
    let mut keys: Vec<(Key, u64)> = representatives
        .par_iter()
        .filter_map(|c| Some((key(c)?, classifier.class_size(c).unwrap_or(1))))
        .collect();
    keys.sort_by(|a, b| compare_keys(a.0, b.0));
    let mut counted = 0u64;
    keys.iter()
        .find(|&&(_, members)| {
            counted = counted.saturating_add(members);
            counted >= kept as u64
        })
        .map_or(Key::UNBOUNDED, |&(key, _)| key)
}

/// A ranking key shared between the sink, which writes it between chunks,
/// and a chunk's evaluations, which read it.
struct SharedKey {
    shortfall_m: AtomicU64,
    value: AtomicU64,
}

impl SharedKey {
    fn new(key: Key) -> Self {
        Self {
            shortfall_m: AtomicU64::new(key.shortfall_m.to_bits()),
            value: AtomicU64::new(key.value.to_bits()),
        }
    }

    fn load(&self) -> Key {
        Key {
            shortfall_m: f64::from_bits(self.shortfall_m.load(AtomicOrdering::Relaxed)),
            value: f64::from_bits(self.value.load(AtomicOrdering::Relaxed)),
        }
    }

    fn store(&self, key: Key) {
        self.shortfall_m
            .store(key.shortfall_m.to_bits(), AtomicOrdering::Relaxed);
        self.value
            .store(key.value.to_bits(), AtomicOrdering::Relaxed);
    }
}

/// Joins the parts of a split search ([`search_shard`] with the same pool,
/// path and settings for every [`Shard`] of one count) into the ranking
/// [`search`] gives on one machine, and verifies its best K by the exact
/// tracker.
///
/// # Errors
/// [`Error::CannotMerge`] unless the parts are each shard of one count
/// exactly once for this pool; those of [`Evaluator::new`] and of the
/// verification.
pub fn merge(
    catalog: &Catalog,
    path: &Path,
    settings: &SearchSettings,
    parts: Vec<ShardRanking>,
) -> Result<Ranking> {
    let evaluator = Evaluator::new(catalog, path, &settings.evaluation)?;
    let configurations = configuration_count(catalog.len()).ok_or(Error::PoolTooLarge {
        modules: catalog.len(),
    })?;
    check_parts(&parts, configurations)?;
    check_results(catalog, &parts)?;
    let sort_by = settings.sort_by;
    let mut top = TopK::new(kept(settings));
    let (mut evaluated, mut pruned) = (0u64, 0u64);
    for part in parts {
        evaluated += part.evaluated;
        pruned += part.pruned;
        for evaluation in part.results {
            top.push(sort_by.value(&evaluation), evaluation.index, evaluation);
        }
    }
    let mut kept = top.into_sorted_vec();
    if let Verify::Best(k) = settings.verify {
        // The best K by the screen, verified and ordered by their verified
        // numbers, come first; the rest keep the screen's order, so that a
        // ranking's first `top` are those of the full ranking.
        let mut verified: Vec<Evaluation> = kept
            .par_drain(..k.min(kept.len()))
            .map(|evaluation| evaluator.verify(evaluation))
            .collect::<Result<_>>()?;
        verified.sort_by(|a, b| {
            compare_keys(sort_by.value(a), sort_by.value(b)).then(a.index.cmp(&b.index))
        });
        kept.splice(0..0, verified);
    }
    kept.truncate(settings.top);
    let verified_count = kept.iter().filter(|e| e.verified.is_some()).count() as u64;
    let results = kept
        .into_iter()
        .enumerate()
        .map(|(i, evaluation)| Ranked {
            rank: i + 1,
            evaluation,
        })
        .collect();
    Ok(Ranking {
        configurations,
        evaluated,
        pruned,
        verified: verified_count,
        sort_by,
        weights: settings.evaluation.weights,
        results,
    })
}

/// The classifier the settings ask for: never with explicit start values,
/// which are per position.
fn classifier(catalog: &Catalog, settings: &SearchSettings) -> Classifier {
    let per_position_start = matches!(settings.evaluation.start, JointStart::Values(_));
    Classifier::new(catalog, settings.deduplicate && !per_position_start)
}

/// How many results a part keeps: the ranking's, and those verified.
fn kept(settings: &SearchSettings) -> usize {
    match settings.verify {
        Verify::Best(k) => settings.top.max(k),
        Verify::None | Verify::All => settings.top,
    }
}

/// Checks that every result of `parts` is a configuration of `catalog` at
/// its own enumeration index (parts may come from files).
fn check_results(catalog: &Catalog, parts: &[ShardRanking]) -> Result<()> {
    for part in parts {
        for evaluation in &part.results {
            let indices = evaluation.configuration.indices();
            let valid = Configuration::new(catalog, indices.to_vec()).is_ok()
                && enumeration_index(catalog.len(), indices) == evaluation.index;
            if !valid {
                return Err(Error::CannotMerge {
                    problem: format!(
                        "shard {}/{}: result {} ({:?}, index {}) is not a configuration of this pool at its index",
                        part.shard.index,
                        part.shard.count,
                        evaluation.label,
                        indices,
                        evaluation.index
                    ),
                });
            }
        }
    }
    Ok(())
}

/// Checks that `parts` are each shard of one count exactly once, for a pool
/// of `configurations`, and that together they cover every configuration.
fn check_parts(parts: &[ShardRanking], configurations: u64) -> Result<()> {
    let count = parts.first().map_or(1, |p| p.shard.count);
    let mut seen = vec![
        false;
        usize::try_from(count)
            .unwrap_or(usize::MAX)
            .min(parts.len() + 1)
    ];
    let mut problem = None;
    for part in parts {
        let index = usize::try_from(part.shard.index).ok();
        if part.shard.count != count {
            problem = Some(format!(
                "shard {}/{} among shards of {count}",
                part.shard.index, part.shard.count
            ));
        } else if part.configurations != configurations {
            problem = Some(format!(
                "shard {}/{count} is of a pool of {} configurations, not {configurations}",
                part.shard.index, part.configurations
            ));
        } else if let Some(slot) = index.and_then(|i| seen.get_mut(i)) {
            if std::mem::replace(slot, true) {
                problem = Some(format!("shard {}/{count} is given twice", part.shard.index));
            }
        } else {
            problem = Some(format!("{} parts of {count} shards", parts.len()));
        }
        if problem.is_some() {
            break;
        }
    }
    if problem.is_none() && (parts.len() as u64) != count {
        problem = Some(format!("{} of {count} shards given", parts.len()));
    }
    let covered: u64 = parts.iter().map(|p| p.covered).fold(0, u64::saturating_add);
    if problem.is_none() && covered != configurations {
        problem = Some(format!(
            "the shards cover {covered} of {configurations} configurations (were they run with the same settings?)"
        ));
    }
    match problem {
        Some(problem) => Err(Error::CannotMerge { problem }),
        None => Ok(()),
    }
}

/// The evaluation of `representative` reported for the identical
/// configuration `indices`.
fn relabel(
    catalog: &Catalog,
    representative: &Evaluation,
    indices: Vec<usize>,
    style: LabelStyle,
) -> Evaluation {
    let configuration = Configuration::new(catalog, indices).expect(
        "a permutation of a valid configuration is valid: the same modules in another order",
    );
    Evaluation {
        index: enumeration_index(catalog.len(), configuration.indices()),
        label: configuration.label(catalog, style),
        configuration,
        evaluated_as: representative.label.clone(),
        ..representative.clone()
    }
}
