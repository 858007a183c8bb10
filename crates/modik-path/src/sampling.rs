//! Sampling a parameter interval by step or by count.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Largest number of samples [`Sampling::times`] produces; beyond it the
/// request is an [`Error::TooManySamples`] rather than an allocation failure.
pub const MAX_SAMPLES: usize = 100_000_000;

/// Tolerance, in steps, within which `t1` counts as a whole number of steps
/// from `t0` (so that `[0, 1)` at `dt = 0.1` has 10 points, whatever the
/// rounding of `(t1 − t0)/dt`). Scaled by `max(1, |t0|/dt, |t1|/dt)`, the size
/// of the rounding error of that quotient.
const STEP_SNAP: f64 = 1e-9;

/// A parameter interval `[t0, t1]` (closed or half-open as the sampling says).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    /// Start of the interval.
    pub t0: f64,
    /// End of the interval.
    pub t1: f64,
}

impl Interval {
    /// The interval `[t0, t1]` (not validated; sampling validates it).
    pub const fn new(t0: f64, t1: f64) -> Self {
        Self { t0, t1 }
    }

    fn validate(self) -> Result<Self> {
        if self.t0.is_finite() && self.t1.is_finite() && self.t1 > self.t0 {
            Ok(self)
        } else {
            Err(Error::InvalidInterval {
                t0: self.t0,
                t1: self.t1,
            })
        }
    }
}

/// How to sample a parameter interval `[t0, t1]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Sampling {
    /// `t_k = t0 + k·dt` for `k = 0, 1, …` while `t_k < t1`: half-open, like
    /// `numpy.arange`. `t1` itself is excluded even when it is a whole number
    /// of steps from `t0` up to rounding.
    Step {
        /// The step, in units of the parameter (s for a time, rad for the circle).
        dt: f64,
    },
    /// `n` equally spaced values with both ends included, like `numpy.linspace`.
    Count {
        /// Number of samples (at least 2).
        n: usize,
    },
}

impl Sampling {
    /// The sample parameters over `interval`.
    ///
    /// Each `t_k` is computed as `t0 + k·h` (never by repeated addition); with
    /// [`Sampling::Count`] the last value is exactly `t1`.
    ///
    /// # Errors
    /// [`Error::InvalidInterval`] (`t1 ≤ t0` or not finite),
    /// [`Error::InvalidStep`] (`dt ≤ 0` or not finite),
    /// [`Error::TooFewPoints`] (fewer than 2 samples) and
    /// [`Error::TooManySamples`].
    pub fn times(&self, interval: Interval) -> Result<Vec<f64>> {
        let Interval { t0, t1 } = interval.validate()?;
        let (count, step) = self.count_and_step(t0, t1)?;
        let mut times: Vec<f64> = (0..count).map(|k| t0 + k as f64 * step).collect();
        if let (Sampling::Count { .. }, Some(last)) = (self, times.last_mut()) {
            *last = t1;
        }
        Ok(times)
    }

    /// The number of samples [`Sampling::times`] gives over `interval`,
    /// without making them (to refuse a run too large before it starts).
    ///
    /// # Errors
    /// As [`Sampling::times`].
    pub fn count(&self, interval: Interval) -> Result<usize> {
        let Interval { t0, t1 } = interval.validate()?;
        Ok(self.count_and_step(t0, t1)?.0)
    }

    fn count_and_step(&self, t0: f64, t1: f64) -> Result<(usize, f64)> {
        Ok(match *self {
            Sampling::Step { dt } => (step_count(t0, t1, dt)?, dt),
            Sampling::Count { n } => {
                check_count(n as u64)?;
                // n ≥ 2 here, so the divisor is non-zero.
                (n, (t1 - t0) / (n - 1) as f64)
            }
        })
    }
}

/// Number of points of `arange(t0, t1, dt)`, decided robustly against the
/// rounding of `(t1 − t0)/dt`.
fn step_count(t0: f64, t1: f64, dt: f64) -> Result<usize> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::InvalidStep { dt });
    }
    let ratio = (t1 - t0) / dt;
    if ratio >= MAX_SAMPLES as f64 {
        return Err(Error::TooManySamples {
            // Saturating float-to-int conversion.
            count: ratio.ceil() as u64,
            limit: MAX_SAMPLES,
        });
    }
    let nearest = ratio.round();
    let snap = STEP_SNAP * 1f64.max(t0.abs() / dt).max(t1.abs() / dt);
    let count = if (ratio - nearest).abs() <= snap {
        nearest
    } else {
        ratio.ceil()
    };
    // 0 ≤ count ≤ MAX_SAMPLES: the cast is exact.
    let count = count as u64;
    check_count(count)?;
    Ok(count as usize)
}

fn check_count(count: u64) -> Result<()> {
    if count < 2 {
        return Err(Error::TooFewPoints {
            count: count as usize,
        });
    }
    if count > MAX_SAMPLES as u64 {
        return Err(Error::TooManySamples {
            count,
            limit: MAX_SAMPLES,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_number_of_steps_excludes_the_end() {
        for (t1, dt, n) in [
            (1.0, 0.1, 10),
            (0.3, 0.1, 3),
            (1.0, 0.001, 1000),
            (7.0, 0.7, 10),
        ] {
            let times = Sampling::Step { dt }.times(Interval::new(0.0, t1));
            assert_eq!(times.expect("valid").len(), n, "t1 = {t1}, dt = {dt}");
        }
    }

    #[test]
    fn interval_shorter_than_two_steps_is_too_few_points() {
        let err = Sampling::Step { dt: 2.0 }.times(Interval::new(0.0, 1.0));
        assert!(matches!(err, Err(Error::TooFewPoints { count: 1 })));
    }
}
