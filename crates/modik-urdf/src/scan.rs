//! A first pass over a URDF's text, before urdf-rs reads it: the nesting
//! bounded (urdf-rs's XML reader recurses once a level, so a file nested
//! 12,000 levels deep overflows the stack), and every number of an
//! `<origin>`, `<axis>` or `<limit>` checked where it is written (urdf-rs
//! drops tokens that are not numbers, reads a zero or NaN quaternion as the
//! identity and takes any finite length).

use modik_geometry::{MAX_ROTATION_ANGLE_RAD, MAX_TRANSLATION_M};
use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

use crate::error::{Error, Result};

/// The deepest nesting of elements read, `<robot>` being level 1. URDF
/// robots nest a handful of levels (robot, link, visual, geometry, mesh;
/// a few more in `<gazebo>` extensions); 100 levels of urdf-rs's recursion
/// fit in a small thread's stack.
pub const MAX_URDF_DEPTH: usize = 100;

/// The URDF version from which `quat_xyzw` is read (urdf-rs ignores it
/// before, as urdfdom does).
const QUATERNION_VERSION: (u32, u32) = (1, 1);

/// Checks `text`'s nesting and the numbers modik reads from it.
///
/// # Errors
/// [`Error::Parse`] for text that is not XML, [`Error::TooDeep`] beyond
/// [`MAX_URDF_DEPTH`] levels, [`Error::BadValue`] for a number that is
/// malformed, not finite, beyond ±[`MAX_TRANSLATION_M`] (lengths) or
/// [`MAX_ROTATION_ANGLE_RAD`] (angles), or a zero quaternion.
pub(crate) fn scan(text: &str) -> Result<()> {
    let mut reader = Reader::from_str(text);
    let mut depth = 0_usize;
    let mut version = (1, 0);
    // The joint or link (a child of `<robot>`) being read.
    let mut owner: Option<String> = None;
    let mut lines = Lines::default();
    loop {
        let at = lines.at(text, reader.buffer_position());
        let event = reader.read_event().map_err(|e| {
            Error::Parse(format!(
                "line {}: {e}",
                lines.at(text, reader.error_position())
            ))
        })?;
        let (start, empty) = match &event {
            Event::Start(start) => (start, false),
            Event::Empty(start) => (start, true),
            Event::End(_) => {
                depth = depth.saturating_sub(1);
                if depth < 2 {
                    owner = None;
                }
                continue;
            }
            Event::Eof => return Ok(()),
            _ => continue,
        };
        depth += 1;
        if depth > MAX_URDF_DEPTH {
            return Err(Error::TooDeep {
                line: at,
                max: MAX_URDF_DEPTH,
            });
        }
        let tag = start.name();
        match (depth, tag.as_ref()) {
            (1, _) => {
                version = attribute(start, "version", "robot", at)?
                    .as_deref()
                    .and_then(parse_version)
                    .unwrap_or((1, 0));
            }
            (2, kind @ (b"joint" | b"link")) => {
                let kind = if kind == b"joint" { "joint" } else { "link" };
                let name = attribute(start, "name", kind, at)?.unwrap_or_default();
                owner = Some(format!("{kind} '{name}'"));
            }
            _ => {
                if let Some(owner) = &owner {
                    check_element(start, owner, version, at)?;
                }
            }
        }
        if empty {
            depth -= 1;
            if depth < 2 {
                owner = None;
            }
        }
    }
}

/// Line numbers of byte positions that only move forward, counted as they
/// go (counting from the start each time made the scan quadratic).
#[derive(Default)]
struct Lines {
    /// The position counted up to.
    position: usize,
    /// The newlines before it.
    newlines: usize,
}

impl Lines {
    /// The 1-based line of byte `position` of `text` (at or after the last
    /// one asked for; an earlier one gets the last one's line).
    fn at(&mut self, text: &str, position: u64) -> usize {
        let end = usize::try_from(position).map_or(text.len(), |p| p.min(text.len()));
        if end > self.position {
            let newlines = text.as_bytes()[self.position..end]
                .iter()
                .filter(|&&b| b == b'\n')
                .count();
            self.newlines += newlines;
            self.position = end;
        }
        1 + self.newlines
    }
}

/// `major.minor` as urdf-rs reads `<robot version>` (a malformed value is
/// version 1.0).
fn parse_version(value: &str) -> Option<(u32, u32)> {
    let (major, minor) = value.trim().split_once('.')?;
    Some((major.parse().ok()?, minor.parse().ok()?))
}

/// The unescaped value of attribute `name` of `start`, if it has one.
fn attribute(start: &BytesStart<'_>, name: &str, owner: &str, at: usize) -> Result<Option<String>> {
    let bad = |e: &dyn std::fmt::Display| Error::Parse(format!("line {at}: {owner}: {e}"));
    match start.try_get_attribute(name).map_err(|e| bad(&e))? {
        Some(a) => Ok(Some(a.unescape_value().map_err(|e| bad(&e))?.into_owned())),
        None => Ok(None),
    }
}

/// What a numeric attribute holds.
#[derive(Clone, Copy)]
enum Kind {
    /// Three lengths, m, each within ±[`MAX_TRANSLATION_M`].
    Lengths,
    /// Three angles, rad, each within ±[`MAX_ROTATION_ANGLE_RAD`].
    Angles,
    /// A direction: three finite numbers.
    Direction,
    /// A quaternion `x y z w` of positive, finite squared length.
    Quaternion,
    /// One number, not NaN (infinite limits mean none in URDF 1.2).
    Limit,
}

/// Checks the numeric attributes of an element inside `owner`.
fn check_element(
    start: &BytesStart<'_>,
    owner: &str,
    version: (u32, u32),
    at: usize,
) -> Result<()> {
    let (tag, attributes): (&'static str, &[(&'static str, Kind)]) = match start.name().as_ref() {
        b"origin" => (
            "origin",
            &[
                ("xyz", Kind::Lengths),
                ("rpy", Kind::Angles),
                ("quat_xyzw", Kind::Quaternion),
            ],
        ),
        b"axis" => ("axis", &[("xyz", Kind::Direction)]),
        b"limit" => (
            "limit",
            &[
                ("lower", Kind::Limit),
                ("upper", Kind::Limit),
                ("effort", Kind::Limit),
                ("velocity", Kind::Limit),
                ("acceleration", Kind::Limit),
                ("deceleration", Kind::Limit),
                ("jerk", Kind::Limit),
            ],
        ),
        _ => return Ok(()),
    };
    for &(name, kind) in attributes {
        let Some(value) = attribute(start, name, owner, at)? else {
            continue;
        };
        let bad = |problem: String| Error::BadValue {
            owner: owner.to_owned(),
            line: at,
            element: tag,
            attribute: name,
            value: value.clone(),
            problem,
        };
        if matches!(kind, Kind::Quaternion) && version < QUATERNION_VERSION {
            return Err(bad(format!(
                "quat_xyzw is read from URDF 1.1 on and this robot is version {}.{}, so it would be ignored (give rpy, or version=\"1.1\" on <robot>)",
                version.0, version.1
            )));
        }
        let mut numbers = Vec::new();
        for token in value.split_whitespace() {
            match token.parse::<f64>() {
                Ok(number) if number.is_nan() => {
                    return Err(bad(format!("'{token}' is not a number")));
                }
                Ok(number) => numbers.push(number),
                Err(_) => return Err(bad(format!("'{token}' is not a number"))),
            }
        }
        let count = match kind {
            Kind::Limit => 1,
            Kind::Quaternion => 4,
            _ => 3,
        };
        if numbers.len() != count {
            return Err(bad(format!(
                "{} numbers where {count} are expected",
                numbers.len()
            )));
        }
        if !matches!(kind, Kind::Limit)
            && let Some(number) = numbers.iter().find(|v| !v.is_finite())
        {
            return Err(bad(format!("{number} is not finite")));
        }
        match kind {
            Kind::Lengths => {
                if let Some(number) = numbers.iter().find(|v| v.abs() > MAX_TRANSLATION_M) {
                    return Err(bad(format!(
                        "{number:e} m is beyond the ±1e6 m accepted (is the file in the wrong unit?)"
                    )));
                }
            }
            Kind::Angles => {
                if let Some(number) = numbers.iter().find(|v| v.abs() > MAX_ROTATION_ANGLE_RAD) {
                    return Err(bad(format!(
                        "{number:e} rad is beyond the ±1e3 rad accepted (give the angle modulo 2π)"
                    )));
                }
            }
            Kind::Quaternion => {
                let squared: f64 = numbers.iter().map(|v| v * v).sum();
                if !(squared.is_normal()) {
                    return Err(bad(format!(
                        "the quaternion's squared length is {squared:e}, so it is no rotation (give a unit quaternion x y z w)"
                    )));
                }
            }
            Kind::Direction | Kind::Limit => {}
        }
    }
    Ok(())
}
