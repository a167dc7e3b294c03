//! Cost of the non-Hertzian contact: one patch of S1002 on 60E1 1:40 solved on half-spaces at
//! a 0.2 mm grid (the issue's ≤ 5 ms target), at the seed's smallest load and at the coach's
//! static wheel load; and FASTSIM, on the Hertz ellipse as the time loop calls it and on the
//! half-space pressure grid. Each solve includes building the gap grid and the kernel's
//! transform.
//!
//! Issue 15's cases: S1002 on UIC60 1:40 (the Manchester benchmark's profiles from
//! `../shared/reference/profiles`, skipped without them, `--rail-inclination 0`) at 10 kN per
//! wheel with the wheelset centred and shifted 1 and 2 mm (the ≤ 2 ms target), and the
//! subsurface stresses of those patches on 10 depths with FASTSIM's traction (≤ 10 ms).
//!
//! `cargo bench --bench pressure`. Compare figures of one run with each other.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rapier_rail::contact::normal::half_space::{solve_patch, solve_wheel, PressureOptions};
use rapier_rail::contact::quasi_static::WheelsetOnRails;
use rapier_rail::contact::subsurface::plastic::half_extent_m;
use rapier_rail::contact::subsurface::{default_depths, stress_field_threads, traction_grid};
use rapier_rail::contact::tangential::fastsim::on_half_space;
use rapier_rail::contact::tangential::fastsim::{forces_on_ellipse, on_grid, Flexibility};
use rapier_rail::contact::tangential::kalker::coefficients;
use rapier_rail::contact::Creepages;
use rapier_rail::contact::{ContactMaterial, ContactModel, Side, WheelsetPose};
use rapier_rail::profile::{RailProfile, WheelProfile};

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
    mbench(&mut g);
    g.finish();
}

/// Issue 15's cases on the Manchester benchmark's profiles (skipped without `../shared`).
fn mbench(g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/reference/profiles");
    let (w, r) = (
        dir.join("S1002_MBench_v3.prw"),
        dir.join("UIC60_MBench_v3_canted_1in40.prr"),
    );
    if !(w.exists() && r.exists()) {
        eprintln!(
            "pressure bench: {} absent, the MBench cases skipped",
            dir.display()
        );
        return;
    }
    let wheel = WheelProfile::load(&w.display().to_string()).expect("wheel");
    let rail = RailProfile::load(&r.display().to_string()).expect("rail");
    let ws = WheelsetOnRails::new(
        &wheel,
        0.46,
        1.360,
        &rail,
        1.435,
        ContactModel::new(ContactMaterial::default()),
    )
    .expect("pair");
    let e_star = ws.model.e_star_pa();
    for shift in [0.0, 0.001, 0.002] {
        let contact = ws
            .loaded_contact(shift, 0.0, 10_000.0, 30.0)
            .expect("contact");
        let pose = WheelsetPose::from_shift(shift, contact.z_m, contact.roll_rad, 0.0);
        let solve_side = |k: usize, side: Side| {
            solve_wheel(
                &ws.wheel(side),
                &ws.rail(side),
                &pose,
                &contact.patches[k],
                e_star,
                2e-4,
                &PressureOptions::default(),
            )
            .expect("solves")
        };
        let solve = || solve_side(0, Side::Left);
        let name = format!("MBench 10 kN, shift {:.0} mm", shift * 1e3);
        g.bench_function(format!("{name}: the wheel's patches, 0.2 mm"), |b| {
            b.iter(|| black_box(solve()))
        });
        if shift > 0.0 {
            // shifted, the right wheel's patch is the larger (33–36 mm² against 21–25)
            g.bench_function(format!("{name}: the right wheel's patches, 0.2 mm"), |b| {
                b.iter(|| black_box(solve_side(1, Side::Right)))
            });
        }
        let solved = solve();
        let (s, p) = (&solved[0], &contact.patches[0][solved[0].patches[0]]);
        let t = on_half_space(
            &p.hertz,
            &p.creepage,
            &s.solution,
            ws.model.shear_pa(),
            0.28,
            0.3,
        );
        let q = traction_grid(&s.solution.grid, &t, -1.0);
        let depths = default_depths(half_extent_m(&s.solution), 10);
        for threads in [1, 2] {
            g.bench_function(
                format!("{name}: subsurface stresses, 10 depths, {threads} thread(s)"),
                |b| {
                    b.iter(|| {
                        black_box(stress_field_threads(
                            &s.solution.grid,
                            &s.solution.pressure_pa,
                            Some(&q),
                            0.28,
                            &depths,
                            threads,
                        ))
                    })
                },
            );
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
