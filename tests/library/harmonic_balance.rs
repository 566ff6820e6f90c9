//! Harmonic balance with continuation against the time integration of the
//! same equations (docs/model.md §2.4 defines the nonlinear response by the latter).

use cushion::contact::harmonic_balance::{hb_curve, HbOptions, HbStatus, StabilityMode};
use cushion::contact::nonlinear::{harmonic_response, HarmonicOptions, HarmonicStart};
use cushion::contact::statics::solve_static;
use cushion::contact::ContactSystem;
use cushion::io::defaults::reference_design;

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
