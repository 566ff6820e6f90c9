//! Nonlinear contact dynamics (docs/model.md §2.3–2.4, paper §3.2 and Fig. 6):
//! the SDIRK2 harmonic and sampled-input drivers checked against analytic
//! and independent oracles.
//!
//! Oracles:
//! - the linearised response ([`LinearModel`], a separate frequency-domain
//!   code): at small seat amplitude the nonlinear first harmonics must tend to
//!   `a |F̂_i|`;
//! - momentum balance: over a steady cycle the mean total contact force is the
//!   weight `(M_Is1 + M_Is2) g`; at rest nothing moves;
//! - self-convergence: halving the step changes little, and two different
//!   initial states reach the same steady cycle;
//! - the paper's statements (Fig. 6, §3.2), with the model's values reported
//!   honestly in `docs/validation.md`.
//!
//! Runtime: coarse frequency lists, a few seconds in the test profile.

use cushion::contact::harmonic::{linear_relative_amplitudes, run_harmonic};
use cushion::contact::integrator::Stepper;
use cushion::contact::nonlinear::{
    harmonic_response, nonlinear_sweep, time_history, HarmonicOptions, HarmonicResult,
    HarmonicStart,
};
use cushion::contact::statics::solve_static;
use cushion::contact::{ContactSystem, LinearModel, StaticSolution};
use cushion::io::defaults::reference_design;
use cushion::occupant::GRAVITY;
use std::f64::consts::PI;

fn setup(name: &str) -> (ContactSystem, StaticSolution) {
    let occ = cushion::io::defaults::reference_occupant();
    let lib = cushion::io::defaults::embedded_library();
    let d = reference_design(name).unwrap();
    let sys = ContactSystem::new(&occ, &d, &lib).unwrap();
    let st = solve_static(&sys).unwrap();
    (sys, st)
}

fn peak(v: &[f64]) -> f64 {
    v.iter().cloned().fold(0.0, f64::max)
}

fn opts(a: f64) -> HarmonicOptions {
    HarmonicOptions {
        amplitude_ms2: a,
        ..Default::default()
    }
}

/// The complex seat-relative amplitudes used for the linear warm start give
/// the same column forces as the independent `LinearModel` (absolute coordinates).
#[test]
fn warm_start_amplitudes_reproduce_linear_model() {
    for name in ["stiff", "shaped-3mat", "flat-2mat"] {
        let (sys, st) = setup(name);
        let lin = LinearModel::new(&sys, &st);
        let stepper = Stepper::new(&sys);
        let offsets: Vec<usize> = (0..sys.n_columns()).map(|i| stepper.offset(i)).collect();
        for f in [0.5, 2.0, 4.25, 13.0] {
            let w = 2.0 * PI * f;
            let y = linear_relative_amplitudes(&sys, &st, w, 1.0, &offsets, stepper.n_dof());
            let p = lin.response(f);
            for (i, col) in sys.columns.iter().enumerate() {
                let t =
                    cushion::contact::elements::tissue_force(col, st.tissue_compression_m[i], 0.0);
                let z0 = if st.column_forces_n[i] > 0.0 && t.force_n > 0.0 {
                    num_complex::Complex64::new(t.stiffness_n_per_m, w * t.damping_ns_per_m)
                } else {
                    num_complex::Complex64::new(0.0, 0.0)
                };
                let top = if col.n_pieces > 0 {
                    y[offsets[i]]
                } else {
                    num_complex::Complex64::new(0.0, 0.0)
                };
                let f_hat = z0 * (top - y[1]);
                let err = (f_hat - p.column_force[i]).norm();
                assert!(
                    err <= 1e-9 * (1.0 + p.column_force[i].norm()),
                    "{name} {f} Hz column {}: {err}",
                    i + 1
                );
            }
        }
    }
}

/// At rest (zero seat input) the integrator keeps the static equilibrium.
#[test]
fn zero_input_stays_in_static_equilibrium() {
    for name in ["stiff", "shaped-3mat"] {
        let (sys, st) = setup(name);
        let r = time_history(&sys, &st, &vec![0.0; 201], 0.005).unwrap();
        for (k, (f, a)) in r.total_force_n.iter().zip(&r.pelvis_accel_ms2).enumerate() {
            assert!(
                (f - sys.weight_n()).abs() <= 1e-6 * sys.weight_n(),
                "{name} sample {k}: total {f}"
            );
            assert!(a.abs() <= 1e-6, "{name} sample {k}: pelvis accel {a}");
        }
        let h = harmonic_response(&sys, &st, 3.0, &opts(0.0)).unwrap();
        for i in 0..sys.n_columns() {
            let f0 = st.column_forces_n[i];
            assert!(
                (h.column_max_n[i] - f0).abs() <= 1e-7 * (1.0 + f0),
                "{name} column {} max",
                i + 1
            );
            assert!(
                (h.column_min_n[i] - f0).abs() <= 1e-7 * (1.0 + f0),
                "{name} column {} min",
                i + 1
            );
            assert!(
                h.column_first_harmonic_n[i] <= 1e-7,
                "{name} column {} first harmonic",
                i + 1
            );
        }
    }
}

/// Small amplitude: nonlinear first harmonics → linearised `a |F̂_i|`.
/// Tolerance: 1 % of the largest column amplitude for every column, and 1 %
/// relative for each column carrying ≥ 5 % of the peak static force
/// (measured at a = 0.02 m/s²: ≤ 2e-4 of the peak; at a = 1 m/s² the
/// nonlinear deviation is 2 % (stiff) to 5.5 % (shaped-3mat) of the peak).
fn check_small_amplitude(name: &str, freqs: &[f64]) {
    let (sys, st) = setup(name);
    let lin = LinearModel::new(&sys, &st);
    let a = 0.02;
    let f_peak = peak(&st.column_forces_n);
    for &f in freqs {
        let r = harmonic_response(&sys, &st, f, &opts(a)).unwrap();
        assert!(r.steady, "{name} {f} Hz not steady");
        let mut amp = vec![0.0; sys.n_columns()];
        let lp = lin.amplitudes_into(f, &mut amp) * a;
        for (i, l1) in amp.iter().enumerate() {
            let (h, l) = (r.column_first_harmonic_n[i], l1 * a);
            assert!(
                (h - l).abs() <= 0.01 * lp,
                "{name} {f} Hz column {}: nonlinear {h} vs linear {l}",
                i + 1
            );
            if st.column_forces_n[i] >= 0.05 * f_peak {
                assert!(
                    (h - l).abs() <= 0.01 * l,
                    "{name} {f} Hz column {}: nonlinear {h} vs linear {l}",
                    i + 1
                );
            }
        }
    }
}

#[test]
fn small_amplitude_matches_linearised_stiff_seat() {
    check_small_amplitude("stiff", &[1.0, 4.25, 9.0]);
}

#[test]
fn small_amplitude_matches_linearised_shaped_3mat() {
    check_small_amplitude("shaped-3mat", &[1.0, 2.0, 6.0, 15.0]);
}

/// docs/model.md §2.4 conservation: mean total contact force over a steady cycle
/// equals the weight, to 1e-4 relative (the nonlinear regime, a = 1 m/s²).
#[test]
fn mean_total_force_equals_weight() {
    for (name, freqs) in [
        ("stiff", [1.0, 4.25, 12.0]),
        ("shaped-3mat", [0.5, 2.0, 8.0]),
    ] {
        let (sys, st) = setup(name);
        for f in freqs {
            let r = harmonic_response(&sys, &st, f, &opts(1.0)).unwrap();
            assert!(r.steady, "{name} {f} Hz");
            let w = sys.weight_n();
            assert!(
                (r.total_mean_n - w).abs() <= 1e-4 * w,
                "{name} {f} Hz: mean {} vs weight {w}",
                r.total_mean_n
            );
            let sum: f64 = r.column_mean_n.iter().sum();
            assert!((sum - r.total_mean_n).abs() <= 1e-9 * w);
            for i in 0..sys.n_columns() {
                assert!(r.column_min_n[i] >= 0.0 && r.column_min_n[i] <= r.column_mean_n[i] + 1e-9);
                assert!(r.column_mean_n[i] <= r.column_max_n[i] + 1e-9);
            }
        }
    }
}

/// Halving the time step (128 → 256 grid intervals per period, 2 → 1 ms
/// largest step) changes every column's max, min and first harmonic by less
/// than 1e-3 of the peak first harmonic (measured: ≤ 1.7e-4; the scheme is
/// second order, so the 128-interval error is about 4/3 of that change).
#[test]
fn halving_the_step_changes_results_little() {
    for (name, f) in [
        ("stiff", 4.25),
        ("stiff", 12.0),
        ("shaped-3mat", 2.0),
        ("shaped-3mat", 8.0),
    ] {
        let (sys, st) = setup(name);
        let base = HarmonicOptions {
            steady_rtol: 1e-6,
            ..opts(1.0)
        };
        let fine = HarmonicOptions {
            steps_per_period: 256,
            max_step_s: 1e-3,
            ..base.clone()
        };
        let r1 = harmonic_response(&sys, &st, f, &base).unwrap();
        let r2 = harmonic_response(&sys, &st, f, &fine).unwrap();
        let scale = peak(&r2.column_first_harmonic_n);
        for i in 0..sys.n_columns() {
            for (q, a, b) in [
                ("max", r1.column_max_n[i], r2.column_max_n[i]),
                ("min", r1.column_min_n[i], r2.column_min_n[i]),
                (
                    "first harmonic",
                    r1.column_first_harmonic_n[i],
                    r2.column_first_harmonic_n[i],
                ),
            ] {
                assert!(
                    (a - b).abs() <= 1e-3 * scale,
                    "{name} {f} Hz column {} {q}: {a} vs {b}",
                    i + 1
                );
            }
        }
    }
}

/// The steady cycle does not depend on the initial state: from static rest
/// (docs/model.md §2.4) and from the linearised steady state the cycles agree within
/// the steady-state tolerance.
#[test]
fn steady_cycle_is_independent_of_the_start() {
    for (name, f) in [("stiff", 4.25), ("shaped-3mat", 0.25), ("shaped-3mat", 3.0)] {
        let (sys, st) = setup(name);
        let o = HarmonicOptions {
            steady_rtol: 1e-6,
            ..opts(1.0)
        };
        let r1 = harmonic_response(&sys, &st, f, &o).unwrap();
        let r2 = harmonic_response(
            &sys,
            &st,
            f,
            &HarmonicOptions {
                start: HarmonicStart::LinearSteadyState,
                ..o
            },
        )
        .unwrap();
        assert!(r1.steady && r2.steady);
        let scale = peak(&r1.column_first_harmonic_n);
        for i in 0..sys.n_columns() {
            assert!(
                (r1.column_max_n[i] - r2.column_max_n[i]).abs() <= 1e-5 * scale,
                "{name} {f} Hz column {}",
                i + 1
            );
            assert!(
                (r1.column_first_harmonic_n[i] - r2.column_first_harmonic_n[i]).abs()
                    <= 1e-5 * scale
            );
        }
    }
}

fn sweep(
    name: &str,
    f_min: f64,
    f_max: f64,
    step: f64,
) -> (
    ContactSystem,
    StaticSolution,
    cushion::contact::nonlinear::NonlinearSweep,
) {
    let (sys, st) = setup(name);
    let freqs = cushion::contact::linear::frequency_grid(f_min, f_max, step);
    let s = nonlinear_sweep(&sys, &st, &freqs, &opts(1.0)).unwrap();
    (sys, st, s)
}

/// Paper §3.2: the stiff seat's contact resonance is at 4.25 Hz (docs/model.md §2.4:
/// 4.25–4.5 Hz); its peak force is under the ischial tuberosities (column 6).
#[test]
fn stiff_seat_nonlinear_resonance() {
    let (_, _, s) = sweep("stiff", 3.0, 6.0, 0.25);
    assert!(s.points.iter().all(|p| p.steady));
    let fr = s.resonance_hz.expect("an interior resonance in 3–6 Hz");
    assert!((4.25..=4.5).contains(&fr), "resonance {fr}");
    let at = s.points.iter().find(|p| p.f_hz == fr).unwrap();
    let i_max = (0..13)
        .max_by(|&i, &j| at.column_first_harmonic_n[i].total_cmp(&at.column_first_harmonic_n[j]))
        .unwrap();
    assert_eq!(
        i_max, 5,
        "peak dynamic force under the ischial tuberosity (column 6)"
    );
}

/// Paper §3.2: the composite (shaped-3mat) cushion moves the resonance to
/// about 2 Hz and lowers the peak dynamic force several-fold (paper ≈ 3.5×;
/// asserted ≥ 2.5×, the model gives ≈ 4.9×).
#[test]
fn composite_cushion_lowers_and_moves_resonance() {
    let (_, _, stiff) = sweep("stiff", 3.75, 5.0, 0.25);
    let (_, _, comp) = sweep("shaped-3mat", 1.0, 3.5, 0.25);
    assert!(comp.points.iter().all(|p| p.steady));
    let fc = comp
        .resonance_hz
        .expect("an interior resonance in 1–3.5 Hz");
    assert!((1.75..=2.25).contains(&fc), "composite resonance {fc}");
    let ratio = stiff.peak_first_harmonic_n / comp.peak_first_harmonic_n;
    assert!((2.5..=8.0).contains(&ratio), "peak ratio {ratio}");
}

/// docs/model.md §2.4 local dynamic ratio `(H_i/a)/(F_i/g)` on the stiff seat.
/// Paper: ≈ 1.5 at resonance, below 1 above 8 Hz. Asserted on the ischial
/// columns 6 and 7 that carry 89 % of the load: together in [1.3, 2.0] at
/// resonance (model: 1.79; column 6 alone 2.09, column 7 1.33), and every
/// column carrying ≥ 5 % of the peak static force (columns 5–8) below 1 from
/// 8.25 Hz on (model at 8.25 Hz: 0.70, 0.79, 0.51, 0.92).
#[test]
fn stiff_seat_local_dynamic_ratio() {
    let (sys, st) = setup("stiff");
    let a = 1.0;
    let res: HarmonicResult = harmonic_response(&sys, &st, 4.25, &opts(a)).unwrap();
    let f = &st.column_forces_n;
    let ratio67 = (res.column_first_harmonic_n[5] + res.column_first_harmonic_n[6])
        / a
        / ((f[5] + f[6]) / GRAVITY);
    assert!((1.3..=2.0).contains(&ratio67), "ischial ratio {ratio67}");
    let heavy: Vec<usize> = (0..13).filter(|&i| f[i] >= 0.05 * peak(f)).collect();
    assert_eq!(
        heavy,
        vec![4, 5, 6, 7],
        "columns 5-8 carry at least 5 % of the peak"
    );
    for fr in [8.25, 10.0, 16.0] {
        let r = harmonic_response(&sys, &st, fr, &opts(a)).unwrap();
        for &i in &heavy {
            let ratio = r.column_first_harmonic_n[i] / a / (f[i] / GRAVITY);
            assert!(ratio < 1.0, "{fr} Hz column {}: ratio {ratio}", i + 1);
        }
    }
}

/// A sweep is deterministic and independent of the number of threads.
#[test]
fn sweep_is_deterministic_across_thread_counts() {
    let (sys, st) = setup("shaped-2mat");
    let freqs = [0.75, 2.0, 5.5, 11.0];
    let run = |n: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| nonlinear_sweep(&sys, &st, &freqs, &opts(1.0)).unwrap())
    };
    let (s1, s2) = (run(1), run(2));
    assert_eq!(s1, s2);
    assert_eq!(s1.frequencies_hz, freqs.to_vec());
    for (p, f) in s1.points.iter().zip(freqs) {
        assert_eq!(p.f_hz, f);
    }
}

/// A sampled sinusoid drives the same motion as the linearised response:
/// pelvis acceleration amplitude over the last period vs `a |Ẍ2/Ẍ_s|`
/// (small amplitude, 1 %), and the sampled run agrees with the harmonic
/// driver's steady cycle on the total force's mean (the weight).
#[test]
fn time_history_of_a_sinusoid_matches_linear_response() {
    let (sys, st) = setup("shaped-3mat");
    let lin = LinearModel::new(&sys, &st);
    let (f, a) = (2.0, 0.05);
    let dt = 1.0 / (f * 200.0);
    let n = (6.0 / dt) as usize + 1;
    let acc: Vec<f64> = (0..n)
        .map(|k| a * (2.0 * PI * f * k as f64 * dt).sin())
        .collect();
    let r = time_history(&sys, &st, &acc, dt).unwrap();
    assert_eq!(r.pelvis_accel_ms2.len(), n);
    let last = &r.pelvis_accel_ms2[n - 201..];
    let amp = 0.5
        * (last.iter().cloned().fold(f64::MIN, f64::max)
            - last.iter().cloned().fold(f64::MAX, f64::min));
    let expect = a * lin.response(f).pelvis_accel.norm();
    assert!(
        (amp - expect).abs() <= 0.01 * expect,
        "pelvis amplitude {amp} vs linear {expect}"
    );
    let mean: f64 = r.total_force_n[n - 201..n - 1].iter().sum::<f64>() / 200.0;
    assert!(
        (mean - sys.weight_n()).abs() <= 1e-3 * sys.weight_n(),
        "mean total force {mean}"
    );
    assert!(!r.tissue_bottoming_out);
}

/// Bad input is a clear error; an extreme input gives finite numbers or a
/// clear error, never a panic or NaN.
#[test]
fn bad_input_and_extreme_runs() {
    let (sys, st) = setup("stiff");
    for (f, a) in [
        (0.0, 1.0),
        (-1.0, 1.0),
        (f64::NAN, 1.0),
        (2.0, f64::INFINITY),
        (2.0, -1.0),
    ] {
        let e = harmonic_response(&sys, &st, f, &opts(a))
            .unwrap_err()
            .to_string();
        assert!(e.contains("frequency") || e.contains("amplitude"), "{e}");
        assert_eq!(
            e.matches("nonlinear dynamics").count(),
            1,
            "one prefix: {e}"
        );
    }
    let e = harmonic_response(&sys, &st, 0.0, &opts(1.0))
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "nonlinear dynamics: frequency 0 Hz must be positive and finite"
    );
    let e = nonlinear_sweep(&sys, &st, &[], &opts(1.0))
        .unwrap_err()
        .to_string();
    assert!(e.contains("empty"), "{e}");
    let e = harmonic_response(
        &sys,
        &st,
        2.0,
        &HarmonicOptions {
            steps_per_period: 2,
            ..opts(1.0)
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("steps_per_period"), "{e}");
    assert!(time_history(&sys, &st, &[], 0.01)
        .unwrap_err()
        .to_string()
        .contains("no acceleration samples"));
    assert!(time_history(&sys, &st, &[0.0, 1.0], 0.0)
        .unwrap_err()
        .to_string()
        .contains("dt_s"));
    assert!(time_history(&sys, &st, &[0.0, f64::NAN], 0.01)
        .unwrap_err()
        .to_string()
        .contains("sample 1"));
    // 3 g at 2 Hz: the body leaves the seat (stiff) or the cushion
    // (shaped-3mat) and lands again, with flights that do not repeat from one
    // period to the next. Expected exactly: the run completes (no error), it
    // reports `steady = false` after the 30 periods allowed, every column
    // reaches zero force during the last cycle, and every number is finite.
    let (sys3, st3) = setup("shaped-3mat");
    for (s, t) in [(&sys, &st), (&sys3, &st3)] {
        let (r, diag) = run_harmonic(
            s,
            t,
            2.0,
            &HarmonicOptions {
                max_periods: 30,
                ..opts(30.0)
            },
        )
        .unwrap();
        assert!(
            !r.steady,
            "{}: a 3 g bouncing run must not claim a steady cycle",
            s.name
        );
        assert_eq!(r.periods, 30);
        assert!(
            diag.counters.events > 30,
            "{}: the body lands at least once per period ({} closings)",
            s.name,
            diag.counters.events
        );
        for i in 0..s.n_columns() {
            assert_eq!(
                r.column_min_n[i],
                0.0,
                "{} column {} leaves contact",
                s.name,
                i + 1
            );
            assert!(r.column_max_n[i].is_finite() && r.column_first_harmonic_n[i].is_finite());
        }
        assert!(r.total_mean_n.is_finite());
    }
}

/// Inputs outside what floating point represents (a 1e-300 mm lower layer,
/// a tissue damping of 1e308 N s/m) give an error from the linearised and
/// nonlinear solves, never NaN amplitudes or a made-up resonance.
#[test]
fn extreme_inputs_are_errors_not_nan() {
    let lib = cushion::io::defaults::embedded_library();
    let thin = cushion::cushion::Design::uniform(
        "thin",
        cushion::cushion::Geometry::Flat,
        &[("MAT3", 0.04), ("MAT3", 1e-300)],
        13,
    );
    let mut damped = cushion::io::defaults::reference_occupant();
    damped.tissue_damping_ns_per_m = 1e308;
    for (occ, d) in [
        (cushion::io::defaults::reference_occupant(), thin),
        (damped, reference_design("shaped-3mat").unwrap()),
    ] {
        let sys = ContactSystem::new(&occ, &d, &lib).unwrap();
        let st = cushion::contact::statics::solve_static(&sys).unwrap();
        assert!(st.column_forces_n.iter().all(|f| f.is_finite()));
        let lin = LinearModel::new(&sys, &st);
        let e = lin.sweep(0.25, 20.0, 0.25).unwrap_err().to_string();
        assert!(
            e.starts_with("linearised response: non-finite result"),
            "{e}"
        );
        assert!(lin.contact_resonance(0.25, 20.0, 0.25).is_err());
        match harmonic_response(
            &sys,
            &st,
            2.0,
            &HarmonicOptions {
                max_periods: 5,
                ..opts(1.0)
            },
        ) {
            Err(e) => assert_eq!(
                e.to_string().matches("nonlinear dynamics").count(),
                1,
                "{e}"
            ),
            Ok(r) => panic!("expected an error, got {r:?}"),
        }
    }
}
