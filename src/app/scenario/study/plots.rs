//! The study's plots: each headline result of `study_summary.csv` against each parameter its
//! cases vary, `study_<result>_vs_<parameter>.png`, one line per group of cases that share
//! the scenario and every other parameter.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::CaseRow;
use crate::app::output::plot::{marked_chart, Series};
use crate::app::output::OutputError;

/// The results plotted: (column, axis label, factor from the column's unit to the axis').
const RESULTS: [(&str, &str, f64); 6] = [
    ("q_max_n", "largest Q [kN]", 1e-3),
    (
        "q_peaks5_max_n",
        "mean of the five largest Q peaks [kN]",
        1e-3,
    ),
    ("y_q_max", "largest Y/Q", 1.0),
    ("delta_q_q_max", "largest ΔQ/Q", 1.0),
    ("p0_max_pa", "largest p0 [MPa]", 1e-6),
    ("track_shift_force_abs_max_n", "largest |ΣY| [kN]", 1e-3),
];

/// How many numeric parameters a row has (the step is a numerical setting, not a parameter
/// of the physics: a speed sweep's cases may each take their own).
const PARAMETERS: usize = 3;

/// A row's numeric parameters: (column, axis label, value).
fn parameters(r: &CaseRow) -> [(&'static str, &'static str, f64); PARAMETERS] {
    [
        ("speed_kmh", "speed [km/h]", r.speed_kmh),
        ("friction", "friction coefficient", r.friction),
        (
            "irregularity_seed",
            "irregularity seed",
            r.irregularity_seed.map_or(f64::NAN, |s| s as f64),
        ),
    ]
}

/// A text parameter: its name and how a row gives it.
type TextParameter = (&'static str, fn(&CaseRow) -> String);

/// A row's result by column name.
fn result(r: &CaseRow, column: &str) -> f64 {
    match column {
        "q_max_n" => r.q_max_n,
        "q_peaks5_max_n" => r.q_peaks5_max_n,
        "y_q_max" => r.y_q_max,
        "delta_q_q_max" => r.delta_q_q_max,
        "p0_max_pa" => r.p0_max_pa,
        "track_shift_force_abs_max_n" => r.track_shift_force_abs_max_n,
        _ => f64::NAN,
    }
}

/// Writes the plots into `dir` for every parameter that takes more than one value among
/// `rows`; returns the files written.
pub fn study_plots(dir: &Path, rows: &[CaseRow]) -> Result<Vec<PathBuf>, OutputError> {
    let mut files = Vec::new();
    for p in 0..PARAMETERS {
        let values: Vec<f64> = rows.iter().map(|r| parameters(r)[p].2).collect();
        let mut distinct: Vec<u64> = values
            .iter()
            .filter(|v| v.is_finite())
            .map(|v| v.to_bits())
            .collect();
        distinct.sort_unstable();
        distinct.dedup();
        if distinct.len() < 2 {
            continue;
        }
        let (param, x_label) = match rows.first() {
            Some(r) => (parameters(r)[p].0, parameters(r)[p].1),
            None => continue,
        };
        // a group: the scenario and the other parameters, named by what varies among them
        let varies = |f: &dyn Fn(&CaseRow) -> String| {
            let mut v: Vec<String> = rows.iter().map(f).collect();
            v.sort();
            v.dedup();
            v.len() > 1
        };
        let group = |r: &CaseRow| {
            let mut parts = vec![r.scenario.clone()];
            for (q, (name, _, v)) in parameters(r).iter().enumerate() {
                let other = move |x: &CaseRow| parameters(x)[q].2.to_bits().to_string();
                if q != p && v.is_finite() && varies(&other) {
                    parts.push(format!("{name} {v}"));
                }
            }
            let texts: [TextParameter; 3] = [
                ("vehicle", |x| x.vehicle.clone()),
                ("track", |x| x.track.clone()),
                ("spectrum", |x| x.spectrum.clone()),
            ];
            for (name, f) in texts {
                if varies(&f) {
                    let v = f(r);
                    parts.push(format!("{name} {}", if v.is_empty() { "none" } else { &v }));
                }
            }
            parts.join(", ")
        };
        for (column, y_label, factor) in RESULTS {
            let mut groups: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
            for r in rows {
                let x = parameters(r)[p].2;
                groups
                    .entry(group(r))
                    .or_default()
                    .push((x, result(r, column) * factor));
            }
            for pts in groups.values_mut() {
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            }
            let series: Vec<Series<'_>> = groups
                .iter()
                .map(|(label, points)| Series { label, points })
                .collect();
            let path = dir.join(format!("study_{column}_vs_{param}.png"));
            marked_chart(
                &path,
                &format!("{y_label} against {x_label}"),
                x_label,
                y_label,
                &series,
            )?;
            files.push(path);
        }
    }
    Ok(files)
}
