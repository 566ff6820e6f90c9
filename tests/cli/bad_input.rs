//! Bad input, through the library API and through the `cushion` binary: every
//! case gives a clear error naming the file, the field path, the value and the
//! reason (exit code 1, no panic), or — for a load the cushion cannot carry —
//! a flagged, finite result. The `regression_*` tests reproduce, one by one,
//! the impossible inputs that were once accepted (the physical ranges are in
//! docs/inputs.md).

use crate::util;
use assert_cmd::Command;
use cushion::contact::statics::solve_static;
use cushion::contact::{ContactError, ContactSystem, LinearModel};
use cushion::cushion::{Design, Geometry};
use cushion::io::catalogue::load_library_dir;
use cushion::io::comfort_csv::parse_psd;
use cushion::io::defaults::{
    embedded_library, reference_design, reference_occupant, REFERENCE_OCCUPANT_TOML,
};
use cushion::io::design_file::parse_design;
use cushion::io::material_file::parse_material;
use cushion::io::occupant_file::parse_occupant;
use cushion::io::param_file::parse_param_file;
use cushion::io::InputError;
use std::path::Path;

const MATERIAL_HEAD: &str = "name = \"X\"\ndensity_kg_m3 = 50\nviscosity_pa_s = 2000\n[law]\n";

/// A tabulated foam far too soft for the occupant: 0.03 kPa at 90 % strain
/// against the ≈ 20 kPa the half strip presses.
const TOO_SOFT: &str =
    "name = \"TOO-SOFT\"\ndensity_kg_m3 = 30\nviscosity_pa_s = 1000\n[law]\nkind = \"tabulated\"\n\
                        strain = [0.1, 0.5, 0.9]\nstress_kpa = [0.01, 0.02, 0.03]\n";

fn err_text<T, E: std::fmt::Display>(r: Result<T, E>) -> String {
    match r {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

fn assert_mentions(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "message {msg:?} does not mention {p:?}");
    }
}

// ---------------------------------------------------------------- library API

#[test]
fn unknown_material_in_a_design() {
    let lib = embedded_library();
    let text = "name = 'x'\ngeometry = 'flat'\n[[layer]]\nthickness_mm = 40\nmaterial = 'MAT1'\n[[layer]]\nthickness_mm = 40\n\
                materials = ['MAT3','MAT3','MAT3','MAT3','MAT3','MAT3','MAT3','FOAM9','MAT3','MAT3','MAT3','MAT3','MAT3']\n";
    let msg = err_text(parse_design(text, "my.toml", Some(&lib)));
    assert_mentions(
        &msg,
        &[
            "my.toml",
            "layer[2].materials",
            "column 8",
            "unknown material 'FOAM9'",
            "MAT1",
        ],
    );
    // A design built in code reaches the same check when the system is assembled.
    let d = Design::uniform("x", Geometry::Flat, &[("NOPE", 0.04)], 13);
    match ContactSystem::new(&reference_occupant(), &d, &lib) {
        Err(ContactError::UnknownMaterial {
            layer: 1,
            column: 1,
            name,
            ..
        }) => assert_eq!(name, "NOPE"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn malformed_toml_and_missing_fields() {
    let msg = err_text(parse_material("name = \"X\"\ndensity_kg_m3 = \n", "m.toml"));
    assert_mentions(&msg, &["m.toml", "line 2"]);
    let msg = err_text(parse_material("name = \"X\"\nviscosity_pa_s = 2000\n[law]\nkind = \"analytic\"\na_m_kpa = 1\ne_kpa = 2\nm = 2\nb_kpa = 1\nn = 2\n", "m.toml"));
    assert_mentions(&msg, &["m.toml", "density_kg_m3"]);
    let msg = err_text(parse_material(
        &format!("{MATERIAL_HEAD}kind = \"analytic\"\na_m_kpa = 1\ne_kpa = 2\nm = 2\nn = 2\n"),
        "m.toml",
    ));
    assert_mentions(&msg, &["m.toml", "b_kpa"]);
    let msg = err_text(parse_material(
        &format!("{MATERIAL_HEAD}kind = \"spline\"\n"),
        "m.toml",
    ));
    assert_mentions(&msg, &["m.toml", "spline"]);
    let msg = err_text(parse_design(
        "name = 'x'\n[[layer]]\nthickness_mm = 40\nmaterial = 'MAT1'\n",
        "d.toml",
        None,
    ));
    assert_mentions(&msg, &["d.toml", "geometry"]);
    let msg = err_text(parse_design("name = 'x'\ngeometry = 'flat'\n[[layer]]\nthickness_mm = 40\nmaterial = 'MAT1'\ncolour = 'red'\n", "d.toml", None));
    assert_mentions(&msg, &["d.toml", "colour"]);
    let msg = err_text(parse_occupant(
        &REFERENCE_OCCUPANT_TOML.replace("mass_ratio = 7.6", ""),
        "o.toml",
    ));
    assert_mentions(&msg, &["o.toml", "mass_ratio"]);
}

#[test]
fn bad_stress_strain_curves() {
    let tab = |strain: &str, stress: &str| {
        parse_material(
            &format!(
                "{MATERIAL_HEAD}kind = \"tabulated\"\nstrain = {strain}\nstress_kpa = {stress}\n"
            ),
            "c.toml",
        )
    };
    assert_mentions(
        &err_text(tab("[0.1, 0.2, 0.3]", "[1, nan, 3]")),
        &["c.toml", "law.stress_kpa[2]", "not a finite number"],
    );
    assert_mentions(
        &err_text(tab("[0.1, inf, 0.3]", "[1, 2, 3]")),
        &["c.toml", "law.strain[2]", "not a finite number"],
    );
    assert_mentions(
        &err_text(tab("[0.1, 0.2, 0.3]", "[1, 3, 2]")),
        &["c.toml", "law.stress_kpa[3]", "decreases"],
    );
    assert_mentions(
        &err_text(tab("[0.1, 0.2, 0.3]", "[-1, 2, 3]")),
        &[
            "c.toml",
            "law.stress_kpa[1]",
            "value -1",
            "must not be negative",
        ],
    );
    assert_mentions(
        &err_text(tab("[0.1, 0.3, 0.2]", "[1, 2, 3]")),
        &["c.toml", "law.strain[3]", "strictly increasing"],
    );
    assert_mentions(
        &err_text(tab("[0.1, 0.2, 0.3]", "[1, 2, 2]")),
        &["c.toml", "flat"],
    );
    assert_mentions(&err_text(tab("[0.1]", "[1]")), &["c.toml", "at least two"]);
    // Analytic laws: a negative modulus, and a plateau that falls faster than
    // densification rises (stress decreasing between ε ≈ 0.14 and 0.95).
    let ana = |body: &str| {
        parse_material(
            &format!("{MATERIAL_HEAD}kind = \"analytic\"\n{body}"),
            "a.toml",
        )
    };
    assert_mentions(
        &err_text(ana(
            "a_m_kpa = 40\ne_kpa = -320\nm = 2\nb_kpa = 6\nn = 2.5\n",
        )),
        &["a.toml", "law.e_kpa", "value -320", "must be positive"],
    );
    assert_mentions(
        &err_text(ana(
            "a_m_kpa = 40\ne_kpa = 320\nm = 6\nb_kpa = 0.001\nn = 2.5\n",
        )),
        &["a.toml", "'law'", "increase strictly"],
    );
    assert_mentions(
        &err_text(ana(
            "a_m_kpa = nan\ne_kpa = 320\nm = 2\nb_kpa = 6\nn = 2.5\n",
        )),
        &["a.toml", "law.a_m_kpa", "finite"],
    );
}

#[test]
fn impossible_geometry() {
    let layer = |th: &str| {
        format!(
            "name = 'g'\ngeometry = 'flat'\n[[layer]]\nthickness_mm = {th}\nmaterial = 'MAT1'\n"
        )
    };
    assert_mentions(
        &err_text(parse_design(&layer("0"), "g.toml", None)),
        &[
            "g.toml",
            "layer[1].thickness_mm",
            "value 0",
            "1 ≤ x ≤ 300 mm",
        ],
    );
    assert_mentions(
        &err_text(parse_design(&layer("-5"), "g.toml", None)),
        &["g.toml", "value -5", "1 ≤ x ≤ 300 mm"],
    );
    assert_mentions(
        &err_text(parse_design(&layer("[40, 40, 40]"), "g.toml", None)),
        &["g.toml", "layer[1].thickness_mm", "13"],
    );
    let three = format!("{}{}", layer("40"), "[[layer]]\nthickness_mm = 40\nmaterial = 'MAT1'\n[[layer]]\nthickness_mm = 40\nmaterial = 'MAT1'\n");
    assert_mentions(
        &err_text(parse_design(&three, "g.toml", None)),
        &["g.toml", "at most 2 layers"],
    );
    let twelve = "name = 'g'\ngeometry = 'flat'\n[[layer]]\nthickness_mm = 40\nmaterials = ['MAT1','MAT1','MAT1','MAT1','MAT1','MAT1','MAT1','MAT1','MAT1','MAT1','MAT1','MAT1']\n";
    assert_mentions(
        &err_text(parse_design(twelve, "g.toml", None)),
        &["g.toml", "layer[1].materials", "13", "12"],
    );
    // Designs built in code are checked when assembled.
    let occ = reference_occupant();
    let lib = embedded_library();
    let mut d = Design::uniform("z", Geometry::Flat, &[("MAT1", 0.04)], 13);
    d.layers[0].thickness_m[3] = 0.0;
    assert_mentions(
        &err_text(ContactSystem::new(&occ, &d, &lib)),
        &["layer 1, column 4", "positive"],
    );
    let d = Design::uniform("w", Geometry::Flat, &[("MAT1", 0.04)], 12);
    assert_mentions(
        &err_text(ContactSystem::new(&occ, &d, &lib)),
        &["12 columns", "13"],
    );
}

#[test]
fn bad_occupant_values() {
    let with = |from: &str, to: &str| {
        assert!(REFERENCE_OCCUPANT_TOML.contains(from), "{from}");
        parse_occupant(&REFERENCE_OCCUPANT_TOML.replacen(from, to, 1), "occ.toml")
    };
    assert_mentions(
        &err_text(with("seated_mass_kg = 51.6", "seated_mass_kg = -51.6")),
        &[
            "occ.toml",
            "seated_mass_kg",
            "value -51.6",
            "20 ≤ x ≤ 250 kg",
        ],
    );
    assert_mentions(
        &err_text(with("strip_fraction = 0.6", "strip_fraction = 1.5")),
        &["occ.toml", "strip_fraction", "value 1.5", "0.05 ≤ x ≤ 1"],
    );
    assert_mentions(
        &err_text(with("upper_body_zeta = 0.475", "upper_body_zeta = nan")),
        &["occ.toml", "upper_body_zeta", "finite"],
    );
    assert_mentions(
        &err_text(with("thickness_mm = [40,", "thickness_mm = [0,")),
        &["occ.toml", "thickness_mm[1]", "value 0", "1 ≤ x ≤ 150 mm"],
    );
    assert_mentions(
        &err_text(with("clearance_mm = [14,", "clearance_mm = [-14,")),
        &["occ.toml", "clearance_mm[1]", "must not be negative"],
    );
    assert_mentions(
        &err_text(with("f0_n         = [10, ", "f0_n         = [")),
        &["occ.toml", "f0_n", "12 values"],
    );
    assert_mentions(
        &err_text(with("column_pitch_mm = 12.0", "column_pitch_mm = 0")),
        &["occ.toml", "column_pitch_mm"],
    );
}

/// A load the cushion cannot carry: a flagged, finite result, never NaN or an error.
#[test]
fn too_soft_foam_is_flagged_not_nan() {
    let mut lib = embedded_library();
    lib.insert(parse_material(TOO_SOFT, "too-soft.toml").unwrap());
    let occ = reference_occupant();
    let d = Design::uniform(
        "soft",
        Geometry::Flat,
        &[("TOO-SOFT", 0.04), ("TOO-SOFT", 0.04)],
        13,
    );
    let sys = ContactSystem::new(&occ, &d, &lib).unwrap();
    let st = solve_static(&sys).unwrap();
    let rep = st.report(&sys, 0.8);
    assert_eq!(rep.flags.foam_fully_compressed.len(), 26, "{:?}", rep.flags);
    assert!(rep.max_strain_upper.unwrap() > 1.0);
    assert!(((rep.total_force_n - rep.weight_n) / rep.weight_n).abs() < 1e-9);
    let lin = LinearModel::new(&sys, &st).sweep(0.25, 20.0, 0.25).unwrap();
    let all = rep
        .column_forces_n
        .iter()
        .chain(&rep.pressures_kpa)
        .chain(&rep.tissue_compression)
        .chain(std::iter::once(&rep.sink_mm))
        .chain(lin.column_amplitude_n_per_ms2.iter().flatten())
        .chain(std::iter::once(&lin.peak_frequency_hz));
    for v in all {
        assert!(v.is_finite(), "non-finite value in a flagged result");
    }
}

/// A heavy occupant on the stiff seat bottoms the tissue out: flagged, finite.
/// Occupant files refuse such masses (20–250 kg), so the occupant is built in code.
#[test]
fn heavy_occupant_bottoms_out_the_tissue() {
    let mut occ = reference_occupant();
    occ.seated_mass_kg = 500.0;
    let sys = ContactSystem::new(&occ, &Design::stiff(), &embedded_library()).unwrap();
    let st = solve_static(&sys).unwrap();
    let rep = st.report(&sys, 0.8);
    assert!(
        rep.flags.tissue_bottoming_out.contains(&6) && rep.flags.tissue_bottoming_out.contains(&7),
        "{:?}",
        rep.flags
    );
    assert!(rep.column_forces_n.iter().all(|f| f.is_finite()));
    // Absurd loads still end in a finite flagged result or a convergence error, never a panic or NaN.
    let mut huge = reference_occupant();
    huge.seated_mass_kg = 1e12;
    for name in ["stiff", "shaped-3mat"] {
        let d = reference_design(name).unwrap();
        let sys = ContactSystem::new(&huge, &d, &embedded_library()).unwrap();
        match solve_static(&sys) {
            Ok(st) => {
                let rep = st.report(&sys, 0.8);
                assert!(
                    rep.column_forces_n.iter().all(|f| f.is_finite()) && rep.sink_mm.is_finite()
                );
                assert!(!rep.flags.is_clear());
            }
            Err(e) => assert!(
                matches!(
                    e,
                    ContactError::StaticNotConverged { .. } | ContactError::StaticRoot { .. }
                ),
                "{e}"
            ),
        }
    }
}

#[test]
fn library_directory_errors_name_the_file() {
    let dir = tempfile::tempdir().unwrap();
    assert_mentions(
        &err_text(load_library_dir(dir.path())),
        &["no *.toml material files"],
    );
    std::fs::write(dir.path().join("A.toml"), TOO_SOFT).unwrap();
    std::fs::write(dir.path().join("B.toml"), TOO_SOFT).unwrap();
    assert_mentions(
        &err_text(load_library_dir(dir.path())),
        &["B.toml", "name", "defined twice"],
    );
}

// ---------------------------------------------------------------- command line

fn cushion_cmd(dir: &Path) -> Command {
    let mut c = util::cushion();
    c.current_dir(dir);
    c
}

/// Runs the binary expecting failure; returns stderr after checking it names every part.
fn fails(dir: &Path, args: &[&str], parts: &[&str]) -> String {
    let out = cushion_cmd(dir).args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!out.status.success(), "{args:?} succeeded");
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    assert!(err.starts_with("error: "), "{err}");
    assert_mentions(&err, parts);
    err
}

#[test]
fn cli_reports_bad_files_with_file_field_and_reason() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let w = |name: &str, text: &str| std::fs::write(d.join(name), text).unwrap();
    w(
        "unknown.toml",
        "name = 'u'\ngeometry = 'flat'\n[[layer]]\nthickness_mm = 40\nmaterial = 'FOAM9'\n",
    );
    fails(
        d,
        &["simulate", "unknown.toml"],
        &[
            "unknown.toml",
            "layer[1].materials",
            "unknown material 'FOAM9'",
        ],
    );
    w(
        "malformed.toml",
        "name = 'm'\ngeometry = 'flat'\n[[layer]\nthickness_mm = 40\n",
    );
    fails(
        d,
        &["simulate", "malformed.toml"],
        &["malformed.toml", "line 3"],
    );
    w(
        "zero.toml",
        "name = 'z'\ngeometry = 'flat'\n[[layer]]\nthickness_mm = 0\nmaterial = 'MAT1'\n",
    );
    fails(
        d,
        &["simulate", "zero.toml", "--static"],
        &[
            "zero.toml",
            "layer[1].thickness_mm",
            "value 0",
            "1 ≤ x ≤ 300 mm",
        ],
    );
    w(
        "cols.toml",
        "name = 'c'\ngeometry = 'flat'\n[[layer]]\nthickness_mm = [40, 40]\nmaterial = 'MAT1'\n",
    );
    fails(
        d,
        &["simulate", "cols.toml"],
        &["cols.toml", "layer[1].thickness_mm", "13"],
    );
    fails(
        d,
        &["simulate", "no-such-design"],
        &[
            "no-such-design",
            "not a reference design name",
            "shaped-3mat",
        ],
    );

    std::fs::create_dir(d.join("nanlib")).unwrap();
    w("nanlib/N.toml", &format!("{MATERIAL_HEAD}kind = \"tabulated\"\nstrain = [0.1, 0.5, 0.9]\nstress_kpa = [1, nan, 3]\n"));
    fails(
        d,
        &["materials", "--materials", "nanlib"],
        &["N.toml", "law.stress_kpa[2]", "finite"],
    );
    fails(
        d,
        &["simulate", "stiff", "--materials", "nanlib"],
        &["N.toml", "law.stress_kpa[2]"],
    );
    std::fs::create_dir(d.join("declib")).unwrap();
    w("declib/D.toml", &format!("{MATERIAL_HEAD}kind = \"tabulated\"\nstrain = [0.1, 0.5, 0.9]\nstress_kpa = [1, 3, 2]\n"));
    fails(
        d,
        &["materials", "--materials", "declib"],
        &["D.toml", "law.stress_kpa[3]", "decreases"],
    );
    fails(
        d,
        &["materials", "--materials", "missing-dir"],
        &["missing-dir", "cannot read"],
    );
    // A reference design needs MAT1–MAT3: a library without them is named in the error.
    std::fs::create_dir(d.join("softlib")).unwrap();
    w("softlib/S.toml", TOO_SOFT);
    fails(
        d,
        &["simulate", "shaped-3mat", "--materials", "softlib"],
        &["shaped-3mat", "unknown material 'MAT1'", "TOO-SOFT"],
    );

    w(
        "nomass.toml",
        &REFERENCE_OCCUPANT_TOML.replace("seated_mass_kg = 51.6", ""),
    );
    fails(
        d,
        &["simulate", "stiff", "--occupant", "nomass.toml"],
        &["nomass.toml", "seated_mass_kg"],
    );
    w(
        "badocc.toml",
        &REFERENCE_OCCUPANT_TOML.replace("strip_fraction = 0.6", "strip_fraction = 2"),
    );
    fails(
        d,
        &["simulate", "stiff", "--occupant", "badocc.toml"],
        &["badocc.toml", "strip_fraction", "value 2", "0.05 ≤ x ≤ 1"],
    );
    fails(
        d,
        &["simulate", "stiff", "--occupant", "absent.toml"],
        &["absent.toml", "cannot read"],
    );

    fails(
        d,
        &["simulate", "stiff", "--f-step", "0"],
        &["--f-step", "positive"],
    );
    fails(
        d,
        &["simulate", "stiff", "--f-min", "5", "--f-max", "2"],
        &["--f-max", "below"],
    );
    fails(
        d,
        &["simulate", "stiff", "--amplitude=-1"],
        &["--amplitude"],
    );
    fails(
        d,
        &["simulate", "stiff", "--densification", "1.5"],
        &["--densification"],
    );
}

/// Through the binary: a cushion that cannot carry the load exits 0 with the
/// flags in the JSON and finite numbers everywhere.
#[test]
fn cli_flags_a_cushion_that_cannot_carry_the_load() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    std::fs::create_dir(d.join("lib")).unwrap();
    std::fs::write(d.join("lib/S.toml"), TOO_SOFT).unwrap();
    std::fs::write(
        d.join("soft.toml"),
        "name = 'soft'\ngeometry = 'flat'\n[[layer]]\nthickness_mm = 40\nmaterial = 'TOO-SOFT'\n",
    )
    .unwrap();
    let out = cushion_cmd(d)
        .args([
            "simulate",
            "soft.toml",
            "--materials",
            "lib",
            "--json",
            "out.json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("foam_fully_compressed"), "{stdout}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("out.json")).unwrap()).unwrap();
    let flags: Vec<&str> = v["static"]["flags"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    assert_eq!(flags.len(), 13);
    assert!(flags
        .iter()
        .all(|f| f.starts_with("foam_fully_compressed:layer1:column")));
    // serde_json writes a non-finite float as null: there must be none.
    let text = std::fs::read_to_string(d.join("out.json")).unwrap();
    // The other null: the linearised resonance lies below the 0.25 Hz band edge.
    assert_eq!(
        text.matches("null").count(),
        2,
        "only max_strain_lower (no second layer) and the flagged resonance may be null"
    );
    assert!(v["static"]["max_strain_lower"].is_null());
    assert!(
        v["linear"]["resonance_hz"].is_null()
            && v["linear"]["resonance_outside_band"] == serde_json::Value::Bool(true)
    );
    assert!(v["static"]["max_strain_upper"].as_f64().unwrap() > 1.0);
}

// ------------------------------------------- regressions: impossible inputs

/// Checks an [`InputError::Value`]: its file, field path and value, and that
/// the message shows all of them with the allowed range.
fn assert_value_error(
    e: InputError,
    file: &str,
    field: &str,
    value: f64,
    shown: &str,
    range: &str,
) -> String {
    let msg = e.to_string();
    match &e {
        InputError::Value {
            file: f,
            field: p,
            value: v,
            reason,
            ..
        } => {
            assert_eq!(f, file, "{msg}");
            assert_eq!(p, field, "{msg}");
            assert_eq!(*v, value, "{msg}");
            assert!(reason.contains(range), "{msg}");
        }
        other => panic!("expected a range error, got {other:?}"),
    }
    assert_mentions(
        &msg,
        &[
            file,
            &format!("'{field}'"),
            &format!("value {shown}"),
            range,
        ],
    );
    msg
}

const ONE_SET: &str = "[[set]]\nid = \"me\"\naxis = \"z\"\nm1_kg = 40.0\nm2_kg = 8.0\nkb_n_per_m = 40000.0\ncb_ns_per_m = 1200.0\n";

fn design_with(upper: &str, lower: &str) -> String {
    format!("name = 'r'\ngeometry = 'flat'\n[[layer]]\nthickness_mm = {upper}\nmaterial = 'MAT1'\n[[layer]]\nthickness_mm = {lower}\nmaterial = 'MAT3'\n")
}

fn occupant_with(from: &str, to: &str) -> String {
    assert!(REFERENCE_OCCUPANT_TOML.contains(from), "{from}");
    REFERENCE_OCCUPANT_TOML.replacen(from, to, 1)
}

#[test]
fn regression_layer_a_billion_mm_thick() {
    let e = parse_design(&design_with("1e9", "40"), "thick.toml", None).unwrap_err();
    let msg = assert_value_error(
        e,
        "thick.toml",
        "layer[1].thickness_mm",
        1e9,
        "1e9",
        "1 ≤ x ≤ 300 mm",
    );
    assert_mentions(
        &msg,
        &[
            "no seat cushion is thicker than 300 mm",
            "hint: thicknesses are in mm",
        ],
    );
}

#[test]
fn regression_lower_layer_1e_minus_300_mm() {
    let e = parse_design(&design_with("40", "1e-300"), "thin.toml", None).unwrap_err();
    assert_value_error(
        e,
        "thin.toml",
        "layer[2].thickness_mm",
        1e-300,
        "1e-300",
        "1 ≤ x ≤ 300 mm",
    );
    // Per column, the path names the column.
    let cols = "[40, 40, 40, 40, 40, 40, 40, 40, 40, 40, 40, 40, 1e-300]";
    let e = parse_design(&design_with("40", cols), "thin.toml", None).unwrap_err();
    assert_value_error(
        e,
        "thin.toml",
        "layer[2].thickness_mm[13]",
        1e-300,
        "1e-300",
        "1 ≤ x ≤ 300 mm",
    );
}

#[test]
fn regression_occupant_of_5000_kg() {
    let e = parse_occupant(
        &occupant_with("seated_mass_kg = 51.6", "seated_mass_kg = 5000"),
        "heavy.toml",
    )
    .unwrap_err();
    let msg = assert_value_error(
        e,
        "heavy.toml",
        "seated_mass_kg",
        5000.0,
        "5000",
        "20 ≤ x ≤ 250 kg",
    );
    assert_mentions(&msg, &["strain 1"]);
}

#[test]
fn regression_clearance_of_a_billion_mm() {
    let e = parse_occupant(
        &occupant_with("clearance_mm = [14, 10,", "clearance_mm = [14, 1e9,"),
        "gap.toml",
    )
    .unwrap_err();
    assert_value_error(
        e,
        "gap.toml",
        "clearance_mm[2]",
        1e9,
        "1e9",
        "0 ≤ x ≤ 150 mm",
    );
}

#[test]
fn regression_tissue_damping_1e308() {
    let e = parse_occupant(
        &occupant_with(
            "tissue_damping_ns_per_m = 50.0",
            "tissue_damping_ns_per_m = 1e308",
        ),
        "damp.toml",
    )
    .unwrap_err();
    assert_value_error(
        e,
        "damp.toml",
        "tissue_damping_ns_per_m",
        1e308,
        "1e308",
        "0 < x ≤ 10000 N s/m",
    );
}

#[test]
fn regression_tabulated_strain_of_1_5() {
    let text = format!(
        "{MATERIAL_HEAD}kind = \"tabulated\"\nstrain = [0.1, 0.5, 1.5]\nstress_kpa = [1, 2, 3]\n"
    );
    let e = parse_material(&text, "strain.toml").unwrap_err();
    let msg = assert_value_error(e, "strain.toml", "law.strain[3]", 1.5, "1.5", "0 ≤ x < 1");
    assert_mentions(&msg, &["zero thickness"]);
}

#[test]
fn regression_design_without_layers_is_not_silently_the_stiff_seat() {
    let e = parse_design("name = 'forgot'\ngeometry = 'shaped'\n", "empty.toml", None).unwrap_err();
    match &e {
        InputError::Field {
            file,
            field,
            reason,
        } => {
            assert_eq!((file.as_str(), field.as_str()), ("empty.toml", "layer"));
            assert_mentions(
                reason,
                &["no [[layer]] tables", "1 or 2 layers", "stiff_seat = true"],
            );
        }
        other => panic!("{other:?}"),
    }
    // The stiff seat says so, and still parses.
    let d = parse_design(
        "name = 'plate'\ngeometry = 'flat'\nstiff_seat = true\n",
        "plate.toml",
        None,
    )
    .unwrap();
    assert!(d.layers.is_empty());
    assert!(reference_design("stiff").unwrap().layers.is_empty());
}

#[test]
fn regression_apparent_mass_kb_1e308() {
    let e = parse_param_file(
        &ONE_SET.replace("kb_n_per_m = 40000.0", "kb_n_per_m = 1e308"),
        "am.toml",
    )
    .unwrap_err();
    let msg = assert_value_error(
        e,
        "am.toml",
        "set[1] 'me' (z).kb_n_per_m",
        1e308,
        "1e308",
        "0 ≤ x ≤ 1e8 N/m",
    );
    assert_mentions(&msg, &["line 6"]);
}

#[test]
fn regression_psd_of_1e300() {
    let e = parse_psd("f_hz,psd_m2s4_per_hz\n1,0.1\n2,1e300\n4,0.1\n", "psd.csv").unwrap_err();
    assert_value_error(
        e,
        "psd.csv",
        "line 3, psd_m2s4_per_hz",
        1e300,
        "1e300",
        "0 ≤ x ≤ 10000 (m/s²)²/Hz",
    );
}

/// "data did not match any variant of untagged enum OneOrMany" is gone: the
/// message says which shapes `thickness_mm` accepts, with the field path.
#[test]
fn regression_readable_message_for_a_wrong_thickness_shape() {
    for (value, path) in [
        ("'40'", "layer[1].thickness_mm"),
        ("{ a = 1 }", "layer[1].thickness_mm"),
        ("[40, 'x']", "layer[1].thickness_mm[2]"),
    ] {
        let text = format!(
            "name = 'x'\ngeometry = 'flat'\n[[layer]]\nthickness_mm = {value}\nmaterial = 'MAT1'\n"
        );
        let msg = err_text(parse_design(&text, "shape.toml", None));
        assert!(
            !msg.contains("untagged") && !msg.contains("OneOrMany"),
            "{msg}"
        );
        assert_mentions(&msg, &["shape.toml", "line 4", &format!("field '{path}'")]);
        if path.ends_with("thickness_mm") {
            assert_mentions(&msg, &["a thickness in mm (a number such as 40) or a list of 13 numbers, one per column"]);
        }
    }
}

/// "invalid type: sequence, expected usize" now names the field (here in a
/// search spec, which is read by the same TOML front end) and its line.
#[test]
fn regression_readable_message_for_a_wrong_type_names_the_field() {
    let msg = err_text(cushion::io::search_spec_file::parse_spec(
        "seed = 3\ntop_k = [5]\n",
        "spec.toml",
    ));
    assert_mentions(
        &msg,
        &[
            "spec.toml",
            "line 2",
            "field 'top_k'",
            "invalid type: sequence, expected usize",
        ],
    );
    let msg = err_text(parse_param_file(
        &ONE_SET.replace("m1_kg = 40.0", "m1_kg = [40.0]"),
        "am.toml",
    ));
    assert_mentions(
        &msg,
        &[
            "am.toml",
            "line 4",
            "field 'set[1].m1_kg'",
            "invalid type: sequence",
        ],
    );
}

/// Each reproduction through the binary: exit code 1, and stderr names the
/// file, the field path, the value and the reason.
#[test]
fn regression_cli_refuses_impossible_inputs_with_exit_1() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let w = |name: &str, text: &str| std::fs::write(d.join(name), text).unwrap();
    w("thick.toml", &design_with("1e9", "40"));
    fails(
        d,
        &["simulate", "thick.toml", "--static"],
        &[
            "thick.toml",
            "'layer[1].thickness_mm'",
            "value 1e9",
            "1 ≤ x ≤ 300 mm",
        ],
    );
    w("thin.toml", &design_with("40", "1e-300"));
    fails(
        d,
        &["simulate", "thin.toml", "--linear"],
        &[
            "thin.toml",
            "'layer[2].thickness_mm'",
            "value 1e-300",
            "1 ≤ x ≤ 300 mm",
        ],
    );
    w("empty.toml", "name = 'forgot'\ngeometry = 'flat'\n");
    fails(
        d,
        &["simulate", "empty.toml", "--static"],
        &[
            "empty.toml",
            "'layer'",
            "no [[layer]] tables",
            "stiff_seat = true",
        ],
    );
    w(
        "heavy.toml",
        &occupant_with("seated_mass_kg = 51.6", "seated_mass_kg = 5000"),
    );
    fails(
        d,
        &[
            "simulate",
            "shaped-3mat",
            "--static",
            "--occupant",
            "heavy.toml",
        ],
        &[
            "heavy.toml",
            "'seated_mass_kg'",
            "value 5000",
            "20 ≤ x ≤ 250 kg",
        ],
    );
    w(
        "gap.toml",
        &occupant_with("clearance_mm = [14,", "clearance_mm = [1e9,"),
    );
    fails(
        d,
        &["simulate", "stiff", "--occupant", "gap.toml"],
        &[
            "gap.toml",
            "'clearance_mm[1]'",
            "value 1e9",
            "0 ≤ x ≤ 150 mm",
        ],
    );
    w(
        "damp.toml",
        &occupant_with(
            "tissue_damping_ns_per_m = 50.0",
            "tissue_damping_ns_per_m = 1e308",
        ),
    );
    fails(
        d,
        &["simulate", "stiff", "--linear", "--occupant", "damp.toml"],
        &["damp.toml", "'tissue_damping_ns_per_m'", "value 1e308"],
    );
    std::fs::create_dir(d.join("strainlib")).unwrap();
    w("strainlib/S.toml", &format!("{MATERIAL_HEAD}kind = \"tabulated\"\nstrain = [0.1, 0.5, 1.5]\nstress_kpa = [1, 2, 3]\n"));
    fails(
        d,
        &["materials", "--materials", "strainlib"],
        &["S.toml", "'law.strain[3]'", "value 1.5", "0 ≤ x < 1"],
    );
    w(
        "am.toml",
        &ONE_SET.replace("kb_n_per_m = 40000.0", "kb_n_per_m = 1e308"),
    );
    fails(
        d,
        &[
            "apparent-mass",
            "--params",
            "am.toml",
            "--condition",
            "me",
            "--format",
            "csv",
        ],
        &["am.toml", "kb_n_per_m", "value 1e308", "0 ≤ x ≤ 1e8 N/m"],
    );
    w("psd.csv", "f_hz,psd_m2s4_per_hz\n1,0.1\n2,1e300\n4,0.1\n");
    fails(
        d,
        &["comfort", "stiff", "--spectrum", "psd.csv"],
        &["psd.csv", "'line 3, psd_m2s4_per_hz'", "value 1e300"],
    );
    w(
        "shape.toml",
        "name = 'x'\ngeometry = 'flat'\n[[layer]]\nthickness_mm = '40'\nmaterial = 'MAT1'\n",
    );
    fails(
        d,
        &["simulate", "shape.toml"],
        &[
            "shape.toml",
            "field 'layer[1].thickness_mm'",
            "a list of 13 numbers",
        ],
    );
}
