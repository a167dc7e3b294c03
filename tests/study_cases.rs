//! What a study's case may change of its scenario, and the checks of those overrides.
#![cfg(feature = "cli")]

mod common;

use common::hostile::{rejects, scratch};
use common::run_cli;

/// A study of one short rigid case (`extra` added to the case) in `dir`; returns its path.
fn study_with(dir: &std::path::Path, extra: &str) -> String {
    let sc = dir.join("short.toml");
    std::fs::write(
        &sc,
        format!(
            "vehicle = {:?}\ntrack = {:?}\nrails = \"rigid\"\nspeed_kmh = 100.0\nstart_m = 50.0\n\
             distance_m = 3.0\ndt_s = 2.5e-4\n[output]\nplots = false\n",
            common::repo("urdf/coach.urdf"),
            common::repo("tracks/straight.toml")
        ),
    )
    .unwrap();
    let st = dir.join("study.toml");
    std::fs::write(
        &st,
        format!("name = \"cases\"\n[[case]]\nname = \"one\"\nscenario = \"short.toml\"\n{extra}"),
    )
    .unwrap();
    st.display().to_string()
}

#[test]
fn a_case_runs_at_its_own_time_step() {
    let dir = scratch("case-dt");
    let st = study_with(&dir, "speed_kmh = 72.0\ndt_s = 5e-4\n");
    let out = dir.join("out");
    let (ok, _, err) = run_cli(&["study", "--study", &st, "--out", &out.display().to_string()]);
    assert!(ok, "{err}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("one/summary.json")).unwrap())
            .unwrap();
    assert_eq!(s["dt_s"].as_f64(), Some(5e-4), "{s}");
    // 3 m at 20 m/s in steps of 0.5 ms
    let steps = s["steps"].as_u64().unwrap();
    assert!((299..=301).contains(&steps), "{steps} steps");
}

#[test]
fn a_case_time_step_out_of_range_names_the_study_line() {
    let dir = scratch("case-dt-bad");
    for (bad, says) in [("0.01", "dt_s"), ("-1e-4", "dt_s"), ("nan", "dt_s")] {
        let st = study_with(&dir, &format!("speed_kmh = 72.0\ndt_s = {bad}\n"));
        rejects(
            &[
                "study",
                "--study",
                &st,
                "--out",
                &dir.join("o").display().to_string(),
            ],
            &["study.toml:6", says],
        );
    }
}

#[test]
fn a_case_override_that_does_not_fit_is_blamed_on_the_case_line() {
    // a case's distance beyond the track was reported at the scenario's distance_m line
    let dir = scratch("case-blame");
    for (extra, line, says) in [
        (
            "speed_kmh = 72.0\ndistance_m = 1e5\n",
            6,
            "beyond the track",
        ),
        ("speed_kmh = 1e-300\n", 5, "time steps"),
    ] {
        let st = study_with(&dir, extra);
        let (ok, _, err) = run_cli(&[
            "study",
            "--study",
            &st,
            "--out",
            &dir.join("o").display().to_string(),
        ]);
        assert!(!ok, "{extra}: ran");
        let want = format!("rapier-rail: error: {}:{line} (case `one`)", st);
        assert!(err.contains(&want) && err.contains(says), "{extra}: {err}");
        assert!(!err.contains("short.toml:"), "{err}");
    }
}

#[test]
fn a_derailed_case_is_a_result_and_the_study_goes_on() {
    // one derailed case aborted the study: no study.json, the later cases never ran
    let dir = scratch("case-derails");
    let st = dir.join("study.toml");
    let scen = |f: &str| {
        common::repo(&format!("tracks/scenarios/{f}"))
            .display()
            .to_string()
    };
    std::fs::write(
        &st,
        format!(
            "name = \"derails\"\n\
             [[case]]\nname = \"climbs\"\nscenario = {:?}\n\
             [[case]]\nname = \"after\"\nscenario = {:?}\ndistance_m = 5.0\n",
            scen("flange_climb.toml"),
            scen("straight_rigid.toml")
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let o = dir.join("out").display().to_string();
    let (ok, report, err) = run_cli(&["study", "--study", &st.display().to_string(), "--out", &o]);
    assert!(ok, "{err}");
    assert!(
        report.contains("1 of 2 cases stopped") && report.contains("climbs"),
        "{report}"
    );
    let study: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).unwrap()).unwrap();
    let cases = study["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 2);
    let climbs = &cases[0]["summary"];
    assert!(
        climbs["derailed"]["time_s"].as_f64().unwrap() > 0.2,
        "{climbs}"
    );
    assert!(climbs["stopped"].as_str().unwrap().contains("derailment"));
    assert!(cases[1]["summary"]["stopped"].is_null());
    // study_summary.csv: one row per case, its figures the worst wheel's of study.json
    let mut csv = csv::Reader::from_path(out.join("study_summary.csv")).expect("study_summary.csv");
    let header: Vec<String> = csv.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<csv::StringRecord> = csv.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 2);
    let cell =
        |r: usize, name: &str| rows[r][header.iter().position(|h| h == name).unwrap()].to_string();
    assert_eq!(cell(0, "case"), "climbs");
    assert_eq!(
        (cell(0, "derailed").as_str(), cell(1, "derailed").as_str()),
        ("true", "false")
    );
    for (r, case) in cases.iter().enumerate() {
        let wheels = case["summary"]["wheels"].as_array().unwrap();
        let worst =
            |f: &dyn Fn(&serde_json::Value) -> f64| wheels.iter().map(f).fold(f64::NAN, f64::max);
        let q_max = worst(&|w| w["vertical_force_n"]["max"].as_f64().unwrap());
        assert_eq!(cell(r, "q_max_n").parse::<f64>().unwrap(), q_max);
        let y_q = worst(&|w| w["y_q"]["max"].as_f64().unwrap());
        assert_eq!(cell(r, "y_q_max").parse::<f64>().unwrap(), y_q);
        let sim = case["summary"]["simulated_s"].as_f64().unwrap();
        assert_eq!(cell(r, "simulated_s").parse::<f64>().unwrap(), sim);
    }
    // the climb reaches the flange: a Nadal ratio; the straight run's is empty
    assert!(cell(0, "nadal_ratio_max").parse::<f64>().unwrap() > 0.5);
    assert_eq!(cell(1, "nadal_ratio_max"), "");
    // resumed, the derailment is a result too: not run again
    let wall = climbs["wall_s"].clone();
    let (ok, _, err) = run_cli(&[
        "study",
        "--study",
        &st.display().to_string(),
        "--out",
        &o,
        "--resume",
    ]);
    assert!(ok, "{err}");
    let again: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).unwrap()).unwrap();
    assert_eq!(again["cases"][0]["summary"]["wall_s"], wall);
}

/// An installed binary runs the default study from any folder: outside a checkout it writes its
/// built-in copy of the study and the files it names into the user's data folder
/// (`$XDG_DATA_HOME/rapier-rail/<version>`) and runs that (it had looked for it in the source
/// tree it was compiled in, which breaks once the checkout moves).
#[test]
fn the_default_study_runs_outside_the_checkout() {
    let dir = scratch("default-study");
    let data = dir.join("data");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_rapier-rail"))
        .args(["study", "--out", "out", "--shard", "9/9"]) // the contact sweeps' job alone
        .current_dir(&dir)
        .env("XDG_DATA_HOME", &data)
        .output()
        .expect("the binary runs");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let copy = data.join("rapier-rail").join(rapier_rail::VERSION);
    for f in [
        "tracks/scenarios/seed_study.toml",
        "tracks/scenarios/straight_irregular.toml",
        "tracks/scenarios/turnout_through.toml",
        "tracks/scenarios/turnout_diverging.toml",
        "tracks/straight.toml",
        "tracks/turnout_r1200.toml",
        "urdf/coach.urdf",
    ] {
        let ours = std::fs::read_to_string(copy.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert_eq!(
            ours,
            std::fs::read_to_string(common::repo(f)).unwrap(),
            "{f}"
        );
    }
    assert!(dir.join("out/study_shard_9_of_9.json").exists());
}

/// A study varies more than the speed: a case may give its own friction, vehicle, track,
/// irregularity spectrum and seed, each checked and blamed on the case's line.
#[test]
fn a_case_varies_friction_vehicle_track_and_irregularities() {
    let dir = scratch("case-params");
    let sc = dir.join("irr.toml");
    std::fs::write(
        &sc,
        format!(
            "vehicle = {:?}\ntrack = {:?}\nrails = \"rigid\"\nspeed_kmh = 160.0\nstart_m = 50.0\n\
             distance_m = 30.0\ndt_s = 5e-4\n[irregularities]\nspectrum = \"ore_b176_low\"\n\
             fade_in_m = 5.0\n[output]\nplots = false\n",
            common::repo("urdf/coach.urdf"),
            common::repo("tracks/straight.toml")
        ),
    )
    .unwrap();
    let mbench = common::repo("urdf/mbench_coach.urdf").display().to_string();
    let curve = common::repo("tracks/curve_r400.toml").display().to_string();
    let st = dir.join("study.toml");
    std::fs::write(
        &st,
        format!(
            "name = \"params\"\n\
             [[case]]\nname = \"base\"\nscenario = \"irr.toml\"\n\
             [[case]]\nname = \"slippery\"\nscenario = \"irr.toml\"\nfriction = 0.05\n\
             [[case]]\nname = \"high\"\nscenario = \"irr.toml\"\nspectrum = \"ore_b176_high\"\n\
             [[case]]\nname = \"seed2\"\nscenario = \"irr.toml\"\nirregularity_seed = 2\n\
             [[case]]\nname = \"mbench\"\nscenario = \"irr.toml\"\nvehicle = {mbench:?}\n\
             [[case]]\nname = \"curve\"\nscenario = \"irr.toml\"\ntrack = {curve:?}\n"
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let (ok, _, err) = run_cli(&[
        "study",
        "--study",
        &st.display().to_string(),
        "--out",
        &out.display().to_string(),
    ]);
    assert!(ok, "{err}");
    let study: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).unwrap()).unwrap();
    let case = |name: &str| -> serde_json::Value {
        study["cases"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["name"] == name)
            .unwrap()["summary"]
            .clone()
    };
    let q_max = |s: &serde_json::Value| {
        s["wheels"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w["vertical_force_n"]["max"].as_f64().unwrap())
            .fold(0.0, f64::max)
    };
    let base = case("base");
    // every override changes the run; the high-level spectrum's track is rougher
    for name in ["slippery", "high", "seed2", "mbench", "curve"] {
        assert_ne!(case(name)["wheels"], base["wheels"], "{name}");
    }
    assert!(
        q_max(&case("high")) > q_max(&base),
        "high {} ≤ low {}",
        q_max(&case("high")),
        q_max(&base)
    );
    // the other vehicle carries its own weight: 436 368 N on eight wheels
    let mean = case("mbench")["wheels"][0]["normal_force_n"]["mean"]
        .as_f64()
        .unwrap();
    assert!((mean / 54_546.0 - 1.0).abs() < 0.02, "{mean}");
    // study_summary.csv carries each case's parameters as run
    let mut csv = csv::Reader::from_path(out.join("study_summary.csv")).expect("summary table");
    let header: Vec<String> = csv.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<csv::StringRecord> = csv.records().map(|r| r.unwrap()).collect();
    let cell = |case: &str, col: &str| -> String {
        let r = rows.iter().find(|r| &r[0] == case).expect("a row per case");
        r[header.iter().position(|h| h == col).expect("a column")].to_string()
    };
    assert_eq!(cell("base", "friction"), "0.3");
    assert_eq!(cell("slippery", "friction"), "0.05");
    assert_eq!(cell("base", "spectrum"), "ore_b176_low");
    assert_eq!(cell("high", "spectrum"), "ore_b176_high");
    assert_eq!(
        (
            cell("base", "irregularity_seed").as_str(),
            cell("seed2", "irregularity_seed").as_str()
        ),
        ("1", "2")
    );
    assert!(cell("mbench", "vehicle").ends_with("mbench_coach.urdf"));
    assert!(cell("curve", "track").ends_with("curve_r400.toml"));
    // checked and blamed on the case's line
    let bad = dir.join("bad.toml");
    for (extra, says) in [
        ("friction = 3.0", "friction"),
        ("irregularity_seed = 3", "no [irregularities]"),
    ] {
        let plain = dir.join("plain.toml");
        std::fs::write(
            &plain,
            format!(
                "vehicle = {:?}\nrails = \"rigid\"\ndistance_m = 3.0\n[output]\nplots = false\n",
                common::repo("urdf/coach.urdf")
            ),
        )
        .unwrap();
        std::fs::write(
            &bad,
            format!(
                "name = \"bad\"\n[[case]]\nname = \"one\"\nscenario = \"plain.toml\"\n{extra}\n"
            ),
        )
        .unwrap();
        let (ok, _, err) = run_cli(&[
            "study",
            "--study",
            &bad.display().to_string(),
            "--out",
            &dir.join("o").display().to_string(),
        ]);
        assert!(!ok, "{extra}: ran");
        assert!(
            err.contains("rapier-rail: error:") && err.contains("bad.toml:5") && err.contains(says),
            "{extra}: {err}"
        );
        assert!(!dir.join("o/one").exists(), "{extra}: the case ran");
    }
}

/// `[[sweep]]`: friction × irregularity seed (2 × 2) expands into four named cases with the
/// right values; `zip` takes the lists side by side; bad sweeps are errors naming their line.
#[test]
fn a_sweep_expands_into_named_cases() {
    let dir = scratch("sweep");
    let sc = dir.join("irr.toml");
    std::fs::write(
        &sc,
        format!(
            "vehicle = {:?}\nrails = \"rigid\"\nspeed_kmh = 120.0\nstart_m = 50.0\n\
             distance_m = 4.0\ndt_s = 5e-4\n[irregularities]\nspectrum = \"ore_b176_low\"\n\
             fade_in_m = 1.0\n[output]\nplots = false\n",
            common::repo("urdf/coach.urdf")
        ),
    )
    .unwrap();
    let st = dir.join("study.toml");
    std::fs::write(
        &st,
        "name = \"sw\"\n\
         [[case]]\nname = \"plain\"\nscenario = \"irr.toml\"\n\
         [[sweep]]\nname = \"mu_seed\"\nscenario = \"irr.toml\"\nfriction = [0.2, 0.4]\n\
         irregularity_seed = [1, 2]\n\
         [[sweep]]\nname = \"z\"\nscenario = \"irr.toml\"\ncombine = \"zip\"\n\
         speed_kmh = [60.0, 90.0]\nfriction = [0.1, 0.5]\n",
    )
    .unwrap();
    let out = dir.join("out");
    let (ok, _, err) = run_cli(&[
        "study",
        "--study",
        &st.display().to_string(),
        "--out",
        &out.display().to_string(),
    ]);
    assert!(ok, "{err}");
    let mut csv = csv::Reader::from_path(out.join("study_summary.csv")).expect("summary table");
    let header: Vec<String> = csv.headers().unwrap().iter().map(String::from).collect();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<(String, String, String, String)> = csv
        .records()
        .map(|r| {
            let r = r.unwrap();
            (
                r[0].to_string(),
                r[col("friction")].to_string(),
                r[col("irregularity_seed")].to_string(),
                r[col("speed_kmh")].to_string(),
            )
        })
        .collect();
    let want = [
        ("plain", "0.3", "1", "120.0"),
        ("mu_seed_1", "0.2", "1", "120.0"),
        ("mu_seed_2", "0.2", "2", "120.0"),
        ("mu_seed_3", "0.4", "1", "120.0"),
        ("mu_seed_4", "0.4", "2", "120.0"),
        ("z_1", "0.1", "1", "60.0"),
        ("z_2", "0.5", "1", "90.0"),
    ];
    let got: Vec<(&str, &str, &str, &str)> = rows
        .iter()
        .map(|(a, b, c, d)| (a.as_str(), b.as_str(), c.as_str(), d.as_str()))
        .collect();
    assert_eq!(got, want);
    // each case's own directory and summary
    for (name, ..) in want {
        assert!(out.join(name).join("summary.json").exists(), "{name}");
    }
    // the headline results against every parameter the cases vary
    for param in ["speed_kmh", "friction", "irregularity_seed"] {
        for result in ["q_max_n", "y_q_max", "p0_max_pa"] {
            let png = out.join(format!("study_{result}_vs_{param}.png"));
            let img = image::open(&png).unwrap_or_else(|e| panic!("{}: {e}", png.display()));
            assert!(img.width() >= 1000, "{}", png.display());
        }
    }
    assert!(!out.join("study_q_max_n_vs_dt_s.png").exists());
    // bad sweeps: named by their line
    for (body, line, says) in [
        (
            "friction = [0.1]\nspeed_kmh = [50.0, 60.0]\ncombine = \"zip\"\n",
            2,
            "one length",
        ),
        ("", 2, "no list"),
        ("friction = [5.0]\n", 5, "friction"),
        ("frictoin = [0.1]\n", 5, "unknown field"),
    ] {
        let bad = dir.join("bad.toml");
        std::fs::write(
            &bad,
            format!("name = \"bad\"\n[[sweep]]\nname = \"s\"\nscenario = \"irr.toml\"\n{body}"),
        )
        .unwrap();
        let (ok, _, err) = run_cli(&[
            "study",
            "--study",
            &bad.display().to_string(),
            "--out",
            &dir.join("o").display().to_string(),
        ]);
        assert!(!ok, "{body}: ran");
        assert!(
            err.contains(&format!("bad.toml:{line}")) && err.contains(says),
            "{body}: {err}"
        );
    }
}

/// A derailed case is a result and the study's exit is clean, unless `--fail-on-derailment`.
#[test]
fn fail_on_derailment_fails_the_study_after_writing_it() {
    let dir = scratch("fail-on-derail");
    let st = dir.join("study.toml");
    std::fs::write(
        &st,
        format!(
            "name = \"d\"\n[[case]]\nname = \"climbs\"\nscenario = {:?}\n",
            common::repo("tracks/scenarios/flange_climb.toml")
                .display()
                .to_string()
        ),
    )
    .unwrap();
    let o = dir.join("out").display().to_string();
    let st = st.display().to_string();
    let (ok, _, err) = run_cli(&["study", "--study", &st, "--out", &o]);
    assert!(ok, "{err}");
    let (ok, report, err) =
        run_cli(&["study", "--study", &st, "--out", &o, "--fail-on-derailment"]);
    assert!(!ok, "exit 0 with --fail-on-derailment");
    assert!(
        err.contains("1 of 1 cases derailed") && err.contains("climbs"),
        "{err}"
    );
    assert!(report.contains("climbs"), "{report}");
    assert!(dir.join("out/study.json").exists() && dir.join("out/study_summary.csv").exists());
}
