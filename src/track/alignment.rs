//! Horizontal alignment and cant: straights, circular curves and clothoid transitions.
//!
//! The centre line is given by its curvature κ(s) along the arc length s: 0 on straights,
//! ±1/R on curves (positive turning left), linear in s on transitions (clothoids). The heading
//! is `θ(s) = ∫κ ds` (exact, piecewise quadratic) and the position `∫(cos θ, sin θ) ds`,
//! integrated by 3-point Gauss–Legendre on 0.5 m intervals and interpolated by cubic Hermite
//! (error below 1e-9 m on a 150 m curve). The cant (superelevation of the outer rail) is
//! constant on curves and linear on transitions; it rolls the track frame about the tangent by
//! `asin(cant / 1.5 m)`, raising the outer rail.

use rapier3d_f64::math::{Rotation, Vector};

/// Lateral distance between the rail centres used to turn cant into an angle \[m\].
pub const CANT_BASE_M: f64 = 1.5;

/// One piece of alignment.
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(tag = "type", rename_all = "lowercase", deny_unknown_fields)]
pub enum Segment {
    /// A straight.
    Straight {
        /// Length \[m\].
        length_m: f64,
    },
    /// A circular curve.
    Curve {
        /// Length \[m\].
        length_m: f64,
        /// Radius \[m\], positive.
        radius_m: f64,
        /// `left` (default) or `right`.
        #[serde(default)]
        direction: Direction,
        /// Cant: superelevation of the outer rail \[m\].
        #[serde(default)]
        cant_m: f64,
    },
    /// A clothoid from the previous segment's end curvature and cant to the given ones.
    Transition {
        /// Length \[m\].
        length_m: f64,
        /// Radius at the end \[m\] (omit, or 0, for a straight end).
        #[serde(default)]
        end_radius_m: f64,
        /// Turning direction at the end.
        #[serde(default)]
        direction: Direction,
        /// Cant at the end \[m\].
        #[serde(default)]
        end_cant_m: f64,
    },
}

/// Turning direction of a curve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Turning to +y.
    #[default]
    Left,
    /// Turning to −y.
    Right,
}

impl Segment {
    fn length(&self) -> f64 {
        match *self {
            Segment::Straight { length_m }
            | Segment::Curve { length_m, .. }
            | Segment::Transition { length_m, .. } => length_m,
        }
    }
}

/// Errors in an alignment.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("segment {index}: {problem} (value: {value})")]
pub struct AlignmentError {
    /// 0-based segment index.
    pub index: usize,
    /// What is wrong.
    pub problem: String,
    /// The value.
    pub value: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Piece {
    s0: f64,
    length: f64,
    k0: f64,
    k1: f64,
    c0: f64,
    c1: f64,
    theta0: f64,
}

/// A horizontal alignment with cant.
#[derive(Clone, Debug, PartialEq)]
pub struct Alignment {
    pieces: Vec<Piece>,
    length: f64,
    step: f64,
    /// (x, y) at every `step`.
    xy: Vec<(f64, f64)>,
    straight: bool,
}

/// The local track frame at one station.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackFrame {
    /// Station \[m\].
    pub s_m: f64,
    /// Centre line at rail-top level \[m\] (world).
    pub origin_m: Vector,
    /// Rotation from the local track frame (x along, y left, z up, rolled by the cant) to the
    /// world.
    pub rotation: Rotation,
    /// Curvature [1/m] (positive turning left).
    pub curvature_1pm: f64,
    /// Roll from the cant \[rad\], right-handed about the tangent (negative lifts the right rail).
    pub cant_rad: f64,
}

impl TrackFrame {
    /// A world point in local track coordinates.
    pub fn to_local(&self, p: Vector) -> Vector {
        self.rotation.inverse() * (p - self.origin_m)
    }
    /// A local point in world coordinates.
    pub fn to_world(&self, p: Vector) -> Vector {
        self.origin_m + self.rotation * p
    }
}

impl Segment {
    /// Curvature \[1/m\] and cant \[m\] at the segment's start and end (k0, k1, c0, c1), a
    /// transition starting from the previous segment's end values `k`, `c`; or what is wrong
    /// and the value.
    fn ends(&self, k: f64, c: f64) -> Result<(f64, f64, f64, f64), (&'static str, f64)> {
        let signed = |r: f64, d: Direction| {
            if d == Direction::Left {
                1.0 / r
            } else {
                -1.0 / r
            }
        };
        Ok(match *self {
            Segment::Straight { .. } => (0.0, 0.0, 0.0, 0.0),
            Segment::Curve {
                radius_m,
                direction,
                cant_m,
                ..
            } => {
                if !(radius_m.is_finite() && radius_m > 0.0) {
                    return Err(("radius must be positive", radius_m));
                }
                if !(cant_m.is_finite() && cant_m.abs() < CANT_BASE_M) {
                    return Err(("cant must be below 1.5 m", cant_m));
                }
                let kk = signed(radius_m, direction);
                (kk, kk, cant_m, cant_m)
            }
            Segment::Transition {
                end_radius_m,
                direction,
                end_cant_m,
                ..
            } => {
                if !(end_radius_m.is_finite() && end_radius_m >= 0.0) {
                    return Err((
                        "end radius must be positive (0 for a straight end)",
                        end_radius_m,
                    ));
                }
                if !(end_cant_m.is_finite() && end_cant_m.abs() < CANT_BASE_M) {
                    return Err(("cant must be below 1.5 m", end_cant_m));
                }
                let kk = if end_radius_m == 0.0 {
                    0.0
                } else {
                    signed(end_radius_m, direction)
                };
                (k, kk, c, end_cant_m)
            }
        })
    }
}

impl Alignment {
    /// A straight of the given length \[m\], along +x from the origin.
    pub fn straight(length_m: f64) -> Self {
        Self::new(&[Segment::Straight { length_m }]).expect("a positive straight is valid")
    }

    /// An alignment from segments, starting at the origin heading +x.
    pub fn new(segments: &[Segment]) -> Result<Self, AlignmentError> {
        use crate::limits::{MAX_SEGMENTS, MAX_TRACK_LENGTH_M};
        if segments.len() > MAX_SEGMENTS {
            return Err(AlignmentError {
                index: MAX_SEGMENTS,
                problem: format!("more than {MAX_SEGMENTS} segments"),
                value: segments.len() as f64,
            });
        }
        let mut pieces = Vec::new();
        let (mut s, mut k, mut c, mut theta) = (0.0, 0.0, 0.0, 0.0);
        for (index, seg) in segments.iter().enumerate() {
            let len = seg.length();
            let bad = |problem: &str, value: f64| AlignmentError {
                index,
                problem: problem.into(),
                value,
            };
            if !(len.is_finite() && len > 0.0) {
                return Err(bad("length must be positive", len));
            }
            if s + len > MAX_TRACK_LENGTH_M {
                return Err(bad(
                    &format!("the track would be longer than {MAX_TRACK_LENGTH_M} m"),
                    len,
                ));
            }
            let (k0, k1, c0, c1) = seg
                .ends(k, c)
                .map_err(|(problem, value)| bad(problem, value))?;
            pieces.push(Piece {
                s0: s,
                length: len,
                k0,
                k1,
                c0,
                c1,
                theta0: theta,
            });
            theta += 0.5 * (k0 + k1) * len;
            s += len;
            k = k1;
            c = c1;
        }
        if pieces.is_empty() {
            return Err(AlignmentError {
                index: 0,
                problem: "no segments".into(),
                value: 0.0,
            });
        }
        let straight = pieces
            .iter()
            .all(|p| p.k0 == 0.0 && p.k1 == 0.0 && p.c0 == 0.0 && p.c1 == 0.0);
        // a straight needs no table: its positions are computed directly
        let n = if straight {
            1
        } else {
            (s / 0.5).ceil().max(1.0) as usize
        };
        let step = s / n as f64;
        let mut a = Alignment {
            pieces,
            length: s,
            step,
            xy: Vec::with_capacity(n + 1),
            straight,
        };
        a.tabulate(n);
        Ok(a)
    }

    /// The positions (x, y) at `n + 1` stations evenly along the track, by 3-point
    /// Gauss–Legendre integration of the heading.
    fn tabulate(&mut self, n: usize) {
        let step = self.step;
        let (mut x, mut y) = (0.0, 0.0);
        self.xy.push((0.0, 0.0));
        let gl = [
            (-0.774_596_669_241_483_4, 5.0 / 18.0),
            (0.0, 8.0 / 18.0),
            (0.774_596_669_241_483_4, 5.0 / 18.0),
        ];
        for i in 0..n {
            let (sa, sb) = (i as f64 * step, (i + 1) as f64 * step);
            let (m, h) = (0.5 * (sa + sb), 0.5 * (sb - sa));
            for (u, w) in gl {
                let th = self.heading(m + h * u);
                x += 2.0 * h * w * th.cos();
                y += 2.0 * h * w * th.sin();
            }
            self.xy.push((x, y));
        }
    }

    /// Total length \[m\].
    pub fn length_m(&self) -> f64 {
        self.length
    }

    fn piece(&self, s: f64) -> &Piece {
        let i = self.pieces.partition_point(|p| p.s0 <= s).saturating_sub(1);
        &self.pieces[i]
    }

    /// Curvature at s [1/m] (beyond the ends: the end values).
    pub fn curvature(&self, s: f64) -> f64 {
        let p = self.piece(s);
        let u = ((s - p.s0) / p.length).clamp(0.0, 1.0);
        p.k0 + u * (p.k1 - p.k0)
    }

    /// Cant \[m\] at s.
    pub fn cant_m(&self, s: f64) -> f64 {
        let p = self.piece(s);
        let u = ((s - p.s0) / p.length).clamp(0.0, 1.0);
        p.c0 + u * (p.c1 - p.c0)
    }

    /// Heading \[rad\] at s (beyond the ends the alignment continues straight).
    pub fn heading(&self, s: f64) -> f64 {
        let p = self.piece(s);
        let d = (s - p.s0).clamp(0.0, p.length);
        p.theta0 + p.k0 * d + 0.5 * (p.k1 - p.k0) / p.length * d * d
    }

    /// Centre-line position (x, y) at s \[m\].
    pub fn position(&self, s: f64) -> (f64, f64) {
        if self.straight {
            return (s, 0.0);
        }
        if s < 0.0 || s > self.length {
            let e = s.clamp(0.0, self.length);
            let (x, y) = self.position(e);
            let th = self.heading(e);
            return (x + (s - e) * th.cos(), y + (s - e) * th.sin());
        }
        let u = s / self.step;
        let i = (u as usize).min(self.xy.len() - 2);
        let t = u - i as f64;
        let h = self.step;
        let (p0, p1) = (self.xy[i], self.xy[i + 1]);
        let (a0, a1) = (self.heading(i as f64 * h), self.heading((i + 1) as f64 * h));
        let (h00, h10, h01, h11) = (
            2.0 * t * t * t - 3.0 * t * t + 1.0,
            t * t * t - 2.0 * t * t + t,
            -2.0 * t * t * t + 3.0 * t * t,
            t * t * t - t * t,
        );
        let x = h00 * p0.0 + h10 * h * a0.cos() + h01 * p1.0 + h11 * h * a1.cos();
        let y = h00 * p0.1 + h10 * h * a0.sin() + h01 * p1.1 + h11 * h * a1.sin();
        (x, y)
    }

    /// Roll of the track frame about its tangent from the cant \[rad\] (right-handed about x:
    /// negative lifts the right rail, the outer rail of a left curve).
    pub fn cant_angle(&self, s: f64) -> f64 {
        let c = self.cant_m(s);
        let k = self.curvature(s);
        let p = self.piece(s);
        // sign from the curve direction of this piece (the larger end curvature)
        let dir = if k != 0.0 {
            k.signum()
        } else {
            (p.k0 + p.k1).signum()
        };
        -dir * (c / CANT_BASE_M).asin()
    }

    /// The local track frame at s, with the rail-top height `z_m`.
    pub fn frame(&self, s: f64, z_m: f64) -> TrackFrame {
        if self.straight {
            return TrackFrame {
                s_m: s,
                origin_m: Vector::new(s, 0.0, z_m),
                rotation: Rotation::IDENTITY,
                curvature_1pm: 0.0,
                cant_rad: 0.0,
            };
        }
        let (x, y) = self.position(s);
        let th = self.heading(s);
        let cant = self.cant_angle(s);
        let rotation = Rotation::from_rotation_z(th) * Rotation::from_rotation_x(cant);
        TrackFrame {
            s_m: s,
            origin_m: Vector::new(x, y, z_m),
            rotation,
            curvature_1pm: self.curvature(s),
            cant_rad: cant,
        }
    }

    /// Station of the point of the centre line nearest to world point `p`, starting from
    /// `s_guess` (Newton on the tangential distance).
    pub fn project(&self, p: Vector, s_guess: f64) -> f64 {
        if self.straight {
            return p.x;
        }
        let mut s = s_guess;
        for _ in 0..4 {
            let (x, y) = self.position(s);
            let th = self.heading(s);
            let ds = (p.x - x) * th.cos() + (p.y - y) * th.sin();
            s += ds;
            if ds.abs() < 1e-10 {
                break;
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_circle_closes() {
        let r = 100.0;
        let a = Alignment::new(&[Segment::Curve {
            length_m: 2.0 * std::f64::consts::PI * r,
            radius_m: r,
            direction: Direction::Left,
            cant_m: 0.0,
        }])
        .unwrap();
        let (x, y) = a.position(a.length_m());
        assert!(x.abs() < 1e-9 && y.abs() < 1e-9, "({x}, {y})");
        let (x, y) = a.position(0.5 * std::f64::consts::PI * r);
        assert!((x - r).abs() < 1e-9 && (y - r).abs() < 1e-9, "({x}, {y})");
    }

    #[test]
    fn clothoid_end_point_matches_its_series() {
        // clothoid of length l to radius R, c = R l: the Fresnel series of x and y
        let (l, r) = (100.0f64, 1200.0f64);
        let a = Alignment::new(&[Segment::Transition {
            length_m: l,
            end_radius_m: r,
            direction: Direction::Left,
            end_cant_m: 0.1,
        }])
        .unwrap();
        let (x, y) = a.position(l);
        let c = r * l;
        let xs = l - l.powi(5) / (40.0 * c * c) + l.powi(9) / (3456.0 * c.powi(4))
            - l.powi(13) / (599_040.0 * c.powi(6));
        let ys = l.powi(3) / (6.0 * c) - l.powi(7) / (336.0 * c.powi(3))
            + l.powi(11) / (42_240.0 * c.powi(5));
        assert!(
            (x - xs).abs() < 1e-9 && (y - ys).abs() < 1e-9,
            "({x}, {y}) vs ({xs}, {ys})"
        );
        assert!((a.cant_m(50.0) - 0.05).abs() < 1e-12);
        assert!((a.heading(l) - l / (2.0 * r)).abs() < 1e-15);
    }

    #[test]
    fn projection_finds_the_station() {
        let a = Alignment::new(&[
            Segment::Straight { length_m: 50.0 },
            Segment::Transition {
                length_m: 60.0,
                end_radius_m: 300.0,
                direction: Direction::Right,
                end_cant_m: 0.12,
            },
            Segment::Curve {
                length_m: 100.0,
                radius_m: 300.0,
                direction: Direction::Right,
                cant_m: 0.12,
            },
        ])
        .unwrap();
        for s in [10.0, 70.0, 150.0] {
            let f = a.frame(s, 0.0);
            let p = f.to_world(Vector::new(0.0, 0.7, 0.2));
            let back = a.project(p, s + 3.0);
            assert!((back - s).abs() < 1e-6, "{s} → {back}");
        }
        // right curve: cant lifts the left rail (positive roll); the left rail's top is higher
        assert!(a.cant_angle(150.0) > 0.0);
        let f = a.frame(150.0, 0.0);
        assert!(
            f.to_world(Vector::new(0.0, 0.75, 0.0)).z > f.to_world(Vector::new(0.0, -0.75, 0.0)).z
        );
        assert!(Alignment::new(&[Segment::Curve {
            length_m: 10.0,
            radius_m: -300.0,
            direction: Direction::Left,
            cant_m: 0.0
        }])
        .is_err());
    }
}
