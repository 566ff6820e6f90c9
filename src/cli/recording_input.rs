//! The options shared by `cushion pressure-map` and `cushion occupant
//! from-pressure-map`: reading a recording (Tekscan ASCII or a CSV grid
//! with its spacing and unit), its orientation, the frames of the map, and
//! the warnings the reading raises (docs/pressure-mat.md §1–2).

use cushion::io::recording::grid_csv::grid_meta;
use cushion::io::recording::{load_recording, ReadRecording};
use cushion::io::InputError;
use cushion::pressure::map::PressureMap;
use cushion::pressure::recording::{Edge, FrameChoice, Orientation, Recording};
use std::path::Path;

/// How to read a recording.
#[derive(Debug, clap::Args)]
pub struct RecordingArgs {
    /// The printed edge of the mat's grid (first row on top, first column on the left) at the front of the seat: top, bottom, left or right.
    #[arg(long, default_value = "bottom", value_name = "EDGE")]
    pub front_edge: Edge,
    /// The printed edge at the occupant's left (adjacent to the front edge): top, bottom, left or right.
    #[arg(long, default_value = "right", value_name = "EDGE")]
    pub left_edge: Edge,
    /// Use the frame of this number (default: the mean over every frame).
    #[arg(
        long,
        value_name = "N",
        conflicts_with = "last_seconds",
        allow_negative_numbers = true
    )]
    pub frame: Option<i64>,
    /// Use the mean over the last S seconds of the recording (e.g. 30).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub last_seconds: Option<f64>,
    /// CSV grids: the sensel spacing in mm, both directions (or a sidecar RECORDING.toml).
    #[arg(long, value_name = "MM", conflicts_with_all = ["row_spacing_mm", "column_spacing_mm"], allow_negative_numbers = true)]
    pub spacing_mm: Option<f64>,
    /// CSV grids: the spacing between printed rows in mm.
    #[arg(
        long,
        value_name = "MM",
        requires = "column_spacing_mm",
        allow_negative_numbers = true
    )]
    pub row_spacing_mm: Option<f64>,
    /// CSV grids: the spacing between printed columns in mm.
    #[arg(
        long,
        value_name = "MM",
        requires = "row_spacing_mm",
        allow_negative_numbers = true
    )]
    pub column_spacing_mm: Option<f64>,
    /// CSV grids: the unit of the values: mmHg, kPa, psi or N/cm^2.
    #[arg(long, value_name = "UNIT")]
    pub unit: Option<String>,
    /// CSV grids: the time between frames in s.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub seconds_per_frame: Option<f64>,
}

impl RecordingArgs {
    /// The orientation of the flags.
    pub fn orientation(&self) -> Orientation {
        Orientation {
            front: self.front_edge,
            occupant_left: self.left_edge,
        }
    }

    /// The frame choice of the flags (`--last-seconds` checked positive).
    pub fn frames(&self) -> anyhow::Result<FrameChoice> {
        Ok(match (self.frame, self.last_seconds) {
            (Some(n), _) => FrameChoice::Number(n),
            (None, Some(s)) => {
                FrameChoice::LastSeconds(cushion::io::limits::SECONDS_PER_FRAME.check(
                    "command line",
                    "--last-seconds",
                    s,
                )?)
            }
            (None, None) => FrameChoice::All,
        })
    }
}

/// Reads the recording at `path` (Tekscan ASCII when it has a `ROWS`
/// header, else a CSV grid whose spacing and unit come from the flags or
/// the sidecar, [`load_recording`]); prints the reading's warnings.
pub fn read_recording(path: &Path, args: &RecordingArgs) -> anyhow::Result<Recording> {
    let flags = args.spacing_mm.is_some() || args.row_spacing_mm.is_some() || args.unit.is_some();
    let meta = if flags {
        let Some(unit) = args.unit.as_deref() else {
            return Err(InputError::Field {
                file: path.display().to_string(),
                field: "unit".into(),
                reason: "--spacing-mm without --unit: give the unit of the values too (mmHg, kPa, psi or N/cm^2)".into(),
            }
            .into());
        };
        Some(grid_meta(
            "command line",
            args.spacing_mm.or(args.row_spacing_mm),
            args.spacing_mm.or(args.column_spacing_mm),
            unit,
            args.seconds_per_frame,
        )?)
    } else {
        None
    };
    let read: ReadRecording = load_recording(path, meta.as_ref())?;
    for w in &read.warnings {
        eprintln!("warning: {w}");
    }
    Ok(read.recording)
}

/// The map of the chosen frames, turned to the seat, and the frames used.
pub fn recorded_map(
    rec: &Recording,
    args: &RecordingArgs,
) -> anyhow::Result<(PressureMap, Vec<i64>)> {
    let idx = rec
        .frames_of(args.frames()?)
        .map_err(|e| anyhow::anyhow!("{}: {e}", rec.name))?;
    let map = rec
        .map(&rec.mean_of(&idx), args.orientation())
        .map_err(|e| anyhow::anyhow!("{}: {e}", rec.name))?;
    Ok((map, idx.iter().map(|&i| rec.frames[i].number).collect()))
}

/// Warns (with the numbers) when the map's load is more than 20 % from the
/// seated weight of a person of `body_mass_kg`; returns the weight \[N\].
pub fn check_load(name: &str, load_n: f64, body_mass_kg: Option<f64>) -> Option<f64> {
    let m = body_mass_kg?;
    let seated = cushion::population::SEATED_MASS_FRACTION * m;
    let w = seated * cushion::occupant::GRAVITY;
    if (load_n / w - 1.0).abs() > 0.2 {
        eprintln!(
            "warning: {name}: the map carries {load_n:.0} N, {:.0} % of the seated weight {w:.0} N (0.75 × {m} kg × 9.81 m/s²): check the mat's calibration, the unit and the sensel spacing",
            100.0 * load_n / w
        );
    }
    Some(w)
}
