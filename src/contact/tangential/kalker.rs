//! Tangential contact: Kalker's linear creep theory, saturated by Coulomb friction with the
//! Shen–Hedrick–Elkins formula.
//!
//! With `c = √(ab)` (a in the rolling direction), `G` the shear modulus and creepages
//! `νx, νy` [–] and spin `φ` [1/m] (velocity of the wheel relative to the rail at the contact
//! point over the rolling speed; spin: relative angular velocity about the contact normal over
//! the rolling speed), Kalker's linear theory gives the forces on the wheel
//!
//! ```text
//! Fx = −G c² C11 νx
//! Fy = −G c² C22 νy − G c³ C23 φ
//! Mz =  G c³ C23 νy − G c⁴ C33 φ
//! ```
//!
//! The coefficients are Kalker's (1990, *Three-dimensional elastic bodies in rolling contact*,
//! table E.3) against a/b, interpolated by a natural cubic spline in ln(a/b) and linearly in
//! Poisson's ratio ν. Kalker's C33 is used at ν = 0.25 for every ν. Outside 0.1 ≤ a/b ≤ 10 the
//! end values are used.
//!
//! **Saturation** (Shen, Hedrick & Elkins 1983): with `F = |(Fx, Fy)|` and `β = F/(μN)`, the
//! forces and the spin moment are scaled by `F'/F`, where
//! `F' = μN (β − β²/3 + β³/27)` for β ≤ 3 and `F' = μN` beyond.

use super::Creepages;
use crate::profile::curve::Spline;

/// Nodes of Kalker's table: a/b.
pub const A_OVER_B: [f64; 19] = [
    0.1,
    0.2,
    0.3,
    0.4,
    0.5,
    0.6,
    0.7,
    0.8,
    0.9,
    1.0,
    1.0 / 0.9,
    1.25,
    1.0 / 0.7,
    1.0 / 0.6,
    2.0,
    2.5,
    1.0 / 0.3,
    5.0,
    10.0,
];
/// C11 for ν = 0, 0.25, 0.5.
pub const C11: [[f64; 19]; 3] = [
    [
        2.51, 2.59, 2.68, 2.78, 2.88, 2.98, 3.09, 3.19, 3.29, 3.40, 3.51, 3.65, 3.82, 4.06, 4.37,
        4.84, 5.57, 6.96, 10.7,
    ],
    [
        3.31, 3.37, 3.44, 3.53, 3.62, 3.72, 3.81, 3.91, 4.01, 4.12, 4.22, 4.36, 4.54, 4.78, 5.10,
        5.57, 6.34, 7.78, 11.7,
    ],
    [
        4.85, 4.81, 4.80, 4.82, 4.83, 4.91, 4.97, 5.05, 5.12, 5.20, 5.30, 5.42, 5.58, 5.80, 6.11,
        6.57, 7.34, 8.82, 12.9,
    ],
];
/// C22 for ν = 0, 0.25, 0.5.
#[allow(clippy::approx_constant)] // 3.14 is a table value, not π
pub const C22: [[f64; 19]; 3] = [
    [
        2.51, 2.59, 2.68, 2.78, 2.88, 2.98, 3.09, 3.19, 3.29, 3.40, 3.51, 3.65, 3.82, 4.06, 4.37,
        4.84, 5.57, 6.96, 10.7,
    ],
    [
        2.52, 2.63, 2.75, 2.88, 3.01, 3.14, 3.28, 3.41, 3.54, 3.67, 3.81, 3.99, 4.21, 4.50, 4.90,
        5.48, 6.40, 8.14, 12.8,
    ],
    [
        2.53, 2.66, 2.81, 2.98, 3.14, 3.31, 3.48, 3.65, 3.82, 3.98, 4.16, 4.39, 4.67, 5.04, 5.56,
        6.31, 7.51, 9.79, 16.0,
    ],
];
/// C23 for ν = 0, 0.25, 0.5 (C23 at a/b = 0.8, ν = 0.25 is 1.25; some copies print 1.15).
pub const C23: [[f64; 19]; 3] = [
    [
        0.334, 0.483, 0.607, 0.720, 0.827, 0.930, 1.03, 1.13, 1.23, 1.33, 1.44, 1.58, 1.76, 2.01,
        2.35, 2.88, 3.79, 5.72, 12.2,
    ],
    [
        0.473, 0.603, 0.715, 0.823, 0.929, 1.03, 1.14, 1.25, 1.36, 1.47, 1.59, 1.75, 1.95, 2.23,
        2.62, 3.24, 4.32, 6.63, 14.6,
    ],
    [
        0.731, 0.809, 0.889, 0.977, 1.07, 1.18, 1.29, 1.40, 1.51, 1.63, 1.77, 1.94, 2.18, 2.50,
        2.96, 3.70, 5.01, 7.89, 18.0,
    ],
];
/// C33 for ν = 0.25.
pub const C33: [f64; 19] = [
    8.28, 4.27, 2.96, 2.32, 1.93, 1.68, 1.50, 1.37, 1.27, 1.19, 1.11, 1.04, 0.965, 0.892, 0.819,
    0.747, 0.674, 0.601, 0.526,
];

/// Kalker's four coefficients at one a/b and ν.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct KalkerCoefficients {
    /// Longitudinal.
    pub c11: f64,
    /// Lateral.
    pub c22: f64,
    /// Lateral–spin coupling.
    pub c23: f64,
    /// Spin.
    pub c33: f64,
}

/// The splines of Kalker's coefficients for one ν: c11, c22, c23 each at the two tabulated
/// ν either side of it, and c33 (independent of ν), with the weight of the upper ν.
struct KalkerSplines {
    t: f64,
    c11: [Spline; 2],
    c22: [Spline; 2],
    c23: [Spline; 2],
    c33: Spline,
}

impl KalkerSplines {
    fn new(nu: f64) -> Self {
        let xs = ln_nodes();
        let nu = nu.clamp(0.0, 0.5);
        let (j, t) = if nu <= 0.25 {
            (0, nu / 0.25)
        } else {
            (1, (nu - 0.25) / 0.25)
        };
        let pair = |tab: &[[f64; 19]; 3]| {
            [
                Spline::natural(&xs, &tab[j]),
                Spline::natural(&xs, &tab[j + 1]),
            ]
        };
        Self {
            t,
            c11: pair(&C11),
            c22: pair(&C22),
            c23: pair(&C23),
            c33: Spline::natural(&xs, &C33),
        }
    }

    /// The coefficients at `a_over_b`.
    fn at(&self, a_over_b: f64) -> KalkerCoefficients {
        let x = a_over_b.max(1e-12).ln();
        let t = self.t;
        let mix = |s: &[Spline; 2]| (1.0 - t) * s[0].at_clamped(x) + t * s[1].at_clamped(x);
        KalkerCoefficients {
            c11: mix(&self.c11),
            c22: mix(&self.c22),
            c23: mix(&self.c23),
            c33: self.c33.at_clamped(x),
        }
    }
}

fn ln_nodes() -> [f64; 19] {
    A_OVER_B.map(f64::ln)
}

/// Kalker's coefficients at `a_over_b` (rolling over lateral semi-axis) and Poisson's ratio
/// `nu` in [0, 0.5].
pub fn coefficients(a_over_b: f64, nu: f64) -> KalkerCoefficients {
    KalkerSplines::new(nu).at(a_over_b)
}

/// Kalker's coefficients for one ν, pre-tabulated in ln(a/b) for the time loop.
#[derive(Clone, Debug, PartialEq)]
pub struct KalkerTable {
    nu: f64,
    x0: f64,
    inv_dx: f64,
    values: Vec<KalkerCoefficients>,
}

impl KalkerTable {
    /// Tabulates the coefficients for Poisson's ratio `nu` on 2001 points in ln(a/b).
    pub fn new(nu: f64) -> Self {
        let (x0, x1) = (0.1f64.ln(), 10.0f64.ln());
        let n = 2000;
        // the splines once, not at each of the 2001 points
        let splines = KalkerSplines::new(nu);
        let values = (0..=n)
            .map(|i| splines.at((x0 + (x1 - x0) * i as f64 / n as f64).exp()))
            .collect();
        KalkerTable {
            nu,
            x0,
            inv_dx: n as f64 / (x1 - x0),
            values,
        }
    }

    /// Poisson's ratio of this table.
    pub fn poisson(&self) -> f64 {
        self.nu
    }

    /// Coefficients at `a_over_b` (linear between the 2001 points; clamped outside [0.1, 10]).
    #[inline]
    pub fn at(&self, a_over_b: f64) -> KalkerCoefficients {
        self.at_ln(a_over_b.max(1e-12).ln())
    }

    /// Coefficients at `ln(a/b)`.
    #[inline]
    pub fn at_ln(&self, ln_a_over_b: f64) -> KalkerCoefficients {
        let u = ((ln_a_over_b - self.x0) * self.inv_dx).clamp(0.0, (self.values.len() - 1) as f64);
        let i = (u as usize).min(self.values.len() - 2);
        let t = u - i as f64;
        let (p, q) = (self.values[i], self.values[i + 1]);
        let l = |a: f64, b: f64| a + t * (b - a);
        KalkerCoefficients {
            c11: l(p.c11, q.c11),
            c22: l(p.c22, q.c22),
            c23: l(p.c23, q.c23),
            c33: l(p.c33, q.c33),
        }
    }
}

/// Creep forces on the wheel in the contact frame (x rolling, y lateral, z normal).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct CreepForces {
    /// Longitudinal force \[N\].
    pub fx_n: f64,
    /// Lateral force \[N\].
    pub fy_n: f64,
    /// Spin moment about the contact normal [N·m].
    pub mz_nm: f64,
    /// Saturation factor applied (1 = linear).
    pub saturation: f64,
}

/// Linear Kalker forces for the creepages `c`, shear modulus `g` \[Pa\], semi-axes `a`, `b`
/// \[m\], saturated with friction `mu` at normal force `n` \[N\].
pub fn creep_forces(
    k: &KalkerCoefficients,
    g: f64,
    a: f64,
    b: f64,
    c: &Creepages,
    mu: f64,
    n: f64,
) -> CreepForces {
    let (nu_x, nu_y, phi) = (c.longitudinal, c.lateral, c.spin_1pm);
    if !(n > 0.0 && a > 0.0 && b > 0.0) {
        return CreepForces {
            saturation: 1.0,
            ..Default::default()
        };
    }
    let c2 = a * b;
    let c1 = c2.sqrt();
    let fx = -g * c2 * k.c11 * nu_x;
    let fy = -g * c2 * k.c22 * nu_y - g * c2 * c1 * k.c23 * phi;
    let mz = g * c2 * c1 * k.c23 * nu_y - g * c2 * c2 * k.c33 * phi;
    let f = (fx * fx + fy * fy).sqrt();
    let limit = mu * n;
    let scale = if f <= 0.0 || limit <= 0.0 {
        if limit <= 0.0 {
            0.0
        } else {
            1.0
        }
    } else {
        let beta = f / limit;
        let fs = if beta <= 3.0 {
            limit * (beta - beta * beta / 3.0 + beta * beta * beta / 27.0)
        } else {
            limit
        };
        fs / f
    };
    CreepForces {
        fx_n: fx * scale,
        fy_n: fy * scale,
        mz_nm: mz * scale,
        saturation: scale,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cr(longitudinal: f64, lateral: f64, spin_1pm: f64) -> Creepages {
        Creepages {
            longitudinal,
            lateral,
            spin_1pm,
        }
    }

    #[test]
    fn interpolation_passes_through_the_nodes() {
        for (i, &g) in A_OVER_B.iter().enumerate() {
            for (j, nu) in [0.0, 0.25, 0.5].into_iter().enumerate() {
                let c = coefficients(g, nu);
                assert!(
                    (c.c11 - C11[j][i]).abs() < 1e-12
                        && (c.c22 - C22[j][i]).abs() < 1e-12
                        && (c.c23 - C23[j][i]).abs() < 1e-12
                );
            }
            assert!((coefficients(g, 0.25).c33 - C33[i]).abs() < 1e-12);
        }
        // the table of the time loop agrees with the spline to 0.1 %
        let t = KalkerTable::new(0.28);
        for g in [0.13, 0.77, 1.0, 2.2, 7.7] {
            let (p, q) = (t.at(g), coefficients(g, 0.28));
            assert!((p.c11 / q.c11 - 1.0).abs() < 1e-3 && (p.c23 / q.c23 - 1.0).abs() < 1e-3);
        }
    }

    #[test]
    fn circular_contact_symmetry() {
        // ν = 0: C11 = C22 (Kalker)
        let c = coefficients(1.0, 0.0);
        assert!((c.c11 - c.c22).abs() < 1e-12);
    }

    #[test]
    fn saturation_is_shen_hedrick_elkins() {
        let k = coefficients(1.0, 0.25);
        let (g, a, b, mu, n) = (8e10, 6e-3, 6e-3, 0.3, 1e5);
        // small creepage: linear
        let f = creep_forces(&k, g, a, b, &cr(1e-6, 0.0, 0.0), mu, n);
        assert!((f.fx_n / (-g * a * b * k.c11 * 1e-6) - 1.0).abs() < 1e-3);
        // large: approaches μN and never exceeds it
        let f = creep_forces(&k, g, a, b, &cr(0.1, 0.0, 0.0), mu, n);
        assert!((f.fx_n.abs() - mu * n).abs() < 1e-9);
        for nux in [1e-4, 1e-3, 3e-3, 1e-2] {
            let f = creep_forces(&k, g, a, b, &cr(nux, 0.0, 0.0), mu, n);
            assert!(f.fx_n.abs() <= mu * n + 1e-9);
        }
        // no load, no force
        let f = creep_forces(&k, g, 0.0, 0.0, &cr(0.1, 0.1, 1.0), mu, 0.0);
        assert_eq!((f.fx_n, f.fy_n, f.mz_nm), (0.0, 0.0, 0.0));
    }
}
