//! `modik catalog`: the built-in catalogs and arm as files to copy and edit.

use anyhow::{Context as _, Result};
use modik_mapping::paper_arm_description;
use modik_modular::{Catalog, Format};

use crate::atomic::write_atomically;
use crate::cli::{BuiltIn, CatalogArgs};
use crate::output::write_stdout;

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
        None => write_stdout(text.as_bytes()),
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
pub fn file_text(name: BuiltIn, format: Format) -> Result<String> {
    match name {
        BuiltIn::SimpleRobot => {
            render(&Catalog::simple_robot().description(), CATALOG_HELP, format)
        }
        BuiltIn::ThreeStageRobot => render(
            &Catalog::three_stage_robot().description(),
            CATALOG_HELP,
            format,
        ),
        BuiltIn::Arm => render(&paper_arm_description(), ARM_HELP, format),
    }
}

const CATALOG_HELP: &str = "\
# A modik module catalog: rank it with `modik rank THIS_FILE`.
# Units: m, rad, kg, kg m^2. Each [[modules]] entry is one module:
#   label             unique, no spaces, dashes, commas or parentheses
#   kind              prismatic | revolute | rotary_zx (R_z then local R_x, no axes)
#   axes              one local axis per degree of freedom
#   ranges            [lower, upper] per degree of freedom; omit for unlimited
#   mass_kg, inertia_kg_m2 (about the centre of mass), centre_of_mass_m
#   end_effector_m    where the next module (or the tool) attaches
# [[slots]] (optional) place the module at each position: translation_m,
# rotation_vector_rad; positions without a slot use the identity.
";

const ARM_HELP: &str = "\
# A modik arm: track a path with `modik track THIS_FILE`.
# Units: m, rad. [[elements]] in order from the base, each one of
#   type = \"fixed\"      translation_m, rotation_vector_rad
#   type = \"revolute\"   name, axis, optional limits_rad = [lower, upper]
#   type = \"prismatic\"  name, axis, optional limits_m = [lower, upper]
";

fn render(value: &impl serde::Serialize, help: &str, format: Format) -> Result<String> {
    Ok(match format {
        Format::Json => {
            let mut text = serde_json::to_string_pretty(value)?;
            text.push('\n');
            text
        }
        Format::Toml => {
            let body = toml::to_string(value).context("cannot write the file as toml")?;
            format!("{help}\n{body}")
        }
    })
}
