//! Long-format tables: one observation per row, SI units in the column names
//! (`t_s`, `error_m`, `theta_rad`), written as CSV and compared cell by cell
//! with per-column tolerances by `--check`.

use std::collections::BTreeMap;
use std::fmt;
use std::path::Path;

use anyhow::Context as _;

/// One CSV cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A real number, written in its shortest round-trip form (Rust's `{:?}`:
    /// scientific below 1e-4 and from 1e16).
    Number(f64),
    /// A count or an index.
    Integer(i64),
    /// A label (a mode name, a configuration label).
    Text(String),
    /// No value for this row (e.g. an increment past the last sample).
    Empty,
}

impl fmt::Display for Cell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Number(value) => write!(f, "{value:?}"),
            Self::Integer(value) => write!(f, "{value}"),
            Self::Text(text) => f.write_str(text),
            Self::Empty => Ok(()),
        }
    }
}

impl From<f64> for Cell {
    fn from(value: f64) -> Self {
        Self::Number(value)
    }
}

impl From<Option<f64>> for Cell {
    fn from(value: Option<f64>) -> Self {
        value.map_or(Self::Empty, Self::Number)
    }
}

impl From<usize> for Cell {
    fn from(value: usize) -> Self {
        i64::try_from(value).map_or(Self::Number(value as f64), Self::Integer)
    }
}

impl From<&str> for Cell {
    fn from(text: &str) -> Self {
        Self::Text(text.to_owned())
    }
}

impl From<String> for Cell {
    fn from(text: String) -> Self {
        Self::Text(text)
    }
}

/// How far a fresh number may drift from the committed one:
/// `|fresh − expected| ≤ abs + rel · max(|fresh|, |expected|)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Absolute part, in the column's unit.
    pub abs: f64,
    /// Relative part.
    pub rel: f64,
}

impl Tolerance {
    /// Default for every numeric column: the same code on the same kind of
    /// machine gives the same bits, so only a few ulps of drift (from a
    /// reordered sum, a different libm) are allowed; the absolute part covers
    /// round-off noise around zero in quantities of order 1.
    pub const DEFAULT: Self = Self {
        abs: 1e-14,
        rel: 1e-9,
    };

    /// Whether `fresh` is within the tolerance of `expected` (NaN equals NaN).
    pub fn accepts(self, fresh: f64, expected: f64) -> bool {
        if fresh.is_nan() || expected.is_nan() {
            return fresh.is_nan() && expected.is_nan();
        }
        if fresh == expected {
            return true;
        }
        (fresh - expected).abs() <= self.abs + self.rel * fresh.abs().max(expected.abs())
    }
}

/// A named table: written to `<artifact>/<name>.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    name: String,
    columns: Vec<String>,
    rows: Vec<Vec<Cell>>,
    tolerances: BTreeMap<String, Tolerance>,
}

impl Table {
    /// An empty table with the given column names.
    pub fn new(name: &str, columns: &[impl AsRef<str>]) -> Self {
        Self {
            name: name.to_owned(),
            columns: columns
                .iter()
                .map(|column| column.as_ref().to_owned())
                .collect(),
            rows: Vec::new(),
            tolerances: BTreeMap::new(),
        }
    }

    /// Sets the `--check` tolerance of one column (the others use
    /// [`Tolerance::DEFAULT`]).
    ///
    /// # Panics
    ///
    /// If the table has no such column.
    #[track_caller]
    pub fn with_tolerance(mut self, column: &str, tolerance: Tolerance) -> Self {
        assert!(
            self.columns.iter().any(|name| name == column),
            "table `{}` has no column `{column}`",
            self.name
        );
        self.tolerances.insert(column.to_owned(), tolerance);
        self
    }

    /// Appends one row.
    ///
    /// # Panics
    ///
    /// If the row's length differs from the number of columns.
    #[track_caller]
    pub fn push(&mut self, row: Vec<Cell>) {
        assert_eq!(
            row.len(),
            self.columns.len(),
            "row of {} cells for table `{}` with columns {:?}",
            row.len(),
            self.name,
            self.columns
        );
        self.rows.push(row);
    }

    /// The CSV file name.
    pub fn file_name(&self) -> String {
        format!("{}.csv", self.name)
    }

    /// The tolerance `--check` applies to `column`.
    pub fn tolerance(&self, column: &str) -> Tolerance {
        self.tolerances
            .get(column)
            .copied()
            .unwrap_or(Tolerance::DEFAULT)
    }

    /// Writes the table as CSV with a header row.
    pub fn write_csv(&self, path: &Path) -> anyhow::Result<()> {
        let mut writer =
            csv::Writer::from_path(path).with_context(|| format!("creating {}", path.display()))?;
        writer.write_record(&self.columns)?;
        for row in &self.rows {
            writer.write_record(row.iter().map(ToString::to_string))?;
        }
        writer
            .flush()
            .with_context(|| format!("writing {}", path.display()))?;
        Ok(())
    }
}

/// A CSV file read back as text: header and rows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CsvText {
    /// Column names.
    pub columns: Vec<String>,
    /// Cells as written.
    pub rows: Vec<Vec<String>>,
}

/// Reads a CSV file written by [`Table::write_csv`].
pub fn read_csv(path: &Path) -> anyhow::Result<CsvText> {
    let mut reader =
        csv::Reader::from_path(path).with_context(|| format!("opening {}", path.display()))?;
    let columns = reader.headers()?.iter().map(str::to_owned).collect();
    let rows = reader
        .records()
        .map(|record| record.map(|record| record.iter().map(str::to_owned).collect()))
        .collect::<Result<_, _>>()
        .with_context(|| format!("reading {}", path.display()))?;
    Ok(CsvText { columns, rows })
}

/// Compares a fresh CSV with the expected one: same header, same number of
/// rows, numbers within `tolerance(column)`, everything else equal. Returns one
/// line per difference (at most `max_lines`, then a count of the rest).
pub fn compare_csv(
    fresh: &CsvText,
    expected: &CsvText,
    tolerance: impl Fn(&str) -> Tolerance,
    max_lines: usize,
) -> Vec<String> {
    if fresh.columns != expected.columns {
        return vec![format!(
            "columns {:?}, expected {:?}",
            fresh.columns, expected.columns
        )];
    }
    let mut differences = Vec::new();
    if fresh.rows.len() != expected.rows.len() {
        differences.push(format!(
            "{} rows, expected {}",
            fresh.rows.len(),
            expected.rows.len()
        ));
    }
    let mut count = differences.len();
    for (index, (fresh_row, expected_row)) in fresh.rows.iter().zip(&expected.rows).enumerate() {
        for ((column, fresh_cell), expected_cell) in
            fresh.columns.iter().zip(fresh_row).zip(expected_row)
        {
            if cells_agree(fresh_cell, expected_cell, tolerance(column)) {
                continue;
            }
            count += 1;
            if differences.len() < max_lines {
                differences.push(format!(
                    "row {} column `{column}`: {fresh_cell}, expected {expected_cell}",
                    index + 1
                ));
            }
        }
    }
    if count > differences.len() {
        differences.push(format!("… {} more differences", count - differences.len()));
    }
    differences
}

/// A number cell agrees within the tolerance; a text cell (a verdict's
/// reason, say) when its words are the same and the numbers it prints agree
/// within the tolerance, so that round-off in a printed residual does not
/// count as a difference while a changed word or value does.
fn cells_agree(fresh: &str, expected: &str, tolerance: Tolerance) -> bool {
    if fresh == expected {
        return true;
    }
    match (fresh.parse::<f64>(), expected.parse::<f64>()) {
        (Ok(fresh), Ok(expected)) => tolerance.accepts(fresh, expected),
        _ => {
            let (fresh_words, fresh_numbers) = split_numbers(fresh);
            let (expected_words, expected_numbers) = split_numbers(expected);
            fresh_words == expected_words
                && fresh_numbers.len() == expected_numbers.len()
                && fresh_numbers
                    .iter()
                    .zip(&expected_numbers)
                    .all(|(&f, &e)| tolerance.accepts(f, e))
        }
    }
}

/// The numbers a text prints (ASCII decimal literals such as `4.0351e-16`,
/// `-3`, `0.0020532`, each the longest prefix of its run of digits, signs,
/// points and exponents that parses) and the text around them.
fn split_numbers(text: &str) -> (Vec<&str>, Vec<f64>) {
    let bytes = text.as_bytes();
    let is_number_byte =
        |b: u8| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'E' | b'+' | b'-');
    let (mut words, mut numbers) = (Vec::new(), Vec::new());
    let (mut word_start, mut i) = (0, 0);
    while i < bytes.len() {
        let starts_number = bytes[i].is_ascii_digit()
            || (bytes[i] == b'-' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts_number {
            let run_end = i
                + 1
                + bytes[i + 1..]
                    .iter()
                    .take_while(|&&b| is_number_byte(b))
                    .count();
            // The run is ASCII, so every end inside it is a char boundary.
            if let Some((end, value)) = (i + 1..=run_end)
                .rev()
                .find_map(|end| text[i..end].parse::<f64>().ok().map(|value| (end, value)))
            {
                words.push(&text[word_start..i]);
                numbers.push(value);
                word_start = end;
                i = end;
                continue;
            }
        }
        i += 1;
    }
    words.push(&text[word_start..]);
    (words, numbers)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    fn sample_table() -> Table {
        let mut table = Table::new("sample", &["mode", "k", "t_s", "error_m"]).with_tolerance(
            "error_m",
            Tolerance {
                abs: 1e-12,
                rel: 0.0,
            },
        );
        table.push(vec![
            "first_order".into(),
            0_usize.into(),
            0.0.into(),
            0.0.into(),
        ]);
        table.push(vec![
            "exact, quoted".into(),
            1_usize.into(),
            0.1.into(),
            Cell::from(1.0 / 3.0),
        ]);
        table.push(vec![
            "first_order".into(),
            2_usize.into(),
            Cell::Empty,
            f64::NAN.into(),
        ]);
        table
    }

    fn write_and_read(table: &Table, name: &str) -> CsvText {
        let dir = std::env::temp_dir().join(format!("xtask-table-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(table.file_name());
        table.write_csv(&path).unwrap();
        let text = read_csv(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        text
    }

    #[test]
    fn csv_round_trip_keeps_every_number_bit_for_bit() {
        let table = sample_table();
        let text = write_and_read(&table, "round-trip");
        assert_eq!(text.columns, ["mode", "k", "t_s", "error_m"]);
        assert_eq!(text.rows.len(), table.rows.len());
        for (row, written) in table.rows.iter().zip(&text.rows) {
            for (cell, read) in row.iter().zip(written) {
                match cell {
                    Cell::Number(value) if value.is_nan() => assert_eq!(read, "NaN"),
                    Cell::Number(value) => assert_eq!(read.parse::<f64>().unwrap(), *value),
                    other => assert_eq!(read, &other.to_string()),
                }
            }
        }
        assert!(compare_csv(&text, &text, |column| table.tolerance(column), 10).is_empty());
    }

    #[test]
    fn text_cells_compare_their_words_exactly_and_their_numbers_within_tolerance() {
        let reason = |residual: &str, count: &str| {
            format!(
                "expected 0 m (SPEC §2, eq 50); |ours − expected| = {residual} m, {count} links"
            )
        };
        let expected = reason("4.0351e-16", "4");
        let tolerance = Tolerance::DEFAULT;
        assert!(cells_agree(
            &reason("5.9005e-16", "4"),
            &expected,
            tolerance
        ));
        assert!(!cells_agree(&reason("2.0e-3", "4"), &expected, tolerance));
        assert!(!cells_agree(
            &reason("4.0351e-16", "3"),
            &expected,
            tolerance
        ));
        assert!(!cells_agree(
            &expected.replace("links", "modules"),
            &expected,
            tolerance
        ));
        assert!(!cells_agree("trend holds", "trend fails", tolerance));
        assert_eq!(
            split_numbers("(1-2-3) at -0.5 and 1e-3, eq 50"),
            (
                vec!["(", "", "", ") at ", " and ", ", eq ", ""],
                vec![1.0, -2.0, -3.0, -0.5, 1e-3, 50.0]
            )
        );
    }

    #[test]
    fn tolerance_accepts_within_and_rejects_beyond() {
        let tolerance = Tolerance {
            abs: 1e-12,
            rel: 1e-9,
        };
        assert!(tolerance.accepts(1.0, 1.0 + 0.5e-9));
        assert!(!tolerance.accepts(1.0, 1.0 + 2e-9));
        assert!(tolerance.accepts(0.0, 0.9e-12));
        assert!(!tolerance.accepts(0.0, 1.1e-12));
        assert!(tolerance.accepts(f64::NAN, f64::NAN));
        assert!(!tolerance.accepts(f64::NAN, 0.0));
        assert!(tolerance.accepts(f64::INFINITY, f64::INFINITY));
        assert!(!Tolerance::DEFAULT.accepts(0.1609, 0.169));
    }

    #[test]
    fn comparison_uses_the_column_tolerance_and_reports_each_difference() {
        let table = sample_table();
        let expected = write_and_read(&table, "expected");
        let mut fresh = expected.clone();
        // Within error_m's absolute 1e-12, beyond t_s's default.
        fresh.rows[1][3] = (1.0_f64 / 3.0 + 5e-13).to_string();
        assert!(compare_csv(&fresh, &expected, |column| table.tolerance(column), 10).is_empty());
        fresh.rows[1][2] = "0.1000001".to_owned();
        fresh.rows[0][0] = "exact".to_owned();
        let differences = compare_csv(&fresh, &expected, |column| table.tolerance(column), 10);
        assert_eq!(differences.len(), 2, "{differences:?}");
        assert!(
            differences[0].contains("row 1 column `mode`"),
            "{differences:?}"
        );
        assert!(
            differences[1].contains("row 2 column `t_s`"),
            "{differences:?}"
        );
        let capped = compare_csv(&fresh, &expected, |column| table.tolerance(column), 1);
        assert_eq!(capped.len(), 2);
        assert!(capped[1].contains("1 more"), "{capped:?}");
    }

    #[test]
    fn comparison_reports_changed_shape() {
        let table = sample_table();
        let expected = write_and_read(&table, "shape");
        let mut fewer = expected.clone();
        fewer.rows.pop();
        let differences = compare_csv(&fewer, &expected, |_| Tolerance::DEFAULT, 10);
        assert_eq!(differences, ["2 rows, expected 3"]);
        let mut renamed = expected.clone();
        renamed.columns[2] = "t".to_owned();
        assert_eq!(
            compare_csv(&renamed, &expected, |_| Tolerance::DEFAULT, 10).len(),
            1
        );
    }

    #[test]
    #[should_panic(expected = "row of 2 cells")]
    fn a_short_row_is_a_contract_violation() {
        let mut table = Table::new("short", &["a_m", "b_m", "c_m"]);
        table.push(vec![1.0.into(), 2.0.into()]);
    }
}
