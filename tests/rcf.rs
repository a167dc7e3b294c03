//! Rolling contact fatigue in the time loop: summary.json's `rcf` per wheel, the shakedown map
//! plot, the `[rail_steel]` table.
#![cfg(feature = "cli")]

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rapier-rail-rcf-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temporary directory");
    d
}

/// A 20 m run of the coach on rigid straight track with `extra` appended to the scenario.
fn run(dir: &Path, extra: &str) -> (bool, String, PathBuf) {
    let text = format!(
        "vehicle = {:?}\ntrack = {:?}\nrails = \"rigid\"\nspeed_kmh = 100.0\ndistance_m = 20.0\n{extra}",
        common::repo("urdf/coach.urdf").display().to_string(),
        common::repo("tracks/straight.toml").display().to_string(),
    );
    let file = dir.join("rcf.toml");
    std::fs::write(&file, text).expect("scenario");
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_rapier-rail"))
        .arg("simulate")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .output()
        .expect("runs");
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        out,
    )
}

fn summary(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("summary"))
        .expect("json")
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn fatigue_outputs_follow_the_static_hertz_contact() {
    let dir = scratch("r260");
    let (ok, err, out) = run(&dir, "");
    assert!(ok, "{err}");
    let s = summary(&out);
    // the static wheel's largest peak pressure, from `contact --zones` (the time loop's zone
    // patches; independent of the time loop)
    let static_n = 56_000.0 * rapier_rail::STANDARD_GRAVITY_M_S2 / 8.0;
    let c = Command::new(env!("CARGO_BIN_EXE_rapier-rail"))
        .args([
            "contact",
            "--load",
            &static_n.to_string(),
            "--radius",
            "0.43",
            "--zones",
            "--json",
        ])
        .output()
        .expect("contact");
    let c: serde_json::Value = serde_json::from_slice(&c.stdout).expect("contact json");
    let p0_static = c["wheels"][0]["patches"]
        .as_array()
        .expect("patches")
        .iter()
        .map(|p| f(&p["p0_pa"]))
        .fold(0.0, f64::max);
    let k = 480e6 / 3f64.sqrt();
    for w in s["wheels"].as_array().expect("wheels") {
        let r = &w["rcf"];
        assert!((f(&r["shear_yield_pa"]) - k).abs() < 1e-3, "{r}");
        // the largest load factor is the largest Hertz peak pressure over k (at the samples:
        // at most the every-step maximum, and on rigid straight track within 1e-3 of it)
        let lf = f(&r["load_factor_max"]);
        let ratio = lf * k / f(&w["p0_pa"]["max"]);
        assert!(ratio <= 1.0 + 1e-12 && ratio > 0.999, "{ratio}: {r}");
        assert!(
            (lf * k / p0_static - 1.0).abs() < 0.01,
            "{lf} vs {}",
            p0_static / k
        );
        // p0/k ≈ 2.3 with a small traction: always elastic; FI_surf = μ_t − k/p0 per patch lies
        // between −k/p0 of the most pressed patch and μ_t,max − k/p0,max
        assert_eq!(r["worst_region"], "elastic", "{r}");
        assert_eq!(f(&r["region_fractions"]["elastic"]), 1.0);
        // the wheel's steel (ER7: k = 520 MPa/√3): the same pressures over its k
        let wr = &w["wheel_rcf"];
        let kw = 520e6 / 3f64.sqrt();
        assert!((f(&wr["shear_yield_pa"]) - kw).abs() < 1e-3, "{wr}");
        assert!(
            (f(&wr["load_factor_max"]) * kw / (lf * k) - 1.0).abs() < 1e-12,
            "{wr}"
        );
        assert_eq!(wr["worst_region"], "elastic");
        let fi = f(&r["fi_surf_max"]);
        let mu = f(&r["traction_coefficient_max"]);
        assert!(
            fi < 0.0 && fi >= -1.0 / lf && fi <= mu - 1.0 / lf + 1e-12,
            "{r}"
        );
    }
    assert!(out.join("shakedown_map.png").exists());
    // a soft rail steel: the same contact beyond the shakedown limit (p0/k ≈ 7.7 > 4)
    let dir = scratch("soft");
    let (ok, err, out) = run(
        &dir,
        "[rail_steel]\nyield_stress_pa = 150e6\n[wheel_steel]\nshear_yield_pa = 1e8\n",
    );
    assert!(ok, "{err}");
    for w in summary(&out)["wheels"].as_array().expect("wheels") {
        let r = &w["rcf"];
        assert!(f(&r["load_factor_max"]) > 7.0, "{r}");
        assert_eq!(r["worst_region"], "plastic_shakedown", "{r}");
        assert_eq!(f(&w["wheel_rcf"]["shear_yield_pa"]), 1e8);
    }
    // a bad value names the file, the key and its line
    let dir = scratch("bad");
    let (ok, err, _) = run(&dir, "[rail_steel]\nyield_stress_pa = -1.0\n");
    assert!(
        !ok && err.contains("rcf.toml") && err.contains("yield_stress_pa"),
        "{err}"
    );
    assert!(err.contains("rcf.toml:7:"), "{err}");
    let (ok, err, _) = run(&dir, "[wheel_steel]\nshear_yield_pa = 0.0\n");
    assert!(
        !ok && err.contains("wheel_steel") && err.contains("shear_yield_pa"),
        "{err}"
    );
}
