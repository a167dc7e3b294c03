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

mod anti_roll;
mod characteristic;
mod friction;
mod series;

pub use anti_roll::{AntiRollBar, AntiRollElement, AntiRollReading};
pub use characteristic::{BumpStop, Characteristic};
pub use friction::{Friction, FrictionForce, FrictionSpec, DEFAULT_STICK_LIMIT_M};
pub use series::{SeriesDamper, SeriesState};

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
    /// Series (Maxwell) dampers along x, y, z: the axis's damper behind a stiffness (its
    /// `damping_n_s_per_m` entry is then 0: the damping is the series damper's).
    pub series_dampers: [Option<SeriesDamper>; 3],
    /// Friction elements along x, y, z, in parallel with the rest (see [`Friction`]).
    pub friction: [Option<FrictionSpec>; 3],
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
    /// Elastic potential energy `½ dᵀ K d − F₀ · d` \[J\] (plus the stops', the tables' and
    /// the series stiffnesses').
    pub potential_energy_j: f64,
    /// Force of each axis's series damper branch, on the parent, element axes \[N\] (zero
    /// without one): the Maxwell element's internal state.
    pub series_force_n: Vector,
    /// Force of each axis's friction element on the parent, element axes \[N\] (zero without).
    pub friction_force_n: Vector,
    /// Slip point of each axis's friction element \[m\]: its internal state.
    pub friction_slip_m: Vector,
    /// Force of the bump stops on the parent, element axes \[N\] (zero while they are open).
    pub stop_force_n: Vector,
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
    /// Series dampers along element axes.
    pub series_dampers: [Option<SeriesDamper>; 3],
    /// Their internal states.
    pub series_states: [SeriesState; 3],
    /// Friction elements along element axes, their forces resolved.
    pub friction: [Option<Friction>; 3],
    /// Their slip points \[m\].
    pub friction_slip_m: [f64; 3],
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

    /// Advances the series dampers' states to the bodies' current deflection after a step of
    /// `dt_s` \[s\] (see [`series`]). Returns the change of force (element axes).
    fn advance_series(&mut self, d: Vector, dt_s: f64) -> Vector {
        let mut change = [0.0; 3];
        for (i, s) in self.series_dampers.iter().enumerate() {
            if let Some(s) = s {
                let before = self.series_states[i].force_n;
                s.update(&mut self.series_states[i], d[i], dt_s);
                change[i] = self.series_states[i].force_n - before;
            }
        }
        Vector::from_array(change)
    }

    /// The reading and the two bodies' centres of mass in the world.
    #[inline]
    fn compute(
        &self,
        parent: &RigidBody,
        child: &RigidBody,
    ) -> (SuspensionReading, Vector, Vector, Rotation) {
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
        let (series, series_energy) = self.series();
        let (friction, friction_energy) = self.friction(d);
        let f = k_d + stop + self.damper(d_dot) + series + friction - self.preload_n;
        let reading = SuspensionReading {
            deflection_m: d,
            deflection_rate_m_s: d_dot,
            force_on_parent_n: f,
            force_on_parent_world_n: axes * f,
            point_world_m: p_child,
            potential_energy_j: table_energy - self.preload_n.dot(d)
                + stop_energy
                + series_energy
                + friction_energy,
            series_force_n: series,
            friction_force_n: friction,
            friction_slip_m: Vector::from_array(self.friction_slip_m),
            stop_force_n: stop,
        };
        (reading, com_p, com_c, axes)
    }

    /// The friction elements' forces (element axes) at deflection `d`, and their stick
    /// springs' energy.
    #[inline]
    fn friction(&self, d: Vector) -> (Vector, f64) {
        let mut f = [0.0; 3];
        let mut e = 0.0;
        for (i, fr) in self.friction.iter().enumerate() {
            if let Some(fr) = fr {
                f[i] = fr.force(d[i], self.friction_slip_m[i]);
                e += fr.energy_j(f[i]);
            }
        }
        (Vector::from_array(f), e)
    }

    /// The series dampers' branch forces (element axes) and stored energy.
    #[inline]
    fn series(&self) -> (Vector, f64) {
        let mut f = [0.0; 3];
        let mut e = 0.0;
        for (i, s) in self.series_dampers.iter().enumerate() {
            if let Some(s) = s {
                f[i] = self.series_states[i].force_n;
                e += s.energy_j(f[i]);
            }
        }
        (Vector::from_array(f), e)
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

    /// Adds the force `f` (world) at the world point `p` to the parent and its opposite to the
    /// child (dynamic bodies only), with their moments about the centres of mass.
    fn push_force(
        &self,
        bodies: &mut RigidBodySet,
        f: Vector,
        p: Vector,
        com_p: Vector,
        com_c: Vector,
    ) {
        for (handle, com, sign) in [(self.parent, com_p, 1.0), (self.child, com_c, -1.0)] {
            if let Some(body) = bodies.get_mut(handle) {
                if body.is_dynamic() {
                    body.add_force(sign * f, false);
                    body.add_torque((p - com).cross(sign * f), false);
                }
            }
        }
    }

    /// Adds the element's forces to both bodies (dynamic bodies only), its series dampers
    /// first advanced over the `dt_s` \[s\] since the last call to the current deflection.
    /// Returns the reading.
    pub fn apply(&mut self, bodies: &mut RigidBodySet, dt_s: f64) -> Option<SuspensionReading> {
        let (mut reading, com_p, com_c, axes) =
            self.compute(bodies.get(self.parent)?, bodies.get(self.child)?);
        if self.series_dampers.iter().any(Option::is_some) {
            let (_, stored_before) = self.series();
            let change = self.advance_series(reading.deflection_m, dt_s);
            let (_, stored) = self.series();
            reading.force_on_parent_n += change;
            reading.force_on_parent_world_n += axes * change;
            reading.series_force_n += change;
            reading.potential_energy_j += stored - stored_before;
        }
        for (i, fr) in self.friction.iter().enumerate() {
            if let Some(fr) = fr {
                self.friction_slip_m[i] =
                    fr.slip_after(reading.deflection_m[i], self.friction_slip_m[i]);
            }
        }
        self.push_force(
            bodies,
            reading.force_on_parent_world_n,
            reading.point_world_m,
            com_p,
            com_c,
        );
        Some(reading)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
            series_dampers: [None; 3],
            series_states: Default::default(),
            friction: [None; 3],
            friction_slip_m: [0.0; 3],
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
}
