//! Scenario files: what one run simulates (vehicle, track, speed, distance, time step,
//! irregularities, outputs), and the run itself with its results ([`Scenario::run`]). A
//! [`study`] is a list of scenarios run in parallel.
//!
//! ```toml
//! # tracks/scenarios/straight_irregular.toml; every key has the default shown
//! name = "straight_irregular"        # default: the file name
//! vehicle = "../../../urdf/coach.urdf"  # URDF file relative to this file (default: the seed's coach)
//! track = "../straight.toml"         # track file relative to this file (default: rigid straight
//!                                    # 60E1 1:40 track)
//! route = "through"                  # a turnout's route (default: the track file's)
//! rails = "track_file"               # "rigid", "flexible" (the track file's [flexible] table or
//!                                    # the defaults) or "track_file" (as the file says)
//! speed_kmh = 100.0
//! start_m = 50.0                     # station of the vehicle centre at t = 0
//! distance_m = 300.0                 # or duration_s = 10.0 (not both)
//! dt_s = 2.5e-4                      # time step (the time-step study's choice)
//! friction = 0.3                     # wheel–rail Coulomb friction coefficient
//! tangential = "kalker_she"          # creep forces: linear Kalker + Shen–Hedrick–Elkins, or
//!                                    # "fastsim" (Kalker's FASTSIM on the Hertz ellipse)
//! fastsim_points = 10                # FASTSIM: strips across and points along the ellipse
//! conformal_contact = false          # half-space laws for conformal points (ConformalContact)
//! zone_patches = true                # one patch per interpenetration zone (false: one Hertz
//!                                    # point per minimum of the gap)
//!
//! [irregularities]                   # optional (absent: the design geometry)
//! spectrum = "ore_b176_low"          # see IrregularitySpec for every key
//! seed = 1
//!
//! [output]
//! sample_interval_s = 1e-3           # wheels.csv and plots; statistics use every step
//! plots = true
//! plot_wheelset = 1                  # the wheelset the plots show: 1 the front one, or a link name
//! record_from_m = 0.0                # distance run before the statistics start
//!
//! [wear]
//! archard_k = 1e-4
//! hardness_pa = 3e9
//!
//! [rail_steel]                       # the fatigue outputs' steel (default R260)
//! yield_stress_pa = 480e6
//! shear_yield_pa = 277e6             # default yield_stress_pa / √3
//!
//! [wheel_steel]                      # the same for the wheel (default ER7, 520e6)
//! yield_stress_pa = 520e6
//!
//! [[loads]]                          # optional, any number: a force on a vehicle body
//! body = "wheelset_1"                # link name in the vehicle file
//! force_n = [0.0, 1.5e5, 0.0]        # local track frame at the body [N] (y to the left)
//! from_s = 0.5                       # start [s] (default 0)
//! ramp_s = 1.0                       # linear ramp to full [s] (default 0: a step)
//! until_s = 3.0                      # end [s] (default: the end of the run)
//! ```
//!
//! Unknown keys and out-of-range values are errors naming the file and line.

pub(crate) mod fingerprint;
mod parse;
mod plots;
pub(crate) use parse::check_speed;
mod results;
mod run;
mod spec;
pub mod step_study;
pub mod study;

pub use run::{RunRecord, Started};

pub use spec::{LoadSpec, OutputSpec, RailsChoice, ScenarioSpec, Tangential, WheelsetChoice};

use std::path::{Path, PathBuf};

use crate::app::output::OutputError;
use crate::sim::SimError;
use crate::track::irregularity::IrregularityError;
use crate::track::TrackError;
use crate::vehicle::{VehicleError, VehicleModel};

/// The coach of the paper's Table 1 (`urdf/coach.urdf`), compiled in: the default vehicle.
pub const COACH_URDF: &str = include_str!("../../../urdf/coach.urdf");

/// Errors of a scenario.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{file}: cannot read the scenario: {source}")]
    Io {
        /// File.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// TOML syntax, an unknown key or a wrong type.
    #[error("{file}:{message}")]
    Parse {
        /// File.
        file: String,
        /// Line and what the parser said.
        message: String,
    },
    /// A value is out of range.
    #[error("{}: {problem} (value: {value})", crate::limits::at(file, *line))]
    Invalid {
        /// File.
        file: String,
        /// 1-based line of the key that set the value (0: no key did, the default was used;
        /// the message then names the file alone).
        line: usize,
        /// What is wrong.
        problem: String,
        /// The value.
        value: String,
    },
    /// The vehicle file.
    #[error("scenario {scenario}: {source}")]
    Vehicle {
        /// Scenario file.
        scenario: String,
        /// Cause.
        source: Box<VehicleError>,
    },
    /// The track file.
    #[error("scenario {scenario}: {source}")]
    Track {
        /// Scenario file.
        scenario: String,
        /// Cause.
        source: Box<TrackError>,
    },
    /// The irregularities.
    #[error("scenario {scenario}: {source}")]
    Irregularity {
        /// Scenario file.
        scenario: String,
        /// Cause.
        source: IrregularityError,
    },
    /// The simulation.
    #[error("scenario {scenario}: {source}")]
    Sim {
        /// Scenario name.
        scenario: String,
        /// Cause.
        source: Box<SimError>,
    },
    /// Writing the results.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A signal stopped the run (its results up to then are written, flagged `stopped`).
    #[error(
        "scenario {scenario}: interrupted at t = {time_s:.4} s, {distance_m:.2} m run: the \
         results up to then are written (summary.json `stopped`)"
    )]
    Interrupted {
        /// Scenario name.
        scenario: String,
        /// Simulated time reached \[s\].
        time_s: f64,
        /// Distance run \[m\].
        distance_m: f64,
    },
}

/// The file's name without extension (`fallback` when it has none).
pub(crate) fn file_stem(file: &Path, fallback: &str) -> String {
    file.file_stem()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| fallback.into())
}

/// A scenario ready to run: its spec, where it came from, and the vehicle.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The spec (overrides applied).
    pub spec: ScenarioSpec,
    /// Name.
    pub name: String,
    /// The scenario file (for messages and relative paths; empty for a built one).
    pub file: PathBuf,
    /// The vehicle.
    pub vehicle: VehicleModel,
    /// The file's text, for the lines of its keys in later messages.
    pub(crate) key_lines: KeyLines,
}

/// The lines of a scenario file's keys, for messages about values derived after parsing, and
/// where a key's value came from instead when a study's case set it.
#[derive(Clone, Debug, Default)]
pub(crate) struct KeyLines {
    text: std::sync::Arc<str>,
    /// Keys a study's case overrides, and the case.
    overrides: Vec<(&'static str, std::sync::Arc<CaseOrigin>)>,
}

/// The study case that overrides some of a scenario's keys: its file and text (the line of a
/// key is found only when a message needs it) and its place.
#[derive(Debug)]
pub(crate) struct CaseOrigin {
    /// The study file.
    pub(crate) file: PathBuf,
    /// Its text.
    pub(crate) text: std::sync::Arc<str>,
    /// The case's index (0-based), name and place in the file.
    pub(crate) case: (usize, String, study::CaseSource),
}

impl KeyLines {
    /// Of this file's text.
    pub(crate) fn of(text: &str) -> Self {
        Self {
            text: text.into(),
            overrides: Vec::new(),
        }
    }

    /// Notes that `key` was set by the study's case `origin`.
    pub(crate) fn overridden(&mut self, key: &'static str, origin: std::sync::Arc<CaseOrigin>) {
        self.overrides.push((key, origin));
    }

    /// Whether a study's case set any key.
    pub(crate) fn is_overridden(&self) -> bool {
        !self.overrides.is_empty()
    }

    /// Where the value of the first of `keys` came from, as (file, line) for a message: the
    /// study's case that set it (its line within the first), else this scenario `file` and
    /// the line of the first key it sets.
    pub(crate) fn blame(&self, file: &Path, keys: &[&str]) -> (String, usize) {
        for k in keys {
            if let Some((key, o)) = self.overrides.iter().find(|o| o.0 == *k) {
                let line = study::case_key_line(&o.text, (o.case.0, o.case.2), key);
                let file = format!("{}:{line} (case `{}`)", o.file.display(), o.case.1);
                return (file, 0);
            }
        }
        (file.display().to_string(), self.line(keys))
    }

    /// The line of the first of `keys` the file sets (0 if none: all defaults).
    pub(crate) fn line(&self, keys: &[&str]) -> usize {
        keys.iter()
            .map(|k| crate::track::file::line_of(&self.text, k, 0))
            .find(|&l| l > 0)
            .unwrap_or(0)
    }
}

/// Progress of a run, reported every few hundred steps.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Distance run so far \[m\].
    pub distance_m: f64,
    /// Distance to run \[m\].
    pub total_m: f64,
    /// Simulated seconds per wall second so far.
    pub realtime_factor: f64,
}

impl Scenario {
    /// Reads a scenario file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let text = crate::limits::read_text(path).map_err(|source| ScenarioError::Io {
            file: path.display().to_string(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Sets the speed [km/h] (the `--speed-kmh` override).
    pub fn with_speed_kmh(mut self, v: f64) -> Result<Self, ScenarioError> {
        parse::check_speed(v).map_err(|p| self.override_error("--speed-kmh", p, v))?;
        self.spec.speed_kmh = v;
        self.check_override("--speed-kmh")?;
        Ok(self)
    }

    /// Sets the wheel–rail friction coefficient (the `friction` key; an override).
    pub fn with_friction(mut self, mu: f64) -> Result<Self, ScenarioError> {
        parse::check_friction(mu).map_err(|p| self.override_error("friction override", p, mu))?;
        self.spec.friction = mu;
        Ok(self)
    }

    /// An override's value refused: the file, what set it, the problem and the value.
    fn override_error(&self, what: &str, problem: String, value: f64) -> ScenarioError {
        ScenarioError::Invalid {
            file: format!("{} ({what})", self.file.display()),
            line: 0,
            problem,
            value: crate::limits::show(value),
        }
    }

    /// Whether the run draws its PNG plots (the `[output] plots` key).
    pub fn with_plots(mut self, on: bool) -> Self {
        self.spec.output.plots = on;
        self
    }

    /// The run's size checked again after an override (`what` names it in the message).
    pub(crate) fn check_override(&self, what: &str) -> Result<(), ScenarioError> {
        parse::check_samples(self, &|key, problem, value| {
            // the study case's line of the value it overrides, if it set one
            let (file, line) = self
                .key_lines
                .blame(&self.file, &[key, "speed_kmh", "dt_s"]);
            let file = if self.key_lines.is_overridden() {
                file
            } else {
                format!("{} ({what})", self.file.display())
            };
            ScenarioError::Invalid {
                file,
                line: if self.key_lines.is_overridden() {
                    line
                } else {
                    0
                },
                problem: problem.into(),
                value,
            }
        })
    }

    /// Distance the vehicle runs \[m\].
    pub fn distance_m(&self) -> f64 {
        match (self.spec.distance_m, self.spec.duration_s) {
            (Some(d), _) => d,
            (None, Some(t)) => t * self.spec.speed_kmh / 3.6,
            (None, None) => 300.0,
        }
    }

    /// Simulated time \[s\].
    pub fn duration_s(&self) -> f64 {
        self.distance_m() / (self.spec.speed_kmh / 3.6)
    }

    pub(crate) fn base_dir(&self) -> &Path {
        self.file.parent().unwrap_or(Path::new("."))
    }
}
