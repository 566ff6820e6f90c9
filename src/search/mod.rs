//! The design search (MODEL.md §3): enumerate cushion designs, assign
//! materials per column, score them at increasing fidelity, smooth the best
//! with the QP stage, rank them and export the ranked layouts.
//!
//! - [`spec`]: the search specification (TOML, embedded default);
//! - [`space`]: families, zone and free assignments, candidates, pruning;
//! - [`screen`]: the tabulated static screen every candidate gets;
//! - [`evaluate`]: exact static, linearised and nonlinear evaluation;
//! - [`objectives`], [`constraints`]: what is scored and what is excluded;
//! - [`exhaustive`], [`anneal`]: enumeration and simulated annealing;
//! - [`rank`], [`pareto`]: order-independent pools, the ranking, the front;
//! - [`driver`]: the staged loop with observers and checkpoints;
//! - [`checkpoint`]: atomic JSON checkpoints;
//! - [`crate::report::search_export`], [`crate::report::search_plots`]: ranking.json/csv, pareto.json, design files and
//!   SVG plots (the I/O edge; the files live in `src/report/`).
//!
//! Fidelities, lowest first: `screen` (tabulated static), `static` (exact),
//! `linear`, `nonlinear`; every ranked design states its own.

pub mod anneal;
pub mod checkpoint;
pub mod constraints;
pub mod driver;
pub mod evaluate;
pub mod exhaustive;
pub mod objectives;
pub mod pareto;
pub mod rank;
pub mod screen;
pub mod space;
pub mod spec;


pub use driver::{run_search, Control, NoObserver, Progress, RunOutcome, SearchObserver, SearchResult, SearchSetup, SearchState, Stage};
pub use spec::{default_spec, parse_spec, SearchSpec};
