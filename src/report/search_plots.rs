//! Search plots: the Pareto front (static PMR against peak dynamic force and
//! against contact resonance) and the cross-section drawings of the top
//! designs (via [`crate::report::contact_plots::layout_drawing`]).

use crate::materials::MaterialLibrary;
use crate::occupant::Occupant;
use crate::report::svg::{line_chart, PlotError, Series};
use crate::search::state::SearchResult;
use std::path::{Path, PathBuf};

/// Draws `plots/pareto.svg` (PMR vs peak force), `plots/pareto-resonance.svg`
/// (PMR vs resonance) and `plots/rank-NN.svg` for the top `top_k`; returns the files.
pub fn write_search_plots(
    dir: &Path,
    result: &SearchResult,
    occ: &Occupant,
    lib: &MaterialLibrary,
    top_k: usize,
) -> Result<Vec<PathBuf>, PlotError> {
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).map_err(|e| PlotError::new(&plots, e))?;
    let mut files = Vec::new();
    let ranked: Vec<(f64, f64, f64)> = result
        .ranking
        .iter()
        .filter_map(|r| {
            let (s, d) = (
                &r.evaluation.objectives.statics,
                r.evaluation.objectives.dynamics.as_ref()?,
            );
            Some((s.static_pmr, d.peak_force_n_per_ms2, d.resonance_hz))
        })
        .collect();
    let front: Vec<(f64, f64, f64)> = result
        .pareto
        .iter()
        .map(|p| (p.static_pmr, p.peak_force_n_per_ms2, p.resonance_hz))
        .collect();
    let refs: Vec<(f64, f64, f64)> = result
        .references
        .iter()
        .filter_map(|(_, e)| {
            let (s, d) = (&e.objectives.statics, e.objectives.dynamics.as_ref()?);
            Some((s.static_pmr, d.peak_force_n_per_ms2, d.resonance_hz))
        })
        .collect();
    for (file, ylabel, pick) in [
        (
            "pareto.svg",
            "peak dynamic column force [N per m/s²]",
            1usize,
        ),
        ("pareto-resonance.svg", "contact resonance [Hz]", 2usize),
    ] {
        let sel = |v: &[(f64, f64, f64)]| -> Vec<(f64, f64)> {
            v.iter()
                .map(|p| (p.0, if pick == 1 { p.1 } else { p.2 }))
                .collect()
        };
        let mut fr = sel(&front);
        fr.sort_by(|a, b| a.0.total_cmp(&b.0));
        let series = vec![
            Series {
                label: "ranked designs".into(),
                points: sel(&ranked),
                markers: true,
            },
            Series {
                label: "Pareto front (PMR, resonance, peak force)".into(),
                points: fr,
                markers: true,
            },
            Series {
                label: "paper's reference cushions".into(),
                points: sel(&refs),
                markers: true,
            },
        ];
        let p = plots.join(file);
        line_chart(
            &p,
            &format!("Search '{}': Pareto front", result.name),
            "static PMR [-]",
            ylabel,
            &series,
        )?;
        files.push(p);
    }
    for r in result.ranking.iter().take(top_k) {
        let d = r
            .evaluation
            .candidate
            .to_design(&format!("rank {}", r.rank), "", lib);
        let p = plots.join(format!("rank-{:02}.svg", r.rank));
        let title = format!(
            "rank {}: {}, PMR {:.3}, score {:.3} ({})",
            r.rank,
            r.family,
            r.evaluation.objectives.statics.static_pmr,
            r.evaluation.score,
            r.evaluation.fidelity.as_str()
        );
        crate::report::contact_plots::layout_drawing(
            &p,
            &title,
            occ,
            &d,
            Some(&r.evaluation.column_forces_n),
        )?;
        files.push(p);
    }
    Ok(files)
}
