//! `docs/getting-started.md`'s tutorial, run from its own files in `docs/tutorial/`: the
//! coach and the copy with a softer primary suspension through the tutorial's R 800 m curve.
#![cfg(feature = "cli")]

mod common;

use rapier_rail::app::output::TableColumn;
use rapier_rail::app::scenario::{RunRecord, Scenario};

/// The tutorial's vehicle is the shipped coach with exactly the change the tutorial makes.
#[test]
fn the_tutorial_vehicle_is_the_coach_with_the_one_change_it_describes() {
    let coach = std::fs::read_to_string(common::repo("urdf/coach.urdf")).expect("coach");
    let soft =
        std::fs::read_to_string(common::repo("docs/tutorial/soft_coach.urdf")).expect("copy");
    assert_eq!(coach.matches(r#"kx="2.8e7" ky="2.8e7""#).count(), 8);
    assert_eq!(
        soft,
        coach.replace(r#"kx="2.8e7" ky="2.8e7""#, r#"kx="5e6" ky="5e6""#)
    );
}

/// One tutorial run: its wheels.csv table and summary.
fn run(name: &str) -> (RunRecord, Scenario) {
    let file = common::repo(&format!("docs/tutorial/{name}.toml"));
    let sc = Scenario::from_file(&file).expect("the tutorial's scenario");
    let out = std::env::temp_dir().join(format!(
        "rapier-rail-tutorial-{name}-{}",
        std::process::id()
    ));
    let mut record = RunRecord::default();
    sc.run_keeping(&out, |_| {}, &mut record)
        .expect("the tutorial's run");
    let _ = std::fs::remove_dir_all(&out);
    (record, sc)
}

fn numbers<'a>(r: &'a RunRecord, name: &str) -> &'a [f64] {
    match r.table.column(name) {
        Some(TableColumn::Numbers(v)) => v,
        _ => panic!("no column {name}"),
    }
}

fn text<'a>(r: &'a RunRecord, name: &str) -> &'a [String] {
    match r.table.column(name) {
        Some(TableColumn::Text(v)) => v,
        _ => panic!("no column {name}"),
    }
}

/// Σ over the wheelsets of the track shift force ΣY, averaged over the run's last 0.5 s (in
/// the full curve) \[N\].
fn total_track_shift_n(r: &RunRecord) -> f64 {
    let (t, side, ws) = (numbers(r, "time_s"), text(r, "side"), text(r, "wheelset"));
    let shift = numbers(r, "track_shift_force_n");
    let end = t.iter().cloned().fold(f64::MIN, f64::max);
    let mut sums = std::collections::BTreeMap::<&str, (f64, usize)>::new();
    for i in 0..t.len() {
        if t[i] > end - 0.5 && side[i] == "left" {
            let e = sums.entry(ws[i].as_str()).or_default();
            e.0 += shift[i];
            e.1 += 1;
        }
    }
    assert_eq!(sums.len(), 4);
    sums.values().map(|(s, n)| s / *n as f64).sum()
}

#[test]
fn the_tutorials_runs_balance_the_curve_and_the_softer_primary_eases_the_flange() {
    let (stock, sc) = run("curving_coach");
    let (soft, _) = run("curving_soft");
    // in the full curve the wheelsets' track shift forces carry the vehicle's unbalanced
    // centripetal force: M (v²/R − g h/s), R 800 m, h 0.10 m, s 1.5 m, 120 km/h
    let v = 120.0 / 3.6;
    let m = sc.vehicle.total_mass_kg();
    let unbalanced = m * (v * v / 800.0 - 9.81 * 0.10 / 1.5);
    for r in [&stock, &soft] {
        let total = total_track_shift_n(r);
        assert!(
            (total / unbalanced - 1.0).abs() < 0.02,
            "ΣΣY {total} N, M a = {unbalanced} N"
        );
    }
    // the leading outer (left: the curve is to the right) wheel's flange force is lower with the
    // softer primary: its wheelsets steer more radially
    let y_max = |r: &RunRecord| {
        let s = r.summary.as_ref().expect("summary");
        let w = s
            .wheels
            .iter()
            .find(|w| w.id == "wheelset_1_left")
            .expect("leading outer wheel");
        w.lateral_force_n.max
    };
    let (a, b) = (y_max(&stock), y_max(&soft));
    assert!(
        b < 0.9 * a,
        "leading outer wheel Y max: coach {a} N, soft primary {b} N"
    );
}
