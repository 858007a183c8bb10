//! Configurations: ordered sequences of distinct modules, their labels and
//! their enumeration.

use serde::{Deserialize, Serialize};

use crate::catalog::Catalog;
use crate::error::{Error, Result};

/// How a configuration's label joins its module labels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum LabelStyle {
    /// `(1234)`, as in Table 4 (the simple robot).
    Compact,
    /// `(3-1-2)`, as in Table 3 (the three-stage robot).
    Dashed,
}

/// An ordered sequence of distinct modules of a catalog, by index: position 0
/// is mounted on the base (slot 0), each later module on the previous one.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Configuration {
    modules: Vec<usize>,
}

impl Configuration {
    /// The configuration of `catalog`'s modules at `indices`, in order.
    ///
    /// # Errors
    /// [`Error::EmptyConfiguration`], [`Error::ModuleIndexOutOfRange`] and
    /// [`Error::RepeatedModule`].
    pub fn new(catalog: &Catalog, indices: Vec<usize>) -> Result<Self> {
        if indices.is_empty() {
            return Err(Error::EmptyConfiguration);
        }
        for (position, &index) in indices.iter().enumerate() {
            if index >= catalog.len() {
                return Err(Error::ModuleIndexOutOfRange {
                    position,
                    index,
                    count: catalog.len(),
                });
            }
            if let Some(first) = indices[..position].iter().position(|&i| i == index) {
                return Err(Error::RepeatedModule {
                    label: catalog.modules()[index].label().to_owned(),
                    first,
                    second: position,
                });
            }
        }
        Ok(Self { modules: indices })
    }

    /// Parses a label as the paper writes it: `(1234)`, `1234`, `(3-1-2)` or
    /// `3-1-2` (parentheses optional). With dashes, the labels between them
    /// in order. Without dashes, the one module of that label when the
    /// catalog has it, else every character one module label: so with
    /// modules `a`, `b` and `ab`, `ab` is module `ab` alone and `a-b` the
    /// two (each text has one reading, and every configuration can be
    /// named).
    ///
    /// # Errors
    /// [`Error::UnknownModule`] for a label the catalog does not have, and
    /// those of [`Configuration::new`].
    pub fn parse(catalog: &Catalog, text: &str) -> Result<Self> {
        let inner = text.trim();
        let inner = inner
            .strip_prefix('(')
            .and_then(|s| s.strip_suffix(')'))
            .unwrap_or(inner);
        let lookup = |label: &str| {
            catalog.index_of(label).ok_or_else(|| Error::UnknownModule {
                text: text.to_owned(),
                label: label.to_owned(),
            })
        };
        let indices = if inner.contains('-') {
            inner
                .split('-')
                .map(|l| lookup(l.trim()))
                .collect::<Result<Vec<_>>>()?
        } else if let Some(index) = catalog.index_of(inner) {
            vec![index]
        } else {
            inner
                .chars()
                .map(|c| lookup(c.encode_utf8(&mut [0; 4])))
                .collect::<Result<Vec<_>>>()?
        };
        Self::new(catalog, indices)
    }

    /// The module indices, from the base.
    pub fn indices(&self) -> &[usize] {
        &self.modules
    }

    /// Number of modules (the paper's "number of links").
    pub fn len(&self) -> usize {
        self.modules.len()
    }

    /// Always false: a configuration has at least one module.
    pub fn is_empty(&self) -> bool {
        self.modules.is_empty()
    }

    /// Whether the configuration contains module `index`.
    pub fn contains(&self, index: usize) -> bool {
        self.modules.contains(&index)
    }

    /// The paper's label, e.g. `(1234)` or `(3-1-2)`.
    ///
    /// # Panics
    /// If the configuration was not built for `catalog` (an index out of
    /// range).
    #[track_caller]
    pub fn label(&self, catalog: &Catalog, style: LabelStyle) -> String {
        join_labels(
            self.modules.iter().map(|&i| catalog.modules()[i].label()),
            style,
        )
    }
}

/// `(1234)` or `(1-2-3)` from module labels in order.
pub(crate) fn join_labels<'a>(labels: impl Iterator<Item = &'a str>, style: LabelStyle) -> String {
    let separator = match style {
        LabelStyle::Compact => "",
        LabelStyle::Dashed => "-",
    };
    format!("({})", labels.collect::<Vec<_>>().join(separator))
}

/// The number of configurations of a pool of `n` modules,
/// `Σ_{k=1}^{n} n!/(n−k)!` (SPEC §3), or `None` if it exceeds `u64`.
///
/// 64 for n = 4, 15 for n = 3, 9 864 100 for n = 10. Paper: Eq. (11).
pub fn configuration_count(n: usize) -> Option<u64> {
    let n = u64::try_from(n).ok()?;
    let mut total: u64 = 0;
    let mut term: u64 = 1;
    for k in 0..n {
        // term = n!/(n−k−1)! = n (n−1) … (n−k)
        term = term.checked_mul(n - k)?;
        total = total.checked_add(term)?;
    }
    Some(total)
}

/// The index of the configuration `modules` of a pool of `n` modules in the
/// enumeration order of [`Configurations`]: shorter configurations first,
/// each size in lexicographic order. [`Configurations::starting_at`] is its
/// inverse.
///
/// Valid while the pool's configuration count fits in `u64`
/// ([`configuration_count`]) and `modules` are distinct indices below `n`.
pub fn enumeration_index(n: usize, modules: &[usize]) -> u64 {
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
        index += smaller_unused * completions(n, k, i);
        used[m] = true;
    }
    index
}

/// Number of ways to fill places `i + 1 .. k` of a k-permutation of `n`
/// once its first `i + 1` places are chosen: `(n−i−1)!/(n−k)!`.
fn completions(n: usize, k: usize, i: usize) -> u64 {
    ((n - k + 1)..n - i).map(|v| v as u64).product()
}

/// Every k-permutation of a pool of `n` modules, for k = 1..n: shorter
/// configurations first, each size in lexicographic order of the indices —
/// `(0) (1) … (0 1) (0 2) … (n−1 … 0)`. Deterministic, lazy (nothing is
/// collected), and exact in [`Iterator::size_hint`] when the count fits in
/// `usize`.
#[derive(Debug, Clone)]
pub struct Configurations {
    n: usize,
    current: Vec<usize>,
    used: Vec<bool>,
    remaining: Option<u64>,
    started: bool,
    /// `current` is the next configuration to yield (not yet yielded).
    pending: bool,
    finished: bool,
}

impl Configurations {
    /// The configurations of a pool of `n` modules (none for n = 0).
    pub fn new(n: usize) -> Self {
        Self {
            n,
            current: Vec::with_capacity(n),
            used: vec![false; n],
            remaining: configuration_count(n),
            started: false,
            pending: false,
            finished: n == 0,
        }
    }

    /// The configurations of a pool of `n` modules from the one at `index`
    /// of the enumeration on ([`enumeration_index`] is the inverse), found
    /// without enumerating those before it: a shard of the index space is
    /// `starting_at(n, start).take(end − start)`. Empty when `index` is past
    /// the last configuration or the count does not fit in `u64`.
    pub fn starting_at(n: usize, index: u64) -> Self {
        let mut configurations = Self::new(n);
        let Some(total) = configurations.remaining else {
            configurations.finished = true;
            return configurations;
        };
        if index >= total {
            configurations.finished = true;
            configurations.remaining = Some(0);
            return configurations;
        }
        // The size k: skip the configurations shorter than it.
        let (mut k, mut rest, mut count_k) = (1, index, n as u64);
        while rest >= count_k {
            rest -= count_k;
            k += 1;
            count_k *= (n - k + 1) as u64;
        }
        // The lexicographic digits of `rest` among the k-permutations.
        for i in 0..k {
            let per_digit = completions(n, k, i);
            let digit = rest / per_digit;
            rest %= per_digit;
            let value = (0..n)
                .filter(|&v| !configurations.used[v])
                .nth(usize::try_from(digit).unwrap_or(usize::MAX))
                .unwrap_or(0);
            configurations.current.push(value);
            configurations.used[value] = true;
        }
        configurations.started = true;
        configurations.pending = true;
        configurations.remaining = Some(total - index);
        configurations
    }

    /// Advances `current` to the next k-permutation of the same size;
    /// false when it was the last one.
    fn advance_same_size(&mut self) -> bool {
        let k = self.current.len();
        for i in (0..k).rev() {
            let old = self.current[i];
            self.used[old] = false;
            if let Some(next) = (old + 1..self.n).find(|&v| !self.used[v]) {
                self.current[i] = next;
                self.used[next] = true;
                let mut fill = 0;
                for slot in i + 1..k {
                    while self.used[fill] {
                        fill += 1;
                    }
                    self.current[slot] = fill;
                    self.used[fill] = true;
                }
                return true;
            }
        }
        false
    }

    fn start_size(&mut self, k: usize) {
        self.used.iter_mut().for_each(|u| *u = false);
        self.current.clear();
        for v in 0..k {
            self.current.push(v);
            self.used[v] = true;
        }
    }
}

impl Iterator for Configurations {
    type Item = Configuration;

    fn next(&mut self) -> Option<Configuration> {
        if self.finished {
            return None;
        }
        if !self.started {
            self.started = true;
            self.start_size(1);
        } else if self.pending {
            self.pending = false;
        } else if !self.advance_same_size() {
            let k = self.current.len() + 1;
            if k > self.n {
                self.finished = true;
                return None;
            }
            self.start_size(k);
        }
        if let Some(r) = self.remaining.as_mut() {
            *r = r.saturating_sub(1);
        }
        Some(Configuration {
            modules: self.current.clone(),
        })
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        match self.remaining.and_then(|r| usize::try_from(r).ok()) {
            Some(r) => (r, Some(r)),
            None => (usize::MAX, None),
        }
    }
}

impl std::iter::FusedIterator for Configurations {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enumeration_index_is_the_position_in_the_enumeration() {
        for n in 1..=5 {
            for (position, configuration) in Configurations::new(n).enumerate() {
                assert_eq!(
                    enumeration_index(n, configuration.indices()),
                    position as u64,
                    "{configuration:?} of n = {n}"
                );
            }
        }
    }

    #[test]
    fn starting_at_an_index_continues_the_enumeration_from_there() {
        for n in 1..=4 {
            let all: Vec<Configuration> = Configurations::new(n).collect();
            for start in 0..=all.len() + 1 {
                let tail = Configurations::starting_at(n, start as u64);
                assert_eq!(
                    tail.size_hint().0,
                    all.len().saturating_sub(start),
                    "n = {n}, start {start}"
                );
                let tail: Vec<Configuration> = tail.collect();
                assert_eq!(tail, all[start.min(all.len())..], "n = {n}, start {start}");
            }
        }
    }

    /// 20 modules: about 6.6e18 configurations, the most that fit in u64.
    const LARGEST_POOL: usize = 20;

    fn largest_total() -> u64 {
        configuration_count(LARGEST_POOL).expect("fits in u64")
    }

    proptest::proptest! {
        #[test]
        fn unranking_inverts_ranking_in_a_pool_of_twenty(index in 0..largest_total()) {
            let n = LARGEST_POOL;
            let mut from = Configurations::starting_at(n, index);
            let configuration = from.next().expect("index below the count");
            proptest::prop_assert_eq!(enumeration_index(n, configuration.indices()), index);
            if index + 1 < largest_total() {
                let next = from.next().expect("a successor");
                proptest::prop_assert_eq!(enumeration_index(n, next.indices()), index + 1);
            }
        }
    }

    #[test]
    fn the_ends_of_a_pool_of_twenty() {
        let n = LARGEST_POOL;
        let total = largest_total();
        let first = Configurations::starting_at(n, 0).next().expect("first");
        assert_eq!(first.indices(), [0]);
        let last = Configurations::starting_at(n, total - 1)
            .next()
            .expect("last");
        assert_eq!(last.indices(), (0..n).rev().collect::<Vec<_>>());
        assert!(Configurations::starting_at(n, total).next().is_none());
    }
}
