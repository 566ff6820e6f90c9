//! Bounded least squares by multi-start Levenberg–Marquardt, shared by the
//! apparent-mass fit ([`mod@crate::body::fit`]), the material-curve fit
//! ([`crate::materials::fit`]), the datasheet conversion and the model
//! calibration ([`crate::calibrate`]).
//!
//! `levenberg-marquardt` on nalgebra; seeded log-normal multi-start; the
//! best start wins; a box on every parameter.
//! A parameter `p ∈ [lo, hi]` (`0 < lo < hi`) is written as
//!
//! ```text
//! ln p = ln lo + (ln hi − ln lo) · σ(θ),   σ(θ) = 1 / (1 + e^−θ)
//! ```
//!
//! so the unconstrained LM variable `θ` maps onto the box and positivity
//! holds by construction. The Jacobian is the model's analytic one in `ln p`
//! ([`Residuals::jacobian_log`]) times `d ln p/dθ = (ln hi − ln lo) σ(1 − σ)`
//! where the model gives one, else by central differences in `θ` (the
//! problems here have 1–6 parameters). The result says whether LM met
//! its convergence test ([`Status`]) and which parameters ended on a bound.

pub mod bounded_lm;

pub use bounded_lm::{fit_bounded, Bound, BoundedFit, LmOptions, Residuals, Status};
