//! The last results for a few keys: what the lanes sent, kept for coming back to.

use std::collections::VecDeque;

/// The last results for a few keys, oldest dropped first.
#[derive(Debug, Clone)]
pub struct Cache<K, V> {
    entries: VecDeque<(K, V)>,
    capacity: usize,
}

impl<K: PartialEq, V> Cache<K, V> {
    pub fn new(capacity: usize) -> Self {
        Cache { entries: VecDeque::new(), capacity }
    }
    pub fn get(&self, key: &K) -> Option<&V> {
        self.entries.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }
    pub fn insert(&mut self, key: K, value: V) {
        self.entries.retain(|(k, _)| *k != key);
        if self.entries.len() >= self.capacity {
            self.entries.pop_front();
        }
        self.entries.push_back((key, value));
    }
    /// Takes the value of `key` out.
    pub fn take(&mut self, key: &K) -> Option<V> {
        let at = self.entries.iter().position(|(k, _)| k == key)?;
        self.entries.remove(at).map(|(_, v)| v)
    }
    /// The entries, the newest first.
    pub fn newest_first(&self) -> impl Iterator<Item = &(K, V)> {
        self.entries.iter().rev()
    }
    pub fn iter_mut(&mut self) -> impl Iterator<Item = &mut (K, V)> {
        self.entries.iter_mut()
    }
}
