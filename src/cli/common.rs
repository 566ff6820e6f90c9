//! Loaders shared by the subcommands: the library, the occupant, a design.

use crate::cushion::Design;
use crate::io::{design_file, material_file, occupant_file};
use crate::materials::MaterialLibrary;
use crate::occupant::Occupant;
use anyhow::Context;
use std::path::{Path, PathBuf};

/// The material library from `--materials DIR`, or the embedded one.
pub fn library(dir: Option<&PathBuf>) -> anyhow::Result<MaterialLibrary> {
    Ok(match dir {
        Some(d) => material_file::load_library_dir(d)?,
        None => MaterialLibrary::embedded(),
    })
}

/// The occupant from `--occupant FILE`, or the embedded reference.
pub fn occupant(file: Option<&PathBuf>) -> anyhow::Result<Occupant> {
    Ok(match file {
        Some(f) => occupant_file::load_occupant(f)?,
        None => Occupant::reference(),
    })
}

/// A design from a file path, or a reference design by name (`shaped-3mat`).
pub fn design(arg: &str, library: &MaterialLibrary) -> anyhow::Result<Design> {
    let p = Path::new(arg);
    if p.exists() {
        return Ok(design_file::load_design(p, library)?);
    }
    design_file::reference_design(arg).with_context(|| {
        format!(
            "{arg}: no such design file, and not a reference design name ({})",
            design_file::REFERENCE_DESIGNS.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
        )
    })
}

/// Writes `text` to `path`, creating parent directories.
pub fn write_file(path: &Path, text: &str) -> anyhow::Result<()> {
    if let Some(parent) = path.parent() {
        if !parent.as_os_str().is_empty() {
            std::fs::create_dir_all(parent).with_context(|| format!("{}: cannot create directory", parent.display()))?;
        }
    }
    std::fs::write(path, text).with_context(|| format!("{}: cannot write", path.display()))
}

/// The frequency-grid flags shared by `simulate`, `apparent-mass` and `fit`
/// (MODEL.md's default sweep, 0.25–20 Hz by 0.25 Hz). Each command validates
/// the values it is given.
#[derive(Debug, Clone, clap::Args)]
pub struct FrequencyArgs {
    /// Lowest frequency \[Hz\].
    #[arg(long = "f-min", default_value_t = 0.25, value_name = "HZ", allow_negative_numbers = true)]
    pub f_min: f64,
    /// Highest frequency \[Hz\].
    #[arg(long = "f-max", default_value_t = 20.0, value_name = "HZ", allow_negative_numbers = true)]
    pub f_max: f64,
    /// Frequency step \[Hz\].
    #[arg(long = "f-step", default_value_t = 0.25, value_name = "HZ", allow_negative_numbers = true)]
    pub f_step: f64,
}
