//! The simple robot's poses along a run (`T_s(t)` of eqs 37–40).
#![allow(clippy::unwrap_used, missing_docs)]

use modik_modular::{
    Aim, BranchRule, Catalog, JointStart, ModularRobot, Placement, follow_simple,
    simple_robot_poses,
};
use modik_path::{CurvedSinusoid, Path, Sampling};
use modik_testkit::tol;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// One pose per sample, each carrying the tool to the run's generated
    /// point: the poses are the forward kinematics the run reports.
    #[test]
    fn every_pose_carries_the_tool_to_the_generated_point(
        index in 0usize..64,
        points in 2usize..60,
        by_increment in any::<bool>(),
    ) {
        let catalog = Catalog::simple_robot();
        let configuration = catalog.configurations().nth(index).unwrap();
        let robot = ModularRobot::new(&catalog, &configuration).unwrap();
        let path = Path::from_curve(&CurvedSinusoid::paper(), &Sampling::Count { n: points }).unwrap();
        let q = JointStart::Lower.resolve(&robot).unwrap();
        let placed = Placement::ToolAtPath.place(robot.chain(), &path, &q).unwrap();
        let aim = if by_increment { Aim::Increment } else { Aim::Target };
        let run = follow_simple(&robot, &placed, &q, BranchRule::SmallestMagnitude, aim).unwrap();
        let poses = simple_robot_poses(&placed.chain, &run.trajectory);
        prop_assert_eq!(poses.len(), points);
        for (k, (pose, generated)) in poses.iter().zip(&run.generated).enumerate() {
            let gap = (pose.translation.vector - generated.coords).norm();
            prop_assert!(gap <= tol::REPLAY, "{configuration:?} sample {k}: {gap:e}");
        }
    }
}
