//! Time integration of the linear model's response to prescribed inputs.

use nalgebra::{DMatrix, DVector};

use super::LinearModel;

impl LinearModel {
    /// Integrates the response to prescribed inputs from rest with the classical fourth-order
    /// Runge–Kutta scheme at step `dt_s`, for `steps` steps. `input(t)` returns (u, u̇);
    /// `record(t, q, q̇, u, u̇)` is called at t = 0 and after every step. The series dampers'
    /// strokes are integrated with the rest (from zero).
    pub fn simulate(
        &self,
        dt_s: f64,
        steps: usize,
        input: impl Fn(f64) -> (DVector<f64>, DVector<f64>),
        mut record: impl FnMut(f64, &DVector<f64>, &DVector<f64>, &DVector<f64>, &DVector<f64>),
    ) {
        let n = self.n_free();
        let nz = self.series.len();
        let m_inv = self
            .m
            .clone()
            .try_inverse()
            .unwrap_or_else(|| DMatrix::identity(n, n));
        let s = &self.series;
        // the state's rates: (q̇, q̈, ż)
        let rates = |t: f64, q: &DVector<f64>, v: &DVector<f64>, z: &DVector<f64>| {
            let (u, ud) = input(t);
            let mut f = -(&self.k * q) - &self.c * v - &self.k_u * &u - &self.c_u * &ud;
            let mut zd = DVector::zeros(nz);
            if nz > 0 {
                f += &s.g * z;
                zd = &s.a_zq * q + &s.a_zu * &u - s.rate.component_mul(z);
            }
            (v.clone(), &m_inv * f, zd)
        };
        let mut q = DVector::zeros(n);
        let mut v = DVector::zeros(n);
        let mut z = DVector::zeros(nz);
        let (u0, ud0) = input(0.0);
        record(0.0, &q, &v, &u0, &ud0);
        for step in 0..steps {
            let t = step as f64 * dt_s;
            let h = dt_s;
            let k1 = rates(t, &q, &v, &z);
            let k2 = rates(
                t + h / 2.0,
                &(&q + &k1.0 * (h / 2.0)),
                &(&v + &k1.1 * (h / 2.0)),
                &(&z + &k1.2 * (h / 2.0)),
            );
            let k3 = rates(
                t + h / 2.0,
                &(&q + &k2.0 * (h / 2.0)),
                &(&v + &k2.1 * (h / 2.0)),
                &(&z + &k2.2 * (h / 2.0)),
            );
            let k4 = rates(
                t + h,
                &(&q + &k3.0 * h),
                &(&v + &k3.1 * h),
                &(&z + &k3.2 * h),
            );
            q += (&k1.0 + &k2.0 * 2.0 + &k3.0 * 2.0 + &k4.0) * (h / 6.0);
            v += (&k1.1 + &k2.1 * 2.0 + &k3.1 * 2.0 + &k4.1) * (h / 6.0);
            z += (&k1.2 + &k2.2 * 2.0 + &k3.2 * 2.0 + &k4.2) * (h / 6.0);
            let t1 = t + h;
            let (u, ud) = input(t1);
            record(t1, &q, &v, &u, &ud);
        }
    }
}
