//! The discrete tangential problem solved element by element (Gauss–Seidel, as Kalker's and
//! Vollebregt's ConvexGS): each element's traction from its own 2 × 2 problem with the others
//! held. A shift is one such convex problem; steady rolling is reached by marching the
//! transient problem one element's travel at a time until nothing changes.

use super::influence::InfluenceTable;

/// The discrete problem on the loaded elements, with Coulomb's law and the bound `g_I`:
/// `|p_I| ≤ g_I`, the slip `S_I = 0` where it sticks, `p_I = −g_I S_I/|S_I|` where it slips.
/// * A shift from rest: `S_I = δ_I + (A p)_I`.
/// * Steady rolling: `S_I = w_I dx + (A p)_I − (A p)_{I⁺}`, `I⁺` the element upstream (at
///   x + dx). Its Gauss–Seidel iteration is marginal (the operator nearly annihilates a
///   uniform traction: its smooth errors neither grow nor decay), so it is solved as the limit
///   of the transient problem, each step `S_I = w_I dx + (A pᵏ)_I − (A pᵏ⁻¹)_{I⁺}`: the
///   convex problem of a symmetric positive definite A, warm-started from the last step.
pub(super) struct Problem<'a> {
    pub table: &'a InfluenceTable,
    pub rolling: bool,
    /// The loaded elements' grid indices (ix, iy), in sweep order: leading edge first.
    pub at: &'a [(usize, usize)],
    /// Rigid slip of each loaded element (x, y) \[m\]: δ, or w dx.
    pub rigid: &'a [(f64, f64)],
    /// Traction bound of each loaded element \[Pa\].
    pub bound: &'a [f64],
}

/// What the sweeps found.
pub(super) struct Solved {
    /// Traction of each loaded element (x, y) \[Pa\].
    pub traction: Vec<(f64, f64)>,
    /// Whether each loaded element slips.
    pub slip: Vec<bool>,
    /// Sweeps made (over all the steps of a march).
    pub sweeps: usize,
    /// The largest change of an element's traction in the last sweep (a shift) or the last
    /// step (rolling), over the largest traction.
    pub residual: f64,
}

impl Problem<'_> {
    /// Solves the problem: at most `max_sweeps` sweeps in all.
    pub fn solve(&self, tolerance: f64, max_sweeps: usize) -> Solved {
        let n = self.at.len();
        let mut p = vec![(0.0, 0.0); n];
        let mut slip = vec![false; n];
        if !self.rolling {
            let (sweeps, change) =
                self.sweeps(self.rigid, &mut p, &mut slip, tolerance, max_sweeps);
            return Solved {
                residual: change / largest(&p),
                traction: p,
                slip,
                sweeps,
            };
        }
        let (mut sweeps, mut residual) = (0, f64::INFINITY);
        // the march's step is a map p ↦ G(p) whose fixed point is the steady state; it
        // converges slowly (the transient of rolling from rest), Anderson's mixing of the
        // last steps accelerates it (the fixed point, and so the result, is the same)
        let mut mixing = Anderson::new(ANDERSON_DEPTH, 2 * n);
        let mut rhs = vec![(0.0, 0.0); n];
        while sweeps < max_sweeps && residual > tolerance {
            // the displacement the last state leaves where the material goes next
            for (e, r) in rhs.iter_mut().enumerate() {
                let u = self.displacement_at(&p, self.at[e].0 as isize + 1, self.at[e].1 as isize);
                *r = (self.rigid[e].0 - u.0, self.rigid[e].1 - u.1);
            }
            let x = p.clone();
            let (s, _) = self.sweeps(&rhs, &mut p, &mut slip, tolerance, SWEEPS_PER_STEP);
            sweeps += s;
            residual = p
                .iter()
                .zip(&x)
                .fold(0.0f64, |m, (a, b)| m.max((a.0 - b.0).hypot(a.1 - b.1)))
                / largest(&p);
            if residual <= tolerance {
                break;
            }
            // the next state: the mixed one, brought back within the bounds
            mixing.next(&x, &mut p);
            for (q, g) in p.iter_mut().zip(self.bound) {
                let t = q.0.hypot(q.1);
                if t > *g {
                    let f = if t > 0.0 { g / t } else { 0.0 };
                    *q = (q.0 * f, q.1 * f);
                }
            }
        }
        Solved {
            traction: p,
            slip,
            sweeps,
            residual,
        }
    }

    /// `(A p)` at element (i, j) of the grid (any, loaded or not).
    fn displacement_at(&self, p: &[(f64, f64)], i: isize, j: isize) -> (f64, f64) {
        let mut u = (0.0, 0.0);
        for (f, &(fi, fj)) in self.at.iter().enumerate() {
            let k = self.table.at(i - fi as isize, j - fj as isize);
            u.0 += k[0] * p[f].0 + k[2] * p[f].1;
            u.1 += k[2] * p[f].0 + k[1] * p[f].1;
        }
        u
    }

    /// Gauss–Seidel on `S = rhs + A p` from `p`, until no traction changes by more than
    /// `tolerance` of the largest traction or after `max_sweeps`: the sweeps made and the last
    /// sweep's largest change \[Pa\].
    fn sweeps(
        &self,
        rhs: &[(f64, f64)],
        p: &mut [(f64, f64)],
        slip: &mut [bool],
        tolerance: f64,
        max_sweeps: usize,
    ) -> (usize, f64) {
        let n = self.at.len();
        let g_max = self.bound.iter().fold(0.0f64, |m, g| m.max(*g));
        let mut s: Vec<(f64, f64)> = (0..n)
            .map(|e| {
                let u = self.displacement_at(p, self.at[e].0 as isize, self.at[e].1 as isize);
                (rhs[e].0 + u.0, rhs[e].1 + u.1)
            })
            .collect();
        let k0 = self.table.at(0, 0);
        let (mut sweeps, mut change) = (0, f64::INFINITY);
        while sweeps < max_sweeps && change > tolerance * largest(p) {
            sweeps += 1;
            change = 0.0;
            for e in 0..n {
                let (rx, ry) = (s[e].0 - k0[0] * p[e].0, s[e].1 - k0[1] * p[e].1);
                let (q, slips) = local(rx, ry, k0[0], k0[1], self.bound[e]);
                let (dx, dy) = (q.0 - p[e].0, q.1 - p[e].1);
                slip[e] = slips;
                if dx == 0.0 && dy == 0.0 {
                    continue;
                }
                change = change.max(dx.hypot(dy));
                p[e] = q;
                // every loaded element's slip follows the change
                let (ie, je) = (self.at[e].0 as isize, self.at[e].1 as isize);
                for (f, &(fi, fj)) in self.at.iter().enumerate() {
                    let k = self.table.at(fi as isize - ie, fj as isize - je);
                    s[f].0 += k[0] * dx + k[2] * dy;
                    s[f].1 += k[2] * dx + k[1] * dy;
                }
            }
            if g_max <= 0.0 {
                break;
            }
        }
        (sweeps, change)
    }
}

/// Gauss–Seidel sweeps per step of the march: the step need not be solved (only its fixed
/// point matters), one sweep and the mixing get there fastest.
const SWEEPS_PER_STEP: usize = 1;

/// Steps Anderson's mixing remembers.
const ANDERSON_DEPTH: usize = 6;

/// Anderson's acceleration of a fixed-point iteration x ↦ G(x) (type II, Walker & Ni 2011):
/// the next iterate is the combination of the last steps' G that makes their residual
/// G(x) − x least.
pub(super) struct Anderson {
    depth: usize,
    /// The last iterates' G and residuals, flattened (x, y, x, y, …).
    g: std::collections::VecDeque<Vec<f64>>,
    f: std::collections::VecDeque<Vec<f64>>,
    len: usize,
}

impl Anderson {
    pub(super) fn new(depth: usize, len: usize) -> Self {
        Self {
            depth,
            g: Default::default(),
            f: Default::default(),
            len,
        }
    }

    /// Takes the step from `x` to `gx = G(x)` and replaces `gx` by the mixed next iterate.
    pub(super) fn next(&mut self, x: &[(f64, f64)], gx: &mut [(f64, f64)]) {
        let flat = |v: &[(f64, f64)]| v.iter().flat_map(|p| [p.0, p.1]).collect::<Vec<f64>>();
        let (g, xf) = (flat(gx), flat(x));
        let f: Vec<f64> = g.iter().zip(&xf).map(|(a, b)| a - b).collect();
        self.g.push_back(g.clone());
        self.f.push_back(f.clone());
        if self.g.len() > self.depth + 1 {
            self.g.pop_front();
            self.f.pop_front();
        }
        let m = self.g.len() - 1;
        if m == 0 {
            return;
        }
        // differences of successive residuals and G's
        let df: Vec<Vec<f64>> = (0..m)
            .map(|k| {
                (0..self.len)
                    .map(|i| self.f[k + 1][i] - self.f[k][i])
                    .collect()
            })
            .collect();
        let mut a = nalgebra::DMatrix::<f64>::zeros(m, m);
        let mut b = nalgebra::DVector::<f64>::zeros(m);
        for i in 0..m {
            for j in 0..=i {
                let v: f64 = df[i].iter().zip(&df[j]).map(|(p, q)| p * q).sum();
                a[(i, j)] = v;
                a[(j, i)] = v;
            }
            b[i] = df[i].iter().zip(&f).map(|(p, q)| p * q).sum();
        }
        let reg = 1e-12 * a.trace().max(f64::MIN_POSITIVE);
        for i in 0..m {
            a[(i, i)] += reg;
        }
        let Some(gamma) = a.cholesky().map(|c| c.solve(&b)) else {
            return;
        };
        let mut next = g;
        for k in 0..m {
            for (i, v) in next.iter_mut().enumerate() {
                *v -= gamma[k] * (self.g[k + 1][i] - self.g[k][i]);
            }
        }
        for (q, v) in gx.iter_mut().zip(next.chunks_exact(2)) {
            *q = (v[0], v[1]);
        }
    }
}

/// The largest traction magnitude (the smallest normal number when all are zero).
fn largest(p: &[(f64, f64)]) -> f64 {
    p.iter()
        .fold(f64::MIN_POSITIVE, |m, q| m.max(q.0.hypot(q.1)))
}

/// One element's traction for the slip `r + diag(kx, ky) p` of the others held at `r`:
/// sticking (slip zero) when that traction is within the bound `g`, else sliding at the bound
/// against its slip. Returns the traction and whether it slips.
pub(super) fn local(rx: f64, ry: f64, kx: f64, ky: f64, g: f64) -> ((f64, f64), bool) {
    let stick = (-rx / kx, -ry / ky);
    if stick.0.hypot(stick.1) <= g {
        return (stick, false);
    }
    if g <= 0.0 {
        return ((0.0, 0.0), true);
    }
    // slip S = r + K p with p = −g S/|S|: S_i = r_i t/(t + g k_i) with t = |S| the root of
    // Σ r_i²/(t + g k_i)² = 1 (decreasing in t, above 1 at t = 0 since the stick traction
    // exceeds the bound); Newton from below converges monotonically (the function is convex)
    let f = |t: f64| {
        let (ux, uy) = (rx / (t + g * kx), ry / (t + g * ky));
        let v = ux * ux + uy * uy - 1.0;
        let dv = -2.0 * (ux * ux / (t + g * kx) + uy * uy / (t + g * ky));
        (v, dv)
    };
    let mut t = 0.0;
    for _ in 0..60 {
        let (v, dv) = f(t);
        let next = t - v / dv;
        if !(next > t) {
            break;
        }
        let done = next - t <= 1e-14 * next;
        t = next;
        if done {
            break;
        }
    }
    let (px, py) = (-g * rx / (t + g * kx), -g * ry / (t + g * ky));
    ((px, py), true)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_local_problem_sticks_inside_the_bound_and_slides_at_it_against_its_slip() {
        let ((px, py), slips) = local(1e-6, -2e-6, 1e-11, 2e-11, 1e9);
        assert!(!slips);
        assert!((px + 1e5).abs() < 1e-6 && (py - 1e5).abs() < 1e-6);
        let (rx, ry, kx, ky, g) = (3e-6, -1e-6, 1e-12, 2.5e-12, 2e5);
        let ((px, py), slips) = local(rx, ry, kx, ky, g);
        assert!(slips);
        assert!((px.hypot(py) / g - 1.0).abs() < 1e-12);
        let (sx, sy) = (rx + kx * px, ry + ky * py);
        // the traction opposes the slip
        let cross = px * sy - py * sx;
        assert!(cross.abs() < 1e-9 * g * sx.hypot(sy), "{cross}");
        assert!(px * sx + py * sy < 0.0);
    }
}
