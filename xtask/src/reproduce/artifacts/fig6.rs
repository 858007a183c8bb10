//! Fig. 6: the desired and generated paths of the three-stage robot (1-2-3)
//! on the planar sinusoid for 40 and 100 points, literal and repaired start
//! (the runs of `table2`).

use crate::reproduce::artifacts::table2::{self, Followed, Variant};
use crate::reproduce::table::{Table, Tolerance};
use crate::reproduce::{Artifact, Context, Output};
use modik_plot::{Axis, LegendPosition, Plot, Series, Shape};

/// Registry entry.
pub const ARTIFACT: Artifact = Artifact {
    id: "fig6",
    title: "desired and generated paths of the three-stage robot on the planar sinusoid, 40 \
            and 100 points",
    paper_item: "Fig. 6",
    run,
};

/// The point counts of Fig. 6 (a) and (b).
const POINT_COUNTS: [usize; 2] = [40, 100];
const POSITION_TOLERANCE: Tolerance = Tolerance {
    abs: 1e-12,
    ..Tolerance::DEFAULT
};

fn run(_context: &Context) -> anyhow::Result<Output> {
    let mut output = Output::default();
    output.parameter("configuration", "1-2-3");
    output.parameter("x_range_m", table2::X_RANGE_M);
    output.parameter("points", POINT_COUNTS);
    output.parameter("variants", Variant::BOTH.map(Variant::name));

    let mut table = Table::new(
        "paths",
        &[
            "variant",
            "n_points",
            "k",
            "x_desired_m",
            "z_desired_m",
            "x_generated_m",
            "z_generated_m",
            "error_m",
        ],
    );
    for column in [
        "x_desired_m",
        "z_desired_m",
        "x_generated_m",
        "z_generated_m",
        "error_m",
    ] {
        table = table.with_tolerance(column, POSITION_TOLERANCE);
    }
    for n in POINT_COUNTS {
        let mut series = Vec::new();
        for variant in Variant::BOTH {
            let Followed { path, run } = table2::follow(variant, n)?;
            for (k, ((desired, generated), error)) in path
                .points()
                .iter()
                .zip(&run.generated)
                .zip(&run.error.per_sample_m)
                .enumerate()
            {
                table.push(vec![
                    variant.name().into(),
                    n.into(),
                    k.into(),
                    desired.x.into(),
                    desired.z.into(),
                    generated.x.into(),
                    generated.z.into(),
                    (*error).into(),
                ]);
            }
            let xz = |points: &[modik_path::nalgebra::Point3<f64>]| -> Vec<(f64, f64)> {
                points.iter().map(|p| (p.x, p.z)).collect()
            };
            series.push(Series::new(
                &format!("desired ({})", variant.name()),
                Shape::Line(xz(path.points())),
            ));
            let generated = xz(&run.generated);
            series.push(Series::new(
                &format!("generated ({})", variant.name()),
                match variant {
                    Variant::Literal => Shape::Circles(generated),
                    Variant::Repaired => Shape::Squares(generated),
                },
            ));
        }
        output.plots.push(Plot {
            name: format!("paths_{n}"),
            title: format!("Fig. 6: three-stage robot 1-2-3, {n} points"),
            x: Axis::linear("x (m)"),
            y: Axis::linear("z (m)"),
            series,
            equal_aspect: false,
            legend: LegendPosition::UpperRight,
        });
    }
    output.tables.push(table);
    Ok(output)
}
