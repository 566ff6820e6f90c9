//! Regenerates the README gallery in `docs/gallery/`:
//! `cargo run --release --example gallery`.
//!
//! Writes the main plots as SVG (cross-section, force distribution of the
//! reference cushions, frequency map, transmissibility, material curves) and
//! screenshots the HTML report of shaped-3mat with headless chromium
//! (`report.png`) when chromium is installed.

use cushion::comfort::assess::{assess, ComfortInput, ComfortOptions};
use cushion::comfort::spectra::{InputSpectrum, Iso7096Class};
use cushion::contact::statics::solve_static;
use cushion::contact::{ContactSystem, LinearModel};
use cushion::io::defaults::{reference_design, REFERENCE_DESIGNS};
use cushion::report::comfort_plots::transmissibility_svg;
use cushion::report::contact_plots::{force_distribution_svg, frequency_map_svg, layout_svg};
use cushion::report::html::report_html;
use cushion::report::material_plots::material_curves_svg;
use cushion::report::prepare::{prepare_report, ReportOptions, ReportSources};
use std::path::Path;
use std::process::Command;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/gallery");
    std::fs::create_dir_all(&out)?;
    let occ = cushion::io::defaults::reference_occupant();
    let lib = cushion::io::defaults::embedded_library();
    let write = |name: &str, svg: String| -> std::io::Result<()> {
        std::fs::write(out.join(name), svg)?;
        println!("wrote docs/gallery/{name}");
        Ok(())
    };

    let d = reference_design("shaped-3mat").ok_or("no reference design shaped-3mat")?;
    let sys = ContactSystem::new(&occ, &d, &lib)?;
    let st = solve_static(&sys)?;
    write(
        "layout-shaped-3mat.svg",
        layout_svg(
            "shaped-3mat: cross-section and static contact forces",
            &occ,
            &d,
            Some(&st.column_forces_n),
        )?,
    )?;
    let lin = LinearModel::new(&sys, &st).sweep(0.25, 20.0, 0.25)?;
    let title = format!(
        "shaped-3mat: linearised dynamic force |F̂ᵢ(f)| (resonance {:.2} Hz)",
        lin.peak_frequency_hz
    );
    write(
        "frequency-map-shaped-3mat.svg",
        frequency_map_svg(
            &title,
            &occ,
            &lin.frequencies_hz,
            &lin.column_amplitude_n_per_ms2,
            "|F̂ᵢ| [N per m/s²]",
        )?,
    )?;
    let input = ComfortInput::Spectrum(InputSpectrum::Class(Iso7096Class::EM6));
    let a = assess(&sys, &st, &input, "EM6", &ComfortOptions::default())?;
    write(
        "transmissibility-shaped-3mat.svg",
        transmissibility_svg(&a)?,
    )?;

    let mut series = Vec::new();
    for (name, _) in REFERENCE_DESIGNS {
        let d = reference_design(name).ok_or("no reference design")?;
        let sys = ContactSystem::new(&occ, &d, &lib)?;
        series.push((name.to_string(), solve_static(&sys)?.column_forces_n));
    }
    write(
        "force-distribution.svg",
        force_distribution_svg(
            "Static contact force distribution (cf. paper Fig. 5)",
            &occ,
            &series,
        )?,
    )?;
    write(
        "materials.svg",
        material_curves_svg(
            "Material library: stress–strain curves",
            lib.materials(),
            0.8,
        )?,
    )?;

    let cfg = ReportOptions {
        nonlinear: true,
        ..ReportOptions::default()
    };
    let html = std::env::temp_dir().join(format!("cushion-gallery-{}.html", std::process::id()));
    std::fs::write(
        &html,
        report_html(&prepare_report(&ReportSources::new("shaped-3mat"), &cfg)?.data()),
    )?;
    let profile = std::env::temp_dir().join(format!("cushion-gallery-{}", std::process::id()));
    let shot = Command::new("chromium")
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--window-size=1280,1800",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--screenshot={}", out.join("report.png").display()))
        .arg(format!("file://{}", html.canonicalize()?.display()))
        .output();
    let _ = std::fs::remove_dir_all(&profile);
    match shot {
        Ok(o) if o.status.success() => println!("wrote docs/gallery/report.png"),
        _ => println!("chromium is not available (apt-get install -y chromium); the report screenshot is not updated"),
    }
    std::fs::remove_file(&html)?;
    Ok(())
}
