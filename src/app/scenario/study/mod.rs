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

mod figures;
mod results;
mod shard;
mod spec;

pub use figures::{ellipse_sweep, switch_pressure};
pub use results::{CaseResult, EllipsePoint, StudyResult, SwitchPressurePoint};
pub use shard::{merge, Shard};
pub use spec::{CaseSpec, EllipseSpec, StudySpec, SwitchPressureSpec};

use super::{Scenario, ScenarioError};
use crate::track::file::toml_error_message;
use shard::write_study;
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
        check(&spec, path, &text)?;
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
