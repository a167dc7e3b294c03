//! Signal processing of the results as post-processing standards prescribe it: analog
//! second-order sections turned digital by the bilinear transform (frequencies prewarped),
//! run forward or forward and backward (zero phase), and the Butterworth low pass of EN 14363's
//! force evaluation.
//!
//! The filters are written out here rather than taken from a crate: the standards give them as
//! analog transfer functions (Butterworth poles, EN 12299's weighting stages), which the
//! bilinear transform of one second-order section covers in a few lines.

use std::f64::consts::PI;

/// An analog second-order section `H(s) = (b₀ + b₁ s + b₂ s²) / (a₀ + a₁ s + a₂ s²)`, s in
/// rad/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnalogSection {
    /// Numerator coefficients b₀, b₁, b₂.
    pub b: [f64; 3],
    /// Denominator coefficients a₀, a₁, a₂.
    pub a: [f64; 3],
}

impl AnalogSection {
    /// The response at frequency `f_hz` \[Hz\]: (magnitude, phase \[rad\]).
    pub fn response(&self, f_hz: f64) -> (f64, f64) {
        let w = 2.0 * PI * f_hz;
        // H(iω) = (b₀ − b₂ω² + i b₁ω) / (a₀ − a₂ω² + i a₁ω)
        let (nr, ni) = (self.b[0] - self.b[2] * w * w, self.b[1] * w);
        let (dr, di) = (self.a[0] - self.a[2] * w * w, self.a[1] * w);
        let mag = (nr.hypot(ni)) / (dr.hypot(di));
        (mag, ni.atan2(nr) - di.atan2(dr))
    }
}

/// A digital second-order section (normalised: a₀ = 1), direct form II transposed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
}

impl Biquad {
    /// The bilinear transform of `analog` at sampling rate `fs_hz` \[Hz\], prewarped so that the
    /// digital response equals the analog one exactly at `warp_hz` \[Hz\] (the section's
    /// characteristic frequency).
    pub fn bilinear(analog: &AnalogSection, fs_hz: f64, warp_hz: f64) -> Self {
        let w = 2.0 * PI * warp_hz;
        // s = k (1 − z⁻¹)/(1 + z⁻¹), k = ω / tan(ω T / 2)
        let k = w / (w / (2.0 * fs_hz)).tan();
        let [b0, b1, b2] = analog.b;
        let [a0, a1, a2] = analog.a;
        let (k2, n0, n1, n2) = (k * k, b0, b1 * k, b2 * k * k);
        let (d0, d1, d2) = (a0, a1 * k, a2 * k2);
        let den = d0 + d1 + d2;
        Self {
            b: [
                (n0 + n1 + n2) / den,
                2.0 * (n0 - n2) / den,
                (n0 - n1 + n2) / den,
            ],
            a: [2.0 * (d0 - d2) / den, (d0 - d1 + d2) / den],
        }
    }

    /// The digital response at `f_hz` \[Hz\] for sampling rate `fs_hz`: (magnitude, phase).
    pub fn response(&self, f_hz: f64, fs_hz: f64) -> (f64, f64) {
        let t = 2.0 * PI * f_hz / fs_hz;
        let z = |c: [f64; 3]| {
            let re = c[0] + c[1] * t.cos() + c[2] * (2.0 * t).cos();
            let im = -(c[1] * t.sin() + c[2] * (2.0 * t).sin());
            (re, im)
        };
        let (nr, ni) = z(self.b);
        let (dr, di) = z([1.0, self.a[0], self.a[1]]);
        (nr.hypot(ni) / dr.hypot(di), ni.atan2(nr) - di.atan2(dr))
    }

    /// The gain at zero frequency.
    fn dc_gain(&self) -> f64 {
        (self.b[0] + self.b[1] + self.b[2]) / (1.0 + self.a[0] + self.a[1])
    }

    /// Filters `x` in place, starting from the steady state of its first value (as if it had
    /// been constant before).
    fn run(&self, x: &mut [f64]) {
        let Some(&x0) = x.first() else { return };
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        // steady state of DF2T at constant input x0 (output y0 = g x0)
        let y0 = self.dc_gain() * x0;
        let mut s2 = b2 * x0 - a2 * y0;
        let mut s1 = b1 * x0 - a1 * y0 + s2;
        for v in x.iter_mut() {
            let xi = *v;
            let y = b0 * xi + s1;
            s1 = b1 * xi - a1 * y + s2;
            s2 = b2 * xi - a2 * y;
            *v = y;
        }
    }
}

/// A cascade of digital sections.
#[derive(Clone, Debug, PartialEq)]
pub struct Filter {
    sections: Vec<Biquad>,
}

impl Filter {
    /// A cascade of `sections`.
    pub fn new(sections: Vec<Biquad>) -> Self {
        Self { sections }
    }

    /// The Butterworth low pass of order `order` (even, ≥ 2) with cut-off `fc_hz` at sampling
    /// rate `fs_hz` \[Hz\]: its analog poles at angles π(2k + 1)/(2n), each conjugate pair a
    /// section, prewarped at the cut-off.
    pub fn butterworth_low_pass(order: usize, fc_hz: f64, fs_hz: f64) -> Self {
        let wc = 2.0 * PI * fc_hz;
        let sections = (0..order / 2)
            .map(|k| {
                // pair k: s² + 2 sin(θ) ωc s + ωc², θ = π(2k + 1)/(2n)
                let theta = PI * (2 * k + 1) as f64 / (2 * order) as f64;
                let analog = AnalogSection {
                    b: [wc * wc, 0.0, 0.0],
                    a: [wc * wc, 2.0 * theta.sin() * wc, 1.0],
                };
                Biquad::bilinear(&analog, fs_hz, fc_hz)
            })
            .collect();
        Self { sections }
    }

    /// The response at `f_hz` for sampling rate `fs_hz`: (magnitude, phase \[rad\]).
    pub fn response(&self, f_hz: f64, fs_hz: f64) -> (f64, f64) {
        self.sections.iter().fold((1.0, 0.0), |(m, p), s| {
            let (ms, ps) = s.response(f_hz, fs_hz);
            (m * ms, p + ps)
        })
    }

    /// `x` filtered forward (causal), from the steady state of its first value.
    pub fn forward(&self, x: &[f64]) -> Vec<f64> {
        let mut y = x.to_vec();
        for s in &self.sections {
            s.run(&mut y);
        }
        y
    }

    /// `x` filtered forward and backward: zero phase, the magnitude response squared. Each end
    /// is extended over `pad` samples (the filter's settling) by its odd reflection about the
    /// end value of a straight line fitted to the last `fit` samples (a reflection about the
    /// last sample itself would carry that sample's high-frequency excursion into the whole
    /// extension as an offset), so that the ends are neither pulled towards zero nor shifted.
    pub fn zero_phase(&self, x: &[f64], pad: usize, fit: usize) -> Vec<f64> {
        let n = x.len();
        if n < 2 {
            return x.to_vec();
        }
        let pad = pad.min(n - 1);
        let fit = fit.clamp(2, n);
        let start = end_value(x[..fit].iter().rev().copied());
        let end = end_value(x[n - fit..].iter().copied());
        let mut ext = Vec::with_capacity(n + 2 * pad);
        ext.extend((1..=pad).rev().map(|i| 2.0 * start - x[i]));
        ext.extend_from_slice(x);
        ext.extend((1..=pad).map(|i| 2.0 * end - x[n - 1 - i]));
        let mut y = self.forward(&ext);
        y.reverse();
        let mut y = self.forward(&y);
        y.reverse();
        y[pad..pad + n].to_vec()
    }
}

/// The value at the last of `values` (equally spaced) of their least-squares straight line.
fn end_value(values: impl ExactSizeIterator<Item = f64>) -> f64 {
    let n = values.len() as f64;
    let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
    for (i, v) in values.enumerate() {
        let x = i as f64;
        sx += x;
        sy += v;
        sxx += x * x;
        sxy += x * v;
    }
    let den = n * sxx - sx * sx;
    if den.abs() < f64::EPSILON {
        return sy / n.max(1.0);
    }
    let slope = (n * sxy - sx * sy) / den;
    let intercept = (sy - slope * sx) / n;
    intercept + slope * (n - 1.0)
}

/// Samples at each end of a [`low_pass_zero_phase`] signal still settling from the end's
/// extension: three time constants of the slowest pole, 63 at 20 Hz and 1 kHz.
pub fn low_pass_settling_samples(fc_hz: f64, fs_hz: f64) -> usize {
    (3.0 / ((PI / 8.0).sin() * 2.0 * PI * fc_hz) * fs_hz).ceil() as usize
}

/// The force low pass of EN 14363's evaluation: 4th-order Butterworth at `fc_hz` (20 Hz for
/// the wheel forces), forward and backward, over samples at `fs_hz`.
pub fn low_pass_zero_phase(x: &[f64], fc_hz: f64, fs_hz: f64) -> Vec<f64> {
    let f = Filter::butterworth_low_pass(4, fc_hz, fs_hz);
    // the slowest pole decays as e^(−sin(π/8) ωc t): 8 time constants of padding, the ends
    // lines fitted over two
    let tau_s = 1.0 / ((PI / 8.0).sin() * 2.0 * PI * fc_hz);
    let pad = (8.0 * tau_s * fs_hz).ceil() as usize;
    f.zero_phase(x, pad, (2.0 * tau_s * fs_hz).ceil() as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn butterworth_magnitude_is_the_closed_form_of_the_bilinear_design() {
        // |H(e^{iωT})|² = 1 / (1 + (tan(ωT/2) / tan(ωc T/2))^(2n)) for the prewarped design
        let (fs, fc) = (1000.0, 20.0);
        for order in [2usize, 4, 6] {
            let f = Filter::butterworth_low_pass(order, fc, fs);
            for hz in [0.5, 5.0, 15.0, 20.0, 25.0, 50.0, 120.0, 400.0] {
                let r = (PI * hz / fs).tan() / (PI * fc / fs).tan();
                let expected = 1.0 / (1.0 + r.powi(2 * order as i32)).sqrt();
                let (m, _) = f.response(hz, fs);
                assert!(
                    (m - expected).abs() < 1e-12,
                    "order {order} at {hz} Hz: {m} vs {expected}"
                );
            }
        }
    }

    #[test]
    fn zero_phase_filtering_passes_slow_signals_without_lag_and_removes_fast_ones() {
        let fs = 1000.0;
        let n = 4000;
        let t: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
        // 2 Hz (passed, |H|² = 1 − 1e-11) plus 150 Hz (removed, |H|² ≈ 1e-7)
        // (ending where the fast part is at −0.40: the ends must not take it as an offset)
        let x: Vec<f64> = t
            .iter()
            .map(|&t| 3.0 + (2.0 * PI * 2.0 * t).sin() + 0.5 * (2.0 * PI * 150.0 * t).sin())
            .collect();
        let y = low_pass_zero_phase(&x, 20.0, fs);
        let err = |i: usize| (y[i] - 3.0 - (2.0 * PI * 2.0 * t[i]).sin()).abs();
        // the ends, within a line fit's residual of the fast part (reflected about the last
        // sample, 0.40 of it offset the whole extension)
        let worst = (0..n).map(err).fold(0.0, f64::max);
        assert!(worst < 0.06, "{worst}");
        // settled within three time constants of the slowest pole (63 samples)
        let settled = (63..n - 63).map(err).fold(0.0, f64::max);
        assert!(settled < 2.5e-3, "{settled}");
        // away from the ends, to the filter's gain
        let inner = (500..3500).map(err).fold(0.0, f64::max);
        assert!(inner < 1e-6, "{inner}");
    }

    #[test]
    fn a_bilinear_section_matches_its_analog_prototype_at_the_warping_frequency() {
        let analog = AnalogSection {
            b: [1.0, 0.3, 0.0],
            a: [4.0, 0.7, 0.05],
        };
        let fs = 400.0;
        let f0 = 7.0;
        let d = Biquad::bilinear(&analog, fs, f0);
        let (ma, pa) = analog.response(f0);
        let (md, pd) = d.response(f0, fs);
        assert!((ma - md).abs() < 1e-12 && (pa - pd).abs() < 1e-12);
        assert!((d.dc_gain() - 0.25).abs() < 1e-12);
    }
}
