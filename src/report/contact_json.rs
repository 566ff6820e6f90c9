//! The `cushion simulate` exports: the JSON report (docs/model.md §2.4 results,
//! units in the field names) and the per-column CSV table.
//!
//! JSON, one object per design (an array when several designs are run):
//!
//! ```text
//! { "design": "shaped-3mat",
//!   "static":    { sink_mm, column_forces_n[13], pressures_kpa[13], pressures_mmhg[13],
//!                  peak_n, pmr, cv, contact_columns, max_strain_upper, max_strain_lower,
//!                  tissue_compression[13], total_force_n, weight_n, flags[] },
//!   "interface_pressure": { peak_pressure_kpa, peak_pressure_mmhg, mean_pressure_kpa,
//!                  mean_pressure_mmhg, loaded_columns, contact_area_cm2, dispersion_index,
//!                  peak_concentration_index, peak_pressure_index_mmhg, it_region_columns[2] },
//!   "linear":    { frequencies_hz[nf], column_amplitude_n_per_ms2[nf][13], resonance_hz,
//!                  resonance_band_edge?, peak_amplitude_n_per_ms2 },
//!   "nonlinear": { frequencies_hz[nf], column_max_n[nf][13], column_min_n[nf][13],
//!                  column_first_harmonic_n[nf][13], resonance_hz, resonance_band_edge?,
//!                  peak_first_harmonic_n } }
//! ```
//!
//! The sections are [`StaticReport`], [`PressureMeasures`], [`LinearSweep`]
//! and [`NonlinearSweep`] serialised directly. A section is absent when its mode was not run. `max_strain_*` is `null`
//! when the design has no such layer; `resonance_hz` is `null` and
//! `resonance_band_edge` (`lower`/`upper`) present when the largest response is at a band edge; `flags` lists `tissue_bottoming_out:columnI`,
//! `foam_densified:layerL:columnI` and `foam_fully_compressed:layerL:columnI`.

use crate::contact::harmonic_balance::HbCurve;
use crate::contact::nonlinear::NonlinearSweep;
use crate::contact::{ContactSystem, LinearSweep, StaticReport, StaticSolution};
use crate::occupant::Occupant;
use crate::pressure::PressureMeasures;
use serde::{Deserialize, Serialize};

/// The JSON report of one design: the library's result types, serialised as they are.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationJson {
    /// Design name.
    pub design: String,
    /// Static equilibrium (absent: not run).
    #[serde(rename = "static", skip_serializing_if = "Option::is_none", default)]
    pub static_: Option<StaticReport>,
    /// Interface-pressure measures of the static result (absent: static not
    /// run, or no column in contact).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub interface_pressure: Option<PressureMeasures>,
    /// Linearised response (absent: not run).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub linear: Option<LinearSweep>,
    /// Nonlinear sweep (absent: not run).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub nonlinear: Option<NonlinearSweep>,
    /// Nonlinear curve by harmonic balance and continuation (absent: not run,
    /// `simulate --nonlinear --nonlinear-method hb`).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub harmonic_balance: Option<HbCurve>,
}

impl SimulationJson {
    /// The report of the design `design` solved on `sys`: the static
    /// section and its interface-pressure measures when `report` is given
    /// (the measures absent when no column is in contact), and the sweeps
    /// that were run. `cushion simulate --json` and the Python package build
    /// their results with it, so both carry the same numbers.
    pub fn of(
        design: &str,
        sys: &ContactSystem,
        report: Option<&StaticReport>,
        linear: Option<&LinearSweep>,
        nonlinear: Option<&NonlinearSweep>,
        harmonic_balance: Option<&HbCurve>,
    ) -> SimulationJson {
        SimulationJson {
            design: design.to_string(),
            static_: report.cloned(),
            interface_pressure: report.and_then(|r| {
                PressureMeasures::from_forces(&r.column_forces_n, sys.strip_area_m2()).ok()
            }),
            linear: linear.cloned(),
            nonlinear: nonlinear.cloned(),
            harmonic_balance: harmonic_balance.cloned(),
        }
    }
}

/// One CSV row of a harmonic-balance curve: one column at one point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HbRow {
    /// Design name.
    pub design: String,
    /// Point number along the curve, from 1 (arclength order).
    pub point: usize,
    /// Frequency \[Hz\].
    pub f_hz: f64,
    /// Branch, 0 first, incremented at every turning point.
    pub branch: usize,
    /// Whether the periodic solution is stable.
    pub stable: bool,
    /// Column number, 1 at the centre line.
    pub column: usize,
    /// First-harmonic amplitude of the contact force \[N\].
    pub first_harmonic_n: f64,
    /// Largest contact force over the period \[N\].
    pub max_n: f64,
    /// Smallest contact force over the period \[N\].
    pub min_n: f64,
    /// Mean contact force \[N\].
    pub mean_n: f64,
}

/// The rows of `curve` for the design `design`: per point, per column.
pub fn hb_rows(design: &str, curve: &HbCurve) -> Vec<HbRow> {
    let mut out = Vec::new();
    for (k, p) in curve.points.iter().enumerate() {
        for i in 0..p.column_first_harmonic_n.len() {
            out.push(HbRow {
                design: design.to_string(),
                point: k + 1,
                f_hz: p.f_hz,
                branch: p.branch,
                stable: p.stable,
                column: i + 1,
                first_harmonic_n: p.column_first_harmonic_n[i],
                max_n: p.column_max_n[i],
                min_n: p.column_min_n[i],
                mean_n: p.column_mean_n[i],
            });
        }
    }
    out
}

/// One CSV row: one column of one design. Empty cells where a quantity does
/// not apply (no such layer, mode not run).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ColumnRow {
    /// Design name.
    pub design: String,
    /// Column number, 1 at the centre line.
    pub column: usize,
    /// Lateral centre `(i − 0.5)·pitch` \[mm\].
    pub centre_mm: f64,
    /// Static contact force `F_i` \[N\].
    pub force_n: f64,
    /// `F_i/A` \[kPa\].
    pub pressure_kpa: f64,
    /// `F_i/A` \[mmHg\].
    pub pressure_mmhg: f64,
    /// Tissue compression ratio `δ_T/T⁰` (0 out of contact).
    pub tissue_compression: f64,
    /// Static foam strain of the top layer.
    pub strain_upper: Option<f64>,
    /// Static foam strain of the bottom layer (two-layer designs).
    pub strain_lower: Option<f64>,
    /// Largest linearised amplitude over the sweep, `max_f |F̂_i(f)|` [N per m/s²].
    pub linear_max_amplitude_n_per_ms2: Option<f64>,
    /// Local dynamic ratio at that amplitude, `(max_f |F̂_i|)/(F_i/g)` [-] (docs/model.md §2.4).
    pub local_dynamic_ratio: Option<f64>,
    /// Largest contact force over the nonlinear sweep \[N\].
    pub nonlinear_max_n: Option<f64>,
    /// Smallest contact force over the nonlinear sweep \[N\].
    pub nonlinear_min_n: Option<f64>,
    /// Largest first-harmonic amplitude over the nonlinear sweep \[N\].
    pub nonlinear_max_first_harmonic_n: Option<f64>,
}

fn column_extreme(rows: &[Vec<f64>], i: usize, max: bool) -> f64 {
    let it = rows.iter().map(|r| r[i]);
    if max {
        it.fold(f64::NEG_INFINITY, f64::max)
    } else {
        it.fold(f64::INFINITY, f64::min)
    }
}

/// The per-column CSV rows of one design: its static solution, report and
/// optional sweeps (`sys` gives the layer count).
pub fn column_rows(
    occupant: &Occupant,
    sys: &ContactSystem,
    st: &StaticSolution,
    report: &StaticReport,
    linear: Option<&LinearSweep>,
    nonlinear: Option<&NonlinearSweep>,
) -> Vec<ColumnRow> {
    let g = crate::occupant::GRAVITY;
    (0..sys.n_columns())
        .map(|i| {
            let lin_max = linear.map(|l| column_extreme(&l.column_amplitude_n_per_ms2, i, true));
            let f = report.column_forces_n[i];
            ColumnRow {
                design: sys.name.clone(),
                column: i + 1,
                // Rounded to 1 nm so that 18.000000000000004 prints as 18.
                centre_mm: (occupant.column_centre_m(i) * 1e9).round() / 1e6,
                force_n: f,
                pressure_kpa: report.pressures_kpa[i],
                pressure_mmhg: report.pressures_mmhg[i],
                tissue_compression: report.tissue_compression[i],
                strain_upper: (sys.n_layers >= 1).then(|| st.piece_strain[i][0]),
                strain_lower: (sys.n_layers >= 2).then(|| st.piece_strain[i][1]),
                linear_max_amplitude_n_per_ms2: lin_max,
                local_dynamic_ratio: lin_max.and_then(|a| (f > 1e-6).then(|| a / (f / g))),
                nonlinear_max_n: nonlinear.map(|n| column_extreme(&n.column_max_n, i, true)),
                nonlinear_min_n: nonlinear.map(|n| column_extreme(&n.column_min_n, i, false)),
                nonlinear_max_first_harmonic_n: nonlinear
                    .map(|n| column_extreme(&n.column_first_harmonic_n, i, true)),
            }
        })
        .collect()
}

/// Writes rows as CSV text with a header row (units in the column names).
pub fn rows_to_csv(rows: &[ColumnRow]) -> Result<String, csv::Error> {
    super::csv_text::rows_text(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::test_fixtures::{flat_2mat, Flat2Mat};

    #[test]
    fn json_has_the_issue_fields_and_csv_a_row_per_column() {
        let Flat2Mat {
            o,
            d,
            sys,
            st,
            rep,
            lin,
        } = flat_2mat(5.0);
        let j = SimulationJson {
            harmonic_balance: None,
            design: d.name.clone(),
            static_: Some(rep.clone()),
            interface_pressure: PressureMeasures::from_forces(
                &rep.column_forces_n,
                sys.strip_area_m2(),
            )
            .ok(),
            linear: Some(lin.clone()),
            nonlinear: None,
        };
        let v: serde_json::Value = serde_json::to_value(&j).unwrap();
        let s = v["static"].as_object().unwrap();
        let mut keys: Vec<&str> = s.keys().map(|k| k.as_str()).collect();
        keys.sort();
        assert_eq!(
            keys,
            [
                "column_forces_n",
                "contact_columns",
                "cv",
                "flags",
                "max_strain_lower",
                "max_strain_upper",
                "peak_n",
                "pmr",
                "pressures_kpa",
                "pressures_mmhg",
                "sink_mm",
                "tissue_compression",
                "total_force_n",
                "weight_n"
            ]
        );
        assert!(v["static"]["flags"].as_array().unwrap().is_empty());
        assert_eq!(
            v["interface_pressure"]["peak_pressure_kpa"].as_f64(),
            Some(rep.pressures_kpa.iter().cloned().fold(0.0, f64::max))
        );
        assert!(v.get("nonlinear").is_none());
        assert_eq!(
            v["linear"]["column_amplitude_n_per_ms2"]
                .as_array()
                .unwrap()
                .len(),
            5
        );
        let back: SimulationJson = serde_json::from_value(v).unwrap();
        assert_eq!(back, j);

        let rows = column_rows(&o, &sys, &st, &rep, Some(&lin), None);
        let text = rows_to_csv(&rows).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 14);
        assert!(lines[0].starts_with(
            "design,column,centre_mm,force_n,pressure_kpa,pressure_mmhg,tissue_compression"
        ));
        assert!(
            lines[1].starts_with("flat-2mat,1,6.0,") && lines[2].starts_with("flat-2mat,2,18.0,"),
            "{}",
            lines[2]
        );
        // The pressure column is the force over A = 12 mm × 48 mm.
        assert!((rows[5].pressure_kpa - rows[5].force_n / 576e-6 / 1e3).abs() < 1e-9);
        assert!(rows[0].nonlinear_max_n.is_none() && rows[0].strain_lower.is_some());
    }
}
