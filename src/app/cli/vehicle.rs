//! `rapier-rail modes` and `rapier-rail simulate`: a vehicle's linear modes, and one scenario
//! run with a progress bar.

use std::path::{Path, PathBuf};

use super::{progress_bar, CliResult, Format};
use crate::analytical::{Axis, LinearModel, LinearModelOptions, Mode};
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

/// `rapier-rail modes`: natural frequencies, damping ratios and labels of the linear model.
pub fn modes(
    urdf: &Path,
    contact_stiffness: Option<f64>,
    contact_damping: f64,
    coordinates: Coordinates,
    format: Format,
) -> CliResult {
    let vehicle = VehicleModel::from_urdf_file(urdf)?;
    let options = LinearModelOptions {
        contact_stiffness_n_per_m: contact_stiffness,
        contact_damping_n_s_per_m: contact_damping,
        held_axes: if coordinates == Coordinates::Vertical {
            vec![Axis::X, Axis::Y, Axis::Roll, Axis::Yaw]
        } else {
            Vec::new()
        },
        ..Default::default()
    };
    let model = LinearModel::new(&vehicle, &options)?;
    let modes = model.modes();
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

/// `rapier-rail simulate`: runs the scenario with a progress bar and reports where the
/// results are.
pub fn simulate(file: &Path, speed_kmh: Option<f64>, out: Option<PathBuf>) -> CliResult {
    let mut scenario = crate::app::scenario::Scenario::from_file(file)?;
    if let Some(v) = speed_kmh {
        scenario = scenario.with_speed_kmh(v)?;
    }
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(&scenario.name));
    let bar = progress_bar(&scenario.name, scenario.distance_m());
    let summary = scenario.run(&out, |p| {
        bar.set_position(p.distance_m.max(0.0) as u64);
        bar.set_message(format!("{:.1}× real time", p.realtime_factor));
    })?;
    bar.finish_and_clear();
    Ok(format!(
        "{}: {:.1} m in {:.2} s simulated, {:.1}× real time; results in {}",
        scenario.name,
        summary.distance_m,
        summary.simulated_s,
        summary.realtime_factor,
        out.display()
    ))
}
