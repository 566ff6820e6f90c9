//! The design space: contexts, families, candidates and their counts.
//!
//! A **context** fixes what every column shares: the geometry (flat, or
//! shaped: `TC1_i = base + D_i⁰`), the layer count and each layer's base
//! thickness. A **family** is a context with a material set `S` (1–3 library
//! materials). Its members are the per-column assignments of both layers
//! whose distinct materials, counted over the whole design, are exactly `S`,
//! so that no design belongs to two families:
//! - `per-column`: any material of `S` in any column of either layer;
//! - `zones`: each layer is at most `max_zones` contiguous runs from the
//!   centre line outward (neighbouring runs differ).
//!
//! The half strip is symmetric about the centre line already, so no mirrored
//! layout exists to prune; a context taller than the height limit is dropped
//! whole before any solve.

use super::spec::{AssignmentRule, SpaceSpec};
use crate::cushion::{Design, Geometry, LayerSpec};
use crate::materials::MaterialLibrary;
use serde::{Deserialize, Serialize};

/// What every column of a design shares: geometry and base thicknesses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Context {
    /// Shaped top surface (`TC1_i = base + D_i⁰`).
    pub shaped: bool,
    /// Upper-layer base thickness \[µm\].
    pub upper_thickness_um: u32,
    /// Lower-layer thickness \[µm\] (None: one layer).
    pub lower_thickness_um: Option<u32>,
}

impl Context {
    /// Number of layers (1 or 2).
    pub fn n_layers(&self) -> usize {
        1 + self.lower_thickness_um.is_some() as usize
    }

    /// Label, e.g. `shaped/2L/40+40mm`.
    pub fn label(&self) -> String {
        let geo = if self.shaped { "shaped" } else { "flat" };
        match self.lower_thickness_um {
            Some(t) => format!(
                "{geo}/2L/{}+{}mm",
                fmt_mm(self.upper_thickness_um),
                fmt_mm(t)
            ),
            None => format!("{geo}/1L/{}mm", fmt_mm(self.upper_thickness_um)),
        }
    }
}

/// A thickness in µm as millimetres, written from the integer so that it is
/// exact (`41297` → `41.297`, `48300` → `48.3`, `40000` → `40`): the float
/// product `41297 × 1e-3` prints as `41.297000000000004`.
fn fmt_mm(um: u32) -> String {
    let (whole, frac) = (um / 1000, um % 1000);
    if frac == 0 {
        format!("{whole}")
    } else {
        format!("{whole}.{frac:03}")
            .trim_end_matches('0')
            .to_string()
    }
}

/// The lower layer of a candidate.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct LowerLayer {
    /// Material per column (library index).
    pub materials: Vec<u16>,
    /// Uniform thickness \[µm\].
    pub thickness_um: u32,
}

/// A design in compact form: library indices and thicknesses in µm.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Candidate {
    /// Shaped top surface.
    pub shaped: bool,
    /// Upper-layer material per column (library index).
    pub upper_materials: Vec<u16>,
    /// Upper-layer base thickness per column \[µm\] (before the shaped rule).
    pub upper_thickness_um: Vec<u32>,
    /// The lower layer (None: one layer).
    pub lower: Option<LowerLayer>,
}

impl Candidate {
    /// A member of `context` with the given per-column materials (library
    /// indices; `lower` empty for one layer).
    pub fn new(context: &Context, upper: &[u16], lower: &[u16]) -> Candidate {
        Candidate {
            shaped: context.shaped,
            upper_materials: upper.to_vec(),
            upper_thickness_um: vec![context.upper_thickness_um; upper.len()],
            lower: context.lower_thickness_um.map(|t| LowerLayer {
                materials: lower.to_vec(),
                thickness_um: t,
            }),
        }
    }

    /// Number of layers (1 or 2).
    pub fn n_layers(&self) -> usize {
        1 + self.lower.is_some() as usize
    }

    /// The distinct materials of the whole design, library indices ascending.
    pub fn material_set(&self) -> Vec<u16> {
        let mut s: Vec<u16> = self.upper_materials.clone();
        if let Some(l) = &self.lower {
            s.extend_from_slice(&l.materials);
        }
        s.sort_unstable();
        s.dedup();
        s
    }

    /// The family label, e.g. `shaped/2L/40+40mm/MAT1+MAT2+MAT3`.
    pub fn family_label(&self, library: &MaterialLibrary) -> String {
        let names = library.names();
        let set: Vec<&str> = self
            .material_set()
            .iter()
            .map(|&m| names[m as usize].as_str())
            .collect();
        let ctx = Context {
            shaped: self.shaped,
            upper_thickness_um: self.upper_thickness_um.first().copied().unwrap_or(0),
            lower_thickness_um: self.lower.as_ref().map(|l| l.thickness_um),
        };
        let thick = if self.uniform_thickness() {
            ctx.label()
        } else {
            format!("{}(profiled)", ctx.label())
        };
        format!("{thick}/{}", set.join("+"))
    }

    /// Whether the upper thickness is the same in every column.
    pub fn uniform_thickness(&self) -> bool {
        self.upper_thickness_um.windows(2).all(|w| w[0] == w[1])
    }

    /// The context of a uniform-thickness candidate.
    pub fn context(&self) -> Option<Context> {
        self.uniform_thickness().then(|| Context {
            shaped: self.shaped,
            upper_thickness_um: self.upper_thickness_um[0],
            lower_thickness_um: self.lower.as_ref().map(|l| l.thickness_um),
        })
    }

    /// The design, with material names from `library`.
    pub fn to_design(&self, name: &str, description: &str, library: &MaterialLibrary) -> Design {
        let names = library.names();
        let n = self.upper_materials.len();
        let mut layers = vec![LayerSpec {
            materials: self
                .upper_materials
                .iter()
                .map(|&m| names[m as usize].clone())
                .collect(),
            thickness_m: self
                .upper_thickness_um
                .iter()
                .map(|&t| t as f64 * 1e-6)
                .collect(),
        }];
        if let Some(l) = &self.lower {
            layers.push(LayerSpec {
                materials: l
                    .materials
                    .iter()
                    .map(|&m| names[m as usize].clone())
                    .collect(),
                thickness_m: vec![l.thickness_um as f64 * 1e-6; n],
            });
        }
        Design {
            name: name.into(),
            description: description.into(),
            geometry: if self.shaped {
                Geometry::Shaped
            } else {
                Geometry::Flat
            },
            layers,
        }
    }

    /// The candidate of a design of one or two layers whose materials are all
    /// in `library` and whose lower layer (if any) has a uniform thickness;
    /// None otherwise.
    pub fn from_design(design: &Design, library: &MaterialLibrary) -> Option<Candidate> {
        let names = library.names();
        let idx = |m: &String| names.iter().position(|n| n == m).map(|p| p as u16);
        let up = design.layers.first()?;
        if design.layers.len() > 2 {
            return None;
        }
        let upper_materials = up.materials.iter().map(idx).collect::<Option<Vec<_>>>()?;
        let upper_thickness_um = up
            .thickness_m
            .iter()
            .map(|t| (t * 1e6).round() as u32)
            .collect();
        let lower = match design.layers.get(1) {
            None => None,
            Some(l) => {
                let materials = l.materials.iter().map(idx).collect::<Option<Vec<_>>>()?;
                let t = (l.thickness_m[0] * 1e6).round() as u32;
                if l.thickness_m.iter().any(|x| (x * 1e6).round() as u32 != t) {
                    return None;
                }
                Some(LowerLayer {
                    materials,
                    thickness_um: t,
                })
            }
        };
        Some(Candidate {
            shaped: design.geometry == Geometry::Shaped,
            upper_materials,
            upper_thickness_um,
            lower,
        })
    }

    /// Number of contiguous runs (zones) of each layer, centre line outward.
    pub fn zones(&self) -> (usize, Option<usize>) {
        let runs = |m: &[u16]| 1 + m.windows(2).filter(|w| w[0] != w[1]).count();
        (
            runs(&self.upper_materials),
            self.lower.as_ref().map(|l| runs(&l.materials)),
        )
    }
}

/// One family: a context and a material set.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Family {
    /// Shared geometry and thicknesses.
    pub context: Context,
    /// The material set `S`, library indices ascending.
    pub set: MaterialSet,
}

/// A family's material set: 1 to 3 library indices, ascending, held inline
/// (a 256-material library has 1.1·10⁷ families, and a heap list each
/// would double their memory). Reads as a slice; serialises as a list.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(into = "Vec<u16>", try_from = "Vec<u16>")]
pub struct MaterialSet {
    len: u8,
    items: [u16; 3],
}

impl MaterialSet {
    /// The set of `items` (at most 3; ascending, as the space makes them).
    pub fn new(items: &[u16]) -> MaterialSet {
        assert!(items.len() <= 3, "a material set has at most 3 members");
        let mut a = [0u16; 3];
        a[..items.len()].copy_from_slice(items);
        MaterialSet {
            len: items.len() as u8,
            items: a,
        }
    }
}

impl std::ops::Deref for MaterialSet {
    type Target = [u16];
    fn deref(&self) -> &[u16] {
        &self.items[..self.len as usize]
    }
}

impl std::fmt::Debug for MaterialSet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl From<MaterialSet> for Vec<u16> {
    fn from(s: MaterialSet) -> Vec<u16> {
        s.to_vec()
    }
}

impl TryFrom<Vec<u16>> for MaterialSet {
    type Error = String;
    fn try_from(v: Vec<u16>) -> Result<MaterialSet, String> {
        if v.len() > 3 {
            return Err(format!("a material set of {} members (at most 3)", v.len()));
        }
        Ok(MaterialSet::new(&v))
    }
}

/// The k-subsets of `items` in lexicographic order.
pub fn subsets(items: &[u16], k: usize) -> Vec<Vec<u16>> {
    fn rec(start: usize, k: usize, items: &[u16], cur: &mut Vec<u16>, out: &mut Vec<Vec<u16>>) {
        if cur.len() == k {
            out.push(cur.clone());
            return;
        }
        for i in start..items.len() {
            cur.push(items[i]);
            rec(i + 1, k, items, cur, out);
            cur.pop();
        }
    }
    let mut out = Vec::new();
    rec(0, k, items, &mut Vec::new(), &mut out);
    out
}

/// Library indices the spec allows, in library order.
pub fn allowed_materials(space: &SpaceSpec, library: &MaterialLibrary) -> Vec<u16> {
    let names = library.names();
    (0..names.len() as u16)
        .filter(|&i| space.materials.is_empty() || space.materials.contains(&names[i as usize]))
        .collect()
}

/// The contexts of a spec in a fixed order (geometry, layers, thicknesses),
/// with the tallest unloaded column height \[mm\] of each, given the largest
/// clearance `clearance_max_mm`.
pub fn contexts(space: &SpaceSpec, clearance_max_mm: f64) -> Vec<(Context, f64)> {
    let mut out = Vec::new();
    for &g in &space.geometry {
        let shaped = g == Geometry::Shaped;
        for &layers in &space.layers {
            for &tu in &space.upper_thickness_mm {
                let lowers: Vec<Option<f64>> = if layers == 2 {
                    space.lower_thickness_mm.iter().map(|&t| Some(t)).collect()
                } else {
                    vec![None]
                };
                for tl in lowers {
                    let h = tu + tl.unwrap_or(0.0) + if shaped { clearance_max_mm } else { 0.0 };
                    let ctx = Context {
                        shaped,
                        upper_thickness_um: (tu * 1e3).round() as u32,
                        lower_thickness_um: tl.map(|t| (t * 1e3).round() as u32),
                    };
                    out.push((ctx, h));
                }
            }
        }
    }
    out
}

/// The assignment rule's state machine over the columns, shared by the
/// exact stage's dynamic programme and by the counting of designs.
///
/// A state is (materials used so far as a bit mask over the family's set,
/// and under the zones rule the current material and the zones used in each
/// layer). Options at a column are pairs (upper, lower) of set positions
/// (`lower = 0` with one layer).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RuleMachine {
    /// Set size `k` (1–3).
    pub k: usize,
    /// Layers (1 or 2).
    pub layers: usize,
    /// Most zones per layer (None: per-column).
    pub max_zones: Option<usize>,
}

impl RuleMachine {
    /// The machine of `rule` for a set of `k` materials on `layers` layers.
    pub fn new(rule: AssignmentRule, max_zones: usize, k: usize, layers: usize) -> RuleMachine {
        RuleMachine {
            k,
            layers,
            max_zones: (rule == AssignmentRule::Zones).then_some(max_zones.max(1)),
        }
    }

    /// Options per column: `k` or `k²`.
    pub fn n_options(&self) -> usize {
        if self.layers == 2 {
            self.k * self.k
        } else {
            self.k
        }
    }

    /// Set positions (upper, lower) of option `o`.
    #[inline]
    pub fn option(&self, o: usize) -> (usize, usize) {
        if self.layers == 2 {
            (o / self.k, o % self.k)
        } else {
            (o, 0)
        }
    }

    fn zone_dims(&self) -> (usize, usize) {
        match self.max_zones {
            None => (1, 1),
            Some(z) => (self.k * z, if self.layers == 2 { self.k * z } else { 1 }),
        }
    }

    /// Number of states.
    pub fn n_states(&self) -> usize {
        let (a, b) = self.zone_dims();
        (1 << self.k) * a * b
    }

    /// The full mask: every material of the set used.
    pub fn full_mask(&self) -> usize {
        (1 << self.k) - 1
    }

    /// Mask of a state.
    #[inline]
    pub fn mask_of(&self, state: usize) -> usize {
        let (a, b) = self.zone_dims();
        state / (a * b)
    }

    fn encode(&self, mask: usize, za: usize, zb: usize) -> usize {
        let (a, b) = self.zone_dims();
        (mask * a + za) * b + zb
    }

    /// The state after the first column takes option `o`.
    #[inline]
    pub fn start(&self, o: usize) -> usize {
        let (u, l) = self.option(o);
        let mask = (1 << u) | if self.layers == 2 { 1 << l } else { 0 };
        match self.max_zones {
            None => mask,
            Some(z) => self.encode(mask, u * z, if self.layers == 2 { l * z } else { 0 }),
        }
    }

    /// The state after `state` when the next column takes option `o`, or None
    /// if the zone limit forbids it.
    #[inline]
    pub fn step(&self, state: usize, o: usize) -> Option<usize> {
        let (u, l) = self.option(o);
        let add = (1 << u) | if self.layers == 2 { 1 << l } else { 0 };
        match self.max_zones {
            None => Some(state | add),
            Some(z) => {
                let (a, b) = self.zone_dims();
                let mask = state / (a * b);
                let za = (state / b) % a;
                let zb = state % b;
                let (cu, nu) = (za / z, za % z);
                let nu2 = if u == cu { nu } else { nu + 1 };
                if nu2 >= z {
                    return None;
                }
                let zb2 = if self.layers == 2 {
                    let (cl, nl) = (zb / z, zb % z);
                    let nl2 = if l == cl { nl } else { nl + 1 };
                    if nl2 >= z {
                        return None;
                    }
                    l * z + nl2
                } else {
                    0
                };
                Some(self.encode(mask | add, u * z + nu2, zb2))
            }
        }
    }

    /// Number of assignments of `n` columns that use every material of the
    /// set (the family's size), as f64 (exact below 2^53).
    pub fn count(&self, n: usize) -> f64 {
        let s = self.n_states();
        let mut cnt = vec![0.0f64; s];
        for o in 0..self.n_options() {
            cnt[self.start(o)] += 1.0;
        }
        for _ in 1..n {
            let mut next = vec![0.0f64; s];
            for (st, &c) in cnt.iter().enumerate() {
                if c == 0.0 {
                    continue;
                }
                for o in 0..self.n_options() {
                    if let Some(t) = self.step(st, o) {
                        next[t] += c;
                    }
                }
            }
            cnt = next;
        }
        cnt.iter()
            .enumerate()
            .filter(|(st, _)| self.mask_of(*st) == self.full_mask())
            .map(|(_, c)| c)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn context_labels_print_thicknesses_exactly() {
        // 41297 µm × 1e-3 is 41.297000000000004 in floating point; the label is written
        // from the integer µm.
        let c = Context {
            shaped: true,
            upper_thickness_um: 41_297,
            lower_thickness_um: Some(40_000),
        };
        assert_eq!(c.label(), "shaped/2L/41.297+40mm");
        let c = Context {
            shaped: false,
            upper_thickness_um: 48_300,
            lower_thickness_um: None,
        };
        assert_eq!(c.label(), "flat/1L/48.3mm");
        assert_eq!(fmt_mm(500), "0.5");
        assert_eq!(fmt_mm(1), "0.001");
        assert_eq!(fmt_mm(120_050), "120.05");
    }

    fn binom(n: u64, k: u64) -> u64 {
        (0..k).fold(1, |acc, i| acc * (n - i) / (i + 1))
    }

    /// Brute force: every assignment of `n` columns, checked directly.
    fn brute_count(m: &RuleMachine, n: usize) -> u64 {
        let no = m.n_options();
        let mut cnt = 0;
        for idx in 0..(no as u64).pow(n as u32) {
            let mut x = idx;
            let opts: Vec<usize> = (0..n)
                .map(|_| {
                    let o = (x % no as u64) as usize;
                    x /= no as u64;
                    o
                })
                .collect();
            let up: Vec<usize> = opts.iter().map(|&o| m.option(o).0).collect();
            let lo: Vec<usize> = opts.iter().map(|&o| m.option(o).1).collect();
            let runs = |v: &[usize]| 1 + v.windows(2).filter(|w| w[0] != w[1]).count();
            let mut mask = 0;
            for i in 0..n {
                mask |= 1 << up[i];
                if m.layers == 2 {
                    mask |= 1 << lo[i];
                }
            }
            let zones_ok = match m.max_zones {
                None => true,
                Some(z) => runs(&up) <= z && (m.layers == 1 || runs(&lo) <= z),
            };
            if zones_ok && mask == m.full_mask() {
                cnt += 1;
            }
        }
        cnt
    }

    #[test]
    fn rule_counts_match_brute_force() {
        for (rule, z, k, layers, n) in [
            (AssignmentRule::PerColumn, 1, 3, 1, 6),
            (AssignmentRule::PerColumn, 1, 2, 2, 5),
            (AssignmentRule::Zones, 2, 3, 1, 6),
            (AssignmentRule::Zones, 3, 2, 2, 5),
            (AssignmentRule::Zones, 2, 3, 2, 4),
            (AssignmentRule::Zones, 1, 1, 2, 4),
        ] {
            let m = RuleMachine::new(rule, z, k, layers);
            assert_eq!(
                m.count(n) as u64,
                brute_count(&m, n),
                "{rule:?} z={z} k={k} layers={layers}"
            );
        }
    }

    #[test]
    fn zone_counts_match_the_closed_form() {
        // One layer, k materials, at most Z zones, all k used: inclusion–exclusion
        // over the closed form Σ_r C(n−1, r−1) k (k−1)^(r−1) of "at most Z runs".
        let runs_at_most = |k: u64, z: u64| -> u64 {
            if k == 0 {
                return 0;
            }
            (1..=z)
                .map(|r| binom(12, r - 1) * k * (k - 1).pow(r as u32 - 1))
                .sum()
        };
        for z in [2usize, 3, 4, 5] {
            let m = RuleMachine::new(AssignmentRule::Zones, z, 3, 1);
            let z = z as u64;
            let want = runs_at_most(3, z) as i64 - 3 * runs_at_most(2, z) as i64
                + 3 * runs_at_most(1, z) as i64;
            assert_eq!(m.count(13) as i64, want);
        }
        // Per-column, two layers, 3 materials: 9^13 − 3·4^13 + 3·1.
        let m = RuleMachine::new(AssignmentRule::PerColumn, 1, 3, 2);
        assert_eq!(m.count(13) as u64, 9u64.pow(13) - 3 * 4u64.pow(13) + 3);
    }
}
