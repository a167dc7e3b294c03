//! Checks that a profile file's points describe a wheel or rail section as the readers take
//! it, so that a file in the wrong units, upside down or with a stray point is refused with
//! what is wrong instead of giving a contact of 230 kN for a 70 kN load:
//!
//! * **extent**: at least [`MIN_PROFILE_WIDTH_M`] across (a file in metres read as
//!   millimetres spans a thousandth of that);
//! * **one direction**: y strictly increasing or strictly decreasing along the file (the
//!   profile is a function z(y); a point out of order is a stray one);
//! * **the right way up**: a rail's highest point lies inside its span, not at an end (upside
//!   down, the ends are highest); a wheel's flange (F > 0, the radius increase) rises further
//!   above the tread datum than the profile falls below it;
//! * **no stray points**: every point lies within [`MAX_OFF_M`] of the curve its neighbours
//!   within [`WINDOW_M`] describe (a zig-zag or a bad reading lies its own size off; the
//!   sharpest radii of real profiles, flange roots, gauge corners and the rounded edges of
//!   switch blades, are millimetres, and lie micrometres off such a fit, as does the noise of a
//!   measured profile).

use super::files::FileKind;
use super::ProfileError;

/// The narrowest profile accepted \[m\].
pub const MIN_PROFILE_WIDTH_M: f64 = 0.01;
/// How far a point may lie off the curve its neighbours describe \[m\].
pub const MAX_OFF_M: f64 = 2.5e-5;
/// The neighbourhood of a point that describes the curve there \[m\].
pub const WINDOW_M: f64 = 5e-4;
/// How far (at least) a rail's highest point lies above both its ends \[m\].
const TOP_ABOVE_ENDS_M: f64 = 1e-3;

/// Checks the points `(y, z)` \[m\] of a profile read from `file`; `lines[i]` is the 1-based
/// line of point i where the format has one.
pub fn check_points(
    pts: &[(f64, f64)],
    kind: FileKind,
    file: &str,
    lines: Option<&[usize]>,
) -> Result<(), ProfileError> {
    let line = |i: usize| lines.and_then(|l| l.get(i).copied()).unwrap_or(0);
    let fail = |i: Option<usize>, problem: String| ProfileError::Implausible {
        file: file.into(),
        line: i.map_or(0, line),
        problem,
    };
    let (Some(first), Some(last)) = (pts.first(), pts.last()) else {
        return Ok(());
    };
    let width = (last.0 - first.0).abs();
    if width < MIN_PROFILE_WIDTH_M {
        return Err(fail(
            None,
            format!(
                "it spans {:.3} mm across, less than {} mm: a file in metres needs a \
                 `# units: m` line",
                width * 1e3,
                MIN_PROFILE_WIDTH_M * 1e3
            ),
        ));
    }
    let dir = (last.0 - first.0).signum();
    if let Some(i) = (1..pts.len()).find(|&i| !((pts[i].0 - pts[i - 1].0) * dir > 0.0)) {
        return Err(fail(
            Some(i),
            format!(
                "y goes from {:.4} to {:.4} mm: the points must run along the profile in one \
                 direction (a stray point?)",
                pts[i - 1].0 * 1e3,
                pts[i].0 * 1e3
            ),
        ));
    }
    check_orientation(pts, kind).map_err(|(i, p)| fail(i, p))?;
    check_smoothness(pts).map_err(|(i, p)| fail(Some(i), p))
}

/// The rail's top inside its span, the wheel's flange above the tread.
fn check_orientation(pts: &[(f64, f64)], kind: FileKind) -> Result<(), (Option<usize>, String)> {
    let (mut hi, mut lo) = (0, 0);
    for (i, p) in pts.iter().enumerate() {
        if p.1 > pts[hi].1 {
            hi = i;
        }
        if p.1 < pts[lo].1 {
            lo = i;
        }
    }
    let (first, last) = (pts[0].1, pts[pts.len() - 1].1);
    match kind {
        FileKind::Rail => {
            let top = pts[hi].1;
            if top - first < TOP_ABOVE_ENDS_M || top - last < TOP_ABOVE_ENDS_M {
                return Err((
                    Some(hi),
                    format!(
                        "its highest point (y = {:.3} mm) is not above both ends of the head: \
                         upside down? (z up, or a `# z: down` line)",
                        pts[hi].0 * 1e3
                    ),
                ));
            }
        }
        FileKind::Wheel => {
            // F from the tread datum: the flange's rise is larger than any fall below it
            let (rise, fall) = (pts[hi].1, -pts[lo].1);
            if rise < fall {
                return Err((
                    Some(lo),
                    format!(
                        "the radius increase F reaches {:.3} mm but only {:.3} mm up the flange: \
                         upside down? (F is positive up the flange, or a `# z: down` line)",
                        -fall * 1e3,
                        rise * 1e3
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Every point within [`MAX_OFF_M`] (else the error names the furthest) of the quadratic its neighbours within [`WINDOW_M`] fit
/// (least squares in the frame of their chord, the point itself left out, so that a steep
/// gauge or flange face is fitted as well as the tread and one point cannot pull the fit to
/// itself). A zig-zag or a stray reading lies its own size off; a sharp real corner of the
/// section (a radius of a millimetre) a few micrometres, measurement noise about as much.
fn check_smoothness(pts: &[(f64, f64)]) -> Result<(), (usize, String)> {
    let dist = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).hypot(a.1 - b.1);
    let mut worst = (0, 0.0f64);
    for (i, &p) in pts.iter().enumerate() {
        // the neighbours within the window, and at least three either side
        let (Some(lo), Some(hi)) = (i.checked_sub(3), Some(i + 3).filter(|&h| h < pts.len()))
        else {
            continue;
        };
        let lo = (0..lo)
            .rev()
            .take_while(|&j| dist(pts[j], p) <= WINDOW_M)
            .last()
            .unwrap_or(lo);
        let hi = (hi + 1..pts.len())
            .take_while(|&j| dist(pts[j], p) <= WINDOW_M)
            .last()
            .unwrap_or(hi);
        let (d0, d1) = (pts[hi].0 - pts[lo].0, pts[hi].1 - pts[lo].1);
        let len = d0.hypot(d1);
        let (ux, uy) = (d0 / len, d1 / len);
        // normal equations of v = c0 + c1 u + c2 u² (sums of u^k and u^k v)
        let mut su = [0.0f64; 5];
        let mut sv = [0.0f64; 3];
        for (j, q) in pts.iter().enumerate().take(hi + 1).skip(lo) {
            if j == i {
                continue;
            }
            let (x, y) = (q.0 - p.0, q.1 - p.1);
            // (u in units of the window: the normal equations well scaled)
            let (u, v) = ((x * ux + y * uy) / WINDOW_M, -x * uy + y * ux);
            let mut uk = 1.0;
            for (k, s) in su.iter_mut().enumerate() {
                *s += uk;
                if k < 3 {
                    sv[k] += uk * v;
                }
                uk *= u;
            }
        }
        let m = nalgebra::Matrix3::new(
            su[0], su[1], su[2], su[1], su[2], su[3], su[2], su[3], su[4],
        );
        let Some(c) = m.lu().solve(&nalgebra::Vector3::new(sv[0], sv[1], sv[2])) else {
            continue;
        };
        let off = c[0].abs();
        if off > worst.1 {
            worst = (i, off);
        }
    }
    // the point furthest off, not the first (a stray point pulls its neighbours' fits too)
    let (i, off) = worst;
    if off > MAX_OFF_M {
        let p = pts[i];
        return Err((
            i,
            format!(
                "the point at y = {:.3} mm lies {:.3} mm off the curve its neighbours within \
                     {} mm describe (more than {} mm): a stray or noisy point?",
                p.0 * 1e3,
                off * 1e3,
                WINDOW_M * 1e3,
                MAX_OFF_M * 1e3
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::{RailProfile, WheelProfile};

    fn nodes(c: &crate::profile::Curve) -> Vec<(f64, f64)> {
        let (a, b) = (c.y_min(), c.y_max());
        let n = ((b - a) / 5e-5).round() as usize;
        (0..=n)
            .map(|i| {
                let y = a + (b - a) * i as f64 / n as f64;
                (y, c.eval(y).z)
            })
            .collect()
    }

    #[test]
    fn the_built_in_profiles_pass_and_their_faults_are_named() {
        let rail = nodes(&RailProfile::e60e1().curve);
        let wheel = nodes(&WheelProfile::s1002().curve);
        assert!(check_points(&rail, FileKind::Rail, "r", None).is_ok());
        assert!(check_points(&wheel, FileKind::Wheel, "w", None).is_ok());
        let uic = nodes(&RailProfile::uic60().curve);
        assert!(check_points(&uic, FileKind::Rail, "u", None).is_ok());
        let says = |pts: &[(f64, f64)], kind, want: &str| {
            let e = check_points(pts, kind, "f.csv", None)
                .expect_err(want)
                .to_string();
            assert!(e.contains(want), "{e}");
        };
        let flip = |p: &[(f64, f64)]| p.iter().map(|&(y, z)| (y, -z)).collect::<Vec<_>>();
        says(&flip(&rail), FileKind::Rail, "upside down");
        says(&flip(&wheel), FileKind::Wheel, "upside down");
        let metres = |p: &[(f64, f64)]| {
            p.iter()
                .map(|&(y, z)| (y * 1e-3, z * 1e-3))
                .collect::<Vec<_>>()
        };
        says(&metres(&rail), FileKind::Rail, "units: m");
        let mut stray = rail.clone();
        stray.insert(rail.len() / 2, (1e-3, 2e-3));
        says(&stray, FileKind::Rail, "one direction");
        let zigzag: Vec<_> = rail
            .iter()
            .enumerate()
            .map(|(i, &(y, z))| (y, z + if i % 2 == 0 { 5e-5 } else { -5e-5 }))
            .collect();
        says(&zigzag, FileKind::Rail, "stray or noisy");
        // a spike 2 mm high in y order (a bad reading between two good ones)
        let mut spike = rail.clone();
        let m = rail.len() / 3;
        spike[m].1 += 2e-3;
        says(&spike, FileKind::Rail, "stray or noisy");
        // the reversed order is the same profile
        let back: Vec<_> = rail.iter().rev().copied().collect();
        assert!(check_points(&back, FileKind::Rail, "r", None).is_ok());
    }
}
