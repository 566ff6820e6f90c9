//! A bracketed, safeguarded Newton root finder for increasing scalar
//! functions, with an explicit convergence status.
//!
//! Every scalar solve of the crate (foam law inverses, the column and pelvis
//! levels of the static solve, the location of a contact closing in the
//! integrator) is an instance of: find `x` in `[lo, hi]` with `f(x) = 0`,
//! where `f(lo) ≤ 0 < f(hi)` and `f` is increasing; `hi` may be `+∞` when `f`
//! grows without bound.
//!
//! # Iteration
//!
//! From `x_0` every step evaluates `(f(x_k), f'(x_k))` and then:
//!
//! 1. **converged** if `|f(x_k)| ≤ f_tol`;
//! 2. updates the bracket: `hi = x_k` if `f(x_k) > 0`, else `lo = x_k`;
//! 3. **converged** if the bracket is finite and `hi − lo ≤ x_tol (1 + |x_k|)`
//!    (after a sign change has been seen on both sides, else see `NoBracket`);
//! 4. takes the Newton step `x_{k+1} = x_k − f(x_k)/f'(x_k)` if it is finite and
//!    strictly inside `(lo, hi)`, and is **converged** if `|x_{k+1} − x_k| ≤ x_tol (1 + |x_k|)`;
//! 5. otherwise falls back to bisection `(lo + hi)/2`, or, while `hi = +∞`,
//!    to the expansion `x_k + growth · max(x_k − lo_0, min_growth_step)`;
//!    a step beyond `x_max` ends the solve with `NoBracket`.
//!    With [`RootSettings::bisect_when_slow`] a Newton step is also replaced by
//!    bisection when the bracket has not halved over the last two iterations,
//!    which bounds the work by that of bisection when `f'` is only an estimate.
//!
//! The returned [`Root`] holds the *last evaluated* point with its `f` and
//! `f'`, so any state the closure computed belongs to `x`.
//!
//! # Status
//!
//! - [`RootStatus::Converged`]: one of the three tests above passed;
//! - [`RootStatus::IterationLimit`]: `max_iterations` evaluations without convergence;
//! - [`RootStatus::NoBracket`]: a step (Newton or expansion) passed `x_max` without `f > 0`,
//!   or the bracket collapsed onto an end where `f` turned out to have the
//!   wrong sign (that end is evaluated once, only in this case);
//! - [`RootStatus::NonFinite`]: `f(x)` was NaN or infinite.
//!
//! Only `Converged` is a usable root; [`Root::into_result`] turns the others
//! into a [`RootFailure`] error.

/// How a root solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RootStatus {
    /// A convergence test passed after `iterations` evaluations of `f`.
    Converged {
        /// Evaluations of `f` used.
        iterations: usize,
    },
    /// The evaluation budget ran out before convergence.
    IterationLimit,
    /// No sign change exists in the given bracket (or below `x_max`).
    NoBracket,
    /// `f` returned NaN or an infinity.
    NonFinite,
}

impl std::fmt::Display for RootStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RootStatus::Converged { iterations } => {
                write!(f, "converged in {iterations} iterations")
            }
            RootStatus::IterationLimit => write!(f, "iteration limit reached"),
            RootStatus::NoBracket => write!(f, "no sign change in the bracket"),
            RootStatus::NonFinite => write!(f, "non-finite function value"),
        }
    }
}

/// Tolerances and limits of [`newton_bracketed`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootSettings {
    /// Absolute residual tolerance: converged when `|f(x)| ≤ f_tol` (units of `f`).
    pub f_tol: f64,
    /// Relative step and bracket tolerance: converged when the Newton step or
    /// the bracket width is at most `x_tol (1 + |x|)`. 0 disables both tests.
    pub x_tol: f64,
    /// Most evaluations of `f`.
    pub max_iterations: usize,
    /// Upper limit of the expansion while `hi = +∞` (units of `x`).
    pub x_max: f64,
    /// Expansion factor while `hi = +∞`.
    pub growth: f64,
    /// Smallest expansion step while `hi = +∞` (units of `x`).
    pub min_growth_step: f64,
    /// Replace Newton by bisection when the bracket has not halved in two iterations.
    pub bisect_when_slow: bool,
}

impl Default for RootSettings {
    /// `f_tol = 0`, `x_tol = 1e-15`, 200 iterations, expansion by doubling up to `1e300`.
    fn default() -> Self {
        RootSettings {
            f_tol: 0.0,
            x_tol: 1e-15,
            max_iterations: 200,
            x_max: 1e300,
            growth: 1.0,
            min_growth_step: 1e-3,
            bisect_when_slow: false,
        }
    }
}

/// The last evaluated point of a solve and how the solve ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// Abscissa of the last evaluation.
    pub x: f64,
    /// `f(x)`.
    pub f: f64,
    /// `f'(x)` as returned by the closure.
    pub df: f64,
    /// How the solve ended.
    pub status: RootStatus,
}

/// A solve that did not converge, with where it stopped.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("root finder: {status} (last x = {x:e}, f(x) = {f:e})")]
pub struct RootFailure {
    /// The non-converged status.
    pub status: RootStatus,
    /// Last abscissa.
    pub x: f64,
    /// Residual there.
    pub f: f64,
}

impl Root {
    /// Whether the solve converged.
    pub fn converged(&self) -> bool {
        matches!(self.status, RootStatus::Converged { .. })
    }

    /// `Ok(x)` when converged, else the failure.
    pub fn into_result(self) -> Result<f64, RootFailure> {
        if self.converged() {
            Ok(self.x)
        } else {
            Err(RootFailure {
                status: self.status,
                x: self.x,
                f: self.f,
            })
        }
    }
}

/// Finds the root of the increasing function `eval(x) = (f(x), f'(x))` in
/// `[lo, hi]` (`hi` may be `+∞`) from the guess `x0`, assuming
/// `f(lo) ≤ 0 < f(hi)`. A guess outside the bracket is replaced by the
/// midpoint (or `lo + min_growth_step` when `hi = +∞`). See the module docs
/// for the iteration and the status.
pub fn newton_bracketed<F>(mut eval: F, x0: f64, lo: f64, hi: f64, s: &RootSettings) -> Root
where
    F: FnMut(f64) -> (f64, f64),
{
    let (lo0, hi0) = (lo, hi);
    let (mut lo, mut hi) = (lo, hi);
    let mut x = if x0.is_finite() && x0 >= lo && x0 <= hi {
        x0
    } else if hi.is_finite() {
        0.5 * (lo + hi)
    } else {
        lo + s.min_growth_step
    };
    let (mut seen_neg, mut seen_pos) = (false, false);
    let mut widths = [hi - lo; 2];
    let mut last = Root {
        x,
        f: f64::NAN,
        df: f64::NAN,
        status: RootStatus::IterationLimit,
    };
    for it in 0..s.max_iterations {
        let (f, df) = eval(x);
        last = Root {
            x,
            f,
            df,
            status: RootStatus::IterationLimit,
        };
        if !f.is_finite() {
            last.status = RootStatus::NonFinite;
            return last;
        }
        let converged = RootStatus::Converged { iterations: it + 1 };
        if f.abs() <= s.f_tol {
            last.status = converged;
            return last;
        }
        if f > 0.0 {
            hi = x;
            seen_pos = true;
        } else {
            lo = x;
            seen_neg = true;
        }
        let scale = s.x_tol * (1.0 + x.abs());
        let w = hi - lo;
        if hi.is_finite() && w <= scale {
            // Collapsed: confirm an end never seen with the right sign.
            let ok = (seen_neg || eval(lo0).0 <= 0.0) && (seen_pos || eval(hi0).0 > 0.0);
            last.status = if ok { converged } else { RootStatus::NoBracket };
            return last;
        }
        let newton = x - f / df;
        let mut ok = newton.is_finite() && newton > lo && newton < hi;
        if ok && s.bisect_when_slow && it >= 2 && w > 0.5 * widths[0] {
            ok = false;
        }
        widths = [widths[1], w];
        let next = if ok {
            if (newton - x).abs() <= scale {
                last.status = converged;
                return last;
            }
            if newton > s.x_max {
                last.status = RootStatus::NoBracket;
                return last;
            }
            newton
        } else if hi.is_finite() {
            0.5 * (lo + hi)
        } else {
            let e = x + s.growth * (x - lo0).max(s.min_growth_step);
            if e.partial_cmp(&s.x_max)
                .is_none_or(std::cmp::Ordering::is_gt)
            {
                last.status = RootStatus::NoBracket;
                return last;
            }
            e
        };
        x = next;
    }
    last
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> RootSettings {
        RootSettings {
            f_tol: 1e-14,
            x_tol: 1e-15,
            ..Default::default()
        }
    }

    #[test]
    fn square_root_of_two_analytic() {
        let r = newton_bracketed(|x| (x * x - 2.0, 2.0 * x), 1.0, 0.0, 2.0, &settings());
        assert!(
            matches!(r.status, RootStatus::Converged { iterations } if iterations <= 8),
            "{:?}",
            r.status
        );
        assert!((r.x - std::f64::consts::SQRT_2).abs() < 1e-15);
    }

    #[test]
    fn arctangent_where_plain_newton_diverges() {
        // Plain Newton on atan(x − 1) from x = 4 overshoots ever further; the
        // bracket keeps it. Root: x = 1.
        let f = |x: f64| ((x - 1.0).atan(), 1.0 / (1.0 + (x - 1.0) * (x - 1.0)));
        let r = newton_bracketed(f, 4.0, -10.0, 10.0, &settings());
        assert!(r.converged(), "{:?}", r.status);
        assert!((r.x - 1.0).abs() < 1e-14);
    }

    #[test]
    fn unbounded_bracket_expands_to_the_root() {
        // f(x) = ln(x) − 5 on [1e-3, ∞): root e⁵, start far below.
        let f = |x: f64| (x.ln() - 5.0, 1.0 / x);
        let r = newton_bracketed(f, 1e-2, 1e-3, f64::INFINITY, &settings());
        assert!(r.converged(), "{:?}", r.status);
        assert!((r.x - 5f64.exp()).abs() < 1e-11 * 5f64.exp());
    }

    #[test]
    fn zero_derivative_falls_back_to_bisection() {
        // f = x³ − 1/8 with f'(0) = 0 at the start: root 0.5.
        let r = newton_bracketed(
            |x| (x * x * x - 0.125, 3.0 * x * x),
            0.0,
            -1.0,
            1.0,
            &settings(),
        );
        assert!(r.converged());
        assert!((r.x - 0.5).abs() < 1e-14);
    }

    #[test]
    fn no_sign_change_is_reported() {
        // x² + 1 > 0 everywhere: the bracket collapses onto lo, where f > 0.
        let r = newton_bracketed(|x| (x * x + 1.0, 2.0 * x), 0.5, 0.0, 1.0, &settings());
        assert_eq!(r.status, RootStatus::NoBracket);
        // Bounded function on an unbounded bracket: expansion passes x_max.
        let s = RootSettings {
            x_max: 1e12,
            ..settings()
        };
        let r = newton_bracketed(
            |x| (x.atan() - 2.0, 1.0 / (1.0 + x * x)),
            1.0,
            0.0,
            f64::INFINITY,
            &s,
        );
        assert_eq!(r.status, RootStatus::NoBracket);
        assert!(r.into_result().is_err());
    }

    #[test]
    fn iteration_limit_and_non_finite_are_reported() {
        let s = RootSettings {
            max_iterations: 2,
            ..settings()
        };
        let r = newton_bracketed(|x| (x.powi(3) - 2.0, 3.0 * x * x), 0.1, 0.0, 10.0, &s);
        assert_eq!(r.status, RootStatus::IterationLimit);
        let e = r.into_result().unwrap_err();
        assert!(e.to_string().contains("iteration limit"), "{e}");
        let r = newton_bracketed(
            |x| (if x > 0.3 { f64::NAN } else { x - 1.0 }, 1.0),
            0.5,
            0.0,
            1.0,
            &settings(),
        );
        assert_eq!(r.status, RootStatus::NonFinite);
    }

    #[test]
    fn root_on_the_lower_end_is_converged() {
        // f(x) = x on [0, 1]: f(lo) = 0 exactly.
        let r = newton_bracketed(
            |x| (x, 1.0),
            0.7,
            0.0,
            1.0,
            &RootSettings {
                f_tol: 0.0,
                ..settings()
            },
        );
        assert!(r.converged(), "{:?}", r.status);
        assert!(r.x.abs() < 2e-15);
    }

    #[test]
    fn agrees_with_brute_force_on_monotone_polynomials() {
        // p(x) = a x + b x³ + c x⁵ − t with a, b, c > 0 is increasing; the root in
        // [0, 2] is located by brute force: a 2·10⁵-point sign scan, then 60
        // bisections of the sign-change cell.
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..200 {
            let (a, b, c) = (0.01 + rnd(), 0.01 + rnd(), 0.01 + 3.0 * rnd());
            let p = |x: f64| a * x + b * x.powi(3) + c * x.powi(5);
            let t = p(2.0) * (0.01 + 0.98 * rnd());
            let f = |x: f64| (p(x) - t, a + 3.0 * b * x * x + 5.0 * c * x.powi(4));
            let n = 200_000;
            let k = (0..n)
                .find(|&k| f((k + 1) as f64 * 2.0 / n as f64).0 > 0.0)
                .unwrap();
            let (mut l, mut h) = (k as f64 * 2.0 / n as f64, (k + 1) as f64 * 2.0 / n as f64);
            for _ in 0..60 {
                let m = 0.5 * (l + h);
                if f(m).0 > 0.0 {
                    h = m
                } else {
                    l = m
                }
            }
            let r = newton_bracketed(
                f,
                2.0 * rnd(),
                0.0,
                2.0,
                &RootSettings {
                    f_tol: 0.0,
                    ..settings()
                },
            );
            assert!(r.converged(), "{:?}", r.status);
            assert!(
                (r.x - 0.5 * (l + h)).abs() < 1e-12,
                "{} vs {}",
                r.x,
                0.5 * (l + h)
            );
        }
    }

    #[test]
    fn slow_bracket_guard_bounds_the_work_with_a_poor_derivative() {
        // f' reported ten times too large: plain Newton gains a factor 0.9 per
        // step (≈ 330 steps to 1e-15); with the guard the bracket halves at
        // least every three steps (≤ 3 · 50 steps).
        let f = |x: f64| (x - 0.3, 10.0);
        let plain = newton_bracketed(f, 0.9, 0.0, 1.0, &settings());
        assert_eq!(plain.status, RootStatus::IterationLimit);
        let guarded = RootSettings {
            bisect_when_slow: true,
            ..settings()
        };
        let r = newton_bracketed(f, 0.9, 0.0, 1.0, &guarded);
        assert!(
            matches!(r.status, RootStatus::Converged { iterations } if iterations <= 150),
            "{r:?}"
        );
        assert!((r.x - 0.3).abs() <= 2e-14, "{r:?}");
    }
}
