//! A bounded map for the process-wide memos (the trim points and
//! linearisations of [`crate::flight::trim_cache`], the sampled-data loop
//! solves of [`crate::lti::SampledLoop`]): results that are deterministic
//! functions of their keys, kept so that the runs of a campaign that share
//! them compute them once.
//!
//! # Why two generations
//! A memo that drops its oldest entry one at a time (a queue beside a hash
//! map) leaves a tombstone in the table at every removal; once they fill
//! it, the table is rebuilt at twice its size (measured: the sampled-data
//! memo's table grew from 2.9 to 5.8 MB at 16,384 entries in a random-delay
//! campaign, after the campaign had filled it). Here new entries go into
//! the current generation; when it holds its limit, it becomes the previous
//! one (the previous one is dropped, table and all) and a fresh one starts.
//! An entry found in the previous generation moves to the current one, so
//! what is still used survives. The memory is bounded by two tables of
//! `generation_entries` each, and a dropped entry costs a recomputation,
//! never a result (the value is the key's function).

use std::collections::HashMap;
use std::hash::Hash;

/// A hash map of at most `2 * generation_entries` entries (module docs).
#[derive(Debug)]
pub struct TwoGenerationMap<K, V> {
    current: HashMap<K, V>,
    previous: HashMap<K, V>,
    generation_entries: usize,
}

impl<K: Hash + Eq, V> TwoGenerationMap<K, V> {
    /// An empty map whose generations hold `generation_entries` each (at
    /// least one).
    pub fn new(generation_entries: usize) -> Self {
        Self {
            current: HashMap::new(),
            previous: HashMap::new(),
            generation_entries: generation_entries.max(1),
        }
    }

    /// The value of `key`, moved into the current generation if it was in
    /// the previous one.
    pub fn get(&mut self, key: &K) -> Option<&V>
    where
        K: Clone,
    {
        if !self.current.contains_key(key) {
            let v = self.previous.remove(key)?;
            self.insert(key.clone(), v);
        }
        self.current.get(key)
    }

    /// Inserts `value` under `key` (replacing an earlier value), starting a
    /// new generation first if the current one is full.
    pub fn insert(&mut self, key: K, value: V) {
        if !self.current.contains_key(&key) && self.current.len() >= self.generation_entries {
            self.previous = std::mem::take(&mut self.current);
        }
        self.previous.remove(&key);
        self.current.insert(key, value);
    }

    /// Entries held (both generations).
    pub fn len(&self) -> usize {
        self.current.len() + self.previous.len()
    }

    /// Whether no entry is held.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The most entries it can hold.
    pub fn max_len(&self) -> usize {
        2 * self.generation_entries
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holds_at_most_two_generations_and_keeps_what_is_used() {
        let mut m = TwoGenerationMap::new(4);
        for k in 0..4 {
            m.insert(k, k * 10);
        }
        assert_eq!(m.get(&0), Some(&0));
        // The fifth insertion makes 0-3 the previous generation.
        for k in 4..8 {
            m.insert(k, k * 10);
        }
        assert_eq!(m.len(), 8);
        // 0 is moved into a new current generation (4-7 become the
        // previous one, 1-3 are dropped)...
        assert_eq!(m.get(&0), Some(&0));
        assert_eq!(m.len(), 5);
        for k in 8..100 {
            m.insert(k, k * 10);
            assert!(m.len() <= m.max_len(), "{} entries after {k}", m.len());
        }
        assert_eq!(m.get(&1), None, "an old entry is dropped");
        assert_eq!(m.get(&99), Some(&990));
        assert_eq!(m.get(&96), Some(&960));
    }

    #[test]
    fn a_key_lives_in_one_generation() {
        let mut m = TwoGenerationMap::new(2);
        m.insert("a", 1);
        m.insert("b", 2);
        m.insert("c", 3); // a, b -> previous
        m.insert("a", 4); // replaces the previous one's a
        assert_eq!(m.len(), 3);
        assert_eq!(m.get(&"a"), Some(&4));
        assert_eq!(m.get(&"b"), Some(&2)); // moved: current was full, a new generation
        assert_eq!(m.len(), 3);
        assert_eq!(m.get(&"c"), Some(&3));
        assert!(!m.is_empty());
    }
}
