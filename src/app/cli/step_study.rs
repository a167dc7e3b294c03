//! `rapier-rail step-study`: a scenario at several time steps against a much finer one (see
//! [`crate::app::scenario::step_study`]).

use std::path::{Path, PathBuf};

use super::{CliResult, Format};
use crate::app::output::plot::{log_log_chart, Series};
use crate::app::scenario::step_study::{StepStudy, REFERENCE_DT_S};
use crate::app::scenario::Scenario;

/// What `step-study` is asked.
#[derive(Debug)]
pub struct StepStudyRequest<'a> {
    /// Scenario file.
    pub scenario: &'a Path,
    /// Forward speed [km/h] instead of the scenario's.
    pub speed_kmh: Option<f64>,
    /// The steps \[s\] (empty: the scenario's dt, dt/2, dt/4 and 2 dt).
    pub dts_s: &'a [f64],
    /// The reference step \[s\] (None: 12.5 µs).
    pub reference_dt_s: Option<f64>,
    /// Where the plot goes (None: `out/<name>_step_study`).
    pub out: Option<PathBuf>,
}

/// Runs the study; prints its table (and writes `step_study.png`) or its JSON.
pub fn step_study(request: &StepStudyRequest<'_>, format: Format) -> CliResult {
    let mut scenario = Scenario::from_file(request.scenario)?;
    if let Some(v) = request.speed_kmh {
        scenario = scenario.with_speed_kmh(v)?;
    }
    let dt = scenario.spec.dt_s;
    let dts: Vec<f64> = if request.dts_s.is_empty() {
        vec![0.25 * dt, 0.5 * dt, dt, 2.0 * dt]
    } else {
        request.dts_s.to_vec()
    };
    let reference = request.reference_dt_s.unwrap_or(REFERENCE_DT_S);
    if let Some(&bad) = dts.iter().find(|&&d| d <= reference) {
        return Err(format!(
            "--dt {bad}: every step must be longer than the reference step {reference} s"
        )
        .into());
    }
    let quiet = format == Format::Json;
    let study = scenario.step_study(&dts, reference, |dt| {
        if !quiet {
            eprintln!(
                "step-study {}: running dt = {:.1} µs",
                scenario.name,
                dt * 1e6
            );
        }
    })?;
    if format == Format::Json {
        return Ok(serde_json::to_string_pretty(&study)?);
    }
    let out = request
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{}_step_study", scenario.name)));
    crate::app::output::create_dir(&out)?;
    let png = out.join("step_study.png");
    plot(&study, &png)?;
    Ok(format!("{}\nplot: {}", table(&study), png.display()))
}

/// Parses one step of `--dt`'s list \[s\].
pub fn parse_dt(text: &str) -> Result<f64, String> {
    let t = text.trim();
    t.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && *v > 0.0)
        .ok_or_else(|| format!("{t:?} is not a positive time step [s]"))
}

/// The study as a table for people.
pub fn table(s: &StepStudy) -> String {
    let mut t = format!(
        "step study of {} at {:.0} km/h against dt = {:.1} µs ({:.1}× faster than real time); \
         errors of the worst wheel\n\
         {:>9} {:>10} {:>11} {:>11} {:>10} {:>10} {:>9}\n",
        s.scenario,
        s.speed_kmh,
        s.reference_dt_s * 1e6,
        s.reference_real_time_factor,
        "dt [µs]",
        "× real",
        "Q 20Hz [%]",
        "Y 20Hz [%]",
        "peaks [%]",
        "Q max [%]",
        "Y/Q max",
    );
    for r in &s.runs {
        let e = &r.errors;
        t += &format!(
            "{:>9.1} {:>10.1} {:>11.4} {:>11.4} {:>+10.4} {:>+10.4} {:>+9.5}\n",
            r.dt_s * 1e6,
            r.real_time_factor,
            100.0 * e.q_20hz,
            100.0 * e.y_20hz,
            100.0 * e.q_peaks5,
            100.0 * e.q_max,
            e.y_q_max
        );
    }
    let list = |v: &[f64]| {
        v.iter()
            .map(|o| format!("{o:.2}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let o = &s.observed_order;
    t += &format!(
        "observed order between successive steps: Q 20 Hz {}; Y 20 Hz {}; peaks {}",
        list(&o.q_20hz),
        list(&o.y_20hz),
        list(&o.q_peaks5)
    );
    t
}

/// The errors against the step on log–log axes, with a line of slope 2.
fn plot(s: &StepStudy, png: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let pts = |f: fn(&crate::app::scenario::step_study::StepErrors) -> f64| -> Vec<(f64, f64)> {
        s.runs
            .iter()
            .map(|r| (r.dt_s * 1e6, 100.0 * f(&r.errors).abs()))
            .filter(|p| p.1 > 0.0)
            .collect()
    };
    let (q, y, p) = (pts(|e| e.q_20hz), pts(|e| e.y_20hz), pts(|e| e.q_peaks5));
    let slope: Vec<(f64, f64)> = match (s.runs.first(), q.first()) {
        (Some(r), Some(&(_, e0))) => s
            .runs
            .iter()
            .map(|x| (x.dt_s * 1e6, e0 * (x.dt_s / r.dt_s).powi(2)))
            .collect(),
        _ => Vec::new(),
    };
    log_log_chart(
        png,
        &format!(
            "{}: time-step error against dt = {:.1} µs, {:.0} km/h",
            s.scenario,
            s.reference_dt_s * 1e6,
            s.speed_kmh
        ),
        "time step [µs]",
        "error of the worst wheel [%]",
        &[
            Series {
                label: "Q 20 Hz (RMS / std)",
                points: &q,
            },
            Series {
                label: "Y 20 Hz (RMS / std)",
                points: &y,
            },
            Series {
                label: "mean of the 5 largest Q peaks",
                points: &p,
            },
            Series {
                label: "second order",
                points: &slope,
            },
        ],
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_parses_and_a_bad_one_is_named() {
        assert_eq!(parse_dt(" 2.5e-4").unwrap(), 2.5e-4);
        let e = parse_dt("abc").unwrap_err();
        assert!(e.contains("\"abc\""), "{e}");
        assert!(parse_dt("-1e-4").is_err() && parse_dt("NaN").is_err());
    }
}
