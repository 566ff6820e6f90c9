//! The search's state and results: what a checkpoint holds
//! ([`SearchState`]), what a finished search returns ([`SearchResult`],
//! [`RankedDesign`], [`Certificate`], [`ParetoEntry`], …), the stages'
//! names and the errors. Plain data: every other file of the search depends
//! on this one, and it on none of them but the space, the evaluation and
//! the spec.

use super::evaluate::{Evaluation, SweepOutcome};
use super::objectives::StiffReference;
use super::space::Candidate;
use super::spec::SearchSpec;
use crate::contact::ContactError;
use crate::smooth::SmoothStop;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Version of the checkpointed state.
pub const STATE_VERSION: u32 = 5;

/// Errors of a search (bad setup; numerical outcomes are data).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SearchError {
    /// The occupant or a material could not be assembled.
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// The state belongs to another spec, library or occupant.
    #[error("the checkpoint was made with another {what}: refusing to resume (start a new search, or resume with the original inputs)")]
    Fingerprint {
        /// What differs: "spec", "material library", "occupant", "shard" or "program version".
        what: String,
    },
    /// An objective cannot be computed.
    #[error("objectives.{field}: {reason}")]
    Objective {
        /// Field under `objectives` in the spec.
        field: String,
        /// What is wrong with the field's value.
        reason: String,
    },
    /// A checkpointed state whose contents do not fit the setup (a
    /// per-column array of the wrong length, a material index outside the
    /// library, a non-finite number, …).
    #[error("not a usable checkpoint: {field}: {reason}")]
    InvalidState {
        /// The field path inside the state, e.g. `families[3].designs[0][1].upper_materials`.
        field: String,
        /// Why it is refused.
        reason: String,
    },
    /// The space is empty.
    #[error("the design space is empty: {0}")]
    EmptySpace(String),
    /// The search would need more memory than it may use (see
    /// `search::memory`).
    #[error("{0}")]
    Memory(String),
    /// The QP stage's neighbours do not fit the occupant's columns.
    #[error("the smoothing stencil does not fit the occupant: {0}")]
    Stencil(String),
}

/// A stage of the search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Stage {
    /// The exact static stage: the proven least static PMR per family.
    Exact,
    /// Full static solve of the candidates.
    Static,
    /// Linearised response.
    Linear,
    /// QP thickness stage.
    Smooth,
    /// Nonlinear sweep of the top-K.
    Nonlinear,
    /// Every stage has run; the result is final.
    Done,
    /// After a finished search whose spec names a population: the members'
    /// family bounds and the candidates' evaluation for every member
    /// (reported to observers only; a checkpoint never holds it).
    Population,
    /// The population's branch and bound (reported to observers only).
    PopulationBound,
}

impl Stage {
    /// Lower-case name.
    pub fn as_str(&self) -> &'static str {
        match self {
            Stage::Exact => "exact",
            Stage::Static => "static",
            Stage::Linear => "linear",
            Stage::Smooth => "smooth",
            Stage::Nonlinear => "nonlinear",
            Stage::Done => "done",
            Stage::Population => "population",
            Stage::PopulationBound => "branch-and-bound",
        }
    }
}

/// Record of the QP stage on one design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SmoothRecord {
    /// The design before smoothing.
    pub source: Candidate,
    /// Why the loop stopped (None: an error, see `error`).
    pub stop: Option<SmoothStop>,
    /// QP iterations the loop took.
    pub iterations: usize,
    /// Accepted steps.
    pub accepted_steps: usize,
    /// PMR before (None: the stage failed; see `error`).
    pub pmr_before: Option<f64>,
    /// PMR after.
    pub pmr_after: Option<f64>,
    /// CV before.
    pub cv_before: Option<f64>,
    /// CV after.
    pub cv_after: Option<f64>,
    /// `‖D₂t‖` before \[mm\].
    pub roughness_before_mm: Option<f64>,
    /// `‖D₂t‖` after \[mm\].
    pub roughness_after_mm: Option<f64>,
    /// The smoothed design (None if no step was accepted).
    pub result: Option<Candidate>,
    /// Error text if the stage failed on this design.
    pub error: Option<String>,
}

/// What the exact stage proved about one family (checkpointed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FamilyRecord {
    /// Proven lower bound of the family's static PMR (None: no feasible design).
    pub lower_bound_pmr: Option<f64>,
    /// The designs found with their static PMR, best (the family's
    /// optimum) first; empty when the family was pruned.
    pub designs: Vec<(f64, Candidate)>,
}

/// A count of designs, read back: JSON writes a count beyond a float as
/// `null` (see [`Certificate::designs_log10`]), which reads as infinity.
fn count_or_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
}

/// The certificate of the exact static stage, as MILP solvers report it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// The objective proven: `static_pmr`.
    pub objective: String,
    /// Best static PMR found (full static solver).
    pub best: f64,
    /// Proven lower bound of the static PMR over the whole space.
    pub lower_bound: f64,
    /// `best − lower_bound`.
    pub gap: f64,
    /// Designs in the space (every family's members).
    #[serde(deserialize_with = "count_or_null")]
    pub designs_in_space: f64,
    /// Of those, in contexts taller than the height limit (no solve needed).
    #[serde(deserialize_with = "count_or_null")]
    pub designs_pruned_by_height: f64,
    /// `log10` of `designs_in_space` and `designs_pruned_by_height` when
    /// they exceed the range of a float (a surface search's per-cell space,
    /// ~10⁵⁸⁰ designs; those fields are then `null`); absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub designs_log10: Option<(f64, f64)>,
    /// Families in the space (height limit passed).
    pub families: usize,
    /// Families with a design within the final candidate threshold (the
    /// best PMR plus the candidate tolerance, or the K-th best family
    /// optimum): each is solved to optimality in every run, sharded or not.
    pub families_solved: usize,
    /// The other families, which hold no candidate: pruned by proof, or
    /// solved before the threshold fell below their optimum.
    pub families_pruned: usize,
}

/// Everything the search has done so far: what a checkpoint holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchState {
    /// [`STATE_VERSION`].
    pub version: u32,
    /// Fingerprints of spec, library and occupant.
    pub fingerprint: Fingerprint,
    /// The search spec, validated.
    pub spec: SearchSpec,
    /// Current stage.
    pub stage: Stage,
    /// The shard this state belongs to (None: the whole search).
    pub shard: Option<Shard>,
    /// Exact stage: one record per family, by canonical family index
    /// (None: not settled yet). Written as runs ([`family_runs`]).
    #[serde(with = "family_runs")]
    pub families: Vec<Option<FamilyRecord>>,
    /// Candidates handed to the dynamic stages (fixed when the exact stage ends).
    pub candidates: Option<Vec<Candidate>>,
    /// Full static evaluations of the candidates.
    pub statics: Vec<Evaluation>,
    /// The certificate (after the static stage).
    pub certificate: Option<Certificate>,
    /// Linear-fidelity evaluations.
    pub linear: Vec<Evaluation>,
    /// QP stage records.
    pub smooth: Vec<SmoothRecord>,
    /// The smooth stage's targets (fixed when it starts).
    pub smooth_targets: Option<Vec<Candidate>>,
    /// The stiff seat's nonlinear (resonance Hz, peak N per m/s²) or the
    /// error (set when the nonlinear stage ends, from unit 0 of `sweeps`).
    pub nonlinear_stiff: Option<Result<(f64, f64), String>>,
    /// The top-K at the start of the nonlinear stage.
    pub nonlinear_targets: Option<Vec<Candidate>>,
    /// The nonlinear stage's units, by unit index: 0 is the stiff seat,
    /// `j + 1` the target `j`; None until swept (a sweep shard fills only its own).
    pub sweeps: Vec<Option<SweepOutcome>>,
    /// Nonlinear evaluations of the targets (set when the nonlinear stage ends).
    pub nonlinear: Vec<Evaluation>,
    /// A sweep shard's: fingerprint of the screened state it was made from
    /// (the merge refuses sweep shards of different screened states).
    pub screen: Option<String>,
}

impl SearchState {
    /// Evaluations of every fidelity so far (exact-stage families count one each).
    pub fn evaluations(&self) -> u64 {
        (self.families.iter().flatten().count()
            + self.statics.len()
            + self.linear.len()
            + self.sweeps.iter().flatten().count()) as u64
    }
}

/// Fingerprints of what a search depends on (FNV-1a of their serialised form).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Fingerprint {
    /// Of the spec.
    pub spec: String,
    /// Of the material library.
    pub library: String,
    /// Of the occupant.
    pub occupant: String,
}

/// Counts for the summary.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SearchSummary {
    /// Families in the space (after height pruning).
    pub families: usize,
    /// Candidates given the dynamic stages.
    pub candidates: usize,
    /// Full static solves.
    pub static_evaluations: usize,
    /// Of those, infeasible.
    pub static_infeasible: usize,
    /// Violations by reason at full static fidelity.
    pub static_violations: BTreeMap<String, u64>,
    /// Linearised evaluations.
    pub linear_evaluations: usize,
    /// Nonlinear sweeps attempted.
    pub nonlinear_attempted: usize,
    /// Of those, failed (linear fidelity kept).
    pub nonlinear_failed: usize,
    /// The stiff seat's linear reference values (the linear ratios' denominators).
    pub stiff: StiffReference,
    /// The stiff seat's nonlinear resonance \[Hz\] and peak [N per m/s²]
    /// (the nonlinear ratios' denominators), if its sweep ran.
    pub stiff_nonlinear: Option<(f64, f64)>,
    /// Whether any material of the ranking is a representative value rather than measured data.
    pub representative_materials: Vec<String>,
}

/// One ranked design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RankedDesign {
    /// Rank (1 = best).
    pub rank: usize,
    /// Family label.
    pub family: String,
    /// The evaluation (score at `evaluation.fidelity`).
    pub evaluation: Evaluation,
}

/// A point of the Pareto front.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoEntry {
    /// Static PMR.
    pub static_pmr: f64,
    /// Contact resonance \[Hz\] at the entry's fidelity.
    pub resonance_hz: f64,
    /// Peak dynamic column force [N per m/s²] at the entry's fidelity.
    pub peak_force_n_per_ms2: f64,
    /// Fidelity of the dynamic values.
    pub fidelity: super::objectives::Fidelity,
    /// Rank in the ranking, if listed there.
    pub rank: Option<usize>,
    /// Family label.
    pub family: String,
    /// The non-dominated design (context, materials and per-column assignment).
    pub candidate: Candidate,
}

/// The finished search: its ranking, certificate, Pareto front, the reference designs'
/// evaluations, the smoothing records and a summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchResult {
    /// Spec name.
    pub name: String,
    /// Ranked feasible designs.
    pub ranking: Vec<RankedDesign>,
    /// The exact stage's certificate.
    pub certificate: Certificate,
    /// Pareto front over (static PMR, resonance, peak dynamic force).
    pub pareto: Vec<ParetoEntry>,
    /// The paper's reference cushions evaluated the same way (not ranked).
    pub references: Vec<(String, Evaluation)>,
    /// QP stage records.
    pub smooth: Vec<SmoothRecord>,
    /// The counts of the run (families, candidates, evaluations per stage).
    pub summary: SearchSummary,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum RunOutcome {
    /// Every stage ran: the ranked result.
    Finished(Box<SearchResult>),
    /// Stopped by the observer; the state was checkpointed.
    Interrupted,
    /// A shard finished its part (families, or sweeps); the state
    /// (checkpointed) awaits the merge.
    ShardFinished,
    /// The screening stages are done and the nonlinear targets fixed
    /// ([`SearchSetup::screen_only`](crate::search::SearchSetup::screen_only)); the state (checkpointed) awaits the
    /// sweeps.
    Screened,
}

/// Which part of the families a run owns: `index` of `count`, 0-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, `0 ≤ index < count`.
    pub index: usize,
    /// Number of shards, at least 1.
    pub count: usize,
}

impl Shard {
    /// Parses `I/N` (0-based `I < N`, `N ≥ 1`).
    pub fn parse(text: &str) -> Result<Shard, String> {
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| format!("'{text}': expected I/N, e.g. 0/4"))?;
        let index: usize = i
            .trim()
            .parse()
            .map_err(|_| format!("'{text}': shard index '{i}' is not a whole number"))?;
        let count: usize = n
            .trim()
            .parse()
            .map_err(|_| format!("'{text}': shard count '{n}' is not a whole number"))?;
        if count == 0 {
            return Err(format!("'{text}': the shard count must be at least 1"));
        }
        if index >= count {
            return Err(format!(
                "'{text}': the shard index is 0-based and must be below the count {count}"
            ));
        }
        Ok(Shard { index, count })
    }

    /// Whether this shard owns the family of canonical index `f`.
    pub fn owns(&self, f: usize) -> bool {
        f % self.count == self.index
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The family records as JSON: a list whose entries are a record, `null`
/// (not settled yet), or `{"repeat": n, "record": R}` for `n ≥ 2`
/// consecutive families with the same entry `R` (a record without designs,
/// or `null`). A 256-material space has 1.1·10⁷ families, nearly all
/// pruned with one of a few bounds, in long runs: their checkpoint is
/// kilobytes instead of half a gigabyte.
pub mod family_runs {
    use super::FamilyRecord;
    use serde::de::{SeqAccess, Visitor};
    use serde::ser::SerializeSeq;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// One entry of the list.
    #[derive(Serialize, Deserialize)]
    #[serde(untagged)]
    pub enum Entry {
        /// `repeat` families with the same `record`.
        Repeat {
            /// How many (at least 2).
            repeat: usize,
            /// Their entry.
            record: Option<FamilyRecord>,
        },
        /// One family's entry.
        One(Option<FamilyRecord>),
    }

    impl Entry {
        /// Families the entry stands for.
        pub fn families(&self) -> usize {
            match self {
                Entry::Repeat { repeat, .. } => *repeat,
                Entry::One(_) => 1,
            }
        }
    }

    /// The most family records a list may hold: 2²⁸, far above any space
    /// a search can run (contexts × 3-sets of 512 materials is 8.9·10⁷),
    /// so that a damaged run count is refused instead of allocated.
    pub const MAX_FAMILIES: usize = 1 << 28;

    /// Writes `records` as runs.
    pub fn serialize<S: Serializer>(
        records: &[Option<FamilyRecord>],
        s: S,
    ) -> Result<S::Ok, S::Error> {
        let mut runs: Vec<(usize, usize)> = Vec::new();
        for (i, r) in records.iter().enumerate() {
            let repeatable = r.as_ref().is_none_or(|r| r.designs.is_empty());
            match runs.last_mut() {
                Some((start, len)) if repeatable && records[*start] == *r => *len += 1,
                _ => runs.push((i, 1)),
            }
        }
        let mut seq = s.serialize_seq(Some(runs.len()))?;
        for (start, len) in runs {
            if len >= 2 {
                seq.serialize_element(&Entry::Repeat {
                    repeat: len,
                    record: records[start].clone(),
                })?;
            } else {
                seq.serialize_element(&records[start])?;
            }
        }
        seq.end()
    }

    /// Reads runs back into one entry per family; a run of fewer than two
    /// is refused.
    pub fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Vec<Option<FamilyRecord>>, D::Error> {
        struct Runs;
        impl<'de> Visitor<'de> for Runs {
            type Value = Vec<Option<FamilyRecord>>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a list of family records and runs")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut out = Vec::new();
                while let Some(e) = seq.next_element::<Entry>()? {
                    match e {
                        Entry::Repeat { repeat, record } => {
                            if repeat < 2 {
                                return Err(serde::de::Error::custom(format!(
                                    "a run of {repeat} family records (runs hold at least 2)"
                                )));
                            }
                            if repeat > MAX_FAMILIES - out.len() {
                                return Err(serde::de::Error::custom(format!(
                                    "more than {MAX_FAMILIES} family records (a run of {repeat})"
                                )));
                            }
                            out.extend(std::iter::repeat_n(record, repeat));
                        }
                        Entry::One(r) => out.push(r),
                    }
                }
                Ok(out)
            }
        }
        d.deserialize_seq(Runs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::space::Context;

    #[derive(Serialize, Deserialize, PartialEq, Debug)]
    struct Records(#[serde(with = "family_runs")] Vec<Option<FamilyRecord>>);

    /// Runs are written for repeated entries without designs only, and
    /// read back to the same records, one per family.
    #[test]
    fn family_records_round_trip_through_their_runs() {
        let pruned = |b: f64| {
            Some(FamilyRecord {
                lower_bound_pmr: Some(b),
                designs: vec![],
            })
        };
        let ctx = Context {
            shaped: false,
            upper_thickness_um: 40_000,
            lower_thickness_um: None,
        };
        let solved = Some(FamilyRecord {
            lower_bound_pmr: Some(1.1),
            designs: vec![(1.2, Candidate::new(&ctx, &[0, 1], &[0, 1]))],
        });
        let mut records = vec![None; 5];
        records.extend(vec![pruned(1.03125); 1000]);
        records.push(solved.clone());
        records.push(solved.clone());
        records.push(pruned(1.0625));
        records.extend(vec![
            Some(FamilyRecord {
                lower_bound_pmr: None,
                designs: vec![]
            });
            3
        ]);
        records.push(None);
        let text = serde_json::to_string(&Records(records.clone())).unwrap();
        assert_eq!(
            text.matches("repeat").count(),
            3,
            "runs of the nulls, the 1.03125 bounds and the infeasible: {text}"
        );
        assert!(text.len() < 600, "{} bytes", text.len());
        let back: Records = serde_json::from_str(&text).unwrap();
        assert_eq!(back.0, records);
        let bad = r#"[{"repeat": 1, "record": null}]"#;
        let e = serde_json::from_str::<Records>(bad)
            .unwrap_err()
            .to_string();
        assert!(e.contains("a run of 1 family records"), "{e}");
        let huge = r#"[null, {"repeat": 268435456, "record": null}]"#;
        let e = serde_json::from_str::<Records>(huge)
            .unwrap_err()
            .to_string();
        assert!(e.contains("more than 268435456 family records"), "{e}");
    }
}
