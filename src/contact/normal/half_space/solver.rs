//! The constrained conjugate-gradient method of Polonsky & Keer (Wear 231, 1999) for the
//! normal problem on half-spaces, with the load or the approach prescribed.

use super::influence::Convolution;
use super::{GapGrid, PressureError, PressureOptions, PressureSolution};

/// What the normal problem prescribes.
#[derive(Clone, Copy, Debug)]
pub(super) enum Prescribed {
    /// The total load \[N\].
    Load(f64),
    /// The approach beyond the smallest gap \[m\].
    Approach(f64),
}

/// Solves the normal problem on `grid` (see the [module documentation](super)).
pub(super) fn solve_core(
    grid: GapGrid,
    prescribed: Prescribed,
    e_star_pa: f64,
    opts: &PressureOptions,
    initial: Option<Vec<f64>>,
) -> Result<PressureSolution, PressureError> {
    solve_capped(grid, prescribed, e_star_pa, opts, initial, f64::INFINITY)
}

/// [`solve_core`] with the pressure bounded by `cap_pa` (an elastic–perfectly-plastic
/// surface: elements at the bound are free to interpenetrate); `f64::INFINITY` is elastic.
pub(super) fn solve_capped(
    grid: GapGrid,
    prescribed: Prescribed,
    e_star_pa: f64,
    opts: &PressureOptions,
    initial: Option<Vec<f64>>,
    cap_pa: f64,
) -> Result<PressureSolution, PressureError> {
    // a gap mirrored in x gives a pressure mirrored in x (the solution is unique): the
    // iteration runs on the first half of the rows, each element standing for two
    let mirrored = grid.is_mirrored_in_x();
    solve_on(grid, prescribed, e_star_pa, opts, initial, cap_pa, mirrored)
}

/// [`solve_capped`] on the whole grid or, if `mirrored` (the gap mirrored in x), on the first
/// half of its rows.
fn solve_on(
    mut grid: GapGrid,
    prescribed: Prescribed,
    e_star_pa: f64,
    opts: &PressureOptions,
    initial: Option<Vec<f64>>,
    cap_pa: f64,
    mirrored: bool,
) -> Result<PressureSolution, PressureError> {
    let load_n = check(&grid, prescribed, e_star_pa)?;
    let element_area = grid.dx * grid.dy;
    let (conv, h, area, initial) = if mirrored {
        let half = grid.nx / 2 * grid.ny;
        (
            Convolution::mirrored(grid.nx, grid.ny, grid.dx, grid.dy, e_star_pa),
            grid.gap_m[..half].to_vec(),
            2.0 * element_area,
            initial
                .filter(|v| v.len() == grid.gap_m.len())
                .map(|v| grid.fold_in_x(&v)),
        )
    } else {
        (
            Convolution::new(grid.nx, grid.ny, grid.dx, grid.dy, e_star_pa),
            std::mem::take(&mut grid.gap_m),
            element_area,
            initial,
        )
    };
    let mut cg = Iteration::new(h, area, prescribed, load_n, conv, initial);
    cg.cap = cap_pa;
    if cap_pa.is_finite() {
        cg.p.iter_mut().for_each(|v| *v = v.min(cap_pa));
    }
    let (mut iterations, mut residual) = (0, f64::INFINITY);
    for it in 0..opts.max_iterations {
        iterations = it + 1;
        residual = cg.step(it == 0);
        if residual < opts.tolerance {
            break;
        }
    }
    Ok(cg.finish(grid, iterations, residual))
}

/// The load the initial pressure carries \[N\], after checking the inputs: with the approach
/// prescribed, roughly Hertz's force for it.
fn check(grid: &GapGrid, prescribed: Prescribed, e_star_pa: f64) -> Result<f64, PressureError> {
    let load_n = match prescribed {
        Prescribed::Load(n) => n,
        Prescribed::Approach(d) => {
            let area0 = grid.dx * grid.dy * grid.gap_m.len() as f64;
            e_star_pa * d * area0.sqrt() * 0.5
        }
    };
    if !(load_n.is_finite() && load_n > 0.0) {
        return Err(PressureError::Invalid {
            what: "load [N]",
            value: load_n,
        });
    }
    if !(e_star_pa.is_finite() && e_star_pa > 0.0) {
        return Err(PressureError::Invalid {
            what: "contact modulus [Pa]",
            value: e_star_pa,
        });
    }
    let (nx, ny) = (grid.nx, grid.ny);
    if nx < 2 || ny < 2 || grid.gap_m.len() != nx * ny || grid.gap_m.iter().any(|g| !g.is_finite())
    {
        return Err(PressureError::Invalid {
            what: "grid (elements)",
            value: (nx * ny) as f64,
        });
    }
    Ok(load_n)
}

/// Scales the elements below `cap` so that the pressures sum to `sum` (the load over the
/// element area), holding those at the bound; a few rounds, as scaling pushes more to it.
fn rescale_capped(p: &mut [f64], sum: f64, cap: f64) {
    for _ in 0..8 {
        let (mut held, mut free) = (0.0, 0.0);
        for &v in p.iter() {
            if v >= cap {
                held += v;
            } else {
                free += v;
            }
        }
        if free <= 0.0 {
            return;
        }
        let k = ((sum - held) / free).max(0.0);
        let mut clipped = false;
        for v in p.iter_mut() {
            if *v < cap {
                *v *= k;
                if *v > cap {
                    *v = cap;
                    clipped = true;
                }
            }
        }
        if !clipped {
            return;
        }
    }
}

/// The initial pressure: the given one, or shaped like √(1 − gap/level) over the elements whose
/// gap is below the lowest quarter of the grid's range; scaled to `load_n`.
fn initial_pressure(h: &[f64], area: f64, load_n: f64, initial: Option<Vec<f64>>) -> Vec<f64> {
    let n = h.len();
    let hmin = h.iter().cloned().fold(f64::INFINITY, f64::min);
    let hmax = h.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let level = hmin + 0.25 * (hmax - hmin);
    let mut p: Vec<f64> = match initial.filter(|v| v.len() == n && v.iter().any(|x| *x > 0.0)) {
        Some(v) => v.into_iter().map(|x| x.max(0.0)).collect(),
        None => h
            .iter()
            .map(|&g| {
                if g < level {
                    (1.0 - (g - hmin) / (level - hmin)).max(0.0).sqrt()
                } else {
                    0.0
                }
            })
            .collect(),
    };
    let sum: f64 = p.iter().sum::<f64>() * area;
    if sum <= 0.0 {
        p.fill(load_n / (n as f64 * area));
    } else {
        p.iter_mut().for_each(|v| *v *= load_n / sum);
    }
    p
}

/// The sum of four partial sums.
fn lanes(s: [f64; 4]) -> f64 {
    (s[0] + s[1]) + (s[2] + s[3])
}

/// `K` sums of `f(i)` over `i` in `0..n`, each in four partial sums (element `i` in lane
/// `i mod 4`): independent chains of additions the CPU overlaps, kept in registers by the
/// fixed lane indices. `f` may write element `i` of the iteration's vectors.
#[inline(always)]
fn sums4<const K: usize>(n: usize, mut f: impl FnMut(usize) -> [f64; K]) -> [f64; K] {
    let mut s = [[0.0; K]; 4];
    let mut i = 0;
    while i + 4 <= n {
        for (lane, acc) in s.iter_mut().enumerate() {
            let v = f(i + lane);
            for k in 0..K {
                acc[k] += v[k];
            }
        }
        i += 4;
    }
    while i < n {
        let v = f(i);
        for k in 0..K {
            s[i & 3][k] += v[k];
        }
        i += 1;
    }
    std::array::from_fn(|k| lanes([s[0][k], s[1][k], s[2][k], s[3][k]]))
}

/// Steps the surface displacements are carried (updated linearly) before they are convolved
/// afresh, bounding the rounding they gather.
const REFRESH_EVERY: usize = 12;

/// The state of the conjugate-gradient iteration.
struct Iteration {
    /// The undeformed gap (taken from the grid while the iteration runs) \[m\].
    h: Vec<f64>,
    prescribed: Prescribed,
    load_n: f64,
    area: f64,
    hmin: f64,
    conv: Convolution,
    /// Pressure \[Pa\].
    p: Vec<f64>,
    /// Search direction.
    t: Vec<f64>,
    /// Displacements of the pressure.
    u: Vec<f64>,
    /// Displacements of the search direction.
    r: Vec<f64>,
    /// Deformed gap less its level.
    g: Vec<f64>,
    old: Vec<f64>,
    g_old: f64,
    delta: f64,
    /// The deformed gap's level at the last step.
    gbar: f64,
    /// The largest pressure an element carries (∞: elastic) \[Pa\].
    cap: f64,
    /// The elements the conjugate gradients move at this step.
    active: Vec<bool>,
    /// The elements a step moved off its straight line, and by how much.
    moved: Vec<(usize, f64)>,
    /// Whether `u` holds the displacements of `p` (carried from the last step).
    u_valid: bool,
    /// Steps since `u` was last convolved afresh.
    carried: usize,
}

impl Iteration {
    fn new(
        h: Vec<f64>,
        area: f64,
        prescribed: Prescribed,
        load_n: f64,
        conv: Convolution,
        initial: Option<Vec<f64>>,
    ) -> Self {
        let n = h.len();
        Self {
            prescribed,
            load_n,
            area,
            hmin: h.iter().cloned().fold(f64::INFINITY, f64::min),
            conv,
            p: initial_pressure(&h, area, load_n, initial),
            t: vec![0.0; n],
            u: vec![0.0; n],
            r: vec![0.0; n],
            g: vec![0.0; n],
            old: vec![0.0; n],
            g_old: 1.0,
            delta: 0.0,
            gbar: 0.0,
            cap: f64::INFINITY,
            active: vec![false; n],
            moved: Vec::new(),
            u_valid: false,
            carried: 0,
            h,
        }
    }

    /// The deformed gap up to its level (the mean over the contact set, or the prescribed
    /// approach) into `g`; returns Σ g² over the active set.
    fn deformed_gap(&mut self) -> f64 {
        let n = self.p.len();
        let cap = self.cap;
        let (p, u, h) = (&self.p[..n], &self.u[..n], &self.h[..n]);
        let g = &mut self.g[..n];
        let [s, nc] = sums4(n, |i| {
            g[i] = u[i] + h[i];
            if p[i] > 0.0 && p[i] < cap {
                [g[i], 1.0]
            } else {
                [0.0, 0.0]
            }
        });
        self.gbar = match self.prescribed {
            Prescribed::Load(_) if nc > 0.0 => s / nc,
            Prescribed::Load(_) => 0.0,
            Prescribed::Approach(d) => self.hmin + d,
        };
        let (gbar, active) = (self.gbar, &mut self.active[..n]);
        let [gg] = sums4(n, |i| {
            g[i] -= gbar;
            // active: elastic elements, and those at the bound whose gap opens
            active[i] = (p[i] > 0.0 && p[i] < cap) || (p[i] >= cap && g[i] > 0.0);
            [if active[i] { g[i] * g[i] } else { 0.0 }]
        });
        gg
    }

    /// The search direction on the active set, `t ← g + β t` (zero elsewhere); returns
    /// Σ g t and Σ t.
    fn search_direction(&mut self, beta: f64) -> (f64, f64) {
        let n = self.p.len();
        let (active, g) = (&self.active[..n], &self.g[..n]);
        let t = &mut self.t[..n];
        let [gt, ts] = sums4(n, |i| {
            t[i] = if active[i] { g[i] + beta * t[i] } else { 0.0 };
            [g[i] * t[i], t[i]]
        });
        (gt, ts)
    }

    /// The step length τ along the search direction from Σ g t and Σ t over the active set
    /// (`t` is zero elsewhere): τ = Σ g t / Σ (r − r̄) t, the displacements `r` of the search
    /// direction made mean-free on the active set under a prescribed load.
    fn step_length(&self, gt: f64, ts: f64) -> f64 {
        let n = self.p.len();
        let (active, r, t) = (&self.active[..n], &self.r[..n], &self.t[..n]);
        let [rs, rt, rc] = sums4(n, |i| {
            if active[i] {
                [r[i], r[i] * t[i], 1.0]
            } else {
                [0.0, 0.0, 0.0]
            }
        });
        let rbar = match self.prescribed {
            Prescribed::Load(_) if rc > 0.0 => rs / rc,
            _ => 0.0,
        };
        let den = rt - rbar * ts;
        if den > 0.0 {
            gt / den
        } else {
            0.0
        }
    }

    /// The step τ along the search direction, clipped to [0, cap]; free elements that
    /// penetrate join the contact set (active elements carry pressure, so the two never meet);
    /// records in `moved` where an element left p − τ t. Returns Σp before, the load after
    /// \[N\] and whether elements joined.
    fn advance(&mut self, tau: f64) -> (f64, f64, bool) {
        let n = self.p.len();
        let cap = self.cap;
        let (p, old) = (&mut self.p[..n], &mut self.old[..n]);
        let (t, g, active) = (&self.t[..n], &self.g[..n], &self.active[..n]);
        let (moved, mut overlap) = (&mut self.moved, false);
        moved.clear();
        let [p_prev_sum, total] = sums4(n, |i| {
            let pi = p[i];
            old[i] = pi;
            let lin = pi - tau * t[i];
            let new = if active[i] {
                lin.max(0.0).min(cap)
            } else if pi <= 0.0 && g[i] < 0.0 {
                overlap = true;
                (-tau * g[i]).min(cap)
            } else {
                pi
            };
            if new != lin {
                moved.push((i, new - lin));
            }
            p[i] = new;
            [pi, new]
        });
        (p_prev_sum, total * self.area, overlap)
    }

    /// One iteration; returns the relative change of the pressure (Σ|Δp| / Σp).
    fn step(&mut self, first: bool) -> f64 {
        let n = self.p.len();
        if !self.u_valid || self.carried >= REFRESH_EVERY {
            self.conv.apply(&self.p, &mut self.u);
            self.carried = 0;
        }
        let gg = self.deformed_gap();
        let beta = if first {
            0.0
        } else {
            self.delta * gg / self.g_old
        };
        let (gt, ts) = self.search_direction(beta);
        self.g_old = gg.max(1e-300);
        self.conv.apply(&self.t, &mut self.r);
        let tau = self.step_length(gt, ts);
        let (p_prev_sum, total, overlap) = self.advance(tau);
        self.delta = if overlap { 0.0 } else { 1.0 };
        let cap = self.cap;
        // u follows p linearly: u ← s (u − τ K t + K δ), s the load's scale (δ: few elements,
        // none once the contact set settles)
        self.u_valid = !cap.is_finite() && self.conv.direct_is_cheaper(self.moved.len());
        if self.u_valid {
            for &(j, d) in &self.moved {
                self.conv.add_point(j, d, &mut self.u);
            }
        }
        let scale = match self.prescribed {
            // nothing to rescale: the approach fixes the level
            Prescribed::Approach(_) => 1.0,
            _ if total <= 0.0 || cap.is_finite() => f64::NAN,
            _ => self.load_n / total,
        };
        let (p, old) = (&mut self.p[..n], &self.old[..n]);
        let [change] = if scale.is_nan() {
            if total <= 0.0 {
                p.fill((self.load_n / (n as f64 * self.area)).min(cap));
                self.u_valid = false;
            } else {
                rescale_capped(p, self.load_n / self.area, cap);
            }
            sums4(n, |i| [(p[i] - old[i]).abs()])
        } else {
            let (u, r) = (&mut self.u[..n], &self.r[..n]);
            sums4(n, |i| {
                p[i] *= scale;
                u[i] = scale * (u[i] - tau * r[i]);
                [(p[i] - old[i]).abs()]
            })
        };
        self.carried += 1;
        change / p_prev_sum.max(1e-300)
    }

    /// The solution: the approach (the deformed gap's level on the contact set), the force,
    /// area, peak and centre of pressure.
    fn finish(mut self, mut grid: GapGrid, iterations: usize, residual: f64) -> PressureSolution {
        self.conv.apply(&self.p, &mut self.u);
        let (p, u) = if self.h.len() == grid.nx * grid.ny {
            grid.gap_m = std::mem::take(&mut self.h);
            (std::mem::take(&mut self.p), std::mem::take(&mut self.u))
        } else {
            (grid.unfold_in_x(&self.p), grid.unfold_in_x(&self.u))
        };
        let (h, cap) = (&grid.gap_m, self.cap);
        let (mut s, mut nc) = (0.0, 0usize);
        for i in 0..p.len() {
            if p[i] > 0.0 && p[i] < cap {
                s += u[i] + h[i];
                nc += 1;
            }
        }
        let approach = if nc > 0 { s / nc as f64 } else { self.gbar };
        let nc = p.iter().filter(|v| **v > 0.0).count();
        let (nx, ny) = (grid.nx, grid.ny);
        let (mut cx, mut cy, mut f, mut p_max) = (0.0, 0.0, 0.0, 0.0f64);
        let mut touches = false;
        for ix in 0..nx {
            for iy in 0..ny {
                let v = p[ix * ny + iy];
                if v > 0.0 {
                    let (x, y) = grid.centre(ix, iy);
                    cx += v * x;
                    cy += v * y;
                    f += v;
                    p_max = p_max.max(v);
                    if ix == 0 || iy == 0 || ix == nx - 1 || iy == ny - 1 {
                        touches = true;
                    }
                }
            }
        }
        let area = grid.dx * grid.dy;
        let hmin = self.hmin;
        PressureSolution {
            normal_force_n: f * area,
            area_m2: nc as f64 * area,
            p_max_pa: p_max,
            approach_m: approach - hmin,
            centre_m: if f > 0.0 {
                (cx / f, cy / f)
            } else {
                (0.0, 0.0)
            },
            iterations,
            residual,
            touches_edge: touches,
            pressure_pa: p,
            grid,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A gap mirrored in x bit for bit, asymmetric in y: A x² + B y² + C y³ on an even grid.
    fn mirrored_gap(nx: usize, ny: usize, h: f64) -> GapGrid {
        let mut g = GapGrid::from_fn(nx, ny, h, h, |_, _| 0.0);
        for ix in 0..nx {
            let x = g.centre(ix.min(nx - 1 - ix), 0).0;
            for iy in 0..ny {
                let y = g.centre(0, iy).1 + 0.3e-3;
                g.gap_m[ix * ny + iy] = 80.0 * x * x + 40.0 * y * y + 9e3 * y * y * y;
            }
        }
        g
    }

    fn compare(prescribed: Prescribed, cap: f64) {
        let grid = mirrored_gap(24, 31, 2e-4);
        assert!(grid.is_mirrored_in_x());
        let opts = PressureOptions::default();
        let run = |m| solve_on(grid.clone(), prescribed, 1.15e11, &opts, None, cap, m).unwrap();
        let (half, full) = (run(true), run(false));
        let peak = full.p_max_pa;
        let worst = half
            .pressure_pa
            .iter()
            .zip(&full.pressure_pa)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-8 * peak, "{worst} Pa apart, peak {peak} Pa");
        assert!(full.area_m2 > 0.0 && half.area_m2 == full.area_m2);
        // with a bound, some elements carry it (the bound is in play)
        assert!(
            cap.is_infinite() || peak >= cap * (1.0 - 1e-12),
            "peak {peak} Pa"
        );
        // the contact stays inside the grid (else the comparison says little)
        assert!(!full.touches_edge);
        assert!((half.normal_force_n / full.normal_force_n - 1.0).abs() < 1e-10);
        assert!((half.approach_m - full.approach_m).abs() < 1e-9 * full.approach_m);
        assert!(half.iterations.abs_diff(full.iterations) <= 1);
        // the half solve's pressure is mirrored, element for element
        let ny = grid.ny;
        for ix in 0..grid.nx {
            let m = grid.nx - 1 - ix;
            assert_eq!(
                half.pressure_pa[ix * ny..(ix + 1) * ny],
                half.pressure_pa[m * ny..(m + 1) * ny]
            );
        }
    }

    #[test]
    fn the_half_grid_solve_is_the_whole_grid_solve() {
        compare(Prescribed::Load(3000.0), f64::INFINITY);
        compare(Prescribed::Approach(6e-6), f64::INFINITY);
        // an elastic–perfectly-plastic surface, a third of the elastic peak as the bound
        compare(Prescribed::Approach(6e-6), 3e8);
    }

    #[test]
    fn only_mirrored_even_grids_take_the_half_solve() {
        assert!(!mirrored_gap(23, 31, 2e-4).is_mirrored_in_x());
        let mut g = mirrored_gap(24, 31, 2e-4);
        g.gap_m[5] += 1e-12;
        assert!(!g.is_mirrored_in_x());
    }
}
