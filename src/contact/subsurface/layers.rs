//! One depth of the stress field at a time: the kernels' transforms, their products with
//! the loads' spectra and the transforms back, blocked by spectrum column so that a column's
//! work stays in the first-level cache.
//!
//! The kernel `(load l, component c)` at offsets `(ox, oy)` (field − source, in elements) has
//! a parity in each offset (see [`PARITY`]). Its transform on the padded `mx × my` grid is
//! then real or imaginary, and so is each row's transform along y: a row's part is one real
//! number per column `jy`, and two columns share one complex transform along x (their parts
//! `a + i b`; with the parity `sx` in x each part's transform is real (`sx = 1`) or
//! imaginary, so the two come apart without a Hermitian split). Per pair of columns: every
//! kernel's column transform, the six components' sums of kernel × load, and their inverse
//! transforms along x; last, the six components' rows back along y.

use rustfft::num_complex::Complex64;

use super::kernels::Stress6;
use super::lattice::{twin_of, Lattice, DISTINCT, PARITY};
use crate::contact::normal::half_space::fft2::Fft2;
use crate::contact::normal::half_space::symmetric::Symmetric;
use crate::contact::normal::half_space::GapGrid;

/// One distinct kernel of a depth: which, and its parities. Its transform is the column
/// pass's real numbers times `i^(odd parities)`: `sign` ±1 where that is real (1 or −1),
/// `imaginary` where it is i.
#[derive(Clone, Copy)]
struct Active {
    /// Its index in [`DISTINCT`].
    index: usize,
    lc: (usize, usize),
    sx: f64,
    sy: f64,
    sign: f64,
    imaginary: bool,
}

/// How many finished workers a thread keeps for later fields (about 1 MB each for a
/// 28 × 84 grid).
const SPARES: usize = 4;

thread_local! {
    static SPARE: std::cell::RefCell<Vec<Layers>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// One thread's transforms and buffers for the field's depths.
pub(super) struct Layers {
    fft: Fft2,
    /// The depth's kernels at offsets ≥ 0.
    lattice: Lattice,
    /// One padded row (`my`), its spectrum (`cy`) and the spectrum's real or imaginary part.
    row: Vec<f64>,
    rspec: Vec<Complex64>,
    part: Vec<f64>,
    /// The kernels' rows' transforms by their parity in y (where `my / 2` is even).
    symmetric: Option<Symmetric>,
    /// Per active kernel, its rows' transforms' parts, `[jy * nx + ix]`.
    krows: Vec<f64>,
    /// Per active kernel, one packed column pair (`mx`), and the pair's two columns' real
    /// factors (`2 mx`).
    kcols: Vec<Complex64>,
    kv: Vec<f64>,
    /// Per component, per column of the pair, the products' sums (`mx`).
    acc: Vec<Complex64>,
    /// Per component, the rows' spectra after the pass along x, `[ix * cy + jy]`.
    ospec: Vec<Complex64>,
}

impl Layers {
    /// A worker for an `nx × ny` grid: one this thread kept from an earlier field of that
    /// grid if there is one (its buffers and transforms), else a new one.
    pub(super) fn take(nx: usize, ny: usize) -> Self {
        Self::kept(nx, ny).unwrap_or_else(|| Self::new(Fft2::new(nx, ny)))
    }

    /// A worker for another thread: one this thread kept for an `nx × ny` grid, or else the
    /// transforms for a new one, planned here where the planners are warm
    /// ([`Prepared::ready`] makes its buffers on the thread that will use them).
    pub(super) fn prepare(nx: usize, ny: usize) -> Prepared {
        match Self::kept(nx, ny) {
            Some(w) => Prepared::Kept(Box::new(w)),
            None => Prepared::Planned(Box::new(Fft2::new(nx, ny))),
        }
    }

    /// A worker this thread kept for an `nx × ny` grid.
    fn kept(nx: usize, ny: usize) -> Option<Self> {
        SPARE.with(|s| {
            let mut s = s.borrow_mut();
            let at = s.iter().position(|w| (w.fft.nx, w.fft.ny) == (nx, ny));
            at.map(|i| s.swap_remove(i))
        })
    }

    /// Keeps the worker for a later field on this thread (the last [`SPARES`]).
    pub(super) fn keep(self) {
        SPARE.with(|s| {
            let mut s = s.borrow_mut();
            if s.len() == SPARES {
                s.remove(0);
            }
            s.push(self);
        });
    }

    /// The worker's transforms.
    pub(super) fn fft(&mut self) -> &mut Fft2 {
        &mut self.fft
    }

    /// A worker with the transforms `fft` and new buffers for its grid.
    fn new(fft: Fft2) -> Self {
        let (nx, ny, mx, my, cy) = (fft.nx, fft.ny, fft.mx, fft.my, fft.cy);
        let zero = Complex64::new(0.0, 0.0);
        Self {
            lattice: Lattice::new(nx, ny),
            row: vec![0.0; my],
            rspec: vec![zero; cy],
            part: vec![0.0; cy],
            symmetric: Symmetric::new(my / 2),
            krows: vec![0.0; 15 * cy * nx],
            kcols: vec![zero; 15 * mx],
            kv: vec![0.0; 30 * mx],
            acc: vec![zero; 12 * mx],
            ospec: vec![zero; 6 * nx * cy],
            fft,
        }
    }

    /// The first stage of depth `z` (Poisson's ratio `nu`), which needs no loads: the
    /// kernels for `n_loads` loads (the pressure; 3: also the tractions along x and y) and
    /// their rows' transforms along y. [`Self::apply`] finishes the depth.
    pub(super) fn kernels(&mut self, grid: &GapGrid, z: f64, nu: f64, n_loads: usize) -> Stage {
        let count = if n_loads > 1 { DISTINCT.len() } else { 6 };
        self.lattice.fill(grid, z, nu, count);
        let active = self.active(count);
        // each output component's terms (active kernel, load), those whose kernel transform
        // is real, then those where it is imaginary
        let mut terms: [Terms; 6] = Default::default();
        for (k, a) in active.iter().enumerate() {
            let (l, c) = a.lc;
            terms[c].add((k, l), a.imaginary);
            if let Some((l2, c2)) = twin_of(l, c).filter(|t| t.0 < n_loads) {
                terms[c2].add((k, l2), a.imaginary);
            }
        }
        for (k, a) in active.iter().enumerate() {
            self.kernel_rows(k, a);
        }
        Stage { active, terms }
    }

    /// The stresses of the depth whose kernels `stage` holds under the loads' spectra
    /// `loads` (pressure, then the tractions along x and y if given; `[jy * mx + jx]`) into
    /// `out` (the grid's elements, row-major).
    pub(super) fn apply(&mut self, stage: &Stage, loads: &[Vec<Complex64>], out: &mut [Stress6]) {
        let cy = self.fft.cy;
        for jy0 in (0..cy).step_by(2) {
            self.column_pair(jy0, &stage.active, &stage.terms, loads);
        }
        self.rows_back(out);
    }

    /// The first `count` distinct kernels that do not vanish (some do at the surface).
    fn active(&self, count: usize) -> Vec<Active> {
        let mut active = Vec::with_capacity(count);
        for (index, &(l, c)) in DISTINCT[..count].iter().enumerate() {
            if self.lattice.kernel(index).iter().all(|v| *v == 0.0) {
                continue;
            }
            let (sx, sy) = PARITY[l][c];
            active.push(Active {
                index,
                lc: (l, c),
                sx,
                sy,
                // i · i = −1 where both parities are odd
                sign: if sx < 0.0 && sy < 0.0 { -1.0 } else { 1.0 },
                imaginary: sx * sy < 0.0,
            });
        }
        active
    }

    /// Active kernel `k`'s rows 0 … nx − 1 wrapped circularly in y and transformed along y:
    /// their real (even in y) or imaginary (odd) parts into `krows` — by the cosine or sine
    /// transform of half length where `my / 2` is even, else by the whole row's.
    fn kernel_rows(&mut self, k: usize, a: &Active) {
        let (nx, ny, my, cy) = (self.fft.nx, self.fft.ny, self.fft.my, self.fft.cy);
        let kernel = self.lattice.kernel(a.index);
        let krows = &mut self.krows[k * cy * nx..(k + 1) * cy * nx];
        for (ix, q) in kernel.chunks_exact(ny).enumerate() {
            if let Some(sym) = &mut self.symmetric {
                if a.sy > 0.0 {
                    sym.even(q, &mut self.part);
                } else {
                    sym.odd(q, &mut self.part);
                }
            } else {
                self.row[..ny].copy_from_slice(q);
                self.row[ny..=my - ny].fill(0.0);
                for (oy, v) in q.iter().enumerate().skip(1) {
                    self.row[my - oy] = a.sy * v;
                }
                self.fft.row_forward(&mut self.row, &mut self.rspec);
                for (p, z) in self.part.iter_mut().zip(&self.rspec) {
                    *p = if a.sy > 0.0 { z.re } else { z.im };
                }
            }
            for (jy, p) in self.part.iter().enumerate() {
                krows[jy * nx + ix] = *p;
            }
        }
    }

    /// Columns `jy0` and `jy0 + 1` (if there is one) of every active kernel's transform,
    /// times the loads, summed per component and transformed back along x into `ospec`.
    fn column_pair(
        &mut self,
        jy0: usize,
        active: &[Active],
        terms: &[Terms; 6],
        loads: &[Vec<Complex64>],
    ) {
        let columns = if jy0 + 1 < self.fft.cy { 2 } else { 1 };
        self.kernel_columns(jy0, columns, active);
        for half in 0..columns {
            for (c, t) in terms.iter().enumerate() {
                self.products(c, half, jy0 + half, t, loads);
            }
        }
        let (nx, mx, cy) = (self.fft.nx, self.fft.mx, self.fft.cy);
        self.fft.columns(&mut self.acc, true);
        for c in 0..6 {
            for half in 0..columns {
                let acc = &self.acc[(2 * c + half) * mx..];
                let out = &mut self.ospec[c * nx * cy..(c + 1) * nx * cy];
                for (ix, v) in acc[..nx].iter().enumerate() {
                    out[ix * cy + jy0 + half] = *v;
                }
            }
        }
    }

    /// The active kernels' columns `jy0` (and `jy0 + 1`) transformed along x, two to one
    /// complex transform, as real factors into `kv` (the kernel's sign folded in; a factor i
    /// is left to the products).
    fn kernel_columns(&mut self, jy0: usize, columns: usize, active: &[Active]) {
        let (nx, mx, cy) = (self.fft.nx, self.fft.mx, self.fft.cy);
        for (k, a) in active.iter().enumerate() {
            let rows = &self.krows[k * cy * nx..(k + 1) * cy * nx];
            let ra = &rows[jy0 * nx..(jy0 + 1) * nx];
            let rb = (columns == 2).then(|| &rows[(jy0 + 1) * nx..(jy0 + 2) * nx]);
            let col = &mut self.kcols[k * mx..(k + 1) * mx];
            for j in 0..nx {
                let v = Complex64::new(ra[j], rb.map_or(0.0, |r| r[j]));
                col[j] = v;
                if j > 0 {
                    col[mx - j] = v * a.sx;
                }
            }
            col[nx..=mx - nx].fill(Complex64::new(0.0, 0.0));
        }
        self.fft
            .columns(&mut self.kcols[..active.len() * mx], false);
        // a = Re, b = Im where sx = 1; a = Im, b = −Re where sx = −1
        for (k, a) in active.iter().enumerate() {
            let col = &self.kcols[k * mx..(k + 1) * mx];
            let s = a.sign;
            let (ka, kb) = self.kv[2 * k * mx..(2 * k + 2) * mx].split_at_mut(mx);
            if a.sx > 0.0 {
                for ((z, u), v) in col.iter().zip(ka).zip(kb) {
                    (*u, *v) = (s * z.re, s * z.im);
                }
            } else {
                for ((z, u), v) in col.iter().zip(ka).zip(kb) {
                    (*u, *v) = (s * z.im, -s * z.re);
                }
            }
        }
    }

    /// Component `c`'s sum of kernel × load at spectrum column `jy` (the pair's column
    /// `half`) into its accumulator.
    fn products(&mut self, c: usize, half: usize, jy: usize, t: &Terms, loads: &[Vec<Complex64>]) {
        let mx = self.fft.mx;
        let acc = &mut self.acc[(2 * c + half) * mx..(2 * c + half + 1) * mx];
        let col = |&(k, l): &(usize, usize)| {
            (
                &self.kv[(2 * k + half) * mx..(2 * k + half + 1) * mx],
                &loads[l][jy * mx..(jy + 1) * mx],
            )
        };
        match (&t.real[..], &t.imaginary[..]) {
            ([], []) => acc.fill(Complex64::new(0.0, 0.0)),
            ([a], []) => product(acc, [col(a)], []),
            ([], [a]) => product(acc, [], [col(a)]),
            ([a], [b, c]) => product(acc, [col(a)], [col(b), col(c)]),
            ([a, b], [c]) => product(acc, [col(a), col(b)], [col(c)]),
            (re, im) => {
                // other counts do not occur with these kernels' parities: term by term
                acc.fill(Complex64::new(0.0, 0.0));
                let all = re.iter().map(|a| (a, false));
                for (a, times_i) in all.chain(im.iter().map(|a| (a, true))) {
                    let (k, p) = col(a);
                    for ((a, k), p) in acc.iter_mut().zip(k).zip(p) {
                        let v = p * *k;
                        *a += if times_i {
                            Complex64::new(-v.im, v.re)
                        } else {
                            v
                        };
                    }
                }
            }
        }
    }

    /// The six components' rows transformed back along y, normalised, into `layer`.
    fn rows_back(&mut self, layer: &mut [Stress6]) {
        let (nx, ny, mx, my, cy) = (
            self.fft.nx,
            self.fft.ny,
            self.fft.mx,
            self.fft.my,
            self.fft.cy,
        );
        let norm = 1.0 / (mx * my) as f64;
        for c in 0..6 {
            for ix in 0..nx {
                let spec = &mut self.ospec[(c * nx + ix) * cy..(c * nx + ix + 1) * cy];
                self.fft.row_inverse(spec, &mut self.row);
                for (s, v) in layer[ix * ny..(ix + 1) * ny].iter_mut().zip(&self.row) {
                    s[c] = v * norm;
                }
            }
        }
    }
}

/// A worker made on one thread for another: kept from an earlier field, or its transforms
/// alone.
pub(super) enum Prepared {
    Kept(Box<Layers>),
    Planned(Box<Fft2>),
}

impl Prepared {
    /// The worker, its buffers made now if it has none yet.
    pub(super) fn ready(self) -> Layers {
        match self {
            Prepared::Kept(w) => *w,
            Prepared::Planned(fft) => Layers::new(*fft),
        }
    }
}

/// A depth's kernels after [`Layers::kernels`]: the active ones and each component's terms.
pub(super) struct Stage {
    active: Vec<Active>,
    terms: [Terms; 6],
}

/// One output component's terms `(active kernel, load)`: those whose kernel transform is
/// real and those where it is imaginary.
#[derive(Default)]
struct Terms {
    real: Vec<(usize, usize)>,
    imaginary: Vec<(usize, usize)>,
}

impl Terms {
    fn add(&mut self, term: (usize, usize), imaginary: bool) {
        if imaginary {
            self.imaginary.push(term);
        } else {
            self.real.push(term);
        }
    }
}

/// `acc = Σ k p + i Σ k' p'` over the `R` terms `(k, p)` and the `I` terms `(k', p')` (`k`,
/// `k'` real).
#[inline(always)]
fn product<const R: usize, const I: usize>(
    acc: &mut [Complex64],
    real: [(&[f64], &[Complex64]); R],
    imaginary: [(&[f64], &[Complex64]); I],
) {
    let n = acc.len();
    let real = real.map(|(k, p)| (&k[..n], &p[..n]));
    let imaginary = imaginary.map(|(k, p)| (&k[..n], &p[..n]));
    for (j, a) in acc.iter_mut().enumerate() {
        let (mut r, mut i) = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
        for (k, p) in &real {
            r += p[j] * k[j];
        }
        for (k, p) in &imaginary {
            i += p[j] * k[j];
        }
        *a = Complex64::new(r.re - i.im, r.im + i.re);
    }
}
