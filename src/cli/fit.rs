//! `cushion fit`: fits `K, C` of the apparent-mass model (masses fixed; one or
//! two moving masses; optional stationary-footrest ground term) to measured
//! data from a CSV file (paper §2.1), prints the parameters, the RMS error and
//! a fit-quality table, and optionally plots data and fit.

use crate::cli::common::{check_count, check_range, limits};
use crate::cli::output::{Console, OutputTarget};
use cushion::body::{fit, Axis, BodyModel, FitResult, FitSpec, FitStatus, MeasuredData};
use cushion::io::measured_csv::load_measured_csv;
use cushion::report::svg::{line_chart, Series};
use serde::Serialize;
use std::path::PathBuf;

/// Largest mass `--masses` accepts \[kg\].
pub const MAX_MASS_KG: f64 = 500.0;

/// Output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Human-readable parameters, errors and the fit-quality table.
    Text,
    /// JSON with the same content.
    Json,
}

/// Arguments of `cushion fit`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Measured data: CSV with header `frequency_hz,modulus_kg[,phase_deg]`.
    #[arg(long, value_name = "FILE.csv")]
    pub data: PathBuf,
    /// Vibration axis of the data (sets the default masses).
    #[arg(long, default_value = "z", value_name = "x|y|z")]
    pub axis: String,
    /// Number of moving masses: 1 (m1) or 2 (m1 and m3). Default: 1 for z, 2 for x and y.
    #[arg(long, value_name = "1|2")]
    pub moving: Option<usize>,
    /// Also fit a stationary-footrest ground term (K_g + s C_g)/s².
    #[arg(long)]
    pub ground: bool,
    /// Fixed masses `m1,m2[,m3]` in kg (m2 rigid with the seat). Default from
    /// Table 1: z 45.6,6.0 (with --moving 2: 45.6,6.0,11.5); x/y 45.6,6.0
    /// (with --moving 2: 22.8,6.0,22.8).
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "M1,M2[,M3]",
        allow_negative_numbers = true
    )]
    pub masses: Option<Vec<f64>>,
    /// Fit modulus and phase together (needs a phase_deg column).
    #[arg(long)]
    pub phase: bool,
    /// Number of Levenberg–Marquardt starts.
    #[arg(long, default_value_t = 16)]
    pub starts: usize,
    /// Seed of the multi-start perturbations.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Frequency grid `--f-min`, `--f-max`, `--f-step`, in Hz.
    #[command(flatten)]
    pub freq: super::common::FrequencyArgs,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    pub format: Format,
    /// Draw the data (markers) and the fitted modulus (line) to this SVG file
    /// (- for standard output; the report then goes to standard error).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<OutputTarget>,
    /// Write the fitted set as a parameter file usable by `apparent-mass --params`
    /// (- for standard output; the report then goes to standard error).
    #[arg(long = "save-params", value_name = "FILE.toml")]
    pub save_params: Option<OutputTarget>,
    /// Id of the saved set.
    #[arg(long, default_value = "fitted")]
    pub id: String,
}

/// The validated configuration of `cushion fit`.
#[derive(Debug)]
struct Config {
    data_file: PathBuf,
    axis: Axis,
    spec: FitSpec,
    format: Format,
    plot: Option<OutputTarget>,
    save_params: Option<OutputTarget>,
    id: String,
    console: Console,
}

/// Default masses `[m1, m2(, m3)]` \[kg\] per axis and number of moving masses (Table 1).
pub fn default_masses(axis: Axis, moving: usize) -> Vec<f64> {
    match (axis, moving) {
        (Axis::Z, 1) | (Axis::X | Axis::Y, 1) => vec![45.6, 6.0],
        (Axis::Z, _) => vec![45.6, 6.0, 11.5],
        (Axis::X | Axis::Y, _) => vec![22.8, 6.0, 22.8],
    }
}

fn validate(args: Args) -> anyhow::Result<Config> {
    let axis: Axis = args.axis.parse()?;
    let moving = args.moving.unwrap_or(if axis == Axis::Z { 1 } else { 2 });
    if !(1..=2).contains(&moving) {
        anyhow::bail!("--moving: {moving} is not 1 or 2");
    }
    let masses = args.masses.unwrap_or_else(|| default_masses(axis, moving));
    if masses.len() != moving + 1 {
        anyhow::bail!(
            "--masses: {} values given; with --moving {moving} give {} (m1,m2{})",
            masses.len(),
            moving + 1,
            if moving == 2 { ",m3" } else { "" }
        );
    }
    for (name, m) in ["m1", "m2", "m3"].iter().zip(&masses) {
        check_range(
            &format!("--masses: {name}"),
            *m,
            0.0,
            MAX_MASS_KG,
            false,
            "kg",
        )?;
    }
    check_count("--starts", args.starts, 1, limits::MAX_ITERATIONS)?;
    let console = Console::new(&[
        ("--plot", args.plot.as_ref()),
        ("--save-params", args.save_params.as_ref()),
    ])?;
    let mut moving_masses = vec![masses[0]];
    if moving == 2 {
        moving_masses.push(masses[2]);
    }
    let spec = FitSpec {
        rigid_mass_kg: masses[1],
        moving_masses_kg: moving_masses,
        ground: args.ground,
        with_phase: args.phase,
        grid: args.freq.grid()?,
        starts: args.starts,
        seed: args.seed,
    };
    if args.id.trim().is_empty() {
        anyhow::bail!("--id: must not be empty");
    }
    Ok(Config {
        data_file: args.data,
        axis,
        spec,
        format: args.format,
        plot: args.plot,
        save_params: args.save_params,
        id: args.id.trim().to_string(),
        console,
    })
}

/// Fitted parameters under Table 1's names.
#[derive(Debug, Serialize)]
struct Parameters {
    m1_kg: f64,
    m2_kg: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    m3_kg: Option<f64>,
    kb_n_per_m: f64,
    cb_ns_per_m: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    kf_n_per_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    cf_ns_per_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    kg_n_per_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    cg_ns_per_m: Option<f64>,
}

impl Parameters {
    fn of(model: &BodyModel) -> Self {
        let m1 = &model.moving[0];
        let m3 = model.moving.get(1);
        Parameters {
            m1_kg: m1.mass_kg,
            m2_kg: model.rigid_mass_kg,
            m3_kg: m3.map(|m| m.mass_kg),
            kb_n_per_m: m1.stiffness_n_per_m,
            cb_ns_per_m: m1.damping_ns_per_m,
            kf_n_per_m: m3.map(|m| m.stiffness_n_per_m),
            cf_ns_per_m: m3.map(|m| m.damping_ns_per_m),
            kg_n_per_m: model.ground.map(|g| g.stiffness_n_per_m),
            cg_ns_per_m: model.ground.map(|g| g.damping_ns_per_m),
        }
    }
}

#[derive(Debug, Serialize)]
struct Report<'a> {
    data: String,
    axis: Axis,
    moving: usize,
    ground: bool,
    with_phase: bool,
    static_mass_kg: f64,
    parameters: Parameters,
    initial_parameters: Parameters,
    #[serde(flatten)]
    result: &'a FitResult,
}

fn text_report(cfg: &Config, r: &FitResult) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let m = &r.model;
    let _ = writeln!(
        o,
        "fit of {} ({} axis): {} moving mass(es){}{}",
        cfg.data_file.display(),
        cfg.axis,
        m.moving.len(),
        if m.ground.is_some() {
            " + ground term"
        } else {
            ""
        },
        if cfg.spec.with_phase {
            ", modulus and phase"
        } else {
            ", modulus"
        }
    );
    let _ = writeln!(
        o,
        "static mass {:.3} kg (m2 = {} kg rigid)",
        m.static_mass_kg(),
        m.rigid_mass_kg
    );
    for (k, mm) in m.moving.iter().enumerate() {
        let (kn, cn) = if k == 0 {
            ("K_b", "C_b")
        } else {
            ("K_f", "C_f")
        };
        let name = if k == 0 { "m1" } else { "m3" };
        let _ = writeln!(
            o,
            "  {name} = {} kg: {kn} = {:.6e} N/m, {cn} = {:.6e} N s/m  \
             (f_n = {:.3} Hz, zeta = {:.3})",
            mm.mass_kg,
            mm.stiffness_n_per_m,
            mm.damping_ns_per_m,
            mm.natural_frequency_hz(),
            mm.damping_ratio()
        );
    }
    if let Some(g) = &m.ground {
        let _ = writeln!(
            o,
            "  ground: K_g = {:.6e} N/m, C_g = {:.6e} N s/m",
            g.stiffness_n_per_m, g.damping_ns_per_m
        );
    }
    let _ = writeln!(
        o,
        "RMS modulus error {:.4} kg ({:.2} % of static mass), max {:.4} kg over {} points",
        r.rms_modulus_kg,
        100.0 * r.rms_modulus_kg / m.static_mass_kg(),
        r.max_abs_error_kg,
        r.points.len()
    );
    if let Some(c) = r.rms_complex_kg {
        let _ = writeln!(o, "RMS complex error {c:.4} kg");
    }
    let _ = match &r.status {
        FitStatus::Converged => writeln!(
            o,
            "status: converged ({} starts, {} evaluations)",
            r.starts, r.evaluations
        ),
        FitStatus::Stopped(why) => writeln!(
            o,
            "status: stopped without meeting the convergence test: {why} ({} starts)",
            r.starts
        ),
    };
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "{:>8} {:>12} {:>12} {:>10} {:>12} {:>12}",
        "f_hz", "measured_kg", "model_kg", "error_kg", "meas_ph_deg", "model_ph_deg"
    );
    for p in &r.points {
        let mp = p
            .measured_phase_deg
            .map(|v| format!("{v:.2}"))
            .unwrap_or_else(|| "-".into());
        let _ = writeln!(
            o,
            "{:>8.3} {:>12.4} {:>12.4} {:>10.4} {:>12} {:>12.2}",
            p.f_hz, p.measured_modulus_kg, p.model_modulus_kg, p.error_kg, mp, p.model_phase_deg
        );
    }
    o
}

fn plot(
    target: &OutputTarget,
    data: &MeasuredData,
    r: &FitResult,
    spec: &FitSpec,
) -> anyhow::Result<()> {
    let (f0, f1) = (r.points[0].f_hz, r.points[r.points.len() - 1].f_hz);
    let n = 400;
    let line: Vec<(f64, f64)> = (0..=n)
        .map(|i| f0 + (f1 - f0) * i as f64 / n as f64)
        .map(|f| (f, r.model.modulus_kg(f)))
        .collect();
    let pts: Vec<(f64, f64)> = data
        .f_hz
        .iter()
        .zip(&data.modulus_kg)
        .filter(|(f, _)| **f >= f0 - 1e-9 && **f <= f1 + 1e-9)
        .map(|(f, m)| (*f, *m))
        .collect();
    let series = [
        Series {
            label: "measured".into(),
            points: pts,
            markers: true,
        },
        Series {
            label: format!(
                "fit ({} moving{})",
                spec.moving_masses_kg.len(),
                if spec.ground { " + ground" } else { "" }
            ),
            points: line,
            markers: false,
        },
    ];
    let title = format!("Apparent-mass fit, RMS {:.3} kg", r.rms_modulus_kg);
    target.write_svg(|p| line_chart(p, &title, "frequency [Hz]", "|M| [kg]", &series))
}

/// The fitted set in the parameter-file format (`[[set]]`, Table 1 field names).
fn param_file_text(cfg: &Config, m: &BodyModel) -> anyhow::Result<String> {
    let p = Parameters::of(m);
    let mut s = format!(
        "# Fitted by `cushion fit` from {}\n[[set]]\nid = {:?}\naxis = \"{}\"\ncondition = \"custom\"\nsetting = \"fitted\"\nm1_kg = {:?}\nm2_kg = {:?}\n",
        cfg.data_file.display(),
        cfg.id,
        cfg.axis,
        p.m1_kg,
        p.m2_kg
    );
    match (p.m3_kg, m.ground) {
        (Some(_), Some(_)) => anyhow::bail!("--save-params: a set with both m3 and a ground term has no parameter-file form (Table 1 gives K_f, C_f to one or the other)"),
        (Some(m3), None) => s += &format!("m3_kg = {m3:?}\n"),
        _ => {}
    }
    s += &format!(
        "kb_n_per_m = {:?}\ncb_ns_per_m = {:?}\n",
        p.kb_n_per_m, p.cb_ns_per_m
    );
    if let (Some(k), Some(c)) = (
        p.kf_n_per_m.or(p.kg_n_per_m),
        p.cf_ns_per_m.or(p.cg_ns_per_m),
    ) {
        s += &format!("kf_n_per_m = {k:?}\ncf_ns_per_m = {c:?}\n");
    }
    Ok(s)
}

/// Runs `cushion fit`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let cfg = validate(args)?;
    let data = load_measured_csv(&cfg.data_file)?;
    let r =
        fit(&data, &cfg.spec).map_err(|e| anyhow::anyhow!("{}: {e}", cfg.data_file.display()))?;
    let rep = Report {
        data: cfg.data_file.display().to_string(),
        axis: cfg.axis,
        moving: cfg.spec.moving_masses_kg.len(),
        ground: cfg.spec.ground,
        with_phase: cfg.spec.with_phase,
        static_mass_kg: r.model.static_mass_kg(),
        parameters: Parameters::of(&r.model),
        initial_parameters: Parameters::of(&r.initial),
        result: &r,
    };
    // The guard runs on every fit, whatever the format: no NaN reaches the text report either.
    let json = cushion::report::finite::to_json_string(&rep)
        .map_err(|e| anyhow::anyhow!("{}: fit result: {e}", cfg.data_file.display()))?;
    match cfg.format {
        Format::Text => cfg.console.print(&text_report(&cfg, &r))?,
        Format::Json => cfg.console.print(&json)?,
    }
    let rel = r.rms_modulus_kg / r.model.static_mass_kg();
    if rel > 0.1 {
        eprintln!("warning: poor fit: RMS modulus error is {:.0} % of the static mass; check the masses, --moving and --ground", 100.0 * rel);
    }
    if let FitStatus::Stopped(why) = &r.status {
        eprintln!("warning: the best start stopped without meeting the convergence test: {why}");
    }
    if !r.parameters_at_bound.is_empty() {
        eprintln!(
            "warning: {} ended on the bound of the fit (e^±40): the data do not determine them",
            r.parameters_at_bound.join(", ")
        );
    }
    if let Some(t) = &cfg.plot {
        plot(t, &data, &r, &cfg.spec)?;
        t.note_written();
    }
    if let Some(t) = &cfg.save_params {
        t.write_str(&param_file_text(&cfg, &r.model)?)?;
        t.note_written();
    }
    Ok(())
}
