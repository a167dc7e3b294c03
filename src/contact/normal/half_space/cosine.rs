//! The column pass of fields mirrored in x as cosine transforms: a field whose rows are
//! mirrored about the grid's middle, placed on the padded circle so that it is symmetric about
//! −½ (x(m) = x(−1 − m)), has the transform X(k) = 2 e^{iπk/M} C(k), C its DCT-II of length
//! N = M/2; the kernel's transform is real and even, so the convolution's column pass is a
//! DCT-II, a product, and a DCT-III of half the length. Both are one complex FFT of length N
//! with O(N) twiddles (Makhoul, IEEE Trans. ASSP 28, 1980), valid for complex data by
//! linearity; the twiddles of both and the kernel's product fold into one 2 × 2 product per
//! pair of frequencies k, N − k ([`PairKernel`]).

use std::sync::Arc;

use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

/// Cosine transforms of length `n` along the columns of a transposed spectrum (`[c * n + k]`).
pub(crate) struct CosineColumns {
    /// Transform length N (half the padded length M).
    pub(crate) n: usize,
    fwd: Arc<dyn Fft<f64>>,
    inv: Arc<dyn Fft<f64>>,
    /// For each signal position m, the FFT input position that holds it (Makhoul's
    /// reordering: even positions first, then the odd ones backwards).
    slot: Vec<usize>,
}

/// A real even kernel's product in the cosine pass, per column c and frequency pair
/// (k, N − k), k ≤ N/2: with a = V(k), b = V(N − k) the FFTs of the reordered signal and
/// K₁ = K(k), K₂ = K(N − k) the kernel's full transform, the DCT-II's twiddles, the product
/// and the DCT-III's twiddles are V'(k) = P a + Q z b, V'(N − k) = Q z̄ a + P b, P = K₁ + K₂,
/// Q = K₁ − K₂, z = e^{iπk/N} (k = 0 and N/2 pair with themselves: V' = P a).
pub(crate) struct PairKernel {
    /// Pairs per column, ⌊N/2⌋ + 1.
    pairs: usize,
    /// (P, Q) per column and pair, `[c * pairs + k]`.
    pq: Vec<[f64; 2]>,
    /// z = e^{iπk/N} per pair.
    z: Vec<Complex64>,
}

impl PairKernel {
    /// The pair products of a kernel whose (real) transform along the columns (length 2N)
    /// is `spectrum[c * 2N + k]`, scaled by `scale`.
    pub(crate) fn new(n: usize, spectrum: &[f64], scale: f64) -> Self {
        let pairs = n / 2 + 1;
        let pq = spectrum
            .chunks_exact(2 * n)
            .flat_map(|col| {
                (0..pairs).map(move |k| {
                    let (k1, k2) = (col[k], col[(n - k) % n]);
                    [scale * (k1 + k2), scale * (k1 - k2)]
                })
            })
            .collect();
        let z = (0..pairs)
            .map(|k| Complex64::from_polar(1.0, std::f64::consts::PI * k as f64 / n as f64))
            .collect();
        Self { pairs, pq, z }
    }

    /// Applies the products to the columns of `data` (`[c * n + k]`, after
    /// [`CosineColumns::forward`]).
    pub(crate) fn apply(&self, n: usize, data: &mut [Complex64]) {
        let half = n.div_ceil(2);
        let z = &self.z[1..half];
        for (col, pq) in data
            .chunks_exact_mut(n)
            .zip(self.pq.chunks_exact(self.pairs))
        {
            // col[1..half] pairs with col[half..] backwards; for even N, col[N/2] with itself
            let (lo, hi) = col.split_at_mut(half);
            let hi = if n % 2 == 0 {
                let (mid, rest) = hi.split_at_mut(1);
                mid[0] *= pq[n / 2][0];
                rest
            } else {
                hi
            };
            lo[0] *= pq[0][0];
            let pairs = lo[1..].iter_mut().zip(hi.iter_mut().rev());
            for (((a, b), &[p, q]), z) in pairs.zip(&pq[1..half]).zip(z) {
                let (zb, za) = (z * *b, z.conj() * *a);
                *a = Complex64::new(p * a.re + q * zb.re, p * a.im + q * zb.im);
                *b = Complex64::new(q * za.re + p * b.re, q * za.im + p * b.im);
            }
        }
    }
}

impl CosineColumns {
    /// The transforms of length `n`, planned with `planner`.
    pub(crate) fn new(n: usize, planner: &mut FftPlanner<f64>) -> Self {
        let slot = (0..n)
            .map(|m| if m % 2 == 0 { m / 2 } else { n - 1 - m / 2 })
            .collect();
        Self {
            n,
            fwd: planner.plan_fft_forward(n),
            inv: planner.plan_fft_inverse(n),
            slot,
        }
    }

    /// Scratch length the transforms need.
    pub(crate) fn scratch_len(&self) -> usize {
        self.fwd
            .get_inplace_scratch_len()
            .max(self.inv.get_inplace_scratch_len())
    }

    /// The FFTs V of the reordered signals along each column of `data` (`[c * n + k]`), the
    /// signal x(m) of column c being `rows[m][c]` for the rows given, zero beyond (the
    /// DCT-II's first half: its twiddles are in [`PairKernel`]).
    pub(crate) fn forward<'a>(
        &self,
        rows: impl Iterator<Item = &'a [Complex64]>,
        data: &mut [Complex64],
        scratch: &mut [Complex64],
    ) {
        let n = self.n;
        data.fill(Complex64::new(0.0, 0.0));
        for (row, &j) in rows.zip(&self.slot) {
            for (c, v) in row.iter().enumerate() {
                data[c * n + j] = *v;
            }
        }
        self.fwd.process_with_scratch(data, scratch);
    }

    /// The inverse FFTs along each column of `data` (overwritten), the result's position m
    /// into `rows[m][c]` for the rows given (the DCT-III's second half).
    pub(crate) fn inverse<'a>(
        &self,
        data: &mut [Complex64],
        scratch: &mut [Complex64],
        rows: impl Iterator<Item = &'a mut [Complex64]>,
    ) {
        let n = self.n;
        self.inv.process_with_scratch(data, scratch);
        for (row, &j) in rows.zip(&self.slot) {
            for (c, v) in row.iter_mut().enumerate() {
                *v = data[c * n + j];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dct2(x: &[Complex64]) -> Vec<Complex64> {
        let n = x.len();
        (0..n)
            .map(|k| {
                x.iter()
                    .enumerate()
                    .map(|(m, v)| {
                        v * (std::f64::consts::PI * (k * (2 * m + 1)) as f64 / (2 * n) as f64).cos()
                    })
                    .sum()
            })
            .collect()
    }

    fn dct3(d: &[Complex64]) -> Vec<Complex64> {
        let n = d.len();
        (0..n)
            .map(|m| {
                d[0] + (1..n)
                    .map(|k| {
                        2.0 * d[k]
                            * (std::f64::consts::PI * (k * (2 * m + 1)) as f64 / (2 * n) as f64)
                                .cos()
                    })
                    .sum::<Complex64>()
            })
            .collect()
    }

    #[test]
    fn the_pass_is_dct_ii_product_dct_iii() {
        let mut planner = FftPlanner::new();
        for n in [1, 2, 5, 8, 15, 30] {
            let t = CosineColumns::new(n, &mut planner);
            let cols = 3;
            let x: Vec<Complex64> = (0..cols * n)
                .map(|i| Complex64::new(((i * 37) % 11) as f64 - 5.0, ((i * 13) % 7) as f64))
                .collect();
            // a real even kernel transform of length 2N per column: K(j) = K(2N − j)
            let kern: Vec<f64> = (0..cols * 2 * n)
                .map(|i| {
                    let (c, j) = (i / (2 * n), i % (2 * n));
                    let j = j.min(2 * n - j);
                    1.0 + ((c * 5 + j * 3) % 7) as f64
                })
                .collect();
            let mut data = vec![Complex64::new(0.0, 0.0); cols * n];
            let mut scratch = vec![Complex64::new(0.0, 0.0); t.scratch_len()];
            // the signal's rows: row m holds x(m) of every column
            let rows: Vec<Vec<Complex64>> = (0..n)
                .map(|m| (0..cols).map(|c| x[c * n + m]).collect())
                .collect();
            t.forward(rows.iter().map(|r| &r[..]), &mut data, &mut scratch);
            PairKernel::new(n, &kern, 1.0).apply(n, &mut data);
            let mut out = vec![vec![Complex64::new(0.0, 0.0); cols]; n];
            t.inverse(&mut data, &mut scratch, out.iter_mut().map(|r| &mut r[..]));
            for c in 0..cols {
                let d: Vec<Complex64> = dct2(&x[c * n..(c + 1) * n])
                    .iter()
                    .enumerate()
                    .map(|(k, v)| 2.0 * v * kern[c * 2 * n + k])
                    .collect();
                let want = dct3(&d);
                for m in 0..n {
                    let err = (out[m][c] - want[m]).norm();
                    assert!(
                        err < 1e-12 * want[m].norm().max(1.0) * n as f64,
                        "n {n} m {m}"
                    );
                }
            }
            // with the unit kernel, the pass is 2N times the identity
            let unit = vec![1.0; cols * 2 * n];
            t.forward(rows.iter().map(|r| &r[..]), &mut data, &mut scratch);
            PairKernel::new(n, &unit, 1.0 / (2 * n) as f64).apply(n, &mut data);
            t.inverse(&mut data, &mut scratch, out.iter_mut().map(|r| &mut r[..]));
            for c in 0..cols {
                for m in 0..n {
                    assert!((out[m][c] - x[c * n + m]).norm() < 1e-12, "n {n} m {m}");
                }
            }
        }
    }
}
