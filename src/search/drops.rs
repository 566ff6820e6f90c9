//! A chain's table of drops `d(F_k)` \[m\] on the force grid, stored or
//! summed from shared parts.
//!
//! A chain's drop at grid force `F_k` is (`chain`)
//!
//! ```text
//! d(F_k) = ((D_i + δ_T,i(F_k)) + L_1 ε_1(F_k)) + L_2 ε_2(F_k)        [m]
//! ```
//!
//! summed in that order. The first term belongs to the column (its
//! clearance and tissue), the others to the stack's pieces: when every
//! column of a context has the same piece thicknesses (a flat surface),
//! each piece term `L_j ε_j` is the same table for every column of an
//! option. A surface of 608 cells and a library of 64 materials has
//! 4,160 options, so storing every `(option, column)` table takes
//! 2.5 million tables (about 8 GB at the whole grid), while the parts take
//! `608 + 2·4,160`. [`Drops::Sum`] holds the parts and adds them when an
//! entry is read, in the same order as a stored table was summed, so every
//! entry is the same, bit for bit (the test in `bottleneck` checks it).
//!
//! A stored table is also kept non-decreasing by a running maximum, which
//! only acts on a NaN: the parts are each non-decreasing in `k` and
//! rounding is monotone, so their sum is too, and a sum of finite or `+∞`
//! non-negative terms over a finite base has no NaN. Parts that could
//! make one (a negative or NaN entry in a piece term) fail
//! [`is_valid_term`], and the chain's table is then stored.
//!
//! **Hot path.** The exact stage's tests read these entries millions of
//! times; they read them through a [`DropView`], three slices of the same
//! length added in a fixed order (a stored table's view adds two slices
//! of zeros, which leaves every entry as it is), so that the loop has one
//! shape whatever the table's form.

use std::sync::Arc;

/// Longest table a [`DropView`] of a stored table can have (the zeros it
/// adds). The exact stage's grid has 417 entries.
pub const MAX_ROWS: usize = 1024;

static ZEROS: [f64; MAX_ROWS] = [0.0; MAX_ROWS];

/// A chain's drops `d(F_k)` \[m\], `k` over the first `len()` grid forces.
#[derive(Debug, Clone, PartialEq)]
pub enum Drops {
    /// Every entry, stored.
    Stored(Vec<f64>),
    /// `(base[k] + terms[0][k]) + terms[1][k]` (a missing term is 0): the
    /// column's `D_i + δ_T,i(F_k)` and the pieces' `L_j ε_j(F_k)`, shared.
    Sum {
        /// `D_i + δ_T,i(F_k)` \[m\].
        base: Arc<[f64]>,
        /// `L_j ε_j(F_k)` \[m\] per piece, top first (at most two).
        terms: Vec<Arc<[f64]>>,
        /// Entries of the table.
        len: usize,
    },
}

impl Default for Drops {
    fn default() -> Drops {
        Drops::Stored(Vec::new())
    }
}

impl Drops {
    /// The summed table of its first `len` entries. Its parts must pass
    /// [`is_valid_base`] and [`is_valid_term`] (checked once per part where
    /// it is made, not per table; a debug build checks them here too), be
    /// at least `len` long, and be at most two terms.
    pub fn sum(base: Arc<[f64]>, terms: Vec<Arc<[f64]>>, len: usize) -> Drops {
        assert!(
            len <= MAX_ROWS && base.len() >= len && terms.len() <= 2,
            "a summed drop table of {len} rows from a base of {} and {} terms",
            base.len(),
            terms.len()
        );
        assert!(
            terms.iter().all(|t| t.len() >= len),
            "a term shorter than the table"
        );
        debug_assert!(is_valid_base(&base[..len]) && terms.iter().all(|t| is_valid_term(t)));
        Drops::Sum { base, terms, len }
    }

    /// Entries of the table.
    pub fn len(&self) -> usize {
        match self {
            Drops::Stored(v) => v.len(),
            Drops::Sum { len, .. } => *len,
        }
    }

    /// Whether the table has no entry.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The view the tests read.
    #[inline]
    pub fn view(&self) -> DropView<'_> {
        match self {
            Drops::Stored(v) => {
                assert!(v.len() <= MAX_ROWS, "a drop table beyond {MAX_ROWS} rows");
                DropView {
                    base: v,
                    upper: &ZEROS[..v.len()],
                    lower: &ZEROS[..v.len()],
                }
            }
            Drops::Sum { base, terms, len } => DropView {
                base: &base[..*len],
                upper: terms.first().map_or(&ZEROS[..*len], |t| &t[..*len]),
                lower: terms.get(1).map_or(&ZEROS[..*len], |t| &t[..*len]),
            },
        }
    }

    /// Entry `k` \[m\].
    #[inline]
    pub fn at(&self, k: usize) -> f64 {
        self.view().at(k)
    }

    /// Entry `k`, or None beyond the table.
    #[inline]
    pub fn get(&self, k: usize) -> Option<f64> {
        (k < self.len()).then(|| self.at(k))
    }

    /// Every entry \[m\].
    pub fn to_vec(&self) -> Vec<f64> {
        let v = self.view();
        (0..v.len()).map(|k| v.at(k)).collect()
    }
}

/// Whether `base` may be a [`Drops::Sum`]'s column part: finite and
/// non-decreasing.
pub fn is_valid_base(base: &[f64]) -> bool {
    base.iter().all(|x| x.is_finite()) && base.windows(2).all(|w| w[0] <= w[1])
}

/// Whether `term` may be a [`Drops::Sum`]'s piece term: every entry `≥ 0`
/// (possibly `+∞`, never NaN) and non-decreasing.
pub fn is_valid_term(term: &[f64]) -> bool {
    term.iter().all(|&x| x >= 0.0) && term.windows(2).all(|w| w[0] <= w[1])
}

/// Three slices of one length whose sum, `(base[k] + upper[k]) + lower[k]`,
/// is a [`Drops`] table's entry `k` \[m\].
#[derive(Debug, Clone, Copy)]
pub struct DropView<'a> {
    base: &'a [f64],
    upper: &'a [f64],
    lower: &'a [f64],
}

impl<'a> DropView<'a> {
    /// Entries of the table.
    #[inline]
    pub fn len(&self) -> usize {
        self.base.len()
    }

    /// Whether the table has no entry.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.base.is_empty()
    }

    /// Entry `k` \[m\].
    #[inline]
    pub fn at(&self, k: usize) -> f64 {
        (self.base[k] + self.upper[k]) + self.lower[k]
    }

    /// Entry `k`, or None beyond the table.
    #[inline]
    pub fn get(&self, k: usize) -> Option<f64> {
        (k < self.len()).then(|| self.at(k))
    }

    /// The first `len` entries.
    #[inline]
    pub fn prefix(&self, len: usize) -> DropView<'a> {
        DropView {
            base: &self.base[..len],
            upper: &self.upper[..len],
            lower: &self.lower[..len],
        }
    }

    /// `#{k : d_k ≤ y}` (the table is non-decreasing).
    #[inline]
    pub fn partition_point(&self, y: f64) -> usize {
        self.partition_point_from(0, y)
    }

    /// The partition point `#{k : d_k ≤ y}`, given one at or below it
    /// (`p`, the point of a smaller `y`): galloping from `p`, so a short
    /// advance costs a comparison or two and a long one a logarithmic search.
    #[inline]
    pub fn advance_partition(&self, p: usize, y: f64) -> usize {
        let n = self.len();
        if p >= n || self.at(p) > y {
            return p;
        }
        // d[..=p] ≤ y: gallop for an index above it.
        let (mut lo, mut step) = (p + 1, 1);
        let hi = loop {
            let probe = lo + step - 1;
            if probe >= n {
                break n;
            }
            if self.at(probe) > y {
                break probe;
            }
            lo = probe + 1;
            step *= 2;
        };
        self.prefix(hi).partition_point_from(lo, y)
    }

    /// `#{k : d_k ≤ y}` for a `from` with `d[..from] ≤ y`: a binary search
    /// of the entries from `from` on.
    #[inline]
    fn partition_point_from(&self, from: usize, y: f64) -> usize {
        let (mut lo, mut hi) = (from, self.len());
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if self.at(mid) <= y {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        lo
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sum_reads_as_the_stored_sum_and_searches_alike() {
        let base: Arc<[f64]> = (0..50).map(|k| 0.01 + 1e-3 * k as f64).collect();
        let up: Arc<[f64]> = (0..50).map(|k| 3e-4 * (k as f64).sqrt()).collect();
        let lo: Arc<[f64]> = (0..50).map(|k| 1.1e-4 * k as f64).collect();
        assert!(is_valid_base(&base) && is_valid_term(&up) && is_valid_term(&lo));
        let s = Drops::sum(base.clone(), vec![up.clone(), lo.clone()], 50);
        let stored: Vec<f64> = (0..50)
            .map(|k| {
                let mut d = base[k];
                d += up[k];
                d += lo[k];
                d
            })
            .collect();
        assert_eq!(s.to_vec(), stored);
        let st = Drops::Stored(stored.clone());
        for y in [0.0, 0.01, 0.0305, 0.04, 0.2] {
            let want = stored.partition_point(|&x| x <= y);
            assert_eq!(s.view().partition_point(y), want, "{y}");
            assert_eq!(st.view().partition_point(y), want, "{y}");
            for p in 0..=want {
                assert_eq!(s.view().advance_partition(p, y), want, "{y} from {p}");
            }
        }
        // A NaN or negative piece term, or a decreasing base, is refused;
        // an infinite one (a stress the law cannot reach) is not.
        let nan: Vec<f64> = (0..50)
            .map(|k| if k == 7 { f64::NAN } else { 0.0 })
            .collect();
        assert!(!is_valid_term(&nan));
        assert!(!is_valid_term(&[0.0, -1e-9]));
        assert!(is_valid_term(&[0.0, 1.0, f64::INFINITY]));
        let down: Vec<f64> = (0..50).map(|k| -(k as f64)).collect();
        assert!(!is_valid_base(&down));
        assert!(!is_valid_base(&[0.0, f64::INFINITY]));
    }
}
