//! The memory a search needs, estimated from its spec before anything is
//! built, so that a search too large for the machine is refused with the
//! estimate and the field to change instead of aborting part-way.
//!
//! The estimate adds what grows with the space (docs/model.md §3 counts):
//!
//! - per family of the space (`F = contexts × Σ_k C(M, k)`, `M` allowed
//!   materials, `k` over `space.set_sizes`, contexts over the thicknesses,
//!   layers and geometries within the height limit): its entry in the setup,
//!   its record in the state and its share of the checkpoint's text,
//!   [`BYTES_PER_FAMILY`];
//! - per context: its chain tables, tabulated for the material options
//!   the exact stage tries (`M` for one layer, `M²` for two), one chain per
//!   column, [`BYTES_PER_CHAIN`] each, twice that on a shaped surface (its
//!   families' optima lie above the heads' PMR, so the ordering completes
//!   the tables of most options while their heads stay: both are held).
//!   A flat context of a surface sums its tables from shared parts
//!   (`search::drops`): [`BYTES_PER_SUMMED_CHAIN`] per chain and
//!   [`BYTES_PER_SUMMED_OPTION`] per option;
//! - a fixed part for the program, the library, the occupant and the
//!   evaluations of the later stages, [`BASE_BYTES`] ([`SURFACE_BASE_BYTES`]
//!   on a surface).
//!
//! The constants are set from measured peaks (maximum resident set) of
//! the strip search (`designs/search-strip.toml`, 29 MB), of the strip spec
//! on a 64-material library and of the whole-seat search on 8 and 64
//! materials (docs/search.md, "Memory"); the estimate is meant to lie above
//! the peak, the chain part being an upper bound (the exact stage
//! tabulates only the options its families reach).

use super::bottleneck::SUMMED_FROM_COLUMNS;
use super::space::{allowed_materials, contexts};
use super::spec::SearchSpec;
use crate::materials::MaterialLibrary;
use crate::occupant::Occupant;

/// Fixed part of a search's memory \[bytes\].
pub const BASE_BYTES: u64 = 48 << 20;
/// Fixed part of a surface search's memory \[bytes\]: the later stages
/// hold 608-cell systems (the QP stage's dense block, its Jacobians).
pub const SURFACE_BASE_BYTES: u64 = 96 << 20;
/// Memory per family of the space \[bytes\].
pub const BYTES_PER_FAMILY: u64 = 320;
/// Memory per tabulated column chain \[bytes\].
pub const BYTES_PER_CHAIN: u64 = 4 << 10;
/// Memory per column chain whose table is summed from shared parts
/// (the chain without a table of its own) \[bytes\].
pub const BYTES_PER_SUMMED_CHAIN: u64 = 512;
/// Memory per stack option of a context with summed tables: its pieces'
/// strain tables and terms on the whole grid \[bytes\].
pub const BYTES_PER_SUMMED_OPTION: u64 = 16 << 10;

/// A search's estimated memory and what it is made of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemoryEstimate {
    /// Families of the space.
    pub families: u64,
    /// Contexts within the height limit.
    pub contexts: u64,
    /// Column chains the chain tables may hold.
    pub chains: u64,
    /// The chain tables' part of the estimate \[bytes\].
    pub chain_bytes: u64,
    /// The estimate \[bytes\].
    pub bytes: u64,
}

impl MemoryEstimate {
    /// The spec field that most reduces the estimate: the one behind its
    /// largest part.
    pub fn field_to_change(&self) -> &'static str {
        if self.families.saturating_mul(BYTES_PER_FAMILY) >= self.chain_bytes {
            "space.materials or space.set_sizes (the families: contexts × material sets)"
        } else {
            "space.materials, space.layers or the thickness lists (the chain tables: contexts × material options × columns)"
        }
    }
}

/// `C(n, k)`, saturating.
fn binomial(n: u64, k: u64) -> u64 {
    if k > n {
        return 0;
    }
    let k = k.min(n - k);
    let mut c: u128 = 1;
    for i in 0..k as u128 {
        c = c * (n as u128 - i) / (i + 1);
        if c > u64::MAX as u128 {
            return u64::MAX;
        }
    }
    c as u64
}

/// Estimates the memory of a search of `spec` on `library` and `occupant`
/// (see the module docs). Nothing of the space is built.
pub fn estimate(
    spec: &SearchSpec,
    library: &MaterialLibrary,
    occupant: &Occupant,
) -> MemoryEstimate {
    let m = allowed_materials(&spec.space, library).len() as u64;
    let n = occupant.n_columns() as u64;
    let dmax_mm = occupant
        .columns
        .iter()
        .map(|c| c.clearance_m)
        .fold(0.0, f64::max)
        * 1e3;
    let sets: u64 = spec
        .space
        .set_sizes
        .iter()
        .map(|&k| binomial(m, k as u64))
        .fold(0, u64::saturating_add);
    let mut n_contexts = 0u64;
    let mut chains = 0u64;
    let mut chain_bytes = 0u64;
    for (ctx, height_mm) in contexts(&spec.space, dmax_mm) {
        if height_mm > spec.constraints.max_total_height_mm + 1e-9 {
            continue;
        }
        n_contexts += 1;
        let options = if ctx.n_layers() == 2 {
            m.saturating_mul(m)
        } else {
            m
        };
        let here = options.saturating_mul(n);
        chains = chains.saturating_add(here);
        // A flat context of many columns has one thickness per layer, so
        // its tables are summed (`bottleneck::SUMMED_FROM_COLUMNS`).
        let summed = !ctx.shaped && n >= SUMMED_FROM_COLUMNS as u64;
        let bytes = if summed {
            here.saturating_mul(BYTES_PER_SUMMED_CHAIN)
                .saturating_add(options.saturating_mul(BYTES_PER_SUMMED_OPTION))
        } else if spec.space.is_surface() {
            here.saturating_mul(2 * BYTES_PER_CHAIN)
        } else {
            here.saturating_mul(BYTES_PER_CHAIN)
        };
        chain_bytes = chain_bytes.saturating_add(bytes);
    }
    let families = n_contexts.saturating_mul(sets);
    let base = if spec.space.is_surface() {
        SURFACE_BASE_BYTES
    } else {
        BASE_BYTES
    };
    let bytes = base
        .saturating_add(families.saturating_mul(BYTES_PER_FAMILY))
        .saturating_add(chain_bytes);
    MemoryEstimate {
        families,
        contexts: n_contexts,
        chains,
        chain_bytes,
        bytes,
    }
}

/// Bytes as a short text in MiB or GiB.
pub fn bytes_text(b: u64) -> String {
    let mib = b as f64 / (1u64 << 20) as f64;
    if mib >= 1024.0 {
        format!("{:.1} GiB", mib / 1024.0)
    } else if mib >= 1.0 {
        format!("{mib:.0} MiB")
    } else {
        format!("{} KiB", b.div_ceil(1024))
    }
}

/// Refuses an estimate above `limit` bytes (`what` names the limit, e.g.
/// "--max-memory" or "the available memory"), naming the field to change.
pub fn check(estimate: &MemoryEstimate, limit: u64, what: &str) -> Result<(), String> {
    if estimate.bytes <= limit {
        return Ok(());
    }
    Err(format!(
        "the search needs about {} ({} families in {} contexts, up to {} column chains), more than {what} ({}); \
         make the space smaller by changing {}, or raise --max-memory",
        bytes_text(estimate.bytes),
        estimate.families,
        estimate.contexts,
        estimate.chains,
        bytes_text(limit),
        estimate.field_to_change()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Measured peaks (maximum resident set, `/usr/bin/time -v`, this
    /// program's optimised build): the strip search
    /// (`designs/search-strip.toml`) 29,280 KiB; the strip spec on the
    /// 64-material library of docs/scale-out.md 439,444 KiB. The estimate
    /// must lie above each peak and within 2× of it.
    #[test]
    fn the_estimate_of_the_strip_search_lies_above_its_measured_peak() {
        let spec = crate::io::search_spec_file::strip_spec();
        let e = estimate(
            &spec,
            &crate::io::defaults::embedded_library(),
            &crate::io::defaults::reference_occupant(),
        );
        assert_eq!((e.families, e.contexts), (336, 4));
        let measured = 29_280u64 * 1024;
        assert!(
            e.bytes >= measured && e.bytes <= 2 * measured,
            "estimate {} against the measured {}",
            bytes_text(e.bytes),
            bytes_text(measured)
        );
    }

    /// A flat surface sums its tables from shared parts: measured peaks on
    /// the reference surface (608 cells, flat, one and two layers, sets of
    /// 2 and 3): the whole 8-material search 110,220 KiB (`/usr/bin/time`,
    /// `--threads 2`), the 64-material exact stage 999,812 KiB (`VmHWM`;
    /// docs/performance.md). The estimate must lie above each and within
    /// 2× of it.
    #[test]
    fn the_estimate_of_a_surface_search_lies_above_its_measured_peaks() {
        let text = "name = \"s\"\n[space]\nsurface = true\ngeometry = [\"flat\"]\nlayers = [1, 2]\nmaterials = []\nset_sizes = [2, 3]\n";
        let occupant = crate::io::defaults::reference_surface().occupant;
        for (n, measured_kib) in [(8usize, 110_220u64), (64, 999_812)] {
            let lib = crate::materials::variants::with_stiffer_variants(
                &crate::io::defaults::embedded_library(),
                n,
            );
            let spec = crate::io::search_spec_file::parse_spec(text, "s.toml").unwrap();
            let e = estimate(&spec, &lib, &occupant);
            assert_eq!(e.chains, (n * n + n) as u64 * 608);
            let measured = measured_kib * 1024;
            assert!(
                e.bytes >= measured && e.bytes <= 2 * measured,
                "{n} materials: estimate {} against the measured {}",
                bytes_text(e.bytes),
                bytes_text(measured)
            );
        }
    }

    #[test]
    fn binomials_are_pascals() {
        assert_eq!(binomial(5, 2), 10);
        assert_eq!(binomial(64, 3), 41664);
        assert_eq!(binomial(3, 5), 0);
        assert_eq!(binomial(1000, 500), u64::MAX, "saturates");
    }

    #[test]
    fn an_estimate_above_the_limit_is_refused_naming_the_field() {
        let e = MemoryEstimate {
            families: 3_000_000,
            contexts: 72,
            chains: 1000,
            chain_bytes: 1000 * BYTES_PER_CHAIN,
            bytes: 5 << 30,
        };
        let msg = check(&e, 4 << 30, "--max-memory").unwrap_err();
        assert!(
            msg.contains("about 5.0 GiB") && msg.contains("4.0 GiB"),
            "{msg}"
        );
        assert!(
            msg.contains("space.set_sizes") && msg.contains("--max-memory"),
            "{msg}"
        );
        assert!(check(&e, 6 << 30, "--max-memory").is_ok());
        assert_eq!(bytes_text(1024), "1 KiB");
        assert_eq!(bytes_text(92 << 20), "92 MiB");
    }
}
