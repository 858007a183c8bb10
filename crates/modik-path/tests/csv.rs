//! Polylines read from CSV.
#![allow(clippy::unwrap_used)]

use std::io::Cursor;

use modik_path::nalgebra::Point3;
use modik_path::{Error, Path, Samples};

fn points() -> Vec<Point3<f64>> {
    vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.5, -2.0, 0.25),
        Point3::new(3.0, 1e-3, -7.0),
    ]
}

#[test]
fn header_is_optional() {
    let body = "0,0,0\n1.5,-2,0.25\n3,1e-3,-7\n";
    for text in [
        body.to_owned(),
        format!("x,y,z\n{body}"),
        format!("x_m, y_m, z_m\n{body}"),
    ] {
        let path = Path::read_csv(Cursor::new(text.as_str())).unwrap();
        assert_eq!(path.points(), points().as_slice(), "{text}");
        assert_eq!(path.times(), None);
    }
}

#[test]
fn four_columns_are_time_and_point() {
    let text = "t_s,x_m,y_m,z_m\n0,0,0,0\n0.5,1.5,-2,0.25\n1,3,1e-3,-7\n";
    let path = Path::read_csv(Cursor::new(text)).unwrap();
    assert_eq!(path.points(), points().as_slice());
    assert_eq!(path.times(), Some([0.0, 0.5, 1.0].as_slice()));
}

#[test]
fn blank_lines_comments_and_spaces_are_skipped() {
    let text = "# a polyline\n\n x , y , z \n 0 , 0 , 0 \n\n# middle\n1.5,-2,0.25\r\n3,1e-3,-7";
    let path = Path::read_csv(Cursor::new(text)).unwrap();
    assert_eq!(path.points(), points().as_slice());
}

#[test]
fn line_numbers_count_skipped_lines() {
    let text = "# comment\nx,y,z\n\n0,0,0\n# comment\n\n1,0,oops\n";
    let err = Samples::read_csv(Cursor::new(text)).unwrap_err();
    assert!(
        matches!(
            err,
            Error::CsvBadField {
                line: 7,
                column: 3,
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn file_reading_matches_reader() {
    let text = "x,y,z\n0,0,0\n1.5,-2,0.25\n3,1e-3,-7\n";
    let file = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("modik-path-polyline.csv");
    std::fs::write(&file, text).unwrap();
    let from_file = Path::read_csv_file(&file).unwrap();
    assert_eq!(from_file, Path::read_csv(Cursor::new(text)).unwrap());
    assert_eq!(
        Samples::read_csv_file(&file).unwrap(),
        from_file.into_samples()
    );
}

#[test]
fn duplicates_in_a_file_are_rejected_then_deduplicated_on_request() {
    let text = "t,x,y,z\n0,0,0,0\n1,1,0,0\n2,1,0,0\n3,1,0,0\n4,2,1,0\n";
    let err = Path::read_csv(Cursor::new(text)).unwrap_err();
    assert!(
        matches!(err, Error::DuplicatePoint { index: 1, .. }),
        "{err:?}"
    );
    let dedup = Samples::read_csv(Cursor::new(text))
        .unwrap()
        .dedup_consecutive();
    assert_eq!(dedup.removed, vec![2, 3]);
    let path = Path::from_samples(dedup.samples).unwrap();
    assert_eq!(path.times(), Some([0.0, 1.0, 4.0].as_slice()));
    assert_eq!(path.point_count(), 3);
}

#[test]
fn empty_input_is_too_few_points() {
    for text in ["", "x,y,z\n", "0,0,0\n"] {
        let err = Path::read_csv(Cursor::new(text)).unwrap_err();
        assert!(
            matches!(err, Error::TooFewPoints { .. }),
            "{text:?}: {err:?}"
        );
    }
}
