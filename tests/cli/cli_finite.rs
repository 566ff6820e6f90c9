//! No NaN or infinity in any export, ever (issue 9, item 2). Every command is
//! fed extreme values (the reproductions among them); each run must
//! end with exit 0 or 1, never a panic or an abort, and whatever it wrote
//! must hold finite numbers only: no `NaN`/`inf` cell in a CSV, no `null`
//! in a JSON field that holds a number (the fields that may be `null` are
//! listed in [`NULLABLE`]).

use crate::util;
use crate::util::write;
use serde_json::Value;
use std::path::Path;
use std::time::Duration;

/// JSON fields documented as `null` when they do not apply.
const NULLABLE: &[&str] = &[
    "max_strain_upper",
    "max_strain_lower",
    "seat_percent_frequency_domain",
    "seat_percent_time_domain",
    "vdv_ms175",
    "crest_factor",
    "duration_s",
    "settle_s",
    "seed",
    "tissue_bottoming_out",
    "measured_phase_deg",
    "rms_complex_kg",
    "m3_kg",
    "kf_n_per_m",
    "cf_ns_per_m",
    "flag",
    // A body model without a stationary-footrest ground term.
    "ground",
];

fn check_json(
    v: &Value,
    path: &str,
    parent: Option<&serde_json::Map<String, Value>>,
    key: &str,
    what: &str,
) {
    match v {
        Value::Null => {
            // `resonance_hz` is null only when flagged outside the band.
            let flagged = key == "resonance_hz"
                && parent
                    .is_some_and(|p| p.get("resonance_outside_band") == Some(&Value::Bool(true)));
            assert!(NULLABLE.contains(&key) || flagged, "{what}: null at {path}");
        }
        Value::Number(n) => assert!(
            n.as_f64().is_some_and(f64::is_finite),
            "{what}: {path} = {n}"
        ),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| check_json(x, &format!("{path}[{i}]"), None, key, what)),
        Value::Object(m) => m
            .iter()
            .for_each(|(k, x)| check_json(x, &format!("{path}.{k}"), Some(m), k, what)),
        _ => {}
    }
}

/// No word of `text` is a non-finite number (`NaN`, `inf`, `-inf`,
/// `infinity`, any case): covers CSV cells, TOML values and terminal text.
fn check_words(text: &str, what: &str) {
    for word in text.split(|c: char| c.is_whitespace() || ",\"=[](){};:".contains(c)) {
        let w = word.to_ascii_lowercase();
        let w = w.trim_start_matches(['+', '-']);
        assert!(
            !(w == "nan" || w == "inf" || w == "infinity"),
            "{what}: '{word}' in:\n{}",
            &text[..text.len().min(2000)]
        );
    }
}

/// Runs `args` in `dir`; checks the exit code and every output it names.
fn run(dir: &Path, args: &[&str]) -> Option<i32> {
    let what = format!("{args:?}");
    let out = util::cushion()
        .current_dir(dir)
        .args(args)
        .timeout(Duration::from_secs(300))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let code = out.status.code();
    eprintln!(
        "{what}: exit {code:?}: {}",
        stderr
            .lines()
            .find(|l| l.starts_with("error"))
            .unwrap_or("")
    );
    assert!(
        code == Some(0) || code == Some(1),
        "{what}: exit {code:?}: {stderr}"
    );
    assert!(
        !stderr.contains("panicked") && !stderr.contains("RUST_BACKTRACE"),
        "{what}: {stderr}"
    );
    if code == Some(1) {
        assert!(
            stderr.lines().any(|l| l.starts_with("error: ")),
            "{what}: {stderr}"
        );
    }
    // Terminal text too: a non-finite number is never printed as a result.
    check_words(&stdout, &what);
    let json_out = args.windows(2).any(|w| w[1] == "-" && w[0] == "--json")
        || (args.contains(&"json") && !args.contains(&"-"));
    if code == Some(0) && json_out {
        let v: Value = serde_json::from_str(&stdout)
            .unwrap_or_else(|e| panic!("{what}: stdout is not JSON ({e})"));
        check_json(&v, "", None, "", &what);
    }
    if code == Some(0) {
        for w in args.windows(2) {
            if matches!(
                w[0],
                "--json" | "--csv" | "--write-record" | "--save-params"
            ) && w[1] != "-"
            {
                let text = std::fs::read_to_string(dir.join(w[1]))
                    .unwrap_or_else(|_| panic!("{what}: {} not written", w[1]));
                check_words(&text, &what);
                if w[0] == "--json" {
                    check_json(&serde_json::from_str(&text).unwrap(), "", None, "", &what);
                }
                std::fs::remove_file(dir.join(w[1])).unwrap();
            }
        }
    }
    code
}

fn occupant_text(replace: (&str, &str)) -> String {
    let src = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("designs/occupants/reference.toml"),
    )
    .unwrap();
    src.lines()
        .map(|l| {
            if l.starts_with(replace.0) {
                format!("{} = {}", replace.0, replace.1)
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Issue 9 reproductions of the contact model: a lower layer 1e-300 mm thick
/// gave null linear amplitudes and "resonance 0.25 Hz, peak 0.00"; an
/// occupant with tissue damping 1e308 did the same.
#[test]
fn simulate_with_extreme_inputs() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    write(d, "thin.toml", "name = \"thin\"\ngeometry = \"flat\"\n[[layer]]\nthickness_mm = 40\nmaterial = \"MAT1\"\n[[layer]]\nthickness_mm = 1e-300\nmaterial = \"MAT3\"\n");
    write(d, "thick.toml", "name = \"thick\"\ngeometry = \"flat\"\n[[layer]]\nthickness_mm = 1e9\nmaterial = \"MAT1\"\n");
    write(
        d,
        "damped.toml",
        &occupant_text(("tissue_damping_ns_per_m", "1e308")),
    );
    write(d, "heavy.toml", &occupant_text(("seated_mass_kg", "5000")));
    for design in ["thin.toml", "thick.toml"] {
        run(d, &["simulate", design, "--json", "-"]);
        run(d, &["simulate", design, "--csv", "-"]);
    }
    for occ in ["damped.toml", "heavy.toml"] {
        run(
            d,
            &["simulate", "shaped-3mat", "--occupant", occ, "--json", "-"],
        );
        run(
            d,
            &[
                "simulate",
                "shaped-3mat",
                "--occupant",
                occ,
                "--csv",
                "c.csv",
            ],
        );
    }
    // The smallest and largest frequencies and amplitudes the flags accept.
    run(
        d,
        &[
            "simulate", "stiff", "--f-min", "1e-300", "--f-max", "1e-300", "--json", "-",
        ],
    );
    run(
        d,
        &[
            "simulate", "stiff", "--f-min", "1000", "--f-max", "1000", "--json", "-",
        ],
    );
    run(
        d,
        &[
            "simulate",
            "flat-2mat",
            "--nonlinear",
            "--amplitude",
            "100",
            "--f-min",
            "3",
            "--f-max",
            "3",
            "--json",
            "-",
        ],
    );
    run(
        d,
        &[
            "simulate",
            "flat-2mat",
            "--nonlinear",
            "--amplitude",
            "1e-300",
            "--f-min",
            "3",
            "--f-max",
            "3",
            "--json",
            "-",
        ],
    );
}

/// Issue 9 reproduction: a comfort PSD of 1e300 gave VDV inf.
#[test]
fn comfort_with_extreme_inputs() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    write(d, "huge.csv", "f_hz,psd_m2s4_per_hz\n0.5,1e300\n80,1e300\n");
    write(
        d,
        "tiny.csv",
        "f_hz,psd_m2s4_per_hz\n0.5,1e-300\n80,1e-300\n",
    );
    let rec: String = (0..4000)
        .map(|k| {
            format!(
                "{},{}\n",
                k as f64 / 400.0,
                if k % 2 == 0 { 1e300 } else { -1e300 }
            )
        })
        .collect();
    write(d, "rec.csv", &format!("t_s,accel_ms2\n{rec}"));
    for args in [
        &[
            "comfort",
            "stiff",
            "--spectrum",
            "huge.csv",
            "--duration",
            "10",
            "--settle",
            "1",
            "--json",
            "-",
        ][..],
        &[
            "comfort",
            "stiff",
            "--spectrum",
            "tiny.csv",
            "--duration",
            "10",
            "--settle",
            "1",
            "--json",
            "-",
        ],
        &[
            "comfort",
            "stiff",
            "--time-history",
            "rec.csv",
            "--settle",
            "1",
            "--json",
            "-",
        ],
        &[
            "comfort",
            "shaped-3mat",
            "--time-history",
            "rec.csv",
            "--method",
            "nonlinear",
            "--settle",
            "1",
            "--json",
            "j.json",
        ],
        &[
            "comfort",
            "stiff",
            "--spectrum",
            "huge.csv",
            "--duration",
            "4",
            "--settle",
            "1",
            "--write-record",
            "-",
        ],
    ] {
        run(d, args);
    }
}

/// Issue 9 reproduction: apparent-mass parameters with `kb_n_per_m = 1e308`
/// put NaN in the CSV.
#[test]
fn apparent_mass_and_fit_with_extreme_inputs() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let set = |kb: &str, m1: &str| {
        format!("replace_defaults = true\n[[set]]\nid = \"x\"\naxis = \"z\"\ncondition = \"custom\"\nsetting = \"s\"\nm1_kg = {m1}\nm2_kg = 6.0\nkb_n_per_m = {kb}\ncb_ns_per_m = 100.0\n")
    };
    write(d, "kb.toml", &set("1e308", "45.6"));
    write(d, "m1.toml", &set("45000", "1e308"));
    write(d, "c0.toml", &set("1e-300", "1e-300"));
    for p in ["kb.toml", "m1.toml", "c0.toml"] {
        run(
            d,
            &[
                "apparent-mass",
                "--params",
                p,
                "--condition",
                "x",
                "--format",
                "csv",
            ],
        );
        run(
            d,
            &[
                "apparent-mass",
                "--params",
                p,
                "--condition",
                "x",
                "--format",
                "json",
            ],
        );
    }
    run(
        d,
        &[
            "apparent-mass",
            "--condition",
            "reference",
            "--f-min",
            "1e-300",
            "--f-max",
            "1e-300",
            "--format",
            "json",
        ],
    );
    run(
        d,
        &[
            "apparent-mass",
            "--condition",
            "reference",
            "--f-min",
            "1000",
            "--f-max",
            "1000",
            "--format",
            "csv",
        ],
    );
    let data: String = (1..=80)
        .map(|k| {
            format!(
                "{},{}\n",
                k as f64 * 0.25,
                if k == 40 { 1e300 } else { 50.0 }
            )
        })
        .collect();
    write(d, "big.csv", &format!("frequency_hz,modulus_kg\n{data}"));
    let flat: String = (1..=80)
        .map(|k| format!("{},1e-300\n", k as f64 * 0.25))
        .collect();
    write(d, "flat.csv", &format!("frequency_hz,modulus_kg\n{flat}"));
    for data in ["big.csv", "flat.csv"] {
        run(
            d,
            &["fit", "--data", data, "--starts", "2", "--format", "json"],
        );
        run(
            d,
            &[
                "fit",
                "--data",
                data,
                "--starts",
                "2",
                "--save-params",
                "p.toml",
            ],
        );
    }
    run(
        d,
        &[
            "fit",
            "--data",
            "big.csv",
            "--starts",
            "2",
            "--masses",
            "500,1e-300",
            "--format",
            "json",
        ],
    );
}

/// The remaining commands at the ends of their ranges.
#[test]
fn weighting_spectrum_materials_smooth_with_extreme_inputs() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    for fmt in ["json", "csv", "text"] {
        run(
            d,
            &[
                "weighting",
                "Wk",
                "--f",
                "1e-300,1e-10,1000",
                "--format",
                fmt,
            ],
        );
        run(d, &["weighting", "Wc", "--f", "5e-324", "--format", fmt]);
        run(
            d,
            &[
                "spectrum", "EM6", "--f-min", "0", "--f-max", "1000", "--df", "1", "--format", fmt,
            ],
        );
        run(
            d,
            &[
                "spectrum", "EM1", "--f-min", "0", "--f-max", "1e-300", "--df", "1e-300",
                "--format", fmt,
            ],
        );
    }
    std::fs::create_dir_all(d.join("mats")).unwrap();
    write(d, "mats/X.toml", "name = \"X\"\ndensity_kg_m3 = 1e300\nviscosity_pa_s = 1e300\n[law]\nkind = \"analytic\"\na_m_kpa = 1e300\ne_kpa = 1e300\nm = 2\nb_kpa = 1e300\nn = 2.5\n");
    run(d, &["materials", "--materials", "mats", "--format", "json"]);
    write(d, "thin.toml", "name = \"thin\"\ngeometry = \"flat\"\n[[layer]]\nthickness_mm = 1e-300\nmaterial = \"MAT1\"\n");
    run(
        d,
        &["smooth", "thin.toml", "--max-iterations", "2", "--out", "-"],
    );
    run(
        d,
        &[
            "smooth",
            "shaped-3mat",
            "--max-iterations",
            "1",
            "--lambda",
            "1e6",
            "--out",
            "-",
        ],
    );
}
