//! A rapier world with a rail system: the simplest way to run a simulation.

use rapier3d_f64::pipeline::PhysicsWorld;

use super::colliders::insert_rail_colliders;
use super::{integration_parameters, RailSystem, SimError, VehicleHandle, VehiclePlacement};
use crate::track::Track;
use crate::vehicle::VehicleModel;

/// A rapier world with a rail system: the simplest way to run a simulation.
pub struct RailWorld {
    /// The rapier world (bodies, colliders, pipeline). Its integration parameters are set by
    /// [`RailWorld::new`]; [`RailWorld::step`] fails unless `num_solver_iterations` is 1.
    pub physics: PhysicsWorld,
    /// The rail plugin.
    pub rail: RailSystem,
}

impl RailWorld {
    /// A world on the given rigid track stepping at `dt_s` \[s\].
    pub fn new(track: impl Into<Track>, dt_s: f64) -> Result<Self, SimError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(SimError::InvalidInput {
                what: "time step [s]".into(),
                value: dt_s,
            });
        }
        Ok(Self::with_system(RailSystem::new(track), dt_s))
    }

    /// A world around a system built with [`RailSystem::builder`], stepping at `dt_s` \[s\]
    /// with the system's gravity.
    pub fn from_system(rail: RailSystem, dt_s: f64) -> Result<Self, SimError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(SimError::InvalidInput {
                what: "time step [s]".into(),
                value: dt_s,
            });
        }
        Ok(Self::with_system(rail, dt_s))
    }

    fn with_system(rail: RailSystem, dt_s: f64) -> Self {
        let mut physics = PhysicsWorld::new();
        physics.gravity = rail.gravity();
        physics.integration_parameters = integration_parameters(dt_s);
        Self { physics, rail }
    }

    /// Inserts a vehicle (see [`RailSystem::insert_vehicle`]).
    pub fn add_vehicle(
        &mut self,
        model: &VehicleModel,
        placement: VehiclePlacement,
    ) -> Result<VehicleHandle, SimError> {
        let p = &mut self.physics;
        self.rail
            .insert_vehicle(model, placement, &mut p.bodies, &mut p.colliders)
    }

    /// Inserts fixed rail colliders along the track from station `from_m` to `to_m` (see
    /// [`insert_rail_colliders`]): rapier's contact between them and the wheelsets is dropped by
    /// the hooks; anything else collides with them.
    pub fn add_rail_colliders(
        &mut self,
        from_m: f64,
        to_m: f64,
    ) -> Vec<rapier3d_f64::geometry::ColliderHandle> {
        insert_rail_colliders(
            self.rail.track(),
            &mut self.physics.colliders,
            from_m,
            to_m,
            10.0,
        )
    }

    /// Time step \[s\].
    pub fn dt_s(&self) -> f64 {
        self.physics.integration_parameters.dt
    }

    /// Simulated time \[s\].
    pub fn time_s(&self) -> f64 {
        self.rail.time_s()
    }

    /// One step: force elements, rapier step, stability check.
    pub fn step(&mut self) -> Result<(), SimError> {
        let dt = self.dt_s();
        let params = self.physics.integration_parameters;
        self.rail.before_step(&mut self.physics.bodies, &params)?;
        let hooks = self.rail.hooks();
        self.physics.step_with_events(&hooks, &());
        self.rail.after_step(&self.physics.bodies, dt)
    }

    /// Steps until the simulated time reaches `t_end_s`, calling `observe` after every step.
    pub fn run_until(
        &mut self,
        t_end_s: f64,
        mut observe: impl FnMut(&RailWorld),
    ) -> Result<(), SimError> {
        let dt = self.dt_s();
        while self.time_s() + 0.5 * dt < t_end_s {
            self.step()?;
            observe(self);
        }
        Ok(())
    }
}
