//! The three-stage robot on the planar sinusoid (SPEC §5, Table 2).
#![allow(clippy::unwrap_used, missing_docs)]

use modik_geometry::nalgebra::{Point3, Vector3};
use modik_modular::{
    Aim, Catalog, Configuration, ConfigurationRun, JointStart, ModularRobot, Placement,
    follow_planar,
};
use modik_path::{Interval, MapSettings, Path, PlanarSinusoid, PlaneNormal, Sampling, map_path};
use modik_testkit::tol;

fn robot(label: &str) -> ModularRobot {
    let catalog = Catalog::three_stage_robot();
    ModularRobot::new(&catalog, &Configuration::parse(&catalog, label).unwrap()).unwrap()
}

/// The sinusoid of Eqs. (51)–(52) through `p1`, over 1 m of x.
fn sinusoid(p1: Point3<f64>, n: usize) -> Path {
    let curve = PlanarSinusoid::paper(p1, Interval::new(p1.x, p1.x + 1.0));
    Path::from_curve(&curve, &Sampling::Count { n }).unwrap()
}

fn follow(robot: &ModularRobot, start: JointStart, path: &Path) -> ConfigurationRun {
    let settings = MapSettings {
        com_distance_m: 0.0475,
        normal: PlaneNormal::Given(Vector3::y_axis()),
    };
    let map = map_path(path, &settings).unwrap();
    let q = start.resolve(robot).unwrap();
    let placed = Placement::PathAtTool
        .place(robot.chain(), path, &q)
        .unwrap();
    let run = follow_planar(robot, &placed, &q, &map, Aim::Target).unwrap();
    // The law every follower keeps: the reported path is the forward
    // kinematics of the reported joint values.
    for k in 0..run.trajectory.sample_count() {
        let fk = placed.chain.forward_kinematics(run.trajectory.sample(k));
        let gap = (fk.translation.vector - run.generated[k].coords).norm();
        assert!(gap <= tol::REPLAY, "sample {k}: {gap}");
    }
    run
}

/// The sinusoid through the robot's start (Eq. (52)'s insertion point), followed.
fn run(robot: &ModularRobot, start: JointStart, n: usize) -> (Path, ConfigurationRun) {
    let q0 = start.resolve(robot).unwrap();
    let p1 = Point3::from(robot.chain().forward_kinematics(&q0).translation.vector);
    let path = sinusoid(p1, n);
    let run = follow(robot, start, &path);
    (path, run)
}

#[test]
fn starting_d2_at_mid_range_follows_the_sinusoid_exactly() {
    let robot = robot("1-2-3");
    let start = JointStart::Values(vec![0.0, 0.0, 0.075, 0.0]);
    for n in [10, 100] {
        let (_, run) = run(&robot, start.clone(), n);
        assert!(
            run.error.max_m <= tol::REPLAY,
            "n = {n}: {}",
            run.error.max_m
        );
        assert_eq!(run.generated.len(), n);
    }
}

#[test]
fn from_the_home_pose_only_the_stretch_below_the_start_is_missed() {
    let robot = robot("1-2-3");
    let (path, run) = run(&robot, JointStart::Lower, 100);
    let start_z = path.points()[0].z;
    assert!(run.error.max_m > 1e-3);
    for (k, (&e, p)) in run.error.per_sample_m.iter().zip(path.points()).enumerate() {
        if e > tol::REPLAY {
            assert!(p.z < start_z, "sample {k} above the start has error {e}");
            assert!(
                e <= start_z - p.z + tol::REPLAY,
                "sample {k}: {e} > {}",
                start_z - p.z
            );
        }
    }
    // d2 never leaves its range.
    for k in 0..run.trajectory.sample_count() {
        assert!((0.0..=0.15).contains(&run.trajectory.sample(k)[2]));
    }
}

#[test]
fn the_x_translation_is_shared_in_proportion_to_the_ranges() {
    let robot = robot("1-2-3");
    let (_, run) = run(&robot, JointStart::Values(vec![0.0, 0.0, 0.075, 0.0]), 40);
    let last = run.trajectory.sample(run.trajectory.sample_count() - 1);
    // a1 : a2 = 1.0 : 0.15.
    assert!(
        (last[0] * 0.15 - last[1] * 1.0).abs() <= tol::COMPOSE,
        "{last:?}"
    );
}

#[test]
fn the_rotation_follows_the_tangent_whatever_the_slot() {
    let pi = std::f64::consts::PI;
    let path = sinusoid(Point3::new(0.31, 0.3, 1.95), 40);
    let first = follow(
        &robot("3-1-2"),
        JointStart::Values(vec![pi, 0.0, 0.0, 0.075]),
        &path,
    );
    let last = follow(
        &robot("1-2-3"),
        JointStart::Values(vec![0.0, 0.0, 0.075, pi]),
        &path,
    );
    for k in 0..first.trajectory.sample_count() {
        let (a, b) = (first.trajectory.sample(k)[0], last.trajectory.sample(k)[3]);
        assert!((a - b).abs() <= tol::COMPOSE, "sample {k}: {a} vs {b}");
    }
    assert!(first.trajectory.displacement(20, 0).abs() > 1e-3);
}
