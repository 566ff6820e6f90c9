//! Pseudo-arclength continuation of the periodic solutions over frequency,
//! with step control, turning points, stability by branch, the located
//! maximum and the sweep peaks.

use super::fourier::{cos_index, samples_for};
use super::measure::{ColumnForces, Measure};
use super::model::{Factored, HbModel};
use super::newton::{corrector, newton_fixed, tangent, NewtonOutcome, NewtonSettings};
use super::result::{
    HarmonicCheck, HbPoint, HbResonance, HbStatus, StabilitySource, SweepPeak, TurningPoint,
};
use super::stability::max_floquet_multiplier;
use super::{HbOptions, StabilityMode};
use crate::contact::harmonic::linear_relative_amplitudes;
use crate::contact::linear::LinearModel;
use crate::contact::resonance::BandEdge;
use crate::contact::statics::StaticSolution;
use crate::contact::system::ContactSystem;
use std::f64::consts::PI;

/// The step grows by 1.6 after a corrector of at most this many iterations.
const GROW_AT_ITERATIONS: usize = 6;
/// The step shrinks by 0.6 after a corrector of at least this many iterations.
const SHRINK_AT_ITERATIONS: usize = 10;

/// A converged point with its state (kept for restarts and refinement).
#[derive(Clone)]
pub(crate) struct State {
    pub x: Vec<f64>,
    pub omega: f64,
    pub tx: Vec<f64>,
    pub tw: f64,
    pub s: f64,
}

/// Static positions as a DOF vector and the column offsets.
pub(crate) fn static_dofs(sys: &ContactSystem, st: &StaticSolution) -> (Vec<f64>, Vec<usize>) {
    let mut y = vec![st.x1_m, st.x2_m];
    let mut off = Vec::with_capacity(sys.n_columns());
    for (i, col) in sys.columns.iter().enumerate() {
        off.push(y.len());
        y.extend_from_slice(&st.piece_position_m[i][..col.n_pieces]);
    }
    (y, off)
}

/// The linearised steady motion at `ω` as coefficients with `H` harmonics:
/// static positions as `c0`, `ẍ_s = a sin τ` giving `y = Im(Y e^{iτ})`, so
/// `a1 = Im Y`, `b1 = Re Y`.
pub(crate) fn linear_guess(
    sys: &ContactSystem,
    st: &StaticSolution,
    omega: f64,
    a: f64,
    h: usize,
) -> Vec<f64> {
    let (y0, off) = static_dofs(sys, st);
    let n = y0.len();
    let l = 2 * h + 1;
    let amp = linear_relative_amplitudes(sys, st, omega, a, &off, n);
    let mut x = vec![0.0; n * l];
    for k in 0..n {
        x[k * l] = y0[k];
        x[k * l + cos_index(1)] = amp[k].im;
        x[k * l + cos_index(1) + 1] = amp[k].re;
    }
    x
}

/// Re-lays coefficients from `h0` to `h1` harmonics (truncating or padding with zeros).
pub(crate) fn relayout(x: &[f64], n_dof: usize, h0: usize, h1: usize) -> Vec<f64> {
    let (l0, l1) = (2 * h0 + 1, 2 * h1 + 1);
    let mut out = vec![0.0; n_dof * l1];
    for k in 0..n_dof {
        let m = l0.min(l1);
        out[k * l1..k * l1 + m].copy_from_slice(&x[k * l0..k * l0 + m]);
    }
    out
}

fn point(cf: ColumnForces, f_hz: f64, s: f64, iters: usize) -> HbPoint {
    let peak = cf.first.iter().cloned().fold(0.0, f64::max);
    HbPoint {
        f_hz,
        arclength: s,
        column_first_harmonic_n: cf.first,
        column_harmonics_n: cf.harmonics,
        column_max_n: cf.max,
        column_min_n: cf.min,
        column_mean_n: cf.mean,
        peak_first_harmonic_n: peak,
        branch: 0,
        stable: true,
        stability_source: StabilitySource::NotComputed,
        floquet_max_multiplier: None,
        newton_iterations: iters,
        tissue_bottoming_out: cf.bottoming,
        tissue_max_compression_ratio: cf.max_ratio,
    }
}

/// Largest relative change of first harmonics, max and min between two measurements.
pub(crate) fn change(a: &ColumnForces, b: &ColumnForces) -> f64 {
    let peak = a.first.iter().cloned().fold(1e-300, f64::max);
    let mut d = 0.0f64;
    for i in 0..a.first.len() {
        d = d
            .max((a.first[i] - b.first[i]).abs())
            .max((a.max[i] - b.max[i]).abs())
            .max((a.min[i] - b.min[i]).abs());
    }
    d / peak
}

/// The continuation at a fixed number of harmonics.
pub(crate) struct Run {
    pub points: Vec<HbPoint>,
    pub states: Vec<State>,
    pub status: HbStatus,
    pub samples: usize,
}

/// Follows the curve from `f_min` to `f_max` with `h` harmonics.
pub(crate) fn continue_curve(
    sys: &ContactSystem,
    st: &StaticSolution,
    f_min: f64,
    f_max: f64,
    h: usize,
    x_ref: f64,
    o: &HbOptions,
) -> Run {
    let a = o.amplitude_ms2;
    let samples = samples_for(h, o.min_samples);
    let mut model = HbModel::new(sys, h, samples, a);
    let mut meas = Measure::new(h);
    let offset = model.offset.clone();
    let ns = NewtonSettings {
        tol_m: o.newton_tol_m,
        max_iter: o.newton_max_iter,
    };
    let (w_min, w_max) = (2.0 * PI * f_min, 2.0 * PI * f_max);
    let wx = 1.0 / x_ref;
    let ww = 1.0 / (w_max - w_min);
    let mut run = Run {
        points: Vec::new(),
        states: Vec::new(),
        status: HbStatus::Complete,
        samples,
    };
    let stop = |run: &mut Run, f: f64, why: String| {
        run.status = HbStatus::Stopped {
            f_hz: f,
            reason: why,
        };
    };
    let mut x = linear_guess(sys, st, w_min, a, h);
    let (out, fac) = newton_fixed(&mut model, &mut x, w_min, &ns);
    let (iters, mut fac) = match (out, fac) {
        (NewtonOutcome::Converged { iterations }, Some(f)) => (iterations, f),
        (NewtonOutcome::Failed(why), _) => {
            stop(
                &mut run,
                f_min,
                format!("Newton at the first frequency failed: {why}"),
            );
            return run;
        }
        (_, None) => {
            stop(
                &mut run,
                f_min,
                "Newton at the first frequency: no factorisation".into(),
            );
            return run;
        }
    };
    let mut omega = w_min;
    let (_, dw) = model.residual_and_d_omega(&x, omega);
    let Some((mut tx, mut tw)) = tangent(&fac, &dw, wx, ww, None) else {
        stop(
            &mut run,
            f_min,
            "tangent solve failed at the first point".into(),
        );
        return run;
    };
    if tw < 0.0 {
        tx.iter_mut().for_each(|v| *v = -*v);
        tw = -tw;
    }
    let mut s_acc = 0.0;
    run.points.push(point(
        meas.column_forces(sys, &x, &offset, omega),
        f_min,
        0.0,
        iters,
    ));
    run.states.push(State {
        x: x.clone(),
        omega,
        tx: tx.clone(),
        tw,
        s: 0.0,
    });
    let mut ds = o.ds_init;
    let dw_max = 2.0 * PI * o.df_max_hz;
    while run.points.len() < o.max_points {
        // The frequency step is capped without shrinking the step size itself.
        let step = ds.min(dw_max / tw.abs().max(1e-300));
        let mut xn: Vec<f64> = x.iter().zip(&tx).map(|(a, b)| a + step * b).collect();
        let mut wn = omega + step * tw;
        let out = corrector(&mut model, &mut xn, &mut wn, (&tx, tw), (wx, ww), &fac, &ns);
        let accepted = match out {
            NewtonOutcome::Converged { iterations } => {
                let lin = model.linearise(&xn, wn);
                match model.factor(&lin) {
                    Some(f2) => match tangent(&f2, &lin.d_omega, wx, ww, Some((&tx, tw))) {
                        Some((tx2, tw2)) => {
                            let dot: f64 = tx
                                .iter()
                                .zip(&tx2)
                                .map(|(a, b)| a * b * wx * wx)
                                .sum::<f64>()
                                + tw * tw2 * ww * ww;
                            if dot < o.min_tangent_cos && ds > 4.0 * o.ds_min {
                                None
                            } else {
                                Some((iterations, f2, tx2, tw2))
                            }
                        }
                        None => None,
                    },
                    None => None,
                }
            }
            NewtonOutcome::Failed(_) => None,
        };
        let Some((iterations, f2, tx2, tw2)) = accepted else {
            ds *= 0.5;
            if ds < o.ds_min {
                stop(
                    &mut run,
                    omega / (2.0 * PI),
                    format!(
                        "continuation step fell below its minimum {:.1e} (Newton did not converge)",
                        o.ds_min
                    ),
                );
                return run;
            }
            continue;
        };
        // Reached the top of the band: finish exactly at f_max.
        if wn >= w_max {
            let t = (w_max - omega) / (wn - omega);
            let mut xe: Vec<f64> = x.iter().zip(&xn).map(|(a, b)| a + t * (b - a)).collect();
            let (out, _) = newton_fixed(&mut model, &mut xe, w_max, &ns);
            match out {
                NewtonOutcome::Converged { iterations } => {
                    let dist = arc(&x, &xe, omega, w_max, wx, ww);
                    s_acc += dist;
                    run.points.push(point(
                        meas.column_forces(sys, &xe, &offset, w_max),
                        f_max,
                        s_acc,
                        iterations,
                    ));
                    run.states.push(State {
                        x: xe,
                        omega: w_max,
                        tx: tx2,
                        tw: tw2,
                        s: s_acc,
                    });
                }
                NewtonOutcome::Failed(why) => {
                    stop(
                        &mut run,
                        omega / (2.0 * PI),
                        format!("Newton at f_max failed: {why}"),
                    );
                }
            }
            return run;
        }
        if wn < w_min {
            stop(
                &mut run,
                omega / (2.0 * PI),
                "the curve turned back below f_min".into(),
            );
            return run;
        }
        s_acc += arc(&x, &xn, omega, wn, wx, ww);
        x = xn;
        omega = wn;
        tx = tx2;
        tw = tw2;
        fac = f2;
        run.points.push(point(
            meas.column_forces(sys, &x, &offset, omega),
            omega / (2.0 * PI),
            s_acc,
            iterations,
        ));
        run.states.push(State {
            x: x.clone(),
            omega,
            tx: tx.clone(),
            tw,
            s: s_acc,
        });
        // The chord corrector takes about five iterations on a well-sized step.
        if iterations <= GROW_AT_ITERATIONS {
            ds = (ds * 1.6).min(o.ds_max);
        } else if iterations >= SHRINK_AT_ITERATIONS {
            ds *= 0.6;
        }
    }
    stop(
        &mut run,
        omega / (2.0 * PI),
        format!("more than {} points", o.max_points),
    );
    run
}

fn arc(x0: &[f64], x1: &[f64], w0: f64, w1: f64, wx: f64, ww: f64) -> f64 {
    let sx: f64 = x0.iter().zip(x1).map(|(a, b)| ((b - a) * wx).powi(2)).sum();
    (sx + ((w1 - w0) * ww).powi(2)).sqrt()
}

/// Turning points: where `dω/ds` changes sign between consecutive points,
/// located by cubic Hermite interpolation of `f(s)`.
pub(crate) fn turning_points(points: &[HbPoint], states: &[State]) -> Vec<TurningPoint> {
    let mut out = Vec::new();
    for k in 0..states.len().saturating_sub(1) {
        let (a, b) = (&states[k], &states[k + 1]);
        if a.tw * b.tw < 0.0 {
            let u = a.tw / (a.tw - b.tw);
            let hs = b.s - a.s;
            let (f0, f1) = (points[k].f_hz, points[k + 1].f_hz);
            // dω/ds per unit scaled arclength, in Hz per unit s.
            let scale = |st: &State| st.tw / (2.0 * PI);
            let (d0, d1) = (scale(a) * hs, scale(b) * hs);
            let h00 = 2.0 * u.powi(3) - 3.0 * u * u + 1.0;
            let h10 = u.powi(3) - 2.0 * u * u + u;
            let h01 = -2.0 * u.powi(3) + 3.0 * u * u;
            let h11 = u.powi(3) - u * u;
            let f = h00 * f0 + h10 * d0 + h01 * f1 + h11 * d1;
            let g = points[k].peak_first_harmonic_n * (1.0 - u)
                + points[k + 1].peak_first_harmonic_n * u;
            out.push(TurningPoint {
                f_hz: f,
                peak_first_harmonic_n: g,
                index: if u < 0.5 { k } else { k + 1 },
            });
        }
    }
    out
}

/// Segments between turning points, as inclusive index ranges.
pub(crate) fn segments(states: &[State]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for k in 0..states.len().saturating_sub(1) {
        if states[k].tw * states[k + 1].tw < 0.0 {
            out.push((start, k));
            start = k + 1;
        }
    }
    if !states.is_empty() {
        out.push((start, states.len() - 1));
    }
    out
}

/// Sets every point's stability: Floquet multipliers at the middle point of
/// each segment (or at every point), carried along the segment. Returns the
/// number of Floquet evaluations.
pub(crate) fn assign_stability(
    sys: &ContactSystem,
    run: &mut Run,
    h: usize,
    a: f64,
    mode: StabilityMode,
) -> usize {
    let l = 2 * h + 1;
    let n_dof = run.states.first().map_or(0, |s| s.x.len() / l);
    let mut evals = 0;
    let segs = segments(&run.states);
    let mut prev: Option<bool> = None;
    for (si, &(a0, b0)) in segs.iter().enumerate() {
        let picks: Vec<usize> = match mode {
            StabilityMode::EveryPoint => (a0..=b0).collect(),
            StabilityMode::PerBranch => vec![(a0 + b0) / 2],
            StabilityMode::Off => vec![],
        };
        let mut seg_stable: Option<bool> = None;
        for &k in &picks {
            let s = &run.states[k];
            evals += 1;
            if let Some(mu) = max_floquet_multiplier(sys, &s.x, l, n_dof, s.omega, a) {
                run.points[k].floquet_max_multiplier = Some(mu);
                run.points[k].stable = mu < 1.0;
                run.points[k].stability_source = StabilitySource::Floquet;
                if seg_stable.is_none() {
                    seg_stable = Some(mu < 1.0);
                }
            }
        }
        // Without a Floquet result: stable on the first branch, alternating at each fold.
        let stable = seg_stable.unwrap_or_else(|| prev.map_or(si == 0, |p| !p));
        for k in a0..=b0 {
            if run.points[k].stability_source != StabilitySource::Floquet {
                run.points[k].stable = stable;
                run.points[k].stability_source = StabilitySource::Branch;
            }
        }
        prev = Some(stable);
    }
    evals
}

/// Locates the maximum of the max-over-columns first harmonic: the largest
/// point, then a parabola in arclength through it and its neighbours, a
/// corrector at the parabola's vertex, twice. The located point is inserted
/// into the curve. Returns its index.
pub(crate) fn locate_maximum(
    sys: &ContactSystem,
    run: &mut Run,
    h: usize,
    x_ref: f64,
    f_min: f64,
    f_max: f64,
    o: &HbOptions,
) -> Option<usize> {
    let n = run.points.len();
    if n == 0 {
        return None;
    }
    let argmax = |pts: &[HbPoint]| {
        (0..pts.len())
            .max_by(|&i, &j| {
                pts[i]
                    .peak_first_harmonic_n
                    .total_cmp(&pts[j].peak_first_harmonic_n)
            })
            .expect("non-empty")
    };
    let mut k = argmax(&run.points);
    if k == 0 || k + 1 >= run.points.len() {
        return Some(k);
    }
    let mut model = HbModel::new(sys, h, run.samples, o.amplitude_ms2);
    let mut meas = Measure::new(h);
    let offset = model.offset.clone();
    let ns = NewtonSettings {
        tol_m: o.newton_tol_m,
        max_iter: o.newton_max_iter,
    };
    let wx = 1.0 / x_ref;
    let ww = 1.0 / (2.0 * PI * (f_max - f_min));
    for _ in 0..3 {
        if k == 0 || k + 1 >= run.points.len() {
            break;
        }
        let (s0, s1, s2) = (run.states[k - 1].s, run.states[k].s, run.states[k + 1].s);
        let (g0, g1, g2) = (
            run.points[k - 1].peak_first_harmonic_n,
            run.points[k].peak_first_harmonic_n,
            run.points[k + 1].peak_first_harmonic_n,
        );
        // Vertex of the parabola through the three points.
        let d01 = (g1 - g0) / (s1 - s0);
        let d12 = (g2 - g1) / (s2 - s1);
        let c = (d12 - d01) / (s2 - s0);
        if c >= 0.0 {
            break;
        }
        let sv = 0.5 * (s0 + s1) - d01 / (2.0 * c);
        let sv = sv.clamp(s0, s2);
        if (sv - s1).abs() < 1e-9 * (s2 - s0) {
            break;
        }
        let base = &run.states[k];
        let ds = sv - s1;
        let mut x: Vec<f64> = base
            .x
            .iter()
            .zip(&base.tx)
            .map(|(a, b)| a + ds * b)
            .collect();
        let mut w = base.omega + ds * base.tw;
        let lin = model.linearise(&base.x, base.omega);
        let fac: Factored = model.factor(&lin)?;
        let tx = base.tx.clone();
        let tw = base.tw;
        match corrector(&mut model, &mut x, &mut w, (&tx, tw), (wx, ww), &fac, &ns) {
            NewtonOutcome::Converged { iterations } => {
                let f = w / (2.0 * PI);
                if !(f_min..=f_max).contains(&f) {
                    break;
                }
                let mut p = point(meas.column_forces(sys, &x, &offset, w), f, sv, iterations);
                p.stable = run.points[k].stable;
                let at = if sv > s1 { k + 1 } else { k };
                run.points.insert(at, p);
                run.states.insert(
                    at,
                    State {
                        x,
                        omega: w,
                        tx,
                        tw,
                        s: sv,
                    },
                );
                k = argmax(&run.points);
            }
            NewtonOutcome::Failed(_) => break,
        }
    }
    Some(k)
}

/// Following the stable branches from one end of the band: up (from `f_min`)
/// or down (from `f_max`), jumping at a branch's end to another stable branch
/// covering that frequency.
pub(crate) fn sweep_peak(points: &[HbPoint], states: &[State], up: bool) -> Option<SweepPeak> {
    let segs = segments(states);
    if segs.is_empty() {
        return None;
    }
    let range = |&(a, b): &(usize, usize)| {
        let fs = points[a..=b].iter().map(|p| p.f_hz);
        (
            fs.clone().fold(f64::INFINITY, f64::min),
            fs.fold(f64::NEG_INFINITY, f64::max),
        )
    };
    let mut cur = if up { 0 } else { segs.len() - 1 };
    let stable_seg = |si: usize| {
        let (a, b) = segs[si];
        points[a..=b].iter().filter(|p| p.stable).count() * 2 > b - a + 1
    };
    if !stable_seg(cur) {
        return None;
    }
    let mut f_from = if up { f64::NEG_INFINITY } else { f64::INFINITY };
    let mut best = SweepPeak {
        f_hz: f64::NAN,
        peak_first_harmonic_n: f64::NEG_INFINITY,
        jumps_hz: Vec::new(),
    };
    for _ in 0..=segs.len() {
        let (a, b) = segs[cur];
        for p in &points[a..=b] {
            let on = if up {
                p.f_hz >= f_from
            } else {
                p.f_hz <= f_from
            };
            if on && p.stable && p.peak_first_harmonic_n > best.peak_first_harmonic_n {
                best.f_hz = p.f_hz;
                best.peak_first_harmonic_n = p.peak_first_harmonic_n;
            }
        }
        let (lo, hi) = range(&segs[cur]);
        let f_end = if up { hi } else { lo };
        let next = (0..segs.len()).find(|&si| {
            let (l2, h2) = range(&segs[si]);
            si != cur
                && stable_seg(si)
                && l2 <= f_end
                && f_end <= h2
                && if up { h2 > f_end } else { l2 < f_end }
        });
        match next {
            Some(si) => {
                best.jumps_hz.push(f_end);
                f_from = f_end;
                cur = si;
            }
            None => break,
        }
    }
    best.f_hz.is_finite().then_some(best)
}

/// The located resonance from the point `k`.
pub(crate) fn resonance(points: &[HbPoint], k: usize, f_min: f64, f_max: f64) -> HbResonance {
    let p = &points[k];
    let tol = 0.005;
    let band_edge = if p.f_hz - f_min <= tol {
        Some(BandEdge::Lower)
    } else if f_max - p.f_hz <= tol {
        Some(BandEdge::Upper)
    } else {
        None
    };
    HbResonance {
        f_hz: p.f_hz,
        peak_first_harmonic_n: p.peak_first_harmonic_n,
        column_first_harmonic_n: p.column_first_harmonic_n.clone(),
        band_edge,
        stable: p.stable,
    }
}

/// The harmonic convergence test at the point `state`: the solution with
/// `2H` harmonics from the `H` one; the change of first harmonics and
/// max/min forces relative to the peak.
pub(crate) fn harmonic_change(
    sys: &ContactSystem,
    state: &State,
    h: usize,
    o: &HbOptions,
) -> Option<f64> {
    let n_dof = state.x.len() / (2 * h + 1);
    let mut m1 = HbModel::new(sys, h, samples_for(h, o.min_samples), o.amplitude_ms2);
    let offset = m1.offset.clone();
    let ns = NewtonSettings {
        tol_m: o.newton_tol_m,
        max_iter: o.newton_max_iter,
    };
    let mut x1 = state.x.clone();
    if !matches!(
        newton_fixed(&mut m1, &mut x1, state.omega, &ns).0,
        NewtonOutcome::Converged { .. }
    ) {
        return None;
    }
    let h2 = 2 * h;
    let mut m2 = HbModel::new(sys, h2, samples_for(h2, o.min_samples), o.amplitude_ms2);
    let mut x2 = relayout(&x1, n_dof, h, h2);
    if !matches!(
        newton_fixed(&mut m2, &mut x2, state.omega, &ns).0,
        NewtonOutcome::Converged { .. }
    ) {
        return None;
    }
    let a = Measure::new(h).column_forces(sys, &x1, &offset, state.omega);
    let b = Measure::new(h2).column_forces(sys, &x2, &offset, state.omega);
    Some(change(&a, &b))
}

/// A convergence record with one entry.
pub(crate) fn check_record(
    tried: Vec<usize>,
    changes: Vec<Option<f64>>,
    tol: f64,
    f: f64,
) -> HarmonicCheck {
    HarmonicCheck {
        tried,
        changes,
        tolerance: tol,
        f_hz: f,
        at_resonance: None,
    }
}

/// A reference displacement amplitude for the arclength norm: the 2-norm of
/// the linearised first-harmonic coefficients at `f_ref_hz` \[m\].
pub(crate) fn x_reference(sys: &ContactSystem, st: &StaticSolution, f_ref_hz: f64, a: f64) -> f64 {
    let x = linear_guess(sys, st, 2.0 * PI * f_ref_hz, a, 1);
    let n = x.len() / 3;
    let s: f64 = (0..n)
        .map(|k| x[3 * k + 1].powi(2) + x[3 * k + 2].powi(2))
        .sum();
    s.sqrt().max(1e-9)
}

/// The linear resonance in the band (the start of the harmonic test).
pub(crate) fn linear_peak_hz(
    sys: &ContactSystem,
    st: &StaticSolution,
    f_min: f64,
    f_max: f64,
) -> f64 {
    LinearModel::new(sys, st)
        .contact_resonance(f_min, f_max, ((f_max - f_min) / 80.0).max(0.01))
        .map(|r| r.peak_frequency_hz())
        .unwrap_or(0.5 * (f_min + f_max))
}
