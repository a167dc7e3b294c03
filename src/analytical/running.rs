//! The wheel–rail forces of the linear model: linearised about centred running on straight
//! track at a forward speed, the model of running stability (hunting).
//!
//! A wheelset running at speed `V` with small lateral displacement `y` and yaw `ψ` (track
//! frame: y to the left, yaw positive turning the leading end to the left) has, per wheel, the
//! creepages of Kalker's linear theory (pure rolling at the centred rolling radius `r₀`, the
//! contact points at `±e`, the rolling-radius difference `r_l − r_r = 2 λ y`):
//!
//! ```text
//! longitudinal   ξx,l = −λ y / r₀ − e ψ̇ / V,    ξx,r = +λ y / r₀ + e ψ̇ / V
//! lateral        ξy   = ẏ / V − ψ                (both wheels)
//! ```
//!
//! with forces on the wheel `Fx = −f11 ξx`, `Fy = −f22 ξy` (`f11 = G a b c11`,
//! `f22 = G a b c22`, Kalker's coefficients at the centred contact's ellipse). Summed over the
//! two wheels, with the lateral resultant of the normal forces (the gravitational stiffness
//! `k_g`, from the difference of the contact angles as the wheelset moves):
//!
//! ```text
//! lateral  F_y = −2 f22 (ẏ / V − ψ) − k_g y
//! yaw      M_z = −2 f11 e (e ψ̇ / V + λ y / r₀)
//! ```
//!
//! so the linear model gains the damping `2 f22 / V` (lateral) and `2 f11 e² / V` (yaw), and
//! the non-symmetric stiffness `K_yψ = −2 f22`, `K_ψy = 2 f11 e λ / r₀`, `K_yy = k_g`. The spin
//! terms (f23, f33) and the gravitational yaw stiffness are left out (both small on a
//! tread contact). The wheelset's vertical motion and roll follow the rails (held), its spin
//! and longitudinal motion are held too.
//!
//! Without suspension and with large creep coefficients the kinematic solution `ẏ = V ψ`,
//! `e ψ̇ = −V λ y / r₀` remains: Klingel's oscillation at `ω = V √(λ / (e r₀))`.

use crate::contact::quasi_static::{
    ConicityCurve, EquilibriumError, RadiusDifference, Roll, WheelsetOnRails,
};
use crate::contact::tangential::kalker;

/// Equivalent conicity amplitude used when none is given \[m\] (UIC 518 / EN 14363 quote the
/// equivalent conicity at 3 mm amplitude).
pub const DEFAULT_CONICITY_AMPLITUDE_M: f64 = 3e-3;

/// The linearised wheel–rail contact of one wheelset (plain data; see the module doc).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct WheelRailLinearisation {
    /// Equivalent conicity λ [–].
    pub conicity: f64,
    /// Half the lateral distance between the two contact points `e` \[m\].
    pub contact_half_distance_m: f64,
    /// Rolling radius at the centred contact `r₀` \[m\].
    pub rolling_radius_m: f64,
    /// Kalker's longitudinal creep coefficient of one wheel `f11 = G a b c11` \[N\].
    pub f11_n: f64,
    /// Kalker's lateral creep coefficient of one wheel `f22 = G a b c22` \[N\].
    pub f22_n: f64,
    /// Lateral gravitational stiffness of the wheelset `k_g` [N/m] (restoring: positive).
    pub gravitational_stiffness_n_per_m: f64,
    /// Vertical load of each wheel it was computed for \[N\].
    pub wheel_load_n: f64,
    /// Contact angle of the centred contact \[rad\].
    pub contact_angle_rad: f64,
    /// Contact ellipse semi-axes at the centred contact, (a rolling, b lateral) \[m\].
    pub semi_axes_m: (f64, f64),
}

/// How [`WheelRailLinearisation::from_pair`] linearises.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearisationOptions {
    /// Amplitude \[m\] of the equivalent conicity (EN 15302) and of the secant of the
    /// gravitational stiffness.
    pub amplitude_m: f64,
    /// A given conicity instead of the profiles' equivalent one.
    pub conicity: Option<f64>,
}

impl Default for LinearisationOptions {
    fn default() -> Self {
        Self {
            amplitude_m: DEFAULT_CONICITY_AMPLITUDE_M,
            conicity: None,
        }
    }
}

impl WheelRailLinearisation {
    /// Linearises the contact of `pair` with `wheel_load_n` \[N\] on each wheel: the centred
    /// loaded contact gives the ellipses (hence f11, f22 by Kalker's table at the pair's
    /// Poisson ratio), `e` and `r₀`; the equivalent conicity is EN 15302's at
    /// `options.amplitude_m` (with the wheelset's roll) unless given; `k_g` is the secant of
    /// the normal forces' lateral resultant between `±amplitude_m`. Several patches on a wheel
    /// add their coefficients.
    pub fn from_pair(
        pair: &WheelsetOnRails,
        wheel_load_n: f64,
        options: &LinearisationOptions,
    ) -> Result<Self, EquilibriumError> {
        let amp = options.amplitude_m;
        if !(amp.is_finite() && amp > 0.0 && amp < 0.02) {
            return Err(EquilibriumError::Invalid {
                what: "conicity amplitude [m]",
                value: amp,
            });
        }
        let speed = 30.0;
        let centred = pair.loaded_contact(0.0, 0.0, wheel_load_n, speed)?;
        let g = pair.model.shear_pa();
        let nu = pair.model.material().poisson;
        let (mut f11, mut f22) = (0.0, 0.0);
        let (mut e, mut r0, mut angle, mut axes) = (0.0, 0.0, 0.0, (0.0, 0.0));
        for (k, side) in centred.patches.iter().enumerate() {
            let n_side: f64 = side.iter().map(|p| p.normal_force_n).sum();
            for p in side {
                let (a, b) = (p.hertz.a_m, p.hertz.b_m);
                let c = kalker::coefficients(a / b, nu);
                f11 += 0.5 * g * a * b * c.c11;
                f22 += 0.5 * g * a * b * c.c22;
                // force-weighted means over the patches, averaged over the two wheels
                let w = 0.5 * p.normal_force_n / n_side.max(f64::MIN_POSITIVE);
                let sign = if k == 0 { 1.0 } else { -1.0 };
                e += w * sign * p.point.y_track_m;
                r0 += w * p.point.rolling_radius_m;
                angle += w * p.point.contact_angle_rad;
                axes = (axes.0 + w * a, axes.1 + w * b);
            }
        }
        let conicity = match options.conicity {
            Some(c) => c,
            None => {
                let curve = ConicityCurve::of(pair, Roll::Included);
                let dr = RadiusDifference {
                    y_m: curve.y_m,
                    dr_m: curve.dr_m,
                };
                dr.equivalent_conicity(amp)
                    .ok_or(EquilibriumError::Invalid {
                        what: "equivalent conicity at the amplitude [m] (Δr does not restore)",
                        value: amp,
                    })?
            }
        };
        let lateral = |y: f64| -> Result<f64, EquilibriumError> {
            let c = pair.loaded_contact(y, 0.0, wheel_load_n, speed)?;
            Ok(c.patches
                .iter()
                .flatten()
                .map(|p| p.normal_force_n * p.point.normal.y)
                .sum())
        };
        let k_g = (lateral(-amp)? - lateral(amp)?) / (2.0 * amp);
        Ok(Self {
            conicity,
            contact_half_distance_m: e,
            rolling_radius_m: r0,
            f11_n: f11,
            f22_n: f22,
            gravitational_stiffness_n_per_m: k_g,
            wheel_load_n,
            contact_angle_rad: angle,
            semi_axes_m: axes,
        })
    }

    /// The wheelset's wheel–rail terms at speed `speed_m_s`, coordinates (lateral y, yaw ψ):
    /// (stiffness, damping) as row-major 2 × 2 matrices (see the module doc).
    pub fn terms(&self, speed_m_s: f64) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
        let (e, v) = (self.contact_half_distance_m, speed_m_s);
        let k = [
            [self.gravitational_stiffness_n_per_m, -2.0 * self.f22_n],
            [
                2.0 * self.f11_n * e * self.conicity / self.rolling_radius_m,
                0.0,
            ],
        ];
        let c = [
            [2.0 * self.f22_n / v, 0.0],
            [0.0, 2.0 * self.f11_n * e * e / v],
        ];
        (k, c)
    }

    /// Checks that every value is finite and physical; names the first that is not.
    pub fn check(&self) -> Result<(), (&'static str, f64)> {
        for (what, v, ok) in [
            ("conicity", self.conicity, self.conicity >= 0.0),
            (
                "contact half-distance [m]",
                self.contact_half_distance_m,
                self.contact_half_distance_m > 0.0,
            ),
            (
                "rolling radius [m]",
                self.rolling_radius_m,
                self.rolling_radius_m > 0.0,
            ),
            ("f11 [N]", self.f11_n, self.f11_n >= 0.0),
            ("f22 [N]", self.f22_n, self.f22_n >= 0.0),
            (
                "gravitational stiffness [N/m]",
                self.gravitational_stiffness_n_per_m,
                true,
            ),
        ] {
            if !(v.is_finite() && ok) {
                return Err((what, v));
            }
        }
        Ok(())
    }
}

/// Centred running at a speed: what [`super::LinearModelOptions::running`] takes.
#[derive(Clone, Debug, PartialEq)]
pub struct Running {
    /// Forward speed `V` [m/s] (> 0).
    pub speed_m_s: f64,
    /// The linearised contact of each wheelset, in the order of
    /// [`crate::vehicle::VehicleModel::wheelsets`]; a single entry serves them all.
    pub wheelsets: Vec<WheelRailLinearisation>,
}

impl Running {
    /// The linearisation of wheelset `w`.
    pub fn of(&self, w: usize) -> Option<&WheelRailLinearisation> {
        match self.wheelsets.len() {
            1 => self.wheelsets.first(),
            _ => self.wheelsets.get(w),
        }
    }
}

/// Klingel's kinematic hunting frequency of a free wheelset `V √(λ / (e r₀)) / 2π` \[Hz\].
pub fn klingel_frequency_hz(speed_m_s: f64, lin: &WheelRailLinearisation) -> f64 {
    speed_m_s * (lin.conicity / (lin.contact_half_distance_m * lin.rolling_radius_m)).sqrt()
        / (2.0 * std::f64::consts::PI)
}

/// Why a vehicle's contact could not be linearised.
#[derive(Debug, thiserror::Error)]
pub enum LineariseError {
    /// A wheelset's wheel profile does not load.
    #[error("vehicle `{vehicle}`, wheelset `{wheelset}`: {source}")]
    Profile {
        /// Vehicle name.
        vehicle: String,
        /// Wheelset body name.
        wheelset: String,
        /// The profile error.
        source: Box<crate::profile::ProfileError>,
    },
    /// The centred contact, the conicity or the gravitational stiffness failed.
    #[error("vehicle `{vehicle}`, wheelset `{wheelset}`: linearising the contact: {source}")]
    Contact {
        /// Vehicle name.
        vehicle: String,
        /// Wheelset body name.
        wheelset: String,
        /// The contact error.
        source: EquilibriumError,
    },
    /// The static solve (for the wheel loads) failed.
    #[error(transparent)]
    Model(#[from] super::LinearModelError),
}

/// Linearises the contact of every wheelset of `vehicle` on `rail` (as laid, inclined) at
/// `gauge_m` with `model`: each wheelset's wheel profile and nominal radius from the vehicle,
/// its static wheel load (mean of its two wheels) from the linear model's static solve.
pub fn linearise_vehicle(
    vehicle: &crate::vehicle::VehicleModel,
    rail: &crate::profile::RailProfile,
    gauge_m: f64,
    model: &crate::contact::ContactModel,
    options: &LinearisationOptions,
) -> Result<Vec<WheelRailLinearisation>, LineariseError> {
    let statics = super::LinearModel::new(vehicle, &Default::default())?;
    let mut out: Vec<WheelRailLinearisation> = Vec::new();
    // wheelsets of the same geometry share their equivalent conicity (rigid contact: it does
    // not depend on the load; it is the costly part, a second a wheelset), and with the same
    // load the whole linearisation
    let mut seen: Vec<(WheelsetKey, WheelRailLinearisation)> = Vec::new();
    for (ws, (l, r)) in vehicle.wheelsets.iter().zip(&statics.static_wheel_loads_n) {
        let key = WheelsetKey::of(ws);
        let load = 0.5 * (l + r);
        if let Some((_, lin)) = seen
            .iter()
            .find(|(k, lin)| *k == key && lin.wheel_load_n == load)
        {
            out.push(lin.clone());
            continue;
        }
        let known = seen
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, lin)| lin.conicity);
        let options = LinearisationOptions {
            conicity: options.conicity.or(known),
            ..*options
        };
        let name = &vehicle.bodies[ws.body].name;
        let context = |source| LineariseError::Contact {
            vehicle: vehicle.name.clone(),
            wheelset: name.clone(),
            source,
        };
        let loaded = match vehicle.wheel_profiles.get(&ws.wheel_profile) {
            Some(p) => p.clone(),
            None => std::sync::Arc::new(
                crate::profile::WheelProfile::load(&ws.wheel_profile).map_err(|source| {
                    LineariseError::Profile {
                        vehicle: vehicle.name.clone(),
                        wheelset: name.clone(),
                        source: Box::new(source),
                    }
                })?,
            ),
        };
        let pair = WheelsetOnRails::new(
            &loaded,
            ws.nominal_rolling_radius_m,
            ws.flange_back_distance_m,
            rail,
            gauge_m,
            model.clone(),
        )
        .map_err(context)?;
        let lin = WheelRailLinearisation::from_pair(&pair, load, &options).map_err(context)?;
        seen.push((key, lin.clone()));
        out.push(lin);
    }
    Ok(out)
}

/// What a wheelset's contact geometry depends on: its profile, nominal radius, flange-back
/// distance and tread datum (bit for bit).
#[derive(Clone, Debug, PartialEq)]
struct WheelsetKey(String, [u64; 3]);

impl WheelsetKey {
    fn of(ws: &crate::vehicle::WheelsetModel) -> Self {
        Self(
            ws.wheel_profile.clone(),
            [
                ws.nominal_rolling_radius_m.to_bits(),
                ws.flange_back_distance_m.to_bits(),
                ws.tread_datum_from_flange_back_m.to_bits(),
            ],
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactMaterial;
    use crate::contact::ContactModel;

    #[test]
    fn a_cone_on_its_tread_linearises_to_its_own_angle_and_hertz_ellipse() {
        let wheel = crate::profile::WheelProfile::load("CONE1:20").expect("built in");
        let rail = crate::profile::RailProfile::e60e1().inclined_by((1.0f64 / 20.0).atan());
        let pair = WheelsetOnRails::new(
            &wheel,
            0.46,
            1.360,
            &rail,
            crate::STANDARD_GAUGE_M,
            ContactModel::new(ContactMaterial::default()),
        )
        .expect("pair");
        let lin = WheelRailLinearisation::from_pair(&pair, 50e3, &Default::default())
            .expect("linearises");
        // 1:20, plus what the wheelset's roll on the rounded rail heads adds (5 %)
        assert!((lin.conicity / 0.05 - 1.0).abs() < 0.06, "{lin:?}");
        let given = LinearisationOptions {
            conicity: Some(0.05),
            ..Default::default()
        };
        let fixed = WheelRailLinearisation::from_pair(&pair, 50e3, &given).expect("given");
        assert_eq!(fixed.conicity, 0.05);
        // a cone's contact stays on its straight generator: e near the tread datum's 0.75 m
        assert!((lin.contact_half_distance_m - 0.75).abs() < 0.01, "{lin:?}");
        assert!((lin.rolling_radius_m - 0.46).abs() < 2e-3, "{lin:?}");
        // f11 = G a b c11 with the table's own coefficients
        let (a, b) = lin.semi_axes_m;
        let c = kalker::coefficients(a / b, 0.28);
        let g = ContactMaterial::default().shear_pa();
        assert!((lin.f11_n / (g * a * b * c.c11) - 1.0).abs() < 1e-9);
        assert!(lin.f11_n > 5e6 && lin.f22_n > 5e6, "{lin:?}");
        assert!(lin.check().is_ok());
    }
}
