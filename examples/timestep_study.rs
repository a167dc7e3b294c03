//! Time-step convergence study of the wheel–rail normal force, and the speed at each step.
//!
//! `cargo run --release --example timestep_study`
//!
//! The coach at 100 km/h on rigid straight track crosses a 2 mm × 6 m cosine dip; the normal
//! force of the front left wheel (sampled every 2 ms over 4 s, a multiple of every step size) is compared with a run at
//! dt = 25 µs. Printed: RMS error against the dynamic part and against the static load, error of
//! the peak, and the real-time factor (simulated seconds per wall second, one core).

use rapier_rail::prelude::*;

fn run(dt: f64) -> (Vec<f64>, f64) {
    let model =
        VehicleModel::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/coach.urdf"))
            .expect("coach.urdf");
    let dip = CosineDip {
        start_m: 30.0,
        length_m: 6.0,
        depth_m: 0.002,
    };
    let mut world = RailWorld::new(dip, dt).expect("world");
    let h = world
        .add_vehicle(&model, VehiclePlacement::at_m(0.0).speed_kmh(100.0))
        .expect("coach");
    let mut out = Vec::new();
    // Sampled every 2 ms: every step size below divides it exactly.
    let every = (2e-3 / dt).round() as usize;
    let mut k = 0;
    let t = std::time::Instant::now();
    world
        .run_until(4.0, |w| {
            k += 1;
            if k % every == 0 {
                if let Some(v) = w.rail.vehicle(h) {
                    out.push(v.contact_wheelsets()[0].wheel_loads_n()[0]);
                }
            }
        })
        .expect("stable");
    (out, t.elapsed().as_secs_f64())
}

fn main() {
    let (r, _) = run(2.5e-5);
    let mean = r.iter().sum::<f64>() / r.len() as f64;
    let rms_dyn = (r.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / r.len() as f64).sqrt();
    let peak = r.iter().copied().fold(0.0, f64::max);
    println!("reference (dt = 25 µs): mean wheel load {mean:.0} N, dynamic RMS {rms_dyn:.0} N, peak {peak:.0} N");
    println!(
        "{:>9} {:>14} {:>14} {:>12} {:>10}",
        "dt [s]", "RMS/dyn [%]", "RMS/load [%]", "peak [%]", "× real time"
    );
    for dt in [5e-5, 1e-4, 2e-4, 2.5e-4, 4e-4, 5e-4, 1e-3] {
        let (x, wall) = run(dt);
        let n = x.len().min(r.len());
        let e = ((0..n).map(|i| (x[i] - r[i]).powi(2)).sum::<f64>() / n as f64).sqrt();
        let p = x.iter().copied().fold(0.0, f64::max);
        println!(
            "{dt:>9.1e} {:>14.2} {:>14.4} {:>+12.3} {:>10.1}",
            100.0 * e / rms_dyn,
            100.0 * e / mean,
            100.0 * (p / peak - 1.0),
            4.0 / wall
        );
    }
}
