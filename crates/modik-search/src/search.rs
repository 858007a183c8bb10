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
use crate::evaluate::{Evaluation, EvaluationSettings, Evaluator, Method, Metrics};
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
#[serde(rename_all = "kebab-case")]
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
/// shards: it is the one [`Shard::WHOLE`] joined as [`merge`] joins parts
/// (without checking it or evaluating its best again, since it was made
/// here).
///
/// # Errors
/// [`Error::ZeroTop`] for a `top` of 0, those of [`Evaluator::new`], and
/// the first [`Error::Configuration`] in enumeration order.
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
    let evaluator = Evaluator::new(catalog, path, &settings.evaluation)?;
    let configurations = part.configurations;
    let part = ("the whole pool".to_owned(), part);
    let classifier = classifier(catalog, settings);
    join(
        &evaluator,
        &classifier,
        settings,
        configurations,
        vec![part],
        false,
    )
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
    check_top(settings)?;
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
/// The parts are not trusted (they may come from files written on other
/// machines): every part must be its shard of the pool, with its range
/// and counts; every result a configuration whose class's first member
/// lies in its part's range, given once, with the labels its modules give
/// and numbers that can be an evaluation's ([`Error::InvalidResult`]).
/// What the merged ranking calls verified is the merge's own: the best K
/// it keeps (all it keeps under [`Verify::All`]) are evaluated again and
/// verified by the exact tracker, as [`search`] does, and a part whose
/// numbers for them the merge does not reproduce is refused. The results
/// past those K carry their part's screen numbers, checked but not
/// evaluated again; a part that leaves out a configuration of its range
/// cannot be told from one whose configurations were all worse without
/// evaluating its range again.
///
/// # Errors
/// [`Error::ZeroTop`] for a `top` of 0; [`Error::CannotMerge`] unless the
/// parts are each shard of one count exactly once for this pool;
/// [`Error::InvalidPartField`] and [`Error::InvalidResult`] for a part
/// that is not what its shard of this ranking can be; those of
/// [`Evaluator::new`] and of the evaluation.
pub fn merge(
    catalog: &Catalog,
    path: &Path,
    settings: &SearchSettings,
    parts: Vec<ShardRanking>,
) -> Result<Ranking> {
    let named = parts
        .into_iter()
        .map(|part| {
            let name = format!("shard {}/{}", part.shard.index, part.shard.count);
            (name, part)
        })
        .collect();
    merge_named(catalog, path, settings, settings.top, named)
}

/// [`merge`] of parts named by where they were read from (their files),
/// which its errors name, ranked with a `top` of `parts_top` (at least
/// `settings.top`, which the merge keeps).
pub(crate) fn merge_named(
    catalog: &Catalog,
    path: &Path,
    settings: &SearchSettings,
    parts_top: usize,
    parts: Vec<(String, ShardRanking)>,
) -> Result<Ranking> {
    check_top(settings)?;
    let evaluator = Evaluator::new(catalog, path, &settings.evaluation)?;
    let configurations = configuration_count(catalog.len()).ok_or(Error::PoolTooLarge {
        modules: catalog.len(),
    })?;
    check_parts(&parts, configurations)?;
    let parts_kept = kept(&SearchSettings {
        top: parts_top,
        ..settings.clone()
    });
    for (name, part) in &parts {
        check_counts(name, part, configurations, parts_kept)?;
    }
    let classifier = classifier(catalog, settings);
    check_results(
        &evaluator,
        &classifier,
        settings,
        &parts,
        path.point_count(),
    )?;
    join(
        &evaluator,
        &classifier,
        settings,
        configurations,
        parts,
        true,
    )
}

/// Refuses a `top` of 0.
fn check_top(settings: &SearchSettings) -> Result<()> {
    if settings.top == 0 {
        return Err(Error::ZeroTop);
    }
    Ok(())
}

/// A result of a named part, with its position there.
struct Claimed {
    part: std::sync::Arc<str>,
    position: usize,
    evaluation: Evaluation,
}

/// Joins checked `parts` into the ranking: the best by their numbers, the
/// best K of them verified by the exact tracker and ordered by their
/// verified numbers first. With `reproduce` (parts not made by this
/// process), those K are first evaluated again
/// ([`reproduce`]).
fn join(
    evaluator: &Evaluator<'_>,
    classifier: &Classifier,
    settings: &SearchSettings,
    configurations: u64,
    parts: Vec<(String, ShardRanking)>,
    reproduce_best: bool,
) -> Result<Ranking> {
    let sort_by = settings.sort_by;
    let mut top = TopK::new(kept(settings));
    let (mut evaluated, mut pruned) = (0u64, 0u64);
    for (name, part) in parts {
        let sum = |total: u64, count: u64, field| {
            total
                .checked_add(count)
                .ok_or_else(|| Error::InvalidPartField {
                    part: name.clone(),
                    field,
                    value: count.to_string(),
                    problem: format!("the parts' {field} counts sum beyond 2^64"),
                })
        };
        evaluated = sum(evaluated, part.evaluated, "evaluated")?;
        pruned = sum(pruned, part.pruned, "pruned")?;
        let name: std::sync::Arc<str> = name.into();
        for (position, evaluation) in part.results.into_iter().enumerate() {
            let (key, index) = (sort_by.value(&evaluation), evaluation.index);
            let part = name.clone();
            top.push_with(key, index, || Claimed {
                part,
                position,
                evaluation,
            });
        }
    }
    let mut kept = top.into_sorted_vec();
    let verified = match settings.verify {
        Verify::None => 0,
        Verify::Best(k) => k.min(kept.len()),
        Verify::All => kept.len(),
    };
    // The best K by the parts' numbers, verified and ordered by their
    // verified numbers, come first; the rest keep the screen's order, so
    // that a ranking's first `top` are those of the full ranking.
    let mut best: Vec<Evaluation> = kept
        .par_drain(..verified)
        .map(|claimed| {
            let evaluation = if reproduce_best {
                reproduce(evaluator, classifier, settings, claimed)?
            } else {
                claimed.evaluation
            };
            match settings.verify {
                Verify::Best(_) => evaluator.verify(evaluation),
                Verify::None | Verify::All => Ok(evaluation),
            }
        })
        .collect::<Result<_>>()?;
    best.sort_by(|a, b| {
        compare_keys(sort_by.value(a), sort_by.value(b)).then(a.index.cmp(&b.index))
    });
    best.extend(kept.into_iter().map(|claimed| claimed.evaluation));
    best.truncate(settings.top);
    let verified_count = best.iter().filter(|e| e.verified.is_some()).count() as u64;
    let results = best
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

/// The evaluation of a part's result made again, as the part's search
/// made it: its class's first configuration screened (and under
/// [`Verify::All`] verified), reported for the result's configuration.
///
/// # Errors
/// [`Error::InvalidResult`] naming the first field where the part's
/// numbers differ from these ([`Metrics::first_difference`]); those of the
/// evaluation.
fn reproduce(
    evaluator: &Evaluator<'_>,
    classifier: &Classifier,
    settings: &SearchSettings,
    claimed: Claimed,
) -> Result<Evaluation> {
    let catalog = evaluator.catalog();
    let claim = claimed.evaluation;
    let indices = claim.configuration.indices();
    let representative =
        Configuration::new(catalog, classifier.representative(indices)).map_err(|error| {
            Error::Configuration {
                label: claim.label.clone(),
                error: Box::new(error),
            }
        })?;
    let mut screened = evaluator.evaluate(&representative)?;
    if settings.verify == Verify::All {
        screened = evaluator.verify(screened)?;
    }
    let made = if representative.indices() == indices {
        screened
    } else {
        relabel(
            catalog,
            &screened,
            indices.to_vec(),
            settings.evaluation.label_style,
        )
    };
    let difference = |field: String, value: String, made: String| Error::InvalidResult {
        part: claimed.part.to_string(),
        position: claimed.position,
        index: claim.index,
        field,
        value,
        problem: format!(
            "the merge's own evaluation gives {made} (the part was not made from this pool, path and settings, or was edited)"
        ),
    };
    if claim.method != made.method {
        let (value, made) = (
            claim.method.name().to_owned(),
            made.method.name().to_owned(),
        );
        return Err(difference("method".to_owned(), value, made));
    }
    if claim.operations_per_step != made.operations_per_step {
        let value = format!("{:?}", claim.operations_per_step);
        let made = format!("{:?}", made.operations_per_step);
        return Err(difference("operations_per_step".to_owned(), value, made));
    }
    if let Some((field, value, made)) = claim.screen.first_difference(&made.screen) {
        return Err(difference(field.to_owned(), value, made));
    }
    match (&claim.verified, &made.verified) {
        (Some(part), Some(own)) => {
            if let Some((field, value, made)) = part.first_difference(own) {
                return Err(difference(format!("verified {field}"), value, made));
            }
        }
        (None, None) => {}
        (part, own) => {
            let value = presence(part.as_ref());
            let made = presence(own.as_ref());
            return Err(difference("verified".to_owned(), value, made));
        }
    }
    Ok(made)
}

/// `present` or `absent`.
fn presence<T>(value: Option<T>) -> String {
    if value.is_some() { "present" } else { "absent" }.to_owned()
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

/// Checks a part's range and counts against its shard of a pool of
/// `configurations` whose parts keep `kept` results each.
fn check_counts(name: &str, part: &ShardRanking, configurations: u64, kept: usize) -> Result<()> {
    let invalid = |field, value: String, problem: String| {
        Err(Error::InvalidPartField {
            part: name.to_owned(),
            field,
            value,
            problem,
        })
    };
    let shard = part.shard;
    let range = shard.range(configurations);
    if part.range != range {
        let value = format!("{}..{}", part.range.start, part.range.end);
        let problem = format!(
            "shard {}/{} of {configurations} configurations is {}..{}",
            shard.index, shard.count, range.start, range.end
        );
        return invalid("range", value, problem);
    }
    let length = range.end - range.start;
    if part
        .evaluated
        .checked_add(part.pruned)
        .is_none_or(|classes| classes > length)
    {
        let problem = format!(
            "with {} pruned, more than the {length} configurations of its range",
            part.pruned
        );
        return invalid("evaluated", part.evaluated.to_string(), problem);
    }
    let results = part.results.len();
    let problem = if results as u64 > configurations {
        format!("more than the pool's {configurations} configurations")
    } else if results as u64 > part.covered {
        format!("more than the {} configurations it covers", part.covered)
    } else if results > kept {
        format!("more than the {kept} a part of this ranking keeps")
    } else {
        return Ok(());
    };
    invalid("results", results.to_string(), problem)
}

/// Checks that every result of `parts` is a configuration of the pool at
/// its own enumeration index, whose class's first member lies in its
/// part's range, given once, with the labels and counts its modules give
/// and numbers that can be an evaluation's under `settings`
/// ([`Metrics::first_invalid`]), verified exactly when the parts verify
/// ([`Verify::All`]).
fn check_results(
    evaluator: &Evaluator<'_>,
    classifier: &Classifier,
    settings: &SearchSettings,
    parts: &[(String, ShardRanking)],
    samples: usize,
) -> Result<()> {
    let catalog = evaluator.catalog();
    let evaluation_settings = &settings.evaluation;
    let style = evaluation_settings.label_style;
    let mut seen = std::collections::HashMap::new();
    for (name, part) in parts {
        for (position, result) in part.results.iter().enumerate() {
            let invalid = |field: &str, value: String, problem: String| {
                Err(Error::InvalidResult {
                    part: name.clone(),
                    position,
                    index: result.index,
                    field: field.to_owned(),
                    value,
                    problem,
                })
            };
            let indices = result.configuration.indices();
            let Ok(configuration) = Configuration::new(catalog, indices.to_vec()) else {
                let problem = format!(
                    "not a configuration of this pool of {} modules",
                    catalog.len()
                );
                return invalid("configuration", format!("{indices:?}"), problem);
            };
            let index = enumeration_index(catalog.len(), indices);
            if index != result.index {
                let problem = format!("configuration {indices:?} is at index {index}");
                return invalid("index", result.index.to_string(), problem);
            }
            let representative = Configuration::new(catalog, classifier.representative(indices))
                .expect("the first member of a configuration's class is a configuration");
            let first = enumeration_index(catalog.len(), representative.indices());
            if !part.range.contains(&first) {
                let problem = format!(
                    "its class's first configuration, at index {first}, is outside the part's range {}..{}",
                    part.range.start, part.range.end
                );
                return invalid("index", index.to_string(), problem);
            }
            if let Some(first) = seen.insert(index, (name, position)) {
                let problem = format!("given twice (also by {} as result {})", first.0, first.1);
                return invalid("index", index.to_string(), problem);
            }
            let label = configuration.label(catalog, style);
            if result.label != label {
                return invalid(
                    "label",
                    result.label.clone(),
                    format!("its modules give {label}"),
                );
            }
            let evaluated_as = representative.label(catalog, style);
            if result.evaluated_as != evaluated_as {
                let problem = format!("its class's first configuration is {evaluated_as}");
                return invalid("evaluated_as", result.evaluated_as.clone(), problem);
            }
            let dof: usize = indices.iter().map(|&m| catalog.modules()[m].dof()).sum();
            for (field, value, expected) in [
                ("modules", result.modules, indices.len()),
                ("dof", result.dof, dof),
            ] {
                if value != expected {
                    let problem = format!("the configuration has {expected}");
                    return invalid(field, value.to_string(), problem);
                }
            }
            if result.operations_per_step.is_some() != (result.method == Method::SimpleIk) {
                let problem = format!("the method is {}", result.method.name());
                let value = format!("{:?}", result.operations_per_step);
                return invalid("operations_per_step", value, problem);
            }
            let check = |metrics: &Metrics| {
                metrics.first_invalid(
                    &evaluation_settings.weights,
                    evaluation_settings.reach_tol_m,
                    samples,
                )
            };
            if let Some((field, value, problem)) = check(&result.screen) {
                return invalid(field, value, problem);
            }
            match (&result.verified, settings.verify) {
                (Some(verified), Verify::All) => {
                    if let Some((field, value, problem)) = check(verified) {
                        return invalid(&format!("verified {field}"), value, problem);
                    }
                }
                (None, Verify::None | Verify::Best(_)) => {}
                (Some(_), _) => {
                    let problem =
                        "a part verifies only under verify all (the merge verifies the best K)"
                            .to_owned();
                    return invalid("verified", "present".to_owned(), problem);
                }
                (None, Verify::All) => {
                    let problem = "a part ranked under verify all verifies every result".to_owned();
                    return invalid("verified", "absent".to_owned(), problem);
                }
            }
        }
    }
    Ok(())
}

/// Checks that `parts` are each shard of one count exactly once, for a pool
/// of `configurations`, and that together they cover every configuration.
fn check_parts(parts: &[(String, ShardRanking)], configurations: u64) -> Result<()> {
    let parts: Vec<&ShardRanking> = parts.iter().map(|(_, part)| part).collect();
    let count = parts.first().map_or(1, |p| p.shard.count);
    let mut seen = vec![
        false;
        usize::try_from(count)
            .unwrap_or(usize::MAX)
            .min(parts.len() + 1)
    ];
    let mut problem = None;
    for part in &parts {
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
