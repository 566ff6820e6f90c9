//! Newton on the Fourier coefficients: at a fixed frequency, and the
//! pseudo-arclength corrector with the bordered solve.
//!
//! Both use the structured factorisation of [`super::model`]. The corrector
//! first iterates with the Jacobian factored at the previous point (a chord
//! iteration: one residual per iteration); when that contracts by less than
//! half per iteration, it refactors at the current iterate (full Newton).

use super::model::{Factored, HbModel};

/// Where a Newton iteration ended.
#[derive(Debug, Clone, PartialEq)]
pub enum NewtonOutcome {
    /// Converged after `iterations` (the correction fell below the tolerance).
    Converged {
        /// Iterations taken.
        iterations: usize,
    },
    /// Did not converge (too many iterations, a singular Jacobian, or a non-finite value).
    Failed(String),
}

/// Newton settings.
#[derive(Debug, Clone, Copy)]
pub struct NewtonSettings {
    /// Converged when the largest coefficient correction is below this \[m\].
    pub tol_m: f64,
    /// Most iterations.
    pub max_iter: usize,
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// Newton at fixed `ω` from `x` (updated in place). Returns the outcome and,
/// on success, the factorisation at the last iterate.
pub fn newton_fixed(
    model: &mut HbModel,
    x: &mut [f64],
    omega: f64,
    s: &NewtonSettings,
) -> (NewtonOutcome, Option<Factored>) {
    for it in 0..s.max_iter {
        let lin = model.linearise(x, omega);
        let Some(fac) = model.factor(&lin) else {
            return (NewtonOutcome::Failed("singular Jacobian".into()), None);
        };
        let neg: Vec<f64> = lin.residual.iter().map(|r| -r).collect();
        let Some(dx) = fac.solve(&neg) else {
            return (NewtonOutcome::Failed("non-finite Newton step".into()), None);
        };
        for (xi, d) in x.iter_mut().zip(&dx) {
            *xi += d;
        }
        if max_abs(&dx) <= s.tol_m {
            return (NewtonOutcome::Converged { iterations: it + 1 }, Some(fac));
        }
    }
    (
        NewtonOutcome::Failed(format!("no convergence in {} iterations", s.max_iter)),
        None,
    )
}

/// The tangent `(dX, dω)` of the curve at a solution, from `J dX = −R_ω dω`
/// with `dω = 1`, scaled by the weights `wx`, `ww` to unit length and oriented
/// along `prev` (when given). Returns `None` if the solve fails.
pub fn tangent(
    fac: &Factored,
    d_omega: &[f64],
    wx: f64,
    ww: f64,
    prev: Option<(&[f64], f64)>,
) -> Option<(Vec<f64>, f64)> {
    let neg: Vec<f64> = d_omega.iter().map(|r| -r).collect();
    let b = fac.solve(&neg)?;
    let norm = (b.iter().map(|v| (v * wx).powi(2)).sum::<f64>() + ww * ww).sqrt();
    let mut tx: Vec<f64> = b.iter().map(|v| v / norm).collect();
    let mut tw = 1.0 / norm;
    if let Some((px, pw)) = prev {
        let dot: f64 =
            tx.iter().zip(px).map(|(a, b)| a * b * wx * wx).sum::<f64>() + tw * pw * ww * ww;
        if dot < 0.0 {
            tx.iter_mut().for_each(|v| *v = -*v);
            tw = -tw;
        }
    }
    Some((tx, tw))
}

/// The pseudo-arclength corrector: solves `R(X, ω) = 0` with
/// `wx² tX·(X − X_p) + ww² tω (ω − ω_p) = 0` from the prediction `(x, ω)`
/// (updated in place), starting with the factorisation `chord` (from the
/// previous point) and refactoring when an iteration contracts the
/// correction by less than half.
#[allow(clippy::too_many_arguments)]
pub fn corrector(
    model: &mut HbModel,
    x: &mut [f64],
    omega: &mut f64,
    t: (&[f64], f64),
    w: (f64, f64),
    chord: &Factored,
    s: &NewtonSettings,
) -> NewtonOutcome {
    let (tx, tw) = t;
    let (wx, ww) = w;
    let (xp, wp) = (x.to_vec(), *omega);
    let n = x.len();
    let mut own: Option<Factored> = None;
    let mut prev_step = f64::INFINITY;
    for it in 0..s.max_iter {
        let (r, dw) = model.residual_and_d_omega(x, *omega);
        let f = own.as_ref().unwrap_or(chord);
        let neg_r: Vec<f64> = r.iter().map(|v| -v).collect();
        let neg_w: Vec<f64> = dw.iter().map(|v| -v).collect();
        let (Some(a), Some(b)) = (f.solve(&neg_r), f.solve(&neg_w)) else {
            return NewtonOutcome::Failed("non-finite Newton step".into());
        };
        let g: f64 = (0..n).map(|k| tx[k] * (x[k] - xp[k])).sum::<f64>() * wx * wx
            + tw * (*omega - wp) * ww * ww;
        let ta: f64 = (0..n).map(|k| tx[k] * a[k]).sum::<f64>() * wx * wx;
        let tb: f64 = (0..n).map(|k| tx[k] * b[k]).sum::<f64>() * wx * wx + tw * ww * ww;
        if tb == 0.0 || !tb.is_finite() {
            return NewtonOutcome::Failed("singular bordered system".into());
        }
        let d_omega = (-g - ta) / tb;
        let mut step = d_omega.abs() * ww / wx;
        for k in 0..n {
            let d = a[k] + b[k] * d_omega;
            x[k] += d;
            step = step.max(d.abs());
        }
        *omega += d_omega;
        if !step.is_finite() || !omega.is_finite() {
            return NewtonOutcome::Failed("non-finite iterate".into());
        }
        if step <= s.tol_m {
            return NewtonOutcome::Converged { iterations: it + 1 };
        }
        if step > 0.5 * prev_step {
            let lin = model.linearise(x, *omega);
            match model.factor(&lin) {
                Some(fac) => own = Some(fac),
                None => return NewtonOutcome::Failed("singular Jacobian".into()),
            }
        }
        prev_step = step;
    }
    NewtonOutcome::Failed(format!("no convergence in {} iterations", s.max_iter))
}
