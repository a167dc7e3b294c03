//! Running stability of the linear model: a wheelset sprung to a moving frame against its
//! 2-dof equations written out and solved here, Klingel's kinematic oscillation of a free
//! conical wheelset, and the coach's hunting speed.

mod common;

use common::{coach, repo};
use nalgebra::{Complex, DMatrix};
use rapier_rail::analytical::running::{klingel_frequency_hz, WheelRailLinearisation};
use rapier_rail::analytical::stability::{self, SpeedScan};
use rapier_rail::analytical::{Axis, Coordinate, LinearModel, LinearModelOptions, Running};
use rapier_rail::contact::quasi_static::WheelsetOnRails;
use rapier_rail::contact::{ContactMaterial, ContactModel};
use rapier_rail::vehicle::VehicleModel;

/// The test wheelset's contact, given as plain numbers (not from profiles).
fn given_contact() -> WheelRailLinearisation {
    WheelRailLinearisation {
        conicity: 0.15,
        contact_half_distance_m: 0.75,
        rolling_radius_m: 0.43,
        f11_n: 9.0e6,
        f22_n: 8.0e6,
        gravitational_stiffness_n_per_m: 2.0e5,
        wheel_load_n: 45e3,
        contact_angle_rad: 0.03,
        semi_axes_m: (6e-3, 5e-3),
    }
}

/// Eigenvalues of the wheelset on its frame, written out (urdf/wheelset_on_frame.urdf: lateral
/// 2 × 2.0e6 N/m, yaw 2 × 1.0e6 × 0.8² N·m/rad, m 1850 kg, I 717 kg·m²):
///
/// m ÿ + (2 f22 / V) ẏ + (k_y + k_g) y − 2 f22 ψ = 0
/// I ψ̈ + (2 f11 e² / V) ψ̇ + k_ψ ψ + (2 f11 e λ / r₀) y = 0
fn two_dof_eigenvalues(c: &WheelRailLinearisation, v: f64) -> Vec<Complex<f64>> {
    let (m, i) = (1850.0, 717.0);
    let (ky, kpsi) = (2.0 * 2.0e6, 2.0 * 1.0e6 * 0.8 * 0.8);
    let (f11, f22, e, lam, r0) = (
        c.f11_n,
        c.f22_n,
        c.contact_half_distance_m,
        c.conicity,
        c.rolling_radius_m,
    );
    // state (y, ψ, ẏ, ψ̇)
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            0.0,
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0,
            -(ky + c.gravitational_stiffness_n_per_m) / m,
            2.0 * f22 / m,
            -2.0 * f22 / (v * m),
            0.0,
            -2.0 * f11 * e * lam / (r0 * i),
            -kpsi / i,
            0.0,
            -2.0 * f11 * e * e / (v * i),
        ],
    );
    a.complex_eigenvalues().iter().copied().collect()
}

fn wheelset_on_frame() -> (VehicleModel, LinearModelOptions) {
    let v = VehicleModel::from_urdf_file(repo("urdf/wheelset_on_frame.urdf")).expect("loads");
    let frame = v.body_index("frame").expect("frame");
    let opts = LinearModelOptions {
        held_bodies: vec![frame],
        ..Default::default()
    };
    (v, opts)
}

#[test]
fn a_wheelset_sprung_to_a_moving_frame_has_the_eigenvalues_of_its_two_dof_equations() {
    let (vehicle, base) = wheelset_on_frame();
    let contact = given_contact();
    for v in [5.0, 20.0, 60.0, 120.0] {
        let opts = LinearModelOptions {
            running: Some(Running {
                speed_m_s: v,
                wheelsets: vec![contact.clone()],
            }),
            ..base.clone()
        };
        let model = LinearModel::new(&vehicle, &opts).expect("model");
        // only the wheelset's lateral and yaw coordinates are free
        let ws = vehicle.body_index("wheelset").unwrap();
        assert_eq!(model.n_free(), 2);
        for axis in [Axis::Y, Axis::Yaw] {
            assert!(model
                .free_position(Coordinate::Body { body: ws, axis })
                .is_some());
        }
        let expected = two_dof_eigenvalues(&contact, v);
        let modes = model.modes().expect("modes");
        let scale = expected.iter().map(|l| l.norm()).fold(0.0, f64::max);
        for m in modes.iter().filter(|m| m.damped_frequency_hz > 0.0) {
            let ours = Complex::new(m.eigenvalue_re, m.eigenvalue_im);
            let nearest = expected
                .iter()
                .map(|l| (l - ours).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(
                nearest < 1e-8 * scale,
                "V {v}: {ours} not among {expected:?}"
            );
        }
        // every oscillating pair of the closed form is found
        let pairs = expected.iter().filter(|l| l.im > 1e-9 * scale).count();
        let found = modes.iter().filter(|m| m.damped_frequency_hz > 0.0).count();
        assert_eq!(pairs, found, "V {v}: {modes:?}");
    }
}

#[test]
fn the_wheelsets_critical_speed_is_where_its_two_dof_equations_lose_stability() {
    let (vehicle, base) = wheelset_on_frame();
    let contact = given_contact();
    // the closed form's critical speed, by bisection on its largest real part
    let max_re = |v: f64| {
        two_dof_eigenvalues(&contact, v)
            .iter()
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let (mut lo, mut hi) = (1.0, 300.0);
    assert!(max_re(lo) < 0.0 && max_re(hi) > 0.0, "no crossing in range");
    while hi - lo > 1e-4 {
        let mid = 0.5 * (lo + hi);
        if max_re(mid) > 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    let closed = 0.5 * (lo + hi);
    let ours = stability::linear_critical_speed(&vehicle, &base, &[contact], &SpeedScan::default())
        .expect("scan");
    let vc = ours.critical_speed_m_s.expect("a critical speed");
    assert!(
        (vc - closed).abs() < 0.1 / 3.6,
        "critical speed {:.3} km/h, closed form {:.3} km/h",
        vc * 3.6,
        closed * 3.6
    );
    let label = ours.label.expect("label");
    assert!(stability::is_hunting(&label), "{label}");
    eprintln!(
        "wheelset on frame: critical speed {:.1} km/h (closed form {:.2}), {:.2} Hz, {label}",
        vc * 3.6,
        closed * 3.6,
        ours.frequency_hz.unwrap_or(f64::NAN)
    );
}

#[test]
fn a_free_conical_wheelset_hunts_at_klingels_frequency_and_is_never_stable() {
    let vehicle =
        VehicleModel::from_urdf_file(repo("urdf/free_wheelset_cone_1in20.urdf")).expect("loads");
    let wheel = rapier_rail::profile::WheelProfile::load("CONE1:20").expect("cone");
    let rail = rapier_rail::profile::RailProfile::e60e1().inclined_by((1.0f64 / 20.0).atan());
    let pair = WheelsetOnRails::new(
        &wheel,
        0.43,
        1.360,
        &rail,
        rapier_rail::STANDARD_GAUGE_M,
        ContactModel::new(ContactMaterial::default()),
    )
    .expect("pair");
    let load = 0.5 * 1850.0 * rapier_rail::STANDARD_GRAVITY_M_S2;
    let lin = WheelRailLinearisation::from_pair(&pair, load, &Default::default()).expect("lin");
    // the cone's 1:20 plus what the wheelset's roll on the rounded rail heads adds (EN 15302
    // with roll: 5 %)
    assert!((lin.conicity / 0.05 - 1.0).abs() < 0.06, "{lin:?}");
    let (mut deviation, mut zeta) = (Vec::new(), Vec::new());
    for v in [2.5, 5.0, 10.0] {
        let modes = stability::modes_at(
            &vehicle,
            &LinearModelOptions::default(),
            std::slice::from_ref(&lin),
            v,
        )
        .expect("modes");
        let hunting = modes.first().expect("an oscillating mode");
        assert!(stability::is_hunting(&hunting.label), "{hunting:?}");
        assert!(hunting.damping_ratio < 0.0, "{hunting:?}");
        let klingel = klingel_frequency_hz(v, &lin);
        deviation.push(hunting.damped_frequency_hz / klingel - 1.0);
        zeta.push(hunting.damping_ratio);
    }
    eprintln!("free wheelset at 2.5, 5, 10 m/s: frequency / Klingel − 1 {deviation:?}, ζ {zeta:?}");
    // the kinematic limit, approached as the inertia forces (∝ V², against the creep forces)
    // vanish: the frequency's deviation from Klingel's shrinks at least as fast (within 0.1 %
    // at 2.5 m/s); the damping stays negative at every speed, its magnitude shrinking too
    assert!(deviation[0].abs() < 1e-3, "{deviation:?}");
    for k in 1..3 {
        assert!(zeta[k] / zeta[k - 1] > 4.0, "ζ {zeta:?}");
        assert!(deviation[k] / deviation[k - 1] > 4.0, "{deviation:?}");
    }
}

#[test]
fn the_coach_hunts_above_its_service_speed_with_a_running_gear_mode() {
    let vehicle = coach();
    let pair = WheelsetOnRails::standard(0.43, ContactModel::new(ContactMaterial::default()))
        .expect("pair");
    let model = LinearModel::new(&vehicle, &LinearModelOptions::default()).expect("model");
    let loads: Vec<f64> = model
        .static_wheel_loads_n
        .iter()
        .map(|(l, r)| 0.5 * (l + r))
        .collect();
    let lin = WheelRailLinearisation::from_pair(&pair, loads[0], &Default::default())
        .expect("linearises");
    let c = stability::linear_critical_speed(
        &vehicle,
        &LinearModelOptions::default(),
        &[lin],
        &SpeedScan::default(),
    )
    .expect("scan");
    let vc = c
        .critical_speed_m_s
        .expect("a critical speed below 600 km/h")
        * 3.6;
    eprintln!(
        "coach: linear critical speed {vc:.1} km/h, {:.2} Hz, {:?}",
        c.frequency_hz.unwrap_or(f64::NAN),
        c.label
    );
    // stable at low speed, every oscillating mode damped
    assert!(c.curve[0].modes.iter().all(|m| m.damping_ratio > 0.0));
    assert!(vc > 100.0, "{vc}");
}

#[cfg(feature = "cli")]
#[test]
fn the_coachs_nonlinear_critical_speed_lies_below_its_linear_one() {
    use rapier_rail::app::stability::{nonlinear_critical_speed, NonlinearOptions};
    let vehicle = coach();
    let pair = WheelsetOnRails::standard(0.43, ContactModel::new(ContactMaterial::default()))
        .expect("pair");
    let lin = rapier_rail::analytical::running::linearise_vehicle(
        &vehicle,
        &pair.rails[0],
        rapier_rail::STANDARD_GAUGE_M,
        &pair.model,
        &Default::default(),
    )
    .expect("linearises");
    let linear = stability::linear_critical_speed(
        &vehicle,
        &LinearModelOptions::default(),
        &lin,
        &SpeedScan::default(),
    )
    .expect("scan")
    .critical_speed_m_s
    .expect("linear critical speed");
    let nonlinear =
        nonlinear_critical_speed(&repo("urdf/coach.urdf"), &NonlinearOptions::default())
            .expect("runs");
    let vn = nonlinear.critical_speed_m_s.expect("hunts below 600 km/h");
    eprintln!(
        "coach: linear {:.1} km/h, nonlinear {:.1} km/h; runs {:?}",
        linear * 3.6,
        vn * 3.6,
        nonlinear
            .runs
            .iter()
            .map(|r| (r.speed_m_s * 3.6, r.stable, r.final_amplitude_m))
            .collect::<Vec<_>>()
    );
    // the large disturbance finds the limit cycle below the linear model's bifurcation, of
    // the same order
    assert!(vn < linear && vn > 0.4 * linear, "{vn} vs {linear}");
    // above it, a limit cycle (an amplitude held, not decaying); below, the motion dies out
    let above = nonlinear.runs.iter().filter(|r| r.speed_m_s > vn);
    for r in above {
        assert!(!r.stable && r.final_amplitude_m > 5e-4, "{r:?}");
    }
    for r in nonlinear.runs.iter().filter(|r| r.speed_m_s < vn) {
        assert!(r.stable, "{r:?}");
    }
}

/// The wheelset on its frame with a Maxwell damper laterally in each guide (c 5·10⁴ N·s/m
/// behind k_s 3·10⁶ N/m), its running contact switched off (λ = f11 = f22 = k_g = 0): the
/// lateral motion alone, m ÿ + k_y y + k_s (y − u) = 0 with c u̇ = k_s (y − u).
#[test]
fn a_series_damper_adds_its_stroke_to_the_linear_model_as_the_closed_form_cubic_says() {
    let text = std::fs::read_to_string(repo("urdf/wheelset_on_frame.urdf")).unwrap();
    let text = text.replace(
        "ky=\"2.0e6\"",
        "ky=\"2.0e6\" cy=\"5.0e4\" kseries_y=\"3.0e6\"",
    );
    let vehicle = VehicleModel::from_urdf_str(&text, "maxwell.urdf").expect("loads");
    let frame = vehicle.body_index("frame").unwrap();
    let off = WheelRailLinearisation {
        conicity: 0.0,
        f11_n: 0.0,
        f22_n: 0.0,
        gravitational_stiffness_n_per_m: 0.0,
        ..given_contact()
    };
    let opts = LinearModelOptions {
        held_bodies: vec![frame],
        running: Some(Running {
            speed_m_s: 30.0,
            wheelsets: vec![off],
        }),
        ..Default::default()
    };
    let model = LinearModel::new(&vehicle, &opts).expect("model");
    assert_eq!(model.series.len(), 2);
    // the two guides act as one branch of 2 k_s behind 2 c
    let (m, ky, ks, c) = (1850.0, 4.0e6, 6.0e6, 1.0e5);
    // m c s³ + m k_s s² + (k_y + k_s) c s + k_y k_s = 0, by its companion matrix
    let (a2, a1, a0) = (ks / c, (ky + ks) / m, ky * ks / (m * c));
    let companion = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -a0, -a1, -a2]);
    let roots: Vec<Complex<f64>> = companion.complex_eigenvalues().iter().copied().collect();
    let pair = roots
        .iter()
        .find(|r| r.im > 0.0)
        .expect("an oscillating pair");
    let modes = model.modes().expect("modes");
    let lateral = modes
        .iter()
        .find(|md| md.label.contains("lateral") && md.damped_frequency_hz > 0.0)
        .expect("lateral mode");
    let ours = Complex::new(lateral.eigenvalue_re, lateral.eigenvalue_im);
    assert!(
        (ours - pair).norm() < 1e-8 * pair.norm(),
        "{ours} vs {pair}"
    );
    // the real root: the damper's stroke relaxing
    let real = roots.iter().find(|r| r.im.abs() < 1e-9).unwrap();
    assert!(
        modes
            .iter()
            .any(|md| (md.eigenvalue_re - real.re).abs() < 1e-8 * real.norm()),
        "{real} not in {modes:?}"
    );
    // kseries needs its linear damper
    let bad = text.replace("cy=\"5.0e4\" ", "");
    let e = VehicleModel::from_urdf_str(&bad, "nodamper.urdf").unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("nodamper.urdf") && msg.contains("kseries_y"),
        "{msg}"
    );
}

/// Linear critical speed of a vehicle on 60E1 1:40 (each wheelset linearised at its static
/// load).
fn linear_critical_kmh(vehicle: &VehicleModel) -> f64 {
    let pair = WheelsetOnRails::standard(0.46, ContactModel::new(ContactMaterial::default()))
        .expect("pair");
    let lin = rapier_rail::analytical::running::linearise_vehicle(
        vehicle,
        &pair.rails[0],
        rapier_rail::STANDARD_GAUGE_M,
        &pair.model,
        &Default::default(),
    )
    .expect("linearises");
    stability::linear_critical_speed(
        vehicle,
        &LinearModelOptions::default(),
        &lin,
        &SpeedScan::default(),
    )
    .expect("scan")
    .critical_speed_m_s
    .expect("a critical speed")
        * 3.6
}

/// The coach's linear critical speed scanned at given conicities, 0.05 … 0.4: every scan
/// finishes (at 0.1 and 0.2 the QR iteration had stalled at one speed of the scan on the
/// matrix and on all its similar forms at a deflation tolerance of ε, and `critical-speed
/// --conicity 0.2` failed), and where the bogies hunt within the scan their critical speed
/// falls as the conicity grows — by about 1/√λ (Wickens' kinematic limit), here 1.3–1.45 per
/// doubling.
#[test]
fn the_coachs_critical_speed_scans_at_every_conicity_and_falls_as_it_grows() {
    let vehicle = coach();
    let pair = WheelsetOnRails::standard(0.43, ContactModel::new(ContactMaterial::default()))
        .expect("pair");
    let mut speeds = Vec::new();
    for conicity in [0.05, 0.1, 0.15, 0.2, 0.3, 0.4] {
        let options = rapier_rail::analytical::running::LinearisationOptions {
            conicity: Some(conicity),
            ..Default::default()
        };
        let lin = rapier_rail::analytical::running::linearise_vehicle(
            &vehicle,
            &pair.rails[0],
            rapier_rail::STANDARD_GAUGE_M,
            &pair.model,
            &options,
        )
        .expect("linearises");
        let c = stability::linear_critical_speed(
            &vehicle,
            &LinearModelOptions::default(),
            &lin,
            &SpeedScan::default(),
        )
        .unwrap_or_else(|e| panic!("conicity {conicity}: {e}"));
        eprintln!("conicity {conicity}: {:?} m/s", c.critical_speed_m_s);
        if let Some(v) = c.critical_speed_m_s {
            speeds.push((conicity, v));
        }
    }
    assert!(speeds.len() >= 4, "{speeds:?}");
    for w in speeds.windows(2) {
        assert!(w[1].1 < w[0].1, "{speeds:?}");
    }
    for (c, v) in &speeds {
        if let Some((_, v2)) = speeds.iter().find(|(c2, _)| (c2 / c - 2.0).abs() < 1e-9) {
            let r = v / v2;
            assert!((1.25..1.5).contains(&r), "λ {c} → {}: ratio {r}", 2.0 * c);
        }
    }
}

#[cfg(feature = "cli")]
#[test]
fn the_benchmark_coachs_yaw_dampers_raise_its_critical_speed_and_it_hunts_below_it_nonlinearly() {
    use rapier_rail::app::stability::{nonlinear_critical_speed, NonlinearOptions};
    let path = repo("urdf/mbench_coach.urdf");
    let vehicle = VehicleModel::from_urdf_file(&path).expect("loads");
    assert_eq!(vehicle.anti_roll_bars.len(), 2);
    let yaw: Vec<usize> = (0..vehicle.suspensions.len())
        .filter(|&i| vehicle.suspensions[i].name.starts_with("yaw_damper"))
        .collect();
    assert_eq!(yaw.len(), 4);
    assert!(yaw
        .iter()
        .all(|&i| vehicle.suspensions[i].series_dampers[0].is_some()));
    // statics: the weight shared equally by the eight wheels
    let model = LinearModel::new(&vehicle, &LinearModelOptions::default()).expect("model");
    let weight = vehicle.total_mass_kg() * rapier_rail::STANDARD_GRAVITY_M_S2;
    for (l, r) in &model.static_wheel_loads_n {
        assert!((l / (weight / 8.0) - 1.0).abs() < 1e-9 && (r - l).abs() < 1e-6);
    }
    let with = linear_critical_kmh(&vehicle);
    let mut without = vehicle.clone();
    let mut k = 0;
    without.suspensions.retain(|_| {
        k += 1;
        !yaw.contains(&(k - 1))
    });
    let bare = linear_critical_kmh(&without);
    let nonlinear = nonlinear_critical_speed(&path, &NonlinearOptions::default())
        .expect("runs")
        .critical_speed_m_s
        .expect("hunts below 600 km/h")
        * 3.6;
    eprintln!(
        "benchmark coach: linear {with:.1} km/h ({bare:.1} without yaw dampers), nonlinear {nonlinear:.1} km/h"
    );
    assert!(with > 1.5 * bare, "{with} vs {bare}");
    assert!(
        nonlinear < with && nonlinear > 0.4 * with,
        "{nonlinear} vs {with}"
    );
}
