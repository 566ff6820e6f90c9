//! Harmonic balance with continuation against the time integration of the
//! same equations (docs/model.md §2.4 defines the nonlinear response by the latter).

use cushion::contact::elements::{foam_force, tissue_force};
use cushion::contact::harmonic_balance::{hb_curve, HbOptions, HbStatus, StabilityMode};
use cushion::contact::linear::LinearModel;
use cushion::contact::nonlinear::{harmonic_response, HarmonicOptions, HarmonicStart};
use cushion::contact::statics::{solve_static, StaticSolution};
use cushion::contact::ContactSystem;
use cushion::io::defaults::{reference_design, reference_designs};
use nalgebra::DMatrix;

fn system(name: &str) -> ContactSystem {
    let occ = cushion::io::defaults::reference_occupant();
    let lib = cushion::io::defaults::embedded_library();
    ContactSystem::new(&occ, &reference_design(name).unwrap(), &lib).unwrap()
}

/// On shaped-3mat at 1 m/s², every fourth point of the curve agrees with the
/// steady cycle integrated from rest: first harmonic, max and min of every
/// column within 0.5 % of the peak first harmonic. The curve is complete, the
/// harmonic test passed, and there is no fold.
#[test]
fn curve_agrees_with_time_integration_on_shaped_3mat() {
    let sys = system("shaped-3mat");
    let st = solve_static(&sys).unwrap();
    let o = HbOptions {
        stability: StabilityMode::Off,
        ..Default::default()
    };
    let c = hb_curve(&sys, &st, 0.25, 20.0, &o).unwrap();
    assert_eq!(c.status, HbStatus::Complete);
    assert!(c.harmonic_check.at_resonance.unwrap() <= o.harmonic_tol);
    assert!(c.turning_points.is_empty());
    let peak = c.resonance.as_ref().unwrap().peak_first_harmonic_n;
    let ti = HarmonicOptions {
        start: HarmonicStart::StaticRest,
        ..Default::default()
    };
    for p in c.points.iter().step_by(4) {
        let r = harmonic_response(&sys, &st, p.f_hz, &ti).unwrap();
        for i in 0..sys.n_columns() {
            for (a, b, what) in [
                (
                    p.column_first_harmonic_n[i],
                    r.column_first_harmonic_n[i],
                    "first harmonic",
                ),
                (p.column_max_n[i], r.column_max_n[i], "max"),
                (p.column_min_n[i], r.column_min_n[i], "min"),
            ] {
                assert!(
                    (a - b).abs() <= 5e-3 * peak,
                    "{} Hz column {}: {what} HB {a} vs time integration {b}",
                    p.f_hz,
                    i + 1
                );
            }
        }
    }
    // The located maximum is at least the largest point of the time-integration grid near it.
    let r = c.resonance.unwrap();
    let g = harmonic_response(&sys, &st, (r.f_hz * 4.0).round() / 4.0, &ti).unwrap();
    let gmax = g
        .column_first_harmonic_n
        .iter()
        .cloned()
        .fold(0.0, f64::max);
    assert!(r.peak_first_harmonic_n >= gmax * (1.0 - 5e-3));
}

/// A bad band is an error naming it, never a panic.
#[test]
fn bad_band_is_an_error() {
    let sys = system("stiff");
    let st = solve_static(&sys).unwrap();
    let e = hb_curve(&sys, &st, 5.0, 1.0, &HbOptions::default()).unwrap_err();
    assert!(e.to_string().contains("band"), "{e}");
    let o = HbOptions {
        ds_min: 1.0,
        ..Default::default()
    };
    assert!(hb_curve(&sys, &st, 1.0, 5.0, &o).is_err());
}

/// A continuation that cannot converge (one Newton iteration allowed) ends
/// with a status naming where it stopped, not a panic nor a silent gap.
#[test]
fn failed_continuation_is_a_status() {
    let sys = system("flat-2mat");
    let st = solve_static(&sys).unwrap();
    let o = HbOptions {
        newton_max_iter: 1,
        stability: StabilityMode::Off,
        ..Default::default()
    };
    let c = hb_curve(&sys, &st, 0.25, 20.0, &o).unwrap();
    match c.status {
        HbStatus::Stopped { f_hz, reason } => {
            assert!((0.25..=20.0).contains(&f_hz) && !reason.is_empty());
        }
        HbStatus::Complete => panic!("one Newton iteration cannot follow the curve"),
    }
}

/// Every reference cushion at 1 m/s², and the strip search's three best
/// designs (`tests/data/search-top/`): every third point of the curve on a
/// stable branch (Floquet multipliers per branch) agrees with the steady
/// cycle integrated from rest, first harmonic, max and min of every column
/// within 0.5 % of the peak first harmonic; the curve is complete and its
/// harmonic test passed. Prints the worst deviation per cushion.
#[test]
fn curves_agree_with_time_integration_on_all_reference_cushions() {
    let ti = HarmonicOptions {
        start: HarmonicStart::StaticRest,
        ..Default::default()
    };
    let mut designs = reference_designs();
    assert_eq!(designs.len(), 7);
    let lib = cushion::io::defaults::embedded_library();
    for k in 1..=3 {
        let p = format!(
            "{}/tests/data/search-top/rank-0{k}.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        designs
            .push(cushion::io::design_file::load_design(std::path::Path::new(&p), &lib).unwrap());
    }
    for d in designs {
        let occ = cushion::io::defaults::reference_occupant();
        let lib = cushion::io::defaults::embedded_library();
        let sys = ContactSystem::new(&occ, &d, &lib).unwrap();
        let st = solve_static(&sys).unwrap();
        let o = HbOptions::default();
        let c = hb_curve(&sys, &st, 0.25, 20.0, &o).unwrap();
        assert_eq!(c.status, HbStatus::Complete, "{}", d.name);
        assert!(
            c.harmonic_check.at_resonance.unwrap() <= o.harmonic_tol,
            "{}",
            d.name
        );
        let peak = c.resonance.as_ref().unwrap().peak_first_harmonic_n;
        let mut worst = 0.0f64;
        let mut compared = 0;
        for p in c.points.iter().step_by(3).filter(|p| p.stable) {
            let r = harmonic_response(&sys, &st, p.f_hz, &ti).unwrap();
            assert!(
                r.steady,
                "{} {} Hz: time integration not steady",
                d.name, p.f_hz
            );
            for i in 0..sys.n_columns() {
                for (a, b) in [
                    (p.column_first_harmonic_n[i], r.column_first_harmonic_n[i]),
                    (p.column_max_n[i], r.column_max_n[i]),
                    (p.column_min_n[i], r.column_min_n[i]),
                ] {
                    worst = worst.max((a - b).abs() / peak);
                }
            }
            compared += 1;
        }
        println!(
            "{}: {} points, {} compared, worst deviation {worst:.2e} of the peak, {} turning points",
            d.name,
            c.points.len(),
            compared,
            c.turning_points.len()
        );
        assert!(compared >= 8, "{}: only {compared} stable points", d.name);
        assert!(
            worst <= 5e-3,
            "{}: worst deviation {worst} of the peak",
            d.name
        );
    }
}

/// At a small amplitude (a = 0.01 m/s², the contacts never open) the curve
/// is the linearised response of `contact::linear`: every column's first
/// harmonic over `a` within 1e-4 of the linear peak of `|F̂_i|`.
#[test]
fn small_amplitude_curve_is_the_linearised_response() {
    for name in ["shaped-3mat", "flat-2mat", "stiff"] {
        let sys = system(name);
        let st = solve_static(&sys).unwrap();
        let a = 0.01;
        let o = HbOptions {
            amplitude_ms2: a,
            stability: StabilityMode::Off,
            ..Default::default()
        };
        let c = hb_curve(&sys, &st, 0.25, 20.0, &o).unwrap();
        assert_eq!(c.status, HbStatus::Complete);
        assert!(c.turning_points.is_empty());
        let lin = LinearModel::new(&sys, &st);
        let lin_peak = (1..=800)
            .map(|k| lin.peak_amplitude(0.025 * k as f64))
            .fold(0.0, f64::max);
        let mut worst = 0.0f64;
        for p in &c.points {
            let r = lin.response(p.f_hz);
            for i in 0..sys.n_columns() {
                let d = (p.column_first_harmonic_n[i] / a - r.column_force[i].norm()).abs();
                worst = worst.max(d / lin_peak);
            }
        }
        println!("{name}: worst deviation from the linear response {worst:.2e} of its peak");
        assert!(worst <= 1e-4, "{name}: {worst}");
    }
}

/// The mass, dashpot and stiffness matrices of the system linearised about
/// its static solution (degrees of freedom `[y1, y2, pieces…]`, seat fixed),
/// assembled here from the element tangents, independently of the solvers.
fn linear_matrices(
    sys: &ContactSystem,
    st: &StaticSolution,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let mut mass = vec![sys.m_is1_kg, sys.m_is2_kg];
    let mut springs: Vec<(usize, Option<usize>, f64, f64)> =
        vec![(0, Some(1), sys.k_b_n_per_m, sys.c_b_ns_per_m)];
    for (i, col) in sys.columns.iter().enumerate() {
        let o = mass.len();
        let t = tissue_force(col, st.tissue_compression_m[i], 0.0);
        let n = col.n_pieces;
        let below = |e: usize| if e < n { Some(o + e) } else { None };
        if st.column_forces_n[i] > 0.0 && t.force_n > 0.0 {
            springs.push((1, below(0), t.stiffness_n_per_m, t.damping_ns_per_m));
        }
        for (j, p) in col.pieces().iter().enumerate() {
            mass.push(p.mass_kg);
            let e = foam_force(sys, col, p, st.piece_strain[i][j] * p.thickness_m, 0.0);
            springs.push((o + j, below(j + 1), e.stiffness_n_per_m, e.damping_ns_per_m));
        }
    }
    let n = mass.len();
    let m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(mass));
    let (mut k, mut c) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
    for (u, l, ks, cs) in springs {
        k[(u, u)] += ks;
        c[(u, u)] += cs;
        if let Some(l) = l {
            k[(l, l)] += ks;
            c[(l, l)] += cs;
            k[(u, l)] -= ks;
            k[(l, u)] -= ks;
            c[(u, l)] -= cs;
            c[(l, u)] -= cs;
        }
    }
    (m, c, k)
}

/// Floquet multipliers against the exact ones of a linear oscillator: at a
/// small amplitude the periodic solution is the linear steady state, whose
/// multipliers are `μ = exp(λ T)` with `λ` the eigenvalues of the
/// linearised first-order system, so the largest modulus is
/// `exp(max Re λ · T)` (for a single mode, `exp(−ζ ω_n T)`). Every point's
/// multiplier from one period of time integration agrees with it within 0.1 %
/// (of `ln |μ|`), and every point is stable.
#[test]
fn floquet_multipliers_match_the_linear_oscillator() {
    let sys = system("shaped-3mat");
    let st = solve_static(&sys).unwrap();
    let (m, c, k) = linear_matrices(&sys, &st);
    let n = m.nrows();
    let minv = m.clone().try_inverse().unwrap();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).fill_with_identity();
    a.view_mut((n, 0), (n, n)).copy_from(&(-&minv * &k));
    a.view_mut((n, n), (n, n)).copy_from(&(-&minv * &c));
    let re_max = a
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(re_max < 0.0);
    let o = HbOptions {
        amplitude_ms2: 0.01,
        stability: StabilityMode::EveryPoint,
        max_points: 12,
        ..Default::default()
    };
    let curve = hb_curve(&sys, &st, 1.0, 6.0, &o).unwrap();
    let mut checked = 0;
    for p in &curve.points {
        let Some(mu) = p.floquet_max_multiplier else {
            continue;
        };
        let t = 1.0 / p.f_hz;
        let exact = (re_max * t).exp();
        let rel = (mu.ln() - exact.ln()).abs() / exact.ln().abs();
        println!(
            "{:.3} Hz: |μ| = {mu:.6}, exact {exact:.6} ({rel:.1e})",
            p.f_hz
        );
        assert!(rel <= 1e-3, "{} Hz: |μ| = {mu} vs exact {exact}", p.f_hz);
        assert!(p.stable);
        checked += 1;
    }
    assert!(checked >= 5, "{checked} multipliers");
}
