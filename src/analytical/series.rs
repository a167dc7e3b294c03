//! The series (Maxwell) dampers of the linear model: each damper's stroke a first-order state
//! (see [`crate::suspension::SeriesDamper`]).

use nalgebra::{DMatrix, DVector};

use super::assembly::SeriesAxis;

/// The series (Maxwell) dampers' strokes as first-order states of the linear model.
#[derive(Clone, Debug, Default)]
pub struct SeriesStates {
    /// Force on the free coordinates per unit stroke, `k_s j_fᵀ` (free × nz).
    pub g: DMatrix<f64>,
    /// `(k_s / c) j_f` (nz × free).
    pub a_zq: DMatrix<f64>,
    /// `(k_s / c) j_u` (nz × inputs).
    pub a_zu: DMatrix<f64>,
    /// Relaxation rates `k_s / c` [1/s] (nz).
    pub rate: DVector<f64>,
}

impl SeriesStates {
    /// Number of states.
    pub fn len(&self) -> usize {
        self.rate.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.rate.is_empty()
    }
}

/// The series dampers' state matrices over the free (`fi`) and input (`pi`) coordinates.
pub(super) fn states(axes: &[SeriesAxis], fi: &[usize], pi: &[usize]) -> SeriesStates {
    let nz = axes.len();
    let mut s = SeriesStates {
        g: DMatrix::zeros(fi.len(), nz),
        a_zq: DMatrix::zeros(nz, fi.len()),
        a_zu: DMatrix::zeros(nz, pi.len()),
        rate: DVector::zeros(nz),
    };
    for (z, a) in axes.iter().enumerate() {
        let rate = a.k / a.c;
        s.rate[z] = rate;
        for (r, &i) in fi.iter().enumerate() {
            s.g[(r, z)] = a.k * a.j[(0, i)];
            s.a_zq[(z, r)] = rate * a.j[(0, i)];
        }
        for (r, &i) in pi.iter().enumerate() {
            s.a_zu[(z, r)] = rate * a.j[(0, i)];
        }
    }
    s
}
