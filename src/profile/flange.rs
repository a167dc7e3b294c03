//! The flange of a wheel profile: its tip, height and largest angle (what flange climb and
//! Nadal's limit depend on).

use super::WheelProfile;

/// The flange of a wheel profile, found on its nodes (s < 0, the flange side of the tread
/// datum).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flange {
    /// Profile coordinate of the flange tip (its highest point) \[m\].
    pub tip_s_m: f64,
    /// Height of the flange tip over the tread datum, F(tip) − F(0) \[m\] (28 mm for S1002).
    pub height_m: f64,
    /// The largest flange angle, the steepest slope of the flank between the tip and the
    /// tread datum, atan(−dF/ds) \[rad\] (70° for S1002).
    pub max_angle_rad: f64,
    /// Where the flank is steepest \[m\].
    pub max_angle_s_m: f64,
}

impl WheelProfile {
    /// The flange: tip, height and largest angle. `None` for a profile without one (a cone,
    /// highest at its end: no tip with a back behind it).
    pub fn flange(&self) -> Option<Flange> {
        let c = &self.curve;
        let datum = c.z(0.0_f64.clamp(c.y_min(), c.y_max()));
        let (tip_s_m, tip_z) = c
            .nodes()
            .filter(|n| n.0 < 0.0)
            .max_by(|a, b| a.1.total_cmp(&b.1))?;
        // a flange rises to a tip and falls again to its back: a profile highest at its end
        // (a cone) has none
        if tip_z <= datum || tip_s_m <= c.y_min() + 0.5 * c.step() {
            return None;
        }
        // the steepest descent from the tip towards the datum, on a fine grid
        let n = ((-tip_s_m) / 1e-5).ceil().max(1.0) as usize;
        let (max_angle_s_m, slope) = (0..=n)
            .map(|i| tip_s_m * (1.0 - i as f64 / n as f64))
            .map(|s| (s, -c.z_dz(s).1))
            .max_by(|a, b| a.1.total_cmp(&b.1))?;
        Some(Flange {
            tip_s_m,
            height_m: tip_z - datum,
            max_angle_rad: slope.atan(),
            max_angle_s_m,
        })
    }

    /// The flange tip `(s, F)` \[m\], if the profile has a flange.
    pub fn flange_tip(&self) -> Option<(f64, f64)> {
        self.flange()
            .map(|f| (f.tip_s_m, f.height_m + self.curve.z(0.0)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn s1002_flange_as_the_standard_draws_it() {
        // EN 13715: flange height 28 mm over the tread datum, flank at 70°; the tip lies
        // between the flank and the flange back
        let f = WheelProfile::s1002().flange().expect("S1002 has a flange");
        assert!((f.height_m - 0.028).abs() < 2e-4, "height {}", f.height_m);
        assert!(
            (f.max_angle_rad.to_degrees() - 70.0).abs() < 0.1,
            "largest angle {}°",
            f.max_angle_rad.to_degrees()
        );
        assert!(f.tip_s_m < f.max_angle_s_m && f.max_angle_s_m < 0.0);
    }

    #[test]
    fn a_cone_has_no_flange() {
        assert!(WheelProfile::conical(1.0 / 40.0).flange().is_none());
    }
}
