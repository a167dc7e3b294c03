//! Love's influence coefficients of a uniformly loaded rectangle on the half-space, and their
//! convolution with a pressure field by FFT.

use std::sync::Arc;

use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

/// Displacement of both surfaces at (x, y) under a unit pressure on the rectangle of half sizes
/// a × b centred at the origin, times π E* [m/Pa · Pa] (Love).
pub fn love_influence(x: f64, y: f64, a: f64, b: f64) -> f64 {
    love_h(x + a, y + b) - love_h(x + a, y - b) - love_h(x - a, y + b) + love_h(x - a, y - b)
}

/// Love's corner function `h(X, Y) = X asinh(Y/|X|) + Y asinh(X/|Y|)` (odd in each argument).
fn love_h(x: f64, y: f64) -> f64 {
    let t1 = if x == 0.0 {
        0.0
    } else {
        x * (y / x.abs()).asinh()
    };
    let t2 = if y == 0.0 {
        0.0
    } else {
        y * (x / y.abs()).asinh()
    };
    t1 + t2
}

/// The smallest n' ≥ n whose prime factors are 2, 3 and 5 (fast FFT sizes).
fn smooth_size(n: usize) -> usize {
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

/// The FFT convolution with the influence kernel on one grid: real-to-complex transforms along
/// the rows, complex ones along the columns, the kernel's transform (real: the kernel is even)
/// computed once.
pub(super) struct Convolution {
    nx: usize,
    ny: usize,
    /// Padded sizes (my even).
    mx: usize,
    my: usize,
    /// Complex row length my/2 + 1.
    cy: usize,
    /// The kernel's transform, transposed layout `[jy * mx + jx]`, scaled by 1/(mx my).
    kernel: Vec<f64>,
    r2c: Arc<dyn realfft::RealToComplex<f64>>,
    c2r: Arc<dyn realfft::ComplexToReal<f64>>,
    col: Arc<dyn Fft<f64>>,
    col_inv: Arc<dyn Fft<f64>>,
    row: Vec<f64>,
    spec: Vec<Complex64>,
    tspec: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl Convolution {
    pub(super) fn new(nx: usize, ny: usize, dx: f64, dy: f64, e_star: f64) -> Self {
        let (mx, my) = (smooth_size(2 * nx), smooth_even(2 * ny));
        let cy = my / 2 + 1;
        // planners cache their plans: one per thread, kept across solves
        thread_local! {
            static PLANNERS: std::cell::RefCell<(realfft::RealFftPlanner<f64>, FftPlanner<f64>)> =
                std::cell::RefCell::new((realfft::RealFftPlanner::new(), FftPlanner::new()));
        }
        let (r2c, c2r, col, col_inv) = PLANNERS.with(|p| {
            let mut p = p.borrow_mut();
            let (rp, cp) = &mut *p;
            (
                rp.plan_fft_forward(my),
                rp.plan_fft_inverse(my),
                cp.plan_fft_forward(mx),
                cp.plan_fft_inverse(mx),
            )
        });
        let scratch_len = [
            r2c.get_scratch_len(),
            c2r.get_scratch_len(),
            col.get_inplace_scratch_len(),
            col_inv.get_inplace_scratch_len(),
        ]
        .into_iter()
        .max()
        .unwrap_or(0);
        let zero = Complex64::new(0.0, 0.0);
        let mut c = Self {
            nx,
            ny,
            mx,
            my,
            cy,
            kernel: Vec::new(),
            r2c,
            c2r,
            col,
            col_inv,
            row: vec![0.0; my],
            spec: vec![zero; mx * cy],
            tspec: vec![zero; mx * cy],
            scratch: vec![zero; scratch_len],
        };
        let field = kernel_field(nx, ny, dx, dy, e_star, mx, my);
        c.forward(&field, mx);
        let norm = 1.0 / (mx * my) as f64;
        c.kernel = c.tspec.iter().map(|z| z.re * norm).collect();
        c
    }

    /// The first `rows` rows of `field` (row-major, width my; the rest zero) → `tspec`, their
    /// 2-D transform in transposed layout (cy × mx).
    fn forward(&mut self, field: &[f64], rows: usize) {
        let (mx, my, cy) = (self.mx, self.my, self.cy);
        self.spec.fill(Complex64::new(0.0, 0.0));
        for ix in 0..rows {
            self.row.copy_from_slice(&field[ix * my..(ix + 1) * my]);
            // lengths are the plan's: cannot fail
            let _ = self.r2c.process_with_scratch(
                &mut self.row,
                &mut self.spec[ix * cy..(ix + 1) * cy],
                &mut self.scratch,
            );
        }
        transpose(&self.spec, &mut self.tspec, mx, cy);
        self.col
            .process_with_scratch(&mut self.tspec, &mut self.scratch);
    }

    /// The displacements `out` = K ∗ `p` at the grid's elements.
    pub(super) fn apply(&mut self, p: &[f64], out: &mut [f64]) {
        let (nx, ny, mx, cy) = (self.nx, self.ny, self.mx, self.cy);
        let zero = Complex64::new(0.0, 0.0);
        self.spec.fill(zero);
        for ix in 0..nx {
            self.row[..ny].copy_from_slice(&p[ix * ny..(ix + 1) * ny]);
            self.row[ny..].fill(0.0);
            let _ = self.r2c.process_with_scratch(
                &mut self.row,
                &mut self.spec[ix * cy..(ix + 1) * cy],
                &mut self.scratch,
            );
        }
        transpose(&self.spec, &mut self.tspec, mx, cy);
        self.col
            .process_with_scratch(&mut self.tspec, &mut self.scratch);
        for (z, k) in self.tspec.iter_mut().zip(&self.kernel) {
            *z *= *k;
        }
        self.col_inv
            .process_with_scratch(&mut self.tspec, &mut self.scratch);
        transpose(&self.tspec, &mut self.spec, cy, mx);
        for ix in 0..nx {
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
}

/// The influence kernel of an `nx × ny` grid of `dx × dy` elements (times 1/(π E*)) on the
/// padded `mx × my` grid, wrapped circularly: offsets −(n−1) … n−1, the rest zero.
fn kernel_field(
    nx: usize,
    ny: usize,
    dx: f64,
    dy: f64,
    e_star: f64,
    mx: usize,
    my: usize,
) -> Vec<f64> {
    let scale = 1.0 / (std::f64::consts::PI * e_star);
    let offset = |j: usize, n: usize, m: usize| -> Option<f64> {
        if j < n {
            Some(j as f64)
        } else if j > m - n {
            Some(j as f64 - m as f64)
        } else {
            None
        }
    };
    // the kernel is even in each offset: one quadrant, mirrored; and Love's h is odd in
    // each argument, so the corners (k + ½) dx, (l + ½) dy of the quadrant's elements give
    // every term: K(i, j) = H(i, j) − H(i, j−1) − H(i−1, j) + H(i−1, j−1), H(−1, ·) = −H(0, ·)
    let corner: Vec<f64> = (0..nx)
        .flat_map(|k| (0..ny).map(move |l| love_h((k as f64 + 0.5) * dx, (l as f64 + 0.5) * dy)))
        .collect();
    let hc = |k: isize, l: isize| -> f64 {
        let (sk, kk) = if k < 0 {
            (-1.0, (-k - 1) as usize)
        } else {
            (1.0, k as usize)
        };
        let (sl, ll) = if l < 0 {
            (-1.0, (-l - 1) as usize)
        } else {
            (1.0, l as usize)
        };
        sk * sl * corner[kk * ny + ll]
    };
    let quad: Vec<f64> = (0..nx as isize)
        .flat_map(|i| {
            (0..ny as isize)
                .map(move |j| scale * (hc(i, j) - hc(i, j - 1) - hc(i - 1, j) + hc(i - 1, j - 1)))
        })
        .collect();
    let mut field = vec![0.0; mx * my];
    for jx in 0..mx {
        let Some(ox) = offset(jx, nx, mx) else {
            continue;
        };
        for jy in 0..my {
            let Some(oy) = offset(jy, ny, my) else {
                continue;
            };
            field[jx * my + jy] = quad[ox.abs() as usize * ny + oy.abs() as usize];
        }
    }
    field
}

/// `dst[c * rows + r] = src[r * cols + c]`.
fn transpose(src: &[Complex64], dst: &mut [Complex64], rows: usize, cols: usize) {
    const B: usize = 16;
    for r0 in (0..rows).step_by(B) {
        for c0 in (0..cols).step_by(B) {
            for r in r0..(r0 + B).min(rows) {
                for c in c0..(c0 + B).min(cols) {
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
    fn love_influence_centre_of_a_square() {
        // uniform pressure on a square of side 2a: centre displacement 8 a asinh(1) / (π E*)
        let a = 1e-3;
        let u = love_influence(0.0, 0.0, a, a);
        assert!((u - 8.0 * a * 1f64.asinh()).abs() < 1e-15);
        // far away it acts as a point load P = 4ab: u → P/(π E* r)... times π E*: 4ab/r
        let r = 0.2;
        let far = love_influence(r, 0.0, a, a);
        assert!((far / (4.0 * a * a / r) - 1.0).abs() < 1e-4, "{far}");
    }

    #[test]
    fn fft_convolution_matches_the_direct_sum() {
        for (nx, ny, dx, dy) in [(7, 5, 1e-3, 2e-3), (6, 9, 2e-3, 1e-3)] {
            let mut c = Convolution::new(nx, ny, dx, dy, 1.0);
            let p: Vec<f64> = (0..nx * ny).map(|i| ((i * 7919) % 13) as f64).collect();
            let mut up = vec![0.0; nx * ny];
            c.apply(&p, &mut up);
            for ix in 0..nx {
                for iy in 0..ny {
                    let mut sp = 0.0;
                    for jx in 0..nx {
                        for jy in 0..ny {
                            let k = love_influence(
                                (ix as f64 - jx as f64) * dx,
                                (iy as f64 - jy as f64) * dy,
                                0.5 * dx,
                                0.5 * dy,
                            ) / std::f64::consts::PI;
                            sp += k * p[jx * ny + jy];
                        }
                    }
                    let i = ix * ny + iy;
                    assert!(
                        (up[i] - sp).abs() < 1e-12 * sp.abs().max(1.0),
                        "{} vs {sp}",
                        up[i]
                    );
                }
            }
        }
    }

    #[test]
    fn smooth_sizes() {
        assert_eq!(smooth_size(14), 15);
        assert_eq!(smooth_size(64), 64);
        assert_eq!(smooth_size(97), 100);
    }
}
