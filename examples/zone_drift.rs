//! The zone drift reuse measured in one process: the coach on flexible straight track with the
//! ORE B176 low-level irregularities (the seed's case (a), as `straight_irregular.toml`), with
//! the zones' nodes carried over the wheels' drift across the rail (the default) and searched
//! again on every lateral move (`SearchOptions::zone_drift_m = 0`), run alternately.
//!
//! `cargo run --release --example zone_drift [-- seconds rounds]`
//!
//! Prints each run's real-time factor, the ratio of the two per round, and how far the front
//! left wheel's load of the two differs (RMS after 0.5 s of settling, and against its dynamic
//! part).

use std::path::Path;

use rapier_rail::contact::geometry::SearchOptions;
use rapier_rail::contact::{ContactModel, PatchModel};
use rapier_rail::prelude::*;
use rapier_rail::sim::RailSystem;
use rapier_rail::track::irregularity::{Irregularity, IrregularitySpec};

/// The front left wheel's load every step, and the run's real-time factor.
fn run(drift_m: f64, seconds: f64) -> (Vec<f64>, f64) {
    let model =
        VehicleModel::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/coach.urdf"))
            .expect("coach.urdf");
    let irregularity =
        Irregularity::build(&IrregularitySpec::default(), 0.0, 400.0, Path::new("."))
            .expect("irregularities");
    let track = Track::straight(Level)
        .with_flexible_rails(FlexibleTrackConfig::default())
        .with_irregularity(irregularity);
    let default = ContactModel::default().with_patches(PatchModel::Zones);
    let contact = default.clone().with_search(SearchOptions {
        zone_drift_m: drift_m,
        ..*default.search()
    });
    let system = RailSystem::builder(track).contact(contact).build();
    let mut world = RailWorld::from_system(system, 2.5e-4).expect("world");
    let h = world
        .add_vehicle(&model, VehiclePlacement::at_m(50.0).speed_kmh(100.0))
        .expect("coach");
    let mut loads = Vec::new();
    let t = std::time::Instant::now();
    world
        .run_until(seconds, |w| {
            let ws = w
                .rail
                .vehicle(h)
                .and_then(|v| v.contact_wheelsets().first());
            // after the start's settling, as the flexible_track example
            if let Some(ws) = ws.filter(|_| w.time_s() > 0.5) {
                loads.push(ws.wheel_loads_n()[0]);
            }
        })
        .expect("stable");
    (loads, seconds / t.elapsed().as_secs_f64())
}

fn main() {
    let arg = |i: usize, default: f64| {
        std::env::args()
            .nth(i)
            .and_then(|s| s.parse().ok())
            .unwrap_or(default)
    };
    let (seconds, rounds) = (arg(1, 4.0), arg(2, 3.0) as usize);
    let drift = SearchOptions::default().zone_drift_m;
    println!("the coach at 100 km/h on flexible irregular track, {seconds} s a run");
    for round in 1..=rounds {
        let (carried, rt_carried) = run(drift, seconds);
        let (searched, rt_searched) = run(0.0, seconds);
        let n = carried.len().min(searched.len()).max(1);
        let mean = searched.iter().take(n).sum::<f64>() / n as f64;
        let rms = |f: &dyn Fn(usize) -> f64| {
            ((0..n).map(|i| f(i).powi(2)).sum::<f64>() / n as f64).sqrt()
        };
        let dynamic = rms(&|i| searched[i] - mean);
        let diff = rms(&|i| carried[i] - searched[i]);
        println!(
            "round {round}: carried {rt_carried:.2}× real time, searched again {rt_searched:.2}×: \
             ratio {:.3}; wheel load differs by {diff:.2} N RMS ({:.1e} of its dynamic RMS {dynamic:.0} N)",
            rt_carried / rt_searched,
            diff / dynamic
        );
    }
}
