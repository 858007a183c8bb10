//! Fig. 4: reconstruction error of the unit circle against t for dt = 0.1 and
//! dt = 0.001, in both reconstruction modes, and a dt sweep with the fitted
//! log–log slope (SPEC §2, reading "d = 1, FirstOrder").

use modik_path::{
    Circle, LogLogFit, MapSettings, Path, Reconstruction, Replay, Sampling, map_path,
};

use crate::reproduce::table::{Table, Tolerance};
use crate::reproduce::verdict::{PaperValue, SummaryRow, Trend, Verdict};
use crate::reproduce::{Artifact, Context, Output};
use modik_plot::{Axis, LegendPosition, Plot, Series, Shape};

/// Registry entry.
pub const ARTIFACT: Artifact = Artifact {
    id: "fig4",
    title: "reconstruction error of the unit circle against t for dt = 0.1 and 0.001, \
            and its convergence in dt",
    paper_item: "Fig. 4",
    run,
};

/// The two steps the paper plots, with the mean first-order errors it prints
/// for them (Fig. 4 text).
const FIGURE_CASES: [(f64, &str); 2] = [(0.1, "0.1609"), (0.001, "0.0016")];
/// The sweep, 1-2-5 steps from 0.3 down to 1e-4; `--quick` stops at 1e-3.
const SWEEP_DTS: [f64; 12] = [
    0.3, 0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001, 5e-4, 2e-4, 1e-4,
];
const QUICK_SMALLEST_DT: f64 = 1e-3;
/// `--quick` keeps the rows of `error_vs_t.csv` at most this far apart in t
/// (every 10th sample at dt = 0.001), so the committed expected CSV stays
/// small; the plot and the means use every sample.
const QUICK_TABLE_SPACING_S: f64 = 0.01;
const MODES: [(Reconstruction, &str); 2] = [
    (Reconstruction::FirstOrder, "first_order"),
    (Reconstruction::Exact, "exact"),
];
/// SPEC §2: the exact reconstruction reproduces the circle to round-off.
const EXACT_MEAN_ERROR_BOUND_M: f64 = 1e-12;
/// `--check` tolerance of error columns: exact-mode errors are round-off
/// (1e-16…1e-13 m) without stable digits; 1e-12 m is the spec's bound.
const ERROR_TOLERANCE: Tolerance = Tolerance {
    abs: EXACT_MEAN_ERROR_BOUND_M,
    ..Tolerance::DEFAULT
};

fn replay(dt: f64, mode: Reconstruction) -> anyhow::Result<(Path, Replay)> {
    let path = Path::from_curve(&Circle::paper(), &Sampling::Step { dt })?;
    let map = map_path(&path, &MapSettings::fig4())?;
    let replay = map.replay(mode);
    Ok((path, replay))
}

fn run(context: &Context) -> anyhow::Result<Output> {
    let sweep: Vec<f64> = SWEEP_DTS
        .into_iter()
        .filter(|&dt| !context.quick || dt >= QUICK_SMALLEST_DT)
        .collect();
    let mut output = Output::default();
    output.parameter("curve", "unit circle (cos t, sin t, 0), 0 ≤ t < 2π (eq 49)");
    output.parameter("map_settings", MapSettings::fig4());
    output.parameter("figure_dts_s", FIGURE_CASES.map(|(dt, _)| dt));
    output.parameter("sweep_dts_s", &sweep);
    output.parameter("modes", MODES.map(|(_, name)| name));
    let table_spacing_s = if context.quick {
        QUICK_TABLE_SPACING_S
    } else {
        0.0
    };
    output.parameter("error_table_spacing_s", table_spacing_s);

    // Error against t (the figure).
    let mut error_table = Table::new("error_vs_t", &["mode", "dt_s", "k", "t_s", "error_m"])
        .with_tolerance("error_m", ERROR_TOLERANCE);
    let mut figure_series = Vec::new();
    let mut figure_means = Vec::new();
    for (mode, mode_name) in MODES {
        for (dt, printed) in FIGURE_CASES {
            let (path, replay) = replay(dt, mode)?;
            let times = path.times().unwrap_or_default();
            let stride = ((table_spacing_s / dt).round() as usize).max(1);
            let mut points = Vec::new();
            for (k, (&t, &error)) in times.iter().zip(&replay.error.per_sample_m).enumerate() {
                if k % stride == 0 {
                    error_table.push(vec![
                        mode_name.into(),
                        dt.into(),
                        k.into(),
                        t.into(),
                        error.into(),
                    ]);
                }
                points.push((t, error));
            }
            figure_series.push(Series::new(
                &format!("{mode_name}, dt = {dt}"),
                Shape::Line(points),
            ));
            figure_means.push((mode, dt, printed, replay.error.mean_m));
        }
    }
    output.tables.push(error_table);
    output.plots.push(Plot {
        name: "error_vs_t".to_owned(),
        title: "Fig. 4: reconstruction error of the unit circle (d = 1 m)".to_owned(),
        x: Axis::linear("t (s)"),
        y: Axis::log("error |ε_k| (m)"),
        series: figure_series,
        equal_aspect: false,
        legend: LegendPosition::MiddleRight,
    });

    // The dt sweep and its convergence order.
    let mut sweep_table = Table::new(
        "dt_sweep",
        &[
            "mode",
            "dt_s",
            "n_points",
            "mean_error_m",
            "max_error_m",
            "rms_error_m",
            "one_norm_error_m",
        ],
    );
    for column in [
        "mean_error_m",
        "max_error_m",
        "rms_error_m",
        "one_norm_error_m",
    ] {
        sweep_table = sweep_table.with_tolerance(column, ERROR_TOLERANCE);
    }
    let mut sweep_means = Vec::new();
    for (mode, mode_name) in MODES {
        let mut means = Vec::new();
        for &dt in &sweep {
            let (path, replay) = replay(dt, mode)?;
            let error = &replay.error;
            sweep_table.push(vec![
                mode_name.into(),
                dt.into(),
                path.point_count().into(),
                error.mean_m.into(),
                error.max_m.into(),
                error.rms_m.into(),
                error.one_norm_m.into(),
            ]);
            means.push(error.mean_m);
        }
        sweep_means.push((mode_name, means));
    }
    output.tables.push(sweep_table);
    let first_order_means = &sweep_means[0].1;
    let fit = LogLogFit::fit(&sweep, first_order_means)?;
    let fitted_line: Vec<(f64, f64)> = sweep
        .iter()
        .map(|&dt| (dt, (fit.intercept + fit.slope * dt.ln()).exp()))
        .collect();
    let mut sweep_series: Vec<Series> = sweep_means
        .iter()
        .map(|(mode_name, means)| {
            let points = sweep.iter().copied().zip(means.iter().copied()).collect();
            Series::new(&format!("{mode_name} ε_avg"), Shape::Circles(points))
        })
        .collect();
    sweep_series.push(Series::new(
        &format!("first_order fit, slope {:.3}", fit.slope),
        Shape::Line(fitted_line),
    ));
    output.plots.push(Plot {
        name: "dt_sweep".to_owned(),
        title: "Fig. 4 sweep: mean reconstruction error against dt".to_owned(),
        x: Axis::log("dt (s)"),
        y: Axis::log("mean error ε_avg (m)"),
        series: sweep_series,
        equal_aspect: false,
        legend: LegendPosition::MiddleRight,
    });

    // Summary: the paper's two numbers, the slope they imply, and exact mode.
    let paper_value = |(dt, printed): (f64, &str)| {
        PaperValue::printed(printed, &format!("Fig. 4 text, dt = {dt}"))
    };
    let [(coarse_dt, coarse), (fine_dt, fine)] = FIGURE_CASES;
    let paper_slope = PaperValue::derived(
        (paper_value((coarse_dt, coarse)).value() / paper_value((fine_dt, fine)).value()).ln()
            / (coarse_dt / fine_dt).ln(),
        &format!(
            "ln({coarse} / {fine}) / ln({coarse_dt} / {fine_dt}), the order the paper's two \
             values imply"
        ),
    );
    let slope_row = SummaryRow::against_paper(
        "first_order_convergence_slope",
        "1",
        fit.slope,
        &paper_slope,
        None,
    );
    let first_order_trend = Trend {
        holds: slope_row.verdict == Verdict::Reproduced,
        description: format!(
            "error first order in dt as in the paper: fitted slope {:.4} over dt = {}…{} vs \
             paper-implied {:.4}",
            fit.slope,
            sweep[0],
            sweep[sweep.len() - 1],
            paper_slope.value()
        ),
    };
    for (mode, dt, printed, mean) in figure_means {
        let row = match mode {
            Reconstruction::FirstOrder => {
                let paper = paper_value((dt, printed));
                SummaryRow::against_paper(
                    &format!("first_order_mean_error_dt_{dt}"),
                    "m",
                    mean,
                    &paper,
                    Some(first_order_trend.clone()),
                )
            }
            Reconstruction::Exact => SummaryRow::against_spec(
                &format!("exact_mean_error_dt_{dt}"),
                "m",
                mean,
                0.0,
                EXACT_MEAN_ERROR_BOUND_M,
                "SPEC §2: Exact mode reproduces the path to round-off, mean ≤ 1e-12 m",
            ),
        };
        output.summary.push(row);
    }
    output.summary.push(slope_row);
    Ok(output)
}
