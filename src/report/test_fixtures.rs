//! Fixtures shared by the report modules' unit tests.

use crate::contact::statics::solve_static;
use crate::contact::{ContactSystem, LinearModel, LinearSweep, StaticReport, StaticSolution};
use crate::cushion::Design;
use crate::io::defaults::{embedded_library, reference_design, reference_occupant};
use crate::occupant::Occupant;

/// The reference occupant on the reference design `flat-2mat` (embedded
/// library): its contact system, static equilibrium, static report
/// (densification strain 0.8) and linearised sweep.
pub(crate) struct Flat2Mat {
    pub o: Occupant,
    pub d: Design,
    pub sys: ContactSystem,
    pub st: StaticSolution,
    pub rep: StaticReport,
    pub lin: LinearSweep,
}

/// [`Flat2Mat`] with the linear sweep from 1 Hz to `f_max_hz` in 1 Hz steps.
pub(crate) fn flat_2mat(f_max_hz: f64) -> Flat2Mat {
    let o = reference_occupant();
    let lib = embedded_library();
    let d = reference_design("flat-2mat").unwrap();
    let sys = ContactSystem::new(&o, &d, &lib).unwrap();
    let st = solve_static(&sys).unwrap();
    let rep = st.report(&sys, 0.8);
    let lin = LinearModel::new(&sys, &st)
        .sweep(1.0, f_max_hz, 1.0)
        .unwrap();
    Flat2Mat {
        o,
        d,
        sys,
        st,
        rep,
        lin,
    }
}
