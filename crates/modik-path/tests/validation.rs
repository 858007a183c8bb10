//! Every error variant: the variant is the expected one and its message names
//! the offending index or value.
#![allow(clippy::unwrap_used)]

use std::io::Cursor;

use modik_path::nalgebra::{Point3, Unit, Vector3};
use modik_path::{
    Axis, Circle, CurvedSinusoid, Error, Interval, LogLogFit, MAX_SAMPLES, MapSettings, Parametric,
    Path, PlaneNormal, Samples, Sampling, fit_plane, map_path,
};

fn square(n: usize) -> Vec<Point3<f64>> {
    (0..n)
        .map(|k| {
            let t = k as f64;
            Point3::new(t.cos(), t.sin(), 0.0)
        })
        .collect()
}

fn message(err: &Error) -> String {
    err.to_string()
}

#[test]
fn fewer_than_two_points_is_too_few_points() {
    for n in [0, 1] {
        let err = Path::new(square(n)).unwrap_err();
        assert!(matches!(err, Error::TooFewPoints { count } if count == n));
        assert!(message(&err).contains(&format!("got {n}")), "{err}");
    }
    let err = Sampling::Count { n: 1 }
        .times(Interval::new(0.0, 1.0))
        .unwrap_err();
    assert!(matches!(err, Error::TooFewPoints { count: 1 }), "{err}");
}

#[test]
fn non_finite_coordinate_names_index_axis_and_value() {
    for (value, text) in [
        (f64::NAN, "NaN"),
        (f64::INFINITY, "inf"),
        (f64::NEG_INFINITY, "-inf"),
    ] {
        let mut points = square(5);
        points[3].y = value;
        let err = Path::new(points).unwrap_err();
        assert!(
            matches!(err, Error::NonFiniteCoordinate { index: 3, axis: Axis::Y, value: v }
                if v.is_nan() == value.is_nan() && (v.is_nan() || v == value)),
            "{err:?}"
        );
        let msg = message(&err);
        assert!(
            msg.contains("point 3") && msg.contains(" y ") && msg.contains(text),
            "{msg}"
        );
    }
}

#[test]
fn closure_returning_nan_is_a_non_finite_coordinate() {
    let curve = Parametric::new(Interval::new(0.0, 1.0), |t| {
        Point3::new(t, if t > 0.45 { f64::NAN } else { 0.0 }, 0.0)
    });
    let err = Path::from_curve(&curve, &Sampling::Count { n: 11 }).unwrap_err();
    assert!(
        matches!(
            err,
            Error::NonFiniteCoordinate {
                index: 5,
                axis: Axis::Y,
                ..
            }
        ),
        "{err:?}"
    );
    assert!(message(&err).contains("point 5"), "{err}");
}

/// docs/bad-input.md, path coordinates beyond ±1e6 m: coordinates of 1e160 m
/// are refused where they enter, naming point, axis and value.
#[test]
fn a_coordinate_beyond_a_million_metres_is_refused() {
    let mut points = square(6);
    points[4].y = 1e160;
    let err = Path::new(points).unwrap_err();
    assert!(
        matches!(err, Error::CoordinateTooLarge { index: 4, axis: Axis::Y, value } if value == 1e160),
        "{err:?}"
    );
    assert!(message(&err).contains("point 4"), "{}", message(&err));
}

/// docs/bad-input.md, degenerate segments: a 1e-300 m segment is refused
/// with its length and the shortest accepted.
#[test]
fn a_segment_of_1e_300_m_is_refused_with_its_length() {
    let points = vec![
        Point3::new(1.0, 0.0, 0.0),
        Point3::origin(),
        Point3::new(1e-300, 0.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
    ];
    let err = Path::new(points).unwrap_err();
    match &err {
        Error::ShortSegment {
            index: 1,
            length_m,
            minimum_m,
        } => {
            assert!(*length_m > 0.0 && *length_m < *minimum_m, "{err:?}");
        }
        other => panic!("unexpected {other:?}"),
    }
    let msg = message(&err);
    assert!(
        msg.contains("points 1 and 2") && msg.contains("1e-300"),
        "{msg}"
    );
}

#[test]
fn consecutive_equal_points_are_a_duplicate_naming_the_index() {
    let mut points = square(6);
    points[3] = points[2];
    let err = Path::new(points.clone()).unwrap_err();
    assert!(
        matches!(err, Error::DuplicatePoint { index: 2, .. }),
        "{err:?}"
    );
    let msg = message(&err);
    assert!(msg.contains("points 2 and 3"), "{msg}");
    assert!(msg.contains(&points[2].x.to_string()), "{msg}");

    let dedup = Samples {
        points,
        times: None,
    }
    .dedup_consecutive();
    assert_eq!(dedup.removed, vec![3]);
    assert_eq!(Path::from_samples(dedup.samples).unwrap().point_count(), 5);
}

#[test]
fn time_count_mismatch_names_both_counts() {
    let err = Path::with_times(square(4), vec![0.0, 1.0, 2.0]).unwrap_err();
    assert!(
        matches!(
            err,
            Error::TimeCountMismatch {
                points: 4,
                times: 3
            }
        ),
        "{err:?}"
    );
    assert!(
        message(&err).contains("3 sample times given for 4 points"),
        "{err}"
    );
}

#[test]
fn non_finite_time_names_index_and_value() {
    let err = Path::with_times(square(4), vec![0.0, 1.0, f64::INFINITY, 3.0]).unwrap_err();
    assert!(
        matches!(err, Error::NonFiniteTime { index: 2, .. }),
        "{err:?}"
    );
    let msg = message(&err);
    assert!(msg.contains("time 2") && msg.contains("inf"), "{msg}");
}

#[test]
fn non_increasing_time_names_index_and_values() {
    let err = Path::with_times(square(4), vec![0.0, 1.0, 0.75, 3.0]).unwrap_err();
    assert!(
        matches!(
            err,
            Error::NonIncreasingTime {
                index: 2,
                previous: 1.0,
                value: 0.75
            }
        ),
        "{err:?}"
    );
    let msg = message(&err);
    assert!(
        msg.contains("time 2 = 0.75") && msg.contains("previous time 1"),
        "{msg}"
    );
}

#[test]
fn non_positive_or_non_finite_step_is_invalid() {
    for dt in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let err = Path::from_curve(&Circle::paper(), &Sampling::Step { dt }).unwrap_err();
        assert!(matches!(err, Error::InvalidStep { dt: v } if v.to_bits() == dt.to_bits()));
        assert!(message(&err).contains(&format!("dt = {dt}")), "{err}");
    }
}

#[test]
fn empty_reversed_or_non_finite_interval_is_invalid() {
    for (t0, t1) in [
        (1.0, 1.0),
        (2.0, 1.0),
        (f64::NAN, 1.0),
        (0.0, f64::INFINITY),
    ] {
        let mut curve = CurvedSinusoid::paper();
        curve.t_range = Interval::new(t0, t1);
        for sampling in [Sampling::Step { dt: 0.01 }, Sampling::Count { n: 10 }] {
            let err = Path::from_curve(&curve, &sampling).unwrap_err();
            assert!(matches!(err, Error::InvalidInterval { .. }), "{err:?}");
            assert!(message(&err).contains(&format!("[{t0}, {t1}]")), "{err}");
        }
    }
}

#[test]
fn oversized_sampling_is_too_many_samples() {
    let err = Sampling::Step { dt: 1e-300 }
        .times(Interval::new(0.0, 1.0))
        .unwrap_err();
    assert!(
        matches!(
            err,
            Error::TooManySamples {
                limit: MAX_SAMPLES,
                ..
            }
        ),
        "{err:?}"
    );
    assert!(message(&err).contains(&MAX_SAMPLES.to_string()), "{err}");
    let n = MAX_SAMPLES + 1;
    let err = Sampling::Count { n }
        .times(Interval::new(0.0, 1.0))
        .unwrap_err();
    assert!(matches!(err, Error::TooManySamples { count, .. } if count == n as u64));
    assert!(message(&err).contains(&n.to_string()), "{err}");
}

#[test]
fn missing_csv_file_is_io_naming_the_path() {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("no-such-polyline.csv");
    let err = Path::read_csv_file(&path).unwrap_err();
    assert!(matches!(err, Error::Io { .. }), "{err:?}");
    assert!(message(&err).contains("no-such-polyline.csv"), "{err}");
}

#[test]
fn invalid_utf8_is_csv_read_naming_the_line() {
    let bytes = b"x,y,z\n0,0,0\n1,\xff,0\n".to_vec();
    let err = Samples::read_csv(Cursor::new(bytes)).unwrap_err();
    assert!(matches!(err, Error::CsvRead { line: 3, .. }), "{err:?}");
    assert!(message(&err).contains("line 3"), "{err}");
}

#[test]
fn csv_with_neither_three_nor_four_fields_is_a_layout_error() {
    let err = Samples::read_csv(Cursor::new("# two columns\n0,1\n1,2\n")).unwrap_err();
    assert!(
        matches!(err, Error::CsvLayout { line: 2, found: 2 }),
        "{err:?}"
    );
    let msg = message(&err);
    assert!(msg.contains("line 2") && msg.contains("found 2"), "{msg}");
}

#[test]
fn csv_record_with_a_different_field_count_names_the_line() {
    let err = Samples::read_csv(Cursor::new("x,y,z\n0,0,0\n1,0,0\n1,1,0,9\n")).unwrap_err();
    assert!(
        matches!(
            err,
            Error::CsvFieldCount {
                line: 4,
                expected: 3,
                found: 4
            }
        ),
        "{err:?}"
    );
    assert!(message(&err).contains("line 4"), "{err}");
}

#[test]
fn csv_bad_field_names_line_column_and_text() {
    let cases = [
        ("x,y,z\n0,0,0\n1,abc,0\n", 3, 2, "y", "abc"),
        ("t,x,y,z\n0,0,0,0\n\n1,1,0,inf\n", 4, 4, "z", "inf"),
        ("0,0,0\n1,0,NaN\n", 2, 3, "z", "NaN"),
        ("0,0,1e999\n", 1, 3, "z", "1e999"),
    ];
    for (text, line, column, name, field) in cases {
        let err = Samples::read_csv(Cursor::new(text)).unwrap_err();
        assert!(
            matches!(&err, Error::CsvBadField { line: l, column: c, name: n, field: f }
                if *l == line && *c == column && *n == name && f == field),
            "{err:?}"
        );
        let msg = message(&err);
        assert!(
            msg.contains(&format!("line {line}, column {column} ({name})")) && msg.contains(field),
            "{msg}"
        );
    }
}

#[test]
fn negative_or_non_finite_com_distance_is_invalid() {
    let path = Path::new(square(5)).unwrap();
    for d in [-0.5, f64::NAN] {
        let settings = MapSettings {
            com_distance_m: d,
            ..MapSettings::fig4()
        };
        let err = map_path(&path, &settings).unwrap_err();
        assert!(matches!(err, Error::InvalidComDistance { .. }), "{err:?}");
        assert!(message(&err).contains(&format!("d = {d} m")), "{err}");
    }
}

#[test]
fn negative_tolerance_is_invalid() {
    let err = fit_plane(&square(5), -1e-3).unwrap_err();
    assert!(
        matches!(err, Error::InvalidTolerance { value: -1e-3 }),
        "{err:?}"
    );
    assert!(message(&err).contains("-0.001 m"), "{err}");
}

#[test]
fn non_unit_given_normal_is_invalid() {
    let path = Path::new(square(5)).unwrap();
    for v in [
        Vector3::new(0.0, 0.0, 2.0),
        Vector3::new(f64::NAN, 0.0, 1.0),
    ] {
        let settings = MapSettings {
            com_distance_m: 1.0,
            normal: PlaneNormal::Given(Unit::new_unchecked(v)),
        };
        let err = map_path(&path, &settings).unwrap_err();
        assert!(matches!(err, Error::InvalidNormal { .. }), "{err:?}");
        assert!(
            message(&err).contains(&format!("({}, {}, {})", v.x, v.y, v.z)),
            "{err}"
        );
    }
}

#[test]
fn straight_path_cannot_have_its_normal_fitted() {
    let points: Vec<_> = (0..10)
        .map(|k| Point3::new(0.1 * k as f64, 0.2, -0.3))
        .collect();
    let path = Path::new(points).unwrap();
    let err = map_path(&path, &MapSettings::fig4()).unwrap_err();
    assert!(matches!(err, Error::CollinearPath { max_distance_m } if max_distance_m < 1e-9));
    assert!(message(&err).contains("collinear"), "{err}");
    // A line with a wiggle below the tolerance is still a line.
    let wiggly: Vec<_> = (0..10)
        .map(|k| Point3::new(k as f64, 1e-4 * (k % 2) as f64, 0.0))
        .collect();
    let err = fit_plane(&wiggly, 1e-3).unwrap_err();
    let Error::CollinearPath { max_distance_m } = err else {
        panic!("expected CollinearPath, got {err:?}");
    };
    assert!(max_distance_m > 0.0 && max_distance_m <= 1e-4);
    assert!(
        message(&err).contains(&format!("within {max_distance_m} m")),
        "{err}"
    );
}

#[test]
fn fitting_a_plane_to_two_points_is_too_few_points() {
    let err = fit_plane(&square(2), 1e-9).unwrap_err();
    assert!(
        matches!(err, Error::TooFewPlanePoints { count: 2 }),
        "{err:?}"
    );
    assert!(message(&err).contains("at least 3 points, got 2"), "{err}");
    let path = Path::new(square(2)).unwrap();
    let err = map_path(&path, &MapSettings::fig4()).unwrap_err();
    assert!(
        matches!(err, Error::TooFewPlanePoints { count: 2 }),
        "{err:?}"
    );
}

#[test]
fn non_planar_path_names_the_farthest_point_and_distance() {
    let path = Path::from_curve(&CurvedSinusoid::paper(), &Sampling::Step { dt: 0.01 }).unwrap();
    let tolerance_m = 1e-3;
    let settings = MapSettings {
        com_distance_m: 0.1,
        normal: PlaneNormal::Fitted { tolerance_m },
    };
    let err = map_path(&path, &settings).unwrap_err();
    let Error::NonPlanar {
        index,
        distance_m,
        tolerance_m: reported,
    } = &err
    else {
        panic!("expected NonPlanar, got {err:?}");
    };
    let (index, distance_m) = (*index, *distance_m);
    assert_eq!(*reported, tolerance_m);
    assert!(distance_m > tolerance_m);
    // At a tolerance of exactly that distance the same plane is accepted and
    // names the same farthest point.
    let fit = fit_plane(path.points(), distance_m).unwrap();
    assert_eq!(
        (fit.farthest_index, fit.max_distance_m),
        (index, distance_m)
    );
    let farthest = path
        .points()
        .iter()
        .map(|p| fit.normal.dot(&(p - fit.centroid)).abs())
        .fold(0.0, f64::max);
    assert_eq!(farthest, distance_m);
    let msg = message(&err);
    assert!(
        msg.contains(&format!("point {index} lies {distance_m} m")),
        "{msg}"
    );
}

#[test]
fn segment_parallel_to_the_normal_is_degenerate_naming_the_index() {
    let points = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 1.0),
        Point3::new(2.0, 1.0, 1.0),
    ];
    let path = Path::new(points).unwrap();
    let settings = MapSettings {
        com_distance_m: 1.0,
        normal: PlaneNormal::Given(Vector3::z_axis()),
    };
    let err = map_path(&path, &settings).unwrap_err();
    assert!(
        matches!(
            err,
            Error::DegenerateSegment {
                index: 1,
                sine: 0.0,
                ..
            }
        ),
        "{err:?}"
    );
    assert!(message(&err).contains("segment 1"), "{err}");
}

#[test]
fn log_log_fit_rejects_too_few_and_invalid_points() {
    let err = LogLogFit::fit(&[0.1], &[1.0]).unwrap_err();
    assert!(
        matches!(err, Error::TooFewFitPoints { count: 1 }),
        "{err:?}"
    );
    assert!(message(&err).contains("got 1 points"), "{err}");
    let err = LogLogFit::fit(&[0.1, 0.1], &[1.0, 2.0]).unwrap_err();
    assert!(
        matches!(err, Error::TooFewFitPoints { count: 2 }),
        "{err:?}"
    );
    let err = LogLogFit::fit(&[0.1, 0.01, 0.001], &[1.0, 0.0, 0.5]).unwrap_err();
    assert!(
        matches!(
            err,
            Error::InvalidFitPoint {
                index: 1,
                x: 0.01,
                y: 0.0
            }
        ),
        "{err:?}"
    );
    assert!(message(&err).contains("point 1 = (0.01, 0)"), "{err}");
}
