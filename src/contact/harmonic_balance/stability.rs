//! Stability of a periodic solution by its Floquet multipliers, from one
//! period of time integration.
//!
//! The monodromy matrix `Φ = ∂P/∂z0` of the period map `P` (state after one
//! period `T = 2π/ω` from the state `z0 = (y, ẏ/ω)` at `τ = 0`) is built by
//! forward differences, one period per state component, with the SDIRK2
//! integrator of [`crate::contact::integrator`] (which locates every contact
//! closing, so the jumps of the dashpot forces enter `Φ` as they should). The
//! solution is stable when every multiplier (eigenvalue of `Φ`) lies inside
//! the unit circle.

use super::fourier::cos_index;
use crate::contact::integrator::{HarmonicInput, Stepper};
use crate::contact::system::ContactSystem;
use nalgebra::DMatrix;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Position perturbation of the finite differences \[m\].
const EPS_M: f64 = 1e-7;

/// State `(y, ẏ)` at `τ = 0` of the periodic solution with coefficients `x`.
pub fn initial_state(x: &[f64], l: usize, n_dof: usize, omega: f64) -> (Vec<f64>, Vec<f64>) {
    let h = (l - 1) / 2;
    let mut y = vec![0.0; n_dof];
    let mut v = vec![0.0; n_dof];
    for k in 0..n_dof {
        let xk = &x[k * l..(k + 1) * l];
        y[k] = xk[0];
        for hh in 1..=h {
            y[k] += xk[cos_index(hh)];
            v[k] += omega * hh as f64 * xk[cos_index(hh) + 1];
        }
    }
    (y, v)
}

/// Integrates one period from `(y, v)` at `t = 0`; `None` if the integrator failed.
fn period_map(
    sys: &ContactSystem,
    y: &[f64],
    v: &[f64],
    omega: f64,
    a: f64,
) -> Option<(Vec<f64>, Vec<f64>)> {
    let input = HarmonicInput {
        amplitude_ms2: a,
        omega_rad_s: omega,
    };
    let period = 2.0 * PI / omega;
    let grid = 128usize.max((period / 2e-3).ceil() as usize);
    let mut st = Stepper::new(sys);
    let mut cur = st.snapshot(0.0, y, v, &input);
    for j in 0..grid {
        let t_end = period * (j + 1) as f64 / grid as f64;
        st.advance(&mut cur, t_end, &input, &mut |_, _, _| {})
            .ok()?;
    }
    Some((cur.y_m, cur.v_ms))
}

/// The largest Floquet multiplier modulus of the periodic solution `x`
/// (coefficients, layout of [`super::model::HbModel`]) at `ω`, or `None` if a
/// period could not be integrated.
pub fn max_floquet_multiplier(
    sys: &ContactSystem,
    x: &[f64],
    l: usize,
    n_dof: usize,
    omega: f64,
    a: f64,
) -> Option<f64> {
    let (y0, v0) = initial_state(x, l, n_dof, omega);
    let (yb, vb) = period_map(sys, &y0, &v0, omega, a)?;
    let n = 2 * n_dof;
    let cols: Vec<Option<Vec<f64>>> = (0..n)
        .into_par_iter()
        .map(|c| {
            let (mut y, mut v) = (y0.clone(), v0.clone());
            if c < n_dof {
                y[c] += EPS_M;
            } else {
                v[c - n_dof] += EPS_M * omega;
            }
            let (y1, v1) = period_map(sys, &y, &v, omega, a)?;
            let mut col = vec![0.0; n];
            for k in 0..n_dof {
                col[k] = (y1[k] - yb[k]) / EPS_M;
                col[n_dof + k] = (v1[k] - vb[k]) / (EPS_M * omega);
            }
            Some(col)
        })
        .collect();
    let mut m = DMatrix::zeros(n, n);
    for (c, col) in cols.into_iter().enumerate() {
        let col = col?;
        for r in 0..n {
            m[(r, c)] = col[r];
        }
    }
    if !m.iter().all(|v| v.is_finite()) {
        return None;
    }
    let ev = m.complex_eigenvalues();
    Some(ev.iter().map(|z| z.norm()).fold(0.0, f64::max))
}
