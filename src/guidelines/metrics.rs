//! The quantities a guideline can bound, and their computation for one
//! design and one occupant.

use crate::comfort::assess::{assess, ComfortInput, ComfortOptions};
use crate::comfort::spectra::{InputSpectrum, Iso7096Class};
use crate::contact::statics::solve_static;
use crate::contact::{ContactSystem, LinearModel, StaticReport};
use crate::cushion::Design;
use crate::materials::MaterialLibrary;
use crate::occupant::Occupant;
use crate::pressure::PressureMeasures;
use serde::{Deserialize, Serialize};

/// Contact-resonance sweep of the guidelines: the 0.25–20 Hz of docs/model.md §2.4, by
/// 0.25 Hz, refined to 0.01 Hz.
pub const RESONANCE_SWEEP_HZ: (f64, f64, f64) = (0.25, 20.0, 0.25);

/// A quantity a guideline bounds; the file name carries its unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// Static peak-to-mean ratio of the column forces `max F / mean F` [-].
    StaticPmr,
    /// Static coefficient of variation of the column forces [-].
    StaticCv,
    /// Peak interface pressure \[mmHg\].
    PeakPressureMmhg,
    /// Mean interface pressure over the loaded columns \[mmHg\].
    MeanPressureMmhg,
    /// Contact area of the whole strip \[cm²\].
    ContactAreaCm2,
    /// Dispersion index: share of the summed pressure under the ischial tuberosities [-].
    DispersionIndex,
    /// Peak pressure over mean loaded pressure [-].
    PeakConcentrationIndex,
    /// Peak pressure averaged over about 10 cm² \[mmHg\].
    PeakPressureIndexMmhg,
    /// Largest static foam strain of any layer `δ/L` [-] (not applicable without foam).
    MaxFoamStrain,
    /// Largest static tissue compression ratio `δ_T/T⁰` [-].
    MaxTissueCompression,
    /// Columns whose tissue bottoms out (compression ≥ 0.95, docs/model.md §2.1).
    TissueBottomingColumns,
    /// Pelvis sink `−x2` \[mm\].
    SinkMm,
    /// Linearised contact resonance \[Hz\].
    ContactResonanceHz,
    /// Peak linearised dynamic column force at the resonance [N per m/s²].
    PeakDynamicForceNPerMs2,
    /// SEAT on the guideline's ISO 7096 class, linearised, frequency domain \[%\].
    SeatPercent,
}

impl Metric {
    /// Every metric, in documentation order.
    pub const ALL: [Metric; 15] = [
        Metric::StaticPmr,
        Metric::StaticCv,
        Metric::PeakPressureMmhg,
        Metric::MeanPressureMmhg,
        Metric::ContactAreaCm2,
        Metric::DispersionIndex,
        Metric::PeakConcentrationIndex,
        Metric::PeakPressureIndexMmhg,
        Metric::MaxFoamStrain,
        Metric::MaxTissueCompression,
        Metric::TissueBottomingColumns,
        Metric::SinkMm,
        Metric::ContactResonanceHz,
        Metric::PeakDynamicForceNPerMs2,
        Metric::SeatPercent,
    ];

    /// The name used in files (`peak_pressure_mmhg`).
    pub fn name(self) -> &'static str {
        match self {
            Metric::StaticPmr => "static_pmr",
            Metric::StaticCv => "static_cv",
            Metric::PeakPressureMmhg => "peak_pressure_mmhg",
            Metric::MeanPressureMmhg => "mean_pressure_mmhg",
            Metric::ContactAreaCm2 => "contact_area_cm2",
            Metric::DispersionIndex => "dispersion_index",
            Metric::PeakConcentrationIndex => "peak_concentration_index",
            Metric::PeakPressureIndexMmhg => "peak_pressure_index_mmhg",
            Metric::MaxFoamStrain => "max_foam_strain",
            Metric::MaxTissueCompression => "max_tissue_compression",
            Metric::TissueBottomingColumns => "tissue_bottoming_columns",
            Metric::SinkMm => "sink_mm",
            Metric::ContactResonanceHz => "contact_resonance_hz",
            Metric::PeakDynamicForceNPerMs2 => "peak_dynamic_force_n_per_ms2",
            Metric::SeatPercent => "seat_percent",
        }
    }

    /// Unit suffix for messages (`" mmHg"`, empty for ratios).
    pub fn unit(self) -> &'static str {
        match self {
            Metric::PeakPressureMmhg | Metric::MeanPressureMmhg | Metric::PeakPressureIndexMmhg => {
                " mmHg"
            }
            Metric::ContactAreaCm2 => " cm²",
            Metric::SinkMm => " mm",
            Metric::ContactResonanceHz => " Hz",
            Metric::PeakDynamicForceNPerMs2 => " N per m/s²",
            Metric::SeatPercent => " %",
            Metric::TissueBottomingColumns => " columns",
            _ => "",
        }
    }

    /// Whether the metric needs the linearised model.
    pub fn needs_linear(self) -> bool {
        matches!(
            self,
            Metric::ContactResonanceHz | Metric::PeakDynamicForceNPerMs2
        )
    }
}

/// Everything the guidelines can bound, for one design and one occupant.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignMetrics {
    /// The static report (docs/model.md §2.4).
    pub statics: StaticReport,
    /// Interface-pressure measures (None: no column in contact).
    pub pressure: Option<PressureMeasures>,
    /// `(resonance_hz, peak_n_per_ms2)` of the linearised model (None: not
    /// computed; `resonance_hz` is None when the largest response is at a band
    /// edge, i.e. the resonance lies outside the sweep).
    pub resonance: Option<(Option<f64>, f64)>,
    /// SEAT \[%\] per ISO 7096 class computed.
    pub seat_percent: Vec<(Iso7096Class, f64)>,
    /// Whether the design has foam (false: stiff seat).
    pub has_foam: bool,
}

impl DesignMetrics {
    /// Solves `design` for `occupant`: statics always, the linearised
    /// resonance when `linear`, and SEAT on each class of `spectra`
    /// (linearised, frequency domain). The error is the solver's reason.
    pub fn compute(
        design: &Design,
        occupant: &Occupant,
        library: &MaterialLibrary,
        densification_strain: f64,
        linear: bool,
        spectra: &[Iso7096Class],
    ) -> Result<DesignMetrics, String> {
        let sys = ContactSystem::new(occupant, design, library).map_err(|e| e.to_string())?;
        let st = solve_static(&sys).map_err(|e| e.to_string())?;
        let statics = st.report(&sys, densification_strain);
        let pressure =
            PressureMeasures::from_forces(&statics.column_forces_n, sys.strip_area_m2()).ok();
        let resonance = if linear {
            let (a, b, c) = RESONANCE_SWEEP_HZ;
            let r = LinearModel::new(&sys, &st)
                .contact_resonance(a, b, c)
                .map_err(|e| e.to_string())?;
            Some((r.f_hz(), r.peak()))
        } else {
            None
        };
        let mut seat_percent = Vec::new();
        for &class in spectra {
            let input = ComfortInput::Spectrum(InputSpectrum::Class(class));
            let a = assess(&sys, &st, &input, class.name(), &ComfortOptions::default())
                .map_err(|e| e.to_string())?;
            seat_percent.push((class, a.seat_percent));
        }
        Ok(DesignMetrics {
            statics,
            pressure,
            resonance,
            seat_percent,
            has_foam: !design.layers.is_empty(),
        })
    }

    /// The value of `metric`: `None` when it does not apply to the design,
    /// `Some(None)` when it applies but could not be computed (no contact,
    /// not solved, non-finite), else `Some(Some(value))`.
    pub fn value(&self, metric: Metric, spectrum: Option<Iso7096Class>) -> Option<Option<f64>> {
        let s = &self.statics;
        let p = self.pressure.as_ref();
        let v = match metric {
            Metric::StaticPmr => Some(s.pmr),
            Metric::StaticCv => Some(s.cv),
            Metric::PeakPressureMmhg => p.map(|p| p.peak_pressure_mmhg),
            Metric::MeanPressureMmhg => p.map(|p| p.mean_pressure_mmhg),
            Metric::ContactAreaCm2 => p.map(|p| p.contact_area_cm2),
            Metric::DispersionIndex => p.map(|p| p.dispersion_index),
            Metric::PeakConcentrationIndex => p.map(|p| p.peak_concentration_index),
            Metric::PeakPressureIndexMmhg => p.map(|p| p.peak_pressure_index_mmhg),
            Metric::MaxFoamStrain => {
                if !self.has_foam {
                    return None;
                }
                s.max_strain_upper
                    .into_iter()
                    .chain(s.max_strain_lower)
                    .reduce(f64::max)
            }
            Metric::MaxTissueCompression => s.tissue_compression.iter().cloned().reduce(f64::max),
            Metric::TissueBottomingColumns => Some(s.flags.tissue_bottoming_out.len() as f64),
            Metric::SinkMm => Some(s.sink_mm),
            Metric::ContactResonanceHz => self.resonance.and_then(|r| r.0),
            Metric::PeakDynamicForceNPerMs2 => self.resonance.map(|r| r.1),
            Metric::SeatPercent => spectrum.and_then(|c| {
                self.seat_percent
                    .iter()
                    .find(|(k, _)| *k == c)
                    .map(|(_, v)| *v)
            }),
        };
        Some(v.filter(|x| x.is_finite()))
    }
}
