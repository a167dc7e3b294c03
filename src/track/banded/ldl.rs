//! The LDLᵀ factorisation of a symmetric banded matrix (no pivoting) and its solves.

use nalgebra::ComplexField;

/// The factors of [`BandedSym::factor`](super::BandedSym::factor): `A = L D Lᵀ`, L unit lower triangular stored by
/// columns in band layout.
#[derive(Clone, Debug, PartialEq)]
pub struct BandedLdl<T> {
    pub(super) n: usize,
    pub(super) b: usize,
    pub(super) l: Vec<T>,
    /// L by rows, aligned: row i holds l_{i, i−b} … l_{i, i−1} (zeros where i − b + k < 0).
    pub(super) l_rows: Vec<T>,
    pub(super) d_inv: Vec<T>,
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
