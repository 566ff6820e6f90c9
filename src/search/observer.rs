//! How a running search talks to its caller: progress after every batch,
//! a request to stop, the state to checkpoint and notes
//! ([`SearchObserver`]), and the stages' side of it ([`Runner`]). Nothing
//! here touches files or the terminal; the caller's observer does.

use super::setup::SearchSetup;
use super::state::{SearchState, Stage};
use std::time::Instant;

/// Progress after a batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Current stage.
    pub stage: Stage,
    /// Work done in the stage (its own units).
    pub done: u64,
    /// Work of the stage.
    pub total: u64,
    /// Evaluations of every fidelity so far.
    pub evaluations: u64,
}

/// What the observer asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Go on.
    Continue,
    /// Stop after checkpointing.
    Stop,
}

/// Progress reporting, interruption and checkpointing, argmin-style.
pub trait SearchObserver {
    /// A stage starts with `total` units of work.
    fn stage_started(&mut self, _stage: Stage, _total: u64) {}
    /// After every batch; return [`Control::Stop`] to interrupt.
    fn progress(&mut self, _p: &Progress) -> Control {
        Control::Continue
    }
    /// Persist the state (called at stage ends, every checkpoint interval and on stop).
    fn checkpoint(&mut self, _state: &SearchState) -> Result<(), String> {
        Ok(())
    }
    /// A one-line note (stage summaries).
    fn note(&mut self, _text: &str) {}
}

/// An observer that does nothing.
#[derive(Debug, Default, Clone, Copy)]
pub struct NoObserver;
impl SearchObserver for NoObserver {}

/// The executor's side of a stage: progress, interruption and checkpoints.
pub struct Runner<'a> {
    pub(crate) setup: &'a SearchSetup,
    pub(crate) obs: &'a mut dyn SearchObserver,
    pub(crate) last_checkpoint: Instant,
}

impl Runner<'_> {
    /// Reports progress after a batch; checkpoints on interval or stop.
    /// Returns true when the observer asked to stop.
    pub fn after_batch(&mut self, state: &SearchState, done: u64, total: u64) -> bool {
        let p = Progress {
            stage: state.stage,
            done,
            total,
            evaluations: state.evaluations(),
        };
        let stop = self.obs.progress(&p) == Control::Stop;
        if stop || self.last_checkpoint.elapsed() >= self.setup.checkpoint_interval {
            self.checkpoint(state);
        }
        stop
    }

    /// Checkpoints now.
    pub fn checkpoint(&mut self, state: &SearchState) {
        if let Err(e) = self.obs.checkpoint(state) {
            self.obs.note(&format!("checkpoint failed: {e}"));
        }
        self.last_checkpoint = Instant::now();
    }
}
