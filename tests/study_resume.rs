//! Long studies survive being killed (issue 16, part 4): `study --resume` reuses the cases
//! whose complete results exist for the same inputs, so a study killed at random moments and
//! restarted ends with the study.json of an uninterrupted one; two shards finishing together
//! join the results exactly once; nothing else in `--out` is touched.
#![cfg(feature = "cli")]

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use common::{repo, untimed};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rr-resume-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A study of `cases` short rigid runs (speeds 100, 120, …) in `dir`.
fn small_study(dir: &Path, cases: usize) -> PathBuf {
    let scen = format!(
        "vehicle = {:?}\ntrack = {:?}\nrails = \"rigid\"\nstart_m = 50.0\ndistance_m = 150.0\n[output]\nplots = false\n",
        repo("urdf/coach.urdf").display().to_string(),
        repo("tracks/straight.toml").display().to_string(),
    );
    std::fs::write(dir.join("short.toml"), scen).unwrap();
    let mut study = String::from("name = \"resumable\"\n");
    for i in 0..cases {
        study += &format!(
            "[[case]]\nname = \"c{i}\"\nscenario = \"short.toml\"\nspeed_kmh = {}\n",
            100 + 20 * i
        );
    }
    let p = dir.join("study.toml");
    std::fs::write(&p, study).unwrap();
    p
}

fn study_cmd(study: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_rapier-rail"));
    c.arg("study")
        .arg("--study")
        .arg(study)
        .arg("--out")
        .arg(out)
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    c
}

fn read_json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// A small deterministic generator of kill delays (xorshift).
fn delays(seed: u64) -> impl Iterator<Item = Duration> {
    let mut x = seed;
    std::iter::from_fn(move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        Some(Duration::from_millis(30 + x % 900))
    })
}

#[test]
fn a_study_killed_at_random_moments_and_resumed_ends_as_an_uninterrupted_one() {
    let dir = scratch("kill");
    let study = small_study(&dir, 6);
    let whole = dir.join("whole");
    let o = study_cmd(&study, &whole, &[]).output().unwrap();
    assert!(o.status.success());
    let reference = read_json(&whole.join("study.json"));
    let out = dir.join("killed");
    std::fs::create_dir_all(out.join("mine")).unwrap();
    std::fs::write(out.join("notes.txt"), "the user's").unwrap();
    std::fs::write(out.join("mine").join("data.csv"), "1,2").unwrap();
    let (mut kills, mut finished) = (0, false);
    for delay in delays(0x5eed).take(30) {
        let mut child = study_cmd(&study, &out, &["--resume"]).spawn().unwrap();
        std::thread::sleep(delay);
        if child.try_wait().unwrap().is_some_and(|s| s.success()) {
            finished = true;
            break;
        }
        let _ = child.kill();
        let _ = child.wait();
        kills += 1;
    }
    if !finished {
        let o = study_cmd(&study, &out, &["--resume"]).output().unwrap();
        assert!(o.status.success());
    }
    println!("killed {kills} times before the study ran through");
    assert!(kills >= 2, "the test killed the study only {kills} times");
    let resumed = read_json(&out.join("study.json"));
    assert_eq!(untimed(&reference), untimed(&resumed));
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "the user's"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("mine").join("data.csv")).unwrap(),
        "1,2"
    );
    // resumed once more, nothing is run again: every case's summary is reused as it is
    let before = std::fs::read_to_string(out.join("c0").join("summary.json")).unwrap();
    let o = study_cmd(&study, &out, &["--resume"]).output().unwrap();
    assert!(o.status.success());
    let after = std::fs::read_to_string(out.join("c0").join("summary.json")).unwrap();
    assert_eq!(before, after, "reused, not rerun");
    // a changed input is run again
    let text = std::fs::read_to_string(&study).unwrap();
    std::fs::write(&study, text.replace("speed_kmh = 100", "speed_kmh = 110")).unwrap();
    let o = study_cmd(&study, &out, &["--resume"]).output().unwrap();
    assert!(o.status.success());
    let rerun = read_json(&out.join("c0").join("summary.json"));
    assert_eq!(rerun["speed_kmh"].as_f64(), Some(110.0));
}

#[test]
fn two_shards_finishing_together_join_exactly_once() {
    let dir = scratch("race");
    let study = small_study(&dir, 2);
    for round in 0..3 {
        let out = dir.join(format!("out{round}"));
        let a = study_cmd(&study, &out, &["--shard", "1/2"])
            .spawn()
            .unwrap();
        let b = study_cmd(&study, &out, &["--shard", "2/2"])
            .spawn()
            .unwrap();
        let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
        assert!(a.status.success() && b.status.success());
        let said =
            |o: &std::process::Output| String::from_utf8_lossy(&o.stdout).contains("joined into");
        let joins = usize::from(said(&a)) + usize::from(said(&b));
        assert_eq!(joins, 1, "round {round}: joined {joins} times");
        let s = read_json(&out.join("study.json"));
        assert_eq!(s["cases"].as_array().map(Vec::len), Some(2));
    }
}

#[cfg(unix)]
#[test]
fn resume_neither_blocks_nor_reads_without_end_on_planted_summaries() {
    // a case directory's summary.json a link to /dev/zero (read without bound) or a FIFO
    // (the open blocked for ever): resume runs those cases again and ends
    let dir = scratch("planted");
    let study = small_study(&dir, 2);
    let out = dir.join("out");
    for c in ["c0", "c1"] {
        std::fs::create_dir_all(out.join(c)).unwrap();
    }
    std::os::unix::fs::symlink("/dev/zero", out.join("c0/summary.json")).unwrap();
    let fifo = out.join("c1/summary.json");
    let made = Command::new("mkfifo").arg(&fifo).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo");
    let mut child = study_cmd(&study, &out, &["--resume"]).spawn().unwrap();
    let t = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        // a bound against a hang, far above the study's few seconds
        if t.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            panic!("study --resume hung on the planted summaries");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(child.wait().unwrap().success());
    for c in ["c0", "c1"] {
        let meta = std::fs::symlink_metadata(out.join(c).join("summary.json")).unwrap();
        assert!(
            meta.file_type().is_file(),
            "{c}: the result is a regular file again"
        );
    }
    assert_eq!(
        read_json(&out.join("study.json"))["cases"]
            .as_array()
            .map(Vec::len),
        Some(2)
    );
}

#[test]
fn the_fingerprint_is_of_the_vehicle_as_parsed_with_its_wheel_profiles() {
    // the vehicle file changed after the scenario was read (during a study): the run's
    // fingerprint was taken from the file as it was then on disk, so a resume took the old
    // results for the new file's
    use rapier_rail::app::scenario::Scenario;
    let d = scratch("parsed-hash");
    let coach = std::fs::read_to_string(repo("urdf/coach.urdf")).unwrap();
    let urdf = d.join("coach.urdf");
    std::fs::write(
        &urdf,
        coach.replace("wheel_profile=\"S1002\"", "wheel_profile=\"own.csv\""),
    )
    .unwrap();
    std::fs::copy(repo("tracks/profiles/S1002.csv"), d.join("own.csv")).unwrap();
    let sc = d.join("s.toml");
    let track = repo("tracks/straight.toml");
    std::fs::write(
        &sc,
        format!(
            "name = \"s\"\nvehicle = \"coach.urdf\"\ntrack = \"{}\"\nrails = \"rigid\"\n",
            track.display()
        ),
    )
    .unwrap();
    let read = Scenario::from_file(&sc).unwrap();
    let before = read.input_hash().unwrap();
    // the URDF changes on disk: the parsed scenario's fingerprint does not
    std::fs::write(
        &urdf,
        coach.replace("wheel_profile=\"S1002\"", "wheel_profile=\"own.csv\"")
            + "\n<!-- edited -->\n",
    )
    .unwrap();
    assert_eq!(read.input_hash().unwrap(), before);
    let reread = Scenario::from_file(&sc).unwrap().input_hash().unwrap();
    assert_ne!(reread, before, "a changed URDF is another input");
    // a changed wheel profile file is another input too
    let mut profile = std::fs::read_to_string(d.join("own.csv")).unwrap();
    profile.push('\n');
    std::fs::write(d.join("own.csv"), profile).unwrap();
    let changed = Scenario::from_file(&sc).unwrap().input_hash().unwrap();
    assert_ne!(changed, reread, "a changed wheel profile is another input");
}

#[test]
fn resume_runs_again_a_case_whose_wheels_csv_is_missing_or_cut_short() {
    let dir = scratch("cut-csv");
    let study = small_study(&dir, 3);
    let out = dir.join("out");
    assert!(study_cmd(&study, &out, &[]).status().unwrap().success());
    let wall = |c: &str| read_json(&out.join(c).join("summary.json"))["wall_s"].clone();
    let before: Vec<_> = ["c0", "c1", "c2"].iter().map(|c| wall(c)).collect();
    // the summary lists what was written
    let s = read_json(&out.join("c0/summary.json"));
    let listed: Vec<_> = s["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(listed, ["wheels.csv"], "{s}");
    std::fs::remove_file(out.join("c0/wheels.csv")).unwrap();
    let csv = out.join("c1/wheels.csv");
    let text = std::fs::read(&csv).unwrap();
    std::fs::write(&csv, &text[..text.len() / 2]).unwrap();
    assert!(study_cmd(&study, &out, &["--resume"])
        .status()
        .unwrap()
        .success());
    let after: Vec<_> = ["c0", "c1", "c2"].iter().map(|c| wall(c)).collect();
    assert_ne!(before[0], after[0], "c0 (no wheels.csv) was reused");
    assert_ne!(before[1], after[1], "c1 (wheels.csv cut short) was reused");
    assert_eq!(before[2], after[2], "c2 (intact) was run again");
    assert_eq!(std::fs::read(&csv).unwrap().len(), text.len());
}

#[test]
fn a_run_into_an_earlier_runs_directory_leaves_none_of_its_files() {
    // a run with plots, then one without into the same directory: the plots of the first
    // would sit beside the second's numbers; and a run that stops before the end leaves no
    // summary beside files of its own
    let dir = scratch("stale");
    let scen = |plots: bool, distance: f64| {
        let p = dir.join(format!("s{plots}.toml"));
        std::fs::write(
            &p,
            format!(
                "vehicle = {:?}\ntrack = {:?}\nrails = \"rigid\"\nstart_m = 50.0\ndistance_m = {distance}\n\
                 [output]\nplots = {plots}\n",
                repo("urdf/coach.urdf"),
                repo("tracks/straight.toml"),
            ),
        )
        .unwrap();
        p
    };
    let out = dir.join("out");
    let run = |p: &Path| {
        Command::new(env!("CARGO_BIN_EXE_rapier-rail"))
            .arg("simulate")
            .arg(p)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap()
    };
    assert!(run(&scen(true, 5.0)).status.success());
    assert!(out.join("normal_force.png").exists());
    assert!(run(&scen(false, 5.0)).status.success());
    assert!(!out.join("normal_force.png").exists(), "a stale plot kept");
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["files"].as_array().map(Vec::len), Some(1), "{s}");
    // killed mid-run: the earlier summary is gone with the earlier files
    let mut child = Command::new(env!("CARGO_BIN_EXE_rapier-rail"))
        .arg("simulate")
        .arg(scen(false, 2000.0))
        .arg("--out")
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t = std::time::Instant::now();
    while out.join("summary.json").exists() {
        assert!(
            t.elapsed() < Duration::from_secs(60),
            "the earlier summary stayed"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(200));
    assert!(child.try_wait().unwrap().is_none(), "the long run ended");
    child.kill().unwrap();
    child.wait().unwrap();
    for f in ["summary.json", "wheels.csv"] {
        assert!(!out.join(f).exists(), "{f} of the earlier run left");
    }
}

#[test]
fn shards_of_a_study_changed_between_them_are_not_joined() {
    // shard 1/2 of cases a, b, c, d, then the study file's cases reordered before shard 2/2:
    // the join gave `a, a, c, c`
    let dir = scratch("changed-shards");
    let study = small_study(&dir, 4);
    let out = dir.join("out");
    assert!(study_cmd(&study, &out, &["--shard", "1/2"])
        .status()
        .unwrap()
        .success());
    let text = std::fs::read_to_string(&study).unwrap();
    let cases: Vec<&str> = text.split("[[case]]").collect();
    let reordered = format!(
        "{}[[case]]{}[[case]]{}[[case]]{}[[case]]{}",
        cases[0], cases[2], cases[1], cases[4], cases[3]
    );
    std::fs::write(&study, reordered).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_rapier-rail"))
        .arg("study")
        .arg("--study")
        .arg(&study)
        .arg("--out")
        .arg(&out)
        .args(["--shard", "2/2"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "joined: {err}");
    assert!(err.contains("another study file"), "{err}");
    assert!(!out.join("study.json").exists());
}
