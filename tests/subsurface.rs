//! Subsurface stresses, first yield and elastic–perfectly-plastic contact against closed forms
//! and independent quadratures.

use rapier_rail::contact::normal::half_space::{solve_normal, GapGrid, PressureOptions};
use rapier_rail::contact::subsurface::closed_form::{
    circular_axis_von_mises, golden_max, line_contact,
};
use rapier_rail::contact::subsurface::{
    first_yield_load, solve_plastic, stress_field, von_mises, Steel, StressField,
};

const NU: f64 = 0.3;

/// Hertz's pressure on a circle of radius `a` (peak 1) on a square grid of `per_a` elements
/// per radius, covering ±1.2 a, and optionally the full-slip traction `mu p` along x.
fn hertz_circle(a: f64, per_a: usize, mu: f64, depths: &[f64]) -> StressField {
    let dx = a / per_a as f64;
    let n = (2.4 * per_a as f64).ceil() as usize | 1;
    let grid = GapGrid::from_fn(n, n, dx, dx, |_, _| 0.0);
    let mut p = vec![0.0; n * n];
    for ix in 0..n {
        for iy in 0..n {
            let (x, y) = grid.centre(ix, iy);
            p[ix * n + iy] = (1.0 - (x * x + y * y) / (a * a)).max(0.0).sqrt();
        }
    }
    let t: Vec<(f64, f64)> = p.iter().map(|v| (mu * v, 0.0)).collect();
    stress_field(&grid, &p, (mu != 0.0).then_some(&t[..]), NU, depths).expect("field")
}

fn depths(a: f64, to: f64, n: usize) -> Vec<f64> {
    (0..n).map(|k| to * a * k as f64 / (n - 1) as f64).collect()
}

#[test]
fn circular_hertz_von_mises_on_the_axis() {
    // the closed form on the axis (Johnson eq. 3.45): the largest von Mises stress and its
    // depth, found by golden sections
    let (z_ref, vm_ref) = golden_max(|z| circular_axis_von_mises(z, NU), 0.1, 1.5);
    assert!(
        (vm_ref - 0.62).abs() < 0.01 && (z_ref - 0.48).abs() < 0.01,
        "{vm_ref} at {z_ref}"
    );
    let a = 1e-3;
    let f = hertz_circle(a, 25, 0.0, &depths(a, 1.0, 51));
    let peak = f.max_von_mises();
    assert!(
        (peak.value_pa - vm_ref).abs() < 0.01 * vm_ref,
        "{} vs {vm_ref}",
        peak.value_pa
    );
    assert!(
        (peak.depth_m / a - z_ref).abs() < 0.02,
        "depth {} a vs {z_ref}",
        peak.depth_m / a
    );
    assert!(peak.x_m.abs() < 0.05 * a && peak.y_m.abs() < 0.05 * a);
    // and along the axis at every depth
    let centre = (f.nx / 2) * f.ny + f.ny / 2;
    for (k, &z) in f.depths_m.iter().enumerate().skip(5) {
        let got = von_mises(&f.layer(k)[centre]);
        let want = circular_axis_von_mises(z / a, NU);
        assert!((got - want).abs() < 0.01, "z {} a: {got} vs {want}", z / a);
    }
}

/// τxz at (x, 0, z) under Hertz's circular pressure (peak 1, radius 1), by quadrature of
/// Boussinesq's point-load τxz = −3 P x z² / (2π ρ⁵) over the circle (r = sin φ takes the
/// square root's edge; composite Gauss–Legendre).
fn tau_xz_quadrature(x: f64, z: f64) -> f64 {
    const G: [(f64, f64); 4] = [
        (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
        (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
        (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
        (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    ];
    let (nphi, nth) = (48, 96);
    let mut s = 0.0;
    for i in 0..nphi {
        let (p0, p1) = (
            0.5 * std::f64::consts::PI * i as f64 / nphi as f64,
            0.5 * std::f64::consts::PI * (i + 1) as f64 / nphi as f64,
        );
        for &(u, wu) in &G {
            let phi = 0.5 * (p0 + p1) + 0.5 * (p1 - p0) * u;
            let (r, c) = (phi.sin(), phi.cos());
            // p r dr = cos φ · sin φ · cos φ dφ
            let wr = wu * 0.5 * (p1 - p0) * c * r * c;
            for j in 0..nth {
                let (t0, t1) = (
                    2.0 * std::f64::consts::PI * j as f64 / nth as f64,
                    2.0 * std::f64::consts::PI * (j + 1) as f64 / nth as f64,
                );
                for &(v, wv) in &G {
                    let th = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * v;
                    let w = wr * wv * 0.5 * (t1 - t0);
                    let (dx, dy) = (x - r * th.cos(), -r * th.sin());
                    let rho2 = dx * dx + dy * dy + z * z;
                    s += w * (-3.0 * dx * z * z / (2.0 * std::f64::consts::PI * rho2.powf(2.5)));
                }
            }
        }
    }
    s
}

#[test]
fn circular_hertz_orthogonal_shear_against_quadrature() {
    // the largest |τxz| lies in the plane y = 0: search x and z on the quadrature
    let (mut x, mut z) = (0.8, 0.4);
    for _ in 0..3 {
        z = golden_max(|z| tau_xz_quadrature(x, z).abs(), 0.15, 0.8).0;
        x = golden_max(|x| tau_xz_quadrature(x, z).abs(), 0.4, 1.2).0;
    }
    let t_ref = tau_xz_quadrature(x, z).abs();
    let a = 1e-3;
    let f = hertz_circle(a, 25, 0.0, &depths(a, 1.0, 51));
    let peak = f.max_orthogonal_shear();
    println!(
        "max |τxz|: quadrature {t_ref:.4} p0 at x {x:.3} a, z {z:.3} a; grid {:.4} at x {:.3}, z {:.3}",
        peak.value_pa,
        peak.x_m.abs() / a,
        peak.depth_m / a
    );
    assert!(
        (peak.value_pa - t_ref).abs() < 0.01 * t_ref,
        "{} vs {t_ref}",
        peak.value_pa
    );
    assert!(
        (peak.depth_m / a - z).abs() < 0.03,
        "depth {} vs {z}",
        peak.depth_m / a
    );
    assert!(
        (peak.x_m.abs() / a - x).abs() < 0.05,
        "x {} vs {x}",
        peak.x_m / a
    );
}

/// The largest differences from the plane-strain closed form (McEwen) at the middle of a
/// strip of Hertz line pressure `ny` half-widths / 2 long, with and without a full-slip
/// traction: `(out of plane: σzz, τxz; in plane: σxx, σyy)` per unit peak pressure.
fn strip_errors(ny: usize) -> (f64, f64) {
    let a = 1e-3;
    let (dx, dy) = (a / 25.0, a / 2.0);
    let nx = 61;
    let grid = GapGrid::from_fn(nx, ny, dx, dy, |_, _| 0.0);
    let mut p = vec![0.0; nx * ny];
    for ix in 0..nx {
        for iy in 0..ny {
            let (x, _) = grid.centre(ix, iy);
            p[ix * ny + iy] = (1.0 - x * x / (a * a)).max(0.0).sqrt();
        }
    }
    let zs: Vec<f64> = [0.1, 0.3, 0.5, 0.8, 1.2].iter().map(|z| z * a).collect();
    let (mut normal, mut in_plane) = (0.0f64, 0.0f64);
    for mu in [0.0, 0.2] {
        let t: Vec<(f64, f64)> = p.iter().map(|v| (mu * v, 0.0)).collect();
        let f = stress_field(&grid, &p, Some(&t), NU, &zs).expect("field");
        for (k, &z) in zs.iter().enumerate() {
            for ix in (5..nx - 5).step_by(5) {
                let (x, _) = grid.centre(ix, ny / 2);
                // the pressure's square-root edge 2.5 elements above: discretisation's
                if z < 0.2 * a && x.abs() > 0.85 * a {
                    continue;
                }
                let got = f.layer(k)[ix * ny + ny / 2];
                let want = line_contact(x / a, z / a, mu, NU);
                normal = normal
                    .max((got[2] - want[2]).abs())
                    .max((got[4] - want[4]).abs());
                in_plane = in_plane
                    .max((got[0] - want[0]).abs())
                    .max((got[1] - want[1]).abs());
            }
        }
    }
    (normal, in_plane)
}

#[test]
fn a_long_strip_is_the_line_contact() {
    // σzz and τxz at once; σxx and σyy carry the strip's finite length, an offset ∝ 1/length
    // that falls as the strip lengthens (0.63 of it from 40 to 80 half-widths, the rest the
    // grid's)
    let (n40, p40) = strip_errors(81);
    let (n80, p80) = strip_errors(161);
    println!("strip 40 a: {n40:.4} {p40:.4}; 80 a: {n80:.4} {p80:.4}");
    assert!(n40 < 0.006 && n80 < 0.006, "{n40} {n80}");
    assert!(p40 < 0.015 && p80 < 0.7 * p40, "{p40} → {p80}");
}

#[test]
fn traction_brings_the_largest_stress_to_the_surface() {
    // line contact (closed form): the depth of the largest von Mises stress jumps to the
    // surface as the traction coefficient passes about 0.3
    let depth_of_max = |mu: f64| {
        let (mut best, mut at) = (0.0, 0.0);
        for i in 0..=120 {
            for j in 0..=60 {
                let (x, z) = (-1.2 + 2.4 * i as f64 / 120.0, j as f64 / 60.0);
                let v = von_mises(&line_contact(x, z, mu, NU));
                if v > best {
                    best = v;
                    at = z;
                }
            }
        }
        at
    };
    let mut switch = None;
    for k in 0..=50 {
        let mu = 0.5 * k as f64 / 50.0;
        if depth_of_max(mu) == 0.0 {
            switch = Some(mu);
            break;
        }
    }
    let switch = switch.expect("the maximum reaches the surface");
    assert!(
        (0.25..=0.35).contains(&switch),
        "line contact: surface from μ = {switch}"
    );
    // the circular contact on the grid: below the surface at 0.2, at it at 0.4
    let a = 1e-3;
    let zs = depths(a, 0.8, 17);
    let deep = hertz_circle(a, 20, 0.2, &zs).max_von_mises();
    let surf = hertz_circle(a, 20, 0.4, &zs).max_von_mises();
    assert!(deep.depth_m > 0.2 * a, "μ 0.2: {} a", deep.depth_m / a);
    assert!(surf.depth_m < 0.05 * a, "μ 0.4: {} a", surf.depth_m / a);
}

/// A sphere of radius `r` on a plane: the gap on a grid of `n × n` elements of `dx`.
fn sphere_grid(r: f64, n: usize, dx: f64) -> GapGrid {
    GapGrid::from_fn(n, n, dx, dx, |x, y| (x * x + y * y) / (2.0 * r))
}

#[test]
fn first_yield_of_a_sphere_is_hertz() {
    // closed form: first yield at p0 = σ_y / max(σ_vm/p0) on the axis; a = π p0 R / (2E*),
    // N = 2/3 π a² p0
    let (r, e_star) = (0.02, 1.15e11);
    let steel = Steel::r260();
    let (_, vm) = golden_max(|z| circular_axis_von_mises(z, NU), 0.1, 1.5);
    let p0 = steel.yield_stress_pa / vm;
    let a = std::f64::consts::PI * p0 * r / (2.0 * e_star);
    let n_ref = 2.0 / 3.0 * std::f64::consts::PI * a * a * p0;
    let grid = sphere_grid(r, 61, 2.4 * a / 50.0);
    let n = first_yield_load(
        &grid,
        3.0 * n_ref,
        e_star,
        NU,
        &steel,
        16,
        &PressureOptions::default(),
    )
    .expect("first yield");
    assert!((n / n_ref - 1.0).abs() < 0.03, "{n} vs {n_ref}");
}

#[test]
fn perfectly_plastic_contact_bounds_and_redistributes_the_pressure() {
    let (r, e_star) = (0.02, 1.15e11);
    let opts = PressureOptions::default();
    let load = 20e3;
    let dx = 0.05e-3;
    let elastic = solve_normal(sphere_grid(r, 71, dx), load, e_star, &opts).expect("elastic");
    // a bound far above the peak: the elastic solution
    let loose = solve_plastic(
        sphere_grid(r, 71, dx),
        load,
        e_star,
        10.0 * elastic.p_max_pa,
        &opts,
    )
    .expect("loose");
    assert_eq!(loose.plastic_area_m2, 0.0);
    assert!((loose.solution.p_max_pa / elastic.p_max_pa - 1.0).abs() < 1e-6);
    assert!((loose.solution.approach_m / elastic.approach_m - 1.0).abs() < 1e-6);
    // bounds at 80 % and 60 % of the elastic peak
    let mut last_area = 0.0;
    for f in [0.8, 0.6] {
        let py = f * elastic.p_max_pa;
        let s = solve_plastic(sphere_grid(r, 71, dx), load, e_star, py, &opts).expect("plastic");
        let sol = &s.solution;
        // the load carried, the bound kept, a plastic core in the middle
        assert!(
            (sol.normal_force_n / load - 1.0).abs() < 1e-5,
            "{}",
            sol.normal_force_n
        );
        assert!(sol.p_max_pa <= py * (1.0 + 1e-12));
        assert!(s.plastic_area_m2 > last_area);
        let c = s.plastic_extent_m;
        assert!(
            c[0] < 0.0 && c[1] > 0.0 && c[2] < 0.0 && c[3] > 0.0,
            "{c:?}"
        );
        // the pressure spreads: a larger contact than elastic, a deeper approach (the core
        // sinks in by its plastic depth)
        assert!(sol.area_m2 > elastic.area_m2 && sol.approach_m > elastic.approach_m);
        assert!(s.plastic_depth_m > 0.0 && s.plastic_depth_m < sol.approach_m);
        // no more area than carrying the whole load at the bound needs, and no less
        assert!(sol.area_m2 >= load / py);
        last_area = s.plastic_area_m2;
    }
}
