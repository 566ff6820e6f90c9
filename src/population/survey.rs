//! An anthropometric survey: the measured people a population is drawn
//! from (the ANSUR II seated measures, `designs/occupants/ansur2-seated.csv`).

use super::anthropometry::{Anthropometry, Sex};

/// The people of a survey, in the order of its records.
#[derive(Debug, Clone, PartialEq)]
pub struct Survey {
    /// Where the data came from (the file name), as shown in reports.
    pub source: String,
    /// One entry per person (every one has a sex; stature where the file gives it).
    pub people: Vec<Anthropometry>,
}

impl Survey {
    /// The people of sex `sex` (`None`: everyone), with their 0-based record
    /// index in the survey.
    pub fn select(&self, sex: Option<Sex>) -> Vec<(usize, Anthropometry)> {
        self.people
            .iter()
            .enumerate()
            .filter(|(_, p)| sex.is_none() || p.sex == sex)
            .map(|(i, p)| (i, *p))
            .collect()
    }
}

/// Pearson's correlation coefficient of `xs` and `ys`,
/// `r = Σ(x − x̄)(y − ȳ) / √(Σ(x − x̄)² Σ(y − ȳ)²)`; `None` for fewer than
/// two pairs or a constant series.
pub fn correlation(xs: &[f64], ys: &[f64]) -> Option<f64> {
    let n = xs.len().min(ys.len());
    if n < 2 {
        return None;
    }
    let mx = xs[..n].iter().sum::<f64>() / n as f64;
    let my = ys[..n].iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (x, y) in xs[..n].iter().zip(&ys[..n]) {
        sxy += (x - mx) * (y - my);
        sxx += (x - mx) * (x - mx);
        syy += (y - my) * (y - my);
    }
    let d = (sxx * syy).sqrt();
    (d > 0.0).then(|| sxy / d)
}

/// The body-mass / hip-breadth correlation of `people`.
pub fn mass_breadth_correlation(people: &[Anthropometry]) -> Option<f64> {
    let m: Vec<f64> = people.iter().map(|p| p.body_mass_kg).collect();
    let b: Vec<f64> = people.iter().map(|p| p.hip_breadth_mm).collect();
    correlation(&m, &b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn correlation_of_known_series() {
        assert!((correlation(&[1.0, 2.0, 3.0], &[2.0, 4.0, 6.0]).unwrap() - 1.0).abs() < 1e-15);
        assert!((correlation(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]).unwrap() + 1.0).abs() < 1e-15);
        // x = (1,2,3,4), y = (1,3,2,4): Σdxdy = 4, Σdx² = Σdy² = 5 → r = 0.8.
        assert!(
            (correlation(&[1.0, 2.0, 3.0, 4.0], &[1.0, 3.0, 2.0, 4.0]).unwrap() - 0.8).abs()
                < 1e-15
        );
        assert_eq!(correlation(&[1.0, 1.0], &[1.0, 2.0]), None);
        assert_eq!(correlation(&[1.0], &[1.0]), None);
    }
}
