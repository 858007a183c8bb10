//! The crate's single error type.

/// Everything that can go wrong reading or writing URDF.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The text is not URDF (urdf-rs's message).
    #[error("not a URDF robot: {0}")]
    Parse(String),
    /// urdf-rs could not write the robot.
    #[error("cannot write the URDF: {0}")]
    Write(String),
    /// The configuration could not be compiled.
    #[error(transparent)]
    Modular(#[from] modik_modular::Error),
    /// A link named as base or tip that the robot does not have.
    #[error("the robot has no link '{link}' (its links: {links})")]
    UnknownLink {
        /// The name given.
        link: String,
        /// The robot's links, comma-separated.
        links: String,
    },
    /// A link that is the child of two joints (not a tree).
    #[error(
        "link '{link}' is the child of two joints, '{first}' and '{second}' (a URDF robot is a tree)"
    )]
    TwoParents {
        /// The link.
        link: String,
        /// One parent joint.
        first: String,
        /// The other.
        second: String,
    },
    /// A joint whose parent or child link is not a link of the robot.
    #[error("joint '{joint}' names link '{link}', which the robot does not have")]
    MissingLink {
        /// The joint.
        joint: String,
        /// The link it names.
        link: String,
    },
    /// No base given and the robot has no single root link.
    #[error("the robot has {count} root links ({links}): choose the base with --base")]
    NoSingleRoot {
        /// How many links are no joint's child.
        count: usize,
        /// Their names.
        links: String,
    },
    /// No tip given and the tree branches below the base.
    #[error("link '{link}' branches into {children}: choose the tip with --tip")]
    Branches {
        /// The link with more than one child joint.
        link: String,
        /// Its child links, comma-separated.
        children: String,
    },
    /// The tip is not below the base.
    #[error("link '{tip}' is not below link '{base}'")]
    NotBelow {
        /// The base.
        base: String,
        /// The tip.
        tip: String,
    },
    /// A joint type modik's chains do not have, on the chain.
    #[error(
        "joint '{joint}' is {kind}: modik reads revolute, continuous, prismatic and fixed joints"
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its type, e.g. `floating`.
        kind: &'static str,
    },
    /// A mimic joint on the chain.
    #[error("joint '{joint}' mimics '{of}': modik's chains have independent joints")]
    Mimic {
        /// The joint.
        joint: String,
        /// The joint it mimics.
        of: String,
    },
    /// A revolute or prismatic joint whose limits are empty (an absent
    /// `<limit>` reads as `[0, 0]`), inverted, or so wide that
    /// `upper − lower` overflows.
    #[error(
        "joint '{joint}' has limits [{lower}, {upper}]: give lower < upper, a finite width apart (an absent <limit> reads as [0, 0]; use type=\"continuous\" for an unlimited revolute joint)"
    )]
    EmptyLimits {
        /// The joint.
        joint: String,
        /// Its lower limit.
        lower: f64,
        /// Its upper limit.
        upper: f64,
    },
    /// A joint axis of zero length or not finite.
    #[error("joint '{joint}' has axis {axis:?}, which is not a direction")]
    BadAxis {
        /// The joint.
        joint: String,
        /// Its axis.
        axis: [f64; 3],
    },
    /// Elements nested deeper than [`MAX_URDF_DEPTH`](crate::MAX_URDF_DEPTH)
    /// (checked before urdf-rs, whose reader recurses once a level).
    #[error(
        "line {line}: the XML nests deeper than {max} elements (a URDF robot nests a handful): refusing to read it"
    )]
    TooDeep {
        /// The line of the first element too deep.
        line: usize,
        /// The deepest nesting read.
        max: usize,
    },
    /// A number of an `<origin>`, `<axis>` or `<limit>` that is malformed,
    /// not finite, out of bounds, or a quaternion that is no rotation.
    #[error("{owner} (line {line}): <{element} {attribute}=\"{value}\">: {problem}")]
    BadValue {
        /// The joint or link it is in, e.g. `joint 'j1'`.
        owner: String,
        /// Its line.
        line: usize,
        /// The element, e.g. `origin`.
        element: &'static str,
        /// The attribute, e.g. `xyz`.
        attribute: &'static str,
        /// The attribute's value as written.
        value: String,
        /// What is wrong with it.
        problem: String,
    },
    /// Two links, or two joints, of one name.
    #[error("the robot has two {what}s named '{name}'")]
    Duplicate {
        /// `link` or `joint`.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// Joints whose parents form a cycle.
    #[error("the joints make a cycle through links {links} (a URDF robot is a tree)")]
    Cycle {
        /// The links of the cycle, comma-separated.
        links: String,
    },
    /// Limits with one side infinite (URDF 1.2 reads an omitted `lower` or
    /// `upper` as unbounded).
    #[error(
        "joint '{joint}' has limits [{lower}, {upper}]: modik's joints are limited on both sides or not at all (give both, or neither)"
    )]
    OneSidedLimits {
        /// The joint.
        joint: String,
        /// Its lower limit.
        lower: f64,
        /// Its upper limit.
        upper: f64,
    },
    /// The geometry crate rejected the chain (a non-finite origin, say).
    #[error(transparent)]
    Geometry(#[from] modik_geometry::Error),
}

/// Short for `Result<T, modik_urdf::Error>`.
pub type Result<T, E = Error> = std::result::Result<T, E>;
