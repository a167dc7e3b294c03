//! The JSON of a patch assessed below its surface (`rapier-rail pressure --subsurface`, the
//! study's switch-blade contacts): stresses, plasticity and its place on the shakedown map.

use std::path::Path;

use crate::contact::normal::half_space::PatchPressure;
use crate::contact::quasi_static::WheelsetOnRails;
use crate::contact::subsurface::{assess_patch, traction_grid, Steel};
use crate::contact::tangential::fastsim::Traction;
use crate::contact::Patch;

/// The fields `--subsurface` adds to a patch of `rapier-rail pressure --json` (contract:
/// `max_von_mises_pa`, `max_von_mises_depth_m`, `max_orthogonal_shear_pa`,
/// `max_orthogonal_shear_depth_m`, `plastic_area_m2`, `first_yield_load_n`, `fi_surf`,
/// `shakedown_region`). The stresses are the rail's (the weaker steel by default), under the
/// half-space pressure and the opposite of FASTSIM's traction on the wheel.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SubsurfacePatchOutput {
    /// Largest von Mises stress \[Pa\].
    pub max_von_mises_pa: f64,
    /// Its depth \[m\].
    pub max_von_mises_depth_m: f64,
    /// Largest orthogonal shear stress |τxz| \[Pa\].
    pub max_orthogonal_shear_pa: f64,
    /// Its depth \[m\].
    pub max_orthogonal_shear_depth_m: f64,
    /// Area at the yield pressure of the elastic–perfectly-plastic solution \[m²\].
    pub plastic_area_m2: f64,
    /// Normal load of first yield (frictionless, von Mises) \[N\].
    pub first_yield_load_n: f64,
    /// Ekberg's surface fatigue index μ_t − k/p_max.
    pub fi_surf: f64,
    /// `elastic` (the field's von Mises stress below the yield stress), otherwise
    /// `elastic_shakedown`, `plastic_shakedown` or `ratchetting` by Johnson's map.
    pub shakedown_region: String,
    /// Traction coefficient μ_t = √(Fx² + Fy²)/N (FASTSIM on the half-space pressure).
    pub traction_coefficient: f64,
    /// Load factor p_max/k.
    pub load_factor: f64,
    /// Permanent indentation of the plastic elements \[m\].
    pub plastic_depth_m: f64,
    /// Yield pressure of the plastic solution (2.8 σ_y) \[Pa\].
    pub yield_pressure_pa: f64,
    /// Yield stress and shear yield stress used \[Pa\].
    pub yield_stress_pa: f64,
    /// Shear yield stress k \[Pa\].
    pub shear_yield_pa: f64,
    /// Wall time of the assessment \[s\].
    pub subsurface_time_s: f64,
    /// Wall time of its stress field alone \[s\].
    pub stress_field_time_s: f64,
    /// The PNG of the von Mises stress in the rolling plane through the patch centre (with
    /// `--out`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub von_mises_map: Option<String>,
}

/// Assesses the patch `s` with FASTSIM's `traction` (on the wheel); with `map` the PNG path of
/// its von Mises section.
pub fn subsurface_output(
    s: &PatchPressure,
    traction: &Traction,
    e_star_pa: f64,
    poisson: f64,
    steel: &Steel,
    map: Option<&Path>,
) -> Result<SubsurfacePatchOutput, Box<dyn std::error::Error>> {
    let sol = &s.solution;
    let q = traction_grid(&sol.grid, traction, -1.0);
    let f = &traction.forces;
    let mu_t = if sol.normal_force_n > 0.0 {
        f.fx_n.hypot(f.fy_n) / sol.normal_force_n
    } else {
        0.0
    };
    let a = assess_patch(sol, Some(&q), mu_t, e_star_pa, poisson, steel)?;
    let von_mises_map = match map {
        Some(path) => {
            super::subsurface_plot::von_mises_section(
                path,
                &format!(
                    "von Mises through the centre of pressure, N = {:.1} kN (patch max {:.0} MPa at {:.2} mm deep; yield {:.0} MPa)",
                    sol.normal_force_n / 1e3,
                    a.max_von_mises.value_pa / 1e6,
                    a.max_von_mises.depth_m * 1e3,
                    steel.yield_stress_pa / 1e6
                ),
                sol,
                Some(&q),
                poisson,
                steel.yield_stress_pa,
            )?;
            Some(path.display().to_string())
        }
        None => None,
    };
    Ok(SubsurfacePatchOutput {
        max_von_mises_pa: a.max_von_mises.value_pa,
        max_von_mises_depth_m: a.max_von_mises.depth_m,
        max_orthogonal_shear_pa: a.max_orthogonal_shear.value_pa,
        max_orthogonal_shear_depth_m: a.max_orthogonal_shear.depth_m,
        plastic_area_m2: a.plastic_area_m2,
        first_yield_load_n: a.first_yield_load_n,
        fi_surf: a.fi_surf,
        shakedown_region: a.shakedown_region.name().to_string(),
        traction_coefficient: a.traction_coefficient,
        load_factor: a.load_factor,
        plastic_depth_m: a.plastic_depth_m,
        yield_pressure_pa: a.yield_pressure_pa,
        yield_stress_pa: steel.yield_stress_pa,
        shear_yield_pa: steel.shear_yield_pa,
        subsurface_time_s: a.time_s,
        stress_field_time_s: a.field_time_s,
        von_mises_map,
    })
}

/// A patch's exact tangential solution in `rapier-rail pressure --tangential --json` and the
/// study's switch-blade contacts (contract: every field): Kalker's steady rolling with the patch's creepages on its
/// half-space pressure ([`crate::contact::tangential::exact`]); forces on the wheel in the
/// contact frame, the moment about the grid's origin.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TangentialPatchOutput {
    /// Longitudinal creep force \[N\].
    pub creep_force_x_n: f64,
    /// Lateral creep force \[N\].
    pub creep_force_y_n: f64,
    /// Spin moment about the contact normal \[N·m\].
    pub spin_moment_nm: f64,
    /// Area that sticks (adhesion) \[m²\].
    pub stick_area_m2: f64,
    /// Area that slips \[m²\].
    pub slip_area_m2: f64,
    /// Largest traction magnitude \[Pa\].
    pub max_traction_pa: f64,
    /// Wall time of the tangential solve \[s\].
    pub tangential_solve_time_s: f64,
    /// The traction / stick–slip map written (with `--out`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map: Option<String>,
}

/// The exact tangential solution of patch `s` (of the wheel's Hertz patches `hertz`, with the
/// creepages of its first, as FASTSIM's) for the pair's material, its map into `png` if given.
pub fn tangential_output(
    ws: &WheelsetOnRails,
    hertz: &[Patch],
    s: &PatchPressure,
    png: Option<&Path>,
) -> Result<TangentialPatchOutput, Box<dyn std::error::Error>> {
    use crate::contact::tangential::exact::{
        solve_tangential, Motion, TangentialMaterial, TangentialOptions,
    };
    let material = TangentialMaterial::of(ws.model.material());
    let creepages = hertz[s.patches[0]].creepage;
    let start = std::time::Instant::now();
    let t = solve_tangential(
        &s.solution.grid,
        &s.solution.pressure_pa,
        &material,
        Motion::Rolling(creepages),
        &TangentialOptions::default(),
    )?;
    let time = start.elapsed().as_secs_f64();
    let map = match png {
        Some(f) => {
            let title = format!(
                "traction: Fx {:.0} N, Fy {:.0} N, stick {:.0} % of {:.1} mm²",
                t.forces.fx_n,
                t.forces.fy_n,
                100.0 * t.stick_area_m2 / (t.stick_area_m2 + t.slip_area_m2).max(1e-300),
                (t.stick_area_m2 + t.slip_area_m2) * 1e6
            );
            super::traction_plot::traction_map(f, &title, &s.solution.grid, &t)?;
            Some(f.display().to_string())
        }
        None => None,
    };
    Ok(TangentialPatchOutput {
        creep_force_x_n: t.forces.fx_n,
        creep_force_y_n: t.forces.fy_n,
        spin_moment_nm: t.forces.mz_nm,
        stick_area_m2: t.stick_area_m2,
        slip_area_m2: t.slip_area_m2,
        max_traction_pa: t.max_traction_pa,
        tangential_solve_time_s: time,
        map,
    })
}
