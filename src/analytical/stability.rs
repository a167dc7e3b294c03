//! Running stability of the linear model: the damping ratios of the modes against speed, and
//! the linear critical (hunting) speed — the lowest speed at which an oscillating mode's
//! damping ratio crosses zero.
//!
//! The speed is scanned on a grid; the first grid interval with a crossing is bisected to the
//! asked tolerance. A mode that is unstable at the scan's first speed gives that speed (the
//! vehicle is unstable from the start: a free wheelset is, at every speed).

use super::{modes::HUNTING, WheelRailLinearisation};
use super::{LinearModel, LinearModelError, LinearModelOptions, Mode, Running};
use crate::vehicle::VehicleModel;

/// The speeds of a stability scan [m/s].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedScan {
    /// First speed [m/s] (> 0).
    pub from_m_s: f64,
    /// Last speed [m/s].
    pub to_m_s: f64,
    /// Grid step [m/s].
    pub step_m_s: f64,
    /// Width of the final bisection bracket [m/s].
    pub tolerance_m_s: f64,
}

impl Default for SpeedScan {
    /// 10 to 600 km/h in 5 km/h steps, bisected to 0.1 km/h.
    fn default() -> Self {
        let kmh = 1.0 / 3.6;
        Self {
            from_m_s: 10.0 * kmh,
            to_m_s: 600.0 * kmh,
            step_m_s: 5.0 * kmh,
            tolerance_m_s: 0.1 * kmh,
        }
    }
}

/// The modes at one speed.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SpeedPoint {
    /// Speed [m/s].
    pub speed_m_s: f64,
    /// Oscillating modes, least damped first.
    pub modes: Vec<Mode>,
}

/// The linear critical speed and the curve it was found on.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct LinearCriticalSpeed {
    /// The lowest speed at which a mode's damping ratio reaches zero [m/s] (None: stable over
    /// the whole scan).
    pub critical_speed_m_s: Option<f64>,
    /// Damped frequency of that mode at the critical speed \[Hz\].
    pub frequency_hz: Option<f64>,
    /// Its label (`hunting: …` when it is the hunting mode).
    pub label: Option<String>,
    /// The scan's grid points.
    pub curve: Vec<SpeedPoint>,
}

/// The least damped oscillating modes of the running model at `speed_m_s`.
pub fn modes_at(
    vehicle: &VehicleModel,
    options: &LinearModelOptions,
    wheelsets: &[WheelRailLinearisation],
    speed_m_s: f64,
) -> Result<Vec<Mode>, LinearModelError> {
    let opts = LinearModelOptions {
        running: Some(Running {
            speed_m_s,
            wheelsets: wheelsets.to_vec(),
        }),
        ..options.clone()
    };
    let mut modes: Vec<Mode> = LinearModel::new(vehicle, &opts)?
        .modes()?
        .into_iter()
        .filter(|m| m.damped_frequency_hz > 0.0)
        .collect();
    modes.sort_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio));
    Ok(modes)
}

/// Scans `scan`'s speeds for the linear critical speed (see the module doc).
pub fn linear_critical_speed(
    vehicle: &VehicleModel,
    options: &LinearModelOptions,
    wheelsets: &[WheelRailLinearisation],
    scan: &SpeedScan,
) -> Result<LinearCriticalSpeed, LinearModelError> {
    for (option, value, ok) in [
        ("first speed [m/s]", scan.from_m_s, scan.from_m_s > 0.0),
        (
            "last speed [m/s]",
            scan.to_m_s,
            scan.to_m_s >= scan.from_m_s,
        ),
        ("speed step [m/s]", scan.step_m_s, scan.step_m_s > 0.0),
        (
            "tolerance [m/s]",
            scan.tolerance_m_s,
            scan.tolerance_m_s > 0.0,
        ),
    ] {
        if !(value.is_finite() && ok) {
            return Err(LinearModelError::InvalidOption {
                option: option.into(),
                value,
            });
        }
    }
    let least = |v: f64| -> Result<Vec<Mode>, LinearModelError> {
        modes_at(vehicle, options, wheelsets, v)
    };
    let unstable = |modes: &[Mode]| modes.first().is_some_and(grows);
    let n = ((scan.to_m_s - scan.from_m_s) / scan.step_m_s).round() as usize;
    let mut curve = Vec::with_capacity(n + 1);
    let mut bracket = None;
    for k in 0..=n {
        let v = (scan.from_m_s + k as f64 * scan.step_m_s).min(scan.to_m_s);
        let modes = least(v)?;
        let crossed = unstable(&modes);
        curve.push(SpeedPoint {
            speed_m_s: v,
            modes,
        });
        if crossed && bracket.is_none() {
            bracket = Some((if k == 0 { v } else { v - scan.step_m_s }, v));
        }
    }
    let Some((mut lo, mut hi)) = bracket else {
        return Ok(LinearCriticalSpeed {
            critical_speed_m_s: None,
            frequency_hz: None,
            label: None,
            curve,
        });
    };
    while hi - lo > scan.tolerance_m_s {
        let mid = 0.5 * (lo + hi);
        if unstable(&least(mid)?) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let v = 0.5 * (lo + hi);
    // the mode that crossed: the least damped one just above the crossing
    let crossing = least(hi)?.into_iter().next();
    Ok(LinearCriticalSpeed {
        critical_speed_m_s: Some(v),
        frequency_hz: crossing.as_ref().map(|m| m.damped_frequency_hz),
        label: crossing.map(|m| m.label),
        curve,
    })
}

/// A mode whose damping ratio is within this of zero is neutral, not unstable: an undamped
/// mode's ratio comes out of the eigenvalues as ±1e-14 or so by rounding (a carbody
/// longitudinal mode without a longitudinal damper was reported as the critical speed at
/// the scan's first speed).
pub const NEUTRAL_DAMPING_RATIO: f64 = 1e-9;

/// Whether a mode grows: its damping ratio below −[`NEUTRAL_DAMPING_RATIO`].
pub fn grows(mode: &Mode) -> bool {
    mode.damping_ratio < -NEUTRAL_DAMPING_RATIO
}

/// Whether a label is the hunting mode's.
pub fn is_hunting(label: &str) -> bool {
    label.starts_with(HUNTING)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mode(damping_ratio: f64) -> Mode {
        Mode {
            frequency_hz: 0.6,
            damping_ratio,
            damped_frequency_hz: 0.6,
            label: "carbody longitudinal".into(),
            energy_share: 1.0,
            eigenvalue_re: -damping_ratio * 0.6 * std::f64::consts::TAU,
            eigenvalue_im: 0.6 * std::f64::consts::TAU,
        }
    }

    #[test]
    fn an_undamped_mode_with_a_round_off_damping_ratio_does_not_grow() {
        assert!(!grows(&mode(-9e-15)));
        assert!(!grows(&mode(0.0)));
        assert!(grows(&mode(-1e-6)));
    }
}
