//! The ranking order.
//!
//! Every order is total: by score, then by the candidate itself (its
//! derived lexicographic order), then by origin, so the ranking does not
//! depend on how work was split between threads or on where a run was
//! interrupted and resumed.

use super::evaluate::Evaluation;
use std::cmp::Ordering;

/// Total order of evaluations: score, then candidate, then origin.
pub fn evaluation_order(a: &Evaluation, b: &Evaluation) -> Ordering {
    a.score
        .total_cmp(&b.score)
        .then_with(|| a.candidate.cmp(&b.candidate))
        .then_with(|| a.origin.cmp(&b.origin))
}
