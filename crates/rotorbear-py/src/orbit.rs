//! Periodic orbits from Python (issue 33): `orbit` (one orbit as the JSON of `rotorbear orbit
//! --json`) and `continue_` (a branch as the columns of `branch.csv`, plus why it stopped).

use super::{run_interruptible, to_py, Case, CaseError, NamedTable};
use numpy::PyArray1;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyList;
use rotorbear::orbit::summary::{self, RotorOrbitError, RotorSettings};
use rotorbear::tables::Column;
use std::sync::atomic::AtomicU64;

pyo3::create_exception!(
    rotorbear,
    OrbitError,
    PyRuntimeError,
    "A periodic orbit or branch could not be computed: Newton did not converge, the monodromy \
     became non-finite, or the branch folded back or filled up. The message names the parameter \
     value and what was tried. Attribute (set by `continue_`): branch, the points computed \
     before it stopped (a DataFrame)."
);

/// The Python exception of an orbit failure: a refusal (no forcing period, a bad case) is a
/// `CaseError`, anything else an `OrbitError`.
fn orbit_py(e: RotorOrbitError) -> PyErr {
    match e {
        RotorOrbitError::Refused(rotorbear::orbit::FamilyError::Model(e)) => to_py(e),
        RotorOrbitError::Refused(refusal) => {
            let message = refusal.to_string();
            Python::attach(|py| {
                let err = CaseError::new_err(message.clone());
                let value = err.value(py);
                let _ = value.setattr("key", py.None());
                let _ = value.setattr("value", py.None());
                let _ = value.setattr("rule", message);
                err
            })
        }
        other => OrbitError::new_err(other.to_string()),
    }
}

fn settings(periods: u32, steps: u64, settle: u32, max_points: usize) -> PyResult<RotorSettings> {
    if periods == 0 {
        return Err(super::case_error("periods", 0, "must be at least 1"));
    }
    if steps < 8 {
        return Err(super::case_error("steps", steps, "must be at least 8"));
    }
    if max_points < 2 {
        return Err(super::case_error(
            "max_points",
            max_points,
            "must be at least 2",
        ));
    }
    Ok(RotorSettings {
        steps_per_passage: steps,
        periods,
        settle_periods: settle,
        max_points,
        ..RotorSettings::default()
    })
}

/// The periodic orbit of `case` as the JSON object `rotorbear orbit --json` prints.
#[pyfunction]
#[pyo3(signature = (case, periods, steps, settle))]
pub fn orbit(
    py: Python<'_>,
    case: &Case,
    periods: u32,
    steps: u64,
    settle: u32,
) -> PyResult<String> {
    let s = settings(periods, steps, settle, 2)?;
    let case = case.inner.clone();
    case.validate().map_err(to_py)?;
    let counter = AtomicU64::new(0);
    let result = run_interruptible(py, None, &counter, 0, || {
        Ok(summary::rotor_orbit(&case, &s))
    })?;
    let o = result.map_err(orbit_py)?;
    Ok(summary::orbit_json(&o).to_string())
}

/// The branch of `case`'s orbit over `key` from `start` to `end`: the columns of `branch.csv`
/// and, when it stopped short, the message (with the points kept).
#[pyfunction]
#[pyo3(signature = (case, key, start, end, periods, steps, settle, max_points))]
#[allow(clippy::too_many_arguments)] // mirrors the CLI's flags one to one
pub fn continue_(
    py: Python<'_>,
    case: &Case,
    key: String,
    start: f64,
    end: f64,
    periods: u32,
    steps: u64,
    settle: u32,
    max_points: usize,
) -> PyResult<(NamedTable, Option<String>)> {
    let s = settings(periods, steps, settle, max_points)?;
    if !(start.is_finite() && end.is_finite()) || start == end {
        return Err(super::case_error(
            "start, end",
            format!("{start}, {end}"),
            "must be finite and different",
        ));
    }
    let case = case.inner.clone();
    case.validate().map_err(to_py)?;
    let counter = AtomicU64::new(0);
    let result = run_interruptible(py, None, &counter, 0, || {
        Ok(summary::rotor_branch(&case, &key, (start, end), &s))
    })?;
    let mut branch = result.map_err(orbit_py)?;
    let error = branch.error.take().map(|e| e.to_string());
    let table = summary::branch_table(&branch);
    let mut cols = Vec::new();
    for ((name, _), column) in table.schema.columns.iter().zip(table.columns) {
        let obj: Py<PyAny> = match column {
            Column::Int(v) => PyArray1::from_vec(py, v).into_any().unbind(),
            Column::Float(v) => PyArray1::from_vec(py, v).into_any().unbind(),
            Column::Text(v) => PyList::new(py, v)?.into_any().unbind(),
        };
        cols.push((name.clone(), obj));
    }
    Ok(((table.schema.name.to_string(), cols), error))
}
