//! The Python module `rapier_rail._rapier_rail`: the command line's JSON results, the
//! half-space pressure grids and whole simulations, for the pure-Python API in
//! `rapier_rail/__init__.py` (which builds the arguments and the result objects).

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyList;

use rapier_rail::app::cli::{output_of, pressure_grids_of};
use rapier_rail::app::scenario::{Progress, Scenario, ScenarioError};

/// What `rapier-rail ARGV…` prints (JSON with `--json`), computed without a process and
/// without the GIL; a bad argument or input raises ValueError with the command line's message.
#[pyfunction]
fn cli_output(py: Python<'_>, argv: Vec<String>) -> PyResult<String> {
    py.allow_threads(|| {
        let mut full = vec!["rapier-rail".to_string()];
        full.extend(argv);
        output_of(full).map_err(|e| e.to_string())
    })
    .map_err(PyValueError::new_err)
}

/// The pressure grids of `rapier-rail pressure ARGV…`: per wheel (left, right) a list of
/// patches, each `(x_m, y_m, pressure_pa)` with `pressure_pa[ix, iy]`.
#[pyfunction]
fn pressure_grids(py: Python<'_>, argv: Vec<String>) -> PyResult<Py<PyList>> {
    let grids = py
        .allow_threads(|| {
            let mut full = vec!["rapier-rail".to_string(), "pressure".to_string()];
            full.extend(argv);
            pressure_grids_of(full).map_err(|e| e.to_string())
        })
        .map_err(PyValueError::new_err)?;
    let wheels = PyList::empty(py);
    for wheel in grids {
        let patches = PyList::empty(py);
        for g in wheel {
            let (nx, ny) = (g.x_m.len(), g.y_m.len());
            let p = Array2::from_shape_vec((nx, ny), g.pressure_pa)
                .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
            let x = PyArray1::from_vec(py, g.x_m);
            let y = PyArray1::from_vec(py, g.y_m);
            patches.append((x, y, p.into_pyarray(py)))?;
        }
        wheels.append(patches)?;
    }
    Ok(wheels.unbind())
}

/// A unique scratch directory for a run without `out_dir`.
fn scratch_dir() -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static N: AtomicU64 = AtomicU64::new(0);
    std::env::temp_dir().join(format!(
        "rapier-rail-py-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ))
}

/// A scenario error as Python's: a simulation's (a `SimError`) as RuntimeError, the rest
/// (bad input) as ValueError.
fn py_error(e: ScenarioError) -> PyErr {
    match e {
        ScenarioError::Sim { .. } => PyRuntimeError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// One column of `wheels.csv`: real numbers (NaN where a cell is empty: a patch the wheel
/// does not have), counts, or text (names, sides, rails).
enum Column {
    Numbers(Vec<f64>),
    Counts(Vec<i64>),
    Text(Vec<String>),
}

/// What a `wheels.csv` column holds, by its name (the file's documented layout): the names,
/// the side and each patch's rail are text, `n_patches` a count, every other column a number.
fn column_kind(name: &str) -> Column {
    if matches!(name, "wheel" | "wheelset" | "side") || name.ends_with("_rail") {
        Column::Text(Vec::new())
    } else if name == "n_patches" {
        Column::Counts(Vec::new())
    } else {
        Column::Numbers(Vec::new())
    }
}

impl Column {
    /// Appends one cell; a number or count that does not parse is an error naming its row.
    fn push(&mut self, cell: &str, name: &str, row: usize) -> Result<(), String> {
        let bad = || format!("wheels.csv row {row}, column {name}: not a number: {cell:?}");
        match self {
            Column::Text(v) => v.push(cell.to_string()),
            Column::Numbers(v) if cell.is_empty() => v.push(f64::NAN),
            Column::Numbers(v) => v.push(cell.parse().map_err(|_| bad())?),
            Column::Counts(v) => v.push(cell.parse().map_err(|_| bad())?),
        }
        Ok(())
    }
}

/// The columns of `wheels.csv`, read without the GIL (a long run's file is tens of MB).
fn read_columns(file: &Path) -> Result<Vec<(String, Column)>, String> {
    let mut r = csv::Reader::from_path(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let names: Vec<String> = r
        .headers()
        .map_err(|e| e.to_string())?
        .iter()
        .map(str::to_string)
        .collect();
    let mut cols: Vec<Column> = names.iter().map(|n| column_kind(n)).collect();
    for (i, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| e.to_string())?;
        for ((c, v), name) in cols.iter_mut().zip(rec.iter()).zip(&names) {
            c.push(v, name, i + 2)?;
        }
    }
    Ok(names.into_iter().zip(cols).collect())
}

/// The columns as Python objects: numbers as float64 arrays, counts as int64 arrays, text as
/// lists of str.
fn to_python(py: Python<'_>, cols: Vec<(String, Column)>) -> PyResult<Vec<(String, PyObject)>> {
    cols.into_iter()
        .map(|(name, col)| {
            let obj: PyObject = match col {
                Column::Numbers(v) => PyArray1::from_vec(py, v).into_any().unbind(),
                Column::Counts(v) => PyArray1::from_vec(py, v).into_any().unbind(),
                Column::Text(v) => PyList::new(py, v)?.into_any().unbind(),
            };
            Ok((name, obj))
        })
        .collect()
}

/// Runs a scenario file (the GIL released while it runs; `progress(distance_m,
/// realtime_factor)` called every few hundred steps with the GIL taken back); returns the
/// summary.json text and the wheels.csv columns. Results stay in `out_dir` if given.
#[pyfunction]
#[pyo3(signature = (scenario_path, speed_kmh=None, out_dir=None, progress=None))]
fn simulate(
    py: Python<'_>,
    scenario_path: PathBuf,
    speed_kmh: Option<f64>,
    out_dir: Option<PathBuf>,
    progress: Option<PyObject>,
) -> PyResult<(String, Vec<(String, PyObject)>)> {
    let mut sc = Scenario::from_file(&scenario_path).map_err(py_error)?;
    if let Some(v) = speed_kmh {
        sc = sc.with_speed_kmh(v).map_err(py_error)?;
    }
    let keep = out_dir.is_some();
    let dir = out_dir.unwrap_or_else(scratch_dir);
    let failed: Mutex<Option<PyErr>> = Mutex::new(None);
    let ran = py.allow_threads(|| {
        let ran = sc.run(&dir, |p: Progress| {
            if let Some(cb) = &progress {
                Python::with_gil(|py| {
                    if let Err(e) = cb.call1(py, (p.distance_m, p.realtime_factor)) {
                        if let Ok(mut f) = failed.lock() {
                            f.get_or_insert(e);
                        }
                    }
                });
            }
        });
        let read = || -> Result<(String, Vec<(String, Column)>), String> {
            let summary = std::fs::read_to_string(dir.join("summary.json"))
                .map_err(|e| format!("summary.json: {e}"))?;
            Ok((summary, read_columns(&dir.join("wheels.csv"))?))
        };
        let out = ran.map(|_| read());
        if !keep {
            let _ = std::fs::remove_dir_all(&dir);
        }
        out
    });
    if let Some(e) = failed.lock().ok().and_then(|mut f| f.take()) {
        return Err(e);
    }
    let (summary, cols) = ran.map_err(py_error)?.map_err(PyRuntimeError::new_err)?;
    Ok((summary, to_python(py, cols)?))
}

/// The library's version.
#[pyfunction]
fn version() -> &'static str {
    rapier_rail::VERSION
}

/// The compiled part of `rapier_rail`.
#[pymodule]
fn _rapier_rail(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(cli_output, m)?)?;
    m.add_function(wrap_pyfunction!(pressure_grids, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    Ok(())
}
