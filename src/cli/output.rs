//! Where the outputs of a command go. Every file-valued output option
//! (`--json`, `--csv`, `--out`, `--plot`, `--write-record`, `--save-params`)
//! takes an [`OutputTarget`]: a path, or `-` for standard output.
//!
//! Rules, the same for every command:
//! - at most one output of a run may be `-` (two would mix on one stream;
//!   asking for it is a usage error, exit 2);
//! - when one is `-`, standard output carries that output alone, and the
//!   text a command normally prints (summary, log, table) goes to standard
//!   error instead ([`Console`]);
//! - a directory of plots cannot be `-` ([`OutputTarget::dir`]); a single
//!   SVG can ([`OutputTarget::write_svg`]);
//! - JSON and CSV pass the export guard of [`cushion::report::finite`] first,
//!   so no NaN or infinity is ever written.

use cushion::io::atomic::write_atomic_with;
use cushion::report::finite;
use cushion::report::svg::NamedSvg;
use serde::Serialize;
use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A file-valued output: a path, or `-` for standard output.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum OutputTarget {
    /// `-`: standard output.
    Stdout,
    /// A file (or, for plot options, a directory).
    File(PathBuf),
}

impl std::str::FromStr for OutputTarget {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "-" => Ok(OutputTarget::Stdout),
            "" => Err("an empty path; give a file name, or - for standard output".into()),
            _ => Ok(OutputTarget::File(PathBuf::from(s))),
        }
    }
}

impl fmt::Display for OutputTarget {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OutputTarget::Stdout => f.write_str("standard output"),
            OutputTarget::File(p) => write!(f, "{}", p.display()),
        }
    }
}

/// Writes `bytes` to standard output; a closed pipe (`… | head`) ends the
/// output quietly.
pub fn emit_bytes(bytes: &[u8]) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|_| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(anyhow::anyhow!("cannot write to standard output: {e}"))
        }
        _ => Ok(()),
    }
}

/// Writes `text` to standard output (see [`emit_bytes`]).
pub fn emit(text: &str) -> anyhow::Result<()> {
    emit_bytes(text.as_bytes())
}

/// Writes `text` to `path`, creating its parent directories.
pub fn write_file(path: &Path, text: &str) -> anyhow::Result<()> {
    write_file_bytes(path, text.as_bytes())
}

/// Writes `bytes` to `path` atomically ([`cushion::io::atomic::write_atomic_with`]).
pub fn write_file_bytes(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    write_atomic_with(path, |tmp| std::fs::write(tmp, bytes))
}

impl OutputTarget {
    /// Whether this is `-`.
    pub fn is_stdout(&self) -> bool {
        matches!(self, OutputTarget::Stdout)
    }

    /// Writes raw bytes (a file's parent directories are created).
    pub fn write_bytes(&self, bytes: &[u8]) -> anyhow::Result<()> {
        match self {
            OutputTarget::Stdout => emit_bytes(bytes),
            OutputTarget::File(p) => write_file_bytes(p, bytes),
        }
    }

    /// Writes text.
    pub fn write_str(&self, text: &str) -> anyhow::Result<()> {
        self.write_bytes(text.as_bytes())
    }

    /// Writes `value` as pretty JSON after the finite-number guard; `flag`
    /// (e.g. `--json`) prefixes the error.
    pub fn write_json<T: Serialize + ?Sized>(&self, flag: &str, value: &T) -> anyhow::Result<()> {
        let text =
            finite::to_json_string(value).map_err(|e| anyhow::anyhow!("{flag} {self}: {e}"))?;
        self.write_str(&text)
    }

    /// [`write_json`](Self::write_json) of the results of a run over one or
    /// more items (designs, populations): the one item as an object, several
    /// as an array.
    pub fn write_json_items<T: Serialize>(&self, flag: &str, items: &[T]) -> anyhow::Result<()> {
        if items.len() == 1 {
            self.write_json(flag, &items[0])
        } else {
            self.write_json(flag, items)
        }
    }

    /// Writes CSV text after the finite-number guard.
    pub fn write_csv(&self, flag: &str, text: &str) -> anyhow::Result<()> {
        finite::check_csv(text).map_err(|e| anyhow::anyhow!("{flag} {self}: {e}"))?;
        self.write_str(text)
    }

    /// The directory of a plot option; `-` is refused, as a set of files
    /// cannot go to one stream.
    pub fn dir(&self, flag: &str) -> anyhow::Result<&Path> {
        match self {
            OutputTarget::Stdout => Err(clap_usage(&format!(
                "{flag} takes a directory (several files are written into it), so - (standard output) cannot be used; give a directory"
            ))),
            OutputTarget::File(p) => Ok(p),
        }
    }

    /// Draws one SVG with `draw`, which renders into the file it is given:
    /// a temporary file renamed over the target ([`write_atomic_with`]), or,
    /// for `-`, a temporary file whose content is then copied to standard
    /// output.
    pub fn write_svg<E>(&self, draw: impl FnOnce(&Path) -> Result<(), E>) -> anyhow::Result<()>
    where
        E: std::error::Error + Send + Sync + 'static,
    {
        match self {
            OutputTarget::File(p) => write_atomic_with(p, draw),
            OutputTarget::Stdout => {
                let tmp = tempfile::Builder::new()
                    .prefix("cushion-")
                    .suffix(".svg")
                    .tempfile()?;
                draw(tmp.path())?;
                let bytes = std::fs::read(tmp.path())?;
                emit_bytes(&bytes)
            }
        }
    }

    /// A note for standard error after writing (`wrote FILE`); nothing for `-`.
    pub fn note_written(&self) {
        if let OutputTarget::File(p) = self {
            eprintln!("wrote {}", p.display());
        }
    }
}

/// Writes the two table exports of a run over one or more items: `--json`
/// gets `items` ([`OutputTarget::write_json_items`]), `--csv` gets
/// `csv_text`; each file written is noted on standard error.
pub fn write_json_csv<T: Serialize>(
    json: Option<&OutputTarget>,
    items: &[T],
    csv: Option<&OutputTarget>,
    csv_text: &str,
) -> anyhow::Result<()> {
    if let Some(t) = json {
        t.write_json_items("--json", items)?;
        t.note_written();
    }
    if let Some(t) = csv {
        t.write_csv("--csv", csv_text)?;
        t.note_written();
    }
    Ok(())
}

/// Writes each SVG into the plot directory `dir` under its own file name,
/// noting `wrote FILE` on standard error after each one.
pub fn write_svgs_noted(
    dir: &Path,
    svgs: impl IntoIterator<Item = NamedSvg>,
) -> anyhow::Result<()> {
    for svg in svgs {
        let f = dir.join(&svg.file_name);
        write_file(&f, &svg.svg)?;
        eprintln!("wrote {}", f.display());
    }
    Ok(())
}

/// The format of the table a command prints on standard output
/// (`--format text|json|csv`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableFormat {
    /// A human-readable table.
    Text,
    /// JSON, through the finite-number guard.
    Json,
    /// CSV, through the finite-number guard.
    Csv,
}

impl TableFormat {
    /// The `--format` value parser (`text`, `json`, `csv`), each value with
    /// the command's own description of what it prints, as `--help` lists it.
    pub fn parser(
        text: &'static str,
        json: &'static str,
        csv: &'static str,
    ) -> impl clap::builder::TypedValueParser<Value = TableFormat> {
        use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
        PossibleValuesParser::new([
            PossibleValue::new("text").help(text),
            PossibleValue::new("json").help(json),
            PossibleValue::new("csv").help(csv),
        ])
        .map(|s| match s.as_str() {
            "json" => TableFormat::Json,
            "csv" => TableFormat::Csv,
            _ => TableFormat::Text,
        })
    }

    /// The output text in this format: `value` as JSON, or the table that
    /// `csv` or `text` builds (only the one asked for is built). JSON and
    /// CSV pass the finite-number guard.
    pub fn render<T: Serialize>(
        self,
        value: &T,
        csv: impl FnOnce() -> String,
        text: impl FnOnce() -> String,
    ) -> anyhow::Result<String> {
        Ok(match self {
            TableFormat::Json => finite::to_json_string(value)?,
            TableFormat::Csv => {
                let s = csv();
                finite::check_csv(&s)?;
                s
            }
            TableFormat::Text => text(),
        })
    }
}

/// A usage error reported like clap's own (exit code 2).
pub fn clap_usage(msg: &str) -> anyhow::Error {
    anyhow::Error::new(clap::Error::raw(
        clap::error::ErrorKind::ArgumentConflict,
        format!("{msg}\n"),
    ))
}

/// Where a command's terminal text goes: standard output, unless one output
/// option is `-`, in which case standard error.
#[derive(Debug, Clone, Copy)]
pub struct Console {
    /// Standard output is taken by an output option.
    pub stdout_taken: bool,
}

impl Console {
    /// Checks that at most one of the `(flag, target)` outputs is `-` and
    /// returns the console. `(flag, None)` entries (option not given) are skipped.
    pub fn new(outputs: &[(&str, Option<&OutputTarget>)]) -> anyhow::Result<Console> {
        let to_stdout: Vec<&str> = outputs
            .iter()
            .filter(|(_, t)| t.is_some_and(|t| t.is_stdout()))
            .map(|(f, _)| *f)
            .collect();
        if to_stdout.len() > 1 {
            let which = if to_stdout.len() == 2 { "both" } else { "all" };
            return Err(clap_usage(&format!(
                "{} {which} name - (standard output), where they would mix; at most one output can go to standard output",
                to_stdout.join(" and ")
            )));
        }
        Ok(Console {
            stdout_taken: !to_stdout.is_empty(),
        })
    }

    /// Prints `text` (a summary, a log, a table) on the console stream.
    pub fn print(&self, text: &str) -> anyhow::Result<()> {
        if self.stdout_taken {
            eprint!("{text}");
            Ok(())
        } else {
            emit(text)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dash_is_stdout() {
        assert_eq!("-".parse::<OutputTarget>().unwrap(), OutputTarget::Stdout);
        assert_eq!(
            "a/b.json".parse::<OutputTarget>().unwrap(),
            OutputTarget::File("a/b.json".into())
        );
        assert!("".parse::<OutputTarget>().is_err());
        assert!(OutputTarget::Stdout
            .dir("--plot")
            .unwrap_err()
            .to_string()
            .contains("--plot takes a directory"));
    }

    #[test]
    fn at_most_one_stdout() {
        let s = OutputTarget::Stdout;
        let f = OutputTarget::File("x".into());
        assert!(
            !Console::new(&[("--json", Some(&f)), ("--csv", None)])
                .unwrap()
                .stdout_taken
        );
        assert!(
            Console::new(&[("--json", Some(&s)), ("--csv", Some(&f))])
                .unwrap()
                .stdout_taken
        );
        let e = Console::new(&[("--json", Some(&s)), ("--csv", Some(&s))]).unwrap_err();
        assert!(e.downcast_ref::<clap::Error>().is_some());
        assert!(e.to_string().contains("--json and --csv"), "{e}");
    }
}
