//! A banded matrix as its diagonals, and two of them fused into one operator (SIMD kernels).

use super::BandedSym;

impl BandedSym<f64> {
    /// The matrix stored by diagonals, for fast products.
    pub fn diagonals(&self) -> Diagonals {
        let (n, b) = (self.n, self.b);
        let diags = (0..=b.min(n.saturating_sub(1)))
            .map(|k| {
                (0..n - k)
                    .map(|i| self.data[i * (b + 1) + k])
                    .collect::<Vec<f64>>()
            })
            .collect::<Vec<_>>();
        let offsets: Vec<usize> = (0..diags.len()).collect();
        // drop the all-zero diagonals
        let (offsets, diags): (Vec<usize>, Vec<Vec<f64>>) = offsets
            .into_iter()
            .zip(diags)
            .filter(|(_, d)| d.iter().any(|&v| v != 0.0))
            .unzip();
        Diagonals { n, offsets, diags }
    }
}

/// A symmetric banded matrix stored by its non-zero diagonals (upper half): products are
/// straight vector loops the compiler vectorises.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Diagonals {
    n: usize,
    offsets: Vec<usize>,
    diags: Vec<Vec<f64>>,
}

impl Diagonals {
    /// `y += s · A x`.
    pub fn mul_add(&self, x: &[f64], s: f64, y: &mut [f64]) {
        let n = self.n;
        let (x, y) = (&x[..n], &mut y[..n]);
        for (&k, d) in self.offsets.iter().zip(&self.diags) {
            if k == 0 {
                for ((yi, &di), &xi) in y.iter_mut().zip(d).zip(x) {
                    *yi += s * di * xi;
                }
            } else {
                // upper: y[i] += d[i] x[i+k]; lower: y[i+k] += d[i] x[i]
                for ((yi, &di), &xj) in y[..n - k].iter_mut().zip(d).zip(&x[k..]) {
                    *yi += s * di * xj;
                }
                for ((yj, &di), &xi) in y[k..].iter_mut().zip(d).zip(&x[..n - k]) {
                    *yj += s * di * xi;
                }
            }
        }
    }
}

/// Two symmetric banded matrices of the same size stored together by diagonals, for the fused
/// product `y = A₁ x₁ + A₂ x₂` (one pass over memory).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PairDiagonals {
    n: usize,
    /// Diagonal k: entries (i, i + k) of each of the two matrices.
    diags: Vec<[Vec<f64>; 2]>,
}

impl PairDiagonals {
    /// From two matrices of the same size.
    pub fn new(a: &BandedSym<f64>, b: &BandedSym<f64>) -> Self {
        let n = a.n;
        let bw = a.b.max(b.b).min(n.saturating_sub(1));
        let diags = (0..=bw)
            .map(|k| [a, b].map(|m| (0..n - k).map(|i| m.get(i, i + k)).collect()))
            .collect();
        PairDiagonals { n, diags }
    }

    /// `y = A₁ x₁ + A₂ x₂`.
    pub fn mul(&self, x: [&[f64]; 2], y: &mut [f64]) {
        pair_mul(&self.diags, self.n, x, y);
    }

    /// [`PairDiagonals::mul`] for two sets of vectors in one pass over the matrices.
    pub fn mul2(&self, x: [&[f64]; 2], y: &mut [f64], p: [&[f64]; 2], q: &mut [f64]) {
        pair_mul2(&self.diags, self.n, x, y, p, q);
    }
}

/// Two fused products sharing the matrices, compiled for AVX2/FMA too and picked at run time.
#[multiversion::multiversion(targets("x86_64+avx2+fma", "x86_64+sse4.1"))]
#[allow(clippy::needless_range_loop)] // equal-length slices indexed together vectorise best
fn pair_mul2(
    diags: &[[Vec<f64>; 2]],
    n: usize,
    x: [&[f64]; 2],
    y: &mut [f64],
    p: [&[f64]; 2],
    q: &mut [f64],
) {
    let (x1, x2, y) = (&x[0][..n], &x[1][..n], &mut y[..n]);
    let (p1, p2, q) = (&p[0][..n], &p[1][..n], &mut q[..n]);
    for (k, [d1, d2]) in diags.iter().enumerate() {
        let m = n - k;
        let (d1, d2) = (&d1[..m], &d2[..m]);
        if k == 0 {
            // the main diagonal first, written rather than added (no clearing pass)
            for i in 0..m {
                y[i] = d1[i] * x1[i] + d2[i] * x2[i];
                q[i] = d1[i] * p1[i] + d2[i] * p2[i];
            }
        } else {
            // upper: y[i] += d(i) · x[i + k]
            let (yu, a, b) = (&mut y[..m], &x1[k..], &x2[k..]);
            let (qu, e, f) = (&mut q[..m], &p1[k..], &p2[k..]);
            for i in 0..m {
                yu[i] += d1[i] * a[i] + d2[i] * b[i];
                qu[i] += d1[i] * e[i] + d2[i] * f[i];
            }
        }
        if k > 0 {
            // lower: y[i + k] += d(i) · x[i]
            let (yl, a, b) = (&mut y[k..], &x1[..m], &x2[..m]);
            let (ql, e, f) = (&mut q[k..], &p1[..m], &p2[..m]);
            for i in 0..m {
                yl[i] += d1[i] * a[i] + d2[i] * b[i];
                ql[i] += d1[i] * e[i] + d2[i] * f[i];
            }
        }
    }
}

/// One fused product `y = A₁ x₁ + A₂ x₂` (a rail whose matrices no other rail shares),
/// compiled like [`pair_mul2`].
#[multiversion::multiversion(targets("x86_64+avx2+fma", "x86_64+sse4.1"))]
#[allow(clippy::needless_range_loop)] // equal-length slices indexed together vectorise best
fn pair_mul(diags: &[[Vec<f64>; 2]], n: usize, x: [&[f64]; 2], y: &mut [f64]) {
    let (x1, x2, y) = (&x[0][..n], &x[1][..n], &mut y[..n]);
    for (k, [d1, d2]) in diags.iter().enumerate() {
        let m = n - k;
        let (d1, d2) = (&d1[..m], &d2[..m]);
        if k == 0 {
            for i in 0..m {
                y[i] = d1[i] * x1[i] + d2[i] * x2[i];
            }
        } else {
            let (yu, a, b) = (&mut y[..m], &x1[k..], &x2[k..]);
            for i in 0..m {
                yu[i] += d1[i] * a[i] + d2[i] * b[i];
            }
            let (yl, a, b) = (&mut y[k..], &x1[..m], &x2[..m]);
            for i in 0..m {
                yl[i] += d1[i] * a[i] + d2[i] * b[i];
            }
        }
    }
}
