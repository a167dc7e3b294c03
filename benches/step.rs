//! Cost of one step of the coach: rapier's own step and the suspension force elements.
//!
//! `cargo bench --bench step`. Reported per step; compare the figures of one run with each
//! other (these machines are noisy).

use criterion::{criterion_group, criterion_main, Criterion};
use rapier_rail::prelude::*;

fn coach_world() -> (RailWorld, VehicleHandle) {
    coach_world_with(VehiclePlacement::default().speed_kmh(100.0).prescribed())
}

fn coach_world_with(placement: VehiclePlacement) -> (RailWorld, VehicleHandle) {
    let model =
        VehicleModel::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/coach.urdf"))
            .expect("coach.urdf");
    let mut world = RailWorld::new(Level, 1e-4).expect("world");
    let h = world.add_vehicle(&model, placement).expect("vehicle");
    (world, h)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("coach");
    let (mut world, _) = coach_world();
    g.bench_function("full step (force elements + rapier step + checks)", |b| {
        b.iter(|| world.step().expect("stable"))
    });
    let (mut world, _) = coach_world_with(
        VehiclePlacement::default()
            .speed_kmh(100.0)
            .prescribed()
            .without_colliders(),
    );
    g.bench_function("full step, no colliders", |b| {
        b.iter(|| world.step().expect("stable"))
    });
    let (mut world, _) = coach_world();
    let params = rapier_rail::sim::integration_parameters(1e-4);
    g.bench_function("force elements only (before_step)", |b| {
        b.iter(|| world.rail.before_step(&mut world.physics.bodies, &params))
    });
    let (mut world, _) = coach_world();
    g.bench_function("rapier step only", |b| b.iter(|| world.physics.step()));
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
