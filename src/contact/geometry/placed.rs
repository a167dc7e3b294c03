//! A wheel on its axle and a rail placed in the track: the two bodies the search works on.

use crate::profile::{CurvePoint, RailProfile, WheelProfile};

use super::Side;

/// A wheel: its profile and where it sits on the axle.
#[derive(Clone, Debug)]
pub struct Wheel<'a> {
    /// Profile F(s).
    pub profile: &'a WheelProfile,
    /// Side of the wheelset.
    pub side: Side,
    /// Lateral distance from the wheelset centre to the tread datum \[m\] (0.750).
    pub datum_m: f64,
    /// Radius at the tread datum \[m\].
    pub radius_m: f64,
}

/// A rail placed in the track cross-section.
#[derive(Clone, Debug)]
pub struct PlacedRail<'a> {
    /// The profile as it lies in the track (already inclined), z(y) with y towards the field.
    pub profile: &'a RailProfile,
    /// Side of the track.
    pub side: Side,
    /// Lateral distance of the profile origin from the track centre line \[m\] (positive).
    pub origin_m: f64,
    /// Height of the profile origin \[m\] (0 for the rigid track; rail deflection otherwise).
    pub height_m: f64,
    /// A second profile in the same coordinates and the weight t of it: the surface is
    /// (1 − t) `profile` + t `blend` (profiles between two sections of a switch blade).
    pub blend: Option<(&'a RailProfile, f64)>,
}

impl PlacedRail<'_> {
    /// Places a rail so that its gauge point (14 mm below the top) is at half the gauge.
    pub fn at_gauge(profile: &RailProfile, side: Side, gauge_m: f64) -> Option<PlacedRail<'_>> {
        let g = profile.gauge_point()?;
        Some(PlacedRail {
            profile,
            side,
            origin_m: 0.5 * gauge_m - g,
            height_m: 0.0,
            blend: None,
        })
    }

    /// Height and slope of the (possibly blended) profile at rail coordinate `y` (without the
    /// placement's height).
    #[inline]
    pub fn z_dz(&self, y: f64) -> (f64, f64) {
        let (z, dz) = self.profile.curve.z_dz(y);
        match self.blend {
            None => (z, dz),
            Some((other, t)) => {
                let (z2, dz2) = other.curve.z_dz(y);
                (z + t * (z2 - z), dz + t * (dz2 - dz))
            }
        }
    }

    /// Height, slope and second derivative of the (possibly blended) profile at `y`.
    #[inline]
    pub fn eval(&self, y: f64) -> CurvePoint {
        let p = self.profile.curve.eval(y);
        match self.blend {
            None => p,
            Some((other, t)) => {
                let q = other.curve.eval(y);
                CurvePoint {
                    z: p.z + t * (q.z - p.z),
                    dz: p.dz + t * (q.dz - p.dz),
                    ddz: p.ddz + t * (q.ddz - p.ddz),
                }
            }
        }
    }

    /// The lateral range of the surface above `depth_m` below its top (both profiles').
    pub fn search_range(&self, depth_m: f64) -> (f64, f64) {
        let (a, b) = self.profile.search_range(depth_m);
        match self.blend {
            None => (a, b),
            Some((other, _)) => {
                let (c, d) = other.search_range(depth_m);
                (a.min(c), b.max(d))
            }
        }
    }

    /// Identifies the surface's shape for the contact tracker: the profile, and the blend weight
    /// in steps of 1/16 (a blade's section changing along the track asks for a new scan).
    pub(crate) fn shape_key(&self) -> (usize, i64) {
        let t = self.blend.map_or(0.0, |b| b.1);
        (
            self.profile as *const RailProfile as usize,
            (t * 16.0).floor() as i64,
        )
    }

    /// Rail profile coordinate of a track lateral position.
    #[inline]
    pub fn y_rail(&self, y_track: f64) -> f64 {
        self.side.sign() * y_track - self.origin_m
    }

    /// Track lateral position of a rail profile coordinate.
    #[inline]
    pub fn y_track(&self, y_rail: f64) -> f64 {
        self.side.sign() * (y_rail + self.origin_m)
    }
}

/// Which rail a patch is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RailKind {
    /// The running (stock) rail.
    Stock,
    /// A turnout's switch blade.
    Blade,
}

impl RailKind {
    /// `stock` or `blade`.
    pub fn name(self) -> &'static str {
        match self {
            RailKind::Stock => "stock",
            RailKind::Blade => "blade",
        }
    }
}
