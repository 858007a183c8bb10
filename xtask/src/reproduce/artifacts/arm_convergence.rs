//! The arm's tracking error against dt (SPEC §6): open loop and closed loop
//! (one damped step per sample) and min-norm Newton on the SPEC §6 arm and task
//! path, with the fitted convergence orders and the peer benchmarks' reference
//! numbers.

use modik_mapping::{
    MappingSettings, PAPER_ARM_Q_START, Task, Trajectory, paper_arm, paper_arm_task_curve, track,
};
use modik_path::{LogLogFit, Path, Sampling};

/// The peer benchmarks' reference numbers (SPEC §6): one copy, kept beside
/// the mapping crate's conformance test that checks them too.
#[path = "../../../../crates/modik-mapping/tests/peer/mod.rs"]
mod peer;

use crate::reproduce::table::{Table, Tolerance};
use crate::reproduce::verdict::SummaryRow;
use crate::reproduce::{Artifact, Context, Output};
use modik_plot::{Axis, LegendPosition, Plot, Series, Shape};

/// Registry entry.
pub const ARTIFACT: Artifact = Artifact {
    id: "arm_convergence",
    title: "6-DOF arm tracking error against dt: open loop, closed loop and Newton, \
            with fitted orders",
    paper_item: "Fig. 3, eqs 29–36 (SPEC §6)",
    run,
};

/// The sweep; `--quick` stops at 1e-3.
const SWEEP_DTS: [f64; 7] = [0.01, 0.005, 0.002, 0.001, 5e-4, 2e-4, 1e-4];
const QUICK_SMALLEST_DT: f64 = 1e-3;
/// The step of SPEC §6's reference numbers (1048 samples).
const REFERENCE_DT: f64 = 1e-3;
/// `--quick` keeps every 10th sample of `error_vs_t.csv`.
const QUICK_TABLE_STRIDE: usize = 10;

/// A named constructor of the settings of one mode.
type ModeSettings = fn() -> MappingSettings;

/// The modes, with the settings SPEC §6 states for each.
const MODES: [(&str, ModeSettings); 3] = [
    ("open_loop", MappingSettings::reference_open_loop),
    ("closed_loop", MappingSettings::reference_closed_loop),
    ("newton", MappingSettings::reference),
];

/// The step of the peer benchmarks' fine closed-loop figure
/// ([`peer::CLOSED_LOOP_MEAN_FINE_M`]).
const FINE_DT: f64 = 1e-4;
/// The acceptance of the peer benchmarks' mean errors: 10 %.
const PEER_RELATIVE_TOLERANCE: f64 = 0.1;
/// Fitted orders: 1 (open) and 2 (closed), within 0.1.
const ORDER_TOLERANCE: f64 = 0.1;
const JOINT_GAP_TOLERANCES_RAD: [(usize, f64); 2] = [(1, 1e-9), (1047, 1e-6)];
/// `--check` tolerance of error columns: Newton's residuals (≈ 1e-11 m) are
/// round-off without stable digits; every other error is above 1e-8 m.
const ERROR_TOLERANCE: Tolerance = Tolerance {
    abs: 1e-12,
    ..Tolerance::DEFAULT
};

fn run_mode(settings: &MappingSettings, dt: f64) -> anyhow::Result<(Path, Trajectory)> {
    let path = Path::from_curve(&paper_arm_task_curve(), &Sampling::Step { dt })?;
    let trajectory = track(
        &paper_arm(),
        &Task::from_path(&path),
        &PAPER_ARM_Q_START,
        settings,
    )?;
    Ok((path, trajectory))
}

fn max_gap(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn run(context: &Context) -> anyhow::Result<Output> {
    let sweep: Vec<f64> = SWEEP_DTS
        .into_iter()
        .filter(|&dt| !context.quick || dt >= QUICK_SMALLEST_DT)
        .collect();
    let mut output = Output::default();
    output.parameter("arm", "SPEC §6 arm, l = (0.3, 0.4, 0.35, 0.1, 0.1, 0.05) m");
    output.parameter(
        "task",
        "C + S (cos t, sin t, sin 15t), S = 0.25 m, C = (0.6, -0.25, 0.3) m, π/3 ≤ t < 2π/3",
    );
    output.parameter("q_start_rad", PAPER_ARM_Q_START);
    output.parameter("sweep_dts_s", &sweep);
    for (name, settings) in MODES {
        output.parameter(&format!("{name}_config"), settings());
    }

    // The dt sweep.
    let mut sweep_table = Table::new(
        "dt_sweep",
        &[
            "mode",
            "dt_s",
            "n_points",
            "mean_error_m",
            "max_error_m",
            "rms_error_m",
            "total_iterations",
            "min_sigma_m",
        ],
    );
    for column in ["mean_error_m", "max_error_m", "rms_error_m"] {
        sweep_table = sweep_table.with_tolerance(column, ERROR_TOLERANCE);
    }
    let mut means = Vec::new();
    let mut reference_runs = Vec::new();
    for (name, settings) in MODES {
        let settings = settings();
        let mut mode_means = Vec::new();
        for &dt in &sweep {
            let (path, trajectory) = run_mode(&settings, dt)?;
            let summary = trajectory.summary();
            sweep_table.push(vec![
                name.into(),
                dt.into(),
                path.point_count().into(),
                summary.error.mean_m.into(),
                summary.error.max_m.into(),
                summary.error.rms_m.into(),
                summary.total_iterations.into(),
                summary.min_sigma.into(),
            ]);
            mode_means.push(summary.error.mean_m);
            if dt == REFERENCE_DT {
                reference_runs.push((name, path, trajectory));
            }
        }
        means.push((name, mode_means));
    }
    output.tables.push(sweep_table);

    // Error against t at the reference step.
    let stride = if context.quick { QUICK_TABLE_STRIDE } else { 1 };
    let mut error_table = Table::new("error_vs_t", &["mode", "k", "t_s", "error_m"])
        .with_tolerance("error_m", ERROR_TOLERANCE);
    let mut error_series = Vec::new();
    for (name, path, trajectory) in &reference_runs {
        let times = path.times().unwrap_or_default();
        let mut points = Vec::new();
        for (k, (&t, step)) in times.iter().zip(trajectory.steps()).enumerate() {
            if k % stride == 0 {
                error_table.push(vec![
                    (*name).into(),
                    k.into(),
                    t.into(),
                    step.position_error_m.into(),
                ]);
            }
            // Sample 0 of a closed-loop run can be exact; a log axis needs > 0.
            if step.position_error_m > 0.0 {
                points.push((t, step.position_error_m));
            }
        }
        error_series.push(Series::new(name, Shape::Line(points)));
    }
    output.tables.push(error_table);
    output.plots.push(Plot {
        name: "error_vs_t".to_owned(),
        title: format!("arm tracking error |p(q_k) − x_k| at dt = {REFERENCE_DT}"),
        x: Axis::linear("t (s)"),
        y: Axis::log("error (m)"),
        series: error_series,
        equal_aspect: false,
        legend: LegendPosition::MiddleRight,
    });

    // Fitted orders of the one-step modes.
    let mut sweep_series = Vec::new();
    let mut orders = Vec::new();
    for (name, mode_means) in &means {
        let points = sweep
            .iter()
            .copied()
            .zip(mode_means.iter().copied())
            .collect();
        sweep_series.push(Series::new(
            &format!("{name} mean error"),
            Shape::Circles(points),
        ));
        if *name == "newton" {
            continue;
        }
        let fit = LogLogFit::fit(&sweep, mode_means)?;
        let line = sweep
            .iter()
            .map(|&dt| (dt, (fit.intercept + fit.slope * dt.ln()).exp()))
            .collect();
        sweep_series.push(Series::new(
            &format!("{name} fit, slope {:.3}", fit.slope),
            Shape::Line(line),
        ));
        orders.push((*name, fit.slope));
    }
    output.plots.push(Plot {
        name: "dt_sweep".to_owned(),
        title: "arm mean tracking error against dt".to_owned(),
        x: Axis::log("dt (s)"),
        y: Axis::log("mean error (m)"),
        series: sweep_series,
        equal_aspect: false,
        legend: LegendPosition::LowerRight,
    });

    // Summary rows: the spec's reference numbers (the paper gives none).
    let mean_at = |mode: &str, dt: f64| {
        let index = sweep.iter().position(|&d| d == dt)?;
        let (_, mode_means) = means.iter().find(|(name, _)| *name == mode)?;
        Some(mode_means[index])
    };
    let missing = |what: &str| anyhow::anyhow!("{what} missing from the sweep");
    for (mode, reference) in [
        ("open_loop", peer::OPEN_LOOP_MEAN_M),
        ("closed_loop", peer::CLOSED_LOOP_MEAN_M),
    ] {
        let mean = mean_at(mode, REFERENCE_DT).ok_or_else(|| missing(mode))?;
        output.summary.push(SummaryRow::against_spec(
            &format!("{mode}_mean_error_dt_{REFERENCE_DT}"),
            "m",
            mean,
            reference,
            PEER_RELATIVE_TOLERANCE * reference,
            "SPEC §6, peer benchmarks, one damped step per sample, λ = 1e-4 m",
        ));
    }
    if let Some(mean) = mean_at("closed_loop", FINE_DT) {
        output.summary.push(SummaryRow::against_spec(
            &format!("closed_loop_mean_error_dt_{FINE_DT}"),
            "m",
            mean,
            peer::CLOSED_LOOP_MEAN_FINE_M,
            PEER_RELATIVE_TOLERANCE * peer::CLOSED_LOOP_MEAN_FINE_M,
            "SPEC §6, peer benchmarks",
        ));
    }
    for ((mode, order), expected) in orders.into_iter().zip([1.0, 2.0]) {
        output.summary.push(SummaryRow::against_spec(
            &format!("{mode}_order"),
            "1",
            order,
            expected,
            ORDER_TOLERANCE,
            &format!(
                "SPEC §6: fitted log–log slope over dt = {}…{}",
                sweep[0],
                sweep[sweep.len() - 1]
            ),
        ));
    }
    let (_, _, newton) = reference_runs
        .iter()
        .find(|(name, _, _)| *name == "newton")
        .ok_or_else(|| missing("newton"))?;
    let newton_tol_m = MappingSettings::reference().newton.position_tol_m;
    output.summary.push(SummaryRow::against_spec(
        &format!("newton_max_error_dt_{REFERENCE_DT}"),
        "m",
        newton.summary().error.max_m,
        0.0,
        newton_tol_m,
        "SPEC §6: min-norm Newton stops below 1e-9 m at every sample",
    ));
    output.summary.push(SummaryRow::against_spec(
        "newton_iterations_sample_1",
        "1",
        newton.steps()[1].iterations as f64,
        2.0,
        0.0,
        "SPEC §6: sample 1 is reached in 2 steps",
    ));
    let mut joints_table = Table::new(
        "newton_reference_joints",
        &["sample", "joint", "q_rad", "peer_q_rad", "gap_rad"],
    );
    for ((sample, tolerance), reference) in JOINT_GAP_TOLERANCES_RAD
        .into_iter()
        .zip([peer::NEWTON_Q_SAMPLE_1, peer::NEWTON_Q_SAMPLE_1047])
    {
        let q = newton.joints(sample);
        for (joint, (&ours, &theirs)) in q.iter().zip(&reference).enumerate() {
            joints_table.push(vec![
                sample.into(),
                joint.into(),
                ours.into(),
                theirs.into(),
                (ours - theirs).into(),
            ]);
        }
        output.summary.push(SummaryRow::against_spec(
            &format!("newton_joint_gap_sample_{sample}"),
            "rad",
            max_gap(q, &reference),
            0.0,
            tolerance,
            "SPEC §6: largest joint difference from the peer's min-norm Newton",
        ));
    }
    output.tables.push(
        joints_table
            .with_tolerance("q_rad", ERROR_TOLERANCE)
            .with_tolerance("gap_rad", ERROR_TOLERANCE),
    );
    Ok(output)
}
