//! Non-Hertzian normal contact (boundary elements on half-spaces): against Hertz on quadric
//! surfaces with grid convergence, and on real wheel and rail profiles.

use rapier_rail::contact::normal::half_space::{solve_normal, GapGrid, PressureOptions};
use rapier_rail::contact::HertzGeometry;

const E_STAR: f64 = 2.1e11 / (2.0 * (1.0 - 0.28 * 0.28));

/// The quadric gap A x² + B y² on a grid of element size h covering ±1.3 a × ±1.3 b.
fn quadric(a_curv: f64, b_curv: f64, a: f64, b: f64, h: f64) -> GapGrid {
    let nx = ((2.6 * a / h).ceil() as usize).max(4);
    let ny = ((2.6 * b / h).ceil() as usize).max(4);
    GapGrid::from_fn(nx, ny, h, h, |x, y| a_curv * x * x + b_curv * y * y)
}

#[test]
fn hertzian_geometry_converges_to_hertz_with_the_grid() {
    // the seed's 12 kN on a tread-like ellipse (a/b ≈ 0.5) and on a rounder one
    for (a_curv, b_curv, load) in [(0.6, 2.5, 12_000.0), (1.2, 1.5, 22_000.0)] {
        let hz = HertzGeometry {
            a_curv,
            b_curv,
            e_star_pa: E_STAR,
        }
        .at_load(load);
        let (area_h, p0) = (std::f64::consts::PI * hz.a_m * hz.b_m, hz.p0_pa);
        println!(
            "A = {a_curv}, B = {b_curv}, N = {load}: Hertz a = {:.3} mm, b = {:.3} mm, p0 = {:.1} MPa",
            hz.a_m * 1e3,
            hz.b_m * 1e3,
            p0 / 1e6
        );
        let mut errs = Vec::new();
        for cells in [10.0, 20.0, 40.0, 80.0] {
            let h = hz.a_m.min(hz.b_m) / cells * 2.0;
            let s = solve_normal(
                quadric(a_curv, b_curv, hz.a_m, hz.b_m, h),
                load,
                E_STAR,
                &PressureOptions::default(),
            )
            .expect("solves");
            assert!(!s.touches_edge);
            assert!((s.normal_force_n - load).abs() < 1e-6 * load);
            let (ep, ea) = (s.p_max_pa / p0 - 1.0, s.area_m2 / area_h - 1.0);
            let ed = s.approach_m / hz.approach_m - 1.0;
            println!(
                "  {cells:>3} elements across the minor axis: p_max {:+.3} %, area {:+.3} %, approach {:+.3} %, {} iterations",
                ep * 100.0,
                ea * 100.0,
                ed * 100.0,
                s.iterations
            );
            errs.push((ep.abs(), ea.abs(), ed.abs()));
            if cells == 80.0 {
                // the measure of non-ellipticity the profile tests use: near 0 for Hertz
                let ne = non_ellipticity(&s);
                println!("  non-ellipticity {ne:.4}");
                assert!(ne < 0.01, "{ne}");
            }
        }
        // at the finest grid: within 1 % (p_max) and 2 % (area) of Hertz
        let last = errs[errs.len() - 1];
        assert!(last.0 < 0.01, "p_max error {:.3} %", last.0 * 100.0);
        assert!(last.1 < 0.02, "area error {:.3} %", last.1 * 100.0);
        assert!(last.2 < 0.01, "approach error {:.3} %", last.2 * 100.0);
        // and it converges: the finest grid better than the coarsest
        assert!(last.0 < errs[0].0 && last.2 < errs[0].2, "{errs:?}");
    }
}

use rapier_rail::contact::geometry::Side;
use rapier_rail::contact::normal::half_space::{solve_wheel, PatchPressure};
use rapier_rail::contact::quasi_static::WheelsetOnRails;
use rapier_rail::contact::{ContactMaterial, ContactModel, WheelsetPose};
use rapier_rail::profile::{RailProfile, WheelProfile};

/// The left wheel of S1002 wheels (r 0.43 m) on the given left rail (60E1 on the right), 1:40,
/// under `load` per wheel at lateral shift `y`, solved on half-spaces at 0.2 mm.
fn left_wheel(left_rail: RailProfile, load: f64, y: f64) -> Vec<PatchPressure> {
    left_wheel_at(left_rail, load, y, 2e-4)
}

/// [`left_wheel`] at element size `h`.
fn left_wheel_at(left_rail: RailProfile, load: f64, y: f64, h: f64) -> Vec<PatchPressure> {
    let inc = (1.0f64 / 40.0).atan();
    let right = RailProfile::e60e1().inclined_by(inc);
    let ws = WheelsetOnRails::asymmetric(
        [WheelProfile::s1002(), WheelProfile::s1002()],
        [0.43, 0.43],
        1.360,
        [left_rail, right],
        1.435,
        ContactModel::new(ContactMaterial::default()),
    )
    .expect("pair");
    let c = ws
        .loaded_contact(y, 0.0, load, 30.0)
        .expect("loaded contact");
    let pose = WheelsetPose::from_shift(y, c.z_m, c.roll_rad, 0.0);
    solve_wheel(
        &ws.wheel(Side::Left),
        &ws.rail(Side::Left),
        &pose,
        &c.patches[0],
        ws.model.e_star_pa(),
        h,
        &PressureOptions::default(),
    )
    .expect("solves")
}

/// Area over the area of the ellipse inscribed in the contact's bounding box (1 for an ellipse).
fn ellipse_fill(p: &PatchPressure) -> f64 {
    let g = &p.solution.grid;
    let (mut x0, mut x1, mut y0, mut y1) = (usize::MAX, 0, usize::MAX, 0);
    for ix in 0..g.nx {
        for iy in 0..g.ny {
            if p.solution.pressure_pa[ix * g.ny + iy] > 0.0 {
                (x0, x1, y0, y1) = (x0.min(ix), x1.max(ix), y0.min(iy), y1.max(iy));
            }
        }
    }
    let (lx, ly) = ((x1 - x0 + 1) as f64 * g.dx, (y1 - y0 + 1) as f64 * g.dy);
    p.solution.area_m2 / (std::f64::consts::PI * lx * ly / 4.0)
}

/// How far the lateral load distribution q(y) = ∫ p dx is from Hertz's: an ellipse gives the
/// parabola q ∝ 1 − ((y − y_c)/b)², fixed here by q's own total, centre and variance
/// (b² = 5 var); returned the RMS difference over the largest q (a few per cent for Hertz).
fn non_ellipticity(s: &rapier_rail::contact::normal::half_space::PressureSolution) -> f64 {
    let g = &s.grid;
    let q: Vec<f64> = (0..g.ny)
        .map(|iy| {
            (0..g.nx)
                .map(|ix| s.pressure_pa[ix * g.ny + iy])
                .sum::<f64>()
                * g.dx
        })
        .collect();
    let ys: Vec<f64> = (0..g.ny).map(|iy| g.centre(0, iy).1).collect();
    let total: f64 = q.iter().sum();
    let yc = q.iter().zip(&ys).map(|(q, y)| q * y).sum::<f64>() / total;
    let var = q
        .iter()
        .zip(&ys)
        .map(|(q, y)| q * (y - yc).powi(2))
        .sum::<f64>()
        / total;
    let b = (5.0 * var).sqrt();
    // parabola with the same total: q0 (1 − u²) over |u| < 1 integrates to 4 q0 b / 3
    let q0 = 0.75 * total * g.dy / b;
    let qmax = q.iter().cloned().fold(0.0, f64::max);
    let rms = (q
        .iter()
        .zip(&ys)
        .map(|(q, y)| {
            let u = (y - yc) / b;
            let model = if u.abs() < 1.0 {
                q0 * (1.0 - u * u) / g.dy
            } else {
                0.0
            };
            (q / g.dy * g.dy - model * g.dy).powi(2)
        })
        .sum::<f64>()
        / q.len() as f64)
        .sqrt();
    rms / qmax
}

fn report(what: &str, ps: &[PatchPressure]) {
    for p in ps {
        println!(
            "{what}: patches {:?}, N {:.0} N: p_max {:.0} MPa vs Hertz {:.0} MPa ({:+.1} %), area {:.1} mm² vs {:.1} mm², ellipse fill {:.3}, non-ellipticity {:.3}, {:.1} ms",
            p.patches,
            p.solution.normal_force_n,
            p.solution.p_max_pa / 1e6,
            p.hertz_p0_pa / 1e6,
            (p.solution.p_max_pa / p.hertz_p0_pa - 1.0) * 100.0,
            p.solution.area_m2 * 1e6,
            p.hertz_area_m2 * 1e6,
            ellipse_fill(p),
            non_ellipticity(&p.solution),
            p.solve_time_s * 1e3
        );
    }
}

#[test]
fn s1002_on_60e1_tread_and_flange_root() {
    let rail = || RailProfile::e60e1().inclined_by((1.0f64 / 40.0).atan());
    let load = 68_670.0;
    // where one smooth patch carries the wheel, its curvatures hardly change inside it and
    // the half-space solution is Hertz's
    for y in [-0.004, 0.003] {
        let ps = left_wheel(rail(), load, y);
        report(&format!("tread, shift {:+.1} mm", y * 1e3), &ps);
        assert_eq!(ps.len(), 1);
        let p = &ps[0];
        // the normal force: the vertical load over the cosine of a few degrees of contact angle
        assert!((p.solution.normal_force_n / load - 1.0).abs() < 0.01);
        assert!((p.solution.p_max_pa / p.hertz_p0_pa - 1.0).abs() < 0.03);
        assert!((p.solution.area_m2 / p.hertz_area_m2 - 1.0).abs() < 0.08);
        assert!(
            non_ellipticity(&p.solution) < 0.08,
            "non-ellipticity {}",
            non_ellipticity(&p.solution)
        );
    }
    // centred: the search finds two Hertz patches in one interpenetration zone (the tread's
    // curvature changes across it); on half-spaces they are one non-elliptic contact whose
    // maximum pressure exceeds Hertz's
    let ps = left_wheel(rail(), load, 0.0);
    report("tread, centred", &ps);
    assert_eq!(ps.len(), 1, "the two Hertz patches are one contact");
    assert_eq!(ps[0].patches.len(), 2);
    assert!(ps[0].solution.p_max_pa > 1.1 * ps[0].hertz_p0_pa);
    assert!(
        non_ellipticity(&ps[0].solution) > 0.1,
        "non-ellipticity {}",
        non_ellipticity(&ps[0].solution)
    );
    // the flange root, 6 mm: the curvature of the S1002 throat changes fast
    let ps = left_wheel(rail(), load, 0.006);
    report("flange root, shift +6.0 mm", &ps);
    let top = &ps[0];
    assert!(
        top.solution.p_max_pa > top.hertz_p0_pa,
        "flange root: not above Hertz"
    );
}

#[test]
fn contact_on_a_switch_blade_near_its_toe_is_not_hertzian() {
    // the blade 25 mm wide at the top (about 4 m from the toe of the turnout file's blade), cut
    // from the inclined 60E1 head with its 3 mm rounded edge; the wheel shifted 3 mm so that
    // it bears near that edge, where the rail's curvature jumps inside the patch
    let inc = (1.0f64 / 40.0).atan();
    let blade = || RailProfile::e60e1().inclined_by(inc).blade_section(0.025);
    // the peak sits where the blade's top meets its rounded edge (a jump of the curvature from
    // 1/300 m to 1/3 mm): its value depends on where the elements fall, the area converges
    let mut areas = Vec::new();
    for h in [2e-4, 1e-4, 5e-5] {
        let ps = left_wheel_at(blade(), 68_670.0, 0.003, h);
        report(
            &format!("blade 25 mm, shift +3 mm, {:.2} mm grid", h * 1e3),
            &ps,
        );
        let p = ps
            .iter()
            .max_by(|a, b| {
                a.solution
                    .normal_force_n
                    .total_cmp(&b.solution.normal_force_n)
            })
            .expect("a patch");
        assert!(p.solution.p_max_pa > 1.3 * p.hertz_p0_pa);
        let ne = non_ellipticity(&p.solution);
        assert!(ne > 0.1, "non-ellipticity {ne}");
        areas.push(p.solution.area_m2);
    }
    assert!((areas[2] / areas[1] - 1.0).abs() < 0.01, "{areas:?}");
}

#[test]
fn approach_prescribed_gives_hertzs_force_and_inverts_the_load_form() {
    use rapier_rail::contact::normal::half_space::solve_normal_approach;
    let (ac, bc) = (0.7, 2.2);
    let geom = HertzGeometry {
        a_curv: ac,
        b_curv: bc,
        e_star_pa: E_STAR,
    };
    let hz = geom.at_load(20_000.0);
    let h = hz.a_m.min(hz.b_m) / 40.0;
    let grid = || quadric(ac, bc, hz.a_m, hz.b_m, h);
    let by_load =
        solve_normal(grid(), 20_000.0, E_STAR, &PressureOptions::default()).expect("load");
    let by_approach =
        solve_normal_approach(grid(), hz.approach_m, E_STAR, &PressureOptions::default())
            .expect("approach");
    println!(
        "Hertz: N 20000 N at δ {:.3} µm; δ prescribed: N {:.1} N; N prescribed: δ {:.3} µm",
        hz.approach_m * 1e6,
        by_approach.normal_force_n,
        by_load.approach_m * 1e6
    );
    assert!((by_approach.normal_force_n / 20_000.0 - 1.0).abs() < 0.005);
    assert!((by_approach.approach_m / hz.approach_m - 1.0).abs() < 1e-6);
    // and the two forms agree with each other: the approach the load form found gives its load
    let back = solve_normal_approach(
        grid(),
        by_load.approach_m,
        E_STAR,
        &PressureOptions::default(),
    )
    .expect("approach");
    assert!(
        (back.normal_force_n / 20_000.0 - 1.0).abs() < 1e-3,
        "{}",
        back.normal_force_n
    );
}

#[test]
fn half_space_law_of_a_smooth_tread_point_is_hertzs() {
    // the law the time loop uses for conformal points, on a point where Hertz holds: the
    // same force at the same approach (the element size is the loop's 0.4 mm)
    use rapier_rail::contact::normal::half_space::half_space_law;
    let ws = WheelsetOnRails::standard(0.43, ContactModel::new(ContactMaterial::default()))
        .expect("pair");
    let c = ws
        .loaded_contact(-0.004, 0.0, 68_670.0, 30.0)
        .expect("contact");
    let pose = WheelsetPose::from_shift(-0.004, c.z_m, c.roll_rad, 0.0);
    let p = &c.patches[0][0];
    let law = half_space_law(
        &ws.wheel(Side::Left),
        &ws.rail(Side::Left),
        &pose,
        &p.point,
        ws.model.e_star_pa(),
        4e-4,
        p.hertz.approach_m,
    )
    .expect("law");
    println!(
        "at δ {:.1} µm: half-space {:.0} N, Hertz {:.0} N; a {:.2} / {:.2} mm, b {:.2} / {:.2} mm",
        p.hertz.approach_m * 1e6,
        law.normal_force_n,
        p.normal_force_n,
        law.a_m * 1e3,
        p.hertz.a_m * 1e3,
        law.b_m * 1e3,
        p.hertz.b_m * 1e3
    );
    assert!((law.normal_force_n / p.normal_force_n - 1.0).abs() < 0.03);
    assert!((law.a_m / p.hertz.a_m - 1.0).abs() < 0.1);
}
