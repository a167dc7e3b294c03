//! The analytical linear model: against the seed's equations re-derived in closed form, against
//! finite differences of the rapier force elements, and its integrator's convergence.

mod common;

use common::coach;
use nalgebra::{DMatrix, DVector};
use rapier3d_f64::dynamics::RigidBodySet;
use rapier3d_f64::geometry::ColliderSet;
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier_rail::analytical::bounce_pitch::{self, BouncePitchParameters};
use rapier_rail::analytical::{Axis, Coordinate, LinearModel, LinearModelOptions};
use rapier_rail::prelude::*;

fn vertical_options() -> LinearModelOptions {
    LinearModelOptions {
        geometric_stiffness: false,
        held_axes: vec![Axis::X, Axis::Y, Axis::Roll, Axis::Yaw],
        ..Default::default()
    }
}

/// The general model, reduced to bounce and pitch, in the seed's coordinate order and sign
/// (pitch positive nose up), with the longitudinal springs removed (the seed's model has none).
fn reduced_general(options: &LinearModelOptions) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let mut v = coach();
    for s in &mut v.suspensions {
        s.stiffness_n_per_m.x = 0.0;
        s.damping_n_s_per_m.x = 0.0;
    }
    let lin = LinearModel::new(&v, options).unwrap();
    let idx = |name: &str, axis: Axis| {
        lin.free_position(Coordinate::Body {
            body: v.body_index(name).unwrap(),
            axis,
        })
        .unwrap()
    };
    let mut order = vec![
        (idx("carbody", Axis::Z), 1.0),
        (idx("carbody", Axis::Pitch), -1.0),
        (idx("bogie_front", Axis::Z), 1.0),
        (idx("bogie_front", Axis::Pitch), -1.0),
        (idx("bogie_rear", Axis::Z), 1.0),
        (idx("bogie_rear", Axis::Pitch), -1.0),
    ];
    if options.contact_stiffness_n_per_m.is_some() {
        for w in ["wheelset_1", "wheelset_2", "wheelset_3", "wheelset_4"] {
            order.push((idx(w, Axis::Z), 1.0));
        }
    }
    let n = order.len();
    let pick = |m: &DMatrix<f64>| {
        DMatrix::from_fn(n, n, |r, c| {
            m[(order[r].0, order[c].0)] * order[r].1 * order[c].1
        })
    };
    (pick(&lin.m), pick(&lin.c), pick(&lin.k))
}

fn assert_close(name: &str, a: &DMatrix<f64>, b: &DMatrix<f64>) {
    let scale = b.abs().max();
    let err = (a - b).abs().max();
    println!("{name}: largest difference {err:.3e} of largest entry {scale:.3e}");
    assert!(err <= 1e-12 * scale, "{name}:\n{a}\n{b}");
}

#[test]
fn general_model_reduces_to_the_seed_equations_on_rigid_rails() {
    let (m, c, k) = reduced_general(&vertical_options());
    let p = BouncePitchParameters::from_vehicle(&coach()).unwrap();
    let s = bounce_pitch::matrices(&p, None);
    assert_close("M", &m, &s.m);
    assert_close("C", &c, &s.c);
    assert_close("K", &k, &s.k);
}

#[test]
fn general_model_reduces_to_the_seed_equations_with_contact_springs() {
    let (kc, cc) = (1.5e9, 2.0e4);
    let opts = LinearModelOptions {
        contact_stiffness_n_per_m: Some(kc),
        contact_damping_n_s_per_m: cc,
        ..vertical_options()
    };
    let (m, c, k) = reduced_general(&opts);
    let p = BouncePitchParameters::from_vehicle(&coach()).unwrap();
    // per axle: two wheels
    let s = bounce_pitch::matrices(&p, Some((2.0 * kc, 2.0 * cc)));
    assert_close("M", &m, &s.m);
    assert_close("C", &c, &s.c);
    assert_close("K", &k, &s.k);
}

#[test]
fn bounce_pitch_parameters_are_table_1() {
    let p = BouncePitchParameters::from_vehicle(&coach()).unwrap();
    assert_eq!(p.carbody_mass_kg, 42400.0);
    assert_eq!(p.carbody_pitch_inertia_kg_m2, 2.27e6);
    assert_eq!(p.bogie_pitch_inertia_kg_m2, 2806.0);
    assert_eq!(p.secondary_stiffness_n_per_m, 2.0 * 1.48e5);
    assert_eq!(p.primary_stiffness_n_per_m, 2.0 * 2.8e7);
    assert_eq!(p.half_bogie_distance_m, 8.75);
    assert!((p.half_wheelbase_m - 1.35).abs() < 1e-12);
}

#[test]
fn static_wheel_loads_are_the_weight_shares() {
    let lin = LinearModel::new(&coach(), &LinearModelOptions::default()).unwrap();
    for (l, r) in &lin.static_wheel_loads_n {
        println!("static wheel loads {l:.2} N, {r:.2} N");
        assert!((l / 68_670.0 - 1.0).abs() < 1e-9 && (r / 68_670.0 - 1.0).abs() < 1e-9);
    }
}

/// The coach with an anti-roll bar on each bogie (2.5 MN·m/rad, links at ±0.9 m), carbody
/// and bogies rolled: the bar's stiffness in rapier equals the linear model's, and the
/// carbody's roll frequency rises as its roll stiffness.
#[test]
fn anti_roll_bars_stiffen_the_roll_as_the_linear_model_says() {
    let text = std::fs::read_to_string(common::repo("urdf/coach.urdf")).unwrap();
    let bars = "<rail:anti_roll_bar name=\"arb_front\" parent=\"bogie_front\" child=\"carbody\" \
                xyz=\"0 0 0.1\" half_span=\"0.9\" roll_stiffness=\"2.5e6\"/>\n  \
                <rail:anti_roll_bar name=\"arb_rear\" parent=\"bogie_rear\" child=\"carbody\" \
                xyz=\"0 0 0.1\" half_span=\"0.9\" roll_stiffness=\"2.5e6\"/>\n</robot>";
    let with = text.replace("</robot>", bars);
    let model = VehicleModel::from_urdf_str(&with, "arb.urdf").expect("loads");
    assert_eq!(model.anti_roll_bars.len(), 2);
    let (k_fd, _, lin) = finite_differences(&model);
    let err = (&k_fd - &lin.k).abs().max();
    assert!(err < 1e-6 * lin.k.abs().max(), "K differs by {err:e}");
    // the bars' share of the carbody's roll stiffness: 2 × 2.5 MN·m/rad
    let plain = LinearModel::new(&coach(), &LinearModelOptions::default()).unwrap();
    let roll = |m: &LinearModel| {
        let i = m
            .free_position(Coordinate::Body {
                body: model.body_index("carbody").unwrap(),
                axis: Axis::Roll,
            })
            .unwrap();
        m.k[(i, i)]
    };
    let added = roll(&lin) - roll(&plain);
    assert!((added / 5.0e6 - 1.0).abs() < 1e-9, "{added}");
    let f = |m: &LinearModel| {
        m.modes()
            .expect("modes")
            .into_iter()
            .find(|md| md.label == "carbody roll")
            .map(|md| md.frequency_hz)
            .unwrap()
    };
    println!(
        "carbody roll {:.3} Hz → {:.3} Hz with the bars",
        f(&plain),
        f(&lin)
    );
    assert!(f(&lin) > 2.0 * f(&plain));
    // a bad value names the file, the element and the attribute
    let bad = with.replace(
        "roll_stiffness=\"2.5e6\"/>\n  ",
        "roll_stiffness=\"-1\"/>\n  ",
    );
    let msg = VehicleModel::from_urdf_str(&bad, "badarb.urdf")
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("badarb.urdf") && msg.contains("arb_front"),
        "{msg}"
    );
}

/// Generalised forces (force and torque about the centre of mass of each body) from all
/// elements and gravity, for the current state of the bodies.
fn generalised_forces(
    rail: &mut RailSystem,
    bodies: &mut RigidBodySet,
    h: VehicleHandle,
    model: &VehicleModel,
) -> Vec<f64> {
    rail.before_step(bodies, &rapier_rail::sim::integration_parameters(0.0))
        .unwrap();
    let veh = rail.vehicle(h).unwrap();
    let mut q = Vec::new();
    for (i, &b) in veh.bodies().iter().enumerate() {
        let rb = &bodies[b];
        let f = rb.user_force()
            + Vector::new(
                0.0,
                0.0,
                -model.bodies[i].mass_kg * rapier_rail::STANDARD_GRAVITY_M_S2,
            );
        let t = rb.user_torque();
        q.extend([f.x, f.y, f.z, t.x, t.y, t.z]);
    }
    q
}

/// The stiffness and damping matrices of `model`'s force elements in rapier by central
/// differences over the linear model's free coordinates, and the linear model.
fn finite_differences(model: &VehicleModel) -> (DMatrix<f64>, DMatrix<f64>, LinearModel) {
    let lin = LinearModel::new(model, &LinearModelOptions::default()).unwrap();
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    let mut rail = RailSystem::new(Level);
    let h = rail
        .insert_vehicle(
            model,
            VehiclePlacement::default().prescribed(),
            &mut bodies,
            &mut colliders,
        )
        .unwrap();
    let handles = rail.vehicle(h).unwrap().bodies().to_vec();
    let n = lin.n_free();
    let mut k_fd = DMatrix::zeros(n, n);
    let mut c_fd = DMatrix::zeros(n, n);
    let q0 = generalised_forces(&mut rail, &mut bodies, h, model);
    let free_rows: Vec<usize> = lin
        .free
        .iter()
        .map(|c| match *c {
            Coordinate::Body { body, axis } => 6 * body + axis.offset(),
            Coordinate::Rail { .. } => unreachable!(),
        })
        .collect();
    assert!(
        free_rows.iter().all(|&r| q0[r].abs() < 1e-6),
        "not in equilibrium: {q0:?}"
    );
    for (j, c) in lin.free.iter().enumerate() {
        let Coordinate::Body { body, axis } = *c else {
            unreachable!()
        };
        let b = &model.bodies[body];
        let rest = b.pose;
        let com = b.com_vehicle_m();
        let mut column = |eps: f64, velocity: bool| -> Vec<f64> {
            let rb = &mut bodies[handles[body]];
            let o = axis.offset();
            let mut e = Vector::ZERO;
            e[o % 3] = eps;
            if velocity {
                if o < 3 {
                    rb.set_linvel(e, false)
                } else {
                    rb.set_angvel(e, false)
                }
            } else if o < 3 {
                rb.set_position(Pose::from_parts(rest.translation + e, rest.rotation), false);
            } else {
                let r = Rotation::from_scaled_axis(e) * rest.rotation;
                rb.set_position(Pose::from_parts(com - r * b.com_local_m, r), false);
            }
            let q = generalised_forces(&mut rail, &mut bodies, h, model);
            let rb = &mut bodies[handles[body]];
            rb.set_position(rest, false);
            rb.set_linvel(Vector::ZERO, false);
            rb.set_angvel(Vector::ZERO, false);
            q
        };
        let eps = if axis.offset() < 3 { 1e-6 } else { 1e-7 };
        let (qp, qm) = (column(eps, false), column(-eps, false));
        let (vp, vm) = (column(1e-3, true), column(-1e-3, true));
        for (i, &r) in free_rows.iter().enumerate() {
            k_fd[(i, j)] = -(qp[r] - qm[r]) / (2.0 * eps);
            c_fd[(i, j)] = -(vp[r] - vm[r]) / 2e-3;
        }
    }
    (k_fd, c_fd, lin)
}

#[test]
fn stiffness_and_damping_match_finite_differences_of_the_force_elements() {
    let model = coach();
    let (k_fd, c_fd, lin) = finite_differences(&model);
    for (name, fd, an) in [("K", &k_fd, &lin.k), ("C", &c_fd, &lin.c)] {
        let scale = an.abs().max();
        let err = (fd - an).abs().max();
        // the geometric terms are small against the springs: check them on their own too
        println!("{name}: largest |finite difference − linear model| {err:.3e}, largest entry {scale:.3e}");
        assert!(err < 1e-6 * scale, "{name} differs by {err:e}");
    }
    // the geometric stiffness matters: without it the finite differences do not match
    let lin0 = LinearModel::new(
        &model,
        &LinearModelOptions {
            geometric_stiffness: false,
            ..Default::default()
        },
    )
    .unwrap();
    let err0 = (&k_fd - &lin0.k).abs().max();
    let err = (&k_fd - &lin.k).abs().max();
    println!("without geometric stiffness: {err0:.3e}; with: {err:.3e}");
    assert!(err0 > 1e3 * err.max(1.0));
}

#[test]
fn runge_kutta_response_converges_at_fourth_order() {
    let model = coach();
    let lin = LinearModel::new(&model, &LinearModelOptions::default()).unwrap();
    // a smooth input (sinusoidal rail, 10 m wavelength, 5 mm amplitude at 30 m/s), so that the
    // right-hand side is smooth on every step and the scheme shows its order
    let v = 30.0;
    let k_wave = 2.0 * std::f64::consts::PI / 10.0;
    let inputs: Vec<(usize, f64)> = model
        .wheelsets
        .iter()
        .map(|w| {
            (
                lin.input_position(Coordinate::Body {
                    body: w.body,
                    axis: Axis::Z,
                })
                .unwrap(),
                model.bodies[w.body].pose.translation.x,
            )
        })
        .collect();
    let n_in = lin.inputs.len();
    let input = |t: f64| {
        let mut u = DVector::zeros(n_in);
        let mut ud = DVector::zeros(n_in);
        for &(i, x) in &inputs {
            let phase = k_wave * (x + v * t);
            u[i] = 0.005 * phase.sin();
            ud[i] = 0.005 * k_wave * v * phase.cos();
        }
        (u, ud)
    };
    let carbody = lin
        .free_position(Coordinate::Body {
            body: model.body_index("bogie_front").unwrap(),
            axis: Axis::Z,
        })
        .unwrap();
    let run = |dt: f64| {
        let mut last = 0.0;
        lin.simulate(dt, (1.0 / dt).round() as usize, input, |_, q, _, _, _| {
            last = q[carbody]
        });
        last
    };
    let (a, b, c) = (run(2e-3), run(1e-3), run(5e-4));
    let ratio = (a - b).abs() / (b - c).abs();
    println!(
        "bogie bounce at 1 s: {a:.9e}, {b:.9e}, {c:.9e}; error ratio {ratio:.2} (16 for 4th order)"
    );
    assert!(ratio > 10.0 && ratio < 24.0, "ratio {ratio}");
}
