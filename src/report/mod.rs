//! Reports: JSON/CSV exports and SVG plots. Plots use plotters' SVG backend
//! with the embedded DejaVu Sans font (Bitstream Vera licence, see
//! `src/report/font/LICENSE-DejaVu.txt`).

pub mod svg;
