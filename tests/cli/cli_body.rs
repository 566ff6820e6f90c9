//! End-to-end runs of `cushion apparent-mass` and `cushion fit`, with the
//! bad inputs that must fail cleanly (exit code ≠ 0, a message naming the
//! file, line or field and the reason, never a panic).

use crate::util::cushion;
use crate::util::write;
use cushion::body::{peaks, Axis, FrequencyGrid};
use cushion::io::defaults::conditions;

struct Run {
    ok: bool,
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn run(args: &[&str]) -> Run {
    let out = cushion().args(args).output().expect("runs");
    let r = Run {
        ok: out.status.success(),
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into(),
        stderr: String::from_utf8_lossy(&out.stderr).into(),
    };
    assert!(
        !r.stderr.contains("panicked"),
        "panic for {args:?}: {}",
        r.stderr
    );
    r
}

/// Runs and expects failure with a message containing every needle.
fn fails_with(args: &[&str], needles: &[&str]) {
    let r = run(args);
    assert!(
        !r.ok && r.code != Some(0),
        "{args:?} should fail; stdout {}",
        r.stdout
    );
    for n in needles {
        assert!(
            r.stderr.contains(n),
            "{args:?}: stderr lacks '{n}':\n{}",
            r.stderr
        );
    }
}

fn json(r: &Run) -> serde_json::Value {
    assert!(r.ok, "failed: {}", r.stderr);
    serde_json::from_str(&r.stdout).unwrap_or_else(|e| panic!("not JSON ({e}): {}", r.stdout))
}

/// Synthetic measured data of a Table 1 row, as CSV with phase.
fn synthetic_csv(id: &str, axis: Axis) -> String {
    let m = conditions().get(id, axis).unwrap().model();
    let mut s = String::from("frequency_hz,modulus_kg,phase_deg\n");
    for f in FrequencyGrid::paper().frequencies_hz() {
        s += &format!("{f},{},{}\n", m.modulus_kg(f), m.phase_deg(f));
    }
    s
}

// ------------------------------------------------------------ apparent-mass

#[test]
fn apparent_mass_json_has_the_documented_shape_and_the_library_numbers() {
    let v = json(&run(&[
        "apparent-mass",
        "--condition",
        "reference",
        "--axis",
        "z",
    ]));
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    for k in ["condition", "axis", "static_mass_kg", "points", "peaks"] {
        assert!(keys.contains(&k), "{keys:?}");
    }
    assert_eq!(v["condition"], "reference");
    assert_eq!(v["axis"], "z");
    assert!((v["static_mass_kg"].as_f64().unwrap() - 51.6).abs() < 1e-12);
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 80);
    let model = conditions().get("reference", Axis::Z).unwrap().model();
    for p in pts {
        let f = p["f_hz"].as_f64().unwrap();
        assert!((p["modulus_kg"].as_f64().unwrap() - model.modulus_kg(f)).abs() < 1e-9);
        assert!((p["phase_deg"].as_f64().unwrap() - model.phase_deg(f)).abs() < 1e-9);
    }
    let pk = v["peaks"].as_array().unwrap();
    assert_eq!(pk.len(), 1);
    let lib = peaks(&model, &FrequencyGrid::paper())[0];
    assert!((pk[0]["f_hz"].as_f64().unwrap() - lib.f_hz).abs() < 1e-9);
    assert!((pk[0]["normalized"].as_f64().unwrap() - lib.normalized).abs() < 1e-9);
    assert!(pk[0]["modulus_kg"].is_number());
}

#[test]
fn several_conditions_give_a_json_array_and_one_svg() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("fig4c.svg");
    let mut args = vec!["apparent-mass"];
    let ids = [
        "footrest-0cm",
        "footrest-4cm",
        "footrest-8cm",
        "footrest-12cm",
        "footrest-16cm",
        "footrest-20cm",
    ];
    for id in &ids {
        args.extend(["--condition", id]);
    }
    // With --plot, the JSON is printed when --format asks for it.
    args.extend(["--plot", svg.to_str().unwrap(), "--format", "json"]);
    let v = json(&run(&args));
    let arr = v.as_array().unwrap();
    assert_eq!(arr.len(), 6);
    for (o, id) in arr.iter().zip(ids) {
        assert_eq!(o["condition"], id);
    }
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg"));
    for id in ids {
        assert!(text.contains(id), "legend lacks {id}");
    }
}

#[test]
fn csv_output_custom_grid_and_list() {
    let r = run(&[
        "apparent-mass",
        "--condition",
        "backrest",
        "--axis",
        "x",
        "--format",
        "csv",
        "--f-min",
        "1",
        "--f-max",
        "10",
        "--f-step",
        "0.5",
    ]);
    assert!(r.ok, "{}", r.stderr);
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(
        lines[0],
        "condition,axis,f_hz,modulus_kg,phase_deg,normalized"
    );
    assert_eq!(lines.len(), 1 + 19);
    assert!(lines[1].starts_with("backrest,x,1,"));
    let l = run(&["apparent-mass", "--list"]);
    assert!(l.ok);
    for id in [
        "reference",
        "feet-unsupported",
        "footrest-20cm",
        "magnitude-0.25",
        "magnitude-2",
        "muscle-very-erect",
    ] {
        assert!(
            l.stdout.lines().any(|line| line.starts_with(id)),
            "{id} missing:\n{}",
            l.stdout
        );
    }
    assert!(l.stdout.contains("x,y,z") && l.stdout.contains("flagged: y"));
    let lj = json(&run(&["apparent-mass", "--list", "--format", "json"]));
    assert_eq!(lj.as_array().unwrap().len(), 25);
}

#[test]
fn flagged_rows_warn_on_stderr() {
    let r = run(&["apparent-mass", "--condition", "magnitude-2", "--axis", "y"]);
    assert!(r.ok);
    assert!(
        r.stderr.contains("warning") && r.stderr.contains("13296"),
        "{}",
        r.stderr
    );
}

#[test]
fn user_parameter_file_extends_or_replaces_the_defaults() {
    let dir = tempfile::tempdir().unwrap();
    let set = "[[set]]\nid = \"mine\"\naxis = \"z\"\nm1_kg = 40.0\nm2_kg = 8.0\nkb_n_per_m = 40000.0\ncb_ns_per_m = 1200.0\n";
    let f = write(dir.path(), "mine.toml", set);
    let v = json(&run(&[
        "apparent-mass",
        "--params",
        f.to_str().unwrap(),
        "--condition",
        "mine",
        "--condition",
        "reference",
    ]));
    assert!((v[0]["static_mass_kg"].as_f64().unwrap() - 48.0).abs() < 1e-12);
    assert_eq!(v[1]["condition"], "reference");
    let g = write(
        dir.path(),
        "only.toml",
        &format!("replace_defaults = true\n{set}"),
    );
    fails_with(
        &[
            "apparent-mass",
            "--params",
            g.to_str().unwrap(),
            "--condition",
            "reference",
        ],
        &["unknown condition 'reference'", "known: mine"],
    );
}

#[test]
fn apparent_mass_bad_input_fails_cleanly() {
    fails_with(
        &["apparent-mass", "--condition", "nope"],
        &["unknown condition 'nope'", "footrest-8cm"],
    );
    fails_with(
        &["apparent-mass", "--condition", "reference", "--axis", "w"],
        &["axis", "'w'", "x, y or z"],
    );
    fails_with(
        &[
            "apparent-mass",
            "--condition",
            "footrest-4cm",
            "--axis",
            "x",
        ],
        &["footrest-4cm", "no x axis", "available: z"],
    );
    fails_with(
        &["apparent-mass", "--condition", "reference", "--f-min", "0"],
        &["f-min", "must be positive"],
    );
    fails_with(
        &[
            "apparent-mass",
            "--condition",
            "reference",
            "--f-min",
            "5",
            "--f-max",
            "2",
        ],
        &["f-max", "below"],
    );
    fails_with(
        &[
            "apparent-mass",
            "--condition",
            "reference",
            "--f-step",
            "-1",
        ],
        &["--f-step", "-1 Hz is out of range", "must be positive"],
    );
    fails_with(&["apparent-mass"], &["--condition"]);
    fails_with(
        &[
            "apparent-mass",
            "--condition",
            "reference",
            "--format",
            "xml",
        ],
        &["xml"],
    );

    let dir = tempfile::tempdir().unwrap();
    let good = "[[set]]\nid = \"mine\"\naxis = \"z\"\nm1_kg = 40.0\nm2_kg = 8.0\nkb_n_per_m = 40000.0\ncb_ns_per_m = 1200.0\n";
    let missing = write(
        dir.path(),
        "missing.toml",
        &good.replace("m2_kg = 8.0\n", ""),
    );
    fails_with(
        &[
            "apparent-mass",
            "--params",
            missing.to_str().unwrap(),
            "--condition",
            "mine",
        ],
        &["missing.toml", "m2_kg", "line"],
    );
    let negative = write(
        dir.path(),
        "negative.toml",
        &good.replace("m1_kg = 40.0", "m1_kg = -40.0"),
    );
    fails_with(
        &[
            "apparent-mass",
            "--params",
            negative.to_str().unwrap(),
            "--condition",
            "mine",
        ],
        &["negative.toml", "m1_kg", "line 4", "must be positive"],
    );
    let zero = write(
        dir.path(),
        "zero.toml",
        &good.replace("m2_kg = 8.0", "m2_kg = 0"),
    );
    fails_with(
        &[
            "apparent-mass",
            "--params",
            zero.to_str().unwrap(),
            "--condition",
            "mine",
        ],
        &["zero.toml", "m2_kg"],
    );
    let badaxis = write(
        dir.path(),
        "badaxis.toml",
        &good.replace("axis = \"z\"", "axis = \"q\""),
    );
    fails_with(
        &[
            "apparent-mass",
            "--params",
            badaxis.to_str().unwrap(),
            "--condition",
            "mine",
        ],
        &["badaxis.toml", "line 3", "unknown variant"],
    );
    let notoml = write(dir.path(), "broken.toml", "[[set]\nid=");
    fails_with(
        &[
            "apparent-mass",
            "--params",
            notoml.to_str().unwrap(),
            "--list",
        ],
        &["broken.toml", "line 1"],
    );
    fails_with(
        &["apparent-mass", "--params", "/nonexistent/p.toml", "--list"],
        &["/nonexistent/p.toml", "cannot read"],
    );
}

// ------------------------------------------------------------ fit

#[test]
fn fit_recovers_table1_parameters_and_feeds_apparent_mass() {
    let dir = tempfile::tempdir().unwrap();
    let data = write(dir.path(), "x.csv", &synthetic_csv("reference", Axis::X));
    let svg = dir.path().join("fit.svg");
    let saved = dir.path().join("fitted.toml");
    let v = json(&run(&[
        "fit",
        "--data",
        data.to_str().unwrap(),
        "--axis",
        "x",
        "--moving",
        "2",
        "--masses",
        "22.8,6.0,22.8",
        "--format",
        "json",
        "--plot",
        svg.to_str().unwrap(),
        "--save-params",
        saved.to_str().unwrap(),
        "--id",
        "xfit",
    ]));
    let row = conditions().get("reference", Axis::X).unwrap().clone();
    let p = &v["parameters"];
    for (key, truth) in [
        ("kb_n_per_m", row.kb_n_per_m),
        ("cb_ns_per_m", row.cb_ns_per_m),
        ("kf_n_per_m", row.kf_n_per_m.unwrap()),
        ("cf_ns_per_m", row.cf_ns_per_m.unwrap()),
    ] {
        let got = p[key].as_f64().unwrap();
        assert!((got / truth - 1.0).abs() < 0.01, "{key}: {got} vs {truth}");
    }
    assert!(v["rms_modulus_kg"].as_f64().unwrap() < 1e-3);
    assert_eq!(v["points"].as_array().unwrap().len(), 80);
    assert_eq!(v["status"]["status"], "converged");
    assert!(std::fs::read_to_string(&svg).unwrap().contains("measured"));
    // The saved set reproduces the row's curve through `apparent-mass --params`.
    let a = json(&run(&[
        "apparent-mass",
        "--params",
        saved.to_str().unwrap(),
        "--condition",
        "xfit",
        "--axis",
        "x",
    ]));
    let model = row.model();
    for pt in a["points"].as_array().unwrap() {
        let f = pt["f_hz"].as_f64().unwrap();
        assert!((pt["modulus_kg"].as_f64().unwrap() / model.modulus_kg(f) - 1.0).abs() < 1e-3);
    }
}

#[test]
fn fit_text_output_with_ground_and_phase() {
    let dir = tempfile::tempdir().unwrap();
    let data = write(
        dir.path(),
        "fr.csv",
        &synthetic_csv("footrest-8cm", Axis::Z),
    );
    let r = run(&[
        "fit",
        "--data",
        data.to_str().unwrap(),
        "--axis",
        "z",
        "--ground",
        "--phase",
    ]);
    assert!(r.ok, "{}", r.stderr);
    assert!(
        r.stdout.contains("ground: K_g = 7.520000e2") && r.stdout.contains("C_g = 9.290000e1"),
        "{}",
        r.stdout
    );
    assert!(
        r.stdout.contains("K_b = 4.494700e4")
            && r.stdout.contains("RMS modulus error")
            && r.stdout.contains("status: converged"),
        "{}",
        r.stdout
    );
    // The fit-quality table: header plus 80 rows.
    let table: Vec<&str> = r
        .stdout
        .lines()
        .skip_while(|l| !l.trim_start().starts_with("f_hz"))
        .collect();
    assert_eq!(table.len(), 81);
}

#[test]
fn fit_bad_data_fails_naming_file_line_and_reason() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "text.csv",
            "frequency_hz,modulus_kg\n0.5,50\n1.0,abc\n".into(),
            vec!["line 3", "modulus_kg", "'abc' is not a number"],
        ),
        (
            "negative.csv",
            "frequency_hz,modulus_kg\n-0.5,50\n1.0,51\n".into(),
            vec!["line 2", "frequency_hz", "negative"],
        ),
        (
            "order.csv",
            "frequency_hz,modulus_kg\n0.5,50\n1.0,51\n0.75,52\n".into(),
            vec!["line 4", "does not increase"],
        ),
        ("empty.csv", String::new(), vec!["empty"]),
        (
            "header.csv",
            "frequency_hz,modulus_kg\n".into(),
            vec!["no data rows"],
        ),
        (
            "nan.csv",
            "frequency_hz,modulus_kg\n0.5,NaN\n1.0,51\n".into(),
            vec!["line 2", "not a finite"],
        ),
        (
            "cols.csv",
            "f,m\n0.5,50\n".into(),
            vec!["no column 'frequency_hz'"],
        ),
        (
            "short.csv",
            "frequency_hz,modulus_kg\n0.25,51\n0.5,52\n1.0,53\n".into(),
            vec!["unusable data", "only 4", "need at least 6"],
        ),
    ];
    for (name, text, needles) in cases {
        let p = write(d, name, &text);
        let mut all = vec![name];
        all.extend(needles);
        fails_with(&["fit", "--data", p.to_str().unwrap(), "--axis", "z"], &all);
    }
    let ok = write(d, "ok.csv", "frequency_hz,modulus_kg\n0.25,51\n20,7\n");
    fails_with(
        &["fit", "--data", ok.to_str().unwrap(), "--phase"],
        &["ok.csv", "phase_deg"],
    );
    fails_with(
        &["fit", "--data", ok.to_str().unwrap(), "--masses", "45.6"],
        &["--masses", "1 values given"],
    );
    fails_with(
        &["fit", "--data", ok.to_str().unwrap(), "--masses", "45.6,-6"],
        &["--masses: m2", "-6 kg is out of range", "positive"],
    );
    fails_with(
        &[
            "fit",
            "--data",
            ok.to_str().unwrap(),
            "--masses",
            "45.6,abc",
        ],
        &["--masses", "abc"],
    );
    fails_with(
        &["fit", "--data", ok.to_str().unwrap(), "--moving", "3"],
        &["--moving", "3"],
    );
    fails_with(
        &["fit", "--data", ok.to_str().unwrap(), "--axis", "up"],
        &["'up'", "x, y or z"],
    );
    fails_with(
        &["fit", "--data", "/nonexistent/d.csv"],
        &["/nonexistent/d.csv", "cannot read"],
    );
}
