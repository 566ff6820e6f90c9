//! `cushion simulate` on surface designs (docs/surface.md): maps, measures,
//! per-cell JSON and CSV, and bad surface files refused with the file, the
//! cell and the field (exit 1, nothing written).

use crate::util;
use predicates::prelude::*;

const GRID: &str = "[grid]\nlateral_pitch_mm = 12\nfore_aft_pitch_mm = 12\nwidth_mm = 48\ndepth_mm = 24\nsymmetry = \"half\"\n";

fn occupant_surface(clearance: &str) -> String {
    format!(
        "name = \"scan\"\nseated_mass_kg = 51.6\nload_fraction = 0.05\nmass_ratio = 7.6\nupper_body_fn_hz = 5\nupper_body_zeta = 0.475\n\
         tissue_exponent_r = 0.4\ntissue_damping_kpa_s_per_m = 86.8\ntuberosity_from_back_mm = 6\nthigh_from_mm = 100\n\
         thickness_mm = 20\nf0_kpa = 17.36\nclearance_mm = {clearance}\n{GRID}"
    )
}

/// The reference surface design simulates with the map, its measures and
/// every covered cell in the JSON; the per-cell force in the JSON sums to
/// the half seat's weight (½ · 51.6 kg · g), and the files of `--plot` are
/// an SVG heat map with a colour bar in mmHg and a CSV grid of the whole seat.
#[test]
fn a_surface_design_gives_maps_measures_and_cells() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("out.json");
    let plots = dir.path().join("maps");
    util::cushion()
        .args(["simulate", "surface-shaped-3mat", "--json"])
        .arg(&json)
        .arg("--plot")
        .arg(&plots)
        .assert()
        .success()
        .stdout(predicate::str::contains("peak").and(predicate::str::contains("PPI")));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 608);
    let sum: f64 = cells.iter().map(|c| c["force_n"].as_f64().unwrap()).sum();
    assert!((sum - 0.5 * 51.6 * 9.81).abs() < 1e-6, "{sum}");
    for key in [
        "lateral_mm",
        "fore_aft_mm",
        "area_mm2",
        "tissue_thickness_mm",
        "clearance_unloaded_mm",
        "f0_n",
        "layer1_material",
        "pressure_mmhg",
    ] {
        assert!(cells[0].get(key).is_some(), "cell field {key}");
    }
    let m = &v["pressure_map"];
    assert!(
        m["peak_pressure_mmhg"].as_f64().unwrap()
            >= m["peak_pressure_index_mmhg"].as_f64().unwrap()
    );
    assert_eq!(m["tuberosities"].as_array().unwrap().len(), 2);
    let svg = std::fs::read_to_string(plots.join("pressure-map-surface-shaped-3mat.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("mmHg"));
    let grid = std::fs::read_to_string(plots.join("pressure-map-surface-shaped-3mat.csv")).unwrap();
    let lines: Vec<&str> = grid.lines().collect();
    assert_eq!(lines.len(), 1 + 38);
    assert_eq!(lines[0].split(',').count(), 1 + 40);
    assert!(plots.join("dynamic-map-surface-shaped-3mat.svg").exists());
}

/// `--csv -` writes the per-cell table to standard output, units in the header.
#[test]
fn the_per_cell_table_goes_to_standard_output() {
    let out = util::cushion()
        .args(["simulate", "surface-stiff", "--csv", "-"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let header = text.lines().next().unwrap();
    assert!(
        header.contains("force_n")
            && header.contains("pressure_mmhg")
            && header.contains("lateral_mm")
    );
    assert_eq!(text.lines().count(), 1 + 608);
}

fn refused(dir: &std::path::Path, design: &str, occupant: Option<&str>, parts: &[&str]) {
    let d = util::write(dir, "design.toml", design);
    let json = dir.join("never.json");
    let mut cmd = util::cushion();
    cmd.arg("simulate").arg(&d).arg("--json").arg(&json);
    if let Some(o) = occupant {
        cmd.arg("--occupant")
            .arg(util::write(dir, "occupant.toml", o));
    }
    let out = cmd.output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    for p in parts {
        assert!(err.contains(p), "missing '{p}' in: {err}");
    }
    assert!(!json.exists(), "nothing is written on a bad input");
}

/// Each bad input of docs/surface.md §6 is refused by name.
#[test]
fn bad_surface_files_are_refused_by_file_cell_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    // A seat size that is not a whole number of cells.
    refused(
        p,
        "name = \"x\"\nstiff_seat = true\n[grid]\nlateral_pitch_mm = 12\nfore_aft_pitch_mm = 12\nwidth_mm = 50\ndepth_mm = 24\n",
        None,
        &["design.toml", "grid.width_mm", "25 mm is not a whole number of cells of 12 mm"],
    );
    // A grid of the wrong size.
    refused(
        p,
        &format!(
            "name = \"x\"\n{GRID}[[layer]]\nmaterial = \"MAT1\"\nthickness_mm = [[40, 40], [40]]\n"
        ),
        None,
        &[
            "design.toml",
            "layer[1].thickness_mm",
            "row 2 has 1 values; the grid has 2 columns",
        ],
    );
    // A negative thickness in one cell.
    refused(
        p,
        &format!("name = \"x\"\n{GRID}[[layer]]\nmaterial = \"MAT1\"\nthickness_mm = [[40, 40], [40, -5]]\n"),
        None,
        &["design.toml", "layer[1].thickness_mm (row 2, column 2)", "-5"],
    );
    // An unknown material in a region.
    refused(
        p,
        &format!("name = \"x\"\n{GRID}[[region]]\nname = \"it\"\nlateral_mm = [0, 12]\nfore_aft_mm = [0, 12]\n[[layer]]\nmaterial = \"MAT1\"\nthickness_mm = 40\nregions = {{ it = \"NOPE\" }}\n"),
        None,
        &["design.toml", "layer[1].materials (row 1, column 1)", "unknown material 'NOPE'"],
    );
    let flat = format!("name = \"x\"\n{GRID}[[layer]]\nmaterial = \"MAT1\"\nthickness_mm = 40\n");
    // An occupant surface with a missing (non-number) cell value.
    refused(
        p,
        &flat,
        Some(&occupant_surface("[[0, 1], [2, \"x\"]]")),
        &[
            "occupant.toml",
            "clearance_mm (row 2, column 2)",
            "'x' is not a number",
        ],
    );
    // A non-finite value.
    refused(
        p,
        &flat,
        Some(&occupant_surface("[[0, 1], [2, nan]]")),
        &[
            "occupant.toml",
            "clearance_mm (row 2, column 2)",
            "not finite",
        ],
    );
    // An occupant surface that touches no cell.
    refused(
        p,
        &flat,
        Some(&occupant_surface("[[\"-\", \"-\"], [\"-\", \"-\"]]")),
        &["occupant.toml", "touches no cell"],
    );
}

/// An occupant surface given cell by cell (e.g. from a scan), with a CSV
/// grid beside it, simulates; its few cells carry the load it brings.
#[test]
fn an_occupant_surface_from_a_csv_grid_simulates() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    util::write(p, "clearance.csv", "0, 1\n2, -\n");
    let occ =
        occupant_surface("0").replace("clearance_mm = 0", "clearance_mm_csv = \"clearance.csv\"");
    let o = util::write(p, "occupant.toml", &occ);
    let d = util::write(
        p,
        "design.toml",
        &format!("name = \"x\"\n{GRID}[[layer]]\nmaterial = \"MAT1\"\nthickness_mm = 40\n"),
    );
    let out = util::cushion()
        .arg("simulate")
        .arg(&d)
        .arg("--occupant")
        .arg(&o)
        .args(["--json", "-"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 3);
    let sum: f64 = cells.iter().map(|c| c["force_n"].as_f64().unwrap()).sum();
    assert!((sum - 0.5 * 0.05 * 51.6 * 9.81).abs() < 1e-9, "{sum}");
}

/// Harmonic balance runs on surface designs: the JSON carries the curve
/// (complete, stability marked as not computed, per-cell first harmonics at
/// the located maximum for every covered cell), the terminal says the
/// stability was not computed, and `hb-curve.svg` is drawn.
#[test]
fn harmonic_balance_runs_on_a_surface() {
    let d = tempfile::tempdir().unwrap();
    let json = d.path().join("hb.json");
    let plots = d.path().join("plots");
    let out = util::cushion()
        .args([
            "simulate",
            "surface-stiff",
            "--nonlinear",
            "--nonlinear-method",
            "hb",
            "--json",
        ])
        .arg(&json)
        .arg("--plot")
        .arg(&plots)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("stability not computed"), "{text}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let run = if v.is_array() { &v[0] } else { &v };
    let hb = &run["harmonic_balance"];
    assert_eq!(hb["status"]["status"], "complete", "{hb}");
    assert_eq!(hb["stability"], "not_computed");
    let n_cells = run["cells"].as_array().unwrap().len();
    assert_eq!(hb["resonance_cells"].as_array().unwrap().len(), n_cells);
    let f = hb["frequencies_hz"].as_array().unwrap();
    assert_eq!(f.first().unwrap().as_f64(), Some(0.25));
    assert_eq!(f.last().unwrap().as_f64(), Some(20.0));
    let svg = std::fs::read_to_string(plots.join("hb-curve.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("surface-stiff"));
}

/// A curve that stops says where and why, points to the time integration,
/// and claims no "no fold" it could not have seen. On
/// surface-flat-homogeneous the curve stops at its first frequency
/// (docs/harmonic-balance.md, "On the whole seat": a cell whose tissue
/// grazes the cushion); the command still succeeds with the static and
/// linear results.
#[test]
fn a_stopped_surface_curve_says_so_and_points_to_the_time_integration() {
    let out = util::cushion()
        .args([
            "simulate",
            "surface-flat-homogeneous",
            "--nonlinear",
            "--nonlinear-method",
            "hb",
        ])
        .assert()
        .success();
    let text = String::from_utf8_lossy(&out.get_output().stdout);
    assert!(text.contains("stopped at 0.250 Hz"), "{text}");
    assert!(text.contains("`--nonlinear-method time`"), "{text}");
    assert!(
        text.contains("turning points: none before it stopped"),
        "{text}"
    );
    assert!(!text.contains("no fold"), "{text}");
    assert!(text.contains("peak ") && text.contains("mmHg"), "{text}");
}

/// `cushion report` on a surface design: the cutting list to stdout (the
/// inserts counted by hand: 4 × 8 cells of 1.44 cm², a mirrored pair), the
/// STL files into a locked directory that a second report replaces rather
/// than mixes with, the DXF, and the page with its five sections, the
/// three pressure maps, the dynamic map and the section through the
/// tuberosities; `--stl -` and `--stl` on a strip design refused.
#[test]
fn report_writes_a_surface_designs_workshop_files_and_page() {
    let dir = tempfile::tempdir().unwrap();
    let stl = dir.path().join("stl");
    std::fs::create_dir_all(&stl).unwrap();
    std::fs::write(stl.join("layer9-piece99-OLD.stl"), "stale").unwrap();
    std::fs::write(stl.join("notes.txt"), "kept").unwrap();
    let html = dir.path().join("r.html");
    let dxf = dir.path().join("r.dxf");
    let out = util::cushion()
        .args([
            "report",
            "surface-tuberosity-insert",
            "--cutting-list",
            "-",
            "--stl",
        ])
        .arg(&stl)
        .arg("--dxf")
        .arg(&dxf)
        .arg("--out")
        .arg(&html)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let csv = String::from_utf8(out).unwrap();
    let insert = csv.lines().find(|l| l.contains(",MAT2,")).unwrap();
    assert!(
        insert.starts_with("surface-tuberosity-insert,1,2,MAT2,2,-96,-48,72,168,32,46.08,"),
        "{insert}"
    );
    let mut names: Vec<String> = std::fs::read_dir(&stl)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "cushion.stl",
            "layer1-piece01-MAT1.stl",
            "layer1-piece02-MAT2-left.stl",
            "layer1-piece02-MAT2-right.stl",
            "layer2-piece01-MAT3.stl",
            "notes.txt"
        ]
    );
    assert!(std::fs::read_to_string(&dxf).unwrap().contains("MAT2"));
    let page = std::fs::read_to_string(&html).unwrap();
    for id in [
        "layout",
        "pressure",
        "section",
        "cutting-list",
        "buildability",
    ] {
        assert!(page.contains(&format!("<section id=\"{id}\">")), "{id}");
    }
    // The dynamic map and the cross-section through the tuberosities.
    assert!(page.contains("surface-tuberosity-insert: dynamic pressure at"));
    assert!(page.contains("surface-tuberosity-insert: section through the tuberosities"));
    for name in [
        "surface-tuberosity-insert",
        "surface-stiff",
        "surface-flat-homogeneous",
    ] {
        assert!(
            page.contains(&format!("{name}: static interface pressure")),
            "{name}"
        );
    }
    util::cushion()
        .args(["report", "surface-tuberosity-insert", "--stl", "-"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--stl"));
    util::cushion()
        .args(["report", "shaped-3mat", "--stl"])
        .arg(&stl)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("surface designs"));
}
