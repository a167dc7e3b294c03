//! A zone's quadrature nodes reused from the last evaluation: shifted after a vertical motion
//! of the wheel relative to the rail ([`super::ZONE_SHIFT_REUSE`]), or carried over a small
//! drift across the rail.
//!
//! On irregular or flexible track the wheel moves across the rail by about a micrometre every
//! step, so the tracker refines its minima and the zone used to be searched again (its edges,
//! its saddle, its 8–16 quadrature slices) nearly every step. Instead, while every node's
//! wheel slice still lies within the drift bound ([`ZONE_DRIFT_M`] by default,
//! [`SearchOptions::zone_drift_m`](crate::contact::geometry::SearchOptions::zone_drift_m)) of
//! where it met the rail when the zone was searched, each node's gap is taken again from the
//! wheel's exact slice circle (its radius kept) over the rail's surface to second order about
//! the node's old rail point (its height, slope and curvature there): the error is the
//! third-order term `z''' Δy³ / 6`, far below 1e-12 m. The minima are the tracker's (refined),
//! each saddle is followed by a parabola from its old place, and the interpenetration gained
//! or lost beyond each edge is added from the edge's change of level since the search, as after
//! a vertical shift ([`super::ZONE_SHIFT_REUSE`]). The carried state is then the base of the
//! next vertical shift.
//!
//! What it changes: the carried nodes integrate the gap with the quadrature of the search,
//! a new search with its own; the 8-point rule's error on a gap whose curvature jumps where the
//! profiles' arcs meet differs between the two by about 1e-5 of the force per micrometre of
//! drift (S1002 on 60E1, `tests/zone.rs`), so the force steps by up to 6e-5 of itself when the
//! zone is searched again after 5 µm.

use rapier3d_f64::math::Vector;
use smallvec::SmallVec;

use super::edges::saddle_near;
use super::{
    minima_of, patches, CachedZone, RelativeMotion, ZoneCache, ZONE_SHIFT_REUSE, ZONE_STILL,
};
use crate::contact::geometry::slice::{slice, slice_with, Slice};
use crate::contact::geometry::{PlacedRail, Points, Wheel, WheelsetPose};

/// The default drift bound: a zone's nodes are carried while each node's wheel slice lies
/// within this of its rail point when the zone was searched (in the rail profile's
/// coordinate) \[m\]. 5 µm keeps the step at a new search below 6e-5 of the force and still
/// carries about four evaluations in five on irregular track (0.5–1 µm of drift a step).
pub const ZONE_DRIFT_M: f64 = 5e-6;

/// A saddle of a carried zone may move along the wheel by this much \[m\] (the quadrature's
/// stretches end at its old place; a kink of the parts' shares inside a stretch is integrated
/// to about the square of the move).
const SADDLE_DRIFT_M: f64 = 2e-5;

/// The cached zones' patches for the wheel's pose now, if the refined minima `m` are as many as
/// the cached ones, each inside its zone, and no node drifted beyond `drift_m` (by default
/// [`ZONE_DRIFT_M`]) or shifted at an edge beyond [`ZONE_SHIFT_REUSE`] of the zone's depth.
#[allow(clippy::too_many_arguments)]
pub(super) fn carried(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    m: &[(f64, Slice)],
    iters: usize,
    cache: &mut ZoneCache,
    blend: Option<f64>,
    drift_m: f64,
) -> Option<Points> {
    if !holds(cache, m, blend) {
        return None;
    }
    let mut out = Points::new();
    let mut k = 0;
    // what the cache takes on when every zone was carried: each zone's levels and nodes now
    let mut carried: SmallVec<[(super::split::Zone, SmallVec<[f64; 16]>); 2]> = SmallVec::new();
    for z in &cache.zones {
        let mut shifts: SmallVec<[f64; 16]> = SmallVec::new();
        let n = z.zone.minima.len();
        let here = &m[k..k + n];
        k += n;
        // (a zone of several minima is searched again: its whole nodes are not carried)
        if z.nodes.is_empty()
            || !z.whole.is_empty()
            || here.iter().any(|c| !(z.left < c.0 && c.0 < z.right))
        {
            return None;
        }
        node_shifts(wheel, rail, pose, &z.nodes, iters, drift_m, &mut shifts)?;
        let depth = here.iter().map(|c| -c.1.gap).fold(0.0, f64::max);
        // the edges were found when the zone was searched: their shift since then
        let last = z.nodes.len() - 1;
        let edge_shift = [0, last].map(|i| z.nodes[i].e + shifts[i] - z.nodes[i].e0);
        if edge_shift
            .iter()
            .any(|x| !(x.abs() <= ZONE_SHIFT_REUSE * depth))
        {
            return None;
        }
        let zone = followed(wheel, rail, pose, &z.zone, here, iters)?;
        let minima = minima_of(wheel, here);
        let edges = edge_strips(z, edge_shift);
        patches(
            wheel,
            rail,
            pose,
            iters,
            &zone,
            (&z.nodes, &z.whole),
            (0.0, Some(&shifts)),
            Some(&edges),
            &minima,
            &mut out,
        );
        carried.push((zone, shifts));
    }
    // the carried state is the next vertical shift's base (the edges stay the search's)
    for (z, (zone, shifts)) in cache.zones.iter_mut().zip(carried) {
        z.zone = zone;
        for (node, d) in z.nodes.iter_mut().zip(shifts) {
            node.e += d;
        }
    }
    Some(out)
}

/// Each node's change of interpenetration since its last value into `shifts` (0 for a node
/// outside the zone when it was searched), from its slice over the rail to second order about
/// its rail point then; None if a slice drifted beyond `drift_m`.
fn node_shifts(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    nodes: &[super::Node],
    iters: usize,
    drift_m: f64,
    shifts: &mut SmallVec<[f64; 16]>,
) -> Option<()> {
    for node in nodes {
        let [y0, z0, dz0, ddz] = node.rail;
        let taylor = |y: f64| {
            let d = y - y0;
            (z0 + d * (dz0 + 0.5 * d * ddz), dz0 + d * ddz)
        };
        let sl = slice_with(wheel, rail, pose, node.s, node.r_m, iters, taylor);
        if !((sl.y_rail - y0).abs() <= drift_m) {
            return None;
        }
        shifts.push(if node.e0 > 0.0 { -sl.gap - node.e } else { 0.0 });
    }
    Some(())
}

/// The zone's levels now: its minima as the tracker refined them (`here`), each saddle
/// followed from its old place (the quadrature's stretches end there: None if it moved by more
/// than [`SADDLE_DRIFT_M`], where the parts' shares change slope, or rose above the rail).
fn followed(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    zone: &super::split::Zone,
    here: &[(f64, Slice)],
    iters: usize,
) -> Option<super::split::Zone> {
    let mut zone = zone.clone();
    for (q, c) in zone.minima.iter_mut().zip(here) {
        *q = (c.0, -c.1.gap);
    }
    let g = |s: f64| slice(wheel, rail, pose, s, iters).gap;
    for (j, q) in zone.saddles.iter_mut().enumerate() {
        let (a, b) = (here[j].0, here[j + 1].0);
        let (s, gap) = saddle_near(&g, a, b, q.0)?;
        if !((s - q.0).abs() <= SADDLE_DRIFT_M && gap < 0.0) {
            return None;
        }
        *q = (s, -gap);
    }
    Some(zone)
}

/// Whether the cache can stand for the refined minima `m`: it has zones, of the rail's blend
/// now, with as many minima.
fn holds(cache: &ZoneCache, m: &[(f64, Slice)], blend: Option<f64>) -> bool {
    let cached: usize = cache.zones.iter().map(|z| z.zone.minima.len()).sum();
    cache.blend == blend && !cache.zones.is_empty() && cached == m.len()
}

/// The interpenetration gained beyond each edge of a cached zone whose level there changed
/// by `shift` since it was searched (shift²/2 over the gap's slope), with where and which way it
/// acts.
fn edge_strips(z: &CachedZone, shift: [f64; 2]) -> [(f64, f64, Vector); 2] {
    let strips = [0, 1].map(|i| shift[i] * shift[i] / (2.0 * z.slopes[i]));
    [
        (strips[0], z.left, z.nodes[0].normal),
        (strips[1], z.right, z.nodes[z.nodes.len() - 1].normal),
    ]
}

/// The wheel and the rail, and the pose.
type Bodies<'a, 'b> = (&'a Wheel<'b>, &'a PlacedRail<'b>, &'a WheelsetPose);

/// The refined minima, the slices' iterations, the rail's blend weight and the wheel's place
/// across the rail now ([`super::lateral_key`]).
type Now<'a> = (&'a [(f64, Slice)], usize, Option<f64>, [f64; 3]);

/// The patches from the cache if it still holds: shifted after a vertical motion while the
/// wheel has not moved across the rail (by [`ZONE_STILL`]), else carried over a drift up to
/// `drift_m` (0: never).
pub(super) fn from_cache(
    (wheel, rail, pose): Bodies,
    (m, iters, blend, key): Now,
    c: &mut ZoneCache,
    motion: RelativeMotion,
    drift_m: f64,
) -> Option<Points> {
    let still = c
        .key
        .iter()
        .zip(&key)
        .all(|(a, b)| (a - b).abs() < ZONE_STILL);
    if motion == RelativeMotion::Vertical && still {
        if let Some(points) = reuse(wheel, rail, pose, m, iters, c, blend) {
            c.reused += 1;
            return Some(points);
        }
    }
    if drift_m > 0.0 {
        if let Some(points) = carried(wheel, rail, pose, m, iters, c, blend, drift_m) {
            c.drifted += 1;
            c.key = key;
            return Some(points);
        }
    }
    None
}

/// The cached zones shifted by the common vertical shift of the gap, if the candidates are the
/// cached minima and the shift is small (see [`ZONE_SHIFT_REUSE`]).
fn reuse(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    m: &[(f64, Slice)],
    iters: usize,
    cache: &ZoneCache,
    blend: Option<f64>,
) -> Option<Points> {
    if !holds(cache, m, blend) {
        return None;
    }
    let mut out = Points::new();
    let mut k = 0;
    for z in &cache.zones {
        let n = z.zone.minima.len();
        let here = &m[k..k + n];
        k += n;
        if here.iter().zip(&z.zone.minima).any(|(c, q)| c.0 != q.0) {
            return None;
        }
        let shift = -here[0].1.gap - z.zone.minima[0].1;
        let depth = z.zone.minima.iter().map(|q| q.1).fold(0.0, f64::max);
        if !(shift.abs() <= ZONE_SHIFT_REUSE * depth) {
            return None;
        }
        let minima = minima_of(wheel, here);
        // the edges move by the shift over the gap's slope: the strips gained (or lost, the
        // nodes' interpenetration is carried on linearly below zero) add shift²/(2 slope)
        let last = z.nodes.len() - 1;
        let edge_shift = [&z.nodes[0], &z.nodes[last]].map(|q| q.e - q.e0 + shift);
        let edges = edge_strips(z, edge_shift);
        patches(
            wheel,
            rail,
            pose,
            iters,
            &z.zone,
            (&z.nodes, &z.whole),
            (shift, None),
            Some(&edges),
            &minima,
            &mut out,
        );
    }
    Some(out)
}
