//! The `cushion` command line: raw clap arguments per subcommand, validated
//! into typed configurations, then handed to the library. One file per
//! subcommand, named for what it does: [`material_make`] (`cushion
//! material`) makes a material file, [`material_library`] (`cushion
//! materials`) lists and plots the library, [`population_make`] (`cushion
//! population`) makes a population file; `--population` of `simulate` and
//! `comfort` lives in those commands' own files. [`common`] holds the
//! shared loaders and flags, [`output`] the output targets (`-` is standard
//! output) shared by every command, [`shell`] the completions and the
//! manual page.
//!
//! Exit codes: 0 success, 1 bad input (a file, a field or a value that
//! cannot be used, including a numeric flag out of its range), 2 bad usage
//! (an unknown flag, a missing argument, a value of the wrong type, two
//! outputs on standard output).

pub mod apparent_mass;
pub mod calibrate;
pub mod check;
pub mod comfort;
pub mod common;
pub mod fit;
pub mod material_library;
pub mod material_make;
pub mod merge;
pub mod occupant;
pub mod output;
pub mod population_make;
pub mod pressure_map;
pub mod recording_input;
pub mod report;
pub mod report_surface;
pub mod search;
pub mod shell;
pub mod simulate;
pub mod simulate_surface;
pub mod smooth;
pub mod spectrum;
pub mod sweep;
pub mod vibration;
pub mod weighting;

use clap::{Parser, Subcommand};

/// Seated-body / seat-cushion vibration model (Rosen & Arcan 2003) and cushion design search.
#[derive(Debug, Parser)]
#[command(name = "cushion", version, about, long_about = None)]
pub struct Cli {
    /// The subcommand to run.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Apparent mass of the seated body for Table 1 condition sets (global dynamics).
    ApparentMass(apparent_mass::Args),
    /// Fit apparent-mass parameters K, C to measured data.
    Fit(fit::Args),
    /// List the material library and plot its stress–strain curves.
    Materials(material_library::Args),
    /// Simulate the pelvis/tissue/cushion contact: static, linearised, nonlinear.
    Simulate(simulate::Args),
    /// Search cushion designs and export the ranked layouts (the main job).
    Search(search::Args),
    /// Merge the shards of a search (`search --shard I/N`, or `sweep`) into its one-machine result (or, with --screen, a screened search).
    Merge(merge::Args),
    /// Sweep shard I of N of a screened search (`merge --screen`): the second phase of a sharded search.
    Sweep(sweep::Args),
    /// Smooth a design's thickness profile with the QP stage.
    Smooth(smooth::Args),
    /// Whole-body vibration comfort: SEAT, weighted r.m.s. and VDV of a design.
    Comfort(comfort::Args),
    /// ISO 2631-1 frequency weightings Wk, Wd, Wc.
    Weighting(weighting::Args),
    /// ISO 7096 seat-test input spectra EM1–EM9.
    Spectrum(spectrum::Args),
    /// One self-contained HTML report of a search or a design, with its cutting list and DXF drawing.
    Report(report::Args),
    /// Hold designs to design guidelines (exit 1 if any fails), with JUnit XML for CI.
    Check(check::Args),
    /// A material file from a compression test or a datasheet.
    Material(material_make::Args),
    /// ISO 2631-1 evaluation of a measured acceleration record (and SEAT with a floor record).
    Vibration(vibration::Args),
    /// Fit foam viscosities and tissue damping to a measured seat transmissibility.
    Calibrate(calibrate::Args),
    /// A population file of occupants from an anthropometric survey (percentile people or a sample).
    Population(population_make::Args),
    /// Measures, heat map and time series of a pressure-mat recording, and its comparison with a simulated surface design.
    PressureMap(pressure_map::Args),
    /// An occupant surface fitted to pressure-mat recordings on known cushions.
    Occupant(occupant::Args),
    /// Shell completion script for bash, zsh, fish, elvish or PowerShell, on standard output.
    Completions(shell::CompletionsArgs),
    /// The manual page (roff, section 1) on standard output.
    Man(shell::ManArgs),
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::ApparentMass(a) => apparent_mass::run(a),
        Command::Fit(a) => fit::run(a),
        Command::Materials(a) => material_library::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Search(a) => search::run(a),
        Command::Merge(a) => merge::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Smooth(a) => smooth::run(a),
        Command::Comfort(a) => comfort::run(a),
        Command::Weighting(a) => weighting::run(a),
        Command::Spectrum(a) => spectrum::run(a),
        Command::Report(a) => report::run(a),
        Command::Check(a) => check::run(a),
        Command::Material(a) => material_make::run(a),
        Command::Vibration(a) => vibration::run(a),
        Command::Calibrate(a) => calibrate::run(a),
        Command::Population(a) => population_make::run(a),
        Command::PressureMap(a) => pressure_map::run(a),
        Command::Occupant(a) => occupant::run(a),
        Command::Completions(a) => shell::run_completions(a),
        Command::Man(a) => shell::run_man(a),
    }
}
