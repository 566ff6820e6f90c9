//! The design search (docs/model.md §3). The design space is cut into
//! families (a context of geometry and layers, with a material set); the
//! exact static stage proves each family's least static PMR over its
//! per-column material assignments, or a bound that prunes it; the best
//! family optima become candidates, which are scored at increasing fidelity,
//! smoothed by the QP stage, ranked and exported.
//!
//! Which file holds what, from the bottom up (each file imports only from
//! files above it in this list, never back; the files named without a link
//! are `pub(crate)`, the search's own machinery):
//!
//! - [`spec`]: the search specification (TOML, embedded default);
//! - [`space`]: contexts, families, candidates, the assignment rules and their counts;
//! - `chain`: one column's stack at rest, exact and tabulated;
//! - [`bottleneck`]: the exact static stage and its proof;
//! - [`evaluate`]: full static, linearised and nonlinear evaluation;
//! - [`objectives`], `constraints`: what is scored and what is excluded;
//! - `rank`, `pareto`: the ranking order, the front;
//! - [`state`]: plain data — the checkpointed [`SearchState`], the results
//!   ([`SearchResult`], [`state::RankedDesign`], [`Certificate`],
//!   [`state::ParetoEntry`]), the stage names, [`state::Shard`], the errors;
//! - [`setup`]: [`SearchSetup`], everything derived from spec, library and
//!   occupant (families, chains, evaluator, fingerprints);
//! - `memory`: the memory a search needs, estimated before it starts;
//! - [`observer`]: the [`SearchObserver`] (progress, stop, checkpoint, notes)
//!   and the stages' [`observer::Runner`];
//! - `stages`: the stages themselves (exact, static, linear, smooth,
//!   nonlinear) and the final ranking;
//! - `driver`: [`run_search`], which runs the stages in order;
//! - [`shard`]: shards of the exact stage and of the sweeps, and their exact merge;
//! - [`robust_bnb`]: the population search's branch and bound over
//!   families and column prefixes, every member's bound at each node;
//! - [`robust`]: the robust search, for a population of occupants: the
//!   design whose aggregate PMR over the members is least, with its bound;
//! - [`run`]: [`run::run_whole`], a whole search from a validated spec
//!   (library, occupant, setup, stages, population), for callers such as the CLI;
//! - [`surface`]: the surface search: candidates as surface designs, the
//!   reference cushions on a surface, buildable regions designs.
//!
//! The files of the output folder (ranking.json, pareto.json, shard.json,
//! checkpoint.json, …) are read and written by [`crate::io::search_folder`];
//! the plots by [`crate::report::search_plots`].
//!
//! Fidelities, lowest first: `static` (full static solve), `linear`,
//! `nonlinear`; every ranked design states its own.

pub mod bottleneck;
pub(crate) mod chain;
pub(crate) mod constraints;
pub(crate) mod driver;
pub(crate) mod drops;
pub mod evaluate;
pub(crate) mod joint;
pub(crate) mod memory;
pub mod objectives;
pub mod observer;
pub(crate) mod pareto;
pub(crate) mod rank;
pub mod robust;
pub mod robust_bnb;
pub mod run;
pub mod set_screen;
pub mod setup;
pub mod shard;
pub mod space;
pub mod spec;
pub(crate) mod stages;
pub mod state;
pub mod surface;

pub use driver::run_search;
pub use observer::{Control, NoObserver, Progress, SearchObserver};
pub use setup::SearchSetup;
pub use spec::{SearchSpec, ValidSpec};
pub use state::{Certificate, RunOutcome, SearchError, SearchResult, SearchState, Stage};
