//! The force pass before each rapier step: every force element re-applied from the current
//! state (suspension, wheel–rail contact, the flexible rails' step), and the kinematic
//! wheelsets' targets.

use rapier3d_f64::dynamics::{IntegrationParameters, RigidBodySet, RigidBodyVelocity};

use super::{ContactWheelset, RailSystem, SimError};

/// Whether [`RailSystem::place_wheelsets`] moves the prescribed wheelsets or only sets their
/// velocity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Placing {
    /// Pose and velocity (at insertion).
    Teleport,
    /// Velocity only (every step: rapier moves them to their next kinematic position).
    VelocityOnly,
}

/// The gyroscopic torque `−ω × (I ω)` of a body with inertia `inertia_local` about its centre
/// of mass in its link frame [kg·m²], at its angular velocity now, world frame [N·m]: with it
/// as an external torque rapier's `I ω̇ = τ` is Euler's equation `d(I ω)/dt = τ`. Applied in
/// the force pass, with the velocity predicted to the instant of the positions (see
/// [`super::predictor`]); rapier's own explicit term, which lags half a step, is off on the
/// vehicles' bodies.
pub(crate) fn gyroscopic_torque(
    rb: &rapier3d_f64::dynamics::RigidBody,
    inertia_local: &rapier3d_f64::math::Matrix,
) -> rapier3d_f64::math::Vector {
    let r = rapier3d_f64::math::Matrix::from_quat(rb.position().rotation);
    let w = rb.angvel();
    -w.cross(r * (*inertia_local * (r.transpose() * w)))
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
        // the rails step to now with this pass's contact forces (see track::flexible::coupled)
        if let (Some((rear, front)), Some(flex)) = (self.axle_span(), self.flexible.as_mut()) {
            flex.follow(rear, front);
            flex.begin_coupled_step();
        }
        self.predict_velocities(bodies);
        self.apply_forces(bodies, dt_s);
        self.apply_loads(bodies);
        for veh in &self.vehicles {
            veh.predictor.restore(bodies, &veh.bodies);
        }
        if let Some(flex) = &mut self.flexible {
            flex.end_coupled_step(dt_s);
            for w in self
                .vehicles
                .iter_mut()
                .flat_map(|v| &mut v.contact_wheelsets)
            {
                w.refresh_rail_deflection(flex);
            }
        }
        self.set_kinematic_targets(bodies, t + dt_s);
        Ok(())
    }

    /// Sets every vehicle body to its velocity predicted to now (see [`super::predictor`]) and
    /// hands each contact wheelset its mean velocity over the last step.
    fn predict_velocities(&mut self, bodies: &mut RigidBodySet) {
        let on = self.predict_velocities;
        for veh in &mut self.vehicles {
            veh.predictor.predict(bodies, &veh.bodies, on);
            for w in &mut veh.contact_wheelsets {
                if let Some((lin, ang)) = veh.predictor.mean_velocity(w.model_body()) {
                    w.set_step_mean_velocity(lin, ang);
                }
            }
        }
    }

    /// Forgets the velocities of earlier steps in the force pass's velocity predictor (see
    /// [`super::predictor`]): call it after setting a vehicle body's velocity or pose by hand, so
    /// that the next step does not extrapolate the jump.
    pub fn reset_predictor(&mut self) {
        for veh in &mut self.vehicles {
            veh.predictor.reset();
        }
    }

    /// Resets the vehicles' body forces and applies the suspension (its series dampers
    /// advanced over the `dt_s` of the step just taken) and the contact.
    fn apply_forces(&mut self, bodies: &mut RigidBodySet, dt_s: f64) {
        for veh in &mut self.vehicles {
            for (&h, b) in veh.bodies.iter().zip(&veh.model.bodies) {
                if let Some(rb) = bodies.get_mut(h) {
                    rb.reset_forces(false);
                    rb.reset_torques(false);
                    if rb.is_dynamic() {
                        rb.add_torque(gyroscopic_torque(rb, &b.inertia_local_kg_m2), false);
                    }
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
        }
        self.apply_contact(bodies, dt_s);
    }

    /// Evaluates every wheelset's contact (on rayon's pool with
    /// [`super::RailSystemBuilder::parallel_contact`]: the wheelsets are independent, and each
    /// one's result goes to the bodies and rails in the same order as one after another, so the
    /// run is the same to the bit) and applies the forces.
    fn apply_contact(&mut self, bodies: &mut RigidBodySet, dt_s: f64) {
        use rayon::prelude::*;
        let (track, origins, model) = (&self.track, &self.rail_origins, &self.contact);
        if !self.parallel_contact {
            for w in self
                .vehicles
                .iter_mut()
                .flat_map(|v| &mut v.contact_wheelsets)
            {
                w.apply(track, origins, model, bodies, self.flexible.as_mut(), dt_s);
            }
            return;
        }
        let flex = self.flexible.as_ref();
        let shared: &RigidBodySet = bodies;
        let mut wheelsets: Vec<&mut ContactWheelset> = self
            .vehicles
            .iter_mut()
            .flat_map(|v| &mut v.contact_wheelsets)
            .collect();
        let evaluated: Vec<_> = wheelsets
            .par_iter_mut()
            .with_max_len(1)
            .map(|w| w.evaluate(track, origins, model, shared, flex, dt_s))
            .collect();
        for (w, e) in wheelsets.iter().zip(evaluated) {
            w.apply_evaluated(e, bodies, self.flexible.as_mut());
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
