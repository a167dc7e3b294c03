//! Symmetric banded matrices and their LDLᵀ factorisation (no pivoting), over real or complex
//! scalars: what the beam track needs (stiffness, mass and damping of a rail on supports are
//! banded when the degrees of freedom are numbered along the rail).

mod diagonals;
mod ldl;
mod quad;

pub use diagonals::{Diagonals, PairDiagonals};
pub use ldl::BandedLdl;
pub use quad::{QuadLdl, QUAD_MAX_BAND};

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

    #[test]
    fn fused_products_match_the_dense_ones() {
        let (a, da) = random_band(41, 5, 3);
        let (c, dc) = random_band(41, 5, 8);
        let pair = PairDiagonals::new(&a, &c);
        let v = |k: f64| (0..41).map(|i| (k * i as f64).cos()).collect::<Vec<f64>>();
        let (x1, x2, p1, p2) = (v(0.3), v(0.7), v(1.3), v(2.1));
        let dense = |x: &[f64], y: &[f64]| {
            &da * DVector::from_column_slice(x) + &dc * DVector::from_column_slice(y)
        };
        let (mut y, mut q, mut single) = (vec![0.0; 41], vec![0.0; 41], vec![0.0; 41]);
        pair.mul2([&x1, &x2], &mut y, [&p1, &p2], &mut q);
        pair.mul([&x1, &x2], &mut single);
        let (wy, wq) = (dense(&x1, &x2), dense(&p1, &p2));
        for i in 0..41 {
            assert!((y[i] - wy[i]).abs() < 1e-13 && (q[i] - wq[i]).abs() < 1e-13);
            assert_eq!(single[i], y[i], "row {i}");
        }
    }
}
