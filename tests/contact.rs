//! Wheel–rail contact against closed forms and the coach standing and rolling on the rails.

mod common;

use std::f64::consts::PI;

use common::{coach, repo};
use rapier3d_f64::math::Vector;
use rapier_rail::contact::geometry::Side;
use rapier_rail::contact::normal::hertz::HertzGeometry;
use rapier_rail::contact::quasi_static::{ConicityCurve, Roll, WheelsetOnRails};
use rapier_rail::contact::ContactModel;
use rapier_rail::prelude::*;
use rapier_rail::profile::{RailProfile, WheelProfile};

/// Complete elliptic integrals by composite Simpson quadrature (independent of the library's
/// arithmetic–geometric mean).
fn elliptic_quadrature(e2: f64) -> (f64, f64) {
    let n = 20_000;
    let h = 0.5 * PI / n as f64;
    let (mut k, mut e) = (0.0, 0.0);
    for i in 0..=n {
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let s = (i as f64 * h).sin();
        let q = (1.0 - e2 * s * s).sqrt();
        k += w / q;
        e += w * q;
    }
    (k * h / 3.0, e * h / 3.0)
}

/// Hertz's closed form (Johnson §4.2) for relative curvatures A ≤ B: returns (a, b, δ, p0) with
/// a along the smaller curvature.
fn hertz_closed_form(a_curv: f64, b_curv: f64, e_star: f64, n: f64) -> (f64, f64, f64, f64) {
    // bisection on e² for B/A = ((a/b)² E − K)/(K − E)
    let ratio = |e2: f64| {
        let (k, e) = elliptic_quadrature(e2);
        (e / (1.0 - e2) - k) / (k - e)
    };
    let target = b_curv / a_curv;
    let (mut lo, mut hi) = (1e-9, 1.0 - 1e-12);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if ratio(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let e2 = 0.5 * (lo + hi);
    let (k, e) = elliptic_quadrature(e2);
    let a = (3.0 * n * (k - e) / (2.0 * PI * e_star * e2 * a_curv)).cbrt();
    let b = a * (1.0 - e2).sqrt();
    let p0 = 3.0 * n / (2.0 * PI * a * b);
    (a, b, p0 * b * k / e_star, p0)
}

#[test]
fn hertz_matches_the_closed_form_within_0_1_percent() {
    let e_star = HertzGeometry::e_star(2.1e11, 0.28);
    for (a_curv, b_curv) in [
        (1.16, 1.16),
        (1.16, 1.67),
        (1.16, 4.5),
        (1.2, 38.0),
        (5.0, 1.1),
        (0.6, 120.0),
    ] {
        let g = HertzGeometry {
            a_curv,
            b_curv,
            e_star_pa: e_star,
        };
        for n in [1.2e4, 6.9e4, 2.0e5] {
            let ours = g.at_load(n);
            let (small, big) = if a_curv <= b_curv {
                (a_curv, b_curv)
            } else {
                (b_curv, a_curv)
            };
            let (major, minor, delta, p0) = if (big / small - 1.0).abs() < 1e-9 {
                let r = 0.5 / small;
                let a = (3.0 * n * r / (4.0 * e_star)).cbrt();
                (a, a, a * a / r, 3.0 * n / (2.0 * PI * a * a))
            } else {
                hertz_closed_form(small, big, e_star, n)
            };
            let (a_ref, b_ref) = if a_curv <= b_curv {
                (major, minor)
            } else {
                (minor, major)
            };
            for (name, x, r) in [
                ("a", ours.a_m, a_ref),
                ("b", ours.b_m, b_ref),
                ("δ", ours.approach_m, delta),
                ("p0", ours.p0_pa, p0),
            ] {
                assert!(
                    (x / r - 1.0).abs() < 1e-3,
                    "A {a_curv} B {b_curv} N {n}: {name} {x:e} vs {r:e}"
                );
            }
            // the approach–load law goes back to the same force
            let back = g.at_approach(ours.approach_m);
            assert!((back.normal_force_n / n - 1.0).abs() < 1e-9);
        }
    }
}

fn pair(wheel: &WheelProfile, radius: f64) -> WheelsetOnRails {
    pair_inclined(wheel, radius, 40.0)
}

fn pair_inclined(wheel: &WheelProfile, radius: f64, inclination: f64) -> WheelsetOnRails {
    let rail = RailProfile::e60e1().inclined_by((1.0 / inclination).atan());
    WheelsetOnRails::new(wheel, radius, 1.360, &rail, 1.435, ContactModel::default()).unwrap()
}

#[test]
fn flange_contact_appears_past_the_flange_clearance() {
    let load = 68_670.0;
    // 60E1 inclined 1:20: classic two-point contact, tread and flange at once
    let ws = pair_inclined(&WheelProfile::s1002(), 0.43, 20.0);
    let mut found = None;
    for k in 0..=100 {
        let y = 5e-3 + k as f64 * 5e-5;
        let Ok(c) = ws.loaded_contact(y, 0.0, load, 27.8) else {
            continue;
        };
        let flange = c.patches[0]
            .iter()
            .find(|p| p.point.contact_angle_rad > 60f64.to_radians());
        let tread = c.patches[0]
            .iter()
            .find(|p| p.point.contact_angle_rad < 15f64.to_radians());
        if let (Some(f), Some(t)) = (flange, tread) {
            found = Some((y, *f, *t));
            break;
        }
    }
    let (y, flange, tread) = found.expect("tread and flange contact together on 1:20 rails");
    println!(
        "1:20 rails, y = {:.2} mm: tread γ = {:.1}°, N = {:.0} N; flange γ = {:.1}°, N = {:.0} N, s = {:.1} mm",
        y * 1e3,
        tread.point.contact_angle_rad.to_degrees(),
        tread.normal_force_n,
        flange.point.contact_angle_rad.to_degrees(),
        flange.normal_force_n,
        flange.point.s_wheel_m * 1e3
    );
    assert!(tread.normal_force_n > 0.0 && flange.normal_force_n > 0.0);
    assert!(flange.point.s_wheel_m < -0.03 && tread.point.s_wheel_m > -0.025);
    assert!(
        flange.force_n.y < 0.0,
        "the flange pushes the wheelset back to the right"
    );

    // 1:40 rails: the contact runs over the flange root (contact angle rising through 30°) and
    // jumps onto the flange flank past the clearance
    let ws = pair_inclined(&WheelProfile::s1002(), 0.43, 40.0);
    let before = ws.loaded_contact(6.0e-3, 0.0, load, 27.8).unwrap();
    let after = ws.loaded_contact(6.6e-3, 0.0, load, 27.8).unwrap();
    let (b, a) = (&before.patches[0][0], &after.patches[0][0]);
    println!(
        "1:40 rails: y = 6.0 mm γ = {:.1}° (s = {:.1} mm); y = 6.6 mm γ = {:.1}° (s = {:.1} mm)",
        b.point.contact_angle_rad.to_degrees(),
        b.point.s_wheel_m * 1e3,
        a.point.contact_angle_rad.to_degrees(),
        a.point.s_wheel_m * 1e3
    );
    assert!(b.point.contact_angle_rad < 30f64.to_radians());
    assert!(a.point.contact_angle_rad > 60f64.to_radians() && a.normal_force_n > load);
    // the right wheel stays on its tread throughout
    assert!(after.patches[1]
        .iter()
        .all(|p| p.point.contact_angle_rad.abs() < 5f64.to_radians()));
}

#[test]
fn contact_ellipses_of_figures_14_to_17() {
    // the seed's Figs 14–17: contact ellipse at N = 12, 13, 17, 22 kN (S1002 on 60E1 1:40, centred)
    let ws = pair(&WheelProfile::s1002(), 0.43);
    let e_star = HertzGeometry::e_star(2.1e11, 0.28);
    let mut first: Option<(f64, f64, f64, f64)> = None;
    for n_kn in [12.0, 13.0, 17.0, 22.0] {
        let c = ws.loaded_contact(0.0, 0.0, n_kn * 1e3, 27.8).unwrap();
        // the main (tread) patch; S1002 on 60E1 1:40 also touches lightly at s ≈ −7 mm
        let p = c.patches[0]
            .iter()
            .max_by(|a, b| a.normal_force_n.total_cmp(&b.normal_force_n))
            .unwrap();
        let total_z: f64 = c.patches[0].iter().map(|q| q.force_n.z).sum();
        println!(
            "N = {n_kn} kN: a = {:.3} mm, b = {:.3} mm, p0 = {:.0} MPa (contact at s = {:.2} mm, y_rail = {:.2} mm)",
            p.hertz.a_m * 1e3,
            p.hertz.b_m * 1e3,
            p.hertz.p0_pa * 1e-6,
            p.point.s_wheel_m * 1e3,
            p.point.y_rail_m * 1e3
        );
        // closed form from the curvatures at the contact point
        let (a_c, b_c) = (p.point.a_curv, p.point.b_curv);
        let (major, minor, _, p0) =
            hertz_closed_form(a_c.min(b_c), a_c.max(b_c), e_star, p.normal_force_n);
        let (a_ref, b_ref) = if a_c <= b_c {
            (major, minor)
        } else {
            (minor, major)
        };
        assert!(
            (p.hertz.a_m / a_ref - 1.0).abs() < 1e-3
                && (p.hertz.b_m / b_ref - 1.0).abs() < 1e-3
                && (p.hertz.p0_pa / p0 - 1.0).abs() < 1e-3
        );
        // the wheel carries the load (vertical force) through its normal force and contact angle
        assert!((total_z / (n_kn * 1e3) - 1.0).abs() < 1e-6);
        assert!(p.normal_force_n > 0.9 * n_kn * 1e3);
        // a, b, p0 grow as N^(1/3) at the same contact point
        match first {
            None => first = Some((n_kn, p.hertz.a_m, p.hertz.b_m, p.hertz.p0_pa)),
            Some((n0, a0, b0, p00)) => {
                let s = (n_kn / n0).cbrt();
                assert!((p.hertz.a_m / (a0 * s) - 1.0).abs() < 5e-3);
                assert!((p.hertz.b_m / (b0 * s) - 1.0).abs() < 5e-3);
                assert!((p.hertz.p0_pa / (p00 * s) - 1.0).abs() < 5e-3);
            }
        }
    }
}

#[test]
fn conicity_of_a_cone_on_a_curved_rail_head() {
    // 1:20 cones on 60E1 1:40 (crown R = 0.3 m). The wheelset rolls by φ = γy/e; the contact
    // point then moves on the rail head by Rφ (the slopes stay matched) and the slice's lowest
    // point by r₀φ, so the contact moves on each cone by y(1 + γ(r₀ + R)/e) and, to first order,
    // Δr = 2γy (1 + γ(r₀ + R)/e): constant equivalent conicity γ(1 + γ(r₀ + R)/e).
    let ws = pair(&WheelProfile::conical(0.05), 0.46);
    let out = ConicityCurve::of(&ws, Roll::Included);
    let c0 = ws.rigid_contact(0.0, 0.0).unwrap();
    let e = c0.points[0].y_track_m;
    let expected = 0.05 * (1.0 + 0.05 * (0.46 + 0.3) / e);
    println!(
        "cone 1:20 on a R300 crown: expected tan γe = {expected:.5}, computed {:.5} … {:.5}",
        out.conicity[0],
        out.conicity[out.conicity.len() - 1]
    );
    for (a, c) in out
        .amplitude_m
        .iter()
        .zip(&out.conicity)
        .filter(|(a, _)| **a <= 6e-3)
    {
        assert!(
            (c / expected - 1.0).abs() < 2e-3,
            "ŷ {a}: {c} vs {expected}"
        );
    }
    // and the S1002 on 60E1 1:40 values stay in the range known for new profiles
    let s = ConicityCurve::of(&pair(&WheelProfile::s1002(), 0.46), Roll::Included);
    let at3 = s
        .amplitude_m
        .iter()
        .position(|a| (a - 3e-3).abs() < 1e-9)
        .map(|i| s.conicity[i])
        .unwrap();
    println!("S1002 / 60E1 1:40, gauge 1435 mm: tan γe(3 mm) = {at3:.3}");
    assert!(at3 > 0.1 && at3 < 0.3);
}

#[test]
fn coach_settles_on_straight_rigid_track_at_its_weight_share() {
    let model = coach();
    let mut world = RailWorld::new(Level, 1e-4).unwrap();
    let h = world
        .add_vehicle(&model, VehiclePlacement::at_m(0.0).speed_kmh(100.0))
        .unwrap();
    let mut sums = [[0.0f64; 2]; 4];
    let mut count = 0usize;
    world
        .run_until(2.0, |w| {
            if w.time_s() > 1.0 {
                for (i, ws) in w
                    .rail
                    .vehicle(h)
                    .unwrap()
                    .contact_wheelsets()
                    .iter()
                    .enumerate()
                {
                    let l = ws.wheel_loads_n();
                    sums[i][0] += l[0];
                    sums[i][1] += l[1];
                }
                count += 1;
            }
        })
        .unwrap();
    let expected = 56_000.0 * rapier_rail::STANDARD_GRAVITY_M_S2 / 8.0;
    for (i, s) in sums.iter().enumerate() {
        let (l, r) = (s[0] / count as f64, s[1] / count as f64);
        println!("wheelset {}: mean wheel loads {l:.1} N (left), {r:.1} N (right); expected {expected:.1} N", i + 1);
        assert!((l / expected - 1.0).abs() < 5e-3 && (r / expected - 1.0).abs() < 5e-3);
        assert!((l / r - 1.0).abs() < 1e-4, "left and right equal");
    }
}

#[test]
fn free_wheelset_hunts_with_klingels_wavelength() {
    let model = VehicleModel::from_urdf_file(repo("urdf/free_wheelset_cone_1in20.urdf")).unwrap();
    let v = 5.0;
    let mut world = RailWorld::new(Level, 1e-4).unwrap();
    let h = world
        .add_vehicle(&model, VehiclePlacement::at_m(0.0).speed_m_s(v))
        .unwrap();
    world.step().unwrap();
    // Klingel: λ = 2π √(r₀ e / γ), with e and r₀ of the centred contact
    let ws = &world.rail.vehicle(h).unwrap().contact_wheelsets()[0];
    let (pl, pr) = (&ws.patches(0)[0], &ws.patches(1)[0]);
    let e = 0.5 * (pl.point.y_track_m - pr.point.y_track_m);
    let r0 = 0.5 * (pl.point.rolling_radius_m + pr.point.rolling_radius_m);
    let klingel = 2.0 * PI * (r0 * e / 0.05).sqrt();
    let b = world.rail.vehicle(h).unwrap().bodies()[0];
    {
        let rb = &mut world.physics.bodies[b];
        let t = rb.translation();
        rb.set_translation(t + Vector::new(0.0, 0.003, 0.0), false);
    }
    let mut last_y = 0.003;
    let mut crossings = Vec::new();
    world
        .run_until(70.0 / v, |w| {
            let p = w.physics.bodies[b].translation();
            if last_y < 0.0 && p.y >= 0.0 {
                crossings.push(p.x);
            }
            last_y = p.y;
        })
        .unwrap();
    assert!(crossings.len() >= 3, "{crossings:?}");
    let waves: Vec<f64> = crossings.windows(2).map(|c| c[1] - c[0]).collect();
    let mean = waves.iter().sum::<f64>() / waves.len() as f64;
    println!("e = {e:.4} m, r0 = {r0:.5} m: Klingel λ = {klingel:.3} m; measured {waves:?} (mean {mean:.3} m, {:+.2} %)", 100.0 * (mean / klingel - 1.0));
    assert!((mean / klingel - 1.0).abs() < 0.02);
    let _ = Side::Left;
}

#[test]
fn shipped_profile_files_are_the_generated_profiles() {
    for (file, kind) in [
        ("tracks/profiles/S1002.csv", "wheel"),
        ("tracks/profiles/60E1.csv", "rail"),
        ("tracks/profiles/UIC60.csv", "rail"),
    ] {
        let path = repo(file);
        let path = path.to_str().unwrap();
        let (ours, theirs) = if kind == "wheel" {
            (
                WheelProfile::s1002().curve,
                WheelProfile::load(path).unwrap().curve,
            )
        } else if file.contains("60E1") {
            (
                RailProfile::e60e1().curve,
                RailProfile::load(path).unwrap().curve,
            )
        } else {
            (
                RailProfile::uic60().curve,
                RailProfile::load(path).unwrap().curve,
            )
        };
        let mut worst: f64 = 0.0;
        for k in 0..2000 {
            let y =
                ours.y_min() + 0.001 + (ours.y_max() - ours.y_min() - 0.002) * k as f64 / 1999.0;
            worst = worst.max((ours.z(y) - theirs.z(y)).abs());
        }
        println!(
            "{file}: largest difference to the generator {:.2e} mm",
            worst * 1e3
        );
        assert!(worst < 1e-7, "{file}: the shipped file is not the generated profile (regenerate with `rapier-rail profile`)");
    }
}

/// Two Hertz points of one interpenetration zone (S1002 on 60E1 1:40 under 68.7 kN, at the
/// lateral shifts where the gap has two penetrating minima) share the zone's depth; a common
/// approach of wheel and rail deepens each only by its share, which the points report as their
/// approach gain (the flexible rails' implicit approaches scale the rail's give by it).
/// Measured here by moving the wheel down by 10 nm.
#[test]
fn points_sharing_a_zone_report_their_share_of_a_common_approach() {
    use rapier_rail::contact::geometry::{self, PlacedRail, Wheel, WheelsetPose};
    let rail = RailProfile::e60e1().inclined_by((1.0f64 / 40.0).atan());
    let wheel_p = WheelProfile::s1002();
    let model = ContactModel::default();
    let pair = WheelsetOnRails::new(&wheel_p, 0.43, 1.360, &rail, 1.435, model.clone())
        .expect("valid pair");
    let wheel = Wheel {
        profile: &wheel_p,
        side: Side::Left,
        datum_m: 0.75,
        radius_m: 0.43,
    };
    let placed = PlacedRail::at_gauge(&rail, Side::Left, 1.435).expect("gauge point");
    let mut shared = 0;
    for k in -16..=16 {
        let y = 2.5e-4 * k as f64;
        let Ok(c) = pair.loaded_contact(y, 0.0, 68_670.0, 27.8) else {
            continue;
        };
        let points = |dz: f64| {
            let pose = WheelsetPose::from_shift(y, c.z_m - dz, c.roll_rad, 0.0);
            geometry::contact_points(&wheel, &placed, &pose, model.search())
        };
        let (p0, p1) = (points(0.0), points(1e-8));
        if p0.len() != 2 || p1.len() != 2 {
            continue;
        }
        shared += 1;
        let sum: f64 = p0.iter().map(|p| p.approach_gain).sum();
        for (a, b) in p0.iter().zip(&p1) {
            let measured = (a.gap_m - b.gap_m) / 1e-8;
            let reported = a.approach_gain * a.normal.z;
            println!(
                "y {:+.2} mm, point at {:.4} m: gain {:.4}, measured {measured:.4}",
                y * 1e3,
                a.y_track_m,
                a.approach_gain
            );
            assert!(
                (measured - reported).abs() < 2e-3,
                "{measured} vs {reported}"
            );
        }
        // two minima of one zone share it (or stand apart, each with its own gain of 1)
        assert!(
            (sum - 1.0).abs() < 1e-9 || (sum - 2.0).abs() < 1e-9,
            "{sum}"
        );
    }
    assert!(shared > 0, "no shift with two minima");
}
