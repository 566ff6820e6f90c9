//! Design guidelines as data, and the check that holds a design to them.
//!
//! A [`Guidelines`] set is a list of thresholds (`min`, `max` or both) on the
//! [`Metric`]s of a design's static, linearised and comfort results. The
//! check solves the design for every occupant of the population (one
//! occupant: the population is that occupant), takes the worst value of each
//! metric over the population, and compares it with the thresholds:
//!
//! ```text
//! pass  ⇔  min ≤ worst value ≤ max
//! worst = max over occupants for a `max` threshold, min for a `min` threshold
//! ```
//!
//! Files in this format are read by [`crate::io::guideline_file`]; the
//! shipped set is `designs/guidelines/default.toml`.
//!
//! ```
//! use cushion::guidelines::{check, CheckContext};
//! use cushion::io::defaults::{embedded_library, reference_design, reference_occupant};
//! use cushion::io::guideline_file::default_guidelines;
//!
//! let lib = embedded_library();
//! let occupants = [reference_occupant()];
//! let ctx = CheckContext::new(&occupants, &lib);
//! let report = check(&reference_design("shaped-3mat").unwrap(), &default_guidelines(), &ctx).unwrap();
//! assert!(report.passed(), "{}", report.failures_text());
//! let stiff = check(&reference_design("stiff").unwrap(), &default_guidelines(), &ctx).unwrap();
//! assert!(!stiff.passed());
//! ```

pub mod junit;
pub mod metrics;

pub use metrics::{DesignMetrics, Metric};

use crate::comfort::spectra::Iso7096Class;
use crate::contact::statics::DEFAULT_DENSIFICATION_STRAIN;
use crate::cushion::Design;
use crate::materials::MaterialLibrary;
use crate::occupant::Occupant;
use serde::{Deserialize, Serialize};

/// One guideline: a threshold on a metric, with where its value comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Guideline {
    /// Short identifier (`peak-pressure`), unique in its set.
    pub id: String,
    /// The quantity it bounds.
    pub metric: Metric,
    /// Lowest allowed value, in the metric's unit.
    pub min: Option<f64>,
    /// Highest allowed value, in the metric's unit.
    pub max: Option<f64>,
    /// Input spectrum of a comfort metric (`seat_percent`).
    pub spectrum: Option<Iso7096Class>,
    /// Where the value comes from: the paper, a named convention, or an assumption.
    pub source: String,
}

/// A named set of guidelines.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Guidelines {
    /// Name of the set.
    pub name: String,
    /// Free text.
    pub description: String,
    /// The guidelines, in file order.
    pub guidelines: Vec<Guideline>,
}

/// What the check runs against besides the design.
#[derive(Debug, Clone, Copy)]
pub struct CheckContext<'a> {
    /// The population (at least one occupant).
    pub occupants: &'a [Occupant],
    /// Material library the design's names refer to.
    pub library: &'a MaterialLibrary,
    /// Foam strain above which a column is flagged densified (docs/model.md §3).
    pub densification_strain: f64,
}

impl<'a> CheckContext<'a> {
    /// A context with the default densification strain (0.8).
    pub fn new(occupants: &'a [Occupant], library: &'a MaterialLibrary) -> Self {
        CheckContext {
            occupants,
            library,
            densification_strain: DEFAULT_DENSIFICATION_STRAIN,
        }
    }
}

/// The outcome of one guideline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Within the thresholds.
    Pass,
    /// Outside a threshold, or the value could not be computed.
    Fail,
    /// The metric does not exist for this design (foam strain of the stiff seat).
    NotApplicable,
}

/// One guideline's result on one design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GuidelineResult {
    /// Guideline id.
    pub guideline: String,
    /// Metric name with its unit (`peak_pressure_mmhg`).
    pub metric: String,
    /// Worst value over the population (None: not applicable or not computable).
    pub value: Option<f64>,
    /// The guideline's lower threshold.
    pub min: Option<f64>,
    /// The guideline's upper threshold.
    pub max: Option<f64>,
    /// Occupant of the worst value.
    pub occupant: String,
    /// Pass, fail or not applicable.
    pub outcome: Outcome,
    /// One line: guideline, value and threshold.
    pub message: String,
    /// The guideline's source note.
    pub source: String,
}

/// Every guideline's result on one design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckReport {
    /// Design name.
    pub design: String,
    /// Guideline set name.
    pub guidelines: String,
    /// Occupants checked.
    pub occupants: Vec<String>,
    /// One result per guideline, in the set's order.
    pub results: Vec<GuidelineResult>,
}

impl CheckReport {
    /// No guideline failed.
    pub fn passed(&self) -> bool {
        self.results.iter().all(|r| r.outcome != Outcome::Fail)
    }
    /// The failed results.
    pub fn failures(&self) -> impl Iterator<Item = &GuidelineResult> {
        self.results.iter().filter(|r| r.outcome == Outcome::Fail)
    }
    /// One line per failure (empty when it passed).
    pub fn failures_text(&self) -> String {
        self.failures()
            .map(|r| format!("{}: {}\n", self.design, r.message))
            .collect()
    }
}

/// Why a design could not be checked at all.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckError {
    /// No occupant given.
    #[error("no occupant to check against")]
    NoOccupant,
    /// The design cannot be assembled or solved for an occupant.
    #[error("design '{design}', occupant '{occupant}': {reason}")]
    Solve {
        /// Design name.
        design: String,
        /// Occupant name.
        occupant: String,
        /// Why the occupant cannot be checked (the message of the failed solve).
        reason: String,
    },
}

fn fmt(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-3) {
        format!("{v:.4e}")
    } else {
        format!("{:.4}", v)
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    }
}

/// Compares the worst value over the population with `g`'s thresholds.
pub fn judge(g: &Guideline, per_occupant: &[(String, Option<Option<f64>>)]) -> GuidelineResult {
    let unit = g.metric.unit();
    let bounds = match (g.min, g.max) {
        (Some(a), Some(b)) => format!("within [{}, {}]{unit}", fmt(a), fmt(b)),
        (Some(a), None) => format!("≥ {}{unit}", fmt(a)),
        (None, Some(b)) => format!("≤ {}{unit}", fmt(b)),
        (None, None) => "unbounded".into(),
    };
    let mut result = GuidelineResult {
        guideline: g.id.clone(),
        metric: g.metric.name().to_string(),
        value: None,
        min: g.min,
        max: g.max,
        occupant: String::new(),
        outcome: Outcome::Pass,
        message: String::new(),
        source: g.source.clone(),
    };
    // A value that cannot be computed fails; a metric that does not exist is not applicable.
    if let Some((occ, _)) = per_occupant.iter().find(|(_, v)| matches!(v, Some(None))) {
        result.occupant = occ.clone();
        result.outcome = Outcome::Fail;
        result.message = format!(
            "{}: {} could not be computed (occupant {occ}); required {bounds}",
            g.id,
            g.metric.name()
        );
        return result;
    }
    let values: Vec<(&String, f64)> = per_occupant
        .iter()
        .filter_map(|(o, v)| v.flatten().map(|x| (o, x)))
        .collect();
    if values.is_empty() {
        result.outcome = Outcome::NotApplicable;
        result.message = format!(
            "{}: {} does not apply to this design",
            g.id,
            g.metric.name()
        );
        return result;
    }
    // Worst case: the value furthest outside (or closest to) the bounds.
    let violation = |x: f64| -> f64 {
        let lo = g.min.map_or(f64::NEG_INFINITY, |a| a - x);
        let hi = g.max.map_or(f64::NEG_INFINITY, |b| x - b);
        lo.max(hi)
    };
    let (occ, worst) = values
        .iter()
        .cloned()
        .fold(None::<(&String, f64)>, |acc, (o, x)| match acc {
            Some((_, w)) if violation(w) >= violation(x) => acc,
            _ => Some((o, x)),
        })
        .expect("values is not empty");
    result.value = Some(worst);
    result.occupant = occ.clone();
    let ok = g.min.is_none_or(|a| worst >= a) && g.max.is_none_or(|b| worst <= b);
    result.outcome = if ok { Outcome::Pass } else { Outcome::Fail };
    let who = if per_occupant.len() > 1 {
        format!(" (worst occupant: {occ})")
    } else {
        String::new()
    };
    result.message = format!(
        "{}: {} = {}{unit}{who}, required {bounds}",
        g.id,
        g.metric.name(),
        fmt(worst),
    );
    result
}

/// Holds `design` to `guidelines` for every occupant of `ctx` (see the module docs).
pub fn check(
    design: &Design,
    guidelines: &Guidelines,
    ctx: &CheckContext,
) -> Result<CheckReport, CheckError> {
    if ctx.occupants.is_empty() {
        return Err(CheckError::NoOccupant);
    }
    let spectra: Vec<Iso7096Class> = {
        let mut v: Vec<Iso7096Class> = guidelines
            .guidelines
            .iter()
            .filter_map(|g| g.spectrum)
            .collect();
        v.dedup();
        v
    };
    let need_linear = guidelines
        .guidelines
        .iter()
        .any(|g| g.metric.needs_linear());
    let mut metrics = Vec::with_capacity(ctx.occupants.len());
    for occ in ctx.occupants {
        let m = DesignMetrics::compute(
            design,
            occ,
            ctx.library,
            ctx.densification_strain,
            need_linear,
            &spectra,
        )
        .map_err(|reason| CheckError::Solve {
            design: design.name.clone(),
            occupant: occ.name.clone(),
            reason,
        })?;
        metrics.push((occ.name.clone(), m));
    }
    let results = guidelines
        .guidelines
        .iter()
        .map(|g| {
            let per: Vec<(String, Option<Option<f64>>)> = metrics
                .iter()
                .map(|(o, m)| (o.clone(), m.value(g.metric, g.spectrum)))
                .collect();
            judge(g, &per)
        })
        .collect();
    Ok(CheckReport {
        design: design.name.clone(),
        guidelines: guidelines.name.clone(),
        occupants: ctx.occupants.iter().map(|o| o.name.clone()).collect(),
        results,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn g(min: Option<f64>, max: Option<f64>) -> Guideline {
        Guideline {
            id: "t".into(),
            metric: Metric::StaticPmr,
            min,
            max,
            spectrum: None,
            source: String::new(),
        }
    }

    #[test]
    fn judge_takes_the_worst_occupant_and_names_the_threshold() {
        let per = vec![
            ("a".to_string(), Some(Some(1.2))),
            ("b".to_string(), Some(Some(1.6))),
        ];
        let r = judge(&g(None, Some(1.5)), &per);
        assert_eq!(r.outcome, Outcome::Fail);
        assert_eq!(r.value, Some(1.6));
        assert_eq!(r.occupant, "b");
        assert!(
            r.message.contains("1.6")
                && r.message.contains("≤ 1.5")
                && r.message.contains("worst occupant: b"),
            "{}",
            r.message
        );
        let r = judge(&g(Some(1.3), None), &per);
        assert_eq!((r.outcome, r.value), (Outcome::Fail, Some(1.2)));
        assert_eq!(judge(&g(Some(1.0), Some(2.0)), &per).outcome, Outcome::Pass);
        let na = vec![("a".to_string(), None)];
        assert_eq!(
            judge(&g(None, Some(1.0)), &na).outcome,
            Outcome::NotApplicable
        );
        let bad = vec![("a".to_string(), Some(None))];
        assert_eq!(judge(&g(None, Some(1.0)), &bad).outcome, Outcome::Fail);
    }
}
