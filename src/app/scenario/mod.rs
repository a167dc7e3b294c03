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
//! plot_wheelset = 1                  # which wheelset the plots show (1: the front one)
//! record_from_m = 0.0                # distance run before the statistics start
//!
//! [wear]
//! archard_k = 1e-4
//! hardness_pa = 3e9
//! ```
//!
//! Unknown keys and out-of-range values are errors naming the file and line.

pub mod study;

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::contact::geometry::Side;
use crate::app::output::plot::{line_chart, Series};
use crate::app::output::{
    write_atomic, CsvWriter, OutputError, Summary, WearModel, WheelSample, WheelStats, WheelSummary,
};
use crate::contact::{ConformalContact, ContactModel, PatchModel, TangentialModel};
use crate::sim::{RailSystem, RailWorld, SimError, VehiclePlacement};
use crate::track::file::{line_of, toml_error_message};
use crate::track::flexible::FlexibleTrackConfig;
use crate::track::irregularity::{Irregularity, IrregularityError, IrregularitySpec};
use crate::track::turnout::Route;
use crate::track::{Level, Track, TrackError, TrackFile};
use crate::vehicle::{VehicleError, VehicleModel};

/// The seed's coach (`urdf/coach.urdf`), compiled in: the default vehicle.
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
    #[error("{file}:{line}: {problem} (value: {value})")]
    Invalid {
        /// File.
        file: String,
        /// 1-based line (0 if unknown).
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
}

/// Which rails a scenario runs on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RailsChoice {
    /// As the track file says (flexible when it has a `[flexible]` table).
    #[default]
    TrackFile,
    /// Rigid rails.
    Rigid,
    /// Flexible rails: the track file's `[flexible]` table, or the defaults.
    Flexible,
}

/// The creep-force model of a scenario.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Tangential {
    /// Linear Kalker saturated by Shen–Hedrick–Elkins (default).
    #[default]
    KalkerShe,
    /// FASTSIM on the Hertz ellipse.
    Fastsim,
}

/// The `[output]` table.
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Interval of the `wheels.csv` rows and plot points \[s\] (default 1e-3; rounded to whole
    /// steps).
    #[serde(default = "default_sample")]
    pub sample_interval_s: f64,
    /// Write the PNG plots (default true).
    #[serde(default = "yes")]
    pub plots: bool,
    /// 1-based index of the wheelset shown in the plots, front first (default 1).
    #[serde(default = "one")]
    pub plot_wheelset: usize,
    /// Distance run before the statistics and the records start \[m\] (default 0).
    #[serde(default)]
    pub record_from_m: f64,
}

fn default_sample() -> f64 {
    1e-3
}
fn yes() -> bool {
    true
}
fn one() -> usize {
    1
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            sample_interval_s: default_sample(),
            plots: true,
            plot_wheelset: 1,
            record_from_m: 0.0,
        }
    }
}

/// The contents of a scenario file (see the [module documentation](self) for the keys).
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// Name (default: the file name without extension).
    #[serde(default)]
    pub name: Option<String>,
    /// Vehicle URDF, relative to the scenario file (default: the seed's coach).
    #[serde(default)]
    pub vehicle: Option<PathBuf>,
    /// Track file, relative to the scenario file (default: rigid straight 60E1 track).
    #[serde(default)]
    pub track: Option<PathBuf>,
    /// Route through a turnout (default: the track file's).
    #[serde(default)]
    pub route: Option<Route>,
    /// Rigid or flexible rails (default: as the track file says).
    #[serde(default)]
    pub rails: RailsChoice,
    /// Forward speed [km/h] (default 100).
    #[serde(default = "default_speed")]
    pub speed_kmh: f64,
    /// Station of the vehicle centre at t = 0 \[m\] (default 50).
    #[serde(default = "default_start")]
    pub start_m: f64,
    /// Distance to run \[m\] (default 300 unless `duration_s` is given).
    #[serde(default)]
    pub distance_m: Option<f64>,
    /// Time to run \[s\] (instead of `distance_m`).
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// Time step \[s\] (default 2.5e-4).
    #[serde(default = "default_dt")]
    pub dt_s: f64,
    /// Wheel–rail friction coefficient (default 0.3).
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Creep-force model (default `kalker_she`).
    #[serde(default)]
    pub tangential: Tangential,
    /// FASTSIM's strips and points per strip (default 10).
    #[serde(default = "default_fastsim_points")]
    pub fastsim_points: usize,
    /// Half-space normal contact for conformal points, e.g. a flange root against a gauge
    /// corner (default false: Hertz everywhere; see
    /// [`ConformalContact`](crate::contact::ConformalContact)).
    #[serde(default)]
    pub conformal_contact: bool,
    /// One contact patch per interpenetration zone (default true; false: one Hertz point per
    /// minimum of the gap; see [`crate::contact::zone`]).
    #[serde(default = "default_true")]
    pub zone_patches: bool,
    /// Track irregularities (absent: none).
    #[serde(default)]
    pub irregularities: Option<IrregularitySpec>,
    /// Outputs.
    #[serde(default)]
    pub output: OutputSpec,
    /// Wear model.
    #[serde(default)]
    pub wear: WearModel,
}

fn default_speed() -> f64 {
    100.0
}
fn default_start() -> f64 {
    50.0
}
fn default_dt() -> f64 {
    2.5e-4
}
fn default_friction() -> f64 {
    0.3
}
fn default_fastsim_points() -> usize {
    10
}
fn default_true() -> bool {
    true
}

impl Default for ScenarioSpec {
    fn default() -> Self {
        Self {
            name: None,
            vehicle: None,
            track: None,
            route: None,
            rails: RailsChoice::TrackFile,
            speed_kmh: default_speed(),
            start_m: default_start(),
            distance_m: None,
            duration_s: None,
            dt_s: default_dt(),
            friction: default_friction(),
            tangential: Tangential::default(),
            fastsim_points: default_fastsim_points(),
            conformal_contact: false,
            zone_patches: true,
            irregularities: None,
            output: OutputSpec::default(),
            wear: WearModel::default(),
        }
    }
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
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            file: path.display().to_string(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses scenario text; `file` names it in messages and anchors relative paths.
    pub fn parse(text: &str, file: &Path) -> Result<Self, ScenarioError> {
        let fname = file.display().to_string();
        let spec: ScenarioSpec = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            file: fname.clone(),
            message: toml_error_message(text, &e),
        })?;
        let invalid = |key: &str, problem: &str, value: String| ScenarioError::Invalid {
            file: fname.clone(),
            line: line_of(text, key, 0),
            problem: problem.into(),
            value,
        };
        let s = &spec;
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !positive(s.speed_kmh) {
            return Err(invalid(
                "speed_kmh",
                "speed_kmh must be positive",
                s.speed_kmh.to_string(),
            ));
        }
        if !s.start_m.is_finite() {
            return Err(invalid(
                "start_m",
                "start_m must be finite",
                s.start_m.to_string(),
            ));
        }
        if s.distance_m.is_some() && s.duration_s.is_some() {
            return Err(invalid(
                "duration_s",
                "give distance_m or duration_s, not both",
                format!("{:?}", s.duration_s),
            ));
        }
        if let Some(d) = s.distance_m.filter(|&d| !positive(d)) {
            return Err(invalid(
                "distance_m",
                "distance_m must be positive",
                d.to_string(),
            ));
        }
        if let Some(d) = s.duration_s.filter(|&d| !positive(d)) {
            return Err(invalid(
                "duration_s",
                "duration_s must be positive",
                d.to_string(),
            ));
        }
        if !(positive(s.dt_s) && s.dt_s <= 2e-3) {
            return Err(invalid(
                "dt_s",
                "dt_s must be in (0, 2e-3] s",
                s.dt_s.to_string(),
            ));
        }
        if !(s.friction.is_finite() && s.friction >= 0.0 && s.friction < 2.0) {
            return Err(invalid(
                "friction",
                "friction must be in [0, 2)",
                s.friction.to_string(),
            ));
        }
        if !(2..=100).contains(&s.fastsim_points) {
            return Err(invalid(
                "fastsim_points",
                "fastsim_points must be 2 … 100",
                s.fastsim_points.to_string(),
            ));
        }
        let o = &s.output;
        if !(positive(o.sample_interval_s)) {
            return Err(invalid(
                "sample_interval_s",
                "sample_interval_s must be positive",
                o.sample_interval_s.to_string(),
            ));
        }
        if !(o.record_from_m.is_finite() && o.record_from_m >= 0.0) {
            return Err(invalid(
                "record_from_m",
                "record_from_m must be ≥ 0",
                o.record_from_m.to_string(),
            ));
        }
        if !(positive(s.wear.archard_k) && positive(s.wear.hardness_pa)) {
            return Err(invalid(
                "archard_k",
                "archard_k and hardness_pa must be positive",
                format!("{} / {}", s.wear.archard_k, s.wear.hardness_pa),
            ));
        }
        let base = file.parent().unwrap_or(Path::new("."));
        let vehicle = match &s.vehicle {
            Some(v) => VehicleModel::from_urdf_file(base.join(v)),
            None => VehicleModel::from_urdf_str(COACH_URDF, "urdf/coach.urdf (built in)"),
        }
        .map_err(|e| ScenarioError::Vehicle {
            scenario: fname.clone(),
            source: Box::new(e),
        })?;
        let n_ws = vehicle.wheelsets.len();
        if o.plot_wheelset == 0 || o.plot_wheelset > n_ws {
            return Err(invalid(
                "plot_wheelset",
                &format!("plot_wheelset must be 1…{n_ws}"),
                o.plot_wheelset.to_string(),
            ));
        }
        let name = s
            .name
            .clone()
            .unwrap_or_else(|| file_stem(file, "scenario"));
        Ok(Self {
            spec,
            name,
            file: file.to_path_buf(),
            vehicle,
        })
    }

    /// Sets the speed [km/h] (the `--speed-kmh` override).
    pub fn with_speed_kmh(mut self, v: f64) -> Result<Self, ScenarioError> {
        if !(v.is_finite() && v > 0.0) {
            return Err(ScenarioError::Invalid {
                file: self.file.display().to_string(),
                line: 0,
                problem: "the speed must be positive".into(),
                value: v.to_string(),
            });
        }
        self.spec.speed_kmh = v;
        Ok(self)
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

    fn base_dir(&self) -> &Path {
        self.file.parent().unwrap_or(Path::new("."))
    }

    /// Builds the track: the track file (route and rails as the scenario says) with the
    /// irregularities over the stations the vehicle covers.
    pub fn build_track(&self) -> Result<Track, ScenarioError> {
        let s = &self.spec;
        let scen = self.file.display().to_string();
        let mut track = match &s.track {
            Some(t) => TrackFile::read_route(self.base_dir().join(t), s.route).map_err(|e| {
                ScenarioError::Track {
                    scenario: scen.clone(),
                    source: Box::new(e),
                }
            })?,
            None => Track::straight(Level),
        };
        match s.rails {
            RailsChoice::TrackFile => {}
            RailsChoice::Rigid => track.flexible = None,
            RailsChoice::Flexible => {
                if track.flexible.is_none() {
                    track.flexible = Some(FlexibleTrackConfig::default());
                }
            }
        }
        let end = s.start_m + self.distance_m();
        if end > track.alignment.length_m() - 40.0 {
            return Err(ScenarioError::Invalid {
                file: scen,
                line: 0,
                problem: format!(
                    "the run ends at {end:.1} m, beyond the track (length {:.1} m, less 40 m for the vehicle and the rail window)",
                    track.alignment.length_m()
                ),
                value: format!("start_m + distance = {end}"),
            });
        }
        if let Some(irr) = &s.irregularities {
            // from the front axle's start: every wheel starts on the design geometry
            let front = self
                .vehicle
                .wheelsets
                .iter()
                .map(|w| self.vehicle.bodies[w.body].pose.translation.x)
                .fold(0.0f64, f64::max);
            let from = s.start_m + front;
            let to = end + front + 20.0;
            let built = Irregularity::build(irr, from, to, self.base_dir()).map_err(|source| {
                ScenarioError::Irregularity {
                    scenario: scen.clone(),
                    source,
                }
            })?;
            track = track.with_irregularity(built);
        }
        Ok(track)
    }

    /// Runs the scenario and writes its results into `out_dir` (created if needed):
    /// `wheels.csv`, `summary.json` and, unless switched off, the plots `normal_force.png`,
    /// `contact_ellipse.png` and `peak_pressure.png`. `progress` is called every 400 steps.
    pub fn run(
        &self,
        out_dir: &Path,
        mut progress: impl FnMut(Progress),
    ) -> Result<Summary, ScenarioError> {
        let s = &self.spec;
        let sim_err = |e: SimError| ScenarioError::Sim {
            scenario: self.name.clone(),
            source: Box::new(e),
        };
        crate::app::output::create_dir(out_dir)?;
        let track = self.build_track()?;
        let rails = if track.flexible.is_some() {
            "flexible"
        } else {
            "rigid"
        };
        let tangential = match s.tangential {
            Tangential::KalkerShe => TangentialModel::ShenHedrickElkins,
            Tangential::Fastsim => TangentialModel::Fastsim {
                strips: s.fastsim_points,
                points: s.fastsim_points,
            },
        };
        let patches = if s.zone_patches {
            PatchModel::Zones
        } else {
            PatchModel::Points
        };
        let contact = ContactModel::default()
            .with_friction(s.friction)
            .with_conformal(s.conformal_contact.then(ConformalContact::default))
            .with_patches(patches)
            .with_tangential(tangential);
        let system = RailSystem::builder(track).contact(contact).build();
        let mut world = RailWorld::from_system(system, s.dt_s).map_err(sim_err)?;
        let speed = s.speed_kmh / 3.6;
        let h = world
            .add_vehicle(
                &self.vehicle,
                VehiclePlacement::at_m(s.start_m)
                    .speed_m_s(speed)
                    .without_colliders(),
            )
            .map_err(sim_err)?;
        // wheel ids, front wheelset first
        let veh = world
            .rail
            .vehicle(h)
            .ok_or_else(|| sim_err(SimError::NoSuchVehicle(h)))?;
        let mut order: Vec<usize> = (0..veh.contact_wheelsets().len()).collect();
        order.sort_by(|&a, &b| {
            veh.contact_wheelsets()[b]
                .station_m()
                .total_cmp(&veh.contact_wheelsets()[a].station_m())
        });
        let names: Vec<String> = order
            .iter()
            .map(|&i| {
                self.vehicle.bodies[veh.contact_wheelsets()[i].model_body()]
                    .name
                    .clone()
            })
            .collect();
        let mut stats: Vec<[WheelStats; 2]> = vec![Default::default(); order.len()];
        let csv_path = out_dir.join("wheels.csv");
        let mut csv = CsvWriter::create(&csv_path)?;
        let every = ((s.output.sample_interval_s / s.dt_s).round() as u64).max(1);
        let plot_ws = s.output.plot_wheelset - 1;
        let mut plot: [Vec<[f64; 5]>; 2] = [Vec::new(), Vec::new()];
        let t_end = self.duration_s();
        let total_m = self.distance_m();
        let wall = Instant::now();
        let mut step: u64 = 0;
        let mut result: Result<(), ScenarioError> = Ok(());
        let x0 = s.start_m;
        let friction = s.friction;
        let wear = s.wear;
        let from_m = s.output.record_from_m;
        world
            .run_until(t_end, |w| {
                step += 1;
                if result.is_err() {
                    return;
                }
                let Some(v) = w.rail.vehicle(h) else { return };
                let dist = v.station_m() - x0;
                if step % 400 == 0 {
                    let el = wall.elapsed().as_secs_f64().max(1e-9);
                    progress(Progress {
                        distance_m: dist,
                        total_m,
                        realtime_factor: w.time_s() / el,
                    });
                }
                if dist < from_m {
                    return;
                }
                let sample = step % every == 0;
                for (j, &i) in order.iter().enumerate() {
                    let ws = &v.contact_wheelsets()[i];
                    for (k, side) in Side::BOTH.into_iter().enumerate() {
                        let ws_sample = WheelSample::of(ws, k, friction, &wear);
                        stats[j][k].push(&ws_sample);
                        if sample {
                            if j == plot_ws {
                                let (a, b, p0) = ws_sample.main_patch();
                                plot[k].push([dist, ws_sample.normal_force_n, a, b, p0]);
                            }
                            let id = format!("{}_{}", names[j], crate::app::output::side_name(side));
                            if let Err(e) =
                                csv.row(w.time_s(), dist, &id, &names[j], side, &ws_sample)
                            {
                                result = Err(e.into());
                            }
                        }
                    }
                }
            })
            .map_err(sim_err)?;
        result?;
        let wall_s = wall.elapsed().as_secs_f64();
        let simulated_s = world.time_s();
        csv.finish()?;
        let wheels: Vec<WheelSummary> = order
            .iter()
            .enumerate()
            .flat_map(|(j, _)| {
                let (names, stats) = (&names, &stats);
                Side::BOTH
                    .into_iter()
                    .enumerate()
                    .map(move |(k, side)| WheelSummary::new(&names[j], side, &stats[j][k]))
            })
            .collect();
        let summary = Summary {
            scenario: self.name.clone(),
            realtime_factor: simulated_s / wall_s.max(1e-9),
            simulated_s,
            wall_s,
            speed_kmh: s.speed_kmh,
            distance_m: total_m,
            dt_s: s.dt_s,
            steps: step,
            rails: rails.into(),
            wheels,
        };
        if s.output.plots {
            self.plots(out_dir, &names[plot_ws], &plot)?;
        }
        let json = serde_json::to_string_pretty(&summary).map_err(|e| OutputError::Io {
            file: out_dir.join("summary.json").display().to_string(),
            source: std::io::Error::other(e),
        })?;
        write_atomic(&out_dir.join("summary.json"), json.as_bytes())?;
        Ok(summary)
    }

    fn plots(
        &self,
        out_dir: &Path,
        wheelset: &str,
        plot: &[Vec<[f64; 5]>; 2],
    ) -> Result<(), ScenarioError> {
        let col = |k: usize, c: usize, scale: f64| -> Vec<(f64, f64)> {
            plot[k].iter().map(|r| (r[0], r[c] * scale)).collect()
        };
        let title = |what: &str| {
            format!(
                "{}: {what}, {wheelset}, {:.0} km/h",
                self.name, self.spec.speed_kmh
            )
        };
        let (nl, nr) = (col(0, 1, 1e-3), col(1, 1, 1e-3));
        line_chart(
            &out_dir.join("normal_force.png"),
            &title("normal force"),
            "distance run [m]",
            "normal force [kN]",
            &[
                Series {
                    label: "left wheel",
                    points: &nl,
                },
                Series {
                    label: "right wheel",
                    points: &nr,
                },
            ],
        )?;
        let (al, bl, ar, br) = (
            col(0, 2, 1e3),
            col(0, 3, 1e3),
            col(1, 2, 1e3),
            col(1, 3, 1e3),
        );
        line_chart(
            &out_dir.join("contact_ellipse.png"),
            &title("contact ellipse semi-axes"),
            "distance run [m]",
            "semi-axis [mm]",
            &[
                Series {
                    label: "a, left (rolling direction)",
                    points: &al,
                },
                Series {
                    label: "b, left (lateral)",
                    points: &bl,
                },
                Series {
                    label: "a, right",
                    points: &ar,
                },
                Series {
                    label: "b, right",
                    points: &br,
                },
            ],
        )?;
        let (pl, pr) = (col(0, 4, 1e-6), col(1, 4, 1e-6));
        line_chart(
            &out_dir.join("peak_pressure.png"),
            &title("Hertz peak pressure"),
            "distance run [m]",
            "p0 [MPa]",
            &[
                Series {
                    label: "left wheel",
                    points: &pl,
                },
                Series {
                    label: "right wheel",
                    points: &pr,
                },
            ],
        )?;
        Ok(())
    }
}
