//! Modal identification from a sampled free response (least-squares Prony method).
//!
//! A free response of a linear system is a sum of damped exponentials
//! `y(t_n) = Σ c_k z_kⁿ`, `z_k = e^{λ_k Δt}`. The samples then obey a linear recurrence
//! `y_n = Σ_{j=1}^{p} a_j y_{n−j}`; its coefficients are fitted by least squares, the roots of
//! `zᵖ − a₁zᵖ⁻¹ − … − a_p` give the `λ_k`, and a second least-squares fit the amplitudes `c_k`.
//! Used to measure natural frequencies and damping ratios of the rapier model's free decay,
//! independently of the linear model they are compared with.

use nalgebra::{Complex, DMatrix, DVector};

/// One identified component of the response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Component {
    /// Continuous-time eigenvalue λ [1/s] (Im ≥ 0).
    pub lambda: Complex<f64>,
    /// Magnitude of the component's amplitude in the signal (both conjugates counted).
    pub amplitude: f64,
}

impl Component {
    /// Natural frequency `|λ|/2π` \[Hz\].
    pub fn frequency_hz(&self) -> f64 {
        self.lambda.norm() / (2.0 * std::f64::consts::PI)
    }
    /// Damping ratio `−Re λ / |λ|`.
    pub fn damping_ratio(&self) -> f64 {
        -self.lambda.re / self.lambda.norm()
    }
}

/// Fits `order` exponentials to samples `y` taken every `dt_s` seconds; returns the components
/// with Im λ ≥ 0, largest amplitude first. Returns an empty list when the fit is impossible
/// (too few samples, singular system).
pub fn identify(y: &[f64], dt_s: f64, order: usize) -> Vec<Component> {
    let n = y.len();
    if order == 0 || n < 3 * order || dt_s <= 0.0 {
        return Vec::new();
    }
    let rows = n - order;
    let a = DMatrix::from_fn(rows, order, |r, c| y[r + order - 1 - c]);
    let b = DVector::from_fn(rows, |r, _| y[r + order]);
    let Ok(coef) = a.svd(true, true).solve(&b, 1e-14) else {
        return Vec::new();
    };
    // companion matrix of z^p − a1 z^{p−1} − … − ap
    let mut comp = DMatrix::zeros(order, order);
    for j in 0..order {
        comp[(0, j)] = coef[j];
    }
    for i in 1..order {
        comp[(i, i - 1)] = 1.0;
    }
    // (capped: an uncapped QR iteration may never return, see `eigen`)
    let Ok(roots) = super::eigen::eigenvalues(&comp) else {
        return Vec::new();
    };
    // amplitudes: y_n = Σ c_k z_k^n
    let v = DMatrix::from_fn(n, order, |r, c| roots[c].powu(r as u32));
    let yc = DVector::from_fn(n, |r, _| Complex::new(y[r], 0.0));
    let Ok(c) = v.svd(true, true).solve(&yc, 1e-14) else {
        return Vec::new();
    };
    let mut out: Vec<Component> = roots
        .iter()
        .zip(c.iter())
        .filter(|(z, _)| z.im >= 0.0 && z.norm() > 0.0)
        .map(|(z, ck)| {
            let lambda = z.ln() / dt_s;
            let factor = if z.im.abs() > 1e-12 { 2.0 } else { 1.0 };
            Component {
                lambda,
                amplitude: factor * ck.norm(),
            }
        })
        .collect();
    out.sort_by(|p, q| q.amplitude.total_cmp(&p.amplitude));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_two_damped_modes() {
        let dt = 0.005;
        let (w1, z1, w2, z2): (f64, f64, f64, f64) = (
            2.0 * std::f64::consts::PI * 0.6,
            0.4,
            2.0 * std::f64::consts::PI * 30.0,
            0.1,
        );
        let y: Vec<f64> = (0..800)
            .map(|i| {
                let t = i as f64 * dt;
                let d1 = w1 * (1.0 - z1 * z1).sqrt();
                let d2 = w2 * (1.0 - z2 * z2).sqrt();
                (-z1 * w1 * t).exp() * (d1 * t + 0.3).cos()
                    + 0.1 * (-z2 * w2 * t).exp() * (d2 * t).cos()
            })
            .collect();
        let comps = identify(&y, dt, 6);
        let main = comps[0];
        assert!((main.frequency_hz() - 0.6).abs() < 1e-6, "{main:?}");
        assert!((main.damping_ratio() - 0.4).abs() < 1e-6);
        let second = comps
            .iter()
            .find(|c| (c.frequency_hz() - 30.0).abs() < 0.01)
            .expect("30 Hz mode");
        assert!((second.damping_ratio() - 0.1).abs() < 1e-4);
    }
}
