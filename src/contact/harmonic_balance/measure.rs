//! The output quantities of a periodic solution: the contact force of every
//! column sampled finely over one period from the displacement series.

use super::fourier::{cos_index, real_coefficients, Aft};
use super::model::{element_laws, ElementLaw};
use crate::contact::elements::push_only;
use crate::contact::fast_law::ElasticTable;
use crate::contact::integrator::BOTTOMING_RATIO;
use crate::contact::system::ContactSystem;
use num_complex::Complex64;

/// Least number of samples per period of the output quantities.
pub const OUTPUT_SAMPLES: usize = 256;

/// Contact-force statistics of one periodic solution.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnForces {
    /// Per column first harmonic \[N\].
    pub first: Vec<f64>,
    /// Per column amplitudes of harmonics `1..=H` \[N\].
    pub harmonics: Vec<Vec<f64>>,
    /// Per column max \[N\].
    pub max: Vec<f64>,
    /// Per column min \[N\].
    pub min: Vec<f64>,
    /// Per column mean \[N\].
    pub mean: Vec<f64>,
    /// Whether any tissue compression ratio reached 0.95.
    pub bottoming: bool,
    /// Largest tissue compression ratio `δ_T / T⁰` over the columns and the period \[-\].
    pub max_ratio: f64,
}

/// Evaluates contact forces of solutions with `H` harmonics.
pub struct Measure {
    aft: Aft,
    h: usize,
    /// The tissue laws as tables and, per column, (table, scale, 1/T⁰, dashpot),
    /// built at the first use.
    tissue: Option<(Vec<ElasticTable>, Vec<ElementLaw>)>,
}

impl Measure {
    /// For `H` harmonics, sampled on `max(OUTPUT_SAMPLES, 4H + 2)` points (a power of two).
    pub fn new(h: usize) -> Measure {
        let n = super::fourier::samples_for(h, OUTPUT_SAMPLES);
        Measure {
            aft: Aft::new(h, n),
            h,
            tissue: None,
        }
    }

    /// The tissue (contact) forces of the solution `x` (layout of
    /// [`super::model::HbModel`], `offset` the first DOF of each column) at `ω`.
    pub fn column_forces(
        &mut self,
        sys: &ContactSystem,
        x: &[f64],
        offset: &[usize],
        omega: f64,
    ) -> ColumnForces {
        let h = self.h;
        let l = 2 * h + 1;
        let (tables, tissue) = self.tissue.get_or_insert_with(|| {
            let (tables, laws) = element_laws(sys);
            let mut per = Vec::with_capacity(sys.n_columns());
            let mut k = 0;
            for col in &sys.columns {
                per.push(laws[k]);
                k += 1 + col.n_pieces;
            }
            (tables, per)
        });
        let n = self.aft.samples;
        let (mut y2, mut v2) = (vec![0.0; n], vec![0.0; n]);
        let (mut yp, mut vp) = (vec![0.0; n], vec![0.0; n]);
        self.aft.sample_time(&x[l..2 * l], omega, &mut y2, &mut v2);
        let nc = sys.n_columns();
        let mut out = ColumnForces {
            first: vec![0.0; nc],
            harmonics: vec![vec![0.0; h]; nc],
            max: vec![0.0; nc],
            min: vec![0.0; nc],
            mean: vec![0.0; nc],
            bottoming: false,
            max_ratio: 0.0,
        };
        let mut f = vec![0.0; n];
        let zero = vec![0.0; n];
        let mut spec = vec![Complex64::new(0.0, 0.0); h + 1];
        let mut dummy = spec.clone();
        let mut coef = vec![0.0; l];
        for (i, col) in sys.columns.iter().enumerate() {
            if col.n_pieces > 0 {
                let o = offset[i];
                self.aft
                    .sample_time(&x[o * l..(o + 1) * l], omega, &mut yp, &mut vp);
            } else {
                yp.fill(0.0);
                vp.fill(0.0);
            }
            let (mut hi, mut lo) = (f64::NEG_INFINITY, f64::INFINITY);
            for j in 0..n {
                let d = yp[j] - y2[j] - col.clearance_m;
                let r = vp[j] - v2[j];
                let ratio = d / col.tissue.thickness_m;
                out.max_ratio = out.max_ratio.max(ratio);
                if ratio >= BOTTOMING_RATIO {
                    out.bottoming = true;
                }
                let t = tissue[i];
                let (g, dg) = tables[t.table].eval(d * t.inv_len);
                f[j] = push_only(
                    d,
                    t.scale * g,
                    t.scale * dg * t.inv_len,
                    t.damping_ns_per_m,
                    r,
                )
                .force_n;
                hi = hi.max(f[j]);
                lo = lo.min(f[j]);
            }
            self.aft.spectra(&f, &zero, h, &mut spec, &mut dummy);
            real_coefficients(&spec, h, &mut coef);
            out.mean[i] = coef[0];
            for hh in 1..=h {
                out.harmonics[i][hh - 1] = coef[cos_index(hh)].hypot(coef[cos_index(hh) + 1]);
            }
            out.first[i] = out.harmonics[i][0];
            out.max[i] = hi;
            out.min[i] = lo;
        }
        out
    }
}
