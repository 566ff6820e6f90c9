//! The output folder of a surface search (docs/search.md, "The surface
//! search"): the strip search's ranking, certificate and front
//! ([`super::search_export::write_search_exports`], one column per covered
//! cell), with the top designs written as surface design files that
//! `cushion simulate` reads, their static pressure maps, and the regions
//! stage's design and certificate gap when the spec asks for regions.
//!
//! - `designs/rank-NN.toml`: surface design files (a material per cell,
//!   inline grids, rows back to front);
//! - `plots/pressure-map-rank-NN.svg`: the static map of each, whole seat;
//! - with `assignment = "regions"`: `regions.json` (the per-cell bound, the
//!   best regions design found, its gap and pieces) and
//!   `designs/regions.toml` (the pieces as `[[region]]` rectangles over a
//!   base material per layer).
//!
//! The strip's cutting lists, DXF drawings and cross-section plots are not
//! written for surfaces.

use super::search_export::{design_file_name, write_search_exports};
use crate::io::surface_search_file::surface_design_toml;
use crate::materials::MaterialLibrary;
use crate::search::spec::SearchSpec;
use crate::search::state::SearchResult;
use crate::search::surface::{to_surface_design, RegionsOutcome};
use crate::surface::simulate::run_surface;
use crate::surface::OccupantSurface;
use anyhow::Context;
use std::path::Path;

fn write(p: &Path, text: &str) -> anyhow::Result<()> {
    if let Some(d) = p.parent() {
        std::fs::create_dir_all(d).with_context(|| format!("{}: cannot create", d.display()))?;
    }
    std::fs::write(p, text).with_context(|| format!("{}: cannot write", p.display()))
}

/// Writes the results of a finished surface search of `spec` on `surface`
/// into `dir` (see the module docs); `regions` is the regions stage's
/// outcome, when the spec asks for regions.
pub fn write_surface_search_folder(
    dir: &Path,
    spec: &SearchSpec,
    result: &SearchResult,
    surface: &OccupantSurface,
    lib: &MaterialLibrary,
    regions: Option<&RegionsOutcome>,
    population: Option<&crate::search::robust::PopulationOutcome>,
) -> anyhow::Result<()> {
    let k = spec.top_k;
    write_search_exports(dir, result, &surface.occupant, lib, k)?;
    for r in result.ranking.iter().take(k) {
        let name = format!("{}-rank-{:02}", result.name, r.rank);
        let desc = format!(
            "surface search '{}' rank {}: {} ({:?}), score {:.4} ({}), static PMR {:.4}",
            result.name,
            r.rank,
            r.family,
            r.evaluation.origin,
            r.evaluation.score,
            r.evaluation.fidelity.as_str(),
            r.evaluation.objectives.statics.static_pmr
        );
        let d = to_surface_design(&r.evaluation.candidate, surface, lib, &name, &desc);
        let head = format!(
            "{desc}\nsimulate with: cushion simulate {}{}",
            design_file_name(r.rank),
            spec.occupant
                .as_ref()
                .map(|o| format!(" --occupant {o}"))
                .unwrap_or_default()
        );
        write(
            &dir.join(design_file_name(r.rank)),
            &surface_design_toml(&d, None, &head),
        )?;
        let run = run_surface(surface, &d, lib, spec.constraints.max_foam_strain, None)
            .with_context(|| format!("{name}: static map"))?;
        let svg =
            super::pressure_map::static_map_svg(&run, super::pressure_map::DEFAULT_SCALE_MMHG)
                .map_err(|e| anyhow::anyhow!("{name}: pressure map: {e}"))?;
        write(
            &dir.join(format!("plots/pressure-map-rank-{:02}.svg", r.rank)),
            &svg,
        )?;
    }
    if let Some(reg) = regions {
        let json = serde_json::to_value(reg).expect("the regions outcome serialises");
        write(
            &dir.join("regions.json"),
            &crate::report::finite::to_json_string(&json)
                .map_err(|e| anyhow::anyhow!("regions.json: {e}"))?,
        )?;
        if let (Some(b), Some(pieces)) = (&reg.best, reg.pieces(lib)) {
            let name = format!("{}-regions", result.name);
            let desc = format!(
                "surface search '{}': best regions design found (at most {} pieces per layer, each at least {} mm across), static PMR {:.4}; per-cell lower bound {:.4}, gap {:.4} (heuristic, not proven optimal)",
                result.name,
                reg.max_pieces,
                reg.min_piece_mm,
                b.static_pmr,
                reg.per_cell_lower_bound,
                reg.gap.unwrap_or(f64::NAN)
            );
            let d = to_surface_design(&b.candidate, surface, lib, &name, &desc);
            write(
                &dir.join("designs/regions.toml"),
                &surface_design_toml(&d, Some(&pieces), &desc),
            )?;
        }
    }
    if let Some(p) = population {
        super::search_export::write_population_exports(dir, p)?;
        if let Some(b) = p.ranking.first() {
            let name = format!("{}-population", result.name);
            let desc =
                format!(
                "surface search '{}' over population '{}': robust rank 1, {}, aggregate ({}) {:.4}",
                result.name, p.population, b.family, p.certificate.objective, b.aggregate_static_pmr
            );
            let d = to_surface_design(&b.candidate, surface, lib, &name, &desc);
            write(
                &dir.join("designs/population-01.toml"),
                &surface_design_toml(&d, None, &desc),
            )?;
        }
    }
    Ok(())
}
