//! A run's result set in its output directory: the files it writes, an earlier run's removed
//! before, and the list of those written that `summary.json` carries.

use std::path::Path;

use super::ScenarioError;
use crate::app::output::{OutputError, ResultFile};

/// The files a run writes into its output directory.
pub const OUTPUT_FILES: [&str; 8] = [
    "wheels.csv",
    "summary.json",
    "elements.csv",
    "normal_force.png",
    "contact_ellipse.png",
    "peak_pressure.png",
    "track_shift_force.png",
    "shakedown_map.png",
];

/// Removes an earlier run's result files from `dir`, `summary.json` first.
pub(super) fn remove_earlier_results(dir: &Path) -> Result<(), ScenarioError> {
    let others = OUTPUT_FILES.iter().filter(|n| **n != "summary.json");
    for name in std::iter::once(&"summary.json").chain(others) {
        let path = dir.join(name);
        // only files (a directory of that name is not a result of ours: left to fail the write)
        if std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_dir()) {
            continue;
        }
        match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(OutputError::Io {
                    file: path.display().to_string(),
                    source: e,
                }
                .into())
            }
            _ => {}
        }
    }
    Ok(())
}

/// The result files this run wrote (of [`OUTPUT_FILES`], but the summary) in `dir`, with
/// their sizes.
pub(super) fn written_files(dir: &Path) -> Vec<ResultFile> {
    OUTPUT_FILES
        .iter()
        .filter(|n| **n != "summary.json")
        .filter_map(|n| {
            let m = std::fs::symlink_metadata(dir.join(n)).ok()?;
            m.file_type().is_file().then(|| ResultFile {
                name: (*n).into(),
                bytes: m.len(),
            })
        })
        .collect()
}
