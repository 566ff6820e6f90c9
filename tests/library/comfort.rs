//! Comfort measures against independent oracles: ISO 2631-1 Table 3, the
//! weighting formulas evaluated in real arithmetic, Parseval and the sampling
//! statistics of Gaussian records, a rigid seat, and the global Z reference
//! apparent mass of Table 1.

use cushion::comfort::assess::{assess, ComfortInput, ComfortOptions, Method};
use cushion::comfort::measures::{rms, time_domain_measures, Quadrature, WeightedInput};
use cushion::comfort::objective::seat_percent_linear;
use cushion::comfort::spectra::{InputSpectrum, Iso7096Class, TabulatedPsd};
use cushion::comfort::synth::synthesize;
use cushion::comfort::transmissibility::{
    cushion_apparent_mass, linear_time_response, seat_transmissibility, transmissibility_peak,
};
use cushion::comfort::weighting::{DigitalWeighting, Weighting};
use cushion::comfort::welch::welch;
use cushion::comfort::BAND_HZ;
use cushion::contact::statics::{solve_static, StaticSolution};
use cushion::contact::{ContactSystem, LinearModel};
use cushion::io::defaults::reference_design;
use cushion::occupant::Occupant;
use num_complex::Complex64;
use rustfft::FftPlanner;
use std::f64::consts::PI;

fn system(occ: &Occupant, name: &str) -> (ContactSystem, StaticSolution) {
    let lib = cushion::io::defaults::embedded_library();
    let sys = ContactSystem::new(occ, &reference_design(name).unwrap(), &lib).unwrap();
    let st = solve_static(&sys).unwrap();
    (sys, st)
}

fn linear(name: &str) -> LinearModel {
    let (sys, st) = system(&cushion::io::defaults::reference_occupant(), name);
    LinearModel::new(&sys, &st)
}

/// The reference occupant with tissue so stiff (F0 = 10⁷ N) that the pelvis rides on the plate.
fn rigid_tissue_occupant() -> Occupant {
    let mut o = cushion::io::defaults::reference_occupant();
    for c in o.columns.iter_mut() {
        c.f0_n = 1e7;
    }
    o
}

// ---------------------------------------------------------------- weightings

/// ISO 2631-1:1997 Table 3 (factors × 1000) at the nominal one-third-octave
/// frequencies, at which the table is evaluated: (f [Hz], Wk, Wd).
const TABLE3: [(f64, f64, f64); 10] = [
    (0.5, 418.0, 853.0),
    (1.0, 482.0, 1011.0),
    (2.0, 531.0, 890.0),
    (4.0, 967.0, 512.0),
    (5.0, 1039.0, 409.0),
    (6.3, 1054.0, 323.0),
    (8.0, 1036.0, 253.0),
    (16.0, 768.0, 125.0),
    (20.0, 636.0, 100.0),
    (63.0, 186.0, 29.5),
];

#[test]
fn wk_and_wd_match_iso_2631_table_3() {
    for (f, wk, wd) in TABLE3 {
        // Table entries carry three significant digits: within one unit of the last one.
        for (w, v) in [(Weighting::Wk, wk), (Weighting::Wd, wd)] {
            let got = w.magnitude(f) * 1000.0;
            let unit = if v >= 100.0 { 1.0 } else { 0.1 };
            assert!(
                (got - v).abs() <= unit,
                "{} at {f} Hz: {got:.2} vs table {v}",
                w.name()
            );
        }
    }
}

/// `|W|` written out independently in real arithmetic from the ISO 2631-1 Annex A formulas.
fn iso_magnitude(f: f64, f3: f64, f4: f64, q4: f64, step: Option<(f64, f64, f64, f64)>) -> f64 {
    let (f1, f2, q) = (0.4, 100.0, 1.0 / 2f64.sqrt());
    // |quadratic s² + ω_a s/Q + ω_a²| at s = jω, in Hz units (the 2π factors cancel in every ratio).
    let quad = |fa: f64, qa: f64| ((fa * fa - f * f).powi(2) + (f * fa / qa).powi(2)).sqrt();
    let hh = f * f / quad(f1, q);
    let hl = f2 * f2 / quad(f2, q);
    let ht = (1.0 + (f / f3).powi(2)).sqrt() * f4 * f4 / quad(f4, q4);
    let hs = step
        .map(|(f5, q5, f6, q6)| quad(f5, q5) / quad(f6, q6))
        .unwrap_or(1.0);
    hh * hl * ht * hs
}

#[test]
fn weightings_follow_the_iso_formulas() {
    for f in [0.3, 0.5, 1.0, 2.37, 3.35, 5.0, 8.0, 12.5, 31.5, 80.0, 250.0] {
        let cases = [
            (
                Weighting::Wk,
                iso_magnitude(f, 12.5, 12.5, 0.63, Some((2.37, 0.91, 3.35, 0.91))),
            ),
            (Weighting::Wd, iso_magnitude(f, 2.0, 2.0, 0.63, None)),
            (Weighting::Wc, iso_magnitude(f, 8.0, 8.0, 0.63, None)),
        ];
        for (w, expect) in cases {
            assert!(
                (w.magnitude(f) / expect - 1.0).abs() < 1e-12,
                "{} at {f} Hz",
                w.name()
            );
        }
    }
    // Phase: the band-limiting high-pass leads by +90° at f1 = 0.4 Hz and the rest is near 0 there.
    let p = Weighting::Wd.response(0.4).arg().to_degrees();
    assert!(p > 80.0 && p < 95.0, "{p}");
}

#[test]
fn digital_weightings_match_the_analogue_responses() {
    for fs in [400.0, 1000.0] {
        let dt = 1.0 / fs;
        for w in Weighting::ALL {
            let d = DigitalWeighting::new(w, dt).unwrap();
            // Frequency response on the unit circle, 0.5–fs/16 Hz: within 1 % in magnitude and 5° in
            // phase (the pre-warped 100 Hz low-pass lags less than the analogue one near fs/16).
            let mut f = 0.5;
            while f <= fs / 16.0 {
                let (a, g) = (w.response(f), d.response(f));
                assert!(
                    (g.norm() / a.norm() - 1.0).abs() < 0.01,
                    "{} fs {fs} f {f}: {} vs {}",
                    w.name(),
                    g.norm(),
                    a.norm()
                );
                assert!(
                    (g / a).arg().to_degrees().abs() < 5.0,
                    "{} fs {fs} f {f}: phase",
                    w.name()
                );
                f *= 1.25;
            }
            // Time domain: the steady amplitude of a filtered sine is |W| (20 s, last 10 s measured).
            for f in [1.0, 4.0, 16.0] {
                let x: Vec<f64> = (0..(20.0 * fs) as usize)
                    .map(|k| (2.0 * PI * f * k as f64 * dt).sin())
                    .collect();
                let y = d.filter(&x);
                let amp = rms(&y[(10.0 * fs) as usize..]) * 2f64.sqrt();
                assert!(
                    (amp / w.magnitude(f) - 1.0).abs() < 0.01,
                    "{} fs {fs} f {f}: {amp}",
                    w.name()
                );
            }
        }
    }
}

// ---------------------------------------------------------------- spectra and records

#[test]
fn iso_7096_psd_follows_butterworth_formula_and_band_rms() {
    // EM6 at 7.5 Hz by hand: h = (7.5/6.5)^4, l = (7.5/9)^4, G = 0.79 h/(1+h)/(1+l).
    let (h, l) = ((7.5f64 / 6.5).powi(4), (7.5f64 / 9.0).powi(4));
    assert!((Iso7096Class::EM6.psd(7.5) - 0.79 * h / (1.0 + h) / (1.0 + l)).abs() < 1e-12);
    // EM5's first-order low-pass: G(3.5 Hz) = 1.11 · h/(1+h) · 1/2.
    let h = (3.5f64 / 1.5).powi(8);
    assert!((Iso7096Class::EM5.psd(3.5) - 1.11 * h / (1.0 + h) * 0.5).abs() < 1e-12);
    // Band r.m.s. against an independent trapezoid rule on 10⁶ panels.
    for c in Iso7096Class::ALL {
        let (a, b) = c.rms_band_hz();
        let n = 1_000_000;
        let dx = (b - a) / n as f64;
        let trap: f64 = (0..=n)
            .map(|k| c.psd(a + k as f64 * dx) * if k == 0 || k == n { 0.5 } else { 1.0 })
            .sum::<f64>()
            * dx;
        assert!(
            (c.band_rms_ms2() / trap.sqrt() - 1.0).abs() < 1e-6,
            "{}",
            c.name()
        );
    }
}

#[test]
fn synthesised_record_rms_equals_the_psd_integral_within_sampling_error() {
    for (c, seed) in [
        (Iso7096Class::EM6, 3u64),
        (Iso7096Class::EM1, 11),
        (Iso7096Class::EM5, 5),
    ] {
        let spec = InputSpectrum::Class(c);
        let (dur, dt) = (60.0, 1.0 / 400.0);
        let rec = synthesize(&spec, dur, dt, BAND_HZ, seed).unwrap();
        let n = rec.accel_ms2.len();
        let df = 1.0 / (n as f64 * dt);
        // Expected mean square and its sampling std: each line's power is exponential with mean G Δf.
        let lines: Vec<f64> = (1..n / 2)
            .map(|k| k as f64 * df)
            .filter(|f| *f >= BAND_HZ.0 && *f <= BAND_HZ.1)
            .collect();
        let ms: f64 = lines.iter().map(|&f| spec.psd(f) * df).sum();
        let sd: f64 = lines
            .iter()
            .map(|&f| (spec.psd(f) * df).powi(2))
            .sum::<f64>()
            .sqrt();
        // The line sum is the integral of the PSD over the band (Simpson, fine grid).
        let integral = cushion::comfort::spectra::integrate_simpson(
            |f| spec.psd(f),
            BAND_HZ.0,
            BAND_HZ.1,
            200_000,
        );
        assert!(
            (ms / integral - 1.0).abs() < 2e-3,
            "{}: lines {ms} vs ∫ {integral}",
            c.name()
        );
        let got = rms(&rec.accel_ms2).powi(2);
        assert!(
            (got - ms).abs() < 4.0 * sd,
            "{}: ms {got} vs {ms} ± {sd}",
            c.name()
        );
        // The record's own spectrum: Parseval, and no power outside the band.
        let mut y: Vec<Complex64> = rec
            .accel_ms2
            .iter()
            .map(|&a| Complex64::new(a, 0.0))
            .collect();
        FftPlanner::<f64>::new().plan_fft_forward(n).process(&mut y);
        let line_power = |k: usize| 2.0 * y[k].norm_sqr() / (n as f64).powi(2);
        let spec_ms: f64 = (1..n.div_ceil(2)).map(line_power).sum();
        assert!((spec_ms / got - 1.0).abs() < 1e-9);
        let outside: f64 = (1..n.div_ceil(2))
            .filter(|&k| (k as f64 * df) < BAND_HZ.0 || (k as f64 * df) > BAND_HZ.1)
            .map(line_power)
            .sum();
        assert!(outside < 1e-20 * got);
    }
}

#[test]
fn welch_estimate_of_a_long_record_matches_the_target_psd() {
    // 300 s of EM6, Hann segments of 10 s with 50 % overlap: ≈ 59 averages per line.
    let spec = InputSpectrum::Class(Iso7096Class::EM6);
    let dt = 1.0 / 400.0;
    let rec = synthesize(&spec, 300.0, dt, BAND_HZ, 9).unwrap();
    let w = welch(&rec.accel_ms2, None, dt, 4000);
    let df = w.f_hz[1];
    let band = |lo: f64, hi: f64| -> (f64, f64) {
        let est: f64 = w
            .f_hz
            .iter()
            .zip(&w.pxx)
            .filter(|(f, _)| **f >= lo && **f < hi)
            .map(|(_, p)| p * df)
            .sum();
        let tgt: f64 = w
            .f_hz
            .iter()
            .filter(|f| **f >= lo && **f < hi)
            .map(|&f| spec.psd(f) * df)
            .sum();
        (est, tgt)
    };
    let (e, t) = band(2.0, 30.0);
    assert!((e / t - 1.0).abs() < 0.05, "2–30 Hz: {e} vs {t}");
    for lo in [5.0, 6.0, 7.0, 8.0, 9.0, 10.0] {
        let (e, t) = band(lo, lo + 1.0);
        assert!(
            (e / t - 1.0).abs() < 0.2,
            "{lo}–{} Hz: {e} vs {t}",
            lo + 1.0
        );
    }
}

#[test]
fn tabulated_psd_reproduces_a_class() {
    let f: Vec<f64> = (0..=4000).map(|k| 0.4 + k as f64 * 0.02).collect();
    let g: Vec<f64> = f.iter().map(|&f| Iso7096Class::EM6.psd(f)).collect();
    let t = InputSpectrum::Table(TabulatedPsd::new(f, g).unwrap());
    let q = Quadrature::log_simpson(BAND_HZ, 301);
    let lin = linear("shaped-3mat");
    let a = WeightedInput::new(&t, Weighting::Wk, &q)
        .seat_percent(|f| seat_transmissibility(&lin, f))
        .unwrap();
    let b = seat_percent_linear(&lin, "EM6").unwrap();
    assert!((a / b - 1.0).abs() < 1e-3, "{a} vs {b}");
}

// ---------------------------------------------------------------- SEAT

#[test]
fn frequency_quadrature_is_converged() {
    let fine = Quadrature::log_simpson(BAND_HZ, 8001);
    for name in ["stiff", "flat-homogeneous", "shaped-3mat"] {
        let lin = linear(name);
        for c in Iso7096Class::ALL {
            let s_fine = WeightedInput::new(&InputSpectrum::Class(c), Weighting::Wk, &fine)
                .seat_percent(|f| seat_transmissibility(&lin, f))
                .unwrap();
            let s = seat_percent_linear(&lin, c.name()).unwrap();
            assert!(
                (s / s_fine - 1.0).abs() < 1e-4,
                "{name} {}: {s} vs {s_fine}",
                c.name()
            );
        }
    }
}

#[test]
fn rigid_seat_has_seat_100_percent() {
    // Stiff seat (no cushion) and rigid tissue: the pelvis moves with the plate, H ≡ 1.
    let (sys, st) = system(&rigid_tissue_occupant(), "stiff");
    let lin = LinearModel::new(&sys, &st);
    for f in [0.5, 2.0, 5.0, 20.0, 80.0] {
        assert!(
            (seat_transmissibility(&lin, f) - 1.0).norm() < 2e-3,
            "H({f}) = {}",
            seat_transmissibility(&lin, f)
        );
    }
    for c in Iso7096Class::ALL {
        let s = seat_percent_linear(&lin, c.name()).unwrap();
        assert!((s - 100.0).abs() < 0.1, "{}: {s}", c.name());
    }
    // Time domain through the digital weighting too.
    let opts = ComfortOptions {
        duration_s: 20.0,
        ..Default::default()
    };
    let rec = synthesize(
        &InputSpectrum::Class(Iso7096Class::EM6),
        20.0,
        opts.dt_s,
        BAND_HZ,
        2,
    )
    .unwrap();
    let seat = linear_time_response(&lin, &rec, true);
    let td = time_domain_measures(&rec, &seat, Weighting::Wk, 2.0).unwrap();
    assert!((td.seat_percent - 100.0).abs() < 0.2, "{}", td.seat_percent);
}

/// Table 1 Z reference: `M(s) = m2 + m1 (K + sC)/(m1 s² + C s + K)`.
fn z_reference_apparent_mass(f: f64) -> Complex64 {
    let (m1, m2, k, c) = (45.6, 6.0, 45005.3, 1360.0);
    let s = Complex64::new(0.0, 2.0 * PI * f);
    m2 + m1 * (k + s * c) / (m1 * s * s + c * s + k)
}

#[test]
fn stiff_strip_with_rigid_tissue_is_0_3_of_the_z_reference_apparent_mass() {
    let occ = rigid_tissue_occupant();
    // The strip parameters against 0.3 × Table 1 (docs/model.md §2.1): the masses exactly, K exactly
    // (Table 1 K = 45005.3 N/m puts m1 at 5.000 Hz), C to 0.1 % (Table 1 C = 1360 is ζ = 0.4747, the occupant uses 0.475).
    assert!((occ.m_is1_kg() / (0.3 * 45.6) - 1.0).abs() < 1e-12);
    assert!((occ.m_is2_kg() / (0.3 * 6.0) - 1.0).abs() < 1e-12);
    assert!((occ.k_isb_n_per_m() / (0.3 * 45005.3) - 1.0).abs() < 1e-5);
    let c_ratio = occ.c_isb_ns_per_m() / (0.3 * 1360.0);
    assert!((c_ratio - 1.0).abs() < 1e-3, "C_Isb / 0.3 C = {c_ratio}");
    let (sys, st) = system(&occ, "stiff");
    let lin = LinearModel::new(&sys, &st);
    for k in 1..=80 {
        let f = 0.25 * k as f64;
        let m = cushion_apparent_mass(&lin, f);
        let z = 0.3 * z_reference_apparent_mass(f);
        assert!(
            (m - z).norm() / z.norm() < 1.5e-3,
            "{f} Hz: |M| {} vs 0.3 |M_Z| {}",
            m.norm(),
            z.norm()
        );
    }
}

#[test]
fn shaped_3mat_transmits_less_than_the_stiff_seat_for_em6() {
    let (stiff, shaped) = (linear("stiff"), linear("shaped-3mat"));
    let (s0, s1) = (
        seat_percent_linear(&stiff, "EM6").unwrap(),
        seat_percent_linear(&shaped, "EM6").unwrap(),
    );
    // EM6's energy lies at 6.5–9 Hz, well above the cushion's ≈ 2 Hz seat resonance: isolation.
    assert!(s1 < 0.5 * s0, "shaped-3mat {s1} % vs stiff {s0} %");
    let (_, f_stiff) = transmissibility_peak(&stiff, BAND_HZ);
    let (_, f_shaped) = transmissibility_peak(&shaped, BAND_HZ);
    assert!(
        f_shaped < 3.0 && f_stiff > 3.5,
        "peaks at {f_shaped} and {f_stiff} Hz"
    );
    // EM1's energy lies at 1.5–2.5 Hz, on the cushion's resonance: the cushion amplifies.
    let (e0, e1) = (
        seat_percent_linear(&stiff, "EM1").unwrap(),
        seat_percent_linear(&shaped, "EM1").unwrap(),
    );
    assert!(
        e1 > e0 && e1 > 100.0,
        "EM1: shaped-3mat {e1} % vs stiff {e0} %"
    );
}

/// `(σ of ln SEAT²)` for a record whose line powers are exponential with mean `G Δf`:
/// δ ln(N/D) = Σ_k (|WH|²/N − |W|²/D) δP_k (delta method).
fn seat_sampling_sd(spec: &InputSpectrum, lin: &LinearModel, n: usize, dt: f64) -> f64 {
    let df = 1.0 / (n as f64 * dt);
    let lines: Vec<(f64, f64, f64)> = (1..n / 2)
        .map(|k| k as f64 * df)
        .filter(|f| *f >= BAND_HZ.0 && *f <= BAND_HZ.1)
        .map(|f| {
            let w2 = Weighting::Wk.magnitude(f).powi(2);
            (
                spec.psd(f) * df,
                w2 * seat_transmissibility(lin, f).norm_sqr(),
                w2,
            )
        })
        .collect();
    let nn: f64 = lines.iter().map(|(p, a, _)| p * a).sum();
    let dd: f64 = lines.iter().map(|(p, _, b)| p * b).sum();
    lines
        .iter()
        .map(|(p, a, b)| (p * (a / nn - b / dd)).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn linear_time_domain_seat_agrees_with_the_frequency_domain() {
    let (sys, st) = system(&cushion::io::defaults::reference_occupant(), "shaped-3mat");
    let lin = LinearModel::new(&sys, &st);
    for (c, seed) in [
        (Iso7096Class::EM6, 1u64),
        (Iso7096Class::EM1, 2),
        (Iso7096Class::EM8, 3),
    ] {
        let spec = InputSpectrum::Class(c);
        let opts = ComfortOptions {
            method: Method::Linear,
            duration_s: 60.0,
            seed,
            ..Default::default()
        };
        let a = assess(
            &sys,
            &st,
            &ComfortInput::Spectrum(spec.clone()),
            c.name(),
            &opts,
        )
        .unwrap();
        let (f, t) = (
            a.seat_percent_frequency_domain.unwrap(),
            a.seat_percent_time_domain.unwrap(),
        );
        let sd =
            0.5 * seat_sampling_sd(&spec, &lin, (60.0 / opts.dt_s).round() as usize, opts.dt_s);
        eprintln!(
            "{} on shaped-3mat: time {t:.3} % vs frequency {f:.3} % (σ {sd:.4})",
            c.name()
        );
        // 4 σ of sampling, plus 0.5 % for the digital filter and the 2 s settling window.
        assert!(
            (t / f).ln().abs() < 4.0 * sd + 5e-3,
            "{}: time {t} vs frequency {f} (σ {sd})",
            c.name()
        );
        assert!(a.vdv_ms175.unwrap() > 0.0 && a.crest_factor.unwrap() > 2.0);
    }
}

#[test]
fn nonlinear_time_domain_seat_agrees_with_the_frequency_domain_at_small_amplitude() {
    // EM6 scaled to 2 % of its r.m.s. (≈ 0.035 m/s²): far from lift-off, the nonlinear model is linear.
    let (sys, st) = system(&cushion::io::defaults::reference_occupant(), "shaped-3mat");
    let lin = LinearModel::new(&sys, &st);
    let spec = InputSpectrum::Class(Iso7096Class::EM6).scaled_rms(0.02);
    let opts = ComfortOptions {
        method: Method::Nonlinear,
        duration_s: 20.0,
        seed: 4,
        ..Default::default()
    };
    let a = match assess(
        &sys,
        &st,
        &ComfortInput::Spectrum(spec.clone()),
        "EM6×0.02",
        &opts,
    ) {
        Ok(a) => a,
        Err(e) => panic!("nonlinear time history failed: {e}"),
    };
    let (f, t) = (a.seat_percent_frequency_domain.unwrap(), a.seat_percent);
    let sd = 0.5 * seat_sampling_sd(&spec, &lin, (20.0 / opts.dt_s).round() as usize, opts.dt_s);
    assert!(
        (t / f).ln().abs() < 4.0 * sd + 0.01,
        "nonlinear time {t} vs frequency {f} (σ {sd})"
    );
    // And against the linear model driven by the same record (no sampling error at all).
    let lin_opts = ComfortOptions {
        method: Method::Linear,
        ..opts.clone()
    };
    let b = assess(
        &sys,
        &st,
        &ComfortInput::Spectrum(spec),
        "EM6×0.02",
        &lin_opts,
    )
    .unwrap();
    let tl = b.seat_percent_time_domain.unwrap();
    eprintln!("small-amplitude EM6 on shaped-3mat: nonlinear {t:.3} %, linear same record {tl:.3} %, frequency domain {f:.3} % (σ {sd:.4})");
    assert!(
        (t / tl - 1.0).abs() < 0.01,
        "nonlinear {t} vs linear {tl} on the same record"
    );
    assert_eq!(a.tissue_bottoming_out, Some(false));
}
