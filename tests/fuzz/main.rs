//! Fuzzing on stable Rust (cargo-fuzz needs nightly): property-based tests that mutate the
//! shipped valid files (see [`mutate`]) and feed them to every parser and to the command
//! line, asserting no panic, no abort, an error naming the file (never line 0), and each case
//! within [`runner::CASE_TIME`] and [`runner::CASE_MEMORY`] (counted by a global allocator).
//!
//! `cargo test --release --test fuzz` runs 2 000 cases per parser (`FUZZ_CASES=N` to change)
//! and 30 of the size dimensions ([`sizes`], `FUZZ_SIZE_CASES=N`);
//! `cargo test --release --test fuzz -- --ignored` soaks each parser for 10 minutes
//! (`FUZZ_SECONDS=S` to change) and prints the cases run.

#![cfg(feature = "cli")]

#[path = "../common/mod.rs"]
mod common;

mod alloc;
mod cli;
mod mutate;
mod runner;
mod sizes;

use std::path::Path;

use common::repo;
use rapier_rail::app::scenario::study::Study;
use rapier_rail::app::scenario::Scenario;
use rapier_rail::profile::{RailProfile, WheelProfile};
use rapier_rail::track::irregularity::read_profile;
use rapier_rail::track::TrackFile;
use rapier_rail::vehicle::VehicleModel;
use runner::{fuzz, Budget};

#[global_allocator]
static ALLOC: alloc::Counting = alloc::Counting;

fn read(path: &str) -> Vec<u8> {
    std::fs::read(repo(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Text with the repository-relative paths of the shipped scenarios made absolute (the
/// mutated copies live in a scratch directory).
fn absolute(path: &str) -> Vec<u8> {
    let root = repo("").display().to_string();
    String::from_utf8(read(path))
        .expect("utf-8")
        .replace("\"../../", &format!("\"{root}/"))
        .replace("\"../", &format!("\"{root}/tracks/"))
        .replace(
            "scenario = \"",
            &format!("scenario = \"{root}/tracks/scenarios/"),
        )
        .into_bytes()
}

/// The URDF seeds: every shipped vehicle, and each without its `rail:` elements.
fn urdf_seeds() -> Vec<(&'static str, Vec<u8>)> {
    let mut out = Vec::new();
    for f in std::fs::read_dir(repo("urdf")).expect("urdf/") {
        let p = f.expect("entry").path();
        let text = std::fs::read_to_string(&p).expect("urdf text");
        let plain: String = text
            .lines()
            .filter(|l| !l.contains("rail:"))
            .map(|l| format!("{l}\n"))
            .collect();
        out.push(("urdf", text.into_bytes()));
        out.push(("urdf", plain.into_bytes()));
    }
    out
}

fn toml_seeds(dir: &str, keep: impl Fn(&str) -> bool) -> Vec<(&'static str, Vec<u8>)> {
    let mut names: Vec<String> = std::fs::read_dir(repo(dir))
        .expect("dir")
        .map(|f| f.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml") && keep(n))
        .collect();
    names.sort();
    names
        .iter()
        .map(|n| ("toml", absolute(&format!("{dir}/{n}"))))
        .collect()
}

/// A plain profile rewritten in SIMPACK's layout (millimetres, z down for rails).
fn simpack(plain: &str, rail: bool) -> Vec<u8> {
    let mut s = String::from(
        "header.begin\n  version = 1\nheader.end\nspline.begin\n  units.len.f = 1000 ! mm\n  point.begin\n",
    );
    for l in plain.lines().filter(|l| !l.starts_with('#')) {
        let v: Vec<f64> = l.split(',').filter_map(|x| x.trim().parse().ok()).collect();
        if v.len() == 2 {
            let z = if rail { -v[1] } else { v[1] };
            s += &format!("    {} {}\n", v[0], z);
        }
    }
    s += "  point.end\nspline.end\n";
    s.into_bytes()
}

fn wheel_seeds() -> Vec<(&'static str, Vec<u8>)> {
    let plain = String::from_utf8(read("tracks/profiles/S1002.csv")).expect("utf-8");
    vec![
        ("csv", plain.clone().into_bytes()),
        ("prw", simpack(&plain, false)),
    ]
}

fn rail_seeds() -> Vec<(&'static str, Vec<u8>)> {
    let mut out = Vec::new();
    for f in ["60E1", "UIC60"] {
        let plain = String::from_utf8(read(&format!("tracks/profiles/{f}.csv"))).expect("utf-8");
        out.push(("csv", plain.clone().into_bytes()));
        out.push(("prr", simpack(&plain, true)));
    }
    out
}

fn s(p: &Path) -> String {
    p.display().to_string()
}

/// Each target: its name, seeds and parse.
type Target = (
    &'static str,
    fn() -> Vec<(&'static str, Vec<u8>)>,
    fn(&Path) -> Result<(), String>,
);

const TARGETS: &[Target] = &[
    ("urdf", urdf_seeds, |p| {
        VehicleModel::from_urdf_file(p)
            .map(|_| ())
            .map_err(|e| e.to_string())
    }),
    (
        "track",
        || toml_seeds("tracks", |_| true),
        |p| TrackFile::read(p).map(|_| ()).map_err(|e| e.to_string()),
    ),
    (
        "scenario",
        || toml_seeds("tracks/scenarios", |n| n != "seed_study.toml"),
        |p| {
            let sc = Scenario::from_file(p).map_err(|e| e.to_string())?;
            sc.build_track().map(|_| ()).map_err(|e| e.to_string())
        },
    ),
    (
        "study",
        || toml_seeds("tracks/scenarios", |n| n == "seed_study.toml"),
        |p| Study::from_file(p).map(|_| ()).map_err(|e| e.to_string()),
    ),
    ("wheel_profile", wheel_seeds, |p| {
        WheelProfile::load(&s(p))
            .map(|_| ())
            .map_err(|e| e.to_string())
    }),
    ("rail_profile", rail_seeds, |p| {
        RailProfile::load(&s(p))
            .map(|_| ())
            .map_err(|e| e.to_string())
    }),
    (
        "irregularity",
        || vec![("csv", read("tracks/irregularities/dip_30mm.csv"))],
        |p| read_profile(p, 1.0).map(|_| ()).map_err(|e| e.to_string()),
    ),
];

fn target(name: &str) -> &'static Target {
    TARGETS.iter().find(|t| t.0 == name).expect("target")
}

fn run(name: &str, budget: Budget) -> u64 {
    let (name, seeds, parse) = target(name);
    fuzz(name, &seeds(), budget, parse)
}

macro_rules! targets {
    ($($t:ident, $soak:ident;)*) => {$(
        #[test]
        fn $t() {
            run(stringify!($t), Budget::ci(2_000));
        }
        #[test]
        #[ignore = "soak: 10 minutes (FUZZ_SECONDS)"]
        fn $soak() {
            run(stringify!($t), Budget::soak());
        }
    )*};
}

targets! {
    urdf, soak_urdf;
    track, soak_track;
    scenario, soak_scenario;
    study, soak_study;
    wheel_profile, soak_wheel_profile;
    rail_profile, soak_rail_profile;
    irregularity, soak_irregularity;
}
