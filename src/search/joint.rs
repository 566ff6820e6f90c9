//! The joint test of two members of a population (docs/search.md,
//! "Searching for a population"): whether one design can have every column
//! force within each member's threshold at once.
//!
//! The single-member test ([`super::bottleneck::FamilyProblem::may_be_feasible`])
//! lets each member choose its own options; the members of a population
//! share one design, so a design with every force of member `a` within
//! `τ_a` and every force of member `b` within `τ_b` must have, at the two
//! members' own drops `y_a` and `y_b`, one option per column alive for
//! both, whose forces reach each member's weight:
//!
//! ```text
//! Σ_i F_a,io_i(y_a) ≥ W_a   and   Σ_i F_b,io_i(y_b) ≥ W_b.
//! ```
//!
//! By [`super::bottleneck::FamilyProblem::member_events`] it suffices to
//! try each pair of the members' events, with terms
//! `x_io = min(F⁺_a,io, τ_a,io)/W_a` and `z_io = min(F⁺_b,io, τ_b,io)/W_b`
//! (`F⁺` the tables' upper bound of the force; the terms are
//! dimensionless). For any `λ ∈ [0, 1]`, a choice meeting both sums has `Σ_i (λ x_io_i + (1 − λ) z_io_i) ≥ 1`, so
//!
//! ```text
//! h(λ) = Σ_i max_{o alive for both} (λ x_io + (1 − λ) z_io) < 1   for one λ
//! ```
//!
//! proves that no design passes at that pair of events. `h` is convex and
//! piecewise linear; its minimum is found by bisection on the sign of its
//! slope. A pair that is not refuted may still hold no design (the test is
//! a relaxation: the assignment rule and the other members are left out),
//! so a refutation proves, and a witness only fails to refute.
//!
//! Hand-written: the test is a bound of the branch and bound's nodes and
//! runs on every node; no crate solves this parametric relaxation.

/// Relative margin below which a sum is taken to miss its weight, far
/// above the rounding of a sum over tens of columns.
pub(crate) const MARGIN: f64 = 1e-9;

/// Bisection steps on `λ`.
const LAMBDA_STEPS: usize = 40;

/// One member's events at a threshold, each with its terms \[N\] per
/// (column, option) `i·no + o`, −∞ where the option is not alive.
#[derive(Debug, Clone)]
pub(crate) struct MemberEvents {
    /// Columns.
    pub n: usize,
    /// Options per column.
    pub no: usize,
    /// The member's weight \[N\].
    pub weight_n: f64,
    /// Per event, the terms.
    pub events: Vec<Vec<f64>>,
}

/// None proves that no design of the node has every force of member `a`
/// within its threshold and every force of member `b` within its own (the
/// thresholds `a` and `b` were made at); see the module doc. Otherwise the
/// options `o_i` (per column) that attain `h(λ)` at the pair of events and
/// the `λ` that were not refuted: a design that the relaxation favours,
/// worth trying as an incumbent (it need not meet the rule or the
/// thresholds).
pub(crate) fn pair_witness(a: &MemberEvents, b: &MemberEvents) -> Option<Vec<usize>> {
    debug_assert_eq!((a.n, a.no), (b.n, b.no));
    let (n, no) = (a.n, a.no);
    let mut x = vec![0.0; n * no];
    let mut z = vec![0.0; n * no];
    let mut alive = vec![false; n * no];
    for ea in &a.events {
        'pair: for eb in &b.events {
            for i in 0..n {
                let mut any = false;
                for k in i * no..(i + 1) * no {
                    let live = ea[k] > f64::NEG_INFINITY && eb[k] > f64::NEG_INFINITY;
                    alive[k] = live;
                    if live {
                        x[k] = ea[k] / a.weight_n;
                        z[k] = eb[k] / b.weight_n;
                        any = true;
                    }
                }
                if !any {
                    continue 'pair;
                }
            }
            let h = |lam: f64| -> (f64, f64) {
                let (mut v, mut slope) = (0.0, 0.0);
                for i in 0..n {
                    let (mut best, mut s) = (f64::NEG_INFINITY, 0.0);
                    for k in i * no..(i + 1) * no {
                        if alive[k] {
                            let t = lam * x[k] + (1.0 - lam) * z[k];
                            if t > best {
                                best = t;
                                s = x[k] - z[k];
                            }
                        }
                    }
                    v += best;
                    slope += s;
                }
                (v, slope)
            };
            let witness = |lam: f64| -> Vec<usize> {
                (0..n)
                    .map(|i| {
                        let mut best = (f64::NEG_INFINITY, 0);
                        for o in 0..no {
                            let k = i * no + o;
                            let t = lam * x[k] + (1.0 - lam) * z[k];
                            if alive[k] && t > best.0 {
                                best = (t, o);
                            }
                        }
                        best.1
                    })
                    .collect()
            };
            let short = 1.0 - MARGIN;
            let (h1, s1) = h(1.0);
            if h1 < short {
                continue;
            }
            let (h0, s0) = h(0.0);
            if h0 < short {
                continue;
            }
            // Slope ≤ 0 at 1 or ≥ 0 at 0: the minimum is at an end.
            if s1 <= 0.0 {
                return Some(witness(1.0));
            }
            if s0 >= 0.0 {
                return Some(witness(0.0));
            }
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..LAMBDA_STEPS {
                let m = 0.5 * (lo + hi);
                let (v, s) = h(m);
                if v < short {
                    continue 'pair;
                }
                if s > 0.0 {
                    hi = m;
                } else {
                    lo = m;
                }
            }
            return Some(witness(0.5 * (lo + hi)));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::occupant::Occupant;
    use crate::population::{scale_occupant, Anthropometry};
    use crate::search::bottleneck::{ContextChains, FamilyProblem, StaticLimits};
    use crate::search::space::{Context, Family, MaterialSet, RuleMachine};
    use crate::search::spec::AssignmentRule;
    use rayon::prelude::*;

    fn member(mass_kg: f64, breadth_mm: f64) -> Occupant {
        scale_occupant(
            &crate::io::defaults::reference_occupant(),
            &Anthropometry {
                body_mass_kg: mass_kg,
                hip_breadth_mm: breadth_mm,
                sex: None,
                stature_mm: None,
                buttock_popliteal_length_mm: None,
            },
        )
    }

    /// Every completion of `prefix` (any option in each free column, the
    /// rule left out: a superset of the node's designs).
    fn completions(prefix: &[usize], n: usize, no: usize) -> Vec<Vec<usize>> {
        let free = n - prefix.len();
        (0..no.pow(free as u32))
            .map(|mut code| {
                let mut d = prefix.to_vec();
                for _ in 0..free {
                    d.push(code % no);
                    code /= no;
                }
                d
            })
            .collect()
    }

    /// The two-member test against brute force: on the ANSUR II 50th and
    /// 95th percentile men (84.6 kg, 378 mm; 110.7 kg, 431 mm), for every
    /// completion of a prefix (the rule left out) solved on the chains,
    /// `P* = min_d max(PMR_a(d), PMR_b(d))` over the designs meeting both
    /// members' limits. The test must pass at every `P ≥ P*` (a refutation
    /// there would be false), so the largest `P` it refutes is at most
    /// `P*`; where `P*` lies above both members' own optima over the same
    /// designs, that bound must lie above them too: a bound no
    /// single-member test can prove. (Measured: the bound lies within 0.02
    /// of `P*`, the tables' grid step.)
    #[test]
    fn a_refuted_pair_holds_no_design_and_refutes_more_than_either_member() {
        let lib = crate::io::defaults::embedded_library();
        let names = lib.names();
        let ix = |s: &str| names.iter().position(|n| n == s).unwrap() as u16;
        let set = [ix("MAT1"), ix("MAT3")];
        let limits = StaticLimits {
            max_foam_strain: 0.8,
            no_tissue_bottoming: true,
            max_sink_mm: 80.0,
        };
        let members = [member(84.6, 378.0), member(110.695, 431.0)];
        let cases: [(Context, &[usize]); 3] = [
            (
                Context {
                    shaped: false,
                    upper_thickness_um: 40_000,
                    lower_thickness_um: None,
                },
                &[],
            ),
            (
                Context {
                    shaped: true,
                    upper_thickness_um: 40_000,
                    lower_thickness_um: None,
                },
                &[1, 0, 0],
            ),
            (
                Context {
                    shaped: true,
                    upper_thickness_um: 40_000,
                    lower_thickness_um: Some(40_000),
                },
                &[3, 0, 1, 2, 0, 3, 1],
            ),
        ];
        let mut above = 0;
        for (ctx, prefix) in cases {
            let chains: Vec<ContextChains> = members
                .iter()
                .map(|m| ContextChains::build(m, &lib, &ctx, &set, &limits).unwrap())
                .collect();
            let fam = Family {
                context: ctx,
                set: MaterialSet::new(&set),
            };
            let machine = RuleMachine::new(AssignmentRule::PerColumn, 1, 2, ctx.n_layers());
            let probs: Vec<FamilyProblem> = chains
                .iter()
                .map(|c| FamilyProblem::new(c, &fam, machine).with_prefix(prefix))
                .collect();
            let n = chains[0].n_columns;
            let designs = completions(prefix, n, machine.n_options());
            // Per design, each member's PMR (∞ when it misses a limit).
            let pmr: Vec<[f64; 2]> = designs
                .par_iter()
                .map(|d| {
                    let mut v = [f64::INFINITY; 2];
                    for k in 0..2 {
                        let e = probs[k].equilibrium_of(d);
                        if probs[k].meets_limits(&e) {
                            v[k] = chains[k].pmr_of(e.max_force_n);
                        }
                    }
                    v
                })
                .collect();
            let joint = pmr
                .iter()
                .map(|v| v[0].max(v[1]))
                .fold(f64::INFINITY, f64::min);
            let alone = |k: usize| pmr.iter().map(|v| v[k]).fold(f64::INFINITY, f64::min);
            assert!(joint.is_finite(), "{}: no design meets both", ctx.label());
            let refuted = |p: f64| {
                let ev: Vec<MemberEvents> = (0..2)
                    .map(|k| probs[k].member_events(chains[k].force_of(p)))
                    .collect();
                pair_witness(&ev[0], &ev[1]).is_none()
            };
            {
                for step in 0..8 {
                    let p = joint * (1.0 + 1e-9) + 0.05 * step as f64;
                    assert!(
                        !refuted(p),
                        "{}: refuted at PMR {p} although a design has both ≤ {joint}",
                        ctx.label()
                    );
                }
                let (mut lo, mut hi) = (1.0, joint * (1.0 + 1e-9));
                assert!(refuted(lo));
                for _ in 0..30 {
                    let m = 0.5 * (lo + hi);
                    if refuted(m) {
                        lo = m;
                    } else {
                        hi = m;
                    }
                }
                let single = alone(0).max(alone(1));
                eprintln!(
                    "{} prefix {prefix:?}: joint optimum {joint:.5}, \
                     members alone {:.5} / {:.5}, pair bound {lo:.5}",
                    ctx.label(),
                    alone(0),
                    alone(1)
                );
                assert!(lo <= joint * (1.0 + 1e-9));
                if joint > single + 0.01 {
                    assert!(
                        lo > single,
                        "{}: the pair bound {lo} is not above the members' own optima {single}",
                        ctx.label()
                    );
                    above += 1;
                }
            }
        }
        // The flat and the shaped one-layer cases.
        assert_eq!(
            above, 2,
            "cases where the pair proves more than either member"
        );
    }
}
