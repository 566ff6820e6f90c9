//! End-to-end runs of `cushion simulate` and `cushion materials` in a
//! temporary directory: the JSON has every field docs/cli.md lists, with 13-column
//! arrays and the same numbers as the library, the CSV has a row per column,
//! and the plots are well-formed SVG.

use crate::util;
use assert_cmd::Command;
use cushion::contact::nonlinear::{nonlinear_sweep, HarmonicOptions};
use cushion::contact::statics::solve_static;
use cushion::contact::{ContactSystem, LinearModel};
use cushion::io::defaults::reference_design;
use serde_json::Value;
use std::path::Path;

fn cushion_in(dir: &Path) -> Command {
    let mut c = util::cushion();
    c.current_dir(dir);
    c
}

/// Copies the shipped design file into `dir/designs/`.
fn copy_design(dir: &Path, name: &str) {
    std::fs::create_dir_all(dir.join("designs")).unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("designs")
        .join(format!("{name}.toml"));
    std::fs::copy(src, dir.join("designs").join(format!("{name}.toml"))).unwrap();
}

/// Checks that `text` is a well-formed SVG document: one `<svg>` root, every
/// element closed in order, no stray text outside the root.
fn assert_well_formed_svg(text: &str, what: &str) {
    let body = text.trim();
    let body = body
        .strip_prefix("<?xml")
        .map(|r| &r[r.find("?>").unwrap() + 2..])
        .unwrap_or(body)
        .trim_start();
    assert!(body.starts_with("<svg"), "{what}: no <svg> root");
    assert!(body.ends_with("</svg>"), "{what}: not closed");
    let mut stack: Vec<String> = Vec::new();
    let mut rest = body;
    let mut roots = 0;
    while let Some(i) = rest.find('<') {
        if stack.is_empty() {
            assert!(rest[..i].trim().is_empty(), "{what}: text outside the root");
        }
        let j = rest[i..]
            .find('>')
            .unwrap_or_else(|| panic!("{what}: unterminated tag"))
            + i;
        let tag = &rest[i + 1..j];
        if let Some(name) = tag.strip_prefix('/') {
            let open = stack
                .pop()
                .unwrap_or_else(|| panic!("{what}: </{name}> without opening tag"));
            assert_eq!(open, name.trim(), "{what}: mismatched tags");
        } else if !tag.starts_with('!') && !tag.starts_with('?') {
            let name: String = tag
                .chars()
                .take_while(|c| !c.is_whitespace() && *c != '/')
                .collect();
            if stack.is_empty() {
                roots += 1;
                assert_eq!(name, "svg", "{what}: root is <{name}>");
            }
            if !tag.ends_with('/') {
                stack.push(name);
            }
        }
        rest = &rest[j + 1..];
    }
    assert!(stack.is_empty(), "{what}: unclosed {stack:?}");
    assert_eq!(roots, 1, "{what}: {roots} roots");
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn simulate_shaped_3mat_static_linear_json_and_plots() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    copy_design(d, "shaped-3mat");
    let out = cushion_in(d)
        .args([
            "simulate",
            "designs/shaped-3mat.toml",
            "--static",
            "--linear",
            "--json",
            "out.json",
            "--csv",
            "out.csv",
            "--plot",
            "out/",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("contact resonance 1.99 Hz"));

    // The library's results for the same case.
    let occ = cushion::io::defaults::reference_occupant();
    let lib = cushion::io::defaults::embedded_library();
    let sys = ContactSystem::new(&occ, &reference_design("shaped-3mat").unwrap(), &lib).unwrap();
    let st = solve_static(&sys).unwrap();
    let rep = st.report(&sys, 0.8);
    let lin = LinearModel::new(&sys, &st).sweep(0.25, 20.0, 0.25).unwrap();

    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("out.json")).unwrap()).unwrap();
    assert_eq!(v["design"], "shaped-3mat");
    assert!(v.get("nonlinear").is_none(), "nonlinear was not asked for");
    let s = &v["static"];
    for key in [
        "column_forces_n",
        "pressures_kpa",
        "pressures_mmhg",
        "tissue_compression",
    ] {
        assert_eq!(f64s(&s[key]).len(), 13, "{key}");
    }
    // JSON floats round-trip exactly (shortest representation), so compare exactly.
    assert_eq!(s["sink_mm"].as_f64().unwrap(), rep.sink_mm);
    assert_eq!(f64s(&s["column_forces_n"]), rep.column_forces_n);
    assert_eq!(f64s(&s["pressures_kpa"]), rep.pressures_kpa);
    assert_eq!(f64s(&s["pressures_mmhg"]), rep.pressures_mmhg);
    assert_eq!(f64s(&s["tissue_compression"]), rep.tissue_compression);
    assert_eq!(s["peak_n"].as_f64().unwrap(), rep.peak_n);
    assert_eq!(s["pmr"].as_f64().unwrap(), rep.pmr);
    assert_eq!(s["cv"].as_f64().unwrap(), rep.cv);
    assert_eq!(s["contact_columns"].as_u64().unwrap(), 13);
    assert_eq!(s["max_strain_upper"].as_f64(), rep.max_strain_upper);
    assert_eq!(s["max_strain_lower"].as_f64(), rep.max_strain_lower);
    assert_eq!(s["flags"].as_array().unwrap().len(), 0);
    // Units: kPa and mmHg are the force over A = 12 mm × 48 mm.
    let f6 = rep.column_forces_n[5];
    assert!((f64s(&s["pressures_kpa"])[5] - f6 / 576e-6 / 1e3).abs() < 1e-9);
    assert!((f64s(&s["pressures_mmhg"])[5] - f6 / 576e-6 / 133.322_387_415).abs() < 1e-9);

    let l = &v["linear"];
    let freqs = f64s(&l["frequencies_hz"]);
    assert_eq!(freqs.len(), 80);
    assert_eq!((freqs[0], freqs[79]), (0.25, 20.0));
    let rows = l["column_amplitude_n_per_ms2"].as_array().unwrap();
    assert_eq!(rows.len(), 80);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(f64s(row), lin.column_amplitude_n_per_ms2[k]);
    }
    assert_eq!(l["resonance_hz"].as_f64(), lin.resonance_hz);
    assert_eq!(
        l["peak_amplitude_n_per_ms2"].as_f64().unwrap(),
        lin.peak_amplitude_n_per_ms2
    );

    let csv = std::fs::read_to_string(d.join("out.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 14);
    assert!(lines[0].starts_with(
        "design,column,centre_mm,force_n,pressure_kpa,pressure_mmhg,tissue_compression"
    ));
    let row6: Vec<&str> = lines[6].split(',').collect();
    assert_eq!((row6[0], row6[1]), ("shaped-3mat", "6"));
    assert_eq!(
        row6[2].parse::<f64>().unwrap(),
        66.0,
        "centre of column 6 at 5.5 × 12 mm"
    );
    assert_eq!(row6[3].parse::<f64>().unwrap(), f6);

    for f in [
        "shaped-3mat-layout.svg",
        "shaped-3mat-linear-map.svg",
        "force-distribution.svg",
        "linear-peak.svg",
    ] {
        let p = d.join("out").join(f);
        let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert_well_formed_svg(&text, f);
        assert!(text.contains("<text"), "{f} has no text");
    }
    let layout = std::fs::read_to_string(d.join("out/shaped-3mat-layout.svg")).unwrap();
    assert!(layout.contains("MAT1") && layout.contains("MAT2") && layout.contains("MAT3"));
}

#[test]
fn simulate_several_designs_share_the_plots() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let out = cushion_in(d)
        .args([
            "simulate",
            "stiff",
            "flat-3mat",
            "shaped-3mat",
            "--static",
            "--plot",
            "out",
            "--json",
            "all.json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("all.json")).unwrap()).unwrap();
    let names: Vec<&str> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["design"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["stiff", "flat-3mat", "shaped-3mat"]);
    assert!(v[0].get("linear").is_none());
    // check value (docs/model.md §2.4) through the CLI.
    assert!((v[0]["static"]["sink_mm"].as_f64().unwrap() - 11.85).abs() < 0.01);
    assert!(v[0]["static"]["max_strain_upper"].is_null());
    let dist = std::fs::read_to_string(d.join("out/force-distribution.svg")).unwrap();
    assert_well_formed_svg(&dist, "force-distribution.svg");
    for n in names {
        assert!(dist.contains(n), "legend lacks {n}");
        assert!(d.join(format!("out/{n}-layout.svg")).exists());
    }
}

/// `--json -` writes the JSON to stdout and moves the summary to stderr.
#[test]
fn json_to_stdout() {
    let t = tempfile::tempdir().unwrap();
    let out = cushion_in(t.path())
        .args(["simulate", "stiff", "--json", "-"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((v["linear"]["resonance_hz"].as_f64().unwrap() - 4.23).abs() < 0.011);
    assert!(String::from_utf8_lossy(&out.stderr).contains("sink 11.85 mm"));
}

/// A coarse nonlinear sweep through the CLI agrees with the library's
/// `nonlinear_sweep` on the same frequencies.
#[test]
fn simulate_nonlinear_coarse_sweep() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let out = cushion_in(d)
        .args([
            "simulate",
            "shaped-2mat",
            "--nonlinear",
            "--f-min",
            "1",
            "--f-max",
            "9",
            "--f-step",
            "2",
            "--json",
            "nl.json",
            "--plot",
            "p",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("nl.json")).unwrap()).unwrap();
    assert!(v.get("static").is_none() && v.get("linear").is_none());
    let n = &v["nonlinear"];
    assert_eq!(f64s(&n["frequencies_hz"]), [1.0, 3.0, 5.0, 7.0, 9.0]);
    let occ = cushion::io::defaults::reference_occupant();
    let sys = ContactSystem::new(
        &occ,
        &reference_design("shaped-2mat").unwrap(),
        &cushion::io::defaults::embedded_library(),
    )
    .unwrap();
    let st = solve_static(&sys).unwrap();
    let lib_sweep = nonlinear_sweep(
        &sys,
        &st,
        &[1.0, 3.0, 5.0, 7.0, 9.0],
        &HarmonicOptions::default(),
    )
    .unwrap();
    for key in ["column_max_n", "column_min_n", "column_first_harmonic_n"] {
        let rows = n[key].as_array().unwrap();
        assert_eq!(rows.len(), 5, "{key}");
        for (k, row) in rows.iter().enumerate() {
            let got = f64s(row);
            assert_eq!(got.len(), 13, "{key}");
            let want = match key {
                "column_max_n" => &lib_sweep.column_max_n[k],
                "column_min_n" => &lib_sweep.column_min_n[k],
                _ => &lib_sweep.column_first_harmonic_n[k],
            };
            assert_eq!(&got, want, "{key} at {k}");
        }
    }
    // On this coarse grid the largest response is at the 1 Hz edge, so no
    // resonance is reported (the band-edge rule of docs/cli.md).
    assert_eq!(
        (lib_sweep.resonance_hz, lib_sweep.peak_frequency_hz),
        (None, 1.0)
    );
    assert_eq!(
        lib_sweep.resonance_band_edge,
        Some(cushion::contact::BandEdge::Lower)
    );
    assert!(n["resonance_hz"].is_null());
    assert_eq!(n["resonance_outside_band"], Value::Bool(true));
    assert_eq!(
        n["peak_first_harmonic_n"].as_f64().unwrap(),
        lib_sweep.peak_first_harmonic_n
    );
    // Max ≥ static ≥ min per column (the static force lies inside the cycle).
    for k in 0..5 {
        for i in 0..13 {
            let (mx, mn) = (lib_sweep.column_max_n[k][i], lib_sweep.column_min_n[k][i]);
            assert!(mx >= st.column_forces_n[i] - 1e-9 && mn <= st.column_forces_n[i] + 1e-9);
        }
    }
    for f in [
        "shaped-2mat-nonlinear-map.svg",
        "shaped-2mat-nonlinear-harmonic-map.svg",
        "nonlinear-peak.svg",
    ] {
        assert_well_formed_svg(&std::fs::read_to_string(d.join("p").join(f)).unwrap(), f);
    }
}

#[test]
fn materials_lists_the_library_and_plots_it() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let out = cushion_in(d)
        .args(["materials", "--format", "json", "--plot", "m/curves.svg"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let lib = cushion::io::defaults::embedded_library();
    let list = v.as_array().unwrap();
    assert_eq!(list.len(), lib.len());
    for (e, m) in list.iter().zip(lib.materials()) {
        assert_eq!(e["name"].as_str().unwrap(), m.name);
        assert_eq!(e["density_kg_m3"].as_f64().unwrap(), m.density_kg_m3);
        let at = e["stress_kpa_at_strain"].as_array().unwrap();
        let (eps, s) = (at[2][0].as_f64().unwrap(), at[2][1].as_f64().unwrap());
        assert_eq!(s, m.law.stress(eps) / 1e3);
    }
    // MAT3 at ε = 0.4: 24 kPa (1 − exp(−8·0.4·0.36)) + 3.6 kPa (0.4/0.6)^2.5, by hand.
    let mat3 = list.iter().find(|e| e["name"] == "MAT3").unwrap();
    let by_hand = 24.0 * (1.0 - (-8.0f64 * 0.4 * 0.36).exp()) + 3.6 * (0.4f64 / 0.6).powf(2.5);
    assert!((mat3["stress_kpa_at_strain"][2][1].as_f64().unwrap() - by_hand).abs() < 1e-9);
    let svg = std::fs::read_to_string(d.join("m/curves.svg")).unwrap();
    assert_well_formed_svg(&svg, "curves.svg");
    for m in lib.materials() {
        assert!(svg.contains(&m.name));
    }
    let table = cushion_in(d).arg("materials").output().unwrap();
    assert!(table.status.success());
    let text = String::from_utf8_lossy(&table.stdout);
    assert!(text.contains("GEL-PAD") && text.contains("tabulated"));
}

/// Issue 9 reproduction: `simulate stiff --linear --f-min 5 --f-max 10`
/// reported a resonance of 5.00 Hz, the band edge; the stiff seat's
/// resonance is 4.23 Hz, below the band. The edge is reported as `null`
/// with `resonance_outside_band: true` and a warning.
#[test]
fn resonance_at_the_band_edge_is_not_reported() {
    let t = tempfile::tempdir().unwrap();
    let out = cushion_in(t.path())
        .args([
            "simulate", "stiff", "--linear", "--f-min", "5", "--f-max", "10", "--json", "-",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(
        v["linear"]["resonance_hz"].is_null(),
        "{}",
        v["linear"]["resonance_hz"]
    );
    assert_eq!(v["linear"]["resonance_outside_band"], Value::Bool(true));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(
            "warning: stiff: the linearised contact resonance lies outside the swept band 5–10 Hz"
        ),
        "{err}"
    );
    assert!(
        err.contains("contact resonance outside the band 5–10 Hz")
            && !err.contains("resonance 5.00 Hz"),
        "{err}"
    );
    // A band that holds the resonance reports it, unflagged, at the value of
    // the full default band (4.23 Hz, the json_to_stdout test).
    let out = cushion_in(t.path())
        .args([
            "simulate", "stiff", "--linear", "--f-min", "1", "--f-max", "10", "--json", "-",
        ])
        .output()
        .unwrap();
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((v["linear"]["resonance_hz"].as_f64().unwrap() - 4.23).abs() < 0.011);
    assert_eq!(v["linear"]["resonance_outside_band"], Value::Bool(false));
    assert!(!String::from_utf8_lossy(&out.stderr).contains("warning"));
    // The upper edge too: a band below the resonance.
    let out = cushion_in(t.path())
        .args([
            "simulate", "stiff", "--linear", "--f-min", "1", "--f-max", "3", "--json", "-",
        ])
        .output()
        .unwrap();
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["linear"]["resonance_hz"].is_null());
    assert_eq!(v["linear"]["resonance_outside_band"], Value::Bool(true));
}

/// `--nonlinear-method hb`: the JSON carries the curve (and no time sweep),
/// whose located resonance agrees with the time-integration sweep of the
/// library on the 0.25 Hz grid (the largest grid value is at most the located
/// maximum, within 0.5 %); the CSV has a row per point and column; the plot
/// is well-formed SVG; without `--nonlinear` the method is an error.
#[test]
fn simulate_nonlinear_method_hb_writes_the_curve() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    cushion_in(d)
        .args([
            "simulate",
            "shaped-3mat",
            "--nonlinear",
            "--nonlinear-method",
            "hb",
            "--json",
            "out.json",
            "--csv",
            "out.csv",
            "--plot",
            "plots",
        ])
        .assert()
        .success();
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("out.json")).unwrap()).unwrap();
    assert!(v.get("nonlinear").is_none());
    let hb = &v["harmonic_balance"];
    assert_eq!(hb["status"]["status"], "complete");
    let points = hb["points"].as_array().unwrap();
    assert!(points.len() >= 20);
    for p in points {
        assert_eq!(p["column_max_n"].as_array().unwrap().len(), 13);
        assert!(p["stable"].is_boolean() && p["branch"].is_u64());
    }
    let peak = hb["resonance"]["peak_first_harmonic_n"].as_f64().unwrap();
    let sys = ContactSystem::new(
        &cushion::io::defaults::reference_occupant(),
        &reference_design("shaped-3mat").unwrap(),
        &cushion::io::defaults::embedded_library(),
    )
    .unwrap();
    let st = solve_static(&sys).unwrap();
    let freqs = cushion::contact::linear::frequency_grid(1.5, 2.5, 0.25);
    let ts = nonlinear_sweep(&sys, &st, &freqs, &HarmonicOptions::default()).unwrap();
    assert!(ts.peak_first_harmonic_n <= peak * (1.0 + 5e-3));
    assert!(ts.peak_first_harmonic_n >= peak * 0.95);
    let csv = std::fs::read_to_string(d.join("out.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "design,point,f_hz,branch,stable,column,first_harmonic_n,max_n,min_n,mean_n"
    );
    assert_eq!(lines.count(), 13 * points.len());
    let svg = std::fs::read_to_string(d.join("plots").join("hb-curve.svg")).unwrap();
    assert_well_formed_svg(&svg, "hb-curve.svg");
    cushion_in(d)
        .args(["simulate", "stiff", "--nonlinear-method", "hb"])
        .assert()
        .code(1);
}
