//! Fuzz targets for every input parser together with its validation: design,
//! material, occupant and apparent-mass parameter files (TOML), measured
//! apparent-mass CSV, PSD CSV and time-history CSV, search spec, guidelines,
//! population, material catalogue (TOML and CSV), compression-test CSV,
//! anthropometric survey CSV, vibration record CSV, transmissibility CSV,
//! and the search checkpoint/shard JSON reader and `--shard I/N` parser.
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
    anthropometry_csv, catalogue, comfort_csv, compression_csv, design_file, guideline_file,
    material_file, measured_csv, occupant_file, param_file, population_file, record_csv,
    search_spec_file, transmissibility_csv, InputError,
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

const TARGETS: usize = 18;
static COUNTS: [AtomicU64; TARGETS] = [const { AtomicU64::new(0) }; TARGETS];
static ACCEPTED: [AtomicU64; TARGETS] = [const { AtomicU64::new(0) }; TARGETS];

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

/// `f(target, text)` over mutations of `seeds` (TOML spelling of NaN when
/// `toml`), counting executions; `f` returns whether the input was accepted.
fn run_target(
    target: usize,
    name: &str,
    seeds: &[String],
    toml: bool,
    f: impl Fn(&str) -> bool + std::panic::RefUnwindSafe,
) {
    check!()
        .with_iterations(CI_ITERATIONS)
        .for_each(|bytes: &[u8]| {
            let input = &input_of(bytes);
            count(target, name);
            let text = build(input, seeds, toml);
            if f(&text) {
                accepted(target);
            }
        });
    report(target, name);
}

/// Every accepted list of a spec is within its limit and has no duplicate.
fn no_duplicates<T: PartialEq>(v: &[T]) -> bool {
    v.iter().enumerate().all(|(i, a)| !v[..i].contains(a))
}

#[test]
fn fuzz_search_spec() {
    let seeds = vec![
        search_spec_file::DEFAULT_SPEC_TOML.to_string(),
        search_spec_file::SMALL_SPEC_TOML.to_string(),
    ];
    let lib = embedded_library();
    run_target(7, "search spec", &seeds, true, |text| {
        let r = search_spec_file::parse_spec(text, "fuzz-spec.toml")
            .and_then(|s| search_spec_file::validate_spec(s, "fuzz-spec.toml", &lib));
        match r {
            Ok(v) => {
                let s = v.into_inner();
                assert!(!s.name.trim().is_empty());
                let sp = &s.space;
                let lens = [
                    sp.geometry.len(),
                    sp.layers.len(),
                    sp.set_sizes.len(),
                    sp.materials.len(),
                    sp.upper_thickness_mm.len(),
                    sp.lower_thickness_mm.len(),
                ];
                for ((field, most), n) in search_spec_file::LIST_LIMITS.iter().zip(lens) {
                    assert!(n <= *most, "{field}: {n}");
                }
                assert!(no_duplicates(&sp.geometry) && no_duplicates(&sp.layers));
                assert!(no_duplicates(&sp.set_sizes) && no_duplicates(&sp.materials));
                assert!(no_duplicates(&sp.upper_thickness_mm));
                assert!(no_duplicates(&sp.lower_thickness_mm));
                assert!(sp
                    .upper_thickness_mm
                    .iter()
                    .chain(&sp.lower_thickness_mm)
                    .all(|t| (1.0..=300.0).contains(t)));
                true
            }
            Err(e) => {
                check_error(&e, "fuzz-spec.toml");
                false
            }
        }
    });
}

#[test]
fn fuzz_guidelines_file() {
    let seeds = vec![include_str!("../designs/guidelines/default.toml").to_string()];
    run_target(
        8,
        "guidelines",
        &seeds,
        true,
        |text| match guideline_file::parse_guidelines(text, "fuzz-guidelines.toml") {
            Ok(g) => {
                for x in &g.guidelines {
                    assert!(x.min.is_none_or(f64::is_finite) && x.max.is_none_or(f64::is_finite));
                }
                true
            }
            Err(e) => {
                check_error(&e, "fuzz-guidelines.toml");
                false
            }
        },
    );
}

#[test]
fn fuzz_population_file() {
    let seeds = vec![include_str!("../designs/occupants/ansur2-percentiles.toml").to_string()];
    let reference = reference_occupant();
    run_target(
        9,
        "population",
        &seeds,
        true,
        |text| match population_file::parse_population(text, "fuzz-population.toml", &reference) {
            Ok(p) => {
                assert!(!p.members.is_empty());
                for m in &p.members {
                    assert!(m.anthropometry.body_mass_kg.is_finite());
                    assert!(m.anthropometry.hip_breadth_mm.is_finite());
                    assert!(
                        within(m.occupant.seated_mass_kg, &SEATED_MASS_KG),
                        "{}",
                        m.label
                    );
                }
                true
            }
            Err(e) => {
                check_error(&e, "fuzz-population.toml");
                false
            }
        },
    );
}

#[test]
fn fuzz_vibration_record_csv() {
    let mut seed = String::from("t_s,ax_ms2,az_ms2\n");
    for k in 0..40 {
        let t = k as f64 * 0.001;
        seed += &format!(
            "{t},{:.4},{:.4}\n",
            (k as f64 * 0.2).cos(),
            (k as f64 * 0.3).sin()
        );
    }
    run_target(
        10,
        "vibration record CSV",
        &[seed],
        false,
        |text| match record_csv::parse_record_csv(text, "fuzz-vibration.csv") {
            Ok(r) => {
                assert!(r.dt_s.is_finite() && r.dt_s > 0.0 && r.len() >= 16);
                for (_, v) in &r.channels {
                    assert!(v.iter().all(|a| within(*a, &RECORD_ACCEL_MS2)));
                }
                true
            }
            Err(e) => {
                check_error(&e, "fuzz-vibration.csv");
                false
            }
        },
    );
}

#[test]
fn fuzz_transmissibility_csv() {
    let seed = "f_hz,modulus,phase_deg,coherence\n1,1.1,-5,0.99\n2,1.5,-20,0.97\n3,1.2,-60,0.95\n4,0.8,-90,0.9\n".to_string();
    run_target(11, "transmissibility CSV", &[seed], false, |text| {
        match transmissibility_csv::parse_transmissibility_csv(text, "fuzz-h.csv", None) {
            Ok(t) => {
                assert!(t.f_hz.len() >= 3 && t.f_hz.windows(2).all(|w| w[1] > w[0]));
                assert!(t.modulus.iter().all(|m| m.is_finite() && *m >= 0.0));
                true
            }
            Err(e) => {
                check_error(&e, "fuzz-h.csv");
                false
            }
        }
    });
}

#[test]
fn fuzz_compression_csv() {
    let seeds = vec![
        "strain,stress_kpa\n0,0\n0.1,2\n0.2,4\n0.3,5\n0.4,5.5\n0.5,6\n0.6,8\n0.7,12\n0.8,30\n"
            .to_string(),
    ];
    run_target(12, "compression CSV", &seeds, false, |text| {
        match compression_csv::parse_compression_csv(text, "fuzz-compression.csv", None) {
            Ok(r) => {
                assert_eq!(r.strain.len(), r.stress_pa.len());
                assert!(r.strain.iter().chain(&r.stress_pa).all(|x| x.is_finite()));
                true
            }
            Err(e) => {
                check_error(&e, "fuzz-compression.csv");
                false
            }
        }
    });
}

#[test]
fn fuzz_anthropometry_csv() {
    let full = include_str!("../designs/occupants/ansur2-seated.csv");
    let seed: String = full.lines().take(40).map(|l| format!("{l}\n")).collect();
    run_target(13, "anthropometry CSV", &[seed], false, |text| {
        match anthropometry_csv::parse_anthropometry_csv(text, "fuzz-survey.csv") {
            Ok(s) => {
                for p in &s.people {
                    assert!(p.body_mass_kg.is_finite() && p.hip_breadth_mm.is_finite());
                }
                true
            }
            Err(e) => {
                check_error(&e, "fuzz-survey.csv");
                false
            }
        }
    });
}

#[test]
fn fuzz_material_catalogue() {
    let toml_seed: String = EMBEDDED_MATERIALS
        .iter()
        .take(2)
        .map(|(_, t)| {
            let (head, law) = t.split_once("[law]").expect("a material file has [law]");
            format!("[[material]]\n{head}[material.law]{law}\n")
        })
        .collect();
    let csv_seed =
        "name,density_kg_m3,viscosity_pa_s,law,a_m_kpa,e_kpa,m,b_kpa,n,strain,stress_kpa\n\
        A,45,1800,analytic,20,160,2,3,2.5,,\n\
        B,50,2000,tabulated,,,,,,0;0.5;0.9,0;5;40\n"
            .to_string();
    run_target(
        14,
        "material catalogue",
        &[toml_seed, csv_seed],
        true,
        |text| {
            let r = if text.starts_with("name,") {
                catalogue::parse_csv_catalogue(text, "fuzz-catalogue")
            } else {
                catalogue::parse_toml_catalogue(text, "fuzz-catalogue")
            };
            match r {
                Ok(ms) => {
                    for m in &ms {
                        assert!(within(m.density_kg_m3, &DENSITY_KG_M3));
                        assert!(m.law.stress(0.5).is_finite());
                    }
                    true
                }
                Err(e) => {
                    // A catalogue error names the file and the entry
                    // (`fuzz-catalogue: material[2] 'A'`).
                    assert!(e.file().starts_with("fuzz-catalogue"), "{e}");
                    assert!(e.to_string().starts_with("fuzz-catalogue"), "{e}");
                    false
                }
            }
        },
    );
}

#[test]
fn fuzz_checkpoint_json() {
    // Sealed (with their SHA-256) as the search writes them, so that
    // mutations reach the parser as well as the checksum.
    let seeds = vec![
        cushion::io::search_folder::sealed::seal("{\"version\": 1, \"families\": [], \"seed\": 7}"),
        cushion::io::search_folder::sealed::seal("{\"version\": 99}"),
        "{\"version\": 99}\n".to_string(),
    ];
    run_target(15, "checkpoint JSON", &seeds, false, |text| {
        let a = cushion::io::search_folder::checkpoint::from_json(text, "fuzz-checkpoint.json");
        let b = cushion::io::search_folder::checkpoint::from_json_without_families(
            text,
            "fuzz-checkpoint.json",
        );
        for e in [
            a.as_ref().err().map(|e| e.to_string()),
            b.as_ref().err().map(|e| e.to_string()),
        ]
        .into_iter()
        .flatten()
        {
            assert!(e.contains("fuzz-checkpoint.json"), "{e}");
        }
        a.is_ok()
    });
}

#[test]
fn fuzz_shard_argument() {
    let seeds = vec!["0/4".to_string(), "3/7".to_string()];
    run_target(
        16,
        "--shard I/N",
        &seeds,
        false,
        |text| match cushion::search::shard::Shard::parse(text) {
            Ok(s) => {
                assert!(s.count >= 1 && s.index < s.count);
                true
            }
            Err(e) => {
                assert!(!e.is_empty());
                false
            }
        },
    );
}

/// One file kind of the command-line pass: the file the binary reads, its
/// seeds, whether it is TOML, and the command that reads it.
struct CliCase {
    file: &'static str,
    seeds: Vec<String>,
    toml: bool,
    args: &'static [&'static str],
}

fn cli_cases() -> Vec<CliCase> {
    let mut th = String::from("t_s,accel_ms2\n");
    let mut rec = String::from("t_s,az_ms2\n");
    for k in 0..400 {
        th += &format!("{},{:.4}\n", k as f64 * 0.0025, (k as f64 * 0.3).sin());
        rec += &format!("{},{:.4}\n", k as f64 * 0.001, (k as f64 * 0.05).sin());
    }
    let survey: String = include_str!("../designs/occupants/ansur2-seated.csv")
        .lines()
        .take(60)
        .map(|l| format!("{l}\n"))
        .collect();
    let am = "frequency_hz,modulus_kg,phase_deg\n1,60,-5\n2,75,-20\n3,90,-45\n4,70,-70\n5,50,-85\n6,40,-90\n8,30,-95\n".to_string();
    vec![
        CliCase { file: "design.toml", seeds: design_seeds(), toml: true, args: &["simulate", "design.toml", "--static"] },
        CliCase { file: "occupant.toml", seeds: vec![REFERENCE_OCCUPANT_TOML.into()], toml: true, args: &["simulate", "stiff", "--occupant", "occupant.toml", "--static"] },
        CliCase { file: "material.toml", seeds: EMBEDDED_MATERIALS.iter().map(|(_, t)| t.to_string()).collect(), toml: true, args: &["materials", "--materials", "material.toml"] },
        CliCase { file: "params.toml", seeds: vec![TABLE1_TOML.into()], toml: true, args: &["apparent-mass", "--params", "params.toml", "--condition", "reference", "--f-step", "1"] },
        CliCase { file: "psd.csv", seeds: vec!["f_hz,psd_m2s4_per_hz\n0.5,0.01\n1,0.2\n2,0.5\n4,0.3\n8,0.05\n16,0.001\n".into()], toml: false, args: &["comfort", "stiff", "--spectrum", "psd.csv"] },
        CliCase { file: "th.csv", seeds: vec![th], toml: false, args: &["comfort", "stiff", "--time-history", "th.csv"] },
        CliCase { file: "rec.csv", seeds: vec![rec], toml: false, args: &["vibration", "rec.csv", "--json", "v.json"] },
        CliCase { file: "am.csv", seeds: vec![am], toml: false, args: &["fit", "--data", "am.csv", "--starts", "1"] },
        CliCase { file: "guidelines.toml", seeds: vec![include_str!("../designs/guidelines/default.toml").into()], toml: true, args: &["check", "stiff", "--guidelines", "guidelines.toml"] },
        CliCase { file: "population.toml", seeds: vec![include_str!("../designs/occupants/ansur2-percentiles.toml").into()], toml: true, args: &["simulate", "stiff", "--population", "population.toml", "--static", "--json", "p.json"] },
        CliCase { file: "survey.csv", seeds: vec![survey], toml: false, args: &["population", "--from", "survey.csv", "--percentiles", "5,50,95", "--out", "pop-out.toml"] },
        CliCase { file: "compression.csv", seeds: vec!["strain,stress_kpa\n0,0\n0.1,2\n0.2,4\n0.3,5\n0.4,5.5\n0.5,6\n0.6,8\n0.7,12\n0.8,30\n".into()], toml: false, args: &["material", "fit", "--data", "compression.csv", "--name", "F", "--density-kg-m3", "40", "--out", "f.toml"] },
    ]
}

/// The command-line mutation pass: mutated files fed to the binary. Every
/// run must end by itself within the timeout with exit code 0, 1 or 2 —
/// never a panic (101), an abort (134) or a crash (139). Not part of
/// `cargo test` (it is long); `CUSHION_CLI_FUZZ_RUNS=N cargo test --release
/// --test fuzz -- --ignored cli_mutation_pass --nocapture` (docs/fuzzing.md).
#[test]
#[ignore = "a long pass over the binary; docs/fuzzing.md gives the command"]
fn cli_mutation_pass() {
    use rand::{Rng, SeedableRng};
    let runs: usize = std::env::var("CUSHION_CLI_FUZZ_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(240);
    let timeout = std::time::Duration::from_secs(60);
    let bin = env!("CARGO_BIN_EXE_cushion");
    let dir = tempfile::tempdir().unwrap();
    let cases = cli_cases();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2003);
    let mut codes = std::collections::BTreeMap::<String, usize>::new();
    let mut bad = Vec::new();
    let mut slowest = (0.0f64, String::new());
    for i in 0..runs {
        let case = &cases[i % cases.len()];
        let len = rng.random_range(0..200);
        let bytes: Vec<u8> = (0..len).map(|_| rng.random()).collect();
        let text = build(&input_of(&bytes), &case.seeds, case.toml);
        std::fs::write(dir.path().join(case.file), &text).unwrap();
        let start = std::time::Instant::now();
        let mut child = std::process::Command::new(bin)
            .args(case.args)
            .current_dir(dir.path())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break Some(s);
            }
            if start.elapsed() > timeout {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        };
        let secs = start.elapsed().as_secs_f64();
        if secs > slowest.0 {
            slowest = (secs, case.file.to_string());
        }
        let mut stderr = String::new();
        if let Some(mut e) = child.stderr.take() {
            use std::io::Read;
            let _ = e.read_to_string(&mut stderr);
        }
        let key = match status {
            None => "timeout".to_string(),
            Some(s) => match s.code() {
                Some(c) => c.to_string(),
                None => "signal".to_string(),
            },
        };
        *codes.entry(format!("{} {key}", case.file)).or_default() += 1;
        let code = status.and_then(|s| s.code());
        // An error may quote a NaN it refused; a success must not print one.
        let ok = matches!(code, Some(0..=2))
            && !stderr.contains("panicked")
            && !(code == Some(0) && stderr.contains("NaN"));
        if !ok {
            let keep = dir.path().join(format!("failure-{i}-{}", case.file));
            std::fs::write(&keep, &text).unwrap();
            bad.push(format!(
                "run {i} {:?} {key}: {stderr}\n--- input ---\n{text}",
                case.args
            ));
        }
    }
    println!(
        "cli mutation pass: {runs} runs, slowest {:.2} s ({})",
        slowest.0, slowest.1
    );
    for (k, n) in &codes {
        println!("  {k}: {n}");
    }
    assert!(
        bad.is_empty(),
        "{} bad runs:\n{}",
        bad.len(),
        bad.join("\n\n")
    );
}
