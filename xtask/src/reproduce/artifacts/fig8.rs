//! Fig. 8: the original path, the 6-DOF arm's path, `p − ε_6` and
//! `p − ε_simple`, with the error transported from the simple robot to the
//! arm by eqs 37–40 (SPEC §7).

use modik_geometry::Pose;
use modik_geometry::nalgebra::{Point3, Vector3};
use modik_mapping::{
    MappingSettings, PAPER_ARM_Q_START, Task, paper_arm, paper_arm_task_curve, track,
};
use modik_modular::{Catalog, Configuration, simple_robot_poses};
use modik_path::{Path, Sampling};
use modik_search::{ArmMapping, EvaluationSettings, Evaluator, map_onto_arm};
use modik_transport::{RobotAlongPath, measured_error, transported_error};

use crate::reproduce::table::{Table, Tolerance};
use crate::reproduce::verdict::SummaryRow;
use crate::reproduce::{Artifact, Context, Output};
use modik_plot::{Axis, LegendPosition, Plot, Series, Shape};

/// Registry entry.
pub const ARTIFACT: Artifact = Artifact {
    id: "fig8",
    title: "path following of the simple robot and the 6-DOF arm, with error transported \
            between them",
    paper_item: "Fig. 8, eqs 37–40",
    run,
};

/// SPEC §6: the arm's task path at dt = 0.001 (1048 samples).
const DT_S: f64 = 1e-3;
/// The simple robot with all four modules (the paper's Fig. 8 case).
const SIMPLE_CONFIGURATION: &str = "(1234)";
/// SPEC §7 / issue: the transported error equals the measured one to 1e-12 m.
const TRANSPORT_IDENTITY_BOUND_M: f64 = 1e-12;
/// A position difference invisible in Fig. 8 (a 0.5 m path): 0.1 mm.
const VISIBLE_M: f64 = 1e-4;
/// `--check` tolerance of position and error columns: Newton residuals and
/// transport differences are round-off (≤ 1e-11 m) without stable digits.
const POSITION_TOLERANCE: Tolerance = Tolerance {
    abs: 1e-11,
    ..Tolerance::DEFAULT
};

fn run(_context: &Context) -> anyhow::Result<Output> {
    let mut output = Output::default();
    output.parameter(
        "curve",
        "C + S (cos t, sin t, sin 15t), S = 0.25 m, C = (0.6, -0.25, 0.3) m (SPEC §6)",
    );
    output.parameter("dt_s", DT_S);
    output.parameter("simple_configuration", SIMPLE_CONFIGURATION);
    output.parameter(
        "arm_mode",
        "the paper's pipeline: the simple robot (1234)'s tool increments and rotary turns as \
         the arm's task (position from the arm's start, Σ z-joints and Σ y-joints from their \
         start sums, eq 28), one damped (λ = 1e-4) minimum-norm step per sample with error \
         feedback and a null-space drift to the start posture (gain 0.1); min-norm Newton to \
         1e-9 m on the same path is the reference",
    );
    output.parameter("q_start_rad", PAPER_ARM_Q_START);

    let path = Path::from_curve(&paper_arm_task_curve(), &Sampling::Step { dt: DT_S })?;
    let points = path.points();

    // The simple robot (1234): the simple-IK step along the path, the path
    // point as its tool (Table 4's placement).
    let catalog = Catalog::simple_robot();
    let configuration = Configuration::parse(&catalog, SIMPLE_CONFIGURATION)?;
    let evaluator = Evaluator::new(&catalog, &path, &EvaluationSettings::simple_robot())?;
    let simple_followed = evaluator.follow(&configuration, None)?;
    let simple_chain = &simple_followed.placed.chain;
    let simple_run = &simple_followed.run;
    let simple_poses = simple_robot_poses(simple_chain, &simple_run.trajectory);
    let pose_replay_gap_m = simple_poses
        .iter()
        .zip(&simple_run.generated)
        .map(|(pose, generated)| (pose.translation.vector - generated.coords).norm())
        .fold(0.0, f64::max);
    let simple = RobotAlongPath::new(simple_poses, Point3::origin())?;

    // The arm: the simple robot's increments and turns mapped onto it
    // (the paper's pipeline, eqs 23–36), against Newton on the same path.
    let arm_chain = paper_arm();
    let mapping = ArmMapping::paper(PAPER_ARM_Q_START.to_vec());
    let trajectory = map_onto_arm(&simple_followed, &arm_chain, &mapping)?.trajectory;
    let newton = track(
        &arm_chain,
        &Task::from_path(&path),
        &PAPER_ARM_Q_START,
        &MappingSettings::reference(),
    )?;
    let arm_poses: Vec<Pose> = trajectory
        .joint_rows()
        .map(|q| arm_chain.forward_kinematics(q))
        .collect();
    let pipeline = trajectory.summary();
    let newton_summary = newton.summary();
    let angle_sum_max_rad = trajectory
        .steps()
        .iter()
        .map(|s| s.angle_sum_error_rad)
        .fold(0.0, f64::max);
    let arm = RobotAlongPath::new(arm_poses.clone(), Point3::origin())?;

    let eps_simple = measured_error(points, &simple)?;
    let eps_arm = measured_error(points, &arm)?;
    let eps_transported = transported_error(points, &simple, &eps_simple, &arm)?;
    let identity_gap_m = eps_transported
        .iter()
        .zip(&eps_arm)
        .flat_map(|(a, b)| (a - b).iter().map(|x| x.abs()).collect::<Vec<_>>())
        .fold(0.0, f64::max);

    let mut table = Table::new("paths", &["series", "k", "t_s", "x_m", "y_m", "z_m"]);
    for column in ["x_m", "y_m", "z_m"] {
        table = table.with_tolerance(column, POSITION_TOLERANCE);
    }
    let times = path.times().unwrap_or_default();
    let series: [(&str, Vec<Point3<f64>>); 4] = [
        ("original", points.to_vec()),
        (
            "arm",
            arm_poses
                .iter()
                .map(|p| Point3::from(p.translation.vector))
                .collect(),
        ),
        (
            "p_minus_eps_arm",
            points
                .iter()
                .zip(&eps_transported)
                .map(|(p, e)| p - e)
                .collect(),
        ),
        (
            "p_minus_eps_simple",
            points.iter().zip(&eps_simple).map(|(p, e)| p - e).collect(),
        ),
    ];
    let mut plot_series = Vec::new();
    for (name, values) in &series {
        for (k, v) in values.iter().enumerate() {
            table.push(vec![
                (*name).into(),
                k.into(),
                times[k].into(),
                v.x.into(),
                v.y.into(),
                v.z.into(),
            ]);
        }
        let xz = values.iter().map(|v| (v.x, v.z)).collect();
        plot_series.push(Series::new(name, Shape::Line(xz)));
    }
    output.tables.push(table);
    output.plots.push(Plot {
        name: "paths_xz".to_owned(),
        title: "Fig. 8: path following, x–z projection".to_owned(),
        x: Axis::linear("x (m)"),
        y: Axis::linear("z (m)"),
        series: plot_series,
        equal_aspect: false,
        legend: LegendPosition::MiddleRight,
    });

    let mean_norm = |errors: &[Vector3<f64>]| {
        errors.iter().map(|e| e.norm()).sum::<f64>() / errors.len() as f64
    };
    output.summary.push(SummaryRow::against_spec(
        "transport_identity_max_abs",
        "m",
        identity_gap_m,
        0.0,
        TRANSPORT_IDENTITY_BOUND_M,
        "SPEC §7: the transported error equals the directly measured 6-DOF error to round-off",
    ));
    output.summary.push(SummaryRow::against_spec(
        "simple_pose_replay_max_abs",
        "m",
        pose_replay_gap_m,
        0.0,
        TRANSPORT_IDENTITY_BOUND_M,
        "the simple robot's forward kinematics at its reported joint values reproduces its \
         reported path",
    ));
    output.summary.push(SummaryRow::against_spec(
        "arm_newton_mean_error",
        "m",
        newton_summary.error.mean_m,
        0.0,
        1e-9,
        "SPEC §6: Newton to 1e-9 m per sample on the same path, the reference",
    ));
    let jump = simple_run.max_joint_jump();
    let jump_text = jump.map_or_else(String::new, |j| {
        format!(
            "; the simple robot's largest joint change between samples is {:.3e} ({}) at \
             sample {}",
            j.size, simple_run.joint_names[j.joint], j.sample
        )
    });
    output.summary.push(SummaryRow::against_spec(
        "arm_pipeline_mean_error",
        "m",
        pipeline.error.mean_m,
        newton_summary.error.mean_m,
        VISIBLE_M,
        "the paper's pipeline (the simple robot's increments and turns mapped onto the arm, \
         angle sums of eq 28, null-space posture, one damped closed-loop step per sample) \
         against Newton on the same path, within 0.1 mm (no visible difference in Fig. 8); \
         SPEC §6's position-only closed loop has mean 6.57e-6 m",
    ));
    output.summary.push(SummaryRow::against_spec(
        "arm_pipeline_max_error",
        "m",
        pipeline.error.max_m,
        newton_summary.error.max_m,
        VISIBLE_M,
        &format!(
            "the pipeline's largest position error against Newton's, at sample {} (one \
             step per sample falls behind where the angle sums ask for a fast turn){jump_text}",
            pipeline.error.max_index
        ),
    ));
    output.summary.push(SummaryRow::against_spec(
        "arm_pipeline_angle_sum_error",
        "rad",
        angle_sum_max_rad,
        0.0,
        1e-4,
        "the arm's z- and y-joint sums follow the simple robot's θ_z and θ_x (eq 28) to \
         the closed loop's one-step accuracy",
    ));
    output.summary.push(SummaryRow::against_spec(
        "simple_mean_error",
        "m",
        mean_norm(&eps_simple),
        0.0,
        1e-12,
        "SPEC §4: with all four modules the simple robot reproduces the path",
    ));
    Ok(output)
}
