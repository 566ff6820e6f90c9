//! Fuzz targets for every input parser together with its validation: design,
//! material, occupant and apparent-mass parameter files (TOML), measured
//! apparent-mass CSV, PSD CSV and time-history CSV.
//!
//! Each target starts from a valid seed file (the embedded defaults or a
//! small template) and applies a random list of mutations: a number replaced
//! by an extreme or arbitrary value (NaN, ±inf, 1e308, 1e-300, a huge
//! integer, a string, an array, a table), lines deleted, duplicated or
//! swapped, text inserted, the file truncated, raw bytes spliced in — or it
//! feeds raw bytes alone. The property: the parser never panics, and what it
//! accepts lies inside the documented ranges (`docs/inputs.md`), all finite.
//!
//! The targets run with `bolero` on the stable toolchain as ordinary tests
//! (the fuzzer's bytes are decoded into the structured input with
//! `arbitrary`):
//! `cargo test --test fuzz` runs a bounded pass (a few thousand inputs per
//! target); `BOLERO_RANDOM_ITERATIONS=N cargo test --test fuzz -- --nocapture`
//! runs N inputs per target and prints the counts.

use arbitrary::Arbitrary;
use bolero::check;
use cushion::contact::ContactSystem;
use cushion::io::defaults::{
    embedded_library, reference_occupant, EMBEDDED_MATERIALS, REFERENCE_DESIGNS,
    REFERENCE_OCCUPANT_TOML, TABLE1_TOML,
};
use cushion::io::limits::*;
use cushion::io::{
    comfort_csv, design_file, material_file, measured_csv, occupant_file, param_file, InputError,
};
use std::sync::atomic::{AtomicU64, Ordering};

/// Inputs per target in the bounded pass of `cargo test`.
const CI_ITERATIONS: usize = 20_000;

/// A value a mutation writes in place of a number.
#[derive(Debug, Clone, Arbitrary)]
enum Value {
    Float(f64),
    Int(i64),
    Zero,
    NegativeOne,
    Huge,
    Tiny,
    Nan,
    Inf,
    NegInf,
    Big,
    Scaled(u8),
    Text,
    Array(u8),
    EmptyArray,
    Bool,
    InlineTable,
}

impl Value {
    fn render(&self, toml: bool) -> String {
        let f = |v: f64| {
            if v.is_nan() {
                if toml {
                    "nan".to_string()
                } else {
                    "NaN".to_string()
                }
            } else if v.is_infinite() {
                if v > 0.0 {
                    "inf".into()
                } else {
                    "-inf".into()
                }
            } else {
                format!("{v:?}")
            }
        };
        match self {
            Value::Float(v) => f(*v),
            Value::Int(i) => i.to_string(),
            Value::Zero => "0".into(),
            Value::NegativeOne => "-1".into(),
            Value::Huge => "1e308".into(),
            Value::Tiny => "1e-300".into(),
            Value::Nan => f(f64::NAN),
            Value::Inf => f(f64::INFINITY),
            Value::NegInf => f(f64::NEG_INFINITY),
            Value::Big => "4294967296".into(),
            Value::Scaled(k) => format!("{}e{}", 1 + (*k as u32 % 9), (*k as i32 % 40) - 20),
            Value::Text => "\"x\"".into(),
            Value::Array(n) => format!("[{}]", vec!["1"; (*n % 20) as usize].join(", ")),
            Value::EmptyArray => "[]".into(),
            Value::Bool => "true".into(),
            Value::InlineTable => "{ a = 1 }".into(),
        }
    }
}

/// One edit of the seed text.
#[derive(Debug, Clone, Arbitrary)]
enum Mutation {
    Number { at: u16, value: Value },
    DeleteLine(u16),
    DuplicateLine(u16),
    SwapLines(u16, u16),
    Insert { at: u16, text: String },
    Truncate(u16),
    Bytes { at: u16, bytes: Vec<u8> },
}

/// A fuzz input: which seed, and either mutations of it or raw bytes.
#[derive(Debug, Clone, Arbitrary)]
struct Input {
    seed: u8,
    raw: Option<Vec<u8>>,
    mutations: Vec<Mutation>,
}

/// The structured input the fuzzer's bytes encode (raw text when they encode none).
fn input_of(bytes: &[u8]) -> Input {
    Input::arbitrary_take_rest(arbitrary::Unstructured::new(bytes)).unwrap_or_else(|_| Input {
        seed: 0,
        raw: Some(bytes.to_vec()),
        mutations: vec![],
    })
}

/// Byte ranges of the numbers in `text` (a digit, optionally signed, up to the next delimiter).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            || ((b[i] == b'-' || b[i] == b'+') && i + 1 < b.len() && b[i + 1].is_ascii_digit());
        let after_ident =
            i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_' || b[i - 1] == b'-');
        if starts && !after_ident {
            let s = i;
            i += 1;
            while i < b.len()
                && (b[i].is_ascii_alphanumeric() || matches!(b[i], b'.' | b'+' | b'-' | b'_'))
            {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

fn boundary(text: &str, at: usize) -> usize {
    let mut k = at.min(text.len());
    while !text.is_char_boundary(k) {
        k -= 1;
    }
    k
}

/// Applies the input to one of `seeds`; `toml` selects how NaN is spelt.
fn build(input: &Input, seeds: &[String], toml: bool) -> String {
    if let Some(raw) = &input.raw {
        return String::from_utf8_lossy(raw).into_owned();
    }
    let mut text = seeds[input.seed as usize % seeds.len()].clone();
    for m in input.mutations.iter().take(8) {
        match m {
            Mutation::Number { at, value } => {
                let nums = numbers(&text);
                if !nums.is_empty() {
                    let (s, e) = nums[*at as usize % nums.len()];
                    text.replace_range(s..e, &value.render(toml));
                }
            }
            Mutation::DeleteLine(k) | Mutation::DuplicateLine(k) => {
                let mut lines: Vec<&str> = text.lines().collect();
                if !lines.is_empty() {
                    let i = *k as usize % lines.len();
                    if matches!(m, Mutation::DeleteLine(_)) {
                        lines.remove(i);
                    } else {
                        lines.insert(i, lines[i]);
                    }
                }
                text = lines.join("\n");
            }
            Mutation::SwapLines(a, b) => {
                let mut lines: Vec<String> = text.lines().map(String::from).collect();
                if !lines.is_empty() {
                    let n = lines.len();
                    lines.swap(*a as usize % n, *b as usize % n);
                }
                text = lines.join("\n");
            }
            Mutation::Insert { at, text: t } => {
                let k = boundary(&text, *at as usize % (text.len() + 1));
                text.insert_str(k, t);
            }
            Mutation::Truncate(at) => {
                let k = boundary(&text, *at as usize % (text.len() + 1));
                text.truncate(k);
            }
            Mutation::Bytes { at, bytes } => {
                let k = boundary(&text, *at as usize % (text.len() + 1));
                let (a, b) = text.split_at(k);
                text = format!("{a}{}{b}", String::from_utf8_lossy(bytes));
            }
        }
    }
    text
}

/// Every error names its file (the property the messages promise).
fn check_error(e: &InputError, file: &str) {
    assert_eq!(e.file(), file);
    assert!(e.to_string().starts_with(file), "{e}");
    if let InputError::Value { value, reason, .. } = e {
        assert!(!reason.is_empty());
        let _ = value;
    }
}

fn within(x: f64, r: &cushion::io::range::Range) -> bool {
    // Values are stored in SI; allow for the unit conversion's rounding.
    r.contains(x)
        || (x - r.min).abs() <= 1e-9 * r.min.abs().max(1.0)
        || (x - r.max).abs() <= 1e-9 * r.max.abs().max(1.0)
}

static COUNTS: [AtomicU64; 7] = [const { AtomicU64::new(0) }; 7];
static ACCEPTED: [AtomicU64; 7] = [const { AtomicU64::new(0) }; 7];

fn count(target: usize, _name: &str) {
    COUNTS[target].fetch_add(1, Ordering::Relaxed);
}

fn accepted(target: usize) {
    ACCEPTED[target].fetch_add(1, Ordering::Relaxed);
}

fn report(target: usize, name: &str) {
    let (n, a) = (
        COUNTS[target].load(Ordering::Relaxed),
        ACCEPTED[target].load(Ordering::Relaxed),
    );
    println!(
        "fuzz target {name}: {n} executions ({a} accepted, {} refused with an error), 0 panics",
        n - a
    );
}

fn design_seeds() -> Vec<String> {
    REFERENCE_DESIGNS
        .iter()
        .map(|(_, t)| t.to_string())
        .collect()
}

#[test]
fn fuzz_design_file() {
    let seeds = design_seeds();
    let lib = embedded_library();
    let occ = reference_occupant();
    check!()
        .with_iterations(CI_ITERATIONS)
        .for_each(|bytes: &[u8]| {
            let input = &input_of(bytes);
            count(0, "design");
            let text = build(input, &seeds, true);
            match design_file::parse_design(&text, "fuzz-design.toml", Some(&lib)) {
                Ok(d) => {
                    accepted(0);
                    assert!(d.layers.len() <= MAX_LAYERS);
                    for l in &d.layers {
                        assert_eq!(l.thickness_m.len(), 13);
                        assert!(
                            l.thickness_m
                                .iter()
                                .all(|t| within(t * 1e3, &LAYER_THICKNESS_MM)),
                            "{:?}",
                            l.thickness_m
                        );
                        assert!(l.materials.iter().all(|m| lib.get(m).is_some()));
                    }
                    ContactSystem::new(&occ, &d, &lib).expect("a validated design assembles");
                    let back = design_file::parse_design(
                        &design_file::design_to_toml(&d),
                        "rt.toml",
                        Some(&lib),
                    )
                    .expect("round trip");
                    assert_eq!(back.layers.len(), d.layers.len());
                }
                Err(e) => check_error(&e, "fuzz-design.toml"),
            }
        });
    report(0, "design");
}

#[test]
fn fuzz_material_file() {
    let seeds: Vec<String> = EMBEDDED_MATERIALS
        .iter()
        .map(|(_, t)| t.to_string())
        .collect();
    check!()
        .with_iterations(CI_ITERATIONS)
        .for_each(|bytes: &[u8]| {
            let input = &input_of(bytes);
            count(1, "material");
            let text = build(input, &seeds, true);
            match material_file::parse_material(&text, "fuzz-material.toml") {
                Ok(m) => {
                    accepted(1);
                    assert!(
                        within(m.density_kg_m3, &DENSITY_KG_M3)
                            && within(m.viscosity_pa_s, &VISCOSITY_PA_S)
                    );
                    let mut prev = -1.0;
                    for k in 0..=99 {
                        let s = m.law.stress(k as f64 / 100.0);
                        assert!(
                            s.is_finite() && s >= prev - 1e-9,
                            "σ({}) = {s} after {prev}",
                            k as f64 / 100.0
                        );
                        prev = s;
                    }
                }
                Err(e) => check_error(&e, "fuzz-material.toml"),
            }
        });
    report(1, "material");
}

#[test]
fn fuzz_occupant_file() {
    let seeds = vec![REFERENCE_OCCUPANT_TOML.to_string()];
    let lib = embedded_library();
    let designs: Vec<_> = cushion::io::defaults::reference_designs();
    check!()
        .with_iterations(CI_ITERATIONS)
        .for_each(|bytes: &[u8]| {
            let input = &input_of(bytes);
            count(2, "occupant");
            let text = build(input, &seeds, true);
            match occupant_file::parse_occupant(&text, "fuzz-occupant.toml") {
                Ok(o) => {
                    accepted(2);
                    assert!(within(o.seated_mass_kg, &SEATED_MASS_KG));
                    assert!(within(o.tissue_damping_ns_per_m, &TISSUE_DAMPING_NS_PER_M));
                    for c in &o.columns {
                        assert!(
                            within(c.thickness_m * 1e3, &TISSUE_THICKNESS_MM)
                                && within(c.clearance_m * 1e3, &CLEARANCE_MM)
                                && within(c.f0_n, &TISSUE_F0_N)
                        );
                    }
                    for x in [
                        o.m_is1_kg(),
                        o.m_is2_kg(),
                        o.k_isb_n_per_m(),
                        o.c_isb_ns_per_m(),
                        o.weight_n(),
                        o.column_area_m2(),
                    ] {
                        assert!(x.is_finite() && x > 0.0);
                    }
                    if o.n_columns() == 13 {
                        let d = &designs[input.seed as usize % designs.len()];
                        ContactSystem::new(&o, d, &lib).expect("a validated occupant assembles");
                    }
                }
                Err(e) => check_error(&e, "fuzz-occupant.toml"),
            }
        });
    report(2, "occupant");
}

#[test]
fn fuzz_apparent_mass_parameter_file() {
    let one = "[[set]]\nid = \"me\"\naxis = \"z\"\nm1_kg = 40.0\nm2_kg = 8.0\nm3_kg = 5\nkb_n_per_m = 40000.0\ncb_ns_per_m = 1200.0\nkf_n_per_m = 100\ncf_ns_per_m = 10\n";
    let seeds = vec![
        TABLE1_TOML.to_string(),
        one.to_string(),
        format!("replace_defaults = true\n{one}"),
    ];
    check!()
        .with_iterations(CI_ITERATIONS)
        .for_each(|bytes: &[u8]| {
            let input = &input_of(bytes);
            count(3, "apparent-mass parameters");
            let text = build(input, &seeds, true);
            match param_file::parse_param_file(&text, "fuzz-params.toml") {
                Ok(f) => {
                    accepted(3);
                    assert!(!f.sets.is_empty());
                    for s in f.sets.iter() {
                        assert!(within(s.m1_kg, &BODY_MASS_KG) && within(s.m2_kg, &BODY_MASS_KG));
                        assert!(
                            within(s.kb_n_per_m, &BODY_STIFFNESS_N_PER_M)
                                && within(s.cb_ns_per_m, &BODY_DAMPING_NS_PER_M)
                        );
                        let m = s.model();
                        for f_hz in [0.25, 1.0, 5.0, 20.0] {
                            let v = m.apparent_mass(f_hz);
                            assert!(
                                v.re.is_finite() && v.im.is_finite(),
                                "{s:?} at {f_hz} Hz: {v}"
                            );
                        }
                    }
                }
                Err(e) => check_error(&e, "fuzz-params.toml"),
            }
        });
    report(3, "apparent-mass parameters");
}

#[test]
fn fuzz_measured_apparent_mass_csv() {
    let mut seed = String::from("frequency_hz,modulus_kg,phase_deg\n");
    for k in 1..=40 {
        let f = k as f64 * 0.5;
        seed += &format!(
            "{f},{:.3},{:.2}\n",
            50.0 + 30.0 / (1.0 + (f - 5.0).powi(2)),
            -3.0 * f
        );
    }
    let seeds = vec![
        seed,
        "# comment\nf_hz,modulus_kg\n0.5,51.6\n1,52\n2,60\n".to_string(),
    ];
    check!()
        .with_iterations(CI_ITERATIONS)
        .for_each(|bytes: &[u8]| {
            let input = &input_of(bytes);
            count(4, "measured apparent-mass CSV");
            let text = build(input, &seeds, false);
            match measured_csv::parse_measured_csv(&text, "fuzz-measured.csv") {
                Ok(d) => {
                    accepted(4);
                    assert!(d.f_hz.windows(2).all(|w| w[1] > w[0]));
                    assert!(d.f_hz.iter().all(|f| within(*f, &MEASURED_FREQUENCY_HZ)));
                    assert!(d
                        .modulus_kg
                        .iter()
                        .all(|m| within(*m, &MEASURED_MODULUS_KG)));
                }
                Err(e) => check_error(&e, "fuzz-measured.csv"),
            }
        });
    report(4, "measured apparent-mass CSV");
}

#[test]
fn fuzz_psd_csv() {
    let seeds = vec![
        "f_hz,psd_m2s4_per_hz\n0.5,0.01\n1,0.2\n2,0.5\n4,0.3\n8,0.05\n16,0.001\n".to_string(),
        "# user PSD\nf_hz,psd\n1,1\n2,2\n".to_string(),
    ];
    check!()
        .with_iterations(CI_ITERATIONS)
        .for_each(|bytes: &[u8]| {
            let input = &input_of(bytes);
            count(5, "PSD CSV");
            let text = build(input, &seeds, false);
            match comfort_csv::parse_psd(&text, "fuzz-psd.csv") {
                Ok(p) => {
                    accepted(5);
                    assert!(p.f_hz.windows(2).all(|w| w[1] > w[0]));
                    assert!(p
                        .psd_m2s4_per_hz
                        .iter()
                        .all(|g| within(*g, &PSD_M2S4_PER_HZ)));
                    for f in [0.0, 0.7, 3.0, 100.0] {
                        assert!(p.psd(f).is_finite());
                    }
                }
                Err(e) => check_error(&e, "fuzz-psd.csv"),
            }
        });
    report(5, "PSD CSV");
}

#[test]
fn fuzz_time_history_csv() {
    let mut seed = String::from("t_s,accel_ms2\n");
    for k in 0..40 {
        seed += &format!("{},{:.4}\n", k as f64 * 0.0025, (k as f64 * 0.3).sin());
    }
    let seeds = vec![seed];
    check!()
        .with_iterations(CI_ITERATIONS)
        .for_each(|bytes: &[u8]| {
            let input = &input_of(bytes);
            count(6, "time-history CSV");
            let text = build(input, &seeds, false);
            match comfort_csv::parse_time_history(&text, "fuzz-record.csv") {
                Ok(r) => {
                    accepted(6);
                    assert!(within(r.dt_s, &RECORD_INTERVAL_S));
                    assert!(r.accel_ms2.iter().all(|a| within(*a, &RECORD_ACCEL_MS2)));
                }
                Err(e) => check_error(&e, "fuzz-record.csv"),
            }
        });
    report(6, "time-history CSV");
}
