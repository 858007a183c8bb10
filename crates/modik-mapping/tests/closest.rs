//! The exact tracker: ranges enforced, the closest point where a target is
//! out of reach, and errors and singular values that are those of the
//! reported joints.
#![allow(clippy::unwrap_used, missing_docs)]

use modik_geometry::{ChainDescription, ChainElement};
use modik_mapping::nalgebra::{Point3, Vector3};
use modik_mapping::{
    Chain, ClosestSample, ClosestSettings, Error, PAPER_ARM_Q_START, SampleStatus, paper_arm,
    paper_arm_task_curve, track_closest, track_closest_while,
};
use modik_path::{Path, Sampling};
use modik_testkit::tol;
use proptest::prelude::*;

fn chain(elements: Vec<ChainElement>) -> Chain {
    Chain::try_from(ChainDescription { elements }).unwrap()
}

fn slide(axis: [f64; 3], limits_m: Option<[f64; 2]>) -> ChainElement {
    ChainElement::Prismatic {
        name: "s".into(),
        axis,
        limits_m,
    }
}

fn hinge(axis: [f64; 3]) -> ChainElement {
    ChainElement::Revolute {
        name: "r".into(),
        axis,
        limits_rad: None,
    }
}

fn link(x: f64, y: f64, z: f64) -> ChainElement {
    ChainElement::Fixed {
        translation_m: [x, y, z],
        rotation_vector_rad: [0.0; 3],
    }
}

/// The smallest singular value of the position Jacobian (the `min(3, n)`-th)
/// by nalgebra's SVD, an independent reference.
fn reference_sigma_min(chain: &Chain, q: &[f64]) -> f64 {
    let position = chain.jacobian(q).fixed_rows::<3>(3).into_owned();
    position
        .svd(false, false)
        .singular_values
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_arm_follows_its_task_path_and_reports_true_numbers() {
    let arm = paper_arm();
    let path = Path::from_curve(&paper_arm_task_curve(), &Sampling::Step { dt: 0.001 }).unwrap();
    let track = track_closest(
        &arm,
        path.points(),
        &PAPER_ARM_Q_START,
        &ClosestSettings::reference(),
    )
    .unwrap();
    assert_eq!(track.len(), 1048);
    for (k, sample) in track.samples().iter().enumerate() {
        assert_eq!(sample.status, SampleStatus::Reached, "sample {k}");
        let q = track.joints(k);
        let tool = arm.forward_kinematics(q).translation.vector;
        assert_eq!(sample.error_m, (path.points()[k].coords - tool).norm());
        assert!(sample.error_m < 1e-9);
        let reference = reference_sigma_min(&arm, q);
        // Gram eigenvalues: relative accuracy better than 1e-7.
        assert!(
            (sample.sigma_min - reference).abs() <= 1e-7 * reference,
            "sample {k}"
        );
    }
}

#[test]
fn a_run_stopped_early_is_the_full_run_cut_there() {
    let arm = paper_arm();
    let path = Path::from_curve(&paper_arm_task_curve(), &Sampling::Step { dt: 0.01 }).unwrap();
    let settings = ClosestSettings::reference();
    let full = track_closest(&arm, path.points(), &PAPER_ARM_Q_START, &settings).unwrap();
    let mut seen = Vec::new();
    let cut = track_closest_while(
        &arm,
        path.points(),
        &PAPER_ARM_Q_START,
        &settings,
        &mut |t| {
            seen.push(t.len());
            if t.len() == 17 {
                std::ops::ControlFlow::Break(())
            } else {
                std::ops::ControlFlow::Continue(())
            }
        },
    )
    .unwrap();
    // Asked after every sample, from the first, until it said stop.
    assert_eq!(seen, (1..=17).collect::<Vec<_>>());
    assert_eq!(cut.len(), 17);
    // The same computation up to the cut: equal bit for bit, but for the
    // singular values, which only a complete run computes.
    assert_eq!(cut.joint_values(), &full.joint_values()[..17 * arm.dof()]);
    assert_eq!(cut.achieved_m(), &full.achieved_m()[..17]);
    for (stopped, complete) in cut.samples().iter().zip(full.samples()) {
        assert!(stopped.sigma_min.is_nan());
        assert!(complete.sigma_min.is_finite());
        let without_sigma = ClosestSample {
            sigma_min: complete.sigma_min,
            ..*stopped
        };
        assert_eq!(&without_sigma, complete);
    }
    // Run to the end, the same as track_closest, singular values included;
    // a stop asked after the last sample stops nothing.
    let n = path.points().len();
    let whole = track_closest_while(
        &arm,
        path.points(),
        &PAPER_ARM_Q_START,
        &settings,
        &mut |t| {
            if t.len() == n {
                std::ops::ControlFlow::Break(())
            } else {
                std::ops::ControlFlow::Continue(())
            }
        },
    )
    .unwrap();
    assert_eq!(whole, full);
}

#[test]
fn singular_values_of_one_two_and_rank_deficient_chains_are_exact() {
    let chains = [
        chain(vec![slide([1.0, 0.0, 0.0], None)]),
        chain(vec![
            hinge([0.0, 0.0, 1.0]),
            link(0.5, 0.0, 0.0),
            slide([0.0, 1.0, 1.0], None),
        ]),
        // Two parallel slides and a third: rank 2, σ_min = 0.
        chain(vec![
            slide([1.0, 0.0, 0.0], None),
            slide([1.0, 0.0, 0.0], None),
            slide([0.0, 0.0, 1.0], None),
        ]),
        // Nearly parallel slides: σ_min ≈ 1e-6, where the Gram matrix loses it.
        chain(vec![
            slide([1.0, 0.0, 0.0], None),
            slide([1.0, 1e-6, 0.0], None),
            hinge([0.0, 1.0, 0.0]),
            link(0.3, 0.0, 0.0),
        ]),
    ];
    for (c, chain) in chains.iter().enumerate() {
        let q = vec![0.1; chain.dof()];
        let tool = chain.forward_kinematics(&q).translation.vector;
        let targets = [
            Point3::from(tool),
            Point3::from(tool + Vector3::new(0.01, 0.02, -0.01)),
        ];
        let track = track_closest(chain, &targets, &q, &ClosestSettings::reference()).unwrap();
        for (k, sample) in track.samples().iter().enumerate() {
            let reference = reference_sigma_min(chain, track.joints(k));
            // Closed forms and faer's SVD: to rounding of σ_max.
            assert!(
                (sample.sigma_min - reference).abs() <= 16.0 * f64::EPSILON * (1.0 + reference),
                "chain {c} sample {k}: {} vs {reference}",
                sample.sigma_min
            );
        }
    }
}

#[test]
fn a_target_off_a_slide_s_line_is_met_at_its_closest_point() {
    // One slide along x within [0, 1]: the closest point to (2, 0.3, 0) is
    // the end of the range at x = 1, at distance √(1 + 0.09).
    let chain = chain(vec![slide([1.0, 0.0, 0.0], Some([0.0, 1.0]))]);
    let targets = [
        Point3::new(0.5, 0.3, 0.0),
        Point3::new(2.0, 0.3, 0.0),
        Point3::new(-1.0, 0.0, 0.4),
    ];
    let track = track_closest(&chain, &targets, &[0.0], &ClosestSettings::reference()).unwrap();
    let expected = [
        (0.5, 0.3),
        (1.0, (1.0f64 + 0.09).sqrt()),
        (0.0, (1.0f64 + 0.16).sqrt()),
    ];
    for (k, (sample, (x, distance))) in track.samples().iter().zip(expected).enumerate() {
        assert_eq!(sample.status, SampleStatus::Closest, "sample {k}");
        assert!(
            (track.joints(k)[0] - x).abs() <= tol::REPLAY,
            "sample {k}: {:?}",
            track.joints(k)
        );
        assert!(
            (sample.error_m - distance).abs() <= tol::REPLAY,
            "sample {k}: {}",
            sample.error_m
        );
    }
    // A range held the slide at samples 1 and 2, off their targets.
    assert_eq!(track.limited_samples(), [1, 2]);
}

#[test]
fn every_joint_stays_in_its_range() {
    // A planar two-link arm with its elbow limited to [0, 0.5] rad, asked to
    // go round a circle that needs the elbow far beyond.
    let chain = chain(vec![
        hinge([0.0, 0.0, 1.0]),
        link(0.5, 0.0, 0.0),
        ChainElement::Revolute {
            name: "elbow".into(),
            axis: [0.0, 0.0, 1.0],
            limits_rad: Some([0.0, 0.5]),
        },
        link(0.4, 0.0, 0.0),
    ]);
    let targets: Vec<Point3<f64>> = (0..50)
        .map(|k| {
            let t = k as f64 / 49.0 * std::f64::consts::PI;
            Point3::new(0.9 - 0.6 * (1.0 - t.cos()), 0.6 * t.sin(), 0.0)
        })
        .collect();
    let track =
        track_closest(&chain, &targets, &[0.0, 0.0], &ClosestSettings::reference()).unwrap();
    for (k, target) in targets.iter().enumerate() {
        let q = track.joints(k);
        assert!((0.0..=0.5).contains(&q[1]), "sample {k}: elbow {}", q[1]);
        let tool = chain.forward_kinematics(q).translation.vector;
        assert_eq!(track.samples()[k].error_m, (target.coords - tool).norm());
    }
    assert!(!track.limited_samples().is_empty());
}

#[test]
fn a_joint_without_a_range_stays_within_the_admitted_values() {
    // Two slides without ranges, their axes 1e-5 rad apart: a target 100 m
    // across them needs ±1e7 m of each, beyond the ±1e6 m modik admits (a
    // run ending there could not even be started again from its joints).
    let epsilon: f64 = 1e-5;
    let chain = chain(vec![
        slide([1.0, 0.0, 0.0], None),
        slide([epsilon.cos(), epsilon.sin(), 0.0], None),
    ]);
    let targets = [Point3::new(0.0, 100.0, 0.0)];
    let track =
        track_closest(&chain, &targets, &[0.0, 0.0], &ClosestSettings::reference()).unwrap();
    let q = track.joints(0);
    let max = modik_geometry::JointKind::Prismatic.max_value();
    assert!(q.iter().all(|v| v.abs() <= max), "{q:?}");
    let tool = chain.forward_kinematics(q).translation.vector;
    assert_eq!(
        track.samples()[0].error_m,
        (targets[0].coords - tool).norm()
    );
    // Within the admitted values the target is out of reach: the pair
    // reaches at most 1e6 m · sin(1e-5) = 10 m across.
    assert!(
        track.samples()[0].error_m > 89.0,
        "{:?}",
        track.samples()[0]
    );
    // And the run starts again from where it ended.
    track_closest(&chain, &targets, q, &ClosestSettings::reference()).unwrap();
}

#[test]
fn bad_starts_and_targets_are_typed_errors() {
    let chain = chain(vec![slide([1.0, 0.0, 0.0], Some([0.0, 1.0]))]);
    let settings = ClosestSettings::reference();
    let target = [Point3::new(0.5, 0.0, 0.0)];
    let error = track_closest(&chain, &target, &[2.0], &settings).unwrap_err();
    assert!(
        matches!(error, Error::JointLimit { joint: 0, value, .. } if value == 2.0),
        "{error}"
    );
    let error = track_closest(
        &chain,
        &[Point3::new(f64::NAN, 0.0, 0.0)],
        &[0.0],
        &settings,
    )
    .unwrap_err();
    assert!(
        matches!(error, Error::NonFiniteTarget { sample: 0, .. }),
        "{error}"
    );
    let error = track_closest(&chain, &target, &[0.0, 0.0], &settings).unwrap_err();
    assert!(
        matches!(
            error,
            Error::DofMismatch {
                expected: 1,
                found: 2
            }
        ),
        "{error}"
    );
    let bad = ClosestSettings {
        position_tol_m: 0.0,
        ..settings
    };
    assert!(matches!(
        track_closest(&chain, &target, &[0.0], &bad),
        Err(Error::InvalidSetting { .. })
    ));
}

#[test]
fn joints_that_cannot_move_the_tool_leave_the_step_at_zero() {
    // A slide along x limited to [0, 0.1], then a hinge about z with the
    // tool on its axis (a zero column): a target beyond the slide's range
    // bounds the slide, and the hinge left free cannot move the tool.
    let chain = chain(vec![
        slide([1.0, 0.0, 0.0], Some([0.0, 0.1])),
        hinge([0.0, 0.0, 1.0]),
    ]);
    let targets = [Point3::new(0.5, 0.0, 0.0), Point3::new(0.5, 0.2, 0.0)];
    let track =
        track_closest(&chain, &targets, &[0.0, 0.0], &ClosestSettings::reference()).unwrap();
    assert!((track.joints(1)[0] - 0.1).abs() <= tol::REPLAY);
    assert!((track.samples()[0].error_m - 0.4).abs() <= tol::REPLAY);
    assert!((track.samples()[1].error_m - (0.16f64 + 0.04).sqrt()).abs() <= tol::REPLAY);
}

#[test]
fn a_chain_without_joints_reports_a_zero_sigma_min() {
    // Found by the fuzzer (`track`, docs/fuzzing.md): the smallest singular
    // value of a 3 × 0 Jacobian was the empty minimum, +inf.
    let chain = chain(vec![link(0.5, 0.0, 0.0)]);
    let targets = [Point3::new(0.125, 0.0, 0.0), Point3::new(0.25, 0.0, 0.0)];
    let track = track_closest(&chain, &targets, &[], &ClosestSettings::reference()).unwrap();
    for sample in track.samples() {
        assert_eq!(sample.sigma_min, 0.0);
        assert_eq!(sample.status, SampleStatus::Closest);
    }
    assert!((track.samples()[0].error_m - 0.375).abs() <= tol::REPLAY);
}

/// A joint of a random chain: a slide limited to ±0.5 m or a hinge limited
/// to ±2 rad or unlimited, about any axis, after a link of up to 0.5 m.
fn joint() -> impl Strategy<Value = [ChainElement; 2]> {
    (
        0..3u8,
        modik_testkit::unit_vector(),
        modik_testkit::vector(0.5),
    )
        .prop_map(|(kind, axis, offset)| {
            let axis = [axis.x, axis.y, axis.z];
            let element = match kind {
                0 => slide(axis, Some([-0.5, 0.5])),
                1 => ChainElement::Revolute {
                    name: "r".into(),
                    axis,
                    limits_rad: Some([-2.0, 2.0]),
                },
                _ => hinge(axis),
            };
            [link(offset.x, offset.y, offset.z), element]
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// No sample ends farther from its target than the point it started
    /// from, the previous sample's (`q_start`'s for the first): every
    /// accepted step brings the tool closer, and a nudge stands only when
    /// it ends closer. Exact: both sides are the same computed distance.
    #[test]
    fn no_sample_ends_farther_from_its_target_than_it_started(
        joints in prop::collection::vec(joint(), 1..=5),
        tool in modik_testkit::vector(0.3),
        targets in prop::collection::vec(modik_testkit::vector(1.5), 12),
    ) {
        let mut elements: Vec<ChainElement> = joints.into_iter().flatten().collect();
        elements.push(link(tool.x, tool.y, tool.z));
        let chain = chain(elements);
        let targets: Vec<Point3<f64>> = targets.into_iter().map(Point3::from).collect();
        let q_start = vec![0.0; chain.dof()];
        let track = track_closest(&chain, &targets, &q_start, &ClosestSettings::reference()).unwrap();
        let mut from = Point3::from(chain.forward_kinematics(&q_start).translation.vector);
        for (k, target) in targets.iter().enumerate() {
            let started_m = (target - from).norm();
            let ended_m = track.samples()[k].error_m;
            prop_assert!(ended_m <= started_m, "sample {}: ended {} m away, started {} m", k, ended_m, started_m);
            from = track.achieved_m()[k];
        }
    }
}
