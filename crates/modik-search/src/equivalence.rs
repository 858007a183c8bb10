//! Configurations that are provably identical in everything the search
//! reports, so that one evaluation serves them all.

use modik_modular::{Catalog, Configuration, ModuleKind};
use nalgebra::Vector3;

/// Decides which positions of a configuration may be permuted.
///
/// A configuration has a *run* when every one of its prismatic modules is
/// *translational* (every axis a signed basis vector of the module frame),
/// there are at least two of them, and nothing rotates between the first and
/// the last of them (no revolute module, no slot with a rotation after the
/// first): they then occupy consecutive positions. Permuting the modules of
/// the run leaves unchanged:
///
/// - the forward kinematics as a function of each module's joint values:
///   inside the run no frame rotates, so the run's transform is the sum of
///   its slot translations (tied to positions, so their sum is fixed), joint
///   translations and end-effector offsets, which commute;
/// - the world direction of every prismatic joint: all of them are columns
///   (±) of the one rotation entering the run, computed bit for bit alike,
///   so they are exactly parallel or orthonormal. The split of each
///   translation among the joints (modik-modular's `split.rs`, first row of
///   its case table) is then the projection `c = Uᵀ t` on orthonormal
///   directions shared in proportion to the ranges, which depends on the set
///   of joints and not on their order. (Prismatic joints separated by a
///   rotation can be nearly coplanar, where the split's least-squares
///   solve is ill-conditioned and its rank decision may depend on the
///   order: such configurations are never merged.)
/// - the frames of every joint after the run, hence the rotations;
/// - every cost term: each joint keeps its module's mass and displacement,
///   and the centres of mass of modules after the run do not move. The run's
///   own centres of mass do move, which matters only to a revolute joint
///   before the run, so a run that follows a revolute module must be
///   massless.
///
/// The start values must be per joint and independent of position (lower
/// end or middle of the range), which [`Classifier::new`] is told.
///
/// Identical holds in exact arithmetic. In floating point the summation
/// order inside the split differs, and a method's discontinuous decisions
/// (subproblem 2's branch at a near tie, a range cut by a round-off amount,
/// an iterative solution's stopping point) can follow that round-off, so a
/// member followed on its own may move differently. Each member therefore
/// reports its representative's run, which is a motion of the member too:
/// the representative's joint values with the run's modules permuted drive
/// the member's own forward kinematics along the same points (to the
/// summation order; a property test checks it).
#[derive(Debug, Clone)]
pub(crate) struct Classifier {
    /// Per catalog module: prismatic.
    prismatic: Vec<bool>,
    /// Per catalog module: prismatic with signed basis axes only.
    translational: Vec<bool>,
    /// Per catalog module: zero mass.
    massless: Vec<bool>,
    /// Per configuration position: the slot is a pure translation.
    slot_translational: Vec<bool>,
    enabled: bool,
}

impl Classifier {
    /// The classifier of `catalog`; with `enabled` false every configuration
    /// is its own class.
    pub(crate) fn new(catalog: &Catalog, enabled: bool) -> Self {
        let modules = catalog.modules();
        let prismatic: Vec<bool> = modules
            .iter()
            .map(|m| m.kind() == ModuleKind::Prismatic)
            .collect();
        Self {
            translational: modules
                .iter()
                .zip(&prismatic)
                .map(|(m, &p)| p && m.joints().iter().all(|j| is_signed_basis(&j.axis)))
                .collect(),
            prismatic,
            massless: modules.iter().map(|m| m.mass_kg() == 0.0).collect(),
            slot_translational: (0..modules.len())
                .map(|position| catalog.slot(position).rotation.angle() == 0.0)
                .collect(),
            enabled,
        }
    }

    /// The run of a configuration's module sequence, as a position range.
    fn run(&self, modules: &[usize]) -> Option<std::ops::Range<usize>> {
        if !self.enabled {
            return None;
        }
        let first = modules.iter().position(|&m| self.prismatic[m])?;
        let last = modules.iter().rposition(|&m| self.prismatic[m])?;
        let run = first..last + 1;
        let eligible = run.len() >= 2
            && modules[run.clone()].iter().all(|&m| self.translational[m])
            && run
                .clone()
                .skip(1)
                .all(|position| self.slot_translational[position]);
        // Modules before the run are not prismatic: any of them rotates.
        let after_revolute = first > 0;
        let massless = modules[run.clone()].iter().all(|&m| self.massless[m]);
        (eligible && (!after_revolute || massless)).then_some(run)
    }

    /// Whether `configuration` is its class's representative: the member
    /// whose run is in ascending module order, which is also the member that
    /// comes first in the enumeration.
    pub(crate) fn is_representative(&self, configuration: &Configuration) -> bool {
        let modules = configuration.indices();
        self.run(modules).is_none_or(|run| modules[run].is_sorted())
    }

    /// Every member of the class of `representative`, itself first, as
    /// module index sequences: every ordering of its run, in lexicographic
    /// order (so in enumeration order), made one at a time.
    pub(crate) fn members(&self, representative: &Configuration) -> Members {
        let modules = representative.indices().to_vec();
        let run = self.run(&modules).unwrap_or(0..0);
        Members {
            modules,
            run,
            started: false,
        }
    }

    /// The number of members of the class of `representative`: the
    /// orderings of its run, `r!` for a run of `r` modules (`None` beyond
    /// `u64`).
    pub(crate) fn class_size(&self, representative: &Configuration) -> Option<u64> {
        let run = self.run(representative.indices()).unwrap_or(0..0);
        (1..=run.len() as u64).try_fold(1u64, u64::checked_mul)
    }
}

/// The members of one class ([`Classifier::members`]).
#[derive(Debug, Clone)]
pub(crate) struct Members {
    /// The current member; the representative's run is sorted ascending.
    modules: Vec<usize>,
    run: std::ops::Range<usize>,
    started: bool,
}

impl Iterator for Members {
    type Item = Vec<usize>;

    fn next(&mut self) -> Option<Vec<usize>> {
        if self.started && !next_permutation(&mut self.modules[self.run.clone()]) {
            return None;
        }
        self.started = true;
        Some(self.modules.clone())
    }
}

fn is_signed_basis(axis: &Vector3<f64>) -> bool {
    let nonzero = axis.iter().filter(|&&c| c != 0.0).count();
    nonzero == 1 && axis.iter().all(|&c| c == 0.0 || c.abs() == 1.0)
}

/// Rearranges `values` into the next lexicographic permutation; false (and
/// unchanged) if it is the last.
fn next_permutation(values: &mut [usize]) -> bool {
    let Some(pivot) = values.windows(2).rposition(|w| w[0] < w[1]) else {
        return false;
    };
    let Some(successor) = values.iter().rposition(|&v| v > values[pivot]) else {
        return false;
    };
    values.swap(pivot, successor);
    values[pivot + 1..].reverse();
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn next_permutation_visits_every_ordering_once() {
        let mut values = [0, 1, 2, 3];
        let mut count = 1;
        while next_permutation(&mut values) {
            count += 1;
        }
        assert_eq!(count, 24);
        assert_eq!(values, [3, 2, 1, 0]);
    }

    #[test]
    fn simple_robot_classes_cover_every_configuration_once() {
        let catalog = Catalog::simple_robot();
        let classifier = Classifier::new(&catalog, true);
        let mut covered: Vec<Vec<usize>> = catalog
            .configurations()
            .filter(|c| classifier.is_representative(c))
            .flat_map(|c| classifier.members(&c))
            .collect();
        let representatives = catalog
            .configurations()
            .filter(|c| classifier.is_representative(c))
            .count();
        covered.sort();
        let mut all: Vec<Vec<usize>> = catalog
            .configurations()
            .map(|c| c.indices().to_vec())
            .collect();
        all.sort();
        assert_eq!(covered, all);
        // Without 4: one class per subset of {1, 2, 3}, 7. With 4 and the
        // prismatic modules on one side of it: (4) and one class per side
        // and subset, 1 + 2·7 = 15. With prismatic modules on both sides of
        // 4: each configuration alone.
        let split = catalog
            .configurations()
            .filter(|c| {
                let m = c.indices();
                m.iter()
                    .position(|&i| i == 3)
                    .is_some_and(|p| p > 0 && p + 1 < m.len())
            })
            .count();
        assert_eq!(representatives, 7 + 15 + split);
    }

    #[test]
    fn a_massive_run_after_a_revolute_module_is_not_permuted() {
        let catalog = Catalog::three_stage_robot();
        let classifier = Classifier::new(&catalog, true);
        let c312 = Configuration::new(&catalog, vec![2, 0, 1]).expect("valid");
        let c321 = Configuration::new(&catalog, vec![2, 1, 0]).expect("valid");
        assert!(classifier.is_representative(&c312));
        assert!(classifier.is_representative(&c321));
        assert_eq!(classifier.members(&c312).count(), 1);
    }
}
