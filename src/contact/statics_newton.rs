//! The fast path of the static solve: one Newton iteration on every unknown
//! at once (pelvis drop `d`, column forces `F_i`, piece strains `ε_ij`).
//!
//! Per column the residuals are
//!
//! ```text
//! r_i  = D_i + δ_T(F_i) + Σ_j L_j ε_ij − d                 [m]
//! ρ_ij = (F_i + w_ij)/A − σ_j(ε_ij)                         [Pa]
//! ```
//!
//! with `w_ij` the weight of the pieces down to `j`, and the pelvis residual
//! is `Σ F_i − W`. Eliminating `dε_ij = (ρ_ij + dF_i/A)/σ'_j` gives
//! `dF_i = (dd − e_i)/c_i` with the column compliance
//! `c_i = 1/k_T + Σ_j L_j/(A σ'_j)` and `e_i = r_i + Σ_j L_j ρ_ij/σ'_j`, and the
//! pelvis equation gives `dd = (W − Σ F_i + Σ e_i/c_i) / Σ 1/c_i`. One iteration
//! costs one evaluation of every element law.
//!
//! Columns with `d ≤ d0_i` (out of contact) are dropped from the iteration.
//! The iteration is not globally safeguarded: when it does not converge in
//! [`MAX_ITERATIONS`] the caller falls back to the bracketed nested solve.

use super::statics_column::{Equilibrium, Prepared};
use super::system::{ContactSystem, MAX_LAYERS};

/// Iteration cap before falling back to the bracketed solver.
pub const MAX_ITERATIONS: usize = 40;

/// Runs the coupled Newton iteration from drop `d_start` \[m\]. `loads` are the
/// per-piece weights `w_ij` \[N\], `d0` the drops at first contact \[m\] and
/// `self_strain` the strains under the cushion's own weight.
pub(crate) fn coupled_newton(
    sys: &ContactSystem,
    prep: &Prepared,
    loads: &[[f64; MAX_LAYERS]],
    d0: &[f64],
    self_strain: &[[f64; MAX_LAYERS]],
    d_start: f64,
) -> Option<Equilibrium> {
    let n = sys.n_columns();
    let weight = sys.weight_n();
    let mut d = d_start;
    let mut f = vec![0.0; n];
    let mut eps = self_strain.to_vec();
    // Per-column linearisation, reused for the update.
    let mut comp = vec![0.0; n];
    let mut ecol = vec![0.0; n];
    let mut rho = vec![[0.0; MAX_LAYERS]; n];
    let mut slope = vec![[0.0; MAX_LAYERS]; n];
    for it in 0..MAX_ITERATIONS {
        let mut total = 0.0;
        let mut sum_inv_c = 0.0;
        let mut sum_e_over_c = 0.0;
        let mut worst_col: f64 = 0.0;
        for i in 0..n {
            if d <= d0[i] {
                f[i] = 0.0;
                eps[i] = self_strain[i];
                comp[i] = f64::INFINITY;
                continue;
            }
            let col = &sys.columns[i];
            let a = col.area_m2;
            if f[i] <= 0.0 {
                // Newly in contact: let the tissue take the whole extra drop.
                let (ft, _) = prep.tissue[i].force_and_tangent(d - d0[i]);
                f[i] = ft.max(1e-9);
            }
            let (td, kt) = prep.tissue[i].compression_and_tangent(f[i]);
            let mut r = col.clearance_m + td - d;
            let mut c = 1.0 / kt;
            let mut e = 0.0;
            for (j, p) in col.pieces().iter().enumerate() {
                let (s, ds) = prep.laws[p.material].stress_and_tangent(eps[i][j]);
                let rj = (f[i] + loads[i][j]) / a - s;
                rho[i][j] = rj;
                slope[i][j] = ds;
                r += p.thickness_m * eps[i][j];
                c += p.thickness_m / (a * ds);
                e += p.thickness_m * rj / ds;
                worst_col = worst_col.max((rj / ((f[i] + loads[i][j]) / a)).abs());
            }
            worst_col = worst_col.max(r.abs() / (1e-3 + d));
            comp[i] = c;
            ecol[i] = r + e;
            total += f[i];
            sum_inv_c += 1.0 / c;
            sum_e_over_c += (r + e) / c;
        }
        let residual = total - weight;
        if residual.abs() <= 1e-11 * weight && worst_col <= 1e-12 {
            return Some(Equilibrium {
                drop_m: d,
                forces_n: f,
                strain: eps,
                iterations: it + 1,
            });
        }
        if sum_inv_c <= 0.0 || !sum_inv_c.is_finite() {
            // Nothing in contact: move down to the first contact.
            let first = d0.iter().cloned().fold(f64::INFINITY, f64::min);
            d = d.max(first) + 1e-3;
            continue;
        }
        let dd = (-residual + sum_e_over_c) / sum_inv_c;
        let dd = dd.clamp(-0.02, 0.02);
        d += dd;
        for i in 0..n {
            if !comp[i].is_finite() {
                continue;
            }
            let df = (dd - ecol[i]) / comp[i];
            let fnew = f[i] + df;
            if fnew <= 0.0 {
                f[i] = 0.0;
                continue;
            }
            let col = &sys.columns[i];
            let a = col.area_m2;
            for j in 0..col.n_pieces {
                let next = eps[i][j] + (rho[i][j] + df / a) / slope[i][j];
                // Keep the strain inside (0, 2): beyond it the step is not to be trusted.
                eps[i][j] = if next > 0.0 && next < 2.0 {
                    next
                } else {
                    0.5 * (eps[i][j] + next.clamp(1e-9, 2.0))
                };
            }
            f[i] = fnew;
        }
        if !d.is_finite() {
            return None;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use crate::contact::statics::{solve_static, solve_static_bracketed};
    use crate::contact::ContactSystem;
    use crate::io::defaults::reference_designs;

    #[test]
    fn coupled_newton_agrees_with_the_bracketed_solve() {
        let occ = crate::io::defaults::reference_occupant();
        let lib = crate::io::defaults::embedded_library();
        let mut designs = reference_designs();
        // One-layer designs of every library material, and a flat stack of the softest.
        for m in lib.names() {
            designs.push(crate::cushion::Design::uniform(
                &m,
                crate::cushion::Geometry::Flat,
                &[(&m, 0.05)],
                13,
            ));
            designs.push(crate::cushion::Design::uniform(
                &m,
                crate::cushion::Geometry::Shaped,
                &[(&m, 0.03), (&m, 0.03)],
                13,
            ));
        }
        for d in designs {
            let sys = ContactSystem::new(&occ, &d, &lib).unwrap();
            let fast = solve_static(&sys).unwrap();
            let slow = solve_static_bracketed(&sys).unwrap();
            assert!(
                (fast.x2_m - slow.x2_m).abs() <= 1e-10,
                "{}: {} vs {}",
                d.name,
                fast.x2_m,
                slow.x2_m
            );
            for i in 0..13 {
                let (a, b) = (fast.column_forces_n[i], slow.column_forces_n[i]);
                assert!(
                    (a - b).abs() <= 1e-8 * (1.0 + b),
                    "{} column {}: {a} vs {b}",
                    d.name,
                    i + 1
                );
            }
            let total: f64 = fast.column_forces_n.iter().sum();
            assert!((total - sys.weight_n()).abs() <= 1e-9 * sys.weight_n());
        }
    }
}
