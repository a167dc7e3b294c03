//! The Python module `rapier_rail._rapier_rail`: the library's results as Python objects
//! (`contact`, `pressure`, `conicity`, `climb`, `modes`, `statics` from the library's own
//! argument structs: the command line's defaults and checks, no argv, no JSON text), profiles
//! and whole simulations (their results from the run's memory: `Scenario::run_keeping`), for
//! the pure-Python API in `rapier_rail/__init__.py`.

use std::path::PathBuf;
use std::sync::Mutex;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use rapier_rail::app::cli::{
    climb_output, conicity_output, contact_output, critical_speed_output, modes_output,
    pressure_output_with, speed_scan, statics_output, track_output, Cli, ClimbArgs, Command,
    ContactArgs, Coordinates, CriticalSpeedRequest, ModesRequest, PairArgs, PRESSURE_GRID_M,
};
use rapier_rail::contact::quasi_static::Roll;
use rapier_rail::sim::{SimError, StaticLoad};
use rapier_rail::vehicle::urdf::{rail_elements, with_element_attributes};
use rapier_rail::vehicle::VehicleModel;

pyo3::create_exception!(
    _rapier_rail,
    InputError,
    PyValueError,
    "Bad input: a value out of its range, a file that does not read (the message names the \
     parameter or the file, line and key)."
);
pyo3::create_exception!(
    _rapier_rail,
    SimulationError,
    PyRuntimeError,
    "A run that could not finish (unstable, stopped); `partial` holds what it recorded."
);
pyo3::create_exception!(
    _rapier_rail,
    Derailed,
    SimulationError,
    "A run that derailed; `partial` holds the results up to the derailment, `derailment` its \
     fields."
);

/// The command line's option names in a message, as the Python parameters are named.
fn python_names(message: &str) -> String {
    const NAMES: [(&str, &str); 22] = [
        ("--max-force", "max_force_n"),
        ("--speed-kmh", "speed_kmh"),
        ("--from-kmh", "from_kmh"),
        ("--to-kmh", "to_kmh"),
        ("--conicity-amplitude", "conicity_amplitude_m"),
        ("--conicity", "conicity"),
        ("--zones", "zones=True"),
        ("--load", "load_n"),
        ("--shift", "shift_m"),
        ("--yaw", "yaw_rad"),
        ("--speed", "speed_m_s"),
        ("--pitch-velocity", "pitch_velocity_rad_s"),
        ("--friction", "friction"),
        ("--youngs", "youngs_pa"),
        ("--poisson", "poisson"),
        ("--radius", "radius_m"),
        ("--gauge", "gauge_m"),
        ("--flange-back", "flange_back_m"),
        ("--rail-inclination", "rail_inclination"),
        ("--wheel", "wheel"),
        ("--rail", "rail"),
        ("--blade-width", "blade_width_m"),
    ];
    // longest first: `--rail-inclination` before `--rail`
    let mut sorted = NAMES;
    sorted.sort_by_key(|(cli, _)| std::cmp::Reverse(cli.len()));
    sorted
        .iter()
        .fold(message.to_string(), |m, (cli, py)| m.replace(cli, py))
}

/// The command line's defaults of `contact` (one source: its option definitions).
fn contact_defaults() -> PyResult<ContactArgs> {
    let argv = ["rapier-rail", "contact", "--load", "1"];
    match Cli::try_parse_args(argv).map(|c| c.command) {
        Ok(Some(Command::Contact { args, .. })) => Ok(args),
        _ => Err(PyRuntimeError::new_err(
            "the contact defaults did not parse",
        )),
    }
}

/// The wheelset and rails from the Python parameters (`None`: the command line's default).
#[allow(clippy::too_many_arguments)]
fn pair_of(
    mut pair: PairArgs,
    wheel: Option<String>,
    rail: Option<String>,
    rail_inclination: Option<f64>,
    gauge_m: Option<f64>,
    flange_back_m: Option<f64>,
    radius_m: Option<f64>,
) -> PairArgs {
    pair.wheel = wheel.unwrap_or(pair.wheel);
    pair.rails.rail = rail.unwrap_or(pair.rails.rail);
    pair.rails.rail_inclination = rail_inclination.unwrap_or(pair.rails.rail_inclination);
    pair.rails.gauge = gauge_m.unwrap_or(pair.rails.gauge);
    pair.flange_back = flange_back_m.unwrap_or(pair.flange_back);
    pair.radius = radius_m.unwrap_or(pair.radius);
    pair
}

/// The contact parameters the Python functions share (`None`: the command line's default).
struct ContactParams {
    wheel: Option<String>,
    rail: Option<String>,
    rail_inclination: Option<f64>,
    gauge_m: Option<f64>,
    flange_back_m: Option<f64>,
    radius_m: Option<f64>,
    youngs_pa: Option<f64>,
    poisson: Option<f64>,
    friction: Option<f64>,
    speed_m_s: Option<f64>,
    pitch_velocity_rad_s: Option<f64>,
    zones: bool,
}

impl ContactParams {
    /// The command line's `contact` arguments for `load_n` [N] per wheel at `shift_m` [m] and
    /// `yaw_rad` [rad].
    fn args(self, load_n: f64, shift_m: f64, yaw_rad: f64) -> PyResult<ContactArgs> {
        let d = contact_defaults()?;
        Ok(ContactArgs {
            pair: pair_of(
                d.pair,
                self.wheel,
                self.rail,
                self.rail_inclination,
                self.gauge_m,
                self.flange_back_m,
                self.radius_m,
            ),
            load: Some(load_n),
            shift: shift_m,
            yaw: yaw_rad,
            speed: self.speed_m_s.unwrap_or(d.speed),
            friction: self.friction.unwrap_or(d.friction),
            youngs: self.youngs_pa.unwrap_or(d.youngs),
            poisson: self.poisson.unwrap_or(d.poisson),
            pitch_velocity: self.pitch_velocity_rad_s,
            zones: self.zones,
            ..d
        })
    }
}

/// One wheelset on two rails under `load_n` per wheel: the dict of `contact --json`, from
/// the library's result (the GIL released while it solves).
#[pyfunction]
#[pyo3(signature = (load_n, shift_m=0.0, yaw_rad=0.0, *, wheel=None, rail=None,
    rail_inclination=None, gauge_m=None, flange_back_m=None, radius_m=None, youngs_pa=None,
    poisson=None, friction=None, speed_m_s=None, pitch_velocity_rad_s=None, zones=false))]
#[allow(clippy::too_many_arguments)]
fn contact(
    py: Python<'_>,
    load_n: f64,
    shift_m: f64,
    yaw_rad: f64,
    wheel: Option<String>,
    rail: Option<String>,
    rail_inclination: Option<f64>,
    gauge_m: Option<f64>,
    flange_back_m: Option<f64>,
    radius_m: Option<f64>,
    youngs_pa: Option<f64>,
    poisson: Option<f64>,
    friction: Option<f64>,
    speed_m_s: Option<f64>,
    pitch_velocity_rad_s: Option<f64>,
    zones: bool,
) -> PyResult<PyObject> {
    let args = ContactParams {
        wheel,
        rail,
        rail_inclination,
        gauge_m,
        flange_back_m,
        radius_m,
        youngs_pa,
        poisson,
        friction,
        speed_m_s,
        pitch_velocity_rad_s,
        zones,
    }
    .args(load_n, shift_m, yaw_rad)?;
    let out = py
        .allow_threads(|| contact_output(&args).map_err(|e| python_names(&e.to_string())))
        .map_err(InputError::new_err)?;
    Ok(pythonize::pythonize(py, &out)?.unbind())
}

/// What `pressure` returns: the dict of `pressure --json` and, per wheel (left first), each
/// patch's `(x_m, y_m, pressure_pa)` with `pressure_pa[ix, iy]`.
type PressureResult = (PyObject, Py<PyList>);

/// Every patch of `contact` on elastic half-spaces (elements of `grid_m` [m], the command
/// line's default 0.2 mm if None), from one solve by the library (the GIL released).
#[pyfunction]
#[pyo3(signature = (load_n, shift_m=0.0, yaw_rad=0.0, *, grid_m=None, wheel=None, rail=None,
    rail_inclination=None, gauge_m=None, flange_back_m=None, radius_m=None, youngs_pa=None,
    poisson=None, friction=None, speed_m_s=None, pitch_velocity_rad_s=None, zones=false,
    tangential=false))]
#[allow(clippy::too_many_arguments)]
fn pressure(
    py: Python<'_>,
    load_n: f64,
    shift_m: f64,
    yaw_rad: f64,
    grid_m: Option<f64>,
    wheel: Option<String>,
    rail: Option<String>,
    rail_inclination: Option<f64>,
    gauge_m: Option<f64>,
    flange_back_m: Option<f64>,
    radius_m: Option<f64>,
    youngs_pa: Option<f64>,
    poisson: Option<f64>,
    friction: Option<f64>,
    speed_m_s: Option<f64>,
    pitch_velocity_rad_s: Option<f64>,
    zones: bool,
    tangential: bool,
) -> PyResult<PressureResult> {
    let args = ContactParams {
        wheel,
        rail,
        rail_inclination,
        gauge_m,
        flange_back_m,
        radius_m,
        youngs_pa,
        poisson,
        friction,
        speed_m_s,
        pitch_velocity_rad_s,
        zones,
    }
    .args(load_n, shift_m, yaw_rad)?;
    let grid = grid_m.unwrap_or(PRESSURE_GRID_M);
    let (out, grids) = py
        .allow_threads(|| {
            pressure_output_with(&args, grid, None, None, tangential)
                .map_err(|e| python_names(&e.to_string()))
        })
        .map_err(InputError::new_err)?;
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
    Ok((pythonize::pythonize(py, &out)?.unbind(), wheels.unbind()))
}

/// Flange climb of one wheelset at an angle of attack under a growing lateral force: the dict
/// of `climb --json` (Y/Q at the climb point against Nadal's limit, the path of steady
/// states), from the library's result.
#[pyfunction]
#[pyo3(signature = (load_n, yaw_rad, friction, *, speed_m_s=None, max_force_n=None,
    wheel=None, rail=None, rail_inclination=None, gauge_m=None, flange_back_m=None,
    radius_m=None))]
#[allow(clippy::too_many_arguments)]
fn climb(
    py: Python<'_>,
    load_n: f64,
    yaw_rad: f64,
    friction: f64,
    speed_m_s: Option<f64>,
    max_force_n: Option<f64>,
    wheel: Option<String>,
    rail: Option<String>,
    rail_inclination: Option<f64>,
    gauge_m: Option<f64>,
    flange_back_m: Option<f64>,
    radius_m: Option<f64>,
) -> PyResult<PyObject> {
    let argv = [
        "rapier-rail",
        "climb",
        "--load",
        "1",
        "--yaw",
        "0",
        "--friction",
        "0.3",
    ];
    let d = match Cli::try_parse_args(argv).map(|c| c.command) {
        Ok(Some(Command::Climb { args, .. })) => args,
        _ => return Err(PyRuntimeError::new_err("the climb defaults did not parse")),
    };
    let args = ClimbArgs {
        pair: pair_of(
            d.pair,
            wheel,
            rail,
            rail_inclination,
            gauge_m,
            flange_back_m,
            radius_m,
        ),
        load: load_n,
        yaw: yaw_rad,
        friction,
        speed: speed_m_s.unwrap_or(d.speed),
        max_force: max_force_n.or(d.max_force),
    };
    let out = py
        .allow_threads(|| climb_output(&args).map_err(|e| python_names(&e.to_string())))
        .map_err(InputError::new_err)?;
    Ok(pythonize::pythonize(py, &out)?.unbind())
}

/// A wheel or rail profile's tabulated curve, as the contact uses it: a built-in name (S1002,
/// CONE1:20, CONE1:40, 60E1, UIC60) or a file (plain y–z or SIMPACK, checked as the command
/// line checks it; `kind` "wheel" or "rail" says which). A wheel gives `s_m` (from the tread
/// datum, towards the field side) and `radius_increase_m`; a rail (uninclined, origin at its
/// highest point) `y_m` (towards the field side) and `z_m` (up).
#[pyfunction]
#[pyo3(signature = (name, kind=None))]
fn profile<'py>(
    py: Python<'py>,
    name: &str,
    kind: Option<&str>,
) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    use rapier_rail::profile::{RailProfile, WheelProfile};
    let rail = match kind.map(str::to_ascii_lowercase).as_deref() {
        Some("rail") => true,
        Some("wheel") => false,
        Some(k) => {
            return Err(InputError::new_err(format!(
                "kind must be \"wheel\" or \"rail\", not {k:?}"
            )))
        }
        None if matches!(name.to_ascii_uppercase().as_str(), "60E1" | "UIC60") => true,
        None if WheelProfile::is_built_in(name) => false,
        None => {
            return Err(InputError::new_err(format!(
                "{name}: a profile file needs kind=\"wheel\" or kind=\"rail\""
            )))
        }
    };
    let (curve, name, keys) = if rail {
        let r = RailProfile::load(name).map_err(|e| InputError::new_err(e.to_string()))?;
        (r.curve, r.name, ["y_m", "z_m"])
    } else {
        let w = WheelProfile::load(name).map_err(|e| InputError::new_err(e.to_string()))?;
        (w.curve, w.name, ["s_m", "radius_increase_m"])
    };
    let (y, z): (Vec<f64>, Vec<f64>) = curve.nodes().unzip();
    let d = pyo3::types::PyDict::new(py);
    d.set_item("name", name)?;
    d.set_item("kind", if rail { "rail" } else { "wheel" })?;
    d.set_item(keys[0], y.into_pyarray(py))?;
    d.set_item(keys[1], z.into_pyarray(py))?;
    Ok(d)
}

/// Equivalent conicity against amplitude (EN 15302): the dict of `conicity --json`.
#[pyfunction]
#[pyo3(signature = (*, wheel=None, rail=None, rail_inclination=None, gauge_m=None,
    flange_back_m=None, radius_m=None, roll=true))]
#[allow(clippy::too_many_arguments)]
fn conicity(
    py: Python<'_>,
    wheel: Option<String>,
    rail: Option<String>,
    rail_inclination: Option<f64>,
    gauge_m: Option<f64>,
    flange_back_m: Option<f64>,
    radius_m: Option<f64>,
    roll: bool,
) -> PyResult<PyObject> {
    let d = contact_defaults()?;
    let pair = pair_of(
        d.pair,
        wheel,
        rail,
        rail_inclination,
        gauge_m,
        flange_back_m,
        radius_m,
    );
    let roll = if roll { Roll::Included } else { Roll::LeftOut };
    let out = py
        .allow_threads(|| conicity_output(&pair, roll).map_err(|e| python_names(&e.to_string())))
        .map_err(InputError::new_err)?;
    Ok(pythonize::pythonize(py, &out)?.unbind())
}
use rapier_rail::app::output::{Summary, TableColumn, WheelTable};
use rapier_rail::app::scenario::study::{
    case_rows, write_study, CaseParameters, CaseResult, CaseRow, Study,
};
use rapier_rail::app::scenario::{Progress, RunRecord, Scenario, ScenarioError};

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

/// A scenario error as Python's: bad input as [`InputError`]; a run that could not finish is
/// returned with what it recorded (see [`simulate`]).
fn py_error(e: ScenarioError) -> PyErr {
    match e {
        ScenarioError::Sim { .. } => SimulationError::new_err(e.to_string()),
        _ => InputError::new_err(e.to_string()),
    }
}

/// The table's columns as Python objects: numbers as float64 arrays, counts as int64 arrays,
/// names as lists of str.
fn to_python(py: Python<'_>, table: WheelTable) -> PyResult<Vec<(String, PyObject)>> {
    table
        .into_columns()
        .into_iter()
        .map(|(name, col)| {
            let obj: PyObject = match col {
                TableColumn::Numbers(v) => PyArray1::from_vec(py, v).into_any().unbind(),
                TableColumn::Counts(v) => {
                    let v: Vec<i64> = v.into_iter().map(|n| n as i64).collect();
                    PyArray1::from_vec(py, v).into_any().unbind()
                }
                TableColumn::Text(v) => PyList::new(py, v)?.into_any().unbind(),
            };
            Ok((name, obj))
        })
        .collect()
}

/// What a finished or stopped run returns: the summary (summary.json's fields), the
/// wheels.csv columns, and for a run that stopped (derailed or unstable) its message.
type RunResult = (PyObject, Vec<(String, PyObject)>, Option<String>);

/// Runs a scenario file (the GIL released while it runs; `progress(distance_m,
/// realtime_factor)` called every few hundred steps with the GIL taken back); returns the
/// summary, the wheels.csv columns (both from memory, as the run recorded them) and, when the
/// run derailed or went unstable, its message (the results are then those up to it). The
/// files are written to `out_dir` if given; without it into a scratch directory removed
/// afterwards, without plots.
#[pyfunction]
#[pyo3(signature = (scenario_path, speed_kmh=None, out_dir=None, progress=None, friction=None,
    scenario_text=None))]
#[allow(clippy::too_many_arguments)]
fn simulate(
    py: Python<'_>,
    scenario_path: PathBuf,
    speed_kmh: Option<f64>,
    out_dir: Option<PathBuf>,
    progress: Option<PyObject>,
    friction: Option<f64>,
    scenario_text: Option<String>,
) -> PyResult<RunResult> {
    let mut sc = match &scenario_text {
        // a scenario built in Python: its text, paths relative to `scenario_path`'s folder
        Some(text) => Scenario::parse(text, &scenario_path),
        None => Scenario::from_file(&scenario_path),
    }
    .map_err(py_error)?;
    if let Some(v) = speed_kmh {
        sc = sc.with_speed_kmh(v).map_err(py_error)?;
    }
    if let Some(mu) = friction {
        sc = sc.with_friction(mu).map_err(py_error)?;
    }
    let keep = out_dir.is_some();
    if !keep {
        sc = sc.with_plots(false);
    }
    let dir = out_dir.unwrap_or_else(scratch_dir);
    let failed: Mutex<Option<PyErr>> = Mutex::new(None);
    let mut record = RunRecord::default();
    let ran = py.allow_threads(|| {
        let ran = sc.run_keeping(
            &dir,
            |p: Progress| {
                if let Some(cb) = &progress {
                    Python::with_gil(|py| {
                        if let Err(e) = cb.call1(py, (p.distance_m, p.realtime_factor)) {
                            if let Ok(mut f) = failed.lock() {
                                f.get_or_insert(e);
                            }
                        }
                    });
                }
            },
            &mut record,
        );
        if !keep {
            let _ = std::fs::remove_dir_all(&dir);
        }
        // a run that stopped recorded what it did up to the stop
        match ran {
            Ok(_) => Ok(None),
            Err(ScenarioError::Sim { scenario, source })
                if matches!(*source, SimError::Derailed(_) | SimError::Unstable { .. }) =>
            {
                Ok(Some(ScenarioError::Sim { scenario, source }.to_string()))
            }
            Err(e) => Err(e),
        }
    });
    if let Some(e) = failed.lock().ok().and_then(|mut f| f.take()) {
        return Err(e);
    }
    let stopped = ran.map_err(py_error)?;
    let summary = record
        .summary
        .take()
        .ok_or_else(|| PyRuntimeError::new_err("the run wrote no summary"))?;
    let summary = pythonize::pythonize(py, &summary)
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?
        .unbind();
    Ok((summary, to_python(py, record.table)?, stopped))
}

/// A scenario's text checked as the scenario parser checks a file (`path` names it in
/// messages, and relative paths are taken from its folder); its name on success.
#[pyfunction]
fn scenario_check(py: Python<'_>, text: String, path: PathBuf) -> PyResult<String> {
    py.allow_threads(|| Scenario::parse(&text, &path).map(|s| s.name))
        .map_err(py_error)
}

/// TOML text as Python dicts, lists and numbers.
#[pyfunction]
fn toml_load(py: Python<'_>, text: String, file: String) -> PyResult<PyObject> {
    let v: toml::Table =
        toml::from_str(&text).map_err(|e| InputError::new_err(format!("{file}: {e}")))?;
    Ok(pythonize::pythonize(py, &v)?.unbind())
}

/// Python dicts, lists, strings, numbers and booleans as TOML text.
#[pyfunction]
fn toml_dump(value: Bound<'_, PyAny>) -> PyResult<String> {
    let v: toml::Table = pythonize::depythonize(&value)
        .map_err(|e| InputError::new_err(format!("not a TOML table: {e}")))?;
    toml::to_string(&v).map_err(|e| InputError::new_err(e.to_string()))
}

/// A vehicle file's text read as the simulation reads it: its name, total mass, bodies (name,
/// mass, role) and rail elements (tag, name, attributes as written).
#[pyfunction]
fn vehicle_info(py: Python<'_>, text: String, file: String) -> PyResult<PyObject> {
    let model = VehicleModel::from_urdf_str(&text, &file)
        .map_err(|e| InputError::new_err(e.to_string()))?;
    let elements = rail_elements(&text, &file).map_err(|e| InputError::new_err(e.to_string()))?;
    let info = PyDict::new(py);
    info.set_item("name", &model.name)?;
    info.set_item("total_mass_kg", model.total_mass_kg())?;
    let bodies = PyList::empty(py);
    for b in &model.bodies {
        let d = PyDict::new(py);
        d.set_item("name", &b.name)?;
        d.set_item("mass_kg", b.mass_kg)?;
        d.set_item("role", format!("{:?}", b.role).to_lowercase())?;
        bodies.append(d)?;
    }
    info.set_item("bodies", bodies)?;
    let els = PyList::empty(py);
    for e in elements {
        let d = PyDict::new(py);
        d.set_item("tag", e.tag)?;
        d.set_item("name", e.name)?;
        let attrs = PyDict::new(py);
        for (k, v) in e.attributes {
            match v.trim().parse::<f64>() {
                Ok(x) => attrs.set_item(k, x)?,
                Err(_) => attrs.set_item(k, v)?,
            }
        }
        d.set_item("attributes", attrs)?;
        els.append(d)?;
    }
    info.set_item("elements", els)?;
    Ok(info.into_any().unbind())
}

/// The vehicle file's text with the rail element `name`'s attributes `changes` set (checked
/// by reading the result as a vehicle).
#[pyfunction]
fn vehicle_edit(
    text: String,
    file: String,
    name: String,
    changes: Vec<(String, String)>,
) -> PyResult<String> {
    with_element_attributes(&text, &file, &name, &changes)
        .map_err(|e| InputError::new_err(e.to_string()))
}

/// A constant load moving along one rail of a track file's flexible rails: the dict of
/// `track --json` (the deflection under the load, the critical speed, the section and
/// foundation), from the library (the GIL released).
#[pyfunction]
#[pyo3(signature = (track_path, load_n, speed_kmh, *, foundation=None))]
fn track(
    py: Python<'_>,
    track_path: PathBuf,
    load_n: f64,
    speed_kmh: f64,
    foundation: Option<String>,
) -> PyResult<PyObject> {
    let out = py
        .allow_threads(|| {
            track_output(&track_path, load_n, speed_kmh, foundation.as_deref())
                .map_err(|e| python_names(&e.to_string()).replace("--foundation", "foundation"))
        })
        .map_err(InputError::new_err)?;
    Ok(pythonize::pythonize(py, &out)?.unbind())
}

/// What `study` returns: the study's result (the fields of `study.json`) and its table's rows
/// (the fields of `study_summary.csv`, one dict per case).
type StudyReturn = (PyObject, PyObject);

/// Runs a study file into `out_dir` (its cases in parallel, the GIL released), writing
/// `study.json` and `study_summary.csv` there as the command line does; with `resume`, cases whose
/// complete results are in `out_dir` for the same inputs are not run again.
#[pyfunction]
#[pyo3(signature = (study_path, out_dir, resume=false))]
fn study(
    py: Python<'_>,
    study_path: PathBuf,
    out_dir: PathBuf,
    resume: bool,
) -> PyResult<StudyReturn> {
    let st = Study::from_file(&study_path).map_err(py_error)?;
    let result = py
        .allow_threads(|| {
            let r = st.run_resuming(&out_dir, None, resume, &|_, _| {})?;
            write_study(&out_dir, &r, "study.json")?;
            Ok::<_, ScenarioError>(r)
        })
        .map_err(py_error)?;
    let rows = case_rows(&result);
    Ok((
        pythonize::pythonize(py, &result)?.unbind(),
        pythonize::pythonize(py, &rows)?.unbind(),
    ))
}

/// The row of `study_summary.csv` a run's summary makes (`summary` the dict `simulate`
/// returns), as case `index` named `case` of the scenario file at `scenario_path` with the
/// overrides the run had (`speed_kmh`, `friction`).
#[pyfunction]
#[pyo3(signature = (case, index, scenario_path, summary, speed_kmh=None, friction=None,
    scenario_text=None))]
#[allow(clippy::too_many_arguments)]
fn case_row(
    py: Python<'_>,
    case: String,
    index: usize,
    scenario_path: PathBuf,
    summary: Bound<'_, PyAny>,
    speed_kmh: Option<f64>,
    friction: Option<f64>,
    scenario_text: Option<String>,
) -> PyResult<PyObject> {
    let summary: Summary = pythonize::depythonize(&summary)
        .map_err(|e| InputError::new_err(format!("not a run's summary: {e}")))?;
    let mut sc = match &scenario_text {
        Some(text) => Scenario::parse(text, &scenario_path),
        None => Scenario::from_file(&scenario_path),
    }
    .map_err(py_error)?;
    if let Some(v) = speed_kmh {
        sc = sc.with_speed_kmh(v).map_err(py_error)?;
    }
    if let Some(mu) = friction {
        sc = sc.with_friction(mu).map_err(py_error)?;
    }
    let result = CaseResult {
        name: case,
        index,
        scenario: scenario_path.display().to_string(),
        speed_kmh: sc.spec.speed_kmh,
        parameters: CaseParameters::of(&sc),
        summary,
    };
    Ok(pythonize::pythonize(py, &CaseRow::of(&result))?.unbind())
}

/// The natural modes of the vehicle in `urdf_path`: the dict of `modes --json`; with
/// `speed_kmh` the running model's (the wheelsets free laterally and in yaw on the wheel–rail
/// forces linearised about centred running, `conicity` instead of the profiles' if given).
#[pyfunction]
#[pyo3(signature = (urdf_path, *, vertical=false, speed_kmh=None, conicity=None,
    contact_stiffness_n_per_m=None, contact_damping_n_s_per_m=0.0))]
fn modes(
    py: Python<'_>,
    urdf_path: PathBuf,
    vertical: bool,
    speed_kmh: Option<f64>,
    conicity: Option<f64>,
    contact_stiffness_n_per_m: Option<f64>,
    contact_damping_n_s_per_m: f64,
) -> PyResult<PyObject> {
    let argv = ["rapier-rail".into(), "modes".into(), urdf_path.clone()];
    let mut running = match Cli::try_parse_args(argv).map(|c| c.command) {
        Ok(Some(Command::Modes { running, .. })) => running,
        _ => return Err(PyRuntimeError::new_err("the modes defaults did not parse")),
    };
    running.conicity = conicity;
    let req = ModesRequest {
        contact_stiffness: contact_stiffness_n_per_m,
        contact_damping: contact_damping_n_s_per_m,
        coordinates: if vertical {
            Coordinates::Vertical
        } else {
            Coordinates::All
        },
        speed_kmh,
        running: &running,
    };
    let out = py
        .allow_threads(|| modes_output(&urdf_path, &req).map_err(|e| python_names(&e.to_string())))
        .map_err(InputError::new_err)?;
    Ok(pythonize::pythonize(py, &out)?.unbind())
}

/// The critical speed of the vehicle in `urdf_path`: the dict of `critical-speed --json`
/// (the linear model's, and the nonlinear simulations' unless `linear_only`), the curve and
/// plots written into `out_dir` if given (the GIL released while it computes).
#[pyfunction]
#[pyo3(signature = (urdf_path, *, from_kmh=None, to_kmh=None, linear_only=false, rail=None,
    rail_inclination=None, gauge_m=None, conicity=None, conicity_amplitude_m=None,
    out_dir=None))]
#[allow(clippy::too_many_arguments)]
fn critical_speed(
    py: Python<'_>,
    urdf_path: PathBuf,
    from_kmh: Option<f64>,
    to_kmh: Option<f64>,
    linear_only: bool,
    rail: Option<String>,
    rail_inclination: Option<f64>,
    gauge_m: Option<f64>,
    conicity: Option<f64>,
    conicity_amplitude_m: Option<f64>,
    out_dir: Option<PathBuf>,
) -> PyResult<PyObject> {
    let argv = [
        "rapier-rail".into(),
        "critical-speed".into(),
        urdf_path.clone(),
    ];
    let (mut running, d_from, d_to) = match Cli::try_parse_args(argv).map(|c| c.command) {
        Ok(Some(Command::CriticalSpeed {
            running,
            from_kmh,
            to_kmh,
            ..
        })) => (running, from_kmh, to_kmh),
        _ => {
            return Err(PyRuntimeError::new_err(
                "the critical-speed defaults did not parse",
            ))
        }
    };
    running.rails.rail = rail.unwrap_or(running.rails.rail);
    running.rails.rail_inclination = rail_inclination.unwrap_or(running.rails.rail_inclination);
    running.rails.gauge = gauge_m.unwrap_or(running.rails.gauge);
    running.conicity = conicity;
    running.conicity_amplitude = conicity_amplitude_m.unwrap_or(running.conicity_amplitude);
    let names = |m: String| python_names(&m);
    let scan = speed_scan(from_kmh.unwrap_or(d_from), to_kmh.unwrap_or(d_to))
        .map_err(|m| InputError::new_err(names(m)))?;
    let req = CriticalSpeedRequest {
        urdf: &urdf_path,
        running: &running,
        scan,
        nonlinear: !linear_only,
        out: out_dir,
    };
    let out = py
        .allow_threads(|| critical_speed_output(&req).map_err(|e| names(e.to_string())))
        .map_err(InputError::new_err)?;
    Ok(pythonize::pythonize(py, &out)?.unbind())
}

/// The static equilibrium of the vehicle in `urdf_path` under gravity and `loads` (body name
/// → force \[N\], track frame): the dict of `statics --json`.
#[pyfunction]
#[pyo3(signature = (urdf_path, loads=Vec::new()))]
fn statics(
    py: Python<'_>,
    urdf_path: PathBuf,
    loads: Vec<(String, [f64; 3])>,
) -> PyResult<PyObject> {
    let loads: Vec<StaticLoad> = loads
        .into_iter()
        .map(|(body, f)| StaticLoad {
            body,
            force_n: rapier_rail::rapier3d_f64::math::Vector::new(f[0], f[1], f[2]),
        })
        .collect();
    let out = py
        .allow_threads(|| statics_output(&urdf_path, &loads).map_err(|e| e.to_string()))
        .map_err(InputError::new_err)?;
    Ok(pythonize::pythonize(py, &out)?.unbind())
}

/// The library's version.
#[pyfunction]
fn version() -> &'static str {
    rapier_rail::VERSION
}

/// The compiled part of `rapier_rail`.
#[pymodule]
fn _rapier_rail(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(contact, m)?)?;
    m.add_function(wrap_pyfunction!(climb, m)?)?;
    m.add_function(wrap_pyfunction!(profile, m)?)?;
    m.add_function(wrap_pyfunction!(conicity, m)?)?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add_function(wrap_pyfunction!(statics, m)?)?;
    m.add_function(wrap_pyfunction!(critical_speed, m)?)?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add("Derailed", m.py().get_type::<Derailed>())?;
    m.add_function(wrap_pyfunction!(pressure, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(study, m)?)?;
    m.add_function(wrap_pyfunction!(track, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_info, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_edit, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_check, m)?)?;
    m.add_function(wrap_pyfunction!(toml_load, m)?)?;
    m.add_function(wrap_pyfunction!(toml_dump, m)?)?;
    m.add_function(wrap_pyfunction!(case_row, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    Ok(())
}
