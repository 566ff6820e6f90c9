//! The seated occupant of the local (contact) model, docs/model.md §2.1 and paper §2.2.
//!
//! The half model of the loaded strip carries half of the strip mass
//! `0.6·m_s`, split into the upper body `M_Is1` and the rigid pelvis `M_Is2`
//! with `M_Is1/M_Is2 = 7.6`. They are joined by `K_Isb`, `C_Isb` chosen from a
//! natural frequency `f_n` and damping ratio `ζ`:
//!
//! ```text
//! K_Isb = M_Is1 (2π f_n)²        [N/m]
//! C_Isb = 2 ζ √(K_Isb M_Is1)     [N s/m]
//! ```
//!
//! Under the strip lie 13 columns of soft tissue (paper eqs. 2–3), see [`tissue`].

pub mod reference;
pub mod tissue;

pub use reference::{Occupant, TissueColumn, GRAVITY};
pub use tissue::TissueLaw;
