//! One surface design solved on one occupant surface: the static
//! equilibrium with its pressure map and measures, and the linearised
//! response with the resonances and the dynamic map (docs/surface.md §5).
//!
//! Two resonances are reported. The strip's contact resonance (the
//! frequency of the largest cell amplitude `max_k |F̂_k|`) keeps the strip's
//! definition, so that the strip embedded as a surface gives the strip's
//! value. On a seat pan of hundreds of small cells, the largest single-cell
//! amplitude is often a lightly loaded cell whose tissue damping dominates
//! at low frequency, and it can peak at the band's lower edge; the
//! resonance of the whole seat is then read off the total contact force
//! `|Σ F̂_k|` (the apparent mass on the seat pan), whose maximum is the
//! body's bounce on the cushion. The dynamic map is `|F̂_k| / A` at that
//! frequency.

use super::design::SurfaceDesign;
use super::occupant::OccupantSurface;
use super::shape::STRIP_DEPTH_M;
use super::system::{on_grid, pressure_map, strip_band_share, surface_system, SurfaceSystemError};
use crate::contact::statics::{solve_static, PA_PER_MMHG};
use crate::contact::{
    ContactSystem, LinearModel, LinearSweep, Resonance, StaticReport, StaticSolution,
};
use crate::materials::MaterialLibrary;
use crate::pressure::map::{MapError, MapMeasures, PressureMap};

pub use crate::contact::linear::Band;

/// The linearised results of a surface run.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceLinear {
    /// The sweep (per-cell amplitudes, the strip's contact resonance).
    pub sweep: LinearSweep,
    /// Resonance of the total contact force `|Σ F̂_k|`.
    pub seat_resonance: Resonance,
    /// `|Σ F̂_k|` per frequency of the sweep [N per m/s²] (both halves on a half seat).
    pub total_force_n_per_ms2: Vec<f64>,
    /// Dynamic pressure amplitude per grid cell at the seat resonance's
    /// frequency [kPa per m/s²], whole seat.
    pub dynamic_map: PressureMap,
}

/// A surface design solved on an occupant surface.
#[derive(Debug, Clone)]
pub struct SurfaceRun {
    /// The occupant surface.
    pub surface: OccupantSurface,
    /// The design.
    pub design: SurfaceDesign,
    /// The contact system (one column per covered cell).
    pub system: ContactSystem,
    /// The static equilibrium.
    pub statics: StaticSolution,
    /// Its report.
    pub report: StaticReport,
    /// The static pressure map, whole seat.
    pub map: PressureMap,
    /// Its measures (`None` when no cell reaches the contact threshold).
    pub measures: Option<MapMeasures>,
    /// Share of the load on the 48 mm band through the tuberosities.
    pub strip_band_share: f64,
    /// The linearised response, when asked.
    pub linear: Option<SurfaceLinear>,
}

/// Why a surface run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SurfaceRunError {
    /// The system could not be assembled.
    #[error(transparent)]
    System(#[from] SurfaceSystemError),
    /// A solve failed.
    #[error(transparent)]
    Contact(#[from] crate::contact::ContactError),
    /// The map has unusable values.
    #[error(transparent)]
    Map(MapError),
}

/// Solves `design` on `surface`: static equilibrium, map and measures, and
/// the linearised response over `band` when given.
pub fn run_surface(
    surface: &OccupantSurface,
    design: &SurfaceDesign,
    library: &MaterialLibrary,
    densification_strain: f64,
    band: Option<Band>,
) -> Result<SurfaceRun, SurfaceRunError> {
    let system = surface_system(surface, design, library)?;
    let statics = solve_static(&system)?;
    let report = statics.report(&system, densification_strain);
    let map = pressure_map(surface, &statics.column_forces_n);
    let measures = match map.measures(surface.thigh_from_m) {
        Ok(m) => Some(m),
        Err(MapError::NoContact) => None,
        Err(e) => return Err(SurfaceRunError::Map(e)),
    };
    let share = strip_band_share(surface, &statics.column_forces_n, STRIP_DEPTH_M);
    let linear = match band {
        None => None,
        Some(b) => {
            let lm = LinearModel::new(&system, &statics);
            let sweep = lm.sweep(b.f_min_hz, b.f_max_hz, b.f_step_hz)?;
            let seat_resonance = lm.total_force_resonance(b.f_min_hz, b.f_max_hz, b.f_step_hz)?;
            let mirror = surface.grid.symmetry.mirror_factor();
            let total = sweep
                .frequencies_hz
                .iter()
                .map(|&f| mirror * lm.total_force_amplitude(f))
                .collect();
            let mut amps = vec![0.0; system.n_columns()];
            lm.amplitudes_into(seat_resonance.peak_frequency_hz(), &mut amps);
            let a = surface.grid.cell_area_m2();
            let kpa: Vec<f64> = amps.iter().map(|f| f / a / 1e3).collect();
            let dynamic_map = PressureMap::mirrored(&surface.grid, &on_grid(surface, &kpa, 0.0));
            Some(SurfaceLinear {
                sweep,
                seat_resonance,
                total_force_n_per_ms2: total,
                dynamic_map,
            })
        }
    };
    Ok(SurfaceRun {
        surface: surface.clone(),
        design: design.clone(),
        system,
        statics,
        report,
        map,
        measures,
        strip_band_share: share,
        linear,
    })
}

impl SurfaceRun {
    /// Static contact pressure of column `i` \[mmHg\].
    pub fn pressure_mmhg(&self, i: usize) -> f64 {
        self.statics.column_forces_n[i].max(0.0) / self.surface.grid.cell_area_m2() / PA_PER_MMHG
    }
}
