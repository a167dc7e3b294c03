//! The element kernels of one depth on the grid's offsets `ox, oy ≥ 0` (field − source, in
//! elements; the other quadrants follow from each kernel's parity).
//!
//! An element's kernel is a corner sum of closed-form corner functions, and the corners of
//! all elements lie on one lattice, `(m + ½) dx, (n + ½) dy`. Away from the axes (`ox, oy ≥
//! 1`) all four corners lie in one quadrant, where the stresses are corner sums of one
//! lattice function per kernel ([`corner_potentials`]): the kernels there are that
//! function's second difference, `G(ox−1, oy−1) − G(ox, oy−1) − G(ox−1, oy) + G(ox, oy)`.
//! The elements on the axes straddle two quadrants and are summed corner by corner.

use super::kernels::{corner_potentials, Corner};
use crate::contact::normal::half_space::GapGrid;

/// The distinct kernels, `(load, component)`, loads pressure, traction x, traction y: the
/// pressure's six, the traction along x's without σzz (the pressure's τxz), the traction
/// along y's without σzz and τxz (the pressure's τyz, the traction x's τyz). The first six
/// are all a frictionless patch needs.
pub(super) const DISTINCT: [(usize, usize); 15] = [
    (0, 0),
    (0, 1),
    (0, 2),
    (0, 3),
    (0, 4),
    (0, 5),
    (1, 0),
    (1, 1),
    (1, 3),
    (1, 4),
    (1, 5),
    (2, 0),
    (2, 1),
    (2, 3),
    (2, 5),
];

/// Parity of each kernel in the offset's x and y: `[load][component] = (sx, sy)` (from the
/// loads' mirror symmetries).
pub(super) const PARITY: [[(f64, f64); 6]; 3] = [
    [
        (1., 1.),
        (1., 1.),
        (1., 1.),
        (-1., -1.),
        (-1., 1.),
        (1., -1.),
    ],
    [
        (-1., 1.),
        (-1., 1.),
        (-1., 1.),
        (1., -1.),
        (1., 1.),
        (-1., -1.),
    ],
    [
        (1., -1.),
        (1., -1.),
        (1., -1.),
        (-1., 1.),
        (-1., -1.),
        (1., 1.),
    ],
];

/// The kernels that are one function (`τxz` of the pressure and `σzz` of the traction along x
/// are both `−z H_xzz / 2π`, H = ∬ ln(ρ + z); likewise along y; `τyz` of the traction along x
/// and `τxz` of the one along y are both `−z F_xyz / 2π`): `(load, component)` → its twin.
pub(super) fn twin_of(l: usize, c: usize) -> Option<(usize, usize)> {
    match (l, c) {
        (0, 4) => Some((1, 2)),
        (1, 2) => Some((0, 4)),
        (0, 5) => Some((2, 2)),
        (2, 2) => Some((0, 5)),
        (1, 5) => Some((2, 4)),
        (2, 4) => Some((1, 5)),
        _ => None,
    }
}

/// The distinct kernels of one depth, `[kernel][ox * ny + oy]`.
pub(super) struct Lattice {
    nx: usize,
    ny: usize,
    kern: Vec<f64>,
    /// The corners `(m + ½, ½)` and `(½, n + ½)` (elements), for the elements on the axes.
    row0: Vec<Corner>,
    col0: Vec<Corner>,
    /// One row's differences.
    tmp: Vec<f64>,
}

impl Lattice {
    /// The buffers for an `nx × ny` grid.
    pub(super) fn new(nx: usize, ny: usize) -> Self {
        Self {
            nx,
            ny,
            kern: vec![0.0; DISTINCT.len() * nx * ny],
            row0: vec![Corner::default(); nx],
            col0: vec![Corner::default(); ny],
            tmp: vec![0.0; ny],
        }
    }

    /// Distinct kernel `k` (the order of [`DISTINCT`]), `[ox * ny + oy]`.
    pub(super) fn kernel(&self, k: usize) -> &[f64] {
        let n = self.nx * self.ny;
        &self.kern[k * n..(k + 1) * n]
    }

    /// The first `count` distinct kernels at depth `z` on `grid`'s elements, Poisson's ratio
    /// `nu`.
    pub(super) fn fill(&mut self, grid: &GapGrid, z: f64, nu: f64, count: usize) {
        let (nx, ny, dx, dy) = (self.nx, self.ny, grid.dx, grid.dy);
        let n = nx * ny;
        for m in 0..nx {
            for j in 0..ny {
                let c = Corner::new((m as f64 + 0.5) * dx, (j as f64 + 0.5) * dy, z);
                let g = corner_potentials(&c, z, nu);
                for (k, v) in g[..count].iter().enumerate() {
                    self.kern[k * n + m * ny + j] = *v;
                }
                if j == 0 {
                    self.row0[m] = c;
                }
                if m == 0 {
                    self.col0[j] = c;
                }
            }
        }
        for k in 0..count {
            second_difference(&mut self.kern[k * n..(k + 1) * n], ny, &mut self.tmp);
        }
        self.axes(z, nu, count, (dx, dy));
    }

    /// The kernels of the elements on the axes (`ox = 0` or `oy = 0`), whose corners straddle
    /// two quadrants: corner sums of the potentials of the signed corners. Neighbours share
    /// a pair of corners: along `ox = 0` the pair's difference `A(j) = P(½, −(j + ½)) −
    /// P(−½, −(j + ½))` gives `K(0, oy) = A(oy − 1) − A(oy)`, along `oy = 0` likewise.
    fn axes(&mut self, z: f64, nu: f64, count: usize, (dx, dy): (f64, f64)) {
        let Self {
            nx,
            ny,
            kern,
            row0,
            col0,
            ..
        } = self;
        let (nx, ny) = (*nx, *ny);
        let n = nx * ny;
        let lnq_x = |m: usize| (((m as f64 + 0.5) * dx).powi(2) + z * z).ln();
        let lnq_y = |j: usize| (((j as f64 + 0.5) * dy).powi(2) + z * z).ln();
        // P(sx ½ or sx (m + ½), sy (j + ½)) of a lattice corner − P of its mirror in `flip`
        let pair = |c: &Corner, (sx, sy): (f64, f64), flip_x: bool, lq: (f64, f64)| {
            let (sx2, sy2) = if flip_x { (-sx, sy) } else { (sx, -sy) };
            let mut a = corner_potentials(&c.signed(sx, sy, lq.0, lq.1).presigned(), z, nu);
            let b = corner_potentials(&c.signed(sx2, sy2, lq.0, lq.1).presigned(), z, nu);
            a.iter_mut().zip(b).for_each(|(a, b)| *a -= b);
            a
        };
        let lx0 = lnq_x(0);
        // ox = 0 (the corners' x lattice index 0)
        let a: Vec<[f64; 15]> = (0..ny)
            .map(|j| pair(&col0[j], (1.0, -1.0), true, (lx0, lnq_y(j))))
            .collect();
        let a_up = pair(&col0[0], (1.0, 1.0), true, (lx0, lnq_y(0)));
        for k in 0..count {
            kern[k * n] = a_up[k] - a[0][k];
            for oy in 1..ny {
                kern[k * n + oy] = a[oy - 1][k] - a[oy][k];
            }
        }
        // oy = 0 (the corners' y lattice index 0)
        let ly0 = lnq_y(0);
        let b: Vec<[f64; 15]> = (0..nx)
            .map(|m| pair(&row0[m], (-1.0, 1.0), false, (lnq_x(m), ly0)))
            .collect();
        for k in 0..count {
            for ox in 1..nx {
                kern[k * n + ox * ny] = b[ox - 1][k] - b[ox][k];
            }
        }
    }
}

/// `G(ox−1, oy−1) − G(ox, oy−1) − G(ox−1, oy) + G(ox, oy)` in place for `ox, oy ≥ 1` (`g`
/// row-major, rows `ny` long, `tmp` one row); the rows and columns at 0 keep other values
/// (the axes are written afterwards).
fn second_difference(g: &mut [f64], ny: usize, tmp: &mut [f64]) {
    let rows = g.len() / ny;
    for m in (1..rows).rev() {
        let (before, at) = g.split_at_mut(m * ny);
        let (prev, at) = (&before[(m - 1) * ny..], &mut at[..ny]);
        // along x, then along y
        for ((t, a), b) in tmp.iter_mut().zip(&*at).zip(prev) {
            *t = a - b;
        }
        at[0] = tmp[0];
        for (a, t) in at[1..].iter_mut().zip(tmp.windows(2)) {
            *a = t[1] - t[0];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kernels element by element: every element's four corners signed and summed.
    fn by_elements(grid: &GapGrid, z: f64, nu: f64) -> Vec<[[f64; 6]; 3]> {
        let (nx, ny, dx, dy) = (grid.nx, grid.ny, grid.dx, grid.dy);
        let mut out = Vec::new();
        for ox in 0..nx {
            for oy in 0..ny {
                let (x, y) = (ox as f64 * dx, oy as f64 * dy);
                out.push(super::super::kernels::rectangle_stresses(
                    (-0.5 * dx, 0.5 * dx),
                    (-0.5 * dy, 0.5 * dy),
                    (x, y, z),
                    nu,
                ));
            }
        }
        out
    }

    #[test]
    fn lattice_kernels_are_the_elements_corner_sums() {
        for (nx, ny, dx, dy) in [
            (6, 5, 1e-3, 1e-3),
            (4, 9, 0.2e-3, 0.3e-3),
            (1, 3, 1e-3, 2e-3),
        ] {
            let grid = GapGrid::from_fn(nx, ny, dx, dy, |_, _| 0.0);
            let mut lat = Lattice::new(nx, ny);
            for z in [0.0, 0.1e-3, 0.7e-3, 3e-3] {
                lat.fill(&grid, z, 0.28, 15);
                let want = by_elements(&grid, z, 0.28);
                for (k, &(l, c)) in DISTINCT.iter().enumerate() {
                    for (i, w) in want.iter().enumerate() {
                        let got = lat.kernel(k)[i];
                        assert!(
                            (got - w[l][c]).abs() < 1e-13,
                            "{nx}x{ny} z {z} kernel ({l},{c}) at {i}: {got} vs {}",
                            w[l][c]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn twin_kernels_are_equal() {
        let grid = GapGrid::from_fn(6, 5, 1e-3, 1e-3, |_, _| 0.0);
        for z in [0.0, 0.2e-3, 2e-3] {
            for k in by_elements(&grid, z, 0.3) {
                for l in 0..3 {
                    for c in 0..6 {
                        if let Some((l2, c2)) = twin_of(l, c) {
                            assert!((k[l][c] - k[l2][c2]).abs() < 1e-15, "{l} {c} at {z}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn kernels_have_their_parities() {
        // the element at offset (−ox, oy) against (ox, oy), and (ox, −oy)
        let (dx, dy, z, nu) = (1e-3, 0.6e-3, 0.4e-3, 0.3);
        let at = |x: f64, y: f64| {
            super::super::kernels::rectangle_stresses(
                (-0.5 * dx, 0.5 * dx),
                (-0.5 * dy, 0.5 * dy),
                (x, y, z),
                nu,
            )
        };
        let (x, y) = (2.0 * dx, 3.0 * dy);
        let (k, kx, ky) = (at(x, y), at(-x, y), at(x, -y));
        for l in 0..3 {
            for c in 0..6 {
                let (sx, sy) = PARITY[l][c];
                assert!((kx[l][c] - sx * k[l][c]).abs() < 1e-15, "{l} {c} in x");
                assert!((ky[l][c] - sy * k[l][c]).abs() < 1e-15, "{l} {c} in y");
            }
        }
    }
}
