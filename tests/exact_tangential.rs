//! The exact tangential problem on half-spaces against closed forms and Kalker's table:
//! Cattaneo–Mindlin's shift, Kalker's linear theory at small creepage, full slip, Carter's
//! rolling cylinder, the grid's convergence, and the two iterations against each other.

use rapier_rail::contact::normal::half_space::GapGrid;
use rapier_rail::contact::tangential::exact::{
    solve_tangential, Motion, Region, TangentialMaterial, TangentialOptions, TangentialSolution,
    TangentialSolver,
};
use rapier_rail::contact::tangential::{kalker, Creepages};

const G: f64 = 8.2e10;
const NU: f64 = 0.28;

/// Hertz's pressure `p0 √(1 − x²/a² − y²/b²)` on a grid of `nx × ny` elements covering the
/// ellipse with one empty element all round; returns the grid, the pressure and the normal
/// force it carries.
fn hertz(a: f64, b: f64, p0: f64, nx: usize, ny: usize) -> (GapGrid, Vec<f64>, f64) {
    let (dx, dy) = (2.0 * a / nx as f64, 2.0 * b / ny as f64);
    let grid = GapGrid::from_fn(nx + 2, ny + 2, dx, dy, |_, _| 0.0);
    let mut p = Vec::with_capacity(grid.gap_m.len());
    for ix in 0..grid.nx {
        for iy in 0..grid.ny {
            let (x, y) = grid.centre(ix, iy);
            let r = 1.0 - (x / a).powi(2) - (y / b).powi(2);
            p.push(if r > 0.0 { p0 * r.sqrt() } else { 0.0 });
        }
    }
    let n = p.iter().sum::<f64>() * dx * dy;
    (grid, p, n)
}

fn solve_with(
    grid: &GapGrid,
    p: &[f64],
    mu: f64,
    motion: Motion,
    solver: TangentialSolver,
) -> TangentialSolution {
    let m = TangentialMaterial {
        shear_pa: G,
        poisson: NU,
        friction: mu,
    };
    let options = TangentialOptions {
        solver,
        tolerance: 1e-6,
        ..Default::default()
    };
    solve_tangential(grid, p, &m, motion, &options).expect("converges")
}

fn solve(grid: &GapGrid, p: &[f64], mu: f64, motion: Motion) -> TangentialSolution {
    let s = solve_with(grid, p, mu, motion, TangentialSolver::ActiveSet);
    assert_eq!(s.solved_by, TangentialSolver::ActiveSet, "no fallback");
    s
}

fn rolling(xi: f64, eta: f64, phi: f64) -> Motion {
    Motion::Rolling(Creepages {
        longitudinal: xi,
        lateral: eta,
        spin_1pm: phi,
    })
}

#[test]
fn small_creepages_give_kalkers_linear_coefficients_as_the_grid_is_refined() {
    // at small creepage the whole patch sticks: Kalker's linear theory (grids of 300 to 19 000
    // loaded elements)
    let (a, b) = (6e-3, 4e-3);
    let k = kalker::coefficients(a / b, NU);
    let c2 = a * b;
    let xi = 1e-6;
    let mut errors = Vec::new();
    for n in [24, 48, 96, 192] {
        let (grid, p, _) = hertz(a, b, 1e9, n, n * 2 / 3);
        let long = solve(&grid, &p, 0.3, rolling(xi, 0.0, 0.0));
        assert_eq!(long.slip_area_m2, 0.0, "all sticks");
        let lat = solve(&grid, &p, 0.3, rolling(0.0, xi, 0.0));
        let spin = solve(&grid, &p, 0.3, rolling(0.0, 0.0, 100.0 * xi));
        let c11 = -long.forces.fx_n / (G * c2 * xi);
        let c22 = -lat.forces.fy_n / (G * c2 * xi);
        let c23 = -spin.forces.fy_n / (G * c2.powf(1.5) * 100.0 * xi);
        println!(
            "{n} × {}: C11 {c11:.4} ({:.4}), C22 {c22:.4} ({:.4}), C23 {c23:.4} ({:.4})",
            n * 2 / 3,
            k.c11,
            k.c22,
            k.c23
        );
        errors.push([c11 / k.c11 - 1.0, c22 / k.c22 - 1.0, c23 / k.c23 - 1.0]);
    }
    // the finest grid within 1 % of Kalker's table; the spin coefficient, the slowest (its
    // discretised travel is O(dx)), closer at every refinement
    let fine = errors[errors.len() - 1];
    assert!(fine.iter().all(|e| e.abs() < 0.01), "{fine:?}");
    assert!(
        errors[1..]
            .iter()
            .all(|e| e[0].abs() < 0.01 && e[1].abs() < 0.01),
        "{errors:?}"
    );
    assert!(
        errors.windows(2).all(|w| w[1][2].abs() < w[0][2].abs()),
        "{errors:?}"
    );
}

#[test]
fn a_large_creepage_slides_the_whole_patch_at_mu_n() {
    let (grid, p, n) = hertz(5e-3, 5e-3, 1e9, 30, 30);
    let s = solve(&grid, &p, 0.3, rolling(0.02, 0.0, 0.0));
    assert!(s.forces.fx_n < 0.0);
    assert!(
        (-s.forces.fx_n / (0.3 * n) - 1.0).abs() < 1e-3,
        "{}",
        s.forces.fx_n / (0.3 * n)
    );
    assert!(s.region.iter().all(|r| *r != Region::Stick));
    // laterally the same, against the slip
    let s = solve(&grid, &p, 0.3, rolling(0.0, -0.03, 0.0));
    assert!(
        (s.forces.fy_n / (0.3 * n) - 1.0).abs() < 1e-3,
        "{:?}",
        s.forces
    );
    // a large spin slides everything too, but the tractions turn round the patch: less than
    // μN, and a moment against the spin
    let s = solve(&grid, &p, 0.3, rolling(0.0, 0.0, 20.0));
    assert!(s.region.iter().all(|r| *r != Region::Stick));
    assert!(s.forces.fx_n.hypot(s.forces.fy_n) < 0.3 * n && s.forces.mz_nm < 0.0);
}

#[test]
fn a_shift_from_rest_sticks_in_mindlins_circle() {
    let a = 5e-3;
    let (grid, p, n) = hertz(a, a, 1e9, 40, 40);
    let mu = 0.3;
    for delta in [1e-6, 3e-6, 6e-6] {
        let s = solve(
            &grid,
            &p,
            mu,
            Motion::Shift {
                x_m: delta,
                y_m: 0.0,
            },
        );
        let q = -s.forces.fx_n / (mu * n);
        let c = (s.stick_area_m2 / std::f64::consts::PI).sqrt();
        let mindlin_c = a * (1.0 - q).cbrt();
        let mindlin_delta =
            3.0 * mu * n * (2.0 - NU) / (8.0 * G * a) * (1.0 - (1.0 - q).powf(2.0 / 3.0));
        println!("δ {delta:e}: Q/μN {q:.4}, stick radius {c:.4e} (Mindlin {mindlin_c:.4e}), Mindlin's δ for Q {mindlin_delta:.4e}");
        assert!((c / mindlin_c - 1.0).abs() < 0.02, "{c} {mindlin_c}");
        assert!(
            (mindlin_delta / delta - 1.0).abs() < 0.01,
            "{mindlin_delta}"
        );
    }
}

#[test]
fn the_active_set_and_gauss_seidel_find_the_same_partial_slip() {
    let (grid, p, n) = hertz(4e-3, 3e-3, 1e9, 16, 12);
    for motion in [
        rolling(1e-3, 5e-4, 0.5),
        Motion::Shift {
            x_m: 4e-6,
            y_m: -2e-6,
        },
    ] {
        let fast = solve(&grid, &p, 0.3, motion);
        let slow = solve_with(&grid, &p, 0.3, motion, TangentialSolver::GaussSeidel);
        assert_eq!(slow.solved_by, TangentialSolver::GaussSeidel);
        let f = fast.forces;
        assert!(
            f.saturation > 0.2 && f.saturation < 0.9,
            "partial slip: {f:?}"
        );
        let d = (f.fx_n - slow.forces.fx_n).hypot(f.fy_n - slow.forces.fy_n);
        assert!(d < 1e-4 * 0.3 * n, "{f:?} against {:?}", slow.forces);
        assert!((fast.stick_area_m2 - slow.stick_area_m2).abs() <= 2.0 * grid.dx * grid.dy);
    }
}

#[test]
fn a_long_strip_rolls_as_carters_cylinder() {
    // b = 10 a: the middle strip rolls as the plane problem (Carter 1926): the stick zone at
    // the leading edge, of half-length a √(1 − Q/μP), and ξ = (2μ p0/E*)(1 − √(1 − Q/μP))
    let (a, b, p0, mu) = (2e-3, 20e-3, 1e9, 0.3);
    let (nx, ny) = (40, 40);
    let (grid, p, _) = hertz(a, b, p0, nx, ny);
    let e_star = G / (1.0 - NU); // E/(2(1 − ν²)) for two bodies of steel
    let middle = grid.ny / 2;
    for ratio in [0.3, 0.6] {
        let xi = 2.0 * mu * p0 / e_star * (1.0 - (1.0f64 - ratio).sqrt());
        let s = solve(&grid, &p, mu, rolling(xi, 0.0, 0.0));
        let (mut q, mut load, mut stick) = (0.0, 0.0, 0.0);
        for ix in 0..grid.nx {
            let k = ix * grid.ny + middle;
            q -= s.traction_pa[k].0 * grid.dx;
            load += p[k] * grid.dx;
            if s.region[k] == Region::Stick {
                stick += grid.dx;
            }
        }
        let found = q / (mu * load);
        let carter_stick = 2.0 * a * (1.0 - ratio).sqrt();
        println!("Q/μP {found:.4} (Carter {ratio}), stick {stick:.3e} (Carter {carter_stick:.3e})");
        assert!((found / ratio - 1.0).abs() < 0.05, "{found}");
        assert!(
            (stick - carter_stick).abs() < 0.06 * 2.0 * a + grid.dx,
            "{stick}"
        );
    }
}

mod common;

#[test]
fn pressure_tangential_adds_each_patchs_exact_solution_and_its_map() {
    let dir = std::env::temp_dir().join(format!("rr-tangential-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let base = [
        "pressure", "--load", "10000", "--rail", "UIC60", "--yaw", "0.002",
    ];
    let (ok, out, err) = common::run_cli(
        &[
            &base[..],
            &["--tangential", "--json", "--out", dir.to_str().unwrap()],
        ]
        .concat(),
    );
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    for w in json["wheels"].as_array().unwrap() {
        for p in w["patches"].as_array().unwrap() {
            let t = &p["tangential"];
            for key in [
                "creep_force_x_n",
                "creep_force_y_n",
                "spin_moment_nm",
                "stick_area_m2",
                "slip_area_m2",
                "max_traction_pa",
                "tangential_solve_time_s",
            ] {
                assert!(t[key].is_f64(), "{key} missing in {t}");
            }
            let f = |k: &str| t[k].as_f64().unwrap();
            // the loaded elements are the normal solve's contact area, and the traction is
            // bounded by Coulomb
            let area = f("stick_area_m2") + f("slip_area_m2");
            assert!((area / p["area_m2"].as_f64().unwrap() - 1.0).abs() < 1e-9);
            let n = p["normal_force_n"].as_f64().unwrap();
            assert!(f("creep_force_x_n").hypot(f("creep_force_y_n")) <= 0.3 * n * (1.0 + 1e-9));
            // yawed: a lateral creepage, a lateral force of FASTSIM's sign and size
            let (exact, fastsim) = (
                f("creep_force_y_n"),
                p["fastsim_creep_force_y_n"].as_f64().unwrap(),
            );
            assert!(
                exact * fastsim > 0.0 && (exact / fastsim - 1.0).abs() < 0.4,
                "{exact} {fastsim}"
            );
            let map = t["map"].as_str().expect("a map with --out");
            assert!(image::open(map).is_ok(), "{map}");
        }
    }
    // without the flag, nothing of it
    let (ok, out, _) = common::run_cli(&[&base[..], &["--json"]].concat());
    assert!(ok && !out.contains("\"tangential\""));
    let _ = std::fs::remove_dir_all(&dir);
}
