//! The stepping loop: vehicles as rapier bodies, force elements applied before every step.
//!
//! Two ways in:
//! * [`RailSystem`] is the plugin for a user's own rapier loop: build it once with
//!   [`RailSystem::builder`] (track, gravity, contact model), call [`RailSystem::before_step`]
//!   with rapier's [`IntegrationParameters`] before `PhysicsPipeline::step` (it refuses
//!   `num_solver_iterations != 1`) and [`RailSystem::after_step`] after it; pass
//!   [`RailSystem::gravity`] and [`RailSystem::hooks`] (or [`RailContactHooks::wrap`] around
//!   hooks of your own) to the step.
//! * [`RailWorld`] owns a rapier [`PhysicsWorld`](rapier3d_f64::pipeline::PhysicsWorld) and a [`RailSystem`] and steps both.
//!
//! Rules this module follows (measured on rapier3d-f64 0.36, see the README):
//! * `num_solver_iterations = 1`: rapier then integrates external forces by exact symplectic
//!   Euler; with substeps it holds the force constant across them, which is not symplectic and
//!   makes stiff force elements gain energy.
//! * User forces persist in rapier, so every step resets the forces of the vehicle's dynamic
//!   bodies and re-applies every element from the current poses and velocities.
//! * Every force element is evaluated with the bodies' velocities predicted to the instant of
//!   their positions ([`predictor`]): rapier's velocity between steps is the mean over the
//!   last step, half a step behind, which would make the scheme first order.
//! * Forces are applied as a force at the centre of mass plus a torque, with the centre of mass
//!   from the vehicle model, so they are right even before rapier's first step has computed its
//!   world mass properties.
//! * Wheelsets are dynamic bodies held on the rails by the wheel–rail contact force element
//!   ([`crate::contact`]), computed from the current poses before each step and applied with a
//!   force and torque at the centre of mass. rapier's own contact between wheel and rail
//!   colliders is removed by [`RailContactHooks`] (every other pair still collides).
//! * [`Guidance::Prescribed`] instead moves the wheelsets kinematically along the rails (the
//!   analytical model's assumption): no contact forces.
//!
//! The parts: [`error`] (what can go wrong), [`placement`] (where and how a vehicle starts),
//! [`vehicle`] (handles, the inserted vehicle, energy), [`spawn`] (a vehicle's static contact,
//! bodies, colliders and suspension), [`forces`] (the force pass before a step), [`monitor`]
//! (the stability and derailment checks after it), [`loads`] (external loads on bodies), [`hooks`] and [`colliders`] (rapier's wheel–rail contact
//! dropped), [`wheelset`] (the contact force element), [`system`] and [`world`].

pub mod colliders;
pub mod error;
mod flexible;
pub mod forces;
pub mod hooks;
pub mod loads;
pub mod monitor;
pub mod placement;
pub mod predictor;
pub mod spawn;
pub mod statics;
pub mod step_limit;
pub mod system;
pub mod vehicle;
pub mod wheelset;
pub mod world;

pub use colliders::{insert_rail_colliders, vehicle_collision_groups, VEHICLE_GROUP};
pub use error::{Derailed, SimError};
pub use hooks::{ColliderTag, RailContactHooks};
pub use loads::BodyLoad;
pub use monitor::DRIFT_CHECK_EVERY;
pub use placement::{Colliders, Guidance, Start, VehiclePlacement};
pub use statics::{static_equilibrium, StaticEquilibrium, StaticLoad};
pub use system::{RailSystem, RailSystemBuilder};
pub use vehicle::{Energy, VehicleHandle, VehicleInstance};
pub use wheelset::{rail_origins, ContactWheelset, PrescribedWheelset, WheelOnRail, YqWatch};
pub use world::RailWorld;

use rapier3d_f64::dynamics::IntegrationParameters;
use rapier3d_f64::math::Vector;

/// Gravity vector of the track frame [m/s²] (standard gravity along −z): the default of
/// [`RailSystemBuilder::gravity`].
pub const GRAVITY: Vector = Vector::new(0.0, 0.0, -crate::STANDARD_GRAVITY_M_S2);

/// rapier integration parameters for force-element dynamics at time step `dt_s` \[s\]:
/// one solver iteration (exact symplectic Euler for external forces).
pub fn integration_parameters(dt_s: f64) -> IntegrationParameters {
    IntegrationParameters {
        dt: dt_s,
        num_solver_iterations: 1,
        ..Default::default()
    }
}
