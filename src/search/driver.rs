//! The search pipeline: stages run in order by one executor, with
//! observers and checkpoints, argmin-style.
//!
//! Stages ([`crate::search::stages`]), each a unit with the same contract
//! (take the [`SearchState`], do its work in batches, return
//! [`StageStatus::Done`] or [`StageStatus::Interrupted`]):
//! 1. **exact** — the proven minimum of the static PMR per family
//!    ([`crate::search::bottleneck`]), with the certificate; the best family
//!    optima become the candidates;
//! 2. **static** — the candidates re-solved by the full static solver;
//! 3. **linear** — the feasible ones given the linearised response;
//! 4. **smooth** — the QP thickness stage on the best designs by score and on
//!    the best design by static PMR; improved designs join the ranking;
//! 5. **nonlinear** — the nonlinear sweep of the top-K, its resonance refined
//!    below the grid (failures recorded, linear fidelity kept).
//!
//! A surface search (`space.surface`) runs stages 1–4: its QP stage smooths
//! the top layer over the grid's neighbours ([`SearchSetup::stencil`]), and a
//! surface's nonlinear sweep costs tens of seconds per design
//! (docs/search.md, "The surface search").
//!
//! The executor owns the loop: after every batch an [`SearchObserver`] sees
//! progress (and may stop the run) and receives the state to checkpoint.
//! Nothing here touches files or the terminal. Results are independent of
//! the thread count: batches are fixed, and each batch's inputs (such as the
//! exact stage's pruning threshold) come only from finished batches.

use super::observer::{Runner, SearchObserver};
use super::setup::SearchSetup;
use super::stages::{self, StageStatus};
use super::state::{RunOutcome, SearchError, SearchState, Stage};
use std::time::Instant;

/// Runs (or resumes) the search from `state` to the end, or until the
/// observer stops it. The state is checkpointed at once when the search is
/// fresh, at the checkpoint interval (after a batch or a stage), when the
/// observer stops it, when a shard's part or the screening ends, and at the end.
pub fn run_search(
    setup: &SearchSetup,
    state: &mut SearchState,
    obs: &mut dyn SearchObserver,
) -> Result<RunOutcome, SearchError> {
    setup.check_state(state)?;
    let mut r = Runner {
        setup,
        obs,
        last_checkpoint: Instant::now(),
    };
    // A fresh search is checkpointed at once (its folder shows the run has
    // started); a resumed or merged state is already on disk or can be made
    // again from the shards, and a large one costs a noticeable write.
    if state.stage == Stage::Exact && state.families.iter().all(|f| f.is_none()) {
        r.checkpoint(state);
    }
    for stage in [
        Stage::Exact,
        Stage::Static,
        Stage::Linear,
        Stage::Smooth,
        Stage::Nonlinear,
    ] {
        if state.stage != stage {
            continue;
        }
        let status = match stage {
            Stage::Exact => stages::exact(&mut r, state)?,
            Stage::Static => stages::statics(&mut r, state)?,
            Stage::Linear => stages::linear(&mut r, state)?,
            Stage::Smooth => stages::smooth(&mut r, state)?,
            // No design to sweep (by default on a surface, where one
            // time-integrated sweep costs tens of seconds): linear fidelity.
            Stage::Nonlinear if setup.spec.nonlinear_top_k() == 0 => StageStatus::Done,
            Stage::Nonlinear => stages::nonlinear(&mut r, state)?,
            Stage::Done | Stage::Population | Stage::PopulationBound => StageStatus::Done,
        };
        match status {
            StageStatus::Interrupted => return Ok(RunOutcome::Interrupted),
            StageStatus::ShardDone => {
                r.checkpoint(state);
                return Ok(RunOutcome::ShardFinished);
            }
            StageStatus::ScreenDone => {
                r.checkpoint(state);
                return Ok(RunOutcome::Screened);
            }
            StageStatus::Done => {}
        }
        state.stage = match stage {
            Stage::Exact => Stage::Static,
            Stage::Static => Stage::Linear,
            Stage::Linear => Stage::Smooth,
            Stage::Smooth => Stage::Nonlinear,
            _ => Stage::Done,
        };
        // Between stages only at the interval (a resume then redoes at most
        // one short stage); the last stage always.
        if state.stage == Stage::Done || r.last_checkpoint.elapsed() >= setup.checkpoint_interval {
            r.checkpoint(state);
        }
    }
    Ok(RunOutcome::Finished(Box::new(stages::finish(setup, state))))
}
