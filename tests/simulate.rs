//! `rapier-rail simulate` and `rapier-rail study`: the contract outputs, repeatability, atomic
//! writes, shards.
// the command line and the scenario runner are the application (feature `cli`)
#![cfg(feature = "cli")]

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rapier-rail"))
}

/// A fresh empty directory under the system's temporary directory.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rapier-rail-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temporary directory");
    d
}

/// Writes a scenario into `dir` with absolute paths to the repository's files.
fn scenario(dir: &Path, name: &str, body: &str) -> PathBuf {
    let text = format!(
        "vehicle = {:?}\ntrack = {:?}\n{body}",
        common::repo("urdf/coach.urdf").display().to_string(),
        common::repo("tracks/straight.toml").display().to_string(),
    );
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).expect("write scenario");
    p
}

fn simulate(file: &Path, out: &Path, extra: &[&str]) -> (bool, String) {
    let o = bin()
        .arg("simulate")
        .arg(file)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .expect("run the binary");
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn read_json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).expect("json file")).expect("valid JSON")
}

#[test]
fn simulate_straight_rigid_summary_plots_and_static_wheel_loads() {
    let dir = scratch("straight");
    let out = dir.join("out");
    // the shipped scenario, shortened
    let (ok, err) = simulate(
        &common::repo("tracks/scenarios/straight_rigid.toml"),
        &out,
        &["--speed-kmh", "120"],
    );
    assert!(ok, "{err}");
    let s = read_json(&out.join("summary.json"));
    assert!(s["realtime_factor"].as_f64().expect("realtime_factor") > 0.0);
    let t = s["simulated_s"].as_f64().expect("simulated_s");
    assert!((t - 300.0 / (120.0 / 3.6)).abs() < 1e-3, "simulated {t} s");
    let wheels = s["wheels"].as_array().expect("wheels");
    assert_eq!(wheels.len(), 8);
    // 56 000 kg on eight wheels
    let static_n = 56_000.0 * rapier_rail::STANDARD_GRAVITY_M_S2 / 8.0;
    for (i, w) in wheels.iter().enumerate() {
        assert!(w["id"].is_string());
        assert_eq!(w["side"], if i % 2 == 0 { "left" } else { "right" });
        let f = &w["normal_force_n"];
        for key in ["min", "max", "mean", "mean_of_5_largest"] {
            assert!(f[key].is_f64(), "{key} in {w}");
        }
        let q = w["vertical_force_n"]["mean"].as_f64().expect("mean Q");
        assert!(
            (q - static_n).abs() / static_n < 0.005,
            "{}: mean vertical wheel force {q:.1} N vs {static_n:.1} N",
            w["id"]
        );
        let n = f["mean"].as_f64().expect("mean");
        assert!(
            (n - static_n).abs() / static_n < 0.005,
            "{}: mean normal force {n:.1} N vs {static_n:.1} N",
            w["id"]
        );
    }
    for png in [
        "normal_force.png",
        "contact_ellipse.png",
        "peak_pressure.png",
    ] {
        let img = image::open(out.join(png)).unwrap_or_else(|e| panic!("{png}: {e}"));
        assert_eq!((img.width(), img.height()), (1200, 600), "{png}");
    }
    // the CSV: one row per wheel and sample, every 2 ms
    let text = std::fs::read_to_string(out.join("wheels.csv")).expect("wheels.csv");
    let mut rows = csv::Reader::from_reader(text.as_bytes());
    let header = rows.headers().expect("header").clone();
    for col in [
        "time_s",
        "distance_m",
        "wheel",
        "side",
        "normal_force_n",
        "p1_normal_force_n",
        "p1_creep_force_x_n",
        "p1_creep_force_y_n",
        "p1_a_m",
        "p1_b_m",
        "p1_p0_pa",
        "p1_y_wheel_m",
        "p1_y_rail_m",
        "p1_creepage_x",
        "p1_creepage_y",
        "p1_spin_1pm",
        "p1_wear_number_n",
        "rail_deflection_m",
    ] {
        assert!(header.iter().any(|h| h == col), "column {col} missing");
    }
    let n_rows = rows.records().count();
    let expected = (t / 2e-3).round() as usize * 8;
    assert!(
        n_rows.abs_diff(expected) <= 8,
        "{n_rows} rows, expected {expected}"
    );
    // no temporary file left behind
    for e in std::fs::read_dir(&out).expect("out dir").flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        assert!(!name.starts_with('.'), "left over: {name}");
    }
}

#[test]
fn same_seed_same_csv_and_another_seed_differs() {
    let dir = scratch("repeat");
    let body = |seed: u32| {
        format!(
            "speed_kmh = 150.0\ndistance_m = 25.0\n[irregularities]\nspectrum = \"ore_b176_high\"\nseed = {seed}\nfade_in_m = 5.0\n[output]\nplots = false\n"
        )
    };
    let a = scenario(&dir, "a", &body(7));
    let c = scenario(&dir, "c", &body(8));
    let mut csvs = Vec::new();
    for (file, out) in [(&a, "o1"), (&a, "o2"), (&c, "o3")] {
        let (ok, err) = simulate(file, &dir.join(out), &[]);
        assert!(ok, "{err}");
        csvs.push(std::fs::read(dir.join(out).join("wheels.csv")).expect("csv"));
    }
    assert!(csvs[0].len() > 10_000);
    assert!(csvs[0] == csvs[1], "two runs with the same seed differ");
    assert!(csvs[0] != csvs[2], "another seed gives the same track");
}

#[test]
fn an_interrupted_run_leaves_no_result() {
    let dir = scratch("kill");
    let file = scenario(&dir, "long", "speed_kmh = 100.0\ndistance_m = 2000.0\n");
    let out = dir.join("out");
    let mut child = bin()
        .arg("simulate")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .spawn()
        .expect("start");
    // wait until the run has started writing, then kill it
    let t0 = Instant::now();
    loop {
        let started = std::fs::read_dir(&out)
            .map(|d| {
                d.flatten()
                    .any(|e| e.file_name().to_string_lossy().starts_with(".wheels"))
            })
            .unwrap_or(false);
        if started || t0.elapsed() > Duration::from_secs(60) {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
    assert!(
        child.try_wait().expect("status").is_none(),
        "the run ended before it was killed"
    );
    child.kill().expect("kill");
    let _ = child.wait();
    for f in ["summary.json", "wheels.csv", "normal_force.png"] {
        assert!(!out.join(f).exists(), "{f} written by a killed run");
    }
    // the killed run's hidden temporaries are removed by the next run into the directory
    let hidden = |out: &Path| -> Vec<String> {
        std::fs::read_dir(out)
            .map(|d| {
                d.flatten()
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .filter(|n| n.starts_with('.') && n.contains(".tmp"))
                    .collect()
            })
            .unwrap_or_default()
    };
    assert!(
        !hidden(&out).is_empty(),
        "the killed run left no temporary to clean"
    );
    let short = scenario(&dir, "short", "speed_kmh = 100.0\ndistance_m = 5.0\n");
    let (ok, err) = simulate(&short, &out, &[]);
    assert!(ok, "{err}");
    assert!(hidden(&out).is_empty(), "left: {:?}", hidden(&out));
}

#[test]
fn bad_scenarios_name_file_line_and_value() {
    let dir = scratch("bad");
    for (body, want) in [
        ("speed_kmh = 100.0\nsped = 3\n", ":4:"),
        ("speed_kmh = -5.0\n", "speed_kmh"),
        ("distance_m = 10.0\nduration_s = 2.0\n", "not both"),
        ("[irregularities]\nspectrum = \"ore_b176_medium\"\n", ":4:"),
        ("[output]\nplot_wheelset = 9\n", "plot_wheelset"),
        ("distance_m = 1e5\n", "beyond the track"),
        ("tangential = \"magic\"\n", ":3:"),
        ("fastsim_points = 1\n", "fastsim_points"),
    ] {
        let f = scenario(&dir, "bad", body);
        let (ok, err) = simulate(&f, &dir.join("out"), &[]);
        assert!(!ok, "{body} accepted");
        assert!(
            err.contains("bad.toml") && err.contains(want),
            "{body}: {err}"
        );
    }
    let (ok, err) = simulate(&dir.join("missing.toml"), &dir.join("out"), &[]);
    assert!(!ok && err.contains("missing.toml"), "{err}");
}

#[test]
fn shards_join_to_the_unsharded_study() {
    let dir = scratch("shards");
    scenario(
        &dir,
        "short",
        "distance_m = 12.0\n[irregularities]\nspectrum = \"ore_b176_low\"\nfade_in_m = 2.0\n[output]\nplots = false\n",
    );
    let study = dir.join("study.toml");
    std::fs::write(
        &study,
        "name = \"small\"\n[[case]]\nname = \"s100\"\nscenario = \"short.toml\"\nspeed_kmh = 100.0\n\
         [[case]]\nname = \"s200\"\nscenario = \"short.toml\"\nspeed_kmh = 200.0\n\
         [[case]]\nname = \"s300\"\nscenario = \"short.toml\"\nspeed_kmh = 300.0\n\
         [ellipse]\nloads_n = [12000.0, 22000.0]\nshift_max_m = 0.002\nshift_step_m = 0.001\n",
    )
    .expect("study file");
    let run = |out: &Path, shard: Option<&str>| {
        let mut c = bin();
        c.arg("study")
            .arg("--study")
            .arg(&study)
            .arg("--out")
            .arg(out);
        if let Some(s) = shard {
            c.args(["--shard", s]);
        }
        let o = c.output().expect("run");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let whole = dir.join("whole");
    run(&whole, None);
    let sharded = dir.join("sharded");
    run(&sharded, Some("1/2"));
    assert!(
        !sharded.join("study.json").exists(),
        "joined with a shard missing"
    );
    let said = run(&sharded, Some("2/2"));
    assert!(said.contains("joined"), "{said}");
    let (a, b) = (
        read_json(&whole.join("study.json")),
        read_json(&sharded.join("study.json")),
    );
    assert_eq!(common::untimed(&a), common::untimed(&b));
    assert_eq!(a["ellipse"], b["ellipse"]);
    assert_eq!(a["cases"].as_array().map(Vec::len), Some(3));
    assert!(!a["ellipse"].as_array().expect("ellipse").is_empty());
    // each case's own summary.json is the one in study.json
    let own = read_json(&sharded.join("s200").join("summary.json"));
    assert_eq!(own["wheels"], b["cases"][1]["summary"]["wheels"]);
    // an explicit merge gives the same file
    std::fs::remove_file(sharded.join("study.json")).expect("remove");
    let o = bin()
        .args(["study", "--merge", "--out"])
        .arg(&sharded)
        .output()
        .expect("merge");
    assert!(o.status.success());
    assert_eq!(
        common::untimed(&read_json(&sharded.join("study.json"))),
        common::untimed(&b)
    );
    // a bad shard
    let o = bin()
        .args(["study", "--shard", "3/2", "--study"])
        .arg(&study)
        .arg("--out")
        .arg(&sharded)
        .output()
        .expect("run");
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("3/2"));
}

#[test]
fn the_ellipse_sweep_follows_hertz_scaling_with_load() {
    // at one shift the geometry is the same for every load: a, b ∝ N^(1/3), p0 ∝ N^(1/3)
    let dir = scratch("ellipse");
    let spec = rapier_rail::app::scenario::study::EllipseSpec {
        loads_n: vec![12_000.0, 22_000.0],
        shift_max_m: 0.0,
        shift_step_m: 0.001,
    };
    let pts = rapier_rail::app::scenario::study::ellipse_sweep(&spec, &dir).expect("sweep");
    let at = |n: f64| {
        pts.iter()
            .find(|p| p.load_n == n && p.side == "left")
            .expect("a point")
    };
    let (p1, p2) = (at(12_000.0), at(22_000.0));
    let k = (22.0f64 / 12.0).powf(1.0 / 3.0);
    for (x1, x2, what) in [
        (p1.a_m, p2.a_m, "a"),
        (p1.b_m, p2.b_m, "b"),
        (p1.p0_pa, p2.p0_pa, "p0"),
    ] {
        assert!(
            (x2 / x1 / k - 1.0).abs() < 0.01,
            "{what}: {x1} → {x2}, ratio {} vs {k}",
            x2 / x1
        );
    }
    assert!(image::open(dir.join("contact_ellipse.png")).is_ok());
}

#[test]
fn shipped_scenarios_and_the_seed_study_read_and_build() {
    use rapier_rail::app::scenario::study::Study;
    use rapier_rail::app::scenario::Scenario;
    for name in [
        "straight_rigid",
        "straight_irregular",
        "turnout_through",
        "turnout_diverging",
        "flange_climb",
        "curve_r400",
    ] {
        let s = Scenario::from_file(common::repo(&format!("tracks/scenarios/{name}.toml")))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.name, name);
        let track = s.build_track().unwrap_or_else(|e| panic!("{name}: {e}"));
        let rigid = ["straight_rigid", "flange_climb", "curve_r400"];
        assert_eq!(track.flexible.is_some(), !rigid.contains(&name), "{name}");
        assert_eq!(
            track.irregularity.is_some(),
            name == "straight_irregular",
            "{name}"
        );
        assert_eq!(
            track.turnout.is_some(),
            name.starts_with("turnout"),
            "{name}"
        );
    }
    let study = Study::from_file(common::repo("tracks/scenarios/seed_study.toml")).expect("study");
    // (a) three speeds, (b) 2 + 1, (c) two, (d) the ellipse sweep
    assert_eq!(study.job_count(), 9);
    for i in 0..study.spec.cases.len() {
        let s = study.scenario(i).expect("case scenario");
        s.build_track().expect("case track");
    }
    let e = study.spec.ellipse.as_ref().expect("ellipse");
    assert_eq!(e.loads_n, vec![12_000.0, 13_000.0, 17_000.0, 22_000.0]);
}

#[test]
fn flange_climb_scenario_derails_and_writes_a_flagged_summary() {
    let out = scratch("flange_climb");
    let (ok, err) = simulate(
        &common::repo("tracks/scenarios/flange_climb.toml"),
        &out,
        &[],
    );
    assert!(!ok, "the run must stop with a derailment");
    assert!(err.contains("derailment at t ="), "{err}");
    let summary = read_json(&out.join("summary.json"));
    let d = &summary["derailed"];
    assert_eq!(d["wheelset"], "wheelset_1");
    assert_eq!(d["side"], "left");
    let t = d["time_s"].as_f64().expect("time");
    assert!((summary["simulated_s"].as_f64().unwrap() - t).abs() < 1e-9);
    // the wheel lifted by the flange's height (S1002: 28 mm) or ran onto the rail head
    let lift = d["wheel_lift_m"].as_f64().unwrap();
    assert!(lift > 0.02, "lift {lift}");
    let w = &summary["wheels"][0];
    assert_eq!(w["id"], "wheelset_1_left");
    assert!(w["wheel_lift_m"]["max"].as_f64().unwrap() > 0.02);
    assert!(w["y_q_2m_max"].as_f64().unwrap() > 0.8);
    // Nadal in the time loop: while the flange climbs (the wheel 2–5 mm up) the left wheel's
    // Y/Q sits on Nadal's limit at its contact angle (the quasi-static climb, dynamically)
    let csv = std::fs::read_to_string(out.join("wheels.csv")).expect("wheels.csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (wheel, yq, nadal, lift) = (
        col("wheel"),
        col("y_q"),
        col("nadal_limit"),
        col("wheel_lift_m"),
    );
    let climbing: Vec<(f64, f64)> = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|r| r[wheel] == "wheelset_1_left")
        .filter_map(|r| {
            let l: f64 = r[lift].parse().ok()?;
            if !(0.002..0.005).contains(&l) {
                return None;
            }
            Some((r[yq].parse().ok()?, r[nadal].parse().ok()?))
        })
        .collect();
    assert!(!climbing.is_empty(), "no samples while climbing");
    for (q, n) in &climbing {
        assert!((q / n - 1.0).abs() < 0.1, "Y/Q {q} against Nadal {n}");
    }
}

#[test]
fn the_benchmark_coach_writes_its_elements_through_a_curve() {
    let dir = scratch("elements");
    let out = dir.join("out");
    let text = format!(
        "name = \"elements\"\nvehicle = {:?}\ntrack = {:?}\nrails = \"rigid\"\nspeed_kmh = 100.0\n\
         start_m = 20.0\ndistance_m = 160.0\ndt_s = 2.5e-4\n[output]\nsample_interval_s = 5e-3\n\
         plots = false\nelements = true\n",
        common::repo("urdf/mbench_coach.urdf").display().to_string(),
        common::repo("tracks/curve_r400.toml").display().to_string(),
    );
    let file = dir.join("elements.toml");
    std::fs::write(&file, text).unwrap();
    let (ok, err) = simulate(&file, &out, &[]);
    assert!(ok, "{err}");
    let summary = read_json(&out.join("summary.json"));
    let elements = summary["elements"].as_array().unwrap();
    assert_eq!(elements.len(), 16);
    let bars = summary["anti_roll_bars"].as_array().unwrap();
    assert_eq!(bars.len(), 2);
    let csv = std::fs::read_to_string(out.join("elements.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let (fx, series) = (
        col("yaw_damper_front_left_fx_n"),
        col("yaw_damper_front_left_series_fx_n"),
    );
    let torsion = col("anti_roll_front_torsion_rad");
    let mut max_torsion = 0.0f64;
    let mut rows = 0;
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert!(v.iter().all(|x| x.is_finite()));
        // the yaw damper has no spring of its own: its force is its branch's
        assert!((v[fx] - v[series]).abs() <= 1e-9 * v[fx].abs().max(1.0));
        max_torsion = max_torsion.max(v[torsion].abs());
        rows += 1;
    }
    assert!(rows > 100, "{rows}");
    // the bar twists in the curve (cant deficiency rolls the carbody) and the summary's maximum
    // over every step covers the samples' one
    let summary_torsion = bars[0]["max_abs_torsion_rad"].as_f64().unwrap();
    assert!(max_torsion > 1e-4, "{max_torsion}");
    assert!(summary_torsion >= max_torsion && summary_torsion < 1.2 * max_torsion);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Nadal's criterion only where it means something: on `curve_r400` the outer wheels run on
/// their treads near the flange root, where Nadal's limit tan(γ − arctan μ) passes through zero
/// and Y/Q over it reached 4012 on `wheelset_1_right`. The limit (and the ratio) is now given on
/// flange contact only — the largest contact angle at least 15° above arctan μ — and empty
/// elsewhere, never negative.
#[test]
fn nadal_ratio_and_limit_only_on_flange_contact() {
    let dir = scratch("nadal");
    let out = dir.join("out");
    let (ok, err) = simulate(&common::repo("tracks/scenarios/curve_r400.toml"), &out, &[]);
    assert!(ok, "{err}");
    let summary = read_json(&out.join("summary.json"));
    for w in summary["wheels"].as_array().expect("wheels") {
        let r = &w["nadal_ratio_max"];
        assert!(
            r.is_null() || r.as_f64().is_some_and(|r| (0.0..2.0).contains(&r.abs())),
            "{}: {r}",
            w["id"]
        );
    }
    let csv = std::fs::read_to_string(out.join("wheels.csv")).expect("wheels.csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let nadal = col("nadal_limit");
    let angles: Vec<usize> = (1..=4)
        .map(|i| col(&format!("p{i}_contact_angle_rad")))
        .collect();
    let margin = 0.3f64.atan() + 15f64.to_radians();
    let (mut blank, mut given) = (0, 0);
    for l in lines {
        let r: Vec<&str> = l.split(',').collect();
        let gamma = angles
            .iter()
            .filter_map(|&c| r[c].parse::<f64>().ok())
            .fold(f64::NEG_INFINITY, f64::max);
        if r[nadal].is_empty() {
            blank += 1;
            assert!(gamma < margin, "no limit at a flange angle {gamma}");
        } else {
            given += 1;
            let n: f64 = r[nadal].parse().expect("a number");
            assert!(
                gamma >= margin && n >= 15f64.to_radians().tan() - 1e-12,
                "{n} at {gamma}"
            );
        }
    }
    // the run has tread contact everywhere and flange contact on the outer wheels in the curve
    assert!(blank > 0, "no tread samples");
    println!("nadal_limit: {given} samples on the flange, {blank} blank");
}

#[test]
fn a_plot_that_cannot_be_written_keeps_the_runs_numbers() {
    // on a full disk the run ended with the plot's error and its summary.json was lost; here a
    // directory where a plot goes makes the plot fail the same way
    let d = std::env::temp_dir().join(format!("rr-plot-fails-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("out/normal_force.png")).unwrap();
    let sc = d.join("s.toml");
    std::fs::write(
        &sc,
        format!(
            "name = \"s\"\nvehicle = \"{}\"\ntrack = \"{}\"\nrails = \"rigid\"\nstart_m = 50.0\ndistance_m = 2.0\n",
            common::repo("urdf/coach.urdf").display(),
            common::repo("tracks/straight.toml").display()
        ),
    )
    .unwrap();
    let out = d.join("out");
    let (ok, _, err) = common::run_cli(&[
        "simulate",
        &sc.display().to_string(),
        "--out",
        &out.display().to_string(),
    ]);
    assert!(!ok && err.contains("normal_force.png"), "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(summary["plot_error"]
        .as_str()
        .unwrap()
        .contains("normal_force.png"));
    assert!(summary["wheels"].as_array().unwrap().len() == 8);
    assert!(
        std::fs::read_to_string(out.join("wheels.csv"))
            .unwrap()
            .lines()
            .count()
            > 10
    );
}

/// Without a terminal (a batch job's log) a run reports its progress as plain lines, with the
/// time left (`RAPIER_RAIL_PROGRESS_S` seconds apart; nothing was printed at all).
#[test]
fn progress_goes_to_a_log_as_plain_lines_with_the_time_left() {
    let dir = scratch("progress-log");
    let file = scenario(
        &dir,
        "logged",
        "rails = \"rigid\"\nspeed_kmh = 100.0\ndistance_m = 20.0\n[output]\nplots = false\n",
    );
    let o = bin()
        .arg("simulate")
        .arg(&file)
        .arg("--out")
        .arg(dir.join("out"))
        .env("RAPIER_RAIL_PROGRESS_S", "0")
        .output()
        .expect("run the binary");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("rapier-rail: logged:") && l.contains(" of 20 m"))
        .collect();
    assert!(lines.len() >= 2, "{err}");
    assert!(
        lines.iter().all(|l| l.contains("faster than real time")),
        "{err}"
    );
    assert!(lines.iter().any(|l| l.contains("s left")), "{err}");
}

/// `[output] plot_wheelset` takes the wheelset's link name as well as its position from the
/// front (a position had been the only way, and read as a link's number): the plots of
/// `"wheelset_3"` are those of position 3 on the coach (wheelsets numbered front to rear),
/// and an unknown link is an error listing the vehicle's.
#[test]
fn plot_wheelset_takes_a_link_name() {
    let dir = scratch("plot-wheelset");
    // the same scenario name in each (the plot's title carries it): the plots compare by bytes
    let png = |sub: &str, choice: &str| {
        let d = dir.join(sub);
        std::fs::create_dir_all(&d).unwrap();
        let f = scenario(
            &d,
            "run",
            &format!("rails = \"rigid\"\ndistance_m = 3.0\n[output]\nplot_wheelset = {choice}\n"),
        );
        let out = d.join("out");
        let (ok, err) = simulate(&f, &out, &[]);
        assert!(ok, "{choice}: {err}");
        let bytes = std::fs::read(out.join("normal_force.png")).expect("the plot");
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        bytes.hash(&mut h);
        h.finish()
    };
    let by_name = png("by_name", "\"wheelset_3\"");
    assert_eq!(
        by_name,
        png("by_position", "3"),
        "wheelset_3 is not position 3"
    );
    assert_ne!(
        by_name,
        png("front", "1"),
        "wheelset_3 plotted as the front one"
    );
    let f = scenario(
        &dir,
        "unknown",
        "[output]\nplot_wheelset = \"wheelset_9\"\n",
    );
    let (ok, err) = simulate(&f, &dir.join("o"), &[]);
    assert!(!ok, "an unknown link was accepted");
    assert!(
        err.contains("wheelset_9") && err.contains("wheelset_1, wheelset_2"),
        "{err}"
    );
}
