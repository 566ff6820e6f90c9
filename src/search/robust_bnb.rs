//! The population search's branch and bound (docs/search.md, "Searching for
//! a population"): the least aggregate static PMR over every member of a
//! population, proven to a gap.
//!
//! **Nodes.** A node is a family `f` and a prefix `(o_0, …, o_{j−1})` of
//! rule options (stacks) of its first `j` columns; it stands for the
//! designs of `f` that complete the prefix under the family's assignment
//! rule. The families are the roots (prefix empty); a node's children fix
//! column `j` to each option the rule admits after the prefix and from
//! which a rule-respecting completion exists. A node of `n` fixed columns
//! is one design.
//!
//! **Bound.** For member `k`, the single-occupant exact stage's tests run
//! on the node's designs only ([`FamilyProblem::with_prefix`]: a fixed
//! column has one option, a free one all its family's options) prove
//! `PMR_k(d) > lo_k` for every design `d` of the node that meets the
//! constraints for `k` (a bisection on the largest column force, the
//! relaxed test first and the exact one after, to `gap/4`). Every
//! aggregate `A` (worst, mean, percentile) is nondecreasing in each PMR,
//! so
//!
//! ```text
//! A(PMR_1(d), …, PMR_K(d)) ≥ A(lo_1, …, lo_K) =: B(node)   for every design d of the node.
//! ```
//!
//! A child's designs are some of its parent's, so each `lo_k` and `B` of
//! the parent bound the child too (they are inherited and only raised);
//! a member whose best design of the parent completes the child's prefix
//! has the same optimum in the child, and is not solved again. The roots
//! start from the family bounds of the population search before it
//! (`root_bounds`).
//!
//! **Pairs (under `worst`).** The members' bounds let each member choose
//! its own design. Under `worst` a node is also tested pair by pair
//! ([`super::joint`]): a refuted pair `(a, b)` at PMR `P` proves that no
//! design of the node has both `PMR_a ≤ P` and `PMR_b ≤ P`, so every one
//! has worst PMR above `P`. At the pruning threshold a refutation prunes
//! the node; otherwise [`JOINT_STEPS`] bisection steps between `B` and it
//! raise `B` to the largest `P` refuted.
//!
//! **Incumbent and pruning.** The incumbent `I` is the least aggregate of
//! the designs solved with the full static solver for every member and
//! feasible for all: first the population search's own best, then each
//! member's best design of every bounded node, and the designs the pair
//! tests favoured at the least `P` no pair refuted, whose aggregate on the
//! chains may be below `I` (and every design of `n` fixed columns). A node is pruned
//! when `B ≥ I − gap`: it holds no design better than `I − gap`. A member's
//! bisection stops as soon as its bound alone makes `B` reach `I − gap`,
//! or once it has a design with every force `≤ b`, the least `lo_k` that
//! would raise `B` by `tol/K` (it then keeps its proven `lo_k`): under
//! `worst`, only the binding member is narrowed to the tolerance.
//!
//! **Certificate.** Every design of the space lies in exactly one leaf of
//! the explored tree: a pruned node (bound `B`), a node still open when the
//! node budget ran out (bound `B`), or a design solved for every member
//! (value `≥ I`). So `lower_bound = min(I, least pruned or open B)` is a
//! proven lower bound of the aggregate over the space and
//! `gap = I − lower_bound`; with nothing left open, `gap ≤` the target.
//!
//! **Determinism.** Nodes are expanded best first (least bound, then family,
//! then prefix) in fixed batches of [`BATCH`]; each batch's bounds use the
//! incumbent of its start, and the incumbent is updated in the batch's
//! order: the result does not depend on the thread count.
//!
//! **Strips and surfaces.** Nothing here is specific to the strip: columns
//! are the occupant's columns (a surface's covered cells), stacks are the
//! family's rule options, and the members' chains are built on their own
//! occupants. It assumes that design column `i` is column `i` of every
//! member's occupant (true of strip populations).

use super::bottleneck::{ContextChains, FamilyProblem, FoundDesign, StaticLimits};
use super::joint::{pair_witness, MemberEvents};
use super::space::{allowed_materials, Candidate, Context, Family, RuleMachine};
use super::spec::SearchSpec;
use super::state::SearchError;
use crate::materials::MaterialLibrary;
use crate::occupant::Occupant;
use rayon::prelude::*;
use std::cmp::{Ordering, Reverse};
use std::collections::{BTreeMap, BTreeSet, BinaryHeap};
use std::sync::Arc;

/// Default target of the certified gap (absolute, in aggregate static PMR).
pub const DEFAULT_GAP: f64 = 1e-3;
/// Default budget of bounded nodes: reaching it stops the branch and bound
/// with the gap reached.
pub const DEFAULT_MAX_NODES: usize = 1_000;
/// The bound method, as the certificate names it.
pub const METHOD: &str = "branch and bound: families, then column stacks fixed one by one; each node bounded by the aggregate of every member's single-occupant bound over its designs and, under worst, by a test of every pair of members on one design";

/// Nodes expanded per batch (fixed, so that results do not depend on the
/// thread count).
const BATCH: usize = 32;
/// A design whose aggregate on the chains exceeds the incumbent by more
/// than this is not solved with the full static solver (the chains agree
/// with it to about 1e-9 in PMR).
const SCREEN_MARGIN: f64 = 1e-6;
/// Relaxed bisection steps before the exact ones, per member and node.
const RELAXED_STEPS: usize = 8;
/// Bisection steps of a node's pair bound ([`Tree::joint_bound`]) below
/// the pruning threshold, for the order of the nodes and the certificate.
const JOINT_STEPS: usize = 6;

/// What the branch and bound runs on.
pub struct BnbProblem<'a> {
    /// The validated spec (space, constraints).
    pub spec: &'a SearchSpec,
    /// The material library.
    pub library: &'a MaterialLibrary,
    /// Every member's occupant.
    pub occupants: &'a [Occupant],
    /// The families, in the space's canonical order.
    pub families: &'a [Family],
    /// A proven lower bound of the aggregate over each family (1 if none).
    pub root_bounds: &'a [f64],
    /// The aggregate `A` of per-member PMRs (nondecreasing in each).
    pub aggregate: &'a (dyn Fn(&[f64]) -> f64 + Sync),
    /// A design's aggregate static PMR with the full static solver, None
    /// unless it meets every constraint for every member.
    pub evaluate: &'a (dyn Fn(&Candidate) -> Option<f64> + Sync),
    /// The best design known and its aggregate (feasible for every member).
    pub incumbent: Option<(Candidate, f64)>,
    /// Target of the certified gap `I − lower_bound` (aggregate PMR).
    pub gap: f64,
    /// Budget of bounded nodes.
    pub max_nodes: usize,
    /// Whether the aggregate is the worst member's PMR: the pair tests
    /// ([`super::joint`]) then bound the nodes too.
    pub joint: bool,
}

/// What the branch and bound proved.
#[derive(Debug, Clone, PartialEq)]
pub struct BnbOutcome {
    /// The incumbent: the least aggregate found and its design.
    pub best: Option<(Candidate, f64)>,
    /// Proven lower bound of the aggregate over the space (∞: no design
    /// is feasible for every member).
    pub lower_bound: f64,
    /// Nodes bounded (families and prefixes).
    pub nodes: usize,
    /// Designs solved for every member with the full static solver.
    pub designs_solved: usize,
    /// Whether every node was settled (false: the node budget ran out).
    pub complete: bool,
    /// The gap aimed at.
    pub gap_target: f64,
}

/// One member's bound at a node.
#[derive(Debug, Clone)]
struct MemberBound {
    /// Proven: every design of the node that meets the member's
    /// constraints has static PMR above `lo` (∞: none does).
    lo: f64,
    /// The member's best design of the node found by the bisection.
    found: Option<Arc<FoundDesign>>,
}

#[derive(Debug, Clone)]
struct Node {
    family: usize,
    prefix: Vec<usize>,
    /// None: not bounded member by member yet (a root).
    members: Option<Vec<MemberBound>>,
    bound: f64,
    /// Designs the pair tests favoured ([`Tree::joint_bound`]), for the
    /// incumbent.
    hints: Vec<Hint>,
}

impl Node {
    fn key_cmp(&self, o: &Node) -> Ordering {
        self.bound
            .total_cmp(&o.bound)
            .then(self.family.cmp(&o.family))
            .then_with(|| self.prefix.cmp(&o.prefix))
    }
}

impl PartialEq for Node {
    fn eq(&self, o: &Node) -> bool {
        self.key_cmp(o) == Ordering::Equal
    }
}
impl Eq for Node {}
impl PartialOrd for Node {
    fn partial_cmp(&self, o: &Node) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Node {
    fn cmp(&self, o: &Node) -> Ordering {
        self.key_cmp(o)
    }
}

/// A design the pair tests favoured: its rule options per column and the
/// design they make.
type Hint = (Vec<usize>, Candidate);

/// A node to bound: family, prefix, the parent's member bounds (None: a
/// root) and the parent's bound.
type Task = (usize, Vec<usize>, Option<Vec<MemberBound>>, f64);

/// A family's rule machine, context and completion table.
struct FamilyData {
    machine: RuleMachine,
    context: usize,
    /// `reach[r][s]`: from state `s`, `r` more columns can complete a
    /// design (every material of the set used).
    reach: Vec<Vec<bool>>,
}

fn reach_table(m: &RuleMachine, n: usize) -> Vec<Vec<bool>> {
    let ns = m.n_states();
    let mut reach = vec![(0..ns)
        .map(|s| m.mask_of(s) == m.full_mask())
        .collect::<Vec<_>>()];
    for r in 1..n {
        let prev = &reach[r - 1];
        let next = (0..ns)
            .map(|s| (0..m.n_options()).any(|o| m.step(s, o).is_some_and(|t| prev[t])))
            .collect();
        reach.push(next);
    }
    reach
}

struct Tree<'a> {
    p: &'a BnbProblem<'a>,
    /// `chains[k][c]`: member `k`'s chains of context `c`.
    chains: Vec<Vec<ContextChains>>,
    fams: Vec<FamilyData>,
    n: usize,
    /// Bisection tolerance of a member's bound (PMR).
    tol: f64,
    /// The members by weight, heaviest first (the screen's order).
    heaviest_first: Vec<usize>,
}

impl Tree<'_> {
    fn problem(&self, k: usize, f: usize) -> FamilyProblem<'_> {
        let fd = &self.fams[f];
        FamilyProblem::new(&self.chains[k][fd.context], &self.p.families[f], fd.machine)
    }

    /// The prefixes of the children of `(f, prefix)`.
    fn children(&self, f: usize, prefix: &[usize]) -> Vec<Vec<usize>> {
        let fd = &self.fams[f];
        let m = &fd.machine;
        let j = prefix.len();
        if j >= self.n {
            return vec![];
        }
        let mut state = None;
        for (i, &o) in prefix.iter().enumerate() {
            state = if i == 0 {
                Some(m.start(o))
            } else {
                state.and_then(|s| m.step(s, o))
            };
        }
        (0..m.n_options())
            .filter_map(|o| {
                let t = match state {
                    None => Some(m.start(o)),
                    Some(s) => m.step(s, o),
                }?;
                fd.reach[self.n - j - 1][t].then(|| {
                    let mut c = prefix.to_vec();
                    c.push(o);
                    c
                })
            })
            .collect()
    }

    /// Bounds the node `(f, prefix)` member by member, from its parent's
    /// bounds (None: a root), until its bound reaches `target`.
    fn bound(
        &self,
        f: usize,
        prefix: &[usize],
        parent: Option<&[MemberBound]>,
        parent_bound: f64,
        target: f64,
    ) -> Node {
        let km = self.p.occupants.len();
        let agg = self.p.aggregate;
        let mut mb: Vec<MemberBound> = match parent {
            Some(p) => p.to_vec(),
            None => vec![
                MemberBound {
                    lo: 1.0,
                    found: None
                };
                km
            ],
        };
        let mut todo: Vec<usize> = (0..km)
            .filter(|&k| {
                !mb[k]
                    .found
                    .as_ref()
                    .is_some_and(|d| d.options.starts_with(prefix))
            })
            .collect();
        // The most binding members first.
        todo.sort_by(|&a, &b| mb[b].lo.total_cmp(&mb[a].lo).then(a.cmp(&b)));
        for &k in &todo {
            mb[k].found = None;
        }
        let top = self.n as f64;
        let problems: Vec<FamilyProblem> = (0..km)
            .map(|k| self.problem(k, f).with_prefix(prefix))
            .collect();
        for &k in &todo {
            let lo: Vec<f64> = mb.iter().map(|m| m.lo).collect();
            if agg(&lo) >= target {
                break;
            }
            let cap = cap_for(agg, &lo, k, target, top);
            // Below this the member cannot raise the aggregate by a
            // `1/K` share of the tolerance (so that all together stay
            // within it).
            let enough = cap_for(agg, &lo, k, agg(&lo) + self.tol / km as f64, top);
            let ch = &self.chains[k][self.fams[f].context];
            let (lo_n, found) = bracket(
                &problems[k],
                ch.weight_n,
                ch.force_of(mb[k].lo),
                ch.force_of(cap),
                ch.force_of(enough.min(cap)),
                ch.force_of(self.tol),
            );
            mb[k].lo = mb[k].lo.max(ch.pmr_of(lo_n));
            mb[k].found = found.map(Arc::new);
        }
        let lo: Vec<f64> = mb.iter().map(|m| m.lo).collect();
        let mut bound = agg(&lo).max(parent_bound);
        let mut hints = Vec::new();
        if self.p.joint && bound < target {
            (bound, hints) = self.joint_bound(f, &problems, bound, target);
        }
        Node {
            family: f,
            prefix: prefix.to_vec(),
            bound,
            members: Some(mb),
            hints,
        }
    }

    /// The pair tests' bound under `worst` of the node of family `f` whose
    /// members' problems (prefix fixed) are `probs`
    /// ([`super::joint`]): the largest PMR `P ≤ target` found, by
    /// [`JOINT_STEPS`] bisection steps up from the members' bound `lo`, at
    /// which some pair of members is refuted (no design of the node has
    /// both members' PMR `≤ P`, so every design has worst PMR `> P`), or
    /// `target` when the pairs refute it. With the bound, the witnesses of
    /// the least PMR that no pair refuted that complete the rule: designs
    /// for the incumbent.
    fn joint_bound(
        &self,
        f: usize,
        probs: &[FamilyProblem],
        lo: f64,
        target: f64,
    ) -> (f64, Vec<Hint>) {
        let km = self.p.occupants.len();
        let ctx = self.fams[f].context;
        // Every pair's witness at `pmr`, or None when some pair (or one
        // member alone: no event) is refuted.
        let test = |pmr: f64| -> Option<Vec<Vec<usize>>> {
            let ev: Vec<MemberEvents> = probs
                .iter()
                .enumerate()
                .map(|(k, p)| p.member_events(self.chains[k][ctx].force_of(pmr)))
                .collect();
            if ev.iter().any(|e| e.events.is_empty()) {
                return None;
            }
            let mut seen = Vec::new();
            for a in 0..km {
                for b in a + 1..km {
                    seen.push(pair_witness(&ev[a], &ev[b])?);
                }
            }
            Some(seen)
        };
        let Some(mut seen) = test(target) else {
            return (target, Vec::new());
        };
        let (mut lo, mut hi) = (lo, target);
        for _ in 0..JOINT_STEPS {
            let mid = 0.5 * (lo + hi);
            match test(mid) {
                None => lo = mid,
                Some(w) => {
                    hi = mid;
                    seen = w;
                }
            }
        }
        let machine = &self.fams[f].machine;
        let distinct: BTreeSet<Vec<usize>> = seen
            .into_iter()
            .filter(|o| completes_rule(machine, o))
            .collect();
        let hints = distinct
            .into_iter()
            .map(|o| {
                let candidate = probs[0].candidate_of(&o);
                (o, candidate)
            })
            .collect();
        (lo, hints)
    }

    /// Whether the design `options` of family `f` may beat `stop` on the
    /// members' chains (constraints aside): the screen before a full
    /// solve. Members are tried heaviest first, and the screen ends as soon
    /// as the aggregate with the members not yet tried at PMR 1 (the least
    /// a PMR can be) reaches `stop`. Under `worst` a member's test is
    /// whether every force is below its share of `stop`
    /// ([`FamilyProblem::max_force_within`]), otherwise its PMR at the
    /// equilibrium.
    fn promising(&self, f: usize, options: &[usize], stop: f64) -> bool {
        let ctx = self.fams[f].context;
        let mut pmr = vec![1.0; self.p.occupants.len()];
        for &k in &self.heaviest_first {
            let ch = &self.chains[k][ctx];
            let problem = self.problem(k, f);
            if self.p.joint {
                if !problem.max_force_within(options, ch.force_of(stop)) {
                    return false;
                }
                continue;
            }
            pmr[k] = ch.pmr_of(problem.equilibrium_of(options).max_force_n);
            if (self.p.aggregate)(&pmr) >= stop {
                return false;
            }
        }
        true
    }
}

/// Whether the option sequence `options` is a design of the rule
/// `machine`: every step allowed and every material of the set used.
fn completes_rule(machine: &RuleMachine, options: &[usize]) -> bool {
    let Some((&first, rest)) = options.split_first() else {
        return false;
    };
    let mut state = machine.start(first);
    for &o in rest {
        match machine.step(state, o) {
            Some(t) => state = t,
            None => return false,
        }
    }
    machine.mask_of(state) == machine.full_mask()
}

/// The least `b ≥ lo[k]` with `A(lo with lo_k = b) ≥ target` (to 1e-12),
/// or ∞ if no PMR up to `top` reaches it.
fn cap_for(
    agg: &(dyn Fn(&[f64]) -> f64 + Sync),
    lo: &[f64],
    k: usize,
    target: f64,
    top: f64,
) -> f64 {
    if !target.is_finite() {
        return f64::INFINITY;
    }
    let mut v = lo.to_vec();
    v[k] = top;
    if agg(&v) < target {
        return f64::INFINITY;
    }
    let (mut a, mut b) = (lo[k], top);
    for _ in 0..80 {
        if b - a <= 1e-12 {
            break;
        }
        let m = 0.5 * (a + b);
        v[k] = m;
        if agg(&v) >= target {
            b = m;
        } else {
            a = m;
        }
    }
    b
}

/// A member's bound on a node's problem `p`: from the proven `lo_n` \[N\]
/// (no design has every force `≤ lo_n`), bisected to `tol_n`, given up at
/// `cap_n`, and settled at once by a design with every force
/// `≤ enough_n` (the member then cannot raise the node's aggregate by the
/// tolerance, so its bound is left as proven). Returns the new proven
/// bound and the best design found.
fn bracket(
    p: &FamilyProblem,
    w: f64,
    lo_n: f64,
    cap_n: f64,
    enough_n: f64,
    tol_n: f64,
) -> (f64, Option<FoundDesign>) {
    let top = cap_n.min(w);
    if top <= lo_n {
        return (lo_n, None);
    }
    // No design within the weight is no design at all.
    let none = if cap_n >= w { f64::INFINITY } else { top };
    if !p.may_be_feasible(top) {
        return (none, None);
    }
    let mut lo = lo_n;
    if enough_n < top && enough_n > lo_n + tol_n {
        if p.may_be_feasible(enough_n) {
            if let Some(d) = p.feasible_design(enough_n) {
                return (lo_n, Some(d));
            }
        }
        // Proven: no design has every force `≤ enough_n`.
        lo = enough_n;
    }
    let Some(first) = p.feasible_design(top) else {
        return (none, None);
    };
    let mut best = first;
    let mut ohi = best.max_force_n;
    for _ in 0..RELAXED_STEPS {
        if ohi - lo <= tol_n {
            break;
        }
        let mid = 0.5 * (lo + ohi);
        if p.may_be_feasible(mid) {
            ohi = mid;
        } else {
            lo = mid;
        }
    }
    let mut hi = best.max_force_n;
    while hi - lo > tol_n {
        let mid = 0.5 * (lo + hi);
        match p.feasible_design(mid) {
            Some(d) => {
                hi = d.max_force_n.min(mid);
                if d.max_force_n < best.max_force_n {
                    best = d;
                }
            }
            None => lo = mid,
        }
    }
    (lo, Some(best))
}

/// Runs the branch and bound.
/// `on_batch(nodes, designs_solved)` is called after every batch (progress).
pub fn branch_and_bound(
    p: &BnbProblem,
    on_batch: &mut dyn FnMut(usize, usize),
) -> Result<BnbOutcome, SearchError> {
    let spec = p.spec;
    let n = p.occupants.first().map_or(0, |o| o.n_columns());
    let mats = allowed_materials(&spec.space, p.library);
    let limits = StaticLimits::of(&spec.constraints);
    let mut contexts: Vec<Context> = Vec::new();
    let fams: Vec<FamilyData> = p
        .families
        .iter()
        .map(|fam| {
            let context = match contexts.iter().position(|c| *c == fam.context) {
                Some(i) => i,
                None => {
                    contexts.push(fam.context);
                    contexts.len() - 1
                }
            };
            let machine = RuleMachine::new(
                spec.space.assignment,
                spec.space.max_zones,
                fam.set.len(),
                fam.context.n_layers(),
            );
            FamilyData {
                machine,
                context,
                reach: reach_table(&machine, n),
            }
        })
        .collect();
    let pairs: Vec<(usize, usize)> = (0..p.occupants.len())
        .flat_map(|k| (0..contexts.len()).map(move |c| (k, c)))
        .collect();
    let built: Vec<ContextChains> = pairs
        .par_iter()
        .map(|&(k, ci)| {
            ContextChains::build(&p.occupants[k], p.library, &contexts[ci], &mats, &limits)
        })
        .collect::<Result<_, _>>()?;
    let mut chains: Vec<Vec<ContextChains>> = (0..p.occupants.len()).map(|_| vec![]).collect();
    for ((k, _), ch) in pairs.iter().zip(built) {
        chains[*k].push(ch);
    }
    let mut heaviest_first: Vec<usize> = (0..p.occupants.len()).collect();
    heaviest_first.sort_by(|&a, &b| {
        let w = |k: usize| chains[k].first().map_or(0.0, |c| c.weight_n);
        w(b).total_cmp(&w(a)).then(a.cmp(&b))
    });
    let tree = Tree {
        p,
        chains,
        fams,
        n,
        tol: p.gap / 4.0,
        heaviest_first,
    };
    let mut heap: BinaryHeap<Reverse<Node>> = (0..p.families.len())
        .map(|f| {
            Reverse(Node {
                family: f,
                prefix: vec![],
                members: None,
                bound: p.root_bounds.get(f).copied().unwrap_or(1.0),
                hints: Vec::new(),
            })
        })
        .collect();
    let mut best = p.incumbent.clone();
    let inc = |b: &Option<(Candidate, f64)>| b.as_ref().map_or(f64::INFINITY, |x| x.1);
    let mut least_pruned = f64::INFINITY;
    let mut nodes = 0usize;
    let mut solved = 0usize;
    let mut evaluated: BTreeSet<(usize, Vec<usize>)> = BTreeSet::new();
    let mut screened: BTreeSet<(usize, Vec<usize>)> = BTreeSet::new();
    loop {
        let target = inc(&best) - p.gap;
        let mut batch: Vec<Node> = Vec::new();
        while batch.len() < BATCH {
            match heap.peek() {
                Some(Reverse(node)) if node.bound < target => {
                    batch.push(heap.pop().expect("peeked").0)
                }
                _ => break,
            }
        }
        if batch.is_empty() {
            break;
        }
        on_batch(nodes, solved);
        if nodes >= p.max_nodes {
            heap.extend(batch.into_iter().map(Reverse));
            break;
        }
        let mut tasks: Vec<Task> = Vec::new();
        for node in batch {
            match node.members {
                None => tasks.push((node.family, node.prefix, None, node.bound)),
                Some(m) => {
                    for child in tree.children(node.family, &node.prefix) {
                        tasks.push((node.family, child, Some(m.clone()), node.bound));
                    }
                }
            }
        }
        let results: Vec<Node> = tasks
            .par_iter()
            .map(|(f, prefix, parent, pb)| tree.bound(*f, prefix, parent.as_deref(), *pb, target))
            .collect();
        nodes += results.len();
        // The members' designs of the new nodes, each once; a node of n
        // fixed columns is one design, always solved.
        let mut designs: Vec<(usize, Vec<usize>, Candidate, bool)> = Vec::new();
        let mut index: BTreeMap<(usize, Vec<usize>), usize> = BTreeMap::new();
        for r in &results {
            let leaf = r.prefix.len() == n;
            let found = r.members.iter().flatten().filter_map(|m| m.found.as_ref());
            let found = found.map(|d| (d.options.clone(), d.candidate.clone()));
            for (options, candidate) in found.chain(r.hints.iter().cloned()) {
                let key = (r.family, options);
                if evaluated.contains(&key) {
                    continue;
                }
                if let Some(&i) = index.get(&key) {
                    designs[i].3 |= leaf;
                    continue;
                }
                if screened.contains(&key) && !leaf {
                    continue;
                }
                index.insert(key.clone(), designs.len());
                designs.push((key.0, key.1, candidate, leaf));
            }
        }
        let incumbent = inc(&best);
        let stop = incumbent + SCREEN_MARGIN;
        let values: Vec<Option<Option<f64>>> = designs
            .par_iter()
            .map(|(f, options, candidate, leaf)| {
                let promising = *leaf || tree.promising(*f, options, stop);
                promising.then(|| (p.evaluate)(candidate))
            })
            .collect();
        for ((f, options, candidate, _), v) in designs.iter().zip(&values) {
            let key = (*f, options.clone());
            match v {
                None => {
                    screened.insert(key);
                }
                Some(v) => {
                    solved += 1;
                    evaluated.insert(key);
                    if let Some(v) = *v {
                        if v < inc(&best) {
                            best = Some((candidate.clone(), v));
                        }
                    }
                }
            }
        }
        let target = inc(&best) - p.gap;
        for r in results {
            if r.bound >= target {
                least_pruned = least_pruned.min(r.bound);
            } else if r.prefix.len() < n {
                heap.push(Reverse(r));
            } else if !evaluated.contains(&(r.family, r.prefix.clone())) {
                // Not solved (cannot happen while the bisection tolerance
                // is below the gap); its bound stands.
                least_pruned = least_pruned.min(r.bound);
            }
        }
    }
    let open = heap.peek().map_or(f64::INFINITY, |Reverse(x)| x.bound);
    let complete = heap.iter().all(|Reverse(x)| x.bound >= inc(&best) - p.gap);
    let lower_bound = inc(&best).min(least_pruned).min(open);
    Ok(BnbOutcome {
        best,
        lower_bound,
        nodes,
        designs_solved: solved,
        complete,
        gap_target: p.gap,
    })
}
