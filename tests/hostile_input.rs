//! Issue 16's table, reproduced through the release command line: each hostile input once
//! aborted the process (stack overflow, failed allocation) or ran absurdly; now each ends
//! with an error naming the file, the line of the key and the value, in well under a second.
#![cfg(feature = "cli")]

mod common;

use std::path::Path;
use std::time::{Duration, Instant};

use common::hostile::{edit, rejects, scenario_with, scratch, track_with};
use common::{repo, run_cli};

#[test]
fn a_urdf_nested_100000_deep_is_rejected_before_parsing() {
    let d = scratch("deep");
    let p = d.join("deep.urdf");
    let deep = format!(
        "<robot name=\"x\">{}{}</robot>",
        "<a>".repeat(100_000),
        "</a>".repeat(100_000)
    );
    std::fs::write(&p, deep).unwrap();
    let f = p.display().to_string();
    rejects(&["modes", &f], &[&format!("{f}:1:"), "nested", "64 levels"]);
}

#[test]
fn a_huge_rail_window_is_rejected_before_allocation() {
    let d = scratch("window");
    let (f, line) = track_with(&d, "window_m = 60.0", "window_m = 1e9");
    rejects(
        &["track", "--track", &f, "--load", "80000"],
        &[&format!("{f}:{line}:"), "window_m", "1000000000"],
    );
    // within each bound but too large together: the memory budget says why
    let text = std::fs::read_to_string(&f)
        .unwrap()
        .replace("window_m = 1e9", "window_m = 5000")
        .replace("sleeper_spacing_m = 0.6", "sleeper_spacing_m = 0.1")
        .replace("elements_per_bay = 3 ", "elements_per_bay = 32 ");
    std::fs::write(&f, text).unwrap();
    rejects(
        &["track", "--track", &f, "--load", "80000"],
        &[
            &format!("{f}:{line}:"),
            "the rail window would need",
            "GB",
            "window_m × elements_per_bay / sleeper_spacing_m too large",
        ],
    );
}

#[test]
fn a_micrometre_sleeper_spacing_is_rejected() {
    let d = scratch("spacing");
    let (f, line) = track_with(&d, "sleeper_spacing_m = 0.6", "sleeper_spacing_m = 1e-6");
    rejects(
        &["track", "--track", &f, "--load", "80000"],
        &[&format!("{f}:{line}:"), "sleeper_spacing_m", "1e-6"],
    );
}

#[test]
fn a_speed_beyond_the_physical_maximum_is_rejected() {
    let d = scratch("speed");
    let (f, line) = scenario_with(&d, "speed_kmh = 100.0", "speed_kmh = 1e6");
    let out = d.join("out").display().to_string();
    rejects(
        &["simulate", &f, "--out", &out],
        &[&format!("{f}:{line}:"), "600 km/h", "1e6"],
    );
    // the command line's override too, named as such
    let (f, _) = scenario_with(&d, "speed_kmh = 100.0", "speed_kmh = 100.0");
    rejects(
        &["simulate", &f, "--out", &out, "--speed-kmh", "1e6"],
        &["--speed-kmh", "600 km/h"],
    );
    assert!(!Path::new(&out).join("summary.json").exists());
}

#[test]
fn a_derived_value_names_the_line_of_its_key() {
    let d = scratch("derived");
    let (f, line) = scenario_with(&d, "distance_m = 300.0", "distance_m = 30000.0");
    let out = d.join("out").display().to_string();
    let err = rejects(
        &["simulate", &f, "--out", &out],
        &[&format!("{f}:{line}:"), "beyond the track"],
    );
    assert!(!err.contains(":0:"), "{err}");
}

#[test]
fn a_run_whose_samples_exceed_the_memory_budget_is_rejected() {
    let d = scratch("samples");
    let (f, _) = scenario_with(&d, "distance_m = 300.0", "distance_m = 4000.0");
    let text = std::fs::read_to_string(&f)
        .unwrap()
        .replace("sample_interval_s = 2e-3", "sample_interval_s = 1e-9")
        .replace("speed_kmh = 100.0", "speed_kmh = 1.0");
    std::fs::write(&f, text).unwrap();
    let out = d.join("out").display().to_string();
    rejects(
        &["simulate", &f, "--out", &out],
        &["the run's samples would need", "GB", "sample less often"],
    );
}

#[test]
fn random_irregularities_finer_than_the_budget_are_rejected() {
    let d = scratch("irr");
    let text = std::fs::read_to_string(repo("tracks/scenarios/straight_irregular.toml")).unwrap();
    let text = text
        .replace("\"../../urdf/", &format!("\"{}/urdf/", repo("").display()))
        .replace(
            "\"../straight",
            &format!("\"{}/tracks/straight", repo("").display()),
        );
    let (text, line) = edit(&text, "wavelength_min_m = 1.0", "wavelength_min_m = 1e-7");
    let f = d.join("irr.toml");
    std::fs::write(&f, text).unwrap();
    let f = f.display().to_string();
    let out = d.join("out").display().to_string();
    rejects(
        &["simulate", &f, "--out", &out],
        &[&format!("{f}:{line}:"), "random irregularities would need"],
    );
}

#[test]
fn what_worked_still_works_entity_bomb_and_garbage() {
    let d = scratch("bomb");
    let bomb = d.join("bomb.urdf");
    let mut s = String::from("<?xml version=\"1.0\"?>\n<!DOCTYPE lolz [\n<!ENTITY lol \"lol\">\n");
    for i in 1..10 {
        let prev = if i == 1 {
            "lol".to_string()
        } else {
            format!("lol{}", i - 1)
        };
        s += &format!("<!ENTITY lol{i} \"{}\">\n", format!("&{prev};").repeat(10));
    }
    s += "]>\n<robot name=\"x\">&lol9;</robot>\n";
    std::fs::write(&bomb, s).unwrap();
    let f = bomb.display().to_string();
    rejects(&["modes", &f], &[&f]);
    let garbage = d.join("garbage.urdf");
    let bytes: Vec<u8> = (0..100u32 << 20)
        .map(|i| (i.wrapping_mul(2654435761) >> 13) as u8)
        .collect();
    std::fs::write(&garbage, bytes).unwrap();
    let g = garbage.display().to_string();
    rejects(&["modes", &g], &[&g]);
    let _ = std::fs::remove_dir_all(&d);
}

/// Runs the binary and waits for it at most `limit` (a bound against a hang, far above the
/// run's time, not a speed figure): (success, stdout, stderr); kills it and fails on a hang.
fn finishes(args: &[&str], limit: Duration) -> (bool, String, String) {
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_rapier-rail"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let t = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if t.elapsed() > limit {
            let _ = child.kill();
            panic!("{args:?} did not return within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().expect("output");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn modes_and_critical_speed_of_the_co_co_locomotive_return() {
    // nearly repeated pairs of its two bogies stalled nalgebra's uncapped QR iteration at
    // 65 km/h (64.9 and 65.1 answered at once); the linear critical speed scan met the same
    let limit = Duration::from_secs(120);
    let loco = repo("urdf/locomotive_co_co.urdf").display().to_string();
    let (ok, out, err) = finishes(
        &[
            "modes",
            &loco,
            "--speed-kmh",
            "65",
            "--conicity",
            "0.2",
            "--json",
        ],
        limit,
    );
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let modes = v["modes"].as_array().expect("modes");
    assert!(modes.len() > 20, "{} modes", modes.len());
    assert!(modes
        .iter()
        .all(|m| m["frequency_hz"].as_f64().is_some_and(f64::is_finite)));
    let d = scratch("loco");
    let out_dir = d.join("cs").display().to_string();
    let (ok, out, err) = finishes(
        &["critical-speed", &loco, "--linear-only", "--out", &out_dir],
        limit,
    );
    assert!(ok, "{err}");
    assert!(out.contains("linear critical speed"), "{out}");
}

#[test]
fn a_time_step_below_a_microsecond_is_rejected() {
    let d = scratch("tiny-dt");
    let (f, line) = scenario_with(&d, "dt_s = 2.5e-4", "dt_s = 1e-12");
    let out = d.join("out").display().to_string();
    rejects(
        &["simulate", &f, "--out", &out],
        &[
            &format!("{f}:{line}:"),
            "dt_s must be in [1e-6, 2e-3]",
            "1e-12",
        ],
    );
}

#[test]
fn a_vanishing_speed_override_meets_the_run_budgets() {
    // in the file the speed meets the step and memory budgets; on the command line and as a
    // study case's override it skipped them (a run of 1e300 years)
    let d = scratch("slow");
    let (f, _) = scenario_with(&d, "speed_kmh = 100.0", "speed_kmh = 100.0");
    let out = d.join("out").display().to_string();
    rejects(
        &["simulate", &f, "--out", &out, "--speed-kmh", "1e-300"],
        &["(--speed-kmh)", "time steps", "run less far, faster"],
    );
    let study = d.join("study.toml");
    std::fs::write(
        &study,
        "[[case]]\nname = \"crawl\"\nscenario = \"scenario.toml\"\nspeed_kmh = 1e-300\n",
    )
    .unwrap();
    let study = study.display().to_string();
    let (ok, _, err) = run_cli(&["study", "--study", &study, "--out", &out]);
    assert!(!ok && err.contains("rapier-rail: error:"), "{err}");
    assert!(
        err.contains("case `crawl`") && err.contains("time steps"),
        "{err}"
    );
    assert!(!Path::new(&out).join("study.json").exists());
}

#[test]
fn a_scenario_name_cannot_lead_outside_the_output_directory() {
    // the name is the output directory's last component: "/some/dir" and "../.." wrote and
    // overwrote summary.json, wheels.csv and the plots elsewhere
    let d = scratch("names");
    for bad in ["/tmp/rr-escape", "../..", "a/b", ".hidden"] {
        let (f, line) = scenario_with(
            &d,
            "name = \"straight_rigid\"",
            &format!("name = \"{bad}\""),
        );
        rejects(
            &["simulate", &f],
            &[&format!("{f}:{line}:"), "no path", bad],
        );
    }
    assert!(!Path::new("/tmp/rr-escape/summary.json").exists());
    // a study case may not take the contact sweeps' directory
    let (_, _) = scenario_with(&d, "name = \"straight_rigid\"", "name = \"straight_rigid\"");
    let study = d.join("study.toml");
    std::fs::write(
        &study,
        "[[case]]\nname = \"contact_ellipse\"\nscenario = \"scenario.toml\"\n",
    )
    .unwrap();
    let study = study.display().to_string();
    let out = d.join("out").display().to_string();
    let (ok, _, err) = run_cli(&["study", "--study", &study, "--out", &out]);
    assert!(!ok && err.contains(&format!("{study}:2:")), "{err}");
    assert!(err.contains("contact sweeps' directory"), "{err}");
}

#[test]
fn the_command_line_names_the_right_culprit() {
    // a negative number reaches our own check instead of clap's "unexpected argument '-5'",
    // and a negative shift is a shift
    rejects(&["contact", "--load", "-5"], &["--load", "-5"]);
    let (ok, out, err) = run_cli(&["contact", "--load", "50000", "--shift", "-0.003", "--json"]);
    assert!(ok, "{err}");
    assert!(serde_json::from_str::<serde_json::Value>(&out).is_ok());
    // a scan given downwards names both options, not "last speed [m/s]"
    let coach = repo("urdf/coach.urdf").display().to_string();
    let err = rejects(
        &[
            "critical-speed",
            &coach,
            "--linear-only",
            "--from-kmh",
            "300",
            "--to-kmh",
            "100",
        ],
        &["--to-kmh 100", "--from-kmh 300"],
    );
    assert!(!err.contains("[m/s]"), "{err}");
    // nothing to merge is an error, not exit 0
    let d = scratch("merge");
    let out = d.display().to_string();
    rejects(&["study", "--merge", "--out", &out], &["nothing merged"]);
}

#[test]
fn an_element_with_400000_attributes_is_rejected_before_parsing() {
    // the XML parsers check each attribute against every earlier one of its element: 400 000
    // on one link took minutes
    let d = scratch("attrs");
    let p = d.join("attrs.urdf");
    let attrs: Vec<String> = (0..400_000).map(|i| format!("a{i}=\"1\"")).collect();
    let text = format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"l\" {}/></robot>\n",
        attrs.join(" ")
    );
    std::fs::write(&p, text).unwrap();
    let f = p.display().to_string();
    rejects(
        &["modes", &f],
        &[&format!("{f}:3:"), "more than 256 attributes"],
    );
}

#[test]
fn an_output_never_replaces_an_input() {
    // `simulate … --out .` beside a measured irregularity file called wheels.csv overwrote it
    let d = scratch("clobber");
    let measured = "# station [m], vertical level [m]\n0.0, 0.0\n500.0, 0.0\n";
    std::fs::write(d.join("wheels.csv"), measured).unwrap();
    let (f, _) = scenario_with(&d, "speed_kmh = 100.0", "speed_kmh = 100.0");
    let text = std::fs::read_to_string(&f).unwrap()
        + "[irregularities]\nvertical = false\nlateral = false\ncross_level = false\n\
           vertical_file = \"wheels.csv\"\n";
    std::fs::write(&f, text).unwrap();
    let out = d.display().to_string();
    rejects(
        &["simulate", &f, "--out", &out],
        &["holds an input of this run", "wheels.csv", "another --out"],
    );
    assert_eq!(
        std::fs::read_to_string(d.join("wheels.csv")).unwrap(),
        measured
    );
    // into another directory it runs
    let elsewhere = d.join("out").display().to_string();
    let (ok, _, err) = run_cli(&["simulate", &f, "--out", &elsewhere]);
    assert!(ok, "{err}");
}

#[test]
fn statics_refuses_loads_that_lift_a_wheel() {
    // 300 kN up on a 243 kN wagon was reported as an equilibrium with −14.2 kN wheel loads
    let wagon = repo("urdf/two_axle_wagon.urdf").display().to_string();
    rejects(
        &["statics", &wagon, "--load", "carbody:0,0,3e5"],
        &[
            "lift the left wheel of `wheelset_1`",
            "-14178 N",
            "no static equilibrium",
        ],
    );
    let (ok, out, err) = run_cli(&["statics", &wagon, "--load", "carbody:0,0,-1e5", "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let loads = v["wheel_loads_n"].as_array().expect("loads");
    assert_eq!(loads.len(), 2);
    assert!(loads
        .iter()
        .filter_map(|pair| pair.as_array())
        .flatten()
        .all(|q| q.as_f64().is_some_and(|q| q > 0.0)));
}

/// A URDF of one carbody on `n` wheelsets 2 m apart, each on two axle-box springs.
fn long_vehicle(n: usize) -> String {
    let mut t = String::from(
        "<?xml version=\"1.0\"?>\n<robot name=\"long\" xmlns:rail=\"https://rapier-rail.org/urdf/1\">\n<link name=\"track\"/>\n",
    );
    let m = 11_000.0 * n as f64;
    t += &format!("<link name=\"carbody\"><inertial><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><mass value=\"{m}\"/><inertia ixx=\"{m}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" izz=\"{}\"/></inertial></link>\n", 1e5 * (n * n * n) as f64, 1e5 * (n * n * n) as f64);
    t += "<joint name=\"carbody_free\" type=\"floating\"><parent link=\"track\"/><child link=\"carbody\"/><origin xyz=\"0 0 1.5\" rpy=\"0 0 0\"/></joint>\n";
    for i in 0..n {
        let x = -(n as f64) + 1.0 + 2.0 * i as f64;
        t += &format!("<link name=\"ws{i}\"><inertial><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><mass value=\"1400\"/><inertia ixx=\"700\" ixy=\"0\" ixz=\"0\" iyy=\"100\" iyz=\"0\" izz=\"700\"/></inertial></link>\n");
        t += &format!("<joint name=\"ws{i}_free\" type=\"floating\"><parent link=\"carbody\"/><child link=\"ws{i}\"/><origin xyz=\"{x} 0 -1.04\" rpy=\"0 0 0\"/></joint>\n");
        t += &format!("<rail:wheelset link=\"ws{i}\" nominal_rolling_radius=\"0.46\" flange_back_distance=\"1.360\"/>\n");
        for (s, y) in [("l", 1.0), ("r", -1.0)] {
            t += &format!("<rail:suspension name=\"ab{i}{s}\" parent=\"carbody\" child=\"ws{i}\" xyz=\"{x} {y} -1.04\" kx=\"2e6\" ky=\"1e6\" kz=\"1.2e6\" cx=\"1e4\" cy=\"1e4\" cz=\"1.5e4\"/>\n");
        }
    }
    t + "</robot>\n"
}

#[test]
fn a_vehicle_beyond_the_linear_models_size_is_rejected_before_allocating() {
    // 3 000 wheelsets aborted `modes` on a failed allocation (dense matrices of every
    // coordinate, and every element's Jacobian over all of them); now the size is checked
    // first, by modes, statics and a run alike
    let d = scratch("long-vehicle");
    let urdf = d.join("long.urdf");
    std::fs::write(&urdf, long_vehicle(3000)).unwrap();
    let u = urdf.display().to_string();
    let needles = [
        "3001 bodies",
        "18006 coordinates",
        "more than the 600",
        "10.4 GB",
    ];
    rejects(&["modes", &u], &needles);
    rejects(&["statics", &u], &needles);
    let sc = d.join("long.toml");
    let track = repo("tracks/straight.toml").display().to_string();
    std::fs::write(
        &sc,
        format!("name = \"long\"\nvehicle = \"{u}\"\ntrack = \"{track}\"\nrails = \"rigid\"\nstart_m = 3100.0\ndistance_m = 1.0\n"),
    )
    .unwrap();
    let out = d.join("out").display().to_string();
    rejects(
        &["simulate", &sc.display().to_string(), "--out", &out],
        &needles,
    );
    // at the limit (99 wheelsets: 600 coordinates) the model is built and solved
    std::fs::write(&urdf, long_vehicle(99)).unwrap();
    let (ok, table, err) = run_cli(&["modes", &u]);
    assert!(ok, "{err}");
    assert!(table.contains("carbody"), "{table}");
}

/// A URDF chain of `n` links, each fixed to the one before, with a wheelset at its end.
fn fixed_chain(n: usize) -> String {
    let coach = std::fs::read_to_string(repo("urdf/coach.urdf")).unwrap();
    let end = coach.rfind("</robot>").unwrap();
    let mut t = coach[..end].to_string();
    t += "<link name=\"c0\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n\
          <joint name=\"cj0\" type=\"fixed\"><parent link=\"carbody\"/><child link=\"c0\"/></joint>\n";
    for i in 1..n {
        t += &format!("<link name=\"c{i}\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n\
                       <joint name=\"cj{i}\" type=\"fixed\"><parent link=\"c{}\"/><child link=\"c{i}\"/></joint>\n", i - 1);
    }
    t + "</robot>\n"
}

#[test]
fn a_long_chain_of_fixed_joints_is_read_in_time_linear_in_its_length() {
    // each link's owning body was found by walking the chain up: 10 000 links took 3.9 s,
    // 100 000 about a quarter of an hour. The times of 4 000 and 16 000 links, measured
    // alternately in one process, must grow as the length (4×), not its square (16×)
    use rapier_rail::vehicle::VehicleModel;
    let (short, long) = (fixed_chain(4_000), fixed_chain(16_000));
    let time = |text: &str| {
        let t = Instant::now();
        let m = VehicleModel::from_urdf_str(text, "chain.urdf").expect("a valid vehicle");
        assert_eq!(m.wheelsets.len(), 4);
        t.elapsed().as_secs_f64()
    };
    let (mut a, mut b) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..2 {
        a = a.min(time(&short));
        b = b.min(time(&long));
    }
    println!(
        "4 000 links {a:.3} s, 16 000 links {b:.3} s: ratio {:.1}",
        b / a
    );
    assert!(b / a < 8.0, "{:.1}× for 4× the links", b / a);
}
