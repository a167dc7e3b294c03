//! The rapier model of the coach against the analytical linear model and closed forms.

mod common;

use common::{coach, repo, rms};
use nalgebra::DVector;
use rapier3d_f64::math::{Rotation, Vector};
use rapier_rail::analytical::prony;
use rapier_rail::analytical::{Axis, Coordinate, LinearModel, LinearModelOptions};
use rapier_rail::prelude::*;
use rapier_rail::vehicle::BodyRole;

const DT: f64 = 1e-4;

/// Pitch angle (rotation about y) of a body whose rotation is small.
fn pitch(r: &Rotation) -> f64 {
    let (ax, ay, az) = r.to_euler(rapier3d_f64::math::glamx::EulerRot::ZYX);
    let _ = (ax, az);
    ay
}

/// Runs a free decay of the coach from an initial disturbance and identifies the dominant
/// component of one signal.
fn free_decay(
    disturb: impl Fn(&mut RailWorld, VehicleHandle),
    signal: impl Fn(&RailWorld, VehicleHandle) -> f64,
    duration_s: f64,
    sample_every: usize,
) -> prony::Component {
    let model = coach();
    let mut world = RailWorld::new(Level, DT).unwrap();
    let h = world
        .add_vehicle(&model, VehiclePlacement::default().prescribed())
        .unwrap();
    let rest = signal(&world, h);
    disturb(&mut world, h);
    let mut samples = vec![signal(&world, h) - rest];
    let steps = (duration_s / DT).round() as usize;
    for i in 1..=steps {
        world.step().unwrap();
        if i % sample_every == 0 {
            samples.push(signal(&world, h) - rest);
        }
    }
    let comps = prony::identify(&samples, DT * sample_every as f64, 8);
    comps[0]
}

fn analytic_mode(label: &str) -> Mode {
    let model = LinearModel::new(&coach(), &LinearModelOptions::default()).unwrap();
    model
        .modes()
        .expect("modes")
        .into_iter()
        .find(|m| m.label == label)
        .unwrap_or_else(|| panic!("no analytic mode labelled `{label}`"))
}

fn body(
    world: &RailWorld,
    h: VehicleHandle,
    name: &str,
) -> rapier3d_f64::dynamics::RigidBodyHandle {
    world.rail.vehicle(h).unwrap().body(name).unwrap()
}

fn check(label: &str, measured: prony::Component) {
    let m = analytic_mode(label);
    let df = measured.frequency_hz() / m.frequency_hz - 1.0;
    let dz = measured.damping_ratio() / m.damping_ratio - 1.0;
    println!(
        "{label}: rapier {:.5} Hz ζ {:.5}; analytical {:.5} Hz ζ {:.5}; errors {:+.3} %, {:+.3} %",
        measured.frequency_hz(),
        measured.damping_ratio(),
        m.frequency_hz,
        m.damping_ratio,
        100.0 * df,
        100.0 * dz
    );
    assert!(
        df.abs() < 0.01,
        "{label}: frequency error {:.3} %",
        100.0 * df
    );
    assert!(
        dz.abs() < 0.05,
        "{label}: damping-ratio error {:.3} %",
        100.0 * dz
    );
}

#[test]
fn free_decay_carbody_bounce_matches_eigenvalue() {
    let c = free_decay(
        |w, h| {
            let b = body(w, h, "carbody");
            let rb = &mut w.physics.bodies[b];
            let t = rb.translation();
            rb.set_translation(t + Vector::new(0.0, 0.0, 0.01), false);
        },
        |w, h| w.physics.bodies[body(w, h, "carbody")].translation().z,
        4.0,
        50,
    );
    check("carbody bounce", c);
}

#[test]
fn free_decay_carbody_pitch_matches_eigenvalue() {
    let c = free_decay(
        |w, h| {
            let b = body(w, h, "carbody");
            w.physics.bodies[b].set_rotation(Rotation::from_rotation_y(1e-3), false);
        },
        |w, h| pitch(w.physics.bodies[body(w, h, "carbody")].rotation()),
        4.0,
        50,
    );
    check("carbody pitch", c);
}

#[test]
fn free_decay_bogie_bounce_matches_eigenvalue() {
    let c = free_decay(
        |w, h| {
            for name in ["bogie_front", "bogie_rear"] {
                let b = body(w, h, name);
                let rb = &mut w.physics.bodies[b];
                let t = rb.translation();
                rb.set_translation(t + Vector::new(0.0, 0.0, 0.002), false);
            }
        },
        |w, h| w.physics.bodies[body(w, h, "bogie_front")].translation().z,
        0.6,
        5,
    );
    check("bogies bounce, in phase", c);
}

#[test]
fn free_decay_bogie_pitch_matches_eigenvalue() {
    let c = free_decay(
        |w, h| {
            for name in ["bogie_front", "bogie_rear"] {
                let b = body(w, h, name);
                w.physics.bodies[b].set_rotation(Rotation::from_rotation_y(1e-3), false);
            }
        },
        |w, h| pitch(w.physics.bodies[body(w, h, "bogie_front")].rotation()),
        0.5,
        5,
    );
    check("bogies pitch, in phase", c);
}

#[test]
fn static_deflections_equal_weight_over_stiffness() {
    let model = coach();
    let mut world = RailWorld::new(Level, DT).unwrap();
    let h = world
        .add_vehicle(
            &model,
            VehiclePlacement::default().prescribed().without_preload(),
        )
        .unwrap();
    world.run_until(15.0, |_| {}).unwrap();
    let readings = world
        .rail
        .suspension_readings(h, &world.physics.bodies)
        .unwrap();
    let g = rapier_rail::STANDARD_GRAVITY_M_S2;
    let carbody = model
        .bodies
        .iter()
        .find(|b| b.role == BodyRole::Carbody)
        .unwrap()
        .mass_kg;
    let bogie = model
        .bodies
        .iter()
        .find(|b| b.role == BodyRole::Bogie)
        .unwrap()
        .mass_kg;
    for (s, r) in model.suspensions.iter().zip(&readings) {
        let load = if s.name.starts_with("secondary") {
            // carbody weight shared by 4 springs; the carbody is the child: it sinks below the bogie
            -carbody * g / 4.0
        } else {
            // half the carbody plus a bogie, shared by the bogie's 4 primary springs; the bogie
            // (parent) sinks towards the wheelset
            (carbody / 2.0 + bogie) * g / 4.0
        };
        let expected = load / s.stiffness_n_per_m.z;
        let err = r.deflection_m.z / expected - 1.0;
        println!(
            "{}: deflection {:.6} m, weight/stiffness {:.6} m ({:+.4} %)",
            s.name,
            r.deflection_m.z,
            expected,
            100.0 * err
        );
        assert!(err.abs() < 1e-3, "{}: {:.4} %", s.name, 100.0 * err);
    }
}

#[test]
fn preloaded_coach_starts_in_equilibrium() {
    let model = coach();
    let mut world = RailWorld::new(Level, DT).unwrap();
    let h = world
        .add_vehicle(&model, VehiclePlacement::default().prescribed())
        .unwrap();
    let start: Vec<Vector> = world
        .rail
        .vehicle(h)
        .unwrap()
        .bodies()
        .iter()
        .map(|&b| world.physics.bodies[b].translation())
        .collect();
    let mut max_dev: f64 = 0.0;
    world
        .run_until(2.0, |w| {
            for (b, s) in w.rail.vehicle(h).unwrap().bodies().iter().zip(&start) {
                max_dev = max_dev.max((w.physics.bodies[*b].translation() - *s).length());
            }
        })
        .unwrap();
    println!("largest drift of a body over 2 s: {max_dev:.3e} m");
    assert!(max_dev < 1e-9, "start-up transient: {max_dev:e} m");
}

#[test]
fn cosine_dip_response_matches_analytical_model() {
    let model = coach();
    let v = 100.0 / 3.6;
    let dip = CosineDip {
        start_m: 30.0,
        length_m: 20.0,
        depth_m: 0.01,
    };
    let duration = 4.0;
    let steps = (duration / DT).round() as usize;

    // rapier
    let mut world = RailWorld::new(dip, DT).unwrap();
    let h = world
        .add_vehicle(
            &model,
            VehiclePlacement::at_m(0.0).speed_m_s(v).prescribed(),
        )
        .unwrap();
    let n_el = model.suspensions.len();
    let mut rapier_f: Vec<Vec<Vector>> = vec![Vec::new(); n_el];
    for _ in 0..steps {
        world.step().unwrap();
        let veh = world.rail.vehicle(h).unwrap();
        for (i, (r, e)) in veh.readings().iter().zip(veh.suspension()).enumerate() {
            rapier_f[i].push(r.force_on_parent_n + e.preload_n);
        }
    }

    // analytical, same input: wheelset heights at their positions
    let lin = LinearModel::new(&model, &LinearModelOptions::default()).unwrap();
    let wheel_inputs: Vec<(usize, f64)> = model
        .wheelsets
        .iter()
        .map(|w| {
            let idx = lin
                .input_position(Coordinate::Body {
                    body: w.body,
                    axis: Axis::Z,
                })
                .unwrap();
            (idx, model.bodies[w.body].pose.translation.x)
        })
        .collect();
    let n_in = lin.inputs.len();
    let input = |t: f64| {
        let mut u = DVector::zeros(n_in);
        let mut ud = DVector::zeros(n_in);
        for &(i, x) in &wheel_inputs {
            let xi = x + v * t;
            u[i] = dip.height_m(xi);
            ud[i] = v * dip.slope(xi);
        }
        (u, ud)
    };
    let mut lin_f: Vec<Vec<Vector>> = vec![Vec::new(); n_el];
    lin.simulate(DT, steps, input, |t, q, qd, u, ud| {
        if t < duration - 0.5 * DT {
            for (i, f) in lin.suspension_forces(q, qd, u, ud).into_iter().enumerate() {
                lin_f[i].push(f);
            }
        }
    });

    for (i, s) in model.suspensions.iter().enumerate() {
        let a: Vec<f64> = lin_f[i].iter().map(|f| f.z).collect();
        let diff: Vec<f64> = rapier_f[i]
            .iter()
            .zip(&lin_f[i])
            .map(|(r, l)| r.z - l.z)
            .collect();
        let rel = rms(&diff) / rms(&a);
        println!(
            "{}: RMS vertical force {:.1} N, rapier − analytical RMS {:.2} N ({:.3} %)",
            s.name,
            rms(&a),
            rms(&diff),
            100.0 * rel
        );
        assert!(rel < 0.02, "{}: {:.3} % RMS", s.name, 100.0 * rel);
    }
}

#[test]
fn undamped_energy_is_conserved() {
    let model = coach().without_damping();
    let mut world = RailWorld::new(Level, DT).unwrap();
    let h = world
        .add_vehicle(
            &model,
            VehiclePlacement::at_m(0.0).speed_kmh(100.0).prescribed(),
        )
        .unwrap();
    let e_eq = world
        .rail
        .energy(h, &world.physics.bodies)
        .unwrap()
        .total_j();
    {
        let veh = world.rail.vehicle(h).unwrap();
        let bodies: Vec<_> = veh.bodies().to_vec();
        for (i, b) in bodies.into_iter().enumerate() {
            let role = model.bodies[i].role;
            let rb = &mut world.physics.bodies[b];
            match role {
                BodyRole::Carbody => {
                    let t = rb.translation();
                    rb.set_translation(t + Vector::new(0.0, 0.0, 0.01), false);
                    rb.set_rotation(
                        Rotation::from_rotation_y(2e-3) * Rotation::from_rotation_x(2e-3),
                        false,
                    );
                }
                BodyRole::Bogie => {
                    let t = rb.translation();
                    rb.set_translation(t + Vector::new(0.0, 0.001, 0.002), false);
                    rb.set_rotation(Rotation::from_rotation_y(1e-3), false);
                }
                _ => {}
            }
        }
    }
    let e0 = world
        .rail
        .energy(h, &world.physics.bodies)
        .unwrap()
        .total_j()
        - e_eq;
    let mut series = Vec::new();
    world
        .run_until(10.0, |w| {
            series.push(w.rail.energy(h, &w.physics.bodies).unwrap().total_j() - e_eq);
        })
        .unwrap();
    let per_s = (1.0 / DT) as usize;
    let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    let first = mean(&series[..per_s]);
    let last = mean(&series[series.len() - per_s..]);
    let drift = (last - first) / e0;
    let max_dev = series
        .iter()
        .map(|e| (e / e0 - 1.0).abs())
        .fold(0.0, f64::max);
    println!("vibration energy {e0:.3} J; mean first second {first:.4} J, last second {last:.4} J: drift {:.4} %; largest instantaneous deviation {:.3} %", 100.0 * drift, 100.0 * max_dev);
    assert!(drift.abs() < 1e-3, "energy drift {:.4} %", 100.0 * drift);
}

#[test]
fn two_axle_wagon_and_locomotive_stand_in_equilibrium() {
    for file in ["urdf/two_axle_wagon.urdf", "urdf/locomotive_co_co.urdf"] {
        let model = VehicleModel::from_urdf_file(repo(file)).unwrap();
        let mut world = RailWorld::new(Level, DT).unwrap();
        let h = world
            .add_vehicle(&model, VehiclePlacement::default().prescribed())
            .unwrap();
        // the preloads carry the sprung weight
        let veh = world.rail.vehicle(h).unwrap();
        let sprung: f64 = model
            .bodies
            .iter()
            .filter(|b| b.role != BodyRole::Wheelset)
            .map(|b| b.mass_kg)
            .sum::<f64>()
            * rapier_rail::STANDARD_GRAVITY_M_S2;
        let carried: f64 = veh
            .suspension()
            .iter()
            .filter(|e| {
                model.bodies[model.suspensions[e.model_index].child].role == BodyRole::Wheelset
            })
            .map(|e| -e.preload_n.z)
            .sum();
        assert!(
            (carried / sprung - 1.0).abs() < 1e-9,
            "{file}: springs to the wheelsets carry {carried} N of {sprung} N"
        );
        let start: Vec<Vector> = veh
            .bodies()
            .iter()
            .map(|&b| world.physics.bodies[b].translation())
            .collect();
        world.run_until(2.0, |_| {}).unwrap();
        let veh = world.rail.vehicle(h).unwrap();
        let max_dev = veh
            .bodies()
            .iter()
            .zip(&start)
            .map(|(&b, s)| (world.physics.bodies[b].translation() - *s).length())
            .fold(0.0, f64::max);
        println!(
            "{file}: {} bodies, largest drift over 2 s {max_dev:.3e} m",
            model.bodies.len()
        );
        assert!(max_dev < 1e-9, "{file}: {max_dev:e} m");
    }
}

#[test]
fn a_step_too_long_for_the_springs_stops_at_once_naming_them() {
    // primary springs far too stiff for the step: ω·dt ≫ 2, explicit integration would
    // diverge; the first step's check stops it, naming the element and a step that would do
    // (a run that goes unstable later: tests/numerical_faults.rs)
    let mut model = coach();
    for s in &mut model.suspensions {
        if s.name.starts_with("primary") {
            s.stiffness_n_per_m.z = 1e12;
        }
    }
    let mut world = RailWorld::new(Level, 1e-3).unwrap();
    world
        .add_vehicle(
            &model,
            VehiclePlacement::at_m(100.0).speed_kmh(100.0).prescribed(),
        )
        .unwrap();
    let err = world.run_until(5.0, |_| {}).expect_err("must stop");
    let msg = err.to_string();
    println!("{msg}");
    let SimError::StepTooLong {
        what,
        omega_rad_s,
        dt_s,
        limit_s,
        ..
    } = &err
    else {
        panic!("{msg}")
    };
    assert!(what.contains("`primary_"), "the element is named: {msg}");
    // ω² = k (1/m_bogie + 1/m_wheelset) for the primary spring's z axis
    let mass = |n: &str| model.bodies[model.body_index(n).unwrap()].mass_kg;
    let omega = (1e12 * (1.0 / mass("bogie_front") + 1.0 / mass("wheelset_1"))).sqrt();
    assert!(
        (omega_rad_s / omega - 1.0).abs() < 1e-9,
        "{omega_rad_s} vs {omega}"
    );
    assert!(
        *dt_s == 1e-3 && (limit_s - 2.0 / omega).abs() < 1e-12,
        "{msg}"
    );
    assert!(msg.contains("t = "), "{msg}");
}
