//! Integration tests of the library, and of the commands built on one part
//! of it, one module per topic (`cargo test --test library shard::` runs
//! one of them).

#[path = "../util/mod.rs"]
mod util;

mod body_guidelines;
mod calibrate;
mod comfort;
mod contact_dynamics;
mod contact_guidelines;
mod contact_integrator;
mod dxf_audit;
mod guidelines;
mod harmonic_balance;
mod material_fit;
mod nonlinear_peak;
mod population;
mod population_bnb;
mod population_search;
mod pressure_mat;
mod properties;
mod search;
mod set_pruning;
mod shard;
mod surface;
mod surface_population;
mod surface_search;
mod surface_smooth;
mod vibration_record;
mod workshop;
