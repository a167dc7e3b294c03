//! Results of a run: per-wheel samples ([`WheelSample`]), their statistics ([`WheelStats`],
//! the seed's "mean of the five largest values"), the `wheels.csv` time history, the
//! `summary.json` contract, and PNG plots ([`plot`]). Every file is written atomically (a
//! hidden temporary file in the same directory, then a rename), so an interrupted run leaves no
//! half-written result; a run first removes an earlier run's result files (its `summary.json`
//! first) and writes its own `summary.json` last, listing the other files it wrote with their
//! sizes ([`Summary::files`]): a directory with a summary whose files are as listed holds one
//! run's complete results.
//!
//! ## Wear and safety quantities
//! * Wear number `Tγ = |Fx νx + Fy νy|` \[N\] per patch (energy dissipated per metre rolled).
//! * Archard wear rate per patch, volume of material removed per metre rolled
//!   `dV/dx = k N |ν| / H` [m³/m], with `|ν| = √(νx² + νy²)` the sliding distance per metre
//!   rolled (the whole patch taken as sliding: an upper bound in partial slip), the wear
//!   coefficient k (default 1e-4: Jendel's mild regime) and the hardness H of rail steel
//!   (default 3 GPa, about 300 HB), both set in a scenario's `[wear]` table.
//! * Per wheel: Q the vertical and Y the lateral force of the rails on the wheel in the track
//!   frame, Y positive towards the track centre (the flange force's direction), Y/Q, and
//!   Nadal's limit `(tan γ − μ) / (1 + μ tan γ)` at the largest contact angle γ of the wheel's
//!   patches; wheel unloading `ΔQ/Q = (Q₀ − Q)/Q₀` against the static wheel load Q₀.

pub mod assessment;
mod elements;
pub mod plot;
pub mod rcf;
mod sample;
mod stats;
pub mod subsurface_plot;
mod table;
pub mod traction_plot;
mod wheels_csv;

pub use crate::contact::geometry::RailKind;
pub use elements::{AntiRollSummary, ElementRecorder, ElementSummary};
pub use sample::{PatchSample, WearModel, WheelSample};
pub use stats::{ResultFile, SignalStats, SlidingMean, Stats, Summary, WheelStats, WheelSummary};
pub use table::{TableColumn, WheelTable};
pub use wheels_csv::{CsvWriter, CSV_PATCHES};

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::contact::geometry::Side;

/// Errors writing results.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file could not be written.
    #[error("{file}: cannot write: {source}")]
    Io {
        /// File.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// A plot could not be drawn.
    #[error("{file}: cannot draw the plot: {message}")]
    Plot {
        /// File.
        file: String,
        /// What the plotting library said.
        message: String,
    },
}

pub(crate) fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        file: path.display().to_string(),
        source,
    }
}

/// The hidden temporary name next to `path` that an atomic write goes through.
pub fn temporary_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    // keep the extension last: image encoders choose the format from it
    let (stem, ext) = match name.rsplit_once('.') {
        Some((s, e)) => (s.to_string(), format!(".{e}")),
        None => (name.clone(), String::new()),
    };
    path.with_file_name(format!(".{stem}.{}.tmp{ext}", std::process::id()))
}

/// Creates a directory and its parents (no error if it exists), and removes the temporary
/// files killed runs left in it (see [`remove_stale_temporaries`]).
pub fn create_dir(dir: &Path) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir).map_err(io_err(dir))?;
    remove_stale_temporaries(dir);
    Ok(())
}

/// Removes from `dir` the hidden temporaries of [`temporary_path`] whose process is gone (a
/// run killed mid-write left `.wheels.<pid>.tmp.csv`, hundreds of MB, for ever); returns how
/// many. A process is taken as gone when `/proc` exists and has no entry for it; without
/// `/proc` nothing is removed. Errors (a file another run removed first) are ignored.
pub fn remove_stale_temporaries(dir: &Path) -> usize {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return 0;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut removed = 0;
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(pid) = temporary_pid(&name) else {
            continue;
        };
        if pid != std::process::id()
            && !proc.join(pid.to_string()).exists()
            && std::fs::remove_file(e.path()).is_ok()
        {
            removed += 1;
        }
    }
    removed
}

/// The process id in a name made by [`temporary_path`] (`.<stem>.<pid>.tmp[.ext]`).
fn temporary_pid(name: &str) -> Option<u32> {
    let rest = name.strip_prefix('.')?;
    let (head, _) = rest
        .split_once(".tmp")
        .filter(|(_, tail)| tail.is_empty() || tail.starts_with('.'))?;
    let (_, pid) = head.rsplit_once('.')?;
    pid.parse().ok()
}

/// Writes `bytes` to `path` atomically (temporary file, flush, rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let tmp = temporary_path(path);
    {
        let mut f = File::create(&tmp).map_err(io_err(&tmp))?;
        f.write_all(bytes).map_err(io_err(&tmp))?;
        f.sync_all().map_err(io_err(&tmp))?;
    }
    std::fs::rename(&tmp, path).map_err(io_err(path))
}

/// `left` or `right`.
pub fn side_name(side: Side) -> &'static str {
    match side {
        Side::Left => "left",
        Side::Right => "right",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dead_runs_temporaries_are_removed_and_a_live_ones_kept() {
        let dir = std::env::temp_dir().join(format!("rr-stale-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        // a pid beyond any the kernel hands out (pid_max is at most 2^22)
        let dead = dir.join(".wheels.4194399.tmp.csv");
        let own = temporary_path(&dir.join("summary.json"));
        let user = dir.join("my.tmp.notes");
        for p in [&dead, &own, &user] {
            std::fs::write(p, b"x").expect("write");
        }
        assert_eq!(temporary_pid(".wheels.4194399.tmp.csv"), Some(4_194_399));
        assert_eq!(temporary_pid("my.tmp.notes"), None);
        if Path::new("/proc/self").exists() {
            assert_eq!(remove_stale_temporaries(&dir), 1);
            assert!(!dead.exists());
        }
        assert!(own.exists() && user.exists());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn temporary_path_keeps_the_extension() {
        let t = temporary_path(Path::new("/x/out/normal_force.png"));
        let name = t.file_name().expect("name").to_string_lossy().into_owned();
        assert!(
            name.starts_with(".normal_force.") && name.ends_with(".tmp.png"),
            "{name}"
        );
    }
}
