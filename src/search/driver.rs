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
//! The executor owns the loop: after every batch an [`SearchObserver`] sees
//! progress (and may stop the run) and receives the state to checkpoint.
//! Nothing here touches files or the terminal. Results are independent of
//! the thread count: batches are fixed, and each batch's inputs (such as the
//! exact stage's pruning threshold) come only from finished batches.

use super::bottleneck::{ContextChains, StaticLimits};
use super::evaluate::{Evaluation, Evaluator, SweepOutcome};
use super::objectives::StiffReference;
use super::shard::Shard;
use super::space::{allowed_materials, contexts, subsets, Candidate, Context, Family, RuleMachine};
use super::spec::{SearchSpec, ValidSpec};
use super::stages::{self, StageStatus};
use crate::contact::ContactError;
use crate::cushion::Design;
use crate::materials::MaterialLibrary;
use crate::occupant::Occupant;
use crate::smooth::SmoothStop;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::time::{Duration, Instant};

/// Version of the checkpointed state.
pub const STATE_VERSION: u32 = 4;

/// Errors of a search (bad setup; numerical outcomes are data).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SearchError {
    /// The occupant or a material could not be assembled.
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// The state belongs to another spec, library or occupant.
    #[error("the checkpoint was made with another {what}: refusing to resume (start a new search, or resume with the original inputs)")]
    Fingerprint {
        /// What differs: "spec", "material library", "occupant", "shard" or "program version".
        what: String,
    },
    /// An objective cannot be computed.
    #[error("objectives.{field}: {reason}")]
    Objective {
        /// Field under `objectives` in the spec.
        field: String,
        /// Why.
        reason: String,
    },
    /// The space is empty.
    #[error("the design space is empty: {0}")]
    EmptySpace(String),
}

/// A stage of the search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Stage {
    /// The exact static stage: the proven least static PMR per family.
    Exact,
    /// Full static solve of the candidates.
    Static,
    /// Linearised response.
    Linear,
    /// QP thickness stage.
    Smooth,
    /// Nonlinear sweep of the top-K.
    Nonlinear,
    /// Finished.
    Done,
}

impl Stage {
    /// Lower-case name.
    pub fn as_str(&self) -> &'static str {
        match self {
            Stage::Exact => "exact",
            Stage::Static => "static",
            Stage::Linear => "linear",
            Stage::Smooth => "smooth",
            Stage::Nonlinear => "nonlinear",
            Stage::Done => "done",
        }
    }
}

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

/// Record of the QP stage on one design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SmoothRecord {
    /// The design before smoothing.
    pub source: Candidate,
    /// Why the loop stopped (None: an error, see `error`).
    pub stop: Option<SmoothStop>,
    /// Iterations.
    pub iterations: usize,
    /// Accepted steps.
    pub accepted_steps: usize,
    /// PMR before (None: the stage failed; see `error`).
    pub pmr_before: Option<f64>,
    /// PMR after.
    pub pmr_after: Option<f64>,
    /// CV before.
    pub cv_before: Option<f64>,
    /// CV after.
    pub cv_after: Option<f64>,
    /// `‖D₂t‖` before \[mm\].
    pub roughness_before_mm: Option<f64>,
    /// `‖D₂t‖` after \[mm\].
    pub roughness_after_mm: Option<f64>,
    /// The smoothed design (None if no step was accepted).
    pub result: Option<Candidate>,
    /// Error text if the stage failed on this design.
    pub error: Option<String>,
}

/// What the exact stage proved about one family (checkpointed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FamilyRecord {
    /// Proven lower bound of the family's static PMR (None: no feasible design).
    pub lower_bound_pmr: Option<f64>,
    /// The designs found with their static PMR, best (the family's
    /// optimum) first; empty when the family was pruned.
    pub designs: Vec<(f64, Candidate)>,
}

/// The certificate of the exact static stage, as MILP solvers report it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// The objective proven: `static_pmr`.
    pub objective: String,
    /// Best static PMR found (full static solver).
    pub best: f64,
    /// Proven lower bound of the static PMR over the whole space.
    pub lower_bound: f64,
    /// `best − lower_bound`.
    pub gap: f64,
    /// Designs in the space (every family's members).
    pub designs_in_space: f64,
    /// Of those, in contexts taller than the height limit (no solve needed).
    pub designs_pruned_by_height: f64,
    /// Families in the space (height limit passed).
    pub families: usize,
    /// Families with a design within the final candidate threshold (the
    /// best PMR plus the candidate tolerance, or the K-th best family
    /// optimum): each is solved to optimality in every run, sharded or not.
    pub families_solved: usize,
    /// The other families, which hold no candidate: pruned by proof, or
    /// solved before the threshold fell below their optimum.
    pub families_pruned: usize,
}

/// Everything the search has done so far: what a checkpoint holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchState {
    /// [`STATE_VERSION`].
    pub version: u32,
    /// Fingerprints of spec, library and occupant.
    pub fingerprint: Fingerprint,
    /// The search spec, validated.
    pub spec: SearchSpec,
    /// Current stage.
    pub stage: Stage,
    /// The shard this state belongs to (None: the whole search).
    pub shard: Option<Shard>,
    /// Exact stage: one record per family, by canonical family index.
    pub families: Vec<Option<FamilyRecord>>,
    /// Candidates handed to the dynamic stages (fixed when the exact stage ends).
    pub candidates: Option<Vec<Candidate>>,
    /// Full static evaluations of the candidates.
    pub statics: Vec<Evaluation>,
    /// The certificate (after the static stage).
    pub certificate: Option<Certificate>,
    /// Linear-fidelity evaluations.
    pub linear: Vec<Evaluation>,
    /// QP stage records.
    pub smooth: Vec<SmoothRecord>,
    /// The smooth stage's targets (fixed when it starts).
    pub smooth_targets: Option<Vec<Candidate>>,
    /// The stiff seat's nonlinear (resonance Hz, peak N per m/s²) or the
    /// error (set when the nonlinear stage ends, from unit 0 of `sweeps`).
    pub nonlinear_stiff: Option<Result<(f64, f64), String>>,
    /// The top-K at the start of the nonlinear stage.
    pub nonlinear_targets: Option<Vec<Candidate>>,
    /// The nonlinear stage's units, by unit index: 0 is the stiff seat,
    /// `j + 1` the target `j`; None until swept (a sweep shard fills only its own).
    pub sweeps: Vec<Option<SweepOutcome>>,
    /// Nonlinear evaluations of the targets (set when the nonlinear stage ends).
    pub nonlinear: Vec<Evaluation>,
    /// A sweep shard's: fingerprint of the screened state it was made from
    /// (the merge refuses sweep shards of different screened states).
    pub screen: Option<String>,
}

impl SearchState {
    /// Evaluations of every fidelity so far (exact-stage families count one each).
    pub fn evaluations(&self) -> u64 {
        (self.families.iter().flatten().count()
            + self.statics.len()
            + self.linear.len()
            + self.sweeps.iter().flatten().count()) as u64
    }
}

/// Fingerprints of what a search depends on (FNV-1a of their serialised form).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Fingerprint {
    /// Of the spec.
    pub spec: String,
    /// Of the material library.
    pub library: String,
    /// Of the occupant.
    pub occupant: String,
}

/// Counts for the summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchSummary {
    /// Families in the space (after height pruning).
    pub families: usize,
    /// Candidates given the dynamic stages.
    pub candidates: usize,
    /// Full static solves.
    pub static_evaluations: usize,
    /// Of those, infeasible.
    pub static_infeasible: usize,
    /// Violations by reason at full static fidelity.
    pub static_violations: BTreeMap<String, u64>,
    /// Linearised evaluations.
    pub linear_evaluations: usize,
    /// Nonlinear sweeps attempted.
    pub nonlinear_attempted: usize,
    /// Of those, failed (linear fidelity kept).
    pub nonlinear_failed: usize,
    /// The stiff seat's linear reference values (the linear ratios' denominators).
    pub stiff: StiffReference,
    /// The stiff seat's nonlinear resonance \[Hz\] and peak [N per m/s²]
    /// (the nonlinear ratios' denominators), if its sweep ran.
    pub stiff_nonlinear: Option<(f64, f64)>,
    /// Whether any material of the ranking is a representative value rather than measured data.
    pub representative_materials: Vec<String>,
}

/// One ranked design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RankedDesign {
    /// Rank (1 = best).
    pub rank: usize,
    /// Family label.
    pub family: String,
    /// The evaluation (score at `evaluation.fidelity`).
    pub evaluation: Evaluation,
}

/// A point of the Pareto front.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoEntry {
    /// Static PMR.
    pub static_pmr: f64,
    /// Contact resonance \[Hz\] at the entry's fidelity.
    pub resonance_hz: f64,
    /// Peak dynamic column force [N per m/s²] at the entry's fidelity.
    pub peak_force_n_per_ms2: f64,
    /// Fidelity of the dynamic values.
    pub fidelity: super::objectives::Fidelity,
    /// Rank in the ranking, if listed there.
    pub rank: Option<usize>,
    /// Family label.
    pub family: String,
    /// The non-dominated design (context, materials and per-column assignment).
    pub candidate: Candidate,
}

/// The finished search: its ranking, certificate, Pareto front, the reference designs'
/// evaluations, the smoothing records and a summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchResult {
    /// Spec name.
    pub name: String,
    /// Ranked feasible designs.
    pub ranking: Vec<RankedDesign>,
    /// The exact stage's certificate.
    pub certificate: Certificate,
    /// Pareto front over (static PMR, resonance, peak dynamic force).
    pub pareto: Vec<ParetoEntry>,
    /// The paper's reference cushions evaluated the same way (not ranked).
    pub references: Vec<(String, Evaluation)>,
    /// QP stage records.
    pub smooth: Vec<SmoothRecord>,
    /// Counts.
    pub summary: SearchSummary,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum RunOutcome {
    /// Finished.
    Finished(Box<SearchResult>),
    /// Stopped by the observer; the state was checkpointed.
    Interrupted,
    /// A shard finished its part (families, or sweeps); the state
    /// (checkpointed) awaits the merge.
    ShardFinished,
    /// The screening stages are done and the nonlinear targets fixed
    /// ([`SearchSetup::screen_only`]); the state (checkpointed) awaits the
    /// sweeps.
    Screened,
}

/// Everything derived from spec, library and occupant (rebuilt on resume).
#[derive(Debug, Clone)]
pub struct SearchSetup {
    /// The validated search spec.
    pub spec: SearchSpec,
    /// Evaluates candidates for the occupant and library at every fidelity.
    pub evaluator: Evaluator,
    /// Families, in the space's canonical order (their indices name them
    /// in the state and in shards).
    pub families: Vec<Family>,
    /// The families this run solves (all, or the shard's), in canonical
    /// order; the exact stage orders them by a cheap bound.
    pub order: Vec<usize>,
    /// The shard this run is (None: the whole search).
    pub shard: Option<Shard>,
    /// The chains of each context, by context index, built when first
    /// needed ([`SearchSetup::chains_of`]): a merge builds only those of the
    /// families it narrows.
    chains: Vec<std::sync::OnceLock<ContextChains>>,
    /// The contexts, by context index.
    contexts: Vec<Context>,
    /// The materials the chains are built for, and the static limits.
    chain_inputs: (Vec<u16>, StaticLimits),
    /// Context index of each family.
    pub family_context: Vec<usize>,
    /// Designs in the space, and in contexts pruned by height.
    pub designs_in_space: (f64, f64),
    /// The paper's reference cushions, evaluated for comparison.
    pub references: Vec<Design>,
    /// Fingerprints.
    pub fingerprint: Fingerprint,
    /// Checkpoint interval.
    pub checkpoint_interval: Duration,
    /// Stop once the nonlinear targets are fixed, leaving the sweeps to
    /// sweep shards (the first merge of a two-phase sharded search).
    pub screen_only: bool,
}

/// FNV-1a hash of `bytes`, as 16 hex digits (fingerprints, not security).
pub(crate) fn fnv1a(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    format!("{h:016x}")
}

impl SearchSetup {
    /// Builds the space, the chains and the evaluator from a validated spec;
    /// `references` are the designs reported beside the ranking.
    pub fn new(
        spec: ValidSpec,
        library: MaterialLibrary,
        occupant: Occupant,
        references: Vec<Design>,
    ) -> Result<SearchSetup, SearchError> {
        Self::for_shard(spec, library, occupant, references, None)
    }

    /// [`Self::new`] for one shard of the families ([`crate::search::shard`]),
    /// which stops when its families are solved; None is the whole search.
    pub fn for_shard(
        spec: ValidSpec,
        library: MaterialLibrary,
        occupant: Occupant,
        references: Vec<Design>,
        shard: Option<Shard>,
    ) -> Result<SearchSetup, SearchError> {
        let spec = spec.into_inner();
        let n = occupant.n_columns();
        let evaluator = Evaluator::new(
            occupant.clone(),
            library.clone(),
            spec.constraints.clone(),
            spec.objectives.clone(),
            spec.fidelity.clone(),
        )?;
        if spec.objectives.seat > 0.0 {
            let sys = crate::contact::ContactSystem::new(&occupant, &Design::stiff(), &library)?;
            let st = crate::contact::statics::solve_static(&sys)?;
            let lin = crate::contact::LinearModel::new(&sys, &st);
            if let Err(e) =
                crate::comfort::objective::seat_percent_linear(&lin, &spec.objectives.seat_class)
            {
                return Err(SearchError::Objective {
                    field: "seat".into(),
                    reason: e,
                });
            }
        }
        let dmax_mm = occupant
            .columns
            .iter()
            .map(|c| c.clearance_m)
            .fold(0.0, f64::max)
            * 1e3;
        let mats = allowed_materials(&spec.space, &library);
        let c = &spec.constraints;
        let limits = StaticLimits {
            max_foam_strain: c.max_foam_strain,
            no_tissue_bottoming: c.no_tissue_bottoming,
            max_sink_mm: c.max_sink_mm,
        };
        let mut kept: Vec<Context> = Vec::new();
        let mut designs = 0.0;
        let mut pruned = 0.0;
        // The material sets of each size, the same in every context; a large
        // library has ~10⁵ families, so their list is made at its full size.
        let sets: Vec<(usize, Vec<Vec<u16>>)> = spec
            .space
            .set_sizes
            .iter()
            .map(|&k| (k, subsets(&mats, k)))
            .collect();
        let all_contexts = contexts(&spec.space, dmax_mm);
        let too_tall = |height_mm: f64| height_mm > c.max_total_height_mm + 1e-9;
        let n_families = all_contexts.iter().filter(|(_, h)| !too_tall(*h)).count()
            * sets.iter().map(|(_, s)| s.len()).sum::<usize>();
        let mut families = Vec::with_capacity(n_families);
        let mut family_context = Vec::with_capacity(n_families);
        for (ctx, height_mm) in all_contexts {
            let tall = too_tall(height_mm);
            for (k, sets) in &sets {
                let m = RuleMachine::new(
                    spec.space.assignment,
                    spec.space.max_zones,
                    *k,
                    ctx.n_layers(),
                );
                let count = m.count(n);
                if !tall && !sets.is_empty() && !kept.contains(&ctx) {
                    kept.push(ctx);
                }
                let context_index = kept.iter().position(|x| *x == ctx);
                for set in sets {
                    designs += count;
                    match context_index {
                        Some(i) if !tall => {
                            family_context.push(i);
                            families.push(Family {
                                context: ctx,
                                set: set.clone(),
                            });
                        }
                        _ => pruned += count,
                    }
                }
            }
        }
        if families.is_empty() {
            return Err(SearchError::EmptySpace(format!(
                "no family fits: every context exceeds the height limit of {} mm",
                c.max_total_height_mm
            )));
        }
        let chains = kept.iter().map(|_| std::sync::OnceLock::new()).collect();
        let fingerprint = Fingerprint {
            spec: fnv1a(serde_json::to_string(&spec).unwrap_or_default().as_bytes()),
            library: fnv1a(format!("{:?}", library.materials()).as_bytes()),
            occupant: fnv1a(format!("{occupant:?}").as_bytes()),
        };
        let setup = SearchSetup {
            spec,
            evaluator,
            order: (0..families.len())
                .filter(|&f| shard.is_none_or(|s| s.owns(f)))
                .collect(),
            shard,
            families,
            chains,
            contexts: kept,
            chain_inputs: (mats, limits),
            family_context,
            designs_in_space: (designs, pruned),
            references,
            fingerprint,
            checkpoint_interval: Duration::from_secs(2),
            screen_only: false,
        };
        Ok(setup)
    }

    /// A fresh state for this setup.
    pub fn initial_state(&self) -> SearchState {
        SearchState {
            version: STATE_VERSION,
            fingerprint: self.fingerprint.clone(),
            spec: self.spec.clone(),
            stage: Stage::Exact,
            shard: self.shard,
            families: vec![None; self.families.len()],
            candidates: None,
            statics: vec![],
            certificate: None,
            linear: vec![],
            smooth: vec![],
            smooth_targets: None,
            nonlinear_stiff: None,
            nonlinear_targets: None,
            sweeps: vec![],
            nonlinear: vec![],
            screen: None,
        }
    }

    /// Checks that `state` belongs to this setup; says what differs.
    pub fn check_state(&self, state: &SearchState) -> Result<(), SearchError> {
        let what = if state.version != STATE_VERSION {
            "program version"
        } else if state.fingerprint.spec != self.fingerprint.spec {
            "spec"
        } else if state.fingerprint.library != self.fingerprint.library {
            "material library"
        } else if state.fingerprint.occupant != self.fingerprint.occupant
            || state.families.len() != self.families.len()
        {
            "occupant"
        } else if state.shard != self.shard {
            "shard"
        } else {
            return Ok(());
        };
        Err(SearchError::Fingerprint { what: what.into() })
    }

    /// The chains of family `f`'s context, built on first use.
    pub fn chains_of(&self, f: usize) -> Result<&ContextChains, SearchError> {
        let k = self.family_context[f];
        if let Some(c) = self.chains[k].get() {
            return Ok(c);
        }
        let (mats, limits) = &self.chain_inputs;
        let built = ContextChains::build(
            &self.evaluator.occupant,
            &self.evaluator.library,
            &self.contexts[k],
            mats,
            limits,
        )?;
        Ok(self.chains[k].get_or_init(|| built))
    }

    /// Builds, in parallel, the chains of every context of `families`.
    pub fn build_chains(&self, families: &[usize]) -> Result<(), SearchError> {
        use rayon::prelude::*;
        let mut first: Vec<usize> = Vec::new();
        for &f in families {
            if !first
                .iter()
                .any(|&g| self.family_context[g] == self.family_context[f])
            {
                first.push(f);
            }
        }
        first
            .par_iter()
            .try_for_each(|&f| self.chains_of(f).map(|_| ()))
    }

    pub(crate) fn n(&self) -> usize {
        self.evaluator.occupant.n_columns()
    }

    pub(crate) fn family_label(&self, c: &Candidate) -> String {
        c.family_label(&self.evaluator.library)
    }
}

/// The executor's side of a stage: progress, interruption and checkpoints.
pub struct Runner<'a> {
    pub(crate) setup: &'a SearchSetup,
    pub(crate) obs: &'a mut dyn SearchObserver,
    last_checkpoint: Instant,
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
            Stage::Nonlinear => stages::nonlinear(&mut r, state)?,
            Stage::Done => StageStatus::Done,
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
