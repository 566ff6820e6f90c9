//! The SDIRK2 integrator of the contact equations of motion (docs/model.md §2.3).
//!
//! # Coordinates
//!
//! The equations are integrated in coordinates relative to the seat,
//! `y = x − x_s`. The compressions `δ` and the element forces depend only on
//! differences of positions, so they are unchanged, and the seat motion enters
//! as the inertial load `−m ẍ_s(t)` on every mass:
//!
//! ```text
//! M_Is1 ÿ1    = −K_b(y1 − y2) − C_b(ẏ1 − ẏ2) − M_Is1 (g + ẍ_s)
//! M_Is2 ÿ2    = Σ F_T,i + K_b(y1 − y2) + C_b(ẏ1 − ẏ2) − M_Is2 (g + ẍ_s)
//! m_U,i ÿ_U,i = N_U,i − F_T,i − m_U,i (g + ẍ_s)
//! m_L,i ÿ_L,i = N_L,i − N_U,i − m_L,i (g + ẍ_s)
//! δ_T,i = y_U,i − y2 − D_i,   δ_U,i = y_L,i − y_U,i,   δ_L,i = −y_L,i
//! ```
//!
//! This keeps the unknowns at millimetre scale even when the seat moves by
//! `a/ω² = 0.4 m` (0.25 Hz, 1 m/s²): integrating absolute coordinates would
//! turn a relative truncation error of the seat's motion into a compression
//! error, and through the tissue's 5·10⁴ N/m into newtons of force error.
//!
//! # Scheme
//!
//! The two-stage, L-stable, stiffly accurate SDIRK of order 2 (Alexander
//! 1977), `γ = 1 − 1/√2`:
//!
//! ```text
//! Y1      = y_n + γh f(t_n + γh, Y1)
//! y_{n+1} = y_n + (1−γ)h f(t_n + γh, Y1) + γh f(t_n + h, y_{n+1})
//! ```
//!
//! Both stages are implicit and the start-of-step force `f(t_n)` is never
//! used. That matters here: with unilateral contacts the force at `t_n` may
//! vanish within the step, and a scheme that uses it explicitly (the
//! trapezoidal stage of TR-BDF2, or Newmark/HHT with `a_n`) injects it
//! anyway (TR-BDF2 bounces a 1.5 g cushion piece off the seat at three times
//! its impact speed; docs/integrator.md). For the second-order system each
//! stage reads `y = Y + γh·v`, `v = V + γh·a` with known `Y, V`, so it is
//! solved for the positions alone by Newton on
//!
//! ```text
//! J = M/(γh)² + Σ_e (k_e + c_e/(γh)) B_e B_eᵀ + (K_b + C_b/(γh)) B_b B_bᵀ
//! ```
//!
//! (symmetric positive definite). Every column is a chain hanging off the
//! pelvis, so its ≤ 2 pieces are condensed out exactly and the Newton step
//! reduces to a 2×2 solve for `(Δy1, Δy2)`: O(columns) per iteration,
//! without allocation.
//!
//! # Contact switches
//!
//! An element that closes (`δ` crossing 0 upward) starts pushing with its
//! dashpot force `c δ̇ > 0` at once: the right-hand side jumps. An implicit
//! stage across the jump may have no solution at all, and a step across it
//! is only first-order accurate. So the elements open at the start of a step
//! are held open for the whole step (each stage then solves the smooth
//! pre-closing equations); if one of them ends the step closed, the closing
//! is located by the bracketed Newton of [`crate::numerics::root`] on the
//! step length, using `dδ_end/dh ≈ δ̇_end`, to `|δ| ≤` [`EVENT_LANDING_M`]
//! (a located closing is a converged root; any other status halves the
//! step), the step is cut there,
//! and the next step starts from the right limit of the forces (the closed
//! element pushing with `c δ̇`). Openings (the force `elastic + viscous`
//! falling to zero before `δ` does) are continuous in the force and need no
//! location. A stage whose Newton iteration fails is retried with half the
//! step, down to [`MIN_STEP_S`]; below that the run stops with an error.

pub use super::dynamics_error::IntegrationFailure;
use super::elements::{push_only, tissue_force, ElementForce};
use super::fast_law::FastLaw;
use super::statics::StaticSolution;
use super::system::{ContactSystem, MAX_LAYERS};
use crate::numerics::root::{newton_bracketed, RootSettings};
use crate::occupant::tissue::TISSUE_LINEAR_FROM;
use crate::occupant::GRAVITY;
use std::f64::consts::SQRT_2;

/// SDIRK2 coefficient and first stage node, `γ = 1 − 1/√2`.
pub const GAMMA: f64 = 1.0 - 1.0 / SQRT_2;

/// Newton convergence: largest position correction \[m\].
pub const NEWTON_TOL_M: f64 = 1e-11;
/// Newton iterations before a stage is declared failed.
pub const NEWTON_MAX_ITER: usize = 30;
/// Smallest step the integrator halves down to before it gives up \[s\].
pub const MIN_STEP_S: f64 = 1e-10;
/// A closing element is located to `|δ| ≤ EVENT_LANDING_M` \[m\].
pub const EVENT_LANDING_M: f64 = 1e-10;
/// Most trial steps spent locating one closing.
const LOCATE_MAX_ITER: usize = 40;
/// Most located closings within one grid interval (a chattering guard).
const MAX_EVENTS_PER_INTERVAL: usize = 10_000;
/// Most substeps within one grid interval (a hang guard).
const MAX_SUBSTEPS_PER_INTERVAL: usize = 100_000;

/// Seat acceleration `ẍ_s(t)` \[m/s²\].
pub trait SeatInput {
    /// Seat acceleration at time `t_s` \[s\], in m/s².
    fn accel_ms2(&self, t_s: f64) -> f64;
}

/// Harmonic seat input `ẍ_s = a sin ωt`.
#[derive(Debug, Clone, Copy)]
pub struct HarmonicInput {
    /// Amplitude `a` \[m/s²\].
    pub amplitude_ms2: f64,
    /// Circular frequency `ω` \[rad/s\].
    pub omega_rad_s: f64,
}

impl SeatInput for HarmonicInput {
    #[inline]
    fn accel_ms2(&self, t_s: f64) -> f64 {
        self.amplitude_ms2 * (self.omega_rad_s * t_s).sin()
    }
}

/// Sampled seat input: samples every `dt_s`, linear between samples, held
/// at the last sample beyond the end.
#[derive(Debug, Clone, Copy)]
pub struct SampledInput<'a> {
    /// Samples `ẍ_s(k dt)` \[m/s²\].
    pub samples_ms2: &'a [f64],
    /// Sample interval \[s\].
    pub dt_s: f64,
}

impl SeatInput for SampledInput<'_> {
    #[inline]
    fn accel_ms2(&self, t_s: f64) -> f64 {
        let n = self.samples_ms2.len();
        if n == 0 {
            return 0.0;
        }
        let u = (t_s / self.dt_s).max(0.0);
        let k = u.floor();
        let i = k as usize;
        if i + 1 >= n {
            return self.samples_ms2[n - 1];
        }
        let w = u - k;
        self.samples_ms2[i] * (1.0 - w) + self.samples_ms2[i + 1] * w
    }
}

/// The state at one instant, in seat-relative coordinates, with what the
/// drivers record there.
///
/// Degrees of freedom: `[y1, y2, pieces of column 1 (top first), pieces of column 2, …]`.
#[derive(Debug, Clone)]
pub struct Snapshot {
    /// Time \[s\].
    pub t_s: f64,
    /// Positions relative to the seat `y = x − x_s` \[m\].
    pub y_m: Vec<f64>,
    /// Velocities relative to the seat [m/s].
    pub v_ms: Vec<f64>,
    /// Accelerations relative to the seat \[m/s²\].
    pub a_ms2: Vec<f64>,
    /// Contact force per column `F_T,i` \[N\].
    pub column_force_n: Vec<f64>,
    /// Seat acceleration `ẍ_s(t)` \[m/s²\].
    pub seat_accel_ms2: f64,
    /// Largest tissue compression ratio `δ_T/T⁰` over the columns.
    pub max_tissue_ratio: f64,
}

impl Snapshot {
    fn zeros(n_dof: usize, n_cols: usize) -> Snapshot {
        Snapshot {
            t_s: 0.0,
            y_m: vec![0.0; n_dof],
            v_ms: vec![0.0; n_dof],
            a_ms2: vec![0.0; n_dof],
            column_force_n: vec![0.0; n_cols],
            seat_accel_ms2: 0.0,
            max_tissue_ratio: 0.0,
        }
    }

    /// Absolute pelvis acceleration `ẍ2 = ÿ2 + ẍ_s` \[m/s²\].
    #[inline]
    pub fn pelvis_accel_ms2(&self) -> f64 {
        self.a_ms2[1] + self.seat_accel_ms2
    }

    /// Total contact force `Σ F_T,i` \[N\].
    #[inline]
    pub fn total_force_n(&self) -> f64 {
        self.column_force_n.iter().sum()
    }

    fn copy_from(&mut self, o: &Snapshot) {
        self.t_s = o.t_s;
        self.y_m.copy_from_slice(&o.y_m);
        self.v_ms.copy_from_slice(&o.v_ms);
        self.a_ms2.copy_from_slice(&o.a_ms2);
        self.column_force_n.copy_from_slice(&o.column_force_n);
        self.seat_accel_ms2 = o.seat_accel_ms2;
        self.max_tissue_ratio = o.max_tissue_ratio;
    }
}

/// Elements per column: tissue plus up to two pieces.
const NE: usize = MAX_LAYERS + 1;

/// Counters of the work done.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepCounters {
    /// Accepted substeps.
    pub steps: usize,
    /// Newton iterations (both stages).
    pub newton_iterations: usize,
    /// Substeps rejected for Newton failure.
    pub newton_failures: usize,
    /// Contact closings located.
    pub events: usize,
    /// Extra steps spent locating events.
    pub event_retries: usize,
    /// Steps halved because a closing could not be located in them.
    pub location_failures: usize,
}

/// The SDIRK2 stepper with all its workspace (allocated once).
pub struct Stepper<'a> {
    sys: &'a ContactSystem,
    /// First DOF index of each column's pieces.
    offset: Vec<usize>,
    /// Mass of each DOF \[kg\].
    mass: Vec<f64>,
    /// The materials' laws, specialised for speed (same formula as the library's).
    laws: Vec<FastLaw>,
    n_dof: usize,
    // Workspace.
    yb: Vec<f64>,
    vb: Vec<f64>,
    dy: Vec<f64>,
    res: Vec<f64>,
    fnet: Vec<f64>,
    fe: Vec<[f64; NE]>,
    ke: Vec<[f64; NE]>,
    ce: Vec<[f64; NE]>,
    cw: Vec<[f64; MAX_LAYERS]>,
    s_g: Snapshot,
    s_1: Snapshot,
    /// Elements open at the start of the step being taken: they are held open
    /// for the whole step (the smooth pre-closing equations), so each stage's
    /// residual is continuous; a closing is then located and the step split.
    frozen: Vec<[bool; NE]>,
    /// Work counters.
    pub counters: StepCounters,
}

#[inline]
fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

impl<'a> Stepper<'a> {
    /// A stepper for `sys`.
    pub fn new(sys: &'a ContactSystem) -> Stepper<'a> {
        let n_cols = sys.n_columns();
        let mut offset = Vec::with_capacity(n_cols);
        let mut mass = vec![sys.m_is1_kg, sys.m_is2_kg];
        for col in &sys.columns {
            offset.push(mass.len());
            for p in col.pieces() {
                mass.push(p.mass_kg);
            }
        }
        let n_dof = mass.len();
        Stepper {
            sys,
            offset,
            mass,
            laws: sys.materials.iter().map(|m| FastLaw::new(&m.law)).collect(),
            n_dof,
            yb: vec![0.0; n_dof],
            vb: vec![0.0; n_dof],
            dy: vec![0.0; n_dof],
            res: vec![0.0; n_dof],
            fnet: vec![0.0; n_dof],
            fe: vec![[0.0; NE]; n_cols],
            ke: vec![[0.0; NE]; n_cols],
            ce: vec![[0.0; NE]; n_cols],
            cw: vec![[0.0; MAX_LAYERS]; n_cols],
            s_g: Snapshot::zeros(n_dof, n_cols),
            s_1: Snapshot::zeros(n_dof, n_cols),
            frozen: vec![[false; NE]; n_cols],
            counters: StepCounters::default(),
        }
    }

    /// Degrees of freedom.
    pub fn n_dof(&self) -> usize {
        self.n_dof
    }

    /// First DOF index of column `i`'s pieces.
    pub fn offset(&self, i: usize) -> usize {
        self.offset[i]
    }

    /// Compression `δ` \[m\] and rate `δ̇` [m/s] of element `e` (0 tissue, `j+1`
    /// piece `j`) of column `i`.
    #[inline]
    fn delta(&self, y: &[f64], v: &[f64], i: usize, e: usize) -> (f64, f64) {
        let col = &self.sys.columns[i];
        let n = col.n_pieces;
        let o = self.offset[i];
        let (yu, vu) = if e == 0 {
            (y[1], v[1])
        } else {
            (y[o + e - 1], v[o + e - 1])
        };
        let (yl, vl) = if e < n {
            (y[o + e], v[o + e])
        } else {
            (0.0, 0.0)
        };
        let clear = if e == 0 { col.clearance_m } else { 0.0 };
        (yl - yu - clear, vl - vu)
    }

    /// Element forces and tangents at `(y, v)` into `fe, ke, ce`, net forces
    /// into `fnet`, contact forces into `col_force`. With `right_limit`, an
    /// element at `|δ| ≤ EVENT_LANDING_M` that is closing (`δ̇ > 0`) is taken
    /// as just closed. Returns the largest tissue compression ratio.
    /// With `freeze`, the elements marked in `frozen` exert no force.
    fn eval(
        &mut self,
        y: &[f64],
        v: &[f64],
        right_limit: bool,
        freeze: bool,
        col_force: &mut [f64],
    ) -> f64 {
        let sys = self.sys;
        for x in self.fnet.iter_mut() {
            *x = 0.0;
        }
        let mut max_ratio = f64::NEG_INFINITY;
        for (i, col) in sys.columns.iter().enumerate() {
            let n = col.n_pieces;
            let o = self.offset[i];
            for e in 0..=n {
                let (mut d, rate) = self.delta(y, v, i, e);
                if right_limit && d <= 0.0 && d > -EVENT_LANDING_M && rate > 0.0 {
                    d = f64::MIN_POSITIVE;
                }
                let ef = if freeze && self.frozen[i][e] {
                    ElementForce::default()
                } else if e == 0 {
                    max_ratio = max_ratio.max(d / col.tissue.thickness_m);
                    tissue_force(col, d, rate)
                } else {
                    let p = &col.pieces[e - 1];
                    let (sg, dsg) = self.laws[p.material].stress_and_tangent(d / p.thickness_m);
                    push_only(
                        d,
                        col.area_m2 * sg,
                        col.area_m2 * dsg / p.thickness_m,
                        p.damping_ns_per_m,
                        rate,
                    )
                };
                self.fe[i][e] = ef.force_n;
                self.ke[i][e] = ef.stiffness_n_per_m;
                self.ce[i][e] = ef.damping_ns_per_m;
                // The element pushes its upper node up and its lower node down.
                if e == 0 {
                    self.fnet[1] += ef.force_n;
                } else {
                    self.fnet[o + e - 1] += ef.force_n;
                }
                if e < n {
                    self.fnet[o + e] -= ef.force_n;
                }
            }
            col_force[i] = self.fe[i][0];
        }
        let fb = sys.k_b_n_per_m * (y[0] - y[1]) + sys.c_b_ns_per_m * (v[0] - v[1]);
        self.fnet[0] -= fb;
        self.fnet[1] += fb;
        max_ratio
    }

    /// Accelerations, contact forces and seat acceleration of `snap` from its
    /// positions and velocities.
    pub fn refresh(&mut self, snap: &mut Snapshot, input: &impl SeatInput, right_limit: bool) {
        let as_t = input.accel_ms2(snap.t_s);
        snap.seat_accel_ms2 = as_t;
        snap.max_tissue_ratio = self.eval(
            &snap.y_m,
            &snap.v_ms,
            right_limit,
            false,
            &mut snap.column_force_n,
        );
        for k in 0..self.n_dof {
            snap.a_ms2[k] = self.fnet[k] / self.mass[k] - GRAVITY - as_t;
        }
    }

    /// A snapshot at time `t_s` with the given positions and velocities
    /// (accelerations and forces computed).
    pub fn snapshot(
        &mut self,
        t_s: f64,
        y_m: &[f64],
        v_ms: &[f64],
        input: &impl SeatInput,
    ) -> Snapshot {
        let mut s = Snapshot::zeros(self.n_dof, self.sys.n_columns());
        s.t_s = t_s;
        s.y_m.copy_from_slice(y_m);
        s.v_ms.copy_from_slice(v_ms);
        self.refresh(&mut s, input, true);
        s
    }

    /// Solves `J Δy = −res` by condensing every column onto the pelvis.
    /// `z = k + c/(dh)` per element, `m/(dh)²` on the diagonal.
    fn condensed_solve(&mut self, inv_dh: f64) {
        let sys = self.sys;
        let inv_dh2 = inv_dh * inv_dh;
        let zb = sys.k_b_n_per_m + sys.c_b_ns_per_m * inv_dh;
        let mut j22 = self.mass[1] * inv_dh2 + zb;
        let mut rhs2 = -self.res[1];
        for (i, col) in sys.columns.iter().enumerate() {
            let z0 = self.ke[i][0] + self.ce[i][0] * inv_dh;
            j22 += z0;
            let o = self.offset[i];
            match col.n_pieces {
                0 => {}
                1 => {
                    let z1 = self.ke[i][1] + self.ce[i][1] * inv_dh;
                    let a11 = self.mass[o] * inv_dh2 + z0 + z1;
                    let u = -self.res[o] / a11;
                    let w = z0 / a11;
                    j22 -= z0 * w;
                    rhs2 += z0 * u;
                    self.cw[i] = [u, w];
                }
                _ => {
                    let z1 = self.ke[i][1] + self.ce[i][1] * inv_dh;
                    let z2 = self.ke[i][2] + self.ce[i][2] * inv_dh;
                    let a11 = self.mass[o] * inv_dh2 + z0 + z1;
                    let a22 = self.mass[o + 1] * inv_dh2 + z1 + z2;
                    let det = a11 * a22 - z1 * z1;
                    let (r0, r1) = (-self.res[o], -self.res[o + 1]);
                    // Δp = A⁻¹(−r) + A⁻¹ e0 z0 Δy2, A⁻¹ = [a22 z1; z1 a11]/det.
                    let u0 = (a22 * r0 + z1 * r1) / det;
                    let u1 = (z1 * r0 + a11 * r1) / det;
                    let w0 = z0 * a22 / det;
                    let w1 = z0 * z1 / det;
                    j22 -= z0 * w0;
                    rhs2 += z0 * u0;
                    self.cw[i] = [u0, w0];
                    // Stash the lower piece's coefficients in dy until Δy2 is known.
                    self.dy[o + 1] = u1;
                    self.res[o + 1] = w1;
                }
            }
        }
        let j11 = self.mass[0] * inv_dh2 + zb;
        let rhs1 = -self.res[0];
        // [j11 −zb; −zb j22] [Δy1; Δy2] = [rhs1; rhs2]
        let det = j11 * j22 - zb * zb;
        let d1 = (j22 * rhs1 + zb * rhs2) / det;
        let d2 = (zb * rhs1 + j11 * rhs2) / det;
        self.dy[0] = d1;
        self.dy[1] = d2;
        for (i, col) in sys.columns.iter().enumerate() {
            let o = self.offset[i];
            match col.n_pieces {
                0 => {}
                1 => self.dy[o] = self.cw[i][0] + self.cw[i][1] * d2,
                _ => {
                    self.dy[o] = self.cw[i][0] + self.cw[i][1] * d2;
                    self.dy[o + 1] += self.res[o + 1] * d2;
                }
            }
        }
    }

    /// Solves one implicit stage `y = Y + dh v`, `v = V + dh a` (with `Y, V`
    /// in `yb, vb`) at time `out.t_s`, starting from the positions already in
    /// `out.y_m`. Fills `out`. Returns false if Newton failed.
    fn stage(&mut self, dh: f64, input: &impl SeatInput, out: &mut Snapshot) -> bool {
        let inv_dh = 1.0 / dh;
        let as_t = input.accel_ms2(out.t_s);
        out.seat_accel_ms2 = as_t;
        let mut prev = f64::INFINITY;
        for it in 0..NEWTON_MAX_ITER {
            self.counters.newton_iterations += 1;
            for k in 0..self.n_dof {
                let v = (out.y_m[k] - self.yb[k]) * inv_dh;
                out.v_ms[k] = v;
                out.a_ms2[k] = (v - self.vb[k]) * inv_dh;
            }
            let ratio = {
                // Split borrows: eval needs &mut self and the snapshot's slices.
                let (y, v) = (std::mem::take(&mut out.y_m), std::mem::take(&mut out.v_ms));
                let r = self.eval(&y, &v, false, true, &mut out.column_force_n);
                out.y_m = y;
                out.v_ms = v;
                r
            };
            out.max_tissue_ratio = ratio;
            for k in 0..self.n_dof {
                self.res[k] = self.mass[k] * (out.a_ms2[k] + GRAVITY + as_t) - self.fnet[k];
            }
            self.condensed_solve(inv_dh);
            let step = max_abs(&self.dy);
            if !step.is_finite() {
                return false;
            }
            for k in 0..self.n_dof {
                out.y_m[k] += self.dy[k];
            }
            if step <= NEWTON_TOL_M {
                // Velocities and accelerations consistent with the final positions;
                // forces from the last evaluation (off by at most k·NEWTON_TOL_M).
                for k in 0..self.n_dof {
                    let v = (out.y_m[k] - self.yb[k]) * inv_dh;
                    out.v_ms[k] = v;
                    out.a_ms2[k] = (v - self.vb[k]) * inv_dh;
                }
                return true;
            }
            // Diverging after a few iterations: give up early, the caller halves the step.
            if it >= 8 && step > prev {
                return false;
            }
            prev = step;
        }
        false
    }

    /// One SDIRK2 step of length `h` from `s0` into `self.s_1` (first stage
    /// in `self.s_g`). Returns false if a stage failed.
    fn try_step(&mut self, s0: &Snapshot, h: f64, input: &impl SeatInput) -> bool {
        let dh = GAMMA * h;
        let n = self.n_dof;
        for (i, col) in self.sys.columns.iter().enumerate() {
            for e in 0..=col.n_pieces {
                self.frozen[i][e] = self.delta(&s0.y_m, &s0.v_ms, i, e).0 < -EVENT_LANDING_M;
            }
        }
        // Stage 1 at t + γh: y1 = y_n + γh v1, v1 = v_n + γh a1.
        let mut sg = std::mem::replace(&mut self.s_g, Snapshot::zeros(0, 0));
        sg.t_s = s0.t_s + dh;
        for k in 0..n {
            self.yb[k] = s0.y_m[k];
            self.vb[k] = s0.v_ms[k];
            sg.y_m[k] = s0.y_m[k] + dh * s0.v_ms[k] + 0.5 * dh * dh * s0.a_ms2[k];
        }
        let ok = self.stage(dh, input, &mut sg);
        if !ok {
            self.s_g = sg;
            return false;
        }
        // Stage 2 at t + h: y = y_n + (1−γ)h v1 + γh v, v = v_n + (1−γ)h a1 + γh a.
        let mut s1 = std::mem::replace(&mut self.s_1, Snapshot::zeros(0, 0));
        s1.t_s = s0.t_s + h;
        let h2 = (1.0 - GAMMA) * h;
        for k in 0..n {
            self.yb[k] = s0.y_m[k] + h2 * sg.v_ms[k];
            self.vb[k] = s0.v_ms[k] + h2 * sg.a_ms2[k];
            s1.y_m[k] = sg.y_m[k] + h2 * sg.v_ms[k] + 0.5 * h2 * h2 * sg.a_ms2[k];
        }
        let ok = self.stage(dh, input, &mut s1);
        self.s_g = sg;
        self.s_1 = s1;
        ok
    }

    /// Earliest closing in the step just taken (`s0` → `s_g` → `s_1`):
    /// `(fraction of h, column, element)`.
    fn first_closing(&self, s0: &Snapshot) -> Option<(f64, usize, usize)> {
        let mut best: Option<(f64, usize, usize)> = None;
        for (i, col) in self.sys.columns.iter().enumerate() {
            for e in 0..=col.n_pieces {
                let (d0, _) = self.delta(&s0.y_m, &s0.v_ms, i, e);
                if d0 >= -EVENT_LANDING_M {
                    continue;
                }
                let (dg, _) = self.delta(&self.s_g.y_m, &self.s_g.v_ms, i, e);
                let (d1, _) = self.delta(&self.s_1.y_m, &self.s_1.v_ms, i, e);
                let theta = if dg > EVENT_LANDING_M {
                    GAMMA * (-d0) / (dg - d0)
                } else if d1 > EVENT_LANDING_M {
                    if dg < 0.0 {
                        GAMMA + (1.0 - GAMMA) * (-dg) / (d1 - dg)
                    } else {
                        GAMMA
                    }
                } else {
                    continue;
                };
                if best.is_none_or(|b| theta < b.0) {
                    best = Some((theta, i, e));
                }
            }
        }
        best
    }

    /// Integrates `cur` to `t_end`, calling `visit(s0, s_γ, s_1)` for every
    /// accepted substep. `cur` ends at `t_end` exactly.
    pub fn advance<F>(
        &mut self,
        cur: &mut Snapshot,
        t_end: f64,
        input: &impl SeatInput,
        visit: &mut F,
    ) -> Result<(), IntegrationFailure>
    where
        F: FnMut(&Snapshot, &Snapshot, &Snapshot),
    {
        let span = t_end - cur.t_s;
        if span <= 0.0 {
            return Ok(());
        }
        let mut h_try = span;
        let mut events = 0usize;
        let mut substeps = 0usize;
        loop {
            substeps += 1;
            if substeps > MAX_SUBSTEPS_PER_INTERVAL {
                return Err(IntegrationFailure::TooManySubsteps {
                    t_s: cur.t_s,
                    limit: MAX_SUBSTEPS_PER_INTERVAL,
                });
            }
            let remaining = t_end - cur.t_s;
            let (h, is_last) = if h_try >= remaining * (1.0 - 1e-12) {
                (remaining, true)
            } else {
                (h_try, false)
            };
            if !self.try_step(cur, h, input) {
                self.counters.newton_failures += 1;
                h_try = 0.5 * h;
                if h_try < MIN_STEP_S {
                    return Err(IntegrationFailure::NewtonFailed {
                        t_s: cur.t_s,
                        step_s: h_try,
                    });
                }
                continue;
            }
            let mut landed = false;
            if let Some((theta, i, e)) = self.first_closing(cur) {
                if events >= MAX_EVENTS_PER_INTERVAL {
                    return Err(IntegrationFailure::TooManyEvents {
                        t_s: cur.t_s,
                        limit: MAX_EVENTS_PER_INTERVAL,
                    });
                }
                {
                    if self.locate(cur, h, theta, i, e, input) {
                        landed = true;
                        events += 1;
                        self.counters.events += 1;
                    } else {
                        // Location failed: retry with half the step, so the
                        // closing falls in a shorter one.
                        self.counters.location_failures += 1;
                        h_try = 0.5 * h;
                        if h_try < MIN_STEP_S {
                            return Err(IntegrationFailure::EventNotLocated {
                                t_s: cur.t_s,
                                min_step_s: MIN_STEP_S,
                            });
                        }
                        continue;
                    }
                }
            }
            self.counters.steps += 1;
            visit(cur, &self.s_g, &self.s_1);
            cur.copy_from(&self.s_1);
            if landed {
                // Restart from the right limit of the forces: the closed element pushes.
                self.refresh(cur, input, true);
                if t_end - cur.t_s <= 1e-12 * span {
                    cur.t_s = t_end;
                    return Ok(());
                }
            } else if is_last {
                cur.t_s = t_end;
                return Ok(());
            } else {
                h_try = (2.0 * h).min(span);
            }
        }
    }

    /// Retakes the step from `s0` to land on the closing of element `e` of
    /// column `i`, first guessed at fraction `theta` of `h`. On success the
    /// landed step is in `s_g, s_1`.
    ///
    /// The landing step length solves `δ_end(h_c) = 0` on the bracket
    /// `[0, h_hi]` (`δ < 0` at the start, `> 0` at `h_hi`) with the root finder
    /// of [`crate::numerics::root`]: Newton with `dδ_end/dh_c ≈ δ̇_end`, kept
    /// inside the bracket, bisection when it leaves it or when the bracket has
    /// not halved in two tries, to `|δ_end| ≤ EVENT_LANDING_M`. Any other
    /// status (or a failed trial step) returns false, and the caller retries
    /// with half the step.
    fn locate(
        &mut self,
        s0: &Snapshot,
        h: f64,
        theta: f64,
        i: usize,
        e: usize,
        input: &impl SeatInput,
    ) -> bool {
        let (d_g, _) = self.delta(&self.s_g.y_m, &self.s_g.v_ms, i, e);
        let hi = if d_g > 0.0 { GAMMA * h } else { h };
        let settings = RootSettings {
            f_tol: EVENT_LANDING_M,
            x_tol: 0.0,
            max_iterations: LOCATE_MAX_ITER,
            x_max: h,
            growth: 1.0,
            min_growth_step: MIN_STEP_S,
            bisect_when_slow: true,
        };
        let mut failed = false;
        let landing = |hc: f64| {
            self.counters.event_retries += 1;
            if failed || hc < MIN_STEP_S || !self.try_step(s0, hc, input) {
                failed = true;
                return (f64::NAN, f64::NAN);
            }
            self.delta(&self.s_1.y_m, &self.s_1.v_ms, i, e)
        };
        let r = newton_bracketed(landing, (theta * h).clamp(1e-6 * h, hi), 0.0, hi, &settings);
        !failed && r.converged()
    }
}

/// Static state as a DOF vector `[x1, x2, pieces…]` (seat at 0, so relative = absolute at t = 0).
pub(crate) fn static_positions(
    sys: &ContactSystem,
    st: &StaticSolution,
    stepper: &Stepper,
) -> Vec<f64> {
    let mut y = vec![0.0; stepper.n_dof()];
    y[0] = st.x1_m;
    y[1] = st.x2_m;
    for (i, col) in sys.columns.iter().enumerate() {
        let o = stepper.offset(i);
        let n = col.n_pieces;
        y[o..o + n].copy_from_slice(&st.piece_position_m[i][..n]);
    }
    y
}

/// Tissue compression ratio at which the law is continued linearly
/// (docs/model.md §2.1): reaching it flags tissue bottoming out.
pub const BOTTOMING_RATIO: f64 = TISSUE_LINEAR_FROM;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::statics::solve_static;
    use crate::io::defaults::reference_design;

    #[test]
    fn sampled_input_is_linear_between_samples_and_held_after() {
        let s = [0.0, 2.0, -1.0];
        let u = SampledInput {
            samples_ms2: &s,
            dt_s: 0.5,
        };
        assert_eq!(u.accel_ms2(0.0), 0.0);
        assert!((u.accel_ms2(0.25) - 1.0).abs() < 1e-15);
        assert!((u.accel_ms2(0.75) - 0.5).abs() < 1e-15);
        assert_eq!(u.accel_ms2(3.0), -1.0);
        assert_eq!(
            SampledInput {
                samples_ms2: &[],
                dt_s: 1.0
            }
            .accel_ms2(1.0),
            0.0
        );
    }

    /// From the static state under a constant seat acceleration `a0`, the
    /// motion settles to the static state under gravity `g + a0`: the total
    /// contact force tends to `(M_Is1 + M_Is2)(g + a0)`.
    #[test]
    fn constant_seat_acceleration_raises_the_load_by_the_inertia() {
        let occ = crate::io::defaults::reference_occupant();
        let lib = crate::io::defaults::embedded_library();
        let d = reference_design("shaped-2mat").unwrap();
        let sys = ContactSystem::new(&occ, &d, &lib).unwrap();
        let st = solve_static(&sys).unwrap();
        let a0 = 2.0;
        let samples = [a0; 2];
        let input = SampledInput {
            samples_ms2: &samples,
            dt_s: 10.0,
        };
        let mut stepper = Stepper::new(&sys);
        let mut y = vec![st.x1_m, st.x2_m];
        for p in &st.piece_position_m {
            y.extend_from_slice(&p[..sys.n_layers]);
        }
        let v = vec![0.0; y.len()];
        let mut cur = stepper.snapshot(0.0, &y, &v, &input);
        for k in 1..=2000 {
            stepper
                .advance(&mut cur, k as f64 * 2e-3, &input, &mut |_, _, _| {})
                .unwrap();
        }
        let expect = (sys.m_is1_kg + sys.m_is2_kg) * (GRAVITY + a0);
        // The cushion pieces' own inertia is carried below the contact, so the
        // contact force is the body's alone.
        assert!(
            (cur.total_force_n() - expect).abs() < 1e-6 * expect,
            "{} vs {expect}",
            cur.total_force_n()
        );
        assert!(stepper.counters.newton_failures == 0 && stepper.counters.steps >= 2000);
    }
}
