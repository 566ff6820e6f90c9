//! Shared by the subcommands: the loaders of the library, the occupant and
//! a design; the frequency-grid flags; the limits of the numeric flags.

use cushion::body::FrequencyGrid;
use cushion::cushion::Design;
use cushion::io::range::{grid_points, Range};
use cushion::io::{defaults, occupant_file, InputError};
use cushion::materials::MaterialLibrary;
use cushion::occupant::Occupant;
use std::path::{Path, PathBuf};

/// The material library from `--materials PATH` (a folder of material files
/// and catalogues, or one catalogue or material file), or the embedded one.
pub fn library(dir: Option<&PathBuf>) -> anyhow::Result<MaterialLibrary> {
    Ok(defaults::library_or_embedded(dir.map(PathBuf::as_path))?)
}

/// The occupant from `--occupant FILE`, or the embedded reference.
pub fn occupant(file: Option<&PathBuf>) -> anyhow::Result<Occupant> {
    Ok(match file {
        Some(f) => occupant_file::load_occupant(f)?,
        None => cushion::io::defaults::reference_occupant(),
    })
}

/// A design from a file path, or a reference design by name (`shaped-3mat`).
pub fn design(arg: &str, library: &MaterialLibrary) -> anyhow::Result<Design> {
    Ok(defaults::design_or_reference(arg, library)?)
}

pub use super::output::write_file;

/// The population of `--population FILE|percentiles`, scaled from the
/// occupant of `--occupant` (or the reference).
pub fn load_population_for(
    path: &Path,
    occupant_file: Option<&PathBuf>,
) -> anyhow::Result<cushion::population::Population> {
    let reference = occupant(occupant_file)?;
    Ok(cushion::io::population_file::load_population_or_percentiles(path, &reference)?)
}

/// The terminal lines of a pressure map's measures (simulated or recorded):
/// peak, PPI, mean, contact area, CV and dispersion index; then
/// `centre_of_pressure` (the caller's line on the centre of pressure and
/// the load); then each tuberosity peak.
pub fn map_measure_lines(
    m: &cushion::pressure::map::MapMeasures,
    centre_of_pressure: &str,
) -> String {
    let mut s = format!(
        "  peak {:.1} mmHg, PPI {:.1} mmHg ({:.1} cm²), mean {:.1} mmHg, contact area {:.0} cm², CV {:.3}, dispersion index {:.3}\n  {centre_of_pressure}\n",
        m.peak_pressure_mmhg,
        m.peak_pressure_index_mmhg,
        m.ppi_window_cm2,
        m.mean_pressure_mmhg,
        m.contact_area_cm2,
        m.cv,
        m.dispersion_index,
    );
    for t in &m.tuberosities {
        s += &format!(
            "  tuberosity peak {:.1} mmHg at ({:.0}, {:.0}) mm\n",
            t.peak_mmhg, t.lateral_mm, t.fore_aft_mm
        );
    }
    s
}

/// The worst-case lines under a population table: worst PMR, sink and
/// peak dynamic force with whom, the span of `resonance` ("contact
/// resonance" on strips, "seat resonance" on surfaces) and the warnings.
pub fn worst_case_lines(
    w: &cushion::population_eval::contact::WorstCase,
    resonance: &str,
) -> String {
    let mut s = format!(
        "  worst PMR {:.3} ({}), worst sink {:.2} mm ({}), worst peak dynamic force {:.2} N per m/s² ({})\n",
        w.pmr.value,
        w.pmr.label,
        w.sink_mm.value,
        w.sink_mm.label,
        w.peak_dynamic_force_n_per_ms2.value,
        w.peak_dynamic_force_n_per_ms2.label
    );
    if let (Some(hi), Some(lo)) = (&w.resonance_hz, &w.lowest_resonance_hz) {
        s += &format!(
            "  {resonance} {:.2} Hz ({}) to {:.2} Hz ({})\n",
            lo.value, lo.label, hi.value, hi.label
        );
    }
    if !w.resonance_outside_band.is_empty() {
        s += &format!(
            "  warning: resonance outside the swept band for {}\n",
            w.resonance_outside_band.join(", ")
        );
    }
    if !w.flagged.is_empty() {
        s += &format!("  warning: flags raised for {}\n", w.flagged.join(", "));
    }
    s
}

/// `v` with `prec` decimals, or `–` when absent (a console table cell).
pub fn opt_cell(v: Option<f64>, prec: usize) -> String {
    v.map_or("–".to_string(), |x| format!("{x:.prec$}"))
}

/// Parses `argv` (the words after the program name) into one command's
/// arguments `A` as the binary's parser would, for the unit tests of a
/// command's argument checks.
#[cfg(test)]
pub(crate) fn parse_args<A: clap::Args>(argv: &[&str]) -> Result<A, clap::Error> {
    let words = std::iter::once("cushion").chain(argv.iter().copied());
    let matches = A::augment_args(clap::Command::new("cushion")).try_get_matches_from(words)?;
    A::from_arg_matches(&matches)
}

/// Limits of the numeric flags, checked before any work starts (the table
/// in docs/cli.md lists them with their reasons). They keep a mistyped
/// value from allocating without bound or running for days.
pub mod limits {
    /// Most points of a frequency grid built from `--f-min/--f-max/--f-step`:
    /// the same cap as every grid read from a file.
    pub const MAX_FREQUENCIES: usize = cushion::io::range::MAX_GRID_POINTS;
    /// Most frequencies of a nonlinear harmonic sweep (each one is a time integration).
    pub const MAX_NONLINEAR_FREQUENCIES: usize = 2_000;
    /// Highest frequency any flag may name \[Hz\] (the model's band is 0.25–20 Hz,
    /// the comfort band 0.5–80 Hz).
    pub const MAX_FREQUENCY_HZ: f64 = 1_000.0;
    /// Most samples of a synthesised comfort record (`duration × sample rate`):
    /// the cap of a measured record read from a file.
    pub const MAX_SAMPLES: f64 = cushion::io::limits::MAX_RECORD_SAMPLES as f64;
    /// Longest synthesised comfort record \[s\] (one hour).
    pub const MAX_DURATION_S: f64 = 3_600.0;
    /// Highest sample rate of a synthesised record \[Hz\].
    pub const MAX_SAMPLE_RATE_HZ: f64 = 20_000.0;
    /// Largest seat acceleration amplitude of a nonlinear sweep \[m/s²\] (about 10 g).
    pub const MAX_AMPLITUDE_MS2: f64 = 100.0;
    /// Most iterations or starts any flag may ask for.
    pub const MAX_ITERATIONS: usize = 1_000;
}

/// Checks that a numeric flag is finite and in `lo < v ≤ hi` (`lo ≤ v ≤ hi`
/// when `closed_low`); the error names the flag, the value, the unit and the range.
pub fn check_range(
    flag: &str,
    v: f64,
    lo: f64,
    hi: f64,
    closed_low: bool,
    unit: &str,
) -> anyhow::Result<f64> {
    let range = if closed_low {
        Range::closed(lo, hi, "", "", "")
    } else {
        Range::above(lo, hi, "", "", "")
    };
    if range.contains(v) {
        return Ok(v);
    }
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    match (lo == 0.0, closed_low) {
        (true, false) => anyhow::bail!(
            "{flag}: {v}{unit} is out of range: it must be positive, finite and at most {hi}{unit}"
        ),
        (true, true) => anyhow::bail!(
            "{flag}: {v}{unit} is out of range: it must be finite, ≥ 0 and at most {hi}{unit}"
        ),
        _ => {
            let op = if closed_low { "≤" } else { "<" };
            anyhow::bail!("{flag}: {v}{unit} is out of range: it must be finite with {lo}{unit} {op} value ≤ {hi}{unit}")
        }
    }
}

/// Checks an integer flag in `lo ..= hi`.
pub fn check_count(flag: &str, v: usize, lo: usize, hi: usize) -> anyhow::Result<usize> {
    if (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        anyhow::bail!("{flag}: {v} is out of range: it must lie in {lo} … {hi}")
    }
}

/// The frequency-grid flags shared by `simulate`, `apparent-mass` and `fit`
/// (the default sweep of docs/model.md §2.4, 0.25–20 Hz by 0.25 Hz), validated by
/// [`FrequencyArgs::grid`].
#[derive(Debug, Clone, clap::Args)]
pub struct FrequencyArgs {
    /// Lowest frequency, in Hz.
    #[arg(
        long = "f-min",
        default_value_t = 0.25,
        value_name = "HZ",
        allow_negative_numbers = true
    )]
    pub f_min: f64,
    /// Highest frequency, in Hz.
    #[arg(
        long = "f-max",
        default_value_t = 20.0,
        value_name = "HZ",
        allow_negative_numbers = true
    )]
    pub f_max: f64,
    /// Frequency step, in Hz.
    #[arg(
        long = "f-step",
        default_value_t = 0.25,
        value_name = "HZ",
        allow_negative_numbers = true
    )]
    pub f_step: f64,
}

impl FrequencyArgs {
    /// The validated grid: `0 < f_min ≤ f_max ≤` [`limits::MAX_FREQUENCY_HZ`],
    /// `f_step > 0`, at most [`limits::MAX_FREQUENCIES`] points.
    pub fn grid(&self) -> anyhow::Result<FrequencyGrid> {
        let hi = limits::MAX_FREQUENCY_HZ;
        let f_min = check_range("--f-min", self.f_min, 0.0, hi, false, "Hz")?;
        let f_max = check_range("--f-max", self.f_max, 0.0, hi, false, "Hz")?;
        let f_step = check_range("--f-step", self.f_step, 0.0, hi, false, "Hz")?;
        if f_max < f_min {
            anyhow::bail!("--f-max: {f_max} Hz is below --f-min {f_min} Hz");
        }
        // The point count and its cap are those of every grid read from a file.
        grid_points(
            "command line",
            ("--f-min", "--f-max", "--f-step"),
            f_min,
            f_max,
            f_step,
        )
        .map_err(|e| match e {
            InputError::Value {
                field,
                value,
                reason,
                hint,
                ..
            } => {
                let hint = if hint.is_empty() {
                    String::new()
                } else {
                    format!("; {hint}")
                };
                anyhow::anyhow!(
                    "{field}: {} Hz from {f_min} to {f_max} Hz {reason}{hint}",
                    cushion::io::show_number(value)
                )
            }
            other => other.into(),
        })?;
        Ok(FrequencyGrid::new(f_min, f_max, f_step)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frequency_flags_share_the_grid_cap_of_files() {
        let a = |f_min, f_max, f_step| FrequencyArgs {
            f_min,
            f_max,
            f_step,
        };
        assert_eq!(a(0.25, 20.0, 0.25).grid().unwrap().len, 80);
        // 0.25–20 Hz by 1e-7 Hz: 1.975e8 points, over io::range::MAX_GRID_POINTS = 100 000.
        let e = a(0.25, 20.0, 1e-7).grid().unwrap_err().to_string();
        for part in [
            "--f-step",
            "1e-7 Hz",
            "more than the 100000 allowed",
            "use a step of at least",
        ] {
            assert!(e.contains(part), "{part}: {e}");
        }
        assert_eq!(limits::MAX_FREQUENCIES, cushion::io::range::MAX_GRID_POINTS);
        assert!(a(0.25, 20.0, -1.0)
            .grid()
            .unwrap_err()
            .to_string()
            .contains("must be positive"));
        assert!(a(5.0, 2.0, 0.1)
            .grid()
            .unwrap_err()
            .to_string()
            .contains("below --f-min"));
        // The same range test as files: open below, closed above.
        assert!(
            check_range("--x", 0.0, 0.0, 1.0, false, "").is_err()
                && check_range("--x", 0.0, 0.0, 1.0, true, "").is_ok()
        );
        assert!(
            check_range("--x", 1.0, 0.0, 1.0, false, "").is_ok()
                && check_range("--x", f64::NAN, 0.0, 1.0, true, "").is_err()
        );
    }
}
