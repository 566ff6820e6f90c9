//! The local dynamics: the half pelvis over the loaded strip pressing soft
//! tissue into a cushion of Voigt columns (docs/model.md §2.3, paper §2.2).
//!
//! Absolute vertical coordinates, positive up, zero in the unloaded
//! just-touching geometry:
//!
//! ```text
//! M_Is1 ẍ1    = −K_b(x1 − x2) − C_b(ẋ1 − ẋ2) − M_Is1 g
//! M_Is2 ẍ2    = Σ F_T,i + K_b(x1 − x2) + C_b(ẋ1 − ẋ2) − M_Is2 g
//! m_U,i ẍ_U,i = N_U,i − F_T,i − m_U,i g
//! m_L,i ẍ_L,i = N_L,i − N_U,i − m_L,i g
//! δ_T,i = x_U,i − x2 − D_i,  δ_U,i = x_L,i − x_U,i,  δ_L,i = x_s − x_L,i
//! ```
//!
//! Every element only pushes: its force is `max(0, elastic + viscous)` while
//! `δ > 0`, else 0. The seat moves with `ẍ_s = a sin ωt`.
//!
//! - [`system`]: the assembled [`ContactSystem`] of one occupant on one design;
//! - [`elements`]: element force laws with their tangents;
//! - [`statics`]: static equilibrium and its report (sink, forces, PMR, CV);
//! - [`linear`]: the linearised frequency response and contact resonance;
//! - [`resonance`]: a sweep's maximum, interior (a resonance) or at a band edge;
//! - [`nonlinear`]: time integration to a steady cycle and harmonic sweeps;
//! - [`integrator`]: the SDIRK2 stepper with condensed Newton and contact-closing location;
//! - `fast_law`: the analytic foam law with its powers specialised, for hot loops;
//! - [`harmonic`]: the harmonic driver (cycle statistics, steady-state test);
//! - [`harmonic_balance`]: the periodic response by harmonic balance with
//!   continuation (turning points, stability), beside the time integration;
//! - [`time_history`]: the sampled-input driver;
//! - [`dynamics_error`]: why an integration failed and the errors of the two drivers;
//! - [`uniformity`]: PMR, CV and the contact count of a force distribution.
//!
//! Dependencies run one way: [`nonlinear`] (sweeps) calls [`harmonic`] and
//! [`time_history`] (each holding its options and result types), which call
//! [`integrator`]; [`statics`] calls `statics_newton` and `statics_bracketed`,
//! which share `statics_column`. [`dynamics_error`] is the bottom: the
//! integrator, the drivers and [`ContactError`] use its types, and it uses
//! none of theirs.

pub mod dynamics_error;
pub mod elements;
pub(crate) mod fast_law;
pub mod harmonic;
pub mod harmonic_balance;
pub mod integrator;
pub mod linear;
pub mod nonlinear;
pub mod nonlinear_peak;
pub mod resonance;
pub mod statics;
mod statics_bracketed;
mod statics_column;
mod statics_newton;
pub mod system;
pub mod time_history;
pub mod uniformity;

pub use linear::{LinearModel, LinearSweep};
pub use resonance::{BandEdge, Resonance};
pub use statics::{StaticFlags, StaticReport, StaticSolution};
pub use system::{Column, ContactError, ContactSystem, Piece};
pub use uniformity::Uniformity;
