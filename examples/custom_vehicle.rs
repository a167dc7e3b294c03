//! A vehicle built from a user's URDF file and run over a short track of one's own.
//!
//! `cargo run --release --example custom_vehicle [-- path/to/vehicle.urdf]`
//!
//! Without an argument it takes `urdf/two_axle_wagon.urdf` (a two-axle freight wagon, no
//! bogies). The track is written inline as a track file: 300 m of straight 60E1 track with a
//! 10 mm cosine dip 20 m long, flexible rails on Zhai's ballasted track. The wagon runs over it
//! at 80 km/h; the printout gives each wheel's static load (its share of the weight), and the
//! least and largest vertical force while crossing the dip.

use std::path::{Path, PathBuf};

use rapier_rail::prelude::*;
use rapier_rail::track::TrackFile;

const TRACK: &str = r#"
name = "dip"
rail_profile = "60E1"
rail_inclination = 40

[[segment]]
type = "straight"
length_m = 300.0

[vertical]
type = "cosine_dip"
start_m = 60.0
length_m = 20.0
depth_m = 0.010

[flexible]
foundation = "discrete"
"#;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let urdf = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/two_axle_wagon.urdf"));
    // errors name the file, line, element and value
    let vehicle = VehicleModel::from_urdf_file(&urdf)?;
    let track = TrackFile::parse(TRACK, Path::new("inline track"))?;
    println!(
        "{}: {} bodies, {} wheelsets, {:.0} kg, on `{}`",
        vehicle.name,
        vehicle.bodies.len(),
        vehicle.wheelsets.len(),
        vehicle.total_mass_kg(),
        track.name
    );
    let mut world = RailWorld::new(track, 2.5e-4)?;
    let h = world.add_vehicle(
        &vehicle,
        VehiclePlacement::at_m(30.0)
            .speed_kmh(80.0)
            .without_colliders(),
    )?;
    let n = world
        .rail
        .vehicle(h)
        .map_or(0, |v| v.contact_wheelsets().len());
    let mut range = vec![[(f64::INFINITY, f64::NEG_INFINITY); 2]; n];
    world.run_until(60.0 / (80.0 / 3.6), |w| {
        if let Some(v) = w.rail.vehicle(h) {
            for (r, ws) in range.iter_mut().zip(v.contact_wheelsets()) {
                for (k, q) in ws.wheel_loads_n().into_iter().enumerate() {
                    r[k] = (r[k].0.min(q), r[k].1.max(q));
                }
            }
        }
    })?;
    let v = world.rail.vehicle(h).ok_or("vehicle")?;
    for (ws, r) in v.contact_wheelsets().iter().zip(&range) {
        let name = &vehicle.bodies[ws.model_body()].name;
        for (k, side) in ["left", "right"].iter().enumerate() {
            println!(
                "{name} {side:>5}: static {:8.0} N, over the dip {:8.0} … {:8.0} N",
                ws.static_wheel_load_n(),
                r[k].0,
                r[k].1
            );
        }
    }
    Ok(())
}
