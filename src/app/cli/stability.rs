//! `rapier-rail critical-speed` and the running options of `modes`: the linear model with the
//! wheel–rail forces linearised about centred running, its modes at a speed, and the vehicle's
//! linear and nonlinear critical speeds.

use std::path::{Path, PathBuf};

use super::{CliResult, Format};
use crate::analytical::running::{linearise_vehicle, LinearisationOptions};
use crate::analytical::stability::{self, LinearCriticalSpeed, SpeedScan};
use crate::analytical::{LinearModelOptions, WheelRailLinearisation};
use crate::app::output::plot::{line_chart, Series};
use crate::app::output::{create_dir, write_atomic};
use crate::app::stability::{nonlinear_critical_speed, NonlinearCriticalSpeed, NonlinearOptions};
use crate::contact::{ContactMaterial, ContactModel};
use crate::vehicle::VehicleModel;

/// The track and contact the wheel–rail forces are linearised on.
#[derive(Debug, clap::Args)]
pub struct RunningArgs {
    /// The rails and the gauge.
    #[command(flatten)]
    pub rails: super::RailArgs,
    /// Equivalent conicity to use instead of the profiles' (EN 15302 at the amplitude).
    #[arg(long, value_name = "LAMBDA", allow_negative_numbers = true)]
    pub conicity: Option<f64>,
    /// Amplitude of the profiles' equivalent conicity and of the gravitational stiffness's
    /// secant \[m\].
    #[arg(long, value_name = "M", default_value_t = 0.003)]
    pub conicity_amplitude: f64,
}

impl RunningArgs {
    /// Checks the values and linearises every wheelset of `vehicle`.
    pub fn linearise(
        &self,
        vehicle: &VehicleModel,
    ) -> Result<Vec<WheelRailLinearisation>, Box<dyn std::error::Error>> {
        if let Some(c) = self.conicity {
            if !(c.is_finite() && c > 0.0 && c < 1.0) {
                return Err(format!("invalid --conicity {c}: give tan γe, e.g. 0.15").into());
            }
        }
        let rail = self.rails.laid()?;
        let options = LinearisationOptions {
            amplitude_m: self.conicity_amplitude,
            conicity: self.conicity,
        };
        let model = ContactModel::new(ContactMaterial::default());
        Ok(linearise_vehicle(
            vehicle,
            &rail,
            self.rails.gauge,
            &model,
            &options,
        )?)
    }
}

/// Checks a speed given in km/h and returns it in m/s.
pub fn speed_m_s(name: &str, kmh: f64) -> Result<f64, String> {
    if kmh.is_finite() && kmh > 0.0 && kmh <= 1000.0 {
        Ok(kmh / 3.6)
    } else {
        Err(format!(
            "invalid {name} {kmh}: give a speed in km/h, 0 … 1000"
        ))
    }
}

/// The speeds of `critical-speed`'s scans from `from_kmh` up to `to_kmh` [km/h], checked.
pub fn speed_scan(from_kmh: f64, to_kmh: f64) -> Result<SpeedScan, String> {
    let scan = SpeedScan {
        from_m_s: speed_m_s("--from-kmh", from_kmh)?,
        to_m_s: speed_m_s("--to-kmh", to_kmh)?,
        ..Default::default()
    };
    if to_kmh < from_kmh {
        return Err(format!(
            "--to-kmh {to_kmh} is below --from-kmh {from_kmh}: the scan runs upwards"
        ));
    }
    Ok(scan)
}

/// JSON output of `critical-speed` (contract).
#[derive(Debug, serde::Serialize)]
pub struct CriticalSpeedOutput {
    /// Lowest speed at which a mode of the linear model loses its damping [km/h] (null: stable
    /// over the scan).
    pub linear_critical_speed_kmh: Option<f64>,
    /// Damped frequency of that mode there \[Hz\].
    pub hunting_frequency_hz: Option<f64>,
    /// Critical speed of the nonlinear simulation [km/h] (null: not asked for, or no
    /// instability found below the scan's top speed).
    pub nonlinear_critical_speed_kmh: Option<f64>,
    /// How the two were found.
    pub method: String,
    /// Label of the mode that crosses (linear).
    pub linear_mode_label: Option<String>,
    /// The wheel–rail linearisation of each wheelset.
    pub linearisation: Vec<WheelRailLinearisation>,
    /// The nonlinear runs (speed, lateral amplitudes, stable or not).
    pub nonlinear: Option<NonlinearCriticalSpeed>,
    /// The damping-ratio curve (CSV) and its plot (PNG).
    pub files: Vec<String>,
}

/// What `critical-speed` computes.
pub struct CriticalSpeedRequest<'a> {
    /// Vehicle file.
    pub urdf: &'a Path,
    /// Track and contact of the linearisation.
    pub running: &'a RunningArgs,
    /// Speeds of the linear scan.
    pub scan: SpeedScan,
    /// Whether to run the nonlinear simulations too.
    pub nonlinear: bool,
    /// Directory of the curve and plot (none written if None).
    pub out: Option<PathBuf>,
}

/// `rapier-rail critical-speed`.
pub fn critical_speed(req: &CriticalSpeedRequest<'_>, format: Format) -> CliResult {
    let out = critical_speed_output(req)?;
    if format == Format::Json {
        return Ok(serde_json::to_string_pretty(&out)?);
    }
    let show = |v: Option<f64>| v.map_or("none found".into(), |v| format!("{v:.1} km/h"));
    Ok(format!(
        "linear critical speed {} ({}, {:.2} Hz)\nnonlinear critical speed {}\n{}\ncurve: {}",
        show(out.linear_critical_speed_kmh),
        out.linear_mode_label.as_deref().unwrap_or("–"),
        out.hunting_frequency_hz.unwrap_or(f64::NAN),
        if req.nonlinear {
            show(out.nonlinear_critical_speed_kmh)
        } else {
            "not computed (--linear-only)".into()
        },
        out.method,
        out.files.join(", ")
    ))
}

/// What `rapier-rail critical-speed --json` prints; the curve and plots written into
/// `req.out` if given.
pub fn critical_speed_output(
    req: &CriticalSpeedRequest<'_>,
) -> Result<CriticalSpeedOutput, Box<dyn std::error::Error>> {
    let vehicle = VehicleModel::from_urdf_file(req.urdf)?;
    let lin = req.running.linearise(&vehicle)?;
    let linear = stability::linear_critical_speed(
        &vehicle,
        &LinearModelOptions::default(),
        &lin,
        &req.scan,
    )?;
    let mut files = Vec::new();
    if let Some(dir) = &req.out {
        create_dir(dir)?;
        files = write_curve(dir, &linear)?;
    }
    let nonlinear = if req.nonlinear {
        let opts = NonlinearOptions {
            rail: req.running.rails.rail.clone(),
            rail_inclination: req.running.rails.rail_inclination,
            gauge_m: req.running.rails.gauge,
            max_speed_m_s: req.scan.to_m_s,
            ..Default::default()
        };
        Some(nonlinear_critical_speed(req.urdf, &opts)?)
    } else {
        None
    };
    if let (Some(n), Some(dir)) = (&nonlinear, &req.out) {
        files.extend(write_nonlinear(dir, n)?);
    }
    Ok(CriticalSpeedOutput {
        linear_critical_speed_kmh: linear.critical_speed_m_s.map(|v| v * 3.6),
        hunting_frequency_hz: linear.frequency_hz,
        nonlinear_critical_speed_kmh: nonlinear
            .as_ref()
            .and_then(|n| n.critical_speed_m_s)
            .map(|v| v * 3.6),
        method: method_text(req.nonlinear),
        linear_mode_label: linear.label.clone(),
        linearisation: lin,
        nonlinear,
        files: files.iter().map(|p| p.display().to_string()).collect(),
    })
}

fn method_text(nonlinear: bool) -> String {
    let mut m = String::from(
        "linear: eigenvalues of the linear model with the wheel-rail forces linearised about \
         centred running (Kalker f11, f22 at the centred contact, EN 15302 equivalent conicity, \
         gravitational stiffness), speed scanned and bisected to 0.1 km/h",
    );
    if nonlinear {
        m.push_str(&format!("; nonlinear: {}", crate::app::stability::METHOD));
    }
    m
}

/// Writes `nonlinear_runs.csv` (speed, the leading wheelset's peak lateral displacement after
/// the pulse, its amplitude in the last second, stable or not) and `nonlinear_runs.png` (the
/// last second's amplitude against speed: where the limit cycle appears) into `dir`.
fn write_nonlinear(
    dir: &Path,
    n: &NonlinearCriticalSpeed,
) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let mut runs: Vec<_> = n.runs.iter().collect();
    runs.sort_by(|a, b| a.speed_m_s.total_cmp(&b.speed_m_s));
    let mut csv = String::from("speed_kmh,peak_m,final_amplitude_m,stable\n");
    for r in &runs {
        csv.push_str(&format!(
            "{},{},{},{}\n",
            r.speed_m_s * 3.6,
            r.peak_m,
            r.final_amplitude_m,
            r.stable
        ));
    }
    let csv_path = dir.join("nonlinear_runs.csv");
    write_atomic(&csv_path, csv.as_bytes())?;
    let points: Vec<(f64, f64)> = runs
        .iter()
        .map(|r| (r.speed_m_s * 3.6, r.final_amplitude_m * 1e3))
        .collect();
    let png = dir.join("nonlinear_runs.png");
    line_chart(
        &png,
        "Simulation after a lateral pulse: lateral amplitude of the leading wheelset in the last second",
        "speed [km/h]",
        "amplitude [mm]",
        &[Series {
            label: "final amplitude",
            points: &points,
        }],
    )?;
    Ok(vec![csv_path, png])
}

/// Writes `critical_speed.csv` (speed, then the four least damped modes' damping ratio,
/// frequency and label) and `critical_speed.png` into `dir`.
fn write_curve(
    dir: &Path,
    c: &LinearCriticalSpeed,
) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    const N: usize = 4;
    let mut csv = String::from("speed_kmh");
    for k in 1..=N {
        csv.push_str(&format!(",zeta_{k},frequency_hz_{k},label_{k}"));
    }
    csv.push_str(",hunting_zeta,hunting_frequency_hz\n");
    let mut series: Vec<Vec<(f64, f64)>> = vec![Vec::new(); N + 1];
    for p in &c.curve {
        let v = p.speed_m_s * 3.6;
        csv.push_str(&format!("{v}"));
        for k in 0..N {
            match p.modes.get(k) {
                Some(m) => {
                    csv.push_str(&format!(
                        ",{},{},\"{}\"",
                        m.damping_ratio, m.damped_frequency_hz, m.label
                    ));
                    series[k + 1].push((v, m.damping_ratio));
                }
                None => csv.push_str(",,,"),
            }
        }
        match p.modes.iter().find(|m| stability::is_hunting(&m.label)) {
            Some(h) => {
                csv.push_str(&format!(",{},{}\n", h.damping_ratio, h.damped_frequency_hz));
                series[0].push((v, h.damping_ratio));
            }
            None => csv.push_str(",,\n"),
        }
    }
    let csv_path = dir.join("critical_speed.csv");
    write_atomic(&csv_path, csv.as_bytes())?;
    let labels = ["hunting mode", "least damped", "2nd", "3rd", "4th"];
    let lines: Vec<Series<'_>> = series
        .iter()
        .zip(labels)
        .map(|(points, label)| Series { label, points })
        .collect();
    let png = dir.join("critical_speed.png");
    line_chart(
        &png,
        "Linear model: damping ratio of the least damped modes",
        "speed [km/h]",
        "damping ratio [-]",
        &lines,
    )?;
    Ok(vec![csv_path, png])
}
