//! The contents of a study file: its cases, the `[ellipse]` sweep and the
//! `[switch_pressure]` maps, and their checks.

use std::path::{Path, PathBuf};

use crate::app::scenario::ScenarioError;
use crate::track::file::line_of;

/// The study's directory of the contact sweeps (`[ellipse]`, `[switch_pressure]`): no case may
/// take its name.
pub const ELLIPSE_DIR: &str = "contact_ellipse";

/// One case of a study file.
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    /// Name: the directory of its results.
    pub name: String,
    /// Scenario file, relative to the study file.
    pub scenario: PathBuf,
    /// Speed instead of the scenario's [km/h].
    #[serde(default)]
    pub speed_kmh: Option<f64>,
    /// Distance instead of the scenario's \[m\].
    #[serde(default)]
    pub distance_m: Option<f64>,
    /// Time step instead of the scenario's \[s\] (a case at a lower speed may take a longer
    /// one at the same accuracy: check it with `rapier-rail step-study`).
    #[serde(default)]
    pub dt_s: Option<f64>,
    /// Wheel–rail friction coefficient instead of the scenario's.
    #[serde(default)]
    pub friction: Option<f64>,
    /// Vehicle file instead of the scenario's, relative to the study file.
    #[serde(default)]
    pub vehicle: Option<PathBuf>,
    /// Track file instead of the scenario's, relative to the study file.
    #[serde(default)]
    pub track: Option<PathBuf>,
    /// Seed of the random irregularities instead of the scenario's (the scenario must have
    /// `[irregularities]`, or the case a `spectrum`).
    #[serde(default)]
    pub irregularity_seed: Option<u64>,
    /// Irregularity spectrum instead of the scenario's (`ore_b176_low`, `ore_b176_high`; on a
    /// scenario without irregularities, random ones of that spectrum with the defaults).
    #[serde(default)]
    pub spectrum: Option<crate::track::irregularity::Spectrum>,
    /// Where in the study file the case is (set after reading it).
    #[serde(skip)]
    pub source: CaseSource,
}

/// Where a case is in its study file: its `[[case]]` table, or the `[[sweep]]` it came from
/// (0-based, in file order).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CaseSource {
    /// The n-th `[[case]]` table.
    #[default]
    Table,
    /// Expanded from the n-th `[[sweep]]` table.
    Sweep(usize),
}

impl CaseSpec {
    /// A case of `scenario` named `name` with no override.
    pub fn new(name: String, scenario: PathBuf) -> Self {
        Self {
            name,
            scenario,
            speed_kmh: None,
            distance_m: None,
            dt_s: None,
            friction: None,
            vehicle: None,
            track: None,
            irregularity_seed: None,
            spectrum: None,
            source: CaseSource::Table,
        }
    }
}

/// The `[ellipse]` table: the contact ellipse of S1002 on 60E1 1:40 (standard gauge,
/// flange-back 1.360 m, wheel radius 0.43 m) under vertical wheel loads, against the lateral
/// shift of the wheelset.
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct EllipseSpec {
    /// Vertical loads per wheel \[N\].
    pub loads_n: Vec<f64>,
    /// Largest lateral shift \[m\] (default 0.008).
    #[serde(default = "default_shift_max")]
    pub shift_max_m: f64,
    /// Shift step \[m\] (default 0.0005).
    #[serde(default = "default_shift_step")]
    pub shift_step_m: f64,
}

fn default_shift_max() -> f64 {
    0.008
}
fn default_shift_step() -> f64 {
    0.0005
}

/// The `[switch_pressure]` table: the contact on a switch blade on elastic half-spaces (the
/// seed's Figs 12–13), S1002 on a blade section cut from 60E1 1:40 (the other wheel on 60E1).
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct SwitchPressureSpec {
    /// Vertical loads per wheel \[N\].
    pub loads_n: Vec<f64>,
    /// Top width of the blade from the gauge point \[m\] (default 0.025).
    #[serde(default = "default_blade_width")]
    pub top_width_m: f64,
    /// Lateral shift of the wheelset towards the blade \[m\] (default 0.003).
    #[serde(default = "default_blade_shift")]
    pub shift_m: f64,
    /// Element size \[m\] (default 2e-4).
    #[serde(default = "default_grid")]
    pub grid_m: f64,
}

fn default_blade_width() -> f64 {
    0.025
}
fn default_blade_shift() -> f64 {
    0.003
}
fn default_grid() -> f64 {
    2e-4
}

/// A study file.
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// Name (default: the file name).
    #[serde(default)]
    pub name: Option<String>,
    /// The runs.
    #[serde(default, rename = "case")]
    pub cases: Vec<CaseSpec>,
    /// The contact-ellipse sweep.
    #[serde(default)]
    pub ellipse: Option<EllipseSpec>,
    /// The switch-blade pressure maps.
    #[serde(default)]
    pub switch_pressure: Option<SwitchPressureSpec>,
    /// Parameter sweeps, expanded into cases after the `[[case]]` tables.
    #[serde(default, rename = "sweep")]
    pub sweeps: Vec<super::sweep::SweepSpec>,
}

impl StudySpec {
    /// Appends the sweeps' cases (after the `[[case]]` tables', in file order).
    pub(super) fn expand_sweeps(&mut self, path: &Path, text: &str) -> Result<(), ScenarioError> {
        for (n, sweep) in self.sweeps.clone().iter().enumerate() {
            super::sweep::expand(sweep, n, &mut self.cases, MAX_CASES, (path, text))?;
        }
        Ok(())
    }
}

/// An error naming the file and the line of `key`.
pub(super) fn invalid(
    file: &Path,
    text: &str,
    key: &str,
    problem: String,
    value: String,
) -> ScenarioError {
    ScenarioError::Invalid {
        file: file.display().to_string(),
        line: line_of(text, key, 0),
        problem,
        value,
    }
}

/// Checks every value of a study file (`text`, read from `path`).
pub(super) fn check(spec: &StudySpec, path: &Path, text: &str) -> Result<(), ScenarioError> {
    check_cases(&spec.cases, path, text)?;
    if let Some(e) = &spec.ellipse {
        check_ellipse(e, path, text)?;
    }
    if let Some(sp) = &spec.switch_pressure {
        check_switch_pressure(sp, path, text)?;
    }
    Ok(())
}

/// The cases: names unique and plain, overrides positive.
fn check_cases(cases: &[CaseSpec], path: &Path, text: &str) -> Result<(), ScenarioError> {
    if cases.len() > MAX_CASES {
        return Err(invalid(
            path,
            text,
            "[[case]]",
            format!("at most {MAX_CASES} cases"),
            cases.len().to_string(),
        ));
    }
    let mut seen = std::collections::HashSet::new();
    for (i, c) in cases.iter().enumerate() {
        let key_line = |key: &str| case_key_line(text, (i, c.source), key);
        let invalid = |key: &str, problem: String, value: String| ScenarioError::Invalid {
            file: path.display().to_string(),
            line: key_line(key),
            problem,
            value,
        };
        let ok = !c.name.is_empty()
            && c.name
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-');
        if c.name == ELLIPSE_DIR {
            return Err(invalid(
                "name",
                format!(
                    "`{ELLIPSE_DIR}` is the contact sweeps' directory: name the case otherwise"
                ),
                c.name.clone(),
            ));
        }
        if !ok || !seen.insert(c.name.clone()) {
            return Err(invalid(
                "name",
                "case names must be unique and made of letters, digits, _ and -".into(),
                c.name.clone(),
            ));
        }
        if let Some(v) = c.speed_kmh {
            if let Err(problem) = crate::app::scenario::check_speed(v) {
                return Err(invalid("speed_kmh", problem, v.to_string()));
            }
        }
        if let Some(v) = c.dt_s {
            if let Err(problem) = crate::app::scenario::parse::check_dt(v) {
                return Err(invalid("dt_s", problem, crate::limits::show(v)));
            }
        }
        if let Some(v) = c.friction {
            if let Err(problem) = crate::app::scenario::parse::check_friction(v) {
                return Err(invalid("friction", problem, v.to_string()));
            }
        }
        if let Some(v) = c.distance_m.filter(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(invalid(
                "distance_m",
                "distance_m must be positive".into(),
                v.to_string(),
            ));
        }
    }
    Ok(())
}

/// The 1-based line of `key` in case `i` (0-based, of the study's cases) of a study file's
/// `text`, else of the case's table line; a sweep's case: of its `[[sweep]]` table.
pub(crate) fn case_key_line(text: &str, (i, source): (usize, CaseSource), key: &str) -> usize {
    let (header, nth) = match source {
        CaseSource::Table => ("[[case]]", i),
        CaseSource::Sweep(n) => ("[[sweep]]", n),
    };
    let table = line_of(text, header, nth);
    let next = line_of(text, header, nth + 1);
    text.lines()
        .enumerate()
        .skip(table)
        .take_while(|(l, _)| next == 0 || *l + 1 < next)
        .find(|(_, l)| l.trim_start().starts_with(key))
        .map_or(table, |(l, _)| l + 1)
}

/// The most cases of a study.
const MAX_CASES: usize = 10_000;

/// The most loads of a sweep.
const MAX_LOADS: usize = 100;

/// A sweep has 1 … [`MAX_LOADS`] loads.
fn check_load_count(loads: &[f64], path: &Path, text: &str) -> Result<(), ScenarioError> {
    if (1..=MAX_LOADS).contains(&loads.len()) {
        return Ok(());
    }
    Err(invalid(
        path,
        text,
        "loads_n",
        format!("give 1 to {MAX_LOADS} loads"),
        loads.len().to_string(),
    ))
}

/// The `[ellipse]` table.
fn check_ellipse(e: &EllipseSpec, path: &Path, text: &str) -> Result<(), ScenarioError> {
    check_load_count(&e.loads_n, path, text)?;
    if let Some(&l) = e.loads_n.iter().find(|l| !(l.is_finite() && **l > 0.0)) {
        return Err(invalid(
            path,
            text,
            "loads_n",
            "loads must be positive".into(),
            l.to_string(),
        ));
    }
    if !(e.shift_max_m.is_finite() && e.shift_max_m >= 0.0 && e.shift_max_m < 0.02) {
        return Err(invalid(
            path,
            text,
            "shift_max_m",
            "shift_max_m must be in [0, 0.02) m".into(),
            e.shift_max_m.to_string(),
        ));
    }
    if !(e.shift_step_m.is_finite() && e.shift_step_m > 1e-5) {
        return Err(invalid(
            path,
            text,
            "shift_step_m",
            "shift_step_m must be above 1e-5 m".into(),
            e.shift_step_m.to_string(),
        ));
    }
    Ok(())
}

/// The `[switch_pressure]` table.
fn check_switch_pressure(
    sp: &SwitchPressureSpec,
    path: &Path,
    text: &str,
) -> Result<(), ScenarioError> {
    check_load_count(&sp.loads_n, path, text)?;
    if let Some(&l) = sp.loads_n.iter().find(|l| !(l.is_finite() && **l > 0.0)) {
        return Err(invalid(
            path,
            text,
            "loads_n",
            "loads must be positive".into(),
            l.to_string(),
        ));
    }
    if !(sp.top_width_m.is_finite() && sp.top_width_m > 0.002 && sp.top_width_m < 0.08) {
        return Err(invalid(
            path,
            text,
            "top_width_m",
            "top_width_m must be in (0.002, 0.08) m".into(),
            sp.top_width_m.to_string(),
        ));
    }
    if !(sp.shift_m.is_finite() && sp.shift_m.abs() < 0.02) {
        return Err(invalid(
            path,
            text,
            "shift_m",
            "shift_m must be within ±0.02 m".into(),
            sp.shift_m.to_string(),
        ));
    }
    if !(sp.grid_m.is_finite() && (2e-5..=2e-3).contains(&sp.grid_m)) {
        return Err(invalid(
            path,
            text,
            "grid_m",
            "grid_m must be in [2e-5, 2e-3] m".into(),
            sp.grid_m.to_string(),
        ));
    }
    Ok(())
}
