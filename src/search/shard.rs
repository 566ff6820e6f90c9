//! Shards of a search and their exact merge (docs/scale-out.md).
//!
//! The unit of work is the exact stage's family. Shard `I` of `N` owns the
//! families whose index in the space's canonical order is `I mod N`
//! (round-robin, so every shard gets a like mix of contexts and set sizes).
//! A shard runs the exact stage on its families only and stops; the merge
//! puts the family records together and runs the rest of the pipeline once.
//!
//! Optionally the nonlinear sweeps are sharded too (a second phase): a merge
//! with [`SearchSetup::screen_only`] stops once the nonlinear targets are
//! fixed; each sweep shard takes that screened state and sweeps the units
//! `u` with `u mod N = I` (unit 0 is the stiff seat, `j + 1` the target
//! `j`); the second merge puts the sweeps together and finishes. A sweep
//! is a pure function of its design, so any split gives the same result.
//!
//! Why the merge equals the one-machine run: every family whose record can
//! reach the results (its lower bound is within the final candidate
//! threshold) is solved along a path that does not depend on the incumbents
//! (see [`crate::search::bottleneck::FamilyProblem::solve`]), so its record
//! is the same in every run; the other families cannot hold a candidate, the
//! certificate's bound or its counts (`search::stages`), whichever
//! run pruned or solved them.

use super::setup::{fnv1a, SearchSetup};
pub use super::state::Shard;
use super::state::{SearchError, SearchState, Stage};

/// A merge that cannot be made; `label` names the shard (its folder).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MergeError {
    /// No shard given.
    #[error("no shards to merge")]
    Empty,
    /// A shard of another spec, library or occupant.
    #[error("{label}: made with another {what} than {first}: refusing to merge")]
    Mismatch {
        /// Folder of the shard that differs.
        label: String,
        /// The shard it was compared with.
        first: String,
        /// "spec", "material library", "occupant", "program version" or "shard count".
        what: String,
    },
    /// The inputs at the spec's paths are no longer those the shards used.
    #[error(
        "the {what} has changed since the shards ran: refusing to merge (run the shards again)"
    )]
    Changed {
        /// What changed.
        what: String,
    },
    /// A state that is not a shard's.
    #[error(
        "{label}: not a shard's state (it is a whole search, or it went past the stage it shards)"
    )]
    NotAShard {
        /// The folder whose state is not a shard's.
        label: String,
    },
    /// Shards of the two phases mixed.
    #[error("{label} is a {phase} shard but {first} is a {other} shard: merge the shards of one phase at a time")]
    MixedPhases {
        /// Folder of the shard of the other phase.
        label: String,
        /// Its phase.
        phase: Phase,
        /// Folder of the first shard given.
        first: String,
        /// The first shard's phase.
        other: Phase,
    },
    /// Two folders hold the same shard.
    #[error("{label} and {other} both hold shard {shard}")]
    Duplicate {
        /// One folder.
        label: String,
        /// The other folder.
        other: String,
        /// The shard both hold (`I/N`).
        shard: Shard,
    },
    /// A shard's checkpoint holds contents that do not fit the search.
    #[error("{label}: {error}")]
    Invalid {
        /// The shard's folder, as named in the error.
        label: String,
        /// What is wrong, with the field path.
        error: SearchError,
    },
    /// Shards are missing.
    #[error("missing shard(s) {missing} of {count}: merge needs every shard")]
    Missing {
        /// The missing indices, comma-separated.
        missing: String,
        /// Shard count.
        count: usize,
    },
    /// A shard has not finished.
    #[error("{label}: shard {shard} has done {done} of its {owned} {units}; resume it (cushion search --resume {label}) before merging")]
    Unfinished {
        /// The shard's folder.
        label: String,
        /// The unfinished shard (`I/N`).
        shard: Shard,
        /// Units done.
        done: usize,
        /// Units it owns.
        owned: usize,
        /// What the units are: "families" or "sweeps".
        units: &'static str,
    },
}

/// What a shard shards.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// The exact stage's families (`cushion search --shard`).
    Families,
    /// The nonlinear sweeps of a screened search (`cushion sweep`).
    Sweeps,
}

impl Phase {
    /// What its units are called.
    pub fn units(&self) -> &'static str {
        match self {
            Phase::Families => "families",
            Phase::Sweeps => "sweeps",
        }
    }

    /// The phase of a shard's state (None: not a shard's).
    pub fn of(s: &SearchState) -> Option<Phase> {
        match s.stage {
            _ if s.shard.is_none() => None,
            Stage::Exact => Some(Phase::Families),
            Stage::Nonlinear if s.screen.is_some() => Some(Phase::Sweeps),
            _ => None,
        }
    }

    /// How many units of this phase the search has.
    pub fn len(&self, s: &SearchState) -> usize {
        match self {
            Phase::Families => s.families.len(),
            Phase::Sweeps => s.sweeps.len(),
        }
    }

    /// Units of shard `sh` in state `s`: (done, owned).
    pub fn progress(&self, s: &SearchState, sh: Shard) -> (usize, usize) {
        let done = |f: usize| match self {
            Phase::Families => s.families[f].is_some(),
            Phase::Sweeps => s.sweeps[f].is_some(),
        };
        let owned = (0..self.len(s)).filter(|&f| sh.owns(f));
        (owned.clone().filter(|&f| done(f)).count(), owned.count())
    }
}

impl std::fmt::Display for Phase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Phase::Families => "family",
            Phase::Sweeps => "sweep",
        })
    }
}

/// The shard a state belongs to and its phase, or an error naming `label`.
fn shard_of(label: &str, s: &SearchState) -> Result<(Shard, Phase), MergeError> {
    match (s.shard, Phase::of(s)) {
        (Some(sh), Some(phase)) => Ok((sh, phase)),
        _ => Err(MergeError::NotAShard {
            label: label.into(),
        }),
    }
}

/// Whether `s` is a screened state (`cushion merge --screen`): the
/// nonlinear targets fixed, no sweep done, not a shard.
pub fn is_screened(s: &SearchState) -> bool {
    s.stage == Stage::Nonlinear
        && s.shard.is_none()
        && s.nonlinear_targets.is_some()
        && s.sweeps.iter().all(|u| u.is_none())
}

/// The sweep shard `shard` of a screened state: the same state, owned by
/// the shard, with the screened state's fingerprint.
pub fn sweep_shard(screened: &SearchState, shard: Shard) -> SearchState {
    let text = serde_json::to_string(screened).unwrap_or_default();
    SearchState {
        shard: Some(shard),
        screen: Some(fnv1a(text.as_bytes())),
        ..screened.clone()
    }
}

/// A shard's state as the merge takes it: read whole, or without its family
/// records (`state.families` empty; [`crate::io::search_folder::checkpoint::from_json_without_families`]).
///
/// A sweep shard's records are those of the screened state it was made from,
/// alike in every sweep shard of it (the merge checks the screened state's
/// fingerprint), so the merge of sweep shards needs them from the first
/// shard only: the others may come without them.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardState {
    /// The folder, naming the shard in errors.
    pub label: String,
    /// The shard's search state (its families or sweeps done).
    pub state: SearchState,
    /// Family records the shard's state holds (`state.families.len()` when read whole).
    pub families: usize,
}

impl ShardState {
    /// A state read whole.
    pub fn whole(label: impl Into<String>, state: SearchState) -> ShardState {
        ShardState {
            label: label.into(),
            families: state.families.len(),
            state,
        }
    }

    /// Whether the family records were read.
    pub fn is_whole(&self) -> bool {
        self.state.families.len() == self.families
    }

    /// Units of shard `sh` done and owned in this phase; family records not
    /// read count as not done.
    pub fn progress(&self, phase: Phase, sh: Shard) -> (usize, usize) {
        match phase {
            Phase::Families if !self.is_whole() => {
                (0, (0..self.families).filter(|&f| sh.owns(f)).count())
            }
            _ => phase.progress(&self.state, sh),
        }
    }
}

/// Puts finished shard states together into the state of the whole search:
/// at the end of the exact stage's family phase (family shards), or with
/// every sweep done (sweep shards of one screened state). `setup` is the whole
/// search's (no shard); every shard must match its fingerprints, and
/// every shard `0..N` must be present once and finished.
/// ([`merge_shards`] with every state whole.)
pub fn merge_states(
    setup: &SearchSetup,
    shards: &[(String, SearchState)],
) -> Result<SearchState, MergeError> {
    merge_shards(
        setup,
        shards
            .iter()
            .map(|(label, s)| ShardState::whole(label.clone(), s.clone()))
            .collect(),
    )
}

/// [`merge_states`] of shards taken by value (their records are moved into
/// the merged state, not copied). The first shard must be whole; the others
/// may come without their family records if they are sweep shards (a family
/// shard without its records is refused as unfinished).
///
/// # Panics
/// If the first shard is not whole.
pub fn merge_shards(
    setup: &SearchSetup,
    mut shards: Vec<ShardState>,
) -> Result<SearchState, MergeError> {
    let Some(first) = shards.first() else {
        return Err(MergeError::Empty);
    };
    assert!(first.is_whole(), "the first shard of a merge is read whole");
    let (Shard { count, .. }, phase) = shard_of(&first.label, &first.state)?;
    let mut holder: Vec<Option<usize>> = vec![None; count];
    for (i, s) in shards.iter().enumerate() {
        let label = &s.label;
        let (sh, ph) = shard_of(label, &s.state)?;
        if ph != phase {
            return Err(MergeError::MixedPhases {
                label: label.clone(),
                phase: ph,
                first: first.label.clone(),
                other: phase,
            });
        }
        let (a, b) = (&s.state.fingerprint, &first.state.fingerprint);
        let what = if s.state.version != first.state.version {
            Some("program version")
        } else if a.spec != b.spec {
            Some("spec")
        } else if a.library != b.library {
            Some("material library")
        } else if a.occupant != b.occupant || s.families != first.families {
            Some("occupant")
        } else if s.state.screen != first.state.screen {
            Some("screened search")
        } else if sh.count != count {
            Some("shard count")
        } else {
            None
        };
        if let Some(what) = what {
            return Err(MergeError::Mismatch {
                label: label.clone(),
                first: first.label.clone(),
                what: what.into(),
            });
        }
        if let Some(other) = holder[sh.index] {
            return Err(MergeError::Duplicate {
                label: label.clone(),
                other: shards[other].label.clone(),
                shard: sh,
            });
        }
        holder[sh.index] = Some(i);
        let (done, owned) = s.progress(phase, sh);
        if done < owned {
            return Err(MergeError::Unfinished {
                label: label.clone(),
                shard: sh,
                done,
                owned,
                units: phase.units(),
            });
        }
    }
    // The whole search's setup checks the first state as its own (no shard).
    let own = shards[0].state.shard.take();
    let checked = setup.check_state(&shards[0].state);
    shards[0].state.shard = own;
    if let Err(SearchError::Fingerprint { what }) = checked {
        return Err(MergeError::Changed { what });
    }
    // Every shard's contents, before anything indexes into them.
    for s in &shards {
        setup
            .validate_state(&s.state)
            .map_err(|error| MergeError::Invalid {
                label: s.label.clone(),
                error,
            })?;
    }
    let missing: Vec<String> = (0..count)
        .filter(|&i| holder[i].is_none())
        .map(|i| i.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(MergeError::Missing {
            missing: missing.join(", "),
            count,
        });
    }
    let owner = |u: usize| holder[u % count].expect("checked");
    Ok(match phase {
        Phase::Families => {
            let mut state = setup.initial_state();
            for (f, rec) in state.families.iter_mut().enumerate() {
                *rec = shards[owner(f)].state.families[f].take();
            }
            state
        }
        Phase::Sweeps => {
            let sweeps = (0..phase.len(&shards[0].state))
                .map(|u| {
                    shards[owner(u)]
                        .state
                        .sweeps
                        .get_mut(u)
                        .and_then(Option::take)
                })
                .collect();
            let first = shards.swap_remove(0).state;
            SearchState {
                shard: None,
                screen: None,
                sweeps,
                ..first
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_refuses_shard_specs() {
        assert_eq!(Shard::parse("2/7"), Ok(Shard { index: 2, count: 7 }));
        assert!(Shard::parse("7/7").unwrap_err().contains("0-based"));
        assert!(Shard::parse("0/0").unwrap_err().contains("at least 1"));
        assert!(Shard::parse("a/3").unwrap_err().contains("'a'"));
        assert!(Shard::parse("3").unwrap_err().contains("I/N"));
    }

    #[test]
    fn round_robin_covers_every_family_once() {
        for n in 1..9 {
            for f in 0..50 {
                assert_eq!(
                    (0..n)
                        .filter(|&i| Shard { index: i, count: n }.owns(f))
                        .count(),
                    1
                );
            }
        }
    }
}
