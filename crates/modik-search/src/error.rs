//! The crate's single error type.

/// Everything that can go wrong when evaluating or ranking configurations.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A cost weight that is negative or not finite.
    #[error("cost weight `{name}` is {value}, which is not a finite non-negative number")]
    InvalidWeight {
        /// The weight's field name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The reachability tolerance is negative or not finite.
    #[error("reach tolerance {value} m must be finite and non-negative")]
    InvalidReachTolerance {
        /// The value given, m.
        value: f64,
    },
    /// A pool so large that its configurations cannot be counted in 64 bits.
    #[error("a pool of {modules} modules has more than 2^64 configurations")]
    PoolTooLarge {
        /// Number of modules in the pool.
        modules: usize,
    },
    /// The path could not be mapped (for example, a non-planar path given to
    /// the planar method).
    #[error(transparent)]
    Path(#[from] modik_path::Error),
    /// The modular crate rejected a configuration or its start values.
    #[error("configuration {label}: {error}")]
    Configuration {
        /// The configuration's label.
        label: String,
        /// What went wrong.
        error: Box<modik_modular::Error>,
    },
    /// The exact tracker rejected a configuration (e.g. start values
    /// outside its ranges).
    #[error("configuration {label}: {error}")]
    Tracker {
        /// The configuration's label.
        label: String,
        /// What went wrong.
        error: Box<modik_mapping::Error>,
    },
    /// The configuration mapped onto an arm has no rotary module, so there
    /// are no turns for the arm's angle sums.
    #[error("the configuration has no rotary_zx module, whose turns the arm's angle sums take")]
    NoRotaryModule,
    /// The arm has no revolute joint about its local axis for one angle
    /// sum of Eq. (28).
    #[error("the arm has no revolute joint about its local {axis} axis for the angle sum of eq 28")]
    NoAngleSumJoints {
        /// `z` or `y`.
        axis: &'static str,
    },
    /// The mapping onto an arm failed.
    #[error(transparent)]
    Mapping(Box<modik_mapping::Error>),
    /// A configuration's numbers overflow: a cost term, the cost or an
    /// error is not finite (the inputs' magnitudes, e.g. a mass of 1e300 kg
    /// or a weight of 1e308, exceed what a double holds).
    #[error(
        "configuration {label}: its {quantity} is {value}, not a finite number (cost terms: actuation {:.3e} kg m², inertia {:.3e} kg m² rad², error {:.3e} m²; weights: actuation {:e}, inertia {:e}, error {:e}): reduce the masses, ranges or weights",
        terms.actuation, terms.inertia, terms.error, weights.actuation, weights.inertia, weights.error
    )]
    NonFiniteMetric {
        /// The configuration's label.
        label: String,
        /// Which number.
        quantity: &'static str,
        /// Its value.
        value: f64,
        /// The cost terms, unweighted.
        terms: crate::CostTerms,
        /// The weights.
        weights: crate::CostWeights,
    },
    /// A shard index that is not below the shard count.
    #[error(
        "shard {index} of {count}: the index must be below the count (shards are 0 to {count} − 1)"
    )]
    InvalidShard {
        /// The index given.
        index: u64,
        /// The count given.
        count: u64,
    },
    /// The parts given to `merge` are not each shard of one split exactly
    /// once, or hold results that are not configurations of the pool.
    #[error("cannot merge: {problem}")]
    CannotMerge {
        /// What is wrong, with the shard numbers.
        problem: String,
    },
    /// A ranking document could not be written as JSON.
    #[error("cannot write the ranking as json: {problem}")]
    Document {
        /// What serde_json said.
        problem: String,
    },
    /// Text that is not a part of a split ranking
    /// ([`PartDocument`](crate::PartDocument)).
    #[error("not a part of a split ranking: {problem}")]
    NotAPart {
        /// What the JSON reader said.
        problem: String,
    },
    /// A JSON document of another schema than
    /// [`PART_SCHEMA`](crate::PART_SCHEMA).
    #[error(
        "schema '{found}', expected 'modik-rank-part/2' (a part written by `modik rank --shard I/N --json FILE` or `modik.rank(..., shard=(i, n))`)"
    )]
    PartSchema {
        /// The schema the document has.
        found: String,
    },
    /// No parts to merge.
    #[error("no parts to merge")]
    NoParts,
    /// Two parts of different rankings (pool, path or settings differ).
    #[error(
        "{first} and {other} are parts of different rankings (catalog, path or settings differ)"
    )]
    DifferentRankings {
        /// The first part's name.
        first: String,
        /// The name of a part that differs from it.
        other: String,
    },
    /// A part whose pool or path is invalid (an edited file).
    #[error("{part}: {problem}")]
    InvalidPart {
        /// The part's name.
        part: String,
        /// What is wrong.
        problem: String,
    },
    /// A part whose shard, range or counts are not those of its place in
    /// the split (an edited or forged file).
    #[error("{part}: {field} is {value}: {problem}")]
    InvalidPartField {
        /// The part's name (its file).
        part: String,
        /// The field.
        field: &'static str,
        /// Its value in the part.
        value: String,
        /// What it should be, or why it cannot be.
        problem: String,
    },
    /// A result of a part that is not what the pool, path and settings
    /// give (an edited or forged file): a configuration outside the part's
    /// range or given twice, a label its modules do not give, a number
    /// outside its domain, or numbers the merge's own evaluation does not
    /// reproduce.
    #[error("{part}: result {position} (index {index}): {field} is {value}: {problem}")]
    InvalidResult {
        /// The part's name (its file).
        part: String,
        /// The result's position in the part, from 0.
        position: usize,
        /// The result's enumeration index, as the part gives it.
        index: u64,
        /// The field (`label`, `cost`, `verified max error`, …).
        field: String,
        /// Its value in the part.
        value: String,
        /// What is wrong with it.
        problem: String,
    },
    /// A ranking asked to keep no results.
    #[error("top 0: keep at least one configuration")]
    ZeroTop,
    /// A merge asked for more results than the parts kept.
    #[error(
        "top {asked}: the parts keep only their best {kept}, so the best {asked} cannot be known (rank the shards with top {asked})"
    )]
    TopAboveParts {
        /// The number asked for.
        asked: usize,
        /// The number each part kept.
        kept: usize,
    },
    /// A thread count of zero.
    #[error("0 threads: must be at least 1")]
    NoThreads,
    /// More threads than [`MAX_THREADS`](crate::MAX_THREADS).
    #[error("{count} threads: more than the {max} a run starts")]
    TooManyThreads {
        /// The count asked for.
        count: usize,
        /// [`MAX_THREADS`](crate::MAX_THREADS).
        max: usize,
    },
    /// The thread pool could not be started.
    #[error("cannot start the thread pool: {problem}")]
    ThreadPool {
        /// What rayon said.
        problem: String,
    },
    /// The planar method was asked for on a path that is not planar.
    #[error("configuration {label}: the planar method needs a planar path")]
    NotPlanar {
        /// The configuration's label.
        label: String,
    },
}

impl Error {
    pub(crate) fn document(error: serde_json::Error) -> Self {
        Error::Document {
            problem: error.to_string(),
        }
    }
}

/// Short for `Result<T, modik_search::Error>`.
pub type Result<T, E = Error> = std::result::Result<T, E>;
