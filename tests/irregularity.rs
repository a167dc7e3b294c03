//! Track irregularities: the random profiles' spectra against ORE B176, measured files, and
//! the coach's response on a twisted track against the closed form of the bogie's twist.

mod common;

use std::f64::consts::PI;
use std::path::Path;

use rapier_rail::prelude::*;
use rapier_rail::track::irregularity::{
    read_profile, Irregularity, IrregularitySpec, Profile1d, Spectrum,
};

/// One-sided PSD estimate [unit²/(rad/m)] at angular wavenumber Ω of samples `v` at spacing
/// `dx`, averaged over Hann-windowed half-overlapping segments of `seg` samples (Welch):
/// S = |Σ x w e^{−iΩx} dx|² / (π Σ w² dx).
fn welch(v: &[f64], dx: f64, seg: usize, omega: f64) -> f64 {
    let (mut acc, mut count) = (0.0, 0.0);
    let mut start = 0;
    while start + seg <= v.len() {
        let (mut re, mut im, mut w2) = (0.0, 0.0, 0.0);
        for j in 0..seg {
            let x = (start + j) as f64 * dx;
            let w = 0.5 * (1.0 - (2.0 * PI * j as f64 / seg as f64).cos());
            let y = v[start + j] * w;
            let (sn, cs) = (omega * x).sin_cos();
            re += y * cs * dx;
            im -= y * sn * dx;
            w2 += w * w * dx;
        }
        acc += (re * re + im * im) / (PI * w2);
        count += 1.0;
        start += seg / 2;
    }
    acc / count
}

#[test]
fn random_profiles_have_the_ore_b176_spectra() {
    let spec = IrregularitySpec {
        spectrum: Some(Spectrum::OreB176High),
        seed: 3,
        wavelength_min_m: 1.0,
        wavelength_max_m: 120.0,
        fade_in_m: 0.0,
        ..Default::default()
    };
    let (from, to) = (0.0, 8000.0);
    let irr = Irregularity::build(&spec, from, to, Path::new(".")).expect("build");
    let s = Spectrum::OreB176High;
    let dx = 0.1;
    let xs: Vec<f64> = (0..((to - from) / dx) as usize)
        .map(|i| from + i as f64 * dx)
        .collect();
    let rails: Vec<_> = xs
        .iter()
        .map(|&x| (irr.rail(0, x), irr.rail(1, x)))
        .collect();
    let vertical: Vec<f64> = rails
        .iter()
        .map(|(l, r)| 0.5 * (l.vertical_m + r.vertical_m))
        .collect();
    let alignment: Vec<f64> = rails.iter().map(|(l, _)| l.lateral_m).collect();
    let cross: Vec<f64> = rails
        .iter()
        .map(|(l, r)| (l.vertical_m - r.vertical_m) / (2.0 * 0.75))
        .collect();
    // Welch estimates averaged over a band of wavenumbers around each centre (one random-phase
    // realisation scatters from bin to bin; the band mean much less)
    for &(lambda, seg_m) in &[
        (50.0, 400.0),
        (20.0, 200.0),
        (8.0, 100.0),
        (3.0, 50.0),
        (1.5, 25.0),
    ] {
        let seg = (seg_m / dx) as usize;
        let w0: f64 = 2.0 * PI / lambda;
        let ws: Vec<f64> = (0..8).map(|i| w0 * (0.85 + 0.3 * i as f64 / 7.0)).collect();
        let ratio = |v: &[f64], model: &dyn Fn(f64) -> f64| {
            ws.iter().map(|&w| welch(v, dx, seg, w)).sum::<f64>()
                / ws.iter().map(|&w| model(w)).sum::<f64>()
        };
        let v = ratio(&vertical, &|w| s.vertical(w));
        let a = ratio(&alignment, &|w| s.lateral(w));
        let c = ratio(&cross, &|w| s.cross_level(w));
        println!("λ = {lambda} m: estimate / ORE B176: vertical {v:.3}, alignment {a:.3}, cross level {c:.3}");
        for (r, what) in [(v, "vertical"), (a, "alignment"), (c, "cross level")] {
            assert!(
                (r - 1.0).abs() < 0.2,
                "λ = {lambda} m, {what}: PSD ratio {r:.3}"
            );
        }
    }
    // and the variance of the vertical level: the closed-form integral over the band
    let var = vertical.iter().map(|z| z * z).sum::<f64>() / vertical.len() as f64;
    let exact = s.vertical_variance_m2(2.0 * PI / 120.0, 2.0 * PI);
    println!(
        "vertical σ {:.3} mm, closed form {:.3} mm",
        var.sqrt() * 1e3,
        exact.sqrt() * 1e3
    );
    assert!(
        (var / exact - 1.0).abs() < 0.1,
        "variance {var:.4e} vs {exact:.4e}"
    );
}

#[test]
fn measured_files_are_read_and_bad_lines_named() {
    let dir = std::env::temp_dir().join(format!("rapier-rail-irr-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let good = dir.join("level.csv");
    std::fs::write(
        &good,
        "# measured level\ndistance_m,level_mm\n0, 0\n10, 2\n20, -1\n30, 0\n",
    )
    .expect("write");
    let p = read_profile(&good, 1e-3).expect("reads");
    let knots: Vec<(f64, f64)> = p.knots().collect();
    assert_eq!(knots.len(), 4);
    assert!((p.at(10.0).0 - 0.002).abs() < 1e-15 && (p.at(20.0).0 + 0.001).abs() < 1e-15);
    // the slope at a knot: the central difference
    assert!((p.at(10.0).1 - (-0.001 - 0.0) / 20.0).abs() < 1e-12);
    assert_eq!(p.at(40.0), (0.0, 0.0));
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "0, 0\n10, 1\n5, 2\n").expect("write");
    let e = read_profile(&bad, 1.0)
        .expect_err("not ascending")
        .to_string();
    assert!(
        e.contains("bad.csv:3") && e.contains("does not increase"),
        "{e}"
    );
    std::fs::write(&bad, "0, 0\n10, x\n").expect("write");
    let e = read_profile(&bad, 1.0)
        .expect_err("not a number")
        .to_string();
    assert!(e.contains("bad.csv:2"), "{e}");
    let e = read_profile(&dir.join("nope.csv"), 1.0)
        .expect_err("missing")
        .to_string();
    assert!(e.contains("nope.csv"), "{e}");
    // through a spec, relative to the scenario's directory
    let spec = IrregularitySpec {
        spectrum: None,
        vertical_file: Some("level.csv".into()),
        scale: 1e-3,
        fade_in_m: 0.0,
        ..Default::default()
    };
    let irr = Irregularity::build(&spec, 0.0, 30.0, &dir).expect("build");
    assert!((irr.rail(0, 10.0).vertical_m - 0.002).abs() < 1e-15);
    assert_eq!(irr.rail(1, 10.0).lateral_m, 0.0);
}

/// A cross-level ramp: θ = 0 before `x0`, growing by `g` rad/m over `len`, constant after.
fn twist(x0: f64, len: f64, g: f64) -> Irregularity {
    let xs: Vec<f64> = (0..=200)
        .map(|i| x0 - 20.0 + i as f64 * (len + 40.0) / 200.0)
        .collect();
    let th: Vec<f64> = xs.iter().map(|&x| g * (x - x0).clamp(0.0, len)).collect();
    Irregularity {
        cross_level: Profile1d::from_points(xs, th),
        ..Default::default()
    }
}

#[test]
fn wheel_loads_on_a_twisted_track_match_the_bogie_twist_closed_form() {
    // A bogie with a stiff primary suspension on a twist: the two wheelsets roll by θ₁ and θ₂,
    // the bogie frame by their mean (secondary roll stiffness 0.4 % of the primary's, left
    // out), so each primary pair twists by ±(θ₁ − θ₂)/2 and the wheels' load changes by
    //   ΔQ = k_z y_p² (θ₁ − θ₂) / (2 b₀)
    // with k_z the primary vertical stiffness per spring, y_p its lateral position and b₀ half
    // the distance of the contact points (0.75 m). Contact compliance in series takes about
    // 2 % off (Hertz roll stiffness 2 k_H b₀² ≈ 1.9e9 N·m/rad against 2 k_z y_p² = 3.7e7).
    let coach = common::coach();
    let (kz, yp, b0) = (2.8e7, 0.813, 0.75);
    let g = 2e-4; // rad/m: 0.3 mm of cross level per metre
    let x0 = 60.0;
    let track = Track::straight(Level).with_irregularity(twist(x0, 60.0, g));
    let mut world = RailWorld::new(track, 2.5e-4).expect("world");
    let h = world
        .add_vehicle(
            &coach,
            VehiclePlacement::at_m(30.0)
                .speed_m_s(5.0)
                .without_colliders(),
        )
        .expect("coach");
    let mut samples: Vec<(f64, f64)> = Vec::new(); // (ΔQ wheelset 1, ΔQ wheelset 2)
    world
        .run_until(14.0, |w| {
            let v = w.rail.vehicle(h).expect("vehicle");
            let ws: Vec<_> = v.contact_wheelsets().iter().collect();
            let (a, b) = (ws[0], ws[1]);
            // both wheelsets of the front bogie well inside the ramp
            if a.station_m() > x0 + 10.0 && b.station_m() > x0 + 5.0 && a.station_m() < x0 + 55.0 {
                let d = |q: [f64; 2]| 0.5 * (q[0] - q[1]);
                samples.push((d(a.wheel_loads_n()), d(b.wheel_loads_n())));
            }
        })
        .expect("stable");
    assert!(samples.len() > 1000, "{} samples", samples.len());
    let n = samples.len() as f64;
    let (d1, d2) = (
        samples.iter().map(|s| s.0).sum::<f64>() / n,
        samples.iter().map(|s| s.1).sum::<f64>() / n,
    );
    let expected = kz * yp * yp * (g * 2.7) / (2.0 * b0);
    // the twist loads the two wheelsets oppositely; on top, both carry the same shift of load
    // onto the lower rail from the cross level itself (the vehicle leans: gravity's lateral
    // component), which the antisymmetric part leaves out
    let (twist_part, lean_part) = (0.5 * (d1 - d2), 0.5 * (d1 + d2));
    println!(
        "ΔQ: wheelset 1 {d1:.1} N, wheelset 2 {d2:.1} N: twist ±{twist_part:.1} N (closed form \
         ±{expected:.1} N), lean {lean_part:.1} N"
    );
    assert!(
        (twist_part / expected - 1.0).abs() < 0.04,
        "twist ΔQ {twist_part:.1} N vs {expected:.1} N"
    );
    // the lean: towards the lower (right) rail
    assert!(
        lean_part < 0.0 && lean_part.abs() < 0.5 * expected,
        "lean {lean_part:.1} N"
    );
}
