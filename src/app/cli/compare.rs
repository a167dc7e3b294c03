//! `rapier-rail compare RUN_A RUN_B […] --out DIR`: several runs side by side — a table of
//! every wheel's statistics in each run with the differences to the first, and overlay plots
//! of the front wheelset's forces against the distance run.

use std::path::{Path, PathBuf};

use super::{CliResult, Format};
use crate::app::output::plot::{line_chart, Series};
use crate::app::output::{create_dir, write_atomic, Stats, Summary, WheelSummary};

/// A quantity of a wheel's summary: its name and how the summary gives its statistics.
type Quantity = (&'static str, fn(&WheelSummary) -> &Stats);

/// A statistic of a quantity: its name and value.
type Statistic = (&'static str, fn(&Stats) -> f64);

/// The statistics of each quantity.
const STATISTICS: [Statistic; 4] = [
    ("min", |s| s.min),
    ("max", |s| s.max),
    ("mean", |s| s.mean),
    ("mean_of_5_largest", |s| s.mean_of_5_largest),
];

/// The quantities compared.
const QUANTITIES: [Quantity; 6] = [
    ("normal_force_n", |w| &w.normal_force_n),
    ("vertical_force_n", |w| &w.vertical_force_n),
    ("lateral_force_n", |w| &w.lateral_force_n),
    ("y_q", |w| &w.y_q),
    ("delta_q_q", |w| &w.delta_q_q),
    ("p0_pa", |w| &w.p0_pa),
];

/// One row of the comparison: a wheel's statistic in each run, and each run's difference to
/// the first.
#[derive(Debug, serde::Serialize)]
pub struct CompareRow {
    /// Wheel id.
    pub wheel: String,
    /// `<quantity>.<statistic>`, e.g. `normal_force_n.mean_of_5_largest`.
    pub quantity: String,
    /// The value in each run, in the order given.
    pub values: Vec<f64>,
    /// Each run's value less the first run's.
    pub differences: Vec<f64>,
}

/// `rapier-rail compare --json`.
#[derive(Debug, serde::Serialize)]
pub struct CompareOutput {
    /// The runs' directories.
    pub runs: Vec<String>,
    /// Every wheel present in all runs, every quantity and statistic.
    pub rows: Vec<CompareRow>,
    /// The files written.
    pub files: Vec<String>,
}

fn read_summary(dir: &Path) -> Result<Summary, Box<dyn std::error::Error>> {
    let path = dir.join("summary.json");
    let text = crate::limits::read_text(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?)
}

/// The comparison of the runs in `dirs` (at least two); its table (`compare.csv`) and plots
/// written into `out`.
pub fn compare(dirs: &[PathBuf], out: &Path, format: Format) -> CliResult {
    if dirs.len() < 2 {
        return Err("compare needs at least two run directories".into());
    }
    let summaries: Vec<Summary> = dirs
        .iter()
        .map(|d| read_summary(d))
        .collect::<Result<_, _>>()?;
    let mut rows = Vec::new();
    for w in &summaries[0].wheels {
        let per_run: Option<Vec<&WheelSummary>> = summaries
            .iter()
            .map(|s| s.wheels.iter().find(|x| x.id == w.id))
            .collect();
        let Some(per_run) = per_run else { continue };
        for (name, get) in QUANTITIES {
            for (stat, of) in STATISTICS {
                let values: Vec<f64> = per_run.iter().map(|x| of(get(x))).collect();
                let differences = values.iter().map(|v| v - values[0]).collect();
                rows.push(CompareRow {
                    wheel: w.id.clone(),
                    quantity: format!("{name}.{stat}"),
                    values,
                    differences,
                });
            }
        }
    }
    if rows.is_empty() {
        return Err("the runs have no wheel in common".into());
    }
    create_dir(out)?;
    let mut files = vec![write_table(out, dirs, &rows)?];
    files.extend(overlay_plots(out, dirs, &summaries[0])?);
    let o = CompareOutput {
        runs: dirs.iter().map(|d| d.display().to_string()).collect(),
        rows,
        files: files.iter().map(|f| f.display().to_string()).collect(),
    };
    if format == Format::Json {
        return Ok(serde_json::to_string_pretty(&o)?);
    }
    Ok(format!(
        "{} runs compared: {} wheel statistics in {}; plots {}",
        o.runs.len(),
        o.rows.len(),
        files[0].display(),
        files[1..]
            .iter()
            .map(|f| f.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

/// `compare.csv`: wheel, quantity, each run's value, each later run's difference to the first.
fn write_table(
    out: &Path,
    dirs: &[PathBuf],
    rows: &[CompareRow],
) -> Result<PathBuf, Box<dyn std::error::Error>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["wheel".to_string(), "quantity".to_string()];
    header.extend((0..dirs.len()).map(|i| format!("run{}", i + 1)));
    header.extend((1..dirs.len()).map(|i| format!("run{}_minus_run1", i + 1)));
    w.write_record(&header)?;
    for r in rows {
        let mut rec = vec![r.wheel.clone(), r.quantity.clone()];
        rec.extend(r.values.iter().map(|v| v.to_string()));
        rec.extend(r.differences[1..].iter().map(|v| v.to_string()));
        w.write_record(&rec)?;
    }
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    let path = out.join("compare.csv");
    write_atomic(&path, &bytes)?;
    Ok(path)
}

/// One column of a run's wheels.csv for one wheel: (distance, value) pairs.
fn column(
    dir: &Path,
    wheel: &str,
    name: &str,
) -> Result<Vec<(f64, f64)>, Box<dyn std::error::Error>> {
    let path = dir.join("wheels.csv");
    let mut r = csv::Reader::from_path(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let h = r.headers()?.clone();
    let idx = |n: &str| {
        h.iter()
            .position(|c| c == n)
            .ok_or_else(|| format!("{}: no column {n}", path.display()))
    };
    let (iw, id, iv) = (idx("wheel")?, idx("distance_m")?, idx(name)?);
    let mut out = Vec::new();
    for rec in r.records() {
        let rec = rec?;
        if &rec[iw] == wheel {
            if let (Ok(x), Ok(y)) = (rec[id].parse::<f64>(), rec[iv].parse::<f64>()) {
                out.push((x, y));
            }
        }
    }
    Ok(out)
}

/// `compare_<quantity>.png`: the front wheelset's two wheels in every run against the
/// distance run.
fn overlay_plots(
    out: &Path,
    dirs: &[PathBuf],
    first: &Summary,
) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let front: Vec<&str> = first.wheels.iter().take(2).map(|w| w.id.as_str()).collect();
    let mut files = Vec::new();
    for (name, label, scale) in [
        ("normal_force_n", "normal force [kN]", 1e-3),
        ("lateral_force_n", "lateral force Y [kN]", 1e-3),
        ("y_q", "Y/Q", 1.0),
    ] {
        let mut data = Vec::new();
        for (i, d) in dirs.iter().enumerate() {
            for w in &front {
                let pts: Vec<(f64, f64)> = column(d, w, name)?
                    .into_iter()
                    .map(|(x, y)| (x, y * scale))
                    .collect();
                data.push((format!("run{} {w}", i + 1), pts));
            }
        }
        let series: Vec<Series<'_>> = data
            .iter()
            .map(|(l, p)| Series {
                label: l,
                points: p,
            })
            .collect();
        let path = out.join(format!("compare_{name}.png"));
        line_chart(
            &path,
            &format!("{label}: {} runs", dirs.len()),
            "distance run [m]",
            label,
            &series,
        )?;
        files.push(path);
    }
    Ok(files)
}
