//! Global dynamics: the apparent mass of the seated body (paper §2.1, Table 1;
//! docs/model.md §1).
//!
//! Per axis (X, Y, Z, independent), with seat acceleration `A(s)` and seat
//! force `F(s)`, `s = jω`:
//!
//! ```text
//! M(s) = F/A = m2 + Σ_k m_k (K_k + s C_k) / (m_k s² + C_k s + K_k)  [+ (K_g + s C_g)/s²]
//! ```
//!
//! - `m2` \[kg\] moves rigidly with the seat (lower body);
//! - the moving masses (m1 on `(K_b, C_b)` and, where Table 1 gives one, m3 on
//!   `(K_f, C_f)`) hang on the seat in parallel ([`MovingMass`]);
//! - stationary-footrest rows give `K_f, C_f` but no m3: the legs tie m2 to the
//!   fixed floor and the last term applies with `(K_g, C_g) = (K_f, C_f)`
//!   ([`GroundLink`]); a row with `K_f = C_f = 0` has no such term;
//! - the static mass is `m1 + m2 (+ m3)` \[kg\].
//!
//! The module holds:
//! - [`params`]: the condition sets of Table 1 ([`ConditionSet`],
//!   [`ConditionSets`]); the 25 embedded rows are read from `table1.toml` by
//!   [`crate::io::defaults::conditions`], a user's parameter file by
//!   [`crate::io::param_file`];
//! - [`model`]: [`BodyModel`] and [`apparent_mass()`];
//! - [`curve`](mod@curve): frequency grids, modulus/phase curves, peaks and troughs;
//! - [`fit`](mod@fit): fitting `K, C` (masses fixed) to measured data, [`fit()`]
//!   (measured data are read by [`crate::io::measured_csv`]).

pub mod curve;
pub mod fit;
pub mod model;
pub mod params;

pub use curve::{curve, peaks, troughs, CurvePoint, FrequencyGrid, Peak, Trough};
pub use fit::{fit, FitPoint, FitResult, FitSpec, FitStatus, MeasuredData};
pub use model::{apparent_mass, BodyModel, GroundLink, MovingMass};
pub use params::{Axis, Condition, ConditionSet, ConditionSets};

/// A problem with the global-dynamics inputs (not with a file: those are
/// [`crate::io::InputError`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BodyError {
    /// No condition set has this id.
    #[error("unknown condition '{id}' (known: {known})")]
    UnknownCondition {
        /// The condition-set id that was asked for (see `cushion apparent-mass --list`).
        id: String,
        /// Comma-separated known ids.
        known: String,
    },
    /// The condition exists but Table 1 (or the user file) gives no row for this axis.
    #[error("condition '{id}' has no {axis} axis (available: {available})")]
    AxisNotAvailable {
        /// The condition-set id that was asked for.
        id: String,
        /// The axis (X, Y or Z) that this condition set has no row for.
        axis: Axis,
        /// Comma-separated available axes.
        available: String,
    },
    /// A parameter (frequency grid, mass, fit option) is unusable.
    #[error("{field}: {reason}")]
    InvalidParameter {
        /// Name of the parameter (`m1`, `K_b`, …) that is unusable.
        field: String,
        /// Why it is unusable.
        reason: String,
    },
    /// Measured data cannot be fitted.
    #[error("unusable data: {reason}")]
    UnusableData {
        /// What makes the data unusable (too few points, a non-finite value, …).
        reason: String,
    },
}

pub(crate) fn invalid(field: &str, reason: impl Into<String>) -> BodyError {
    BodyError::InvalidParameter {
        field: field.to_string(),
        reason: reason.into(),
    }
}
