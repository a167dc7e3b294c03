//! The rail plugin for a rapier loop: vehicles, their force elements, the wheel–rail contact,
//! the track; built once with its gravity and contact model.

use std::collections::HashMap;
use std::sync::Arc;

use rapier3d_f64::dynamics::RigidBodySet;
use rapier3d_f64::math::{Matrix, Vector};

use super::wheelset::rail_origins;
use super::{Energy, RailContactHooks, SimError, VehicleHandle, VehicleInstance, GRAVITY};
use crate::contact::{ContactModel, PatchModel};
use crate::profile::WheelProfile;
use crate::suspension::SuspensionReading;
use crate::track::flexible::FlexibleTrack;
use crate::track::Track;

/// The rail plugin: vehicles, their force elements, the wheel–rail contact and the track.
///
/// Built by [`RailSystem::builder`] (or [`RailSystem::new`] with the defaults); its gravity and
/// contact model are fixed from then on. In a rapier loop: [`RailSystem::before_step`], then
/// `PhysicsPipeline::step` with [`RailSystem::gravity`] and [`RailSystem::hooks`] (or the
/// user's hooks wrapped by [`RailContactHooks::wrap`]), then [`RailSystem::after_step`].
pub struct RailSystem {
    pub(crate) track: Track,
    pub(crate) rail_origins: [f64; 2],
    pub(crate) contact: ContactModel,
    pub(crate) vehicles: Vec<VehicleInstance>,
    pub(crate) wheel_profiles: HashMap<String, Arc<WheelProfile>>,
    pub(crate) time_s: f64,
    pub(crate) steps: u64,
    gravity: Vector,
    pub(crate) flexible: Option<FlexibleTrack>,
    pub(crate) loads: Vec<super::loads::AttachedLoad>,
    /// Whether the force pass predicts the velocities (see [`RailSystemBuilder::velocity_predictor`]).
    pub(crate) predict_velocities: bool,
    /// Whether the contact is evaluated on rayon's pool (see [`RailSystemBuilder::parallel_contact`]).
    pub(crate) parallel_contact: bool,
}

/// Builder of a [`RailSystem`]: `RailSystem::builder(track).gravity(g).contact(model).build()`.
#[derive(Debug)]
pub struct RailSystemBuilder {
    track: Track,
    gravity: Vector,
    contact: ContactModel,
    predict_velocities: bool,
    parallel_contact: bool,
}

impl RailSystemBuilder {
    /// Gravity in the world frame [m/s²] (default [`GRAVITY`], standard gravity along −z). The
    /// static preloads and the static contact are solved for its vertical component; pass the
    /// same vector to `PhysicsPipeline::step` ([`RailSystem::gravity`] returns it).
    pub fn gravity(mut self, gravity: Vector) -> Self {
        self.gravity = gravity;
        self
    }

    /// The wheel–rail contact model (default: [`ContactModel::default`] with one patch per
    /// interpenetration zone, [`PatchModel::Zones`]: the contact forces stay continuous in the
    /// wheelset's motion where a gap minimum would jump, as on a switch blade).
    pub fn contact(mut self, contact: ContactModel) -> Self {
        self.contact = contact;
        self
    }

    /// Whether the force pass evaluates every element with the bodies' velocities predicted
    /// to the instant of their positions (default true: the time loop is second order, see
    /// [`super::predictor`]); false takes rapier's velocities as they are, half a step behind
    /// (first order: for comparison only).
    pub fn velocity_predictor(mut self, on: bool) -> Self {
        self.predict_velocities = on;
        self
    }

    /// Whether the force pass evaluates the wheelsets' contact on rayon's thread pool (default
    /// false). The run is the same to the bit (each wheelset's forces are applied in the same
    /// order as one after another). It pays where the steps are short and the calling thread is
    /// one of the pool's (`ThreadPool::install`): on rigid rails it took 0.7–0.8 of the time on
    /// two cores. With flexible rails the pool's threads fall asleep during the rails' own step
    /// and waking them every step costs about what the second core saves.
    pub fn parallel_contact(mut self, on: bool) -> Self {
        self.parallel_contact = on;
        self
    }

    /// The system.
    pub fn build(self) -> RailSystem {
        let rail_origins = rail_origins(&self.track);
        RailSystem {
            track: self.track,
            rail_origins,
            contact: self.contact,
            vehicles: Vec::new(),
            wheel_profiles: HashMap::new(),
            time_s: 0.0,
            steps: 0,
            gravity: self.gravity,
            flexible: None,
            loads: Vec::new(),
            predict_velocities: self.predict_velocities,
            parallel_contact: self.parallel_contact,
        }
    }
}

impl RailSystem {
    /// A builder on the given track (rigid, or with flexible rails as the track says).
    pub fn builder(track: impl Into<Track>) -> RailSystemBuilder {
        RailSystemBuilder {
            track: track.into(),
            gravity: GRAVITY,
            contact: ContactModel::default().with_patches(PatchModel::Zones),
            predict_velocities: true,
            parallel_contact: false,
        }
    }

    /// A system on the given track with the builder's defaults (standard gravity, zone patches).
    pub fn new(track: impl Into<Track>) -> Self {
        Self::builder(track).build()
    }

    /// Gravity [m/s²], world frame: pass it to `PhysicsPipeline::step`.
    pub fn gravity(&self) -> Vector {
        self.gravity
    }

    /// Magnitude of gravity's vertical component [m/s²] (the preloads' and the energy's).
    pub(crate) fn gravity_m_s2(&self) -> f64 {
        -self.gravity.z
    }

    /// The wheel–rail contact model.
    pub fn contact(&self) -> &ContactModel {
        &self.contact
    }

    /// The flexible rails (once a vehicle runs on a track with flexible rails).
    pub fn flexible_track(&self) -> Option<&FlexibleTrack> {
        self.flexible.as_ref()
    }

    /// Simulated time \[s\].
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// The track.
    pub fn track(&self) -> &Track {
        &self.track
    }

    /// The hooks to pass to `PhysicsPipeline::step`: they remove rapier's wheel–rail contact.
    /// With hooks of your own, pass `RailContactHooks::wrap(yours)` instead.
    pub fn hooks(&self) -> RailContactHooks {
        RailContactHooks::new()
    }

    /// A vehicle.
    pub fn vehicle(&self, h: VehicleHandle) -> Option<&VehicleInstance> {
        self.vehicles.get(h.0)
    }

    /// All vehicles, in the order of insertion.
    pub fn vehicles(&self) -> &[VehicleInstance] {
        &self.vehicles
    }

    /// Vertical force of the rails on each wheel of each contact wheelset of a vehicle at the
    /// last step \[N\]: `[left, right]` per wheelset, in the model's order, local track frame.
    pub fn wheel_loads_n(&self, h: VehicleHandle) -> Result<Vec<[f64; 2]>, SimError> {
        let veh = self.vehicles.get(h.0).ok_or(SimError::NoSuchVehicle(h))?;
        Ok(veh
            .contact_wheelsets
            .iter()
            .map(|w| w.wheel_loads_n())
            .collect())
    }

    /// Current readings of a vehicle's suspension elements, evaluated from the bodies now.
    pub fn suspension_readings(
        &self,
        h: VehicleHandle,
        bodies: &RigidBodySet,
    ) -> Result<Vec<SuspensionReading>, SimError> {
        let veh = self.vehicles.get(h.0).ok_or(SimError::NoSuchVehicle(h))?;
        Ok(veh
            .suspension
            .iter()
            .filter_map(|e| e.evaluate(bodies))
            .collect())
    }

    /// Energy of a vehicle's dynamic bodies and suspension, kinetic energy taken relative to
    /// the frame moving at the vehicle's nominal speed along x (straight track).
    pub fn energy(&self, h: VehicleHandle, bodies: &RigidBodySet) -> Result<Energy, SimError> {
        let veh = self.vehicles.get(h.0).ok_or(SimError::NoSuchVehicle(h))?;
        let frame = Vector::new(veh.placement.speed_m_s, 0.0, 0.0);
        let g = self.gravity_m_s2();
        let mut e = Energy::default();
        for (i, &bh) in veh.bodies.iter().enumerate() {
            let Some(rb) = bodies.get(bh) else { continue };
            if !rb.is_dynamic() {
                continue;
            }
            let b = &veh.model.bodies[i];
            let pose = rb.position();
            let v = rb.linvel() - frame;
            let w = rb.angvel();
            let r = Matrix::from_quat(pose.rotation);
            let inertia = r * b.inertia_local_kg_m2 * r.transpose();
            e.kinetic_j += 0.5 * b.mass_kg * v.length_squared() + 0.5 * w.dot(inertia * w);
            e.gravity_j += b.mass_kg * g * pose.transform_point(b.com_local_m).z;
        }
        for s in &veh.suspension {
            if let Some(r) = s.evaluate(bodies) {
                e.elastic_j += r.potential_energy_j;
            }
        }
        for bar in &veh.anti_roll {
            if let Some(r) = bar.evaluate(bodies) {
                e.elastic_j += r.potential_energy_j;
            }
        }
        Ok(e)
    }
}
