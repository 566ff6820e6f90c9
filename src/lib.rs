//! # cushion
//!
//! A model of a seated person on a seat cushion in a vibration environment,
//! after Rosen & Arcan (2003), *Modeling the Human Body/Seat System in a
//! Vibration Environment*, J. Biomech. Eng. 125:223, and a search engine over
//! cushion designs. `docs/model.md` is the complete model (every equation,
//! parameter and result definition); the module docs cite it by section.
//!
//! ## Global dynamics (paper §2.1, docs/model.md §1)
//! Apparent mass per axis, `M(s) = F/A = m2 + Σ_k m_k (K_k + s C_k)/(m_k s² + C_k s + K_k) [+ (K_g + s C_g)/s²]`
//! \[kg\], for the 25 condition sets of Table 1, with parameter fitting: [`body`].
//!
//! ## Local dynamics (paper §2.2, docs/model.md §2)
//! The half pelvis `M_Is2` with the upper body `M_Is1` on `(K_Isb, C_Isb)`
//! presses 13 soft-tissue columns (eqs. 2–3) into a cushion of up to two layers
//! of Voigt columns (eqs. 4–5):
//! - [`occupant`]: the occupant and the tissue law;
//! - [`population`]: occupants scaled from body mass and hip breadth, populations
//!   drawn from the ANSUR II survey (percentile people, resampled people);
//! - [`population_eval`]: a design evaluated for every member of a population
//!   (statics, contact resonance, comfort) and its worst case;
//! - [`materials`]: foam stress–strain laws and the material library;
//! - [`cushion`]: designs (layers, per-column materials and thicknesses);
//! - [`contact`]: static equilibrium, linearised response, nonlinear sweeps;
//! - [`pressure`]: interface-pressure measures (peak, mean, contact area,
//!   dispersion) of the strip, and of whole-seat pressure maps;
//! - [`surface`]: the whole seat pan as a grid of cells under buttocks and
//!   thighs, the occupant surface and surface designs (docs/surface.md).
//!
//! ## The product
//! - [`search`]: the design search (docs/model.md §3): an exact static stage
//!   that proves the best static PMR of every material family by bounds on
//!   the pelvis position, then full static, linearised, QP and nonlinear
//!   stages on the candidates, ranking and Pareto front, checkpoints,
//!   sharded runs with an exact merge, and the robust search over a
//!   population ([`search::robust`]);
//! - [`smooth`]: the QP thickness stage (clarabel);
//! - [`comfort`]: ISO 2631-1 weightings, seat-test spectra, SEAT and VDV, and
//!   the evaluation of measured acceleration records;
//! - [`calibrate`]: foam viscosities and tissue damping fitted to a measured transmissibility;
//! - [`fitting`]: bounded multi-start Levenberg–Marquardt (apparent-mass,
//!   material and calibration fits);
//! - [`guidelines`]: design guidelines as data, checked against a design;
//! - [`numerics`]: the bracketed, safeguarded Newton root finder the scalar solves share;
//! - [`io`]: every file format (occupant, material, design, apparent-mass
//!   parameters and data, PSD and records, populations, search specs,
//!   guidelines, the search output folder), their physical ranges, and the
//!   embedded defaults ([`io::defaults`]);
//! - [`report`]: JSON/CSV exports, SVG plots, the HTML report
//!   ([`report::prepare`] computes it, [`report::html`] draws it), cutting
//!   list and DXF.
//!
//! Layers, bottom up: the physics (`body`, `occupant`, `population`,
//! `materials`, `cushion`, `contact`, `pressure`, `surface`, `comfort`,
//! `population_eval`, `smooth`, `calibrate`, `guidelines`) takes values and
//! never touches files; [`search`] runs on the physics; [`io`] parses and
//! writes files; [`report`] draws. No module imports from a layer above it.
//! The `cushion` command line is the binary's own code (`src/cli/`), on top
//! of this library, and is not part of its API. `docs/architecture.md` is
//! the code map.
//!
//! ## Public API
//! What a Rust or Python user calls (the Python package of `python/` is
//! built on it, docs/python.md), and so what stays `pub`:
//! - the models: [`body`] (apparent mass, fits), [`occupant`],
//!   [`population`] and [`population_eval`], [`materials`], [`cushion`]
//!   (designs), [`contact`] (statics, linearised and nonlinear responses,
//!   time histories), [`pressure`], [`surface`] (the whole seat pan),
//!   [`comfort`], [`calibrate`], [`guidelines`];
//! - the search: [`search::run::run_whole`] and [`search::run_search`] with
//!   their spec, setup, observer, state and result types, [`search::shard`]
//!   and [`search::robust`];
//! - every reader and writer of [`io`], and the writers of [`report`].
//!
//! The search's internal stages (`chain`, `constraints`, `driver`, `memory`,
//! `pareto`, `rank`, `stages`), the harmonic-balance solver's parts
//! (`contact::harmonic_balance`'s Fourier, model, Newton, continuation,
//! measure and stability files, behind [`contact::harmonic_balance`]'s own
//! entry points), the fast material laws of the contact solve
//! (`contact::fast_law`) and the numeric-CSV reader behind the CSV formats
//! (`io::numeric_csv`) are `pub(crate)`.
//!
//! ## Example: the stiff seat against the check values of docs/model.md §2.4
//!
//! ```
//! use cushion::contact::{statics::solve_static, ContactSystem, LinearModel};
//! use cushion::io::defaults::{embedded_library, reference_design, reference_occupant};
//!
//! let design = reference_design("stiff").unwrap();
//! let sys = ContactSystem::new(&reference_occupant(), &design, &embedded_library()).unwrap();
//! let st = solve_static(&sys).unwrap();
//! let report = st.report(&sys, 0.8);
//! assert!((report.sink_mm - 11.85).abs() < 0.005); // mm
//! assert!((report.column_forces_n[5] - 81.86).abs() < 0.005); // N, column 6
//! let res = LinearModel::new(&sys, &st).contact_resonance(0.25, 20.0, 0.25).unwrap();
//! assert!((res.f_hz().unwrap() - 4.23).abs() < 0.005); // Hz, inside the band
//! ```
//!
//! Units are SI inside the code (m, kg, s, N, Pa); files and reports say
//! their unit in the field name (`sink_mm`, `pressure_kpa`).
#![warn(missing_docs)]

pub mod body;
pub mod calibrate;
pub mod comfort;
pub mod contact;
pub mod cushion;
pub mod fitting;
pub mod guidelines;
pub mod io;
pub mod materials;
pub mod numerics;
pub mod occupant;
pub mod population;
pub mod population_eval;
pub mod pressure;
pub mod report;
pub mod search;
pub mod smooth;
pub mod surface;
