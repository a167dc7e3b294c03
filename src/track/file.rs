//! Track files (TOML).
//!
//! ```toml
//! name = "curve_r1200"
//! gauge_m = 1.435                 # measured 14 mm below the rail tops (default 1.435)
//! rail_profile = "60E1"           # built-in (60E1, UIC60) or a profile file, relative to this file
//! rail_inclination = 40           # 1:40 (default); 0 for vertical rails or inclined profiles
//!
//! [[segment]]
//! type = "straight"
//! length_m = 200.0
//!
//! [[segment]]
//! type = "transition"             # clothoid from the previous end
//! length_m = 100.0
//! end_radius_m = 1200.0
//! direction = "left"
//! end_cant_m = 0.10
//!
//! [[segment]]
//! type = "curve"
//! length_m = 400.0
//! radius_m = 1200.0
//! direction = "left"
//! cant_m = 0.10                   # superelevation of the outer rail \[m\]
//!
//! [vertical]                      # optional: "level" (default) or a cosine dip
//! type = "cosine_dip"
//! start_m = 50.0
//! length_m = 20.0
//! depth_m = 0.01
//!
//! [flexible]                      # optional: rails as beams on supports (absent: rigid)
//! foundation = "discrete"         # or "continuous"; every key has a default (Zhai, 60E1):
//! sleeper_spacing_m = 0.6         # see FlexibleTrackConfig for the full list
//! pad_stiffness_n_per_m = 6.5e7
//!
//! [[flexible.section]]            # optional: rail section varying along the track
//! x_m = 100.0
//! ei_vertical_n_m2 = 6.38e6
//! ei_lateral_n_m2 = 1.08e6
//! mass_kg_per_m = 60.21
//! ```
//!
//! Unknown keys are errors; every error names the file and the line.

use std::path::{Path, PathBuf};

use super::flexible::FlexibleTrackConfig;
use super::turnout::{Route, Turnout, TurnoutSpec};
use super::{Alignment, CosineDip, Level, Segment, Track, VerticalGeometry, STANDARD_GAUGE_M};
use crate::limits::at;
use crate::profile::RailProfile;

/// Errors reading a track file.
#[derive(Debug, thiserror::Error)]
pub enum TrackError {
    /// The file could not be read.
    #[error("{file}: cannot read the track file: {source}")]
    Io {
        /// File name.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// TOML syntax, an unknown key or a wrong type.
    #[error("{file}:{message}")]
    Parse {
        /// File name.
        file: String,
        /// What the parser said (with line and column).
        message: String,
    },
    /// A value is out of range.
    #[error("{}: {problem} (value: {value})", at(file, *line))]
    Invalid {
        /// File name.
        file: String,
        /// 1-based line of the offending table or key (0: no key set it, the default was
        /// used; the message then names the file alone).
        line: usize,
        /// What is wrong.
        problem: String,
        /// The value.
        value: String,
    },
}

/// Vertical geometry in a track file.
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum VerticalSpec {
    /// Level.
    Level,
    /// A cosine dip (see [`CosineDip`]).
    CosineDip {
        /// Start \[m\].
        start_m: f64,
        /// Length \[m\].
        length_m: f64,
        /// Depth \[m\].
        depth_m: f64,
    },
}

/// The contents of a track file.
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackFile {
    /// Name.
    #[serde(default)]
    pub name: Option<String>,
    /// Gauge \[m\].
    #[serde(default = "default_gauge")]
    pub gauge_m: f64,
    /// Rail profile: built-in name or file.
    #[serde(default = "default_rail")]
    pub rail_profile: String,
    /// Rail inclination as the n of 1:n (0: none).
    #[serde(default = "default_inclination")]
    pub rail_inclination: f64,
    /// Alignment.
    #[serde(default, rename = "segment")]
    pub segments: Vec<Segment>,
    /// Vertical geometry.
    #[serde(default)]
    pub vertical: Option<VerticalSpec>,
    /// Flexible rails (absent: rigid).
    #[serde(default)]
    pub flexible: Option<FlexibleTrackConfig>,
    /// A turnout's switch panel (absent: plain track).
    #[serde(default)]
    pub turnout: Option<TurnoutSpec>,
}

fn default_gauge() -> f64 {
    STANDARD_GAUGE_M
}
fn default_rail() -> String {
    "60E1".into()
}
fn default_inclination() -> f64 {
    40.0
}

/// A TOML error as one line naming the file and line; for an unknown key the line of the key
/// itself (the parser points at its table).
pub(crate) fn parse_error(text: &str, file: &str, e: &toml::de::Error) -> TrackError {
    TrackError::Parse {
        file: file.to_string(),
        message: toml_error_message(text, e),
    }
}

/// `line: message` of a TOML error; for an unknown key the line of the key itself.
pub(crate) fn toml_error_message(text: &str, e: &toml::de::Error) -> String {
    let msg = e.message().trim().to_string();
    let mut line = e
        .span()
        .map(|sp| text[..sp.start.min(text.len())].matches('\n').count() + 1)
        .unwrap_or(0);
    if let Some(rest) = msg.strip_prefix("unknown field `") {
        if let Some(key) = rest.split('`').next() {
            if let Some(l) = text
                .lines()
                .enumerate()
                .skip(line.saturating_sub(1))
                .find(|(_, l)| {
                    let t = l.trim_start();
                    t.strip_prefix(key)
                        .is_some_and(|r| r.trim_start().starts_with('='))
                })
            {
                line = l.0 + 1;
            }
        }
    }
    format!("{line}: {msg}")
}

/// 1-based line of the n-th occurrence of `needle` at a line start, for messages.
pub(crate) fn line_of(text: &str, needle: &str, nth: usize) -> usize {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.trim_start().starts_with(needle))
        .nth(nth)
        .map_or(0, |(i, _)| i + 1)
}

impl TrackFile {
    /// Parses track-file text; `file` names it in messages and resolves relative profile paths.
    pub fn parse(text: &str, file: &Path) -> Result<Track, TrackError> {
        Self::parse_route(text, file, None)
    }

    /// [`TrackFile::parse`], taking `route` through the file's turnout instead of the one it
    /// names (no effect without a turnout).
    pub fn parse_route(text: &str, file: &Path, route: Option<Route>) -> Result<Track, TrackError> {
        let src = Source {
            text,
            file,
            name: file.display().to_string(),
        };
        let spec: TrackFile = toml::from_str(text).map_err(|e| parse_error(text, &src.name, &e))?;
        if !(spec.gauge_m.is_finite() && spec.gauge_m > 1.0 && spec.gauge_m < 2.0) {
            return Err(src.invalid(
                line_of(text, "gauge_m", 0),
                "gauge must be between 1 and 2 m",
                spec.gauge_m.to_string(),
            ));
        }
        if let Err(problem) =
            crate::limits::check_rail_inclination("rail_inclination", spec.rail_inclination)
        {
            return Err(src.invalid(
                line_of(text, "rail_inclination", 0),
                &problem,
                crate::limits::show(spec.rail_inclination),
            ));
        }
        let mut turnout_spec = spec.turnout.clone();
        if let (Some(t), Some(r)) = (&mut turnout_spec, route) {
            t.route = r;
        }
        src.check_route(&spec, turnout_spec.as_ref(), route)?;
        let segments = match &turnout_spec {
            Some(t) if t.route == Route::Diverging => Turnout::diverging_segments(t),
            _ if spec.segments.is_empty() => vec![Segment::Straight { length_m: 1e5 }],
            _ => spec.segments.clone(),
        };
        let alignment = Alignment::new(&segments).map_err(|e| {
            src.invalid(
                line_of(text, "[[segment]]", e.index),
                &e.problem,
                format!("{:?}", e.value),
            )
        })?;
        let vertical = src.vertical(&spec)?;
        let (rail, inc) = src.rail(&spec)?;
        let turnout = match turnout_spec {
            None => None,
            Some(t) => Some(Turnout::new(t, &rail).map_err(|e| {
                let line = src.key_line(&e.name, "[turnout]");
                src.invalid(
                    line,
                    &format!("[turnout] {}: {}", e.name, e.problem),
                    format!("{:?}", e.value),
                )
            })?),
        };
        let flexible = spec.flexible.clone();
        if let Some(f) = &flexible {
            f.validate().map_err(|e| {
                let line = src.key_line(&e.name, "[flexible]");
                src.invalid(
                    line,
                    &format!("[flexible] {}: {}", e.name, e.problem),
                    format!("{:?}", e.value),
                )
            })?;
        }
        Ok(Track {
            name: spec.name.unwrap_or_else(|| {
                file.file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default()
            }),
            alignment,
            vertical,
            gauge_m: spec.gauge_m,
            rail_inclination_rad: inc,
            rails: [rail.clone(), rail],
            flexible,
            turnout,
            irregularity: None,
        })
    }

    /// Reads a track file.
    pub fn read(path: impl AsRef<Path>) -> Result<Track, TrackError> {
        Self::read_route(path, None)
    }

    /// Reads a track file, taking `route` through its turnout (see
    /// [`TrackFile::parse_route`]).
    pub fn read_route(path: impl AsRef<Path>, route: Option<Route>) -> Result<Track, TrackError> {
        let path = path.as_ref();
        let text = crate::limits::read_text(path).map_err(|source| TrackError::Io {
            file: path.display().to_string(),
            source,
        })?;
        Self::parse_route(&text, path, route)
    }
}

/// The text of a track file and where it came from, for its errors.
struct Source<'a> {
    text: &'a str,
    file: &'a Path,
    name: String,
}

impl Source<'_> {
    /// A route only for a track with a turnout, and the diverging one only where the track's
    /// own segments are straight: its alignment is the turnout's (straight to the toe, the
    /// turnout curve, straight on), which would silently replace a curve of the file's.
    fn check_route(
        &self,
        spec: &TrackFile,
        turnout: Option<&crate::track::turnout::TurnoutSpec>,
        route: Option<Route>,
    ) -> Result<(), TrackError> {
        let Some(t) = turnout else {
            return match route {
                Some(r) => Err(self.invalid(
                    0,
                    "a route is chosen (the scenario's `route`) but the track file has no \
                     [turnout] to take it through",
                    format!("{r:?}").to_lowercase(),
                )),
                None => Ok(()),
            };
        };
        if t.route != Route::Diverging {
            return Ok(());
        }
        match spec
            .segments
            .iter()
            .position(|s| !matches!(s, Segment::Straight { .. }))
        {
            Some(i) => Err(self.invalid(
                line_of(self.text, "[[segment]]", i),
                "the diverging route's alignment is the turnout's own (straight to the toe, \
                 its curve, straight on): this segment of the track file would be dropped \
                 (a turnout on a curved track is not modelled; take route = \"through\" or \
                 straight segments)",
                format!("segment {}", i + 1),
            )),
            None => Ok(()),
        }
    }

    /// An invalid value on `line`.
    fn invalid(&self, line: usize, problem: &str, value: String) -> TrackError {
        TrackError::Invalid {
            file: self.name.clone(),
            line,
            problem: problem.into(),
            value,
        }
    }

    /// The line of the last part of a dotted key (`section[2].x_m` → `x_m`), or of its table.
    fn key_line(&self, key: &str, table: &str) -> usize {
        let key = key.rsplit('.').next().unwrap_or(key);
        match line_of(self.text, key, 0) {
            0 => line_of(self.text, table, 0),
            l => l,
        }
    }

    /// The vertical geometry of the `[vertical]` table.
    fn vertical(&self, spec: &TrackFile) -> Result<Box<dyn VerticalGeometry>, TrackError> {
        match spec.vertical {
            None | Some(VerticalSpec::Level) => Ok(Box::new(Level)),
            Some(VerticalSpec::CosineDip {
                start_m,
                length_m,
                depth_m,
            }) => {
                if !(length_m.is_finite()
                    && length_m > 0.0
                    && start_m.is_finite()
                    && depth_m.is_finite())
                {
                    return Err(self.invalid(
                        line_of(self.text, "[vertical]", 0),
                        "cosine dip needs a finite start, depth and positive length",
                        format!("{start_m}, {length_m}, {depth_m}"),
                    ));
                }
                Ok(Box::new(CosineDip {
                    start_m,
                    length_m,
                    depth_m,
                }))
            }
        }
    }

    /// The rail profile (a file relative to the track file, or a built-in one), inclined, and
    /// its inclination \[rad\].
    fn rail(&self, spec: &TrackFile) -> Result<(RailProfile, f64), TrackError> {
        let rail_spec = if Path::new(&spec.rail_profile).is_relative()
            && !matches!(
                spec.rail_profile.to_ascii_uppercase().as_str(),
                "60E1" | "UIC60"
            ) {
            self.file
                .parent()
                .map(|d| d.join(&spec.rail_profile))
                .unwrap_or_else(|| PathBuf::from(&spec.rail_profile))
                .display()
                .to_string()
        } else {
            spec.rail_profile.clone()
        };
        let line = line_of(self.text, "rail_profile", 0);
        let rail = RailProfile::load(&rail_spec)
            .map_err(|e| self.invalid(line, &e.to_string(), spec.rail_profile.clone()))?;
        let inc = if spec.rail_inclination > 0.0 {
            (1.0 / spec.rail_inclination).atan()
        } else {
            0.0
        };
        let rail = rail.inclined_by(inc);
        if rail.gauge_point().is_none() {
            return Err(self.invalid(
                line,
                "the rail profile does not reach 14 mm below its top (no gauge point)",
                spec.rail_profile.clone(),
            ));
        }
        Ok((rail, inc))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_key_names_file_and_line() {
        let text = "name = \"x\"\n[[segment]]\ntype = \"straight\"\nlenght_m = 10\n";
        let err = TrackFile::parse(text, Path::new("t.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("t.toml:4:") && err.contains("lenght_m"),
            "{err}"
        );
    }

    #[test]
    fn bad_values_name_the_line() {
        let text = "[[segment]]\ntype = \"straight\"\nlength_m = 10\n[[segment]]\ntype = \"curve\"\nlength_m = 10\nradius_m = -5\ndirection = \"left\"\n";
        let err = TrackFile::parse(text, Path::new("t.toml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("t.toml:4") && err.contains("-5"), "{err}");
        let err = TrackFile::parse("gauge_m = 14.35\n", Path::new("t.toml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("t.toml:1") && err.contains("14.35"), "{err}");
    }

    #[test]
    fn flexible_table_errors_name_the_file_line_and_value() {
        let text =
            "name = \"x\"\n[flexible]\nsleeper_spacing_m = 0.6\npad_stiffness_n_per_m = -6.5e7\n";
        let err = TrackFile::parse(text, Path::new("f.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("f.toml:4")
                && err.contains("pad_stiffness_n_per_m")
                && err.contains("-65000000"),
            "{err}"
        );
        let text = "[flexible]\nrail_e_pa = 2.1e11\nrail_youngs = 1\n";
        let err = TrackFile::parse(text, Path::new("f.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("f.toml:3") && err.contains("rail_youngs"),
            "{err}"
        );
        let text = "[flexible]\n[[flexible.section]]\nx_m = 10.0\nei_vertical_n_m2 = 6e6\nei_lateral_n_m2 = 1e6\nmass_kg_per_m = 60\n[[flexible.section]]\nx_m = 5.0\nei_vertical_n_m2 = 6e6\nei_lateral_n_m2 = 1e6\nmass_kg_per_m = 60\n";
        let err = TrackFile::parse(text, Path::new("f.toml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("section[1].x_m") && err.contains('5'), "{err}");
        let text = "[flexible]\nrho_inf = 0.2\n";
        let err = TrackFile::parse(text, Path::new("f.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("f.toml:2") && err.contains("rho_inf") && err.contains("0.2"),
            "{err}"
        );
        let track = TrackFile::parse(
            "[flexible]\nfoundation = \"continuous\"\n",
            Path::new("f.toml"),
        )
        .unwrap();
        assert_eq!(
            track.flexible.map(|f| f.foundation),
            Some(super::super::flexible::FoundationKind::Continuous)
        );
    }

    #[test]
    fn turnout_table_errors_name_the_file_line_and_value() {
        let row = "[[turnout.blade]]\nx_m = 0.0\ntop_width_m = 0.0\nlowering_m = 0.01\nei_vertical_n_m2 = 4e6\nei_lateral_n_m2 = 6e5\nmass_kg_per_m = 45\n";
        let text = format!("[turnout]\ntoe_m = 50.0\nradius_m = 12.0\n{row}");
        let err = TrackFile::parse(&text, Path::new("t.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("t.toml:3") && err.contains("radius_m") && err.contains("12"),
            "{err}"
        );
        let text = format!(
            "[turnout]\ntoe_m = 50.0\nradius_m = 1200.0\n{}",
            row.replace("lowering_m = 0.01", "lowering_m = -0.01")
        );
        let err = TrackFile::parse(&text, Path::new("t.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("blade[0].lowering_m") && err.contains("-0.01"),
            "{err}"
        );
        let text = "[turnout]\ntoe_m = 50.0\nradius_m = 1200.0\nroute = \"sideways\"\n";
        let err = TrackFile::parse(text, Path::new("t.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("t.toml:4") && err.contains("sideways"),
            "{err}"
        );
        let text = format!("[turnout]\ntoe_m = 50.0\nradius_m = 1200.0\n{row}");
        let track = TrackFile::parse(&text, Path::new("t.toml")).unwrap();
        assert_eq!(track.turnout.map(|t| t.transfer_rail), Some(1));
        let through =
            TrackFile::parse_route(&text, Path::new("t.toml"), Some(Route::Through)).unwrap();
        assert_eq!(through.turnout.map(|t| t.transfer_rail), Some(0));
    }

    #[test]
    fn curve_file_builds() {
        let text = "[[segment]]\ntype = \"straight\"\nlength_m = 100\n[[segment]]\ntype = \"transition\"\nlength_m = 50\nend_radius_m = 1200\nend_cant_m = 0.1\n[[segment]]\ntype = \"curve\"\nlength_m = 100\nradius_m = 1200\ncant_m = 0.1\n";
        let t = TrackFile::parse(text, Path::new("t.toml")).unwrap();
        assert!((t.alignment.length_m() - 250.0).abs() < 1e-12);
        assert!((t.alignment.curvature(200.0) - 1.0 / 1200.0).abs() < 1e-15);
    }
}
