//! A pressure-mat recording: frames of sensel pressures on the mat's grid,
//! turned to the seat's orientation and reduced to one map or to a time
//! series of measures (docs/pressure-mat.md §1–2).
//!
//! The file's grid is as printed: `R` rows (the first on top) of `C`
//! columns (the first on the left), spacing `s_r` between rows and `s_c`
//! between columns. An [`Orientation`] names the printed edge at the front
//! of the seat and the one at the occupant's left; the model's map has
//! rows from the back of the seat forward and columns from the occupant's
//! right to the left ([`crate::surface::grid`]), so for file cell `(i, j)`:
//!
//! ```text
//! front bottom: r = i,          front top:   r = R − 1 − i     (fore-aft pitch s_r)
//! front right:  r = j,          front left:  r = C − 1 − j     (fore-aft pitch s_c)
//! left right:   c = j,          left left:   c = C − 1 − j     (lateral pitch s_c)
//! left bottom:  c = i,          left top:    c = R − 1 − i     (lateral pitch s_r)
//! ```
//!
//! so a mirrored mat is a change of the left edge and a rotated one a
//! change of both. A window of frames is reduced to its mean per sensel,
//! `p̄_k = (1/n) Σ_f p_k,f` \[kPa\].

use super::map::{MapError, MapMeasures, PressureMap};
use crate::contact::statics::PA_PER_MMHG;
use crate::surface::grid::{SurfaceGrid, Symmetry};
use serde::Serialize;

/// A unit of pressure a mat reports in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum PressureUnit {
    /// Millimetres of mercury (133.322 Pa).
    MmHg,
    /// Kilopascals.
    KPa,
    /// Pounds-force per square inch (6.894757 kPa).
    Psi,
    /// Newtons per square centimetre (10 kPa).
    NPerCm2,
}

impl PressureUnit {
    /// The unit of a name as exports spell it (`mmHg`, `kPa`, `psi`,
    /// `N/cm^2`, `N/cm2`; case ignored), or `None`.
    pub fn parse(name: &str) -> Option<PressureUnit> {
        match name.trim().to_ascii_lowercase().as_str() {
            "mmhg" => Some(PressureUnit::MmHg),
            "kpa" => Some(PressureUnit::KPa),
            "psi" => Some(PressureUnit::Psi),
            "n/cm^2" | "n/cm2" | "n/cm²" => Some(PressureUnit::NPerCm2),
            _ => None,
        }
    }
    /// The kilopascals in one of this unit.
    pub fn kpa(&self) -> f64 {
        match self {
            PressureUnit::MmHg => PA_PER_MMHG / 1e3,
            PressureUnit::KPa => 1.0,
            PressureUnit::Psi => 6.894_757_293_168_361,
            PressureUnit::NPerCm2 => 10.0,
        }
    }
    /// The names [`PressureUnit::parse`] knows, for messages.
    pub const NAMES: &'static str = "mmHg, kPa, psi, N/cm^2";
}

/// An edge of the file's grid as printed (first row on top, first column on the left).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Edge {
    /// The first row.
    Top,
    /// The last row.
    Bottom,
    /// The first column.
    Left,
    /// The last column.
    Right,
}

impl std::str::FromStr for Edge {
    type Err = String;
    /// `top`, `bottom`, `left` or `right`.
    fn from_str(s: &str) -> Result<Edge, String> {
        match s {
            "top" => Ok(Edge::Top),
            "bottom" => Ok(Edge::Bottom),
            "left" => Ok(Edge::Left),
            "right" => Ok(Edge::Right),
            _ => Err(format!("'{s}' is not an edge: top, bottom, left or right")),
        }
    }
}

impl Edge {
    fn is_row_edge(self) -> bool {
        matches!(self, Edge::Top | Edge::Bottom)
    }
}

/// Which printed edges are the front of the seat and the occupant's left.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Orientation {
    /// The edge at the front of the seat.
    pub front: Edge,
    /// The edge at the occupant's left.
    pub occupant_left: Edge,
}

impl Default for Orientation {
    /// The model's own order: rows from the back forward (front at the
    /// bottom), columns from the occupant's right (left at the right).
    fn default() -> Self {
        Orientation {
            front: Edge::Bottom,
            occupant_left: Edge::Right,
        }
    }
}

/// One frame of a recording: its number and the sensel pressures in the file's order.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The frame's number as the file gives it (1-based in exports).
    pub number: i64,
    /// Pressure per sensel, row-major in the file's order \[kPa\].
    pub pressures_kpa: Vec<f64>,
}

/// A recording as read: the file's grid and its frames (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Name shown in reports (the file's name).
    pub name: String,
    /// Rows `R` of the file's grid.
    pub rows: usize,
    /// Columns `C` of the file's grid.
    pub columns: usize,
    /// Spacing `s_r` between rows \[m\].
    pub row_spacing_m: f64,
    /// Spacing `s_c` between columns \[m\].
    pub column_spacing_m: f64,
    /// Time between frames \[s\], when the file gives it.
    pub seconds_per_frame: Option<f64>,
    /// The frames, in the file's order.
    pub frames: Vec<Frame>,
}

/// Which frames make the map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrameChoice {
    /// The mean over every frame.
    All,
    /// The frame of this number.
    Number(i64),
    /// The mean over the frames of the last `seconds` of the recording
    /// (the last `⌈seconds / Δt⌉` frames, at least one).
    LastSeconds(f64),
}

/// Why frames cannot be chosen or a map cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RecordingError {
    /// The orientation names parallel edges.
    #[error("orientation: the front ({front:?}) and the occupant's left ({left:?}) must be adjacent edges, not {same}")]
    Orientation {
        /// The front edge.
        front: Edge,
        /// The left edge.
        left: Edge,
        /// "the same edge" or "opposite edges".
        same: &'static str,
    },
    /// No frame of that number.
    #[error("no frame {0} in the recording (frames {1}–{2})")]
    NoFrame(i64, i64, i64),
    /// A window in seconds without a frame interval.
    #[error("the recording gives no time between frames (SECONDS_PER_FRAME): a window in seconds cannot be chosen; give the frame interval")]
    NoFrameTime,
    /// The recording has no frame.
    #[error("the recording has no frame")]
    Empty,
    /// The map's grid is outside the model's range.
    #[error("{0}")]
    Grid(String),
}

impl Recording {
    /// The frames of `choice` (indices into [`Recording::frames`]).
    pub fn frames_of(&self, choice: FrameChoice) -> Result<Vec<usize>, RecordingError> {
        let n = self.frames.len();
        if n == 0 {
            return Err(RecordingError::Empty);
        }
        match choice {
            FrameChoice::All => Ok((0..n).collect()),
            FrameChoice::Number(f) => self
                .frames
                .iter()
                .position(|fr| fr.number == f)
                .map(|i| vec![i])
                .ok_or(RecordingError::NoFrame(
                    f,
                    self.frames[0].number,
                    self.frames[n - 1].number,
                )),
            FrameChoice::LastSeconds(s) => {
                let dt = self.seconds_per_frame.ok_or(RecordingError::NoFrameTime)?;
                let k = ((s / dt).ceil() as usize).clamp(1, n);
                Ok((n - k..n).collect())
            }
        }
    }

    /// The mean per sensel over the frames `frames`, in the file's order \[kPa\].
    pub fn mean_of(&self, frames: &[usize]) -> Vec<f64> {
        let mut sum = vec![0.0; self.rows * self.columns];
        for &f in frames {
            for (s, p) in sum.iter_mut().zip(&self.frames[f].pressures_kpa) {
                *s += p;
            }
        }
        let n = frames.len().max(1) as f64;
        sum.iter().map(|s| s / n).collect()
    }

    /// The whole-seat map of per-sensel values `file_kpa` (the file's
    /// order) turned by `orientation` (see the module docs).
    pub fn map(
        &self,
        file_kpa: &[f64],
        orientation: Orientation,
    ) -> Result<PressureMap, RecordingError> {
        let (f, l) = (orientation.front, orientation.occupant_left);
        if f == l {
            return Err(RecordingError::Orientation {
                front: f,
                left: l,
                same: "the same edge",
            });
        }
        if f.is_row_edge() == l.is_row_edge() {
            return Err(RecordingError::Orientation {
                front: f,
                left: l,
                same: "opposite edges",
            });
        }
        let (rr, cc) = (self.rows, self.columns);
        let (rows, columns, fore_aft, lateral) = if f.is_row_edge() {
            (rr, cc, self.row_spacing_m, self.column_spacing_m)
        } else {
            (cc, rr, self.column_spacing_m, self.row_spacing_m)
        };
        let grid = SurfaceGrid {
            lateral_pitch_m: lateral,
            fore_aft_pitch_m: fore_aft,
            columns,
            rows,
            symmetry: Symmetry::Full,
        };
        crate::surface::occupant::check_grid(&grid)
            .map_err(|e| RecordingError::Grid(format!("the mat's grid: {e}")))?;
        let mut out = vec![0.0; rows * columns];
        for i in 0..rr {
            for j in 0..cc {
                let r = match f {
                    Edge::Bottom => i,
                    Edge::Top => rr - 1 - i,
                    Edge::Right => j,
                    Edge::Left => cc - 1 - j,
                };
                let c = match l {
                    Edge::Right => j,
                    Edge::Left => cc - 1 - j,
                    Edge::Bottom => i,
                    Edge::Top => rr - 1 - i,
                };
                out[r * columns + c] = file_kpa[i * cc + j];
            }
        }
        Ok(PressureMap {
            grid,
            pressures_kpa: out,
        })
    }
}

/// The measures of one frame, a point of the time series.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameMeasures {
    /// The frame's number.
    pub frame: i64,
    /// Its time from the first frame \[s\] (`None` without a frame interval).
    pub time_s: Option<f64>,
    /// Its measures (`None`: no sensel reaches the contact threshold).
    pub measures: Option<MapMeasures>,
}

/// The measures of every frame (the time series), with cells at or forward
/// of `thigh_from_m` counted as thigh.
pub fn frame_series(
    rec: &Recording,
    orientation: Orientation,
    thigh_from_m: f64,
) -> Result<Vec<FrameMeasures>, RecordingError> {
    let t0 = rec.frames.first().map_or(0, |f| f.number);
    rec.frames
        .iter()
        .map(|f| {
            let map = rec.map(&f.pressures_kpa, orientation)?;
            let measures = match map.measures(thigh_from_m) {
                Ok(m) => Some(m),
                Err(MapError::NoContact) => None,
                Err(MapError::Bad(e)) => return Err(RecordingError::Grid(e)),
            };
            Ok(FrameMeasures {
                frame: f.number,
                time_s: rec.seconds_per_frame.map(|dt| (f.number - t0) as f64 * dt),
                measures,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 × 3 file grid holding 1…6 (row-major as printed).
    fn rec() -> Recording {
        Recording {
            name: "t".into(),
            rows: 2,
            columns: 3,
            row_spacing_m: 0.01,
            column_spacing_m: 0.02,
            seconds_per_frame: Some(0.5),
            frames: (1..=4)
                .map(|n| Frame {
                    number: n,
                    pressures_kpa: (1..=6).map(|v| (v * n) as f64).collect(),
                })
                .collect(),
        }
    }

    fn turned(front: Edge, left: Edge) -> (PressureMap, Vec<f64>) {
        let r = rec();
        let m = r
            .map(
                &r.frames[0].pressures_kpa,
                Orientation {
                    front,
                    occupant_left: left,
                },
            )
            .unwrap();
        let v = m.pressures_kpa.clone();
        (m, v)
    }

    /// Printed:  1 2 3 / 4 5 6. Each expected map is written out by hand,
    /// rows from the back, columns from the occupant's right.
    #[test]
    fn every_orientation_by_hand() {
        let (m, v) = turned(Edge::Bottom, Edge::Right);
        assert_eq!((m.grid.rows, m.grid.columns), (2, 3));
        assert_eq!(v, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(m.grid.fore_aft_pitch_m, 0.01);
        // Mirrored: left at the left of the print.
        assert_eq!(turned(Edge::Bottom, Edge::Left).1, [3., 2., 1., 6., 5., 4.]);
        // Upside down: front on top.
        assert_eq!(turned(Edge::Top, Edge::Right).1, [4., 5., 6., 1., 2., 3.]);
        assert_eq!(turned(Edge::Top, Edge::Left).1, [6., 5., 4., 3., 2., 1.]);
        // Rotated: the front is the last column; back row = first column.
        let (m, v) = turned(Edge::Right, Edge::Bottom);
        assert_eq!((m.grid.rows, m.grid.columns), (3, 2));
        assert_eq!(m.grid.fore_aft_pitch_m, 0.02);
        assert_eq!(m.grid.lateral_pitch_m, 0.01);
        assert_eq!(v, [1., 4., 2., 5., 3., 6.]);
        assert_eq!(turned(Edge::Right, Edge::Top).1, [4., 1., 5., 2., 6., 3.]);
        assert_eq!(turned(Edge::Left, Edge::Bottom).1, [3., 6., 2., 5., 1., 4.]);
        assert_eq!(turned(Edge::Left, Edge::Top).1, [6., 3., 5., 2., 4., 1.]);
    }

    #[test]
    fn parallel_edges_are_refused() {
        let r = rec();
        for (f, l) in [(Edge::Top, Edge::Top), (Edge::Top, Edge::Bottom)] {
            let o = Orientation {
                front: f,
                occupant_left: l,
            };
            assert!(matches!(
                r.map(&r.frames[0].pressures_kpa, o),
                Err(RecordingError::Orientation { .. })
            ));
        }
    }

    #[test]
    fn frame_choices() {
        let r = rec();
        assert_eq!(r.frames_of(FrameChoice::All).unwrap(), [0, 1, 2, 3]);
        assert_eq!(r.frames_of(FrameChoice::Number(3)).unwrap(), [2]);
        assert_eq!(
            r.frames_of(FrameChoice::Number(9)),
            Err(RecordingError::NoFrame(9, 1, 4))
        );
        // 1 s at 0.5 s per frame: the last two frames.
        assert_eq!(r.frames_of(FrameChoice::LastSeconds(1.0)).unwrap(), [2, 3]);
        assert_eq!(
            r.frames_of(FrameChoice::LastSeconds(99.0)).unwrap().len(),
            4
        );
        // Mean of frames 3 and 4 of sensel 1: (3 + 4) / 2.
        assert_eq!(r.mean_of(&[2, 3])[0], 3.5);
        let mut no_dt = r.clone();
        no_dt.seconds_per_frame = None;
        assert_eq!(
            no_dt.frames_of(FrameChoice::LastSeconds(1.0)),
            Err(RecordingError::NoFrameTime)
        );
    }

    #[test]
    fn units_convert_to_kpa() {
        assert_eq!(PressureUnit::parse(" MMHG "), Some(PressureUnit::MmHg));
        assert_eq!(PressureUnit::parse("N/cm^2"), Some(PressureUnit::NPerCm2));
        assert_eq!(PressureUnit::parse("raw"), None);
        // 1 psi = 4.4482216152605 N / 0.00064516 m² (exact definitions).
        let psi = 4.448_221_615_260_5 / 0.000_645_16 / 1e3;
        assert!((PressureUnit::Psi.kpa() - psi).abs() < 1e-9);
        assert!((PressureUnit::MmHg.kpa() - 0.133_322_387_415).abs() < 1e-12);
    }
}
