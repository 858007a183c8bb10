//! The crate's single error type.

use std::fmt;
use std::path::PathBuf;

/// A Cartesian axis, used to name the offending coordinate in an error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Axis {
    /// The x axis (component 0).
    X,
    /// The y axis (component 1).
    Y,
    /// The z axis (component 2).
    Z,
}

impl Axis {
    /// The three axes in component order.
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
        })
    }
}

/// Everything that can go wrong when building a path or its inverse kinematic map.
///
/// Indices are 0-based sample indices; CSV line numbers are 1-based lines of
/// the input (as an editor shows them) and columns are 1-based.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A path needs at least two points (one segment).
    #[error("a path needs at least 2 points, got {count}")]
    TooFewPoints {
        /// Number of points that were given or sampled.
        count: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("point {index} has a non-finite {axis} coordinate: {value} m")]
    NonFiniteCoordinate {
        /// Index of the offending point.
        index: usize,
        /// The offending axis.
        axis: Axis,
        /// The offending value.
        value: f64,
    },
    /// A coordinate beyond ±[`MAX_COORDINATE_M`](crate::MAX_COORDINATE_M).
    #[error(
        "point {index} has {axis} coordinate {value:e} m, beyond the ±1e6 m accepted (is the file in the wrong unit?)"
    )]
    CoordinateTooLarge {
        /// Index of the offending point.
        index: usize,
        /// The offending axis.
        axis: Axis,
        /// The offending value, m.
        value: f64,
    },
    /// A segment shorter than [`MIN_SEGMENT_M`](crate::MIN_SEGMENT_M) or
    /// than [`SEGMENT_RELATIVE_TOL`](crate::SEGMENT_RELATIVE_TOL) of the
    /// path's size: its direction is not known to a useful precision.
    #[error(
        "points {index} and {next} are {length_m:e} m apart, less than the {minimum_m:e} m a segment of this path needs          (de-duplicate with `Samples::dedup_consecutive`, or resample)",
        next = index + 1
    )]
    ShortSegment {
        /// Index of the segment's first point.
        index: usize,
        /// The segment's length, m.
        length_m: f64,
        /// The shortest segment accepted on this path, m.
        minimum_m: f64,
    },
    /// Two consecutive points are equal: a zero-length segment.
    #[error(
        "points {index} and {next} are equal at ({x}, {y}, {z}) m (zero-length segment; \
         de-duplicate with `Samples::dedup_consecutive`)",
        next = index + 1
    )]
    DuplicatePoint {
        /// Index of the first of the two equal points.
        index: usize,
        /// x coordinate of the repeated point, m.
        x: f64,
        /// y coordinate of the repeated point, m.
        y: f64,
        /// z coordinate of the repeated point, m.
        z: f64,
    },
    /// The number of sample times differs from the number of points.
    #[error("{times} sample times given for {points} points")]
    TimeCountMismatch {
        /// Number of points.
        points: usize,
        /// Number of times.
        times: usize,
    },
    /// A sample time is NaN or infinite.
    #[error("sample time {index} is not finite: {value}")]
    NonFiniteTime {
        /// Index of the offending time.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// Sample times must increase strictly.
    #[error("sample time {index} = {value} does not exceed the previous time {previous}")]
    NonIncreasingTime {
        /// Index of the offending time.
        index: usize,
        /// The time before it.
        previous: f64,
        /// The offending value.
        value: f64,
    },
    /// The sampling step is zero, negative or not finite.
    #[error("sampling step dt = {dt} must be positive and finite")]
    InvalidStep {
        /// The offending step.
        dt: f64,
    },
    /// The parameter interval is empty, reversed or not finite.
    #[error("parameter interval [{t0}, {t1}] must be finite with t1 > t0")]
    InvalidInterval {
        /// Start of the interval.
        t0: f64,
        /// End of the interval.
        t1: f64,
    },
    /// The requested sampling would produce more points than [`MAX_SAMPLES`](crate::MAX_SAMPLES).
    #[error("sampling would produce {count} points, more than the limit of {limit}")]
    TooManySamples {
        /// Number of points requested (saturated at `u64::MAX`).
        count: u64,
        /// The limit, [`MAX_SAMPLES`](crate::MAX_SAMPLES).
        limit: usize,
    },
    /// A path whose data would not fit in
    /// [`MEMORY_BUDGET_BYTES`](crate::MEMORY_BUDGET_BYTES).
    #[error(
        "{count} points, more than the {max} that fit in {gib} GiB on {workers} threads (about {bytes_per_point} bytes a point)", gib = crate::MEMORY_BUDGET_BYTES >> 30
    )]
    TooLargeForMemory {
        /// The points asked for.
        count: usize,
        /// The most that fit, [`max_points`](crate::max_points).
        max: usize,
        /// The runs kept in memory at once (threads).
        workers: usize,
        /// [`bytes_per_point`](crate::bytes_per_point).
        bytes_per_point: u64,
    },
    /// A CSV file could not be opened.
    #[error("cannot open csv file {path}: {error}", path = path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error (in the message, not a separate source, so
        /// that a chain of causes prints it once).
        error: std::io::Error,
    },
    /// The CSV reader failed (I/O or invalid UTF-8) at a line.
    #[error("csv line {line}: {error}")]
    CsvRead {
        /// 1-based line number.
        line: u64,
        /// The underlying error (in the message only, as for `Io`).
        error: csv::Error,
    },
    /// The first CSV record has neither 3 (`x,y,z`) nor 4 (`t,x,y,z`) fields.
    #[error("csv line {line}: expected 3 fields (x,y,z) or 4 (t,x,y,z), found {found}")]
    CsvLayout {
        /// 1-based line number.
        line: u64,
        /// Number of fields found.
        found: usize,
    },
    /// A CSV record has not as many fields as the first record.
    #[error("csv line {line}: expected {expected} fields like the first record, found {found}")]
    CsvFieldCount {
        /// 1-based line number.
        line: u64,
        /// Number of fields of the first record (3 or 4).
        expected: usize,
        /// Number of fields found.
        found: usize,
    },
    /// A CSV field is not a finite number.
    #[error("csv line {line}, column {column} ({name}): {field:?} is not a finite number")]
    CsvBadField {
        /// 1-based line number.
        line: u64,
        /// 1-based column number.
        column: usize,
        /// Column name (`t`, `x`, `y` or `z`).
        name: &'static str,
        /// The field's text.
        field: String,
    },
    /// The centre-of-mass distance is negative or not finite.
    #[error("centre-of-mass distance d = {value} m must be finite and non-negative")]
    InvalidComDistance {
        /// The offending value, m.
        value: f64,
    },
    /// The planarity tolerance is negative or not finite.
    #[error("planarity tolerance {value} m must be finite and non-negative")]
    InvalidTolerance {
        /// The offending value, m.
        value: f64,
    },
    /// A given plane normal is not a finite unit vector.
    #[error("plane normal ({x}, {y}, {z}) is not a finite unit vector")]
    InvalidNormal {
        /// x component.
        x: f64,
        /// y component.
        y: f64,
        /// z component.
        z: f64,
    },
    /// Fitting a plane needs at least three points.
    #[error("fitting a plane needs at least 3 points, got {count}")]
    TooFewPlanePoints {
        /// Number of points given.
        count: usize,
    },
    /// The path lies on a line (within the tolerance), so no plane normal can be fitted.
    #[error(
        "path is collinear within {max_distance_m} m of its best-fit line; \
         the plane normal is not determined, give it explicitly"
    )]
    CollinearPath {
        /// Largest distance of a point from the best-fit line, m.
        max_distance_m: f64,
    },
    /// The path is not planar within the tolerance.
    #[error(
        "path is not planar: point {index} lies {distance_m} m from the best-fit plane \
         (tolerance {tolerance_m} m)"
    )]
    NonPlanar {
        /// Index of the point farthest from the plane.
        index: usize,
        /// Its distance from the plane, m.
        distance_m: f64,
        /// The tolerance that was exceeded, m.
        tolerance_m: f64,
    },
    /// A segment is (numerically) parallel to the plane normal, so its
    /// end-effector direction `u × l` is not defined.
    #[error(
        "segment {index} is parallel to the plane normal (|u × l| / |l| = {sine}, \
         below {limit})"
    )]
    DegenerateSegment {
        /// Index `k` of the segment `p_k → p_{k+1}`.
        index: usize,
        /// Sine of the angle between the segment and the normal.
        sine: f64,
        /// The limit, [`DEGENERATE_SEGMENT_SINE`](crate::DEGENERATE_SEGMENT_SINE).
        limit: f64,
    },
    /// A log–log fit needs at least two points with distinct abscissae.
    #[error("log-log fit needs at least 2 points with distinct x, got {count} points")]
    TooFewFitPoints {
        /// Number of points given.
        count: usize,
    },
    /// A log–log fit point is not positive and finite in both coordinates.
    #[error("log-log fit point {index} = ({x}, {y}) must be positive and finite")]
    InvalidFitPoint {
        /// Index of the offending point.
        index: usize,
        /// Its abscissa.
        x: f64,
        /// Its ordinate.
        y: f64,
    },
}

/// Result with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
