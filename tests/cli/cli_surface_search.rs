//! `cushion search` on a surface spec (docs/search.md, "The surface
//! search"): a search on a coarse grid writes a ranking whose design files
//! `cushion simulate` reads, and bad surface specs are refused before any
//! work starts, naming the file, the field, the value and the reason
//! (exit 1, no output folder).

use crate::util;
use predicates::prelude::*;

/// A surface search of one layer of MAT1–MAT3 on 24 mm cells.
const SPEC: &str = "name = \"s\"\ntop_k = 2\nranking_size = 6\n[space]\nsurface = true\ngeometry = [\"flat\"]\nlayers = [1]\n\
                    materials = [\"MAT1\", \"MAT2\", \"MAT3\"]\nset_sizes = [2]\n[fidelity]\ncandidates = 4\n";

const GRID24: &str =
    "[space.grid]\nlateral_pitch_mm = 24\nfore_aft_pitch_mm = 24\nwidth_mm = 480\ndepth_mm = 456\n";

fn refused(spec: &str, extra: &[(&str, &str)], parts: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in extra {
        util::write(dir.path(), name, text);
    }
    let p = util::write(dir.path(), "spec.toml", spec);
    let out = dir.path().join("out");
    let a = util::cushion()
        .current_dir(dir.path())
        .arg("search")
        .arg(&p)
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .assert()
        .code(1);
    let err = String::from_utf8_lossy(&a.get_output().stderr).to_string();
    for part in parts {
        assert!(err.contains(part), "{err:?} does not mention {part:?}");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.join("ranking.json").exists(), "nothing is written");
}

/// Runs the search of [`SPEC`] on 24 mm cells into `dir/out`, which it returns.
fn search_grid24(dir: &std::path::Path) -> (std::path::PathBuf, assert_cmd::assert::Assert) {
    search_spec(dir, &format!("{SPEC}{GRID24}"))
}

/// `cushion search` of the spec `text` (written to `dir/spec.toml`) into `dir/out`.
fn search_spec(
    dir: &std::path::Path,
    text: &str,
) -> (std::path::PathBuf, assert_cmd::assert::Assert) {
    let p = util::write(dir, "spec.toml", text);
    let out = dir.join("out");
    let a = util::cushion()
        .arg("search")
        .arg(&p)
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .assert()
        .success();
    (out, a)
}

#[test]
fn a_surface_search_writes_surface_designs_that_simulate() {
    let dir = tempfile::tempdir().unwrap();
    let (out, a) = search_grid24(dir.path());
    a.stdout(predicate::str::contains("cells under the body"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("ranking.json")).unwrap()).unwrap();
    let c = &v["certificate"];
    let best = c["best"].as_f64().unwrap();
    assert!(c["lower_bound"].as_f64().unwrap() <= best);
    // 152 cells under the body, sets of 2 of 3 foams: 3 × (2^152 − 2).
    assert!(c["designs_in_space"].as_f64().unwrap() > 1e45);
    assert!(out.join("plots/pressure-map-rank-01.svg").is_file());
    let design = out.join("designs/rank-01.toml");
    let text = std::fs::read_to_string(&design).unwrap();
    assert!(
        text.contains("[grid]") && text.contains("materials"),
        "{text}"
    );
    util::cushion()
        .arg("simulate")
        .arg(&design)
        .assert()
        .success()
        .stdout(predicate::str::contains("PPI"));
    // A resume from the folder's checkpoint (the count beyond a float is
    // null in JSON) writes the same ranking.
    let ranking = std::fs::read_to_string(out.join("ranking.json")).unwrap();
    util::cushion()
        .args(["search", "--quiet", "--resume"])
        .arg(&out)
        .assert()
        .success();
    assert_eq!(
        std::fs::read_to_string(out.join("ranking.json")).unwrap(),
        ranking
    );
}

#[test]
fn a_regions_search_writes_its_pieces_and_gap() {
    let dir = tempfile::tempdir().unwrap();
    let spec = SPEC.replace(
        "set_sizes",
        "assignment = \"regions\"\nmax_pieces = 3\nmin_piece_mm = 48\nset_sizes",
    ) + GRID24;
    let p = util::write(dir.path(), "spec.toml", &spec);
    let out = dir.path().join("out");
    util::cushion()
        .arg("search")
        .arg(&p)
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .assert()
        .success()
        .stdout(
            predicate::str::contains("per-cell lower bound")
                .and(predicate::str::contains("not proven optimal")),
        );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("regions.json")).unwrap()).unwrap();
    let (pmr, lb, gap) = (
        v["best"]["static_pmr"].as_f64().unwrap(),
        v["per_cell_lower_bound"].as_f64().unwrap(),
        v["gap"].as_f64().unwrap(),
    );
    assert!(pmr >= lb && (gap - (pmr - lb)).abs() < 1e-12, "{v}");
    let design = out.join("designs/regions.toml");
    util::cushion()
        .arg("simulate")
        .arg(&design)
        .assert()
        .success();
    // The report of the folder: the regions design's pieces, counted by
    // the workshop's own connected components, are at most max_pieces per
    // layer (a mirrored pair is one piece), and the page states the bound
    // and the gap of regions.json.
    let page = dir.path().join("page.html");
    let a = util::cushion()
        .arg("report")
        .arg(&out)
        .args(["--cutting-list", "-", "--out"])
        .arg(&page)
        .assert()
        .success();
    let csv = String::from_utf8_lossy(&a.get_output().stdout).to_string();
    // One layer in this spec.
    let pieces = csv
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(1) == Some("1"))
        .count();
    assert!((1..=3).contains(&pieces), "{pieces} pieces\n{csv}");
    let html = std::fs::read_to_string(&page).unwrap();
    let fmt = |v: f64| format!("{v:.6}");
    for want in [fmt(lb), fmt(gap), fmt(pmr)] {
        assert!(html.contains(&want), "{want} not in the page");
    }
    assert!(html.contains("not proven optimal"));
}

#[test]
fn bad_surface_specs_are_refused_before_any_work() {
    // A strip occupant under a surface spec.
    refused(
        &SPEC.replace("[space]\n", "occupant = \"strip.toml\"\n[space]\n"),
        &[("strip.toml", cushion::io::defaults::REFERENCE_OCCUPANT_TOML)],
        &[
            "spec.toml",
            "occupant",
            "strip.toml",
            "strip occupant",
            "occupant surface",
        ],
    );
    // [space.grid] against an occupant surface of another grid.
    let scan = "name = \"scan\"\nseated_mass_kg = 51.6\nload_fraction = 0.05\nmass_ratio = 7.6\nupper_body_fn_hz = 5\nupper_body_zeta = 0.475\n\
                tissue_exponent_r = 0.4\ntissue_damping_kpa_s_per_m = 86.8\ntuberosity_from_back_mm = 6\nthigh_from_mm = 100\n\
                thickness_mm = 20\nf0_kpa = 17.36\nclearance_mm = 1\n[grid]\nlateral_pitch_mm = 12\nfore_aft_pitch_mm = 12\nwidth_mm = 48\ndepth_mm = 24\n";
    refused(
        &(SPEC.replace("[space]\n", "occupant = \"scan.toml\"\n[space]\n") + GRID24),
        &[("scan.toml", scan)],
        &[
            "spec.toml",
            "space.grid",
            "10 × 19 cells of 24 × 24 mm",
            "scan.toml",
            "2 × 2 cells of 12 × 12 mm",
            "differs",
        ],
    );
    // A grid that is not a whole number of cells.
    refused(
        &(SPEC.to_string() + &GRID24.replace("456", "450")),
        &[],
        &["spec.toml", "space.grid.depth_mm", "450", "whole number"],
    );
    // Regions: K = 0, a piece larger than the seat, regions on a strip, zones on a surface.
    refused(
        &SPEC.replace(
            "set_sizes",
            "assignment = \"regions\"\nmax_pieces = 0\nset_sizes",
        ),
        &[],
        &["spec.toml", "space.max_pieces", "0", "at least one piece"],
    );
    refused(
        &(SPEC.replace(
            "set_sizes",
            "assignment = \"regions\"\nmin_piece_mm = 500\nset_sizes",
        ) + GRID24),
        &[],
        &[
            "spec.toml",
            "space.min_piece_mm",
            "500",
            "larger than the seat",
            "240 × 456 mm",
        ],
    );
    refused(
        &SPEC.replace("surface = true\n", "assignment = \"regions\"\n"),
        &[],
        &[
            "spec.toml",
            "space.assignment",
            "regions",
            "space.surface = true",
        ],
    );
    refused(
        &SPEC.replace("set_sizes", "assignment = \"zones\"\nset_sizes"),
        &[],
        &["spec.toml", "space.assignment", "zones", "surface search"],
    );
}

/// A `[population]` on a surface spec: refused before any work when the
/// geometry may be shaped, when the occupant is given cell by cell (it
/// cannot be scaled to the members), when the population file is missing or
/// a member's buttock–popliteal length is out of range.
#[test]
fn bad_surface_population_specs_are_refused_before_any_work() {
    let flat = format!("{SPEC}{GRID24}[population]\nfile = \"pop.toml\"\n");
    let pop_ok =
        "name = \"p\"\n[[member]]\nlabel = \"a\"\nbody_mass_kg = 70\nhip_breadth_mm = 380\n";
    refused(
        &flat.replace("geometry = [\"flat\"]", "geometry = [\"flat\", \"shaped\"]"),
        &[("pop.toml", pop_ok)],
        &["spec.toml", "space.geometry", "shaped", "flat"],
    );
    refused(&flat, &[], &["pop.toml"]);
    refused(
        &flat,
        &[(
            "pop.toml",
            &format!("{pop_ok}buttock_popliteal_length_mm = 48.6\n"),
        )],
        &[
            "pop.toml",
            "member[1].buttock_popliteal_length_mm",
            "48.6",
            "300 ≤ x ≤ 700 mm",
        ],
    );
    let (shape, _) = cushion::io::defaults::reference_surface_shape();
    let g = cushion::surface::SurfaceGrid {
        lateral_pitch_m: 0.024,
        fore_aft_pitch_m: 0.024,
        columns: 6,
        rows: 19,
        symmetry: cushion::surface::Symmetry::Half,
    };
    let cells =
        cushion::io::surface_file::occupant_surface_toml(&shape.on(g).unwrap(), "cells").unwrap();
    refused(
        &format!("occupant = \"cells.toml\"\n{SPEC}[population]\nfile = \"pop.toml\"\n"),
        &[("pop.toml", pop_ok), ("cells.toml", &cells)],
        &["occupant", "cells.toml", "not a body shape", "cell by cell"],
    );
}

/// `cushion simulate DESIGN ARGS --json -`'s value under `key`.
fn simulated(design: &std::path::Path, args: &[&str], key: &str) -> serde_json::Value {
    let o = util::cushion()
        .arg("simulate")
        .arg(design)
        .args(args)
        .args(["--json", "-"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()[key].clone()
}

/// `a` equals `b` to `rel` relative (absolute below 1).
fn close(a: f64, b: f64, rel: f64, what: &str) {
    assert!(
        (a - b).abs() <= rel * b.abs().max(1.0),
        "{what}: {a} vs {b}"
    );
}

/// The stiff seat on the 24 mm grid of [`GRID24`], as a surface design file in `dir`.
fn stiff24(dir: &std::path::Path) -> std::path::PathBuf {
    util::write(
        dir,
        "stiff.toml",
        "name = \"stiff-24\"\nstiff_seat = true\n[grid]\nlateral_pitch_mm = 24\nfore_aft_pitch_mm = 24\nwidth_mm = 480\ndepth_mm = 456\nsymmetry = \"half\"\n",
    )
}

/// On a surface the score's resonance is the seat resonance (the peak of
/// the total contact force, both halves of a half seat): the ranking's
/// resonance and peak force of its best design, and of the stiff seat,
/// are what `cushion simulate` reports for the same design file and for
/// `surface-stiff` on the same grid, computed by the surface simulator.
#[test]
fn a_surface_ranking_scores_the_seat_resonance() {
    let dir = tempfile::tempdir().unwrap();
    let (out, _) = search_grid24(dir.path());
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("ranking.json")).unwrap()).unwrap();
    let best = &v["ranking"][0];
    assert_eq!(best["fidelity"], "linear");
    let sim = simulated(&out.join("designs/rank-01.toml"), &[], "linear");
    let o = &best["objectives"];
    close(
        o["resonance_hz"].as_f64().unwrap(),
        sim["seat_resonance_hz"].as_f64().unwrap(),
        1e-9,
        "resonance",
    );
    close(
        o["peak_force_n_per_ms2"].as_f64().unwrap(),
        sim["seat_peak_total_force_n_per_ms2"].as_f64().unwrap(),
        1e-9,
        "peak force",
    );
    // The stiff seat on the same 24 mm grid.
    let s = simulated(&stiff24(dir.path()), &[], "linear");
    let st = &v["stiff_seat"]["linear"];
    close(
        st["resonance_hz"].as_f64().unwrap(),
        s["seat_resonance_hz"].as_f64().unwrap(),
        1e-9,
        "stiff resonance",
    );
    close(
        st["peak_force_n_per_ms2"].as_f64().unwrap(),
        s["seat_peak_total_force_n_per_ms2"].as_f64().unwrap(),
        1e-9,
        "stiff peak force",
    );
}

/// `fidelity.nonlinear_top_k` sweeps a surface search's best designs in
/// time: the best design is ranked at nonlinear fidelity, and its seat
/// resonance and the peak of the seat's total force first harmonic (both
/// halves), and the stiff seat's, are what `cushion simulate --nonlinear`
/// reports for the same design file and for the stiff seat on the same
/// grid (a different start of the time integration, so to 1e-6). The
/// other designs stay at linear fidelity; beyond `top_k` it is refused.
#[test]
fn a_surface_search_sweeps_its_best_design_nonlinearly_when_asked() {
    let dir = tempfile::tempdir().unwrap();
    let (out, _) = search_spec(
        dir.path(),
        &format!("{SPEC}nonlinear_top_k = 1\nnonlinear_refine_hz = 0\n{GRID24}"),
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("ranking.json")).unwrap()).unwrap();
    let ranking = v["ranking"].as_array().unwrap();
    assert_eq!(ranking[0]["fidelity"], "nonlinear");
    assert!(ranking[1..].iter().all(|r| r["fidelity"] == "linear"));
    let nonlinear = ["--nonlinear"];
    let sim = simulated(&out.join("designs/rank-01.toml"), &nonlinear, "nonlinear");
    let o = &ranking[0]["objectives"];
    assert_eq!(o["resonance_hz"], sim["seat_resonance_hz"], "{sim}");
    close(
        o["peak_force_n_per_ms2"].as_f64().unwrap(),
        sim["seat_peak_first_harmonic_n"].as_f64().unwrap(),
        1e-6,
        "peak force",
    );
    let s = simulated(&stiff24(dir.path()), &nonlinear, "nonlinear");
    let st = &v["stiff_seat"]["nonlinear"];
    assert_eq!(st["resonance_hz"], s["seat_resonance_hz"], "{s}");
    close(
        st["peak_force_n_per_ms2"].as_f64().unwrap(),
        s["seat_peak_first_harmonic_n"].as_f64().unwrap(),
        1e-6,
        "stiff peak force",
    );
    refused(
        &format!("{SPEC}nonlinear_top_k = 3\n{GRID24}"),
        &[],
        &["fidelity.nonlinear_top_k", "3", "0–2"],
    );
}
