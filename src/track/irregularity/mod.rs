//! Track irregularities: the rails' deviations from their design position, vertical (longitudinal
//! level, cross level) and lateral (alignment), as random profiles with a standard power spectral
//! density or read from measured files.
//!
//! ## The ORE B176 spectra
//! The ERRI/ORE B176 spectra (the "German high-speed" spectra, low and high level), one-sided
//! in the spatial angular frequency Ω [rad/m], variance σ² = ∫₀^∞ S(Ω) dΩ:
//!
//! * vertical level  `S_v(Ω) = A_v Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²))` [m²/(rad/m)]
//! * alignment       `S_a(Ω) = A_a Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²))` [m²/(rad/m)]
//! * cross level     `S_c(Ω) = (A_v / b²) Ω_c² Ω² / ((Ω² + Ω_r²)(Ω² + Ω_c²)(Ω² + Ω_s²))`
//!   [rad²/(rad/m)], the angle of the line joining the rail tops; b = 0.75 m.
//!
//! with Ω_c = 0.8246, Ω_r = 0.0206, Ω_s = 0.4380 rad/m and A_v = 4.032e-7 (low) or 1.080e-6
//! (high), A_a = 2.119e-7 (low) or 6.125e-7 (high) m·rad, as tabulated by Zhai (Vehicle–Track
//! Coupled Dynamics, 2020, table 2.2).
//!
//! ## Generation
//! A sum of cosines with random phases (Shinozuka): one cosine at each wavenumber
//! Ω_k = k ΔΩ of the band between the shortest and the longest wavelength, amplitude
//! √(2 S(Ω_k) ΔΩ), phase drawn from a ChaCha8 generator seeded with the scenario's seed (the
//! same seed gives the same track on every machine). ΔΩ = 2π/P for a period P of at least the
//! generated length and twice the longest wavelength (so the profile does not repeat within the
//! run), and the sum is taken by an inverse FFT on a grid of 1/20 of the shortest wavelength
//! (at most 5 cm), with the exact slope by a second one. Between grid points the profile is
//! interpolated by cubic Hermite polynomials; it fades in over `fade_in_m` with a cosine ramp,
//! so the vehicle starts on the design geometry where it was placed in equilibrium.
//!
//! ## Sign convention
//! Vertical: rail top up (+z). Lateral: both rails to the left (+y). Cross level: the left
//! rail up by b·θ and the right rail down by b·θ.

mod measured;
pub use measured::read_profile;

use std::path::{Path, PathBuf};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Spatial angular frequency Ω_c of the ORE B176 spectra [rad/m].
pub const ORE_OMEGA_C: f64 = 0.8246;
/// Spatial angular frequency Ω_r of the ORE B176 spectra [rad/m].
pub const ORE_OMEGA_R: f64 = 0.0206;
/// Spatial angular frequency Ω_s of the ORE B176 cross-level spectrum [rad/m].
pub const ORE_OMEGA_S: f64 = 0.4380;
/// Half the distance between the rails' contact points in the cross-level spectrum \[m\].
pub const ORE_HALF_BASE_M: f64 = 0.75;

/// A standard irregularity spectrum.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Spectrum {
    /// ORE B176, low level (well-kept high-speed track).
    OreB176Low,
    /// ORE B176, high level.
    OreB176High,
}

impl Spectrum {
    /// Roughness coefficients (A_v, A_a) [m·rad].
    pub fn coefficients_m_rad(self) -> (f64, f64) {
        match self {
            Spectrum::OreB176Low => (4.032e-7, 2.119e-7),
            Spectrum::OreB176High => (1.080e-6, 6.125e-7),
        }
    }

    /// One-sided PSD of the vertical level at Ω [rad/m], in m²/(rad/m).
    pub fn vertical(self, omega: f64) -> f64 {
        self.coefficients_m_rad().0 * level_shape(omega)
    }

    /// One-sided PSD of the alignment at Ω [rad/m], in m²/(rad/m).
    pub fn lateral(self, omega: f64) -> f64 {
        self.coefficients_m_rad().1 * level_shape(omega)
    }

    /// One-sided PSD of the cross-level angle at Ω [rad/m], in rad²/(rad/m).
    pub fn cross_level(self, omega: f64) -> f64 {
        let w2 = omega * omega;
        self.coefficients_m_rad().0 / (ORE_HALF_BASE_M * ORE_HALF_BASE_M) * level_shape(omega) * w2
            / (w2 + ORE_OMEGA_S * ORE_OMEGA_S)
    }

    /// Variance of the vertical level between Ω₁ and Ω₂ \[m²\], in closed form.
    pub fn vertical_variance_m2(self, omega1: f64, omega2: f64) -> f64 {
        self.coefficients_m_rad().0 * (level_integral(omega2) - level_integral(omega1))
    }
}

/// Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²)).
fn level_shape(omega: f64) -> f64 {
    let w2 = omega * omega;
    let (c2, r2) = (ORE_OMEGA_C * ORE_OMEGA_C, ORE_OMEGA_R * ORE_OMEGA_R);
    c2 / ((w2 + r2) * (w2 + c2))
}

/// Antiderivative of [`level_shape`] (partial fractions).
fn level_integral(omega: f64) -> f64 {
    let (c, r) = (ORE_OMEGA_C, ORE_OMEGA_R);
    c * c / (c * c - r * r) * ((omega / r).atan() / r - (omega / c).atan() / c)
}

/// Irregularities of a scenario (the `[irregularities]` table).
///
/// ```toml
/// [irregularities]
/// spectrum = "ore_b176_low"     # or "ore_b176_high"; or give files instead
/// seed = 1                      # same seed, same track
/// wavelength_min_m = 1.0        # band of the random profile
/// wavelength_max_m = 120.0
/// vertical = true               # which components (all three by default)
/// lateral = true
/// cross_level = true
/// fade_in_m = 20.0              # cosine ramp from the start
/// # measured profiles: CSV, columns distance \[m\], value [m × scale]; '#' comments, header ok
/// # vertical_file = "measured_level.csv"
/// # lateral_file = "measured_alignment.csv"
/// # scale = 0.001               # values in mm
/// ```
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct IrregularitySpec {
    /// Standard spectrum of the random profiles (none: only measured files).
    #[serde(default)]
    pub spectrum: Option<Spectrum>,
    /// Seed of the random phases.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Shortest wavelength of the random profiles \[m\] (default 1).
    #[serde(default = "default_lambda_min")]
    pub wavelength_min_m: f64,
    /// Longest wavelength of the random profiles \[m\] (default 120).
    #[serde(default = "default_lambda_max")]
    pub wavelength_max_m: f64,
    /// Random vertical level (default true).
    #[serde(default = "yes")]
    pub vertical: bool,
    /// Random alignment (default true).
    #[serde(default = "yes")]
    pub lateral: bool,
    /// Random cross level (default true).
    #[serde(default = "yes")]
    pub cross_level: bool,
    /// Length of the cosine fade-in from the start of the generated range \[m\] (default 20).
    #[serde(default = "default_fade")]
    pub fade_in_m: f64,
    /// Measured vertical level (replaces the random one), relative to the scenario file.
    #[serde(default)]
    pub vertical_file: Option<PathBuf>,
    /// Measured alignment (replaces the random one), relative to the scenario file.
    #[serde(default)]
    pub lateral_file: Option<PathBuf>,
    /// Factor from the files' values to metres (default 1).
    #[serde(default = "one")]
    pub scale: f64,
}

fn default_seed() -> u64 {
    1
}
fn default_lambda_min() -> f64 {
    1.0
}
fn default_lambda_max() -> f64 {
    120.0
}
fn default_fade() -> f64 {
    20.0
}
fn yes() -> bool {
    true
}
fn one() -> f64 {
    1.0
}

impl Default for IrregularitySpec {
    fn default() -> Self {
        Self {
            spectrum: Some(Spectrum::OreB176Low),
            seed: default_seed(),
            wavelength_min_m: default_lambda_min(),
            wavelength_max_m: default_lambda_max(),
            vertical: true,
            lateral: true,
            cross_level: true,
            fade_in_m: default_fade(),
            vertical_file: None,
            lateral_file: None,
            scale: 1.0,
        }
    }
}

/// Errors building irregularities.
#[derive(Debug, thiserror::Error)]
pub enum IrregularityError {
    /// A parameter is out of range.
    #[error("irregularities: {what} out of range: {value:?}")]
    Invalid {
        /// Which parameter.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// The random profiles would need more memory than the budget (the message says why).
    #[error("irregularities: {0}")]
    Budget(String),
    /// A measured file could not be read.
    #[error("{file}: cannot read the irregularity file: {source}")]
    Io {
        /// File.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// A measured file has a bad line.
    #[error("{}: {problem}", crate::limits::at(file, *line))]
    Format {
        /// File.
        file: String,
        /// 1-based line (0: the file as a whole).
        line: usize,
        /// What is wrong.
        problem: String,
    },
}

/// A profile tabulated with its slope at knots, interpolated by cubic Hermite polynomials;
/// zero outside the knots.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Profile1d {
    x_m: Vec<f64>,
    value: Vec<f64>,
    slope: Vec<f64>,
}

impl Profile1d {
    /// Value and slope at `x_m` (zero outside the tabulated range).
    pub fn at(&self, x_m: f64) -> (f64, f64) {
        let n = self.x_m.len();
        if n < 2 || !(x_m >= self.x_m[0] && x_m <= self.x_m[n - 1]) {
            return (0.0, 0.0);
        }
        let i = self.x_m.partition_point(|&k| k <= x_m).clamp(1, n - 1) - 1;
        let h = self.x_m[i + 1] - self.x_m[i];
        let t = (x_m - self.x_m[i]) / h;
        let (y0, y1, m0, m1) = (
            self.value[i],
            self.value[i + 1],
            self.slope[i] * h,
            self.slope[i + 1] * h,
        );
        let (t2, t3) = (t * t, t * t * t);
        let v = (2.0 * t3 - 3.0 * t2 + 1.0) * y0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * y1
            + (t3 - t2) * m1;
        let d = (6.0 * t2 - 6.0 * t) * y0
            + (3.0 * t2 - 4.0 * t + 1.0) * m0
            + (-6.0 * t2 + 6.0 * t) * y1
            + (3.0 * t2 - 2.0 * t) * m1;
        (v, d / h)
    }

    /// Knots (distance \[m\], value) of the profile.
    pub fn knots(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.x_m.iter().copied().zip(self.value.iter().copied())
    }

    /// A profile through measured points (ascending distances), slopes by finite differences.
    pub fn from_points(x_m: Vec<f64>, value: Vec<f64>) -> Self {
        let n = x_m.len();
        let slope = (0..n)
            .map(|i| {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
                if b > a {
                    (value[b] - value[a]) / (x_m[b] - x_m[a])
                } else {
                    0.0
                }
            })
            .collect();
        Self { x_m, value, slope }
    }

    /// A random profile of one-sided PSD `psd` between Ω₁ and Ω₂ on [x₀, x₁] (see the module
    /// documentation): the cosines are summed by an inverse FFT over a period of at least the
    /// range and twice the longest wavelength, the slope by a second one (each term times iΩ).
    fn random(
        psd: impl Fn(f64) -> f64,
        band: (f64, f64),
        range: (f64, f64),
        rng: &mut ChaCha8Rng,
    ) -> Self {
        use rustfft::num_complex::Complex64;
        let (w1, w2) = band;
        let (x0, x1) = range;
        let two_pi = 2.0 * std::f64::consts::PI;
        let (dx, n, nfft) = random_grid(two_pi / w2, two_pi / w1, x1 - x0);
        let dw = two_pi / (nfft as f64 * dx);
        let mut z = vec![Complex64::new(0.0, 0.0); nfft];
        let mut dz = z.clone();
        for k in 1..nfft / 2 {
            let w = k as f64 * dw;
            if w < w1 || w > w2 {
                continue;
            }
            let amp = (2.0 * psd(w) * dw).sqrt();
            let phase: f64 = rng.random::<f64>() * two_pi;
            // amp cos(Ω x + φ) = ½ amp (e^{i(Ωx+φ)} + e^{−i(Ωx+φ)})
            let c = Complex64::from_polar(0.5 * amp, phase);
            z[k] = c;
            z[nfft - k] = c.conj();
            let d = c * Complex64::new(0.0, w);
            dz[k] = d;
            dz[nfft - k] = d.conj();
        }
        let fft = rustfft::FftPlanner::new().plan_fft_inverse(nfft);
        fft.process(&mut z);
        fft.process(&mut dz);
        Self {
            x_m: (0..n).map(|j| x0 + j as f64 * dx).collect(),
            value: z[..n].iter().map(|c| c.re).collect(),
            slope: dz[..n].iter().map(|c| c.re).collect(),
        }
    }

    /// Multiplies by the cosine ramp from 0 at `x0` to 1 at `x0 + fade` (slope by the product
    /// rule).
    fn fade_in(&mut self, x0: f64, fade: f64) {
        if fade <= 0.0 {
            return;
        }
        for i in 0..self.x_m.len() {
            let s = (self.x_m[i] - x0) / fade;
            let (w, dw) = if s <= 0.0 {
                (0.0, 0.0)
            } else if s >= 1.0 {
                (1.0, 0.0)
            } else {
                let p = std::f64::consts::PI * s;
                (
                    0.5 * (1.0 - p.cos()),
                    0.5 * p.sin() * std::f64::consts::PI / fade,
                )
            };
            self.slope[i] = self.slope[i] * w + self.value[i] * dw;
            self.value[i] *= w;
        }
    }
}

/// Deviation of one rail from its design position at a station.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RailIrregularity {
    /// Vertical (up) \[m\].
    pub vertical_m: f64,
    /// Lateral (+y, left) \[m\].
    pub lateral_m: f64,
    /// d(vertical)/dx [–].
    pub vertical_slope: f64,
    /// d(lateral)/dx [–].
    pub lateral_slope: f64,
}

/// The irregularities of a track over a range of stations.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Irregularity {
    /// Vertical level \[m\].
    pub vertical: Profile1d,
    /// Alignment \[m\].
    pub lateral: Profile1d,
    /// Cross-level angle \[rad\] (left rail up by b·θ, right rail down).
    pub cross_level: Profile1d,
}

/// The grid of a random profile between wavelengths `lambda_min_m` and `lambda_max_m` over
/// `length_m`: the spacing \[m\] (20 per shortest wavelength, at most 5 cm), the samples, and
/// the FFT's length (a power of two covering the range and twice the longest wavelength).
fn random_grid(lambda_min_m: f64, lambda_max_m: f64, length_m: f64) -> (f64, usize, usize) {
    let dx = (lambda_min_m / 20.0).min(0.05);
    // saturating casts: an absurd size is caught by the budget, never wrapped
    let n = ((length_m / dx).ceil() as usize).saturating_add(1);
    let nfft = n.checked_next_power_of_two().unwrap_or(usize::MAX).max(
        ((2.0 * lambda_max_m / dx).ceil() as usize)
            .checked_next_power_of_two()
            .unwrap_or(usize::MAX),
    );
    (dx, n, nfft)
}

impl Irregularity {
    /// Builds the irregularities of `spec` on stations `from_m … to_m`; measured files are
    /// resolved relative to `base_dir`.
    pub fn build(
        spec: &IrregularitySpec,
        from_m: f64,
        to_m: f64,
        base_dir: &Path,
    ) -> Result<Self, IrregularityError> {
        let bad = |what, value| IrregularityError::Invalid { what, value };
        if !(spec.wavelength_min_m > 0.0 && spec.wavelength_min_m.is_finite()) {
            return Err(bad("wavelength_min_m", spec.wavelength_min_m));
        }
        if !(spec.wavelength_max_m > spec.wavelength_min_m && spec.wavelength_max_m <= 1e4) {
            return Err(bad(
                "wavelength_max_m (above wavelength_min_m, at most 10 km)",
                spec.wavelength_max_m,
            ));
        }
        if !(spec.fade_in_m >= 0.0 && spec.fade_in_m.is_finite()) {
            return Err(bad("fade_in_m", spec.fade_in_m));
        }
        if !(spec.scale.is_finite() && spec.scale != 0.0) {
            return Err(bad("scale", spec.scale));
        }
        if !(from_m.is_finite() && to_m.is_finite() && to_m > from_m) {
            return Err(bad("generated range end [m]", to_m));
        }
        // the random profiles are tabulated at 5 cm at most: 100 km is 2 million points
        if spec.spectrum.is_some() && to_m - from_m > 1e5 {
            return Err(bad(
                "generated length (at most 100 km; split the run) [m]",
                to_m - from_m,
            ));
        }
        if spec.spectrum.is_some() {
            let (dx, n, nfft) =
                random_grid(spec.wavelength_min_m, spec.wavelength_max_m, to_m - from_m);
            crate::limits::check_budget(
                "the random irregularities",
                (3 * n) as f64 * 8.0 * 3.0 + 2.0 * nfft as f64 * 16.0,
                &format!("the generated length / (wavelength_min_m / 20 = {dx} m) too large"),
            )
            .map_err(IrregularityError::Budget)?;
        }
        let two_pi = 2.0 * std::f64::consts::PI;
        let band = (
            two_pi / spec.wavelength_max_m,
            two_pi / spec.wavelength_min_m,
        );
        let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
        let mut out = Irregularity::default();
        // the three random channels are always drawn in this order, so switching one off does
        // not change the others
        if let Some(s) = spec.spectrum {
            let v = Profile1d::random(|w| s.vertical(w), band, (from_m, to_m), &mut rng);
            let a = Profile1d::random(|w| s.lateral(w), band, (from_m, to_m), &mut rng);
            let c = Profile1d::random(|w| s.cross_level(w), band, (from_m, to_m), &mut rng);
            if spec.vertical {
                out.vertical = v;
            }
            if spec.lateral {
                out.lateral = a;
            }
            if spec.cross_level {
                out.cross_level = c;
            }
        }
        if let Some(f) = &spec.vertical_file {
            out.vertical = read_profile(&base_dir.join(f), spec.scale)?;
        }
        if let Some(f) = &spec.lateral_file {
            out.lateral = read_profile(&base_dir.join(f), spec.scale)?;
        }
        for p in [&mut out.vertical, &mut out.lateral, &mut out.cross_level] {
            p.fade_in(from_m, spec.fade_in_m);
        }
        Ok(out)
    }

    /// Deviation of rail `k` (0 left, 1 right) at station `x_m`.
    pub fn rail(&self, k: usize, x_m: f64) -> RailIrregularity {
        let (v, dv) = self.vertical.at(x_m);
        let (a, da) = self.lateral.at(x_m);
        let (c, dc) = self.cross_level.at(x_m);
        let sign = if k == 0 { 1.0 } else { -1.0 };
        RailIrregularity {
            vertical_m: v + sign * ORE_HALF_BASE_M * c,
            lateral_m: a,
            vertical_slope: dv + sign * ORE_HALF_BASE_M * dc,
            lateral_slope: da,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_variance_matches_quadrature() {
        let s = Spectrum::OreB176Low;
        let (w1, w2) = (0.05, 6.0);
        let n = 200_000;
        let dw = (w2 - w1) / n as f64;
        let q: f64 = (0..n)
            .map(|k| s.vertical(w1 + (k as f64 + 0.5) * dw) * dw)
            .sum();
        let c = s.vertical_variance_m2(w1, w2);
        assert!((q - c).abs() / c < 1e-6, "{q} vs {c}");
    }

    #[test]
    fn hermite_profile_reproduces_a_cubic() {
        let f = |x: f64| 0.3 * x * x * x - x * x + 2.0;
        let df = |x: f64| 0.9 * x * x - 2.0 * x;
        let xs: Vec<f64> = vec![0.0, 0.7, 1.5, 3.0];
        let p = Profile1d {
            value: xs.iter().map(|&x| f(x)).collect(),
            slope: xs.iter().map(|&x| df(x)).collect(),
            x_m: xs,
        };
        for i in 0..=30 {
            let x = i as f64 * 0.1;
            let (v, d) = p.at(x);
            assert!(
                (v - f(x)).abs() < 1e-12 && (d - df(x)).abs() < 1e-11,
                "x {x}"
            );
        }
        assert_eq!(p.at(-0.1), (0.0, 0.0));
        assert_eq!(p.at(3.1), (0.0, 0.0));
    }

    #[test]
    fn random_slope_is_the_derivative() {
        let spec = IrregularitySpec::default();
        let irr = Irregularity::build(&spec, 0.0, 200.0, Path::new(".")).expect("build");
        for i in 0..50 {
            let x = 30.0 + i as f64 * 3.37;
            let h = 1e-5;
            for k in 0..2 {
                let r = irr.rail(k, x);
                let fd =
                    (irr.rail(k, x + h).vertical_m - irr.rail(k, x - h).vertical_m) / (2.0 * h);
                assert!(
                    (fd - r.vertical_slope).abs() < 1e-7,
                    "x {x}: {fd} vs {}",
                    r.vertical_slope
                );
                let fd = (irr.rail(k, x + h).lateral_m - irr.rail(k, x - h).lateral_m) / (2.0 * h);
                assert!((fd - r.lateral_slope).abs() < 1e-7);
            }
        }
        // the fade-in: nothing at the start
        assert_eq!(irr.rail(0, 0.0).vertical_m, 0.0);
    }
}
