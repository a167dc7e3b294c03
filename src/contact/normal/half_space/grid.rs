//! The potential contact area: a grid of rectangular elements and the undeformed gap at
//! their centres.

/// The undeformed gap over the potential contact area.
#[derive(Clone, Debug, PartialEq)]
pub struct GapGrid {
    /// Elements in the rolling direction.
    pub nx: usize,
    /// Elements laterally.
    pub ny: usize,
    /// Element length in the rolling direction \[m\].
    pub dx: f64,
    /// Element width \[m\].
    pub dy: f64,
    /// x of the first element's centre \[m\].
    pub x0: f64,
    /// y of the first element's centre \[m\].
    pub y0: f64,
    /// Undeformed gap at each element centre, row-major `[ix * ny + iy]` \[m\].
    pub gap_m: Vec<f64>,
}

impl GapGrid {
    /// A grid of `nx × ny` elements centred on the origin with the gap `h(x, y)`.
    pub fn from_fn(nx: usize, ny: usize, dx: f64, dy: f64, h: impl Fn(f64, f64) -> f64) -> Self {
        let x0 = -0.5 * (nx as f64 - 1.0) * dx;
        let y0 = -0.5 * (ny as f64 - 1.0) * dy;
        let mut gap_m = Vec::with_capacity(nx * ny);
        for ix in 0..nx {
            for iy in 0..ny {
                gap_m.push(h(x0 + ix as f64 * dx, y0 + iy as f64 * dy));
            }
        }
        Self {
            nx,
            ny,
            dx,
            dy,
            x0,
            y0,
            gap_m,
        }
    }

    /// Centre of element (ix, iy) \[m\].
    pub fn centre(&self, ix: usize, iy: usize) -> (f64, f64) {
        (self.x0 + ix as f64 * self.dx, self.y0 + iy as f64 * self.dy)
    }

    /// Whether the gap is mirror-symmetric in x over an even number of rows (row `ix` equal,
    /// bit for bit, to row `nx − 1 − ix`): then so is the pressure, and the solver works on
    /// half the grid.
    pub fn is_mirrored_in_x(&self) -> bool {
        let (nx, ny) = (self.nx, self.ny);
        nx % 2 == 0
            && self.gap_m.len() == nx * ny
            && (0..nx / 2).all(|ix| {
                let m = nx - 1 - ix;
                self.gap_m[ix * ny..(ix + 1) * ny] == self.gap_m[m * ny..(m + 1) * ny]
            })
    }

    /// `field` (one value per element, row-major) folded onto the first `nx / 2` rows: each
    /// row the mean of itself and its mirror row.
    pub(crate) fn fold_in_x(&self, field: &[f64]) -> Vec<f64> {
        let (nx, ny) = (self.nx, self.ny);
        (0..nx / 2)
            .flat_map(|ix| (0..ny).map(move |iy| (ix, iy)))
            .map(|(ix, iy)| 0.5 * (field[ix * ny + iy] + field[(nx - 1 - ix) * ny + iy]))
            .collect()
    }

    /// A field on the first `nx / 2` rows unfolded onto the whole grid, mirrored in x.
    pub(crate) fn unfold_in_x(&self, half: &[f64]) -> Vec<f64> {
        let (nx, ny) = (self.nx, self.ny);
        (0..nx)
            .flat_map(|ix| {
                let src = ix.min(nx - 1 - ix);
                half[src * ny..(src + 1) * ny].iter().copied()
            })
            .collect()
    }
}
