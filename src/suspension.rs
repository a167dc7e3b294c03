//! Suspension force elements: 3-D spring–dampers between two bodies, linear, with optional
//! bump stops per axis.
//!
//! An element joins a point of a parent body and a point of a child body that coincide at rest.
//! Its axes are fixed in the parent body's frame. With `R` the rotation of the element axes in
//! the world, `p_c` the child's attachment point and `p_p` the parent's (both in the world):
//!
//! * deflection `d = Rᵀ (p_c − p_p)` \[m\],
//! * deflection rate `ḋ = Rᵀ (v_c(p_c) − v_p(p_c))` [m/s] — the exact time derivative of `d`,
//!   where `v_b(p)` is the velocity of the material point of body `b` at `p`,
//! * force on the parent `f = K d + C ḋ − F₀` (element axes) \[N\], applied at `p_c`, and the
//!   opposite force on the child at the same point.
//!
//! `F₀` is the preload: the force on the child at zero deflection, chosen so that the vehicle
//! starts in static equilibrium (see [`crate::analytical::LinearModel::static_preloads`]).
//! Applying both forces at `p_c` makes the pair collinear, so the element conserves angular
//! momentum, and with `C = 0` it derives from the potential `V = ½ dᵀ K d − F₀ · d`, so it
//! conserves energy (up to the integrator's bounded error).
//!
//! **Bump stops** ([`BumpStop`]): along an axis, free play `c` either side of the rest
//! geometry, then a stiffness `k_s`: `f_s(d) = k_s (d − c)` for `d > c`, `k_s (d + c)` for
//! `d < −c`, zero between (added to `f`), with potential `½ k_s (|d| − c)²` beyond the play.
//! The linear model ([`crate::analytical`]) and the static preloads take the stops open: a stop
//! the static load closes is not supported (its play must exceed the static deflection, zero
//! with a preloaded start).

use rapier3d_f64::dynamics::{RigidBody, RigidBodyHandle, RigidBodySet};
use rapier3d_f64::math::{Rotation, Vector};

/// A piecewise-linear characteristic along one axis of an element: force against deflection
/// (a progressive spring) or against deflection rate (a damper with blow-off), linear between
/// its points and along its end segments beyond them, through (0, 0): the force relative to
/// the rest geometry, the preload added as for a linear element. The linear model takes its
/// slope at zero (the mean of the two segments meeting there).
#[derive(Clone, Debug, PartialEq)]
pub struct Characteristic {
    points: Vec<(f64, f64)>,
}

impl Characteristic {
    /// A characteristic through `points` (x, force): at least two, finite, x strictly
    /// increasing, one of them (0, 0). The error says which rule failed.
    pub fn new(points: Vec<(f64, f64)>) -> Result<Self, String> {
        if points.len() < 2 {
            return Err("needs at least two points".into());
        }
        if let Some(p) = points
            .iter()
            .find(|p| !(p.0.is_finite() && p.1.is_finite()))
        {
            return Err(format!("point {}:{} is not finite", p.0, p.1));
        }
        if let Some(w) = points.windows(2).find(|w| w[1].0 <= w[0].0) {
            return Err(format!("points must increase: {} after {}", w[1].0, w[0].0));
        }
        if !points.iter().any(|p| p.0 == 0.0 && p.1 == 0.0) {
            return Err("must pass through 0:0 (the rest geometry; the preload is added)".into());
        }
        Ok(Self { points })
    }

    /// The segment index for `x`: the last segment whose start is at or below it, clamped.
    #[inline]
    fn segment(&self, x: f64) -> usize {
        let n = self.points.len();
        self.points[1..n - 1].partition_point(|p| p.0 <= x)
    }

    /// The force at `x` \[N\].
    #[inline]
    pub fn value(&self, x: f64) -> f64 {
        let i = self.segment(x);
        let ((x0, f0), (x1, f1)) = (self.points[i], self.points[i + 1]);
        f0 + (f1 - f0) * (x - x0) / (x1 - x0)
    }

    /// The slope at zero, the mean of the segments meeting there [N per unit of x].
    pub fn slope_at_zero(&self) -> f64 {
        let slope = |i: usize| {
            let ((x0, f0), (x1, f1)) = (self.points[i], self.points[i + 1]);
            (f1 - f0) / (x1 - x0)
        };
        let n = self.points.len();
        match self.points.iter().position(|p| p.0 == 0.0) {
            Some(0) => slope(0),
            Some(k) if k == n - 1 => slope(n - 2),
            Some(k) => 0.5 * (slope(k - 1) + slope(k)),
            None => slope(self.segment(0.0)),
        }
    }

    /// ∫₀ˣ f, the potential energy of a force–deflection characteristic \[J\].
    pub fn energy_j(&self, x: f64) -> f64 {
        // the integral from 0 of a piecewise-linear function: trapezoids over the nodes
        // between 0 and x, then the part segment
        let (lo, hi, sign) = if x >= 0.0 {
            (0.0, x, 1.0)
        } else {
            (x, 0.0, -1.0)
        };
        let mut nodes: Vec<f64> = vec![lo];
        nodes.extend(
            self.points
                .iter()
                .map(|p| p.0)
                .filter(|&v| v > lo && v < hi),
        );
        nodes.push(hi);
        let sum: f64 = nodes
            .windows(2)
            .map(|w| 0.5 * (self.value(w[0]) + self.value(w[1])) * (w[1] - w[0]))
            .sum();
        // ∫₀ˣ = −∫ₓ⁰ for x < 0
        sign * sum
    }
}

/// A bump stop along one axis of an element: free play either side, then a stiffness.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BumpStop {
    /// Free play either side of the rest geometry \[m\].
    pub clearance_m: f64,
    /// Stiffness once the play is taken up [N/m].
    pub stiffness_n_per_m: f64,
}

impl BumpStop {
    /// The stop's force on the parent along its axis at deflection `d_m` \[N\] (zero within
    /// the play).
    #[inline]
    pub fn force_n(&self, d_m: f64) -> f64 {
        let over = d_m.abs() - self.clearance_m;
        if over > 0.0 {
            self.stiffness_n_per_m * over * d_m.signum()
        } else {
            0.0
        }
    }

    /// The stop's potential energy at deflection `d_m` \[J\].
    #[inline]
    pub fn energy_j(&self, d_m: f64) -> f64 {
        let over = (d_m.abs() - self.clearance_m).max(0.0);
        0.5 * self.stiffness_n_per_m * over * over
    }
}

/// A suspension element as described in the vehicle file (plain data).
#[derive(Clone, Debug, PartialEq)]
pub struct SpringDamper {
    /// Element name (unique in the vehicle).
    pub name: String,
    /// Index of the parent body in [`crate::vehicle::VehicleModel::bodies`].
    pub parent: usize,
    /// Index of the child body.
    pub child: usize,
    /// Attachment point in the parent body's link frame \[m\].
    pub attachment_parent_m: Vector,
    /// Orientation of the element axes in the parent body's link frame.
    pub axes_parent: Rotation,
    /// Stiffness along the element's x, y, z axes [N/m].
    pub stiffness_n_per_m: Vector,
    /// Damping along the element's x, y, z axes [N·s/m].
    pub damping_n_s_per_m: Vector,
    /// Bump stops along the element's x, y, z axes (None: no stop).
    pub bump_stops: [Option<BumpStop>; 3],
    /// Force–deflection characteristics replacing the linear stiffness along x, y, z (None:
    /// linear; `stiffness_n_per_m` then holds each one's slope at zero for the linear model).
    pub stiffness_tables: [Option<Characteristic>; 3],
    /// Force–rate characteristics replacing the linear damping along x, y, z (None: linear;
    /// `damping_n_s_per_m` holds each one's slope at zero).
    pub damping_tables: [Option<Characteristic>; 3],
    /// 1-based line of the element in its source file (0 when built in code).
    pub line: u32,
}

/// What an element measures and exerts at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SuspensionReading {
    /// Deflection `d` in element axes \[m\] (zero at the rest geometry).
    pub deflection_m: Vector,
    /// Deflection rate `ḋ` in element axes [m/s].
    pub deflection_rate_m_s: Vector,
    /// Force the element exerts on the parent, in element axes \[N\]: `K d + C ḋ − F₀`.
    /// A vertical spring carrying the body above it reads positive z.
    pub force_on_parent_n: Vector,
    /// The same force in world axes \[N\].
    pub force_on_parent_world_n: Vector,
    /// Point of application (the child's attachment point) in the world \[m\].
    pub point_world_m: Vector,
    /// Elastic potential energy `½ dᵀ K d − F₀ · d` \[J\].
    pub potential_energy_j: f64,
}

/// A spring–damper bound to two rapier bodies.
#[derive(Clone, Debug)]
pub struct SuspensionElement {
    /// Index of the element in the vehicle model's `suspensions`.
    pub model_index: usize,
    /// Parent body.
    pub parent: RigidBodyHandle,
    /// Child body.
    pub child: RigidBodyHandle,
    /// Attachment point in the parent's link frame \[m\].
    pub attachment_parent_m: Vector,
    /// Attachment point in the child's link frame \[m\].
    pub attachment_child_m: Vector,
    /// Element axes in the parent's link frame.
    pub axes_parent: Rotation,
    /// Parent centre of mass in its link frame \[m\].
    pub parent_com_m: Vector,
    /// Child centre of mass in its link frame \[m\].
    pub child_com_m: Vector,
    /// Stiffness [N/m] along element axes.
    pub stiffness_n_per_m: Vector,
    /// Damping [N·s/m] along element axes.
    pub damping_n_s_per_m: Vector,
    /// Preload `F₀` (force on the child at zero deflection) in element axes \[N\].
    pub preload_n: Vector,
    /// Bump stops along element axes.
    pub bump_stops: [Option<BumpStop>; 3],
    /// Force–deflection characteristics along element axes (None: linear).
    pub stiffness_tables: [Option<Characteristic>; 3],
    /// Force–rate characteristics along element axes (None: linear).
    pub damping_tables: [Option<Characteristic>; 3],
}

impl SuspensionElement {
    /// Evaluates the element from the bodies' current poses and velocities.
    pub fn evaluate(&self, bodies: &RigidBodySet) -> Option<SuspensionReading> {
        let parent = bodies.get(self.parent)?;
        let child = bodies.get(self.child)?;
        Some(self.evaluate_bodies(parent, child))
    }

    /// Evaluates the element for a given pair of bodies.
    pub fn evaluate_bodies(&self, parent: &RigidBody, child: &RigidBody) -> SuspensionReading {
        self.compute(parent, child).0
    }

    /// The reading and the two bodies' centres of mass in the world.
    #[inline]
    fn compute(
        &self,
        parent: &RigidBody,
        child: &RigidBody,
    ) -> (SuspensionReading, Vector, Vector) {
        let pp = parent.position();
        let pc = child.position();
        let p_parent = pp.transform_point(self.attachment_parent_m);
        let p_child = pc.transform_point(self.attachment_child_m);
        let com_p = pp.transform_point(self.parent_com_m);
        let com_c = pc.transform_point(self.child_com_m);
        let axes = pp.rotation * self.axes_parent;
        let inv = axes.inverse();
        let d = inv * (p_child - p_parent);
        // velocities of the two material points at p_child
        let v_rel = (child.linvel() + child.angvel().cross(p_child - com_c))
            - (parent.linvel() + parent.angvel().cross(p_child - com_p));
        let d_dot = inv * v_rel;
        let (k_d, table_energy) = self.spring(d);
        let (stop, stop_energy) = self.stops(d);
        let f = k_d + stop + self.damper(d_dot) - self.preload_n;
        let reading = SuspensionReading {
            deflection_m: d,
            deflection_rate_m_s: d_dot,
            force_on_parent_n: f,
            force_on_parent_world_n: axes * f,
            point_world_m: p_child,
            potential_energy_j: table_energy - self.preload_n.dot(d) + stop_energy,
        };
        (reading, com_p, com_c)
    }

    /// The spring force (element axes, without the preload) and its energy at deflection `d`:
    /// linear, or a characteristic per axis.
    #[inline]
    fn spring(&self, d: Vector) -> (Vector, f64) {
        let k_d = self.stiffness_n_per_m * d;
        if self.stiffness_tables.iter().all(Option::is_none) {
            return (k_d, 0.5 * d.dot(k_d));
        }
        let mut f = k_d.to_array();
        let mut e = 0.0;
        for (i, t) in self.stiffness_tables.iter().enumerate() {
            match t {
                Some(t) => {
                    f[i] = t.value(d[i]);
                    e += t.energy_j(d[i]);
                }
                None => e += 0.5 * f[i] * d[i],
            }
        }
        (Vector::from_array(f), e)
    }

    /// The damper force (element axes) at deflection rate `d_dot`: linear, or a
    /// characteristic per axis.
    #[inline]
    fn damper(&self, d_dot: Vector) -> Vector {
        let mut f = self.damping_n_s_per_m * d_dot;
        if self.damping_tables.iter().any(Option::is_some) {
            let mut a = f.to_array();
            for (i, t) in self.damping_tables.iter().enumerate() {
                if let Some(t) = t {
                    a[i] = t.value(d_dot[i]);
                }
            }
            f = Vector::from_array(a);
        }
        f
    }

    /// The bump stops' force (element axes) and energy at deflection `d`.
    #[inline]
    fn stops(&self, d: Vector) -> (Vector, f64) {
        let mut f = [0.0; 3];
        let mut e = 0.0;
        for (i, stop) in self.bump_stops.iter().enumerate() {
            if let Some(s) = stop {
                f[i] = s.force_n(d[i]);
                e += s.energy_j(d[i]);
            }
        }
        (Vector::from_array(f), e)
    }

    /// Adds the element's forces to both bodies (dynamic bodies only). Returns the reading.
    pub fn apply(&self, bodies: &mut RigidBodySet) -> Option<SuspensionReading> {
        let (reading, com_p, com_c) =
            self.compute(bodies.get(self.parent)?, bodies.get(self.child)?);
        let f = reading.force_on_parent_world_n;
        let p = reading.point_world_m;
        for (handle, com, sign) in [(self.parent, com_p, 1.0), (self.child, com_c, -1.0)] {
            if let Some(body) = bodies.get_mut(handle) {
                if body.is_dynamic() {
                    body.add_force(sign * f, false);
                    body.add_torque((p - com).cross(sign * f), false);
                }
            }
        }
        Some(reading)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn characteristic_interpolates_extrapolates_and_derives_from_its_energy() {
        // progressive: 1e5 N/m to ±20 mm, then 4e5 N/m
        let t = Characteristic::new(vec![
            (-0.02, -2000.0),
            (0.0, 0.0),
            (0.02, 2000.0),
            (0.04, 10000.0),
        ])
        .expect("valid");
        assert!((t.value(0.01) - 1000.0).abs() < 1e-9);
        assert!((t.value(0.03) - 6000.0).abs() < 1e-9);
        // beyond the ends along the end segments
        assert!((t.value(0.05) - 14000.0).abs() < 1e-9);
        assert!((t.value(-0.03) + 3000.0).abs() < 1e-9);
        assert!((t.slope_at_zero() - 1e5).abs() < 1e-6);
        // ½ k x² up to 20 mm, then plus the trapezoid
        assert!((t.energy_j(0.02) - 0.5 * 1e5 * 0.02 * 0.02).abs() < 1e-9);
        assert!((t.energy_j(0.03) - (20.0 + 0.5 * (2000.0 + 6000.0) * 0.01)).abs() < 1e-9);
        for x in [-0.03, -0.01, 0.015, 0.025, 0.045] {
            let h = 1e-7;
            let dv = (t.energy_j(x + h) - t.energy_j(x - h)) / (2.0 * h);
            assert!(
                (dv - t.value(x)).abs() < 1e-3,
                "{x}: {dv} vs {}",
                t.value(x)
            );
        }
        for bad in [
            vec![(0.0, 0.0)],
            vec![(0.0, 0.0), (0.0, 1.0)],
            vec![(0.0, 1.0), (1.0, 2.0)],
            vec![(0.0, 0.0), (f64::NAN, 2.0)],
        ] {
            assert!(Characteristic::new(bad).is_err());
        }
    }

    #[test]
    fn a_damper_with_blow_off_follows_its_table() {
        // 1e4 N·s/m up to ±0.1 m/s, then 1e3 N·s/m (the valve open), vertical axis only
        let t = Characteristic::new(vec![
            (-0.1, -1000.0),
            (0.0, 0.0),
            (0.1, 1000.0),
            (0.3, 1200.0),
        ])
        .expect("valid");
        let e = SuspensionElement {
            model_index: 0,
            parent: RigidBodyHandle::invalid(),
            child: RigidBodyHandle::invalid(),
            attachment_parent_m: Vector::ZERO,
            attachment_child_m: Vector::ZERO,
            axes_parent: Rotation::IDENTITY,
            parent_com_m: Vector::ZERO,
            child_com_m: Vector::ZERO,
            stiffness_n_per_m: Vector::ZERO,
            damping_n_s_per_m: Vector::new(500.0, 500.0, t.slope_at_zero()),
            preload_n: Vector::ZERO,
            bump_stops: [None; 3],
            stiffness_tables: Default::default(),
            damping_tables: [None, None, Some(t)],
        };
        let f = e.damper(Vector::new(0.2, 0.0, 0.2));
        // x linear, z on the table: 1000 + 1e3 · 0.1
        assert!(
            (f.x - 100.0).abs() < 1e-9 && (f.z - 1100.0).abs() < 1e-9,
            "{f:?}"
        );
        // beyond the table's end, and in rebound, along the end segments
        assert!((e.damper(Vector::new(0.0, 0.0, 0.5)).z - 1400.0).abs() < 1e-9);
        assert!((e.damper(Vector::new(0.0, 0.0, -0.2)).z + 2000.0).abs() < 1e-9);
    }

    #[test]
    fn bump_stop_is_free_then_stiff_either_side_and_derives_from_its_energy() {
        let s = BumpStop {
            clearance_m: 0.01,
            stiffness_n_per_m: 2e6,
        };
        assert_eq!(s.force_n(0.0), 0.0);
        assert_eq!(s.force_n(0.009), 0.0);
        assert_eq!(s.force_n(-0.0099), 0.0);
        assert!((s.force_n(0.015) - 2e6 * 0.005).abs() < 1e-9);
        assert!((s.force_n(-0.013) + 2e6 * 0.003).abs() < 1e-9);
        // f = dV/dd by central differences, across the play's edge too
        for d in [-0.02, -0.0101, 0.005, 0.0102, 0.03] {
            let h = 1e-7;
            let dv = (s.energy_j(d + h) - s.energy_j(d - h)) / (2.0 * h);
            assert!(
                (dv - s.force_n(d)).abs() < 1e-3,
                "{d}: {dv} vs {}",
                s.force_n(d)
            );
        }
    }
}
