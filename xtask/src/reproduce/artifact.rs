//! What an artifact is and what its run function returns.

use serde::Serialize;
use serde_json::{Map, Value};

use super::table::Table;
use super::verdict::SummaryRow;
use modik_plot::Plot;

/// One figure or table of the paper, reproduced by one module in
/// `artifacts/`.
#[derive(Debug, Clone, Copy)]
pub struct Artifact {
    /// Folder name and command-line id (`fig4`).
    pub id: &'static str,
    /// One-line description.
    pub title: &'static str,
    /// The paper item it reproduces (`Fig. 4`, `Table 3`).
    pub paper_item: &'static str,
    /// Computes the artifact: sets parameters, calls the library crates and
    /// returns rows, plots and summary numbers. Writes nothing itself.
    pub run: fn(&Context) -> anyhow::Result<Output>,
}

/// What a run function may depend on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Context {
    /// The smaller CI variant (`--quick`): fewer sweep points, but numbers
    /// compared with the paper are still computed where cheap.
    pub quick: bool,
}

/// Everything an artifact produces; the runner writes it to disk.
#[derive(Debug, Clone, Default)]
pub struct Output {
    /// Parameters recorded in `meta.json`.
    pub parameters: Map<String, Value>,
    /// Tables, one CSV each.
    pub tables: Vec<Table>,
    /// Figures, one SVG each.
    pub plots: Vec<Plot>,
    /// Summary rows, one per number (paper or extra).
    pub summary: Vec<SummaryRow>,
}

impl Output {
    /// Records a parameter for `meta.json` (name with its unit suffix).
    ///
    /// # Panics
    ///
    /// If the value cannot be represented as JSON (a map with non-string
    /// keys): a programming error in the artifact module.
    #[track_caller]
    pub fn parameter(&mut self, name: &str, value: impl Serialize) {
        let value = serde_json::to_value(value)
            .unwrap_or_else(|error| panic!("parameter `{name}` is not JSON: {error}"));
        self.parameters.insert(name.to_owned(), value);
    }
}
