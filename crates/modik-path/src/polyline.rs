//! Polylines read from CSV (`x,y,z` or `t,x,y,z`, header optional).

use std::io::Read;

use nalgebra::Point3;

use crate::error::{Error, Result};
use crate::path::{Path, Samples};

const XYZ: [&str; 3] = ["x", "y", "z"];
const TXYZ: [&str; 4] = ["t", "x", "y", "z"];

impl Samples {
    /// Reads a polyline from CSV: records `x,y,z` (m) or `t,x,y,z`, fields
    /// trimmed, blank lines and lines starting with `#` skipped.
    ///
    /// The first record is a header when none of its fields is a number; its
    /// names are not interpreted (so `t_s,x_m,y_m,z_m` works), only its field
    /// count. Otherwise the first data record fixes the layout. Points are not
    /// validated beyond being finite: see [`Path::from_samples`].
    ///
    /// # Errors
    /// [`Error::CsvLayout`] (a first record with neither 3 nor 4 fields),
    /// [`Error::CsvFieldCount`] (a record with not as many fields as the
    /// first), [`Error::CsvBadField`] (a field that is not a
    /// finite number) and [`Error::CsvRead`], each naming the 1-based line.
    pub fn read_csv<R: Read>(reader: R) -> Result<Self> {
        // A final newline makes every record end with one, so the record just
        // read is on the line before the reader's position (csv's own record
        // positions point before any skipped blank or comment lines).
        let mut csv = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(reader.chain(&b"\n"[..]));
        let mut names: Option<&'static [&'static str]> = None;
        let mut points = Vec::new();
        let mut times = Vec::new();
        let mut record = csv::StringRecord::new();
        loop {
            let read = csv.read_record(&mut record);
            let line = csv.position().line().saturating_sub(1);
            match read {
                Ok(true) => {}
                Ok(false) => break,
                Err(error) => return Err(Error::CsvRead { line, error }),
            }
            let layout = match names {
                Some(layout) => layout,
                None => {
                    let layout = layout_for(line, record.len())?;
                    names = Some(layout);
                    if record.iter().all(|field| field.parse::<f64>().is_err()) {
                        continue;
                    }
                    layout
                }
            };
            if record.len() != layout.len() {
                return Err(Error::CsvFieldCount {
                    line,
                    expected: layout.len(),
                    found: record.len(),
                });
            }
            let mut values = [0.0; 4];
            for (column, ((field, name), value)) in
                record.iter().zip(layout).zip(&mut values).enumerate()
            {
                *value = match field.parse::<f64>() {
                    Ok(v) if v.is_finite() => v,
                    _ => {
                        return Err(Error::CsvBadField {
                            line,
                            column: column + 1,
                            name,
                            field: field.to_owned(),
                        });
                    }
                };
            }
            let (t, xyz) = if layout.len() == 4 {
                (Some(values[0]), &values[1..])
            } else {
                (None, &values[..3])
            };
            points.push(Point3::new(xyz[0], xyz[1], xyz[2]));
            times.extend(t);
        }
        let has_times = names.is_some_and(|layout| layout.len() == 4);
        Ok(Self {
            points,
            times: has_times.then_some(times),
        })
    }

    /// Reads a polyline from a CSV file, as [`Samples::read_csv`].
    ///
    /// # Errors
    /// [`Error::Io`] when the file cannot be opened, else as [`Samples::read_csv`].
    pub fn read_csv_file(path: impl AsRef<std::path::Path>) -> Result<Self> {
        let path = path.as_ref();
        let file = std::fs::File::open(path).map_err(|error| Error::Io {
            path: path.to_owned(),
            error,
        })?;
        Self::read_csv(std::io::BufReader::new(file))
    }
}

fn layout_for(line: u64, fields: usize) -> Result<&'static [&'static str]> {
    match fields {
        3 => Ok(&XYZ),
        4 => Ok(&TXYZ),
        found => Err(Error::CsvLayout { line, found }),
    }
}

impl Path {
    /// Reads and validates a polyline from CSV ([`Samples::read_csv`], then
    /// [`Path::from_samples`]).
    ///
    /// # Errors
    /// As those two functions.
    pub fn read_csv<R: Read>(reader: R) -> Result<Self> {
        Self::from_samples(Samples::read_csv(reader)?)
    }

    /// Reads and validates a polyline from a CSV file.
    ///
    /// # Errors
    /// As [`Samples::read_csv_file`] and [`Path::from_samples`].
    pub fn read_csv_file(path: impl AsRef<std::path::Path>) -> Result<Self> {
        Self::from_samples(Samples::read_csv_file(path)?)
    }
}
