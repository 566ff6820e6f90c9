//! Integration tests of the `cushion` command line, one module per topic
//! (`cargo test --test cli cli_search::` runs one of them).

#[path = "../util/mod.rs"]
mod util;

mod bad_input;
mod cli_body;
mod cli_comfort;
mod cli_exit_codes;
mod cli_finite;
mod cli_help;
mod cli_inputs;
mod cli_limits;
mod cli_output;
mod cli_pressure_mat;
mod cli_search;
mod cli_simulate;
mod cli_surface;
mod cli_surface_population;
mod cli_surface_search;
mod cli_surface_shards;
mod docs;
mod junit_schema;
mod smooth;
