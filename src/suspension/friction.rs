//! The friction element: Coulomb friction along one axis of an element (a friction damper, a
//! friction wedge), regularised by an elastic stick range.
//!
//! The axis sticks as a spring `k_t` (the regularisation) until its force reaches the
//! friction force `F`, then slides at `±F`: the elastic–perfectly-plastic law with the slip
//! point `z` as internal state, `f = k_t (d − z)` with `|f| ≤ F`, `z` moving only while
//! `|f| = F` (return mapping each step: exact for this law, stable at any step the stick
//! spring allows). The stick limit is the deflection `F / k_t` (default 0.1 mm). Under a
//! harmonic deflection of amplitude `A > F / k_t` the loop is a parallelogram dissipating
//! `4 F (A − F / k_t)` per cycle — Coulomb's `4 F A` as `k_t → ∞`. The element is mounted
//! relaxed at the static equilibrium (no static load); the linear model takes it stuck (its
//! stick stiffness, the small-amplitude limit).

/// Where the friction force comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FrictionForce {
    /// A given force `F` \[N\].
    Given(f64),
    /// `μ` times the magnitude of the static preload of another element along one of its
    /// axes (`element`: index in the vehicle's suspensions, `axis` 0–2).
    FromPreload {
        /// Friction coefficient μ.
        mu: f64,
        /// The element carrying the normal load.
        element: usize,
        /// Its axis.
        axis: usize,
    },
}

/// A friction element along one axis as described in the vehicle file (plain data).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionSpec {
    /// The friction force.
    pub force: FrictionForce,
    /// The stick stiffness `k_t` [N/m] (None: `F` over 0.1 mm).
    pub stick_stiffness_n_per_m: Option<f64>,
}

/// Default stick limit: slip starts after this deflection \[m\].
pub const DEFAULT_STICK_LIMIT_M: f64 = 1e-4;

impl FrictionSpec {
    /// The element with its force resolved, `preload_of(element, axis)` giving a preload \[N\].
    pub fn resolve(&self, preload_of: impl Fn(usize, usize) -> f64) -> Friction {
        let f = match self.force {
            FrictionForce::Given(f) => f,
            FrictionForce::FromPreload { mu, element, axis } => {
                mu * preload_of(element, axis).abs()
            }
        };
        Friction {
            force_n: f,
            stick_stiffness_n_per_m: self
                .stick_stiffness_n_per_m
                .unwrap_or(f / DEFAULT_STICK_LIMIT_M),
        }
    }
}

/// A friction element with its force known.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// Friction force `F` \[N\] (≥ 0).
    pub force_n: f64,
    /// Stick stiffness `k_t` [N/m].
    pub stick_stiffness_n_per_m: f64,
}

impl Friction {
    /// The force on the parent \[N\] at deflection `d_m` from the slip point `slip_m`.
    pub fn force(&self, d_m: f64, slip_m: f64) -> f64 {
        (self.stick_stiffness_n_per_m * (d_m - slip_m)).clamp(-self.force_n, self.force_n)
    }

    /// The slip point after the deflection reached `d_m` (return mapping).
    pub fn slip_after(&self, d_m: f64, slip_m: f64) -> f64 {
        if self.stick_stiffness_n_per_m <= 0.0 {
            return d_m;
        }
        d_m - self.force(d_m, slip_m) / self.stick_stiffness_n_per_m
    }

    /// Energy in the stick spring at force `force_n` \[J\].
    pub fn energy_j(&self, force_n: f64) -> f64 {
        if self.stick_stiffness_n_per_m > 0.0 {
            0.5 * force_n * force_n / self.stick_stiffness_n_per_m
        } else {
            0.0
        }
    }

    /// Energy dissipated per cycle of a harmonic deflection of amplitude `a_m` \[J\].
    pub fn dissipation_per_cycle_j(&self, a_m: f64) -> f64 {
        let limit = self.force_n / self.stick_stiffness_n_per_m;
        4.0 * self.force_n * (a_m - limit).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cycle_dissipates_the_parallelogram_and_coulombs_4fa_in_the_stiff_limit() {
        let amp = 5e-3;
        for k in [1e7, 1e8, 1e10] {
            let fr = Friction {
                force_n: 8e3,
                stick_stiffness_n_per_m: k,
            };
            let (dt, f_hz) = (2.5e-4, 2.0);
            let w = 2.0 * std::f64::consts::PI * f_hz;
            let (mut z, mut work, mut d_prev, mut f_prev) = (0.0, 0.0, 0.0, 0.0);
            let n = (3.0 / f_hz / dt).round() as usize;
            let start = (1.0 / f_hz / dt).round() as usize; // after the first cycle
            for s in 1..=n {
                let d = amp * (w * s as f64 * dt).sin();
                let f = fr.force(d, z);
                z = fr.slip_after(d, z);
                if s > start {
                    work += 0.5 * (f + f_prev) * (d - d_prev);
                }
                (d_prev, f_prev) = (d, f);
            }
            let per_cycle = work / 2.0;
            let exact = fr.dissipation_per_cycle_j(amp);
            assert!(
                (per_cycle / exact - 1.0).abs() < 2e-3,
                "k {k}: {per_cycle} vs {exact}"
            );
            let coulomb = 4.0 * 8e3 * amp;
            assert!(((exact - coulomb) / coulomb + 8e3 / (k * amp)).abs() < 1e-12);
        }
        // below the stick limit nothing slides, nothing is dissipated
        let fr = Friction {
            force_n: 8e3,
            stick_stiffness_n_per_m: 1e7,
        };
        assert_eq!(fr.dissipation_per_cycle_j(5e-4), 0.0);
        assert_eq!(fr.slip_after(5e-4, 0.0), 0.0);
        assert!((fr.force(5e-4, 0.0) - 5e3).abs() < 1e-9);
    }

    #[test]
    fn a_preloaded_element_gives_mu_times_its_preload_and_the_default_stick_limit() {
        let spec = FrictionSpec {
            force: FrictionForce::FromPreload {
                mu: 0.3,
                element: 2,
                axis: 2,
            },
            stick_stiffness_n_per_m: None,
        };
        let f = spec.resolve(|e, a| if (e, a) == (2, 2) { -2.0e4 } else { 0.0 });
        assert!((f.force_n - 6e3).abs() < 1e-9);
        assert!((f.force_n / f.stick_stiffness_n_per_m - DEFAULT_STICK_LIMIT_M).abs() < 1e-15);
    }
}
