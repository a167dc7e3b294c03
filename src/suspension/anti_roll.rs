//! The anti-roll bar: a torsion bar on one body (the parent, usually the bogie) linked to
//! another (the child, the carbody) by two vertical links at `±b` either side of its centre.
//!
//! With `d_l`, `d_r` the vertical deflections of the two links (element z, child relative to
//! parent, as a [`SuspensionElement`] measures them) the bar twists by
//! `θ = (d_l − d_r) / (2b)` and stores `V = ½ k_φ θ²`; the link forces on the parent are
//! `±k_φ θ / (2b)` (z, left positive), each applied at its link like a spring–damper's, so the
//! pair conserves energy and momentum. A roll `φ` of the child relative to the parent about
//! the bar's x axis gives `θ = φ` to first order: `k_φ` is the roll stiffness [N·m/rad] the
//! bar adds. The bar is mounted free of torsion in the static equilibrium: it carries no
//! static load.

use rapier3d_f64::dynamics::{RigidBodyHandle, RigidBodySet};
use rapier3d_f64::math::{Rotation, Vector};

use super::SuspensionElement;

/// An anti-roll bar as described in the vehicle file (plain data).
#[derive(Clone, Debug, PartialEq)]
pub struct AntiRollBar {
    /// Element name (unique among the vehicle's elements).
    pub name: String,
    /// Index of the parent body (the bar's) in [`crate::vehicle::VehicleModel::bodies`].
    pub parent: usize,
    /// Index of the child body.
    pub child: usize,
    /// The bar's centre in the parent body's link frame \[m\].
    pub centre_parent_m: Vector,
    /// The bar's axes in the parent body's link frame (links along z at ±y).
    pub axes_parent: Rotation,
    /// Half the lateral distance between the two links `b` \[m\].
    pub half_span_m: f64,
    /// Roll stiffness `k_φ` [N·m/rad].
    pub roll_stiffness_nm_per_rad: f64,
    /// 1-based line of the element in its source file (0 when built in code).
    pub line: u32,
}

impl AntiRollBar {
    /// The two links' attachment points in the parent's link frame (left, right) \[m\].
    pub fn link_points_parent_m(&self) -> [Vector; 2] {
        let y = self.axes_parent * Vector::Y * self.half_span_m;
        [self.centre_parent_m + y, self.centre_parent_m - y]
    }
}

/// What a bar measures and exerts at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AntiRollReading {
    /// Twist of the bar `θ` \[rad\].
    pub torsion_rad: f64,
    /// Its torque `k_φ θ` \[N·m\].
    pub torque_nm: f64,
    /// Force of the left link on the parent along the bar's z \[N\] (the right link's is its
    /// opposite).
    pub link_force_n: f64,
    /// Stored energy `½ k_φ θ²` \[J\].
    pub potential_energy_j: f64,
}

/// An anti-roll bar bound to two rapier bodies.
#[derive(Clone, Debug)]
pub struct AntiRollElement {
    /// Index of the bar in the vehicle model's `anti_roll_bars`.
    pub model_index: usize,
    /// The two links (left, right) as force-free elements, for their geometry.
    pub links: [SuspensionElement; 2],
    /// Half the distance between the links \[m\].
    pub half_span_m: f64,
    /// Roll stiffness [N·m/rad].
    pub roll_stiffness_nm_per_rad: f64,
}

impl AntiRollElement {
    /// Binds `bar` (model index `index`) to the bodies: `parent_com_m`, `child_com_m` the
    /// centres of mass and `child_from_parent` maps a point of the parent's link frame at rest
    /// into the child's.
    pub fn bind(
        bar: &AntiRollBar,
        index: usize,
        handles: (RigidBodyHandle, RigidBodyHandle),
        coms_m: (Vector, Vector),
        child_from_parent: impl Fn(Vector) -> Vector,
    ) -> Self {
        let link = |a: Vector| SuspensionElement {
            model_index: index,
            parent: handles.0,
            child: handles.1,
            attachment_parent_m: a,
            attachment_child_m: child_from_parent(a),
            axes_parent: bar.axes_parent,
            parent_com_m: coms_m.0,
            child_com_m: coms_m.1,
            stiffness_n_per_m: Vector::ZERO,
            damping_n_s_per_m: Vector::ZERO,
            preload_n: Vector::ZERO,
            bump_stops: [None; 3],
            stiffness_tables: Default::default(),
            damping_tables: Default::default(),
            series_dampers: [None; 3],
            series_states: Default::default(),
            friction: [None; 3],
            friction_slip_m: [0.0; 3],
        };
        let [l, r] = bar.link_points_parent_m();
        Self {
            model_index: index,
            links: [link(l), link(r)],
            half_span_m: bar.half_span_m,
            roll_stiffness_nm_per_rad: bar.roll_stiffness_nm_per_rad,
        }
    }

    /// The reading at the links' vertical deflections `d_l`, `d_r` \[m\].
    pub fn reading(&self, d_l: f64, d_r: f64) -> AntiRollReading {
        let span = 2.0 * self.half_span_m;
        let theta = (d_l - d_r) / span;
        let torque = self.roll_stiffness_nm_per_rad * theta;
        AntiRollReading {
            torsion_rad: theta,
            torque_nm: torque,
            link_force_n: torque / span,
            potential_energy_j: 0.5 * torque * theta,
        }
    }

    /// Evaluates the bar from the bodies' current poses.
    pub fn evaluate(&self, bodies: &RigidBodySet) -> Option<AntiRollReading> {
        let [l, r] = &self.links;
        Some(self.reading(
            l.evaluate(bodies)?.deflection_m.z,
            r.evaluate(bodies)?.deflection_m.z,
        ))
    }

    /// Adds the links' forces to both bodies (dynamic bodies only). Returns the reading.
    pub fn apply(&self, bodies: &mut RigidBodySet) -> Option<AntiRollReading> {
        let (p, c) = (
            bodies.get(self.links[0].parent)?,
            bodies.get(self.links[0].child)?,
        );
        let (rl, com_p, com_c, axes) = self.links[0].compute(p, c);
        let (rr, ..) = self.links[1].compute(p, c);
        let reading = self.reading(rl.deflection_m.z, rr.deflection_m.z);
        let f = axes * Vector::Z * reading.link_force_n;
        for (point, sign) in [(rl.point_world_m, 1.0), (rr.point_world_m, -1.0)] {
            self.links[0].push_force(bodies, sign * f, point, com_p, com_c);
        }
        Some(reading)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_roll_twists_the_bar_by_the_roll_and_the_links_derive_from_its_energy() {
        let data = AntiRollBar {
            name: "arb".into(),
            parent: 0,
            child: 1,
            centre_parent_m: Vector::ZERO,
            axes_parent: Rotation::IDENTITY,
            half_span_m: 0.9,
            roll_stiffness_nm_per_rad: 2.5e6,
            line: 0,
        };
        let [l, r] = data.link_points_parent_m();
        assert!((l.y - 0.9).abs() < 1e-15 && (r.y + 0.9).abs() < 1e-15);
        let handles = (RigidBodyHandle::invalid(), RigidBodyHandle::invalid());
        let bar = AntiRollElement::bind(&data, 0, handles, (Vector::ZERO, Vector::ZERO), |a| a);
        // a roll φ of the child: the left link rises by b φ, the right one falls
        let phi = 0.01;
        let r = bar.reading(0.9 * phi, -0.9 * phi);
        assert!((r.torsion_rad - phi).abs() < 1e-15);
        assert!((r.torque_nm - 2.5e6 * phi).abs() < 1e-6);
        // link force = ∂V/∂d_l, by central differences
        let h = 1e-7;
        let dv = (bar.reading(0.9 * phi + h, -0.9 * phi).potential_energy_j
            - bar.reading(0.9 * phi - h, -0.9 * phi).potential_energy_j)
            / (2.0 * h);
        assert!(
            (dv - r.link_force_n).abs() < 1e-3 * r.link_force_n,
            "{dv} vs {r:?}"
        );
        // a bounce (both links alike) does not twist it
        assert_eq!(bar.reading(0.02, 0.02).torque_nm, 0.0);
    }
}
