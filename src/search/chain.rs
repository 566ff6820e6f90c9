//! One column's stack at rest: tissue over its foam pieces, as a function of
//! the pelvis position alone.
//!
//! At static equilibrium every element of a column carries the same contact
//! force `F` plus the weight of the pieces above it, so the pelvis drop at
//! which the column carries `F` is explicit (docs/model.md §2.3 at rest):
//!
//! ```text
//! d(F) = D_i + δ_T(F) + Σ_j L_j ε_j((F + W_j)/A)        [m]
//! ```
//!
//! with `D_i` the clearance, `δ_T` the tissue compression (closed form,
//! eq. 2), `L_j` the piece thickness, `W_j` the weight of piece `j` and the
//! pieces above it \[N\], `A` the column area and `ε_j(σ)` the inverse of the
//! foam law. `d` increases strictly with `F`, so the column force at a pelvis
//! drop `Y` is its inverse `F(Y)` (0 while `Y ≤ D_i`).
//!
//! [`Chain`] evaluates `d(F)` exactly and inverts it by a bracketed,
//! safeguarded Newton iteration; the bracket comes from a table of exact
//! values `d(F_k)` on a fixed force grid, which also gives rigorous bounds:
//! for `d(F_k) ≤ Y < d(F_{k+1})`, `F_k ≤ F(Y) < F_{k+1}` (monotonicity).
//! Constraints become a force cap per chain: the foam strain limit
//! `ε_j ≤ ε_max ⇔ F ≤ A σ_j(ε_max) − W_j`, and tissue bottoming
//! `δ_T/T⁰ < 0.95 ⇔ F < F_k(0.95 T⁰)`, both monotone in `F`.

pub use super::drops::Drops;
use crate::contact::fast_law::{FastLaw, FastTissue};
use crate::contact::Column;
use crate::materials::law::inversion_settings;
use crate::numerics::root::newton_bracketed;
use crate::occupant::tissue::TISSUE_LINEAR_FROM;
use crate::occupant::GRAVITY;
use std::sync::Arc;

/// The shared force grid of a set of chains \[N\]: fine up to `fine_top_n`,
/// coarse above it, up to `top_n`.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceGrid {
    /// Grid forces `F_k` \[N\], strictly increasing from 0.
    pub forces_n: Vec<f64>,
}

impl ForceGrid {
    /// `fine` uniform intervals on `[0, fine_top_n]`, then `coarse` uniform
    /// intervals on `[fine_top_n, top_n]`.
    pub fn new(fine_top_n: f64, fine: usize, top_n: f64, coarse: usize) -> ForceGrid {
        let mut f: Vec<f64> = (0..=fine)
            .map(|k| fine_top_n * k as f64 / fine as f64)
            .collect();
        if top_n > fine_top_n {
            f.extend(
                (1..=coarse).map(|k| fine_top_n + (top_n - fine_top_n) * k as f64 / coarse as f64),
            );
        }
        ForceGrid { forces_n: f }
    }

    /// Largest force of the grid \[N\].
    pub fn top_n(&self) -> f64 {
        *self.forces_n.last().expect("grid is not empty")
    }
}

/// One foam piece of a chain.
#[derive(Debug, Clone)]
struct ChainPiece {
    law: Arc<FastLaw>,
    thickness_m: f64,
    /// Weight of this piece and the pieces above it `W_j` \[N\].
    load_n: f64,
}

/// A piece's strains `ε((F_k + W)/A)` on a [`ForceGrid`], shared by every
/// chain with that (law, load).
pub type StrainTable = Arc<[f64]>;

/// A column stack: its exact drop–force relation, its force cap and the
/// table of exact drops on a [`ForceGrid`].
///
/// The laws are the library's in specialised form
/// ([`crate::contact::fast_law`], agreeing to 1e-13 relative), as in the
/// full static solver that re-solves the candidates.
#[derive(Debug, Clone)]
pub struct Chain {
    clearance_m: f64,
    tissue: FastTissue,
    pieces: Vec<ChainPiece>,
    area_m2: f64,
    /// Largest force the constraints allow \[N\] (∞ when unconstrained).
    pub cap_n: f64,
    /// Exact drops `d(F_k)` \[m\] on the grid, stored or summed from
    /// shared parts ([`Drops`]).
    pub drops: Drops,
    /// The first grid index `k` with `F_k ≥ min(cap_n, W)` (set with the
    /// table, for the relaxed test).
    pub cap_index: usize,
    /// Each piece's strain table (top first), which brackets its strain
    /// between two grid forces.
    strains: Vec<StrainTable>,
}

/// Relative tolerance of the inversion `F(Y)`.
const FORCE_TOL: f64 = 1e-13;

impl Chain {
    /// The chain of `column` (pieces top first, laws from `laws`), with its
    /// cap for foam strain `max_foam_strain` and, if `no_bottoming`, the
    /// tissue limit, tabulated on `grid`.
    pub fn new(
        column: &Column,
        laws: &[Arc<FastLaw>],
        area_m2: f64,
        max_foam_strain: f64,
        no_bottoming: bool,
        grid: &ForceGrid,
    ) -> Chain {
        let mut c = Chain::untabulated(column, laws, area_m2, max_foam_strain, no_bottoming);
        let tissue = tissue_table(&c.tissue, grid);
        let strains: Vec<StrainTable> = c
            .pieces
            .iter()
            .map(|p| piece_strains(&p.law, p.load_n, area_m2, grid, grid.forces_n.len()))
            .collect();
        c.tabulate(&tissue, strains, grid, grid.top_n(), grid.forces_n.len());
        c
    }

    /// The chain without its table; [`Self::tabulate`] completes it.
    pub fn untabulated(
        column: &Column,
        laws: &[Arc<FastLaw>],
        area_m2: f64,
        max_foam_strain: f64,
        no_bottoming: bool,
    ) -> Chain {
        let mut acc = 0.0;
        let pieces: Vec<ChainPiece> = column
            .pieces()
            .iter()
            .map(|p| {
                acc += p.mass_kg * GRAVITY;
                ChainPiece {
                    law: laws[p.material].clone(),
                    thickness_m: p.thickness_m,
                    load_n: acc,
                }
            })
            .collect();
        let mut cap = f64::INFINITY;
        for p in &pieces {
            cap = cap.min(area_m2 * p.law.stress_and_tangent(max_foam_strain).0 - p.load_n);
        }
        if no_bottoming {
            let t = &column.tissue;
            cap = cap.min(t.force_and_tangent(TISSUE_LINEAR_FROM * t.thickness_m).0);
        }
        Chain {
            clearance_m: column.clearance_m,
            tissue: FastTissue::new(&column.tissue),
            pieces,
            area_m2,
            cap_n: cap,
            drops: Drops::default(),
            cap_index: 0,
            strains: Vec::new(),
        }
    }

    /// `(law, load W_j [N])` of each piece, top first: what its strain table depends on.
    pub fn piece_keys(&self) -> Vec<(Arc<FastLaw>, f64)> {
        self.pieces
            .iter()
            .map(|p| (p.law.clone(), p.load_n))
            .collect()
    }

    /// Fills the first `rows` entries of the table (all: the grid's length)
    /// from the tissue compressions `δ_T(F_k)` \[m\] ([`tissue_table`]) and
    /// each piece's strains `ε_j((F_k + W_j)/A)` on the grid
    /// ([`piece_strains`]): `d(F_k) = D_i + δ_T(F_k) + Σ_j L_j ε_j`, kept
    /// non-decreasing, and the cap's grid index for the weight `weight_n`
    /// \[N\]. Written as whole-row passes, which vectorise: every chain of a
    /// search is tabulated (hundreds of megabytes at 64 materials), and this
    /// loop was a tenth of a family shard's time. A partial table serves
    /// only the relaxed test up to its last force
    /// ([`crate::search::bottleneck::FamilyProblem::for_ordering`]);
    /// [`Self::completed`] fills the rest.
    pub fn tabulate(
        &mut self,
        tissue_m: &[f64],
        strains: Vec<StrainTable>,
        grid: &ForceGrid,
        weight_n: f64,
        rows: usize,
    ) {
        let d = self.drops_of(
            tissue_m,
            &strains,
            0..rows.min(tissue_m.len()),
            f64::NEG_INFINITY,
        );
        self.set_table(Drops::Stored(d), strains, grid, weight_n);
    }

    /// Completes the chain with a summed table ([`Drops::Sum`]) of `rows`
    /// entries: `base` its column's `D_i + δ_T(F_k)`, `terms` its pieces'
    /// `L_j ε_j(F_k)` (each the piece's thickness times its strain table
    /// in `strains`), each shared with other chains. Every entry equals
    /// the one [`Self::tabulate`] would store, bit for bit (docs in
    /// [`Drops`]).
    pub fn tabulate_summed(
        &mut self,
        base: Arc<[f64]>,
        terms: Vec<Arc<[f64]>>,
        strains: Vec<StrainTable>,
        grid: &ForceGrid,
        weight_n: f64,
        rows: usize,
    ) {
        self.set_table(Drops::sum(base, terms, rows), strains, grid, weight_n);
    }

    /// Sets the table, its pieces' strain tables and the cap's grid index
    /// for the weight `weight_n` \[N\].
    fn set_table(
        &mut self,
        drops: Drops,
        strains: Vec<StrainTable>,
        grid: &ForceGrid,
        weight_n: f64,
    ) {
        self.drops = drops;
        self.strains = strains;
        self.cap_index = grid
            .forces_n
            .partition_point(|&x| x < self.cap_n.min(weight_n));
    }

    /// The column part of a summed table, `D_i + δ_T(F_k)` \[m\] for
    /// `tissue_m` the tissue compressions ([`tissue_table`]).
    pub fn column_base(clearance_m: f64, tissue_m: &[f64]) -> Vec<f64> {
        tissue_m.iter().map(|&t| clearance_m + t).collect()
    }

    /// Each piece's thickness `L_j` \[m\], top first: with its law and
    /// load, what its term `L_j ε_j(F_k)` of a summed table depends on.
    pub fn piece_thicknesses_m(&self) -> Vec<f64> {
        self.pieces.iter().map(|p| p.thickness_m).collect()
    }

    /// This chain with its table filled to the whole grid (`tissue_m` as
    /// for [`Self::tabulate`], `strains` its pieces' whole strain tables):
    /// the same values, bit for bit, as tabulating it whole (the same sums
    /// in the same order, the running maximum carried on).
    pub fn completed(&self, tissue_m: &[f64], strains: Vec<StrainTable>) -> Chain {
        let mut c = self.clone();
        let Drops::Stored(mut d) = std::mem::take(&mut c.drops) else {
            panic!("a summed table is made whole, never completed");
        };
        let prev = d.last().copied().unwrap_or(f64::NEG_INFINITY);
        let rest = c.drops_of(tissue_m, &strains, d.len()..tissue_m.len(), prev);
        d.extend(rest);
        c.drops = Drops::Stored(d);
        c.strains = strains;
        c
    }

    /// The drops of grid entries `range`, `D_i + δ_T(F_k) + Σ_j L_j ε_j`,
    /// kept non-decreasing from `prev` (the drop before the range).
    fn drops_of(
        &self,
        tissue_m: &[f64],
        strains: &[StrainTable],
        range: std::ops::Range<usize>,
        mut prev: f64,
    ) -> Vec<f64> {
        let mut d: Vec<f64> = tissue_m[range.clone()]
            .iter()
            .map(|&t| self.clearance_m + t)
            .collect();
        for (p, e) in self.pieces.iter().zip(strains) {
            let l = p.thickness_m;
            for (x, &e) in d.iter_mut().zip(&e[range.clone()]) {
                *x += l * e;
            }
        }
        // `max(x, prev)` (a NaN becomes `prev`), branching on the rare case.
        for x in d.iter_mut() {
            if (*x)
                .partial_cmp(&prev)
                .is_none_or(std::cmp::Ordering::is_lt)
            {
                *x = prev;
            }
            prev = *x;
        }
        d
    }

    /// The exact drop `d(F)` \[m\] at which the column carries `force_n` \[N\].
    pub fn drop_at(&self, force_n: f64) -> f64 {
        let mut d = self.clearance_m + self.tissue.compression_and_tangent(force_n).0;
        for p in &self.pieces {
            d += p.thickness_m * strain(&p.law, (force_n + p.load_n) / self.area_m2, 0.0, 0.0).0;
        }
        d
    }

    /// `d(F)` \[m\] and `dd/dF` \[m/N\] for a force of grid segment `k`
    /// (`F_k ≤ F ≤ F_{k+1}`), each piece's strain solved from the bracket
    /// its table gives there.
    fn drop_and_compliance(&self, force_n: f64, k: usize, grid: &ForceGrid) -> (f64, f64) {
        let (dt, kt) = self.tissue.compression_and_tangent(force_n);
        let mut d = self.clearance_m + dt;
        let mut c = if kt > 0.0 { 1.0 / kt } else { 0.0 };
        let (f0, f1) = (grid.forces_n[k], grid.forces_n[k + 1]);
        let w = if f1 > f0 {
            ((force_n - f0) / (f1 - f0)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        for (p, t) in self.pieces.iter().zip(&self.strains) {
            let (e0, e1) = (t[k], t[k + 1]);
            let guess = if e1.is_finite() {
                e0 + w * (e1 - e0)
            } else {
                e0
            };
            let (e, ds) = strain(&p.law, (force_n + p.load_n) / self.area_m2, e0, guess);
            d += p.thickness_m * e;
            if ds > 0.0 {
                c += p.thickness_m / (self.area_m2 * ds);
            }
        }
        (d, c)
    }

    /// Bracket of the grid: `F(Y) ∈ [grid[k], grid[k+1])` for the returned
    /// `k`; None when `Y` lies beyond the table's last drop (`F(Y) ≥ top`).
    /// `Some(None)` when the column is out of contact (`F(Y) = 0`).
    #[inline]
    pub fn segment(&self, y_m: f64) -> Option<Option<usize>> {
        let d = self.drops.view();
        if y_m <= d.at(0) {
            return Some(None);
        }
        if y_m >= d.at(d.len() - 1) {
            return None;
        }
        let k = d.partition_point(y_m) - 1;
        Some(Some(k))
    }

    /// Rigorous upper bound of `F(Y)` \[N\] from the table (∞ beyond it).
    #[inline]
    pub fn force_upper_bound(&self, y_m: f64, grid: &ForceGrid) -> f64 {
        match self.segment(y_m) {
            Some(None) => 0.0,
            Some(Some(k)) => grid.forces_n[k + 1],
            None => f64::INFINITY,
        }
    }

    /// Rigorous upper bound of the drop `d(τ)` \[m\] from the table: the drop
    /// at the first grid force `≥ τ` (∞ beyond the grid).
    #[inline]
    pub fn drop_upper_bound(&self, force_n: f64, grid: &ForceGrid) -> f64 {
        let k = grid.forces_n.partition_point(|&f| f < force_n);
        self.drops.get(k).unwrap_or(f64::INFINITY)
    }

    /// The exact force `F(Y)` \[N\] at pelvis drop `y_m` \[m\]; ∞ when it
    /// exceeds the grid's top (no threshold of interest reaches it).
    pub fn force_at(&self, y_m: f64, grid: &ForceGrid) -> f64 {
        let k = match self.segment(y_m) {
            Some(None) => return 0.0,
            Some(Some(k)) => k,
            None => return f64::INFINITY,
        };
        let (mut lo, mut hi) = (grid.forces_n[k], grid.forces_n[k + 1]);
        let (dlo, dhi) = (self.drops.at(k), self.drops.at(k + 1));
        let mut f = if dhi > dlo {
            lo + (hi - lo) * (y_m - dlo) / (dhi - dlo)
        } else {
            lo
        };
        for _ in 0..60 {
            let (d, c) = self.drop_and_compliance(f, k, grid);
            let r = d - y_m;
            if r > 0.0 {
                hi = f;
            } else {
                lo = f;
            }
            let mut next = if c > 0.0 { f - r / c } else { f64::NAN };
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            let done =
                (next - f).abs() <= FORCE_TOL * (1.0 + f) || hi - lo <= FORCE_TOL * (1.0 + f);
            f = next;
            if done {
                return f;
            }
        }
        // The bracket has shrunk by 2^-60 at least: F is known to far better than any tolerance used.
        f
    }
}

/// The tissue compressions `δ_T(F_k)` \[m\] of a column on the grid.
pub fn tissue_table(tissue: &FastTissue, grid: &ForceGrid) -> Vec<f64> {
    grid.forces_n
        .iter()
        .map(|&f| tissue.compression_and_tangent(f).0)
        .collect()
}

/// A piece's strains `ε((F_k + W)/A)` on the first `rows` grid forces
/// (exact inversions of its law).
///
/// The grid stresses increase, so each inversion is bracketed from below
/// by the previous strain (as
/// [`crate::materials::StressStrainLaw::strain_at_from`]) and starts from
/// the previous point's tangent step, `ε_{k−1} + (σ_k − σ_{k−1})/σ'(ε_{k−1})`
/// (one law evaluation fewer than starting at `ε_{k−1}`).
pub fn piece_strains(
    law: &FastLaw,
    load_n: f64,
    area_m2: f64,
    grid: &ForceGrid,
    rows: usize,
) -> StrainTable {
    let mut out = Vec::with_capacity(rows);
    strains_onwards(law, load_n, area_m2, grid, (0.0, 0.0, 0.0), rows, &mut out);
    out.into()
}

/// A piece's first strains `head` ([`piece_strains`]) continued to the
/// whole grid: the same values, bit for bit, as [`piece_strains`] on the
/// whole grid (the inversion's state is recovered from the last finite entry).
pub fn piece_strains_completed(
    law: &FastLaw,
    load_n: f64,
    area_m2: f64,
    grid: &ForceGrid,
    head: &[f64],
) -> StrainTable {
    let state = match head.iter().rposition(|e| e.is_finite()) {
        Some(j) => {
            let stress = (grid.forces_n[j] + load_n) / area_m2;
            (head[j], stress, strain_state_tangent(law, head[j], stress))
        }
        None => (0.0, 0.0, 0.0),
    };
    let mut out = Vec::with_capacity(grid.forces_n.len());
    out.extend_from_slice(head);
    strains_onwards(
        law,
        load_n,
        area_m2,
        grid,
        state,
        grid.forces_n.len(),
        &mut out,
    );
    out.into()
}

/// The tangent [`strain`] returns with the strain `e` solved at `stress_pa`.
fn strain_state_tangent(law: &FastLaw, e: f64, stress_pa: f64) -> f64 {
    if stress_pa <= 0.0 {
        law.stress_and_tangent(0.0).1
    } else {
        law.stress_and_tangent(e).1
    }
}

/// Appends the strains of grid entries `out.len()..rows` to `out`, from
/// the inversion state `(ε, σ, σ')` of the last finite entry.
fn strains_onwards(
    law: &FastLaw,
    load_n: f64,
    area_m2: f64,
    grid: &ForceGrid,
    state: (f64, f64, f64),
    rows: usize,
    out: &mut Vec<f64>,
) {
    let (mut prev, mut prev_stress, mut prev_ds) = state;
    let start = out.len();
    for &f in &grid.forces_n[start..rows.max(start)] {
        let stress = (f + load_n) / area_m2;
        let step = (stress - prev_stress) / prev_ds;
        let guess = if prev > 0.0 && step.is_finite() && step >= 0.0 {
            prev + step
        } else {
            prev
        };
        let (e, ds) = strain(law, stress, prev, guess);
        if e.is_finite() {
            (prev, prev_stress, prev_ds) = (e, stress, ds);
        }
        out.push(e);
    }
}

/// `ε(σ)`: the bracketed Newton of
/// [`crate::materials::StressStrainLaw::strain_at_from`] (its settings,
/// [`inversion_settings`]) from `guess ≥ below`, for a stress known to need
/// at least the strain `below` (0: the cold start at 0.25), with the
/// tangent `dσ/dε` \[Pa\] there. A stress the law cannot reach counts as an
/// infinite strain (an infinite drop: that force is never carried).
#[inline]
fn strain(law: &FastLaw, stress_pa: f64, below: f64, guess: f64) -> (f64, f64) {
    if stress_pa <= 0.0 {
        return (0.0, law.stress_and_tangent(0.0).1);
    }
    let f = |e: f64| {
        let (s, ds) = law.stress_and_tangent(e);
        (s - stress_pa, ds)
    };
    let x0 = if guess > 0.0 { guess } else { 0.25 };
    let r = newton_bracketed(
        f,
        x0,
        below.max(0.0),
        f64::INFINITY,
        &inversion_settings(stress_pa),
    );
    if r.converged() {
        (r.x, r.df)
    } else {
        (f64::INFINITY, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::statics::solve_static;
    use crate::contact::ContactSystem;
    use crate::io::defaults::reference_design;

    #[test]
    fn warm_started_tables_equal_cold_inversions_to_the_law_tolerance() {
        let lib = crate::io::defaults::embedded_library();
        let grid = ForceGrid::new(40.0, 384, 600.0, 32);
        for m in lib.materials() {
            let law = FastLaw::new(&m.law);
            let t = piece_strains(&law, 0.3, 2.5e-3, &grid, grid.forces_n.len());
            // A head continued equals the whole table, bit for bit.
            for rows in [0, 1, 100, 257, grid.forces_n.len()] {
                let head = piece_strains(&law, 0.3, 2.5e-3, &grid, rows);
                let whole = piece_strains_completed(&law, 0.3, 2.5e-3, &grid, &head);
                assert_eq!(
                    whole.iter().map(|e| e.to_bits()).collect::<Vec<_>>(),
                    t.iter().map(|e| e.to_bits()).collect::<Vec<_>>(),
                    "{}: {rows}",
                    m.name
                );
            }
            for (k, &f) in grid.forces_n.iter().enumerate() {
                let stress = (f + 0.3) / 2.5e-3;
                // The library's own law, inverted from its cold start.
                let cold = m.law.strain_at(stress).unwrap();
                // Both solve σ(ε) = stress to 1e-12 relative (the specialised
                // law agrees with the library's to 1e-13); the strains then
                // agree to that over the law's slope.
                assert!(
                    (t[k] - cold).abs() <= 1e-9 * cold.max(1e-6),
                    "{}: grid {k}: {} vs {cold}",
                    m.name,
                    t[k]
                );
                assert!(
                    (m.law.stress(t[k]) - stress).abs() <= 1.2e-12 * stress.max(1.0),
                    "{}: grid {k}",
                    m.name
                );
            }
        }
    }

    #[test]
    fn chains_reproduce_the_exact_static_solution() {
        let occ = crate::io::defaults::reference_occupant();
        let lib = crate::io::defaults::embedded_library();
        for name in ["shaped-3mat", "flat-2mat", "flat-homogeneous"] {
            let d = reference_design(name).unwrap();
            let sys = ContactSystem::new(&occ, &d, &lib).unwrap();
            let st = solve_static(&sys).unwrap();
            let laws: Vec<Arc<FastLaw>> = sys
                .materials
                .iter()
                .map(|m| Arc::new(FastLaw::new(&m.law)))
                .collect();
            let grid = ForceGrid::new(40.0, 200, sys.weight_n(), 20);
            let y = -st.x2_m;
            let mut total = 0.0;
            for (i, col) in sys.columns.iter().enumerate() {
                let ch = Chain::new(col, &laws, col.area_m2, 0.8, true, &grid);
                let f = ch.force_at(y, &grid);
                assert!(
                    (f - st.column_forces_n[i]).abs() < 1e-8 * (1.0 + f),
                    "{name} column {}: {f} vs {}",
                    i + 1,
                    st.column_forces_n[i]
                );
                assert!(ch.force_upper_bound(y, &grid) >= f);
                total += f;
            }
            // Conservation: the columns carry the weight.
            assert!((total - sys.weight_n()).abs() < 1e-7 * sys.weight_n());
        }
    }
}
