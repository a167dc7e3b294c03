//! PNG figures below the surface: the von Mises stress in the rolling plane through a patch,
//! and the shakedown map with a run's patches over its regions.

use std::path::Path;

use plotters::prelude::*;

use super::plot::{labelled_scale, plot_failure, render};
use super::OutputError;
use crate::contact::normal::half_space::PressureSolution;
use crate::contact::subsurface::fatigue::map_limits;
use crate::contact::subsurface::plastic::half_extent_m;
use crate::contact::subsurface::{default_depths, stress_field, von_mises};

/// A section's cells (x, depth, von Mises) \[m, m, Pa\].
type Cells = Vec<(f64, f64, f64)>;
/// A map region: its polygon, colour and name.
type Region = (Vec<(f64, f64)>, RGBColor, &'static str);

/// Depths of the section's field.
const SECTION_DEPTHS: usize = 40;

/// The section's cells (x, depth, von Mises) in the x–z plane through the centre of pressure,
/// the depth step and the section's depth \[m\].
fn section_cells(
    s: &PressureSolution,
    traction: Option<&[(f64, f64)]>,
    poisson: f64,
) -> Result<(Cells, f64, f64), String> {
    let g = &s.grid;
    let depths = default_depths(half_extent_m(s), SECTION_DEPTHS);
    let field =
        stress_field(g, &s.pressure_pa, traction, poisson, &depths).map_err(|e| e.to_string())?;
    let iy = (((s.centre_m.1 - g.y0) / g.dy).round().max(0.0) as usize).min(g.ny - 1);
    let dz = depths[1] - depths[0];
    let cells = (0..g.nx)
        .flat_map(|ix| depths.iter().enumerate().map(move |(k, &z)| (ix, k, z)))
        .map(|(ix, k, z)| {
            let v = von_mises(&field.layer(k)[ix * g.ny + iy]);
            (g.x0 + ix as f64 * g.dx, z, v)
        })
        .collect();
    Ok((cells, dz, depths[SECTION_DEPTHS - 1] + 0.5 * dz))
}

/// Writes the von Mises stress of `s` (with `traction` on the body) in the x–z plane through
/// its centre of pressure, on 40 depths to 1.5 × its smaller half-extent; the cells above
/// `yield_stress_pa` are marked with a dot.
pub fn von_mises_section(
    path: &Path,
    title: &str,
    s: &PressureSolution,
    traction: Option<&[(f64, f64)]>,
    poisson: f64,
    yield_stress_pa: f64,
) -> Result<(), OutputError> {
    let fail = plot_failure(path);
    let g = &s.grid;
    let (cells, dz, z1) = section_cells(s, traction, poisson).map_err(fail)?;
    let top = cells.iter().map(|c| c.2).fold(1e-9, f64::max);
    let (x0, x1) = (g.x0 - 0.5 * g.dx, g.x0 + (g.nx as f64 - 0.5) * g.dx);
    render(path, (1000, 560), |root| {
        let area = root
            .titled(title, ("sans-serif", 18))
            .map_err(|e| e.to_string())?;
        let (left, right) = area.split_horizontally(860);
        let mut chart = ChartBuilder::on(&left)
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(x0 * 1e3..x1 * 1e3, z1 * 1e3..0.0)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("rolling direction [mm]")
            .y_desc("depth [mm]")
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 16))
            .draw()
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(cells.iter().map(|&(x, z, v)| {
                let t = (v / top).clamp(0.0, 1.0);
                Rectangle::new(
                    [
                        ((x - 0.5 * g.dx) * 1e3, (z - 0.5 * dz).max(0.0) * 1e3),
                        ((x + 0.5 * g.dx) * 1e3, (z + 0.5 * dz) * 1e3),
                    ],
                    HSLColor(0.66 * (1.0 - t), 0.9, 0.5).filled(),
                )
            }))
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(
                cells
                    .iter()
                    .filter(|c| c.2 > yield_stress_pa)
                    .map(|&(x, z, _)| Circle::new((x * 1e3, z * 1e3), 1, BLACK.filled())),
            )
            .map_err(|e| e.to_string())?;
        let (bar, _) = right.split_horizontally(140);
        labelled_scale(&bar, top * 1e-6, "von Mises [MPa]")?;
        Ok(())
    })
}

/// The shakedown map's four regions up to `mu_top` and `lf_top`: polygons, colours, names.
fn map_regions(mu_top: f64, lf_top: f64) -> [Region; 4] {
    let steps = 120;
    let mus: Vec<f64> = (0..=steps)
        .map(|i| mu_top * i as f64 / steps as f64)
        .collect();
    // per μ_t: the elastic limit e, the shakedown limit s, the ratchetting line r (1/μ_t)
    let limits: Vec<[f64; 4]> = mus
        .iter()
        .map(|&m| {
            let (e, s) = map_limits(m);
            let e = e.min(lf_top);
            let s = s.clamp(e, lf_top);
            let r = if m > 0.0 {
                (1.0 / m).clamp(s, lf_top)
            } else {
                lf_top
            };
            [m, e, s, r]
        })
        .collect();
    let band = |lo: usize, hi: usize| {
        let at = |l: &[f64; 4], k: usize| {
            if k == 0 {
                0.0
            } else if k == 4 {
                lf_top
            } else {
                l[k]
            }
        };
        let mut poly: Vec<(f64, f64)> = limits.iter().map(|l| (l[0], at(l, hi))).collect();
        poly.extend(limits.iter().rev().map(|l| (l[0], at(l, lo))));
        poly
    };
    [
        (band(0, 1), RGBColor(190, 230, 190), "elastic"),
        (band(1, 2), RGBColor(250, 240, 170), "elastic shakedown"),
        (band(2, 3), RGBColor(250, 200, 140), "plastic shakedown"),
        (band(3, 4), RGBColor(240, 150, 150), "ratchetting"),
    ]
}

/// Writes the shakedown map (traction coefficient against load factor p0/k: elastic,
/// elastic shakedown, plastic shakedown, ratchetting) with `points` (μ_t, p0/k) over it.
pub fn shakedown_map(path: &Path, title: &str, points: &[(f64, f64)]) -> Result<(), OutputError> {
    let mu_top = points.iter().map(|p| p.0).fold(0.6f64, f64::max).min(1.0);
    let lf_top = points.iter().map(|p| p.1).fold(7.0f64, f64::max).min(20.0);
    let regions = map_regions(mu_top, lf_top);
    render(path, (900, 640), |root| {
        let area = root
            .titled(title, ("sans-serif", 18))
            .map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&area)
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..mu_top, 0.0..lf_top)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("traction coefficient sqrt(Fx^2 + Fy^2) / N")
            .y_desc("load factor p0 / k")
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 16))
            .draw()
            .map_err(|e| e.to_string())?;
        for (poly, colour, name) in regions {
            chart
                .draw_series(std::iter::once(Polygon::new(poly, colour.filled())))
                .map_err(|e| e.to_string())?
                .label(name)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 14, y + 6)], colour.filled())
                });
        }
        chart
            .draw_series(points.iter().map(|&(m, l)| {
                Circle::new((m.min(mu_top), l.min(lf_top)), 1, BLACK.mix(0.5).filled())
            }))
            .map_err(|e| e.to_string())?;
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()
            .map_err(|e| e.to_string())?;
        Ok(())
    })
}
