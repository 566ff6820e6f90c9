//! What a workshop gets for a surface design (docs/workshop.md): the foam
//! pieces of [`crate::surface::pieces`] as a cutting list, a DXF drawing
//! and STL solids.
//!
//! - [`cutting`]: one row per piece, totals per material (`cutting-list.csv`);
//! - [`drawing`]: the top view of every layer and the section through the
//!   tuberosities, each piece a closed polyline on its material's layer;
//! - [`layout_map`]: each layer seen from above, cells coloured by material, pieces outlined;
//! - [`stl`]: each piece, and the whole cushion, as a closed STL solid.

pub mod cutting;
pub mod drawing;
pub mod layout_map;
pub mod stl;
