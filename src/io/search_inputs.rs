//! The inputs of a search spec, loaded (the one loader `cushion search` and
//! the Python package share): the material library, the occupant, the
//! reference designs and the population of its `[population]`; for a
//! surface search (`space.surface`) the occupant surface too, whose
//! contact occupant is the search's occupant, with the grid's smoothing
//! stencil, the strip's reference designs extruded on its grid and, for a
//! population, each member's scaled surface on the search's grid
//! (docs/search.md, "A population over occupant surfaces").

use super::defaults;
use super::error::InputError;
use crate::population::Population;
use crate::search::run::SearchInputs;
use crate::search::SearchSpec;
use crate::surface::OccupantSurface;
use std::path::Path;

/// The inputs of `spec` (see the module docs); the occupant surface of a
/// surface search beside them.
pub fn load_search_inputs(
    spec: &SearchSpec,
) -> Result<(SearchInputs, Option<OccupantSurface>), InputError> {
    let library = defaults::library_or_embedded(spec.materials_dir.as_deref().map(Path::new))?;
    let what = format!("spec '{}'", spec.name);
    if spec.space.is_surface() {
        let surface = super::surface_search_file::load_search_surface(spec, &what)?;
        let references =
            crate::search::surface::reference_designs(&surface, &defaults::reference_designs());
        let (population, member_cells) = match &spec.population {
            None => (None, None),
            Some(ps) => {
                let (pop, cells) = surface_population(spec, &ps.file, &surface)?;
                (Some(pop), Some(cells))
            }
        };
        return Ok((
            SearchInputs {
                library,
                occupant: surface.occupant.clone(),
                references,
                population,
                member_cells,
                stencil: Some(crate::smooth::surface::surface_stencil(&surface)),
                seat_mirror: Some(surface.grid.symmetry.mirror_factor()),
            },
            Some(surface),
        ));
    }
    let occupant = match &spec.occupant {
        Some(p) => super::occupant_file::load_occupant(Path::new(p))?,
        None => defaults::reference_occupant(),
    };
    let population = match &spec.population {
        Some(ps) => Some(super::population_file::load_population(
            &ps.file, &occupant,
        )?),
        None => None,
    };
    Ok((
        SearchInputs {
            library,
            occupant,
            references: defaults::reference_designs(),
            population,
            stencil: None,
            member_cells: None,
            seat_mirror: None,
        },
        None,
    ))
}

/// The population of a surface spec: every member's occupant surface
/// scaled from the spec's body shape on the search's grid, and per member
/// the search column whose stack each of its covered cells takes (the
/// nearest covered cell of the search's surface).
fn surface_population(
    spec: &SearchSpec,
    file: &Path,
    surface: &OccupantSurface,
) -> Result<(Population, Vec<Vec<usize>>), InputError> {
    let what = format!("spec '{}'", spec.name);
    let shape = super::surface_search_file::search_shape(spec, &what)?;
    let mut pop = super::population_file::load_population_or_percentiles(file, &shape.strip)?;
    let near = crate::search::surface::nearest_columns(surface);
    let mut cells = Vec::with_capacity(pop.len());
    for m in &mut pop.members {
        let s = crate::population_eval::surface::member_surface(&shape, m, surface.grid).map_err(
            |e| InputError::Parse {
                file: file.display().to_string(),
                reason: format!("member '{}': {e} on the search's grid", m.label),
            },
        )?;
        cells.push(s.cell_of_column.iter().map(|&k| near[k]).collect());
        m.occupant = s.occupant;
    }
    Ok((pop, cells))
}
