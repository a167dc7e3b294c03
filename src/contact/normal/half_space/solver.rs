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
    mut grid: GapGrid,
    prescribed: Prescribed,
    e_star_pa: f64,
    opts: &PressureOptions,
    initial: Option<Vec<f64>>,
    cap_pa: f64,
) -> Result<PressureSolution, PressureError> {
    let load_n = check(&grid, prescribed, e_star_pa)?;
    let conv = Convolution::new(grid.nx, grid.ny, grid.dx, grid.dy, e_star_pa);
    let area = grid.dx * grid.dy;
    let h = std::mem::take(&mut grid.gap_m);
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
    /// approach) into `g`; returns Σ g² over the contact set.
    fn deformed_gap(&mut self) -> f64 {
        let (p, g, u, h, cap) = (&self.p, &mut self.g, &self.u, &self.h, self.cap);
        let mut nc = 0usize;
        // four partial sums: independent chains of additions
        let mut s4 = [0.0; 4];
        for i in 0..p.len() {
            g[i] = u[i] + h[i];
            if p[i] > 0.0 && p[i] < cap {
                s4[i & 3] += g[i];
                nc += 1;
            }
        }
        let s = lanes(s4);
        self.gbar = match self.prescribed {
            Prescribed::Load(_) => {
                if nc > 0 {
                    s / nc as f64
                } else {
                    0.0
                }
            }
            Prescribed::Approach(d) => self.hmin + d,
        };
        let mut gg = [0.0; 4];
        for i in 0..p.len() {
            g[i] -= self.gbar;
            // active: elastic elements, and those at the bound whose gap opens
            self.active[i] = (p[i] > 0.0 && p[i] < cap) || (p[i] >= cap && g[i] > 0.0);
            if self.active[i] {
                gg[i & 3] += g[i] * g[i];
            }
        }
        lanes(gg)
    }

    /// The step length τ along the search direction (its displacements `r` made mean-free on
    /// the contact set under a prescribed load).
    fn step_length(&mut self) -> f64 {
        let (active, r, g, t) = (&self.active, &self.r, &self.g, &self.t);
        let (mut rs, mut rc) = ([0.0; 4], 0usize);
        for i in 0..active.len() {
            if active[i] {
                rs[i & 3] += r[i];
                rc += 1;
            }
        }
        let rs = lanes(rs);
        let rbar = match self.prescribed {
            Prescribed::Load(_) if rc > 0 => rs / rc as f64,
            _ => 0.0,
        };
        let (mut num, mut den) = ([0.0; 4], [0.0; 4]);
        for i in 0..active.len() {
            if active[i] {
                num[i & 3] += g[i] * t[i];
                den[i & 3] += (r[i] - rbar) * t[i];
            }
        }
        let (num, den) = (lanes(num), lanes(den));
        if den > 0.0 {
            num / den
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
        let (p, old, t, g, cap) = (&mut self.p, &mut self.old, &self.t, &self.g, self.cap);
        let (mut p_prev_sum, mut total, mut overlap) = ([0.0; 4], [0.0; 4], false);
        self.moved.clear();
        for i in 0..n {
            let pi = p[i];
            p_prev_sum[i & 3] += pi;
            old[i] = pi;
            let lin = pi - tau * t[i];
            let new = if self.active[i] {
                lin.max(0.0).min(cap)
            } else if pi <= 0.0 && g[i] < 0.0 {
                overlap = true;
                (-tau * g[i]).min(cap)
            } else {
                pi
            };
            if new != lin {
                self.moved.push((i, new - lin));
            }
            p[i] = new;
            total[i & 3] += new;
        }
        (lanes(p_prev_sum), lanes(total) * self.area, overlap)
    }

    /// One iteration; returns the relative change of the pressure (Σ|Δp| / Σp).
    fn step(&mut self, first: bool) -> f64 {
        let n = self.p.len();
        if !self.u_valid || self.carried >= REFRESH_EVERY {
            self.conv.apply(&self.p, &mut self.u);
            self.carried = 0;
        }
        let gg = self.deformed_gap();
        // the search direction on the contact set
        let beta = if first {
            0.0
        } else {
            self.delta * gg / self.g_old
        };
        for i in 0..n {
            self.t[i] = if self.active[i] {
                self.g[i] + beta * self.t[i]
            } else {
                0.0
            };
        }
        self.g_old = gg.max(1e-300);
        self.conv.apply(&self.t, &mut self.r);
        let tau = self.step_length();
        let (p_prev_sum, total, overlap) = self.advance(tau);
        let (p, old, cap) = (&mut self.p, &self.old, self.cap);
        self.delta = if overlap { 0.0 } else { 1.0 };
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
        let mut change = [0.0; 4];
        if scale.is_nan() {
            if total <= 0.0 {
                p.fill((self.load_n / (n as f64 * self.area)).min(cap));
                self.u_valid = false;
            } else {
                rescale_capped(p, self.load_n / self.area, cap);
            }
            for i in 0..n {
                change[i & 3] += (p[i] - old[i]).abs();
            }
        } else {
            let (u, r) = (&mut self.u, &self.r);
            for i in 0..n {
                p[i] *= scale;
                u[i] = scale * (u[i] - tau * r[i]);
                change[i & 3] += (p[i] - old[i]).abs();
            }
        }
        self.carried += 1;
        lanes(change) / p_prev_sum.max(1e-300)
    }

    /// The solution: the approach (the deformed gap's level on the contact set), the force,
    /// area, peak and centre of pressure.
    fn finish(mut self, mut grid: GapGrid, iterations: usize, residual: f64) -> PressureSolution {
        self.conv.apply(&self.p, &mut self.u);
        let (p, u, h, cap) = (&self.p, &self.u, &self.h, self.cap);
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
        let area = self.area;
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
            pressure_pa: self.p,
            grid: {
                grid.gap_m = self.h;
                grid
            },
        }
    }
}
