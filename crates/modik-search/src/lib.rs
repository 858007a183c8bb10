#![doc = include_str!("../README.md")]

mod cost;
mod equivalence;
mod error;
mod evaluate;
mod pipeline;
mod search;
mod sort;
mod stream;
mod topk;

pub use cost::{CostTerms, CostWeights};
pub use error::{Error, Result};
pub use evaluate::{
    Evaluation, EvaluationSettings, Evaluator, FollowMethod, Followed, Method, Metrics, evaluate,
};
pub use pipeline::{ArmMapping, ArmRun, arm_task, map_onto_arm};
pub use search::{
    Ranked, Ranking, SearchProgress, SearchSettings, Shard, ShardRanking, Verify, merge, search,
    search_shard, search_with_progress,
};
pub use sort::{SortKey, UnknownSortKey};
pub use topk::{TopK, compare_keys};
