//! Per-occupant exports of a design over a population: the CSV tables (one
//! row per design and member, units in the column names). The JSON is the
//! serialised [`PopulationEvaluation`] / [`ComfortEvaluation`].

use crate::population_eval::comfort::ComfortEvaluation;
use crate::population_eval::contact::PopulationEvaluation;
use crate::population_eval::surface::SurfacePopulationEvaluation;
use serde::Serialize;

#[derive(Serialize)]
struct Row<'a> {
    design: &'a str,
    label: &'a str,
    sex: &'a str,
    body_mass_kg: f64,
    hip_breadth_mm: f64,
    seated_mass_kg: f64,
    weight_n: f64,
    total_force_n: f64,
    sink_mm: f64,
    pmr: f64,
    cv: f64,
    peak_force_n: f64,
    peak_pressure_kpa: f64,
    contact_columns: usize,
    max_tissue_compression: f64,
    resonance_hz: Option<f64>,
    resonance_outside_band: bool,
    peak_dynamic_force_n_per_ms2: f64,
    flags: String,
}

/// The per-member CSV of `evals` (an empty `resonance_hz` cell: outside the band;
/// `flags` separated by `;`).
pub fn population_csv(evals: &[PopulationEvaluation]) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for e in evals {
        for m in &e.members {
            w.serialize(Row {
                design: &e.design,
                label: &m.label,
                sex: m.sex.map_or("", |s| s.as_str()),
                body_mass_kg: m.body_mass_kg,
                hip_breadth_mm: m.hip_breadth_mm,
                seated_mass_kg: m.seated_mass_kg,
                weight_n: m.weight_n,
                total_force_n: m.total_force_n,
                sink_mm: m.sink_mm,
                pmr: m.pmr,
                cv: m.cv,
                peak_force_n: m.peak_force_n,
                peak_pressure_kpa: m.peak_pressure_kpa,
                contact_columns: m.contact_columns,
                max_tissue_compression: m.max_tissue_compression,
                resonance_hz: m.resonance_hz,
                resonance_outside_band: m.resonance_outside_band,
                peak_dynamic_force_n_per_ms2: m.peak_dynamic_force_n_per_ms2,
                flags: m.flags.join(";"),
            })?;
        }
    }
    super::csv_text::writer_text(w)
}

#[derive(Serialize)]
struct SurfaceRow<'a> {
    design: &'a str,
    label: &'a str,
    sex: &'a str,
    body_mass_kg: f64,
    hip_breadth_mm: f64,
    buttock_popliteal_length_mm: Option<f64>,
    seated_mass_kg: f64,
    covered_cells: usize,
    weight_n: f64,
    total_force_n: f64,
    load_n: f64,
    sink_mm: f64,
    pmr: f64,
    cv: f64,
    peak_force_n: f64,
    peak_pressure_mmhg: f64,
    contact_cells: usize,
    contact_area_cm2: f64,
    strip_band_share: f64,
    max_tissue_compression: f64,
    resonance_hz: Option<f64>,
    resonance_outside_band: bool,
    peak_dynamic_force_n_per_ms2: f64,
    flags: String,
}

/// The per-member CSV of surface designs over a population (an empty
/// `resonance_hz` cell: outside the band; an empty
/// `buttock_popliteal_length_mm`: not known; `flags` separated by `;`).
pub fn surface_population_csv(evals: &[SurfacePopulationEvaluation]) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for e in evals {
        for m in &e.members {
            w.serialize(SurfaceRow {
                design: &e.design,
                label: &m.label,
                sex: m.sex.map_or("", |s| s.as_str()),
                body_mass_kg: m.body_mass_kg,
                hip_breadth_mm: m.hip_breadth_mm,
                buttock_popliteal_length_mm: m.buttock_popliteal_length_mm,
                seated_mass_kg: m.seated_mass_kg,
                covered_cells: m.covered_cells,
                weight_n: m.weight_n,
                total_force_n: m.total_force_n,
                load_n: m.load_n,
                sink_mm: m.sink_mm,
                pmr: m.pmr,
                cv: m.cv,
                peak_force_n: m.peak_force_n,
                peak_pressure_mmhg: m.peak_pressure_mmhg,
                contact_cells: m.contact_cells,
                contact_area_cm2: m.contact_area_cm2,
                strip_band_share: m.strip_band_share,
                max_tissue_compression: m.max_tissue_compression,
                resonance_hz: m.resonance_hz,
                resonance_outside_band: m.resonance_outside_band,
                peak_dynamic_force_n_per_ms2: m.peak_dynamic_force_n_per_ms2,
                flags: m.flags.join(";"),
            })?;
        }
    }
    super::csv_text::writer_text(w)
}

/// The per-member CSV of a comfort evaluation.
pub fn comfort_population_csv(e: &ComfortEvaluation) -> Result<String, csv::Error> {
    super::csv_text::rows_text(&e.members)
}
