//! The normal approaches of a wheel's contact points on a flexible rail, implicit in the rail's
//! motion over the coming step.

use smallvec::SmallVec;

/// Normal approaches of the contact points of one wheel on a flexible rail, implicit in the
/// rail's motion over the coming step.
///
/// Point i has the geometric approach `approach_m[i]` (rail where it is now, plus its motion
/// over the step without contact forces), a Hertz law N_i = K_i δ^{3/2} (K_i from
/// `stiffness[i]`), and the rail gives way by Σ_j C_ij N_j along its normal, C_ij the one-step
/// compliance between the points. Returns the δ_i − Σ_j C_ij N_j that satisfy all laws at
/// once (Newton's method; at most four points are coupled, more are treated alone).
pub fn implicit_approaches(
    approach_m: &[f64],
    stiffness: &[f64],
    compliance: &dyn Fn(usize, usize) -> f64,
) -> SmallVec<[f64; 4]> {
    let n = approach_m.len();
    if n > 4 {
        return approach_m
            .iter()
            .enumerate()
            .map(|(i, &d)| single(d, compliance(i, i) * stiffness[i]))
            .collect();
    }
    if n == 1 {
        return smallvec::smallvec![single(approach_m[0], compliance(0, 0) * stiffness[0])];
    }
    coupled(approach_m, stiffness, compliance)
}

/// One point alone: `s + c K s^{3/2} = δ` for `δ = d`, `ck = c K`.
fn single(d: f64, ck: f64) -> f64 {
    // s + c K s^{3/2} = δ: Newton from above, starting at the smaller of the two bounds
    // s ≤ δ and s ≤ (δ / c K)^{2/3} (both terms are positive)
    if !(d > 0.0) {
        return 0.0;
    }
    let mut s = if ck > 0.0 {
        d.min((d / ck).powf(2.0 / 3.0))
    } else {
        d
    };
    for _ in 0..50 {
        let r = s.sqrt();
        let step = (s + ck * s * r - d) / (1.0 + 1.5 * ck * r);
        s = (s - step).max(0.0);
        if !(step.abs() >= 1e-7 * d) {
            break;
        }
    }
    s
}

/// Two to four coupled points (see [`implicit_approaches`]).
fn coupled(
    approach_m: &[f64],
    stiffness: &[f64],
    compliance: &dyn Fn(usize, usize) -> f64,
) -> SmallVec<[f64; 4]> {
    let n = approach_m.len();
    // unknowns: the approaches s_i; h_i(s) = s_i + Σ_j C_ij K_j s_j^{3/2} − δ_i = 0, convex
    // and increasing, so Newton's method from s = δ comes down monotonically. Its error
    // squares each step (relative error after a step ≤ ¼ of the square of the step's relative
    // size), so a step below 1e-7 of the approach leaves an error below 1e-14.
    let mut ck = [[0.0f64; 4]; 4];
    let mut positive = true;
    for (i, row) in ck.iter_mut().enumerate().take(n) {
        for (j, e) in row.iter_mut().enumerate().take(n) {
            *e = compliance(i, j) * stiffness[j];
            positive &= *e >= 0.0;
        }
    }
    let mut s: SmallVec<[f64; 4]> = approach_m.iter().map(|&d| d.max(0.0)).collect();
    let scale = s.iter().fold(0.0f64, |m, &v| m.max(v));
    if scale == 0.0 {
        return s;
    }
    if positive {
        // with no negative coupling each s_i is also below (δ_i / C_ii K_i)^{2/3}
        for (i, si) in s.iter_mut().enumerate() {
            if ck[i][i] > 0.0 {
                *si = si.min((*si / ck[i][i]).powf(2.0 / 3.0));
            }
        }
    }
    for _ in 0..50 {
        let mut jac = [[0.0f64; 4]; 4];
        let mut r = [0.0f64; 4];
        let mut sq = [0.0f64; 4];
        for j in 0..n {
            sq[j] = s[j].max(0.0).sqrt();
        }
        for i in 0..n {
            r[i] = s[i] - approach_m[i];
            for j in 0..n {
                r[i] += ck[i][j] * s[j].max(0.0) * sq[j];
                jac[i][j] = 1.5 * ck[i][j] * sq[j];
            }
            jac[i][i] += 1.0;
        }
        let det = (n == 2).then(|| jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0]);
        let dx = if let Some(det) = det.filter(|d| d.abs() > 1e-12) {
            [
                (r[0] * jac[1][1] - r[1] * jac[0][1]) / det,
                (r[1] * jac[0][0] - r[0] * jac[1][0]) / det,
                0.0,
                0.0,
            ]
        } else {
            solve_small(&mut jac, &mut r, n)
        };
        let mut largest: f64 = 0.0;
        for i in 0..n {
            s[i] = (s[i] - dx[i]).max(0.0);
            largest = largest.max(dx[i].abs());
        }
        if !(largest >= 1e-7 * scale) {
            break;
        }
    }
    s
}

/// Gaussian elimination with partial pivoting on an n ≤ 4 system.
fn solve_small(a: &mut [[f64; 4]; 4], b: &mut [f64; 4], n: usize) -> [f64; 4] {
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap_or(c);
        a.swap(c, p);
        b.swap(c, p);
        let d = a[c][c];
        if d.abs() < 1e-300 {
            continue;
        }
        for r in c + 1..n {
            let m = a[r][c] / d;
            let pivot_row = a[c];
            for (x, p) in a[r][c..n].iter_mut().zip(&pivot_row[c..n]) {
                *x -= m * p;
            }
            b[r] -= m * b[c];
        }
    }
    let mut x = [0.0; 4];
    for c in (0..n).rev() {
        let s: f64 = (c + 1..n).map(|k| a[c][k] * x[k]).sum();
        x[c] = if a[c][c].abs() < 1e-300 {
            0.0
        } else {
            (b[c] - s) / a[c][c]
        };
    }
    x
}

#[cfg(test)]
mod tests {
    use super::implicit_approaches;

    #[test]
    fn implicit_approaches_solve_their_equations() {
        // s_i + Σ_j C_ij K_j s_j^{3/2} = δ_i, from soft to stiff rails, one and two points
        let k = 8e10; // a Hertz constant of the coach's contact [N/m^{3/2}]
        for c in [0.0, 1e-9, 1e-8, 1e-7, 1e-6] {
            for d in [1e-7, 5e-5, 2e-4] {
                let s = implicit_approaches(&[d], &[k], &|_, _| c)[0];
                let r = s + c * k * s * s.sqrt() - d;
                assert!(
                    s >= 0.0 && r.abs() < 1e-10 * d,
                    "c {c} δ {d}: s {s}, residual {r}"
                );
                let cc = [[c, 0.3 * c], [0.3 * c, 2.0 * c]];
                let two = implicit_approaches(&[d, 0.5 * d], &[k, 2.0 * k], &|i, j| cc[i][j]);
                for i in 0..2 {
                    let r = two[i]
                        + (0..2)
                            .map(|j| cc[i][j] * [k, 2.0 * k][j] * two[j] * two[j].sqrt())
                            .sum::<f64>()
                        - [d, 0.5 * d][i];
                    assert!(r.abs() < 1e-10 * d, "two points: residual {r}");
                }
            }
        }
        assert_eq!(implicit_approaches(&[-1e-5], &[k], &|_, _| 1e-8)[0], 0.0);
    }
}
