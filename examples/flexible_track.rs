//! The coach on flexible straight track: the wheel load along the track and the speed of the
//! simulation, with the rigid track alongside for the ratio (both measured in this one run).
//!
//! `cargo run --release --example flexible_track [-- seconds]`
//!
//! For 100, 230 and 350 km/h: mean, standard deviation and range of the front left wheel's
//! load after 0.5 s of settling, the rail deflection under it, and the real-time factor
//! (simulated seconds per wall second, one core) on rigid and on flexible track (60 m of both
//! rails, vertical and lateral, on Zhai's ballasted track) at the default step of 250 µs.

use rapier_rail::prelude::*;

struct Run {
    mean_n: f64,
    std_n: f64,
    min_n: f64,
    max_n: f64,
    deflection_m: f64,
    realtime: f64,
}

fn run(flexible: bool, speed_kmh: f64, seconds: f64) -> Run {
    let model =
        VehicleModel::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/coach.urdf"))
            .expect("coach.urdf");
    let mut track = Track::straight(Level);
    if flexible {
        track = track.with_flexible_rails(FlexibleTrackConfig::default());
    }
    let dt = 2.5e-4;
    let mut world = RailWorld::new(track, dt).expect("world");
    let h = world
        .add_vehicle(&model, VehiclePlacement::at_m(0.0).speed_kmh(speed_kmh))
        .expect("coach");
    let mut loads = Vec::new();
    let mut deflection = 0.0;
    let t = std::time::Instant::now();
    world
        .run_until(seconds, |w| {
            if w.time_s() > 0.5 {
                if let Some(ws) = w
                    .rail
                    .vehicle(h)
                    .and_then(|v| v.contact_wheelsets().first())
                {
                    loads.push(ws.wheel_loads_n()[0]);
                    deflection += ws.rail_deflection(0).vertical_m;
                }
            }
        })
        .expect("stable");
    let wall = t.elapsed().as_secs_f64();
    let n = loads.len().max(1) as f64;
    let mean = loads.iter().sum::<f64>() / n;
    Run {
        mean_n: mean,
        std_n: (loads.iter().map(|q| (q - mean).powi(2)).sum::<f64>() / n).sqrt(),
        min_n: loads.iter().cloned().fold(f64::INFINITY, f64::min),
        max_n: loads.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
        deflection_m: deflection / n,
        realtime: seconds / wall,
    }
}

fn main() {
    let seconds: f64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3.0);
    println!(
        "speed    track      mean Q [N]  std [N]  min…max [N]        rail w [mm]  real time ×"
    );
    for v in [100.0, 230.0, 350.0] {
        let rigid = run(false, v, seconds);
        let flex = run(true, v, seconds);
        for (name, r) in [("rigid", &rigid), ("flexible", &flex)] {
            println!(
                "{v:>3} km/h {name:<9} {:>10.1} {:>8.1}  {:>8.0}…{:<8.0} {:>10.4}  {:>8.1}",
                r.mean_n,
                r.std_n,
                r.min_n,
                r.max_n,
                r.deflection_m * 1e3,
                r.realtime
            );
        }
        println!(
            "         flexible/rigid cost ratio {:.2}",
            rigid.realtime / flex.realtime
        );
    }
}
