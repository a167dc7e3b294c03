//! One patch per interpenetration zone against an independent solution: the boundary-element
//! normal contact on elastic half-spaces of the same undeformed gap (the real profiles), at the
//! same rigid interpenetration of wheel and rail. Where the gap is Hertzian the zone patch, the
//! Hertz point and the half-space solution agree; where it is not (S1002 on 60E1, a contact
//! band flat across; S1002 on rails inclined 1:20, nearly conformal) the zone patch follows
//! the half-space solution and the Hertz point does not.

use rapier_rail::contact::normal::half_space::half_space_law;
use rapier_rail::contact::quasi_static::WheelsetOnRails;
use rapier_rail::contact::{ContactModel, PatchModel, Side, WheelsetPose};
use rapier_rail::profile::{RailProfile, WheelProfile};

/// Normal force of the left wheel by point Hertz, by zone patches and on half-spaces (elements
/// of 0.2 mm) at the pose where point Hertz carries `load` on each wheel.
fn three_ways(wheel: &WheelProfile, inclination: f64, y_m: f64, load: f64) -> (f64, f64, f64) {
    let rail = RailProfile::e60e1().inclined_by((1.0 / inclination).atan());
    let mut model = ContactModel::default();
    let point =
        WheelsetOnRails::new(wheel, 0.43, 1.360, &rail, 1.435, model.clone()).expect("valid pair");
    let c = point
        .loaded_contact(y_m, 0.0, load, 27.8)
        .expect("equilibrium");
    let pose = WheelsetPose::from_shift(y_m, c.z_m, c.roll_rad, 0.0);
    model = model.with_patches(PatchModel::Zones);
    let zones =
        WheelsetOnRails::new(wheel, 0.43, 1.360, &rail, 1.435, model.clone()).expect("valid pair");
    let sum = |ps: &[rapier_rail::contact::Patch]| ps.iter().map(|p| p.normal_force_n).sum();
    let n_point: f64 = sum(&c.patches[0]);
    let n_zone: f64 = sum(&zones.patches(&pose, 27.8)[0]);
    // the half-space solution of the whole cross-section at the rigid interpenetration, in the
    // tangent plane of the deepest point
    let deepest = c.patches[0]
        .iter()
        .min_by(|a, b| a.point.gap_m.total_cmp(&b.point.gap_m))
        .map(|p| p.point)
        .expect("a patch");
    let law = half_space_law(
        &point.wheel(Side::Left),
        &point.rail(Side::Left),
        &pose,
        &deepest,
        model.e_star_pa(),
        2e-4,
        -deepest.gap_m,
    )
    .expect("half-space solution");
    (n_point, n_zone, law.normal_force_n)
}

#[test]
fn zone_patches_follow_the_half_space_solution_where_hertz_points_do_not() {
    let load = 68_670.0;
    // a 1:40 cone on the 60E1 crown: a Hertzian gap, all three agree
    for y in [0.0, 2e-3] {
        let (p, z, hs) = three_ways(&WheelProfile::conical(0.025), 40.0, y, load);
        println!(
            "cone 1:40 on 60E1 1:40, y = {:.0} mm: point Hertz {:.0} N, zone {:.0} N, half-space {:.0} N",
            y * 1e3,
            p,
            z,
            hs
        );
        assert!((z / p - 1.0).abs() < 1e-3, "zone {z} vs point {p}");
        assert!((z / hs - 1.0).abs() < 0.01, "zone {z} vs half-space {hs}");
    }
    // S1002 on 60E1 1:40, centred: the tread gap is flat across (B ≈ 0.3 1/m, far from a
    // parabola over the 20 mm band), and S1002 on 60E1 1:20 at 5 mm, where tread and flange
    // root make one nearly conformal zone. The equivalent ellipse of a flat zone overstates
    // the force by about 5 % (the flat tread's gap has a second minimum a hair's breadth above
    // a saddle there; split into two parts it came within 0.5 %, but a zone is one patch until
    // its minima stand clear of each other, so that its force stays continuous in time)
    let mut results = Vec::new();
    for (inclination, y, zone_tol, point_off) in [(40.0, 0.0, 0.06, 0.05), (20.0, 5e-3, 0.06, 0.15)]
    {
        let (p, z, hs) = three_ways(&WheelProfile::s1002(), inclination, y, load);
        println!(
            "S1002 on 60E1 1:{inclination}, y = {:.0} mm: point Hertz {:.0} N ({:+.1} %), zone {:.0} N ({:+.1} %), half-space {:.0} N",
            y * 1e3,
            p,
            100.0 * (p / hs - 1.0),
            z,
            100.0 * (z / hs - 1.0),
            hs
        );
        results.push((z, p, hs, zone_tol, point_off));
    }
    for (z, p, hs, zone_tol, point_off) in results {
        assert!(
            (z / hs - 1.0).abs() < zone_tol,
            "zone {z} vs half-space {hs}"
        );
        assert!(
            (p / hs - 1.0).abs() > point_off,
            "point {p} vs half-space {hs}"
        );
    }
}

#[test]
fn zone_patches_carry_the_load_through_the_tread_to_flange_transition() {
    // S1002 on 60E1 1:40 under 68.7 kN: between 6.26 and 6.36 mm of lateral shift the point of
    // one Hertz point per minimum jumps from the flange root to the flange face and the
    // force-controlled contact has no equilibrium (README, known limits). The zone through the
    // flange root is one patch whose contact angle turns continuously
    let rail = RailProfile::e60e1().inclined_by((1.0f64 / 40.0).atan());
    let mut model = ContactModel::default();
    let points = WheelsetOnRails::new(
        &WheelProfile::s1002(),
        0.43,
        1.360,
        &rail,
        1.435,
        model.clone(),
    )
    .expect("valid pair");
    model = model.with_patches(PatchModel::Zones);
    let zones = WheelsetOnRails::new(&WheelProfile::s1002(), 0.43, 1.360, &rail, 1.435, model)
        .expect("valid pair");
    let mut angles = Vec::new();
    let mut point_failures = 0;
    for k in 0..=13 {
        let y = 6.20e-3 + k as f64 * 2e-5;
        point_failures += usize::from(points.loaded_contact(y, 0.0, 68_670.0, 27.8).is_err());
        let c = zones
            .loaded_contact(y, 0.0, 68_670.0, 27.8)
            .unwrap_or_else(|e| panic!("zone patches at y = {y}: {e}"));
        let main = c.patches[0]
            .iter()
            .max_by(|a, b| a.normal_force_n.total_cmp(&b.normal_force_n))
            .expect("a patch");
        angles.push(main.point.contact_angle_rad.to_degrees());
    }
    println!(
        "S1002 on 60E1 1:40, 6.20–6.46 mm: zone patch contact angle {:?}°; the point search found no equilibrium at {point_failures} of 14 shifts",
        angles.iter().map(|a| (a * 10.0).round() / 10.0).collect::<Vec<_>>()
    );
    assert!(angles[0] < 40.0 && angles[angles.len() - 1] > 65.0);
    for w in angles.windows(2) {
        assert!(w[1] >= w[0] - 0.5 && w[1] - w[0] < 8.0, "{w:?}");
    }
}

/// Normal force of the left wheel's patches (zone patches) at `pose`, searched by `tracker`.
fn tracked_normal_force(
    tracker: &mut rapier_rail::contact::geometry::ContactTracker,
    model: &ContactModel,
    rail: &RailProfile,
    pose: &WheelsetPose,
) -> f64 {
    use rapier_rail::contact::geometry::{PlacedRail, Wheel};
    use rapier_rail::contact::WheelsetMotion;
    let wheel_p = WheelProfile::s1002();
    let wheel = Wheel {
        profile: &wheel_p,
        side: Side::Left,
        datum_m: 0.75,
        radius_m: 0.43,
    };
    let placed = PlacedRail::at_gauge(rail, Side::Left, 1.435).expect("gauge point");
    let motion = WheelsetMotion {
        velocity_m_s: rapier3d_f64::math::Vector::new(27.8, 0.0, 0.0),
        angular_velocity_rad_s: rapier3d_f64::math::Vector::new(0.0, 64.6, 0.0),
    };
    tracker
        .contact_points(&wheel, &placed, pose, model.search())
        .iter()
        .map(|p| model.patch(p, pose.centre_m, &motion, 27.8).normal_force_n)
        .sum()
}

#[test]
fn zone_nodes_carried_over_a_drift_give_the_fresh_search_force() {
    // the time loop's drift across the rail (irregular or flexible track): the tracker carries
    // the zone's quadrature nodes (the rail to second order under each) instead of searching
    // the zone again; a fresh tracker searches it from a scan (the option, off by default:
    // its steps at each new search cost the time loop its second order)
    let rail = RailProfile::e60e1().inclined_by((1.0f64 / 40.0).atan());
    let model = ContactModel::default().with_search(rapier_rail::contact::SearchOptions {
        zone_drift_m: rapier_rail::contact::geometry::zone::ZONE_DRIFT_M,
        ..rapier_rail::contact::SearchOptions::zones()
    });
    // tread (two minima in one zone), tread yawed, flange root, and the rail inclined 1:20
    // (nearly conformal)
    let rail20 = RailProfile::e60e1().inclined_by((1.0f64 / 20.0).atan());
    // each at the height and roll where it carries 68.7 kN per wheel
    let laid = |rail: &RailProfile, y: f64| {
        let pair = WheelsetOnRails::new(
            &WheelProfile::s1002(),
            0.43,
            1.360,
            rail,
            1.435,
            model.clone(),
        )
        .expect("valid pair");
        let c = pair
            .loaded_contact(y, 0.0, 68_670.0, 27.8)
            .expect("equilibrium");
        (c.z_m, c.roll_rad)
    };
    let mut cases = Vec::new();
    for (rail, y0, yaw) in [
        (&rail, 1e-3, 0.0),
        (&rail, 1e-3, 5e-3),
        (&rail, 6.3e-3, 0.0),
        (&rail20, 0.0, 0.0),
    ] {
        let (z, roll) = laid(rail, y0);
        cases.push((rail, y0, z, roll, yaw));
    }
    for (rail, y0, z, roll, yaw) in cases {
        let mut carried = rapier_rail::contact::geometry::ContactTracker::default();
        let pose0 = WheelsetPose::from_shift(y0, z, roll, yaw);
        tracked_normal_force(&mut carried, &model, rail, &pose0);
        let mut worst = 0.0f64;
        for k in 1..=12 {
            // 12 µm across and 1.2e-6 rad of roll, in steps of 1 µm
            let pose =
                WheelsetPose::from_shift(y0 + 1e-6 * k as f64, z, roll + 1e-7 * k as f64, yaw);
            let n_carried = tracked_normal_force(&mut carried, &model, rail, &pose);
            let mut fresh = rapier_rail::contact::geometry::ContactTracker::default();
            let n_fresh = tracked_normal_force(&mut fresh, &model, rail, &pose);
            assert!(n_fresh > 1e3, "{n_fresh}");
            worst = worst.max((n_carried / n_fresh - 1.0).abs());
        }
        let drifted = carried.zones.drifted;
        println!("y {y0} yaw {yaw}: {drifted} of 12 carried, largest difference {worst:.2e}");
        // on the flange the load changes by 1 % a micrometre: its zone is searched again
        if y0 < 5e-3 {
            assert!(drifted >= 6, "the drift reuse was not taken: {drifted}");
        }
        // the carried nodes integrate the change of the gap with the old quadrature, a fresh
        // search with the new: they differ by the 8-point rule's error on a gap whose
        // curvature jumps where the profiles' arcs meet (1e-5 of the force per µm of drift)
        assert!(worst < 1e-4, "{worst:e}");
    }
}
