//! Cost of the wheel–rail contact: one wheel's full evaluation (search + Hertz + creep), with the
//! tracker of the time loop and with a full scan, by points and by zone patches, and one step
//! of the coach on rigid track.
//!
//! `cargo bench --bench contact`. Compare figures of one run with each other.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rapier3d_f64::math::Vector;
use rapier_rail::contact::geometry::{self, ContactTracker, PlacedRail, Side, Wheel, WheelsetPose};
use rapier_rail::contact::{ContactModel, WheelsetMotion};
use rapier_rail::prelude::*;
use rapier_rail::profile::{RailProfile, WheelProfile};

fn bench(c: &mut Criterion) {
    let rail = RailProfile::e60e1().inclined_by((1.0f64 / 40.0).atan());
    let wheel_p = WheelProfile::s1002();
    let model = ContactModel::default();
    let wheel = Wheel {
        profile: &wheel_p,
        side: Side::Left,
        datum_m: 0.75,
        radius_m: 0.43,
    };
    let placed = PlacedRail::at_gauge(&rail, Side::Left, 1.435).expect("gauge point");
    let motion = WheelsetMotion {
        velocity_m_s: Vector::new(27.8, 0.01, 0.0),
        angular_velocity_rad_s: Vector::new(0.0, 64.6, 0.001),
    };
    let mut g = c.benchmark_group("contact");
    // one Hertz point per gap minimum, and one patch per interpenetration zone (the time
    // simulation's default)
    for (name, zones) in [("points", false), ("zone patches", true)] {
        let mut model = model.clone();
        model = model.with_patches(if zones {
            PatchModel::Zones
        } else {
            PatchModel::Points
        });
        let mut k = 0u64;
        let mut tracker = ContactTracker::default();
        g.bench_function(
            format!("one wheel, {name}: tracked search + Hertz + creep"),
            |b| {
                b.iter(|| {
                    // a wheelset drifting slowly, as in a time step
                    k += 1;
                    let y = 1e-3 * ((k % 1000) as f64 * 1e-3).sin();
                    let pose = WheelsetPose::from_shift(y, 0.42973, 1e-4, 5e-4);
                    let pts = tracker.contact_points(&wheel, &placed, &pose, model.search());
                    let mut f = Vector::ZERO;
                    for p in &pts {
                        f += model.patch(p, pose.centre_m, &motion, 27.8).force_n;
                    }
                    black_box(f)
                })
            },
        );
        // the same drift with the zones searched again on every lateral move (the search
        // before the drift reuse; zone patches only)
        if zones {
            let searched = model.clone().with_search(geometry::SearchOptions {
                zone_drift_m: 0.0,
                ..*model.search()
            });
            let mut k = 0u64;
            let mut tracker = ContactTracker::default();
            g.bench_function(
                format!("one wheel, {name}: tracked search + Hertz + creep, zones searched again"),
                |b| {
                    b.iter(|| {
                        k += 1;
                        let y = 1e-3 * ((k % 1000) as f64 * 1e-3).sin();
                        let pose = WheelsetPose::from_shift(y, 0.42973, 1e-4, 5e-4);
                        let pts = tracker.contact_points(&wheel, &placed, &pose, searched.search());
                        let mut f = Vector::ZERO;
                        for p in &pts {
                            f += searched.patch(p, pose.centre_m, &motion, 27.8).force_n;
                        }
                        black_box(f)
                    })
                },
            );
        }
        // the same wheelset bouncing on the spot (the zone's nodes reused)
        let mut k = 0u64;
        let mut tracker = ContactTracker::default();
        g.bench_function(
            format!("one wheel, {name}: tracked search, vertical motion only"),
            |b| {
                b.iter(|| {
                    k += 1;
                    let z = 0.42973 + 2e-8 * ((k % 100) as f64 * 0.06).sin();
                    let pose = WheelsetPose::from_shift(1e-3, z, 1e-4, 5e-4);
                    let pts = tracker.contact_points(&wheel, &placed, &pose, model.search());
                    let mut f = Vector::ZERO;
                    for p in &pts {
                        f += model.patch(p, pose.centre_m, &motion, 27.8).force_n;
                    }
                    black_box(f)
                })
            },
        );
        g.bench_function(
            format!("one wheel, {name}: full scan + Hertz + creep"),
            |b| {
                b.iter(|| {
                    let pose = WheelsetPose::from_shift(1e-3, 0.42973, 1e-4, 5e-4);
                    let pts = geometry::contact_points(&wheel, &placed, &pose, model.search());
                    let mut f = Vector::ZERO;
                    for p in &pts {
                        f += model.patch(p, pose.centre_m, &motion, 27.8).force_n;
                    }
                    black_box(f)
                })
            },
        );
    }
    g.finish();

    // the search alone, square and yawed, on the tread and on the flange (the flange contact
    // of a yawed wheel needs the slice condition iterated: two or three iterations per slice)
    let mut g = c.benchmark_group("contact search");
    for (name, y, yaw) in [
        ("tread, square", 1e-3, 0.0),
        ("tread, yaw 5 mrad", 1e-3, 5e-3),
        ("flange, square", 7e-3, 0.0),
        ("flange, yaw 15.6 mrad", 7e-3, 15.6e-3),
    ] {
        let opts = geometry::SearchOptions {
            max_gap_m: f64::INFINITY,
            ..Default::default()
        };
        g.bench_function(format!("one wheel, full scan: {name}"), |b| {
            b.iter(|| {
                let pose = WheelsetPose::from_shift(black_box(y), 0.42973, 1e-4, yaw);
                black_box(geometry::contact_points(&wheel, &placed, &pose, &opts))
            })
        });
    }
    g.finish();

    let coach =
        VehicleModel::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/coach.urdf"))
            .expect("coach");
    let mut world = RailWorld::new(Level, 1e-4).expect("world");
    world
        .add_vehicle(&coach, VehiclePlacement::at_m(0.0).speed_kmh(100.0))
        .expect("coach on track");
    c.bench_function("coach on rigid straight track: one step", |b| {
        b.iter(|| world.step().expect("stable"))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
