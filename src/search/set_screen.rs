//! Bounds over groups of material sets: one context's screen of every
//! 1-, 2- and 3-material set at a threshold, from tables over material
//! pairs (docs/search.md, "Bounds over groups of material sets", gives the
//! proof).
//!
//! The relaxed test of a family costs tens of microseconds (13 columns,
//! up to 9 options each, their events); a library of 256 materials has
//! 2.8·10⁶ three-material sets per context. The screen answers each set
//! from `O(M²)` tables built once per threshold, in about a tenth of a
//! microsecond, by bounding the threshold test's best sum on `B` bins of
//! the pelvis drop:
//!
//! - per column `i`, option `o` and bin `[e_k, e_{k+1}]`: an upper bound
//!   `u_io[k]` of the option's admissible force anywhere in the bin, and a
//!   lower bound `l_io[k]` (0 unless it stays admissible through the bin);
//! - per pair `{x, y}`: `P_xy[k] = Σ_i max_{o ∈ {x,y}²} u_io[k]`, the bound
//!   of the pair's own best sum; per ordered pair `x → y`, the gains of the
//!   options that involve `y` over `l` of `x`'s own option:
//!   `A_xy[k] = Σ_i (max(u_xy, u_yx, u_yy) − l_xx)⁺` and
//!   `B_xy[k] = Σ_i (max(u_xy, u_yx) − l_xx)⁺` (one layer: `A_xy = Σ_i (u_y − l_x)⁺`, `B = 0`);
//! - a set `{a, b, c}` may be feasible only if some bin has
//!   `P_ab + A_ac + B_bc ≥ W` (and so for every base pair and both ways of
//!   counting the option `cc`; the least of the six bounds is used).
//!
//! A failed screen proves, like a failed relaxed test, that no design of
//! the set's families has every column force `≤ T` under the constraints.
//! Hand-written: it is the exact stage's hot path at large libraries, and
//! no crate bounds sums of maxima over set families.

use super::bottleneck::ContextChains;
use super::chain::Chain;
use rayon::prelude::*;

/// Bins of the pelvis drop per screen.
pub const SCREEN_BINS: usize = 128;

/// Relative margin below the weight a bound must fall to fail: it covers
/// the rounding of the bound's sums (13 terms, each within an ulp), so a
/// failed screen is a proof in floating point as well.
const SUM_MARGIN: f64 = 1e-12;

/// One context's pair tables at one threshold.
#[derive(Debug, Clone)]
pub struct SetScreen {
    /// Materials (positions in the context's list).
    m: usize,
    /// Columns.
    n: usize,
    /// Bins `B` (0: no drop can carry the weight, every set fails).
    bins: usize,
    /// The bins any set can pass in (outside, the best option of every
    /// column sums below the weight).
    live: std::ops::Range<usize>,
    /// `W (1 − margin)` \[N\].
    weight_n: f64,
    /// `P[pair(x, y)][i][k]` \[N\], `x ≤ y`: the upper bound of column
    /// `i`'s best admissible force in bin `k` over the options of `{x, y}²`,
    /// rounded up to `f32`.
    pair: Vec<f32>,
}

/// The least `f32` at or above `v` (∞ stays ∞).
fn round_up(v: f64) -> f32 {
    let r = v as f32;
    if (r as f64) < v {
        r.next_up()
    } else {
        r
    }
}

/// Index of the unordered pair `x ≤ y` among `M` materials.
fn pair_index(m: usize, x: usize, y: usize) -> usize {
    debug_assert!(x <= y && y < m);
    x * m - x * (x + 1) / 2 + y
}

impl SetScreen {
    /// The screen of `chains`' context at the largest column force `t_n`
    /// \[N\], on [`SCREEN_BINS`] bins of `[min_i D_i, Y_max]`. Each
    /// option's chains are read once (tabulated for the screen and dropped
    /// if the option is not tabulated yet; their heads only when `t_n` is
    /// within [`ContextChains::head_force_n`]), so the screen holds `O(M²)`
    /// numbers per column and bin, never `M²` tables.
    pub fn build(chains: &ContextChains, t_n: f64) -> SetScreen {
        let bins = SCREEN_BINS;
        let m = chains.materials.len();
        let n = chains.n_columns;
        let w = chains.weight_n;
        let two = chains.context.n_layers() == 2;
        let forces = chains.grid.forces_n.as_slice();
        let kt = forces.partition_point(|&f| f < t_n.min(w));
        let ymax = chains.max_sink_m;
        let whole = t_n > chains.head_force_n();
        let first = chains.transient_chains(0, whole);
        let y0 = first
            .iter()
            .map(|c| c.drops.at(0))
            .fold(f64::INFINITY, f64::min);
        drop(first);
        let n_pairs = m * (m + 1) / 2;
        let empty = SetScreen {
            m,
            n,
            bins: 0,
            live: 0..0,
            weight_n: w * (1.0 - SUM_MARGIN),
            pair: Vec::new(),
        };
        if y0 >= ymax {
            return empty;
        }
        let edges: Vec<f64> = (0..=bins)
            .map(|k| {
                if k == bins {
                    ymax
                } else {
                    y0 + (ymax - y0) * k as f64 / bins as f64
                }
            })
            .collect();
        // Column i's bound in each bin, `[i][k]`, for one option's chains:
        // admissible somewhere in bin k only if e_k ≤ Ŷ (the table's bound
        // of d(τ)); there its force is at most min(F⁺(e_{k+1}), τ).
        let bounds = |ch: &[Chain]| -> Vec<f64> {
            let mut ub = vec![0.0f64; n * bins];
            for (i, c) in ch.iter().enumerate() {
                let t = t_n.min(c.cap_n).min(w);
                if t < 0.0 {
                    continue;
                }
                let yhat = c.drops.get(kt.min(c.cap_index)).unwrap_or(f64::INFINITY);
                for k in 0..bins {
                    if edges[k] > yhat {
                        break;
                    }
                    ub[i * bins + k] = c.force_upper_bound(edges[k + 1], &chains.grid).min(t);
                }
            }
            ub
        };
        let opt = |x: usize, y: usize| if two { x * m + y } else { x };
        let diag: Vec<Vec<f64>> = (0..m)
            .into_par_iter()
            .map(|x| bounds(&chains.transient_chains(opt(x, x), whole)))
            .collect();
        // Row x: the pairs {x, y}, y ≥ x, in `pair_index` order; each mixed
        // option (x, y), (y, x) is read in the row of the smaller material.
        let rows: Vec<Vec<f32>> = (0..m)
            .into_par_iter()
            .map(|x| {
                let mut row = Vec::with_capacity((m - x) * n * bins);
                for y in x..m {
                    let mixed = (two && y != x).then(|| {
                        let a = bounds(&chains.transient_chains(opt(x, y), whole));
                        let b = bounds(&chains.transient_chains(opt(y, x), whole));
                        (a, b)
                    });
                    for j in 0..n * bins {
                        let mut v = diag[x][j].max(diag[y][j]);
                        if let Some((a, b)) = &mixed {
                            v = v.max(a[j]).max(b[j]);
                        }
                        row.push(round_up(v));
                    }
                }
                row
            })
            .collect();
        let mut pair = Vec::with_capacity(n_pairs * n * bins);
        for r in rows {
            pair.extend(r);
        }
        // Bins where even the best option of every column cannot reach W
        // fail for every set: only the range between the first and last
        // bin where Σ_i max over all pairs ≥ W is read by the test.
        let mut envelope = vec![0.0f32; n * bins];
        for block in pair.chunks_exact(n * bins) {
            envelope
                .iter_mut()
                .zip(block)
                .for_each(|(e, &v)| *e = e.max(v));
        }
        let reach = |k: usize| {
            (0..n).map(|i| envelope[i * bins + k] as f64).sum::<f64>() >= w * (1.0 - SUM_MARGIN)
        };
        let live_from = (0..bins).find(|&k| reach(k)).unwrap_or(bins);
        let live_to = (0..bins)
            .rev()
            .find(|&k| reach(k))
            .map_or(live_from, |k| k + 1);
        SetScreen {
            m,
            n,
            bins,
            live: live_from..live_to.max(live_from),
            weight_n: w * (1.0 - SUM_MARGIN),
            pair,
        }
    }

    /// Whether the set (positions in the context's materials, ascending,
    /// 1 to 3 of them) may hold a design with every column force `≤ T`:
    /// false proves it holds none.
    pub fn may_be_feasible(&self, set: &[usize]) -> bool {
        let (m, n, nb) = (self.m, self.n, self.bins);
        if nb == 0 {
            return false;
        }
        let p = |x: usize, y: usize| {
            let i = pair_index(m, x.min(y), x.max(y)) * n * nb;
            &self.pair[i..i + n * nb]
        };
        let rows: [&[f32]; 3] = match *set {
            [a] => [p(a, a); 3],
            [a, b] => [p(a, b); 3],
            [a, b, c] => [p(a, b), p(a, c), p(b, c)],
            _ => return true,
        };
        let live = self.live.clone();
        let mut sum = [0.0f64; SCREEN_BINS];
        let sum = &mut sum[..live.len()];
        for i in 0..n {
            let at = i * nb + live.start..i * nb + live.end;
            let (r0, r1, r2) = (&rows[0][at.clone()], &rows[1][at.clone()], &rows[2][at]);
            for (k, s) in sum.iter_mut().enumerate() {
                *s += r0[k].max(r1[k]).max(r2[k]) as f64;
            }
        }
        sum.iter().any(|&s| s >= self.weight_n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::bottleneck::{FamilyOutcome, FamilyProblem, StaticLimits};
    use crate::search::space::{subsets, Context, Family, MaterialSet, RuleMachine};
    use crate::search::spec::AssignmentRule;

    /// Against each family's exact optimum `T*` (the exact stage's
    /// bisection, itself checked against brute force in `bottleneck`): the
    /// screen passes at `T*` in every context and set size, as its proof
    /// says it must (a design with every force `≤ T*` exists), and it fails
    /// (proves a bound) for most families 0.05 (PMR) below their optimum.
    #[test]
    fn the_screen_never_fails_at_a_family_optimum_and_prunes_below_it() {
        let lib = crate::io::defaults::embedded_library();
        let occupant = crate::io::defaults::reference_occupant();
        let limits = StaticLimits {
            max_foam_strain: 0.8,
            no_tissue_bottoming: true,
            max_sink_mm: 80.0,
        };
        let materials: Vec<u16> = (0..5).collect();
        let mut below_failed = 0;
        let mut checked = 0;
        for (shaped, lower) in [(false, None), (true, Some(40_000)), (false, Some(40_000))] {
            let context = Context {
                shaped,
                upper_thickness_um: 40_000,
                lower_thickness_um: lower,
            };
            let chains = ContextChains::build(&occupant, &lib, &context, &materials, &limits)
                .expect("chains");
            for k in 1..=3 {
                for set in subsets(&materials, k) {
                    let family = Family {
                        context,
                        set: MaterialSet::new(&set),
                    };
                    let machine =
                        RuleMachine::new(AssignmentRule::PerColumn, 1, k, context.n_layers());
                    let p = FamilyProblem::new(&chains, &family, machine);
                    let FamilyOutcome::Solved { found, .. } =
                        p.solve(f64::INFINITY, chains.force_of(1e-6))
                    else {
                        continue;
                    };
                    let t = found[0].max_force_n;
                    checked += 1;
                    let pos: Vec<usize> = set.iter().map(|&m| m as usize).collect();
                    assert!(
                        SetScreen::build(&chains, t).may_be_feasible(&pos),
                        "{context:?} {set:?}: the screen fails at the optimum {} (PMR)",
                        chains.pmr_of(t)
                    );
                    let lower = chains.force_of(chains.pmr_of(t) - 0.05);
                    if !SetScreen::build(&chains, lower).may_be_feasible(&pos) {
                        below_failed += 1;
                    }
                }
            }
        }
        assert!(checked >= 40, "only {checked} families checked");
        // Regression value of this screen (not an independent number):
        // most families are pruned 0.05 below their optimum.
        assert!(
            below_failed * 2 > checked,
            "{below_failed} of {checked} pruned 0.05 below their optimum"
        );
    }
}
