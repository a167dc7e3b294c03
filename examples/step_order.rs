//! The time loop's order, and what it costs: the first-order force pass (rapier's velocities as
//! they are, half a step behind the positions) against the second-order one (velocities
//! predicted to the positions' instant), alternately in one process.
//!
//! `cargo run --release --example step_order [SCENARIO]` (default: the shipped
//! `straight_irregular.toml` on rigid rails, 160 km/h, 60 m). For each loop and step: the
//! errors of the 20 Hz Q and Y against the same loop at 12.5 µs (worst wheel, RMS over the
//! filtered reference's standard deviation), their observed order, and the cost of a step;
//! last, the cost ratio of the two loops measured in alternating rounds.

use std::time::Instant;

use rapier_rail::app::scenario::step_study::{errors_against, record_wheel_series, WheelSeries};
use rapier_rail::app::scenario::Scenario;
use rapier_rail::prelude::*;

/// The scenario's run at step `dt` with the velocity predictor on or off.
fn run(sc: &Scenario, dt: f64, predictor: bool) -> WheelSeries {
    let track = sc.build_track().expect("track");
    let system = RailSystem::builder(track)
        .contact(ContactModel::default().with_patches(PatchModel::Zones))
        .velocity_predictor(predictor)
        .build();
    let mut world = RailWorld::from_system(system, dt).expect("world");
    let h = world
        .add_vehicle(
            &sc.vehicle,
            VehiclePlacement::at_m(sc.spec.start_m)
                .speed_m_s(sc.spec.speed_kmh / 3.6)
                .without_colliders(),
        )
        .expect("vehicle");
    record_wheel_series(&mut world, h, sc.duration_s(), sc.spec.start_m).expect("stable")
}

fn main() {
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tracks/scenarios/straight_irregular.toml"
        )
        .into()
    });
    let mut sc = Scenario::from_file(&path).expect("scenario");
    if std::env::args().nth(1).is_none() {
        sc = sc.with_speed_kmh(160.0).expect("speed");
        sc.spec.distance_m = Some(60.0);
        sc.spec.duration_s = None;
        sc.spec.rails = rapier_rail::app::scenario::RailsChoice::Rigid;
    }
    let dts = [5e-5, 1e-4, 2e-4, 4e-4];
    for (label, on) in [
        ("first-order force pass", false),
        ("predicted velocities", true),
    ] {
        let reference = run(&sc, 1.25e-5, on);
        println!("{label}: errors against 12.5 µs");
        let mut last: Option<(f64, f64, f64)> = None;
        for &dt in &dts {
            let s = run(&sc, dt, on);
            let (e, _) = errors_against(&s, &reference);
            let order = last.map(|(d0, q0, y0)| {
                let l = (dt / d0).ln();
                ((e.q_20hz / q0).ln() / l, (e.y_20hz / y0).ln() / l)
            });
            println!(
                "  {:>6.1} µs: Q 20 Hz {:.4} %, Y 20 Hz {:.4} %{}",
                dt * 1e6,
                100.0 * e.q_20hz,
                100.0 * e.y_20hz,
                order.map_or(String::new(), |(q, y)| format!("  (orders {q:.2}, {y:.2})"))
            );
            last = Some((dt, e.q_20hz, e.y_20hz));
        }
    }
    // the cost of a step, the two loops in alternating rounds (a busy machine slows both)
    let mut ratios = Vec::new();
    for _ in 0..3 {
        let t = Instant::now();
        let a = run(&sc, 2.5e-4, false);
        let first = t.elapsed().as_secs_f64() / a.steps as f64;
        let t = Instant::now();
        let b = run(&sc, 2.5e-4, true);
        let second = t.elapsed().as_secs_f64() / b.steps as f64;
        ratios.push(second / first);
        println!(
            "250 µs: {:.1} µs a step first order, {:.1} µs predicted",
            first * 1e6,
            second * 1e6
        );
    }
    ratios.sort_by(f64::total_cmp);
    println!(
        "cost of the predicted loop over the first-order one (median of 3 alternating rounds): {:.3}",
        ratios[1]
    );
}
