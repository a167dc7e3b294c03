//! `rapier-rail study` (and `rapier-rail` without arguments): a study with a progress bar per
//! running case, or the join of its shards.

use std::path::Path;

use super::progress::RunProgress;
use super::{CliResult, StudyAction};
use crate::app::output::create_dir;
use crate::app::scenario::study::{
    default_study_file, merge, merge_once, write_study, Shard, Study, StudyResult,
};
use crate::app::scenario::Progress;

/// `rapier-rail study` (and `rapier-rail` without arguments): runs or merges, and says where
/// the results are.
pub fn study(
    file: Option<&Path>,
    out_dir: &Path,
    shard: Option<&str>,
    action: StudyAction,
) -> CliResult {
    if action == StudyAction::Merge {
        return Ok(match merge(out_dir, None)? {
            Some(r) => format!(
                "joined {} cases into {}",
                r.cases.len(),
                out_dir.join("study.json").display()
            ),
            None => {
                return Err(format!(
                    "{}: no complete set of study_shard_I_of_N.json to join: nothing merged",
                    out_dir.display()
                )
                .into())
            }
        });
    }
    let file = match file {
        Some(f) => f.to_path_buf(),
        None => default_study_file()?,
    };
    let study = Study::from_file(&file)?;
    let shard = shard.map(Shard::parse).transpose()?;
    create_dir(out_dir)?;
    let multi = indicatif::MultiProgress::new();
    let bars: std::sync::Mutex<std::collections::HashMap<String, RunProgress>> = Default::default();
    let progress = |name: &str, p: Progress| {
        let Ok(mut bars) = bars.lock() else { return };
        let bar = bars
            .entry(name.to_string())
            .or_insert_with(|| RunProgress::new(name, p.total_m, Some(&multi)));
        bar.update(&p);
    };
    eprintln!(
        "rapier-rail: study `{}` ({}), {} jobs{} into {}",
        study.name,
        file.display(),
        study.job_count(),
        shard.map_or(String::new(), |s| format!(
            ", shard {}/{}",
            s.index, s.count
        )),
        out_dir.display()
    );
    let resume = action == StudyAction::Resume;
    let result = study.run_resuming(out_dir, shard, resume, &progress)?;
    if let Ok(bars) = bars.lock() {
        for b in bars.values() {
            b.finish();
        }
    }
    let mut report = case_lines(&result);
    let stopped: Vec<&str> = result
        .cases
        .iter()
        .filter(|c| c.summary.stopped.is_some())
        .map(|c| c.name.as_str())
        .collect();
    if !stopped.is_empty() {
        report.push_str(&format!(
            "{} of {} cases stopped before their end (derailed or unstable: results up to the \
             stop, summary.json `stopped`): {}\n",
            stopped.len(),
            result.cases.len(),
            stopped.join(", ")
        ));
    }
    match shard {
        None => {
            write_study(out_dir, &result, "study.json")?;
            report.push_str(&format!(
                "study `{}`: {} jobs in {:.1} s; results in {} (study.json; study_summary.csv, one row per case; one directory per case with wheels.csv, summary.json and plots; contact_ellipse/)",
                result.study,
                result.total_cases,
                result.wall_s,
                out_dir.display()
            ));
        }
        Some(s) => {
            write_study(out_dir, &result, &s.file_name())?;
            report.push_str(&format!(
                "shard {}/{} of study `{}`: {} jobs in {:.1} s into {}",
                s.index,
                s.count,
                result.study,
                result.cases.len() + usize::from(!result.ellipse.is_empty()),
                result.wall_s,
                out_dir.display()
            ));
            if merge_once(out_dir, Some(&result.study))?.is_some() {
                report.push_str(&format!(
                    "\nall {} shards present: joined into {}",
                    s.count,
                    out_dir.join("study.json").display()
                ));
            }
        }
    }
    Ok(report)
}

/// One line per case: speed, distance, real-time factor, the front left wheel's normal force.
fn case_lines(result: &StudyResult) -> String {
    let mut report = String::new();
    for c in &result.cases {
        if let Some(why) = &c.summary.stopped {
            report.push_str(&format!(
                "{:<28} {:>6.0} km/h  stopped after {:.1} of {:.1} m: {why}\n",
                c.name,
                c.speed_kmh,
                c.summary.simulated_s * c.speed_kmh / 3.6,
                c.summary.distance_m,
            ));
            continue;
        }
        let front = c.summary.wheels.first();
        report.push_str(&format!(
            "{:<28} {:>6.0} km/h  {:>7.1} m  {:>6.1}× faster than real time  front-left normal force mean {:>7.2} kN, max {:>7.2} kN, mean of 5 largest {:>7.2} kN\n",
            c.name,
            c.speed_kmh,
            c.summary.distance_m,
            c.summary.realtime_factor,
            front.map_or(0.0, |w| w.normal_force_n.mean / 1e3),
            front.map_or(0.0, |w| w.normal_force_n.max / 1e3),
            front.map_or(0.0, |w| w.normal_force_n.mean_of_5_largest / 1e3),
        ));
    }
    report
}

/// `--fail-on-derailment`: an error naming the cases of the study (or shard) just written to
/// `out_dir` that derailed.
pub fn fail_on_derailment(
    out_dir: &Path,
    shard: Option<&str>,
) -> Result<(), Box<dyn std::error::Error>> {
    let name = match shard.map(Shard::parse).transpose()? {
        Some(s) => s.file_name(),
        None => "study.json".into(),
    };
    let path = out_dir.join(&name);
    let text = crate::limits::read_text(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let r: StudyResult =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let derailed: Vec<&str> = r
        .cases
        .iter()
        .filter(|c| c.summary.derailed.is_some())
        .map(|c| c.name.as_str())
        .collect();
    if derailed.is_empty() {
        return Ok(());
    }
    Err(format!(
        "{} of {} cases derailed (--fail-on-derailment): {}; every result is written to {}",
        derailed.len(),
        r.cases.len(),
        derailed.join(", "),
        out_dir.display()
    )
    .into())
}
