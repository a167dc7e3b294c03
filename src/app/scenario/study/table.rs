//! `study_summary.csv`: one row per case — the case, its parameters and the figures of its run an
//! engineer compares first, each the worst over the vehicle's wheels — for a table, or a plot
//! against the swept parameter.

use super::{CaseResult, StudyResult};
use crate::app::output::{Stats, Summary};

/// One case's row of `study_summary.csv` (and of the Python bindings' study tables). Forces in N,
/// pressures in Pa, lengths in m; "worst" is over the vehicle's wheels (or wheelsets for ΣY);
/// `Y` positive towards the track centre, ΣY towards the outer rail.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CaseRow {
    /// Case name.
    pub case: String,
    /// Index in the study's case list.
    pub index: usize,
    /// Scenario file.
    pub scenario: String,
    /// Speed [km/h].
    pub speed_kmh: f64,
    /// Wheel–rail friction coefficient.
    pub friction: f64,
    /// Time step \[s\].
    pub dt_s: f64,
    /// Distance run \[m\].
    pub distance_m: f64,
    /// Vehicle file (empty: the built-in coach).
    pub vehicle: String,
    /// Track file (empty: rigid straight track).
    pub track: String,
    /// Irregularity spectrum (empty: none).
    pub spectrum: String,
    /// Seed of the random irregularities (empty: none).
    pub irregularity_seed: Option<u64>,
    /// Simulated time \[s\] (to the stop, for a case that stopped).
    pub simulated_s: f64,
    /// Whether the run derailed.
    pub derailed: bool,
    /// Whether the run stopped before its end (derailed, unstable or interrupted).
    pub stopped: bool,
    /// Largest vertical wheel force Q \[N\].
    pub q_max_n: f64,
    /// Largest mean of a wheel's five largest Q peaks \[N\].
    pub q_peaks5_max_n: f64,
    /// Smallest vertical wheel force Q \[N\].
    pub q_min_n: f64,
    /// Largest |Y| \[N\].
    pub y_abs_max_n: f64,
    /// Largest Y/Q.
    pub y_q_max: f64,
    /// Largest 2 m sliding mean of Y/Q (EN 14363: 0.8).
    pub y_q_2m_max: f64,
    /// Largest Y/Q over Nadal's limit on the flange (empty: never on the flange).
    pub nadal_ratio_max: Option<f64>,
    /// Largest wheel unloading ΔQ/Q₀.
    pub delta_q_q_max: f64,
    /// Largest Hertz peak pressure \[Pa\].
    pub p0_max_pa: f64,
    /// Largest mean of a wheel's five largest p₀ peaks \[Pa\].
    pub p0_peaks5_max_pa: f64,
    /// Largest |ΣY| of a wheelset \[N\].
    pub track_shift_force_abs_max_n: f64,
    /// Largest |ΣY| over its Prud'homme limit.
    pub prud_homme_ratio_max: f64,
    /// Largest lift of a wheel over its rail \[m\].
    pub wheel_lift_max_m: f64,
    /// Largest |angle of attack| of a wheelset \[mrad\].
    pub angle_of_attack_abs_max_mrad: f64,
}

impl CaseRow {
    /// The row of a study's case.
    pub fn of(c: &CaseResult) -> Self {
        let p = &c.parameters;
        Self {
            friction: p.friction,
            dt_s: p.dt_s,
            distance_m: p.distance_m,
            vehicle: p.vehicle.clone(),
            track: p.track.clone(),
            spectrum: p.spectrum.clone(),
            irregularity_seed: p.irregularity_seed,
            ..Self::of_summary(&c.name, c.index, &c.scenario, c.speed_kmh, &c.summary)
        }
    }

    /// The row of a run's summary, as case `index` named `case` of `scenario` at
    /// `speed_kmh` (the other parameters from the summary where it has them: the step; the
    /// rest empty or NaN).
    pub fn of_summary(
        case: &str,
        index: usize,
        scenario: &str,
        speed_kmh: f64,
        s: &Summary,
    ) -> Self {
        let w = &s.wheels;
        let max = |f: &dyn Fn(&crate::app::output::WheelSummary) -> f64| {
            w.iter().map(f).fold(f64::NAN, f64::max)
        };
        let abs_max = |st: &Stats| st.max.abs().max(st.min.abs());
        Self {
            case: case.into(),
            index,
            scenario: scenario.into(),
            speed_kmh,
            friction: f64::NAN,
            dt_s: s.dt_s,
            distance_m: s.distance_m,
            vehicle: String::new(),
            track: String::new(),
            spectrum: String::new(),
            irregularity_seed: None,
            simulated_s: s.simulated_s,
            derailed: s.derailed.is_some(),
            stopped: s.stopped.is_some(),
            q_max_n: max(&|x| x.vertical_force_n.max),
            q_peaks5_max_n: max(&|x| x.vertical_force_n.mean_of_5_largest),
            q_min_n: w
                .iter()
                .map(|x| x.vertical_force_n.min)
                .fold(f64::NAN, f64::min),
            y_abs_max_n: max(&|x| abs_max(&x.lateral_force_n)),
            y_q_max: max(&|x| x.y_q.max),
            y_q_2m_max: max(&|x| x.y_q_2m_max),
            nadal_ratio_max: w.iter().filter_map(|x| x.nadal_ratio_max).reduce(f64::max),
            delta_q_q_max: max(&|x| x.delta_q_q.max),
            p0_max_pa: max(&|x| x.p0_pa.max),
            p0_peaks5_max_pa: max(&|x| x.p0_pa.mean_of_5_largest),
            track_shift_force_abs_max_n: max(&|x| abs_max(&x.track_shift_force_n)),
            prud_homme_ratio_max: max(&|x| {
                abs_max(&x.track_shift_force_n) / x.prud_homme_limit_n.max(f64::MIN_POSITIVE)
            }),
            wheel_lift_max_m: max(&|x| x.wheel_lift_m.max),
            angle_of_attack_abs_max_mrad: max(&|x| abs_max(&x.angle_of_attack_mrad)),
        }
    }
}

/// The rows of a study's cases, in study order.
pub fn case_rows(r: &StudyResult) -> Vec<CaseRow> {
    r.cases.iter().map(CaseRow::of).collect()
}

/// `study_summary.csv`'s text: a header of [`CaseRow`]'s field names, one row per case (numbers in
/// their shortest round-trip form; an empty cell for no Nadal ratio).
pub fn study_csv(rows: &[CaseRow]) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)?;
    }
    if rows.is_empty() {
        // the header alone: serialized with a blank row, which is then dropped
        w.serialize(CaseRow::blank())?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| csv::Error::from(e.into_error()))?;
    let text = String::from_utf8_lossy(&bytes).into_owned();
    Ok(match rows.is_empty() {
        true => text
            .lines()
            .next()
            .map(|h| format!("{h}\n"))
            .unwrap_or_default(),
        false => text,
    })
}

impl CaseRow {
    /// A row of zeros (for the header of an empty table).
    fn blank() -> Self {
        Self {
            case: String::new(),
            index: 0,
            scenario: String::new(),
            speed_kmh: 0.0,
            friction: 0.0,
            dt_s: 0.0,
            distance_m: 0.0,
            vehicle: String::new(),
            track: String::new(),
            spectrum: String::new(),
            irregularity_seed: None,
            simulated_s: 0.0,
            derailed: false,
            stopped: false,
            q_max_n: 0.0,
            q_peaks5_max_n: 0.0,
            q_min_n: 0.0,
            y_abs_max_n: 0.0,
            y_q_max: 0.0,
            y_q_2m_max: 0.0,
            nadal_ratio_max: None,
            delta_q_q_max: 0.0,
            p0_max_pa: 0.0,
            p0_peaks5_max_pa: 0.0,
            track_shift_force_abs_max_n: 0.0,
            prud_homme_ratio_max: 0.0,
            wheel_lift_max_m: 0.0,
            angle_of_attack_abs_max_mrad: 0.0,
        }
    }
}
