//! Wheelsets in the step loop: on the rails through the wheel–rail contact force element
//! ([`ContactWheelset`]), or following the rails kinematically ([`PrescribedWheelset`], the
//! analytical model's assumption).

mod evaluate;
mod flange;
mod prescribed;

pub use flange::{WheelOnRail, YqWatch};

pub use prescribed::PrescribedWheelset;

use std::sync::Arc;

use rapier3d_f64::dynamics::{RigidBodyHandle, RigidBodySet};
use rapier3d_f64::math::Vector;
use smallvec::SmallVec;

use crate::contact::geometry::ContactTracker;
use crate::contact::normal::ConformalLaws;
use crate::contact::tangential::transient::CreepMemory;
use crate::contact::{ContactModel, Patch};
use crate::profile::flange::Flange;
use crate::profile::WheelProfile;
use crate::track::flexible::{FlexibleTrack, RailDeflection};
use crate::track::{Track, TrackFrame};

/// A wheelset running on the rails through the contact force element. Its results (patches,
/// loads, rail deflections) are those of the last evaluation, read through the accessors.
#[derive(Clone, Debug)]
pub struct ContactWheelset {
    body: RigidBodyHandle,
    model_body: usize,
    wheel: Arc<WheelProfile>,
    radius_m: f64,
    datum_m: f64,
    com_local_m: Vector,
    station_m: f64,
    frame: TrackFrame,
    /// Patches on the stock (running) rails, left and right wheel (local track frame).
    patches: [Vec<Patch>; 2],
    trackers: [ContactTracker; 2],
    rail_deflection: [RailDeflection; 2],
    static_wheel_load_n: f64,
    /// Patches on a turnout's switch blades, left and right wheel.
    switch_patches: [Vec<Patch>; 2],
    switch_trackers: [ContactTracker; 2],
    conformal_laws: ConformalLaws,
    /// The wheel profile's flange (None: a profile without one).
    flange: Option<Flange>,
    /// Each wheel's tread-datum clearance over its rail at the first evaluation \[m\].
    rest_clearance_m: [Option<f64>; 2],
    /// Each wheel against its rail at the last evaluation.
    on_rail: [WheelOnRail; 2],
    /// The watch on each wheel's Y/Q.
    y_q_watch: [YqWatch; 2],
    /// The axle's direction in the local track frame at the last evaluation.
    axle_local: Vector,
    /// What each wheel's patches remember for their transient creep, per rail (stock, blade).
    creep_memory: [[SmallVec<[CreepMemory; 4]>; 2]; 2],
    /// The body's mean velocity over the step just taken for the next evaluation, world frame
    /// (linear [m/s], angular [rad/s]); None: its velocity now.
    step_mean_velocity: Option<(Vector, Vector)>,
}

/// What a [`ContactWheelset`] is made from.
#[derive(Clone, Debug)]
pub(crate) struct ContactWheelsetSpec {
    pub body: RigidBodyHandle,
    pub model_body: usize,
    pub wheel: Arc<WheelProfile>,
    pub radius_m: f64,
    pub datum_m: f64,
    pub com_local_m: Vector,
    pub station_m: f64,
    pub frame: TrackFrame,
    pub static_wheel_load_n: f64,
}

/// Lateral positions of the two rails' profile origins \[m\] (left, right).
pub fn rail_origins(track: &Track) -> [f64; 2] {
    [0, 1].map(|k| 0.5 * track.gauge_m - track.rails[k].gauge_point().unwrap_or(-0.036))
}

impl ContactWheelset {
    pub(crate) fn new(spec: ContactWheelsetSpec) -> Self {
        let flange = spec.wheel.flange();
        Self {
            body: spec.body,
            model_body: spec.model_body,
            wheel: spec.wheel,
            radius_m: spec.radius_m,
            datum_m: spec.datum_m,
            com_local_m: spec.com_local_m,
            station_m: spec.station_m,
            frame: spec.frame,
            patches: [Vec::new(), Vec::new()],
            trackers: Default::default(),
            rail_deflection: Default::default(),
            static_wheel_load_n: spec.static_wheel_load_n,
            switch_patches: [Vec::new(), Vec::new()],
            switch_trackers: Default::default(),
            conformal_laws: ConformalLaws::default(),
            flange,
            rest_clearance_m: [None; 2],
            on_rail: Default::default(),
            y_q_watch: Default::default(),
            axle_local: Vector::Y,
            creep_memory: Default::default(),
            step_mean_velocity: None,
        }
    }

    /// Sets the body's mean velocity over the step just taken (world frame, linear [m/s] and
    /// angular [rad/s]) for the next evaluation, when the body's own velocity then is another
    /// (predicted to the instant of the evaluation). The transient creep integrates the sliding
    /// of that mean motion (see [`crate::contact::tangential::transient`]).
    pub fn set_step_mean_velocity(&mut self, linear_m_s: Vector, angular_rad_s: Vector) {
        self.step_mean_velocity = Some((linear_m_s, angular_rad_s));
    }

    /// The rapier body.
    pub fn body(&self) -> RigidBodyHandle {
        self.body
    }

    /// Index of the wheelset's body in the vehicle model's bodies.
    pub fn model_body(&self) -> usize {
        self.model_body
    }

    /// The wheel profile (both wheels).
    pub fn wheel_profile(&self) -> &WheelProfile {
        &self.wheel
    }

    /// Nominal rolling radius \[m\].
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// Station of the axle along the track at the last evaluation \[m\].
    pub fn station_m(&self) -> f64 {
        self.station_m
    }

    /// The local track frame of the last evaluation.
    pub fn frame(&self) -> &TrackFrame {
        &self.frame
    }

    /// Static load of each wheel at insertion \[N\].
    pub fn static_wheel_load_n(&self) -> f64 {
        self.static_wheel_load_n
    }

    /// Patches of wheel `k` (0 left, 1 right) on its running (stock) rail at the last
    /// evaluation, local track frame.
    pub fn patches(&self, k: usize) -> &[Patch] {
        &self.patches[k]
    }

    /// Patches of wheel `k` on a turnout's switch blade at the last evaluation (empty off a
    /// switch panel).
    pub fn switch_patches(&self, k: usize) -> &[Patch] {
        &self.switch_patches[k]
    }

    /// Every patch of wheel `k`: stock rail, then blade.
    pub fn all_patches(&self, k: usize) -> impl Iterator<Item = &Patch> {
        self.patches[k].iter().chain(&self.switch_patches[k])
    }

    /// Sets the rails' deflection under the axle to `flex`'s now (after the rails stepped to the
    /// instant of the evaluation: the outputs' deflection is of the same instant as the forces).
    pub(crate) fn refresh_rail_deflection(&mut self, flex: &FlexibleTrack) {
        for k in 0..2 {
            self.rail_deflection[k] = flex.deflection(k, self.station_m);
        }
    }

    /// Deflection of rail `k` under the axle at the last evaluation (zero on rigid track).
    pub fn rail_deflection(&self, k: usize) -> RailDeflection {
        self.rail_deflection[k]
    }

    /// The wheelset's yaw relative to the track at the last evaluation \[rad\] (positive
    /// turning left, as the track frame's z).
    pub fn yaw_rel_track_rad(&self) -> f64 {
        (-self.axle_local.x).atan2(self.axle_local.y)
    }

    /// Angle of attack \[rad\]: the yaw relative to the track, positive when the wheelset
    /// points towards the outer rail of the curve at its station (towards the right rail on
    /// straight track and in left curves, the left rail in right curves).
    pub fn angle_of_attack_rad(&self) -> f64 {
        if self.frame.curvature_1pm < 0.0 {
            self.yaw_rel_track_rad()
        } else {
            -self.yaw_rel_track_rad()
        }
    }

    /// Track shift force ΣY \[N\]: the lateral force of the wheelset on the track (both wheels,
    /// local track frame), positive towards the outer rail as [`Self::angle_of_attack_rad`].
    pub fn track_shift_force_n(&self) -> f64 {
        let fy: f64 = (0..2)
            .flat_map(|k| self.all_patches(k))
            .map(|p| p.force_n.y)
            .sum();
        // the rails' force on the wheelset is −(its force on the track)
        if self.frame.curvature_1pm < 0.0 {
            -fy
        } else {
            fy
        }
    }

    /// Full scans of the contact search so far, left and right wheel (stock rails).
    pub fn scans(&self) -> [u64; 2] {
        [self.trackers[0].scans, self.trackers[1].scans]
    }

    /// Number of half-space laws of conformal points cached so far.
    pub fn conformal_laws_cached(&self) -> usize {
        self.conformal_laws.len()
    }

    /// Total vertical force of the rails on each wheel in the last evaluation \[N\] (left, right),
    /// in the local track frame.
    pub fn wheel_loads_n(&self) -> [f64; 2] {
        [0, 1].map(|k| self.all_patches(k).map(|p| p.force_n.z).sum())
    }

    /// Vertical force of a turnout's switch blade alone on each wheel \[N\] (zero off a switch
    /// panel), local track frame.
    pub fn switch_loads_n(&self) -> [f64; 2] {
        [0, 1].map(|k| self.switch_patches[k].iter().map(|p| p.force_n.z).sum())
    }

    /// Evaluates the contact `dt_s` \[s\] after the last evaluation and adds its forces to the
    /// wheelset body and, equal and opposite, to the flexible rails at the contact points.
    pub fn apply(
        &mut self,
        track: &Track,
        origins: &[f64; 2],
        model: &ContactModel,
        bodies: &mut RigidBodySet,
        flexible: Option<&mut FlexibleTrack>,
        dt_s: f64,
    ) {
        let evaluated = self.evaluate(track, origins, model, bodies, flexible.as_deref(), dt_s);
        self.apply_evaluated(evaluated, bodies, flexible);
    }

    /// The second half of [`ContactWheelset::apply`]: adds the force and torque an
    /// [`ContactWheelset::evaluate`] returned (world frame, about the centre of mass: N, N·m) to
    /// the wheelset body and the patches' forces, equal and opposite, to the flexible rails.
    pub fn apply_evaluated(
        &self,
        evaluated: Option<(Vector, Vector)>,
        bodies: &mut RigidBodySet,
        flexible: Option<&mut FlexibleTrack>,
    ) {
        if let Some((f, t)) = evaluated {
            if let Some(rb) = bodies.get_mut(self.body) {
                rb.add_force(f, false);
                rb.add_torque(t, false);
            }
        }
        if let Some(flex) = flexible {
            for k in 0..2 {
                for p in self.patches[k].iter().chain(&self.switch_patches[k]) {
                    flex.add_contact_force(k, self.station_m + p.point.rail_point_m.x, -p.force_n);
                }
            }
        }
    }
}
