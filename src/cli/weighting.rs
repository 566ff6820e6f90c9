//! `cushion weighting Wk|Wd|Wc [--f 0.5,1,2] [--format text|json|csv]`:
//! prints the ISO 2631-1 weighting `W(j2πf)` (magnitude and phase) at the
//! given frequencies (default: the one-third-octave bands 0.5–80 Hz).

use super::common::{check_range, limits};
use super::output::TableFormat;
use cushion::comfort::weighting::Weighting;
use serde::Serialize;

/// Arguments of `cushion weighting`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The weighting: Wk (vertical, seat), Wd (horizontal), Wc (backrest x).
    pub weighting: String,
    /// Frequencies in Hz, comma-separated (at most 100000, each in (0, 1000] Hz).
    #[arg(
        long = "f",
        value_name = "HZ,HZ,…",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub f: Vec<f64>,
    /// Output format on stdout.
    #[arg(long, default_value = "text", value_parser = TableFormat::parser(
        "A human-readable table",
        "`{\"weighting\",\"points\":[{\"f_hz\",\"magnitude\",\"phase_deg\"}]}`",
        "`f_hz,magnitude,phase_deg` rows",
    ))]
    pub format: TableFormat,
}

/// One point of the output.
#[derive(Debug, Serialize)]
pub struct Point {
    /// Frequency \[Hz\].
    pub f_hz: f64,
    /// `|W|` [-].
    pub magnitude: f64,
    /// `arg W` \[degrees\].
    pub phase_deg: f64,
}

/// The JSON output.
#[derive(Debug, Serialize)]
pub struct Output {
    /// Weighting name.
    pub weighting: String,
    /// Points in the order given.
    pub points: Vec<Point>,
}

/// The one-third-octave band centres `10^(x/10)` from 0.5 to 80 Hz \[Hz\].
pub fn third_octave_bands() -> Vec<f64> {
    (-3..=19).map(|x| 10f64.powf(x as f64 / 10.0)).collect()
}

/// Evaluates `w` at `f` (validated: at most
/// [`limits::MAX_FREQUENCIES`] frequencies, each finite in (0, [`limits::MAX_FREQUENCY_HZ`]] Hz).
pub fn evaluate(w: Weighting, f: &[f64]) -> anyhow::Result<Output> {
    if f.len() > limits::MAX_FREQUENCIES {
        anyhow::bail!(
            "--f: {} frequencies given, more than the {} allowed",
            f.len(),
            limits::MAX_FREQUENCIES
        );
    }
    let mut points = Vec::with_capacity(f.len());
    for &f_hz in f {
        check_range("--f", f_hz, 0.0, limits::MAX_FREQUENCY_HZ, false, "Hz")?;
        let r = w.response(f_hz);
        points.push(Point {
            f_hz,
            magnitude: r.norm(),
            phase_deg: r.arg().to_degrees(),
        });
    }
    Ok(Output {
        weighting: w.name().to_string(),
        points,
    })
}

pub use super::output::emit;

/// Runs `cushion weighting`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let w = Weighting::parse(&args.weighting)?;
    let f = if args.f.is_empty() {
        third_octave_bands()
    } else {
        args.f
    };
    let out = evaluate(w, &f)?;
    let text = args.format.render(
        &out,
        || {
            let mut s = String::from("f_hz,magnitude,phase_deg\n");
            for p in &out.points {
                s += &format!("{},{},{}\n", p.f_hz, p.magnitude, p.phase_deg);
            }
            s
        },
        || {
            let mut s = format!(
                "{} (ISO 2631-1)\n{:>10} {:>10} {:>10}\n",
                out.weighting, "f [Hz]", "|W|", "phase [°]"
            );
            for p in &out.points {
                s += &format!(
                    "{:>10.4} {:>10.4} {:>10.2}\n",
                    p.f_hz, p.magnitude, p.phase_deg
                );
            }
            s
        },
    )?;
    emit(&text)
}
