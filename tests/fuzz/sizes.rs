//! The size dimensions: valid inputs of random size — links in a chain of fixed joints,
//! wheelsets under one carbody, attributes on one element, a scenario's steps (distance over
//! time step) — each read (and a vehicle's linear model built, or refused for its size) within
//! [`super::runner::CASE_TIME`] and [`super::runner::CASE_MEMORY`], an error naming the file.

use std::path::Path;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

use super::common::repo;
use super::runner::{one_case, scratch};
use rapier_rail::analytical::{LinearModel, LinearModelOptions};
use rapier_rail::app::scenario::Scenario;
use rapier_rail::vehicle::VehicleModel;

/// One sized input.
#[derive(Clone, Debug)]
enum Size {
    /// A chain of this many links, each fixed to the last, below the coach's carbody.
    Chain(usize),
    /// One carbody on this many wheelsets.
    Wheelsets(usize),
    /// This many attributes on one link.
    Attributes(usize),
    /// A scenario over this distance \[m\] at this step \[s\].
    Steps(f64, f64),
}

fn size() -> impl Strategy<Value = Size> {
    prop_oneof![
        (1..30_000usize).prop_map(Size::Chain),
        (1..3_000usize).prop_map(Size::Wheelsets),
        (1..400_000usize).prop_map(Size::Attributes),
        (0.0..7.0f64, -7.0..-2.7f64).prop_map(|(d, dt)| Size::Steps(10f64.powf(d), 10f64.powf(dt))),
    ]
}

const LINK: &str = "<inertial><mass value=\"1400\"/><inertia ixx=\"700\" ixy=\"0\" ixz=\"0\" iyy=\"100\" iyz=\"0\" izz=\"700\"/></inertial>";

/// The input's text and file extension.
fn text(s: &Size) -> (String, &'static str) {
    let coach = std::fs::read_to_string(repo("urdf/coach.urdf")).expect("coach");
    let head = &coach[..coach.rfind("</robot>").expect("a robot")];
    match *s {
        Size::Chain(n) => {
            let mut t = head.to_string();
            for i in 0..n {
                let parent = if i == 0 { "carbody".into() } else { format!("c{}", i - 1) };
                t += &format!("<link name=\"c{i}\">{LINK}</link><joint name=\"cj{i}\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"c{i}\"/></joint>\n");
            }
            (t + "</robot>\n", "urdf")
        }
        Size::Wheelsets(n) => {
            let mut t = String::from("<?xml version=\"1.0\"?>\n<robot name=\"long\" xmlns:rail=\"https://rapier-rail.org/urdf/1\">\n<link name=\"track\"/>\n<link name=\"carbody\"><inertial><mass value=\"4e4\"/><inertia ixx=\"1e5\" ixy=\"0\" ixz=\"0\" iyy=\"1e6\" iyz=\"0\" izz=\"1e6\"/></inertial></link>\n<joint name=\"cf\" type=\"floating\"><parent link=\"track\"/><child link=\"carbody\"/><origin xyz=\"0 0 1.5\"/></joint>\n");
            for i in 0..n {
                let x = -(n as f64) + 1.0 + 2.0 * i as f64;
                t += &format!("<link name=\"w{i}\">{LINK}</link><joint name=\"wj{i}\" type=\"floating\"><parent link=\"carbody\"/><child link=\"w{i}\"/><origin xyz=\"{x} 0 -1.04\"/></joint><rail:wheelset link=\"w{i}\" nominal_rolling_radius=\"0.46\" flange_back_distance=\"1.360\"/><rail:suspension name=\"s{i}\" parent=\"carbody\" child=\"w{i}\" xyz=\"{x} 0 -1.04\" kx=\"2e6\" ky=\"1e6\" kz=\"1.2e6\"/>\n");
            }
            (t + "</robot>\n", "urdf")
        }
        Size::Attributes(n) => {
            let attrs: String = (0..n).map(|i| format!(" a{i}=\"1\"")).collect();
            (format!("{head}<link name=\"extra\"{attrs}/>\n</robot>\n"), "urdf")
        }
        Size::Steps(distance, dt) => (
            format!(
                "vehicle = {:?}\ntrack = {:?}\nrails = \"rigid\"\nstart_m = 50.0\ndistance_m = {distance:e}\ndt_s = {dt:e}\n",
                repo("urdf/coach.urdf"),
                repo("tracks/straight.toml")
            ),
            "toml",
        ),
    }
}

/// Reads the input; a vehicle's linear model is built too (or refused for its size).
fn read(p: &Path) -> Result<(), String> {
    let named = |e: String| format!("{}: {e}", p.display());
    if p.extension().is_some_and(|e| e == "urdf") {
        let m = VehicleModel::from_urdf_file(p).map_err(|e| e.to_string())?;
        LinearModel::new(&m, &LinearModelOptions::default()).map_err(|e| named(e.to_string()))?;
        Ok(())
    } else {
        Scenario::from_file(p)
            .map(|_| ())
            .map_err(|e| e.to_string())
    }
}

/// Runs `cases` sized inputs (`FUZZ_SIZE_CASES` to change).
fn run(cases: u32) -> u32 {
    let dir = scratch("sizes");
    let config = Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 50,
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7u8; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let result = runner.run(&size(), |s| {
        let (t, ext) = text(&s);
        let file = dir.join(format!("case.{ext}"));
        std::fs::write(&file, t).expect("write case");
        one_case(&file, &read)
    });
    let _ = std::fs::remove_dir_all(&dir);
    if let Err(e) = result {
        panic!("sizes: {e}");
    }
    cases
}

#[test]
fn sizes() {
    let n = std::env::var("FUZZ_SIZE_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(30);
    println!(
        "fuzz sizes: {} cases within the time and memory bounds",
        run(n)
    );
}
