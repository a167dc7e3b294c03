//! The fuzz loop: mutated seeds written to a file with the parser's extension, the parser run
//! on it under proptest (which catches panics and shrinks a failing input), each case bounded
//! in time and memory. `FUZZ_CASES` sets the cases per parser (default 2 000, what CI runs);
//! `FUZZ_SECONDS` runs for that long instead (the `--ignored` soak).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestError, TestRng, TestRunner};

use super::alloc::peak_of;
use super::mutate::{apply_all, case};

/// The most CPU time one case may take (release build): twice the slowest valid input's, the
/// 30 000-link chain of the size cases, measured at 2.3–3.0 s here (the same before and after
/// the change that first met the old 3 s bound); a turnout track tabulating its blade sections
/// takes about 50 ms, the largest profile accepted, 50 000 points, about 0.2 s. What the bound
/// catches is a hang or a quadratic reading: minutes.
pub const CASE_TIME: Duration = Duration::from_secs(6);

/// The most heap one case may hold at once \[bytes\].
pub const CASE_MEMORY: usize = 1 << 30;

/// How long to fuzz.
#[derive(Clone, Copy, Debug)]
pub enum Budget {
    /// This many cases.
    Cases(u32),
    /// For this long.
    For(Duration),
}

impl Budget {
    /// CI's budget: `FUZZ_CASES` cases (default `default`).
    pub fn ci(default: u32) -> Self {
        Budget::Cases(
            std::env::var("FUZZ_CASES")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(default),
        )
    }

    /// The soak's: `FUZZ_SECONDS` seconds (default 600).
    pub fn soak() -> Self {
        Budget::For(Duration::from_secs(
            std::env::var("FUZZ_SECONDS")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(600),
        ))
    }
}

/// A scratch directory for one target's files.
pub fn scratch(target: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rr-fuzz-{}-{target}", std::process::id()));
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

/// Fuzzes `parse` (given a path; `Ok` or an error's message) with mutations of `seeds`
/// (file extension, bytes); returns the cases run. Every error must name the file it was
/// given. Panics with the shrunk input (also written next to the scratch files) on a failure.
pub fn fuzz(
    target: &str,
    seeds: &[(&str, Vec<u8>)],
    budget: Budget,
    parse: &dyn Fn(&Path) -> Result<(), String>,
) -> u64 {
    let dir = scratch(target);
    let t0 = Instant::now();
    let (mut total, mut batch) = (0u64, 0u32);
    loop {
        let cases = match budget {
            Budget::Cases(n) if total >= n as u64 => break,
            Budget::Cases(n) => (n as u64 - total).min(500) as u32,
            Budget::For(d) if t0.elapsed() >= d => break,
            Budget::For(_) => 200,
        };
        let config = Config {
            cases,
            failure_persistence: None,
            max_shrink_iters: 2_000,
            ..Config::default()
        };
        let mut seed = [0u8; 32];
        seed[..4].copy_from_slice(&batch.to_le_bytes());
        seed[4..8].copy_from_slice(&(target.len() as u32).to_le_bytes());
        let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &seed);
        let mut runner = TestRunner::new_with_rng(config, rng);
        let result = runner.run(&case(seeds.len()), |(k, muts)| {
            let (ext, bytes) = &seeds[k];
            let file = dir.join(format!("case.{ext}"));
            std::fs::write(&file, apply_all(bytes, &muts)).expect("write case");
            one_case(&file, parse)
        });
        if let Err(e) = result {
            let (k, muts) = match &e {
                TestError::Fail(_, v) => v.clone(),
                TestError::Abort(r) => panic!("{target}: fuzzing aborted: {r}"),
            };
            let bad = dir.join(format!("failing.{}", seeds[k].0));
            std::fs::write(&bad, apply_all(&seeds[k].1, &muts)).expect("write failing case");
            panic!("{target}: {e}\nthe input is in {}", bad.display());
        }
        total += cases as u64;
        batch += 1;
    }
    println!(
        "fuzz {target}: {total} cases in {:.1} s, no panic, every error named its file",
        t0.elapsed().as_secs_f64()
    );
    let _ = std::fs::remove_dir_all(&dir);
    total
}

/// The CPU time this thread has used (Linux: `/proc/thread-self/stat`, 10 ms ticks), so that
/// a case is timed by its own work, not by what else loads the machine; None elsewhere.
fn thread_cpu_time() -> Option<Duration> {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    // fields after the command's closing parenthesis: state is field 3, utime 14, stime 15
    let rest = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: u64 = f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?;
    Some(Duration::from_millis(ticks * 10))
}

/// One case: bounded in time and memory, an error naming the file.
pub fn one_case(
    file: &Path,
    parse: &dyn Fn(&Path) -> Result<(), String>,
) -> Result<(), TestCaseError> {
    let (t, cpu) = (Instant::now(), thread_cpu_time());
    let (r, peak) = peak_of(|| parse(file));
    let wall = t.elapsed();
    // the case's own CPU time where the system tells it, and a generous wall-clock bound
    let took = match (cpu, thread_cpu_time()) {
        (Some(a), Some(b)) => b.saturating_sub(a),
        _ => wall,
    };
    if took > CASE_TIME || wall > 10 * CASE_TIME {
        return Err(TestCaseError::fail(format!(
            "took {took:?} of CPU, {wall:?} of wall time"
        )));
    }
    if peak > CASE_MEMORY {
        return Err(TestCaseError::fail(format!("held {peak} bytes")));
    }
    if let Err(msg) = r {
        let name = file.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if msg.is_empty() || !msg.contains(name) {
            return Err(TestCaseError::fail(format!(
                "the error does not name the file: {msg}"
            )));
        }
        if msg.contains(&format!("{name}:0:")) {
            return Err(TestCaseError::fail(format!("line 0: {msg}")));
        }
    }
    Ok(())
}
