//! Rigid contact: both wheels touching their rails with zero gap, and the rolling-radius
//! difference it gives.

use super::{EquilibriumError, RigidContact, WheelsetOnRails};
use crate::contact::geometry::{self, ContactPoint, Side, WheelsetPose};

impl WheelsetOnRails {
    fn min_gaps(&self, pose: &WheelsetPose) -> Option<[ContactPoint; 2]> {
        let l = geometry::min_gap(
            &self.wheel(Side::Left),
            &self.rail(Side::Left),
            pose,
            self.model.search(),
        )?;
        let r = geometry::min_gap(
            &self.wheel(Side::Right),
            &self.rail(Side::Right),
            pose,
            self.model.search(),
        )?;
        Some([l, r])
    }

    /// Newton's method on (z, roll) for two residuals.
    pub(super) fn newton(
        &self,
        y: f64,
        yaw: f64,
        start: (f64, f64),
        tol: f64,
        residual: impl Fn(&WheelsetPose) -> Option<[f64; 2]>,
    ) -> Result<(f64, f64), EquilibriumError> {
        let (mut z, mut phi) = start;
        let pose = |z: f64, phi: f64| WheelsetPose::from_shift(y, z, phi, yaw);
        let mut r = residual(&pose(z, phi)).ok_or(EquilibriumError::NoContact {
            side: Side::Left,
            shift_m: y,
        })?;
        for _ in 0..60 {
            let norm = r[0].abs().max(r[1].abs());
            if norm < tol {
                return Ok((z, phi));
            }
            let (hz, hp) = (1e-7, 1e-7);
            let rz = residual(&pose(z + hz, phi)).ok_or(EquilibriumError::NoContact {
                side: Side::Left,
                shift_m: y,
            })?;
            let rp = residual(&pose(z, phi + hp)).ok_or(EquilibriumError::NoContact {
                side: Side::Left,
                shift_m: y,
            })?;
            let j = [
                [(rz[0] - r[0]) / hz, (rp[0] - r[0]) / hp],
                [(rz[1] - r[1]) / hz, (rp[1] - r[1]) / hp],
            ];
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if det.abs() < 1e-300 || !det.is_finite() {
                break;
            }
            let dz = -(j[1][1] * r[0] - j[0][1] * r[1]) / det;
            let dp = -(-j[1][0] * r[0] + j[0][0] * r[1]) / det;
            // limit and line-search
            let scale = (1e-3 / dz.abs().max(1e-300))
                .min(5e-3 / dp.abs().max(1e-300))
                .min(1.0);
            let mut step = scale;
            let mut accepted = false;
            for _ in 0..30 {
                let (zn, pn) = (z + step * dz, phi + step * dp);
                if let Some(rn) = residual(&pose(zn, pn)) {
                    if rn[0].abs().max(rn[1].abs()) < norm {
                        z = zn;
                        phi = pn;
                        r = rn;
                        accepted = true;
                        break;
                    }
                }
                step *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        let norm = r[0].abs().max(r[1].abs());
        if norm < tol * 100.0 {
            Ok((z, phi))
        } else {
            Err(EquilibriumError::NoConvergence {
                shift_m: y,
                residual: norm,
            })
        }
    }

    /// Rigid contact (both wheels touching with zero gap) at lateral shift `y_m` (positive to
    /// the left) and yaw `yaw_rad`.
    pub fn rigid_contact(&self, y_m: f64, yaw_rad: f64) -> Result<RigidContact, EquilibriumError> {
        if let Some((side, beyond_m)) = self.climbed(y_m) {
            return Err(EquilibriumError::Climbed {
                side,
                shift_m: y_m,
                beyond_m,
            });
        }
        let start = (0.5 * (self.radii_m[0] + self.radii_m[1]), 0.0);
        let (z, phi) = match self.newton(y_m, yaw_rad, start, 1e-11, |p| {
            self.min_gaps(p).map(|g| [g[0].gap_m, g[1].gap_m])
        }) {
            Ok(v) => v,
            // the deepest point jumps where two points touch at once: bisection there
            Err(_) => self.bisect_rigid(y_m, yaw_rad, start)?,
        };
        let points = self
            .min_gaps(&WheelsetPose::from_shift(y_m, z, phi, yaw_rad))
            .ok_or(EquilibriumError::NoContact {
                side: Side::Left,
                shift_m: y_m,
            })?;
        Ok(RigidContact {
            z_m: z,
            roll_rad: phi,
            points,
        })
    }

    /// Rolling-radius difference `r_left − r_right` at lateral shift `y_m` (rigid contact) \[m\].
    pub fn rolling_radius_difference(&self, y_m: f64) -> Result<f64, EquilibriumError> {
        let c = self.rigid_contact(y_m, 0.0)?;
        Ok(c.points[0].rolling_radius_m - c.points[1].rolling_radius_m)
    }

    /// Rolling-radius difference `r_left − r_right` at lateral shift `y_m` with the wheelset's
    /// roll left out: each wheel's contact is the minimum of its own vertical gap with the axle
    /// level \[m\]. This is the simplification the EN 15302 benchmark's Δr functions agree with
    /// (see `tests/contact_reference.rs`); the roll of rigid contact
    /// ([`WheelsetOnRails::rolling_radius_difference`]) is the exact geometry.
    pub fn rolling_radius_difference_without_roll(
        &self,
        y_m: f64,
    ) -> Result<f64, EquilibriumError> {
        if !y_m.is_finite() {
            return Err(EquilibriumError::Invalid {
                what: "lateral shift [m]",
                value: y_m,
            });
        }
        let r0 = 0.5 * (self.radii_m[0] + self.radii_m[1]);
        let pose = WheelsetPose::from_shift(y_m, r0, 0.0, 0.0);
        let point = |side: Side| {
            geometry::min_gap(
                &self.wheel(side),
                &self.rail(side),
                &pose,
                self.model.search(),
            )
            .ok_or(EquilibriumError::NoContact { side, shift_m: y_m })
        };
        Ok(point(Side::Left)?.rolling_radius_m - point(Side::Right)?.rolling_radius_m)
    }

    /// Rigid contact by nested bisection: for each roll the heights at which each wheel just
    /// touches, and the roll at which the two agree. Robust to jumps of the contact point.
    fn bisect_rigid(
        &self,
        y_m: f64,
        yaw_rad: f64,
        start: (f64, f64),
    ) -> Result<(f64, f64), EquilibriumError> {
        let touch = |side: Side, phi: f64| -> Option<f64> {
            let (mut lo, mut hi) = (start.0 - 0.03, start.0 + 0.03);
            for _ in 0..64 {
                let mid = 0.5 * (lo + hi);
                let pose = WheelsetPose::from_shift(y_m, mid, phi, yaw_rad);
                let g = geometry::min_gap(
                    &self.wheel(side),
                    &self.rail(side),
                    &pose,
                    self.model.search(),
                )?
                .gap_m;
                if g > 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            Some(0.5 * (lo + hi))
        };
        let none = EquilibriumError::NoContact {
            side: Side::Left,
            shift_m: y_m,
        };
        let diff = |phi: f64| -> Result<(f64, f64), EquilibriumError> {
            let (l, r) = (
                touch(Side::Left, phi).ok_or(none.clone())?,
                touch(Side::Right, phi).ok_or(none.clone())?,
            );
            Ok((l - r, l.max(r)))
        };
        let (mut lo, mut hi) = (start.1 - 0.03, start.1 + 0.03);
        let (dlo, dhi) = (diff(lo)?.0, diff(hi)?.0);
        if dlo.signum() == dhi.signum() {
            return Err(EquilibriumError::NoConvergence {
                shift_m: y_m,
                residual: dlo.abs().min(dhi.abs()),
            });
        }
        let rising = dhi > dlo;
        for _ in 0..64 {
            let mid = 0.5 * (lo + hi);
            if (diff(mid)?.0 > 0.0) == rising {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let phi = 0.5 * (lo + hi);
        let (d, z) = diff(phi)?;
        if d.abs() > 1e-8 {
            return Err(EquilibriumError::NoConvergence {
                shift_m: y_m,
                residual: d.abs(),
            });
        }
        Ok((z, phi))
    }
}
