//! `cushion pressure-map` and `cushion occupant from-pressure-map` on
//! hand-written recordings (tests/data/recordings/, values worked out by
//! hand below) and on maps written from a simulation; bad recordings exit 1
//! naming the file, the frame, the row and the column, and write nothing.

use crate::util;
use cushion::io::defaults;
use cushion::surface::simulate::run_surface;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/recordings")
        .join(name)
}

fn json_of(args: &[&str]) -> serde_json::Value {
    let out = util::cushion()
        .args(args)
        .arg("--json")
        .arg("-")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn close(v: &serde_json::Value, want: f64, tol: f64) {
    let got = v.as_f64().unwrap_or(f64::NAN);
    assert!((got - want).abs() <= tol, "{got} vs {want}");
}

/// small-tekscan.asf: 3 rows × 4 columns of 10 mm, frame 2 = 2 × frame 1.
/// The mean of both frames is 1.5 × frame 1: 15, 30 / 60, 45 / 15 mmHg,
/// Σ = 165 mmHg over 1 cm² sensels.
#[test]
fn tekscan_measures_by_hand() {
    let f = data("small-tekscan.asf");
    let j = json_of(&["pressure-map", f.to_str().unwrap()]);
    let m = &j["measures"];
    close(&m["peak_pressure_mmhg"], 60.0, 1e-9);
    close(&m["mean_pressure_mmhg"], 33.0, 1e-9);
    close(&m["contact_area_cm2"], 5.0, 1e-9);
    close(&m["load_n"], 165.0 * 133.322_387_415e-4, 1e-9);
    // Rows 5, 15, 25 mm from the back carry 45, 105, 15 mmHg.
    close(&m["cop_fore_aft_mm"], 2175.0 / 165.0, 1e-9);
    // Columns at −15, −5, 5, 15 mm (right to left) carry 0, 75, 90, 0.
    close(&m["cop_lateral_mm"], 75.0 / 165.0, 1e-9);
    assert_eq!(j["frames"], serde_json::json!([1, 2]));
    // One frame, or the last 0.5 s (one frame of 0.5 s): frame 2, peak 80.
    for extra in [["--frame", "2"], ["--last-seconds", "0.5"]] {
        let j = json_of(&["pressure-map", f.to_str().unwrap(), extra[0], extra[1]]);
        close(&j["measures"]["peak_pressure_mmhg"], 80.0, 1e-9);
    }
    // Upside down (the front on top): fore-aft mirrored in the 30 mm depth;
    // mirrored (the left on the left): lateral mirrored.
    let j = json_of(&["pressure-map", f.to_str().unwrap(), "--front-edge", "top"]);
    close(
        &j["measures"]["cop_fore_aft_mm"],
        30.0 - 2175.0 / 165.0,
        1e-9,
    );
    let j = json_of(&["pressure-map", f.to_str().unwrap(), "--left-edge", "left"]);
    close(&j["measures"]["cop_lateral_mm"], -75.0 / 165.0, 1e-9);
}

/// The CSV grid with its sidecar and the long table hold frame 1: peak 40,
/// Σ 110 mmHg.
#[test]
fn csv_grids_wide_and_long() {
    for name in ["small-grid.csv", "small-long.csv"] {
        let f = data(name);
        let mut args = vec!["pressure-map", f.to_str().unwrap()];
        if name == "small-long.csv" {
            args.extend(["--spacing-mm", "10", "--unit", "mmHg"]);
        }
        let j = json_of(&args);
        close(&j["measures"]["peak_pressure_mmhg"], 40.0, 1e-9);
        close(&j["measures"]["load_n"], 110.0 * 133.322_387_415e-4, 1e-9);
    }
    // kPa given on the command line instead: 40 kPa = 300.02 mmHg.
    let f = data("small-grid.csv");
    let j = json_of(&[
        "pressure-map",
        f.to_str().unwrap(),
        "--spacing-mm",
        "10",
        "--unit",
        "kPa",
    ]);
    close(
        &j["measures"]["peak_pressure_mmhg"],
        40e3 / 133.322_387_415,
        1e-6,
    );
}

#[test]
fn the_time_series_has_a_line_per_frame() {
    let f = data("small-tekscan.asf");
    let out = util::cushion()
        .args(["pressure-map", f.to_str().unwrap(), "--series", "-"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3, "{text}");
    assert!(lines[0].starts_with("frame,time_s,peak_pressure_mmhg"));
    let field = |line: &str, i: usize| -> f64 { line.split(',').nth(i).unwrap().parse().unwrap() };
    for (line, frame, t, peak) in [(lines[1], 1.0, 0.0, 40.0), (lines[2], 2.0, 0.5, 80.0)] {
        assert_eq!(field(line, 0), frame, "{text}");
        assert!((field(line, 1) - t).abs() < 1e-12, "{text}");
        assert!((field(line, 2) - peak).abs() < 1e-9, "{text}");
    }
}

/// A wide CSV grid of the reference surface's simulated map on `design`,
/// written with its sidecar into `dir` (whole-seat grid, model order).
fn simulated_recording(dir: &Path, design: &str) -> PathBuf {
    let d = defaults::reference_surface_design(design).unwrap();
    let s = defaults::reference_surface();
    let map = run_surface(&s, &d, &defaults::embedded_library(), 0.8, None)
        .unwrap()
        .map;
    let g = map.grid;
    let mut text = String::new();
    for r in 0..g.rows {
        let row: Vec<String> = (0..g.columns)
            .map(|c| format!("{:.3}", map.mmhg(g.index(r, c))))
            .collect();
        text += &(row.join(",") + "\n");
    }
    let csv = util::write(dir, &format!("{design}.csv"), &text);
    util::write(
        dir,
        &format!("{design}.toml"),
        &format!(
            "spacing_mm = {}\nunit = \"mmHg\"\n",
            g.lateral_pitch_m * 1e3
        ),
    );
    csv
}

/// The reference surface's own map compared with its simulation: the same
/// map (to the CSV's 0.001 mmHg), aligned without a move; the plots are written.
#[test]
fn compare_with_the_model_that_made_the_map() {
    let dir = tempfile::tempdir().unwrap();
    let rec = simulated_recording(dir.path(), "surface-flat-homogeneous");
    let plots = dir.path().join("plots");
    let j = json_of(&[
        "pressure-map",
        rec.to_str().unwrap(),
        "--compare",
        "surface-flat-homogeneous",
        "--plot",
        plots.to_str().unwrap(),
    ]);
    let c = &j["comparison"];
    assert!(c["rms_difference_mmhg"].as_f64().unwrap() < 0.01, "{c}");
    assert!(c["correlation"].as_f64().unwrap() > 0.999_999);
    close(&c["shift_lateral_mm"], 0.0, 1e-9);
    close(&c["shift_fore_aft_mm"], 0.0, 1e-9);
    for f in [
        "pressure-map-recorded.svg",
        "pressure-map-recorded.csv",
        "pressure-map-simulated.svg",
        "difference-map.svg",
    ] {
        assert!(plots.join(f).is_file(), "{f}");
    }
}

/// `cushion occupant from-pressure-map REC --cushion DESIGN ARGS… --out OUT`.
fn fit_map(rec: &Path, design: &str, args: &[&str], out: &Path) -> std::process::Output {
    util::cushion()
        .args(["occupant", "from-pressure-map"])
        .arg(rec)
        .args(["--cushion", design])
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

/// The fit through the command line: the person fitted to the reference
/// surface's map simulates back to the same map on that cushion, and the
/// file loads with `simulate --occupant`.
#[test]
fn occupant_from_a_pressure_map_simulates_back() {
    let dir = tempfile::tempdir().unwrap();
    let rec = simulated_recording(dir.path(), "surface-flat-homogeneous");
    let person = dir.path().join("person.toml");
    let out = fit_map(
        &rec,
        "surface-flat-homogeneous",
        &["--mass", "68.8"],
        &person,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let want = json_of(&["simulate", "surface-flat-homogeneous"]);
    let got = json_of(&[
        "simulate",
        "surface-flat-homogeneous",
        "--occupant",
        person.to_str().unwrap(),
    ]);
    for k in ["peak_pressure_mmhg", "mean_pressure_mmhg", "load_n"] {
        let (a, b) = (
            want["pressure_map"][k].as_f64().unwrap(),
            got["pressure_map"][k].as_f64().unwrap(),
        );
        assert!((a - b).abs() <= 0.01 * a, "{k}: {b} vs {a}");
    }
    // A contoured cushion cannot be fitted on.
    let out = fit_map(&rec, "surface-shaped-3mat", &[], &dir.path().join("x.toml"));
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("contoured"));
    assert!(!dir.path().join("x.toml").exists());
}

/// `--buttock-popliteal-length-mm` sets the prior's fore-aft length
/// (docs/surface.md §3): the reference length (486 mm) writes the file
/// written without the flag, byte for byte; a 400 mm person's prior
/// differs exactly on the rows beyond 400 mm; a length outside 300–700 mm
/// is refused naming the flag.
#[test]
fn occupant_from_a_pressure_map_takes_the_buttock_popliteal_length() {
    let dir = tempfile::tempdir().unwrap();
    let rec = simulated_recording(dir.path(), "surface-flat-homogeneous");
    let fit = |extra: &[&str], name: &str| -> String {
        let person = dir.path().join(name);
        let args = [&["--mass", "68.8"], extra].concat();
        let out = fit_map(&rec, "surface-flat-homogeneous", &args, &person);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::read_to_string(&person).unwrap()
    };
    let plain = fit(&[], "a.toml");
    assert_eq!(
        fit(&["--buttock-popliteal-length-mm", "486"], "b.toml"),
        plain
    );
    let short = fit(&["--buttock-popliteal-length-mm", "400"], "c.toml");
    // The prior changes only where the shorter body does not reach: the
    // rows whose centres lie beyond 400 mm from the back (12r + 6 > 400,
    // rows 33–37 of 38); every row within it is fitted as before.
    let (a, b): (toml::Value, toml::Value) = (
        toml::from_str(&plain).unwrap(),
        toml::from_str(&short).unwrap(),
    );
    let differing: Vec<usize> = (0..38)
        .filter(|&r| {
            ["clearance_mm", "f0_kpa", "thickness_mm"]
                .iter()
                .any(|k| a[*k].as_array().unwrap()[r] != b[*k].as_array().unwrap()[r])
        })
        .collect();
    assert_eq!(differing, (33..38).collect::<Vec<_>>());
    let out = fit_map(
        &rec,
        "surface-flat-homogeneous",
        &["--buttock-popliteal-length-mm", "900"],
        &dir.path().join("d.toml"),
    );
    assert_eq!(out.status.code(), Some(1));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("--buttock-popliteal-length-mm") && e.contains("900"),
        "{e}"
    );
    assert!(!dir.path().join("d.toml").exists());
}

/// Bad recordings: exit 1, the error names the file, the frame, the row and
/// the column, and --out is not written.
#[test]
fn bad_recordings_are_refused_with_their_place() {
    let good = std::fs::read_to_string(data("small-tekscan.asf")).unwrap();
    let cases: &[(&str, String, &[&str])] = &[
        (
            "cols",
            good.replace("0,40,30,0,", "0,40,30,"),
            &["frame 1, row 2", "3 values", "COLS is 4"],
        ),
        (
            "rows",
            good.replace("0,0,20,0,\r\n", ""),
            &["frame 2", "2 rows", "ROWS is 3"],
        ),
        (
            "negative",
            good.replace("0,80,60,0,", "0,80,-6,0,"),
            &["frame 2, row 2, column 3", "negative"],
        ),
        (
            "text",
            good.replace("0,80,60,0,", "0,80,x6,0,"),
            &["frame 2, row 2, column 3", "'x6' is not a number"],
        ),
        (
            "unit",
            good.replace("UNITS mmHg", "UNITS bar"),
            &["UNITS", "unknown pressure unit 'bar'"],
        ),
        (
            "empty",
            good.replace("10", "1")
                .replace("20", "2")
                .replace("40", "4")
                .replace("30", "3")
                .replace("80", "4")
                .replace("60", "3"),
            &["no sensel reaches 5 mmHg"],
        ),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (name, text, parts) in cases {
        let f = util::write(dir.path(), &format!("{name}.asf"), text);
        let out_file = dir.path().join(format!("{name}.toml"));
        for cmd in [
            vec![
                "pressure-map",
                f.to_str().unwrap(),
                "--json",
                out_file.to_str().unwrap(),
            ],
            vec![
                "occupant",
                "from-pressure-map",
                f.to_str().unwrap(),
                "--cushion",
                "surface-flat-homogeneous",
                "--out",
                out_file.to_str().unwrap(),
            ],
        ] {
            let out = util::cushion().args(&cmd).output().unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(1), "{name}: {err}");
            assert!(err.contains(&format!("{name}.asf")), "{name}: {err}");
            for p in *parts {
                assert!(err.contains(p), "{name}: {err:?} lacks {p:?}");
            }
            assert!(!err.contains("panicked"));
            assert!(!out_file.exists(), "{name}: {cmd:?} wrote its output");
        }
    }
}

/// A load far from the stated mass is a warning with the numbers, not an error.
#[test]
fn a_load_far_from_the_mass_warns() {
    let f = data("small-tekscan.asf");
    let out = util::cushion()
        .args(["pressure-map", f.to_str().unwrap(), "--mass", "70"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    // 2.2 N against 0.75 × 70 × 9.81 = 515 N.
    assert!(
        err.contains("warning") && err.contains("2 N") && err.contains("515 N"),
        "{err}"
    );
}

/// Static PMR `max F / mean F` over the covered cells of a surface
/// simulation's JSON (the certificate's objective).
fn pmr_of(j: &serde_json::Value) -> f64 {
    let f: Vec<f64> = j["cells"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["force_n"].as_f64().unwrap())
        .collect();
    let mean = f.iter().sum::<f64>() / f.len() as f64;
    f.iter().cloned().fold(0.0, f64::max) / mean
}

/// The certified best static PMR of a search folder, and the design file
/// of the ranked design that has it (the ranking is by score, so it need
/// not be rank 1).
fn certified_best(out: &Path) -> (f64, PathBuf) {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("ranking.json")).unwrap()).unwrap();
    let best = v["certificate"]["best"].as_f64().unwrap();
    let r = v["ranking"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| (r["objectives"]["static_pmr"].as_f64().unwrap() - best).abs() < 1e-12 * best)
        .expect("the certified best design is ranked");
    (
        best,
        out.join(
            r["design_file"]
                .as_str()
                .expect("its design file is written"),
        ),
    )
}

/// The loop closed: a person fitted to a map (the reference surface's, on
/// the flat homogeneous cushion) is searched for with `search --occupant`,
/// and the design found for the fitted person, simulated on the person who
/// made the map, is within 2 % of the certified optimum for that person.
#[test]
fn a_search_for_the_fitted_person_lands_near_the_search_for_the_true_one() {
    let dir = tempfile::tempdir().unwrap();
    let rec = simulated_recording(dir.path(), "surface-flat-homogeneous");
    let person = dir.path().join("person.toml");
    util::cushion()
        .args([
            "occupant",
            "from-pressure-map",
            rec.to_str().unwrap(),
            "--cushion",
            "surface-flat-homogeneous",
            "--mass",
            "68.8",
            "--out",
        ])
        .arg(&person)
        .assert()
        .success();
    let spec = util::write(
        dir.path(),
        "spec.toml",
        "name = \"fit\"\ntop_k = 8\nranking_size = 8\n[space]\nsurface = true\ngeometry = [\"flat\"]\nlayers = [1]\n\
         materials = [\"MAT1\", \"MAT2\", \"MAT3\"]\nset_sizes = [2]\n[fidelity]\ncandidates = 4\n",
    );
    let (fitted, truth) = (dir.path().join("fitted"), dir.path().join("truth"));
    util::cushion()
        .arg("search")
        .arg(&spec)
        .arg("--occupant")
        .arg(&person)
        .arg("--out")
        .arg(&fitted)
        .arg("--quiet")
        .assert()
        .success();
    util::cushion()
        .arg("search")
        .arg(&spec)
        .arg("--out")
        .arg(&truth)
        .arg("--quiet")
        .assert()
        .success();
    let ((best_fitted, chosen), (best_true, _)) = (certified_best(&fitted), certified_best(&truth));
    let on_truth = pmr_of(&json_of(&["simulate", chosen.to_str().unwrap()]));
    let on_fitted = pmr_of(&json_of(&[
        "simulate",
        chosen.to_str().unwrap(),
        "--occupant",
        person.to_str().unwrap(),
    ]));
    assert!(
        (on_fitted - best_fitted).abs() < 1e-6 * best_fitted,
        "{on_fitted} vs {best_fitted}"
    );
    assert!(
        on_truth >= best_true - 1e-6,
        "the optimum for the true person is {best_true}"
    );
    assert!(
        on_truth <= 1.02 * best_true,
        "fitted person's design on the true person: {on_truth} vs {best_true}"
    );
}
