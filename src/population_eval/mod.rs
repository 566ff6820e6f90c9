//! A design evaluated for every member of a [`crate::population::Population`],
//! and the worst case over them, each measure with the member it belongs to:
//!
//! - [`contact`]: per-member static equilibrium and linearised contact
//!   resonance ([`contact::evaluate_population`], [`contact::PopulationEvaluation`]);
//! - [`comfort`]: per-member whole-body vibration comfort, SEAT, weighted
//!   r.m.s. and VDV ([`comfort::evaluate_comfort`], [`comfort::ComfortEvaluation`]);
//! - [`surface`]: a surface design for every member's occupant surface
//!   ([`surface::evaluate_surface_population`], [`surface::SurfacePopulationEvaluation`]).
//!
//! The results are plain data; their CSV tables and plots are drawn by
//! [`crate::report::population_export`] and [`crate::report::population_plots`].

pub mod comfort;
pub mod contact;
pub mod surface;
