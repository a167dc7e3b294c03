//! Track geometry: alignment (straights, curves, transitions, cant), vertical geometry, and the
//! rails (profile, inclination, gauge); optionally flexible rails ([`flexible`], built on
//! [`beam`] and [`banded`]) and a turnout's switch panel ([`turnout`]). [`Track`] is what the
//! simulation runs on; a track file (TOML, see [`file`](mod@file)) describes one. [`moving_load`] runs
//! the classic moving-load check on the flexible rails.
//!
//! Heights are of the top of rail in the local track frame (z up) as a function of the station
//! s along the centre line \[m\].

pub mod alignment;
pub mod banded;
pub mod beam;
pub mod file;
pub mod flexible;
pub mod irregularity;
pub mod moving_load;
pub mod turnout;

pub use alignment::{Alignment, Direction, Segment, TrackFrame};
pub use file::{TrackError, TrackFile};

use crate::profile::{ProfileError, RailProfile};

/// Vertical geometry of the rails: height of the rail top at distance x \[m\].
pub trait VerticalGeometry: Send + Sync {
    /// Height of the rail top at distance `x_m` \[m\].
    fn height_m(&self, x_m: f64) -> f64;
    /// Slope dz/dx at `x_m` [–].
    fn slope(&self, x_m: f64) -> f64;
}

/// Level track: height zero everywhere.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Level;

impl VerticalGeometry for Level {
    fn height_m(&self, _x_m: f64) -> f64 {
        0.0
    }
    fn slope(&self, _x_m: f64) -> f64 {
        0.0
    }
}

/// A cosine dip: `z(x) = −(depth/2)(1 − cos(2π (x − start)/length))` for
/// `start ≤ x ≤ start + length`, zero elsewhere (smooth height and slope).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CosineDip {
    /// Where the dip starts \[m\].
    pub start_m: f64,
    /// Length of the dip \[m\].
    pub length_m: f64,
    /// Depth at the middle \[m\] (positive: the rail goes down).
    pub depth_m: f64,
}

impl CosineDip {
    fn phase(&self, x_m: f64) -> Option<f64> {
        let s = (x_m - self.start_m) / self.length_m;
        (0.0..=1.0)
            .contains(&s)
            .then_some(2.0 * std::f64::consts::PI * s)
    }
}

impl VerticalGeometry for CosineDip {
    fn height_m(&self, x_m: f64) -> f64 {
        self.phase(x_m)
            .map_or(0.0, |p| -0.5 * self.depth_m * (1.0 - p.cos()))
    }
    fn slope(&self, x_m: f64) -> f64 {
        self.phase(x_m).map_or(0.0, |p| {
            -0.5 * self.depth_m * p.sin() * 2.0 * std::f64::consts::PI / self.length_m
        })
    }
}

impl<T: VerticalGeometry + ?Sized> VerticalGeometry for Box<T> {
    fn height_m(&self, x_m: f64) -> f64 {
        (**self).height_m(x_m)
    }
    fn slope(&self, x_m: f64) -> f64 {
        (**self).slope(x_m)
    }
}

/// A rigid track: alignment, vertical geometry and rails.
pub struct Track {
    /// Name (from the track file, or `straight`).
    pub name: String,
    /// Horizontal alignment and cant.
    pub alignment: Alignment,
    /// Vertical geometry of the rail tops (irregularities, dips).
    pub vertical: Box<dyn VerticalGeometry>,
    /// Track gauge, measured 14 mm below the rail tops \[m\].
    pub gauge_m: f64,
    /// Rail inclination towards the track centre \[rad\] (1:40 → atan(1/40)).
    pub rail_inclination_rad: f64,
    /// Rail profiles as laid (inclined), left and right.
    pub rails: [RailProfile; 2],
    /// The rails' flexibility: `None` for rigid rails, otherwise the beam-track parameters
    /// (see [`flexible`]).
    pub flexible: Option<flexible::FlexibleTrackConfig>,
    /// A turnout's switch panel on the route taken (see [`turnout`]).
    pub turnout: Option<turnout::Turnout>,
    /// Irregularities of the rails (see [`irregularity`]); `None`: the design geometry.
    pub irregularity: Option<std::sync::Arc<irregularity::Irregularity>>,
}

impl std::fmt::Debug for Track {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Track")
            .field("name", &self.name)
            .field("length_m", &self.alignment.length_m())
            .field("gauge_m", &self.gauge_m)
            .field("flexible", &self.flexible.is_some())
            .finish()
    }
}

pub use crate::STANDARD_GAUGE_M;

impl Track {
    /// A straight track with 60E1 rails inclined 1:40, standard gauge, and the given vertical
    /// geometry.
    pub fn straight(vertical: impl VerticalGeometry + 'static) -> Self {
        let inc = (1.0f64 / 40.0).atan();
        let rail = RailProfile::e60e1().inclined_by(inc);
        Track {
            name: "straight".into(),
            alignment: Alignment::straight(1e5),
            vertical: Box::new(vertical),
            gauge_m: STANDARD_GAUGE_M,
            rail_inclination_rad: inc,
            rails: [rail.clone(), rail],
            flexible: None,
            turnout: None,
            irregularity: None,
        }
    }

    /// Makes the rails flexible with these parameters (see [`flexible`]).
    pub fn with_flexible_rails(mut self, config: flexible::FlexibleTrackConfig) -> Self {
        self.flexible = Some(config);
        self
    }

    /// Adds irregularities to the rails (see [`irregularity`]).
    pub fn with_irregularity(mut self, irregularity: irregularity::Irregularity) -> Self {
        self.irregularity = Some(std::sync::Arc::new(irregularity));
        self
    }

    /// Replaces the rail profile (given uninclined; the track's inclination is applied).
    pub fn with_rail_profile(mut self, rail: &RailProfile) -> Self {
        let r = rail.inclined_by(self.rail_inclination_rad);
        self.rails = [r.clone(), r];
        self
    }

    /// Loads a rail profile by name or file (see [`RailProfile::load`]) and lays it.
    pub fn with_rail_profile_named(self, spec: &str) -> Result<Self, ProfileError> {
        let rail = RailProfile::load(spec)?;
        Ok(self.with_rail_profile(&rail))
    }

    /// Local track frame at station s, at the rail-top height there.
    pub fn frame(&self, s_m: f64) -> TrackFrame {
        self.alignment.frame(s_m, self.vertical.height_m(s_m))
    }
}

impl<V: VerticalGeometry + 'static> From<V> for Track {
    fn from(v: V) -> Self {
        Track::straight(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cosine_dip_slope_is_derivative_of_height() {
        let dip = CosineDip {
            start_m: 10.0,
            length_m: 20.0,
            depth_m: 0.01,
        };
        for i in 0..=40 {
            let x = 9.0 + i as f64 * 0.55;
            let h = 1e-6;
            let fd = (dip.height_m(x + h) - dip.height_m(x - h)) / (2.0 * h);
            assert!((fd - dip.slope(x)).abs() < 1e-8, "x = {x}");
        }
        assert!((dip.height_m(20.0) + 0.01).abs() < 1e-15);
    }
}
