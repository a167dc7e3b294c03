//! The exact tangential problem of a patch: Kalker's theory of steady rolling (and of a
//! shift from rest) on elastic half-spaces with Coulomb friction — the traction distribution,
//! the stick (adhesion) and slip areas, the creep forces and the spin moment — on the grid
//! and with the normal pressure of the half-space normal solve
//! ([`crate::contact::normal::half_space`]).
//!
//! ## The discrete problem
//! * The tangential traction `p = (p_x, p_y)` is uniform on each element; the relative
//!   tangential displacement of the two surfaces is `u = A p`, with Cerruti's influence
//!   coefficients ([`influence`]). Quasi-identity: the coupling between the normal and
//!   tangential problems through the difference of the bodies' elastic constants is left out
//!   (zero for steel on steel), so the pressure of the normal solve is the pressure here.
//! * **Steady rolling** (x the rolling direction, leading edge at +x): the slip of a material
//!   point over the time it takes to cross one element, `S = w dx + u − u⁺`, with `u⁺` the
//!   displacement of the element upstream (the one at x + dx, where the material was) and the
//!   rigid slip `w = (ξ − φ y, η + φ x)` (longitudinal, lateral and spin creepages; y the
//!   element's centre, x the middle of the travel, half an element upstream of it, in the
//!   grid's coordinates). Kalker's discretisation, as CONTACT's.
//! * **Shift from rest** (Cattaneo–Mindlin): `S = δ + u`, δ the rigid shift of the wheel.
//! * Coulomb's law element by element with the bound `μ p_n`: stick (`S = 0`, `|p| ≤ μ p_n`)
//!   or slip (`p = −μ p_n S/|S|`).
//!
//! ## Solution
//! [`TangentialSolver::ActiveSet`] (default): with the split of the loaded elements into stick
//! and slip and the slip tractions held, the stick tractions solve `S = 0` — a linear system,
//! by restarted GMRES on the FFT convolution, preconditioned by the rolling problem's local form
//! (each strip's traction the sum of its increments from the leading edge, FASTSIM's
//! structure) and solved only as accurately as the outer iteration is far from converged;
//! then each element's own problem (the others held: sticking when that is within the bound,
//! else sliding at the bound against its slip, a one-dimensional root) gives the new split and
//! slip directions, Anderson's mixing of the last updates accelerating the iteration, until no
//! traction changes by more than the tolerance of the largest. A product costs four FFTs.
//!
//! [`TangentialSolver::GaussSeidel`] (the fallback and the cross-check): the same element
//! problem element by element, every loaded element's slip updated after each change
//! (Vollebregt's ConvexGS: the problem of a shift is convex, A symmetric positive definite).
//! Steady rolling is the limit of the transient problem marched one element's travel per step,
//! each step such a convex problem warm-started from the last (Gauss–Seidel on the steady
//! equations directly does not converge: see `solver`). A sweep costs (loaded elements)²
//! kernel products; the fallback's work is bounded.
//!
//! The forces are on the wheel in the contact frame with the sign convention of
//! [`super::kalker`] (`F_x = −G a b C₁₁ ξ` at small creepage).

mod active;
mod convolution;
pub mod influence;
mod solver;

use super::kalker::CreepForces;
use super::Creepages;
use crate::contact::normal::half_space::GapGrid;
pub use influence::{tangential_influence, InfluenceTable};

/// Errors of the tangential problem.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum TangentialError {
    /// An input is out of range.
    #[error("tangential problem: invalid {what}: {value}")]
    Invalid {
        /// What.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// The pressure field does not match the grid.
    #[error("tangential problem: {pressures} pressures for a grid of {elements} elements")]
    Grid {
        /// Pressures given.
        pressures: usize,
        /// Elements of the grid.
        elements: usize,
    },
    /// The sweeps did not settle.
    #[error(
        "tangential problem: no convergence in {sweeps} sweeps (largest traction change {residual:.2e} of the largest traction, against {tolerance:.0e})"
    )]
    NotConverged {
        /// Sweeps made.
        sweeps: usize,
        /// Last residual.
        residual: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
}

/// What moves the wheel's surface against the rail's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motion {
    /// Steady rolling in +x with these creepages.
    Rolling(Creepages),
    /// A rigid shift of the wheel from rest (x, y) \[m\], no rolling (Cattaneo–Mindlin).
    Shift {
        /// Shift along x \[m\].
        x_m: f64,
        /// Shift along y \[m\].
        y_m: f64,
    },
}

/// The elastic constants and friction of the pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangentialMaterial {
    /// Shear modulus of both bodies \[Pa\].
    pub shear_pa: f64,
    /// Poisson's ratio of both bodies.
    pub poisson: f64,
    /// Coulomb friction coefficient.
    pub friction: f64,
}

impl TangentialMaterial {
    /// The constants of a contact material.
    pub fn of(material: &crate::contact::ContactMaterial) -> Self {
        Self {
            shear_pa: material.shear_pa(),
            poisson: material.poisson,
            friction: material.friction,
        }
    }
}

/// Which iteration solves the discrete problem (both find the same solution).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TangentialSolver {
    /// The active-set iteration with GMRES and the FFT convolution (default; falls back to
    /// [`TangentialSolver::GaussSeidel`] if its split of stick and slip does not settle).
    #[default]
    ActiveSet,
    /// Gauss–Seidel element by element (the transient march for rolling): simple and robust,
    /// (loaded elements)² per sweep and many sweeps.
    GaussSeidel,
}

/// Solver settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangentialOptions {
    /// The iteration.
    pub solver: TangentialSolver,
    /// Largest change of an element's traction in the last update (an outer iteration, a
    /// sweep or a step of the march), relative to the largest traction, at which the
    /// iteration stops (default 1e-4: on the benchmark patch the creep forces are then those
    /// at 1e-6 to six digits, in 11 updates instead of 17).
    pub tolerance: f64,
    /// Sweep limit, over all the steps of a march (default 20 000).
    pub max_sweeps: usize,
}

impl Default for TangentialOptions {
    fn default() -> Self {
        Self {
            solver: TangentialSolver::ActiveSet,
            tolerance: 1e-4,
            max_sweeps: 20_000,
        }
    }
}

/// Where an element is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Region {
    /// Not loaded (no pressure).
    Outside,
    /// In the stick (adhesion) area.
    Stick,
    /// In the slip area.
    Slip,
}

/// The solved tangential problem of one patch.
#[derive(Clone, Debug, PartialEq)]
pub struct TangentialSolution {
    /// Traction on the wheel at each element (x, y), row-major as the grid \[Pa\].
    pub traction_pa: Vec<(f64, f64)>,
    /// Each element's region, row-major as the grid.
    pub region: Vec<Region>,
    /// The creep forces on the wheel and the spin moment about the grid's origin (contact
    /// frame); `saturation` is |F| / (μ N).
    pub forces: CreepForces,
    /// Area of the elements that stick \[m²\].
    pub stick_area_m2: f64,
    /// Area of the elements that slip \[m²\].
    pub slip_area_m2: f64,
    /// Largest traction magnitude \[Pa\].
    pub max_traction_pa: f64,
    /// The iteration that solved it.
    pub solved_by: TangentialSolver,
    /// Its iterations: the active set's updates of the split, or Gauss–Seidel's sweeps (over
    /// all the steps of the march).
    pub iterations: usize,
}

/// Solves the tangential problem on `grid` with the normal pressure `pressure_pa` (row-major
/// `[ix * ny + iy]`, as the normal solve gives it) for `motion`.
pub fn solve_tangential(
    grid: &GapGrid,
    pressure_pa: &[f64],
    material: &TangentialMaterial,
    motion: Motion,
    options: &TangentialOptions,
) -> Result<TangentialSolution, TangentialError> {
    check(grid, pressure_pa, material, &motion)?;
    let table = InfluenceTable::new(
        grid.nx,
        grid.ny,
        grid.dx,
        grid.dy,
        material.shear_pa,
        material.poisson,
    );
    solve_with_table(grid, pressure_pa, material, motion, options, &table)
}

/// [`solve_tangential`] with the influence table of the grid already built (it depends only
/// on the grid's size and elements and the elastic constants).
pub fn solve_with_table(
    grid: &GapGrid,
    pressure_pa: &[f64],
    material: &TangentialMaterial,
    motion: Motion,
    options: &TangentialOptions,
    table: &InfluenceTable,
) -> Result<TangentialSolution, TangentialError> {
    check(grid, pressure_pa, material, &motion)?;
    let ny = grid.ny;
    // the loaded elements, leading edge (largest x) first
    let at: Vec<(usize, usize)> = (0..grid.nx)
        .rev()
        .flat_map(|ix| (0..ny).map(move |iy| (ix, iy)))
        .filter(|&(ix, iy)| pressure_pa[ix * ny + iy] > 0.0)
        .collect();
    let rigid: Vec<(f64, f64)> = at
        .iter()
        .map(|&(ix, iy)| {
            let (x, y) = grid.centre(ix, iy);
            match motion {
                // the rigid slip over the element's travel, from x + dx to x: at its middle
                Motion::Rolling(c) => (
                    grid.dx * (c.longitudinal - c.spin_1pm * y),
                    grid.dx * (c.lateral + c.spin_1pm * (x + 0.5 * grid.dx)),
                ),
                Motion::Shift { x_m, y_m } => (x_m, y_m),
            }
        })
        .collect();
    let bound: Vec<f64> = at
        .iter()
        .map(|&(ix, iy)| material.friction * pressure_pa[ix * ny + iy])
        .collect();
    let rolling = matches!(motion, Motion::Rolling(_));
    let k0 = table.at(0, 0);
    let mut active = active::Active {
        conv: convolution::Convolution::new(table, grid.nx, grid.ny),
        nx: grid.nx,
        ny: grid.ny,
        rolling,
        k0: (k0[0], k0[1]),
        at: &at,
        rigid: &rigid,
        bound: &bound,
    };
    let found = match options.solver {
        TangentialSolver::ActiveSet => active.solve(options.tolerance),
        TangentialSolver::GaussSeidel => None,
    };
    let solved = match found {
        Some(found) => (
            TangentialSolver::ActiveSet,
            solver::Solved {
                traction: found.traction,
                slip: found.slip,
                sweeps: found.iterations,
                residual: found.residual,
            },
        ),
        None => (
            TangentialSolver::GaussSeidel,
            solver::Problem {
                table,
                rolling,
                at: &at,
                rigid: &rigid,
                bound: &bound,
            }
            .solve(
                options.tolerance,
                fallback_sweeps(options.max_sweeps, at.len()),
            ),
        ),
    };
    let (solved_by, solved) = solved;
    if solved.residual > options.tolerance {
        return Err(TangentialError::NotConverged {
            sweeps: solved.sweeps,
            residual: solved.residual,
            tolerance: options.tolerance,
        });
    }
    let mut solution = assemble(grid, pressure_pa, material, &at, &solved);
    solution.solved_by = solved_by;
    Ok(solution)
}

/// Gauss–Seidel's work at most, in kernel products (a sweep is (loaded elements)² of them):
/// about ten seconds; the fallback of a large patch stops there rather than run for minutes.
const FALLBACK_WORK: f64 = 5e9;

/// The sweeps the fallback may make on `loaded` elements: `max_sweeps`, within
/// [`FALLBACK_WORK`].
fn fallback_sweeps(max_sweeps: usize, loaded: usize) -> usize {
    let per_sweep = (loaded as f64).powi(2).max(1.0);
    max_sweeps.min((FALLBACK_WORK / per_sweep) as usize).max(1)
}

fn check(
    grid: &GapGrid,
    pressure_pa: &[f64],
    material: &TangentialMaterial,
    motion: &Motion,
) -> Result<(), TangentialError> {
    let elements = grid.nx * grid.ny;
    if pressure_pa.len() != elements || elements == 0 {
        return Err(TangentialError::Grid {
            pressures: pressure_pa.len(),
            elements,
        });
    }
    let invalid = |what, value: f64, ok: bool| {
        if ok {
            Ok(())
        } else {
            Err(TangentialError::Invalid { what, value })
        }
    };
    let m = material;
    invalid(
        "shear modulus [Pa]",
        m.shear_pa,
        m.shear_pa.is_finite() && m.shear_pa > 0.0,
    )?;
    invalid(
        "Poisson's ratio",
        m.poisson,
        (0.0..0.5).contains(&m.poisson),
    )?;
    invalid(
        "friction coefficient",
        m.friction,
        m.friction.is_finite() && m.friction >= 0.0,
    )?;
    if let Some(p) = pressure_pa.iter().find(|p| !(p.is_finite() && **p >= 0.0)) {
        invalid("pressure [Pa]", *p, false)?;
    }
    let values = match *motion {
        Motion::Rolling(c) => [c.longitudinal, c.lateral, c.spin_1pm],
        Motion::Shift { x_m, y_m } => [x_m, y_m, 0.0],
    };
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        invalid("creepage or shift", *v, false)?;
    }
    Ok(())
}

/// The solution on the whole grid, its forces and areas.
fn assemble(
    grid: &GapGrid,
    pressure_pa: &[f64],
    material: &TangentialMaterial,
    at: &[(usize, usize)],
    solved: &solver::Solved,
) -> TangentialSolution {
    let ny = grid.ny;
    let da = grid.dx * grid.dy;
    let mut traction_pa = vec![(0.0, 0.0); grid.nx * ny];
    let mut region = vec![Region::Outside; grid.nx * ny];
    let (mut fx, mut fy, mut mz, mut stick, mut slip, mut max) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0f64);
    for (e, &(ix, iy)) in at.iter().enumerate() {
        let (px, py) = solved.traction[e];
        let (x, y) = grid.centre(ix, iy);
        traction_pa[ix * ny + iy] = (px, py);
        fx += px * da;
        fy += py * da;
        mz += (x * py - y * px) * da;
        max = max.max(px.hypot(py));
        if solved.slip[e] {
            region[ix * ny + iy] = Region::Slip;
            slip += da;
        } else {
            region[ix * ny + iy] = Region::Stick;
            stick += da;
        }
    }
    let limit = material.friction * pressure_pa.iter().sum::<f64>() * da;
    TangentialSolution {
        traction_pa,
        region,
        forces: CreepForces {
            fx_n: fx,
            fy_n: fy,
            mz_nm: mz,
            saturation: if limit > 0.0 {
                fx.hypot(fy) / limit
            } else {
                1.0
            },
        },
        stick_area_m2: stick,
        slip_area_m2: slip,
        max_traction_pa: max,
        solved_by: TangentialSolver::GaussSeidel,
        iterations: solved.sweeps,
    }
}
