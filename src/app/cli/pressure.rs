//! `rapier-rail pressure`: the patches of `contact` on elastic half-spaces, with PNG maps.

use std::path::Path;

use super::args::{ContactArgs, Patches};
use super::{CliResult, Format};
use crate::app::output::assessment::{
    subsurface_output, tangential_output, SubsurfacePatchOutput, TangentialPatchOutput,
};
use crate::contact::normal::half_space::{solve_wheel, PatchPressure, PressureOptions};
use crate::contact::quasi_static::WheelsetOnRails;
use crate::contact::subsurface::Steel;
use crate::contact::tangential::fastsim;
use crate::contact::{Patch, Side, WheelsetPose};

/// The default element size of `pressure`'s potential contact area (`--grid`) \[m\].
pub const PRESSURE_GRID_M: f64 = 0.2e-3;

/// One patch of `rapier-rail pressure --json` (contract: `normal_force_n`, `area_m2`,
/// `p_max_pa`, `hertz_p0_pa`, `hertz_area_m2`, `centre_y_track_m`, `solve_time_s`).
#[derive(Debug, serde::Serialize)]
pub struct PressurePatchOutput {
    /// Normal force of the patch \[N\].
    pub normal_force_n: f64,
    /// Contact area on half-spaces \[m²\].
    pub area_m2: f64,
    /// Largest pressure on half-spaces \[Pa\].
    pub p_max_pa: f64,
    /// Hertz peak pressure (the largest of the merged patches'; classic point Hertz, with the
    /// curvatures at the minimum of the gap) \[Pa\].
    pub hertz_p0_pa: f64,
    /// Hertz ellipse area π a b (summed over the merged patches) \[m²\].
    pub hertz_area_m2: f64,
    /// Lateral position of the centre of pressure, track frame \[m\].
    pub centre_y_track_m: f64,
    /// Wall time of this patch's solve \[s\].
    pub solve_time_s: f64,
    /// Hertz semi-axes a, b \[m\].
    pub hertz_a_m: f64,
    /// Hertz semi-axis b \[m\].
    pub hertz_b_m: f64,
    /// Approach on half-spaces \[m\].
    pub approach_m: f64,
    /// Hertz approach \[m\].
    pub hertz_approach_m: f64,
    /// Contact angle \[rad\].
    pub contact_angle_rad: f64,
    /// Lateral position of the contact point (Hertz), track frame \[m\].
    pub y_track_m: f64,
    /// Indices of the contact search's patches (as `contact` lists them) that this solution
    /// covers: Hertz patches in one connected contact are one patch on half-spaces.
    pub search_patches: Vec<usize>,
    /// Grid elements (rolling × lateral).
    pub elements: [usize; 2],
    /// Element size \[m\].
    pub element_m: f64,
    /// Conjugate-gradient iterations.
    pub iterations: usize,
    /// Creep forces by FASTSIM on the half-space pressure (the patch's creepages, Kalker's
    /// flexibilities of its Hertz ellipse), and Kalker–Shen–Hedrick–Elkins for comparison \[N\].
    pub fastsim_creep_force_x_n: f64,
    /// Lateral FASTSIM creep force \[N\].
    pub fastsim_creep_force_y_n: f64,
    /// Fraction of the contact area that sticks (FASTSIM).
    pub stick_fraction: f64,
    /// Longitudinal creep force of the Hertz patch (linear Kalker, SHE saturation) \[N\].
    pub creep_force_x_n: f64,
    /// Lateral creep force of the Hertz patch \[N\].
    pub creep_force_y_n: f64,
    /// The PNG map written (with `--out`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub map: Option<String>,
    /// With `--tangential`: the exact tangential solution on the half-space pressure.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tangential: Option<TangentialPatchOutput>,
    /// With `--subsurface`: the stresses below, plasticity and fatigue.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub subsurface: Option<SubsurfacePatchOutput>,
}

/// One wheel of `rapier-rail pressure --json`.
#[derive(Debug, serde::Serialize)]
pub struct PressureWheelOutput {
    /// `left` or `right`.
    pub side: &'static str,
    /// Its patches.
    pub patches: Vec<PressurePatchOutput>,
}

/// `rapier-rail pressure --json`.
#[derive(Debug, serde::Serialize)]
pub struct PressureOutput {
    /// Both wheels.
    pub wheels: Vec<PressureWheelOutput>,
}

/// One patch's pressure on its grid (the half-space solution's, in the patch's tangent plane:
/// x rolling, y lateral across the patch).
#[derive(Clone, Debug)]
pub struct PressureGrid {
    /// Element centres along x \[m\] (`nx`).
    pub x_m: Vec<f64>,
    /// Element centres along y \[m\] (`ny`).
    pub y_m: Vec<f64>,
    /// Pressure, row-major `[ix * ny + iy]` \[Pa\].
    pub pressure_pa: Vec<f64>,
}

/// The pressure grids of every patch of [`pressure`]'s solve: per wheel (left first).
pub fn pressure_grids(
    args: &ContactArgs,
    grid: f64,
) -> Result<Vec<Vec<PressureGrid>>, Box<dyn std::error::Error>> {
    Ok(pressure_output(args, grid, None, None)?.1)
}

/// Each patch's pressure grid, per wheel (left first).
pub type WheelGrids = Vec<Vec<PressureGrid>>;

/// The grid of one solved patch.
fn grid_of(s: &PatchPressure) -> PressureGrid {
    let g = &s.solution.grid;
    PressureGrid {
        x_m: (0..g.nx).map(|i| g.centre(i, 0).0).collect(),
        y_m: (0..g.ny).map(|i| g.centre(0, i).1).collect(),
        pressure_pa: s.solution.pressure_pa.clone(),
    }
}

fn check_grid(grid: f64) -> Result<(), String> {
    if grid.is_finite() && (2e-5..=2e-3).contains(&grid) {
        Ok(())
    } else {
        Err(format!(
            "invalid --grid {grid}: give the element size in metres, 2e-5 … 2e-3"
        ))
    }
}

/// `rapier-rail pressure`: every patch of `contact` on elastic half-spaces; with `subsurface`
/// (the body's steel) each patch's stresses below, plasticity and fatigue too.
pub fn pressure(
    args: &ContactArgs,
    grid: f64,
    out: Option<&Path>,
    subsurface: Option<&Steel>,
    tangential: bool,
    format: Format,
) -> CliResult {
    let (o, _) = pressure_output_with(args, grid, out, subsurface, tangential)?;
    if format == Format::Json {
        return Ok(serde_json::to_string_pretty(&o)?);
    }
    Ok(table(&o))
}

/// What `rapier-rail pressure --json` prints and, per wheel (left first), each patch's
/// pressure grid, from one solve; the PNG maps into `out` if given, with `subsurface` each
/// patch's stresses below.
pub fn pressure_output(
    args: &ContactArgs,
    grid: f64,
    out: Option<&Path>,
    subsurface: Option<&Steel>,
) -> Result<(PressureOutput, WheelGrids), Box<dyn std::error::Error>> {
    pressure_output_with(args, grid, out, subsurface, false)
}

/// [`pressure_output`], with `tangential` each patch's exact tangential solution too (and
/// its map into `out`).
pub fn pressure_output_with(
    args: &ContactArgs,
    grid: f64,
    out: Option<&Path>,
    subsurface: Option<&Steel>,
    tangential: bool,
) -> Result<(PressureOutput, WheelGrids), Box<dyn std::error::Error>> {
    check_grid(grid)?;
    // the Hertz patches the half-space solution is compared with are the classic ones: one
    // point per minimum of the gap, with the curvatures there
    let (ws, c) = args.solve(Patches::Points)?;
    let pose = WheelsetPose::from_shift(args.shift, c.z_m, c.roll_rad, args.yaw);
    let e_star = ws.model.e_star_pa();
    if let Some(d) = out {
        std::fs::create_dir_all(d).map_err(|e| format!("{}: cannot create: {e}", d.display()))?;
    }
    let (mut wheels, mut grids) = (Vec::new(), Vec::new());
    for (k, side) in Side::BOTH.into_iter().enumerate() {
        let name = crate::app::output::side_name(side);
        let mut patches = Vec::new();
        let solved = solve_wheel(
            &ws.wheel(side),
            &ws.rail(side),
            &pose,
            &c.patches[k],
            e_star,
            grid,
            &PressureOptions::default(),
        )?;
        for (i, s) in solved.iter().enumerate() {
            let map = match out {
                Some(d) => Some(pressure_map(d, name, i, s)?),
                None => None,
            };
            let (mut o, traction) = patch_output(args, &ws, &c.patches[k], s, grid, map);
            if tangential {
                let png = out.map(|d| d.join(format!("traction_{name}_{}.png", i + 1)));
                o.tangential = Some(tangential_output(&ws, &c.patches[k], s, png.as_deref())?);
            }
            if let Some(steel) = subsurface {
                let png = out.map(|d| d.join(format!("von_mises_{name}_{}.png", i + 1)));
                o.subsurface = Some(subsurface_output(
                    s,
                    &traction,
                    e_star,
                    args.poisson,
                    steel,
                    png.as_deref(),
                )?);
            }
            patches.push(o);
        }
        grids.push(solved.iter().map(grid_of).collect());
        wheels.push(PressureWheelOutput {
            side: name,
            patches,
        });
    }
    Ok((PressureOutput { wheels }, grids))
}

/// Writes the PNG map of patch `i` of the `name` wheel into `dir`; returns its path.
fn pressure_map(
    dir: &Path,
    name: &str,
    i: usize,
    s: &PatchPressure,
) -> Result<String, Box<dyn std::error::Error>> {
    let f = dir.join(format!("pressure_{name}_{}.png", i + 1));
    crate::app::output::plot::pressure_map(
        &f,
        &format!(
            "{name} wheel, patch {}: N = {:.1} kN, p max {:.0} MPa (Hertz {:.0} MPa)",
            i + 1,
            s.solution.normal_force_n / 1e3,
            s.solution.p_max_pa / 1e6,
            s.hertz_p0_pa / 1e6
        ),
        &s.solution,
    )?;
    Ok(f.display().to_string())
}

/// The JSON of one solved patch `s` (of the wheel's Hertz patches `hertz`), with FASTSIM on
/// its half-space pressure (and that traction).
fn patch_output(
    args: &ContactArgs,
    ws: &WheelsetOnRails,
    hertz: &[Patch],
    s: &PatchPressure,
    grid: f64,
    map: Option<String>,
) -> (PressurePatchOutput, fastsim::Traction) {
    let p = &hertz[s.patches[0]];
    let traction = fastsim::on_half_space(
        &p.hertz,
        &p.creepage,
        &s.solution,
        ws.model.shear_pa(),
        args.poisson,
        args.friction,
    );
    let o = PressurePatchOutput {
        normal_force_n: s.solution.normal_force_n,
        area_m2: s.solution.area_m2,
        p_max_pa: s.solution.p_max_pa,
        hertz_p0_pa: s.hertz_p0_pa,
        hertz_area_m2: s.hertz_area_m2,
        centre_y_track_m: s.centre_y_track_m,
        solve_time_s: s.solve_time_s,
        hertz_a_m: p.hertz.a_m,
        hertz_b_m: p.hertz.b_m,
        approach_m: s.solution.approach_m,
        hertz_approach_m: p.hertz.approach_m,
        contact_angle_rad: p.point.contact_angle_rad,
        y_track_m: p.point.y_track_m,
        search_patches: s.patches.clone(),
        elements: [s.solution.grid.nx, s.solution.grid.ny],
        element_m: grid,
        iterations: s.solution.iterations,
        fastsim_creep_force_x_n: traction.forces.fx_n,
        fastsim_creep_force_y_n: traction.forces.fy_n,
        stick_fraction: traction.stick_fraction,
        creep_force_x_n: s.patches.iter().map(|&j| hertz[j].creep.fx_n).sum(),
        creep_force_y_n: s.patches.iter().map(|&j| hertz[j].creep.fy_n).sum(),
        map,
        tangential: None,
        subsurface: None,
    };
    (o, traction)
}

/// The text table of `pressure`.
fn table(o: &PressureOutput) -> String {
    let mut t = format!(
        "{:>6} {:>9} {:>10} {:>10} {:>10} {:>10} {:>10} {:>9}\n",
        "side",
        "y [mm]",
        "N [N]",
        "p max [MPa]",
        "Hertz [MPa]",
        "area [mm²]",
        "Hertz [mm²]",
        "time [ms]"
    );
    for w in &o.wheels {
        for p in &w.patches {
            t.push_str(&format!(
                "{:>6} {:>9.2} {:>10.0} {:>10.0} {:>10.0} {:>10.2} {:>10.2} {:>9.2}\n",
                w.side,
                p.centre_y_track_m * 1e3,
                p.normal_force_n,
                p.p_max_pa / 1e6,
                p.hertz_p0_pa / 1e6,
                p.area_m2 * 1e6,
                p.hertz_area_m2 * 1e6,
                p.solve_time_s * 1e3
            ));
        }
    }
    t.trim_end().to_string()
}
