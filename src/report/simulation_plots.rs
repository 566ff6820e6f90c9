//! The plots of `cushion simulate` (and of the HTML report): per design its
//! cross-section with the static contact forces and the frequency maps of
//! the sweeps that were run; over all designs the static force distribution
//! (paper Fig. 5) and the largest column force against frequency.

use super::contact_plots::{force_distribution_svg, frequency_map_svg, layout_svg};
use super::svg::{line_chart_svg, NamedSvg, PlotError, Series};
use crate::contact::nonlinear::NonlinearSweep;
use crate::contact::{LinearSweep, StaticReport};
use crate::cushion::Design;
use crate::occupant::Occupant;

/// The results of one simulated design that the plots draw.
#[derive(Debug, Clone, Copy)]
pub struct SimulatedDesign<'a> {
    /// The design (its name titles the plots).
    pub design: &'a Design,
    /// Its static report (column forces `F_i` \[N\]).
    pub statics: &'a StaticReport,
    /// Its linearised sweep, when run.
    pub linear: Option<&'a LinearSweep>,
    /// Its nonlinear sweep, when run.
    pub nonlinear: Option<&'a NonlinearSweep>,
}

/// A file-name-safe form of a design name.
pub fn file_stem(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() {
        "design".into()
    } else {
        s
    }
}

/// Largest value of each row (`max_i` over the columns at each frequency).
fn row_max(f: &[f64], rows: &[Vec<f64>]) -> Vec<(f64, f64)> {
    f.iter()
        .zip(rows)
        .map(|(&f, row)| (f, row.iter().cloned().fold(0.0, f64::max)))
        .collect()
}

/// The largest column response against frequency, one line per design that
/// has the sweep `sweep` picks (`(peak frequency [Hz], frequencies [Hz],
/// per-frequency column values)`, `None` for a design without it), labelled
/// `NAME (PEAK Hz)`; `None` when no design has the sweep.
fn peak_svg<'a>(
    runs: &[SimulatedDesign<'a>],
    sweep: impl Fn(&SimulatedDesign<'a>) -> Option<(f64, &'a [f64], &'a [Vec<f64>])>,
    title: &str,
    y_label: &str,
) -> Result<Option<String>, PlotError> {
    let series: Vec<Series> = runs
        .iter()
        .filter_map(|r| {
            sweep(r).map(|(peak_hz, f, rows)| Series {
                label: format!("{} ({:.2} Hz)", r.design.name, peak_hz),
                points: row_max(f, rows),
                markers: false,
            })
        })
        .collect();
    if series.is_empty() {
        return Ok(None);
    }
    line_chart_svg(title, "frequency [Hz]", y_label, &series).map(Some)
}

/// The largest linearised column force against frequency of every design
/// with a linear sweep (`None`: no design has one).
pub fn linear_peak_svg(runs: &[SimulatedDesign]) -> Result<Option<String>, PlotError> {
    peak_svg(
        runs,
        |r| {
            r.linear.map(|l| {
                (
                    l.peak_frequency_hz,
                    &l.frequencies_hz[..],
                    &l.column_amplitude_n_per_ms2[..],
                )
            })
        },
        "Largest linearised column force per unit seat acceleration",
        "max over columns |F̂ᵢ| [N per m/s²]",
    )
}

/// The largest nonlinear first-harmonic column force against frequency of
/// every design with a nonlinear sweep (`None`: no design has one).
pub fn nonlinear_peak_svg(runs: &[SimulatedDesign]) -> Result<Option<String>, PlotError> {
    peak_svg(
        runs,
        |r| {
            r.nonlinear.map(|n| {
                (
                    n.peak_frequency_hz,
                    &n.frequencies_hz[..],
                    &n.column_first_harmonic_n[..],
                )
            })
        },
        "Largest nonlinear first-harmonic column force",
        "max over columns first harmonic [N]",
    )
}

/// Every plot of `runs`, named for the files the CLI writes
/// (`amplitude_ms2`: the nonlinear sweep's seat amplitude, for the titles):
/// per design `STEM-layout.svg`, `STEM-linear-map.svg`,
/// `STEM-nonlinear-map.svg`, `STEM-nonlinear-harmonic-map.svg` (the sweeps
/// that were run; equal stems get `-2`, `-3`…), then `force-distribution.svg`,
/// `linear-peak.svg` and `nonlinear-peak.svg`.
pub fn simulation_plots(
    occ: &Occupant,
    runs: &[SimulatedDesign],
    amplitude_ms2: f64,
) -> Result<Vec<NamedSvg>, PlotError> {
    let mut out = Vec::new();
    let mut stems: Vec<String> = Vec::new();
    for run in runs {
        let mut stem = file_stem(&run.design.name);
        let mut k = 2;
        while stems.contains(&stem) {
            stem = format!("{}-{k}", file_stem(&run.design.name));
            k += 1;
        }
        stems.push(stem.clone());
        let name = &run.design.name;
        let title = format!("{name}: cross-section and static contact forces");
        out.push(NamedSvg::new(
            format!("{stem}-layout.svg"),
            layout_svg(&title, occ, run.design, Some(&run.statics.column_forces_n))?,
        ));
        if let Some(l) = run.linear {
            let title = format!(
                "{name}: linearised dynamic force |F̂ᵢ(f)| (resonance {:.2} Hz)",
                l.peak_frequency_hz
            );
            let svg = frequency_map_svg(
                &title,
                occ,
                &l.frequencies_hz,
                &l.column_amplitude_n_per_ms2,
                "|F̂ᵢ| [N per m/s²]",
            )?;
            out.push(NamedSvg::new(format!("{stem}-linear-map.svg"), svg));
        }
        if let Some(n) = run.nonlinear {
            let title = format!(
                "{name}: nonlinear max contact force (resonance {:.2} Hz)",
                n.peak_frequency_hz
            );
            let svg = frequency_map_svg(
                &title,
                occ,
                &n.frequencies_hz,
                &n.column_max_n,
                "max force [N]",
            )?;
            out.push(NamedSvg::new(format!("{stem}-nonlinear-map.svg"), svg));
            let title = format!(
                "{name}: nonlinear first-harmonic contact force at a = {amplitude_ms2} m/s²"
            );
            let svg = frequency_map_svg(
                &title,
                occ,
                &n.frequencies_hz,
                &n.column_first_harmonic_n,
                "first harmonic [N]",
            )?;
            out.push(NamedSvg::new(
                format!("{stem}-nonlinear-harmonic-map.svg"),
                svg,
            ));
        }
    }
    let series: Vec<(String, Vec<f64>)> = runs
        .iter()
        .map(|r| (r.design.name.clone(), r.statics.column_forces_n.clone()))
        .collect();
    out.push(NamedSvg::new(
        "force-distribution.svg",
        force_distribution_svg(
            "Static contact force distribution (cf. paper Fig. 5)",
            occ,
            &series,
        )?,
    ));
    if let Some(svg) = linear_peak_svg(runs)? {
        out.push(NamedSvg::new("linear-peak.svg", svg));
    }
    if let Some(svg) = nonlinear_peak_svg(runs)? {
        out.push(NamedSvg::new("nonlinear-peak.svg", svg));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::test_fixtures::{flat_2mat, Flat2Mat};

    #[test]
    fn names_files_uniquely_and_draws_each_sweep() {
        let Flat2Mat { o, d, rep, lin, .. } = flat_2mat(6.0);
        let a = SimulatedDesign {
            design: &d,
            statics: &rep,
            linear: Some(&lin),
            nonlinear: None,
        };
        let b = SimulatedDesign { linear: None, ..a };
        let plots = simulation_plots(&o, &[a, b], 1.0).unwrap();
        let names: Vec<&str> = plots.iter().map(|p| p.file_name.as_str()).collect();
        assert_eq!(
            names,
            [
                "flat-2mat-layout.svg",
                "flat-2mat-linear-map.svg",
                "flat-2mat-2-layout.svg",
                "force-distribution.svg",
                "linear-peak.svg"
            ]
        );
        assert!(plots
            .iter()
            .all(|p| p.svg.starts_with("<svg") && p.svg.trim_end().ends_with("</svg>")));
        assert_eq!(file_stem("a b/c"), "a_b_c");
        assert_eq!(file_stem(""), "design");
    }
}
