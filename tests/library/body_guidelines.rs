//! Design guidelines of the global side (paper §3.1 and §4, docs/model.md §2.5):
//! each test computes the apparent mass of Table 1's rows as printed and
//! checks it against what the paper states. Where Table 1 does not reproduce
//! a statement, the test asserts what the model gives and
//! docs/validation.md records the disagreement.

use cushion::body::{
    curve, fit, peaks, troughs, Axis, BodyError, BodyModel, ConditionSets, FitSpec, FitStatus,
    FrequencyGrid, MeasuredData, Peak,
};
use cushion::io::defaults::conditions;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

fn model(c: &ConditionSets, id: &str, axis: Axis) -> BodyModel {
    c.get(id, axis).unwrap_or_else(|e| panic!("{e}")).model()
}

fn grid() -> FrequencyGrid {
    FrequencyGrid::paper()
}

fn peaks_of(c: &ConditionSets, id: &str, axis: Axis) -> Vec<Peak> {
    peaks(&model(c, id, axis), &grid())
}

// ---------------------------------------------------------------- reference

#[test]
fn z_reference_resonates_near_4_25_hz_with_normalised_modulus_near_1_5() {
    // §4: "resonance frequency at 4.25 Hz and a normalized apparent mass
    // modulus factor of 1.5". Model: 4.24 Hz, 1.43.
    let p = peaks_of(&conditions(), "reference", Axis::Z);
    assert_eq!(p.len(), 1, "{p:?}");
    assert!(
        (p[0].f_hz - 4.25).abs() <= 0.125,
        "resonance {} Hz not within half a 0.25 Hz grid step of 4.25",
        p[0].f_hz
    );
    assert!(
        (p[0].normalized - 1.5).abs() <= 0.1,
        "normalised modulus {}",
        p[0].normalized
    );
    assert!((p[0].modulus_kg / 51.6 - p[0].normalized).abs() < 1e-12);
}

#[test]
fn x_reference_has_two_modes_near_0_7_and_2_hz() {
    // §3.1: two heavily damped modes along X (docs/model.md §1: near 0.7 Hz and 2–2.5 Hz).
    let p = peaks_of(&conditions(), "reference", Axis::X);
    assert_eq!(p.len(), 2, "{p:?}");
    assert!((p[0].f_hz - 0.7).abs() < 0.1, "{p:?}");
    assert!((2.0..=2.5).contains(&p[1].f_hz), "{p:?}");
}

#[test]
fn y_reference_has_two_underdamped_modes_but_one_modulus_peak() {
    // §3.1 says two modes along Y. Table 1's Y reference gives m1 (ζ = 0.35)
    // and m3 (ζ = 0.99): two oscillatory modes, but m3's is so damped that |M|
    // has one local maximum (0.64 Hz) and only a shoulder near 1.8 Hz, where
    // the slope of |M| has a local minimum in magnitude. Recorded as a partial
    // match in docs/validation.md.
    let c = conditions();
    let m = model(&c, "reference", Axis::Y);
    assert_eq!(m.moving.len(), 2);
    let z: Vec<f64> = m.moving.iter().map(|mm| mm.damping_ratio()).collect();
    assert!(
        z.iter().all(|&z| z < 1.0),
        "both modes oscillatory: ζ = {z:?}"
    );
    assert!(
        z[1] > 0.95,
        "the second mode is nearly critically damped: ζ = {z:?}"
    );
    let p = peaks(&m, &grid());
    assert_eq!(p.len(), 1, "{p:?}");
    assert!((p[0].f_hz - 0.7).abs() < 0.1, "{p:?}");
    // Shoulder: |d|M|/df| has an interior local minimum between 1.2 and 3 Hz.
    let slope = |f: f64| (m.modulus_kg(f + 1e-3) - m.modulus_kg(f - 1e-3)) / 2e-3;
    let fs: Vec<f64> = (0..=180).map(|i| 1.2 + 0.01 * i as f64).collect();
    let s: Vec<f64> = fs.iter().map(|&f| slope(f).abs()).collect();
    let shoulders: Vec<f64> = (1..s.len() - 1)
        .filter(|&i| s[i] < s[i - 1] && s[i] <= s[i + 1])
        .map(|i| fs[i])
        .collect();
    assert_eq!(shoulders.len(), 1, "{shoulders:?}");
    assert!((1.5..=2.5).contains(&shoulders[0]), "{shoulders:?}");
}

// ---------------------------------------------------------------- backrest

#[test]
fn backrest_reduces_x_and_y_to_one_mode_at_a_higher_frequency() {
    // §3.1: backrest reduces the number of modes from two to one, with the
    // resonance higher than the first mode without it.
    let c = conditions();
    for axis in [Axis::X, Axis::Y] {
        let with = peaks_of(&c, "backrest", axis);
        let without = peaks_of(&c, "reference", axis);
        assert_eq!(with.len(), 1, "{axis}: {with:?}");
        assert!(
            with[0].f_hz > without[0].f_hz + 0.3,
            "{axis}: {with:?} vs {without:?}"
        );
    }
}

#[test]
fn backrest_peak_modulus_is_higher_in_y_but_slightly_lower_in_x() {
    // §3.1 says the backrest's modulus is higher than the first mode's
    // without it. Table 1 gives that in Y (83.2 vs 68.3 kg) but not in X
    // (76.0 vs 78.1 kg, 2.7 % lower). Recorded as a disagreement.
    let c = conditions();
    let (wy, oy) = (
        peaks_of(&c, "backrest", Axis::Y)[0],
        peaks_of(&c, "reference", Axis::Y)[0],
    );
    assert!(wy.modulus_kg > 1.1 * oy.modulus_kg, "{wy:?} vs {oy:?}");
    let (wx, ox) = (
        peaks_of(&c, "backrest", Axis::X)[0],
        peaks_of(&c, "reference", Axis::X)[0],
    );
    let rel = wx.modulus_kg / ox.modulus_kg - 1.0;
    assert!(
        (-0.05..0.0).contains(&rel),
        "X backrest vs reference first peak: {rel}"
    );
}

#[test]
fn backrest_lowers_the_z_peak_without_moving_the_resonance() {
    // §3.1: "a small decrease in the apparent mass modulus at the resonance
    // frequency without any change to the resonance frequency itself".
    let c = conditions();
    let (w, o) = (
        peaks_of(&c, "backrest", Axis::Z),
        peaks_of(&c, "reference", Axis::Z),
    );
    assert_eq!(w.len(), 1);
    assert!((w[0].f_hz - o[0].f_hz).abs() < 0.1, "{w:?} vs {o:?}");
    assert!(
        w[0].modulus_kg < o[0].modulus_kg && w[0].modulus_kg > 0.85 * o[0].modulus_kg,
        "{w:?} vs {o:?}"
    );
}

// ---------------------------------------------------------------- footrest

const FOOTREST: [&str; 6] = [
    "footrest-0cm",
    "footrest-4cm",
    "footrest-8cm",
    "footrest-12cm",
    "footrest-16cm",
    "footrest-20cm",
];

#[test]
fn footrest_modulus_at_1_hz_halves_from_highest_to_lowest_position() {
    // §3.1: at 1 Hz the highest footrest gives about the static mass, and the
    // lowest about half of that. Model: 53.5 kg (static 51.6) and 24.5 kg.
    let c = conditions();
    let at1: Vec<f64> = FOOTREST
        .iter()
        .map(|id| model(&c, id, Axis::Z).modulus_kg(1.0))
        .collect();
    let top = at1[5];
    let static_mass = model(&c, "footrest-20cm", Axis::Z).static_mass_kg();
    assert!(
        (top / static_mass - 1.0).abs() < 0.05,
        "20 cm: {top} kg vs static {static_mass}"
    );
    let ratio = at1[0] / top;
    assert!(
        (0.4..=0.6).contains(&ratio),
        "0 cm / 20 cm at 1 Hz = {ratio}"
    );
    for w in at1.windows(2) {
        assert!(
            w[0] < w[1],
            "|M(1 Hz)| must rise with footrest height: {at1:?}"
        );
    }
}

#[test]
fn stationary_footrest_gives_a_spurious_minimum_near_or_below_1_hz() {
    // §4: "A local minimum predicted by the model at [0–1 Hz] did not exist in
    // the experimental data". Model: 1.03 Hz (0 cm) down to 0.29 Hz (16 cm);
    // none at 20 cm, which has no ground term. (A 0.01 Hz grid from 0.1 Hz:
    // the 16 cm minimum lies below the paper grid's second point.)
    let c = conditions();
    let fine = FrequencyGrid::new(0.1, 20.0, 0.01).unwrap();
    let mut prev = f64::INFINITY;
    for id in &FOOTREST[..5] {
        let t = troughs(&model(&c, id, Axis::Z), &fine);
        assert_eq!(t.len(), 1, "{id}: {t:?}");
        assert!(t[0].f_hz <= 1.1 && t[0].f_hz < prev, "{id}: {t:?}");
        prev = t[0].f_hz;
    }
    assert!(troughs(&model(&c, "footrest-20cm", Axis::Z), &fine).is_empty());
}

#[test]
fn lower_footrest_raises_the_modulus_slightly_above_resonance() {
    // §3.1: "An inverse effect, however minor in its magnitude, was exhibited
    // at frequencies above the resonance frequency."
    let c = conditions();
    let (lo, hi) = (
        model(&c, "footrest-0cm", Axis::Z),
        model(&c, "footrest-20cm", Axis::Z),
    );
    for f in [6.0, 8.0, 10.0, 15.0, 20.0] {
        let r = lo.modulus_kg(f) / hi.modulus_kg(f);
        assert!(r > 1.0 && r < 1.2, "{f} Hz: ratio {r}");
    }
}

#[test]
fn unsupported_feet_raise_the_modulus_below_7_hz_but_not_above() {
    // §3.1: with the feet hanging freely "a general increase of the apparent
    // mass was seen in all the frequency spectra". Table 1 (m3 = 11.5 kg on
    // K_f, C_f; C_b = 506) gives the increase up to about 7.3 Hz against the
    // 20 cm footrest row, and a lower modulus above it. Partial match.
    let c = conditions();
    let (fu, fr) = (
        model(&c, "feet-unsupported", Axis::Z),
        model(&c, "footrest-20cm", Axis::Z),
    );
    assert!((fu.static_mass_kg() - fr.static_mass_kg() - 11.5).abs() < 1e-9);
    let g = grid();
    let crossing = g
        .frequencies_hz()
        .find(|&f| fu.modulus_kg(f) < fr.modulus_kg(f))
        .expect("a crossing");
    assert!(
        (7.0..=7.5).contains(&crossing),
        "first grid frequency with a lower modulus: {crossing}"
    );
    assert!(g
        .frequencies_hz()
        .filter(|&f| f < 7.0)
        .all(|f| fu.modulus_kg(f) > fr.modulus_kg(f)));
    assert!(peaks(&fu, &g)[0].modulus_kg > 1.4 * peaks(&fr, &g)[0].modulus_kg);
}

// ---------------------------------------------------------------- magnitude

#[test]
fn z_resonance_falls_as_magnitude_rises_at_about_the_same_modulus() {
    // §3.1: resonance shifts to lower frequency as magnitude grows, "while
    // maintaining the same modulus at that point". Model: 5.49, 4.76, 4.24,
    // 3.89 Hz for 0.25, 0.5, 1, 2 m/s²; peaks within 0.1 %.
    let c = conditions();
    let p: Vec<Peak> = [
        "magnitude-0.25",
        "magnitude-0.5",
        "magnitude-1",
        "magnitude-2",
    ]
    .iter()
    .map(|id| {
        let v = peaks_of(&c, id, Axis::Z);
        assert_eq!(v.len(), 1, "{id}: {v:?}");
        v[0]
    })
    .collect();
    for w in p.windows(2) {
        assert!(w[1].f_hz < w[0].f_hz - 0.2, "{p:?}");
        assert!(
            (w[1].modulus_kg / w[0].modulus_kg - 1.0).abs() < 0.01,
            "{p:?}"
        );
    }
}

#[test]
fn x_second_mode_falls_as_magnitude_rises() {
    // §3.1/§4: the stiffness decrease shows in the second mode of X. The m3
    // natural frequency falls 3.5 → 2.5 → 1.5 Hz; the |M| second peak falls
    // from 2.83 Hz (0.5 m/s²) to 2.11 Hz (1 m/s²) and merges into the first
    // mode at 2 m/s².
    let c = conditions();
    let fn3: Vec<f64> = ["magnitude-0.5", "reference", "magnitude-2"]
        .iter()
        .map(|id| model(&c, id, Axis::X).moving[1].natural_frequency_hz())
        .collect();
    assert!(fn3[0] > fn3[1] && fn3[1] > fn3[2], "{fn3:?}");
    let (p05, p1, p2) = (
        peaks_of(&c, "magnitude-0.5", Axis::X),
        peaks_of(&c, "reference", Axis::X),
        peaks_of(&c, "magnitude-2", Axis::X),
    );
    assert_eq!((p05.len(), p1.len(), p2.len()), (2, 2, 1));
    assert!(p05[1].f_hz > p1[1].f_hz + 0.5, "{p05:?} vs {p1:?}");
}

#[test]
fn y_magnitude_rows_with_the_flagged_damping_behave_unlike_the_reference() {
    // The Y rows at 0.5 and 2 m/s² carry the flagged C_f (89886, 13296 N s/m):
    // m3's damping ratio is about 97 and 37, so m3 rides almost rigidly on the
    // seat and the "second peak" lands at 18.4 and 7.0 Hz, far from the
    // reference's 1.8 Hz shoulder. K_f itself falls with magnitude (m3 natural
    // frequency 3.25 → 2.0 → 1.25 Hz) as §3.1 says. Recorded as unresolved.
    let c = conditions();
    let fn3: Vec<f64> = ["magnitude-0.5", "reference", "magnitude-2"]
        .iter()
        .map(|id| model(&c, id, Axis::Y).moving[1].natural_frequency_hz())
        .collect();
    assert!(fn3[0] > fn3[1] && fn3[1] > fn3[2], "{fn3:?}");
    for (id, lo, hi) in [("magnitude-0.5", 15.0, 20.0), ("magnitude-2", 5.0, 9.0)] {
        let m = model(&c, id, Axis::Y);
        assert!(m.moving[1].damping_ratio() > 30.0);
        let p = peaks(&m, &grid());
        assert_eq!(p.len(), 2, "{id}: {p:?}");
        assert!(
            (0.6..0.7).contains(&p[0].f_hz) && (lo..hi).contains(&p[1].f_hz),
            "{id}: {p:?}"
        );
    }
}

// ---------------------------------------------------------------- muscle tension

const MUSCLE: [&str; 5] = [
    "muscle-slouched",
    "muscle-normal",
    "muscle-slightly-erect",
    "muscle-erect",
    "muscle-very-erect",
];

#[test]
fn muscle_tension_raises_resonance_by_about_1_5_hz_and_the_peak() {
    // §3.1/§4: resonance and modulus increase as posture becomes erect; the
    // resonance changes by "only 1.5 Hz" over the range. Model: 4.02 → 5.28 Hz
    // (1.26 Hz), 73.1 → 78.8 kg.
    let c = conditions();
    let p: Vec<Peak> = MUSCLE
        .iter()
        .map(|id| peaks_of(&c, id, Axis::Z)[0])
        .collect();
    for w in p.windows(2) {
        assert!(
            w[1].f_hz > w[0].f_hz && w[1].modulus_kg > w[0].modulus_kg,
            "{p:?}"
        );
    }
    let shift = p[4].f_hz - p[0].f_hz;
    assert!((shift - 1.5).abs() < 0.3, "shift {shift} Hz");
}

#[test]
fn muscle_tension_narrows_the_resonance_as_damping_ratio_falls() {
    // §4: the model "failed to simulate the minor effect of the resonance peak
    // that became wider ... as the damping ratio of the upper body decreased,
    // the resonance region became narrower". Width: the band where
    // |M| ≥ 0.9 |M|_peak, relative to the peak frequency.
    let c = conditions();
    let fine = FrequencyGrid::new(0.25, 20.0, 0.001).unwrap();
    let mut last = (f64::INFINITY, f64::INFINITY);
    for id in MUSCLE {
        let m = model(&c, id, Axis::Z);
        let zeta = m.moving[0].damping_ratio();
        let pts = curve(&m, &fine);
        let pk = peaks(&m, &fine)[0];
        let band: Vec<f64> = pts
            .iter()
            .filter(|p| p.modulus_kg >= 0.9 * pk.modulus_kg)
            .map(|p| p.f_hz)
            .collect();
        let rel_width = (band[band.len() - 1] - band[0]) / pk.f_hz;
        assert!(
            zeta < last.0 && rel_width < last.1,
            "{id}: ζ {zeta}, width {rel_width} after {last:?}"
        );
        last = (zeta, rel_width);
    }
}

// ---------------------------------------------------------------- fitting

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

fn assert_params_within(fitted: &BodyModel, truth: &BodyModel, tol: f64, what: &str) {
    for (f, t) in fitted.moving.iter().zip(&truth.moving) {
        assert!(
            rel(f.stiffness_n_per_m, t.stiffness_n_per_m) < tol,
            "{what}: K {} vs {}",
            f.stiffness_n_per_m,
            t.stiffness_n_per_m
        );
        assert!(
            rel(f.damping_ns_per_m, t.damping_ns_per_m) < tol,
            "{what}: C {} vs {}",
            f.damping_ns_per_m,
            t.damping_ns_per_m
        );
    }
    match (fitted.ground, truth.ground) {
        (Some(f), Some(t)) => {
            assert!(
                rel(f.stiffness_n_per_m, t.stiffness_n_per_m) < tol,
                "{what}: K_g {f:?} vs {t:?}"
            );
            assert!(
                rel(f.damping_ns_per_m, t.damping_ns_per_m) < tol,
                "{what}: C_g {f:?} vs {t:?}"
            );
        }
        (None, None) => {}
        other => panic!("{what}: ground term mismatch {other:?}"),
    }
}

fn spec_for(truth: &BodyModel) -> FitSpec {
    let mut s = FitSpec::new(
        truth.rigid_mass_kg,
        truth.moving.iter().map(|m| m.mass_kg).collect(),
    );
    s.ground = truth.ground.is_some();
    s
}

#[test]
fn fit_recovers_table1_parameters_from_clean_synthetic_data_within_1_percent() {
    // One moving mass (Z reference), two equal moving masses (X reference),
    // two unequal (feet unsupported), one plus the ground term (footrest 4 cm).
    let c = conditions();
    for (id, axis) in [
        ("reference", Axis::Z),
        ("reference", Axis::X),
        ("feet-unsupported", Axis::Z),
        ("footrest-4cm", Axis::Z),
        ("muscle-very-erect", Axis::Z),
    ] {
        let truth = model(&c, id, axis);
        let data = MeasuredData::from_model(&truth, &grid());
        for with_phase in [false, true] {
            let mut spec = spec_for(&truth);
            spec.with_phase = with_phase;
            let r = fit(&data, &spec).unwrap();
            let what = format!("{id} {axis} phase={with_phase}");
            assert_eq!(r.status, FitStatus::Converged, "{what}");
            assert_params_within(&r.model, &truth, 0.01, &what);
            assert!(r.rms_modulus_kg < 1e-3, "{what}: rms {}", r.rms_modulus_kg);
            assert_eq!(r.points.len(), 80);
        }
    }
}

/// Relative standard errors of the parameters `[K_1, C_1, (K_2, C_2), (K_g, C_g)]`
/// of `truth` for modulus data with additive noise `sigma` [kg] on `grid`:
/// `sqrt(diag(σ² (JᵀJ)⁻¹))` with `J = ∂|M|/∂ln p` by central differences of
/// the model itself (independent of the fitting code).
fn relative_std_errors(truth: &BodyModel, grid: &FrequencyGrid, sigma: f64) -> Vec<f64> {
    let get = |m: &BodyModel| -> Vec<f64> {
        let mut v: Vec<f64> = m
            .moving
            .iter()
            .flat_map(|x| [x.stiffness_n_per_m, x.damping_ns_per_m])
            .collect();
        if let Some(g) = m.ground {
            v.extend([g.stiffness_n_per_m, g.damping_ns_per_m]);
        }
        v
    };
    let set = |p: &[f64]| -> BodyModel {
        let mut m = truth.clone();
        for (k, x) in m.moving.iter_mut().enumerate() {
            x.stiffness_n_per_m = p[2 * k];
            x.damping_ns_per_m = p[2 * k + 1];
        }
        if let Some(g) = m.ground.as_mut() {
            let i = 2 * truth.moving.len();
            g.stiffness_n_per_m = p[i];
            g.damping_ns_per_m = p[i + 1];
        }
        m
    };
    let p0 = get(truth);
    let fs: Vec<f64> = grid.frequencies_hz().collect();
    let mut jac = nalgebra::DMatrix::<f64>::zeros(fs.len(), p0.len());
    for j in 0..p0.len() {
        let h: f64 = 1e-5;
        let (mut up, mut dn) = (p0.clone(), p0.clone());
        up[j] *= h.exp();
        dn[j] *= (-h).exp();
        let (mu, md) = (set(&up), set(&dn));
        for (i, &f) in fs.iter().enumerate() {
            jac[(i, j)] = (mu.modulus_kg(f) - md.modulus_kg(f)) / (2.0 * h);
        }
    }
    let cov = (jac.transpose() * &jac)
        .try_inverse()
        .expect("identifiable parameters")
        * (sigma * sigma);
    (0..p0.len()).map(|j| cov[(j, j)].sqrt()).collect()
}

#[test]
fn fit_of_noisy_data_reaches_the_noise_level() {
    // Gaussian noise of 2 % of the static mass (about 1 kg) on the modulus,
    // seeded. The fitted RMS error must be at the noise level (not below what
    // the parameters can absorb, not above the noise), and every fitted
    // parameter within 3 standard errors of the truth, the standard errors
    // following from the noise level (least-squares covariance σ²(JᵀJ)⁻¹).
    // Parameters whose standard error is below half the noise level (the
    // stiffnesses and dampings of the Z rows, K_g) are also within the 2 %
    // noise level itself. (Standard errors at this noise: 0.2–0.7 % for the
    // Z rows' K_b, C_b; 2.9 % for C_g; 1.6–3.6 % for the X reference; 5–6 %
    // for the feet-unsupported m3 link.)
    let c = conditions();
    let level = 0.02;
    for (id, axis, seed) in [
        ("reference", Axis::Z, 7u64),
        ("footrest-4cm", Axis::Z, 8),
        ("reference", Axis::X, 9),
        ("feet-unsupported", Axis::Z, 10),
    ] {
        let truth = model(&c, id, axis);
        let sigma = level * truth.static_mass_kg();
        let mut data = MeasuredData::from_model(&truth, &grid());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let noise = Normal::new(0.0, sigma).unwrap();
        let mut sq = 0.0;
        for m in data.modulus_kg.iter_mut() {
            let e = noise.sample(&mut rng);
            sq += e * e;
            *m += e;
        }
        let noise_rms = (sq / data.modulus_kg.len() as f64).sqrt();
        data.phase_deg = None;
        let r = fit(&data, &spec_for(&truth)).unwrap();
        let what = format!("{id} {axis}");
        // Least squares: E[rms²] = σ²(1 − p/n), p ≤ 4 parameters, n = 80.
        assert!(
            r.rms_modulus_kg <= noise_rms * 1.0001,
            "{what}: fit rms {} vs noise {noise_rms}",
            r.rms_modulus_kg
        );
        assert!(
            r.rms_modulus_kg >= 0.9 * noise_rms,
            "{what}: fit rms {} vs noise {noise_rms}",
            r.rms_modulus_kg
        );
        let se = relative_std_errors(&truth, &grid(), sigma);
        let mut pairs: Vec<(f64, f64)> = r
            .model
            .moving
            .iter()
            .zip(&truth.moving)
            .flat_map(|(f, t)| {
                [
                    (f.stiffness_n_per_m, t.stiffness_n_per_m),
                    (f.damping_ns_per_m, t.damping_ns_per_m),
                ]
            })
            .collect();
        if let (Some(f), Some(t)) = (r.model.ground, truth.ground) {
            pairs.extend([
                (f.stiffness_n_per_m, t.stiffness_n_per_m),
                (f.damping_ns_per_m, t.damping_ns_per_m),
            ]);
        }
        for (j, ((f, t), s)) in pairs.iter().zip(&se).enumerate() {
            let e = (f / t).ln().abs();
            assert!(
                e <= 3.0 * s,
                "{what}: parameter {j}: {f} vs {t}: error {e:.4} > 3 × {s:.4}"
            );
            if *s < level / 2.0 {
                assert!(
                    e < level,
                    "{what}: parameter {j}: {f} vs {t}: error {e:.4} over the noise level"
                );
            }
        }
    }
}

#[test]
fn fit_uses_only_grid_points_inside_the_data_range_and_interpolates() {
    // Data on a coarser, offset grid 0.3–15.3 Hz: fit points are the paper
    // grid's 0.5–15.25 Hz; linear interpolation of a smooth curve keeps the
    // recovered parameters within 1 %.
    let truth = model(&conditions(), "reference", Axis::Z);
    let coarse = FrequencyGrid::new(0.3, 15.3, 0.1).unwrap();
    let data = MeasuredData::from_model(&truth, &coarse);
    let r = fit(&data, &spec_for(&truth)).unwrap();
    assert!(
        (r.points[0].f_hz - 0.5).abs() < 1e-12
            && (r.points.last().unwrap().f_hz - 15.25).abs() < 1e-12
    );
    assert_eq!(r.points.len(), 60);
    assert_params_within(&r.model, &truth, 0.01, "coarse");
}

#[test]
fn fit_fails_clearly_on_unusable_data() {
    let truth = model(&conditions(), "reference", Axis::Z);
    let spec = spec_for(&truth);
    // Only 0.25–1 Hz measured: 4 fit points for 2 parameters.
    let short = MeasuredData::from_model(&truth, &FrequencyGrid::new(0.25, 1.0, 0.25).unwrap());
    match fit(&short, &spec) {
        Err(BodyError::UnusableData { reason }) => assert!(
            reason.contains("only 4") && reason.contains("need at least 6"),
            "{reason}"
        ),
        other => panic!("{other:?}"),
    }
    // All moduli zero.
    let zero = MeasuredData::new(vec![0.25, 20.0], vec![0.0, 0.0], None).unwrap();
    assert!(
        matches!(fit(&zero, &spec), Err(BodyError::UnusableData { reason }) if reason.contains("zero"))
    );
    // Phase fit without phase.
    let mut nophase = MeasuredData::from_model(&truth, &grid());
    nophase.phase_deg = None;
    let mut ps = spec.clone();
    ps.with_phase = true;
    assert!(
        matches!(fit(&nophase, &ps), Err(BodyError::UnusableData { reason }) if reason.contains("phase_deg"))
    );
    // Bad data built by hand and bad specs.
    assert!(MeasuredData::new(vec![1.0, 1.0], vec![1.0, 1.0], None).is_err());
    assert!(MeasuredData::new(vec![1.0, 2.0], vec![1.0, f64::NAN], None).is_err());
    assert!(MeasuredData::new(vec![-1.0, 2.0], vec![1.0, 1.0], None).is_err());
    let bad = MeasuredData {
        f_hz: vec![2.0, 1.0],
        modulus_kg: vec![1.0, 1.0],
        phase_deg: None,
    };
    assert!(fit(&bad, &spec).is_err());
    let data = MeasuredData::from_model(&truth, &grid());
    for s in [
        FitSpec::new(-6.0, vec![45.6]),
        FitSpec::new(6.0, vec![]),
        FitSpec::new(6.0, vec![1.0, 2.0, 3.0]),
        FitSpec::new(6.0, vec![0.0]),
    ] {
        assert!(
            matches!(fit(&data, &s), Err(BodyError::InvalidParameter { .. })),
            "{s:?}"
        );
    }
}
