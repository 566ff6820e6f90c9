//! `cushion occupant from-pressure-map RECORDING... --cushion DESIGN...
//! [--mass KG] [--hip-breadth-mm MM] --out person.toml`: the occupant
//! surface whose simulated maps on the cushions match the recordings
//! (docs/pressure-mat.md §4). The recordings are placed on the design's grid
//! (the midpoint of the tuberosity peaks on the seat's centre line, the
//! mat's back edge at the back of the seat) and fitted over the reference
//! surface scaled to the person's mass and hip breadth. The result is an
//! ordinary occupant surface file: `cushion simulate SURFACE-DESIGN
//! --occupant person.toml`.

use super::output::OutputTarget;
use super::recording_input::{check_load, read_recording, recorded_map, RecordingArgs};
use anyhow::Context;
use cushion::io::defaults;
use cushion::io::population_file::{BODY_MASS_KG, BUTTOCK_POPLITEAL_MM, HIP_BREADTH_MM};
use cushion::io::surface_file::occupant_surface_toml;
use cushion::occupant::GRAVITY;
use cushion::population::{Anthropometry, REFERENCE_HIP_BREADTH_MM, SEATED_MASS_FRACTION};
use cushion::pressure::compare::{reference_point, resample, Alignment};
use cushion::pressure::map::PressureMap;
use cushion::surface::fit_map::{fit_occupant, prior_shape, FitRecording};
use cushion::surface::SurfaceDesign;
use std::path::PathBuf;

/// Arguments of `cushion occupant`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// What to make.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands of `cushion occupant`.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Fit an occupant surface to pressure-mat recordings on known cushions.
    FromPressureMap(FromMapArgs),
}

/// Arguments of `cushion occupant from-pressure-map`.
#[derive(Debug, clap::Args)]
pub struct FromMapArgs {
    /// The recordings (Tekscan ASCII or CSV grids) of the same person, one per --cushion, in the same order.
    #[arg(required = true, value_name = "RECORDING")]
    pub recordings: Vec<PathBuf>,
    /// The surface design each recording was made on (a file with `[grid]` or a name such as surface-flat-homogeneous); its top must not follow the body (not "shaped"). Repeat once per recording.
    #[arg(long = "cushion", required = true, value_name = "DESIGN")]
    pub cushions: Vec<String>,
    /// The person's body mass in kg (default: from the first map's load, seated mass = load / g).
    #[arg(long, value_name = "KG", allow_negative_numbers = true)]
    pub mass: Option<f64>,
    /// The person's sitting hip breadth in mm, for the prior (default: the reference 374 mm).
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub hip_breadth_mm: Option<f64>,
    /// The person's buttock–popliteal length in mm, for the prior's fore-aft length (300–700 mm; default: the reference 486 mm, the reference surface's length).
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub buttock_popliteal_length_mm: Option<f64>,
    /// How to read the recordings.
    #[command(flatten)]
    pub input: RecordingArgs,
    /// Directory of material files (default: the embedded library).
    #[arg(long, value_name = "DIR")]
    pub materials: Option<PathBuf>,
    /// Write the occupant surface file to FILE (- for standard output).
    #[arg(long, required = true, value_name = "FILE")]
    pub out: OutputTarget,
    /// Write the per-cell residuals (recorded against fitted, per recording) as CSV to FILE (- for standard output).
    #[arg(long, value_name = "FILE")]
    pub residuals: Option<OutputTarget>,
}

/// Runs `cushion occupant`.
pub fn run(args: Args) -> anyhow::Result<()> {
    match args.command {
        Command::FromPressureMap(a) => from_pressure_map(a),
    }
}

fn from_pressure_map(args: FromMapArgs) -> anyhow::Result<()> {
    let console = super::output::Console::new(&[
        ("--out", Some(&args.out)),
        ("--residuals", args.residuals.as_ref()),
    ])?;
    if args.recordings.len() != args.cushions.len() {
        return Err(super::output::clap_usage(&format!(
            "{} recordings and {} --cushion designs: give one --cushion per recording, in the same order",
            args.recordings.len(),
            args.cushions.len()
        )));
    }
    let mass = args
        .mass
        .map(|m| BODY_MASS_KG.check("command line", "--mass", m))
        .transpose()?;
    let hip = args
        .hip_breadth_mm
        .map(|h| HIP_BREADTH_MM.check("command line", "--hip-breadth-mm", h))
        .transpose()?
        .unwrap_or(REFERENCE_HIP_BREADTH_MM);
    let bpl = args
        .buttock_popliteal_length_mm
        .map(|b| BUTTOCK_POPLITEAL_MM.check("command line", "--buttock-popliteal-length-mm", b))
        .transpose()?;
    let lib = super::common::library(args.materials.as_ref())?;
    let designs: Vec<SurfaceDesign> = args
        .cushions
        .iter()
        .map(|c| {
            if !super::simulate_surface::is_surface_design(c) {
                anyhow::bail!("--cushion {c}: not a surface design (a file with a [grid] table, or a name such as surface-flat-homogeneous)");
            }
            super::simulate_surface::surface_design(c, &lib)
        })
        .collect::<anyhow::Result<_>>()?;
    let reference = defaults::reference_surface_shape().0;
    let thigh = reference.thigh_from_m;
    let mut placed: Vec<PressureMap> = Vec::new();
    let mut y_it = None;
    let mut first_load = None;
    for (path, d) in args.recordings.iter().zip(&designs) {
        let rec = read_recording(path, &args.input)?;
        let (map, _) = recorded_map(&rec, &args.input)?;
        let m = super::pressure_map::measures_of(&rec.name, &map, thigh)?;
        check_load(&rec.name, m.load_n, mass);
        first_load.get_or_insert(m.load_n);
        let (x, y) = reference_point(&m, Alignment::Tuberosities).unwrap_or((0.0, 0.0));
        y_it.get_or_insert(y);
        placed.push(resample(&map, &d.grid.mirrored(), -x, 0.0));
    }
    let body_mass = mass.unwrap_or_else(|| {
        first_load.unwrap_or(0.0) / GRAVITY / reference.load_fraction / SEATED_MASS_FRACTION
    });
    let body_mass = BODY_MASS_KG.check(
        "the first map's load / g / 0.75 (the body mass the map implies)",
        "body mass",
        body_mass,
    )?;
    let person = Anthropometry {
        body_mass_kg: body_mass,
        hip_breadth_mm: hip,
        sex: None,
        stature_mm: None,
        buttock_popliteal_length_mm: bpl,
    };
    let mut prior = prior_shape(&reference, &person);
    prior.name = "fitted-from-pressure-map".into();
    let recs: Vec<FitRecording> = placed
        .iter()
        .zip(&designs)
        .map(|(map, design)| FitRecording { map, design })
        .collect();
    let fit = fit_occupant(
        &recs,
        &prior,
        &lib,
        Some(person.seated_mass_kg()),
        y_it.unwrap_or(prior.tuberosity_from_back_m),
    )
    .context("the fit")?;
    let mut text = format!(
        "occupant surface fitted to {} recording{} (body mass {body_mass:.1} kg, seated mass {:.1} kg, hip breadth {hip} mm{}):\n",
        recs.len(),
        if recs.len() == 1 { "" } else { "s" },
        fit.seated_mass_kg,
        bpl.map(|b| format!(", buttock–popliteal length {b} mm"))
            .unwrap_or_default()
    );
    for (i, (path, d)) in args.recordings.iter().zip(&designs).enumerate() {
        text += &format!(
            "  {} on '{}': load {:.0} N (scaled by {:.3} to the seated weight), RMS fitted − recorded {:.2} mmHg\n",
            path.display(),
            d.design.name,
            fit.map_load_n[i],
            fit.load_scale[i],
            fit.rms_mmhg[i]
        );
    }
    text += &format!(
        "  tissue thickness × prior: buttocks {:.3}, thighs {:.3}{}\n  tuberosities {:.0} mm from the back of the seat; {} cells covered\n",
        fit.tissue_scale[0],
        fit.tissue_scale[1],
        if recs.len() == 1 {
            " (one map: the prior's; a second recording on another cushion separates them)"
        } else {
            ""
        },
        fit.surface.tuberosity_from_back_m * 1e3,
        fit.surface.cell_of_column.len()
    );
    if fit.thickness_bounded > 0 {
        text += &format!(
            "  {} tissue factor(s) met their bounds\n",
            fit.thickness_bounded
        );
    }
    let comment = format!(
        "An occupant surface fitted to pressure-mat recordings (docs/pressure-mat.md):\n{}\nUse it with: cushion simulate SURFACE-DESIGN --occupant THIS-FILE",
        args.recordings
            .iter()
            .zip(&args.cushions)
            .map(|(r, c)| format!("  {} on {c}", r.display()))
            .collect::<Vec<_>>()
            .join("\n")
    );
    let toml = occupant_surface_toml(&fit.surface, &comment)?;
    let mut csv = String::from("recording,row,column,recorded_mmhg,fitted_mmhg,difference_mmhg\n");
    for r in &fit.residuals {
        csv += &format!(
            "{},{},{},{},{},{}\n",
            r.recording,
            r.row,
            r.column,
            r.recorded_mmhg,
            r.fitted_mmhg,
            r.fitted_mmhg - r.recorded_mmhg
        );
    }
    console.print(&text)?;
    args.out.write_str(&toml)?;
    args.out.note_written();
    if let Some(t) = &args.residuals {
        t.write_csv("--residuals", &csv)?;
        t.note_written();
    }
    Ok(())
}
