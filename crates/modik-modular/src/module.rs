//! Modules: a joint with its own geometry and mass properties.

use std::fmt;

use modik_geometry::{
    JointKind, JointLimits, MAX_ROTATION_ANGLE_RAD, MAX_TRANSLATION_M, unit_axis,
};
use nalgebra::{Matrix3, Unit, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Location, Result};

/// Largest `|I_ij − I_ji|`, relative to the tensor's largest entry, accepted
/// as symmetric: a few hundred ulps, enough for tensors written with rounded
/// decimals computed in double precision, far below any real asymmetry.
const INERTIA_SYMMETRY_RELATIVE_TOL: f64 = 1e-12;

/// Smallest principal moment, relative to the largest entry, accepted as
/// non-negative: the eigen-solver's rounding error for a tensor with a zero
/// principal moment (a rod or a point mass).
const INERTIA_PSD_RELATIVE_TOL: f64 = 1e-12;

/// The largest mass a module may have, kg (a million tonnes): beyond it a
/// file is in the wrong unit, and the costs, which multiply masses by
/// travels and squared distances summed over a path, would overflow.
pub const MAX_MASS_KG: f64 = 1e9;

/// The largest inertia tensor entry a module may have, kg m²: the
/// [`MAX_MASS_KG`] at [`MAX_TRANSLATION_M`] from its axis.
pub const MAX_INERTIA_KG_M2: f64 = MAX_MASS_KG * MAX_TRANSLATION_M * MAX_TRANSLATION_M;

/// What a module does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModuleKind {
    /// Translation along each of its local axes in turn (one degree of
    /// freedom per axis), e.g. part 2 of Table 1, prismatic in x and z.
    Prismatic,
    /// Rotation about each of its local axes in turn.
    Revolute,
    /// The paper's 2-DOF rotary joint: `R_z(θ_z)` then `R_x(θ_x)` about the
    /// local x axis (Fig. 2, module 4). Paper: Eqs. (20)–(22).
    RotaryZx,
}

impl ModuleKind {
    /// The name used in catalog files.
    pub fn name(self) -> &'static str {
        match self {
            ModuleKind::Prismatic => "prismatic",
            ModuleKind::Revolute => "revolute",
            ModuleKind::RotaryZx => "rotary_zx",
        }
    }

    fn parse(name: &str) -> Option<Self> {
        [
            ModuleKind::Prismatic,
            ModuleKind::Revolute,
            ModuleKind::RotaryZx,
        ]
        .into_iter()
        .find(|k| k.name() == name)
    }
}

impl fmt::Display for ModuleKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One degree of freedom of a module.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModuleJoint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit axis in the module's frame (after the module's earlier joints).
    pub axis: Unit<Vector3<f64>>,
    /// Range of the joint value (m or rad); `None` is unlimited.
    pub range: Option<JointLimits>,
}

/// A validated module: its label (the paper's part number), kind, joints,
/// mass properties and end-effector offset.
///
/// Build one from a [`ModuleDescription`] with `Module::try_from`, or load a
/// whole [`Catalog`](crate::Catalog).
#[derive(Debug, Clone, PartialEq)]
pub struct Module {
    label: String,
    kind: ModuleKind,
    joints: Vec<ModuleJoint>,
    mass_kg: f64,
    inertia_kg_m2: Matrix3<f64>,
    centre_of_mass_m: Vector3<f64>,
    end_effector_m: Vector3<f64>,
}

impl Module {
    /// The label (the paper's part number, e.g. `"4"`).
    pub fn label(&self) -> &str {
        &self.label
    }

    /// What the module does.
    pub fn kind(&self) -> ModuleKind {
        self.kind
    }

    /// Its degrees of freedom in order (for [`ModuleKind::RotaryZx`]: z, then x).
    pub fn joints(&self) -> &[ModuleJoint] {
        &self.joints
    }

    /// Number of degrees of freedom.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    /// Inertia tensor about the centre of mass, in the module's frame after
    /// its motion, kg m².
    pub fn inertia_kg_m2(&self) -> &Matrix3<f64> {
        &self.inertia_kg_m2
    }

    /// Centre of mass in the module's frame after its motion, m.
    pub fn centre_of_mass_m(&self) -> &Vector3<f64> {
        &self.centre_of_mass_m
    }

    /// Offset from the module's frame after its motion to its end effector,
    /// where the next slot (or the tool) attaches, m.
    pub fn end_effector_m(&self) -> &Vector3<f64> {
        &self.end_effector_m
    }

    /// The file form of this module.
    pub fn description(&self) -> ModuleDescription {
        let axes = match self.kind {
            ModuleKind::RotaryZx => None,
            _ => Some(
                self.joints
                    .iter()
                    .map(|j| [j.axis.x, j.axis.y, j.axis.z])
                    .collect(),
            ),
        };
        let ranges: Vec<[f64; 2]> = self
            .joints
            .iter()
            .filter_map(|j| j.range.map(|r| [r.lower, r.upper]))
            .collect();
        ModuleDescription {
            label: self.label.clone(),
            kind: self.kind.name().to_owned(),
            axes,
            ranges: (ranges.len() == self.joints.len()).then_some(ranges),
            mass_kg: self.mass_kg,
            inertia_kg_m2: self.inertia_kg_m2.transpose().into(),
            centre_of_mass_m: self.centre_of_mass_m.into(),
            end_effector_m: self.end_effector_m.into(),
        }
    }
}

/// The file form of a [`Module`] (one `[[modules]]` entry of a catalog).
///
/// `ranges` are in the joint's unit (m for prismatic, rad for revolute
/// degrees of freedom), one `[lower, upper]` per degree of freedom, or
/// omitted for unlimited joints. All mass properties and offsets default to
/// zero (the paper's massless, dimensionless simple robot).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModuleDescription {
    /// The paper's part number; must be unique in its catalog.
    pub label: String,
    /// `"prismatic"`, `"revolute"` or `"rotary_zx"`.
    pub kind: String,
    /// Local axes, one per degree of freedom (prismatic, revolute); omitted
    /// for `rotary_zx` (z then x).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axes: Option<Vec<[f64; 3]>>,
    /// Joint ranges `[lower, upper]`, m or rad; omitted means unlimited.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ranges: Option<Vec<[f64; 2]>>,
    /// Mass, kg.
    #[serde(default)]
    pub mass_kg: f64,
    /// Inertia tensor about the centre of mass (rows), kg m².
    #[serde(default)]
    pub inertia_kg_m2: [[f64; 3]; 3],
    /// Centre of mass in the module's frame after its motion, m.
    #[serde(default)]
    pub centre_of_mass_m: [f64; 3],
    /// End-effector offset in the module's frame after its motion, m.
    #[serde(default)]
    pub end_effector_m: [f64; 3],
}

impl TryFrom<ModuleDescription> for Module {
    type Error = Error;

    fn try_from(description: ModuleDescription) -> Result<Self> {
        validate_module(description, &Locator::new(0, None))
    }
}

/// Builds [`Location`]s for one catalog entry, with lines when the format
/// gives them.
pub(crate) struct Locator<'a> {
    index: usize,
    label: Option<String>,
    lines: Option<&'a dyn Fn(&'static str, usize, &'static str) -> Option<usize>>,
}

impl<'a> Locator<'a> {
    pub(crate) fn new(
        index: usize,
        lines: Option<&'a dyn Fn(&'static str, usize, &'static str) -> Option<usize>>,
    ) -> Self {
        Self {
            index,
            label: None,
            lines,
        }
    }

    pub(crate) fn with_label(mut self, label: &str) -> Self {
        self.label = Some(label.to_owned());
        self
    }

    pub(crate) fn at(&self, table: &'static str, field: &'static str) -> Location {
        Location {
            table,
            index: self.index,
            label: self.label.clone(),
            field,
            line: self.lines.and_then(|f| f(table, self.index, field)),
        }
    }

    fn module(&self, field: &'static str) -> Location {
        self.at("modules", field)
    }
}

pub(crate) fn check_finite<const N: usize>(
    values: &[f64; N],
    at: impl FnOnce() -> Location,
) -> Result<()> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(Error::NonFinite { at: at(), value }),
        None => Ok(()),
    }
}

/// [`check_finite`], and no component beyond
/// [`MAX_TRANSLATION_M`] (a length in metres).
pub(crate) fn check_length(values: &[f64; 3], at: impl Fn() -> Location) -> Result<()> {
    check_finite(values, &at)?;
    if values.iter().any(|v| v.abs() > MAX_TRANSLATION_M) {
        return Err(Error::CoordinateTooLarge {
            at: at(),
            value: *values,
        });
    }
    Ok(())
}

fn valid_label(label: &str) -> bool {
    !label.is_empty()
        && !label
            .chars()
            .any(|c| c.is_whitespace() || matches!(c, '-' | '(' | ')' | ','))
}

pub(crate) fn validate_module(d: ModuleDescription, locator: &Locator<'_>) -> Result<Module> {
    if !valid_label(&d.label) {
        return Err(Error::InvalidLabel {
            at: locator.module("label"),
            label: d.label,
        });
    }
    let loc = Locator {
        index: locator.index,
        label: Some(d.label.clone()),
        lines: locator.lines,
    };
    let kind = ModuleKind::parse(&d.kind).ok_or_else(|| Error::UnknownKind {
        at: loc.module("kind"),
        kind: d.kind.clone(),
    })?;
    let axes: Vec<Unit<Vector3<f64>>> = match (kind, &d.axes) {
        (ModuleKind::RotaryZx, None) => vec![Vector3::z_axis(), Vector3::x_axis()],
        (ModuleKind::Prismatic | ModuleKind::Revolute, Some(axes)) if !axes.is_empty() => {
            let mut out = Vec::with_capacity(axes.len());
            for (dof, axis) in axes.iter().enumerate() {
                check_finite(axis, || loc.module("axes"))?;
                let Some(unit) = unit_axis(&Vector3::from(*axis)) else {
                    return Err(Error::ZeroAxis {
                        at: loc.module("axes"),
                        dof,
                        axis: *axis,
                    });
                };
                out.push(unit);
            }
            out
        }
        (_, axes) => {
            return Err(Error::AxisCount {
                at: loc.module("axes"),
                kind,
                found: axes.as_ref().map_or(0, Vec::len),
            });
        }
    };
    let ranges: Vec<Option<JointLimits>> = match &d.ranges {
        None => vec![None; axes.len()],
        Some(ranges) if ranges.len() != axes.len() => {
            return Err(Error::RangeCount {
                at: loc.module("ranges"),
                dof_count: axes.len(),
                found: ranges.len(),
            });
        }
        Some(ranges) => {
            let mut out = Vec::with_capacity(ranges.len());
            for (dof, &[lower, upper]) in ranges.iter().enumerate() {
                if !(lower < upper && (upper - lower).is_finite()) {
                    return Err(Error::InvalidRange {
                        at: loc.module("ranges"),
                        dof,
                        lower,
                        upper,
                    });
                }
                let reach = lower.abs().max(upper.abs());
                if kind == ModuleKind::Prismatic && reach > MAX_TRANSLATION_M {
                    return Err(Error::RangeTooLarge {
                        at: loc.module("ranges"),
                        dof,
                        lower,
                        upper,
                    });
                }
                if kind != ModuleKind::Prismatic && reach > MAX_ROTATION_ANGLE_RAD {
                    return Err(Error::AngleRangeTooLarge {
                        at: loc.module("ranges"),
                        dof,
                        lower,
                        upper,
                    });
                }
                out.push(Some(JointLimits { lower, upper }));
            }
            out
        }
    };
    if !(d.mass_kg.is_finite() && d.mass_kg >= 0.0) {
        return Err(Error::InvalidMass {
            at: loc.module("mass_kg"),
            mass_kg: d.mass_kg,
        });
    }
    if d.mass_kg > MAX_MASS_KG {
        return Err(Error::MassTooLarge {
            at: loc.module("mass_kg"),
            mass_kg: d.mass_kg,
        });
    }
    for row in &d.inertia_kg_m2 {
        check_finite(row, || loc.module("inertia_kg_m2"))?;
    }
    let inertia = Matrix3::from(d.inertia_kg_m2).transpose();
    if inertia.amax() > MAX_INERTIA_KG_M2 {
        return Err(Error::InertiaTooLarge {
            at: loc.module("inertia_kg_m2"),
            value_kg_m2: inertia.amax(),
        });
    }
    check_inertia(&inertia, || loc.module("inertia_kg_m2"))?;
    check_length(&d.centre_of_mass_m, || loc.module("centre_of_mass_m"))?;
    check_length(&d.end_effector_m, || loc.module("end_effector_m"))?;
    let joint_kind = match kind {
        ModuleKind::Prismatic => JointKind::Prismatic,
        ModuleKind::Revolute | ModuleKind::RotaryZx => JointKind::Revolute,
    };
    let joints = axes
        .into_iter()
        .zip(ranges)
        .map(|(axis, range)| ModuleJoint {
            kind: joint_kind,
            axis,
            range,
        })
        .collect();
    Ok(Module {
        label: d.label,
        kind,
        joints,
        mass_kg: d.mass_kg,
        inertia_kg_m2: inertia,
        centre_of_mass_m: Vector3::from(d.centre_of_mass_m),
        end_effector_m: Vector3::from(d.end_effector_m),
    })
}

fn check_inertia(inertia: &Matrix3<f64>, at: impl FnOnce() -> Location) -> Result<()> {
    let scale = inertia.amax();
    let asymmetry = (inertia - inertia.transpose()).amax();
    let min_principal = if scale == 0.0 {
        0.0
    } else {
        inertia.symmetric_eigenvalues().min()
    };
    if asymmetry > INERTIA_SYMMETRY_RELATIVE_TOL * scale
        || min_principal < -INERTIA_PSD_RELATIVE_TOL * scale
    {
        return Err(Error::InvalidInertia {
            at: at(),
            asymmetry_kg_m2: asymmetry,
            min_principal_kg_m2: min_principal,
        });
    }
    Ok(())
}

/// Inertia of a solid box of `mass_kg` with edge lengths `size_m` along the
/// frame's x, y, z axes, about its centre: `m/12 · diag(y² + z², x² + z², x² + y²)`.
pub(crate) fn box_inertia(mass_kg: f64, size_m: [f64; 3]) -> [[f64; 3]; 3] {
    let [x, y, z] = size_m.map(|s| s * s);
    let k = mass_kg / 12.0;
    [
        [k * (y + z), 0.0, 0.0],
        [0.0, k * (x + z), 0.0],
        [0.0, 0.0, k * (x + y)],
    ]
}

/// Inertia of a solid disk (cylinder) of `mass_kg`, radius `radius_m` and
/// height `height_m` whose axis is the frame's y axis, about its centre:
/// `m r²/2` about the axis, `m (3r² + h²)/12` about the other two.
pub(crate) fn disk_inertia_about_y(mass_kg: f64, radius_m: f64, height_m: f64) -> [[f64; 3]; 3] {
    let axial = mass_kg * radius_m * radius_m / 2.0;
    let transverse = mass_kg * (3.0 * radius_m * radius_m + height_m * height_m) / 12.0;
    [
        [transverse, 0.0, 0.0],
        [0.0, axial, 0.0],
        [0.0, 0.0, transverse],
    ]
}
