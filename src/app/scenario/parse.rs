//! Reading a scenario file: TOML into the spec, every value checked (errors name the file
//! and the line of the key), the vehicle loaded.

use std::path::Path;

use super::{file_stem, KeyLines, Scenario, ScenarioError, ScenarioSpec, COACH_URDF};
use crate::track::file::{line_of, toml_error_message};
use crate::vehicle::VehicleModel;

impl Scenario {
    /// Parses scenario text; `file` names it in messages and anchors relative paths.
    pub fn parse(text: &str, file: &Path) -> Result<Self, ScenarioError> {
        let fname = file.display().to_string();
        let spec: ScenarioSpec = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            file: fname.clone(),
            message: toml_error_message(text, &e),
        })?;
        let invalid = |key: &str, problem: &str, value: String| ScenarioError::Invalid {
            file: fname.clone(),
            line: line_of(text, key, 0),
            problem: problem.into(),
            value,
        };
        check_spec(&spec, &invalid)?;
        let (s, o) = (&spec, &spec.output);
        let base = file.parent().unwrap_or(Path::new("."));
        let vehicle = match &s.vehicle {
            Some(v) => VehicleModel::from_urdf_file(base.join(v)),
            None => VehicleModel::from_urdf_str(COACH_URDF, "urdf/coach.urdf (built in)"),
        }
        .map_err(|e| ScenarioError::Vehicle {
            scenario: fname.clone(),
            source: Box::new(e),
        })?;
        let n_ws = vehicle.wheelsets.len();
        let links: Vec<&str> = vehicle
            .wheelsets
            .iter()
            .map(|w| vehicle.bodies[w.body].name.as_str())
            .collect();
        let fits = match &o.plot_wheelset {
            super::WheelsetChoice::Position(i) => (1..=n_ws).contains(i),
            super::WheelsetChoice::Link(n) => links.contains(&n.as_str()),
        };
        if !fits {
            return Err(invalid(
                "plot_wheelset",
                &format!(
                    "plot_wheelset must be a wheelset's link ({}) or its position from the front, 1…{n_ws}",
                    links.join(", ")
                ),
                o.plot_wheelset.to_string(),
            ));
        }
        if let Some(n) = &s.name {
            if !is_plain_name(n) {
                return Err(invalid(
                    "name",
                    "a scenario's name names its output directory: letters, digits, _, - and \
                     . (not first), at most 100 characters, no path",
                    format!("{n:?}"),
                ));
            }
        }
        let name = s
            .name
            .clone()
            .unwrap_or_else(|| file_stem(file, "scenario"));
        let sc = Self {
            spec,
            name,
            file: file.to_path_buf(),
            vehicle,
            key_lines: KeyLines::of(text),
        };
        check_samples(&sc, &invalid)?;
        Ok(sc)
    }
}

/// A name that is one plain path component: letters, digits, `_`, `-` and `.` (not first), at
/// most 100 characters (so `out/NAME` stays inside `out/`).
pub(crate) fn is_plain_name(n: &str) -> bool {
    !n.is_empty()
        && n.len() <= 100
        && !n.starts_with('.')
        && n.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

/// The speed is positive and at most [`crate::limits::MAX_SPEED_KMH`] \[km/h\].
pub(crate) fn check_speed(v_kmh: f64) -> Result<(), String> {
    use crate::limits::MAX_SPEED_KMH;
    if v_kmh.is_finite() && v_kmh > 0.0 && v_kmh <= MAX_SPEED_KMH {
        Ok(())
    } else {
        Err(format!(
            "speed_kmh must be positive and at most {MAX_SPEED_KMH} km/h (above the rail speed record, 574.8 km/h)"
        ))
    }
}

/// A wheel–rail friction coefficient a run may take: 0 ≤ μ < 2.
pub(crate) fn check_friction(mu: f64) -> Result<(), String> {
    if mu.is_finite() && (0.0..2.0).contains(&mu) {
        Ok(())
    } else {
        Err("friction must be in [0, 2)".into())
    }
}

/// A time step \[s\] a run may take: [`crate::limits::MIN_DT_S`] to 2 ms.
pub(crate) fn check_dt(dt_s: f64) -> Result<(), String> {
    use crate::limits::MIN_DT_S;
    if dt_s.is_finite() && (MIN_DT_S..=2e-3).contains(&dt_s) {
        Ok(())
    } else {
        Err(format!("dt_s must be in [{MIN_DT_S:e}, 2e-3] s"))
    }
}

/// Memory the run's samples keep for the plots and statistics \[bytes per sample\]: two
/// plot rows of 5 numbers, and per wheelset its track shift force and its wheels' patches on
/// the shakedown map (up to 2 per wheel).
fn bytes_per_sample(wheelsets: usize) -> f64 {
    80.0 + 80.0 * wheelsets as f64
}

/// The run's steps are at most [`crate::limits::MAX_STEPS`] and its samples fit in the memory
/// budget (checked again after every override of the speed, the step or the distance).
pub(crate) fn check_samples(
    sc: &Scenario,
    invalid: &dyn Fn(&str, &str, String) -> ScenarioError,
) -> Result<(), ScenarioError> {
    let steps = sc.duration_s() / sc.spec.dt_s;
    if !(steps.is_finite() && steps <= crate::limits::MAX_STEPS) {
        let key = match sc.spec.duration_s {
            Some(_) => "duration_s",
            None => "distance_m",
        };
        return Err(invalid(
            key,
            &format!(
                "the run would take {steps:.3e} time steps (at most {:e}): run less far, faster, \
                 or with a longer dt_s",
                crate::limits::MAX_STEPS
            ),
            format!("{:.4e} s at dt_s = {:e} s", sc.duration_s(), sc.spec.dt_s),
        ));
    }
    let o = &sc.spec.output;
    let samples = sc.duration_s() / o.sample_interval_s.max(sc.spec.dt_s);
    crate::limits::check_budget(
        "the run's samples",
        samples * bytes_per_sample(sc.vehicle.wheelsets.len()),
        "distance / (speed × sample_interval_s) too large: run less far or sample less often",
    )
    .map_err(|problem| {
        let key = match sc.spec.duration_s {
            Some(_) => "duration_s",
            None => "distance_m",
        };
        invalid(key, &problem, format!("{} samples", samples))
    })
}

/// Checks every value of the spec; `invalid(key, problem, value)` makes the error.
fn check_spec(
    s: &ScenarioSpec,
    invalid: &dyn Fn(&str, &str, String) -> ScenarioError,
) -> Result<(), ScenarioError> {
    let positive = |v: f64| v.is_finite() && v > 0.0;
    if let Err(problem) = check_speed(s.speed_kmh) {
        return Err(invalid(
            "speed_kmh",
            &problem,
            crate::limits::show(s.speed_kmh),
        ));
    }
    let o = &s.output;
    if !(positive(o.sample_interval_s) && o.sample_interval_s <= 10.0) {
        return Err(invalid(
            "sample_interval_s",
            "sample_interval_s must be in (0, 10] s",
            o.sample_interval_s.to_string(),
        ));
    }
    if !(o.record_from_m.is_finite() && o.record_from_m >= 0.0) {
        return Err(invalid(
            "record_from_m",
            "record_from_m must be zero or positive",
            o.record_from_m.to_string(),
        ));
    }
    if !s.start_m.is_finite() {
        return Err(invalid(
            "start_m",
            "start_m must be finite",
            s.start_m.to_string(),
        ));
    }
    if s.distance_m.is_some() && s.duration_s.is_some() {
        return Err(invalid(
            "duration_s",
            "give distance_m or duration_s, not both",
            format!("{:?}", s.duration_s),
        ));
    }
    if let Some(d) = s.distance_m.filter(|&d| !positive(d)) {
        return Err(invalid(
            "distance_m",
            "distance_m must be positive",
            d.to_string(),
        ));
    }
    if let Some(d) = s.duration_s.filter(|&d| !positive(d)) {
        return Err(invalid(
            "duration_s",
            "duration_s must be positive",
            d.to_string(),
        ));
    }
    if let Err(problem) = check_dt(s.dt_s) {
        return Err(invalid("dt_s", &problem, crate::limits::show(s.dt_s)));
    }
    if let Err(problem) = check_friction(s.friction) {
        return Err(invalid("friction", &problem, s.friction.to_string()));
    }
    if !(2..=100).contains(&s.fastsim_points) {
        return Err(invalid(
            "fastsim_points",
            "fastsim_points must be 2 … 100",
            s.fastsim_points.to_string(),
        ));
    }
    check_recording(s, invalid)?;
    check_loads(&s.loads, invalid)?;
    check_wear(&s.wear, invalid)?;
    check_output(s, invalid)
}

/// `record_from_m` within the run.
fn check_recording(
    s: &ScenarioSpec,
    invalid: &dyn Fn(&str, &str, String) -> ScenarioError,
) -> Result<(), ScenarioError> {
    let o = &s.output;
    let distance = match (s.distance_m, s.duration_s) {
        (Some(d), _) => d,
        (None, Some(t)) => t * s.speed_kmh / 3.6,
        (None, None) => 300.0,
    };
    if o.record_from_m >= distance {
        return Err(invalid(
            "record_from_m",
            &format!(
                "record_from_m must be shorter than the run ({} m): nothing would be recorded",
                crate::limits::show(distance)
            ),
            crate::limits::show(o.record_from_m),
        ));
    }
    Ok(())
}

/// Every `[[loads]]` force finite.
fn check_loads(
    loads: &[super::spec::LoadSpec],
    invalid: &dyn Fn(&str, &str, String) -> ScenarioError,
) -> Result<(), ScenarioError> {
    for l in loads {
        if let Some(k) = l.force_n.iter().position(|f| !f.is_finite()) {
            return Err(invalid(
                "force_n",
                &format!(
                    "[[loads]] on `{}`: force_n is [x, y, z] in newtons, each finite; its {} is not",
                    l.body,
                    ["x", "y", "z"][k]
                ),
                crate::limits::show(l.force_n[k]),
            ));
        }
    }
    Ok(())
}

/// The `[wear]` table: Archard's k in [0, 1], the hardness 10 MPa … 100 GPa.
fn check_wear(
    w: &crate::app::output::WearModel,
    invalid: &dyn Fn(&str, &str, String) -> ScenarioError,
) -> Result<(), ScenarioError> {
    if !(w.archard_k.is_finite() && (0.0..=1.0).contains(&w.archard_k)) {
        return Err(invalid(
            "archard_k",
            "[wear] archard_k is Archard's dimensionless coefficient, 0 … 1 (1e-4 typical)",
            crate::limits::show(w.archard_k),
        ));
    }
    if let Err(e) = crate::limits::check_range("hardness_pa", w.hardness_pa, (1e7, 1e11), "Pa") {
        return Err(invalid(
            "hardness_pa",
            &format!("[wear] {e} (rail steel about 3e9)"),
            crate::limits::show(w.hardness_pa),
        ));
    }
    Ok(())
}

/// The `[output]`, `[wear]` and `[rail_steel]` tables.
fn check_output(
    s: &ScenarioSpec,
    invalid: &dyn Fn(&str, &str, String) -> ScenarioError,
) -> Result<(), ScenarioError> {
    use crate::contact::subsurface::Steel;
    for (table, spec, default) in [
        ("rail_steel", &s.rail_steel, Steel::r260()),
        ("wheel_steel", &s.wheel_steel, Steel::er7()),
    ] {
        if let Err(e) = spec.steel_or(default) {
            let bad_k = spec.shear_yield_pa.filter(|k| !(k.is_finite() && *k > 0.0));
            let (key, value) = match bad_k {
                Some(k) => ("shear_yield_pa", k),
                None => ("yield_stress_pa", spec.yield_stress_pa.unwrap_or(f64::NAN)),
            };
            return Err(invalid(key, &format!("[{table}] {e}"), value.to_string()));
        }
    }
    Ok(())
}
