//! The harmonic-balance residual of docs/model.md §2.3 with its Jacobian, and the
//! structured linear solve.
//!
//! In seat-relative coordinates `y = x − x_s` (as the time integrator,
//! `docs/integrator.md`) every degree of freedom `k` with mass `m_k` obeys
//! `m_k ÿ_k + m_k (g + ẍ_s) − f_k(y, ẏ) = 0` with `ẍ_s = a sin τ`, `τ = ωt`.
//! Its Fourier coefficients `X_k` (layout of [`super::fourier`]) solve
//!
//! ```text
//! R_k = −ω² h² m_k X_k,h + m_k g e_c0 + m_k a e_b1 − F̂_k(X, ω) = 0,
//! ```
//!
//! the body spring `K_b, C_b` exactly in the frequency domain, the push-only
//! elements by AFT: `δ(τ_j), δ̇(τ_j)` from the coefficients, the element law
//! `F = max(0, F_el(δ) + c δ̇)` (0 for `δ ≤ 0`) on the samples, and the FFT back.
//! The element Jacobian is `G = T[k] + ω T[c] D`, with `T[k]` the product
//! matrix of the sampled tangent `k(τ) = ∂F/∂δ` ([`super::fourier::add_product_jacobian`])
//! and `D` the derivative `d/dτ`.
//!
//! # Structure
//!
//! One rigid pelvis carries independent stacks: column `i`'s pieces couple only
//! to each other and, through the tissue, to `y2`. Each column block
//! (`n_p L` unknowns, `L = 2H + 1`) is factored on its own and condensed onto
//! `y2`; the remaining `2L × 2L` system of `(y1, y2)` is solved densely. A
//! Newton step costs `O(cells · (N log N + (n_p L)³))`, linear in the cells,
//! instead of a dense solve over all `n_dof · L` unknowns.

use super::fourier::{
    add_product_jacobian, add_times_derivative, cos_index, derivative, n_coefficients,
    real_coefficients, Aft,
};
use crate::contact::elements::{push_only, ElementForce};
use crate::contact::fast_law::ElasticTable;
use crate::contact::system::ContactSystem;
use crate::occupant::GRAVITY;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// One push-only element: its upper and lower degrees of freedom (`None` = the seat).
#[derive(Debug, Clone, Copy)]
struct Element {
    column: usize,
    /// 0 tissue, `j + 1` piece `j`.
    kind: usize,
    upper: usize,
    lower: Option<usize>,
    clearance_m: f64,
    /// Index of its law in [`HbModel::tables`].
    law: usize,
    /// Force `scale · g(δ · inv_len)` (see [`ElasticTable`]).
    scale: f64,
    inv_len: f64,
    /// Dashpot \[N s/m\].
    damping_ns_per_m: f64,
}

/// One element's law: force `scale · g(δ · inv_len)` with `g` the table
/// `table` of [`element_laws`], and its dashpot.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ElementLaw {
    pub table: usize,
    pub scale: f64,
    pub inv_len: f64,
    pub damping_ns_per_m: f64,
}

/// The element laws of `sys` as tables (one per tissue exponent and per
/// foam material) and, per element of `HbModel`'s order (per column the
/// tissue, then its pieces), its law.
pub(crate) fn element_laws(sys: &ContactSystem) -> (Vec<ElasticTable>, Vec<ElementLaw>) {
    let mut tables: Vec<ElasticTable> = sys
        .materials
        .iter()
        .map(|m| ElasticTable::foam(&m.law))
        .collect();
    let mut exponents: Vec<(f64, usize)> = Vec::new();
    let mut per = Vec::new();
    for col in &sys.columns {
        let r = col.tissue.exponent_r;
        let k = match exponents.iter().find(|(e, _)| *e == r) {
            Some(&(_, k)) => k,
            None => {
                tables.push(ElasticTable::tissue(r));
                exponents.push((r, tables.len() - 1));
                tables.len() - 1
            }
        };
        per.push(ElementLaw {
            table: k,
            scale: col.tissue.f0_n,
            inv_len: 1.0 / col.tissue.thickness_m,
            damping_ns_per_m: col.tissue_damping_ns_per_m,
        });
        for p in col.pieces() {
            per.push(ElementLaw {
                table: p.material,
                scale: col.area_m2,
                inv_len: 1.0 / p.thickness_m,
                damping_ns_per_m: p.damping_ns_per_m,
            });
        }
    }
    (tables, per)
}

/// The harmonic-balance model of one contact system at `H` harmonics.
pub struct HbModel<'a> {
    sys: &'a ContactSystem,
    /// Harmonics `H`.
    pub harmonics: usize,
    /// Coefficients per degree of freedom, `2H + 1`.
    pub l: usize,
    /// Degrees of freedom `[y1, y2, pieces of column 1, …]`.
    pub n_dof: usize,
    /// First degree of freedom of each column's pieces.
    pub offset: Vec<usize>,
    mass: Vec<f64>,
    elements: Vec<Element>,
    tables: Vec<ElasticTable>,
    aft: Aft,
    /// Seat acceleration amplitude `a` \[m/s²\].
    pub amplitude_ms2: f64,
    // Workspace: per-DOF time signals.
    ys: Vec<Vec<f64>>,
    vs: Vec<Vec<f64>>,
    fs: Vec<f64>,
    ks: Vec<f64>,
    cs: Vec<f64>,
    cv: Vec<f64>,
    spec_a: Vec<Complex64>,
    spec_b: Vec<Complex64>,
}

/// The residual, its Jacobian blocks and `∂R/∂ω` at one point.
pub struct Linearisation {
    /// Residual `R` \[N\], `n_dof · L`.
    pub residual: Vec<f64>,
    /// `∂R/∂ω` [N s/rad].
    pub d_omega: Vec<f64>,
    /// Body blocks `∂R_a/∂X_b`, `a, b ∈ {y1, y2}`, each `L × L` row-major.
    body: [Vec<f64>; 4],
    /// Per column: the block of its pieces (`n_p L` square, row-major).
    column: Vec<Vec<f64>>,
    /// Per column: the tissue Jacobian `G_t` (the coupling is `−G_t`).
    tissue: Vec<Vec<f64>>,
}

/// A column block's LU factors and its condensation matrix `W`.
type ColumnFactor = (
    nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    DMatrix<f64>,
);

/// A factored Jacobian, ready for any number of right-hand sides.
pub struct Factored {
    l: usize,
    /// Per column with pieces: the factored block and `W = A⁻¹ E`.
    cols: Vec<Option<ColumnFactor>>,
    tissue: Vec<DMatrix<f64>>,
    body: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    offset: Vec<usize>,
    n_pieces: Vec<usize>,
}

impl<'a> HbModel<'a> {
    /// The model of `sys` at `harmonics` harmonics, `samples` AFT samples per
    /// period (see [`super::fourier::samples_for`]) and seat amplitude `a`.
    pub fn new(sys: &'a ContactSystem, harmonics: usize, samples: usize, a: f64) -> Self {
        let mut offset = Vec::with_capacity(sys.n_columns());
        let mut mass = vec![sys.m_is1_kg, sys.m_is2_kg];
        let mut elements = Vec::new();
        let (tables, laws) = element_laws(sys);
        for (i, col) in sys.columns.iter().enumerate() {
            let o = mass.len();
            offset.push(o);
            for p in col.pieces() {
                mass.push(p.mass_kg);
            }
            let n = col.n_pieces;
            for e in 0..=n {
                let ElementLaw {
                    table: law,
                    scale,
                    inv_len,
                    damping_ns_per_m,
                } = laws[elements.len()];
                elements.push(Element {
                    column: i,
                    kind: e,
                    upper: if e == 0 { 1 } else { o + e - 1 },
                    lower: if e < n { Some(o + e) } else { None },
                    clearance_m: if e == 0 { col.clearance_m } else { 0.0 },
                    law,
                    scale,
                    inv_len,
                    damping_ns_per_m,
                });
            }
        }
        let n_dof = mass.len();
        HbModel {
            sys,
            harmonics,
            l: n_coefficients(harmonics),
            n_dof,
            offset,
            mass,
            elements,
            tables,
            aft: Aft::new(harmonics, samples),
            amplitude_ms2: a,
            ys: vec![vec![0.0; samples]; n_dof],
            vs: vec![vec![0.0; samples]; n_dof],
            fs: vec![0.0; samples],
            ks: vec![0.0; samples],
            cs: vec![0.0; samples],
            cv: vec![0.0; samples],
            spec_a: vec![Complex64::new(0.0, 0.0); 2 * harmonics + 1],
            spec_b: vec![Complex64::new(0.0, 0.0); 2 * harmonics + 1],
        }
    }

    /// Total unknowns `n_dof · L`.
    pub fn n_unknowns(&self) -> usize {
        self.n_dof * self.l
    }

    /// Force and tangents of element `el` at compression `d` and rate `r`
    /// (the law from its table, [`ElasticTable`]).
    #[inline(always)]
    fn element_force(&self, el: &Element, d: f64, r: f64) -> ElementForce {
        let (g, dg) = self.tables[el.law].eval(d * el.inv_len);
        push_only(
            d,
            el.scale * g,
            el.scale * dg * el.inv_len,
            el.damping_ns_per_m,
            r,
        )
    }

    /// Time samples of every degree of freedom from the coefficients `x`.
    fn signals(&mut self, x: &[f64], omega: f64) {
        let l = self.l;
        for k in 0..self.n_dof {
            let (y, v) = (&mut self.ys[k], &mut self.vs[k]);
            self.aft.sample_time(&x[k * l..(k + 1) * l], omega, y, v);
        }
    }

    /// Compression and rate samples of element `el` into `fs` (δ) and `cv` (δ̇).
    fn element_signal(&self, el: &Element, j: usize) -> (f64, f64) {
        let (yl, vl) = match el.lower {
            Some(k) => (self.ys[k][j], self.vs[k][j]),
            None => (0.0, 0.0),
        };
        (
            yl - self.ys[el.upper][j] - el.clearance_m,
            vl - self.vs[el.upper][j],
        )
    }

    /// The linear part of the residual (masses, gravity, seat load, body spring)
    /// and its `ω` derivative.
    fn linear_part(&self, x: &[f64], omega: f64, r: &mut [f64], dw: &mut [f64]) {
        let (l, h) = (self.l, self.harmonics);
        for k in 0..self.n_dof {
            let m = self.mass[k];
            let xk = &x[k * l..(k + 1) * l];
            let rk = &mut r[k * l..(k + 1) * l];
            rk[0] = m * GRAVITY;
            for hh in 1..=h {
                let w2 = (hh as f64 * omega).powi(2);
                for q in 0..2 {
                    let c = cos_index(hh) + q;
                    rk[c] = -w2 * m * xk[c];
                    dw[k * l + c] = -2.0 * (hh * hh) as f64 * omega * m * xk[c];
                }
            }
            rk[cos_index(1) + 1] += m * self.amplitude_ms2;
        }
        // Body spring: f_b = K_b (y1 − y2) + C_b ẏ..., R_0 += f_b, R_1 −= f_b.
        let (kb, cb) = (self.sys.k_b_n_per_m, self.sys.c_b_ns_per_m);
        let mut d: Vec<f64> = (0..l).map(|c| x[c] - x[l + c]).collect();
        let dd = d.clone();
        derivative(&mut d, h);
        for c in 0..l {
            let fb = kb * dd[c] + cb * omega * d[c];
            r[c] += fb;
            r[l + c] -= fb;
            dw[c] += cb * d[c];
            dw[l + c] -= cb * d[c];
        }
    }

    /// The residual `R(X, ω)` \[N\] and `∂R/∂ω` [N s/rad], without the Jacobian.
    pub fn residual_and_d_omega(&mut self, x: &[f64], omega: f64) -> (Vec<f64>, Vec<f64>) {
        let (l, h) = (self.l, self.harmonics);
        let nu = self.n_unknowns();
        let (mut r, mut dw) = (vec![0.0; nu], vec![0.0; nu]);
        self.linear_part(x, omega, &mut r, &mut dw);
        self.signals(x, omega);
        let n = self.aft.samples;
        let mut coef = vec![0.0; l];
        let mut dcoef = vec![0.0; l];
        for ei in 0..self.elements.len() {
            let el = self.elements[ei];
            for j in 0..n {
                let (d, rate) = self.element_signal(&el, j);
                let f = self.element_force(&el, d, rate);
                self.fs[j] = f.force_n;
                self.cv[j] = f.damping_ns_per_m * rate / omega;
            }
            let (fs, cv) = (std::mem::take(&mut self.fs), std::mem::take(&mut self.cv));
            self.aft
                .spectra(&fs, &cv, h, &mut self.spec_a, &mut self.spec_b);
            self.fs = fs;
            self.cv = cv;
            real_coefficients(&self.spec_a, h, &mut coef);
            real_coefficients(&self.spec_b, h, &mut dcoef);
            scatter_force(&el, &coef, l, &mut r);
            scatter_force(&el, &dcoef, l, &mut dw);
        }
        (r, dw)
    }

    /// Residual, Jacobian and `∂R/∂ω` at `(x, ω)`.
    pub fn linearise(&mut self, x: &[f64], omega: f64) -> Linearisation {
        let (l, h) = (self.l, self.harmonics);
        let nu = self.n_unknowns();
        let mut r = vec![0.0; nu];
        let mut dw = vec![0.0; nu];
        self.linear_part(x, omega, &mut r, &mut dw);
        self.signals(x, omega);
        let n = self.aft.samples;
        let ncols = self.sys.n_columns();
        // Body blocks: mass and body spring.
        let mut body = [
            vec![0.0; l * l],
            vec![0.0; l * l],
            vec![0.0; l * l],
            vec![0.0; l * l],
        ];
        let (kb, cb) = (self.sys.k_b_n_per_m, self.sys.c_b_ns_per_m);
        let mut spring = vec![0.0; l * l];
        for c in 0..l {
            spring[c * l + c] = kb;
        }
        let mut eye = vec![0.0; l * l];
        for c in 0..l {
            eye[c * l + c] = 1.0;
        }
        add_times_derivative(&eye, h, cb * omega, &mut spring);
        for c in 0..l * l {
            body[0][c] += spring[c];
            body[1][c] -= spring[c];
            body[2][c] -= spring[c];
            body[3][c] += spring[c];
        }
        for k in 0..2 {
            add_mass(&mut body[3 * k], self.mass[k], omega, h);
        }
        let mut column: Vec<Vec<f64>> = self
            .sys
            .columns
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let np = c.n_pieces;
                let mut m = vec![0.0; np * l * np * l];
                for p in 0..np {
                    let mut blk = vec![0.0; l * l];
                    add_mass(&mut blk, self.mass[self.offset[i] + p], omega, h);
                    put_block(&mut m, np * l, p, p, &blk, 1.0, l);
                }
                m
            })
            .collect();
        let mut tissue = vec![vec![0.0; l * l]; ncols];
        let mut coef = vec![0.0; l];
        let mut dcoef = vec![0.0; l];
        let mut kspec = vec![Complex64::new(0.0, 0.0); 2 * h + 1];
        let mut cspec = vec![Complex64::new(0.0, 0.0); 2 * h + 1];
        let mut gk = vec![0.0; l * l];
        let mut gc = vec![0.0; l * l];
        for ei in 0..self.elements.len() {
            let el = self.elements[ei];
            for j in 0..n {
                let (d, rate) = self.element_signal(&el, j);
                let f = self.element_force(&el, d, rate);
                self.fs[j] = f.force_n;
                self.ks[j] = f.stiffness_n_per_m;
                self.cs[j] = f.damping_ns_per_m;
                self.cv[j] = f.damping_ns_per_m * rate / omega;
            }
            let (fs, ks, cs, cv) = (
                std::mem::take(&mut self.fs),
                std::mem::take(&mut self.ks),
                std::mem::take(&mut self.cs),
                std::mem::take(&mut self.cv),
            );
            self.aft
                .spectra(&fs, &cv, h, &mut self.spec_a, &mut self.spec_b);
            real_coefficients(&self.spec_a, h, &mut coef);
            real_coefficients(&self.spec_b, h, &mut dcoef);
            self.aft.spectra(&ks, &cs, 2 * h, &mut kspec, &mut cspec);
            self.fs = fs;
            self.ks = ks;
            self.cs = cs;
            self.cv = cv;
            scatter_force(&el, &coef, l, &mut r);
            scatter_force(&el, &dcoef, l, &mut dw);
            // G = T[k] + ω T[c] D.
            gk.fill(0.0);
            gc.fill(0.0);
            add_product_jacobian(&kspec, h, 1.0, &mut gk);
            add_product_jacobian(&cspec, h, 1.0, &mut gc);
            add_times_derivative(&gc, h, omega, &mut gk);
            let i = el.column;
            let np = self.sys.columns[i].n_pieces;
            let o = self.offset[i];
            if el.kind == 0 {
                for c in 0..l * l {
                    body[3][c] += gk[c];
                }
                tissue[i].copy_from_slice(&gk);
                if np > 0 {
                    put_block(&mut column[i], np * l, 0, 0, &gk, 1.0, l);
                }
            } else {
                let u = el.upper - o;
                put_block(&mut column[i], np * l, u, u, &gk, 1.0, l);
                if let Some(lo) = el.lower {
                    let lo = lo - o;
                    put_block(&mut column[i], np * l, lo, lo, &gk, 1.0, l);
                    put_block(&mut column[i], np * l, u, lo, &gk, -1.0, l);
                    put_block(&mut column[i], np * l, lo, u, &gk, -1.0, l);
                }
            }
        }
        Linearisation {
            residual: r,
            d_omega: dw,
            body,
            column,
            tissue,
        }
    }

    /// Factors the Jacobian of `lin` by column condensation; `None` when a
    /// block is singular.
    pub fn factor(&self, lin: &Linearisation) -> Option<Factored> {
        let l = self.l;
        let mut s11 = DMatrix::from_row_slice(l, l, &lin.body[3]);
        let mut cols = Vec::with_capacity(lin.column.len());
        let mut tissue = Vec::with_capacity(lin.column.len());
        let mut n_pieces = Vec::with_capacity(lin.column.len());
        for (i, blk) in lin.column.iter().enumerate() {
            let np = self.sys.columns[i].n_pieces;
            n_pieces.push(np);
            let gt = DMatrix::from_row_slice(l, l, &lin.tissue[i]);
            if np == 0 {
                cols.push(None);
                tissue.push(gt);
                continue;
            }
            let a = DMatrix::from_row_slice(np * l, np * l, blk);
            let lu = a.lu();
            // E = ∂R_col/∂X_2 = −G_t on the top piece's rows.
            let mut e = DMatrix::zeros(np * l, l);
            e.view_mut((0, 0), (l, l)).copy_from(&(-&gt));
            let w = lu.solve(&e)?;
            // S11 −= F W, F = −G_t on the top piece's columns.
            s11 += &gt * w.view((0, 0), (l, l));
            cols.push(Some((lu, w)));
            tissue.push(gt);
        }
        let mut b = DMatrix::zeros(2 * l, 2 * l);
        b.view_mut((0, 0), (l, l))
            .copy_from(&DMatrix::from_row_slice(l, l, &lin.body[0]));
        b.view_mut((0, l), (l, l))
            .copy_from(&DMatrix::from_row_slice(l, l, &lin.body[1]));
        b.view_mut((l, 0), (l, l))
            .copy_from(&DMatrix::from_row_slice(l, l, &lin.body[2]));
        b.view_mut((l, l), (l, l)).copy_from(&s11);
        let body = b.lu();
        if !body.is_invertible() {
            return None;
        }
        Some(Factored {
            l,
            cols,
            tissue,
            body,
            offset: self.offset.clone(),
            n_pieces,
        })
    }
}

impl Factored {
    /// Solves `J x = rhs` (length `n_dof · L`); `None` if singular or not finite.
    pub fn solve(&self, rhs: &[f64]) -> Option<Vec<f64>> {
        let l = self.l;
        let mut body_rhs = DVector::from_column_slice(&rhs[..2 * l]);
        let mut us = Vec::with_capacity(self.cols.len());
        for (i, c) in self.cols.iter().enumerate() {
            match c {
                None => us.push(None),
                Some((lu, _)) => {
                    let np = self.n_pieces[i];
                    let o = self.offset[i] * l;
                    let r = DVector::from_column_slice(&rhs[o..o + np * l]);
                    let u = lu.solve(&r)?;
                    // r2 −= F u = +G_t u_top.
                    let top = u.rows(0, l);
                    let add = &self.tissue[i] * top;
                    for c in 0..l {
                        body_rhs[l + c] += add[c];
                    }
                    us.push(Some(u));
                }
            }
        }
        let xb = self.body.solve(&body_rhs)?;
        let mut out = vec![0.0; rhs.len()];
        out[..2 * l].copy_from_slice(xb.as_slice());
        let x2 = xb.rows(l, l);
        for (i, c) in self.cols.iter().enumerate() {
            if let (Some((_, w)), Some(u)) = (c, &us[i]) {
                let o = self.offset[i] * l;
                let p = u - w * x2;
                out[o..o + p.len()].copy_from_slice(p.as_slice());
            }
        }
        if out.iter().all(|v| v.is_finite()) {
            Some(out)
        } else {
            None
        }
    }
}

/// Adds element force coefficients `coef` to the residual: `−F` on the upper
/// degree of freedom, `+F` on the lower one.
fn scatter_force(el: &Element, coef: &[f64], l: usize, r: &mut [f64]) {
    for c in 0..l {
        r[el.upper * l + c] -= coef[c];
        if let Some(lo) = el.lower {
            r[lo * l + c] += coef[c];
        }
    }
}

/// Adds the mass term `−(hω)² m` on the harmonic diagonal of an `L × L` block.
fn add_mass(blk: &mut [f64], m: f64, omega: f64, h: usize) {
    let l = n_coefficients(h);
    for hh in 1..=h {
        let w2 = (hh as f64 * omega).powi(2);
        for q in 0..2 {
            let c = cos_index(hh) + q;
            blk[c * l + c] -= w2 * m;
        }
    }
}

/// Adds `scale × blk` (`L × L`) at block position `(bi, bj)` of a row-major
/// matrix with `stride` columns.
fn put_block(
    m: &mut [f64],
    stride: usize,
    bi: usize,
    bj: usize,
    blk: &[f64],
    scale: f64,
    l: usize,
) {
    for r in 0..l {
        for c in 0..l {
            m[(bi * l + r) * stride + bj * l + c] += scale * blk[r * l + c];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::harmonic_balance::continuation::linear_guess;
    use crate::contact::statics::solve_static;
    use crate::io::defaults::reference_design;

    /// The analytic AFT Jacobian and `∂R/∂ω` against central differences of
    /// the residual, and the structured solve against the dense one.
    #[test]
    fn jacobian_matches_finite_differences_and_the_solve_inverts_it() {
        let occ = crate::io::defaults::reference_occupant();
        let lib = crate::io::defaults::embedded_library();
        let sys =
            ContactSystem::new(&occ, &reference_design("shaped-3mat").unwrap(), &lib).unwrap();
        let st = solve_static(&sys).unwrap();
        let h = 3;
        let w = 2.0 * std::f64::consts::PI * 2.5;
        // A large amplitude so that some elements open during the period.
        let mut x = linear_guess(&sys, &st, w, 6.0, h);
        let mut m = HbModel::new(&sys, h, 64, 1.0);
        let lin = m.linearise(&x, w);
        let nu = m.n_unknowns();
        let l = m.l;
        // Dense Jacobian from the blocks.
        let mut dense = DMatrix::<f64>::zeros(nu, nu);
        for (bi, bj, blk) in [(0, 0, 0), (0, 1, 1), (1, 0, 2), (1, 1, 3)] {
            for r in 0..l {
                for c in 0..l {
                    dense[(bi * l + r, bj * l + c)] += lin.body[blk][r * l + c];
                }
            }
        }
        for (i, col) in sys.columns.iter().enumerate() {
            let np = col.n_pieces;
            let o = m.offset[i] * l;
            for r in 0..np * l {
                for c in 0..np * l {
                    dense[(o + r, o + c)] += lin.column[i][r * np * l + c];
                }
            }
            if np > 0 {
                for r in 0..l {
                    for c in 0..l {
                        dense[(l + r, o + c)] -= lin.tissue[i][r * l + c];
                        dense[(o + r, l + c)] -= lin.tissue[i][r * l + c];
                    }
                }
            }
        }
        let mut worst = 0.0f64;
        let scale = dense.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for c in 0..nu {
            let e = 1e-9;
            x[c] += e;
            let (rp, _) = m.residual_and_d_omega(&x, w);
            x[c] -= 2.0 * e;
            let (rm, _) = m.residual_and_d_omega(&x, w);
            x[c] += e;
            for r in 0..nu {
                let fd = (rp[r] - rm[r]) / (2.0 * e);
                worst = worst.max((fd - dense[(r, c)]).abs());
            }
        }
        assert!(
            worst < 1e-4 * scale,
            "Jacobian error {worst} (scale {scale})"
        );
        let dw = 1e-6;
        let (rp, _) = m.residual_and_d_omega(&x, w + dw);
        let (rm, _) = m.residual_and_d_omega(&x, w - dw);
        let dscale = lin.d_omega.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for r in 0..nu {
            let fd = (rp[r] - rm[r]) / (2.0 * dw);
            assert!((fd - lin.d_omega[r]).abs() < 1e-4 * dscale, "dR/dω row {r}");
        }
        // Structured solve = dense solve.
        let rhs: Vec<f64> = (0..nu).map(|k| ((k * 7 % 13) as f64 - 6.0) * 0.1).collect();
        let xs = m.factor(&lin).unwrap().solve(&rhs).unwrap();
        let back = &dense * DVector::from_column_slice(&xs);
        for r in 0..nu {
            assert!(
                (back[r] - rhs[r]).abs() < 1e-8,
                "row {r}: {} vs {}",
                back[r],
                rhs[r]
            );
        }
    }
}
