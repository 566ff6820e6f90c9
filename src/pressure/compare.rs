//! A recorded map against a simulated one (docs/pressure-mat.md §3):
//! resampling onto the mat's sensels, alignment, per-measure differences,
//! RMS and correlation over cells, and the difference map.
//!
//! **Resampling.** A map is moved by `(Δx, Δy)` and averaged onto a target
//! grid by area: with `c_t` a target cell of area `A_t` and `c_s + Δ` a
//! source cell moved,
//!
//! ```text
//! p_t = Σ_s p_s |c_t ∩ (c_s + Δ)| / A_t                               [kPa]
//! ```
//!
//! so the load `Σ p A` is kept wherever the target covers the source.
//!
//! **Alignment.** The simulated map is moved so that a reference point of it
//! lands on the recording's: the midpoint of the two tuberosity peak cells
//! ([`Alignment::Tuberosities`], the default: the bony landmarks the map is
//! read by), the centre of pressure ([`Alignment::CentreOfPressure`]), or
//! nothing ([`Alignment::None`]: the mat's lateral centre on the seat's
//! centre line, its back edge at the back of the seat).
//!
//! **Over cells.** With `S` the cells at or above 5 mmHg in either map,
//! `d_k = p_sim,k − p_rec,k`:
//!
//! ```text
//! RMS  = √( (1/|S|) Σ_S d_k² )                                        [mmHg]
//! corr = Σ_S (p_rec − p̄_rec)(p_sim − p̄_sim) / √(Σ_S (p_rec − p̄_rec)² Σ_S (p_sim − p̄_sim)²)
//! ```

use super::map::{MapError, MapMeasures, PressureMap, CONTACT_THRESHOLD_MMHG};
use crate::surface::grid::SurfaceGrid;
use serde::Serialize;

/// How the simulated map is placed on the recording (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Alignment {
    /// The midpoints of the tuberosity peaks coincide.
    Tuberosities,
    /// The centres of pressure coincide.
    CentreOfPressure,
    /// No move.
    None,
}

impl std::str::FromStr for Alignment {
    type Err = String;
    /// `tuberosities`, `centre-of-pressure` (or `cop`) or `none`.
    fn from_str(s: &str) -> Result<Alignment, String> {
        match s {
            "tuberosities" => Ok(Alignment::Tuberosities),
            "centre-of-pressure" | "cop" => Ok(Alignment::CentreOfPressure),
            "none" => Ok(Alignment::None),
            _ => Err(format!(
                "'{s}' is not an alignment: tuberosities, centre-of-pressure or none"
            )),
        }
    }
}

/// The 1-D overlaps `|[a_t, b_t] ∩ [a_s + δ, b_s + δ]|` of target and source
/// intervals of pitches `pt`, `ps`, centred at `ct(i)`, `cs(j)`: per target
/// index, the source indices and lengths \[m\].
fn overlaps(
    nt: usize,
    ct: impl Fn(usize) -> f64,
    pt: f64,
    ns: usize,
    cs: impl Fn(usize) -> f64,
    ps: f64,
    shift: f64,
) -> Vec<Vec<(usize, f64)>> {
    (0..nt)
        .map(|i| {
            let (a, b) = (ct(i) - 0.5 * pt, ct(i) + 0.5 * pt);
            (0..ns)
                .filter_map(|j| {
                    let c = cs(j) + shift;
                    let len = b.min(c + 0.5 * ps) - a.max(c - 0.5 * ps);
                    (len > 1e-15).then_some((j, len))
                })
                .collect()
        })
        .collect()
}

/// `map` moved by (`shift_lateral_m`, `shift_fore_aft_m`) and averaged onto
/// the full grid `target` by area (see the module docs).
pub fn resample(
    map: &PressureMap,
    target: &SurfaceGrid,
    shift_lateral_m: f64,
    shift_fore_aft_m: f64,
) -> PressureMap {
    let (s, t) = (&map.grid, target);
    let wx = overlaps(
        t.columns,
        |c| t.lateral_centre_m(c),
        t.lateral_pitch_m,
        s.columns,
        |c| s.lateral_centre_m(c),
        s.lateral_pitch_m,
        shift_lateral_m,
    );
    let wy = overlaps(
        t.rows,
        |r| t.fore_aft_centre_m(r),
        t.fore_aft_pitch_m,
        s.rows,
        |r| s.fore_aft_centre_m(r),
        s.fore_aft_pitch_m,
        shift_fore_aft_m,
    );
    let a = t.cell_area_m2();
    let mut out = vec![0.0; t.n_cells()];
    for (rt, ys) in wy.iter().enumerate() {
        for (ct, xs) in wx.iter().enumerate() {
            let mut sum = 0.0;
            for &(rs, ly) in ys {
                for &(cs, lx) in xs {
                    sum += map.pressures_kpa[s.index(rs, cs)] * lx * ly;
                }
            }
            out[t.index(rt, ct)] = sum / a;
        }
    }
    PressureMap {
        grid: *target,
        pressures_kpa: out,
    }
}

/// The reference point of `m` for `alignment` \[m\] (lateral, fore-aft):
/// the midpoint of its tuberosity peaks (the one peak when only one side
/// has cells), or its centre of pressure; `None` for [`Alignment::None`].
pub fn reference_point(m: &MapMeasures, alignment: Alignment) -> Option<(f64, f64)> {
    match alignment {
        Alignment::None => None,
        Alignment::Tuberosities if !m.tuberosities.is_empty() => {
            let n = m.tuberosities.len() as f64;
            let x = m.tuberosities.iter().map(|t| t.lateral_mm).sum::<f64>() / n;
            let y = m.tuberosities.iter().map(|t| t.fore_aft_mm).sum::<f64>() / n;
            Some((x * 1e-3, y * 1e-3))
        }
        _ => Some((m.cop_lateral_mm * 1e-3, m.cop_fore_aft_mm * 1e-3)),
    }
}

/// One measure of both maps.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeasureDifference {
    /// The measure's name with its unit (`peak_pressure_mmhg`, …).
    pub measure: &'static str,
    /// Its value on the recording.
    pub recorded: f64,
    /// Its value on the simulated map resampled onto the mat.
    pub simulated: f64,
    /// `simulated − recorded`.
    pub difference: f64,
}

/// A recorded map against a simulated one (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct MapComparison {
    /// How the simulated map was placed.
    pub alignment: Alignment,
    /// The move applied to the simulated map, lateral \[m\].
    pub shift_lateral_m: f64,
    /// The move applied to the simulated map, fore-aft \[m\].
    pub shift_fore_aft_m: f64,
    /// The simulated map on the mat's sensels.
    pub simulated: PressureMap,
    /// Measures of the recording.
    pub recorded_measures: MapMeasures,
    /// Measures of the simulated map on the mat's sensels.
    pub simulated_measures: MapMeasures,
    /// Per measure: both values and their difference.
    pub differences: Vec<MeasureDifference>,
    /// Cells in `S` (at or above the contact threshold in either map).
    pub cells: usize,
    /// RMS of `p_sim − p_rec` over `S` \[mmHg\].
    pub rms_mmhg: f64,
    /// Correlation of `p_rec` and `p_sim` over `S` (`None`: either is constant over `S`).
    pub correlation: Option<f64>,
    /// `p_sim − p_rec` per sensel \[kPa\] (signed: not a pressure map for measures).
    pub difference_kpa: Vec<f64>,
}

/// The measures compared, by name with unit.
fn measure_list(m: &MapMeasures) -> Vec<(&'static str, f64)> {
    vec![
        ("peak_pressure_mmhg", m.peak_pressure_mmhg),
        ("peak_pressure_index_mmhg", m.peak_pressure_index_mmhg),
        ("mean_pressure_mmhg", m.mean_pressure_mmhg),
        ("contact_area_cm2", m.contact_area_cm2),
        ("cv", m.cv),
        ("dispersion_index", m.dispersion_index),
        ("cop_lateral_mm", m.cop_lateral_mm),
        ("cop_fore_aft_mm", m.cop_fore_aft_mm),
        ("load_n", m.load_n),
        ("thigh_load_share", m.thigh_load_share),
    ]
}

/// Compares `recorded` with `simulated` (any full grids): the simulated map
/// is aligned by `alignment` and resampled onto the recording's sensels;
/// both maps' cells at or forward of `thigh_from_m` (in the recording's
/// coordinates) count as thigh.
pub fn compare(
    recorded: &PressureMap,
    simulated: &PressureMap,
    alignment: Alignment,
    thigh_from_m: f64,
) -> Result<MapComparison, MapError> {
    let rec_m = recorded.measures(thigh_from_m)?;
    let sim_own = simulated.measures(thigh_from_m)?;
    let (dx, dy) = match (
        reference_point(&rec_m, alignment),
        reference_point(&sim_own, alignment),
    ) {
        (Some(r), Some(s)) => (r.0 - s.0, r.1 - s.1),
        _ => (0.0, 0.0),
    };
    let on_mat = resample(simulated, &recorded.grid, dx, dy);
    let sim_m = on_mat.measures(thigh_from_m)?;
    let differences = measure_list(&rec_m)
        .into_iter()
        .zip(measure_list(&sim_m))
        .map(|((name, r), (_, s))| MeasureDifference {
            measure: name,
            recorded: r,
            simulated: s,
            difference: s - r,
        })
        .collect();
    let n = recorded.grid.n_cells();
    let cells: Vec<usize> = (0..n)
        .filter(|&k| {
            recorded.mmhg(k) >= CONTACT_THRESHOLD_MMHG || on_mat.mmhg(k) >= CONTACT_THRESHOLD_MMHG
        })
        .collect();
    let m = cells.len().max(1) as f64;
    let rms = (cells
        .iter()
        .map(|&k| (on_mat.mmhg(k) - recorded.mmhg(k)).powi(2))
        .sum::<f64>()
        / m)
        .sqrt();
    let (mr, ms) = (
        cells.iter().map(|&k| recorded.mmhg(k)).sum::<f64>() / m,
        cells.iter().map(|&k| on_mat.mmhg(k)).sum::<f64>() / m,
    );
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for &k in &cells {
        let (a, b) = (recorded.mmhg(k) - mr, on_mat.mmhg(k) - ms);
        sxy += a * b;
        sxx += a * a;
        syy += b * b;
    }
    let correlation = (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt());
    let difference_kpa = (0..n)
        .map(|k| on_mat.pressures_kpa[k] - recorded.pressures_kpa[k])
        .collect();
    Ok(MapComparison {
        alignment,
        shift_lateral_m: dx,
        shift_fore_aft_m: dy,
        simulated: on_mat,
        recorded_measures: rec_m,
        simulated_measures: sim_m,
        differences,
        cells: cells.len(),
        rms_mmhg: rms,
        correlation,
        difference_kpa,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::statics::PA_PER_MMHG;
    use crate::surface::grid::Symmetry;

    fn grid(p: f64, columns: usize, rows: usize) -> SurfaceGrid {
        SurfaceGrid {
            lateral_pitch_m: p,
            fore_aft_pitch_m: p,
            columns,
            rows,
            symmetry: Symmetry::Full,
        }
    }

    /// Halving the pitch spreads each cell over four; a half-cell shift
    /// splits each value between two neighbours (hand-computed).
    #[test]
    fn resampling_by_hand() {
        let src = PressureMap {
            grid: grid(0.02, 2, 1),
            pressures_kpa: vec![4.0, 8.0],
        };
        let fine = resample(&src, &grid(0.01, 4, 2), 0.0, 0.0);
        for (got, want) in fine
            .pressures_kpa
            .iter()
            .zip([4., 4., 8., 8., 4., 4., 8., 8.])
        {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
        // Moved right by 10 mm onto the same 2 × 1 grid: the left cell takes
        // half of the first, the right half of the first and half of the second.
        let moved = resample(&src, &src.grid, 0.01, 0.0);
        assert!((moved.pressures_kpa[0] - 2.0).abs() < 1e-12);
        assert!((moved.pressures_kpa[1] - 6.0).abs() < 1e-12);
        // The load is kept where the target covers the source.
        let coarse = resample(&fine, &src.grid, 0.0, 0.0);
        assert!((coarse.pressures_kpa[0] - 4.0).abs() < 1e-12);
        assert!((coarse.pressures_kpa[1] - 8.0).abs() < 1e-12);
    }

    /// A map compared with itself moved by one cell: the tuberosity
    /// alignment finds the move back, the differences vanish.
    #[test]
    fn alignment_undoes_a_move() {
        let mmhg = PA_PER_MMHG / 1e3;
        let g = grid(0.01, 8, 8);
        let mut p = vec![0.0; 64];
        for (k, v) in [(g.index(2, 2), 80.0), (g.index(2, 5), 60.0)] {
            p[k] = v * mmhg;
        }
        for r in 1..6 {
            for c in 1..7 {
                p[g.index(r, c)] += 20.0 * mmhg;
            }
        }
        let rec = PressureMap {
            grid: g,
            pressures_kpa: p.clone(),
        };
        let sim = resample(&rec, &g, 0.01, 0.01); // one cell right and forward
        let c = compare(&rec, &sim, Alignment::Tuberosities, 1.0).unwrap();
        assert!((c.shift_lateral_m + 0.01).abs() < 1e-12);
        assert!((c.shift_fore_aft_m + 0.01).abs() < 1e-12);
        assert!(c.rms_mmhg < 1e-9, "{}", c.rms_mmhg);
        assert!((c.correlation.unwrap() - 1.0).abs() < 1e-12);
        for d in &c.differences {
            assert!(d.difference.abs() < 1e-9, "{d:?}");
        }
        // Without alignment the move stays: the peaks are one cell off.
        let n = compare(&rec, &sim, Alignment::None, 1.0).unwrap();
        assert!(n.rms_mmhg > 10.0);
        assert!((n.differences[6].difference - 10.0).abs() < 1e-9); // CoP lateral +10 mm
    }
}
