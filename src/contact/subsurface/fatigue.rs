//! Materials and rolling contact fatigue: Johnson's shakedown map and Ekberg's surface fatigue
//! index.
//!
//! **The shakedown map** (Johnson, "The strength of surfaces in rolling contact", Proc. IMechE
//! C 203, 1989; Contact Mechanics §9.2–9.3) places a contact by its load factor `p₀/k` (peak
//! pressure over the shear yield stress) and its traction coefficient `μ_t = √(Fx² + Fy²)/N`.
//! Its boundaries are those of the Hertz line contact under full-slip traction, computed here
//! from the closed-form field ([`super::closed_form::line_contact`]), not read off a figure:
//!
//! * the **elastic limit**: the von Mises stress reaches `√3 k` somewhere (first yield);
//!   3.10 at `μ_t = 0` for ν = 0.3;
//! * the **elastic shakedown limit** of a perfectly plastic material (Melan's theorem with the
//!   residual stresses a steady rolling contact leaves, `σx_r(z)`, Tresca in the x–z plane,
//!   Johnson 1962): at every depth, the best residual stress keeps
//!   `((σx − σz + σx_r)/2)² + τxz² ≤ k²` along the whole passage; 4.0 at `μ_t = 0` (the
//!   orthogonal shear's 0.25 p₀), and `1/μ_t` once the surface governs (μ_t ≳ 0.3);
//! * the **ratchetting** line of the surface, `p₀/k = 1/μ_t`: above it the surface layer
//!   accumulates plastic strain each passage. Between the shakedown limit and that line the
//!   subsurface cycles plastically without net strain (**plastic shakedown**, a kinematically
//!   hardening steel).
//!
//! Point contacts are placed on the line-contact map as Ekberg, Kabo & Andersson do ("An
//! engineering model for prediction of rolling contact fatigue of railway wheels", FFEMS 25,
//! 2002), whose surface fatigue index is `FI_surf = μ_t − 2πabk/(3N) = μ_t − k/p₀`: positive
//! above the ratchetting line.

use std::sync::OnceLock;

use super::closed_form::{golden_max, golden_max_to, line_contact};
use super::von_mises;

/// A steel's yield data.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Steel {
    /// Yield stress in tension \[Pa\].
    pub yield_stress_pa: f64,
    /// Shear yield stress k \[Pa\] (von Mises: σ_y/√3).
    pub shear_yield_pa: f64,
}

impl Steel {
    /// A steel of yield stress `yield_stress_pa`, its shear yield by von Mises (σ_y/√3).
    pub fn from_yield(yield_stress_pa: f64) -> Self {
        Self {
            yield_stress_pa,
            shear_yield_pa: yield_stress_pa / 3f64.sqrt(),
        }
    }

    /// Rail steel R260 (EN 13674-1: tensile strength ≥ 880 MPa, hardness 260–300 HBW; its
    /// 0.2 % proof stress, which the standard does not specify, is 480–500 MPa in
    /// published tests): σ_y = 480 MPa, k = σ_y/√3 = 277 MPa.
    pub fn r260() -> Self {
        Self::from_yield(480e6)
    }

    /// Wheel steel ER7 (EN 13262: upper yield stress of the rim ≥ 520 MPa, tensile strength
    /// 820–940 MPa): σ_y = 520 MPa, k = σ_y/√3 = 300 MPa (the k Ekberg et al. use for wheels).
    pub fn er7() -> Self {
        Self::from_yield(520e6)
    }

    /// The pressure an elastic–perfectly-plastic surface carries at most: Tabor's hardness of
    /// fully plastic indentation, `p_y = 2.8 σ_y` (Tabor, The Hardness of Metals, 1951) \[Pa\].
    pub fn yield_pressure_pa(&self) -> f64 {
        2.8 * self.yield_stress_pa
    }

    /// Checks that both values are positive and finite.
    pub fn validate(&self) -> Result<(), String> {
        for (what, v) in [
            ("yield_stress_pa", self.yield_stress_pa),
            ("shear_yield_pa", self.shear_yield_pa),
        ] {
            let (lo, hi) = crate::limits::YIELD_STRESS_PA;
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(format!(
                    "{what} = {}: give a stress of {} … {} Pa",
                    crate::limits::show(v),
                    crate::limits::show(lo),
                    crate::limits::show(hi)
                ));
            }
        }
        Ok(())
    }
}

impl Default for Steel {
    /// The weaker of the pair, rail steel R260.
    fn default() -> Self {
        Self::r260()
    }
}

/// A region of the shakedown map.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ShakedownRegion {
    /// Below the elastic limit.
    Elastic,
    /// Yields on the first passages, then elastic (residual stresses).
    ElasticShakedown,
    /// A closed plastic cycle below the surface.
    PlasticShakedown,
    /// Plastic strain accumulates every passage (at the surface).
    Ratchetting,
}

impl ShakedownRegion {
    /// The contract's name: `elastic`, `elastic_shakedown`, `plastic_shakedown`, `ratchetting`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Elastic => "elastic",
            Self::ElasticShakedown => "elastic_shakedown",
            Self::PlasticShakedown => "plastic_shakedown",
            Self::Ratchetting => "ratchetting",
        }
    }
}

/// Ekberg's surface fatigue index `μ_t − k/p₀` (= μ_t − 2πabk/(3N) for a Hertz patch);
/// −∞ without pressure (`p0_pa ≤ 0`).
pub fn surface_fatigue_index(traction_coefficient: f64, p0_pa: f64, shear_yield_pa: f64) -> f64 {
    if p0_pa > 0.0 {
        traction_coefficient - shear_yield_pa / p0_pa
    } else {
        f64::NEG_INFINITY
    }
}

/// The map's region of a contact of load factor `p₀/k` and traction coefficient `μ_t`.
pub fn shakedown_region(load_factor: f64, traction_coefficient: f64) -> ShakedownRegion {
    region_within(
        load_factor,
        traction_coefficient,
        map_limits(traction_coefficient),
    )
}

/// [`shakedown_region`] with the map's limits at that traction given (`map_limits`), to place
/// several load factors at one traction with one lookup.
pub fn region_within(
    load_factor: f64,
    traction_coefficient: f64,
    (e, s): (f64, f64),
) -> ShakedownRegion {
    if load_factor <= e {
        ShakedownRegion::Elastic
    } else if load_factor <= s {
        ShakedownRegion::ElasticShakedown
    } else if traction_coefficient * load_factor <= 1.0 {
        ShakedownRegion::PlasticShakedown
    } else {
        ShakedownRegion::Ratchetting
    }
}

static TABLE: OnceLock<Vec<(f64, f64)>> = OnceLock::new();

/// Computes the map's table now if it is not yet (so that the first [`map_limits`] in a timed
/// loop does not).
pub fn prepare_map() {
    let _ = map_limits(0.0);
}

/// The poisson ratio the map's boundaries are computed for (steel).
pub const MAP_POISSON: f64 = 0.3;
/// Traction coefficients of the tabulated boundaries: 0 … 1 in steps of 0.04.
const MAP_STEPS: usize = 25;

/// The map's elastic limit and elastic shakedown limit (`p₀/k`) at `μ_t`, interpolated in
/// the table computed on first use (a few milliseconds: [`prepare_map`] to have it done
/// before a time loop starts); beyond μ_t = 1 both follow the surface.
pub fn map_limits(traction_coefficient: f64) -> (f64, f64) {
    let t = TABLE.get_or_init(|| {
        let row = |i: usize| {
            let mu = i as f64 / MAP_STEPS as f64;
            (elastic_limit(mu, MAP_POISSON), shakedown_limit(mu))
        };
        // the upper half on a second thread (about 10 ms each)
        let half = MAP_STEPS / 2;
        std::thread::scope(|scope| {
            let upper = scope.spawn(move || (half + 1..=MAP_STEPS).map(row).collect::<Vec<_>>());
            let mut t: Vec<(f64, f64)> = (0..=half).map(row).collect();
            match upper.join() {
                Ok(u) => t.extend(u),
                Err(_) => t.extend((half + 1..=MAP_STEPS).map(row)),
            }
            t
        })
    });
    let mu = traction_coefficient.abs();
    if !mu.is_finite() {
        return (0.0, 0.0);
    }
    let u = mu * MAP_STEPS as f64;
    if u >= MAP_STEPS as f64 {
        let (e, s) = t[MAP_STEPS];
        return (e / mu, s / mu);
    }
    let i = u.floor() as usize;
    let f = u - i as f64;
    let (a, b) = (t[i], t[i + 1]);
    (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1))
}

/// The line contact's elastic limit `p₀/k` (von Mises first yield) under traction `mu`:
/// `√3 / max σ_vm/p₀` over the field (a grid search, then golden sections in depth and
/// along the rolling direction).
pub fn elastic_limit(mu: f64, poisson: f64) -> f64 {
    let vm = |x: f64, z: f64| von_mises(&line_contact(x, z, mu, poisson));
    let (mut best, mut at) = (0.0, (0.0, 0.0));
    for i in 0..=60 {
        let x = -1.2 + 2.4 * i as f64 / 60.0;
        for j in 0..=30 {
            let z = 1.2 * j as f64 / 30.0;
            let v = vm(x, z);
            if v > best {
                best = v;
                at = (x, z);
            }
        }
    }
    // alternate line searches about the grid's best point
    let (mut x, mut z) = at;
    for _ in 0..4 {
        z = golden_max(|z| vm(x, z), (z - 0.04).max(0.0), z + 0.04).0;
        x = golden_max(|x| vm(x, z), x - 0.04, x + 0.04).0;
    }
    3f64.sqrt() / vm(x, z).max(best)
}

/// The line contact's elastic shakedown limit `p₀/k` of a perfectly plastic material under
/// traction `mu` (Melan, residual σx_r(z), Tresca in the x–z plane; see the module notes).
pub fn shakedown_limit(mu: f64) -> f64 {
    // the residual σx_r does not enter σyy's plane: plane strain's σy drops out of Tresca in x–z
    let xs: Vec<f64> = (0..=100).map(|i| -1.6 + 3.2 * i as f64 / 100.0).collect();
    let worst_at = |z: f64| -> f64 {
        let pts: Vec<(f64, f64)> = xs
            .iter()
            .map(|&x| {
                let s = line_contact(x, z, mu, MAP_POISSON);
                (0.5 * (s[0] - s[2]), s[4])
            })
            .collect();
        // min over the residual's half c of max over the passage of √((d + c)² + τ²): convex in c
        let radius = |c: f64| {
            pts.iter()
                .map(|&(d, t)| ((d + c).powi(2) + t * t).sqrt())
                .fold(0.0, f64::max)
        };
        // the radius is flat at its minimum: c to 1e-6 gives it to 1e-12
        let (c, _) = golden_max_to(|c| -radius(c), -2.0, 2.0, 1e-6);
        radius(c)
    };
    let mut best: f64 = 0.0;
    let mut at = 0.0;
    for j in 0..=30 {
        let z = 1.2 * j as f64 / 30.0;
        let w = worst_at(z);
        if w > best {
            best = w;
            at = z;
        }
    }
    let (_, w) = golden_max_to(worst_at, (at - 0.04).max(0.0), at + 0.04, 1e-6);
    1.0 / w.max(best)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frictionless_limits_are_the_classic_ones() {
        // first yield of the line contact (von Mises, ν = 0.3): p0 = 1.79 σ_y, i.e. 3.10 k
        let e = elastic_limit(0.0, 0.3);
        assert!((e - 3.10).abs() < 0.01, "{e}");
        // perfectly plastic shakedown: the orthogonal shear's amplitude 0.25 p0 = k
        let s = shakedown_limit(0.0);
        assert!((s - 4.0).abs() < 0.01, "{s}");
    }

    #[test]
    fn traction_moves_the_limits_to_the_surface() {
        // at large traction the surface governs: the shakedown limit is 1/μ
        for mu in [0.4, 0.5, 0.7] {
            let s = shakedown_limit(mu);
            assert!((s * mu - 1.0).abs() < 0.01, "μ {mu}: {s}");
        }
        // and it never exceeds the surface's bound, nor falls below the elastic limit
        for mu in [0.0, 0.1, 0.2, 0.3] {
            let (e, s) = map_limits(mu);
            assert!(
                e < s && (mu == 0.0 || s <= 1.0 / mu + 1e-9),
                "μ {mu}: {e} {s}"
            );
        }
    }

    #[test]
    fn regions_in_order() {
        assert_eq!(shakedown_region(2.0, 0.1), ShakedownRegion::Elastic);
        assert_eq!(
            shakedown_region(3.5, 0.1),
            ShakedownRegion::ElasticShakedown
        );
        assert_eq!(
            shakedown_region(5.0, 0.1),
            ShakedownRegion::PlasticShakedown
        );
        assert_eq!(shakedown_region(5.0, 0.4), ShakedownRegion::Ratchetting);
        // FI_surf > 0 ⇔ above the ratchetting line
        let fi = surface_fatigue_index(0.4, 5.0 * 300e6, 300e6);
        assert!((fi - 0.2).abs() < 1e-12);
    }
}
