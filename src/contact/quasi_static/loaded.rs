//! Force-controlled contact: the axle height and roll at which each wheel carries a given load.

use super::{EquilibriumError, LoadedContact, WheelsetOnRails};
use crate::contact::geometry::WheelsetPose;
use crate::contact::Patch;

impl WheelsetOnRails {
    /// Force-controlled contact: the axle height and roll at which the vertical force on each
    /// wheel equals `load_n` \[N\], at lateral shift `y_m`, yaw `yaw_rad`, forward speed `speed_m_s`.
    pub fn loaded_contact(
        &self,
        y_m: f64,
        yaw_rad: f64,
        load_n: f64,
        speed_m_s: f64,
    ) -> Result<LoadedContact, EquilibriumError> {
        for (what, v) in [
            ("load [N]", load_n),
            ("lateral shift [m]", y_m),
            ("yaw [rad]", yaw_rad),
            ("speed [m/s]", speed_m_s),
        ] {
            if !v.is_finite() {
                return Err(EquilibriumError::Invalid { what, value: v });
            }
        }
        if load_n <= 0.0 {
            return Err(EquilibriumError::Invalid {
                what: "load [N]",
                value: load_n,
            });
        }
        let rigid = self.rigid_contact(y_m, yaw_rad)?;
        // first guess: Hertz approach of the load at the rigid contact points
        let d0 = rigid
            .points
            .iter()
            .map(|p| {
                let g = self.model.hertz_geometry(p);
                g.at_load(load_n).approach_m / p.normal.z.max(0.2)
            })
            .fold(0.0, f64::max);
        let start = (rigid.z_m - d0, rigid.roll_rad);
        let residual = |p: &WheelsetPose| {
            let patches = self.patches(p, speed_m_s);
            let fz = |ps: &Vec<Patch>| ps.iter().map(|q| q.force_n.z).sum::<f64>();
            Some([
                (fz(&patches[0]) - load_n) / load_n,
                (fz(&patches[1]) - load_n) / load_n,
            ])
        };
        let (z, phi) = match self.newton(y_m, yaw_rad, start, 1e-10, residual) {
            Ok(v) => v,
            // Newton fails where the forces are not smooth in (z, roll), e.g. while a flange
            // patch takes over from a flange-root patch: nested bisection there
            Err(_) => self.bisect_loads(y_m, yaw_rad, load_n, speed_m_s, start)?,
        };
        let pose = WheelsetPose::from_shift(y_m, z, phi, yaw_rad);
        Ok(LoadedContact {
            z_m: z,
            roll_rad: phi,
            patches: self.patches(&pose, speed_m_s),
        })
    }

    /// Force-controlled contact by nested bisection: for each roll the height at which the two
    /// wheels carry twice the load together, and the roll at which they carry it equally.
    /// Robust to jumps of the contact forces.
    fn bisect_loads(
        &self,
        y_m: f64,
        yaw_rad: f64,
        load_n: f64,
        speed_m_s: f64,
        start: (f64, f64),
    ) -> Result<(f64, f64), EquilibriumError> {
        let loads = |z: f64, phi: f64| {
            let p = self.patches(&WheelsetPose::from_shift(y_m, z, phi, yaw_rad), speed_m_s);
            let fz = |ps: &Vec<Patch>| ps.iter().map(|q| q.force_n.z).sum::<f64>();
            (fz(&p[0]), fz(&p[1]))
        };
        let height = |phi: f64| {
            let (mut lo, mut hi) = (start.0 - 5e-3, start.0 + 5e-3);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                let (l, r) = loads(mid, phi);
                if l + r > 2.0 * load_n {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        };
        let share = |phi: f64| {
            let z = height(phi);
            let (l, r) = loads(z, phi);
            (l - r, z)
        };
        let (mut lo, mut hi) = (start.1 - 0.02, start.1 + 0.02);
        let (flo, fhi) = (share(lo).0, share(hi).0);
        if flo.signum() == fhi.signum() {
            return Err(EquilibriumError::NoConvergence {
                shift_m: y_m,
                residual: flo.abs().min(fhi.abs()) / load_n,
            });
        }
        let rising = fhi > flo;
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if (share(mid).0 > 0.0) == rising {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let phi = 0.5 * (lo + hi);
        let (d, z) = share(phi);
        if d.abs() > 1e-3 * load_n {
            return Err(EquilibriumError::NoConvergence {
                shift_m: y_m,
                residual: d.abs() / load_n,
            });
        }
        Ok((z, phi))
    }
}
