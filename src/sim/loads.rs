//! External loads on vehicle bodies (a lateral push, wind, an impact): a force given in the
//! local track frame at the body, ramped in and held over a time window, applied at the
//! body's centre of mass with the force elements before each step.

use rapier3d_f64::dynamics::RigidBodySet;
use rapier3d_f64::math::Vector;

use super::{RailSystem, SimError, VehicleHandle};

/// A force on one body over a time window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyLoad {
    /// The force in the local track frame at the body (x along the track, y left, z up) \[N\].
    pub force_n: Vector,
    /// When it starts \[s\].
    pub from_s: f64,
    /// How long it takes to grow linearly from zero to full \[s\] (0: a step).
    pub ramp_s: f64,
    /// When it stops \[s\] (infinite: never).
    pub until_s: f64,
}

impl BodyLoad {
    /// The force at time `t_s` \[N\].
    pub fn at(&self, t_s: f64) -> Vector {
        if t_s < self.from_s || t_s >= self.until_s {
            return Vector::ZERO;
        }
        let share = if self.ramp_s > 0.0 {
            ((t_s - self.from_s) / self.ramp_s).min(1.0)
        } else {
            1.0
        };
        self.force_n * share
    }
}

/// A load attached to a vehicle body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AttachedLoad {
    pub vehicle: usize,
    pub body: usize,
    pub load: BodyLoad,
}

impl RailSystem {
    /// Applies `load` to the body named `body` of vehicle `vehicle` from now on. Fails if the
    /// vehicle or body does not exist or a value is not finite (`until_s` may be infinite).
    pub fn add_load(
        &mut self,
        vehicle: VehicleHandle,
        body: &str,
        load: BodyLoad,
    ) -> Result<(), SimError> {
        let veh = self
            .vehicles
            .get(vehicle.0)
            .ok_or(SimError::NoSuchVehicle(vehicle))?;
        let Some(index) = veh.model.body_index(body) else {
            return Err(SimError::InvalidInput {
                what: format!(
                    "load on body `{body}`: no such body in `{}`",
                    veh.model.name
                ),
                value: f64::NAN,
            });
        };
        for (what, v) in [
            ("force x [N]", load.force_n.x),
            ("force y [N]", load.force_n.y),
            ("force z [N]", load.force_n.z),
            ("from [s]", load.from_s),
            ("ramp [s]", load.ramp_s),
        ] {
            if !v.is_finite() || (what == "ramp [s]" && v < 0.0) {
                return Err(SimError::InvalidInput {
                    what: format!("load on body `{body}`: {what}"),
                    value: v,
                });
            }
        }
        if !(load.until_s > load.from_s) {
            return Err(SimError::InvalidInput {
                what: format!("load on body `{body}`: until [s] (after from)"),
                value: load.until_s,
            });
        }
        self.loads.push(AttachedLoad {
            vehicle: vehicle.0,
            body: index,
            load,
        });
        Ok(())
    }

    /// Adds the external loads at the current time to their bodies.
    pub(crate) fn apply_loads(&self, bodies: &mut RigidBodySet) {
        let t = self.time_s;
        for l in &self.loads {
            let f = l.load.at(t);
            if f == Vector::ZERO {
                continue;
            }
            let Some(veh) = self.vehicles.get(l.vehicle) else {
                continue;
            };
            let x = veh.station_m + veh.model.bodies[l.body].pose.translation.x;
            let world = self.track.frame(x).rotation * f;
            if let Some(rb) = bodies.get_mut(veh.bodies[l.body]) {
                rb.add_force(world, false);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_load_ramps_in_and_stops() {
        let l = BodyLoad {
            force_n: Vector::new(0.0, 100.0, 0.0),
            from_s: 1.0,
            ramp_s: 2.0,
            until_s: 4.0,
        };
        assert_eq!(l.at(0.5), Vector::ZERO);
        assert!((l.at(2.0).y - 50.0).abs() < 1e-12);
        assert!((l.at(3.5).y - 100.0).abs() < 1e-12);
        assert_eq!(l.at(4.0), Vector::ZERO);
    }
}
