//! Analytic fixtures of the SDIRK2 integrator (`contact::integrator`):
//! a mass dropped onto a linear spring, undamped.
//!
//! The fixture is a one-column stiff-seat system built by hand: the pelvis of
//! mass `m` falls from rest at height `H` above first contact onto its tissue
//! element; the upper body is decoupled (`K_b = C_b = 0`, mass 1e-9 kg) and
//! every damping is zero. The tissue law `F0[(1 − δ/T⁰)^(−r) − 1]` with
//! `T⁰ = 1000 m`, `r = 0.01`, `F0 = k T⁰/r` is the linear spring `k δ` to
//! `δ/(2T⁰) ≈ 5e-6` relative at the centimetre compressions reached.
//!
//! Analytic solution (`y` = pelvis height above first contact, `g` gravity):
//! - free fall: contact closes at `t_c = √(2H/g)` with speed `v_c = √(2gH)`;
//! - in contact, with `ω = √(k/m)`, `y_s = mg/k` and `τ = t − t_c`:
//!   `y(τ) = −y_s + y_s cos ωτ − (v_c/ω) sin ωτ`, the largest compression is
//!   `y_s + √(y_s² + (v_c/ω)²)`, and contact opens at
//!   `τ_o = (2π − 2θ0)/ω`, `θ0 = acos(y_s/√(y_s² + (v_c/ω)²))`;
//! - no damping: energy `½mv² + mgy + ½k min(y, 0)²` is conserved, so the
//!   pelvis rebounds to height `H`.

use cushion::contact::integrator::{SampledInput, Snapshot, Stepper};
use cushion::contact::{Column, ContactSystem, Piece};
use cushion::occupant::{TissueLaw, GRAVITY};
use std::f64::consts::PI;

const M: f64 = 10.0; // kg
const K: f64 = 1e4; // N/m
const H: f64 = 0.1; // m
const GRID_S: f64 = 1e-4; // s

fn drop_system() -> ContactSystem {
    let (t0, r) = (1e3, 0.01);
    let empty = Piece {
        material: 0,
        thickness_m: 1.0,
        mass_kg: 0.0,
        damping_ns_per_m: 0.0,
    };
    ContactSystem {
        name: "drop".into(),
        m_is1_kg: 1e-9,
        m_is2_kg: M,
        k_b_n_per_m: 0.0,
        c_b_ns_per_m: 0.0,
        n_layers: 0,
        columns: vec![Column {
            area_m2: 1e-4,
            clearance_m: 0.0,
            tissue: TissueLaw {
                thickness_m: t0,
                f0_n: K * t0 / r,
                exponent_r: r,
            },
            tissue_damping_ns_per_m: 0.0,
            n_pieces: 0,
            pieces: [empty; 2],
        }],
        materials: vec![],
    }
}

/// Every accepted substep end `(t, y2, v2)` from the drop to `t_end`, and the
/// number of located closings.
fn run(t_end: f64) -> (Vec<(f64, f64, f64)>, usize) {
    let sys = drop_system();
    let samples = [0.0, 0.0];
    let input = SampledInput {
        samples_ms2: &samples,
        dt_s: 1e9,
    };
    let mut stepper = Stepper::new(&sys);
    let mut cur: Snapshot = stepper.snapshot(0.0, &[H, H], &[0.0, 0.0], &input);
    let mut out = vec![(0.0, H, 0.0)];
    let n = (t_end / GRID_S).ceil() as usize;
    for k in 1..=n {
        stepper
            .advance(&mut cur, k as f64 * GRID_S, &input, &mut |_, _, s1| {
                out.push((s1.t_s, s1.y_m[1], s1.v_ms[1]))
            })
            .unwrap();
    }
    (out, stepper.counters.events)
}

struct Analytic {
    t_c: f64,
    v_c: f64,
    omega: f64,
    y_s: f64,
    amp: f64,
    tau_open: f64,
}

fn analytic() -> Analytic {
    let t_c = (2.0 * H / GRAVITY).sqrt();
    let v_c = (2.0 * GRAVITY * H).sqrt();
    let omega = (K / M).sqrt();
    let y_s = M * GRAVITY / K;
    let amp = (y_s * y_s + (v_c / omega).powi(2)).sqrt();
    let theta0 = (y_s / amp).acos();
    Analytic {
        t_c,
        v_c,
        omega,
        y_s,
        amp,
        tau_open: (2.0 * PI - 2.0 * theta0) / omega,
    }
}

/// The instant the contact closes is located to 1e-9 s of `t_c = √(2H/g)`
/// (free fall is integrated exactly by a second-order scheme; the landing
/// tolerance |δ| ≤ 1e-10 m is 7e-11 s at `v_c`).
#[test]
fn contact_closes_at_the_free_fall_instant() {
    let a = analytic();
    let (path, events) = run(a.t_c + 0.01);
    assert_eq!(events, 1, "one located closing");
    let &(t, y, v) = path.iter().find(|p| p.1 <= 1e-10).unwrap();
    assert!(
        (t - a.t_c).abs() < 1e-9,
        "closing at {t} s, analytic {} s",
        a.t_c
    );
    assert!(y.abs() <= 1e-10, "landed at y = {y}");
    assert!(
        (v + a.v_c).abs() < 1e-9 * a.v_c,
        "impact speed {v} vs {}",
        -a.v_c
    );
}

/// In contact the motion follows the undamped spring solution: every
/// substep within 1e-4 of the amplitude, and the largest compression within
/// 1e-4 relative (SDIRK2 with ωh = 3e-3 has a phase error of order (ωh)²
/// per radian, and the spring is linear to 5e-6).
#[test]
fn drop_onto_a_linear_spring_follows_the_analytic_solution() {
    let a = analytic();
    let (path, _) = run(a.t_c + a.tau_open - 1e-3);
    let mut worst = 0.0f64;
    for &(t, y, _) in path.iter().filter(|p| p.0 > a.t_c + 1e-9) {
        let tau = t - a.t_c;
        let exact =
            -a.y_s + a.y_s * (a.omega * tau).cos() - a.v_c / a.omega * (a.omega * tau).sin();
        worst = worst.max((y - exact).abs());
    }
    assert!(
        worst <= 1e-4 * a.amp,
        "largest deviation {worst} m of amplitude {} m",
        a.amp
    );
    let deepest = path.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let exact = a.y_s + a.amp;
    assert!(
        (-deepest - exact).abs() <= 1e-4 * exact,
        "max compression {} vs {exact}",
        -deepest
    );
}

/// Without damping the energy `½mv² + mgy + ½k min(y,0)²` stays within 1e-4
/// of `mgH` over the drop, the bounce and the rebound, and the pelvis
/// climbs back to `H` (the L-stable scheme dissipates only at order (ωh)³
/// per step in contact).
#[test]
fn undamped_drop_conserves_energy_and_rebounds_to_its_height() {
    let a = analytic();
    let t_apex = a.t_c + a.tau_open + a.t_c;
    let (path, events) = run(t_apex + 0.02);
    assert_eq!(events, 1);
    let e0 = M * GRAVITY * H;
    let mut drift = 0.0f64;
    for &(_, y, v) in &path {
        let e = 0.5 * M * v * v + M * GRAVITY * y + 0.5 * K * y.min(0.0).powi(2);
        drift = drift.max((e - e0).abs());
    }
    assert!(drift <= 1e-4 * e0, "energy drift {drift} J of {e0} J");
    let apex = path
        .iter()
        .filter(|p| p.0 > a.t_c + a.tau_open)
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        (apex - H).abs() <= 1e-4 * H,
        "rebound apex {apex} m vs {H} m"
    );
}
