#![allow(clippy::unwrap_used)]

use modik_geometry::{Joint, JointKind, JointLimits, trans_x};
use modik_modular::Catalog;
use modik_path::{Circle, Path, Sampling};
use modik_search::EvaluationSettings;
use nalgebra::Unit;
use serde_json::Value;

use super::*;

/// Positions are written as `f32`: about 6e-8 relative, so 1e-6 m on a
/// metre-sized scene.
const F32_POSITION_M: f64 = 1e-6;

/// A planar 2-link arm: revolute about z, a 1 m link, prismatic along x,
/// a 0.5 m tool offset.
fn two_link() -> Chain {
    let joints = vec![
        Joint {
            name: "turn".to_owned(),
            kind: JointKind::Revolute,
            axis: Unit::new_normalize(Vector3::z()),
            parent_from_joint: Pose::identity(),
            limits: None,
        },
        Joint {
            name: "slide".to_owned(),
            kind: JointKind::Prismatic,
            axis: Unit::new_normalize(Vector3::x()),
            parent_from_joint: trans_x(1.0),
            limits: Some(JointLimits {
                lower: 0.0,
                upper: 0.4,
            }),
        },
    ];
    Chain::new(joints, trans_x(0.5)).unwrap()
}

/// The joint values and tool positions of `chain` at `n` samples of a
/// quarter turn with the slide at 0.2 m.
fn run_of(chain: &Chain, n: usize) -> (Vec<Point3<f64>>, Vec<f64>) {
    let q: Vec<f64> = (0..n)
        .flat_map(|k| [k as f64 / n as f64 * 1.5, 0.2])
        .collect();
    let achieved = q
        .chunks(2)
        .map(|q| Point3::from(chain.forward_kinematics(q).translation.vector))
        .collect();
    (achieved, q)
}

/// The run of `chain` through `achieved` at `q`, its targets being the
/// tool positions themselves, with these `errors` (tolerance 1 nm).
fn run_along<'a>(
    chain: &'a Chain,
    achieved: &'a [Point3<f64>],
    q: &'a [f64],
    errors: &'a [f64],
) -> Run<'a> {
    Run {
        chain,
        waypoints: &[],
        targets: achieved,
        joint_values: q,
        achieved,
        errors_m: errors,
        tolerance_m: 1e-9,
        times: None,
    }
}

/// The JSON data block of a page.
fn data_of(page: &str) -> Value {
    let start = page.find("id=\"modik-data\">").unwrap() + "id=\"modik-data\">".len();
    let end = start + page[start..].find("</script>").unwrap();
    serde_json::from_str(&page[start..end]).unwrap()
}

fn numbers(value: &Value) -> Vec<f64> {
    value
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

#[test]
fn the_skeleton_ends_at_the_tool_and_passes_every_joint() {
    let chain = two_link();
    let (achieved, q) = run_of(&chain, 50);
    let errors = vec![0.0; 50];
    let run = run_along(&chain, &achieved, &q, &errors);
    let data = data_of(&page("two links", &[], &run).unwrap());
    // Base, then before and after each joint's motion, then the tool.
    let skeleton = data["skeleton"].as_u64().unwrap() as usize;
    assert_eq!(skeleton, 1 + 2 * 2 + 1);
    let points = numbers(&data["points"]);
    let origins = numbers(&data["origins"]);
    for (j, k) in data["drawn"].as_array().unwrap().iter().enumerate() {
        let k = k.as_u64().unwrap() as usize;
        let tool = &points[3 * (skeleton * j + skeleton - 1)..][..3];
        let expected = achieved[k];
        for c in 0..3 {
            assert!((tool[c] - expected[c]).abs() <= F32_POSITION_M);
        }
        // The slide's origin after its motion is a skeleton point.
        let slide = &origins[3 * (2 * j + 1)..][..3];
        let after = &points[3 * (skeleton * j + 4)..][..3];
        assert_eq!(slide, after);
    }
}

#[test]
fn a_long_run_is_drawn_at_evenly_spread_samples_and_keeps_what_is_off_the_path() {
    let chain = two_link();
    let n = 100_000;
    let (achieved, q) = run_of(&chain, n);
    let mut errors = vec![0.0; n];
    // One sample off the path, between the drawn samples 10 and 11 (the
    // drawn ones are about 50 apart).
    let hidden = 10 * (n - 1) / (MAX_DRAWN_SAMPLES - 1) + 1;
    errors[hidden] = 1e-3;
    let run = run_along(&chain, &achieved, &q, &errors);
    let text = page("long", &[], &run).unwrap();
    let data = data_of(&text);
    let drawn: Vec<usize> = numbers(&data["drawn"])
        .iter()
        .map(|&k| k as usize)
        .collect();
    assert_eq!(drawn.len(), MAX_DRAWN_SAMPLES);
    assert!(drawn.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(drawn.first(), Some(&0));
    assert_eq!(drawn.last(), Some(&(n - 1)));
    assert_eq!(data["off_path"], 1);
    assert_eq!(data["first_off_path"], hidden);
    let off: Vec<bool> = data["off"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_bool().unwrap())
        .collect();
    let flagged: Vec<usize> = (0..off.len()).filter(|&j| off[j]).collect();
    assert_eq!(flagged, vec![11], "the drawn sample after the hidden one");
    // A page of any length stays small: under 1 MB for 2 joints.
    assert!(text.len() < 1_000_000, "{} bytes", text.len());
}

#[test]
fn names_cannot_end_the_data_block() {
    let chain = two_link();
    let (achieved, q) = run_of(&chain, 3);
    let errors = vec![0.0; 3];
    let run = run_along(&chain, &achieved, &q, &errors);
    let title = "</script><script>alert(1)</script> @DATA@";
    let text = page(title, &[PanelRow::new("a<b", "@SCRIPT@")], &run).unwrap();
    // The data block's and the script's own ends only.
    assert_eq!(text.matches("</script>").count(), 2);
    assert_eq!(data_of(&text)["title"], title);
    assert!(!text.contains("http:") && !text.contains("https:"));
}

#[test]
fn inconsistent_runs_are_refused_by_name() {
    let chain = two_link();
    let (achieved, q) = run_of(&chain, 4);
    let errors = vec![0.0; 3];
    let run = run_along(&chain, &achieved, &q, &errors);
    let error = page("bad", &[], &run).unwrap_err();
    assert!(matches!(
        error,
        Error::Length {
            what: "errors",
            expected: 4,
            found: 3
        }
    ));
    let errors = vec![0.0, f64::NAN, 0.0, 0.0];
    let run = Run {
        errors_m: &errors,
        ..run
    };
    assert!(matches!(
        page("bad", &[], &run).unwrap_err(),
        Error::NonFinite {
            what: "error",
            sample: 1,
            ..
        }
    ));
    let waypoints = vec![Vec::new()];
    let run = Run {
        errors_m: &[0.0; 4],
        waypoints: &waypoints,
        ..run
    };
    assert!(matches!(
        page("bad", &[], &run).unwrap_err(),
        Error::Waypoints { dof: 2, found: 1 }
    ));
}

#[test]
fn a_configuration_page_carries_the_rankings_numbers() {
    let catalog = Catalog::from_toml_str(include_str!("../../../catalogs/pool-10.toml")).unwrap();
    let configuration = Configuration::parse(&catalog, "5-4").unwrap();
    let curve = Circle {
        centre: Point3::new(0.3, 0.0, 0.2),
        radius_m: 0.2,
    };
    let path = Path::from_curve(&curve, &Sampling::Step { dt: 0.15 }).unwrap();
    let settings = EvaluationSettings::for_catalog(&catalog);
    let evaluator = Evaluator::new(&catalog, &path, &settings).unwrap();
    let text = configuration_page(
        &evaluator,
        &configuration,
        Sources {
            catalog: "pool-10.toml",
            path: "circle",
        },
    )
    .unwrap();
    let data = data_of(&text);
    let evaluation = evaluator
        .verify(evaluator.evaluate(&configuration).unwrap())
        .unwrap();
    let panel = data["panel"].as_array().unwrap();
    let row = |label: &str| {
        panel
            .iter()
            .filter(|r| r["label"] == label)
            .map(|r| r["value"].as_str().unwrap().to_owned())
            .collect::<Vec<_>>()
    };
    let costs = row("cost");
    assert_eq!(costs[0], number(evaluation.screen.cost));
    let verified = evaluation
        .verified
        .as_ref()
        .map_or(evaluation.screen, |m| *m);
    assert_eq!(costs.last().unwrap(), &number(verified.cost));
    // Module 5's 0.1 m end effector is a waypoint: base, slide before and
    // after, its end effector, then the two rotary joints before and after
    // each, then the tool.
    assert_eq!(data["skeleton"], 1 + 2 + 1 + 4 + 1);
    assert_eq!(data["samples"], path.point_count());
}
