//! The exact static stage: the proven minimum of the static PMR over a
//! family, as a bottleneck problem on the pelvis position (docs/search.md
//! gives the proof).
//!
//! At rest the pelvis is one rigid degree of freedom. At a pelvis drop `Y`
//! column `i` with stack option `o` carries `F_io(Y)`, increasing in `Y` and
//! independent of the other columns (`chain`). At equilibrium
//! `Σ_i F_i = W`, so `PMR = n max_i F_i / W` and minimising PMR is minimising
//! the largest column force `T`:
//!
//! - **threshold test.** A design with `max F ≤ T` satisfying the constraints
//!   exists iff some `Y ≤ Y_max` (the sink limit) admits one option per column
//!   with `F_io(Y) ≤ τ_io = min(T, cap_io)`, obeying the assignment rule, whose
//!   forces sum to at least `W`. Between consecutive *events*
//!   `Y_io = d_io(τ_io)` the admissible options are fixed and the best sum
//!   is non-decreasing in `Y`, so only the events (and `Y_max`) need testing;
//!   at each one a dynamic programme over the columns ([`RuleMachine`]) finds
//!   the largest admissible sum;
//! - **bisection** on `T` between a proven-infeasible and a feasible value
//!   gives the minimum to any tolerance, with its certificate;
//! - **rigorous screening.** The same test run on table brackets (upper
//!   bounds of every force, later events, the rule relaxed) can only pass
//!   more often, so when it fails `T` is proven infeasible without an exact
//!   solve. It prunes families and raises lower bounds cheaply.
//!
//! **What is lazy, and why.** A context of `M` materials has `M` (one layer)
//! or `M²` (two layers) stack options, and tabulating one (13 chains, a
//! strain table per piece) costs milliseconds: at `M = 64` all of them take
//! most of a second per context. Every process of a sharded search, and a
//! merge that narrows a few families, would pay that in full for the few
//! options it touches. So [`ContextChains::build`] computes only what all
//! options share (the force grid, the weight, clearances, thicknesses and
//! the tissue table); an option's chains are tabulated on first use
//! ([`ContextChains::option`], a `OnceLock` per option, called by
//! [`FamilyProblem::new`]), and a piece's strain table, which depends only
//! on its (law, load), is computed on first use and shared by every option
//! that has that piece (the upper piece's by all options with that upper
//! material). The values are the same as those of an eager build; only
//! when they are computed changes. An option is first tabulated as a
//! **head**, the table up to the first grid force at PMR [`HEAD_PMR`]
//! (the top of the exact stage's ordering bracket): the ordering's relaxed
//! tests, which prune most families, read no further
//! ([`FamilyProblem::for_ordering`]); a family that is solved completes its
//! options' tables ([`ContextChains::option`], continuing the head's sums
//! and inversions, so the whole tables are bit for bit those of a whole
//! build). A process that will touch many options tabulates them first, in
//! parallel over options ([`ContextChains::tabulate`]). Tabulation runs sequentially inside the
//! caller's task (never a nested rayon job under a `OnceLock`, which could
//! block on itself); the parallelism is across families.
//!
//! **Surfaces: tables summed from shared parts.** A context of at least
//! [`SUMMED_FROM_COLUMNS`] columns with one thickness per layer (a flat
//! surface) stores no drop table per chain: each is the sum of its
//! column's `D_i + δ_T(F_k)` and its pieces' `L_j ε_j(F_k)`, the latter one
//! table per option for every column ([`super::drops`]; the same entries,
//! bit for bit). At 64 materials on the reference surface that is
//! `608 + 2·4,160` tables instead of 2.5 million, so memory grows with the
//! library as `M²` options rather than `M² × 608` tables; such tables are
//! whole from the start (a head would save nothing).
//!
//! **Hot path.** [`FamilyProblem::may_be_feasible`] is most of an exact
//! stage's time (hundreds of thousands of calls at `M = 64`); it is
//! written for speed, with the reasons in its documentation, and checked
//! bit for bit against the direct evaluation of its definition.

use super::chain::{
    piece_strains, piece_strains_completed, tissue_table, Chain, ForceGrid, StrainTable,
};
use super::drops::{is_valid_base, is_valid_term, DropView};
use super::space::{Candidate, Context, Family, RuleMachine};
use crate::contact::fast_law::{FastLaw, FastTissue};
use crate::contact::{ContactError, ContactSystem};
use crate::materials::{Material, MaterialLibrary};
use crate::occupant::Occupant;
use std::cell::RefCell;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

/// The largest PMR the head tables answer ([`FamilyProblem::for_ordering`]):
/// the top of the exact stage's ordering bracket.
pub const HEAD_PMR: f64 = 2.0;

/// Columns from which a context with one thickness per layer sums its
/// drop tables from shared parts ([`super::drops`]). A strip's 13 columns
/// keep stored tables, whose heads save their time and memory; a
/// surface's hundreds of cells would hold hundreds of copies of each
/// option's terms.
pub const SUMMED_FROM_COLUMNS: usize = 32;

/// Fine intervals of the force grid, on `[0, 3 W/n]` (PMR ≤ 3).
const FINE_INTERVALS: usize = 384;
/// Coarse intervals above it, up to `W`.
const COARSE_INTERVALS: usize = 32;

/// The chains of one context: every (upper, lower) stack option of the
/// allowed materials at every column, each tabulated on first use.
///
/// [`ContextChains::build`] does only the shared part (force grid, weight,
/// clearances, thicknesses, tissue table); an option's chains are
/// tabulated the first time [`ContextChains::option`] asks for them, and
/// the strain table of a piece `(law, load)` the first time any option
/// needs it, then shared by every option with that piece. Both are
/// thread-safe and computed once.
#[derive(Debug, Clone)]
pub struct ContextChains {
    /// The context the chains are for (geometry, layers, base thicknesses).
    pub context: Context,
    /// Allowed library indices; option positions refer to this list.
    pub materials: Vec<u16>,
    /// The column-force grid every table of the context shares \[N\].
    pub grid: ForceGrid,
    /// Weight carried `W` \[N\].
    pub weight_n: f64,
    /// Columns `n`.
    pub n_columns: usize,
    /// Sink limit `Y_max` \[m\].
    pub max_sink_m: f64,
    /// `options[o]`: the chains of option `o` (`pu·M + pl` for two layers,
    /// `pu` for one), one per column, tabulated on first use.
    options: Vec<OnceLock<Vec<Chain>>>,
    /// `heads[o]`: the same chains with the first `head_rows` entries of
    /// their tables only, for the relaxed test of the ordering.
    heads: Vec<OnceLock<Vec<Chain>>>,
    /// Table entries of a head: up to the first grid force at or above
    /// [`HEAD_PMR`].
    head_rows: usize,
    /// What tabulating an option needs.
    inputs: OptionInputs,
}

/// The option-independent inputs of a context's chains.
#[derive(Debug, Clone)]
struct OptionInputs {
    occupant: Occupant,
    /// The library's materials, and their laws (whose addresses key the
    /// piece tables).
    materials: Vec<Arc<Material>>,
    laws: Vec<Arc<FastLaw>>,
    /// Clearances `D_i` \[m\] and piece thicknesses `[layer][column]` \[m\]
    /// (the context fixes both, whatever the materials).
    clearances_m: Vec<f64>,
    thicknesses_m: Vec<Vec<f64>>,
    /// Tissue compression `δ_T(F_k)` \[m\] per column on the grid.
    tissue_m: Vec<Vec<f64>>,
    limits: StaticLimits,
    /// Piece strain tables by (law address, load bits), computed on first use.
    tables: PieceTables,
    /// The parts of summed drop tables ([`super::drops::Drops::Sum`]), when
    /// every column has the same piece thicknesses (a flat surface);
    /// None: every table is stored.
    summed: Option<SummedParts>,
}

/// What a piece's term `L ε(F_k)` depends on: (law address, load bits,
/// thickness bits).
type TermKey = (usize, u64, u64);
/// A piece's term, or None when it may not be summed (a NaN or negative
/// entry: the chain's table is then stored).
type Term = Option<Arc<[f64]>>;

/// The shared parts of a context's summed drop tables: each column's
/// `D_i + δ_T(F_k)` and each piece's `L ε(F_k)` by (law address, load
/// bits, thickness bits), computed on first use.
#[derive(Debug, Clone)]
struct SummedParts {
    base: Vec<Arc<[f64]>>,
    terms: LockedMap<TermKey, Term>,
}

impl SummedParts {
    /// The term `L ε(F_k)` of a piece of thickness `l_m` \[m\] and strain
    /// table `strains`, keyed `key`: from `local` (the option's terms found
    /// so far), else shared, else made now. None: it may not be summed.
    fn term(
        &self,
        key: TermKey,
        strains: &[f64],
        l_m: f64,
        local: &mut Vec<(TermKey, Term)>,
    ) -> Term {
        if let Some((_, t)) = local.iter().find(|(k, _)| *k == key) {
            return t.clone();
        }
        let t = self.terms.get_or_insert_with(key, || {
            let v: Vec<f64> = strains.iter().map(|&e| l_m * e).collect();
            is_valid_term(&v).then(|| Arc::from(v))
        });
        local.push((key, t.clone()));
        t
    }
}

/// A map shared by the threads that tabulate options. The lock is held
/// only to find or insert an entry, never while one is computed.
#[derive(Debug)]
struct LockedMap<K, V>(Mutex<HashMap<K, V>>);

impl<K, V> Default for LockedMap<K, V> {
    fn default() -> Self {
        LockedMap(Mutex::new(HashMap::new()))
    }
}

impl<K: Clone, V: Clone> Clone for LockedMap<K, V> {
    fn clone(&self) -> Self {
        LockedMap(Mutex::new(
            self.0
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .clone(),
        ))
    }
}

impl<K: std::hash::Hash + Eq, V: Clone> LockedMap<K, V> {
    /// The entry of `key`, computed by `make` (outside the lock) if there
    /// is none yet; if another thread inserted one meanwhile, that one.
    fn get_or_insert_with(&self, key: K, make: impl FnOnce() -> V) -> V {
        let lock = || self.0.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(v) = lock().get(&key) {
            return v.clone();
        }
        let v = make();
        lock().entry(key).or_insert(v).clone()
    }
}

/// A piece's strain table `ε((F_k + W)/A)`, shared by every chain with that
/// (law, load), filled on first use: its head (the rows of the head
/// chains) and the whole table (continued from the head if there is one).
type PieceTable = Arc<(OnceLock<StrainTable>, OnceLock<StrainTable>)>;

/// The piece strain tables computed so far, by (law address, load bits).
#[derive(Debug, Default, Clone)]
struct PieceTables(LockedMap<(usize, u64), PieceTable>);

impl PieceTables {
    /// The table of a piece of `law` carrying `load_n` \[N\] above it.
    /// `rows` below the grid's length: at least the first `rows` entries
    /// (the whole table if it exists already).
    fn get(
        &self,
        law: &Arc<FastLaw>,
        load_n: f64,
        area_m2: f64,
        grid: &ForceGrid,
        rows: usize,
    ) -> StrainTable {
        let key = (Arc::as_ptr(law) as usize, load_n.to_bits());
        let cell = self.0.get_or_insert_with(key, PieceTable::default);
        let (head, whole) = &*cell;
        if rows < grid.forces_n.len() {
            if let Some(w) = whole.get() {
                return w.clone();
            }
            return head
                .get_or_init(|| piece_strains(law, load_n, area_m2, grid, rows))
                .clone();
        }
        whole
            .get_or_init(|| match head.get() {
                Some(h) => piece_strains_completed(law, load_n, area_m2, grid, h),
                None => piece_strains(law, load_n, area_m2, grid, rows),
            })
            .clone()
    }
}

/// The static constraints the exact stage honours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticLimits {
    /// Foam strain limit.
    pub max_foam_strain: f64,
    /// Refuse tissue bottoming out.
    pub no_tissue_bottoming: bool,
    /// Sink limit \[mm\].
    pub max_sink_mm: f64,
}

impl StaticLimits {
    /// The static part of a spec's constraints.
    pub fn of(c: &super::spec::ConstraintSpec) -> StaticLimits {
        StaticLimits {
            max_foam_strain: c.max_foam_strain,
            no_tissue_bottoming: c.no_tissue_bottoming,
            max_sink_mm: c.max_sink_mm,
        }
    }
}

impl ContextChains {
    /// The chains of `context` for the `materials` (library indices):
    /// the shared part now, each option's chains on first use.
    pub fn build(
        occupant: &Occupant,
        library: &MaterialLibrary,
        context: &Context,
        materials: &[u16],
        limits: &StaticLimits,
    ) -> Result<ContextChains, ContactError> {
        let n = occupant.n_columns();
        let lib_materials: Vec<Arc<Material>> = library
            .materials()
            .iter()
            .map(|m| Arc::new(m.clone()))
            .collect();
        let laws: Vec<Arc<FastLaw>> = library
            .materials()
            .iter()
            .map(|m| Arc::new(FastLaw::new(&m.law)))
            .collect();
        let mm = materials.len();
        let layers = context.n_layers();
        let n_opt = if layers == 2 { mm * mm } else { mm };
        // Any stack works for the geometry and weight.
        let probe = Candidate::new(context, &vec![materials[0]; n], &vec![materials[0]; n])
            .to_design("chain", "", library);
        let clear = probe.clearances_m(occupant);
        let thick = probe.thicknesses_m(occupant);
        let weight_n = {
            let sys = ContactSystem::new(occupant, &probe, library)?;
            sys.weight_n()
        };
        // What can fail depends on the occupant and the layer count only, so
        // checking one option checks them all ([`ContextChains::option`]).
        ContactSystem::from_parts(
            occupant,
            "chain",
            &clear,
            &thick,
            &vec![vec![materials[0] as usize; n]; layers],
            lib_materials.clone(),
        )?;
        let grid = ForceGrid::new(
            3.0 * weight_n / n as f64,
            FINE_INTERVALS,
            weight_n,
            COARSE_INTERVALS,
        );
        let tissue_m: Vec<Vec<f64>> = (0..n)
            .map(|i| tissue_table(&FastTissue::new(&occupant.tissue_law(i)), &grid))
            .collect();
        // Summed tables when each layer's thickness is one value over many
        // columns: the pieces' terms are then one table per option for
        // every column.
        let uniform = thick
            .iter()
            .all(|layer| layer.iter().all(|t| t.to_bits() == layer[0].to_bits()));
        let summed = if uniform && n >= SUMMED_FROM_COLUMNS {
            let base: Vec<Arc<[f64]>> = (0..n)
                .map(|i| Chain::column_base(clear[i], &tissue_m[i]).into())
                .collect();
            base.iter().all(|b| is_valid_base(b)).then(|| SummedParts {
                base,
                terms: LockedMap::default(),
            })
        } else {
            None
        };
        // Summed tables are whole from the start (a head would save no
        // memory: their parts are per option, not per column).
        let head_top = HEAD_PMR * weight_n / n as f64;
        let head_rows = if summed.is_some() {
            grid.forces_n.len()
        } else {
            (grid.forces_n.partition_point(|&f| f < head_top) + 1).min(grid.forces_n.len())
        };
        Ok(ContextChains {
            context: *context,
            materials: materials.to_vec(),
            grid,
            weight_n,
            n_columns: n,
            max_sink_m: limits.max_sink_mm * 1e-3,
            options: (0..n_opt).map(|_| OnceLock::new()).collect(),
            heads: (0..n_opt).map(|_| OnceLock::new()).collect(),
            head_rows,
            inputs: OptionInputs {
                occupant: occupant.clone(),
                materials: lib_materials,
                laws,
                clearances_m: clear,
                thicknesses_m: thick,
                tissue_m,
                limits: *limits,
                tables: PieceTables::default(),
                summed,
            },
        })
    }

    /// Number of stack options (`M²` for two layers, `M` for one).
    pub fn n_options(&self) -> usize {
        self.options.len()
    }

    /// The chains of option `o`, one per column (tabulated now if this is
    /// their first use; sequentially, so that it may run inside any rayon
    /// task).
    pub fn option(&self, o: usize) -> &[Chain] {
        self.options[o].get_or_init(|| match self.heads[o].get() {
            Some(head) => head
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    let rows = self.grid.forces_n.len();
                    let strains = c
                        .piece_keys()
                        .iter()
                        .map(|(law, load)| {
                            self.inputs.tables.get(
                                law,
                                *load,
                                self.inputs.occupant.column_area_m2(),
                                &self.grid,
                                rows,
                            )
                        })
                        .collect();
                    c.completed(&self.inputs.tissue_m[i], strains)
                })
                .collect(),
            None => self.tabulate_option(o, self.grid.forces_n.len()),
        })
    }

    /// The chains of option `o` with the first [`Self::head_force_n`] part
    /// of their tables only (the whole chains if those exist already).
    /// Most families are pruned by the relaxed tests of the ordering, on
    /// PMR up to [`HEAD_PMR`], which read no further; about 40 % of the
    /// grid, its time and its memory, is then never tabulated.
    pub fn option_head(&self, o: usize) -> &[Chain] {
        if let Some(full) = self.options[o].get() {
            return full;
        }
        if self.inputs.summed.is_some() {
            return self.option(o);
        }
        self.heads[o].get_or_init(|| self.tabulate_option(o, self.head_rows))
    }

    /// The chains of option `o` without keeping them, their heads only
    /// unless `whole`: the stored ones if the option is tabulated that far,
    /// else tabulated now and dropped by the caller. A screen over every
    /// option of a large library ([`super::set_screen`]) reads each once,
    /// and keeping them all would hold `M²` tables.
    pub fn transient_chains(&self, o: usize, whole: bool) -> std::borrow::Cow<'_, [Chain]> {
        if let Some(full) = self.options[o].get() {
            return std::borrow::Cow::Borrowed(full);
        }
        if whole || self.inputs.summed.is_some() {
            return std::borrow::Cow::Owned(self.tabulate_option(o, self.grid.forces_n.len()));
        }
        match self.heads[o].get() {
            Some(h) => std::borrow::Cow::Borrowed(h),
            None => std::borrow::Cow::Owned(self.tabulate_option(o, self.head_rows)),
        }
    }

    /// The largest threshold \[N\] the heads answer: the grid force of
    /// their last entry (at least [`HEAD_PMR`] in PMR).
    pub fn head_force_n(&self) -> f64 {
        self.grid.forces_n[self.head_rows - 1]
    }

    /// Tabulates the options `wanted` (indices for [`Self::option`]) that
    /// are not yet, whole or (`head`) their heads, in parallel over options.
    /// A run that will touch many options calls it first: tabulating them
    /// one family at a time, as the families' tests first need them, keeps
    /// threads waiting on the options their neighbours are tabulating.
    pub fn tabulate(&self, wanted: &[usize], head: bool) {
        use rayon::prelude::*;
        wanted.par_iter().for_each(|&o| {
            if head {
                self.option_head(o);
            } else {
                self.option(o);
            }
        });
    }

    /// Whether option `o` has been tabulated yet.
    pub fn is_tabulated(&self, o: usize) -> bool {
        self.options[o].get().is_some()
    }

    fn tabulate_option(&self, o: usize, rows: usize) -> Vec<Chain> {
        let inp = &self.inputs;
        let (n, mm) = (self.n_columns, self.materials.len());
        let layers = self.context.n_layers();
        let (pu, pl) = if layers == 2 {
            (o / mm, o % mm)
        } else {
            (o, 0)
        };
        let up = vec![self.materials[pu] as usize; n];
        let lo = vec![self.materials[pl] as usize; n];
        let idx: Vec<Vec<usize>> = if layers == 2 { vec![up, lo] } else { vec![up] };
        let sys = ContactSystem::from_parts(
            &inp.occupant,
            "chain",
            &inp.clearances_m,
            &inp.thicknesses_m,
            &idx,
            inp.materials.clone(),
        )
        .expect("ContextChains::build checked what from_parts can refuse (occupant, layer count)");
        let area = inp.occupant.column_area_m2();
        let lim = &inp.limits;
        // The option's piece terms, found once and reused by the columns
        // whose pieces have the same keys (all of them on a flat surface).
        let mut local: Vec<(TermKey, Term)> = Vec::new();
        sys.columns
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let mut ch = Chain::untabulated(
                    c,
                    &inp.laws,
                    c.area_m2,
                    lim.max_foam_strain,
                    lim.no_tissue_bottoming,
                );
                let keys = ch.piece_keys();
                let tables: Vec<StrainTable> = keys
                    .iter()
                    .map(|(law, load)| inp.tables.get(law, *load, area, &self.grid, rows))
                    .collect();
                let terms = inp.summed.as_ref().and_then(|parts| {
                    let terms = keys
                        .iter()
                        .zip(&tables)
                        .zip(ch.piece_thicknesses_m())
                        .map(|(((law, load), e), l)| {
                            let key = (Arc::as_ptr(law) as usize, load.to_bits(), l.to_bits());
                            parts.term(key, e, l, &mut local)
                        })
                        .collect::<Option<Vec<Arc<[f64]>>>>()?;
                    Some((parts.base[i].clone(), terms))
                });
                match terms {
                    Some((base, terms)) if rows == self.grid.forces_n.len() => {
                        ch.tabulate_summed(base, terms, tables, &self.grid, self.weight_n, rows)
                    }
                    _ => ch.tabulate(&inp.tissue_m[i], tables, &self.grid, self.weight_n, rows),
                }
                ch
            })
            .collect()
    }

    /// PMR of a largest column force `t_n` \[N\]: `n T / W`.
    pub fn pmr_of(&self, t_n: f64) -> f64 {
        self.n_columns as f64 * t_n / self.weight_n
    }

    /// Largest column force \[N\] of a PMR.
    pub fn force_of(&self, pmr: f64) -> f64 {
        pmr * self.weight_n / self.n_columns as f64
    }
}

/// One family's threshold problem.
#[derive(Debug, Clone)]
pub struct FamilyProblem<'a> {
    chains: &'a ContextChains,
    /// The chains of each rule option (`[o][i]`), tabulated when the
    /// problem is made.
    option_chains: Vec<&'a [Chain]>,
    /// Library index (upper, lower) per rule option.
    option_materials: Vec<(u16, u16)>,
    /// Per (column, option), `i·no + o`: the first grid index `k` with
    /// `F_k ≥ min(cap_io, W)`, for [`Self::may_be_feasible`].
    cap_index: Vec<usize>,
    /// Per (column, option), `i·no + o`: the table of drops, and its first
    /// drop (the drop at zero force).
    drops: Vec<DropView<'a>>,
    drop0: Vec<f64>,
    machine: RuleMachine,
    /// The largest threshold \[N\] the relaxed test answers (∞; a problem
    /// [`Self::for_ordering`] has head tables only).
    limit_n: f64,
    /// Per (column, option), `i·no + o`: whether the option may be chosen
    /// (empty: every option; [`Self::with_prefix`] fixes columns).
    allowed: Vec<bool>,
}

/// The events of one threshold ([`FamilyProblem::events`]).
struct Events {
    /// Per (column, option) `i·no + o`: `τ_io` \[N\].
    tau: Vec<f64>,
    /// Per (column, option): the drop at which it reaches `τ_io` \[m\]
    /// (−∞: not allowed).
    yhi: Vec<f64>,
    /// The distinct drops below the sink limit, and the limit, ascending \[m\].
    ys: Vec<f64>,
}

/// Scratch of [`FamilyProblem::may_be_feasible`], one per thread, so that
/// the test allocates nothing once warm.
#[derive(Default)]
struct RelaxedScratch {
    /// Per (column, option) `i·no + o`: `τ_io`.
    tau: Vec<f64>,
    /// Per (column, option): `Y⁺_io` (−∞: no admissible force).
    yhi: Vec<f64>,
    /// The events, ascending.
    ys: Vec<f64>,
    /// Per (column, option): the grid index of `τ_io`.
    ktau: Vec<usize>,
    /// Per (column, option): the table drop just below `τ`'s index (−∞ at
    /// index 0); from it on, `F⁺ ≥ τ`.
    ysat: Vec<f64>,
    /// Per (column, option): a partition point of its table at or below
    /// that of the current event.
    at: Vec<usize>,
}

thread_local! {
    static RELAXED_SCRATCH: RefCell<RelaxedScratch> = RefCell::new(RelaxedScratch::default());
}

/// A design found by the threshold test, with its exact equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct FoundDesign {
    /// The design that attains the family's optimum.
    pub candidate: Candidate,
    /// Its rule option per column (indices of the family's [`RuleMachine`]).
    pub options: Vec<usize>,
    /// Its equilibrium drop (sink) \[m\].
    pub sink_m: f64,
    /// Its column forces at equilibrium \[N\].
    pub forces_n: Vec<f64>,
    /// Its largest column force \[N\].
    pub max_force_n: f64,
}

/// What the exact stage proved about one family.
#[derive(Debug, Clone, PartialEq)]
pub enum FamilyOutcome {
    /// The family's minimum lies in `[lower_bound_n, found[0].max_force_n]`.
    Solved {
        /// Proven lower bound of the largest column force \[N\].
        lower_bound_n: f64,
        /// The distinct designs the bisection found, best first (the
        /// first is the family's optimum).
        found: Vec<FoundDesign>,
    },
    /// No design of the family has a largest force below `lower_bound_n` \[N\]
    /// (∞: no feasible design at all).
    Pruned {
        /// Proven lower bound \[N\].
        lower_bound_n: f64,
    },
}

impl FamilyOutcome {
    /// The proven lower bound \[N\].
    pub fn lower_bound_n(&self) -> f64 {
        match self {
            FamilyOutcome::Solved { lower_bound_n, .. }
            | FamilyOutcome::Pruned { lower_bound_n } => *lower_bound_n,
        }
    }
}

impl<'a> FamilyProblem<'a> {
    /// The problem of `family` (its context must be `chains.context`; every
    /// set member must be among `chains.materials`). Tabulates the chains
    /// of the family's options if they are not yet.
    pub fn new(
        chains: &'a ContextChains,
        family: &Family,
        machine: RuleMachine,
    ) -> FamilyProblem<'a> {
        Self::with_chains(chains, family, machine, false)
    }

    /// The problem of `family` on head tables ([`ContextChains::option_head`]),
    /// for the relaxed test only, at thresholds up to
    /// [`ContextChains::head_force_n`]: it reads no further into a table
    /// (the index of `τ` is at most that of the threshold), so it answers
    /// exactly as the problem on whole tables. Beyond that limit it answers
    /// `true` (may be feasible), which is always rigorous; callers ask
    /// within it.
    pub fn for_ordering(
        chains: &'a ContextChains,
        family: &Family,
        machine: RuleMachine,
    ) -> FamilyProblem<'a> {
        Self::with_chains(chains, family, machine, true)
    }

    fn with_chains(
        chains: &'a ContextChains,
        family: &Family,
        machine: RuleMachine,
        head: bool,
    ) -> FamilyProblem<'a> {
        let option_chains: Vec<&'a [Chain]> = Self::stack_options(chains, family, &machine)
            .into_iter()
            .map(|o| {
                if head {
                    chains.option_head(o)
                } else {
                    chains.option(o)
                }
            })
            .collect();
        let option_materials = (0..machine.n_options())
            .map(|o| {
                let (a, b) = machine.option(o);
                if machine.layers == 2 {
                    (family.set[a], family.set[b])
                } else {
                    (family.set[a], family.set[a])
                }
            })
            .collect();
        let (n, no) = (chains.n_columns, machine.n_options());
        let cap_index = (0..n * no)
            .map(|k| option_chains[k % no][k / no].cap_index)
            .collect();
        let drops: Vec<DropView<'a>> = (0..n * no)
            .map(|k| option_chains[k % no][k / no].drops.view())
            .collect();
        let drop0 = drops.iter().map(|d| d.at(0)).collect();
        let limit_n = if head {
            chains.head_force_n()
        } else {
            f64::INFINITY
        };
        FamilyProblem {
            chains,
            option_chains,
            option_materials,
            cap_index,
            drops,
            drop0,
            machine,
            limit_n,
            allowed: Vec::new(),
        }
    }

    /// The same problem over the designs that complete `prefix`: column
    /// `i < prefix.len()` may take rule option `prefix[i]` only, the other
    /// columns any option of the family. Every test then answers for those
    /// designs only (a column with one option is a column whose other
    /// options are never admissible), so the relaxed test's `false` proves
    /// that no design completing the prefix has every force `≤ t_n`, and
    /// the exact test finds one if there is one (the rule is honoured by
    /// the programme as before).
    pub fn with_prefix(mut self, prefix: &[usize]) -> FamilyProblem<'a> {
        let (n, no) = (self.chains.n_columns, self.machine.n_options());
        assert!(prefix.len() <= n, "a prefix longer than the columns");
        self.allowed = (0..n * no)
            .map(|k| prefix.get(k / no).is_none_or(|&o| o == k % no))
            .collect();
        self
    }

    /// Whether option `k = i·no + o` may be chosen.
    #[inline]
    fn allows(&self, k: usize) -> bool {
        self.allowed.is_empty() || self.allowed[k]
    }

    /// The stack options of `chains` (indices for [`ContextChains::option`])
    /// that the problem of `family` uses, by rule option.
    pub fn stack_options(
        chains: &ContextChains,
        family: &Family,
        machine: &RuleMachine,
    ) -> Vec<usize> {
        let mm = chains.materials.len();
        let pos: Vec<usize> = family
            .set
            .iter()
            .map(|m| {
                chains
                    .materials
                    .iter()
                    .position(|x| x == m)
                    .expect("set member is allowed")
            })
            .collect();
        (0..machine.n_options())
            .map(|o| {
                let (a, b) = machine.option(o);
                if machine.layers == 2 {
                    pos[a] * mm + pos[b]
                } else {
                    pos[a]
                }
            })
            .collect()
    }

    #[inline]
    fn chain(&self, o: usize, i: usize) -> &'a Chain {
        &self.option_chains[o][i]
    }

    fn tau(&self, t_n: f64, o: usize, i: usize) -> f64 {
        t_n.min(self.chain(o, i).cap_n).min(self.chains.weight_n)
    }

    /// The events of the threshold `t_n` \[N\]: per (column, option)
    /// `i·no + o`, `τ_io = min(t_n, cap_io, W)` and the drop `drop(chain,
    /// τ_io)` at which the option reaches it (−∞ for an option not allowed
    /// or with `τ < 0`), and the distinct drops below the sink limit with
    /// the limit, ascending.
    fn events(&self, t_n: f64, drop: impl Fn(&Chain, f64) -> f64) -> Events {
        let n = self.chains.n_columns;
        let no = self.machine.n_options();
        let ymax = self.chains.max_sink_m;
        let mut tau = vec![0.0; n * no];
        let mut yhi = vec![f64::NEG_INFINITY; n * no];
        let mut ys = Vec::with_capacity(n * no + 1);
        for i in 0..n {
            for o in 0..no {
                let k = i * no + o;
                let t = self.tau(t_n, o, i);
                tau[k] = t;
                if t >= 0.0 && self.allows(k) {
                    let y = drop(self.chain(o, i), t);
                    yhi[k] = y;
                    if y < ymax {
                        ys.push(y);
                    }
                }
            }
        }
        ys.push(ymax);
        ys.sort_by(|a, b| a.total_cmp(b));
        ys.dedup();
        Events { tau, yhi, ys }
    }

    /// The rigorous relaxed test: false proves that no design of the family
    /// has every column force `≤ t_n` under the constraints.
    ///
    /// With `τ_io = min(t_n, cap_io, W)`, `Y⁺_io` the table's upper bound of
    /// the drop `d_io(τ_io)` and `F⁺_io(y)` its upper bound of the force, the
    /// test passes iff at some event `y` (a `Y⁺_io` below `Y_max`, or
    /// `Y_max`) every column has an option alive (`y ≤ Y⁺_io`) and
    ///
    /// ```text
    /// S(y) = Σ_i max_{o alive at y} min(F⁺_io(y), τ_io) ≥ W.
    /// ```
    ///
    /// Hot (most of an exact stage's time), so written for speed with the
    /// same answer, bit for bit, as evaluating `S` at every event (the test
    /// `relaxed_test_matches_its_definition` checks it against that):
    /// - no allocation (a per-thread scratch);
    /// - one grid search per call: the table index of `τ_io` is
    ///   `min(k(min(t_n, W)), k(min(cap_io, W)))`, the second precomputed
    ///   (the index is monotone in the force);
    /// - the window of events that can pass is cut by two monotone
    ///   envelopes of `S`, found by bisection: `U(y) = Σ_i max_{alive} τ_io`
    ///   (nonincreasing, reads no table) and `G(y) = Σ_i max_{all}
    ///   min(F⁺_io(y), τ_io)` (nondecreasing);
    /// - a term needs no table search when `y ≤ d_io(0)` (it is 0) or `y` is
    ///   at or above the drop just below `τ`'s index (`F⁺ ≥ τ`: it is `τ`);
    ///   otherwise it is below `τ_io`, so it is looked up only if `τ_io`
    ///   exceeds the column's best so far, by galloping from the previous
    ///   event's position rather than a fresh binary search.
    pub fn may_be_feasible(&self, t_n: f64) -> bool {
        debug_assert!(
            t_n <= self.limit_n,
            "a relaxed test at {t_n} N beyond the head tables ({} N)",
            self.limit_n
        );
        if t_n > self.limit_n {
            return true;
        }
        RELAXED_SCRATCH.with(|s| self.may_be_feasible_in(t_n, &mut s.borrow_mut()))
    }

    fn may_be_feasible_in(&self, t_n: f64, s: &mut RelaxedScratch) -> bool {
        let n = self.chains.n_columns;
        let no = self.machine.n_options();
        let forces = self.chains.grid.forces_n.as_slice();
        let ymax = self.chains.max_sink_m;
        let w = self.chains.weight_n;
        let RelaxedScratch {
            tau,
            yhi,
            ys,
            ktau,
            ysat,
            at,
        } = s;
        tau.clear();
        tau.resize(n * no, 0.0);
        yhi.clear();
        yhi.resize(n * no, f64::NEG_INFINITY);
        ktau.clear();
        ktau.resize(n * no, 0);
        ysat.clear();
        ysat.resize(n * no, f64::NEG_INFINITY);
        at.clear();
        at.resize(n * no, 0);
        ys.clear();
        let kt = forces.partition_point(|&f| f < t_n.min(w));
        for i in 0..n {
            for o in 0..no {
                let k = i * no + o;
                let t = self.tau(t_n, o, i);
                tau[k] = t;
                if t >= 0.0 && self.allows(k) {
                    // Chain::drop_upper_bound(t, grid), from the index.
                    let kk = kt.min(self.cap_index[k]);
                    ktau[k] = kk;
                    let d = self.drops[k];
                    if kk > 0 {
                        ysat[k] = d.at(kk - 1);
                    }
                    let y = d.get(kk).unwrap_or(f64::INFINITY);
                    yhi[k] = y;
                    if y < ymax {
                        ys.push(y);
                    }
                }
            }
        }
        ys.push(ymax);
        // Equal under total_cmp means equal bits: an unstable sort gives the same list.
        ys.sort_unstable_by(|a, b| a.total_cmp(b));
        ys.dedup();
        // Column i's best term max_o min(F⁺_io(y), τ_io) over its options
        // (alive at y only, or all): −∞ if there is none. `at[k]` is a
        // partition point of option k's table at or below that of y,
        // advanced in place.
        //
        // The term needs no table when y ≤ d(0) (it is 0) or y ≥ `ysat`
        // (F⁺ ≥ τ: it is τ); otherwise it is the force at y's partition
        // point, below τ, so it cannot raise a best already ≥ τ: those
        // options are looked up last, and only when they could matter.
        let column_best = |i: usize, y: f64, alive_only: bool, at: &mut [usize]| -> f64 {
            let mut best = f64::NEG_INFINITY;
            let mut pending = false;
            for k in i * no..(i + 1) * no {
                if yhi[k] == f64::NEG_INFINITY || (alive_only && y > yhi[k]) {
                    continue;
                }
                if y <= self.drop0[k] {
                    best = best.max(0.0f64.min(tau[k]));
                } else if ysat[k] <= y {
                    best = best.max(tau[k]);
                } else {
                    pending = true;
                }
            }
            if pending {
                for k in i * no..(i + 1) * no {
                    if yhi[k] == f64::NEG_INFINITY || (alive_only && y > yhi[k]) {
                        continue;
                    }
                    if y > self.drop0[k] && y < ysat[k] && tau[k] > best {
                        let p = self.drops[k].prefix(ktau[k]).advance_partition(at[k], y);
                        at[k] = p;
                        best = best.max(forces[p]);
                    }
                }
            }
            best
        };
        // U(y) = Σ_i max over options alive at y of τ ≥ S(y), nonincreasing
        // in y (options only die), so events above the last y with U ≥ W
        // cannot pass. U ≥ W (false if some column has no option alive):
        let end = ys.partition_point(|&y| thresholds_reach(yhi, tau, no, y, w));
        // G(y) = Σ_i max over every option of min(F⁺(y), τ) ≥ S(y),
        // nondecreasing in y (F⁺ is), so events below the first y with
        // G ≥ W cannot pass. G < W (or a column without options):
        let mut scratch_at = std::mem::take(at);
        let g_short = |y: f64, at: &mut [usize]| -> bool {
            at.iter_mut().for_each(|p| *p = 0);
            let mut sum = 0.0;
            for i in 0..n {
                let best = column_best(i, y, false, at);
                if best == f64::NEG_INFINITY {
                    return true;
                }
                sum += best;
            }
            sum < w
        };
        let first = ys[..end].partition_point(|&y| g_short(y, &mut scratch_at));
        // (Both envelopes bound S in floating point too: the same terms,
        // each no smaller, summed in the same order.)
        // S at each event of the window, upwards; an option once dead stays dead.
        scratch_at.iter_mut().for_each(|p| *p = 0);
        let mut found = false;
        'y: for &y in &ys[first..end] {
            let mut sum = 0.0;
            for i in 0..n {
                let best = column_best(i, y, true, &mut scratch_at);
                if best == f64::NEG_INFINITY {
                    continue 'y;
                }
                sum += best;
            }
            if sum >= w {
                found = true;
                break;
            }
        }
        *at = scratch_at;
        found
    }

    /// One member's side of a joint test ([`super::joint`]) at the largest
    /// column force `t_n` \[N\]: the events `y` of [`Self::may_be_feasible`]
    /// (table upper bounds `Y⁺_io` of the drops `d_io(τ_io)` below the sink
    /// limit, and the limit) at which the member alone may pass, each with
    /// its terms `min(F_io(y), τ_io)` \[N\] of the options alive there
    /// (`y ≤ Y⁺_io`; −∞ for the others), with the tables' upper bounds
    /// `F⁺_io(y) ≥ F_io(y)` of the forces (the grid force just above).
    ///
    /// For a design and a drop `y* ≤ d_io(τ_io)` of its options, the least
    /// event `y ≥ y*` keeps them all alive (each `Y⁺_io ≥ d_io ≥ y*` is an
    /// event or beyond the limit) and `min(F_io(y), τ_io) ≥ F_io(y*)`, so
    /// every design with every force `≤ τ` at an equilibrium `y*` is
    /// dominated, term by term, at one of these events (`F⁺ ≥ F` and the
    /// forces increase with the drop). An event is kept
    /// only if the sum of its columns' best terms reaches `W (1 − 10⁻⁹)`.
    pub(crate) fn member_events(&self, t_n: f64) -> super::joint::MemberEvents {
        let n = self.chains.n_columns;
        let no = self.machine.n_options();
        let grid = &self.chains.grid;
        let w = self.chains.weight_n;
        let Events { tau, yhi, ys } = self.events(t_n, |c, t| c.drop_upper_bound(t, grid));
        let mut events = Vec::new();
        let mut at = vec![0usize; n * no];
        let short = w * (1.0 - super::joint::MARGIN);
        for &y in &ys {
            // U(y) = Σ_i max_{alive} τ bounds the sum from above.
            if !thresholds_reach(&yhi, &tau, no, y, short) {
                continue;
            }
            let mut terms = vec![f64::NEG_INFINITY; n * no];
            let mut sum = 0.0;
            for i in 0..n {
                let mut best = f64::NEG_INFINITY;
                for o in 0..no {
                    let k = i * no + o;
                    if yhi[k] >= y {
                        let f = if y <= self.drop0[k] {
                            0.0
                        } else {
                            // Chain::force_upper_bound, galloping from the
                            // previous event's partition point (the events
                            // ascend): the grid force just above `y`.
                            at[k] = self.drops[k].advance_partition(at[k], y);
                            if at[k] < self.drops[k].len() {
                                grid.forces_n[at[k]]
                            } else {
                                f64::INFINITY
                            }
                        };
                        let f = f.min(tau[k]);
                        terms[k] = f;
                        best = best.max(f);
                    }
                }
                sum += best;
            }
            if sum >= short {
                events.push(terms);
            }
        }
        super::joint::MemberEvents {
            n,
            no,
            weight_n: w,
            events,
        }
    }

    /// [`Self::may_be_feasible`] as defined, event by event with fresh
    /// table searches: the oracle of its test.
    #[cfg(test)]
    fn may_be_feasible_reference(&self, t_n: f64) -> bool {
        let n = self.chains.n_columns;
        let no = self.machine.n_options();
        let grid = &self.chains.grid;
        let Events { tau, yhi, ys } = self.events(t_n, |c, t| c.drop_upper_bound(t, grid));
        let w = self.chains.weight_n;
        // S(y) = Σ_i max over options alive at y (y ≤ yhi) of min(F⁺(y), τ)
        // is what must reach W at some event y. Two monotone envelopes
        // bound it and cut the events to a window:
        //   G(y) = Σ_i max over every option of min(F⁺(y), τ) ≥ S(y),
        //          nondecreasing in y (F⁺ is), so events below the first
        //          y with G ≥ W cannot pass;
        //   U(y) = Σ_i max over options alive at y of τ ≥ S(y),
        //          nonincreasing in y (options only die), so events above
        //          the last y with U ≥ W cannot pass.
        let sum_over = |y: f64, alive_only: bool, forces: bool| -> Option<f64> {
            let mut sum = 0.0;
            for i in 0..n {
                let mut best = f64::NEG_INFINITY;
                for o in 0..no {
                    let k = i * no + o;
                    if yhi[k] == f64::NEG_INFINITY || (alive_only && y > yhi[k]) {
                        continue;
                    }
                    let v = if forces {
                        self.chain(o, i).force_upper_bound(y, grid).min(tau[k])
                    } else {
                        tau[k]
                    };
                    best = best.max(v);
                }
                if best == f64::NEG_INFINITY {
                    return None;
                }
                sum += best;
            }
            Some(sum)
        };
        let first = ys.partition_point(|&y| sum_over(y, false, true).is_none_or(|g| g < w));
        let end = ys.partition_point(|&y| sum_over(y, true, false).is_some_and(|u| u >= w));
        for &y in ys.iter().take(end).skip(first) {
            if sum_over(y, true, true).is_some_and(|s| s >= w) {
                return true;
            }
        }
        false
    }

    /// The exact test: a design with every column force `≤ t_n` under the
    /// constraints and the assignment rule, or None if there is none.
    ///
    /// The events are scanned upwards, and at each one the rule-free sum of
    /// the tables' upper bounds over the options alive there,
    /// `R(y) = Σ_i max_{y ≤ Y_io} min(F⁺_io(y), τ_io)`, must reach `W` before
    /// anything finer is tried. Two monotone envelopes of `R` (as in
    /// [`Self::may_be_feasible`]) cut the events to a window first, found by
    /// bisection: `U(y) = Σ_i max_{alive} τ_io` (nonincreasing) and
    /// `G(y) = Σ_i max_{all} min(F⁺_io(y), τ_io)` (nondecreasing); outside
    /// the window `R < W`, so no event there passes, and the answer is the
    /// same, bit for bit, as scanning every event. On a surface of 608
    /// cells an exact test would otherwise read `(n·no)²` table brackets.
    /// Inside the window the brackets are found by galloping from the
    /// previous event's (the events ascend), the same indices as a fresh
    /// search.
    pub fn feasible_design(&self, t_n: f64) -> Option<FoundDesign> {
        let n = self.chains.n_columns;
        let no = self.machine.n_options();
        let grid = &self.chains.grid;
        let forces = grid.forces_n.as_slice();
        let top = grid.top_n();
        let w = self.chains.weight_n;
        let Events { tau, yhi: yev, ys } = self.events(t_n, |c, t| c.drop_at(t));
        // The table bracket of F_io(y): [0, 0] out of contact, [top, ∞)
        // beyond the table, else the grid segment at partition point `p`
        // of the drops, galloped from `at` (at or below it).
        let bracket = |j: usize, y: f64, at: &mut usize| -> (f64, f64) {
            let d = self.drops[j];
            if y <= d.at(0) {
                (0.0, 0.0)
            } else if y >= d.at(d.len() - 1) {
                (top, f64::INFINITY)
            } else {
                let p = d.advance_partition(*at, y);
                *at = p;
                (forces[p - 1], forces[p])
            }
        };
        // U(y) ≥ W (false if some column has no option alive).
        let end = ys.partition_point(|&y| thresholds_reach(&yev, &tau, no, y, w));
        // G(y) < W (or a column without options). Its terms are each at
        // least R's, summed in the same order, so G ≥ R in floating point.
        let g_short = |y: f64| -> bool {
            let mut sum = 0.0;
            for i in 0..n {
                let mut best = f64::NEG_INFINITY;
                for j in i * no..(i + 1) * no {
                    if yev[j] > f64::NEG_INFINITY {
                        best = best.max(bracket(j, y, &mut 0).1.min(tau[j]));
                    }
                }
                if best == f64::NEG_INFINITY {
                    return true;
                }
                sum += best;
            }
            sum < w
        };
        let first = ys[..end].partition_point(|&y| g_short(y));
        let mut at = vec![0usize; n * no];
        let mut val = vec![f64::NEG_INFINITY; n * no];
        let mut lo_val = vec![f64::NEG_INFINITY; n * no];
        'y: for &y in &ys[first..end] {
            // Rigorous brackets of every admissible force from the tables.
            let mut relaxed = 0.0;
            for i in 0..n {
                let mut best = f64::NEG_INFINITY;
                for o in 0..no {
                    let j = i * no + o;
                    if y <= yev[j] {
                        let (lo, hi) = bracket(j, y, &mut at[j]);
                        val[j] = hi.min(tau[j]);
                        lo_val[j] = lo.min(tau[j]);
                        best = best.max(val[j]);
                    } else {
                        val[j] = f64::NEG_INFINITY;
                        lo_val[j] = f64::NEG_INFINITY;
                    }
                }
                if best == f64::NEG_INFINITY {
                    continue 'y;
                }
                relaxed += best;
            }
            if relaxed < w {
                continue;
            }
            // The rule with upper bounds: below W, no choice here can carry the weight.
            match self.best_assignment(&val) {
                Some((sum, _)) if sum >= w => {}
                _ => continue,
            }
            // The rule with lower bounds: at or above W, the choice is feasible as it is.
            if let Some((sum, options)) = self.best_assignment(&lo_val) {
                if sum >= w {
                    return Some(self.equilibrium(&options, y));
                }
            }
            // Between: exact forces.
            for i in 0..n {
                for o in 0..no {
                    let j = i * no + o;
                    if y <= yev[j] {
                        val[j] = self.chain(o, i).force_at(y, grid).min(tau[j]);
                    }
                }
            }
            if let Some((sum, options)) = self.best_assignment(&val) {
                if sum >= w {
                    return Some(self.equilibrium(&options, y));
                }
            }
        }
        None
    }

    /// The dynamic programme: the rule-respecting assignment of largest total
    /// value, `val[i·no + o]` (−∞: not admissible).
    fn best_assignment(&self, val: &[f64]) -> Option<(f64, Vec<usize>)> {
        let m = &self.machine;
        let n = self.chains.n_columns;
        let no = m.n_options();
        let ns = m.n_states();
        let mut dp = vec![f64::NEG_INFINITY; ns];
        let mut back = vec![u32::MAX; n * ns];
        for (o, &v) in val[..no].iter().enumerate() {
            if v > f64::NEG_INFINITY {
                let s = m.start(o);
                if v > dp[s] {
                    dp[s] = v;
                    back[s] = o as u32;
                }
            }
        }
        let mut next = vec![f64::NEG_INFINITY; ns];
        for i in 1..n {
            next.iter_mut().for_each(|x| *x = f64::NEG_INFINITY);
            for (s, &d) in dp.iter().enumerate() {
                if d == f64::NEG_INFINITY {
                    continue;
                }
                for o in 0..no {
                    let v = val[i * no + o];
                    if v == f64::NEG_INFINITY {
                        continue;
                    }
                    if let Some(t) = m.step(s, o) {
                        let x = d + v;
                        if x > next[t] {
                            next[t] = x;
                            back[i * ns + t] = ((s as u32) << 8) | o as u32;
                        }
                    }
                }
            }
            std::mem::swap(&mut dp, &mut next);
        }
        let full = m.full_mask();
        let (mut state, mut best) = (usize::MAX, f64::NEG_INFINITY);
        for (s, &d) in dp.iter().enumerate() {
            if m.mask_of(s) == full && d > best {
                best = d;
                state = s;
            }
        }
        if state == usize::MAX {
            return None;
        }
        let mut options = vec![0usize; n];
        for i in (0..n).rev() {
            let b = back[i * ns + state];
            if i == 0 {
                options[0] = b as usize;
            } else {
                options[i] = (b & 0xff) as usize;
                state = (b >> 8) as usize;
            }
        }
        Some((best, options))
    }

    /// The design of rule options `options` (one per column) and its
    /// equilibrium on the chains, `Σ_i F_io_i(Y*) = W`, constraints aside:
    /// its largest column force is `T = max_i F_i(Y*)`, so its static PMR
    /// is `n T / W` ([`ContextChains::pmr_of`]). The sum reaches `W` at
    /// `Y = max_i d_io_i(W)`, where the column of that drop alone carries `W`.
    pub fn equilibrium_of(&self, options: &[usize]) -> FoundDesign {
        let w = self.chains.weight_n;
        let y_above = options
            .iter()
            .enumerate()
            .map(|(i, &o)| self.chain(o, i).drop_at(w))
            .fold(f64::NEG_INFINITY, f64::max);
        self.equilibrium(options, y_above)
    }

    /// Whether a design on the chains meets the static limits: its sink
    /// within the limit and every column force within its option's cap.
    #[cfg(test)]
    pub(crate) fn meets_limits(&self, d: &FoundDesign) -> bool {
        d.sink_m <= self.chains.max_sink_m
            && d.options
                .iter()
                .zip(&d.forces_n)
                .enumerate()
                .all(|(i, (&o, &f))| f <= self.chain(o, i).cap_n)
    }

    /// Whether the design of rule options `options` has every column force
    /// `≤ t_n` \[N\] at its equilibrium on the chains (constraints aside):
    /// at the least drop `y_T = min_i d_io_i(t_n)` at which a column carries
    /// `t_n` the forces are all `≤ t_n`, and the equilibrium lies at or
    /// below it iff `Σ_i F_io_i(y_T) ≥ W`. One force per column instead of
    /// an equilibrium's tens.
    pub fn max_force_within(&self, options: &[usize], t_n: f64) -> bool {
        let grid = &self.chains.grid;
        let y = options
            .iter()
            .enumerate()
            .map(|(i, &o)| self.chain(o, i).drop_at(t_n))
            .fold(f64::INFINITY, f64::min);
        let sum: f64 = options
            .iter()
            .enumerate()
            .map(|(i, &o)| self.chain(o, i).force_at(y, grid).min(t_n))
            .sum();
        sum >= self.chains.weight_n
    }

    /// The design of rule options `options` (one per column).
    pub fn candidate_of(&self, options: &[usize]) -> Candidate {
        let upper: Vec<u16> = options
            .iter()
            .map(|&o| self.option_materials[o].0)
            .collect();
        let lower: Vec<u16> = options
            .iter()
            .map(|&o| self.option_materials[o].1)
            .collect();
        Candidate::new(&self.chains.context, &upper, &lower)
    }

    /// The design of `options` and its exact equilibrium `Σ F_i(d) = W`,
    /// which lies at or below `y_above` (where the sum is at least `W`).
    fn equilibrium(&self, options: &[usize], y_above: f64) -> FoundDesign {
        let n = self.chains.n_columns;
        let grid = &self.chains.grid;
        let w = self.chains.weight_n;
        let total = |y: f64| {
            (0..n)
                .map(|i| self.chain(options[i], i).force_at(y, grid))
                .sum::<f64>()
        };
        let mut hi = y_above;
        let mut lo = (0..n)
            .map(|i| self.chain(options[i], i).drops.at(0))
            .fold(f64::INFINITY, f64::min);
        let (mut flo, mut fhi) = (total(lo) - w, total(hi) - w);
        // Illinois regula falsi, bracketed.
        let mut side = 0i32;
        for _ in 0..200 {
            if hi - lo <= 1e-15 || fhi == 0.0 {
                break;
            }
            let y = if fhi > flo {
                (lo * fhi - hi * flo) / (fhi - flo)
            } else {
                0.5 * (lo + hi)
            };
            let y = if y > lo && y < hi { y } else { 0.5 * (lo + hi) };
            let r = total(y) - w;
            if r >= 0.0 {
                hi = y;
                fhi = r;
                if side == 1 {
                    flo *= 0.5;
                }
                side = 1;
            } else {
                lo = y;
                flo = r;
                if side == -1 {
                    fhi *= 0.5;
                }
                side = -1;
            }
            if r.abs() <= 1e-12 * w {
                break;
            }
        }
        let forces: Vec<f64> = (0..n)
            .map(|i| self.chain(options[i], i).force_at(hi, grid))
            .collect();
        let max_force_n = forces.iter().cloned().fold(0.0, f64::max);
        FoundDesign {
            candidate: self.candidate_of(options),
            options: options.to_vec(),
            sink_m: hi,
            forces_n: forces,
            max_force_n,
        }
    }

    /// Narrows a bracket `[lo_n, hi_n]` of the family's minimum (`hi_n`
    /// attained by a design) to `tol_n` \[N\] by exact bisection. Returns the
    /// new lower bound and the designs found on the way.
    pub fn narrow(&self, lo: f64, hi: f64, tol_n: f64) -> (f64, Vec<FoundDesign>) {
        self.narrow_below(lo, hi, tol_n, f64::INFINITY)
            .expect("an infinite cap is never passed")
    }

    /// [`Self::narrow`], given up (None) as soon as the lower bound passes
    /// `give_up_n`. The midpoints do not depend on `give_up_n`, so a bracket
    /// narrowed to the end is the same whatever it was.
    fn narrow_below(
        &self,
        mut lo: f64,
        mut hi: f64,
        tol_n: f64,
        give_up_n: f64,
    ) -> Option<(f64, Vec<FoundDesign>)> {
        let mut found: Vec<FoundDesign> = Vec::new();
        while hi - lo > tol_n {
            let mid = 0.5 * (lo + hi);
            match self.feasible_design(mid) {
                Some(f) => {
                    hi = f.max_force_n.min(mid);
                    if !found.iter().any(|g| g.candidate == f.candidate) {
                        found.push(f);
                    }
                }
                None => lo = mid,
            }
            if lo > give_up_n {
                return None;
            }
        }
        Some((lo, found))
    }

    /// The family's minimum of the largest column force, to `tol_n` \[N\],
    /// if it is below `cap_n`; otherwise a proof that it is not.
    ///
    /// The bisection path is canonical: it starts from the family's own
    /// bracket (the mean force `W/n` and the best design under the weakest
    /// threshold `W`), and `cap_n` only stops it early, once the lower
    /// bound has passed the cap. A family solved to the end therefore has
    /// the same record whatever the incumbents were when it was solved —
    /// what makes sharded searches merge exactly (docs/scale-out.md).
    pub fn solve(&self, cap_n: f64, tol_n: f64) -> FamilyOutcome {
        let c = self.chains;
        let w = c.weight_n;
        let cap = cap_n.min(w);
        if !self.may_be_feasible(cap) {
            return FamilyOutcome::Pruned {
                lower_bound_n: cap_or_inf(cap, w, cap_n),
            };
        }
        let Some(first) = self.feasible_design(w) else {
            // No design at all has every force within the weight.
            return FamilyOutcome::Pruned {
                lower_bound_n: f64::INFINITY,
            };
        };
        // PMR ≥ 1: the mean force is a lower bound.
        let mut lo = w / c.n_columns as f64;
        // Raise the lower bound with the cheap rigorous test first.
        let mut ohi = first.max_force_n;
        for _ in 0..12 {
            if ohi - lo <= tol_n {
                break;
            }
            let mid = 0.5 * (lo + ohi);
            if self.may_be_feasible(mid) {
                ohi = mid;
            } else {
                lo = mid;
            }
            if lo > cap {
                return FamilyOutcome::Pruned { lower_bound_n: lo };
            }
        }
        let Some((lo, more)) = self.narrow_below(lo, first.max_force_n, tol_n, cap) else {
            // The family's minimum lies above the cap; its bound is not needed.
            return FamilyOutcome::Pruned { lower_bound_n: cap };
        };
        let mut found = vec![first];
        for f in more {
            if !found.iter().any(|g| g.candidate == f.candidate) {
                found.push(f);
            }
        }
        found.sort_by(|a, b| {
            a.max_force_n
                .total_cmp(&b.max_force_n)
                .then_with(|| a.candidate.cmp(&b.candidate))
        });
        FamilyOutcome::Solved {
            lower_bound_n: lo,
            found,
        }
    }
}

/// The envelope `U(y) = Σ_i max_{o: y ≤ last_io} τ_io` reaches `w`: false
/// when it does not, or when some column has no option with `y ≤ last_io`
/// (`last` and `tau` per (column, option), `i·no + o`; `last_io` is the
/// last position at which the option is admissible, −∞ if none, and `y`
/// is finite). Non-increasing in `y`, since options only stop being
/// admissible; it bounds the relaxed sums of both tests term by term.
fn thresholds_reach(last: &[f64], tau: &[f64], no: usize, y: f64, w: f64) -> bool {
    let mut sum = 0.0;
    for (last, tau) in last.chunks_exact(no).zip(tau.chunks_exact(no)) {
        let mut best = f64::NEG_INFINITY;
        for (&l, &t) in last.iter().zip(tau) {
            if y <= l {
                best = best.max(t);
            }
        }
        if best == f64::NEG_INFINITY {
            return false;
        }
        sum += best;
    }
    sum >= w
}

fn cap_or_inf(cap: f64, weight: f64, asked: f64) -> f64 {
    // A cap at or above the weight proves there is no feasible design at all.
    if cap >= weight && asked >= weight {
        f64::INFINITY
    } else {
        cap
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::statics::solve_static;
    use crate::search::constraints::{self, StaticMeasures};
    use crate::search::space::MaterialSet;
    use crate::search::spec::{AssignmentRule, ConstraintSpec};
    use rayon::prelude::*;

    fn lib3() -> (MaterialLibrary, Vec<u16>) {
        let lib = crate::io::defaults::embedded_library();
        let names = lib.names();
        let ix: Vec<u16> = ["MAT1", "MAT2", "MAT3"]
            .iter()
            .map(|s| names.iter().position(|n| n == s).unwrap() as u16)
            .collect();
        (lib, ix)
    }

    /// Exact static PMR and feasibility of a candidate by the full solver.
    fn exact_pmr(
        occ: &Occupant,
        lib: &MaterialLibrary,
        c: &Candidate,
        spec: &ConstraintSpec,
    ) -> Option<f64> {
        let d = c.to_design("b", "", lib);
        let sys = ContactSystem::new(occ, &d, lib).ok()?;
        let st = solve_static(&sys).ok()?;
        let n = sys.n_columns();
        let strain = st
            .piece_strain
            .iter()
            .flat_map(|s| s.iter().take(sys.n_layers))
            .cloned()
            .fold(0.0, f64::max);
        let tissue = (0..n)
            .filter(|&i| st.column_forces_n[i] > 0.0)
            .map(|i| st.tissue_compression_m[i] / sys.columns[i].tissue.thickness_m)
            .fold(0.0, f64::max);
        let m = StaticMeasures {
            max_foam_strain: strain,
            max_tissue_ratio: tissue,
            sink_mm: -st.x2_m * 1e3,
            max_height_mm: 0.0,
        };
        let mut v = Vec::new();
        (!constraints::check(spec, &m, &mut v)).then(|| st.uniformity().pmr)
    }

    /// Brute force over every design of a family with the full static solver,
    /// against the exact stage.
    fn check_family(
        ctx: Context,
        set: Vec<u16>,
        rule: AssignmentRule,
        zones: usize,
        spec: ConstraintSpec,
        lib: &MaterialLibrary,
    ) {
        let occ = crate::io::defaults::reference_occupant();
        let limits = StaticLimits::of(&spec);
        let chains = ContextChains::build(&occ, lib, &ctx, &set, &limits).unwrap();
        let fam = Family {
            context: ctx,
            set: MaterialSet::new(&set),
        };
        let machine = RuleMachine::new(rule, zones, set.len(), ctx.n_layers());
        let prob = FamilyProblem::new(&chains, &fam, machine);
        let tol = chains.force_of(1e-7);
        let out = prob.solve(f64::INFINITY, tol);
        // Enumerate: every option sequence the machine accepts (depth first).
        let n = occ.n_columns();
        let all = every_sequence(&machine, n);
        assert_eq!(all.len() as f64, machine.count(n));
        let best = all
            .par_iter()
            .filter_map(|opts| {
                let up: Vec<u16> = opts.iter().map(|&o| set[machine.option(o).0]).collect();
                let lo: Vec<u16> = opts.iter().map(|&o| set[machine.option(o).1]).collect();
                let c = Candidate::new(&ctx, &up, &lo);
                exact_pmr(&occ, lib, &c, &spec).map(|p| (p, c))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
        match (out, best) {
            (
                FamilyOutcome::Solved {
                    lower_bound_n,
                    found,
                },
                Some((pmr, _)),
            ) => {
                let found = &found[0];
                let got = exact_pmr(&occ, lib, &found.candidate, &spec)
                    .expect("the found design is feasible");
                assert!(
                    (got - pmr).abs() < 1e-6,
                    "exact stage {got} vs brute force {pmr}"
                );
                assert!(
                    chains.pmr_of(lower_bound_n) <= pmr + 1e-9,
                    "lower bound {} above the optimum {pmr}",
                    chains.pmr_of(lower_bound_n)
                );
                assert!((chains.pmr_of(found.max_force_n) - got).abs() < 1e-6);
            }
            (FamilyOutcome::Pruned { lower_bound_n }, None) => assert!(lower_bound_n.is_infinite()),
            (o, b) => panic!("exact stage {o:?} vs brute force {b:?}"),
        }
    }

    /// The reference occupant, the embedded library, all its materials and
    /// the default static limits.
    fn embedded() -> (Occupant, MaterialLibrary, Vec<u16>, StaticLimits) {
        let lib = crate::io::defaults::embedded_library();
        let all = (0..lib.materials().len() as u16).collect();
        (
            crate::io::defaults::reference_occupant(),
            lib,
            all,
            StaticLimits {
                max_foam_strain: 0.8,
                no_tissue_bottoming: true,
                max_sink_mm: 80.0,
            },
        )
    }

    /// The fast relaxed test against its definition evaluated directly
    /// (every event, fresh table searches), over many thresholds, families,
    /// rules and contexts: the answers must be identical.
    #[test]
    fn relaxed_test_matches_its_definition() {
        let (occ, lib, all, limits) = embedded();
        let contexts = [
            Context {
                shaped: true,
                upper_thickness_um: 40_000,
                lower_thickness_um: Some(40_000),
            },
            Context {
                shaped: false,
                upper_thickness_um: 60_000,
                lower_thickness_um: None,
            },
        ];
        let (mut tested, mut passed) = (0, 0);
        for ctx in contexts {
            let chains = ContextChains::build(&occ, &lib, &ctx, &all, &limits).unwrap();
            // For the ordering's problems on head tables only: chains whose
            // options are never completed.
            let head_chains = ContextChains::build(&occ, &lib, &ctx, &all, &limits).unwrap();
            let sets: Vec<Vec<u16>> = vec![
                vec![0],
                vec![1, 4],
                vec![0, 2, 5],
                vec![3, 6, 7],
                vec![2, 4, 6],
            ];
            for set in sets {
                for (rule, zones) in [(AssignmentRule::PerColumn, 1), (AssignmentRule::Zones, 2)] {
                    let fam = Family {
                        context: ctx,
                        set: MaterialSet::new(&set),
                    };
                    let p = FamilyProblem::new(
                        &chains,
                        &fam,
                        RuleMachine::new(rule, zones, set.len(), ctx.n_layers()),
                    );
                    let ph = FamilyProblem::for_ordering(
                        &head_chains,
                        &fam,
                        RuleMachine::new(rule, zones, set.len(), ctx.n_layers()),
                    );
                    assert!(ph
                        .drops
                        .iter()
                        .all(|d| d.len() < chains.grid.forces_n.len()));
                    for j in 0..=120 {
                        let t = chains.force_of(0.9 + 0.02 * j as f64);
                        assert_eq!(
                            p.may_be_feasible(t),
                            p.may_be_feasible_reference(t),
                            "{ctx:?} {set:?} {rule:?} at PMR {}",
                            chains.pmr_of(t)
                        );
                        if t <= head_chains.head_force_n() {
                            assert_eq!(
                                ph.may_be_feasible(t),
                                p.may_be_feasible_reference(t),
                                "head tables: {ctx:?} {set:?} {rule:?} at PMR {}",
                                chains.pmr_of(t)
                            );
                        }
                        tested += 1;
                        passed += p.may_be_feasible(t) as usize;
                    }
                    assert!(chains.pmr_of(head_chains.head_force_n()) >= HEAD_PMR);
                    for t in [0.0, chains.weight_n, f64::INFINITY, -1.0] {
                        assert_eq!(p.may_be_feasible(t), p.may_be_feasible_reference(t));
                    }
                }
            }
        }
        // Both answers occur, so the comparison covers both sides.
        assert!(passed > 0 && passed < tested, "{passed} of {tested} passed");
    }

    /// A chain's drop table as bits, for bit-for-bit comparisons.
    fn drop_bits(c: &Chain) -> Vec<u64> {
        c.drops.to_vec().iter().map(|d| d.to_bits()).collect()
    }

    /// The chains of the stack `(upper, lower)` (library indices) in
    /// every column of `ctx`, built eagerly from the stack's own contact
    /// system and tables: what lazy and summed tables are checked against.
    fn eager_chains(
        occ: &Occupant,
        lib: &MaterialLibrary,
        ctx: &Context,
        (upper, lower): (u16, u16),
        limits: &StaticLimits,
        grid: &ForceGrid,
    ) -> Vec<Chain> {
        let n = occ.n_columns();
        let c = Candidate::new(ctx, &vec![upper; n], &vec![lower; n]);
        let sys = ContactSystem::new(occ, &c.to_design("eager", "", lib), lib).unwrap();
        let laws: Vec<Arc<FastLaw>> = sys
            .materials
            .iter()
            .map(|m| Arc::new(FastLaw::new(&m.law)))
            .collect();
        sys.columns
            .iter()
            .map(|col| {
                Chain::new(
                    col,
                    &laws,
                    col.area_m2,
                    limits.max_foam_strain,
                    limits.no_tissue_bottoming,
                    grid,
                )
            })
            .collect()
    }

    /// A lazily tabulated option equals the chain built eagerly on its own
    /// ([`Chain::new`], its own piece tables), and touching a family
    /// tabulates only its options.
    #[test]
    fn lazy_chains_equal_eager_ones_and_only_touched_options_are_built() {
        let (occ, lib, all, limits) = embedded();
        let ctx = Context {
            shaped: true,
            upper_thickness_um: 40_000,
            lower_thickness_um: Some(30_000),
        };
        let chains = ContextChains::build(&occ, &lib, &ctx, &all, &limits).unwrap();
        let m = all.len();
        assert_eq!(chains.n_options(), m * m);
        assert!((0..m * m).all(|o| !chains.is_tabulated(o)));
        let fam = Family {
            context: ctx,
            set: MaterialSet::new(&[1, 5]),
        };
        let _p = FamilyProblem::new(
            &chains,
            &fam,
            RuleMachine::new(AssignmentRule::PerColumn, 1, 2, 2),
        );
        let touched: Vec<usize> = (0..m * m).filter(|&o| chains.is_tabulated(o)).collect();
        assert_eq!(touched, vec![m + 1, m + 5, 5 * m + 1, 5 * m + 5]);
        // Option (5, 1) eagerly: the stack's own system and tables.
        let eager_51 = eager_chains(&occ, &lib, &ctx, (5, 1), &limits, &chains.grid);
        for (i, eager) in eager_51.iter().enumerate() {
            let lazy = &chains.option(5 * m + 1)[i];
            assert_eq!(eager.drops, lazy.drops, "column {}", i + 1);
            assert_eq!(eager.cap_n, lazy.cap_n);
        }
        // Head first, then completed (tables and piece tables continued):
        // the same whole tables, bit for bit.
        let fresh = ContextChains::build(&occ, &lib, &ctx, &all, &limits).unwrap();
        let heads: Vec<usize> = fresh
            .option_head(5 * m + 1)
            .iter()
            .map(|c| c.drops.len())
            .collect();
        assert!(
            heads.iter().all(|&r| r < fresh.grid.forces_n.len()),
            "{heads:?}"
        );
        assert!(!fresh.is_tabulated(5 * m + 1));
        for (i, eager) in eager_51.iter().enumerate() {
            let done = &fresh.option(5 * m + 1)[i];
            assert_eq!(drop_bits(eager), drop_bits(done), "column {}", i + 1);
            assert_eq!(eager.cap_index, done.cap_index);
        }
    }

    /// On a flat surface (608 cells) the drop tables are sums of shared
    /// parts; every entry equals the stored table of the stack's own
    /// eager chain, bit for bit, and so do the tests that read them.
    #[test]
    fn summed_surface_tables_equal_stored_ones_bit_for_bit() {
        use crate::search::drops::Drops;
        let (_, lib, all, limits) = embedded();
        let occ = crate::io::defaults::reference_surface().occupant;
        assert!(occ.n_columns() >= SUMMED_FROM_COLUMNS);
        let ctx = Context {
            shaped: false,
            upper_thickness_um: 40_000,
            lower_thickness_um: Some(40_000),
        };
        let chains = ContextChains::build(&occ, &lib, &ctx, &all, &limits).unwrap();
        let m = all.len();
        for (up, lo) in [(5, 1), (2, 2), (0, 7)] {
            let o = up * m + lo;
            let eager_all =
                eager_chains(&occ, &lib, &ctx, (all[up], all[lo]), &limits, &chains.grid);
            let summed = chains.option(o);
            // The heads are the whole tables.
            assert_eq!(chains.option_head(o).len(), summed.len());
            for (i, eager) in eager_all.iter().enumerate() {
                assert!(matches!(eager.drops, Drops::Stored(_)));
                assert!(matches!(summed[i].drops, Drops::Sum { .. }), "cell {i}");
                assert_eq!(
                    drop_bits(eager),
                    drop_bits(&summed[i]),
                    "option ({up}, {lo}), cell {i}"
                );
                assert_eq!(eager.cap_index, summed[i].cap_index);
                for y in [0.0, 0.02, 0.05, 0.08] {
                    assert_eq!(eager.segment(y), summed[i].segment(y));
                    assert_eq!(
                        eager.force_at(y, &chains.grid).to_bits(),
                        summed[i].force_at(y, &chains.grid).to_bits()
                    );
                }
            }
        }
    }

    #[test]
    fn one_layer_two_materials_per_column_matches_brute_force() {
        let (lib, ix) = lib3();
        let ctx = Context {
            shaped: true,
            upper_thickness_um: 40_000,
            lower_thickness_um: None,
        };
        check_family(
            ctx,
            vec![ix[0], ix[1]],
            AssignmentRule::PerColumn,
            1,
            ConstraintSpec::default(),
            &lib,
        );
        let flat = Context {
            shaped: false,
            upper_thickness_um: 60_000,
            lower_thickness_um: None,
        };
        check_family(
            flat,
            vec![ix[0], ix[2]],
            AssignmentRule::PerColumn,
            1,
            ConstraintSpec::default(),
            &lib,
        );
    }

    #[test]
    fn two_layers_two_materials_with_zones_matches_brute_force() {
        let (lib, ix) = lib3();
        let ctx = Context {
            shaped: true,
            upper_thickness_um: 40_000,
            lower_thickness_um: Some(40_000),
        };
        check_family(
            ctx,
            vec![ix[0], ix[1]],
            AssignmentRule::Zones,
            2,
            ConstraintSpec::default(),
            &lib,
        );
        let flat = Context {
            shaped: false,
            upper_thickness_um: 40_000,
            lower_thickness_um: Some(30_000),
        };
        check_family(
            flat,
            vec![ix[1], ix[2]],
            AssignmentRule::Zones,
            3,
            ConstraintSpec {
                max_sink_mm: 60.0,
                ..ConstraintSpec::default()
            },
            &lib,
        );
    }

    /// The problem restricted to a prefix ([`FamilyProblem::with_prefix`])
    /// against brute force over the designs that complete it, and the
    /// chain equilibrium of a design ([`FamilyProblem::equilibrium_of`])
    /// against the full static solver.
    #[test]
    fn prefix_problems_match_brute_force_over_their_completions() {
        let (lib, ix) = lib3();
        let occ = crate::io::defaults::reference_occupant();
        let spec = ConstraintSpec::default();
        let limits = StaticLimits::of(&spec);
        let ctx = Context {
            shaped: true,
            upper_thickness_um: 40_000,
            lower_thickness_um: Some(40_000),
        };
        let set = vec![ix[0], ix[2]];
        let chains = ContextChains::build(&occ, &lib, &ctx, &set, &limits).unwrap();
        let fam = Family {
            context: ctx,
            set: MaterialSet::new(&set),
        };
        let machine = RuleMachine::new(AssignmentRule::Zones, 2, 2, 2);
        let n = occ.n_columns();
        let all = every_sequence(&machine, n);
        let cand = |opts: &[usize]| {
            let up: Vec<u16> = opts.iter().map(|&o| set[machine.option(o).0]).collect();
            let lo: Vec<u16> = opts.iter().map(|&o| set[machine.option(o).1]).collect();
            Candidate::new(&ctx, &up, &lo)
        };
        let pmr: Vec<Option<f64>> = all
            .par_iter()
            .map(|o| exact_pmr(&occ, &lib, &cand(o), &spec))
            .collect();
        let tol = chains.force_of(1e-7);
        // Prefixes of two feasible designs (the first and one from the middle), short to whole.
        let feasible: Vec<&Vec<usize>> = all
            .iter()
            .zip(&pmr)
            .filter(|(_, p)| p.is_some())
            .map(|(o, _)| o)
            .collect();
        for d in [feasible[0], feasible[feasible.len() / 2]] {
            for j in [1, 3, 7, 12, 13] {
                let prefix = &d[..j];
                let brute = all
                    .iter()
                    .zip(&pmr)
                    .filter(|(o, _)| o.starts_with(prefix))
                    .filter_map(|(_, p)| *p)
                    .fold(f64::INFINITY, f64::min);
                let p = FamilyProblem::new(&chains, &fam, machine).with_prefix(prefix);
                match p.solve(f64::INFINITY, tol) {
                    FamilyOutcome::Solved {
                        lower_bound_n,
                        found,
                    } => {
                        let lb = chains.pmr_of(lower_bound_n);
                        assert!(
                            lb <= brute + 1e-9,
                            "prefix {prefix:?}: bound {lb} above {brute}"
                        );
                        assert!(found[0].options.starts_with(prefix), "{prefix:?}");
                        let got = exact_pmr(&occ, &lib, &found[0].candidate, &spec).unwrap();
                        assert!(
                            (got - brute).abs() < 1e-6,
                            "prefix {prefix:?}: {got} vs {brute}"
                        );
                    }
                    FamilyOutcome::Pruned { lower_bound_n } => {
                        assert!(
                            brute.is_infinite() && lower_bound_n.is_infinite(),
                            "{prefix:?}"
                        );
                    }
                }
            }
            let e = FamilyProblem::new(&chains, &fam, machine).equilibrium_of(d);
            let want = exact_pmr(&occ, &lib, &cand(d), &spec).unwrap();
            assert!((chains.pmr_of(e.max_force_n) - want).abs() < 1e-6);
            assert_eq!(&e.options, d);
        }
    }

    /// Every option sequence of `n` columns that `m` accepts and that uses
    /// every material of its set (depth first, in option order).
    fn every_sequence(m: &RuleMachine, n: usize) -> Vec<Vec<usize>> {
        fn walk(
            m: &RuleMachine,
            n: usize,
            state: usize,
            cur: &mut Vec<usize>,
            out: &mut Vec<Vec<usize>>,
        ) {
            if cur.len() == n {
                if m.mask_of(state) == m.full_mask() {
                    out.push(cur.clone());
                }
                return;
            }
            for o in 0..m.n_options() {
                let next = if cur.is_empty() {
                    Some(m.start(o))
                } else {
                    m.step(state, o)
                };
                if let Some(t) = next {
                    cur.push(o);
                    walk(m, n, t, cur, out);
                    cur.pop();
                }
            }
        }
        let mut all = Vec::new();
        walk(m, n, 0, &mut Vec::new(), &mut all);
        all
    }
}
