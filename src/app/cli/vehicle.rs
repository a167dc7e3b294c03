//! `rapier-rail modes` and `rapier-rail simulate`: a vehicle's linear modes, and one scenario
//! run with a progress bar.

use std::path::{Path, PathBuf};

use super::progress::RunProgress;
use super::{CliResult, Format};
use crate::analytical::{Axis, LinearModel, LinearModelOptions, Mode, Running};
use crate::vehicle::VehicleModel;

/// Which coordinates `modes` keeps free.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coordinates {
    /// All of them.
    All,
    /// Only the vertical bounce–pitch ones (the model of eq. (2)–(11)); x, y, roll and yaw held.
    Vertical,
}

/// JSON output of `modes` (contract).
#[derive(Debug, serde::Serialize)]
pub struct ModesOutput {
    /// Modes sorted by natural frequency.
    pub modes: Vec<Mode>,
}

/// What `modes` computes.
pub struct ModesRequest<'a> {
    /// Vertical contact stiffness per wheel [N/m] (None: rigid rails).
    pub contact_stiffness: Option<f64>,
    /// Its damping [N·s/m].
    pub contact_damping: f64,
    /// Which coordinates are free.
    pub coordinates: Coordinates,
    /// Running speed [km/h] (None: at rest, the rails holding the wheelsets laterally).
    pub speed_kmh: Option<f64>,
    /// Track and contact of the running linearisation.
    pub running: &'a super::RunningArgs,
}

/// `rapier-rail modes`: natural frequencies, damping ratios and labels of the linear model.
pub fn modes(urdf: &Path, req: &ModesRequest<'_>, format: Format) -> CliResult {
    let ModesOutput { modes } = modes_output(urdf, req)?;
    if format == Format::Json {
        Ok(serde_json::to_string_pretty(&ModesOutput { modes })?)
    } else {
        let mut out = format!("{:>10} {:>8}  {}\n", "f [Hz]", "zeta", "mode");
        for m in &modes {
            out.push_str(&format!(
                "{:>10.4} {:>8.4}  {}\n",
                m.frequency_hz, m.damping_ratio, m.label
            ));
        }
        Ok(out.trim_end().to_string())
    }
}

/// The modes of the linear model of the vehicle in `urdf` (what `modes --json` prints, and
/// the Python binding's result).
pub fn modes_output(
    urdf: &Path,
    req: &ModesRequest<'_>,
) -> Result<ModesOutput, Box<dyn std::error::Error>> {
    let vehicle = VehicleModel::from_urdf_file(urdf)?;
    let running = match req.speed_kmh {
        Some(v) => Some(Running {
            speed_m_s: super::stability::speed_m_s("--speed-kmh", v)?,
            wheelsets: req.running.linearise(&vehicle)?,
        }),
        None => None,
    };
    let options = LinearModelOptions {
        contact_stiffness_n_per_m: req.contact_stiffness,
        contact_damping_n_s_per_m: req.contact_damping,
        held_axes: if req.coordinates == Coordinates::Vertical {
            vec![Axis::X, Axis::Y, Axis::Roll, Axis::Yaw]
        } else {
            Vec::new()
        },
        running,
        ..Default::default()
    };
    let model = LinearModel::new(&vehicle, &options)?;
    Ok(ModesOutput {
        modes: model.modes()?,
    })
}

/// `rapier-rail simulate`: runs the scenario with a progress bar and reports where the
/// results are.
pub fn simulate(file: &Path, speed_kmh: Option<f64>, out: Option<PathBuf>) -> CliResult {
    let mut scenario = crate::app::scenario::Scenario::from_file(file)?;
    if let Some(v) = speed_kmh {
        scenario = scenario.with_speed_kmh(v)?;
    }
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(&scenario.name));
    let bar = RunProgress::new(&scenario.name, scenario.distance_m(), None);
    let summary = scenario.run(&out, |p| bar.update(&p));
    bar.finish();
    let summary = summary?;
    Ok(format!(
        "{}: {:.1} m in {:.2} s simulated, {:.1}× faster than real time; results in {}",
        scenario.name,
        summary.distance_m,
        summary.simulated_s,
        summary.realtime_factor,
        out.display()
    ))
}
