//! Below the surface: the stresses in the rail (or wheel) under a patch's pressure and
//! tangential traction, von Mises and orthogonal shear, and what follows from them — first
//! yield, elastic–perfectly-plastic normal contact, rolling contact fatigue.
//!
//! * [`kernels`]: the stresses under a uniform load on one surface element (closed forms from
//!   the Boussinesq–Cerruti potentials).
//! * this module: the six stress components on a grid of depths under a whole patch, by the
//!   influence-coefficient method with FFT (the discrete convolution of Liu, Wang & Liu, Wear
//!   2000, "DC-FFT": each depth's kernels on the grid padded to twice its size, so the
//!   convolution is linear, not circular), and the field's peaks.
//! * [`closed_form`]: Hertz's circular contact on its axis and the line contact (McEwen) in
//!   closed form, the references the tests hold the grid against.
//! * [`fatigue`]: materials, Johnson's shakedown map and Ekberg's surface fatigue index.
//! * [`plastic`]: elastic–perfectly-plastic normal contact and the first-yield load.
//! * [`assess`]: one patch assessed: all of the above, as `rapier-rail pressure --subsurface`
//!   reports it.
//!
//! Frames: x the rolling direction, y lateral, z the depth into the body (the contact's
//! frame of [`crate::contact::normal::half_space`]). Stresses are tension positive \[Pa\].

pub mod assess;
pub mod closed_form;
pub mod fatigue;
pub mod kernels;
mod lattice;
mod layers;
pub mod plastic;

pub use assess::{assess_patch, traction_grid, PatchAssessment};
pub use fatigue::{shakedown_region, surface_fatigue_index, ShakedownRegion, Steel};
pub use kernels::{rectangle_stresses, Stress6};
pub use plastic::{first_yield_load, solve_plastic, PlasticSolution};

use rustfft::num_complex::Complex64;

use crate::contact::normal::half_space::GapGrid;
use layers::Layers;

/// Errors of the subsurface stresses.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SubsurfaceError {
    /// An input is out of range.
    #[error("subsurface stresses: invalid {what}: {value}")]
    Invalid {
        /// What.
        what: &'static str,
        /// The value.
        value: f64,
    },
}

/// A peak of a stress measure in the field.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct StressPeak {
    /// The value \[Pa\].
    pub value_pa: f64,
    /// Its depth (between the grid's depths by a parabola through the three nearest) \[m\].
    pub depth_m: f64,
    /// Its place on the surface grid (x, y) \[m\].
    pub x_m: f64,
    /// Lateral place \[m\].
    pub y_m: f64,
}

/// The stresses on a grid of depths below a patch.
#[derive(Clone, Debug, PartialEq)]
pub struct StressField {
    /// Elements along x and y (the surface grid's).
    pub nx: usize,
    /// Elements along y.
    pub ny: usize,
    /// Element sizes \[m\].
    pub dx_m: f64,
    /// Element width \[m\].
    pub dy_m: f64,
    /// Centre of the first element (x, y) \[m\].
    pub x0_m: f64,
    /// y of the first element's centre \[m\].
    pub y0_m: f64,
    /// The depths \[m\].
    pub depths_m: Vec<f64>,
    /// Per depth, per element: `[σxx, σyy, σzz, τxy, τxz, τyz]` \[Pa\], depth after depth, each
    /// row-major as the surface grid (`[k * nx * ny + ix * ny + iy]`; [`Self::layer`] gives
    /// one depth's). One allocation for the whole field: freed and made again, as a loop of
    /// fields does, it stays in the allocator's heap (from a process's third field on, with
    /// glibc) instead of returning to the system and being faulted in afresh (about 2.5 µs a
    /// page on the machines here).
    pub stress_pa: Vec<Stress6>,
}

/// Von Mises equivalent stress of `s` \[Pa\].
pub fn von_mises(s: &Stress6) -> f64 {
    let [xx, yy, zz, xy, xz, yz] = *s;
    (0.5 * ((xx - yy).powi(2) + (yy - zz).powi(2) + (zz - xx).powi(2))
        + 3.0 * (xy * xy + xz * xz + yz * yz))
        .sqrt()
}

impl StressField {
    /// Depth `k`'s stresses, row-major as the surface grid (empty beyond the last depth).
    pub fn layer(&self, k: usize) -> &[Stress6] {
        let n = self.nx * self.ny;
        self.stress_pa.get(k * n..(k + 1) * n).unwrap_or(&[])
    }

    /// The peak of `measure` over the field, its depth refined by a parabola through the
    /// depths either side at the same element.
    pub fn peak(&self, measure: impl Fn(&Stress6) -> f64) -> StressPeak {
        let (mut best, mut at) = (f64::NEG_INFINITY, (0, 0));
        let n = (self.nx * self.ny).max(1);
        for (k, layer) in self.stress_pa.chunks_exact(n).enumerate() {
            for (i, s) in layer.iter().enumerate() {
                let v = measure(s);
                if v > best {
                    best = v;
                    at = (k, i);
                }
            }
        }
        let (k, i) = at;
        let (mut value, mut depth) = (best, self.depths_m.get(k).copied().unwrap_or(0.0));
        if k > 0 && k + 1 < self.depths_m.len() {
            let z = [self.depths_m[k - 1], self.depths_m[k], self.depths_m[k + 1]];
            let f = [
                measure(&self.stress_pa[(k - 1) * n + i]),
                best,
                measure(&self.stress_pa[(k + 1) * n + i]),
            ];
            if let Some((zv, fv)) = parabola_vertex(z, f) {
                depth = zv;
                value = fv.max(best);
            }
        }
        StressPeak {
            value_pa: value,
            depth_m: depth,
            x_m: self.x0_m + (i / self.ny.max(1)) as f64 * self.dx_m,
            y_m: self.y0_m + (i % self.ny.max(1)) as f64 * self.dy_m,
        }
    }

    /// The largest von Mises stress.
    pub fn max_von_mises(&self) -> StressPeak {
        self.peak(von_mises)
    }

    /// The largest orthogonal shear stress |τxz| (x the rolling direction: its range over a
    /// wheel's passage drives subsurface fatigue and the shakedown limit).
    pub fn max_orthogonal_shear(&self) -> StressPeak {
        self.peak(|s| s[4].abs())
    }
}

/// The vertex of the parabola through three points, if it opens downwards and lies between
/// the outer two.
fn parabola_vertex(z: [f64; 3], f: [f64; 3]) -> Option<(f64, f64)> {
    let (d1, d2) = (z[1] - z[0], z[2] - z[1]);
    let (s1, s2) = ((f[1] - f[0]) / d1, (f[2] - f[1]) / d2);
    let a = (s2 - s1) / (z[2] - z[0]);
    if !(a < 0.0) {
        return None;
    }
    // f = f1 + b (ζ − z1) + a (ζ − z1)², b the slope at z1
    let b = s1 + a * d1;
    let t = -b / (2.0 * a);
    let zv = z[1] + t;
    (zv > z[0] && zv < z[2]).then(|| (zv, f[1] + b * t + a * t * t))
}

/// Depths for a patch whose smaller half-extent is `s_m`: `count` depths from the surface to
/// 1.5 s, evenly spaced (Hertz's deepest maxima lie at 0.48–0.8 of the smaller semi-axis).
pub fn default_depths(s_m: f64, count: usize) -> Vec<f64> {
    let n = count.max(2);
    (0..n)
        .map(|k| 1.5 * s_m * k as f64 / (n - 1) as f64)
        .collect()
}

/// The stress field at `depths_m` below the surface loads on `grid`'s elements: the pressure
/// `pressure_pa` and, if given, the tangential traction `traction_pa` (qx, qy) on the body
/// (row-major like the grid), Poisson's ratio `poisson`. The depths are shared among the
/// machine's cores (at most 4 threads, each taking the next depth; [`stress_field_threads`]
/// to choose); the result does not depend on how many.
pub fn stress_field(
    grid: &GapGrid,
    pressure_pa: &[f64],
    traction_pa: Option<&[(f64, f64)]>,
    poisson: f64,
    depths_m: &[f64],
) -> Result<StressField, SubsurfaceError> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(4));
    stress_field_threads(grid, pressure_pa, traction_pa, poisson, depths_m, threads)
}

/// [`stress_field`] on `threads` threads (1: on the caller's).
pub fn stress_field_threads(
    grid: &GapGrid,
    pressure_pa: &[f64],
    traction_pa: Option<&[(f64, f64)]>,
    poisson: f64,
    depths_m: &[f64],
    threads: usize,
) -> Result<StressField, SubsurfaceError> {
    check(grid, pressure_pa, traction_pa, poisson, depths_m)?;
    let (nx, ny) = (grid.nx, grid.ny);
    let threads = threads.clamp(1, depths_m.len().max(1));
    let n_loads = if traction_pa.is_some() { 3 } else { 1 };
    // this thread's worker, and the others': kept ones, or their transforms planned here
    // (this thread's planners are warm) with their buffers made on their own threads
    let mut first = Layers::take(nx, ny);
    let others: Vec<_> = (1..threads).map(|_| Layers::prepare(nx, ny)).collect();
    // each worker takes the next depth not yet taken (a worker whose core the machine holds
    // back delays the field by at most one depth); a depth's kernels need no loads, so the
    // other threads start on them while this one transforms the loads
    let next = &std::sync::atomic::AtomicUsize::new(0);
    let n = nx * ny;
    let mut stress_pa = vec![[0.0; 6]; depths_m.len() * n];
    // each depth's part of the field, taken by the worker that takes the depth
    let slots = &std::sync::Mutex::new(stress_pa.chunks_exact_mut(n).map(Some).collect::<Vec<_>>());
    let run = move |mut w: Layers, mut loads: Loads| {
        let mut finished = 0;
        loop {
            let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let Some(&z) = depths_m.get(k) else { break };
            let stage = w.kernels(grid, z, poisson, n_loads);
            let Some(l) = loads.get() else { break };
            let Some(out) = slots.lock().ok().and_then(|mut s| s[k].take()) else {
                break;
            };
            w.apply(&stage, l, out);
            finished += 1;
        }
        (finished, w)
    };
    let (finished, done): (Vec<usize>, Vec<_>) = std::thread::scope(|sc| {
        let mut senders = Vec::with_capacity(others.len());
        let handles: Vec<_> = others
            .into_iter()
            .map(|w| {
                let (tx, rx) = std::sync::mpsc::channel();
                senders.push(tx);
                sc.spawn(move || run(w.ready(), Loads::later(rx)))
            })
            .collect();
        let loads = std::sync::Arc::new(load_spectra(&mut first, pressure_pa, traction_pa));
        for tx in senders {
            // a thread that has ended needs none
            let _ = tx.send(loads.clone());
        }
        let mut parts = vec![run(first, Loads::now(loads))];
        parts.extend(handles.into_iter().filter_map(|h| h.join().ok()));
        parts.into_iter().unzip()
    });
    done.into_iter().for_each(Layers::keep);
    let finished: usize = finished.iter().sum();
    if finished != depths_m.len() {
        return Err(SubsurfaceError::Invalid {
            what: "depths a worker thread left unfinished",
            value: (depths_m.len() - finished) as f64,
        });
    }
    Ok(StressField {
        nx,
        ny,
        dx_m: grid.dx,
        dy_m: grid.dy,
        x0_m: grid.x0,
        y0_m: grid.y0,
        depths_m: depths_m.to_vec(),
        stress_pa,
    })
}

/// The loads' spectra by `worker`'s transforms: the pressure, then the tractions along x
/// and y if given.
fn load_spectra(
    worker: &mut Layers,
    pressure_pa: &[f64],
    traction_pa: Option<&[(f64, f64)]>,
) -> Vec<Vec<Complex64>> {
    let fft = worker.fft();
    let (nx, ny, len) = (fft.nx, fft.ny, fft.spectrum_len());
    let mut loads = Vec::with_capacity(3);
    let mut add = |field: &[f64]| {
        let mut s = vec![Complex64::new(0.0, 0.0); len];
        fft.forward(field, nx, ny, &mut s);
        loads.push(s);
    };
    add(pressure_pa);
    if let Some(t) = traction_pa {
        for c in 0..2 {
            let q: Vec<f64> = t.iter().map(|v| if c == 0 { v.0 } else { v.1 }).collect();
            add(&q);
        }
    }
    loads
}

/// The loads' spectra ([`load_spectra`]), shared by the workers.
type Spectra = std::sync::Arc<Vec<Vec<Complex64>>>;

/// The loads' spectra as a worker has them: at once (the caller's thread) or, on another
/// thread, once the caller has sent them.
struct Loads {
    pending: Option<std::sync::mpsc::Receiver<Spectra>>,
    got: Option<Spectra>,
}

impl Loads {
    fn now(loads: Spectra) -> Self {
        Self {
            pending: None,
            got: Some(loads),
        }
    }

    fn later(rx: std::sync::mpsc::Receiver<Spectra>) -> Self {
        Self {
            pending: Some(rx),
            got: None,
        }
    }

    /// The spectra, waiting for them the first time (`None` if the caller sent none).
    fn get(&mut self) -> Option<&[Vec<Complex64>]> {
        if self.got.is_none() {
            self.got = self.pending.take()?.recv().ok();
        }
        self.got.as_deref().map(|v| &v[..])
    }
}

fn check(
    grid: &GapGrid,
    pressure_pa: &[f64],
    traction_pa: Option<&[(f64, f64)]>,
    poisson: f64,
    depths_m: &[f64],
) -> Result<(), SubsurfaceError> {
    let n = grid.nx * grid.ny;
    let bad = |what, value| Err(SubsurfaceError::Invalid { what, value });
    if grid.nx == 0 || grid.ny == 0 || pressure_pa.len() != n {
        return bad("pressure grid (elements)", pressure_pa.len() as f64);
    }
    if !(grid.dx > 0.0 && grid.dy > 0.0 && grid.dx.is_finite() && grid.dy.is_finite()) {
        return bad("element size [m]", grid.dx.min(grid.dy));
    }
    if let Some(v) = pressure_pa.iter().find(|v| !v.is_finite()) {
        return bad("pressure [Pa]", *v);
    }
    if let Some(t) = traction_pa {
        if t.len() != n {
            return bad("traction grid (elements)", t.len() as f64);
        }
        if let Some(v) = t.iter().find(|v| !(v.0.is_finite() && v.1.is_finite())) {
            return bad("traction [Pa]", v.0 + v.1);
        }
    }
    if !(poisson > -1.0 && poisson < 0.5) {
        return bad("Poisson's ratio", poisson);
    }
    if let Some(z) = depths_m.iter().find(|z| !(z.is_finite() && **z >= 0.0)) {
        return bad("depth [m]", *z);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fft_field_equals_the_direct_sum() {
        // small grids with arbitrary loads: the FFT convolution (with mirrored quadrant
        // kernels) against the direct sum of every element's closed-form stresses; rows
        // padded to 8 (the kernels' rows by cosine and sine transforms of length 4) and to 6
        // (half length 3: by the whole rows' transforms)
        for (nx, ny) in [(5, 4), (4, 3)] {
            field_equals_the_direct_sum(nx, ny);
        }
    }

    fn field_equals_the_direct_sum(nx: usize, ny: usize) {
        let (dx, dy) = (1e-3, 0.7e-3);
        let grid = GapGrid::from_fn(nx, ny, dx, dy, |_, _| 0.0);
        let p: Vec<f64> = (0..nx * ny).map(|i| ((i * 37) % 11) as f64 * 1e6).collect();
        let t: Vec<(f64, f64)> = (0..nx * ny)
            .map(|i| {
                (
                    ((i * 13) % 7) as f64 * 1e5 - 3e5,
                    ((i * 5) % 9) as f64 * 1e5 - 4e5,
                )
            })
            .collect();
        let depths = [0.0, 0.3e-3, 1.1e-3];
        let f = stress_field_threads(&grid, &p, Some(&t), 0.3, &depths, 1).expect("field");
        // the threads share the depths: the same field to the bit
        let f2 = stress_field_threads(&grid, &p, Some(&t), 0.3, &depths, 2).expect("field");
        assert_eq!(f, f2);
        // a kept worker gives the same field again, also after one of another grid and a
        // frictionless field (fewer kernels) on this one
        let other = GapGrid::from_fn(nx + 2, ny, dx, dy, |_, _| 0.0);
        let po = vec![1e6; other.nx * other.ny];
        stress_field_threads(&other, &po, None, 0.3, &depths, 1).expect("field");
        stress_field_threads(&grid, &p, None, 0.25, &[0.5e-3], 1).expect("field");
        let f3 = stress_field_threads(&grid, &p, Some(&t), 0.3, &depths, 1).expect("field");
        assert_eq!(f, f3);
        // two threads again: the other thread's worker now a kept one (before: new buffers
        // made on that thread)
        let f4 = stress_field_threads(&grid, &p, Some(&t), 0.3, &depths, 2).expect("field");
        assert_eq!(f, f4);
        for (k, &z) in depths.iter().enumerate() {
            for i in 0..nx * ny {
                let (x, y) = grid.centre(i / ny, i % ny);
                let mut d = [0.0; 6];
                for j in 0..nx * ny {
                    let (xs, ys) = grid.centre(j / ny, j % ny);
                    let s = rectangle_stresses(
                        (xs - 0.5 * dx, xs + 0.5 * dx),
                        (ys - 0.5 * dy, ys + 0.5 * dy),
                        (x, y, z),
                        0.3,
                    );
                    for (c, dc) in d.iter_mut().enumerate() {
                        *dc += s[0][c] * p[j] + s[1][c] * t[j].0 + s[2][c] * t[j].1;
                    }
                }
                for (c, want) in d.iter().enumerate() {
                    let got = f.layer(k)[i][c];
                    assert!(
                        (got - want).abs() < 10.0,
                        "z {z} element {i} comp {c}: {got} vs {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn parabola_vertex_of_a_parabola() {
        let f = |z: f64| 3.0 - 2.0 * (z - 0.37).powi(2);
        let (zv, fv) = parabola_vertex([0.1, 0.3, 0.6], [f(0.1), f(0.3), f(0.6)]).expect("vertex");
        assert!((zv - 0.37).abs() < 1e-12 && (fv - 3.0).abs() < 1e-12);
        assert!(parabola_vertex([0.0, 1.0, 2.0], [0.0, 1.0, 2.0]).is_none());
    }
}
