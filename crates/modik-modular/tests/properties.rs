//! One law per property test.
#![allow(clippy::unwrap_used, missing_docs)]

use std::collections::HashSet;

use modik_geometry::nalgebra::{Point3, Vector3};
use modik_modular::{
    Aim, BranchRule, Catalog, CatalogDescription, Configuration, Configurations, JointStart,
    LabelStyle, ModularRobot, ModuleDescription, Placement, SimpleIkSettings, SlotDescription,
    configuration_count, follow_simple, ik_step, simple_ik_applies,
};
use modik_path::{Interval, Parametric, Path, Sampling};
use modik_testkit::tol;
use proptest::prelude::*;

fn config() -> ProptestConfig {
    ProptestConfig::with_cases(64)
}

/// A smooth closed-form path `c + a cos(ω₁t + φ) + b sin(ω₂t)`, `t ∈ [0, 1]`,
/// that stays at `y ≥ 1`, away from the plane `y = 0` where subproblem 2
/// turns least-squares.
fn smooth_path() -> impl Strategy<Value = Path> {
    (
        prop::array::uniform3(-0.5..0.5f64),
        prop::array::uniform3(-0.4..0.4f64),
        prop::array::uniform3(-0.4..0.4f64),
        0.5..3.0f64,
        0.5..3.0f64,
        -3.0..3.0f64,
    )
        .prop_map(|(c, a, b, w1, w2, phase)| {
            let (c, a, b) = (
                Vector3::from(c) + Vector3::new(0.0, 2.0, 0.0),
                Vector3::from(a),
                Vector3::from(b),
            );
            let curve = Parametric::new(Interval::new(0.0, 1.0), move |t: f64| {
                Point3::from(c + a * (w1 * t + phase).cos() + b * (w2 * t).sin())
            });
            Path::from_curve(&curve, &Sampling::Count { n: 200 }).unwrap()
        })
}

fn point_off_the_axes() -> impl Strategy<Value = Point3<f64>> {
    (prop::array::uniform3(-2.0..2.0f64), 0.1..2.0f64)
        .prop_map(|(v, y)| Point3::new(v[0], y.copysign(v[1]), v[2]))
}

fn module_description() -> impl Strategy<Value = ModuleDescription> {
    let axis = prop::array::uniform3(-1.0..1.0f64)
        .prop_filter("non-zero", |a| Vector3::from(*a).norm() > 0.1);
    (
        0..3usize,
        prop::collection::vec(axis, 1..3),
        0.0..50.0f64,
        prop::array::uniform3(0.0..2.0f64),
        prop::array::uniform3(-1.0..1.0f64),
        any::<bool>(),
    )
        .prop_map(|(kind, axes, mass_kg, moments, offset, limited)| {
            let (kind, axes) = match kind {
                0 => ("prismatic", Some(axes)),
                1 => ("revolute", Some(axes)),
                _ => ("rotary_zx", None),
            };
            let dof = axes.as_ref().map_or(2, Vec::len);
            ModuleDescription {
                label: String::new(),
                kind: kind.into(),
                axes,
                ranges: limited.then(|| vec![[-0.5, 1.5]; dof]),
                mass_kg,
                inertia_kg_m2: [
                    [moments[0], 0.0, 0.0],
                    [0.0, moments[1], 0.0],
                    [0.0, 0.0, moments[2]],
                ],
                centre_of_mass_m: offset,
                end_effector_m: [offset[1], 0.0, offset[0]],
            }
        })
}

/// A catalog of four modules (prismatic, revolute or rotary, any axes,
/// offsets, ranges) with a slot of any rotation and translation per position.
fn catalog_with_slots() -> impl Strategy<Value = Catalog> {
    let slot = (
        prop::array::uniform3(-0.5..0.5f64),
        prop::array::uniform3(-1.0..1.0f64),
    )
        .prop_map(|(translation_m, rotation_vector_rad)| SlotDescription {
            translation_m,
            rotation_vector_rad,
        });
    (
        prop::collection::vec(module_description(), 4),
        prop::collection::vec(slot, 4),
    )
        .prop_map(|(modules, slots)| {
            let modules = modules
                .into_iter()
                .enumerate()
                .map(|(i, m)| ModuleDescription {
                    label: char::from(b'a' + i as u8).to_string(),
                    ..m
                })
                .collect();
            Catalog::from_description(CatalogDescription {
                name: "random".into(),
                slots,
                modules,
            })
            .unwrap()
        })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn enumeration_count_matches_the_formula_without_duplicates(n in 1..=8usize) {
        let mut seen = HashSet::new();
        for c in Configurations::new(n) {
            prop_assert!(c.indices().iter().all(|&i| i < n));
            let distinct: HashSet<usize> = c.indices().iter().copied().collect();
            prop_assert_eq!(distinct.len(), c.len());
            prop_assert!(seen.insert(c.indices().to_vec()), "duplicate {:?}", c);
        }
        prop_assert_eq!(seen.len() as u64, configuration_count(n).unwrap());
    }

    #[test]
    fn enumeration_is_deterministic_and_ordered(n in 1..=6usize) {
        let first: Vec<Configuration> = Configurations::new(n).collect();
        let second: Vec<Configuration> = Configurations::new(n).collect();
        prop_assert_eq!(&first, &second);
        for w in first.windows(2) {
            let (a, b) = (w[0].indices(), w[1].indices());
            prop_assert!(a.len() < b.len() || (a.len() == b.len() && a < b), "{:?} then {:?}", a, b);
        }
    }

    #[test]
    fn ik_step_takes_p_to_q(p in point_off_the_axes(), q in point_off_the_axes(), r in prop::array::uniform3(-0.05..0.05f64)) {
        let settings = SimpleIkSettings { rotary_centre_m: Point3::from(r), ..SimpleIkSettings::paper() };
        let step = ik_step(&p, &q, None, &settings);
        let reached = step.motion(&settings.rotary_centre_m) * p;
        prop_assert!((reached - q).norm() <= tol::SUBPROBLEM, "{}", (reached - q).norm());
        let rotation = modik_geometry::rot_z(step.theta_z()) * modik_geometry::rot_x(step.theta_x());
        prop_assert!(rotation.angle_to(&step.rotation()) <= tol::COMPOSE);
    }

    #[test]
    fn with_the_rotary_module_first_or_last_all_four_modules_reproduce_smooth_paths(path in smooth_path()) {
        let catalog = Catalog::simple_robot();
        for configuration in catalog.configurations().filter(|c| c.len() == 4) {
            if !matches!(configuration.indices().iter().position(|&m| m == 3), Some(0 | 3)) {
                continue;
            }
            let robot = ModularRobot::new(&catalog, &configuration).unwrap();
            let q = JointStart::Lower.resolve(&robot).unwrap();
            let placed = Placement::ToolAtPath.place(robot.chain(), &path, &q).unwrap();
            let run = follow_simple(&robot, &placed, &q, BranchRule::SmallestMagnitude, Aim::Target).unwrap();
            prop_assert!(run.error.max_m <= tol::REPLAY, "{:?}: {}", configuration, run.error.max_m);
        }
    }

    #[test]
    fn simple_ik_reports_the_forward_kinematics_of_its_joint_values(
        catalog in catalog_with_slots(),
        order in Just((0..4usize).collect::<Vec<_>>()).prop_shuffle(),
        len in 1..=4usize,
        path in smooth_path(),
        by_increment in any::<bool>(),
        placement in prop::sample::select(vec![Placement::Absolute, Placement::PathAtTool, Placement::ToolAtPath]),
    ) {
        let configuration = Configuration::new(&catalog, order[..len].to_vec()).unwrap();
        let robot = ModularRobot::new(&catalog, &configuration).unwrap();
        prop_assume!(simple_ik_applies(&robot).is_ok());
        let q = JointStart::Lower.resolve(&robot).unwrap();
        let placed = placement.place(robot.chain(), &path, &q).unwrap();
        let aim = if by_increment { Aim::Increment } else { Aim::Target };
        let run = follow_simple(&robot, &placed, &q, BranchRule::SmallestMagnitude, aim).unwrap();
        for k in 0..run.trajectory.sample_count() {
            let sample = run.trajectory.sample(k);
            prop_assert!(placed.chain.within_limits(sample), "sample {}: {:?}", k, sample);
            let fk = placed.chain.forward_kinematics(sample).translation.vector;
            // Round-off of a few rigid products at lever arms of metres.
            prop_assert!((fk - run.generated[k].coords).norm() <= tol::REPLAY, "sample {}", k);
            prop_assert_eq!(run.error.per_sample_m[k], (placed.targets[k] - run.generated[k]).norm());
        }
    }

    #[test]
    fn configuration_labels_round_trip(indices in Just((0..4usize).collect::<Vec<_>>()).prop_shuffle(), len in 1..=4usize) {
        let catalog = Catalog::simple_robot();
        let configuration = Configuration::new(&catalog, indices[..len].to_vec()).unwrap();
        for style in [LabelStyle::Compact, LabelStyle::Dashed] {
            let label = configuration.label(&catalog, style);
            prop_assert_eq!(Configuration::parse(&catalog, &label).unwrap(), configuration.clone());
        }
    }

    #[test]
    fn catalogs_round_trip_through_toml_and_json(modules in prop::collection::vec(module_description(), 1..5)) {
        let modules = modules
            .into_iter()
            .enumerate()
            .map(|(i, m)| ModuleDescription { label: format!("m{i}"), ..m })
            .collect();
        let catalog = Catalog::from_description(CatalogDescription {
            name: "random".into(),
            slots: Vec::new(),
            modules,
        })
        .unwrap();
        prop_assert_eq!(Catalog::from_toml_str(&catalog.to_toml_string()).unwrap(), catalog.clone());
        let json = serde_json::to_string(&catalog).unwrap();
        prop_assert_eq!(Catalog::from_json_str(&json).unwrap(), catalog);
    }
}
