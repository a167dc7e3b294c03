//! Numerical faults in the time loop (issue 16, part 3): each either simulates physically or
//! stops with a named `SimError`, and the outputs written so far stay valid (no NaN, the
//! summary parses and says why the run stopped).
#![cfg(feature = "cli")]

mod common;

use std::path::{Path, PathBuf};

use common::{coach, repo, run_cli};
use rapier3d_f64::math::Vector;
use rapier_rail::prelude::*;
use rapier_rail::vehicle::BodyRole;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rr-faults-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A scenario on rigid straight track: `body` appended to the common keys.
fn scenario(dir: &Path, vehicle: &str, body: &str) -> String {
    let text = format!(
        "name = \"fault\"\nvehicle = \"{}\"\ntrack = \"{}\"\nrails = \"rigid\"\nstart_m = 50.0\n{body}",
        repo(vehicle).display(),
        repo("tracks/straight.toml").display()
    );
    let p = dir.join("fault.toml");
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// Runs `simulate` on scenario file `f` into `dir/out`: (success, stderr, output directory).
fn simulate_in(dir: &Path, f: &str) -> (bool, String, PathBuf) {
    let out = dir.join("out");
    let (ok, _, err) = run_cli(&["simulate", f, "--out", &out.display().to_string()]);
    (ok, err, out)
}

/// The dip file at `scale` of its 30 mm, at 350 km/h over 120 m.
fn dip_body(scale: f64) -> String {
    format!(
        "speed_kmh = 350.0\ndistance_m = 120.0\ndt_s = 2.5e-4\n[irregularities]\nvertical = false\nlateral = false\ncross_level = false\nvertical_file = \"{}\"\nscale = {scale}\n[output]\nsample_interval_s = 1e-3\n",
        repo("tracks/irregularities/dip_30mm.csv").display()
    )
}

/// The outputs of a run are valid: summary.json parses, wheels.csv has rows and no NaN or
/// infinity anywhere.
fn outputs_valid(out: &Path) -> serde_json::Value {
    let summary = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
    assert!(
        !summary.contains("NaN") && !summary.contains("inf"),
        "summary"
    );
    let v: serde_json::Value = serde_json::from_str(&summary).expect("summary parses");
    let csv = std::fs::read_to_string(out.join("wheels.csv")).expect("wheels.csv");
    assert!(csv.lines().count() >= 2, "wheels.csv has a header and rows");
    for (i, line) in csv.lines().enumerate().skip(1) {
        assert!(
            !line.contains("NaN") && !line.contains("inf"),
            "wheels.csv line {}: {line}",
            i + 1
        );
    }
    v
}

fn stat(w: &serde_json::Value, key: &str, s: &str) -> f64 {
    w[key][s].as_f64().unwrap_or_else(|| panic!("{key}.{s}"))
}

#[test]
fn wheels_lift_off_over_a_9_mm_dip_at_350_kmh_and_land() {
    let d = scratch("dip9");
    let f = scenario(&d, "urdf/coach.urdf", &dip_body(0.3));
    let (ok, err, out) = simulate_in(&d, &f);
    assert!(ok, "{err}");
    let v = outputs_valid(&out);
    for w in v["wheels"].as_array().unwrap() {
        let (lift_max, lift_min) = (
            stat(w, "wheel_lift_m", "max"),
            stat(w, "wheel_lift_m", "min"),
        );
        let (n_min, n_mean) = (
            stat(w, "normal_force_n", "min"),
            stat(w, "normal_force_n", "mean"),
        );
        println!(
            "{}: lift {:.2} … {:.2} mm, N min {n_min:.0} N, mean {n_mean:.0} N, lifted {:.1} % of the run",
            w["id"],
            lift_min * 1e3,
            lift_max * 1e3,
            100.0 * w["lifted_fraction"].as_f64().unwrap()
        );
        // lifted off (no force, the wheel mm above the rail) and landed again: it never sinks
        // into the rail by more than a Hertz approach (the wheel found on its way down)
        assert!(n_min == 0.0 && lift_max > 2e-3, "lift-off");
        assert!(lift_min > -1e-3, "sank {lift_min} m into the rail");
        // vertical momentum: over the run the rails carry the wheel's static load on average
        assert!((n_mean / 68_670.0 - 1.0).abs() < 0.01, "mean load {n_mean}");
    }
}

#[test]
fn a_30_mm_dip_at_350_kmh_stops_as_a_derailment_with_valid_outputs() {
    let d = scratch("dip30");
    let f = scenario(&d, "urdf/coach.urdf", &dip_body(1.0));
    let (ok, err, out) = simulate_in(&d, &f);
    assert!(!ok, "a 30 mm dip at 350 km/h lifts a wheel past its flange");
    assert!(
        err.contains("derailment at t =") && err.contains("lifted past its flange"),
        "{err}"
    );
    let v = outputs_valid(&out);
    assert!(v["derailed"]["wheel_lift_m"].as_f64().unwrap() > 0.028);
}

#[test]
fn a_wheelset_dropped_from_5_mm_falls_lands_and_settles() {
    let model = coach();
    let dt = 1e-4;
    let mut world = RailWorld::new(Level, dt).unwrap();
    let h = world
        .add_vehicle(&model, VehiclePlacement::at_m(0.0).speed_m_s(10.0))
        .unwrap();
    world.step().unwrap();
    let total = |w: &RailWorld| -> f64 {
        let cw = &w.rail.vehicle(h).unwrap().contact_wheelsets()[0];
        (0..2)
            .flat_map(|k| cw.patches(k))
            .map(|p| p.force_n.z)
            .sum()
    };
    let static_n = total(&world);
    let ws = {
        let v = world.rail.vehicle(h).unwrap();
        let i = (0..model.bodies.len())
            .find(|&i| model.bodies[i].role == BodyRole::Wheelset)
            .unwrap();
        v.bodies()[i]
    };
    let rb = &mut world.physics.bodies[ws];
    let t = rb.translation();
    rb.set_translation(t + Vector::new(0.0, 0.0, 0.005), false);
    let (mut peak, mut landed, mut airborne_steps, mut lowest) = (0.0f64, false, 0, 0.0f64);
    let mut last = Vec::new();
    world
        .run_until(1.5, |w| {
            let n = total(w);
            if n == 0.0 {
                airborne_steps += 1;
            } else {
                landed = true;
            }
            let cw = &w.rail.vehicle(h).unwrap().contact_wheelsets()[0];
            lowest = lowest.min(cw.wheel_lift_m(0)).min(cw.wheel_lift_m(1));
            peak = peak.max(n);
            if w.time_s() > 1.4 {
                last.push(n);
            }
        })
        .expect("lands and rolls on");
    let settled = last.iter().sum::<f64>() / last.len() as f64;
    println!(
        "airborne {:.1} ms in all, peak {:.0} kN, deepest {:.2} mm into the rail, settled {:.2} kN (static {:.2} kN)",
        airborne_steps as f64 * dt * 1e3,
        peak / 1e3,
        -lowest * 1e3,
        settled / 1e3,
        static_n / 1e3
    );
    // it fell (5 mm under its weight and the springs' preload take about 12 ms), landed
    // without sinking into the rail beyond a Hertz approach, and came back to its static load
    assert!(
        landed && airborne_steps as f64 * dt > 5e-3,
        "it fell and landed"
    );
    assert!(
        peak.is_finite() && peak > 2.0 * static_n,
        "an impact: {peak}"
    );
    assert!(lowest > -1e-3, "sank {lowest} m");
    assert!(
        (settled / static_n - 1.0).abs() < 0.01,
        "settled {settled} vs {static_n}"
    );
}

/// A run that must stop: a named `SimError` on the command line, and the outputs up to it
/// valid.
fn stops_named(dir: &Path, vehicle: &str, body: &str) -> (String, serde_json::Value) {
    let f = scenario(dir, vehicle, body);
    let (ok, err, out) = simulate_in(dir, &f);
    assert!(!ok, "must stop");
    assert!(err.contains("at t ="), "a named error saying when: {err}");
    (err, outputs_valid(&out))
}

/// Runs the coach with its URDF text edited (`from` → `to`, every occurrence) on a short
/// scenario: (success, stderr, output directory).
fn run_edited_coach(name: &str, from: &str, to: &str) -> (bool, String, PathBuf) {
    let d = scratch(name);
    let urdf = std::fs::read_to_string(repo("urdf/coach.urdf")).unwrap();
    assert!(urdf.contains(from), "{from}");
    let edited = d.join("edited.urdf");
    std::fs::write(&edited, urdf.replace(from, to)).unwrap();
    let body = "speed_kmh = 100.0\ndistance_m = 50.0\ndt_s = 2.5e-4\n";
    let f = scenario(&d, &edited.display().to_string(), body);
    simulate_in(&d, &f)
}

#[test]
fn an_extreme_stiffness_ratio_is_stopped_at_the_first_step_naming_the_element() {
    // secondary springs 1e13 N/m on 3.1 t bogies: ω dt ≈ 15 at 250 µs, far beyond the
    // explicit step's stability limit of 2
    let (ok, err, out) = run_edited_coach("stiff", "kz=\"1.48e5\"", "kz=\"1e13\"");
    println!("{err}");
    assert!(!ok, "must stop");
    for needle in [
        "too long",
        "suspension element `secondary_",
        "ω·dt",
        "use dt_s below",
    ] {
        assert!(err.contains(needle), "`{needle}` missing: {err}");
    }
    // nothing was simulated, so nothing is written
    assert!(!out.join("summary.json").exists());
}

#[test]
fn an_extreme_mass_ratio_simulates_or_stops_named_with_valid_outputs() {
    // a carbody of 32 000 t on the coach's bogies (750 times its mass): 39 MN per wheel
    let (ok, err, out) = run_edited_coach(
        "heavy",
        "<mass value=\"42400\"/>",
        "<mass value=\"3.2e7\"/>",
    );
    println!("{err}");
    if !ok {
        assert!(err.contains("at t ="), "a named error saying when: {err}");
    }
    if out.join("summary.json").exists() {
        let v = outputs_valid(&out);
        assert_eq!(v["stopped"].is_string(), !ok);
    }
}

#[test]
fn a_runaway_load_stops_as_unstable_with_the_outputs_up_to_it() {
    // 300 MN lifting the carbody from 50 ms: it flies off, and the monitor stops the run
    let d = scratch("runaway");
    let (err, v) = stops_named(
        &d,
        "urdf/coach.urdf",
        "speed_kmh = 100.0\ndistance_m = 50.0\ndt_s = 2.5e-4\n[[loads]]\nbody = \"carbody\"\nforce_n = [0.0, 0.0, 3e8]\nfrom_s = 0.05\n",
    );
    assert!(err.contains("unstable at t ="), "{err}");
    assert!(v["stopped"].as_str().unwrap().contains("unstable at t ="));
    assert!(v["simulated_s"].as_f64().unwrap() > 0.05);
}

#[test]
fn a_time_step_at_the_upper_limit_is_stopped_at_the_first_step_naming_the_contact() {
    // 2 ms, the largest dt_s a scenario accepts: the wheelset on its Hertz contact
    // (ω ≈ 1.7e3 rad/s) is beyond the explicit step's limit
    let d = scratch("dt");
    let f = scenario(
        &d,
        "urdf/coach.urdf",
        "speed_kmh = 100.0\ndistance_m = 50.0\ndt_s = 2e-3\n",
    );
    let (ok, err, out) = simulate_in(&d, &f);
    println!("{err}");
    assert!(!ok);
    for needle in [
        "too long",
        "`wheelset_1`",
        "wheel–rail contact",
        "use dt_s below",
    ] {
        assert!(err.contains(needle), "`{needle}` missing: {err}");
    }
    assert!(!out.join("summary.json").exists());
}

#[test]
fn a_wheelset_without_roll_inertia_is_stopped_at_the_first_step_naming_its_roll() {
    // a wheelset of 1e-200 kg·m² about every axis ran to exit 0; 1e-6 and 1 were reported as
    // a flange climb a few steps in: its roll on its contact is beyond the explicit step
    for v in ["1e-200", "1e-6", "1"] {
        let (ok, err, out) = run_edited_coach(
            &format!("roll{v}"),
            "<inertia ixx=\"717\" ixy=\"0\" ixz=\"0\" iyy=\"120\" iyz=\"0\" izz=\"717\"",
            &format!("<inertia ixx=\"{v}\" ixy=\"0\" ixz=\"0\" iyy=\"{v}\" iyz=\"0\" izz=\"{v}\""),
        );
        println!("{err}");
        assert!(!ok, "{v}: must stop");
        for needle in [
            "too long",
            "the roll of `wheelset_",
            "roll inertia",
            "use dt_s below",
        ] {
            assert!(err.contains(needle), "{v}: `{needle}` missing: {err}");
        }
        assert!(!err.contains("derail"), "{err}");
        assert!(!out.join("summary.json").exists());
    }
}

#[test]
fn a_vehicle_started_off_the_rails_stops_with_a_named_error() {
    let model = coach();
    let mut world = RailWorld::new(Level, 2.5e-4).unwrap();
    let h = world
        .add_vehicle(&model, VehiclePlacement::at_m(0.0).speed_kmh(100.0))
        .unwrap();
    let bodies: Vec<_> = world.rail.vehicle(h).unwrap().bodies().to_vec();
    for b in bodies {
        let rb = &mut world.physics.bodies[b];
        let t = rb.translation();
        rb.set_translation(t + Vector::new(0.0, 0.3, 0.0), false);
    }
    let err = world
        .run_until(3.0, |w| {
            for b in w.rail.vehicle(h).unwrap().bodies() {
                let p = w.physics.bodies[*b].translation();
                assert!(p.is_finite(), "non-finite state while running");
            }
        })
        .expect_err("a vehicle beside the rails cannot run on");
    let msg = err.to_string();
    println!("{msg}");
    assert!(
        matches!(err, SimError::Derailed(_) | SimError::Unstable { .. }),
        "{msg}"
    );
    assert!(msg.contains("at t ="), "{msg}");
}
