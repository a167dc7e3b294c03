//! The explicit step's stability limit. rapier integrates the bodies with the symplectic
//! Euler step, stable for an undamped oscillator only while ω·dt < 2. At a vehicle's first
//! step its stiffest couplings are checked against it — each suspension element's axes
//! (ω² = k (1/m₁ + 1/m₂), the two bodies' masses) and each wheelset on its rails (ω² = the
//! linearised Hertz stiffness 3N/(2δ) of its patches over the wheelset's mass, and their roll
//! stiffness Σ k (y − ȳ)² over its roll moment of inertia) — so that a
//! time step too long for them stops at once, saying which coupling and what step would do,
//! instead of blowing up as a "derailment" a few steps later. Stiffness grows with the
//! contact load (as N^⅓): this is a necessary condition, not a sufficient one.

use rapier3d_f64::dynamics::RigidBodySet;

use super::{RailSystem, SimError, VehicleInstance};

/// The explicit step's limit of ω·dt.
pub const OMEGA_DT_LIMIT: f64 = 2.0;

/// The stiffest coupling of `veh`: (what, ω \[rad/s\]).
fn stiffest(veh: &VehicleInstance, bodies: &RigidBodySet) -> Option<(String, f64)> {
    let model = &veh.model;
    let mass = |i: usize| model.bodies.get(i).map_or(f64::INFINITY, |b| b.mass_kg);
    let mut worst: Option<(String, f64)> = None;
    let mut consider = |what: String, omega: f64| {
        if omega.is_finite() && worst.as_ref().is_none_or(|w| omega > w.1) {
            worst = Some((what, omega));
        }
    };
    for e in &model.suspensions {
        let inv_m = 1.0 / mass(e.parent) + 1.0 / mass(e.child);
        let k = e.stiffness_n_per_m;
        for (axis, k) in ["x", "y", "z"].into_iter().zip([k.x, k.y, k.z]) {
            consider(
                format!("suspension element `{}` ({axis}: {k:.3e} N/m)", e.name),
                (k * inv_m).sqrt(),
            );
        }
    }
    for w in &veh.contact_wheelsets {
        let Some(rb) = bodies.get(w.body()) else {
            continue;
        };
        let name = model
            .bodies
            .get(w.model_body())
            .map_or("?", |b| b.name.as_str());
        // each patch's linearised stiffness and lateral place (track frame)
        let springs: Vec<(f64, f64)> = (0..2)
            .flat_map(|s| w.patches(s))
            .filter(|p| p.hertz.approach_m > 0.0)
            .map(|p| {
                let k = 1.5 * p.hertz.normal_force_n / p.hertz.approach_m;
                (k, p.point.y_track_m)
            })
            .collect();
        let k: f64 = springs.iter().map(|s| s.0).sum();
        consider(
            format!("the wheel–rail contact of `{name}` (Hertz, {k:.3e} N/m)"),
            (k / rb.mass()).sqrt(),
        );
        // its roll on the patches: Σ k (y − ȳ)² about their stiffness centre, over the roll
        // moment of inertia (the link's x axis, along the track)
        if k > 0.0 {
            let centre = springs.iter().map(|s| s.0 * s.1).sum::<f64>() / k;
            let k_roll: f64 = springs.iter().map(|s| s.0 * (s.1 - centre).powi(2)).sum();
            let i_roll = model
                .bodies
                .get(w.model_body())
                .map_or(f64::INFINITY, |b| b.inertia_local_kg_m2.x_axis.x);
            consider(
                format!(
                    "the roll of `{name}` on its wheel–rail contact ({k_roll:.3e} N·m/rad, \
                     roll inertia {i_roll:.3e} kg·m²)"
                ),
                (k_roll / i_roll).sqrt(),
            );
        }
    }
    worst
}

impl RailSystem {
    /// Checks the step `dt_s` against every vehicle's stiffest coupling (see the module
    /// documentation); called once, after the first step, when the contact is known.
    pub(crate) fn check_step_limit(
        &self,
        bodies: &RigidBodySet,
        dt_s: f64,
    ) -> Result<(), SimError> {
        for veh in &self.vehicles {
            if let Some((what, omega)) = stiffest(veh, bodies) {
                if omega * dt_s > OMEGA_DT_LIMIT {
                    return Err(SimError::StepTooLong {
                        vehicle: veh.model.name.clone(),
                        what,
                        omega_rad_s: omega,
                        dt_s,
                        limit_s: OMEGA_DT_LIMIT / omega,
                    });
                }
            }
        }
        Ok(())
    }
}
