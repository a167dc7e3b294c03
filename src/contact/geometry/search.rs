//! The point search: the gap scanned along the wheel, every low local minimum refined, and
//! minima in one interpenetration zone sharing its depth (see the [module documentation](super)).

use smallvec::SmallVec;

use super::slice::{brent, iterations, make_point, slice, Slice};
use super::zone::{RelativeMotion, ZoneCache};
use super::{
    ContactPoint, PatchModel, PlacedRail, Points, SearchOptions, Wheel, WheelsetPose, MAX_PATCHES,
};

pub(crate) type Cands = SmallVec<[(f64, Slice); 8]>;

/// The wheel profile coordinate whose slice's lowest point lies at track lateral position
/// `y_track` \[m\]. A slice at `s` has its centre at `c_y + σ a_y (D + s)` and, the axle rolled,
/// its lowest point `a_y a_z r(s) / √(1 − a_z²)` beside it (r sin φ: 2–5 mm at the rolls of
/// flange contact); r(s) varies slowly against that factor (≤ 3 × 0.01), so three fixed-point
/// iterations converge.
fn s_below(wheel: &Wheel, pose: &WheelsetPose, y_track: f64) -> f64 {
    let sg = wheel.side.sign();
    let wc = &wheel.profile.curve;
    let a = pose.axle;
    let ay = a.y.max(1e-3);
    let k = a.y * a.z / (1.0 - a.z * a.z).max(1e-24).sqrt();
    let at = |r: f64| sg * (y_track - pose.centre_m.y - k * r) / ay - wheel.datum_m;
    let mut s = at(wheel.radius_m);
    for _ in 0..3 {
        s = at(wheel.radius_m + wc.z(s.clamp(wc.y_min(), wc.y_max())));
    }
    s
}

/// Range of wheel profile coordinates whose slices' candidate points lie over the searched
/// part of the rail (`max_depth_m` below its top), and the range over the whole rail profile
/// (how far a search may widen): the rail's ranges mapped through the slices' lowest points,
/// widened by a margin for a yawed axle (its candidate points lie ahead or behind, sideways by
/// about r ψ² tan γ) and a millimetre, within the wheel profile.
fn s_ranges(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    opts: &SearchOptions,
) -> Option<((f64, f64), (f64, f64))> {
    let wc = &wheel.profile.curve;
    let margin = 1e-3 + 4.0 * (wheel.radius_m + 0.05) * pose.axle.x * pose.axle.x;
    let map = |(y0, y1): (f64, f64), margin: f64| {
        let (s0, s1) = (
            s_below(wheel, pose, rail.y_track(y0)),
            s_below(wheel, pose, rail.y_track(y1)),
        );
        (
            (s0.min(s1) - margin).max(wc.y_min()),
            (s0.max(s1) + margin).min(wc.y_max()),
        )
    };
    let rc = &rail.profile.curve;
    let whole = map((rc.y_min(), rc.y_max()), 0.0);
    let (lo, hi) = map(rail.search_range(opts.max_depth_m), margin);
    let (lo, hi) = (lo.max(whole.0), hi.min(whole.1));
    (hi > lo).then_some(((lo, hi), whole))
}

/// Finds the contact points of one wheel on one rail: every penetrating local minimum of the
/// gap (see the module documentation), at most [`MAX_PATCHES`].
pub fn contact_points(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    opts: &SearchOptions,
) -> Points {
    let cands = scan(wheel, rail, pose, opts);
    finish(wheel, rail, pose, opts, &cands, None)
}

/// Full scan: refined candidate minima `(s, slice)` with a gap below `max_gap + margin`. A
/// minimum on an end of the scanned range that is not an end of the profiles (the wheel's, or
/// the rail's under it) means the range was too small: that end moves out by 5 mm and the scan
/// is done again (at most eight times; a minimum on an end is never returned as a contact
/// unless a profile ends there).
pub(crate) fn scan(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    opts: &SearchOptions,
) -> Cands {
    let Some(((mut lo, mut hi), whole)) = s_ranges(wheel, rail, pose, opts) else {
        return Cands::new();
    };
    let widen = 5e-3;
    for _ in 0..8 {
        let cands = scan_range(wheel, rail, pose, opts, (lo, hi), &[]);
        let on_end = |end: f64| cands.iter().any(|c| (c.0 - end).abs() < 1e-6);
        let (low, high) = (lo > whole.0 && on_end(lo), hi < whole.1 && on_end(hi));
        if !low && !high {
            return cands;
        }
        if low {
            lo = (lo - widen).max(whole.0);
        }
        if high {
            hi = (hi + widen).min(whole.1);
        }
    }
    scan_range(wheel, rail, pose, opts, (lo, hi), &[])
}

/// The coarse part of [`scan`] between two full scans of a [`super::ContactTracker`]: the
/// minima of the coarse gaps that none of the tracked candidates `known` (wheel profile
/// coordinates \[m\]) lies beside, refined. A minimum is born where the gap has an
/// inflection, and on the tread of a worn or conformal pair it may be born and deepen into
/// contact between two full scans: found only at the next one, its force would start with
/// whatever it had grown to, at a time set by the scans' cadence (a step in the forces that
/// does not shrink with the time step).
pub(crate) fn watch(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    opts: &SearchOptions,
    known: &[f64],
) -> Cands {
    match s_ranges(wheel, rail, pose, opts) {
        Some((range, _)) => scan_range(wheel, rail, pose, opts, range, known),
        None => Cands::new(),
    }
}

/// The scan of [`scan`] on one range `[lo, hi]` of wheel profile coordinates, leaving out the
/// minima whose bracket holds one of `known` (or lies within a scan step of one).
fn scan_range(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    opts: &SearchOptions,
    (lo, hi): (f64, f64),
    known: &[f64],
) -> Cands {
    let mut cands = Cands::new();
    let mut gaps = [0.0f64; 256];
    let n = (((hi - lo) / opts.scan_step_m).ceil().max(2.0) as usize).min(gaps.len() - 1);
    let h = (hi - lo) / n as f64;
    let iters = iterations(pose);
    for (i, g) in gaps.iter_mut().enumerate().take(n + 1) {
        *g = slice(wheel, rail, pose, lo + i as f64 * h, 1).gap;
    }
    for i in 0..=n {
        let left = if i == 0 { f64::INFINITY } else { gaps[i - 1] };
        let right = if i == n { f64::INFINITY } else { gaps[i + 1] };
        if !(gaps[i] <= left && gaps[i] < right)
            || gaps[i] > opts.max_gap_m + opts.candidate_margin_m
        {
            continue;
        }
        let at = lo + i as f64 * h;
        if known.iter().any(|&k| (k - at).abs() <= 2.0 * h) {
            continue;
        }
        cands.push(bracketed(
            wheel,
            rail,
            pose,
            (
                lo + (i.max(1) - 1) as f64 * h,
                lo + (i + 1).min(n) as f64 * h,
            ),
            (lo, hi),
            iters,
        ));
    }
    cands
}

/// Brent's refinement of a minimum bracketed by the scan on `[a, b]`. The scan's gaps are those
/// of each slice's lowest point in the vertical (cheap); the refined ones are exact, and under
/// yaw on a steep face their minimum may lie beyond the bracket: a minimum on a bracket's end
/// (not the range's) moves the bracket on by its width and refines again (at most four times).
fn bracketed(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    (mut a, mut b): (f64, f64),
    (lo, hi): (f64, f64),
    iters: usize,
) -> (f64, Slice) {
    let mut best = refine(wheel, rail, pose, a, b, iters);
    for _ in 0..4 {
        let w = b - a;
        if (best.0 - a).abs() < 1e-6 && a > lo {
            (a, b) = ((a - w).max(lo), a + 0.5 * w);
        } else if (best.0 - b).abs() < 1e-6 && b < hi {
            (a, b) = (b - 0.5 * w, (b + w).min(hi));
        } else {
            break;
        }
        let next = refine(wheel, rail, pose, a, b, iters);
        if next.1.gap >= best.1.gap {
            break;
        }
        best = next;
    }
    best
}

/// Patches from refined candidates: those below `max_gap`, one per interpenetration zone.
pub(crate) fn finish(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    opts: &SearchOptions,
    cands: &[(f64, Slice)],
    zones: Option<(&mut ZoneCache, RelativeMotion)>,
) -> Points {
    let iters = iterations(pose);
    if opts.patches == PatchModel::Zones && opts.max_gap_m <= 0.0 {
        let drift = opts.zone_drift_m;
        return super::zone::zone_points(wheel, rail, pose, cands, iters, zones, drift);
    }
    let mut kept: Cands = cands
        .iter()
        .copied()
        .filter(|c| c.1.gap <= opts.max_gap_m)
        .collect();
    let gains = share_zones(wheel, rail, pose, iters, &mut kept);
    let mut out = Points::new();
    for ((s, sl), gain) in kept
        .iter()
        .zip(gains)
        .filter(|((_, sl), _)| sl.gap < 0.0 || opts.max_gap_m > 0.0)
        .take(MAX_PATCHES)
    {
        let mut p = make_point(wheel, rail, pose, sl, *s);
        p.approach_gain = gain;
        out.push(p);
    }
    out
}

/// Two penetrating minima in one interpenetration zone (the gap between them stays below
/// zero, saddle g_m < 0): each keeps its depth below the saddle, d_i = g_m − g_i, and they
/// share the common depth −g_m in proportion to d_i (their gaps in `kept` raised to that). A
/// minimum born at the saddle starts at zero force, depths are continuous through a change of
/// which minimum is deeper, and the full depths −g_i return as the zones separate (g_m → 0).
/// Returns each minimum's [`ContactPoint::approach_gain`](super::ContactPoint::approach_gain):
/// a common approach h lowers the saddle with the minima and leaves d_i, so a shared depth
/// grows by d_i / Σd (1 for a minimum of its own).
fn share_zones(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    iters: usize,
    kept: &mut Cands,
) -> SmallVec<[f64; 8]> {
    let original: SmallVec<[f64; 8]> = kept.iter().map(|c| c.1.gap).collect();
    let mut gains: SmallVec<[f64; 8]> = kept.iter().map(|_| 1.0).collect();
    for k in 1..kept.len() {
        let (a, b) = (kept[k - 1], kept[k]);
        let (ga, gb) = (original[k - 1], original[k]);
        if ga > 0.0 || gb > 0.0 {
            continue;
        }
        let saddle = (1..4)
            .map(|j| {
                slice(
                    wheel,
                    rail,
                    pose,
                    a.0 + 0.25 * j as f64 * (b.0 - a.0),
                    iters,
                )
                .gap
            })
            .fold(f64::NEG_INFINITY, f64::max);
        if saddle < 0.0 {
            let (da, db) = ((saddle - ga).max(0.0), (saddle - gb).max(0.0));
            let sum = (da + db).max(1e-300);
            for (i, d) in [(k - 1, da), (k, db)] {
                let shared = -(d - saddle * d / sum);
                if shared > kept[i].1.gap {
                    kept[i].1.gap = shared;
                    gains[i] = d / sum;
                }
            }
        }
    }
    gains
}

/// Brent's minimisation of the slice gap on [a, b].
pub(crate) fn refine(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    a: f64,
    b: f64,
    iters: usize,
) -> (f64, Slice) {
    let (x, (_, sl)) = brent(
        |s: f64| {
            let sl = slice(wheel, rail, pose, s, iters);
            (sl.gap, sl)
        },
        a,
        b,
        2e-8,
        25,
    );
    (x, sl)
}

/// The deepest normal gap of a wheel on a rail (positive: clearance) \[m\], and its point.
pub fn min_gap(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    opts: &SearchOptions,
) -> Option<ContactPoint> {
    let loose = SearchOptions {
        max_gap_m: f64::INFINITY,
        ..*opts
    };
    contact_points(wheel, rail, pose, &loose)
        .into_iter()
        .min_by(|a, b| a.gap_m.total_cmp(&b.gap_m))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::geometry::Side;
    use crate::profile::{RailProfile, WheelProfile};

    /// A flange contact below a searched depth far too small is still found, where the full
    /// depth finds it: the range widens while its minimum sits on the range's end.
    #[test]
    fn a_minimum_on_the_range_end_widens_the_range() {
        let wheel_p = WheelProfile::s1002();
        let rail_p = RailProfile::e60e1().inclined_by((1.0f64 / 40.0).atan());
        let wheel = Wheel {
            profile: &wheel_p,
            side: Side::Left,
            datum_m: 0.75,
            radius_m: 0.46,
        };
        let rail = PlacedRail::at_gauge(&rail_p, Side::Left, 1.435).expect("gauge point");
        // shifted onto the flange, yawed and rolled, a little into the rail
        let pose = WheelsetPose::from_shift(0.0075, 0.4598, 0.004, 0.015);
        let full = SearchOptions {
            max_gap_m: f64::INFINITY,
            ..SearchOptions::default()
        };
        let shallow = SearchOptions {
            max_depth_m: 0.002,
            ..full
        };
        let deepest = |o: &SearchOptions| {
            contact_points(&wheel, &rail, &pose, o)
                .into_iter()
                .min_by(|a, b| a.gap_m.total_cmp(&b.gap_m))
                .expect("a point")
        };
        let (a, b) = (deepest(&full), deepest(&shallow));
        assert!(
            a.contact_angle_rad > 0.8,
            "flange contact: {}",
            a.contact_angle_rad
        );
        assert!(
            (a.s_wheel_m - b.s_wheel_m).abs() < 1e-7,
            "{} vs {}",
            a.s_wheel_m,
            b.s_wheel_m
        );
        assert!(
            (a.gap_m - b.gap_m).abs() < 1e-9,
            "{} vs {}",
            a.gap_m,
            b.gap_m
        );
    }
}
