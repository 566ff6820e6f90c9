//! Exhaustive enumeration of the families small enough to enumerate, in
//! chunks screened independently (in parallel) and merged in a fixed order.
//!
//! A chunk is a range of a family's assignment indices: indices into the
//! family's valid zone patterns, or raw base-k indices under the free rule
//! (members not using the set exactly are skipped, they belong to another
//! family). Each chunk returns its best candidates and its violation counts;
//! the driver merges them with [`crate::search::rank::merge_pool`].

use super::constraints::{self, StaticMeasures, Violation};
use super::evaluate::Origin;
use super::objectives::static_score_of;
use super::rank::{PoolEntry, TopCollector};
use super::screen::ContextTables;
use super::space::{free_pattern, local_index, required_mask, used_mask, Candidate, Family, PatternBank};
use super::spec::{AssignmentRule, ConstraintSpec, ObjectiveWeights};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Assignments per chunk.
pub const CHUNK_SIZE: u64 = 4096;

/// A range of one family's assignment indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Chunk {
    /// Index of the family.
    pub family: u32,
    /// First index.
    pub start: u64,
    /// One past the last index.
    pub end: u64,
}

/// What one chunk found.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ChunkResult {
    /// Best feasible candidates (screen fidelity).
    pub best: Vec<PoolEntry>,
    /// Designs screened.
    pub evaluations: u64,
    /// Designs violating at least one constraint.
    pub infeasible: u64,
    /// Violations by reason.
    pub violations: BTreeMap<String, u64>,
}

/// Size of a family's index space (raw `k^n` under the free rule).
pub fn index_space(f: &Family, n: usize, bank: &PatternBank) -> u64 {
    match f.rule {
        AssignmentRule::Zones => {
            let ll = f.context.lower.and_then(|(m, _)| local_index(&f.set, m));
            bank.valid[f.set.len()][ll.map_or(0, |j| j + 1)].len() as u64
        }
        AssignmentRule::Free => (f.set.len() as u64).pow(n as u32),
    }
}

/// The chunks of the families `enumerated` (indices into `families`).
pub fn chunks(families: &[Family], enumerated: &[u32], n: usize, bank: &PatternBank) -> Vec<Chunk> {
    let mut out = Vec::new();
    for &fi in enumerated {
        let size = index_space(&families[fi as usize], n, bank);
        let mut s = 0;
        while s < size {
            let e = (s + CHUNK_SIZE).min(size);
            out.push(Chunk { family: fi, start: s, end: e });
            s = e;
        }
    }
    out
}

/// Screens every member of `chunk`. Only candidates with a score ≤ `threshold`
/// (the pool's admission score) are kept, at most `capacity` of them.
#[allow(clippy::too_many_arguments)]
pub fn screen_chunk(
    chunk: &Chunk,
    family: &Family,
    tables: &ContextTables,
    bank: &PatternBank,
    n: usize,
    weights: &ObjectiveWeights,
    cons: &ConstraintSpec,
    capacity: usize,
    threshold: f64,
) -> ChunkResult {
    let k = family.set.len();
    let ll = family.context.lower.and_then(|(m, _)| local_index(&family.set, m));
    let req = required_mask(k, ll);
    let mut res = ChunkResult::default();
    let mut top = TopCollector::new(capacity, threshold);
    let mut pat = vec![0u8; n];
    let mut upper = vec![0u16; n];
    let mut forces = vec![0.0; n];
    let mut viol: Vec<Violation> = Vec::new();
    let mut counts = [0u64; 5];
    let origin = match family.rule {
        AssignmentRule::Zones => Origin::Zones,
        AssignmentRule::Free => Origin::Free,
    };
    for idx in chunk.start..chunk.end {
        match family.rule {
            AssignmentRule::Zones => {
                let j = bank.valid[k][ll.map_or(0, |j| j + 1)][idx as usize] as usize;
                pat.copy_from_slice(&bank.by_k[k][j * n..(j + 1) * n]);
            }
            AssignmentRule::Free => {
                free_pattern(idx, n, k, &mut pat);
                let m = used_mask(&pat);
                if m & req != req || (ll.is_none() && m != req) {
                    continue;
                }
            }
        }
        for i in 0..n {
            upper[i] = family.set[pat[i] as usize];
        }
        res.evaluations += 1;
        let Some(p) = tables.screen(&upper, &mut forces) else {
            res.infeasible += 1;
            counts[4] += 1;
            continue;
        };
        let m = StaticMeasures {
            max_foam_strain: p.max_strain_upper.max(p.max_strain_lower),
            max_tissue_ratio: p.max_tissue_ratio,
            sink_mm: p.sink_m * 1e3,
            max_height_mm: tables.max_height_mm,
        };
        if constraints::check(cons, &m, &mut viol) {
            res.infeasible += 1;
            for v in &viol {
                counts[*v as usize] += 1;
            }
            continue;
        }
        let score = static_score_of(&forces, p.sink_m * 1e3, weights);
        if top.admits(score) {
            top.push(PoolEntry { score, candidate: Candidate::new(&family.context, &upper), origin });
        }
    }
    for (i, v) in [Violation::FoamStrain, Violation::TissueBottoming, Violation::Sink, Violation::TotalHeight, Violation::NoEquilibrium]
        .iter()
        .enumerate()
    {
        if counts[i] > 0 {
            res.violations.insert(v.as_str().to_string(), counts[i]);
        }
    }
    res.best = top.finish();
    res
}
