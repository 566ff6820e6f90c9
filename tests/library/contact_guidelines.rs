//! The design guidelines of the paper (docs/model.md §2.5, paper §3.2) and physics
//! checks, asserted on the shipped reference case: the reference occupant
//! (docs/model.md §2.1) on the seven reference cushions (§2.2).
//!
//! Oracles: the check values of docs/model.md §2.4 for the stiff seat (from an independent
//! implementation), the paper's qualitative statements, and analytic limits
//! (force balance, the quasi-static limit of the frequency response, the
//! rigid-cushion limit).

use cushion::contact::elements::{foam_force, tissue_force};
use cushion::contact::statics::solve_static;
use cushion::contact::{
    BandEdge, ContactSystem, LinearModel, Resonance, StaticReport, StaticSolution,
};
use cushion::cushion::{Design, Geometry};
use cushion::io::defaults::{reference_design, reference_designs};
use cushion::materials::MaterialLibrary;
use cushion::occupant::GRAVITY;

const F_MIN: f64 = 0.25;
const F_MAX: f64 = 20.0;
const F_STEP: f64 = 0.25;

struct Solved {
    sys: ContactSystem,
    st: StaticSolution,
    rep: StaticReport,
    lin: LinearModel,
}

fn solve_design(d: &Design, lib: &MaterialLibrary) -> Solved {
    let occ = cushion::io::defaults::reference_occupant();
    let sys = ContactSystem::new(&occ, d, lib).unwrap();
    let st = solve_static(&sys).unwrap();
    let rep = st.report(&sys, 0.8);
    let lin = LinearModel::new(&sys, &st);
    Solved { sys, st, rep, lin }
}

fn solve(name: &str) -> Solved {
    solve_design(
        &reference_design(name).unwrap(),
        &cushion::io::defaults::embedded_library(),
    )
}

/// The resonance of a sweep whose maximum must be inside the band.
fn interior(r: Result<Resonance, cushion::contact::ContactError>) -> (f64, f64) {
    match r.expect("finite linearised response") {
        Resonance::Interior { f_hz, peak } => (f_hz, peak),
        other => panic!("expected an interior resonance, got {other:?}"),
    }
}

/// The stiff-seat resonance of docs/model.md §2.4 (4.23 Hz) lies below a 5–10 Hz band: the
/// sweep reports the lower band edge and no resonance value, never 5.00 Hz.
#[test]
fn stiff_seat_resonance_below_the_band_is_not_the_band_edge() {
    let s = solve("stiff");
    let r = s.lin.contact_resonance(5.0, 10.0, 0.25).unwrap();
    assert_eq!(r.f_hz(), None, "{r:?}");
    assert_eq!(r.band_edge(), Some(BandEdge::Lower));
    assert_eq!(r.peak_frequency_hz(), 5.0);
    // Above the band too: 1–4 Hz holds its maximum at 4 Hz, the upper edge.
    let r = s.lin.contact_resonance(1.0, 4.0, 0.25).unwrap();
    assert_eq!((r.f_hz(), r.band_edge()), (None, Some(BandEdge::Upper)));
    // A band that contains it locates it (docs/model.md §2.4: 4.23 Hz).
    let r = s.lin.contact_resonance(3.0, 6.0, 0.25).unwrap();
    assert!((r.f_hz().unwrap() - 4.23).abs() < 0.005, "{r:?}");
    let sw = s.lin.sweep(5.0, 10.0, 0.25).unwrap();
    assert_eq!(
        (
            sw.resonance_hz,
            sw.resonance_band_edge,
            sw.peak_frequency_hz
        ),
        (None, Some(BandEdge::Lower), 5.0)
    );
}

/// The check values of docs/model.md §2.4: stiff seat.
#[test]
fn stiff_seat_matches_model_md_check_values() {
    let s = solve("stiff");
    assert!(
        (s.rep.sink_mm - 11.85).abs() <= 0.01,
        "sink {}",
        s.rep.sink_mm
    );
    assert!(
        (s.rep.column_forces_n[5] - 81.86).abs() <= 0.01,
        "F6 {}",
        s.rep.column_forces_n[5]
    );
    assert!(
        (s.rep.column_forces_n[6] - 54.24).abs() <= 0.01,
        "F7 {}",
        s.rep.column_forces_n[6]
    );
    assert!(
        s.rep.column_forces_n[11] <= 1e-6 && s.rep.column_forces_n[12] <= 1e-6,
        "columns 12, 13 out of contact"
    );
    assert_eq!(s.rep.contact_columns, 10);
    let (fr, _) = interior(s.lin.contact_resonance(F_MIN, F_MAX, F_STEP));
    // the independent check value (docs/model.md §2.4) 4.23 Hz; the paper reports 4.25–4.5 Hz
    // (docs/validation.md discusses the 0.02 Hz difference).
    assert!((fr - 4.23).abs() <= 0.01 + 1e-9, "contact resonance {fr}");
    assert!(s.rep.flags.is_clear(), "{:?}", s.rep.flags);
}

/// Paper §3.2: on the stiff seat the peak contact force lies under the
/// ischial tuberosities — columns 6 and 7, centred 66 and 78 mm from the
/// centre line (the 60–84 mm band).
#[test]
fn stiff_seat_peaks_under_the_ischial_tuberosities() {
    let s = solve("stiff");
    let occ = cushion::io::defaults::reference_occupant();
    let f = &s.rep.column_forces_n;
    let mut order: Vec<usize> = (0..13).collect();
    order.sort_by(|&a, &b| f[b].partial_cmp(&f[a]).unwrap());
    assert_eq!(order[0], 5, "largest force on column 6");
    assert_eq!(order[1], 6, "second largest on column 7");
    for &i in &order[..2] {
        let x_mm = occ.column_centre_m(i) * 1e3;
        assert!(
            (60.0..=84.0).contains(&x_mm),
            "column {} at {x_mm} mm",
            i + 1
        );
    }
    // Together the two columns carry most of the weight (a sharp peak).
    assert!((f[5] + f[6]) / s.rep.total_force_n > 0.85);
}

/// Paper §3.2: for each pair of equal materials the shaped cushion spreads
/// the force more evenly (lower PMR and lower CV) than its flat twin.
#[test]
fn shaped_beats_its_flat_twin() {
    for pair in ["homogeneous", "2mat", "3mat"] {
        let flat = solve(&format!("flat-{pair}")).rep;
        let shaped = solve(&format!("shaped-{pair}")).rep;
        assert!(
            shaped.pmr < flat.pmr,
            "{pair}: PMR shaped {} flat {}",
            shaped.pmr,
            flat.pmr
        );
        assert!(
            shaped.cv < flat.cv,
            "{pair}: CV shaped {} flat {}",
            shaped.cv,
            flat.cv
        );
    }
}

/// Paper §3.2: heterogeneous cushions (2 and 3 materials) spread the force
/// more evenly than the homogeneous cushion of the same geometry.
#[test]
fn heterogeneous_beats_homogeneous() {
    for geom in ["flat", "shaped"] {
        let homo = solve(&format!("{geom}-homogeneous")).rep;
        for het in ["2mat", "3mat"] {
            let r = solve(&format!("{geom}-{het}")).rep;
            assert!(
                r.pmr < homo.pmr,
                "{geom}-{het}: PMR {} vs homogeneous {}",
                r.pmr,
                homo.pmr
            );
            assert!(
                r.cv < homo.cv,
                "{geom}-{het}: CV {} vs homogeneous {}",
                r.cv,
                homo.cv
            );
        }
    }
}

/// Paper §3.2: the shaped two-layer three-material cushion is the most
/// uniform of the seven (lowest PMR and lowest CV).
#[test]
fn shaped_3mat_is_the_most_uniform() {
    let best = solve("shaped-3mat").rep;
    for d in reference_designs() {
        if d.name == "shaped-3mat" {
            continue;
        }
        let r = solve(&d.name).rep;
        assert!(
            best.pmr < r.pmr,
            "PMR shaped-3mat {} vs {} {}",
            best.pmr,
            d.name,
            r.pmr
        );
        assert!(
            best.cv < r.cv,
            "CV shaped-3mat {} vs {} {}",
            best.cv,
            d.name,
            r.cv
        );
        assert_eq!(best.contact_columns, 13);
    }
}

/// Paper §3.2: the composite cushion (shaped-3mat) lowers the peak dynamic
/// contact force several-fold against the stiff seat (paper: ≈ 3.5×) and moves
/// the contact resonance from ≈ 4.5 Hz to about 2 Hz.
#[test]
fn composite_cushion_lowers_dynamic_force_and_resonance() {
    let (f_stiff, p_stiff) = interior(solve("stiff").lin.contact_resonance(F_MIN, F_MAX, F_STEP));
    let (f_comp, p_comp) = interior(
        solve("shaped-3mat")
            .lin
            .contact_resonance(F_MIN, F_MAX, F_STEP),
    );
    let ratio = p_stiff / p_comp;
    assert!(ratio >= 3.0, "peak dynamic force ratio {ratio}");
    assert!(
        (f_comp - 2.0).abs() <= 0.25,
        "composite resonance {f_comp} Hz"
    );
    assert!(
        f_stiff - f_comp >= 2.0,
        "resonance shift {f_stiff} → {f_comp}"
    );
}

/// Statics: the column forces sum to the weight `(M_Is1 + M_Is2) g` to 1e-9
/// relative for all seven designs, and the returned state satisfies every
/// element law (checked with the element functions, not the solver).
#[test]
fn static_forces_sum_to_the_weight_and_satisfy_each_element() {
    let occ = cushion::io::defaults::reference_occupant();
    let weight = occ.weight_n();
    assert!((weight - 0.3 * 51.6 * 9.81).abs() < 1e-12);
    for d in reference_designs() {
        let s = solve_design(&d, &cushion::io::defaults::embedded_library());
        let total: f64 = s.st.column_forces_n.iter().sum();
        assert!(
            ((total - weight) / weight).abs() <= 1e-9,
            "{}: {total} vs {weight}",
            d.name
        );
        assert!((s.rep.total_force_n - total).abs() < 1e-12);
        for (i, col) in s.sys.columns.iter().enumerate() {
            let fi = s.st.column_forces_n[i];
            let t = tissue_force(col, s.st.tissue_compression_m[i], 0.0).force_n;
            assert!(
                (t - fi).abs() <= 1e-8 * (1.0 + fi),
                "{} column {}: tissue {t} vs {fi}",
                d.name,
                i + 1
            );
            // Each piece carries the contact force plus the weight of the pieces above it.
            let mut carried = fi;
            for (j, p) in col.pieces().iter().enumerate() {
                carried += p.mass_kg * GRAVITY;
                let n = foam_force(&s.sys, col, p, s.st.piece_strain[i][j] * p.thickness_m, 0.0)
                    .force_n;
                assert!(
                    (n - carried).abs() <= 1e-8 * (1.0 + carried),
                    "{} column {} piece {j}: {n} vs {carried}",
                    d.name,
                    i + 1
                );
            }
            // Geometry: δ_T = x_top − x2 − D_i, with x_top the top of the cushion (seat plate at 0).
            let top = if col.n_pieces > 0 {
                s.st.piece_position_m[i][0]
            } else {
                0.0
            };
            let dt = top - s.st.x2_m - col.clearance_m;
            assert!((dt - s.st.tissue_compression_m[i]).abs() < 1e-12);
        }
        // Upper body hangs on K_Isb: K_b (x2 − x1) = M_Is1 g.
        let kb = s.sys.k_b_n_per_m * (s.st.x2_m - s.st.x1_m);
        assert!((kb - s.sys.m_is1_kg * GRAVITY).abs() < 1e-9);
        assert!(
            s.st.iterations < 50,
            "{}: {} iterations",
            d.name,
            s.st.iterations
        );
    }
}

/// Quasi-static limit of the linearised response. As f → 0 the whole system
/// moves rigidly with the seat, so the total contact force (tissue/cushion
/// interface) per unit seat acceleration tends to the mass above the
/// interface, `M_Is1 + M_Is2` = 0.3·51.6 kg = 15.48 kg (the cushion pieces
/// lie below the interface and are carried by the seat, not by the tissue).
/// Each column's share tends to its series tangent stiffness over the sum,
/// `k_i = 1/(1/k_T + Σ_j 1/k_j)`, since the rigid pelvis imposes the same
/// relative motion on every column; the error is O((f/f_contact)²).
#[test]
fn linear_response_tends_to_the_body_mass_at_low_frequency() {
    let occ = cushion::io::defaults::reference_occupant();
    let body = occ.m_is1_kg() + occ.m_is2_kg();
    assert!((body - 15.48).abs() < 1e-12);
    for name in ["stiff", "flat-2mat", "shaped-3mat"] {
        let s = solve(name);
        let p = s.lin.response(0.01);
        let tot = p.total_force();
        assert!(
            (tot.re - body).abs() / body < 1e-3 && tot.im.abs() / body < 1e-2,
            "{name}: Σ F̂ = {tot}"
        );
        assert!((p.pelvis_accel.re - 1.0).abs() < 1e-3 && (p.upper_accel.re - 1.0).abs() < 1e-3);
        let k: Vec<f64> = s
            .sys
            .columns
            .iter()
            .enumerate()
            .map(|(i, col)| {
                let kt = tissue_force(col, s.st.tissue_compression_m[i], 0.0).stiffness_n_per_m;
                if kt == 0.0 || s.st.column_forces_n[i] <= 0.0 {
                    return 0.0;
                }
                let mut compliance = 1.0 / kt;
                for (j, piece) in col.pieces().iter().enumerate() {
                    compliance += 1.0
                        / foam_force(
                            &s.sys,
                            col,
                            piece,
                            s.st.piece_strain[i][j] * piece.thickness_m,
                            0.0,
                        )
                        .stiffness_n_per_m;
                }
                1.0 / compliance
            })
            .collect();
        let ksum: f64 = k.iter().sum();
        for (i, &ki) in k[..13].iter().enumerate() {
            let expect = body * ki / ksum;
            let got = p.column_force[i].norm();
            assert!(
                (got - expect).abs() <= 2e-3 * body / 13.0,
                "{name} column {}: {got} vs {expect}",
                i + 1
            );
        }
    }
}

fn stiff_material(factor: f64) -> cushion::materials::Material {
    // MAT1 of docs/model.md §2.2 with every modulus (A_m, E, B) multiplied by `factor`.
    // Built in code: at 1e5 × MAT1 it is far stiffer than any material a file
    // may give (docs/inputs.md), which is the point of this limit test.
    use cushion::materials::{AnalyticLaw, Material, StressStrainLaw};
    Material {
        name: "RIGID".into(),
        description: String::new(),
        density_kg_m3: 50.0,
        viscosity_pa_s: 2000.0,
        law: StressStrainLaw::Analytic(AnalyticLaw {
            a_m_pa: 40e3 * factor,
            e_pa: 320e3 * factor,
            m: 2.0,
            b_pa: 6e3 * factor,
            n: 2.5,
        }),
        source: Default::default(),
        reference: String::new(),
    }
}

/// A very stiff flat cushion converges to the stiff seat. With MAT1's moduli
/// multiplied by `k` (two 40 mm layers) the foam adds a compliance ∝ 1/k in
/// series with each tissue column, so the static forces approach the stiff
/// seat's to first order in 1/k: ten times stiffer is ten times closer
/// (ratio 9–11 asserted). At k = 10⁴ the forces agree to 0.05 N, the sink to
/// 0.01 mm and the contact resonance to its 0.01 Hz resolution.
#[test]
fn very_stiff_cushion_converges_to_the_stiff_seat() {
    let stiff = solve("stiff");
    let (f_ref, _) = interior(stiff.lin.contact_resonance(F_MIN, F_MAX, F_STEP));
    let mut lib = cushion::io::defaults::embedded_library();
    let mut errs = Vec::new();
    for factor in [1e3, 1e4, 1e5] {
        lib.insert(stiff_material(factor));
        let d = Design::uniform(
            "rigid",
            Geometry::Flat,
            &[("RIGID", 0.04), ("RIGID", 0.04)],
            13,
        );
        let s = solve_design(&d, &lib);
        let err = s
            .rep
            .column_forces_n
            .iter()
            .zip(&stiff.rep.column_forces_n)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        if factor == 1e4 {
            let (fr, _) = interior(s.lin.contact_resonance(F_MIN, F_MAX, F_STEP));
            assert!(err <= 0.05, "max force difference {err} N");
            assert!(
                (fr - f_ref).abs() <= 0.01 + 1e-9,
                "resonance {fr} vs {f_ref}"
            );
            assert!(
                (s.rep.sink_mm - stiff.rep.sink_mm).abs() < 0.01,
                "{} vs {}",
                s.rep.sink_mm,
                stiff.rep.sink_mm
            );
            assert_eq!(s.rep.contact_columns, stiff.rep.contact_columns);
        }
        errs.push(err);
    }
    for w in errs.windows(2) {
        let r = w[0] / w[1];
        assert!(
            (9.0..=11.0).contains(&r),
            "not first-order convergence: {errs:?}"
        );
    }
}
