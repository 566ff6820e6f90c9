//! The bounded multi-start Levenberg–Marquardt solver (module docs of [`crate::fitting`]).

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::storage::Owned;
use nalgebra::{DMatrix, DVector, Dyn};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use serde::Serialize;

/// A residual function `r(p)` of the physical parameters `p`.
pub trait Residuals {
    /// Number of residuals.
    fn len(&self) -> usize;
    /// Whether there are no residuals.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Fills `out` (length [`Residuals::len`]) with `r(p)`; `false` when the
    /// model cannot be evaluated at `p` (the step is then rejected).
    fn residuals(&self, p: &[f64], out: &mut [f64]) -> bool;
    /// Whether a start's end point `p` may be the answer (e.g. the law it
    /// gives is monotone); inadmissible starts are skipped. Default: all are.
    fn admissible(&self, _p: &[f64]) -> bool {
        true
    }
    /// The analytic Jacobian in the log of the parameters, `∂r_i/∂ln p_j`,
    /// written row-major into `jac` (`len() × p.len()`); `false` (the
    /// default) when there is none, and the solver then uses central
    /// differences.
    fn jacobian_log(&self, _p: &[f64], _jac: &mut [f64]) -> bool {
        false
    }
}

/// A box `lo ≤ p ≤ hi` with `0 < lo < hi`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bound {
    /// Lower bound (> 0).
    pub lo: f64,
    /// Upper bound (> lo).
    pub hi: f64,
}

impl Bound {
    /// A box; panics in debug builds on `!(0 < lo < hi)` (bounds are the code's own constants).
    pub fn new(lo: f64, hi: f64) -> Self {
        debug_assert!(lo > 0.0 && hi > lo);
        Bound { lo, hi }
    }
    /// `p(θ) = exp(ln lo + (ln hi − ln lo) σ(θ))`.
    pub fn to_value(&self, theta: f64) -> f64 {
        let s = 1.0 / (1.0 + (-theta).exp());
        (self.lo.ln() + (self.hi.ln() - self.lo.ln()) * s).exp()
    }
    /// The inverse `θ(p)`, with `p` clamped just inside the box.
    pub fn to_theta(&self, p: f64) -> f64 {
        let (a, b) = (self.lo.ln(), self.hi.ln());
        let s = ((p.max(self.lo).min(self.hi).ln() - a) / (b - a)).clamp(1e-9, 1.0 - 1e-9);
        (s / (1.0 - s)).ln()
    }
    /// `d ln p / dθ = (ln hi − ln lo) σ(θ) (1 − σ(θ))`.
    pub fn dlog_dtheta(&self, theta: f64) -> f64 {
        let s = 1.0 / (1.0 + (-theta).exp());
        (self.hi.ln() - self.lo.ln()) * s * (1.0 - s)
    }
    /// Whether `p` lies within 0.1 % (in `ln p`) of either bound.
    pub fn at_bound(&self, p: f64) -> bool {
        let w = self.hi.ln() - self.lo.ln();
        (p.ln() - self.lo.ln()) < 1e-3 * w || (self.hi.ln() - p.ln()) < 1e-3 * w
    }
}

/// Options of [`fit_bounded`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LmOptions {
    /// Number of starts (≥ 1): the given initial vectors first, then
    /// log-normal perturbations of them.
    pub starts: usize,
    /// Seed of the perturbations (the fit is deterministic for a seed).
    pub seed: u64,
    /// Standard deviation of the perturbation of `ln p`.
    pub spread: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        LmOptions {
            starts: 12,
            seed: 1,
            spread: 0.7,
        }
    }
}

/// How the best start ended.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(tag = "status", content = "reason", rename_all = "kebab-case")]
pub enum Status {
    /// Levenberg–Marquardt met its convergence test.
    Converged,
    /// It stopped otherwise; the parameters are the best found.
    Stopped(String),
}

/// The best fit over all starts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundedFit {
    /// Fitted parameters (physical values).
    pub params: Vec<f64>,
    /// `RMS(r)` at the fit [unit of the residuals].
    pub rms: f64,
    /// Residuals at the fit.
    pub residuals: Vec<f64>,
    /// Which parameters ended on (within 0.1 % of) a bound.
    pub at_bound: Vec<bool>,
    /// The best start's termination.
    pub status: Status,
    /// Starts run.
    pub starts: usize,
    /// Residual evaluations over all starts (finite-difference ones included).
    pub evaluations: usize,
}

struct Problem<'a, R: Residuals> {
    model: &'a R,
    bounds: &'a [Bound],
    theta: DVector<f64>,
    evals: std::cell::Cell<usize>,
}

impl<R: Residuals> Problem<'_, R> {
    fn eval_at(&self, theta: &DVector<f64>) -> Option<DVector<f64>> {
        if theta.iter().any(|t| !t.is_finite()) {
            return None;
        }
        let p: Vec<f64> = theta
            .iter()
            .zip(self.bounds)
            .map(|(&t, b)| b.to_value(t))
            .collect();
        let mut r = vec![0.0; self.model.len()];
        self.evals.set(self.evals.get() + 1);
        if !self.model.residuals(&p, &mut r) || r.iter().any(|v| !v.is_finite()) {
            return None;
        }
        Some(DVector::from_vec(r))
    }
}

impl<R: Residuals> LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_, R> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.theta.copy_from(x);
    }
    fn params(&self) -> DVector<f64> {
        self.theta.clone()
    }
    fn residuals(&self) -> Option<DVector<f64>> {
        self.eval_at(&self.theta)
    }
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let n = self.theta.len();
        let m = self.model.len();
        if self.theta.iter().any(|t| !t.is_finite()) {
            return None;
        }
        let p: Vec<f64> = self
            .theta
            .iter()
            .zip(self.bounds)
            .map(|(&t, b)| b.to_value(t))
            .collect();
        let mut analytic = vec![0.0; m * n];
        if self.model.jacobian_log(&p, &mut analytic) {
            // Chain rule: ∂r/∂θ_j = ∂r/∂ln p_j · d ln p_j/dθ_j.
            let jac = DMatrix::from_fn(m, n, |i, j| {
                analytic[i * n + j] * self.bounds[j].dlog_dtheta(self.theta[j])
            });
            return jac.iter().all(|v| v.is_finite()).then_some(jac);
        }
        let mut jac = DMatrix::zeros(m, n);
        for j in 0..n {
            let h = 1e-6 * (1.0 + self.theta[j].abs());
            let mut tp = self.theta.clone();
            tp[j] += h;
            let mut tm = self.theta.clone();
            tm[j] -= h;
            let (rp, rm) = (self.eval_at(&tp)?, self.eval_at(&tm)?);
            for i in 0..rp.len() {
                jac[(i, j)] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        Some(jac)
    }
}

/// Minimises `Σ r(p)²` over the box `bounds` from the `initial` vectors
/// (physical values; at least one) and random perturbations of them, and
/// returns the best admissible start. `None` when every start failed to
/// evaluate or ended inadmissible.
pub fn fit_bounded<R: Residuals>(
    model: &R,
    bounds: &[Bound],
    initial: &[Vec<f64>],
    opts: &LmOptions,
) -> Option<BoundedFit> {
    if initial.is_empty() || model.is_empty() {
        return None;
    }
    let to_theta = |p: &[f64]| {
        DVector::from_iterator(
            bounds.len(),
            p.iter().zip(bounds).map(|(&v, b)| b.to_theta(v)),
        )
    };
    let mut starts: Vec<DVector<f64>> = initial.iter().map(|p| to_theta(p)).collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(opts.seed);
    let normal = Normal::new(0.0, opts.spread.max(1e-6)).expect("valid normal distribution");
    let mut k = 0;
    while starts.len() < opts.starts.max(1) {
        let base = &initial[k % initial.len()];
        let p: Vec<f64> = base
            .iter()
            .map(|v| v * normal.sample(&mut rng).exp())
            .collect();
        starts.push(to_theta(&p));
        k += 1;
    }
    let lm = LevenbergMarquardt::new().with_tol(1e-12).with_patience(200);
    let mut best: Option<(f64, DVector<f64>, Status)> = None;
    let mut evaluations = 0;
    for theta in &starts {
        let problem = Problem {
            model,
            bounds,
            theta: theta.clone(),
            evals: std::cell::Cell::new(0),
        };
        let (problem, report) = lm.minimize(problem);
        evaluations += problem.evals.get();
        let Some(r) = problem.eval_at(&problem.theta) else {
            continue;
        };
        let p_end: Vec<f64> = problem
            .theta
            .iter()
            .zip(bounds)
            .map(|(&t, b)| b.to_value(t))
            .collect();
        if !model.admissible(&p_end) {
            continue;
        }
        let cost = r.norm_squared();
        if best.as_ref().is_none_or(|b| cost < b.0) {
            let status = if report.termination.was_successful() {
                Status::Converged
            } else {
                Status::Stopped(format!("{:?}", report.termination))
            };
            best = Some((cost, problem.theta.clone(), status));
        }
    }
    let (cost, theta, status) = best?;
    let params: Vec<f64> = theta
        .iter()
        .zip(bounds)
        .map(|(&t, b)| b.to_value(t))
        .collect();
    let mut residuals = vec![0.0; model.len()];
    model.residuals(&params, &mut residuals);
    Some(BoundedFit {
        at_bound: params
            .iter()
            .zip(bounds)
            .map(|(&p, b)| b.at_bound(p))
            .collect(),
        params,
        rms: (cost / model.len() as f64).sqrt(),
        residuals,
        status,
        starts: starts.len(),
        evaluations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y = a·exp(−b x) on 20 points: an analytic fixture with a known answer.
    struct Decay {
        x: Vec<f64>,
        y: Vec<f64>,
    }
    impl Residuals for Decay {
        fn len(&self) -> usize {
            self.x.len()
        }
        fn residuals(&self, p: &[f64], out: &mut [f64]) -> bool {
            let n = self.x.len();
            for ((o, &x), &y) in out[..n].iter_mut().zip(&self.x).zip(&self.y[..n]) {
                *o = p[0] * (-p[1] * x).exp() - y;
            }
            true
        }
    }

    #[test]
    fn recovers_exponential_decay_and_flags_a_bound() {
        let x: Vec<f64> = (0..20).map(|i| i as f64 * 0.2).collect();
        let y = x.iter().map(|&v| 3.0 * (-0.7 * v).exp()).collect();
        let m = Decay { x, y };
        let b = [Bound::new(1e-3, 1e3), Bound::new(1e-3, 1e2)];
        let f = fit_bounded(&m, &b, &[vec![1.0, 1.0]], &LmOptions::default()).unwrap();
        assert!(
            (f.params[0] - 3.0).abs() < 1e-8 && (f.params[1] - 0.7).abs() < 1e-8,
            "{:?}",
            f.params
        );
        assert!(f.rms < 1e-9 && f.at_bound == vec![false, false]);
        // With the decay rate capped at 0.5 the fit ends on that bound.
        let b = [Bound::new(1e-3, 1e3), Bound::new(1e-3, 0.5)];
        let f = fit_bounded(&m, &b, &[vec![1.0, 0.1]], &LmOptions::default()).unwrap();
        assert!(
            f.at_bound[1] && (f.params[1] - 0.5).abs() < 1e-3,
            "{:?}",
            f.params
        );
    }

    /// The decay with its analytic Jacobian in ln p:
    /// `∂r/∂ln a = a e^(−bx)`, `∂r/∂ln b = −a b x e^(−bx)`.
    struct DecayAnalytic(Decay);
    impl Residuals for DecayAnalytic {
        fn len(&self) -> usize {
            self.0.len()
        }
        fn residuals(&self, p: &[f64], out: &mut [f64]) -> bool {
            self.0.residuals(p, out)
        }
        fn jacobian_log(&self, p: &[f64], jac: &mut [f64]) -> bool {
            for (i, &x) in self.0.x.iter().enumerate() {
                let e = p[0] * (-p[1] * x).exp();
                jac[2 * i] = e;
                jac[2 * i + 1] = -p[1] * x * e;
            }
            true
        }
    }

    #[test]
    fn an_analytic_jacobian_is_used_and_matches_differences() {
        let x: Vec<f64> = (0..20).map(|i| i as f64 * 0.2).collect();
        let y = x.iter().map(|&v| 3.0 * (-0.7 * v).exp()).collect();
        let m = DecayAnalytic(Decay { x, y });
        let bounds = [Bound::new(1e-3, 1e3), Bound::new(1e-3, 1e2)];
        let theta = DVector::from_vec(vec![0.3, -0.4]);
        let pr = Problem {
            model: &m,
            bounds: &bounds,
            theta: theta.clone(),
            evals: std::cell::Cell::new(0),
        };
        let jac = pr.jacobian().unwrap();
        assert_eq!(
            pr.evals.get(),
            0,
            "no residual evaluation for an analytic Jacobian"
        );
        let fd = Problem {
            model: &m.0,
            bounds: &bounds,
            theta,
            evals: std::cell::Cell::new(0),
        }
        .jacobian()
        .unwrap();
        for (a, b) in jac.iter().zip(fd.iter()) {
            assert!((a - b).abs() <= 1e-6 * (1.0 + b.abs()), "{a} vs {b}");
        }
        let f = fit_bounded(&m, &bounds, &[vec![1.0, 1.0]], &LmOptions::default()).unwrap();
        assert!(
            (f.params[0] - 3.0).abs() < 1e-8 && (f.params[1] - 0.7).abs() < 1e-8,
            "{:?}",
            f.params
        );
    }

    #[test]
    fn bound_maps_round_trip() {
        let b = Bound::new(0.01, 100.0);
        for p in [0.02, 1.0, 50.0] {
            assert!((b.to_value(b.to_theta(p)) / p - 1.0).abs() < 1e-12);
        }
    }
}
