//! Cost of the non-Hertzian contact: one patch of S1002 on 60E1 1:40 solved on half-spaces at
//! a 0.2 mm grid (the issue's ≤ 5 ms target), at the seed's smallest load and at the coach's
//! static wheel load; and FASTSIM, on the Hertz ellipse as the time loop calls it and on the
//! half-space pressure grid. Each solve includes building the gap grid and the kernel's
//! transform.
//!
//! `cargo bench --bench pressure`. Compare figures of one run with each other.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rapier_rail::contact::normal::half_space::{solve_patch, PressureOptions};
use rapier_rail::contact::quasi_static::WheelsetOnRails;
use rapier_rail::contact::tangential::fastsim::{forces_on_ellipse, on_grid, Flexibility};
use rapier_rail::contact::tangential::kalker::coefficients;
use rapier_rail::contact::Creepages;
use rapier_rail::contact::{ContactMaterial, ContactModel, Side, WheelsetPose};

fn bench(c: &mut Criterion) {
    let ws = WheelsetOnRails::standard(0.43, ContactModel::new(ContactMaterial::default()))
        .expect("pair");
    let e_star = ws.model.e_star_pa();
    let mut g = c.benchmark_group("pressure");
    for (load, name) in [(12_000.0, "12 kN"), (68_670.0, "68.7 kN")] {
        let contact = ws.loaded_contact(0.003, 0.0, load, 30.0).expect("contact");
        let pose = WheelsetPose::from_shift(0.003, contact.z_m, contact.roll_rad, 0.0);
        let patch = contact.patches[0][0];
        g.bench_function(format!("one patch, 0.2 mm grid, {name}"), |b| {
            b.iter(|| {
                black_box(
                    solve_patch(
                        &ws.wheel(Side::Left),
                        &ws.rail(Side::Left),
                        &pose,
                        &patch,
                        e_star,
                        2e-4,
                        &PressureOptions::default(),
                    )
                    .expect("solves"),
                )
            })
        });
        if load > 50_000.0 {
            let s = solve_patch(
                &ws.wheel(Side::Left),
                &ws.rail(Side::Left),
                &pose,
                &patch,
                e_star,
                2e-4,
                &PressureOptions::default(),
            )
            .expect("solves");
            let (a, bb) = (patch.hertz.a_m, patch.hertz.b_m);
            let flex = Flexibility::kalker(&coefficients(a / bb, 0.28), 8.2e10, a, bb);
            let cr = Creepages {
                longitudinal: 1e-3,
                lateral: 5e-4,
                spin_1pm: 0.05,
            };
            g.bench_function("FASTSIM on the Hertz ellipse, 10 × 10 (time loop)", |b| {
                b.iter(|| black_box(forces_on_ellipse(&flex, a, bb, load, &cr, 0.3, 10, 10)))
            });
            g.bench_function("FASTSIM on the half-space pressure, 0.2 mm", |b| {
                b.iter(|| {
                    black_box(on_grid(
                        &s.solution.grid,
                        &s.solution.pressure_pa,
                        &flex,
                        &cr,
                        0.3,
                    ))
                })
            });
        }
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
