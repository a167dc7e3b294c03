//! Tangential influence coefficients of the half-space: the relative tangential surface
//! displacement of the two bodies at an element's centre under a uniform unit traction on
//! another element.
//!
//! A tangential point force Q in x on the surface of a half-space of shear modulus G and
//! Poisson's ratio ν displaces the surface by (Boussinesq–Cerruti; Johnson, Contact
//! Mechanics, eq. 3.86)
//!
//! ```text
//! u_x = Q / (2πG) · [(1 − ν)/r + ν x²/r³],   u_y = Q / (2πG) · ν x y / r³
//! ```
//!
//! (the normal displacement it raises, ∝ (1 − 2ν), is left out: the quasi-identity of two
//! bodies of the same elastic constants, where it cancels between them). Two bodies loaded by
//! equal and opposite tractions displace relative to each other by twice that: the factor
//! 1/(πG). Integrated over a rectangle of half sizes a × b the three kernels have the
//! antiderivatives (∂²F/∂X∂Y = kernel)
//!
//! ```text
//! 1/r:     X asinh(Y/|X|) + Y asinh(X/|Y|)
//! x²/r³:   Y asinh(X/|Y|)
//! y²/r³:   X asinh(Y/|X|)
//! x y/r³:  −r
//! ```
//!
//! evaluated at the rectangle's four corners relative to the field point.

/// The antiderivative parts `(X asinh(Y/|X|), Y asinh(X/|Y|), −r)` at a corner.
fn parts(x: f64, y: f64) -> (f64, f64, f64) {
    let r = x.hypot(y);
    let xa = if x == 0.0 {
        0.0
    } else {
        x * (y / x.abs()).asinh()
    };
    let ya = if y == 0.0 {
        0.0
    } else {
        y * (x / y.abs()).asinh()
    };
    (xa, ya, -r)
}

/// The relative displacements `(A_xx, A_yy, A_xy)` \[m/Pa\] at `(x, y)` from the centre of an
/// element of half sizes `a` (x) × `b` (y) carrying a unit traction, for shear modulus
/// `shear_pa` and Poisson's ratio `poisson` (A_xx: u_x under p_x; A_xy: u_x under p_y and
/// u_y under p_x).
pub fn tangential_influence(
    x: f64,
    y: f64,
    a: f64,
    b: f64,
    shear_pa: f64,
    poisson: f64,
) -> (f64, f64, f64) {
    let mut sum = (0.0, 0.0, 0.0);
    for (sx, sy, sign) in [
        (1.0, 1.0, 1.0),
        (1.0, -1.0, -1.0),
        (-1.0, 1.0, -1.0),
        (-1.0, -1.0, 1.0),
    ] {
        let (xa, ya, r) = parts(x + sx * a, y + sy * b);
        sum.0 += sign * xa;
        sum.1 += sign * ya;
        sum.2 += sign * r;
    }
    let (i_yy, i_xx, i_xy) = sum;
    let one = i_xx + i_yy;
    let f = 1.0 / (std::f64::consts::PI * shear_pa);
    (
        f * ((1.0 - poisson) * one + poisson * i_xx),
        f * ((1.0 - poisson) * one + poisson * i_yy),
        f * poisson * i_xy,
    )
}

/// The influence of every element offset on a grid of `nx × ny` elements of `dx × dy`:
/// `(A_xx, A_yy, A_xy)` for offsets `(i, j)` with `i ∈ [−(nx − 1), nx]` (one more row
/// downstream, for the rolling problem's shifted displacement) and `j ∈ [−(ny − 1), ny − 1]`.
#[derive(Clone, Debug)]
pub struct InfluenceTable {
    /// Offsets along x below zero (nx − 1).
    pub(super) ox: usize,
    /// Offsets along y below zero (ny − 1).
    pub(super) oy: usize,
    /// Width of a row of offsets (2 ny − 1).
    pub(super) wy: usize,
    /// A_xx, A_yy, A_xy by offset, row-major `[(i + ox) * wy + (j + oy)]`.
    pub(super) a: Vec<[f64; 3]>,
}

impl InfluenceTable {
    /// The table for a grid.
    pub fn new(nx: usize, ny: usize, dx: f64, dy: f64, shear_pa: f64, poisson: f64) -> Self {
        let (ox, oy) = (nx - 1, ny - 1);
        let wy = 2 * ny - 1;
        let mut a = Vec::with_capacity((2 * nx) * wy);
        for i in 0..2 * nx {
            let x = (i as f64 - ox as f64) * dx;
            for j in 0..wy {
                let y = (j as f64 - oy as f64) * dy;
                let (xx, yy, xy) =
                    tangential_influence(x, y, 0.5 * dx, 0.5 * dy, shear_pa, poisson);
                a.push([xx, yy, xy]);
            }
        }
        Self { ox, oy, wy, a }
    }

    /// The coefficients at offset `(i, j)` (elements).
    #[inline]
    pub fn at(&self, i: isize, j: isize) -> [f64; 3] {
        self.a[(i + self.ox as isize) as usize * self.wy + (j + self.oy as isize) as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kernels integrated over an element numerically (midpoint rule on a fine sub-grid,
    /// away from the singularity).
    fn numeric(x: f64, y: f64, a: f64, b: f64, g: f64, nu: f64) -> (f64, f64, f64) {
        let n = 400;
        let (hx, hy) = (2.0 * a / n as f64, 2.0 * b / n as f64);
        let mut s = (0.0, 0.0, 0.0);
        for i in 0..n {
            for j in 0..n {
                let dx = x - (-a + (i as f64 + 0.5) * hx);
                let dy = y - (-b + (j as f64 + 0.5) * hy);
                let r = dx.hypot(dy);
                let w = hx * hy / (std::f64::consts::PI * g);
                s.0 += w * ((1.0 - nu) / r + nu * dx * dx / r.powi(3));
                s.1 += w * ((1.0 - nu) / r + nu * dy * dy / r.powi(3));
                s.2 += w * nu * dx * dy / r.powi(3);
            }
        }
        s
    }

    #[test]
    fn the_closed_forms_are_the_kernels_integrated() {
        let (g, nu) = (8.1e10, 0.28);
        for (x, y) in [(3e-3, 1e-3), (-2e-3, 2.5e-3), (1e-3, -4e-3)] {
            let c = tangential_influence(x, y, 0.4e-3, 0.25e-3, g, nu);
            let n = numeric(x, y, 0.4e-3, 0.25e-3, g, nu);
            for (p, q) in [(c.0, n.0), (c.1, n.1), (c.2, n.2)] {
                assert!((p - q).abs() < 1e-4 * c.0.abs(), "{p} against {q}");
            }
        }
        // the self-influence of a square: 8 a asinh(1) / (πG) for 1/r
        let a = 0.1e-3;
        let (xx, yy, xy) = tangential_influence(0.0, 0.0, a, a, g, nu);
        let one = 8.0 * a * 1f64.asinh() / (std::f64::consts::PI * g);
        assert!((xx - yy).abs() < 1e-12 * xx && xy.abs() < 1e-12 * xx);
        assert!(
            (xx / (one * (1.0 - 0.5 * nu)) - 1.0).abs() < 1e-12,
            "{xx} {one}"
        );
    }
}
