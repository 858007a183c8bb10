#![doc = include_str!("../README.md")]

mod bound;
mod cost;
mod document;
mod equivalence;
mod error;
mod evaluate;
mod pipeline;
mod search;
mod sort;
mod stream;
#[cfg(test)]
#[path = "../tests/common/mod.rs"]
mod test_common;
mod threads;
mod topk;

pub use cost::{CostSum, CostTerms, CostWeights};
pub use document::{
    MergedRanking, PART_SCHEMA, PartDocument, RANKING_SCHEMA, RankingDocument, RankingInputs,
    merge_parts,
};
pub use error::{Error, Result};
pub use evaluate::{
    Evaluation, EvaluationSettings, Evaluator, FOLLOW_TOL_M, FollowMethod, Followed, Method,
    Metrics, evaluate,
};
pub use pipeline::{ArmMapping, ArmRun, arm_task, map_configuration, map_onto_arm};
pub use search::{
    DEFAULT_TOP, KEEP_ALL_UP_TO, MAX_CONFIGURATIONS, Ranked, Ranking, SearchProgress,
    SearchSettings, Shard, ShardRanking, Verify, default_top, merge, search, search_shard,
    search_with_progress,
};
pub use sort::{Key, SortKey, compare_keys};
pub use threads::{MAX_THREADS, check_threads, thread_count, with_threads};
pub use topk::TopK;
