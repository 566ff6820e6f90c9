//! The exports of a pressure-mat recording (docs/pressure-mat.md §2–3): the
//! measures as a CSV table, the per-frame time series, and the JSON of a
//! comparison. Field names carry their units.

use super::csv_text::neutralise_cell;
use crate::pressure::compare::{MapComparison, MeasureDifference};
use crate::pressure::map::MapMeasures;
use crate::pressure::recording::FrameMeasures;
use serde::Serialize;

const COLUMNS: &str = "peak_pressure_mmhg,peak_pressure_index_mmhg,mean_pressure_mmhg,contact_area_cm2,cv,dispersion_index,cop_lateral_mm,cop_fore_aft_mm,load_n,thigh_load_share";

fn row(m: &MapMeasures) -> String {
    [
        m.peak_pressure_mmhg,
        m.peak_pressure_index_mmhg,
        m.mean_pressure_mmhg,
        m.contact_area_cm2,
        m.cv,
        m.dispersion_index,
        m.cop_lateral_mm,
        m.cop_fore_aft_mm,
        m.load_n,
        m.thigh_load_share,
    ]
    .iter()
    .map(|v| format!("{v}"))
    .collect::<Vec<_>>()
    .join(",")
}

/// The measures of named maps as CSV: a header `map,peak_pressure_mmhg,…`
/// and one line per map.
pub fn measures_csv(maps: &[(&str, &MapMeasures)]) -> String {
    let mut s = format!("map,{COLUMNS}\n");
    for (name, m) in maps {
        s += &format!("{},{}\n", neutralise_cell(name), row(m));
    }
    s
}

/// The time series as CSV: `frame,time_s,peak_pressure_mmhg,…`, one line
/// per frame; a frame without contact has empty measures, a recording
/// without a frame interval an empty `time_s`.
pub fn series_csv(series: &[FrameMeasures]) -> String {
    let mut s = format!("frame,time_s,{COLUMNS}\n");
    let empty = ",".repeat(COLUMNS.matches(',').count());
    for f in series {
        let t = f.time_s.map_or(String::new(), |t| format!("{t}"));
        let m = f.measures.as_ref().map_or(empty.clone(), row);
        s += &format!("{},{t},{m}\n", f.frame);
    }
    s
}

/// The JSON of a comparison.
#[derive(Debug, Clone, Serialize)]
pub struct ComparisonJson {
    /// The design simulated.
    pub design: String,
    /// The occupant surface simulated.
    pub occupant: String,
    /// How the simulated map was placed (`tuberosities`, `centre-of-pressure`, `none`).
    pub alignment: crate::pressure::compare::Alignment,
    /// The move applied to the simulated map, lateral \[mm\].
    pub shift_lateral_mm: f64,
    /// The move applied to the simulated map, fore-aft \[mm\].
    pub shift_fore_aft_mm: f64,
    /// Measures of the simulated map on the mat's sensels.
    pub simulated: MapMeasures,
    /// Per measure: recorded, simulated, difference.
    pub differences: Vec<MeasureDifference>,
    /// Cells at or above 5 mmHg in either map.
    pub cells: usize,
    /// RMS of simulated − recorded over those cells \[mmHg\].
    pub rms_difference_mmhg: f64,
    /// Correlation over those cells (null when either map is constant there).
    pub correlation: Option<f64>,
}

impl ComparisonJson {
    /// The JSON of `c`, a comparison with `design` on `occupant`.
    pub fn of(c: &MapComparison, design: &str, occupant: &str) -> ComparisonJson {
        ComparisonJson {
            design: design.to_string(),
            occupant: occupant.to_string(),
            alignment: c.alignment,
            shift_lateral_mm: c.shift_lateral_m * 1e3,
            shift_fore_aft_mm: c.shift_fore_aft_m * 1e3,
            simulated: c.simulated_measures.clone(),
            differences: c.differences.clone(),
            cells: c.cells,
            rms_difference_mmhg: c.rms_mmhg,
            correlation: c.correlation,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_without_contact_keeps_the_columns() {
        let s = series_csv(&[FrameMeasures {
            frame: 3,
            time_s: None,
            measures: None,
        }]);
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(
            lines[0].split(',').count(),
            lines[1].split(',').count(),
            "{s}"
        );
        assert!(lines[1].starts_with("3,,"));
    }
}
