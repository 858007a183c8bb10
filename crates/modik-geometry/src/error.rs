//! The geometry crate's error type.

/// What can go wrong in geometry: degenerate subproblem inputs and invalid
/// chain descriptions.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A vector projected onto the plane normal to a rotation axis vanished,
    /// so the rotation angle is undetermined (Paden–Kahan subproblem 1).
    #[error(
        "vector {vector:?} has projected length {projected_norm:e} onto the plane normal to axis {axis:?}: the rotation angle is undetermined"
    )]
    ZeroProjection {
        /// The rotation axis.
        axis: [f64; 3],
        /// The vector whose projection vanished.
        vector: [f64; 3],
        /// Length of the projection.
        projected_norm: f64,
    },
    /// A subproblem's point has a NaN or infinite coordinate.
    #[error("subproblem point {what} = {value:?} is not finite")]
    NonFinitePoint {
        /// Which point (`"u"`, `"v"`, `"p"` or `"q"`).
        what: &'static str,
        /// The point given.
        value: [f64; 3],
    },
    /// A subproblem's point has a coordinate beyond
    /// [`MAX_SUBPROBLEM_COORDINATE`](crate::MAX_SUBPROBLEM_COORDINATE).
    #[error(
        "subproblem point {what} = {value:?} has a coordinate beyond the ±1e100 accepted (its squares would overflow)"
    )]
    PointTooLarge {
        /// Which point (`"u"`, `"v"`, `"p"` or `"q"`).
        what: &'static str,
        /// The point given.
        value: [f64; 3],
    },
    /// The two axes of subproblem 2 are parallel (|a₁ × a₂| vanishes).
    #[error(
        "axes {first:?} and {second:?} are parallel (|a1 x a2| = {cross_norm:e}): subproblem 2 needs two distinct axes"
    )]
    ParallelAxes {
        /// First axis.
        first: [f64; 3],
        /// Second axis.
        second: [f64; 3],
        /// Norm of their cross product.
        cross_norm: f64,
    },
    /// An input vector has a non-finite or zero-length component where a
    /// direction is required.
    #[error("{what} {value:?} is not a finite non-zero vector")]
    InvalidAxis {
        /// Which input was bad.
        what: &'static str,
        /// The value given.
        value: [f64; 3],
    },
    /// A joint axis of zero length in a chain description.
    #[error("{at}: axis {value:?} has zero length, so it has no direction")]
    ZeroAxis {
        /// The joint's element.
        at: ChainPart,
        /// The axis given.
        value: [f64; 3],
    },
    /// A fixed element's rotation vector turns by more than
    /// [`MAX_ROTATION_ANGLE_RAD`](crate::MAX_ROTATION_ANGLE_RAD).
    #[error(
        "chain element {index}: rotation_vector_rad {value:?} turns by {angle_rad:e} rad, more than the 1e3 rad accepted (give the angle modulo 2π)"
    )]
    RotationTooLarge {
        /// Index of the element in the chain description.
        index: usize,
        /// The rotation vector given.
        value: [f64; 3],
        /// Its angle, rad.
        angle_rad: f64,
    },
    /// A fixed element's translation has a component beyond
    /// [`MAX_TRANSLATION_M`](crate::MAX_TRANSLATION_M).
    #[error(
        "chain element {index}: translation_m {value:?} has a component beyond the ±1e6 m accepted (is the file in the wrong unit?)"
    )]
    TranslationTooLarge {
        /// Index of the element in the chain description.
        index: usize,
        /// The translation given, m.
        value: [f64; 3],
    },
    /// A joint, the tool transform or a chain element carries a
    /// non-finite number.
    #[error("{at}: {what} is not finite ({value})")]
    NonFinite {
        /// Where the number is.
        at: ChainPart,
        /// The offending field.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// Joint limits with `lower > upper`, non-finite, or so wide that
    /// `upper − lower` overflows.
    #[error(
        "{at} ('{name}'): limits [{lower}, {upper}] are inverted, not finite or too wide (their width must be a finite number)"
    )]
    InvalidLimits {
        /// The joint: by its index in the chain, or by its element in a
        /// chain description.
        at: ChainPart,
        /// Joint name.
        name: String,
        /// Lower limit (rad or m).
        lower: f64,
        /// Upper limit (rad or m).
        upper: f64,
    },
}

/// Where in a chain a bad value sits, numbered as the user wrote it: by
/// joint for [`Chain::new`](crate::Chain::new), by element for a
/// [`ChainDescription`](crate::ChainDescription) (a file).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChainPart {
    /// Joint `index` of a chain, from 0 at the base.
    Joint(usize),
    /// The fixed transform after the last joint.
    Tool,
    /// Element `index` of a chain description, from 0 at the base.
    Element(usize),
}

impl std::fmt::Display for ChainPart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Joint(index) => write!(f, "joint {index}"),
            Self::Tool => f.write_str("the tool transform"),
            Self::Element(index) => write!(f, "chain element {index}"),
        }
    }
}

/// Short for `Result<T, modik_geometry::Error>`.
pub type Result<T, E = Error> = std::result::Result<T, E>;
