//! A zone with several minima, continuous in its topology: its parts where each stands clear
//! of the saddles, the whole zone taken as one patch where a part barely rises above a saddle,
//! and a blend of the two in between.
//!
//! The split of [`super::split`] is continuous in the interpenetration (a minimum born at a
//! saddle starts with nothing), but each part then takes Hertz's force, ellipse and creep
//! forces of its own depth, curvatures and normal, and their sum is not the whole zone's: a
//! zone that grew a second minimum (a flat stretch of the gap turning wavy, two minima 0.07 mm
//! apart on S1002 against 60E1) lost 3 % of its normal force at once when the tracker found
//! it, and one that lost it again jumped 185 N in its lateral force — jumps in time, which make
//! any time step first order (and the tracker finds and merges such minima a few evaluations
//! late, by an amount that depends on the step). Here the zone yields its parts with weight β
//! and the whole zone as one patch (its area, depth, centroid and mean normal: exactly the
//! single patch it had before the minimum was born) with weight 1 − β, every force of a patch
//! scaled by its weight ([`ContactPoint::weight`]):
//!
//! ```text
//! β = 3t² − 2t³,   t = (r − ½) / ½ clamped to [0, 1],   r = min over the parts of p_k / e_k
//! ```
//!
//! with `p_k` a part's prominence (its minimum's interpenetration above the higher of its
//! saddles) and `e_k` its minimum's interpenetration: up to r = ½ (a saddle deeper than half the
//! shallower minimum's interpenetration, a flat gap's ripple) the zone is the one patch it was
//! before the minimum was born — so a minimum the tracker finds late or merges early changes
//! nothing —; when the saddle reaches zero and the zone splits (r = 1) its parts are the two
//! zones it becomes; in between every force (normal and tangential) moves continuously.

use smallvec::SmallVec;

use super::split::Zone;
use super::ContactPoint;
use crate::contact::geometry::MAX_PATCHES;
use rapier3d_f64::math::Vector;

/// The integrals of a whole zone.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Whole {
    /// Interpenetration area \[m²\].
    pub(super) area: f64,
    /// Its first moment along the wheel profile \[m³\].
    pub(super) moment: f64,
    /// The interpenetration-weighted sum of normals.
    pub(super) normal: Vector,
    /// The largest normal interpenetration \[m\].
    pub(super) depth: f64,
}

impl Whole {
    /// Adds a node (vertical interpenetration `e` \[m\], weight `dy` \[m\], place `s` \[m\],
    /// normal, cosine to the normal interpenetration; 0: adds area only).
    pub(super) fn add(&mut self, e: f64, dy: f64, s: f64, normal: Vector, cos: f64) {
        self.area += e * dy;
        self.moment += e * dy * s;
        self.normal += normal * (e * dy);
        self.deepen(e * cos);
    }

    /// The depth at least `d` \[m\].
    pub(super) fn deepen(&mut self, d: f64) {
        self.depth = self.depth.max(d);
    }
}

/// Part k's prominence over its interpenetration, `p_k / e_k` in [0, 1] (1 for a zone of one
/// minimum), the zone's levels raised by `shift` \[m\].
pub(super) fn prominence(zone: &Zone, shift: f64, k: usize) -> f64 {
    let n = zone.minima.len();
    if n < 2 {
        return 1.0;
    }
    let e = zone.minima[k].1 + shift;
    let left = (k > 0).then(|| zone.saddles[k - 1].1 + shift);
    let right = (k + 1 < n).then(|| zone.saddles[k].1 + shift);
    let saddle = left.into_iter().chain(right).fold(0.0f64, f64::max);
    if e > 0.0 {
        ((e - saddle) / e).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Below this prominence ratio a zone is the one patch it would be without its saddles (see
/// the module doc): a minimum found late, or merged into its neighbour early, by the tracker
/// changes nothing while it is less prominent than that.
pub const SEPARATE_FROM: f64 = 0.5;

/// The blend weight β of a zone's parts from their prominence ratios (see the module doc).
pub(super) fn parts_weight(ratios: impl Iterator<Item = f64>) -> f64 {
    let r = ratios.fold(1.0f64, f64::min).clamp(0.0, 1.0);
    let t = ((r - SEPARATE_FROM) / (1.0 - SEPARATE_FROM)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The patches of a zone of several parts: `made` (each part's point with its prominence
/// ratio) and the zone taken as one, `whole`, weighted as the module doc says; the parts alone
/// when the whole would not fit in [`MAX_PATCHES`] with them (`room` places left).
pub(super) fn blended(
    whole: ContactPoint,
    made: &[(ContactPoint, f64)],
    room: usize,
) -> SmallVec<[ContactPoint; MAX_PATCHES]> {
    let beta = if made.len() < room {
        parts_weight(made.iter().map(|m| m.1))
    } else {
        1.0
    };
    let mut out = SmallVec::new();
    if beta < 1.0 {
        out.push(ContactPoint {
            weight: 1.0 - beta,
            ..whole
        });
    }
    if beta > 0.0 {
        out.extend(made.iter().map(|(p, _)| ContactPoint {
            weight: beta * p.weight,
            ..*p
        }));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(s: f64) -> ContactPoint {
        ContactPoint {
            rail_point_m: Vector::ZERO,
            wheel_point_m: Vector::ZERO,
            normal: Vector::Z,
            gap_m: -1e-5,
            s_wheel_m: s,
            y_rail_m: 0.0,
            y_track_m: 0.0,
            x_track_m: 0.0,
            contact_angle_rad: 0.0,
            rolling_radius_m: 0.43,
            a_curv: 1.0,
            b_curv: 1.0,
            approach_gain: 1.0,
            weight: 1.0,
        }
    }

    #[test]
    fn a_newborn_part_leaves_the_whole_zone_and_a_split_leaves_the_parts() {
        let whole = point(0.0);
        let parts = [(point(-1e-3), 1.0), (point(1e-3), 0.0)];
        let born = blended(whole, &parts, 4);
        assert_eq!(born.len(), 1);
        assert_eq!(born[0].weight, 1.0);
        assert_eq!(born[0].s_wheel_m, 0.0);
        let split = blended(whole, &[(point(-1e-3), 1.0), (point(1e-3), 1.0)], 4);
        assert_eq!(split.len(), 2);
        assert!(split.iter().all(|p| p.weight == 1.0));
        // in between: the weights sum to one for each share of the force
        let mid = blended(whole, &[(point(-1e-3), 1.0), (point(1e-3), 0.75)], 4);
        assert_eq!(mid.len(), 3);
        assert!((mid[0].weight + mid[1].weight - 1.0).abs() < 1e-15);
        assert!((mid[1].weight - 0.5).abs() < 1e-15);
        // no room for the whole: the parts alone
        assert_eq!(blended(whole, &parts, 2).len(), 2);
    }

    #[test]
    fn the_weight_is_smooth_in_the_prominence() {
        let mut last = parts_weight([0.0].into_iter());
        assert_eq!(last, 0.0);
        for i in 1..=1000 {
            let r = i as f64 / 1000.0;
            let w = parts_weight([1.0, r].into_iter());
            assert!(w >= last && w - last <= 3e-3 + 1e-12, "{i}: {last} → {w}");
            assert!(r > SEPARATE_FROM || w == 0.0);
            last = w;
        }
        assert_eq!(last, 1.0);
    }
}
