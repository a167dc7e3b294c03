//! Contact geometry: where a wheel of a wheelset touches a rail, for any wheelset pose.
//!
//! The wheel is the surface of revolution of its profile about the axle; the rail is its
//! profile extruded along the track (locally straight). Everything is computed in the local
//! track frame (x along the track, y left, z up) at the wheelset's station, so no world
//! coordinate differences enter the millimetre-scale gaps.
//!
//! **Search.** For each slice of the wheel at profile coordinate `s` (a circle of radius
//! `r₀ + F(s)` around the axle point at `σ(D + s)`, σ = +1 left, −1 right, D the lateral distance
//! of the tread datum from the wheelset centre), the candidate point is the one lowest in the
//! direction of the rail's normal below it (fixed-point iterations from the lowest point in the
//! vertical; a yawed axle puts it ahead of or behind the axle: the longitudinal shift of the
//! contact point), and the gap `g(s)` is the vertical distance from it to the rail. The minimum
//! of `g` over `s` is where the wheel and rail tangents are parallel: the contact point; the
//! normal penetration there is `−g cos γ` (γ the contact angle). `g` is scanned over `s` (step
//! [`SearchOptions::scan_step_m`]), every low local minimum is refined by Brent's method, and
//! each refined minimum with `g < 0` is a contact patch.
//!
//! **Two patches or one.** Every penetrating local minimum of `g` is a patch with its own
//! normal, curvatures and force. When the gap between two of them rises above zero their
//! interpenetration zones are disjoint (tread and flange contact) and each counts its full
//! depth. When it does not (one connected zone, e.g. flange root and flange flank of a worn or
//! conformal pair), each minimum keeps its depth below the saddle between them and the two share
//! the common depth in proportion: a minimum born at the saddle starts at zero force, and the
//! forces stay continuous when the deeper of the two changes and when the zones separate.
//!
//! With [`PatchModel::Zones`] the refined minima instead seed one patch per
//!
//! * [`placed`]: a wheel on its axle and a rail placed in the track ([`Wheel`], [`PlacedRail`]).
//! * [`slice`](mod@slice): one slice of the wheel over the rail (its candidate point and gap).
//! * [`search`]: the point search (scan, refinement, minima sharing a zone).
//! * [`zone`]: one equivalent patch per interpenetration zone.
//! * [`tracker`]: the search carried from one time step to the next.

pub mod placed;
pub mod search;
pub mod slice;
pub mod tracker;
pub mod zone;

use rapier3d_f64::math::Vector;
use smallvec::SmallVec;

pub use placed::{PlacedRail, RailKind, Wheel};
pub use search::{contact_points, min_gap};
pub use slice::section;
pub use tracker::{ContactTracker, TRACK_STILL};

/// Contact points of one wheel on one rail (at most [`MAX_PATCHES`], inline storage).
pub type Points = SmallVec<[ContactPoint; MAX_PATCHES]>;

/// Which side of the track.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// y > 0.
    Left,
    /// y < 0.
    Right,
}

impl Side {
    /// +1 for left, −1 for right.
    #[inline]
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
    /// `left` or `right`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
    /// Both sides, left first.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];
}

/// Pose of a wheelset in the local track frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelsetPose {
    /// Axle centre \[m\].
    pub centre_m: Vector,
    /// Unit vector along the axle, towards the left wheel.
    pub axle: Vector,
}

impl WheelsetPose {
    /// Pose from a lateral shift, height, roll and yaw [m, m, rad, rad] (yaw about z, then roll
    /// about the yawed x axis).
    pub fn from_shift(y_m: f64, z_m: f64, roll_rad: f64, yaw_rad: f64) -> Self {
        let axle = Vector::new(
            -yaw_rad.sin() * roll_rad.cos(),
            yaw_rad.cos() * roll_rad.cos(),
            roll_rad.sin(),
        );
        WheelsetPose {
            centre_m: Vector::new(0.0, y_m, z_m),
            axle,
        }
    }
}

/// Search settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SearchOptions {
    /// Step of the coarse scan over the wheel profile \[m\].
    pub scan_step_m: f64,
    /// Minima with a gap above this are ignored \[m\].
    pub max_gap_m: f64,
    /// Only the part of the rail head down to this depth below its top is searched \[m\].
    pub max_depth_m: f64,
    /// [`ContactTracker`]: full scan at least every this many evaluations.
    pub rescan_every: u32,
    /// [`ContactTracker`]: full scan when the wheel's tread datum has moved laterally, or
    /// vertically relative to the axle centre (roll), by more than this since the last scan \[m\].
    pub rescan_shift_m: f64,
    /// Minima this far above `max_gap_m` are still kept as candidates by a scan \[m\].
    pub candidate_margin_m: f64,
    /// What a patch is: one Hertz point per minimum of the gap ([`PatchModel::Points`], the
    /// default: the classic search of the benchmarks and the quasi-static tools) or one
    /// equivalent ellipse per interpenetration zone ([`PatchModel::Zones`], see [`zone`]: the
    /// default of the time simulation, [`crate::sim::RailSystem`]). Zones only in contact
    /// searches (`max_gap_m` ≤ 0).
    pub patches: PatchModel,
    /// [`ContactTracker`] with zone patches: the zones' quadrature nodes are carried over a
    /// drift of the wheel across the rail up to this (their gaps taken again over the rail to
    /// second order; [`zone::ZONE_DRIFT_M`] is a bound that works) before the zones are searched
    /// again \[m\]; 0 (the default) searches them again on every lateral move. Carried nodes
    /// integrate with the last search's quadrature, a new search with its own: the force steps
    /// by up to 6e-5 of itself at each new search after 5 µm, at times that depend on the time
    /// step, which costs the time loop its second order (about 12 % faster, not worth it).
    pub zone_drift_m: f64,
}

/// What one contact patch of the search stands for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PatchModel {
    /// One Hertz point per penetrating local minimum of the gap.
    #[default]
    Points,
    /// One equivalent ellipse per interpenetration zone (continuous where a minimum jumps, as
    /// on a switch blade's gauge corner).
    Zones,
}

impl SearchOptions {
    /// The default settings with one patch per interpenetration zone.
    pub fn zones() -> Self {
        Self {
            patches: PatchModel::Zones,
            ..Self::default()
        }
    }
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self {
            scan_step_m: 2e-3,
            max_gap_m: 0.0,
            max_depth_m: crate::profile::DEFAULT_SEARCH_DEPTH_M,
            rescan_every: 50,
            rescan_shift_m: 2e-4,
            candidate_margin_m: 1e-3,
            patches: PatchModel::Points,
            zone_drift_m: 0.0,
        }
    }
}

/// One contact point of a wheel on a rail (geometry only).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactPoint {
    /// Point on the rail surface, local track frame \[m\].
    pub rail_point_m: Vector,
    /// The wheel's point, local track frame \[m\].
    pub wheel_point_m: Vector,
    /// Unit normal, from the rail into the wheel.
    pub normal: Vector,
    /// Normal gap \[m\]: negative when the bodies interpenetrate.
    pub gap_m: f64,
    /// Position on the wheel profile from the tread datum \[m\].
    pub s_wheel_m: f64,
    /// Position in the rail profile's coordinates \[m\].
    pub y_rail_m: f64,
    /// Lateral position in the track frame \[m\].
    pub y_track_m: f64,
    /// Longitudinal position in the local track frame, from the wheelset's station \[m\]
    /// (positive ahead): 0 for a square axle; a yawed wheel's flange contact leads or trails
    /// its axle by r ψ tan γ (15–20 mm at 20 mrad).
    pub x_track_m: f64,
    /// Contact angle \[rad\]: the normal's tilt from vertical, positive towards the track centre
    /// (flange contact has a large positive angle).
    pub contact_angle_rad: f64,
    /// Rolling radius: distance of the contact point from the axle \[m\].
    pub rolling_radius_m: f64,
    /// Relative curvature in the rolling direction `A` [1/m].
    pub a_curv: f64,
    /// Relative curvature in the lateral direction `B` [1/m].
    pub b_curv: f64,
    /// How much of a common approach of wheel and rail deepens this point: 1, but less for a
    /// part of an interpenetration zone shared among several minima, which takes only its
    /// share of the band below the saddle (see [`zone`]). The flexible rails' implicit
    /// approaches scale the rail's give at the point by it.
    pub approach_gain: f64,
    /// The share of the point's forces its patch carries: 1, but less for a zone with several
    /// minima, whose parts and the zone taken as one blend by their prominence (see
    /// [`zone`]'s `blend`): every force of the patch (normal and creep) is scaled by it.
    pub weight: f64,
}

/// Up to this many patches per wheel and rail.
pub const MAX_PATCHES: usize = 4;
