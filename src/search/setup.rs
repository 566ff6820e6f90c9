//! What a search is run with: the space's families and contexts, the
//! chains, the evaluator, the reference designs and the fingerprints, all
//! derived from a validated spec, a library and an occupant
//! ([`SearchSetup`]; rebuilt on resume and merge).

use super::bottleneck::{ContextChains, StaticLimits};
use super::evaluate::{Evaluator, ResonanceMeasure};
use super::space::{allowed_materials, contexts, subsets, Candidate, Context, Family, RuleMachine};
use super::spec::{SearchSpec, ValidSpec};
use super::state::{Fingerprint, SearchError, SearchState, Shard, Stage, STATE_VERSION};
use crate::cushion::Design;
use crate::materials::MaterialLibrary;
use crate::occupant::Occupant;
use crate::smooth::Stencil;
use std::time::Duration;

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
    /// The fingerprints of spec, library and occupant, which a checkpoint must match to resume.
    pub fingerprint: Fingerprint,
    /// Checkpoint interval.
    pub checkpoint_interval: Duration,
    /// Stop once the nonlinear targets are fixed, leaving the sweeps to
    /// sweep shards (the first merge of a two-phase sharded search).
    pub screen_only: bool,
    /// Which columns neighbour which in the QP stage (the strip's chain
    /// unless [`Self::set_stencil`] gives a surface's).
    pub stencil: Stencil,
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
            super::evaluate::measure_of_space(&spec.space),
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
        let limits = StaticLimits::of(c);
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
                                set: super::space::MaterialSet::new(set),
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
            stencil: Stencil::strip(n),
        };
        Ok(setup)
    }

    /// Takes `stencil` as the QP stage's neighbours (a surface's grid),
    /// refusing one that names a column the occupant does not have.
    pub fn set_stencil(&mut self, stencil: Stencil) -> Result<(), SearchError> {
        let n = self.n();
        let out = stencil.pairs.iter().any(|&(a, b)| a >= n || b >= n)
            || stencil.rows.iter().flatten().any(|&(k, _)| k >= n);
        if out {
            return Err(SearchError::Stencil(format!(
                "it names a column beyond the occupant's {n}"
            )));
        }
        self.stencil = stencil;
        Ok(())
    }

    /// Takes `mirror` (a surface grid's mirror factor: 2 on a half seat)
    /// for the seat resonance's peak force. The stiff seat's reference peak
    /// `mirror · |Σ_k F̂_k|` [N per m/s²] is rescaled from the old factor's
    /// (its frequency does not depend on it), so the stiff seat is not
    /// solved again. Only a surface search's evaluator
    /// ([`ResonanceMeasure::TotalForce`]) has one; a strip's is left as it is.
    pub fn set_seat_mirror(&mut self, mirror: f64) -> Result<(), SearchError> {
        if let ResonanceMeasure::TotalForce { mirror: old } = self.evaluator.resonance {
            let e = &mut self.evaluator;
            e.stiff.peak_force_n_per_ms2 = e.stiff.peak_force_n_per_ms2 / old * mirror;
            e.resonance = ResonanceMeasure::TotalForce { mirror };
        }
        Ok(())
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

    /// Checks that `state` belongs to this setup, saying what differs, and
    /// then its contents ([`Self::validate_state`]).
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
            return self.validate_state(state);
        };
        Err(SearchError::Fingerprint { what: what.into() })
    }

    /// Checks every array length and value of `state` against this setup:
    /// per-column arrays have one entry per column of the occupant,
    /// material indices name materials of the library, thicknesses are
    /// positive, numbers finite, the sweeps one per target and the stiff
    /// seat, the shard a shard. A state read from a file passes this before
    /// anything indexes into it; the error names the field path.
    /// Family records are checked when the state holds one per family (a
    /// state with another count is refused by [`Self::check_state`]).
    pub fn validate_state(&self, state: &SearchState) -> Result<(), SearchError> {
        let n = self.n();
        let n_mats = self.evaluator.library.len();
        let bad = |field: String, reason: String| SearchError::InvalidState { field, reason };
        let columns = |field: String, len: usize| -> Result<(), SearchError> {
            if len == n {
                Ok(())
            } else {
                Err(bad(
                    field,
                    format!("{len} entries; the occupant has {n} columns"),
                ))
            }
        };
        let materials = |field: String, m: &[u16]| -> Result<(), SearchError> {
            columns(field.clone(), m.len())?;
            match m.iter().position(|&i| i as usize >= n_mats) {
                Some(i) => Err(bad(
                    format!("{field}[{i}]"),
                    format!(
                        "material index {}; the library has {n_mats} materials",
                        m[i]
                    ),
                )),
                None => Ok(()),
            }
        };
        let thickness = |field: String, t: u32| -> Result<(), SearchError> {
            if t == 0 {
                Err(bad(
                    field,
                    "0 µm; a layer's thickness must be positive".into(),
                ))
            } else {
                Ok(())
            }
        };
        let finite = |field: String, v: &[f64]| -> Result<(), SearchError> {
            match v.iter().position(|x| !x.is_finite()) {
                Some(i) => Err(bad(
                    format!("{field}[{i}]"),
                    format!("{} is not finite", v[i]),
                )),
                None => Ok(()),
            }
        };
        let candidate = |path: String, c: &Candidate| -> Result<(), SearchError> {
            materials(format!("{path}.upper_materials"), &c.upper_materials)?;
            columns(
                format!("{path}.upper_thickness_um"),
                c.upper_thickness_um.len(),
            )?;
            for (i, &t) in c.upper_thickness_um.iter().enumerate() {
                thickness(format!("{path}.upper_thickness_um[{i}]"), t)?;
            }
            if let Some(l) = &c.lower {
                materials(format!("{path}.lower.materials"), &l.materials)?;
                thickness(format!("{path}.lower.thickness_um"), l.thickness_um)?;
            }
            Ok(())
        };
        let evaluation =
            |path: String, e: &super::evaluate::Evaluation| -> Result<(), SearchError> {
                candidate(format!("{path}.candidate"), &e.candidate)?;
                columns(format!("{path}.column_forces_n"), e.column_forces_n.len())?;
                finite(format!("{path}.column_forces_n"), &e.column_forces_n)?;
                if let Some(a) = &e.dynamic_amplitudes_n_per_ms2 {
                    columns(format!("{path}.dynamic_amplitudes_n_per_ms2"), a.len())?;
                    finite(format!("{path}.dynamic_amplitudes_n_per_ms2"), a)?;
                }
                finite(format!("{path}.score"), &[e.score])
            };
        let evaluations = |field: &str, v: &[super::evaluate::Evaluation]| {
            v.iter()
                .enumerate()
                .try_for_each(|(i, e)| evaluation(format!("{field}[{i}]"), e))
        };
        let candidates = |field: &str, v: &Option<Vec<Candidate>>| {
            v.iter()
                .flatten()
                .enumerate()
                .try_for_each(|(i, c)| candidate(format!("{field}[{i}]"), c))
        };
        if let Some(sh) = state.shard {
            if sh.count == 0 || sh.index >= sh.count {
                return Err(bad(
                    "shard".into(),
                    format!("{}/{}: not a shard (0 ≤ index < count)", sh.index, sh.count),
                ));
            }
        }
        if state.families.len() == self.families.len() {
            for (f, rec) in state.families.iter().enumerate() {
                let Some(rec) = rec else { continue };
                if let Some(lb) = rec.lower_bound_pmr {
                    finite(format!("families[{f}].lower_bound_pmr"), &[lb])?;
                }
                for (j, (pmr, c)) in rec.designs.iter().enumerate() {
                    finite(format!("families[{f}].designs[{j}][0]"), &[*pmr])?;
                    candidate(format!("families[{f}].designs[{j}][1]"), c)?;
                }
            }
        }
        candidates("candidates", &state.candidates)?;
        evaluations("statics", &state.statics)?;
        evaluations("linear", &state.linear)?;
        for (i, r) in state.smooth.iter().enumerate() {
            candidate(format!("smooth[{i}].source"), &r.source)?;
            if let Some(c) = &r.result {
                candidate(format!("smooth[{i}].result"), c)?;
            }
        }
        candidates("smooth_targets", &state.smooth_targets)?;
        candidates("nonlinear_targets", &state.nonlinear_targets)?;
        if let Some(t) = &state.nonlinear_targets {
            if state.sweeps.len() != t.len() + 1 {
                return Err(bad(
                    "sweeps".into(),
                    format!(
                        "{} entries; the {} nonlinear targets and the stiff seat make {}",
                        state.sweeps.len(),
                        t.len(),
                        t.len() + 1
                    ),
                ));
            }
        } else if !state.sweeps.is_empty() {
            return Err(bad(
                "sweeps".into(),
                format!("{} entries without nonlinear targets", state.sweeps.len()),
            ));
        }
        evaluations("nonlinear", &state.nonlinear)?;
        Ok(())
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
