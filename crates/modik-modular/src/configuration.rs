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
    /// `3-1-2` (parentheses optional). Without dashes every character is one
    /// module label.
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
            finished: n == 0,
        }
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
