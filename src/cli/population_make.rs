//! `cushion population --from FILE.csv [--sex male|female|any|each]
//! (--percentiles 5,50,95 | --sample N [--seed S]) --out FILE [--name NAME]`
//!
//! Writes a population file (TOML, `-` for standard output) from an
//! anthropometric survey CSV (`designs/occupants/ansur2-seated.csv`):
//! percentile people (matched marginal percentiles of body mass and hip
//! breadth) or people resampled with replacement from the survey with a
//! seeded RNG. The rules are in `docs/occupants.md`.

use super::common::check_count;
use super::output::{Console, OutputTarget};
use cushion::io::anthropometry_csv::load_anthropometry_csv;
use cushion::io::population_file::population_to_toml;
use cushion::population::percentiles::percentile_people;
use cushion::population::sampling::sample_people;
use cushion::population::{Anthropometry, Population, Sex, Survey};
use std::path::PathBuf;

/// Most people `--sample` may draw.
pub const MAX_SAMPLE: usize = 10_000;
/// Most percentiles `--percentiles` may list.
pub const MAX_PERCENTILES: usize = 101;

/// Which people of the survey to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SexArg {
    /// Men only.
    Male,
    /// Women only.
    Female,
    /// Everyone, pooled.
    Any,
    /// Men and women separately (percentiles of each; N draws from each).
    Each,
}

/// Raw arguments of `cushion population`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Anthropometric survey CSV (columns sex, body_mass_kg, hip_breadth_sitting_mm, optional stature_mm and buttock_popliteal_length_mm).
    #[arg(long, value_name = "FILE.csv")]
    pub from: PathBuf,
    /// Which people to use.
    #[arg(long, value_enum, default_value_t = SexArg::Any)]
    pub sex: SexArg,
    /// Percentile people to write, e.g. 5,50,95 (0–100).
    #[arg(
        long,
        value_name = "P,P,...",
        value_delimiter = ',',
        allow_negative_numbers = true,
        conflicts_with = "sample",
        required_unless_present = "sample"
    )]
    pub percentiles: Option<Vec<f64>>,
    /// Number of people to draw with replacement from the survey.
    #[arg(long, value_name = "N")]
    pub sample: Option<usize>,
    /// Seed of the draw.
    #[arg(long, value_name = "S", default_value_t = 1, requires = "sample")]
    pub seed: u64,
    /// Name of the population (default: from the file and the selection).
    #[arg(long, value_name = "NAME")]
    pub name: Option<String>,
    /// Write the population file to FILE (- for standard output).
    #[arg(long, value_name = "FILE")]
    pub out: OutputTarget,
}

/// How the people are chosen.
#[derive(Debug, Clone, PartialEq)]
pub enum Selection {
    /// Percentile people.
    Percentiles(Vec<f64>),
    /// `n` draws with `seed`.
    Sample {
        /// Draws (per sex with `each`).
        n: usize,
        /// Seed.
        seed: u64,
    },
}

/// The validated configuration of `cushion population`.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// The sexes to select, one group each (`None`: everyone).
    pub groups: Vec<Option<Sex>>,
    /// Percentiles or sample.
    pub selection: Selection,
}

impl Config {
    /// Validates the raw arguments: percentiles finite in 0–100 (at most
    /// [`MAX_PERCENTILES`]), a sample of 1 to [`MAX_SAMPLE`] people.
    pub fn from_args(a: &Args) -> anyhow::Result<Config> {
        let groups = match a.sex {
            SexArg::Male => vec![Some(Sex::Male)],
            SexArg::Female => vec![Some(Sex::Female)],
            SexArg::Any => vec![None],
            SexArg::Each => vec![Some(Sex::Male), Some(Sex::Female)],
        };
        let selection = match (&a.percentiles, a.sample) {
            (Some(p), None) => {
                check_count("--percentiles", p.len(), 1, MAX_PERCENTILES)?;
                for (k, &v) in p.iter().enumerate() {
                    if !(v.is_finite() && (0.0..=100.0).contains(&v)) {
                        anyhow::bail!(
                            "--percentiles: {v} is out of range: a percentile lies in 0 … 100"
                        );
                    }
                    if p[..k].contains(&v) {
                        anyhow::bail!("--percentiles: {v} is listed twice; each percentile person needs its own label");
                    }
                }
                Selection::Percentiles(p.clone())
            }
            (None, Some(n)) => Selection::Sample {
                n: check_count("--sample", n, 1, MAX_SAMPLE)?,
                seed: a.seed,
            },
            _ => anyhow::bail!("give either --percentiles P,P,... or --sample N"),
        };
        Ok(Config { groups, selection })
    }
}

fn group_name(sex: Option<Sex>) -> &'static str {
    match sex {
        Some(Sex::Male) => "men",
        Some(Sex::Female) => "women",
        None => "everyone",
    }
}

/// The population `cfg` selects from `survey`; scaled from `reference`.
pub fn build(
    survey: &Survey,
    cfg: &Config,
    name: Option<&str>,
    reference: &cushion::occupant::Occupant,
) -> anyhow::Result<Population> {
    let mut people: Vec<(String, Anthropometry)> = Vec::new();
    for &sex in &cfg.groups {
        let chosen = match &cfg.selection {
            Selection::Percentiles(p) => percentile_people(survey, sex, p),
            Selection::Sample { n, seed } => sample_people(survey, sex, *n, *seed).map(|v| {
                // With several groups, the labels say the group.
                if cfg.groups.len() > 1 {
                    v.into_iter()
                        .map(|(l, a)| (format!("{}-{l}", sex.map_or("any", |s| s.as_str())), a))
                        .collect()
                } else {
                    v
                }
            }),
        };
        let chosen = chosen.ok_or_else(|| {
            anyhow::anyhow!(
                "{}: --sex: the survey has no {}",
                survey.source,
                group_name(sex)
            )
        })?;
        people.extend(chosen);
    }
    let groups: Vec<&str> = cfg.groups.iter().map(|&s| group_name(s)).collect();
    let (what, default_name) = match &cfg.selection {
        Selection::Percentiles(p) => {
            let list: Vec<String> = p.iter().map(|v| v.to_string()).collect();
            (
                format!(
                    "percentiles {} (matched marginal percentiles of body mass, hip breadth, stature and buttock-popliteal length)",
                    list.join(", ")
                ),
                "percentiles".to_string(),
            )
        }
        Selection::Sample { n, seed } => (
            format!("{n} people resampled with replacement, seed {seed}"),
            format!("sample-{n}-seed-{seed}"),
        ),
    };
    let stem = std::path::Path::new(&survey.source)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("survey")
        .to_string();
    let name = name
        .map(str::to_string)
        .unwrap_or_else(|| format!("{stem}-{default_name}"));
    let source = format!("{}: {what}, from {}", survey.source, groups.join(" and "));
    Ok(Population::from_anthropometry(
        name, source, reference, people,
    ))
}

/// The table printed after writing.
pub fn summary(p: &Population) -> String {
    let mut s = format!(
        "population '{}': {} members\n  {}\n",
        p.name,
        p.len(),
        p.source
    );
    s += &format!(
        "  {:<28} {:>7} {:>10} {:>11} {:>11} {:>11} {:>11}\n",
        "label", "sex", "mass_kg", "hip_mm", "stature_mm", "bpl_mm", "seated_kg"
    );
    for m in &p.members {
        let a = &m.anthropometry;
        s += &format!(
            "  {:<28} {:>7} {:>10.1} {:>11.1} {:>11} {:>11} {:>11.2}\n",
            m.label,
            a.sex.map_or("-", |x| x.as_str()),
            a.body_mass_kg,
            a.hip_breadth_mm,
            a.stature_mm.map_or("-".to_string(), |v| format!("{v:.0}")),
            a.buttock_popliteal_length_mm
                .map_or("-".to_string(), |v| format!("{v:.0}")),
            m.occupant.seated_mass_kg
        );
    }
    s
}

/// Runs `cushion population`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let cfg = Config::from_args(&args)?;
    let console = Console::new(&[("--out", Some(&args.out))])?;
    let survey = load_anthropometry_csv(&args.from)?;
    let reference = cushion::io::defaults::reference_occupant();
    let p = build(&survey, &cfg, args.name.as_deref(), &reference)?;
    // The file says how it was made, so it can be regenerated.
    let command: Vec<String> = std::env::args().skip(1).collect();
    args.out.write_str(&format!(
        "# Written by: cushion {}\n{}",
        command.join(" "),
        population_to_toml(&p)
    ))?;
    args.out.note_written();
    console.print(&summary(&p))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::common::parse_args;

    fn cfg(argv: &[&str]) -> anyhow::Result<Config> {
        let mut v = vec!["--from", "x.csv", "--out", "-"];
        v.extend_from_slice(argv);
        Config::from_args(&parse_args::<Args>(&v).map_err(|e| anyhow::anyhow!("{e}"))?)
    }

    #[test]
    fn validation() {
        let c = cfg(&["--percentiles", "5,50,95", "--sex", "each"]).unwrap();
        assert_eq!(c.selection, Selection::Percentiles(vec![5.0, 50.0, 95.0]));
        assert_eq!(c.groups.len(), 2);
        assert_eq!(
            cfg(&["--sample", "10"]).unwrap().selection,
            Selection::Sample { n: 10, seed: 1 }
        );
        for bad in [
            &["--percentiles", "101"][..],
            &["--percentiles", "-1"],
            &["--percentiles", "nan"],
            &["--sample", "0"],
            &["--sample", "100000"],
            &["--percentiles", "5,50,5"],
        ] {
            let e = cfg(bad).unwrap_err().to_string();
            assert!(e.contains("--percentiles") || e.contains("--sample"), "{e}");
        }
        assert!(cfg(&[]).is_err());
        assert!(cfg(&["--sample", "3", "--percentiles", "5"]).is_err());
    }
}
