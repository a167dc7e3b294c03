//! FASTSIM against Kalker's linear theory (small creepage), against the friction limit (large
//! creepage), on half-space pressure grids, and in the time loop.

use rapier_rail::contact::normal::half_space::{solve_normal, GapGrid, PressureOptions};
use rapier_rail::contact::tangential::fastsim::{
    forces_on_ellipse, on_ellipse, on_grid, Flexibility,
};
use rapier_rail::contact::tangential::kalker::{coefficients, creep_forces};
use rapier_rail::contact::Creepages;
use rapier_rail::contact::HertzGeometry;

const G: f64 = 2.1e11 / (2.0 * 1.28);
const NU: f64 = 0.28;

#[test]
fn small_creepage_gives_kalkers_linear_forces() {
    // without a friction limit FASTSIM's flexibilities reproduce the linear theory; the
    // discretisation error falls with the number of points
    for (a, b) in [(3e-3, 6e-3), (5e-3, 5e-3), (6e-3, 3e-3)] {
        let k = coefficients(a / b, NU);
        let flex = Flexibility::kalker(&k, G, a, b);
        let (c2, c) = (a * b, (a * b).sqrt());
        let n = 1e5;
        for (cr, what) in [
            (
                Creepages {
                    longitudinal: 1e-5,
                    ..Default::default()
                },
                "νx",
            ),
            (
                Creepages {
                    lateral: 1e-5,
                    ..Default::default()
                },
                "νy",
            ),
            (
                Creepages {
                    spin_1pm: 1e-3,
                    ..Default::default()
                },
                "φ",
            ),
        ] {
            let lin = creep_forces(&k, G, a, b, &cr, 1e9, n);
            // the linear theory itself (the SHE factor is 1 at this friction)
            let (fx, fy) = (
                -G * c2 * k.c11 * cr.longitudinal,
                -G * c2 * k.c22 * cr.lateral - G * c2 * c * k.c23 * cr.spin_1pm,
            );
            assert!((lin.fx_n - fx).abs() <= 1e-9 * fx.abs().max(1.0));
            let mut last = f64::INFINITY;
            for pts in [10, 40, 160] {
                let f = forces_on_ellipse(&flex, a, b, n, &cr, 1e9, pts, pts);
                let (got, want) = if cr.longitudinal != 0.0 {
                    (f.fx_n, fx)
                } else {
                    (f.fy_n, fy)
                };
                let err = (got / want - 1.0).abs();
                println!(
                    "a/b = {:.2}, {what}: {pts} × {pts} points: {:+.4} % of Kalker's linear force",
                    a / b,
                    (got / want - 1.0) * 100.0
                );
                assert!(err <= last + 1e-12, "not converging: {err} after {last}");
                last = err;
            }
            assert!(last < 0.002, "{what}: {last}");
        }
    }
}

#[test]
fn large_creepage_saturates_at_the_friction_limit() {
    let (a, b, n, mu) = (4e-3, 5e-3, 68_000.0, 0.3);
    let k = coefficients(a / b, NU);
    let flex = Flexibility::kalker(&k, G, a, b);
    let mut prev_stick = 1.0;
    for nu in [1e-4, 5e-4, 1e-3, 3e-3, 1e-2, 5e-2] {
        let c = Creepages {
            longitudinal: nu,
            lateral: 0.5 * nu,
            spin_1pm: 0.0,
        };
        let t = on_ellipse(&flex, a, b, n, &c, mu, 60, 60);
        let f = t.forces.fx_n.hypot(t.forces.fy_n);
        println!(
            "ν = {nu:.0e}: |F| / μN = {:.4}, stick {:.3}",
            f / (mu * n),
            t.stick_fraction
        );
        assert!(f <= mu * n * (1.0 + 1e-9), "above the friction limit");
        // the stick region shrinks from the leading edge as the creepage grows
        assert!(t.stick_fraction <= prev_stick + 1e-12);
        prev_stick = t.stick_fraction;
        // the traction opposes the creepage
        assert!(t.forces.fx_n < 0.0 && t.forces.fy_n < 0.0);
    }
    let c = Creepages {
        longitudinal: 5e-2,
        lateral: 2.5e-2,
        spin_1pm: 0.0,
    };
    let t = on_ellipse(&flex, a, b, n, &c, mu, 60, 60);
    let f = t.forces.fx_n.hypot(t.forces.fy_n);
    assert!((f / (mu * n) - 1.0).abs() < 0.01, "{f} vs {}", mu * n);
    assert!(t.stick_fraction < 0.02);
    // slip is at the trailing edge: every point ahead of the first slipping one of its strip
    // sticks (the strips are marched from the leading edge)
    let c = Creepages {
        longitudinal: 5e-4,
        ..Default::default()
    };
    let t = on_ellipse(&flex, a, b, n, &c, mu, 20, 40);
    for s in t.slip.chunks(40) {
        if let Some(first) = s.iter().position(|&x| x) {
            assert!(
                s[first..].iter().all(|&x| x),
                "stick behind slip in a strip"
            );
        }
    }
}

#[test]
fn fastsim_on_the_half_space_pressure_agrees_with_the_ellipse() {
    // the boundary-element pressure of a quadric gap is Hertz's: FASTSIM on it gives the
    // ellipse's forces
    let e_star = 2.1e11 / (2.0 * (1.0 - NU * NU));
    let (ac, bc, n, mu) = (0.8, 2.0, 30_000.0, 0.3);
    let hz = HertzGeometry {
        a_curv: ac,
        b_curv: bc,
        e_star_pa: e_star,
    }
    .at_load(n);
    let (a, b) = (hz.a_m, hz.b_m);
    let h = b.min(a) / 30.0;
    let grid = GapGrid::from_fn(
        (2.6 * a / h).ceil() as usize,
        (2.6 * b / h).ceil() as usize,
        h,
        h,
        |x, y| ac * x * x + bc * y * y,
    );
    let s = solve_normal(grid, n, e_star, &PressureOptions::default()).expect("solves");
    let k = coefficients(a / b, NU);
    let flex = Flexibility::kalker(&k, G, a, b);
    for c in [
        Creepages {
            longitudinal: 2e-4,
            lateral: -1e-4,
            spin_1pm: 0.05,
        },
        Creepages {
            longitudinal: 2e-3,
            lateral: 1e-3,
            spin_1pm: 0.0,
        },
    ] {
        let fg = on_grid(&s.grid, &s.pressure_pa, &flex, &c, mu);
        let fe = on_ellipse(&flex, a, b, n, &c, mu, 80, 80);
        println!(
            "grid ({} points) Fx {:.1} N, Fy {:.1} N; ellipse Fx {:.1} N, Fy {:.1} N",
            fg.points_m.len(),
            fg.forces.fx_n,
            fg.forces.fy_n,
            fe.forces.fx_n,
            fe.forces.fy_n
        );
        for (g, e) in [
            (fg.forces.fx_n, fe.forces.fx_n),
            (fg.forces.fy_n, fe.forces.fy_n),
        ] {
            assert!(
                (g - e).abs() < 0.03 * fe.forces.fx_n.hypot(fe.forces.fy_n),
                "{g} vs {e}"
            );
        }
    }
}
