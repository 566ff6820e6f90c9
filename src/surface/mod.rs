//! The whole seat pan: a grid of cells under the buttocks and thighs, each a
//! stack of soft tissue over one or two foam pieces (docs/surface.md).
//!
//! The strip's model generalised: the rigid pelvis-and-thighs body `M_Is2`
//! moves vertically with the upper body `M_Is1` on `K_b, C_b` above it, and
//! carries the seated mass of the seat pan; under it lie the covered cells,
//! each exactly a strip column scaled by the cell's area. Each cell's force
//! depends only on the body's position and the cell's own stack, so the
//! solvers of [`crate::contact`] (static, linearised, nonlinear, all
//! O(cells)) run on a surface unchanged, and the paper's strip is the
//! surface of one row of 12 × 48 mm cells.
//!
//! - [`grid`]: [`SurfaceGrid`] (pitches, counts, half or full seat);
//! - [`occupant`]: [`OccupantSurface`], the covered cells and their tissue;
//! - [`shape`]: [`SurfaceShape`], the body underside from a few dimensions
//!   (the reference surface and scaled ones);
//! - [`scaling`]: [`scale_shape`], a body shape scaled to a person (mass,
//!   hip breadth, buttock–popliteal length);
//! - [`design`]: [`SurfaceDesign`], a cushion over the grid;
//! - [`system`]: the contact system of a surface design on an occupant surface;
//! - [`fit_map`]: the occupant surface fitted to recorded pressure maps;
//! - [`simulate`]: a design solved on a surface: static map and measures, linearised response;
//! - [`pieces`]: the design on the whole-seat grid ([`pieces::SeatLayout`]) and its foam pieces;
//! - [`solid`]: the closed triangle mesh of a piece or of the whole cushion;
//! - [`section`]: the design's cross-section through the tuberosities, as a strip.

pub mod design;
pub mod fit_map;
pub mod grid;
pub mod occupant;
pub mod pieces;
pub mod scaling;
pub mod section;
pub mod shape;
pub mod simulate;
pub mod solid;
pub mod system;

pub use design::SurfaceDesign;
pub use grid::{SurfaceGrid, Symmetry};
pub use occupant::{OccupantSurface, SurfaceError};
pub use scaling::scale_shape;
pub use shape::SurfaceShape;
