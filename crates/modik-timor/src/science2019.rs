//! The search space of Timor's `Science2019` assembly iterator
//! (`timor.configuration_search.LiuIterator`), counted by dynamic
//! programming and enumerated lazily by index, in Timor's order.

use std::collections::HashMap;

use crate::assembly::Assembly;
use crate::database::{Database, Gender, Module};
use crate::error::{Error, Result};

/// The search-space rules of Timor's `Science2019` iterator, with its
/// defaults.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Science2019Options {
    /// Least number of joints (default 0). Timor counts a joint module's
    /// joints, fixed ones included.
    pub min_dof: usize,
    /// Most joints (default 6).
    pub max_dof: usize,
    /// Least number of link modules between two joint modules (default 0:
    /// joint modules may be adjacent).
    pub min_links_between_joints: usize,
    /// Most link modules between two joint modules (default 3).
    pub max_links_between_joints: usize,
    /// Most link modules between the base and the first joint module
    /// (default 0).
    pub max_links_before_first_joint: usize,
    /// Most link modules between the last joint module and the end
    /// effector (default 0).
    pub max_links_after_last_joint: usize,
}

impl Default for Science2019Options {
    fn default() -> Self {
        Self {
            min_dof: 0,
            max_dof: 6,
            min_links_between_joints: 0,
            max_links_between_joints: 3,
            max_links_before_first_joint: 0,
            max_links_after_last_joint: 0,
        }
    }
}

impl Science2019Options {
    /// The defaults with exactly `dof` joints.
    pub fn exactly(dof: usize) -> Self {
        Self {
            min_dof: dof,
            max_dof: dof,
            ..Self::default()
        }
    }
}

/// What a module is to the search (Timor's
/// `module_classification.get_module_type`, strict).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ModuleRole {
    /// A module with a connector of type `base`.
    Base,
    /// A module without joints or special connectors.
    Link,
    /// A module with joints.
    Joint,
    /// A module with a connector of type `eef`.
    EndEffector,
}

/// The role of `module`.
///
/// # Errors
/// [`Error::NotSerial`] when Timor's strict classification refuses it: a
/// base or end effector that is not one body with two connectors and no
/// joint (a base with only `base` connectors), a joint module whose bodies
/// and joints do not form a chain with a connector at each end, a link of
/// more than one body, a module without bodies.
pub fn role(module: &Module) -> Result<ModuleRole> {
    let refuse = |reason: &str| Error::NotSerial {
        module: module.id().to_owned(),
        reason: reason.to_owned(),
    };
    let connectors: Vec<_> = module.connectors().map(|(_, c)| c).collect();
    let single_rigid =
        module.bodies.len() == 1 && module.joints.is_empty() && connectors.len() == 2;
    if connectors.iter().any(|c| c.kind == "base") {
        if single_rigid && !connectors.iter().all(|c| c.kind == "base") {
            Ok(ModuleRole::Base)
        } else {
            Err(refuse(
                "a base must be one body without joints, with a base and one other connector",
            ))
        }
    } else if connectors.iter().any(|c| c.kind == "eef") {
        if single_rigid {
            Ok(ModuleRole::EndEffector)
        } else {
            Err(refuse(
                "an end effector must be one body without joints, with two connectors",
            ))
        }
    } else if !module.joints.is_empty() {
        // A chain: every body and joint has exactly two neighbours.
        let chain = module.bodies.len() == module.joints.len() + 1
            && (0..module.bodies.len()).all(|b| {
                module
                    .joints
                    .iter()
                    .filter(|j| j.parent == b || j.child == b)
                    .count()
                    + module.bodies[b].connectors.len()
                    == 2
            });
        if chain {
            Ok(ModuleRole::Joint)
        } else {
            Err(refuse(
                "a joint module's bodies and joints must form a chain with one connector at each end",
            ))
        }
    } else if module.bodies.len() == 1 {
        Ok(ModuleRole::Link)
    } else if module.bodies.is_empty() {
        Err(refuse("the module has no body"))
    } else {
        Err(refuse("a link must be one body"))
    }
}

/// The assemblies of a database that Timor's `Science2019` iterator yields.
///
/// An assembly is a base, then joint modules with link modules between
/// them, then an end effector; an augmented base (a base and up to
/// `max_links_before_first_joint` links) and an augmented end effector
/// (up to `max_links_after_last_joint` links and an end effector) stand
/// for the base and the end effector. Module B may follow module A when a
/// male connector of A connects a female connector of B. The rules:
///
/// - the number of joints lies in `[min_dof, max_dof]`;
/// - between two joint modules lie `min_links_between_joints` to
///   `max_links_between_joints` links, each following the one before;
/// - the first joint module can connect (any connector pair) some base of
///   the database and follows the augmented base; the last can connect
///   some end effector, and the augmented end effector follows it;
/// - without joints (`min_dof = 0`), the augmented end effector follows
///   the augmented base directly.
///
/// Order (Timor's): augmented bases slowest, then augmented end effectors,
/// then joint combinations (by number of joint modules, then
/// lexicographically by module ID; the one without joints last), then the
/// links between joints with the last gap fastest, each gap's link
/// sequences by length, then lexicographically. Modules are sorted by ID
/// within each role.
///
/// [`Science2019::count`] is a sum of products computed by dynamic
/// programming, without listing the assemblies; [`Science2019::get`]
/// builds the assembly at an index by the same tables.
#[derive(Debug, Clone)]
pub struct Science2019<'a> {
    db: &'a Database,
    options: Science2019Options,
    links: Vec<usize>,
    joints: Vec<usize>,
    /// `follows[a][b]`: module b may follow module a.
    follows: Vec<Vec<bool>>,
    /// Joint counts of the joint modules (Timor's `num_joints`).
    joint_dof: Vec<usize>,
    /// Joint modules that can connect some base / some end effector.
    first_ok: Vec<bool>,
    last_ok: Vec<bool>,
    /// `tails[t][r][l]`: link sequences of `r` more links after link `l`,
    /// each following the one before, that module `targets[t]` follows.
    tails: HashMap<usize, Vec<Vec<u128>>>,
    /// `between[p][c]`: link sequences between joint modules p and c.
    between: Vec<Vec<u128>>,
    augmented_bases: Vec<Vec<usize>>,
    augmented_end_effectors: Vec<Vec<usize>>,
    /// Per (last module of an augmented base, first of an augmented end
    /// effector): the joint tables.
    pairs: HashMap<(usize, usize), PairTable>,
    /// Assemblies per augmented base.
    per_base: Vec<u128>,
    count: u128,
}

/// The joint combinations between one augmented base and one augmented end
/// effector.
#[derive(Debug, Clone)]
struct PairTable {
    /// `completions[r][d][j]`: assemblies (links included) completing a
    /// combination that ends in joint module j with d joints by r more
    /// joint modules.
    completions: Vec<Vec<Vec<u128>>>,
    /// Assemblies by number of joint modules (index 0 unused).
    by_length: Vec<u128>,
    total: u128,
}

fn add(a: u128, b: u128) -> Result<u128> {
    a.checked_add(b).ok_or(Error::CountOverflow)
}

fn mul(a: u128, b: u128) -> Result<u128> {
    a.checked_mul(b).ok_or(Error::CountOverflow)
}

impl<'a> Science2019<'a> {
    /// The search space of `db` under `options`.
    ///
    /// # Errors
    /// [`Error::Options`] if `min_dof > max_dof` or
    /// `min_links_between_joints > max_links_between_joints`;
    /// [`Error::NotSerial`] for a module [`role`] refuses, or a link or
    /// joint module without exactly one male and one female connector;
    /// [`Error::MissingKind`]; [`Error::Disconnected`] if the modules that
    /// connect to anything do not form one connected group (Timor's
    /// check, which leaves out modules that connect to nothing);
    /// [`Error::Hermaphroditic`]; [`Error::CountOverflow`].
    pub fn new(db: &'a Database, options: Science2019Options) -> Result<Self> {
        if options.min_dof > options.max_dof {
            return Err(Error::Options(format!(
                "min_dof {} exceeds max_dof {}",
                options.min_dof, options.max_dof
            )));
        }
        if options.min_links_between_joints > options.max_links_between_joints {
            return Err(Error::Options(format!(
                "min_links_between_joints {} exceeds max_links_between_joints {}",
                options.min_links_between_joints, options.max_links_between_joints
            )));
        }
        let all = db.modules();
        let mut sorted: Vec<usize> = (0..all.len()).collect();
        sorted.sort_by(|&a, &b| all[a].id().cmp(all[b].id()));
        let mut by_role: HashMap<ModuleRole, Vec<usize>> = HashMap::new();
        for &m in &sorted {
            by_role.entry(role(&all[m])?).or_default().push(m);
        }
        let mut take = |r: ModuleRole, kind: &'static str| {
            by_role
                .remove(&r)
                .filter(|v| !v.is_empty())
                .ok_or(Error::MissingKind { kind })
        };
        let bases = take(ModuleRole::Base, "base")?;
        let links = take(ModuleRole::Link, "link")?;
        let joints = take(ModuleRole::Joint, "joint")?;
        let end_effectors = take(ModuleRole::EndEffector, "end-effector")?;
        check_connected(all)?;
        for &m in links.iter().chain(&joints) {
            let genders: Vec<Gender> = all[m].connectors().map(|(_, c)| c.gender).collect();
            if genders.len() != 2
                || !genders.contains(&Gender::Male)
                || !genders.contains(&Gender::Female)
            {
                return Err(Error::NotSerial {
                    module: all[m].id().to_owned(),
                    reason:
                        "a link or joint module needs exactly one male and one female connector"
                            .to_owned(),
                });
            }
        }
        let follows: Vec<Vec<bool>> = all
            .iter()
            .map(|a| all.iter().map(|b| a.precedes(b)).collect())
            .collect();
        let joint_dof: Vec<usize> = joints.iter().map(|&j| all[j].joints.len()).collect();
        let first_ok = joints
            .iter()
            .map(|&j| bases.iter().any(|&b| all[j].can_connect(&all[b])))
            .collect();
        let last_ok = joints
            .iter()
            .map(|&j| end_effectors.iter().any(|&e| all[j].can_connect(&all[e])))
            .collect();
        let mut space = Self {
            db,
            options,
            links,
            joints,
            follows,
            joint_dof,
            first_ok,
            last_ok,
            tails: HashMap::new(),
            between: Vec::new(),
            augmented_bases: Vec::new(),
            augmented_end_effectors: Vec::new(),
            pairs: HashMap::new(),
            per_base: Vec::new(),
            count: 0,
        };
        for j in space.joints.clone() {
            space.add_tails(j)?;
        }
        space.between = space
            .joints
            .iter()
            .map(|&p| {
                space
                    .joints
                    .iter()
                    .map(|&c| space.link_sequences(p, c))
                    .collect::<Result<Vec<_>>>()
            })
            .collect::<Result<_>>()?;
        space.augment(&bases, &end_effectors);
        for b in 0..space.augmented_bases.len() {
            let mut row = 0u128;
            for e in 0..space.augmented_end_effectors.len() {
                let key = space.pair_key(b, e);
                if !space.pairs.contains_key(&key) {
                    let table = space.pair_table(key.0, key.1)?;
                    space.pairs.insert(key, table);
                }
                row = add(row, space.pairs[&key].total)?;
            }
            space.per_base.push(row);
            space.count = add(space.count, row)?;
        }
        Ok(space)
    }

    /// The options.
    pub fn options(&self) -> &Science2019Options {
        &self.options
    }

    /// The number of assemblies (Timor's `len(Science2019(...))`).
    pub fn count(&self) -> u128 {
        self.count
    }

    /// The augmented bases: a base and the links after it, in order.
    pub fn augmented_bases(&self) -> &[Vec<usize>] {
        &self.augmented_bases
    }

    /// The augmented end effectors: links and an end effector, in order.
    pub fn augmented_end_effectors(&self) -> &[Vec<usize>] {
        &self.augmented_end_effectors
    }

    /// The modules (indices into the database) of the assembly at `index`.
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for `index ≥ count()`.
    pub fn modules_at(&self, index: u128) -> Result<Vec<usize>> {
        if index >= self.count {
            return Err(Error::IndexOutOfRange {
                index,
                count: self.count,
            });
        }
        let mut k = index;
        let mut b = 0;
        while k >= self.per_base[b] {
            k -= self.per_base[b];
            b += 1;
        }
        let mut e = 0;
        loop {
            let total = self.pairs[&self.pair_key(b, e)].total;
            if k < total {
                break;
            }
            k -= total;
            e += 1;
        }
        let (base_last, _) = self.pair_key(b, e);
        let table = &self.pairs[&self.pair_key(b, e)];
        let mut modules = self.augmented_bases[b].clone();
        // The combination's length.
        let mut length = 0;
        for (n, &c) in table.by_length.iter().enumerate().skip(1) {
            if k < c {
                length = n;
                break;
            }
            k -= c;
        }
        if length > 0 {
            // The joint modules, lexicographically, weighted by their
            // assemblies.
            let mut combination: Vec<usize> = Vec::with_capacity(length);
            let mut dof = 0;
            // The link sequences of the gaps chosen so far multiply every
            // block below the prefix.
            let mut prefix = 1u128;
            for t in 0..length {
                let remaining = length - 1 - t;
                let mut chosen = None;
                for (j, &jm) in self.joints.iter().enumerate() {
                    let d = dof + self.joint_dof[j];
                    if d > self.options.max_dof {
                        continue;
                    }
                    let weight = match combination.last() {
                        None if self.first_ok[j] && self.follows[base_last][jm] => {
                            table.completions[remaining][d][j]
                        }
                        None => 0,
                        Some(&p) => {
                            prefix * self.between[p][j] * table.completions[remaining][d][j]
                        }
                    };
                    if k < weight {
                        chosen = Some((j, d));
                        break;
                    }
                    k -= weight;
                }
                let Some((j, d)) = chosen else {
                    unreachable!("the tables count every assembly");
                };
                if let Some(&p) = combination.last() {
                    prefix *= self.between[p][j];
                }
                combination.push(j);
                dof = d;
            }
            // The links in each gap, the last gap fastest.
            let mut gaps = vec![0u128; length.saturating_sub(1)];
            for g in (0..gaps.len()).rev() {
                let n = self.between[combination[g]][combination[g + 1]];
                gaps[g] = k % n;
                k /= n;
            }
            for (g, &j) in combination.iter().enumerate() {
                modules.push(self.joints[j]);
                if let Some(&next) = combination.get(g + 1) {
                    modules.extend(self.link_sequence_at(
                        self.joints[j],
                        self.joints[next],
                        gaps[g],
                    ));
                }
            }
        }
        modules.extend_from_slice(&self.augmented_end_effectors[e]);
        Ok(modules)
    }

    /// The assembly at `index`, built.
    ///
    /// # Errors
    /// Those of [`Science2019::modules_at`] and [`Assembly::new`] (a pair
    /// of modules that follow each other by the search's rule but join in
    /// more than one way).
    pub fn get(&self, index: u128) -> Result<Assembly> {
        Assembly::new(self.db, self.modules_at(index)?)
    }

    /// The label of the assembly at `index`.
    ///
    /// # Errors
    /// Those of [`Science2019::modules_at`].
    pub fn label(&self, index: u128) -> Result<String> {
        Ok(crate::assembly::label(self.db, &self.modules_at(index)?))
    }

    /// The assemblies' module lists in order, lazily.
    pub fn iter(&self) -> impl Iterator<Item = Vec<usize>> + '_ {
        (0..self.count).filter_map(|i| self.modules_at(i).ok())
    }

    fn pair_key(&self, b: usize, e: usize) -> (usize, usize) {
        let base = &self.augmented_bases[b];
        let eef = &self.augmented_end_effectors[e];
        (base[base.len() - 1], eef[0])
    }

    /// The link tables for sequences that module `target` follows.
    fn add_tails(&mut self, target: usize) -> Result<()> {
        if self.tails.contains_key(&target) {
            return Ok(());
        }
        let longest = self
            .options
            .max_links_between_joints
            .max(self.options.max_links_before_first_joint)
            .max(self.options.max_links_after_last_joint);
        let mut table = vec![
            self.links
                .iter()
                .map(|&l| u128::from(self.follows[l][target]))
                .collect::<Vec<_>>(),
        ];
        for r in 1..longest {
            let row = self
                .links
                .iter()
                .map(|&l| {
                    self.links
                        .iter()
                        .enumerate()
                        .filter(|&(_, &next)| self.follows[l][next])
                        .try_fold(0u128, |acc, (i, _)| add(acc, table[r - 1][i]))
                })
                .collect::<Result<Vec<_>>>()?;
            table.push(row);
        }
        self.tails.insert(target, table);
        Ok(())
    }

    /// Link sequences of length `n ≥ 1` after module `parent` that module
    /// `child` follows.
    fn sequences_of_length(&self, parent: usize, child: usize, n: usize) -> Result<u128> {
        let tails = &self.tails[&child];
        self.links
            .iter()
            .enumerate()
            .filter(|&(_, &l)| self.follows[parent][l])
            .try_fold(0u128, |acc, (i, _)| add(acc, tails[n - 1][i]))
    }

    /// Link sequences between joint modules `parent` and `child` (Timor's
    /// `links_between_joints`).
    fn link_sequences(&self, parent: usize, child: usize) -> Result<u128> {
        let o = &self.options;
        let mut total = u128::from(o.min_links_between_joints == 0 && self.follows[parent][child]);
        for n in o.min_links_between_joints.max(1)..=o.max_links_between_joints {
            total = add(total, self.sequences_of_length(parent, child, n)?)?;
        }
        Ok(total)
    }

    /// The `k`-th link sequence between joint modules `parent` and `child`.
    fn link_sequence_at(&self, parent: usize, child: usize, mut k: u128) -> Vec<usize> {
        let o = &self.options;
        if o.min_links_between_joints == 0 && self.follows[parent][child] {
            if k == 0 {
                return Vec::new();
            }
            k -= 1;
        }
        let tails = &self.tails[&child];
        for n in o.min_links_between_joints.max(1)..=o.max_links_between_joints {
            let of_length = self.sequences_of_length(parent, child, n).unwrap_or(0);
            if k >= of_length {
                k -= of_length;
                continue;
            }
            let mut sequence = Vec::with_capacity(n);
            let mut previous = parent;
            for t in 0..n {
                for (i, &l) in self.links.iter().enumerate() {
                    if !self.follows[previous][l] {
                        continue;
                    }
                    let weight = tails[n - 1 - t][i];
                    if k < weight {
                        sequence.push(l);
                        previous = l;
                        break;
                    }
                    k -= weight;
                }
            }
            return sequence;
        }
        unreachable!("the tables count every link sequence")
    }

    /// Every link sequence of length 1 to `longest` (within Timor's
    /// `link_combinations` lengths) whose consecutive links follow one
    /// another, in order (by length, then lexicographically).
    fn all_link_sequences(&self, longest: usize) -> Vec<Vec<usize>> {
        let o = &self.options;
        let mut out = Vec::new();
        let shortest = o.min_links_between_joints.max(1);
        let longest = longest.min(o.max_links_between_joints);
        for n in shortest..=longest {
            let mut current: Vec<Vec<usize>> = self.links.iter().map(|&l| vec![l]).collect();
            for _ in 1..n {
                current = current
                    .into_iter()
                    .flat_map(|s| {
                        let last = s[s.len() - 1];
                        self.links
                            .iter()
                            .filter(move |&&l| self.follows[last][l])
                            .map(move |&l| {
                                let mut t = s.clone();
                                t.push(l);
                                t
                            })
                    })
                    .collect();
            }
            out.extend(current);
        }
        out
    }

    /// Timor's `_identify_augmented_base_eef`.
    fn augment(&mut self, bases: &[usize], end_effectors: &[usize]) {
        let before = self.all_link_sequences(self.options.max_links_before_first_joint);
        let after = self.all_link_sequences(self.options.max_links_after_last_joint);
        for &b in bases {
            self.augmented_bases.push(vec![b]);
            for s in &before {
                if self.follows[b][s[0]] {
                    let mut v = vec![b];
                    v.extend(s);
                    self.augmented_bases.push(v);
                }
            }
        }
        for &e in end_effectors {
            self.augmented_end_effectors.push(vec![e]);
            for s in &after {
                if self.follows[s[s.len() - 1]][e] {
                    let mut v = s.clone();
                    v.push(e);
                    self.augmented_end_effectors.push(v);
                }
            }
        }
    }

    /// The joint tables between an augmented base ending in `base_last`
    /// and an augmented end effector starting with `eef_first`.
    fn pair_table(&self, base_last: usize, eef_first: usize) -> Result<PairTable> {
        let o = &self.options;
        let nj = self.joints.len();
        let dofs = o.max_dof + 1;
        // completions[0][d][j]: the combination ends here.
        let mut completions = vec![
            (0..dofs)
                .map(|d| {
                    (0..nj)
                        .map(|j| {
                            u128::from(
                                d >= o.min_dof
                                    && self.last_ok[j]
                                    && self.follows[self.joints[j]][eef_first],
                            )
                        })
                        .collect::<Vec<_>>()
                })
                .collect::<Vec<_>>(),
        ];
        for r in 1..o.max_dof {
            let mut level = vec![vec![0u128; nj]; dofs];
            for (d, row) in level.iter_mut().enumerate() {
                for (j, cell) in row.iter_mut().enumerate() {
                    let mut sum = 0u128;
                    for (next, (&gaps, &dof)) in
                        self.between[j].iter().zip(&self.joint_dof).enumerate()
                    {
                        let dn = d + dof;
                        if dn < dofs && gaps > 0 {
                            sum = add(sum, mul(gaps, completions[r - 1][dn][next])?)?;
                        }
                    }
                    *cell = sum;
                }
            }
            completions.push(level);
        }
        let mut by_length = vec![0u128; o.max_dof + 1];
        let mut total = 0u128;
        for (n, slot) in by_length.iter_mut().enumerate().skip(1) {
            let mut sum = 0u128;
            for (j, (&d, &jm)) in self.joint_dof.iter().zip(&self.joints).enumerate() {
                if d < dofs && self.first_ok[j] && self.follows[base_last][jm] {
                    sum = add(sum, completions[n - 1][d][j])?;
                }
            }
            *slot = sum;
            total = add(total, sum)?;
        }
        // The combination without joints, last.
        let empty = o.min_dof == 0 && self.follows[base_last][eef_first];
        total = add(total, u128::from(empty))?;
        Ok(PairTable {
            completions,
            by_length,
            total,
        })
    }
}

/// Timor's check that the connectivity graph is weakly connected: over the
/// modules that connect to some module at all.
fn check_connected(all: &[Module]) -> Result<()> {
    let n = all.len();
    let mut adjacent = vec![Vec::new(); n];
    for a in 0..n {
        for b in a..n {
            let hermaphroditic = all[a].connectors().any(|(_, x)| {
                all[b]
                    .connectors()
                    .any(|(_, y)| x.connects(y) && x.gender == Gender::Hermaphroditic)
            });
            if hermaphroditic {
                return Err(Error::Hermaphroditic {
                    module: all[a].id().to_owned(),
                    other: all[b].id().to_owned(),
                });
            }
            if all[a].can_connect(&all[b]) {
                adjacent[a].push(b);
                adjacent[b].push(a);
            }
        }
    }
    let in_graph: Vec<usize> = (0..n).filter(|&m| !adjacent[m].is_empty()).collect();
    let Some(&start) = in_graph.first() else {
        return Ok(());
    };
    let mut seen = vec![false; n];
    seen[start] = true;
    let mut stack = vec![start];
    while let Some(m) = stack.pop() {
        for &next in &adjacent[m] {
            if !seen[next] {
                seen[next] = true;
                stack.push(next);
            }
        }
    }
    match in_graph.iter().find(|&&m| !seen[m]) {
        Some(&other) => Err(Error::Disconnected {
            module: all[start].id().to_owned(),
            other: all[other].id().to_owned(),
        }),
        None => Ok(()),
    }
}
