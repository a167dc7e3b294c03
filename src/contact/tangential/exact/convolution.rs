//! The tangential displacements of a traction field by FFT convolution with the three
//! influence kernels (A_xx, A_yy even in x and y; A_xy odd in both), on the grid and one row
//! beyond its last (where the material of the rolling problem comes from).

use rustfft::num_complex::Complex64;

use super::influence::InfluenceTable;
use crate::contact::normal::half_space::fft2::Fft2;

/// The convolution on one grid, the kernels' transforms computed once.
pub(crate) struct Convolution {
    fft: Fft2,
    /// Grid elements (the transforms are of nx + 1 rows).
    nx: usize,
    ny: usize,
    /// The kernels' transforms (real, scaled by 1/(mx my)), transposed layout.
    kxx: Vec<f64>,
    kyy: Vec<f64>,
    kxy: Vec<f64>,
    spx: Vec<Complex64>,
    spy: Vec<Complex64>,
}

impl Convolution {
    /// The convolution of an `nx × ny` grid's tractions with `table`'s kernels.
    pub(crate) fn new(table: &InfluenceTable, nx: usize, ny: usize) -> Self {
        let mut fft = Fft2::new(nx + 1, ny);
        let (mx, my) = (fft.mx, fft.my);
        let len = fft.full_spectrum_len();
        let mut work = vec![Complex64::new(0.0, 0.0); len];
        let norm = 1.0 / (mx * my) as f64;
        let mut transform = |c: usize, parity: f64| {
            // rows 0 … nx (offsets in x), each wrapped in y with the kernel's parity
            let mut field = vec![0.0; (nx + 1) * my];
            for i in 0..=nx {
                for j in 0..ny {
                    let v = table.at(i as isize, j as isize)[c];
                    field[i * my + j] = v;
                    if j > 0 {
                        field[i * my + my - j] = parity * v;
                    }
                }
            }
            let mut out = vec![0.0; len];
            fft.forward_kernel(&field, (parity, parity), &mut out, &mut work);
            out.iter_mut().for_each(|v| *v *= norm);
            out
        };
        let (kxx, kyy, kxy) = (transform(0, 1.0), transform(1, 1.0), transform(2, -1.0));
        let zero = Complex64::new(0.0, 0.0);
        Self {
            spx: vec![zero; fft.spectrum_len()],
            spy: vec![zero; fft.spectrum_len()],
            fft,
            nx,
            ny,
            kxx,
            kyy,
            kxy,
        }
    }

    /// The displacements (`ux`, `uy`: `(nx + 1) × ny`, row-major) of the tractions `px`, `py`
    /// (`nx × ny`, row-major).
    pub(crate) fn apply(&mut self, px: &[f64], py: &[f64], ux: &mut [f64], uy: &mut [f64]) {
        let (nx, ny) = (self.nx, self.ny);
        self.fft.forward(px, nx, ny, &mut self.spx);
        self.fft.forward(py, nx, ny, &mut self.spy);
        for i in 0..self.spx.len() {
            let (a, b) = (self.spx[i], self.spy[i]);
            self.spx[i] = a * self.kxx[i] + b * self.kxy[i];
            self.spy[i] = a * self.kxy[i] + b * self.kyy[i];
        }
        self.fft.inverse(&mut self.spx, ux);
        self.fft.inverse(&mut self.spy, uy);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fft_convolution_is_the_direct_sum() {
        let (nx, ny) = (7, 5);
        let table = InfluenceTable::new(nx, ny, 2e-4, 3e-4, 8e10, 0.28);
        let mut conv = Convolution::new(&table, nx, ny);
        let px: Vec<f64> = (0..nx * ny)
            .map(|k| ((k * 7919) % 13) as f64 - 6.0)
            .collect();
        let py: Vec<f64> = (0..nx * ny)
            .map(|k| ((k * 104729) % 11) as f64 - 5.0)
            .collect();
        let (mut ux, mut uy) = (vec![0.0; (nx + 1) * ny], vec![0.0; (nx + 1) * ny]);
        conv.apply(&px, &py, &mut ux, &mut uy);
        let mut worst = 0.0f64;
        let scale = table.at(0, 0)[0] * 6.0;
        for i in 0..=nx {
            for j in 0..ny {
                let (mut sx, mut sy) = (0.0, 0.0);
                for k in 0..nx {
                    for l in 0..ny {
                        let a = table.at(i as isize - k as isize, j as isize - l as isize);
                        sx += a[0] * px[k * ny + l] + a[2] * py[k * ny + l];
                        sy += a[2] * px[k * ny + l] + a[1] * py[k * ny + l];
                    }
                }
                worst = worst
                    .max((sx - ux[i * ny + j]).abs())
                    .max((sy - uy[i * ny + j]).abs());
            }
        }
        assert!(worst < 1e-12 * scale, "{worst} of {scale}");
    }
}
