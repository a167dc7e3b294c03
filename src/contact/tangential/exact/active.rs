//! The tangential problem by an active-set iteration: with the elements split into stick and
//! slip and the slip directions held, the tractions in the stick area solve a linear system
//! (restarted GMRES with the FFT convolution, preconditioned by the rolling problem's local
//! form — FASTSIM's, each strip's traction the sum of its increments from the leading
//! edge); then the split and the directions are updated from the result, until they hold.

use super::convolution::Convolution;
use super::solver::local;

/// The problem on the loaded elements (as [`super::solver::Problem`]).
pub(super) struct Active<'a> {
    pub conv: Convolution,
    pub nx: usize,
    pub ny: usize,
    pub rolling: bool,
    /// Diagonal of the element's own influence (x, y) \[m/Pa\].
    pub k0: (f64, f64),
    pub at: &'a [(usize, usize)],
    pub rigid: &'a [(f64, f64)],
    pub bound: &'a [f64],
}

/// What the iteration found: tractions and whether each slips, outer iterations and the
/// residual of Coulomb's law (over the largest traction).
pub(super) struct Found {
    pub traction: Vec<(f64, f64)>,
    pub slip: Vec<bool>,
    pub iterations: usize,
    pub residual: f64,
}

/// Outer iterations at most.
const MAX_OUTER: usize = 80;

/// Outer iterations Anderson's mixing remembers.
const OUTER_MIXING: usize = 5;

impl Active<'_> {
    /// `S = rigid + B p` at the loaded elements for the tractions `p` of the loaded elements.
    fn slip_of(&mut self, p: &[(f64, f64)], with_rigid: bool, out: &mut [(f64, f64)]) {
        let (nx, ny) = (self.nx, self.ny);
        let (mut px, mut py) = (vec![0.0; nx * ny], vec![0.0; nx * ny]);
        for (&(i, j), q) in self.at.iter().zip(p) {
            px[i * ny + j] = q.0;
            py[i * ny + j] = q.1;
        }
        let (mut ux, mut uy) = (vec![0.0; (nx + 1) * ny], vec![0.0; (nx + 1) * ny]);
        self.conv.apply(&px, &py, &mut ux, &mut uy);
        for (e, &(i, j)) in self.at.iter().enumerate() {
            let k = i * ny + j;
            let (mut sx, mut sy) = (ux[k], uy[k]);
            if self.rolling {
                sx -= ux[k + ny];
                sy -= uy[k + ny];
            }
            if with_rigid {
                sx += self.rigid[e].0;
                sy += self.rigid[e].1;
            }
            out[e] = (sx, sy);
        }
    }

    /// Solves, from all-stick; None when the split does not settle.
    pub fn solve(&mut self, tolerance: f64) -> Option<Found> {
        let n = self.at.len();
        let mut slip = vec![false; n];
        let mut p = vec![(0.0, 0.0); n];
        let mut s = vec![(0.0, 0.0); n];
        // each element's upstream neighbour among the loaded ones (the preconditioner's strip)
        let mut index = vec![usize::MAX; self.nx * self.ny];
        for (e, &(i, j)) in self.at.iter().enumerate() {
            index[i * self.ny + j] = e;
        }
        let upstream: Vec<usize> = self
            .at
            .iter()
            .map(|&(i, j)| {
                if self.rolling && i + 1 < self.nx {
                    index[(i + 1) * self.ny + j]
                } else {
                    usize::MAX
                }
            })
            .collect();
        // the outer iteration p ↦ (stick solve, Coulomb's law) converges linearly in the slip
        // directions; Anderson's mixing of its last steps accelerates it
        let mut mixing = super::solver::Anderson::new(OUTER_MIXING, 2 * n);
        // the stick solve as accurate as the outer iteration is far (an inexact Newton's
        // forcing term): a tenth of the last change, down to a hundredth of the tolerance
        let mut accuracy = 1e-2f64;
        // a slip residual r changes the tractions by about r / k0: the stick solve's target
        // in tractions, of the largest one (of the largest bound before there are any)
        let mut traction_scale = self.bound.iter().fold(0.0f64, |m, g| m.max(*g));
        let k_min = self.k0.0.min(self.k0.1);
        for outer in 1..=MAX_OUTER {
            let x = p.clone();
            self.stick_solve(&slip, &upstream, &mut p, accuracy * k_min * traction_scale);
            self.slip_of(&p, true, &mut s);
            // Coulomb's law at each element from its slip with the others held
            for e in 0..n {
                let (rx, ry) = (s[e].0 - self.k0.0 * p[e].0, s[e].1 - self.k0.1 * p[e].1);
                let (q, slips) = local(rx, ry, self.k0.0, self.k0.1, self.bound[e]);
                slip[e] = slips;
                p[e] = q;
            }
            let scale = p
                .iter()
                .fold(f64::MIN_POSITIVE, |m, q| m.max(q.0.hypot(q.1)));
            // (an element on the edge of the bound may swap stick and slip with no change of
            // its traction to speak of: the tractions decide)
            let worst = p
                .iter()
                .zip(&x)
                .fold(0.0f64, |m, (a, b)| m.max((a.0 - b.0).hypot(a.1 - b.1)));
            accuracy = (0.1 * worst / scale).clamp(1e-2 * tolerance, 1e-2);
            traction_scale = scale;
            if worst <= tolerance * scale {
                return Some(Found {
                    traction: p,
                    slip,
                    iterations: outer,
                    residual: worst / scale,
                });
            }
            // the next: mixed, the slipping tractions back on their bound
            mixing.next(&x, &mut p);
            for e in 0..n {
                let t = p[e].0.hypot(p[e].1);
                let g = self.bound[e];
                if (slip[e] || t > g) && t > 0.0 {
                    p[e] = (p[e].0 * g / t, p[e].1 * g / t);
                }
            }
        }
        None
    }

    /// The stick elements' tractions for the slip elements' held (`p` on entry): restarted
    /// GMRES on `S = 0` there, to a residual `target` \[m\].
    fn stick_solve(
        &mut self,
        slip: &[bool],
        upstream: &[usize],
        p: &mut [(f64, f64)],
        target: f64,
    ) {
        let n = self.at.len();
        let stick: Vec<usize> = (0..n).filter(|&e| !slip[e]).collect();
        if stick.is_empty() {
            return;
        }
        let mut pos = vec![usize::MAX; n];
        for (k, &e) in stick.iter().enumerate() {
            pos[e] = k;
        }
        let m = 2 * stick.len();
        // the residual to correct: −S at the stick elements of the current tractions
        let mut s = vec![(0.0, 0.0); n];
        self.slip_of(p, true, &mut s);
        let b: Vec<f64> = stick.iter().flat_map(|&e| [-s[e].0, -s[e].1]).collect();
        let k0 = self.k0;
        // the preconditioner: y ↦ the strip sums of y / k0 from the leading edge
        let precondition = |y: &[f64], out: &mut Vec<(f64, f64)>| {
            out.clear();
            out.resize(n, (0.0, 0.0));
            for (k, &e) in stick.iter().enumerate() {
                let mut v = (y[2 * k] / k0.0, y[2 * k + 1] / k0.1);
                let u = upstream[e];
                if u != usize::MAX && pos[u] != usize::MAX {
                    v.0 += out[u].0;
                    v.1 += out[u].1;
                }
                out[e] = v;
            }
        };
        let mut full = Vec::new();
        let mut apply = |y: &[f64], out: &mut [f64], this: &mut Self| {
            precondition(y, &mut full);
            let mut s = vec![(0.0, 0.0); n];
            this.slip_of(&full, false, &mut s);
            for (k, &e) in stick.iter().enumerate() {
                out[2 * k] = s[e].0;
                out[2 * k + 1] = s[e].1;
            }
        };
        let y = gmres(m, &b, target, 400, |y, out| apply(y, out, self));
        let mut delta = Vec::new();
        precondition(&y, &mut delta);
        for &e in &stick {
            p[e] = (p[e].0 + delta[e].0, p[e].1 + delta[e].1);
        }
    }
}

/// Restarted GMRES(30) for `M y = b` from zero, to a residual `target` or `max_products`
/// products.
fn gmres(
    m: usize,
    b: &[f64],
    target: f64,
    max_products: usize,
    mut apply: impl FnMut(&[f64], &mut [f64]),
) -> Vec<f64> {
    const RESTART: usize = 30;
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut y = vec![0.0; m];
    let mut products = 0;
    let mut r = b.to_vec();
    let mut w = vec![0.0; m];
    while products < max_products {
        let beta = norm(&r);
        if beta <= target {
            break;
        }
        let mut v: Vec<Vec<f64>> = vec![r.iter().map(|x| x / beta).collect()];
        let mut h = vec![[0.0; RESTART + 1]; RESTART];
        let (mut cs, mut sn) = ([0.0; RESTART], [0.0; RESTART]);
        let mut g = [0.0; RESTART + 1];
        g[0] = beta;
        let mut k = 0;
        while k < RESTART && products < max_products {
            apply(&v[k], &mut w);
            products += 1;
            // modified Gram–Schmidt
            for (i, vi) in v.iter().enumerate() {
                let d: f64 = w.iter().zip(vi).map(|(a, b)| a * b).sum();
                h[k][i] = d;
                w.iter_mut().zip(vi).for_each(|(a, b)| *a -= d * b);
            }
            let wn = norm(&w);
            h[k][k + 1] = wn;
            for i in 0..k {
                let t = cs[i] * h[k][i] + sn[i] * h[k][i + 1];
                h[k][i + 1] = -sn[i] * h[k][i] + cs[i] * h[k][i + 1];
                h[k][i] = t;
            }
            let d = h[k][k].hypot(h[k][k + 1]);
            (cs[k], sn[k]) = if d > 0.0 {
                (h[k][k] / d, h[k][k + 1] / d)
            } else {
                (1.0, 0.0)
            };
            h[k][k] = d;
            h[k][k + 1] = 0.0;
            g[k + 1] = -sn[k] * g[k];
            g[k] *= cs[k];
            k += 1;
            if g[k].abs() <= target || wn == 0.0 {
                break;
            }
            v.push(w.iter().map(|x| x / wn).collect());
        }
        // back substitution for the combination of the basis
        let mut c = vec![0.0; k];
        for i in (0..k).rev() {
            let mut t = g[i];
            for j in i + 1..k {
                t -= h[j][i] * c[j];
            }
            c[i] = t / h[i][i];
        }
        for (ci, vi) in c.iter().zip(&v) {
            y.iter_mut().zip(vi).for_each(|(a, b)| *a += ci * b);
        }
        if g[k].abs() <= target {
            break;
        }
        // the true residual for the restart
        apply(&y, &mut w);
        products += 1;
        r = b.iter().zip(&w).map(|(a, c)| a - c).collect();
    }
    y
}
