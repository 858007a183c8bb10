//! Table 4: all 64 configurations of the simple robot on the curved sinusoid
//! at dt = 0.001 — per-configuration error and operation count, group means
//! by number of links beside the paper's, and the paper's claim that
//! configurations of equal size have equal error (SPEC §4).

use modik_modular::{
    Aim, Catalog, ConfigurationRun, JointStart, ReferenceOperations, SimpleIkMap, SimpleIkSettings,
    StepOperations, follow_simple, simple_ik,
};
use modik_path::{CurvedSinusoid, ErrorStats, Path, Sampling};
use modik_search::{EvaluationSettings, Evaluator, Method, Metrics};

use crate::reproduce::table::{Table, Tolerance};
use crate::reproduce::verdict::{PaperValue, SummaryRow, Trend};
use crate::reproduce::{Artifact, Context, Output};

/// Registry entry.
pub const ARTIFACT: Artifact = Artifact {
    id: "table4",
    title: "the simple robot's 64 configurations on the curved sinusoid at dt = 0.001: \
            error and operation count by number of links",
    paper_item: "Table 4",
    run,
};

/// The step of Table 4 (cheap enough for `--quick` too).
const DT: f64 = 0.001;
/// Table 4 per group: links, average error and operation count as printed.
/// The column header says mm; the values are on the scale of the unit-radius
/// path, so they are compared as path units (m).
const PAPER_GROUPS: [(usize, &str, &str); 4] = [
    (4, "0.000014344", "471"),
    (3, "0.002154348", "407"),
    (2, "0.009943061", "343"),
    (1, "0.009929444", "279"),
];
/// SPEC §4: the group means an independent prototype found under the
/// earlier relative reading (step motions composed, joint increments
/// summed), printed to two digits: kept as a comparison that says how far
/// the realisable reading moves them.
const PROTOTYPE_GROUP_MEANS_M: [(usize, f64); 4] =
    [(4, 0.0), (3, 0.0042), (2, 0.0071), (1, 0.0088)];
/// One unit of the prototype's last printed digit: whether its means count
/// the first sample (ε_0 = 0) or not moves the third digit.
const PROTOTYPE_TOLERANCE_M: f64 = 1e-4;
/// `--check` tolerance of error columns: exact configurations give round-off
/// (1e-18…1e-14 m) without stable digits; SPEC's replay bound is 1e-12 m.
const ERROR_TOLERANCE: Tolerance = Tolerance {
    abs: 1e-12,
    ..Tolerance::DEFAULT
};

/// The error columns of the configurations table, in order (each compared
/// with [`ERROR_TOLERANCE`]).
const ERROR_COLUMNS: [&str; 8] = [
    "mean_step_error_m",
    "max_step_error_m",
    "mean_error_m",
    "max_error_m",
    "to_target_mean_error_m",
    "to_target_max_error_m",
    "tracker_mean_error_m",
    "tracker_max_error_m",
];

/// One configuration's run on the curved sinusoid.
pub(super) struct Evaluated {
    /// Compact label, e.g. `(1234)`.
    pub label: String,
    /// Number of modules.
    pub links: usize,
    /// The simple-IK step's run with every step aiming at the path's
    /// increment from where the tool is (the paper's reading): its step
    /// error is what the configuration could not do of each increment.
    pub run: ConfigurationRun,
    /// The simple-IK step's run with every step aiming at its target (the
    /// screen of modik-search): the distance to the path per sample.
    pub to_target: ErrorStats,
    /// The exact tracker's numbers on the same placed path.
    pub tracked: Metrics,
    /// Operations of one step.
    pub operations: StepOperations,
}

/// The simple robot's map of the curved sinusoid (its global increments)
/// and every configuration followed by the simple-IK step and verified by
/// the tracker, in modik's enumeration order.
pub(super) fn evaluate() -> anyhow::Result<(SimpleIkMap, Vec<Evaluated>)> {
    let catalog = Catalog::simple_robot();
    let path = Path::from_curve(&CurvedSinusoid::paper(), &Sampling::Step { dt: DT })?;
    let ik_settings = SimpleIkSettings::paper();
    let map = simple_ik(&path, &ik_settings)?;
    let evaluator = Evaluator::new(&catalog, &path, &EvaluationSettings::simple_robot())?;
    let reference = ReferenceOperations::count();
    let evaluated = catalog
        .configurations()
        .map(|configuration| {
            let followed = evaluator.follow(&configuration, Some(Method::SimpleIk))?;
            let verified = evaluator.verify(evaluator.evaluate(&configuration)?)?;
            let tracked = verified
                .verified
                .ok_or_else(|| anyhow::anyhow!("{} was not verified", verified.label))?;
            let q_start = JointStart::Lower.resolve(&followed.robot)?;
            let run = follow_simple(
                &followed.robot,
                &followed.placed,
                &q_start,
                ik_settings.branch_rule,
                Aim::Increment,
            )?;
            let operations = reference.step(followed.robot.chain().joints().iter().map(|j| j.kind));
            Ok(Evaluated {
                label: verified.label,
                links: configuration.len(),
                run,
                to_target: followed.run.error,
                tracked,
                operations,
            })
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok((map, evaluated))
}

/// Group statistics over the configurations with `links` modules.
struct Group {
    mean_error_m: f64,
    min_error_m: f64,
    max_error_m: f64,
    count: usize,
    mean_operations: f64,
    min_operations: u64,
    max_operations: u64,
}

fn group(evaluated: &[Evaluated], links: usize) -> Group {
    let members: Vec<&Evaluated> = evaluated.iter().filter(|e| e.links == links).collect();
    let errors: Vec<f64> = members.iter().map(|e| e.run.step_error.mean_m).collect();
    let operations: Vec<u64> = members
        .iter()
        .map(|e| e.operations.total.arithmetic())
        .collect();
    let count = members.len();
    Group {
        mean_error_m: errors.iter().sum::<f64>() / count as f64,
        min_error_m: errors.iter().copied().fold(f64::INFINITY, f64::min),
        max_error_m: errors.iter().copied().fold(0.0, f64::max),
        count,
        mean_operations: operations.iter().sum::<u64>() as f64 / count as f64,
        min_operations: operations.iter().copied().min().unwrap_or(0),
        max_operations: operations.iter().copied().max().unwrap_or(0),
    }
}

fn run(_context: &Context) -> anyhow::Result<Output> {
    let (map, evaluated) = evaluate()?;
    let mut output = Output::default();
    output.parameter(
        "curve",
        "curved sinusoid (cos t, sin t, sin 15t), π/3 ≤ t ≤ 2π/3 (eq 53)",
    );
    output.parameter("dt_s", DT);
    output.parameter("n_points", map.path().point_count());
    output.parameter("ik_settings", map.settings());
    output.parameter("joint_start", "lower (unlimited joints start at 0)");
    output.parameter("approximate_steps", map.approximate_steps().len());
    output.parameter("degenerate_steps", map.degenerate_steps().len());
    output.parameter("branch_flips", map.branch_flips().len());
    output.parameter(
        "error_reading",
        "the configuration's own forward kinematics at its absolute joint values, the tool \
         being the point on p_0 fixed to the last module (Placement::ToolAtPath); each step is \
         subproblem 2 about the rotary module's actual centre from where the tool is, the \
         translation from the prismatic modules (modik-modular follow_simple). Step error (the \
         paper's reading, compared with Table 4): every step aims at the path's increment \
         from where the tool is, and the step error |p̂_{k−1} + (p_k − p_{k−1}) − p̂_k| is the \
         part of the increment the configuration could not do; path error: the same run's \
         |p_k − p̂_k|, which accumulates. to_target: every step aims at its target (the \
         screen of modik rank). tracker: the exact tracker on the same placed path \
         (modik-mapping track_closest). Means over all samples, the first included (0)",
    );
    output.parameter(
        "operation_convention",
        "a reference count of the paper's dense formulation, not of what modik runs: per step \
         the IK step (subproblem 2 by its formulas, R_z R_x as 3x3 matrices, d = q - R p) plus \
         the configuration's forward kinematics as one dense 4x4 product per joint after the \
         first and the product applied to the tool point, counted by running these formulas \
         on counting numbers; multiplications + additions + divisions, square roots and \
         trigonometric calls apart (a dense 4x4 product = 64 mul + 48 add)",
    );

    let columns: Vec<&str> = ["configuration", "links"]
        .into_iter()
        .chain(ERROR_COLUMNS)
        .chain([
            "ik_multiplications",
            "ik_additions",
            "ik_divisions",
            "fk_multiplications",
            "fk_additions",
            "fk_divisions",
            "operations",
            "square_roots",
            "trigonometric",
        ])
        .collect();
    let mut table = Table::new("configurations", &columns);
    for column in ERROR_COLUMNS {
        table = table.with_tolerance(column, ERROR_TOLERANCE);
    }
    let count = |n: u64| usize::try_from(n).unwrap_or(usize::MAX).into();
    for e in &evaluated {
        let (ik, fk, total) = (
            e.operations.ik_step,
            e.operations.forward_kinematics,
            e.operations.total,
        );
        table.push(vec![
            e.label.as_str().into(),
            e.links.into(),
            e.run.step_error.mean_m.into(),
            e.run.step_error.max_m.into(),
            e.run.error.mean_m.into(),
            e.run.error.max_m.into(),
            e.to_target.mean_m.into(),
            e.to_target.max_m.into(),
            e.tracked.mean_error_m.into(),
            e.tracked.max_error_m.into(),
            count(ik.multiplications),
            count(ik.additions),
            count(ik.divisions),
            count(fk.multiplications),
            count(fk.additions),
            count(fk.divisions),
            count(total.arithmetic()),
            count(total.square_roots),
            count(total.trigonometric),
        ]);
    }
    output.tables.push(table);

    let mut groups_table = Table::new(
        "groups",
        &[
            "links",
            "configurations",
            "mean_error_m",
            "min_configuration_error_m",
            "max_configuration_error_m",
            "paper_mean_error",
            "mean_operations",
            "min_operations",
            "max_operations",
            "paper_operations",
        ],
    );
    for column in [
        "mean_error_m",
        "min_configuration_error_m",
        "max_configuration_error_m",
    ] {
        groups_table = groups_table.with_tolerance(column, ERROR_TOLERANCE);
    }
    let groups: Vec<(usize, &str, &str, Group)> = PAPER_GROUPS
        .iter()
        .map(|&(links, error, ops)| (links, error, ops, group(&evaluated, links)))
        .collect();
    for (links, paper_error, paper_ops, g) in &groups {
        groups_table.push(vec![
            (*links).into(),
            g.count.into(),
            g.mean_error_m.into(),
            g.min_error_m.into(),
            g.max_error_m.into(),
            paper_error.parse::<f64>()?.into(),
            g.mean_operations.into(),
            count(g.min_operations),
            count(g.max_operations),
            paper_ops.parse::<f64>()?.into(),
        ]);
    }
    output.tables.push(groups_table);

    // Trends: error falls and operations grow as links are added.
    let by_links = |f: &dyn Fn(&Group) -> f64| -> Vec<f64> {
        (1..=4)
            .map(|links| f(&groups.iter().find(|g| g.0 == links).expect("four groups").3))
            .collect()
    };
    let errors = by_links(&|g| g.mean_error_m);
    let operations = by_links(&|g| g.mean_operations);
    let paper_errors: Vec<f64> = (1..=4).map(paper_error).collect::<anyhow::Result<_>>()?;
    let error_trend = Trend {
        holds: errors[1] > errors[2] && errors[2] > errors[3],
        description: format!(
            "error falls from 2 to 3 to 4 links as in the paper; means for 1…4 links: ours {}, \
             paper {}",
            list(&errors),
            list(&paper_errors)
        ),
    };
    let operations_trend = Trend {
        holds: operations.windows(2).all(|w| w[0] < w[1]),
        description: format!(
            "operations grow with the number of links as in the paper; group means for 1…4 \
             links: {}",
            list(&operations)
        ),
    };
    for (links, paper_error, _, g) in &groups {
        output.summary.push(SummaryRow::against_paper(
            &format!("mean_error_links_{links}"),
            "m",
            g.mean_error_m,
            &PaperValue::printed(
                paper_error,
                &format!("Table 4, {links} links; printed under \"mm\", compared as path units"),
            ),
            Some(error_trend.clone()),
        ));
    }
    for (links, _, paper_ops, g) in &groups {
        output.summary.push(SummaryRow::against_paper(
            &format!("ops_links_{links}"),
            "1",
            g.mean_operations,
            &PaperValue::printed(
                paper_ops,
                &format!(
                    "Table 4, {links} links; ours: a reference count of the paper's dense \
                     formulation, not of what modik runs (one dense 4x4 product, 64 mul + 48 add, \
                     per joint after the first; a rotary module has two joints), group mean, \
                     {}…{} over its configurations",
                    g.min_operations, g.max_operations
                ),
            ),
            Some(operations_trend.clone()),
        ));
    }
    let (spread_links, spread) = groups
        .iter()
        .map(|(links, _, _, g)| (*links, g.max_error_m - g.min_error_m))
        .fold((0, 0.0), |best, x| if x.1 > best.1 { x } else { best });
    let members = || evaluated.iter().filter(|e| e.links == spread_links);
    let by_error = |a: &&Evaluated, b: &&Evaluated| {
        a.run.step_error.mean_m.total_cmp(&b.run.step_error.mean_m)
    };
    let extremes = match (members().min_by(by_error), members().max_by(by_error)) {
        (Some(lo), Some(hi)) => format!(
            "; widest in the {spread_links}-link group, from {} to {}",
            lo.label, hi.label
        ),
        _ => String::new(),
    };
    output.summary.push(SummaryRow::against_paper(
        "equal_error_within_group",
        "m",
        spread,
        &PaperValue::derived(
            0.0,
            &format!(
                "the paper's claim that configurations of equal size have equal error, i.e. no \
                 spread of the mean error within a group{extremes}"
            ),
        ),
        None,
    ));
    for (links, expected) in PROTOTYPE_GROUP_MEANS_M {
        let ours = groups
            .iter()
            .find(|g| g.0 == links)
            .map_or(f64::NAN, |g| g.3.mean_error_m);
        output.summary.push(SummaryRow::against_spec(
            &format!("prototype_mean_error_links_{links}"),
            "m",
            ours,
            expected,
            PROTOTYPE_TOLERANCE_M,
            "SPEC §4: an independent prototype's group mean, two digits, under the earlier \
             relative reading (each step's motion applied to the path point, joint values summed \
             as increments, which no joint motion realises); modik's steps are the \
             configuration's forward kinematics at absolute joint values, so a configuration \
             that lacks a module differs from that reading after its first step",
        ));
    }
    Ok(output)
}

fn paper_error(links: usize) -> anyhow::Result<f64> {
    let row = PAPER_GROUPS
        .iter()
        .find(|g| g.0 == links)
        .ok_or_else(|| anyhow::anyhow!("no paper group for {links} links"))?;
    Ok(row.1.parse()?)
}

fn list(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v:.4e}"))
        .collect::<Vec<_>>()
        .join(", ")
}
