//! Configurations that are provably identical in everything the search
//! reports, so that one evaluation serves them all.

use modik_modular::{Catalog, Configuration, ModuleKind};
use nalgebra::Vector3;

/// Decides which positions of a configuration may be permuted.
///
/// A *run* is a maximal stretch of at least two consecutive positions whose
/// modules are all *translational* (prismatic, every axis a signed basis
/// vector of the module frame) and whose slots after the first position are
/// pure translations. Permuting the modules of a run leaves unchanged:
///
/// - the forward kinematics as a function of each module's joint values:
///   inside a run no frame rotates, so the run's transform is the sum of its
///   slot translations (tied to positions, so their sum is fixed), joint
///   translations and end-effector offsets, which commute;
/// - the world direction of every prismatic joint (the rotation entering the
///   run is common), so the split of each translation among the joints —
///   which depends only on the set of directions, ranges and current values,
///   not on the order the joints come in — gives each module the same share.
///   Basis axes are exactly parallel or orthogonal after any common
///   rotation, so grouping same-direction joints cannot depend on the order;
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
/// Identical holds in exact arithmetic; in floating point the summation
/// order inside the split differs, so members agree to round-off.
#[derive(Debug, Clone)]
pub(crate) struct Classifier {
    /// Per catalog module: translational (see above).
    translational: Vec<bool>,
    /// Per catalog module: zero mass.
    massless: Vec<bool>,
    /// Per catalog module: has a revolute degree of freedom.
    revolute: Vec<bool>,
    /// Per configuration position: the slot is a pure translation.
    slot_translational: Vec<bool>,
    enabled: bool,
}

impl Classifier {
    /// The classifier of `catalog`; with `enabled` false every configuration
    /// is its own class.
    pub(crate) fn new(catalog: &Catalog, enabled: bool) -> Self {
        let modules = catalog.modules();
        Self {
            translational: modules
                .iter()
                .map(|m| {
                    m.kind() == ModuleKind::Prismatic
                        && m.joints().iter().all(|j| is_signed_basis(&j.axis))
                })
                .collect(),
            massless: modules.iter().map(|m| m.mass_kg() == 0.0).collect(),
            revolute: modules
                .iter()
                .map(|m| m.kind() != ModuleKind::Prismatic)
                .collect(),
            slot_translational: (0..modules.len())
                .map(|position| catalog.slot(position).rotation.angle() == 0.0)
                .collect(),
            enabled,
        }
    }

    /// The runs of `configuration` as position ranges, in order.
    fn runs(&self, modules: &[usize]) -> Vec<std::ops::Range<usize>> {
        let mut runs = Vec::new();
        if !self.enabled {
            return runs;
        }
        let mut start = 0;
        while start < modules.len() {
            if !self.translational[modules[start]] {
                start += 1;
                continue;
            }
            let mut end = start + 1;
            while end < modules.len()
                && self.translational[modules[end]]
                && self.slot_translational[end]
            {
                end += 1;
            }
            let after_revolute = modules[..start].iter().any(|&m| self.revolute[m]);
            let massless = modules[start..end].iter().all(|&m| self.massless[m]);
            if end - start >= 2 && (!after_revolute || massless) {
                runs.push(start..end);
            }
            start = end;
        }
        runs
    }

    /// Whether `configuration` is its class's representative: the member
    /// whose runs are each in ascending module order, which is also the
    /// member that comes first in the enumeration.
    pub(crate) fn is_representative(&self, configuration: &Configuration) -> bool {
        let modules = configuration.indices();
        self.runs(modules)
            .into_iter()
            .all(|run| modules[run].is_sorted())
    }

    /// Every member of the class of `representative`, itself first, as
    /// module index sequences: every ordering of each run.
    pub(crate) fn members(&self, representative: &Configuration) -> Vec<Vec<usize>> {
        let modules = representative.indices();
        let mut members = vec![modules.to_vec()];
        for run in self.runs(modules) {
            let mut expanded = Vec::new();
            for member in &members {
                let mut ordering = member[run.clone()].to_vec();
                ordering.sort_unstable();
                loop {
                    let mut next = member.clone();
                    next[run.clone()].copy_from_slice(&ordering);
                    expanded.push(next);
                    if !next_permutation(&mut ordering) {
                        break;
                    }
                }
            }
            members = expanded;
        }
        members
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

/// The index of the k-permutation `modules` of a pool of `n` modules in the
/// enumeration order of [`modik_modular::Configurations`]: shorter
/// configurations first, each size in lexicographic order.
///
/// Valid while the pool's configuration count fits in `u64` (checked by the
/// caller).
pub(crate) fn enumeration_index(n: usize, modules: &[usize]) -> u64 {
    let k = modules.len();
    // Configurations shorter than k: Σ_{j<k} n!/(n−j)!.
    let mut index = 0u64;
    let mut term = 1u64;
    for j in 0..k.saturating_sub(1) {
        term *= (n - j) as u64;
        index += term;
    }
    // Lexicographic rank among the k-permutations of n.
    let mut used = vec![false; n];
    for (i, &m) in modules.iter().enumerate() {
        let smaller_unused = (0..m).filter(|&v| !used[v]).count() as u64;
        // Number of completions of the remaining k − i − 1 places from the
        // n − i − 1 unused values: (n−i−1)!/(n−k)!.
        let completions: u64 = ((n - k + 1)..n - i).map(|v| v as u64).product();
        index += smaller_unused * completions;
        used[m] = true;
    }
    index
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enumeration_index_is_the_position_in_the_enumeration() {
        for n in 1..=5 {
            for (position, configuration) in modik_modular::Configurations::new(n).enumerate() {
                assert_eq!(
                    enumeration_index(n, configuration.indices()),
                    position as u64,
                    "{configuration:?} of n = {n}"
                );
            }
        }
    }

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
        // Without 4: the 7 subsets of {1, 2, 3}; with 4: each prismatic
        // module before or after it, Σ_s C(3, s) 2^s = 27.
        assert_eq!(representatives, 7 + 27);
    }

    #[test]
    fn a_massive_run_after_a_revolute_module_is_not_permuted() {
        let catalog = Catalog::three_stage_robot();
        let classifier = Classifier::new(&catalog, true);
        let c312 = Configuration::new(&catalog, vec![2, 0, 1]).expect("valid");
        let c321 = Configuration::new(&catalog, vec![2, 1, 0]).expect("valid");
        assert!(classifier.is_representative(&c312));
        assert!(classifier.is_representative(&c321));
        assert_eq!(classifier.members(&c312).len(), 1);
    }
}
