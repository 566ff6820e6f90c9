//! The search's refined nonlinear resonance: the guided method (harmonic
//! balance chooses where to integrate in time) against the brute force, the
//! time integration at every frequency of every grid.

use cushion::contact::nonlinear::{HarmonicOptions, HarmonicStart};
use cushion::contact::nonlinear_peak::{refined_peak, PeakGrid, PeakMethod, PeakRun};
use cushion::contact::resonance::ResonanceMeasure;
use cushion::contact::statics::solve_static;
use cushion::contact::ContactSystem;
use cushion::cushion::Design;
use cushion::io::defaults::{embedded_library, reference_design, reference_designs};
use cushion::io::design_file::load_design;
use std::path::Path;

const GRID: PeakGrid = PeakGrid {
    f_min_hz: 0.25,
    f_max_hz: 20.0,
    step_hz: 0.25,
    refine_hz: 0.01,
};

fn opts(a: f64) -> HarmonicOptions {
    HarmonicOptions {
        amplitude_ms2: a,
        start: HarmonicStart::LinearSteadyState,
        ..Default::default()
    }
}

fn both(d: &Design, a: f64) -> (PeakRun, PeakRun) {
    let occ = cushion::io::defaults::reference_occupant();
    let lib = embedded_library();
    let sys = ContactSystem::new(&occ, d, &lib).unwrap();
    let st = solve_static(&sys).unwrap();
    let o = opts(a);
    let sweep = refined_peak(
        &sys,
        &st,
        &GRID,
        &o,
        PeakMethod::Sweep,
        ResonanceMeasure::LargestColumn,
    )
    .unwrap();
    let guided = refined_peak(
        &sys,
        &st,
        &GRID,
        &o,
        PeakMethod::Guided,
        ResonanceMeasure::LargestColumn,
    )
    .unwrap();
    (sweep, guided)
}

/// The guided peak is the brute force's: the same resonance frequency, the
/// same peak and per-column first harmonics within twice the steady-state
/// tolerance (1e-4 of the peak each; the two start from different states).
fn assert_same(name: &str, sweep: &PeakRun, guided: &PeakRun) {
    let (s, g) = (&sweep.peak, &guided.peak);
    assert_eq!(sweep.time_runs, 100, "{name}: 80 + 2 × 10 frequencies");
    assert_eq!(
        s.resonance_hz, g.resonance_hz,
        "{name}: resonance {} (sweep) vs {} (guided)",
        s.resonance_hz, g.resonance_hz
    );
    let tol = 2e-4 * s.peak_n_per_ms2;
    assert!(
        (s.peak_n_per_ms2 - g.peak_n_per_ms2).abs() <= tol,
        "{name}: peak {} vs {}",
        s.peak_n_per_ms2,
        g.peak_n_per_ms2
    );
    for (i, (x, y)) in s
        .amplitudes_n_per_ms2
        .iter()
        .zip(&g.amplitudes_n_per_ms2)
        .enumerate()
    {
        assert!((x - y).abs() <= tol, "{name}: column {} {x} vs {y}", i + 1);
    }
    assert_eq!(s.tissue_bottoming_out, g.tissue_bottoming_out, "{name}");
}

/// The seven reference cushions: every one is guided (no fallback), with at
/// most a fifth of the brute force's time integrations.
#[test]
fn guided_peak_equals_the_sweep_on_the_reference_cushions() {
    for d in reference_designs() {
        let name = d.name.as_str();
        let (sweep, guided) = both(&d, 1.0);
        assert_eq!(
            guided.method,
            PeakMethod::Guided,
            "{name}: fell back ({:?})",
            guided.fallback
        );
        assert!(
            guided.time_runs <= 20,
            "{name}: {} time runs",
            guided.time_runs
        );
        assert_same(name, &sweep, &guided);
    }
}

/// The strip search's three best designs (`designs/search-strip.toml`, from
/// `tests/data/search-top/`).
#[test]
fn guided_peak_equals_the_sweep_on_the_strip_searchs_top_designs() {
    let lib = embedded_library();
    for k in 1..=3 {
        let path = format!(
            "{}/tests/data/search-top/rank-0{k}.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        let d = load_design(Path::new(&path), &lib).unwrap();
        let (sweep, guided) = both(&d, 1.0);
        assert_eq!(
            guided.method,
            PeakMethod::Guided,
            "{path}: {:?}",
            guided.fallback
        );
        assert_same(&path, &sweep, &guided);
    }
}

/// Where the harmonic balance cannot guide (at 3 m/s² the continuation on
/// shaped-3mat does not converge, docs/harmonic-balance.md), the guided
/// method falls back to the sweep, says why, and gives the sweep's peak.
#[test]
fn guided_peak_falls_back_to_the_sweep_and_says_why() {
    let (sweep, guided) = both(&reference_design("shaped-3mat").unwrap(), 3.0);
    assert_eq!(guided.method, PeakMethod::Sweep);
    let why = guided.fallback.as_deref().unwrap();
    assert!(why.contains("stopped"), "{why}");
    assert_eq!(guided.peak, sweep.peak);
    assert_eq!(guided.time_runs, sweep.time_runs);
}
