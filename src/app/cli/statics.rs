//! `rapier-rail statics`: the static equilibrium a simulation starts from — every wheel's
//! load, every suspension element's deflection and force, every body's pose — optionally under
//! extra static loads (a payload), every nonlinear element at its operating point.

use std::path::Path;

use rapier3d_f64::math::glamx::EulerRot;
use rapier3d_f64::math::Vector;

use super::{CliResult, Format};
use crate::sim::{static_equilibrium, StaticLoad};
use crate::vehicle::VehicleModel;

/// One suspension element at the static equilibrium.
#[derive(Debug, serde::Serialize)]
pub struct ElementOutput {
    /// Element name.
    pub name: String,
    /// Deflection in element axes \[m\] (zero when the vehicle starts preloaded: the springs
    /// carry their preloads at the rest geometry).
    pub deflection_m: [f64; 3],
    /// Force on the parent body in element axes \[N\] (positive z pushes the parent up: a
    /// primary spring under its bogie reads positive, a secondary spring on its bogie
    /// negative).
    pub force_n: [f64; 3],
    /// The part of it the bump stops carry \[N\] (zero while they are open).
    pub stop_force_n: [f64; 3],
}

/// One anti-roll bar at the static equilibrium.
#[derive(Debug, serde::Serialize)]
pub struct AntiRollOutput {
    /// Element name.
    pub name: String,
    /// Twist \[rad\].
    pub torsion_rad: f64,
    /// Torque \[N·m\].
    pub torque_nm: f64,
}

/// One body at the static equilibrium.
#[derive(Debug, serde::Serialize)]
pub struct BodyOutput {
    /// Link name.
    pub name: String,
    /// Position of the link frame in the track frame \[m\].
    pub position_m: [f64; 3],
    /// Roll, pitch, yaw of the link frame \[rad\] (URDF convention: about fixed x, y, z).
    pub rpy_rad: [f64; 3],
}

/// JSON output of `statics` (contract: `wheel_loads_n`, `elements`, `bodies`).
#[derive(Debug, serde::Serialize)]
pub struct StaticsOutput {
    /// Vertical load of each wheel \[N\]: `[left, right]` per wheelset, in the vehicle file's
    /// order.
    pub wheel_loads_n: Vec<[f64; 2]>,
    /// The force each wheelset puts on the rails in their plane, `[longitudinal, lateral]`
    /// (x along the track, y to the left) \[N\]: the lateral or longitudinal part of the
    /// loads, which the held wheelsets pass to the rails.
    pub rail_tangential_forces_n: Vec<[f64; 2]>,
    /// Every suspension element, in the vehicle file's order.
    pub elements: Vec<ElementOutput>,
    /// Every body, in the vehicle file's order.
    pub bodies: Vec<BodyOutput>,
    /// The vehicle's weight \[N\].
    pub weight_n: f64,
    /// Every anti-roll bar, in the vehicle file's order.
    pub anti_roll_bars: Vec<AntiRollOutput>,
    /// Newton iterations of the nonlinear solve (0: the preloaded rest geometry).
    pub iterations: usize,
    /// Largest residual force or moment at the end [N, N·m].
    pub residual_n: f64,
}

/// Parses `--load BODY:FX,FY,FZ` (track frame, N).
pub fn parse_load(text: &str) -> Result<StaticLoad, String> {
    let bad =
        || format!("invalid --load `{text}`: give BODY:FX,FY,FZ in newtons, e.g. carbody:0,0,-2e5");
    let (body, f) = text.split_once(':').ok_or_else(bad)?;
    let v: Vec<f64> = f
        .split(',')
        .map(|x| x.trim().parse::<f64>().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    match v.as_slice() {
        [x, y, z] if v.iter().all(|c| c.is_finite()) => Ok(StaticLoad {
            body: body.to_string(),
            force_n: Vector::new(*x, *y, *z),
        }),
        _ => Err(bad()),
    }
}

/// `rapier-rail statics`: the vehicle on level rigid track in its static equilibrium under
/// gravity and `loads` (see [`crate::sim::statics`]).
pub fn statics(urdf: &Path, loads: &[StaticLoad], format: Format) -> CliResult {
    let out = statics_output(urdf, loads)?;
    if format == Format::Json {
        return Ok(serde_json::to_string_pretty(&out)?);
    }
    Ok(text(&out))
}

/// The static equilibrium of the vehicle in `urdf` under `loads` (what `statics --json`
/// prints, and the Python binding's result).
pub fn statics_output(
    urdf: &Path,
    loads: &[StaticLoad],
) -> Result<StaticsOutput, Box<dyn std::error::Error>> {
    let vehicle = VehicleModel::from_urdf_file(urdf)?;
    let eq = static_equilibrium(&vehicle, loads)?;
    // the rails only push: a pulling wheel load is no equilibrium on them (the loads lift the
    // vehicle, or tip it, off that wheel)
    for (i, pair) in eq.wheel_loads_n.iter().enumerate() {
        for (side, q) in ["left", "right"].iter().zip(pair) {
            if *q < 0.0 {
                let name = vehicle.wheelsets.get(i).map_or_else(
                    || format!("wheelset {}", i + 1),
                    |w| vehicle.bodies[w.body].name.clone(),
                );
                return Err(format!(
                    "{}: the loads lift the {side} wheel of `{name}` off its rail (its load would be \
                     {q:.0} N, the rail pulling): there is no static equilibrium on the rails",
                    urdf.display()
                )
                .into());
            }
        }
    }
    let elements = vehicle
        .suspensions
        .iter()
        .zip(&eq.elements)
        .map(|(s, r)| ElementOutput {
            name: s.name.clone(),
            deflection_m: r.deflection_m.to_array(),
            force_n: r.force_on_parent_n.to_array(),
            stop_force_n: r.stop_force_n.to_array(),
        })
        .collect();
    let anti_roll_bars = vehicle
        .anti_roll_bars
        .iter()
        .zip(&eq.anti_roll_bars)
        .map(|(b, r)| AntiRollOutput {
            name: b.name.clone(),
            torsion_rad: r.torsion_rad,
            torque_nm: r.torque_nm,
        })
        .collect();
    let bodies = vehicle
        .bodies
        .iter()
        .zip(&eq.poses)
        .map(|(b, p)| {
            let (yaw, pitch, roll) = p.rotation.to_euler(EulerRot::ZYX);
            BodyOutput {
                name: b.name.clone(),
                position_m: p.translation.to_array(),
                rpy_rad: [roll, pitch, yaw],
            }
        })
        .collect();
    let out = StaticsOutput {
        wheel_loads_n: eq.wheel_loads_n,
        rail_tangential_forces_n: eq.rail_tangential_forces_n,
        elements,
        bodies,
        weight_n: vehicle.total_mass_kg() * crate::STANDARD_GRAVITY_M_S2,
        anti_roll_bars,
        iterations: eq.iterations,
        residual_n: eq.residual_n,
    };
    Ok(out)
}

/// The table `statics` prints without `--json`.
fn text(out: &StaticsOutput) -> String {
    let mut t = format!("weight {:.0} N\nwheel loads [N]:\n", out.weight_n);
    for (i, w) in out.wheel_loads_n.iter().enumerate() {
        t.push_str(&format!(
            "  wheelset {}: {:.0} / {:.0}\n",
            i + 1,
            w[0],
            w[1]
        ));
    }
    // a load with a lateral or longitudinal part: what the held wheelsets put on the rails
    let tangential = &out.rail_tangential_forces_n;
    if tangential
        .iter()
        .flatten()
        .any(|f| f.abs() > 1e-6 * out.weight_n)
    {
        t.push_str("on the rails along / across the track [N] (held wheelsets):\n");
        for (i, [x, y]) in tangential.iter().enumerate() {
            t.push_str(&format!("  wheelset {}: {x:.0} / {y:.0}\n", i + 1));
        }
    }
    t.push_str("elements: deflection [mm], force on the parent [N] (element axes)\n");
    for e in &out.elements {
        t.push_str(&format!(
            "  {:<24} {:>8.3} {:>8.3} {:>8.3}   {:>10.0} {:>10.0} {:>10.0}\n",
            e.name,
            e.deflection_m[0] * 1e3,
            e.deflection_m[1] * 1e3,
            e.deflection_m[2] * 1e3,
            e.force_n[0],
            e.force_n[1],
            e.force_n[2]
        ));
    }
    for b in &out.anti_roll_bars {
        t.push_str(&format!(
            "  {:<24} torsion {:.3} mrad, torque {:.0} N·m\n",
            b.name,
            b.torsion_rad * 1e3,
            b.torque_nm
        ));
    }
    t.trim_end().to_string()
}
