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

thread_local! {
    /// Planners cache their plans: one per thread, kept across solves.
    static PLANNERS: std::cell::RefCell<(realfft::RealFftPlanner<f64>, FftPlanner<f64>)> =
        std::cell::RefCell::new((realfft::RealFftPlanner::new(), FftPlanner::new()));
}

/// The forward real transform of length `n`, from this thread's planner.
pub(crate) fn real_forward_plan(n: usize) -> Arc<dyn realfft::RealToComplex<f64>> {
    PLANNERS.with(|p| p.borrow_mut().0.plan_fft_forward(n))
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

    /// The transform of a padded `mx × my` kernel wrapped circularly with parities
    /// `(sx, sy)` in x and y (row `mx − i` is `sx` times row `i`, each row `sy`-symmetric,
    /// zero beyond the offsets ±(nx − 1)), given by its rows 0 … nx − 1 (`field`, rows `my`
    /// long): real where sx sy = 1, imaginary otherwise, so
    /// `out[jy * mx + jx]` (transposed) receives its real, respectively imaginary, part. The
    /// rows' transforms are real or imaginary too: two columns share one complex FFT along x
    /// (a + i b, split by the Hermitian symmetry of each). `work` holds `cy × mx` values.
    pub(crate) fn forward_kernel(
        &mut self,
        field: &[f64],
        (sx, sy): (f64, f64),
        out: &mut [f64],
        work: &mut [Complex64],
    ) {
        let (nx, mx, my, cy) = (self.nx, self.mx, self.my, self.cy);
        self.row_transforms(field, nx, my);
        let pairs = cy.div_ceil(2);
        let work = &mut work[..pairs * mx];
        // the offsets beyond ±(nx − 1) are zero (the rest is written below)
        for col in work.chunks_exact_mut(mx) {
            col[nx..mx + 1 - nx].fill(Complex64::new(0.0, 0.0));
        }
        // the rows' real (even in y) or imaginary (odd) parts, two columns to a complex value
        let part = |z: Complex64| if sy > 0.0 { z.re } else { z.im };
        for j in 0..nx {
            let row = &self.spec[j * cy..(j + 1) * cy];
            for (p, two) in row.chunks(2).enumerate() {
                let v = Complex64::new(part(two[0]), two.get(1).map_or(0.0, |z| part(*z)));
                work[p * mx + j] = v;
                if j > 0 {
                    work[p * mx + mx - j] = v * sx;
                }
            }
        }
        self.col.process_with_scratch(work, &mut self.scratch);
        match (sy > 0.0, sx * sy > 0.0) {
            (true, true) => unpack_pairs::<0>(work, mx, cy, out),
            (true, false) => unpack_pairs::<1>(work, mx, cy, out),
            (false, true) => unpack_pairs::<2>(work, mx, cy, out),
            (false, false) => unpack_pairs::<3>(work, mx, cy, out),
        }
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
            let spec = &mut self.spec[ix * cy..(ix + 1) * cy];
            real_inverse(&*self.c2r, spec, &mut self.row, &mut self.scratch);
            out[ix * ny..(ix + 1) * ny].copy_from_slice(&self.row[..ny]);
        }
    }

    /// The real transform of one padded row (`row`, `my` long; used as scratch) into `out`
    /// (`cy` long).
    pub(crate) fn row_forward(&mut self, row: &mut [f64], out: &mut [Complex64]) {
        // lengths are the plan's: cannot fail
        let _ = self.r2c.process_with_scratch(row, out, &mut self.scratch);
    }

    /// The inverse real transform of one row spectrum (`spec`, `cy` long; overwritten) into
    /// `row` (`my` long), unnormalised (times `my`).
    pub(crate) fn row_inverse(&mut self, spec: &mut [Complex64], row: &mut [f64]) {
        real_inverse(&*self.c2r, spec, row, &mut self.scratch);
    }

    /// The complex transforms along x (forward, or inverse unnormalised) of the columns in
    /// `cols` (a whole number of `mx`-long columns), in place.
    pub(crate) fn columns(&mut self, cols: &mut [Complex64], inverse: bool) {
        let plan = if inverse { &self.col_inv } else { &self.col };
        plan.process_with_scratch(cols, &mut self.scratch);
    }
}

/// The inverse real transform `c2r` of one row spectrum `spec` (overwritten) into `row`.
fn real_inverse(
    c2r: &dyn realfft::ComplexToReal<f64>,
    spec: &mut [Complex64],
    row: &mut [f64],
    scratch: &mut [Complex64],
) {
    // a real signal's transform: the first and the last (Nyquist) terms are real
    let cy = spec.len();
    spec[0].im = 0.0;
    spec[cy - 1].im = 0.0;
    // lengths are the plan's: cannot fail
    let _ = c2r.process_with_scratch(spec, row, scratch);
}

/// The two columns' transforms A = (Z + Z̄(−k))/2 and B = (Z − Z̄(−k))/(2i) of each packed
/// column of `work` (`mx` long) into `out[c * mx + k]`, `cy` columns; `PART` picks what is
/// kept of t = A or B: 0 Re t, 1 Im t (rows even in y), 2 Re(i t) = −Im t, 3 Im(i t) = Re t
/// (rows odd in y: the kernel's transform is i t).
fn unpack_pairs<const PART: u8>(work: &[Complex64], mx: usize, cy: usize, out: &mut [f64]) {
    let take = |t: Complex64| match PART {
        0 | 3 => t.re,
        1 => t.im,
        _ => -t.im,
    };
    for (p, col) in work.chunks_exact(mx).enumerate() {
        let (c0, c1) = (2 * p, 2 * p + 1);
        let (a_out, rest) = out[c0 * mx..].split_at_mut(mx);
        let b_out = (c1 < cy).then(|| &mut rest[..mx]);
        match b_out {
            Some(b_out) => {
                for k in 0..mx {
                    let (z, zm) = (col[k], col[(mx - k) % mx].conj());
                    a_out[k] = take(0.5 * (z + zm));
                    b_out[k] = take(Complex64::new(0.5 * (z.im - zm.im), -0.5 * (z.re - zm.re)));
                }
            }
            None => {
                for k in 0..mx {
                    let (z, zm) = (col[k], col[(mx - k) % mx].conj());
                    a_out[k] = take(0.5 * (z + zm));
                }
            }
        }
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
    fn kernel_transforms_by_parity_are_the_full_transform() {
        // ny 4: 5 spectrum columns (the last one alone), ny 5: 6
        let cases = [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)];
        for ((sx, sy), (nx, ny)) in cases.into_iter().flat_map(|c| [(c, (5, 4)), (c, (4, 5))]) {
            let mut fft = Fft2::new(nx, ny);
            let (mx, my) = (fft.mx, fft.my);
            let mut field = vec![0.0; mx * my];
            for i in 0..nx {
                for j in 0..ny {
                    let v = 1.0 + ((i * 7 + j * 3) % 5) as f64;
                    // odd parities vanish on their axis
                    let v = if (i == 0 && sx < 0.0) || (j == 0 && sy < 0.0) {
                        0.0
                    } else {
                        v
                    };
                    let (ri, rj) = ((mx - i) % mx, (my - j) % my);
                    field[i * my + j] = v;
                    field[ri * my + j] = sx * v;
                    field[i * my + rj] = sy * v;
                    field[ri * my + rj] = sx * sy * v;
                }
            }
            let mut full = vec![Complex64::new(0.0, 0.0); fft.full_spectrum_len()];
            fft.forward(&field, mx, my, &mut full);
            let mut part = vec![0.0; fft.full_spectrum_len()];
            let mut work = full.clone();
            fft.forward_kernel(&field, (sx, sy), &mut part, &mut work);
            let peak = full.iter().map(|z| z.norm()).fold(0.0, f64::max);
            for (z, r) in full.iter().zip(&part) {
                let (want, other) = if sx * sy > 0.0 {
                    (z.re, z.im)
                } else {
                    (z.im, z.re)
                };
                assert!((want - r).abs() < 1e-12 * peak, "{sx} {sy}: {r} vs {want}");
                assert!(
                    other.abs() < 1e-12 * peak,
                    "{sx} {sy}: the other part {other}"
                );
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
