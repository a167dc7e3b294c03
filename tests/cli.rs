//! The command line's contract outputs.
// the command line and the scenario runner are the application (feature `cli`)
#![cfg(feature = "cli")]

mod common;

use common::run_cli as run;

#[test]
fn contact_json_has_the_contract_fields() {
    let (ok, out, err) = run(&["contact", "--load", "12000", "--json"]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let wheels = json["wheels"].as_array().unwrap();
    assert_eq!(wheels.len(), 2);
    assert_eq!(wheels[0]["side"], "left");
    assert_eq!(wheels[1]["side"], "right");
    for w in wheels {
        let patches = w["patches"].as_array().unwrap();
        assert!(!patches.is_empty());
        for p in patches {
            for key in [
                "y_track_m",
                "y_rail_m",
                "s_wheel_m",
                "contact_angle_rad",
                "rolling_radius_m",
                "normal_force_n",
                "a_m",
                "b_m",
                "p0_pa",
                "creepage_x",
                "creepage_y",
                "spin_1pm",
                "creep_force_x_n",
                "creep_force_y_n",
                "x_track_m",
            ] {
                assert!(p[key].is_number(), "missing {key}");
            }
        }
        // the vertical forces of each wheel add up to the load
        let fz: f64 = patches
            .iter()
            .map(|p| p["force_track_n"][2].as_f64().unwrap())
            .sum();
        assert!((fz / 12_000.0 - 1.0).abs() < 1e-6);
    }
    // the tread datum of the left wheel is at +0.750 m: the contact is a few mm from it
    let y = wheels[0]["patches"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["y_track_m"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!((y - 0.75).abs() < 0.01, "{y}");
}

#[test]
fn contact_with_shift_yaw_and_options() {
    let (ok, out, err) = run(&[
        "contact",
        "--load",
        "60000",
        "--shift",
        "0.003",
        "--yaw",
        "-0.002",
        "--speed",
        "20",
        "--friction",
        "0.35",
        "--gauge",
        "1.437",
        "--flange-back",
        "1.360",
        "--radius",
        "0.45",
        "--youngs",
        "2.0e11",
        "--poisson",
        "0.3",
        "--json",
    ]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let p = &json["wheels"][0]["patches"][0];
    // yawed wheelset: lateral creepage, bounded creep force
    assert!(p["creepage_y"].as_f64().unwrap().abs() > 1e-4);
    let f = p["creep_force_x_n"]
        .as_f64()
        .unwrap()
        .hypot(p["creep_force_y_n"].as_f64().unwrap());
    assert!(f <= 0.35 * p["normal_force_n"].as_f64().unwrap() + 1e-6);
}

#[test]
fn conicity_json_has_the_contract_fields() {
    let (ok, out, err) = run(&["conicity", "--json"]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let a = json["amplitude_m"].as_array().unwrap();
    let c = json["conicity"].as_array().unwrap();
    assert_eq!(a.len(), c.len());
    assert!(a.len() > 50);
    assert!(c.iter().all(|v| v.as_f64().unwrap() > 0.0));
    // a 1:20 cone: conicity near 0.05
    let (ok, out, _) = run(&["conicity", "--wheel", "CONE1:20", "--json"]);
    assert!(ok);
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let c0 = json["conicity"][10].as_f64().unwrap();
    assert!((c0 - 0.05).abs() < 0.005, "{c0}");
}

#[test]
fn bad_profile_inputs_are_errors_not_panics() {
    let dir = std::env::temp_dir().join(format!("rapier-rail-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "y,z\n0,0\n1,1\nx,2\n3,3\n").unwrap();
    let (ok, _, err) = run(&[
        "contact",
        "--load",
        "1e4",
        "--wheel",
        bad.to_str().unwrap(),
        "--json",
    ]);
    assert!(!ok);
    assert!(
        err.contains("bad.csv:4") && !err.contains("panicked"),
        "{err}"
    );
    let (ok, _, err) = run(&["contact", "--load", "-5", "--json"]);
    assert!(!ok && err.contains("--load"), "{err}");
    let (ok, _, err) = run(&[
        "contact",
        "--load",
        "1e4",
        "--rail",
        "no_such_rail",
        "--json",
    ]);
    assert!(!ok && err.contains("no_such_rail"), "{err}");
    let (ok, _, err) = run(&["conicity", "--gauge", "NaN", "--json"]);
    assert!(!ok && !err.contains("panicked"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Steady deflection under a load P moving at v on a damped Winkler beam (EI, m, k, c), from
/// the moving-frame Fourier integral w(0) = (1/π) ∫₀^∞ Re P / (EI κ⁴ − m v² κ² + k − i c v κ) dκ
/// (Simpson's rule): the independent reference for `rapier-rail track`.
fn damped_winkler_deflection(p: f64, v: f64, ei: f64, m: f64, k: f64, c: f64) -> f64 {
    let beta = (k / (4.0 * ei)).powf(0.25);
    let (kmax, n) = (60.0 * beta, 200_000);
    let h = kmax / n as f64;
    let f = |q: f64| {
        let re = ei * q.powi(4) - m * v * v * q * q + k;
        let im = -c * v * q;
        re / (re * re + im * im)
    };
    let mut s = f(0.0) + f(kmax);
    for i in 1..n {
        s += f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    p * s * h / 3.0 / std::f64::consts::PI
}

#[test]
fn track_json_has_the_contract_fields_and_matches_the_moving_load_closed_form() {
    let file = common::repo("tracks/straight.toml");
    let file = file.to_str().unwrap();
    // the smeared Zhai supports: stiffness and damping in series, per metre
    let series = |v: [f64; 3]| 1.0 / v.iter().map(|x| 1.0 / x).sum::<f64>();
    let k = series([6.5e7, 1.3775e8, 7.75e7]) / 0.6;
    let c = series([7.5e4, 5.88e4, 3.115e4]) / 0.6;
    let (ei, m) = (2.1e11 * 3038e-8, 60.21);
    let v_cr = (4.0 * k * ei / (m * m)).powf(0.25);
    for alpha in [0.0, 0.3, 0.5, 0.7] {
        let v_kmh = alpha * v_cr * 3.6;
        let (ok, out, err) = run(&[
            "track",
            "--track",
            file,
            "--load",
            "100000",
            "--speed-kmh",
            &v_kmh.to_string(),
            "--foundation",
            "continuous",
            "--json",
        ]);
        assert!(ok, "{err}");
        let json: serde_json::Value = serde_json::from_str(&out).unwrap();
        for key in [
            "deflection_under_load_m",
            "critical_speed_m_s",
            "ei_n_m2",
            "mass_per_m_kg",
            "foundation_modulus_n_m2",
        ] {
            assert!(
                json[key].as_f64().is_some_and(f64::is_finite),
                "{key} in {out}"
            );
        }
        assert!((json["ei_n_m2"].as_f64().unwrap() / ei - 1.0).abs() < 1e-9);
        assert!((json["mass_per_m_kg"].as_f64().unwrap() / m - 1.0).abs() < 1e-9);
        assert!((json["foundation_modulus_n_m2"].as_f64().unwrap() / k - 1.0).abs() < 1e-9);
        assert!((json["critical_speed_m_s"].as_f64().unwrap() / v_cr - 1.0).abs() < 1e-9);
        let w = json["deflection_under_load_m"].as_f64().unwrap();
        let exact = damped_winkler_deflection(1e5, alpha * v_cr, ei, m, k, c);
        let undamped = 1e5 * (k / (4.0 * ei)).powf(0.25) / (2.0 * k * (1.0 - alpha * alpha).sqrt());
        println!(
            "α = {alpha}: v = {:.0} km/h; w = {:.4} mm, damped closed form {:.4} mm ({:+.2} %), undamped {:.4} mm",
            v_kmh,
            w * 1e3,
            exact * 1e3,
            100.0 * (w / exact - 1.0),
            undamped * 1e3
        );
        assert!((w / exact - 1.0).abs() < 0.01);
    }
    // at and above the critical speed: a clear error
    let (ok, _, err) = run(&[
        "track",
        "--track",
        file,
        "--load",
        "1e5",
        "--speed-kmh",
        &(1.01 * v_cr * 3.6).to_string(),
        "--foundation",
        "continuous",
    ]);
    assert!(
        !ok && err.contains("critical speed") && err.contains("straight.toml"),
        "{err}"
    );
    let (ok, _, err) = run(&[
        "track",
        "--track",
        file,
        "--load",
        "-5",
        "--speed-kmh",
        "100",
    ]);
    assert!(!ok && err.contains("load"), "{err}");
}

#[test]
fn pressure_json_has_the_contract_fields_and_writes_maps() {
    let dir = std::env::temp_dir().join(format!("rapier-rail-pressure-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (ok, out, err) = run(&[
        "pressure",
        "--load",
        "12000",
        "--shift",
        "0.003",
        "--grid",
        "0.25e-3",
        "--out",
        dir.to_str().expect("utf-8 path"),
        "--json",
    ]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let wheels = json["wheels"].as_array().unwrap();
    assert_eq!(wheels.len(), 2);
    assert_eq!(wheels[0]["side"], "left");
    for w in wheels {
        let patches = w["patches"].as_array().unwrap();
        assert!(!patches.is_empty());
        for p in patches {
            for key in [
                "normal_force_n",
                "area_m2",
                "p_max_pa",
                "hertz_p0_pa",
                "hertz_area_m2",
                "centre_y_track_m",
                "solve_time_s",
            ] {
                assert!(p[key].is_f64(), "{key} missing in {p}");
            }
            // single smooth tread patches at 3 mm: close to Hertz
            let r = p["p_max_pa"].as_f64().unwrap() / p["hertz_p0_pa"].as_f64().unwrap();
            assert!((r - 1.0).abs() < 0.05, "p_max / p0 = {r}");
            let map = p["map"].as_str().expect("a map with --out");
            assert!(std::path::Path::new(map).exists(), "{map}");
        }
    }
    // on a switch blade 24 mm wide (the seed's Figs 12–13): the patch is cut by the blade's
    // rounded edge and the pressure rises above Hertz's
    let (ok, out, err) = run(&[
        "pressure",
        "--load",
        "12000",
        "--shift",
        "0.003",
        "--radius",
        "0.43",
        "--blade-width",
        "0.024",
        "--json",
    ]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let p = &json["wheels"][0]["patches"][0];
    let r = p["p_max_pa"].as_f64().unwrap() / p["hertz_p0_pa"].as_f64().unwrap();
    assert!(r > 1.3, "blade: p_max / p0 = {r}");
    // bad grid
    let (ok, _, err) = run(&["pressure", "--load", "12000", "--grid", "0"]);
    assert!(!ok && err.contains("--grid"), "{err}");
}

#[test]
fn contact_with_conformal_laws_changes_nothing_on_a_smooth_tread() {
    // the half-space laws apply to conformal points only: a centred-ish tread contact (B > A/2)
    // gives the same patches
    let a = run(&["contact", "--load", "12000", "--shift", "0.003", "--json"]);
    let b = run(&[
        "contact",
        "--load",
        "12000",
        "--shift",
        "0.003",
        "--conformal",
        "--json",
    ]);
    assert!(a.0 && b.0, "{} {}", a.2, b.2);
    assert_eq!(a.1, b.1);
}

#[test]
fn contact_with_zone_patches_carries_the_load_on_the_whole_zone() {
    // S1002 on 60E1 1:40 centred: two gap minima in one interpenetration zone, flat across
    // (tests/zone.rs checks it against the half-space solution). Both searches carry the
    // load; the zone's equivalent ellipse is wider than the Hertz point's (B 0.32 against 0.38)
    let summary = |out: &str| -> (f64, f64) {
        let json: serde_json::Value = serde_json::from_str(out).expect("json");
        let patches = json["wheels"][0]["patches"]
            .as_array()
            .expect("patches")
            .clone();
        let fz: f64 = patches
            .iter()
            .map(|p| p["force_track_n"][2].as_f64().expect("force_track_n"))
            .sum();
        let main = patches
            .iter()
            .max_by(|a, b| {
                let f = |p: &serde_json::Value| p["normal_force_n"].as_f64().unwrap_or(0.0);
                f(a).total_cmp(&f(b))
            })
            .expect("a patch");
        (fz, main["b_m"].as_f64().expect("b_m"))
    };
    let a = run(&["contact", "--load", "68670", "--json"]);
    let b = run(&["contact", "--load", "68670", "--zones", "--json"]);
    assert!(a.0 && b.0, "{} {}", a.2, b.2);
    let ((fa, ba), (fb, bb)) = (summary(&a.1), summary(&b.1));
    println!(
        "points: {fa:.1} N, main b = {:.2} mm; zones: {fb:.1} N, main b = {:.2} mm",
        ba * 1e3,
        bb * 1e3
    );
    assert!((fa / 68670.0 - 1.0).abs() < 1e-6 && (fb / 68670.0 - 1.0).abs() < 1e-6);
    assert!(bb > ba, "zones {bb} vs points {ba}");
}

#[test]
fn climb_json_has_the_contract_fields_and_follows_nadal() {
    let (ok, out, err) = run(&[
        "climb",
        "--load",
        "50000",
        "--yaw",
        "0.01",
        "--friction",
        "0.3",
        "--json",
    ]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(json["climbed"], true);
    for key in [
        "y_q_at_climb",
        "nadal_limit",
        "max_contact_angle_rad",
        "lateral_force_at_climb_n",
    ] {
        assert!(json[key].is_number(), "missing {key}");
    }
    let lift = json["wheel_lift_m"].as_array().expect("wheel_lift_m");
    assert_eq!(lift.len(), 2);
    // Nadal at the S1002 flange's 70°: (tan 70° − 0.3)/(1 + 0.3 tan 70°) = 1.342
    let nadal = json["nadal_limit"].as_f64().unwrap();
    assert!((nadal - 1.342).abs() < 0.002, "{nadal}");
    let yq = json["y_q_at_climb"].as_f64().unwrap();
    assert!(yq > 0.995 * nadal && yq < 1.05 * nadal, "{yq}");
    // a yawed wheelset pushed into the flange: the yawed contact leads the axle
    let (ok, out, _) = run(&[
        "contact", "--load", "10000", "--shift", "0.0065", "--yaw", "0.0156", "--json",
    ]);
    assert!(ok);
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let flange = json["wheels"][0]["patches"]
        .as_array()
        .unwrap()
        .iter()
        .max_by(|a, b| {
            a["contact_angle_rad"]
                .as_f64()
                .unwrap()
                .total_cmp(&b["contact_angle_rad"].as_f64().unwrap())
        })
        .cloned()
        .unwrap();
    assert!(flange["contact_angle_rad"].as_f64().unwrap() > 1.0);
    assert!(flange["x_track_m"].as_f64().unwrap().abs() > 2e-3);
}

#[test]
fn statics_json_has_the_contract_fields_and_carries_the_weight() {
    let urdf = common::repo("urdf/coach.urdf");
    let (ok, out, err) = run(&["statics", urdf.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let model = common::coach();
    let g = rapier_rail::STANDARD_GRAVITY_M_S2;
    let weight = model.total_mass_kg() * g;
    // the wheels carry the weight
    let loads = common::total_wheel_load(&json);
    assert!((loads / weight - 1.0).abs() < 1e-6, "{loads} vs {weight}");
    // the secondary springs carry the carbody, the primary ones everything above the axles
    let mass = |name: &str| model.bodies[model.body_index(name).unwrap()].mass_kg;
    let wheelsets: f64 = (1..=4).map(|i| mass(&format!("wheelset_{i}"))).sum();
    let elements = json["elements"].as_array().unwrap();
    let fz = |prefix: &str| -> f64 {
        elements
            .iter()
            .filter(|e| e["name"].as_str().unwrap().starts_with(prefix))
            .map(|e| {
                assert_eq!(e["deflection_m"].as_array().unwrap().len(), 3);
                e["force_n"][2].as_f64().unwrap().abs()
            })
            .sum()
    };
    assert!((fz("secondary") / (mass("carbody") * g) - 1.0).abs() < 1e-6);
    assert!((fz("primary") / (weight - wheelsets * g) - 1.0).abs() < 1e-6);
    let bodies = json["bodies"].as_array().unwrap();
    assert_eq!(bodies.len(), model.bodies.len());
    for b in bodies {
        assert!(b["name"].is_string());
        assert_eq!(b["position_m"].as_array().unwrap().len(), 3);
        assert_eq!(b["rpy_rad"].as_array().unwrap().len(), 3);
    }
}

#[test]
fn modes_at_a_speed_name_the_hunting_mode_and_critical_speed_has_the_contract_fields() {
    let urdf = common::repo("urdf/coach.urdf");
    let urdf = urdf.to_str().unwrap();
    let (ok, out, err) = run(&["modes", urdf, "--speed-kmh", "300", "--json"]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let modes = json["modes"].as_array().unwrap();
    let hunting: Vec<_> = modes
        .iter()
        .filter(|m| m["label"].as_str().unwrap().starts_with("hunting"))
        .collect();
    assert_eq!(hunting.len(), 1, "{out}");
    // a given conicity changes the hunting mode
    let (ok, out2, err) = run(&[
        "modes",
        urdf,
        "--speed-kmh",
        "300",
        "--conicity",
        "0.4",
        "--json",
    ]);
    assert!(ok, "{err}");
    assert_ne!(out, out2);

    let dir = std::env::temp_dir().join(format!("rr_cli_critical_{}", std::process::id()));
    let (ok, out, err) = run(&[
        "critical-speed",
        urdf,
        "--linear-only",
        "--out",
        dir.to_str().unwrap(),
        "--json",
    ]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let v = json["linear_critical_speed_kmh"].as_f64().unwrap();
    assert!(v > 100.0 && v < 600.0, "{v}");
    assert!(json["hunting_frequency_hz"].as_f64().unwrap() > 0.0);
    assert!(json["nonlinear_critical_speed_kmh"].is_null());
    assert!(json["method"].as_str().unwrap().contains("eigenvalues"));
    let csv = std::fs::read_to_string(dir.join("critical_speed.csv")).unwrap();
    assert!(csv.starts_with("speed_kmh,zeta_1,frequency_hz_1,label_1"));
    assert!(csv.lines().count() > 100);
    assert!(dir.join("critical_speed.png").exists());
    // with the simulations, below the coach's critical speeds: stable, both null, the runs
    // written
    let (ok, out, err) = run(&[
        "critical-speed",
        urdf,
        "--to-kmh",
        "150",
        "--out",
        dir.to_str().unwrap(),
        "--json",
    ]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(json["linear_critical_speed_kmh"].is_null());
    assert!(json["nonlinear_critical_speed_kmh"].is_null());
    assert_eq!(json["nonlinear"]["runs"].as_array().unwrap().len(), 2);
    let runs = std::fs::read_to_string(dir.join("nonlinear_runs.csv")).unwrap();
    assert!(runs.starts_with("speed_kmh,peak_m,final_amplitude_m,stable"));
    assert!(dir.join("nonlinear_runs.png").exists());
    // bad values name the option
    let (ok, _, err) = run(&["critical-speed", urdf, "--conicity", "-1", "--linear-only"]);
    assert!(!ok && err.contains("--conicity"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn statics_under_a_payload_closes_the_bump_stops_as_the_closed_form_says() {
    // vertical stops on the four secondary springs: 30 mm of play, then 5 MN/m; 200 kN more
    // on the carbody
    let text = std::fs::read_to_string(common::repo("urdf/coach.urdf")).unwrap();
    let stops = text.replace(
        "kz=\"1.48e5\" cx=\"3.43e5\"",
        "kz=\"1.48e5\" stop_z=\"0.03\" kstop_z=\"5e6\" cx=\"3.43e5\"",
    );
    let path = std::env::temp_dir().join(format!("rr_statics_stops_{}.urdf", std::process::id()));
    std::fs::write(&path, stops).unwrap();
    let p = path.to_str().unwrap();
    let (ok, out, err) = run(&["statics", p, "--load", "carbody:0,0,-2e5", "--json"]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (extra, k, c, ks) = (2e5, 1.48e5, 0.03, 5e6);
    // four springs in parallel: 4 k d = F up to the play, then 4 (k + ks) beyond it
    let expected = c + (extra - 4.0 * k * c) / (4.0 * (k + ks));
    for e in json["elements"].as_array().unwrap() {
        if e["name"].as_str().unwrap().starts_with("secondary") {
            let d = -e["deflection_m"][2].as_f64().unwrap();
            assert!((d / expected - 1.0).abs() < 1e-6, "{d} vs {expected}");
            // the stop carries its share: k_s (d − c)
            let stop = e["stop_force_n"][2].as_f64().unwrap().abs();
            assert!((stop / (ks * (expected - c)) - 1.0).abs() < 1e-5, "{stop}");
        }
    }
    let loads = common::total_wheel_load(&json);
    let weight = json["weight_n"].as_f64().unwrap();
    assert!(((loads - weight) / extra - 1.0).abs() < 1e-6, "{loads}");
    assert!(json["iterations"].as_u64().unwrap() > 0);
    assert!(json["residual_n"].as_f64().unwrap() < 1e-3);
    // a bad load names the option, an unknown body the body
    let (ok, _, err) = run(&["statics", p, "--load", "carbody:1,2"]);
    assert!(!ok && err.contains("--load"), "{err}");
    let (ok, _, err) = run(&["statics", p, "--load", "roof:0,0,-1"]);
    assert!(!ok && err.contains("roof"), "{err}");
    let _ = std::fs::remove_file(&path);
}

/// `contact`/`pressure --vehicle FILE.urdf` take that vehicle's wheels and static load. The
/// defaults are a 0.46 m wheel while the coach has 0.43 m: `pressure --load 12000 --shift
/// 0.003 --blade-width 0.024` gave 1161 MPa against the study's 1201 MPa (its switch-point
/// maps are the coach's wheel).
#[test]
fn contact_and_pressure_take_a_vehicles_wheels_and_static_load() {
    let coach = common::repo("urdf/coach.urdf").display().to_string();
    let json = |args: &[&str]| -> serde_json::Value {
        let (ok, out, err) = run(args);
        assert!(ok, "{args:?}: {err}");
        serde_json::from_str(&out).unwrap()
    };
    let p_max = |v: &serde_json::Value| v["wheels"][0]["patches"][0]["p_max_pa"].as_f64().unwrap();
    let blade = [
        "--load",
        "12000",
        "--shift",
        "0.003",
        "--blade-width",
        "0.024",
        "--json",
    ];
    let default = json(&[&["pressure"][..], &blade].concat());
    let with_vehicle = json(&[&["pressure", "--vehicle", &coach][..], &blade].concat());
    let with_radius = json(&[&["pressure", "--radius", "0.43"][..], &blade].concat());
    assert_eq!(p_max(&with_vehicle), p_max(&with_radius));
    assert!((p_max(&default) / p_max(&with_vehicle) - 1.0).abs() > 0.02);
    // without --load the vehicle's static wheel load: the coach's weight over its eight wheels
    let c = json(&["contact", "--vehicle", &coach, "--shift", "0.003", "--json"]);
    let weight_per_wheel = 56_000.0 * 9.81 / 8.0;
    for w in c["wheels"].as_array().unwrap() {
        let n: f64 = w["patches"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["force_track_n"][2].as_f64().unwrap())
            .sum();
        assert!((n / weight_per_wheel - 1.0).abs() < 1e-6, "{n} N");
        for p in w["patches"].as_array().unwrap() {
            let r = p["rolling_radius_m"].as_f64().unwrap();
            assert!((r - 0.43).abs() < 0.005, "rolling radius {r}");
        }
    }
    let (ok, _, err) = run(&["contact", "--vehicle", &coach, "--wheelset", "9"]);
    assert!(
        !ok && err.contains("--wheelset 9") && err.contains("4 wheelsets"),
        "{err}"
    );
    let (ok, _, err) = run(&["contact"]);
    assert!(!ok && err.contains("--load"), "{err}");
}

/// `compare` of two runs writes its plots and table, and the table's differences are the
/// differences of the runs' summaries.
#[test]
fn compare_two_runs_tables_the_differences_of_their_summaries() {
    let dir = std::env::temp_dir().join(format!("rapier-rail-compare-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = |name: &str, speed: f64| {
        let p = dir.join(format!("{name}.toml"));
        std::fs::write(
            &p,
            format!(
                "vehicle = {:?}\nrails = \"rigid\"\nspeed_kmh = {speed}\nstart_m = 50.0\n\
                 distance_m = 8.0\n[irregularities]\nspectrum = \"ore_b176_low\"\nfade_in_m = 2.0\n\
                 [output]\nplots = false\n",
                common::repo("urdf/coach.urdf")
            ),
        )
        .unwrap();
        let out = dir.join(name);
        let (ok, _, err) = run(&[
            "simulate",
            &p.display().to_string(),
            "--out",
            &out.display().to_string(),
        ]);
        assert!(ok, "{err}");
        out
    };
    let (a, b) = (scenario("slow", 80.0), scenario("fast", 200.0));
    let out = dir.join("cmp");
    let (ok, json, err) = run(&[
        "compare",
        &a.display().to_string(),
        &b.display().to_string(),
        "--out",
        &out.display().to_string(),
        "--json",
    ]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&json).unwrap();
    let read = |d: &std::path::Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap()
    };
    let (sa, sb) = (read(&a), read(&b));
    let rows = json["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 8 * 6 * 4);
    for r in rows {
        let wheel = r["wheel"].as_str().unwrap();
        let (q, stat) = r["quantity"].as_str().unwrap().split_once('.').unwrap();
        let of = |s: &serde_json::Value| {
            s["wheels"]
                .as_array()
                .unwrap()
                .iter()
                .find(|w| w["id"] == wheel)
                .unwrap()[q][stat]
                .as_f64()
                .unwrap()
        };
        let d = r["differences"][1].as_f64().unwrap();
        assert_eq!(d, of(&sb) - of(&sa), "{wheel} {q}.{stat}");
        assert_eq!(r["differences"][0].as_f64().unwrap(), 0.0);
    }
    let csv = std::fs::read_to_string(out.join("compare.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + rows.len());
    assert!(csv.starts_with("wheel,quantity,run1,run2,run2_minus_run1"));
    for q in ["normal_force_n", "lateral_force_n", "y_q"] {
        assert!(
            image::open(out.join(format!("compare_{q}.png"))).is_ok(),
            "{q}"
        );
    }
    // one run is not a comparison
    let (ok, _, err) = run(&["compare", &a.display().to_string()]);
    assert!(!ok, "{err}");
}
