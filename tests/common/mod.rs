//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

pub mod hostile;

use rapier_rail::vehicle::VehicleModel;

/// Path of a file in the repository.
pub fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// A file of `../shared/reference`, or `None` after saying that the test skips (a fresh
/// clone has no `../shared`).
pub fn shared(path: &str) -> Option<PathBuf> {
    let p = repo("../shared/reference").join(path);
    if p.exists() {
        Some(p)
    } else {
        eprintln!(
            "SKIPPED: {} not found (../shared is absent on a fresh clone)",
            p.display()
        );
        None
    }
}

/// The seed's coach.
pub fn coach() -> VehicleModel {
    VehicleModel::from_urdf_file(repo("urdf/coach.urdf")).expect("urdf/coach.urdf loads")
}

/// RMS of a series.
pub fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

/// Runs the `rapier-rail` binary with `args`: (success, stdout, stderr).
#[cfg(feature = "cli")]
pub fn run_cli(args: &[&str]) -> (bool, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rapier-rail"))
        .args(args)
        .output()
        .expect("the binary runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A study's case summaries without the timings (which differ from run to run).
#[cfg(feature = "cli")]
pub fn untimed(study: &serde_json::Value) -> Vec<serde_json::Value> {
    study["cases"]
        .as_array()
        .expect("cases")
        .iter()
        .map(|c| {
            let mut c = c.clone();
            for k in ["realtime_factor", "wall_s"] {
                c["summary"].as_object_mut().expect("summary").remove(k);
            }
            c
        })
        .collect()
}

/// The sum of every wheel's load in a `statics --json` output \[N\].
pub fn total_wheel_load(statics: &serde_json::Value) -> f64 {
    statics["wheel_loads_n"]
        .as_array()
        .expect("wheel_loads_n")
        .iter()
        .flat_map(|w| w.as_array().expect("a wheelset's loads").iter())
        .map(|q| q.as_f64().expect("a load"))
        .sum()
}
