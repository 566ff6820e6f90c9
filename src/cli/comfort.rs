//! `cushion comfort DESIGN [--spectrum EM1..EM9|FILE] [--time-history FILE]
//! [--method linear|nonlinear] [--duration S] [--seed N] [--json FILE] [--plot DIR]
//! [--occupant FILE] [--materials DIR]`: the whole-body vibration comfort of
//! a design (SEAT, weighted r.m.s., VDV, crest factor, transmissibility peak).
//!
//! DESIGN is a design file or a reference design name. The seat-surface
//! acceleration is that of the pelvis `M_Is2`. See `comfort::assess` for the
//! four routes (linear/nonlinear × PSD/record). With `--population FILE`
//! every member of the population is assessed ([`run_population`]).

use cushion::io::comfort_csv as files;
use cushion::report::comfort_plots as plots;

use super::common::{
    check_range, design, library, limits, load_population_for, occupant, opt_cell,
};
use super::output::{Console, OutputTarget};
use anyhow::Context;
use cushion::comfort::assess::{assess, ComfortAssessment, ComfortInput, ComfortOptions, Method};
use cushion::comfort::spectra::{InputSpectrum, Iso7096Class};
use cushion::comfort::weighting::Weighting;
use cushion::contact::statics::solve_static;
use cushion::contact::ContactSystem;
use cushion::population_eval::comfort::{evaluate_comfort, ComfortEvaluation};
use cushion::report::population_export::comfort_population_csv;
use cushion::report::population_plots::comfort_population_svg;
use std::path::{Path, PathBuf};

/// Most samples of a record read with `--time-history` or synthesised
/// (see [`limits::MAX_SAMPLES`]).
pub const MAX_SAMPLES: f64 = limits::MAX_SAMPLES;

/// Response method on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// Linearised about static equilibrium (frequency domain for PSD inputs).
    Linear,
    /// Nonlinear time integration driven by a record.
    Nonlinear,
}

/// Arguments of `cushion comfort` (raw).
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Design file (TOML) or reference design name (stiff, shaped-3mat, …).
    pub design: String,
    /// Input spectrum: an ISO 7096 class EM1 … EM9, or a PSD CSV file (f_hz, psd_m2s4_per_hz).
    #[arg(long, value_name = "EM1..EM9|FILE", conflicts_with = "time_history")]
    pub spectrum: Option<String>,
    /// Measured floor acceleration CSV file (t_s, accel_ms2), uniformly sampled.
    #[arg(long, value_name = "FILE")]
    pub time_history: Option<PathBuf>,
    /// Response method.
    #[arg(long, value_enum, default_value_t = MethodArg::Linear)]
    pub method: MethodArg,
    /// Length of the record synthesised from a PSD, in s.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 60.0,
        allow_negative_numbers = true
    )]
    pub duration: f64,
    /// Seed of the synthesised record.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,
    /// Sample rate of the synthesised record, in Hz (must exceed 200 Hz).
    #[arg(long, value_name = "HZ", default_value_t = cushion::comfort::synth::DEFAULT_SAMPLE_RATE_HZ, allow_negative_numbers = true)]
    pub sample_rate: f64,
    /// Start of the time-domain analysis window, in s.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 2.0,
        allow_negative_numbers = true
    )]
    pub settle: f64,
    /// Frequency weighting (Wk for the vertical seat axis).
    #[arg(long, default_value = "Wk")]
    pub weighting: String,
    /// Write the JSON report to FILE (- for standard output).
    #[arg(long, value_name = "FILE")]
    pub json: Option<OutputTarget>,
    /// Write transmissibility.svg and psd.svg into the directory DIR.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<OutputTarget>,
    /// Write the floor record used (synthesised or read) as CSV (t_s, accel_ms2) to FILE (- for standard output).
    #[arg(long, value_name = "FILE")]
    pub write_record: Option<OutputTarget>,
    /// Occupant file (TOML) instead of the embedded reference.
    #[arg(long, value_name = "FILE")]
    pub occupant: Option<PathBuf>,
    /// Directory of material files instead of the embedded library.
    #[arg(long, value_name = "DIR")]
    pub materials: Option<PathBuf>,
    /// Population file: assess the design for each member, with the worst case
    /// and population-comfort.svg (docs/occupants.md).
    #[arg(long, value_name = "FILE", conflicts_with = "write_record")]
    pub population: Option<PathBuf>,
    /// With --population: write the per-member CSV table to FILE (- for standard output).
    #[arg(long, value_name = "FILE", requires = "population")]
    pub csv: Option<OutputTarget>,
}

/// The validated configuration of `cushion comfort`.
#[derive(Debug)]
pub struct Config {
    /// The seat input: an ISO 7096 class, a PSD file or a measured record.
    pub input: ComfortInput,
    /// Input label for the report.
    pub label: String,
    /// Quadrature and band of the frequency-domain assessment.
    pub options: ComfortOptions,
}

/// Validates the raw arguments (reads the input file if any).
pub fn configure(args: &Args) -> anyhow::Result<Config> {
    let method = match args.method {
        MethodArg::Linear => Method::Linear,
        MethodArg::Nonlinear => Method::Nonlinear,
    };
    check_range(
        "--duration",
        args.duration,
        0.0,
        limits::MAX_DURATION_S,
        false,
        "s",
    )?;
    if !(args.sample_rate.is_finite()
        && args.sample_rate > 2.0 * cushion::comfort::weighting::F2_HZ)
    {
        anyhow::bail!(
            "--sample-rate: {} Hz must exceed 200 Hz (twice the weighting's band limit f2)",
            args.sample_rate
        );
    }
    check_range(
        "--sample-rate",
        args.sample_rate,
        0.0,
        limits::MAX_SAMPLE_RATE_HZ,
        false,
        "Hz",
    )?;
    let samples = args.duration * args.sample_rate;
    if samples > MAX_SAMPLES {
        anyhow::bail!(
            "--duration, --sample-rate: {} s at {} Hz is {samples:.3e} samples, more than the {MAX_SAMPLES:.0e} allowed; shorten the record or lower the rate",
            args.duration,
            args.sample_rate
        );
    }
    if !(args.settle.is_finite() && args.settle >= 0.0 && args.settle < args.duration) {
        anyhow::bail!(
            "--settle: {} s must be ≥ 0 and shorter than --duration ({} s)",
            args.settle,
            args.duration
        );
    }
    let options = ComfortOptions {
        method,
        weighting: Weighting::parse(&args.weighting).context("--weighting")?,
        duration_s: args.duration,
        seed: args.seed,
        dt_s: 1.0 / args.sample_rate,
        settle_s: args.settle,
        ..Default::default()
    };
    let (input, label) = match (&args.spectrum, &args.time_history) {
        (Some(s), None) => match Iso7096Class::parse(s) {
            Ok(c) => (ComfortInput::Spectrum(InputSpectrum::Class(c)), c.name().to_string()),
            Err(_) if Path::new(s).is_file() => {
                (ComfortInput::Spectrum(InputSpectrum::Table(files::load_psd(Path::new(s))?)), s.clone())
            }
            Err(_) => anyhow::bail!("--spectrum: '{s}' is neither an ISO 7096 class (EM1 … EM9) nor a readable PSD file"),
        },
        (None, Some(p)) => {
            let r = files::load_time_history(p)?;
            if r.accel_ms2.len() as f64 > MAX_SAMPLES {
                anyhow::bail!("{}: {} samples, more than the {MAX_SAMPLES:.0e} allowed", p.display(), r.accel_ms2.len());
            }
            let fs = 1.0 / r.dt_s;
            if fs <= 2.0 * cushion::comfort::weighting::F2_HZ {
                anyhow::bail!(
                    "{}: field 't_s': sample rate {fs:.3} Hz is too low for the digital weighting: it must exceed 200 Hz (twice f2)",
                    p.display()
                );
            }
            (ComfortInput::Record(r), p.display().to_string())
        }
        (None, None) => anyhow::bail!("give the input: --spectrum EM1..EM9|FILE or --time-history FILE"),
        (Some(_), Some(_)) => anyhow::bail!("give either --spectrum or --time-history, not both"),
    };
    Ok(Config {
        input,
        label,
        options,
    })
}

fn summary(design: &str, a: &ComfortAssessment) -> String {
    let opt = |v: Option<f64>, unit: &str| {
        v.map(|v| format!("{v:.4} {unit}"))
            .unwrap_or_else(|| "–".into())
    };
    let mut s = format!(
        "comfort of {design}: input {} ({} method, {} domain, {})\n",
        a.spectrum, a.method, a.domain, a.weighting
    );
    s += &format!("  input r.m.s.            {:.4} m/s²\n", a.input_rms_ms2);
    s += &format!(
        "  input weighted r.m.s.   {:.4} m/s²\n",
        a.input_weighted_rms_ms2
    );
    s += &format!(
        "  seat weighted r.m.s.    {:.4} m/s²\n",
        a.seat_weighted_rms_ms2
    );
    s += &format!("  SEAT                    {:.2} %\n", a.seat_percent);
    if let (Some(f), Some(t)) = (a.seat_percent_frequency_domain, a.seat_percent_time_domain) {
        s += &format!("  SEAT freq. / time dom.  {f:.2} % / {t:.2} %\n");
    }
    s += &format!(
        "  VDV (seat)              {}\n",
        opt(a.vdv_ms175, "m/s^1.75")
    );
    s += &format!("  crest factor (seat)     {}\n", opt(a.crest_factor, ""));
    s += &format!(
        "  transmissibility peak   {:.4} at {:.2} Hz\n",
        a.transmissibility_peak, a.transmissibility_peak_hz
    );
    if a.tissue_bottoming_out == Some(true) {
        s += "  warning: tissue bottoming out during the run (compression ratio ≥ 0.95)\n";
    }
    s
}

/// Runs `cushion comfort`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if let Some(p) = &args.population {
        return run_population(&args, p, args.csv.as_ref());
    }
    let cfg = configure(&args)?;
    let console = Console::new(&[
        ("--json", args.json.as_ref()),
        ("--plot", args.plot.as_ref()),
        ("--write-record", args.write_record.as_ref()),
    ])?;
    let plot_dir = args.plot.as_ref().map(|p| p.dir("--plot")).transpose()?;
    let lib = library(args.materials.as_ref())?;
    let occ = occupant(args.occupant.as_ref())?;
    let d = design(&args.design, &lib)?;
    let sys = ContactSystem::new(&occ, &d, &lib).with_context(|| format!("design {}", d.name))?;
    let st =
        solve_static(&sys).with_context(|| format!("design {}: static equilibrium", d.name))?;
    if let Some(t) = &args.write_record {
        let rec = match &cfg.input {
            ComfortInput::Record(r) => r.clone(),
            ComfortInput::Spectrum(s) => cushion::comfort::synth::synthesize(
                s,
                cfg.options.duration_s,
                cfg.options.dt_s,
                cushion::comfort::BAND_HZ,
                cfg.options.seed,
            )?,
        };
        t.write_csv("--write-record", &files::time_history_csv(&rec))?;
        t.note_written();
    }
    let a = assess(&sys, &st, &cfg.input, &cfg.label, &cfg.options)
        .with_context(|| format!("design {}", d.name))?;
    // The guard runs whether or not --json is given: no NaN reaches the summary either.
    cushion::report::finite::check_finite(&a)
        .with_context(|| format!("design {}: comfort assessment", d.name))?;
    console.print(&summary(&d.name, &a))?;
    if let Some(t) = &args.json {
        let mut v = serde_json::to_value(&a)?;
        v["design"] = serde_json::Value::String(d.name.clone());
        t.write_json("--json", &v)?;
        t.note_written();
    }
    if let Some(dir) = plot_dir {
        super::output::write_svgs_noted(dir, plots::comfort_plots(&a)?)?;
    }
    Ok(())
}

// ------------------------------------------------ --population FILE

/// The console table of a comfort evaluation.
pub fn comfort_summary(e: &ComfortEvaluation) -> String {
    let mut s = format!(
        "comfort of {} over population '{}', input {} ({} members):\n",
        e.design,
        e.population,
        e.input,
        e.members.len()
    );
    s += &format!(
        "  {:<28} {:>8} {:>9} {:>14} {:>10} {:>10}\n",
        "member", "mass_kg", "seat_pct", "seat_rms_ms2", "vdv", "peak_hz"
    );
    for m in &e.members {
        s += &format!(
            "  {:<28} {:>8.1} {:>9.2} {:>14.4} {:>10} {:>10.2}\n",
            m.label,
            m.body_mass_kg,
            m.seat_percent,
            m.seat_weighted_rms_ms2,
            opt_cell(m.vdv_ms175, 4),
            m.transmissibility_peak_hz
        );
    }
    let w = &e.worst;
    s += &format!(
        "  worst SEAT {:.2} % ({}), worst seat weighted r.m.s. {:.4} m/s² ({})\n",
        w.seat_percent.value,
        w.seat_percent.label,
        w.seat_weighted_rms_ms2.value,
        w.seat_weighted_rms_ms2.label
    );
    if let Some(v) = &w.vdv_ms175 {
        s += &format!("  worst VDV {:.4} m/s^1.75 ({})\n", v.value, v.label);
    }
    if !w.tissue_bottoming_out.is_empty() {
        s += &format!(
            "  warning: tissue bottoming out for {}\n",
            w.tissue_bottoming_out.join(", ")
        );
    }
    s
}

/// `cushion comfort DESIGN --population FILE`: comfort per member, the worst
/// case, JSON/CSV and `population-comfort.svg`.
pub fn run_population(args: &Args, path: &Path, csv: Option<&OutputTarget>) -> anyhow::Result<()> {
    let cfg = configure(args)?;
    let console = Console::new(&[
        ("--json", args.json.as_ref()),
        ("--csv", csv),
        ("--plot", args.plot.as_ref()),
    ])?;
    let plot_dir = args.plot.as_ref().map(|p| p.dir("--plot")).transpose()?;
    let lib = library(args.materials.as_ref())?;
    let pop = load_population_for(path, args.occupant.as_ref())?;
    let d = design(&args.design, &lib)?;
    // The design must assemble for the reference first: its own errors name it.
    ContactSystem::new(&occupant(args.occupant.as_ref())?, &d, &lib)
        .with_context(|| format!("design {}", d.name))?;
    let e = evaluate_comfort(&pop, &d, &lib, &cfg.input, &cfg.label, &cfg.options).map_err(
        |(label, err)| {
            anyhow::anyhow!(
                "design {}: member '{label}' of {}: {err}",
                d.name,
                path.display()
            )
        },
    )?;
    cushion::report::finite::check_finite(&e)
        .with_context(|| format!("design {}: comfort over the population", d.name))?;
    console.print(&comfort_summary(&e))?;
    if let Some(t) = &args.json {
        t.write_json("--json", &e)?;
        t.note_written();
    }
    if let Some(t) = csv {
        t.write_csv(
            "--csv",
            &comfort_population_csv(&e).context("cannot format the per-member CSV table")?,
        )?;
        t.note_written();
    }
    if let Some(dir) = plot_dir {
        super::output::write_svgs_noted(dir, [comfort_population_svg(&e)?])?;
    }
    Ok(())
}
