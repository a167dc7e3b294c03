//! Where each wheel's flange is against its rail after an evaluation: the wheel's lift, and
//! its flange tip's height over the rail top and place across the rail head; and the watch on
//! each wheel's Y/Q that a derailment reports.

use rapier3d_f64::math::Vector;

use super::ContactWheelset;
use crate::contact::geometry::{Side, WheelsetPose};
use crate::contact::quasi_static::climb::flange_nadal_limit;
use crate::track::flexible::RailDeflection;
use crate::track::Track;

/// One wheel against its rail at the last evaluation (local track frame at the axle).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelOnRail {
    /// Rise of the wheel's tread datum circle (its lowest point) over the rail top since the
    /// wheelset was placed \[m\] (positive: lifted; the Hertz approach makes it slightly
    /// negative under load).
    pub lift_m: f64,
    /// Height of the flange tip's lowest point over the rail's top \[m\] (negative while the
    /// flange hangs beside the head).
    pub tip_over_top_m: f64,
    /// How far the flange tip lies across the rail's gauge point (14 mm below the top),
    /// towards the field side \[m\] (negative while the flange is inside the gauge).
    pub tip_beyond_gauge_m: f64,
}

impl WheelOnRail {
    /// Whether the wheel has derailed: its flange tip above the rail top and across the gauge
    /// corner (the wheel runs on its flange over the head), or the wheel lifted by more than
    /// the flange's height `flange_height_m`.
    pub fn derailed(&self, flange_height_m: f64) -> bool {
        (self.tip_over_top_m > 0.0 && self.tip_beyond_gauge_m > 0.0)
            || self.lift_m > flange_height_m
    }
}

/// The running watch on one wheel's derailment quotient.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct YqWatch {
    /// Largest Y/Q so far.
    pub y_q_max: f64,
    /// Length of the current run of Y/Q above Nadal's limit at the wheel's largest contact
    /// angle \[s\] (0 when below, and on the tread, where the limit is negative).
    pub above_nadal_s: f64,
    /// The longest run of Y/Q above Nadal's limit so far \[s\].
    pub longest_above_nadal_s: f64,
}

/// The lowest point of the wheel's slice at profile coordinate `s` of radius `r`.
fn lowest(pose: &WheelsetPose, sign: f64, datum_m: f64, s: f64, r: f64) -> Vector {
    let a = pose.axle;
    let centre = pose.centre_m + a * (sign * (datum_m + s));
    let inv_len = 1.0 / (1.0 - a.z * a.z).max(1e-24).sqrt();
    centre - (Vector::Z - a * a.z) * (r * inv_len)
}

impl ContactWheelset {
    /// Updates wheel `k`'s place against its (stock) rail from the pose of this evaluation.
    pub(super) fn update_flange_state(
        &mut self,
        k: usize,
        track: &Track,
        origin_m: f64,
        d: &RailDeflection,
        pose: &WheelsetPose,
    ) {
        let side = Side::BOTH[k];
        let sg = side.sign();
        let origin = origin_m + sg * d.lateral_m;
        let top = d.vertical_m;
        let datum = lowest(
            pose,
            sg,
            self.datum_m,
            0.0,
            self.radius_m + self.wheel.curve.z(0.0),
        );
        let clearance = datum.z - top;
        let rest = *self.rest_clearance_m[k].get_or_insert(clearance);
        let mut state = WheelOnRail {
            lift_m: clearance - rest,
            tip_over_top_m: f64::NEG_INFINITY,
            tip_beyond_gauge_m: f64::NEG_INFINITY,
        };
        if let Some(f) = self.flange {
            let tip = lowest(
                pose,
                sg,
                self.datum_m,
                f.tip_s_m,
                self.radius_m + self.wheel.curve.z(f.tip_s_m),
            );
            // the rail's origin sits at half the gauge less its gauge point (`rail_origins`)
            let gauge_y = sg * (0.5 * track.gauge_m - origin_m + origin);
            state.tip_over_top_m = tip.z - top;
            state.tip_beyond_gauge_m = sg * (tip.y - gauge_y);
        }
        self.on_rail[k] = state;
    }

    /// Wheel `k` (0 left, 1 right) against its rail at the last evaluation.
    pub fn wheel_on_rail(&self, k: usize) -> WheelOnRail {
        self.on_rail[k]
    }

    /// Lift of wheel `k` over its rail since the wheelset was placed \[m\].
    pub fn wheel_lift_m(&self, k: usize) -> f64 {
        self.on_rail[k].lift_m
    }

    /// The flange's height over the tread datum \[m\] (infinite for a profile without one).
    pub fn flange_height_m(&self) -> f64 {
        self.flange.map_or(f64::INFINITY, |f| f.height_m)
    }

    /// The watch on wheel `k`'s Y/Q.
    pub fn y_q_watch(&self, k: usize) -> YqWatch {
        self.y_q_watch[k]
    }

    /// Wheel `k`'s derailment quotient Y/Q now (Y the rails' lateral force towards the track
    /// centre, Q their vertical force; zero when lifted) and Nadal's limit at its largest
    /// contact angle with friction `mu` where that is flange contact (None on the tread or
    /// lifted; see [`flange_nadal_limit`]).
    pub fn y_q(&self, k: usize, mu: f64) -> (f64, Option<f64>) {
        let sg = Side::BOTH[k].sign();
        let (mut y, mut q, mut gamma) = (0.0, 0.0, f64::NEG_INFINITY);
        for p in self.all_patches(k) {
            y -= sg * p.force_n.y;
            q += p.force_n.z;
            gamma = gamma.max(p.point.contact_angle_rad);
        }
        if q <= 0.0 {
            return (0.0, None);
        }
        (y / q, flange_nadal_limit(gamma, mu))
    }

    /// Advances the Y/Q watches by a step of `dt_s` with friction `mu`.
    pub(crate) fn watch_y_q(&mut self, mu: f64, dt_s: f64) {
        for k in 0..2 {
            let (yq, nadal) = self.y_q(k, mu);
            let w = &mut self.y_q_watch[k];
            w.y_q_max = w.y_q_max.max(yq);
            // (Nadal's limit means something on the flange only)
            let above = nadal.is_some_and(|l| yq > l);
            w.above_nadal_s = if above { w.above_nadal_s + dt_s } else { 0.0 };
            w.longest_above_nadal_s = w.longest_above_nadal_s.max(w.above_nadal_s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derailed_on_the_head_or_lifted_past_the_flange() {
        let on = |lift, over, beyond| WheelOnRail {
            lift_m: lift,
            tip_over_top_m: over,
            tip_beyond_gauge_m: beyond,
        };
        let h = 0.028;
        assert!(!on(0.0, -0.028, -0.01).derailed(h));
        // climbing: the tip still below the top, or above it but inside the gauge
        assert!(!on(0.02, -0.008, 0.002).derailed(h));
        assert!(!on(0.029, 0.001, -0.001).derailed(0.03));
        assert!(on(0.029, 0.001, 0.001).derailed(h));
        assert!(on(0.0281, -0.001, -0.01).derailed(h));
    }
}
