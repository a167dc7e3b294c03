//! Flange climb of one wheelset under a slowly growing lateral force (quasi-static).
//!
//! A wheelset at a fixed angle of attack ψ (yaw towards the left rail, flange leading for
//! ψ > 0) rolls steadily at low speed on rigid straight track, loaded by `Q` at each journal
//! and pushed to the left by a force `H` at its centre. For each lateral shift `y` the steady
//! state is solved: axle height, roll and spin such that the wheels carry `2Q` together, with no
//! roll moment and no torque about the axle (a free wheelset); `H(y) = −ΣF_y` is what holds
//! it there. Under a force that grows slowly the wheelset follows `H(y)` as long as it rises;
//! past the largest `H` there is no equilibrium for a larger force: the flange climbs. That
//! largest force, and the left wheel's `Y/Q` there, are the climb point.
//!
//! **Nadal.** On the flanging wheel, one contact at angle γ carries a normal force `N` and a
//! tangential force `T = μ_e N` up the flange (a leading flange slides down the rail as it
//! rolls). The rail pushes the wheel sideways by `Y = N sin γ − T cos γ` and up by
//! `Q = N cos γ + T sin γ`, so `Y/Q = (tan γ − μ_e)/(1 + μ_e tan γ)`: largest at the flange's
//! largest angle, and smallest when the creep force is all lateral and saturated, `μ_e = μ`
//! (Nadal's limit). A climb Y/Q therefore lies above Nadal's limit, and approaches it from
//! above as the angle of attack grows and the lateral creepage saturates the flange contact;
//! at small angles of attack the flange's creep force is far from saturated (and shared with
//! the longitudinal creepage the rolling-radius difference of flange contact makes), so the
//! climb Y/Q is well above it. More friction lowers it.

use rapier3d_f64::math::Vector;

use super::{EquilibriumError, WheelsetOnRails};
use crate::contact::geometry::{Side, WheelsetPose};
use crate::contact::{Patch, WheelsetMotion};

/// The load case of a climb test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClimbCase {
    /// Vertical load at each journal \[N\].
    pub load_n: f64,
    /// Angle of attack: yaw of the wheelset towards the left (flanging) rail \[rad\].
    pub yaw_rad: f64,
    /// Forward speed \[m/s\] (creepages are referred to it exactly: no minimum rolling speed).
    pub speed_m_s: f64,
    /// Step of the lateral shift along the path \[m\].
    pub shift_step_m: f64,
    /// The lateral force stops growing here \[N\] (infinite: until the flange climbs).
    pub max_force_n: f64,
}

impl ClimbCase {
    /// A case at 5 m/s with 0.1 mm steps and no force limit.
    pub fn new(load_n: f64, yaw_rad: f64) -> Self {
        Self {
            load_n,
            yaw_rad,
            speed_m_s: 5.0,
            shift_step_m: 1e-4,
            max_force_n: f64::INFINITY,
        }
    }
}

/// One steady state of the climb path.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ClimbState {
    /// Lateral shift of the wheelset, to the left \[m\].
    pub shift_m: f64,
    /// Axle centre height \[m\].
    pub axle_height_m: f64,
    /// Roll angle \[rad\].
    pub roll_rad: f64,
    /// Angular velocity about the axle \[rad/s\].
    pub spin_rad_s: f64,
    /// The lateral force at the axle centre holding this shift, to the left \[N\].
    pub lateral_force_n: f64,
    /// Lateral force of each rail on its wheel, towards the track centre \[N\] (left, right).
    pub wheel_lateral_n: [f64; 2],
    /// Vertical force of each rail on its wheel \[N\] (left, right).
    pub wheel_vertical_n: [f64; 2],
    /// The left (flanging) wheel's derailment quotient Y/Q.
    pub y_q: f64,
    /// The left wheel's largest contact angle \[rad\].
    pub contact_angle_rad: f64,
    /// Rise of each wheel (its tread datum circle's centre) over its height at zero shift \[m\].
    pub wheel_lift_m: [f64; 2],
}

/// The result of a climb test.
#[derive(Clone, Debug, PartialEq)]
pub struct Climb {
    /// The steady states along the path, by growing shift (with the refined peak in place).
    pub path: Vec<ClimbState>,
    /// The state at the largest lateral force along the path.
    pub peak: ClimbState,
    /// Whether the flange climbed: the lateral force needed fell again past its peak (or the
    /// flange tip passed the rail's crown) below `max_force_n`, the right wheel still loaded.
    pub climbed: bool,
    /// Whether the largest lateral force is where the right wheel unloads (below 1 % of the
    /// load: the wheelset tips over it) rather than where the flange climbs: the climb Y/Q is
    /// then above the peak's, which is a lower bound.
    pub tipped: bool,
    /// Nadal's limit (tan γ − μ)/(1 + μ tan γ) at the wheel's largest flange angle.
    pub nadal_limit: f64,
    /// The left wheel's largest flange angle (profile) \[rad\].
    pub max_flange_angle_rad: f64,
}

impl Climb {
    /// The left wheel's largest contact angle up to the climb point (the peak) \[rad\]: a
    /// yawed flange may meet the rail below the profile's steepest angle.
    pub fn max_contact_angle_rad(&self) -> f64 {
        self.path
            .iter()
            .take_while(|s| s.shift_m <= self.peak.shift_m)
            .map(|s| s.contact_angle_rad)
            .fold(self.peak.contact_angle_rad, f64::max)
    }
}

/// Nadal's limit Y/Q for a flange angle `angle_rad` and friction coefficient `mu`.
pub fn nadal_limit(angle_rad: f64, mu: f64) -> f64 {
    let t = angle_rad.tan();
    (t - mu) / (1.0 + mu * t)
}

/// How far above arctan μ a contact angle must be to count as flange contact for Nadal's
/// criterion \[rad\] (15°). Nadal's limit is tan(γ − arctan μ): it goes through zero at
/// γ = arctan μ (16.7° at μ = 0.3) and is negative on the tread, where Y/Q over it means
/// nothing; 15° above it the limit is at least tan 15° ≈ 0.27 (a 70° flange at μ = 0.3: 1.34).
pub const NADAL_FLANGE_MARGIN_RAD: f64 = 15.0 * std::f64::consts::PI / 180.0;

/// Nadal's limit at contact angle `angle_rad` with friction `mu` where the contact is on the
/// flange (the angle at least [`NADAL_FLANGE_MARGIN_RAD`] above arctan μ); None elsewhere.
pub fn flange_nadal_limit(angle_rad: f64, mu: f64) -> Option<f64> {
    (angle_rad >= mu.atan() + NADAL_FLANGE_MARGIN_RAD).then(|| nadal_limit(angle_rad, mu))
}

/// Axle height, roll and spin of a steady state.
type Unknowns = [f64; 3];

impl WheelsetOnRails {
    /// The climb test (see the module documentation): the path of steady states from zero shift
    /// until the lateral force falls past its peak, the peak refined.
    pub fn flange_climb(&self, case: &ClimbCase) -> Result<Climb, EquilibriumError> {
        check(case)?;
        let flange = self.wheels[0].flange().ok_or(EquilibriumError::Invalid {
            what: "wheel profile without a flange: largest flange angle [rad]",
            value: 0.0,
        })?;
        // creepages referred to the real speed, however low
        let mut ws = self.clone();
        let floor = ws.model.min_rolling_speed_m_s().min(0.5 * case.speed_m_s);
        ws.model = ws.model.clone().with_min_rolling_speed_m_s(floor);
        let start = ws.loaded_contact(0.0, case.yaw_rad, case.load_n, case.speed_m_s)?;
        let r0 = 0.5 * (ws.radii_m[0] + ws.radii_m[1]);
        let mut x = ws.steady(case, 0.0, [start.z_m, start.roll_rad, case.speed_m_s / r0])?;
        let rest = ws.wheel_heights(case, 0.0, &x);
        let mut path = vec![ws.state(case, 0.0, &x, rest)];
        let (mut y, mut step) = (0.0, case.shift_step_m);
        let mut peak = 0usize;
        let mut climbed = false;
        while y < 0.08 {
            let next = y + step;
            if ws.climbed(next).is_some() {
                climbed = true;
                break;
            }
            match ws.steady(case, next, x) {
                Ok(v) => {
                    (x, y) = (v, next);
                    path.push(ws.state(case, y, &x, rest));
                    step = case.shift_step_m;
                }
                // a jump of the contact (the flange flank taking over from its root):
                // smaller steps towards it, then across it from fresh starts
                Err(_) if step > case.shift_step_m / 16.0 => {
                    step *= 0.5;
                    continue;
                }
                Err(e) => {
                    let (v, at) = ws.jump(case, y, x).ok_or(e)?;
                    (x, y) = (v, at);
                    path.push(ws.state(case, y, &x, rest));
                    step = case.shift_step_m;
                }
            }
            let last = path.len() - 1;
            if path[last].lateral_force_n > path[peak].lateral_force_n {
                peak = last;
            }
            if path[peak].lateral_force_n > case.max_force_n {
                break;
            }
            // past the peak by a fifth of it: the fold is behind
            let h = path[peak].lateral_force_n;
            if last > peak && h > 0.0 && path[last].lateral_force_n < 0.8 * h {
                climbed = true;
                break;
            }
        }
        if peak > 0 && peak + 1 < path.len() {
            path[peak] = ws.refine_peak(case, &path[peak - 1..=peak + 1], rest)?;
        }
        let peak_state = path[peak];
        let tipped = peak_state.wheel_vertical_n[1] < 0.01 * case.load_n;
        Ok(Climb {
            climbed: climbed && !tipped && peak_state.lateral_force_n <= case.max_force_n,
            tipped,
            peak: peak_state,
            path,
            nadal_limit: nadal_limit(flange.max_angle_rad, self.model.material().friction),
            max_flange_angle_rad: flange.max_angle_rad,
        })
    }

    /// Across a shift range without a steady state near the last one (the contact jumping
    /// along the profile): the first steady state within 2 mm past `y`, solved from the
    /// loaded contact there, and its shift.
    fn jump(&self, case: &ClimbCase, y: f64, x: Unknowns) -> Option<(Unknowns, f64)> {
        (1..=20).find_map(|k| {
            let at = y + k as f64 * case.shift_step_m;
            let c = self
                .loaded_contact(at, case.yaw_rad, case.load_n, case.speed_m_s)
                .ok()?;
            let v = self.steady(case, at, [c.z_m, c.roll_rad, x[2]]).ok()?;
            Some((v, at))
        })
    }

    /// The peak of H(y) between three path states (its neighbours either side) by golden
    /// section, each state solved from the middle one.
    fn refine_peak(
        &self,
        case: &ClimbCase,
        around: &[ClimbState],
        rest: [f64; 2],
    ) -> Result<ClimbState, EquilibriumError> {
        let mid = around[1];
        let guess = [mid.axle_height_m, mid.roll_rad, mid.spin_rad_s];
        // a shift without a steady state near the middle one counts as no force at all
        let at = |y: f64| -> Result<ClimbState, EquilibriumError> {
            Ok(match self.steady(case, y, guess) {
                Ok(x) => self.state(case, y, &x, rest),
                Err(_) => ClimbState {
                    lateral_force_n: f64::NEG_INFINITY,
                    ..mid
                },
            })
        };
        let (mut a, mut b) = (around[0].shift_m, around[2].shift_m);
        let g = 0.381_966_011_250_105;
        let mut best = mid;
        let (mut c, mut d) = (a + g * (b - a), b - g * (b - a));
        let (mut fc, mut fd) = (at(c)?, at(d)?);
        for _ in 0..24 {
            if fc.lateral_force_n > fd.lateral_force_n {
                (b, d, fd) = (d, c, fc);
                c = a + g * (b - a);
                fc = at(c)?;
            } else {
                (a, c, fc) = (c, d, fd);
                d = b - g * (b - a);
                fd = at(d)?;
            }
            if (b - a) < 1e-8 {
                break;
            }
        }
        for s in [fc, fd] {
            if s.lateral_force_n > best.lateral_force_n {
                best = s;
            }
        }
        Ok(best)
    }

    fn motion(case: &ClimbCase, pose: &WheelsetPose, spin: f64) -> WheelsetMotion {
        WheelsetMotion {
            velocity_m_s: Vector::new(case.speed_m_s, 0.0, 0.0),
            angular_velocity_rad_s: pose.axle * spin,
        }
    }

    fn climb_patches(&self, case: &ClimbCase, y: f64, x: &Unknowns) -> [Vec<Patch>; 2] {
        let pose = WheelsetPose::from_shift(y, x[0], x[1], case.yaw_rad);
        self.patches_moving(&pose, &Self::motion(case, &pose, x[2]), case.speed_m_s)
    }

    /// The residuals of a steady state: load carried, roll moment, torque about the axle.
    fn climb_residual(&self, case: &ClimbCase, y: f64, x: &Unknowns) -> [f64; 3] {
        let pose = WheelsetPose::from_shift(y, x[0], x[1], case.yaw_rad);
        let patches = self.climb_patches(case, y, x);
        let (mut fz, mut m) = (0.0, Vector::ZERO);
        for p in patches.iter().flatten() {
            fz += p.force_n.z;
            m += (p.point.wheel_point_m - pose.centre_m).cross(p.force_n) + p.moment_nm;
        }
        let a = pose.axle;
        let roll_axis = Vector::new(a.y, -a.x, 0.0).normalize();
        let q = case.load_n;
        let r0 = 0.5 * (self.radii_m[0] + self.radii_m[1]);
        [
            (fz - 2.0 * q) / q,
            m.dot(roll_axis) / (q * self.datum_m),
            m.dot(a) / (q * r0),
        ]
    }

    /// The steady state at shift `y` by Newton's method from `guess`.
    fn steady(
        &self,
        case: &ClimbCase,
        y: f64,
        guess: Unknowns,
    ) -> Result<Unknowns, EquilibriumError> {
        let mut x = guess;
        let mut r = self.climb_residual(case, y, &x);
        let norm = |r: &[f64; 3]| r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let h = [1e-8, 1e-8, 1e-7 * guess[2].abs().max(1.0)];
        for _ in 0..40 {
            if norm(&r) < 1e-9 {
                return Ok(x);
            }
            let mut jac = [[0.0; 3]; 3];
            for j in 0..3 {
                let mut xp = x;
                xp[j] += h[j];
                let rp = self.climb_residual(case, y, &xp);
                for i in 0..3 {
                    jac[i][j] = (rp[i] - r[i]) / h[j];
                }
            }
            let Some(dx) = solve3(jac, r.map(|v| -v)) else {
                break;
            };
            // limit the step (0.5 mm, 5 mrad, 5 % of the spin) and halve it until it helps
            let scale = (5e-4 / dx[0].abs().max(1e-300))
                .min(5e-3 / dx[1].abs().max(1e-300))
                .min(0.05 * x[2].abs().max(1.0) / dx[2].abs().max(1e-300))
                .min(1.0);
            let mut t = scale;
            let mut accepted = false;
            for _ in 0..30 {
                let xn = [x[0] + t * dx[0], x[1] + t * dx[1], x[2] + t * dx[2]];
                let rn = self.climb_residual(case, y, &xn);
                if norm(&rn) < norm(&r) {
                    (x, r, accepted) = (xn, rn, true);
                    break;
                }
                t *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        // a relative residual of 1e-5: 0.5 N in 50 kN
        if norm(&r) < 1e-5 {
            Ok(x)
        } else {
            Err(EquilibriumError::NoConvergence {
                shift_m: y,
                residual: norm(&r),
            })
        }
    }

    /// Heights of the two wheels' tread datum circle centres \[m\] (left, right).
    fn wheel_heights(&self, case: &ClimbCase, y: f64, x: &Unknowns) -> [f64; 2] {
        let pose = WheelsetPose::from_shift(y, x[0], x[1], case.yaw_rad);
        Side::BOTH.map(|s| pose.centre_m.z + pose.axle.z * s.sign() * self.datum_m)
    }

    fn state(&self, case: &ClimbCase, y: f64, x: &Unknowns, rest: [f64; 2]) -> ClimbState {
        let patches = self.climb_patches(case, y, x);
        let sum = |k: usize, f: fn(&Patch) -> f64| patches[k].iter().map(f).sum::<f64>();
        let fy = [sum(0, |p| p.force_n.y), sum(1, |p| p.force_n.y)];
        let fz = [sum(0, |p| p.force_n.z), sum(1, |p| p.force_n.z)];
        let heights = self.wheel_heights(case, y, x);
        let wheel_lateral_n = [-fy[0], fy[1]];
        ClimbState {
            shift_m: y,
            axle_height_m: x[0],
            roll_rad: x[1],
            spin_rad_s: x[2],
            lateral_force_n: -(fy[0] + fy[1]),
            wheel_lateral_n,
            wheel_vertical_n: fz,
            y_q: wheel_lateral_n[0] / fz[0].max(1e-9),
            contact_angle_rad: patches[0]
                .iter()
                .map(|p| p.point.contact_angle_rad)
                .fold(f64::NEG_INFINITY, f64::max),
            wheel_lift_m: [heights[0] - rest[0], heights[1] - rest[1]],
        }
    }
}

fn check(case: &ClimbCase) -> Result<(), EquilibriumError> {
    for (what, v, ok) in [
        ("load [N]", case.load_n, case.load_n > 0.0),
        ("yaw [rad]", case.yaw_rad, case.yaw_rad.abs() < 0.1),
        ("speed [m/s]", case.speed_m_s, case.speed_m_s > 0.0),
        (
            "shift step [m]",
            case.shift_step_m,
            case.shift_step_m > 1e-7 && case.shift_step_m < 1e-3,
        ),
        (
            "largest force [N]",
            case.max_force_n,
            case.max_force_n > 0.0,
        ),
    ] {
        if !(ok && (v.is_finite() || v == f64::INFINITY)) {
            return Err(EquilibriumError::Invalid { what, value: v });
        }
    }
    Ok(())
}

/// Solves a 3×3 linear system by Cramer's rule; `None` if singular.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&a);
    if !d.is_finite() || d.abs() < 1e-300 {
        return None;
    }
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut m = a;
        for i in 0..3 {
            m[i][k] = b[i];
        }
        *xk = det(&m) / d;
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nadal_is_defined_on_the_flange_only() {
        // tread (3°) and flange root near arctan μ: no limit, not a negative or tiny one
        assert_eq!(flange_nadal_limit(3f64.to_radians(), 0.3), None);
        assert_eq!(flange_nadal_limit(0.3f64.atan() + 0.01, 0.3), None);
        let l = flange_nadal_limit(0.3f64.atan() + NADAL_FLANGE_MARGIN_RAD, 0.3);
        assert!((l.expect("flange") - 15f64.to_radians().tan()).abs() < 1e-12);
        assert_eq!(
            flange_nadal_limit(70f64.to_radians(), 0.3),
            Some(nadal_limit(70f64.to_radians(), 0.3))
        );
    }

    #[test]
    fn nadal_limit_of_a_70_degree_flange() {
        // tan 70° = 2.7475: (2.7475 − 0.3)/(1 + 0.3 · 2.7475) = 2.4475/1.8243 = 1.3417
        assert!((nadal_limit(70f64.to_radians(), 0.3) - 1.3417).abs() < 1e-4);
        assert!((nadal_limit(70f64.to_radians(), 0.0) - 70f64.to_radians().tan()).abs() < 1e-12);
    }

    #[test]
    fn cramer_solves_a_known_system() {
        let x = solve3(
            [[2.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 4.0]],
            [3.0, 5.0, 5.0],
        )
        .expect("regular");
        for (v, e) in x.iter().zip([1.0, 1.0, 1.0]) {
            assert!((v - e).abs() < 1e-12);
        }
    }
}
