//! The crate's single error type.

use std::fmt;
use std::path::PathBuf;

/// Where in a module database a bad value sits: the module (its ID, or its
/// index when it has none), the element (`header`, `body 'b'`,
/// `connector 'c' of body 'b'`, `joint 'j'`) and the field as spelled in
/// the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Place {
    /// The module's ID, or `modules[i]` when it has none.
    pub module: String,
    /// The element of the module.
    pub element: String,
    /// The field, as spelled in the file (`pose`, `limits.positionLower`, …).
    pub field: &'static str,
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "module '{}', {}, field `{}`",
            self.module, self.element, self.field
        )
    }
}

/// Everything that can go wrong reading a module database, building an
/// assembly or enumerating a search space.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// An error in a file, with the file named.
    #[error("{path}: {source}")]
    InFile {
        /// The file.
        path: PathBuf,
        /// What is wrong in it.
        source: Box<Error>,
    },
    /// The text is not JSON, or its top level is not `{"modules": [...]}`.
    #[error("not a Timor module database: {0}")]
    Syntax(serde_json::Error),
    /// A module whose JSON does not have the format's shape (a missing or
    /// unknown field, a wrong type).
    #[error("module '{module}': at `{path}`: {message}")]
    Shape {
        /// The module's ID, or `modules[i]` when it has none.
        module: String,
        /// The path to the value inside the module, e.g. `bodies[0].mass`.
        path: String,
        /// serde's message.
        message: String,
    },
    /// A NaN, or an infinity where only finite numbers are meaningful.
    #[error("{at}: {value} is not a finite number")]
    NonFinite {
        /// Where.
        at: Place,
        /// The value read.
        value: f64,
    },
    /// A pose whose rotation is not orthonormal with determinant 1, or
    /// whose last row is not `[0, 0, 0, 1]`, within
    /// [`POSE_TOLERANCE`](crate::POSE_TOLERANCE).
    #[error(
        "{at}: not a homogeneous transform (its rotation or last row is off by {deviation:e}, more than the {tolerance:e} accepted)"
    )]
    NotHomogeneous {
        /// Where.
        at: Place,
        /// The largest deviation found: `|R Rᵀ − I|`, `|det R − 1|` or the
        /// last row's, entrywise.
        deviation: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// A negative mass.
    #[error("{at}: mass {value} kg is negative")]
    NegativeMass {
        /// Where.
        at: Place,
        /// The mass.
        value: f64,
    },
    /// A joint's lower position limit above its upper one.
    #[error("{at}: lower limit {lower} is above upper limit {upper}")]
    InvertedLimits {
        /// Where.
        at: Place,
        /// The lower limit.
        lower: f64,
        /// The upper limit.
        upper: f64,
    },
    /// A joint type Timor does not simulate (passive joints).
    #[error("{at}: passive joints are not supported (Timor does not implement them)")]
    PassiveJoint {
        /// Where.
        at: Place,
    },
    /// Two modules with the same ID, or the same name.
    #[error("two modules have the {what} '{value}'")]
    DuplicateModule {
        /// `ID` or `name`.
        what: &'static str,
        /// The repeated value.
        value: String,
    },
    /// Two bodies, joints or connectors of one module with the same ID.
    #[error("module '{module}' has two {kind}s with ID '{id}'")]
    DuplicateElement {
        /// The module.
        module: String,
        /// `body`, `joint` or `connector`.
        kind: &'static str,
        /// The repeated ID.
        id: String,
    },
    /// A joint naming a body its module does not have.
    #[error("{at}: no body '{body}' in the module (its bodies: {bodies})")]
    UnknownBody {
        /// Where (field `parent` or `child`).
        at: Place,
        /// The body named.
        body: String,
        /// The module's bodies, comma-separated.
        bodies: String,
    },
    /// A joint whose parent and child are the same body.
    #[error("{at}: parent and child are the same body '{body}'")]
    SameBody {
        /// Where.
        at: Place,
        /// The body.
        body: String,
    },
    /// A body reached twice walking the module's joints from its first
    /// body: the joints close a loop.
    #[error(
        "module '{module}': body '{body}' is reached twice (again through joint '{joint}'): a module's joints must form a tree"
    )]
    BodyReachedTwice {
        /// The module.
        module: String,
        /// The body.
        body: String,
        /// The joint that reaches it again.
        joint: String,
    },
    /// A body no joint connects to the module's first body.
    #[error("module '{module}': body '{body}' is not joined to body '{first}' by any joint")]
    BodyUnreached {
        /// The module.
        module: String,
        /// The body.
        body: String,
        /// The module's first body.
        first: String,
    },
    /// A module ID the database does not have.
    #[error("the database has no module '{id}'")]
    UnknownModule {
        /// The ID.
        id: String,
    },
    /// A module ID of a named assembly ([`crate::Assembly::parse`]) that
    /// the database does not have.
    #[error(
        "the database has no module '{id}' (in assembly '{assembly}'){}",
        if *dashed_ids { "; some of its IDs hold a '-': separate the IDs by ','" } else { "" }
    )]
    UnknownAssemblyModule {
        /// The ID.
        id: String,
        /// The assembly as named.
        assembly: String,
        /// Whether the IDs were split at `-` while some of the database's
        /// IDs hold one.
        dashed_ids: bool,
    },
    /// An assembly without modules.
    #[error("an assembly needs at least one module")]
    EmptyAssembly,
    /// A module with more than two connectors in a serial assembly or
    /// search space, where each module joins its predecessor and its
    /// successor only.
    #[error(
        "module '{module}' has {count} connectors ({connectors}): a module on a serial path has at most two"
    )]
    TooManyConnectors {
        /// The module.
        module: String,
        /// How many connectors it has.
        count: usize,
        /// Their IDs.
        connectors: String,
    },
    /// The first module of an assembly without exactly one connector of
    /// type `base`.
    #[error(
        "module '{module}' has {count} connectors of type 'base': the first module needs exactly one"
    )]
    BaseConnector {
        /// The module.
        module: String,
        /// How many it has.
        count: usize,
    },
    /// A module that cannot be joined to its predecessor in exactly one
    /// way (type and size equal, genders mating).
    #[error(
        "module '{module}' at position {position} joins the free connector of '{previous}' in {ways} ways; it must be exactly one"
    )]
    Connection {
        /// 0-based position in the assembly.
        position: usize,
        /// The module.
        module: String,
        /// Its predecessor.
        previous: String,
        /// Number of connector pairs that mate.
        ways: usize,
    },
    /// The last module of an assembly has no free connector for the tool
    /// frame.
    #[error(
        "module '{module}' at the end of the assembly has no free connector for the tool frame"
    )]
    NoToolConnector {
        /// The module.
        module: String,
    },
    /// The chain of an assembly could not be built.
    #[error(transparent)]
    Geometry(#[from] modik_geometry::Error),
    /// Science2019 options that describe no search space.
    #[error("invalid search-space options: {0}")]
    Options(String),
    /// A module Science2019 cannot classify as base, link, joint or end
    /// effector, or whose connectors do not make it serial.
    #[error("module '{module}': {reason}")]
    NotSerial {
        /// The module.
        module: String,
        /// Why (Timor's rule it breaks).
        reason: String,
    },
    /// A database without a module of one of the four kinds.
    #[error(
        "the database has no {kind} module: Science2019 needs at least one base, link, joint and end effector"
    )]
    MissingKind {
        /// `base`, `link`, `joint` or `end-effector`.
        kind: &'static str,
    },
    /// Modules that cannot be connected to one another.
    #[error(
        "modules '{module}' and '{other}' cannot be connected by any chain of connections: Science2019 expects every module of the database to be connectable"
    )]
    Disconnected {
        /// One module.
        module: String,
        /// One it cannot reach.
        other: String,
    },
    /// Two hermaphroditic connectors that mate (Science2019 orders modules
    /// by their male and female connectors).
    #[error(
        "modules '{module}' and '{other}' connect hermaphroditically: Science2019 does not support it"
    )]
    Hermaphroditic {
        /// One module.
        module: String,
        /// The other.
        other: String,
    },
    /// A count beyond `u128`.
    #[error("the number of assemblies exceeds 2^128")]
    CountOverflow,
    /// An index at or beyond the number of assemblies.
    #[error("assembly index {index} is out of range (there are {count})")]
    IndexOutOfRange {
        /// The index asked for.
        index: u128,
        /// The number of assemblies.
        count: u128,
    },
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, Error>;
