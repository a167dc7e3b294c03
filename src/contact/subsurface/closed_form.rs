//! Closed-form Hertz stress fields: the circular contact on its axis (Johnson, Contact
//! Mechanics, eq. 3.45) and the line contact under pressure and a full-slip traction
//! (McEwen 1949; Johnson §7.3), both tension positive, z into the solid.

use super::Stress6;

/// Stresses on the axis of a frictionless Hertz circular contact at depth `z_over_a` (in
/// contact radii), per unit peak pressure: `(σr = σθ, σz)`.
pub fn circular_axis(z_over_a: f64, poisson: f64) -> (f64, f64) {
    let z = z_over_a.max(0.0);
    let sz = -1.0 / (1.0 + z * z);
    let atan_term = if z == 0.0 { 0.0 } else { z * (1.0 / z).atan() };
    let sr = -(1.0 + poisson) * (1.0 - atan_term) + 0.5 / (1.0 + z * z);
    (sr, sz)
}

/// Von Mises stress on the axis of a frictionless Hertz circular contact, per unit peak
/// pressure (|σr − σz|: σr = σθ there).
pub fn circular_axis_von_mises(z_over_a: f64, poisson: f64) -> f64 {
    let (sr, sz) = circular_axis(z_over_a, poisson);
    (sr - sz).abs()
}

/// The largest of `f` on `[lo, hi]` (one maximum) by golden sections: `(x, f(x))`.
pub fn golden_max(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> (f64, f64) {
    golden_max_to(f, lo, hi, 1e-12)
}

/// [`golden_max`] until the bracket is narrower than `tol` (relative to 1 + |x|).
pub fn golden_max_to(f: impl Fn(f64) -> f64, lo: f64, hi: f64, tol: f64) -> (f64, f64) {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo, hi);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..200 {
        if (b - a).abs() < tol * (1.0 + a.abs()) {
            break;
        }
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    let x = 0.5 * (a + b);
    (x, f(x))
}

/// Stresses of the Hertz line contact (plane strain) at `(x, z)` in half-widths, per unit
/// peak pressure: the pressure `√(1 − x²)` and the traction `traction_coefficient · p` on
/// the body along +x (full slip), `[σxx, σyy, σzz, τxy, τxz, τyz]` (σyy = ν(σxx + σzz)).
pub fn line_contact(x: f64, z: f64, traction_coefficient: f64, poisson: f64) -> Stress6 {
    let z = z.max(0.0);
    let w = 1.0 - x * x + z * z;
    let root = (w * w + 4.0 * x * x * z * z).sqrt();
    let m = (0.5 * (root + w)).max(0.0).sqrt();
    let n = (0.5 * (root - w)).max(0.0).sqrt() * if x < 0.0 { -1.0 } else { 1.0 };
    let (m2, n2, z2) = (m * m, n * n, z * z);
    let d = m2 + n2;
    let (f1, f2, f3) = if d > 0.0 {
        ((z2 + n2) / d, (m2 - z2) / d, (z2 - m2) / d)
    } else {
        (0.0, 0.0, 0.0)
    };
    // McEwen's expressions as Johnson prints them (§7.3) hold for a traction along −x with
    // the opposite sign of τxz; here: the traction along +x on the body and τxz = σ_xz with
    // z into it (so that the surface traction is −τxz, as in the grid's kernels)
    let sx_p = -(m * (1.0 + f1) - 2.0 * z);
    let sz_p = -m * (1.0 - f1);
    let txz_p = -n * f2;
    let q = traction_coefficient;
    let sx_q = q * (n * (2.0 - f3) - 2.0 * x);
    let sz_q = -q * n * f2;
    let txz_q = -q * (m * (1.0 + f1) - 2.0 * z);
    let (sx, sz) = (sx_p + sx_q, sz_p + sz_q);
    [sx, poisson * (sx + sz), sz, 0.0, txz_p + txz_q, 0.0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn surface_values() {
        // the centre of the circle: σz = −p0, σr = −(1 + 2ν)/2 p0
        let (sr, sz) = circular_axis(0.0, 0.3);
        assert!((sz + 1.0).abs() < 1e-15 && (sr + 0.8).abs() < 1e-15);
        // the line contact's surface: σx = σz = −p, τxz = −μ p, σx gains −2 μ x (compressed
        // ahead of the traction's direction)
        let s = line_contact(0.6, 0.0, 0.25, 0.3);
        assert!((s[2] + 0.8).abs() < 1e-12 && (s[0] - (-0.8 - 2.0 * 0.25 * 0.6)).abs() < 1e-12);
        assert!((s[4] + 0.25 * 0.8).abs() < 1e-12);
        // outside the strip the surface is free
        let o = line_contact(1.4, 0.0, 0.3, 0.3);
        assert!(o[2].abs() < 1e-12 && o[4].abs() < 1e-12);
    }

    #[test]
    fn line_contact_is_in_equilibrium() {
        // ∂σx/∂x + ∂τxz/∂z = 0 and ∂τxz/∂x + ∂σz/∂z = 0 for the pressure and the traction
        // apart (this fixes the signs of every term independently of any solver)
        let h = 1e-6;
        for mu in [0.0, 1.0] {
            let f = |x: f64, z: f64| {
                let s = line_contact(x, z, mu, 0.3);
                if mu == 0.0 {
                    s
                } else {
                    let p = line_contact(x, z, 0.0, 0.3);
                    std::array::from_fn(|c| s[c] - p[c])
                }
            };
            for &(x, z) in &[(0.3, 0.4), (-0.7, 0.2), (1.4, 0.5), (-1.2, 1.1)] {
                let dx = |c: usize| (f(x + h, z)[c] - f(x - h, z)[c]) / (2.0 * h);
                let dz = |c: usize| (f(x, z + h)[c] - f(x, z - h)[c]) / (2.0 * h);
                assert!(
                    (dx(0) + dz(4)).abs() < 1e-6,
                    "μ {mu} x: {} {}",
                    dx(0),
                    dz(4)
                );
                assert!(
                    (dx(4) + dz(2)).abs() < 1e-6,
                    "μ {mu} z: {} {}",
                    dx(4),
                    dz(2)
                );
            }
        }
    }

    #[test]
    fn line_contact_axis_is_the_known_closed_form() {
        // σz = −1/√(1 + z²), σx = −[(1 + 2z²)/√(1 + z²) − 2z] on x = 0 (Johnson eq. 7.?)
        for z in [0.2, 0.5, 0.78, 1.5] {
            let s = line_contact(0.0, z, 0.0, 0.3);
            let r = (1.0 + z * z).sqrt();
            assert!((s[2] + 1.0 / r).abs() < 1e-12);
            assert!((s[0] + ((1.0 + 2.0 * z * z) / r - 2.0 * z)).abs() < 1e-12);
        }
    }

    #[test]
    fn golden_finds_a_maximum() {
        let (x, f) = golden_max(|x| -(x - 0.3).powi(2) + 2.0, 0.0, 1.0);
        assert!((x - 0.3).abs() < 1e-6 && (f - 2.0).abs() < 1e-12);
    }
}
