//! The contact search carried from one time step to the next.

use smallvec::SmallVec;

use super::search::{finish, refine, scan, watch, Cands};
use super::slice::{iterations, slice, Slice};
use super::zone::{lateral_key, RelativeMotion, ZoneCache};
use super::{PlacedRail, Points, SearchOptions, Wheel, WheelsetPose};

/// Candidate minima of one wheel on one rail carried from one evaluation to the next: a full
/// scan every [`SearchOptions::rescan_every`] evaluations (or when the wheel moved by more than
/// [`SearchOptions::rescan_shift_m`]), and in between a parabolic step from each candidate.
/// Every low minimum found by a scan is tracked, so a flange contact that closes in is followed
/// before it touches.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ContactTracker {
    candidates: SmallVec<[f64; 8]>,
    evaluations_since_scan: u32,
    scan_position: Option<(f64, f64)>,
    scan_shape: (usize, i64),
    /// Where the wheel was across the rail (lateral offset, roll lift, yaw: see
    /// `zone::lateral_key`; the rail's height does not move the minima) when the candidates were
    /// last refined or scanned.
    refine_position: Option<(f64, f64, f64)>,
    /// The wheel's height over the rail (axle centre plus the roll's lift, less the rail's
    /// height) at the last scan \[m\].
    scan_height_m: f64,
    /// Number of full scans done (for statistics).
    pub scans: u64,
    /// The zone search's memory (with [`PatchModel::Zones`](super::PatchModel::Zones)).
    pub zones: ZoneCache,
}

/// [`ContactTracker`]: below this motion of the wheel relative to the rail since the last
/// refinement (lateral, and vertical through the axle's roll \[m\]; yaw \[rad\]; the rail
/// moving vertically does not count: it shifts all gaps alike) the candidates' minima are not refined
/// again, only their gaps evaluated: the minimum moves by about the motion over the curvature
/// difference, and the gap changes by the square of that (below 1e-9 m).
pub const TRACK_STILL: f64 = 1e-6;

/// [`ContactTracker`]: between two full scans the coarse gaps are watched for a minimum where
/// no candidate is (`search::watch`) every this many evaluations: a fixed number of steps, so that
/// what it finds late is late by a time proportional to the step (found only at the next full
/// scan, 50 evaluations on, it stepped the 20 Hz forces by 0.003 % at 100 µs). Watching every
/// evaluation gave the same 20 Hz errors to five digits on ORE B176 low irregularities at a third
/// more of the contact search's cost.
pub const WATCH_EVERY: u32 = 10;

impl ContactTracker {
    /// Contact points for this pose, tracking the candidates of earlier evaluations.
    pub fn contact_points(
        &mut self,
        wheel: &Wheel,
        rail: &PlacedRail,
        pose: &WheelsetPose,
        opts: &SearchOptions,
    ) -> Points {
        // lateral position of the tread datum and its height over the axle centre (roll):
        // what decides where on the profiles contact can be, relative to the rail, which may
        // move (a flexible rail) or change its shape along the track (a switch blade rising
        // and widening)
        let here = lateral_key(wheel, rail, pose);
        let (dy, dz) = (here[0], here[1] - rail.height_m);
        let shape = rail.shape_key();
        // no candidate: every minimum was more than `candidate_margin_m` clear of the rail at
        // the last scan (a lifted wheel); coming down, which moves no minimum, it is scanned
        // again after each half margin of descent, so it lands where it touches
        let height = pose.centre_m.z + dz;
        let landing = self.candidates.is_empty()
            && height < self.scan_height_m - 0.5 * opts.candidate_margin_m;
        let moved = landing
            || self.scan_position.is_none_or(|(y, z)| {
                (dy - y).abs() > opts.rescan_shift_m || (dz - z).abs() > opts.rescan_shift_m
            })
            || shape != self.scan_shape;
        if moved || self.evaluations_since_scan >= opts.rescan_every {
            let cands = scan(wheel, rail, pose, opts);
            self.candidates = cands.iter().map(|c| c.0).collect();
            self.evaluations_since_scan = 0;
            self.scan_position = Some((dy, dz));
            self.scan_height_m = height;
            self.scan_shape = shape;
            self.refine_position = Some((here[0], here[1], here[2]));
            self.scans += 1;
            return finish(
                wheel,
                rail,
                pose,
                opts,
                &cands,
                Some((&mut self.zones, RelativeMotion::General)),
            );
        }
        self.evaluations_since_scan += 1;
        let iters = iterations(pose);
        let (lo, hi) = (wheel.profile.curve.y_min(), wheel.profile.curve.y_max());
        let mut cands = Cands::new();
        // a rail moving vertically shifts every gap alike and leaves the minima where they
        // are: only the lateral offset, the roll and the yaw move them
        let here = (here[0], here[1], here[2]);
        let still = self.refine_position.is_some_and(|(y, z, a)| {
            (here.0 - y).abs() < TRACK_STILL
                && (here.1 - z).abs() < TRACK_STILL
                && (here.2 - a).abs() < TRACK_STILL
        });
        if still {
            for &s in &self.candidates {
                let s0 = s.clamp(lo, hi);
                cands.push((s0, slice(wheel, rail, pose, s0, iters)));
            }
            return finish(
                wheel,
                rail,
                pose,
                opts,
                &cands,
                Some((&mut self.zones, RelativeMotion::Vertical)),
            );
        }
        self.refine_position = Some(here);
        for &s in &self.candidates {
            cands.extend(follow(wheel, rail, pose, opts, s, iters));
        }
        // minima born since the last scan (or a candidate dropped as it ran off), where no
        // candidate is
        if self.evaluations_since_scan % WATCH_EVERY == 0 {
            let followed: SmallVec<[f64; 8]> = cands.iter().map(|c| c.0).collect();
            cands.extend(watch(wheel, rail, pose, opts, &followed));
        }
        merge_close(&mut cands);
        self.candidates = cands.iter().map(|c| c.0).collect();
        finish(
            wheel,
            rail,
            pose,
            opts,
            &cands,
            Some((&mut self.zones, RelativeMotion::General)),
        )
    }
}

/// One tracked candidate followed to the new pose from its last place `s`: only evaluated
/// while well clear of the rail (its gap above `max_gap + 0.2 mm`: refined again when it closes
/// in, or at the next scan), else a parabolic step from three slices, or Brent's method within
/// 1 mm where the gap is not convex there or the vertex lies beyond 0.5 mm; `None` when that
/// ends on its bracket: the minimum has vanished (or run off, and [`watch`] finds it again).
/// Carried on, such a candidate walked down the slope to the zone's minimum, a false minimum
/// that cut the zone's quadrature for the steps it took.
#[inline]
fn follow(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    opts: &SearchOptions,
    s: f64,
    iters: usize,
) -> Option<(f64, Slice)> {
    let (lo, hi) = (wheel.profile.curve.y_min(), wheel.profile.curve.y_max());
    let h = 2.5e-4;
    let s0 = s.clamp(lo + h, hi - h);
    let g0 = slice(wheel, rail, pose, s0, iters);
    // a candidate well clear of the rail is only watched; it is refined again when it
    // closes in (its gap falls below 0.2 mm) or at the next scan
    if g0.gap > opts.max_gap_m + 2e-4 {
        return Some((s0, g0));
    }
    let (gm, gp) = (
        slice(wheel, rail, pose, s0 - h, iters),
        slice(wheel, rail, pose, s0 + h, iters),
    );
    let curv = gp.gap - 2.0 * g0.gap + gm.gap;
    let ds = -0.5 * h * (gp.gap - gm.gap) / curv;
    if curv > 0.0 && ds.abs() <= 2.0 * h {
        let sn = (s0 + ds).clamp(lo, hi);
        let sl = slice(wheel, rail, pose, sn, iters);
        return Some(if sl.gap <= g0.gap { (sn, sl) } else { (s0, g0) });
    }
    let (a, b) = ((s0 - 4.0 * h).max(lo), (s0 + 4.0 * h).min(hi));
    let (s, sl) = refine(wheel, rail, pose, a, b, iters);
    // on the bracket's end (not the profile's): no minimum within reach any more
    let on_end = ((s - a).abs() < 1e-6 && a > lo) || ((s - b).abs() < 1e-6 && b < hi);
    (!on_end).then_some((s, sl))
}

/// Candidates that ran into each other (within 0.5 mm) are one: the deeper.
fn merge_close(cands: &mut Cands) {
    cands.sort_by(|a, b| a.0.total_cmp(&b.0));
    cands.dedup_by(|b, a| {
        if (b.0 - a.0).abs() < 5e-4 {
            if b.1.gap < a.1.gap {
                *a = *b;
            }
            true
        } else {
            false
        }
    });
}
