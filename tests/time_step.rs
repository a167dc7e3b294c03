//! The README's time-step study as a test: the coach at 100 km/h over a 2 mm × 6 m cosine dip
//! on rigid track, the front-left wheel's normal force against a run at 25 µs. The step the
//! scenarios use (250 µs) must keep the accuracy the README states, and the error must fall as
//! the step does (a convergence study, independent of any stored figure).

mod common;

use rapier_rail::prelude::*;

/// The front-left wheel load every 2 ms (a multiple of every step here) over `t_end_s`.
fn wheel_load(dt_s: f64, t_end_s: f64) -> Vec<f64> {
    let model = common::coach();
    let dip = CosineDip {
        start_m: 30.0,
        length_m: 6.0,
        depth_m: 0.002,
    };
    let mut world = RailWorld::new(dip, dt_s).expect("world");
    let h = world
        .add_vehicle(&model, VehiclePlacement::at_m(0.0).speed_kmh(100.0))
        .expect("coach");
    let every = (2e-3 / dt_s).round() as usize;
    assert!(
        (every as f64 * dt_s - 2e-3).abs() < 1e-12,
        "2 ms is not a multiple of {dt_s}"
    );
    let mut out = Vec::new();
    let mut k = 0;
    world
        .run_until(t_end_s, |w| {
            k += 1;
            if k % every == 0 {
                let v = w.rail.vehicle(h).expect("vehicle");
                out.push(v.contact_wheelsets()[0].wheel_loads_n()[0]);
            }
        })
        .expect("stable");
    out
}

/// RMS difference of two series over their common length.
fn rms_error(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let d: Vec<f64> = (0..n).map(|i| a[i] - b[i]).collect();
    common::rms(&d)
}

#[test]
fn wheel_load_converges_with_the_step_and_250_us_keeps_the_stated_accuracy() {
    // the README's window: 4 s (the front wheelset crosses the dip at 1.08–1.30 s, the rear
    // one at 1.7–1.9 s; the RMS is over the whole window, quiet parts included)
    let t_end = 4.0;
    let reference = wheel_load(2.5e-5, t_end);
    let mean = reference.iter().sum::<f64>() / reference.len() as f64;
    let dynamic: Vec<f64> = reference.iter().map(|v| v - mean).collect();
    let dyn_rms = common::rms(&dynamic);
    assert!(dyn_rms > 100.0, "the dip excites the wheel: {dyn_rms} N");
    let errors: Vec<(f64, f64)> = [1e-4, 2e-4, 2.5e-4, 4e-4]
        .into_iter()
        .map(|dt| (dt, rms_error(&wheel_load(dt, t_end), &reference)))
        .collect();
    for &(dt, e) in &errors {
        println!(
            "dt {:>5.0} µs: RMS error {e:7.2} N = {:.4} % of the load, {:.2} % of the dynamic RMS",
            dt * 1e6,
            100.0 * e / mean,
            100.0 * e / dyn_rms
        );
    }
    // convergence: halving the step from 200 µs to 100 µs divides the error by more than 2
    // (between first and second order: the velocity terms are first order)
    let e = |dt: f64| {
        errors
            .iter()
            .find(|x| x.0 == dt)
            .map(|x| x.1)
            .unwrap_or(f64::NAN)
    };
    assert!(e(1e-4) < 0.5 * e(2e-4), "{} vs {}", e(1e-4), e(2e-4));
    assert!(e(2.5e-4) < e(4e-4) && e(2e-4) < e(2.5e-4));
    // the README's statement for the scenarios' 250 µs: within 0.05 % of the static load
    assert!(
        100.0 * e(2.5e-4) / mean < 0.05,
        "{} % of the load",
        100.0 * e(2.5e-4) / mean
    );
    // and the dynamic part within the 11.5 % the README's table gives
    assert!(100.0 * e(2.5e-4) / dyn_rms < 12.0);
    // and 400 µs is beyond it (why the scenarios do not use it)
    assert!(100.0 * e(4e-4) / mean > 0.05);
}
