//! Simulated annealing over free per-column assignments of the upper layer,
//! on the screen fidelity.
//!
//! A chain of family `F` (set `S`) holds an assignment `a ∈ S^n`. A move sets
//! one column (uniform) to another material of `S` (uniform); it is accepted
//! with probability `min(1, exp(−ΔS/T))`, `T` falling geometrically from
//! `T₀` to `T₁` over the chain. Infeasible assignments score `S + 10`, so
//! chains may cross them but never report them.
//!
//! Determinism: chain `j` draws from its own ChaCha8 stream
//! (`seed_from_u64(seed)`, stream `j + 1`), and chains are merged in job
//! order, so the result is the same whatever the thread count.

use super::constraints::{self, StaticMeasures, Violation};
use super::evaluate::Origin;
use super::objectives::static_score_of;
use super::rank::{merge_pool, PoolEntry};
use super::screen::ContextTables;
use super::space::{Candidate, Family};
use super::spec::{ConstraintSpec, ObjectiveWeights, StochasticSpec};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Penalty added to the score of an infeasible assignment.
pub const INFEASIBLE_PENALTY: f64 = 10.0;

/// Distinct best designs a chain reports.
pub const CHAIN_KEEP: usize = 8;

/// One annealing chain to run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChainJob {
    /// Index of the family.
    pub family: u32,
    /// Chain number within the family.
    pub chain: u32,
    /// Start assignment (library indices); None: random from the chain's stream.
    pub start: Option<Vec<u16>>,
}

/// What a chain found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChainResult {
    /// Best distinct feasible designs (screen fidelity).
    pub best: Vec<PoolEntry>,
    /// Screened evaluations.
    pub evaluations: u64,
}

/// Screen score of `upper`, with the infeasibility penalty; also whether feasible.
fn score_of(
    tables: &ContextTables,
    upper: &[u16],
    forces: &mut [f64],
    w: &ObjectiveWeights,
    cons: &ConstraintSpec,
    viol: &mut Vec<Violation>,
) -> (f64, bool) {
    match tables.screen(upper, forces) {
        None => (2.0 * INFEASIBLE_PENALTY, false),
        Some(p) => {
            let s = static_score_of(forces, p.sink_m * 1e3, w);
            let m = StaticMeasures {
                max_foam_strain: p.max_strain_upper.max(p.max_strain_lower),
                max_tissue_ratio: p.max_tissue_ratio,
                sink_mm: p.sink_m * 1e3,
                max_height_mm: tables.max_height_mm,
            };
            if constraints::check(cons, &m, viol) {
                (s.min(INFEASIBLE_PENALTY) + INFEASIBLE_PENALTY, false)
            } else {
                (s, true)
            }
        }
    }
}

/// Runs chain `job_index` (its stream) of `job`.
#[allow(clippy::too_many_arguments)]
pub fn run_chain(
    job: &ChainJob,
    job_index: u64,
    family: &Family,
    tables: &ContextTables,
    n: usize,
    w: &ObjectiveWeights,
    cons: &ConstraintSpec,
    spec: &StochasticSpec,
    seed: u64,
) -> ChainResult {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(job_index + 1);
    let set = &family.set;
    let k = set.len();
    let mut x: Vec<u16> = match &job.start {
        Some(s) => s.clone(),
        None => (0..n).map(|_| set[rng.random_range(0..k)]).collect(),
    };
    let mut forces = vec![0.0; n];
    let mut viol = Vec::new();
    let (mut fx, feas) = score_of(tables, &x, &mut forces, w, cons, &mut viol);
    let mut evaluations = 1u64;
    let mut best: Vec<PoolEntry> = Vec::new();
    let push = |best: &mut Vec<PoolEntry>, s: f64, x: &[u16]| {
        let worst = if best.len() >= CHAIN_KEEP { best.last().unwrap().score } else { f64::INFINITY };
        if s <= worst {
            merge_pool(best, vec![PoolEntry { score: s, candidate: Candidate::new(&family.context, x), origin: Origin::Anneal }], CHAIN_KEEP);
        }
    };
    if feas {
        push(&mut best, fx, &x);
    }
    if k < 2 {
        return ChainResult { best, evaluations };
    }
    let steps = spec.steps.max(1);
    let ratio = spec.final_temperature / spec.initial_temperature;
    for step in 0..steps {
        let t = spec.initial_temperature * ratio.powf(step as f64 / (steps.max(2) - 1) as f64);
        let col = rng.random_range(0..n);
        let old = x[col];
        let mut pick = rng.random_range(0..k - 1);
        if set[pick] == old {
            pick = k - 1;
        }
        x[col] = set[pick];
        let (fy, feas) = score_of(tables, &x, &mut forces, w, cons, &mut viol);
        evaluations += 1;
        let u: f64 = rng.random();
        if fy <= fx || u < (-(fy - fx) / t).exp() {
            fx = fy;
            if feas {
                push(&mut best, fy, &x);
            }
        } else {
            x[col] = old;
        }
    }
    ChainResult { best, evaluations }
}
