//! The command line, as clap derives it.

use std::path::PathBuf;

use std::marker::PhantomData;
use std::str::FromStr;

use clap::builder::{PossibleValue, TypedValueParser};
use clap::{Args, Parser, Subcommand, ValueEnum};
use modik_mapping::{LimitPolicy, NamedCurve, StepSolver, TrackingMode};
use modik_modular::{Format, JointStart, Placement};
use modik_search::{FollowMethod, Shard, SortKey, Verify};

/// Rank configurations of a modular robot on a path, track a path with an
/// arm, and print the built-in catalogs.
#[derive(Debug, Parser)]
#[command(name = "modik", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Evaluate every configuration of a module catalog on a path and rank
    /// them (with no files: the paper's simple robot on the curved sinusoid).
    Rank(RankArgs),
    /// Track a path with an arm: the joint trajectory and per-sample
    /// diagnostics as CSV (with no files: the built-in 6-DOF arm on its task
    /// path).
    Track(TrackArgs),
    /// Print a built-in catalog or arm as a file to copy and edit (with no
    /// name: list them).
    Catalog(CatalogArgs),
    /// Join the parts of a ranking split with `rank --shard I/N` into the
    /// ranking one `rank` gives, and verify its best by the exact tracker.
    Merge(MergeArgs),
    /// Write a configuration of a catalog as URDF (at q = 0), and optionally
    /// its joint trajectory along a path, for RViz, Pinocchio,
    /// roboticstoolbox or MoveIt.
    Export(ExportArgs),
    /// Write a self-contained 3-D HTML page of a configuration of a catalog
    /// (with `--configuration`) or of an arm following the path: orbit,
    /// play and scrub it in any browser, offline.
    View(ViewArgs),
}

/// Arguments of `modik view`.
#[derive(Debug, Args)]
pub struct ViewArgs {
    /// With `--configuration`: a module catalog, TOML or JSON (default: the
    /// simple robot). Without: an arm, TOML, JSON, URDF or a Timor module
    /// database with `--assembly` (default: the built-in 6-DOF arm).
    #[arg(value_name = "CATALOG|ARM")]
    pub file: Option<PathBuf>,
    /// The configuration to draw, by its modules' labels in order, e.g.
    /// `1234` or `1-2-3`; it is evaluated as `rank` evaluates it and drawn
    /// along the exact tracker's run.
    #[arg(long, value_name = "LABEL")]
    pub configuration: Option<String>,
    #[command(flatten)]
    pub path: PathArgs,
    /// Where to write the page.
    #[arg(long, short, value_name = "FILE")]
    pub out: PathBuf,
    /// How the configuration is screened (as `rank --method`).
    #[arg(
        long,
        default_value = "auto",
        value_parser = choice::<FollowMethod>(FollowMethod::ALL.map(|method| method.name())),
        requires = "configuration"
    )]
    pub method: FollowMethod,
    /// Where the path lies and which point of the robot follows it (as
    /// `rank --placement`).
    #[arg(
        long,
        default_value = "absolute",
        value_parser = choice::<Placement>(Placement::ALL.map(Placement::name)),
        requires = "configuration"
    )]
    pub placement: Placement,
    /// Where joints start: `free`, `lower` or `middle` of their ranges (a
    /// configuration; default free, as `rank`), or values, comma-separated
    /// (rad or m); an arm takes `free` or values, by default `track`'s.
    #[arg(long, value_name = "START", allow_hyphen_values = true)]
    pub start: Option<String>,
    /// The URDF link an arm's chain starts at (default: the root link).
    #[arg(long, value_name = "LINK", conflicts_with = "configuration")]
    pub base: Option<String>,
    /// The URDF link an arm's chain ends at (default: the only leaf).
    #[arg(long, value_name = "LINK", conflicts_with = "configuration")]
    pub tip: Option<String>,
    /// For a Timor module database (`modules.json`) as the arm: its
    /// modules, by ID base first, joined by `-` (e.g. `1-21-4-21-101`) or,
    /// for IDs that hold a `-`, by `,`.
    #[arg(long, value_name = "IDS", conflicts_with = "configuration")]
    pub assembly: Option<String>,
}

/// Arguments of `modik export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// A module catalog, TOML or JSON (default: the simple robot).
    #[arg(value_name = "CATALOG")]
    pub catalog: Option<PathBuf>,
    /// The configuration, by its modules' labels in order, e.g. `1234` or
    /// `1-2-3` (without dashes: the one module of that label, if there is
    /// one, else one module per character).
    #[arg(long, value_name = "LABEL")]
    pub configuration: String,
    /// Where to write the URDF.
    #[arg(long, value_name = "FILE")]
    pub urdf: PathBuf,
    /// Also write the configuration's joint trajectory along the path (the
    /// exact tracker, ranges enforced) as CSV, one column per URDF joint
    /// (the path options are read only with it). Written together with
    /// the URDF: both files or neither.
    #[arg(long, value_name = "FILE")]
    pub trajectory: Option<PathBuf>,
    #[command(flatten)]
    pub path: PathArgs,
}

/// Where the path comes from.
#[derive(Debug, Args)]
pub struct PathArgs {
    /// A CSV file of points, `x,y,z` or `t,x,y,z` per line (m), header
    /// optional.
    #[arg(long, value_name = "FILE", conflicts_with = "curve")]
    pub path: Option<PathBuf>,
    /// A named curve instead of a file: `curved-sinusoid` `(cos t, sin t,
    /// sin 15t)`, π/3 ≤ t ≤ 2π/3 (paper eq 53; default dt 0.001), `circle`
    /// `(cos t, sin t, 0)`, 0 ≤ t < 2π (eq 49; default dt 0.1),
    /// `planar-sinusoid` `z = 0.01 sin(2π x / 0.5)` in the x–z plane from
    /// the origin over 1 m of x (eqs 51–52; default 100 points), or
    /// `arm-sinusoid` `(0.6, −0.25, 0.3) + 0.25 (cos t, sin t, sin 15t)` m
    /// (SPEC §6; default dt 0.001).
    #[arg(long, value_name = "NAME", value_parser = choice::<NamedCurve>(NamedCurve::ALL.map(NamedCurve::name)))]
    pub curve: Option<NamedCurve>,
    /// Sample the curve every DT (its parameter's unit), end excluded.
    #[arg(
        long,
        value_name = "DT",
        allow_negative_numbers = true,
        conflicts_with_all = ["points", "path"]
    )]
    pub dt: Option<f64>,
    /// Sample the curve at N evenly spaced parameters, both ends included.
    #[arg(long, value_name = "N", conflicts_with = "path")]
    pub points: Option<usize>,
}

impl PathArgs {
    /// The first path option given, as the command line spells it.
    pub fn given(&self) -> Option<&'static str> {
        [
            ("--path", self.path.is_some()),
            ("--curve", self.curve.is_some()),
            ("--dt", self.dt.is_some()),
            ("--points", self.points.is_some()),
        ]
        .into_iter()
        .find_map(|(option, given)| given.then_some(option))
    }
}

/// Arguments of `modik rank`.
#[derive(Debug, Args)]
pub struct RankArgs {
    /// A module catalog, TOML or JSON (default: the simple robot).
    #[arg(value_name = "CATALOG")]
    pub catalog: Option<PathBuf>,
    #[command(flatten)]
    pub path: PathArgs,
    /// Keep the best K configurations, K ≥ 1 (default: all).
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u64).range(1..))]
    pub top: Option<u64>,
    /// What to rank by, smallest first: `feasible` puts the configurations
    /// that follow the path first, by cost, then the rest by their largest
    /// error.
    #[arg(long, value_name = "KEY", default_value = "feasible", value_parser = choice::<SortKey>(SortKey::ALL.map(SortKey::name)))]
    pub sort_by: SortKey,
    /// A configuration follows the path when every point is within this
    /// distance, m.
    #[arg(long, value_name = "M", default_value_t = modik_search::FOLLOW_TOL_M, allow_negative_numbers = true)]
    pub tolerance: f64,
    /// Also write the ranking as JSON (schema: docs/search-json.md).
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Also write the ranking as CSV, one row per configuration.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// How configurations are screened: `auto` takes per configuration
    /// the cheapest method whose step model covers all its joints
    /// (simple-ik, else planar on planar paths, else track); `simple-ik`
    /// (the simple robot's inverse kinematics by subproblem 2, SPEC §4) and
    /// `planar` (rotations from the path-based map, translation from the
    /// prismatic modules; planar paths only, SPEC §5) where they apply,
    /// track elsewhere; `track` the exact tracker for every configuration.
    #[arg(long, default_value = "auto", value_parser = choice::<FollowMethod>(FollowMethod::ALL.map(|method| method.name())))]
    pub method: FollowMethod,
    /// Which configurations the exact tracker verifies: `all` (the
    /// ranking is then by the tracker's numbers), or only the best K by the
    /// screen, or `none` (faster; a configuration whose screen misses the
    /// path may then be ranked below where it belongs).
    #[arg(long, value_name = "K", default_value = "all", value_parser = parse_verify)]
    pub verify: Verify,
    /// Where the path lies and which point of the robot follows it:
    /// `absolute` (the path in the base frame, the tool at the end of the
    /// chain), `path-at-tool` (the path moved so that it starts at the
    /// tool; the paper's Table 3) or `tool-at-path` (the tool is the point
    /// on the path's start, fixed to the last module; the paper's simple
    /// robot, Table 4).
    #[arg(long, default_value = "absolute", value_parser = choice::<Placement>(Placement::ALL.map(Placement::name)))]
    pub placement: Placement,
    /// Where joints start: `free` (not pinned: the exact tracker solves the
    /// first point from seeds over the joint ranges and tracks from up to 6
    /// of the solutions, SPEC §6.1; the other methods and the placement
    /// start at the middle), `lower` or `middle` of each range (0 when
    /// unlimited).
    #[arg(long, default_value = "free", value_parser = choice::<JointStart>(JointStart::ALL.iter().filter_map(JointStart::name)))]
    pub start: JointStart,
    /// Weight of the actuation term of the cost.
    #[arg(
        long,
        value_name = "W",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub weight_actuation: f64,
    /// Weight of the inertia term of the cost.
    #[arg(
        long,
        value_name = "W",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub weight_inertia: f64,
    /// Weight of the path-error term of the cost.
    #[arg(
        long,
        value_name = "W",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub weight_error: f64,
    /// Evaluate every configuration, even provably identical ones.
    #[arg(long)]
    pub no_dedup: bool,
    /// Worker threads (default: one per core).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// No progress on stderr.
    #[arg(long, short)]
    pub quiet: bool,
    /// Rank only part I of N of the configurations (I from 0) and write it
    /// to `--json` for `modik merge`.
    #[arg(long, value_name = "I/N", value_parser = parse_shard, requires = "json", conflicts_with = "csv")]
    pub shard: Option<Shard>,
    /// Rank up to N configurations (default 100000000) and at any estimated
    /// time (default: refuse an estimate over an hour).
    #[arg(long, value_name = "N")]
    pub max_configurations: Option<u64>,
    /// Also draw the ranking as SVG: the best configurations' weighted cost
    /// terms as bars, and the path with the best three's followed paths.
    #[arg(long, value_name = "FILE", conflicts_with = "shard")]
    pub plot: Option<PathBuf>,
    /// Also write the best configuration's 3-D page as HTML (as `modik
    /// view` writes it with the same options).
    #[arg(long, value_name = "FILE", conflicts_with = "shard")]
    pub view: Option<PathBuf>,
}

/// Arguments of `modik merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The parts: the `--json` files of `rank --shard I/N` for every I.
    #[arg(value_name = "PART", required = true)]
    pub parts: Vec<PathBuf>,
    /// Keep the best K, K ≥ 1, at most the parts' own `--top` (default:
    /// the parts').
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u64).range(1..))]
    pub top: Option<u64>,
    /// Also write the ranking as JSON (schema: docs/search-json.md).
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Also write the ranking as CSV, one row per configuration.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Worker threads of the verification (default: one per core).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
}

/// Arguments of `modik track`.
#[derive(Debug, Args)]
pub struct TrackArgs {
    /// An arm: TOML or JSON (as `modik catalog arm` prints), a URDF
    /// robot's serial chain (`.urdf`), or an assembly of a Timor module
    /// database (`modules.json` with `--assembly`; default: the built-in
    /// 6-DOF arm).
    #[arg(value_name = "ARM")]
    pub arm: Option<PathBuf>,
    /// The URDF link the chain starts at (default: the root link).
    #[arg(long, value_name = "LINK")]
    pub base: Option<String>,
    /// The URDF link the chain ends at, its tool (default: the only leaf).
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// For a Timor module database as the arm: its modules, by ID base
    /// first, joined by `-` (e.g. `1-21-4-21-101`) or, for IDs that hold a
    /// `-`, by `,`.
    #[arg(long, value_name = "IDS")]
    pub assembly: Option<String>,
    #[command(flatten)]
    pub path: PathArgs,
    /// How each sample is reached (default: newton): `newton` (Newton's
    /// method to 1e-9 m at every sample, the reference), `closed-loop` (one
    /// damped step per sample with error feedback, λ = 1e-4 m) or
    /// `open-loop` (one damped step per sample with the path's own
    /// increments).
    #[arg(long, value_parser = choice::<TrackingMode>(TrackingMode::ALL.map(TrackingMode::name)))]
    pub mode: Option<TrackingMode>,
    /// Where joints start: values, comma-separated (rad or m; default: the
    /// paper's start for the built-in arm on its task path, else all zero),
    /// or `free`: the first sample solved from seeds over the joint box and
    /// the path tracked from each distinct solution until a run follows it
    /// (SPEC §6.1).
    #[arg(long, value_name = "START", allow_hyphen_values = true)]
    pub start: Option<String>,
    /// Write the CSV here instead of standard output.
    #[arg(long, short, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// The paper's pipeline instead of tracking the path directly: this
    /// configuration (e.g. `(1234)`) of `--catalog` follows the path by the
    /// simple-IK step, and its tool increments and rotary turns are mapped
    /// onto the arm (angle sums of eq 28, null-space posture, one damped
    /// closed-loop step per sample; `--mode` does not apply).
    #[arg(long, value_name = "CONFIG", conflicts_with = "mode")]
    pub increments_from: Option<String>,
    /// The module catalog of `--increments-from` (default: the simple robot).
    #[arg(long, value_name = "FILE", requires = "increments_from")]
    pub catalog: Option<PathBuf>,
    /// What the arm's joint limits do (arms without limits: nothing):
    /// `enforce` holds every joint within its limits (a target out of reach
    /// within them is missed, and its error reported; Newton: the run stops
    /// there), `report` lets joints leave their limits and flags those
    /// samples, `reject` stops at the first sample that leaves a limit.
    #[arg(long, default_value = "enforce", value_parser = choice::<LimitPolicy>(LimitPolicy::ALL.map(LimitPolicy::name)))]
    pub limits: LimitPolicy,
    /// Also draw the run as SVG: path and tracked path in two projections,
    /// the error per sample, the joint values.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// How each linear step is solved: `svd` (faer's SVD, the reference,
    /// with the rank and singular values in the diagnostics) or
    /// `normal-equations` (the 3×3 normal equations by Cholesky, about ten
    /// times faster for position-only targets: the same step, a property
    /// test checks it, falling back to the SVD when ill-conditioned; no
    /// singular values in the diagnostics of the steps it solves).
    #[arg(
        long,
        default_value = "svd",
        value_parser = choice::<StepSolver>(StepSolver::ALL.map(StepSolver::name)),
        conflicts_with = "increments_from"
    )]
    pub solver: StepSolver,
    /// No progress on stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments of `modik catalog`.
#[derive(Debug, Args)]
pub struct CatalogArgs {
    /// Which one (omit to list them).
    #[arg(value_enum, value_name = "NAME")]
    pub name: Option<BuiltIn>,
    /// File format.
    #[arg(long, default_value = "toml", value_parser = choice::<Format>(Format::ALL.map(Format::name)))]
    pub format: Format,
    /// Write here instead of standard output.
    #[arg(long, short, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// The built-in files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BuiltIn {
    /// The paper's simple robot (Fig. 2): prismatic x, y, z and the 2-DOF rotary joint.
    SimpleRobot,
    /// The paper's three-stage robot (Table 1, Fig. 5).
    ThreeStageRobot,
    /// The 6-DOF arm of SPEC §6.
    Arm,
}

fn parse_verify(text: &str) -> Result<Verify, String> {
    match text {
        "all" => Ok(Verify::All),
        "none" => Ok(Verify::None),
        _ => text
            .parse()
            .map(Verify::Best)
            .map_err(|_| format!("'{text}' is not a number of configurations, 'all' or 'none'")),
    }
}

fn parse_shard(text: &str) -> Result<Shard, String> {
    let bad = || format!("'{text}' is not a shard I/N with 0 ≤ I < N, e.g. 0/4");
    let (index, count) = text.split_once('/').ok_or_else(bad)?;
    let (index, count) = (
        index.trim().parse().map_err(|_| bad())?,
        count.trim().parse().map_err(|_| bad())?,
    );
    Shard::new(index, count).map_err(|_| bad())
}

/// A value parser for a library choice: parses by its `FromStr` (whose
/// error names the valid names) and lists `names` as the possible values
/// in `--help`.
#[derive(Clone)]
struct Choice<T> {
    names: Vec<&'static str>,
    choice: PhantomData<fn() -> T>,
}

/// [`Choice`] of the choices named `names` (their `ALL`, by `name()`).
fn choice<T>(names: impl IntoIterator<Item = &'static str>) -> Choice<T> {
    Choice {
        names: names.into_iter().collect(),
        choice: PhantomData,
    }
}

impl<T> TypedValueParser for Choice<T>
where
    T: FromStr + Clone + Send + Sync + 'static,
    T::Err: std::error::Error + Send + Sync + 'static,
{
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<T, clap::Error> {
        (|text: &str| text.parse::<T>()).parse_ref(cmd, arg, value)
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(self.names.iter().copied().map(PossibleValue::new)))
    }
}
