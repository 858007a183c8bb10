//! The mapping crate's error type.

use crate::trajectory::Trajectory;

/// Everything that can go wrong when loading an arm, solving a linearised
/// step or mapping a task onto an arm.
///
/// Sample indices are 0-based; joint indices are 0-based positions in the
/// chain.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A chain file could not be read.
    #[error("cannot read chain file {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// A chain file's extension is neither `.toml` nor `.json`.
    #[error("chain file {path} has no .toml or .json extension")]
    UnknownFormat {
        /// The file.
        path: String,
    },
    /// A chain description did not parse (or described an invalid chain).
    #[error("invalid {format} chain description: {message}")]
    Parse {
        /// `"toml"` or `"json"`.
        format: &'static str,
        /// The parser's message (line and column included when it knows them).
        message: String,
    },
    /// A joint vector has the wrong length for the chain.
    #[error("joint vector has {found} values but the chain has {expected} joints")]
    DofMismatch {
        /// The chain's number of joints.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A joint value given as input is NaN or infinite.
    #[error("joint {joint} value {value} is not finite")]
    NonFiniteJoint {
        /// Index of the joint.
        joint: usize,
        /// The value given.
        value: f64,
    },
    /// A start joint value beyond what its joint admits: a prismatic joint
    /// beyond ±[`MAX_TRANSLATION_M`](modik_geometry::MAX_TRANSLATION_M), a
    /// revolute one beyond
    /// ±[`MAX_ROTATION_ANGLE_RAD`](modik_geometry::MAX_ROTATION_ANGLE_RAD).
    #[error("joint {joint} value {value:e} {unit} is beyond the ±{max:e} {unit} accepted")]
    JointTooLarge {
        /// Index of the joint.
        joint: usize,
        /// The value given.
        value: f64,
        /// The largest magnitude accepted.
        max: f64,
        /// `"m"` or `"rad"`.
        unit: &'static str,
    },
    /// A target position with a coordinate beyond
    /// ±[`MAX_TRANSLATION_M`](modik_geometry::MAX_TRANSLATION_M).
    #[error("target {sample}: coordinate {value:e} m is beyond the ±1e6 m accepted")]
    TargetTooLarge {
        /// Index of the target.
        sample: usize,
        /// The coordinate given, m.
        value: f64,
    },
    /// A linear step would move a joint to a non-finite value: a singular
    /// value counted in the rank (it is not small relative to the largest)
    /// but so small that its inverse overflows.
    #[error(
        "the step moves joint {joint} to {value}: the Jacobian is singular to within overflow (a lever arm of almost 0 m?)"
    )]
    NonFiniteStep {
        /// Index of the joint.
        joint: usize,
        /// The value the step gives it.
        value: f64,
    },
    /// A matrix or vector handed to the linearised step holds a NaN or an
    /// infinity.
    #[error("{what} entry {index} is not finite ({value})")]
    NonFiniteInput {
        /// Which input (`"jacobian"`, `"rhs"`, `"secondary"`).
        what: &'static str,
        /// Index of the entry (column-major for a matrix).
        index: usize,
        /// The value given.
        value: f64,
    },
    /// A task has no targets.
    #[error("a task needs at least 1 target, got 0")]
    EmptyTask,
    /// A target position or angle sum is NaN or infinite.
    #[error("target {sample}: {what} is not finite ({value})")]
    NonFiniteTarget {
        /// Index of the target.
        sample: usize,
        /// `"position"` or `"angle sum"`.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// An angle-sum constraint names a joint the chain does not have.
    #[error("target {sample}: angle sum names joint {joint} but the chain has {dof} joints")]
    AngleSumJointOutOfRange {
        /// Index of the target.
        sample: usize,
        /// The joint index given.
        joint: usize,
        /// The chain's number of joints.
        dof: usize,
    },
    /// Consecutive targets constrain different joint sums, so their
    /// increments are undefined.
    #[error("target {sample}: angle-sum joints differ from those of target 0")]
    AngleSumStructureChanged {
        /// Index of the first target whose joint sets differ.
        sample: usize,
    },
    /// A sequence of increments has the wrong length for the task.
    #[error("{what}: expected {expected} increments, got {found}")]
    IncrementCountMismatch {
        /// Which sequence.
        what: &'static str,
        /// `targets − 1`.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A free start was asked of a task with angle-sum rows: the seeds
    /// solve the first target's position only.
    #[error(
        "a free start solves the first target's position only, and this task has angle-sum rows: give the start joint values"
    )]
    FreeStartWithAngleSums,
    /// A setting is out of its valid range.
    #[error("invalid setting {what} = {value}")]
    InvalidSetting {
        /// The setting (field name with unit).
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// The fast normal-equations solver was asked for something only the SVD
    /// step provides.
    #[error("the normal-equations solver does not support {feature}; use StepSolver::Svd")]
    SolverUnsupported {
        /// What was asked for.
        feature: &'static str,
    },
    /// faer's SVD did not converge.
    #[error("the svd of a {rows}x{cols} matrix did not converge")]
    SvdFailed {
        /// Rows of the matrix.
        rows: usize,
        /// Columns of the matrix.
        cols: usize,
    },
    /// The constraint Jacobian has fewer independent rows than constraints,
    /// the increment leaves its range and the step is undamped, so some
    /// target direction cannot be followed.
    #[error(
        "constraint jacobian has rank {rank} < {rows} rows (singular values {singular_values:?}) and the increment leaves its range by {residual:e}; an undamped step cannot follow it"
    )]
    RankDeficient {
        /// Numerical rank under the configured cut-off.
        rank: usize,
        /// Number of constraint rows.
        rows: usize,
        /// All singular values, nonincreasing.
        singular_values: Vec<f64>,
        /// `|J δ − Δ|` of the minimum-norm step, in the rows' units.
        residual: f64,
    },
    /// The target lies outside a sphere that contains every position the
    /// tool can reach.
    #[error(
        "target is {distance_m:.6} m from the first joint but the arm reaches at most {reach_m:.6} m"
    )]
    Unreachable {
        /// Distance of the target from the reach sphere's centre, m.
        distance_m: f64,
        /// Radius of the reach sphere, m.
        reach_m: f64,
    },
    /// Newton's method did not reach the tolerance.
    #[error(
        "newton did not converge in {iterations} iterations: best residual {best_residual_m:e} m (tolerance {tolerance_m:e} m)"
    )]
    NotConverged {
        /// Linear steps taken.
        iterations: usize,
        /// The position tolerance asked for, m.
        tolerance_m: f64,
        /// Position residual of the best iterate, m.
        best_residual_m: f64,
        /// Largest angle-sum residual of the best iterate, rad (0 without
        /// angle-sum rows).
        best_angle_residual_rad: f64,
        /// The best iterate (smallest position residual).
        best_q: Vec<f64>,
    },
    /// A joint left its limits and the policy is
    /// [`LimitPolicy::Reject`](crate::LimitPolicy::Reject).
    #[error("joint {joint} ('{name}') = {value} is outside its limits [{lower}, {upper}]")]
    JointLimit {
        /// Index of the joint.
        joint: usize,
        /// Joint name.
        name: String,
        /// The joint value reached (rad or m).
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// A sample failed while [`LimitPolicy::Enforce`](crate::LimitPolicy::Enforce)
    /// held joints at their limits: the target is likely out of reach
    /// within the limits.
    #[error("with {} held at its limits (the target may be out of reach within them): {error}", held.join(", "))]
    HeldAtLimits {
        /// Names of the joints held.
        held: Vec<String>,
        /// Why the sample failed.
        error: Box<Error>,
    },
    /// Tracking stopped at a sample; the samples before it are kept.
    #[error("sample {sample}: {error}")]
    SampleFailed {
        /// Index of the first failing sample.
        sample: usize,
        /// Why it failed (in the message, not a separate source, so that a
        /// chain of causes prints it once).
        error: Box<Error>,
        /// The trajectory of the samples before `sample`, from
        /// [`track`](crate::track); `None` from
        /// [`track_each`](crate::track_each), whose caller was handed each
        /// of them.
        completed: Option<Box<Trajectory>>,
    },
}

/// Short for `Result<T, modik_mapping::Error>`.
pub type Result<T, E = Error> = std::result::Result<T, E>;
