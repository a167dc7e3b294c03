//! `rapier-rail statics`: the static equilibrium a simulation starts from — every wheel's
//! load, every suspension element's deflection and force, every body's pose.

use std::path::Path;

use rapier3d_f64::math::glamx::EulerRot;

use super::{CliResult, Format};
use crate::sim::{RailWorld, VehiclePlacement};
use crate::track::Level;
use crate::vehicle::VehicleModel;

/// One suspension element at the static equilibrium.
#[derive(Debug, serde::Serialize)]
pub struct ElementOutput {
    /// Element name.
    pub name: String,
    /// Deflection in element axes \[m\] (zero when the vehicle starts preloaded: the springs
    /// carry their preloads at the rest geometry).
    pub deflection_m: [f64; 3],
    /// Force on the parent body in element axes \[N\] (a vertical spring carrying the body
    /// above it reads positive z).
    pub force_n: [f64; 3],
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
    /// Every suspension element, in the vehicle file's order.
    pub elements: Vec<ElementOutput>,
    /// Every body, in the vehicle file's order.
    pub bodies: Vec<BodyOutput>,
    /// The vehicle's weight \[N\].
    pub weight_n: f64,
}

/// `rapier-rail statics`: the vehicle placed on level rigid track in the preloaded static
/// equilibrium the simulation starts from, its contact and suspension evaluated once.
pub fn statics(urdf: &Path, format: Format) -> CliResult {
    let vehicle = VehicleModel::from_urdf_file(urdf)?;
    let mut world = RailWorld::new(Level, 1e-4)?;
    let h = world.add_vehicle(&vehicle, VehiclePlacement::at_m(0.0).without_colliders())?;
    // one force pass: the contact and the suspension evaluated at the starting pose
    let params = world.physics.integration_parameters;
    world.rail.before_step(&mut world.physics.bodies, &params)?;
    let wheel_loads_n = world.rail.wheel_loads_n(h)?;
    let veh = world
        .rail
        .vehicle(h)
        .ok_or("the vehicle was not inserted")?;
    let bodies = &world.physics.bodies;
    let elements = veh
        .suspension()
        .iter()
        .filter_map(|e| {
            let r = e.evaluate(bodies)?;
            Some(ElementOutput {
                name: vehicle.suspensions[e.model_index].name.clone(),
                deflection_m: r.deflection_m.to_array(),
                force_n: r.force_on_parent_n.to_array(),
            })
        })
        .collect();
    let bodies = vehicle
        .bodies
        .iter()
        .zip(veh.bodies())
        .filter_map(|(b, &hb)| {
            let p = bodies.get(hb)?.position();
            let (yaw, pitch, roll) = p.rotation.to_euler(EulerRot::ZYX);
            Some(BodyOutput {
                name: b.name.clone(),
                position_m: p.translation.to_array(),
                rpy_rad: [roll, pitch, yaw],
            })
        })
        .collect();
    let out = StaticsOutput {
        wheel_loads_n,
        elements,
        bodies,
        weight_n: vehicle.total_mass_kg() * crate::STANDARD_GRAVITY_M_S2,
    };
    if format == Format::Json {
        return Ok(serde_json::to_string_pretty(&out)?);
    }
    let mut t = format!("weight {:.0} N\nwheel loads [N]:\n", out.weight_n);
    for (i, w) in out.wheel_loads_n.iter().enumerate() {
        t.push_str(&format!(
            "  wheelset {}: {:.0} / {:.0}\n",
            i + 1,
            w[0],
            w[1]
        ));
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
    Ok(t.trim_end().to_string())
}
