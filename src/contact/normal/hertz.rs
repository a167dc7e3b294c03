//! Hertz's normal contact of two bodies with relative curvatures A (rolling direction) and B
//! (lateral), solved with complete elliptic integrals.
//!
//! With `gap = A x² + B y²`, semi-axes `a` (along x) and `b`, `e² = 1 − (minor/major)²`, and
//! `E*` the contact modulus (`1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂`), Hertz's solution is
//! (Johnson, *Contact Mechanics*, §4.2, for the major axis along the smaller curvature):
//!
//! ```text
//! A_min = (p₀/E*) (b/a²) (K(e) − E(e)) / e²
//! B_max = (p₀/E*) (b/a²) ((a²/b²) E(e) − K(e)) / e²
//! δ     = (p₀/E*) b K(e),        p₀ = 3N / (2π a b)
//! ```
//!
//! so the curvature ratio fixes `e`, and `a ∝ N^{1/3}`, `δ ∝ N^{2/3}`: `N = K_H δ^{3/2}`.
//! `e` is found once per ratio from the exact integrals (AGM) and tabulated in `ln(B/A)` for
//! speed; the classic printed m, n tables are not used.

use std::f64::consts::PI;
use std::sync::OnceLock;

/// Complete elliptic integrals of the first and second kind, K(m) and E(m), of parameter
/// `m = e²` in [0, 1), by the arithmetic–geometric mean. Also returns `S = 1 − E/K`, computed
/// without cancellation (`K − E = K S`).
pub fn elliptic_ke(m: f64) -> (f64, f64, f64) {
    let mut a = 1.0f64;
    let mut b = (1.0 - m).sqrt();
    let mut c2 = m; // c_n²
    let mut pow = 0.5; // 2^{n-1}
    let mut s = pow * c2;
    for _ in 0..40 {
        let an = 0.5 * (a + b);
        let bn = (a * b).sqrt();
        let cn = 0.5 * (a - b);
        a = an;
        b = bn;
        c2 = cn * cn;
        pow *= 2.0;
        s += pow * c2;
        if c2 < 1e-34 {
            break;
        }
    }
    let k = PI / (2.0 * a);
    (k, k * (1.0 - s), s)
}

/// Curvature ratio `B/A ≥ 1` of an ellipse with parameter `m = 1 − (minor/major)²`.
fn ratio_of(m: f64) -> f64 {
    let (_, _, s) = elliptic_ke(m);
    (m - s) / ((1.0 - m) * s)
}

/// Parameter m for a curvature ratio ρ ≥ 1, by bisection on the exact relation.
pub fn eccentricity_parameter(rho: f64) -> f64 {
    if rho <= 1.0 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0f64, 1.0 - 1e-15);
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if ratio_of(mid.max(1e-300)) < rho {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-16 {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// Dimensionless factors of one curvature ratio.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Factors {
    /// (K S / m)^{1/3}
    f_major: f64,
    /// minor / major
    k: f64,
    /// K(e)
    big_k: f64,
    /// ln(minor / major)
    ln_k: f64,
}

/// The curvature ratio of parameter `m` (0 < m < 1) and its derivative, both from one
/// evaluation of K and E: with dK/dm = K (m − s) / (2m (1 − m)) and dE/dm = −K s / (2m)
/// (s = 1 − E/K), ds/dm = s / (2m) + (1 − s)(m − s) / (2m (1 − m)).
fn ratio_and_slope(m: f64) -> (f64, f64) {
    let (_, _, s) = elliptic_ke(m);
    let q = 1.0 - m;
    let ds = s / (2.0 * m) + (1.0 - s) * (m - s) / (2.0 * m * q);
    // ratio = (m − s) / ((1 − m) s)
    let (num, den) = (m - s, q * s);
    let slope = ((1.0 - ds) * den - num * (q * ds - s)) / (den * den);
    (num / den, slope)
}

/// The parameter m of curvature ratio `rho` by safeguarded Newton from `guess` (a neighbour's
/// m) with the exact slope ([`ratio_and_slope`]): the table's nodes follow each other closely,
/// so three or four steps replace the bisection's 64. Falls back to the bisection if it does
/// not settle.
fn eccentricity_parameter_near(rho: f64, guess: f64) -> f64 {
    if rho <= 1.0 {
        return 0.0;
    }
    newton_near(rho, guess).map_or_else(|| eccentricity_parameter(rho), |(m, _)| m)
}

/// [`eccentricity_parameter_near`]'s Newton steps for `rho` > 1: the parameter and the number
/// of evaluations, `None` if it does not settle in 40.
fn newton_near(rho: f64, guess: f64) -> Option<(f64, usize)> {
    let (mut lo, mut hi) = (0.0f64, 1.0 - 1e-15);
    let mut m = guess.clamp(1e-12, hi);
    for evaluations in 1..=40 {
        let (r, slope) = ratio_and_slope(m);
        let f = r - rho;
        // the ratio is exact to a few rounding errors: there m cannot be told from the root
        // (without this the last steps swap two neighbouring values of m)
        if f.abs() <= 4.0 * f64::EPSILON * rho {
            return Some((m, evaluations));
        }
        if f < 0.0 {
            lo = m;
        } else {
            hi = m;
        }
        // settled to a few units in the last place of m: the step (tested before the
        // safeguard, which would turn a settled step onto the bracket's end into a bisection
        // step) or the bracket
        let ulps = (4.0 * f64::EPSILON * m).max(2e-16);
        let step = f / slope;
        if step.abs() <= ulps || hi - lo <= ulps {
            return Some((m - step, evaluations));
        }
        let mut next = m - step;
        if !(next > lo && next < hi && next.is_finite()) {
            next = 0.5 * (lo + hi);
        }
        m = next;
    }
    None
}

fn factors_exact(rho: f64) -> Factors {
    factors_at(rho, eccentricity_parameter(rho))
}

/// The factors of curvature ratio `rho` at its parameter `m`.
fn factors_at(_rho: f64, m: f64) -> Factors {
    let m = m.max(1e-14);
    let (big_k, _, s) = elliptic_ke(m);
    Factors {
        f_major: (big_k * s / m).cbrt(),
        k: (1.0 - m).sqrt(),
        big_k,
        ln_k: 0.5 * (1.0 - m).ln(),
    }
}

const TABLE_MAX_LN: f64 = 9.210_340_371_976_184; // ln 1e4
const TABLE_N: usize = 4096;

fn table() -> &'static Vec<Factors> {
    static T: OnceLock<Vec<Factors>> = OnceLock::new();
    T.get_or_init(|| {
        // each node's m from its neighbour's by Newton (the exact relation, solved to the last
        // bits: the table is the bisection's to its own precision, a unit test checks)
        let mut m = 0.0;
        (0..=TABLE_N)
            .map(|i| {
                let rho = (TABLE_MAX_LN * i as f64 / TABLE_N as f64).exp();
                m = eccentricity_parameter_near(rho, m);
                factors_at(rho, m)
            })
            .collect()
    })
}

fn factors(rho: f64) -> Factors {
    let u = (rho.max(1.0).ln() / TABLE_MAX_LN * TABLE_N as f64).min(TABLE_N as f64);
    let i = (u as usize).min(TABLE_N - 1);
    let t = u - i as f64;
    let (p, q) = (table()[i], table()[i + 1]);
    Factors {
        f_major: p.f_major + t * (q.f_major - p.f_major),
        k: p.k + t * (q.k - p.k),
        big_k: p.big_k + t * (q.big_k - p.big_k),
        ln_k: p.ln_k + t * (q.ln_k - p.ln_k),
    }
}

/// Largest curvature ratio handled; larger ratios (near-conformal contact) are clamped to it.
pub const MAX_CURVATURE_RATIO: f64 = 1e4;

/// Geometry of a Hertzian contact: relative curvatures and the contact modulus.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HertzGeometry {
    /// Relative curvature in the rolling direction, `A = ½(1/R_1x + 1/R_2x)` [1/m].
    pub a_curv: f64,
    /// Relative curvature in the lateral direction, `B = ½(1/R_1y + 1/R_2y)` [1/m].
    pub b_curv: f64,
    /// Contact modulus `E*` \[Pa\].
    pub e_star_pa: f64,
}

/// A Hertzian contact at a given load.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct HertzContact {
    /// Normal force \[N\].
    pub normal_force_n: f64,
    /// Semi-axis in the rolling direction \[m\].
    pub a_m: f64,
    /// Lateral semi-axis \[m\].
    pub b_m: f64,
    /// Approach \[m\].
    pub approach_m: f64,
    /// Peak pressure `3N/(2πab)` \[Pa\].
    pub p0_pa: f64,
    /// ln(a/b), kept for the creep coefficients' table.
    #[serde(skip)]
    pub ln_a_over_b: f64,
}

impl HertzContact {
    /// No contact (approach `delta` ≤ 0, kept as 0).
    fn none(delta: f64, ln_a_over_b: f64) -> HertzContact {
        HertzContact {
            normal_force_n: 0.0,
            a_m: 0.0,
            b_m: 0.0,
            approach_m: delta.max(0.0),
            p0_pa: 0.0,
            ln_a_over_b,
        }
    }

    /// The same contact at another approach `delta` \[m\] (a, b ∝ δ^½, N ∝ δ^{3/2}, p₀ ∝ δ^½),
    /// without evaluating the elliptic integrals again; needs a positive approach here.
    pub fn at_approach(&self, delta: f64) -> HertzContact {
        if !(delta > 0.0 && self.approach_m > 0.0) {
            return HertzContact::none(delta, self.ln_a_over_b);
        }
        let c = (delta / self.approach_m).sqrt();
        HertzContact {
            normal_force_n: self.normal_force_n * c * c * c,
            a_m: self.a_m * c,
            b_m: self.b_m * c,
            approach_m: delta,
            p0_pa: self.p0_pa * c,
            ln_a_over_b: self.ln_a_over_b,
        }
    }
}

impl HertzGeometry {
    /// Contact modulus of two bodies of the same material: `E/(2(1−ν²))`.
    pub fn e_star(youngs_pa: f64, poisson: f64) -> f64 {
        youngs_pa / (2.0 * (1.0 - poisson * poisson))
    }

    /// The curvatures with B clamped so that the ratio stays within [`MAX_CURVATURE_RATIO`]
    /// (both must be positive for a Hertzian contact; a non-positive value is raised to the
    /// other divided by that ratio).
    fn clamped(&self) -> (f64, f64) {
        let (a, b) = (self.a_curv, self.b_curv);
        let top = a.max(b).max(1e-12);
        let floor = top / MAX_CURVATURE_RATIO;
        (a.max(floor), b.max(floor))
    }

    /// Semi-axes (rolling, lateral) per unit load^{1/3}, and the approach per unit load^{2/3}.
    fn unit(&self) -> (f64, f64, f64, f64) {
        let (a, b) = self.clamped();
        let (small, big) = if a <= b { (a, b) } else { (b, a) };
        let f = factors(big / small);
        let major = f.f_major * (3.0 / (2.0 * PI * self.e_star_pa * small)).cbrt();
        let minor = f.k * major;
        let approach = 3.0 * f.big_k / (2.0 * PI * self.e_star_pa * major);
        if a <= b {
            (major, minor, approach, -f.ln_k)
        } else {
            (minor, major, approach, f.ln_k)
        }
    }

    /// The contact under normal force `n` \[N\] (zero force gives zero size).
    pub fn at_load(&self, n: f64) -> HertzContact {
        let n = n.max(0.0);
        let (a1, b1, d1, ln_ab) = self.unit();
        let c = n.cbrt();
        let (a, b) = (a1 * c, b1 * c);
        HertzContact {
            normal_force_n: n,
            a_m: a,
            b_m: b,
            approach_m: d1 * c * c,
            p0_pa: if n > 0.0 {
                3.0 * n / (2.0 * PI * a * b)
            } else {
                0.0
            },
            ln_a_over_b: ln_ab,
        }
    }

    /// Stiffness `K_H` of the approach–load law `N = K_H δ^{3/2}` [N/m^{3/2}].
    pub fn stiffness(&self) -> f64 {
        let (_, _, d1, _) = self.unit();
        1.0 / (d1 * d1.sqrt())
    }

    /// The contact at approach `delta` \[m\]; zero or negative approach gives no force.
    pub fn at_approach(&self, delta: f64) -> HertzContact {
        if !(delta > 0.0) {
            return HertzContact::none(delta, 0.0);
        }
        // δ = d₁ N^{2/3}  ⇒  N^{1/3} = √(δ/d₁)
        let (a1, b1, d1, ln_ab) = self.unit();
        let c = (delta / d1).sqrt();
        let n = c * c * c;
        let (a, b) = (a1 * c, b1 * c);
        HertzContact {
            normal_force_n: n,
            a_m: a,
            b_m: b,
            approach_m: delta,
            p0_pa: 3.0 * n / (2.0 * PI * a * b),
            ln_a_over_b: ln_ab,
        }
    }
}

/// The exact solution (no table), for tests and one-off use.
pub fn exact(geom: &HertzGeometry, n: f64) -> HertzContact {
    let (a, b) = geom.clamped();
    let (small, big) = if a <= b { (a, b) } else { (b, a) };
    let f = factors_exact(big / small);
    let major = f.f_major * (3.0 * n / (2.0 * PI * geom.e_star_pa * small)).cbrt();
    let minor = f.k * major;
    let approach = 3.0 * n * f.big_k / (2.0 * PI * geom.e_star_pa * major);
    let (am, bm) = if a <= b {
        (major, minor)
    } else {
        (minor, major)
    };
    HertzContact {
        normal_force_n: n,
        a_m: am,
        b_m: bm,
        approach_m: approach,
        p0_pa: 3.0 * n / (2.0 * PI * am * bm),
        ln_a_over_b: (am / bm).ln(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ratios_slope_is_its_difference_quotient() {
        for m in [1e-4, 0.01, 0.3, 0.7, 0.99, 0.999_99] {
            let (r, slope) = ratio_and_slope(m);
            assert!((r - ratio_of(m)).abs() <= 1e-14 * r, "{m}");
            let h = 1e-4 * m.min(1.0 - m);
            let fd = (ratio_of(m + h) - ratio_of(m - h)) / (2.0 * h);
            assert!((slope / fd - 1.0).abs() < 1e-6, "{m}: {slope} vs {fd}");
        }
    }

    #[test]
    fn every_table_node_settles_in_a_few_newton_steps() {
        // the symptom before: the last steps swapped neighbouring values of m until the
        // bisection took over, 16–20 evaluations a node and 24 ms for the table at a
        // process's first Hertz contact
        let mut m = 0.0;
        let mut most = 0;
        for i in 1..=TABLE_N {
            let rho = (TABLE_MAX_LN * i as f64 / TABLE_N as f64).exp();
            let Some((next, evaluations)) = newton_near(rho, m) else {
                panic!("node {i} (ρ = {rho}) did not settle");
            };
            (m, most) = (next, most.max(evaluations));
        }
        assert!(most <= 6, "{most} evaluations at a node");
    }

    #[test]
    fn the_newton_table_is_the_bisections() {
        // every node of the tabulated factors against the bisection on the same relation
        let t = table();
        let mut worst = 0.0f64;
        for (i, f) in t.iter().enumerate() {
            let rho = (TABLE_MAX_LN * i as f64 / TABLE_N as f64).exp();
            let e = factors_exact(rho);
            for (a, b) in [(f.f_major, e.f_major), (f.k, e.k), (f.big_k, e.big_k)] {
                worst = worst.max((a / b - 1.0).abs());
            }
            worst = worst.max((f.ln_k - e.ln_k).abs());
        }
        // the bisection stops at 1e-16 in m: at ρ = 1e4 (1 − m ≈ 5e-6) that is ~1e-11 in k
        assert!(worst < 2e-11, "{worst:e}");
    }

    #[test]
    fn elliptic_integrals_known_values() {
        let (k, e, _) = elliptic_ke(0.0);
        assert!((k - PI / 2.0).abs() < 1e-15 && (e - PI / 2.0).abs() < 1e-15);
        // K(0.5) = 1.854074677301372, E(0.5) = 1.350643881047675 (Abramowitz & Stegun 17)
        let (k, e, _) = elliptic_ke(0.5);
        assert!((k - 1.854_074_677_301_372).abs() < 1e-14);
        assert!((e - 1.350_643_881_047_675).abs() < 1e-14);
        // Legendre's relation: E K' + E' K − K K' = π/2
        let m = 0.3;
        let (k1, e1, _) = elliptic_ke(m);
        let (k2, e2, _) = elliptic_ke(1.0 - m);
        assert!((e1 * k2 + e2 * k1 - k1 * k2 - PI / 2.0).abs() < 1e-14);
    }

    #[test]
    fn sphere_on_plane_is_classic_hertz() {
        // two spheres, A = B = 1/(2R): a = (3NR/(4E*))^{1/3}, δ = a²/R
        let (r, es, n) = (0.43, 1.2e11, 1e5);
        let g = HertzGeometry {
            a_curv: 0.5 / r,
            b_curv: 0.5 / r,
            e_star_pa: es,
        };
        let c = g.at_load(n);
        let a = (3.0 * n * r / (4.0 * es)).cbrt();
        assert!((c.a_m / a - 1.0).abs() < 1e-6 && (c.b_m / a - 1.0).abs() < 1e-6);
        assert!((c.approach_m / (a * a / r) - 1.0).abs() < 1e-6);
        let back = g.at_approach(c.approach_m);
        assert!((back.normal_force_n / n - 1.0).abs() < 1e-9);
    }

    #[test]
    fn tabulated_solution_matches_exact_within_1e_5() {
        for ratio in [1.0, 1.3, 2.7, 5.0, 17.0, 123.0, 999.0] {
            for swap in [false, true] {
                let (a, b) = if swap {
                    (ratio * 1.1, 1.1)
                } else {
                    (1.1, ratio * 1.1)
                };
                let g = HertzGeometry {
                    a_curv: a,
                    b_curv: b,
                    e_star_pa: 1.15e11,
                };
                let t = g.at_load(7e4);
                let x = exact(&g, 7e4);
                for (p, q) in [
                    (t.a_m, x.a_m),
                    (t.b_m, x.b_m),
                    (t.approach_m, x.approach_m),
                    (t.p0_pa, x.p0_pa),
                ] {
                    assert!((p / q - 1.0).abs() < 1e-5, "ratio {ratio}: {p} vs {q}");
                }
            }
        }
    }

    #[test]
    fn no_force_without_approach() {
        let g = HertzGeometry {
            a_curv: 1.0,
            b_curv: 2.0,
            e_star_pa: 1e11,
        };
        for d in [0.0, -1e-5, f64::NAN] {
            let c = g.at_approach(d);
            assert_eq!(c.normal_force_n, 0.0);
            assert!(c.a_m == 0.0 && c.p0_pa == 0.0 && c.approach_m.is_finite());
        }
    }
}
