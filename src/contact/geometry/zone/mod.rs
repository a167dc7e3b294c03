//! One contact patch per interpenetration zone: an equivalent Hertz ellipse from the whole zone
//! of the undeformed interpenetration, not from the curvatures at one point.
//!
//! A point contact takes the relative curvatures at the minimum of the gap. Where the two
//! profiles are conformal (a flange root against a switch blade's gauge corner, a wheel on a
//! worn rail) the gap is nearly flat over millimetres: its minimum jumps along the profile,
//! its curvature passes through zero (one Hertz ellipse metres wide, far too stiff), and the
//! interpenetration beside the minimum is not seen at all. Here the zone, the interval of the
//! wheel profile where the wheel and rail interpenetrate, gives the patch:
//!
//! * the interpenetration area `I₀ = ∫ d du` (d the normal interpenetration, u the arc length
//!   across the rail surface; in the track's cross-section `I₀ = ∫ −g dy`, g the vertical gap);
//! * the depth `δ`, the largest normal interpenetration (the vertical one times the cosine of
//!   the steeper of the two surfaces there: equal where they are parallel, as at a minimum of
//!   the gap, and not overstated where they are not);
//! * the equivalent half-width `c = 3 I₀ / (4 δ)` and lateral curvature `B = δ / c²`: for a
//!   parabolic gap (Hertz) these are its own half-width and curvature, so a smooth zone keeps
//!   the Hertz patch of its minimum;
//! * the point of application at the zone's centroid, and the normal the mean of the rail
//!   normals across the zone, both weighted by the interpenetration.
//!
//! The normal force is Hertz's `K(A, B) δ^{3/2}`, which with the above is `κ(A, B) I₀`, κ
//! varying only slowly with B/A: the force follows the interpenetration area.
//!
//! **Several minima in one zone.** Two minima whose gap stays negative between them are one
//! zone. Its interpenetration is split into one part per minimum, continuous in every event:
//! above the saddle between them each side belongs to its own minimum; the band below the
//! saddle is shared in proportion to how far each side's deepest point reaches above the
//! saddle (recursively for more minima). A minimum born at the saddle starts with nothing; when
//! two zones join (the saddle reaches zero) nothing changes; when the deeper of two minima
//! changes both shares pass through equality. Each part keeps the force of its own depth and
//! curvatures; a common approach of wheel and rail deepens it only by its share of the band
//! below the saddle, its [`ContactPoint::approach_gain`] (the flexible rails' implicit
//! approaches use it: a part is not as stiff as a separate contact of its depth).
//!
//! **In the time loop** ([`super::ContactTracker`], [`ZoneCache`]) the edges start
//! from the last evaluation's and a saddle is followed from its last place; while the wheel has
//! moved only vertically relative to the rail the quadrature nodes are reused, shifted, and
//! over a small drift across the rail they are carried, their gaps taken again over the rail to
//! second order (`reuse`, [`ZONE_DRIFT_M`]).
//!
//! Integrals use 8-point Gauss–Legendre quadrature over the zone, exact for a parabolic gap.

use rapier3d_f64::math::Vector;
use smallvec::SmallVec;

mod reuse;
pub use reuse::ZONE_DRIFT_M;
mod blend;
mod edges;
mod split;

use edges::{edge, saddle, saddle_near};
use split::Zone;

use super::slice::{slice, slice_with, Slice};
use super::{ContactPoint, PlacedRail, Points, Wheel, WheelsetPose, MAX_PATCHES};

/// Gauss–Legendre nodes on [−1, 1] (8 points).
const GAUSS_X: [f64; 8] = [
    -0.960_289_856_497_536_3,
    -0.796_666_477_413_626_7,
    -0.525_532_409_916_329,
    -0.183_434_642_495_649_8,
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
/// Gauss–Legendre weights (8 points).
const GAUSS_W: [f64; 8] = [
    0.101_228_536_290_376_3,
    0.222_381_034_453_374_5,
    0.313_706_645_877_887_3,
    0.362_683_783_378_362,
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// Zone edges are located to this accuracy on the wheel profile \[m\] (an error ε in an edge,
/// where the gap has slope g', changes the interpenetration area by g' ε²/2).
const EDGE_TOLERANCE_M: f64 = 1e-6;
/// First outward step from a minimum when looking for the zone's edge \[m\]; doubled, growing
/// by at most [`EDGE_MAX_STEP_M`] a step.
const EDGE_FIRST_STEP_M: f64 = 2.5e-4;
/// Largest growth of the outward step \[m\] (the scan's step: a clear gap narrower than this
/// between two zones may be stepped over, as the scan would).
const EDGE_MAX_STEP_M: f64 = 2e-3;
/// First step from the last evaluation's edge \[m\] (quadrupled).
const EDGE_WARM_STEP_M: f64 = 2e-5;

/// One quadrature node of a zone.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Node {
    /// Wheel profile coordinate \[m\].
    s: f64,
    /// Vertical interpenetration −g \[m\] as last taken (a drift carries it on).
    e: f64,
    /// The same when the zone was searched (≤ 0: clear, or no rail under the slice): the
    /// zone's edges were found then.
    e0: f64,
    /// From vertical to normal interpenetration.
    cos: f64,
    /// Rail normal there.
    normal: Vector,
    /// Quadrature weight times the lateral extent \[m\].
    dy: f64,
    /// Radius of the wheel's slice circle \[m\].
    r_m: f64,
    /// The rail under the slice: profile coordinate \[m\], height (without the placement's)
    /// \[m\], slope and second derivative \[1/m\] (the drift reuse's expansion).
    rail: [f64; 4],
}

/// A zone as last evaluated.
#[derive(Clone, Debug, PartialEq)]
struct CachedZone {
    zone: Zone,
    /// With several minima, the whole zone's quadrature nodes without the saddles' cuts (the
    /// zone taken as one patch: see `blend`); empty otherwise.
    whole: Nodes,
    left: f64,
    right: f64,
    /// |dg/dy| of the gap at the two edges (per metre across the track).
    slopes: [f64; 2],
    nodes: Nodes,
}

/// Quadrature nodes of a zone: 8 Gauss points on each stretch between its edges and saddles.
/// On the heap, its capacity recycled through [`ZoneCache`]'s spare lists: a zone's nodes are
/// kilobytes, and moved by value into the cache every evaluation they were a tenth of the
/// time loop (copies).
type Nodes = Vec<Node>;

/// What the zone search of a [`super::ContactTracker`] keeps from one evaluation to
/// the next: the zones' edges (the next search starts from them), and their quadrature nodes,
/// reused while the wheel has not moved relative to the rail except vertically (every gap then
/// changes alike; see [`ZONE_SHIFT_REUSE`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ZoneCache {
    zones: Vec<CachedZone>,
    /// Emptied node lists of earlier evaluations, kept for their capacity.
    spare: Vec<Nodes>,
    /// Blend weight of the rail's surface when evaluated (a blade's section changes the gap's
    /// shape, not only its level).
    blend: Option<f64>,
    /// How many evaluations reused the nodes (for statistics).
    pub reused: u64,
    /// How many evaluations carried the nodes over a lateral drift (for statistics).
    pub drifted: u64,
    /// Where the wheel was across the rail when the nodes were evaluated (see
    /// [`lateral_key`]).
    key: [f64; 3],
}

/// [`ZoneCache`]: the nodes are reused for a vertical shift only while the wheel has moved across
/// the rail (laterally, in roll or in yaw) by less than this since they were evaluated \[m,
/// rad\]; a lateral move changes the gap at first order along the zone (1 µm: 3e-4 of the
/// force on the tread), and the drift reuse takes it.
pub const ZONE_STILL: f64 = 1e-8;

/// The wheel's place across the rail: the tread datum's lateral offset from the rail's origin
/// and its height over the axle centre \[m\], and the axle's yaw component.
pub(crate) fn lateral_key(wheel: &Wheel, rail: &PlacedRail, pose: &WheelsetPose) -> [f64; 3] {
    let sg = wheel.side.sign();
    let lift = pose.axle * (sg * wheel.datum_m);
    [
        pose.centre_m.y + lift.y - sg * rail.origin_m,
        lift.z,
        pose.axle.x,
    ]
}

/// [`ZoneCache`]: the nodes are reused while the common vertical shift of the gap since they
/// were evaluated is below this fraction of the zone's depth. The edges then move by the shift
/// over the gap's slope there: the strips gained or lost at the edges are added to second
/// order (shift²/2 slope), so the interpenetration area of a parabolic zone is off by about
/// (3/16)(shift/depth)³ < 2e-6 of itself.
pub const ZONE_SHIFT_REUSE: f64 = 0.02;

/// How the wheel moved relative to the rail since the zone search's last evaluation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum RelativeMotion {
    /// Only vertically, with the candidates where they were: the quadrature nodes are reused.
    Vertical,
    /// Any other motion: the zones are searched again from the last edges.
    General,
}

/// One patch per interpenetration zone from the refined minima `cands` (wheel coordinate and
/// slice): see the module documentation. At most [`MAX_PATCHES`]. With a cache, the zone edges
/// start from the last evaluation's, after a [`RelativeMotion::Vertical`] the nodes are
/// reused, and over a drift across the rail up to `drift_m` \[m\] they are carried
/// ([`ZONE_DRIFT_M`]).
pub(crate) fn zone_points(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    cands: &[(f64, Slice)],
    iters: usize,
    mut cache: Option<(&mut ZoneCache, RelativeMotion)>,
    drift_m: f64,
) -> Points {
    let mut m: SmallVec<[(f64, Slice); 8]> =
        cands.iter().copied().filter(|c| c.1.gap < 0.0).collect();
    m.sort_by(|a, b| a.0.total_cmp(&b.0));
    m.dedup_by(|b, a| (b.0 - a.0).abs() < EDGE_TOLERANCE_M);
    let blend = rail.blend.map(|b| b.1);
    let key = lateral_key(wheel, rail, pose);
    if let Some((c, motion)) = cache.as_mut() {
        let (wr, p) = ((wheel, rail, pose), (&m[..], iters, blend, key));
        if let Some(points) = reuse::from_cache(wr, p, c, *motion, drift_m) {
            return points;
        }
    }
    let (lo, hi) = (wheel.profile.curve.y_min(), wheel.profile.curve.y_max());
    let g = |s: f64| slice(wheel, rail, pose, s, iters).gap;
    let dy_ds = pose.axle.y.abs();
    let mut out = Points::new();
    // the last evaluation's zones, and the node lists to fill (recycled)
    let (last, mut spare) = cache.as_mut().map_or_else(Default::default, |(c, _)| {
        (std::mem::take(&mut c.zones), std::mem::take(&mut c.spare))
    });
    let mut fresh: Vec<CachedZone> = Vec::with_capacity(last.len().max(1));
    let mut new_nodes = || spare.pop().unwrap_or_default();
    let mut i = 0;
    while i < m.len() && out.len() < MAX_PATCHES {
        let (mut zone, mut j) = match join_minima(&m, i, &g, &last) {
            Ok(z) => z,
            Err(k) => {
                m.remove(k);
                continue;
            }
        };
        // the last evaluation's zone around these minima, if any: its edges are where the
        // search starts, unless another zone's minimum lies before them
        let before = last
            .iter()
            .find(|z| z.left < m[i].0 && m[j].0 < z.right)
            .map(|z| (z.left, z.right));
        let prev = if i > 0 { m[i - 1].0 } else { f64::NEG_INFINITY };
        let (left, slope_left) = edge(
            &g,
            m[i].0,
            -1.0,
            lo,
            before.map(|b| b.0).filter(|&l| l > prev),
        );
        let (right, slope_right) = right_edge(&m, &mut j, &mut zone, &g, hi, before);
        let mut nodes = new_nodes();
        quadrature(
            wheel,
            rail,
            pose,
            iters,
            &zone.saddles,
            (left, right),
            &mut nodes,
        );
        let mut whole = new_nodes();
        if zone.minima.len() > 1 {
            quadrature(wheel, rail, pose, iters, &[], (left, right), &mut whole);
        }
        let minima = minima_of(wheel, &m[i..=j]);
        patches(
            wheel,
            rail,
            pose,
            iters,
            &zone,
            (&nodes, &whole),
            (0.0, None),
            None,
            &minima,
            &mut out,
        );
        fresh.push(CachedZone {
            zone,
            whole,
            left,
            right,
            slopes: [slope_left * dy_ds.recip(), slope_right * dy_ds.recip()],
            nodes,
        });
        i = j + 1;
    }
    if let Some((c, _)) = cache {
        spare.extend(
            last.into_iter()
                .flat_map(|z| [z.nodes, z.whole])
                .map(|mut v| {
                    v.clear();
                    v
                }),
        );
        // a bounded pool: a zone keeps two lists
        spare.truncate(2 * MAX_PATCHES);
        c.zones = fresh;
        c.spare = spare;
        c.blend = blend;
        c.key = key;
    }
    out
}

/// A candidate whose neighbour in its zone is lower and the gap between them nowhere higher than
/// the candidate by more than this is no minimum \[m\]. Left in, it cut the zone's quadrature
/// at a "saddle" on its own place, which changed the 8-point rule's error by up to 8e-4 of the
/// force for the steps it stayed (at times set by the time step: the time loop's errors stopped
/// falling with the step below 0.005 % of the 20 Hz forces).
const NO_PROMINENCE_M: f64 = 1e-10;

/// The zone of minima `i..=j` of `m` (sorted along the wheel) joined by negative saddles, at
/// most [`MAX_PATCHES`], and its last minimum `j`; or the index of a candidate that is no
/// minimum (the gap between it and its neighbour nowhere above it by [`NO_PROMINENCE_M`]).
fn join_minima(
    m: &[(f64, Slice)],
    i: usize,
    g: &dyn Fn(f64) -> f64,
    last: &[CachedZone],
) -> Result<(Zone, usize), usize> {
    let mut zone = Zone {
        minima: SmallVec::new(),
        saddles: SmallVec::new(),
    };
    zone.minima.push((m[i].0, -m[i].1.gap));
    let mut j = i;
    while j + 1 < m.len() && zone.minima.len() < MAX_PATCHES {
        let (a, b) = (m[j].0, m[j + 1].0);
        // the last evaluation's saddle between these minima, if any, is followed
        let near = last
            .iter()
            .flat_map(|z| z.zone.saddles.iter())
            .map(|q| q.0)
            .find(|&q| a < q && q < b);
        let saddle = near
            .and_then(|q| saddle_near(g, a, b, q))
            .unwrap_or_else(|| saddle(g, a, b));
        if saddle.1 >= 0.0 {
            break;
        }
        // no gap between them higher than one of the two: that one is no minimum (a
        // candidate whose minimum has just vanished, on the slope down to the other)
        let (ga, gb) = (m[j].1.gap, m[j + 1].1.gap);
        if saddle.1 <= ga.max(gb) + NO_PROMINENCE_M {
            return Err(if ga > gb { j } else { j + 1 });
        }
        zone.saddles.push((saddle.0, -saddle.1));
        zone.minima.push((m[j + 1].0, -m[j + 1].1.gap));
        j += 1;
    }
    Ok((zone, j))
}

/// The zone's right edge (place and slope of the gap there), from the last evaluation's
/// (`before`) when no other zone's minimum lies before it; minima the edge search stepped over
/// (a clear gap narrower than its step) join the zone, sharing nothing across the clear gap.
fn right_edge(
    m: &[(f64, Slice)],
    j: &mut usize,
    zone: &mut Zone,
    g: &dyn Fn(f64) -> f64,
    hi: f64,
    before: Option<(f64, f64)>,
) -> (f64, f64) {
    let next = m.get(*j + 1).map_or(f64::INFINITY, |c| c.0);
    let (mut right, mut slope_right) = edge(
        g,
        m[*j].0,
        1.0,
        hi,
        before.map(|b| b.1).filter(|&r| r < next),
    );
    while *j + 1 < m.len() && m[*j + 1].0 < right && zone.minima.len() < MAX_PATCHES {
        let (a, b) = (m[*j].0, m[*j + 1].0);
        let saddle = saddle(g, a, b);
        zone.saddles.push((saddle.0, (-saddle.1).max(0.0)));
        zone.minima.push((m[*j + 1].0, -m[*j + 1].1.gap));
        *j += 1;
        let (r, sr) = edge(g, m[*j].0, 1.0, hi, None);
        if r > right {
            (right, slope_right) = (r, sr);
        }
    }
    (right, slope_right)
}

/// The quadrature nodes of a zone from `left` to `right` into `nodes` (filled in place: they
/// are large): 8 Gauss points on each stretch between the edges and the `saddles` (the parts'
/// shares change slope at a saddle; none for the zone taken as one).
fn quadrature(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    iters: usize,
    saddles: &[(f64, f64)],
    (left, right): (f64, f64),
    nodes: &mut Nodes,
) {
    let sg = wheel.side.sign();
    let dy_ds = pose.axle.y.abs();
    let mut cuts: SmallVec<[f64; MAX_PATCHES + 1]> = SmallVec::new();
    cuts.push(left);
    cuts.extend(saddles.iter().map(|q| q.0.clamp(left, right)));
    cuts.push(right);
    for w2 in cuts.windows(2) {
        let (a, half) = (w2[0], 0.5 * (w2[1] - w2[0]));
        for (x, w) in GAUSS_X.iter().zip(GAUSS_W) {
            let s = a + half * (1.0 + x);
            let r = wheel.radius_m + wheel.profile.curve.z(s);
            let sl = slice_with(wheel, rail, pose, s, r, iters, |y| rail.z_dz(y));
            let inv = 1.0 / (1.0 + sl.rail_dz * sl.rail_dz).sqrt();
            let ddz = rail.eval(sl.y_rail).ddz;
            let e = if sl.rail_dz.is_finite() { -sl.gap } else { 0.0 };
            nodes.push(Node {
                s,
                e,
                e0: e,
                cos: normal_cosine(wheel, &sl, s),
                normal: Vector::new(0.0, -sg * sl.rail_dz * inv, inv),
                dy: w * half * dy_ds,
                r_m: r,
                rail: [sl.y_rail, sl.rail_z - rail.height_m, sl.rail_dz, ddz],
            });
        }
    }
}

/// The minima of a zone for [`patches`]: coordinate, vertical interpenetration, and the
/// cosine to the normal one.
fn minima_of(wheel: &Wheel, m: &[(f64, Slice)]) -> SmallVec<[(f64, f64, f64); MAX_PATCHES]> {
    m.iter()
        .map(|c| (c.0, -c.1.gap, normal_cosine(wheel, &c.1, c.0)))
        .collect()
}

/// The cosine that turns a slice's vertical interpenetration into the normal one: of the
/// steeper of the two surfaces there (equal where they are parallel, as at a minimum of the
/// gap; the smaller, not overstated, where they are not).
fn normal_cosine(wheel: &Wheel, sl: &Slice, s: f64) -> f64 {
    let w_dz = wheel.profile.curve.z_dz(s).1;
    let steeper = sl.rail_dz.abs().max(w_dz.abs());
    1.0 / (1.0 + steeper * steeper).sqrt()
}

/// The patches of one zone from its quadrature nodes, cut at the saddles and (with several
/// minima) whole (their interpenetration, and the zone's levels, raised by `shift.0`; each
/// cut node's by `shift.1[i]` more when given, and then the whole ones are not used), the
/// interpenetration gained beyond the nodes' edges if the zone was shifted (area, place and
/// normal of each edge's strip) and the minima (coordinate, vertical interpenetration, cosine
/// to the normal one).
#[allow(clippy::too_many_arguments)]
fn patches(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    iters: usize,
    zone: &Zone,
    (nodes, whole_nodes): (&[Node], &[Node]),
    (shift, node_shifts): (f64, Option<&[f64]>),
    edges: Option<&[(f64, f64, Vector); 2]>,
    minima: &[(f64, f64, f64)],
    out: &mut Points,
) {
    let n = zone.minima.len();
    // one or two minima (nearly always): the split in closed form
    let splitter = zone.splitter(shift);
    let split = |e: f64, s: f64, parts: &mut [f64; MAX_PATCHES]| splitter.parts(e, s, parts);
    let (lo, hi) = (wheel.profile.curve.y_min(), wheel.profile.curve.y_max());
    let mut area = [0.0f64; MAX_PATCHES];
    let mut moment = [0.0f64; MAX_PATCHES];
    let mut normal = [Vector::ZERO; MAX_PATCHES];
    let mut depth = [0.0f64; MAX_PATCHES];
    let mut parts = [0.0f64; MAX_PATCHES];
    // the zone as one (for the blend of several parts: see `blend`)
    let mut whole = blend::Whole::default();
    // where each part is deepest (interpenetration, place)
    let mut peak = [(0.0f64, 0.0f64); MAX_PATCHES];
    let uncut = node_shifts.is_none() && !whole_nodes.is_empty();
    for node in whole_nodes.iter().filter(|n| uncut && n.e0 > 0.0) {
        let e = node.e + shift;
        whole.add(e.max(0.0), node.dy, node.s, node.normal, node.cos);
    }
    for (i, node) in nodes.iter().enumerate().filter(|(_, n)| n.e0 > 0.0) {
        let e = node.e + shift + node_shifts.map_or(0.0, |d| d[i]);
        split(e, node.s, &mut parts);
        if !uncut {
            whole.add(e.max(0.0), node.dy, node.s, node.normal, node.cos);
        }
        for k in 0..n {
            if parts[k] * node.cos > depth[k] {
                depth[k] = parts[k] * node.cos;
                peak[k] = (e, node.s);
            }
            area[k] += parts[k] * node.dy;
            moment[k] += parts[k] * node.dy * node.s;
            normal[k] += node.normal * (parts[k] * node.dy);
        }
    }
    for &(strip, s, nrm) in edges.into_iter().flatten() {
        if !(strip > 0.0) {
            continue;
        }
        parts.fill(0.0);
        zone.distribute(strip, 0, n - 1, &mut parts);
        whole.add(strip, 1.0, s, nrm, 0.0);
        for k in 0..n {
            area[k] += parts[k];
            moment[k] += parts[k] * s;
            normal[k] += nrm * parts[k];
        }
    }
    for &(s, e, cos) in minima {
        split(e.max(0.0), s, &mut parts);
        whole.deepen(e.max(0.0) * cos);
        for k in 0..n {
            if parts[k] * cos > depth[k] {
                depth[k] = parts[k] * cos;
                peak[k] = (e.max(0.0), s);
            }
        }
    }
    // a common approach h raises every level of the zone by h: how much of it reaches each
    // part's depth (the split is piecewise linear: a small step gives the slope)
    let h = 1e-9;
    let raised = (n > 1).then(|| zone.splitter(shift + h));
    let mut made: SmallVec<[(ContactPoint, f64); MAX_PATCHES]> = SmallVec::new();
    for k in 0..n {
        if !(area[k] > 0.0 && depth[k] > 0.0) || out.len() + made.len() >= MAX_PATCHES {
            continue;
        }
        let s_c = (moment[k] / area[k]).clamp(lo, hi);
        let nrm = normal[k].normalize_or(Vector::Z);
        let sl = slice(wheel, rail, pose, s_c, iters);
        let mut p = zone_point(wheel, pose, &sl, s_c, nrm, depth[k], area[k]);
        if let Some(r) = &raised {
            let (e, s) = peak[k];
            let mut up = [0.0f64; MAX_PATCHES];
            split(e, s, &mut parts);
            r.parts(e + h, s, &mut up);
            p.approach_gain = ((up[k] - parts[k]) / h).clamp(0.0, 1.0);
        }
        made.push((p, blend::prominence(zone, shift, k)));
    }
    if made.len() > 1 && whole.area > 0.0 && whole.depth > 0.0 {
        let s_c = (whole.moment / whole.area).clamp(lo, hi);
        let sl = slice(wheel, rail, pose, s_c, iters);
        let nrm = whole.normal.normalize_or(Vector::Z);
        let z = zone_point(wheel, pose, &sl, s_c, nrm, whole.depth, whole.area);
        out.extend(blend::blended(z, &made, MAX_PATCHES - out.len()));
    } else {
        out.extend(made.into_iter().map(|(p, _)| p));
    }
}

/// The patch of one part of a zone: at wheel coordinate `s` (slice `sl`), mean normal `normal`,
/// depth `depth_m` and interpenetration area `area_m2`.
fn zone_point(
    wheel: &Wheel,
    pose: &WheelsetPose,
    sl: &Slice,
    s: f64,
    normal: Vector,
    depth_m: f64,
    area_m2: f64,
) -> ContactPoint {
    let sg = wheel.side.sign();
    let centre = pose.centre_m + pose.axle * (sg * (wheel.datum_m + s));
    let radial = sl.p - centre;
    let r = radial.length();
    let half_width = 0.75 * area_m2 / depth_m;
    ContactPoint {
        rail_point_m: Vector::new(sl.p.x, sl.p.y, sl.rail_z),
        wheel_point_m: sl.p,
        normal,
        gap_m: -depth_m,
        s_wheel_m: s,
        y_rail_m: sl.y_rail,
        y_track_m: sl.p.y,
        x_track_m: sl.p.x,
        contact_angle_rad: (-sg * normal.y).atan2(normal.z),
        rolling_radius_m: r,
        a_curv: 0.5 * (-normal).dot(radial / r).abs() / r,
        b_curv: depth_m / (half_width * half_width),
        approach_gain: 1.0,
        weight: 1.0,
    }
}
