//! One patch assessed below its surface: the stress field under its pressure and traction, its
//! peaks, the elastic–perfectly-plastic solution, the first-yield load and its place on the
//! shakedown map — what `rapier-rail pressure --subsurface` reports.

use std::time::Instant;

use super::fatigue::{shakedown_region, surface_fatigue_index, ShakedownRegion, Steel};
use super::plastic::{first_yield_load, half_extent_m, solve_plastic, FirstYieldError};
use super::{default_depths, stress_field, StressField, StressPeak};
use crate::contact::normal::half_space::{GapGrid, PressureOptions, PressureSolution};
use crate::contact::tangential::fastsim::Traction;

/// Depths of the assessment's stress field (surface to 1.5 × the smaller half-extent).
pub const ASSESS_DEPTHS: usize = 10;

/// A patch below its surface.
#[derive(Clone, Debug, PartialEq)]
pub struct PatchAssessment {
    /// The stresses in the body on [`ASSESS_DEPTHS`] depths.
    pub field: StressField,
    /// The largest von Mises stress.
    pub max_von_mises: StressPeak,
    /// The largest orthogonal shear stress |τxz|.
    pub max_orthogonal_shear: StressPeak,
    /// Area of the elastic–perfectly-plastic solution's elements at the yield pressure \[m²\].
    pub plastic_area_m2: f64,
    /// The permanent indentation there \[m\].
    pub plastic_depth_m: f64,
    /// The yield pressure used \[Pa\].
    pub yield_pressure_pa: f64,
    /// Normal load of first yield (frictionless, von Mises) \[N\].
    pub first_yield_load_n: f64,
    /// Traction coefficient √(Fx² + Fy²)/N.
    pub traction_coefficient: f64,
    /// Load factor p_max/k.
    pub load_factor: f64,
    /// Ekberg's surface fatigue index.
    pub fi_surf: f64,
    /// The shakedown map's region: elastic when the largest von Mises stress of this patch's
    /// field stays below the yield stress, otherwise the line-contact map's region above the
    /// elastic limit (at least elastic shakedown).
    pub shakedown_region: ShakedownRegion,
    /// Wall time of the stress field alone \[s\].
    pub field_time_s: f64,
    /// Wall time of the assessment \[s\].
    pub time_s: f64,
}

/// The traction of `t` on `grid`'s elements (row-major), times `sign` (−1: the traction on the
/// other body).
pub fn traction_grid(grid: &GapGrid, t: &Traction, sign: f64) -> Vec<(f64, f64)> {
    let mut q = vec![(0.0, 0.0); grid.nx * grid.ny];
    for (&(x, y), &(px, py)) in t.points_m.iter().zip(&t.traction_pa) {
        let ix = ((x - grid.x0) / grid.dx).round();
        let iy = ((y - grid.y0) / grid.dy).round();
        if ix >= 0.0 && iy >= 0.0 && (ix as usize) < grid.nx && (iy as usize) < grid.ny {
            q[ix as usize * grid.ny + iy as usize] = (sign * px, sign * py);
        }
    }
    q
}

/// Assesses the solved patch `s` with the surface traction `traction` on the body (row-major
/// like its grid) and traction coefficient `traction_coefficient`, contact modulus
/// `e_star_pa`, Poisson's ratio `poisson`, the body's `steel`.
pub fn assess_patch(
    s: &PressureSolution,
    traction: Option<&[(f64, f64)]>,
    traction_coefficient: f64,
    e_star_pa: f64,
    poisson: f64,
    steel: &Steel,
) -> Result<PatchAssessment, FirstYieldError> {
    let start = Instant::now();
    let depths = default_depths(half_extent_m(s), ASSESS_DEPTHS);
    let field = stress_field(&s.grid, &s.pressure_pa, traction, poisson, &depths)?;
    let field_time_s = start.elapsed().as_secs_f64();
    let opts = PressureOptions::default();
    let load = s.normal_force_n;
    let plastic = solve_plastic(
        s.grid.clone(),
        load,
        e_star_pa,
        steel.yield_pressure_pa(),
        &opts,
    )?;
    let first = first_yield_load(
        &s.grid,
        load,
        e_star_pa,
        poisson,
        steel,
        ASSESS_DEPTHS,
        &opts,
    )?;
    let k = steel.shear_yield_pa;
    let max_von_mises = field.max_von_mises();
    let region = if max_von_mises.value_pa <= steel.yield_stress_pa {
        ShakedownRegion::Elastic
    } else {
        shakedown_region(s.p_max_pa / k, traction_coefficient)
            .max(ShakedownRegion::ElasticShakedown)
    };
    Ok(PatchAssessment {
        max_von_mises,
        max_orthogonal_shear: field.max_orthogonal_shear(),
        field,
        plastic_area_m2: plastic.plastic_area_m2,
        plastic_depth_m: plastic.plastic_depth_m,
        yield_pressure_pa: plastic.yield_pressure_pa,
        first_yield_load_n: first,
        traction_coefficient,
        load_factor: s.p_max_pa / k,
        fi_surf: surface_fatigue_index(traction_coefficient, s.p_max_pa, k),
        shakedown_region: region,
        field_time_s,
        time_s: start.elapsed().as_secs_f64(),
    })
}
