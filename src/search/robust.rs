//! The search for a population (docs/search.md, "Searching for a
//! population"): the design whose aggregate static PMR over the occupants
//! (worst, mean or a percentile) is least, with a certified bound.
//!
//! One column choice feeds every occupant's force sum at that occupant's
//! own pelvis position and weight, so the single-occupant bottleneck test
//! does not carry over. What does carry over is its bound: for every
//! family `f` and member `k`, the single-occupant exact stage proves
//! `PMR_k(d) ≥ LB_k(f)` for every design `d` of `f`. The aggregates are
//! nondecreasing in each member's PMR and every PMR is at least 1, so
//!
//! ```text
//! A(PMR_1(d), …, PMR_K(d)) ≥ A(b_1, …, b_K),  b_k = LB_k(f) for k ∈ S, 1 otherwise
//! ```
//!
//! for any subset `S` of bounding members. Here `S` is the lightest and the
//! heaviest member (the ones whose single-occupant optimum differs most from
//! the reference's), which keeps the cost at about three exact stages. The
//! bound of the space is the least family bound; the best design is the
//! least aggregate among the candidates (the families of least bound, each
//! bounding member's and the reference occupant's optima, and the nominal
//! ranking), each solved for every member with the full static solver.
//! The certified gap is their difference: a bound, not a proof of
//! optimality, and reported as such.
//!
//! Constraints (strain, bottoming, sink) must hold for every member.
//!
//! **Over occupant surfaces** ([`search_population_on_cells`]): a candidate
//! names one stack per cell the search's occupant covers; the design built
//! is its surface design file, whose other cells take the stack of the
//! nearest covered cell ([`super::surface::to_surface_design`]). Member `k`
//! sits on that design: its own covered cells take the file's stacks (the
//! map `cells[k]`), and its PMR is over its own covered cells. The design
//! member `k` sees uses a subset `S'` of the family's set `S`, so its bound
//! is `b_k(f) = min_{∅ ≠ S' ⊆ S} LB_k(f')` over the families `f'` of the
//! same context and set `S'` (1 when one of them is not in the space); the
//! bounding members' own optima lie on their cells, not the search's, so
//! the candidates are the reference occupant's optima and the ranking.

use super::evaluate::{Evaluation, Evaluator, Origin};
use super::observer::{NoObserver, Progress, SearchObserver};
use super::setup::SearchSetup;
use super::shard::Shard;
use super::space::Candidate;
use super::spec::{PopulationObjective, SearchSpec, ValidSpec};
use super::state::{RunOutcome, SearchError, SearchResult, SearchState, Stage};
use crate::materials::MaterialLibrary;
use crate::population::Population;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The aggregate of per-member values under `objective`.
///
/// Percentile `p`: linear interpolation between order statistics at rank
/// `p/100·(K−1)` (the same rule as [`crate::population::percentiles::percentile`]);
/// nondecreasing in every value, as the bound needs.
pub fn aggregate(objective: PopulationObjective, values: &[f64]) -> f64 {
    match objective {
        PopulationObjective::Worst => values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        PopulationObjective::Mean => values.iter().sum::<f64>() / values.len() as f64,
        PopulationObjective::Percentile(p) => {
            crate::population::percentiles::percentile(values, p).unwrap_or(f64::INFINITY)
        }
    }
}

/// One member's result for a design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MemberOutcome {
    /// Member label.
    pub label: String,
    /// Body mass \[kg\].
    pub body_mass_kg: f64,
    /// Static PMR (None: no static equilibrium).
    pub static_pmr: Option<f64>,
    /// Sink \[mm\].
    pub sink_mm: Option<f64>,
    /// Linearised resonance \[Hz\] (None: not computed or not finite).
    pub resonance_hz: Option<f64>,
    /// The member's own score at linear fidelity.
    pub score: Option<f64>,
    /// Constraints the design violates for this member.
    pub flags: Vec<String>,
}

/// A design evaluated over the population.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobustDesign {
    /// Family label.
    pub family: String,
    /// The design, the same for every member.
    pub candidate: Candidate,
    /// Aggregate static PMR over the members (the certified objective).
    pub aggregate_static_pmr: f64,
    /// Aggregate of the members' scores at linear fidelity (None: not computed).
    pub aggregate_score: Option<f64>,
    /// Feasible for every member.
    pub feasible: bool,
    /// Per member.
    pub members: Vec<MemberOutcome>,
}

/// The certificate of the population search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PopulationCertificate {
    /// `worst`, `mean` or `percentile:P` of the static PMR.
    pub objective: String,
    /// Least aggregate static PMR found (None: no candidate is feasible for every member).
    pub best: Option<f64>,
    /// Proven lower bound of the aggregate over the whole space (None: no family is feasible).
    pub lower_bound: Option<f64>,
    /// `best − lower_bound`: the certified gap reached.
    pub gap: Option<f64>,
    /// The members whose single-occupant bounds enter the lower bound.
    pub bounding_members: Vec<String>,
    /// Candidates solved for every member.
    pub candidates: usize,
    /// How `lower_bound` is proven (the branch and bound of
    /// [`super::robust_bnb`]).
    #[serde(default)]
    pub bound_method: String,
    /// The gap the branch and bound aimed at (`population.gap`).
    #[serde(default)]
    pub gap_target: f64,
    /// Nodes of the branch and bound bounded (families and column prefixes).
    #[serde(default)]
    pub nodes: usize,
    /// Designs the branch and bound solved for every member.
    #[serde(default)]
    pub designs_solved: usize,
    /// Whether the branch and bound settled every node (false: it stopped
    /// at `population.max_nodes` with the gap reached).
    #[serde(default)]
    pub complete: bool,
}

/// The population search's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PopulationOutcome {
    /// Population name.
    pub population: String,
    /// The certificate: the objective, the best aggregate found, its proven lower bound and the gap.
    pub certificate: PopulationCertificate,
    /// Feasible designs by aggregate score (then aggregate static PMR), best first.
    pub ranking: Vec<RobustDesign>,
    /// The best design of the reference-occupant search (the nominal one), over the population.
    pub nominal: Option<RobustDesign>,
}

/// Every member's evaluator (its own stiff-seat reference), with the
/// search's resonance measure.
fn evaluators(
    spec: &SearchSpec,
    library: &MaterialLibrary,
    pop: &Population,
    resonance: super::evaluate::ResonanceMeasure,
) -> Result<Vec<Evaluator>, SearchError> {
    pop.members
        .par_iter()
        .map(|m| {
            Evaluator::new(
                m.occupant.clone(),
                library.clone(),
                spec.constraints.clone(),
                spec.objectives.clone(),
                spec.fidelity.clone(),
                resonance,
            )
            .map_err(SearchError::from)
        })
        .collect()
}

/// The exact stage's family records for one occupant (every family, as a
/// one-shard run).
fn family_records(
    spec: &SearchSpec,
    library: &MaterialLibrary,
    occupant: &crate::occupant::Occupant,
) -> Result<SearchState, SearchError> {
    // The spec is the validated one of the reference search's setup.
    let s = SearchSetup::for_shard(
        ValidSpec(spec.clone()),
        library.clone(),
        occupant.clone(),
        vec![],
        Some(Shard { index: 0, count: 1 }),
    )?;
    let mut st = s.initial_state();
    match super::run_search(&s, &mut st, &mut super::NoObserver)? {
        RunOutcome::ShardFinished => Ok(st),
        _ => unreachable!("a one-shard run stops after its families"),
    }
}

/// The candidate member `k` sees: column `j` of the member takes the stack
/// of the search occupant's column `map[j]`.
fn remapped(c: &Candidate, map: &[usize]) -> Candidate {
    Candidate {
        shaped: c.shaped,
        upper_materials: map.iter().map(|&i| c.upper_materials[i]).collect(),
        upper_thickness_um: map.iter().map(|&i| c.upper_thickness_um[i]).collect(),
        lower: c.lower.as_ref().map(|l| super::space::LowerLayer {
            materials: map.iter().map(|&i| l.materials[i]).collect(),
            thickness_um: l.thickness_um,
        }),
    }
}

fn evaluate_over(
    objective: PopulationObjective,
    evs: &[Evaluator],
    pop: &Population,
    c: &Candidate,
    linear: bool,
    family: String,
    cells: Option<&[Vec<usize>]>,
) -> RobustDesign {
    let per: Vec<Evaluation> = evs
        .iter()
        .enumerate()
        .map(|(k, e)| {
            let own;
            let c = match cells {
                Some(maps) => {
                    own = remapped(c, &maps[k]);
                    &own
                }
                None => c,
            };
            if linear {
                e.evaluate_linear(c, Origin::Exact)
            } else {
                e.evaluate_static(c, Origin::Exact).0
            }
        })
        .collect();
    let feasible = per.iter().all(|e| e.feasible());
    let pmr: Vec<f64> = per
        .iter()
        .map(|e| e.objectives.statics.static_pmr)
        .collect();
    let scores: Vec<f64> = per.iter().map(|e| e.score).collect();
    let members = per
        .iter()
        .zip(&pop.members)
        .map(|(e, m)| MemberOutcome {
            label: m.label.clone(),
            body_mass_kg: m.anthropometry.body_mass_kg,
            static_pmr: e
                .objectives
                .statics
                .static_pmr
                .is_finite()
                .then_some(e.objectives.statics.static_pmr),
            sink_mm: e
                .objectives
                .statics
                .sink_mm
                .is_finite()
                .then_some(e.objectives.statics.sink_mm),
            resonance_hz: e
                .objectives
                .dynamics
                .as_ref()
                .map(|d| d.resonance_hz)
                .filter(|f| f.is_finite()),
            score: (linear && e.score.is_finite() && e.score < f64::MAX).then_some(e.score),
            flags: e
                .violations
                .iter()
                .map(|v| v.as_str().to_string())
                .collect(),
        })
        .collect();
    let agg = aggregate(objective, &pmr);
    RobustDesign {
        family,
        candidate: c.clone(),
        aggregate_static_pmr: if agg.is_finite() { agg } else { f64::MAX },
        aggregate_score: (linear && feasible)
            .then(|| aggregate(objective, &scores))
            .filter(|s| s.is_finite()),
        feasible,
        members,
    }
}

/// The branch and bound over every member ([`super::robust_bnb`]), from the
/// family bounds `bounds` and the best feasible design of `statics`.
fn prove(
    setup: &SearchSetup,
    pop: &Population,
    objective: PopulationObjective,
    bounds: &[f64],
    statics: &[RobustDesign],
    evaluate: &(dyn Fn(&Candidate) -> Option<f64> + Sync),
    obs: &mut dyn SearchObserver,
) -> Result<super::robust_bnb::BnbOutcome, SearchError> {
    use super::robust_bnb::{branch_and_bound, BnbProblem, DEFAULT_GAP, DEFAULT_MAX_NODES};
    let (gap, max_nodes) = setup
        .spec
        .population
        .as_ref()
        .map_or((DEFAULT_GAP, DEFAULT_MAX_NODES), |p| (p.gap, p.max_nodes));
    let occupants: Vec<_> = pop.members.iter().map(|m| m.occupant.clone()).collect();
    let incumbent = statics
        .iter()
        .filter(|d| d.feasible)
        .min_by(|a, b| {
            a.aggregate_static_pmr
                .total_cmp(&b.aggregate_static_pmr)
                .then_with(|| a.candidate.cmp(&b.candidate))
        })
        .map(|d| (d.candidate.clone(), d.aggregate_static_pmr));
    obs.stage_started(Stage::PopulationBound, max_nodes as u64);
    let mut on_batch = |nodes: usize, solved: usize| {
        obs.progress(&Progress {
            stage: Stage::PopulationBound,
            done: nodes.min(max_nodes) as u64,
            total: max_nodes as u64,
            evaluations: solved as u64,
        });
    };
    branch_and_bound(
        &BnbProblem {
            spec: &setup.spec,
            library: &setup.evaluator.library,
            occupants: &occupants,
            families: &setup.families,
            root_bounds: bounds,
            aggregate: &|v: &[f64]| aggregate(objective, v),
            evaluate,
            incumbent,
            gap,
            max_nodes,
            joint: match objective {
                PopulationObjective::Worst => true,
                PopulationObjective::Percentile(p) => p >= 100.0,
                PopulationObjective::Mean => false,
            },
        },
        &mut on_batch,
    )
}

/// The bound method of a population search over occupant surfaces, as the
/// certificate names it.
pub const FAMILY_BOUNDS_METHOD: &str = "family bounds: per family, the lightest and heaviest members' single-occupant bounds over the subsets of its set (members on occupant surfaces; no branch and bound)";

/// Runs the population search on top of a finished reference-occupant
/// search (`setup`, its final `state` and `result`).
pub fn search_population(
    setup: &SearchSetup,
    state: &SearchState,
    result: &SearchResult,
    pop: &Population,
    objective: PopulationObjective,
) -> Result<PopulationOutcome, SearchError> {
    search_population_on_cells(setup, state, result, pop, objective, None, &mut NoObserver)
}

/// [`search_population`] over occupant surfaces (module docs): `cells[k][j]`
/// is the search occupant's column whose stack column `j` of member `k`'s
/// occupant (`pop.members[k].occupant`, one column per covered cell) takes;
/// `None` is the strip's population search. `obs` sees the branch and
/// bound's progress (nodes bounded of the node budget) as stage `done`.
pub fn search_population_on_cells(
    setup: &SearchSetup,
    state: &SearchState,
    result: &SearchResult,
    pop: &Population,
    objective: PopulationObjective,
    cells: Option<&[Vec<usize>]>,
    obs: &mut dyn SearchObserver,
) -> Result<PopulationOutcome, SearchError> {
    if pop.members.is_empty() {
        return Err(SearchError::EmptySpace(
            "the population has no members".into(),
        ));
    }
    let spec = &setup.spec;
    let lib = &setup.evaluator.library;
    // Bounding members, by index: the lightest and the heaviest.
    let m = &pop.members;
    let by_mass = |&a: &usize, &b: &usize| {
        m[a].anthropometry
            .body_mass_kg
            .total_cmp(&m[b].anthropometry.body_mass_kg)
            .then_with(|| m[a].label.cmp(&m[b].label))
    };
    let light = (0..m.len()).min_by(by_mass).expect("non-empty");
    let heavy = (0..m.len()).max_by(by_mass).expect("non-empty");
    let mut bounding = vec![light];
    if heavy != light {
        bounding.push(heavy);
    }
    let records: Vec<SearchState> = bounding
        .iter()
        .map(|&i| family_records(spec, lib, &m[i].occupant))
        .collect::<Result<_, _>>()?;
    let nf = setup.families.len();
    let k = m.len();
    let lb_of = |j: usize, f: usize| -> f64 {
        records[j].families[f]
            .as_ref()
            .and_then(|r| r.lower_bound_pmr)
            .unwrap_or(f64::INFINITY)
    };
    // On cells, a member's design uses a subset of the family's set: the
    // least bound over the families of its subsets (1 if one is missing).
    let fam = &setup.families;
    let subset_bound = |j: usize, f: usize| -> f64 {
        let set = &fam[f].set;
        let mut b = f64::INFINITY;
        for mask in 1..(1usize << set.len()) {
            let sub: Vec<u16> = (0..set.len())
                .filter(|&t| mask & (1 << t) != 0)
                .map(|t| set[t])
                .collect();
            match (0..nf).find(|&g| fam[g].context == fam[f].context && *fam[g].set == sub[..]) {
                Some(g) => b = b.min(lb_of(j, g)),
                None => return 1.0,
            }
        }
        b
    };
    let bound_of = |f: usize| -> f64 {
        let mut b = vec![1.0; k];
        for (j, &i) in bounding.iter().enumerate() {
            let lb = match cells {
                Some(_) => subset_bound(j, f),
                None => lb_of(j, f),
            };
            b[i] = lb.max(1.0);
        }
        aggregate(objective, &b)
    };
    let bounds: Vec<f64> = (0..nf).map(bound_of).collect();
    // Candidates: the optima of the families of least bound, for every
    // bounding member and the reference occupant, and the nominal ranking.
    let mut order: Vec<usize> = (0..nf).collect();
    order.sort_by(|&a, &b| bounds[a].total_cmp(&bounds[b]).then(a.cmp(&b)));
    let mut cands: Vec<Candidate> = Vec::new();
    let mut push = |c: &Candidate| {
        if !cands.contains(c) {
            cands.push(c.clone());
        }
    };
    for r in &result.ranking {
        push(&r.evaluation.candidate);
    }
    // On cells the bounding members' optima name the members' cells, not
    // the search's: only the reference occupant's are candidates.
    let own_records: &[SearchState] = if cells.is_some() { &[] } else { &records };
    for &f in order.iter().take(spec.fidelity.candidates) {
        for st in own_records.iter().chain(std::iter::once(state)) {
            if let Some(d) = st.families[f].as_ref().and_then(|r| r.designs.first()) {
                push(&d.1);
            }
        }
    }
    let evs = evaluators(spec, lib, pop, setup.evaluator.resonance)?;
    let mut statics: Vec<RobustDesign> = cands
        .par_iter()
        .map(|c| evaluate_over(objective, &evs, pop, c, false, c.family_label(lib), cells))
        .collect();
    // The branch and bound fixes column j of the design as column j of
    // every member's occupant; on occupant surfaces a member's columns are
    // its own covered cells, so there the bound stays the family bounds'.
    let bnb = match cells {
        Some(_) => None,
        None => Some(prove(
            setup,
            pop,
            objective,
            &bounds,
            &statics,
            &|c: &Candidate| {
                let d = evaluate_over(objective, &evs, pop, c, false, String::new(), None);
                d.feasible.then_some(d.aggregate_static_pmr)
            },
            obs,
        )?),
    };
    if let Some((c, _)) = bnb.as_ref().and_then(|b| b.best.as_ref()) {
        if !statics.iter().any(|d| &d.candidate == c) {
            statics.push(evaluate_over(
                objective,
                &evs,
                pop,
                c,
                false,
                c.family_label(lib),
                cells,
            ));
        }
    }
    let lower = match &bnb {
        Some(b) => b.lower_bound,
        None => bounds.iter().copied().fold(f64::INFINITY, f64::min),
    };
    statics.sort_by(|a, b| {
        (!a.feasible)
            .cmp(&!b.feasible)
            .then(a.aggregate_static_pmr.total_cmp(&b.aggregate_static_pmr))
            .then_with(|| a.candidate.cmp(&b.candidate))
    });
    let best = statics
        .iter()
        .filter(|d| d.feasible)
        .map(|d| d.aggregate_static_pmr)
        .fold(f64::INFINITY, f64::min);
    // The dynamic part of the score for the best by aggregate static PMR.
    let top: Vec<Candidate> = statics
        .iter()
        .filter(|d| d.feasible)
        .take(spec.ranking_size)
        .map(|d| d.candidate.clone())
        .collect();
    let mut ranking: Vec<RobustDesign> = top
        .par_iter()
        .map(|c| evaluate_over(objective, &evs, pop, c, true, c.family_label(lib), cells))
        .collect();
    ranking.sort_by(|a, b| {
        let sa = a.aggregate_score.unwrap_or(f64::MAX);
        let sb = b.aggregate_score.unwrap_or(f64::MAX);
        sa.total_cmp(&sb)
            .then(a.aggregate_static_pmr.total_cmp(&b.aggregate_static_pmr))
            .then_with(|| a.candidate.cmp(&b.candidate))
    });
    let nominal = result.ranking.first().map(|r| {
        let c = &r.evaluation.candidate;
        evaluate_over(objective, &evs, pop, c, true, c.family_label(lib), cells)
    });
    Ok(PopulationOutcome {
        population: pop.name.clone(),
        certificate: PopulationCertificate {
            objective: format!("{objective} static_pmr"),
            best: best.is_finite().then_some(best),
            lower_bound: lower.is_finite().then_some(lower),
            gap: (best.is_finite() && lower.is_finite()).then(|| (best - lower).max(0.0)),
            bounding_members: match &bnb {
                Some(_) => m.iter().map(|x| x.label.clone()).collect(),
                None => bounding.iter().map(|&i| m[i].label.clone()).collect(),
            },
            candidates: cands.len(),
            bound_method: match &bnb {
                Some(_) => super::robust_bnb::METHOD.into(),
                None => FAMILY_BOUNDS_METHOD.into(),
            },
            gap_target: bnb.as_ref().map_or(0.0, |b| b.gap_target),
            nodes: bnb.as_ref().map_or(0, |b| b.nodes),
            designs_solved: bnb.as_ref().map_or(cands.len(), |b| b.designs_solved),
            complete: bnb.as_ref().is_some_and(|b| b.complete),
        },
        ranking,
        nominal,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn aggregates_are_the_textbook_ones() {
        let v = [1.2, 1.0, 1.5, 1.1];
        assert_eq!(aggregate(PopulationObjective::Worst, &v), 1.5);
        assert!((aggregate(PopulationObjective::Mean, &v) - 1.2).abs() < 1e-15);
        // Sorted 1.0 1.1 1.2 1.5; rank 0.9·3 = 2.7 → 1.2 + 0.7·0.3.
        assert!((aggregate(PopulationObjective::Percentile(90.0), &v) - 1.41).abs() < 1e-12);
        assert_eq!(aggregate(PopulationObjective::Percentile(100.0), &v), 1.5);
        assert_eq!(aggregate(PopulationObjective::Percentile(0.0), &v), 1.0);
    }
}
