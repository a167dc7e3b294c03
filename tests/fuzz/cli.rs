//! The command line fuzzed in-process: argument lists built from each fast command's flags
//! with extreme, malformed and valid values, parsed by clap and run; nothing may panic, and
//! each run ends with an exit code within the case's time.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use std::time::Instant;

use rapier_rail::app::cli::{run, Cli};

use super::common::repo;
use super::runner::{scratch, Budget, CASE_TIME};

/// The fast commands and their flags (the slow ones, which simulate, take scenario files
/// fuzzed above).
const COMMANDS: &[(&str, &[&str])] = &[
    (
        "contact",
        &[
            "--wheel",
            "--rail",
            "--rail-inclination",
            "--gauge",
            "--flange-back",
            "--radius",
            "--load",
            "--shift",
            "--yaw",
            "--speed",
            "--friction",
            "--youngs",
            "--poisson",
            "--zones",
            "--json",
            "--blade-width",
        ],
    ),
    (
        "conicity",
        &[
            "--wheel",
            "--rail",
            "--rail-inclination",
            "--gauge",
            "--json",
        ],
    ),
    ("profile", &["--out"]),
    ("modes", &["--vertical", "--json"]),
    ("statics", &["--json"]),
    (
        "track",
        &["--track", "--load", "--speed-kmh", "--foundation", "--json"],
    ),
];

const VALUES: &[&str] = &[
    "0",
    "-0",
    "1",
    "-1",
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-320",
    "0.003",
    "0.01",
    "10000",
    "68670",
    "1e12",
    "S1002",
    "60E1",
    "UIC60",
    "CONE1:20",
    "CONE1:0",
    "CONE1:-5",
    "discrete",
    "continuous",
    "",
    "--",
    "-",
    "é",
    "x",
    "/dev/null",
    "/",
    "40",
    "0.024",
];

/// Files a flag may name: shipped ones.
const FILES: &[&str] = &[
    "urdf/coach.urdf",
    "urdf/two_axle_wagon.urdf",
    "tracks/straight.toml",
    "tracks/turnout_r1200.toml",
    "tracks/profiles/S1002.csv",
    "tracks/profiles/60E1.csv",
];

fn argv() -> impl Strategy<Value = Vec<String>> {
    let arg = prop_oneof![
        (0..VALUES.len()).prop_map(|i| VALUES[i].to_string()),
        (0..FILES.len()).prop_map(|i| repo(FILES[i]).display().to_string()),
        "[ -~]{0,12}",
    ];
    (
        0..COMMANDS.len(),
        proptest::collection::vec((0..32usize, arg.clone()), 0..6),
        proptest::option::of(arg),
    )
        .prop_map(|(c, flags, positional)| {
            let (cmd, known) = COMMANDS[c];
            let mut v = vec!["rapier-rail".to_string(), cmd.to_string()];
            if let Some(p) = positional {
                v.push(p);
            }
            for (f, value) in flags {
                v.push(known[f % known.len()].to_string());
                v.push(value);
            }
            v
        })
}

fn fuzz_cli(budget: Budget) -> u64 {
    let dir = scratch("cli");
    let Budget::Cases(cases) = budget else {
        unreachable!("CI budget")
    };
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]));
    let result = runner.run(&argv(), |mut args| {
        // `--out` stays inside the scratch directory
        for i in 0..args.len() {
            if args[i] == "--out" && i + 1 < args.len() {
                args[i + 1] = dir.join("out").display().to_string();
            }
        }
        let t = Instant::now();
        if let Ok(cli) = Cli::try_parse_args(&args) {
            let code = run(cli);
            prop_assert!(code == 0 || code == 1 || code == 2, "{args:?}: exit {code}");
        }
        let took = t.elapsed();
        if took > CASE_TIME * 4 {
            return Err(TestCaseError::fail(format!("{args:?} took {took:?}")));
        }
        Ok(())
    });
    let _ = std::fs::remove_dir_all(&dir);
    if let Err(e) = result {
        panic!("command line: {e}");
    }
    cases as u64
}

#[test]
fn command_line() {
    let n = fuzz_cli(Budget::ci(300));
    println!("fuzz command line: {n} cases, no panic");
}
