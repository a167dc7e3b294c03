//! Shards of a study for a batch scheduler, and joining their results.

use std::path::{Path, PathBuf};

use super::StudyResult;
use crate::app::output::{write_atomic, OutputError};
use crate::app::scenario::ScenarioError;

/// A shard `I/N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1-based shard number.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Parses `I/N`.
    pub fn parse(s: &str) -> Result<Self, ScenarioError> {
        let bad = || ScenarioError::Invalid {
            file: "--shard".into(),
            line: 0,
            problem: "expected I/N with 1 ≤ I ≤ N".into(),
            value: s.into(),
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (i, n): (usize, usize) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if i == 0 || n == 0 || i > n {
            return Err(bad());
        }
        Ok(Self { index: i, count: n })
    }

    /// The name of this shard's result file, `study_shard_I_of_N.json`.
    pub fn file_name(self) -> String {
        format!("study_shard_{}_of_{}.json", self.index, self.count)
    }
}

/// Joins the shard files in `out_dir` into `study.json` when all shards of some count N are
/// there; returns the joined result, or `None` when shards are missing.
pub fn merge(
    out_dir: &Path,
    study_name: Option<&str>,
) -> Result<Option<StudyResult>, ScenarioError> {
    merge_with(out_dir, study_name, false)
}

/// [`merge`] by a shard that has just finished: when two shards finish at the same moment
/// and both find every shard there, only the one that first claims this set of shard results
/// (a claim file named by their fingerprint, created exclusively) joins them; the other
/// returns `None`.
pub fn merge_once(
    out_dir: &Path,
    study_name: Option<&str>,
) -> Result<Option<StudyResult>, ScenarioError> {
    merge_with(out_dir, study_name, true)
}

fn merge_with(
    out_dir: &Path,
    study_name: Option<&str>,
    once: bool,
) -> Result<Option<StudyResult>, ScenarioError> {
    let read_err = |p: &Path, e: String| ScenarioError::Invalid {
        file: p.display().to_string(),
        line: 0,
        problem: format!("not a shard result: {e}"),
        value: String::new(),
    };
    let shards = shard_files(out_dir)?;
    let Some(count) = shards.iter().map(|s| s.0.count).max() else {
        return Ok(None);
    };
    let mut parts: Vec<StudyResult> = Vec::new();
    let mut fingerprint = crate::app::scenario::fingerprint::Fnv::new();
    for i in 1..=count {
        let Some((_, p)) = shards.iter().find(|s| s.0.count == count && s.0.index == i) else {
            return Ok(None);
        };
        let text = crate::limits::read_text(p).map_err(|source| ScenarioError::Io {
            file: p.display().to_string(),
            source,
        })?;
        fingerprint.feed(text.as_bytes());
        let r: StudyResult = serde_json::from_str(&text).map_err(|e| read_err(p, e.to_string()))?;
        if let Some(name) = study_name.filter(|n| *n != r.study) {
            return Err(read_err(
                p,
                format!("it belongs to study `{}`, not `{name}`", r.study),
            ));
        }
        parts.push(r);
    }
    check_parts(&parts, &shards, count)?;
    if once && !claim(out_dir, fingerprint.0)? {
        return Ok(None);
    }
    let mut joined = StudyResult {
        study: parts[0].study.clone(),
        total_cases: parts[0].total_cases,
        shard: None,
        study_hash: parts[0].study_hash.clone(),
        wall_s: parts.iter().map(|p| p.wall_s).sum(),
        cases: parts.iter().flat_map(|p| p.cases.clone()).collect(),
        ellipse: parts.iter().flat_map(|p| p.ellipse.clone()).collect(),
        switch_pressure: parts
            .iter()
            .flat_map(|p| p.switch_pressure.clone())
            .collect(),
    };
    joined.cases.sort_by_key(|c| c.index);
    write_study(out_dir, &joined, "study.json")?;
    Ok(Some(joined))
}

/// The shards of one join were run from the same study (fingerprint, case count) and hold
/// each case once.
fn check_parts(
    parts: &[StudyResult],
    shards: &[(Shard, PathBuf)],
    count: usize,
) -> Result<(), ScenarioError> {
    let path = |i: usize| {
        shards
            .iter()
            .find(|s| s.0.count == count && s.0.index == i + 1)
            .map_or_else(String::new, |s| s.1.display().to_string())
    };
    let first = &parts[0];
    for (i, p) in parts.iter().enumerate().skip(1) {
        if p.study_hash != first.study_hash || p.total_cases != first.total_cases {
            return Err(ScenarioError::Invalid {
                file: path(i),
                line: 0,
                problem: format!(
                    "shard {}/{count} was run from another study file than shard 1/{count} \
                     ({}: the study changed between the shards): run every shard again from \
                     one study file",
                    i + 1,
                    path(0)
                ),
                value: format!(
                    "study fingerprint {} against {}",
                    p.study_hash.as_deref().unwrap_or("none"),
                    first.study_hash.as_deref().unwrap_or("none")
                ),
            });
        }
    }
    let mut seen = std::collections::HashSet::new();
    for (i, p) in parts.iter().enumerate() {
        if let Some(c) = p.cases.iter().find(|c| !seen.insert(c.index)) {
            return Err(ScenarioError::Invalid {
                file: path(i),
                line: 0,
                problem: "a case is in two shards' results: the shards were not cut from one \
                          study"
                    .into(),
                value: format!("case {} `{}`", c.index + 1, c.name),
            });
        }
    }
    Ok(())
}

/// The shard result files in `out_dir`: `study_shard_I_of_N.json`.
fn shard_files(out_dir: &Path) -> Result<Vec<(Shard, PathBuf)>, ScenarioError> {
    let entries = std::fs::read_dir(out_dir).map_err(|source| ScenarioError::Io {
        file: out_dir.display().to_string(),
        source,
    })?;
    let mut shards: Vec<(Shard, PathBuf)> = Vec::new();
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(rest) = name
            .strip_prefix("study_shard_")
            .and_then(|r| r.strip_suffix(".json"))
        else {
            continue;
        };
        let Some((i, n)) = rest.split_once("_of_") else {
            continue;
        };
        if let (Ok(index), Ok(count)) = (i.parse(), n.parse()) {
            shards.push((Shard { index, count }, e.path()));
        }
    }
    Ok(shards)
}

/// Claims the join of the shard files with `fingerprint` in `out_dir` (a claim file created
/// exclusively); false when another process claimed it first.
fn claim(out_dir: &Path, fingerprint: u64) -> Result<bool, ScenarioError> {
    let claim = out_dir.join(format!(".study_merge_{fingerprint:016x}.claim"));
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&claim)
    {
        Ok(_) => Ok(true),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Ok(false),
        Err(source) => Err(ScenarioError::Io {
            file: claim.display().to_string(),
            source,
        }),
    }
}

/// Writes a study's (or a shard's) result as `name` in `out_dir`, atomically; the whole
/// study's (`study.json`) after its one-row-per-case table `study_summary.csv`, and then the
/// plots of its results against the parameters its cases vary (a plot that cannot be drawn
/// is an error after every result is written).
pub fn write_study(out_dir: &Path, r: &StudyResult, name: &str) -> Result<(), ScenarioError> {
    let whole = name == "study.json";
    let rows = if whole {
        super::case_rows(r)
    } else {
        Vec::new()
    };
    if whole {
        let path = out_dir.join("study_summary.csv");
        let csv = super::study_csv(&rows).map_err(|e| OutputError::Io {
            file: path.display().to_string(),
            source: std::io::Error::other(e),
        })?;
        write_atomic(&path, csv.as_bytes())?;
    }
    let path = out_dir.join(name);
    let json = serde_json::to_string_pretty(r).map_err(|e| OutputError::Io {
        file: path.display().to_string(),
        source: std::io::Error::other(e),
    })?;
    write_atomic(&path, json.as_bytes())?;
    if whole {
        super::study_plots(out_dir, &rows)?;
    }
    Ok(())
}
