//! Bounded selection of the best K results.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::sort::{Key, compare_keys};

/// One entry of a [`TopK`]: the ranking key, the enumeration index that
/// breaks ties, and the item.
#[derive(Debug, Clone)]
struct Entry<T> {
    key: Key,
    index: u64,
    item: T,
}

impl<T> Entry<T> {
    /// The strict total order of the ranking: key, then enumeration index.
    fn order(&self, other: &Self) -> Ordering {
        compare_keys(self.key, other.key).then(self.index.cmp(&other.index))
    }
}

impl<T> PartialEq for Entry<T> {
    fn eq(&self, other: &Self) -> bool {
        self.order(other) == Ordering::Equal
    }
}

impl<T> Eq for Entry<T> {}

impl<T> PartialOrd for Entry<T> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl<T> Ord for Entry<T> {
    fn cmp(&self, other: &Self) -> Ordering {
        self.order(other)
    }
}

/// The K items with the smallest keys seen so far, ties broken by the
/// smaller enumeration index, holding at most K items at any time.
///
/// Because `(key, index)` is a strict total order when indices are distinct,
/// the selection does not depend on the order in which items are pushed: the
/// same K come out, in the same order, however the work was split.
#[derive(Debug, Clone)]
pub struct TopK<T> {
    capacity: usize,
    /// A max-heap: its top is the worst of the kept items.
    heap: BinaryHeap<Entry<T>>,
}

impl<T> TopK<T> {
    /// An empty selection that keeps the best `capacity` items
    /// (`usize::MAX` keeps everything).
    pub fn new(capacity: usize) -> Self {
        Self {
            capacity,
            heap: BinaryHeap::with_capacity(capacity.min(1024)),
        }
    }

    /// How many items it keeps at most.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// How many items it holds now (at most [`TopK::capacity`]).
    pub fn len(&self) -> usize {
        self.heap.len()
    }

    /// Whether it holds no item.
    pub fn is_empty(&self) -> bool {
        self.heap.is_empty()
    }

    /// Offers an item with its ranking key and enumeration index; keeps it
    /// if it is among the best `capacity` seen so far.
    pub fn push(&mut self, key: Key, index: u64, item: T) {
        self.push_with(key, index, || item);
    }

    /// The key of the worst kept item once the selection is full (`None`
    /// before): an item with a larger key cannot be kept.
    pub fn worst_key(&self) -> Option<Key> {
        if self.heap.len() < self.capacity {
            return None;
        }
        self.heap.peek().map(|worst| worst.key)
    }

    /// Whether an item with this key and index would be kept now.
    pub fn admits(&self, key: Key, index: u64) -> bool {
        if self.heap.len() < self.capacity {
            return true;
        }
        self.heap.peek().is_some_and(|worst| {
            compare_keys(key, worst.key)
                .then(index.cmp(&worst.index))
                .is_lt()
        })
    }

    /// [`TopK::push`] with the item made only when it is kept.
    pub fn push_with(&mut self, key: Key, index: u64, item: impl FnOnce() -> T) {
        if !self.admits(key, index) {
            return;
        }
        let entry = Entry {
            key,
            index,
            item: item(),
        };
        if self.heap.len() < self.capacity {
            self.heap.push(entry);
        } else if let Some(mut worst) = self.heap.peek_mut() {
            *worst = entry;
        }
    }

    /// The kept items, best first.
    pub fn into_sorted_vec(self) -> Vec<T> {
        self.heap
            .into_sorted_vec()
            .into_iter()
            .map(|entry| entry.item)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_capacity_keeps_nothing() {
        let mut top = TopK::new(0);
        top.push(Key::of(1.0), 0, "a");
        assert!(top.is_empty());
    }

    #[test]
    fn ties_go_to_the_earlier_index() {
        let mut top = TopK::new(2);
        for (index, item) in ["c", "a", "b"].into_iter().enumerate().rev() {
            top.push(Key::of(1.0), index as u64, item);
        }
        assert_eq!(top.into_sorted_vec(), ["c", "a"]);
    }
}
