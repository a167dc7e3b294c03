//! The PNG map of a patch's exact tangential solution: the traction's magnitude over the
//! patch, the stick (adhesion) area marked, the traction's direction drawn on a coarser grid.

use std::path::Path;

use plotters::prelude::*;

use super::plot::{grid_cell, grid_map};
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
    let top = t.max_traction_pa.max(1e-9);
    let step = (g.nx.max(g.ny) / 20).max(1);
    let arrow = 0.8 * step as f64 * g.dx.min(g.dy) * 1e3;
    let at = |ix: usize, iy: usize| ix * g.ny + iy;
    let cells = || (0..g.nx).flat_map(|ix| (0..g.ny).map(move |iy| (ix, iy)));
    let loaded = move |&(ix, iy): &(usize, usize)| t.region[at(ix, iy)] != Region::Outside;
    grid_map(
        path,
        title,
        g,
        "lateral, along the contact's tangent [mm]  (dots: stick)",
        (top * 1e-6, "traction [MPa]"),
        |chart| {
            let magnitude = |(ix, iy): (usize, usize)| {
                let (px, py) = t.traction_pa[at(ix, iy)];
                grid_cell(g, ix, iy, px.hypot(py) / top)
            };
            chart
                .draw_series(cells().filter(loaded).map(magnitude))
                .map_err(|e| e.to_string())?;
            let stick = cells().filter(|&(ix, iy)| t.region[at(ix, iy)] == Region::Stick);
            chart
                .draw_series(stick.map(|(ix, iy)| {
                    let (x, y) = g.centre(ix, iy);
                    Circle::new((y * 1e3, x * 1e3), 1, BLACK.filled())
                }))
                .map_err(|e| e.to_string())?;
            let sampled = cells().filter(|&(ix, iy)| ix % step == 0 && iy % step == 0);
            chart
                .draw_series(sampled.filter(loaded).map(|(ix, iy)| {
                    let (px, py) = t.traction_pa[at(ix, iy)];
                    let (x, y) = g.centre(ix, iy);
                    let m = px.hypot(py).max(1e-300);
                    let f = arrow * m / top;
                    let end = (y * 1e3 + f * py / m, x * 1e3 + f * px / m);
                    PathElement::new(vec![(y * 1e3, x * 1e3), end], BLACK.stroke_width(2))
                }))
                .map_err(|e| e.to_string())?;
            Ok(())
        },
    )
}
