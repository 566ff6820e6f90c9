//! The HTML report in a real browser: Debian's `chromium`, headless.
//!
//! Renders the report of a search folder (a small fixture written here) and
//! of a design, then checks that
//! - the DOM chromium builds holds every section of the page;
//! - the screenshot is not blank (the pixel variance of its luminance);
//! - the page's script ran (`data-script="ready"`) and logged no error,
//!   neither to the console (`--enable-logging=stderr`) nor into `#js-errors`.
//!
//! A probe page with a deliberate script error shows that both detectors fire.
//!
//! Without chromium the test says so and returns, or fails under `CI=true`
//! (`real_service` in tests/util/mod.rs); `sudo bash .ci/setup` installs it.

use crate::util;
use cushion::report::html::SECTION_IDS;
use std::path::{Path, PathBuf};
use std::process::Command as Proc;

fn find_chromium() -> Option<PathBuf> {
    for name in ["chromium", "chromium-browser", "google-chrome"] {
        if let Ok(out) = Proc::new("sh")
            .arg("-c")
            .arg(format!("command -v {name}"))
            .output()
        {
            let p = String::from_utf8_lossy(&out.stdout).trim().to_string();
            if out.status.success() && !p.is_empty() {
                return Some(PathBuf::from(p));
            }
        }
    }
    None
}

/// chromium, or why it cannot run here.
fn chromium() -> Result<PathBuf, String> {
    find_chromium().ok_or_else(|| {
        "no chromium, chromium-browser or google-chrome on PATH (Debian package chromium)".into()
    })
}

struct Rendered {
    dom: String,
    console: String,
    png: PathBuf,
}

fn headless(chromium: &Path, profile: &Path, extra: &[String]) -> std::process::Output {
    let mut cmd = Proc::new("timeout");
    cmd.arg("120").arg(chromium);
    for f in [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
        "--enable-logging=stderr",
        "--v=0",
    ] {
        cmd.arg(f);
    }
    cmd.arg(format!("--user-data-dir={}", profile.display()));
    cmd.args(extra);
    let out = cmd.output().expect("cannot start chromium");
    assert!(
        out.status.success(),
        "chromium failed ({}):\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn render(chromium: &Path, page: &Path, dir: &Path) -> Rendered {
    let url = format!("file://{}", page.canonicalize().unwrap().display());
    let profile = tempfile::tempdir().unwrap();
    let dom = headless(
        chromium,
        profile.path(),
        &["--dump-dom".into(), url.clone()],
    );
    let png = dir.join(format!(
        "{}.png",
        page.file_stem().unwrap().to_string_lossy()
    ));
    let profile = tempfile::tempdir().unwrap();
    let shot = headless(
        chromium,
        profile.path(),
        &[
            "--window-size=1280,2400".into(),
            format!("--screenshot={}", png.display()),
            url,
        ],
    );
    let mut console = String::from_utf8_lossy(&dom.stderr).into_owned();
    console += &String::from_utf8_lossy(&shot.stderr);
    Rendered {
        dom: String::from_utf8_lossy(&dom.stdout).into_owned(),
        console,
        png,
    }
}

/// Console lines that report a script error.
fn console_errors(log: &str) -> Vec<String> {
    log.lines()
        .filter(|l| {
            l.contains("CONSOLE")
                && (l.contains("ERROR") || l.contains("Uncaught") || l.contains("Error"))
        })
        .map(|l| l.to_string())
        .collect()
}

/// Standard deviation of the luminance (0–255) of a PNG.
fn luminance_std(png_path: &Path) -> f64 {
    let file = std::fs::File::open(png_path)
        .unwrap_or_else(|e| panic!("{}: no screenshot: {e}", png_path.display()));
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let bytes = &buf[..info.buffer_size()];
    let channels = info.color_type.samples();
    assert!(
        info.width >= 800 && info.height >= 800,
        "screenshot is {}×{}",
        info.width,
        info.height
    );
    let lum: Vec<f64> = bytes
        .chunks(channels)
        .map(|p| {
            if channels >= 3 {
                0.299 * p[0] as f64 + 0.587 * p[1] as f64 + 0.114 * p[2] as f64
            } else {
                p[0] as f64
            }
        })
        .collect();
    let mean = lum.iter().sum::<f64>() / lum.len() as f64;
    (lum.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / lum.len() as f64).sqrt()
}

/// A small search folder, written by `cushion search` on
/// `designs/search-small.toml`; returns the number of ranked designs.
fn search_fixture(dir: &Path) -> usize {
    util::cushion()
        .args([
            "search",
            concat!(env!("CARGO_MANIFEST_DIR"), "/designs/search-small.toml"),
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
        ])
        .assert()
        .success();
    let ranking: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("ranking.json")).unwrap()).unwrap();
    ranking["ranking"].as_array().expect("ranked designs").len()
}

fn check_page(chromium: &Path, html: &Path, dir: &Path) -> Rendered {
    let r = render(chromium, html, dir);
    for id in SECTION_IDS {
        assert!(
            r.dom.contains(&format!("<section id=\"{id}\">")),
            "{}: the DOM has no section '{id}'",
            html.display()
        );
    }
    assert!(
        r.dom.contains("data-script=\"ready\""),
        "{}: the page's script did not finish",
        html.display()
    );
    assert!(
        r.dom.contains("<p id=\"js-errors\" hidden=\"\"></p>"),
        "{}: script errors recorded in the DOM",
        html.display()
    );
    let errors = console_errors(&r.console);
    assert!(
        errors.is_empty(),
        "{}: console errors:\n{}",
        html.display(),
        errors.join("\n")
    );
    let std = luminance_std(&r.png);
    assert!(
        std > 20.0,
        "{}: the screenshot looks blank (luminance std {std:.2})",
        html.display()
    );
    r
}

#[test]
fn report_renders_in_chromium_with_every_section_and_no_script_error() {
    let Some(chromium) = util::real_service("report in chromium", chromium()) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let search = dir.path().join("search");
    let ranked = search_fixture(&search);

    let search_html = dir.path().join("search-report.html");
    util::cushion()
        .args([
            "report",
            search.to_str().unwrap(),
            "--out",
            search_html.to_str().unwrap(),
        ])
        .assert()
        .success();
    let r = check_page(&chromium, &search_html, dir.path());
    // The ranking table has a row per ranked design, and the certificate its lower bound.
    let table = &r.dom[r.dom.find("id=\"ranking-table\"").expect("ranking table")..];
    let table = &table[..table.find("</table>").unwrap()];
    assert_eq!(
        table.matches("<tr>").count(),
        ranked + 1,
        "header + {ranked} rows"
    );
    let pareto = &r.dom[r.dom.find("<section id=\"pareto\">").unwrap()..];
    let pareto = &pareto[..pareto.find("</section>").unwrap()];
    let bound = &pareto[pareto
        .find("lower bound</th><td>")
        .expect("a lower bound row")
        + 20..];
    assert!(
        bound.starts_with(|c: char| c.is_ascii_digit()),
        "the certificate's lower bound is a number: {}",
        &bound[..bound.len().min(40)]
    );

    let design_html = dir.path().join("design-report.html");
    util::cushion()
        .args([
            "report",
            "shaped-3mat",
            "--out",
            design_html.to_str().unwrap(),
        ])
        .assert()
        .success();
    check_page(&chromium, &design_html, dir.path());

    // Probe: a page whose script throws must be caught by both detectors.
    let probe = dir.path().join("probe.html");
    let html = std::fs::read_to_string(&design_html).unwrap().replacen(
        "(function () {",
        "(function () { throw new Error('probe error');",
        1,
    );
    std::fs::write(&probe, html).unwrap();
    let p = render(&chromium, &probe, dir.path());
    assert!(!p.dom.contains("data-script=\"ready\""));
    assert!(
        p.dom.contains("probe error"),
        "the DOM hook did not record the probe error"
    );
    assert!(
        !console_errors(&p.console).is_empty(),
        "the console log shows no probe error:\n{}",
        p.console
    );
}
