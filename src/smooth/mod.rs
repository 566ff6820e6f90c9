//! The QP thickness stage: per-column upper-layer thicknesses that make the
//! static contact forces as uniform as possible with a smooth, manufacturable
//! profile (docs/model.md §3, "optionally per-column thicknesses").
//!
//! - [`qp`]: a dense convex QP solved with clarabel (`Ax + s = b`, zero and
//!   non-negative cones), status as data;
//! - [`sqp`]: the sequential QP — finite-difference force sensitivities of the
//!   exact static solve, `min ‖F + JΔ − F̄‖² + λ‖D₂(t+Δ)‖²` under thickness
//!   bounds, a slope limit, a height limit and a trust region, re-simulated
//!   until the improvement stalls; a step that makes the design less uniform
//!   is never accepted;
//! - [`surface`]: the same loop on a whole-seat design, the contour smoothed
//!   in two dimensions (slope limits and second differences both ways).

pub mod qp;
pub mod sqp;
pub mod surface;

pub use qp::{solve_qp, DenseQp, NormBound, QpError, QpOutcome, QpStatus};
pub use sqp::{
    roughness, smooth_design, smooth_with_stencil, SmoothError, SmoothOptions, SmoothPoint,
    SmoothResult, SmoothStep, SmoothStop, Stencil,
};
