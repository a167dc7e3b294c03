//! Transforms of real sequences of length 2n that are even (`x[2n − j] = x[j]`) or odd
//! (`x[2n − j] = −x[j]`), given by their first terms: the discrete cosine and sine
//! transforms of type I, each by one real FFT of length n instead of 2n (the pre- and
//! post-processing of Press et al., Numerical Recipes, §12.3, `cosft1` and `sinft`, derived
//! again below for the `e^{−2πi jk/n}` convention).
//!
//! Even: with `g_j = ½(f_j + f_{n−j}) − sin(πj/n)(f_j − f_{n−j})` and G its transform,
//! `F_k = ½(f_0 + (−1)^k f_n) + Σ_{j=1}^{n−1} f_j cos(πjk/n)` is `F_{2k} = Re G_k` and
//! `F_{2k+1} = F_{2k−1} − Im G_k` (the symmetric part of g carries the even terms, the
//! antisymmetric part times the sine the differences of the odd ones), `F_1` summed directly.
//! Odd: with `g_j = sin(πj/n)(f_j + f_{n−j}) + ½(f_j − f_{n−j})`,
//! `S_k = Σ_{j=1}^{n−1} f_j sin(πjk/n)` is `S_{2k} = −Im G_k`, `S_{2k+1} = S_{2k−1} + Re G_k`,
//! `S_1 = Re G_0 / 2`.

use std::sync::Arc;

use rustfft::num_complex::Complex64;

use super::fft2::real_forward_plan;

/// The even and odd transforms of half length `n` (even).
pub(crate) struct Symmetric {
    n: usize,
    r2c: Arc<dyn realfft::RealToComplex<f64>>,
    /// `cos(πj/n)`, `sin(πj/n)`, j = 0 … n/2.
    cos: Vec<f64>,
    sin: Vec<f64>,
    g: Vec<f64>,
    /// The input, zero-padded to n + 1 terms.
    f: Vec<f64>,
    spec: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl Symmetric {
    /// The transforms of half length `n`; `None` unless `n` is even and at least 2.
    pub(crate) fn new(n: usize) -> Option<Self> {
        if n < 2 || n % 2 == 1 {
            return None;
        }
        let r2c = real_forward_plan(n);
        let h = n / 2;
        let angle = |j: usize| std::f64::consts::PI * j as f64 / n as f64;
        Some(Self {
            n,
            cos: (0..=h).map(|j| angle(j).cos()).collect(),
            sin: (0..=h).map(|j| angle(j).sin()).collect(),
            g: vec![0.0; n],
            f: vec![0.0; n + 1],
            spec: vec![Complex64::new(0.0, 0.0); h + 1],
            scratch: vec![Complex64::new(0.0, 0.0); r2c.get_scratch_len()],
            r2c,
        })
    }

    /// `f` zero-padded to n + 1 terms into `self.f`.
    fn pad(&mut self, f: &[f64]) {
        let len = f.len().min(self.n + 1);
        self.f[..len].copy_from_slice(&f[..len]);
        self.f[len..].fill(0.0);
    }

    /// `out[k] = f_0 + (−1)^k f_n + 2 Σ_{j=1}^{n−1} f_j cos(πjk/n)`, k = 0 … n: the transform
    /// of the even sequence of length 2n. `f` holds `f_0, f_1, …` (at most n + 1 terms, zero
    /// beyond); `out` n + 1 long.
    pub(crate) fn even(&mut self, f: &[f64], out: &mut [f64]) {
        self.pad(f);
        let (n, h) = (self.n, self.n / 2);
        let (at, g) = (&self.f, &mut self.g);
        let mut f1 = 0.5 * (at[0] - at[n]);
        g[0] = 0.5 * (at[0] + at[n]);
        for j in 1..=h {
            let (a, b) = (at[j], at[n - j]);
            let (s, d) = (0.5 * (a + b), a - b);
            g[j] = s - self.sin[j] * d;
            g[n - j] = s + self.sin[j] * d;
            // cos(π(n − j)/n) = −cos(πj/n)
            f1 += self.cos[j] * d;
        }
        // lengths are the plan's: cannot fail
        let _ = self
            .r2c
            .process_with_scratch(g, &mut self.spec, &mut self.scratch);
        let mut odd = f1;
        out[1] = 2.0 * odd;
        for (k, z) in self.spec.iter().enumerate() {
            out[2 * k] = 2.0 * z.re;
            if k > 0 && 2 * k < n {
                odd -= z.im;
                out[2 * k + 1] = 2.0 * odd;
            }
        }
    }

    /// `out[k] = −2 Σ_{j=1}^{n−1} f_j sin(πjk/n)`, k = 0 … n: the imaginary part of the
    /// transform of the odd sequence of length 2n (its real part is zero). `f` holds
    /// `f_0, f_1, …` (`f_0` is not used; at most n terms, zero beyond); `out` n + 1 long.
    pub(crate) fn odd(&mut self, f: &[f64], out: &mut [f64]) {
        self.pad(f);
        let (n, h) = (self.n, self.n / 2);
        let (at, g) = (&self.f, &mut self.g);
        g[0] = 0.0;
        for j in 1..=h {
            let (a, b) = (at[j], at[n - j]);
            let (s, d) = (self.sin[j] * (a + b), 0.5 * (a - b));
            g[j] = s + d;
            g[n - j] = s - d;
        }
        let _ = self
            .r2c
            .process_with_scratch(g, &mut self.spec, &mut self.scratch);
        let mut odd = 0.5 * self.spec[0].re;
        out[0] = 0.0;
        out[1] = -2.0 * odd;
        for (k, z) in self.spec.iter().enumerate().skip(1) {
            out[2 * k] = 2.0 * z.im;
            if 2 * k < n {
                odd += z.re;
                out[2 * k + 1] = -2.0 * odd;
            }
        }
        out[n] = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_transforms_are_the_cosine_and_sine_sums() {
        for n in [2, 4, 6, 10, 30, 90] {
            let mut sym = Symmetric::new(n).expect("even n");
            for len in [1, n / 2, n, n + 1] {
                let f: Vec<f64> = (0..len)
                    .map(|j| ((j * 37 + 11) % 17) as f64 - 7.5)
                    .collect();
                let scale: f64 = f.iter().map(|v| v.abs()).sum();
                let at = |j: usize| f.get(j).copied().unwrap_or(0.0);
                let mut out = vec![f64::NAN; n + 1];
                sym.even(&f, &mut out);
                for (k, got) in out.iter().enumerate() {
                    let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                    let want = at(0)
                        + sign * at(n)
                        + 2.0
                            * (1..n)
                                .map(|j| {
                                    at(j) * (std::f64::consts::PI * (j * k) as f64 / n as f64).cos()
                                })
                                .sum::<f64>();
                    assert!(
                        (got - want).abs() < 1e-13 * scale,
                        "even n {n} len {len} k {k}: {got} vs {want}"
                    );
                }
                if len > n {
                    continue; // f_n must be zero for an odd sequence
                }
                sym.odd(&f, &mut out);
                for (k, got) in out.iter().enumerate() {
                    let want = -2.0
                        * (1..n)
                            .map(|j| {
                                at(j) * (std::f64::consts::PI * (j * k) as f64 / n as f64).sin()
                            })
                            .sum::<f64>();
                    assert!(
                        (got - want).abs() < 1e-13 * scale,
                        "odd n {n} len {len} k {k}: {got} vs {want}"
                    );
                }
            }
        }
        assert!(Symmetric::new(45).is_none() && Symmetric::new(0).is_none());
    }
}
