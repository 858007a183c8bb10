//! `modik.Catalog`: a pool of modules.

use std::path::PathBuf;

use modik_mapping::FileFormat;
use modik_modular::Catalog as Pool;
use pyo3::prelude::*;
use pyo3::types::PyType;

use crate::values::value_error;

/// A pool of robot modules (a modik catalog), read from TOML or JSON text,
/// a file, or a built-in name.
#[pyclass(module = "modik._modik", frozen)]
pub struct Catalog {
    /// The pool.
    pub pool: Pool,
    /// Where it was read from, as documents name it.
    pub source: String,
}

impl Catalog {
    /// The configuration `label` of the pool.
    pub(crate) fn configuration(&self, label: &str) -> PyResult<modik_modular::Configuration> {
        modik_modular::Configuration::parse(&self.pool, label)
            .map_err(|e| value_error(format!("configuration {label}: {e}")))
    }
}

#[pymethods]
impl Catalog {
    /// Reads a catalog from TOML text (the format `modik catalog` prints).
    #[staticmethod]
    #[pyo3(signature = (text, source = "toml text"))]
    fn from_toml(text: &str, source: &str) -> PyResult<Self> {
        Ok(Self {
            pool: Pool::from_toml_str(text).map_err(value_error)?,
            source: source.to_owned(),
        })
    }

    /// Reads a catalog from JSON text.
    #[staticmethod]
    #[pyo3(signature = (text, source = "json text"))]
    fn from_json(text: &str, source: &str) -> PyResult<Self> {
        Ok(Self {
            pool: Pool::from_json_str(text).map_err(value_error)?,
            source: source.to_owned(),
        })
    }

    /// Reads a catalog file, TOML or JSON by its extension.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(&path)
            .map_err(|e| value_error(format!("cannot read {shown}: {e}")))?;
        let pool = match FileFormat::of(&path) {
            Some(FileFormat::Toml) => Pool::from_toml_str(&text),
            Some(FileFormat::Json) => Pool::from_json_str(&text),
            None => {
                return Err(value_error(format!(
                    "{shown}: unknown catalog format (expected a .toml or .json file)"
                )));
            }
        }
        .map_err(|e| value_error(format!("{shown}: {e}")))?;
        Ok(Self {
            pool,
            source: shown,
        })
    }

    /// A built-in catalog: `simple-robot` (the paper's Fig. 2) or
    /// `three-stage-robot` (its Table 1).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        let (pool, source) = match name {
            "simple-robot" => (Pool::simple_robot(), "built-in simple robot"),
            "three-stage-robot" => (Pool::three_stage_robot(), "built-in three-stage robot"),
            _ => {
                return Err(value_error(format!(
                    "unknown built-in catalog '{name}' (expected simple-robot or three-stage-robot)"
                )));
            }
        };
        Ok(Self {
            pool,
            source: source.to_owned(),
        })
    }

    /// The catalog's name.
    #[getter]
    fn name(&self) -> &str {
        self.pool.name()
    }

    /// Where the catalog was read from.
    #[getter]
    fn source(&self) -> &str {
        &self.source
    }

    /// The modules' labels, in catalog order.
    #[getter]
    fn labels(&self) -> Vec<String> {
        self.pool
            .modules()
            .iter()
            .map(|m| m.label().to_owned())
            .collect()
    }

    fn __len__(&self) -> usize {
        self.pool.len()
    }

    /// Configuration `label` (its modules' labels in order, e.g. `1234` or
    /// `1-2-3`) compiled into an arm: its chain's forward kinematics and
    /// Jacobian are the configuration's (SPEC §3).
    fn arm(&self, label: &str) -> PyResult<crate::arm::Arm> {
        let configuration = self.configuration(label)?;
        let robot =
            modik_modular::ModularRobot::new(&self.pool, &configuration).map_err(value_error)?;
        Ok(crate::arm::Arm::new(robot.chain().clone()))
    }

    /// Configuration `label` as URDF text at q = 0: a link per module with
    /// its inertial, a joint per degree of freedom named as modik names it
    /// (`1.d_x`, `4.theta_z`, …), fixed joints for slots and end-effector
    /// offsets, a `tool` link at the end.
    fn to_urdf(&self, label: &str) -> PyResult<String> {
        let configuration = self.configuration(label)?;
        modik_urdf::export_string(&self.pool, &configuration).map_err(value_error)
    }

    /// Every configuration's label, in enumeration order (shorter first).
    /// Refuses (`ValueError`) pools of more than `max_configurations`
    /// (default 1e8) configurations, as `rank` does.
    #[pyo3(signature = (*, max_configurations = None))]
    fn configurations(&self, max_configurations: Option<u64>) -> PyResult<Vec<String>> {
        crate::rank::check_pool_size(self, max_configurations)?;
        Ok(modik_modular::Configurations::new(self.pool.len())
            .map(|c| c.label(&self.pool, modik_modular::LabelStyle::Compact))
            .collect())
    }

    /// The catalog as TOML text.
    fn to_toml(&self) -> PyResult<String> {
        toml::to_string(&self.pool.description()).map_err(value_error)
    }

    /// The catalog as JSON text.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.pool.description()).map_err(value_error)
    }

    fn __repr__(&self) -> String {
        format!(
            "Catalog({:?}, {} modules, from {})",
            self.pool.name(),
            self.pool.len(),
            self.source
        )
    }

    /// Pickling (for process pools and Ray): the catalog as JSON and its
    /// source.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String, String))> {
        let restore = slf.get_type().getattr("_restore")?;
        let this = slf.get();
        Ok((restore, (this.to_json()?, this.source.clone())))
    }

    /// Unpickling: the inverse of `__reduce__`.
    #[classmethod]
    fn _restore(_cls: &Bound<'_, PyType>, json: &str, source: &str) -> PyResult<Self> {
        Self::from_json(json, source)
    }
}
