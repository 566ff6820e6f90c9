//! Percentile people: the person at the `p`-th percentile of a survey.
//!
//! A percentile person has the `p`-th percentile body mass *and* the `p`-th
//! percentile sitting hip breadth of the selected people (matched marginal
//! percentiles, the convention of anthropometric tables such as the ANSUR II
//! summary); stature, where every selected person has one, is its `p`-th
//! percentile too. Percentiles interpolate linearly between order
//! statistics: with the `n` values sorted, `h = (n − 1) p / 100` and
//! `P_p = x_⌊h⌋ + (h − ⌊h⌋)(x_⌊h⌋+1 − x_⌊h⌋)`. `docs/occupants.md` says why
//! this choice and what it implies.

use super::anthropometry::{Anthropometry, Sex};
use super::survey::Survey;

/// The `p`-th percentile (`0 ≤ p ≤ 100`) of `values` by linear interpolation
/// between order statistics; `None` for no values.
pub fn percentile(values: &[f64], p: f64) -> Option<f64> {
    if values.is_empty() || !(0.0..=100.0).contains(&p) {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let h = (v.len() - 1) as f64 * p / 100.0;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(v.len() - 1);
    Some(v[lo] + (h - lo as f64) * (v[hi] - v[lo]))
}

/// The label of the `p`-th percentile person of `sex`: `male-p05`, `female-p95`, `p50`.
pub fn percentile_label(sex: Option<Sex>, p: f64) -> String {
    let pct = if p.fract() == 0.0 {
        format!("p{:02}", p as u32)
    } else {
        format!("p{p}")
    };
    match sex {
        Some(s) => format!("{s}-{pct}"),
        None => pct,
    }
}

/// The percentile people of `survey` for every `p` of `percentiles`, among
/// the people of `sex` (`None`: everyone), each with its label; `None` when
/// no one is selected or a percentile is outside 0–100.
pub fn percentile_people(
    survey: &Survey,
    sex: Option<Sex>,
    percentiles: &[f64],
) -> Option<Vec<(String, Anthropometry)>> {
    let people: Vec<Anthropometry> = survey.select(sex).into_iter().map(|(_, p)| p).collect();
    if people.is_empty() {
        return None;
    }
    let mass: Vec<f64> = people.iter().map(|p| p.body_mass_kg).collect();
    let breadth: Vec<f64> = people.iter().map(|p| p.hip_breadth_mm).collect();
    let stature: Option<Vec<f64>> = people.iter().map(|p| p.stature_mm).collect();
    let bpl: Option<Vec<f64>> = people
        .iter()
        .map(|p| p.buttock_popliteal_length_mm)
        .collect();
    percentiles
        .iter()
        .map(|&p| {
            let a = Anthropometry {
                body_mass_kg: percentile(&mass, p)?,
                hip_breadth_mm: percentile(&breadth, p)?,
                sex,
                stature_mm: match &stature {
                    Some(s) => Some(percentile(s, p)?),
                    None => None,
                },
                buttock_popliteal_length_mm: match &bpl {
                    Some(l) => Some(percentile(l, p)?),
                    None => None,
                },
            };
            Some((percentile_label(sex, p), a))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_interpolation_between_order_statistics() {
        let v = [4.0, 1.0, 3.0, 2.0, 5.0];
        assert_eq!(percentile(&v, 0.0), Some(1.0));
        assert_eq!(percentile(&v, 50.0), Some(3.0));
        assert_eq!(percentile(&v, 100.0), Some(5.0));
        // h = 4 · 0.1 = 0.4: 1 + 0.4 (2 − 1).
        assert!((percentile(&v, 10.0).unwrap() - 1.4).abs() < 1e-15);
        assert_eq!(percentile(&[], 50.0), None);
        assert_eq!(percentile(&v, 101.0), None);
        assert_eq!(percentile_label(Some(Sex::Male), 5.0), "male-p05");
        assert_eq!(percentile_label(None, 50.0), "p50");
        assert_eq!(percentile_label(Some(Sex::Female), 2.5), "female-p2.5");
    }
}
