//! Love's influence coefficients of a uniformly loaded rectangle on the half-space, and their
//! convolution with a pressure field by FFT.

use std::cell::RefCell;
use std::rc::Rc;

use rustfft::num_complex::Complex64;

use super::cosine::PairKernel;
use super::fft2::Fft2;
use super::symmetric::Symmetric;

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

/// The FFT convolution with the influence kernel on one grid (see [`Fft2`]), the kernel's
/// transform (real: the kernel is even) computed once.
pub(super) struct Convolution {
    fft: Fft2,
    /// The kernel's transform and the kernel itself (shared with the cache).
    kernel: Rc<Kernel>,
    tspec: Vec<Complex64>,
}

/// The influence kernel of one grid.
struct Kernel {
    /// The kernel's transform in the form the convolution's column pass takes.
    spectrum: Spectrum,
    /// The kernel itself at offsets ≥ 0, `[ox * ny + oy]` (it is even in both; for sparse
    /// loads).
    quadrant: Vec<f64>,
}

/// A kernel's transform (real: the kernel is even), scaled by 1/(mx my).
enum Spectrum {
    /// Transposed layout `[jy * mx + jx]`.
    Whole(Vec<f64>),
    /// For mirrored fields, its product in the cosine column pass.
    Mirrored(PairKernel),
}

/// The grid a kernel is for: elements, whether for mirrored fields (another padding and
/// layout), element sizes and contact modulus (bits).
type KernelKey = (usize, usize, bool, u64, u64, u64);

thread_local! {
    /// The last kernels built on this thread: a wheel's two rails, the coarse and the fine
    /// grid, and successive solves on one grid share them.
    static KERNELS: RefCell<Vec<(KernelKey, Rc<Kernel>)>> = const { RefCell::new(Vec::new()) };
}

/// Kernels kept per thread.
const KERNELS_KEPT: usize = 4;

impl Convolution {
    pub(super) fn new(nx: usize, ny: usize, dx: f64, dy: f64, e_star: f64) -> Self {
        Self::on(Fft2::new(nx, ny), dx, dy, e_star, false)
    }

    /// The convolution of fields mirrored in x (`nx` even), each given by its first `nx / 2`
    /// rows, the displacements returned on those rows: half the row transforms, the column
    /// pass as cosine transforms of half the length, and half the elements for the iteration.
    pub(super) fn mirrored(nx: usize, ny: usize, dx: f64, dy: f64, e_star: f64) -> Self {
        debug_assert!(nx % 2 == 0);
        Self::on(Fft2::mirrored(nx, ny), dx, dy, e_star, true)
    }

    /// The convolution on `fft`'s grid, the kernel taken from the cache or built.
    fn on(mut fft: Fft2, dx: f64, dy: f64, e_star: f64, mirrored: bool) -> Self {
        let (nx, ny, mx, my) = (fft.nx, fft.ny, fft.mx, fft.my);
        let key = (
            nx,
            ny,
            mirrored,
            dx.to_bits(),
            dy.to_bits(),
            e_star.to_bits(),
        );
        let cached = KERNELS.with(|k| {
            k.borrow()
                .iter()
                .find(|(k, _)| *k == key)
                .map(|(_, v)| v.clone())
        });
        let kernel = cached.unwrap_or_else(|| {
            let quadrant = kernel_quadrant(nx, ny, dx, dy, e_star);
            // the kernel is even in x and y: its transform is real
            let full = even_spectrum(&quadrant, nx, ny, mx, my).unwrap_or_else(|| {
                let len = fft.full_spectrum_len();
                let (mut full, mut work) = (vec![0.0; len], vec![Complex64::new(0.0, 0.0); len]);
                let field = wrapped(&quadrant, nx, ny, mx, my);
                fft.forward_kernel(&field, (1.0, 1.0), &mut full, &mut work);
                full
            });
            let norm = 1.0 / (mx * my) as f64;
            let spectrum = if mirrored {
                Spectrum::Mirrored(PairKernel::new(mx / 2, &full, norm))
            } else {
                Spectrum::Whole(full.iter().map(|z| z * norm).collect())
            };
            let kernel = Rc::new(Kernel { spectrum, quadrant });
            KERNELS.with(|k| {
                let mut k = k.borrow_mut();
                if k.len() >= KERNELS_KEPT {
                    k.remove(0);
                }
                k.push((key, kernel.clone()));
            });
            kernel
        });
        Self {
            tspec: vec![Complex64::new(0.0, 0.0); fft.spectrum_len()],
            fft,
            kernel,
        }
    }

    /// The displacements `out` = K ∗ `p` at the grid's elements (the first `nx / 2` rows of
    /// both when mirrored).
    pub(super) fn apply(&mut self, p: &[f64], out: &mut [f64]) {
        let (nx, ny) = (self.fft.nx, self.fft.ny);
        match &self.kernel.spectrum {
            Spectrum::Mirrored(pairs) => {
                self.fft.forward_mirrored(p, &mut self.tspec);
                pairs.apply(self.fft.mx / 2, &mut self.tspec);
                self.fft.inverse_mirrored(&mut self.tspec, out);
            }
            Spectrum::Whole(k) => {
                self.fft.forward(p, nx, ny, &mut self.tspec);
                for (z, k) in self.tspec.iter_mut().zip(k) {
                    *z *= *k;
                }
                self.fft.inverse(&mut self.tspec, out);
            }
        }
    }

    /// Whether `count` point loads are cheaper summed directly ([`Self::add_point`]) than a
    /// whole convolution (about 8 operations per padded element).
    pub(super) fn direct_is_cheaper(&self, count: usize) -> bool {
        count * self.fft.nx * self.fft.ny <= 8 * self.fft.mx * self.fft.my
    }

    /// Adds the displacements of the load `value` on element `j` alone to `out` (when
    /// mirrored: on element `j` of the first half and its mirror image).
    pub(super) fn add_point(&self, j: usize, value: f64, out: &mut [f64]) {
        let (nx, ny) = (self.fft.nx, self.fft.ny);
        let (jx, jy) = (j / ny, j % ny);
        if matches!(self.kernel.spectrum, Spectrum::Mirrored(_)) {
            self.add_source(jx, jy, value, out, nx / 2);
            self.add_source(nx - 1 - jx, jy, value, out, nx / 2);
        } else {
            self.add_source(jx, jy, value, out, nx);
        }
    }

    /// Adds the displacements of the load `value` on element (jx, jy) to the first `rows`
    /// rows of `out`.
    fn add_source(&self, jx: usize, jy: usize, value: f64, out: &mut [f64], rows: usize) {
        let ny = self.fft.ny;
        for ix in 0..rows {
            let ox = ix.abs_diff(jx);
            let krow = &self.kernel.quadrant[ox * ny..(ox + 1) * ny];
            let o = &mut out[ix * ny..(ix + 1) * ny];
            // offsets iy − jy: below jy the row backwards
            let (below, above) = o.split_at_mut(jy);
            for (v, k) in below.iter_mut().zip(krow[1..=jy].iter().rev()) {
                *v += value * k;
            }
            for (v, k) in above.iter_mut().zip(krow) {
                *v += value * k;
            }
        }
    }
}

/// [`love_h`] for X, Y > 0: `X ln((Y + ρ)/X) + Y ln((X + ρ)/Y)`, ρ = √(X² + Y²) (one root
/// for both inverse hyperbolic sines).
fn love_h_positive(x: f64, y: f64) -> f64 {
    // X, Y are element sizes (µm to cm): no overflow for hypot to guard against
    let rho = (x * x + y * y).sqrt();
    x * ((y + rho) / x).ln() + y * ((x + rho) / y).ln()
}

/// The influence kernel of an `nx × ny` grid of `dx × dy` elements (times 1/(π E*)) at the
/// offsets `0 … nx − 1` × `0 … ny − 1` (`[ox * ny + oy]`; it is even in each offset).
fn kernel_quadrant(nx: usize, ny: usize, dx: f64, dy: f64, e_star: f64) -> Vec<f64> {
    let scale = 1.0 / (std::f64::consts::PI * e_star);
    // Love's h is odd in each argument, so the corners (k + ½) dx, (l + ½) dy of the
    // quadrant's elements give every term: K(i, j) = H(i, j) − H(i, j−1) − H(i−1, j) +
    // H(i−1, j−1), H(−1, ·) = −H(0, ·). H on rows −1 … nx − 1 and columns −1 … ny − 1,
    // stored from index 0
    let w = ny + 1;
    let mut corner = vec![0.0; (nx + 1) * w];
    for k in 0..nx {
        let x = (k as f64 + 0.5) * dx;
        let row = &mut corner[(k + 1) * w..(k + 2) * w];
        for (l, v) in row[1..].iter_mut().enumerate() {
            *v = love_h_positive(x, (l as f64 + 0.5) * dy);
        }
        row[0] = -row[1];
    }
    let (first, rest) = corner.split_at_mut(w);
    for (v, c) in first.iter_mut().zip(&rest[..w]) {
        *v = -c;
    }
    let mut quadrant = vec![0.0; nx * ny];
    for (i, q) in quadrant.chunks_exact_mut(ny).enumerate() {
        let (hi, lo) = (
            &corner[(i + 1) * w..(i + 2) * w],
            &corner[i * w..(i + 1) * w],
        );
        for (j, v) in q.iter_mut().enumerate() {
            *v = scale * (hi[j + 1] - hi[j] - lo[j + 1] + lo[j]);
        }
    }
    quadrant
}

/// The even kernel whose offsets ≥ 0 `quadrant` holds, placed at (±i, ±j) on the circularly
/// wrapped `mx × my` field.
fn wrapped(quadrant: &[f64], nx: usize, ny: usize, mx: usize, my: usize) -> Vec<f64> {
    let mut field = vec![0.0; mx * my];
    for (i, q) in quadrant.chunks_exact(ny).enumerate().take(nx) {
        for r in [i, (mx - i) % mx] {
            for (j, v) in q.iter().enumerate() {
                field[r * my + j] = *v;
                field[r * my + (my - j) % my] = *v;
            }
        }
    }
    field
}

/// The transform on the padded `mx × my` grid (transposed, `[jy * mx + jx]`, jy ≤ my / 2, all
/// jx; real) of the even kernel whose offsets ≥ 0 `quadrant` holds: along y and then x by
/// cosine transforms of type I of half the length, as [`Fft2::forward_kernel`] gives it by
/// whole transforms. `None` where mx / 2 or my / 2 is odd.
fn even_spectrum(quadrant: &[f64], nx: usize, ny: usize, mx: usize, my: usize) -> Option<Vec<f64>> {
    if mx % 2 == 1 || my % 2 == 1 {
        return None;
    }
    let (mut along_y, mut along_x) = (Symmetric::new(my / 2)?, Symmetric::new(mx / 2)?);
    let (cy, h) = (my / 2 + 1, mx / 2);
    let mut rows = vec![0.0; nx * cy];
    for (q, out) in quadrant.chunks_exact(ny).zip(rows.chunks_exact_mut(cy)) {
        along_y.even(q, out);
    }
    let mut full = vec![0.0; cy * mx];
    let (mut col, mut spec) = (vec![0.0; nx], vec![0.0; h + 1]);
    for (jy, out) in full.chunks_exact_mut(mx).enumerate() {
        for (c, r) in col.iter_mut().zip(rows.chunks_exact(cy)) {
            *c = r[jy];
        }
        along_x.even(&col, &mut spec);
        out[..=h].copy_from_slice(&spec);
        for (k, v) in out.iter_mut().enumerate().skip(h + 1) {
            *v = spec[mx - k];
        }
    }
    Some(full)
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
    fn love_h_positive_is_love_h() {
        for (x, y) in [(1e-4, 3e-4), (2.5e-3, 1e-4), (1.0, 1.0), (7e-5, 7e-3)] {
            let (a, b) = (love_h(x, y), love_h_positive(x, y));
            assert!((a - b).abs() <= 16.0 * f64::EPSILON * a.abs(), "{a} vs {b}");
        }
    }

    #[test]
    fn the_mirrored_convolution_is_the_whole_one() {
        // nx = 22: the whole grid pads x to 45, the mirrored one to 2 · 24
        // (12, 10): both halves even, the kernel's transform by cosine transforms
        for (nx, ny, dx, dy) in [
            (22, 9, 1e-3, 2e-3),
            (8, 13, 2e-3, 1e-3),
            (2, 4, 1e-3, 1e-3),
            (12, 10, 1e-3, 1.5e-3),
        ] {
            let half: Vec<f64> = (0..nx / 2 * ny).map(|i| ((i * 7919) % 13) as f64).collect();
            let whole: Vec<f64> = (0..nx)
                .flat_map(|ix| {
                    let r = ix.min(nx - 1 - ix);
                    half[r * ny..(r + 1) * ny].to_vec()
                })
                .collect();
            let mut full = Convolution::new(nx, ny, dx, dy, 1.0);
            let mut mirrored = Convolution::mirrored(nx, ny, dx, dy, 1.0);
            let (mut a, mut b) = (vec![0.0; nx * ny], vec![0.0; nx / 2 * ny]);
            full.apply(&whole, &mut a);
            mirrored.apply(&half, &mut b);
            let peak = a.iter().cloned().fold(0.0, f64::max);
            for (i, v) in b.iter().enumerate() {
                assert!(
                    (v - a[i]).abs() < 1e-13 * peak,
                    "{nx}x{ny} {i}: {v} vs {}",
                    a[i]
                );
            }
        }
    }

    #[test]
    fn the_cosine_kernel_transform_is_the_whole_one() {
        // the kernel's transform by cosine transforms of half length against the 2-D FFT of
        // the wrapped field
        for (nx, ny, mirrored) in [
            (12, 10, true),
            (8, 6, false),
            (28, 84, true),
            (10, 4, false),
        ] {
            let mut fft = if mirrored {
                Fft2::mirrored(nx, ny)
            } else {
                Fft2::new(nx, ny)
            };
            let (mx, my) = (fft.mx, fft.my);
            let q = kernel_quadrant(nx, ny, 2e-4, 3e-4, 1.0);
            let Some(fast) = even_spectrum(&q, nx, ny, mx, my) else {
                panic!("{nx} x {ny}: padded {mx} x {my} has odd halves");
            };
            let len = fft.full_spectrum_len();
            let (mut full, mut work) = (vec![0.0; len], vec![Complex64::new(0.0, 0.0); len]);
            fft.forward_kernel(
                &wrapped(&q, nx, ny, mx, my),
                (1.0, 1.0),
                &mut full,
                &mut work,
            );
            let peak = full.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (i, (a, b)) in fast.iter().zip(&full).enumerate() {
                assert!((a - b).abs() < 1e-13 * peak, "{nx}x{ny} {i}: {a} vs {b}");
            }
        }
        // an odd half (x padded to 15) takes the whole transforms
        assert!(even_spectrum(&kernel_quadrant(7, 5, 1.0, 1.0, 1.0), 7, 5, 15, 10).is_none());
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
}
