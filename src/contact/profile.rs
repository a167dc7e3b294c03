//! Wheel and rail profiles: generators (S1002, 60E1, UIC60, cones), readers (plain y–z CSV,
//! SIMPACK `.prw`/`.prr`) and the plain writer used for `tracks/profiles/`.
//!
//! **Wheel profile coordinates** `(s, F)` \[m\]: `s` lateral from the tread datum (taping line,
//! 70 mm from the flange back for EN 13715 profiles), positive towards the field side (the
//! flange is at s < 0); `F` the increase of the wheel radius over the radius at the tread datum
//! (positive up the flange).
//!
//! **Rail profile coordinates** `(y, z)` \[m\]: `y` lateral, positive towards the field side (the
//! gauge face is at y < 0); `z` up; origin at the highest point of the head as it lies in the
//! track (after inclination). The gauge point is where the gauge face is 14 mm below the origin.
//!
//! **Plain profile files**: two numeric columns per line (separated by commas, semicolons, tabs
//! or spaces); lines starting with `#` are comments; a first non-numeric line is a header and
//! skipped. Directives in comments: `# units: mm` (default) or `# units: m`; `# z: up`
//! (default) or `# z: down`. Wheel files hold `s, F`; rail files `y, z` in the coordinates above
//! (the origin may be anywhere: the reader moves it to the highest point).

use std::f64::consts::FRAC_PI_2;
use std::path::Path;

use super::curve::{Curve, CurveError, CurvePoint};

/// Errors reading or building a profile.
#[derive(Debug, thiserror::Error)]
pub enum ProfileError {
    /// The file could not be read.
    #[error("{file}: cannot read the profile: {source}")]
    Io {
        /// File name.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// A line could not be parsed.
    #[error("{file}:{line}: {problem} (text: `{text}`)")]
    Parse {
        /// File name.
        file: String,
        /// 1-based line.
        line: usize,
        /// Offending text.
        text: String,
        /// What is wrong.
        problem: String,
    },
    /// The points do not make a usable profile.
    #[error("{file}: not a usable profile: {source}")]
    Curve {
        /// File or profile name.
        file: String,
        /// Cause.
        source: CurveError,
    },
    /// A profile name that is not built in and not a file.
    #[error("unknown profile `{0}`: give a file (.csv, .txt, .dat, .prw, .prr) or one of S1002, 60E1, UIC60, CONE1:20, CONE1:40")]
    Unknown(String),
}

/// A wheel profile `F(s)` (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct WheelProfile {
    /// Name (built-in name or file).
    pub name: String,
    /// The curve F(s) \[m\].
    pub curve: Curve,
}

/// A rail profile `z(y)` (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct RailProfile {
    /// Name (built-in name or file).
    pub name: String,
    /// The curve z(y) \[m\], origin at the highest point.
    pub curve: Curve,
    /// The inclination already applied to this profile \[rad\] (towards the track centre).
    pub inclination_rad: f64,
    /// How the profile was defined, kept so it can be inclined again exactly.
    source: RailSource,
    /// [`RailProfile::search_range`] at the default search depth, cached.
    default_range: (f64, f64),
    /// Depth of the gauge-measurement datum below the highest point \[m\]: the gauge point is
    /// 14 mm below this datum. 0 (the default) measures from the highest point; a rail given in
    /// the coordinates of a standard may carry its own datum (see
    /// [`RailProfile::with_gauge_datum`]).
    pub gauge_datum_depth_m: f64,
}

#[derive(Clone, Debug, PartialEq)]
enum RailSource {
    Segments(Vec<Segment>),
    Points(Vec<(f64, f64)>),
}

/// EN 13715 S1002 wheel profile, from the standard's piecewise definition (sections A–H:
/// lines, circular arcs and polynomials in S \[mm\] giving F \[mm\]).
pub mod s1002 {
    use super::CurvePoint;

    // Section bounds [mm] and coefficients, EN 13715.
    const B_HG: f64 = -62.764705882;
    const B_GF: f64 = -49.662510381;
    const B_FE: f64 = -39.764473993;
    const B_ED: f64 = -38.426669071;
    const B_DC: f64 = -35.0;
    const B_CB: f64 = -26.0;
    const B_BA: f64 = 32.15796;
    const AA: f64 = 1.364_323_64;
    const BA: f64 = 0.066_666_667;
    const B_POLY: [f64; 9] = [
        0.0,
        -3.358_537_058e-2,
        1.565_681_624e-3,
        -2.810_427_944e-5,
        5.844_240_864e-8,
        -1.562_379_023e-8,
        5.309_217_349e-15,
        -5.957_839_843e-12,
        2.646_656_573e-13,
    ];
    const C_POLY: [f64; 8] = [
        -4.320_221_063e3,
        -1.038_384_026e3,
        -1.065_501_873e2,
        -6.051_367_875,
        -2.054_332_446e-1,
        -4.169_739_389e-3,
        -4.687_195_829e-5,
        -2.252_755_54e-7,
    ];
    const AD: f64 = 16.446;
    const BD: f64 = 13.0;
    const CD: f64 = 26.210_665;
    const AE: f64 = 93.576_667_419;
    const BE: f64 = 2.747_477_419;
    const AF: f64 = 8.834_924_13;
    const BF: f64 = 20.0;
    const CF: f64 = 58.558_326_413;
    const AG: f64 = 16.0;
    const BG: f64 = 12.0;
    const CG: f64 = 55.0;
    const AH: f64 = 9.519_259_302;
    const BH: f64 = 20.5;
    const CH: f64 = 49.5;

    /// Lower end of the definition \[mm\] (flange back).
    pub const S_MIN_MM: f64 = -70.0;
    /// Upper end of the definition \[mm\] (field side).
    pub const S_MAX_MM: f64 = 60.0;

    fn poly(c: &[f64], s: f64) -> (f64, f64, f64) {
        let (mut f, mut d, mut dd) = (0.0, 0.0, 0.0);
        for (k, &ck) in c.iter().enumerate().rev() {
            dd = dd * s + 2.0 * d;
            d = d * s + f;
            f = f * s + ck;
            let _ = k;
        }
        (f, d, dd)
    }

    /// `F = A ± sqrt(R² − (S + C)²)` with derivatives.
    fn arc(a: f64, r: f64, c: f64, s: f64, sign: f64) -> (f64, f64, f64) {
        let u = s + c;
        let q = (r * r - u * u).max(1e-12);
        let sq = q.sqrt();
        (a + sign * sq, -sign * u / sq, -sign * r * r / (q * sq))
    }

    /// F, dF/dS and d²F/dS² at S, all in millimetres.
    pub fn eval_mm(s: f64) -> (f64, f64, f64) {
        if s < B_HG {
            arc(AH, BH, CH, s, 1.0)
        } else if s < B_GF {
            arc(AG, BG, CG, s, 1.0)
        } else if s < B_FE {
            arc(AF, BF, CF, s, 1.0)
        } else if s < B_ED {
            (-AE - BE * s, -BE, 0.0)
        } else if s < B_DC {
            arc(AD, BD, CD, s, -1.0)
        } else if s < B_CB {
            poly(&C_POLY, s)
        } else if s < B_BA {
            poly(&B_POLY, s)
        } else {
            (AA - BA * s, -BA, 0.0)
        }
    }

    /// The same in metres: (F \[m\], dF/ds, d²F/ds² [1/m]) at s \[m\].
    pub fn eval(s_m: f64) -> CurvePoint {
        let (f, d, dd) = eval_mm(s_m * 1e3);
        CurvePoint {
            z: f * 1e-3,
            dz: d,
            ddz: dd * 1e3,
        }
    }
}

impl WheelProfile {
    /// EN 13715 S1002, from its piecewise definition, on s ∈ [−69.5, 60] mm (the last
    /// half millimetre of the flange back, where the tangent turns vertical, is left out: the
    /// flange back never touches the running rail).
    pub fn s1002() -> Self {
        let curve = Curve::from_fn(
            -69.5e-3,
            s1002::S_MAX_MM * 1e-3,
            Curve::DEFAULT_STEP_M,
            s1002::eval,
        )
        .expect("S1002 domain is valid");
        WheelProfile {
            name: "S1002".into(),
            curve,
        }
    }

    /// A cone without flange: `F = −slope · s` on s ∈ [−70, 70] mm (radius falling towards the
    /// field side), e.g. `slope = 1/20`.
    pub fn conical(slope: f64) -> Self {
        let curve = Curve::from_fn(-0.07, 0.07, Curve::DEFAULT_STEP_M, |s| CurvePoint {
            z: -slope * s,
            dz: -slope,
            ddz: 0.0,
        })
        .expect("cone domain is valid");
        WheelProfile {
            name: format!("cone 1:{:.0}", 1.0 / slope),
            curve,
        }
    }

    /// A wheel profile through points `(s, F)` \[m\].
    pub fn from_points(name: &str, points: &[(f64, f64)]) -> Result<Self, ProfileError> {
        let curve =
            Curve::from_points(points, Some(0.0)).map_err(|source| ProfileError::Curve {
                file: name.into(),
                source,
            })?;
        Ok(WheelProfile {
            name: name.into(),
            curve,
        })
    }

    /// A built-in profile by name (`S1002`, `CONE1:20`, `CONE1:40`) or a profile file.
    pub fn load(spec: &str) -> Result<Self, ProfileError> {
        match spec.to_ascii_uppercase().as_str() {
            "S1002" => Ok(Self::s1002()),
            "CONE1:20" => Ok(Self::conical(1.0 / 20.0)),
            "CONE1:40" => Ok(Self::conical(1.0 / 40.0)),
            _ if Path::new(spec).is_file() => {
                let pts = read_points(Path::new(spec), FileKind::Wheel)?;
                Self::from_points(spec, &pts)
            }
            _ => Err(ProfileError::Unknown(spec.into())),
        }
    }
}

/// A piece of an analytic rail head: a circular arc or a line, parametrised along increasing y.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Segment {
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
    fn rotate(self, beta: f64) -> Segment {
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
    fn mirror(self) -> Segment {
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
    fn shift(self, dy: f64, dz: f64) -> Segment {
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
    fn y_range(&self) -> (f64, f64) {
        match *self {
            Segment::Arc {
                cy, r, th0, th1, ..
            } => (cy + r * th0.sin(), cy + r * th1.sin()),
            Segment::Line { y0, y1, .. } => (y0, y1),
        }
    }
    fn eval(&self, y: f64) -> CurvePoint {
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

fn eval_segments(segs: &[Segment], y: f64) -> CurvePoint {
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

    fn from_segments(name: &str, segs: Vec<Segment>, inclination_rad: f64) -> Self {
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

    /// A rail profile through points `(y, z)` \[m\] (y towards the field side, z up); the origin
    /// is moved to the highest point.
    pub fn from_points(
        name: &str,
        points: &[(f64, f64)],
        inclination_rad: f64,
    ) -> Result<Self, ProfileError> {
        let top = points
            .iter()
            .copied()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0.0, 0.0));
        let curve =
            Curve::from_points(points, Some(top.0)).map_err(|source| ProfileError::Curve {
                file: name.into(),
                source,
            })?;
        let (hy, hz) = curve.highest();
        let shifted: Vec<(f64, f64)> = points.iter().map(|&(y, z)| (y - hy, z - hz)).collect();
        let curve =
            Curve::from_points(&shifted, Some(0.0)).map_err(|source| ProfileError::Curve {
                file: name.into(),
                source,
            })?;
        let default_range = range_above(&curve, DEFAULT_SEARCH_DEPTH_M);
        Ok(RailProfile {
            name: name.into(),
            curve,
            inclination_rad,
            source: RailSource::Points(shifted),
            default_range,
            gauge_datum_depth_m: 0.0,
        })
    }

    /// A built-in rail (`60E1`, `UIC60`, uninclined) or a profile file (taken as uninclined).
    pub fn load(spec: &str) -> Result<Self, ProfileError> {
        match spec.to_ascii_uppercase().as_str() {
            "60E1" => Ok(Self::e60e1()),
            "UIC60" => Ok(Self::uic60()),
            _ if Path::new(spec).is_file() => {
                let pts = read_points(Path::new(spec), FileKind::Rail)?;
                Self::from_points(spec, &pts, 0.0)
            }
            _ => Err(ProfileError::Unknown(spec.into())),
        }
    }

    /// The same rail turned by `angle_rad` towards the track centre (the gauge side goes down),
    /// e.g. `(1.0f64 / 40.0).atan()` for a 1:40 rail inclination; origin again at the highest
    /// point.
    pub fn inclined_by(&self, angle_rad: f64) -> Self {
        if angle_rad == 0.0 {
            return self.clone();
        }
        let total = self.inclination_rad + angle_rad;
        match &self.source {
            RailSource::Segments(segs) => {
                let segs: Vec<Segment> = segs.iter().map(|s| s.rotate(angle_rad)).collect();
                Self::from_segments(&self.name, segs, total)
            }
            RailSource::Points(pts) => {
                let (c, s) = (angle_rad.cos(), angle_rad.sin());
                let rot: Vec<(f64, f64)> = pts
                    .iter()
                    .map(|&(y, z)| (y * c - z * s, y * s + z * c))
                    .collect();
                Self::from_points(&self.name, &rot, total).unwrap_or_else(|_| self.clone())
            }
        }
    }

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

    /// Lateral range `(y_min, y_max)` of the section above `depth_m` below its highest point:
    /// from the first to the last point above, so that every running surface of the section
    /// is searched (the nose and the wing rail of a crossing, either side of a flangeway).
    pub fn search_range(&self, depth_m: f64) -> (f64, f64) {
        if depth_m == DEFAULT_SEARCH_DEPTH_M {
            self.default_range
        } else {
            range_above(&self.curve, depth_m)
        }
    }

    /// The same rail with its gauge-measurement datum `depth_m` below the highest point.
    pub fn with_gauge_datum(mut self, depth_m: f64) -> Self {
        self.gauge_datum_depth_m = depth_m;
        self
    }

    /// Lateral position of the gauge point \[m\]: on the gauge side (y < 0), 14 mm below the
    /// gauge datum (EN 13848-1).
    pub fn gauge_point(&self) -> Option<f64> {
        self.gauge_point_y(0.014 + self.gauge_datum_depth_m)
    }

    /// Lateral position of the point of the gauge face `depth_m` below the top \[m\].
    /// `None` if the profile does not reach that deep.
    pub fn gauge_point_y(&self, depth_m: f64) -> Option<f64> {
        let f = |y: f64| self.curve.z(y) + depth_m;
        let mut hi = self.curve.highest().0;
        let step = 2e-4;
        let mut lo = hi - step;
        while f(lo) > 0.0 {
            hi = lo;
            if lo <= self.curve.y_min() {
                // the profile ends at the gauge point (within a nanometre) or above it
                return (f(lo) < 1e-9).then_some(lo);
            }
            lo = (lo - step).max(self.curve.y_min());
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if f(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }
}

/// Default depth of the searched part of a rail head \[m\].
pub const DEFAULT_SEARCH_DEPTH_M: f64 = 0.025;

fn range_above(c: &Curve, depth_m: f64) -> (f64, f64) {
    // from the first to the last point above the floor: every running surface of the
    // section, e.g. the nose and the wing rail of a crossing either side of a flangeway
    let (top, top_z) = c.highest();
    let floor = top_z - depth_m;
    let step = 5e-4;
    let n = ((c.y_max() - c.y_min()) / step).ceil().max(1.0) as usize;
    let above = |i: usize| {
        let y = (c.y_min() + i as f64 * step).min(c.y_max());
        (c.z(y) > floor).then_some(y)
    };
    let lo = (0..=n).find_map(above).unwrap_or(top).min(top);
    let hi = (0..=n).rev().find_map(above).unwrap_or(top).max(top);
    ((lo - step).max(c.y_min()), (hi + step).min(c.y_max()))
}

/// What a profile file holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// Wheel `(s, F)`.
    Wheel,
    /// Rail `(y, z)`.
    Rail,
}

/// Reads the points of a profile file \[m\] in our coordinates: SIMPACK `.prw`/`.prr` by
/// extension, otherwise the plain format (see the module documentation).
pub fn read_points(path: &Path, kind: FileKind) -> Result<Vec<(f64, f64)>, ProfileError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| ProfileError::Io {
        file: file.clone(),
        source,
    })?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    if ext == "prw" || ext == "prr" {
        parse_simpack(&text, &file, kind)
    } else {
        parse_plain(&text, &file)
    }
}

/// Parses the plain format; returns points in metres, z up.
pub fn parse_plain(text: &str, file: &str) -> Result<Vec<(f64, f64)>, ProfileError> {
    let mut scale = 1e-3;
    let mut z_sign = 1.0;
    let mut pts = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        let err = |problem: &str| ProfileError::Parse {
            file: file.into(),
            line: i + 1,
            text: raw.into(),
            problem: problem.into(),
        };
        if let Some(c) = line.strip_prefix('#') {
            let c = c.trim().to_ascii_lowercase();
            if let Some(v) = c.strip_prefix("units:") {
                scale = match v.trim() {
                    "mm" => 1e-3,
                    "m" => 1.0,
                    _ => return Err(err("units must be `mm` or `m`")),
                };
            } else if let Some(v) = c.strip_prefix("z:") {
                z_sign = match v.trim() {
                    "up" => 1.0,
                    "down" => -1.0,
                    _ => return Err(err("z must be `up` or `down`")),
                };
            }
            continue;
        }
        let fields: Vec<&str> = line
            .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .collect();
        let nums: Option<Vec<f64>> = fields
            .iter()
            .take(2)
            .map(|f| f.parse::<f64>().ok())
            .collect();
        match nums {
            Some(v) if v.len() == 2 => {
                if !(v[0].is_finite() && v[1].is_finite()) {
                    return Err(err("coordinates must be finite"));
                }
                pts.push((v[0] * scale, z_sign * v[1] * scale));
            }
            _ if pts.is_empty() => continue, // a header line
            _ => return Err(err("expected two numbers")),
        }
    }
    if pts.len() < 4 {
        return Err(ProfileError::Curve {
            file: file.into(),
            source: CurveError::TooFewPoints(pts.len()),
        });
    }
    Ok(pts)
}

/// Parses a SIMPACK profile (`.prw` wheel, `.prr` rail): the `spline` block's settings
/// `shift.y`, `shift.z`, `rotate`, `bound.*`, `mirror.y`, `mirror.z`, `inversion`,
/// `units.len.f` (user length per metre) and `units.ang.f`, applied in SIMPACK's order (shift,
/// rotate, bounds, mirror, inversion, units), and the `point` block. SIMPACK wheels are
/// `(y = s, z = F)`; SIMPACK rails have z down, turned here to z up.
pub fn parse_simpack(
    text: &str,
    file: &str,
    kind: FileKind,
) -> Result<Vec<(f64, f64)>, ProfileError> {
    let mut settings = std::collections::HashMap::<String, f64>::new();
    let mut in_points = false;
    let mut raw = Vec::new();
    for (i, line0) in text.lines().enumerate() {
        let line = line0.split('!').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let err = |problem: &str| ProfileError::Parse {
            file: file.into(),
            line: i + 1,
            text: line0.into(),
            problem: problem.into(),
        };
        if line.eq_ignore_ascii_case("point.begin") {
            in_points = true;
            continue;
        }
        if line.eq_ignore_ascii_case("point.end") {
            in_points = false;
            continue;
        }
        if in_points {
            let v: Vec<f64> = line
                .split_whitespace()
                .map(|f| f.parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| err("expected numbers in the point block"))?;
            if v.len() < 2 || !(v[0].is_finite() && v[1].is_finite()) {
                return Err(err("expected two finite numbers in the point block"));
            }
            raw.push((v[0], v[1]));
        } else if let Some((k, v)) = line.split_once('=') {
            let v = v.trim().trim_matches('\'');
            if let Ok(x) = v.parse::<f64>() {
                settings.insert(k.trim().to_ascii_lowercase(), x);
            }
        }
    }
    let get = |k: &str, d: f64| settings.get(k).copied().unwrap_or(d);
    let (sy, sz) = (get("shift.y", 0.0), get("shift.z", 0.0));
    let ang_f = get("units.ang.f", 1.0);
    let rot = get("rotate", 0.0) / ang_f;
    let (bymin, bymax, bzmin, bzmax) = (
        get("bound.y.min", 1.0),
        get("bound.y.max", 0.0),
        get("bound.z.min", 1.0),
        get("bound.z.max", 0.0),
    );
    let len_f = get("units.len.f", 1.0);
    if !(len_f.is_finite() && len_f > 0.0) {
        return Err(ProfileError::Parse {
            file: file.into(),
            line: 0,
            text: format!("units.len.f = {len_f}"),
            problem: "the length unit factor must be positive".into(),
        });
    }
    let mut pts: Vec<(f64, f64)> = raw
        .into_iter()
        .map(|(y, z)| {
            let (y, z) = (y + sy, z + sz);
            (y * rot.cos() - z * rot.sin(), y * rot.sin() + z * rot.cos())
        })
        .filter(|&(y, z)| {
            (bymin >= bymax || (y >= bymin && y <= bymax))
                && (bzmin >= bzmax || (z >= bzmin && z <= bzmax))
        })
        .map(|(y, z)| {
            (
                if get("mirror.y", 0.0) != 0.0 { -y } else { y },
                if get("mirror.z", 0.0) != 0.0 { -z } else { z },
            )
        })
        .collect();
    if get("inversion", 0.0) != 0.0 {
        pts.reverse();
    }
    let z_sign = match kind {
        FileKind::Wheel => 1.0,
        FileKind::Rail => -1.0,
    };
    let pts: Vec<(f64, f64)> = pts
        .into_iter()
        .map(|(y, z)| (y / len_f, z_sign * z / len_f))
        .collect();
    if pts.len() < 4 {
        return Err(ProfileError::Curve {
            file: file.into(),
            source: CurveError::TooFewPoints(pts.len()),
        });
    }
    Ok(pts)
}

/// Writes a profile in the plain format (millimetres, one point per `every` nodes).
pub fn write_plain(
    path: &Path,
    kind: FileKind,
    name: &str,
    curve: &Curve,
    every: usize,
) -> std::io::Result<()> {
    use std::io::Write;
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(out, "# rapier-rail profile: {name}")?;
    match kind {
        FileKind::Wheel => {
            writeln!(out, "# wheel profile: s lateral from the tread datum, positive towards the field side (flange at s < 0);")?;
            writeln!(
                out,
                "# F radius increase over the radius at the tread datum (positive up the flange)"
            )?;
        }
        FileKind::Rail => {
            writeln!(out, "# rail profile, uninclined: y lateral, positive towards the field side (gauge face at y < 0);")?;
            writeln!(out, "# z up, origin at the highest point of the head")?;
        }
    }
    writeln!(out, "# units: mm")?;
    writeln!(out, "# z: up")?;
    writeln!(
        out,
        "{}",
        if kind == FileKind::Wheel {
            "s_mm,F_mm"
        } else {
            "y_mm,z_mm"
        }
    )?;
    let nodes: Vec<(f64, f64)> = curve.nodes().collect();
    for (i, (y, z)) in nodes.iter().enumerate() {
        if i % every.max(1) == 0 || i + 1 == nodes.len() {
            writeln!(out, "{:.6},{:.6}", y * 1e3, z * 1e3)?;
        }
    }
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn s1002_is_continuous_at_section_bounds() {
        for b in [
            -62.764705882,
            -49.662510381,
            -39.764473993,
            -38.426669071,
            -35.0,
            -26.0,
            32.15796,
        ] {
            let (l, _, _) = s1002::eval_mm(b - 1e-9);
            let (r, _, _) = s1002::eval_mm(b + 1e-9);
            assert!((l - r).abs() < 2e-4, "jump {} at {b}", l - r);
        }
        // flange tip F = 28 mm at S = −55 and tread datum F ≈ 0 at S = 0
        assert!((s1002::eval_mm(-55.0).0 - 28.0).abs() < 1e-9);
        assert!(s1002::eval_mm(0.0).0.abs() < 1e-12);
    }

    #[test]
    fn s1002_derivatives_match_finite_differences() {
        for k in 0..260 {
            let s = -69.0 + k as f64 * 0.5 + 0.013;
            let h = 1e-5;
            let (f0, d, dd) = s1002::eval_mm(s);
            let (fp, dp, _) = s1002::eval_mm(s + h);
            let (fm, dm, _) = s1002::eval_mm(s - h);
            let _ = f0;
            assert!(
                ((fp - fm) / (2.0 * h) - d).abs() < 1e-5 * (1.0 + d.abs()),
                "F' at {s}"
            );
            assert!(
                ((dp - dm) / (2.0 * h) - dd).abs() < 1e-4 * (1.0 + dd.abs()),
                "F'' at {s}"
            );
        }
    }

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

    #[test]
    fn plain_reader_directives_and_errors() {
        let text = "# units: m\n# z: down\ny,z\n0,0\n0.001,0.0001\n0.002,0.0004\n0.003,0.0009\n";
        let pts = parse_plain(text, "x.csv").unwrap();
        assert_eq!(pts[3], (0.003, -0.0009));
        let err = parse_plain("0,0\n1,1\nfoo,2\n", "x.csv")
            .unwrap_err()
            .to_string();
        assert!(err.contains("x.csv:3"), "{err}");
        let err = parse_plain("# units: inch\n", "x.csv")
            .unwrap_err()
            .to_string();
        assert!(err.contains("x.csv:1"), "{err}");
        let err = parse_plain("0,0\n1,NaN\n", "x.csv")
            .unwrap_err()
            .to_string();
        assert!(err.contains("x.csv:2") && err.contains("finite"), "{err}");
    }

    #[test]
    fn simpack_processing_mirror_inversion_units_shift() {
        let text = "header.begin\n type = 1\nheader.end\nspline.begin\n shift.y = 1.0\n mirror.y = 1\n inversion = 1\n units.len.f = +1.0e+03 ! mm\n point.begin\n 0 0\n 1 0.5\n 2 2\n 3 4.5\n point.end\nspline.end\n";
        let pts = parse_simpack(text, "w.prw", FileKind::Wheel).unwrap();
        // shifted by 1, mirrored, reversed, mm → m
        assert_eq!(
            pts,
            vec![
                (-0.004, 0.0045),
                (-0.003, 0.002),
                (-0.002, 0.0005),
                (-0.001, 0.0)
            ]
        );
        let rail = parse_simpack(text, "r.prr", FileKind::Rail).unwrap();
        assert_eq!(rail[0], (-0.004, -0.0045));
    }
}
