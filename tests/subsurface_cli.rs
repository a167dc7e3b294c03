//! `rapier-rail pressure --subsurface`: the contract's fields, their consistency with each
//! other and with Hertz's scaling, the material options, and the study's switch-blade
//! contacts below the surface.
#![cfg(feature = "cli")]

mod common;

use common::run_cli as run;

fn patches(out: &str) -> Vec<serde_json::Value> {
    let json: serde_json::Value = serde_json::from_str(out).expect("json");
    json["wheels"]
        .as_array()
        .expect("wheels")
        .iter()
        .flat_map(|w| w["patches"].as_array().expect("patches").clone())
        .collect()
}

fn f(p: &serde_json::Value, key: &str) -> f64 {
    p[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing in {p}"))
}

#[test]
fn subsurface_fields_are_there_and_agree() {
    let dir = std::env::temp_dir().join(format!("rapier-rail-subsurface-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (ok, out, err) = run(&[
        "pressure",
        "--load",
        "12000",
        "--shift",
        "0.003",
        "--subsurface",
        "--out",
        dir.to_str().expect("utf-8 path"),
        "--json",
    ]);
    assert!(ok, "{err}");
    for p in patches(&out) {
        for key in [
            "max_von_mises_pa",
            "max_von_mises_depth_m",
            "max_orthogonal_shear_pa",
            "max_orthogonal_shear_depth_m",
            "plastic_area_m2",
            "first_yield_load_n",
            "fi_surf",
        ] {
            assert!(p[key].is_f64(), "{key} missing in {p}");
        }
        // the existing fields stay
        assert!(p["p_max_pa"].is_f64() && p["map"].is_string());
        let region = p["shakedown_region"].as_str().expect("region");
        assert!(
            [
                "elastic",
                "elastic_shakedown",
                "plastic_shakedown",
                "ratchetting"
            ]
            .contains(&region),
            "{region}"
        );
        // Ekberg's index from its parts; elastic below first yield
        let (pm, n) = (f(&p, "p_max_pa"), f(&p, "normal_force_n"));
        let k = f(&p, "shear_yield_pa");
        assert!((f(&p, "fi_surf") - (f(&p, "traction_coefficient") - k / pm)).abs() < 1e-12);
        if f(&p, "max_von_mises_pa") < f(&p, "yield_stress_pa") {
            assert_eq!(region, "elastic");
        }
        assert!(f(&p, "plastic_area_m2") >= 0.0 && f(&p, "first_yield_load_n") > 0.0);
        assert!(n > 0.0);
        let map = p["von_mises_map"].as_str().expect("a section with --out");
        assert!(std::path::Path::new(map).exists(), "{map}");
    }
    let _ = std::fs::remove_dir_all(&dir);
    // frictionless (no traction): a smooth tread patch close to Hertz, von Mises 0.55–0.63 p0
    // (elliptic Hertz, line to circle) below the surface, orthogonal shear 0.15–0.26 p0 (it
    // falls as the ellipse lengthens along the rolling direction: a/b ≈ 2 here), and
    // the first-yield load Hertz's scaling of the field (σ_vm ∝ N^(1/3)) to a few per cent
    let (ok, out, err) = run(&[
        "pressure",
        "--load",
        "12000",
        "--shift",
        "0.003",
        "--friction",
        "0",
        "--subsurface",
        "--json",
    ]);
    assert!(ok, "{err}");
    for p in patches(&out) {
        let (pm, n) = (f(&p, "p_max_pa"), f(&p, "normal_force_n"));
        assert_eq!(f(&p, "traction_coefficient"), 0.0);
        let vm = f(&p, "max_von_mises_pa") / pm;
        assert!((0.55..0.63).contains(&vm), "σ_vm / p_max = {vm}");
        assert!(f(&p, "max_von_mises_depth_m") > 1e-4);
        let tau = f(&p, "max_orthogonal_shear_pa") / pm;
        assert!((0.15..0.26).contains(&tau), "τ / p_max = {tau}");
        let scaled = n * (f(&p, "yield_stress_pa") / f(&p, "max_von_mises_pa")).powi(3);
        let fy = f(&p, "first_yield_load_n");
        assert!((fy / scaled - 1.0).abs() < 0.03, "{fy} vs {scaled}");
    }
}

#[test]
fn a_soft_steel_yields_and_its_pressure_is_bounded() {
    // a 250 MPa steel under the coach's wheel load: p_max ≈ 0.8 GPa > 2.8 σ_y = 700 MPa, so a
    // plastic area, first yield well below the load, and past the elastic region
    let (ok, out, err) = run(&[
        "pressure",
        "--load",
        "68670",
        "--subsurface",
        "--yield-stress",
        "250e6",
        "--json",
    ]);
    assert!(ok, "{err}");
    for p in patches(&out) {
        assert!(f(&p, "plastic_area_m2") > 0.0, "{p}");
        assert!(f(&p, "first_yield_load_n") < 0.5 * f(&p, "normal_force_n"));
        assert_ne!(p["shakedown_region"], "elastic");
        assert!((f(&p, "shear_yield_pa") - 250e6 / 3f64.sqrt()).abs() < 1.0);
    }
    // k given apart
    let (ok, out, _) = run(&[
        "pressure",
        "--load",
        "12000",
        "--subsurface",
        "--shear-yield",
        "3e8",
        "--json",
    ]);
    assert!(ok);
    assert_eq!(f(&patches(&out)[0], "shear_yield_pa"), 3e8);
    // bad material values name the option
    let (ok, _, err) = run(&[
        "pressure",
        "--load",
        "12000",
        "--subsurface",
        "--yield-stress=-1",
    ]);
    assert!(!ok && err.contains("--yield-stress"), "{err}");
}

#[test]
fn the_switch_blade_patch_yields_below_the_seeds_smallest_load() {
    // the seed's Figs 12–13: S1002 on a 24 mm switch blade at 12 kN. Its pressure exceeds
    // Hertz's by a third, and the patch yields below the load (the seed's conclusion: designs
    // on Hertz are unsafe there)
    use rapier_rail::app::scenario::study::{switch_pressure, SwitchPressureSpec};
    let dir = std::env::temp_dir().join(format!("rapier-rail-blade-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let spec = SwitchPressureSpec {
        loads_n: vec![12_000.0],
        top_width_m: 0.024,
        shift_m: 0.003,
        grid_m: 2e-4,
    };
    let points = switch_pressure(&spec, &dir).expect("blade");
    let p = &points[0];
    let s = p.subsurface.as_ref().expect("assessed below the surface");
    assert!(
        p.p_max_pa > 1.3 * p.hertz_p0_pa,
        "{} vs {}",
        p.p_max_pa,
        p.hertz_p0_pa
    );
    assert!(s.first_yield_load_n < 12_000.0, "{}", s.first_yield_load_n);
    assert!(s.max_von_mises_pa > s.yield_stress_pa);
    assert_ne!(s.shakedown_region, "elastic");
    let png = dir.join("switch_von_mises_12kN.png");
    assert!(png.exists(), "{}", png.display());
    // the blade's exact tangential solution: bounded by Coulomb, its stick and slip areas the
    // patch's, its traction map written
    let t = p
        .tangential
        .as_ref()
        .expect("the exact tangential solution");
    assert!(t.creep_force_x_n.hypot(t.creep_force_y_n) <= 0.3 * p.normal_force_n * (1.0 + 1e-9));
    assert!(((t.stick_area_m2 + t.slip_area_m2) / p.area_m2 - 1.0).abs() < 1e-9);
    assert!(image::open(dir.join("switch_traction_12kN.png")).is_ok());
    let _ = std::fs::remove_dir_all(&dir);
}
