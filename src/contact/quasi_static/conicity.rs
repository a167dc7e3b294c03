//! Equivalent conicity per EN 15302 (Annex B: integration of the nonlinear kinematic equation).
//!
//! A wheelset rolling without slip follows Klingel's kinematic equation with the actual
//! rolling-radius difference `Δr(y) = r_left − r_right` (y to the left):
//! `y'' = −Δr(y) / (2 e r₀)`, x the distance travelled, `2e` the distance between the contact
//! points. For an amplitude ŷ the oscillation runs between `y₁` and `y₂ = y₁ + 2ŷ` with
//! `∫_{y₁}^{y₂} Δr dy = 0`; its wavelength is `λ = 2 ∫_{y₁}^{y₂} dy / y'`, with
//! `y'² = −(1/(e r₀)) ∫_{y₁}^{y} Δr dy`. The equivalent conicity is the cone angle with the same
//! wavelength in Klingel's formula `λ = 2π √(e r₀ / tan γe)`: `tan γe = e r₀ (2π/λ)²`, which does
//! not depend on `e r₀`.

use super::WheelsetOnRails;

/// A rolling-radius difference function tabulated on increasing lateral shifts.
#[derive(Clone, Debug, PartialEq)]
pub struct RadiusDifference {
    /// Lateral shifts \[m\] (positive to the left), increasing.
    pub y_m: Vec<f64>,
    /// `r_left − r_right` \[m\].
    pub dr_m: Vec<f64>,
}

impl RadiusDifference {
    /// Linear interpolation of Δr; beyond the ends, linear extrapolation of the end interval.
    pub fn at(&self, y: f64) -> f64 {
        let n = self.y_m.len();
        let i = match self.y_m.binary_search_by(|v| v.total_cmp(&y)) {
            Ok(i) => return self.dr_m[i],
            Err(i) => i.clamp(1, n - 1),
        };
        let t = (y - self.y_m[i - 1]) / (self.y_m[i] - self.y_m[i - 1]);
        self.dr_m[i - 1] + t * (self.dr_m[i] - self.dr_m[i - 1])
    }

    /// ∫_{a}^{b} Δr dy, exact for the piecewise-linear interpolant.
    pub fn integral(&self, a: f64, b: f64) -> f64 {
        if b < a {
            return -self.integral(b, a);
        }
        let mut sum = 0.0;
        let mut lo = a;
        for &yk in self.y_m.iter().filter(|&&v| v > a && v < b) {
            sum += 0.5 * (self.at(lo) + self.at(yk)) * (yk - lo);
            lo = yk;
        }
        sum + 0.5 * (self.at(lo) + self.at(b)) * (b - lo)
    }

    /// Equivalent conicity tan γe at amplitude `amplitude_m` \[m\]; `None` when Δr does not
    /// restore. An oscillation reaching beyond the tabulated range uses Δr extrapolated linearly
    /// from the end intervals (at most one amplitude beyond each end).
    pub fn equivalent_conicity(&self, amplitude_m: f64) -> Option<f64> {
        self.oscillation(amplitude_m).map(|(c, _)| c)
    }

    /// Equivalent conicity and the lower turning point `y₁` of the oscillation \[m\].
    pub fn oscillation(&self, amplitude_m: f64) -> Option<(f64, f64)> {
        let (ymin, ymax) = (
            *self.y_m.first()? - amplitude_m,
            *self.y_m.last()? + amplitude_m,
        );
        let w = 2.0 * amplitude_m;
        if !(amplitude_m > 0.0) || ymax - ymin < w || self.y_m.len() < 2 {
            return None;
        }
        // y1 such that ∫_{y1}^{y1+w} Δr = 0 (increasing in y1 for a restoring Δr)
        let f = |y1: f64| self.integral(y1, y1 + w);
        let (mut lo, mut hi) = (ymin, ymax - w);
        let (flo, fhi) = (f(lo), f(hi));
        if !(flo < 0.0 && fhi > 0.0) {
            return None;
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if f(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let y1 = 0.5 * (lo + hi);
        // λ/2 = ∫ dy / y',  y = y1 + ŷ (1 − cos θ): dy = ŷ sin θ dθ removes the end singularities
        // (e r₀ = 1: it cancels)
        let n = 4000;
        let mut half = 0.0;
        let mut g = 0.0; // running ∫_{y1}^{y} Δr
        let mut y_prev = y1;
        for k in 0..n {
            let th = std::f64::consts::PI * (k as f64 + 0.5) / n as f64;
            let y = y1 + amplitude_m * (1.0 - th.cos());
            g += self.integral(y_prev, y);
            y_prev = y;
            let slope2 = -g;
            if slope2 <= 0.0 {
                return None;
            }
            half += amplitude_m * th.sin() / slope2.sqrt() * (std::f64::consts::PI / n as f64);
        }
        let lambda = 2.0 * half;
        Some(((2.0 * std::f64::consts::PI / lambda).powi(2), y1))
    }
}

/// Whether the wheelset's roll enters the rolling-radius difference.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Roll {
    /// The exact geometry of rigid contact, the wheelset rolled (default).
    #[default]
    Included,
    /// Each wheel's contact with the axle level: the simplification the EN 15302 benchmark's Δr
    /// agree with (see [`WheelsetOnRails::rolling_radius_difference_without_roll`]).
    LeftOut,
}

/// A pair's rolling-radius difference over ±10 mm (0.1 mm steps, as far as rigid contact is
/// found) and its equivalent conicity from 0.5 to 8 mm amplitude (0.1 mm steps).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct ConicityCurve {
    /// Amplitudes ŷ with a conicity \[m\].
    pub amplitude_m: Vec<f64>,
    /// Equivalent conicity tan γe at each amplitude [–].
    pub conicity: Vec<f64>,
    /// Lateral shifts where rigid contact was found \[m\].
    pub y_m: Vec<f64>,
    /// Rolling-radius difference r_left − r_right there \[m\].
    pub dr_m: Vec<f64>,
}

impl ConicityCurve {
    /// The curve of `pair`, with its roll as `roll` says.
    pub fn of(pair: &WheelsetOnRails, roll: Roll) -> Self {
        let mut y_m = Vec::new();
        let mut dr_m = Vec::new();
        for k in -100..=100 {
            let y = k as f64 * 1e-4;
            let d = match roll {
                Roll::Included => pair.rolling_radius_difference(y),
                Roll::LeftOut => pair.rolling_radius_difference_without_roll(y),
            };
            if let Ok(d) = d {
                y_m.push(y);
                dr_m.push(d);
            }
        }
        let f = RadiusDifference {
            y_m: y_m.clone(),
            dr_m: dr_m.clone(),
        };
        let (mut amplitude_m, mut conicity) = (Vec::new(), Vec::new());
        for k in 5..=80 {
            let a = k as f64 * 1e-4;
            if let Some(c) = f.equivalent_conicity(a) {
                amplitude_m.push(a);
                conicity.push(c);
            }
        }
        Self {
            amplitude_m,
            conicity,
            y_m,
            dr_m,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cone_has_its_own_conicity_at_every_amplitude() {
        let gamma = 0.05;
        let y: Vec<f64> = (-80..=80).map(|k| k as f64 * 1e-4).collect();
        let dr = RadiusDifference {
            dr_m: y.iter().map(|v| 2.0 * gamma * v).collect(),
            y_m: y,
        };
        for a in [1e-3, 3e-3, 6e-3] {
            let c = dr.equivalent_conicity(a).unwrap();
            assert!((c / gamma - 1.0).abs() < 1e-5, "{c}");
        }
        // an offset (unequal wheel radii) only moves the centre of the oscillation
        let shifted = RadiusDifference {
            dr_m: dr.dr_m.iter().map(|v| v + 2e-4).collect(),
            y_m: dr.y_m.clone(),
        };
        let c = shifted.equivalent_conicity(3e-3).unwrap();
        assert!((c / gamma - 1.0).abs() < 1e-5, "{c}");
    }

    #[test]
    fn non_restoring_or_zero_amplitude_gives_none() {
        let y: Vec<f64> = (-10..=10).map(|k| k as f64 * 1e-4).collect();
        let dr = RadiusDifference {
            dr_m: y.iter().map(|v| -0.1 * v).collect(),
            y_m: y.clone(),
        };
        assert!(dr.equivalent_conicity(5e-4).is_none());
        let dr = RadiusDifference {
            dr_m: y.iter().map(|v| 0.1 * v).collect(),
            y_m: y,
        };
        assert!(dr.equivalent_conicity(0.0).is_none());
        // beyond the table: linear extrapolation of a cone is the cone
        assert!((dr.equivalent_conicity(1.5e-3).unwrap() / 0.05 - 1.0).abs() < 1e-5);
    }
}
