//! Helpers of the hostile-input tests: scratch directories, edited copies of the shipped
//! files, and the check that the command line rejects an input cleanly.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use super::{repo, run_cli};

/// A scratch directory of this test.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rr-hostile-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `text` with `from` (once) replaced by `to`, and the 1-based line of the replacement.
pub fn edit(text: &str, from: &str, to: &str) -> (String, usize) {
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    let line = text[..text.find(from).unwrap()].matches('\n').count() + 1;
    (text.replacen(from, to, 1), line)
}

/// Runs the binary; it must fail cleanly (an exit code, not a signal), quickly, and say
/// every one of `needles`.
pub fn rejects(args: &[&str], needles: &[&str]) -> String {
    let t = Instant::now();
    let (ok, out, err) = run_cli(args);
    let took = t.elapsed();
    println!("{args:?} → {err}");
    assert!(!ok, "must be rejected, got: {out}");
    assert!(
        err.starts_with("rapier-rail: error:"),
        "a clean error, not a crash: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "`{n}` missing from: {err}");
    }
    assert!(took < Duration::from_secs(5), "took {took:?}");
    err
}

/// A track file edited from tracks/straight.toml, written to `dir`; returns its path and the
/// edited line.
pub fn track_with(dir: &Path, from: &str, to: &str) -> (String, usize) {
    let text = std::fs::read_to_string(repo("tracks/straight.toml")).unwrap();
    let (text, line) = edit(&text, from, to);
    let p = dir.join("track.toml");
    std::fs::write(&p, text).unwrap();
    (p.display().to_string(), line)
}

/// A scenario edited from tracks/scenarios/straight_rigid.toml, its paths made absolute.
pub fn scenario_with(dir: &Path, from: &str, to: &str) -> (String, usize) {
    let text = std::fs::read_to_string(repo("tracks/scenarios/straight_rigid.toml")).unwrap();
    let text = text
        .replace("\"../../urdf/", &format!("\"{}/urdf/", repo("").display()))
        .replace(
            "\"../straight",
            &format!("\"{}/tracks/straight", repo("").display()),
        );
    let (text, line) = edit(&text, from, to);
    let p = dir.join("scenario.toml");
    std::fs::write(&p, text).unwrap();
    (p.display().to_string(), line)
}
