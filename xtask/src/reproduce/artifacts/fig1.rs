//! Fig. 1: the path-based map of the circle at dt = 0.1 as data — per sample
//! `t, p, l, e, g, dg, θ` — and the path with its end-effector vectors and
//! centres of mass (SPEC §2).

use modik_path::nalgebra::{Point3, Vector3};
use modik_path::{Circle, MapSettings, Path, Sampling, map_path};

use crate::reproduce::table::{Cell, Table};
use crate::reproduce::verdict::SummaryRow;
use crate::reproduce::{Artifact, Context, Output};
use modik_plot::{Axis, LegendPosition, Plot, Series, Shape};

/// Registry entry.
pub const ARTIFACT: Artifact = Artifact {
    id: "fig1",
    title: "path-based map of the unit circle at dt = 0.1: segments, end-effector vectors, \
            centres of mass and increments",
    paper_item: "Fig. 1",
    run,
};

const DT: f64 = 0.1;
/// Round-off allowance for `θ_k = dt` on a uniformly sampled circle (the
/// angle between consecutive chord normals is exactly the step).
const THETA_IDENTITY_TOL_RAD: f64 = 1e-12;

fn vector_cells(v: Option<Vector3<f64>>) -> [Cell; 3] {
    [0, 1, 2].map(|i| v.map(|v| v[i]).into())
}

fn point_cells(p: Option<Point3<f64>>) -> [Cell; 3] {
    vector_cells(p.map(|p| p.coords))
}

fn run(_context: &Context) -> anyhow::Result<Output> {
    let settings = MapSettings::fig4();
    let path = Path::from_curve(&Circle::paper(), &Sampling::Step { dt: DT })?;
    let map = map_path(&path, &settings)?;
    let mut output = Output::default();
    output.parameter("curve", "unit circle (cos t, sin t, 0), 0 ≤ t < 2π (eq 49)");
    output.parameter("dt_s", DT);
    output.parameter("com_distance_m", map.com_distance_m());
    output.parameter("map_settings", settings);
    output.parameter("normal", map.normal().into_inner());
    output.parameter("n_points", path.point_count());

    let mut columns = vec!["k".to_owned(), "t_s".to_owned()];
    for quantity in ["p", "l", "e", "g", "dg"] {
        columns.extend(["x", "y", "z"].map(|axis| format!("{quantity}_{axis}_m")));
    }
    columns.push("theta_rad".to_owned());
    let mut table = Table::new("map", &columns);
    let rows = map.rows();
    let times = path.times().unwrap_or_default();
    for (k, &p) in path.points().iter().enumerate() {
        // The last sample has a point but no segment.
        let row = rows.get(k);
        let mut cells: Vec<Cell> = vec![k.into(), times.get(k).copied().into()];
        cells.extend(point_cells(Some(p)));
        cells.extend(vector_cells(row.map(|row| row.l)));
        cells.extend(vector_cells(row.map(|row| row.e)));
        cells.extend(point_cells(row.map(|row| row.g)));
        cells.extend(vector_cells(row.and_then(|row| row.dg)));
        cells.push(row.and_then(|row| row.theta_rad).into());
        table.push(cells);
    }
    output.tables.push(table);

    let xy = |p: &Point3<f64>| (p.x, p.y);
    output.plots.push(Plot {
        name: "path".to_owned(),
        title: format!(
            "Fig. 1: unit circle, dt = {DT}, d = {} m",
            map.com_distance_m()
        ),
        x: Axis::linear("x (m)"),
        y: Axis::linear("y (m)"),
        series: vec![
            Series::new(
                "segments l",
                Shape::Line(path.points().iter().map(xy).collect()),
            ),
            Series::new(
                "path points p",
                Shape::Squares(path.points().iter().map(xy).collect()),
            ),
            Series::new(
                "end-effector vectors e (p → g)",
                Shape::Arrows(rows.iter().map(|row| (xy(&row.p), xy(&row.g))).collect()),
            ),
            Series::new(
                "centres of mass g",
                Shape::Circles(map.centres().iter().map(xy).collect()),
            ),
        ],
        equal_aspect: true,
        legend: LegendPosition::UpperRight,
    });

    let theta_deviation = map
        .rotations()
        .iter()
        .map(|theta| (theta - DT).abs())
        .fold(0.0, f64::max);
    output.summary.push(SummaryRow::against_spec(
        "sample_count",
        "1",
        path.point_count() as f64,
        63.0,
        0.0,
        "SPEC §1: the circle at dt = 0.1 has n = 63 points",
    ));
    output.summary.push(SummaryRow::against_spec(
        "max_abs_theta_minus_dt_rad",
        "rad",
        theta_deviation,
        0.0,
        THETA_IDENTITY_TOL_RAD,
        "SPEC §2 eq 8 on a uniform circle: consecutive end-effector vectors turn by exactly dt",
    ));
    Ok(output)
}
