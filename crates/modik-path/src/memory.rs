//! The one memory rule for paths: every command and binding refuses, before
//! sampling or tracking, a path whose data would not fit in
//! [`MEMORY_BUDGET_BYTES`].

use crate::error::{Error, Result};
use crate::sampling::MAX_SAMPLES;

/// The memory a run allows itself for the data it keeps per path point,
/// bytes: a third of a 24 GiB machine.
pub const MEMORY_BUDGET_BYTES: u64 = 8 << 30;

/// The bytes a run keeps per path point with `workers` runs of a chain of
/// `dof` joints in memory at once, measured with `/usr/bin/time` (peak
/// resident memory of `modik rank --points 400000`): about 100 for the path
/// and its placed copy, and per run about 150 for its samples' diagnostics
/// (the tracker's the most) plus 16 per joint (its values and
/// displacements).
pub fn bytes_per_point(workers: usize, dof: usize) -> u64 {
    let (workers, dof) = (workers as u64, dof as u64);
    100_u64.saturating_add(workers.saturating_mul(dof.saturating_mul(16).saturating_add(150)))
}

/// The most points that fit in [`MEMORY_BUDGET_BYTES`] at
/// [`bytes_per_point`]`(workers, dof)`, at most [`MAX_SAMPLES`].
pub fn max_points(workers: usize, dof: usize) -> usize {
    usize::try_from(MEMORY_BUDGET_BYTES / bytes_per_point(workers, dof))
        .unwrap_or(usize::MAX)
        .min(MAX_SAMPLES)
}

/// Checks that `count` points fit ([`max_points`]).
///
/// # Errors
/// [`Error::TooLargeForMemory`] with the count, the limit and its reason.
pub fn check_points_fit(count: usize, workers: usize, dof: usize) -> Result<()> {
    let max = max_points(workers, dof);
    if count > max {
        return Err(Error::TooLargeForMemory {
            count,
            max,
            workers,
            bytes_per_point: bytes_per_point(workers, dof),
        });
    }
    Ok(())
}
