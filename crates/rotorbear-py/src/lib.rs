//! `rotorbear._core`: the native half of the `rotorbear` Python package.
//!
//! The Python layer (`python/rotorbear/__init__.py`) wraps these functions into the public API
//! (`Run`, `SweepTables`, pandas frames, tqdm progress). Everything long runs on a worker
//! thread without the GIL while the calling thread polls for Ctrl-C and reports progress
//! (`run_interruptible`).

use numpy::PyArray1;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use rotorbear::case::Case as LibCase;
use rotorbear::simulate::{self as lib_simulate, Observer, Observers, Recorder, Sample};
use rotorbear::sweep::{memory, Axis, Follow, Grid, PointOptions, SweepSpec};
use rotorbear::tables::Column;
use rotorbear::timeseries::TimeseriesMemory;
use rotorbear::{interrupt, Error};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Condvar, Mutex};
use std::time::{Duration, Instant};

mod orbit;

pyo3::create_exception!(
    rotorbear,
    CaseError,
    PyValueError,
    "A case key or value breaks a rule (the same rules and messages as the CLI). \
     Attributes: key (dotted case key or option name, or None), value (the offending value as \
     text, or None), rule (what the value must satisfy)."
);
pyo3::create_exception!(
    rotorbear,
    SimulationError,
    PyRuntimeError,
    "A run failed: it diverged, a contact left the law's range, or the step controller gave up. \
     Attribute: time (simulated time of the failure in s, or None)."
);

/// The Python exception for a library error.
fn to_py(e: Error) -> PyErr {
    let message = e.to_string();
    Python::attach(|py| {
        let (err, attrs): (PyErr, Vec<(&str, Option<String>)>) = match e {
            Error::InvalidCase { field, value, rule } => (
                CaseError::new_err(message),
                vec![
                    ("key", Some(field)),
                    ("value", Some(value)),
                    ("rule", Some(rule)),
                ],
            ),
            Error::UnknownKey { key, hint } => (
                CaseError::new_err(message),
                vec![
                    ("key", Some(key)),
                    ("value", None),
                    (
                        "rule",
                        Some(format!("must be a key of the case schema{hint}")),
                    ),
                ],
            ),
            Error::UnknownBuiltin { name, known } => (
                CaseError::new_err(message),
                vec![
                    ("key", Some("case".into())),
                    ("value", Some(name)),
                    ("rule", Some(format!("must be a built-in case ({known})"))),
                ],
            ),
            Error::CaseFormat {
                source_name,
                message: m,
            } => (
                CaseError::new_err(message),
                vec![
                    ("key", None),
                    ("value", Some(source_name)),
                    ("rule", Some(m)),
                ],
            ),
            Error::ContactOutOfRange { time, .. }
            | Error::Diverged { time }
            | Error::StepSizeUnderflow { time, .. } => {
                let err = SimulationError::new_err(message);
                let _ = err.value(py).setattr("time", time);
                return err;
            }
            Error::Io { .. } => return PyOSError::new_err(message),
            Error::Interrupted => {
                return pyo3::exceptions::PyKeyboardInterrupt::new_err("rotorbear: interrupted")
            }
            _ => {
                let err = SimulationError::new_err(message);
                let _ = err.value(py).setattr("time", py.None());
                return err;
            }
        };
        for (name, v) in attrs {
            let _ = err.value(py).setattr(name, v);
        }
        err
    })
}

/// An error of a library call that names its arguments by the CLI's flags (`--param`,
/// `--target`, …) with each flag of `names` replaced by the Python argument it stands for.
fn python_names(e: Error, names: &[(&str, &str)]) -> Error {
    match e {
        Error::InvalidCase { field, value, rule } => {
            let field = names
                .iter()
                .find(|(flag, _)| *flag == field)
                .map_or(field, |(_, arg)| arg.to_string());
            Error::InvalidCase { field, value, rule }
        }
        e => e,
    }
}

/// The Python arguments of `sweep` for the CLI's flags in the library's errors.
const SWEEP_ARGUMENTS: &[(&str, &str)] = &[("--param", "params")];

/// The Python arguments of `calibrate` for the CLI's flags in the library's errors.
const CALIBRATE_ARGUMENTS: &[(&str, &str)] = &[
    ("--param", "parameter"),
    ("--mass-range", "mass_range"),
    ("--target", "target_mass"),
    ("calibrate", "bracket"),
];

/// A `CaseError` raised by this crate itself (an argument of a Python function).
fn case_error(key: &str, value: impl std::fmt::Display, rule: &str) -> PyErr {
    to_py(Error::invalid(key, value, rule))
}

/// How often the calling thread of [`run_interruptible`] looks for Ctrl-C.
const POLL: Duration = Duration::from_millis(20);

/// Runs `work` on a worker thread without the GIL. Every [`POLL`] the calling thread takes
/// the GIL to run Python's signal handlers (Ctrl-C raises `KeyboardInterrupt` here, and the
/// library is asked to stop: the worker returns within one sample, or one pass of an
/// analysis loop), and every 100 ms it calls `progress(done, total)` with `done` read from
/// `counter`.
fn run_interruptible<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    counter: &AtomicU64,
    total: u64,
    work: impl FnOnce() -> rotorbear::Result<T> + Send,
) -> PyResult<T> {
    let slot: (Mutex<Option<rotorbear::Result<T>>>, Condvar) = (Mutex::new(None), Condvar::new());
    let mut python_error: Option<PyErr> = None;
    let result = std::thread::scope(|scope| {
        let slot = &slot;
        scope.spawn(move || {
            // A panic in the library must not leave the caller waiting forever.
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(work))
                .unwrap_or_else(|_| Err(Error::Panicked));
            *slot.0.lock().unwrap_or_else(|p| p.into_inner()) = Some(r);
            slot.1.notify_all();
        });
        let mut reported = Instant::now();
        loop {
            let finished = py.detach(|| {
                let guard = slot.0.lock().unwrap_or_else(|p| p.into_inner());
                let (mut guard, _) = slot
                    .1
                    .wait_timeout_while(guard, POLL, |r| r.is_none())
                    .unwrap_or_else(|p| p.into_inner());
                guard.take()
            });
            if let Some(r) = finished {
                break r;
            }
            if python_error.is_some() {
                continue; // stop requested: wait for the worker
            }
            let step = py.check_signals().and_then(|()| match progress {
                Some(cb) if reported.elapsed() >= Duration::from_millis(100) => {
                    reported = Instant::now();
                    cb.call1((counter.load(Ordering::Relaxed).min(total), total))
                        .map(drop)
                }
                _ => Ok(()),
            });
            if let Err(e) = step {
                interrupt::request();
                python_error = Some(e);
            }
        }
    });
    if let Some(e) = python_error {
        interrupt::clear();
        return Err(e);
    }
    result.map_err(to_py)
}

/// A rotorbear case: the bearing, rotor, contact law, solver and analysis settings.
///
/// Build one with `Case.builtin("paper-6804")`, `Case.from_toml(path)` or
/// `Case.from_toml_text(text)`; change keys with `case.set("rotor.mass", 1.5)` (in place) or
/// `case.with_(**{"rotor.mass": 1.5})` (a new case). Values are SI units, speed in rpm.
#[pyclass(module = "rotorbear", name = "Case")]
#[derive(Clone)]
struct Case {
    inner: LibCase,
}

/// The TOML text of a Python value given for `key`.
fn toml_text(key: &str, value: &Bound<'_, PyAny>) -> PyResult<String> {
    let number = |v: f64| -> String {
        if v.is_nan() {
            "nan".into()
        } else if v.is_infinite() {
            if v > 0.0 { "inf" } else { "-inf" }.into()
        } else {
            format!("{v:?}")
        }
    };
    if value.is_instance_of::<PyBool>() {
        return Ok(value.extract::<bool>()?.to_string());
    }
    if value.is_instance_of::<PyInt>() || value.hasattr("__index__")? {
        if let Ok(i) = value.extract::<i64>() {
            return Ok(i.to_string());
        }
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(number(value.extract::<f64>()?));
    }
    if value.is_instance_of::<PyString>() {
        // a TOML string (JSON's escapes are TOML's): "1.2" stays text, and a number key
        // refuses it as the CLI refuses `--set rotor.mass='"1.2"'`
        let text = value.extract::<String>()?;
        return Ok(serde_json::to_string(&text).expect("a string serialises"));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items: Vec<String> = value
            .try_iter()?
            .map(|item| toml_text(key, &item?))
            .collect::<PyResult<_>>()?;
        return Ok(format!("[{}]", items.join(", ")));
    }
    if let Ok(v) = value.extract::<f64>() {
        return Ok(number(v)); // NumPy floats and anything with __float__
    }
    Err(case_error(
        key,
        value.repr()?,
        "expected a number, a bool, a string or a list",
    ))
}

fn json_to_py(py: Python<'_>, text: &str) -> PyResult<Py<PyAny>> {
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}

impl Case {
    fn json(&self) -> serde_json::Value {
        serde_json::to_value(&self.inner).expect("a case serialises")
    }

    fn apply(&self, items: &[(String, Bound<'_, PyAny>)]) -> PyResult<LibCase> {
        let mut c = self.inner.clone();
        for (k, v) in items {
            c.set(k, &toml_text(k, v)?).map_err(to_py)?;
        }
        c.validate().map_err(to_py)?;
        Ok(c)
    }
}

#[pymethods]
impl Case {
    /// The built-in case `name` (`paper-6804`: the source paper's 6804 hybrid bearing).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Case> {
        let inner = LibCase::builtin(name).map_err(to_py)?;
        inner.validate().map_err(to_py)?;
        Ok(Case { inner })
    }

    /// The case in the TOML file at `path` (str or os.PathLike), validated.
    #[staticmethod]
    fn from_toml(path: std::path::PathBuf) -> PyResult<Case> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|source| {
            to_py(Error::Io {
                path: name.clone(),
                source,
            })
        })?;
        let inner = LibCase::from_toml(&text, &name).map_err(to_py)?;
        inner.validate().map_err(to_py)?;
        Ok(Case { inner })
    }

    /// The case given as TOML text, validated.
    #[staticmethod]
    fn from_toml_text(text: &str) -> PyResult<Case> {
        let inner = LibCase::from_toml(text, "TOML text").map_err(to_py)?;
        inner.validate().map_err(to_py)?;
        Ok(Case { inner })
    }

    /// Sets `key` (dotted, e.g. `rotor.mass`) to `value` in place and validates the case; on
    /// error the case is unchanged. Use `with_` to change keys that must move together.
    fn set(&mut self, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        self.inner = self.apply(&[(key.to_string(), value.clone())])?;
        Ok(())
    }

    /// A copy with the keys set (`case.with_(**{"rotor.mass": 1.5, "speed.rpm": 5000})`),
    /// validated once all are applied, as the CLI's repeated `--set` are.
    #[pyo3(signature = (**overrides))]
    fn with_(&self, overrides: Option<&Bound<'_, PyDict>>) -> PyResult<Case> {
        let items: Vec<(String, Bound<'_, PyAny>)> = match overrides {
            Some(d) => d
                .iter()
                .map(|(k, v)| Ok((k.extract::<String>()?, v)))
                .collect::<PyResult<_>>()?,
            None => Vec::new(),
        };
        Ok(Case {
            inner: self.apply(&items)?,
        })
    }

    /// Every dotted key of the case, in schema order.
    fn keys(&self) -> Vec<String> {
        rotorbear::case::dotted_keys(
            &self.json(),
            &|v| v.as_object().map(|m| m.iter().collect()),
            &|_| true,
        )
    }

    /// The dotted keys whose values are numbers (the keys a sweep can vary).
    fn numeric_keys(&self) -> Vec<String> {
        self.inner.numeric_keys()
    }

    /// The case as nested dicts (the same structure as the TOML file and summary.json's `case`).
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        json_to_py(py, &self.json().to_string())
    }

    /// The case as TOML text (every key, defaults resolved).
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// The value of a dotted key: `case["rotor.mass"]`.
    fn __getitem__(&self, py: Python<'_>, key: &str) -> PyResult<Py<PyAny>> {
        let root = self.json();
        let mut node = &root;
        for part in key.split('.') {
            match node.get(part) {
                Some(n) => node = n,
                None => {
                    // the library's message lists the keys at that level
                    let mut probe = self.inner.clone();
                    let e = probe.set(key, "0").err().unwrap_or(Error::UnknownKey {
                        key: key.to_string(),
                        hint: String::new(),
                    });
                    return Err(pyo3::exceptions::PyKeyError::new_err(e.to_string()));
                }
            }
        }
        json_to_py(py, &node.to_string())
    }

    /// The case's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    fn __eq__(&self, other: &Case) -> bool {
        self.json() == other.json()
    }

    fn __copy__(&self) -> Case {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Case {
        self.clone()
    }

    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<(Py<PyAny>, (String,))> {
        let from_text = slf.get_type().getattr("from_toml_text")?.unbind();
        Ok((from_text, (slf.borrow().inner.to_toml(),)))
    }

    fn __repr__(&self) -> String {
        let c = &self.inner;
        format!(
            "Case({:?}: M = {} kg, {} rpm, {:?} law, {} s at dt = {:e} s)",
            c.name, c.rotor.mass, c.speed.rpm, c.contact.law, c.simulation.duration, c.solver.dt
        )
    }
}

/// Publishes the sample count for the progress bar (every 1024 samples: no cost per step).
struct Count<'a>(&'a AtomicU64);

impl Observer for Count<'_> {
    fn observe(&mut self, s: &Sample<'_>) -> rotorbear::Result<()> {
        if s.index & 1023 == 0 {
            self.0.store(s.index, Ordering::Relaxed);
        }
        Ok(())
    }
}

/// The analysis files of a run: analysis.json's text, poincare.csv's and spectrum.csv's.
type AnalysisTexts = (String, String, String);

/// Runs `case`. Returns (columns dict or None, summary JSON, (analysis JSON, poincare CSV,
/// spectrum CSV) or None). `progress(done, total)` counts the samples integrated; during the
/// analysis that follows it is called with `done == total` (Ctrl-C stops either).
#[pyfunction]
#[pyo3(signature = (case, decimate, record, analysis, progress=None))]
fn simulate<'py>(
    py: Python<'py>,
    case: &Case,
    decimate: u64,
    record: bool,
    analysis: bool,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Option<Bound<'py, PyDict>>, String, Option<AnalysisTexts>)> {
    if decimate == 0 {
        return Err(case_error("decimate", decimate, "must be ≥ 1"));
    }
    let case = case.inner.clone();
    let dt = case.solver.dt;
    let total = (case.simulation.duration / dt).round() as u64;
    let counter = AtomicU64::new(0);
    let capacity = if record {
        (total / decimate + 1) as usize
    } else {
        0
    };
    let work = || {
        let started = Instant::now();
        let mut columns = TimeseriesMemory::new(decimate, case.speed_ramp(), capacity);
        let mut recorder = Recorder::new(
            if analysis {
                rotorbear::analysis::window_start(&case)
            } else {
                f64::INFINITY
            },
            1,
        );
        let mut count = Count(&counter);
        let mut observers: Vec<&mut dyn Observer> = vec![&mut recorder, &mut count];
        if record {
            observers.push(&mut columns);
        }
        let report = lib_simulate::run(&case, &mut Observers(observers))?;
        // the integration is done: `done == total` from here on marks the analysis
        counter.store(total, Ordering::Relaxed);
        let wall = started.elapsed().as_secs_f64();
        let summary = lib_simulate::Summary::new(&case, &report, wall).to_json();
        let analysis = if analysis {
            let a = match rotorbear::analysis::analyze(&case, &recorder.samples) {
                Ok(a) => a,
                Err(e) => {
                    // a long run's window is hundreds of MB: handing its pages back takes a
                    // loaded machine a noticeable time, which Ctrl-C should not wait for
                    let samples = std::mem::take(&mut recorder.samples);
                    std::thread::spawn(move || drop((samples, columns)));
                    return Err(e);
                }
            };
            let mut poincare = Vec::new();
            rotorbear::analysis::write_poincare_csv(&mut poincare, &a, "poincare.csv")?;
            let mut spectrum = Vec::new();
            rotorbear::analysis::write_spectrum_csv(&mut spectrum, &a, "spectrum.csv")?;
            let utf8 = |b: Vec<u8>| String::from_utf8(b).expect("the CSV writers write UTF-8");
            Some((
                serde_json::to_string(&a).expect("an analysis serialises"),
                utf8(poincare),
                utf8(spectrum),
            ))
        } else {
            None
        };
        Ok((columns, summary, analysis))
    };
    let (columns, summary, analysis) = run_interruptible(py, progress, &counter, total, work)?;
    let arrays = if record {
        let d = PyDict::new(py);
        let speed = columns.has_speed();
        let c = columns.columns;
        // from_vec hands the buffers to NumPy: no copy.
        d.set_item("t", PyArray1::from_vec(py, c.t))?;
        d.set_item("x", PyArray1::from_vec(py, c.x))?;
        d.set_item("vx", PyArray1::from_vec(py, c.vx))?;
        d.set_item("y", PyArray1::from_vec(py, c.y))?;
        d.set_item("vy", PyArray1::from_vec(py, c.vy))?;
        d.set_item(
            "elastoplastic_balls",
            PyArray1::from_vec(py, c.elastoplastic_balls),
        )?;
        if speed {
            d.set_item("shaft_speed_rpm", PyArray1::from_vec(py, c.shaft_speed_rpm))?;
        }
        Some(d)
    } else {
        None
    };
    Ok((arrays, summary, analysis))
}

/// A table for Python: its name and its (column name, NumPy array or list of str) pairs.
type NamedTable = (String, Vec<(String, Py<PyAny>)>);

/// Runs a sweep. `params`: (key, values) outermost first. Returns [(table name, [(column
/// name, array or list of str)])] for points, peaks, poincare, spectra, timing.
#[pyfunction]
#[pyo3(signature = (case, params, follow, threads, spectrum_fmax, spectrum_bins, max_peaks, max_poincare, progress=None))]
#[allow(clippy::too_many_arguments)]
fn sweep<'py>(
    py: Python<'py>,
    case: &Case,
    params: Vec<(String, Vec<f64>)>,
    follow: &str,
    threads: Option<usize>,
    spectrum_fmax: f64,
    spectrum_bins: usize,
    max_peaks: usize,
    max_poincare: usize,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<Vec<NamedTable>> {
    let case = case.inner.clone();
    let follow = match follow {
        "none" => Follow::None,
        "up" => Follow::Up,
        "down" => Follow::Down,
        "both" => Follow::Both,
        other => {
            return Err(case_error(
                "follow",
                other,
                "must be None, \"up\", \"down\" or \"both\"",
            ))
        }
    };
    if threads == Some(0) {
        return Err(case_error(
            "threads",
            0,
            "must be ≥ 1 (or None for every core)",
        ));
    }
    if spectrum_fmax.is_nan() || spectrum_fmax <= 0.0 {
        return Err(case_error("spectrum_fmax", spectrum_fmax, "must be > 0 Hz"));
    }
    if spectrum_bins == 0 {
        return Err(case_error("spectrum_bins", spectrum_bins, "must be ≥ 1"));
    }
    if params.is_empty() || params.len() > 2 {
        let keys: Vec<String> = params.iter().map(|(k, _)| format!("{k:?}")).collect();
        return Err(case_error(
            "params",
            format!("{{{}}}", keys.join(", ")),
            "give one or two swept keys, e.g. {\"rotor.mass\": [1.0, 1.1, 1.2]}",
        ));
    }
    let mut axes = Vec::new();
    for (key, values) in &params {
        if values.is_empty() {
            return Err(case_error(key, "[]", "give at least one value to sweep"));
        }
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(case_error(key, v, "the swept values must be finite"));
        }
        // Axis::parse checks the key and the values as `--param KEY=V1,V2,…` does; `{:?}`
        // prints each value so that it parses back to the same float.
        let text: Vec<String> = values.iter().map(|v| format!("{v:?}")).collect();
        axes.push(
            Axis::parse(&format!("{key}={}", text.join(",")), &case)
                .map_err(|e| to_py(python_names(e, SWEEP_ARGUMENTS)))?,
        );
    }
    let grid = Grid::new(axes, true).map_err(|e| to_py(python_names(e, SWEEP_ARGUMENTS)))?;
    for i in [0, grid.len() - 1] {
        grid.case_at(&case, i).map_err(to_py)?;
    }
    let spec = SweepSpec {
        case,
        grid,
        follow,
        point: PointOptions {
            spectrum_fmax,
            spectrum_bins,
            max_peaks,
            max_poincare,
        },
    };
    let total = spec.tasks();
    let counter = AtomicU64::new(0);
    let work = || {
        let report = |done: u64, _total: u64| counter.store(done, Ordering::Relaxed);
        match threads {
            None => memory::run_in_memory(&spec, &report),
            Some(n) => rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| Error::invalid("threads", n, e.to_string()))?
                .install(|| memory::run_in_memory(&spec, &report)),
        }
    };
    let tables = run_interruptible(py, progress, &counter, total, work)?;
    let mut out = Vec::new();
    for t in tables {
        let mut cols = Vec::new();
        for ((name, _), column) in t.schema.columns.iter().zip(t.columns) {
            let obj: Py<PyAny> = match column {
                Column::Int(v) => PyArray1::from_vec(py, v).into_any().unbind(),
                Column::Float(v) => PyArray1::from_vec(py, v).into_any().unbind(),
                Column::Text(v) => PyList::new(py, v)?.into_any().unbind(),
            };
            cols.push((name.clone(), obj));
        }
        out.push((t.schema.name.to_string(), cols));
    }
    Ok(out)
}

/// Calibrates `parameter` so that elastoplastic contact first appears at `target_mass`.
/// Returns the result as JSON (value, onset_mass, bracket, trials, simulations).
#[pyfunction]
#[pyo3(signature = (case, parameter, target_mass, bracket, mass_range, mass_resolution, resolution))]
#[allow(clippy::too_many_arguments)] // mirrors the CLI's flags one to one
fn calibrate(
    py: Python<'_>,
    case: &Case,
    parameter: String,
    target_mass: f64,
    bracket: (f64, f64),
    mass_range: (f64, f64),
    mass_resolution: f64,
    resolution: f64,
) -> PyResult<String> {
    let case = case.inner.clone();
    let spec = rotorbear::calibrate::OnsetCalibration {
        parameter,
        bracket,
        target_mass,
        mass_range,
        mass_resolution,
        parameter_resolution: resolution,
    };
    let counter = AtomicU64::new(0);
    let r = run_interruptible(py, None, &counter, 0, || {
        rotorbear::calibrate::calibrate_onset(&case, &spec)
            .map_err(|e| python_names(e, CALIBRATE_ARGUMENTS))
    })?;
    Ok(serde_json::to_string(&r).expect("a calibration serialises"))
}

/// Linearised modes of `case` at `positions` cage positions over one ball spacing, as the JSON
/// object `rotorbear modes --json` prints.
#[pyfunction]
#[pyo3(signature = (case, positions))]
fn modes(py: Python<'_>, case: &Case, positions: usize) -> PyResult<String> {
    if positions == 0 {
        return Err(case_error("positions", 0, "must be at least 1"));
    }
    let case = case.inner.clone();
    let counter = AtomicU64::new(0);
    let m = run_interruptible(py, None, &counter, 0, || {
        rotorbear::modes::linear_modes(&case, positions)
    })?;
    Ok(rotorbear::modes::point_json(&m).to_string())
}

/// The native module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Case>()?;
    m.add("CaseError", m.py().get_type::<CaseError>())?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add("OrbitError", m.py().get_type::<orbit::OrbitError>())?;
    m.add_function(wrap_pyfunction!(orbit::orbit, m)?)?;
    m.add_function(wrap_pyfunction!(orbit::continue_, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
