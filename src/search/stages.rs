//! The stages of the search pipeline (run in order by [`crate::search::driver`]): each takes
//! the [`SearchState`], does its work in fixed batches, reports to the
//! [`Runner`] after each one and returns [`StageStatus`].

use super::bottleneck::{FamilyOutcome, FamilyProblem};
use super::evaluate::{Evaluation, Origin, SweepOutcome};
use super::objectives::Fidelity;
use super::observer::Runner;
use super::pareto::pareto_front;
use super::rank::evaluation_order;
use super::setup::SearchSetup;
use super::space::{Candidate, RuleMachine};
use super::state::{
    Certificate, FamilyRecord, ParetoEntry, RankedDesign, SearchError, SearchResult, SearchState,
    SearchSummary, SmoothRecord, Stage,
};
use crate::smooth::{smooth_with_stencil, SmoothOptions};
use rayon::prelude::*;
use std::collections::BTreeMap;

/// How a stage ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StageStatus {
    /// Its work is complete.
    Done,
    /// The observer stopped it; the state holds the finished batches.
    Interrupted,
    /// A shard's part (of the exact stage, or of the sweeps) is complete
    /// (the rest is the merge's).
    ShardDone,
    /// The screening stages are complete and the sweeps are left to sweep
    /// shards ([`SearchSetup::screen_only`]).
    ScreenDone,
}

/// Families solved per batch of the exact stage (fixed, so that pruning
/// thresholds, and hence results, do not depend on the thread count).
const EXACT_BATCH: usize = 16;
/// Evaluations per batch of the static and linear stages.
const EVAL_BATCH: usize = 32;
/// Tolerance of each family's first bisection, in PMR: enough to rank the
/// candidates.
const FAMILY_TOL_PMR: f64 = 1e-3;
/// Tolerance to which the families that could hold the optimum are then
/// narrowed, in PMR: the certificate's gap is at most this.
const PROOF_TOL_PMR: f64 = 1e-7;
/// Rigorous bisection steps of a family's ordering bracket, on PMR in
/// [`ORDER_BRACKET`] (resolution 1/32), before it is solved.
const ORDER_STEPS: usize = 5;
/// Ordering steps after which a family is solved while fewer optima are
/// known than the threshold needs (bracket width 1/8): the incumbent
/// threshold falls early, and with it the cost of every later family.
const EARLY_STEPS: usize = 3;
/// Bracket of the ordering bisection: families beyond 2 come last.
const ORDER_BRACKET: (f64, f64) = (1.0, super::bottleneck::HEAD_PMR);
/// The same on a surface, whose optima lie above 2 (PMR 1.99–2.2 for the
/// best 8-material families of the reference surface) and whose tables
/// are whole from the start ([`super::drops`]): the first step tests PMR 2.
const SURFACE_ORDER_BRACKET: (f64, f64) = (1.0, 3.0);

/// The chains of family `f` (built by [`SearchSetup::build_chains`] before use).
fn chains(setup: &SearchSetup, f: usize) -> &super::bottleneck::ContextChains {
    setup
        .chains_of(f)
        .expect("the stage built these chains before using them")
}

fn problem<'a>(setup: &'a SearchSetup, f: usize) -> FamilyProblem<'a> {
    FamilyProblem::new(chains(setup, f), &setup.families[f], machine(setup, f))
}

/// Family `f`'s rule machine.
fn machine(setup: &SearchSetup, f: usize) -> RuleMachine {
    let fam = &setup.families[f];
    let sp = &setup.spec.space;
    RuleMachine::new(
        sp.assignment,
        sp.max_zones,
        fam.set.len(),
        fam.context.n_layers(),
    )
}

/// Tabulates, in parallel over options, every stack option the families
/// `todo` use, whole or (`head`) the heads the ordering needs ([`super::bottleneck::ContextChains::tabulate`]; their
/// chains are built).
fn tabulate_options(setup: &SearchSetup, todo: &[usize], head: bool) {
    let mut wanted: BTreeMap<usize, (usize, std::collections::BTreeSet<usize>)> = BTreeMap::new();
    for &f in todo {
        let e = wanted
            .entry(setup.family_context[f])
            .or_insert_with(|| (f, Default::default()));
        e.1.extend(FamilyProblem::stack_options(
            chains(setup, f),
            &setup.families[f],
            &machine(setup, f),
        ));
    }
    for (f, options) in wanted.values() {
        chains(setup, *f).tabulate(&options.iter().copied().collect::<Vec<_>>(), head);
    }
}

/// The pruning threshold (PMR) from the finished families: the best PMR
/// plus the candidate tolerance, or the K-th best when K are known.
fn threshold(setup: &SearchSetup, records: &[Option<FamilyRecord>]) -> f64 {
    let fi = &setup.spec.fidelity;
    Optima::of(records).threshold(fi.candidates, fi.candidate_tolerance_pmr)
}

/// Solves (canonically) every family pruned with a bound within the
/// current threshold, until none is left: afterwards every family with a
/// design within the threshold is solved, as in a one-machine run (where
/// nothing is ever left to repair, since it prunes only above its final
/// threshold). Returns how many families it solved.
fn repair(setup: &SearchSetup, state: &mut SearchState) -> Result<usize, SearchError> {
    let mut solved = 0;
    loop {
        let t = threshold(setup, &state.families);
        let todo: Vec<usize> = (0..setup.families.len())
            // A pruned record's optimum lies strictly above its bound.
            .filter(|&f| {
                state.families[f].as_ref().is_some_and(|r| {
                    r.designs.is_empty() && r.lower_bound_pmr.is_some_and(|lo| lo < t)
                })
            })
            .collect();
        if todo.is_empty() {
            return Ok(solved);
        }
        setup.build_chains(&todo)?;
        // The set screen at the threshold first: a family it fails holds no
        // design within `t` (its bound becomes `t`); only the others are solved.
        let todo = screened_at(setup, state, todo, t);
        if todo.is_empty() {
            continue;
        }
        tabulate_options(setup, &todo, false);
        let out: Vec<FamilyRecord> = todo
            .par_iter()
            .map(|&f| solve_family(setup, f, t))
            .collect();
        for (&f, rec) in todo.iter().zip(out) {
            state.families[f] = Some(rec);
        }
        solved += todo.len();
    }
}

/// Whether the exact stage screens material sets ([`super::set_screen`]):
/// a strip search does; a surface search does not (its optima lie near
/// PMR 2, where the screen passes most families, and the incumbent test
/// prunes them instead; docs/search.md, "Not on surfaces").
fn uses_set_screen(setup: &SearchSetup) -> bool {
    !setup.spec.space.is_surface()
}

/// The pruned families `todo` (ascending) the set screen passes at PMR
/// `level`; those it fails are given the bound `level` (a proven one:
/// no design of theirs has every force within it). A search without the
/// screen ([`uses_set_screen`]) keeps them all.
fn screened_at(
    setup: &SearchSetup,
    state: &mut SearchState,
    todo: Vec<usize>,
    level: f64,
) -> Vec<usize> {
    if !uses_set_screen(setup) || todo.is_empty() {
        return todo;
    }
    let pass = screen_level(setup, &todo, level);
    let mut kept = Vec::new();
    for (f, ok) in todo.into_iter().zip(pass) {
        if ok {
            kept.push(f);
        } else if let Some(r) = state.families[f].as_mut() {
            r.lower_bound_pmr = Some(r.lower_bound_pmr.map_or(level, |lo| lo.max(level)));
        }
    }
    kept
}

/// The record of family `f` solved with threshold `t` (PMR).
fn solve_family(setup: &SearchSetup, f: usize, t: f64) -> FamilyRecord {
    let p = problem(setup, f);
    let c = chains(setup, f);
    let cap = if t.is_finite() {
        c.force_of(t)
    } else {
        f64::INFINITY
    };
    match p.solve(cap, c.force_of(FAMILY_TOL_PMR)) {
        FamilyOutcome::Solved {
            lower_bound_n,
            found,
        } => FamilyRecord {
            lower_bound_pmr: Some(c.pmr_of(lower_bound_n)),
            designs: found
                .into_iter()
                .map(|f| (c.pmr_of(f.max_force_n), f.candidate))
                .collect(),
        },
        // Pruned at the cap: its optimum lies above `t`, whose force
        // `cap` may come back from PMR one rounding below `t`; the bound is
        // kept at `t` so that no later pass (the merge's repair) takes the
        // family for one below its threshold and solves it again.
        FamilyOutcome::Pruned { lower_bound_n } => FamilyRecord {
            lower_bound_pmr: lower_bound_n.is_finite().then(|| {
                let lo = c.pmr_of(lower_bound_n);
                if lower_bound_n >= cap {
                    lo.max(t)
                } else {
                    lo
                }
            }),
            designs: vec![],
        },
    }
}

/// The optima (PMR) of the solved families, sorted, kept as records are
/// added, so that a batch's threshold costs `O(log n)` rather than a pass
/// over every family.
struct Optima {
    sorted: Vec<f64>,
}

impl Optima {
    fn of(records: &[Option<FamilyRecord>]) -> Optima {
        let mut sorted: Vec<f64> = records
            .iter()
            .flatten()
            .filter_map(|r| r.designs.first().map(|d| d.0))
            .collect();
        sorted.sort_by(|a, b| a.total_cmp(b));
        Optima { sorted }
    }

    fn add(&mut self, r: &FamilyRecord) {
        if let Some(d) = r.designs.first() {
            let i = self.sorted.partition_point(|&x| x.total_cmp(&d.0).is_le());
            self.sorted.insert(i, d.0);
        }
    }

    /// The threshold with the `k`-th best optimum: the best plus
    /// `tolerance_pmr`, or the `k`-th best if lower (∞ with none).
    fn threshold(&self, k: usize, tolerance_pmr: f64) -> f64 {
        match self.sorted.first() {
            None => f64::INFINITY,
            Some(&best) if self.sorted.len() >= k => (best + tolerance_pmr).min(self.sorted[k - 1]),
            Some(&best) => best + tolerance_pmr,
        }
    }
}

/// Family `f`'s rigorous relaxed test at the largest column force `t_n`
/// \[N\]: false proves that no design of the family has every force `≤ t_n`.
fn relaxed_test(setup: &SearchSetup, f: usize, t_n: f64) -> bool {
    let c = chains(setup, f);
    // Within the ordering bracket the head tables answer, exactly as whole ones.
    let p = if t_n <= c.head_force_n() {
        FamilyProblem::for_ordering(c, &setup.families[f], machine(setup, f))
    } else {
        problem(setup, f)
    };
    p.may_be_feasible(t_n)
}

/// One rigorous bisection step of the relaxed test on family `f`'s PMR
/// bracket `[lo, hi]`: the half that holds the family's relaxed bound.
fn relaxed_step(setup: &SearchSetup, f: usize, lo: f64, hi: f64) -> (f64, f64) {
    let mid = 0.5 * (lo + hi);
    if relaxed_test(setup, f, chains(setup, f).force_of(mid)) {
        (lo, mid)
    } else {
        (mid, hi)
    }
}

/// Relaxed tests per batch of the exact stage's ordering (fixed, like
/// [`EXACT_BATCH`], so that nothing depends on the thread count).
const TEST_BATCH: usize = 1024;

/// A family not yet settled by the exact stage: its ordering bracket
/// `[lo, hi]` (PMR; the family's optimum is above `lo`) after `steps`
/// rigorous bisection steps of the relaxed test.
#[derive(Debug, Clone, Copy)]
struct Open {
    hi: f64,
    steps: usize,
}

/// Pruned families of a shard whose bound lies within this margin (PMR)
/// above the shard's final threshold are refined: about how far the merged
/// threshold lies from a shard's.
const NEAR_MISS_PMR: f64 = 0.01;
/// Relaxed bisection steps of that refinement (resolution 2⁻¹⁵ in PMR).
const NEAR_MISS_STEPS: usize = 10;
/// Refined families whose bound is still within this margin (PMR) above
/// the shard's threshold are solved by the shard. On the 64-material
/// benchmark the merged threshold lay at most 0.0012 above a shard's; a
/// family beyond the margin that the merged threshold reaches is still
/// solved by the merge ([`repair`]).
const NEAR_MISS_SOLVE_PMR: f64 = 0.002;

/// A shard prunes against its own threshold `t`; the merge re-solves,
/// exactly, every family a shard pruned below the merged threshold
/// ([`repair`]), and that costs the merge the family's chain tables. The
/// families a merged threshold can reach are those pruned just above the
/// shard's own: their ordering brackets (`open`) are narrowed further here
/// with the relaxed test, on tables the shard has already built, and those
/// whose bound still lies within `t + NEAR_MISS_SOLVE_PMR` are solved here
/// (canonically, [`solve_family`], stopping above that), so that the merge
/// repairs nothing unless its threshold lies further above a shard's. Either way the records are canonical or pruned with a valid
/// bound, so the merge's result is the same; only who does the work moves.
fn refine_near_misses(
    setup: &SearchSetup,
    state: &mut SearchState,
    open: &[Option<Open>],
    t: f64,
) -> usize {
    let near: Vec<(usize, f64, f64)> = (0..state.families.len())
        .filter_map(|f| {
            let o = open[f]?;
            let r = state.families[f]
                .as_ref()
                .filter(|r| r.designs.is_empty())?;
            let lo = r.lower_bound_pmr?;
            (lo < t + NEAR_MISS_PMR).then_some((f, lo, o.hi))
        })
        .collect();
    // Both lists ascend by family: the screened ones are a subsequence.
    let kept = screened_at(
        setup,
        state,
        near.iter().map(|x| x.0).collect(),
        t + NEAR_MISS_PMR,
    );
    let mut near = near;
    near.retain(|x| kept.binary_search(&x.0).is_ok());
    let reach = t + NEAR_MISS_SOLVE_PMR;
    let refined: Vec<(FamilyRecord, bool)> = near
        .par_iter()
        .map(|&(f, lo, hi)| {
            let lo = (0..NEAR_MISS_STEPS)
                .fold((lo, hi), |(lo, hi), _| relaxed_step(setup, f, lo, hi))
                .0;
            if lo < reach {
                (solve_family(setup, f, reach), true)
            } else {
                (
                    FamilyRecord {
                        lower_bound_pmr: Some(lo),
                        designs: vec![],
                    },
                    false,
                )
            }
        })
        .collect();
    let solved = refined.iter().filter(|r| r.1).count();
    for (&(f, _, _), (rec, _)) in near.iter().zip(refined) {
        state.families[f] = Some(rec);
    }
    solved
}

/// The families `todo` (canonical order) taken in turns across their
/// contexts: the first family of each context, then the second of each,
/// and so on. Among families of equal bound the exact stage takes them in
/// this order, so that every context's families are solved early and the
/// threshold falls early, whichever context holds the best designs.
fn interleaved(setup: &SearchSetup, todo: &[usize]) -> Vec<usize> {
    // (turn, context, family) as u32 triples: 1.1·10⁷ of them at 256 materials.
    let mut seen: BTreeMap<usize, u32> = BTreeMap::new();
    let mut keyed: Vec<(u32, u32, u32)> = todo
        .iter()
        .map(|&f| {
            let c = setup.family_context[f];
            let i = seen.entry(c).or_insert(0);
            *i += 1;
            (*i, c as u32, f as u32)
        })
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|x| x.2 as usize).collect()
}

/// The set screen's first threshold (PMR): the finest step of the
/// ordering bisection of [`ORDER_BRACKET`].
const FIRST_RUNG: f64 = 1.03125;

/// The rung after `pmr` on the set screen's ladder: twice as far above 1
/// (1.03125, 1.0625, 1.125, 1.25, 1.5, 2, 3, 5, …).
fn next_rung(pmr: f64) -> f64 {
    1.0 + 2.0 * (pmr - 1.0)
}

/// Whether each family of `families` passes the set screen
/// ([`super::set_screen`]) at PMR `level`: false proves that no design of
/// it has every column force within `level`.
fn screen_level(setup: &SearchSetup, families: &[usize], level: f64) -> Vec<bool> {
    let mut out = vec![true; families.len()];
    let mut by_context: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for (j, &f) in families.iter().enumerate() {
        by_context
            .entry(setup.family_context[f])
            .or_default()
            .push(j);
    }
    for members in by_context.values() {
        let c = chains(setup, families[members[0]]);
        let screen = super::set_screen::SetScreen::build(c, c.force_of(level));
        let mut position =
            vec![usize::MAX; 1 + c.materials.iter().map(|&m| m as usize).max().unwrap_or(0)];
        for (p, &m) in c.materials.iter().enumerate() {
            position[m as usize] = p;
        }
        let pass: Vec<bool> = members
            .par_iter()
            .map(|&j| {
                let set = &setup.families[families[j]].set;
                let mut pos = [0usize; 3];
                for (p, &m) in pos.iter_mut().zip(set.iter()) {
                    *p = position[m as usize];
                }
                screen.may_be_feasible(&pos[..set.len().min(3)])
            })
            .collect();
        for (&j, ok) in members.iter().zip(pass) {
            out[j] = ok;
        }
    }
    out
}

/// Stage 1: the exact static stage.
///
/// Best first: the unsettled families wait in a queue ordered by their
/// proven lower bound `lo` (ties: the bracket's top `hi`, then the order
/// of `interleaved`). Each batch takes the families of least `lo` within
/// the current threshold `t`: a family with fewer than `ORDER_STEPS` steps
/// (`EARLY_STEPS` while fewer optima are known than the threshold needs)
/// gets one more step of the relaxed test on its bracket `[lo, hi]` (from
/// `ORDER_BRACKET`); one with all its steps is solved (`solve_family`, at
/// most `EXACT_BATCH` per batch).
/// A step tests the midpoint, or the **incumbent threshold** `t` itself
/// when `lo < t < (lo + hi)/2`: failing there prunes the family at once
/// with bound `t` (no design of it lies within `t`, docs/search.md), and
/// passing leaves the bracket `[lo, t]`, at most half the old one. After
/// each batch, every queued family with `lo > t` is pruned with bound `lo`
/// (the threshold only falls, so it stays pruned); the stage ends when the
/// queue is empty. Once the threshold is near its final value, a family
/// above it costs one relaxed test instead of a bisection down to it.
pub fn exact(r: &mut Runner, state: &mut SearchState) -> Result<StageStatus, SearchError> {
    let setup = r.setup;
    let total = setup.order.len() as u64;
    r.obs.stage_started(Stage::Exact, total);
    let todo: Vec<usize> = setup
        .order
        .iter()
        .copied()
        .filter(|&f| state.families[f].is_none())
        .collect();
    setup.build_chains(&todo)?;
    // The set screen at the ladder's first threshold: the families it
    // passes are queued (their heads tabulated now, in parallel); the
    // others wait `parked`, with the screen's bound, for a higher rung
    // the threshold may never need.
    //
    // A surface search queues every family instead ([`uses_set_screen`]).
    let screened = uses_set_screen(setup);
    let mut parked_bound = FIRST_RUNG;
    let first = if screened {
        screen_level(setup, &todo, FIRST_RUNG)
    } else {
        vec![true; todo.len()]
    };
    let likely: Vec<usize> = todo
        .iter()
        .zip(&first)
        .filter(|(_, &ok)| ok)
        .map(|(&f, _)| f)
        .collect();
    tabulate_options(setup, &likely, true);
    if screened {
        r.obs.note(&format!(
            "exact: the set screen at PMR {} queued {} of {} families; the others wait with that bound",
            FIRST_RUNG,
            likely.len(),
            todo.len()
        ));
    }
    // A shard of `N` holds about `1/N` of the families, so its `K`-th best
    // optimum would be the space's `K·N`-th: it prunes with its `⌈K/N⌉`-th
    // best instead. That may prune a family the whole search needs; the
    // merge finds and solves every such family ([`repair`]), so the merged
    // result is the one-machine result.
    let fi = &setup.spec.fidelity;
    let k = setup
        .shard
        .map_or(fi.candidates, |s| fi.candidates.div_ceil(s.count).max(1));
    let mut optima = Optima::of(&state.families);
    let mut open: Vec<Option<Open>> = vec![None; setup.families.len()];
    // Ties of the queue: the families' places in `turn` (`rank[f]`).
    let turn = interleaved(setup, &todo);
    let mut rank = vec![u32::MAX; setup.families.len()];
    for (r, &f) in turn.iter().enumerate() {
        rank[f] = r as u32;
    }
    let mut queue: std::collections::BTreeSet<(u64, u64, usize)> =
        std::collections::BTreeSet::new();
    let mut parked: Vec<usize> = Vec::new();
    for (&f, &ok) in todo.iter().zip(&first) {
        let (lo, hi) = if !screened {
            SURFACE_ORDER_BRACKET
        } else if ok {
            (ORDER_BRACKET.0, FIRST_RUNG)
        } else {
            parked.push(f);
            (FIRST_RUNG, ORDER_BRACKET.1)
        };
        open[f] = Some(Open { hi, steps: 0 });
        if ok {
            // Bounds are positive, so their bits order like the values.
            queue.insert((lo.to_bits(), hi.to_bits(), rank[f] as usize));
        }
    }
    let mut done = total - todo.len() as u64;
    loop {
        let t = optima.threshold(k, fi.candidate_tolerance_pmr);
        // Settle what the threshold prunes.
        while let Some(&(lo, _, r)) = queue.last() {
            if f64::from_bits(lo) <= t {
                break;
            }
            queue.pop_last();
            let f = turn[r];
            // `open[f]` keeps the bracket, for a shard's refinement below.
            state.families[f] = Some(FamilyRecord {
                lower_bound_pmr: Some(f64::from_bits(lo)),
                designs: vec![],
            });
            done += 1;
        }
        // Until `k` optima are known the threshold is the best plus the
        // tolerance: families are solved after fewer ordering steps, so
        // that `k` optima, and a threshold near its final value, come early.
        let steps_to_solve = if optima.sorted.len() < k {
            EARLY_STEPS
        } else {
            ORDER_STEPS
        };
        let mut batch: Vec<(usize, f64, Open)> = Vec::new();
        let mut solves = 0;
        while let Some(&(lo, _, r)) = queue.first() {
            let f = turn[r];
            let o = open[f].expect("a queued family is open");
            let solve = o.steps >= steps_to_solve;
            if batch.len() == TEST_BATCH || (solve && solves == EXACT_BATCH) {
                break;
            }
            queue.pop_first();
            solves += solve as usize;
            batch.push((f, f64::from_bits(lo), o));
        }
        if batch.is_empty() {
            if !parked.is_empty() && parked_bound < t {
                // The threshold may reach the parked families: the screen at
                // the next rung, or at the threshold itself if lower, queues
                // those it passes, bracket [bound, level]; the others stay
                // parked with the level as their bound. At a level where
                // every force may reach W nothing more can be screened:
                // all are queued.
                let level = next_rung(parked_bound).min(t);
                let top = chains(setup, parked[0]).n_columns as f64;
                let pass = if level >= top {
                    vec![true; parked.len()]
                } else {
                    screen_level(setup, &parked, level)
                };
                let mut still = Vec::new();
                for (&f, ok) in parked.iter().zip(pass) {
                    if ok {
                        open[f] = Some(Open {
                            hi: level,
                            steps: 0,
                        });
                        queue.insert((parked_bound.to_bits(), level.to_bits(), rank[f] as usize));
                    } else {
                        still.push(f);
                    }
                }
                r.obs.note(&format!(
                    "exact: the set screen at PMR {level:.6} queued {} of the {} families parked at PMR {parked_bound:.6}",
                    parked.len() - still.len(),
                    parked.len(),
                ));
                parked = still;
                parked_bound = level;
                continue;
            }
            let lo = parked_bound;
            // Whatever is still parked lies above the threshold.
            for f in parked.drain(..) {
                state.families[f] = Some(FamilyRecord {
                    lower_bound_pmr: Some(lo),
                    designs: vec![],
                });
            }
            break;
        }
        enum Step {
            Test(f64, Open),
            Solved(FamilyRecord),
            /// Proven to hold no design within the threshold (PMR).
            Pruned(f64),
        }
        let out: Vec<Step> = batch
            .par_iter()
            .map(|&(f, lo, o)| {
                if o.steps >= steps_to_solve {
                    return Step::Solved(solve_family(setup, f, t));
                }
                // The threshold inside the bracket's lower half: the test at
                // it prunes the family, or halves the bracket at least. On a
                // surface anywhere inside the bracket: its families' optima
                // lie close together, so once the threshold is known most
                // lie above it, and one test at it prunes each of them.
                let at_threshold = if screened {
                    t < 0.5 * (lo + o.hi)
                } else {
                    t < o.hi
                };
                if lo < t && at_threshold {
                    if !relaxed_test(setup, f, chains(setup, f).force_of(t)) {
                        return Step::Pruned(t);
                    }
                    return Step::Test(
                        lo,
                        Open {
                            hi: t,
                            steps: o.steps + 1,
                        },
                    );
                }
                let (lo, hi) = relaxed_step(setup, f, lo, o.hi);
                Step::Test(
                    lo,
                    Open {
                        hi,
                        steps: o.steps + 1,
                    },
                )
            })
            .collect();
        for (&(f, _, _), step) in batch.iter().zip(out) {
            match step {
                Step::Test(lo, o) => {
                    open[f] = Some(o);
                    queue.insert((lo.to_bits(), o.hi.to_bits(), rank[f] as usize));
                }
                Step::Pruned(lo) => {
                    // `open[f]` keeps the bracket, for a shard's refinement below.
                    state.families[f] = Some(FamilyRecord {
                        lower_bound_pmr: Some(lo),
                        designs: vec![],
                    });
                    done += 1;
                }
                Step::Solved(rec) => {
                    open[f] = None;
                    optima.add(&rec);
                    state.families[f] = Some(rec);
                    done += 1;
                }
            }
        }
        if r.after_batch(state, done, total) {
            return Ok(StageStatus::Interrupted);
        }
    }
    if setup.shard.is_some() {
        let solved = refine_near_misses(
            setup,
            state,
            &open,
            optima.threshold(k, fi.candidate_tolerance_pmr),
        );
        r.obs.note(&format!(
            "exact: {solved} families pruned just above the shard's threshold solved for the merge"
        ));
        return Ok(StageStatus::ShardDone);
    }
    let repaired = repair(setup, state)?;
    if repaired > 0 {
        r.obs.note(&format!(
            "exact: {repaired} families pruned by a shard solved again for the merged threshold"
        ));
    }
    // Narrow every family whose bracket reaches below the best: the
    // certificate's lower bound is the least of the families' bounds.
    // A family whose narrowing changed nothing (its tables cannot separate
    // the bracket further) is not narrowed again; its bound stays in the gap.
    let mut stalled = std::collections::BTreeSet::new();
    loop {
        let best = state
            .families
            .iter()
            .flatten()
            .filter_map(|r| r.designs.first().map(|d| d.0))
            .fold(f64::INFINITY, f64::min);
        let open: Vec<usize> = (0..setup.families.len())
            .filter(|f| !stalled.contains(f))
            .filter(|&f| {
                let r = state.families[f].as_ref().expect("every family is done");
                let hi = r.designs.first().map_or(f64::INFINITY, |d| d.0);
                r.lower_bound_pmr
                    .is_some_and(|lo| lo < best - PROOF_TOL_PMR && hi - lo > 2.0 * PROOF_TOL_PMR)
            })
            .collect();
        if open.is_empty() {
            break;
        }
        setup.build_chains(&open)?;
        let out: Vec<FamilyRecord> = open
            .par_iter()
            .map(|&f| {
                let p = problem(setup, f);
                let c = chains(setup, f);
                let r = state.families[f].clone().expect("done");
                let (lo, more) = p.narrow(
                    c.force_of(r.lower_bound_pmr.expect("solved")),
                    c.force_of(r.designs[0].0),
                    c.force_of(PROOF_TOL_PMR),
                );
                let mut designs = r.designs;
                for d in more {
                    if !designs.iter().any(|x| x.1 == d.candidate) {
                        designs.push((c.pmr_of(d.max_force_n), d.candidate));
                    }
                }
                designs.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
                FamilyRecord {
                    lower_bound_pmr: Some(c.pmr_of(lo)),
                    designs,
                }
            })
            .collect();
        for (&f, rec) in open.iter().zip(out) {
            if state.families[f].as_ref() == Some(&rec) {
                stalled.insert(f);
            }
            state.families[f] = Some(rec);
        }
        if r.after_batch(state, total, total) {
            return Ok(StageStatus::Interrupted);
        }
    }
    // The candidates, spread across families: every family's optimum by
    // PMR, then every family's second design, and so on, within the tolerance.
    let mut all: Vec<(usize, f64, Candidate)> = state
        .families
        .iter()
        .flatten()
        .flat_map(|r| {
            r.designs
                .iter()
                .enumerate()
                .map(|(j, d)| (j, d.0, d.1.clone()))
        })
        .collect();
    all.sort_by(|a, b| {
        a.0.cmp(&b.0)
            .then(a.1.total_cmp(&b.1))
            .then_with(|| a.2.cmp(&b.2))
    });
    let fi = &setup.spec.fidelity;
    let top = all.iter().map(|d| d.1).fold(f64::INFINITY, f64::min);
    let cands: Vec<Candidate> = all
        .into_iter()
        .filter(|d| d.1 <= top + fi.candidate_tolerance_pmr)
        .take(fi.candidates)
        .map(|d| d.2)
        .collect();
    let solved = solved_families(setup, &state.families);
    r.obs.note(&format!(
        "exact: of {} families, {solved} hold a design within reach of the best and were solved to optimality; the other {} were ruled out (proven worse); best static PMR {:.6}",
        setup.families.len(),
        setup.families.len() - solved,
        top
    ));
    state.candidates = Some(cands);
    Ok(StageStatus::Done)
}

/// Families with a design within the final candidate threshold: the count
/// the certificate and the exact stage's note both report. Counted by the
/// final threshold, not by what this run happened to prune: a family with
/// a design within it was solved to optimality in every run (any shard
/// count); the others hold no candidate.
fn solved_families(setup: &SearchSetup, families: &[Option<FamilyRecord>]) -> usize {
    let t = threshold(setup, families);
    families
        .iter()
        .flatten()
        .filter(|r| r.designs.first().is_some_and(|d| d.0 <= t))
        .count()
}

/// Stage 2: the candidates re-solved by the full static solver, and the certificate.
pub fn statics(r: &mut Runner, state: &mut SearchState) -> Result<StageStatus, SearchError> {
    let setup = r.setup;
    let cands = state.candidates.clone().unwrap_or_default();
    let total = cands.len() as u64;
    r.obs.stage_started(Stage::Static, total);
    while state.statics.len() < cands.len() {
        let s = state.statics.len();
        let e = (s + EVAL_BATCH).min(cands.len());
        let evs: Vec<Evaluation> = cands[s..e]
            .par_iter()
            .map(|c| setup.evaluator.evaluate_static(c, Origin::Exact).0)
            .collect();
        state.statics.extend(evs);
        if r.after_batch(state, state.statics.len() as u64, total) {
            return Ok(StageStatus::Interrupted);
        }
    }
    let best = state
        .statics
        .iter()
        .filter(|e| e.feasible())
        .map(|e| e.objectives.statics.static_pmr)
        .fold(f64::INFINITY, f64::min);
    let lower = state
        .families
        .iter()
        .flatten()
        .map(|r| r.lower_bound_pmr.unwrap_or(f64::INFINITY))
        .fold(f64::INFINITY, f64::min);
    let solved = solved_families(setup, &state.families);
    let cert = Certificate {
        objective: "static_pmr".into(),
        best,
        lower_bound: lower,
        gap: (best - lower).max(0.0),
        designs_in_space: setup.designs_in_space.0,
        designs_pruned_by_height: setup.designs_in_space.1,
        designs_log10: super::surface::designs_log10(setup),
        families: setup.families.len(),
        families_solved: solved,
        families_pruned: setup.families.len() - solved,
    };
    r.obs.note(&format!(
        "certificate: static PMR {:.6}, lower bound {:.6}, gap {:.2e}",
        cert.best, cert.lower_bound, cert.gap
    ));
    state.certificate = Some(cert);
    Ok(StageStatus::Done)
}

/// Stage 3: the linearised response of the feasible candidates.
pub fn linear(r: &mut Runner, state: &mut SearchState) -> Result<StageStatus, SearchError> {
    let setup = r.setup;
    let todo: Vec<Candidate> = state
        .statics
        .iter()
        .filter(|e| e.feasible())
        .map(|e| e.candidate.clone())
        .collect();
    let total = todo.len() as u64;
    r.obs.stage_started(Stage::Linear, total);
    while state.linear.len() < todo.len() {
        let s = state.linear.len();
        let e = (s + EVAL_BATCH).min(todo.len());
        let evs: Vec<Evaluation> = todo[s..e]
            .par_iter()
            .map(|c| setup.evaluator.evaluate_linear(c, Origin::Exact))
            .collect();
        state.linear.extend(evs);
        if r.after_batch(state, state.linear.len() as u64, total) {
            return Ok(StageStatus::Interrupted);
        }
    }
    Ok(StageStatus::Done)
}

/// Feasible evaluations in ranking order.
fn ranked(evals: &[Evaluation]) -> Vec<&Evaluation> {
    let mut v: Vec<&Evaluation> = evals.iter().filter(|e| e.feasible()).collect();
    v.sort_by(|a, b| evaluation_order(a, b));
    v
}

/// The feasible design of lowest static PMR (ties: ranking order).
fn best_by_pmr(evals: &[Evaluation]) -> Option<&Evaluation> {
    ranked(evals).into_iter().min_by(|a, b| {
        a.objectives
            .statics
            .static_pmr
            .total_cmp(&b.objectives.statics.static_pmr)
    })
}

/// Stage 4: the QP thickness stage on the best designs by score and on the
/// best design by static PMR.
pub fn smooth(r: &mut Runner, state: &mut SearchState) -> Result<StageStatus, SearchError> {
    let setup = r.setup;
    let spec = &setup.spec;
    if state.smooth_targets.is_none() {
        let mut t: Vec<Candidate> = ranked(&state.linear)
            .iter()
            .take(spec.smooth.top)
            .map(|e| e.candidate.clone())
            .collect();
        if spec.smooth.top > 0 {
            if let Some(b) = best_by_pmr(&state.linear) {
                if !t.contains(&b.candidate) {
                    t.push(b.candidate.clone());
                }
            }
        }
        state.smooth_targets = Some(t);
    }
    let targets = state.smooth_targets.clone().unwrap_or_default();
    let total = targets.len() as u64;
    r.obs.stage_started(Stage::Smooth, total);
    let opts = SmoothOptions {
        lambda_n2_per_mm2: spec.smooth.lambda_n2_per_mm2,
        min_thickness_mm: spec.smooth.min_thickness_mm,
        max_thickness_mm: spec.smooth.max_thickness_mm,
        slope_limit_mm: Some(spec.smooth.slope_limit_mm),
        max_total_height_mm: spec.constraints.max_total_height_mm,
        max_iterations: spec.smooth.max_iterations,
        densification_strain: spec.constraints.max_foam_strain,
        ..SmoothOptions::default()
    };
    while state.smooth.len() < targets.len() {
        let src = &targets[state.smooth.len()];
        let rec = smooth_one(setup, src, &opts);
        if let Some(c) = &rec.result {
            if !state.linear.iter().any(|e| &e.candidate == c) {
                state
                    .linear
                    .push(setup.evaluator.evaluate_linear(c, Origin::Qp));
            }
        }
        state.smooth.push(rec);
        if r.after_batch(state, state.smooth.len() as u64, total) {
            return Ok(StageStatus::Interrupted);
        }
    }
    Ok(StageStatus::Done)
}

/// Stage 5: the nonlinear sweep of the best [`super::SearchSpec::nonlinear_top_k`] by linear score.
///
/// Its units are the stiff seat's sweep (unit 0, the ratios' denominators)
/// and one sweep per target (unit `j + 1`); each is independent of the
/// others, so the batches run in parallel, their size changes no result,
/// and a sweep shard ([`SearchSetup::shard`] on a screened state) runs only
/// the units it owns (`u mod N = I`). The evaluations are assembled from
/// the units once all are done.
pub fn nonlinear(r: &mut Runner, state: &mut SearchState) -> Result<StageStatus, SearchError> {
    let setup = r.setup;
    if state.nonlinear_targets.is_none() {
        let targets: Vec<Candidate> = ranked(&state.linear)
            .iter()
            .take(setup.spec.nonlinear_top_k())
            .map(|e| e.candidate.clone())
            .collect();
        state.sweeps = vec![None; targets.len() + 1];
        state.nonlinear_targets = Some(targets);
    }
    if setup.screen_only {
        return Ok(StageStatus::ScreenDone);
    }
    let targets = state.nonlinear_targets.clone().unwrap_or_default();
    let units: Vec<usize> = (0..state.sweeps.len())
        .filter(|&u| setup.shard.is_none_or(|s| s.owns(u)))
        .collect();
    let total = units.len() as u64;
    r.obs.stage_started(Stage::Nonlinear, total);
    let todo: Vec<usize> = units
        .iter()
        .copied()
        .filter(|&u| state.sweeps[u].is_none())
        .collect();
    let mut done = total - todo.len() as u64;
    for batch in todo.chunks(EVAL_BATCH) {
        let out: Vec<SweepOutcome> = batch
            .par_iter()
            .map(|&u| {
                if u == 0 {
                    setup.evaluator.sweep_stiff()
                } else {
                    setup.evaluator.sweep(&targets[u - 1])
                }
            })
            .collect();
        for (&u, o) in batch.iter().zip(out) {
            state.sweeps[u] = Some(o);
        }
        done += batch.len() as u64;
        if r.after_batch(state, done, total) {
            return Ok(StageStatus::Interrupted);
        }
    }
    if setup.shard.is_some() {
        return Ok(StageStatus::ShardDone);
    }
    let unit = |u: usize| state.sweeps[u].as_ref().expect("every unit is swept");
    let stiff = unit(0).as_stiff();
    let nonlinear: Vec<Evaluation> = targets
        .iter()
        .enumerate()
        .map(|(j, c)| {
            let mut ev = state
                .linear
                .iter()
                .find(|e| &e.candidate == c)
                .cloned()
                .expect("target is in the linear list");
            setup
                .evaluator
                .apply_nonlinear(&mut ev, unit(j + 1), stiff.clone().ok());
            ev
        })
        .collect();
    state.nonlinear_stiff = Some(stiff);
    state.nonlinear = nonlinear;
    let failed = state
        .nonlinear
        .iter()
        .filter(|e| e.fidelity != Fidelity::Nonlinear)
        .count();
    if failed > 0 {
        let why = state
            .nonlinear
            .iter()
            .flat_map(|e| e.notes.iter())
            .find(|t| t.starts_with("nonlinear"))
            .cloned()
            .unwrap_or_default();
        r.obs.note(&format!(
            "nonlinear: {failed} of {} sweeps failed, linear fidelity kept ({why})",
            state.nonlinear.len()
        ));
    }
    Ok(StageStatus::Done)
}

fn smooth_one(setup: &SearchSetup, src: &Candidate, opts: &SmoothOptions) -> SmoothRecord {
    let ev = &setup.evaluator;
    let design = src.to_design("smooth", "", &ev.library);
    match smooth_with_stencil(&ev.occupant, &design, &ev.library, opts, &setup.stencil) {
        Err(e) => SmoothRecord {
            source: src.clone(),
            stop: None,
            iterations: 0,
            accepted_steps: 0,
            pmr_before: None,
            pmr_after: None,
            cv_before: None,
            cv_after: None,
            roughness_before_mm: None,
            roughness_after_mm: None,
            result: None,
            error: Some(e.to_string()),
        },
        Ok(res) => {
            let accepted = res.steps.iter().filter(|s| s.accepted).count();
            let result = if accepted > 0 {
                Candidate::from_design(&res.design, &ev.library)
            } else {
                None
            };
            SmoothRecord {
                source: src.clone(),
                stop: Some(res.stop),
                iterations: res.steps.len(),
                accepted_steps: accepted,
                pmr_before: Some(res.initial.pmr),
                pmr_after: Some(res.final_point.pmr),
                cv_before: Some(res.initial.cv),
                cv_after: Some(res.final_point.cv),
                roughness_before_mm: Some(res.initial.roughness_mm),
                roughness_after_mm: Some(res.final_point.roughness_mm),
                result,
                error: None,
            }
        }
    }
}

fn count_violations(evals: &[Evaluation]) -> BTreeMap<String, u64> {
    let mut m = BTreeMap::new();
    for e in evals {
        for v in &e.violations {
            *m.entry(v.as_str().to_string()).or_insert(0) += 1;
        }
    }
    m
}

/// Builds the result from a finished state (a pure function of it).
///
/// Ranking: the top-K swept nonlinearly, by nonlinear score, then every
/// other feasible design by linear score; within each fidelity the ranks
/// follow the score. If the design of lowest static PMR (the certified
/// optimum) would not be listed, it takes the last row.
pub fn finish(setup: &SearchSetup, state: &SearchState) -> SearchResult {
    let spec = &setup.spec;
    let mut nl: Vec<Evaluation> = state
        .nonlinear
        .iter()
        .filter(|e| e.fidelity == Fidelity::Nonlinear && e.feasible())
        .cloned()
        .collect();
    nl.sort_by(evaluation_order);
    // Every design's final evaluation: nonlinear where swept, linear otherwise.
    let finals: Vec<Evaluation> = state
        .linear
        .iter()
        .map(|e| {
            nl.iter()
                .find(|n| n.candidate == e.candidate)
                .cloned()
                .unwrap_or_else(|| e.clone())
        })
        .collect();
    let mut rows: Vec<Evaluation> = nl.clone();
    rows.extend(
        ranked(&finals)
            .into_iter()
            .filter(|e| e.fidelity != Fidelity::Nonlinear)
            .cloned(),
    );
    rows.truncate(spec.ranking_size);
    if let Some(b) = best_by_pmr(&finals) {
        if !rows.iter().any(|e| e.candidate == b.candidate) && !rows.is_empty() {
            let last = rows.len() - 1;
            rows[last] = b.clone();
        }
    }
    let ranking: Vec<RankedDesign> = rows
        .into_iter()
        .enumerate()
        .map(|(i, e)| RankedDesign {
            rank: i + 1,
            family: setup.family_label(&e.candidate),
            evaluation: e,
        })
        .collect();
    let feasible: Vec<Evaluation> = finals.iter().filter(|e| e.feasible()).cloned().collect();
    let pareto = pareto_front(&feasible)
        .into_iter()
        .map(|p| {
            let e = &feasible[p.index];
            ParetoEntry {
                static_pmr: p.static_pmr,
                resonance_hz: p.resonance_hz,
                peak_force_n_per_ms2: p.peak_force_n_per_ms2,
                fidelity: e.fidelity,
                rank: ranking
                    .iter()
                    .find(|r| r.evaluation.candidate == e.candidate)
                    .map(|r| r.rank),
                family: setup.family_label(&e.candidate),
                candidate: e.candidate.clone(),
            }
        })
        .collect();
    let references = setup
        .references
        .iter()
        .filter(|d| !d.layers.is_empty())
        .filter_map(|d| {
            let c = Candidate::from_design(d, &setup.evaluator.library)?;
            (c.upper_materials.len() == setup.n()).then(|| {
                (
                    d.name.clone(),
                    setup.evaluator.evaluate_linear(&c, Origin::Reference),
                )
            })
        })
        .collect();
    let lib = &setup.evaluator.library;
    let mut representative: Vec<String> = ranking
        .iter()
        .flat_map(|r| r.evaluation.candidate.material_set())
        .filter_map(|m| lib.materials().get(m as usize))
        .filter(|m| m.description.to_lowercase().contains("representative"))
        .map(|m| m.name.clone())
        .collect();
    representative.sort();
    representative.dedup();
    let summary = SearchSummary {
        families: setup.families.len(),
        candidates: state.candidates.as_ref().map_or(0, |c| c.len()),
        static_evaluations: state.statics.len(),
        static_infeasible: state.statics.iter().filter(|e| !e.feasible()).count(),
        static_violations: count_violations(&state.statics),
        linear_evaluations: state.linear.len(),
        nonlinear_attempted: state.nonlinear.len(),
        nonlinear_failed: state
            .nonlinear
            .iter()
            .filter(|e| e.fidelity != Fidelity::Nonlinear)
            .count(),
        stiff: setup.evaluator.stiff,
        stiff_nonlinear: state.nonlinear_stiff.clone().and_then(|r| r.ok()),
        representative_materials: representative,
    };
    let certificate = state
        .certificate
        .clone()
        .expect("the static stage sets the certificate");
    SearchResult {
        name: spec.name.clone(),
        ranking,
        certificate,
        pareto,
        references,
        smooth: state.smooth.clone(),
        summary,
    }
}
