//! Analytic rail heads: arcs and lines (EN 13674-1 60E1, UIC 861-3 UIC60), inclined exactly.

use std::f64::consts::FRAC_PI_2;

use super::{range_above, Curve, CurvePoint, RailProfile, RailSource, DEFAULT_SEARCH_DEPTH_M};

/// A piece of an analytic rail head: a circular arc or a line, parametrised along increasing y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Segment {
    /// Points `c + R (sin θ, cos θ)` for θ in [θ0, θ1] (θ from +z towards +y).
    Arc {
        cy: f64,
        cz: f64,
        r: f64,
        th0: f64,
        th1: f64,
    },
    /// From (y0, z0) to (y1, z1).
    Line { y0: f64, z0: f64, y1: f64, z1: f64 },
}

impl Segment {
    pub(super) fn rotate(self, beta: f64) -> Segment {
        let rot = |y: f64, z: f64| {
            (
                y * beta.cos() - z * beta.sin(),
                y * beta.sin() + z * beta.cos(),
            )
        };
        match self {
            Segment::Arc {
                cy,
                cz,
                r,
                th0,
                th1,
            } => {
                let (cy, cz) = rot(cy, cz);
                Segment::Arc {
                    cy,
                    cz,
                    r,
                    th0: th0 - beta,
                    th1: th1 - beta,
                }
            }
            Segment::Line { y0, z0, y1, z1 } => {
                let (y0, z0) = rot(y0, z0);
                let (y1, z1) = rot(y1, z1);
                Segment::Line { y0, z0, y1, z1 }
            }
        }
    }
    pub(super) fn mirror(self) -> Segment {
        match self {
            Segment::Arc {
                cy,
                cz,
                r,
                th0,
                th1,
            } => Segment::Arc {
                cy: -cy,
                cz,
                r,
                th0: -th1,
                th1: -th0,
            },
            Segment::Line { y0, z0, y1, z1 } => Segment::Line {
                y0: -y1,
                z0: z1,
                y1: -y0,
                z1: z0,
            },
        }
    }
    pub(super) fn shift(self, dy: f64, dz: f64) -> Segment {
        match self {
            Segment::Arc {
                cy,
                cz,
                r,
                th0,
                th1,
            } => Segment::Arc {
                cy: cy + dy,
                cz: cz + dz,
                r,
                th0,
                th1,
            },
            Segment::Line { y0, z0, y1, z1 } => Segment::Line {
                y0: y0 + dy,
                z0: z0 + dz,
                y1: y1 + dy,
                z1: z1 + dz,
            },
        }
    }
    pub(super) fn y_range(&self) -> (f64, f64) {
        match *self {
            Segment::Arc {
                cy, r, th0, th1, ..
            } => (cy + r * th0.sin(), cy + r * th1.sin()),
            Segment::Line { y0, y1, .. } => (y0, y1),
        }
    }
    pub(super) fn eval(&self, y: f64) -> CurvePoint {
        match *self {
            Segment::Arc { cy, cz, r, .. } => {
                let s = ((y - cy) / r).clamp(-1.0, 1.0);
                let c = (1.0 - s * s).max(1e-12).sqrt();
                CurvePoint {
                    z: cz + r * c,
                    dz: -s / c,
                    ddz: -1.0 / (r * c * c * c),
                }
            }
            Segment::Line { y0, z0, y1, z1 } => {
                let m = (z1 - z0) / (y1 - y0);
                CurvePoint {
                    z: z0 + m * (y - y0),
                    dz: m,
                    ddz: 0.0,
                }
            }
        }
    }
}

pub(super) fn eval_segments(segs: &[Segment], y: f64) -> CurvePoint {
    let k = segs
        .iter()
        .position(|s| y <= s.y_range().1)
        .unwrap_or(segs.len() - 1);
    segs[k].eval(y)
}

/// Dimensions of a flat-bottom rail head made of a crown arc, side arcs, corner arcs and
/// flanks inclined 1:20 (EN 13674-1 60E1, UIC 861-3 UIC60).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RailHead {
    /// Crown radius \[m\] (0.300).
    pub crown_radius_m: f64,
    /// Half width over which the crown arc runs \[m\].
    pub crown_half_width_m: f64,
    /// Side radius \[m\] (0.080).
    pub side_radius_m: f64,
    /// Corner radius \[m\] (0.013).
    pub corner_radius_m: f64,
    /// Head width where the corner arc meets the flank \[m\] (0.072).
    pub head_width_m: f64,
    /// Flank inclination from vertical, dy/dz (1/20).
    pub flank_slope: f64,
    /// Depth below the top down to which the flanks are kept \[m\].
    pub depth_m: f64,
}

impl RailHead {
    /// EN 13674-1 60E1: crown R300 over 20.456 mm, R80, R13, 72 mm head.
    pub const E60E1: RailHead = RailHead {
        crown_radius_m: 0.3,
        crown_half_width_m: 0.010228,
        side_radius_m: 0.08,
        corner_radius_m: 0.013,
        head_width_m: 0.072,
        flank_slope: 0.05,
        depth_m: 0.030,
    };
    /// UIC 861-3 UIC60: crown R300 over 21.0 mm (side-arc centres ±7.70 mm off the axis), R80,
    /// R13, 72 mm head.
    pub const UIC60: RailHead = RailHead {
        crown_half_width_m: 0.0105,
        ..RailHead::E60E1
    };

    /// The head as arcs and lines, uninclined, top at the origin, y increasing.
    fn segments(&self) -> Vec<Segment> {
        let (r1, r2, r3) = (
            self.crown_radius_m,
            self.side_radius_m,
            self.corner_radius_m,
        );
        let th1 = (self.crown_half_width_m / r1).asin();
        let (c1y, c1z) = (0.0, -r1);
        let (c2y, c2z) = (c1y + (r1 - r2) * th1.sin(), c1z + (r1 - r2) * th1.cos());
        let th3 = FRAC_PI_2 - self.flank_slope.atan();
        let c3y = 0.5 * self.head_width_m - r3 * th3.sin();
        let c3z = c2z + ((r2 - r3).powi(2) - (c3y - c2y).powi(2)).sqrt();
        let th2 = (c3y - c2y).atan2(c3z - c2z);
        let (p3y, p3z) = (c3y + r3 * th3.sin(), c3z + r3 * th3.cos());
        let (fy, fz) = (p3y + self.flank_slope * (p3z + self.depth_m), -self.depth_m);
        let right = [
            Segment::Arc {
                cy: c2y,
                cz: c2z,
                r: r2,
                th0: th1,
                th1: th2,
            },
            Segment::Arc {
                cy: c3y,
                cz: c3z,
                r: r3,
                th0: th2,
                th1: th3,
            },
            Segment::Line {
                y0: p3y,
                z0: p3z,
                y1: fy,
                z1: fz,
            },
        ];
        let mut segs: Vec<Segment> = right.iter().rev().map(|s| s.mirror()).collect();
        segs.push(Segment::Arc {
            cy: c1y,
            cz: c1z,
            r: r1,
            th0: -th1,
            th1,
        });
        segs.extend(right);
        segs
    }
}

impl RailProfile {
    /// EN 13674-1 60E1, uninclined.
    pub fn e60e1() -> Self {
        Self::from_head("60E1", &RailHead::E60E1)
    }

    /// UIC 861-3 UIC60, uninclined.
    pub fn uic60() -> Self {
        Self::from_head("UIC60", &RailHead::UIC60)
    }

    /// A rail head from its dimensions, uninclined.
    pub fn from_head(name: &str, head: &RailHead) -> Self {
        Self::from_segments(name, head.segments(), 0.0)
    }

    pub(super) fn from_segments(name: &str, segs: Vec<Segment>, inclination_rad: f64) -> Self {
        // a flank turned vertical or back by the inclination (a 1:20 flank inclined 1:20) is no
        // longer part of a surface z(y): the section ends where it starts
        let segs: Vec<Segment> = segs
            .into_iter()
            .filter(|s| {
                let (a, b) = s.y_range();
                b > a + 1e-9
            })
            .collect();
        // origin at the highest point: the crown arc's top (θ = 0)
        let (ty, tz) = segs
            .iter()
            .find_map(|s| match *s {
                Segment::Arc {
                    cy,
                    cz,
                    r,
                    th0,
                    th1,
                } if th0 <= 0.0 && th1 >= 0.0 => Some((cy, cz + r)),
                _ => None,
            })
            .unwrap_or_else(|| {
                let (y0, y1) = (segs[0].y_range().0, segs[segs.len() - 1].y_range().1);
                (0.5 * (y0 + y1), eval_segments(&segs, 0.5 * (y0 + y1)).z)
            });
        let segs: Vec<Segment> = segs.into_iter().map(|s| s.shift(-ty, -tz)).collect();
        let (y0, y1) = (segs[0].y_range().0, segs[segs.len() - 1].y_range().1);
        let curve = Curve::from_fn(y0, y1, Curve::DEFAULT_STEP_M, |y| eval_segments(&segs, y))
            .expect("rail head domain is valid");
        let default_range = range_above(&curve, DEFAULT_SEARCH_DEPTH_M);
        RailProfile {
            name: name.into(),
            curve,
            inclination_rad,
            source: RailSource::Segments(segs),
            default_range,
            gauge_datum_depth_m: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rail_head_dimensions() {
        for head in [RailHead::E60E1, RailHead::UIC60] {
            let rail = RailProfile::from_head("head", &head);
            // width at the corner/flank tangent is 72 mm, the top at the origin, slope zero there
            let p = rail.curve.eval(0.0);
            assert!(p.z.abs() < 1e-15 && p.dz.abs() < 1e-12);
            assert!((p.curvature() + 1.0 / 0.3).abs() < 1e-3);
            let k80 = rail.curve.eval(0.018).curvature();
            assert!((k80 + 1.0 / 0.08).abs() < 0.1, "{k80}");
            let k13 = rail.curve.eval(0.032).curvature();
            assert!((k13 + 1.0 / 0.013).abs() < 1.0, "{k13}");
            // symmetric
            assert!((rail.curve.z(0.02) - rail.curve.z(-0.02)).abs() < 1e-12);
            // the gauge point 14 mm down lies on the corner arc, just inside 36 mm
            let g = rail.gauge_point_y(0.014).unwrap();
            assert!(g < -0.0355 && g > -0.0362, "{g}");
        }
    }

    #[test]
    fn inclination_lowers_the_gauge_side() {
        let rail = RailProfile::e60e1();
        let inc = rail.inclined_by((1.0f64 / 40.0).atan());
        // the crown top moves by R·α towards the field side, the gauge side is lower
        let (ty, tz) = inc.curve.highest();
        assert!(ty.abs() < 1e-4 && tz.abs() < 1e-9);
        // the crown top moved R·α = 7.5 mm towards the field side: the old centre line is at −7.5 mm
        let beta = (1.0f64 / 40.0).atan();
        let centre = -0.3 * beta.sin();
        assert!(inc.curve.z(centre - 0.02) < inc.curve.z(centre + 0.02));
        let drop = inc.curve.z(centre - 0.02) - inc.curve.z(centre + 0.02);
        let expected = -0.04 * beta.sin();
        assert!((drop - expected).abs() < 1e-5, "{drop} vs {expected}");
        assert!((inc.curve.eval(0.0).dz).abs() < 1e-3);
        let g0 = rail.gauge_point_y(0.014).unwrap();
        let g1 = inc.gauge_point_y(0.014).unwrap();
        assert!(g1 != g0);
    }
}
