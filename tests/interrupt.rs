//! Ctrl-C and SIGTERM: a run stops at the end of its step, writes what it recorded flagged as
//! interrupted, leaves no temporary file and exits with 130.
#![cfg(feature = "cli")]

mod common;

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn hidden(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|d| {
            d.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.starts_with('.'))
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn a_signalled_run_writes_its_results_so_far_and_no_temporaries() {
    let dir = std::env::temp_dir().join(format!("rr-interrupt-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let sc = dir.join("long.toml");
    std::fs::write(
        &sc,
        format!(
            "vehicle = {:?}\ntrack = {:?}\nrails = \"rigid\"\nstart_m = 50.0\ndistance_m = 3000.0\n\
             [output]\nplots = false\n",
            common::repo("urdf/coach.urdf"),
            common::repo("tracks/straight.toml")
        ),
    )
    .unwrap();
    for signal in ["INT", "TERM"] {
        let out = dir.join(signal);
        let mut child = Command::new(env!("CARGO_BIN_EXE_rapier-rail"))
            .arg("simulate")
            .arg(&sc)
            .arg("--out")
            .arg(&out)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // the run is under way once its wheels.csv temporary exists
        let t = Instant::now();
        while hidden(&out).is_empty() {
            assert!(
                t.elapsed() < Duration::from_secs(60),
                "the run never started"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
        std::thread::sleep(Duration::from_millis(300));
        let sent = Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let t = Instant::now();
        while child.try_wait().unwrap().is_none() {
            assert!(
                t.elapsed() < Duration::from_secs(60),
                "SIG{signal}: did not stop"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(130), "SIG{signal}: {err}");
        assert!(err.contains("interrupted at t ="), "{err}");
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        assert!(
            s["stopped"].as_str().unwrap().contains("interrupted"),
            "{s}"
        );
        let simulated = s["simulated_s"].as_f64().unwrap();
        assert!(
            simulated > 0.0 && simulated < 3000.0 / (100.0 / 3.6),
            "{simulated}"
        );
        let csv = std::fs::metadata(out.join("wheels.csv")).unwrap().len();
        assert_eq!(s["files"][0]["bytes"].as_u64(), Some(csv));
        assert!(hidden(&out).is_empty(), "left: {:?}", hidden(&out));
    }
}
