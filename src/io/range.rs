//! Range checks: the reusable machinery behind every numeric input.
//!
//! A [`Range`] is an interval with its unit, the physical reason for its
//! bounds and a hint for the user. [`Range::check`] turns a value outside it
//! (or a NaN/inf) into an [`InputError::Value`] naming the file, the field
//! path, the value, the allowed interval with its reason, and the hint:
//!
//! ```
//! use cushion::io::range::Range;
//! const GAP_MM: Range = Range::closed(0.0, 150.0, "mm", "a gap wider than the half strip is not a seat", "");
//! assert_eq!(GAP_MM.check("f.toml", "gap_mm", 12.0).unwrap(), 12.0);
//! let e = GAP_MM.check("f.toml", "gap_mm", 1e9).unwrap_err().to_string();
//! assert!(e.contains("f.toml") && e.contains("'gap_mm'") && e.contains("1e9") && e.contains("0 ≤ x ≤ 150 mm"));
//! ```
//!
//! The other helpers check counts ([`check_count`]), strictly increasing
//! sequences ([`check_increasing`]) and frequency grids ([`grid_points`],
//! at most [`MAX_GRID_POINTS`] points). The physical ranges of the project's
//! own files are in [`crate::io::limits`].

use super::InputError;

/// The most points any frequency grid (or tabulated frequency list) may have.
pub const MAX_GRID_POINTS: usize = 100_000;

/// An allowed interval for a number read from a file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// `true`: the lower bound itself is excluded (`min < x`).
    pub min_open: bool,
    /// `true`: the upper bound itself is excluded (`x < max`).
    pub max_open: bool,
    /// Unit of the value as the file gives it (`mm`, `kg`, `kPa`; empty for none).
    pub unit: &'static str,
    /// Why the bounds are where they are (physical reasoning).
    pub why: &'static str,
    /// What a user who hits the bound most likely wants to know.
    pub hint: &'static str,
}

impl Range {
    /// `min ≤ x ≤ max`.
    pub const fn closed(
        min: f64,
        max: f64,
        unit: &'static str,
        why: &'static str,
        hint: &'static str,
    ) -> Range {
        Range {
            min,
            max,
            min_open: false,
            max_open: false,
            unit,
            why,
            hint,
        }
    }

    /// `min < x ≤ max` (e.g. "positive, at most …").
    pub const fn above(
        min: f64,
        max: f64,
        unit: &'static str,
        why: &'static str,
        hint: &'static str,
    ) -> Range {
        Range {
            min,
            max,
            min_open: true,
            max_open: false,
            unit,
            why,
            hint,
        }
    }

    /// `min ≤ x < max` (e.g. strains in `[0, 1)`).
    pub const fn below(
        min: f64,
        max: f64,
        unit: &'static str,
        why: &'static str,
        hint: &'static str,
    ) -> Range {
        Range {
            min,
            max,
            min_open: false,
            max_open: true,
            unit,
            why,
            hint,
        }
    }

    /// Whether `v` lies in the range (never for NaN or ±inf).
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite()
            && (if self.min_open {
                v > self.min
            } else {
                v >= self.min
            })
            && (if self.max_open {
                v < self.max
            } else {
                v <= self.max
            })
    }

    /// The interval as text, `1 ≤ x ≤ 300 mm`, `0 < x ≤ 1`.
    pub fn describe(&self) -> String {
        let lo = if self.min_open { "<" } else { "≤" };
        let hi = if self.max_open { "<" } else { "≤" };
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!(
            "{} {lo} x {hi} {}{unit}",
            super::show_number(self.min),
            super::show_number(self.max)
        )
    }

    /// `Ok(v)` when `v` lies in the range, else an [`InputError::Value`]
    /// naming `file`, `field`, `v`, the interval, the reason and the hint.
    pub fn check(&self, file: &str, field: &str, v: f64) -> Result<f64, InputError> {
        if self.contains(v) {
            return Ok(v);
        }
        let below = if self.min_open {
            v <= self.min
        } else {
            v < self.min
        };
        let reason = if v.is_finite() && below && self.min == 0.0 {
            let what = if self.min_open {
                "must be positive"
            } else {
                "must not be negative"
            };
            format!(
                "{what}; the allowed range is {}: {}",
                self.describe(),
                self.why
            )
        } else if v.is_finite() {
            format!(
                "outside the allowed range {}: {}",
                self.describe(),
                self.why
            )
        } else {
            format!("not a finite number; allowed: {}", self.describe())
        };
        Err(InputError::Value {
            file: file.into(),
            field: field.into(),
            value: v,
            reason,
            hint: self.hint.into(),
        })
    }

    /// [`Range::check`] on every element, naming `field[k]` (1-based).
    pub fn check_all(&self, file: &str, field: &str, values: &[f64]) -> Result<(), InputError> {
        for (k, &v) in values.iter().enumerate() {
            self.check(file, &format!("{field}[{}]", k + 1), v)?;
        }
        Ok(())
    }
}

/// Checks a count (list length, number of rows) against `min..=max`.
pub fn check_count(
    file: &str,
    field: &str,
    n: usize,
    min: usize,
    max: usize,
    what: &str,
) -> Result<usize, InputError> {
    if n < min || n > max {
        let allowed = if min == max {
            format!("exactly {min}")
        } else {
            format!("{min} to {max}")
        };
        return Err(InputError::Field {
            file: file.into(),
            field: field.into(),
            reason: format!("{n} {what}; allowed: {allowed}"),
        });
    }
    Ok(n)
}

/// Checks that `values` increase strictly; the error names `field[k]`
/// (1-based) of the first value that does not.
pub fn check_increasing(
    file: &str,
    field: &str,
    values: &[f64],
    unit: &str,
) -> Result<(), InputError> {
    for k in 1..values.len() {
        if values[k].partial_cmp(&values[k - 1]) != Some(std::cmp::Ordering::Greater) {
            return Err(InputError::Value {
                file: file.into(),
                field: format!("{field}[{}]", k + 1),
                value: values[k],
                reason: format!("does not increase (previous value {} {unit}); the values must increase strictly", super::show_number(values[k - 1])),
                hint: String::new(),
            });
        }
    }
    Ok(())
}

/// The number of points of the grid `f_min, f_min + step, …, ≤ f_max` \[Hz\]
/// after checking `0 < f_min ≤ f_max` (finite), `step > 0` and at most
/// [`MAX_GRID_POINTS`] points. `fields` names `(f_min, f_max, step)` in errors.
pub fn grid_points(
    file: &str,
    fields: (&str, &str, &str),
    f_min: f64,
    f_max: f64,
    step: f64,
) -> Result<usize, InputError> {
    const F: Range = Range::above(
        0.0,
        1e5,
        "Hz",
        "a seated body responds below 100 Hz; 1e5 Hz bounds every sensible sweep",
        "",
    );
    const STEP: Range = Range::above(0.0, 1e5, "Hz", "the step must be positive", "");
    F.check(file, fields.0, f_min)?;
    F.check(file, fields.1, f_max)?;
    STEP.check(file, fields.2, step)?;
    if f_max < f_min {
        return Err(InputError::Value {
            file: file.into(),
            field: fields.1.into(),
            value: f_max,
            reason: format!("is below {} = {} Hz", fields.0, super::show_number(f_min)),
            hint: String::new(),
        });
    }
    let n = ((f_max - f_min) / step + 1e-9).floor() + 1.0;
    if n > MAX_GRID_POINTS as f64 {
        return Err(InputError::Value {
            file: file.into(),
            field: fields.2.into(),
            value: step,
            reason: format!(
                "gives {} grid points, more than the {MAX_GRID_POINTS} allowed",
                super::show_number(n)
            ),
            hint: format!(
                "use a step of at least {} Hz",
                super::show_number((f_max - f_min) / (MAX_GRID_POINTS - 1) as f64)
            ),
        });
    }
    Ok(n as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: Range = Range::closed(1.0, 300.0, "mm", "why", "hint");

    #[test]
    fn bounds_and_open_ends() {
        assert!(R.contains(1.0) && R.contains(300.0) && !R.contains(0.999) && !R.contains(300.1));
        assert!(!R.contains(f64::NAN) && !R.contains(f64::INFINITY));
        let open = Range::below(0.0, 1.0, "", "", "");
        assert!(open.contains(0.0) && !open.contains(1.0) && open.contains(0.999));
        let pos = Range::above(0.0, 1.0, "", "", "");
        assert!(!pos.contains(0.0) && pos.contains(1e-300) && pos.contains(1.0));
        assert_eq!(R.describe(), "1 ≤ x ≤ 300 mm");
        assert_eq!(open.describe(), "0 ≤ x < 1");
    }

    #[test]
    fn errors_carry_every_part() {
        let e = R.check("f.toml", "layer[1].thickness_mm", 1e9).unwrap_err();
        assert!(matches!(&e, InputError::Value { value, .. } if *value == 1e9));
        let s = e.to_string();
        for p in [
            "f.toml",
            "layer[1].thickness_mm",
            "1e9",
            "1 ≤ x ≤ 300 mm",
            "why",
            "hint: hint",
        ] {
            assert!(s.contains(p), "{p}: {s}");
        }
        let s = R.check("f.toml", "t", f64::NAN).unwrap_err().to_string();
        assert!(s.contains("not a finite number"), "{s}");
        let s = R
            .check_all("f.toml", "t", &[2.0, 0.5])
            .unwrap_err()
            .to_string();
        assert!(s.contains("'t[2]'"), "{s}");
    }

    #[test]
    fn grids_are_capped() {
        assert_eq!(
            grid_points("s", ("a", "b", "c"), 0.25, 20.0, 0.25).unwrap(),
            80
        );
        let s = grid_points("s", ("a", "b", "c"), 0.25, 20.0, 1e-9)
            .unwrap_err()
            .to_string();
        assert!(
            s.contains("'c'") && s.contains("more than the 100000"),
            "{s}"
        );
        assert!(grid_points("s", ("a", "b", "c"), 0.25, 20.0, 1e-308).is_err());
        assert!(grid_points("s", ("a", "b", "c"), 5.0, 2.0, 0.1)
            .unwrap_err()
            .to_string()
            .contains("below"));
        assert!(check_increasing("s", "f", &[1.0, 2.0, 2.0], "Hz")
            .unwrap_err()
            .to_string()
            .contains("'f[3]'"));
        assert!(check_count("s", "rows", 0, 1, 10, "rows").is_err());
    }
}
