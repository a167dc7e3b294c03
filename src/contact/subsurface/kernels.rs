//! Stresses inside the half-space under a uniform load on one rectangular surface element:
//! pressure, and tangential traction along x or y. Closed forms from the Boussinesq–Cerruti
//! potentials (Johnson, Contact Mechanics, §3.2, with z into the solid):
//!
//! * pressure p: `H = ∬ p ln(ρ + z)`, and (tension positive)
//!   `σxx = [2ν H_zz − (1 − 2ν) H_xx − z H_xxz] / 2π`, `σzz = [H_zz − z H_zzz] / 2π`,
//!   `τxy = −[(1 − 2ν) H_xy + z H_xyz] / 2π`, `τxz = −z H_xzz / 2π` (y likewise);
//! * traction qx: `F = ∬ qx ln(ρ + z)`, `F₁ = ∬ qx Ω`, `Ω = z ln(ρ + z) − ρ`, and
//!   `σxx = [(2 + 2ν) F_xz + 2ν F₁_xxx − z F_xxx] / 2π`, `σyy = [2ν F_xz + 2ν F₁_xyy − z F_xyy] / 2π`,
//!   `σzz = −z F_xzz / 2π`, `τxy = [F_yz + 2ν F₁_xxy − z F_xxy] / 2π`,
//!   `τxz = [F_zz − z F_xxz] / 2π`, `τyz = −z F_xyz / 2π`
//!
//! (derived here from the potentials' displacements by Hooke's law, using that `ln(ρ + z)`
//! and `Ω` are harmonic). For a uniform load on a rectangle every derivative above is a sum
//! over its four corners of a closed-form corner function; the traction along y is the
//! traction along x with x and y exchanged.

use std::f64::consts::PI;

/// Stress components in the order `[σxx, σyy, σzz, τxy, τxz, τyz]` (tension positive) \[Pa\].
pub type Stress6 = [f64; 6];

/// The corner functions at one corner (X, Y) of a rectangle, X and Y the corner's position
/// relative to the field point (source minus field), z the field point's depth.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Corner {
    /// `atan(XY / (z ρ))`.
    t: f64,
    /// `XY (ρ² + z²) / (ρ (X² + z²)(Y² + z²))`.
    tz: f64,
    /// `atan(XY (ρ − z) / (X² ρ + z Y²))` and the same with X, Y exchanged (which is
    /// `t − px`).
    px: f64,
    py: f64,
    /// `ln(ρ + z)`, `1/ρ`.
    l: f64,
    inv_r: f64,
    /// `XY / ((X² + z²) ρ)` and `XY / ((Y² + z²) ρ)`.
    xy_x: f64,
    xy_y: f64,
    /// `z Y / ((X² + z²) ρ)` and `z X / ((Y² + z²) ρ)`.
    zy_x: f64,
    zx_y: f64,
    /// `ln(Y + ρ)` and `ln(X + ρ)`.
    ly: f64,
    lx: f64,
    /// `Y / (ρ (ρ + z))`, `X / (ρ (ρ + z))`.
    y_rr: f64,
    x_rr: f64,
    /// `Y / (ρ + z)`, `X / (ρ + z)`.
    y_r: f64,
    x_r: f64,
}

/// `ln(s + ρ)` without cancellation when s < 0: `ρ² − s² = q` (the other two squares).
fn ln_plus(s: f64, rho: f64, q: f64) -> f64 {
    if s >= 0.0 {
        (s + rho).ln()
    } else {
        (q / (rho - s)).ln()
    }
}

impl Corner {
    /// The corner functions at (X, Y, z), X and Y non-zero, z ≥ 0.
    pub(crate) fn new(x: f64, y: f64, z: f64) -> Self {
        let (x2, y2, z2) = (x * x, y * y, z * z);
        let rho = (x2 + y2 + z2).sqrt();
        let (xz, yz) = (x2 + z2, y2 + z2);
        let rpz = rho + z;
        // four divisions, the rest products
        let (inv_r, i_xz, i_yz, i_rpz) = (1.0 / rho, 1.0 / xz, 1.0 / yz, 1.0 / rpz);
        // ρ − z without cancellation
        let rmz = (x2 + y2) * i_rpz;
        let xy = x * y;
        // the quotients' denominators are ≥ 0: atan, not atan2 (t = ±π/2 at z = 0)
        let t = if z > 0.0 {
            (xy * inv_r / z).atan()
        } else {
            std::f64::consts::FRAC_PI_2.copysign(xy)
        };
        let px = (xy * rmz / (x2 * rho + z * y2)).atan();
        let (r_xz, r_yz) = (inv_r * i_xz, inv_r * i_yz);
        Self {
            t,
            tz: xy * (rho * rho + z2) * r_xz * i_yz,
            px,
            // the two arcs add up to t (H harmonic: H_xx + H_yy = −H_zz, corner by corner)
            py: t - px,
            l: rpz.ln(),
            inv_r,
            xy_x: xy * r_xz,
            xy_y: xy * r_yz,
            zy_x: z * y * r_xz,
            zx_y: z * x * r_yz,
            ly: ln_plus(y, rho, xz),
            lx: ln_plus(x, rho, yz),
            y_rr: y * inv_r * i_rpz,
            x_rr: x * inv_r * i_rpz,
            y_r: y * i_rpz,
            x_r: x * i_rpz,
        }
    }

    /// The corner functions at (X, Y) from those at (|X|, |Y|): `sx`, `sy` the signs of X
    /// and Y. `lnq_x = ln(X² + z²)`, `lnq_y = ln(Y² + z²)` restore the logarithms' odd parts.
    pub(crate) fn signed(&self, sx: f64, sy: f64, lnq_x: f64, lnq_y: f64) -> Self {
        let s = sx * sy;
        Self {
            t: s * self.t,
            tz: s * self.tz,
            px: s * self.px,
            py: s * self.py,
            l: self.l,
            inv_r: self.inv_r,
            xy_x: s * self.xy_x,
            xy_y: s * self.xy_y,
            zy_x: sy * self.zy_x,
            zx_y: sx * self.zx_y,
            // ln(−|Y| + ρ) = ln(X² + z²) − ln(|Y| + ρ)
            ly: if sy > 0.0 { self.ly } else { lnq_x - self.ly },
            lx: if sx > 0.0 { self.lx } else { lnq_y - self.lx },
            y_rr: sy * self.y_rr,
            x_rr: sx * self.x_rr,
            y_r: sy * self.y_r,
            x_r: sx * self.x_r,
        }
    }

    /// The corner with the functions negated whose sign [`corner_potentials`] takes for the
    /// quadrant X < 0, Y < 0 (the odd ones in one coordinate, the two logarithms): its
    /// potentials are then those of the corner's own (signed) values, anywhere.
    pub(crate) fn presigned(&self) -> Self {
        Self {
            zy_x: -self.zy_x,
            zx_y: -self.zx_y,
            ly: -self.ly,
            lx: -self.lx,
            y_rr: -self.y_rr,
            x_rr: -self.x_rr,
            y_r: -self.y_r,
            x_r: -self.x_r,
            ..*self
        }
    }

    /// The same corner seen with x and y exchanged.
    fn swapped(&self) -> Self {
        Self {
            px: self.py,
            py: self.px,
            xy_x: self.xy_y,
            xy_y: self.xy_x,
            zy_x: self.zx_y,
            zx_y: self.zy_x,
            ly: self.lx,
            lx: self.ly,
            y_rr: self.x_rr,
            x_rr: self.y_rr,
            y_r: self.x_r,
            x_r: self.y_r,
            ..*self
        }
    }
}

/// The rectangle's corner sums of every corner function: corners `[c11, c21, c12, c22]`
/// (X₁Y₁, X₂Y₁, X₁Y₂, X₂Y₂), `Σ = c22 − c12 − c21 + c11`.
fn corner_sum(c: &[Corner; 4]) -> Corner {
    let f = |g: fn(&Corner) -> f64| g(&c[3]) - g(&c[2]) - g(&c[1]) + g(&c[0]);
    Corner {
        t: f(|k| k.t),
        tz: f(|k| k.tz),
        px: f(|k| k.px),
        py: f(|k| k.py),
        l: f(|k| k.l),
        inv_r: f(|k| k.inv_r),
        xy_x: f(|k| k.xy_x),
        xy_y: f(|k| k.xy_y),
        zy_x: f(|k| k.zy_x),
        zx_y: f(|k| k.zx_y),
        ly: f(|k| k.ly),
        lx: f(|k| k.lx),
        y_rr: f(|k| k.y_rr),
        x_rr: f(|k| k.x_rr),
        y_r: f(|k| k.y_r),
        x_r: f(|k| k.x_r),
    }
}

/// Stresses under a unit pressure, from the corner sums `s` at depth `z`.
fn pressure_stress(s: &Corner, z: f64, nu: f64) -> Stress6 {
    let h_zz = -s.t;
    let h_zzz = s.tz;
    let k = 0.5 / PI;
    [
        k * (2.0 * nu * h_zz - (1.0 - 2.0 * nu) * s.px + z * s.xy_x),
        k * (2.0 * nu * h_zz - (1.0 - 2.0 * nu) * s.py + z * s.xy_y),
        k * (h_zz - z * h_zzz),
        -k * ((1.0 - 2.0 * nu) * s.l + z * s.inv_r),
        -k * z * s.zy_x,
        -k * z * s.zx_y,
    ]
}

/// Stresses under a unit traction along x, from the corner sums `s` at depth `z`.
fn traction_x_stress(s: &Corner, z: f64, nu: f64) -> Stress6 {
    let f_xz = -s.ly;
    let f_yz = -s.lx;
    let f_zz = -s.t;
    let f_xxz = -s.xy_x;
    let f_xzz = s.zy_x;
    let f_xyz = s.inv_r;
    let f_xxx = s.y_rr - s.zy_x;
    let f_xyy = -s.y_rr;
    let f_xxy = -s.x_rr;
    let f1_xxx = s.ly - s.y_r;
    let f1_xyy = s.y_r;
    let f1_xxy = s.x_r;
    let k = 0.5 / PI;
    [
        k * ((2.0 + 2.0 * nu) * f_xz + 2.0 * nu * f1_xxx - z * f_xxx),
        k * (2.0 * nu * f_xz + 2.0 * nu * f1_xyy - z * f_xyy),
        -k * z * f_xzz,
        k * (f_yz + 2.0 * nu * f1_xxy - z * f_xxy),
        k * (f_zz - z * f_xxz),
        -k * z * f_xyz,
    ]
}

/// The stresses at depth `z` under the element whose corners (relative to the field point,
/// source minus field) are `corners`, per unit load: `[pressure, traction x, traction y]`.
pub(crate) fn element_stresses(corners: &[Corner; 4], z: f64, nu: f64) -> [Stress6; 3] {
    let s = corner_sum(corners);
    let p = pressure_stress(&s, z, nu);
    let qx = traction_x_stress(&s, z, nu);
    // traction along y: the x one with x and y exchanged (the corner order c21 ↔ c12 too)
    let sw = corner_sum(&[
        corners[0].swapped(),
        corners[2].swapped(),
        corners[1].swapped(),
        corners[3].swapped(),
    ]);
    let t = traction_x_stress(&sw, z, nu);
    let qy = [t[1], t[0], t[2], t[3], t[5], t[4]];
    [p, qx, qy]
}

/// The corner functions `c` combined into one lattice function per distinct kernel (the
/// order of [`super::lattice::DISTINCT`]): for an element whose four corners all lie in the
/// quadrant X < 0, Y < 0 (source minus field), each corner function there is its value at
/// (|X|, |Y|) (`c`) times the sign of its parity (`ln(Y + ρ)` at Y < 0 is
/// `ln(X² + z²) − ln(|Y| + ρ)`, whose first term cancels in the corner sum), so the
/// element's stresses are the corner sums of these combinations — [`pressure_stress`] and
/// [`traction_x_stress`] rewritten term by term.
#[inline]
pub(crate) fn corner_potentials(c: &Corner, z: f64, nu: f64) -> [f64; 15] {
    let k = 0.5 / PI;
    let (nu2, m2) = (2.0 * nu, 1.0 - 2.0 * nu);
    [
        // pressure: σxx, σyy, σzz, τxy, τxz, τyz
        k * (-nu2 * c.t - m2 * c.px + z * c.xy_x),
        k * (-nu2 * c.t - m2 * c.py + z * c.xy_y),
        k * (-c.t - z * c.tz),
        -k * (m2 * c.l + z * c.inv_r),
        k * z * c.zy_x,
        k * z * c.zx_y,
        // traction x: σxx, σyy, τxy, τxz, τyz
        k * (2.0 * c.ly + nu2 * c.y_r + z * c.y_rr - z * c.zy_x),
        k * (nu2 * c.ly - nu2 * c.y_r - z * c.y_rr),
        k * (c.lx - nu2 * c.x_r - z * c.x_rr),
        k * (-c.t + z * c.xy_x),
        -k * z * c.inv_r,
        // traction y: σxx, σyy, τxy, τyz
        k * (nu2 * c.lx - nu2 * c.x_r - z * c.x_rr),
        k * (2.0 * c.lx + nu2 * c.x_r + z * c.x_rr - z * c.zx_y),
        k * (c.ly - nu2 * c.y_r - z * c.y_rr),
        k * (-c.t + z * c.xy_y),
    ]
}

/// The stresses at (x, y, z) under uniform unit loads on the rectangle `[x1, x2] × [y1, y2]`
/// of the surface: `[pressure, traction x, traction y]`, each `[σxx, σyy, σzz, τxy, τxz, τyz]`
/// \[Pa per Pa\]. The field point must not lie on an edge's line (x ≠ x1, x2; y ≠ y1, y2).
pub fn rectangle_stresses(
    (x1, x2): (f64, f64),
    (y1, y2): (f64, f64),
    (x, y, z): (f64, f64, f64),
    poisson: f64,
) -> [Stress6; 3] {
    let c = |cx: f64, cy: f64| Corner::new(cx - x, cy - y, z);
    let corners = [c(x1, y1), c(x2, y1), c(x1, y2), c(x2, y2)];
    element_stresses(&corners, z, poisson)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Boussinesq's point load P (compressive) at the origin, z into the solid, tension
    /// positive: the stresses of his displacements `ux = P/(4πG) [xz/ρ³ − (1 − 2ν) x/(ρ(ρ + z))]`,
    /// `uz = P/(4πG) [z²/ρ³ + 2(1 − ν)/ρ]` (Johnson eq. 3.18).
    fn boussinesq(x: f64, y: f64, z: f64, nu: f64) -> Stress6 {
        let r2 = x * x + y * y;
        let rho = (r2 + z * z).sqrt();
        let k = 1.0 / (2.0 * PI);
        let a = (1.0 - 2.0 * nu) / r2;
        let b = 1.0 - z / rho;
        let rz = rho + z;
        [
            k * (a * (b * (x * x - y * y) / r2 + z * y * y / rho.powi(3))
                - 3.0 * z * x * x / rho.powi(5)),
            k * (a * (b * (y * y - x * x) / r2 + z * x * x / rho.powi(3))
                - 3.0 * z * y * y / rho.powi(5)),
            -3.0 * k * z.powi(3) / rho.powi(5),
            k * ((1.0 - 2.0 * nu) * x * y * (2.0 * rho + z) / (rho.powi(3) * rz * rz)
                - 3.0 * x * y * z / rho.powi(5)),
            -3.0 * k * x * z * z / rho.powi(5),
            -3.0 * k * y * z * z / rho.powi(5),
        ]
    }

    /// Gauss–Legendre 8-point rule on [−1, 1].
    const GL: [(f64, f64); 8] = [
        (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
        (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
        (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
        (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
        (0.183_434_642_495_649_8, 0.362_683_783_378_362),
        (0.525_532_409_916_329, 0.313_706_645_877_887_3),
        (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
        (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    ];

    #[test]
    fn pressure_on_a_rectangle_integrates_boussinesq() {
        // independent: Boussinesq's point-load stresses (Johnson 3.18) integrated over the
        // element by Gauss quadrature, at points where the integrand is smooth
        let nu = 0.3;
        let (x1, x2, y1, y2) = (-1e-3, 1e-3, -0.5e-3, 0.5e-3);
        for &(x, y, z) in &[
            (0.3e-3, 0.2e-3, 3e-3),
            (2.5e-3, -1.7e-3, 0.8e-3),
            (-4e-3, 1e-3, 0.4e-3),
        ] {
            let k = rectangle_stresses((x1, x2), (y1, y2), (x, y, z), nu)[0];
            let mut q = [0.0; 6];
            for &(u, wu) in &GL {
                for &(v, wv) in &GL {
                    for s in 0..4 {
                        // the element split in 2 × 2 for accuracy
                        let (hx, hy) = (0.25 * (x2 - x1), 0.25 * (y2 - y1));
                        let cx = x1 + hx * (1.0 + 2.0 * (s % 2) as f64);
                        let cy = y1 + hy * (1.0 + 2.0 * (s / 2) as f64);
                        let (xs, ys) = (cx + hx * u, cy + hy * v);
                        let b = boussinesq(x - xs, y - ys, z, nu);
                        for c in 0..6 {
                            q[c] += wu * wv * hx * hy * b[c];
                        }
                    }
                }
            }
            for c in 0..6 {
                assert!(
                    (k[c] - q[c]).abs() < 1e-6,
                    "component {c} at {x},{y},{z}: {} vs {}",
                    k[c],
                    q[c]
                );
            }
        }
    }

    #[test]
    fn surface_tractions_are_the_loads() {
        // just below the surface inside the element: σzz = −p, τxz = −qx, τyz = −qy (the
        // traction on the outer normal −z); outside: zero
        let nu = 0.28;
        let z = 1e-9;
        let inside = rectangle_stresses((-1.0, 1.0), (-1.0, 1.0), (0.2, -0.3, z), nu);
        assert!((inside[0][2] + 1.0).abs() < 1e-6, "{}", inside[0][2]);
        assert!(inside[0][4].abs() < 1e-6 && inside[0][5].abs() < 1e-6);
        assert!((inside[1][4] + 1.0).abs() < 1e-6, "{}", inside[1][4]);
        assert!(inside[1][2].abs() < 1e-6 && inside[1][5].abs() < 1e-6);
        assert!((inside[2][5] + 1.0).abs() < 1e-6, "{}", inside[2][5]);
        let outside = rectangle_stresses((-1.0, 1.0), (-1.0, 1.0), (1.5, 0.3, z), nu);
        for (l, o) in outside.iter().enumerate() {
            for c in [2, 4, 5] {
                assert!(o[c].abs() < 1e-6, "{l} {c} {}", o[c]);
            }
        }
    }

    #[test]
    fn every_load_is_in_equilibrium() {
        // ∂σxj/∂xj = 0 for j = x, y, z, by central differences, all three loads; this ties
        // every component of the traction kernels (no closed form of ours used)
        let nu = 0.3;
        let h = 2e-7;
        let at = |x: f64, y: f64, z: f64| {
            rectangle_stresses((-1e-3, 2e-3), (-1e-3, 0.5e-3), (x, y, z), nu)
        };
        for &(x, y, z) in &[
            (0.4e-3, 0.1e-3, 0.7e-3),
            (3e-3, -2e-3, 0.3e-3),
            (-0.2e-3, 1.1e-3, 2e-3),
        ] {
            let (xp, xm) = (at(x + h, y, z), at(x - h, y, z));
            let (yp, ym) = (at(x, y + h, z), at(x, y - h, z));
            let (zp, zm) = (at(x, y, z + h), at(x, y, z - h));
            for l in 0..3 {
                let d =
                    |p: &[Stress6; 3], m: &[Stress6; 3], c: usize| (p[l][c] - m[l][c]) / (2.0 * h);
                // each equation's three terms, their sum against their sizes
                let eqs = [
                    [d(&xp, &xm, 0), d(&yp, &ym, 3), d(&zp, &zm, 4)],
                    [d(&xp, &xm, 3), d(&yp, &ym, 1), d(&zp, &zm, 5)],
                    [d(&xp, &xm, 4), d(&yp, &ym, 5), d(&zp, &zm, 2)],
                ];
                for t in eqs {
                    let (e, scale) = (t[0] + t[1] + t[2], t[0].abs() + t[1].abs() + t[2].abs());
                    assert!(
                        e.abs() < 1e-5 * scale,
                        "load {l} at {x},{y},{z}: {e} ({t:?})"
                    );
                }
            }
        }
    }

    #[test]
    fn the_arcs_are_their_closed_forms() {
        // py is taken as t − px: against its own closed form, all four quadrants, z = 0 too
        for &(x, y, z) in &[
            (0.7, 1.3, 0.3),
            (-0.7, 1.3, 0.0),
            (25.5, -0.5, 0.1),
            (-0.5, -40.5, 2.0),
            (3.5, 3.5, 1e-3),
        ] {
            let c = Corner::new(x, y, z);
            let rho = (x * x + y * y + z * z).sqrt();
            let rmz = (x * x + y * y) / (rho + z);
            let py = (x * y * rmz).atan2(y * y * rho + z * x * x);
            assert!((c.py - py).abs() < 1e-15, "{} vs {py} at {x},{y},{z}", c.py);
            // and t, px by atan of the quotients: their atan2 forms
            let t = (x * y).atan2(z * rho);
            let px = (x * y * rmz).atan2(x * x * rho + z * y * y);
            assert!((c.t - t).abs() < 1e-15 && (c.px - px).abs() < 1e-15);
        }
    }

    #[test]
    fn signed_corners_equal_direct_ones() {
        let z = 0.3;
        for &(x, y) in &[(0.7, 1.3), (-0.7, 1.3), (0.7, -1.3), (-0.7, -1.3)] {
            let d = Corner::new(x, y, z);
            let base = Corner::new(f64::abs(x), f64::abs(y), z);
            let s = base.signed(
                x.signum(),
                y.signum(),
                (x * x + z * z).ln(),
                (y * y + z * z).ln(),
            );
            let v = |c: &Corner| {
                [
                    c.t, c.tz, c.px, c.py, c.l, c.inv_r, c.xy_x, c.xy_y, c.zy_x, c.zx_y, c.ly,
                    c.lx, c.y_rr, c.x_rr, c.y_r, c.x_r,
                ]
            };
            for (a, b) in v(&d).iter().zip(v(&s)) {
                assert!((a - b).abs() < 1e-14, "{a} vs {b} at {x},{y}");
            }
        }
    }
}
