//! The undeformed gap around a contact point from the real wheel and rail profiles.

use crate::contact::geometry::{section, ContactPoint, PlacedRail, Wheel, WheelsetPose};

use super::{GapGrid, PressureError};

/// The undeformed gap around a contact point from the real profiles: the cross-section of wheel
/// and rail through the point turned into the contact's tangent plane (lateral coordinate along
/// the tangent, the gap along the normal), plus the wheel's curvature in the rolling direction,
/// `A x²`.
#[derive(Clone, Debug)]
pub struct ProfileGap {
    /// η of the first table entry \[m\].
    eta0: f64,
    /// Table step \[m\].
    deta: f64,
    /// Gap of the cross-section at η (NaN where one surface is missing), minus `g0`.
    table: Vec<f64>,
    a_curv: f64,
}

/// Table step of the cross-section's gap \[m\].
const SECTION_STEP_M: f64 = 2.5e-5;

impl ProfileGap {
    /// Samples the cross-section over ±30 mm of wheel profile around the point (0.05 mm apart)
    /// and tabulates the gap along the tangent: the lowest wheel surface over the highest rail
    /// surface at each lateral position (a rail edge that falls away, as a switch blade's,
    /// folds back under the tangent plane; the envelope keeps the surface that faces the wheel).
    pub fn new(
        wheel: &Wheel,
        rail: &PlacedRail,
        pose: &WheelsetPose,
        point: &ContactPoint,
    ) -> Self {
        let (ty, tz, c) = tangent(point);
        let (ny_, nz_) = (-tz, ty);
        let half = 0.03;
        let samples = section(
            wheel,
            rail,
            pose,
            point.s_wheel_m - half,
            point.s_wheel_m + half,
            1201,
        );
        let to_plane = |y: f64, z: f64| {
            let (dy, dz) = (y - c.y, z - c.z);
            (dy * ty + dz * tz, dy * ny_ + dz * nz_)
        };
        let wheel_pts: Vec<(f64, f64)> = samples.iter().map(|(p, _)| to_plane(p.y, p.z)).collect();
        let rail_pts: Vec<(f64, f64)> = samples.iter().map(|(p, rz)| to_plane(p.y, *rz)).collect();
        let deta = SECTION_STEP_M;
        let n = (2.0 * half / deta) as usize + 1;
        let eta0 = -half;
        // envelopes of the two polylines on the table: min of the wheel, max of the rail
        let envelope = |pts: &[(f64, f64)], lower: bool| -> Vec<f64> {
            let mut out = vec![f64::NAN; n];
            for w in pts.windows(2) {
                let ((e0, z0), (e1, z1)) = (w[0], w[1]);
                let (a, b) = if e0 <= e1 { (e0, e1) } else { (e1, e0) };
                // the table entries a ≤ e ≤ b (positions clamped to the table: the casts
                // saturate, and a NaN position gives none)
                let (fa, fb) = ((a - eta0) / deta, (b - eta0) / deta);
                if !(fb >= 0.0 && fa <= (n - 1) as f64) {
                    continue;
                }
                let i0 = fa.max(0.0) as usize;
                let i0 = if (i0 as f64) < fa { i0 + 1 } else { i0 };
                let i1 = (fb as usize).min(n - 1);
                if i0 > i1 {
                    continue;
                }
                let slope = if e1 == e0 { 0.0 } else { (z1 - z0) / (e1 - e0) };
                for (i, v) in out[i0..=i1].iter_mut().enumerate() {
                    let e = eta0 + (i0 + i) as f64 * deta;
                    let z = if e1 == e0 {
                        z0.min(z1)
                    } else {
                        z0 + slope * (e - e0)
                    };
                    if v.is_nan() || (lower && z < *v) || (!lower && z > *v) {
                        *v = z;
                    }
                }
            }
            out
        };
        let wz = envelope(&wheel_pts, true);
        let rz = envelope(&rail_pts, false);
        let mut table: Vec<f64> = wz.iter().zip(&rz).map(|(w, r)| w - r).collect();
        let i0 = ((0.0 - eta0) / deta).round() as usize;
        let g0 = table
            .get(i0)
            .copied()
            .filter(|v| v.is_finite())
            .unwrap_or(0.0);
        table.iter_mut().for_each(|v| *v -= g0);
        Self {
            eta0,
            deta,
            table,
            a_curv: point.a_curv.max(1e-6),
        }
    }

    /// The cross-section's gap at lateral position `y` of the tangent plane, relative to the
    /// contact point's (None outside the sampled section).
    pub fn lateral(&self, y: f64) -> Option<f64> {
        let f = (y - self.eta0) / self.deta;
        if !(f >= 0.0) {
            return None;
        }
        let i = f.floor() as usize;
        if i + 1 >= self.table.len() {
            return None;
        }
        let t = f - i as f64;
        let v = self.table[i] + t * (self.table[i + 1] - self.table[i]);
        v.is_finite().then_some(v)
    }

    /// The gap at (x, y) \[m\] (large outside the sampled section).
    pub fn at(&self, x: f64, y: f64, outside: f64) -> f64 {
        self.lateral(y).unwrap_or(outside) + self.a_curv * x * x
    }

    /// The lateral range around the point where the section's gap stays below `reach_m`
    /// (at most ±25 mm), and the half length in x where `A x²` reaches it.
    pub fn extent(&self, reach_m: f64, step: f64) -> ((f64, f64), f64) {
        let mut lo = 0.0;
        while let Some(g) = self.lateral(lo - step) {
            if g > reach_m || lo < -0.025 {
                break;
            }
            lo -= step;
        }
        let mut hi = 0.0;
        while let Some(g) = self.lateral(hi + step) {
            if g > reach_m || hi > 0.025 {
                break;
            }
            hi += step;
        }
        ((lo, hi), (reach_m / self.a_curv).sqrt())
    }

    /// A grid of `h` elements over x ∈ ±`x_half`, y ∈ `y_range` (whole elements, at least 4 × 4,
    /// an even number along x). The gap `lateral(y) + A x²` is mirrored in x bit for bit, so
    /// the solver works on half the grid ([`GapGrid::is_mirrored_in_x`]).
    pub fn grid(&self, x_half: f64, y_range: (f64, f64), h: f64, outside: f64) -> GapGrid {
        let nx = ((2.0 * x_half / h).ceil() as usize).max(4);
        let nx = nx + nx % 2;
        let ny = (((y_range.1 - y_range.0) / h).ceil() as usize).max(4);
        let ymid = 0.5 * (y_range.0 + y_range.1);
        let mut grid = GapGrid::from_fn(nx, ny, h, h, |_, _| 0.0);
        grid.y0 += ymid;
        // the section's gap once per column, the rolling direction's parabola once per row
        let lateral: Vec<f64> = (0..ny)
            .map(|iy| self.lateral(grid.centre(0, iy).1).unwrap_or(outside))
            .collect();
        for ix in 0..nx {
            let x = grid.centre(ix.min(nx - 1 - ix), 0).0;
            let ax2 = self.a_curv * x * x;
            for (g, l) in grid.gap_m[ix * ny..(ix + 1) * ny].iter_mut().zip(&lateral) {
                *g = l + ax2;
            }
        }
        grid
    }
}

/// The gap grid of `h` elements over the region around the point where the undeformed gap is
/// below `reach_m` (see [`ProfileGap`]), with one element of margin on each side.
pub fn gap_from_profiles(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    point: &ContactPoint,
    reach_m: f64,
    h: f64,
) -> Result<GapGrid, PressureError> {
    check_element(h)?;
    if !(reach_m.is_finite() && reach_m > 0.0) {
        return Err(PressureError::Invalid {
            what: "reach [m]",
            value: reach_m,
        });
    }
    let g = ProfileGap::new(wheel, rail, pose, point);
    let ((lo, hi), xh) = g.extent(reach_m, 0.25 * h);
    Ok(g.grid(xh + h, (lo - h, hi + h), h, 10.0 * reach_m))
}

pub(super) fn check_element(h: f64) -> Result<(), PressureError> {
    if h.is_finite() && h > 1e-6 && h < 0.01 {
        Ok(())
    } else {
        Err(PressureError::Invalid {
            what: "element size [m]",
            value: h,
        })
    }
}

/// Lateral tangent (y, z components) of a contact point's tangent plane, and its origin.
pub(super) fn tangent(point: &ContactPoint) -> (f64, f64, rapier3d_f64::math::Vector) {
    let n = point.normal;
    let ln = (n.y * n.y + n.z * n.z).sqrt().max(1e-12);
    (n.z / ln, -n.y / ln, point.rail_point_m)
}
