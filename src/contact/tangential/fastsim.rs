//! FASTSIM: Kalker's simplified theory of rolling contact (Kalker 1982), the traction
//! distribution, the stick and slip regions and the creep forces of a patch.
//!
//! The surface is a bed of independent springs of flexibility L: along each strip of the patch
//! (fixed lateral position y) the traction starts at zero at the leading edge and grows with the
//! rigid slip as the material moves through the contact,
//!
//! ```text
//! px(x − dx) = px(x) − dx (νx − φ y) / L₁ … written with three flexibilities:
//! px(x − dx) = px(x) − dx (νx / L₁ − φ y / L₃)
//! py(x − dx) = py(x) − dx (νy / L₂ + φ x / L₃)
//! ```
//!
//! and where |p| exceeds the traction bound μ p_n it slides at the bound (slip). The
//! flexibilities are Kalker's, chosen so that without friction limit the forces are exactly
//! those of his linear theory on an ellipse of semi-axes a (rolling) and b:
//! `L₁ = 8a / (3 C11 G)`, `L₂ = 8a / (3 C22 G)`, `L₃ = π a √(a/b) / (4 C23 G)`.
//!
//! Two forms: [`on_ellipse`] (Hertz's pressure, strips across the ellipse, each with its own
//! points from leading to trailing edge: the classic algorithm, used in the time loop when
//! [`TangentialModel::Fastsim`](super::TangentialModel) is chosen) and [`on_grid`] (any
//! pressure grid, e.g. the half-space solution of [`crate::contact::normal::half_space`]: strips are the grid's
//! rows, a strip's contact starts wherever the pressure becomes positive). Forces are on the
//! wheel, in the contact frame, with the sign convention of [`super::kalker`].

use super::kalker::{CreepForces, KalkerCoefficients};
use super::Creepages;
use crate::contact::normal::half_space::{GapGrid, PressureSolution};
use crate::contact::normal::HertzContact;

/// The three flexibilities [m/Pa].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flexibility {
    /// Longitudinal, L₁.
    pub l1: f64,
    /// Lateral, L₂.
    pub l2: f64,
    /// Spin, L₃.
    pub l3: f64,
}

impl Flexibility {
    /// Kalker's flexibilities for an ellipse of semi-axes `a` (rolling), `b`, shear modulus `g`.
    pub fn kalker(k: &KalkerCoefficients, g: f64, a: f64, b: f64) -> Self {
        Self {
            l1: 8.0 * a / (3.0 * k.c11 * g),
            l2: 8.0 * a / (3.0 * k.c22 * g),
            l3: std::f64::consts::PI * a * (a / b).sqrt() / (4.0 * k.c23 * g),
        }
    }
}

/// Traction distribution of a patch.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Traction {
    /// Points (x, y) \[m\] in the contact frame.
    pub points_m: Vec<(f64, f64)>,
    /// Tangential traction (px, py) at each point \[Pa\].
    pub traction_pa: Vec<(f64, f64)>,
    /// Whether the point slips (traction at the bound).
    pub slip: Vec<bool>,
    /// Area of each point's element \[m²\].
    pub area_m2: Vec<f64>,
    /// The forces and spin moment.
    pub forces: CreepForces,
    /// Fraction of the contact area that sticks.
    pub stick_fraction: f64,
}

impl Traction {
    /// Records one point.
    fn push(&mut self, x: f64, y: f64, px: f64, py: f64, slip: bool, da: f64) {
        self.points_m.push((x, y));
        self.traction_pa.push((px, py));
        self.slip.push(slip);
        self.area_m2.push(da);
    }
}

/// Marches one strip from its leading edge: `xs` from leading to trailing edge (descending),
/// `dxs` the step to each point, `bound` the traction bound there; each point goes to `sink`
/// as (x, y, px, py, slip).
#[allow(clippy::too_many_arguments)]
fn strip(
    xs: &[f64],
    dxs: &[f64],
    y: f64,
    bound: &[f64],
    flex: &Flexibility,
    c: &Creepages,
    sink: &mut impl FnMut(f64, f64, f64, f64, bool),
) {
    let (mut px, mut py) = (0.0, 0.0);
    for i in 0..xs.len() {
        let (x, dx) = (xs[i], dxs[i]);
        // the rigid slip at the middle of the step just traversed
        let xm = x + 0.5 * dx;
        px -= dx * (c.longitudinal / flex.l1 - c.spin_1pm * y / flex.l3);
        py -= dx * (c.lateral / flex.l2 + c.spin_1pm * xm / flex.l3);
        let t = px.hypot(py);
        let g = bound[i];
        let slip = t > g;
        if slip {
            let s = if t > 0.0 { g / t } else { 0.0 };
            px *= s;
            py *= s;
        }
        sink(x, y, px, py, slip);
    }
}

/// Sums of a traction field: forces, spin moment, stick area, area.
#[derive(Default)]
struct Sums {
    fx: f64,
    fy: f64,
    mz: f64,
    stick: f64,
    area: f64,
}

impl Sums {
    fn add(&mut self, x: f64, y: f64, px: f64, py: f64, slip: bool, da: f64) {
        self.fx += px * da;
        self.fy += py * da;
        self.mz += (x * py - y * px) * da;
        self.area += da;
        if !slip {
            self.stick += da;
        }
    }

    /// Fraction of the area that sticks (1 when there is none).
    fn stick_fraction(&self) -> f64 {
        if self.area > 0.0 {
            self.stick / self.area
        } else {
            1.0
        }
    }

    fn forces(&self, normal_n: f64, mu: f64) -> CreepForces {
        let limit = mu * normal_n;
        CreepForces {
            fx_n: self.fx,
            fy_n: self.fy,
            mz_nm: self.mz,
            saturation: if limit > 0.0 {
                (self.fx.hypot(self.fy) / limit).min(1.0)
            } else {
                1.0
            },
        }
    }
}

/// The strips of a Hertz ellipse, each point to `sink(x, y, px, py, slip, da)`.
#[allow(clippy::too_many_arguments)]
fn ellipse_strips(
    flex: &Flexibility,
    a: f64,
    b: f64,
    normal_n: f64,
    c: &Creepages,
    mu: f64,
    strips: usize,
    points: usize,
    mut sink: impl FnMut(f64, f64, f64, f64, bool, f64),
) {
    let (strips, points) = (strips.clamp(1, 256), points.clamp(1, 256));
    let dy = 2.0 * b / strips as f64;
    // Hertz's shape, scaled so that the points carry exactly the normal force (the traction
    // bound then integrates to exactly μN)
    let mut shape = 0.0;
    for j in 0..strips {
        let y = -b + (j as f64 + 0.5) * dy;
        let ay = a * (1.0 - (y / b).powi(2)).max(0.0).sqrt();
        let dx = 2.0 * ay / points as f64;
        for i in 0..points {
            let x = ay - (i as f64 + 0.5) * dx;
            shape += (1.0 - (x / a).powi(2) - (y / b).powi(2)).max(0.0).sqrt() * dx * dy;
        }
    }
    let p0 = normal_n / shape.max(1e-300);
    let mut xs = [0.0; 256];
    let mut dxs = [0.0; 256];
    let mut bound = [0.0; 256];
    for j in 0..strips {
        let y = -b + (j as f64 + 0.5) * dy;
        let ay = a * (1.0 - (y / b).powi(2)).max(0.0).sqrt();
        let dx = 2.0 * ay / points as f64;
        for i in 0..points {
            // midpoints from the leading edge
            let x = ay - (i as f64 + 0.5) * dx;
            xs[i] = x;
            dxs[i] = if i == 0 { 0.5 * dx } else { dx };
            let r = 1.0 - (x / a).powi(2) - (y / b).powi(2);
            bound[i] = mu * p0 * r.max(0.0).sqrt();
        }
        strip(
            &xs[..points],
            &dxs[..points],
            y,
            &bound[..points],
            flex,
            c,
            &mut |x, y, px, py, slip| sink(x, y, px, py, slip, dx * dy),
        );
    }
}

/// FASTSIM on a Hertz ellipse of semi-axes `a`, `b` under normal force `normal_n` (pressure
/// `p₀ √(1 − x²/a² − y²/b²)`, p₀ such that the points carry exactly `normal_n`), `strips` strips across b, each with `points` points (at most
/// 256 each) from the leading edge (x = +a(y), the rolling direction +x) to the trailing edge:
/// the forces only, without allocating (the time loop's form).
#[allow(clippy::too_many_arguments)]
pub fn forces_on_ellipse(
    flex: &Flexibility,
    a: f64,
    b: f64,
    normal_n: f64,
    c: &Creepages,
    mu: f64,
    strips: usize,
    points: usize,
) -> CreepForces {
    if !(a > 0.0 && b > 0.0 && normal_n > 0.0) {
        return CreepForces {
            saturation: 1.0,
            ..Default::default()
        };
    }
    let mut sums = Sums::default();
    ellipse_strips(
        flex,
        a,
        b,
        normal_n,
        c,
        mu,
        strips,
        points,
        |x, y, px, py, s, da| sums.add(x, y, px, py, s, da),
    );
    sums.forces(normal_n, mu)
}

/// [`forces_on_ellipse`] with the whole traction distribution.
#[allow(clippy::too_many_arguments)]
pub fn on_ellipse(
    flex: &Flexibility,
    a: f64,
    b: f64,
    normal_n: f64,
    c: &Creepages,
    mu: f64,
    strips: usize,
    points: usize,
) -> Traction {
    let mut t = Traction::default();
    if !(a > 0.0 && b > 0.0 && normal_n > 0.0) {
        t.forces.saturation = 1.0;
        t.stick_fraction = 1.0;
        return t;
    }
    let mut sums = Sums::default();
    ellipse_strips(
        flex,
        a,
        b,
        normal_n,
        c,
        mu,
        strips,
        points,
        |x, y, px, py, s, da| {
            sums.add(x, y, px, py, s, da);
            t.push(x, y, px, py, s, da);
        },
    );
    t.forces = sums.forces(normal_n, mu);
    t.stick_fraction = sums.stick_fraction();
    t
}

/// FASTSIM on a pressure grid (`pressure_pa` as the grid, row-major `[ix * ny + iy]`, x the
/// rolling direction): each row iy is a strip marched from high x to low x; a strip's contact
/// starts with zero traction wherever the pressure becomes positive.
pub fn on_grid(
    grid: &GapGrid,
    pressure_pa: &[f64],
    flex: &Flexibility,
    c: &Creepages,
    mu: f64,
) -> Traction {
    let (nx, ny) = (grid.nx, grid.ny);
    let mut t = Traction::default();
    let normal: f64 = pressure_pa.iter().sum::<f64>() * grid.dx * grid.dy;
    let mut xs = Vec::with_capacity(nx);
    let mut dxs = Vec::with_capacity(nx);
    let mut bound = Vec::with_capacity(nx);
    let mut sums = Sums::default();
    let da = grid.dx * grid.dy;
    for iy in 0..ny {
        let y = grid.y0 + iy as f64 * grid.dy;
        let mut ix = nx;
        while ix > 0 {
            // the next run of loaded elements, from its leading edge
            while ix > 0 && pressure_pa[(ix - 1) * ny + iy] <= 0.0 {
                ix -= 1;
            }
            xs.clear();
            dxs.clear();
            bound.clear();
            while ix > 0 && pressure_pa[(ix - 1) * ny + iy] > 0.0 {
                ix -= 1;
                xs.push(grid.x0 + ix as f64 * grid.dx);
                dxs.push(if xs.len() == 1 {
                    0.5 * grid.dx
                } else {
                    grid.dx
                });
                bound.push(mu * pressure_pa[ix * ny + iy]);
            }
            if xs.is_empty() {
                break;
            }
            strip(&xs, &dxs, y, &bound, flex, c, &mut |x, y, px, py, s| {
                sums.add(x, y, px, py, s, da);
                t.push(x, y, px, py, s, da);
            });
        }
    }
    t.forces = sums.forces(normal, mu);
    t.stick_fraction = sums.stick_fraction();
    t
}

/// FASTSIM on a patch's half-space pressure `solution`: the patch's `creepages`, Kalker's
/// flexibilities of its Hertz ellipse `hertz` (coefficients for Poisson's ratio `poisson`,
/// shear modulus `shear_pa`), friction coefficient `friction`.
pub fn on_half_space(
    hertz: &HertzContact,
    creepages: &Creepages,
    solution: &PressureSolution,
    shear_pa: f64,
    poisson: f64,
    friction: f64,
) -> Traction {
    let (a, b) = (hertz.a_m, hertz.b_m);
    let k = super::kalker::coefficients(a / b, poisson);
    let flex = Flexibility::kalker(&k, shear_pa, a, b);
    on_grid(
        &solution.grid,
        &solution.pressure_pa,
        &flex,
        creepages,
        friction,
    )
}
