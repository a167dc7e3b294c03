//! The contents of a scenario file: its keys, their defaults, and their types.

use std::path::PathBuf;

use crate::app::output::WearModel;
use crate::track::irregularity::IrregularitySpec;
use crate::track::turnout::Route;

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
    /// The wheelset shown in the plots: its link name (`"wheelset_3"`), or its 1-based
    /// position counted from the front (default 1: the front one).
    #[serde(default)]
    pub plot_wheelset: WheelsetChoice,
    /// Distance run before the statistics and the records start \[m\] (default 0).
    #[serde(default)]
    pub record_from_m: f64,
    /// Write `elements.csv`: every force element's deflection, force and internal state at
    /// every sample (default false; their maxima are always in `summary.json`).
    #[serde(default)]
    pub elements: bool,
}

/// A wheelset of the vehicle, named or counted (`[output] plot_wheelset`).
#[derive(Clone, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(untagged)]
pub enum WheelsetChoice {
    /// 1-based position from the front.
    Position(usize),
    /// The wheelset's link name.
    Link(String),
}

impl Default for WheelsetChoice {
    fn default() -> Self {
        WheelsetChoice::Position(1)
    }
}

impl std::fmt::Display for WheelsetChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            WheelsetChoice::Position(i) => write!(f, "{i}"),
            WheelsetChoice::Link(n) => write!(f, "{n:?}"),
        }
    }
}

fn default_sample() -> f64 {
    1e-3
}
fn yes() -> bool {
    true
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            sample_interval_s: default_sample(),
            plots: true,
            plot_wheelset: WheelsetChoice::default(),
            record_from_m: 0.0,
            elements: false,
        }
    }
}

/// The contents of a scenario file (see the [module documentation](super) for the keys).
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// Name (default: the file name without extension).
    #[serde(default)]
    pub name: Option<String>,
    /// Vehicle URDF, relative to the scenario file (default: the paper's coach, `urdf/coach.urdf`).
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
    /// minimum of the gap; see [`crate::contact::geometry::zone`]).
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
    /// External loads on vehicle bodies (`[[loads]]` tables; none by default).
    #[serde(default)]
    pub loads: Vec<LoadSpec>,
    /// The rail's steel for the fatigue outputs (`[rail_steel]`: `yield_stress_pa`,
    /// `shear_yield_pa`; default R260).
    #[serde(default)]
    pub rail_steel: crate::app::output::rcf::SteelSpec,
    /// The wheel's steel for the fatigue outputs (`[wheel_steel]`, the same keys; default ER7).
    #[serde(default)]
    pub wheel_steel: crate::app::output::rcf::SteelSpec,
}

/// One `[[loads]]` table: a force on a body of the vehicle over a time window.
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    /// Link name of the body in the vehicle file.
    pub body: String,
    /// The force in the local track frame at the body, [x, y, z] \[N\] (y to the left).
    pub force_n: [f64; 3],
    /// Start \[s\] (default 0).
    #[serde(default)]
    pub from_s: f64,
    /// Linear ramp from zero to full \[s\] (default 0: a step).
    #[serde(default)]
    pub ramp_s: f64,
    /// End \[s\] (default: the end of the run).
    #[serde(default)]
    pub until_s: Option<f64>,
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
            loads: Vec::new(),
            rail_steel: Default::default(),
            wheel_steel: Default::default(),
        }
    }
}
