//! `cushion completions SHELL` and `cushion man`: shell completion scripts
//! and the manual page, both generated from the command line's own clap
//! definitions ([`clap_complete`], [`clap_mangen`]), so they never drift
//! from `--help`.

use super::output::emit_bytes;
use clap::CommandFactory;

/// Arguments of `cushion completions`.
#[derive(Debug, clap::Args)]
pub struct CompletionsArgs {
    /// The shell to write the completion script for.
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

/// Arguments of `cushion man`.
#[derive(Debug, clap::Args)]
pub struct ManArgs {}

/// The completion script of `cushion` for `shell`.
pub fn completion_script(shell: clap_complete::Shell) -> Vec<u8> {
    let mut cmd = super::Cli::command();
    let mut out = Vec::new();
    clap_complete::generate(shell, &mut cmd, "cushion", &mut out);
    out
}

/// The manual page of `cushion` (roff, section 1): the synopsis, the
/// options and the list of subcommands with their one-line descriptions.
pub fn man_page() -> anyhow::Result<Vec<u8>> {
    let cmd = super::Cli::command();
    let mut out = Vec::new();
    clap_mangen::Man::new(cmd).render(&mut out)?;
    Ok(out)
}

/// Runs `cushion completions SHELL`: the script on standard output.
pub fn run_completions(args: CompletionsArgs) -> anyhow::Result<()> {
    emit_bytes(&completion_script(args.shell))
}

/// Runs `cushion man`: the manual page on standard output.
pub fn run_man(_args: ManArgs) -> anyhow::Result<()> {
    emit_bytes(&man_page()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bash_completion_offers_every_subcommand() {
        let script = String::from_utf8(completion_script(clap_complete::Shell::Bash)).unwrap();
        for sub in super::super::Cli::command().get_subcommands() {
            assert!(script.contains(sub.get_name()), "{}", sub.get_name());
        }
        assert!(script.contains("complete -F"), "a bash completion function");
    }

    #[test]
    fn man_page_is_roff_naming_every_subcommand() {
        let page = String::from_utf8(man_page().unwrap()).unwrap();
        assert!(
            page.starts_with(".ie") || page.starts_with(".TH"),
            "{}",
            &page[..80]
        );
        assert!(
            page.lines().any(|l| l.starts_with(".TH cushion 1")),
            "{page}"
        );
        // roff writes a hyphen as `\-`.
        for sub in super::super::Cli::command().get_subcommands() {
            let name = sub.get_name().replace('-', "\\-");
            assert!(page.contains(&name), "{name}");
        }
    }
}
