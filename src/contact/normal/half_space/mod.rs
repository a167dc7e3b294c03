//! Non-Hertzian normal contact: the pressure distribution and contact area of a patch on two
//! elastic half-spaces, by the boundary-element method of Kalker's exact theory (as CONTACT).
//!
//! ## Method
//! * The potential contact area is a grid of `nx × ny` rectangular elements of `dx × dy` in the
//!   contact's tangent plane (x the rolling direction, y lateral), with the undeformed gap
//!   `h(x, y)` between the surfaces at each element centre ([`GapGrid`]; from the real wheel and
//!   rail profiles by [`gap_from_profiles`], not a quadratic fit).
//! * Influence coefficients: the normal displacement at an element centre under a uniform unit
//!   pressure on another element (Love 1929; Johnson, Contact Mechanics, eq. 3.25), for both
//!   bodies together: `u = [h(x+a, y+b) − h(x+a, y−b) − h(x−a, y+b) + h(x−a, y−b)] / (π E*)`,
//!   `h(X, Y) = X asinh(Y/|X|) + Y asinh(X/|Y|)`, a and b the element's half sizes, E* the
//!   contact modulus.
//! * Solution: "pressure ≥ 0, deformed gap ≥ 0, complementary", with the total load prescribed
//!   (or the approach: [`solve_normal_approach`]) by the constrained conjugate-gradient method
//!   of Polonsky & Keer (Wear 231, 1999). Each iteration needs two convolutions with the
//!   influence kernel (the displacements of the pressure and of the search direction), by
//!   real-to-complex FFTs on the grid padded to twice its size (the kernel's transform, real
//!   since the kernel is even, computed once per grid). The iteration starts from a pressure
//!   shaped like √(1 − gap/level) over the lowest quarter of the gap's range (or a given one) and
//!   stops when the relative change of the pressure (Σ|Δp| / Σp) is below the tolerance.
//!
//! The result ([`PressureSolution`]) gives the pressure grid, the contact area, the maximum
//!
//! * [`grid`]: the potential contact area and its undeformed gap.
//! * [`influence`]: Love's influence coefficients and their FFT convolution.
//! * `solver`: the Polonsky–Keer constrained conjugate gradients.
//! * [`gap`]: the undeformed gap from the real wheel and rail profiles.
//! * [`patches`]: the contact search's patches solved on half-spaces, and the half-space law
//!   the time loop uses for conformal points.

mod cosine;
pub(crate) mod fft2;
pub mod gap;
pub mod grid;
pub mod influence;
pub mod patches;
mod solver;
pub(crate) mod symmetric;

pub use gap::{gap_from_profiles, ProfileGap};
pub use grid::GapGrid;
pub use influence::love_influence;
pub use patches::{half_space_law, solve_patch, solve_wheel, HertzPatch, PatchPressure};

use solver::{solve_capped, solve_core, Prescribed};

/// Errors of the normal problem.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum PressureError {
    /// An input is out of range.
    #[error("pressure: invalid {what}: {value}")]
    Invalid {
        /// What.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// The contact reaches the edge of the potential contact area even after enlarging it.
    #[error("pressure: the contact area reaches the edge of the {nx} × {ny} grid")]
    GridTooSmall {
        /// Elements along x.
        nx: usize,
        /// Elements along y.
        ny: usize,
    },
}

/// Solver settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PressureOptions {
    /// Relative change of the pressure at which the iteration stops (default 1e-5).
    pub tolerance: f64,
    /// Iteration limit (default 500).
    pub max_iterations: usize,
}

impl Default for PressureOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-5,
            max_iterations: 500,
        }
    }
}

/// The solved normal problem of one patch.
#[derive(Clone, Debug, PartialEq)]
pub struct PressureSolution {
    /// The grid (and its undeformed gap).
    pub grid: GapGrid,
    /// Pressure at each element, row-major as the grid \[Pa\].
    pub pressure_pa: Vec<f64>,
    /// Total normal force \[N\].
    pub normal_force_n: f64,
    /// Contact area: the elements carrying pressure \[m²\].
    pub area_m2: f64,
    /// Largest element pressure \[Pa\].
    pub p_max_pa: f64,
    /// Approach of the two bodies (the rigid-body interpenetration) \[m\].
    pub approach_m: f64,
    /// Centre of pressure in the grid's coordinates (x, y) \[m\].
    pub centre_m: (f64, f64),
    /// Conjugate-gradient iterations.
    pub iterations: usize,
    /// Relative change of the pressure at the last iteration.
    pub residual: f64,
    /// Whether the contact area touches the grid's edge (the grid was too small).
    pub touches_edge: bool,
}

/// Solves the normal problem on `grid` for the total load `load_n` (Polonsky–Keer).
pub fn solve_normal(
    grid: GapGrid,
    load_n: f64,
    e_star_pa: f64,
    opts: &PressureOptions,
) -> Result<PressureSolution, PressureError> {
    solve_normal_from(grid, load_n, e_star_pa, opts, None)
}

/// [`solve_normal`] from an initial pressure (one value per element; scaled to the load).
pub fn solve_normal_from(
    grid: GapGrid,
    load_n: f64,
    e_star_pa: f64,
    opts: &PressureOptions,
    initial: Option<Vec<f64>>,
) -> Result<PressureSolution, PressureError> {
    solve_core(grid, Prescribed::Load(load_n), e_star_pa, opts, initial)
}

/// Solves the normal problem on `grid` with the approach prescribed instead of the load:
/// the bodies interpenetrate rigidly by `approach_m` beyond the grid's smallest gap (the
/// fixed-approach form of Polonsky & Keer's method).
pub fn solve_normal_approach(
    grid: GapGrid,
    approach_m: f64,
    e_star_pa: f64,
    opts: &PressureOptions,
) -> Result<PressureSolution, PressureError> {
    if !(approach_m.is_finite() && approach_m > 0.0) {
        return Err(PressureError::Invalid {
            what: "approach [m]",
            value: approach_m,
        });
    }
    solve_core(
        grid,
        Prescribed::Approach(approach_m),
        e_star_pa,
        opts,
        None,
    )
}

/// Solves the normal problem on `grid` for the load `load_n` with the pressure bounded by
/// `yield_pressure_pa`: an elastic–perfectly-plastic surface (the elements at the bound sink in
/// plastically; see [`crate::contact::subsurface::plastic`]). The bounded problem is solved
/// with the approach prescribed (well posed however much of the contact is at the bound), the
/// approach found by the Illinois variant of regula falsi from the elastic one (a lower
/// bound: bounding the pressure only lowers the force) until the load is carried to 1e-7.
pub fn solve_normal_capped(
    grid: GapGrid,
    load_n: f64,
    e_star_pa: f64,
    yield_pressure_pa: f64,
    opts: &PressureOptions,
) -> Result<PressureSolution, PressureError> {
    if !(yield_pressure_pa > 0.0) {
        return Err(PressureError::Invalid {
            what: "yield pressure [Pa]",
            value: yield_pressure_pa,
        });
    }
    let elastic = solve_normal(grid.clone(), load_n, e_star_pa, opts)?;
    if elastic.p_max_pa <= yield_pressure_pa {
        return Ok(elastic);
    }
    let at = |d: f64, initial: Option<Vec<f64>>| {
        solve_capped(
            grid.clone(),
            Prescribed::Approach(d),
            e_star_pa,
            opts,
            initial,
            yield_pressure_pa,
        )
    };
    let (mut lo, mut hi) = (elastic.approach_m, 2.0 * elastic.approach_m);
    let mut s_lo = at(lo, Some(elastic.pressure_pa.clone()))?;
    let mut s_hi = at(hi, Some(s_lo.pressure_pa.clone()))?;
    for _ in 0..40 {
        if s_hi.normal_force_n >= load_n {
            break;
        }
        (lo, s_lo) = (hi, s_hi);
        hi *= 2.0;
        s_hi = at(hi, Some(s_lo.pressure_pa.clone()))?;
    }
    let (mut f_lo, mut f_hi) = (s_lo.normal_force_n - load_n, s_hi.normal_force_n - load_n);
    let mut best = if f_hi.abs() < f_lo.abs() {
        s_hi.clone()
    } else {
        s_lo.clone()
    };
    let mut side = 0;
    for _ in 0..60 {
        if (best.normal_force_n / load_n - 1.0).abs() < 1e-7 || f_hi <= f_lo {
            break;
        }
        let d = hi - f_hi * (hi - lo) / (f_hi - f_lo);
        let s = at(d, Some(best.pressure_pa.clone()))?;
        let f = s.normal_force_n - load_n;
        if f > 0.0 {
            (hi, f_hi) = (d, f);
            if side == 1 {
                f_lo *= 0.5;
            }
            side = 1;
        } else {
            (lo, f_lo) = (d, f);
            if side == -1 {
                f_hi *= 0.5;
            }
            side = -1;
        }
        best = s;
    }
    Ok(best)
}

/// The normal surface displacement of both bodies together under `pressure_pa` on `grid`'s
/// elements (row-major), contact modulus `e_star_pa` \[m\].
pub fn surface_displacement(grid: &GapGrid, pressure_pa: &[f64], e_star_pa: f64) -> Vec<f64> {
    let mut conv = influence::Convolution::new(grid.nx, grid.ny, grid.dx, grid.dy, e_star_pa);
    let mut u = vec![0.0; grid.nx * grid.ny];
    conv.apply(pressure_pa, &mut u);
    u
}
