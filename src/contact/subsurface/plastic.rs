//! Plastic deformation in the contact zone.
//!
//! * **Elastic–perfectly-plastic normal contact** ([`solve_plastic`]): the established
//!   simplification of a half-space whose surface pressure cannot exceed a yield pressure
//!   `p_y` (the hardness of fully plastic indentation, `p_y = 2.8 σ_y` after Tabor; see
//!   [`Steel::yield_pressure_pa`]): Polonsky & Keer's iteration with the pressure bounded,
//!   the elements at the bound sinking in plastically. It gives the plastic region (area,
//!   extent, depth of the permanent indentation), the approach and the redistributed
//!   pressure; without the bound it is the elastic solution.
//! * **First yield** ([`first_yield_load`]): the load at which the largest von Mises stress
//!   below the elastic patch reaches the yield stress, by iterating on the Hertz scaling
//!   `σ_vm ∝ N^{1/3}` with a full solve and stress field each time.

use super::fatigue::Steel;
use super::{default_depths, stress_field, StressField, SubsurfaceError};
use crate::contact::normal::half_space::{
    solve_normal, solve_normal_capped, surface_displacement, GapGrid, PressureError,
    PressureOptions, PressureSolution,
};

/// An elastic–perfectly-plastic solution of a patch.
#[derive(Clone, Debug, PartialEq)]
pub struct PlasticSolution {
    /// The normal problem's solution with the bounded pressure.
    pub solution: PressureSolution,
    /// The bound \[Pa\].
    pub yield_pressure_pa: f64,
    /// Area of the elements at the bound \[m²\].
    pub plastic_area_m2: f64,
    /// Where: the plastic elements' extent `[x_min, x_max, y_min, y_max]` (element centres,
    /// the grid's frame) \[m\]; zeros without plastic elements.
    pub plastic_extent_m: [f64; 4],
    /// The deepest permanent indentation: how far the plastic elements sink beyond the elastic
    /// surface (both bodies' approach less their elastic displacement and gap) \[m\].
    pub plastic_depth_m: f64,
}

/// Solves the normal problem of `grid` for `load_n` on an elastic–perfectly-plastic surface
/// of yield pressure `yield_pressure_pa`.
pub fn solve_plastic(
    grid: GapGrid,
    load_n: f64,
    e_star_pa: f64,
    yield_pressure_pa: f64,
    opts: &PressureOptions,
) -> Result<PlasticSolution, PressureError> {
    let s = solve_normal_capped(grid, load_n, e_star_pa, yield_pressure_pa, opts)?;
    let g = &s.grid;
    let u = surface_displacement(g, &s.pressure_pa, e_star_pa);
    let hmin = g.gap_m.iter().cloned().fold(f64::INFINITY, f64::min);
    // the level the elastic elements close to: approach beyond the smallest gap
    let level = s.approach_m + hmin;
    let bound = yield_pressure_pa * (1.0 - 1e-9);
    let (mut n, mut depth) = (0usize, 0.0f64);
    let mut ext = [
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    for (i, &p) in s.pressure_pa.iter().enumerate() {
        if p >= bound {
            n += 1;
            depth = depth.max(level - (u[i] + g.gap_m[i]));
            let (x, y) = g.centre(i / g.ny, i % g.ny);
            ext = [ext[0].min(x), ext[1].max(x), ext[2].min(y), ext[3].max(y)];
        }
    }
    if n == 0 {
        ext = [0.0; 4];
    }
    Ok(PlasticSolution {
        plastic_area_m2: n as f64 * g.dx * g.dy,
        plastic_extent_m: ext,
        plastic_depth_m: depth.max(0.0),
        yield_pressure_pa,
        solution: s,
    })
}

/// The smaller half-extent of a solution's contact area \[m\] (the scale of its depths).
pub fn half_extent_m(s: &PressureSolution) -> f64 {
    let g = &s.grid;
    let (mut x0, mut x1, mut y0, mut y1) = (usize::MAX, 0, usize::MAX, 0);
    for (i, &p) in s.pressure_pa.iter().enumerate() {
        if p > 0.0 {
            let (ix, iy) = (i / g.ny, i % g.ny);
            x0 = x0.min(ix);
            x1 = x1.max(ix);
            y0 = y0.min(iy);
            y1 = y1.max(iy);
        }
    }
    if x0 == usize::MAX {
        return g.dx.min(g.dy);
    }
    let hx = 0.5 * (x1 - x0 + 1) as f64 * g.dx;
    let hy = 0.5 * (y1 - y0 + 1) as f64 * g.dy;
    hx.min(hy)
}

/// The frictionless stress field below a solution on `count` depths down to 1.5 times its
/// smaller half-extent.
pub fn field_of(
    s: &PressureSolution,
    poisson: f64,
    count: usize,
) -> Result<StressField, SubsurfaceError> {
    let depths = default_depths(half_extent_m(s), count);
    stress_field(&s.grid, &s.pressure_pa, None, poisson, &depths)
}

/// Errors of the first-yield search.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum FirstYieldError {
    /// The normal problem failed.
    #[error(transparent)]
    Pressure(#[from] PressureError),
    /// The stress field failed.
    #[error(transparent)]
    Subsurface(#[from] SubsurfaceError),
}

/// The normal load at which the largest von Mises stress under the elastic, frictionless
/// patch of `grid` reaches `steel`'s yield stress \[N\], from the load `load_n`: each round
/// solves the patch and its stress field on `depths` depths and scales the load by
/// `(σ_y/σ_vm)³` (exact for Hertz), until it changes by less than 1e-4. A first-yield load
/// above `load_n` is that scaling's from the last solve at most `load_n` (the grid is sized
/// for `load_n`: a larger contact would not fit it).
pub fn first_yield_load(
    grid: &GapGrid,
    load_n: f64,
    e_star_pa: f64,
    poisson: f64,
    steel: &Steel,
    depths: usize,
    opts: &PressureOptions,
) -> Result<f64, FirstYieldError> {
    let mut n = load_n;
    for _ in 0..8 {
        let s = solve_normal(grid.clone(), n, e_star_pa, opts)?;
        let vm = field_of(&s, poisson, depths)?.max_von_mises().value_pa;
        if !(vm > 0.0) {
            break;
        }
        let next = n * (steel.yield_stress_pa / vm).powi(3);
        let done = ((next - n) / n).abs() < 1e-4 || next > load_n;
        n = next;
        if done {
            break;
        }
    }
    Ok(n)
}
