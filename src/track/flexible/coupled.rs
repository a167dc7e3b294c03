//! The flexible rails stepped with the vehicles: every contact force acts on the rails at the
//! same instant as on the wheels.
//!
//! The vehicles' bodies step by symplectic Euler with the contact forces of the instant of
//! their positions, tₙ. The rails step by HHT-α, whose equation of motion holds at
//! t_{n+1−α_f} with the load `(1 − α_f) Fₙ₊₁ + α_f Fₙ` (Hilber, Hughes & Taylor 1977). So each
//! force pass at tₙ first takes the rails' step from tₙ₋₁ to tₙ ([`FlexibleTrack::begin_coupled_step`]):
//! its free motion, with the response to `α_f Fₙ₋₁` (the last pass's contact forces, kept with
//! their stations), is predicted; the contact is solved against the rail where that step ends
//! ([`FlexibleTrack::contact_motion`]), implicitly in its give under `(1 − α_f) Fₙ`
//! ([`FlexibleTrack::contact_compliance`]); and the step is finished with those forces
//! ([`FlexibleTrack::end_coupled_step`]). Wheel and rail meet at the same instant, and both
//! integrators keep their order. (Evaluating the wheel at tₙ against the rail at
//! t_{n+1−α_f}, as an earlier loop did, is a mismatch of about a step: first order.)

use rapier3d_f64::math::Vector;

use super::FlexibleTrack;

/// A contact force of the last pass: rail, station \[m\], force on the rail (local track
/// frame) \[N\].
pub(super) type PointLoad = (usize, f64, Vector);

impl FlexibleTrack {
    /// Starts the force pass: takes the step to now (of the length the vehicles last stepped,
    /// if any since the rails were settled or last stepped), its free motion and the response
    /// to α_f times the last pass's contact forces predicted.
    pub fn begin_coupled_step(&mut self) {
        self.current.clear();
        let Some(h) = self.pending_s else { return };
        self.prepare(h);
        let af = 1.0 - self.end_weight();
        let previous = std::mem::take(&mut self.previous);
        for &(rail, x, f) in &previous {
            self.add_force(rail, x, f * af);
        }
        self.previous = previous;
        for r in &mut self.rails {
            r.vertical.absorb_loads();
            r.lateral.absorb_loads();
        }
    }

    /// Adds a contact force on rail `rail` at station `x_m` (local track frame) \[N\] to the
    /// step under way (with its weight 1 − α_f; kept for the next step's α_f part).
    pub fn add_contact_force(&mut self, rail: usize, x_m: f64, force_n: Vector) {
        self.current.push((rail, x_m, force_n));
        if self.pending_s.is_some() {
            self.add_force(rail, x_m, force_n * self.end_weight());
        }
    }

    /// Finishes the pass: completes the rails' step to now with the contact forces added, and
    /// notes the step the vehicles take next (`dt_next_s` \[s\]; none when 0).
    pub fn end_coupled_step(&mut self, dt_next_s: f64) {
        if let Some(h) = self.pending_s {
            self.step(h);
        } else {
            // nothing stepped (just settled): drop the loads, the rails stay where they are
            for r in &mut self.rails {
                r.vertical.clear_loads();
                r.lateral.clear_loads();
            }
        }
        self.previous = std::mem::take(&mut self.current);
        self.pending_s = (dt_next_s > 0.0).then_some(dt_next_s);
    }

    /// How far rail `rail` at `x_eval` moves by the end of the step under way per newton of
    /// contact force at `x_load` [m/N], vertical and lateral: (1 − α_f) times the one-step
    /// response, plus the instantaneous bending of the loaded element (zero one-step part when
    /// no step is under way).
    pub fn contact_compliance(&self, rail: usize, x_eval: f64, x_load: f64) -> (f64, f64) {
        if self.pending_s.is_none() {
            return self.coupling_compliance_now(rail, x_eval, x_load);
        }
        self.coupling_compliance(rail, x_eval, x_load)
    }

    /// Rail `rail` at station `x_m` as the contact's search finds it: where it is now carried
    /// on by its velocity over the step under way (its place and slopes to the step's first
    /// order, with the wheel loads: the end of the step without this pass's forces would be far
    /// off, the loads hold the rails down). What is left of its motion over the step enters
    /// the contact's normal approach, [`FlexibleTrack::contact_motion`], with its give under
    /// this pass's forces, [`FlexibleTrack::contact_compliance`]. A search on the rail where it
    /// was at the step's start found the zones' shapes (their lateral curvature, which sets
    /// Hertz's stiffness) and the contact points a step late: first order.
    pub fn contact_deflection(&self, rail: usize, x_m: f64) -> super::RailDeflection {
        let mut d = self.deflection(rail, x_m);
        if let Some(h) = self.pending_s {
            let r = &self.rails[rail.min(1)];
            d.vertical_m += h * d.vertical_velocity_m_s;
            d.lateral_m += h * d.lateral_velocity_m_s;
            d.vertical_slope += h * r.vertical.slope_rate_at(x_m);
            d.lateral_slope += h * r.lateral.slope_rate_at(x_m);
        }
        d
    }

    /// How far rail `rail` at station `x_m` moves over the step under way without this pass's
    /// contact forces beyond where [`FlexibleTrack::contact_deflection`] has it (y lateral, z
    /// vertical) \[m\]; zero when no step is under way.
    pub fn contact_motion(&self, rail: usize, x_m: f64) -> Vector {
        let Some(h) = self.pending_s else {
            return Vector::ZERO;
        };
        let r = &self.rails[rail.min(1)];
        let of = |l: &super::BeamLayer| {
            let (u, v, _) = l.at(x_m);
            l.predicted_displacement(x_m) - (u + h * v)
        };
        Vector::new(0.0, of(&r.lateral), of(&r.vertical))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::flexible::FlexibleTrackConfig;

    /// A wheel (900 kg on a Hertz spring of 1.1e11 N/m^{3/2}) carrying a bogie share (1500 kg
    /// on a 1 MN/m, 15 kN·s/m spring-damper), both in static equilibrium on the flexible rail,
    /// rolling at 50 m/s over a 1 mm, 1 m cosine dip: the wheel by symplectic Euler with the
    /// damper's velocities predicted to its positions' instant (as the time loop's force pass),
    /// the rail by the coupled step, the contact implicit in the rail's give. The wheel's height
    /// after 40 ms at step `h`.
    fn wheel_height(h: f64) -> f64 {
        let (m, k_h, g) = (900.0, 1.1e11, 9.81);
        let (mb, kp, cp) = (1500.0, 1.0e6, 1.5e4);
        let v = 50.0;
        let mut flex = FlexibleTrack::new(FlexibleTrackConfig::default(), 0.0, 2.0).unwrap();
        let total = (m + mb) * g;
        flex.add_force(0, 0.0, Vector::new(0.0, 0.0, -total));
        flex.settle();
        let dip = |x: f64| {
            if (0.5..1.5).contains(&x) {
                -0.5e-3 * (1.0 - (2.0 * std::f64::consts::PI * (x - 0.5)).cos())
            } else {
                0.0
            }
        };
        // heights of the wheel's bottom and of the bogie share (spring at rest 0.5 m apart,
        // preloaded with the bogie's weight)
        let mut z = flex.deflection(0, 0.0).vertical_m - (total / k_h).powf(2.0 / 3.0);
        let (mut zb, mut vz, mut vb) = (z + 0.5, 0.0, 0.0);
        let (mut vz_last, mut vb_last) = (0.0, 0.0);
        for i in 0..(0.04 / h).round() as usize {
            let x = v * i as f64 * h;
            flex.follow(x, x);
            flex.begin_coupled_step();
            let rail =
                flex.contact_deflection(0, x).vertical_m + flex.contact_motion(0, x).z + dip(x);
            let (c, _) = flex.contact_compliance(0, x, x);
            // δ = rail − z − c N(δ), N = K δ^{3/2}: Newton
            let mut d = (rail - z).max(0.0);
            for _ in 0..50 {
                let nf = k_h * d.max(0.0).powf(1.5);
                d -= (d - (rail - z) + c * nf) / (1.0 + c * 1.5 * k_h * d.max(0.0).sqrt());
            }
            let nf = k_h * d.max(0.0).powf(1.5);
            flex.add_contact_force(0, x, Vector::new(0.0, 0.0, -nf));
            flex.end_coupled_step(h);
            let (pz, pb) = if i > 1 {
                (vz + 0.5 * (vz - vz_last), vb + 0.5 * (vb - vb_last))
            } else {
                (vz, vb)
            };
            let spring = kp * (zb - z - 0.5) + cp * (pb - pz) - mb * g;
            (vz_last, vb_last) = (vz, vb);
            vz += h * ((nf + spring) / m - g);
            z += h * vz;
            vb += h * (-spring / mb - g);
            zb += h * vb;
        }
        z
    }

    #[test]
    fn wheel_and_rail_stepped_together_are_second_order() {
        let reference = wheel_height(3.125e-6);
        let e: Vec<f64> = [2e-4, 1e-4, 5e-5]
            .iter()
            .map(|&h| (wheel_height(h) - reference).abs())
            .collect();
        let orders: Vec<f64> = e.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        println!("errors {e:?} m, orders {orders:?}");
        assert!(orders.iter().all(|&o| o > 1.8), "{orders:?}");
    }
}
