//! End-to-end runs of `cushion comfort`, `cushion weighting` and
//! `cushion spectrum`, with their bad-input errors.

use crate::util::cushion;
use cushion::comfort::objective::seat_percent_linear;
use cushion::contact::statics::solve_static;
use cushion::contact::{ContactSystem, LinearModel};
use cushion::io::defaults::reference_design;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn design_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("designs")
        .join(format!("{name}.toml"))
}

fn library_seat(name: &str, class: &str) -> f64 {
    let lib = cushion::io::defaults::embedded_library();
    let sys = ContactSystem::new(
        &cushion::io::defaults::reference_occupant(),
        &reference_design(name).unwrap(),
        &lib,
    )
    .unwrap();
    let st = solve_static(&sys).unwrap();
    seat_percent_linear(&LinearModel::new(&sys, &st), class).unwrap()
}

fn run_ok(args: &[&str]) -> String {
    let out = cushion().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn run_err(args: &[&str]) -> String {
    let out = cushion().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    err
}

fn read_json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn comfort_em6_writes_the_json_report_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let (json, plots) = (dir.path().join("out.json"), dir.path().join("out"));
    let d = design_file("shaped-3mat");
    run_ok(&[
        "comfort",
        d.to_str().unwrap(),
        "--spectrum",
        "EM6",
        "--json",
        json.to_str().unwrap(),
        "--plot",
        plots.to_str().unwrap(),
    ]);
    let v = read_json(&json);
    for k in [
        "spectrum",
        "method",
        "input_rms_ms2",
        "input_weighted_rms_ms2",
        "seat_weighted_rms_ms2",
        "seat_percent",
        "vdv_ms175",
        "crest_factor",
        "transmissibility_peak",
        "transmissibility_peak_hz",
    ] {
        assert!(!v[k].is_null(), "missing {k}: {v}");
    }
    assert_eq!(v["spectrum"], "EM6");
    assert_eq!(v["method"], "linear");
    let seat = v["seat_percent"].as_f64().unwrap();
    assert!((seat - library_seat("shaped-3mat", "EM6")).abs() < 1e-9);
    let ratio = v["seat_weighted_rms_ms2"].as_f64().unwrap()
        / v["input_weighted_rms_ms2"].as_f64().unwrap();
    assert!((100.0 * ratio - seat).abs() < 1e-9);
    assert!(v["seat_percent"].as_f64().unwrap() < library_seat("stiff", "EM6"));
    for f in ["transmissibility.svg", "psd.svg"] {
        let text = std::fs::read_to_string(plots.join(f)).unwrap();
        assert!(text.contains("<svg") && text.contains("EM6"), "{f}");
    }
}

#[test]
fn comfort_by_reference_name_and_nonlinear_method() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("nl.json");
    run_ok(&[
        "comfort",
        "stiff",
        "--spectrum",
        "EM6",
        "--method",
        "nonlinear",
        "--duration",
        "12",
        "--seed",
        "3",
        "--json",
        json.to_str().unwrap(),
    ]);
    let v = read_json(&json);
    assert_eq!(v["method"], "nonlinear");
    assert_eq!(v["domain"], "time");
    assert_eq!(v["seed"], 3);
    let (t, f) = (
        v["seat_percent"].as_f64().unwrap(),
        v["seat_percent_frequency_domain"].as_f64().unwrap(),
    );
    // Full EM6 level on the stiff seat: near-linear, so within a few per cent of the linearised value.
    assert!((t / f - 1.0).abs() < 0.05, "nonlinear {t} vs linear {f}");
    assert!(v["vdv_ms175"].as_f64().unwrap() > 0.0 && v["crest_factor"].as_f64().unwrap() > 2.0);
    assert!(v["tissue_bottoming_out"].is_boolean());
}

#[test]
fn measured_record_and_user_psd_files_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("rec.csv");
    let j1 = dir.path().join("a.json");
    run_ok(&[
        "comfort",
        "shaped-3mat",
        "--spectrum",
        "EM8",
        "--write-record",
        rec.to_str().unwrap(),
        "--json",
        j1.to_str().unwrap(),
    ]);
    // The written record, read back as a measured time history (linear FFT response from rest).
    let j2 = dir.path().join("b.json");
    run_ok(&[
        "comfort",
        "shaped-3mat",
        "--time-history",
        rec.to_str().unwrap(),
        "--json",
        j2.to_str().unwrap(),
    ]);
    let (a, b) = (read_json(&j1), read_json(&j2));
    assert_eq!(b["domain"], "time");
    let (sa, sb) = (
        a["seat_percent_time_domain"].as_f64().unwrap(),
        b["seat_percent"].as_f64().unwrap(),
    );
    assert!(
        (sa / sb - 1.0).abs() < 0.01,
        "periodic {sa} vs from rest {sb} on the same record"
    );
    // `cushion spectrum --format csv` reads back as a user PSD.
    let psd = dir.path().join("em8.csv");
    let text = run_ok(&[
        "spectrum", "EM8", "--format", "csv", "--f-min", "0.25", "--f-max", "80", "--df", "0.05",
    ]);
    std::fs::write(&psd, text).unwrap();
    let j3 = dir.path().join("c.json");
    run_ok(&[
        "comfort",
        "shaped-3mat",
        "--spectrum",
        psd.to_str().unwrap(),
        "--json",
        j3.to_str().unwrap(),
    ]);
    let c = read_json(&j3);
    let (s1, s3) = (
        a["seat_percent"].as_f64().unwrap(),
        c["seat_percent"].as_f64().unwrap(),
    );
    assert!((s1 / s3 - 1.0).abs() < 2e-3, "class {s1} vs tabulated {s3}");
}

#[test]
fn weighting_subcommand_prints_iso_values() {
    let out = run_ok(&["weighting", "Wk", "--f", "1,8,16", "--format", "json"]);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["weighting"], "Wk");
    let p = v["points"].as_array().unwrap();
    assert_eq!(p.len(), 3);
    // ISO 2631-1 Table 3: Wk = 0.482 at 1 Hz, 1.036 at 8 Hz, 0.768 at 16 Hz (three digits).
    for (pt, table) in p.iter().zip([0.482, 1.036, 0.768]) {
        assert!(
            (pt["magnitude"].as_f64().unwrap() - table).abs() <= 1e-3,
            "{pt}"
        );
        assert!(pt["phase_deg"].as_f64().unwrap().abs() < 180.0);
    }
    let text = run_ok(&["weighting", "wd", "--f", "2"]);
    assert!(text.contains("Wd") && text.contains("0.890"), "{text}");
    assert!(run_err(&["weighting", "Wb"]).contains("unknown frequency weighting 'Wb'"));
    assert!(run_err(&["weighting", "Wk", "--f", "-1"]).contains("positive"));
}

#[test]
fn spectrum_subcommand_prints_the_psd_and_band_rms() {
    let out = run_ok(&["spectrum", "EM6", "--format", "json"]);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["spectrum"], "EM6");
    // Independent oracle: G = 0.79 h/(1+h)/(1+l), h = (f/6.5)^4, l = (f/9)^4, trapezoid over 0.89–17.78 Hz.
    let g = |f: f64| {
        let (h, l) = ((f / 6.5f64).powi(4), (f / 9.0f64).powi(4));
        0.79 * h / (1.0 + h) / (1.0 + l)
    };
    let n = 200_000;
    let dx = (17.78 - 0.89) / n as f64;
    let ms: f64 = (0..=n)
        .map(|k| g(0.89 + k as f64 * dx) * if k == 0 || k == n { 0.5 } else { 1.0 })
        .sum::<f64>()
        * dx;
    assert!((v["band_rms_ms2"].as_f64().unwrap() / ms.sqrt() - 1.0).abs() < 1e-6);
    assert_eq!(v["band_hz"][1].as_f64().unwrap(), 17.78);
    let pts = v["points"].as_array().unwrap();
    let p = pts
        .iter()
        .find(|p| (p["f_hz"].as_f64().unwrap() - 7.5).abs() < 1e-9)
        .unwrap();
    assert!((p["psd_m2s4_per_hz"].as_f64().unwrap() - g(7.5)).abs() < 1e-12);
    let v: Value = serde_json::from_str(&run_ok(&["spectrum", "EM2", "--format", "json"])).unwrap();
    assert_eq!(v["band_hz"][1].as_f64().unwrap(), 11.22);
    assert!(run_ok(&["spectrum", "EM6", "--format", "csv"]).contains("f_hz,psd_m2s4_per_hz"));
    assert!(run_err(&["spectrum", "EM10"]).contains("unknown ISO 7096 input class 'EM10'"));
}

#[test]
fn bad_comfort_inputs_name_the_file_the_field_and_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let e = run_err(&["comfort", "shaped-3mat"]);
    assert!(
        e.contains("--spectrum") && e.contains("--time-history"),
        "{e}"
    );
    let e = run_err(&["comfort", "shaped-3mat", "--spectrum", "EM12"]);
    assert!(e.contains("EM12"), "{e}");
    let e = run_err(&["comfort", "no-such-design", "--spectrum", "EM6"]);
    assert!(e.contains("no-such-design"), "{e}");

    let psd = dir.path().join("bad.csv");
    std::fs::write(&psd, "f_hz,psd_m2s4_per_hz\n1,0.1\n2,abc\n").unwrap();
    let e = run_err(&["comfort", "stiff", "--spectrum", psd.to_str().unwrap()]);
    assert!(
        e.contains("bad.csv")
            && e.contains("line 3")
            && e.contains("psd_m2s4_per_hz")
            && e.contains("abc"),
        "{e}"
    );
    std::fs::write(&psd, "f_hz,psd\n1,0.1\n3,0.2\n2,0.1\n").unwrap();
    let e = run_err(&["comfort", "stiff", "--spectrum", psd.to_str().unwrap()]);
    assert!(
        e.contains("line 4") && e.contains("does not increase"),
        "{e}"
    );
    std::fs::write(&psd, "f_hz,psd\n1,0.1\n2,-0.2\n").unwrap();
    let e = run_err(&["comfort", "stiff", "--spectrum", psd.to_str().unwrap()]);
    assert!(e.contains("line 3") && e.contains("negative"), "{e}");

    let th = dir.path().join("th.csv");
    let mut s = String::from("t_s,accel_ms2\n");
    for k in 0..100 {
        let t = if k == 50 {
            k as f64 * 0.0025 + 0.001
        } else {
            k as f64 * 0.0025
        };
        s += &format!("{t},{}\n", (k as f64 * 0.3).sin());
    }
    std::fs::write(&th, &s).unwrap();
    let e = run_err(&["comfort", "stiff", "--time-history", th.to_str().unwrap()]);
    assert!(e.contains("th.csv") && e.contains("uniform"), "{e}");
    // Sampled too slowly for the weighting filter (100 Hz < 200 Hz).
    let mut s = String::from("t_s,accel_ms2\n");
    for k in 0..2000 {
        s += &format!("{},{}\n", k as f64 * 0.01, (k as f64 * 0.3).sin());
    }
    std::fs::write(&th, &s).unwrap();
    let e = run_err(&["comfort", "stiff", "--time-history", th.to_str().unwrap()]);
    assert!(e.contains("th.csv") && e.contains("200 Hz"), "{e}");
    let e = run_err(&["comfort", "stiff", "--spectrum", "EM6", "--duration", "-3"]);
    assert!(e.contains("--duration"), "{e}");
    let e = run_err(&[
        "comfort",
        "stiff",
        "--spectrum",
        "EM6",
        "--sample-rate",
        "150",
    ]);
    assert!(e.contains("--sample-rate"), "{e}");
}
