//! A foam law from a manufacturer's datasheet, with the band it may lie in.
//!
//! **Readings.**
//! - CLD40: ISO 3386-1 compression stress value at 40 % \[kPa\], full-area
//!   plates, fourth loading (a point `(0.40, CLD40)` of the conditioned curve);
//! - ILD25/40/65: ISO 2439 indentation hardness \[N\] at 25, 40 and 65 %
//!   indentation of a 380 × 380 × 50 mm sample by a 323 mm disc (preflexed,
//!   so also a conditioned curve);
//! - SAG (support) factor = ILD65 / ILD25;
//! - hysteresis loss \[%\] = (loading − unloading work) / loading work.
//!
//! **Assumptions** (each widens the band, [`DatasheetAssumptions`]):
//! 1. An indentation force is a stress on an *effective* area
//!    `k · A_d`, `A_d = π (0.323 m)²/4 = 0.0819 m²`: the foam around the disc
//!    is sheared and carries load too, so `k ≥ 1`. With ILD40 given, `k` is
//!    measured, `k = ILD40 / (CLD40 · A_d)`; otherwise `k` is taken in
//!    [1.0, 1.33] (nominal 1.15), 1.33 being `((r + h/2)/r)²`, a rim of half
//!    the thickness `h` around the disc of radius `r`. `k` is taken as the
//!    same at 25 % and 65 % as at 40 %.
//! 2. The law has the analytic form of docs/model.md §2.2 with the shape of its reference
//!    foams, `m = 2`, `n = 2.5`, `E/A_m = 8` (nominal); the band spans
//!    `m ∈ [1, 3]`, `n ∈ [1.5, 3.5]`, `E/A_m ∈ [4, 16]`. With one point only
//!    (CLD40) `B/A_m` is the reference foams' 0.15 (band [0.05, 0.45]);
//!    with ILD25 or ILD65 as well, `A_m` and `B` are fitted.
//! 3. Each reading is uncertain by the datasheet tolerance (default ±15 %,
//!    a usual manufacturer's tolerance on hardness).
//!
//! **Band.** The law is refitted for every corner of the box of assumptions
//! (tolerances ±, `k` low/nominal/high unless measured, the shape corners);
//! the band is the envelope of those laws, sampled on ε = 0.01 … 0.90. It is
//! narrow between 25 % and 65 % where the readings are, and wide at small
//! strain (the initial modulus is not on a datasheet) and beyond 65 %
//! (densification is extrapolated).
//!
//! **Viscosity.** A hysteresis loss `H` of a linear viscoelastic loop
//! `ε = ε_a (1 − cos ωt)` from rest is `H = π tanδ / (2 + (π/2) tanδ)`, so
//! `tan δ = 4H / (π (2 − H))`. The loop runs to 70 % (ISO 3386-1), so its
//! modulus is the linear one with the same loading work,
//! `E_eq = 2 ∫₀^0.7 σ dε / 0.7²` ([`loop_modulus_pa`]), and
//! `η = tan δ · E_eq / (2π f)` at the chosen frequency `f`. Foam
//! hysteresis in a slow test is largely rate-independent, so this is a
//! damping equivalent at `f` only. Without a hysteresis value `η` is the
//! reference foams' 2000 Pa s (docs/model.md §2.2).

use super::fit::{fit_analytic_with, AnalyticFreedom, CurveError};
use super::law::{AnalyticLaw, StressStrainLaw};
use crate::fitting::LmOptions;
use serde::Serialize;

/// Diameter of the ISO 2439 indenter \[m\].
pub const INDENTER_DIAMETER_M: f64 = 0.323;
/// The reference foams' viscosity, used when no hysteresis is given \[Pa s\].
pub const DEFAULT_VISCOSITY_PA_S: f64 = 2000.0;
/// Largest strain of the hysteresis loop (ISO 3386-1 cycles to 70 %).
pub const HYSTERESIS_LOOP_STRAIN: f64 = 0.70;

/// The linear modulus with the same loading work to `ε_max` as `law`,
/// `E_eq = 2 ∫₀^ε_max σ dε / ε_max²` \[Pa\] (Simpson, 200 intervals).
pub fn loop_modulus_pa(law: &StressStrainLaw, e_max: f64) -> f64 {
    let n = 200;
    let h = e_max / n as f64;
    let w: f64 = (0..=n)
        .map(|k| {
            let c = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            c * law.stress(k as f64 * h)
        })
        .sum::<f64>()
        * h
        / 3.0;
    2.0 * w / (e_max * e_max)
}

/// Indenter area `A_d = π d²/4` \[m²\].
pub fn indenter_area_m2() -> f64 {
    std::f64::consts::PI * INDENTER_DIAMETER_M * INDENTER_DIAMETER_M / 4.0
}

/// A foam datasheet's readings as given: density, compression (CLD) and indentation (ILD)
/// loads, hysteresis loss.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Datasheet {
    /// Density `ρ` \[kg/m³\].
    pub density_kg_m3: f64,
    /// ISO 3386-1 CLD at 40 % \[kPa\].
    pub cld40_kpa: f64,
    /// ISO 2439 ILD at 25 % \[N\].
    pub ild25_n: Option<f64>,
    /// ISO 2439 ILD at 40 % \[N\].
    pub ild40_n: Option<f64>,
    /// ISO 2439 ILD at 65 % \[N\].
    pub ild65_n: Option<f64>,
    /// Hysteresis loss \[%\].
    pub hysteresis_percent: Option<f64>,
}

/// The conversion's assumptions (module docs), as `(low, nominal, high)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DatasheetAssumptions {
    /// Effective-area factor `k` (used when ILD40 is not given).
    pub edge_factor: (f64, f64, f64),
    /// Plateau exponent `m`.
    pub m: (f64, f64, f64),
    /// Densification exponent `n`.
    pub n: (f64, f64, f64),
    /// `E / A_m`.
    pub e_over_a_m: (f64, f64, f64),
    /// `B / A_m` (used with CLD40 alone).
    pub b_over_a_m: (f64, f64, f64),
    /// Relative tolerance of each reading.
    pub tolerance: f64,
    /// Frequency of the viscosity equivalent \[Hz\].
    pub viscosity_at_hz: f64,
}

impl Default for DatasheetAssumptions {
    fn default() -> Self {
        DatasheetAssumptions {
            edge_factor: (1.0, 1.15, 1.33),
            m: (1.0, 2.0, 3.0),
            n: (1.5, 2.5, 3.5),
            e_over_a_m: (4.0, 8.0, 16.0),
            b_over_a_m: (0.05, 0.15, 0.45),
            tolerance: 0.15,
            viscosity_at_hz: 3.0,
        }
    }
}

/// A point of the curve derived from a reading.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DatasheetPoint {
    /// Strain [-].
    pub strain: f64,
    /// Stress \[kPa\].
    pub stress_kpa: f64,
    /// The reading it comes from (`"CLD40"`, `"ILD25"`, `"ILD65"`).
    pub from: String,
}

/// The band the law may lie in: envelope of the laws over the assumptions.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LawBand {
    /// Strains [-].
    pub strain: Vec<f64>,
    /// The nominal law's stress \[kPa\].
    pub nominal_kpa: Vec<f64>,
    /// Lowest stress over the scenarios \[kPa\].
    pub low_kpa: Vec<f64>,
    /// Highest stress over the scenarios \[kPa\].
    pub high_kpa: Vec<f64>,
    /// Scenarios fitted.
    pub scenarios: usize,
}

impl LawBand {
    /// Whether `law` lies inside the band at every sampled strain within `[e_lo, e_hi]`.
    pub fn contains(&self, law: &StressStrainLaw, e_lo: f64, e_hi: f64) -> bool {
        self.strain
            .iter()
            .enumerate()
            .filter(|(_, &e)| e >= e_lo - 1e-12 && e <= e_hi + 1e-12)
            .all(|(k, &e)| {
                let s = law.stress(e) / 1e3;
                s >= self.low_kpa[k] * (1.0 - 1e-9) && s <= self.high_kpa[k] * (1.0 + 1e-9)
            })
    }
}

/// The result of a datasheet conversion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DatasheetConversion {
    /// The analytic law `σ(ε)` under the nominal assumptions (docs/model.md §2.2).
    pub law: AnalyticLaw,
    /// The curve points derived from the readings (nominal assumptions).
    pub points: Vec<DatasheetPoint>,
    /// Effective-area factor `k` used.
    pub edge_factor: f64,
    /// Whether `k` was measured (ILD40 and CLD40 both given).
    pub edge_factor_measured: bool,
    /// SAG factor ILD65/ILD25, when both are given.
    pub sag_factor: Option<f64>,
    /// Loss factor from the hysteresis, when given.
    pub loss_factor: Option<f64>,
    /// Viscosity `η` \[Pa s\].
    pub viscosity_pa_s: f64,
    /// The stress band the law may lie in over the assumption scenarios.
    pub band: LawBand,
    /// The assumptions the conversion made where the datasheet is silent.
    pub assumptions: DatasheetAssumptions,
    /// Remarks on the readings (implausible values, what was assumed).
    pub notes: Vec<String>,
}

fn check_positive(name: &str, v: f64) -> Result<f64, CurveError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(CurveError::BadParameter(format!(
            "{name} = {v} must be a positive number"
        )))
    }
}

/// Fits one scenario: the points, the shape `(m, n, E/A_m)` and, with a
/// single point, `B/A_m`.
fn fit_scenario(
    points: &[(f64, f64)],
    m: f64,
    n: f64,
    e_over_a: f64,
    b_over_a: f64,
) -> Result<AnalyticLaw, CurveError> {
    let strain: Vec<f64> = points.iter().map(|p| p.0).collect();
    let stress: Vec<f64> = points.iter().map(|p| p.1).collect();
    // Start: A_m from the 40 % point with B = b_over_a · A_m.
    let (e40, s40) = points[0];
    let shape = AnalyticLaw {
        a_m_pa: 1.0,
        e_pa: e_over_a,
        m,
        b_pa: b_over_a,
        n,
    };
    let a0 = s40 / shape.stress_and_tangent(e40).0;
    let fixed = AnalyticLaw {
        a_m_pa: a0,
        e_pa: a0 * e_over_a,
        m,
        b_pa: a0 * b_over_a,
        n,
    };
    if points.len() == 1 {
        return Ok(fixed);
    }
    let freedom = AnalyticFreedom {
        free: [true, false, false, true, false],
        fixed,
        tie_e_to_a_m: true,
    };
    let start = [
        [a0, a0 * e_over_a, m, a0 * b_over_a, n],
        [a0, a0 * e_over_a, m, a0 * b_over_a * 3.0, n],
    ];
    let opts = LmOptions {
        starts: 4,
        seed: 1,
        spread: 0.5,
    };
    Ok(fit_analytic_with(&strain, &stress, freedom, Some(&start), &opts)?.law)
}

/// Converts a datasheet into a law, its band and a viscosity (module docs).
pub fn from_datasheet(
    d: &Datasheet,
    a: &DatasheetAssumptions,
) -> Result<DatasheetConversion, CurveError> {
    check_positive("density_kg_m3", d.density_kg_m3)?;
    let cld = check_positive("cld40_kpa", d.cld40_kpa)? * 1e3;
    for (name, v) in [
        ("ild25_n", d.ild25_n),
        ("ild40_n", d.ild40_n),
        ("ild65_n", d.ild65_n),
    ] {
        if let Some(v) = v {
            check_positive(name, v)?;
        }
    }
    let ilds = [
        ("ild25_n", d.ild25_n),
        ("ild40_n", d.ild40_n),
        ("ild65_n", d.ild65_n),
    ];
    for i in 0..3 {
        for j in i + 1..3 {
            if let ((lo_name, Some(lo)), (hi_name, Some(hi))) = (ilds[i], ilds[j]) {
                if hi <= lo {
                    return Err(CurveError::BadParameter(format!(
                        "{hi_name} = {hi} N must exceed {lo_name} = {lo} N (a foam needs more force the deeper it is indented)"
                    )));
                }
            }
        }
    }
    if let Some(h) = d.hysteresis_percent {
        if !(h.is_finite() && h > 0.0 && h < 100.0) {
            return Err(CurveError::BadParameter(format!(
                "hysteresis_percent = {h} must lie strictly between 0 and 100"
            )));
        }
    }
    let area = indenter_area_m2();
    let mut notes = Vec::new();
    let (k_nom, k_measured) = match d.ild40_n {
        Some(f40) => {
            let k = f40 / (cld * area);
            if !(0.8..=2.0).contains(&k) {
                notes.push(format!(
                    "ILD40/(CLD40·A_d) = {k:.2} lies outside the plausible 0.8–2.0: the two readings may come from different foams or conditions"
                ));
            }
            (k, true)
        }
        None => {
            notes.push(format!(
                "no ILD40: the indentation forces are taken on {:.2} × the indenter area (band {:.2}–{:.2})",
                a.edge_factor.1, a.edge_factor.0, a.edge_factor.2
            ));
            (a.edge_factor.1, false)
        }
    };
    let ks: Vec<f64> = if k_measured {
        vec![k_nom]
    } else {
        vec![a.edge_factor.0, a.edge_factor.1, a.edge_factor.2]
    };
    // Points for a given k and reading factors (cld, ild25, ild65).
    let make_points = |k: f64, f: [f64; 3]| -> Vec<(f64, f64)> {
        let mut p = vec![(0.40, cld * f[0])];
        if let Some(v) = d.ild25_n {
            p.push((0.25, v * f[1] / (k * area)));
        }
        if let Some(v) = d.ild65_n {
            p.push((0.65, v * f[2] / (k * area)));
        }
        p
    };
    let nominal_pts = make_points(k_nom, [1.0; 3]);
    let single = nominal_pts.len() == 1;
    if single {
        notes.push(format!(
            "CLD40 only: B/A_m = {} assumed (band {}–{})",
            a.b_over_a_m.1, a.b_over_a_m.0, a.b_over_a_m.2
        ));
    }
    let law = fit_scenario(&nominal_pts, a.m.1, a.n.1, a.e_over_a_m.1, a.b_over_a_m.1)?;

    // Band over the corners of the assumption box.
    let strain: Vec<f64> = (1..=90).map(|k| k as f64 * 0.01).collect();
    let nominal_kpa: Vec<f64> = strain
        .iter()
        .map(|&e| law.stress_and_tangent(e).0 / 1e3)
        .collect();
    let (mut low, mut high) = (nominal_kpa.clone(), nominal_kpa.clone());
    let t = a.tolerance;
    let tol_set = [1.0 - t, 1.0 + t];
    let bs: Vec<f64> = if single {
        vec![a.b_over_a_m.0, a.b_over_a_m.2]
    } else {
        vec![a.b_over_a_m.1]
    };
    let mut factors: Vec<[f64; 3]> = Vec::new();
    for &f0 in &tol_set {
        for &f1 in &tol_set {
            for &f2 in &tol_set {
                let f = [
                    f0,
                    if d.ild25_n.is_some() { f1 } else { 1.0 },
                    if d.ild65_n.is_some() { f2 } else { 1.0 },
                ];
                if !factors.contains(&f) {
                    factors.push(f);
                }
            }
        }
    }
    let (mut scenarios, mut failed) = (0, 0);
    for &k in &ks {
        for f in &factors {
            let pts = make_points(k, *f);
            for &m in &[a.m.0, a.m.2] {
                for &n in &[a.n.0, a.n.2] {
                    for &r in &[a.e_over_a_m.0, a.e_over_a_m.2] {
                        for &b in &bs {
                            let Ok(l) = fit_scenario(&pts, m, n, r, b) else {
                                failed += 1;
                                continue;
                            };
                            scenarios += 1;
                            for (j, &e) in strain.iter().enumerate() {
                                let s = l.stress_and_tangent(e).0 / 1e3;
                                low[j] = low[j].min(s);
                                high[j] = high[j].max(s);
                            }
                        }
                    }
                }
            }
        }
    }
    if failed > 0 {
        notes.push(format!(
            "{failed} of {} scenarios gave no strictly increasing law of the assumed shape and are not in the band",
            scenarios + failed
        ));
    }
    let sag_factor = match (d.ild25_n, d.ild65_n) {
        (Some(a25), Some(a65)) => Some(a65 / a25),
        _ => None,
    };
    if let Some(s) = sag_factor {
        if !(1.2..=4.0).contains(&s) {
            notes.push(format!(
                "SAG factor {s:.2} lies outside the usual 1.2–4.0 of flexible PU foams"
            ));
        }
    }
    let full = StressStrainLaw::Analytic(law);
    let (loss_factor, viscosity_pa_s) = match d.hysteresis_percent {
        Some(hp) => {
            let h = hp / 100.0;
            let td = 4.0 * h / (std::f64::consts::PI * (2.0 - h));
            let e_loop = loop_modulus_pa(&full, HYSTERESIS_LOOP_STRAIN);
            (
                Some(td),
                td * e_loop / (2.0 * std::f64::consts::PI * a.viscosity_at_hz),
            )
        }
        None => {
            notes.push(format!("no hysteresis: viscosity {DEFAULT_VISCOSITY_PA_S} Pa s of the reference foams (docs/model.md §2.2) assumed"));
            (None, DEFAULT_VISCOSITY_PA_S)
        }
    };
    let points = {
        let names = {
            let mut v = vec!["CLD40"];
            if d.ild25_n.is_some() {
                v.push("ILD25");
            }
            if d.ild65_n.is_some() {
                v.push("ILD65");
            }
            v
        };
        nominal_pts
            .iter()
            .zip(names)
            .map(|(&(e, s), n)| DatasheetPoint {
                strain: e,
                stress_kpa: s / 1e3,
                from: n.to_string(),
            })
            .collect()
    };
    Ok(DatasheetConversion {
        law,
        points,
        edge_factor: k_nom,
        edge_factor_measured: k_measured,
        sag_factor,
        loss_factor,
        viscosity_pa_s,
        band: LawBand {
            strain,
            nominal_kpa,
            low_kpa: low,
            high_kpa: high,
            scenarios,
        },
        assumptions: *a,
        notes,
    })
}

/// The readings a law would give under the nominal assumptions: CLD40
/// `= σ(0.40)` and ILD_x `= k · A_d · σ(x)` (for tests and round trips).
pub fn datasheet_of(law: &StressStrainLaw, density_kg_m3: f64, edge_factor: f64) -> Datasheet {
    let f = |e: f64| edge_factor * indenter_area_m2() * law.stress(e);
    Datasheet {
        density_kg_m3,
        cld40_kpa: law.stress(0.40) / 1e3,
        ild25_n: Some(f(0.25)),
        ild40_n: Some(f(0.40)),
        ild65_n: Some(f(0.65)),
        hysteresis_percent: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mat3() -> StressStrainLaw {
        StressStrainLaw::Analytic(AnalyticLaw {
            a_m_pa: 24e3,
            e_pa: 192e3,
            m: 2.0,
            b_pa: 3.6e3,
            n: 2.5,
        })
    }

    #[test]
    fn a_law_of_the_reference_shape_round_trips_exactly() {
        let d = datasheet_of(&mat3(), 50.0, 1.15);
        let c = from_datasheet(&d, &DatasheetAssumptions::default()).unwrap();
        assert!(c.edge_factor_measured && (c.edge_factor - 1.15).abs() < 1e-12);
        assert!(
            (c.law.a_m_pa / 24e3 - 1.0).abs() < 1e-6 && (c.law.b_pa / 3.6e3 - 1.0).abs() < 1e-5,
            "{:?}",
            c.law
        );
        assert!(c.band.contains(&mat3(), 0.01, 0.9));
        let sag = mat3().stress(0.65) / mat3().stress(0.25);
        assert!((c.sag_factor.unwrap() - sag).abs() < 1e-12);
    }

    #[test]
    fn cld_alone_scales_the_reference_shape() {
        // MAT1 = (5/3) MAT3 in every constant, so CLD40 alone gives MAT1 exactly.
        let mat1 = StressStrainLaw::Analytic(AnalyticLaw {
            a_m_pa: 40e3,
            e_pa: 320e3,
            m: 2.0,
            b_pa: 6e3,
            n: 2.5,
        });
        let d = Datasheet {
            density_kg_m3: 50.0,
            cld40_kpa: mat1.stress(0.4) / 1e3,
            ild25_n: None,
            ild40_n: None,
            ild65_n: None,
            hysteresis_percent: None,
        };
        let c = from_datasheet(&d, &DatasheetAssumptions::default()).unwrap();
        assert!((c.law.a_m_pa / 40e3 - 1.0).abs() < 1e-9, "{:?}", c.law);
        assert_eq!(c.viscosity_pa_s, DEFAULT_VISCOSITY_PA_S);
        // The band is wide where nothing was measured: at least ×1.3 at 80 % strain.
        let k = 79;
        assert!(c.band.high_kpa[k] / c.band.low_kpa[k] > 1.3);
    }

    #[test]
    fn hysteresis_to_loss_factor_by_hand() {
        // H = 30 %: tanδ = 4·0.3/(π·1.7) = 0.2247.
        let mut d = datasheet_of(&mat3(), 50.0, 1.15);
        d.hysteresis_percent = Some(30.0);
        let c = from_datasheet(&d, &DatasheetAssumptions::default()).unwrap();
        assert!((c.loss_factor.unwrap() - 1.2 / (std::f64::consts::PI * 1.7)).abs() < 1e-12);
        // Check H back from tanδ with the loop formula H = π t / (2 + π t / 2).
        let t = c.loss_factor.unwrap();
        let pi = std::f64::consts::PI;
        assert!((pi * t / (2.0 + pi * t / 2.0) - 0.3).abs() < 1e-12);
    }

    #[test]
    fn loop_modulus_of_a_linear_law_is_its_modulus() {
        let lin = StressStrainLaw::Tabulated(
            crate::materials::TabulatedLaw::new(&[0.5, 0.9], &[50e3, 90e3]).unwrap(),
        );
        assert!((loop_modulus_pa(&lin, 0.7) / 100e3 - 1.0).abs() < 1e-9);
    }

    #[test]
    fn bad_readings_are_refused() {
        let mut d = datasheet_of(&mat3(), 50.0, 1.15);
        d.ild65_n = Some(1.0);
        assert!(from_datasheet(&d, &DatasheetAssumptions::default())
            .unwrap_err()
            .to_string()
            .contains("ild65_n"));
        d = datasheet_of(&mat3(), 50.0, 1.15);
        d.ild40_n = Some(d.ild65_n.unwrap() * 1.1);
        assert!(from_datasheet(&d, &DatasheetAssumptions::default())
            .unwrap_err()
            .to_string()
            .contains("ild65_n"));
        d = datasheet_of(&mat3(), 50.0, 1.15);
        d.cld40_kpa = -3.0;
        assert!(from_datasheet(&d, &DatasheetAssumptions::default())
            .unwrap_err()
            .to_string()
            .contains("cld40_kpa"));
    }
}
