//! The nonlinear critical speed by simulation: the vehicle on ideal straight rigid track with
//! the real profiles, its leading wheelset pushed sideways by a short lateral force pulse, and
//! the lateral motion watched after it. A speed is *stable* when the leading wheelset's
//! lateral motion has died out by the end (its largest excursion from its mean in the last
//! second below [`NonlinearOptions::threshold_m`]) or is still dying out (below
//! [`DECAYING`] times the second before's), *unstable* (hunting: a limit cycle or a growing
//! motion) otherwise.
//!
//! The speed is scanned upwards on a coarse grid from [`NonlinearOptions::from_m_s`] until the
//! first unstable speed, then bisected between it and the last stable one to
//! [`NonlinearOptions::tolerance_m_s`]. A pulse that drives the wheelset to its flange makes
//! this the lower (nonlinear) critical speed: the speed above which a large disturbance
//! leads to a limit cycle, below the linear one where the limit cycle branches off.

use std::path::Path;

use crate::prelude::*;
use crate::sim::loads::BodyLoad;
use crate::track::TrackFile;
use rapier3d_f64::math::Vector;

/// How the nonlinear critical speed is searched.
#[derive(Clone, Debug, PartialEq)]
pub struct NonlinearOptions {
    /// Rail profile, uninclined (60E1, UIC60 or a file).
    pub rail: String,
    /// Rail inclination, the n of 1:n.
    pub rail_inclination: f64,
    /// Gauge \[m\].
    pub gauge_m: f64,
    /// Coulomb friction coefficient.
    pub friction: f64,
    /// First speed of the scan [m/s].
    pub from_m_s: f64,
    /// Grid step of the scan [m/s].
    pub step_m_s: f64,
    /// Highest speed tried [m/s].
    pub max_speed_m_s: f64,
    /// Width of the final bisection bracket [m/s].
    pub tolerance_m_s: f64,
    /// Lateral force of the pulse on the leading wheelset \[N\].
    pub pulse_n: f64,
    /// Duration of the pulse \[s\].
    pub pulse_s: f64,
    /// Simulated time after the pulse \[s\].
    pub duration_s: f64,
    /// Largest lateral excursion from the mean in the last second for a stable run \[m\].
    pub threshold_m: f64,
    /// Time step \[s\].
    pub dt_s: f64,
}

impl Default for NonlinearOptions {
    /// 60E1 at 1:40, standard gauge, μ 0.4 (dry rail), 100 km/h upwards in 50 km/h steps to
    /// 600 km/h, bisected to 5 km/h; a 60 kN pulse of 50 ms, 8 s after it, 0.5 mm, 250 µs.
    fn default() -> Self {
        Self {
            rail: "60E1".into(),
            rail_inclination: 40.0,
            gauge_m: crate::STANDARD_GAUGE_M,
            friction: 0.4,
            from_m_s: 100.0 / 3.6,
            step_m_s: 50.0 / 3.6,
            max_speed_m_s: 600.0 / 3.6,
            tolerance_m_s: 5.0 / 3.6,
            pulse_n: 60e3,
            pulse_s: 0.05,
            duration_s: 8.0,
            threshold_m: 5e-4,
            dt_s: 2.5e-4,
        }
    }
}

/// One nonlinear run.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct NonlinearRun {
    /// Speed [m/s].
    pub speed_m_s: f64,
    /// Largest lateral displacement of the leading wheelset after the pulse \[m\].
    pub peak_m: f64,
    /// Largest excursion from the mean in the last second \[m\].
    pub final_amplitude_m: f64,
    /// Largest excursion from its mean in each whole second after the pulse \[m\].
    pub amplitudes_m: Vec<f64>,
    /// Whether the motion died out.
    pub stable: bool,
}

/// The nonlinear critical speed and the runs it was found from.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct NonlinearCriticalSpeed {
    /// Middle of the final bracket [m/s] (None: stable up to the highest speed; the lowest
    /// speed tried if that is already unstable).
    pub critical_speed_m_s: Option<f64>,
    /// Every run, in the order made.
    pub runs: Vec<NonlinearRun>,
}

/// A last second's amplitude below this share of the second before's is a decaying transient
/// (stable), however large: a limit cycle holds its amplitude, a hunting motion grows.
pub const DECAYING: f64 = 0.9;

/// The method, for reports.
pub const METHOD: &str = "simulation on ideal straight rigid track with the real profiles, a \
     lateral force pulse on the leading wheelset, stable when its lateral motion in the last \
     second stays within the threshold or still decays; speed scanned upwards, then bisected";

/// Runs the vehicle of `urdf` at one speed (see the module doc).
pub fn run_at(
    urdf: &Path,
    speed_m_s: f64,
    o: &NonlinearOptions,
) -> Result<NonlinearRun, Box<dyn std::error::Error>> {
    let vehicle = VehicleModel::from_urdf_file(urdf)?;
    let start_m = 30.0;
    let length = start_m + speed_m_s * (o.duration_s + o.pulse_s + 0.5) + 100.0;
    let text = format!(
        "name = \"stability\"\nrail_profile = \"{}\"\nrail_inclination = {}\ngauge_m = {}\n\
         [[segment]]\ntype = \"straight\"\nlength_m = {length}\n",
        o.rail, o.rail_inclination, o.gauge_m
    );
    let track = TrackFile::parse(&text, Path::new("critical-speed track"))?;
    let model = ContactModel::new(ContactMaterial {
        friction: o.friction,
        ..Default::default()
    });
    let system = RailSystem::builder(track).contact(model).build();
    let mut world = RailWorld::from_system(system, o.dt_s)?;
    let h = world.add_vehicle(
        &vehicle,
        VehiclePlacement::at_m(start_m)
            .speed_m_s(speed_m_s)
            .without_colliders(),
    )?;
    let lead = vehicle
        .wheelsets
        .first()
        .map(|w| vehicle.bodies[w.body].name.clone())
        .ok_or("the vehicle has no wheelset")?;
    let t0 = 0.1;
    world.rail.add_load(
        h,
        &lead,
        BodyLoad {
            force_n: Vector::new(0.0, o.pulse_n, 0.0),
            from_s: t0,
            ramp_s: 0.0,
            until_s: t0 + o.pulse_s,
        },
    )?;
    let end = t0 + o.pulse_s + o.duration_s;
    let mut trace: Vec<(f64, f64)> = Vec::new();
    world.run_until(end, |w| {
        if let Some(ws) = w
            .rail
            .vehicle(h)
            .and_then(|v| v.contact_wheelsets().first())
        {
            if let Some(b) = w.physics.bodies.get(ws.body()) {
                let y = ws.frame().to_local(b.translation()).y;
                trace.push((w.time_s(), y));
            }
        }
    })?;
    Ok(judge(speed_m_s, &trace, t0, end, o))
}

/// Judges a run from its trace of (time, lateral displacement) after the pulse at `t0` up to
/// `end` \[s\].
fn judge(
    speed_m_s: f64,
    trace: &[(f64, f64)],
    t0: f64,
    end: f64,
    o: &NonlinearOptions,
) -> NonlinearRun {
    let peak = trace
        .iter()
        .filter(|p| p.0 > t0)
        .fold(0.0f64, |m, p| m.max(p.1.abs()));
    let t1 = t0 + o.pulse_s;
    let amplitudes_m: Vec<f64> = (0..o.duration_s.floor() as usize)
        .map(|k| {
            let (a, b) = (end - (k + 1) as f64, end - k as f64);
            excursion(trace.iter().filter(|p| p.0 > a.max(t1) && p.0 <= b))
        })
        .rev()
        .collect();
    let amp = amplitudes_m.last().copied().unwrap_or(0.0);
    let before = amplitudes_m
        .iter()
        .rev()
        .nth(1)
        .copied()
        .unwrap_or(f64::INFINITY);
    NonlinearRun {
        speed_m_s,
        peak_m: peak,
        final_amplitude_m: amp,
        amplitudes_m,
        stable: amp < o.threshold_m || amp < DECAYING * before,
    }
}

/// Largest excursion of the samples' y from their mean \[m\].
fn excursion<'a>(samples: impl Iterator<Item = &'a (f64, f64)> + Clone) -> f64 {
    let (n, sum) = samples
        .clone()
        .fold((0usize, 0.0), |(n, s), p| (n + 1, s + p.1));
    let mean = sum / n.max(1) as f64;
    samples.fold(0.0f64, |m, p| m.max((p.1 - mean).abs()))
}

/// Searches the nonlinear critical speed of the vehicle of `urdf` (see the module doc).
pub fn nonlinear_critical_speed(
    urdf: &Path,
    o: &NonlinearOptions,
) -> Result<NonlinearCriticalSpeed, Box<dyn std::error::Error>> {
    for (name, v, ok) in [
        ("first speed [m/s]", o.from_m_s, o.from_m_s > 0.0),
        ("speed step [m/s]", o.step_m_s, o.step_m_s > 0.0),
        (
            "highest speed [m/s]",
            o.max_speed_m_s,
            o.max_speed_m_s >= o.from_m_s,
        ),
        ("tolerance [m/s]", o.tolerance_m_s, o.tolerance_m_s > 0.0),
        ("threshold [m]", o.threshold_m, o.threshold_m > 0.0),
    ] {
        if !(v.is_finite() && ok) {
            return Err(format!("invalid nonlinear critical-speed option {name}: {v}").into());
        }
    }
    let mut runs = Vec::new();
    let mut stable_below = None;
    let mut v = o.from_m_s;
    let mut unstable_at = None;
    while v <= o.max_speed_m_s + 1e-9 {
        let run = run_at(urdf, v, o)?;
        let stable = run.stable;
        runs.push(run);
        if !stable {
            unstable_at = Some(v);
            break;
        }
        stable_below = Some(v);
        v += o.step_m_s;
    }
    let Some(mut hi) = unstable_at else {
        return Ok(NonlinearCriticalSpeed {
            critical_speed_m_s: None,
            runs,
        });
    };
    let Some(mut lo) = stable_below else {
        return Ok(NonlinearCriticalSpeed {
            critical_speed_m_s: Some(hi),
            runs,
        });
    };
    while hi - lo > o.tolerance_m_s {
        let mid = 0.5 * (lo + hi);
        let run = run_at(urdf, mid, o)?;
        if run.stable {
            lo = mid;
        } else {
            hi = mid;
        }
        runs.push(run);
    }
    Ok(NonlinearCriticalSpeed {
        critical_speed_m_s: Some(0.5 * (lo + hi)),
        runs,
    })
}
