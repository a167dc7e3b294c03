//! Four LDLᵀ factorisations solved together as the four lanes of one SIMD vector.

use super::BandedLdl;

/// Four LDLᵀ factorisations laid out for substitutions on four right-hand sides at once as
/// the four lanes of one SIMD register (one system per lane; the left and right rail of a
/// uniform plane share their matrix), padded to a common size and half-bandwidth (padding rows
/// are identity, padding band entries zero).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct QuadLdl {
    n: [usize; 4],
    b: usize,
    /// Row i: l_{i, i−b} … l_{i, i−1} per lane.
    rows: Vec<[f64; 4]>,
    /// Column j: l_{j+1, j} … l_{j+b, j} per lane.
    cols: Vec<[f64; 4]>,
    d_inv: Vec<[f64; 4]>,
}

/// Widest half-bandwidth [`QuadLdl`] takes.
pub const QUAD_MAX_BAND: usize = 8;

impl QuadLdl {
    /// One factorisation per lane; `None` if the widest band exceeds [`QUAD_MAX_BAND`].
    pub fn new4(fs: [&BandedLdl<f64>; 4]) -> Option<QuadLdl> {
        let b = fs.iter().map(|f| f.b).max().unwrap_or(1).max(1);
        if b > QUAD_MAX_BAND {
            return None;
        }
        let n = fs.iter().map(|f| f.n).max().unwrap_or(0);
        // l_ij of one factorisation (zero outside its band and size)
        let entry = |m: &BandedLdl<f64>, i: usize, j: usize| -> f64 {
            if i < m.n && i > j && i - j <= m.b {
                m.l[j * (m.b + 1) + (i - j)]
            } else {
                0.0
            }
        };
        let mut rows = vec![[0.0; 4]; n * b];
        let mut cols = vec![[0.0; 4]; n * b];
        let mut d_inv = vec![[1.0; 4]; n];
        for i in 0..n {
            for k in 0..b {
                if let Some(j) = (i + k).checked_sub(b) {
                    rows[i * b + k] = fs.map(|f| entry(f, i, j));
                }
                cols[i * b + k] = fs.map(|f| entry(f, i + k + 1, i));
            }
            d_inv[i] = fs.map(|f| f.d_inv.get(i).copied().unwrap_or(1.0));
        }
        Some(QuadLdl {
            n: fs.map(|f| f.n),
            b,
            rows,
            cols,
            d_inv,
        })
    }

    /// Solves the four systems in place, each right-hand side on its lane. `scratch` holds
    /// the padded lane buffer between calls.
    pub fn solve4(&self, xs: [&mut [f64]; 4], scratch: &mut Vec<[f64; 4]>) {
        let (b, n) = (self.b, self.n.iter().copied().max().unwrap_or(0));
        scratch.resize(n + 2 * b, [0.0; 4]);
        // zeros in the padding and past the end of each shorter system (everything else is
        // written below)
        scratch[..b].fill([0.0; 4]);
        scratch[b + n..].fill([0.0; 4]);
        for (l, x) in xs.iter().enumerate() {
            let m = x.len().min(n);
            for (o, &v) in scratch[b..b + m].iter_mut().zip(x.iter()) {
                o[l] = v;
            }
            for o in &mut scratch[b + m..b + n] {
                o[l] = 0.0;
            }
        }
        quad_dispatch(self, scratch);
        for (l, x) in xs.into_iter().enumerate() {
            for (o, v) in scratch[b..b + n].iter().zip(x.iter_mut()) {
                *v = o[l];
            }
        }
    }
}

/// The four-lane kernels for each half-bandwidth, compiled for AVX2 too and picked at run time.
#[multiversion::multiversion(targets("x86_64+avx2+fma", "x86_64+sse4.1"))]
fn quad_dispatch(f: &QuadLdl, xp: &mut [[f64; 4]]) {
    match f.b {
        1 => quad_kernel::<1>(f, xp),
        2 => quad_kernel::<2>(f, xp),
        3 => quad_kernel::<3>(f, xp),
        4 => quad_kernel::<4>(f, xp),
        5 => quad_kernel::<5>(f, xp),
        6 => quad_kernel::<6>(f, xp),
        7 => quad_kernel::<7>(f, xp),
        _ => quad_kernel::<8>(f, xp),
    }
}

/// Forward substitution L z = r (farthest term first, so only the last waits on row i − 1),
/// then D Lᵀ x = z (nearest term last), on the buffer with B padding entries at each end.
#[inline(always)]
fn quad_kernel<const B: usize>(f: &QuadLdl, xp: &mut [[f64; 4]]) {
    let n = f.n.iter().copied().max().unwrap_or(0);
    for i in 0..n {
        let Ok(row) = <&[[f64; 4]; B]>::try_from(&f.rows[i * B..i * B + B]) else {
            return;
        };
        let (head, tail) = xp[i..i + B + 1].split_at_mut(B);
        let Ok(win) = <&[[f64; 4]; B]>::try_from(&*head) else {
            return;
        };
        let mut s = tail[0];
        for k in 0..B {
            for l in 0..4 {
                s[l] -= row[k][l] * win[k][l];
            }
        }
        tail[0] = s;
    }
    for j in (0..n).rev() {
        let Ok(col) = <&[[f64; 4]; B]>::try_from(&f.cols[j * B..j * B + B]) else {
            return;
        };
        let (head, tail) = xp[B + j..B + j + B + 1].split_at_mut(1);
        let Ok(win) = <&[[f64; 4]; B]>::try_from(&*tail) else {
            return;
        };
        let d = f.d_inv[j];
        let mut s = head[0];
        for l in 0..4 {
            s[l] *= d[l];
        }
        for k in (0..B).rev() {
            for l in 0..4 {
                s[l] -= col[k][l] * win[k][l];
            }
        }
        head[0] = s;
    }
}
