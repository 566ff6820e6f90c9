//! A cushion design: layers of 13 columns, a material and a thickness per
//! column (docs/model.md §2.2, paper Fig. 3 c–i).
//!
//! Layers are listed top first. The stiff seat has none. The unloaded body
//! *just touches* the cushion: the effective clearance of column i is
//!
//! ```text
//! D_i = D_i⁰ − H_i + max_j (H_j − D_j⁰)      [m],  H_i = Σ_layers TC_i
//! ```
//!
//! which is `D_i⁰` for a flat cushion and 0 for the shaped rule
//! `TC1_i = 40 mm + D_i⁰` (the top surface is the inverse of the unloaded
//! tissue contour, paper §2.3).

pub mod design;

pub use design::{Design, Geometry, LayerSpec};
