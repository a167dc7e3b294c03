//! Switch-blade sections cut from a rail.

use super::{range_above, Curve, CurvePoint, RailProfile, DEFAULT_SEARCH_DEPTH_M};

impl RailProfile {
    /// A switch-blade section cut from this rail as laid: the head kept from the gauge side up
    /// to `top_width_m` beyond the gauge point (14 mm below the top) towards the field side,
    /// where the top is rounded off (radius 3 mm) and falls away steeply. Same coordinates and
    /// domain as this rail (its origin is not moved to the blade's highest point), so sections
    /// of different widths can be blended; a width reaching the field side gives the rail.
    pub fn blade_section(&self, top_width_m: f64) -> RailProfile {
        let yg = self.gauge_point().unwrap_or_else(|| self.curve.y_min());
        let yc = yg + top_width_m.max(0.0);
        if yc >= self.curve.y_max() {
            return self.clone();
        }
        let (r, steepest) = (0.003, 20.0f64);
        let (zc, dzc) = self.curve.z_dz(yc);
        // a circular arc of radius r tangent to the head at the cut, turning down to the
        // steepest slope; then a straight flank
        let th_c = dzc.atan();
        let th_e = -steepest.atan();
        let (cy, cz) = (yc + r * th_c.sin(), zc - r * th_c.cos());
        let y_e = cy - r * th_e.sin();
        let z_e = cz + r * th_e.cos();
        let f = |y: f64| {
            if y <= yc {
                self.curve.eval(y)
            } else if y <= y_e {
                let phi = ((cy - y) / r).clamp(-1.0, 1.0).asin();
                let c = phi.cos().max(1e-6);
                CurvePoint {
                    z: cz + r * c,
                    dz: phi.tan(),
                    ddz: -1.0 / (r * c * c * c),
                }
            } else {
                CurvePoint {
                    z: z_e - steepest * (y - y_e),
                    dz: -steepest,
                    ddz: 0.0,
                }
            }
        };
        let curve = Curve::from_fn(
            self.curve.y_min(),
            self.curve.y_max(),
            Curve::DEFAULT_STEP_M,
            f,
        )
        .unwrap_or_else(|_| self.curve.clone());
        let default_range = range_above(&curve, DEFAULT_SEARCH_DEPTH_M);
        RailProfile {
            name: format!("{} blade {:.1} mm", self.name, top_width_m * 1e3),
            curve,
            inclination_rad: self.inclination_rad,
            source: self.source.clone(),
            default_range,
            gauge_datum_depth_m: self.gauge_datum_depth_m,
        }
    }
}
