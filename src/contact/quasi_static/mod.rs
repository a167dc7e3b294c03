//! A single wheelset standing or rolling steadily on a pair of rigid rails (no time loop):
//!
//! * [`rigid`]: rigid (zero-gap) contact, the rolling-radius difference;
//! * [`loaded`]: force-controlled contact for a given load per wheel;
//! * [`conicity`]: EN 15302 equivalent conicity from the rolling-radius difference;
//! * [`climb`]: flange climb under a slowly growing lateral force (Nadal's limit).

pub mod climb;
pub mod conicity;
pub mod loaded;
pub mod rigid;

pub use climb::{Climb, ClimbCase, ClimbState};
pub use conicity::{ConicityCurve, RadiusDifference, Roll};

use rapier3d_f64::math::Vector;

use super::geometry::{self, ContactPoint, PlacedRail, SearchOptions, Side, Wheel, WheelsetPose};
use super::{ContactModel, Patch, WheelsetMotion};
use crate::profile::{RailProfile, WheelProfile};

/// Errors of the single-wheelset problems.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EquilibriumError {
    /// A rail profile does not reach the gauge point.
    #[error("rail profile `{0}` does not reach 14 mm below its top: no gauge point")]
    NoGaugePoint(String),
    /// The wheel does not reach the rail at this shift.
    #[error("no contact between the {side:?} wheel and rail at lateral shift {shift_m} m")]
    NoContact {
        /// Side.
        side: Side,
        /// Lateral shift \[m\].
        shift_m: f64,
    },
    /// The wheel has climbed over its rail: its flange tip lies beyond the rail's crown, and
    /// no equilibrium exists at this shift (the wheel would fall to the field side).
    #[error(
        "the {} wheel has climbed over its rail at lateral shift {shift_m} m: its flange tip \
         is {beyond_m} m beyond the rail's crown, so no equilibrium exists at this shift",
        side.name()
    )]
    Climbed {
        /// The wheel that climbed.
        side: Side,
        /// Lateral shift \[m\].
        shift_m: f64,
        /// How far the flange tip lies beyond the crown, towards the field side \[m\].
        beyond_m: f64,
    },
    /// Newton's method did not converge.
    #[error(
        "the contact equilibrium did not converge at lateral shift {} m (residual: the two \
         wheels' loads differ by {:.3} of the load, against 1e-3)",
        crate::limits::show(*shift_m),
        residual
    )]
    NoConvergence {
        /// Lateral shift \[m\].
        shift_m: f64,
        /// Last residual: the difference of the two wheels' loads over the load [–].
        residual: f64,
    },
    /// An input is out of range.
    #[error("invalid {what}: {value}")]
    Invalid {
        /// What.
        what: &'static str,
        /// Value.
        value: f64,
    },
}

/// A wheelset with its two wheels on two rails.
#[derive(Clone, Debug)]
pub struct WheelsetOnRails {
    /// Wheel profiles, left and right.
    pub wheels: [WheelProfile; 2],
    /// Wheel radii at the tread datums, left and right \[m\].
    pub radii_m: [f64; 2],
    /// Lateral distance of each tread datum from the wheelset centre \[m\].
    pub datum_m: f64,
    /// Rail profiles as laid (inclined), left and right.
    pub rails: [RailProfile; 2],
    /// Lateral distance of each rail's profile origin from the centre line \[m\].
    pub rail_origin_m: [f64; 2],
    /// The contact model.
    pub model: ContactModel,
    /// The wheelset's rotation rate about its axle \[rad/s\], positive rolling forward, for
    /// the patches at a forward speed ([`WheelsetOnRails::patches`]); None (the default):
    /// free rolling at the nominal radius, speed / radius. Traction, braking and the rig
    /// tests of the benchmarks are a rate other than free rolling.
    pub pitch_velocity_rad_s: Option<f64>,
}

/// Rigid contact at one lateral shift.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidContact {
    /// Axle centre height \[m\].
    pub z_m: f64,
    /// Roll angle \[rad\].
    pub roll_rad: f64,
    /// Deepest contact point of each wheel (left, right).
    pub points: [ContactPoint; 2],
}

/// Loaded contact at one lateral shift.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedContact {
    /// Axle centre height \[m\].
    pub z_m: f64,
    /// Roll angle \[rad\].
    pub roll_rad: f64,
    /// Patches of each wheel (left, right).
    pub patches: [Vec<Patch>; 2],
}

impl WheelsetOnRails {
    /// The standard pair: S1002 wheels of radius `radius_m` at the tread datum, flange-back
    /// distance 1.360 m, on 60E1 rails inclined 1:40 at standard gauge (1.435 m).
    pub fn standard(radius_m: f64, model: ContactModel) -> Result<Self, EquilibriumError> {
        Self::new(
            &WheelProfile::s1002(),
            radius_m,
            1.360,
            &RailProfile::e60e1().inclined_by((1.0f64 / 40.0).atan()),
            crate::STANDARD_GAUGE_M,
            model,
        )
    }

    /// Builds the pair: rails placed with their gauge points (14 mm below the top) at
    /// `gauge_m`; tread datums at `flange_back_m / 2 + 0.070`.
    pub fn new(
        wheel: &WheelProfile,
        radius_m: f64,
        flange_back_m: f64,
        rail: &RailProfile,
        gauge_m: f64,
        model: ContactModel,
    ) -> Result<Self, EquilibriumError> {
        Self::asymmetric(
            [wheel.clone(), wheel.clone()],
            [radius_m; 2],
            flange_back_m,
            [rail.clone(), rail.clone()],
            gauge_m,
            model,
        )
    }

    /// Builds a pair with different wheels or rails on the two sides (left first).
    pub fn asymmetric(
        wheels: [WheelProfile; 2],
        radii_m: [f64; 2],
        flange_back_m: f64,
        rails: [RailProfile; 2],
        gauge_m: f64,
        model: ContactModel,
    ) -> Result<Self, EquilibriumError> {
        for (what, v) in [
            ("wheel radius [m]", radii_m[0]),
            ("wheel radius [m]", radii_m[1]),
            ("flange-back distance [m]", flange_back_m),
            ("gauge [m]", gauge_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(EquilibriumError::Invalid { what, value: v });
            }
        }
        let mut origin = [0.0; 2];
        for (k, r) in rails.iter().enumerate() {
            let g = r
                .gauge_point()
                .ok_or_else(|| EquilibriumError::NoGaugePoint(r.name.clone()))?;
            origin[k] = 0.5 * gauge_m - g;
        }
        Ok(Self {
            wheels,
            radii_m,
            datum_m: 0.5 * flange_back_m + 0.070,
            rails,
            rail_origin_m: origin,
            model,
            pitch_velocity_rad_s: None,
        })
    }

    /// The same pair with the wheelset turning at `rad_s` about its axle (see
    /// [`WheelsetOnRails::pitch_velocity_rad_s`]; None: free rolling).
    pub fn with_pitch_velocity(mut self, rad_s: Option<f64>) -> Self {
        self.pitch_velocity_rad_s = rad_s;
        self
    }

    /// The wheel of one side.
    pub fn wheel(&self, side: Side) -> Wheel<'_> {
        let k = usize::from(side == Side::Right);
        Wheel {
            profile: &self.wheels[k],
            side,
            datum_m: self.datum_m,
            radius_m: self.radii_m[k],
        }
    }

    /// The rail of one side, placed.
    pub fn rail(&self, side: Side) -> PlacedRail<'_> {
        let k = usize::from(side == Side::Right);
        PlacedRail {
            profile: &self.rails[k],
            side,
            origin_m: self.rail_origin_m[k],
            height_m: 0.0,
            blend: None,
        }
    }

    /// The wheel, if any, that has climbed over its rail at lateral shift `y_m` \[m\] and how
    /// far its flange tip (the flange's highest point) lies beyond the rail's crown (its
    /// highest point), towards the field side \[m\]. A wheel whose flange tip has passed the
    /// crown has nothing left to hold it: the vertical load pushes it off.
    pub fn climbed(&self, y_m: f64) -> Option<(Side, f64)> {
        Side::BOTH.into_iter().find_map(|side| {
            let (wheel, rail) = (self.wheel(side), self.rail(side));
            let sg = side.sign();
            let tip = wheel.profile.flange_tip()?;
            let tip_y = y_m + sg * (wheel.datum_m + tip.0);
            let crown_y = rail.y_track(rail.profile.curve.highest().0);
            let beyond = sg * (tip_y - crown_y);
            (beyond > 0.0).then_some((side, beyond))
        })
    }

    /// Contact points of both wheels for a pose.
    pub fn points(&self, pose: &WheelsetPose, opts: &SearchOptions) -> [geometry::Points; 2] {
        Side::BOTH.map(|s| geometry::contact_points(&self.wheel(s), &self.rail(s), pose, opts))
    }

    /// Patches of both wheels for a pose and forward speed, the wheelset turning at
    /// [`WheelsetOnRails::pitch_velocity_rad_s`] (free rolling at the nominal radius when
    /// not given).
    pub fn patches(&self, pose: &WheelsetPose, speed_m_s: f64) -> [Vec<Patch>; 2] {
        let r0 = 0.5 * (self.radii_m[0] + self.radii_m[1]);
        let omega = self.pitch_velocity_rad_s.unwrap_or(speed_m_s / r0);
        let motion = WheelsetMotion {
            velocity_m_s: Vector::new(speed_m_s, 0.0, 0.0),
            angular_velocity_rad_s: pose.axle * omega,
        };
        self.patches_moving(pose, &motion, speed_m_s)
    }

    /// Patches of both wheels for a pose and a motion of the wheelset (`speed_m_s` the rolling
    /// speed the creepages are referred to).
    pub fn patches_moving(
        &self,
        pose: &WheelsetPose,
        motion: &WheelsetMotion,
        speed_m_s: f64,
    ) -> [Vec<Patch>; 2] {
        let mut k = 0;
        self.points(pose, self.model.search()).map(|pts| {
            let side = Side::BOTH[k];
            k += 1;
            pts.iter()
                .map(|p| {
                    // a conformal point takes the half-space law when the model asks for it
                    let law = match self.model.conformal() {
                        Some(c) if self.model.is_conformal(p) => {
                            crate::contact::normal::half_space::half_space_law(
                                &self.wheel(side),
                                &self.rail(side),
                                pose,
                                p,
                                self.model.e_star_pa(),
                                c.element_m,
                                c.reference_m,
                            )
                        }
                        _ => None,
                    };
                    let rail = super::RailMotion {
                        hertz: law,
                        ..Default::default()
                    };
                    self.model
                        .patch_on_moving_rail(p, pose.centre_m, motion, speed_m_s, &rail)
                })
                .collect()
        })
    }
}
