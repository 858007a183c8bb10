//! A free start (SPEC §6.1): the first sample of a path solved from the
//! seeds of [`start_seeds`], the distinct solutions tried in turn until a
//! run follows the path.

use std::vec;

use modik_geometry::Chain;
use nalgebra::Point3;

use crate::closest::{ClosestSettings, track_closest};
use crate::error::{Error, Result};
use crate::settings::MappingSettings;
use crate::start::start_seeds;
use crate::task::Task;
use crate::track::track;
use crate::trajectory::Trajectory;

/// Most runs from a free start: the run from the middle of the ranges and
/// those from the first seeds that solve the first sample at joint values
/// of their own.
pub const START_RUNS: usize = 6;

/// Joint distance, as a fraction of half the joint's range (1 for a joint
/// without one), below which two start solutions count as one: the exact
/// tracker converges a first sample to 1 nm, so solutions of one branch
/// agree far closer than this.
pub const SAME_START: f64 = 1e-6;

/// Whether two start solutions of `chain` count as one ([`SAME_START`]).
pub fn same_start(chain: &Chain, a: &[f64], b: &[f64]) -> bool {
    chain
        .joints()
        .iter()
        .zip(a.iter().zip(b))
        .all(|(joint, (x, y))| {
            let scale = joint
                .limits
                .map_or(1.0, |l| (0.5 * l.span()).max(f64::MIN_POSITIVE));
            (x - y).abs() <= SAME_START * scale
        })
}

/// The distinct solutions of a path's first target, lazily, one per seed
/// that gives joint values no start so far has ([`same_start`]): each seed
/// converged to the target by the exact tracker ([`track_closest`]), up to
/// [`START_RUNS`] starts counted with those [`StartSolutions::exclude`]d.
#[derive(Debug)]
pub struct StartSolutions<'a> {
    chain: &'a Chain,
    target: Point3<f64>,
    seeds: vec::IntoIter<Vec<f64>>,
    started: Vec<Vec<f64>>,
    settings: &'a ClosestSettings,
}

impl<'a> StartSolutions<'a> {
    /// The solutions of `target` from `seeds`, in their order.
    pub fn new(
        chain: &'a Chain,
        target: Point3<f64>,
        seeds: Vec<Vec<f64>>,
        settings: &'a ClosestSettings,
    ) -> Self {
        Self {
            chain,
            target,
            seeds: seeds.into_iter(),
            started: Vec::new(),
            settings,
        }
    }

    /// Counts `q` as a start already tracked: a seed solved to it is
    /// skipped, and it counts towards [`START_RUNS`].
    pub fn exclude(&mut self, q: &[f64]) {
        self.started.push(q.to_vec());
    }
}

impl Iterator for StartSolutions<'_> {
    type Item = Result<Vec<f64>>;

    fn next(&mut self) -> Option<Self::Item> {
        while self.started.len() < START_RUNS {
            let seed = self.seeds.next()?;
            let solved = match track_closest(self.chain, &[self.target], &seed, self.settings) {
                Ok(solved) => solved,
                Err(error) => return Some(Err(error)),
            };
            let q = solved.joints(0);
            if self
                .started
                .iter()
                .any(|other| same_start(self.chain, other, q))
            {
                continue;
            }
            self.started.push(q.to_vec());
            return Some(Ok(q.to_vec()));
        }
        None
    }
}

/// A run from a free start: the trajectory and where it started.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeRun {
    /// The joint trajectory.
    pub trajectory: Trajectory,
    /// The joint values it started from.
    pub start: Vec<f64>,
    /// How many starts were tracked (1: the middle of the ranges).
    pub runs: usize,
    /// Whether it follows the task ([`follows`]).
    pub follows: bool,
}

/// Whether `trajectory` follows `task`: a sample for every target, each
/// within `tolerance_m` and with every joint inside its range.
pub fn follows(trajectory: &Trajectory, task: &Task, tolerance_m: f64) -> bool {
    let steps = trajectory.steps();
    steps.len() == task.len()
        && steps
            .iter()
            .all(|s| s.position_error_m <= tolerance_m && s.limit_violations == 0)
}

/// `task` tracked by `chain` from a free start (SPEC §6.1), for a chain
/// whose start is not given: from the middle of the ranges
/// ([`start_seeds`]' first seed) first; while the run does not follow the
/// task within `tolerance_m` ([`follows`]; a failed sample does not), from
/// the next of the first target's [`StartSolutions`] over the other seeds
/// (the joints as the sequence's dimensions in chain order). The first run
/// that follows stands; where none does, the run from the middle, or its
/// failure.
///
/// # Errors
/// [`Error::FreeStartWithAngleSums`] for a task with angle-sum rows (the
/// seeds solve positions only), [`Error::InvalidSetting`] for a tolerance
/// that is not finite and non-negative; the run from the middle's failure
/// where no run follows; those of [`track_closest`] for a seed.
pub fn track_free(
    chain: &Chain,
    task: &Task,
    settings: &MappingSettings,
    tolerance_m: f64,
) -> Result<FreeRun> {
    if !(tolerance_m.is_finite() && tolerance_m >= 0.0) {
        return Err(Error::InvalidSetting {
            what: "tolerance_m",
            value: tolerance_m,
        });
    }
    if task.targets().iter().any(|t| !t.angle_sums.is_empty()) {
        return Err(Error::FreeStartWithAngleSums);
    }
    let dimensions: Vec<usize> = (0..chain.dof()).collect();
    let mut seeds = start_seeds(chain, &dimensions);
    let middle = seeds.remove(0);
    let first = track(chain, task, &middle, settings).map(|trajectory| FreeRun {
        follows: follows(&trajectory, task, tolerance_m),
        trajectory,
        start: middle.clone(),
        runs: 1,
    });
    if first.as_ref().is_ok_and(|run| run.follows) {
        return first;
    }
    let solved_middle = match &first {
        Ok(run) => run.trajectory.joints(0).to_vec(),
        Err(_) => middle,
    };
    let closest = ClosestSettings::reference();
    let mut starts = StartSolutions::new(chain, task.targets()[0].position_m, seeds, &closest);
    starts.exclude(&solved_middle);
    let mut runs = 1;
    for start in starts {
        let start = start?;
        runs += 1;
        if let Ok(trajectory) = track(chain, task, &start, settings)
            && follows(&trajectory, task, tolerance_m)
        {
            return Ok(FreeRun {
                trajectory,
                start,
                runs,
                follows: true,
            });
        }
    }
    first.map(|first| FreeRun { runs, ..first })
}
