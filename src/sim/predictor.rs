//! The velocity predictor of the force pass: every force element sees positions and velocities
//! of the same instant.
//!
//! rapier integrates the bodies by symplectic Euler, `v ← v + h a(x, v)`, then `x ← x + h v`:
//! the velocity a body carries between two steps is its mean over the step just taken, half a
//! step behind its position. A force element evaluated with it (a damper, the creep forces,
//! the contact's damping) makes the whole scheme first order in the step. Here the force pass
//! evaluates every element with the velocity predicted to the instant of the positions,
//!
//! ```text
//! v(tₙ) ≈ v̄ₙ + h₋ (v̄ₙ − v̄ₙ₋₁) / (h₋₋ + h₋)
//! ```
//!
//! (`v̄ₙ` rapier's velocity now, the mean over the last step of length `h₋`; `v̄ₙ₋₁` the one
//! before, over `h₋₋`: half a step of the last step's acceleration), which restores the
//! second order at no extra force evaluation (`../shared/notes/time-step-order.md`: 53×
//! smaller at 200 µs in a wheel–bogie model). The bodies' own velocities are put back before
//! rapier steps, so rapier's integration is untouched; the transient creep integrates the
//! mean velocity (the sliding that moved the positions), its forces follow the predicted one.
//!
//! The prediction needs the velocity of the step before: the first step after the vehicle is
//! inserted (or after [`RailSystem::reset_predictor`](super::RailSystem::reset_predictor), which
//! a user calls after setting a body's velocity by hand) uses the velocity as it is.

use rapier3d_f64::dynamics::RigidBodySet;
use rapier3d_f64::math::Vector;

/// A body's linear [m/s] and angular [rad/s] velocity, world frame.
pub type Velocity = (Vector, Vector);

/// The predictor's memory for one vehicle: each body's velocity at the last force pass and the
/// lengths of the last two steps.
#[derive(Clone, Debug, Default)]
pub struct Predictor {
    /// Each body's rapier velocity at the last force pass (None: no step taken since).
    last: Vec<Option<Velocity>>,
    /// The velocities rapier carries now, put back by [`Predictor::restore`].
    now: Vec<Option<Velocity>>,
    /// Lengths of the step before the last and of the last \[s\].
    steps_s: [f64; 2],
    /// Whether the last force pass was followed by a step (set by [`Predictor::stepped`]).
    armed: bool,
}

impl Predictor {
    /// Forgets the velocities of earlier steps: the next pass uses the velocities as they are.
    pub fn reset(&mut self) {
        self.last.iter_mut().for_each(|v| *v = None);
        self.armed = false;
    }

    /// Records that a step of `dt_s` \[s\] followed the last pass (a zero step changes no
    /// velocity and is not counted).
    pub fn stepped(&mut self, dt_s: f64) {
        if dt_s > 0.0 {
            self.steps_s = [self.steps_s[1], dt_s];
            self.armed = true;
        }
    }

    /// Sets each dynamic body of `handles` to its predicted velocity (unless not `on`: then the
    /// velocity stays rapier's), remembering the velocity rapier carries (put back by
    /// [`Predictor::restore`]).
    pub fn predict(
        &mut self,
        bodies: &mut RigidBodySet,
        handles: &[rapier3d_f64::dynamics::RigidBodyHandle],
        on: bool,
    ) {
        self.last.resize(handles.len(), None);
        self.now.clear();
        let [h0, h1] = self.steps_s;
        // v(tₙ) = v̄ + w (v̄ − v̄₋), w = h₋ / (h₋₋ + h₋)
        let w = if on && self.armed && h0 > 0.0 && h1 > 0.0 {
            h1 / (h0 + h1)
        } else {
            0.0
        };
        for (i, &h) in handles.iter().enumerate() {
            let Some(rb) = bodies.get_mut(h).filter(|rb| rb.is_dynamic()) else {
                self.now.push(None);
                continue;
            };
            let v = (rb.linvel(), rb.angvel());
            if let (Some(prev), true) = (self.last[i], w > 0.0) {
                rb.set_linvel(v.0 + w * (v.0 - prev.0), false);
                rb.set_angvel(v.1 + w * (v.1 - prev.1), false);
            }
            self.last[i] = Some(v);
            self.now.push(Some(v));
        }
        self.armed = false;
    }

    /// The mean velocity over the last step of body `i` (rapier's own), if it was predicted.
    pub fn mean_velocity(&self, i: usize) -> Option<Velocity> {
        self.now.get(i).copied().flatten()
    }

    /// Puts rapier's own velocities back on the bodies.
    pub fn restore(
        &self,
        bodies: &mut RigidBodySet,
        handles: &[rapier3d_f64::dynamics::RigidBodyHandle],
    ) {
        for (&h, v) in handles.iter().zip(&self.now) {
            if let (Some(rb), Some(v)) = (bodies.get_mut(h), v) {
                rb.set_linvel(v.0, false);
                rb.set_angvel(v.1, false);
            }
        }
    }
}
