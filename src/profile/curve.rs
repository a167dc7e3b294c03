//! Single-valued profile curves z(y), tabulated on a uniform grid for O(1) evaluation.
//!
//! A [`Curve`] stores z, dz/dy and d²z/dy² at nodes spaced [`Curve::DEFAULT_STEP_M`] apart and
//! evaluates z by cubic Hermite interpolation (exact z and slope at every node, C¹), the second
//! derivative linearly. Curves are built from an exact definition (a closure giving z, z', z'')
//! or from measured points through a parametric cubic spline.

/// Value, slope and second derivative of a curve at one abscissa.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    /// z \[m\].
    pub z: f64,
    /// dz/dy [–].
    pub dz: f64,
    /// d²z/dy² [1/m].
    pub ddz: f64,
}

impl CurvePoint {
    /// Signed curvature `z'' / (1 + z'²)^{3/2}` [1/m].
    pub fn curvature(&self) -> f64 {
        self.ddz / (1.0 + self.dz * self.dz).powf(1.5)
    }
}

/// A tabulated single-valued curve z(y) on `[y_min, y_max]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    y0: f64,
    step: f64,
    inv_step: f64,
    z: Vec<f64>,
    dz: Vec<f64>,
    ddz: Vec<f64>,
    /// (z, dz·step, ddz, 0) per node, interleaved for the hot path.
    packed: Vec<[f64; 4]>,
}

/// Why a curve could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CurveError {
    /// Fewer than 4 usable points.
    #[error("too few points ({0}) for a profile: need at least 4")]
    TooFewPoints(usize),
    /// A non-finite coordinate.
    #[error("point {index} is not finite: ({y}, {z})")]
    NotFinite {
        /// 0-based index of the point.
        index: usize,
        /// y value.
        y: f64,
        /// z value.
        z: f64,
    },
    /// The domain is empty or reversed.
    #[error("empty domain [{0}, {1}]")]
    EmptyDomain(f64, f64),
    /// The domain is wider than any wheel or rail profile (a unit error?).
    #[error("the profile spans {0} m laterally, more than {max} m (a unit error?)", max = crate::limits::MAX_PROFILE_WIDTH_M)]
    TooWide(f64),
}

impl Curve {
    /// Default node spacing: 0.05 mm.
    pub const DEFAULT_STEP_M: f64 = 5e-5;

    /// Tabulates an exact definition on `[y_min, y_max]` with node spacing close to `step`.
    pub fn from_fn(
        y_min: f64,
        y_max: f64,
        step: f64,
        f: impl Fn(f64) -> CurvePoint,
    ) -> Result<Self, CurveError> {
        if !(y_max > y_min) || !y_min.is_finite() || !y_max.is_finite() {
            return Err(CurveError::EmptyDomain(y_min, y_max));
        }
        if y_max - y_min > crate::limits::MAX_PROFILE_WIDTH_M {
            return Err(CurveError::TooWide(y_max - y_min));
        }
        if !(step.is_finite() && step >= 1e-7) {
            return Err(CurveError::EmptyDomain(y_min, y_max));
        }
        let n = ((y_max - y_min) / step).ceil().max(1.0) as usize;
        let step = (y_max - y_min) / n as f64;
        let mut c = Curve {
            y0: y_min,
            step,
            inv_step: 1.0 / step,
            z: Vec::with_capacity(n + 1),
            dz: Vec::with_capacity(n + 1),
            ddz: Vec::with_capacity(n + 1),
            packed: Vec::new(),
        };
        for i in 0..=n {
            let p = f(y_min + i as f64 * step);
            c.z.push(p.z);
            c.dz.push(p.dz);
            c.ddz.push(p.ddz);
        }
        c.pack();
        Ok(c)
    }

    /// Builds a curve through measured points `(y, z)` \[m\] with a chord-length parametric cubic
    /// spline. The domain is the longest run of the spline over which y increases (the part of
    /// a rail head above the under-head turn-back, for instance) that contains `keep_y` if given.
    pub fn from_points(points: &[(f64, f64)], keep_y: Option<f64>) -> Result<Self, CurveError> {
        let pts = clean_points(points)?;
        let mut t = vec![0.0; pts.len()];
        for i in 1..pts.len() {
            t[i] = t[i - 1] + (pts[i].0 - pts[i - 1].0).hypot(pts[i].1 - pts[i - 1].1);
        }
        let sy = Spline::natural(&t, &pts.iter().map(|p| p.0).collect::<Vec<_>>());
        let sz = Spline::natural(&t, &pts.iter().map(|p| p.1).collect::<Vec<_>>());
        // dense sampling in t, find the monotonic-y runs
        let sub = 8;
        let m = (pts.len() - 1) * sub;
        let ts: Vec<f64> = (0..=m)
            .map(|k| {
                t[k / sub]
                    + (k % sub) as f64 / sub as f64
                        * (t[(k / sub + 1).min(pts.len() - 1)] - t[k / sub])
            })
            .collect();
        let ys: Vec<f64> = ts.iter().map(|&u| sy.eval(u).0).collect();
        let pick = pick_run(&ts, &ys, &sy, keep_y);
        let Some((a, b)) = pick else {
            return Err(CurveError::TooFewPoints(0));
        };
        let (y_min, y_max) = (ys[a], ys[b]);
        let eval = |y: f64| -> CurvePoint {
            // bracket in the dense samples, then Newton on y(t) = y
            let k = match ys[a..=b].binary_search_by(|v| v.total_cmp(&y)) {
                Ok(i) => i,
                Err(i) => i.saturating_sub(1),
            }
            .min(b - a - 1)
                + a;
            let (mut lo, mut hi) = (ts[k], ts[k + 1]);
            let mut u = lo + (hi - lo) * ((y - ys[k]) / (ys[k + 1] - ys[k])).clamp(0.0, 1.0);
            for _ in 0..40 {
                let (yv, yd, _) = sy.eval(u);
                let r = yv - y;
                if r > 0.0 {
                    hi = u;
                } else {
                    lo = u;
                }
                if r.abs() < 1e-14 {
                    break;
                }
                let mut next = u - r / yd;
                if !(next > lo && next < hi) {
                    next = 0.5 * (lo + hi);
                }
                u = next;
            }
            let (_, yd, ydd) = sy.eval(u);
            let (zv, zd, zdd) = sz.eval(u);
            CurvePoint {
                z: zv,
                dz: zd / yd,
                ddz: (zdd * yd - zd * ydd) / (yd * yd * yd),
            }
        };
        Curve::from_fn(
            y_min,
            y_max,
            Self::DEFAULT_STEP_M.min((y_max - y_min) / 8.0),
            eval,
        )
    }

    /// The curve smoothed by a Whittaker smoother (penalised second differences) with
    /// half-power cut-off wavelength `cutoff_m` \[m\]: waves shorter than that (measurement noise,
    /// facets of digitised profiles) are removed, the shape at longer wavelengths is kept. The
    /// ends are held by the data (no end conditions are imposed).
    pub fn smoothed(&self, cutoff_m: f64) -> Curve {
        let n = self.z.len();
        if !(cutoff_m > 0.0) || n < 5 {
            return self.clone();
        }
        let wh = 2.0 * std::f64::consts::PI * self.step / cutoff_m;
        let lambda = 1.0 / wh.powi(4);
        // (I + λ DᵀD) z = z_data, D the second-difference operator: symmetric pentadiagonal
        let mut diag = vec![1.0; n];
        let mut off1 = vec![0.0; n];
        let mut off2 = vec![0.0; n];
        for k in 0..n - 2 {
            // row of D: (1, −2, 1) at k, k+1, k+2
            let c = [1.0, -2.0, 1.0];
            for a in 0..3 {
                diag[k + a] += lambda * c[a] * c[a];
                if a + 1 < 3 {
                    off1[k + a] += lambda * c[a] * c[a + 1];
                }
                if a + 2 < 3 {
                    off2[k + a] += lambda * c[a] * c[a + 2];
                }
            }
        }
        let z = solve_pentadiagonal(&diag, &off1, &off2, &self.z);
        let h = self.step;
        let mut dz = vec![0.0; n];
        let mut ddz = vec![0.0; n];
        for i in 0..n {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            dz[i] = (z[b] - z[a]) / ((b - a) as f64 * h);
            let c = i.clamp(1, n - 2);
            ddz[i] = (z[c + 1] - 2.0 * z[c] + z[c - 1]) / (h * h);
        }
        let mut c = Curve {
            y0: self.y0,
            step: self.step,
            inv_step: self.inv_step,
            z,
            dz,
            ddz,
            packed: Vec::new(),
        };
        c.pack();
        c
    }

    /// Lower end of the domain \[m\].
    pub fn y_min(&self) -> f64 {
        self.y0
    }

    /// Upper end of the domain \[m\].
    pub fn y_max(&self) -> f64 {
        self.y0 + self.step * (self.z.len() - 1) as f64
    }

    /// Node spacing \[m\].
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Is `y` inside the domain?
    #[inline]
    pub fn contains(&self, y: f64) -> bool {
        y >= self.y0 && y <= self.y_max()
    }

    fn pack(&mut self) {
        let h = self.step;
        self.packed = (0..self.z.len())
            .map(|i| [self.z[i], self.dz[i] * h, self.ddz[i], 0.0])
            .collect();
    }

    #[inline]
    fn locate(&self, y: f64) -> (usize, f64) {
        let last = self.packed.len() - 1;
        let u = ((y - self.y0) * self.inv_step).clamp(0.0, last as f64);
        let i = (u as usize).min(last - 1);
        (i, u - i as f64)
    }

    /// z, z', z'' at `y` (clamped to the domain).
    #[inline]
    pub fn eval(&self, y: f64) -> CurvePoint {
        let (i, t) = self.locate(y);
        let (p, q) = (self.packed[i], self.packed[i + 1]);
        let (z0, d0, z1, d1) = (p[0], p[1], q[0], q[1]);
        let t2 = t * t;
        let t3 = t2 * t;
        let z = (2.0 * t3 - 3.0 * t2 + 1.0) * z0
            + (t3 - 2.0 * t2 + t) * d0
            + (-2.0 * t3 + 3.0 * t2) * z1
            + (t3 - t2) * d1;
        let dz = ((6.0 * t2 - 6.0 * t) * (z0 - z1)
            + (3.0 * t2 - 4.0 * t + 1.0) * d0
            + (3.0 * t2 - 2.0 * t) * d1)
            * self.inv_step;
        let ddz = p[2] + t * (q[2] - p[2]);
        CurvePoint { z, dz, ddz }
    }

    /// z and z' at `y`.
    #[inline]
    pub fn z_dz(&self, y: f64) -> (f64, f64) {
        let (i, t) = self.locate(y);
        let (p, q) = (self.packed[i], self.packed[i + 1]);
        let (z0, d0, z1, d1) = (p[0], p[1], q[0], q[1]);
        let t2 = t * t;
        let z = z0
            + t * (d0 + t * ((3.0 * (z1 - z0) - 2.0 * d0 - d1) + t * (d0 + d1 - 2.0 * (z1 - z0))));
        let dz = ((6.0 * t2 - 6.0 * t) * (z0 - z1)
            + (3.0 * t2 - 4.0 * t + 1.0) * d0
            + (3.0 * t2 - 2.0 * t) * d1)
            * self.inv_step;
        (z, dz)
    }

    /// z at `y` only.
    #[inline]
    pub fn z(&self, y: f64) -> f64 {
        let (i, t) = self.locate(y);
        let (p, q) = (self.packed[i], self.packed[i + 1]);
        // Hermite in Horner form around the chord
        let dz = q[0] - p[0];
        p[0] + t * (p[1] + t * ((3.0 * dz - 2.0 * p[1] - q[1]) + t * (p[1] + q[1] - 2.0 * dz)))
    }

    /// The nodes as points `(y, z)`.
    pub fn nodes(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.z
            .iter()
            .enumerate()
            .map(move |(i, &z)| (self.y0 + i as f64 * self.step, z))
    }

    /// Highest node `(y, z)`.
    pub fn highest(&self) -> (f64, f64) {
        self.nodes()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((self.y0, self.z[0]))
    }
}

/// The points checked finite, repeated ones dropped, oriented so that y mostly increases; at
/// least four.
fn clean_points(points: &[(f64, f64)]) -> Result<Vec<(f64, f64)>, CurveError> {
    for (index, &(y, z)) in points.iter().enumerate() {
        if !(y.is_finite() && z.is_finite()) {
            return Err(CurveError::NotFinite { index, y, z });
        }
    }
    // drop repeated points
    let mut pts: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    for &p in points {
        if pts
            .last()
            .is_none_or(|q: &(f64, f64)| (p.0 - q.0).hypot(p.1 - q.1) > 1e-12)
        {
            pts.push(p);
        }
    }
    if pts.len() < 4 {
        return Err(CurveError::TooFewPoints(pts.len()));
    }
    // orient so that y mostly increases
    if pts[pts.len() - 1].0 < pts[0].0 {
        pts.reverse();
    }
    Ok(pts)
}

/// The run of the dense samples `ts`, `ys` (of the spline `sy`) over which y increases that
/// contains `keep_y` if given, else the longest: its first and last sample.
fn pick_run(ts: &[f64], ys: &[f64], sy: &Spline, keep_y: Option<f64>) -> Option<(usize, usize)> {
    let m = ys.len() - 1;
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut start = 0;
    for k in 1..=m {
        let inc = ys[k] > ys[k - 1] && sy.eval(ts[k]).1 > 0.0;
        if !inc {
            if k - 1 > start {
                runs.push((start, k - 1));
            }
            start = k;
        }
    }
    if m > start {
        runs.push((start, m));
    }
    match keep_y {
        Some(y) => runs
            .iter()
            .copied()
            .find(|&(a, b)| ys[a] <= y && y <= ys[b]),
        None => None,
    }
    .or_else(|| {
        runs.iter()
            .copied()
            .max_by(|a, b| (ys[a.1] - ys[a.0]).total_cmp(&(ys[b.1] - ys[b.0])))
    })
}

/// Solves a symmetric positive-definite pentadiagonal system by banded Gaussian elimination
/// (`d` diagonal, `e` first and `f` second off-diagonal).
fn solve_pentadiagonal(d: &[f64], e: &[f64], f: &[f64], b: &[f64]) -> Vec<f64> {
    let n = d.len();
    // band[i] = [a(i,i-2), a(i,i-1), a(i,i), a(i,i+1), a(i,i+2)]
    let mut band: Vec<[f64; 5]> = (0..n)
        .map(|i| {
            [
                if i >= 2 { f[i - 2] } else { 0.0 },
                if i >= 1 { e[i - 1] } else { 0.0 },
                d[i],
                if i + 1 < n { e[i] } else { 0.0 },
                if i + 2 < n { f[i] } else { 0.0 },
            ]
        })
        .collect();
    let mut y = b.to_vec();
    for k in 0..n {
        let piv = band[k][2];
        for r in 1..=2 {
            let i = k + r;
            if i >= n {
                break;
            }
            // a(i,k) sits at band[i][2 - r]
            let m = band[i][2 - r] / piv;
            if m == 0.0 {
                continue;
            }
            for c in 0..=2 {
                // a(i, k + c) -= m a(k, k + c)
                let col_i = 2 - r + c; // index of column k+c in row i
                if col_i < 5 {
                    band[i][col_i] -= m * band[k][2 + c];
                }
            }
            y[i] -= m * y[k];
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let mut v = y[i];
        if i + 1 < n {
            v -= band[i][3] * x[i + 1];
        }
        if i + 2 < n {
            v -= band[i][4] * x[i + 2];
        }
        x[i] = v / band[i][2];
    }
    x
}

/// A natural cubic spline through (t_i, v_i) (also Kalker's coefficients' interpolation).
pub(crate) struct Spline {
    t: Vec<f64>,
    v: Vec<f64>,
    m: Vec<f64>, // second derivatives
}

impl Spline {
    /// The spline through `v` at the increasing `t`, zero second derivative at both ends.
    pub(crate) fn natural(t: &[f64], v: &[f64]) -> Self {
        let n = t.len();
        let mut m = vec![0.0; n];
        if n > 2 {
            // tridiagonal system for interior second derivatives
            let mut a = vec![0.0; n];
            let mut b = vec![0.0; n];
            let mut c = vec![0.0; n];
            let mut d = vec![0.0; n];
            for i in 1..n - 1 {
                let h0 = t[i] - t[i - 1];
                let h1 = t[i + 1] - t[i];
                a[i] = h0;
                b[i] = 2.0 * (h0 + h1);
                c[i] = h1;
                d[i] = 6.0 * ((v[i + 1] - v[i]) / h1 - (v[i] - v[i - 1]) / h0);
            }
            // Thomas algorithm on 1..n-2
            for i in 2..n - 1 {
                let w = a[i] / b[i - 1];
                b[i] -= w * c[i - 1];
                d[i] -= w * d[i - 1];
            }
            m[n - 2] = d[n - 2] / b[n - 2];
            for i in (1..n - 2).rev() {
                m[i] = (d[i] - c[i] * m[i + 1]) / b[i];
            }
        }
        Spline {
            t: t.to_vec(),
            v: v.to_vec(),
            m,
        }
    }

    /// The value at `u`, clamped to the nodes' range.
    pub(crate) fn at_clamped(&self, u: f64) -> f64 {
        let n = self.t.len();
        self.eval(u.clamp(self.t[0], self.t[n - 1])).0
    }

    /// value, first and second derivative at u
    fn eval(&self, u: f64) -> (f64, f64, f64) {
        let n = self.t.len();
        let i = match self.t.binary_search_by(|x| x.total_cmp(&u)) {
            Ok(i) => i.min(n - 2),
            Err(i) => i.saturating_sub(1).min(n - 2),
        };
        let h = self.t[i + 1] - self.t[i];
        let a = (self.t[i + 1] - u) / h;
        let b = (u - self.t[i]) / h;
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let val = a * self.v[i]
            + b * self.v[i + 1]
            + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let d1 = (self.v[i + 1] - self.v[i]) / h - (3.0 * a * a - 1.0) / 6.0 * h * m0
            + (3.0 * b * b - 1.0) / 6.0 * h * m1;
        let d2 = a * m0 + b * m1;
        (val, d1, d2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_tabulation_of_a_circle_is_exact_to_a_nanometre() {
        let r = 0.3;
        let f = |y: f64| {
            let s = (r * r - y * y).sqrt();
            CurvePoint {
                z: s - r,
                dz: -y / s,
                ddz: -r * r / (s * s * s),
            }
        };
        let c = Curve::from_fn(-0.02, 0.02, Curve::DEFAULT_STEP_M, f).unwrap();
        for k in 0..997 {
            let y = -0.0199 + k as f64 * 3.99e-5;
            let (a, b) = (c.eval(y), f(y));
            assert!((a.z - b.z).abs() < 1e-12);
            assert!((a.dz - b.dz).abs() < 1e-8);
            assert!((a.curvature() + 1.0 / r).abs() < 1e-3 / r);
        }
    }

    #[test]
    fn spline_through_points_of_a_circle() {
        let r = 0.013;
        let pts: Vec<(f64, f64)> = (0..=200)
            .map(|k| {
                let th = -1.2 + 2.4 * k as f64 / 200.0;
                (r * th.sin(), r * th.cos())
            })
            .collect();
        let c = Curve::from_points(&pts, None).unwrap();
        for k in 0..50 {
            let y = -0.011 + k as f64 * 0.022 / 50.0;
            let exact = (r * r - y * y).sqrt();
            assert!((c.z(y) - exact).abs() < 1e-9, "{y}");
            assert!((c.eval(y).curvature() + 1.0 / r).abs() < 0.01 / r);
        }
    }

    #[test]
    fn smoothing_keeps_long_waves_and_removes_short_ones() {
        // a parabola (curvature 3.33 /m) plus a 1.6 mm ripple of 1 µm
        let f = |y: f64| CurvePoint {
            z: -y * y / 0.6 + 1e-6 * (2.0 * std::f64::consts::PI * y / 1.6e-3).sin(),
            dz: 0.0,
            ddz: 0.0,
        };
        let c = Curve::from_fn(-0.03, 0.03, Curve::DEFAULT_STEP_M, f)
            .unwrap()
            .smoothed(6e-3);
        for k in 0..40 {
            let y = -0.02 + k as f64 * 1e-3;
            assert!(
                (c.z(y) + y * y / 0.6).abs() < 1.5e-7,
                "{y}: {}",
                c.z(y) + y * y / 0.6
            );
            assert!(
                (c.eval(y).ddz + 1.0 / 0.3).abs() < 0.1,
                "{y}: {}",
                c.eval(y).ddz
            );
        }
    }

    #[test]
    fn turn_back_truncates_the_domain() {
        // a head whose flank turns back below: the domain stops at the turn
        let mut pts: Vec<(f64, f64)> = (0..=100)
            .map(|k| {
                (
                    -0.03 + 0.06 * k as f64 / 100.0,
                    -(-0.03 + 0.06 * k as f64 / 100.0f64).powi(2),
                )
            })
            .collect();
        pts.extend((1..20).map(|k| (0.03 - 0.0005 * k as f64, -0.0009 - 0.001 * k as f64)));
        let c = Curve::from_points(&pts, Some(0.0)).unwrap();
        assert!(c.y_max() <= 0.0301 && c.y_min() <= -0.0299);
    }
}
