//! `modik catalog`: the built-in catalogs and arm as files to copy and edit.

use std::io::Write as _;

use anyhow::{Context as _, Result};
use modik_mapping::paper_arm_description;
use modik_modular::Catalog;

use crate::atomic::write_atomically;
use crate::cli::{BuiltIn, CatalogArgs, FormatName};

/// Runs `modik catalog`.
///
/// # Errors
/// When the output cannot be written.
pub fn run(args: &CatalogArgs) -> Result<()> {
    let text = match args.name {
        None => listing(),
        Some(name) => file_text(name, args.format)?,
    };
    match &args.out {
        Some(file) => write_atomically(file, text.as_bytes()),
        None => std::io::stdout()
            .lock()
            .write_all(text.as_bytes())
            .context("cannot write to standard output"),
    }
}

fn listing() -> String {
    [
        "Built-in files (print one with `modik catalog NAME > FILE.toml`):",
        "  simple-robot       the paper's simple robot (Fig. 2): prismatic x, y, z and the 2-DOF rotary joint",
        "  three-stage-robot  the paper's three-stage robot (Table 1, Fig. 5)",
        "  arm                the 6-DOF arm that `modik track` uses by default",
        "",
    ]
    .join("\n")
}

/// The built-in `name` in `format`, with a comment saying how to use it
/// (TOML only: JSON has no comments).
pub fn file_text(name: BuiltIn, format: FormatName) -> Result<String> {
    let (usage, value) = match name {
        BuiltIn::SimpleRobot => (
            "a module catalog: rank it with `modik rank FILE`",
            serde_json::to_value(Catalog::simple_robot().description())?,
        ),
        BuiltIn::ThreeStageRobot => (
            "a module catalog: rank it with `modik rank FILE`",
            serde_json::to_value(Catalog::three_stage_robot().description())?,
        ),
        BuiltIn::Arm => (
            "an arm: track a path with `modik track FILE`",
            serde_json::to_value(paper_arm_description())?,
        ),
    };
    Ok(match format {
        FormatName::Json => {
            let mut text = serde_json::to_string_pretty(&value)?;
            text.push('\n');
            text
        }
        FormatName::Toml => {
            let body = toml::to_string(&value).context("cannot write the file as toml")?;
            format!("# modik: {usage}.\n# Units: m, rad, kg, kg m^2.\n\n{body}")
        }
    })
}
