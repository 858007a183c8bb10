//! Module catalogs (pools): loading, validation and the paper's two pools.

use std::collections::HashMap;

use modik_geometry::{MAX_ROTATION_ANGLE_RAD, Pose, exp_so3, stable_norm};
use nalgebra::{Isometry3, Translation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::configuration::Configurations;
use crate::error::{Error, Format, Result};
use crate::module::{
    Locator, Module, ModuleDescription, box_inertia, check_finite, check_length,
    disk_inertia_about_y, validate_module,
};

/// A slot: the fixed transform that places the module at one position of a
/// configuration, relative to the previous module's end effector (the base
/// for the first position). In files: `T(translation_m) R(rotation_vector_rad)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlotDescription {
    /// Translation, m.
    #[serde(default)]
    pub translation_m: [f64; 3],
    /// Rotation vector (axis × angle), rad.
    #[serde(default)]
    pub rotation_vector_rad: [f64; 3],
}

/// The file form of a [`Catalog`].
///
/// ```toml
/// name = "two modules"
///
/// [[slots]]                        # optional: slot k places position k
/// translation_m = [0.0, 0.0, 1.95]
///
/// [[modules]]
/// label = "1"
/// kind = "prismatic"               # prismatic | revolute | rotary_zx
/// axes = [[1.0, 0.0, 0.0]]
/// ranges = [[0.0, 1.0]]            # m or rad, one per axis; omit = unlimited
/// mass_kg = 44.1
/// end_effector_m = [0.125, 0.0, 0.0]
///
/// [[modules]]
/// label = "4"
/// kind = "rotary_zx"               # R_z then local R_x; no axes
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatalogDescription {
    /// A human-readable name.
    #[serde(default)]
    pub name: String,
    /// Slot transforms by configuration position; positions beyond the list
    /// use the identity.
    #[serde(default)]
    pub slots: Vec<SlotDescription>,
    /// The modules; labels must be unique.
    pub modules: Vec<ModuleDescription>,
}

/// A validated module pool.
///
/// Slots belong to positions, not to modules: the module at position k of a
/// configuration sits in slot k (Table 1 lists slots apart from parts, each
/// "relative to" the previous slot). Forward kinematics of a configuration is
/// `T(q) = Π_k S_k · J_k(q_k) · E_k` (SPEC §3; see
/// [`ModularRobot`](crate::ModularRobot)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "CatalogDescription", into = "CatalogDescription")]
pub struct Catalog {
    name: String,
    slots: Vec<Pose>,
    slot_descriptions: Vec<SlotDescription>,
    modules: Vec<Module>,
}

impl Catalog {
    /// Parses and validates a TOML catalog. Errors carry the line of the
    /// offending field.
    ///
    /// # Errors
    /// [`Error::Parse`] for malformed TOML or a wrong shape, and the
    /// validation errors of [`Catalog::from_description`].
    pub fn from_toml_str(text: &str) -> Result<Self> {
        let description: CatalogDescription = toml::from_str(text).map_err(|e| {
            let (line, column) = e.span().map(|span| line_column(text, span.start)).unzip();
            Error::Parse {
                format: Format::Toml,
                line,
                column,
                message: e.message().to_owned(),
            }
        })?;
        let lines = |table: &'static str, index: usize, field: &'static str| {
            toml_line(text, table, index, field)
        };
        validate(description, Some(&lines))
    }

    /// Parses and validates a JSON catalog (same shape as the TOML form).
    ///
    /// # Errors
    /// [`Error::Parse`] for malformed JSON or a wrong shape, and the
    /// validation errors of [`Catalog::from_description`].
    pub fn from_json_str(text: &str) -> Result<Self> {
        let description: CatalogDescription = serde_json::from_str(text).map_err(|e| {
            let known = e.line() > 0;
            // serde_json's Display appends " at line L column C"; the
            // position is kept as numbers instead.
            let text = e.to_string();
            let message = match text.rfind(" at line ") {
                Some(cut) if known => text[..cut].to_owned(),
                _ => text,
            };
            Error::Parse {
                format: Format::Json,
                line: known.then_some(e.line()),
                column: known.then_some(e.column()),
                message,
            }
        })?;
        validate(description, None)
    }

    /// Validates a catalog description.
    ///
    /// # Errors
    /// [`Error::EmptyCatalog`], [`Error::InvalidLabel`],
    /// [`Error::DuplicateLabel`], [`Error::UnknownKind`],
    /// [`Error::AxisCount`], [`Error::ZeroAxis`], [`Error::RangeCount`],
    /// [`Error::InvalidRange`], [`Error::InvalidMass`],
    /// [`Error::NonFinite`] and [`Error::InvalidInertia`], each naming the
    /// entry and field.
    pub fn from_description(description: CatalogDescription) -> Result<Self> {
        validate(description, None)
    }

    /// The file form of this catalog.
    pub fn description(&self) -> CatalogDescription {
        CatalogDescription {
            name: self.name.clone(),
            slots: self.slot_descriptions.clone(),
            modules: self.modules.iter().map(Module::description).collect(),
        }
    }

    /// The catalog as TOML.
    ///
    /// # Panics
    /// Never for a validated catalog (every value is a finite number or a
    /// string, which TOML can represent).
    pub fn to_toml_string(&self) -> String {
        toml::to_string(&self.description()).expect("a validated catalog serialises to toml")
    }

    /// The paper's simple robot (Fig. 2): modules 1, 2, 3 prismatic along x,
    /// y, z and module 4 the 2-DOF rotary joint (`R_z` then local `R_x`);
    /// massless, dimensionless (every offset zero, so all motion acts at one
    /// point) and unlimited (the paper gives no ranges). No slots.
    pub fn simple_robot() -> Self {
        let prismatic = |label: &str, axis: [f64; 3]| ModuleDescription {
            label: label.to_owned(),
            kind: "prismatic".to_owned(),
            axes: Some(vec![axis]),
            ..massless(label)
        };
        let description = CatalogDescription {
            name: "simple robot (Fig. 2)".to_owned(),
            slots: Vec::new(),
            modules: vec![
                prismatic("1", [1.0, 0.0, 0.0]),
                prismatic("2", [0.0, 1.0, 0.0]),
                prismatic("3", [0.0, 0.0, 1.0]),
                ModuleDescription {
                    kind: "rotary_zx".to_owned(),
                    ..massless("4")
                },
            ],
        };
        validate(description, None).expect("the built-in simple robot is valid")
    }

    /// The paper's three-stage robot (Table 1, Fig. 5), slots stacked along y:
    ///
    /// | part | motion | range | end effector (x) | mass |
    /// |---|---|---|---|---|
    /// | 1 | prismatic x (a1) | 0–1.0 m | 0.125 m | 44.1 kg |
    /// | 2 | prismatic x, z (a2, d2) | 0–0.15 m each | 0.1375 m | 4.6 kg |
    /// | 3 | revolute y (θ3) | 0–2π rad | 0.0475 m | 2.0 kg |
    ///
    /// Slots: `[0, 0, 1.950]` from the origin, then `[0, 0.15, 0]` twice.
    ///
    /// Readings (the paper does not say): the end effectors lie along the
    /// module's x axis (eq 50 adds them to x); the centre of mass is at the
    /// module's frame origin (the disk's centre for part 3); the inertias are
    /// those of solid bodies of Table 1's dimensions — plates with length
    /// along x, height (thickness) along y, the stacking direction, and
    /// width along z, and a disk whose axis is the rotation axis y.
    ///
    /// Part 3 rotates about +y, so its forward kinematics has
    /// `z = … − (19/400) sin θ3`: a proper right-handed rotation about y. The
    /// paper prints `+ sin θ3` with the matrix of a rotation about −y.
    /// Paper: Table 1, Eq. (50).
    pub fn three_stage_robot() -> Self {
        let module = |label: &str,
                      kind: &str,
                      axes: Vec<[f64; 3]>,
                      ranges: Vec<[f64; 2]>,
                      mass_kg: f64,
                      inertia_kg_m2: [[f64; 3]; 3],
                      end_effector_x_m: f64| ModuleDescription {
            label: label.to_owned(),
            kind: kind.to_owned(),
            axes: Some(axes),
            ranges: Some(ranges),
            mass_kg,
            inertia_kg_m2,
            centre_of_mass_m: [0.0; 3],
            end_effector_m: [end_effector_x_m, 0.0, 0.0],
        };
        let description = CatalogDescription {
            name: "three-stage robot (Table 1)".to_owned(),
            slots: vec![
                slot([0.0, 0.0, 1.950]),
                slot([0.0, 0.15, 0.0]),
                slot([0.0, 0.15, 0.0]),
            ],
            modules: vec![
                module(
                    "1",
                    "prismatic",
                    vec![[1.0, 0.0, 0.0]],
                    vec![[0.0, 1.0]],
                    44.1,
                    box_inertia(44.1, [1.395, 0.100, 0.225]),
                    0.125,
                ),
                module(
                    "2",
                    "prismatic",
                    vec![[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
                    vec![[0.0, 0.15], [0.0, 0.15]],
                    4.6,
                    box_inertia(4.6, [0.275, 0.04, 0.130]),
                    0.1375,
                ),
                module(
                    "3",
                    "revolute",
                    vec![[0.0, 1.0, 0.0]],
                    vec![[0.0, std::f64::consts::TAU]],
                    2.0,
                    disk_inertia_about_y(2.0, 0.0475, 0.055),
                    0.0475,
                ),
            ],
        };
        validate(description, None).expect("the built-in three-stage robot is valid")
    }

    /// The catalog's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The modules, in file order (indices used by
    /// [`Configuration`](crate::Configuration)).
    pub fn modules(&self) -> &[Module] {
        &self.modules
    }

    /// Number of modules.
    pub fn len(&self) -> usize {
        self.modules.len()
    }

    /// Always false: a validated catalog has at least one module.
    pub fn is_empty(&self) -> bool {
        self.modules.is_empty()
    }

    /// The slot transform at configuration position `position` (identity
    /// beyond the catalog's slot list).
    pub fn slot(&self, position: usize) -> Pose {
        self.slots
            .get(position)
            .copied()
            .unwrap_or_else(Pose::identity)
    }

    /// The index of the module labelled `label`.
    pub fn index_of(&self, label: &str) -> Option<usize> {
        self.modules.iter().position(|m| m.label() == label)
    }

    /// Every configuration of this pool, in the order of [`Configurations`].
    pub fn configurations(&self) -> Configurations {
        Configurations::new(self.modules.len())
    }
}

fn massless(label: &str) -> ModuleDescription {
    ModuleDescription {
        label: label.to_owned(),
        kind: String::new(),
        axes: None,
        ranges: None,
        mass_kg: 0.0,
        inertia_kg_m2: [[0.0; 3]; 3],
        centre_of_mass_m: [0.0; 3],
        end_effector_m: [0.0; 3],
    }
}

fn slot(translation_m: [f64; 3]) -> SlotDescription {
    SlotDescription {
        translation_m,
        rotation_vector_rad: [0.0; 3],
    }
}

impl TryFrom<CatalogDescription> for Catalog {
    type Error = Error;

    fn try_from(description: CatalogDescription) -> Result<Self> {
        validate(description, None)
    }
}

impl From<Catalog> for CatalogDescription {
    fn from(catalog: Catalog) -> Self {
        catalog.description()
    }
}

type LineLookup<'a> = dyn Fn(&'static str, usize, &'static str) -> Option<usize> + 'a;

fn validate(description: CatalogDescription, lines: Option<&LineLookup<'_>>) -> Result<Catalog> {
    let CatalogDescription {
        name,
        slots: slot_descriptions,
        modules: module_descriptions,
    } = description;
    let mut slots = Vec::with_capacity(slot_descriptions.len());
    for (index, s) in slot_descriptions.iter().enumerate() {
        let locator = Locator::new(index, lines);
        check_length(&s.translation_m, || locator.at("slots", "translation_m"))?;
        check_finite(&s.rotation_vector_rad, || {
            locator.at("slots", "rotation_vector_rad")
        })?;
        let angle_rad = stable_norm(&Vector3::from(s.rotation_vector_rad));
        if angle_rad > MAX_ROTATION_ANGLE_RAD {
            return Err(Error::RotationTooLarge {
                at: locator.at("slots", "rotation_vector_rad"),
                value: s.rotation_vector_rad,
                angle_rad,
            });
        }
        slots.push(Isometry3::from_parts(
            Translation3::from(Vector3::from(s.translation_m)),
            exp_so3(&Vector3::from(s.rotation_vector_rad)),
        ));
    }
    if module_descriptions.is_empty() {
        return Err(Error::EmptyCatalog);
    }
    let mut seen: HashMap<String, usize> = HashMap::new();
    let mut modules = Vec::with_capacity(module_descriptions.len());
    for (index, d) in module_descriptions.into_iter().enumerate() {
        let locator = Locator::new(index, lines);
        let module = validate_module(d, &locator)?;
        if let Some(&first_index) = seen.get(module.label()) {
            return Err(Error::DuplicateLabel {
                at: locator.with_label(module.label()).at("modules", "label"),
                label: module.label().to_owned(),
                first_index,
            });
        }
        seen.insert(module.label().to_owned(), index);
        modules.push(module);
    }
    Ok(Catalog {
        name,
        slots,
        slot_descriptions,
        modules,
    })
}

/// 1-based line and column of byte offset `offset` in `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before
        .rfind('\n')
        .map_or(before.len(), |nl| before.len() - nl - 1)
        + 1;
    (line, column)
}

/// The line of `table[index].field` in a TOML document (of the entry itself
/// when the field is absent).
fn toml_line(text: &str, table: &str, index: usize, field: &str) -> Option<usize> {
    use toml::de::{DeTable, DeValue};
    let root = DeTable::parse(text).ok()?;
    let DeValue::Array(entries) = root.get_ref().get(table)?.get_ref() else {
        return None;
    };
    let entry = entries.get(index)?;
    let span = match entry.get_ref() {
        DeValue::Table(t) => t.get(field).map_or_else(|| entry.span(), |v| v.span()),
        _ => entry.span(),
    };
    Some(line_column(text, span.start).0)
}
