//! Raw samples and the validated [`Path`].

use modik_geometry::stable_norm;
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::curve::Curve;
use crate::error::{Axis, Error, Result};
use crate::sampling::Sampling;

/// The largest coordinate a path may have, m: a robot's workspace is far
/// smaller, and squares of larger numbers would leave the range in which
/// the map's products are accurate.
pub const MAX_COORDINATE_M: f64 = 1e6;

/// The shortest segment a path may have, m (a picometre).
pub const MIN_SEGMENT_M: f64 = 1e-12;

/// The shortest segment relative to the path's size (its largest
/// coordinate): below it the segment's direction has fewer than four
/// correct digits.
pub const SEGMENT_RELATIVE_TOL: f64 = 1e-12;

/// Unvalidated path samples: points and optional times, as read or generated.
///
/// Turn them into a [`Path`] with [`Path::from_samples`] (which validates);
/// [`Samples::dedup_consecutive`] removes the zero-length segments that
/// validation rejects.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Samples {
    /// Sample points `p_k`, m.
    pub points: Vec<Point3<f64>>,
    /// Optional sample times `t_k` (or curve parameters), one per point.
    pub times: Option<Vec<f64>>,
}

/// What [`Samples::dedup_consecutive`] kept and removed.
#[derive(Debug, Clone, PartialEq)]
pub struct Deduplicated {
    /// The samples without consecutive repeats.
    pub samples: Samples,
    /// Original indices of the removed points (each equal to its predecessor).
    pub removed: Vec<usize>,
}

impl Samples {
    /// Removes every point exactly equal to the point before it (keeping the
    /// first of a run, and its time), so that no segment has zero length.
    pub fn dedup_consecutive(self) -> Deduplicated {
        let Samples { points, times } = self;
        let mut kept_points = Vec::with_capacity(points.len());
        let mut kept_times = times.as_ref().map(|t| Vec::with_capacity(t.len()));
        let mut removed = Vec::new();
        for (index, point) in points.iter().enumerate() {
            if index > 0 && points[index - 1] == *point {
                removed.push(index);
                continue;
            }
            kept_points.push(*point);
            if let (Some(kept), Some(&t)) = (
                kept_times.as_mut(),
                times.as_ref().and_then(|t| t.get(index)),
            ) {
                kept.push(t);
            }
        }
        Deduplicated {
            samples: Samples {
                points: kept_points,
                times: kept_times,
            },
            removed,
        }
    }
}

/// A validated path: at least two finite points, no two consecutive points
/// equal, and, when present, one finite, strictly increasing time per point.
///
/// Paper: the sampled task path `p_k`, `k = 0..n−1` (SPEC §1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Samples", into = "Samples")]
pub struct Path {
    points: Vec<Point3<f64>>,
    times: Option<Vec<f64>>,
}

impl Path {
    /// A path through `points`, without times.
    ///
    /// # Errors
    /// [`Error::TooFewPoints`], [`Error::NonFiniteCoordinate`], [`Error::DuplicatePoint`].
    pub fn new(points: Vec<Point3<f64>>) -> Result<Self> {
        Self::from_samples(Samples {
            points,
            times: None,
        })
    }

    /// A path through `points` with one time per point.
    ///
    /// # Errors
    /// Those of [`Path::new`], plus [`Error::TimeCountMismatch`],
    /// [`Error::NonFiniteTime`] and [`Error::NonIncreasingTime`].
    pub fn with_times(points: Vec<Point3<f64>>, times: Vec<f64>) -> Result<Self> {
        Self::from_samples(Samples {
            points,
            times: Some(times),
        })
    }

    /// Validates raw samples.
    ///
    /// # Errors
    /// As [`Path::with_times`] (time checks only when times are present).
    pub fn from_samples(samples: Samples) -> Result<Self> {
        let Samples { points, times } = samples;
        if points.len() < 2 {
            return Err(Error::TooFewPoints {
                count: points.len(),
            });
        }
        for (index, p) in points.iter().enumerate() {
            for (axis, &value) in Axis::ALL.iter().zip(p.coords.iter()) {
                if !value.is_finite() {
                    return Err(Error::NonFiniteCoordinate {
                        index,
                        axis: *axis,
                        value,
                    });
                }
                if value.abs() > MAX_COORDINATE_M {
                    return Err(Error::CoordinateTooLarge {
                        index,
                        axis: *axis,
                        value,
                    });
                }
            }
        }
        if let Some(times) = &times {
            validate_times(points.len(), times)?;
        }
        if let Some(index) = points.windows(2).position(|w| w[0] == w[1]) {
            let p = points[index];
            return Err(Error::DuplicatePoint {
                index,
                x: p.x,
                y: p.y,
                z: p.z,
            });
        }
        let size = points.iter().map(|p| p.coords.amax()).fold(0.0, f64::max);
        let minimum_m = MIN_SEGMENT_M.max(SEGMENT_RELATIVE_TOL * size);
        let short = points.windows(2).enumerate().find_map(|(index, w)| {
            let length_m = stable_norm(&(w[1] - w[0]));
            (length_m < minimum_m).then_some(Error::ShortSegment {
                index,
                length_m,
                minimum_m,
            })
        });
        if let Some(error) = short {
            return Err(error);
        }
        Ok(Self { points, times })
    }

    /// Samples `curve` over its domain.
    ///
    /// Times are the curve parameters `t_k` (see [`Sampling`]).
    ///
    /// # Errors
    /// Those of [`Sampling::times`] and of [`Path::with_times`] (e.g. a closure
    /// returning NaN, or a constant curve).
    pub fn from_curve<C: Curve + ?Sized>(curve: &C, sampling: &Sampling) -> Result<Self> {
        let times = sampling.times(curve.domain())?;
        let points = times.iter().map(|&t| curve.point(t)).collect();
        Self::with_times(points, times)
    }

    /// The points `p_k`, m.
    pub fn points(&self) -> &[Point3<f64>] {
        &self.points
    }

    /// The times `t_k`, if the path has them.
    pub fn times(&self) -> Option<&[f64]> {
        self.times.as_deref()
    }

    /// Number of points `n` (at least 2).
    pub fn point_count(&self) -> usize {
        self.points.len()
    }

    /// Gives back the raw samples.
    pub fn into_samples(self) -> Samples {
        Samples {
            points: self.points,
            times: self.times,
        }
    }
}

fn validate_times(points: usize, times: &[f64]) -> Result<()> {
    if times.len() != points {
        return Err(Error::TimeCountMismatch {
            points,
            times: times.len(),
        });
    }
    if let Some((index, &value)) = times.iter().enumerate().find(|(_, t)| !t.is_finite()) {
        return Err(Error::NonFiniteTime { index, value });
    }
    if let Some(k) = times.windows(2).position(|w| w[1] <= w[0]) {
        return Err(Error::NonIncreasingTime {
            index: k + 1,
            previous: times[k],
            value: times[k + 1],
        });
    }
    Ok(())
}

impl TryFrom<Samples> for Path {
    type Error = Error;

    fn try_from(samples: Samples) -> Result<Self> {
        Self::from_samples(samples)
    }
}

impl From<Path> for Samples {
    fn from(path: Path) -> Self {
        path.into_samples()
    }
}
