//! Studies: a list of scenario runs (cases) and the static contact-ellipse sweep, run in
//! parallel (rayon), optionally split into shards for a batch scheduler.
//!
//! ```toml
//! # tracks/scenarios/seed_study.toml
//! name = "seed_study"
//!
//! [[case]]
//! name = "a_straight_100kmh"          # directory of its results under the output directory
//! scenario = "straight_irregular.toml" # relative to this file
//! speed_kmh = 100.0                    # optional: overrides the scenario's
//! distance_m = 250.0                   # optional: overrides the scenario's
//!
//! [ellipse]                            # optional: the contact ellipse against lateral shift
//! loads_n = [12000.0, 13000.0, 17000.0, 22000.0]
//! shift_max_m = 0.008                  # shifts −max … +max (default 8 mm)
//! shift_step_m = 0.0005                # (default 0.5 mm)
//! ```
//!
//! Results: `DIR/<case>/` as `rapier-rail simulate` writes them, `DIR/contact_ellipse/`
//! (`ellipse.csv`, `contact_ellipse.png`), and `DIR/study.json`
//! `{"study", "cases":[{"name", "scenario", "speed_kmh", "summary":{…summary.json…}}],
//! "ellipse":[{"load_n", "shift_m", "side", "a_m", "b_m", "p0_pa", …}]}`.
//!
//! Shards: `--shard I/N` runs the cases (the ellipse sweep counts as the last case) whose
//! 0-based index i has i mod N = I − 1, and writes `DIR/study_shard_I_of_N.json`. When all N
//! shard files are there, the shard that finds them joins them into `study.json` (or run
//! `--merge`); the joined file equals the unsharded study's except for the timings.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

use super::{Scenario, ScenarioError};
use crate::contact::quasi_static::WheelsetOnRails;
use crate::contact::{ContactMaterial, ContactModel};
use crate::profile::{RailProfile, WheelProfile};
use crate::app::output::plot::{line_chart, Series};
use crate::app::output::{side_name, write_atomic, OutputError, Summary};
use crate::track::file::{line_of, toml_error_message};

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

/// One switch-blade contact of the study.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SwitchPressurePoint {
    /// Vertical load \[N\].
    pub load_n: f64,
    /// Normal force \[N\].
    pub normal_force_n: f64,
    /// Contact area on half-spaces \[m²\].
    pub area_m2: f64,
    /// Largest pressure \[Pa\].
    pub p_max_pa: f64,
    /// Hertz peak pressure \[Pa\].
    pub hertz_p0_pa: f64,
    /// Hertz ellipse area \[m²\].
    pub hertz_area_m2: f64,
    /// The pressure map (relative to the output directory).
    pub map: String,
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
}

/// One case's result in `study.json`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CaseResult {
    /// Case name.
    pub name: String,
    /// Index in the study's case list.
    pub index: usize,
    /// Scenario file.
    pub scenario: String,
    /// Speed [km/h].
    pub speed_kmh: f64,
    /// The run's `summary.json`.
    pub summary: Summary,
}

/// One point of the ellipse sweep.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EllipsePoint {
    /// Vertical load per wheel \[N\].
    pub load_n: f64,
    /// Lateral shift of the wheelset \[m\].
    pub shift_m: f64,
    /// `left` or `right`.
    pub side: String,
    /// Patch number on that wheel (0: the first found).
    pub patch: usize,
    /// Normal force \[N\].
    pub normal_force_n: f64,
    /// Semi-axis in the rolling direction \[m\].
    pub a_m: f64,
    /// Lateral semi-axis \[m\].
    pub b_m: f64,
    /// Hertz peak pressure \[Pa\].
    pub p0_pa: f64,
    /// Contact angle \[rad\].
    pub contact_angle_rad: f64,
    /// Lateral position of the contact in the track frame \[m\].
    pub y_track_m: f64,
}

/// `study.json` (and each shard's file).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StudyResult {
    /// Study name.
    pub study: String,
    /// Number of cases in the study (the ellipse sweep included).
    pub total_cases: usize,
    /// `I/N` for a shard's file, absent for the whole study.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    /// Wall time \[s\] (of the shard, or the sum of the shards' when joined).
    pub wall_s: f64,
    /// Case results in study order.
    pub cases: Vec<CaseResult>,
    /// The ellipse sweep (empty if not in this shard or not in the study).
    #[serde(default)]
    pub ellipse: Vec<EllipsePoint>,
    /// The switch-blade contacts on half-spaces (with the ellipse sweep's job).
    #[serde(default)]
    pub switch_pressure: Vec<SwitchPressurePoint>,
}

/// A shard `I/N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1-based shard number.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Parses `I/N`.
    pub fn parse(s: &str) -> Result<Self, ScenarioError> {
        let bad = || ScenarioError::Invalid {
            file: "--shard".into(),
            line: 0,
            problem: "expected I/N with 1 ≤ I ≤ N".into(),
            value: s.into(),
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (i, n): (usize, usize) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if i == 0 || n == 0 || i > n {
            return Err(bad());
        }
        Ok(Self { index: i, count: n })
    }

    fn file_name(self) -> String {
        format!("study_shard_{}_of_{}.json", self.index, self.count)
    }
}

/// A study read from its file.
#[derive(Clone, Debug)]
pub struct Study {
    /// The spec.
    pub spec: StudySpec,
    /// Name.
    pub name: String,
    /// The study file.
    pub file: PathBuf,
}

fn invalid(file: &Path, text: &str, key: &str, problem: String, value: String) -> ScenarioError {
    ScenarioError::Invalid {
        file: file.display().to_string(),
        line: line_of(text, key, 0),
        problem,
        value,
    }
}

impl Study {
    /// Reads a study file (the scenarios are read when run, but checked here).
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            file: path.display().to_string(),
            source,
        })?;
        let spec: StudySpec = toml::from_str(&text).map_err(|e| ScenarioError::Parse {
            file: path.display().to_string(),
            message: toml_error_message(&text, &e),
        })?;
        let mut seen = std::collections::HashSet::new();
        for c in &spec.cases {
            let ok = !c.name.is_empty()
                && c.name
                    .chars()
                    .all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-');
            if !ok || !seen.insert(c.name.clone()) {
                return Err(invalid(
                    path,
                    &text,
                    "name",
                    "case names must be unique and made of letters, digits, _ and -".into(),
                    c.name.clone(),
                ));
            }
            if let Some(v) = c.speed_kmh.filter(|v| !(v.is_finite() && *v > 0.0)) {
                return Err(invalid(
                    path,
                    &text,
                    "speed_kmh",
                    "speed_kmh must be positive".into(),
                    v.to_string(),
                ));
            }
            if let Some(v) = c.distance_m.filter(|v| !(v.is_finite() && *v > 0.0)) {
                return Err(invalid(
                    path,
                    &text,
                    "distance_m",
                    "distance_m must be positive".into(),
                    v.to_string(),
                ));
            }
        }
        if let Some(e) = &spec.ellipse {
            if let Some(&l) = e.loads_n.iter().find(|l| !(l.is_finite() && **l > 0.0)) {
                return Err(invalid(
                    path,
                    &text,
                    "loads_n",
                    "loads must be positive".into(),
                    l.to_string(),
                ));
            }
            if !(e.shift_max_m.is_finite() && e.shift_max_m >= 0.0 && e.shift_max_m < 0.02) {
                return Err(invalid(
                    path,
                    &text,
                    "shift_max_m",
                    "shift_max_m must be in [0, 0.02) m".into(),
                    e.shift_max_m.to_string(),
                ));
            }
            if !(e.shift_step_m.is_finite() && e.shift_step_m > 1e-5) {
                return Err(invalid(
                    path,
                    &text,
                    "shift_step_m",
                    "shift_step_m must be above 1e-5 m".into(),
                    e.shift_step_m.to_string(),
                ));
            }
        }
        if let Some(sp) = &spec.switch_pressure {
            if let Some(&l) = sp.loads_n.iter().find(|l| !(l.is_finite() && **l > 0.0)) {
                return Err(invalid(
                    path,
                    &text,
                    "loads_n",
                    "loads must be positive".into(),
                    l.to_string(),
                ));
            }
            if !(sp.top_width_m.is_finite() && sp.top_width_m > 0.002 && sp.top_width_m < 0.08) {
                return Err(invalid(
                    path,
                    &text,
                    "top_width_m",
                    "top_width_m must be in (0.002, 0.08) m".into(),
                    sp.top_width_m.to_string(),
                ));
            }
            if !(sp.shift_m.is_finite() && sp.shift_m.abs() < 0.02) {
                return Err(invalid(
                    path,
                    &text,
                    "shift_m",
                    "shift_m must be within ±0.02 m".into(),
                    sp.shift_m.to_string(),
                ));
            }
            if !(sp.grid_m.is_finite() && (2e-5..=2e-3).contains(&sp.grid_m)) {
                return Err(invalid(
                    path,
                    &text,
                    "grid_m",
                    "grid_m must be in [2e-5, 2e-3] m".into(),
                    sp.grid_m.to_string(),
                ));
            }
        }
        let name = spec
            .name
            .clone()
            .unwrap_or_else(|| super::file_stem(path, "study"));
        Ok(Self {
            spec,
            name,
            file: path.to_path_buf(),
        })
    }

    /// Number of jobs: the cases, plus one for the ellipse sweep and the switch-blade maps.
    pub fn job_count(&self) -> usize {
        self.spec.cases.len()
            + usize::from(self.spec.ellipse.is_some() || self.spec.switch_pressure.is_some())
    }

    /// The scenario of case `i`, overrides applied.
    pub fn scenario(&self, i: usize) -> Result<Scenario, ScenarioError> {
        let c = &self.spec.cases[i];
        let base = self.file.parent().unwrap_or(Path::new("."));
        let mut s = Scenario::from_file(base.join(&c.scenario))?;
        s.name = c.name.clone();
        if let Some(v) = c.speed_kmh {
            s = s.with_speed_kmh(v)?;
        }
        if let Some(d) = c.distance_m {
            s.spec.distance_m = Some(d);
            s.spec.duration_s = None;
        }
        Ok(s)
    }

    /// Runs the jobs of `shard` (all without one) into `out_dir`; `progress(case, distance,
    /// total, realtime)` reports each running case.
    pub fn run(
        &self,
        out_dir: &Path,
        shard: Option<Shard>,
        progress: &(dyn Fn(&str, super::Progress) + Sync),
    ) -> Result<StudyResult, ScenarioError> {
        let wall = Instant::now();
        let jobs: Vec<usize> = (0..self.job_count())
            .filter(|i| shard.is_none_or(|s| i % s.count == s.index - 1))
            .collect();
        // read every scenario first: a bad file fails the study before anything runs
        let scenarios: Vec<(usize, Scenario)> = jobs
            .iter()
            .filter(|&&i| i < self.spec.cases.len())
            .map(|&i| self.scenario(i).map(|s| (i, s)))
            .collect::<Result<_, _>>()?;
        let with_ellipse = jobs.contains(&self.spec.cases.len());
        let (cases, ellipse) = rayon::join(
            || {
                scenarios
                    .par_iter()
                    .map(|(i, s)| {
                        let summary = s.run(&out_dir.join(&s.name), |p| progress(&s.name, p))?;
                        Ok(CaseResult {
                            name: s.name.clone(),
                            index: *i,
                            scenario: self.spec.cases[*i].scenario.display().to_string(),
                            speed_kmh: s.spec.speed_kmh,
                            summary,
                        })
                    })
                    .collect::<Result<Vec<_>, ScenarioError>>()
            },
            || -> Result<(Vec<EllipsePoint>, Vec<SwitchPressurePoint>), ScenarioError> {
                if !with_ellipse {
                    return Ok((Vec::new(), Vec::new()));
                }
                let dir = out_dir.join("contact_ellipse");
                let e = match &self.spec.ellipse {
                    Some(e) => ellipse_sweep(e, &dir)?,
                    None => Vec::new(),
                };
                let p = match &self.spec.switch_pressure {
                    Some(p) => switch_pressure(p, &dir)?,
                    None => Vec::new(),
                };
                Ok((e, p))
            },
        );
        let (ellipse, switch_pressure) = ellipse?;
        let mut cases = cases?;
        cases.sort_by_key(|c| c.index);
        Ok(StudyResult {
            study: self.name.clone(),
            total_cases: self.job_count(),
            shard: shard.map(|s| format!("{}/{}", s.index, s.count)),
            wall_s: wall.elapsed().as_secs_f64(),
            cases,
            ellipse,
            switch_pressure,
        })
    }
}

/// The contact ellipse of the seed's Figs 14–17: S1002 on 60E1 1:40 under each load, at
/// lateral shifts −max … +max; writes `ellipse.csv` and `contact_ellipse.png` into `dir`.
pub fn ellipse_sweep(spec: &EllipseSpec, dir: &Path) -> Result<Vec<EllipsePoint>, ScenarioError> {
    crate::app::output::create_dir(dir)?;
    let pair = WheelsetOnRails::standard(0.43, ContactModel::new(ContactMaterial::default()))
        .map_err(|e| ScenarioError::Invalid {
            file: "[ellipse]".into(),
            line: 0,
            problem: format!("the wheelset does not fit the rails: {e}"),
            value: String::new(),
        })?;
    let n = (spec.shift_max_m / spec.shift_step_m).floor() as i64;
    let mut points = Vec::new();
    for &load in &spec.loads_n {
        for j in -n..=n {
            let y = j as f64 * spec.shift_step_m;
            // no equilibrium at this shift (a jump of the contact point): left out
            let Ok(c) = pair.loaded_contact(y, 0.0, load, 30.0) else {
                continue;
            };
            for (k, side) in crate::contact::geometry::Side::BOTH.into_iter().enumerate() {
                for (i, p) in c.patches[k].iter().enumerate() {
                    points.push(EllipsePoint {
                        load_n: load,
                        shift_m: y,
                        side: side_name(side).into(),
                        patch: i,
                        normal_force_n: p.normal_force_n,
                        a_m: p.hertz.a_m,
                        b_m: p.hertz.b_m,
                        p0_pa: p.hertz.p0_pa,
                        contact_angle_rad: p.point.contact_angle_rad,
                        y_track_m: p.point.y_track_m,
                    });
                }
            }
        }
    }
    let mut csv = String::from(
        "load_n,shift_m,side,patch,normal_force_n,a_m,b_m,p0_pa,contact_angle_rad,y_track_m\n",
    );
    for p in &points {
        csv.push_str(&format!(
            "{},{:.6},{},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}\n",
            p.load_n,
            p.shift_m,
            p.side,
            p.patch,
            p.normal_force_n,
            p.a_m,
            p.b_m,
            p.p0_pa,
            p.contact_angle_rad,
            p.y_track_m
        ));
    }
    write_atomic(&dir.join("ellipse.csv"), csv.as_bytes())?;
    // a and b of the left wheel's most loaded patch against the shift, a pair of lines per load
    let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for &load in &spec.loads_n {
        let sel = |f: fn(&EllipsePoint) -> f64| -> Vec<(f64, f64)> {
            let mut out: Vec<(f64, f64)> = Vec::new();
            let mut best: Option<&EllipsePoint> = None;
            let left = points
                .iter()
                .filter(|p| p.load_n == load && p.side == "left");
            for p in left {
                match best {
                    Some(b) if b.shift_m == p.shift_m => {
                        if p.normal_force_n > b.normal_force_n {
                            best = Some(p);
                        }
                    }
                    _ => {
                        if let Some(b) = best {
                            out.push((b.shift_m * 1e3, f(b) * 1e3));
                        }
                        best = Some(p);
                    }
                }
            }
            if let Some(b) = best {
                out.push((b.shift_m * 1e3, f(b) * 1e3));
            }
            out
        };
        lines.push((format!("a, N = {:.0} kN", load / 1e3), sel(|p| p.a_m)));
        lines.push((format!("b, N = {:.0} kN", load / 1e3), sel(|p| p.b_m)));
    }
    let series: Vec<Series<'_>> = lines
        .iter()
        .map(|(l, p)| Series {
            label: l,
            points: p,
        })
        .collect();
    line_chart(
        &dir.join("contact_ellipse.png"),
        "contact ellipse, left wheel (most loaded patch): S1002 on 60E1 1:40",
        "lateral shift of the wheelset [mm]",
        "semi-axis [mm]",
        &series,
    )?;
    Ok(points)
}

/// The seed's Figs 12–13: the contact of an S1002 wheel on a switch-blade section (cut from
/// 60E1 1:40 to `top_width_m`) on elastic half-spaces under each load; writes
/// `switch_pressure_<load>kN.png` into `dir`.
pub fn switch_pressure(
    spec: &SwitchPressureSpec,
    dir: &Path,
) -> Result<Vec<SwitchPressurePoint>, ScenarioError> {
    use crate::contact::geometry::{Side, WheelsetPose};
    use crate::contact::normal::half_space::{solve_wheel, PressureOptions};
    crate::app::output::create_dir(dir)?;
    let bad = |problem: String| ScenarioError::Invalid {
        file: "[switch_pressure]".into(),
        line: 0,
        problem,
        value: String::new(),
    };
    let inc = (1.0f64 / 40.0).atan();
    let rail = RailProfile::e60e1().inclined_by(inc);
    let ws = WheelsetOnRails::asymmetric(
        [WheelProfile::s1002(), WheelProfile::s1002()],
        [0.43, 0.43],
        1.360,
        [rail.blade_section(spec.top_width_m), rail],
        1.435,
        ContactModel::new(ContactMaterial::default()),
    )
    .map_err(|e| bad(format!("the wheelset does not fit the rails: {e}")))?;
    let mut out = Vec::new();
    for &load in &spec.loads_n {
        let c = ws
            .loaded_contact(spec.shift_m, 0.0, load, 30.0)
            .map_err(|e| bad(format!("no contact at {load} N: {e}")))?;
        let pose = WheelsetPose::from_shift(spec.shift_m, c.z_m, c.roll_rad, 0.0);
        let solved = solve_wheel(
            &ws.wheel(Side::Left),
            &ws.rail(Side::Left),
            &pose,
            &c.patches[0],
            ws.model.e_star_pa(),
            spec.grid_m,
            &PressureOptions::default(),
        )
        .map_err(|e| bad(e.to_string()))?;
        let Some(s) = solved.first() else { continue };
        let name = format!("switch_pressure_{:.0}kN.png", load / 1e3);
        crate::app::output::plot::pressure_map(
            &dir.join(&name),
            &format!(
                "switch blade {:.0} mm wide, N = {:.1} kN: p max {:.0} MPa (Hertz {:.0} MPa)",
                spec.top_width_m * 1e3,
                s.solution.normal_force_n / 1e3,
                s.solution.p_max_pa / 1e6,
                s.hertz_p0_pa / 1e6
            ),
            &s.solution,
        )?;
        out.push(SwitchPressurePoint {
            load_n: load,
            normal_force_n: s.solution.normal_force_n,
            area_m2: s.solution.area_m2,
            p_max_pa: s.solution.p_max_pa,
            hertz_p0_pa: s.hertz_p0_pa,
            hertz_area_m2: s.hertz_area_m2,
            map: format!("contact_ellipse/{name}"),
        });
    }
    Ok(out)
}

/// Joins the shard files in `out_dir` into `study.json` when all shards of some count N are
/// there; returns the joined result, or `None` when shards are missing.
pub fn merge(
    out_dir: &Path,
    study_name: Option<&str>,
) -> Result<Option<StudyResult>, ScenarioError> {
    let read_err = |p: &Path, e: String| ScenarioError::Invalid {
        file: p.display().to_string(),
        line: 0,
        problem: format!("not a shard result: {e}"),
        value: String::new(),
    };
    let entries = std::fs::read_dir(out_dir).map_err(|source| ScenarioError::Io {
        file: out_dir.display().to_string(),
        source,
    })?;
    let mut shards: Vec<(Shard, PathBuf)> = Vec::new();
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(rest) = name
            .strip_prefix("study_shard_")
            .and_then(|r| r.strip_suffix(".json"))
        else {
            continue;
        };
        let Some((i, n)) = rest.split_once("_of_") else {
            continue;
        };
        if let (Ok(index), Ok(count)) = (i.parse(), n.parse()) {
            shards.push((Shard { index, count }, e.path()));
        }
    }
    let Some(count) = shards.iter().map(|s| s.0.count).max() else {
        return Ok(None);
    };
    let mut parts: Vec<StudyResult> = Vec::new();
    for i in 1..=count {
        let Some((_, p)) = shards.iter().find(|s| s.0.count == count && s.0.index == i) else {
            return Ok(None);
        };
        let text = std::fs::read_to_string(p).map_err(|source| ScenarioError::Io {
            file: p.display().to_string(),
            source,
        })?;
        let r: StudyResult = serde_json::from_str(&text).map_err(|e| read_err(p, e.to_string()))?;
        if let Some(name) = study_name.filter(|n| *n != r.study) {
            return Err(read_err(
                p,
                format!("it belongs to study `{}`, not `{name}`", r.study),
            ));
        }
        parts.push(r);
    }
    let mut joined = StudyResult {
        study: parts[0].study.clone(),
        total_cases: parts[0].total_cases,
        shard: None,
        wall_s: parts.iter().map(|p| p.wall_s).sum(),
        cases: parts.iter().flat_map(|p| p.cases.clone()).collect(),
        ellipse: parts.iter().flat_map(|p| p.ellipse.clone()).collect(),
        switch_pressure: parts
            .iter()
            .flat_map(|p| p.switch_pressure.clone())
            .collect(),
    };
    joined.cases.sort_by_key(|c| c.index);
    write_study(out_dir, &joined, "study.json")?;
    Ok(Some(joined))
}

fn write_study(out_dir: &Path, r: &StudyResult, name: &str) -> Result<(), ScenarioError> {
    let path = out_dir.join(name);
    let json = serde_json::to_string_pretty(r).map_err(|e| OutputError::Io {
        file: path.display().to_string(),
        source: std::io::Error::other(e),
    })?;
    write_atomic(&path, json.as_bytes())?;
    Ok(())
}

/// The default study file: `tracks/scenarios/seed_study.toml` under the current directory, or
/// in the source tree this binary was built from.
pub fn default_study_file() -> PathBuf {
    let local = PathBuf::from("tracks/scenarios/seed_study.toml");
    if local.exists() {
        local
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join(local)
    }
}

/// `rapier-rail study` (and `rapier-rail` without arguments): runs or merges, and says where
/// the results are.
pub fn run_cli(
    file: Option<&Path>,
    out_dir: &Path,
    shard: Option<&str>,
    merge_only: bool,
) -> Result<String, Box<dyn std::error::Error>> {
    if merge_only {
        return Ok(match merge(out_dir, None)? {
            Some(r) => format!(
                "joined {} cases into {}",
                r.cases.len(),
                out_dir.join("study.json").display()
            ),
            None => format!("shards missing in {}: nothing joined", out_dir.display()),
        });
    }
    let file = file.map_or_else(default_study_file, Path::to_path_buf);
    let study = Study::from_file(&file)?;
    let shard = shard.map(Shard::parse).transpose()?;
    crate::app::output::create_dir(out_dir)?;
    let multi = indicatif::MultiProgress::new();
    let bars: std::sync::Mutex<std::collections::HashMap<String, indicatif::ProgressBar>> =
        Default::default();
    let progress = |name: &str, p: super::Progress| {
        let Ok(mut bars) = bars.lock() else { return };
        let bar = bars
            .entry(name.to_string())
            .or_insert_with(|| multi.add(crate::app::cli::progress_bar(name, p.total_m)));
        bar.set_position(p.distance_m.max(0.0) as u64);
        bar.set_message(format!("{:.1}× real time", p.realtime_factor));
    };
    eprintln!(
        "rapier-rail: study `{}` ({}), {} jobs{} into {}",
        study.name,
        file.display(),
        study.job_count(),
        shard.map_or(String::new(), |s| format!(
            ", shard {}/{}",
            s.index, s.count
        )),
        out_dir.display()
    );
    let result = study.run(out_dir, shard, &progress)?;
    if let Ok(bars) = bars.lock() {
        for b in bars.values() {
            b.finish_and_clear();
        }
    }
    let mut report = String::new();
    for c in &result.cases {
        let front = c.summary.wheels.first();
        report.push_str(&format!(
            "{:<28} {:>6.0} km/h  {:>7.1} m  {:>6.1}× real time  front-left normal force mean {:>7.2} kN, max {:>7.2} kN, mean of 5 largest {:>7.2} kN\n",
            c.name,
            c.speed_kmh,
            c.summary.distance_m,
            c.summary.realtime_factor,
            front.map_or(0.0, |w| w.normal_force_n.mean / 1e3),
            front.map_or(0.0, |w| w.normal_force_n.max / 1e3),
            front.map_or(0.0, |w| w.normal_force_n.mean_of_5_largest / 1e3),
        ));
    }
    match shard {
        None => {
            write_study(out_dir, &result, "study.json")?;
            report.push_str(&format!(
                "study `{}`: {} jobs in {:.1} s; results in {} (study.json, one directory per case with wheels.csv, summary.json and plots; contact_ellipse/)",
                result.study,
                result.total_cases,
                result.wall_s,
                out_dir.display()
            ));
        }
        Some(s) => {
            write_study(out_dir, &result, &s.file_name())?;
            report.push_str(&format!(
                "shard {}/{} of study `{}`: {} jobs in {:.1} s into {}",
                s.index,
                s.count,
                result.study,
                result.cases.len() + usize::from(!result.ellipse.is_empty()),
                result.wall_s,
                out_dir.display()
            ));
            if merge(out_dir, Some(&result.study))?.is_some() {
                report.push_str(&format!(
                    "\nall {} shards present: joined into {}",
                    s.count,
                    out_dir.join("study.json").display()
                ));
            }
        }
    }
    Ok(report)
}
