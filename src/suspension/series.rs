//! The series (Maxwell) damper: a damper `c` in series with a stiffness `k_s` along one axis
//! of an element — a yaw or lateral damper with its rubber end bushes.
//!
//! With `u` the damper's own stroke, the branch force is `f = k_s (d − u) = c u̇`, so
//! `ḟ = k_s ḋ − f / τ` with the relaxation time `τ = c / k_s`. Over a step `h` in which the
//! deflection changes by `Δd` at a constant rate, the exact solution is
//!
//! ```text
//! f₁ = f₀ e^(−h/τ) + k_s Δd (τ/h) (1 − e^(−h/τ))
//! ```
//!
//! which is stable for any step (the stiff limit `τ ≪ h` gives the plain damper, `c Δd / h`,
//! the soft one `τ ≫ h` the spring, `f₀ + k_s Δd`). The branch stores `f² / (2 k_s)`. Under a
//! harmonic deflection it has the complex stiffness `k* = iωc k_s / (k_s + iωc)`.

/// A damper in series with a stiffness along one element axis (plain data).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeriesDamper {
    /// Series stiffness `k_s` [N/m] (> 0).
    pub stiffness_n_per_m: f64,
    /// Damping `c` [N·s/m] (> 0).
    pub damping_n_s_per_m: f64,
}

/// The branch's internal state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SeriesState {
    /// Branch force, on the parent in element axes \[N\].
    pub force_n: f64,
    /// The deflection at the last update \[m\] (None before the first).
    pub deflection_m: Option<f64>,
}

impl SeriesDamper {
    /// Relaxation time `τ = c / k_s` \[s\].
    pub fn relaxation_time_s(&self) -> f64 {
        self.damping_n_s_per_m / self.stiffness_n_per_m
    }

    /// The branch force after a step of `dt_s` \[s\] in which the deflection changed by
    /// `delta_m` \[m\], from `force_n` \[N\] (see the module doc).
    pub fn advance(&self, force_n: f64, delta_m: f64, dt_s: f64) -> f64 {
        let k = self.stiffness_n_per_m;
        if dt_s <= 0.0 {
            return force_n + k * delta_m;
        }
        let tau = self.relaxation_time_s();
        let x = dt_s / tau;
        let decay = (-x).exp();
        // (1 − e^−x) / x, by its series where x is tiny
        let gain = if x < 1e-8 {
            1.0 - 0.5 * x
        } else {
            -(-x).exp_m1() / x
        };
        force_n * decay + k * delta_m * gain
    }

    /// Updates `state` to the deflection `d_m` \[m\] after a step of `dt_s` \[s\]; the first
    /// update only records the deflection (the branch starts relaxed).
    pub fn update(&self, state: &mut SeriesState, d_m: f64, dt_s: f64) {
        if let Some(d0) = state.deflection_m {
            state.force_n = self.advance(state.force_n, d_m - d0, dt_s);
        }
        state.deflection_m = Some(d_m);
    }

    /// Energy stored in the series stiffness at branch force `force_n` \[J\].
    pub fn energy_j(&self, force_n: f64) -> f64 {
        0.5 * force_n * force_n / self.stiffness_n_per_m
    }

    /// The damper's stroke `u = d − f / k_s` \[m\] at deflection `d_m` and branch force
    /// `force_n`.
    pub fn stroke_m(&self, d_m: f64, force_n: f64) -> f64 {
        d_m - force_n / self.stiffness_n_per_m
    }

    /// Complex stiffness at angular frequency `omega_rad_s`: (real, imaginary) [N/m].
    pub fn complex_stiffness(&self, omega_rad_s: f64) -> (f64, f64) {
        let (k, wc) = (self.stiffness_n_per_m, omega_rad_s * self.damping_n_s_per_m);
        // iωc k / (k + iωc) = (ω²c² k + iωc k²) / (k² + ω²c²)
        let den = k * k + wc * wc;
        (wc * wc * k / den, wc * k * k / den)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn under_a_harmonic_stroke_the_branch_has_its_complex_stiffness() {
        // a yaw damper: 400 kN·s/m behind 6 MN/m bushes (τ = 67 ms), at 1 and 6 Hz
        let s = SeriesDamper {
            stiffness_n_per_m: 6e6,
            damping_n_s_per_m: 4e5,
        };
        for f_hz in [1.0, 6.0] {
            let w = 2.0 * std::f64::consts::PI * f_hz;
            let (amp, dt) = (2e-3, 2.5e-4);
            let (kr, ki) = s.complex_stiffness(w);
            let mut state = SeriesState::default();
            let (mut t, mut work, mut worst) = (0.0, 0.0, 0.0f64);
            let periods = 20.0;
            let n = (periods / f_hz / dt).round() as usize;
            let steady = n - (2.0 / f_hz / dt).round() as usize; // the last two periods
            let mut d_prev = 0.0;
            for k in 0..=n {
                let d = amp * (w * t).sin();
                let f_before = state.force_n;
                s.update(&mut state, d, dt);
                if k > steady {
                    // steady state: f = A (k' sin ωt + k'' cos ωt), to the step's phase error
                    let expected = amp * (kr * (w * t).sin() + ki * (w * t).cos());
                    worst = worst.max((state.force_n - expected).abs());
                    work += 0.5 * (state.force_n + f_before) * (d - d_prev);
                }
                d_prev = d;
                t += dt;
            }
            let peak = amp * (kr * kr + ki * ki).sqrt();
            assert!(worst < 0.01 * peak, "{f_hz} Hz: {worst} vs {peak}");
            // dissipated per cycle π A² k''
            let per_cycle = 0.5 * work;
            let expected = std::f64::consts::PI * amp * amp * ki;
            assert!(
                (per_cycle / expected - 1.0).abs() < 0.01,
                "{per_cycle} vs {expected}"
            );
        }
    }

    #[test]
    fn the_exact_update_is_stable_and_has_the_right_limits() {
        let s = SeriesDamper {
            stiffness_n_per_m: 1e8,
            damping_n_s_per_m: 1e3, // τ = 10 µs, far below the step
        };
        // a step far above τ: the plain damper's c Δd / h, not an explosion
        let f = s.advance(0.0, 1e-6, 1e-3);
        assert!(
            (f - 1e3 * 1e-6 / 1e-3).abs() < 1e-9 * f.abs().max(1.0),
            "{f}"
        );
        assert!(s.advance(1e4, 0.0, 1e-3).abs() < 1e-30);
        // far below τ: the spring
        let soft = SeriesDamper {
            stiffness_n_per_m: 1e6,
            damping_n_s_per_m: 1e9,
        };
        let f = soft.advance(10.0, 1e-4, 1e-6);
        assert!((f - (10.0 + 100.0)).abs() < 1e-3, "{f}");
        assert!((soft.energy_j(100.0) - 0.5 * 1e4 / 1e6).abs() < 1e-15);
    }
}
