//! The time loop's accuracy, measured as `rapier-rail step-study` measures it: the wheel forces
//! Q and Y low-passed at 20 Hz and the mean of the five largest Q peaks, against the same run
//! at 12.5 µs, and the observed order of their errors as the step halves (a convergence study:
//! no stored figure). Short cases with the shipped ORE B176 low irregularities: seconds each
//! in release.

#![cfg(feature = "cli")]

mod common;

use rapier_rail::app::scenario::step_study::StepStudy;
use rapier_rail::app::scenario::Scenario;

/// A scratch directory, removed when dropped.
struct Scratch(std::path::PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let d = std::env::temp_dir().join(format!("rapier-rail-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("scratch directory");
        Self(d)
    }
    fn path(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A short copy of the shipped `straight_irregular.toml` (80 m from 50 m, the first 20 m left
/// out of the errors while the irregularities fade in) in `dir`, with `extra` lines.
fn short_case(
    dir: &std::path::Path,
    name: &str,
    speed_kmh: f64,
    extra: &str,
) -> std::path::PathBuf {
    let text = format!(
        "name = \"{name}\"\n\
         vehicle = \"{}\"\n\
         track = \"{}\"\n\
         speed_kmh = {speed_kmh}\n\
         start_m = 50.0\n\
         distance_m = 80.0\n\
         dt_s = 2e-4\n\
         {extra}\n\
         [irregularities]\n\
         spectrum = \"ore_b176_low\"\n\
         seed = 1\n\
         wavelength_min_m = 1.0\n\
         wavelength_max_m = 120.0\n\
         fade_in_m = 20.0\n\
         [output]\n\
         record_from_m = 20.0\n\
         plots = false\n",
        common::repo("urdf/coach.urdf").display(),
        common::repo("tracks/straight.toml").display(),
    );
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).expect("write the scenario");
    path
}

/// The order of the errors `f` over the whole span of the runs (first to last step).
fn span_order(
    study: &StepStudy,
    f: fn(&rapier_rail::app::scenario::step_study::StepErrors) -> f64,
) -> f64 {
    let (a, b) = (&study.runs[0], &study.runs[study.runs.len() - 1]);
    (f(&b.errors).abs() / f(&a.errors).abs()).ln() / (b.dt_s / a.dt_s).ln()
}

/// Prints the study and checks the observed orders of Q and Y between 50 and 200 µs: over the
/// span at least 1.8 (second order), between successive steps at least 1.6.
fn assert_second_order(study: &StepStudy) {
    for r in &study.runs {
        println!(
            "{} dt {:5.0} µs: Q {:.5} %  Y {:.5} %  peaks {:+.5} %",
            study.scenario,
            r.dt_s * 1e6,
            100.0 * r.errors.q_20hz,
            100.0 * r.errors.y_20hz,
            100.0 * r.errors.q_peaks5
        );
    }
    println!("orders {:?}", study.observed_order);
    let (q, y) = (
        span_order(study, |e| e.q_20hz),
        span_order(study, |e| e.y_20hz),
    );
    assert!(
        q >= 1.8 && y >= 1.8,
        "orders over 50–200 µs: Q {q:.2}, Y {y:.2}"
    );
    for o in study
        .observed_order
        .q_20hz
        .iter()
        .chain(&study.observed_order.y_20hz)
    {
        assert!(*o >= 1.6, "an order between successive steps: {o:.2}");
    }
}

#[test]
fn rigid_track_loop_is_second_order_in_the_20_hz_forces() {
    let dir = Scratch::new("order-rigid");
    let path = short_case(dir.path(), "rigid_short", 160.0, "rails = \"rigid\"");
    let sc = Scenario::from_file(&path).expect("scenario");
    let study = sc
        .step_study(&[5e-5, 1e-4, 2e-4], 1.25e-5, |_| {})
        .expect("study");
    assert_second_order(&study);
}

#[test]
fn step_study_command_gives_the_contract_fields_and_second_order_on_flexible_track() {
    let dir = Scratch::new("order-flexible");
    let path = short_case(dir.path(), "flexible_short", 180.0, "");
    let out = dir.path().join("plot");
    let (ok, stdout, stderr) = common::run_cli(&[
        "step-study",
        path.to_str().expect("utf-8 path"),
        "--dt",
        "2e-4,1e-4,5e-5",
        "--json",
        "--out",
        out.to_str().expect("utf-8 path"),
    ]);
    assert!(ok, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("JSON");
    // the contract's fields
    assert_eq!(v["reference_dt_s"].as_f64(), Some(1.25e-5));
    let runs = v["runs"].as_array().expect("runs");
    assert_eq!(runs.len(), 3);
    let dts: Vec<f64> = runs.iter().filter_map(|r| r["dt_s"].as_f64()).collect();
    assert_eq!(dts, [5e-5, 1e-4, 2e-4], "by growing step");
    for r in runs {
        assert!(r["real_time_factor"].as_f64().is_some_and(|x| x > 0.0));
        for k in ["q_20hz", "y_20hz", "q_peaks5", "q_max", "y_q_max"] {
            assert!(r["errors"][k].as_f64().is_some_and(f64::is_finite), "{k}");
        }
    }
    for k in ["q_20hz", "y_20hz", "q_peaks5"] {
        assert_eq!(
            v["observed_order"][k].as_array().map(Vec::len),
            Some(2),
            "{k}"
        );
    }
    let study: StepStudy = serde_json::from_value(v).expect("the study's type");
    assert_second_order(&study);
}

#[test]
fn shipped_step_meets_the_stated_accuracy_on_a_short_case() {
    // the shipped straight_irregular.toml's own step at the study's highest speed on straight
    // track: Q 20 Hz ≤ 0.3 %, Y 20 Hz ≤ 0.5 %, peaks ≤ 0.3 % (docs/time_step.md)
    let shipped = Scenario::from_file(common::repo("tracks/scenarios/straight_irregular.toml"))
        .expect("shipped scenario");
    let dt = shipped.spec.dt_s;
    let dir = Scratch::new("order-shipped");
    let path = short_case(dir.path(), "shipped_step", 220.0, "");
    let sc = Scenario::from_file(&path).expect("scenario");
    let study = sc.step_study(&[dt], 1.25e-5, |_| {}).expect("study");
    let e = study.runs[0].errors;
    println!("dt {dt}: {e:?}");
    assert!(
        e.q_20hz <= 3e-3 && e.y_20hz <= 5e-3 && e.q_peaks5.abs() <= 3e-3,
        "{e:?}"
    );
}
