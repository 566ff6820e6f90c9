//! Pressure-mat recordings: the synthetic round trip of docs/pressure-mat.md
//! §6. A known occupant surface is simulated on known cushions; the maps are
//! written as a Tekscan ASCII export and as a CSV grid (by writers written
//! here from the format's description, not the library's), with seeded
//! mat-like noise and 1 mmHg quantisation; the files are read back, the
//! occupant is fitted, and the fit is held to the truth.

use cushion::contact::statics::{column_drops, solve_static};
use cushion::io::defaults;
use cushion::io::recording::grid_csv::{parse_grid_csv, GridMeta};
use cushion::io::recording::tekscan::parse_tekscan;
use cushion::io::surface_file::{occupant_surface_toml, parse_occupant_surface};
use cushion::materials::MaterialLibrary;
use cushion::population::{scale_occupant, Anthropometry};
use cushion::pressure::map::PressureMap;
use cushion::pressure::recording::{Edge, Orientation, PressureUnit};
use cushion::surface::fit_map::{fit_occupant, prior_shape, FitRecording};
use cushion::surface::simulate::run_surface;
use cushion::surface::system::surface_system;
use cushion::surface::{OccupantSurface, SurfaceDesign, SurfaceShape};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

/// The person of the round trip: 80 kg, hip breadth 390 mm, and a body
/// shape that departs from the prior (the reference scaled to 80 kg and
/// 390 mm) where one map cannot see it: thicker tissue under the thighs
/// (60 mm against the prior's 50 τ), rounder buttocks (40 mm radius against
/// 30) and thighs 1 mm higher.
fn person() -> (SurfaceShape, Anthropometry) {
    let a = Anthropometry {
        body_mass_kg: 80.0,
        hip_breadth_mm: 390.0,
        sex: None,
        stature_mm: None,
        buttock_popliteal_length_mm: None,
    };
    let reference = defaults::reference_surface_shape().0;
    let prior = prior_shape(&reference, &a);
    let truth = SurfaceShape {
        name: "true-person".into(),
        strip: scale_occupant(&reference.strip, &a),
        thigh_thickness_m: 0.060,
        buttock_radius_m: 0.040,
        thigh_clearance_m: prior.thigh_clearance_m + 0.001,
        ..prior
    };
    (truth, a)
}

fn design(name: &str) -> SurfaceDesign {
    defaults::reference_surface_design(name).unwrap()
}

fn lib() -> MaterialLibrary {
    defaults::embedded_library()
}

fn true_surface(d: &SurfaceDesign) -> OccupantSurface {
    person().0.on(d.grid).unwrap()
}

/// The whole-seat static map of `surface` on `d` \[kPa\].
fn simulated(surface: &OccupantSurface, d: &SurfaceDesign) -> PressureMap {
    run_surface(surface, d, &lib(), 0.8, None).unwrap().map
}

/// Mat-like noise on a map in mmHg: 5 % multiplicative and 1 mmHg additive
/// Gaussian noise on loaded sensels, a 2 mmHg noise floor (values under it
/// read 0), quantised to whole mmHg. Returns the map in whole mmHg.
fn mat_reading(map: &PressureMap, seed: u64) -> Vec<f64> {
    noisy_reading(map, seed, 1.0)
}

/// [`mat_reading`] with the noise scaled by `amplitude` (the quantisation and the floor kept).
fn noisy_reading(map: &PressureMap, seed: u64, amplitude: f64) -> Vec<f64> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let n = Normal::new(0.0, 1.0).unwrap();
    (0..map.grid.n_cells())
        .map(|k| {
            let p = map.mmhg(k);
            if p <= 0.0 {
                return 0.0;
            }
            let v =
                p * (1.0 + amplitude * 0.05 * n.sample(&mut rng)) + amplitude * n.sample(&mut rng);
            if v < 2.0 {
                0.0
            } else {
                v.round()
            }
        })
        .collect()
}

/// A Tekscan ASCII export of one frame, written from the format's
/// description, printed with the front of the seat on the right and the
/// occupant's left at the bottom (a rotated mat), CRLF line ends and
/// trailing commas. `mmhg` is the model's map (rows from the back, columns
/// from the right).
fn tekscan_text(rows: usize, cols: usize, pitch_cm: f64, mmhg: &[f64]) -> String {
    // Printed row i is the model's column c = i (the occupant's left, the
    // last model column, printed last: at the bottom); printed column j is
    // the model's row r = j (the front, the last row, printed rightmost).
    let mut s = format!(
        "DATA_TYPE MOVIE\r\nVERSION 7.50\r\nSENSOR_TYPE 5330\r\nROWS {cols}\r\nCOLS {rows}\r\nROW_SPACING {pitch_cm} cm\r\nCOL_SPACING {pitch_cm} cm\r\nSENSEL_AREA {} cm2\r\nNOISE_THRESHOLD 2\r\nSECONDS_PER_FRAME 1\r\nUNITS mmHg\r\nSTART_FRAME 1\r\nEND_FRAME 1\r\nASCII_DATA @@\r\n\r\nFrame 1\r\n",
        pitch_cm * pitch_cm
    );
    for c in 0..cols {
        for r in 0..rows {
            s += &format!("{},", mmhg[r * cols + c]);
        }
        s += "\r\n";
    }
    s + "@@\r\n"
}

/// The same map as a wide CSV grid, printed in the model's order.
fn csv_text(rows: usize, cols: usize, mmhg: &[f64]) -> String {
    (0..rows)
        .map(|r| {
            (0..cols)
                .map(|c| mmhg[r * cols + c].to_string())
                .collect::<Vec<_>>()
                .join(",")
                + "\n"
        })
        .collect()
}

/// Reads the Tekscan file back as the model's map: it must equal the CSV's.
fn read_back(d: &SurfaceDesign, mmhg: &[f64]) -> PressureMap {
    let g = d.grid.mirrored();
    let pitch_mm = g.lateral_pitch_m * 1e3;
    let t = tekscan_text(g.rows, g.columns, pitch_mm / 10.0, mmhg);
    let rec = parse_tekscan(&t, "synthetic.asf").unwrap().recording;
    let rotated = Orientation {
        front: Edge::Right,
        occupant_left: Edge::Bottom,
    };
    let map = rec.map(&rec.frames[0].pressures_kpa, rotated).unwrap();
    let meta = GridMeta {
        row_spacing_mm: pitch_mm,
        column_spacing_mm: pitch_mm,
        unit: PressureUnit::MmHg,
        seconds_per_frame: None,
    };
    let csv = parse_grid_csv(&csv_text(g.rows, g.columns, mmhg), "synthetic.csv", &meta)
        .unwrap()
        .recording;
    let from_csv = csv
        .map(&csv.frames[0].pressures_kpa, Orientation::default())
        .unwrap();
    assert_eq!(map.grid, g);
    assert_eq!(from_csv.grid, g);
    assert_eq!(mmhg.len(), g.n_cells());
    for (k, want) in mmhg.iter().enumerate() {
        assert!((map.pressures_kpa[k] - from_csv.pressures_kpa[k]).abs() < 1e-12);
        assert!((map.mmhg(k) - want).abs() < 1e-9);
    }
    map
}

fn rms(a: &[f64], b: &[f64]) -> f64 {
    let cells: Vec<usize> = (0..a.len())
        .filter(|&k| a[k] >= 5.0 || b[k] >= 5.0)
        .collect();
    (cells.iter().map(|&k| (a[k] - b[k]).powi(2)).sum::<f64>() / cells.len() as f64).sqrt()
}

fn mmhg_of(map: &PressureMap) -> Vec<f64> {
    (0..map.grid.n_cells()).map(|k| map.mmhg(k)).collect()
}

/// The tuberosity position of the truth's map, as the CLI takes it from the recording.
fn tuberosity_y(map: &PressureMap, thigh_from_m: f64) -> f64 {
    let m = map.measures(thigh_from_m).unwrap();
    m.tuberosities.iter().map(|t| t.fore_aft_mm).sum::<f64>() / m.tuberosities.len() as f64 * 1e-3
}

/// One map, one cushion: the fitted surface reproduces the recording within
/// its noise, and the noise-free truth within the noise.
#[test]
fn one_recording_round_trip_reproduces_the_map() {
    let (truth, a) = person();
    let d = design("surface-flat-homogeneous");
    let true_map = simulated(&true_surface(&d), &d);
    let reading = mat_reading(&true_map, 21);
    let noise = rms(&reading, &mmhg_of(&true_map));
    let map = read_back(&d, &reading);
    let prior = prior_shape(&defaults::reference_surface_shape().0, &a);
    let y_it = tuberosity_y(&map, prior.thigh_from_m);
    let fit = fit_occupant(
        &[FitRecording {
            map: &map,
            design: &d,
        }],
        &prior,
        &lib(),
        Some(a.seated_mass_kg()),
        y_it,
    )
    .unwrap();
    let fitted = simulated(&fit.surface, &d);
    let to_recording = rms(&mmhg_of(&fitted), &mmhg_of(&map));
    let to_truth = rms(&mmhg_of(&fitted), &mmhg_of(&true_map));
    eprintln!(
        "noise {noise:.2} mmHg; fitted vs recording {to_recording:.2}, vs truth {to_truth:.2}; load scale {:.3}",
        fit.load_scale[0]
    );
    // The half-seat fit reproduces the symmetric part of the noisy map: the
    // residual to the recording is about noise/√2, and so is the error to
    // the noise-free truth.
    assert!(noise > 1.0, "the noise is real: {noise}");
    assert!(to_recording <= noise, "{to_recording} vs noise {noise}");
    assert!(to_truth <= noise, "{to_truth} vs noise {noise}");
    // The residual report is against the fit's own target (the map folded
    // onto the half seat and scaled to the seated weight): reproduced to a
    // small part of the noise.
    assert!(
        fit.rms_mmhg[0] < 0.1 * noise,
        "{} vs noise {noise}",
        fit.rms_mmhg[0]
    );
    // One map leaves the tissue at the prior.
    assert_eq!(fit.tissue_scale, [1.0, 1.0]);
    // The file round trip: written, read back, the same surface.
    let text = occupant_surface_toml(&fit.surface, "fitted").unwrap();
    let back = parse_occupant_surface(&text, "person.toml", None).unwrap();
    assert_eq!(back.cell_of_column, fit.surface.cell_of_column);
    for (x, y) in back
        .occupant
        .columns
        .iter()
        .zip(&fit.surface.occupant.columns)
    {
        assert!((x.clearance_m - y.clearance_m).abs() < 1e-12);
        assert!((x.thickness_m - y.thickness_m).abs() < 1e-12);
        assert!((x.f0_n - y.f0_n).abs() < 1e-9 * y.f0_n);
    }
    assert!((back.occupant.seated_mass_kg - 60.0).abs() < 1e-9);
    // The design decision: the best of the shipped surface designs by peak
    // pressure index, for the fitted person and for the true one.
    let ppi = |s: &OccupantSurface, d: &SurfaceDesign| {
        run_surface(s, d, &lib(), 0.8, None)
            .unwrap()
            .measures
            .unwrap()
            .peak_pressure_index_mmhg
    };
    let truth_surface = truth.on(d.grid).unwrap();
    let mut best_true = (String::new(), f64::INFINITY);
    let mut best_fit = (String::new(), f64::INFINITY, 0.0);
    for name in defaults::reference_surface_design_names() {
        let c = design(name);
        let (t, f) = (ppi(&truth_surface, &c), ppi(&fit.surface, &c));
        eprintln!("{name}: PPI true {t:.1}, fitted {f:.1} mmHg");
        if t < best_true.1 {
            best_true = (name.to_string(), t);
        }
        if f < best_fit.1 {
            best_fit = (name.to_string(), f, t);
        }
    }
    assert_eq!(best_fit.0, best_true.0);
    // Margin: the true person's PPI on the design chosen for the fitted one
    // is within 5 % of the best for the true person.
    assert!(best_fit.2 <= 1.05 * best_true.1);
}

/// Relative error of the fitted tissue thickness over the cells loaded in
/// the first recording: (median, 90th percentile).
fn thickness_error(
    fit: &OccupantSurface,
    truth: &OccupantSurface,
    loaded: &PressureMap,
) -> (f64, f64) {
    let folded = cushion::surface::fit_map::fold(loaded, &truth.grid);
    let mut e: Vec<f64> = fit
        .cell_of_column
        .iter()
        .enumerate()
        .filter(|&(_, &k)| folded[k] * 1e3 / 133.322_387_415 >= 5.0)
        .filter_map(|(i, &k)| {
            truth.column_of_cell(k).map(|j| {
                (fit.occupant.columns[i].thickness_m / truth.occupant.columns[j].thickness_m - 1.0)
                    .abs()
            })
        })
        .collect();
    e.sort_by(f64::total_cmp);
    (e[e.len() / 2], e[e.len() * 9 / 10])
}

/// Two recordings of the same person, on the homogeneous foam and on the
/// stiff seat, separate the tissue thickness from the clearance: the
/// thighs' 60 mm (the prior says 52.6 mm) are recovered within 5 % at the
/// median cell, where one map leaves the prior's 12 % error. At half the
/// mat noise of [`mat_reading`] (2.5 % and 0.5 mmHg, still quantised to
/// 1 mmHg); at the full noise the error is about the prior's (regression
/// value: 13 % median), docs/pressure-mat.md §5.
#[test]
fn two_recordings_recover_the_tissue_thickness() {
    let (_, a) = person();
    let d1 = design("surface-flat-homogeneous");
    let d2 = design("surface-stiff");
    let truth = true_surface(&d1);
    let m1 = simulated(&truth, &d1);
    let m2 = simulated(&truth, &d2);
    let r1 = read_back(&d1, &noisy_reading(&m1, 5, 0.5));
    let r2 = read_back(&d2, &noisy_reading(&m2, 6, 0.5));
    let prior = prior_shape(&defaults::reference_surface_shape().0, &a);
    let y_it = tuberosity_y(&r1, prior.thigh_from_m);
    let one = fit_occupant(
        &[FitRecording {
            map: &r1,
            design: &d1,
        }],
        &prior,
        &lib(),
        Some(a.seated_mass_kg()),
        y_it,
    )
    .unwrap();
    let two = fit_occupant(
        &[
            FitRecording {
                map: &r1,
                design: &d1,
            },
            FitRecording {
                map: &r2,
                design: &d2,
            },
        ],
        &prior,
        &lib(),
        Some(a.seated_mass_kg()),
        y_it,
    )
    .unwrap();
    let (e1, _) = thickness_error(&one.surface, &truth, &r1);
    let (e2, p90) = thickness_error(&two.surface, &truth, &r1);
    eprintln!(
        "thickness error: one map {e1:.3}, two maps {e2:.3} (p90 {p90:.3}); factors {:?}; RMS {:?} mmHg",
        two.tissue_scale, two.rms_mmhg
    );
    assert!(e1 > 0.10, "one map cannot see the thighs' tissue: {e1}");
    assert!(e2 < 0.05, "two maps recover it: {e2}");
    // The thighs' factor: 60 / 52.6 = 1.14 (the prior's 50 mm × 80/68.8 ^ ⅓).
    let want = 0.060 / prior.thigh_thickness_m;
    assert!(
        (two.tissue_scale[1] / want - 1.0).abs() < 0.05,
        "{:?} vs {want}",
        two.tissue_scale
    );
}

/// The inverse of the static solve: at the equilibrium, every column in
/// contact sits at the pelvis drop (the sink) for its own force.
#[test]
fn column_drops_invert_the_static_solution() {
    let d = design("surface-flat-3mat");
    let s = true_surface(&d);
    let sys = surface_system(&s, &d, &lib()).unwrap();
    let st = solve_static(&sys).unwrap();
    let drops = column_drops(&sys, &st.column_forces_n).unwrap();
    let sink = -st.x2_m;
    let mut touching = 0;
    for (i, (dr, compliance)) in drops.iter().enumerate() {
        assert!(*compliance > 0.0);
        if st.column_forces_n[i] > 1e-6 {
            touching += 1;
            assert!((dr - sink).abs() < 1e-9, "column {i}: {dr} vs {sink}");
        } else {
            assert!(
                *dr >= sink - 1e-9,
                "column {i} out of contact lies below the sink"
            );
        }
    }
    assert!(touching > 100);
}
