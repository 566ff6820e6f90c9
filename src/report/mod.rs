//! Reports: JSON/CSV exports, SVG plots, the HTML report, the cutting list and
//! the DXF drawing. Plots use plotters' SVG backend
//! with the embedded DejaVu Sans font (Bitstream Vera licence, see
//! `src/report/font/LICENSE-DejaVu.txt`).
//!
//! - [`svg`]: shared plotting helpers (font, palette, line chart);
//! - [`contact_json`]: the `simulate` JSON report and per-column CSV;
//! - [`csv_text`]: CSV text from the `csv` crate's in-memory writer;
//! - [`contact_plots`]: force distribution (paper Fig. 5), frequency map
//!   (Fig. 6) and the cushion cross-section drawing;
//! - [`simulation_plots`]: every plot of `cushion simulate`, as named SVG text;
//! - [`comfort_plots`]: transmissibility and PSD charts of a comfort assessment;
//! - [`cutting_list`]: the foam blocks per layer and zone (`cutting-list.csv`);
//! - [`dxf_drawing`]: a DXF cross-section and top view for foam cutting;
//! - [`workshop`]: a surface design's pieces as a cutting list, a DXF drawing and STL solids;
//! - [`html`]: the self-contained HTML report;
//! - [`surface_html`]: the HTML report of a surface design (layout maps, pressure maps, cutting list);
//! - [`prepare`]: everything the report of a search folder or design shows,
//!   computed (the entry point of `cushion report`, the benchmarks and the examples);
//! - [`pressure_map`]: whole-seat pressure maps (SVG heat map, CSV grid, per-cell JSON);
//! - [`material_plots`]: the library's stress–strain curves;
//! - [`measure_plots`]: measured data against the model (material fit, datasheet band, vibration record, calibration);
//! - [`search_export`]: ranked layouts as JSON, CSV and design files;
//! - [`search_plots`]: the Pareto front and the top layouts;
//! - [`population_export`]: per-occupant CSV tables of a design over a population;
//! - [`population_plots`]: per-occupant results against body mass;
//! - [`finite`]: the export guard that keeps NaN and infinity out of JSON and CSV.

pub mod comfort_plots;
pub mod contact_json;
pub mod contact_plots;
pub mod csv_text;
pub mod cutting_list;
pub mod dxf_drawing;
pub mod finite;
pub mod hb_plots;
pub mod html;
pub mod material_plots;
pub mod measure_plots;
pub mod population_export;
pub mod population_plots;
pub mod prepare;
pub mod pressure_map;
pub mod recording;
pub mod search_export;
pub mod search_plots;
pub mod simulation_plots;
pub mod surface_html;
pub mod surface_search_export;
pub mod svg;
#[cfg(test)]
mod test_fixtures;
pub mod workshop;
