//! `rapier-rail track` and `rapier-rail conicity`: a load moving on the flexible track, and a
//! pair's EN 15302 equivalent conicity.

use std::path::Path;

use super::args::PairArgs;
use super::{CliResult, Format};
use crate::contact::quasi_static::{ConicityCurve, Roll};
use crate::contact::ContactMaterial;
use crate::track::flexible::FoundationKind;
use crate::track::moving_load::moving_load;

/// `rapier-rail track`: a constant load moving along one rail of the track file's flexible
/// track, against the closed form.
pub fn track(
    track: &Path,
    load: f64,
    speed_kmh: f64,
    foundation: Option<&str>,
    format: Format,
) -> CliResult {
    let r = track_output(track, load, speed_kmh, foundation)?;
    if format == Format::Json {
        return Ok(serde_json::to_string_pretty(&r)?);
    }
    Ok(format!(
        "{} foundation, EI = {:.4e} N·m², m = {:.2} kg/m, k = {:.4e} N/m², v_cr = {:.1} m/s\n\
         load {:.0} N at {:.2} m/s: deflection under the load {:.4} mm (range {:.4}…{:.4} mm); \
         undamped Winkler closed form {:.4} mm",
        r.foundation,
        r.ei_n_m2,
        r.mass_per_m_kg,
        r.foundation_modulus_n_m2,
        r.critical_speed_m_s,
        r.load_n,
        r.speed_m_s,
        r.deflection_under_load_m * 1e3,
        r.deflection_range_m[0] * 1e3,
        r.deflection_range_m[1] * 1e3,
        r.closed_form_deflection_m * 1e3
    ))
}

/// What `rapier-rail track --json` prints: a load `load` \[N\] at `speed_kmh` moving along the
/// flexible rails of the track file (its `[flexible]` table, else the defaults), on a
/// `continuous` or `discrete` foundation if given.
pub fn track_output(
    track: &Path,
    load: f64,
    speed_kmh: f64,
    foundation: Option<&str>,
) -> Result<crate::track::moving_load::MovingLoadResult, Box<dyn std::error::Error>> {
    let t = crate::track::TrackFile::read(track)?;
    let mut config = t.flexible.unwrap_or_default();
    match foundation {
        None => {}
        Some("continuous") => config.foundation = FoundationKind::Continuous,
        Some("discrete") => config.foundation = FoundationKind::Discrete,
        Some(other) => {
            return Err(format!("--foundation {other}: expected `continuous` or `discrete`").into())
        }
    }
    if !speed_kmh.is_finite() {
        return Err(format!("--speed-kmh {speed_kmh}: not a number").into());
    }
    Ok(moving_load(&config, load, speed_kmh / 3.6)
        .map_err(|e| format!("{}: {e}", track.display()))?)
}

/// `rapier-rail conicity`: equivalent conicity against amplitude.
pub fn conicity(pair: &PairArgs, roll: Roll, format: Format) -> CliResult {
    let out = conicity_output(pair, roll)?;
    if format == Format::Json {
        return Ok(serde_json::to_string_pretty(&out)?);
    }
    let mut t = format!("{:>8} {:>8}\n", "ŷ [mm]", "tan γe");
    for (a, c) in out.amplitude_m.iter().zip(&out.conicity) {
        t.push_str(&format!("{:>8.1} {:>8.4}\n", a * 1e3, c));
    }
    Ok(t.trim_end().to_string())
}

/// The equivalent conicity curve of `pair` (what `conicity --json` prints, and the Python
/// binding's result); no contact at any shift is an error.
pub fn conicity_output(
    pair: &PairArgs,
    roll: Roll,
) -> Result<ConicityCurve, Box<dyn std::error::Error>> {
    let ws = pair.build(ContactMaterial::default())?;
    let out = ConicityCurve::of(&ws, roll);
    if out.conicity.is_empty() {
        return Err(format!(
            "conicity: the wheels find no contact on the rails at any lateral shift (gauge {} m, \
             flange-back distance {} m, rails {} at 1 : {}): is the gauge the wheelset's?",
            crate::limits::show(pair.rails.gauge),
            crate::limits::show(pair.flange_back),
            pair.rails.rail,
            crate::limits::show(pair.rails.rail_inclination)
        )
        .into());
    }
    Ok(out)
}
