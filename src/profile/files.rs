//! Profile files: the plain format (see the [module documentation](super)) and SIMPACK
//! `.prw`/`.prr`, read into points in our coordinates; the plain writer.

use std::path::Path;

use super::{Curve, CurveError, ProfileError};
use crate::limits::MAX_PROFILE_POINTS;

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
    let text = crate::limits::read_text(path).map_err(|source| ProfileError::Io {
        file: file.clone(),
        source,
    })?;
    parse_points(&text, path, kind)
}

/// Parses and checks the text of the profile file `path` (the format by its extension, as
/// [`read_points`]): the points \[m\] in our coordinates. A caller that must know the bytes
/// parsed (to fingerprint them) reads the file once and passes its text here.
pub fn parse_points(
    text: &str,
    path: &Path,
    kind: FileKind,
) -> Result<Vec<(f64, f64)>, ProfileError> {
    let file = path.display().to_string();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let (pts, lines) = if ext == "prw" || ext == "prr" {
        (parse_simpack(text, &file, kind)?, None)
    } else {
        let (pts, lines) = parse_plain_lines(text, &file)?;
        (pts, Some(lines))
    };
    super::plausible::check_points(&pts, kind, &file, lines.as_deref())?;
    Ok(pts)
}

/// Parses the plain format; returns points in metres, z up.
pub fn parse_plain(text: &str, file: &str) -> Result<Vec<(f64, f64)>, ProfileError> {
    parse_plain_lines(text, file).map(|(pts, _)| pts)
}

/// Points \[m\] and the 1-based line of each.
type PointsAndLines = (Vec<(f64, f64)>, Vec<usize>);

/// [`parse_plain`] with the 1-based line of each point.
fn parse_plain_lines(text: &str, file: &str) -> Result<PointsAndLines, ProfileError> {
    let mut scale = 1e-3;
    let mut z_sign = 1.0;
    let mut pts = Vec::new();
    let mut lines = Vec::new();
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
                if pts.len() >= MAX_PROFILE_POINTS {
                    return Err(err(&format!("more than {MAX_PROFILE_POINTS} points")));
                }
                pts.push((v[0] * scale, z_sign * v[1] * scale));
                lines.push(i + 1);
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
    Ok((pts, lines))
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
    let (settings, raw) = simpack_blocks(text, file)?;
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
        let line = text
            .lines()
            .position(|l| {
                l.trim_start()
                    .to_ascii_lowercase()
                    .starts_with("units.len.f")
            })
            .map_or(0, |i| i + 1);
        return Err(ProfileError::Parse {
            file: file.into(),
            line,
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

/// The `spline` block's numeric settings (lower-case keys) and the raw points of the `point`
/// block of a SIMPACK profile.
#[allow(clippy::type_complexity)]
fn simpack_blocks(
    text: &str,
    file: &str,
) -> Result<(std::collections::HashMap<String, f64>, Vec<(f64, f64)>), ProfileError> {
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
            if raw.len() >= MAX_PROFILE_POINTS {
                return Err(err(&format!("more than {MAX_PROFILE_POINTS} points")));
            }
            raw.push((v[0], v[1]));
        } else if let Some((k, v)) = line.split_once('=') {
            let v = v.trim().trim_matches('\'');
            if let Ok(x) = v.parse::<f64>() {
                settings.insert(k.trim().to_ascii_lowercase(), x);
            }
        }
    }
    Ok((settings, raw))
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
