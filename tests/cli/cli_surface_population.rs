//! `cushion simulate SURFACE_DESIGN --population`: every member's scaled
//! occupant surface against the same surface simulated on its own.

use crate::util::{cushion, write};
use cushion::io::defaults::{reference_occupant, reference_surface_shape};
use cushion::io::population_file::{parse_population, PERCENTILES_TOML};
use cushion::io::surface_file::occupant_surface_toml;
use cushion::population_eval::surface::member_surface;
use cushion::surface::{SurfaceGrid, Symmetry};
use serde_json::Value;

/// A coarse surface design (24 mm cells, 144 mm of the half seat's width):
/// every member's surface on it stays within the occupant file's 150 mm
/// clearance range, so it can be written to a file and read back.
const DESIGN: &str = "name = \"coarse-shaped-3mat\"\nextrude = \"shaped-3mat\"\n\n[grid]\nlateral_pitch_mm = 24\nfore_aft_pitch_mm = 24\nwidth_mm = 288\ndepth_mm = 456\nsymmetry = \"half\"\n";

const GRID: SurfaceGrid = SurfaceGrid {
    lateral_pitch_m: 0.024,
    fore_aft_pitch_m: 0.024,
    columns: 6,
    rows: 19,
    symmetry: Symmetry::Half,
};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn json_of(args: &[&str]) -> Value {
    let out = cushion().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Each population row equals `cushion simulate SURFACE --occupant FILE` of
/// that member's scaled surface written to a file (sink, PMR recomputed
/// from the cells' forces, peak pressure, load, seat resonance, covered
/// cells), and every member's cells carry `½ · 0.75 · m_body · g`.
#[test]
fn population_rows_equal_members_simulated_one_by_one() {
    let dir = tempfile::tempdir().unwrap();
    let design_file = write(dir.path(), "coarse.toml", DESIGN);
    let design = design_file.to_str().unwrap();
    let pop_json = json_of(&[
        "simulate",
        design,
        "--population",
        "percentiles",
        "--json",
        "-",
    ]);
    let rows = pop_json["members"].as_array().unwrap();
    let pop = parse_population(PERCENTILES_TOML, "p.toml", &reference_occupant()).unwrap();
    assert_eq!(rows.len(), 6);
    let (shape, _) = reference_surface_shape();
    let grid = GRID;
    for (m, row) in pop.members.iter().zip(rows) {
        assert_eq!(row["label"], m.label.as_str());
        let s = member_surface(&shape, m, grid).unwrap();
        let file = write(
            dir.path(),
            &format!("{}.toml", m.label),
            &occupant_surface_toml(&s, "scaled member").unwrap(),
        );
        let one = json_of(&[
            "simulate",
            design,
            "--occupant",
            file.to_str().unwrap(),
            "--json",
            "-",
        ]);
        let f = |v: &Value| v.as_f64().unwrap();
        let forces: Vec<f64> = one["cells"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| f(&c["force_n"]))
            .collect();
        assert_eq!(
            row["covered_cells"].as_u64().unwrap() as usize,
            forces.len()
        );
        let mean = forces.iter().sum::<f64>() / forces.len() as f64;
        let pmr = forces.iter().copied().fold(0.0, f64::max) / mean;
        let w = 0.5 * 0.75 * m.anthropometry.body_mass_kg * 9.81;
        let label = &m.label;
        assert!(rel(f(&row["pmr"]), pmr) < 1e-6, "{label}: pmr");
        assert!(
            rel(f(&row["sink_mm"]), f(&one["sink_mm"])) < 1e-6,
            "{label}: sink"
        );
        assert!(
            rel(
                f(&row["peak_pressure_mmhg"]),
                f(&one["pressure_map"]["peak_pressure_mmhg"])
            ) < 1e-6,
            "{label}: peak"
        );
        assert!(
            rel(f(&row["load_n"]), f(&one["pressure_map"]["load_n"])) < 1e-6,
            "{label}: load"
        );
        assert!(
            rel(f(&row["load_n"]), 2.0 * w) < 1e-9,
            "{label}: load is the seated weight"
        );
        assert!(
            rel(f(&row["total_force_n"]), w) < 1e-9,
            "{label}: half-seat weight"
        );
        assert!(
            rel(forces.iter().sum::<f64>(), w) < 1e-6,
            "{label}: cells' forces"
        );
        assert!(
            (f(&row["resonance_hz"]) - f(&one["linear"]["seat_resonance_hz"])).abs() < 1e-9,
            "{label}: resonance"
        );
    }
    // The worst PMR is the largest row.
    let worst = rows
        .iter()
        .map(|r| r["pmr"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert_eq!(pop_json["worst"]["pmr"]["value"].as_f64().unwrap(), worst);
}

/// Bad input: an occupant surface given cell by cell cannot be scaled; a
/// missing population file is named; both exit 1 before any solve.
#[test]
fn surface_population_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let (shape, _) = reference_surface_shape();
    let cells = write(
        dir.path(),
        "cells.toml",
        &occupant_surface_toml(&shape.on(GRID).unwrap(), "cells").unwrap(),
    );
    let out = cushion()
        .args([
            "simulate",
            "surface-stiff",
            "--population",
            "percentiles",
            "--occupant",
        ])
        .arg(&cells)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{e}");
    assert!(
        e.contains("cells.toml") && e.contains("cell by cell"),
        "{e}"
    );
    let out = cushion()
        .args([
            "simulate",
            "surface-stiff",
            "--population",
            "no-such-pop.toml",
        ])
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{e}");
    assert!(e.contains("no-such-pop.toml"), "{e}");
}
