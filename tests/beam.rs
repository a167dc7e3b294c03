//! The beam track against closed forms and an independent calculation.

use nalgebra::Complex;
use rapier_rail::track::banded::BandedSym;
use rapier_rail::track::beam::{Absorber, BeamLayer, Foundation, HhtAlpha, Link, Section};

const EI: f64 = 2.1e11 * 3038e-8; // 60E1, vertical bending
const MASS: f64 = 60.21;

fn winkler(k: f64, c: f64) -> Foundation {
    Foundation::Continuous {
        modulus_n_m2: k,
        damping_n_s_m2: c,
    }
}

#[test]
fn static_point_load_on_winkler_foundation() {
    let k = 4.69e7;
    let beta = (k / (4.0 * EI)).powf(0.25);
    let p = 1e5;
    let mut layer = BeamLayer::new(
        0.6,
        6,
        70,
        0.0,
        Section {
            ei_n_m2: EI,
            mass_per_m_kg: MASS,
        },
        None,
        winkler(k, 0.0),
    );
    let x0 = 21.0;
    layer.add_force(x0, p);
    layer.solve_static();
    let w0 = p * beta / (2.0 * k);
    let mut worst: f64 = 0.0;
    for (x, w) in layer.node_displacements() {
        let r = (x - x0).abs();
        if r > 6.0 {
            continue;
        }
        let exact = w0 * (-beta * r).exp() * ((beta * r).cos() + (beta * r).sin());
        worst = worst.max((w - exact).abs() / w0);
    }
    println!(
        "Winkler, P = {p} N: w(0) = {:.4} mm, largest error {:.4} % of w(0)",
        w0 * 1e3,
        worst * 100.0
    );
    assert!(worst < 0.01);
}

/// Zhai's ballasted track: pad, half sleeper, ballast, ballast mass, subgrade (per rail seat).
fn zhai() -> Foundation {
    Foundation::Discrete(vec![
        Link {
            stiffness_n_per_m: 6.5e7,
            damping_n_s_per_m: 7.5e4,
            mass_kg: 125.5,
        },
        Link {
            stiffness_n_per_m: 1.3775e8,
            damping_n_s_per_m: 5.88e4,
            mass_kg: 531.4,
        },
        Link {
            stiffness_n_per_m: 7.75e7,
            damping_n_s_per_m: 3.115e4,
            mass_kg: 0.0,
        },
    ])
}

/// Independent check: the same beam by finite differences on a 5 mm grid (EI w'''' + Σ k w δ = P δ),
/// a pentadiagonal system solved by banded Gaussian elimination written here.
fn finite_difference(
    length: f64,
    spacing: f64,
    k_eq: f64,
    x_load: f64,
    p: f64,
) -> impl Fn(f64) -> f64 {
    let h = 0.005;
    let n = (length / h).round() as usize + 1;
    let per = (spacing / h).round() as usize;
    // dense band storage a[i][j - i + 2], j in i-2..=i+2
    let mut a = vec![[0.0f64; 5]; n];
    let c = EI / h.powi(4);
    for (i, row) in a.iter_mut().enumerate() {
        // free ends: w'' = w''' = 0 via the standard modified stencils
        let stencil: [f64; 5] = if i == 0 {
            [0.0, 0.0, 1.0, -2.0, 1.0]
        } else if i == 1 {
            [0.0, -2.0, 5.0, -4.0, 1.0]
        } else if i == n - 2 {
            [1.0, -4.0, 5.0, -2.0, 0.0]
        } else if i == n - 1 {
            [1.0, -2.0, 1.0, 0.0, 0.0]
        } else {
            [1.0, -4.0, 6.0, -4.0, 1.0]
        };
        for (k, s) in stencil.iter().enumerate() {
            row[k] = c * s * h; // integrate over the cell: point forces act as P / h densities
        }
        if i % per == 0 {
            row[2] += k_eq;
        }
    }
    let mut rhs = vec![0.0; n];
    rhs[(x_load / h).round() as usize] = p;
    // Gaussian elimination in the band (no pivoting)
    for i in 0..n {
        let piv = a[i][2];
        for r in 1..=2 {
            if i + r >= n {
                break;
            }
            let f = a[i + r][2 - r] / piv;
            if f == 0.0 {
                continue;
            }
            for c2 in 0..=2 {
                if 2 + c2 < 5 && 2 - r + c2 < 5 {
                    a[i + r][2 - r + c2] -= f * a[i][2 + c2];
                }
            }
            rhs[i + r] -= f * rhs[i];
        }
    }
    let mut w = vec![0.0; n];
    for i in (0..n).rev() {
        let mut v = rhs[i];
        for c2 in 1..=2 {
            if i + c2 < n {
                v -= a[i][2 + c2] * w[i + c2];
            }
        }
        w[i] = v / a[i][2];
    }
    move |x: f64| w[(x / h).round() as usize]
}

#[test]
fn static_load_on_discrete_supports_matches_finite_differences() {
    let k_eq = 1.0 / (1.0 / 6.5e7 + 1.0 / 1.3775e8 + 1.0 / 7.75e7);
    for (label, x0) in [("above a sleeper", 18.0), ("mid-span", 18.3)] {
        let mut layer = BeamLayer::new(
            0.6,
            6,
            60,
            0.0,
            Section {
                ei_n_m2: EI,
                mass_per_m_kg: MASS,
            },
            None,
            zhai(),
        );
        layer.add_force(x0, 1e5);
        layer.solve_static();
        let fd = finite_difference(36.0, 0.6, k_eq, x0, 1e5);
        let w0 = fd(x0);
        let mut worst: f64 = 0.0;
        for (x, w) in layer.node_displacements() {
            if (x - x0).abs() > 5.0 {
                continue;
            }
            worst = worst.max((w - fd(x)).abs() / w0);
        }
        let (w_fe, _, _) = layer.at(x0);
        println!("discrete supports, load {label}: w = {:.4} mm (FE) vs {:.4} mm (FD); largest difference {:.3} % of w(0)", w_fe * 1e3, w0 * 1e3, worst * 100.0);
        assert!(worst < 0.01);
    }
}

/// Steady deflection under a load moving at speed v on the Winkler beam, from a run whose
/// window follows the load.
fn moving_load_deflection(k: f64, v: f64) -> f64 {
    let p = 1e5;
    let (spacing, per_bay) = (0.6, 6);
    let c = 2.0 * 0.005 * (k * MASS).sqrt(); // 0.5 % of critical: lets the start-up transient die
    let mut layer = BeamLayer::new(
        spacing,
        per_bay,
        100,
        -30.0,
        Section {
            ei_n_m2: EI,
            mass_per_m_kg: MASS,
        },
        None,
        winkler(k, c),
    );
    let dt = 0.25 * spacing / per_bay as f64 / v;
    let ramp = 2.5;
    let t_end = 5.0;
    let (mut t, mut sum, mut n) = (0.0, 0.0, 0);
    while t < t_end {
        let x = v * t;
        // keep the load in the middle of the window
        while x - layer.start_m > 30.0 {
            layer.shift(1);
        }
        let scale = (t / ramp).min(1.0);
        let s = scale * scale * (3.0 - 2.0 * scale);
        layer.add_force(x, p * s);
        layer.step(dt);
        t += dt;
        if t > t_end - 0.5 {
            sum += layer.at(v * t).0;
            n += 1;
        }
    }
    sum / n as f64
}

#[test]
fn moving_load_on_winkler_beam_matches_the_closed_form() {
    let k = 1e6;
    let beta = (k / (4.0 * EI)).powf(0.25);
    let v_cr = (4.0 * k * EI / (MASS * MASS)).powf(0.25);
    for alpha in [0.3, 0.5, 0.7, 0.9] {
        let w = moving_load_deflection(k, alpha * v_cr);
        let exact = 1e5 * beta / (2.0 * k * (1.0 - alpha * alpha).sqrt());
        println!("α = {alpha}: v = {:.1} m/s (v_cr {v_cr:.1}); w under the load {:.3} mm vs closed form {:.3} mm ({:+.2} %)", alpha * v_cr, w * 1e3, exact * 1e3, 100.0 * (w / exact - 1.0));
        assert!((w / exact - 1.0).abs() < 0.005);
    }
}

/// Receptance |w/F| at station x for frequency f, with a unit harmonic force at x.
fn receptance(layer: &BeamLayer, x: f64, f: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * f;
    let (k, m, c) = (layer.stiffness(), layer.mass(), layer.damping());
    let n = k.n();
    let mut a = BandedSym::<Complex<f64>>::zeros(n, k.bandwidth());
    for i in 0..n {
        for j in i..(i + k.bandwidth() + 1).min(n) {
            let v = Complex::new(k.get(i, j) - w * w * m.get(i, j), w * c.get(i, j));
            if v != Complex::new(0.0, 0.0) {
                a.add(i, j, v);
            }
        }
    }
    let node = ((x - layer.start_m) / layer.element_m()).round() as usize;
    let dof = layer.displacement_dof(node);
    let mut rhs = vec![Complex::new(0.0, 0.0); n];
    rhs[dof] = Complex::new(1.0, 0.0);
    a.factor().unwrap().solve(&mut rhs);
    rhs[dof].norm()
}

#[test]
fn pinned_pinned_resonance_at_the_sleeper_spacing_frequency() {
    let spacing = 0.6;
    let layer = BeamLayer::new(
        spacing,
        8,
        50,
        0.0,
        Section {
            ei_n_m2: EI,
            mass_per_m_kg: MASS,
        },
        None,
        zhai(),
    );
    // pinned–pinned: a half wave between sleepers, f = (π/L)² √(EI/m) / 2π
    let f_pp = (std::f64::consts::PI / spacing).powi(2) * (EI / MASS).sqrt()
        / (2.0 * std::f64::consts::PI);
    let (mid, above) = (15.3, 15.0);
    let freqs: Vec<f64> = (0..400).map(|i| 600.0 + i as f64 * 4.0).collect();
    let r_mid: Vec<f64> = freqs.iter().map(|&f| receptance(&layer, mid, f)).collect();
    let r_above: Vec<f64> = freqs
        .iter()
        .map(|&f| receptance(&layer, above, f))
        .collect();
    // above the sleeper the pinned–pinned mode has a node: no peak there
    let i_peak = r_mid
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap()
        .0;
    let ratio = r_mid[i_peak] / r_above[i_peak];
    let above_rises = r_above[i_peak] > r_above[i_peak - 5];
    println!("pinned–pinned: formula {f_pp:.0} Hz; mid-span receptance peak {:.0} Hz ({:+.1} %); there mid-span/above-sleeper = {ratio:.1}", freqs[i_peak], 100.0 * (freqs[i_peak] / f_pp - 1.0));
    assert!((freqs[i_peak] / f_pp - 1.0).abs() < 0.05);
    assert!(
        ratio > 5.0 && !above_rises,
        "the pinned–pinned mode shows above the sleeper"
    );
}

#[test]
fn moving_window_agrees_with_a_long_fixed_track() {
    // a wheel load at 350 km/h over Zhai's ballasted track: the window following the load
    // (60 m, shifted bay by bay) against a 150 m track that stays put
    let v = 350.0 / 3.6;
    let sec = Section {
        ei_n_m2: EI,
        mass_per_m_kg: MASS,
    };
    let mut moving = BeamLayer::new(0.6, 4, 100, -30.0, sec, None, zhai());
    let mut fixed = BeamLayer::new(0.6, 4, 250, -30.0, sec, None, zhai());
    let dt = 2.5e-4;
    let (mut t, mut worst, mut w_ref): (f64, f64, f64) = (0.0, 0.0, 0.0);
    while t < 0.9 {
        let x = v * t;
        while x - moving.start_m > 30.0 {
            moving.shift(1);
        }
        let s = (t / 0.3).min(1.0);
        let p = 1e5 * s * s * (3.0 - 2.0 * s);
        moving.add_force(x, p);
        fixed.add_force(x, p);
        moving.step(dt);
        fixed.step(dt);
        t += dt;
        let (a, b) = (moving.at(v * t).0, fixed.at(v * t).0);
        worst = worst.max((a - b).abs());
        w_ref = w_ref.max(b.abs());
    }
    println!("moving 60 m window vs fixed 150 m track at 350 km/h: largest difference {:.2e} m of {:.3} mm", worst, w_ref * 1e3);
    assert!(worst < 1e-3 * w_ref);
}

#[test]
fn trapezoidal_rule_conserves_energy_and_hht_alpha_barely_damps_the_low_frequencies() {
    let sec = Section {
        ei_n_m2: EI,
        mass_per_m_kg: MASS,
    };
    // a smooth 10 m bump of load held for 10 ms, then the rail vibrates freely for 0.2 s
    let run = |integrator: HhtAlpha| {
        let mut layer = BeamLayer::new(0.6, 6, 40, 0.0, sec, None, winkler(4.69e7, 0.0));
        layer.integrator = integrator;
        layer.set_absorber(Absorber {
            length_m: 0.0,
            omega_rad_s: 0.0,
        });
        let dt = 2.5e-4;
        for i in 0..840 {
            if i < 40 {
                for j in 0..=100 {
                    let x = 7.0 + 0.1 * j as f64;
                    let s = (std::f64::consts::PI * j as f64 / 100.0).sin();
                    layer.add_force(x, 1e4 * s * s);
                }
            }
            layer.step(dt);
        }
        layer.energy_j()
    };
    let energy_after_release = |integrator: HhtAlpha| {
        let mut layer = BeamLayer::new(0.6, 6, 40, 0.0, sec, None, winkler(4.69e7, 0.0));
        layer.integrator = integrator;
        layer.set_absorber(Absorber {
            length_m: 0.0,
            omega_rad_s: 0.0,
        });
        let mut e = 0.0;
        for i in 0..42 {
            if i < 40 {
                for j in 0..=100 {
                    let s = (std::f64::consts::PI * j as f64 / 100.0).sin();
                    layer.add_force(7.0 + 0.1 * j as f64, 1e4 * s * s);
                }
            }
            layer.step(2.5e-4);
            e = layer.energy_j();
        }
        e
    };
    let (e0, e1) = (
        energy_after_release(HhtAlpha::TRAPEZOIDAL),
        run(HhtAlpha::TRAPEZOIDAL),
    );
    let (f0, f1) = (
        energy_after_release(HhtAlpha { rho_inf: 0.9 }),
        run(HhtAlpha { rho_inf: 0.9 }),
    );
    // the numerical damping as a damping ratio of the motion near the foundation's cut-off
    // frequency √(k/m): E ∝ exp(−2 ζ ω t)
    let omega = (4.69e7f64 / MASS).sqrt();
    let zeta = (f0 / f1).ln() / (2.0 * omega * 0.2);
    println!("free rail, 0.2 s: trapezoidal {e0:.6} J -> {e1:.6} J; HHT-α ρ∞ = 0.9 {f0:.6} J -> {f1:.6} J ({:.3} % lost: numerical damping ratio {zeta:.1e} at {:.0} Hz, against 0.05–0.3 for a track)", 100.0 * (1.0 - f1 / f0), omega / (2.0 * std::f64::consts::PI));
    assert!((e1 / e0 - 1.0).abs() < 1e-9);
    assert!(f1 < f0 && zeta < 1e-3);
}

/// A varying section answers its loads from responses solved once per factorisation and kept
/// (src/track/beam/columns.rs); with the "varying" table constant it must move exactly as the
/// same rail without a table (periodic responses, or a solve), under a load running along it.
#[test]
fn kept_responses_of_a_varying_section_equal_the_uniform_rails_solve() {
    use rapier_rail::track::beam::SectionTable;
    let sec = Section {
        ei_n_m2: EI,
        mass_per_m_kg: MASS,
    };
    let table = SectionTable {
        x_m: vec![-100.0, 100.0],
        sections: vec![sec, sec],
    };
    let mut plain = BeamLayer::new(0.6, 3, 60, -18.0, sec, None, zhai());
    let mut varying = BeamLayer::new(0.6, 3, 60, -18.0, sec, Some(table), zhai());
    let (dt, v) = (2.5e-4, 50.0);
    for step in 0..400 {
        let x = -3.0 + v * dt * step as f64;
        for layer in [&mut plain, &mut varying] {
            layer.predict(dt);
            layer.add_force(x, -1e5);
            layer.add_force(x - 2.5, -1e5);
        }
        let (cp, cv) = (
            plain.one_step_compliance_at(x, x - 2.5),
            varying.one_step_compliance_at(x, x - 2.5),
        );
        assert!((cp - cv).abs() <= 1e-9 * cp.abs(), "{cp} vs {cv}");
        plain.step(dt);
        varying.step(dt);
    }
    let (a, b) = (plain.node_displacements(), varying.node_displacements());
    let peak = a.iter().fold(0.0f64, |m, (_, w)| m.max(w.abs()));
    let worst = a
        .iter()
        .zip(&b)
        .fold(0.0f64, |m, ((_, p), (_, q))| m.max((p - q).abs()));
    println!("kept responses: largest difference {worst:.3e} m of {peak:.3e} m");
    assert!(peak > 1e-4 && worst < 1e-9 * peak, "{worst} of {peak}");
}
