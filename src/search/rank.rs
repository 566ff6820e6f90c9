//! Pools of scored candidates and the ranking order.
//!
//! Every order is total: by score, then by the candidate itself (its
//! derived lexicographic order). A pool keeps the best `capacity` distinct
//! candidates; merging pools is commutative and associative, so the result
//! does not depend on how work was split between threads or on where a run
//! was interrupted and resumed.

use super::evaluate::{Evaluation, Origin};
use super::space::Candidate;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

/// A screened candidate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoolEntry {
    /// Static score at screen fidelity.
    pub score: f64,
    /// The design.
    pub candidate: Candidate,
    /// How it was found.
    pub origin: Origin,
}

/// Total order of pool entries: score, then candidate, then origin.
pub fn entry_order(a: &PoolEntry, b: &PoolEntry) -> Ordering {
    a.score.total_cmp(&b.score).then_with(|| a.candidate.cmp(&b.candidate)).then_with(|| a.origin.cmp(&b.origin))
}

/// Total order of evaluations: score, then candidate.
pub fn evaluation_order(a: &Evaluation, b: &Evaluation) -> Ordering {
    a.score.total_cmp(&b.score).then_with(|| a.candidate.cmp(&b.candidate)).then_with(|| a.origin.cmp(&b.origin))
}

/// Merges `more` into `pool`, keeping the best `capacity` distinct candidates
/// (a candidate found twice keeps its first origin in [`entry_order`]).
pub fn merge_pool(pool: &mut Vec<PoolEntry>, more: Vec<PoolEntry>, capacity: usize) {
    pool.extend(more);
    pool.sort_by(entry_order);
    let mut seen = std::collections::HashSet::with_capacity(pool.len());
    pool.retain(|e| seen.insert(e.candidate.clone()));
    pool.truncate(capacity);
}

/// The score a new entry must not exceed to enter a full pool (∞ when not full).
pub fn admission_threshold(pool: &[PoolEntry], capacity: usize) -> f64 {
    if pool.len() >= capacity {
        pool.last().map_or(f64::INFINITY, |e| e.score)
    } else {
        f64::INFINITY
    }
}

/// A bounded best-`capacity` collector for one work unit.
#[derive(Debug, Clone)]
pub struct TopCollector {
    capacity: usize,
    threshold: f64,
    entries: Vec<PoolEntry>,
}

impl TopCollector {
    /// A collector keeping `capacity` entries with score ≤ `threshold`.
    pub fn new(capacity: usize, threshold: f64) -> Self {
        TopCollector { capacity, threshold, entries: Vec::new() }
    }
    /// Whether a score could enter.
    #[inline]
    pub fn admits(&self, score: f64) -> bool {
        score <= self.threshold
    }
    /// Adds an entry (call only when [`Self::admits`]).
    pub fn push(&mut self, e: PoolEntry) {
        self.entries.push(e);
        if self.entries.len() >= 2 * self.capacity.max(16) {
            self.compact();
        }
    }
    fn compact(&mut self) {
        self.entries.sort_by(entry_order);
        self.entries.truncate(self.capacity);
        if self.entries.len() >= self.capacity {
            self.threshold = self.threshold.min(self.entries.last().unwrap().score);
        }
    }
    /// The best entries, sorted.
    pub fn finish(mut self) -> Vec<PoolEntry> {
        self.compact();
        self.entries
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::space::Context;

    fn e(score: f64, m: u16) -> PoolEntry {
        let ctx = Context { shaped: true, upper_thickness_um: 40_000, lower: None };
        PoolEntry { score, candidate: Candidate::new(&ctx, &[m; 3]), origin: Origin::Zones }
    }

    #[test]
    fn merging_is_order_independent() {
        let a = vec![e(0.3, 1), e(0.1, 2), e(0.2, 3)];
        let b = vec![e(0.2, 4), e(0.1, 2), e(0.05, 5)];
        let mut p1 = Vec::new();
        merge_pool(&mut p1, a.clone(), 3);
        merge_pool(&mut p1, b.clone(), 3);
        let mut p2 = Vec::new();
        merge_pool(&mut p2, b, 3);
        merge_pool(&mut p2, a, 3);
        assert_eq!(p1, p2);
        assert_eq!(p1.iter().map(|x| x.candidate.upper_materials[0]).collect::<Vec<_>>(), vec![5, 2, 3]);
        let mut c = TopCollector::new(2, f64::INFINITY);
        for x in [e(0.5, 1), e(0.4, 2), e(0.3, 3), e(0.6, 4)] {
            if c.admits(x.score) {
                c.push(x);
            }
        }
        assert_eq!(c.finish().iter().map(|x| x.score).collect::<Vec<_>>(), vec![0.3, 0.4]);
    }
}
