//! The force pass before each rapier step: every force element re-applied from the current
//! state (suspension, wheel–rail contact, the flexible rails' step), and the kinematic
//! wheelsets' targets.

use rapier3d_f64::dynamics::{IntegrationParameters, RigidBodySet, RigidBodyVelocity};

use super::{RailSystem, SimError};

/// Whether [`RailSystem::place_wheelsets`] moves the prescribed wheelsets or only sets their
/// velocity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Placing {
    /// Pose and velocity (at insertion).
    Teleport,
    /// Velocity only (every step: rapier moves them to their next kinematic position).
    VelocityOnly,
}

/// Checks that rapier's integration parameters suit the force elements.
pub(crate) fn check_parameters(params: &IntegrationParameters) -> Result<(), SimError> {
    if params.num_solver_iterations != 1 {
        return Err(SimError::SolverIterations {
            found: params.num_solver_iterations,
        });
    }
    if !(params.dt.is_finite() && params.dt >= 0.0) {
        return Err(SimError::InvalidInput {
            what: "time step [s]".into(),
            value: params.dt,
        });
    }
    Ok(())
}

impl RailSystem {
    /// Sets the prescribed wheelsets' velocity at `t_s` and, with [`Placing::Teleport`], their
    /// pose too.
    pub(crate) fn place_wheelsets(&self, bodies: &mut RigidBodySet, t_s: f64, placing: Placing) {
        for veh in &self.vehicles {
            for w in &veh.wheelsets {
                let (pose, lin, ang) = w.state(
                    &self.track,
                    veh.placement.x_m,
                    veh.x_at(t_s),
                    veh.placement.speed_m_s,
                );
                if let Some(rb) = bodies.get_mut(w.body) {
                    if placing == Placing::Teleport {
                        rb.set_position(pose, false);
                    }
                    rb.set_vels(RigidBodyVelocity::new(lin, ang), false);
                }
            }
        }
    }

    /// Call before each `PhysicsPipeline::step` with the step's integration parameters: resets
    /// the forces of the vehicles' dynamic bodies, re-applies every force element (suspension,
    /// wheel–rail contact) from the current state, steps the flexible rails, and sets the
    /// kinematic wheelsets' targets for the end of the step. Fails, changing nothing, if
    /// `params.num_solver_iterations` is not 1 (see [`integration_parameters`](super::integration_parameters))
    /// or the time step is not a finite non-negative number.
    pub fn before_step(
        &mut self,
        bodies: &mut RigidBodySet,
        params: &IntegrationParameters,
    ) -> Result<(), SimError> {
        check_parameters(params)?;
        let dt_s = params.dt;
        let t = self.time_s;
        self.place_wheelsets(bodies, t, Placing::VelocityOnly);
        if let (Some((rear, front)), Some(flex)) = (self.axle_span(), self.flexible.as_mut()) {
            flex.follow(rear, front);
            flex.prepare(dt_s);
        }
        self.apply_forces(bodies, dt_s);
        self.apply_loads(bodies);
        if let Some(flex) = &mut self.flexible {
            flex.step(dt_s);
        }
        self.set_kinematic_targets(bodies, t + dt_s);
        Ok(())
    }

    /// Resets the vehicles' body forces and applies the suspension (its series dampers
    /// advanced over the `dt_s` of the step just taken) and the contact.
    fn apply_forces(&mut self, bodies: &mut RigidBodySet, dt_s: f64) {
        for veh in &mut self.vehicles {
            for &h in &veh.bodies {
                if let Some(rb) = bodies.get_mut(h) {
                    rb.reset_forces(false);
                    rb.reset_torques(false);
                }
            }
            veh.readings.clear();
            for e in &mut veh.suspension {
                if let Some(r) = e.apply(bodies, dt_s) {
                    veh.readings.push(r);
                }
            }
            veh.anti_roll_readings.clear();
            for bar in &veh.anti_roll {
                if let Some(r) = bar.apply(bodies) {
                    veh.anti_roll_readings.push(r);
                }
            }
            for w in &mut veh.contact_wheelsets {
                w.apply(
                    &self.track,
                    &self.rail_origins,
                    &self.contact,
                    bodies,
                    self.flexible.as_mut(),
                    dt_s,
                );
            }
        }
    }

    /// The prescribed wheelsets' poses at `t_end_s` as rapier's next kinematic positions.
    fn set_kinematic_targets(&self, bodies: &mut RigidBodySet, t_end_s: f64) {
        for veh in &self.vehicles {
            for w in &veh.wheelsets {
                let (pose, _, _) = w.state(
                    &self.track,
                    veh.placement.x_m,
                    veh.x_at(t_end_s),
                    veh.placement.speed_m_s,
                );
                if let Some(rb) = bodies.get_mut(w.body) {
                    rb.set_next_kinematic_position(pose);
                }
            }
        }
    }
}
