//! Symmetric banded matrices and their LDLᵀ factorisation (no pivoting), over real or complex
//! scalars: what the beam track needs (stiffness, mass and damping of a rail on supports are
//! banded when the degrees of freedom are numbered along the rail).

use nalgebra::ComplexField;

/// A symmetric matrix with half-bandwidth `b`: entry (i, j) for |i − j| ≤ b stored at
/// `data[i * (b + 1) + (j − i)]` for j ≥ i.
#[derive(Clone, Debug, PartialEq)]
pub struct BandedSym<T> {
    n: usize,
    b: usize,
    data: Vec<T>,
}

impl<T: ComplexField<RealField = f64> + Copy> BandedSym<T> {
    /// A zero n × n matrix of half-bandwidth b.
    pub fn zeros(n: usize, b: usize) -> Self {
        Self {
            n,
            b,
            data: vec![T::zero(); n * (b + 1)],
        }
    }

    /// Size.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Half-bandwidth.
    pub fn bandwidth(&self) -> usize {
        self.b
    }

    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        let (i, j) = if i <= j { (i, j) } else { (j, i) };
        debug_assert!(j - i <= self.b, "({i}, {j}) outside the band {}", self.b);
        i * (self.b + 1) + (j - i)
    }

    /// Entry (i, j) (zero outside the band).
    pub fn get(&self, i: usize, j: usize) -> T {
        if i.abs_diff(j) > self.b {
            T::zero()
        } else {
            self.data[self.idx(i, j)]
        }
    }

    /// Adds `v` to entries (i, j) and (j, i).
    pub fn add(&mut self, i: usize, j: usize, v: T) {
        let k = self.idx(i, j);
        self.data[k] += v;
    }

    /// Adds a dense symmetric block at the given global indices.
    pub fn add_block(&mut self, dofs: &[usize], block: &[f64], scale: f64) {
        let m = dofs.len();
        for a in 0..m {
            for c in a..m {
                let v = block[a * m + c] * scale;
                if v != 0.0 {
                    self.add(dofs[a], dofs[c], T::from_real(v));
                }
            }
        }
    }

    /// Clears row and column i and puts `diag` on the diagonal (a degree of freedom held fixed).
    pub fn isolate(&mut self, i: usize, diag: T) {
        let lo = i.saturating_sub(self.b);
        let hi = (i + self.b).min(self.n - 1);
        for j in lo..=hi {
            let k = self.idx(i, j);
            self.data[k] = T::zero();
        }
        let k = self.idx(i, i);
        self.data[k] = diag;
    }

    /// `s · self`.
    pub fn scaled(&self, s: T) -> BandedSym<T> {
        let mut out = self.clone();
        for o in out.data.iter_mut() {
            *o *= s;
        }
        out
    }

    /// `self + s · other` (same shape).
    pub fn combine(&self, other: &BandedSym<T>, s: T) -> BandedSym<T> {
        let mut out = self.clone();
        for (o, x) in out.data.iter_mut().zip(&other.data) {
            *o += s * *x;
        }
        out
    }

    /// `y = A x`.
    pub fn mul(&self, x: &[T], y: &mut [T]) {
        let (n, b) = (self.n, self.b);
        for v in y.iter_mut() {
            *v = T::zero();
        }
        for i in 0..n {
            let row = &self.data[i * (b + 1)..(i + 1) * (b + 1)];
            let mut acc = row[0] * x[i];
            for (k, &a) in row.iter().enumerate().skip(1) {
                let j = i + k;
                if j >= n {
                    break;
                }
                acc += a * x[j];
                y[j] += a * x[i];
            }
            y[i] += acc;
        }
    }

    /// LDLᵀ factorisation (no pivoting; fine for symmetric positive definite and for the
    /// complex symmetric matrices of damped frequency responses). `None` if a pivot vanishes.
    pub fn factor(&self) -> Option<BandedLdl<T>> {
        let (n, b) = (self.n, self.b);
        // L stored by rows in the same band layout (unit diagonal), D separately
        let mut l = vec![T::zero(); n * (b + 1)];
        let mut d = vec![T::zero(); n];
        for j in 0..n {
            // d_j = a_jj − Σ_k l_jk² d_k
            let k0 = j.saturating_sub(b);
            let mut dj = self.get(j, j);
            for k in k0..j {
                let ljk = l[k * (b + 1) + (j - k)];
                dj -= ljk * ljk * d[k];
            }
            if dj.modulus() < 1e-300 {
                return None;
            }
            d[j] = dj;
            // l_ij for i in j+1 ..= j+b: (a_ij − Σ_k l_ik l_jk d_k) / d_j, stored at l[j][i-j]
            for i in j + 1..(j + b + 1).min(n) {
                let mut v = self.get(i, j);
                let k0 = i.saturating_sub(b);
                for k in k0..j {
                    v -= l[k * (b + 1) + (i - k)] * l[k * (b + 1) + (j - k)] * d[k];
                }
                l[j * (b + 1) + (i - j)] = v / dj;
            }
        }
        // rows of L for the forward substitution: l_ij for j = i − b … i − 1, packed at the start
        let mut l_rows = vec![T::zero(); n * b];
        for i in 0..n {
            let j0 = i.saturating_sub(b);
            for j in j0..i {
                l_rows[i * b + b - i + j] = l[j * (b + 1) + (i - j)];
            }
        }
        let d_inv = d.iter().map(|&v| T::one() / v).collect();
        Some(BandedLdl {
            n,
            b,
            l,
            l_rows,
            d_inv,
        })
    }
}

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
        let z = vec![0.0; self.n];
        let mut q = vec![0.0; self.n];
        pair_mul2(&self.diags, self.n, x, y, [&z, &z], &mut q);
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

/// The factors of [`BandedSym::factor`]: `A = L D Lᵀ`, L unit lower triangular stored by
/// columns in band layout.
#[derive(Clone, Debug, PartialEq)]
pub struct BandedLdl<T> {
    n: usize,
    b: usize,
    l: Vec<T>,
    /// L by rows, aligned: row i holds l_{i, i−b} … l_{i, i−1} (zeros where i − b + k < 0).
    l_rows: Vec<T>,
    d_inv: Vec<T>,
}

impl<T: ComplexField<RealField = f64> + Copy> BandedLdl<T> {
    /// Half-bandwidth.
    pub fn bandwidth(&self) -> usize {
        self.b
    }

    /// Solves `A x = r` and `A y = s` in place at once (twice the work in little more than the
    /// time of one: the substitutions are latency-bound).
    pub fn solve2(&self, x: &mut [T], y: &mut [T]) {
        for i in 0..self.n {
            self.forward_row(i, x, y);
        }
        for j in (0..self.n).rev() {
            self.backward_row(j, x, y);
        }
    }

    /// Row i of the forward substitution L z = r for two right-hand sides.
    #[inline(always)]
    fn forward_row(&self, i: usize, x: &mut [T], y: &mut [T]) {
        let b = self.b;
        let j0 = i.saturating_sub(b);
        let row = &self.l_rows[i * b + b - (i - j0)..i * b + b];
        let (mut ax, mut ay) = (T::zero(), T::zero());
        for ((&l, &u), &v) in row.iter().zip(&x[j0..i]).zip(&y[j0..i]) {
            ax += l * u;
            ay += l * v;
        }
        x[i] -= ax;
        y[i] -= ay;
    }

    /// Row j of the back substitution D Lᵀ x = z for two right-hand sides.
    #[inline(always)]
    fn backward_row(&self, j: usize, x: &mut [T], y: &mut [T]) {
        let (n, b) = (self.n, self.b);
        let cnt = b.min(n - 1 - j);
        let col = &self.l[j * (b + 1) + 1..j * (b + 1) + 1 + cnt];
        let (mut ax, mut ay) = (T::zero(), T::zero());
        for ((&u, &v), &lij) in x[j + 1..j + 1 + cnt]
            .iter()
            .zip(&y[j + 1..j + 1 + cnt])
            .zip(col)
            .rev()
        {
            ax += lij * u;
            ay += lij * v;
        }
        x[j] = x[j] * self.d_inv[j] - ax;
        y[j] = y[j] * self.d_inv[j] - ay;
    }

    /// Solves `A x = rhs` in place.
    pub fn solve(&self, x: &mut [T]) {
        let (n, b) = (self.n, self.b);
        // L y = rhs, row by row: y_i = x_i − Σ_j l_ij y_j (j from i − b, farthest first so
        // that the sum waits on y_{i−1} only at its last term)
        for i in 0..n {
            let j0 = i.saturating_sub(b);
            let row = &self.l_rows[i * b + b - (i - j0)..i * b + b];
            let mut acc = T::zero();
            for (&l, &y) in row.iter().zip(&x[j0..i]) {
                acc += l * y;
            }
            x[i] -= acc;
        }
        // D z = y, Lᵀ x = z: x_j = z_j − Σ_i l_ij x_i (nearest last)
        for j in (0..n).rev() {
            let cnt = b.min(n - 1 - j);
            let col = &self.l[j * (b + 1) + 1..j * (b + 1) + 1 + cnt];
            let mut acc = T::zero();
            for (&xi, &lij) in x[j + 1..j + 1 + cnt].iter().zip(col).rev() {
                acc += lij * xi;
            }
            x[j] = x[j] * self.d_inv[j] - acc;
        }
    }
}

/// Four LDLᵀ factorisations laid out for substitutions on four right-hand sides at once as
/// the four lanes of one SIMD register (one system per lane; the left and right rail of a
/// uniform plane share their matrix), padded to a common size and half-bandwidth (padding rows
/// are identity, padding band entries zero).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct QuadLdl {
    n: [usize; 4],
    b: usize,
    /// Row i: l_{i, i−b} … l_{i, i−1} per lane.
    rows: Vec<[f64; 4]>,
    /// Column j: l_{j+1, j} … l_{j+b, j} per lane.
    cols: Vec<[f64; 4]>,
    d_inv: Vec<[f64; 4]>,
}

/// Widest half-bandwidth [`QuadLdl`] takes.
pub const QUAD_MAX_BAND: usize = 8;

impl QuadLdl {
    /// One factorisation per lane; `None` if the widest band exceeds [`QUAD_MAX_BAND`].
    pub fn new4(fs: [&BandedLdl<f64>; 4]) -> Option<QuadLdl> {
        let b = fs.iter().map(|f| f.b).max().unwrap_or(1).max(1);
        if b > QUAD_MAX_BAND {
            return None;
        }
        let n = fs.iter().map(|f| f.n).max().unwrap_or(0);
        // l_ij of one factorisation (zero outside its band and size)
        let entry = |m: &BandedLdl<f64>, i: usize, j: usize| -> f64 {
            if i < m.n && i > j && i - j <= m.b {
                m.l[j * (m.b + 1) + (i - j)]
            } else {
                0.0
            }
        };
        let mut rows = vec![[0.0; 4]; n * b];
        let mut cols = vec![[0.0; 4]; n * b];
        let mut d_inv = vec![[1.0; 4]; n];
        for i in 0..n {
            for k in 0..b {
                if let Some(j) = (i + k).checked_sub(b) {
                    rows[i * b + k] = fs.map(|f| entry(f, i, j));
                }
                cols[i * b + k] = fs.map(|f| entry(f, i + k + 1, i));
            }
            d_inv[i] = fs.map(|f| f.d_inv.get(i).copied().unwrap_or(1.0));
        }
        Some(QuadLdl {
            n: fs.map(|f| f.n),
            b,
            rows,
            cols,
            d_inv,
        })
    }

    /// Solves the four systems in place, each right-hand side on its lane. `scratch` holds
    /// the padded lane buffer between calls.
    pub fn solve4(&self, xs: [&mut [f64]; 4], scratch: &mut Vec<[f64; 4]>) {
        let (b, n) = (self.b, self.n.iter().copied().max().unwrap_or(0));
        scratch.resize(n + 2 * b, [0.0; 4]);
        // zeros in the padding and past the end of each shorter system (everything else is
        // written below)
        scratch[..b].fill([0.0; 4]);
        scratch[b + n..].fill([0.0; 4]);
        for (l, x) in xs.iter().enumerate() {
            let m = x.len().min(n);
            for (o, &v) in scratch[b..b + m].iter_mut().zip(x.iter()) {
                o[l] = v;
            }
            for o in &mut scratch[b + m..b + n] {
                o[l] = 0.0;
            }
        }
        quad_dispatch(self, scratch);
        for (l, x) in xs.into_iter().enumerate() {
            for (o, v) in scratch[b..b + n].iter().zip(x.iter_mut()) {
                *v = o[l];
            }
        }
    }
}

/// The four-lane kernels for each half-bandwidth, compiled for AVX2 too and picked at run time.
#[multiversion::multiversion(targets("x86_64+avx2+fma", "x86_64+sse4.1"))]
fn quad_dispatch(f: &QuadLdl, xp: &mut [[f64; 4]]) {
    match f.b {
        1 => quad_kernel::<1>(f, xp),
        2 => quad_kernel::<2>(f, xp),
        3 => quad_kernel::<3>(f, xp),
        4 => quad_kernel::<4>(f, xp),
        5 => quad_kernel::<5>(f, xp),
        6 => quad_kernel::<6>(f, xp),
        7 => quad_kernel::<7>(f, xp),
        _ => quad_kernel::<8>(f, xp),
    }
}

/// Forward substitution L z = r (farthest term first, so only the last waits on row i − 1),
/// then D Lᵀ x = z (nearest term last), on the buffer with B padding entries at each end.
#[inline(always)]
fn quad_kernel<const B: usize>(f: &QuadLdl, xp: &mut [[f64; 4]]) {
    let n = f.n.iter().copied().max().unwrap_or(0);
    for i in 0..n {
        let Ok(row) = <&[[f64; 4]; B]>::try_from(&f.rows[i * B..i * B + B]) else {
            return;
        };
        let (head, tail) = xp[i..i + B + 1].split_at_mut(B);
        let Ok(win) = <&[[f64; 4]; B]>::try_from(&*head) else {
            return;
        };
        let mut s = tail[0];
        for k in 0..B {
            for l in 0..4 {
                s[l] -= row[k][l] * win[k][l];
            }
        }
        tail[0] = s;
    }
    for j in (0..n).rev() {
        let Ok(col) = <&[[f64; 4]; B]>::try_from(&f.cols[j * B..j * B + B]) else {
            return;
        };
        let (head, tail) = xp[B + j..B + j + B + 1].split_at_mut(1);
        let Ok(win) = <&[[f64; 4]; B]>::try_from(&*tail) else {
            return;
        };
        let d = f.d_inv[j];
        let mut s = head[0];
        for l in 0..4 {
            s[l] *= d[l];
        }
        for k in (0..B).rev() {
            for l in 0..4 {
                s[l] -= col[k][l] * win[k][l];
            }
        }
        head[0] = s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Complex, DMatrix, DVector};

    fn random_band(n: usize, b: usize, seed: u64) -> (BandedSym<f64>, DMatrix<f64>) {
        let mut s = seed;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
        };
        let mut a = BandedSym::zeros(n, b);
        let mut dense = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in i..(i + b + 1).min(n) {
                let v = if i == j {
                    4.0 * b as f64 + rnd()
                } else {
                    rnd()
                };
                a.add(i, j, v);
                dense[(i, j)] = v;
                dense[(j, i)] = v;
            }
        }
        (a, dense)
    }

    #[test]
    fn solve_matches_dense() {
        let (a, dense) = random_band(40, 5, 7);
        let rhs: Vec<f64> = (0..40).map(|i| (i as f64).sin()).collect();
        let mut x = rhs.clone();
        a.factor().unwrap().solve(&mut x);
        let exact = dense.clone().lu().solve(&DVector::from_vec(rhs)).unwrap();
        for i in 0..40 {
            assert!((x[i] - exact[i]).abs() < 1e-12);
        }
        // mul agrees with dense
        let mut y = vec![0.0; 40];
        a.mul(&x, &mut y);
        let yd = &dense * DVector::from_vec(x);
        for i in 0..40 {
            assert!((y[i] - yd[i]).abs() < 1e-10);
        }
    }

    #[test]
    fn complex_symmetric_solve() {
        let (a, dense) = random_band(30, 4, 3);
        let mut c = BandedSym::<Complex<f64>>::zeros(30, 4);
        for i in 0..30 {
            for j in i..(i + 5).min(30) {
                c.add(i, j, Complex::new(a.get(i, j), 0.1 * (i + j) as f64));
            }
        }
        let mut x: Vec<Complex<f64>> = (0..30).map(|i| Complex::new(1.0, i as f64)).collect();
        let rhs = x.clone();
        c.factor().unwrap().solve(&mut x);
        let mut y = vec![Complex::new(0.0, 0.0); 30];
        c.mul(&x, &mut y);
        for i in 0..30 {
            assert!((y[i] - rhs[i]).norm() < 1e-10);
        }
        let _ = dense;
    }

    #[test]
    fn quad_solve_matches_the_scalar_solve() {
        for (n1, b1, n2, b2) in [(37, 5, 23, 4), (20, 3, 20, 3), (11, 1, 30, 6)] {
            let (a, _) = random_band(n1, b1, 11);
            let (c, _) = random_band(n2, b2, 5);
            let (fa, fc) = (a.factor().unwrap(), c.factor().unwrap());
            let v = |n: usize, k: f64| (0..n).map(|i| (k * i as f64).sin()).collect::<Vec<f64>>();
            let quad = QuadLdl::new4([&fa, &fa, &fc, &fc]).unwrap();
            let (e, _) = random_band(n2 + 3, b1.min(b2), 9);
            let fe = e.factor().unwrap();
            let four = QuadLdl::new4([&fc, &fa, &fe, &fa]).unwrap();
            let (mut r0, mut r1, mut r2, mut r3) =
                (v(n2, 0.2), v(n1, 0.4), v(n2 + 3, 0.6), v(n1, 0.8));
            four.solve4([&mut r0, &mut r1, &mut r2, &mut r3], &mut Vec::new());
            for (got, n, k, f) in [
                (&r0, n2, 0.2, &fc),
                (&r1, n1, 0.4, &fa),
                (&r2, n2 + 3, 0.6, &fe),
                (&r3, n1, 0.8, &fa),
            ] {
                let mut want = v(n, k);
                f.solve(&mut want);
                for (g, w) in got.iter().zip(&want) {
                    assert!((g - w).abs() < 1e-12 * (1.0 + w.abs()), "four: {g} vs {w}");
                }
            }
            let (mut x, mut y, mut p, mut q) = (v(n1, 0.3), v(n1, 1.1), v(n2, 0.7), v(n2, 2.3));
            let mut scratch = Vec::new();
            quad.solve4([&mut x, &mut y, &mut p, &mut q], &mut scratch);
            for (got, n, k, f) in [
                (&x, n1, 0.3, &fa),
                (&y, n1, 1.1, &fa),
                (&p, n2, 0.7, &fc),
                (&q, n2, 2.3, &fc),
            ] {
                let mut want = v(n, k);
                f.solve(&mut want);
                for (g, w) in got.iter().zip(&want) {
                    assert!((g - w).abs() < 1e-12 * (1.0 + w.abs()), "{g} vs {w}");
                }
            }
        }
    }
}
