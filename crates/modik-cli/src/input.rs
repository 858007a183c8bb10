//! Reading the user's files and named curves, with errors that name the
//! file and the problem on one line.

use std::path::Path as FsPath;

use anyhow::{Context as _, Result};
use modik_mapping::{
    Chain, FileFormat, NamedCurve, PAPER_ARM_Q_START, chain_from_json, chain_from_toml, paper_arm,
};
use modik_modular::Catalog;
use modik_path::{Path, Sampling};

use crate::cli::PathArgs;

/// The format of `file` ([`FileFormat::of`]), or an error naming the file.
fn format_of(file: &FsPath, what: &str, expected: &str) -> Result<FileFormat> {
    FileFormat::of(file).with_context(|| {
        format!(
            "{}: unknown {what} format (expected {expected})",
            file.display()
        )
    })
}

fn read_text(file: &FsPath) -> Result<String> {
    std::fs::read_to_string(file).with_context(|| format!("cannot read {}", file.display()))
}

/// Joins a multi-line parser message (TOML's error snippets) into one line:
/// the lines that quote the file (`  |`, `3 | …`, `  ^`) are dropped.
pub fn one_line(message: &str) -> String {
    let is_snippet = |line: &str| {
        let rest = line
            .trim_start()
            .trim_start_matches(|c: char| c.is_ascii_digit())
            .trim_start();
        rest.starts_with('|') || line.trim().chars().all(|c| c == '^' || c == '-')
    };
    message
        .lines()
        .map(str::trim)
        .filter(|line| !line.is_empty() && !is_snippet(line))
        .collect::<Vec<_>>()
        .join(": ")
}

/// A module catalog and where it comes from.
#[derive(Debug)]
pub struct CatalogInput {
    /// The catalog.
    pub catalog: Catalog,
    /// The file it was read from, or `built-in simple robot`.
    pub source: String,
}

/// An arm and whether it is the built-in one.
#[derive(Debug)]
pub struct ArmInput {
    /// The arm.
    pub chain: Chain,
    /// Whether it is the built-in 6-DOF arm (no file given).
    pub built_in: bool,
    /// The file it was read from, or `built-in arm`.
    pub source: String,
}

/// Where an arm's run starts (`--start` of `track` and `view`).
#[derive(Debug, Clone, PartialEq)]
pub enum ArmStart {
    /// Solved from seeds over the joint box (`modik_mapping::track_free`,
    /// SPEC §6.1).
    Free,
    /// These joint values.
    Values(Vec<f64>),
}

impl ArmInput {
    /// Where a run starts: `free` or the joint values `given`
    /// (comma-separated), else the paper's start for the built-in arm,
    /// else all zero.
    ///
    /// # Errors
    /// A value that is not a number, naming it.
    pub fn start(&self, given: Option<&str>) -> Result<ArmStart> {
        Ok(match given {
            Some("free") => ArmStart::Free,
            Some(values) => ArmStart::Values(parse_values(values, "free")?),
            None if self.built_in => ArmStart::Values(PAPER_ARM_Q_START.to_vec()),
            None => ArmStart::Values(vec![0.0; self.chain.dof()]),
        })
    }
}

/// Comma-separated joint values of `--start`, whose other choices are
/// `names`.
///
/// # Errors
/// A value that is not a number, naming it and the choices.
pub fn parse_values(text: &str, names: &str) -> Result<Vec<f64>> {
    text.split(',')
        .map(|value| {
            value.trim().parse::<f64>().map_err(|_| {
                anyhow::anyhow!(
                    "--start: '{value}' is not a number (expected {names} or comma-separated joint values)"
                )
            })
        })
        .collect()
}

/// A path and where it comes from.
#[derive(Debug)]
pub struct PathInput {
    /// The path.
    pub path: Path,
    /// A short description of its source: the file, or the named curve and
    /// its sampling.
    pub source: String,
}

/// The module catalog in `file`, or the simple robot.
///
/// # Errors
/// A message naming the file: unreadable, unknown format, malformed, or
/// invalid (no modules, bad values).
pub fn load_catalog(file: Option<&FsPath>) -> Result<CatalogInput> {
    let Some(file) = file else {
        return Ok(CatalogInput {
            catalog: Catalog::simple_robot(),
            source: "built-in simple robot".to_owned(),
        });
    };
    let format = format_of(file, "catalog", "a .toml or .json file")?;
    let text = read_text(file)?;
    let parsed = match format {
        FileFormat::Toml => Catalog::from_toml_str(&text),
        FileFormat::Json => Catalog::from_json_str(&text),
    };
    let catalog = parsed
        .map_err(|error| anyhow::anyhow!("{}: {}", file.display(), one_line(&error.to_string())))?;
    Ok(CatalogInput {
        catalog,
        source: file.display().to_string(),
    })
}

/// Which chain of an arm file: a URDF robot's between two links (`--base`,
/// `--tip`), or an assembly of a Timor module database's modules
/// (`--assembly`).
#[derive(Debug, Clone, Copy, Default)]
pub struct ArmChoice<'a> {
    /// The URDF link the chain starts at (default: the root).
    pub base: Option<&'a str>,
    /// The URDF link it ends at (default: the only leaf).
    pub tip: Option<&'a str>,
    /// The Timor assembly: module IDs base first, as
    /// [`modik_timor::Assembly::parse`] reads them.
    pub assembly: Option<&'a str>,
}

/// The arm in `file` (TOML, JSON, the chain of a `.urdf` robot between
/// `choice`'s links, or `choice`'s assembly of a Timor module database, a
/// `.json` file), or the built-in 6-DOF arm.
///
/// # Errors
/// A message naming the file, as [`load_catalog`]; `--base` or `--tip`
/// given for an arm that is not URDF, `--assembly` for a file that is not
/// a Timor module database, a database without `--assembly`.
pub fn load_arm(file: Option<&FsPath>, choice: ArmChoice<'_>) -> Result<ArmInput> {
    let is_urdf = file.is_some_and(|f| {
        f.extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
    });
    if !is_urdf && (choice.base.is_some() || choice.tip.is_some()) {
        anyhow::bail!("--base and --tip choose the chain of a .urdf arm");
    }
    let Some(file) = file else {
        if choice.assembly.is_some() {
            anyhow::bail!(
                "--assembly chooses the modules of a Timor module database (a .json arm)"
            );
        }
        return Ok(ArmInput {
            chain: paper_arm(),
            built_in: true,
            source: "built-in arm".to_owned(),
        });
    };
    let text = read_text(file)?;
    let in_file = |error: &dyn std::fmt::Display| {
        anyhow::anyhow!("{}: {}", file.display(), one_line(&error.to_string()))
    };
    if is_urdf {
        if choice.assembly.is_some() {
            anyhow::bail!(
                "--assembly chooses the modules of a Timor module database, not of a .urdf robot"
            );
        }
        let chain = modik_urdf::chain_from_urdf(&text, choice.base, choice.tip)
            .map_err(|error| in_file(&error))?;
        return Ok(ArmInput {
            chain,
            built_in: false,
            source: file.display().to_string(),
        });
    }
    let format = format_of(file, "arm", "a .toml, .json or .urdf file")?;
    if let Some(assembly) = choice.assembly {
        if format != FileFormat::Json {
            anyhow::bail!(
                "--assembly chooses the modules of a Timor module database (a .json file), not of {}",
                file.display()
            );
        }
        let db = modik_timor::Database::from_json_str(&text).map_err(|error| in_file(&error))?;
        let assembly =
            modik_timor::Assembly::parse(&db, assembly).map_err(|error| in_file(&error))?;
        let chain = assembly.chain(&db).map_err(|error| in_file(&error))?;
        return Ok(ArmInput {
            chain,
            built_in: false,
            source: format!("{} assembly {}", file.display(), assembly.label(&db)),
        });
    }
    let parsed = match format {
        FileFormat::Toml => chain_from_toml(&text),
        FileFormat::Json => chain_from_json(&text),
    };
    let chain = parsed.map_err(|error| {
        if format == FileFormat::Json && is_timor_database(&text) {
            anyhow::anyhow!(
                "{} is a Timor module database: name the arm's modules with --assembly (module IDs base first, e.g. --assembly 1-21-4-21-101)",
                file.display()
            )
        } else {
            in_file(&error)
        }
    })?;
    Ok(ArmInput {
        chain,
        built_in: false,
        source: file.display().to_string(),
    })
}

/// Whether JSON `text` has the shape of a Timor module database: an object
/// with a `modules` list.
fn is_timor_database(text: &str) -> bool {
    serde_json::from_str::<serde_json::Value>(text).is_ok_and(|value| {
        value
            .get("modules")
            .is_some_and(serde_json::Value::is_array)
    })
}

/// What a command keeps in memory per path point, for the one memory rule
/// of every command and binding ([`modik_path::check_points_fit`]).
#[derive(Debug, Clone, Copy)]
pub struct PointLimit {
    /// Runs of a chain kept in memory at once (a ranking's threads; 0 for
    /// a run whose samples are streamed out).
    pub workers: usize,
    /// The joints of each run's chain.
    pub dof: usize,
}

impl PointLimit {
    fn check(&self, what: &str, count: usize) -> Result<()> {
        modik_path::check_points_fit(count, self.workers, self.dof)
            .map_err(|error| anyhow::anyhow!("{what}: {error}"))
    }
}

/// The path the arguments name: a CSV file, or a named curve (by default
/// `default`) sampled as asked or by the curve's default, with a short
/// description of its source. A path of more points than fit in memory
/// (`limit`) is refused (a curve's before it is sampled).
///
/// # Errors
/// A message naming the file or the option and the problem.
pub fn load_path(args: &PathArgs, default: NamedCurve, limit: PointLimit) -> Result<PathInput> {
    if let Some(file) = &args.path {
        let text = read_text(file)?;
        let path = Path::read_csv(text.as_bytes())
            .map_err(|error| anyhow::anyhow!("{}: {error}", file.display()))?;
        limit.check(&file.display().to_string(), path.point_count())?;
        return Ok(PathInput {
            path,
            source: file.display().to_string(),
        });
    }
    let name = args.curve.unwrap_or(default);
    let sampling = match (args.dt, args.points) {
        (Some(dt), _) => Sampling::Step { dt },
        (None, Some(n)) => Sampling::Count { n },
        (None, None) => name.default_sampling(),
    };
    let option = match sampling {
        Sampling::Step { .. } => "--dt",
        Sampling::Count { .. } => "--points",
    };
    let curve = name.curve();
    let count = sampling
        .count(curve.domain())
        .map_err(|error| anyhow::anyhow!("{option}: {error}"))?;
    limit.check(option, count)?;
    let path = Path::from_curve(curve.as_ref(), &sampling)
        .map_err(|error| anyhow::anyhow!("{option}: {error}"))?;
    Ok(PathInput {
        path,
        source: name.describe(&sampling),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_snippets_are_dropped() {
        let message = "invalid toml chain description: TOML parse error at line 1, column 5\n  |\n1 | abc\n  |     ^\nexpected `.`, `=`\n";
        assert_eq!(
            one_line(message),
            "invalid toml chain description: TOML parse error at line 1, column 5: expected `.`, `=`"
        );
    }
}
