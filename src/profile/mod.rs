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
//!
//! * [`curve`]: the tabulated curve every profile is (Hermite nodes, smoothing).
//! * [`s1002`]: the EN 13715 S1002 wheel from its piecewise definition.
//! * [`rail_head`]: analytic rail heads (60E1, UIC60) from arcs and lines.
//! * [`blade`]: switch-blade sections cut from a rail.
//! * [`files`]: the plain and SIMPACK readers and the plain writer.
//! * [`flange`]: the flange's tip, height and largest angle.
//! * [`plausible`]: the checks of a profile file's points (units, order, orientation, kinks).

pub mod blade;
pub mod curve;
pub mod files;
pub mod flange;
pub mod plausible;
pub mod rail_head;
pub mod s1002;

use std::path::Path;

pub use curve::{Curve, CurveError, CurvePoint};
pub use files::{read_points, FileKind};
pub use rail_head::RailHead;

use rail_head::Segment;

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
    #[error("{}: {problem} (text: `{text}`)", crate::limits::at(file, *line))]
    Parse {
        /// File name.
        file: String,
        /// 1-based line (0: the file as a whole).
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
    /// The points are not a plausible wheel or rail section (see [`plausible`]).
    #[error("{}: not a plausible profile: {problem}", crate::limits::at(file, *line))]
    Implausible {
        /// File name.
        file: String,
        /// 1-based line of the point concerned (0: the file as a whole).
        line: usize,
        /// What is wrong.
        problem: String,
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

    /// Whether `spec` names a built-in profile (`S1002`, `CONE1:20`, `CONE1:40`, any case).
    pub fn is_built_in(spec: &str) -> bool {
        matches!(
            spec.to_ascii_uppercase().as_str(),
            "S1002" | "CONE1:20" | "CONE1:40"
        )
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

impl RailProfile {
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
