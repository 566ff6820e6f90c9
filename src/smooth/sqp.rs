//! The sequential QP on the upper-layer thicknesses of a design.
//!
//! Variables: the actual upper-layer thickness `t_i = TC1_i` \[mm\] of every
//! column (the shaped rule included; the lower layer is fixed). With the
//! static column forces `F(t)` and their mean `F̄ = W/n`, one iteration
//! linearises `F(t + Δ) ≈ F(t) + J Δ` (J by forward finite differences of
//! the exact static solve, step `h`) and solves
//!
//! ```text
//! minimise   ‖F + JΔ − F̄‖² + λ ‖D₂ (t + Δ)‖² + μ ‖Δ‖²          [N²]
//! subject to t_min,i ≤ t_i + Δ_i ≤ t_max                        (thickness bounds)
//!            |H_{i+1} + Δ_{i+1} − H_i − Δ_i| ≤ s_max              (slope limit)
//!            H_i + Δ_i ≤ H_max                                    (total height)
//!            |Δ_i| ≤ r                                            (trust region)
//! ```
//!
//! with `H_i` the column height, `D₂` the second difference
//! (`(D₂t)_i = t_{i−1} − 2t_i + t_{i+1}`), λ \[N²/mm²\] and a tiny proximal
//! `μ` for conditioning. Unless [`SmoothOptions::allow_rougher`] is set, the
//! profile may not get rougher than the one given: the QP also holds
//! `‖D₂ (t + Δ)‖ ≤ ‖D₂ t⁰‖` (a second-order cone; `D₂ (t + Δ) = 0` when the
//! given profile has no curvature, e.g. a flat cushion), and a trial rougher
//! than `t⁰` by more than [`ROUGHNESS_TOLERANCE_MM`] is rejected. The step is
//! re-simulated; it is accepted only if the merit `‖F − F̄‖² + λ‖D₂t‖²`
//! falls **and** neither PMR nor CV rises and no new static flag
//! (densification, tissue bottoming out) appears. A rejected
//! step halves `r`; a good one (actual/predicted reduction > 0.75 at the
//! trust boundary) doubles it. The loop stops when the improvement stalls,
//! `r` collapses, or the iterations run out. A QP that is infeasible or
//! fails is reported as such, the design unchanged.

use super::qp::{solve_qp, DenseQp, NormBound, QpError, QpStatus};
use crate::contact::statics::{solve_static, StaticSolution};
use crate::contact::{ContactError, ContactSystem};
use crate::cushion::{Design, Geometry};
use crate::materials::MaterialLibrary;
use crate::occupant::Occupant;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Options of the QP stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SmoothOptions {
    /// Smoothing weight λ \[N²/mm²\].
    pub lambda_n2_per_mm2: f64,
    /// Smallest upper-layer thickness \[mm\] (shaped: also ≥ D_i⁰ + 1 mm).
    pub min_thickness_mm: f64,
    /// Largest upper-layer thickness \[mm\].
    pub max_thickness_mm: f64,
    /// Largest height change between neighbouring columns \[mm\] (None: no limit).
    pub slope_limit_mm: Option<f64>,
    /// Largest unloaded column height \[mm\].
    pub max_total_height_mm: f64,
    /// Iterations at most.
    pub max_iterations: usize,
    /// Initial trust radius \[mm\].
    pub initial_trust_mm: f64,
    /// Trust radius below which the loop stops \[mm\].
    pub min_trust_mm: f64,
    /// Finite-difference step \[mm\].
    pub fd_step_mm: f64,
    /// Relative merit improvement below which the loop has stalled.
    pub stall_tolerance: f64,
    /// Densification strain of the flags.
    pub densification_strain: f64,
    /// Let the profile get rougher than the one given (`‖D₂t‖` rise) in
    /// exchange for more uniform forces, as λ weighs them; off by default,
    /// when the result is never rougher than the input.
    #[serde(default)]
    pub allow_rougher: bool,
}

/// How much rougher than the given profile a trial may be and still count
/// as no rougher (solver tolerance) \[mm\].
pub const ROUGHNESS_TOLERANCE_MM: f64 = 1e-6;

impl Default for SmoothOptions {
    fn default() -> Self {
        SmoothOptions {
            lambda_n2_per_mm2: 0.5,
            min_thickness_mm: 20.0,
            max_thickness_mm: 80.0,
            slope_limit_mm: Some(8.0),
            max_total_height_mm: 120.0,
            max_iterations: 12,
            initial_trust_mm: 4.0,
            min_trust_mm: 0.05,
            fd_step_mm: 0.2,
            stall_tolerance: 1e-4,
            densification_strain: 0.8,
            allow_rougher: false,
        }
    }
}

/// The state of the design at one point of the loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SmoothPoint {
    /// Upper-layer thickness per column \[mm\].
    pub thickness_mm: Vec<f64>,
    /// Static contact forces \[N\].
    pub column_forces_n: Vec<f64>,
    /// Static PMR.
    pub pmr: f64,
    /// Static CV.
    pub cv: f64,
    /// `‖D₂ t‖` \[mm\].
    pub roughness_mm: f64,
    /// `‖F − F̄‖² + λ‖D₂t‖²` \[N²\].
    pub merit: f64,
}

/// One iteration's record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SmoothStep {
    /// Iteration (1-based).
    pub iteration: usize,
    /// QP status.
    pub qp_status: QpStatus,
    /// Trust radius used \[mm\].
    pub trust_mm: f64,
    /// Whether the step was accepted.
    pub accepted: bool,
    /// Why it was rejected (empty if accepted).
    pub reason: String,
    /// PMR of the trial point (NaN if none).
    pub pmr: f64,
    /// Merit of the trial point (NaN if none).
    pub merit: f64,
}

/// Why the loop stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SmoothStop {
    /// The accepted improvement fell below the stall tolerance.
    Stalled,
    /// No acceptable step within the smallest trust radius.
    TrustRegionCollapsed,
    /// The iteration limit was reached.
    MaxIterations,
    /// The QP was infeasible (the design cannot meet the bounds and slope limit from here).
    Infeasible,
    /// The QP solver failed.
    QpFailed,
}

impl SmoothStop {
    /// Why the loop stopped, in a user's words.
    pub fn describe(&self) -> &'static str {
        match self {
            SmoothStop::Stalled => "converged: the last accepted step improved the design by less than the stall tolerance",
            SmoothStop::TrustRegionCollapsed => "no further improvement: every step tried, down to the smallest, made the forces less uniform, the profile rougher or a column bottom out",
            SmoothStop::MaxIterations => "the iteration limit was reached before the improvement levelled off",
            SmoothStop::Infeasible => "the thickness bounds, slope limit and height limit cannot all be met from the given thicknesses",
            SmoothStop::QpFailed => "the QP solver gave up",
        }
    }
}

/// The outcome of the QP stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SmoothResult {
    /// The smoothed design (the input if nothing was accepted).
    pub design: Design,
    /// Start point.
    pub initial: SmoothPoint,
    /// End point.
    pub final_point: SmoothPoint,
    /// Iteration log.
    pub steps: Vec<SmoothStep>,
    /// Why it stopped.
    pub stop: SmoothStop,
    /// Lower bound per column \[mm\].
    pub lower_bound_mm: Vec<f64>,
    /// Upper bound per column \[mm\] (thickness and height limits combined).
    pub upper_bound_mm: Vec<f64>,
}

/// Errors of the QP stage (bad input; numerical outcomes are [`SmoothStop`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SmoothError {
    /// The design has no cushion layer.
    #[error("the design has no cushion layer to smooth")]
    NoUpperLayer,
    /// Unusable options.
    #[error("smooth options: {0}")]
    Options(String),
    /// The contact system could not be built or solved.
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// Malformed QP.
    #[error(transparent)]
    Qp(#[from] QpError),
}

/// Second-difference roughness `‖D₂ t‖`.
pub fn roughness(t: &[f64]) -> f64 {
    t.windows(3)
        .map(|w| (w[0] - 2.0 * w[1] + w[2]).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Which thicknesses neighbour which: the pairs the slope limit holds
/// between, and the rows `D` of the roughness `‖D t‖` (sparse, `(index,
/// coefficient)`). The strip's ([`Stencil::strip`]) is the chain of its
/// columns with the second difference `D₂`; a surface's
/// ([`crate::smooth::surface`]) is the grid's lateral and fore-aft
/// neighbours with the second differences in both directions.
#[derive(Debug, Clone, PartialEq)]
pub struct Stencil {
    /// Neighbour pairs `(a, b)`: `|H_b − H_a| ≤ s_max`.
    pub pairs: Vec<(usize, usize)>,
    /// Rows of the roughness operator `D`.
    pub rows: Vec<Vec<(usize, f64)>>,
}

impl Stencil {
    /// The strip's: pairs `(i, i + 1)`, rows `t_{i−1} − 2t_i + t_{i+1}`.
    pub fn strip(n: usize) -> Stencil {
        Stencil {
            pairs: (0..n.saturating_sub(1)).map(|i| (i, i + 1)).collect(),
            rows: (1..n.saturating_sub(1))
                .map(|i| vec![(i - 1, 1.0), (i, -2.0), (i + 1, 1.0)])
                .collect(),
        }
    }

    /// `‖D t‖` \[mm\].
    pub fn roughness(&self, t: &[f64]) -> f64 {
        self.rows
            .iter()
            .map(|r| r.iter().map(|&(k, c)| c * t[k]).sum::<f64>().powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// The rows of `D` with repeated indices added up (in the order they
    /// appear) and sorted by index: the nonzeros of [`Self::dense_rows`].
    fn merged_rows(&self) -> Vec<Vec<(usize, f64)>> {
        self.rows
            .iter()
            .map(|r| {
                let mut v: Vec<(usize, f64)> = Vec::with_capacity(r.len());
                let mut sorted = r.clone();
                sorted.sort_by_key(|e| e.0);
                for (k, c) in sorted {
                    match v.last_mut() {
                        Some(last) if last.0 == k => last.1 += c,
                        _ => v.push((k, 0.0 + c)),
                    }
                }
                v
            })
            .collect()
    }

    /// The rows of `D` as dense vectors of length `n`.
    fn dense_rows(&self, n: usize) -> Vec<Vec<f64>> {
        self.rows
            .iter()
            .map(|r| {
                let mut v = vec![0.0; n];
                for &(k, c) in r {
                    v[k] += c;
                }
                v
            })
            .collect()
    }
}

struct Problem<'a> {
    occ: &'a Occupant,
    lib: &'a MaterialLibrary,
    base: Design,
    shift_mm: Vec<f64>,
    lower_mm: Vec<f64>,
    lambda: f64,
    dens: f64,
    stencil: &'a Stencil,
}

struct Eval {
    point: SmoothPoint,
    flags: usize,
}

impl Problem<'_> {
    fn design_at(&self, t: &[f64]) -> Design {
        let mut d = self.base.clone();
        d.layers[0].thickness_m = t
            .iter()
            .zip(&self.shift_mm)
            .map(|(t, s)| (t - s) * 1e-3)
            .collect();
        d
    }
    fn solve(&self, t: &[f64]) -> Result<(ContactSystem, StaticSolution), ContactError> {
        let sys = ContactSystem::new(self.occ, &self.design_at(t), self.lib)?;
        let st = solve_static(&sys)?;
        Ok((sys, st))
    }
    fn forces(&self, t: &[f64]) -> Result<Vec<f64>, ContactError> {
        Ok(self.solve(t)?.1.column_forces_n)
    }
    fn eval(&self, t: &[f64]) -> Result<Eval, ContactError> {
        let (sys, st) = self.solve(t)?;
        let u = st.uniformity();
        let fl = st.flags(&sys, self.dens);
        let rough = self.stencil.roughness(t);
        let merit = misfit(&st.column_forces_n) + self.lambda * rough * rough;
        Ok(Eval {
            point: SmoothPoint {
                thickness_mm: t.to_vec(),
                column_forces_n: st.column_forces_n,
                pmr: u.pmr,
                cv: u.cv,
                roughness_mm: rough,
                merit,
            },
            flags: fl.tissue_bottoming_out.len()
                + fl.foam_densified.len()
                + fl.foam_fully_compressed.len(),
        })
    }
}

fn misfit(f: &[f64]) -> f64 {
    let mean = f.iter().sum::<f64>() / f.len() as f64;
    f.iter().map(|x| (x - mean).powi(2)).sum()
}

/// Runs the sequential QP on `design`'s upper layer.
pub fn smooth_design(
    occ: &Occupant,
    design: &Design,
    lib: &MaterialLibrary,
    opts: &SmoothOptions,
) -> Result<SmoothResult, SmoothError> {
    smooth_with_stencil(occ, design, lib, opts, &Stencil::strip(occ.n_columns()))
}

/// The sequential QP with the neighbours and roughness of `stencil` (over
/// the occupant's columns) in place of the strip's.
pub fn smooth_with_stencil(
    occ: &Occupant,
    design: &Design,
    lib: &MaterialLibrary,
    opts: &SmoothOptions,
    stencil: &Stencil,
) -> Result<SmoothResult, SmoothError> {
    if design.layers.is_empty() {
        return Err(SmoothError::NoUpperLayer);
    }
    let o = opts;
    if !(o.min_thickness_mm > 0.0
        && o.max_thickness_mm > o.min_thickness_mm
        && o.max_total_height_mm > 0.0)
    {
        return Err(SmoothError::Options(
            "need 0 < min_thickness_mm < max_thickness_mm and max_total_height_mm > 0".into(),
        ));
    }
    if !(o.lambda_n2_per_mm2 >= 0.0
        && o.initial_trust_mm > 0.0
        && o.min_trust_mm > 0.0
        && o.fd_step_mm > 0.0)
    {
        return Err(SmoothError::Options(
            "lambda ≥ 0 and positive trust radii and finite-difference step".into(),
        ));
    }
    if o.slope_limit_mm.is_some_and(|s| s.is_nan() || s <= 0.0) {
        return Err(SmoothError::Options(
            "slope_limit_mm must be positive".into(),
        ));
    }
    design.check(occ).map_err(ContactError::from)?;
    let n = occ.n_columns();
    let shaped = design.geometry == Geometry::Shaped;
    let shift_mm: Vec<f64> = (0..n)
        .map(|i| {
            if shaped {
                occ.columns[i].clearance_m * 1e3
            } else {
                0.0
            }
        })
        .collect();
    let th = design.thicknesses_m(occ);
    let t0: Vec<f64> = th[0].iter().map(|t| t * 1e3).collect();
    let lower_mm: Vec<f64> = (0..n)
        .map(|i| th.iter().skip(1).map(|l| l[i] * 1e3).sum())
        .collect();
    let pb = Problem {
        occ,
        lib,
        base: design.clone(),
        shift_mm: shift_mm.clone(),
        lower_mm,
        lambda: o.lambda_n2_per_mm2,
        dens: o.densification_strain,
        stencil,
    };
    let lo: Vec<f64> = (0..n)
        .map(|i| o.min_thickness_mm.max(shift_mm[i] + 1.0))
        .collect();
    let hi: Vec<f64> = (0..n)
        .map(|i| {
            o.max_thickness_mm
                .min(o.max_total_height_mm - pb.lower_mm[i])
        })
        .collect();
    let first = pb.eval(&t0)?;
    let initial = first.point.clone();
    // The roughness the result may not exceed (None: may trade it for uniformity).
    let max_roughness = (!o.allow_rougher).then_some(initial.roughness_mm);
    let mut cur = first;
    let mut trust = o.initial_trust_mm;
    let mut steps = Vec::new();
    let mut stop = SmoothStop::MaxIterations;
    let h = o.fd_step_mm;
    let mut jac: Option<Vec<Vec<f64>>> = None;
    for it in 1..=o.max_iterations {
        let t = cur.point.thickness_mm.clone();
        let f0 = cur.point.column_forces_n.clone();
        // J[i][j] = ∂F_i/∂t_j by forward differences (in parallel, deterministic).
        let j = match &jac {
            Some(j) => j.clone(),
            None => {
                let cols: Vec<Vec<f64>> = (0..n)
                    .into_par_iter()
                    .map(|jx| {
                        let mut tp = t.clone();
                        tp[jx] += h;
                        pb.forces(&tp)
                            .map(|fp| fp.iter().zip(&f0).map(|(a, b)| (a - b) / h).collect())
                    })
                    .collect::<Result<_, _>>()?;
                let j: Vec<Vec<f64>> = (0..n)
                    .map(|i| (0..n).map(|jx| cols[jx][i]).collect())
                    .collect();
                jac = Some(j.clone());
                j
            }
        };
        let qp = build_qp(
            &j,
            &f0,
            &t,
            &pb.lower_mm,
            &lo,
            &hi,
            o,
            trust,
            max_roughness,
            stencil,
        );
        let out = solve_qp(&qp)?;
        if !out.status.is_solved() {
            steps.push(SmoothStep {
                iteration: it,
                qp_status: out.status,
                trust_mm: trust,
                accepted: false,
                reason: out.status.describe().to_string(),
                pmr: f64::NAN,
                merit: f64::NAN,
            });
            stop = if out.status == QpStatus::Infeasible {
                SmoothStop::Infeasible
            } else {
                SmoothStop::QpFailed
            };
            break;
        }
        // Clip to the bounds (removes solver-tolerance overshoot).
        let trial: Vec<f64> = (0..n)
            .map(|i| (t[i] + out.x[i]).clamp(lo[i], hi[i]))
            .collect();
        let predicted = cur.point.merit - predicted_merit(&j, &f0, &t, &trial, pb.lambda, stencil);
        let ev = match pb.eval(&trial) {
            Ok(e) => e,
            Err(e) => {
                steps.push(SmoothStep {
                    iteration: it,
                    qp_status: out.status,
                    trust_mm: trust,
                    accepted: false,
                    reason: format!("re-simulation failed: {e}"),
                    pmr: f64::NAN,
                    merit: f64::NAN,
                });
                trust *= 0.5;
                if trust < o.min_trust_mm {
                    stop = SmoothStop::TrustRegionCollapsed;
                    break;
                }
                continue;
            }
        };
        let slope_ok = o.slope_limit_mm.is_none_or(|s| {
            stencil.pairs.iter().all(|&(a, b)| {
                ((trial[b] + pb.lower_mm[b]) - (trial[a] + pb.lower_mm[a])).abs() <= s + 1e-6
            })
        });
        let rougher =
            max_roughness.is_some_and(|r| ev.point.roughness_mm > r + ROUGHNESS_TOLERANCE_MM);
        let reason = if rougher {
            "the profile would get rougher"
        } else if ev
            .point
            .merit
            .partial_cmp(&cur.point.merit)
            .is_none_or(std::cmp::Ordering::is_ge)
        {
            "merit did not fall"
        } else if ev.point.pmr > cur.point.pmr {
            "PMR would rise"
        } else if ev.point.cv > cur.point.cv {
            "CV would rise"
        } else if ev.flags > cur.flags {
            "a static flag would be raised"
        } else if !slope_ok {
            "slope limit (after clipping)"
        } else {
            ""
        };
        let accepted = reason.is_empty();
        steps.push(SmoothStep {
            iteration: it,
            qp_status: out.status,
            trust_mm: trust,
            accepted,
            reason: reason.into(),
            pmr: ev.point.pmr,
            merit: ev.point.merit,
        });
        if accepted {
            let gain = cur.point.merit - ev.point.merit;
            let ratio = if predicted > 0.0 {
                gain / predicted
            } else {
                0.0
            };
            let step_max = (0..n).map(|i| (trial[i] - t[i]).abs()).fold(0.0, f64::max);
            let stalled = gain < o.stall_tolerance * cur.point.merit;
            cur = ev;
            jac = None;
            if ratio > 0.75 && step_max >= 0.99 * trust {
                trust = (2.0 * trust).min(4.0 * o.initial_trust_mm);
            } else if ratio < 0.25 {
                trust *= 0.5;
            }
            if stalled {
                stop = SmoothStop::Stalled;
                break;
            }
        } else {
            trust *= 0.5;
            if trust < o.min_trust_mm {
                stop = SmoothStop::TrustRegionCollapsed;
                break;
            }
        }
    }
    let design_out = if steps.iter().any(|s| s.accepted) {
        pb.design_at(&cur.point.thickness_mm)
    } else {
        design.clone()
    };
    Ok(SmoothResult {
        design: design_out,
        initial,
        final_point: cur.point,
        steps,
        stop,
        lower_bound_mm: lo,
        upper_bound_mm: hi,
    })
}

/// The linear model's merit at `trial`: `‖F + J(trial − t) − F̄‖² + λ‖D trial‖²`.
fn predicted_merit(
    j: &[Vec<f64>],
    f0: &[f64],
    t: &[f64],
    trial: &[f64],
    lambda: f64,
    stencil: &Stencil,
) -> f64 {
    let n = f0.len();
    let f: Vec<f64> = (0..n)
        .map(|i| f0[i] + (0..n).map(|k| j[i][k] * (trial[k] - t[k])).sum::<f64>())
        .collect();
    misfit(&f) + lambda * stencil.roughness(trial).powi(2)
}

#[allow(clippy::too_many_arguments)]
fn build_qp(
    j: &[Vec<f64>],
    f0: &[f64],
    t: &[f64],
    lower: &[f64],
    lo: &[f64],
    hi: &[f64],
    o: &SmoothOptions,
    trust: f64,
    max_roughness: Option<f64>,
    stencil: &Stencil,
) -> DenseQp {
    let n = f0.len();
    let mean = f0.iter().sum::<f64>() / n as f64;
    let r: Vec<f64> = f0.iter().map(|f| f - mean).collect();
    // The misfit is taken about the mean of the linearised forces:
    // ‖(I − 11ᵀ/n)(F + JΔ)‖², so Jc = (I − 11ᵀ/n) J.
    let jm: Vec<f64> = (0..n)
        .map(|k| (0..n).map(|i| j[i][k]).sum::<f64>() / n as f64)
        .collect();
    // Jcᵀ, row a holding column a of Jc, so that the sums below run over
    // contiguous memory (the same sums, in the same order, as over Jc).
    let jct: Vec<Vec<f64>> = (0..n)
        .map(|k| (0..n).map(|i| j[i][k] - jm[k]).collect())
        .collect();
    // Roughness rows (D₂ on a strip), dense for the constraints below and
    // as merged sparse rows for P and q: a zero coefficient adds nothing to
    // a sum, so the sparse sums equal the dense ones.
    let d2: Vec<Vec<f64>> = stencil.dense_rows(n);
    let sparse_d2: Vec<Vec<(usize, f64)>> = stencil.merged_rows();
    let lam = o.lambda_n2_per_mm2;
    // DᵀD and Dᵀ(D t), accumulated row by row in the rows' order.
    let mut dd = vec![vec![0.0; n]; n];
    let mut ddt = vec![0.0; n];
    for row in &sparse_d2 {
        let dt: f64 = row.iter().map(|&(k, c)| c * t[k]).sum();
        for &(a, ca) in row {
            ddt[a] += ca * dt;
            for &(b, cb) in row {
                dd[a][b] += ca * cb;
            }
        }
    }
    let mut p = vec![vec![0.0; n]; n];
    let mut q = vec![0.0; n];
    for a in 0..n {
        for b in a..n {
            let jj: f64 = jct[a].iter().zip(&jct[b]).map(|(x, y)| x * y).sum();
            let v = 2.0 * (jj + lam * dd[a][b]);
            p[a][b] = v;
            p[b][a] = v;
        }
        q[a] = 2.0 * (jct[a].iter().zip(&r).map(|(x, y)| x * y).sum::<f64>() + lam * ddt[a]);
    }
    let tr: f64 = (0..n).map(|a| p[a][a]).sum::<f64>() / n as f64;
    for (a, row) in p.iter_mut().enumerate() {
        row[a] += 1e-6 * tr + 1e-9;
    }
    let mut rows = Vec::new();
    let mut rhs = Vec::new();
    let unit = |k: usize, s: f64| {
        let mut v = vec![0.0; n];
        v[k] = s;
        v
    };
    for k in 0..n {
        rows.push(unit(k, 1.0));
        rhs.push((hi[k] - t[k]).min(trust));
        rows.push(unit(k, -1.0));
        rhs.push((t[k] - lo[k]).min(trust));
    }
    if let Some(s) = o.slope_limit_mm {
        for &(a, b) in &stencil.pairs {
            let dh = (t[b] + lower[b]) - (t[a] + lower[a]);
            let mut row = vec![0.0; n];
            row[b] = 1.0;
            row[a] = -1.0;
            rows.push(row.clone());
            rhs.push(s - dh);
            rows.push(row.iter().map(|x| -x).collect());
            rhs.push(s + dh);
        }
    }
    // No rougher than the given profile: ‖D₂Δ + D₂t‖ ≤ r, or D₂Δ = −D₂t when r = 0.
    let d2t: Vec<f64> = d2
        .iter()
        .map(|row| row.iter().zip(t).map(|(x, y)| x * y).sum())
        .collect();
    let (mut eq_rows, mut eq_rhs, mut norm_le) = (Vec::new(), Vec::new(), Vec::new());
    match max_roughness {
        Some(_) if d2.is_empty() => {} // two columns or fewer: no curvature to bound
        Some(r) if r <= ROUGHNESS_TOLERANCE_MM => {
            eq_rows = d2.clone();
            eq_rhs = d2t.iter().map(|v| -v).collect();
        }
        Some(r) => norm_le.push(NormBound {
            rows: d2.clone(),
            offset: d2t,
            bound: r,
        }),
        None => {}
    }
    DenseQp {
        p,
        q,
        eq_rows,
        eq_rhs,
        le_rows: rows,
        le_rhs: rhs,
        norm_le,
    }
}
