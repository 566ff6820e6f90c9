//! The library's errors as the Python exceptions of `cushion._errors`
//! (`InputError`, `SolverError`, `SearchError`, `ComfortError`, all
//! `CushionError`s), with the library's messages unchanged.

use cushion::io::InputError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The exception `class` of `cushion._errors` with `message`; `attrs` are
/// set on it as attributes (`file`, `field`, `value`).
pub(crate) fn raise_with(
    py: Python<'_>,
    class: &str,
    message: &str,
    attrs: &[(&str, Py<PyAny>)],
) -> PyErr {
    let made = (|| -> PyResult<PyErr> {
        let cls = py.import("cushion._errors")?.getattr(class)?;
        let kwargs = PyDict::new(py);
        for (k, v) in attrs {
            kwargs.set_item(*k, v)?;
        }
        let exc = cls.call((message,), Some(&kwargs))?;
        Ok(PyErr::from_value(exc))
    })();
    made.unwrap_or_else(|e| e)
}

/// The exception `class` of `cushion._errors` with `message`.
pub(crate) fn raise(py: Python<'_>, class: &str, message: &str) -> PyErr {
    raise_with(py, class, message, &[])
}

/// `cushion.InputError` for a library input error: its message, and the
/// file, field and value it names as attributes (None where it names none).
pub(crate) fn input_error(py: Python<'_>, e: &InputError) -> PyErr {
    let value = match e {
        InputError::Value { value, .. } => value.into_pyobject(py).map(|v| v.into_any().unbind()),
        _ => Ok(py.None()),
    };
    let value = value.unwrap_or_else(|_| py.None());
    let field = match e.field() {
        Some(f) => f.into_pyobject(py).map(|v| v.into_any().unbind()).ok(),
        None => None,
    }
    .unwrap_or_else(|| py.None());
    let file = e
        .file()
        .into_pyobject(py)
        .map(|v| v.into_any().unbind())
        .unwrap_or_else(|_| py.None());
    raise_with(
        py,
        "InputError",
        &e.to_string(),
        &[("file", file), ("field", field), ("value", value)],
    )
}

/// `cushion.ComfortError` for a comfort error.
pub(crate) fn comfort_error(py: Python<'_>, e: &cushion::comfort::ComfortError) -> PyErr {
    raise(py, "ComfortError", &e.to_string())
}

/// An error raised away from the interpreter (on a worker thread, with the
/// lock released), turned into its Python exception afterwards.
#[derive(Debug)]
pub(crate) enum Failure {
    /// Bad input.
    Input(InputError),
    /// A solve failed (the message names the design).
    Solver(String),
    /// The search was refused or failed.
    Search(String),
    /// An exception raised by Python code the search called (a progress callback).
    Python(PyErr),
}

impl Failure {
    /// The Python exception.
    pub(crate) fn into_py(self, py: Python<'_>) -> PyErr {
        match self {
            Failure::Input(e) => input_error(py, &e),
            Failure::Solver(m) => raise(py, "SolverError", &m),
            Failure::Search(m) => raise(py, "SearchError", &m),
            Failure::Python(e) => e,
        }
    }
}

impl From<InputError> for Failure {
    fn from(e: InputError) -> Failure {
        Failure::Input(e)
    }
}

impl From<cushion::search::SearchError> for Failure {
    fn from(e: cushion::search::SearchError) -> Failure {
        Failure::Search(e.to_string())
    }
}
