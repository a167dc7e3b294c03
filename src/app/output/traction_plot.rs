//! The PNG map of a patch's exact tangential solution: the traction's magnitude over the
//! patch, the stick (adhesion) area marked, the traction's direction drawn on a coarser grid.

use std::path::Path;

use plotters::prelude::*;

use super::plot::{labelled_scale, render};
use super::OutputError;
use crate::contact::normal::half_space::GapGrid;
use crate::contact::tangential::exact::{Region, TangentialSolution};

/// Writes the map of `t` on `grid` (lateral across, rolling direction up, as the pressure
/// map) into `path`: colour the traction's magnitude, a black dot on each stick element, a
/// short line the traction's direction on every `step`-th element.
pub fn traction_map(
    path: &Path,
    title: &str,
    grid: &GapGrid,
    t: &TangentialSolution,
) -> Result<(), OutputError> {
    let g = grid;
    let (x0, y0) = (g.x0 - 0.5 * g.dx, g.y0 - 0.5 * g.dy);
    let (x1, y1) = (x0 + g.nx as f64 * g.dx, y0 + g.ny as f64 * g.dy);
    let top = t.max_traction_pa.max(1e-9);
    let aspect = ((y1 - y0) / (x1 - x0)).clamp(0.4, 2.0);
    let plot_w = (700.0 * aspect) as u32 + 115;
    let (w, h) = (plot_w.max(580) + 140, 700 + 125);
    let step = (g.nx.max(g.ny) / 20).max(1);
    let arrow = 0.8 * step as f64 * g.dx.min(g.dy) * 1e3;
    render(path, (w, h), |root| {
        let area = root
            .titled(title, ("sans-serif", 18))
            .map_err(|e| e.to_string())?;
        let (left, right) = area.split_horizontally(plot_w);
        let mut chart = ChartBuilder::on(&left)
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(y0 * 1e3..y1 * 1e3, x0 * 1e3..x1 * 1e3)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("lateral, along the contact's tangent [mm]  (dots: stick)")
            .y_desc("rolling direction [mm]")
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 16))
            .draw()
            .map_err(|e| e.to_string())?;
        let cells = || (0..g.nx).flat_map(|ix| (0..g.ny).map(move |iy| (ix, iy)));
        let at = |ix: usize, iy: usize| ix * g.ny + iy;
        chart
            .draw_series(cells().filter_map(|(ix, iy)| {
                if t.region[at(ix, iy)] == Region::Outside {
                    return None;
                }
                let (px, py) = t.traction_pa[at(ix, iy)];
                let (x, y) = g.centre(ix, iy);
                let c = HSLColor(
                    0.66 * (1.0 - (px.hypot(py) / top).clamp(0.0, 1.0)),
                    0.9,
                    0.5,
                );
                Some(Rectangle::new(
                    [
                        ((y - 0.5 * g.dy) * 1e3, (x - 0.5 * g.dx) * 1e3),
                        ((y + 0.5 * g.dy) * 1e3, (x + 0.5 * g.dx) * 1e3),
                    ],
                    c.filled(),
                ))
            }))
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(
                cells()
                    .filter(|&(ix, iy)| t.region[at(ix, iy)] == Region::Stick)
                    .map(|(ix, iy)| {
                        let (x, y) = g.centre(ix, iy);
                        Circle::new((y * 1e3, x * 1e3), 1, BLACK.filled())
                    }),
            )
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(
                cells()
                    .filter(|&(ix, iy)| {
                        ix % step == 0 && iy % step == 0 && t.region[at(ix, iy)] != Region::Outside
                    })
                    .map(|(ix, iy)| {
                        let (px, py) = t.traction_pa[at(ix, iy)];
                        let (x, y) = g.centre(ix, iy);
                        let f = arrow * px.hypot(py) / top;
                        let m = px.hypot(py).max(1e-300);
                        let (ey, ex) = (y * 1e3 + f * py / m, x * 1e3 + f * px / m);
                        PathElement::new(vec![(y * 1e3, x * 1e3), (ey, ex)], BLACK.stroke_width(2))
                    }),
            )
            .map_err(|e| e.to_string())?;
        let (bar, _) = right.split_horizontally(140);
        labelled_scale(&bar, top * 1e-6, "traction [MPa]")?;
        Ok(())
    })
}
