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
}
