//! `cushion vibration`: the ISO 2631-1 evaluation of a record against
//! analytic cases, and SEAT from a model-made seat/floor pair against
//! `cushion comfort`.

use crate::util;
use cushion::comfort::record::{
    evaluate, running_rms_linear, weighted, AccelRecord, RecordOptions, SeatAxis,
};
use cushion::comfort::weighting::Weighting;
use cushion::io::record_csv::record_csv;
use rustfft::num_complex::Complex64;
use rustfft::FftPlanner;
use std::f64::consts::PI;

const DT: f64 = 1e-3;

fn sine(f: f64, a: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| a * (2.0 * PI * f * k as f64 * DT).sin())
        .collect()
}

fn z_record(x: Vec<f64>) -> AccelRecord {
    AccelRecord {
        dt_s: DT,
        channels: vec![(SeatAxis::Z, x)],
    }
}

/// Steady sinusoids: a_w = |W(f)| A/√2, VDV = (3 B⁴ T / 8)^¼ with B = |W(f)| A,
/// crest √2, from the analogue (frequency-domain) weighting. The digital
/// filter agrees within 1 % (0.09 dB) from 0.5 to 63 Hz at 1 kHz sampling —
/// far inside ISO 8041-1's tolerances.
#[test]
fn steady_sinusoids_match_the_frequency_domain_weighting() {
    let opts = RecordOptions {
        settle_s: 10.0,
        ..Default::default()
    };
    for (axis, w) in [(SeatAxis::Z, Weighting::Wk), (SeatAxis::X, Weighting::Wd)] {
        for f in [0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 63.0] {
            let a = 1.3;
            let rec = AccelRecord {
                dt_s: DT,
                channels: vec![(axis, sine(f, a, 50_000))],
            };
            let ev = evaluate(&rec, &[axis], None, &opts).unwrap();
            let r = &ev.axes[0];
            let b = w.magnitude(f) * a;
            let aw = b / 2f64.sqrt();
            assert!(
                (r.weighted_rms_ms2 / aw - 1.0).abs() < 0.01,
                "{axis:?} {f} Hz: {} vs {aw}",
                r.weighted_rms_ms2
            );
            let t = ev.duration_s;
            assert!((t - 40.0).abs() < 1e-9);
            let vdv = (3.0 * b.powi(4) * t / 8.0).powf(0.25);
            assert!(
                (r.vdv_ms175 / vdv - 1.0).abs() < 0.01,
                "{f} Hz VDV {} vs {vdv}",
                r.vdv_ms175
            );
            assert!(
                (r.crest_factor - 2f64.sqrt()).abs() < 0.02,
                "{f} Hz crest {}",
                r.crest_factor
            );
            // VDV/(a_w T^¼) of a sine = (3/8)^¼ √2 = 1.1067.
            assert!((r.vdv_ratio - (3.0f64 / 8.0).powf(0.25) * 2f64.sqrt()).abs() < 0.01);
            assert!(r.basic_method_sufficient);
        }
    }
}

/// MTVV of a steady sine. Linear window τ: the windowed mean square is
/// (B²/2)(1 − cos(2ωt0 − ωτ) sin(ωτ)/(ωτ)), so MTVV = (B/√2)(1 + |sin ωτ|/(ωτ))^½.
/// Exponential: the mean square ripples by (B²/2)/√(1 + (2ωτ)²), so
/// MTVV = (B/√2)(1 + 1/√(1 + (2ωτ)²))^½.
#[test]
fn mtvv_of_a_steady_sine_in_closed_form() {
    let opts = RecordOptions {
        settle_s: 10.0,
        ..Default::default()
    };
    for f in [1.0, 1.25, 2.2, 5.0] {
        let rec = z_record(sine(f, 1.0, 50_000));
        let ev = evaluate(&rec, &[SeatAxis::Z], None, &opts).unwrap();
        let r = &ev.axes[0];
        let b = Weighting::Wk.magnitude(f);
        let wt = 2.0 * PI * f * 1.0;
        let lin = b / 2f64.sqrt() * (1.0 + wt.sin().abs() / wt).sqrt();
        let exp = b / 2f64.sqrt() * (1.0 + 1.0 / (1.0 + (2.0 * wt).powi(2)).sqrt()).sqrt();
        assert!(
            (r.mtvv_linear_ms2 / lin - 1.0).abs() < 0.01,
            "{f} Hz lin {} vs {lin}",
            r.mtvv_linear_ms2
        );
        assert!(
            (r.mtvv_exponential_ms2 / exp - 1.0).abs() < 0.01,
            "{f} Hz exp {} vs {exp}",
            r.mtvv_exponential_ms2
        );
    }
}

/// Energy of the weighted response to a transient, in the time domain
/// (digital filter) and by Parseval with the analogue weighting:
/// ∫ a_w² dt = ∫ |W(f)|² |X(f)|² df, X from an FFT of the zero-padded input.
fn parseval_check(x: &[f64], w: Weighting, axis: SeatAxis) -> (f64, f64) {
    let y = weighted(axis, x, DT).unwrap();
    let e_time: f64 = y.iter().map(|v| v * v).sum::<f64>() * DT;
    let n = x.len();
    let mut buf: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    FftPlanner::<f64>::new()
        .plan_fft_forward(n)
        .process(&mut buf);
    let df = 1.0 / (n as f64 * DT);
    let mut e_freq = 0.0;
    for (k, c) in buf.iter().enumerate().take(n / 2 + 1).skip(1) {
        let xk = c.norm_sqr() * DT * DT; // |X(f)|² with X = Σ x e^{-jωt} dt
        let two = if k == n / 2 { 1.0 } else { 2.0 };
        e_freq += two * w.magnitude(k as f64 * df).powi(2) * xk * df;
    }
    (e_time, e_freq)
}

#[test]
fn steps_and_tone_bursts_keep_their_weighted_energy() {
    let n = 60_000;
    // A 2 s rectangular pulse (a step up and a step down) of 1 m/s².
    let pulse: Vec<f64> = (0..n)
        .map(|k| if (5000..7000).contains(&k) { 1.0 } else { 0.0 })
        .collect();
    // Tone bursts: 10 cycles at 4 Hz and 40 cycles at 20 Hz, Hann-free (abrupt edges).
    let burst = |f: f64, cycles: f64| -> Vec<f64> {
        let len = (cycles / f / DT).round() as usize;
        (0..n)
            .map(|k| {
                if (10_000..10_000 + len).contains(&k) {
                    (2.0 * PI * f * (k - 10_000) as f64 * DT).sin()
                } else {
                    0.0
                }
            })
            .collect()
    };
    for (name, x) in [
        ("pulse", pulse),
        ("burst 4 Hz", burst(4.0, 10.0)),
        ("burst 20 Hz", burst(20.0, 40.0)),
    ] {
        for (axis, w) in [(SeatAxis::Z, Weighting::Wk), (SeatAxis::Y, Weighting::Wd)] {
            let (et, ef) = parseval_check(&x, w, axis);
            assert!(
                (et / ef - 1.0).abs() < 0.01,
                "{name} {w:?}: time {et} vs frequency {ef}"
            );
        }
    }
    // A burst shorter than τ: the linear running r.m.s. window can hold at
    // most all of its energy, so τ·MTVV² ≤ ∫a_w², and it holds most of it.
    let x = burst(8.0, 4.0);
    let y = weighted(SeatAxis::Z, &x, DT).unwrap();
    let e: f64 = y.iter().map(|v| v * v).sum::<f64>() * DT;
    let mtvv = running_rms_linear(&y, DT, 1.0)
        .into_iter()
        .fold(0.0, f64::max);
    assert!(
        mtvv * mtvv <= e * (1.0 + 1e-9) && mtvv * mtvv > 0.95 * e,
        "{} vs {e}",
        mtvv * mtvv
    );
    // The burst's crest factor exceeds the basic method's limit of 9? Not
    // this one; a single short shock in a long quiet record does: check the ratios flag it.
    let mut shock = vec![0.0; n];
    for v in shock.iter_mut() {
        *v = 0.0;
    }
    let noise: Vec<f64> = (0..n)
        .map(|k| 0.05 * (2.0 * PI * 6.0 * k as f64 * DT).sin())
        .collect();
    for k in 0..n {
        shock[k] = noise[k]
            + if (30_000..30_050).contains(&k) {
                20.0
            } else {
                0.0
            };
    }
    let ev = evaluate(
        &z_record(shock),
        &[SeatAxis::Z],
        None,
        &RecordOptions::default(),
    )
    .unwrap();
    let r = &ev.axes[0];
    assert!(
        r.crest_factor > 9.0
            && r.mtvv_ratio > 1.5
            && r.vdv_ratio > 1.75
            && !r.basic_method_sufficient,
        "{r:?}"
    );
}

#[test]
fn vector_sum_uses_the_multiplying_factors() {
    let rec = AccelRecord {
        dt_s: DT,
        channels: vec![
            (SeatAxis::X, sine(2.0, 0.5, 30_000)),
            (SeatAxis::Y, sine(3.0, 0.4, 30_000)),
            (SeatAxis::Z, sine(5.0, 1.0, 30_000)),
        ],
    };
    let ev = evaluate(
        &rec,
        &SeatAxis::ALL,
        None,
        &RecordOptions {
            settle_s: 10.0,
            ..Default::default()
        },
    )
    .unwrap();
    let a: Vec<f64> = ev.axes.iter().map(|a| a.weighted_rms_ms2).collect();
    let health = ((1.4 * a[0]).powi(2) + (1.4 * a[1]).powi(2) + a[2].powi(2)).sqrt();
    let comfort = (a[0].powi(2) + a[1].powi(2) + a[2].powi(2)).sqrt();
    assert!((ev.vector_sum_health_ms2 - health).abs() < 1e-12);
    assert!((ev.vector_sum_comfort_ms2 - comfort).abs() < 1e-12);
    assert_eq!(ev.axes[0].weighting, "Wd");
    assert_eq!(ev.axes[2].weighting, "Wk");
}

/// The model makes a seat record from an EM6 floor record (linear response,
/// as `cushion comfort` does); `cushion vibration` on that pair gives the
/// SEAT `cushion comfort` reports in the time domain (same record, same
/// window), and close to its frequency-domain SEAT; H1 follows the model's |H|.
#[test]
fn seat_from_a_model_made_pair_equals_comfort() {
    use cushion::comfort::spectra::{InputSpectrum, Iso7096Class};
    use cushion::comfort::synth::{synthesize, DEFAULT_SAMPLE_RATE_HZ};
    use cushion::comfort::transmissibility::{linear_time_response, seat_transmissibility};
    use cushion::contact::statics::solve_static;
    use cushion::contact::{ContactSystem, LinearModel};
    use cushion::io::defaults::reference_design;

    let design = reference_design("shaped-3mat").unwrap();
    let sys = ContactSystem::new(
        &cushion::io::defaults::reference_occupant(),
        &design,
        &cushion::io::defaults::embedded_library(),
    )
    .unwrap();
    let st = solve_static(&sys).unwrap();
    let lin = LinearModel::new(&sys, &st);
    let dt = 1.0 / DEFAULT_SAMPLE_RATE_HZ;
    let floor = synthesize(
        &InputSpectrum::Class(Iso7096Class::parse("EM6").unwrap()),
        60.0,
        dt,
        cushion::comfort::BAND_HZ,
        1,
    )
    .unwrap();
    let seat = linear_time_response(&lin, &floor, true);
    let dir = tempfile::tempdir().unwrap();
    let fp = dir.path().join("floor.csv");
    let sp = dir.path().join("seat.csv");
    std::fs::write(
        &fp,
        record_csv(&AccelRecord {
            dt_s: dt,
            channels: vec![(SeatAxis::Z, floor.accel_ms2.clone())],
        }),
    )
    .unwrap();
    std::fs::write(
        &sp,
        record_csv(&AccelRecord {
            dt_s: dt,
            channels: vec![(SeatAxis::Z, seat)],
        }),
    )
    .unwrap();

    let o = util::cushion()
        .args([
            "vibration",
            sp.to_str().unwrap(),
            "--floor",
            fp.to_str().unwrap(),
            "--seat-axes",
            "z",
            "--settle",
            "2",
            "--json",
            "-",
        ])
        .args([
            "--plot",
            dir.path().join("plots").to_str().unwrap(),
            "--write-transmissibility",
            dir.path().join("h1.csv").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let seat_vib = v["floor"][0]["seat_percent"].as_f64().unwrap();

    let cj = dir.path().join("comfort.json");
    let o = util::cushion()
        .args([
            "comfort",
            "shaped-3mat",
            "--spectrum",
            "EM6",
            "--json",
            cj.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let c: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&cj).unwrap()).unwrap();
    let seat_td = c["seat_percent_time_domain"].as_f64().unwrap();
    let seat_fd = c["seat_percent_frequency_domain"].as_f64().unwrap();
    assert!(
        (seat_vib / seat_td - 1.0).abs() < 1e-6,
        "vibration {seat_vib} vs comfort time domain {seat_td}"
    );
    assert!(
        (seat_vib / seat_fd - 1.0).abs() < 0.03,
        "vibration {seat_vib} vs comfort frequency domain {seat_fd}"
    );
    // H1 where the coherence is high follows the model's |H| within 5 %.
    let mut checked = 0;
    for p in v["floor"][0]["transmissibility"].as_array().unwrap() {
        let (f, m, coh) = (
            p["f_hz"].as_f64().unwrap(),
            p["modulus"].as_f64().unwrap(),
            p["coherence"].as_f64().unwrap(),
        );
        if (1.0..=20.0).contains(&f) && coh > 0.99 {
            let h = seat_transmissibility(&lin, f).norm();
            assert!((m / h - 1.0).abs() < 0.05, "{f} Hz: H1 {m} vs model {h}");
            checked += 1;
        }
    }
    assert!(checked > 50, "{checked} frequencies checked");
    assert!(
        dir.path().join("plots/transmissibility_z.svg").exists()
            && dir.path().join("plots/weighted_z.svg").exists()
    );

    // The bench-to-model chain: the measured H1 written as CSV and fitted by
    // `cushion calibrate` gives back the library's viscosity (scale 1) within 5 %.
    let h1 = dir.path().join("h1.csv");
    let out = dir.path().join("cal");
    let o = util::cushion()
        .args([
            "calibrate",
            "shaped-3mat",
            "--transmissibility",
            h1.to_str().unwrap(),
            "--min-coherence",
            "0.99",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let cal: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("calibration.json")).unwrap())
            .unwrap();
    let scale = cal["materials"][0]["scale"].as_f64().unwrap();
    assert!((scale - 1.0).abs() < 0.05, "scale {scale}");
}

#[test]
fn bad_records_exit_1_with_file_field_value_and_reason() {
    let dir = tempfile::tempdir().unwrap();
    // Sample k is on line k + 2 (line 1 is the header).
    let lines = |n: usize, dt: f64| -> Vec<String> {
        (0..n)
            .map(|k| format!("{},{}", k as f64 * dt, (k as f64 * 0.1).sin()))
            .collect()
    };
    let join = |v: &[String]| format!("t_s,az_ms2\n{}\n", v.join("\n"));
    let good = join(&lines(400, DT));
    let mut gap = lines(400, DT);
    gap[100] = "0.1015,0.3".into();
    let mut bad = lines(400, DT);
    bad[200] = "0.2,abc".into();
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "gap.csv",
            join(&gap),
            vec!["'t_s'", "line 102", "0.1015", "uniformly spaced"],
        ),
        (
            "nan.csv",
            join(&bad),
            vec!["'az_ms2'", "line 202", "'abc'", "not a number"],
        ),
        (
            "slow.csv",
            join(&lines(400, 0.01)),
            vec!["'t_s'", "100.000 Hz", "200 Hz"],
        ),
        (
            "cols.csv",
            "t_s,bz\n0,1\n".into(),
            vec!["'bz'", "unknown column"],
        ),
        (
            "short.csv",
            "t_s,az_ms2\n0,1\n0.001,2\n".into(),
            vec!["'t_s'", "2 samples", "16"],
        ),
    ];
    for (name, text, want) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let o = util::cushion()
            .args(["vibration", p.to_str().unwrap()])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{name}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(name), "{name}: {err}");
        for w in want {
            assert!(err.contains(w), "{name}: missing '{w}' in {err}");
        }
    }
    let p = dir.path().join("good.csv");
    std::fs::write(&p, &good).unwrap();
    let o = util::cushion()
        .args(["vibration", p.to_str().unwrap(), "--seat-axes", "x"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no ax_ms2 column"));
}
