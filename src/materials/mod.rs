//! Cushion materials: stress–strain laws, viscosity and density (docs/model.md §2.2).
//!
//! A cushion column piece of thickness `L` and area `A` is a Voigt element
//! (paper eqs. 4–5) with
//!
//! ```text
//! elastic  N_k = A · σ(ε),  ε = δ/L        [N]
//! viscous  N_c = c · δ̇,     c = η A / L    [N s/m]
//! mass     m   = ρ A L                      [kg]
//! ```
//!
//! [`StressStrainLaw`] gives `σ(ε)`; [`Material`] adds `ρ` and `η`;
//! [`MaterialLibrary`] holds materials by name, each with its provenance
//! ([`Source`]: measured, datasheet or representative). [`fit`] turns a
//! compression test into a law, [`datasheet`] a foam datasheet.

pub mod datasheet;
pub mod fit;
pub mod law;
pub mod library;
pub mod tabulated;
pub mod variants;

pub use law::{AnalyticLaw, StressStrainLaw};
pub use library::{Material, MaterialLibrary, Source};
pub use tabulated::TabulatedLaw;
