//! The coach on the flexible track: weight share, deflection against the static closed form,
//! mesh and time-step convergence of the wheel load, and the moving window's boundaries.

mod common;

use rapier_rail::prelude::*;

struct Stats {
    mean_n: f64,
    std_n: f64,
    all_wheels_mean_n: f64,
    deflection_m: f64,
    series: Vec<f64>,
}

fn run(config: FlexibleTrackConfig, speed_kmh: f64, dt: f64, seconds: f64) -> Stats {
    let model = common::coach();
    let track = Track::straight(Level).with_flexible_rails(config);
    let mut world = RailWorld::new(track, dt).expect("valid step");
    let h = world
        .add_vehicle(&model, VehiclePlacement::at_m(0.0).speed_kmh(speed_kmh))
        .expect("coach inserts");
    let (mut series, mut all, mut count, mut w) = (Vec::new(), 0.0, 0usize, 0.0);
    let every = (5e-4 / dt).round().max(1.0) as usize;
    let mut k = 0;
    world
        .run_until(seconds, |world| {
            k += 1;
            if world.time_s() <= 0.5 || k % every != 0 {
                return;
            }
            let v = world.rail.vehicle(h).expect("vehicle");
            let ws = &v.contact_wheelsets()[0];
            series.push(ws.wheel_loads_n()[0]);
            w += ws.rail_deflection(0).vertical_m;
            for ws in v.contact_wheelsets() {
                all += ws.wheel_loads_n().iter().sum::<f64>();
                count += 2;
            }
        })
        .expect("stable run");
    let n = series.len() as f64;
    let mean = series.iter().sum::<f64>() / n;
    Stats {
        mean_n: mean,
        std_n: (series.iter().map(|q| (q - mean).powi(2)).sum::<f64>() / n).sqrt(),
        all_wheels_mean_n: all / count as f64,
        deflection_m: w / n,
        series,
    }
}

#[test]
fn coach_at_100_kmh_carries_its_weight_share_and_deflects_the_rail_as_the_static_check_says() {
    let config = FlexibleTrackConfig::default();
    let s = run(config.clone(), 100.0, 2.5e-4, 2.0);
    let share = 56_000.0 * rapier_rail::STANDARD_GRAVITY_M_S2 / 8.0;
    // the static check: the rail on the smeared (Winkler) foundation under the bogie's two
    // axles 2.5 m apart, w(x) = Pβ/(2k) e^(−βx)(cos βx + sin βx) superposed (the other bogie,
    // 17.5 m away, adds e^(−20) of it)
    let k = config.foundation_modulus_n_m2();
    let beta = (k / (4.0 * config.ei_vertical_n_m2())).powf(0.25);
    let green = |x: f64| {
        let bx = beta * x.abs();
        beta / (2.0 * k) * (-bx).exp() * (bx.cos() + bx.sin())
    };
    let w_static = share * (green(0.0) + green(2.5));
    println!(
        "100 km/h: mean wheel load {:.1} N (all eight wheels {:.1} N) vs share {share:.1} N ({:+.3} %); \
         rail deflection under the wheel {:.4} mm vs Winkler {:.4} mm ({:+.2} %, discrete supports against smeared)",
        s.mean_n,
        s.all_wheels_mean_n,
        100.0 * (s.all_wheels_mean_n / share - 1.0),
        -s.deflection_m * 1e3,
        w_static * 1e3,
        100.0 * (-s.deflection_m / w_static - 1.0)
    );
    assert!((s.all_wheels_mean_n / share - 1.0).abs() < 0.005);
    assert!((s.mean_n / share - 1.0).abs() < 0.005);
    assert!((-s.deflection_m / w_static - 1.0).abs() < 0.05);
}

/// RMS difference of two wheel-load histories sampled at the same instants [N].
fn rms_difference(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len()).max(1);
    (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / n as f64).sqrt()
}

#[test]
fn wheel_load_converges_with_the_mesh_and_the_time_step() {
    for v in [100.0, 350.0] {
        let with = |per: usize| FlexibleTrackConfig {
            elements_per_bay: per,
            ..Default::default()
        };
        let mesh: Vec<Stats> = [2, 3, 6]
            .iter()
            .map(|&p| run(with(p), v, 2.5e-4, 1.5))
            .collect();
        let fine = &mesh[2];
        let e: Vec<f64> = mesh[..2]
            .iter()
            .map(|m| rms_difference(&m.series, &fine.series) / fine.std_n)
            .collect();
        println!(
            "{v} km/h, 250 µs: wheel load against 6 elements per bay (dynamic part {:.1} N std): 2 per bay {:.1} %, 3 per bay {:.1} % RMS",
            fine.std_n,
            100.0 * e[0],
            100.0 * e[1]
        );
        assert!(e[1] < 0.12 && e[1] < e[0]);
        let steps: Vec<Stats> = [5e-4, 2.5e-4, 1e-4]
            .iter()
            .map(|&dt| run(FlexibleTrackConfig::default(), v, dt, 1.5))
            .collect();
        let fine = &steps[2];
        let e: Vec<f64> = steps[..2]
            .iter()
            .map(|m| rms_difference(&m.series, &fine.series) / fine.std_n)
            .collect();
        println!(
            "{v} km/h, 3 per bay: wheel load against 100 µs (dynamic part {:.1} N std): 500 µs {:.1} %, 250 µs {:.1} % RMS",
            fine.std_n,
            100.0 * e[0],
            100.0 * e[1]
        );
        // what remains at 250 µs is mostly the wheel–rail contact resonance near 1.8 kHz, which
        // a 2 kHz Nyquist frequency cannot follow: a few tens of newtons on 68.7 kN (this is the
        // unfiltered ringing; the time step's accuracy in what an engineer reads, the 20 Hz
        // forces, is `step-study`'s and tests/time_step.rs's)
        assert!(e[1] < 0.2 && e[1] < e[0]);
    }
}

#[test]
fn window_ends_leave_no_trace_in_the_wheel_load() {
    // the same run with 60 m and 120 m of rail: waves reflected at the window's ends would
    // differ between the two
    let short = run(FlexibleTrackConfig::default(), 350.0, 2.5e-4, 1.5);
    let long = run(
        FlexibleTrackConfig {
            window_m: 120.0,
            ..Default::default()
        },
        350.0,
        2.5e-4,
        1.5,
    );
    let worst = short
        .series
        .iter()
        .zip(&long.series)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!("350 km/h, 60 m against 120 m of rail: largest difference in the wheel load {worst:.3} N (dynamic part {:.1} N std)", long.std_n);
    assert!(worst < 0.01 * long.std_n);
}
