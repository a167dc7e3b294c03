//! The point search: the gap scanned along the wheel, every low local minimum refined, and
//! minima in one interpenetration zone sharing its depth (see the [module documentation](super)).

use smallvec::SmallVec;

use super::slice::{brent, iterations, make_point, slice, Slice};
use super::zone::{RelativeMotion, ZoneCache};
use super::{
    ContactPoint, PatchModel, PlacedRail, Points, SearchOptions, Wheel, WheelsetPose, MAX_PATCHES,
};

pub(crate) type Cands = SmallVec<[(f64, Slice); 8]>;

/// Range of wheel profile coordinates whose slices lie over the searched part of the rail.
fn s_range(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    opts: &SearchOptions,
) -> Option<(f64, f64)> {
    let sg = wheel.side.sign();
    let wc = &wheel.profile.curve;
    let (yr0, yr1) = rail.search_range(opts.max_depth_m);
    let ay = pose.axle.y.max(1e-3);
    let to_s = |y_track: f64| (sg * (y_track - pose.centre_m.y) / ay) - wheel.datum_m;
    let (s0, s1) = (to_s(rail.y_track(yr0)), to_s(rail.y_track(yr1)));
    let (lo, hi) = (s0.min(s1).max(wc.y_min()), s0.max(s1).min(wc.y_max()));
    (hi > lo).then_some((lo, hi))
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

/// Full scan: refined candidate minima `(s, slice)` with a gap below `max_gap + margin`.
pub(crate) fn scan(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    opts: &SearchOptions,
) -> Cands {
    let mut cands = Cands::new();
    let Some((lo, hi)) = s_range(wheel, rail, pose, opts) else {
        return cands;
    };
    let mut gaps = [0.0f64; 256];
    let n = (((hi - lo) / opts.scan_step_m).ceil().max(2.0) as usize).min(gaps.len() - 1);
    let h = (hi - lo) / n as f64;
    for (i, g) in gaps.iter_mut().enumerate().take(n + 1) {
        *g = slice(wheel, rail, pose, lo + i as f64 * h, 1).gap;
    }
    let iters = iterations(pose);
    for i in 0..=n {
        let left = if i == 0 { f64::INFINITY } else { gaps[i - 1] };
        let right = if i == n { f64::INFINITY } else { gaps[i + 1] };
        if !(gaps[i] <= left && gaps[i] < right)
            || gaps[i] > opts.max_gap_m + opts.candidate_margin_m
        {
            continue;
        }
        cands.push(refine(
            wheel,
            rail,
            pose,
            lo + (i.max(1) - 1) as f64 * h,
            lo + (i + 1).min(n) as f64 * h,
            iters,
        ));
    }
    cands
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
        return super::zone::zone_points(wheel, rail, pose, cands, iters, zones);
    }
    let mut kept: Cands = cands
        .iter()
        .copied()
        .filter(|c| c.1.gap <= opts.max_gap_m)
        .collect();
    // two penetrating minima in one interpenetration zone (the gap between them stays below
    // zero, saddle g_m < 0): each keeps its depth below the saddle, d_i = g_m − g_i, and they
    // share the common depth −g_m in proportion to d_i. A minimum born at the saddle starts at
    // zero force, depths are continuous through a change of which minimum is deeper, and the
    // full depths −g_i return as the zones separate (g_m → 0)
    let original: SmallVec<[f64; 8]> = kept.iter().map(|c| c.1.gap).collect();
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
            kept[k - 1].1.gap = kept[k - 1].1.gap.max(-(da - saddle * da / sum));
            kept[k].1.gap = kept[k].1.gap.max(-(db - saddle * db / sum));
        }
    }
    kept.retain(|c| c.1.gap < 0.0 || opts.max_gap_m > 0.0);
    let mut out = Points::new();
    for (s, sl) in kept.iter().take(MAX_PATCHES) {
        out.push(make_point(wheel, rail, pose, sl, *s));
    }
    out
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
