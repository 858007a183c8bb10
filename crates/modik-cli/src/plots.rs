//! `rank --plot` and `track --plot`: what a user would rather look at than
//! read, drawn by modik-plot.

use anyhow::{Context as _, Result};
use modik_path::nalgebra::Point3;
use modik_plot::{Axis, LegendPosition, Plot, Series, Shape, svg_grid};
use modik_search::{Evaluator, Method, Ranking, RankingInputs};

/// Configurations whose cost terms are drawn as bars.
const BARS: usize = 20;

/// Configurations whose followed paths are drawn.
const FOLLOWED: usize = 3;

/// Two projections of 3-D points, `(x, y)` and `(x, z)`.
fn projections(points: &[Point3<f64>]) -> [Vec<(f64, f64)>; 2] {
    [
        points.iter().map(|p| (p.x, p.y)).collect(),
        points.iter().map(|p| (p.x, p.z)).collect(),
    ]
}

fn panel(title: &str, x: Axis, y: Axis, series: Vec<Series>, equal_aspect: bool) -> Plot {
    Plot {
        name: String::new(),
        title: title.to_owned(),
        x,
        y,
        series,
        equal_aspect,
        legend: LegendPosition::UpperRight,
    }
}

/// Two panels of the path (`targets`) and the `followed` paths in the x–y
/// and x–z planes.
fn path_panels(targets: &[Point3<f64>], followed: &[(String, Vec<Point3<f64>>)]) -> [Plot; 2] {
    let [target_xy, target_xz] = projections(targets);
    let mut xy = vec![Series::new("path", Shape::Line(target_xy))];
    let mut xz = vec![Series::new("path", Shape::Line(target_xz))];
    for (label, points) in followed {
        let [a, b] = projections(points);
        xy.push(Series::new(label, Shape::Line(a)));
        xz.push(Series::new(label, Shape::Line(b)));
    }
    [
        panel(
            "x–y plane",
            Axis::linear("x (m)"),
            Axis::linear("y (m)"),
            xy,
            true,
        ),
        panel(
            "x–z plane",
            Axis::linear("x (m)"),
            Axis::linear("z (m)"),
            xz,
            true,
        ),
    ]
}

/// The ranking's figure: the best configurations' weighted cost terms as
/// stacked bars (verified numbers where verified), and the path with the
/// paths the best [`FOLLOWED`] followed (by the tracker where verified).
///
/// # Errors
/// When a configuration cannot be followed again, or the figure drawn.
pub fn ranking_svg(ranking: &Ranking, inputs: &RankingInputs<'_>) -> Result<String> {
    let weights = ranking.weights;
    let best = &ranking.results[..ranking.results.len().min(BARS)];
    let mut stacks: [Vec<(f64, f64, f64)>; 3] = Default::default();
    for (i, entry) in best.iter().enumerate() {
        let terms = entry.evaluation.metrics().cost_terms;
        let x = (i + 1) as f64;
        let parts = [
            weights.actuation * terms.actuation,
            weights.inertia * terms.inertia,
            weights.error * terms.error,
        ];
        let mut bottom = 0.0;
        for (stack, part) in stacks.iter_mut().zip(parts) {
            stack.push((x, bottom, bottom + part));
            bottom += part;
        }
    }
    // Costs far from 1 are drawn in a power of ten named on the axis:
    // plotters cannot place ticks on a range of 1e-30.
    let top = stacks[2].iter().map(|bar| bar.2).fold(0.0, f64::max);
    let exponent = if top > 0.0 && !(1e-3..1e5).contains(&top) {
        top.log10().floor() as i32
    } else {
        0
    };
    let unit = 10f64.powi(exponent);
    let stacks = stacks.map(|stack| {
        stack
            .into_iter()
            .map(|(x, bottom, top)| (x, bottom / unit, top / unit))
            .collect()
    });
    let axis = if exponent == 0 {
        "weighted cost".to_owned()
    } else {
        format!("weighted cost (× 1e{exponent})")
    };
    let [actuation, inertia, error] = stacks;
    let mut bars = panel(
        &format!("best {} by weighted cost terms", best.len()),
        Axis::linear("rank"),
        Axis::linear(&axis),
        vec![
            Series::new("actuation", Shape::Bars(actuation)),
            Series::new("inertia", Shape::Bars(inertia)),
            Series::new("path error", Shape::Bars(error)),
        ],
        false,
    );
    bars.legend = LegendPosition::UpperLeft;
    let evaluator = Evaluator::new(inputs.catalog, inputs.path, &inputs.settings.evaluation)?;
    let mut targets = inputs.path.points().to_vec();
    let mut followed = Vec::new();
    for entry in ranking.results.iter().take(FOLLOWED) {
        let e = &entry.evaluation;
        let method = if e.verified.is_some() {
            Method::Track
        } else {
            e.method
        };
        let run = evaluator
            .follow(&e.configuration, Some(method))
            .with_context(|| format!("following {} for the plot", e.label))?;
        targets.clone_from(&run.placed.targets);
        followed.push((format!("{} {}", entry.rank, e.label), run.run.generated));
    }
    let [xy, xz] = path_panels(&targets, &followed);
    let title = format!(
        "{} on {} ({} configurations)",
        inputs.catalog.name(),
        inputs.path_source,
        ranking.configurations
    );
    Ok(svg_grid(&title, &[bars, xy, xz], 3)?)
}

/// The tracked path's figure: target and reached path in two projections,
/// the error per sample, and the joint values.
///
/// # Errors
/// When the figure cannot be drawn.
pub fn track_svg(
    title: &str,
    targets: &[Point3<f64>],
    achieved: &[Point3<f64>],
    errors: &[f64],
    joints: &[(String, Vec<f64>)],
) -> Result<String> {
    let [xy, xz] = path_panels(targets, &[("tracked".to_owned(), achieved.to_vec())]);
    let samples = |values: &[f64]| -> Vec<(f64, f64)> {
        values
            .iter()
            .enumerate()
            .map(|(k, &v)| (k as f64, v))
            .collect()
    };
    // Zero errors have no place on a log axis: drawn at the axis' floor
    // would be a made-up number, so they are left out (modik-plot's rule).
    let error = panel(
        "error per sample",
        Axis::linear("sample"),
        Axis::log("|p(q) − target| (m)"),
        vec![Series::new("error", Shape::Line(samples(errors)))],
        false,
    );
    let joint_series = joints
        .iter()
        .map(|(name, values)| Series::new(name, Shape::Line(samples(values))))
        .collect();
    let joint_values = panel(
        "joint values",
        Axis::linear("sample"),
        Axis::linear("q (rad or m)"),
        joint_series,
        false,
    );
    Ok(svg_grid(title, &[xy, xz, error, joint_values], 2)?)
}
