//! The flexible rails under the vehicles: the window of beams that follows the axles, set to
//! its static deflection when a vehicle is inserted.

use rapier3d_f64::math::Vector;

use super::{RailSystem, SimError};
use crate::track::flexible::FlexibleTrack;

impl RailSystem {
    /// Stations of the rearmost and foremost contact axles of all vehicles \[m\].
    pub(crate) fn axle_span(&self) -> Option<(f64, f64)> {
        let mut span: Option<(f64, f64)> = None;
        for w in self.vehicles.iter().flat_map(|v| &v.contact_wheelsets) {
            let s = w.station_m();
            span = Some(span.map_or((s, s), |(a, b)| (a.min(s), b.max(s))));
        }
        span
    }

    /// Builds the flexible-rail window around every contact axle (the ones already running and
    /// `new_axles`: station and static wheel load \[N\]) and sets it to its static deflection
    /// under their static loads. Returns the rail deflection under each of `new_axles` (the
    /// mean of its two rails, the loaded element's own bending under the load included: where
    /// the wheel sits in equilibrium) \[m\], empty on rigid rails.
    pub(crate) fn settle_flexible(
        &mut self,
        new_axles: &[(f64, f64)],
    ) -> Result<Vec<f64>, SimError> {
        let Some(config) = self.track.flexible.clone() else {
            return Ok(Vec::new());
        };
        let mut axles: Vec<(f64, f64)> = self
            .vehicles
            .iter()
            .flat_map(|v| &v.contact_wheelsets)
            .map(|w| (w.station_m(), w.static_wheel_load_n()))
            .collect();
        axles.extend_from_slice(new_axles);
        if axles.is_empty() {
            return Ok(Vec::new());
        }
        let rear = axles.iter().map(|a| a.0).fold(f64::INFINITY, f64::min);
        let front = axles.iter().map(|a| a.0).fold(f64::NEG_INFINITY, f64::max);
        // a turnout's switch panel: stock rail and blade as one beam on the transfer side
        let mut sections = [None, None];
        if let Some(t) = &self.track.turnout {
            sections[t.transfer_rail] = Some(t.beam_sections(
                config.ei_vertical_n_m2(),
                config.ei_lateral_n_m2(),
                config.rail_mass_kg_per_m,
            ));
        }
        let mut flex = FlexibleTrack::with_rail_sections(config, rear, front, sections)?;
        for &(x, load) in &axles {
            for k in 0..2 {
                flex.add_force(k, x, Vector::new(0.0, 0.0, -load));
            }
        }
        flex.settle();
        let under: Vec<f64> = new_axles
            .iter()
            .map(|&(x, load)| {
                0.5 * (0..2)
                    .map(|k| {
                        flex.deflection(k, x).vertical_m
                            - flex.coupling_compliance_now(k, x, x).0 * load
                    })
                    .sum::<f64>()
            })
            .collect();
        self.flexible = Some(flex);
        Ok(under)
    }
}
