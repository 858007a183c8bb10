//! Configurations that are provably identical in everything the search
//! reports, so that one evaluation serves them all.

use modik_modular::{Catalog, Configuration, Configurations, ModuleKind};
use nalgebra::Vector3;

/// Decides which configurations are the same robot: those that differ by
/// *identical modules* or by the order of a *run*.
///
/// Two modules of a catalog are identical when everything but their label
/// is equal, bit for bit (kind, axes, ranges, mass, inertia, centre of mass,
/// end effector). Putting one in place of the other (at the same position,
/// with the same slot) builds the same chain with the same masses: every
/// number the search reports is computed by the same operations on the same
/// values, so it is equal bit for bit. A configuration may use a module or
/// any unused module identical to it.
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
    /// Per catalog module: its identity, the smallest index of the modules
    /// identical to it (itself when there is none).
    identity: Vec<usize>,
    /// Per identity (indexed by it): the identical modules, ascending.
    identical: Vec<Vec<usize>>,
    enabled: bool,
}

/// Per module of `catalog`, its identity: the smallest index of the modules
/// identical to it (everything but the label equal, with every number's
/// bits: `Debug` prints the shortest string that reads back to the same
/// double, and −0 apart from 0).
pub(crate) fn module_identities(catalog: &Catalog) -> Vec<usize> {
    let modules = catalog.modules();
    let key = |i: usize| {
        let mut description = modules[i].description();
        description.label.clear();
        format!("{description:?}")
    };
    let keys: Vec<String> = (0..modules.len()).map(key).collect();
    (0..modules.len())
        .map(|i| (0..=i).find(|&j| keys[j] == keys[i]).unwrap_or(i))
        .collect()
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
        let identity: Vec<usize> = if enabled {
            module_identities(catalog)
        } else {
            (0..modules.len()).collect()
        };
        let mut identical = vec![Vec::new(); modules.len()];
        for (module, &id) in identity.iter().enumerate() {
            identical[id].push(module);
        }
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
            identity,
            identical,
            enabled,
        }
    }

    /// The run of a configuration's module sequence, as a position range.
    /// Identical modules have the same run, so the run of every member of a
    /// class is at the same positions.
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

    /// Whether `configuration` is its class's representative: its first
    /// member in the enumeration (the lexicographically smallest, all
    /// members having one length). That member gives each identity's
    /// appearances that identity's smallest modules in order, and has its
    /// run sorted (sorting pointwise smallest values gives the smallest
    /// arrangement); so a configuration is the representative exactly when
    /// its run is sorted and the k-th appearance of every identity is that
    /// identity's k-th smallest module. Checked without allocating: this
    /// runs for every configuration of the enumeration.
    pub(crate) fn is_representative(&self, configuration: &Configuration) -> bool {
        let modules = configuration.indices();
        let smallest_in_order = modules.iter().enumerate().all(|(position, &m)| {
            let id = self.identity[m];
            let earlier = modules[..position]
                .iter()
                .filter(|&&other| self.identity[other] == id)
                .count();
            self.identical[id][earlier] == m
        });
        smallest_in_order && self.run(modules).is_none_or(|run| modules[run].is_sorted())
    }

    /// The representative of the class of the configuration `modules` (a
    /// member of any class): each identity's appearances given that
    /// identity's smallest modules in order, then its run sorted (which
    /// keeps the order of each identity's modules, so the result passes
    /// [`Classifier::is_representative`]).
    pub(crate) fn representative(&self, modules: &[usize]) -> Vec<usize> {
        let mut appearances = vec![0; self.identity.len()];
        let mut representative: Vec<usize> = modules
            .iter()
            .map(|&m| {
                let id = self.identity[m];
                let k = appearances[id];
                appearances[id] += 1;
                self.identical[id][k]
            })
            .collect();
        if let Some(run) = self.run(&representative) {
            representative[run].sort_unstable();
        }
        representative
    }

    /// Every member of the class of `representative`, as module index
    /// sequences, made one at a time: every arrangement of the identities of
    /// its run, and for each, every choice of the identical modules for the
    /// positions of each identity.
    pub(crate) fn members(&self, representative: &Configuration) -> Members<'_> {
        let modules = representative.indices();
        let run = self.run(modules).unwrap_or(0..0);
        let pattern: Vec<usize> = modules.iter().map(|&m| self.identity[m]).collect();
        let mut arrangement = pattern[run.clone()].to_vec();
        arrangement.sort_unstable();
        let mut ids: Vec<usize> = pattern.clone();
        ids.sort_unstable();
        ids.dedup();
        // Per identity, the index of its choice (only those present are read).
        let mut choice_of = vec![0; self.identity.len()];
        let choices = ids
            .into_iter()
            .enumerate()
            .map(|(c, id)| {
                choice_of[id] = c;
                let appearances = pattern.iter().filter(|&&p| p == id).count();
                Choice::new(self.identical[id].len(), appearances)
            })
            .collect();
        Members {
            classifier: self,
            pattern,
            run,
            arrangement,
            choice_of,
            choices,
            started: false,
        }
    }

    /// The number of members of the class of `representative` (`None`
    /// beyond `u64`): the distinct arrangements of its run's identities
    /// `r! / Π_C r_C!` times, per identity `C` appearing `j_C` times among
    /// `s_C` identical modules, the ordered choices `s_C! / (s_C − j_C)!`.
    pub(crate) fn class_size(&self, representative: &Configuration) -> Option<u64> {
        let modules = representative.indices();
        let run = self.run(modules).unwrap_or(0..0);
        let factorial = |n: usize| (1..=n as u64).try_fold(1u64, u64::checked_mul);
        let falling =
            |s: usize, j: usize| ((s - j + 1) as u64..=s as u64).try_fold(1u64, u64::checked_mul);
        let mut size = factorial(run.len())?;
        let mut ids: Vec<usize> = modules.iter().map(|&m| self.identity[m]).collect();
        ids.sort_unstable();
        for group in ids.chunk_by(|a, b| a == b) {
            let id = group[0];
            let in_run = modules[run.clone()]
                .iter()
                .filter(|&&m| self.identity[m] == id)
                .count();
            size /= factorial(in_run)?;
            size = size.checked_mul(falling(self.identical[id].len(), group.len())?)?;
        }
        Some(size)
    }
}

/// The ordered choices of `appearances` modules among the `count` identical
/// modules of one identity, as indices into their list, in lexicographic
/// order: the configurations of that size in [`Configurations`]'s
/// enumeration of `count` modules.
#[derive(Debug, Clone)]
struct Choice {
    count: usize,
    appearances: usize,
    current: Configurations,
    chosen: Vec<usize>,
}

impl Choice {
    fn new(count: usize, appearances: usize) -> Self {
        let mut choice = Self {
            count,
            appearances,
            current: Configurations::new(0),
            chosen: Vec::new(),
        };
        choice.reset();
        choice
    }

    /// Back to the first choice.
    fn reset(&mut self) {
        // The configurations of `count` modules shorter than `appearances`
        // come first: Σ_{j < appearances} count!/(count − j)!.
        let shorter: u64 = (1..self.appearances)
            .map(|j| ((self.count - j + 1) as u64..=self.count as u64).product::<u64>())
            .sum();
        self.current = Configurations::starting_at(self.count, shorter);
        self.advance();
    }

    /// The next choice; false after the last (of this size).
    fn advance(&mut self) -> bool {
        match self.current.next() {
            Some(next) if next.len() == self.appearances => {
                self.chosen = next.indices().to_vec();
                true
            }
            _ => false,
        }
    }
}

/// The members of one class ([`Classifier::members`]).
#[derive(Debug, Clone)]
pub(crate) struct Members<'a> {
    classifier: &'a Classifier,
    /// Per position, the identity there (outside the run; inside it, the
    /// current arrangement decides).
    pattern: Vec<usize>,
    run: std::ops::Range<usize>,
    /// The current arrangement of identities in the run.
    arrangement: Vec<usize>,
    /// Per identity present, the index of its choice in `choices`.
    choice_of: Vec<usize>,
    /// Per identity present, the current choice of its modules.
    choices: Vec<Choice>,
    started: bool,
}

impl Members<'_> {
    /// Advances the odometer of choices, then the arrangement; false after
    /// the last member.
    fn advance(&mut self) -> bool {
        for choice in self.choices.iter_mut().rev() {
            if choice.advance() {
                return true;
            }
            choice.reset();
        }
        next_permutation(&mut self.arrangement)
    }
}

impl Iterator for Members<'_> {
    type Item = Vec<usize>;

    fn next(&mut self) -> Option<Vec<usize>> {
        if self.started && !self.advance() {
            return None;
        }
        self.started = true;
        let mut taken = vec![0usize; self.choices.len()];
        let member = (0..self.pattern.len())
            .map(|position| {
                let id = if self.run.contains(&position) {
                    self.arrangement[position - self.run.start]
                } else {
                    self.pattern[position]
                };
                let c = self.choice_of[id];
                taken[c] += 1;
                self.classifier.identical[id][self.choices[c].chosen[taken[c] - 1]]
            })
            .collect();
        Some(member)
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

    /// Every configuration is in exactly one class, each class's size is
    /// the count of its members, and its representative is its first
    /// member in the enumeration, the one
    /// [`Classifier::representative`] gives for each member.
    fn assert_classes_partition(catalog: &Catalog) -> usize {
        let classifier = Classifier::new(catalog, true);
        let n = catalog.len();
        let mut covered = Vec::new();
        let mut representatives = 0;
        for representative in catalog.configurations() {
            if !classifier.is_representative(&representative) {
                continue;
            }
            representatives += 1;
            let members: Vec<Vec<usize>> = classifier.members(&representative).collect();
            assert_eq!(
                classifier.class_size(&representative),
                Some(members.len() as u64),
                "{representative:?}"
            );
            let first = members
                .iter()
                .map(|m| modik_modular::enumeration_index(n, m))
                .min();
            assert_eq!(
                first,
                Some(modik_modular::enumeration_index(
                    n,
                    representative.indices()
                )),
                "{representative:?}: {members:?}"
            );
            for member in &members {
                assert_eq!(
                    classifier.representative(member),
                    representative.indices(),
                    "{member:?}"
                );
            }
            covered.extend(members);
        }
        covered.sort();
        let mut all: Vec<Vec<usize>> = catalog
            .configurations()
            .map(|c| c.indices().to_vec())
            .collect();
        all.sort();
        assert_eq!(covered, all);
        representatives
    }

    #[test]
    fn identical_modules_and_runs_partition_the_configurations() {
        let slide = |label: &str, axis: [f64; 3], mass_kg: f64| modik_modular::ModuleDescription {
            label: label.to_owned(),
            kind: "prismatic".to_owned(),
            axes: Some(vec![axis]),
            ranges: None,
            mass_kg,
            inertia_kg_m2: [[0.0; 3]; 3],
            centre_of_mass_m: [0.0; 3],
            end_effector_m: [0.0; 3],
        };
        let revolute = modik_modular::ModuleDescription {
            kind: "revolute".to_owned(),
            axes: Some(vec![[0.0, 0.0, 1.0]]),
            end_effector_m: [0.1, 0.0, 0.0],
            ..slide("r", [0.0, 0.0, 1.0], 2.0)
        };
        let description = modik_modular::CatalogDescription {
            name: "pairs".to_owned(),
            slots: Vec::new(),
            modules: vec![
                slide("x", [1.0, 0.0, 0.0], 0.0),
                slide("y", [0.0, 1.0, 0.0], 0.0),
                modik_modular::ModuleDescription {
                    label: "r".to_owned(),
                    ..revolute.clone()
                },
                slide("X", [1.0, 0.0, 0.0], 0.0),
                modik_modular::ModuleDescription {
                    label: "R".to_owned(),
                    ..revolute
                },
            ],
        };
        let pairs = Catalog::from_description(description.clone()).expect("valid");
        // x ≡ X and r ≡ R; the slides commute (massless).
        let with_pairs = assert_classes_partition(&pairs);
        // The same with X along −x and R a little heavier: no identical
        // modules, so more classes.
        let mut distinct = description;
        distinct.modules[3].axes = Some(vec![[-1.0, 0.0, 0.0]]);
        distinct.modules[4].mass_kg = 2.5;
        let distinct = Catalog::from_description(distinct).expect("valid");
        let without_pairs = assert_classes_partition(&distinct);
        assert!(
            with_pairs < without_pairs,
            "{with_pairs} vs {without_pairs}"
        );
        assert_classes_partition(&Catalog::simple_robot());
        assert_classes_partition(&Catalog::three_stage_robot());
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
