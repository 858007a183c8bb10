//! `modik.Arm`: a serial chain, with forward kinematics and its Jacobian.

use std::path::PathBuf;

use modik_geometry::ChainDescription;
use modik_mapping::{Chain, PAPER_ARM_Q_START, chain_from_json, chain_from_toml, load_chain};
use numpy::{PyArray2, ToPyArray};
use pyo3::prelude::*;

use crate::values::{Vector, value_error, values};

/// A serial chain of revolute and prismatic joints (a modik arm file), read
/// from TOML or JSON text, a file, or the built-in 6-DOF arm.
#[pyclass(module = "modik._modik", frozen)]
pub struct Arm {
    /// The chain.
    pub chain: Chain,
    /// Where tracking starts by default: the built-in arm's start of
    /// SPEC §6, zeros for another arm.
    pub q_start: Vec<f64>,
}

impl Arm {
    /// An arm starting at zeros.
    pub fn new(chain: Chain) -> Self {
        let q_start = vec![0.0; chain.dof()];
        Self { chain, q_start }
    }

    /// `q` as joint values of this arm: one finite value per joint.
    pub fn joint_values(&self, q: &Vector<'_>, what: &str) -> PyResult<Vec<f64>> {
        let q = values(q, what)?;
        if q.len() != self.chain.dof() {
            return Err(value_error(format!(
                "{what} has {} values; the arm has {} joints",
                q.len(),
                self.chain.dof()
            )));
        }
        Ok(q)
    }
}

#[pymethods]
impl Arm {
    /// Reads an arm from TOML text (the format `modik catalog arm` prints).
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        Ok(Self::new(chain_from_toml(text).map_err(value_error)?))
    }

    /// Reads an arm from JSON text.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        Ok(Self::new(chain_from_json(text).map_err(value_error)?))
    }

    /// Reads the serial chain of a URDF robot from link `base` (default:
    /// the root) to link `tip` (default: the only leaf).
    #[staticmethod]
    #[pyo3(signature = (text, base = None, tip = None))]
    fn from_urdf(text: &str, base: Option<&str>, tip: Option<&str>) -> PyResult<Self> {
        let chain = modik_urdf::chain_from_urdf(text, base, tip).map_err(value_error)?;
        Ok(Self::new(chain))
    }

    /// Reads an arm file: TOML or JSON by its extension, or the chain of a
    /// `.urdf` robot between `base` and `tip`.
    #[staticmethod]
    #[pyo3(signature = (path, base = None, tip = None))]
    fn from_file(path: PathBuf, base: Option<&str>, tip: Option<&str>) -> PyResult<Self> {
        let shown = path.display().to_string();
        let is_urdf = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("urdf"));
        if !is_urdf {
            if base.is_some() || tip.is_some() {
                return Err(value_error("base and tip choose the chain of a .urdf arm"));
            }
            let chain = load_chain(&path).map_err(|e| value_error(format!("{shown}: {e}")))?;
            return Ok(Self::new(chain));
        }
        let text = std::fs::read_to_string(&path)
            .map_err(|e| value_error(format!("cannot read {shown}: {e}")))?;
        let chain = modik_urdf::chain_from_urdf(&text, base, tip)
            .map_err(|e| value_error(format!("{shown}: {e}")))?;
        Ok(Self::new(chain))
    }

    /// The arm `assembly` of the Timor module database in file `path`
    /// (`modules.json`): module IDs base first, joined by `-` as Timor's
    /// labels are (`1-21-4-21-5-23-101`), or by `,` for IDs that hold a
    /// `-`. Its base frame is Timor's world frame, its tool the last free
    /// connector.
    #[staticmethod]
    fn from_timor(path: PathBuf, assembly: &str) -> PyResult<Self> {
        let shown = path.display().to_string();
        let in_file = |e: modik_timor::Error| value_error(format!("{shown}: {e}"));
        let db = modik_timor::Database::from_path(&path).map_err(value_error)?;
        let assembly = modik_timor::Assembly::parse(&db, assembly).map_err(in_file)?;
        let chain = assembly.chain(&db).map_err(in_file)?;
        Ok(Self::new(chain))
    }

    /// A built-in arm: `arm`, the 6-DOF arm of SPEC §6, which starts at its
    /// own `q_start`.
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        match name {
            "arm" => Ok(Self {
                chain: modik_mapping::paper_arm(),
                q_start: PAPER_ARM_Q_START.to_vec(),
            }),
            _ => Err(value_error(format!(
                "unknown built-in arm '{name}' (expected arm)"
            ))),
        }
    }

    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// The joints' names, from the base.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.chain.joints().iter().map(|j| j.name.clone()).collect()
    }

    /// The joints' kinds, `revolute` or `prismatic`, from the base.
    #[getter]
    fn joint_kinds(&self) -> Vec<&'static str> {
        self.chain.joints().iter().map(|j| j.kind.name()).collect()
    }

    /// Where tracking starts unless told: the built-in arm's start of
    /// SPEC §6, zeros for another arm.
    #[getter]
    fn q_start(&self) -> Vec<f64> {
        self.q_start.clone()
    }

    /// Forward kinematics: the tool pose `base_from_tool` at `q` as a 4×4
    /// homogeneous matrix (m). Paper: Eq. (50) is one instance (SPEC §3).
    fn fk<'py>(&self, py: Python<'py>, q: Vector<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.joint_values(&q, "q")?;
        Ok(self
            .chain
            .forward_kinematics(&q)
            .to_homogeneous()
            .to_pyarray(py))
    }

    /// The geometric Jacobian of the tool origin at `q`, 6 × dof: rows 0–2
    /// the tool's angular velocity, rows 3–5 its origin's velocity, both in
    /// the base frame (rows 3–5 are the position Jacobian `J_c` of SPEC §6).
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.joint_values(&q, "q")?;
        Ok(self.chain.jacobian(&q).to_pyarray(py))
    }

    /// The arm as JSON text (an arm file).
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&ChainDescription::from(self.chain.clone())).map_err(value_error)
    }

    fn __repr__(&self) -> String {
        format!(
            "Arm({} joints: {})",
            self.chain.dof(),
            self.joint_names().join(", ")
        )
    }
}
