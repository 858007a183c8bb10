//! Fig. 7: the simple robot's four groups of configurations, in the order
//! and with the numbers Table 4 assigns them, each with its error and
//! operation count on the curved sinusoid (the runs of `table4`).

use std::collections::HashMap;

use crate::reproduce::artifacts::table4::{self, Evaluated};
use crate::reproduce::table::{Table, Tolerance};
use crate::reproduce::verdict::SummaryRow;
use crate::reproduce::{Artifact, Context, Output};
use modik_plot::{Axis, LegendPosition, Plot, Series, Shape};

/// Registry entry.
pub const ARTIFACT: Artifact = Artifact {
    id: "fig7",
    title: "the simple robot's four groups of configurations in the paper's order, with their \
            errors on the curved sinusoid",
    paper_item: "Fig. 7",
    run,
};

/// Table 4's configurations, group by group, in the paper's order; the
/// assigned numbers run 1…64 through this list (the printed list repeats 35,
/// a typo: it has 25 numbers for the 24 three-link configurations).
const PAPER_ORDER: [(usize, &[&str]); 4] = [
    (
        4,
        &[
            "(1432)", "(1423)", "(1342)", "(1324)", "(1234)", "(1243)", "(4132)", "(4123)",
            "(4312)", "(4321)", "(4231)", "(4213)", "(3412)", "(3421)", "(3142)", "(3124)",
            "(3214)", "(3241)", "(2431)", "(2413)", "(2341)", "(2314)", "(2134)", "(2143)",
        ],
    ),
    (
        3,
        &[
            "(341)", "(314)", "(431)", "(413)", "(143)", "(134)", "(241)", "(214)", "(421)",
            "(412)", "(142)", "(124)", "(231)", "(213)", "(321)", "(312)", "(132)", "(123)",
            "(234)", "(243)", "(324)", "(342)", "(432)", "(423)",
        ],
    ),
    (
        2,
        &[
            "(41)", "(14)", "(31)", "(13)", "(21)", "(12)", "(34)", "(43)", "(24)", "(42)", "(23)",
            "(32)",
        ],
    ),
    (1, &["(1)", "(4)", "(3)", "(2)"]),
];
/// `--check` tolerance of error columns (as in `table4`).
const ERROR_TOLERANCE: Tolerance = Tolerance {
    abs: 1e-12,
    ..Tolerance::DEFAULT
};

fn run(_context: &Context) -> anyhow::Result<Output> {
    let (_, evaluated) = table4::evaluate()?;
    let by_label: HashMap<&str, &Evaluated> =
        evaluated.iter().map(|e| (e.label.as_str(), e)).collect();
    let mut output = Output::default();
    output.parameter("order", "Table 4's listing, numbered 1…64 in sequence");
    output.parameter(
        "curve",
        "curved sinusoid at dt = 0.001 (eq 53), as in table4",
    );

    let mut table = Table::new(
        "configurations_in_paper_order",
        &[
            "paper_number",
            "links",
            "configuration",
            "mean_step_error_m",
            "operations",
        ],
    )
    .with_tolerance("mean_step_error_m", ERROR_TOLERANCE);
    let mut series = Vec::new();
    let mut number = 0_usize;
    let mut listed = Vec::new();
    for (links, labels) in PAPER_ORDER {
        let mut points = Vec::new();
        for &label in labels {
            number += 1;
            let e = by_label
                .get(label)
                .ok_or_else(|| anyhow::anyhow!("the paper's {label} is not a configuration"))?;
            anyhow::ensure!(e.links == links, "{label} is listed with {links} links");
            table.push(vec![
                number.into(),
                links.into(),
                label.into(),
                e.run.step_error.mean_m.into(),
                usize::try_from(e.operations.total.arithmetic())?.into(),
            ]);
            points.push((number as f64, e.run.step_error.mean_m));
            listed.push(label);
        }
        series.push(Series::new(
            &format!("{links} link{}", if links == 1 { "" } else { "s" }),
            Shape::Circles(points),
        ));
    }
    output.tables.push(table);
    output.plots.push(Plot {
        name: "groups".to_owned(),
        title: "Fig. 7 / Table 4: mean step error of each configuration, in the paper's order"
            .to_owned(),
        x: Axis::linear("paper's configuration number"),
        y: Axis::linear("mean step error (m)"),
        series,
        equal_aspect: false,
        legend: LegendPosition::UpperLeft,
    });

    listed.sort_unstable();
    listed.dedup();
    output.summary.push(SummaryRow::against_spec(
        "configurations_listed_once",
        "1",
        listed.len() as f64,
        evaluated.len() as f64,
        0.0,
        "SPEC §3: the paper's listing should name each of the 64 configurations once",
    ));
    Ok(output)
}
