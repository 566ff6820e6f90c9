//! Times one harmonic-balance curve of a reference cushion over 0.25–20 Hz.
//! Run: `cargo run --release --example hb_timing -- [design] [a m/s²] [repetitions]`;
//! the options `HB_H`, `HB_N`, `HB_DS_MAX`, `HB_DF_MAX` override the defaults.
use cushion::contact::harmonic_balance::{hb_curve, HbOptions, StabilityMode};
use cushion::contact::statics::solve_static;
use cushion::contact::ContactSystem;
use cushion::io::defaults::reference_design;
use std::time::Instant;

fn env<T: std::str::FromStr>(k: &str, d: T) -> T {
    std::env::var(k)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(d)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map(|s| s.as_str()).unwrap_or("shaped-3mat");
    let a: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let reps: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(5);
    let occ = cushion::io::defaults::reference_occupant();
    let lib = cushion::io::defaults::embedded_library();
    let sys = ContactSystem::new(&occ, &reference_design(name).unwrap(), &lib).unwrap();
    let st = solve_static(&sys).unwrap();
    let d = HbOptions::default();
    let o = HbOptions {
        amplitude_ms2: a,
        stability: StabilityMode::Off,
        harmonics: env("HB_H", d.harmonics),
        min_samples: env("HB_N", d.min_samples),
        ds_max: env("HB_DS_MAX", d.ds_max),
        df_max_hz: env("HB_DF_MAX", d.df_max_hz),
        newton_tol_m: env("HB_TOL", d.newton_tol_m),
        min_tangent_cos: env("HB_COS", d.min_tangent_cos),
        ..d
    };
    if std::env::var("HB_TIME").is_ok() {
        let freqs = cushion::contact::linear::frequency_grid(0.25, 20.0, 0.25);
        let ti = cushion::contact::nonlinear::HarmonicOptions::default();
        let t = Instant::now();
        for _ in 0..reps.max(1) {
            cushion::contact::nonlinear::nonlinear_sweep(&sys, &st, &freqs, &ti).unwrap();
        }
        let dt = t.elapsed().as_secs_f64() / reps.max(1) as f64;
        println!(
            "{name} time sweep of {} frequencies: {:.1} ms",
            freqs.len(),
            dt * 1e3
        );
    }
    let mut c = None;
    let t = Instant::now();
    for _ in 0..reps.max(1) {
        c = Some(hb_curve(&sys, &st, 0.25, 20.0, &o).unwrap());
    }
    let dt = t.elapsed().as_secs_f64() / reps.max(1) as f64;
    let c = c.unwrap();
    if std::env::var("HB_POINTS").is_ok() {
        for p in &c.points {
            print!("{:.2}/{} ", p.f_hz, p.newton_iterations);
        }
        println!();
    }
    let it: usize = c.points.iter().map(|p| p.newton_iterations).sum();
    println!(
        "{name} a={a}: {:.1} ms, {} points, H={} N={} check={:?} turning points={} status={:?} resonance={:?} iterations={it}",
        dt * 1e3,
        c.points.len(),
        c.harmonics,
        c.samples,
        c.harmonic_check.changes,
        c.turning_points.len(),
        c.status,
        c.resonance.as_ref().map(|r| (r.f_hz, r.peak_first_harmonic_n))
    );
}
