//! The design search (docs/model.md §3). The design space is cut into
//! families (a context of geometry and layers, with a material set); the
//! exact static stage proves each family's least static PMR over its
//! per-column material assignments, or a bound that prunes it; the best
//! family optima become candidates, which are scored at increasing fidelity,
//! smoothed by the QP stage, ranked and exported.
//!
//! - [`spec`]: the search specification (TOML, embedded default);
//! - [`space`]: contexts, families, candidates, the assignment rules and their counts;
//! - [`chain`]: one column's stack at rest, exact and tabulated;
//! - [`bottleneck`]: the exact static stage and its proof;
//! - [`evaluate`]: full static, linearised and nonlinear evaluation;
//! - [`objectives`], [`constraints`]: what is scored and what is excluded;
//! - [`rank`], [`pareto`]: the ranking order, the front;
//! - [`driver`], [`stages`]: the pipeline of stages with observers and checkpoints;
//! - [`checkpoint`]: the checkpoint format;
//! - [`shard`]: shards of the exact stage and of the nonlinear sweeps, and their exact merge;
//! - [`population`]: the search for a population of occupants, with its bound;
//! - [`crate::report::search_export`], [`crate::report::search_plots`]: ranking.json/csv, pareto.json, design files and
//!   SVG plots (the I/O edge; the files live in `src/report/`).
//!
//! Fidelities, lowest first: `static` (full static solve), `linear`,
//! `nonlinear`; every ranked design states its own.

pub mod bottleneck;
pub mod chain;
pub mod checkpoint;
pub mod constraints;
pub mod driver;
pub mod evaluate;
pub mod objectives;
pub mod pareto;
pub mod population;
pub mod rank;
pub mod shard;
pub mod space;
pub mod spec;
pub mod stages;

pub use driver::{
    run_search, Certificate, Control, NoObserver, Progress, RunOutcome, SearchObserver,
    SearchResult, SearchSetup, SearchState, Stage,
};
pub use spec::{SearchSpec, ValidSpec};
