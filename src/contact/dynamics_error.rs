//! Errors of the nonlinear dynamics: why an integration stopped
//! ([`IntegrationFailure`], returned by [`super::integrator`]) and the errors
//! of the two drivers ([`DynamicsError`], returned by [`super::harmonic`] and
//! [`super::time_history`]).
//!
//! This module depends on no other module of `contact`: the integrator, the
//! drivers and [`super::ContactError`] all depend on it. Each
//! [`DynamicsError`] message carries one prefix, `nonlinear dynamics`, and
//! where the run was harmonic its frequency; [`super::ContactError::Dynamics`]
//! wraps these transparently, so the prefix is never repeated.

/// Why an integration stopped. Each variant carries the time reached and the
/// limit that was hit, so that its message needs nothing from the integrator.
#[derive(Debug, Clone, PartialEq)]
pub enum IntegrationFailure {
    /// Newton failed even with the step halved to the integrator's smallest
    /// step ([`super::integrator::MIN_STEP_S`]).
    NewtonFailed {
        /// Time at the start of the failing step \[s\].
        t_s: f64,
        /// Last step tried \[s\].
        step_s: f64,
    },
    /// A contact closing could not be located even in a step of the
    /// integrator's smallest step.
    EventNotLocated {
        /// Time at the start of the step \[s\].
        t_s: f64,
        /// The smallest step tried \[s\].
        min_step_s: f64,
    },
    /// More than the allowed number of contact closings in one grid interval (chattering).
    TooManyEvents {
        /// Time reached \[s\].
        t_s: f64,
        /// Most closings allowed in one grid interval.
        limit: usize,
    },
    /// Too many substeps inside one grid interval (a hang guard).
    TooManySubsteps {
        /// Time reached \[s\].
        t_s: f64,
        /// Most substeps allowed in one grid interval.
        limit: usize,
    },
}

impl std::fmt::Display for IntegrationFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            IntegrationFailure::NewtonFailed { t_s, step_s } => write!(
                f,
                "Newton iteration of the SDIRK2 stage did not converge at t = {t_s:.6} s, even with the step halved to {step_s:.3e} s"
            ),
            IntegrationFailure::EventNotLocated { t_s, min_step_s } => {
                write!(f, "a contact closing could not be located at t = {t_s:.6} s, even in a step of {min_step_s:.1e} s")
            }
            IntegrationFailure::TooManyEvents { t_s, limit } => {
                write!(f, "more than {limit} contact closings in one grid interval at t = {t_s:.6} s (chattering)")
            }
            IntegrationFailure::TooManySubsteps { t_s, limit } => {
                write!(f, "more than {limit} substeps in one grid interval at t = {t_s:.6} s")
            }
        }
    }
}

/// Errors of the nonlinear drivers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// An option or input is unusable.
    #[error("nonlinear dynamics: {0}")]
    InvalidInput(String),
    /// The integration of a harmonic run failed.
    #[error("nonlinear dynamics at {f_hz} Hz: {failure}")]
    Integration {
        /// Frequency of the run \[Hz\].
        f_hz: f64,
        /// What failed.
        failure: IntegrationFailure,
    },
    /// The integration of a run under a sampled seat acceleration failed.
    #[error("nonlinear dynamics under the sampled input: {failure}")]
    SampledIntegration {
        /// What failed.
        failure: IntegrationFailure,
    },
    /// A run produced NaN or an infinity.
    #[error("nonlinear dynamics{}: non-finite result ({detail})", .f_hz.map_or(String::new(), |f| format!(" at {f} Hz")))]
    NonFinite {
        /// Frequency of a harmonic run \[Hz\] (`None`: sampled input).
        f_hz: Option<f64>,
        /// Which quantity and its value.
        detail: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The messages are those the integrator gave when the type lived there,
    /// with the limits now read from the failure itself.
    #[test]
    fn failure_messages_carry_their_limits() {
        let cases = [
            (
                IntegrationFailure::NewtonFailed { t_s: 1.5, step_s: 5e-11 },
                "Newton iteration of the SDIRK2 stage did not converge at t = 1.500000 s, even with the step halved to 5.000e-11 s",
            ),
            (
                IntegrationFailure::EventNotLocated { t_s: 0.25, min_step_s: 1e-10 },
                "a contact closing could not be located at t = 0.250000 s, even in a step of 1.0e-10 s",
            ),
            (
                IntegrationFailure::TooManyEvents { t_s: 2.0, limit: 10_000 },
                "more than 10000 contact closings in one grid interval at t = 2.000000 s (chattering)",
            ),
            (
                IntegrationFailure::TooManySubsteps { t_s: 3.0, limit: 100_000 },
                "more than 100000 substeps in one grid interval at t = 3.000000 s",
            ),
        ];
        for (failure, message) in cases {
            assert_eq!(failure.to_string(), message);
        }
        let wrapped = DynamicsError::Integration {
            f_hz: 4.25,
            failure: IntegrationFailure::TooManyEvents { t_s: 2.0, limit: 7 },
        };
        assert_eq!(
            wrapped.to_string(),
            "nonlinear dynamics at 4.25 Hz: more than 7 contact closings in one grid interval at t = 2.000000 s (chattering)"
        );
    }

    /// The error module is the bottom of `contact`: it imports no sibling
    /// module, and the old path `contact::integrator::IntegrationFailure`
    /// names the same type.
    #[test]
    fn error_module_depends_on_no_other_contact_module() {
        let source = include_str!("dynamics_error.rs");
        for line in source.lines() {
            let line = line.trim_start();
            assert!(
                line == "use super::*;"
                    || !(line.starts_with("use super::") || line.starts_with("use crate::contact")),
                "{line}"
            );
        }
        let same: crate::contact::integrator::IntegrationFailure =
            IntegrationFailure::TooManySubsteps { t_s: 0.0, limit: 1 };
        assert!(matches!(same, IntegrationFailure::TooManySubsteps { .. }));
    }
}
