//! `cushion spectrum EM1..EM9 [--format text|json|csv] [--f-min HZ] [--f-max HZ] [--df HZ]`:
//! prints an ISO 7096 input class's target PSD and its r.m.s. over the
//! class's band (0.89–11.22 Hz for EM1–EM4 and EM7, 0.89–17.78 Hz for EM5,
//! EM6, EM8, EM9) as `band_rms_ms2`. The CSV output (`# ` comment line first)
//! reads back as a user PSD file for `cushion comfort --spectrum FILE`.

use super::common::{check_range, limits};
use super::output::TableFormat;
use cushion::comfort::spectra::Iso7096Class;
use serde::Serialize;

/// Arguments of `cushion spectrum`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The ISO 7096 class, EM1 … EM9.
    pub class: String,
    /// Output format on stdout.
    #[arg(long, default_value = "text", value_parser = TableFormat::parser(
        "A human-readable table",
        "`{\"spectrum\",\"band_hz\",\"band_rms_ms2\",\"points\":[{\"f_hz\",\"psd_m2s4_per_hz\"}]}`",
        "`f_hz,psd_m2s4_per_hz` rows after a `#` comment with the band r.m.s",
    ))]
    pub format: TableFormat,
    /// Lowest frequency listed, in Hz.
    #[arg(long, default_value_t = 0.25, allow_negative_numbers = true)]
    pub f_min: f64,
    /// Highest frequency listed, in Hz.
    #[arg(long, default_value_t = 25.0, allow_negative_numbers = true)]
    pub f_max: f64,
    /// Frequency step of the listing, in Hz.
    #[arg(long, default_value_t = 0.25, allow_negative_numbers = true)]
    pub df: f64,
}

/// One PSD point.
#[derive(Debug, Serialize)]
pub struct Point {
    /// Frequency \[Hz\].
    pub f_hz: f64,
    /// `G(f)` [(m/s²)²/Hz].
    pub psd_m2s4_per_hz: f64,
}

/// The JSON output.
#[derive(Debug, Serialize)]
pub struct Output {
    /// Class name.
    pub spectrum: String,
    /// Band of the r.m.s. \[Hz\].
    pub band_hz: (f64, f64),
    /// r.m.s. over the band \[m/s²\].
    pub band_rms_ms2: f64,
    /// The listed PSD.
    pub points: Vec<Point>,
}

/// Validated listing grid `f_min, f_min + df, … ≤ f_max` \[Hz\].
fn grid(f_min: f64, f_max: f64, df: f64) -> anyhow::Result<Vec<f64>> {
    check_range("--f-min", f_min, 0.0, limits::MAX_FREQUENCY_HZ, true, "Hz")?;
    check_range("--f-max", f_max, 0.0, limits::MAX_FREQUENCY_HZ, false, "Hz")?;
    if f_max <= f_min {
        anyhow::bail!("--f-max: {f_max} Hz must be above --f-min ({f_min} Hz)");
    }
    check_range("--df", df, 0.0, limits::MAX_FREQUENCY_HZ, false, "Hz")?;
    let n = ((f_max - f_min) / df + 1e-9).floor() + 1.0;
    if n > limits::MAX_FREQUENCIES as f64 {
        anyhow::bail!("--df: {df} Hz from {f_min} to {f_max} Hz gives {n:.0} points, more than the {} allowed", limits::MAX_FREQUENCIES);
    }
    Ok(cushion::contact::linear::frequency_grid(f_min, f_max, df))
}

/// Runs `cushion spectrum`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let c = Iso7096Class::parse(&args.class)?;
    let out = Output {
        spectrum: c.name().to_string(),
        band_hz: c.rms_band_hz(),
        band_rms_ms2: c.band_rms_ms2(),
        points: grid(args.f_min, args.f_max, args.df)?
            .into_iter()
            .map(|f_hz| Point {
                f_hz,
                psd_m2s4_per_hz: c.psd(f_hz),
            })
            .collect(),
    };
    let (lo, hi) = out.band_hz;
    let text = args.format.render(
        &out,
        || {
            let mut s = format!(
                "# spectrum {} band {lo}-{hi} Hz band_rms_ms2 {}\nf_hz,psd_m2s4_per_hz\n",
                out.spectrum, out.band_rms_ms2
            );
            for p in &out.points {
                s += &format!("{},{}\n", p.f_hz, p.psd_m2s4_per_hz);
            }
            s
        },
        || {
            let mut s = format!(
                "{} (ISO 7096): r.m.s. over {lo}–{hi} Hz = {:.4} m/s²\n",
                out.spectrum, out.band_rms_ms2
            );
            s += &format!("{:>10} {:>14}\n", "f [Hz]", "PSD [(m/s²)²/Hz]");
            for p in &out.points {
                s += &format!("{:>10.3} {:>14.6}\n", p.f_hz, p.psd_m2s4_per_hz);
            }
            s
        },
    )?;
    super::output::emit(&text)
}
