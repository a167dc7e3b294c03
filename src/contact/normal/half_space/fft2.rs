//! Two-dimensional real FFTs on a grid padded for linear (not circular) convolution: the
//! plumbing shared by the surface displacements ([`super::influence`]) and the subsurface
//! stresses ([`crate::contact::subsurface`]).

use std::sync::Arc;

use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

use super::cosine::CosineColumns;
#[cfg(doc)]
use super::cosine::PairKernel;

/// The smallest n' ≥ n whose prime factors are 2, 3 and 5 (fast FFT sizes).
pub(crate) fn smooth_size(n: usize) -> usize {
    let mut m = n.max(1);
    loop {
        let mut k = m;
        for p in [2, 3, 5] {
            while k % p == 0 {
                k /= p;
            }
        }
        if k == 1 {
            return m;
        }
        m += 1;
    }
}

/// The smallest even n' ≥ n whose prime factors are 2, 3 and 5.
fn smooth_even(n: usize) -> usize {
    let mut m = smooth_size(n);
    while m % 2 == 1 {
        m = smooth_size(m + 1);
    }
    m
}

/// Real-to-complex transforms along the rows (length `my`), complex ones along the columns
/// (length `mx`), of an `nx × ny` grid padded to `mx × my ≥ 2nx × 2ny`. Spectra are kept in
/// transposed layout `[jy * mx + jx]`, `cy = my/2 + 1` by `mx`.
pub(crate) struct Fft2 {
    /// Grid elements in x and y.
    pub(crate) nx: usize,
    pub(crate) ny: usize,
    /// Padded sizes (my even).
    pub(crate) mx: usize,
    pub(crate) my: usize,
    /// Complex row length my/2 + 1.
    pub(crate) cy: usize,
    r2c: Arc<dyn realfft::RealToComplex<f64>>,
    c2r: Arc<dyn realfft::ComplexToReal<f64>>,
    col: Arc<dyn Fft<f64>>,
    col_inv: Arc<dyn Fft<f64>>,
    /// For fields mirrored in x: the column pass as cosine transforms of length mx / 2.
    cosine: Option<CosineColumns>,
    row: Vec<f64>,
    spec: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl Fft2 {
    /// The transforms of an `nx × ny` grid.
    pub(crate) fn new(nx: usize, ny: usize) -> Self {
        Self::with_sizes(nx, ny, smooth_size(2 * nx), false)
    }

    /// The transforms of fields mirrored in x on an `nx × ny` grid (`nx` even), given by
    /// their first `nx / 2` rows: padded to mx = 2 N, N ≥ nx (5-smooth), the column pass as
    /// cosine transforms of length N ([`Self::forward_mirrored`], [`Self::inverse_mirrored`];
    /// spectra `cy × N`: each column's FFT of its reordered signal, see [`CosineColumns`]).
    pub(crate) fn mirrored(nx: usize, ny: usize) -> Self {
        debug_assert!(nx % 2 == 0);
        Self::with_sizes(nx, ny, 2 * smooth_size(nx), true)
    }

    fn with_sizes(nx: usize, ny: usize, mx: usize, mirrored: bool) -> Self {
        let my = smooth_even(2 * ny);
        let cy = my / 2 + 1;
        // planners cache their plans: one per thread, kept across solves
        thread_local! {
            static PLANNERS: std::cell::RefCell<(realfft::RealFftPlanner<f64>, FftPlanner<f64>)> =
                std::cell::RefCell::new((realfft::RealFftPlanner::new(), FftPlanner::new()));
        }
        let (r2c, c2r, col, col_inv, cosine) = PLANNERS.with(|p| {
            let mut p = p.borrow_mut();
            let (rp, cp) = &mut *p;
            (
                rp.plan_fft_forward(my),
                rp.plan_fft_inverse(my),
                cp.plan_fft_forward(mx),
                cp.plan_fft_inverse(mx),
                mirrored.then(|| CosineColumns::new(mx / 2, cp)),
            )
        });
        let scratch_len = [
            r2c.get_scratch_len(),
            c2r.get_scratch_len(),
            col.get_inplace_scratch_len(),
            col_inv.get_inplace_scratch_len(),
            cosine.as_ref().map_or(0, CosineColumns::scratch_len),
        ]
        .into_iter()
        .max()
        .unwrap_or(0);
        let zero = Complex64::new(0.0, 0.0);
        Self {
            nx,
            ny,
            mx,
            my,
            cy,
            r2c,
            c2r,
            col,
            col_inv,
            cosine,
            row: vec![0.0; my],
            spec: vec![zero; mx * cy],
            scratch: vec![zero; scratch_len],
        }
    }

    /// Length of a spectrum (`cy × mx`; of a mirrored field's, `cy × mx / 2`).
    pub(crate) fn spectrum_len(&self) -> usize {
        self.cosine.as_ref().map_or(self.mx, |c| c.n) * self.cy
    }

    /// Length of a padded field's spectrum (`cy × mx`), mirrored or not.
    pub(crate) fn full_spectrum_len(&self) -> usize {
        self.mx * self.cy
    }

    /// The 2-D transform of the first `rows` rows of `field` (row-major, rows `width` long,
    /// zero beyond) into `out` (transposed layout).
    pub(crate) fn forward(
        &mut self,
        field: &[f64],
        rows: usize,
        width: usize,
        out: &mut [Complex64],
    ) {
        self.row_transforms(field, rows, width);
        self.columns_forward(rows, out);
    }

    /// The transform of a padded `mx × my` kernel wrapped circularly, even (`sign` 1) or odd
    /// (−1) in x (row `mx − i` is `sign` times row `i`), zero beyond the offsets ±(nx − 1):
    /// the mirrored rows' transforms are copies (the same bits: negation is exact).
    pub(crate) fn forward_padded_with_x_parity(
        &mut self,
        field: &[f64],
        sign: f64,
        out: &mut [Complex64],
    ) {
        let (nx, mx, my, cy) = (self.nx, self.mx, self.my, self.cy);
        self.row_transforms(field, nx, my);
        self.spec[nx * cy..mx * cy].fill(Complex64::new(0.0, 0.0));
        for i in 1..nx {
            let dst = (mx - i) * cy;
            self.spec.copy_within(i * cy..(i + 1) * cy, dst);
            if sign < 0.0 {
                self.spec[dst..dst + cy].iter_mut().for_each(|z| *z = -*z);
            }
        }
        self.columns_forward(mx, out);
    }

    /// The 2-D transform of a field mirrored in x, given by its first `nx / 2` rows (row-major,
    /// `ny` wide; row `ix ≥ nx / 2` equals row `nx − 1 − ix`, `nx` even), into `out`
    /// (`cy × N`, transposed): its rows placed on the padded circle symmetric about −½ (row
    /// `nx/2 − 1 − m` at m), the column pass the first half of a DCT-II (see
    /// [`CosineColumns`]; a [`PairKernel`]'s product completes it). Needs [`Self::mirrored`].
    pub(crate) fn forward_mirrored(&mut self, half: &[f64], out: &mut [Complex64]) {
        let (nx, ny, cy) = (self.nx, self.ny, self.cy);
        self.row_transforms(half, nx / 2, ny);
        let Some(cosine) = &self.cosine else {
            unreachable!("forward_mirrored needs Fft2::mirrored")
        };
        // x(m) is row nx/2 − 1 − m
        let rows = self.spec[..nx / 2 * cy].chunks_exact(cy).rev();
        cosine.forward(rows, out, &mut self.scratch);
    }

    /// The inverse of [`Self::forward_mirrored`] after a [`PairKernel`]'s product: the field's
    /// first `nx / 2` rows into `out`, unnormalised (times `mx my`, as [`Self::inverse`]).
    /// `spec` is overwritten.
    pub(crate) fn inverse_mirrored(&mut self, spec: &mut [Complex64], out: &mut [f64]) {
        let (cy, h) = (self.cy, self.nx / 2);
        let Some(cosine) = &self.cosine else {
            unreachable!("inverse_mirrored needs Fft2::mirrored")
        };
        let rows = self.spec[..h * cy].chunks_exact_mut(cy).rev();
        cosine.inverse(spec, &mut self.scratch, rows);
        self.rows_inverse(out, h);
    }

    /// The real transforms of the first `rows` rows of `field` (rows `width` long, zero-padded
    /// to `my`) into the row spectra.
    fn row_transforms(&mut self, field: &[f64], rows: usize, width: usize) {
        let (my, cy) = (self.my, self.cy);
        for ix in 0..rows {
            self.row[..width].copy_from_slice(&field[ix * width..(ix + 1) * width]);
            self.row[width..my].fill(0.0);
            // lengths are the plan's: cannot fail
            let _ = self.r2c.process_with_scratch(
                &mut self.row,
                &mut self.spec[ix * cy..(ix + 1) * cy],
                &mut self.scratch,
            );
        }
    }

    /// The first `rows` row spectra transposed into `out` and transformed along x (the rows
    /// beyond are zero: transposed as zeros without reading them).
    fn columns_forward(&mut self, rows: usize, out: &mut [Complex64]) {
        transpose_rows(&self.spec, out, rows, self.mx, self.cy);
        self.col.process_with_scratch(out, &mut self.scratch);
    }

    /// The inverse transform of `spec` (transposed layout; overwritten) on the grid's
    /// `nx × ny` elements into `out` (row-major), unnormalised (times `mx my`).
    pub(crate) fn inverse(&mut self, spec: &mut [Complex64], out: &mut [f64]) {
        self.inverse_rows(spec, out, self.nx);
    }

    /// [`Self::inverse`] on the grid's first `rows` rows only.
    pub(crate) fn inverse_rows(&mut self, spec: &mut [Complex64], out: &mut [f64], rows: usize) {
        let (mx, cy) = (self.mx, self.cy);
        self.col_inv.process_with_scratch(spec, &mut self.scratch);
        // only the wanted rows are transformed back
        transpose_cols(spec, &mut self.spec, cy, mx, rows);
        self.rows_inverse(out, rows);
    }

    /// The inverse real transforms of the first `rows` row spectra into `out` (row-major, `ny`
    /// wide).
    fn rows_inverse(&mut self, out: &mut [f64], rows: usize) {
        let (ny, cy) = (self.ny, self.cy);
        for ix in 0..rows {
            let row = &mut self.spec[ix * cy..(ix + 1) * cy];
            // a real signal's transform: the first and the last (Nyquist) terms are real
            row[0].im = 0.0;
            row[cy - 1].im = 0.0;
            let _ = self
                .c2r
                .process_with_scratch(row, &mut self.row, &mut self.scratch);
            out[ix * ny..(ix + 1) * ny].copy_from_slice(&self.row[..ny]);
        }
    }

    /// The padded position of the offset `(ox, oy)` (each within ±(n − 1)) in a circularly
    /// wrapped `mx × my` kernel field.
    pub(crate) fn wrapped(&self, ox: isize, oy: isize) -> usize {
        let jx = ox.rem_euclid(self.mx as isize) as usize;
        let jy = oy.rem_euclid(self.my as isize) as usize;
        jx * self.my + jy
    }
}

/// `dst[c * rows + r] = src[r * cols + c]` for the first `used` of `rows` rows of `src`, zero
/// for the rest.
fn transpose_rows(src: &[Complex64], dst: &mut [Complex64], used: usize, rows: usize, cols: usize) {
    const B: usize = 16;
    for r0 in (0..used).step_by(B) {
        for c0 in (0..cols).step_by(B) {
            for r in r0..(r0 + B).min(used) {
                for c in c0..(c0 + B).min(cols) {
                    dst[c * rows + r] = src[r * cols + c];
                }
            }
        }
    }
    let zero = Complex64::new(0.0, 0.0);
    for c in 0..cols {
        dst[c * rows + used..(c + 1) * rows].fill(zero);
    }
}

/// `dst[c * rows + r] = src[r * cols + c]` for the first `used` of the `cols` columns of `src`
/// (`rows × cols`), i.e. the first `used` rows of `dst`.
fn transpose_cols(src: &[Complex64], dst: &mut [Complex64], rows: usize, cols: usize, used: usize) {
    const B: usize = 16;
    for r0 in (0..rows).step_by(B) {
        for c0 in (0..used).step_by(B) {
            for r in r0..(r0 + B).min(rows) {
                for c in c0..(c0 + B).min(used) {
                    dst[c * rows + r] = src[r * cols + c];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partial_transposes_are_transposes() {
        let (rows, cols) = (5, 7);
        let src: Vec<Complex64> = (0..rows * cols)
            .map(|i| Complex64::new(i as f64, -(i as f64)))
            .collect();
        let mut a = vec![Complex64::new(9.0, 9.0); rows * cols];
        transpose_rows(&src, &mut a, 3, rows, cols);
        for r in 0..rows {
            for c in 0..cols {
                let want = if r < 3 {
                    src[r * cols + c]
                } else {
                    Complex64::new(0.0, 0.0)
                };
                assert_eq!(a[c * rows + r], want);
            }
        }
        let mut b = vec![Complex64::new(9.0, 9.0); rows * cols];
        transpose_cols(&src, &mut b, rows, cols, 4);
        for r in 0..rows {
            for c in 0..4 {
                assert_eq!(b[c * rows + r], src[r * cols + c]);
            }
        }
    }

    #[test]
    fn smooth_sizes() {
        assert_eq!(smooth_size(14), 15);
        assert_eq!(smooth_size(64), 64);
        assert_eq!(smooth_size(97), 100);
        assert_eq!(smooth_even(14), 16);
    }
}
