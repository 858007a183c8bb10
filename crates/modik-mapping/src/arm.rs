//! Arms as data: the built-in arm of SPEC §6 and chain files.

use std::f64::consts::{FRAC_PI_3, PI};

use modik_geometry::{Chain, ChainDescription, ChainElement};
use modik_path::{CurvedSinusoid, Interval};
use nalgebra::Point3;

use crate::error::{Error, Result};

/// Link lengths `l1..l6` of the SPEC §6 arm, m.
pub const PAPER_ARM_LINK_LENGTHS_M: [f64; 6] = [0.3, 0.4, 0.35, 0.1, 0.1, 0.05];

/// The start configuration of the SPEC §6 arm on its task path: its tool is
/// 3.5e-17 m from `p(π/3)` (rad).
pub const PAPER_ARM_Q_START: [f64; 6] = [
    -0.16309220546798286,
    -0.8333810642322799,
    1.400736696022473,
    0.4710184290252822,
    -0.30624685486198555,
    0.2785735358134751,
];

/// Joints of the SPEC §6 arm that turn about their local z axis (q2, q3,
/// q5): the angle sum `A = δ2 + δ3 + δ5` of eq 28. Paper: Eq. (28).
pub const PAPER_ARM_Z_JOINTS: [usize; 3] = [1, 2, 4];

/// Joints of the SPEC §6 arm that turn about their local y axis (q1, q4,
/// q6): the angle sum `B = δ1 + δ4 + δ6` of eq 28. Paper: Eq. (28).
pub const PAPER_ARM_Y_JOINTS: [usize; 3] = [0, 3, 5];

/// The SPEC §6 arm as a chain description:
///
/// ```text
/// T(q) = R_y(q1) T_z(l1) R_z(q2) T_x(l2) R_z(q3) T_x(l3) R_y(q4) T_x(l4) R_z(q5) T_x(l5) R_y(q6) T_x(l6)
/// ```
///
/// without joint limits. At `q = 0` the tool is at (1.0, 0, 0.3) m.
/// Paper: Eq. (36), Fig. 3 (SPEC §6 fixes the lengths).
pub fn paper_arm_description() -> ChainDescription {
    const Y: [f64; 3] = [0.0, 1.0, 0.0];
    const Z: [f64; 3] = [0.0, 0.0, 1.0];
    let [l1, l2, l3, l4, l5, l6] = PAPER_ARM_LINK_LENGTHS_M;
    let joint = |name: &str, axis: [f64; 3]| ChainElement::Revolute {
        name: name.to_owned(),
        axis,
        limits_rad: None,
    };
    let fixed = |translation_m: [f64; 3]| ChainElement::Fixed {
        translation_m,
        rotation_vector_rad: [0.0; 3],
    };
    ChainDescription {
        elements: vec![
            joint("q1", Y),
            fixed([0.0, 0.0, l1]),
            joint("q2", Z),
            fixed([l2, 0.0, 0.0]),
            joint("q3", Z),
            fixed([l3, 0.0, 0.0]),
            joint("q4", Y),
            fixed([l4, 0.0, 0.0]),
            joint("q5", Z),
            fixed([l5, 0.0, 0.0]),
            joint("q6", Y),
            fixed([l6, 0.0, 0.0]),
        ],
    }
}

/// The SPEC §6 arm (see [`paper_arm_description`]).
pub fn paper_arm() -> Chain {
    // Every number of the description is a finite literal and every axis a
    // unit vector, so the conversion's checks cannot fail.
    Chain::try_from(paper_arm_description()).expect("the built-in arm is a valid chain")
}

/// The arm's task path of SPEC §6: the curved sinusoid scaled and offset,
/// `p(t) = C + S·(cos t, sin t, sin 15t)`, S = 0.25 m, C = (0.6, −0.25, 0.3) m,
/// `π/3 ≤ t ≤ 2π/3`. Paper: Eq. (53).
pub fn paper_arm_task_curve() -> CurvedSinusoid {
    CurvedSinusoid {
        centre: Point3::new(0.6, -0.25, 0.3),
        scale_m: 0.25,
        z_frequency: 15.0,
        t_range: Interval::new(FRAC_PI_3, 2.0 * PI / 3.0),
    }
}

/// Reads a chain from TOML (the [`ChainDescription`] format).
///
/// # Errors
/// [`Error::Parse`] with the parser's message, which also names a
/// non-finite number, a zero axis or empty limits.
pub fn chain_from_toml(text: &str) -> Result<Chain> {
    toml::from_str(text).map_err(|e| Error::Parse {
        format: "toml",
        message: e.to_string(),
    })
}

/// Reads a chain from JSON (the [`ChainDescription`] format).
///
/// # Errors
/// As [`chain_from_toml`].
pub fn chain_from_json(text: &str) -> Result<Chain> {
    serde_json::from_str(text).map_err(|e| Error::Parse {
        format: "json",
        message: e.to_string(),
    })
}

/// The format of a description file by its extension: a chain file here,
/// and modik's command line reads its module catalogs by the same rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FileFormat {
    /// TOML (`.toml`).
    Toml,
    /// JSON (`.json`).
    Json,
}

impl FileFormat {
    /// The format of `path`: `.toml` or `.json`, in any case; `None` for
    /// another extension or none.
    pub fn of(path: &std::path::Path) -> Option<Self> {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("toml") => Some(Self::Toml),
            Some(e) if e.eq_ignore_ascii_case("json") => Some(Self::Json),
            _ => None,
        }
    }
}

/// Reads a chain file, TOML or JSON by its extension ([`FileFormat::of`]).
///
/// # Errors
/// [`Error::Io`], [`Error::UnknownFormat`] and those of [`chain_from_toml`].
pub fn load_chain(path: &std::path::Path) -> Result<Chain> {
    let shown = path.display().to_string();
    let parse = match FileFormat::of(path) {
        Some(FileFormat::Toml) => chain_from_toml,
        Some(FileFormat::Json) => chain_from_json,
        None => return Err(Error::UnknownFormat { path: shown }),
    };
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: shown,
        message: e.to_string(),
    })?;
    parse(&text)
}
