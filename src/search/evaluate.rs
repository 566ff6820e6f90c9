//! Multi-fidelity evaluation of a candidate (full static, linearised,
//! nonlinear). The candidates come from the exact static stage
//! ([`crate::search::bottleneck`]).
//!
//! - **static**: [`solve_static`] on the assembled [`ContactSystem`]
//!   (built with the fast path [`ContactSystem::from_parts`]); gives PMR, CV,
//!   sink, strains and the constraint check;
//! - **linear**: [`LinearModel`] about that equilibrium; the contact
//!   resonance (located to 0.01 Hz), the peak dynamic column force and the
//!   dynamic PMR of the per-column amplitudes at the resonance;
//! - **nonlinear**: [`refined_peak`] on the sweep grid (default
//!   0.25–20 Hz by 0.25 Hz, docs/model.md §2.4, refined to 0.01 Hz), guided
//!   by the harmonic-balance curve unless the spec asks for the full sweep;
//!   the resonance and peak from the first harmonics of the steady cycles
//!   integrated in time. A failed sweep is recorded as a note and the linear
//!   values are kept.

use super::constraints::{self, StaticMeasures, Violation};
use super::objectives::{
    peak_to_mean, DynamicObjectives, Fidelity, Objectives, StaticObjectives, StiffReference,
};
use super::space::Candidate;
use super::spec::{ConstraintSpec, FidelitySpec, ObjectiveWeights};
use crate::contact::nonlinear::{HarmonicOptions, HarmonicStart};
pub use crate::contact::nonlinear_peak::NonlinearPeak;
use crate::contact::nonlinear_peak::{refined_peak, PeakGrid};
use crate::contact::statics::solve_static;
use crate::contact::{ContactError, ContactSystem, LinearModel, StaticSolution};
use crate::cushion::Design;
use crate::materials::{Material, MaterialLibrary};
use crate::occupant::Occupant;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Score of a design without a static equilibrium (never ranked; finite so
/// that checkpoints and exports hold no infinity).
pub const NO_EQUILIBRIUM_SCORE: f64 = f64::MAX;

/// How a candidate entered the search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Origin {
    /// The exact static stage (a family's proven optimum).
    Exact,
    /// The QP thickness stage applied to a ranked design.
    Qp,
    /// One of the paper's reference cushions (for comparison, not ranked).
    Reference,
}

/// One evaluated design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// The design (context, materials and per-column assignment).
    pub candidate: Candidate,
    /// How it was found.
    pub origin: Origin,
    /// Highest fidelity reached.
    pub fidelity: Fidelity,
    /// Objective values.
    pub objectives: Objectives,
    /// Static contact force per column \[N\].
    pub column_forces_n: Vec<f64>,
    /// Dynamic amplitude per column at the resonance [N per m/s²] (linear or nonlinear).
    pub dynamic_amplitudes_n_per_ms2: Option<Vec<f64>>,
    /// Violated constraints (empty: feasible).
    pub violations: Vec<Violation>,
    /// Score at `fidelity` (lower is better).
    pub score: f64,
    /// Remarks (e.g. a failed nonlinear sweep).
    pub notes: Vec<String>,
}

impl Evaluation {
    /// Whether the design satisfies every constraint.
    pub fn feasible(&self) -> bool {
        self.violations.is_empty()
    }
}

pub use crate::contact::resonance::ResonanceMeasure;

/// The measure of a search of `space` on its occupant: the seat resonance
/// on a surface (mirror factor 1 until the caller knows the grid,
/// [`super::setup::SearchSetup::set_seat_mirror`]), the strip's contact
/// resonance otherwise.
pub fn measure_of_space(space: &super::spec::SpaceSpec) -> ResonanceMeasure {
    if space.is_surface() {
        ResonanceMeasure::TotalForce { mirror: 1.0 }
    } else {
        ResonanceMeasure::LargestColumn
    }
}

/// Evaluates candidates for one occupant, library and spec.
#[derive(Debug, Clone)]
pub struct Evaluator {
    /// The occupant the designs are evaluated for (docs/model.md §2.1).
    pub occupant: Occupant,
    /// The library (candidates hold indices into it).
    pub library: MaterialLibrary,
    /// The library's materials, shared by every system.
    pub materials: Vec<Arc<Material>>,
    /// The spec's constraints, which make a design infeasible.
    pub constraints: ConstraintSpec,
    /// Objective weights.
    pub weights: ObjectiveWeights,
    /// Frequency grids.
    pub fidelity: FidelitySpec,
    /// The resonance of the linear objectives.
    pub resonance: ResonanceMeasure,
    /// The stiff seat's linear values.
    pub stiff: StiffReference,
}

impl Evaluator {
    /// Sets up an evaluator; solves the stiff seat for the reference values.
    pub fn new(
        occupant: Occupant,
        library: MaterialLibrary,
        constraints: ConstraintSpec,
        weights: ObjectiveWeights,
        fidelity: FidelitySpec,
        resonance: ResonanceMeasure,
    ) -> Result<Evaluator, ContactError> {
        let materials = library
            .materials()
            .iter()
            .map(|m| Arc::new(m.clone()))
            .collect();
        let sys = ContactSystem::new(&occupant, &Design::stiff(), &library)?;
        let st = solve_static(&sys)?;
        let lin = LinearModel::new(&sys, &st);
        let (fr, pk) = resonance.locate(
            &lin,
            fidelity.linear_f_min_hz,
            fidelity.linear_f_max_hz,
            fidelity.linear_f_step_hz,
        )?;
        let stiff = StiffReference {
            resonance_hz: fr,
            peak_force_n_per_ms2: pk,
            static_pmr: st.uniformity().pmr,
        };
        Ok(Evaluator {
            occupant,
            library,
            materials,
            constraints,
            weights,
            fidelity,
            resonance,
            stiff,
        })
    }

    /// Assembles the contact system of `cand`.
    pub fn system(&self, cand: &Candidate) -> Result<ContactSystem, ContactError> {
        let design = cand.to_design("candidate", "", &self.library);
        design.check(&self.occupant)?;
        let n = self.occupant.n_columns();
        let mut idx = vec![cand
            .upper_materials
            .iter()
            .map(|&m| m as usize)
            .collect::<Vec<_>>()];
        if let Some(l) = &cand.lower {
            idx.push(l.materials.iter().map(|&m| m as usize).collect());
        }
        debug_assert!(idx.iter().all(|l| l.len() == n));
        ContactSystem::from_parts(
            &self.occupant,
            "candidate",
            &design.clearances_m(&self.occupant),
            &design.thicknesses_m(&self.occupant),
            &idx,
            self.materials.clone(),
        )
    }

    /// Tallest unloaded column of `cand` \[mm\].
    pub fn max_height_mm(&self, cand: &Candidate) -> f64 {
        let d = cand.to_design("h", "", &self.library);
        d.heights_m(&self.occupant)
            .iter()
            .cloned()
            .fold(0.0, f64::max)
            * 1e3
    }

    /// Exact static evaluation. Returns the evaluation and, when the
    /// equilibrium exists, the system and its solution for the next fidelity.
    pub fn evaluate_static(
        &self,
        cand: &Candidate,
        origin: Origin,
    ) -> (Evaluation, Option<(ContactSystem, StaticSolution)>) {
        let max_height_mm = self.max_height_mm(cand);
        let n = self.occupant.n_columns();
        let failed = |note: String| Evaluation {
            candidate: cand.clone(),
            origin,
            fidelity: Fidelity::Static,
            objectives: Objectives::statics_only(StaticObjectives {
                static_pmr: 0.0,
                static_cv: 0.0,
                sink_mm: 0.0,
                pelvis_height_mm: 0.0,
                contact_columns: 0,
                max_strain_upper: 0.0,
                max_strain_lower: None,
                max_tissue_compression: 0.0,
                max_height_mm,
            }),
            column_forces_n: vec![0.0; n],
            dynamic_amplitudes_n_per_ms2: None,
            violations: vec![Violation::NoEquilibrium],
            score: NO_EQUILIBRIUM_SCORE,
            notes: vec![note],
        };
        let sys = match self.system(cand) {
            Ok(s) => s,
            Err(e) => return (failed(e.to_string()), None),
        };
        let st = match solve_static(&sys) {
            Ok(s) => s,
            Err(e) => return (failed(e.to_string()), None),
        };
        let u = st.uniformity();
        let strain_of = |j: usize| st.piece_strain.iter().map(|s| s[j]).fold(0.0, f64::max);
        let max_strain_upper = strain_of(0);
        let max_strain_lower = (sys.n_layers == 2).then(|| strain_of(1));
        let max_tissue = (0..n)
            .filter(|&i| st.column_forces_n[i] > 0.0)
            .map(|i| st.tissue_compression_m[i] / sys.columns[i].tissue.thickness_m)
            .fold(0.0, f64::max);
        let sink_mm = -st.x2_m * 1e3;
        let heights = cand
            .to_design("h", "", &self.library)
            .heights_m(&self.occupant);
        let pelvis_height_mm = (0..n)
            .map(|i| {
                (heights[i] + sys.columns[i].clearance_m + sys.columns[i].tissue.thickness_m) * 1e3
            })
            .fold(f64::INFINITY, f64::min)
            - sink_mm;
        let mut violations = Vec::new();
        constraints::check(
            &self.constraints,
            &StaticMeasures {
                max_foam_strain: max_strain_upper.max(max_strain_lower.unwrap_or(0.0)),
                max_tissue_ratio: max_tissue,
                sink_mm,
                max_height_mm,
            },
            &mut violations,
        );
        let objectives = Objectives::statics_only(StaticObjectives {
            static_pmr: u.pmr,
            static_cv: u.cv,
            sink_mm,
            pelvis_height_mm,
            contact_columns: u.contact_columns,
            max_strain_upper,
            max_strain_lower,
            max_tissue_compression: max_tissue,
            max_height_mm,
        });
        let score = objectives.score(&self.weights);
        let ev = Evaluation {
            candidate: cand.clone(),
            origin,
            fidelity: Fidelity::Static,
            objectives,
            column_forces_n: st.column_forces_n.clone(),
            dynamic_amplitudes_n_per_ms2: None,
            violations,
            score,
            notes: vec![],
        };
        (ev, Some((sys, st)))
    }

    /// Exact static plus the linearised response.
    pub fn evaluate_linear(&self, cand: &Candidate, origin: Origin) -> Evaluation {
        let (mut ev, solved) = self.evaluate_static(cand, origin);
        if let Some((sys, st)) = solved {
            self.add_linear(&mut ev, &sys, &st);
        }
        ev
    }

    /// Adds the linearised objectives to a static evaluation.
    pub fn add_linear(&self, ev: &mut Evaluation, sys: &ContactSystem, st: &StaticSolution) {
        let f = &self.fidelity;
        let lin = LinearModel::new(sys, st);
        // A non-finite linearised response leaves the linear objectives unset.
        let Ok((fr, pk)) = self.resonance.locate(
            &lin,
            f.linear_f_min_hz,
            f.linear_f_max_hz,
            f.linear_f_step_hz,
        ) else {
            ev.notes.push(
                "linear: the linearised response is not finite; linear objectives unset".into(),
            );
            return;
        };
        let mut amps = vec![0.0; sys.n_columns()];
        lin.amplitudes_into(fr, &mut amps);
        let mut seat_percent = None;
        if self.weights.seat > 0.0 {
            match crate::comfort::objective::seat_percent_linear(&lin, &self.weights.seat_class) {
                Ok(v) => seat_percent = Some(v),
                Err(e) => ev.notes.push(format!("seat: {e}")),
            }
        }
        ev.objectives.dynamics = Some(DynamicObjectives {
            dynamic_pmr: peak_to_mean(&amps),
            resonance_hz: fr,
            peak_force_n_per_ms2: pk,
            resonance_ratio: fr / self.stiff.resonance_hz,
            peak_force_ratio: pk / self.stiff.peak_force_n_per_ms2,
            seat_percent,
        });
        ev.dynamic_amplitudes_n_per_ms2 = Some(amps);
        ev.fidelity = Fidelity::Linear;
        ev.score = ev.objectives.score(&self.weights);
    }

    /// The nonlinear resonance of `sys` about `st`: the spec's grid, refined
    /// around its peak on grids five times finer down to
    /// `nonlinear_refine_hz`, by the spec's `nonlinear_method`
    /// ([`crate::contact::nonlinear_peak`]). Returns the resonance \[Hz\],
    /// the peak first harmonic and the per-column first harmonics there
    /// [N per m/s²], and whether tissue bottomed out.
    pub fn nonlinear_resonance(
        &self,
        sys: &ContactSystem,
        st: &StaticSolution,
    ) -> Result<NonlinearPeak, ContactError> {
        let f = &self.fidelity;
        let grid = PeakGrid {
            f_min_hz: f.nonlinear_f_min_hz,
            f_max_hz: f.nonlinear_f_max_hz,
            step_hz: f.nonlinear_f_step_hz,
            refine_hz: f.nonlinear_refine_hz,
        };
        Ok(refined_peak(
            sys,
            st,
            &grid,
            &search_harmonic_options(),
            f.nonlinear_method,
            self.resonance,
        )?
        .peak)
    }

    /// The refined nonlinear sweep of the stiff seat (unit 0 of the
    /// nonlinear stage): its resonance and peak are the nonlinear ratios'
    /// denominators.
    pub fn sweep_stiff(&self) -> SweepOutcome {
        self.sweep_system(ContactSystem::new(
            &self.occupant,
            &Design::stiff(),
            &self.library,
        ))
    }

    /// The refined nonlinear sweep of one candidate (a unit of the
    /// nonlinear stage; independent of every other unit).
    pub fn sweep(&self, c: &Candidate) -> SweepOutcome {
        self.sweep_system(self.system(c))
    }

    /// The refined sweep about the static equilibrium of an assembled system.
    fn sweep_system(&self, sys: Result<ContactSystem, ContactError>) -> SweepOutcome {
        SweepOutcome::of(sys.and_then(|sys| {
            let st = solve_static(&sys)?;
            self.nonlinear_resonance(&sys, &st)
        }))
    }

    /// Replaces the dynamic objectives of a linear evaluation with its
    /// nonlinear sweep's (ratios against `stiff`, the stiff seat's nonlinear
    /// resonance \[Hz\] and peak [N per m/s²]). On failure, records a note
    /// and keeps the linear values.
    pub fn apply_nonlinear(
        &self,
        ev: &mut Evaluation,
        sweep: &SweepOutcome,
        stiff: Option<(f64, f64)>,
    ) {
        match (sweep, stiff) {
            (SweepOutcome::Peak(p), Some((sf, sp))) => {
                let seat_percent = ev.objectives.dynamics.as_ref().and_then(|d| d.seat_percent);
                ev.objectives.dynamics = Some(DynamicObjectives {
                    dynamic_pmr: peak_to_mean(&p.amplitudes_n_per_ms2),
                    resonance_hz: p.resonance_hz,
                    peak_force_n_per_ms2: p.peak_n_per_ms2,
                    resonance_ratio: p.resonance_hz / sf,
                    peak_force_ratio: p.peak_n_per_ms2 / sp,
                    seat_percent,
                });
                ev.dynamic_amplitudes_n_per_ms2 = Some(p.amplitudes_n_per_ms2.clone());
                ev.fidelity = Fidelity::Nonlinear;
                ev.score = ev.objectives.score(&self.weights);
                if p.tissue_bottoming_out {
                    ev.notes
                        .push("nonlinear: tissue bottoms out during a steady cycle".into());
                }
            }
            (SweepOutcome::Peak(_) | SweepOutcome::NotFinite, None) => ev
                .notes
                .push("nonlinear: the stiff seat's sweep failed; linear values kept".into()),
            (SweepOutcome::NotFinite, Some(_)) => ev
                .notes
                .push("nonlinear: sweep returned no finite resonance; linear values kept".into()),
            (SweepOutcome::Failed(e), _) => ev
                .notes
                .push(format!("nonlinear sweep failed ({e}); linear values kept")),
        }
    }

    /// Library index of a material name.
    pub fn material_index(&self, name: &str) -> Option<u16> {
        self.library
            .names()
            .iter()
            .position(|n| n == name)
            .map(|p| p as u16)
    }
}

/// What one unit of the nonlinear stage gave; checkpointed, so that the
/// units can run in any process (docs/scale-out.md, sweep shards).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepOutcome {
    /// The refined peak, every value finite.
    Peak(NonlinearPeak),
    /// The sweep ran but gave a non-finite resonance, peak or amplitude.
    NotFinite,
    /// The sweep failed (the solver's message).
    Failed(String),
}

impl SweepOutcome {
    fn of(r: Result<NonlinearPeak, ContactError>) -> SweepOutcome {
        match r {
            Ok(p)
                if p.resonance_hz.is_finite()
                    && p.peak_n_per_ms2.is_finite()
                    && p.amplitudes_n_per_ms2.iter().all(|v| v.is_finite()) =>
            {
                SweepOutcome::Peak(p)
            }
            Ok(_) => SweepOutcome::NotFinite,
            Err(e) => SweepOutcome::Failed(e.to_string()),
        }
    }

    /// The stiff seat's (resonance \[Hz\], peak [N per m/s²]) from its
    /// outcome, or why there is none.
    pub fn as_stiff(&self) -> Result<(f64, f64), String> {
        match self {
            SweepOutcome::Peak(p) => Ok((p.resonance_hz, p.peak_n_per_ms2)),
            SweepOutcome::NotFinite => {
                Err("the stiff seat's sweep returned no finite resonance".into())
            }
            SweepOutcome::Failed(e) => Err(e.clone()),
        }
    }
}

/// Harmonic options of the search's nonlinear stage: the defaults of docs/model.md §2.4,
/// started from the linearised steady motion, which reaches the same steady
/// cycle as the static-rest start (tested in `tests/library/contact_dynamics.rs`,
/// `steady_cycle_is_independent_of_the_start`) about 2.6× faster.
fn search_harmonic_options() -> HarmonicOptions {
    HarmonicOptions {
        start: HarmonicStart::LinearSteadyState,
        ..Default::default()
    }
}
