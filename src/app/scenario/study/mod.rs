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
//! dt_s = 5e-4                          # optional: overrides the scenario's
//! friction = 0.2                       # optional: overrides the scenario's
//! vehicle = "../../urdf/mbench_coach.urdf" # optional, relative to this file
//! track = "../curve_r400.toml"         # optional, relative to this file
//! spectrum = "ore_b176_high"           # optional: the irregularities' spectrum
//! irregularity_seed = 2                # optional: their random phases' seed
//!
//! [ellipse]                            # optional: the contact ellipse against lateral shift
//! loads_n = [12000.0, 13000.0, 17000.0, 22000.0]
//! shift_max_m = 0.008                  # shifts −max … +max (default 8 mm)
//! shift_step_m = 0.0005                # (default 0.5 mm)
//! ```
//!
//! A case that derails or goes unstable is a result (its summary flagged `stopped`, with
//! `derailed`), and the study goes on; any other error ends it.
//!
//! Results: `DIR/<case>/` as `rapier-rail simulate` writes them, `DIR/contact_ellipse/`
//! (`ellipse.csv`, `contact_ellipse.png`), `DIR/study_summary.csv` (one row per case: [`CaseRow`])
//! and, last, `DIR/study.json`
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

mod figures;
mod plots;
mod results;
mod shard;
mod spec;
mod sweep;
mod table;

pub use figures::{ellipse_sweep, switch_pressure};
pub use plots::study_plots;
pub use results::{CaseParameters, CaseResult, EllipsePoint, StudyResult, SwitchPressurePoint};
pub use shard::{merge, merge_once, write_study, Shard};
pub(crate) use spec::case_key_line;
pub use spec::{CaseSource, CaseSpec, EllipseSpec, StudySpec, SwitchPressureSpec};
pub use sweep::{Combine, SweepSpec};
pub use table::{case_rows, study_csv, CaseRow};

use super::{Scenario, ScenarioError};
use crate::app::output::Summary;
use crate::sim::SimError;
use crate::track::file::toml_error_message;
use spec::check;

/// A study read from its file.
#[derive(Clone, Debug)]
pub struct Study {
    /// The spec.
    pub spec: StudySpec,
    /// Name.
    pub name: String,
    /// The study file.
    pub file: PathBuf,
    /// Its text (for the lines of the cases' keys in messages).
    text: std::sync::Arc<str>,
}

impl Study {
    /// Reads a study file (the scenarios are read when run, but checked here).
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let text = crate::limits::read_text(path).map_err(|source| ScenarioError::Io {
            file: path.display().to_string(),
            source,
        })?;
        let mut spec: StudySpec = toml::from_str(&text).map_err(|e| ScenarioError::Parse {
            file: path.display().to_string(),
            message: toml_error_message(&text, &e),
        })?;
        spec.expand_sweeps(path, &text)?;
        check(&spec, path, &text)?;
        let name = spec
            .name
            .clone()
            .unwrap_or_else(|| super::file_stem(path, "study"));
        Ok(Self {
            spec,
            name,
            file: path.to_path_buf(),
            text: text.as_str().into(),
        })
    }

    /// The fingerprint of the study's contents as parsed (hex).
    pub fn hash(&self) -> String {
        let mut h = crate::fingerprint::Fnv::new();
        h.feed(
            serde_json::to_string(&self.spec)
                .unwrap_or_default()
                .as_bytes(),
        );
        format!("{:016x}", h.0)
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
        // (the speed is checked with the study file's cases)
        let origin = std::sync::Arc::new(super::CaseOrigin {
            file: self.file.clone(),
            text: self.text.clone(),
            case: (i, c.name.clone(), c.source),
        });
        let mut set = |key: &'static str| s.key_lines.overridden(key, origin.clone());
        if let Some(v) = c.speed_kmh {
            set("speed_kmh");
            s.spec.speed_kmh = v;
        }
        if let Some(d) = c.distance_m {
            set("distance_m");
            s.spec.distance_m = Some(d);
            s.spec.duration_s = None;
        }
        if let Some(dt) = c.dt_s {
            set("dt_s");
            s.spec.dt_s = dt;
        }
        if let Some(mu) = c.friction {
            set("friction");
            s.spec.friction = mu;
        }
        if let Some(t) = &c.track {
            set("track");
            s.spec.track = Some(absolute(base, t));
        }
        if let Some(v) = &c.vehicle {
            set("vehicle");
            let file = absolute(base, v);
            s.vehicle = crate::vehicle::VehicleModel::from_urdf_file(&file).map_err(|e| {
                ScenarioError::Vehicle {
                    scenario: format!("{}, case `{}`", self.file.display(), c.name),
                    source: Box::new(e),
                }
            })?;
            s.spec.vehicle = Some(file);
        }
        self.set_irregularities(&mut s, i)?;
        s.check_override(&format!("{}, case `{}`", self.file.display(), c.name))?;
        Ok(s)
    }

    /// Case `i`'s irregularity overrides (`irregularity_seed`, `spectrum`) applied to `s`.
    fn set_irregularities(&self, s: &mut Scenario, i: usize) -> Result<(), ScenarioError> {
        let c = &self.spec.cases[i];
        if c.irregularity_seed.is_none() && c.spectrum.is_none() {
            return Ok(());
        }
        let irr = match (&mut s.spec.irregularities, c.spectrum) {
            (Some(irr), _) => irr,
            (slot @ None, Some(_)) => {
                slot.insert(crate::track::irregularity::IrregularitySpec::default())
            }
            (None, None) => {
                return Err(ScenarioError::Invalid {
                    file: self.file.display().to_string(),
                    line: spec::case_key_line(&self.text, (i, c.source), "irregularity_seed"),
                    problem: format!(
                        "case `{}`: its scenario has no [irregularities] to seed (give a \
                         spectrum too)",
                        c.name
                    ),
                    value: c
                        .irregularity_seed
                        .map_or_else(String::new, |v| v.to_string()),
                })
            }
        };
        if let Some(seed) = c.irregularity_seed {
            irr.seed = seed;
        }
        if let Some(sp) = c.spectrum {
            irr.spectrum = Some(sp);
        }
        Ok(())
    }

    /// Runs the jobs of `shard` (all without one) into `out_dir`; `progress(case, distance,
    /// total, realtime)` reports each running case.
    pub fn run(
        &self,
        out_dir: &Path,
        shard: Option<Shard>,
        progress: &(dyn Fn(&str, super::Progress) + Sync),
    ) -> Result<StudyResult, ScenarioError> {
        self.run_resuming(out_dir, shard, false, progress)
    }

    /// [`Study::run`]; with `resume`, a case whose complete results are already in its
    /// directory for the same inputs (the `input_hash` of its `summary.json`, written last
    /// and atomically, equals the case's) is not run again: its summary is reused.
    pub fn run_resuming(
        &self,
        out_dir: &Path,
        shard: Option<Shard>,
        resume: bool,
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
                        let dir = out_dir.join(&s.name);
                        let done = if resume { reusable(&dir, s)? } else { None };
                        let summary = match done {
                            Some(summary) => summary,
                            None => run_case(s, &dir, progress)?,
                        };
                        Ok(CaseResult {
                            name: s.name.clone(),
                            index: *i,
                            scenario: self.spec.cases[*i].scenario.display().to_string(),
                            speed_kmh: s.spec.speed_kmh,
                            parameters: results::CaseParameters::of(s),
                            summary,
                        })
                    })
                    .collect::<Result<Vec<_>, ScenarioError>>()
            },
            || -> Result<(Vec<EllipsePoint>, Vec<SwitchPressurePoint>), ScenarioError> {
                if !with_ellipse {
                    return Ok((Vec::new(), Vec::new()));
                }
                let dir = out_dir.join(spec::ELLIPSE_DIR);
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
            study_hash: Some(self.hash()),
            wall_s: wall.elapsed().as_secs_f64(),
            cases,
            ellipse,
            switch_pressure,
        })
    }
}

/// Runs one case into `dir`: its summary, also when the run derailed or went unstable (what a
/// sweep looks for: the run wrote its results up to the stop, flagged `stopped`, and the study
/// goes on); any other error (a bad input, a signal) ends the study.
fn run_case(
    s: &Scenario,
    dir: &Path,
    progress: &(dyn Fn(&str, super::Progress) + Sync),
) -> Result<Summary, ScenarioError> {
    match s.run(dir, |p| progress(&s.name, p)) {
        Ok(summary) => Ok(summary),
        Err(ScenarioError::Sim { source, .. })
            if matches!(*source, SimError::Derailed(_) | SimError::Unstable { .. }) =>
        {
            let path = dir.join("summary.json");
            let text = crate::limits::read_text(&path).map_err(|source| ScenarioError::Io {
                file: path.display().to_string(),
                source,
            })?;
            serde_json::from_str(&text).map_err(|e| ScenarioError::Invalid {
                file: path.display().to_string(),
                line: 0,
                problem: format!("the stopped run's summary does not read: {e}"),
                value: String::new(),
            })
        }
        Err(e) => Err(e),
    }
}

/// The summary in `dir` if it is the complete result of `scenario` with its present inputs.
fn reusable(dir: &Path, scenario: &Scenario) -> Result<Option<Summary>, ScenarioError> {
    // our own results are regular files: a link (to /dev/zero, to another study's), a pipe or
    // a device is not one, and is run again
    let path = dir.join("summary.json");
    if !std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_file()) {
        return Ok(None);
    }
    let Ok(text) = crate::limits::read_text(&path) else {
        return Ok(None);
    };
    let Ok(summary) = serde_json::from_str::<Summary>(&text) else {
        return Ok(None);
    };
    // a run a signal stopped is run again; one that derailed or went unstable is a result
    if summary.stopped.is_some() && summary.derailed.is_none() && !summary.unstable() {
        return Ok(None);
    }
    // the files the summary lists, as written (a wheels.csv missing or cut short is run again)
    if !summary.files_intact(dir) {
        return Ok(None);
    }
    let here = scenario.input_hash()?;
    Ok((summary.input_hash.as_deref() == Some(here.as_str())).then_some(summary))
}

/// `path` relative to `base` (the study file's folder), made absolute where it can be (a
/// scenario resolves it against its own folder: an absolute path stays as it is).
fn absolute(base: &Path, path: &Path) -> PathBuf {
    let joined = base.join(path);
    std::path::absolute(&joined).unwrap_or(joined)
}

/// The default study file: `tracks/scenarios/seed_study.toml` under the current directory (a
/// checkout of the repository), else the copy built into the binary, written with the files it
/// names (scenarios, vehicle, tracks) into [`default_study_dir`] if it is not there yet — so an
/// installed binary runs it from any folder.
pub fn default_study_file() -> Result<PathBuf, ScenarioError> {
    let local = PathBuf::from("tracks/scenarios/seed_study.toml");
    if local.exists() {
        return Ok(local);
    }
    let dir = default_study_dir();
    for (name, text) in BUILT_IN_STUDY {
        let path = dir.join(name);
        let same = std::fs::read_to_string(&path).is_ok_and(|t| t == *text);
        if same {
            continue;
        }
        let io = |source| ScenarioError::Io {
            file: path.display().to_string(),
            source,
        };
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(io)?;
        }
        crate::app::output::write_atomic(&path, text.as_bytes())?;
    }
    Ok(dir.join(BUILT_IN_STUDY[0].0))
}

/// Where the built-in default study's files are written: `$XDG_DATA_HOME/rapier-rail/<version>`
/// (else `~/.local/share/rapier-rail/<version>`, else the temporary directory's).
pub fn default_study_dir() -> PathBuf {
    let base = std::env::var_os("XDG_DATA_HOME")
        .map(PathBuf::from)
        .filter(|p| p.is_absolute())
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/share")))
        .unwrap_or_else(std::env::temp_dir);
    base.join("rapier-rail").join(crate::VERSION)
}

/// The default study's files, built in: (path under [`default_study_dir`], text); the study
/// first.
const BUILT_IN_STUDY: [(&str, &str); 7] = [
    (
        "tracks/scenarios/seed_study.toml",
        include_str!("../../../../tracks/scenarios/seed_study.toml"),
    ),
    (
        "tracks/scenarios/straight_irregular.toml",
        include_str!("../../../../tracks/scenarios/straight_irregular.toml"),
    ),
    (
        "tracks/scenarios/turnout_through.toml",
        include_str!("../../../../tracks/scenarios/turnout_through.toml"),
    ),
    (
        "tracks/scenarios/turnout_diverging.toml",
        include_str!("../../../../tracks/scenarios/turnout_diverging.toml"),
    ),
    (
        "tracks/straight.toml",
        include_str!("../../../../tracks/straight.toml"),
    ),
    (
        "tracks/turnout_r1200.toml",
        include_str!("../../../../tracks/turnout_r1200.toml"),
    ),
    (
        "urdf/coach.urdf",
        include_str!("../../../../urdf/coach.urdf"),
    ),
];
