//! A whole search from a validated spec, for callers such as the CLI:
//! the memory check, the setup, the stages ([`super::run_search`]) and,
//! when the spec names a population, the robust stage over its members
//! ([`super::robust`]). Inputs arrive loaded (values, not paths);
//! progress, notes and checkpoints go through the caller's
//! [`SearchObserver`]; nothing here touches files or the terminal.

use super::memory::{check, estimate, MemoryEstimate};
use super::observer::SearchObserver;
use super::robust::{search_population_on_cells, PopulationOutcome};
use super::setup::SearchSetup;
use super::state::{RunOutcome, SearchError, SearchState, Shard, Stage};
use super::ValidSpec;
use crate::cushion::Design;
use crate::materials::MaterialLibrary;
use crate::occupant::Occupant;
use crate::population::Population;
use crate::smooth::Stencil;

/// What a search runs on, loaded.
#[derive(Debug, Clone)]
pub struct SearchInputs {
    /// The material library (the spec's `materials_dir`, or the embedded one).
    pub library: MaterialLibrary,
    /// The occupant of the search (the spec's occupant file, or the embedded reference).
    pub occupant: Occupant,
    /// The reference designs reported beside the ranking.
    pub references: Vec<Design>,
    /// The population of the spec's `[population]` (None: none).
    pub population: Option<Population>,
    /// Which of the occupant's columns neighbour which, for the QP stage
    /// (None: the strip's chain; a surface search gives its grid's,
    /// [`crate::smooth::surface::surface_stencil`]).
    pub stencil: Option<Stencil>,
    /// For a surface search over a population: per member, the search
    /// occupant's column whose stack each of the member's columns (covered
    /// cells) takes ([`super::robust::search_population_on_cells`]); None
    /// for a strip search.
    pub member_cells: Option<Vec<Vec<usize>>>,
    /// A surface grid's mirror factor (2 on a half seat, 1 on a full one),
    /// for the seat resonance's peak force
    /// ([`super::evaluate::ResonanceMeasure::TotalForce`]); None for a strip.
    pub seat_mirror: Option<f64>,
}

/// How a search runs.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions {
    /// The shard of the families this run solves (None: all).
    pub shard: Option<Shard>,
    /// Stop once the nonlinear targets are fixed (a screened merge).
    pub screen_only: bool,
    /// The memory the search may use \[bytes\], and what sets it (a flag,
    /// the machine's available memory); None: no limit.
    pub max_memory: Option<(u64, &'static str)>,
}

/// A run's outcome with what made it.
#[derive(Debug)]
pub struct SearchRun {
    /// The setup (families, chains, evaluator, fingerprints).
    pub setup: SearchSetup,
    /// The state at the end of the run (what the last checkpoint holds).
    pub state: SearchState,
    /// How it ended.
    pub outcome: RunOutcome,
    /// The population stage's outcome, when the search finished and the
    /// spec names a population.
    pub population: Option<PopulationOutcome>,
    /// The memory estimate the run was checked against.
    pub memory: MemoryEstimate,
}

/// Runs a whole search of `spec` on `inputs`: refuses it when its memory
/// estimate exceeds `options.max_memory` (`search::memory`), builds the
/// setup, takes the starting state from `initial` (a fresh state, a
/// resumed checkpoint or a merge of shards), runs the stages and then the
/// population stage.
pub fn run_whole<E: From<SearchError>>(
    spec: &ValidSpec,
    inputs: SearchInputs,
    options: RunOptions,
    initial: impl FnOnce(&SearchSetup) -> Result<SearchState, E>,
    obs: &mut dyn SearchObserver,
) -> Result<SearchRun, E> {
    let memory = estimate(spec, &inputs.library, &inputs.occupant);
    if let Some((limit, what)) = options.max_memory {
        check(&memory, limit, what).map_err(SearchError::Memory)?;
    }
    let mut setup = SearchSetup::for_shard(
        spec.clone(),
        inputs.library,
        inputs.occupant,
        inputs.references,
        options.shard,
    )?;
    setup.screen_only = options.screen_only;
    if let Some(st) = inputs.stencil {
        setup.set_stencil(st)?;
    }
    if let Some(m) = inputs.seat_mirror {
        setup.set_seat_mirror(m)?;
    }
    let mut state = initial(&setup)?;
    let outcome = super::run_search(&setup, &mut state, obs)?;
    let population = match (&outcome, &setup.spec.population, &inputs.population) {
        (RunOutcome::Finished(result), Some(ps), Some(pop)) => {
            obs.stage_started(Stage::Population, 1);
            obs.note(&format!(
                "population '{}': {} members, objective {}",
                pop.name,
                pop.members.len(),
                ps.objective
            ));
            Some(search_population_on_cells(
                &setup,
                &state,
                result,
                pop,
                ps.objective,
                inputs.member_cells.as_deref(),
                obs,
            )?)
        }
        _ => None,
    };
    Ok(SearchRun {
        setup,
        state,
        outcome,
        population,
        memory,
    })
}
