//! Physics that is absurd must not run to exit 0: values no wheel, rail or track can have are
//! rejected with the option or the key (file and line), the value and what is expected. Each
//! case is a value that once ran to a result (the result in the comment).
#![cfg(feature = "cli")]

mod common;

use common::hostile::{rejects, scenario_with, scratch, track_with};

#[test]
fn the_command_line_refuses_values_no_wheel_or_rail_can_have() {
    // "climbed" at Y/Q −0.217
    rejects(
        &[
            "climb",
            "--load",
            "6e4",
            "--yaw",
            "0.005",
            "--friction",
            "5",
        ],
        &["--friction 5", "0 … 2"],
    );
    // a patch of 464 mm at 97 GPa
    rejects(
        &["contact", "--load", "1e12"],
        &["--load 1e12", "at most 1e6 N"],
    );
    // a 1 µm wheel with a 13.9 mm patch
    rejects(
        &["contact", "--load", "6e4", "--radius", "1e-6"],
        &["--radius 1e-6", "0.05 … 1.5 m"],
    );
    // no patch found, exit 0
    rejects(
        &["contact", "--load", "6e4", "--youngs", "1e300"],
        &["--youngs 1e300", "Pa"],
    );
    // blamed on the load ("invalid load [N]: 0")
    let err = rejects(
        &[
            "pressure",
            "--load",
            "6e4",
            "--subsurface",
            "--yield-stress",
            "1e-300",
        ],
        &["--yield-stress", "1e-300", "Pa"],
    );
    assert!(!err.contains("load"), "{err}");
    // a slope for n: the rails at 88.6°
    rejects(
        &["contact", "--load", "6e4", "--rail-inclination", "0.025"],
        &["--rail-inclination 0.025", "1 : 40"],
    );
}

#[test]
fn conicity_without_any_contact_is_an_error_not_an_empty_table() {
    rejects(
        &["conicity", "--gauge", "1.6"],
        &["no contact", "gauge 1.6 m", "flange-back distance 1.36 m"],
    );
}

#[test]
fn a_track_file_with_a_slope_for_its_inclination_names_the_line() {
    let d = scratch("slope");
    let (track, line) = track_with(&d, "rail_inclination = 40", "rail_inclination = 0.025");
    let err = rejects(
        &["track", "--track", &track, "--load", "1e5"],
        &["rail_inclination", "0.025", "1 : 40"],
    );
    assert!(err.contains(&format!("track.toml:{line}")), "{err}");
}

#[test]
fn a_scenario_off_its_track_or_recording_nothing_is_rejected() {
    let d = scratch("absurd-scenario");
    let out = d.join("out").display().to_string();
    // on no track at all, exit 0
    let (sc, line) = scenario_with(&d, "start_m = 50.0", "start_m = -1e6");
    let err = rejects(
        &["simulate", &sc, "--out", &out],
        &["start_m", "-1e6", "before the track"],
    );
    assert!(err.contains(&format!("scenario.toml:{line}")), "{err}");
    // past the 5 km track's end
    let (sc, _) = scenario_with(&d, "distance_m = 300.0", "distance_m = 6000.0");
    rejects(
        &["simulate", &sc, "--out", &out],
        &["beyond the track", "5000"],
    );
    // every statistic 0 N
    let (sc, line) = scenario_with(
        &d,
        "sample_interval_s = 2e-3",
        "sample_interval_s = 2e-3\nrecord_from_m = 400.0",
    );
    let err = rejects(
        &["simulate", &sc, "--out", &out],
        &["record_from_m", "shorter than the run"],
    );
    assert!(
        err.contains(&format!("scenario.toml:{}", line + 1)),
        "{err}"
    );
    // wear inf/null, and negative wear
    for (key, value) in [("hardness_pa", "0"), ("archard_k", "-0.0001")] {
        let (sc, _) = scenario_with(
            &d,
            "[output]",
            &format!("[wear]\n{key} = {value}\n\n[output]"),
        );
        rejects(&["simulate", &sc, "--out", &out], &[key, value]);
    }
    assert!(!std::path::Path::new(&out).join("summary.json").exists());
}

#[test]
fn a_wheel_profile_file_is_taken_from_the_urdf_folder_and_checked_when_read() {
    use rapier_rail::vehicle::VehicleModel;
    let d = scratch("wheel-profile");
    let coach = std::fs::read_to_string(common::repo("urdf/coach.urdf")).unwrap();
    std::fs::copy(common::repo("tracks/profiles/S1002.csv"), d.join("own.csv")).unwrap();
    let urdf = d.join("coach.urdf");
    std::fs::write(
        &urdf,
        coach.replace("wheel_profile=\"S1002\"", "wheel_profile=\"own.csv\""),
    )
    .unwrap();
    // the tests run in the package's folder, where no own.csv is: found beside the URDF
    assert!(!std::path::Path::new("own.csv").exists());
    let v = VehicleModel::from_urdf_file(&urdf).expect("the profile beside the URDF is found");
    assert!(v
        .wheelsets
        .iter()
        .all(|w| w.wheel_profile == d.join("own.csv").display().to_string()));
    // read once, with the vehicle, from the bytes its fingerprint holds: the model no longer
    // needs the file (removed here), and it is the built-in S1002's linearisation
    assert_eq!(v.wheel_profiles.len(), 1, "one file, parsed once");
    std::fs::remove_file(d.join("own.csv")).unwrap();
    let rail = rapier_rail::profile::RailProfile::e60e1().inclined_by((1.0f64 / 40.0).atan());
    let lin = |v: &VehicleModel| {
        rapier_rail::analytical::running::linearise_vehicle(
            v,
            &rail,
            1.435,
            &Default::default(),
            &Default::default(),
        )
        .expect("linearised without the file")
    };
    let (own, built_in) = (lin(&v), lin(&common::coach()));
    let rel = (own[0].conicity / built_in[0].conicity - 1.0).abs();
    assert!(
        rel < 0.02,
        "{} against {}",
        own[0].conicity,
        built_in[0].conicity
    );
    // a missing one is an error of the vehicle file when it is read, with its line
    std::fs::write(
        &urdf,
        coach.replacen("wheel_profile=\"S1002\"", "wheel_profile=\"gone.csv\"", 1),
    )
    .unwrap();
    let err = VehicleModel::from_urdf_file(&urdf).unwrap_err().to_string();
    println!("{err}");
    assert!(
        err.contains("coach.urdf:184") && err.contains("gone.csv") && err.contains("wheelset_1"),
        "{err}"
    );
}

#[test]
fn statics_passes_a_lateral_load_to_the_rails_and_says_so() {
    // a lateral and a longitudinal load on the carbody were dropped without a word: the held
    // wheelsets put exactly them on the rails (the sum over the wheelsets), the vertical
    // wheel loads still carry the weight
    let urdf = common::repo("urdf/coach.urdf").display().to_string();
    let (ok, out, err) =
        common::run_cli(&["statics", &urdf, "--load", "carbody:3000,20000,0", "--json"]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let forces = json["rail_tangential_forces_n"].as_array().unwrap();
    assert_eq!(forces.len(), 4);
    let sum = |i: usize| -> f64 { forces.iter().map(|f| f[i].as_f64().unwrap()).sum() };
    assert!((sum(0) - 3000.0).abs() < 1e-3 * 3000.0, "{}", sum(0));
    assert!((sum(1) - 20000.0).abs() < 1e-3 * 20000.0, "{}", sum(1));
    let weight = json["weight_n"].as_f64().unwrap();
    let loads = common::total_wheel_load(&json);
    assert!((loads / weight - 1.0).abs() < 1e-6);
    // the table says it too
    let (ok, table, err) = common::run_cli(&["statics", &urdf, "--load", "carbody:0,20000,0"]);
    assert!(ok, "{err}");
    assert!(
        table.contains("on the rails along / across the track"),
        "{table}"
    );
    // without such a load the table is as it was
    let (_, plain, _) = common::run_cli(&["statics", &urdf]);
    assert!(!plain.contains("on the rails along"), "{plain}");
}

#[test]
fn a_load_that_is_not_a_number_names_its_line() {
    // "invalid load on body `carbody`: force y [N]: NaN", without the file or line
    let d = scratch("nan-load");
    let (sc, line) = scenario_with(
        &d,
        "[output]",
        "[[loads]]\nbody = \"carbody\"\nforce_n = [0.0, nan, 0.0]\n\n[output]",
    );
    let out = d.join("out").display().to_string();
    let err = rejects(
        &["simulate", &sc, "--out", &out],
        &["force_n", "its y", "NaN"],
    );
    assert!(
        err.contains(&format!("scenario.toml:{}", line + 2)),
        "{err}"
    );
}

#[test]
fn a_contact_that_does_not_converge_says_what_the_residual_is_and_what_to_try() {
    // "(residual 1.376043133561399)" without a unit or a way out
    let err = rejects(
        &["contact", "--load", "60000", "--shift", "0.0063"],
        &["0.0063 m", "differ by 1.376 of the load", "try --zones"],
    );
    assert!(!err.contains("1.376043"), "{err}");
    let (ok, _, err) =
        common::run_cli(&["contact", "--load", "60000", "--shift", "0.0063", "--zones"]);
    assert!(ok, "--zones solves it: {err}");
}

/// 60E1 as `rapier-rail profile` writes it, its points `(y, z)` in mm.
fn e60e1_points(dir: &std::path::Path) -> Vec<(f64, f64)> {
    let file = dir.join("60e1.csv");
    let (ok, _, err) = common::run_cli(&["profile", "60E1", "--out", &file.display().to_string()]);
    assert!(ok, "{err}");
    std::fs::read_to_string(&file)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| {
            let mut it = l.split(',').map(|v| v.trim().parse::<f64>());
            match (it.next(), it.next()) {
                (Some(Ok(y)), Some(Ok(z))) => Some((y, z)),
                _ => None,
            }
        })
        .collect()
}

#[test]
fn a_profile_upside_down_in_metres_zig_zag_or_with_a_stray_point_is_refused() {
    let dir = scratch("profiles");
    let pts = e60e1_points(&dir);
    let write = |name: &str, head: &str, p: &[(f64, f64)]| {
        let f = dir.join(name);
        let body: String = p.iter().map(|(y, z)| format!("{y:.6}, {z:.6}\n")).collect();
        std::fs::write(&f, format!("{head}{body}")).unwrap();
        f.display().to_string()
    };
    let contact = |rail: &str, needles: &[&str]| {
        rejects(&["contact", "--load", "7e4", "--rail", rail], needles);
    };
    // 230 kN for a 70 kN load
    let upside: Vec<_> = pts.iter().map(|&(y, z)| (y, -z)).collect();
    contact(
        &write("upside.csv", "", &upside),
        &["upside.csv:1", "upside down", "# z: down"],
    );
    // read as millimetres: a head 0.07 mm wide
    let metres: Vec<_> = pts.iter().map(|&(y, z)| (y * 1e-3, z * 1e-3)).collect();
    contact(
        &write("metres.csv", "", &metres),
        &["metres.csv", "# units: m"],
    );
    // a reading 2 mm off in the middle, and one out of order (a line `1.0; 2.0`)
    let mut spike = pts.clone();
    let m = pts.len() / 3;
    spike[m].1 += 2.0;
    contact(
        &write("spike.csv", "# units: mm\n", &spike),
        &[&format!("spike.csv:{}", m + 2), "stray or noisy"],
    );
    let mut stray = pts.clone();
    stray.insert(pts.len() / 2, (1.0, 2.0));
    contact(
        &write("stray.csv", "", &stray),
        &["stray.csv:", "one direction"],
    );
    // ±0.05 mm from point to point
    let zigzag: Vec<_> = pts
        .iter()
        .enumerate()
        .map(|(i, &(y, z))| (y, z + if i % 2 == 0 { 0.05 } else { -0.05 }))
        .collect();
    contact(
        &write("zigzag.csv", "", &zigzag),
        &["zigzag.csv:", "stray or noisy"],
    );
    // the same points in order, reversed or not, are a rail
    for (name, p) in [
        ("same.csv", pts.clone()),
        ("back.csv", pts.iter().rev().copied().collect()),
    ] {
        let (ok, _, err) =
            common::run_cli(&["contact", "--load", "7e4", "--rail", &write(name, "", &p)]);
        assert!(ok, "{name}: {err}");
    }
}

#[test]
fn the_published_profiles_pass_the_checks_in_their_roles() {
    let Some(dir) = common::shared("profiles") else {
        println!("skipped: ../shared/reference/profiles is not here");
        return;
    };
    let run = |args: &[&str]| {
        let (ok, _, err) = common::run_cli(args);
        assert!(ok, "{args:?}: {err}");
    };
    let p = |f: &str| dir.join(f).display().to_string();
    run(&[
        "contact",
        "--load",
        "7e4",
        "--wheel",
        &p("S1002_MBench_v3.prw"),
    ]);
    run(&[
        "contact",
        "--load",
        "7e4",
        "--wheel",
        &p("S1002_MBench_v3_yz.csv"),
    ]);
    run(&[
        "contact",
        "--load",
        "7e4",
        "--rail",
        &p("UIC60_MBench_v3_canted_1in40.prr"),
        "--rail-inclination",
        "0",
    ]);
    // EN 15302's wheels give z = −F: with the line that says so they pass, without it they
    // are upside down
    let scratch_dir = scratch("published");
    let rail = p("EN15302_reference/SUIC519A.dat");
    for w in ["A", "B", "H", "I"] {
        let src = dir.join(format!("EN15302_reference/RUIC519{w}.dat"));
        let text = std::fs::read_to_string(&src).unwrap();
        let down = scratch_dir.join(format!("w{w}.dat"));
        std::fs::write(&down, format!("# z: down\n{text}")).unwrap();
        run(&[
            "contact",
            "--load",
            "7e4",
            "--wheel",
            &down.display().to_string(),
            "--rail",
            &rail,
        ]);
        rejects(
            &[
                "contact",
                "--load",
                "7e4",
                "--wheel",
                &src.display().to_string(),
            ],
            &["upside down"],
        );
    }
}

#[test]
fn a_route_needs_a_turnout_and_the_diverging_one_straight_track() {
    let dir = scratch("route");
    let out = dir.join("o").display().to_string();
    // no turnout to take the route through: the key was ignored
    let (sc, _) = scenario_with(
        &dir,
        "rails = \"rigid\"",
        "rails = \"rigid\"\nroute = \"diverging\"",
    );
    rejects(
        &["simulate", &sc, "--out", &out],
        &["has no [turnout]", "diverging"],
    );
    // a curve in the track file, dropped by the diverging route's own alignment
    let turnout = std::fs::read_to_string(common::repo("tracks/turnout_r1200.toml")).unwrap();
    let (text, line) = common::hostile::edit(
        &turnout,
        "[[segment]]\ntype = \"straight\"\nlength_m = 5000.0\n",
        "[[segment]]\ntype = \"straight\"\nlength_m = 50.0\n\n\
         [[segment]]\ntype = \"curve\"\nlength_m = 4000.0\nradius_m = 3000.0\n",
    );
    let track = dir.join("turnout.toml");
    std::fs::write(&track, text).unwrap();
    let scen = dir.join("diverging.toml");
    std::fs::write(
        &scen,
        format!(
            "vehicle = {:?}\ntrack = {:?}\nrails = \"rigid\"\nstart_m = 20.0\ndistance_m = 50.0\n",
            common::repo("urdf/coach.urdf"),
            track
        ),
    )
    .unwrap();
    rejects(
        &["simulate", &scen.display().to_string(), "--out", &out],
        &[
            &format!("turnout.toml:{}", line + 4),
            "would be dropped",
            "through",
        ],
    );
}

#[test]
fn a_missing_track_file_is_named_as_the_track_file_with_its_resolved_path() {
    // the run's fingerprint read it first and called it "the scenario"
    let dir = scratch("missing-track");
    let sc = dir.join("s.toml");
    std::fs::write(&sc, "track = \"nope.toml\"\n").unwrap();
    rejects(
        &[
            "simulate",
            &sc.display().to_string(),
            "--out",
            &dir.join("o").display().to_string(),
        ],
        &[
            &dir.join("nope.toml").display().to_string(),
            "cannot read the track file",
        ],
    );
}
