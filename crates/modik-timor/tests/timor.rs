//! The two sample databases against what Timor 1.1.1 computes for them
//! (`tests/data/timor/reference.json`, written by `reference.py`): search
//! space counts, the order of the assemblies, forward kinematics.
#![allow(clippy::unwrap_used, missing_docs)]

use std::path::PathBuf;
use std::time::Instant;

use modik_geometry::Pose;
use modik_testkit::assert_pose_eq;
use modik_timor::{Assembly, Database, Science2019, Science2019Options};
use nalgebra::{Matrix3, Matrix4, Rotation3, Translation3, UnitQuaternion};
use serde::Deserialize;

/// Forward kinematics against Timor's (pinocchio's) for chains of about
/// thirty unit-scale transforms: both sides round each product, a few
/// hundred ulp at most apart.
const FK_AGAINST_TIMOR: f64 = 1e-12;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/timor")
        .join(name)
}

fn database(name: &str) -> Database {
    Database::from_path(data(name).join("modules.json")).unwrap()
}

#[derive(Deserialize)]
struct Reference {
    counts: Vec<Count>,
    orders: Vec<Order>,
    fk: Vec<Fk>,
}

#[derive(Deserialize)]
struct Options {
    min_dof: Option<usize>,
    max_dof: Option<usize>,
    min_links_between_joints: Option<usize>,
    max_links_between_joints: Option<usize>,
    max_links_before_first_joint: Option<usize>,
    max_links_after_last_joint: Option<usize>,
}

impl Options {
    fn get(&self) -> Science2019Options {
        let d = Science2019Options::default();
        Science2019Options {
            min_dof: self.min_dof.unwrap_or(d.min_dof),
            max_dof: self.max_dof.unwrap_or(d.max_dof),
            min_links_between_joints: self
                .min_links_between_joints
                .unwrap_or(d.min_links_between_joints),
            max_links_between_joints: self
                .max_links_between_joints
                .unwrap_or(d.max_links_between_joints),
            max_links_before_first_joint: self
                .max_links_before_first_joint
                .unwrap_or(d.max_links_before_first_joint),
            max_links_after_last_joint: self
                .max_links_after_last_joint
                .unwrap_or(d.max_links_after_last_joint),
        }
    }
}

#[derive(Deserialize)]
struct Count {
    database: String,
    options: Options,
    count: u128,
}

#[derive(Deserialize)]
struct Order {
    database: String,
    options: Options,
    /// The indices of `labels` when Timor's list is sampled; absent, the
    /// labels are Timor's first ones.
    indices: Option<Vec<u128>>,
    labels: Vec<String>,
}

#[derive(Deserialize)]
struct Fk {
    database: String,
    modules: Vec<String>,
    q: Vec<f64>,
    tool: [[f64; 4]; 4],
}

fn reference() -> Reference {
    let text = std::fs::read_to_string(data("reference.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn counts_equal_timors() {
    let reference = reference();
    for case in &reference.counts {
        let db = database(&case.database);
        let space = Science2019::new(&db, case.options.get()).unwrap();
        assert_eq!(
            space.count(),
            case.count,
            "{} {:?}",
            case.database,
            case.options.get()
        );
    }
}

#[test]
fn counts_of_exact_dof() {
    let improv = database("IMPROV");
    let primitives = database("geometric_primitive_modules");
    for (db, dof, expected) in [
        (&improv, 2, 16),
        (&improv, 4, 25_600),
        (&improv, 6, 40_960_000),
        (&primitives, 1, 2),
        (&primitives, 2, 1_036),
        (&primitives, 3, 536_648),
    ] {
        let start = Instant::now();
        let space = Science2019::new(db, Science2019Options::exactly(dof)).unwrap();
        let count = space.count();
        let elapsed = start.elapsed();
        assert_eq!(count, expected, "{dof} DOF");
        // The tables are a few hundred numbers: far below the 10 s budget.
        assert!(elapsed.as_secs_f64() < 10.0, "counting took {elapsed:?}");
    }
}

#[test]
fn order_equals_timors() {
    for order in reference().orders {
        let db = database(&order.database);
        let space = Science2019::new(&db, order.options.get()).unwrap();
        let indices = order
            .indices
            .clone()
            .unwrap_or_else(|| (0..order.labels.len() as u128).collect());
        for (&i, label) in indices.iter().zip(&order.labels) {
            assert_eq!(
                &space.label(i).unwrap(),
                label,
                "{} {:?} index {i}",
                order.database,
                order.options.get()
            );
        }
        if order.indices.is_some() || space.count() <= order.labels.len() as u128 {
            // Timor listed the whole space: its last index is the last.
            assert_eq!(space.count(), indices[indices.len() - 1] + 1);
        }
    }
}

#[test]
fn last_assembly_and_index_out_of_range() {
    let db = database("IMPROV");
    let space = Science2019::new(&db, Science2019Options::exactly(6)).unwrap();
    // Last: the last end effector (sorted by ID: 101, 12, 13, 16), the last
    // joint combination, the last link sequence (three of link 8) in each gap.
    assert_eq!(
        space.label(40_959_999).unwrap(),
        "1-29-8-8-8-29-8-8-8-29-16"
    );
    assert!(matches!(
        space.get(40_960_000),
        Err(modik_timor::Error::IndexOutOfRange { .. })
    ));
}

#[test]
fn every_assembly_builds_and_is_distinct() {
    let db = database("geometric_primitive_modules");
    let space = Science2019::new(&db, Science2019Options::exactly(2)).unwrap();
    let mut labels = std::collections::HashSet::new();
    for i in 0..space.count() {
        let assembly = space.get(i).unwrap();
        let chain = assembly.chain(&db).unwrap();
        assert_eq!(chain.dof(), 2);
        assert!(labels.insert(assembly.label(&db)));
    }
    assert_eq!(labels.len(), 1_036);
}

fn pose_of(m: &[[f64; 4]; 4]) -> Pose {
    let t = Matrix4::from_fn(|r, c| m[r][c]);
    let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into_owned();
    Pose::from_parts(
        Translation3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r)),
    )
}

#[test]
fn forward_kinematics_equals_timors() {
    for case in reference().fk {
        let db = database(&case.database);
        let assembly = Assembly::from_ids(&db, &case.modules).unwrap();
        let chain = assembly.chain(&db).unwrap();
        assert_eq!(chain.dof(), case.q.len());
        assert!(chain.within_limits(&case.q));
        assert_pose_eq(
            &chain.forward_kinematics(&case.q),
            &pose_of(&case.tool),
            FK_AGAINST_TIMOR,
        );
    }
}
