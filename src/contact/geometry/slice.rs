//! One slice of the wheel (a circle of its surface of revolution) over the rail: its candidate
//! point and vertical gap; Brent's minimisation of the gap along the wheel; a contact point
//! from a refined slice.

use rapier3d_f64::math::Vector;

use super::{ContactPoint, PlacedRail, Wheel, WheelsetPose};

/// Evaluation of one wheel slice.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Slice {
    /// Vertical gap between the slice's candidate point and the rail below it \[m\].
    pub(crate) gap: f64,
    /// The slice's candidate point on the wheel, local track frame \[m\].
    pub(crate) p: Vector,
    /// Rail profile coordinate under it \[m\].
    pub(crate) y_rail: f64,
    /// Height of the rail surface there \[m\].
    pub(crate) rail_z: f64,
    /// Slope of the rail surface there, dz/dy in the rail profile's coordinates.
    pub(crate) rail_dz: f64,
}

/// A yawed slice's candidate point is taken at the bottom of its circle when the normal's
/// point lies closer to it than this along the circle \[m\] (r ψ tan γ: on the tread at the yaw
/// of straight running).
pub(crate) const SLICE_SHIFT_M: f64 = 1e-5;

/// A slice's candidate point is converged when a fixed-point iteration moves it by less than
/// this \[m\].
pub(crate) const SLICE_TOLERANCE_M: f64 = 1e-9;

/// The candidate point of the wheel slice at `s`: the point of the slice circle lowest in the
/// direction of the rail normal below it, and its vertical gap to the rail. Fixed-point
/// iterations from the lowest point in the vertical, to [`SLICE_TOLERANCE_M`] or at most
/// `iters` (for a square axle every slice point has the same y and the first is exact; for a
/// yawed one each iteration moves the point along the circle by r ψ tan γ and the next one
/// changes it by that times ψ and the rail's curvature: two or three converge). On a flat
/// rail (slope below 0.1) one correction with the rail to first order is exact to 1e-8 m in
/// place and far below that in gap; a move below [`SLICE_SHIFT_M`] is left out.
#[inline]
pub(crate) fn slice(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    s: f64,
    iters: usize,
) -> Slice {
    let r = wheel.radius_m + wheel.profile.curve.z(s);
    slice_with(wheel, rail, pose, s, r, iters, |y| rail.z_dz(y))
}

/// [`slice()`] for a slice circle of radius `r` \[m\] with the rail's surface (height and slope
/// in profile coordinates, without the placement's height) from `rail_at`: the profile itself,
/// or an expansion of it about an earlier evaluation (the zone's drift reuse).
#[inline(always)]
pub(crate) fn slice_with(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    s: f64,
    r: f64,
    iters: usize,
    rail_at: impl Fn(f64) -> (f64, f64),
) -> Slice {
    let sg = wheel.side.sign();
    let a = pose.axle;
    let centre = pose.centre_m + a * (sg * (wheel.datum_m + s));
    // first the lowest point in the vertical: d = ẑ − (ẑ·a) a, |d|² = 1 − a_z²
    let inv_len = 1.0 / (1.0 - a.z * a.z).max(1e-24).sqrt();
    let mut p = centre - (Vector::Z - a * a.z) * (r * inv_len);
    let mut yr = rail.y_rail(p.y);
    let (mut rz, mut rdz) = rail_at(yr);
    for _ in 1..iters.max(1) {
        // the point's move along the circle, r ψ tan γ: below 10 µm it is left out (the gap
        // changes by its square over the radius, 1e-10 m)
        if r * (a.x * rdz).abs() < SLICE_SHIFT_M {
            break;
        }
        let inv = 1.0 / (1.0 + rdz * rdz).sqrt();
        let n = Vector::new(0.0, -sg * rdz * inv, inv);
        let d = n - a * n.dot(a);
        let len = d.length();
        if len < 1e-12 {
            break;
        }
        let q = centre - d * (r / len);
        if rdz.abs() < 0.1 {
            // a flat contact (below 6°): the point moves along the circle by r ψ tan γ and
            // across by ψ times that (µm), where the rail is its tangent to 1e-12 m; the
            // next correction would move it by 1e-8 m: one step, the rail to first order
            let dy = rail.y_rail(q.y) - yr;
            rz += rdz * dy;
            yr += dy;
            p = q;
            break;
        }
        // converged: the point moves by less than a nanometre (the gap by far less)
        let done = (q.x - p.x).abs() < SLICE_TOLERANCE_M && (q.y - p.y).abs() < SLICE_TOLERANCE_M;
        p = q;
        yr = rail.y_rail(p.y);
        (rz, rdz) = rail_at(yr);
        if done {
            break;
        }
    }
    let rz = rz + rail.height_m;
    Slice {
        gap: p.z - rz,
        p,
        y_rail: yr,
        rail_z: rz,
        rail_dz: rdz,
    }
}

/// The cross-section of wheel and rail: for `n` wheel profile coordinates evenly from `s0` to
/// `s1`, the wheel's point of that slice (the candidate point of the contact search, local
/// track frame) and the height of the rail surface under it \[m\]. Used to build the undeformed
/// gap of a patch from the real profiles ([`crate::contact::normal::half_space`]).
pub fn section(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    s0: f64,
    s1: f64,
    n: usize,
) -> Vec<(Vector, f64)> {
    let iters = iterations(pose);
    let (lo, hi) = (wheel.profile.curve.y_min(), wheel.profile.curve.y_max());
    (0..n.max(2))
        .map(|i| s0 + (s1 - s0) * i as f64 / (n.max(2) - 1) as f64)
        .filter(|s| *s >= lo && *s <= hi)
        .map(|s| {
            let sl = slice(wheel, rail, pose, s, iters);
            (sl.p, sl.rail_z)
        })
        .collect()
}

/// Fixed-point iterations a slice may take: one for a square axle (exact), at most eight for a
/// yawed one (they stop at [`SLICE_TOLERANCE_M`]).
pub(crate) fn iterations(pose: &WheelsetPose) -> usize {
    if pose.axle.x.abs() < 1e-9 {
        1
    } else {
        8
    }
}

/// Brent's minimisation on [a, b] of the first of `f`'s values (the second is carried along):
/// the minimum's place and `f` there, to `tol` or after `max_iter` steps.
pub(crate) fn brent<T: Copy>(
    f: impl Fn(f64) -> (f64, T),
    mut a: f64,
    mut b: f64,
    tol: f64,
    max_iter: usize,
) -> (f64, (f64, T)) {
    let golden = 0.381_966_011_250_105;
    let mut x = 0.5 * (a + b);
    let mut fx = f(x);
    let (mut w, mut v) = (x, x);
    let (mut fw, mut fv) = (fx.0, fx.0);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    for _ in 0..max_iter {
        let m = 0.5 * (a + b);
        if (x - m).abs() <= 2.0 * tol - 0.5 * (b - a) {
            break;
        }
        let mut use_golden = true;
        if e.abs() > tol {
            let r = (x - w) * (fx.0 - fv);
            let q0 = (x - v) * (fx.0 - fw);
            let mut p = (x - v) * q0 - (x - w) * r;
            let mut q = 2.0 * (q0 - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                use_golden = false;
            }
        }
        if use_golden {
            e = if x < m { b - x } else { a - x };
            d = golden * e;
        }
        let u = if d.abs() >= tol {
            x + d
        } else {
            x + tol.copysign(d)
        };
        let fu = f(u);
        if fu.0 <= fx.0 {
            if u < x {
                b = x;
            } else {
                a = x;
            }
            v = w;
            fv = fw;
            w = x;
            fw = fx.0;
            x = u;
            fx = fu;
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu.0 <= fw || w == x {
                v = w;
                fv = fw;
                w = u;
                fw = fu.0;
            } else if fu.0 <= fv || v == x || v == w {
                v = u;
                fv = fu.0;
            }
        }
    }
    (x, fx)
}

pub(crate) fn make_point(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    sl: &Slice,
    s: f64,
) -> ContactPoint {
    let sg = wheel.side.sign();
    let a = pose.axle;
    let centre = pose.centre_m + a * (sg * (wheel.datum_m + s));
    let radial = sl.p - centre;
    let r = radial.length();
    let wp = wheel.profile.curve.eval(s);
    let rp = rail.eval(sl.y_rail);
    // rail normal in the track frame: up, leaning to where the rail surface falls
    let inv = 1.0 / (1.0 + rp.dz * rp.dz).sqrt();
    let normal = Vector::new(0.0, -sg * rp.dz * inv, inv);
    // curvatures: convex positive
    let cube = |x: f64| x * x.sqrt();
    let k_wheel_lat = -wp.ddz / cube(1.0 + wp.dz * wp.dz);
    let k_rail_lat = -rp.ddz / cube(1.0 + rp.dz * rp.dz);
    let cos_psi = (-normal).dot(radial / r).abs();
    let k_wheel_roll = cos_psi / r;
    let rail_point = Vector::new(sl.p.x, sl.p.y, sl.rail_z);
    ContactPoint {
        rail_point_m: rail_point,
        wheel_point_m: sl.p,
        normal,
        // the vertical gap at the point of parallel tangents, projected on the normal
        gap_m: sl.gap * normal.z,
        s_wheel_m: s,
        y_rail_m: sl.y_rail,
        y_track_m: sl.p.y,
        x_track_m: sl.p.x,
        contact_angle_rad: (-sg * normal.y).atan2(normal.z),
        rolling_radius_m: r,
        a_curv: 0.5 * k_wheel_roll,
        b_curv: 0.5 * (k_wheel_lat + k_rail_lat),
        approach_gain: 1.0,
        weight: 1.0,
    }
}
