//! Ranking every configuration of a pool.

use modik_modular::{
    Catalog, Configuration, JointStart, LabelStyle, configuration_count, enumeration_index,
};
use modik_path::Path;
use serde::{Deserialize, Serialize};

use crate::cost::CostWeights;
use crate::equivalence::Classifier;
use crate::error::{Error, Result};
use crate::evaluate::{Evaluation, EvaluationSettings, Evaluator};
use crate::sort::SortKey;
use crate::stream::evaluate_streamed;
use crate::topk::{TopK, compare_keys};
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

    /// Every configuration of `catalog`, by weighted cost, with
    /// [`EvaluationSettings::for_catalog`].
    pub fn for_catalog(catalog: &Catalog) -> Self {
        Self::with_evaluation(EvaluationSettings::for_catalog(catalog))
    }

    fn with_evaluation(evaluation: EvaluationSettings) -> Self {
        Self {
            evaluation,
            sort_by: SortKey::Cost,
            top: usize::MAX,
            deduplicate: true,
            verify: Verify::DEFAULT,
        }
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
    /// identical configurations were evaluated once).
    pub evaluated: u64,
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
    /// Configurations covered so far.
    pub done: u64,
    /// Configurations of the pool.
    pub total: u64,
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
/// depend on the number of threads.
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
    let evaluator = Evaluator::new(catalog, path, &settings.evaluation)?;
    let total = configuration_count(catalog.len()).ok_or(Error::PoolTooLarge {
        modules: catalog.len(),
    })?;
    let per_position_start = matches!(settings.evaluation.start, JointStart::Values(_));
    let classifier = Classifier::new(catalog, settings.deduplicate && !per_position_start);
    let style = settings.evaluation.label_style;
    let sort_by = settings.sort_by;

    let keep = match settings.verify {
        Verify::Best(k) => settings.top.max(k),
        Verify::None | Verify::All => settings.top,
    };
    let verify_all = settings.verify == Verify::All;
    let mut top = TopK::new(keep);
    let mut evaluated = 0u64;
    // Read by the progress callback between chunks, written by the sink.
    let covered = std::cell::Cell::new(0u64);
    let mut failure: Option<Error> = None;
    let representatives = catalog
        .configurations()
        .filter(|c| classifier.is_representative(c));
    evaluate_streamed(
        representatives,
        |configuration| {
            let screened = evaluator.evaluate(configuration)?;
            if verify_all {
                evaluator.verify(screened)
            } else {
                Ok(screened)
            }
        },
        |configuration, result| {
            if failure.is_some() {
                return;
            }
            let evaluation = match result {
                Ok(evaluation) => evaluation,
                Err(error) => {
                    failure = Some(error);
                    return;
                }
            };
            evaluated += 1;
            for indices in classifier.members(&configuration) {
                covered.set(covered.get() + 1);
                let member = if indices == configuration.indices() {
                    evaluation.clone()
                } else {
                    relabel(catalog, &evaluation, indices, style)
                };
                top.push(sort_by.value(&member), member.index, member);
            }
        },
        &mut |_| {
            progress(SearchProgress {
                done: covered.get(),
                total,
            })
        },
    );
    if let Some(error) = failure {
        return Err(error);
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
        kept.truncate(settings.top);
    }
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
        configurations: total,
        evaluated,
        verified: verified_count,
        sort_by,
        weights: settings.evaluation.weights,
        results,
    })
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
