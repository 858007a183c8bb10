#![doc = include_str!("../README.md")]

mod arm;
mod closest;
mod curves;
mod error;
mod free_start;
mod objective;
mod settings;
mod solve;
mod start;
mod step;
mod svd;
mod task;
mod track;
mod trajectory;

pub use arm::{
    FileFormat, PAPER_ARM_LINK_LENGTHS_M, PAPER_ARM_Q_START, PAPER_ARM_Y_JOINTS,
    PAPER_ARM_Z_JOINTS, chain_from_json, chain_from_toml, load_chain, paper_arm,
    paper_arm_description, paper_arm_task_curve,
};
pub use closest::{
    ClosestSample, ClosestSettings, ClosestTrack, SampleStatus, track_closest, track_closest_while,
};
pub use curves::NamedCurve;
pub use error::{Error, Result};
pub use free_start::{
    FreeRun, SAME_START, START_RUNS, StartSolutions, follows, same_start, track_free,
};
pub use objective::SecondaryObjective;
pub use settings::{LimitPolicy, MappingSettings, NewtonSettings, StepSolver, TrackingMode};
pub use solve::{Solution, StepReport, solve};
pub use start::{SEQUENCE_SEEDS, start_seeds};
pub use step::{
    Damping, LinearStep, NullSpace, RankCutoff, StepSettings, null_space, solve_linearised,
};
pub use task::{AngleSum, Target, Task};
pub use track::{TrackedSample, track, track_each};
pub use trajectory::{StepDiagnostics, TrackSummary, Trajectory};

pub use modik_geometry::{Chain, nalgebra};
