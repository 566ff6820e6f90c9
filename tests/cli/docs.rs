//! The documentation and the adoption files: `docs/model.md` is the model the
//! code and the pages cite, every citation names a section it has, the pages
//! describe the software (not how it was made), the command table lists every
//! subcommand, and the licence, citation, changelog and ignore files exist.

use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// Every text file under `dir` (recursively) with one of the extensions.
fn files(dir: &str, exts: &[&str]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![root().join(dir)];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if exts.iter().any(|x| p.extension().is_some_and(|e| e == *x)) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The sources and pages that cite the model.
fn citing_files() -> Vec<PathBuf> {
    let mut all = vec![root().join("README.md")];
    for dir in [
        "src",
        "docs",
        "tests",
        "benches",
        "examples",
        "fuzz",
        "materials",
        "designs",
    ] {
        all.extend(files(dir, &["rs", "md", "toml"]));
    }
    // This file names the patterns it looks for.
    all.retain(|p| !p.ends_with("tests/cli/docs.rs"));
    all
}

/// GitHub's anchor of a Markdown heading.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// `(section numbers, anchors)` of docs/model.md.
fn model_sections() -> (Vec<String>, Vec<String>) {
    let model = read("docs/model.md");
    let mut numbers = Vec::new();
    let mut anchors = Vec::new();
    for line in model.lines() {
        let Some(title) = line
            .strip_prefix("## ")
            .or_else(|| line.strip_prefix("### "))
        else {
            continue;
        };
        anchors.push(anchor(title));
        let number = title
            .split_whitespace()
            .next()
            .unwrap_or("")
            .trim_end_matches('.');
        if !number.is_empty() && number.chars().all(|c| c.is_ascii_digit() || c == '.') {
            numbers.push(number.to_string());
        }
    }
    (numbers, anchors)
}

#[test]
fn no_citation_of_a_file_the_repository_does_not_have() {
    let missing = concat!("MODEL", ".md");
    let mut hits = Vec::new();
    for p in citing_files() {
        let text = std::fs::read_to_string(&p).unwrap();
        for (i, line) in text.lines().enumerate() {
            if line.contains(missing) {
                hits.push(format!("{}:{}", p.display(), i + 1));
            }
        }
    }
    assert!(
        hits.is_empty(),
        "{missing} is cited at {hits:?}; cite docs/model.md §N"
    );
}

#[test]
fn model_md_holds_the_whole_model() {
    let model = read("docs/model.md");
    let (numbers, _) = model_sections();
    for n in ["0", "1", "2", "2.1", "2.2", "2.3", "2.4", "2.5", "3"] {
        assert!(
            numbers.iter().any(|s| s == n),
            "docs/model.md has no section {n}"
        );
    }
    // Equations, parameters, the reference case and the check values, as printed there.
    for needle in [
        "M(s) = F/A = m2",
        "(K_g + s C_g)/s²",
        "F0 [(1 − s)^(−r) − 1]",
        "r = 0.4",
        "c = 50 N s/m",
        "51.6 kg",
        "7.6",
        "2 · 0.475",
        "(2π · 5 Hz)²",
        "| 40 | 36 | 30 | 22 | 16 | 13 | 13.5 | 17 | 24 | 32 | 42 | 50 | 58 |",
        "| 14 | 10 | 6 | 3 | 1 | 0 | 0.5 | 2 | 4 | 7 | 11 | 16 | 22 |",
        "| 10 | 10 | 10 | 10 | 10 | 50 | 50 | 10 | 10 | 10 | 10 | 10 | 10 |",
        "| MAT1 | firmest | 40 | 320 | 2 | 6.0 | 2.5 | 50 | 2000 |",
        "| MAT2 | softest | 12 | 96 | 2 | 1.8 | 2.5 | 50 | 2000 |",
        "| MAT3 | medium | 24 | 192 | 2 | 3.6 | 2.5 | 50 | 2000 |",
        "`flat-3mat`, `shaped-3mat`",
        "M_Is1 ẍ1     = −K_b (x1 − x2)",
        "δ_L,i = x_s − x_L,i",
        "x_s = −(a/ω²) sin(ωt)",
        "PMR = max_i F_i / mean_i F_i",
        "F_i > 1e-6 N",
        "(|F̂_i| / a) / (F_i / g)",
        "| static sink | 11.85 mm |",
        "| force on column 6 | 81.86 N |",
        "| force on column 7 | 54.24 N |",
        "| linearised contact resonance | 4.23 Hz |",
        "C_f = 89886",
        "densification limit (default 0.8)",
    ] {
        assert!(model.contains(needle), "docs/model.md lacks {needle:?}");
    }
}

#[test]
fn every_model_citation_names_a_section_it_has() {
    let (numbers, anchors) = model_sections();
    let mut bad = Vec::new();
    for p in citing_files() {
        let text = std::fs::read_to_string(&p).unwrap();
        for (i, line) in text.lines().enumerate() {
            for part in line.split("model.md §").skip(1) {
                let n: String = part
                    .chars()
                    .take_while(|c| c.is_ascii_digit() || *c == '.')
                    .collect();
                let n = n.trim_end_matches('.');
                if !n.is_empty() && !numbers.iter().any(|s| s == n) {
                    bad.push(format!("{}:{}: §{n}", p.display(), i + 1));
                }
            }
            for part in line.split("model.md#").skip(1) {
                let a: String = part.chars().take_while(|c| *c != ')').collect();
                if !anchors.contains(&a) {
                    bad.push(format!("{}:{}: #{a}", p.display(), i + 1));
                }
            }
        }
    }
    assert!(
        bad.is_empty(),
        "citations of docs/model.md that name no section: {bad:?}"
    );
}

#[test]
fn pages_describe_the_software_not_how_it_was_made() {
    let phrases = [
        "helper",
        "subagent",
        "session",
        "the brief",
        "the contract",
        "since this change",
        "an earlier run",
        "issue 1",
        "issue 2",
        "issue 3",
        "issue 4",
        "issue 5",
        "issue 6",
        "issue 7",
        "issue 8",
        "issue 9",
        "| met? |",
    ];
    let mut pages = vec![root().join("README.md")];
    pages.extend(files("docs", &["md"]));
    let mut hits = Vec::new();
    for p in pages {
        let text = std::fs::read_to_string(&p).unwrap().to_lowercase();
        for (i, line) in text.lines().enumerate() {
            for ph in phrases {
                if line.contains(ph) {
                    hits.push(format!("{}:{}: {ph:?}", p.display(), i + 1));
                }
            }
        }
    }
    assert!(hits.is_empty(), "{hits:?}");
}

#[test]
fn cli_md_command_table_lists_every_subcommand() {
    let cli = read("docs/cli.md");
    let table: Vec<&str> = cli
        .lines()
        .skip_while(|l| !l.starts_with("| command |"))
        .take_while(|l| l.starts_with('|'))
        .collect();
    for sub in crate::util::subcommands() {
        let row = format!("| `{sub}` |");
        assert!(
            table.iter().any(|l| l.starts_with(&row)),
            "docs/cli.md's table lacks {row}"
        );
    }
    let json = cli.split("### JSON").nth(1).expect("a JSON section");
    let json = &json[..json.find("\n### ").unwrap_or(json.len())];
    for field in [
        "\"interface_pressure\"",
        "\"peak_pressure_kpa\"",
        "\"dispersion_index\"",
        "\"it_region_columns\"",
    ] {
        assert!(
            json.contains(field),
            "docs/cli.md's simulate JSON lacks {field}"
        );
    }
}

#[test]
fn licence_citation_changelog_and_ignores_exist() {
    let mit = read("LICENSE-MIT");
    assert!(mit.starts_with("MIT License") && mit.contains("WITHOUT WARRANTY OF ANY KIND"));
    let apache = read("LICENSE-APACHE");
    assert!(apache.contains("Apache License") && apache.contains("Version 2.0, January 2004"));
    let manifest = read("Cargo.toml");
    assert!(manifest.contains("license = \"MIT OR Apache-2.0\""));

    let cff = read("CITATION.cff");
    for needle in [
        "cff-version: 1.2.0",
        "type: software",
        "doi: 10.1115/1.1559894",
        "Rosen",
    ] {
        assert!(cff.contains(needle), "CITATION.cff lacks {needle:?}");
    }
    let version = manifest
        .lines()
        .find_map(|l| l.strip_prefix("version = "))
        .unwrap()
        .trim_matches('"');
    assert!(
        cff.contains(&format!("version: {version}")),
        "CITATION.cff version"
    );
    assert!(
        read("CHANGELOG.md").contains(&format!("## [{version}]")),
        "CHANGELOG.md version"
    );

    // What the README tour writes into the repository root.
    let ignore = read(".gitignore");
    let lines: Vec<&str> = ignore.lines().map(str::trim).collect();
    for f in [
        "/out",
        "/out.json",
        "/am.svg",
        "/am.csv",
        "/fit.svg",
        "/materials.svg",
        "/smoothed.toml",
        "/c.json",
        "/c/",
        "/report.html",
        "/cutting-list.csv",
        "/top.dxf",
        "/junit.xml",
        "/pop.toml",
        "/pop.csv",
        "/pop/",
    ] {
        assert!(lines.contains(&f), ".gitignore lacks {f}");
    }
    let readme = read("README.md");
    for f in [
        "out.json",
        "am.svg",
        "am.csv",
        "fit.svg",
        "smoothed.toml",
        "c.json",
        "junit.xml",
    ] {
        assert!(
            readme.contains(f),
            "the README tour no longer writes {f}: update this list"
        );
    }
}
