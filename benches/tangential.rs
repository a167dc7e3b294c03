//! Cost of the exact tangential problem: the benchmark patch of S1002 on UIC60 1:40 (both
//! built in), 10 kN per wheel, the wheelset centred at 30 m/s (the creepages of its rolling
//! radii; 79 % of the patch sticks), its largest patch on a 0.2 mm grid as `pressure` solves it — the normal solve and the tangential one together (the ≤ 5 ms target; CONTACT takes
//! 17–70 ms a patch), and the tangential one alone on the solved pressure; FASTSIM on the same
//! pressure for the ratio.
//!
//! `cargo bench --bench tangential`. Compare figures of one run with each other.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rapier_rail::contact::normal::half_space::{solve_wheel, PressureOptions};
use rapier_rail::contact::quasi_static::WheelsetOnRails;
use rapier_rail::contact::tangential::exact::{
    solve_tangential, Motion, TangentialMaterial, TangentialOptions,
};
use rapier_rail::contact::tangential::fastsim::on_half_space;
use rapier_rail::contact::{ContactMaterial, ContactModel, Side, WheelsetPose};
use rapier_rail::profile::{RailProfile, WheelProfile};

fn bench(c: &mut Criterion) {
    let rail = RailProfile::uic60().inclined_by((1.0f64 / 40.0).atan());
    let material = ContactMaterial::default();
    let ws = WheelsetOnRails::new(
        &WheelProfile::s1002(),
        0.46,
        1.360,
        &rail,
        1.435,
        ContactModel::new(material),
    )
    .expect("pair");
    let (yaw, load) = (0.0, 10_000.0);
    let contact = ws.loaded_contact(0.0, yaw, load, 30.0).expect("contact");
    let pose = WheelsetPose::from_shift(0.0, contact.z_m, contact.roll_rad, yaw);
    let e_star = ws.model.e_star_pa();
    // the wheel's connected patches as one, as `pressure` solves them: the largest
    let normal = || {
        solve_wheel(
            &ws.wheel(Side::Left),
            &ws.rail(Side::Left),
            &pose,
            &contact.patches[0],
            e_star,
            2e-4,
            &PressureOptions::default(),
        )
        .expect("solves")
        .into_iter()
        .max_by(|a, b| {
            a.solution
                .normal_force_n
                .total_cmp(&b.solution.normal_force_n)
        })
        .expect("a patch")
    };
    let patch = contact.patches[0][normal().patches[0]];
    let t = TangentialMaterial::of(&material);
    let tangential = |s: &rapier_rail::contact::normal::half_space::PressureSolution| {
        solve_tangential(
            &s.grid,
            &s.pressure_pa,
            &t,
            Motion::Rolling(patch.creepage),
            &TangentialOptions::default(),
        )
        .expect("solves")
    };
    let solved = normal();
    let exact = tangential(&solved.solution);
    eprintln!(
        "benchmark patch: {} × {} elements, {} loaded, creepages {:?}; exact Fx {:.1} N, Fy {:.1} N, \
         stick {:.0} %, {} outer iterations",
        solved.solution.grid.nx,
        solved.solution.grid.ny,
        solved.solution.pressure_pa.iter().filter(|p| **p > 0.0).count(),
        patch.creepage,
        exact.forces.fx_n,
        exact.forces.fy_n,
        100.0 * exact.stick_area_m2 / (exact.stick_area_m2 + exact.slip_area_m2),
        exact.iterations
    );
    let mut g = c.benchmark_group("tangential");
    g.bench_function("benchmark patch: normal + exact tangential, 0.2 mm", |b| {
        b.iter(|| black_box(tangential(&normal().solution)))
    });
    g.bench_function("benchmark patch: exact tangential alone, 0.2 mm", |b| {
        b.iter(|| black_box(tangential(&solved.solution)))
    });
    g.bench_function("benchmark patch: FASTSIM on the same pressure", |b| {
        b.iter(|| {
            black_box(on_half_space(
                &patch.hertz,
                &patch.creepage,
                &solved.solution,
                material.shear_pa(),
                material.poisson,
                material.friction,
            ))
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
