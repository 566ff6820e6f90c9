//! Plots of measured data against the model: a compression test with its
//! fitted law, a datasheet conversion with its band, the evaluation of a
//! vibration record, and a calibration (measured vs model transmissibility).

use super::svg::{line_chart, PlotError, Series};
use crate::calibrate::Calibration;
use crate::comfort::record::RecordEvaluation;
use crate::materials::datasheet::DatasheetConversion;
use crate::materials::StressStrainLaw;
use std::path::{Path, PathBuf};

/// At most this many points per time-history series (min/max per bucket beyond).
pub const MAX_TIME_POINTS: usize = 4000;

fn law_series(label: &str, law: &StressStrainLaw, e_max: f64) -> Series {
    let points = (0..=200)
        .map(|k| e_max * k as f64 / 200.0)
        .map(|e| (e, law.stress(e) / 1e3))
        .collect();
    Series {
        label: label.into(),
        points,
        markers: false,
    }
}

/// Measured points (strain, stress \[Pa\]) and the fitted law, stress in kPa.
pub fn fit_plot(
    path: &Path,
    title: &str,
    strain: &[f64],
    stress_pa: &[f64],
    law: &StressStrainLaw,
) -> Result<(), PlotError> {
    let e_max = strain.iter().cloned().fold(0.0, f64::max).max(0.05);
    let data = Series {
        label: "loading branch (measured)".into(),
        points: strain
            .iter()
            .zip(stress_pa)
            .map(|(&e, &s)| (e, s / 1e3))
            .collect(),
        markers: true,
    };
    line_chart(
        path,
        title,
        "strain ε [-]",
        "stress σ [kPa]",
        &[data, law_series("fitted law", law, e_max)],
    )
}

/// Largest strain drawn by [`datasheet_plot`]: beyond it the band widens so
/// fast that it would flatten the readings' range (the JSON has all of it).
pub const DATASHEET_PLOT_MAX_STRAIN: f64 = 0.75;

/// The datasheet points, the nominal law and the band it may lie in, on
/// `0 < ε ≤` [`DATASHEET_PLOT_MAX_STRAIN`].
pub fn datasheet_plot(path: &Path, title: &str, c: &DatasheetConversion) -> Result<(), PlotError> {
    let b = &c.band;
    let pts = |v: &[f64]| {
        b.strain
            .iter()
            .zip(v)
            .filter(|(&e, _)| e <= DATASHEET_PLOT_MAX_STRAIN + 1e-9)
            .map(|(&e, &s)| (e, s))
            .collect::<Vec<_>>()
    };
    let series = [
        Series {
            label: "nominal law".into(),
            points: pts(&b.nominal_kpa),
            markers: false,
        },
        Series {
            label: "band: lowest".into(),
            points: pts(&b.low_kpa),
            markers: false,
        },
        Series {
            label: "band: highest".into(),
            points: pts(&b.high_kpa),
            markers: false,
        },
        Series {
            label: "datasheet points".into(),
            points: c.points.iter().map(|p| (p.strain, p.stress_kpa)).collect(),
            markers: true,
        },
    ];
    line_chart(path, title, "strain ε [-]", "stress σ [kPa]", &series)
}

/// `(t, v)` points of a record, min/max-decimated to [`MAX_TIME_POINTS`].
fn time_points(v: &[f64], dt: f64, t0: f64) -> Vec<(f64, f64)> {
    let n = v.len();
    if n <= MAX_TIME_POINTS {
        return v
            .iter()
            .enumerate()
            .map(|(k, &x)| (t0 + k as f64 * dt, x))
            .collect();
    }
    let per = n.div_ceil(MAX_TIME_POINTS / 2);
    let mut out = Vec::with_capacity(MAX_TIME_POINTS + 2);
    for (b, chunk) in v.chunks(per).enumerate() {
        let (imin, imax) = (0..chunk.len()).fold((0, 0), |(a, c), i| {
            (
                if chunk[i] < chunk[a] { i } else { a },
                if chunk[i] > chunk[c] { i } else { c },
            )
        });
        let base = b * per;
        for i in if imin < imax {
            [imin, imax]
        } else {
            [imax, imin]
        } {
            out.push((t0 + (base + i) as f64 * dt, chunk[i]));
        }
    }
    out
}

/// Per axis: `weighted_AXIS.svg` (weighted acceleration, linear and
/// exponential running r.m.s.) and, with a floor record,
/// `transmissibility_AXIS.svg` (`|H1|` and coherence). Returns the files.
pub fn vibration_plots(dir: &Path, ev: &RecordEvaluation) -> Result<Vec<PathBuf>, PlotError> {
    let mut files = Vec::new();
    for (k, a) in ev.axes.iter().enumerate() {
        let p = dir.join(format!("weighted_{}.svg", a.axis.name()));
        let c = &ev.curves;
        let series = [
            Series {
                label: format!("a_w(t), {}", a.weighting),
                points: time_points(&c.weighted_ms2[k], ev.dt_s, ev.settle_s),
                markers: false,
            },
            Series {
                label: "running r.m.s., linear τ = 1 s".into(),
                points: time_points(&c.running_linear_ms2[k], ev.dt_s, ev.settle_s),
                markers: false,
            },
            Series {
                label: "running r.m.s., exponential τ = 1 s".into(),
                points: time_points(&c.running_exponential_ms2[k], ev.dt_s, ev.settle_s),
                markers: false,
            },
        ];
        line_chart(
            &p,
            &format!("Seat axis {}: weighted acceleration", a.axis.name()),
            "time [s]",
            "acceleration [m/s²]",
            &series,
        )?;
        files.push(p);
    }
    if let Some(fl) = &ev.floor {
        for f in fl {
            let p = dir.join(format!("transmissibility_{}.svg", f.axis.name()));
            let series = [
                Series {
                    label: "|H1| seat/floor".into(),
                    points: f
                        .transmissibility
                        .iter()
                        .map(|t| (t.f_hz, t.modulus))
                        .collect(),
                    markers: false,
                },
                Series {
                    label: "coherence γ²".into(),
                    points: f
                        .transmissibility
                        .iter()
                        .map(|t| (t.f_hz, t.coherence))
                        .collect(),
                    markers: false,
                },
            ];
            line_chart(
                &p,
                &format!(
                    "Axis {}: transmissibility (Welch H1) and coherence",
                    f.axis.name()
                ),
                "frequency [Hz]",
                "[-]",
                &series,
            )?;
            files.push(p);
        }
    }
    Ok(files)
}

/// Measured, initial-model and fitted-model `|H(f)|`.
pub fn calibration_plot(path: &Path, title: &str, c: &Calibration) -> Result<(), PlotError> {
    let s =
        |label: &str, f: fn(&crate::calibrate::CalibrationPoint) -> f64, markers: bool| Series {
            label: label.into(),
            points: c.points.iter().map(|p| (p.f_hz, f(p))).collect(),
            markers,
        };
    let series = [
        s("measured", |p| p.measured_modulus, true),
        s("model before", |p| p.initial_modulus, false),
        s("model fitted", |p| p.model_modulus, false),
    ];
    line_chart(path, title, "frequency [Hz]", "|H| = |ẍ2/ẍ_s| [-]", &series)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_extremes() {
        let v: Vec<f64> = (0..100_000)
            .map(|k| {
                if k == 54_321 {
                    9.0
                } else {
                    (k as f64 * 0.01).sin()
                }
            })
            .collect();
        let p = time_points(&v, 1e-3, 0.0);
        assert!(p.len() <= MAX_TIME_POINTS + 2);
        assert!(p.iter().any(|&(_, y)| y == 9.0));
    }
}
