//! Half-space laws for conformal contact points in the time loop.

use super::half_space::half_space_law;
use super::HertzContact;
use crate::contact::geometry::{ContactPoint, PlacedRail, RailKind, Wheel, WheelsetPose};

/// Half-space normal contact for conformal points in the time loop: a point whose lateral
/// relative curvature B is below `flatness` times its rolling one A (a contact band flat
/// across, as in a flange root against a gauge corner, where one Hertz ellipse would be metres
/// wide and far too stiff) takes its approach–load law from the boundary-element solution
/// ([`super::half_space::half_space_law`]) on `element_m` elements at the approach `reference_m`,
/// scaled as δ^{3/2}; the laws are cached by the point's profile coordinates (0.25 mm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConformalContact {
    /// B/A below which a point is conformal (default 0.5).
    pub flatness: f64,
    /// Element size \[m\] (default 4e-4).
    pub element_m: f64,
    /// Approach at which the law is solved \[m\] (default 1e-4).
    pub reference_m: f64,
}

impl ConformalContact {
    /// Whether a point is conformal: its lateral relative curvature below `flatness` times its
    /// rolling one.
    pub fn is_conformal(&self, p: &ContactPoint) -> bool {
        p.b_curv < self.flatness * p.a_curv
    }
}

impl Default for ConformalContact {
    fn default() -> Self {
        Self {
            flatness: 0.5,
            element_m: 4e-4,
            reference_m: 1e-4,
        }
    }
}

/// Key of a cached half-space law: side index, the rail (stock or blade), wheel and rail profile coordinates
/// in 0.25 mm steps, and the blade's blend weight in 1/16.
type ConformalKey = (usize, RailKind, i64, i64, i64);

/// The half-space laws of the conformal points one wheelset has met (see [`ConformalContact`]),
/// cached by side, rail and profile coordinates in 0.25 mm; at most [`ConformalLaws::CAPACITY`]
/// kept (the oldest dropped first).
#[derive(Clone, Debug, Default)]
pub struct ConformalLaws {
    laws: Vec<(ConformalKey, HertzContact)>,
}

impl ConformalLaws {
    /// Largest number of cached laws.
    pub const CAPACITY: usize = 512;

    /// Number of cached laws.
    pub fn len(&self) -> usize {
        self.laws.len()
    }

    /// Whether no law is cached.
    pub fn is_empty(&self) -> bool {
        self.laws.is_empty()
    }

    /// The half-space law of point `p` of the wheel on `rail` (side index `k`, on the stock rail or
    /// a switch blade; contact modulus `e_star_pa`), from the cache or solved and cached; `None`
    /// for a point that is not conformal under `c` (or whose solve fails): Hertz applies.
    #[allow(clippy::too_many_arguments)]
    pub fn law(
        &mut self,
        c: &ConformalContact,
        e_star_pa: f64,
        k: usize,
        rail_kind: RailKind,
        wheel: &Wheel,
        rail: &PlacedRail,
        pose: &WheelsetPose,
        p: &ContactPoint,
    ) -> Option<HertzContact> {
        if !c.is_conformal(p) {
            return None;
        }
        let q = |v: f64| (v / 2.5e-4).round() as i64;
        let blend = rail.blend.map_or(0, |b| (b.1 * 16.0).round() as i64);
        let key = (k, rail_kind, q(p.s_wheel_m), q(p.y_rail_m), blend);
        if let Some((_, law)) = self.laws.iter().find(|(kk, _)| *kk == key) {
            return Some(*law);
        }
        let law = half_space_law(wheel, rail, pose, p, e_star_pa, c.element_m, c.reference_m)?;
        if self.laws.len() >= Self::CAPACITY {
            self.laws.remove(0);
        }
        self.laws.push((key, law));
        Some(law)
    }
}
