//! `cushion pressure-map RECORDING [--compare DESIGN [--occupant FILE]]`:
//! the measures of a pressure-mat recording (as the simulated maps have
//! them), its heat map on the same colour scale, the per-frame time series,
//! and the comparison with a simulated surface design: the simulated map
//! resampled onto the mat's sensels and aligned, per-measure differences,
//! RMS and correlation over cells, and the difference map
//! (docs/pressure-mat.md).

use super::output::{Console, OutputTarget};
use super::recording_input::{check_load, read_recording, recorded_map, RecordingArgs};
use anyhow::Context;
use cushion::io::limits::SEAT_SIZE_MM;
use cushion::io::population_file::BODY_MASS_KG;
use cushion::pressure::compare::{compare, Alignment};
use cushion::pressure::map::{MapError, MapMeasures, PressureMap, CONTACT_THRESHOLD_MMHG};
use cushion::pressure::recording::frame_series;
use cushion::report::pressure_map::{
    difference_map_svg, heat_map_svg, map_csv, DEFAULT_SCALE_MMHG,
};
use cushion::report::recording::{measures_csv, series_csv, ComparisonJson};
use cushion::surface::simulate::run_surface;
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `cushion pressure-map`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The recording: a Tekscan ASCII export (a `ROWS` header, `Frame N` blocks) or a CSV grid, wide or long (frame,row,column,pressure).
    #[arg(value_name = "RECORDING")]
    pub recording: PathBuf,
    /// How to read it.
    #[command(flatten)]
    pub input: RecordingArgs,
    /// Cells at or forward of this distance from the back edge of the map count as thigh, in mm (default: the reference surface's 144 mm).
    #[arg(
        long,
        default_value_t = 144.0,
        value_name = "MM",
        allow_negative_numbers = true
    )]
    pub thigh_from_mm: f64,
    /// The occupant's body mass in kg: the map's load is checked against the seated weight (0.75 × mass × g).
    #[arg(long, value_name = "KG", allow_negative_numbers = true)]
    pub mass: Option<f64>,
    /// Compare with this surface design (a file with `[grid]` or a name such as surface-flat-homogeneous), simulated on --occupant.
    #[arg(long, value_name = "DESIGN")]
    pub compare: Option<String>,
    /// The occupant of --compare: an occupant surface, a body shape or a strip occupant (default: the reference surface).
    #[arg(long, value_name = "FILE", requires = "compare")]
    pub occupant: Option<PathBuf>,
    /// How the simulated map is placed on the recording: tuberosities (the midpoint of the two peaks), centre-of-pressure, or none.
    #[arg(long, default_value = "tuberosities", value_name = "HOW")]
    pub align: Alignment,
    /// Directory of material files (default: the embedded library).
    #[arg(long, value_name = "DIR")]
    pub materials: Option<PathBuf>,
    /// Write the JSON report to FILE (- for standard output).
    #[arg(long, value_name = "FILE")]
    pub json: Option<OutputTarget>,
    /// Write the measures as CSV to FILE (- for standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<OutputTarget>,
    /// Write the per-frame measures (the time series) as CSV to FILE (- for standard output).
    #[arg(long, value_name = "FILE")]
    pub series: Option<OutputTarget>,
    /// Write the heat maps (SVG) and the map as a CSV grid into the directory DIR.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<OutputTarget>,
}

#[derive(Serialize)]
struct GridJson {
    rows: usize,
    columns: usize,
    lateral_pitch_mm: f64,
    fore_aft_pitch_mm: f64,
}

#[derive(Serialize)]
struct RecordingJson {
    recording: String,
    frames: Vec<i64>,
    orientation: cushion::pressure::recording::Orientation,
    grid: GridJson,
    thigh_from_mm: f64,
    measures: MapMeasures,
    seated_weight_n: Option<f64>,
    load_over_seated_weight: Option<f64>,
    comparison: Option<ComparisonJson>,
}

fn summary(name: &str, frames: usize, m: &MapMeasures) -> String {
    format!(
        "{name} ({frames} frame{}):\n",
        if frames == 1 { "" } else { "s, mean" }
    ) + &super::common::map_measure_lines(
        m,
        &format!(
            "centre of pressure ({:.1}, {:.1}) mm, load {:.0} N, thighs carry {:.1} %",
            m.cop_lateral_mm,
            m.cop_fore_aft_mm,
            m.load_n,
            100.0 * m.thigh_load_share
        ),
    )
}

/// The measures of a recorded map, or an error naming the file.
pub fn measures_of(
    name: &str,
    map: &PressureMap,
    thigh_from_m: f64,
) -> anyhow::Result<MapMeasures> {
    map.measures(thigh_from_m).map_err(|e| match e {
        MapError::NoContact => anyhow::anyhow!(
            "{name}: no sensel reaches {CONTACT_THRESHOLD_MMHG} mmHg: the map shows no one seated (check the frames chosen and the unit)"
        ),
        e => anyhow::anyhow!("{name}: {e}"),
    })
}

fn outline(map: &PressureMap) -> Vec<bool> {
    (0..map.grid.n_cells())
        .map(|k| map.mmhg(k) >= CONTACT_THRESHOLD_MMHG)
        .collect()
}

/// Runs `cushion pressure-map`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let console = Console::new(&[
        ("--json", args.json.as_ref()),
        ("--csv", args.csv.as_ref()),
        ("--series", args.series.as_ref()),
        ("--plot", args.plot.as_ref()),
    ])?;
    let plot_dir = args.plot.as_ref().map(|p| p.dir("--plot")).transpose()?;
    let thigh = SEAT_SIZE_MM.check("command line", "--thigh-from-mm", args.thigh_from_mm)? * 1e-3;
    let mass = args
        .mass
        .map(|m| BODY_MASS_KG.check("command line", "--mass", m))
        .transpose()?;
    let rec = read_recording(&args.recording, &args.input)?;
    let (map, frames) = recorded_map(&rec, &args.input)?;
    let m = measures_of(&rec.name, &map, thigh)?;
    let weight = check_load(&rec.name, m.load_n, mass);
    let series = match &args.series {
        Some(_) => Some(
            frame_series(&rec, args.input.orientation(), thigh)
                .map_err(|e| anyhow::anyhow!("{}: {e}", rec.name))?,
        ),
        None => None,
    };
    let mut text = summary(&rec.name, frames.len(), &m);
    if let Some(w) = weight {
        text += &format!(
            "  the map carries {:.0} % of the seated weight {w:.0} N\n",
            100.0 * m.load_n / w
        );
    }
    let mut comparison = None;
    let mut csv_maps: Vec<(String, MapMeasures)> = vec![("recorded".into(), m.clone())];
    if let Some(arg) = &args.compare {
        let lib = super::common::library(args.materials.as_ref())?;
        if !super::simulate_surface::is_surface_design(arg) {
            anyhow::bail!("--compare {arg}: not a surface design (a file with a [grid] table, or a name such as surface-flat-homogeneous): a recording is a whole-seat map");
        }
        let d = super::simulate_surface::surface_design(arg, &lib)?;
        let surf = super::simulate_surface::occupant_surface(args.occupant.as_deref(), d.grid)
            .with_context(|| format!("--compare {arg}"))?;
        let run = run_surface(&surf, &d, &lib, 0.8, None)
            .with_context(|| format!("--compare {arg}: design '{}'", d.design.name))?;
        let c = compare(&map, &run.map, args.align, thigh)
            .map_err(|e| anyhow::anyhow!("--compare {arg}: the simulated map: {e}"))?;
        text += &format!(
            "compared with '{}' on '{}' (aligned by {:?}, moved {:.1} mm lateral, {:.1} mm fore-aft):\n  RMS difference {:.1} mmHg over {} cells, correlation {}\n",
            d.design.name,
            surf.occupant.name,
            c.alignment,
            c.shift_lateral_m * 1e3,
            c.shift_fore_aft_m * 1e3,
            c.rms_mmhg,
            c.cells,
            c.correlation.map_or("undefined".into(), |r| format!("{r:.3}"))
        );
        for dm in &c.differences {
            text += &format!(
                "  {:26} recorded {:>10.3}  simulated {:>10.3}  difference {:>+10.3}\n",
                dm.measure, dm.recorded, dm.simulated, dm.difference
            );
        }
        csv_maps.push((
            format!("simulated:{}", d.design.name),
            c.simulated_measures.clone(),
        ));
        comparison = Some((
            ComparisonJson::of(&c, &d.design.name, &surf.occupant.name),
            c,
            d.design.name.clone(),
        ));
    }
    let json = RecordingJson {
        recording: rec.name.clone(),
        frames: frames.clone(),
        orientation: args.input.orientation(),
        grid: GridJson {
            rows: map.grid.rows,
            columns: map.grid.columns,
            lateral_pitch_mm: map.grid.lateral_pitch_m * 1e3,
            fore_aft_pitch_mm: map.grid.fore_aft_pitch_m * 1e3,
        },
        thigh_from_mm: thigh * 1e3,
        measures: m.clone(),
        seated_weight_n: weight,
        load_over_seated_weight: weight.map(|w| m.load_n / w),
        comparison: comparison.as_ref().map(|c| c.0.clone()),
    };
    cushion::report::finite::check_finite(&json).context("the recording's report")?;
    console.print(&text)?;
    let refs: Vec<(&str, &MapMeasures)> = csv_maps.iter().map(|(n, m)| (n.as_str(), m)).collect();
    super::output::write_json_csv(
        args.json.as_ref(),
        &[json],
        args.csv.as_ref(),
        &measures_csv(&refs),
    )?;
    if let (Some(t), Some(s)) = (&args.series, &series) {
        t.write_csv("--series", &series_csv(s))?;
        t.note_written();
    }
    if let Some(dir) = plot_dir {
        let svg = heat_map_svg(
            &format!("{}: recorded interface pressure", short(&rec.name)),
            &map,
            &|k| map.mmhg(k),
            "mmHg",
            DEFAULT_SCALE_MMHG,
            Some(&outline(&map)),
            Some(&m),
        )?;
        super::output::write_file(&dir.join("pressure-map-recorded.svg"), &svg)?;
        super::output::write_file(&dir.join("pressure-map-recorded.csv"), &map_csv(&map))?;
        let mut n = 2;
        if let Some((_, c, name)) = &comparison {
            let sim = &c.simulated;
            let svg = heat_map_svg(
                &format!("{name}: simulated, on the mat's sensels"),
                sim,
                &|k| sim.mmhg(k),
                "mmHg",
                DEFAULT_SCALE_MMHG,
                Some(&outline(sim)),
                Some(&c.simulated_measures),
            )?;
            super::output::write_file(&dir.join("pressure-map-simulated.svg"), &svg)?;
            let top = c
                .difference_kpa
                .iter()
                .map(|d| (d * 1e3 / cushion::contact::statics::PA_PER_MMHG).abs())
                .fold(0.0f64, f64::max);
            let svg = difference_map_svg(
                &format!("{name} − recorded"),
                &map,
                &|k| c.difference_kpa[k] * 1e3 / cushion::contact::statics::PA_PER_MMHG,
                "mmHg",
                if top > 0.0 { top } else { 1.0 },
                Some(&outline(&map)),
            )?;
            super::output::write_file(&dir.join("difference-map.svg"), &svg)?;
            n += 2;
        }
        eprintln!("wrote {n} files into {}", dir.display());
    }
    Ok(())
}

/// The file name of a path, for titles.
fn short(name: &str) -> &str {
    std::path::Path::new(name)
        .file_name()
        .and_then(|s| s.to_str())
        .unwrap_or(name)
}
