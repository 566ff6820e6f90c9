//! Sampled populations: people drawn from a survey with replacement
//! (bootstrap resampling of whole individuals). Each drawn person keeps all
//! of their measures, so the joint distribution of body mass, hip breadth,
//! sex and stature is the survey's, correlation included. The draw uses
//! ChaCha8 seeded with the given seed: the same seed gives the same people.

use super::anthropometry::{Anthropometry, Sex};
use super::survey::Survey;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `n` people drawn uniformly with replacement from the people of `sex`
/// (`None`: everyone) of `survey`, labelled `sample-0001-record-1234` (the
/// draw number and the person's 1-based record in the survey); `None` when
/// no one is selected.
pub fn sample_people(
    survey: &Survey,
    sex: Option<Sex>,
    n: usize,
    seed: u64,
) -> Option<Vec<(String, Anthropometry)>> {
    let pool = survey.select(sex);
    if pool.is_empty() {
        return None;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let width = n.to_string().len().max(4);
    Some(
        (0..n)
            .map(|k| {
                let (record, person) = pool[rng.random_range(0..pool.len())];
                (
                    format!("sample-{:0width$}-record-{}", k + 1, record + 1),
                    person,
                )
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn survey() -> Survey {
        let p = |m: f64, b: f64, s: Sex| Anthropometry {
            body_mass_kg: m,
            hip_breadth_mm: b,
            sex: Some(s),
            stature_mm: None,
            buttock_popliteal_length_mm: None,
        };
        Survey {
            source: "t".into(),
            people: vec![
                p(60.0, 340.0, Sex::Male),
                p(70.0, 380.0, Sex::Female),
                p(90.0, 400.0, Sex::Male),
            ],
        }
    }

    #[test]
    fn draws_are_whole_people_and_reproducible() {
        let s = survey();
        let a = sample_people(&s, Some(Sex::Male), 50, 7).unwrap();
        assert_eq!(a, sample_people(&s, Some(Sex::Male), 50, 7).unwrap());
        assert_ne!(a, sample_people(&s, Some(Sex::Male), 50, 8).unwrap());
        for (label, p) in &a {
            let record: usize = label.rsplit('-').next().unwrap().parse().unwrap();
            assert_eq!(*p, s.people[record - 1], "{label}");
            assert_eq!(p.sex, Some(Sex::Male));
        }
        assert!(sample_people(
            &Survey {
                source: "e".into(),
                people: vec![]
            },
            None,
            3,
            1
        )
        .is_none());
    }
}
