//! Eigenvalues of a general real matrix, with a bound on the work.
//!
//! nalgebra's `complex_eigenvalues` runs its implicit double-shift QR iteration without an
//! iteration cap and without the exceptional shifts LAPACK uses to break a stagnating
//! iteration: on nearly repeated pairs (the two bogies of a Co'Co' locomotive at 65 km/h) it
//! never returns. Here the same Schur decomposition (`Schur::try_new`) runs with a cap of
//! [`ITERATIONS_PER_ROW`] × n sweeps; if it stalls, it runs again on an exactly similar
//! matrix that takes the iteration another way — first the matrix balanced by powers of two
//! (Parlett–Reinsch: exact in floating point), then each of those turned by a fixed Householder
//! reflection (orthogonal, eigenvalues kept to rounding); and all of those again with a
//! deflation tolerance of 4ε and 16ε. Only if all of those stall is it an error.

use nalgebra::{Complex, DMatrix, DVector, Schur};

/// Sweeps of the QR iteration allowed per row of the matrix (LAPACK's `dhseqr` allows 30).
pub const ITERATIONS_PER_ROW: usize = 30;

/// The deflation tolerances tried in turn (a subdiagonal entry is taken as zero below this
/// times its two diagonal neighbours): machine precision first; nalgebra's test is stricter
/// than LAPACK's (which also deflates by Ahues and Tisseur's criterion), and on the coach's
/// 52 × 52 running model at one speed of a scan (conicity 0.2) no similar matrix converged at
/// ε while all did at 2ε, to the same eigenvalues. 16ε perturbs them by a few parts in 10¹⁵.
const TOLERANCES: [f64; 3] = [f64::EPSILON, 4.0 * f64::EPSILON, 16.0 * f64::EPSILON];

/// The QR iteration did not converge on any of the similar matrices tried.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "the eigenvalues of the {n} × {n} state matrix did not converge within {} iterations per row \
     (on the matrix, balanced and turned, deflating at up to 16 ε)",
    ITERATIONS_PER_ROW
)]
pub struct NoConvergence {
    /// The matrix's size.
    pub n: usize,
}

/// The eigenvalues of the square matrix `a` (in no particular order).
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, NoConvergence> {
    let n = a.nrows();
    let balanced = balance(a);
    let candidates = [a.clone(), balanced.clone(), turn(a), turn(&balanced)];
    for tol in TOLERANCES {
        for m in &candidates {
            let schur = Schur::try_new(m.clone(), tol, ITERATIONS_PER_ROW * n.max(10));
            if let Some(schur) = schur {
                let eig: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().copied().collect();
                if eig.iter().all(|l| l.re.is_finite() && l.im.is_finite()) {
                    return Ok(eig);
                }
            }
        }
    }
    Err(NoConvergence { n })
}

/// `D⁻¹ A D` with D a diagonal of powers of two that brings each row and its column to similar
/// norms (Parlett & Reinsch 1969, as LAPACK's `dgebal` scales; exact: powers of two scale
/// without rounding).
fn balance(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let mut m = a.clone();
    for _ in 0..100 {
        let mut done = true;
        for i in 0..n {
            let mut c: f64 = (0..n).filter(|&j| j != i).map(|j| m[(j, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&j| j != i).map(|j| m[(i, j)].abs()).sum();
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            while c < r / 2.0 {
                f *= 2.0;
                c *= 4.0;
            }
            while c > r * 2.0 {
                f /= 2.0;
                c /= 4.0;
            }
            if (c + r) / f < 0.95 * s {
                done = false;
                for j in 0..n {
                    m[(i, j)] /= f;
                    m[(j, i)] *= f;
                }
            }
        }
        if done {
            break;
        }
    }
    m
}

/// `H A H` with H = I − 2 v vᵀ/|v|², v a fixed vector with no symmetry (orthogonal and its
/// own inverse: the eigenvalues are kept to rounding).
fn turn(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let v = DVector::from_fn(n, |i, _| {
        1.0 + 0.618_033_988_749_895 * ((i * 7 + 3) % 11) as f64
    });
    let h = DMatrix::identity(n, n) - (&v * v.transpose()) * (2.0 / v.norm_squared());
    &h * a * &h
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sorted(mut v: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
        v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        v
    }

    #[test]
    fn balanced_and_turned_matrices_keep_the_eigenvalues() {
        // a damped two-mass chain in first-order form, badly scaled
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                0.0, 0.0, 1.0, 0.0, //
                0.0, 0.0, 0.0, 1.0, //
                -2e6, 1e6, -30.0, 10.0, //
                1e3, -1e3, 0.01, -0.02,
            ],
        );
        let reference = sorted(a.clone().complex_eigenvalues().iter().copied().collect());
        for m in [balance(&a), turn(&a)] {
            let e = sorted(m.complex_eigenvalues().iter().copied().collect());
            for (x, y) in e.iter().zip(&reference) {
                assert!((x - y).norm() <= 1e-9 * y.norm().max(1.0), "{x} vs {y}");
            }
        }
        let e = sorted(eigenvalues(&a).expect("converges"));
        for (x, y) in e.iter().zip(&reference) {
            assert!((x - y).norm() <= 1e-9 * y.norm().max(1.0));
        }
    }

    #[test]
    fn exactly_repeated_pairs_converge() {
        // two identical undamped oscillators, uncoupled: the pairs ±i ω repeat exactly
        let w2 = 4.0e4;
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                0.0, 0.0, 1.0, 0.0, //
                0.0, 0.0, 0.0, 1.0, //
                -w2, 0.0, 0.0, 0.0, //
                0.0, -w2, 0.0, 0.0,
            ],
        );
        let e = eigenvalues(&a).expect("converges");
        assert_eq!(e.len(), 4);
        for l in e {
            assert!(
                l.re.abs() < 1e-9 && (l.im.abs() - 200.0).abs() < 1e-9,
                "{l}"
            );
        }
    }
}
