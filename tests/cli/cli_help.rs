//! docs/cli.md holds, under the heading `## \`cushion COMMAND\``, the
//! fenced `text` block of `cushion COMMAND --help` exactly as the binary
//! prints it. This test runs every command's `--help` and compares; to regenerate
//! the blocks after changing a flag, run
//!
//! ```sh
//! CUSHION_UPDATE_DOCS=1 cargo test --test cli cli_help::
//! ```
//!
//! which rewrites those blocks in place (and adds a section at the end of the
//! page for a new command), leaving the rest of the page alone. A command's
//! own subcommands (`cushion occupant from-pressure-map`, …) have their
//! blocks under `### \`cushion COMMAND SUB\`` headings, checked the same way.

use crate::util;
use std::path::Path;

/// `(heading, output of cushion [COMMAND] --help)` for the top level and
/// every subcommand (the list `cushion --help` prints).
fn helps() -> Vec<(String, String)> {
    let run = |args: &[&str]| {
        let out = util::cushion().args(args).output().unwrap();
        assert!(out.status.success(), "{args:?}");
        String::from_utf8(out.stdout).unwrap()
    };
    let mut out = vec![("cushion".to_string(), run(&["--help"]))];
    for n in util::subcommands() {
        out.push((format!("cushion {n}"), run(&[&n, "--help"])));
    }
    out
}

/// `(heading, help)` of every subcommand of a subcommand (`cushion
/// COMMAND SUB --help`), from the `Commands:` section of each command's help.
fn nested_helps() -> Vec<(String, String)> {
    let run = |args: &[&str]| {
        let out = util::cushion().args(args).output().unwrap();
        assert!(out.status.success(), "{args:?}");
        String::from_utf8(out.stdout).unwrap()
    };
    let mut out = Vec::new();
    for n in util::subcommands() {
        let help = run(&[&n, "--help"]);
        for sub in util::commands_in(&help) {
            out.push((format!("cushion {n} {sub}"), run(&[&n, &sub, "--help"])));
        }
    }
    out
}

fn normalise(help: &str) -> String {
    help.lines()
        .map(str::trim_end)
        .collect::<Vec<_>>()
        .join("\n")
        .trim_end()
        .to_string()
}

/// The byte range of the fenced block after `LEVEL \`heading\``, if any.
fn block_range_at(doc: &str, level: &str, heading: &str) -> Option<(usize, usize)> {
    let h = format!("\n{level} `{heading}`\n");
    let at = doc.find(&h)? + h.len();
    let fence = "```text\n";
    let start = at + doc[at..].find(fence)? + fence.len();
    // The block must belong to this heading, not a later one.
    if doc[at..start].contains("\n## ") || doc[at..start].contains("\n### ") {
        return None;
    }
    let end = start + doc[start..].find("\n```")?;
    Some((start, end))
}

/// Every command's block (`## \`cushion COMMAND\``) and every nested
/// command's (`### \`cushion COMMAND SUB\``) matches its `--help`;
/// `CUSHION_UPDATE_DOCS=1` rewrites them in place (one test, so that no two
/// write the page at once).
#[test]
fn docs_cli_md_matches_help() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/cli.md");
    let mut doc = std::fs::read_to_string(&path).unwrap();
    let update = std::env::var_os("CUSHION_UPDATE_DOCS").is_some();
    let mut stale = Vec::new();
    let nested = nested_helps();
    assert!(
        nested
            .iter()
            .any(|(h, _)| h == "cushion occupant from-pressure-map"),
        "the nested commands are found"
    );
    let blocks = helps()
        .into_iter()
        .map(|(h, t)| ("##", h, t))
        .chain(nested.into_iter().map(|(h, t)| ("###", h, t)));
    for (level, heading, help) in blocks {
        let help = normalise(&help);
        let Some((a, b)) = block_range_at(&doc, level, &heading) else {
            if update && level == "##" {
                // A new command: its section goes at the end of the page.
                doc = format!(
                    "{}\n\n## `{heading}`\n\n```text\n{help}\n```\n",
                    doc.trim_end()
                );
                continue;
            }
            panic!("docs/cli.md has no '{level} `{heading}`' section with a ```text block; run CUSHION_UPDATE_DOCS=1 cargo test --test cli cli_help::");
        };
        if normalise(&doc[a..b]) != help {
            if update {
                doc.replace_range(a..b, &help);
            } else {
                stale.push(heading);
            }
        }
    }
    if update {
        std::fs::write(&path, doc).unwrap();
    }
    assert!(stale.is_empty(), "docs/cli.md differs from --help for {stale:?}; run CUSHION_UPDATE_DOCS=1 cargo test --test cli cli_help::");
}

/// Issue 9 reproduction: the help of 7 commands showed a literal `\[Hz\]`.
#[test]
fn help_has_no_backslashes() {
    for (heading, help) in helps() {
        assert!(
            !help.contains('\\'),
            "{heading} --help has a backslash:\n{help}"
        );
    }
}

/// Every file-valued output option says that `-` is standard output, or,
/// for a directory, that it takes a directory.
#[test]
fn output_options_document_dash() {
    for (heading, help) in helps() {
        let lines: Vec<&str> = help.lines().collect();
        for (i, l) in lines.iter().enumerate() {
            let l = l.trim_start();
            let out_flag = [
                "--json <",
                "--csv <",
                "--out <",
                "--write-record <",
                "--save-params <",
                "--plot <",
            ]
            .iter()
            .any(|f| l.starts_with(f));
            if !out_flag || heading == "cushion search" {
                continue;
            }
            let text: String = lines[i..(i + 4).min(lines.len())].join(" ");
            assert!(
                text.contains("- for standard output") || text.contains("directory"),
                "{heading}: {l}: {text}"
            );
        }
    }
}

/// The README links every page in docs/, and every link to a page there
/// points at a file that exists.
#[test]
fn readme_links_every_doc_page() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    for e in std::fs::read_dir(root.join("docs")).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().to_string();
        if name.ends_with(".md") {
            assert!(
                readme.contains(&format!("(docs/{name})")),
                "README.md does not link docs/{name}"
            );
        }
    }
    for part in readme.split("(docs/").skip(1) {
        let target = &part[..part.find([')', '#']).unwrap()];
        assert!(
            root.join("docs").join(target).exists(),
            "README.md links docs/{target}, which does not exist"
        );
    }
}
