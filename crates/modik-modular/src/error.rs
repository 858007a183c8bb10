//! The crate's single error type.

use std::fmt;

use crate::module::ModuleKind;

/// A file format: the one a catalog was read from, and the one
/// `modik catalog --format` writes a catalog or an arm in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// TOML.
    Toml,
    /// JSON.
    Json,
}

impl Format {
    /// Both formats, TOML first.
    pub const ALL: [Format; 2] = [Format::Toml, Format::Json];

    /// The name users type (`modik catalog --format`): `toml`, `json`.
    pub fn name(self) -> &'static str {
        match self {
            Format::Toml => "toml",
            Format::Json => "json",
        }
    }
}

modik_geometry::impl_names!(Format, "format");

/// Where in a catalog a bad value sits: the table (`modules` or `slots`), the
/// 0-based entry index, the module's label when it has one, the field, and
/// the 1-based line of the field when the format gives one (TOML does, JSON
/// values are located only by the parser's own errors).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// `"modules"` or `"slots"`.
    pub table: &'static str,
    /// 0-based index of the entry in its table.
    pub index: usize,
    /// The module's label, if the entry is a module.
    pub label: Option<String>,
    /// The offending field, as spelled in the file.
    pub field: &'static str,
    /// 1-based line of the field (or of its entry, when the field was
    /// omitted), if known.
    pub line: Option<usize>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}[{}]", self.table, self.index)?;
        if let Some(label) = &self.label {
            write!(f, " ('{label}')")?;
        }
        write!(f, " field `{}`", self.field)?;
        if let Some(line) = self.line {
            write!(f, " (line {line})")?;
        }
        Ok(())
    }
}

/// Everything that can go wrong with catalogs, configurations and the
/// kinematics built from them.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The file is not valid TOML or JSON, or does not have the catalog's
    /// shape (missing or unknown field, wrong type); the parser's message
    /// names the field.
    #[error("malformed {format} catalog{}: {message}", line_column(*line, *column))]
    Parse {
        /// The format being read.
        format: Format,
        /// 1-based line, when the parser gives one.
        line: Option<usize>,
        /// 1-based column, when the parser gives one.
        column: Option<usize>,
        /// The parser's message.
        message: String,
    },
    /// A catalog without modules.
    #[error("a catalog needs at least one module, got 0")]
    EmptyCatalog,
    /// A module kind other than `prismatic`, `revolute` or `rotary_zx`.
    #[error("{at}: unknown module kind '{kind}' (expected prismatic, revolute or rotary_zx)")]
    UnknownKind {
        /// Where the kind is.
        at: Location,
        /// The kind given.
        kind: String,
    },
    /// An empty label, or one with characters that configuration labels
    /// use as punctuation (`-`, `(`, `)`, `,`, white space).
    #[error("{at}: label '{label}' is empty or contains one of - ( ) , or white space")]
    InvalidLabel {
        /// Where the label is.
        at: Location,
        /// The label given.
        label: String,
    },
    /// Two modules with the same label.
    #[error("{at}: label '{label}' is already used by modules[{first_index}]")]
    DuplicateLabel {
        /// Where the second use is.
        at: Location,
        /// The repeated label.
        label: String,
        /// Index of the module that first used it.
        first_index: usize,
    },
    /// A wrong number of axes for the module kind: prismatic and revolute
    /// modules need at least one, `rotary_zx` takes none (its axes are z then
    /// the local x).
    #[error(
        "{at}: a {kind} module {} axes, got {found}",
        if *kind == ModuleKind::RotaryZx { "takes no" } else { "needs at least one of its" }
    )]
    AxisCount {
        /// Where the axes are.
        at: Location,
        /// The module's kind.
        kind: ModuleKind,
        /// Number of axes given.
        found: usize,
    },
    /// A zero-length joint axis.
    #[error("{at}: axis {dof} is {axis:?}, which has no direction")]
    ZeroAxis {
        /// Where the axis is.
        at: Location,
        /// 0-based degree of freedom of the module.
        dof: usize,
        /// The axis given.
        axis: [f64; 3],
    },
    /// A number of joint ranges different from the module's degrees of
    /// freedom.
    #[error("{at}: {found} ranges given for a module with {dof_count} degrees of freedom")]
    RangeCount {
        /// Where the ranges are.
        at: Location,
        /// Degrees of freedom of the module.
        dof_count: usize,
        /// Number of ranges given.
        found: usize,
    },
    /// A joint range that is empty (`lower = upper`), inverted
    /// (`lower > upper`), not finite, or so wide that `upper − lower`
    /// overflows.
    #[error(
        "{at}: range {dof} is [{lower}, {upper}] (m or rad), which is empty, inverted, not finite or too wide (its width must be a finite number)"
    )]
    InvalidRange {
        /// Where the range is.
        at: Location,
        /// 0-based degree of freedom of the module.
        dof: usize,
        /// Lower end given.
        lower: f64,
        /// Upper end given.
        upper: f64,
    },
    /// A prismatic module's range reaching beyond
    /// [`modik_geometry::MAX_TRANSLATION_M`].
    #[error(
        "{at}: range {dof} is [{lower}, {upper}] m, beyond the ±1e6 m accepted (is the file in the wrong unit?)"
    )]
    RangeTooLarge {
        /// Where the range is.
        at: Location,
        /// 0-based degree of freedom of the module.
        dof: usize,
        /// Lower end given, m.
        lower: f64,
        /// Upper end given, m.
        upper: f64,
    },
    /// A revolute or rotary module's range reaching beyond
    /// [`modik_geometry::MAX_ROTATION_ANGLE_RAD`].
    #[error(
        "{at}: range {dof} is [{lower}, {upper}] rad, beyond the ±1e3 rad accepted (give the range in radians, a few turns at most)"
    )]
    AngleRangeTooLarge {
        /// Where the range is.
        at: Location,
        /// 0-based degree of freedom of the module.
        dof: usize,
        /// Lower end given, rad.
        lower: f64,
        /// Upper end given, rad.
        upper: f64,
    },
    /// A slot translation, centre of mass or end-effector offset with a
    /// component beyond [`modik_geometry::MAX_TRANSLATION_M`].
    #[error(
        "{at}: {value:?} has a component beyond the ±1e6 m accepted (is the file in the wrong unit?)"
    )]
    CoordinateTooLarge {
        /// Where the vector is.
        at: Location,
        /// The vector given, m.
        value: [f64; 3],
    },
    /// A mass beyond [`MAX_MASS_KG`](crate::MAX_MASS_KG).
    #[error(
        "{at}: mass {mass_kg:e} kg is beyond the 1e9 kg accepted (is the file in the wrong unit?)"
    )]
    MassTooLarge {
        /// Where the mass is.
        at: Location,
        /// The mass given, kg.
        mass_kg: f64,
    },
    /// An inertia tensor entry beyond
    /// [`MAX_INERTIA_KG_M2`](crate::MAX_INERTIA_KG_M2) in magnitude.
    #[error(
        "{at}: inertia entry of magnitude {value_kg_m2:e} kg m² is beyond the 1e21 kg m² accepted (is the file in the wrong unit?)"
    )]
    InertiaTooLarge {
        /// Where the tensor is.
        at: Location,
        /// The largest entry's magnitude, kg m².
        value_kg_m2: f64,
    },
    /// A negative or non-finite mass.
    #[error("{at}: mass {mass_kg} kg is negative or not finite")]
    InvalidMass {
        /// Where the mass is.
        at: Location,
        /// The mass given, kg.
        mass_kg: f64,
    },
    /// A slot's rotation vector turns by more than
    /// [`modik_geometry::MAX_ROTATION_ANGLE_RAD`].
    #[error(
        "{at}: rotation vector {value:?} turns by {angle_rad:e} rad, more than the 1e3 rad accepted (give the angle modulo 2π)"
    )]
    RotationTooLarge {
        /// Where the rotation vector is.
        at: Location,
        /// The rotation vector given.
        value: [f64; 3],
        /// Its angle, rad.
        angle_rad: f64,
    },
    /// A non-finite number in a vector or matrix field.
    #[error("{at}: value {value} is not finite")]
    NonFinite {
        /// Where the value is.
        at: Location,
        /// The offending value.
        value: f64,
    },
    /// An inertia tensor that is not symmetric or has a negative principal
    /// moment.
    #[error(
        "{at}: inertia is not a symmetric positive semi-definite tensor (asymmetry {asymmetry_kg_m2:e} kg m², smallest principal moment {min_principal_kg_m2:e} kg m²)"
    )]
    InvalidInertia {
        /// Where the inertia is.
        at: Location,
        /// Largest `|I_ij − I_ji|`, kg m².
        asymmetry_kg_m2: f64,
        /// Smallest eigenvalue, kg m².
        min_principal_kg_m2: f64,
    },
    /// A configuration without modules.
    #[error("a configuration needs at least one module, got 0")]
    EmptyConfiguration,
    /// A configuration naming a module index the catalog does not have.
    #[error(
        "configuration position {position}: module index {index} is out of range for a catalog of {count} modules"
    )]
    ModuleIndexOutOfRange {
        /// 0-based position in the configuration.
        position: usize,
        /// The index given.
        index: usize,
        /// Number of modules in the catalog.
        count: usize,
    },
    /// A configuration label naming a module the catalog does not have.
    #[error("configuration '{text}': no module labelled '{label}'")]
    UnknownModule {
        /// The configuration text.
        text: String,
        /// The unknown label.
        label: String,
    },
    /// A configuration that uses a module twice.
    #[error("configuration uses module '{label}' twice, at positions {first} and {second}")]
    RepeatedModule {
        /// The module's label.
        label: String,
        /// 0-based position of its first use.
        first: usize,
        /// 0-based position of its second use.
        second: usize,
    },
    /// A setting that must be finite is not.
    #[error("setting `{name}` is {value}, which is not finite")]
    InvalidSetting {
        /// The setting's field name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// Explicit start joint values of the wrong length.
    #[error("{found} start joint values given for a robot with {dof} joints")]
    StartLength {
        /// The robot's number of joints.
        dof: usize,
        /// Number of values given.
        found: usize,
    },
    /// A start joint value outside the joint's range (or not finite).
    #[error(
        "start value {value} of joint {joint} ('{name}') lies outside its range [{lower}, {upper}] (m or rad)"
    )]
    StartOutOfRange {
        /// 0-based joint index in the robot's chain.
        joint: usize,
        /// The joint's name.
        name: String,
        /// The value given.
        value: f64,
        /// Lower end of the range.
        lower: f64,
        /// Upper end of the range.
        upper: f64,
    },
    /// A follower's step model cannot move a joint of the configuration, so
    /// its numbers would describe another robot: the configuration needs
    /// another method (the general tracker).
    #[error("the {method} method does not apply to joint {joint} ('{name}'): {reason}")]
    MethodDoesNotApply {
        /// The follower, e.g. `simple-ik`.
        method: &'static str,
        /// 0-based joint index in the robot's chain.
        joint: usize,
        /// The joint's name.
        name: String,
        /// Why the step model leaves the joint out.
        reason: &'static str,
    },
    /// The generated chain was rejected by the geometry crate.
    #[error(transparent)]
    Geometry(#[from] modik_geometry::Error),
}

fn line_column(line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!(" at line {l}, column {c}"),
        (Some(l), None) => format!(" at line {l}"),
        _ => String::new(),
    }
}

/// Short for `Result<T, modik_modular::Error>`.
pub type Result<T, E = Error> = std::result::Result<T, E>;
