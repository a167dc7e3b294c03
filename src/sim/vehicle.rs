//! A vehicle inserted in a [`RailSystem`](super::RailSystem): its handle, its rapier bodies,
//! suspension elements and wheelsets, and its energy.

use rapier3d_f64::dynamics::RigidBodyHandle;

use super::{ContactWheelset, PrescribedWheelset, VehiclePlacement};
use crate::suspension::{AntiRollElement, AntiRollReading, SuspensionElement, SuspensionReading};
use crate::vehicle::VehicleModel;

/// Handle of a vehicle in a [`RailSystem`](super::RailSystem), returned by
/// [`RailSystem::insert_vehicle`](super::RailSystem::insert_vehicle).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct VehicleHandle(pub(crate) usize);

impl VehicleHandle {
    /// The vehicle's place in the order of insertion (0 for the first).
    pub fn index(self) -> usize {
        self.0
    }
}

/// A vehicle inserted in a [`RailSystem`](super::RailSystem).
#[derive(Clone, Debug)]
pub struct VehicleInstance {
    pub(crate) model: VehicleModel,
    pub(crate) bodies: Vec<RigidBodyHandle>,
    pub(crate) suspension: Vec<SuspensionElement>,
    pub(crate) anti_roll: Vec<AntiRollElement>,
    pub(crate) wheelsets: Vec<PrescribedWheelset>,
    pub(crate) contact_wheelsets: Vec<ContactWheelset>,
    pub(crate) station_m: f64,
    pub(crate) placement: VehiclePlacement,
    pub(crate) readings: Vec<SuspensionReading>,
    pub(crate) anti_roll_readings: Vec<AntiRollReading>,
    /// The force pass's velocity predictor (see [`super::predictor`]).
    pub(crate) predictor: super::predictor::Predictor,
}

impl VehicleInstance {
    /// The model it was built from.
    pub fn model(&self) -> &VehicleModel {
        &self.model
    }

    /// rapier body of each model body, same order as [`VehicleModel::bodies`].
    pub fn bodies(&self) -> &[RigidBodyHandle] {
        &self.bodies
    }

    /// rapier handle of the body with this name.
    pub fn body(&self, name: &str) -> Option<RigidBodyHandle> {
        self.model.body_index(name).map(|i| self.bodies[i])
    }

    /// Suspension elements, same order as [`VehicleModel::suspensions`].
    pub fn suspension(&self) -> &[SuspensionElement] {
        &self.suspension
    }

    /// Anti-roll bars, same order as [`VehicleModel::anti_roll_bars`].
    pub fn anti_roll_bars(&self) -> &[AntiRollElement] {
        &self.anti_roll
    }

    /// Readings of the suspension elements at the last
    /// [`RailSystem::before_step`](super::RailSystem::before_step), same order.
    pub fn readings(&self) -> &[SuspensionReading] {
        &self.readings
    }

    /// Readings of the anti-roll bars at the last
    /// [`RailSystem::before_step`](super::RailSystem::before_step), same order.
    pub fn anti_roll_readings(&self) -> &[AntiRollReading] {
        &self.anti_roll_readings
    }

    /// Wheelsets on the contact ([`Guidance::Contact`](super::Guidance::Contact)).
    pub fn contact_wheelsets(&self) -> &[ContactWheelset] {
        &self.contact_wheelsets
    }

    /// Wheelsets following the rails kinematically
    /// ([`Guidance::Prescribed`](super::Guidance::Prescribed)).
    pub fn prescribed_wheelsets(&self) -> &[PrescribedWheelset] {
        &self.wheelsets
    }

    /// Station of the vehicle centre along the track (from its first body; updated every step)
    /// \[m\].
    pub fn station_m(&self) -> f64 {
        self.station_m
    }

    /// Placement at t = 0.
    pub fn placement(&self) -> &VehiclePlacement {
        &self.placement
    }

    /// Station of the vehicle centre at time `t_s` at the nominal speed \[m\].
    pub fn x_at(&self, t_s: f64) -> f64 {
        self.placement.x_m + self.placement.speed_m_s * t_s
    }
}

/// Energy of a vehicle, in a frame moving with the vehicle's nominal speed \[J\].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    /// Kinetic energy relative to the moving frame.
    pub kinetic_j: f64,
    /// Gravitational potential energy (zero at z = 0).
    pub gravity_j: f64,
    /// Elastic energy of the suspension.
    pub elastic_j: f64,
}

impl Energy {
    /// Sum of all parts.
    pub fn total_j(&self) -> f64 {
        self.kinetic_j + self.gravity_j + self.elastic_j
    }
}
