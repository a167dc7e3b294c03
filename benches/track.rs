//! Flexible track hot paths: one step of a 60 m window of both rails (vertical and lateral) and
//! its parts, and the coach on the flexible track.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rapier3d_f64::math::Vector;
use rapier_rail::sim::{RailWorld, VehiclePlacement};
use rapier_rail::track::beam::{BeamLayer, Section, SectionTable};
use rapier_rail::track::flexible::{FlexibleTrack, FlexibleTrackConfig};
use rapier_rail::track::{Level, Track};
use rapier_rail::vehicle::VehicleModel;

fn track(c: &mut Criterion) {
    let dt = 2.5e-4;
    let mut g = c.benchmark_group("flexible track");
    let mut flex =
        FlexibleTrack::new(FlexibleTrackConfig::default(), 0.0, 20.0).expect("defaults are valid");
    g.bench_function(
        "60 m window, both rails: predict + 8 wheel loads + step",
        |b| {
            b.iter(|| {
                flex.prepare(dt);
                for k in 0..8 {
                    flex.add_force(
                        k % 2,
                        2.5 * (k / 2) as f64 + 1.0,
                        Vector::new(0.0, 1e3, -7e4),
                    );
                }
                flex.step(dt);
                black_box(flex.deflection(0, 1.0));
            })
        },
    );
    let sec = Section {
        ei_n_m2: 6.38e6,
        mass_per_m_kg: 60.21,
    };
    let (zhai, _) = FlexibleTrackConfig::default().foundations();
    let mut layer = BeamLayer::new(0.6, 3, 100, 0.0, sec, None, zhai.clone());
    g.bench_function(
        "one vertical layer (60 m, 3 elements per bay): predict + step",
        |b| {
            b.iter(|| {
                layer.predict(dt);
                layer.add_force(30.0, -7e4);
                layer.step(dt);
            })
        },
    );
    // a varying section (a transfer rail): the loads' responses kept per factorisation
    // against a solve per step (the uniform layer above answers from its periodic responses)
    // the section doubling its bending stiffness from station 0 to `to_m`
    let stiffening = |to_m: f64| SectionTable {
        x_m: vec![0.0, to_m],
        sections: vec![
            sec,
            Section {
                ei_n_m2: 2.0 * sec.ei_n_m2,
                ..sec
            },
        ],
    };
    let mut varying = BeamLayer::new(0.6, 3, 100, 0.0, sec, Some(stiffening(60.0)), zhai.clone());
    g.bench_function(
        "one varying-section layer: predict + load + compliance + step (kept responses)",
        |b| {
            b.iter(|| {
                varying.predict(dt);
                varying.add_force(30.0, -7e4);
                black_box(varying.one_step_compliance_at(30.0, 30.0));
                varying.step(dt);
            })
        },
    );
    // the same with a load running along it at 230 km/h and the window following it by whole
    // bays (a move every 37 steps: the turnout's case; the kept responses survive the moves)
    let mut moving = BeamLayer::new(0.6, 3, 100, 0.0, sec, Some(stiffening(1e6)), zhai.clone());
    let mut x = 30.0;
    g.bench_function(
        "one varying-section layer under a load at 230 km/h, the window following it",
        |b| {
            b.iter(|| {
                x += 63.9 * dt;
                let mid = moving.start_m + 30.0;
                let bays = ((x - mid) / 0.6).floor();
                if bays >= 1.0 {
                    moving.shift(bays as usize);
                }
                moving.predict(dt);
                moving.add_force(x, -7e4);
                black_box(moving.one_step_compliance_at(x, x));
                moving.step(dt);
            })
        },
    );
    g.finish();

    let model =
        VehicleModel::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/coach.urdf"))
            .expect("coach loads");
    let mut world = RailWorld::new(
        Track::straight(Level).with_flexible_rails(FlexibleTrackConfig::default()),
        dt,
    )
    .expect("valid step");
    world
        .add_vehicle(&model, VehiclePlacement::at_m(0.0).speed_kmh(100.0))
        .expect("coach inserts");
    c.bench_function(
        "coach on flexible straight track: one step (250 µs)",
        |b| b.iter(|| world.step().expect("stable")),
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3));
    targets = track
}
criterion_main!(benches);
