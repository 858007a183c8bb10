//! Table 3: the cost of the three-stage robot's 15 configurations on the
//! planar sinusoid (SPEC §5), each with its terms beside the paper's value,
//! and verdicts for the two-cluster structure and the paper's prose claims.

use modik_modular::{Catalog, Configuration, ModularRobot};
use modik_path::nalgebra::{Point3, Vector3};
use modik_path::{Interval, MapSettings, Path, PlanarSinusoid, PlaneNormal, Sampling};
use modik_search::{Evaluation, FollowMethod, SearchSettings, Verify, search};

use super::table2::X_RANGE_M;
use crate::reproduce::table::Table;
use crate::reproduce::verdict::{PAPER_REL_TOL, PaperValue, SummaryRow, Trend};
use crate::reproduce::{Artifact, Context, Output};

/// Registry entry.
pub const ARTIFACT: Artifact = Artifact {
    id: "table3",
    title: "cost of the three-stage robot's 15 configurations on the planar sinusoid \
            (actuation, inertia and error terms)",
    paper_item: "Table 3",
    run,
};

/// Table 3 by configuration group (the set of parts, any order), as printed.
const PAPER_GROUPS: [(&str, &str); 7] = [
    ("1-2-3", "546.3976"),
    ("1-3", "550.9591"),
    ("2-3", "12.3874"),
    ("1-2", "556.1739"),
    ("3", "16.4216"),
    ("1", "537.3598"),
    ("2", "12.4337"),
];
/// The number of path points: Table 2's largest, also the independent
/// prototype's (SPEC §5). The paper does not state it for Table 3.
const POINTS: usize = 100;
/// The configuration whose home (every joint at its lower limit, Eq. (50))
/// is the insertion point of the sinusoid (Eq. (52)). Every configuration
/// follows the path moved to its own start, so only the shape matters.
const INSERTION_CONFIGURATION: &str = "1-2-3";
/// Label of the 44.1 kg part.
const HEAVY_PART: &str = "1";

/// The group key of a configuration: its parts in ascending order.
fn group_of(evaluation: &Evaluation, catalog: &Catalog) -> String {
    let mut parts: Vec<&str> = evaluation
        .configuration
        .indices()
        .iter()
        .map(|&i| catalog.modules()[i].label())
        .collect();
    parts.sort_unstable();
    parts.join("-")
}

fn mean(values: impl IntoIterator<Item = f64>) -> f64 {
    let (sum, count) = values
        .into_iter()
        .fold((0.0, 0usize), |(s, c), v| (s + v, c + 1));
    sum / count.max(1) as f64
}

/// The sinusoid of Eqs. (51)–(52) through the insertion configuration's
/// home, [`POINTS`] points over [`X_RANGE_M`] of x.
fn sinusoid(catalog: &Catalog) -> anyhow::Result<Path> {
    let configuration = Configuration::parse(catalog, INSERTION_CONFIGURATION)?;
    let robot = ModularRobot::new(catalog, &configuration)?;
    let home = modik_modular::JointStart::Lower.resolve(&robot)?;
    let p1 = Point3::from(robot.chain().forward_kinematics(&home).translation.vector);
    let curve = PlanarSinusoid::paper(p1, Interval::new(p1.x, p1.x + X_RANGE_M));
    Ok(Path::from_curve(&curve, &Sampling::Count { n: POINTS })?)
}

/// A prose claim checked on modik's numbers: 1 if it holds, compared with
/// the 1 the prose asserts.
fn claim(quantity: &str, holds: bool, statement: &str) -> SummaryRow {
    SummaryRow::against_spec(
        quantity,
        "1",
        if holds { 1.0 } else { 0.0 },
        1.0,
        0.0,
        statement,
    )
}

fn run(_context: &Context) -> anyhow::Result<Output> {
    let catalog = Catalog::three_stage_robot();
    let path = sinusoid(&catalog)?;
    let mut settings = SearchSettings::three_stage_robot();
    // As Table 2: the plane normal is y (the sinusoid lies in the x–z plane).
    settings.evaluation.method = FollowMethod::Planar(MapSettings {
        com_distance_m: 1.0,
        normal: PlaneNormal::Given(Vector3::y_axis()),
    });
    // The planar screen's own numbers, as the paper's method gives them.
    settings.verify = Verify::None;
    let ranking = search(&catalog, &path, &settings)?;
    let mut evaluations: Vec<Evaluation> =
        ranking.results.into_iter().map(|r| r.evaluation).collect();
    evaluations.sort_by_key(|e| e.index);

    let mut output = Output::default();
    output.parameter("catalog", catalog.name());
    output.parameter(
        "curve",
        "planar sinusoid z = p_start + A sin(ω x / B), A = 0.01 m, B = 0.5 m, ω = 2π, through \
         the home of 1-2-3 (every joint at its lower limit, eqs 50–52)",
    );
    output.parameter("points", POINTS);
    output.parameter("x_range_m", X_RANGE_M);
    output.parameter(
        "x_range_reason",
        "as Table 2: the paper states no x range; 1.0 m is part 1's range and two wavelengths",
    );
    output.parameter(
        "method",
        "modik-search: each configuration follows the path moved to its own start with \
         modik-modular follow_planar (rotation θ_k of the path-based map about y for the \
         revolute joints, the remaining translation from the prismatic joints shared in \
         proportion to their ranges, clamped); every joint starts at its lower limit",
    );
    output.parameter(
        "cost",
        "SPEC §5: C = actuation + inertia + error, each with the ½ of eq 41 and summed over \
         the 100 samples; actuation ½ Σ m_j x̃_j², inertia ½ Σ (I_k + Σ m_i d_ik²) θ̃_k² \
         (parallel-axis reading, d the distance from the joint axis), error ½ Σ |E|²",
    );
    output.parameter("weights", settings.evaluation.weights);

    let paper_cost = |group: &str| {
        PAPER_GROUPS
            .iter()
            .find(|(g, _)| *g == group)
            .map(|(_, printed)| PaperValue::printed(printed, &format!("Table 3, ({group})")))
    };
    let mut table = Table::new(
        "configurations",
        &[
            "configuration",
            "group",
            "cost",
            "cost_actuation_kg_m2",
            "cost_inertia_kg_m2_rad2",
            "cost_error_m2",
            "mean_error_m",
            "max_error_m",
            "one_norm_error_m",
            "limit_steps",
            "paper_cost",
        ],
    );
    for e in &evaluations {
        let group = group_of(e, &catalog);
        let paper = paper_cost(&group).map(|p| p.value());
        table.push(vec![
            e.label.clone().into(),
            group.into(),
            e.screen.cost.into(),
            e.screen.cost_terms.actuation.into(),
            e.screen.cost_terms.inertia.into(),
            e.screen.cost_terms.error.into(),
            e.screen.mean_error_m.into(),
            e.screen.max_error_m.into(),
            e.screen.one_norm_error_m.into(),
            e.screen.limit_steps.into(),
            paper.map_or(f64::NAN, |v| v).into(),
        ]);
    }
    output.tables.push(table);

    // The two clusters: configurations with the heavy part 1 and without.
    let heavy = catalog
        .index_of(HEAVY_PART)
        .ok_or_else(|| anyhow::anyhow!("the three-stage robot has no part {HEAVY_PART}"))?;
    let (with, without): (Vec<&Evaluation>, Vec<&Evaluation>) = evaluations
        .iter()
        .partition(|e| e.configuration.contains(heavy));
    let min_with = with
        .iter()
        .map(|e| e.screen.cost)
        .fold(f64::INFINITY, f64::min);
    let max_without = without.iter().map(|e| e.screen.cost).fold(0.0, f64::max);
    let separated = min_with > max_without;
    let clusters = format!(
        "with part 1 {} configurations cost {:.4}…{:.4}, without {} cost {:.4}…{:.4}",
        with.len(),
        min_with,
        with.iter().map(|e| e.screen.cost).fold(0.0, f64::max),
        without.len(),
        without
            .iter()
            .map(|e| e.screen.cost)
            .fold(f64::INFINITY, f64::min),
        max_without,
    );

    for (group, printed) in PAPER_GROUPS {
        let members: Vec<&Evaluation> = evaluations
            .iter()
            .filter(|e| group_of(e, &catalog) == group)
            .collect();
        let ours = mean(members.iter().map(|e| e.screen.cost));
        let has_heavy = group.split('-').any(|p| p == HEAVY_PART);
        let on_its_side = members.iter().all(|e| {
            if has_heavy {
                e.screen.cost > max_without
            } else {
                e.screen.cost < min_with
            }
        });
        let terms = members
            .iter()
            .map(|e| {
                format!(
                    "{} = {:.4} (actuation {:.4}, inertia {:.4}, error {:.4})",
                    e.label,
                    e.screen.cost,
                    e.screen.cost_terms.actuation,
                    e.screen.cost_terms.inertia,
                    e.screen.cost_terms.error
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        let trend = Trend {
            holds: separated && on_its_side,
            description: format!(
                "two-cluster structure: the group {} part 1 and lies in its cluster ({clusters}); \
                 group mean of {}: {terms}",
                if has_heavy { "contains" } else { "lacks" },
                members.len()
            ),
        };
        let paper = PaperValue::printed(printed, &format!("Table 3, ({group})"));
        output.summary.push(SummaryRow::against_paper(
            &format!("cost_{group}"),
            "1",
            ours,
            &paper,
            Some(trend),
        ));
    }

    // The cluster ratio the table implies, per configuration.
    let paper_of =
        |e: &Evaluation| paper_cost(&group_of(e, &catalog)).map_or(f64::NAN, |p| p.value());
    let paper_ratio =
        mean(with.iter().map(|e| paper_of(e))) / mean(without.iter().map(|e| paper_of(e)));
    let ours_ratio =
        mean(with.iter().map(|e| e.screen.cost)) / mean(without.iter().map(|e| e.screen.cost));
    output.summary.push(SummaryRow::against_paper(
        "cluster_mean_ratio",
        "1",
        ours_ratio,
        &PaperValue::derived(
            paper_ratio,
            "mean Table 3 cost of the 11 configurations with part 1 over that of the 4 without",
        ),
        Some(Trend {
            holds: separated,
            description: format!("the clusters separate: {clusters}"),
        }),
    ));

    // The paper's prose, checked on modik's numbers (the table contradicts
    // several of these claims itself).
    let cost_of = |label: &str| {
        evaluations
            .iter()
            .find(|e| e.label == label)
            .ok_or_else(|| anyhow::anyhow!("no configuration {label}"))
    };
    let orders: Vec<&Evaluation> = evaluations.iter().filter(|e| e.modules == 3).collect();
    let order_costs: Vec<f64> = orders.iter().map(|e| e.screen.cost).collect();
    let spread = (order_costs.iter().copied().fold(0.0, f64::max)
        - order_costs.iter().copied().fold(f64::INFINITY, f64::min))
        / mean(order_costs.iter().copied());
    output.summary.push(claim(
        "claim_three_joint_orders_similar",
        spread <= PAPER_REL_TOL,
        &format!(
            "prose: 'all of the six configurations that use all three joints have similar \
             costs … the order in which parts are assembled does not matter' (the table prints \
             546.3976 for all six); holds when the spread (max − min)/mean ≤ {PAPER_REL_TOL}; \
             modik: spread {spread:.4}, costs {}",
            orders
                .iter()
                .map(|e| format!("{} {:.4}", e.label, e.screen.cost))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    ));

    let (c13, c23) = (cost_of("(1-3)")?, cost_of("(2-3)")?);
    output.summary.push(claim(
        "claim_1-3_cheaper_than_2-3",
        c13.screen.cost < c23.screen.cost,
        &format!(
            "prose: 'configuration 1-3 has a much lower cost than configuration 2-3 because \
             2-3 cannot traverse the entire sinusoid'; the table itself says the opposite \
             (550.9591 vs 12.3874); modik: (1-3) {:.4} vs (2-3) {:.4}, max errors {:.4} m vs \
             {:.4} m",
            c13.screen.cost, c23.screen.cost, c13.screen.max_error_m, c23.screen.max_error_m
        ),
    ));

    let mut all_costs: Vec<f64> = evaluations.iter().map(|e| e.screen.cost).collect();
    all_costs.sort_by(f64::total_cmp);
    let median = all_costs[all_costs.len() / 2];
    let pairs = [cost_of("(1-2)")?, cost_of("(2-1)")?];
    output.summary.push(claim(
        "claim_1-2_fairly_low_cost",
        pairs.iter().all(|e| e.screen.cost <= median),
        &format!(
            "prose: 'configurations 1-2 and 2-1 actually have fairly low costs'; read as at \
             most the median of the 15 (the table prints 556.1739, its highest value); modik: \
             (1-2) {:.4}, (2-1) {:.4}, median {median:.4}",
            pairs[0].screen.cost, pairs[1].screen.cost
        ),
    ));
    output.summary.push(claim(
        "claim_1-2_traverses_sinusoid",
        pairs.iter().all(|e| e.screen.reachable),
        &format!(
            "prose: 1-2 and 2-1 'are independently able to traverse the entire sinusoidal \
             curve'; holds when the largest path error is within the reach tolerance {} m; \
             modik: max errors {:.4e} m and {:.4e} m, a joint range cut the motion in {} and \
             {} steps (d2 ≥ 0 forbids the half of the sinusoid below the start height)",
            settings.evaluation.reach_tol_m,
            pairs[0].screen.max_error_m,
            pairs[1].screen.max_error_m,
            pairs[0].screen.limit_steps,
            pairs[1].screen.limit_steps
        ),
    ));

    let rotary = catalog
        .index_of("3")
        .ok_or_else(|| anyhow::anyhow!("the three-stage robot has no part 3"))?;
    let (early, last): (Vec<&Evaluation>, Vec<&Evaluation>) = orders
        .iter()
        .partition(|e| e.configuration.indices()[2] != rotary);
    let inertia = |set: &[&Evaluation]| mean(set.iter().map(|e| e.screen.cost_terms.inertia));
    let actuation = |set: &[&Evaluation]| mean(set.iter().map(|e| e.screen.cost_terms.actuation));
    output.summary.push(claim(
        "claim_rotary_early_trades_inertia_for_translation",
        inertia(&early) > inertia(&last) && actuation(&early) < actuation(&last),
        &format!(
            "prose: 'increases in the inertia penalty due to configurations that place the \
             rotary joint in either the first slot or the second slot are leveraged by smaller \
             translations'; modik, 3-joint orders with part 3 in slot 1 or 2 vs slot 3: mean \
             inertia {:.4} vs {:.4}, mean actuation {:.4} vs {:.4}",
            inertia(&early),
            inertia(&last),
            actuation(&early),
            actuation(&last)
        ),
    ));
    Ok(output)
}
