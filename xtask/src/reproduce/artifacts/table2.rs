//! Table 2: the three-stage robot in configuration 1-2-3 on the planar
//! sinusoid for 10, 20, 40 and 100 points — the 1-norm of the position error
//! under SPEC §5's literal reading, and the repaired variant.

use modik_modular::{
    Aim, Catalog, Configuration, ConfigurationRun, JointStart, ModularRobot, Placement,
    follow_planar,
};
use modik_path::nalgebra::{Point3, Vector3};
use modik_path::{Interval, MapSettings, Path, PlanarSinusoid, PlaneNormal, Sampling, map_path};

use crate::reproduce::table::{Table, Tolerance};
use crate::reproduce::verdict::{PaperValue, SummaryRow, Trend};
use crate::reproduce::{Artifact, Context, Output};

/// Registry entry.
pub const ARTIFACT: Artifact = Artifact {
    id: "table2",
    title: "1-norm of the position error of the three-stage robot (1-2-3) on the planar \
            sinusoid for 10, 20, 40 and 100 points",
    paper_item: "Table 2",
    run,
};

/// Table 2: number of points and the printed 1-norm.
const PAPER_ONE_NORMS: [(usize, &str); 4] = [
    (10, "0.8609"),
    (20, "0.3687"),
    (40, "0.1268"),
    (100, "0.0927"),
];
/// The x travel of the sinusoid, from the insertion point on (the paper does
/// not state it).
pub(super) const X_RANGE_M: f64 = 1.0;
const X_RANGE_REASON: &str = "the paper gives no x range; 1.0 m is part 1's range (Table 1) \
     and two wavelengths B = 0.5 m. Shared 1.0 : 0.15 between parts 1 and 2, the x travel \
     takes 0.87 m of part 1 and 0.13 m of part 2, so no x range is reached and the only \
     unreachable stretch is the one below the start height that d2 ≥ 0 forbids";
/// The configuration of Table 2 and Fig. 6.
const CONFIGURATION: &str = "1-2-3";
/// SPEC §5: with d2 starting mid-range the whole sinusoid is reachable and
/// the replay is exact to round-off.
const REPAIRED_BOUND_M: f64 = 1e-12;
const ERROR_TOLERANCE: Tolerance = Tolerance {
    abs: REPAIRED_BOUND_M,
    ..Tolerance::DEFAULT
};

/// SPEC §5's two readings of the start.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Variant {
    /// Every joint at the lower end of its range: Eq. (50)'s home, from which
    /// Eq. (52) takes the insertion point.
    Literal,
    /// The same with d2 at the middle of its range.
    Repaired,
}

impl Variant {
    pub(super) const BOTH: [Variant; 2] = [Variant::Literal, Variant::Repaired];

    pub(super) fn name(self) -> &'static str {
        match self {
            Variant::Literal => "literal",
            Variant::Repaired => "repaired",
        }
    }
}

/// One run: the desired path and what the robot made of it.
pub(super) struct Followed {
    /// The desired path.
    pub path: Path,
    /// The run.
    pub run: ConfigurationRun,
}

/// The start joint values of `variant`.
fn start(robot: &ModularRobot, variant: Variant) -> anyhow::Result<Vec<f64>> {
    let mut start = JointStart::Lower.resolve(robot)?;
    if variant == Variant::Repaired {
        let d2 = robot
            .joint_index("2", 1)
            .ok_or_else(|| anyhow::anyhow!("the configuration has no d2"))?;
        let limits = robot.chain().joints()[d2]
            .limits
            .ok_or_else(|| anyhow::anyhow!("d2 has no range"))?;
        start[d2] = 0.5 * (limits.lower + limits.upper);
    }
    Ok(start)
}

/// The three-stage robot in 1-2-3 along the planar sinusoid through its
/// start (Eqs. (51)–(52)), `n` points over [`X_RANGE_M`] of x.
pub(super) fn follow(variant: Variant, n: usize) -> anyhow::Result<Followed> {
    let catalog = Catalog::three_stage_robot();
    let robot = ModularRobot::new(&catalog, &Configuration::parse(&catalog, CONFIGURATION)?)?;
    let start = start(&robot, variant)?;
    let p1 = Point3::from(robot.chain().forward_kinematics(&start).translation.vector);
    let curve = PlanarSinusoid::paper(p1, Interval::new(p1.x, p1.x + X_RANGE_M));
    let path = Path::from_curve(&curve, &Sampling::Count { n })?;
    let last = robot
        .modules()
        .last()
        .ok_or_else(|| anyhow::anyhow!("empty configuration"))?;
    let settings = MapSettings {
        com_distance_m: last.end_effector_m().norm(),
        normal: PlaneNormal::Given(Vector3::y_axis()),
    };
    let map = map_path(&path, &settings)?;
    // The path starts at the tool, so placing it at the tool moves nothing.
    let placed = Placement::PathAtTool.place(robot.chain(), &path, &start)?;
    let run = follow_planar(&robot, &placed, &start, &map, Aim::Target)?;
    Ok(Followed { path, run })
}

fn run(_context: &Context) -> anyhow::Result<Output> {
    let mut output = Output::default();
    output.parameter("configuration", CONFIGURATION);
    output.parameter(
        "curve",
        "planar sinusoid z = p_start + A sin(ω x / B), A = 0.01 m, B = 0.5 m, ω = 2π, through \
         the tool's start position (eqs 51–52)",
    );
    output.parameter("x_range_m", X_RANGE_M);
    output.parameter("x_range_reason", X_RANGE_REASON);
    output.parameter(
        "variants",
        "literal: every joint at its lower limit (0); repaired: d2 at mid-range (0.075 m)",
    );
    output.parameter(
        "method",
        "rotation θ_k of the path-based map about y shared by the revolute joints, the \
         translation that leaves the tool on the next path point from the prismatic joints \
         (shared in proportion to their ranges, clamped), accumulated joint values through the \
         generated forward kinematics (modik-modular follow_planar)",
    );
    output.parameter("points", PAPER_ONE_NORMS.map(|(n, _)| n));

    let mut table = Table::new(
        "one_norm",
        &[
            "variant",
            "n_points",
            "one_norm_error_m",
            "mean_error_m",
            "max_error_m",
            "clamped_steps",
        ],
    );
    for column in ["one_norm_error_m", "mean_error_m", "max_error_m"] {
        table = table.with_tolerance(column, ERROR_TOLERANCE);
    }
    let mut norms = Vec::new();
    for variant in Variant::BOTH {
        for (n, printed) in PAPER_ONE_NORMS {
            let Followed { run, .. } = follow(variant, n)?;
            let error = &run.error;
            table.push(vec![
                variant.name().into(),
                n.into(),
                error.one_norm_m.into(),
                error.mean_m.into(),
                error.max_m.into(),
                run.clamped_steps.len().into(),
            ]);
            norms.push((variant, n, printed, error.one_norm_m));
        }
    }
    output.tables.push(table);

    let literal: Vec<f64> = norms
        .iter()
        .filter(|r| r.0 == Variant::Literal)
        .map(|r| r.3)
        .collect();
    let trend = Trend {
        holds: literal.windows(2).all(|w| w[1] < w[0]),
        description: format!(
            "the paper's 1-norm falls as points are added; ours for 10, 20, 40, 100 points: {} \
             (the only error is the stretch below the start height that d2 ≥ 0 cannot reach, \
             sampled by more points as n grows)",
            literal
                .iter()
                .map(|v| format!("{v:.4e}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    for (variant, n, printed, one_norm) in norms {
        let row = match variant {
            Variant::Literal => SummaryRow::against_paper(
                &format!("one_norm_points_{n}"),
                "m",
                one_norm,
                &PaperValue::printed(printed, &format!("Table 2, {n} points")),
                Some(trend.clone()),
            ),
            Variant::Repaired => SummaryRow::against_spec(
                &format!("repaired_one_norm_points_{n}"),
                "m",
                one_norm,
                0.0,
                REPAIRED_BOUND_M,
                "SPEC §5 repaired variant: d2 starts mid-range, the sinusoid is reachable and \
                 the replay exact",
            ),
        };
        output.summary.push(row);
    }
    Ok(output)
}
