//! The stability monitor after each rapier step: every body finite and enabled, the axles
//! inside the flexible rails' window, and (every [`DRIFT_CHECK_EVERY`] steps) every body near
//! its nominal motion; a run that goes unstable stops with a message saying when and where.

use rapier3d_f64::dynamics::RigidBodySet;
use rapier3d_f64::math::Vector;

use super::error::Derailed;
use super::{RailSystem, SimError, VehicleInstance};
use crate::contact::geometry::Side;
use crate::track::Track;

/// Steps between two checks of the bodies' distance from their nominal motion (the finite-state
/// check runs every step).
pub const DRIFT_CHECK_EVERY: u64 = 8;

/// The body furthest from its nominal position and the fastest relative to the nominal motion:
/// (body index, distance \[m\]) and (body index, speed [m/s]).
type Drift = ((usize, f64), (usize, f64));

impl RailSystem {
    /// Call after each step of length `dt_s`: advances the time and checks that every body is
    /// finite and enabled (rapier disables bodies whose state went non-finite) and, every
    /// [`DRIFT_CHECK_EVERY`] steps, near its nominal position on the track and not flying off.
    pub fn after_step(&mut self, bodies: &RigidBodySet, dt_s: f64) -> Result<(), SimError> {
        self.time_s += dt_s;
        self.steps += 1;
        for veh in &mut self.vehicles {
            veh.predictor.stepped(dt_s);
        }
        let t = self.time_s;
        for veh in &mut self.vehicles {
            update_station(veh, &self.track, bodies, t);
        }
        self.check_flexible_window()?;
        if self.steps == 1 {
            self.check_step_limit(bodies, dt_s)?;
        }
        self.check_derailment(dt_s)?;
        let drift_check = self.steps % DRIFT_CHECK_EVERY == 0;
        for veh in &self.vehicles {
            let (worst, fastest) = check_bodies(veh, &self.track, bodies, t, drift_check)?;
            let lim = &veh.placement;
            if worst.1 > lim.instability_limit_m || fastest.1 > lim.instability_speed_m_s {
                return Err(drifted(veh, bodies, t, worst, fastest));
            }
            if veh
                .readings
                .iter()
                .any(|r| !r.force_on_parent_n.is_finite())
            {
                return Err(SimError::Unstable {
                    time_s: t,
                    x_m: veh.station_m,
                    vehicle: veh.model.name.clone(),
                    body: "suspension".into(),
                    what: "non-finite suspension force".into(),
                });
            }
        }
        Ok(())
    }

    /// Advances every wheel's Y/Q watch and stops at the first derailed wheel.
    fn check_derailment(&mut self, dt_s: f64) -> Result<(), SimError> {
        let mu = self.contact.material().friction;
        for veh in &mut self.vehicles {
            for w in &mut veh.contact_wheelsets {
                w.watch_y_q(mu, dt_s);
                for (k, side) in Side::BOTH.into_iter().enumerate() {
                    let on = w.wheel_on_rail(k);
                    if !on.derailed(w.flange_height_m()) {
                        continue;
                    }
                    let how = if on.lift_m > w.flange_height_m() {
                        format!(
                            "lifted past its flange's height ({:.4} m)",
                            w.flange_height_m()
                        )
                    } else {
                        format!(
                            "runs on its flange over the rail head (the flange tip {:.4} m above the rail top, {:.4} m across the gauge point)",
                            on.tip_over_top_m, on.tip_beyond_gauge_m
                        )
                    };
                    let watch = w.y_q_watch(k);
                    return Err(SimError::Derailed(Box::new(Derailed {
                        time_s: self.time_s,
                        station_m: w.station_m(),
                        vehicle: veh.model.name.clone(),
                        wheelset: veh.model.bodies[w.model_body()].name.clone(),
                        side: side.name().into(),
                        how,
                        wheel_lift_m: on.lift_m,
                        y_q_max: watch.y_q_max,
                        y_q_duration_s: watch.longest_above_nadal_s,
                    })));
                }
            }
        }
        Ok(())
    }

    /// Every contact axle at least 1 m inside the flexible rails' window.
    fn check_flexible_window(&self) -> Result<(), SimError> {
        let Some(flex) = &self.flexible else {
            return Ok(());
        };
        let (start, end) = (flex.start_m(), flex.end_m());
        for w in self.vehicles.iter().flat_map(|v| &v.contact_wheelsets) {
            let x = w.station_m();
            if !(x >= start + 1.0 && x <= end - 1.0) {
                return Err(SimError::OutsideFlexibleTrack {
                    time_s: self.time_s,
                    x_m: x,
                    start_m: start,
                    end_m: end,
                });
            }
        }
        Ok(())
    }
}

/// The vehicle's station: from its first body when it runs on the contact, else nominal.
fn update_station(veh: &mut VehicleInstance, track: &Track, bodies: &RigidBodySet, t: f64) {
    if veh.contact_wheelsets.is_empty() {
        veh.station_m = veh.x_at(t);
    } else if let Some(rb) = veh.bodies.first().and_then(|&h| bodies.get(h)) {
        let s0 = veh.station_m + veh.model.bodies[0].pose.translation.x;
        veh.station_m = track.alignment.project(rb.position().translation, s0)
            - veh.model.bodies[0].pose.translation.x;
    }
}

/// Checks that every body of the vehicle is present, enabled and finite; with `drift_check`
/// also measures how far each is from its nominal motion.
fn check_bodies(
    veh: &VehicleInstance,
    track: &Track,
    bodies: &RigidBodySet,
    t: f64,
    drift_check: bool,
) -> Result<Drift, SimError> {
    let x = veh.station_m;
    let mut worst = (0usize, 0.0f64);
    let mut fastest = (0usize, 0.0f64);
    for (i, &h) in veh.bodies.iter().enumerate() {
        let body = &veh.model.bodies[i];
        let unstable = |what: String| SimError::Unstable {
            time_s: t,
            x_m: x,
            vehicle: veh.model.name.clone(),
            body: body.name.clone(),
            what,
        };
        let Some(rb) = bodies.get(h) else {
            return Err(unstable(
                "the body was removed from the rigid-body set".into(),
            ));
        };
        if !rb.is_enabled() {
            return Err(unstable(
                "rapier disabled the body (its state went non-finite)".into(),
            ));
        }
        let p = rb.position().translation;
        if !(p.is_finite() && rb.linvel().is_finite() && rb.angvel().is_finite()) {
            return Err(unstable(format!("non-finite state: position {p:?}")));
        }
        // the distance from the nominal motion: every DRIFT_CHECK_EVERY steps (the track
        // frames cost more than the rest of the check)
        if !drift_check {
            continue;
        }
        let frame = track.frame(x + body.pose.translation.x);
        let nominal = frame.to_world(Vector::new(
            0.0,
            body.pose.translation.y,
            body.pose.translation.z,
        ));
        let dev = (p - nominal).length();
        if dev > worst.1 {
            worst = (i, dev);
        }
        let dv = (rb.linvel() - frame.rotation * Vector::new(veh.placement.speed_m_s, 0.0, 0.0))
            .length();
        if dv > fastest.1 {
            fastest = (i, dv);
        }
    }
    Ok((worst, fastest))
}

/// The error for a vehicle whose bodies drifted beyond its placement's limits, naming the body
/// and the suspension element carrying the largest dynamic force now (K d + C ḋ).
fn drifted(
    veh: &VehicleInstance,
    bodies: &RigidBodySet,
    t: f64,
    worst: (usize, f64),
    fastest: (usize, f64),
) -> SimError {
    let lim = &veh.placement;
    let element = veh
        .suspension
        .iter()
        .filter_map(|e| {
            e.evaluate(bodies)
                .map(|r| ((r.force_on_parent_n + e.preload_n).length(), e))
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(f, e)| {
            format!(
                "; largest dynamic suspension force {f:.3e} N in `{}`",
                veh.model.suspensions[e.model_index].name
            )
        })
        .unwrap_or_default();
    let (body, what) = if fastest.1 > lim.instability_speed_m_s {
        (fastest.0, format!("moving at {:.1} m/s relative to the vehicle's nominal motion (limit {:.1} m/s; the fastest body){element}", fastest.1, lim.instability_speed_m_s))
    } else {
        (
            worst.0,
            format!(
                "{:.3} m from its nominal position (limit {:.3} m; the body furthest off){element}",
                worst.1, lim.instability_limit_m
            ),
        )
    };
    SimError::Unstable {
        time_s: t,
        x_m: veh.station_m,
        vehicle: veh.model.name.clone(),
        body: veh.model.bodies[body].name.clone(),
        what,
    }
}
