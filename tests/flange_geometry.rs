//! The yawed contact geometry against an independent brute-force 3-D minimisation, for the
//! Manchester benchmark profiles (S1002 on UIC60 inclined 1:40) in `../shared/reference`
//! (each test skips, saying so, when that folder is absent: a fresh clone).
//!
//! The brute force knows nothing of the search's slices, ranges or fixed-point iterations: for
//! every point (x, y) of a fine grid in the track frame it finds the wheel's lowest surface
//! point above it by bisection on the vertical line (the surface of revolution
//! ρ = r(u) about the axle), subtracts the extruded rail's height there and minimises this
//! vertical distance over the grid, zooming in three times.

mod common;

use rapier_rail::contact::geometry::{self, PlacedRail, SearchOptions, Side, Wheel, WheelsetPose};
use rapier_rail::contact::quasi_static::{EquilibriumError, WheelsetOnRails};
use rapier_rail::contact::{ContactModel, PatchModel};
use rapier_rail::profile::{RailProfile, WheelProfile};

use common::shared;

/// The benchmark pair, or `None` (skipped) without `../shared`.
fn mbench(model: ContactModel) -> Option<WheelsetOnRails> {
    let w = shared("profiles/S1002_MBench_v3.prw")?;
    let r = shared("profiles/UIC60_MBench_v3_canted_1in40.prr")?;
    let wheel = WheelProfile::load(w.to_str()?).expect("benchmark wheel loads");
    let rail = RailProfile::load(r.to_str()?).expect("benchmark rail loads");
    Some(WheelsetOnRails::new(&wheel, 0.46, 1.360, &rail, 1.435, model).expect("pair builds"))
}

/// Height of the wheel's lowest surface point above (x, y) \[m\], by bisection on the vertical
/// line; `None` where the line misses the profile's axial extent.
fn wheel_bottom(wheel: &Wheel, pose: &WheelsetPose, x: f64, y: f64) -> Option<f64> {
    let sg = wheel.side.sign();
    let (c, a) = (pose.centre_m, pose.axle);
    let f = |z: f64| -> Option<f64> {
        let (qx, qy, qz) = (x - c.x, y - c.y, z - c.z);
        let u = qx * a.x + qy * a.y + qz * a.z;
        let rho = (qx * qx + qy * qy + qz * qz - u * u).max(0.0).sqrt();
        let s = sg * u - wheel.datum_m;
        let curve = &wheel.profile.curve;
        (s >= curve.y_min() && s <= curve.y_max()).then(|| rho - (wheel.radius_m + curve.z(s)))
    };
    // outside the wheel 0.65 m below the axle, inside 0.25 m below it
    let (mut lo, mut hi) = (c.z - 0.65, c.z - 0.25);
    if f(lo)? <= 0.0 || f(hi)? >= 0.0 {
        return None;
    }
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if f(mid)? > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The brute-force minimum of the vertical distance in the window `y0 ± half_width`:
/// (x, y, gap, contact angle, on the window's edge).
fn brute_force(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    y0: f64,
    half_width: f64,
) -> (f64, f64, f64, f64, bool) {
    let gap = |x: f64, y: f64| {
        let z = wheel_bottom(wheel, pose, x, y)?;
        let (rz, _) = rail.z_dz(rail.y_rail(y));
        Some(z - (rz + rail.height_m))
    };
    let mut best = (0.0, y0, f64::INFINITY);
    let (mut cx, mut cy, mut hx, mut hy) = (0.0, y0, 0.04, half_width);
    let (mut nx, mut ny) = (80usize, 160usize);
    for _ in 0..4 {
        for i in 0..=nx {
            let x = cx - hx + 2.0 * hx * i as f64 / nx as f64;
            for j in 0..=ny {
                let y = cy - hy + 2.0 * hy * j as f64 / ny as f64;
                if let Some(g) = gap(x, y) {
                    if g < best.2 {
                        best = (x, y, g);
                    }
                }
            }
        }
        (cx, cy) = (best.0, best.1);
        hx = 6.0 * hx / nx as f64;
        hy = 6.0 * hy / ny as f64;
        (nx, ny) = (30, 30);
    }
    let edge = (best.1 - y0).abs() > half_width - 1e-4;
    let (_, dz) = rail.z_dz(rail.y_rail(best.1));
    (best.0, best.1, best.2, dz.atan(), edge)
}

/// Every (shift, yaw) of the benchmark sweep: shifts 0 … 10 mm to the right, yaw 0 and growing
/// 2.4 mrad per mm (to 24 mrad), and 25 mrad at 10 mm.
fn cases() -> Vec<(f64, f64)> {
    let mut v = Vec::new();
    for i in 0..=20 {
        let y = -0.0005 * i as f64;
        v.push((y, 0.0));
        v.push((y, 2.4 * y));
    }
    v.push((-0.010, -0.025));
    v
}

#[test]
fn yawed_contact_points_match_a_brute_force_3d_minimisation() {
    let Some(pair) = mbench(ContactModel::default()) else {
        return;
    };
    let loose = SearchOptions {
        max_gap_m: f64::INFINITY,
        ..SearchOptions::default()
    };
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    let mut failures = Vec::new();
    for (y, yaw) in cases() {
        let rigid = pair.rigid_contact(y, yaw).unwrap_or_else(|e| {
            panic!("rigid contact at shift {y} m, yaw {yaw} rad: {e}");
        });
        let pose = WheelsetPose::from_shift(y, rigid.z_m, rigid.roll_rad, yaw);
        for side in Side::BOTH {
            let (wheel, rail) = (pair.wheel(side), pair.rail(side));
            let points = geometry::contact_points(&wheel, &rail, &pose, &loose);
            for p in points.iter().filter(|p| p.gap_m < 1e-3) {
                let (bx, by, bg, angle, edge) =
                    brute_force(&wheel, &rail, &pose, p.wheel_point_m.y, 2.5e-3);
                let (dx, dy, da) = (
                    (bx - p.x_track_m).abs(),
                    (by - p.wheel_point_m.y).abs(),
                    (angle - p.contact_angle_rad).abs(),
                );
                let vertical_gap = p.gap_m / p.normal.z;
                let flange = angle > 0.3;
                if flange {
                    worst = (worst.0.max(dx), worst.1.max(dy), worst.2.max(da));
                }
                if edge || dy > 5e-5 || dx > 5e-5 || da > 0.01 || (bg - vertical_gap).abs() > 2e-6 {
                    failures.push(format!(
                        "shift {:.4} m yaw {:.4} rad {side:?}: search x {:.3} y {:.3} mm \
                         angle {:.4} gap {:.4} mm; brute force x {:.3} y {:.3} mm angle {:.4} \
                         gap {:.4} mm{}",
                        y,
                        yaw,
                        p.x_track_m * 1e3,
                        p.wheel_point_m.y * 1e3,
                        p.contact_angle_rad,
                        vertical_gap * 1e3,
                        bx * 1e3,
                        by * 1e3,
                        angle,
                        bg * 1e3,
                        if edge { " (on the window edge)" } else { "" }
                    ));
                }
            }
        }
    }
    eprintln!(
        "flange points, worst: x {:.4} mm, y {:.4} mm, angle {:.4} rad",
        worst.0 * 1e3,
        worst.1 * 1e3,
        worst.2
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every benchmark shift, with and without yaw, for one pair and search: the loaded contact
/// converges and each wheel carries the load.
fn converges_everywhere(pair: &WheelsetOnRails, what: &str) {
    let load = 10_000.0;
    for (y, yaw) in cases() {
        let c = pair
            .loaded_contact(y, yaw, load, 1.0)
            .unwrap_or_else(|e| panic!("{what}: shift {y} m, yaw {yaw} rad: {e}"));
        for (k, ps) in c.patches.iter().enumerate() {
            let fz: f64 = ps.iter().map(|p| p.force_n.z).sum();
            assert!(
                (fz - load).abs() < 1e-3 * load,
                "{what}: shift {y} m, yaw {yaw} rad: wheel {k} carries {fz} N"
            );
        }
    }
}

#[test]
fn zone_and_point_searches_converge_at_every_benchmark_shift() {
    for model in [
        ContactModel::default(),
        ContactModel::default().with_patches(PatchModel::Zones),
    ] {
        let what = format!("{:?} patches", model.search().patches);
        if let Some(pair) = mbench(model.clone()) {
            converges_everywhere(&pair, &format!("MBench, {what}"));
        }
        let builtin = WheelsetOnRails::new(
            &WheelProfile::s1002(),
            0.46,
            1.360,
            &RailProfile::uic60().inclined_by((1.0f64 / 40.0).atan()),
            1.435,
            model,
        )
        .expect("pair builds");
        converges_everywhere(&builtin, &format!("built-in S1002 / UIC60, {what}"));
    }
}

#[test]
fn a_wheel_whose_flange_tip_passed_the_crown_has_climbed() {
    let pair = WheelsetOnRails::standard(0.46, ContactModel::default()).expect("pair builds");
    // the shift at which the right wheel's flange tip reaches the right rail's crown
    let flange = pair.wheels[1].flange().expect("S1002 has a flange");
    let rail = pair.rail(Side::Right);
    let crown = rail.y_track(rail.profile.curve.highest().0);
    let at_crown = crown + pair.datum_m + flange.tip_s_m;
    assert!(pair.climbed(at_crown + 1e-4).is_none());
    match pair.loaded_contact(at_crown - 1e-4, 0.0, 10_000.0, 1.0) {
        Err(EquilibriumError::Climbed { side, beyond_m, .. }) => {
            assert_eq!(side, Side::Right);
            assert!((beyond_m - 1e-4).abs() < 1e-9, "beyond {beyond_m} m");
        }
        other => panic!("expected a climbed wheel, got {other:?}"),
    }
    // just before, the wheel still stands on its flange tip
    let c = pair
        .loaded_contact(at_crown + 2e-3, 0.0, 10_000.0, 1.0)
        .expect("the wheel on its flange tip is in equilibrium");
    let deepest = c.patches[1]
        .iter()
        .max_by(|a, b| a.normal_force_n.total_cmp(&b.normal_force_n))
        .expect("the right wheel touches");
    assert!(deepest.point.s_wheel_m < flange.max_angle_s_m);
}
